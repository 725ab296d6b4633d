#include "cli/command_config.hpp"

#include <filesystem>
#include <system_error>
#include <utility>

#include "cli/errors.hpp"

namespace spd::cli {

namespace fs = std::filesystem;

ConfigFor parse_config_for(std::string_view word) {
  if (word == "train") return ConfigFor::Train;
  if (word == "pretrain") return ConfigFor::Pretrain;
  if (word == "finetune") return ConfigFor::Finetune;
  throw UsageError("--for: expected train, pretrain or finetune (got '" + std::string(word) + "')");
}

std::optional<std::uint64_t> parse_seed_option(const std::string& text, const char* option) {
  if (text.empty()) return std::nullopt;
  AppConfig scratch;
  try {
    find_key("run.seed")->set(scratch, RawValue::of_text(text));  // run.seed's rules and messages
  } catch (const UsageError& e) {
    throw UsageError(std::string(option) + ": " + e.what());
  }
  return scratch.run.seed;
}

const std::vector<std::string>& network_shape_keys() {
  static const std::vector<std::string> keys{"qmix.rnn_hidden_dim",   "qmix.mixer",           "qmix.mixing_embed_dim",
                                             "qmix.hypernet_embed",   "qmix.qplex_kernels",   "qmix.qplex_adv_layers",
                                             "qmix.qplex_adv_embed",  "qmix.obs_last_action", "qmix.obs_agent_id"};
  return keys;
}

namespace {

// The user's own sources in their order: --config, --env, the command's flags, overrides.
std::vector<Assignment> user_sources(ConfigFor command, const CommandSources& s) {
  std::vector<Assignment> user;
  if (!s.config_file.empty()) user = read_config_file(s.config_file);
  if (!s.env.empty()) user.push_back(Assignment{"env.name", RawValue::of_text(s.env), "--env"});
  if (command == ConfigFor::Pretrain) {
    if (!s.algo.empty()) user.push_back(Assignment{"url.algorithm", RawValue::of_text(s.algo), "--algo"});
    if (s.skills != 0) user.push_back(Assignment{"url.skills", RawValue::of_integer(s.skills), "--skills"});
  }
  if (command == ConfigFor::Finetune) {
    if (!s.from.empty()) user.push_back(Assignment{"finetune.from", RawValue::of_string(s.from), "--from"});
    if (s.skill >= 0) user.push_back(Assignment{"finetune.skill", RawValue::of_integer(s.skill), "--skill"});
    if (s.map_style >= 0) {
      if (!find_key("football.map_style")) throw UsageError("--map-style: this build has no football environment");
      user.push_back(Assignment{"football.map_style", RawValue::of_integer(s.map_style), "--map-style"});
    }
  }
  for (const std::string& o : s.overrides) user.push_back(parse_override(o));
  return user;
}

// What the command puts below the user's sources.
std::vector<Assignment> command_defaults(ConfigFor command, const AppConfig& user_only) {
  std::vector<Assignment> below;
  if (command == ConfigFor::Pretrain) {
    below.push_back(Assignment{"env.preset", RawValue::of_text("spd"), "pretrain"});
    if (user_only.env.name == "football")
      below.push_back(Assignment{"url.beta_r", RawValue::of_float(10.0), "pretrain (football)"});
  }
  if (command == ConfigFor::Finetune && !user_only.finetune.from.empty()) {
    const fs::path pre_toml = fs::path(user_only.finetune.from) / "config.toml";
    std::error_code ec;
    if (fs::is_regular_file(pre_toml, ec)) {  // a missing run is reported by the command
      const AppConfig pre = load_config(pre_toml, {});
      for (const std::string& key : network_shape_keys())
        below.push_back(Assignment{key, RawValue::of_text(format_value(find_key(key)->get(pre))), "the pretraining run"});
      const bool football = user_only.env.name == "football";
      for (const char* key : {"finetune.load_mixer", "finetune.load_optim"})
        below.push_back(Assignment{key, RawValue::of_bool(football), "finetune"});
    }
  }
  return below;
}

}  // namespace

AppConfig build_command_config(ConfigFor command, const CommandSources& sources) {
  std::vector<Assignment> user = user_sources(command, sources);
  std::vector<Assignment> all = command_defaults(command, resolve_config(user));
  for (Assignment& a : user) all.push_back(std::move(a));
  AppConfig config = resolve_config(all);
  require_valid(config);
  return config;
}

AppConfig resume_config(const std::string& run_dir, const std::string& config_file, const std::string& env,
                        const std::vector<std::string>& overrides) {
  if (run_dir.empty()) throw UsageError("--resume needs --run-dir DIR (the run to continue)");
  if (!config_file.empty())
    throw UsageError("--resume takes the configuration from the run's config.toml; drop --config");
  const fs::path dir = run_dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError("--resume: run directory '" + dir.string() + "' does not exist");
  if (!fs::is_regular_file(dir / "config.toml", ec))
    throw UsageError("--resume: '" + dir.string() + "' is not a run directory (no config.toml)");
  AppConfig config = load_resume_config(dir / "config.toml", overrides);
  if (!env.empty() && env != config.env.name)
    throw UsageError("--resume: the run in '" + dir.string() + "' uses --env " + config.env.name + ", not " + env);
  return config;
}

}  // namespace spd::cli
