// Pairwise distances between the rows of two point sets: the cost matrices of OT between
// empirical measures (POT's ot.dist, SciPy's scipy.spatial.distance.cdist).
//
// D(i, j) = d(X1.row(i), X2.row(j)) for X1 (n x d) and X2 (m x d). O(n m d). The squared and
// plain Euclidean distances of many coordinates (d >= 48) are computed as POT does,
// |x|^2 + |y|^2 - 2 x.y through one matrix product clipped at 0 (fast; it loses digits for
// points much closer than their norms); fewer coordinates take the direct sum of squared
// differences. Every other metric is the direct formula, accumulated in double.
#pragma once

#include <string>
#include <string_view>

#include "gwot/types.hpp"

namespace gwot {

/// The metrics of pairwise_distances, spelled as SciPy and POT spell them (to_string).
enum class Metric {
  SqEuclidean,  ///< sum_k (x_k - y_k)^2 (POT's default)
  Euclidean,    ///< sqrt(sum_k (x_k - y_k)^2)
  Cityblock,    ///< sum_k |x_k - y_k|
  Chebyshev,    ///< max_k |x_k - y_k|
  Minkowski,    ///< (sum_k w_k |x_k - y_k|^p)^(1/p), w = 1 unless given
  Cosine,       ///< 1 - x.y / (|x| |y|), clipped to [0, 2]; undefined for a zero row
  Correlation,  ///< the cosine distance of the centred rows; undefined for a constant row
  Canberra,     ///< sum_k |x_k - y_k| / (|x_k| + |y_k|), a 0/0 term counts 0
  BrayCurtis,   ///< sum_k |x_k - y_k| / sum_k |x_k + y_k|; undefined when the sum is 0
  Hamming,      ///< the fraction of coordinates where x_k != y_k
};

/// "sqeuclidean", "euclidean", "cityblock", "chebyshev", "minkowski", "cosine", "correlation",
/// "canberra", "braycurtis", "hamming".
std::string_view to_string(Metric m) noexcept;
/// The metric of a name as to_string spells it; throws gwot::invalid_argument naming the
/// known ones otherwise.
Metric metric_from_string(std::string_view name);

/// Options of pairwise_distances: the metric and its parameters.
struct DistanceOptions {
  Metric metric = Metric::SqEuclidean;  ///< which distance (POT's default: squared Euclidean)
  /// Minkowski's exponent (SciPy's p, POT's default 2); finite and > 0.
  double p = 2.0;
  /// Minkowski's coordinate weights (SciPy's w): empty, or d finite non-negative entries.
  /// Only Minkowski takes weights.
  Vector<double> w;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// n x m distances between the rows of X1 (n x d) and X2 (m x d), d >= 1. Throws
/// gwot::invalid_argument for a NaN or infinite entry, different column counts, invalid
/// options, and for a row on which the metric is undefined (naming it).
Matrix<double> pairwise_distances(MatrixCRef<double> X1, MatrixCRef<double> X2,
                                  const DistanceOptions& options = {});
/// \overload
Matrix<float> pairwise_distances(MatrixCRef<float> X1, MatrixCRef<float> X2,
                                 const DistanceOptions& options = {});

}  // namespace gwot
