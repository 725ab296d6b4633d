// The defects fuzzing found (docs/reliability.md, "What fuzzing found"), as plain unit tests, so
// the GCC build checks them too: each case is the minimal form of a regression input of
// tests/fuzz/corpus.
#include <doctest/doctest.h>

#include <limits>
#include <sstream>

#include "gwot/batched.hpp"
#include "gwot/emd.hpp"
#include "gwot/error.hpp"
#include "gwot/gromov.hpp"
#include "gwot/semirelaxed_gromov.hpp"
#include "gwot/sinkhorn.hpp"
#include "test_util.hpp"

using gwot::Index;
using gwot::Matrix;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

TEST_CASE("fuzz regression: a float Sinkhorn beyond float's precision is a numerical failure, not converged") {
  // Five rows, one column: the only plan is T = a. A cost of 1e12 at reg 10 leaves no digit of
  // f_i - M_ij in float; the iterations met tol, the plan they gave did not.
  Matrix<float> M(5, 1);
  M << 2.52f, 1e12f, 1e-12f, 8.05f, 10.0f;
  const Vector<float> a = Vector<float>::Constant(5, 0.2f), b = Vector<float>::Constant(1, 1.0f);
  gwot::SinkhornOptions o;
  o.method = gwot::SinkhornMethod::EpsilonScaling;
  o.max_iter = 218;
  const auto r = gwot::sinkhorn(a, b, M, 10.0f, o);
  if (r.status != gwot::Status::NumericalFailure) {
    // Whatever it reports, it must be true of its plan.
    CHECK(r.plan.allFinite());
    CHECK((r.plan.rowwise().sum() - a).cwiseAbs().maxCoeff() <= 1e-3f);
    CHECK(std::abs(double(r.plan.sum()) - 1.0) <= r.marginal_error + 1e-3);
  } else {
    CHECK(contains(r.message, "beyond the precision of float"));
  }
  // In double the same problem is at double's limit (range / reg = 1e11): what it reports is
  // true of its plan too.
  o.max_iter = 5000;
  const auto rd = gwot::sinkhorn(a.cast<double>().eval(), b.cast<double>().eval(), M.cast<double>().eval(), 10.0, o);
  CHECK(rd.plan.allFinite());
  const double col_err = std::abs(rd.plan.sum() - 1.0);
  CHECK(col_err <= rd.marginal_error * (1 + 1e-9) + 1e-15);
  if (rd.converged()) CHECK(col_err <= o.tol * 2);
}

TEST_CASE("fuzz regression: a tiny total mass keeps the plan's marginals (the start does not underflow)") {
  const Matrix<double> C = Matrix<double>::Zero(1, 1);
  const Vector<double> p = Vector<double>::Constant(1, 1e-300);
  const auto r = gwot::gromov_wasserstein(C, C, p, p);
  CHECK(r.plan(0, 0) == doctest::Approx(1e-300).epsilon(1e-12));
  const auto e = gwot::entropic_gromov_wasserstein(C, C, p, p, 0.1);
  CHECK(e.plan(0, 0) == doctest::Approx(1e-300).epsilon(1e-9));
}

TEST_CASE("fuzz regression: weights whose sum overflows are refused by name") {
  const double big = std::numeric_limits<double>::max();
  const Vector<double> a = (Vector<double>(3) << 0.5, big, big).finished();
  const Vector<double> b = Vector<double>::Constant(2, 0.5);
  CHECK(contains(message_of([&] { gwot::emd(a, b, Matrix<double>::Ones(3, 2)); }),
                 "argument 'a' has a total mass that overflows a double"));
  CHECK(contains(message_of([&] { gwot::sinkhorn(a, b, Matrix<double>::Ones(3, 2), 1.0); }), "overflows"));
}

TEST_CASE("fuzz regression: emd refuses costs whose potentials would overflow") {
  Matrix<double> M = Matrix<double>::Ones(2, 2);
  M(1, 0) = std::numeric_limits<double>::max();
  const Vector<double> a = Vector<double>::Constant(2, 0.5);
  CHECK(contains(message_of([&] { gwot::emd(a, a, M); }), "beyond 1e300 (the simplex's potentials would overflow)"));
  M(1, 0) = 1e299;  // still allowed, and the duals are finite
  const auto r = gwot::emd(a, a, M);
  CHECK(r.u.allFinite());
  CHECK(r.v.allFinite());
}

TEST_CASE("fuzz regression: batched GW refuses entries whose squares overflow the value") {
  const double g[4] = {0, 5e299, 5e299, 0};
  const double h[1] = {0};
  const gwot::GraphBatch<double> s{g, 1, 2}, t{h, 1, 1};
  CHECK(contains(message_of([&] { gwot::batched_gw_all_pairs(s, t); }), "its squares would overflow the GW value"));
  const double ok[4] = {0, 1e6, 1e6, 0};
  const auto r = gwot::batched_gw_all_pairs(gwot::GraphBatch<double>{ok, 1, 2}, t);
  CHECK(std::isfinite(r.values[0]));
}

