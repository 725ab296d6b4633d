// The block kernels of the batched GW solver (included by batched.cpp only): a block of W
// problems stored lane-wise, loading problems into lanes, the node cost L = cs 1^T + 1 ct^T -
// 2 Cs T Ct^T, the kernel, one Sinkhorn sweep (Safe or Reference numerics), the plan update,
// the relative-change tests, the GW value of each lane's plan (block_values, the one value
// function of both stopping modes) and the flop model of the progress report.
#pragma once

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "batched_lanes.hpp"
#include "gwot/batched.hpp"

namespace gwot {
namespace {  // internal linkage, as when it was part of batched.cpp, its only includer

// ---------------------------------------------------------------------------------------------
// A block of W problems. N, M > 0 fix the graph sizes at compile time (fully unrolled loops,
// storage in std::array); N = M = 0 is the general runtime-sized version.
template <class S, int N = 0, int M = 0>
struct Block {
  using Scalar = S;
  static constexpr int W = lanes_for<S>();
  using Lane = typename SimdTypes<S>::V;
  template <int Size>
  using Store = std::conditional_t<(N > 0), std::array<Lane, std::size_t(Size > 0 ? Size : 1)>, std::vector<Lane>>;
  Index n_ = N, m_ = M;
  Store<N * N> Cs;
  Store<M * M> Ct;
  Store<N * M> T, K, X, L;
  Store<N> a, cs;
  Store<M> b, ct;
  Lane suma;      // sum_i a_i (the next sweep's |a|_1; a >= 0)
  Lane num, den;  // the last sweep's |a' - a|_1 and |a|_1 (or the last plan update's)
  Mask valid = 0, bad = 0;
  typename SimdTypes<S>::Int outer_count{};  // outer iterations of each lane's problem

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

// suma = a_0 + ... + a_{n-1} for every lane.
template <class Blk>
void sum_a(Blk& B) {
  typename Blk::Lane s = B.a[0];
  for (Index i = 1; i < B.n(); ++i) s += B.a[std::size_t(i)];
  B.suma = s;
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
  B.valid |= Mask(1) << l;
  B.bad &= ~(Mask(1) << l);
  B.outer_count[l] = 0;
}

// Loads problems [first, first + W) (padding with the first one, marked invalid).
template <class Blk>
void load(Blk& B, const Problems<typename Blk::Scalar>& P, Index first) {
  constexpr int W = Blk::W;
  B.valid = 0;
  B.bad = 0;
  for (int l = 0; l < W; ++l) load_lane(B, P, l, first + l < P.count ? first + l : first);
  B.valid = 0;
  for (int l = 0; l < W; ++l)
    if (first + l < P.count) B.valid |= Mask(1) << l;
}

// The value of every lane's plan T, GW(T) = sum_ik Cs_ik^2 r_i w_k + sum_jl Ct_jl^2 c_j w'_l
// - 2 <Cs T Ct^T, T>, with the plan's marginals r, c as w, w' (exact) or the uniform p, q
// (the reference formula).
template <class Blk>
typename Blk::Lane block_values(Blk& B, bool exact) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  const Lane p = splat<Lane>(S(1) / S(n)), q = splat<Lane>(S(1) / S(m)), zero = splat<Lane>(S(0));
  std::array<Lane, 16> r, c;
  for (Index i = 0; i < n; ++i) r[std::size_t(i)] = zero;
  for (Index j = 0; j < m; ++j) c[std::size_t(j)] = zero;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      r[std::size_t(i)] += B.T[std::size_t(i * m + j)];
      c[std::size_t(j)] += B.T[std::size_t(i * m + j)];
    }
  Lane v = zero;
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < n; ++k) {
      const Lane w = exact ? r[std::size_t(k)] : p;
      v += B.Cs[std::size_t(i * n + k)] * B.Cs[std::size_t(i * n + k)] * w * r[std::size_t(i)];
    }
  for (Index j = 0; j < m; ++j)
    for (Index k = 0; k < m; ++k) {
      const Lane w = exact ? c[std::size_t(k)] : q;
      v += B.Ct[std::size_t(j * m + k)] * B.Ct[std::size_t(j * m + k)] * w * c[std::size_t(j)];
    }
  // <Cs T Ct^T, T> with X = Cs T
  for (Index i = 0; i < n; ++i)
    for (Index l = 0; l < m; ++l) {
      Lane x = B.Cs[std::size_t(i * n)] * B.T[std::size_t(l)];
      for (Index k = 1; k < n; ++k) x += B.Cs[std::size_t(i * n + k)] * B.T[std::size_t(k * m + l)];
      B.X[std::size_t(i * m + l)] = x;
    }
  Lane cross = zero;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      Lane y = B.X[std::size_t(i * m)] * B.Ct[std::size_t(j * m)];
      for (Index l = 1; l < m; ++l) y += B.X[std::size_t(i * m + l)] * B.Ct[std::size_t(j * m + l)];
      cross += y * B.T[std::size_t(i * m + j)];
    }
  return v - S(2) * cross;
}

