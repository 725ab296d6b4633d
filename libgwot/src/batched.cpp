// Batched proximal / entropic GW for many small graphs (see gwot/batched.hpp).
//
// A block holds W problems; every matrix entry is an Eigen fixed-size array of W lanes, so each
// arithmetic statement below is one SIMD instruction (or two) acting on W problems.
#include "gwot/batched.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <tuple>
#include <type_traits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "validate.hpp"

namespace gwot {

bool BatchedGWOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(beta > 0) || !std::isfinite(beta)) return fail("beta must be finite and > 0");
  if (outer_iter < 1) return fail("outer_iter must be >= 1");
  if (inner_iter < 1) return fail("inner_iter must be >= 1");
  if (!(outer_tol >= 0) || !std::isfinite(outer_tol)) return fail("outer_tol must be finite and >= 0");
  if (!(inner_tol >= 0) || !std::isfinite(inner_tol)) return fail("inner_tol must be finite and >= 0");
  if (num_threads < 0) return fail("num_threads must be >= 0 (0 = OpenMP default)");
  if (parallel_min_problems < 0) return fail("parallel_min_problems must be >= 0");
  return true;
}

void BatchedGWOptions::validate() const { detail::validate_options("BatchedGWOptions", *this); }

namespace {

template <class S>
constexpr int lanes_for() {
  return sizeof(S) == 8 ? 8 : 16;
}

// 1 where x > t (resp. x < t), 0 elsewhere (also for NaN), as a vector of the lane's scalar:
// GCC/Clang vector extensions give a branch-free SIMD compare, Eigen 3.4's select does not.
typedef double gwot_v8d __attribute__((vector_size(64)));
typedef long long gwot_v8l __attribute__((vector_size(64)));
typedef float gwot_v16f __attribute__((vector_size(64)));
typedef int gwot_v16i __attribute__((vector_size(64)));
template <class S>
struct VecTypes;
template <>
struct VecTypes<double> {
  using V = gwot_v8d;
  using I = gwot_v8l;
};
template <>
struct VecTypes<float> {
  using V = gwot_v16f;
  using I = gwot_v16i;
};

template <class Lane, class S>
Lane gt_mask(const Lane& x, S t) {
  using V = typename VecTypes<S>::V;
  using I = typename VecTypes<S>::I;
  static_assert(sizeof(V) == sizeof(Lane), "lane width");
  V xv, one, tv;
  std::memcpy(&xv, x.data(), sizeof xv);
  for (std::size_t l = 0; l < sizeof(V) / sizeof(S); ++l) {
    one[l] = S(1);
    tv[l] = t;
  }
  const I m = xv > tv;
  const V r = (V)(m & (I)one);
  Lane out;
  std::memcpy(out.data(), &r, sizeof r);
  return out;
}
template <class Lane, class S>
Lane lt_mask(const Lane& x, S t) {
  return gt_mask(Lane(-x), -t);
}

// A block of W problems. N, M > 0 fix the graph sizes at compile time (fully unrolled loops,
// storage in std::array); N = M = 0 is the general runtime-sized version.
template <class S, int N = 0, int M = 0>
struct Block {
  using Scalar = S;
  static constexpr int W = lanes_for<S>();
  using Lane = Eigen::Array<S, W, 1>;
  template <int Size>
  using Store = std::conditional_t<(N > 0), std::array<Lane, std::size_t(Size > 0 ? Size : 1)>, std::vector<Lane>>;
  Index n_ = N, m_ = M;
  Store<N * N> Cs;
  Store<M * M> Ct;
  Store<N * M> T, K, X, L;
  Store<N> a, cs;
  Store<M> b, ct;
  Lane outer_active, inner_active, valid, bad, err;
  Eigen::Array<int, W, 1> outer_count;

  constexpr Index n() const { if constexpr (N > 0) return N; else return n_; }
  constexpr Index m() const { if constexpr (M > 0) return M; else return m_; }

