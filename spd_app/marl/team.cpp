#include "marl/team.hpp"

namespace spd::marl {

Team::Team(const envs::EnvSpec& spec, const QmixConfig& config, std::uint64_t seed)
    : learner(std::make_unique<QmixLearner>(spec, config, seed)),
      buffer(std::make_unique<ReplayBuffer>(spec, config.buffer_size)) {}

void Team::save(std::ostream& out) const {
  learner->save(out);
  buffer->save(out);
}

void Team::load(std::istream& in) {
  learner->load(in);
  buffer->load(in);
}

}  // namespace spd::marl
