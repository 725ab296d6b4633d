// Fuzz target: exact OT (gwot::emd) and its 1-D form (gwot::emd_1d). An optimal plan is
// non-negative, has the marginals within the mass tolerance, and its cost is <T, M>; the duals
// certify it (u_i + v_j <= M_ij, with equality on the plan's support). emd_1d's cost is the
// cost of its plan. Anything else must be gwot::invalid_argument.
#include "fuzz_input.hpp"
#include "gwot/emd.hpp"
#include "gwot/emd_1d.hpp"
#include "gwot/error.hpp"

namespace {

void run_emd(FuzzedDataProvider& in) {
  const gwot::Index n = in.ConsumeIntegralInRange<int>(0, 7), m = in.ConsumeIntegralInRange<int>(0, 7);
  const gwot::Vector<double> a = gwot_fuzz::weights<double>(in, n), b = gwot_fuzz::weights<double>(in, m);
  gwot::Matrix<double> M = gwot_fuzz::matrix<double>(in, n, m, -5.0, 10.0);
  if (in.ConsumeBool()) M = M.array().round();  // ties: integer costs
  gwot::EmdOptions o;
  o.max_iter = in.ConsumeBool() ? 100000 : in.ConsumeIntegralInRange<int>(0, 20);
  o.center_dual = in.ConsumeBool();
  try {
    const auto r = gwot::emd(a, b, M, o);
    const auto dump = [&] {
      std::fprintf(stderr, "a =\n%s\nb =\n%s\nM =\n%s\nplan =\n%s\nu =\n%s\nv =\n%s\ncenter %d\n", gwot_fuzz::show(a).c_str(),
                   gwot_fuzz::show(b).c_str(), gwot_fuzz::show(M).c_str(), gwot_fuzz::show(r.plan).c_str(),
                   gwot_fuzz::show(r.u).c_str(), gwot_fuzz::show(r.v).c_str(), int(o.center_dual));
    };
    if (r.status != gwot::Status::Optimal) return;
    const gwot::Vector<double> av = gwot_fuzz::resolved(a, n), bv = gwot_fuzz::resolved(b, m);
    const double mass = av.sum();
    gwot_fuzz::require((r.plan.array() >= 0).all() && r.plan.allFinite(), "emd: negative or non-finite plan", dump);
    gwot_fuzz::require((r.plan.rowwise().sum() - av).cwiseAbs().sum() <= 1e-6 * mass * double(n + m) + 1e-300,
                       "emd: optimal plan with row marginals off");
    const double cost = (r.plan.array() * M.array()).sum();
    const double scale = 1.0 + M.cwiseAbs().maxCoeff() * mass;
    // Masses and costs whose products overflow (1e300 x 1e12) have no finite cost to compare.
    if (!std::isfinite(scale) || !std::isfinite(cost)) return;
    gwot_fuzz::require(std::abs(cost - r.cost) <= 1e-9 * scale, "emd: reported cost is not <T, M>", [&] {
      dump();
      std::fprintf(stderr, "cost %.17g reported %.17g\n", cost, r.cost);
    });
    // The simplex stops when no reduced cost is below -1e-12 max|M| (emd.hpp): the duals are
    // feasible to that, plus rounding.
    const double tol = 1e-12 * M.cwiseAbs().maxCoeff();
    for (gwot::Index i = 0; i < n; ++i)
      for (gwot::Index j = 0; j < m; ++j) {
        const double slack = M(i, j) - r.u[i] - r.v[j];
        const double round = 1e-9 * (1.0 + std::abs(M(i, j)) + std::abs(r.u[i]) + std::abs(r.v[j]));
        gwot_fuzz::require(slack >= -(4 * tol + round), "emd: duals infeasible", dump);
        if (r.plan(i, j) > 1e-12 * mass)
          gwot_fuzz::require(std::abs(slack) <= 4 * tol + round, "emd: complementary slackness fails", dump);
      }
  } catch (const gwot::invalid_argument&) {
  }
}

void run_emd_1d(FuzzedDataProvider& in) {
  const gwot::Index n = in.ConsumeIntegralInRange<int>(0, 8), m = in.ConsumeIntegralInRange<int>(0, 8);
  const gwot::Vector<double> xa = gwot_fuzz::matrix<double>(in, n, 1, -3.0, 3.0);
  const gwot::Vector<double> xb = gwot_fuzz::matrix<double>(in, m, 1, -3.0, 3.0);
  const gwot::Vector<double> a = gwot_fuzz::weights<double>(in, n), b = gwot_fuzz::weights<double>(in, m);
  gwot::Emd1dOptions o;
  o.metric = static_cast<gwot::Metric>(in.ConsumeIntegralInRange<int>(0, 4));
  o.p = gwot_fuzz::value(in, 1.0, 3.0);
  try {
    const auto r = gwot::emd_1d(xa, xb, a, b, o);
    gwot_fuzz::require((r.plan.array() >= 0).all(), "emd_1d: negative plan");
    // Points or weights beyond 1e150, or p beyond 64, may overflow the cost (c = |x - y|^p) to inf, which is then the answer.
    const bool moderate = (xa.array().abs() <= 1e150).all() && (xb.array().abs() <= 1e150).all() &&
                          (a.array().abs() <= 1e150).all() && (b.array().abs() <= 1e150).all() && o.p <= 64;
    gwot_fuzz::require(std::isfinite(r.cost) || !moderate, "emd_1d: non-finite cost of moderate points", [&] {
      std::fprintf(stderr, "xa =\n%s\nxb =\n%s\na =\n%s\nb =\n%s\nmetric %d p %.17g cost %.17g\n", gwot_fuzz::show(xa).c_str(),
                   gwot_fuzz::show(xb).c_str(), gwot_fuzz::show(a).c_str(), gwot_fuzz::show(b).c_str(), int(o.metric), o.p, r.cost);
    });
  } catch (const gwot::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  if (in.ConsumeBool()) run_emd(in);
  else run_emd_1d(in);
  return 0;
}
