#pragma once
// Writing a team's files into <run_dir>/models/ (the layout is url/model_files.hpp's).
#include <filesystem>
#include <string>

#include "marl/qmix_learner.hpp"

namespace spd::cli {

// <stem>.params, the agent's parameters (what evaluate and render read), and <stem>.learner, the
// whole learner (agent, mixer, targets, Adam state: what finetune starts from), each written
// atomically. `agent` is learner.agent() (taken apart because its parameter list is not const).
void save_team_models(const std::filesystem::path& run_dir, const std::string& stem, marl::RnnAgent& agent,
                      const marl::QmixLearner& learner);

}  // namespace spd::cli
