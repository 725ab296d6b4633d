// pairwise_distances (distance.hpp): the metric formulas, the undefined cases named, and the
// matrix-product form of the Euclidean distances for many coordinates.
#include "gwot/distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

namespace {

constexpr std::array<Metric, 10> kMetrics = {Metric::SqEuclidean, Metric::Euclidean, Metric::Cityblock,
                                            Metric::Chebyshev,   Metric::Minkowski, Metric::Cosine,
                                            Metric::Correlation, Metric::Canberra,  Metric::BrayCurtis,
                                            Metric::Hamming};

/// From this many coordinates the Euclidean distances go through one matrix product.
constexpr Index kProductFromCoordinates = 48;

// The row-wise quantity the cosine and correlation distances divide by; a row where it is 0
// has no such distance.
[[noreturn]] void undefined_row(const char* arg, Index row, const char* why) {
  detail::throw_invalid_arg("pairwise_distances", arg,
                            "row " + std::to_string(row) + " " + why);
}

// |x - y|^p, with small integer exponents by multiplication (pow is the cost of the loop).
inline double power(double d, double p) {
  if (p == 1.0) return d;
  if (p == 2.0) return d * d;
  if (p == 3.0) return d * d * d;
  return std::pow(d, p);
}

// The metrics computed coordinate by coordinate, one instantiation per metric so that the
// inner loop has no branch on it. For each row x of A, a whole row of D is accumulated one
// coordinate at a time against B transposed (the loop over j is contiguous and vectorises,
// and each D(i, j) still sums its coordinates in order k = 0, 1, ...). BrayCurtis gives NaN
// where sum_k |x_k + y_k| = 0.
template <Metric M>
Matrix<double> direct_t(const Matrix<double>& A, const Matrix<double>& B, const DistanceOptions& o) {
  const Index n = A.rows(), m = B.rows(), d = A.cols();
  const Matrix<double> Bt = B.transpose();  // d x m
  Matrix<double> D(n, m);
  const double* w = o.w.size() ? o.w.data() : nullptr;
  const double p = o.p;
#pragma omp parallel for schedule(static) if (n * m * d >= (1 << 16))
  for (Index i = 0; i < n; ++i) {
    double* s = D.row(i).data();
    std::vector<double> t_row(M == Metric::BrayCurtis ? std::size_t(m) : 0);
    double* t = t_row.data();
    std::fill(s, s + m, 0.0);
    for (Index k = 0; k < d; ++k) {
      const double xk = A(i, k), wk = w ? w[k] : 1.0;
      const double* y = Bt.row(k).data();
      for (Index j = 0; j < m; ++j) {
        const double diff = std::abs(xk - y[j]);
        if constexpr (M == Metric::SqEuclidean || M == Metric::Euclidean) s[j] += diff * diff;
        if constexpr (M == Metric::Cityblock) s[j] += diff;
        if constexpr (M == Metric::Chebyshev) s[j] = s[j] < diff ? diff : s[j];
        if constexpr (M == Metric::Minkowski) s[j] += w ? wk * power(diff, p) : power(diff, p);
        if constexpr (M == Metric::Canberra) {
          const double den = std::abs(xk) + std::abs(y[j]);
          s[j] += den > 0 ? diff / den : 0.0;
        }
        if constexpr (M == Metric::BrayCurtis) s[j] += diff, t[j] += std::abs(xk + y[j]);
        if constexpr (M == Metric::Hamming) s[j] += (xk != y[j]) ? 1.0 : 0.0;
      }
    }
    for (Index j = 0; j < m; ++j) {
      if constexpr (M == Metric::Euclidean) s[j] = std::sqrt(s[j]);
      if constexpr (M == Metric::Minkowski) s[j] = p == 1.0 ? s[j] : std::pow(s[j], 1.0 / p);
      if constexpr (M == Metric::BrayCurtis) s[j] = t[j] > 0 ? s[j] / t[j] : std::numeric_limits<double>::quiet_NaN();
      if constexpr (M == Metric::Hamming) s[j] /= double(d);
    }
  }
  return D;
}

Matrix<double> direct(const Matrix<double>& A, const Matrix<double>& B, const DistanceOptions& o) {
  switch (o.metric) {
    case Metric::SqEuclidean: return direct_t<Metric::SqEuclidean>(A, B, o);
    case Metric::Euclidean: return direct_t<Metric::Euclidean>(A, B, o);
    case Metric::Cityblock: return direct_t<Metric::Cityblock>(A, B, o);
    case Metric::Chebyshev: return direct_t<Metric::Chebyshev>(A, B, o);
    case Metric::Minkowski: return direct_t<Metric::Minkowski>(A, B, o);
    case Metric::Canberra: return direct_t<Metric::Canberra>(A, B, o);
    case Metric::BrayCurtis: return direct_t<Metric::BrayCurtis>(A, B, o);
    case Metric::Hamming: return direct_t<Metric::Hamming>(A, B, o);
    case Metric::Cosine:
    case Metric::Correlation: break;  // by products, not here
  }
  detail::throw_invalid("pairwise_distances", "internal: no direct formula for metric '" +
                                                  std::string(to_string(o.metric)) + "'");
}

// |x|^2 + |y|^2 - 2 x.y, clipped at 0, as POT's euclidean_distances: one product, then one
// pass over D.
Matrix<double> by_product(const Matrix<double>& A, const Matrix<double>& B, bool squared) {
  const Vector<double> aa = A.rowwise().squaredNorm(), bb = B.rowwise().squaredNorm();
  Matrix<double> D(A.rows(), B.rows());
  D.noalias() = A * B.transpose();
  const Index n = D.rows(), m = D.cols();
#pragma omp parallel for schedule(static) if (n * m >= (1 << 16))
  for (Index i = 0; i < n; ++i) {
    double* r = D.row(i).data();
    for (Index j = 0; j < m; ++j) {
      const double v = std::max(aa[i] + bb[j] - 2.0 * r[j], 0.0);
      r[j] = squared ? v : std::sqrt(v);
    }
  }
  return D;
}

// 1 - x.y / (|x| |y|) of rows already centred for the correlation distance.
Matrix<double> cosine(const Matrix<double>& A, const Matrix<double>& B) {
  Vector<double> na = A.rowwise().norm(), nb = B.rowwise().norm();
  for (Index i = 0; i < na.size(); ++i)
    if (!(na[i] > 0)) undefined_row("X1", i, "is zero: its cosine distance is undefined");
  for (Index j = 0; j < nb.size(); ++j)
    if (!(nb[j] > 0)) undefined_row("X2", j, "is zero: its cosine distance is undefined");
  Matrix<double> D = A * B.transpose();
  D.array().colwise() /= na.array();
  D.array().rowwise() /= nb.transpose().array();
  return (1.0 - D.array()).cwiseMax(0.0).cwiseMin(2.0).matrix();
}

template <class S>
Matrix<double> distances(MatrixCRef<S> X1, MatrixCRef<S> X2, const DistanceOptions& o) {
  const char* fn = "pairwise_distances";
  o.validate();
  if (X1.cols() != X2.cols())
    detail::throw_invalid_arg(fn, "X2", "has " + std::to_string(X2.cols()) + " columns, X1 has " +
                                            std::to_string(X1.cols()) + " (one coordinate per column)");
  if (X1.cols() == 0) detail::throw_invalid_arg(fn, "X1", "has no columns (points need at least one coordinate)");
  detail::require_finite(fn, "X1", X1);
  detail::require_finite(fn, "X2", X2);
  if (o.w.size() && o.w.size() != X1.cols())
    detail::throw_invalid_arg(fn, "w", "has " + std::to_string(o.w.size()) + " entries for " +
                                           std::to_string(X1.cols()) + " coordinates");
  Matrix<double> A = X1.template cast<double>(), B = X2.template cast<double>();
  switch (o.metric) {
    case Metric::SqEuclidean:
    case Metric::Euclidean:
      if (A.cols() >= kProductFromCoordinates) return by_product(A, B, o.metric == Metric::SqEuclidean);
      return direct(A, B, o);
    case Metric::Cosine: return cosine(A, B);
    case Metric::Correlation: {
      A.colwise() -= A.rowwise().mean();
      B.colwise() -= B.rowwise().mean();
      for (Index i = 0; i < A.rows(); ++i)
        if (A.row(i).squaredNorm() == 0) undefined_row("X1", i, "is constant: its correlation distance is undefined");
      for (Index j = 0; j < B.rows(); ++j)
        if (B.row(j).squaredNorm() == 0) undefined_row("X2", j, "is constant: its correlation distance is undefined");
      return cosine(A, B);
    }
    case Metric::BrayCurtis: {
      Matrix<double> D = direct(A, B, o);  // NaN where sum_k |x_k + y_k| = 0
      for (Index i = 0; i < D.rows(); ++i)
        for (Index j = 0; j < D.cols(); ++j)
          if (std::isnan(D(i, j)))
            detail::throw_invalid_arg(fn, "X1", "row " + std::to_string(i) + " and X2 row " + std::to_string(j) +
                                                    " sum to zero in every coordinate: their Bray-Curtis distance is undefined");
      return D;
    }
    default: return direct(A, B, o);
  }
}

}  // namespace

