#pragma once
// Test hooks of batched.cpp (not part of the public API, not installed): the lane-wise exp the
// batched kernel uses, and the division-free relative-change tests of both loops. Shared by
// batched.cpp and tests/test_batched.cpp so that the two cannot disagree on the signatures.
#include "gwot/types.hpp"

namespace gwot::detail {

// y[i] = exp(x[i]) for i < count, computed by the kernel's SIMD exp.
void batched_lane_exp(const double* x, double* y, Index count);
void batched_lane_exp(const float* x, float* y, Index count);
// For one (num, den, tol): bit 0 set when num / (den + 1e-10) > tol (the inner loop goes on),
// bit 1 when it is <= tol (the outer loop has converged).
int batched_tolerance_test(double num, double den, double tol);
int batched_tolerance_test(float num, float den, float tol);
// The batch-wide loop's test, without the division near-never: whether num / (den + 1e-10),
// computed in the argument's type, compared in double, is > tol (false for NaN).
bool batched_ratio_above(double num, double den, double tol);
bool batched_ratio_above(float num, float den, double tol);

}  // namespace gwot::detail
