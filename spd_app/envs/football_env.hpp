#pragma once
// GRF academy_3_vs_1_with_keeper behind SPD's wrapper (docs/reference-code.md, "Football
// wrapper") as a MultiAgentEnv: 3 agents control the left players 1-3, 19 actions, the 37-float
// observation and state, SPD's map styles, rewards and terminations. The engine is the kinematic
// approximation of GRF's engine in football_{ball,player,match,ai}. See docs/football.md.
#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>

#include "envs/env.hpp"
#include "envs/football_config.hpp"
#include "envs/football_match.hpp"

namespace spd::envs {

inline constexpr int kFootballAgents = 3;
inline constexpr int kFootballActions = 19;
inline constexpr int kFootballObsDim = 37;
inline constexpr int kFootballStateDim = 37;

// Why the last episode ended (the first that applies, in this order).
enum class FootballEnd : int {
  None = 0,          // still running
  GoalFor,           // the left team scored (reward win_reward)
  GoalAgainst,       // the right team scored
  OutOfPlay,         // game mode left Normal: goal kick, corner, throw-in
  Foul,              // free kick or penalty
  PossessionChange,  // the ball's owner team changed (styles other than 3 and 6)
  HalfCourt,         // half-court styles: the ball or one of players 1-3 at x < 0
  GameDuration,      // GRF's 400-step game duration
  TimeLimit          // the wrapper's episode_limit (the only truncation)
};
const char* football_end_name(FootballEnd end);

// An explicit start layout (tests, replay): internal metres, +y = the top of the screen
// (observation y = -y / 83.6, x = x / 54.4); players in match order (left 0-3, right GK, CB).
struct FootballLayout {
  std::array<football::Vec2, football::kNumPlayers> players{};
  football::Vec3 ball{0.0, 0.0, football::kBallRadius};
  football::Vec3 ball_vel{};  // m/s
};

// The start layout of a map style before random offsets (2.1 / 6.1).
FootballLayout football_start_layout(bool full_court);

class FootballEnv final : public MultiAgentEnv {
 public:
  // Throws std::invalid_argument with validate()'s message. Draws a first start state.
  FootballEnv(const FootballConfig& config, std::uint64_t seed);

  const EnvSpec& spec() const override { return spec_; }
  void seed(std::uint64_t seed) override;
  void reset() override;
  // Throws std::invalid_argument for a wrong count or an action outside [0, 19), and
  // std::logic_error when the episode is over (call reset()).
  StepResult step(std::span<const int> actions) override;
  void observations(std::span<float> out) const override;
  void state(std::span<float> out) const override;
  void avail_actions(std::span<std::uint8_t> out) const override;
  // Nodes: the 3 controlled players and the ball (obs[0:2] of each agent; agent 0's obs[0:2] +
  // obs[24:26]).
  int synergy_nodes() const override { return 4; }
  void synergy_positions(std::span<const float> observations, std::span<float> out) const override;
  std::string rng_state() const override;
  // Throws std::invalid_argument when the text is not a generator state.
  void set_rng_state(const std::string& state) override;

  const FootballConfig& config() const { return config_; }
  const FootballScenario& scenario() const { return scenario_; }
  const football::Match& match() const { return match_; }
  // Starts an episode from an explicit layout; does not draw from the generator.
  void reset_to(const FootballLayout& layout);
  int steps() const { return steps_; }  // agent steps since the reset
  bool done() const { return end_ != FootballEnd::None; }
  FootballEnd end_reason() const { return end_; }
  // The left player agent k controls (fixed: k + 1).
  int controlled_player(int agent) const { return agent + 1; }
  // Observation-frame views (x / 54.4, -y / 83.6; z in metres) for renders and tests.
  std::array<double, 3> ball_obs() const;
  std::array<double, 2> player_obs(int match_index) const;
  int ball_owned_team() const { return match_.owner_team(); }
  // GRF's ball_owned_player: the team index of the owner, -1 when none.
  int ball_owned_player() const;
  int game_mode() const { return static_cast<int>(match_.game_mode()); }
  std::array<int, 2> score() const { return {match_.goals(0), match_.goals(1)}; }
  int steps_left() const { return config_.game_duration + 1 - steps_; }  // 401 after reset
  // GRF's sticky_actions of agent k: the 8 directions (action order left ... bottom_left) as a
  // one-hot of the sticky stick, then sprint, then dribble.
  std::array<std::uint8_t, 10> sticky_actions(int agent) const;

 private:
  void start(const FootballLayout& layout);
  void fill_obs(int agent, std::span<float> out) const;
  // From the left players' positions on, the observation and the state are one layout:
  // positions relative to (rx, ry), the left players but `skip`, from out[k] on.
  void fill_frame(std::span<float> out, std::size_t k, float rx, float ry, int skip) const;

  FootballConfig config_;
  FootballScenario scenario_;
  EnvSpec spec_;
  std::mt19937_64 rng_;
  football::Match match_;
  int steps_ = 0;
  FootballEnd end_ = FootballEnd::None;
  int last_owner_team_ = -1;  // the last owner team other than -1
};

// The environment behind a MultiAgentEnv pointer; throws std::invalid_argument with
// validate()'s message.
std::unique_ptr<MultiAgentEnv> make_football(const FootballConfig& config, std::uint64_t seed);

}  // namespace spd::envs
