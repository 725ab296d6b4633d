#include "cli/train_command.hpp"

#include <deque>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <utility>

#include "cli/env_factory.hpp"
#include "cli/progress.hpp"
#include "cli/training_loop.hpp"
#include "marl/trainer.hpp"

namespace spd::cli {

namespace {

// Statistics of the training episodes and updates since the last metrics row; they are part of
// a checkpoint, so a resumed run writes the same rows as an uninterrupted one.
struct Window {
  double return_sum = 0.0, loss_sum = 0.0, grad_sum = 0.0, td_sum = 0.0, q_sum = 0.0, target_sum = 0.0;
  long long episodes = 0, updates = 0, wins = 0;
  void add(const marl::EpisodeInfo& e) {
    return_sum += e.episode_return;
    ++episodes;
    wins += e.won ? 1 : 0;
    if (e.trained) {
      loss_sum += e.stats.loss; grad_sum += e.stats.grad_norm; td_sum += e.stats.td_error_abs;
      q_sum += e.stats.q_taken_mean; target_sum += e.stats.target_mean;
      ++updates;
    }
  }
  nlohmann::json to_json() const {
    return {{"return_sum", return_sum}, {"loss_sum", loss_sum}, {"grad_sum", grad_sum}, {"td_sum", td_sum},
            {"q_sum", q_sum}, {"target_sum", target_sum}, {"episodes", episodes}, {"updates", updates},
            {"wins", wins}};
  }
  static Window from_json(const nlohmann::json& j) {
    Window w;
    w.return_sum = j.at("return_sum"); w.loss_sum = j.at("loss_sum"); w.grad_sum = j.at("grad_sum");
    w.td_sum = j.at("td_sum"); w.q_sum = j.at("q_sum"); w.target_sum = j.at("target_sum");
    w.episodes = j.at("episodes"); w.updates = j.at("updates");
    w.wins = j.value("wins", 0LL);  // absent in checkpoints from before wins were counted
    return w;
  }
};

constexpr std::size_t kRecent = 20;  // returns the progress display averages

double mean_of(double sum, long long n) { return n > 0 ? sum / double(n) : std::numeric_limits<double>::quiet_NaN(); }

class TrainTask final : public RunnerTask<marl::QmixTrainer> {
 public:
  explicit TrainTask(const AppConfig& config)
      : RunnerTask(make_env(config, config.run.seed), make_env(config, config.run.seed + 7919), config.qmix,
                   config.run.seed),
        config_(config) {}

  std::string command() const override { return "train"; }
  std::string label() const override { return "train"; }

  std::string state_blob() const override { return "trainer.bin"; }
  void save_loop(nlohmann::json& j) const override {
    j["random_return"] = random_return_;
    j["window"] = window_.to_json();
    j["recent"] = std::vector<float>(recent_.begin(), recent_.end());
  }
  void load_loop(const nlohmann::json& j) override {
    random_return_ = j.at("random_return");
    window_ = Window::from_json(j.at("window"));
    recent_.clear();
    for (float r : j.at("recent").get<std::vector<float>>()) recent_.push_back(r);
  }

  void start(Logger& log) override {
    const envs::EnvSpec& s = runner_.spec();
    log.log(std::string("train: ") + marl::learner_name(config_.qmix.mixer) + " on " + config_.env.name + " (preset " + config_.env.preset + "), " +
            std::to_string(s.n_agents) + " agents, obs " + std::to_string(s.obs_dim) + ", state " +
            std::to_string(s.state_dim) + ", " + std::to_string(s.n_actions) + " actions, episode " +
            std::to_string(s.episode_limit) + " steps; t_max " + std::to_string(config_.run.t_max));
    random_return_ = runner_.test(config_.run.test_nepisode, 1.0).return_mean;
    log.log("uniformly random policy: mean return " + std::to_string(random_return_) + " over " +
            std::to_string(config_.run.test_nepisode) + " episodes");
  }
  bool test_due() const override { return runner_.test_due(config_.run.test_interval); }
  bool run_test(Logger&) override {
    test_ = runner_.test(config_.run.test_nepisode);
    return true;
  }
  std::optional<double> train_episode(Logger&) override {
    const marl::EpisodeInfo info = runner_.train_episode();
    window_.add(info);
    recent_.push_back(info.episode_return);
    if (recent_.size() > kRecent) recent_.pop_front();
    return std::accumulate(recent_.begin(), recent_.end(), 0.0) / double(recent_.size());
  }
  void append_row(MetricsRow& row, Logger& log) override {
    const std::optional<marl::TestInfo> test = std::exchange(test_, std::nullopt);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row.insert(row.end(), {{"test_return_mean", test ? test->return_mean : nan},
                           {"test_return_std", test ? test->return_std : nan},
                           {"train_return_mean", mean_of(window_.return_sum, window_.episodes)},
                           {"random_return", random_return_},
                           {"epsilon", runner_.epsilon()},
                           {"loss", mean_of(window_.loss_sum, window_.updates)},
                           {"grad_norm", mean_of(window_.grad_sum, window_.updates)},
                           {"td_error_abs", mean_of(window_.td_sum, window_.updates)},
                           {"q_taken_mean", mean_of(window_.q_sum, window_.updates)},
                           {"target_mean", mean_of(window_.target_sum, window_.updates)},
                           {"updates", double(runner_.learner().updates())}});
    // Where the task has a success (football: a goal), its rates, as finetune reports them.
    const bool wins = runner_.spec().reports_wins;
    const double test_win = test ? mean_of(double(test->wins), test->episodes) : nan;
    if (wins) {  // after train_return_mean (index 4) and test_return_std (index 3)
      row.insert(row.begin() + 5, {"train_win_rate", mean_of(double(window_.wins), window_.episodes)});
      row.insert(row.begin() + 4, {"test_win_rate", test_win});
    }
    window_ = Window{};
    if (test)
      log.log("t_env " + std::to_string(runner_.t_env()) + ": greedy test return " + std::to_string(test->return_mean) +
              " +- " + std::to_string(test->return_std) + " (random " + std::to_string(random_return_) + ")" +
              (wins ? ", win rate " + std::to_string(test_win) : "") + ", epsilon " + std::to_string(runner_.epsilon()));
  }
  std::string done_line(double elapsed_s, const std::filesystem::path& run_dir) const override {
    return "done: " + std::to_string(runner_.t_env()) + " steps, " + std::to_string(runner_.episodes()) +
           " episodes in " + format_eta(elapsed_s) + "; results in " + run_dir.string();
  }

 private:
  const AppConfig& config_;
  double random_return_ = 0.0;
  Window window_;
  std::deque<float> recent_;             // the last returns, for the progress display
  std::optional<marl::TestInfo> test_;   // of the test phase whose row is due
};

}  // namespace

int run_train(const AppConfig& config, const std::filesystem::path& run_dir, bool resume) {
  return run_training_loop(config, run_dir, resume, [&] { return std::make_unique<TrainTask>(config); });
}

}  // namespace spd::cli