// L = cs 1^T + 1 ct^T - 2 Cs T Ct^T
template <class Blk>
void node_cost(Blk& B) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  for (Index i = 0; i < n; ++i)
    for (Index l = 0; l < m; ++l) {
      Lane x = B.Cs[std::size_t(i * n)] * B.T[std::size_t(l)];
      for (Index k = 1; k < n; ++k) x += B.Cs[std::size_t(i * n + k)] * B.T[std::size_t(k * m + l)];
      B.X[std::size_t(i * m + l)] = x;
    }
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      Lane y = B.X[std::size_t(i * m)] * B.Ct[std::size_t(j * m)];
      for (Index l = 1; l < m; ++l) y += B.X[std::size_t(i * m + l)] * B.Ct[std::size_t(j * m + l)];
      B.L[std::size_t(i * m + j)] = B.cs[std::size_t(i)] + B.ct[std::size_t(j)] - S(2) * y;
    }
}

// K = exp((shift - L) / beta) (.) T (Proximal; without T for Entropic) for the lanes in `mask`
// (the others keep their K); shift = the row minimum of L (Safe) or 0 (Reference). With
// `cap`, K is capped at the largest finite value.
template <class Blk>
void kernel(Blk& B, const BatchedGWOptions& o, Mask mask, bool cap) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  const S inv_beta = S(1) / S(o.beta);
  const bool prox = o.solver == BatchedSolver::Proximal;
  const Lane big = splat<Lane>(std::numeric_limits<S>::max());
  for (Index i = 0; i < n; ++i) {
    Lane shift = splat<Lane>(S(0));
    if (o.numerics == BatchedNumerics::Safe) {
      shift = B.L[std::size_t(i * m)];
      for (Index j = 1; j < m; ++j) shift = vmin(shift, B.L[std::size_t(i * m + j)]);
    }
    for (Index j = 0; j < m; ++j) {
      const std::size_t k = std::size_t(i * m + j);
      Lane kn = vexp(Lane((shift - B.L[k]) * inv_beta));
      if (prox) kn *= B.T[k];
      if (cap) kn = vmin(kn, big);
      B.K[k] = select(mask, kn, B.K[k]);
    }
  }
}

// One Sinkhorn sweep for the lanes in `active` (the others keep a and b):
//   b_j = q / (K^T a)_j,  a'_i = p / (K b)_i    (each divisor + 1e-10 with Reference),
// leaving num = |a' - a|_1 and den = |a|_1 (= the sum of a, since a >= 0) in the block, and
// suma = the sum of the new a. Safe: flags the active lanes whose a or b became non-finite.
template <bool Reference, class Blk>
__attribute__((always_inline)) inline void sweep(Blk& B, Mask active) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  const Lane p = splat<Lane>(S(1) / S(n)), q = splat<Lane>(S(1) / S(m));
  const S guard = S(1e-10);
  for (Index j = 0; j < m; ++j) {
    Lane s = B.K[std::size_t(j)] * B.a[0];
    for (Index i = 1; i < n; ++i) s += B.K[std::size_t(i * m + j)] * B.a[std::size_t(i)];
    if constexpr (Reference) s += guard;
    B.b[std::size_t(j)] = select_div(active, q, s, B.b[std::size_t(j)]);
  }
  auto a_new = [&](Index i) {
    Lane s = B.K[std::size_t(i * m)] * B.b[0];
    for (Index j = 1; j < m; ++j) s += B.K[std::size_t(i * m + j)] * B.b[std::size_t(j)];
    if constexpr (Reference) s += guard;
    return Lane(p / s);
  };
  Lane an = a_new(0);
  Lane num = vabs(Lane(an - B.a[0]));
  B.a[0] = select(active, an, B.a[0]);
  Lane sa = B.a[0];
  for (Index i = 1; i < n; ++i) {
    an = a_new(i);
    num += vabs(Lane(an - B.a[std::size_t(i)]));
    B.a[std::size_t(i)] = select(active, an, B.a[std::size_t(i)]);
    sa += B.a[std::size_t(i)];
  }
  B.num = num;
  B.den = B.suma;
  B.suma = sa;
  if constexpr (!Reference) {
    // x - x is 0 for finite x and NaN for inf / NaN: one vectorised test for all of a and b.
    Lane total = sa;
    for (Index j = 0; j < m; ++j) total += B.b[std::size_t(j)];
    B.bad |= active & ~is_zero(Lane(total - total));
  }
}

