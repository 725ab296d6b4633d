#include "marl/controller.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace spd::marl {

double EpsilonSchedule::at(long long t_env) const {
  if (anneal_steps <= 0) return finish;
  const double delta = (start - finish) / double(anneal_steps);
  return std::max(finish, start - delta * double(t_env));
}

Controller::Controller(const envs::EnvSpec& spec, const AgentInputLayout& layout, int hidden_dim)
    : spec_(spec), layout_(layout), inputs_(spec.n_agents, layout.size()), hidden_(spec.n_agents, hidden_dim),
      last_(std::size_t(spec.n_agents), 0) {
  begin_episode();
}

void Controller::begin_episode() {
  hidden_.setZero();
  std::fill(last_.begin(), last_.end(), 0);
  first_ = true;
}

void Controller::select_actions(const RnnAgent& agent, const float* obs, const std::uint8_t* avail, double epsilon,
                                std::mt19937_64& rng, std::int32_t* actions) {
  build_agent_inputs(layout_, obs, first_ ? nullptr : last_.data(), 1, inputs_);
  agent.step(inputs_, hidden_, q_);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  const int A = spec_.n_actions;
  for (int i = 0; i < spec_.n_agents; ++i) {
    const std::uint8_t* av = avail + std::size_t(i) * A;
    int n_avail = 0;
    for (int a = 0; a < A; ++a) n_avail += av[a] ? 1 : 0;
    if (n_avail == 0) throw std::runtime_error("agent " + std::to_string(i) + " has no available action");
    int chosen = -1;
    if (coin(rng) < epsilon) {
      int k = std::uniform_int_distribution<int>(0, n_avail - 1)(rng);
      for (int a = 0; a < A; ++a)
        if (av[a] && k-- == 0) { chosen = a; break; }
    } else {
      float best = -std::numeric_limits<float>::infinity();
      for (int a = 0; a < A; ++a)
        if (av[a] && (chosen < 0 || q_(i, a) > best)) { best = q_(i, a); chosen = a; }
    }
    actions[i] = chosen;
    last_[std::size_t(i)] = chosen;
  }
  first_ = false;
}

}  // namespace spd::marl