TEST_CASE("fuzz regression: entropic GW on failed projections is a numerical failure, not converged") {
  // Kernel Sinkhorn at epsilon 1e-4 on costs of order 10-100: every projection underflows and
  // returns a finite, nearly empty plan, which stops changing; fuzz_gromov found it reported
  // as converged.
  const Matrix<double> x = gaussian_points(12, 2, 1), y = 3.0 * gaussian_points(10, 2, 2);
  const Matrix<double> C1 = sq_distances(x, x), C2 = sq_distances(y, y);
  gwot::EntropicGromovOptions o;
  o.sinkhorn.method = gwot::SinkhornMethod::Kernel;
  const auto r = gwot::entropic_gromov_wasserstein(C1, C2, Vector<double>(), Vector<double>(), 1e-4, o);
  CHECK(r.status == gwot::Status::NumericalFailure);
  CHECK(contains(r.message, "the last one too"));
  CHECK(r.plan.allFinite());
  o.sinkhorn.method = gwot::SinkhornMethod::Log;  // the log domain solves it
  const auto l = gwot::entropic_gromov_wasserstein(C1, C2, Vector<double>(), Vector<double>(), 1e-4, o);
  CHECK(l.status == gwot::Status::Converged);
  CHECK(std::abs(l.plan.sum() - 1.0) < 1e-6);
}

TEST_CASE("fuzz regression: Sinkhorn's L2 marginal error does not underflow for tiny weights") {
  // Weights of 4.9e-324 (the smallest denormal): u = a / (K v) underflows to 0, and the squared
  // column errors did too, so an all-zero plan was reported converged with error 0.
  const double d = std::numeric_limits<double>::denorm_min();
  const Vector<double> w = Vector<double>::Constant(3, d);
  Matrix<double> M = Matrix<double>::Constant(3, 3, d);
  M(2, 2) = 1e-300;
  gwot::SinkhornOptions o;
  o.method = gwot::SinkhornMethod::Kernel;
  o.norm = gwot::MarginalNorm::L2;
  const auto r = gwot::sinkhorn(w, w, M, 1e-300, o);
  CHECK(r.status == gwot::Status::NumericalFailure);
  CHECK(contains(r.message, "misses the row marginals"));
  CHECK(r.marginal_error > 0);

  // Where the plan is representable, the L2 error scales with the weights: the same problem at
  // masses 1 and 1e-170 (squares of 1e-341) reports errors 1e-170 apart, to rounding.
  const Matrix<double> C = sq_distances(gaussian_points(4, 2, 3), gaussian_points(5, 2, 4));
  const Vector<double> a = Vector<double>::Constant(4, 0.25), b = Vector<double>::Constant(5, 0.2);
  o.max_iter = 3;  // stopped early, so the error is not 0
  o.method = gwot::SinkhornMethod::Log;
  const auto unit = gwot::sinkhorn(a, b, C, 0.5, o);
  const auto tiny = gwot::sinkhorn(Vector<double>(a * 1e-170), Vector<double>(b * 1e-170), C, 0.5, o);
  REQUIRE(unit.marginal_error > 1e-6);
  CHECK(tiny.marginal_error == doctest::Approx(unit.marginal_error * 1e-170).epsilon(1e-9));
  // And above 1e154 the squares overflowed: the same at masses 1e160.
  const auto huge = gwot::sinkhorn(Vector<double>(a * 1e160), Vector<double>(b * 1e160), C, 0.5, o);
  CHECK(huge.marginal_error == doctest::Approx(unit.marginal_error * 1e160).epsilon(1e-9));
}

TEST_CASE("fuzz regression: semi-relaxed GW checks a start's rows against the mass, and fails on an overflowing objective") {
  const Matrix<double> C1 = sq_distances(gaussian_points(5, 2, 5), gaussian_points(5, 2, 5));
  const Matrix<double> C2 = Matrix<double>::Zero(1, 1);
  // Weights of 1e-300 and a start whose rows are 0: accepted before (an absolute 1e-6), and the
  // plan kept the empty rows.
  const Vector<double> tiny = Vector<double>::Constant(5, 1e-300);
  CHECK_THROWS_WITH_AS(gwot::semirelaxed_gromov_wasserstein(C1, C2, tiny, {}, Matrix<double>::Zero(5, 1)),
                       doctest::Contains("tolerance 1e-6 of the total mass"), gwot::invalid_argument);
  const auto ok = gwot::semirelaxed_gromov_wasserstein(C1, C2, tiny, {}, Matrix<double>(tiny));
  CHECK((ok.plan.col(0) - tiny).cwiseAbs().maxCoeff() <= 1e-315);
  // A weight of DBL_MAX: p^T C1^2 p overflows and the objective is inf - inf; a NaN gap ended
  // the loop as "converged".
  Vector<double> huge = tiny;
  huge[4] = std::numeric_limits<double>::max();
  const auto r = gwot::semirelaxed_gromov_wasserstein(C1, C2, huge);
  CHECK(r.status == gwot::Status::NumericalFailure);
  CHECK(contains(r.message, "the objective is not finite"));
  // partition_graph refuses weights whose squares overflow, by name.
  Matrix<double> A = Matrix<double>::Ones(4, 4);
  A(0, 1) = 1e200;
  CHECK_THROWS_WITH_AS(gwot::partition_graph(A.sparseView(), 2), doctest::Contains("at most 1e150"), gwot::invalid_argument);
}
