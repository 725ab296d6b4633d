#pragma once
// Football engine, part 3: one match of academy_3_vs_1_with_keeper — the players, the ball, the
// agents' controllers, kicks, possession, contests, goals and out of play, advanced in 10 ms
// frames (docs/football.md, "What is modelled" §4.2, 5, 8-11, 13). Its members are defined in
// football_match.cpp (setup, controllers, frame loop), football_kicks.cpp (kicks, tackles,
// slides), football_contact.cpp (touches, collisions, goals, out of play) and football_ai.cpp
// (the built-in AI, §12). Match indices: 0-3 the left team (0 its keeper), 4 the right keeper, 5 the
// right centre-back. Internal frame: metres, the left team attacks +x.
#include <array>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "envs/football_ball.hpp"
#include "envs/football_player.hpp"

namespace spd::envs::football {

inline constexpr int kNumPlayers = 6;
inline constexpr int kNumLeft = 4;
inline constexpr int kRightKeeper = 4;
inline constexpr int kRightCentreBack = 5;
inline constexpr int kNumActions = 19;
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kNoDoubleTouch = 0.6;  // s: no reach right after one's own touch (10.2)

// gfootball game_mode values.
enum class GameMode : int { Normal = 0, KickOff = 1, GoalKick = 2, FreeKick = 3, Corner = 4,
                            ThrowIn = 5, Penalty = 6 };

// The 19 actions of action_set_v1 (5.1).
enum Action : int {
  kIdle = 0, kLeft = 1, kTopLeft = 2, kTop = 3, kTopRight = 4, kRight = 5, kBottomRight = 6,
  kBottom = 7, kBottomLeft = 8, kLongPass = 9, kHighPass = 10, kShortPass = 11, kShot = 12,
  kSprint = 13, kReleaseDirection = 14, kReleaseSprint = 15, kSliding = 16, kDribble = 17,
  kReleaseDribble = 18
};

// Internal-frame unit vector of a direction action 1-8 (top = +y internal = obs -y).
Vec2 action_direction(int action);

// One agent's controller (5.2): sticky stick, sprint and dribble; the pass/shot button being
// held with its gauge (5.4) and the pending request it became (5.5).
struct Controller {
  int direction = 0;  // 0 none, else the direction action 1-8
  bool sprint = false;
  bool dribble = false;
  int held = 0;           // the pass/shot action whose button is down, 0 none
  double gauge_ms = 0.0;  // how long it has been seen pressed
  int request = 0;        // pending pass/shot action, 0 none
  double request_gauge_ms = 0.0;
  double request_time = 0.0;  // match time the request started
};

struct MatchSettings {
  double left_difficulty = 1.0;
  double right_difficulty = 0.6;
  // Which left players agents control (index 0 the keeper). Others are AI.
  std::array<bool, kNumLeft> agent_controlled{false, true, true, true};
};

// Why play stopped (the episode ends on any of them).
enum class StopReason : int { None = 0, GoalLeft, GoalRight, GoalKick, Corner, ThrowIn, FreeKick,
                              Penalty };

class Match {
 public:
  // Players at `pos` (match order) at rest facing the ball, the ball at `ball` at rest (unless
  // ball_vel is given), time 0, mode Normal, nobody owning the ball.
  void reset(const std::array<Vec2, kNumPlayers>& pos, Vec3 ball, const MatchSettings& settings,
             Vec3 ball_vel = {});
  // Feeds one env step's action of an agent-controlled left player (1 <= player <= 3 or a
  // controlled keeper): sticky state, buttons, the gauge and the requests (5.2-5.5).
  void apply_action(int player, int action);
  // Advances `frames` 10 ms frames (stops early when play stops). All randomness from rng.
  void run_frames(int frames, std::mt19937_64& rng);

