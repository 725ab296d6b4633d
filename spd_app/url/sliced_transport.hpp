#pragma once
// The sliced (projection-sorted) transport estimator of the reference's WURL (wsre):
// for each of M unit directions v, project the D source points and the T' target points on v,
// sort both, and couple them monotonically with uniform masses (1/D per source point, 1/T' per
// target point; the reference replicates the points to D T' slots, which is the same coupling).
// A coupled pair costs the FULL-dimensional Euclidean distance ||a_i - b_j||_2 (not the
// projected one). Source point i's cost is the mass-weighted mean distance to the target points
// it is coupled with (its overlap masses over 1/D sum to 1), averaged over the M directions.
// With D = T' it is the distance to the target point of equal rank.
#include <random>
#include <span>
#include <vector>

namespace spd::url {

// Where each direction's costs go. Aligned: cost[i] is source point i's own cost. Gather: the
// reference's batched estimator, which returns its costs in projected order through a gather
// with the sort order instead of its inverse, so point i receives the cost of point
// order[order[i]] (order[r]: the point of rank r along that direction). A permutation per
// direction: the sum over points, hence the nearest skill, is the same either way.
enum class SlicedCostOrder { Aligned, Gather };

// source: D x dim, target: T' x dim, directions: M x dim unit rows (all row-major).
// Writes cost[i] for the source points in their given order (not in projected order).
void sliced_transport_costs(std::span<const float> source, int D, std::span<const float> target, int T_prime,
                            int dim, std::span<const double> directions, std::span<double> cost,
                            SlicedCostOrder order = SlicedCostOrder::Aligned);

// M directions ~ N(0, I_dim) / ||.||, row-major (redrawn in the null event of a zero draw).
std::vector<double> random_unit_directions(std::mt19937_64& rng, int M, int dim);

}  // namespace spd::url