// sweep() on G blocks at once, their operations interleaved: a block's sweep is a chain of
// dependent sums and divisions (latency-bound alone), and G independent chains side by side
// keep the divider busy. Each lane's arithmetic is exactly sweep()'s, in the same order.
// Full: every lane of the G blocks holds a problem (no selects needed).
template <bool Reference, int G, bool Full, class Blk>
__attribute__((always_inline)) inline void sweep_group(Blk* const* Bs) {
  using S = typename Blk::Scalar;
  using Lane = typename Blk::Lane;
  const Index n = Bs[0]->n(), m = Bs[0]->m();
  const Lane p = splat<Lane>(S(1) / S(n)), q = splat<Lane>(S(1) / S(m));
  const S guard = S(1e-10);
  for (Index j = 0; j < m; ++j) {
    Lane s[G];
    for (int g = 0; g < G; ++g) s[g] = Bs[g]->K[std::size_t(j)] * Bs[g]->a[0];
    for (Index i = 1; i < n; ++i)
      for (int g = 0; g < G; ++g) s[g] += Bs[g]->K[std::size_t(i * m + j)] * Bs[g]->a[std::size_t(i)];
    for (int g = 0; g < G; ++g) {
      if constexpr (Reference) s[g] += guard;
      if constexpr (Full) Bs[g]->b[std::size_t(j)] = q / s[g];
      else Bs[g]->b[std::size_t(j)] = select_div(Bs[g]->valid, q, s[g], Bs[g]->b[std::size_t(j)]);
    }
  }
  Lane num[G], sa[G];
  for (Index i = 0; i < n; ++i) {
    Lane s[G];
    for (int g = 0; g < G; ++g) s[g] = Bs[g]->K[std::size_t(i * m)] * Bs[g]->b[0];
    for (Index j = 1; j < m; ++j)
      for (int g = 0; g < G; ++g) s[g] += Bs[g]->K[std::size_t(i * m + j)] * Bs[g]->b[std::size_t(j)];
    for (int g = 0; g < G; ++g) {
      Blk& B = *Bs[g];
      if constexpr (Reference) s[g] += guard;
      const Lane an = p / s[g];
      const Lane d = vabs(Lane(an - B.a[std::size_t(i)]));
      num[g] = i == 0 ? d : Lane(num[g] + d);
      if constexpr (Full) B.a[std::size_t(i)] = an;
      else B.a[std::size_t(i)] = select(B.valid, an, B.a[std::size_t(i)]);
      sa[g] = i == 0 ? B.a[0] : Lane(sa[g] + B.a[std::size_t(i)]);
    }
  }
  for (int g = 0; g < G; ++g) {
    Blk& B = *Bs[g];
    B.num = num[g];
    B.den = B.suma;
    B.suma = sa[g];
    if constexpr (!Reference) {
      Lane total = sa[g];
      for (Index j = 0; j < m; ++j) total += B.b[std::size_t(j)];
      B.bad |= B.valid & ~is_zero(Lane(total - total));
    }
  }
}

