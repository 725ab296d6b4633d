// The inner loops of the Sinkhorn solvers: one pass over an n x m matrix each, rows split
// across OpenMP threads, columns accumulated in per-thread buffers and reduced at the end
// (so no thread writes another's memory and nothing is allocated per iteration).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "gwot/sinkhorn.hpp"
#include "gwot/types.hpp"

namespace gwot::detail {

/// Calls f(begin, end, thread) on contiguous row blocks, one per thread.
template <class F>
void for_row_blocks(Index n, int threads, F&& f) {
  if (threads <= 1) {
    f(Index(0), n, 0);
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    f(n * t / nt, n * (t + 1) / nt, t);
  }
}

/// One length-m buffer per thread for column sums (or maxima).
template <class S>
struct ColumnAccumulator {
  std::vector<Vector<S>> buf;
  ColumnAccumulator(Index m, int threads) : buf(std::size_t(std::max(threads, 1)), Vector<S>(m)) {}
  void fill(S value) {
    for (auto& x : buf) x.setConstant(value);
  }
  void sum_into(Vector<S>& out) const {
    out = buf[0];
    for (std::size_t t = 1; t < buf.size(); ++t) out += buf[t];
  }
  void max_into(Vector<S>& out) const {
    out = buf[0];
    for (std::size_t t = 1; t < buf.size(); ++t) out = out.cwiseMax(buf[t]);
  }
};

/// One length-m row buffer per thread.
template <class S>
struct LogRowScratch {
  std::vector<Eigen::Array<S, Eigen::Dynamic, 1>> buf;
  LogRowScratch(Index m, int threads) : buf(std::size_t(std::max(threads, 1)), Eigen::Array<S, Eigen::Dynamic, 1>(m)) {}
};

template <class S, class X, class B>
double marginal_error(const X& x, const B& b, MarginalNorm norm) {
  double e = 0;
  const Index m = b.size();
  switch (norm) {
    case MarginalNorm::L1:
      for (Index j = 0; j < m; ++j) e += std::abs(double(x[j]) - double(b[j]));
      return e;
    case MarginalNorm::L2: {
      double largest = 0;
      for (Index j = 0; j < m; ++j) {
        const double d = double(x[j]) - double(b[j]);
        e += d * d;
        largest = std::max(largest, std::abs(d));
      }
      // The squares of differences below 1e-154 underflow (weights of 1e-323 made every
      // error 0, so a zero plan "converged": found by fuzzing, docs/reliability.md) and those
      // above 1e154 overflow; then the norm is taken of the differences scaled by the largest.
      if ((e < std::numeric_limits<double>::min() || !std::isfinite(e)) && largest > 0 && std::isfinite(largest)) {
        e = 0;
        for (Index j = 0; j < m; ++j) {
          const double d = (double(x[j]) - double(b[j])) / largest;
          e += d * d;
        }
        return largest * std::sqrt(e);
      }
      return std::sqrt(e);
    }
    case MarginalNorm::Linf:
      for (Index j = 0; j < m; ++j) e = std::max(e, std::abs(double(x[j]) - double(b[j])));
      return e;
  }
  return e;
}

/// x <- exp(x) in place, with every result below the smallest normal number set to exactly 0
/// (equivalently: every argument below log(min normal)). Exact zeros matter: a subnormal or
/// clamped tiny value would silently replace an underflowed row by a uniform one instead of
/// reporting the failure, and +inf costs must give zero mass. The exp is Eigen's vectorised
/// one; the flush is a separate loop because Eigen 3.4 evaluates `select` one coefficient at a
/// time, which would call the scalar libm exp for every entry (about 3x slower).
template <class Arr>
void exp_flush_underflow(Arr&& x) {
  using S = typename std::decay_t<Arr>::Scalar;
  x = x.exp();
  const S tiny = std::numeric_limits<S>::min();
  const Index n = x.size();
  for (Index j = 0; j < n; ++j) {
    const S v = x.coeff(j);
    x.coeffRef(j) = v < tiny ? S(0) : v;
  }
}

/// The smallest and largest finite entries of M (+inf entries, which internal callers use for
/// a zero kernel entry, and NaN are skipped); min > max when there is none. Vectorised per
/// row; a row whose extremes are not finite is scanned entry by entry.
struct FiniteExtremes {
  double min = INFINITY, max = -INFINITY;
};
template <class S>
FiniteExtremes finite_extremes(const MatrixCRef<S>& M) {
  FiniteExtremes x;
  for (Index i = 0; i < M.rows(); ++i) {
    const auto row = M.row(i);
    const double lo = double(row.minCoeff()), hi = double(row.maxCoeff());
    if (std::isfinite(lo) && std::isfinite(hi)) {
      x.min = std::min(x.min, lo);
      x.max = std::max(x.max, hi);
      continue;
    }
    for (Index j = 0; j < M.cols(); ++j) {
      const double v = double(row[j]);
      if (std::isfinite(v)) {
        x.min = std::min(x.min, v);
        x.max = std::max(x.max, v);
      }
    }
  }
  return x;
}

/// K = exp(-(M - mmin) / reg), underflowed entries exactly 0 (see exp_flush_underflow).
template <class S>
void compute_kernel(const MatrixCRef<S>& M, S reg, S mmin, Matrix<S>& K, int threads) {
  const S scale = S(-1) / reg;
  for_row_blocks(M.rows(), threads, [&](Index b, Index e, int) {
    for (Index i = b; i < e; ++i) {
      auto Ki = K.row(i).array();
      Ki = (M.row(i).array() - mmin) * scale;
      exp_flush_underflow(Ki);
    }
  });
}

/// s = K^T u.
template <class S>
void kernel_transpose_product(const Matrix<S>& K, const Vector<S>& u, Vector<S>& s,
                              ColumnAccumulator<S>& acc, int threads) {
  acc.fill(S(0));
  for_row_blocks(K.rows(), threads, [&](Index b, Index e, int t) {
    auto& loc = acc.buf[std::size_t(t)];
    for (Index i = b; i < e; ++i)
      if (u[i] != S(0)) loc.noalias() += u[i] * K.row(i).transpose();
  });
  acc.sum_into(s);
}

/// The fused kernel iteration: u_i = a_i / (K v)_i for every row, and s = K^T u with the new
/// u, in one pass over K. Returns false when a row with positive mass has (K v)_i <= 0.
template <class S>
bool kernel_fused_pass(const Matrix<S>& K, const S* a, const Vector<S>& v, Vector<S>& u, Vector<S>& s,
                       ColumnAccumulator<S>& acc, int threads) {
  acc.fill(S(0));
  int bad = 0;
  for_row_blocks(K.rows(), threads, [&](Index b, Index e, int t) {
    auto& loc = acc.buf[std::size_t(t)];
    int my_bad = 0;
    // Two rows at a time: two independent memory streams keep more loads in flight, and the
    // accumulator is read and written once per pair of rows.
    Index i = b;
    for (; i + 1 < e; i += 2) {
      const auto K0 = K.row(i), K1 = K.row(i + 1);
      const S r0 = K0.dot(v.transpose()), r1 = K1.dot(v.transpose());
      const S u0 = a[i] == S(0) ? S(0) : a[i] / r0;
      const S u1 = a[i + 1] == S(0) ? S(0) : a[i + 1] / r1;
      if ((a[i] != S(0) && !(r0 > S(0))) || (a[i + 1] != S(0) && !(r1 > S(0)))) my_bad = 1;
      u[i] = u0;
      u[i + 1] = u1;
      loc.noalias() += u0 * K0.transpose() + u1 * K1.transpose();
    }
    for (; i < e; ++i) {
      if (a[i] == S(0)) {
        u[i] = S(0);
        continue;
      }
      const auto Ki = K.row(i);
      const S r = Ki.dot(v.transpose());
      if (!(r > S(0))) my_bad = 1;
      const S ui = a[i] / r;
      u[i] = ui;
      loc.noalias() += ui * Ki.transpose();
    }
    if (my_bad) {
#pragma omp atomic write
      bad = 1;
    }
  });
  acc.sum_into(s);
  return bad == 0;
}

/// The fused log-domain iteration: for each row, lu_i = log a_i - LSE_j(lv_j - M_ij / reg), and
/// s = column sums of the plan exp(lu_i + lv_j - M_ij / reg), with one exp per entry.
template <class S>
void log_fused_row_pass(const MatrixCRef<S>& M, S inv_reg, const S* a, const Vector<S>& log_a,
                        const Vector<S>& lv, Vector<S>& lu, Vector<S>& s, ColumnAccumulator<S>& acc,
                        LogRowScratch<S>& scratch, int threads) {
  acc.fill(S(0));
  for_row_blocks(M.rows(), threads, [&](Index b, Index e, int th) {
    auto& loc = acc.buf[std::size_t(th)];
    auto& t = scratch.buf[std::size_t(th)];
    for (Index i = b; i < e; ++i) {
      if (a[i] == S(0)) {
        lu[i] = -std::numeric_limits<S>::infinity();
        continue;
      }
      t = lv.array() - M.row(i).transpose().array() * inv_reg;
      const S mx = t.maxCoeff();
      t = (t - mx).exp();
      const S rs = t.sum();
      lu[i] = log_a[i] - mx - std::log(rs);
      loc.array() += (a[i] / rs) * t;
    }
  });
  acc.sum_into(s);
}

/// Exact column update lv_j = log b_j - LSE_i(lu_i - M_ij / reg), stabilised by column maxima.
template <class S>
void log_exact_column_update(const MatrixCRef<S>& M, S inv_reg, const Vector<S>& lu,
                             const Vector<S>& log_b, Vector<S>& lv, ColumnAccumulator<S>& acc,
                             int threads) {
  const Index m = M.cols();
  const S ninf = -std::numeric_limits<S>::infinity();
  Vector<S> cmax(m), csum(m);
  acc.fill(ninf);
  for_row_blocks(M.rows(), threads, [&](Index b, Index e, int th) {
    auto& loc = acc.buf[std::size_t(th)];
    for (Index i = b; i < e; ++i)
      if (lu[i] != ninf) loc.array() = loc.array().max(lu[i] - M.row(i).transpose().array() * inv_reg);
  });
  acc.max_into(cmax);
  acc.fill(S(0));
  for_row_blocks(M.rows(), threads, [&](Index b, Index e, int th) {
    auto& loc = acc.buf[std::size_t(th)];
    for (Index i = b; i < e; ++i)
      if (lu[i] != ninf)
        loc.array() += ((lu[i] - M.row(i).transpose().array() * inv_reg) - cmax.array()).exp();
  });
  acc.sum_into(csum);
  for (Index j = 0; j < m; ++j)
    lv[j] = std::isinf(log_b[j]) ? ninf : log_b[j] - (cmax[j] + std::log(csum[j]));
}

template <class S>
struct PlanSummary {
  double transport_cost = 0;  // <T, M>
  double potential_term = 0;  // sum_i r_i log_u_i + sum_j c_j log_v_j (= sum T log T + <T,M>/reg)
  Vector<S> rows;             // the plan's row sums (NaN / inf where a row has such entries)
  Vector<S> cols;             // its column sums over the rows of positive finite or inf sum
};

/// Fills *plan (when not null) row by row with row(i, t) (t: length-m scratch, zero for an
/// empty row) and returns the plan's summary; the single loop behind both plan builders.
template <class S, class RowFn>
PlanSummary<S> summarise_plan(const MatrixCRef<S>& M, const Vector<S>& lu, const Vector<S>& lv, Matrix<S>* plan,
                           int threads, bool with_cost, RowFn&& row) {
  const Index n = M.rows(), m = M.cols();
  ColumnAccumulator<S> acc(m, threads);
  LogRowScratch<S> scratch(m, threads);
  acc.fill(S(0));
  std::vector<double> cost(std::size_t(std::max(threads, 1)), 0.0), rowterm(cost.size(), 0.0);
  PlanSummary<S> s;
  s.rows.resize(n);
  for_row_blocks(n, threads, [&](Index b, Index e, int th) {
    auto& loc = acc.buf[std::size_t(th)];
    auto& t = scratch.buf[std::size_t(th)];
    double c = 0, rt = 0;
    for (Index i = b; i < e; ++i) {
      row(i, t);
      s.rows[i] = t.sum();
      const double r = double(s.rows[i]);
      if (r > 0) {
        rt += r * double(lu[i]);
        if (with_cost) c += double((t * M.row(i).transpose().array()).sum());
        loc.array() += t;
      }
      if (plan) plan->row(i) = t.matrix().transpose();
    }
    cost[std::size_t(th)] = c;
    rowterm[std::size_t(th)] = rt;
  });
  acc.sum_into(s.cols);
  if (!with_cost) s.transport_cost = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t t = 0; t < cost.size(); ++t) {
    if (with_cost) s.transport_cost += cost[t];
    s.potential_term += rowterm[t];
  }
  for (Index j = 0; j < m; ++j)
    if (s.cols[j] > 0) s.potential_term += double(s.cols[j]) * double(lv[j]);
  return s;
}