  const Player& player(int i) const { return players_[static_cast<std::size_t>(i)]; }
  const BallState& ball() const { return ball_; }
  const Controller& controller(int i) const { return ctl_[static_cast<std::size_t>(i)]; }
  bool agent_controlled(int i) const { return i < kNumLeft && settings_.agent_controlled[static_cast<std::size_t>(i)]; }
  double time() const { return time_; }
  GameMode game_mode() const { return mode_; }
  bool stopped() const { return stop_ != StopReason::None; }
  StopReason stop_reason() const { return stop_; }
  int goals(int team) const { return score_[static_cast<std::size_t>(team)]; }
  // GRF's reported owner (4.2): the last toucher while he has possession; -1 when none.
  int owner_player() const { return owner_; }
  int owner_team() const { return owner_ < 0 ? -1 : team_of(owner_); }
  int holder() const { return holder_; }  // the player the ball is attached to (dribble/hands)
  int designated() const { return designated_; }  // match-designated possession player (10.3)
  int last_pass_receiver() const { return last_receiver_; }
  static int team_of(int i) { return i < kNumLeft ? 0 : 1; }
  // 10.1 for player i (ignoring the last-toucher part of 4.2).
  bool has_possession(int i) const;

 private:
  void frame(std::mt19937_64& rng);
  void update_prediction();
  void update_time_to_ball();
  void decide(int i, std::mt19937_64& rng);
  void agent_decide(int i);
  void handle_requests(int i);
  void animate(int i, std::mt19937_64& rng);
  void start_kick(int i, int kind, double gauge_ms, Vec2 stick);
  void strike(int i, std::mt19937_64& rng);
  void strike_pass(int i, std::mt19937_64& rng);
  void strike_shot(int i, std::mt19937_64& rng);
  void start_slide(int i, Vec2 dir);
  void try_tackle_start(int i);
  void carry_ball();
  void touches(std::mt19937_64& rng);
  void keeper_touch(int k, double rel, std::mt19937_64& rng);
  void collisions();
  void update_owner();
  void check_goal_and_out(Vec3 prev);
  void stop_play(StopReason why);
  // Player i controls the ball from now on, at his feet or (a keeper) in his hands: his touch,
  // not a pass or shot.
  void take_ball(int i, bool hands);
  void release_ball(int toucher, Vec3 vel, bool intentional);
  int choose_receiver(int kicker, Vec2 u, double input_power) const;
  // Earliest predicted ball position reachable by player i, and when.
  bool player_can_touch(int i) const;
  double keeper_reach(int k) const;
  bool in_own_box(int i) const;
  // AI (football_ai.cpp).
  void ai_keeper(int i);
  void ai_centre_back(int i, std::mt19937_64& rng);
  void ai_support(int i);
  void ai_with_ball(int i);
  void run_to(int i, Vec2 target, double speed);

  MatchSettings settings_;
  std::array<Player, kNumPlayers> players_{};
  std::array<Controller, kNumLeft> ctl_{};
  BallState ball_;
  double time_ = 0.0;
  std::int64_t frame_ = 0;
  GameMode mode_ = GameMode::Normal;
  StopReason stop_ = StopReason::None;
  std::array<int, 2> score_{0, 0};
  int holder_ = -1;
  bool hands_ = false;        // the holder is a keeper holding the ball in his hands
  double hold_since_ = 0.0;   // when the current holder got the ball
  int last_toucher_ = -1;
  bool last_touch_intentional_ = false;  // a pass/shot (keepers may not handle a team-mate's)
  double last_touch_time_ = -1e9;
  std::array<double, 2> team_touch_time_{-1e9, -1e9};  // last touch of each team
  int owner_ = -1;
  int designated_ = -1;
  int last_receiver_ = -1;
  double last_shot_time_ = -1e9;
  std::array<double, 2> keeper_alert_{-1.0, -1.0};  // when each keeper reacted to a shot
  std::array<double, kNumPlayers> ttb_{};
  std::array<Vec2, kNumPlayers> ttb_point_{};
  std::vector<Vec3> pred_;  // ball every 20 ms for 3 s (pred_[k] at (k + 1) * 20 ms)
  int marked_ = -1;         // the CB's marked attacker
  double marked_time_ = -1e9;
  std::array<double, kNumPlayers> kick_strike_at_{};
  std::array<int, kNumPlayers> kick_kind_{};
  std::array<double, kNumPlayers> kick_gauge_{};
  std::array<Vec2, kNumPlayers> kick_stick_{};
  std::array<bool, kNumPlayers> kick_struck_{};
};

inline constexpr int kPredStride = 2;   // frames between prediction samples
inline constexpr int kPredCount = 150;  // 3 s

}  // namespace spd::envs::football