  void resize(Index n0, Index m0) {
    if constexpr (N == 0) {
      n_ = n0;
      m_ = m0;
      Cs.resize(std::size_t(n0 * n0));
      Ct.resize(std::size_t(m0 * m0));
      for (auto* v : {&T, &K, &X, &L}) v->resize(std::size_t(n0 * m0));
      a.resize(std::size_t(n0));
      cs.resize(std::size_t(n0));
      b.resize(std::size_t(m0));
      ct.resize(std::size_t(m0));
    }
  }
};

template <class S>
struct Problems {
  const GraphBatch<S>* src;
  const GraphBatch<S>* tgt;
  const std::vector<std::pair<Index, Index>>* pairs;  // null: all pairs
  Index count;
  std::pair<Index, Index> at(Index i) const {
    if (pairs) return (*pairs)[std::size_t(i)];
    return {i / tgt->count, i % tgt->count};
  }
};

// Loads problems [first, first + W) (padding with the first one, marked invalid).
template <class Blk>
void load(Blk& B, const Problems<typename Blk::Scalar>& P, Index first) {
  using S = typename Blk::Scalar;
  constexpr int W = Blk::W;
  const Index n = B.n(), m = B.m();
  for (int l = 0; l < W; ++l) {
    const Index i = first + l < P.count ? first + l : first;
    B.valid[l] = first + l < P.count ? S(1) : S(0);
    const auto [s, t] = P.at(i);
    const S* cs = P.src->graph(s);
    const S* ct = P.tgt->graph(t);
    for (Index k = 0; k < n * n; ++k) B.Cs[std::size_t(k)][l] = cs[k];
    for (Index k = 0; k < m * m; ++k) B.Ct[std::size_t(k)][l] = ct[k];
  }
  const S inv_n = S(1) / S(n), inv_m = S(1) / S(m);
  for (Index i = 0; i < n; ++i) {
    B.cs[std::size_t(i)].setZero();
    for (Index k = 0; k < n; ++k) B.cs[std::size_t(i)] += B.Cs[std::size_t(i * n + k)].square();
    B.cs[std::size_t(i)] *= inv_n;
  }
  for (Index j = 0; j < m; ++j) {
    B.ct[std::size_t(j)].setZero();
    for (Index k = 0; k < m; ++k) B.ct[std::size_t(j)] += B.Ct[std::size_t(j * m + k)].square();
    B.ct[std::size_t(j)] *= inv_m;
  }
  for (auto& t : B.T) t.setConstant(inv_n * inv_m);
  for (auto& x : B.a) x.setConstant(inv_n);
  for (auto& x : B.b) x.setConstant(inv_m);
  B.outer_active = B.valid;
  B.bad.setZero();
  B.outer_count.setZero();
}

// Loads problem i into lane l and resets that lane's state.
template <class Blk>
void load_lane(Blk& B, const Problems<typename Blk::Scalar>& P, int l, Index i) {
  using S = typename Blk::Scalar;
  const Index n = B.n(), m = B.m();
  const auto [s, t] = P.at(i);
  const S* cs = P.src->graph(s);
  const S* ct = P.tgt->graph(t);
  for (Index k = 0; k < n * n; ++k) B.Cs[std::size_t(k)][l] = cs[k];
  for (Index k = 0; k < m * m; ++k) B.Ct[std::size_t(k)][l] = ct[k];
  for (Index r = 0; r < n; ++r) {
    S acc = 0;
    for (Index k = 0; k < n; ++k) acc += cs[r * n + k] * cs[r * n + k];
    B.cs[std::size_t(r)][l] = acc / S(n);
  }
  for (Index r = 0; r < m; ++r) {
    S acc = 0;
    for (Index k = 0; k < m; ++k) acc += ct[r * m + k] * ct[r * m + k];
    B.ct[std::size_t(r)][l] = acc / S(m);
  }
  for (auto& x : B.T) x[l] = S(1) / S(n * m);
  for (auto& x : B.a) x[l] = S(1) / S(n);
  for (auto& x : B.b) x[l] = S(1) / S(m);
  B.valid[l] = S(1);
  B.outer_active[l] = S(1);
  B.bad[l] = S(0);
  B.outer_count[l] = 0;
}

// The value of lane l's plan (scalar; called once per problem).
template <class Blk>
double lane_value(const Blk& B, int l, bool exact) {
  using S = typename Blk::Scalar;
  const Index n = B.n(), m = B.m();
  const S p = S(1) / S(n), q = S(1) / S(m);
  std::vector<S> r(static_cast<std::size_t>(n), S(0)), c(static_cast<std::size_t>(m), S(0));
  auto T = [&](Index i, Index j) { return B.T[std::size_t(i * m + j)][l]; };
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      r[std::size_t(i)] += T(i, j);
      c[std::size_t(j)] += T(i, j);
    }
  // constant part: with the plan's marginals (exact) or the uniform ones (reference formula)
  S v = 0;
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < n; ++k) {
      const S w = exact ? r[std::size_t(k)] : p;
      v += B.Cs[std::size_t(i * n + k)][l] * B.Cs[std::size_t(i * n + k)][l] * w * r[std::size_t(i)];
    }
  for (Index j = 0; j < m; ++j)
    for (Index k = 0; k < m; ++k) {
      const S w = exact ? c[std::size_t(k)] : q;
      v += B.Ct[std::size_t(j * m + k)][l] * B.Ct[std::size_t(j * m + k)][l] * w * c[std::size_t(j)];
    }
  // - 2 <Cs T Ct^T, T>
  S cross = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      S y = 0;
      for (Index k = 0; k < n; ++k)
        for (Index h = 0; h < m; ++h) y += B.Cs[std::size_t(i * n + k)][l] * T(k, h) * B.Ct[std::size_t(j * m + h)][l];
      cross += y * T(i, j);
    }
  return double(v - S(2) * cross);
}