// Relative-change tests, lanes in `lanes` only: num / (den + 1e-10) > tol (above) or <= tol
// (within), decided without the division as num > tol (den + 1e-10) or num <= tol (den + 1e-10):
// the same decisions but for a ratio within rounding of tol. NaN is neither above nor within.
// Where t = tol (den + 1e-10) is not finite (den = inf or NaN, or an overflow), "above" is
// false like the ratio's test (the ratio is then 0, NaN, or below tol), while "within" can
// differ (num <= inf, or tol = 0 and den = inf): there the ratio itself decides.
template <class Lane>
Mask above_tol(const Lane& num, const Lane& den, ScalarOf<Lane> tol, Mask lanes) {
  using S = ScalarOf<Lane>;
  return greater(num, Lane((den + S(1e-10)) * tol)) & lanes;
}
template <class Lane>
Mask within_tol(const Lane& num, const Lane& den, ScalarOf<Lane> tol, Mask lanes) {
  using S = ScalarOf<Lane>;
  const Lane d = den + S(1e-10);
  const Lane t = d * tol;
  Mask m = at_most(num, t) & lanes;
  const Mask odd = lanes & ~at_most(t, splat<Lane>(std::numeric_limits<S>::max()));
  if (odd) [[unlikely]]
    m = (m & ~odd) | (at_most(Lane(num / d), splat<Lane>(tol)) & odd);
  return m;
}

template <class Lane>
Lane relative(const Lane& num, const Lane& den) {
  return num / (den + ScalarOf<Lane>(1e-10));
}

// The lanes ratio_above compares with to decide "ratio > tol" as a comparison in double
// would: t, the largest S at or below tol (no S lies strictly between t and tol), and the next
// S above t.
template <class Lane>
std::pair<Lane, Lane> tolerance_threshold(double tol) {
  using S = ScalarOf<Lane>;
  S t = S(tol);
  if (double(t) > tol) t = std::nextafter(t, -std::numeric_limits<S>::infinity());
  return {splat<Lane>(t), splat<Lane>(std::nextafter(t, std::numeric_limits<S>::infinity()))};
}

// Lanes (of `lanes`) where relative(num, den) > t, exactly as that division and compare decide,
// with the division only for lanes near the threshold. With d = den + 1e-10 positive and
// finite: num - t d < 0 (one rounding, so the sign is exact) means num / d < t, which rounds to
// at most t; num - t_next d > 0 (t_next: the next value above t) means num / d > t_next, which
// rounds to at least t_next. Lanes that are neither (within an ulp of t, a zero or NaN
// residual, d not positive and finite) are decided by the division itself.
template <class Lane>
__attribute__((always_inline)) inline Mask ratio_above(const Lane& num, const Lane& den, const Lane& t, const Lane& t_next, Mask lanes) {
  using S = ScalarOf<Lane>;
  const Lane d = den + S(1e-10), zero = splat<Lane>(S(0));
  const Mask ok = greater(d, zero) & greater(splat<Lane>(std::numeric_limits<S>::max()), d);
  const Mask below = greater(zero, fnmadd(t, d, num)) & ok;
  const Mask above = greater(fnmadd(t_next, d, num), zero) & ok;
  const Mask open = lanes & ~(below | above);
  if (open) [[unlikely]]
    return (above & lanes) | (greater(Lane(num / d), t) & open);
  return above & lanes;
}

// T = diag(a) K diag(b) for the lanes in `active`; leaves |T - T0|_1 and |T0|_1 (T0 >= 0) in
// num and den. T0 is the plan before the step: B.T itself, or a copy of it (batch-wide
// stopping keeps one in B.L, free once the kernel is formed, so that a step can be redone).
template <class Blk, class Store>
void update_plan(Blk& B, Mask active, const Store& T0) {
  using Lane = typename Blk::Lane;
  const Index n = B.n(), m = B.m();
  Lane num = splat<Lane>(0), den = splat<Lane>(0);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      const std::size_t k = std::size_t(i * m + j);
      const Lane t = B.a[std::size_t(i)] * B.K[k] * B.b[std::size_t(j)];
      const Lane t0 = T0[k];
      const Lane d = vabs(Lane(t - t0));
      num = k == 0 ? d : Lane(num + d);
      den = k == 0 ? t0 : Lane(den + t0);
      B.T[k] = select(active, t, B.T[k]);
    }
  B.num = num;
  B.den = den;
}
template <class Blk>
void update_plan(Blk& B, Mask active) {
  update_plan(B, active, B.T);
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

}  // namespace
}  // namespace gwot
