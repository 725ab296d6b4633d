// Exact optimal transport between measures on the real line (POT's ot.emd_1d, ot.emd2_1d and
// ot.wasserstein_1d).
//
// On the line, for a cost that is a convex function of x - y, the monotone coupling is optimal:
// sort both supports and move mass in order, always from the lowest unfinished source point to
// the lowest unfinished target point (the north-west corner rule on the sorted supports).
// O(n log n + m log m) for the sorts, O(n + m) for the coupling, which has at most n + m - 1
// non-zero entries. wasserstein_1d integrates |F_u^-1(q) - F_v^-1(q)|^p over q in [0, 1]
// through the merged cumulative weights, the same pieces as POT's quantile formulation.
// Reference: F. Santambrogio, "Optimal Transport for Applied Mathematicians", 2015, ch. 2;
// G. Peyre and M. Cuturi, "Computational Optimal Transport", 2019, section 2.6.
#pragma once

#include <string>
#include <vector>

#include "gwot/distance.hpp"
#include "gwot/emd.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Options of emd_1d and emd2_1d.
struct Emd1dOptions {
  /// The ground cost c(x, y) of two points: SqEuclidean (x - y)^2 (POT's default); Euclidean,
  /// Cityblock and Chebyshev |x - y|; Minkowski |x - y|^p (POT's choice: the p-th power, so the
  /// cost is W_p^p). The other metrics have no meaning on the line and are invalid here.
  Metric metric = Metric::SqEuclidean;
  /// Minkowski's exponent (POT's p = 1.); finite and >= 1, where |x - y|^p is convex.
  double p = 1.0;
  /// Relative tolerance on |sum a - sum b| / max(sum a, sum b), as EmdOptions::mass_tol.
  double mass_tol = 1e-6;
  /// Fill the dense n x m plan in the result (the sparse flow is always returned).
  bool dense_plan = true;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What emd_1d returns: the coupling (plan and flow) and its cost.
template <class Scalar>
struct Emd1dResult {
  Status status = Status::Optimal;     ///< always Optimal: the coupling is exact
  Matrix<Scalar> plan;                 ///< n x m (empty when options.dense_plan is false)
  std::vector<FlowEntry<Scalar>> flow;  ///< the non-zero entries, indices into x_a and x_b
  double cost = 0.0;                   ///< sum of mass * c(x_a[i], x_b[j]) over the flow
  std::string message;  ///< human-readable summary of the run
};

/// Exact OT between sum_i a_i delta(x_a[i]) and sum_j b_j delta(x_b[j]). a, b: non-negative,
/// equal total mass, or empty (uniform). Points with equal coordinates keep their input order.
/// Throws gwot::invalid_argument for invalid input or options.
Emd1dResult<double> emd_1d(VectorCRef<double> x_a, VectorCRef<double> x_b, VectorCRef<double> a,
                           VectorCRef<double> b, const Emd1dOptions& options = {});
/// \overload
Emd1dResult<float> emd_1d(VectorCRef<float> x_a, VectorCRef<float> x_b, VectorCRef<float> a,
                          VectorCRef<float> b, const Emd1dOptions& options = {});

/// The cost of emd_1d's coupling alone (POT's ot.emd2_1d), in O(n + m) memory: no plan,
/// no flow. Same arguments and checks as emd_1d (options.dense_plan is ignored).
double emd2_1d(VectorCRef<double> x_a, VectorCRef<double> x_b, VectorCRef<double> a,
               VectorCRef<double> b, const Emd1dOptions& options = {});
/// \overload
double emd2_1d(VectorCRef<float> x_a, VectorCRef<float> x_b, VectorCRef<float> a,
               VectorCRef<float> b, const Emd1dOptions& options = {});

/// W_p^p between the weighted samples (u_values, u_weights) and (v_values, v_weights) (POT's
/// ot.wasserstein_1d returns the same power): the integral over q in [0, 1] of
/// |F_u^-1(q) - F_v^-1(q)|^p. Weights empty = uniform; else non-negative with equal totals.
/// p finite and >= 1. With require_sort = false the values must already be non-decreasing
/// (checked, where POT would return a wrong number). Throws gwot::invalid_argument.
double wasserstein_1d(VectorCRef<double> u_values, VectorCRef<double> v_values,
                      VectorCRef<double> u_weights, VectorCRef<double> v_weights, double p = 1.0,
                      bool require_sort = true, double mass_tol = 1e-6);
/// \overload
double wasserstein_1d(VectorCRef<float> u_values, VectorCRef<float> v_values,
                      VectorCRef<float> u_weights, VectorCRef<float> v_weights, double p = 1.0,
                      bool require_sort = true, double mass_tol = 1e-6);

}  // namespace gwot