// L = cs 1^T + 1 ct^T - 2 Cs T Ct^T
template <class Blk>
void node_cost(Blk& B) {
  using S = typename Blk::Scalar;
  const Index n = B.n(), m = B.m();
  for (Index i = 0; i < n; ++i)
    for (Index l = 0; l < m; ++l) {
      auto& x = B.X[std::size_t(i * m + l)];
      x = B.Cs[std::size_t(i * n)] * B.T[std::size_t(l)];
      for (Index k = 1; k < n; ++k) x += B.Cs[std::size_t(i * n + k)] * B.T[std::size_t(k * m + l)];
    }
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      typename Blk::Lane y = B.X[std::size_t(i * m)] * B.Ct[std::size_t(j * m)];
      for (Index l = 1; l < m; ++l) y += B.X[std::size_t(i * m + l)] * B.Ct[std::size_t(j * m + l)];
      B.L[std::size_t(i * m + j)] = B.cs[std::size_t(i)] + B.ct[std::size_t(j)] - S(2) * y;
    }
}

template <class Blk>
void kernel(Blk& B, const BatchedGWOptions& o) {
  using S = typename Blk::Scalar;
  const Index n = B.n(), m = B.m();
  const S inv_beta = S(1) / S(o.beta);
  const bool prox = o.solver == BatchedSolver::Proximal;
  for (Index i = 0; i < n; ++i) {
    typename Blk::Lane shift;
    if (o.numerics == BatchedNumerics::Safe) {
      shift = B.L[std::size_t(i * m)];
      for (Index j = 1; j < m; ++j) shift = shift.min(B.L[std::size_t(i * m + j)]);
    } else {
      shift.setZero();
    }
    for (Index j = 0; j < m; ++j) {
      const std::size_t k = std::size_t(i * m + j);
      B.K[k] = ((shift - B.L[k]) * inv_beta).exp();
      if (prox) B.K[k] *= B.T[k];
    }
  }
}

// kernel() for the lanes in `mask` only (others keep their K).
template <class Blk>
void kernel_masked(Blk& B, const BatchedGWOptions& o, const typename Blk::Lane& mask) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  const S inv_beta = S(1) / S(o.beta);
  const bool prox = o.solver == BatchedSolver::Proximal;
  const Lane keep = S(1) - mask;
  const S big = std::numeric_limits<S>::max();
  for (Index i = 0; i < n; ++i) {
    Lane shift;
    if (o.numerics == BatchedNumerics::Safe) {
      shift = B.L[std::size_t(i * m)];
      for (Index j = 1; j < m; ++j) shift = shift.min(B.L[std::size_t(i * m + j)]);
    } else {
      shift.setZero();
    }
    for (Index j = 0; j < m; ++j) {
      const std::size_t k = std::size_t(i * m + j);
      Lane kn = ((shift - B.L[k]) * inv_beta).exp();
      if (prox) kn *= B.T[k];
      B.K[k] = mask * kn.min(big) + keep * B.K[k];  // min: no inf * 0 in the blend
    }
  }
}

