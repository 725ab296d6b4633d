// Tests of the GW barycenters (gwot/gromov_barycenter.hpp): the update minimises the objective
// for the plans (finite differences of gw_loss, both losses; POT 0.8.2's KL update does not),
// warm-started coordinate descent never increases the objective, the random start, the entropic
// variant, float, and input checks. Agreement with POT 0.8.2 is tested in
// tests/python/test_pot_names.py.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/gromov_barycenter.hpp"
#include "test_util.hpp"

using gwot::GromovBarycenterOptions;
using gwot::GWLoss;
using gwot::Index;
using gwot::Matrix;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

namespace {

// S point clouds of different sizes in R^2 / R^3, squared distances scaled to max 1.
std::vector<Matrix<double>> cloud_structures(const std::vector<Index>& sizes, unsigned seed) {
  std::vector<Matrix<double>> Cs;
  for (std::size_t s = 0; s < sizes.size(); ++s) {
    const Matrix<double> x = gaussian_points(sizes[s], 2 + Index(s % 2), seed + unsigned(s));
    Matrix<double> C = sq_distances(x, x);
    Cs.push_back(C / C.maxCoeff());
  }
  return Cs;
}

std::vector<Vector<double>> random_weights(const std::vector<Matrix<double>>& Cs, unsigned seed) {
  std::vector<Vector<double>> ps;
  for (std::size_t s = 0; s < Cs.size(); ++s) ps.push_back(random_histogram(Cs[s].rows(), seed + unsigned(s)));
  return ps;
}

// F(C) = sum_s lambda_s GW(C_s, C, p_s, p) for fixed plans.
double objective(const std::vector<Matrix<double>>& Cs, const std::vector<Vector<double>>& ps,
                 const Vector<double>& p, const Vector<double>& lambdas, const std::vector<Matrix<double>>& plans,
                 const Matrix<double>& C, GWLoss loss) {
  double f = 0;
  for (std::size_t s = 0; s < Cs.size(); ++s)
    f += lambdas[Index(s)] * gwot::gw_loss(Cs[s], C, ps[s], p, plans[s], loss);
  return f;
}

// Checks that C is a stationary point of the (convex in C) objective for the given plans: every
// central difference in a random symmetric direction is ~0 and no step decreases F.
void check_minimiser(const std::vector<Matrix<double>>& Cs, const std::vector<Vector<double>>& ps,
                     const Vector<double>& p, const Vector<double>& lambdas,
                     const std::vector<Matrix<double>>& plans, const Matrix<double>& C, GWLoss loss) {
  const double f0 = objective(Cs, ps, p, lambdas, plans, C, loss);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    Matrix<double> D(C.rows(), C.cols());
    for (Index i = 0; i < D.rows(); ++i)
      for (Index j = 0; j <= i; ++j) D(i, j) = D(j, i) = U(rng);
    const double h = 1e-5;  // central differences: O(h^2) from the KL loss's third derivative
    const double fp = objective(Cs, ps, p, lambdas, plans, C + h * D, loss);
    const double fm = objective(Cs, ps, p, lambdas, plans, C - h * D, loss);
    CHECK(std::abs(fp - fm) / (2 * h) <= 1e-7);
    CHECK(fp >= f0 - 1e-13);
    CHECK(fm >= f0 - 1e-13);
  }
}

}  // namespace

TEST_CASE("gromov_barycenters: the returned C minimises the objective for the returned plans") {
  const auto Cs = cloud_structures({9, 12, 7}, 11);
  const auto ps = random_weights(Cs, 21);
  const Index N = 6;
  const Vector<double> p = random_histogram(N, 31);
  const Vector<double> lambdas = (Vector<double>(3) << 0.5, 0.3, 0.2).finished();
  for (const GWLoss loss : {GWLoss::Square, GWLoss::KL}) {
    CAPTURE(gwot::to_string(loss));
    GromovBarycenterOptions o;
    o.loss = loss;
    o.max_iter = 4;
    Matrix<double> init = gwot::gromov_barycenter_random_start(N, 3);
    if (loss == GWLoss::KL) init.array() += 0.1;  // the KL loss takes log C
    const auto r = gwot::gromov_barycenters(N, Cs, ps, p, lambdas, o, init);
    REQUIRE(r.plans.size() == 3);
    CHECK(r.iterations == 4);
    CHECK(r.status == gwot::Status::MaxIterations);
    CHECK(r.history.size() == 1);  // checked at iteration 0 only
    for (std::size_t s = 0; s < 3; ++s) {
      CHECK(max_abs_diff(r.plans[s].rowwise().sum(), ps[s]) < 1e-12);
      CHECK(max_abs_diff(r.plans[s].colwise().sum().transpose(), p) < 1e-12);
    }
    CHECK(std::abs(r.value - objective(Cs, ps, p, lambdas, r.plans, r.C, loss)) < 1e-12);
    check_minimiser(Cs, ps, p, lambdas, r.plans, r.C, loss);
    CHECK(max_abs_diff(r.C, r.C.transpose()) < 1e-12);
  }
}

