#include "url/url_config.hpp"

#include <cmath>
#include <string>

namespace spd::url {

namespace {

std::string num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::string UrlConfig::first_problem() const {
  const bool spd = algorithm == Algorithm::Spd;
  if (algorithm != Algorithm::Spd && algorithm != Algorithm::Diayn && algorithm != Algorithm::Wurl)
    return "url.algorithm is not one of spd, diayn, wurl";
  if (skill_order != SkillOrder::RoundRobin && skill_order != SkillOrder::Random)
    return "url.skill_order is not one of round_robin, random";
  if (schedule != SkillSchedule::Sequential && schedule != SkillSchedule::Rounds)
    return "url.schedule is not one of sequential, rounds";
  if (target_sampling != TargetSampling::Recent && target_sampling != TargetSampling::Uniform)
    return "url.target_sampling is not one of recent, uniform";
  if (gw_value != GwValue::Squared && gw_value != GwValue::Root) return "url.gw_value is not one of squared, root";
  if (gw_numerics != GwNumerics::Safe && gw_numerics != GwNumerics::Reference)
    return "url.gw_numerics is not one of safe, reference";
  if (gw_stopping != GwStopping::PerProblem && gw_stopping != GwStopping::BatchWide)
    return "url.gw_stopping is not one of per_problem, batch_wide";
  if (graph_scale != GraphScale::None && graph_scale != GraphScale::MeanDistance)
    return "url.graph_scale is not one of none, mean_distance";
  if (wurl_rewards != WurlRewards::Aligned && wurl_rewards != WurlRewards::Reference)
    return "url.wurl_rewards is not one of aligned, reference";
  if (diayn_reward != DiaynReward::Floored && diayn_reward != DiaynReward::Paper)
    return "url.diayn_reward is not one of floored, paper";
  if (skills < 2) return "url.skills must be >= 2 (each skill is compared with the others), got " + std::to_string(skills);
  if (workers < 1) return "url.workers must be >= 1, got " + std::to_string(workers);
  if (schedule == SkillSchedule::Rounds && skill_order != SkillOrder::RoundRobin)
    return "url.skill_order = random applies to url.schedule = sequential only (a round plays every skill once)";
  if (schedule == SkillSchedule::Sequential && workers != 1)
    return "url.workers = " + std::to_string(workers) + " needs url.schedule = rounds (sequential plays one skill at a time)";
  if (workers > skills)
    return "url.workers (" + std::to_string(workers) + ") must be <= url.skills (" + std::to_string(skills) +
           "): a round has one episode per skill";
  if (t_start < 0) return "url.t_start must be >= 0, got " + std::to_string(t_start);
  if (!positive(beta_r)) return "url.beta_r must be finite and > 0, got " + num(beta_r);
  if (cache_size < 1) return "url.cache_size must be >= 1, got " + std::to_string(cache_size);
  if (target_batch < 1) return "url.target_batch must be >= 1, got " + std::to_string(target_batch);
  if (max_segment < 1) return "url.max_segment must be >= 1, got " + std::to_string(max_segment);
  if (algorithm != Algorithm::Diayn && target_batch > cache_size)
    return "url.target_batch (" + std::to_string(target_batch) + ") must be <= url.cache_size (" +
           std::to_string(cache_size) + "): a cache never holds more";
  if (spd && max_segment > target_batch)
    return "url.max_segment (" + std::to_string(max_segment) + ") must be <= url.target_batch (" +
           std::to_string(target_batch) + "): every step of a segment needs its own match";
  if (spd) {
    if (!positive(gw_beta)) return "url.gw_beta must be finite and > 0, got " + num(gw_beta);
    if (gw_outer_iterations < 1) return "url.gw_outer_iterations must be >= 1, got " + std::to_string(gw_outer_iterations);
    if (gw_inner_iterations < 1) return "url.gw_inner_iterations must be >= 1, got " + std::to_string(gw_inner_iterations);
    if (!std::isfinite(gw_outer_tol) || gw_outer_tol < 0) return "url.gw_outer_tol must be finite and >= 0, got " + num(gw_outer_tol);
    if (!std::isfinite(gw_inner_tol) || gw_inner_tol < 0) return "url.gw_inner_tol must be finite and >= 0, got " + num(gw_inner_tol);
    if (suboptimal_outer_iterations < 0)
      return "url.suboptimal_outer_iterations must be >= 0 (0 = off), got " + std::to_string(suboptimal_outer_iterations);
  } else {
    // The ablations are SPD's; silently ignoring them would mislabel a baseline run.
    if (sparse_return) return "url.sparse_return applies to algorithm spd only";
    if (no_match) return "url.no_match applies to algorithm spd only";
    if (suboptimal_outer_iterations != 0) return "url.suboptimal_outer_iterations applies to algorithm spd only";
    if (gw_value != GwValue::Squared) return "url.gw_value applies to algorithm spd only";
  }
  if (algorithm == Algorithm::Diayn) {
    if (disc_hidden < 1) return "url.disc_hidden must be >= 1, got " + std::to_string(disc_hidden);
    if (!positive(disc_lr)) return "url.disc_lr must be finite and > 0, got " + num(disc_lr);
    if (disc_batch < 1) return "url.disc_batch must be >= 1, got " + std::to_string(disc_batch);
    if (disc_batch > cache_size)
      return "url.disc_batch (" + std::to_string(disc_batch) + ") must be <= url.cache_size (" +
             std::to_string(cache_size) + "): the discriminator would never be trained";
  }
  if (algorithm == Algorithm::Wurl && wurl_projections < 1)
    return "url.wurl_projections must be >= 1, got " + std::to_string(wurl_projections);
  return {};
}

}  // namespace spd::url
