// sinkhorn_unbalanced (unbalanced.hpp): the generalised Sinkhorn scaling with POT's start,
// stopping rule and numerical-failure rule.
#include "gwot/unbalanced.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool UnbalancedOptions::is_valid(std::string* why) const {
  return detail::option_at_least(why, "max_iter", max_iter, 1) &&
         detail::option_finite_nonnegative(why, "tol", tol) &&
         detail::option_at_least(why, "num_threads", num_threads, 0, "0 = OpenMP's default") &&
         detail::option_at_least(why, "parallel_min_entries", parallel_min_entries, 0);
}

void UnbalancedOptions::validate() const { detail::validate_options("UnbalancedOptions", *this); }

namespace {

/// The rows [first, second) of n that thread t of T works on: even blocks, in order.
inline std::pair<Index, Index> row_block(Index n, Index t, Index T) { return {n * t / T, n * (t + 1) / T}; }

/// One iteration's two products in a single pass over K (row-major), which is what bounds the
/// iteration once K leaves the caches (2000 x 2000 doubles: 32 MB): for each row i, (K v)_i,
/// then u_i = (a_i / (K v)_i)^phi, then u_i K(i, :) added into the thread's row of `partial`
/// while the row is still in cache. Ktu = the sum of the threads' rows (K^T u).
template <class S>
void fused_pass(const Matrix<S>& K, const Vector<S>& a, double phi, const Vector<S>& v, Vector<S>& u,
                Vector<S>& Ktu, int threads, Matrix<S>& partial) {
  const Index n = K.rows(), m = K.cols();
  partial.setZero(threads, m);
#pragma omp parallel num_threads(threads)
  {
    const auto [r0, r1] = row_block(n, omp_get_thread_num(), omp_get_num_threads());
    auto acc = partial.row(omp_get_thread_num());
    for (Index i = r0; i < r1; ++i) {
      const auto row = K.row(i);
      u[i] = S(std::pow(double(a[i]) / double(row.dot(v)), phi));
      acc.noalias() += u[i] * row;
    }
  }
  Ktu = partial.colwise().sum().transpose();
}

template <class S>
double relative_change(const Vector<S>& now, const Vector<S>& before) {
  const double scale = std::max({double(now.cwiseAbs().maxCoeff()), double(before.cwiseAbs().maxCoeff()), 1.0});
  return double((now - before).cwiseAbs().maxCoeff()) / scale;
}

/// Generalised KL(x | y) = sum x log(x / y) - x + y, with 0 log 0 = 0.
double kl(const Vector<double>& x, const Vector<double>& y) {
  double s = 0;
  for (Index i = 0; i < x.size(); ++i) {
    if (x[i] > 0) s += x[i] * std::log(x[i] / y[i]);
    s += y[i] - x[i];
  }
  return s;
}

template <class S>
UnbalancedResult<S> solve(VectorCRef<S> a_in, VectorCRef<S> b_in, MatrixCRef<S> M, double reg, double reg_m,
                          const UnbalancedOptions& o) {
  const char* fn = "sinkhorn_unbalanced";
  o.validate();
  const Index n = M.rows(), m = M.cols();
  if (n == 0 || m == 0)
    detail::throw_invalid_arg(fn, "M", "is empty (" + std::to_string(n) + " x " + std::to_string(m) + ")");
  if (!(reg > 0 && std::isfinite(reg))) detail::throw_invalid_arg(fn, "reg", "must be finite and > 0");
  if (!(reg_m > 0 && std::isfinite(reg_m)))
    detail::throw_invalid_arg(fn, "reg_m", "must be finite and > 0 (for exact marginals use sinkhorn)");
  detail::require_finite(fn, "M", M);
  const Vector<S> a = detail::histogram_or_uniform<S>(fn, "a", a_in, n, "the number of rows of M");
  const Vector<S> b = detail::histogram_or_uniform<S>(fn, "b", b_in, m, "the number of columns of M");
  const int threads = n * m >= o.parallel_min_entries ? (o.num_threads > 0 ? o.num_threads : omp_get_max_threads()) : 1;

  // K = exp(-M / reg) by Eigen's vectorised exp, a block of rows per thread.
  Matrix<S> K(n, m);
  const S minus_inv_reg = S(-1.0 / reg);
#pragma omp parallel num_threads(threads)
  {
    const auto [r0, r1] = row_block(n, omp_get_thread_num(), omp_get_num_threads());
    if (r1 > r0) K.middleRows(r0, r1 - r0) = (M.middleRows(r0, r1 - r0).array() * minus_inv_reg).exp().matrix();
  }
  const double phi = reg_m / (reg_m + reg);

  UnbalancedResult<S> r;
  Vector<S> u = Vector<S>::Constant(n, S(1.0 / double(n))), v = Vector<S>::Constant(m, S(1.0 / double(m)));
  Vector<S> Ktu(m), u_prev, v_prev;
  Matrix<S> partial;
  r.status = Status::MaxIterations;
  for (int it = 0; it < o.max_iter; ++it) {
    u_prev = u;
    v_prev = v;
    fused_pass(K, a, phi, v, u, Ktu, threads, partial);
    for (Index j = 0; j < m; ++j) v[j] = S(std::pow(double(b[j]) / double(Ktu[j]), phi));
    r.iterations = it + 1;
    if ((Ktu.array() == S(0)).any() || !u.allFinite() || !v.allFinite()) {
      u = u_prev;
      v = v_prev;
      r.status = Status::NumericalFailure;
      r.message = "numerical failure at iteration " + std::to_string(it) +
                  " (a zero in K^T u or a non-finite scaling: reg is too small for exp(-M / reg)); "
                  "the previous iterate is returned";
      break;
    }
    r.error = 0.5 * (relative_change(u, u_prev) + relative_change(v, v_prev));
    if (r.error < o.tol) {
      r.status = Status::Converged;
      r.message = "converged";
      break;
    }
  }
  if (r.status == Status::MaxIterations)
    r.message = "max_iter reached before err < tol (err " + std::to_string(r.error) + ")";

  // T = diag(u) K diag(v) in one parallel pass: its rows, columns (per thread) and <T, M>.
  // Where T > 0, log T = log u_i - M_ij / reg + log v_j, so the entropy needs no log per entry.
  Vector<double> rows(n);
  Matrix<double> cols_partial = Matrix<double>::Zero(threads, m);
  double cost = 0;
  if (o.compute_plan) r.plan.resize(n, m);
  const Vector<double> vd = v.template cast<double>();
#pragma omp parallel num_threads(threads) reduction(+ : cost)
  {
    const auto [r0, r1] = row_block(n, omp_get_thread_num(), omp_get_num_threads());
    auto cols_t = cols_partial.row(omp_get_thread_num());
    Eigen::Array<double, 1, Eigen::Dynamic> row(m);
    for (Index i = r0; i < r1; ++i) {
      row = double(u[i]) * K.row(i).template cast<double>().array() * vd.transpose().array();
      if (o.compute_plan) r.plan.row(i) = row.template cast<S>().matrix();
      rows[i] = row.sum();
      cols_t += row.matrix();
      cost += (row * M.row(i).template cast<double>().array()).sum();
    }
  }
  const Vector<double> cols = cols_partial.colwise().sum().transpose();
  const auto sum_x_log = [](const Vector<double>& mass, const Vector<S>& scaling) {
    double s_ = 0;
    for (Index k = 0; k < mass.size(); ++k)
      if (mass[k] > 0) s_ += mass[k] * std::log(double(scaling[k]));
    return s_;
  };
  r.transport_cost = cost;
  r.mass = rows.sum();
  const double entropy = sum_x_log(rows, u) + sum_x_log(cols, v) - cost / reg - r.mass;  // sum T (log T - 1)
  r.objective = cost + reg * entropy + reg_m * (kl(rows, a.template cast<double>()) + kl(cols, b.template cast<double>()));
  r.log_u = (u.template cast<double>().array() + 1e-300).log().template cast<S>().matrix();
  r.log_v = (v.template cast<double>().array() + 1e-300).log().template cast<S>().matrix();
  return r;
}

}  // namespace

UnbalancedResult<double> sinkhorn_unbalanced(VectorCRef<double> a, VectorCRef<double> b, MatrixCRef<double> M,
                                             double reg, double reg_m, const UnbalancedOptions& options) {
  return solve<double>(a, b, M, reg, reg_m, options);
}

UnbalancedResult<float> sinkhorn_unbalanced(VectorCRef<float> a, VectorCRef<float> b, MatrixCRef<float> M,
                                            double reg, double reg_m, const UnbalancedOptions& options) {
  return solve<float>(a, b, M, reg, reg_m, options);
}

}  // namespace gwot