TEST_CASE("gromov_barycenters: POT 0.8.2's KL update (pot_kl_update) is not the minimiser") {
  const auto Cs = cloud_structures({8, 10}, 41);
  const auto ps = random_weights(Cs, 42);
  const Index N = 5;
  const Vector<double> p = gwot::testing::uniform(N);
  const Vector<double> lambdas = gwot::testing::uniform(2);
  GromovBarycenterOptions o;
  o.loss = GWLoss::KL;
  o.pot_kl_update = true;
  o.max_iter = 1;
  const Matrix<double> init = gwot::gromov_barycenter_random_start(N, 7).array() + 0.1;
  const auto r = gwot::gromov_barycenters(N, Cs, ps, p, lambdas, o, init);
  Matrix<double> minimiser = Matrix<double>::Zero(N, N);
  for (std::size_t s = 0; s < 2; ++s) minimiser += lambdas[Index(s)] * r.plans[s].transpose() * Cs[s] * r.plans[s];
  minimiser.array() /= (p * p.transpose()).array();
  CHECK(max_abs_diff(r.C, minimiser.array().exp().matrix()) < 1e-12);  // POT's exp of the mean
  const double f_pot = objective(Cs, ps, p, lambdas, r.plans, r.C, GWLoss::KL);
  const double f_min = objective(Cs, ps, p, lambdas, r.plans, minimiser, GWLoss::KL);
  CHECK(f_min < f_pot - 1e-3);
}

TEST_CASE("gromov_barycenters: warm-started coordinate descent never increases the objective") {
  const auto Cs = cloud_structures({10, 8, 11}, 51);
  const auto ps = random_weights(Cs, 52);
  const Index N = 7;
  const Vector<double> p = gwot::testing::uniform(N);
  GromovBarycenterOptions o;
  o.warm_start_plans = true;
  o.tol = 0;
  const Matrix<double> init = gwot::gromov_barycenter_random_start(N, 9);
  double previous = 1e300;
  for (int k = 1; k <= 6; ++k) {
    o.max_iter = k;
    const auto r = gwot::gromov_barycenters(N, Cs, ps, p, Vector<double>(), o, init);
    CAPTURE(k);
    CHECK(r.value <= previous + 1e-12);
    previous = r.value;
  }
  CHECK(previous > 0);
}

TEST_CASE("gromov_barycenters: converges; the stopping rule is POT's") {
  const auto Cs = cloud_structures({9, 9}, 61);
  const Index N = 9;
  GromovBarycenterOptions o;
  o.tol = 1e-9;
  const auto r = gwot::gromov_barycenters(N, Cs, {}, Vector<double>(), Vector<double>(), o);
  CHECK(r.converged());
  CHECK(r.final_error <= 1e-9);
  CHECK((r.iterations - 1) % 10 == 0);  // checked at iterations 0, 10, 20, ...
  CHECK(r.history.size() == std::size_t((r.iterations - 1) / 10 + 1));
  CHECK(contains(r.message, "converged"));
  // the start is gromov_barycenter_random_start(N, seed): the same run from it explicitly
  const auto again = gwot::gromov_barycenters(N, Cs, {}, Vector<double>(), Vector<double>(), o,
                                              gwot::gromov_barycenter_random_start(N, o.seed));
  CHECK(max_abs_diff(r.C, again.C) == 0.0);
}