Metric metric_from_string(std::string_view name) {
  std::string known;
  for (const Metric metric : kMetrics) {
    if (to_string(metric) == name) return metric;
    known += (known.empty() ? "" : ", ") + std::string(to_string(metric));
  }
  detail::throw_invalid("metric_from_string", "unknown metric '" + std::string(name) + "' (known: " + known + ")");
}

bool DistanceOptions::is_valid(std::string* why) const {
  if (!detail::option_finite_positive(why, "p", p)) return false;
  if (w.size() && metric != Metric::Minkowski)
    return detail::invalid_option(why, "w (coordinate weights) is used by metric 'minkowski' only, not '" +
                                           std::string(to_string(metric)) + "'");
  for (Index k = 0; k < w.size(); ++k)
    if (!(w[k] >= 0 && std::isfinite(w[k])))
      return detail::invalid_option(why, "w[" + std::to_string(k) + "] must be finite and >= 0");
  return true;
}

void DistanceOptions::validate() const { detail::validate_options("DistanceOptions", *this); }

Matrix<double> pairwise_distances(MatrixCRef<double> X1, MatrixCRef<double> X2, const DistanceOptions& o) {
  return distances<double>(X1, X2, o);
}

Matrix<float> pairwise_distances(MatrixCRef<float> X1, MatrixCRef<float> X2, const DistanceOptions& o) {
  return distances<float>(X1, X2, o).cast<float>();
}

}  // namespace gwot
