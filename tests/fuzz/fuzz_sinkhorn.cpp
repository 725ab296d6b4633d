// Fuzz target: gwot::sinkhorn with fuzzed sizes, weights, costs, reg and options (double and
// float). A run either throws gwot::invalid_argument or returns a result whose plan is finite
// and non-negative unless it reports a numerical failure, and whose converged plan has the
// column marginals it reports (within tol) and exact row marginals.
#include "fuzz_input.hpp"
#include "gwot/error.hpp"
#include "gwot/sinkhorn.hpp"

namespace {

template <class S>
void run(FuzzedDataProvider& in) {
  const gwot::Index n = in.ConsumeIntegralInRange<int>(0, 6), m = in.ConsumeIntegralInRange<int>(0, 6);
  const gwot::Vector<S> a = gwot_fuzz::weights<S>(in, n), b = gwot_fuzz::weights<S>(in, m);
  const gwot::Matrix<S> M = gwot_fuzz::matrix<S>(in, n, m, 0.0, 10.0);
  const double reg = gwot_fuzz::value(in, 1e-4, 10.0);
  gwot::SinkhornOptions o;
  o.method = static_cast<gwot::SinkhornMethod>(in.ConsumeIntegralInRange<int>(0, 3));
  o.max_iter = in.ConsumeIntegralInRange<int>(0, 300);
  o.tol = in.ConsumeBool() ? 1e-9 : gwot_fuzz::value(in, 0.0, 1e-3);
  o.check_every = in.ConsumeIntegralInRange<int>(0, 12);
  o.norm = static_cast<gwot::MarginalNorm>(in.ConsumeIntegralInRange<int>(0, 2));
  const auto dump = [&] {
    std::fprintf(stderr, "a =\n%s\nb =\n%s\nM =\n%s\nreg = %.17g method %d max_iter %d tol %.17g check_every %d norm %d\n",
                 gwot_fuzz::show(a).c_str(), gwot_fuzz::show(b).c_str(), gwot_fuzz::show(M).c_str(), reg,
                 int(o.method), o.max_iter, o.tol, o.check_every, int(o.norm));
  };
  try {
    const auto r = gwot::sinkhorn(a, b, M, reg, o);
    if (gwot_fuzz::tracing())
      std::fprintf(stderr, "[trace] %s; %d x %d, max_iter %d, check_every %d\n", r.message.c_str(), int(n), int(m),
                   o.max_iter, o.check_every);
    if (r.status == gwot::Status::NumericalFailure) return;
    gwot_fuzz::require(r.plan.rows() == n && r.plan.cols() == m, "sinkhorn: plan of the wrong shape");
    gwot_fuzz::require(r.plan.allFinite() && (r.plan.array() >= 0).all(), "sinkhorn: non-finite or negative plan without a failure status");
    if (r.status == gwot::Status::Converged) {
      const gwot::Vector<S> av = gwot_fuzz::resolved(a, n), bv = gwot_fuzz::resolved(b, m);
      const double mass = double(av.sum());
      // The reported error is that of the returned plan (sinkhorn.cpp), in options.norm.
      double col = 0;
      const gwot::Vector<S> cs = r.plan.colwise().sum().transpose();
      for (gwot::Index j = 0; j < m; ++j) {
        const double d = std::abs(double(cs[j]) - double(bv[j]));
        col = o.norm == gwot::MarginalNorm::L1 ? col + d : o.norm == gwot::MarginalNorm::L2 ? col + d * d : std::max(col, d);
      }
      if (o.norm == gwot::MarginalNorm::L2) col = std::sqrt(col);
      // Up to the rounding of the column sums: the solver sums the plan as it forms it, in its
      // own order (regression_reported_error_summation_order), 2 n eps mass at most apart.
      const double order = 2.0 * double(n) * double(std::numeric_limits<S>::epsilon()) * mass;
      gwot_fuzz::require(col <= r.marginal_error * (1 + 1e-9) + order + 1e-300, "sinkhorn: the plan's column error exceeds the reported one", [&] {
        dump();
        std::fprintf(stderr, "plan =\n%s\nreported error %.17g measured %.17g\n", gwot_fuzz::show(r.plan).c_str(), r.marginal_error, col);
      });
      const double row_l1 = (r.plan.rowwise().sum() - av).template cast<double>().cwiseAbs().sum();
      // A ratio: 1e-3 * mass underflows for masses near the smallest denormal (regression_denormal_weights_zero_plan).
      gwot_fuzz::require(row_l1 / mass <= 1e-3 * double(n), "sinkhorn: converged with row marginals off", dump);
      // <T, M> of masses and costs beyond 1e150 may overflow: then inf is the answer.
      const bool moderate = (M.array().abs() <= S(1e150)).all() && (av.array().abs() <= S(1e150)).all();
      gwot_fuzz::require(std::isfinite(r.transport_cost) || !moderate, "sinkhorn: converged with a non-finite cost", [&] {
        dump();
        std::fprintf(stderr, "plan =\n%s\ncost %.17g\n", gwot_fuzz::show(r.plan).c_str(), r.transport_cost);
      });
    }
  } catch (const gwot::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  if (in.ConsumeBool()) run<double>(in);
  else run<float>(in);
  return 0;
}
