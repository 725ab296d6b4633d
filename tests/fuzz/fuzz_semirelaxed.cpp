// Fuzz target: semi-relaxed GW (gwot::semirelaxed_gromov_wasserstein, dense and sparse C1, with
// and without a start G0) and graph partitioning on it (gwot::partition_graph, with
// normalized_mutual_information and modularity of its labels). A run either throws
// gwot::invalid_argument or returns a result that is true of itself: a finite non-negative
// plan whose rows are p, q its column sums, and (for matrices the options do not wrongly call
// symmetric) the value srGW of the plan **by its definition**, the sum over i, j, k, l of
// (C1_ik - C2_jl)^2 T_ij T_kl; a partition's labels numbered 0, 1, ... in order of first node,
// at most K parts, its value that of its kept start, NMI 1 against itself and modularity in
// [-1/2, 1] for non-negative weights.
#include <cmath>
#include <vector>

#include "fuzz_input.hpp"
#include "gwot/error.hpp"
#include "gwot/semirelaxed_gromov.hpp"

namespace {

using gwot::Index;
using Mat = gwot::Matrix<double>;
using Vec = gwot::Vector<double>;

bool symmetric(const Mat& C) { return (C - C.transpose()).cwiseAbs().maxCoeff() <= 1e-10; }

void check(const gwot::SemiRelaxedGromovResult& r, const Mat& C1, const Mat& C2, const Vec& p,
           gwot::Symmetry sym, const char* form) {
  const Index n = C1.rows(), m = C2.rows();
  const std::string fn = std::string("semirelaxed_gromov_wasserstein (") + form + ")";
  if (gwot_fuzz::tracing()) std::fprintf(stderr, "[trace] %s: %s\n", form, r.message.c_str());
  const auto dump = [&] {
    std::fprintf(stderr, "C1 =\n%s\nC2 =\n%s\np =\n%s\nsymmetry %d\nplan =\n%s\nq =\n%s\nvalue %.17g\n%s\n",
                 gwot_fuzz::show(C1).c_str(), gwot_fuzz::show(C2).c_str(), gwot_fuzz::show(p).c_str(), int(sym),
                 gwot_fuzz::show(r.plan).c_str(), gwot_fuzz::show(r.q).c_str(), r.value, r.message.c_str());
  };
  if (r.status == gwot::Status::NumericalFailure) return;
  gwot_fuzz::require(r.plan.rows() == n && r.plan.cols() == m && r.q.size() == m, fn + ": result of the wrong shape", dump);
  gwot_fuzz::require(r.plan.allFinite() && (r.plan.array() >= 0).all(), fn + ": non-finite or negative plan", dump);
  const Vec pv = gwot_fuzz::resolved(p, n);
  const double mass = pv.sum();
  // Convex combinations of vertices whose rows are p: exact up to the rounding of the updates.
  gwot_fuzz::require((r.plan.rowwise().sum() - pv).cwiseAbs().sum() <= 1e-9 * mass * double(n) + 1e-300,
                     fn + ": the plan's rows are not p", dump);
  gwot_fuzz::require((r.plan.colwise().sum().transpose() - r.q).cwiseAbs().sum() <= 1e-12 * mass * double(m) + 1e-300,
                     fn + ": q is not the plan's column sums", dump);
  // Symmetry::Symmetric is a promise (as in the GW solvers): for matrices that break it the
  // value is that of the symmetrised problem, so only kept promises are checked.
  if (sym == gwot::Symmetry::Symmetric && !(symmetric(C1) && symmetric(C2))) return;
  // The solver squares the structures before weighting them (p^T C1^2 p): entries of 1e-300
  // square to 0 and lose terms that weights of 1e308 would make large, entries of 1e200
  // overflow. The value is checked where every entry and weight is 0 or within [1e-50, 1e50]
  // (regression_value_underflow_wide_weights, regression_value_square_underflow).
  const auto moderate = [](const auto& x) {
    return (x.array() == 0 || (x.array().abs() >= 1e-50 && x.array().abs() <= 1e50)).all();
  };
  if (!(moderate(C1) && moderate(C2) && moderate(pv))) return;
  double value = 0, scale = 0;
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < n; ++k)
      for (Index j = 0; j < m; ++j)
        for (Index l = 0; l < m; ++l) {
          // (d T_ij)(d T_kl), not d^2 (T_ij T_kl): a weight of DBL_MAX squared overflows where
          // the term does not (regression_objective_overflow_nan has a finite value of 4.9e6).
          const double d = C1(i, k) - C2(j, l), a1 = std::abs(C1(i, k)), a2 = std::abs(C2(j, l));
          const double tij = r.plan(i, j), tkl = r.plan(k, l);
          if (d != 0) value += (d * tij) * (d * tkl);
          if (a1 != 0) scale += (a1 * tij) * (a1 * tkl);
          if (a2 != 0) scale += (a2 * tij) * (a2 * tkl);
          if (a1 != 0 && a2 != 0) scale += 2 * (a1 * tij) * (a2 * tkl);
        }
  if (!std::isfinite(value) || !std::isfinite(scale)) return;  // the definition overflows too
  // The solver takes p^T C1^2 p + q^T C2^2 q - 2 <C1 T C2^T, T>, which cancels digits, with p
  // where the plan's rows are (a start G0 may miss p by 1e-6 of the mass): that difference
  // moves the first term by at most 2 max C1^2 (mass + gap) gap.
  const double gap = (r.plan.rowwise().sum() - pv).cwiseAbs().sum(), c1 = C1.cwiseAbs().maxCoeff();
  const double rows_off = gap > 0 ? 2 * c1 * c1 * (mass + gap) * gap : 0.0;  // (inf * 0 is NaN)
  gwot_fuzz::require(std::abs(r.value - value) <= 1e-9 * scale + 2 * rows_off + 1e-300,
                     fn + ": value is not srGW of the plan", [&] {
    dump();
    std::fprintf(stderr, "by the definition %.17g (scale %.3g)\n", value, scale);
  });
}