// One Sinkhorn sweep for the lanes in `active`; returns nothing, fills B.err (relative L1
// change of a) and flags non-finite lanes in B.bad.
template <class Blk>
void sweep(Blk& B, const typename Blk::Lane& active, bool reference) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  const S p = S(1) / S(n), q = S(1) / S(m);
  const S guard = reference ? S(1e-10) : S(0);
  // Exact blend for 0/1 masks: active * new + (1 - active) * old (Eigen's select is scalar).
  const Lane keep = S(1) - active;
  for (Index j = 0; j < m; ++j) {
    Lane s = B.K[std::size_t(j)] * B.a[0];
    for (Index i = 1; i < n; ++i) s += B.K[std::size_t(i * m + j)] * B.a[std::size_t(i)];
    auto& bj = B.b[std::size_t(j)];
    bj = active * (q / (s + guard)) + keep * bj;
  }
  Lane num = Lane::Zero(), den = Lane::Zero();
  for (Index i = 0; i < n; ++i) {
    Lane s = B.K[std::size_t(i * m)] * B.b[0];
    for (Index j = 1; j < m; ++j) s += B.K[std::size_t(i * m + j)] * B.b[std::size_t(j)];
    const Lane a_new = p / (s + guard);
    num += (a_new - B.a[std::size_t(i)]).abs();
    den += B.a[std::size_t(i)].abs();
    B.a[std::size_t(i)] = active * a_new + keep * B.a[std::size_t(i)];
  }
  B.err = num / (den + S(1e-10));
  if (!reference) {
    // x - x is 0 for finite x and NaN for inf / NaN: one vectorised test for all of a and b.
    Lane total = B.a[0];
    for (Index i = 1; i < n; ++i) total += B.a[std::size_t(i)];
    for (Index j = 0; j < m; ++j) total += B.b[std::size_t(j)];
    const Lane chk = total - total;
    for (int l = 0; l < Blk::W; ++l)
      if (active[l] > S(0) && !(chk[l] == S(0))) B.bad[l] = S(1);
  }
}

// T = diag(a) K diag(b) for the lanes in `active`; returns the relative L1 change in B.err.
template <class Blk>
void update_plan(Blk& B, const typename Blk::Lane& active) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Lane keep = S(1) - active;
  const Index n = B.n(), m = B.m();
  Lane num = Lane::Zero(), den = Lane::Zero();
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      const std::size_t k = std::size_t(i * m + j);
      const Lane t = B.a[std::size_t(i)] * B.K[k] * B.b[std::size_t(j)];
      num += (t - B.T[k]).abs();
      den += B.T[k].abs();
      B.T[k] = active * t + keep * B.T[k];
    }
  B.err = num / (den + S(1e-10));
}

template <class Blk>
typename Blk::Lane value(Blk& B, bool exact) {
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  node_cost(B);
  Lane v = Lane::Zero();
  for (Index k = 0; k < n * m; ++k) v += B.L[std::size_t(k)] * B.T[std::size_t(k)];
  if (!exact) return v;
  // Replace the uniform-marginal constant by the plan's own marginals r, c:
  //   sum_ik Cs_ik^2 r_i r_k + sum_jl Ct_jl^2 c_j c_l - (what L used: cs . r + ct . c).
  std::vector<Lane> r(static_cast<std::size_t>(n), Lane::Zero()), c(static_cast<std::size_t>(m), Lane::Zero());
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      r[std::size_t(i)] += B.T[std::size_t(i * m + j)];
      c[std::size_t(j)] += B.T[std::size_t(i * m + j)];
    }
  for (Index i = 0; i < n; ++i) {
    v -= B.cs[std::size_t(i)] * r[std::size_t(i)];
    for (Index k = 0; k < n; ++k) v += B.Cs[std::size_t(i * n + k)].square() * r[std::size_t(i)] * r[std::size_t(k)];
  }
  for (Index j = 0; j < m; ++j) {
    v -= B.ct[std::size_t(j)] * c[std::size_t(j)];
    for (Index l = 0; l < m; ++l) v += B.Ct[std::size_t(j * m + l)].square() * c[std::size_t(j)] * c[std::size_t(l)];
  }
  return v;
}

