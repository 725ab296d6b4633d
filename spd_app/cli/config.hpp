#pragma once
// The one place for spd_app's configuration: the structs, a registry of every dotted key
// (type, doc, accessor), TOML/JSON files and key=value overrides, and the TOML dump that a run
// directory stores and --resume reads back. Precedence, lowest first:
//   struct defaults <- env.preset (resets every mpe.* key) <- files <- command-line overrides.
// The preset is applied before any explicit mpe.* key wherever either appears, so
// `mpe.num_prey=2 env.preset=spd` keeps the two prey.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/validity.hpp"
#include "cli/errors.hpp"
#include "envs/football_config.hpp"
#include "envs/mpe_config.hpp"
#include "marl/qmix_config.hpp"
#include "url/finetune_config.hpp"
#include "url/url_config.hpp"

namespace spd::cli {

struct RunConfig : Validated<RunConfig> {
  std::string name;                     // run directory name under runs/ (empty: env-algo-time)
  std::uint64_t seed = 1;
  long long t_max = 200000;             // environment steps to train for
  long long test_interval = 10000;      // steps between greedy test phases
  int test_nepisode = 32;               // episodes per test phase
  long long log_interval = 10000;       // steps between metrics rows
  long long checkpoint_interval = 50000;
  int keep_checkpoints = 2;             // newest checkpoints kept; older ones are deleted
  int threads = 0;                      // 0 = all cores

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

struct EnvSelection {
  std::string name = "mpe_tag";           // mpe_tag | football
  std::string preset = "spd_downstream";  // simple_tag_v2 | spd | spd_downstream
};

struct AppConfig : Validated<AppConfig> {
  RunConfig run;
  EnvSelection env;
  // Initialised from the default preset so that AppConfig{} is already what resolution gives.
  envs::MpeTagConfig mpe = envs::spd_tag_downstream_preset();
  envs::FootballConfig football;  // env.name = football (GRF academy_3_vs_1_with_keeper)
  marl::QmixConfig qmix;
  url::UrlConfig url;  // unsupervised pretraining (the pretrain and evaluate commands)
  url::FinetuneConfig finetune;  // downstream fine-tuning from pretrained skills (finetune)

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

// env.preset names, and the mpe.* values one gives (throws UsageError for an unknown name).
const std::vector<std::string>& preset_names();
envs::MpeTagConfig mpe_preset(std::string_view name);

// ---- the key registry ----------------------------------------------------------------------

enum class KeyType { Bool, Int, Int64, UInt64, Double, String, Choice };

// A value as it arrives: untyped text from the command line, or a typed scalar from a file.
struct RawValue {
  enum class Kind { Text, Bool, Integer, Float, String, Other };
  Kind kind = Kind::Text;
  std::string text;  // Text and String; for Other, what it is ("an array", "a table")
  bool boolean = false;
  long long integer = 0;
  double number = 0.0;

  static RawValue of_text(std::string text);
  static RawValue of_bool(bool value);
  static RawValue of_integer(long long value);
  static RawValue of_float(double value);
  static RawValue of_string(std::string value);
  static RawValue of_other(std::string what);
};

// What a key holds: bool, the integer types, double, or text (String and Choice keys).
using ConfigValue = std::variant<bool, long long, std::uint64_t, double, std::string>;

struct ConfigKey {
  std::string name;                  // dotted: "qmix.lr"
  KeyType type = KeyType::String;
  std::string doc;                   // one line
  std::vector<std::string> choices;  // Choice keys: the accepted words
  std::function<ConfigValue(const AppConfig&)> get;
  // Converts and stores; throws UsageError "<name>: expected ..., got ..." on a bad value.
  std::function<void(AppConfig&, const RawValue&)> set;
};

// Every key, in section order (run, env, mpe, football, qmix, url, finetune), each field of the structs exactly once.
const std::vector<ConfigKey>& config_keys();
const ConfigKey* find_key(std::string_view name);  // nullptr when unknown
// "unknown key 'qmix.lrr'; did you mean 'qmix.lr'? valid keys: ..."
std::string unknown_key_message(std::string_view name);

std::string type_label(const ConfigKey& key);      // "int", "float", "adam|rmsprop", ...
std::string format_value(const ConfigValue& v);    // for people: 0.001, adam, true
std::string toml_literal(const ConfigValue& v);    // for TOML: 0.001, "adam", true
// The value of a registered key as format_value writes it, e.g. key_text(c, "url.algorithm") is
// "spd": the registry's words, so no other code spells an enum (throws std::logic_error when the
// key is not registered).
std::string key_text(const AppConfig& config, std::string_view key);

// ---- sources -------------------------------------------------------------------------------

struct Assignment {
  std::string key;     // a registered key (checked when the assignment is made)
  RawValue value;
  std::string origin;  // prefixed to errors: "config file 'a.toml'"; empty for the command line
};

// "key=value" from the command line; throws UsageError for a missing '=' or an unknown key.
Assignment parse_override(std::string_view key_value);
// One assignment per leaf of a TOML (.toml) or JSON (.json) file; nested tables and dotted keys
// both name a key. Throws UsageError for a missing file, a syntax error or an unknown key.
std::vector<Assignment> read_config_file(const std::filesystem::path& file);

// Defaults <- preset <- assignments in order (later wins). Does not validate.
AppConfig resolve_config(std::span<const Assignment> assignments);
// Throws UsageError("invalid configuration: <validate() message>") unless config is valid.
void require_valid(const AppConfig& config);
// The `train` / `config --show` path: optional file, then overrides; resolved and validated.
AppConfig load_config(const std::optional<std::filesystem::path>& file,
                      std::span<const std::string> overrides);
// The `train --resume` path: the run's config.toml, then overrides of run.t_max only (any other
// key is rejected, since the checkpoint was made under the stored values).
AppConfig load_resume_config(const std::filesystem::path& config_toml,
                             std::span<const std::string> overrides);

// ---- output --------------------------------------------------------------------------------

// Every key under its [section], its doc as a comment; read_config_file + resolve_config of
// this text gives back the same configuration.
std::string dump_toml(const AppConfig& config);
// `config --list`: key, type, default, doc; as aligned text or as a Markdown table.
std::string list_keys(bool markdown);
// Keys whose values differ between a and b, in registry order.
std::vector<std::string> config_differences(const AppConfig& a, const AppConfig& b);

}  // namespace spd::cli