void run_srgw(FuzzedDataProvider& in) {
  const Index n = in.ConsumeIntegralInRange<int>(0, 6), m = in.ConsumeIntegralInRange<int>(0, 5);
  const Mat C1 = gwot_fuzz::structure<double>(in, n), C2 = gwot_fuzz::structure<double>(in, m);
  const Vec p = gwot_fuzz::weights<double>(in, n);
  gwot::SemiRelaxedGromovOptions o;
  o.symmetry = static_cast<gwot::Symmetry>(in.ConsumeIntegralInRange<int>(0, 2));
  o.max_iter = in.ConsumeIntegralInRange<int>(0, 100);
  o.tol_rel = in.ConsumeBool() ? 1e-9 : gwot_fuzz::value(in, 0.0, 1e-2);
  o.tol_abs = in.ConsumeBool() ? 1e-9 : gwot_fuzz::value(in, 0.0, 1e-2);
  Mat G0;
  if (in.ConsumeBool() && m > 0) {  // a start: each row's mass split over the columns
    const Vec pv = gwot_fuzz::resolved(p, n);
    G0 = gwot_fuzz::matrix<double>(in, n, m, 0.0, 1.0).cwiseAbs();
    for (Index i = 0; i < n; ++i) {
      const double s = G0.row(i).sum();
      if (s > 0 && std::isfinite(s)) G0.row(i) *= pv[i] / s;
    }
  }
  const bool sparse = in.ConsumeBool();
  try {
    const auto r = sparse ? gwot::semirelaxed_gromov_wasserstein(C1.sparseView(), C2, p, o, G0)
                          : gwot::semirelaxed_gromov_wasserstein(C1, C2, p, o, G0);
    check(r, C1, C2, p, o.symmetry, sparse ? "sparse C1" : "dense C1");
  } catch (const gwot::invalid_argument&) {
  }
}

void run_partition(FuzzedDataProvider& in) {
  const Index n = in.ConsumeIntegralInRange<int>(0, 8);
  // An adjacency: 0/1 entries mostly, sometimes weighted or odd values.
  Mat A = Mat::Zero(n, n);
  const bool weighted = in.ConsumeBool();
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j)
      A(i, j) = weighted ? gwot_fuzz::value(in, 0.0, 3.0) : double(in.ConsumeBool());
  const Index K = in.ConsumeIntegralInRange<int>(0, 5);
  gwot::GraphPartitionOptions o;
  o.restarts = in.ConsumeIntegralInRange<int>(0, 3);
  o.seed = in.ConsumeIntegral<std::uint8_t>();
  o.symmetrize = in.ConsumeBool();
  o.srgw.max_iter = in.ConsumeIntegralInRange<int>(0, 50);
  try {
    const gwot::SparseMatrix<double> S = A.sparseView();
    const auto part = gwot::partition_graph(S, K, o);
    const auto dump = [&] {
      std::fprintf(stderr, "A =\n%s\nK %d restarts %d seed %d symmetrize %d\n%s\n", gwot_fuzz::show(A).c_str(), int(K),
                   o.restarts, int(o.seed), int(o.symmetrize), part.best.message.c_str());
    };
    // Entries beyond 1e150 are refused, so no start can overflow.
    gwot_fuzz::require(part.best.status != gwot::Status::NumericalFailure, "partition_graph: its kept start failed", dump);
    gwot_fuzz::require(Index(part.labels.size()) == n, "partition_graph: one label per node", dump);
    gwot_fuzz::require(part.parts >= 1 && part.parts <= K, "partition_graph: parts not in [1, K]", dump);
    Index next = 0;
    for (const Index l : part.labels) {
      gwot_fuzz::require(l >= 0 && l <= next && l < part.parts, "partition_graph: labels not numbered in order of first node", dump);
      if (l == next) ++next;
    }
    gwot_fuzz::require(next == part.parts, "partition_graph: parts is not the number of labels used", dump);
    gwot_fuzz::require(part.value == part.best.value, "partition_graph: value is not its kept start's", dump);
    // A partition against itself: NMI 1 (the same partition up to renaming).
    const double nmi = gwot::normalized_mutual_information(part.labels, part.labels);
    gwot_fuzz::require(std::abs(nmi - 1) <= 1e-12, "normalized_mutual_information of a partition with itself is not 1", dump);
    // Newman's modularity of non-negative weights is in [-1/2, 1].
    if ((A.array() >= 0).all()) try {
        const double q = gwot::modularity(S, part.labels);
        gwot_fuzz::require(std::isfinite(q) && q >= -0.5 - 1e-12 && q <= 1 + 1e-12, "modularity outside [-1/2, 1]", dump);
      } catch (const gwot::invalid_argument&) {  // a graph without edges has none
      }
  } catch (const gwot::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  if (in.ConsumeIntegralInRange<int>(0, 3) > 0) run_srgw(in);
  else run_partition(in);
  return 0;
}