struct FlopModel {
  double cost, kern, sweep, plan, value;
  FlopModel(Index n, Index m, int W) {
    const double nm = double(n * m);
    cost = W * (2.0 * nm * double(n + m) + 3.0 * nm);
    kern = W * 3.0 * nm;
    sweep = W * (4.0 * nm + 4.0 * double(n) + 2.0 * double(m));
    plan = W * 5.0 * nm;
    value = cost + W * (2.0 * nm + 3.0 * double(n * n + m * m));
  }
};

// The log-domain version of the same algorithm, for one problem (Safe-mode fallback).
template <class S>
std::tuple<double, int, bool> solve_log_domain(const S* Cs, const S* Ct, Index n, Index m, const BatchedGWOptions& o) {
  using V = Eigen::ArrayXd;
  using Mx = Eigen::ArrayXXd;
  const double p = 1.0 / double(n), q = 1.0 / double(m), beta = o.beta;
  Mx A(n, n), Bm(m, m);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < n; ++k) A(i, k) = double(Cs[i * n + k]);
  for (Index j = 0; j < m; ++j)
    for (Index l = 0; l < m; ++l) Bm(j, l) = double(Ct[j * m + l]);
  const V cs = (A.square().rowwise().sum()) * p, ct = (Bm.square().rowwise().sum()) * q;
  Mx T = Mx::Constant(n, m, p * q);
  auto cost_of = [&](const Mx& P) {
    Mx Lc = (-2.0 * (A.matrix() * P.matrix() * Bm.matrix().transpose())).array();
    Lc.colwise() += cs;
    Lc.rowwise() += ct.transpose();
    return Lc;
  };
  auto lse = [](const V& x) {
    const double mx = x.maxCoeff();
    return std::isinf(mx) ? mx : mx + std::log((x - mx).exp().sum());
  };
  int it = 0;
  bool converged = false;
  for (; it < o.outer_iter; ++it) {
    const Mx Lc = cost_of(T);
    Mx logK = -Lc / beta;
    if (o.solver == BatchedSolver::Proximal)
      logK += (T > 0).select(T.log(), -std::numeric_limits<double>::infinity());
    V la = V::Constant(n, std::log(p)), lb(m);
    for (int s = 0; s < o.inner_iter; ++s) {
      for (Index j = 0; j < m; ++j) lb[j] = std::log(q) - lse(logK.col(j) + la);
      V la_new(n);
      for (Index i = 0; i < n; ++i) la_new[i] = std::log(p) - lse(logK.row(i).transpose() + lb);
      const double sh = std::max(la.maxCoeff(), la_new.maxCoeff());
      const double err = ((la_new - sh).exp() - (la - sh).exp()).abs().sum() / (la - sh).exp().sum();
      la = la_new;
      if (err <= o.inner_tol) break;
    }
    Mx Tn(n, m);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j) Tn(i, j) = std::exp(la[i] + logK(i, j) + lb[j]);
    const double err = (Tn - T).abs().sum() / (T.abs().sum() + 1e-10);
    T = Tn;
    if (err <= o.outer_tol) {
      ++it;
      converged = true;
      break;
    }
  }
  const Mx Lc = cost_of(T);
  double v = (Lc * T).sum();
  if (o.exact_value) {
    const V r = T.rowwise().sum(), c = T.colwise().sum().transpose();
    v += -(cs * r).sum() + (r.matrix().transpose() * A.square().matrix() * r.matrix()).value() - (ct * c).sum() +
         (c.matrix().transpose() * Bm.square().matrix() * c.matrix()).value();
  }
  return {v, it, converged};
}

