// Fuzz target: the Sinkhorn relatives on histograms, gwot::sinkhorn_unbalanced (KL-relaxed
// marginals, double and float) and gwot::barycenter (entropic Wasserstein barycenter). A run
// either throws gwot::invalid_argument or returns a result that is true of itself: an
// unbalanced plan is finite and non-negative unless a numerical failure is reported, and its
// reported mass, transport cost and objective are those of the plan by their definitions
// (unbalanced.hpp); a barycenter is a finite, non-negative vector on the support.
#include <cmath>

#include "fuzz_input.hpp"
#include "gwot/barycenter.hpp"
#include "gwot/error.hpp"
#include "gwot/unbalanced.hpp"

namespace {

// x log(x / y) - x + y summed, the generalised KL divergence (0 log 0 = 0; x > 0 = y: +inf),
// and the sum of its terms' magnitudes (what its rounding scales with).
double kl(const gwot::Vector<double>& x, const gwot::Vector<double>& y, double& scale) {
  double s = 0;
  for (gwot::Index i = 0; i < x.size(); ++i) {
    if (x[i] > 0) {
      const double l = y[i] > 0 ? std::log(x[i] / y[i]) : INFINITY;
      s += x[i] * l - x[i] + y[i];
      scale += x[i] * (std::abs(l) + 1) + y[i];
    } else {
      s += y[i];
      scale += y[i];
    }
  }
  return s;
}

template <class S>
void run_unbalanced(FuzzedDataProvider& in) {
  const gwot::Index n = in.ConsumeIntegralInRange<int>(0, 6), m = in.ConsumeIntegralInRange<int>(0, 6);
  const gwot::Vector<S> a = gwot_fuzz::weights<S>(in, n), b = gwot_fuzz::weights<S>(in, m);
  const gwot::Matrix<S> M = gwot_fuzz::matrix<S>(in, n, m, 0.0, 10.0);
  const double reg = gwot_fuzz::value(in, 1e-3, 10.0), reg_m = gwot_fuzz::value(in, 1e-3, 100.0);
  gwot::UnbalancedOptions o;
  o.max_iter = in.ConsumeIntegralInRange<int>(0, 300);
  o.tol = in.ConsumeBool() ? 1e-9 : gwot_fuzz::value(in, 0.0, 1e-3);
  const auto dump = [&] {
    std::fprintf(stderr, "a =\n%s\nb =\n%s\nM =\n%s\nreg = %.17g reg_m = %.17g max_iter %d tol %.17g\n",
                 gwot_fuzz::show(a).c_str(), gwot_fuzz::show(b).c_str(), gwot_fuzz::show(M).c_str(), reg, reg_m,
                 o.max_iter, o.tol);
  };
  try {
    const auto r = gwot::sinkhorn_unbalanced(a, b, M, reg, reg_m, o);
    if (gwot_fuzz::tracing()) std::fprintf(stderr, "[trace] %s\n", r.message.c_str());
    if (r.status == gwot::Status::NumericalFailure) return;
    gwot_fuzz::require(r.plan.rows() == n && r.plan.cols() == m, "sinkhorn_unbalanced: plan of the wrong shape", dump);
    gwot_fuzz::require(r.plan.allFinite() && (r.plan.array() >= 0).all(),
                       "sinkhorn_unbalanced: non-finite or negative plan without a failure status", dump);
    const gwot::Matrix<double> T = r.plan.template cast<double>(), Md = M.template cast<double>();
    const gwot::Vector<double> av = gwot_fuzz::resolved(a, n).template cast<double>();
    const gwot::Vector<double> bv = gwot_fuzz::resolved(b, m).template cast<double>();
    // Sums of at most 36 terms in S, each with its rounding: the reported figures are the
    // plan's to that, relative to the sum of the magnitudes.
    // Entries below S's smallest normal number are rounded to its denormals or 0 in the plan
    // (the solver's sums are of the double entries before that): an absolute allowance each.
    const double eps = 64 * double(std::numeric_limits<S>::epsilon());
    const double tiny = 64 * double(std::numeric_limits<S>::min());
    const double mass = T.sum();
    gwot_fuzz::require(std::abs(r.mass - mass) <= eps * mass + tiny, "sinkhorn_unbalanced: mass is not sum T", [&] {
      dump();
      std::fprintf(stderr, "plan =\n%s\nmass %.17g reported %.17g\n", gwot_fuzz::show(T).c_str(), mass, r.mass);
    });
    const double cost = (T.array() * Md.array()).sum();
    const bool moderate = (Md.array().abs() <= 1e150).all() && (av.array() <= 1e150).all() && (bv.array() <= 1e150).all();
    if (!moderate || !std::isfinite(cost)) return;
    gwot_fuzz::require(std::abs(r.transport_cost - cost) <= eps * (T.array() * Md.array().abs()).sum() + tiny * Md.cwiseAbs().sum(),
                       "sinkhorn_unbalanced: transport cost is not <T, M>", [&] {
                         dump();
                         std::fprintf(stderr, "plan =\n%s\ncost %.17g reported %.17g\n", gwot_fuzz::show(T).c_str(),
                                      cost, r.transport_cost);
                       });
    // The objective of unbalanced.hpp at T: <T, M> + reg sum T (log T - 1) + reg_m (KL(T 1 | a) + KL(T^T 1 | b)).
    // The solver takes log T as log u_i - M_ij / reg + log v_j (unbalanced.cpp), which cancels
    // digits of those terms: the tolerance scales with their magnitudes, in S's precision.
    double entropy = 0, scale = (T.array() * Md.array().abs()).sum();
    for (gwot::Index i = 0; i < n; ++i)
      for (gwot::Index j = 0; j < m; ++j)
        if (T(i, j) > 0) {
          entropy += T(i, j) * (std::log(T(i, j)) - 1);
          scale += reg * T(i, j) *
                   (std::abs(std::log(T(i, j))) + 1 + std::abs(double(r.log_u[i])) + std::abs(double(r.log_v[j])) +
                    std::abs(Md(i, j)) / reg);
        }
    double kl_scale = 0;
    const double rows = kl(T.rowwise().sum(), av, kl_scale), cols = kl(T.colwise().sum().transpose(), bv, kl_scale);
    scale += reg_m * kl_scale;
    const double objective = cost + reg * entropy + reg_m * (rows + cols);
    if (!std::isfinite(objective) || !std::isfinite(scale)) return;
    const double floor = tiny * (Md.cwiseAbs().sum() + 800 * double(n * m) * (reg + reg_m));  // |log| <= 800 for tiny entries
    gwot_fuzz::require(std::abs(r.objective - objective) <= 1e3 * eps * scale + floor,
                       "sinkhorn_unbalanced: objective is not that of its plan", [&] {
                         dump();
                         std::fprintf(stderr, "plan =\n%s\nobjective %.17g reported %.17g (scale %.3g)\n",
                                      gwot_fuzz::show(T).c_str(), objective, r.objective, scale);
                       });
  } catch (const gwot::invalid_argument&) {
  }
}

void run_barycenter(FuzzedDataProvider& in) {
  const gwot::Index n = in.ConsumeIntegralInRange<int>(0, 6), k = in.ConsumeIntegralInRange<int>(0, 4);
  gwot::Matrix<double> A(n, k);
  if (n > 0)  // (a column of a 0 x k matrix is a block at a null pointer)
    for (gwot::Index l = 0; l < k; ++l) A.col(l) = gwot_fuzz::resolved(gwot_fuzz::weights<double>(in, n), n);
  if (in.ConsumeBool() && n > 0 && k > 0) A(in.ConsumeIntegralInRange<gwot::Index>(0, n - 1), 0) = gwot_fuzz::value(in, 0.0, 1.0);
  const gwot::Matrix<double> M = gwot_fuzz::structure<double>(in, n);
  const gwot::Vector<double> w = gwot_fuzz::weights<double>(in, k);
  const double reg = gwot_fuzz::value(in, 1e-3, 10.0);
  gwot::BarycenterOptions o;
  o.max_iter = in.ConsumeIntegralInRange<int>(0, 200);
  o.tol = in.ConsumeBool() ? 1e-9 : gwot_fuzz::value(in, 0.0, 1e-2);
  o.pot_start = in.ConsumeBool();
  try {
    const auto r = gwot::barycenter(A, M, reg, w, o);
    if (gwot_fuzz::tracing()) std::fprintf(stderr, "[trace] %s\n", r.message.c_str());
    if (r.status == gwot::Status::NumericalFailure) return;
    gwot_fuzz::require(r.barycenter.size() == n, "barycenter: not a vector on the support");
    gwot_fuzz::require(r.barycenter.allFinite() && (r.barycenter.array() >= 0).all(),
                       "barycenter: non-finite or negative without a failure status", [&] {
                         std::fprintf(stderr, "A =\n%s\nM =\n%s\nw =\n%s\nreg %.17g\nbarycenter =\n%s\n%s\n",
                                      gwot_fuzz::show(A).c_str(), gwot_fuzz::show(M).c_str(), gwot_fuzz::show(w).c_str(),
                                      reg, gwot_fuzz::show(r.barycenter).c_str(), r.message.c_str());
                       });
  } catch (const gwot::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: run_unbalanced<double>(in); break;
    case 1: run_unbalanced<float>(in); break;
    default: run_barycenter(in); break;
  }
  return 0;
}
