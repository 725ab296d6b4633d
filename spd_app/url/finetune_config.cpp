#include "url/finetune_config.hpp"

#include <cmath>
#include <string>

namespace spd::url {

std::string FinetuneConfig::first_problem() const {
  if (skill < -1) return "finetune.skill must be -1 (select among all skills) or a skill index >= 0";
  if (skill >= 0 && from.empty()) return "finetune.skill needs finetune.from (a pretraining run directory)";
  if (judge_t < 0) return "finetune.judge_t must be >= 0";
  if (schedule != SkillSchedule::Sequential && schedule != SkillSchedule::Rounds)
    return "finetune.schedule is not one of sequential, rounds";
  if (workers < 1) return "finetune.workers must be >= 1, got " + std::to_string(workers);
  if (schedule == SkillSchedule::Sequential && workers != 1)
    return "finetune.workers = " + std::to_string(workers) + " needs finetune.schedule = rounds";
  if (!(std::isfinite(reward_alpha) && reward_alpha >= 0.0 && reward_alpha < 1.0))
    return "finetune.reward_alpha must be in [0, 1)";
  auto prob = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
  if (!prob(select_epsilon_start)) return "finetune.select_epsilon_start must be in [0, 1]";
  if (!prob(select_epsilon_finish)) return "finetune.select_epsilon_finish must be in [0, 1]";
  if (select_epsilon_anneal_time < 0) return "finetune.select_epsilon_anneal_time must be >= 0";
  if (from.empty() && (load_mixer || load_optim))
    return "finetune.load_mixer / finetune.load_optim need finetune.from (a pretraining run directory)";
  return {};
}

}  // namespace spd::url
