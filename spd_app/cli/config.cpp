// Validation and resolution of AppConfig: which source wins, and what a valid run is.
#include "cli/config.hpp"

#include <algorithm>

namespace spd::cli {

namespace {

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

// The layers' validate() messages name the field as "qmix.lr must ..." or as
// "MpeTagConfig: num_prey must ..."; both are given as "<section>.<field> must ...".
std::string with_section(const std::string& section, std::string message) {
  if (message.empty() || message.rfind(section + ".", 0) == 0) return message;
  if (const auto colon = message.find(": "); colon != std::string::npos && colon > 0 &&
                                             message.substr(0, colon).find(' ') == std::string::npos)
    message.erase(0, colon + 2);
  return section + "." + message;
}

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.' || c == '+' || c == '=' || c == '@' || c == ',';
}

}  // namespace

std::string RunConfig::first_problem() const {
  // The name becomes a directory under runs/: one path component, nothing a shell or another
  // file system would have trouble with.
  if (!std::all_of(name.begin(), name.end(), is_name_char))
    return "run.name may contain only letters, digits and _ - . + = @ , (got '" + name + "')";
  if (name == "." || name == "..") return "run.name must not be '.' or '..'";
  if (t_max < 1) return "run.t_max must be >= 1 (got " + std::to_string(t_max) + ")";
  if (test_interval < 1) return "run.test_interval must be >= 1 (got " + std::to_string(test_interval) + ")";
  if (test_nepisode < 1) return "run.test_nepisode must be >= 1 (got " + std::to_string(test_nepisode) + ")";
  if (log_interval < 1) return "run.log_interval must be >= 1 (got " + std::to_string(log_interval) + ")";
  if (checkpoint_interval < 1)
    return "run.checkpoint_interval must be >= 1 (got " + std::to_string(checkpoint_interval) + ")";
  if (keep_checkpoints < 1) return "run.keep_checkpoints must be >= 1 (got " + std::to_string(keep_checkpoints) + ")";
  if (threads < 0) return "run.threads must be >= 0, 0 meaning all cores (got " + std::to_string(threads) + ")";
  return {};
}

std::string AppConfig::first_problem() const {
  if (std::string m; !run.is_valid(&m)) return m;
  if (env.name != "mpe_tag" && env.name != "football")
    return "env.name must be mpe_tag or football (got '" + env.name + "')";
  const auto& presets = preset_names();
  if (std::find(presets.begin(), presets.end(), env.preset) == presets.end())
    return "env.preset must be one of simple_tag_v2, spd, spd_downstream (got '" + env.preset + "')";
  if (std::string m; !mpe.is_valid(&m)) return with_section("mpe", m);
  if (std::string m; !football.is_valid(&m)) return with_section("football", m);
  if (std::string m; !qmix.is_valid(&m)) return with_section("qmix", m);
  if (std::string m; !url.is_valid(&m)) return with_section("url", m);
  if (std::string m; !finetune.is_valid(&m)) return with_section("finetune", m);
  return {};
}

Assignment parse_override(std::string_view key_value) {
  const auto eq = key_value.find('=');
  if (eq == std::string_view::npos)
    throw UsageError("expected key=value, got '" + std::string(key_value) + "' (see spd_app config --list)");
  Assignment a;
  a.key = trim(key_value.substr(0, eq));
  if (a.key.empty()) throw UsageError("expected key=value, got '" + std::string(key_value) + "' (no key)");
  if (!find_key(a.key)) throw UsageError(unknown_key_message(a.key));
  a.value = RawValue::of_text(trim(key_value.substr(eq + 1)));
  return a;
}

AppConfig resolve_config(std::span<const Assignment> assignments) {
  AppConfig config;
  auto apply = [&config](const Assignment& a) {
    const ConfigKey* key = find_key(a.key);
    try {
      if (!key) throw UsageError(unknown_key_message(a.key));
      key->set(config, a.value);
    } catch (const UsageError& e) {
      if (a.origin.empty()) throw;
      throw UsageError(a.origin + ": " + e.what());
    }
  };
  // The preset first, wherever it was given, so explicit mpe.* keys always win over it.
  for (const Assignment& a : assignments)
    if (a.key == "env.preset") apply(a);
  config.mpe = mpe_preset(config.env.preset);
  for (const Assignment& a : assignments)
    if (a.key != "env.preset") apply(a);
  return config;
}

void require_valid(const AppConfig& config) {
  if (std::string m; !config.is_valid(&m)) throw UsageError("invalid configuration: " + m);
}

AppConfig load_config(const std::optional<std::filesystem::path>& file, std::span<const std::string> overrides) {
  std::vector<Assignment> assignments;
  if (file) assignments = read_config_file(*file);
  for (const std::string& o : overrides) assignments.push_back(parse_override(o));
  AppConfig config = resolve_config(assignments);
  require_valid(config);
  return config;
}

AppConfig load_resume_config(const std::filesystem::path& config_toml, std::span<const std::string> overrides) {
  std::vector<Assignment> assignments = read_config_file(config_toml);
  for (const std::string& o : overrides) {
    Assignment a = parse_override(o);
    if (a.key != "run.t_max")
      throw UsageError("--resume: '" + a.key +
                       "' cannot be changed when resuming (the checkpoint was made with the stored value); "
                       "only run.t_max may be overridden, to extend the run");
    assignments.push_back(std::move(a));
  }
  AppConfig config = resolve_config(assignments);
  require_valid(config);
  return config;
}

std::vector<std::string> config_differences(const AppConfig& a, const AppConfig& b) {
  std::vector<std::string> keys;
  for (const ConfigKey& k : config_keys())
    if (k.get(a) != k.get(b)) keys.push_back(k.name);
  return keys;
}

}  // namespace spd::cli