template <class S, int N, int M>
void run_blocks(const Problems<S>& P, const BatchedGWOptions& o, bool reference, int threads, BatchedGWResult<S>& res,
                std::vector<char>& fallback, double& flops, Index& converged) {
  using Blk = Block<S, N, M>;
  constexpr int W = Blk::W;
  const Index n = P.src->n, m = P.tgt->n;
  const Index nblocks = (P.count + W - 1) / W;
  const FlopModel fm(n, m, W);
  if (o.stopping == BatchedStopping::PerProblem) {
    // Lanes are refilled as soon as their problem is done, so every SIMD lane keeps doing
    // useful work; each lane's arithmetic is independent of its neighbours, so the result of a
    // problem does not depend on how problems are packed or scheduled.
    std::atomic<Index> next{0};
#pragma omp parallel num_threads(threads) reduction(+ : flops, converged)
    {
      // Each lane runs its own problem at its own pace: a lane whose inner Sinkhorn loop has
      // stopped waits, and once half the lanes of a block wait (or none is sweeping) the
      // waiting lanes make their outer transition together (plan update, stopping test,
      // new node cost and kernel; finished problems are replaced by new ones). Every lane thus
      // executes exactly the operation sequence of its problem solved alone. Two blocks per
      // thread alternate so that one's division latency overlaps the other's work.
      constexpr int G = 2;
      using Lane = typename Blk::Lane;
      std::array<Blk, G> Bs;
      Index idx[G][W];
      Lane icount[G], wait[G], fresh[G];
      auto zero = [](auto& store) {
        for (auto& x : store) x.setZero();
      };
      auto refill = [&](int g, int l) {
        Blk& B = Bs[std::size_t(g)];
        const Index i = next.fetch_add(1);
        if (i < P.count) {
          load_lane(B, P, l, i);
          idx[g][l] = i;
          wait[g][l] = S(1);
          fresh[g][l] = S(1);
        } else {
          idx[g][l] = -1;
          B.valid[l] = S(0);
          B.outer_active[l] = S(0);
          wait[g][l] = S(0);
          fresh[g][l] = S(0);
        }
        B.inner_active[l] = S(0);
      };
      for (int g = 0; g < G; ++g) {
        Blk& B = Bs[std::size_t(g)];
        B.resize(n, m);
        // Lanes without a problem still compute: give them benign values.
        zero(B.Cs);
        zero(B.Ct);
        zero(B.K);
        zero(B.X);
        zero(B.L);
        zero(B.cs);
        zero(B.ct);
        for (auto& x : B.T) x.setConstant(S(1) / S(n * m));
        for (auto& x : B.a) x.setConstant(S(1) / S(n));
        for (auto& x : B.b) x.setConstant(S(1) / S(m));
        B.valid.setZero();
        B.outer_active.setZero();
        B.inner_active.setZero();
        B.bad.setZero();
        B.err.setZero();
        B.outer_count.setZero();
        icount[g].setZero();
        for (int l = 0; l < W; ++l) refill(g, l);
      }
      // Outer transition of the waiting lanes of block g.
      auto transition = [&](int g) {
        Blk& B = Bs[std::size_t(g)];
        const Lane upd = wait[g] - fresh[g];  // lanes that finished an inner loop
        if ((upd > S(0)).any()) {
          update_plan(B, upd);
          flops += fm.plan;
          B.outer_count += (upd > S(0)).template cast<int>();
          for (int l = 0; l < W; ++l) {
            if (upd[l] == S(0)) continue;
            const bool bad = !reference && B.bad[l] > S(0);
            const bool done = B.err[l] <= S(o.outer_tol);
            if (!bad && !done && B.outer_count[l] < o.outer_iter) continue;
            const Index i = idx[g][l];
            const double v = lane_value(B, l, o.exact_value);
            flops += fm.value / W;
            res.values[i] = S(v);
            res.outer_iterations[i] = B.outer_count[l];
            if (bad || !std::isfinite(v)) fallback[std::size_t(i)] = 1;
            else if (done) ++converged;
            refill(g, l);
          }
        }
        if (!(wait[g] > S(0)).any()) return;
        node_cost(B);
        kernel_masked(B, o, wait[g]);
        const Lane keep = S(1) - wait[g];
        for (auto& x : B.a) x = wait[g] * (S(1) / S(n)) + keep * x;
        flops += fm.cost + fm.kern;
        B.inner_active += wait[g];
        icount[g] *= keep;
        wait[g].setZero();
        fresh[g].setZero();
      };
      for (int g = 0; g < G; ++g) transition(g);
      for (;;) {
        bool live = false;
        for (int g = 0; g < G; ++g) {
          Blk& B = Bs[std::size_t(g)];
          int sweeping = int(B.inner_active.sum()), waiting = int(wait[g].sum());
          if (sweeping == 0 && waiting == 0) continue;
          live = true;
          if (sweeping > 0) {
            sweep(B, B.inner_active, reference);
            flops += fm.sweep;
            icount[g] += B.inner_active;
            const Lane cont = B.inner_active * gt_mask(B.err, S(o.inner_tol)) * lt_mask(icount[g], S(o.inner_iter));
            wait[g] += B.inner_active - cont;
            B.inner_active = cont;
            sweeping = int(cont.sum());
            waiting = int(wait[g].sum());
          }
          if (waiting > 0 && (sweeping == 0 || 2 * waiting >= W)) transition(g);
        }
        if (!live) break;
      }
    }
  } else {
    // Batch-wide stopping: all blocks advance together and stop when every problem is done.
    std::vector<Blk> blocks(static_cast<std::size_t>(nblocks));
    for (Index blk = 0; blk < nblocks; ++blk) {
      blocks[std::size_t(blk)].resize(n, m);
      load(blocks[std::size_t(blk)], P, blk * W);
    }
    int it = 0;
    bool outer_done = false;
    for (; it < o.outer_iter && !outer_done; ++it) {
#pragma omp parallel for num_threads(threads) schedule(static)
      for (Index blk = 0; blk < nblocks; ++blk) {
        auto& B = blocks[std::size_t(blk)];
        node_cost(B);
        kernel(B, o);
        for (auto& x : B.a) x.setConstant(S(1) / S(n));
      }
      flops += double(nblocks) * (fm.cost + fm.kern);
      for (int s = 0; s < o.inner_iter; ++s) {
        double worst = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : worst)
        for (Index blk = 0; blk < nblocks; ++blk) {
          auto& B = blocks[std::size_t(blk)];
          sweep(B, B.valid, reference);
          worst = std::max(worst, double((B.err * B.valid).maxCoeff()));
        }
        flops += double(nblocks) * fm.sweep;
        if (!(worst > o.inner_tol)) break;
      }
      double worst = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : worst)
      for (Index blk = 0; blk < nblocks; ++blk) {
        auto& B = blocks[std::size_t(blk)];
        update_plan(B, B.valid);
        worst = std::max(worst, double((B.err * B.valid).maxCoeff()));
      }
      flops += double(nblocks) * fm.plan;
      outer_done = !(worst > o.outer_tol);
    }
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : converged)
    for (Index blk = 0; blk < nblocks; ++blk) {
      auto& B = blocks[std::size_t(blk)];
      const auto v = value(B, o.exact_value);
      for (int l = 0; l < W; ++l) {
        if (B.valid[l] == S(0)) continue;
        const Index i = blk * W + l;
        res.values[i] = v[l];
        res.outer_iterations[i] = it;
        if (B.bad[l] > S(0) || !std::isfinite(double(v[l]))) fallback[std::size_t(i)] = 1;
        else if (outer_done) ++converged;
      }
    }
    flops += double(nblocks) * fm.value;
  }

}

