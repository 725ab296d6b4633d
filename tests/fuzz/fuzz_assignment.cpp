// Fuzz target: gwot::linear_sum_assignment (every algorithm, both senses) on costs with ties,
// forbidden (+-inf) entries, NaN and huge magnitudes. An optimal answer is a matching of
// min(nr, nc) pairs whose reported cost is its sum and equals the brute-force optimum over all
// matchings of allowed pairs; Infeasible only when brute force finds no such matching.
#include <algorithm>
#include <limits>
#include <vector>

#include "fuzz_input.hpp"
#include "gwot/assignment.hpp"
#include "gwot/error.hpp"

namespace {

// Best total over matchings of every row (nr <= nc) through allowed entries; +-inf when none.
void best(const gwot::Matrix<double>& C, bool maximize, gwot::Index row, std::vector<bool>& used, double sum,
          double& out) {
  if (row == C.rows()) {
    out = maximize ? std::max(out, sum) : std::min(out, sum);
    return;
  }
  for (gwot::Index j = 0; j < C.cols(); ++j) {
    if (used[std::size_t(j)] || !std::isfinite(C(row, j))) continue;
    used[std::size_t(j)] = true;
    best(C, maximize, row + 1, used, sum + C(row, j), out);
    used[std::size_t(j)] = false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const gwot::Index nr = in.ConsumeIntegralInRange<int>(0, 6), nc = in.ConsumeIntegralInRange<int>(0, 6);
  gwot::Matrix<double> C = gwot_fuzz::matrix<double>(in, nr, nc, -100.0, 100.0);
  if (in.ConsumeBool()) C = C.array().round();  // ties
  gwot::AssignmentOptions o;
  o.maximize = in.ConsumeBool();
  o.algorithm = static_cast<gwot::AssignmentAlgorithm>(in.ConsumeIntegralInRange<int>(0, 3));
  const bool as_float = in.ConsumeBool();
  try {
    const gwot::AssignmentResult r =
        as_float ? gwot::linear_sum_assignment(gwot::Matrix<float>(C.cast<float>()), o) : gwot::linear_sum_assignment(C, o);
    if (as_float) C = C.cast<float>().cast<double>();  // compare with what was solved
    const gwot::Matrix<double> rows_first = nr <= nc ? C : gwot::Matrix<double>(C.transpose());
    double opt = o.maximize ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    std::vector<bool> used(std::size_t(rows_first.cols()), false);
    best(rows_first, o.maximize, 0, used, 0.0, opt);
    // Entries beyond 1e300 may overflow a matching's sum to +-inf: then only the matching's
    // validity is checked, not its optimality.
    const bool moderate = (C.array().isFinite().select(C.cwiseAbs(), 0.0).array() <= 1e300).all();
    if (r.status == gwot::Status::Infeasible) {
      gwot_fuzz::require(!std::isfinite(opt), "assignment: Infeasible, but a matching of allowed pairs exists");
      return 0;
    }
    gwot_fuzz::require(r.status == gwot::Status::Optimal, "assignment: status neither Optimal nor Infeasible");
    gwot_fuzz::require(std::isfinite(opt) || !moderate, "assignment: Optimal, but no matching of allowed pairs exists", [&] {
      std::fprintf(stderr, "C =\n%s\nmaximize %d algorithm %d float %d cost %.17g\n", gwot_fuzz::show(C).c_str(), int(o.maximize),
                   int(o.algorithm), int(as_float), r.cost);
    });
    std::vector<bool> col_used(std::size_t(nc), false);
    double sum = 0;
    gwot::Index pairs = 0;
    for (gwot::Index i = 0; i < nr; ++i) {
      const gwot::Index j = r.row_to_col[i];
      if (j < 0) continue;
      gwot_fuzz::require(j < nc && !col_used[std::size_t(j)], "assignment: not a matching");
      gwot_fuzz::require(r.col_to_row[j] == i, "assignment: row_to_col and col_to_row disagree");
      col_used[std::size_t(j)] = true;
      sum += C(i, j);
      ++pairs;
    }
    gwot_fuzz::require(pairs == std::min(nr, nc), "assignment: fewer than min(nr, nc) pairs");
    if (!moderate) return 0;
    const double scale = 1.0 + C.array().isFinite().select(C.cwiseAbs(), 0.0).sum();
    gwot_fuzz::require(std::abs(sum - r.cost) <= 1e-9 * scale, "assignment: reported cost is not the sum of the pairs");
    gwot_fuzz::require(std::abs(sum - opt) <= 1e-9 * scale * (as_float ? 1e3 : 1.0), "assignment: not optimal (brute force is better)");
  } catch (const gwot::invalid_argument&) {
  }
  return 0;
}
