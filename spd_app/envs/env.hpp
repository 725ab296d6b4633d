#pragma once
// The interface every multi-agent environment of spd_app implements (MPE predator-prey now,
// football later), shaped after pymarl's MultiAgentEnv: a fixed number of learner-controlled
// agents with discrete actions, per-agent float observations and a global float state.
#include <cstdint>
#include <span>
#include <string>

namespace spd::envs {

struct EnvSpec {
  int n_agents = 0;       // learner-controlled agents (one action each per step)
  int n_actions = 0;      // discrete actions per agent
  int obs_dim = 0;        // floats per agent observation
  int state_dim = 0;      // floats of the global state (the QMIX mixer's input)
  int episode_limit = 0;  // steps after which an episode ends
  bool reports_wins = false;  // StepResult::won means something (football: a goal); MPE has no win
};

struct StepResult {
  float reward = 0.0f;      // the team reward of this step
  bool terminated = false;  // the episode is over (for any reason)
  bool time_limit = false;  // ... and the reason is the episode limit (a truncation)
  bool won = false;         // ... and it is the task's success (football: our goal)
};

class MultiAgentEnv {
 public:
  virtual ~MultiAgentEnv() = default;
  virtual const EnvSpec& spec() const = 0;
  // Re-seeds the environment's own random generator (start states, random or scripted agents).
  virtual void seed(std::uint64_t seed) = 0;
  // Starts a new episode from a start state drawn from the environment's generator.
  virtual void reset() = 0;
  // Advances one step; actions holds spec().n_agents integers in [0, n_actions).
  virtual StepResult step(std::span<const int> actions) = 0;
  // n_agents * obs_dim floats, agent-major.
  virtual void observations(std::span<float> out) const = 0;
  // state_dim floats.
  virtual void state(std::span<float> out) const = 0;
  // n_agents * n_actions flags (1 = available), agent-major.
  virtual void avail_actions(std::span<std::uint8_t> out) const = 0;
  // Synergy-pattern graph nodes (SPD, DIAYN and WURL features): how many nodes, and their
  // absolute 2-D positions (nodes x 2, node-major) computed from one step's observations
  // (n_agents * obs_dim floats), so graphs can be built from recorded episodes.
  // Environments without such nodes keep the defaults (0 nodes; positions throw).
  virtual int synergy_nodes() const { return 0; }
  virtual void synergy_positions(std::span<const float> observations, std::span<float> out) const;
  // The generator's state as text, so a resumed run continues the same random stream.
  virtual std::string rng_state() const = 0;
  virtual void set_rng_state(const std::string& state) = 0;
};

}  // namespace spd::envs
