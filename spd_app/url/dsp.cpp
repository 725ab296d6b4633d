#include "url/dsp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "url/synergy_graph.hpp"

namespace spd::url {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::string DspOptions::first_problem() const {
  if (repeats < 1) return "d_sp repeats must be >= 1 (got " + std::to_string(repeats) + ")";
  if (samples < 1) return "d_sp samples must be >= 1 (got " + std::to_string(samples) + ")";
  std::string why;
  if (!set.is_valid(&why)) return "d_sp solver: " + why;
  return {};
}

DspResult synergy_pattern_discrepancy(const EvaluationData& data, const DspOptions& options) {
  if (std::string m; !data.is_valid(&m)) throw std::invalid_argument("synergy_pattern_discrepancy: " + m);
  if (std::string m; !options.is_valid(&m)) throw std::invalid_argument("synergy_pattern_discrepancy: " + m);
  for (std::size_t z = 0; z < data.skills.size(); ++z)
    if (data.skills[z].steps() < options.samples)
      throw std::invalid_argument("synergy_pattern_discrepancy: skill " + std::to_string(z) + " has " +
                                  std::to_string(data.skills[z].steps()) + " samples, fewer than the " +
                                  std::to_string(options.samples) + " drawn per repeat");
  // float graphs, as the reference's torch tensors (and twice the SIMD width of double).
  std::vector<std::vector<float>> graphs(data.skills.size());
  std::vector<gwot::GraphBatch<float>> sets;
  for (std::size_t z = 0; z < data.skills.size(); ++z) {
    const SkillSamples& s = data.skills[z];
    segment_graphs(euclidean_synergy, SegmentView{s.steps(), data.nodes, s.positions.data()}, graphs[z]);
    sets.push_back(gwot::GraphBatch<float>{graphs[z].data(), s.steps(), data.nodes});
  }
  gwot::DspMetricOptions o;
  o.subset = options.samples;
  o.repeats = options.repeats;
  o.seed = options.seed;
  o.set = options.set;
  // The other numerics on the same draws; the collapse is counted from the reference's side.
  const bool reference = options.set.gw.numerics == gwot::BatchedNumerics::Reference;
  o.compare_gw = options.set.gw;
  o.compare_gw->numerics = reference ? gwot::BatchedNumerics::Safe : gwot::BatchedNumerics::Reference;
  const gwot::DspMetricResult m = gwot::dsp_metric(sets, o);
  DspResult r;
  r.d_sp = m.mean;
  r.samples = static_cast<int>(m.subset);
  r.per_skill_mean.assign(m.per_set_mean.begin(), m.per_set_mean.end());
  r.per_skill_std.assign(m.per_set_std.begin(), m.per_set_std.end());
  r.d_sp_numerics_safe = reference ? m.compare_mean : m.mean;
  r.d_sp_numerics_reference = reference ? m.mean : m.compare_mean;
  r.pair_problems = static_cast<long long>(m.problems);
  const auto collapsed = static_cast<double>(reference ? m.collapsed : m.compare_collapsed);
  r.collapsed_share = m.problems > 0 ? collapsed / double(m.problems) : kNaN;

  // The same draws (same seed) on each graph divided by its mean off-diagonal distance.
  double edge_sum = 0.0;
  long long graphs_seen = 0;
  for (std::size_t z = 0; z < graphs.size(); ++z) {
    const int count = data.skills[z].steps();
    edge_sum += divide_by_mean_distance(graphs[z], data.nodes) * double(count);
    graphs_seen += count;
  }
  r.mean_edge = graphs_seen > 0 ? edge_sum / double(graphs_seen) : kNaN;
  o.set.gw.numerics = gwot::BatchedNumerics::Safe;
  o.compare_gw.reset();
  r.d_sp_scale_free = gwot::dsp_metric(sets, o).mean;
  return r;
}

}  // namespace spd::url
