#include "cli/team_models.hpp"

#include <sstream>

#include "cli/atomic_file.hpp"
#include "nn/optim.hpp"
#include "url/model_files.hpp"

namespace spd::cli {

void save_team_models(const std::filesystem::path& run_dir, const std::string& stem, marl::RnnAgent& agent,
                      const marl::QmixLearner& learner) {
  std::filesystem::create_directories(url::model_files::dir(run_dir));
  std::ostringstream params, whole;
  nn::save_parameters(params, agent.parameters());
  learner.save(whole);
  write_file_atomic(url::model_files::file(run_dir, stem, ".params"), params.str());
  write_file_atomic(url::model_files::file(run_dir, stem, ".learner"), whole.str());
}

}  // namespace spd::cli
