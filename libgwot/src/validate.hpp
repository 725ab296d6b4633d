// Input checks shared by the solvers. Each throws gwot::invalid_argument with a message of
// the form "<function>: argument '<name>' <problem>", so a user sees which call and which
// argument to fix.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gwot/error.hpp"
#include "gwot/types.hpp"

namespace gwot::detail {

[[noreturn]] void throw_invalid(const char* function, const std::string& what);
[[noreturn]] void throw_invalid_arg(const char* function, const char* arg, const std::string& problem);

std::string describe_index(Index i, Index j);

/// Rejects NaN and +-inf entries.
template <class Derived>
void require_finite(const char* function, const char* arg, const Eigen::DenseBase<Derived>& x) {
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < x.cols(); ++j) {
      const auto v = x(i, j);
      if (!std::isfinite(v))
        throw_invalid_arg(function, arg,
                          std::string(std::isnan(v) ? "has a NaN" : "has an infinite") +
                              " entry at " + (x.cols() == 1 ? "index " + std::to_string(i) : describe_index(i, j)));
    }
}

/// Rejects NaN, infinite and negative entries.
template <class Derived>
void require_nonnegative_finite(const char* function, const char* arg,
                                const Eigen::DenseBase<Derived>& x) {
  require_finite(function, arg, x);
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < x.cols(); ++j)
      if (x(i, j) < 0)
        throw_invalid_arg(function, arg,
                          "has a negative entry " + std::to_string(double(x(i, j))) + " at " +
                              (x.cols() == 1 ? "index " + std::to_string(i) : describe_index(i, j)));
}

/// Histograms: non-negative, finite, positive total mass.
template <class Derived>
double require_histogram(const char* function, const char* arg,
                         const Eigen::DenseBase<Derived>& x) {
  require_nonnegative_finite(function, arg, x);
  double s = 0;  // summed in double: float weights near FLT_MAX must not overflow the test
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < x.cols(); ++j) s += double(x(i, j));
  if (!(s > 0)) throw_invalid_arg(function, arg, "has zero total mass");
  // Finite weights whose sum overflows (found by fuzzing) would pass every mass comparison.
  if (!std::isfinite(s)) throw_invalid_arg(function, arg, "has a total mass that overflows a double");
  return s;
}

void require_equal_mass(const char* function, const char* arg_a, double sum_a, const char* arg_b,
                        double sum_b, double rel_tol);

/// The mass tolerance actually applied for inputs of type S: never below 100 ulps of S, since
/// weights normalised in float already differ by that much after rounding.
template <class S>
double mass_tolerance(double requested) {
  return std::max(requested, 100.0 * double(std::numeric_limits<S>::epsilon()));
}

void require_size(const char* function, const char* arg, Index actual, Index expected,
                  const char* what);

/// A histogram argument that may be empty: uniform weights 1/size then (POT's convention),
/// else checked for its size (`what` names the size it must match) and as a histogram.
template <class S>
Vector<S> histogram_or_uniform(const char* function, const char* arg, const Eigen::Ref<const Vector<S>>& w,
                               Index size, const char* what) {
  if (w.size() == 0) return Vector<S>::Constant(size, S(1.0 / double(size)));
  require_size(function, arg, w.size(), size, what);
  require_histogram(function, arg, w);
  return w;
}

/// The body of every Options::validate(): throws with the reason is_valid() gives.
template <class Options>
void validate_options(const char* name, const Options& options) {
  std::string why;
  if (!options.is_valid(&why)) throw_invalid(name, why);
}

/// Rejects a graph (sparse adjacency) that is not square, has fewer than min_nodes nodes, or
/// has a non-finite entry; the messages name the argument (e.g. "G1").
inline void require_graph(const char* function, const char* arg, const SparseMatrix<double>& g, Index min_nodes) {
  if (g.rows() != g.cols())
    throw_invalid_arg(function, arg, "is not square (" + std::to_string(g.rows()) + " x " + std::to_string(g.cols()) + ")");
  if (g.rows() < min_nodes)
    throw_invalid_arg(function, arg, min_nodes == 1 ? std::string("has no nodes")
                                                    : "must have at least " + std::to_string(min_nodes) + " nodes");
  for (Index k = 0; k < g.outerSize(); ++k)
    for (SparseMatrix<double>::InnerIterator it(g, k); it; ++it)
      if (!std::isfinite(it.value()))
        throw_invalid_arg(function, arg, "has a non-finite entry at " + describe_index(it.row(), it.col()));
}

}  // namespace gwot::detail
