// barycenter (barycenter.hpp): iterative Bregman projections with POT's start, update and
// stopping rule.
#include "gwot/barycenter.hpp"

#include <cmath>

#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool BarycenterOptions::is_valid(std::string* why) const {
  return detail::option_at_least(why, "max_iter", max_iter, 1) &&
         detail::option_finite_nonnegative(why, "tol", tol);
}

void BarycenterOptions::validate() const { detail::validate_options("BarycenterOptions", *this); }

namespace {

/// exp(log(X) w): the weighted geometric mean of the columns of X.
template <class S>
Vector<S> geometric_bar(const Matrix<S>& X, const Vector<S>& w) {
  return (X.array().log().matrix() * w).array().exp().matrix();
}

/// sum_i std_l X(i, l) (population standard deviation over each row, as numpy's std).
template <class S>
double sum_row_std(const Matrix<S>& X) {
  double total = 0;
  const double k = double(X.cols());
  for (Index i = 0; i < X.rows(); ++i) {
    const double mean = double(X.row(i).sum()) / k;
    double var = 0;
    for (Index l = 0; l < X.cols(); ++l) var += (double(X(i, l)) - mean) * (double(X(i, l)) - mean);
    total += std::sqrt(var / k);
  }
  return total;
}

template <class S>
BarycenterResult<S> solve(MatrixCRef<S> A, MatrixCRef<S> M, double reg, VectorCRef<S> w_in, const BarycenterOptions& o) {
  const char* fn = "barycenter";
  o.validate();
  const Index n = A.rows(), k = A.cols();
  if (n == 0 || k == 0)
    detail::throw_invalid_arg(fn, "A", "is empty (" + std::to_string(n) + " x " + std::to_string(k) +
                                           "; one histogram per column)");
  if (M.rows() != n || M.cols() != n)
    detail::throw_invalid_arg(fn, "M", "is " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                                           " but A has " + std::to_string(n) + " rows (M must be n x n)");
  if (!(reg > 0 && std::isfinite(reg))) detail::throw_invalid_arg(fn, "reg", "must be finite and > 0");
  detail::require_finite(fn, "M", M);
  detail::require_nonnegative_finite(fn, "A", A);
  const double mass_tol = detail::mass_tolerance<S>(1e-6);
  for (Index l = 0; l < k; ++l) {
    const double s = double(A.col(l).sum());
    if (!(std::abs(s - 1.0) <= mass_tol))
      detail::throw_invalid_arg(fn, "A", "column " + std::to_string(l) + " sums to " + std::to_string(s) +
                                             ", not 1 (each column is a histogram)");
  }
  const Vector<S> w = detail::histogram_or_uniform<S>(fn, "weights", w_in, k, "the number of columns of A");
  if (const double s = double(w.sum()); !(std::abs(s - 1.0) <= mass_tol))
    detail::throw_invalid_arg(fn, "weights", "sums to " + std::to_string(s) + ", not 1");

  const Matrix<S> K = (M.array() * S(-1.0 / reg)).exp().matrix();
  // Start: U = 1, or POT's: UKv = K (A (/) colsum(K)), U = geometric mean of UKv's rows (/) UKv.
  const Vector<S> col_sums = K.colwise().sum().transpose();
  Matrix<S> UKv = K * (A.array().colwise() / col_sums.array()).matrix();
  Matrix<S> U = Matrix<S>::Ones(n, k);
  if (o.pot_start) {
    const Vector<S> gm = (UKv.array().log().rowwise().mean()).exp().matrix();
    U = (1.0 / UKv.array()).colwise() * gm.array();
  }
  Matrix<S> KU(n, k);

  BarycenterResult<S> r;
  r.status = Status::MaxIterations;
  Matrix<S> UKv_prev;
  for (int it = 0; it < o.max_iter; ++it) {
    UKv_prev = UKv;
    KU.noalias() = K * U;
    UKv = U.array() * (K * (A.array() / KU.array()).matrix()).array();
    const Vector<S> bar = geometric_bar(UKv, w);
    U = (U.array().colwise() * bar.array()) / UKv.array();
    r.iterations = it + 1;
    if (!UKv.allFinite() || !U.allFinite() || !bar.allFinite()) {
      UKv = UKv_prev;  // the barycenter of the last finite iterate
      r.status = Status::NumericalFailure;
      r.message = "numerical failure at iteration " + std::to_string(it) +
                  " (a non-finite scaling: reg is too small for exp(-M / reg), or a histogram has zeros "
                  "no other mass can reach)";
      break;
    }
    if (it % 10 == 1) {
      r.error = sum_row_std(UKv);
      if (r.error < o.tol) {
        r.status = Status::Converged;
        r.message = "converged after " + std::to_string(r.iterations) + " iterations (err " + std::to_string(r.error) + ")";
        break;
      }
    }
  }
  if (r.status == Status::MaxIterations)
    r.message = "max_iter reached before err < tol (err " + std::to_string(r.error) + ")";
  r.barycenter = geometric_bar(UKv, w);
  return r;
}

}  // namespace

BarycenterResult<double> barycenter(MatrixCRef<double> A, MatrixCRef<double> M, double reg, VectorCRef<double> w,
                                    const BarycenterOptions& options) {
  return solve<double>(A, M, reg, w, options);
}

BarycenterResult<float> barycenter(MatrixCRef<float> A, MatrixCRef<float> M, double reg, VectorCRef<float> w,
                                   const BarycenterOptions& options) {
  return solve<float>(A, M, reg, w, options);
}

}  // namespace gwot