template <class S>
BatchedGWResult<S> solve(const char* fn, const GraphBatch<S>& src, const GraphBatch<S>& tgt,
                         const std::vector<std::pair<Index, Index>>* pairs, const BatchedGWOptions& o_in) {
  o_in.validate();
  BatchedGWOptions o = o_in;
  const bool reference = o.numerics == BatchedNumerics::Reference;
  if (reference) o.exact_value = false;
  auto check_batch = [&](const GraphBatch<S>& g, const char* name) {
    if (g.count < 0) detail::throw_invalid_arg(fn, name, "has a negative count");
    if (g.count > 0 && !g.data) detail::throw_invalid_arg(fn, name, "has no data");
    if (g.n < 1 || g.n > 16)
      detail::throw_invalid_arg(fn, name, "must have between 1 and 16 nodes per graph, got " + std::to_string(g.n));
    for (Index k = 0; k < g.count * g.n * g.n; ++k)
      if (!std::isfinite(g.data[k]))
        detail::throw_invalid_arg(fn, name, "has a NaN or infinite entry in graph " + std::to_string(k / (g.n * g.n)));
  };
  check_batch(src, "sources");
  check_batch(tgt, "targets");
  Problems<S> P{&src, &tgt, pairs, pairs ? Index(pairs->size()) : src.count * tgt.count};
  if (pairs)
    for (std::size_t i = 0; i < pairs->size(); ++i) {
      const auto [s, t] = (*pairs)[i];
      if (s < 0 || s >= src.count || t < 0 || t >= tgt.count)
        detail::throw_invalid_arg(fn, "pairs", "entry " + std::to_string(i) + " refers to a graph out of range");
    }

  constexpr int W = lanes_for<S>();
  const Index n = src.n, m = tgt.n;
  BatchedGWResult<S> res;
  res.values.resize(P.count);
  res.outer_iterations.resize(P.count);
  const int threads =
      P.count >= o.parallel_min_problems ? (o.num_threads > 0 ? o.num_threads : omp_get_max_threads()) : 1;
  std::vector<char> fallback(static_cast<std::size_t>(P.count), 0);
  double flops = 0;
  Index converged = 0;
  // Compile-time sizes for the common small graphs (fully unrolled), runtime sizes otherwise.
  if (n == 4 && m == 4) run_blocks<S, 4, 4>(P, o, reference, threads, res, fallback, flops, converged);
  else if (n == 3 && m == 3) run_blocks<S, 3, 3>(P, o, reference, threads, res, fallback, flops, converged);
  else if (n == 5 && m == 5) run_blocks<S, 5, 5>(P, o, reference, threads, res, fallback, flops, converged);
  else run_blocks<S, 0, 0>(P, o, reference, threads, res, fallback, flops, converged);
  (void)W;

  // Problems whose kernel under- or overflowed: the same algorithm in the log domain.
  if (!reference) {
    for (Index i = 0; i < P.count; ++i) {
      if (!fallback[std::size_t(i)]) continue;
      const auto [s, t] = P.at(i);
      const auto [v, its, ok] = solve_log_domain(src.graph(s), tgt.graph(t), n, m, o);
      res.values[i] = S(v);
      res.outer_iterations[i] = its;
      ++res.log_domain_fallbacks;
      if (ok) ++converged;
    }
  }
  res.converged = converged;
  res.flops = flops;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %lld problems (%lld x %lld nodes), %lld converged, %lld log-domain fallbacks",
                fn, static_cast<long long>(P.count), static_cast<long long>(n), static_cast<long long>(m),
                static_cast<long long>(converged), static_cast<long long>(res.log_domain_fallbacks));
  res.message = buf;
  return res;
}

}  // namespace

BatchedGWResult<double> batched_gw_all_pairs(const GraphBatch<double>& s, const GraphBatch<double>& t,
                                             const BatchedGWOptions& o) {
  return solve<double>("batched_gw_all_pairs", s, t, nullptr, o);
}
BatchedGWResult<float> batched_gw_all_pairs(const GraphBatch<float>& s, const GraphBatch<float>& t,
                                            const BatchedGWOptions& o) {
  return solve<float>("batched_gw_all_pairs", s, t, nullptr, o);
}
BatchedGWResult<double> batched_gw(const GraphBatch<double>& s, const GraphBatch<double>& t,
                                   const std::vector<std::pair<Index, Index>>& pairs, const BatchedGWOptions& o) {
  return solve<double>("batched_gw", s, t, &pairs, o);
}
BatchedGWResult<float> batched_gw(const GraphBatch<float>& s, const GraphBatch<float>& t,
                                  const std::vector<std::pair<Index, Index>>& pairs, const BatchedGWOptions& o) {
  return solve<float>("batched_gw", s, t, &pairs, o);
}

}  // namespace gwot
