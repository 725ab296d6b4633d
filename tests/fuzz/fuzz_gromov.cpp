// Fuzz target: the GW family (gromov_wasserstein, fused, entropic PGD / PPA, KL loss, the GW
// barycenters, the FGW barycenters with fuzzed features) on fuzzed structure matrices, weights,
// epsilon, alpha and options. A returned
// plan is finite and non-negative unless a numerical failure is reported; a CG plan has the
// marginals p, q (CG solves exact OT sub-problems); the reported value is GW of the plan
// (sum_ijkl L(C1_ik, C2_jl) T_ij T_kl, by its definition) and is >= 0 for the square loss. Anything else must be gwot::invalid_argument.
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "gwot/error.hpp"
#include "gwot/gromov.hpp"
#include "gwot/fgw_barycenter.hpp"
#include "gwot/gromov_barycenter.hpp"

namespace {

using gwot::Index;
using Mat = gwot::Matrix<double>;
using Vec = gwot::Vector<double>;

template <class Result>
void trace(const Result& r) {
  if (gwot_fuzz::tracing())
    std::fprintf(stderr, "[trace] %s; inner iterations %lld\n", r.message.c_str(),
                 static_cast<long long>(r.inner_iterations));
}

void check_plan(const gwot::GromovResult<double>& r, const Mat& C1, const Mat& C2, const Vec& p, const Vec& q,
                gwot::GWLoss loss, bool fused, bool exact_marginals, gwot::Symmetry sym) {
  trace(r);
  if (r.status == gwot::Status::NumericalFailure) return;
  gwot_fuzz::require(r.plan.rows() == C1.rows() && r.plan.cols() == C2.rows(), "gromov: plan of the wrong shape");
  gwot_fuzz::require(r.plan.allFinite() && (r.plan.array() >= 0).all(), "gromov: non-finite or negative plan");
  const Vec pv = gwot_fuzz::resolved(p, C1.rows()), qv = gwot_fuzz::resolved(q, C2.rows());
  const double mass = pv.sum();
  if (exact_marginals)
    gwot_fuzz::require(gwot_fuzz::marginal_gap(r.plan, pv, qv) <= 1e-6 * mass * double(C1.rows() + C2.rows()) + 1e-300,
                       "gromov: CG plan with marginals off", [&] {
                         std::fprintf(stderr, "C1 =\n%s\nC2 =\n%s\np =\n%s\nq =\n%s\nplan =\n%s\nstatus %d: %s\n",
                                      gwot_fuzz::show(C1).c_str(), gwot_fuzz::show(C2).c_str(), gwot_fuzz::show(p).c_str(),
                                      gwot_fuzz::show(q).c_str(), gwot_fuzz::show(r.plan).c_str(), int(r.status), r.message.c_str());
                       });
  // Symmetry::Symmetric is the caller's promise (no check, as POT's symmetric=True): for
  // matrices that are not symmetric the value is then that of the symmetrised problem.
  const bool promise_broken = sym == gwot::Symmetry::Symmetric && (C1 != C1.transpose() || C2 != C2.transpose());
  if (fused || !std::isfinite(r.value) || promise_broken) return;
  // The value is a quadratic form in the plan: its rounding scales with the plan's own mass,
  // which differs from p's when the inner solves failed (denormal weights with epsilon 1e-300
  // gave a plan of mass 0.4 for weights summing to 1.5e-323: value 4e20, exact to 5e-16).
  const double plan_mass = std::max(mass, r.plan.sum());
  const double scale = 1.0 + (C1.cwiseAbs().maxCoeff() + C2.cwiseAbs().maxCoeff()) *
                                  (C1.cwiseAbs().maxCoeff() + C2.cwiseAbs().maxCoeff()) * plan_mass * plan_mass;
  if (loss == gwot::GWLoss::Square) {
    gwot_fuzz::require(r.value >= -1e-9 * scale, "gromov: negative square-loss GW value");
    // GW of the plan by its definition, sum_ijkl (C1_ik - C2_jl)^2 T_ij T_kl (at most 5^4
    // terms): exact for any plan, also one whose marginals are off (unconverged inner solves).
    double check = 0;
    for (Index i = 0; i < C1.rows(); ++i)
      for (Index k = 0; k < C1.rows(); ++k)
        for (Index j = 0; j < C2.rows(); ++j)
          for (Index l = 0; l < C2.rows(); ++l) {
            const double d = C1(i, k) - C2(j, l);
            check += d * d * r.plan(i, j) * r.plan(k, l);
          }
    gwot_fuzz::require(std::abs(check - r.value) <= 1e-6 * scale, "gromov: reported value is not GW of the plan", [&] {
      std::fprintf(stderr, "C1 =\n%s\nC2 =\n%s\np =\n%s\nq =\n%s\nplan =\n%s\nvalue %.17g definition %.17g: %s\n", gwot_fuzz::show(C1).c_str(),
                   gwot_fuzz::show(C2).c_str(), gwot_fuzz::show(p).c_str(), gwot_fuzz::show(q).c_str(),
                   gwot_fuzz::show(r.plan).c_str(), r.value, check, r.message.c_str());
    });
  }
}

void run_pair(FuzzedDataProvider& in) {
  const Index n = in.ConsumeIntegralInRange<int>(0, 5), m = in.ConsumeIntegralInRange<int>(0, 5);
  const Mat C1 = gwot_fuzz::structure<double>(in, n), C2 = gwot_fuzz::structure<double>(in, m);
  const Vec p = gwot_fuzz::weights<double>(in, n), q = gwot_fuzz::weights<double>(in, m);
  const gwot::GWLoss loss = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? gwot::GWLoss::KL : gwot::GWLoss::Square;
  const gwot::Symmetry sym = static_cast<gwot::Symmetry>(in.ConsumeIntegralInRange<int>(0, 2));
  const unsigned which = in.ConsumeIntegralInRange<unsigned>(0, 3);
  const bool fused = which == 1 || which == 3;
  const Mat M = fused ? gwot_fuzz::matrix<double>(in, n, m, 0.0, 2.0) : Mat();
  const double alpha = gwot_fuzz::value(in, 0.0, 1.0);
  if (which < 2) {
    gwot::GromovOptions o;
    o.loss = loss;
    o.symmetry = sym;
    o.max_iter = in.ConsumeIntegralInRange<int>(0, 50);
    const auto r = fused ? gwot::fused_gromov_wasserstein(M, C1, C2, p, q, alpha, o)
                         : gwot::gromov_wasserstein(C1, C2, p, q, o);
    check_plan(r, C1, C2, p, q, loss, fused, true, sym);
  } else {
    gwot::EntropicGromovOptions o;
    o.loss = loss;
    o.symmetry = sym;
    o.solver = in.ConsumeBool() ? gwot::EntropicSolver::PPA : gwot::EntropicSolver::PGD;
    o.max_iter = in.ConsumeIntegralInRange<int>(0, 30);
    o.sinkhorn.max_iter = in.ConsumeIntegralInRange<int>(1, 100);
    o.warm_start_duals = in.ConsumeBool();
    const double eps = gwot_fuzz::value(in, 1e-3, 1.0);
    const auto r = fused ? gwot::entropic_fused_gromov_wasserstein(M, C1, C2, p, q, eps, alpha, o)
                         : gwot::entropic_gromov_wasserstein(C1, C2, p, q, eps, o);
    check_plan(r, C1, C2, p, q, loss, fused, false, sym);
  }
}

void run_barycenter(FuzzedDataProvider& in) {
  const Index N = in.ConsumeIntegralInRange<int>(0, 4);
  const std::size_t S = in.ConsumeIntegralInRange<std::size_t>(0, 3);
  std::vector<Mat> Cs;
  std::vector<Vec> ps;
  for (std::size_t s = 0; s < S; ++s) {
    const Index n = in.ConsumeIntegralInRange<int>(0, 4);
    Cs.push_back(gwot_fuzz::structure<double>(in, n));
    ps.push_back(gwot_fuzz::weights<double>(in, n));
  }
  if (in.ConsumeBool()) ps.clear();
  gwot::GromovBarycenterOptions o;
  o.loss = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? gwot::GWLoss::KL : gwot::GWLoss::Square;
  o.max_iter = in.ConsumeIntegralInRange<int>(0, 8);
  o.warm_start_plans = in.ConsumeBool();
  o.pot_kl_update = in.ConsumeBool();
  o.gw.max_iter = 30;
  o.entropic.max_iter = 20;
  o.entropic.sinkhorn.max_iter = 100;  // the slow inputs ran 1000-iteration inner solves to their limit (docs/reliability.md)
  const Vec lambdas = gwot_fuzz::weights<double>(in, Index(S));
  const bool entropic = in.ConsumeBool();
  const double eps = gwot_fuzz::value(in, 1e-2, 1.0);
  const auto r = entropic ? gwot::entropic_gromov_barycenters(N, Cs, ps, Vec(), lambdas, eps, o)
                          : gwot::gromov_barycenters(N, Cs, ps, Vec(), lambdas, o);
  trace(r);
  if (r.status != gwot::Status::NumericalFailure) {
    gwot_fuzz::require(r.C.rows() == N && r.C.cols() == N && r.C.allFinite(), "gromov_barycenters: C not finite N x N");
    gwot_fuzz::require(r.plans.size() == S, "gromov_barycenters: one plan per matrix expected");
  }
  // The fused barycenter of the same structures with fuzzed features (read last, so that the
  // corpus inputs written before it decode as they did).
  if (!in.ConsumeBool()) return;
  const Index d = in.ConsumeIntegralInRange<int>(0, 3);
  std::vector<Mat> Ys;
  for (std::size_t s = 0; s < S; ++s) {
    Mat Y(Cs[s].rows(), d);
    for (Index i = 0; i < Y.size(); ++i) Y.data()[i] = gwot_fuzz::value(in, -10.0, 10.0);
    Ys.push_back(Y);
  }
  gwot::FgwBarycenterOptions f;
  f.loss = o.loss;
  f.max_iter = o.max_iter;
  f.warm_start_plans = o.warm_start_plans;
  f.pot_order = in.ConsumeBool();
  f.pot_kl_structure = in.ConsumeBool();
  f.fgw.max_iter = 30;
  const double alpha = gwot_fuzz::value(in, 0.0, 1.0);
  const auto b = gwot::fgw_barycenters(N, Ys, Cs, ps, Vec(), lambdas, alpha, f);
  trace(b);
  if (b.status == gwot::Status::NumericalFailure) return;
  gwot_fuzz::require(b.C.rows() == N && b.C.cols() == N && b.C.allFinite(), "fgw_barycenters: C not finite N x N");
  gwot_fuzz::require(b.X.rows() == N && b.X.cols() == d && b.X.allFinite(), "fgw_barycenters: X not finite N x d");
  gwot_fuzz::require(b.plans.size() == S && b.feature_costs.size() == S, "fgw_barycenters: one plan per graph expected");
  gwot_fuzz::require(std::isfinite(b.value), "fgw_barycenters: objective not finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  try {
    if (in.ConsumeIntegralInRange<int>(0, 3) == 0) run_barycenter(in);
    else run_pair(in);
  } catch (const gwot::invalid_argument&) {
  }
  return 0;
}
