#include "url/spd_reward.hpp"

#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"

namespace spd::url {

namespace bin = spd::marl::bin;

gwot::GraphSetOptions spd_graph_set_options(const UrlConfig& c) {
  gwot::GraphSetOptions o;
  o.gw.solver = gwot::BatchedSolver::Proximal;
  o.gw.beta = c.gw_beta;
  o.gw.outer_iter = c.gw_outer_iterations;
  o.gw.inner_iter = c.gw_inner_iterations;
  o.gw.outer_tol = c.gw_outer_tol;
  o.gw.inner_tol = c.gw_inner_tol;
  // Safe numerics and per-problem stopping are the defaults: a reward then depends only on its
  // own pair of graphs, and a pair of large graphs gets its GW value instead of the reference's
  // collapsed 0 (docs/unsupervised-rewards.md, "GW numerics").
  o.gw.numerics = c.gw_numerics == GwNumerics::Reference ? gwot::BatchedNumerics::Reference : gwot::BatchedNumerics::Safe;
  o.gw.stopping = c.gw_stopping == GwStopping::BatchWide ? gwot::BatchedStopping::BatchWide : gwot::BatchedStopping::PerProblem;
  o.optimal_matching = !c.no_match;
  if (c.suboptimal_outer_iterations > 0) {
    o.matching_gw = o.gw;
    o.matching_gw->outer_iter = c.suboptimal_outer_iterations;
  }
  o.sparse_return = c.sparse_return;
  o.value = c.gw_value == GwValue::Root ? gwot::GraphSetValue::Root : gwot::GraphSetValue::Squared;
  return o;
}

namespace {

// Checked before any member is built, so a bad config is reported by its key rather than by
// whichever member fails first.
const UrlConfig& checked(const UrlConfig& config, int nodes) {
  checked_reward_config(config, nodes, Algorithm::Spd, "spd", "SpdReward");
  if (nodes > 16)
    throw std::invalid_argument("SpdReward: graphs of " + std::to_string(nodes) +
                                " nodes (the batched GW solver takes 1 to 16)");
  return config;
}

}  // namespace

SpdReward::SpdReward(const UrlConfig& config, int nodes, SynergyFunction zeta)
    : config_(checked(config, nodes)), nodes_(nodes), zeta_(std::move(zeta)), options_(spd_graph_set_options(config)),
      caches_(make_graph_caches(config.skills, nodes, config.cache_size)) {
  if (!zeta_) throw std::invalid_argument("SpdReward: no synergy pattern function");
  graph_.resize(static_cast<std::size_t>(nodes) * static_cast<std::size_t>(nodes));
}

void SpdReward::observe(int skill, std::span<const float> positions) {
  zeta_(positions, nodes_, graph_);
  if (config_.graph_scale == GraphScale::MeanDistance) divide_by_mean_distance(graph_, nodes_);
  caches_.push(skill, graph_);
}

RewardInfo SpdReward::segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                                      std::mt19937_64& rng) const {
  if (skill < 0 || skill >= config_.skills)
    throw std::out_of_range("SpdReward::segment_rewards: skill " + std::to_string(skill));
  if (segment.nodes != nodes_ || segment.steps < 1 || rewards.size() != static_cast<std::size_t>(segment.steps))
    throw std::invalid_argument("SpdReward::segment_rewards: a segment of " + std::to_string(segment.steps) +
                                " steps, " + std::to_string(segment.nodes) + " nodes and " +
                                std::to_string(rewards.size()) + " reward slots (graphs have " +
                                std::to_string(nodes_) + " nodes)");
  RewardInfo info;
  const int B = config_.target_batch, T = segment.steps;
  if (T > B) return info;
  for (int k = 0; k < config_.skills; ++k)
    if (k != skill && caches_.size(k) < B) return info;

  std::vector<float> current, target;
  segment_graphs(zeta_, segment, current);
  if (config_.graph_scale == GraphScale::MeanDistance) divide_by_mean_distance(current, nodes_);
  // The solver runs in double: it keeps the rewards free of float round-off in the stopping tests
  // (the graphs themselves are cached as float), and on trained skills' graphs float is slower,
  // not faster (docs/unsupervised-rewards.md, "GW precision").
  const std::vector<double> current_gw(current.begin(), current.end());
  const auto n = static_cast<gwot::Index>(nodes_);
  std::vector<std::vector<double>> targets_gw(static_cast<std::size_t>(config_.skills - 1));
  std::vector<gwot::GraphBatch<double>> others;
  std::vector<int> skill_of;
  for (int k = 0; k < config_.skills; ++k) {
    if (k == skill) continue;
    target.clear();
    caches_.target_batch(k, B, config_.target_sampling, rng, target);
    auto& buf = targets_gw[skill_of.size()];
    buf.assign(target.begin(), target.end());
    others.push_back({buf.data(), B, n});
    skill_of.push_back(k);
  }
  const gwot::GraphSetResult<double> result =
      gwot::graph_set_discrepancy(gwot::GraphBatch<double>{current_gw.data(), T, n}, others, options_);

  const double beta_r = config_.beta_r;
  double total = 0.0;
  for (int t = 0; t < T; ++t) {
    rewards[static_cast<std::size_t>(t)] = static_cast<float>(beta_r * result.per_graph[t]);
    total += double(rewards[static_cast<std::size_t>(t)]);
  }
  info.rewarded = true;
  info.nearest_skill = skill_of[static_cast<std::size_t>(result.nearest)];
  // The reference logs the optimally matched S_k* even when the rewards use rho(t) = t.
  info.d_sp = config_.no_match ? result.optimal_discrepancy : result.discrepancy;
  info.pseudo_return = total;
  const std::lock_guard<std::mutex> lock(last_mutex_);
  last_ = result;
  return info;
}

gwot::GraphSetResult<double> SpdReward::last_result() const {
  const std::lock_guard<std::mutex> lock(last_mutex_);
  return last_;
}

void SpdReward::save(std::ostream& out) const {
  bin::write_tag(out, "spd.url.spd_reward.v1");
  caches_.save(out);
}

void SpdReward::load(std::istream& in) {
  bin::expect_tag(in, "spd.url.spd_reward.v1");
  caches_.load(in);
}

}  // namespace spd::url