TEST_CASE("gromov_barycenter_random_start: POT's construction, reproducible") {
  const Matrix<double> C = gwot::gromov_barycenter_random_start(12, 4);
  CHECK(max_abs_diff(C, C.transpose()) == 0.0);
  CHECK(C.diagonal().cwiseAbs().maxCoeff() == 0.0);
  CHECK(C.maxCoeff() == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(C.minCoeff() >= 0.0);
  CHECK(max_abs_diff(C, gwot::gromov_barycenter_random_start(12, 4)) == 0.0);
  CHECK(max_abs_diff(C, gwot::gromov_barycenter_random_start(12, 5)) > 0.01);
  CHECK(gwot::gromov_barycenter_random_start(1, 0).norm() == 0.0);
}

TEST_CASE("entropic_gromov_barycenters: PGD and PPA, minimiser for the plans") {
  const auto Cs = cloud_structures({10, 12}, 71);
  const auto ps = random_weights(Cs, 72);
  const Index N = 6;
  const Vector<double> p = gwot::testing::uniform(N);
  const Vector<double> lambdas = (Vector<double>(2) << 0.7, 0.3).finished();
  for (const auto solver : {gwot::EntropicSolver::PGD, gwot::EntropicSolver::PPA}) {
    CAPTURE(gwot::to_string(solver));
    GromovBarycenterOptions o;
    o.entropic.solver = solver;
    o.tol = 1e-7;
    const double eps = solver == gwot::EntropicSolver::PGD ? 5e-3 : 5e-2;
    const auto r = gwot::entropic_gromov_barycenters(N, Cs, ps, p, lambdas, eps, o);
    CHECK(r.converged());
    check_minimiser(Cs, ps, p, lambdas, r.plans, r.C, GWLoss::Square);
  }
}

TEST_CASE("gromov_barycenters: float agrees with double") {
  const auto Cs = cloud_structures({8, 9}, 81);
  const Index N = 5;
  const Matrix<double> init = gwot::gromov_barycenter_random_start(N, 1);
  GromovBarycenterOptions o;
  o.max_iter = 3;
  const auto rd = gwot::entropic_gromov_barycenters(N, Cs, {}, Vector<double>(), Vector<double>(), 1e-2, o, init);
  std::vector<Matrix<float>> Cf;
  for (const auto& C : Cs) Cf.push_back(C.cast<float>());
  const auto rf = gwot::entropic_gromov_barycenters(N, Cf, {}, Vector<float>(), Vector<float>(), 1e-2, o,
                                                    Matrix<float>(init.cast<float>()));
  CHECK(max_abs_diff(rf.C, rd.C) < 1e-4);
}

TEST_CASE("gromov_barycenters: invalid input named") {
  const auto Cs = cloud_structures({5, 6}, 91);
  const Vector<double> none;
  const auto msg = [&](auto&& f) { return message_of(f); };
  CHECK(contains(msg([&] { gwot::gromov_barycenters(0, Cs, {}, none, none); }), "argument 'N'"));
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, {}, {}, none, none); }), "argument 'Cs' is empty"));
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {gwot::testing::uniform(5)}, none, none); }),
                 "argument 'ps' has 1 weight vectors but Cs has 2"));
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {gwot::testing::uniform(5), gwot::testing::uniform(5)}, none, none); }),
                 "argument 'ps[1]'"));
  std::vector<Matrix<double>> bad = Cs;
  bad[1] = Matrix<double>::Zero(3, 4);
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, bad, {}, none, none); }), "argument 'Cs[1]' must be square"));
  bad = Cs;
  bad[0](1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, bad, {}, none, none); }), "argument 'Cs[0]' has a NaN"));
  bad = Cs;
  bad[1](0, 1) = -1;
  GromovBarycenterOptions kl;
  kl.loss = GWLoss::KL;
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, bad, {}, none, none, kl); }), "argument 'Cs[1]' has a negative"));
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {}, none, (Vector<double>(2) << 1.0, 1.0).finished()); }),
                 "argument 'lambdas' sums to 2"));
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {}, (Vector<double>(3) << 0.5, 0.5, 0.0).finished(), none); }),
                 "argument 'p' has a zero entry at index 2"));
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {}, none, none, {}, Matrix<double>::Zero(2, 2)); }),
                 "argument 'init_C' is 2 x 2, expected N x N = 3 x 3"));
  CHECK(contains(msg([&] { gwot::entropic_gromov_barycenters(3, Cs, {}, none, none, 0.0); }), "argument 'epsilon'"));
  GromovBarycenterOptions o;
  o.check_every = 0;
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {}, none, none, o); }), "check_every must be >= 1"));
  o = {};
  o.gw.max_iter = -1;
  CHECK(contains(msg([&] { gwot::gromov_barycenters(3, Cs, {}, none, none, o); }), "gw.max_iter"));
}
