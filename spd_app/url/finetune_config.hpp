#pragma once
// Downstream fine-tuning from pretrained skills, as the SPD code's url_load_run does it
// (docs/reference-code.md, "Downstream fine-tuning"; docs/spd_app.md, "finetune"). Plain data.
#include <string>

#include "common/validity.hpp"
#include "url/url_config.hpp"

namespace spd::url {

struct FinetuneConfig : Validated<FinetuneConfig> {
  std::string from;                  // pretraining run directory; empty: QMIX from scratch
  int skill = -1;                    // >= 0: fine-tune only this pretrained skill (no selection)
  // Selection phase: every skill is trained on the task reward in turn for judge_t environment
  // steps (all skills together), scored by an exponential moving average of its greedy test
  // returns; then the best one continues alone. Reference: 100k (MPE), 1M (football).
  long long judge_t = 100000;
  double reward_alpha = 0.8;         // score <- alpha * score + (1 - alpha) * mean test return
  // The selection phase in turn (reference) or in rounds of every candidate on `workers` threads
  // (docs/spd_app.md, "Skills in parallel"); the winner then trains alone either way.
  SkillSchedule schedule = SkillSchedule::Sequential;
  int workers = 1;
  // Exploration during selection (the reference's "delayed" schedule, phase 1). After the choice
  // (or from the start with one skill) exploration follows qmix.epsilon_*, restarted at 0.
  double select_epsilon_start = 0.2, select_epsilon_finish = 0.05;
  int select_epsilon_anneal_time = 100000;
  // What a pretrained skill contributes besides its agent network (reference: both for football,
  // neither for MPE; the command picks those defaults by environment).
  bool load_mixer = false;
  bool load_optim = false;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

}  // namespace spd::url