/// Forms T = exp(lu_i + lv_j - M_ij / reg) (into *plan when not null) and its summary.
template <class S>
PlanSummary<S> form_plan(const MatrixCRef<S>& M, S reg, const Vector<S>& lu, const Vector<S>& lv,
                      Matrix<S>* plan, int threads, bool with_cost = true) {
  const S inv_reg = S(1) / reg;
  const S ninf = -std::numeric_limits<S>::infinity();
  if (plan) plan->resize(M.rows(), M.cols());
  return summarise_plan(M, lu, lv, plan, threads, with_cost, [&](Index i, auto& t) {
    if (lu[i] == ninf) {
      t.setZero();
      return;
    }
    t = lu[i] + lv.array() - M.row(i).transpose().array() * inv_reg;
    // Exact zeros where the true entry underflows, so +inf costs give exactly zero mass and a
    // proximal step keeps the support.
    exp_flush_underflow(t);
  });
}

/// Kernel-mode plan T = diag(u) K diag(v) and its summary. K may alias *plan (scaled in place:
/// each row is read into the scratch before it is written).
template <class S>
PlanSummary<S> form_plan_kernel(const MatrixCRef<S>& M, const Matrix<S>& K, const Vector<S>& u, const Vector<S>& v,
                             const Vector<S>& lu, const Vector<S>& lv, Matrix<S>* plan, int threads,
                             bool with_cost = true) {
  if (plan && plan != &K) plan->resize(M.rows(), M.cols());
  return summarise_plan(M, lu, lv, plan, threads, with_cost,
                        [&](Index i, auto& t) { t = u[i] * K.row(i).transpose().array() * v.array(); });
}

}  // namespace gwot::detail
