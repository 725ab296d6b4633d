// The key registry: one entry per field of AppConfig, built from pointers to members so a key
// cannot read one field and write another; typed conversion of raw values with messages that
// name the key; the unknown-key message with its suggestion.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "cli/config.hpp"
#include "cli/text_format.hpp"

namespace spd::cli {

RawValue RawValue::of_text(std::string t) {
  RawValue v;
  v.kind = Kind::Text;
  v.text = std::move(t);
  return v;
}
RawValue RawValue::of_bool(bool b) {
  RawValue v;
  v.kind = Kind::Bool;
  v.boolean = b;
  return v;
}
RawValue RawValue::of_integer(long long i) {
  RawValue v;
  v.kind = Kind::Integer;
  v.integer = i;
  return v;
}
RawValue RawValue::of_float(double d) {
  RawValue v;
  v.kind = Kind::Float;
  v.number = d;
  return v;
}
RawValue RawValue::of_string(std::string s) {
  RawValue v;
  v.kind = Kind::String;
  v.text = std::move(s);
  return v;
}
RawValue RawValue::of_other(std::string what) {
  RawValue v;
  v.kind = Kind::Other;
  v.text = std::move(what);
  return v;
}

namespace {

std::string describe(const RawValue& v) {
  switch (v.kind) {
    case RawValue::Kind::Text: return "'" + v.text + "'";
    case RawValue::Kind::Bool: return std::string("a boolean (") + (v.boolean ? "true" : "false") + ")";
    case RawValue::Kind::Integer: return "an integer (" + std::to_string(v.integer) + ")";
    case RawValue::Kind::Float: return "a number (" + format_double(v.number) + ")";
    case RawValue::Kind::String: return "a string (\"" + v.text + "\")";
    case RawValue::Kind::Other: return v.text;
  }
  return v.text;
}

[[noreturn]] void expected(const std::string& key, std::string_view what, const RawValue& v) {
  throw UsageError(key + ": expected " + std::string(what) + ", got " + describe(v));
}

// Whole-string numeric parses: "12abc" is an error, not 12. A leading '+' is accepted because
// people write it; std::from_chars does not.
template <class T>
bool parse_whole(std::string_view s, T& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool to_bool(const std::string& key, const RawValue& v) {
  if (v.kind == RawValue::Kind::Bool) return v.boolean;
  if (v.kind == RawValue::Kind::Text) {
    const std::string& t = v.text;
    if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
    if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  }
  expected(key, "true or false", v);
}

// Integers also accept an exactly integral number (t_max=2e6, JSON's 5.0), since that is what
// the user meant; anything fractional or out of the field's range is an error.
long long to_integer(const std::string& key, const RawValue& v, long long lo, long long hi) {
  long long result = 0;
  bool have = false;
  double as_double = 0.0;
  bool have_double = false;
  if (v.kind == RawValue::Kind::Integer) {
    result = v.integer;
    have = true;
  } else if (v.kind == RawValue::Kind::Float) {
    as_double = v.number;
    have_double = true;
  } else if (v.kind == RawValue::Kind::Text) {
    if (parse_whole(v.text, result)) {
      have = true;
    } else if (parse_whole(v.text, as_double)) {  // also catches digits beyond long long
      have_double = true;
    }
  }
  if (have_double) {
    if (!std::isfinite(as_double) || as_double != std::floor(as_double)) expected(key, "an integer", v);
    if (as_double < static_cast<double>(lo) || as_double > static_cast<double>(hi))
      throw UsageError(key + ": " + format_double(as_double) + " is out of range (" + std::to_string(lo) +
                       " to " + std::to_string(hi) + ")");
    // The range check above keeps this conversion defined (hi + 1 rounds to a power of two).
    result = static_cast<long long>(as_double);
    have = true;
  }
  if (!have) expected(key, "an integer", v);
  if (result < lo || result > hi)
    throw UsageError(key + ": " + std::to_string(result) + " is out of range (" + std::to_string(lo) + " to " +
                     std::to_string(hi) + ")");
  return result;
}

// TOML integers are signed 64-bit, so a seed above 2^63 - 1 is written (and read) as a string.
std::uint64_t to_unsigned(const std::string& key, const RawValue& v) {
  std::uint64_t result = 0;
  if (v.kind == RawValue::Kind::Integer) {
    if (v.integer < 0) throw UsageError(key + ": must be >= 0, got " + std::to_string(v.integer));
    return static_cast<std::uint64_t>(v.integer);
  }
  if (v.kind == RawValue::Kind::Text || v.kind == RawValue::Kind::String) {
    if (!v.text.empty() && v.text[0] == '-') throw UsageError(key + ": must be >= 0, got " + v.text);
    if (parse_whole(v.text, result)) return result;
    if (!v.text.empty() && std::all_of(v.text.begin(), v.text.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw UsageError(key + ": " + v.text + " is out of range (0 to 18446744073709551615)");
  }
  if (v.kind == RawValue::Kind::Float && v.number >= 0.0 && v.number == std::floor(v.number) &&
      v.number < 18446744073709551616.0)
    return static_cast<std::uint64_t>(v.number);
  expected(key, "a non-negative integer", v);
}

double to_double(const std::string& key, const RawValue& v) {
  double result = 0.0;
  bool have = false;
  if (v.kind == RawValue::Kind::Float) {
    result = v.number;
    have = true;
  } else if (v.kind == RawValue::Kind::Integer) {
    result = static_cast<double>(v.integer);
    have = true;
  } else if (v.kind == RawValue::Kind::Text) {
    have = parse_whole(v.text, result);
  }
  if (!have) expected(key, "a number", v);
  if (!std::isfinite(result)) expected(key, "a finite number", v);
  return result;
}

std::string to_text(const std::string& key, const RawValue& v) {
  if (v.kind != RawValue::Kind::Text && v.kind != RawValue::Kind::String) expected(key, "a string", v);
  // A run stores its configuration as TOML (config.toml, read back by --resume), which holds
  // UTF-8 only: a value that is not would make the run unresumable (found by fuzzing,
  // docs/reliability.md).
  if (const std::size_t at = invalid_utf8_at(v.text); at != std::string_view::npos) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(v.text[at])));
    throw UsageError(key + ": expected UTF-8 text, but byte " + std::to_string(at + 1) + " (" + hex +
                     ") is not; the run's configuration is stored as TOML, which holds UTF-8 only");
  }
  return v.text;
}

std::string join(const std::vector<std::string>& words, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += sep;
    out += words[i];
  }
  return out;
}

std::size_t choice_index(const std::string& key, const std::vector<std::string>& choices, const RawValue& v) {
  if (v.kind == RawValue::Kind::Text || v.kind == RawValue::Kind::String) {
    const auto it = std::find(choices.begin(), choices.end(), v.text);
    if (it != choices.end()) return static_cast<std::size_t>(it - choices.begin());
  }
  expected(key, "one of " + join(choices, "|"), v);
}

template <class Field>
constexpr KeyType key_type_of() {
  if constexpr (std::is_same_v<Field, bool>) return KeyType::Bool;
  else if constexpr (std::is_same_v<Field, int>) return KeyType::Int;
  else if constexpr (std::is_same_v<Field, long long>) return KeyType::Int64;
  else if constexpr (std::is_same_v<Field, std::uint64_t>) return KeyType::UInt64;
  else if constexpr (std::is_same_v<Field, double>) return KeyType::Double;
  else {
    static_assert(std::is_same_v<Field, std::string>, "no key type for this field type");
    return KeyType::String;
  }
}

template <class Section, class Field>
ConfigKey field_key(std::string name, Section AppConfig::*section, Field Section::*field, std::string doc) {
  ConfigKey k;
  k.name = name;
  k.type = key_type_of<Field>();
  k.doc = std::move(doc);
  k.get = [section, field](const AppConfig& c) -> ConfigValue {
    if constexpr (std::is_same_v<Field, int>) return static_cast<long long>((c.*section).*field);
    else return (c.*section).*field;
  };
  k.set = [name, section, field](AppConfig& c, const RawValue& v) {
    Field& target = (c.*section).*field;
    if constexpr (std::is_same_v<Field, bool>) target = to_bool(name, v);
    else if constexpr (std::is_same_v<Field, int>)
      target = static_cast<int>(to_integer(name, v, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    else if constexpr (std::is_same_v<Field, long long>)
      target = to_integer(name, v, std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max());
    else if constexpr (std::is_same_v<Field, std::uint64_t>) target = to_unsigned(name, v);
    else if constexpr (std::is_same_v<Field, double>) target = to_double(name, v);
    else target = to_text(name, v);
  };
  return k;
}

// A field that takes one of a fixed set of words: an enum (words[i] names values[i]) or a
// string restricted to the words.
template <class Section, class Field>
ConfigKey choice_key(std::string name, Section AppConfig::*section, Field Section::*field,
                     std::vector<std::string> words, std::vector<Field> values, std::string doc) {
  ConfigKey k;
  k.name = name;
  k.type = KeyType::Choice;
  k.doc = std::move(doc);
  k.choices = words;
  k.get = [section, field, words, values](const AppConfig& c) -> ConfigValue {
    const Field& current = (c.*section).*field;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (values[i] == current) return words[i];
    if constexpr (std::is_same_v<Field, std::string>) return current;  // set in code; validate() reports it
    else return std::string("<invalid>");
  };
  k.set = [name, section, field, words, values](AppConfig& c, const RawValue& v) {
    (c.*section).*field = values[choice_index(name, words, v)];
  };
  return k;
}

std::vector<ConfigKey> build_registry() {
  using envs::MpeTagConfig;
  using envs::PreyControl;
  using marl::OptimizerKind;
  using marl::QmixConfig;
  using url::Algorithm;
  using url::DiaynReward;
  using url::GwValue;
  using url::GwNumerics;
  using url::GwStopping;
  using url::GraphScale;
  using url::WurlRewards;
  using url::SkillOrder;
  using url::SkillSchedule;
  using url::TargetSampling;
  using url::UrlConfig;
  constexpr auto run = &AppConfig::run;
  constexpr auto env = &AppConfig::env;
  constexpr auto mpe = &AppConfig::mpe;
  constexpr auto football = &AppConfig::football;
  using envs::FootballConfig;
  constexpr auto qmix = &AppConfig::qmix;
  constexpr auto url = &AppConfig::url;
  constexpr auto finetune = &AppConfig::finetune;
  using url::FinetuneConfig;
  std::vector<ConfigKey> k;
  k.push_back(field_key("run.name", run, &RunConfig::name,
                        "run directory name under runs/ (empty: <env>-qmix-<date>-<time>)"));
  k.push_back(field_key("run.seed", run, &RunConfig::seed, "random seed (networks, exploration, environments)"));
  k.push_back(field_key("run.t_max", run, &RunConfig::t_max, "environment steps to train for"));
  k.push_back(field_key("run.test_interval", run, &RunConfig::test_interval,
                        "environment steps between greedy test phases"));
  k.push_back(field_key("run.test_nepisode", run, &RunConfig::test_nepisode, "episodes per test phase"));
  k.push_back(field_key("run.log_interval", run, &RunConfig::log_interval,
                        "environment steps between training rows of metrics.csv"));
  k.push_back(field_key("run.checkpoint_interval", run, &RunConfig::checkpoint_interval,
                        "environment steps between checkpoints"));
  k.push_back(field_key("run.keep_checkpoints", run, &RunConfig::keep_checkpoints,
                        "newest checkpoints kept (older ones of this run are deleted)"));
  k.push_back(field_key("run.threads", run, &RunConfig::threads, "worker threads (0 = all cores)"));

  k.push_back(choice_key("env.name", env, &EnvSelection::name, {"mpe_tag", "football"},
                         {std::string("mpe_tag"), std::string("football")},
                         "environment: MPE predator-prey, or GRF-like football (3 vs 1 with keeper)"));
  k.push_back(choice_key("env.preset", env, &EnvSelection::preset, preset_names(), preset_names(),
                         "named mpe.* values, applied before any explicit mpe.* key"));

  k.push_back(field_key("mpe.num_predators", mpe, &MpeTagConfig::num_predators,
                        "predators (PettingZoo's adversaries)"));
  k.push_back(field_key("mpe.num_prey", mpe, &MpeTagConfig::num_prey, "prey (PettingZoo's good agents)"));
  k.push_back(field_key("mpe.num_landmarks", mpe, &MpeTagConfig::num_landmarks, "obstacles"));
  k.push_back(field_key("mpe.episode_limit", mpe, &MpeTagConfig::episode_limit,
                        "steps per episode (PettingZoo's max_cycles)"));
  k.push_back(field_key("mpe.observe_velocities", mpe, &MpeTagConfig::observe_velocities,
                        "observations include the other prey's velocities"));
  k.push_back(choice_key("mpe.prey_control", mpe, &MpeTagConfig::prey_control, {"learner", "random", "scripted"},
                         {PreyControl::Learner, PreyControl::Random, PreyControl::Scripted},
                         "who moves the prey: the learner, uniform random actions, or a flee heuristic"));
  k.push_back(field_key("mpe.prey_keeps_learner_slot", mpe, &MpeTagConfig::prey_keeps_learner_slot,
                        "a random/scripted prey stays a (non-acting) learner agent, as SPD downstream"));

  k.push_back(field_key("football.map_style", football, &FootballConfig::map_style,
                        "SPD map style 0-7: court, random start, possession change (docs/football.md)"));
  k.push_back(field_key("football.episode_limit", football, &FootballConfig::episode_limit,
                        "steps per episode (100 ms each; SPD's wrapper: 150)"));
  k.push_back(field_key("football.game_duration", football, &FootballConfig::game_duration,
                        "GRF game_duration in engine steps (the scenario: 400)"));
  k.push_back(field_key("football.right_difficulty", football, &FootballConfig::right_difficulty,
                        "built-in opponents' difficulty (GRF default 0.6)"));
  k.push_back(field_key("football.left_difficulty", football, &FootballConfig::left_difficulty,
                        "our keeper's AI and our players' stats (GRF default 1.0)"));
  k.push_back(field_key("football.win_reward", football, &FootballConfig::win_reward,
                        "reward of the step our team scores (SPD: 100; map style 7 pays a tenth)"));
  k.push_back(field_key("football.end_reward", football, &FootballConfig::end_reward,
                        "reward of any other terminal step (SPD: -1)"));

  k.push_back(field_key("qmix.rnn_hidden_dim", qmix, &QmixConfig::rnn_hidden_dim, "agent GRU width (pymarl: 64)"));
  k.push_back(choice_key("qmix.mixer", qmix, &QmixConfig::mixer, {"qmix", "qplex"},
                         {marl::MixerKind::Qmix, marl::MixerKind::Qplex},
                         "mixing network: QMIX's monotone mixer, or QPLEX's duplex dueling one (docs/qmix.md)"));
  k.push_back(field_key("qmix.mixing_embed_dim", qmix, &QmixConfig::mixing_embed_dim, "QMIX mixer embedding width"));
  k.push_back(field_key("qmix.hypernet_embed", qmix, &QmixConfig::hypernet_embed,
                        "hypernetwork hidden width (QMIX; QPLEX's W and V)"));
  k.push_back(field_key("qmix.qplex_kernels", qmix, &QmixConfig::qplex_kernels, "QPLEX attention heads (pymarl2: 4)"));
  k.push_back(field_key("qmix.qplex_adv_layers", qmix, &QmixConfig::qplex_adv_layers,
                        "QPLEX: layers of each attention head's networks, 1-3 (pymarl2: 2)"));
  k.push_back(field_key("qmix.qplex_adv_embed", qmix, &QmixConfig::qplex_adv_embed,
                        "QPLEX: hidden width of the attention heads (pymarl2: 64)"));
  k.push_back(field_key("qmix.obs_last_action", qmix, &QmixConfig::obs_last_action,
                        "agent input includes the one-hot last action"));
  k.push_back(field_key("qmix.obs_agent_id", qmix, &QmixConfig::obs_agent_id,
                        "agent input includes the one-hot agent id"));
  k.push_back(field_key("qmix.gamma", qmix, &QmixConfig::gamma, "discount factor"));
  k.push_back(field_key("qmix.td_lambda", qmix, &QmixConfig::td_lambda, "TD(lambda) targets (0 = one-step)"));
  k.push_back(field_key("qmix.double_q", qmix, &QmixConfig::double_q, "double Q-learning targets"));
  k.push_back(choice_key("qmix.optimizer", qmix, &QmixConfig::optimizer, {"adam", "rmsprop"},
                         {OptimizerKind::Adam, OptimizerKind::RMSprop}, "optimizer"));
  k.push_back(field_key("qmix.lr", qmix, &QmixConfig::lr, "learning rate"));
  k.push_back(field_key("qmix.adam_beta1", qmix, &QmixConfig::adam_beta1, "Adam first-moment decay"));
  k.push_back(field_key("qmix.adam_beta2", qmix, &QmixConfig::adam_beta2, "Adam second-moment decay"));
  k.push_back(field_key("qmix.adam_eps", qmix, &QmixConfig::adam_eps, "Adam epsilon"));
  k.push_back(field_key("qmix.rmsprop_alpha", qmix, &QmixConfig::rmsprop_alpha, "RMSprop smoothing constant"));
  k.push_back(field_key("qmix.rmsprop_eps", qmix, &QmixConfig::rmsprop_eps, "RMSprop epsilon"));
  k.push_back(field_key("qmix.grad_norm_clip", qmix, &QmixConfig::grad_norm_clip, "gradient norm clip"));
  k.push_back(field_key("qmix.target_update_interval", qmix, &QmixConfig::target_update_interval,
                        "episodes between hard target-network copies"));
  k.push_back(field_key("qmix.buffer_size", qmix, &QmixConfig::buffer_size, "replay buffer capacity (episodes)"));
  k.push_back(field_key("qmix.batch_size", qmix, &QmixConfig::batch_size, "episodes per update"));
  k.push_back(field_key("qmix.epsilon_start", qmix, &QmixConfig::epsilon_start, "initial exploration epsilon"));
  k.push_back(field_key("qmix.epsilon_finish", qmix, &QmixConfig::epsilon_finish, "final exploration epsilon"));
  k.push_back(field_key("qmix.epsilon_anneal_time", qmix, &QmixConfig::epsilon_anneal_time,
                        "environment steps of linear epsilon annealing"));
  k.push_back(field_key("qmix.bootstrap_time_limit", qmix, &QmixConfig::bootstrap_time_limit,
                        "bootstrap at the episode limit instead of treating it as terminal"));

  k.push_back(choice_key("url.algorithm", url, &UrlConfig::algorithm, {"spd", "diayn", "wurl"},
                         {Algorithm::Spd, Algorithm::Diayn, Algorithm::Wurl},
                         "unsupervised reward of pretrain: SPD (GW of synergy graphs), DIAYN or WURL"));
  k.push_back(field_key("url.skills", url, &UrlConfig::skills, "Z: skills, each a separate joint policy"));
  k.push_back(choice_key("url.skill_order", url, &UrlConfig::skill_order, {"round_robin", "random"},
                         {SkillOrder::RoundRobin, SkillOrder::Random},
                         "which skill plays the next episode: in turn (reference) or drawn uniformly"));
  k.push_back(choice_key("url.schedule", url, &UrlConfig::schedule, {"sequential", "rounds"},
                         {SkillSchedule::Sequential, SkillSchedule::Rounds},
                         "one skill's episode at a time (reference), or rounds of every skill in parallel"));
  k.push_back(field_key("url.workers", url, &UrlConfig::workers,
                        "rounds: threads that play a round's skills (each gets run.threads / workers)"));
  k.push_back(field_key("url.t_start", url, &UrlConfig::t_start,
                        "environment steps (all skills) that only fill the caches before any reward or update"));
  k.push_back(field_key("url.beta_r", url, &UrlConfig::beta_r, "pseudo-reward scale (reference: 1 MPE, 10 football)"));
  k.push_back(field_key("url.cache_size", url, &UrlConfig::cache_size, "graphs (features) kept per skill"));
  k.push_back(field_key("url.target_batch", url, &UrlConfig::target_batch,
                        "B: graphs of each other skill a segment is compared with"));
  k.push_back(choice_key("url.target_sampling", url, &UrlConfig::target_sampling, {"recent", "uniform"},
                         {TargetSampling::Recent, TargetSampling::Uniform},
                         "target batch: the newest graphs of the other skill (reference) or a uniform draw"));
  k.push_back(field_key("url.max_segment", url, &UrlConfig::max_segment,
                        "steps after which a segment is closed and rewarded"));
  k.push_back(field_key("url.gw_beta", url, &UrlConfig::gw_beta, "SPD: proximal GW regularisation weight"));
  k.push_back(field_key("url.gw_outer_iterations", url, &UrlConfig::gw_outer_iterations,
                        "SPD: proximal GW outer iterations (at most)"));
  k.push_back(field_key("url.gw_inner_iterations", url, &UrlConfig::gw_inner_iterations,
                        "SPD: Sinkhorn iterations per outer step (at most)"));
  k.push_back(field_key("url.gw_outer_tol", url, &UrlConfig::gw_outer_tol,
                        "SPD: outer tolerance (relative L1 change of the plan)"));
  k.push_back(field_key("url.gw_inner_tol", url, &UrlConfig::gw_inner_tol,
                        "SPD: Sinkhorn tolerance (relative L1 change of the dual)"));
  k.push_back(field_key("url.sparse_return", url, &UrlConfig::sparse_return,
                        "SPD ablation: the whole matched sum on the segment's last step"));
  k.push_back(field_key("url.no_match", url, &UrlConfig::no_match,
                        "SPD ablation: identity matching rho(t) = t instead of the optimal one"));
  k.push_back(field_key("url.suboptimal_outer_iterations", url, &UrlConfig::suboptimal_outer_iterations,
                        "SPD ablation: > 0 computes the matching with this many outer iterations"));
  k.push_back(choice_key("url.gw_value", url, &UrlConfig::gw_value, {"squared", "root"},
                         {GwValue::Squared, GwValue::Root},
                         "SPD: d_gw as the squared-loss GW value (reference) or its square root"));
  k.push_back(choice_key("url.gw_numerics", url, &UrlConfig::gw_numerics, {"safe", "reference"},
                         {GwNumerics::Safe, GwNumerics::Reference},
                         "SPD: GW numerics: shifted exp with log-domain re-solve, or the reference's plain exp and "
                         "+1e-10 guards (large graphs collapse to d_gw = 0)"));
  k.push_back(choice_key("url.gw_stopping", url, &UrlConfig::gw_stopping, {"per_problem", "batch_wide"},
                         {GwStopping::PerProblem, GwStopping::BatchWide},
                         "SPD: each GW problem stops on its own tolerance, or the whole batch iterates until "
                         "all have converged (reference)"));
  k.push_back(choice_key("url.graph_scale", url, &UrlConfig::graph_scale, {"none", "mean_distance"},
                         {GraphScale::None, GraphScale::MeanDistance},
                         "SPD: synergy graphs as they are (reference), or each divided by its mean node distance "
                         "(the reward then measures shape only)"));
  k.push_back(choice_key("url.diayn_reward", url, &UrlConfig::diayn_reward, {"floored", "paper"},
                         {DiaynReward::Floored, DiaynReward::Paper},
                         "DIAYN: max(log q, 10 log(1/Z)) (reference) or log q - log p(z) (paper)"));
  k.push_back(field_key("url.disc_hidden", url, &UrlConfig::disc_hidden, "DIAYN: discriminator hidden width"));
  k.push_back(field_key("url.disc_lr", url, &UrlConfig::disc_lr, "DIAYN: discriminator Adam learning rate"));
  k.push_back(field_key("url.disc_batch", url, &UrlConfig::disc_batch,
                        "DIAYN: samples per discriminator update (one per episode)"));
  k.push_back(field_key("url.wurl_projections", url, &UrlConfig::wurl_projections,
                        "WURL: random projections of the sliced transport estimate"));
  k.push_back(choice_key("url.wurl_rewards", url, &UrlConfig::wurl_rewards, {"aligned", "reference"},
                         {WurlRewards::Aligned, WurlRewards::Reference},
                         "WURL: each step gets its own transport cost, or the reference's gather order (costs "
                         "permuted among steps; sums unchanged)"));

  k.push_back(field_key("finetune.from", finetune, &FinetuneConfig::from,
                        "pretraining run directory whose skills start the teams (empty: QMIX from scratch)"));
  k.push_back(field_key("finetune.skill", finetune, &FinetuneConfig::skill,
                        "-1: select the best of all skills; K: fine-tune skill K only"));
  k.push_back(field_key("finetune.judge_t", finetune, &FinetuneConfig::judge_t,
                        "environment steps of the selection phase (reference: 100k MPE, 1M football)"));
  k.push_back(field_key("finetune.reward_alpha", finetune, &FinetuneConfig::reward_alpha,
                        "selection score: alpha * score + (1 - alpha) * mean greedy test return"));
  k.push_back(choice_key("finetune.schedule", finetune, &FinetuneConfig::schedule, {"sequential", "rounds"},
                         {url::SkillSchedule::Sequential, url::SkillSchedule::Rounds},
                         "selection phase: candidates in turn (reference), or rounds of all in parallel"));
  k.push_back(field_key("finetune.workers", finetune, &FinetuneConfig::workers,
                        "rounds: threads that play the candidates of a round (each gets run.threads / workers); under mpirun, in each process"));
  k.push_back(field_key("finetune.select_epsilon_start", finetune, &FinetuneConfig::select_epsilon_start,
                        "exploration epsilon at the start of the selection phase"));
  k.push_back(field_key("finetune.select_epsilon_finish", finetune, &FinetuneConfig::select_epsilon_finish,
                        "exploration epsilon at the end of its annealing in the selection phase"));
  k.push_back(field_key("finetune.select_epsilon_anneal_time", finetune, &FinetuneConfig::select_epsilon_anneal_time,
                        "environment steps of epsilon annealing in the selection phase"));
  k.push_back(field_key("finetune.load_mixer", finetune, &FinetuneConfig::load_mixer,
                        "start from the pretrained mixer too (default: true for football, false for MPE)"));
  k.push_back(field_key("finetune.load_optim", finetune, &FinetuneConfig::load_optim,
                        "start from the pretrained Adam state too (default: true for football, false for MPE)"));
  return k;
}

// Levenshtein distance of a and b if it is at most `limit`, else limit + 1: only distances
// within the suggestion's tolerance matter, and the bound lets a name far longer or shorter
// than a key skip the table (a long unknown key against every key was most of the
// configuration fuzz target's time, docs/reliability.md).
std::size_t edit_distance_within(std::string_view a, std::string_view b, std::size_t limit) {
  const std::size_t gap = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  if (gap > limit) return limit + 1;
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    std::size_t smallest = row[0];
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diagonal = above;
      smallest = std::min(smallest, row[j]);
    }
    if (smallest > limit) return limit + 1;  // every later row is at least this
  }
  return std::min(row[b.size()], limit + 1);
}

std::string section_of(std::string_view name) {
  const auto dot = name.find('.');
  return std::string(dot == std::string_view::npos ? std::string_view{} : name.substr(0, dot));
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names{"simple_tag_v2", "spd", "spd_downstream"};
  return names;
}

envs::MpeTagConfig mpe_preset(std::string_view name) {
  if (name == "simple_tag_v2") return envs::simple_tag_v2_preset();
  if (name == "spd") return envs::spd_tag_preset();
  if (name == "spd_downstream") return envs::spd_tag_downstream_preset();
  throw UsageError("env.preset: expected one of " + join(preset_names(), "|") + ", got '" + std::string(name) + "'");
}

const std::vector<ConfigKey>& config_keys() {
  static const std::vector<ConfigKey> keys = build_registry();
  return keys;
}

const ConfigKey* find_key(std::string_view name) {
  for (const ConfigKey& k : config_keys())
    if (k.name == name) return &k;
  return nullptr;
}

std::string unknown_key_message(std::string_view name) {
  const auto& keys = config_keys();
  std::vector<std::string> names;
  for (const ConfigKey& k : keys) names.push_back(k.name);
  // A bare section name ("qmix = 3", "qmix=3") is a common slip worth its own message.
  std::vector<std::string> in_section;
  for (const std::string& n : names)
    if (section_of(n) == name) in_section.push_back(n);
  if (!in_section.empty())
    return std::string(1, '\'').append(name).append("' is a section, not a key; its keys: ") + join(in_section, ", ");

  // Suggest the nearest key within the tolerance; a name without a section is also compared
  // with each key's last part, so "lr" suggests "qmix.lr".
  const std::size_t tolerance = std::clamp<std::size_t>(name.size() / 3, 1, 3);
  const bool has_section = name.find('.') != std::string_view::npos;
  std::size_t best = tolerance + 1;
  const std::string* suggestion = nullptr;
  for (const std::string& n : names) {
    std::size_t d = edit_distance_within(name, n, tolerance);
    if (!has_section)
      d = std::min(d, edit_distance_within(name, std::string_view(n).substr(n.find('.') + 1), tolerance));
    if (d < best) {
      best = d;
      suggestion = &n;
    }
  }
  // A misspelt table name ([qmixx]) is nearest to its section.
  std::vector<std::string> sections;
  for (const std::string& n : names)
    if (sections.empty() || sections.back() != section_of(n)) sections.push_back(section_of(n));
  if (!has_section)
    for (const std::string& section : sections)
      if (const std::size_t d = edit_distance_within(name, section, tolerance); d < best) {
        best = d;
        suggestion = &section;
      }
  std::string message = "unknown key '" + std::string(name) + "'";
  if (suggestion) message += "; did you mean '" + *suggestion + "'?";
  return message + " valid keys: " + join(names, ", ");
}

std::string type_label(const ConfigKey& key) {
  switch (key.type) {
    case KeyType::Bool: return "bool";
    case KeyType::Int: return "int";
    case KeyType::Int64: return "int64";
    case KeyType::UInt64: return "uint64";
    case KeyType::Double: return "float";
    case KeyType::String: return "string";
    case KeyType::Choice: return join(key.choices, "|");
  }
  return "?";
}

std::string format_value(const ConfigValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, double>) return format_double(x);
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else return std::to_string(x);
      },
      v);
}

std::string key_text(const AppConfig& config, std::string_view key) {
  const ConfigKey* k = find_key(key);
  if (!k) throw std::logic_error("key_text: '" + std::string(key) + "' is not a configuration key");
  return format_value(k->get(config));
}

std::string toml_literal(const ConfigValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return toml_quote(*s);
  if (const auto* d = std::get_if<double>(&v)) {
    std::string t = format_double(*d);
    // TOML reads "1" as an integer; keep floats visibly floats.
    if (t.find_first_of(".eEni") == std::string::npos) t += ".0";
    return t;
  }
  if (const auto* u = std::get_if<std::uint64_t>(&v);
      u && *u > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    return toml_quote(std::to_string(*u));
  return format_value(v);
}

}  // namespace spd::cli
