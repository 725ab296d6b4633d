// spd_app configuration: the key registry, precedence (defaults <- preset <- file <- overrides),
// TOML and JSON files, every error message, the TOML round trip, and the exit statuses of the
// spd_app executable for configuration errors.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "cli/config.hpp"
#include "cli/text_format.hpp"
#include "url/spd_reward.hpp"

namespace fs = std::filesystem;
using namespace spd::cli;

using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "<no UsageError>";
}

AppConfig with_overrides(const std::vector<std::string>& overrides) {
  std::vector<Assignment> a;
  for (const auto& o : overrides) a.push_back(parse_override(o));
  return resolve_config(a);
}

std::string override_error(const std::string& o) {
  return message_of([&] { with_overrides({o}); });
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

bool same_mpe(const spd::envs::MpeTagConfig& a, const spd::envs::MpeTagConfig& b) {
  AppConfig x, y;
  x.mpe = a;
  y.mpe = b;
  return config_differences(x, y).empty();
}

// A value of the key's type that differs from the key's value in `c`, as command-line text.
std::string other_value(const ConfigKey& k, const AppConfig& c) {
  const ConfigValue v = k.get(c);
  switch (k.type) {
    case KeyType::Bool: return std::get<bool>(v) ? "false" : "true";
    case KeyType::Int:
    case KeyType::Int64: return std::to_string(std::get<long long>(v) + 7);
    case KeyType::UInt64: return std::to_string(std::get<std::uint64_t>(v) + 7);
    case KeyType::Double: return format_value(std::get<double>(v) * 0.5 + 0.125);
    case KeyType::String: return std::get<std::string>(v) + "x";
    case KeyType::Choice:
      for (const auto& word : k.choices)
        if (word != std::get<std::string>(v)) return word;
      return std::get<std::string>(v);  // a single-word choice (env.name) has no other value
  }
  return {};
}

}  // namespace

TEST_CASE("cli: config defaults are the struct defaults with the default preset") {
  const AppConfig c;
  CHECK(problem_of(c) == "");
  CHECK(c.run.seed == 1);
  CHECK(c.run.t_max == 200000);
  CHECK(c.run.keep_checkpoints == 2);
  CHECK(c.env.name == "mpe_tag");
  CHECK(c.env.preset == "spd_downstream");
  CHECK(same_mpe(c.mpe, spd::envs::spd_tag_downstream_preset()));
  CHECK(c.qmix.rnn_hidden_dim == spd::marl::QmixConfig{}.rnn_hidden_dim);
  CHECK(config_differences(resolve_config({}), c).empty());
  CHECK(dump_toml(resolve_config({})) == dump_toml(c));
}

TEST_CASE("cli: the registry has one key per field and each key writes only its own field") {
  std::set<std::string> names;
  std::map<std::string, int> per_section;
  for (const ConfigKey& k : config_keys()) {
    CHECK(names.insert(k.name).second);
    ++per_section[k.name.substr(0, k.name.find('.'))];
    CHECK(!k.doc.empty());
    CHECK(find_key(k.name) == &k);
  }
  // RunConfig 9 fields, EnvSelection 2, MpeTagConfig 7, QmixConfig 27 (adam_*/rmsprop_* count singly),
  // UrlConfig 29 (gw_outer_tol/gw_inner_tol count singly), FinetuneConfig 11, FootballConfig 7.
  CHECK(per_section["run"] == 9);
  CHECK(per_section["env"] == 2);
  CHECK(per_section["mpe"] == 7);
  CHECK(per_section["qmix"] == 27);
  CHECK(per_section["url"] == 29);
  CHECK(per_section["finetune"] == 11);
  CHECK(per_section["football"] == 7);
  CHECK(per_section.size() == 7);
  CHECK(find_key("qmix.nope") == nullptr);

  const AppConfig base;
  for (const ConfigKey& k : config_keys()) {
    if (k.name == "env.name" || k.name == "env.preset") continue;  // one word / resets mpe.*
    CAPTURE(k.name);
    const AppConfig changed = with_overrides({k.name + "=" + other_value(k, base)});
    CHECK(config_differences(base, changed) == std::vector<std::string>{k.name});
    CHECK(format_value(k.get(changed)) == other_value(k, base) );
  }
}

TEST_CASE("cli: url keys hold UrlConfig, enums as words, and round trip through dump_toml") {
  const AppConfig defaults;
  CHECK(config_differences(defaults, AppConfig{}).empty());
  CHECK(format_value(find_key("url.algorithm")->get(defaults)) == "spd");
  CHECK(type_label(*find_key("url.algorithm")) == "spd|diayn|wurl");
  CHECK(type_label(*find_key("url.skill_order")) == "round_robin|random");
  CHECK(type_label(*find_key("url.target_sampling")) == "recent|uniform");
  CHECK(type_label(*find_key("url.gw_value")) == "squared|root");
  CHECK(type_label(*find_key("url.diayn_reward")) == "floored|paper");
  CHECK(type_label(*find_key("url.gw_numerics")) == "safe|reference");
  CHECK(type_label(*find_key("url.gw_stopping")) == "per_problem|batch_wide");
  CHECK(type_label(*find_key("url.graph_scale")) == "none|mean_distance");
  CHECK(type_label(*find_key("url.wurl_rewards")) == "aligned|reference");
  CHECK(format_value(find_key("url.gw_numerics")->get(defaults)) == "safe");
  CHECK(format_value(find_key("url.gw_stopping")->get(defaults)) == "per_problem");
  CHECK(format_value(find_key("url.graph_scale")->get(defaults)) == "none");
  CHECK(format_value(find_key("url.wurl_rewards")->get(defaults)) == "aligned");
  CHECK(find_key("url.t_start")->type == KeyType::Int64);
  const AppConfig n = with_overrides({"url.gw_numerics=reference", "url.gw_stopping=batch_wide",
                                      "url.graph_scale=mean_distance", "url.wurl_rewards=reference"});
  CHECK(n.url.gw_numerics == spd::url::GwNumerics::Reference);
  CHECK(n.url.gw_stopping == spd::url::GwStopping::BatchWide);
  CHECK(n.url.graph_scale == spd::url::GraphScale::MeanDistance);
  CHECK(n.url.wurl_rewards == spd::url::WurlRewards::Reference);
  // The keys reach the solver options of the reward.
  const gwot::GraphSetOptions so = spd::url::spd_graph_set_options(n.url);
  CHECK(so.gw.numerics == gwot::BatchedNumerics::Reference);
  CHECK(so.gw.stopping == gwot::BatchedStopping::BatchWide);
  CHECK(spd::url::spd_graph_set_options(defaults.url).gw.numerics == gwot::BatchedNumerics::Safe);
  CHECK(spd::url::spd_graph_set_options(defaults.url).gw.stopping == gwot::BatchedStopping::PerProblem);
  CHECK(override_error("url.gw_numerics=exact") == "url.gw_numerics: expected one of safe|reference, got 'exact'");

  const AppConfig c = with_overrides({"url.algorithm=diayn", "url.skills=4", "url.skill_order=random",
                                      "url.target_sampling=uniform", "url.diayn_reward=paper", "url.t_start=123",
                                      "url.disc_lr=0.01", "url.wurl_projections=9"});
  CHECK(c.url.algorithm == spd::url::Algorithm::Diayn);
  CHECK(c.url.skills == 4);
  CHECK(c.url.skill_order == spd::url::SkillOrder::Random);
  CHECK(c.url.target_sampling == spd::url::TargetSampling::Uniform);
  CHECK(c.url.diayn_reward == spd::url::DiaynReward::Paper);
  CHECK(c.url.t_start == 123);
  CHECK(c.url.disc_lr == 0.01);
  CHECK(c.url.wurl_projections == 9);
  const std::string text = dump_toml(c);
  CHECK(text.find("\n[url]\nalgorithm = \"diayn\"") != std::string::npos);
  TempDir tmp;
  const AppConfig back = resolve_config(read_config_file(tmp.write("c.toml", text)));
  CHECK(config_differences(c, back).empty());
  CHECK(back.url.skill_order == spd::url::SkillOrder::Random);

  CHECK(override_error("url.algorithm=DIAYN") == "url.algorithm: expected one of spd|diayn|wurl, got 'DIAYN'");
  CHECK(override_error("url.gw_value=sqrt") == "url.gw_value: expected one of squared|root, got 'sqrt'");
  // AppConfig::validate reaches UrlConfig::validate, and its message keeps the key.
  const std::vector<std::string> one_skill{"url.skills=1"};
  CHECK(starts_with(message_of([&] { load_config(std::nullopt, one_skill); }),
                    "invalid configuration: url.skills must be >= 2"));
}

TEST_CASE("cli: env.preset applies before explicit mpe keys, wherever they come") {
  SUBCASE("preset alone") {
    CHECK(same_mpe(with_overrides({"env.preset=spd"}).mpe, spd::envs::spd_tag_preset()));
    CHECK(same_mpe(with_overrides({"env.preset=simple_tag_v2"}).mpe, spd::envs::simple_tag_v2_preset()));
  }
  SUBCASE("explicit key before the preset on the command line still wins") {
    const AppConfig c = with_overrides({"mpe.num_prey=2", "env.preset=simple_tag_v2"});
    CHECK(c.mpe.num_prey == 2);
    CHECK(c.mpe.num_landmarks == spd::envs::simple_tag_v2_preset().num_landmarks);
    CHECK(c.mpe.episode_limit == spd::envs::simple_tag_v2_preset().episode_limit);
  }
  SUBCASE("file's mpe key survives a preset given on the command line") {
    TempDir tmp;
    std::vector<Assignment> a = read_config_file(tmp.write("c.toml", "[mpe]\nnum_landmarks = 3\n"));
    a.push_back(parse_override("env.preset=spd"));
    const AppConfig c = resolve_config(a);
    CHECK(c.env.preset == "spd");
    CHECK(c.mpe.num_landmarks == 3);
    CHECK(c.mpe.prey_control == spd::envs::spd_tag_preset().prey_control);
  }
  CHECK(override_error("env.preset=huge") == "env.preset: expected one of simple_tag_v2|spd|spd_downstream, got 'huge'");
}

TEST_CASE("cli: config file then overrides, later wins") {
  TempDir tmp;
  const fs::path file = tmp.write("c.toml", "[qmix]\nlr = 0.01\nbatch_size = 16\n");
  const std::vector<std::string> overrides{"qmix.lr=0.02"};
  const AppConfig c = load_config(file, overrides);
  CHECK(c.qmix.lr == 0.02);
  CHECK(c.qmix.batch_size == 16);
  const std::vector<std::string> twice{"run.seed=3", "run.seed=4"};
  CHECK(load_config(std::nullopt, twice).run.seed == 4);
}

TEST_CASE("cli: TOML and JSON files, nested tables or dotted keys") {
  TempDir tmp;
  const std::string toml_nested =
      "[run]\nname = \"abc\"\nseed = 9\n[qmix]\nlr = 5e-4\noptimizer = \"rmsprop\"\ndouble_q = false\n"
      "[mpe]\nprey_control = \"scripted\"\n";
  const std::string toml_dotted =
      "run.name = \"abc\"\nrun.seed = 9\nqmix.lr = 0.0005\nqmix.optimizer = \"rmsprop\"\nqmix.double_q = false\n"
      "mpe.prey_control = \"scripted\"\n";
  const std::string json_nested =
      R"({"run": {"name": "abc", "seed": 9}, "qmix": {"lr": 5e-4, "optimizer": "rmsprop", "double_q": false},
          "mpe": {"prey_control": "scripted"}})";
  const std::string json_flat =
      R"({"run.name": "abc", "run.seed": 9, "qmix.lr": 0.0005, "qmix.optimizer": "rmsprop", "qmix.double_q": false,
          "mpe.prey_control": "scripted"})";
  std::vector<AppConfig> loaded;
  loaded.push_back(load_config(tmp.write("a.toml", toml_nested), {}));
  loaded.push_back(load_config(tmp.write("b.toml", toml_dotted), {}));
  loaded.push_back(load_config(tmp.write("c.json", json_nested), {}));
  loaded.push_back(load_config(tmp.write("d.JSON", json_flat), {}));
  for (const AppConfig& c : loaded) {
    CHECK(c.run.name == "abc");
    CHECK(c.run.seed == 9);
    CHECK(c.qmix.lr == 5e-4);
    CHECK(c.qmix.optimizer == spd::marl::OptimizerKind::RMSprop);
    CHECK(c.qmix.double_q == false);
    CHECK(c.mpe.prey_control == spd::envs::PreyControl::Scripted);
    CHECK(config_differences(c, loaded.front()).empty());
  }
  // JSON writes 5.0 for an integer-valued float now and then; integer keys accept it.
  CHECK(load_config(tmp.write("e.json", R"({"qmix": {"batch_size": 8.0}})"), {}).qmix.batch_size == 8);
  // A double key accepts a TOML integer.
  CHECK(load_config(tmp.write("f.toml", "qmix.grad_norm_clip = 5\n"), {}).qmix.grad_norm_clip == 5.0);
}

TEST_CASE("cli: override values are parsed by type with messages naming the key") {
  CHECK(override_error("qmix.lr=abc") == "qmix.lr: expected a number, got 'abc'");
  CHECK(override_error("qmix.lr=") == "qmix.lr: expected a number, got ''");
  CHECK(override_error("qmix.lr=0.1x") == "qmix.lr: expected a number, got '0.1x'");
  CHECK(override_error("qmix.lr=inf") == "qmix.lr: expected a finite number, got 'inf'");
  CHECK(override_error("qmix.batch_size=1.5") == "qmix.batch_size: expected an integer, got '1.5'");
  CHECK(override_error("qmix.batch_size=12abc") == "qmix.batch_size: expected an integer, got '12abc'");
  CHECK(override_error("qmix.batch_size=5000000000") ==
        "qmix.batch_size: 5000000000 is out of range (-2147483648 to 2147483647)");
  CHECK(starts_with(override_error("run.t_max=1e30"), "run.t_max: 1e+30 is out of range"));
  CHECK(override_error("qmix.double_q=maybe") == "qmix.double_q: expected true or false, got 'maybe'");
  CHECK(override_error("qmix.optimizer=sgd") == "qmix.optimizer: expected one of adam|rmsprop, got 'sgd'");
  CHECK(override_error("mpe.prey_control=Random") ==
        "mpe.prey_control: expected one of learner|random|scripted, got 'Random'");
  CHECK(override_error("env.name=atari") == "env.name: expected one of mpe_tag|football, got 'atari'");
  CHECK(override_error("run.seed=-1") == "run.seed: must be >= 0, got -1");
  CHECK(override_error("run.seed=99999999999999999999") ==
        "run.seed: 99999999999999999999 is out of range (0 to 18446744073709551615)");

  // What people type and mean.
  CHECK(with_overrides({"run.t_max=2e6"}).run.t_max == 2000000);
  CHECK(with_overrides({"run.t_max=+5"}).run.t_max == 5);
  CHECK(with_overrides({" qmix.lr = 0.5 "}).qmix.lr == 0.5);
  CHECK(with_overrides({"qmix.double_q=0"}).qmix.double_q == false);
  CHECK(with_overrides({"qmix.double_q=yes"}).qmix.double_q == true);
  CHECK(with_overrides({"run.seed=18446744073709551615"}).run.seed == 18446744073709551615ull);
  CHECK(with_overrides({"run.name="}).run.name.empty());
}

TEST_CASE("cli: unknown keys and malformed overrides") {
  const std::string m = override_error("qmix.lrr=1");
  CHECK(starts_with(m, "unknown key 'qmix.lrr'; did you mean 'qmix.lr'? valid keys: run.name, run.seed,"));
  for (const ConfigKey& k : config_keys()) CHECK(m.find(k.name) != std::string::npos);
  CHECK(starts_with(override_error("batch_size=3"), "unknown key 'batch_size'; did you mean 'qmix.batch_size'?"));
  CHECK(starts_with(override_error("run.tmax=3"), "unknown key 'run.tmax'; did you mean 'run.t_max'?"));
  // Nothing close: no suggestion, just the list.
  CHECK(starts_with(override_error("zzzzzzzzzz=1"), "unknown key 'zzzzzzzzzz' valid keys: run.name"));
  CHECK(starts_with(override_error("qmix=3"), "'qmix' is a section, not a key; its keys: qmix.rnn_hidden_dim,"));
  CHECK(override_error("qmix.lr") == "expected key=value, got 'qmix.lr' (see spd_app config --list)");
  CHECK(override_error("=3") == "expected key=value, got '=3' (no key)");
}

TEST_CASE("cli: suggestions for unknown keys stay within their tolerance") {
  // Tolerance min(3, max(1, length / 3)) edits: three edits of a long key suggest it, four do not.
  CHECK(starts_with(override_error("finetune.select_epsilon_annealZtimeZZ=1"),
                    "unknown key 'finetune.select_epsilon_annealZtimeZZ'; did you mean 'finetune.select_epsilon_anneal_time'?"));
  CHECK(starts_with(override_error("finetune.select_epsilon_annealZtimeZZZ=1"),
                    "unknown key 'finetune.select_epsilon_annealZtimeZZZ' valid keys:"));
  // A key far longer than any (what fuzzing tried most): the list, no suggestion.
  CHECK(starts_with(override_error(std::string(500, 'q') + "=1"), "unknown key 'qqqq"));
  CHECK(override_error(std::string(500, 'q') + "=1").find("did you mean") == std::string::npos);
}

TEST_CASE("cli: string values must be UTF-8 (the stored config.toml holds nothing else)") {
  CHECK(invalid_utf8_at("plain ascii") == std::string_view::npos);
  CHECK(invalid_utf8_at("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80") == std::string_view::npos);  // é, €, an emoji
  CHECK(invalid_utf8_at("ab\xC6") == 2);              // a lead byte cut off (the fuzzer's input)
  CHECK(invalid_utf8_at("\x80") == 0);                // a continuation byte alone
  CHECK(invalid_utf8_at("x\xC0\x80") == 1);          // an overlong NUL
  CHECK(invalid_utf8_at("\xE0\x80\x80") == 0);      // an overlong three-byte form
  CHECK(invalid_utf8_at("\xED\xA0\x80") == 0);      // a surrogate (U+D800)
  CHECK(invalid_utf8_at("\xF4\x90\x80\x80") == 0); // beyond U+10FFFF
  CHECK(invalid_utf8_at("\xF0\x9F\x98") == 0);      // four bytes announced, three given
  CHECK(invalid_utf8_at("\xE2\x28\xA1") == 0);      // a bad continuation

  // fuzz_app_config/regression_override_not_utf8: accepted before, then config.toml did not read back.
  CHECK(override_error("finetune.from=run.se^e=-\xC6") ==
        "finetune.from: expected UTF-8 text, but byte 11 (0xC6) is not; the run's configuration is stored as TOML, "
        "which holds UTF-8 only");
  CHECK(with_overrides({"run.name=caf\xC3\xA9"}).run.name == "caf\xC3\xA9");
}

TEST_CASE("cli: config file errors name the file and the problem") {
  TempDir tmp;
  auto file_error = [&](const std::string& name, const std::string& text) {
    const fs::path f = tmp.write(name, text);
    return message_of([&] { load_config(f, {}); });
  };
  const std::string prefix = "config file '" + (tmp.path / "x.toml").string() + "': ";
  CHECK(file_error("x.toml", "[qmix]\nlr = \"abc\"\n") == prefix + "qmix.lr: expected a number, got a string (\"abc\")");
  CHECK(file_error("x.toml", "qmix.lr = [1, 2]\n") == prefix + "qmix.lr: expected a number, got an array");
  CHECK(file_error("x.toml", "[qmix.lr]\na = 1\n") == prefix + "qmix.lr: expected a number, got a table");
  CHECK(file_error("x.toml", "qmix.batch_size = 2.5\n") ==
        prefix + "qmix.batch_size: expected an integer, got a number (2.5)");
  CHECK(file_error("x.toml", "qmix.double_q = 1\n") == prefix + "qmix.double_q: expected true or false, got an integer (1)");
  CHECK(file_error("x.toml", "run.name = 3\n") == prefix + "run.name: expected a string, got an integer (3)");
  CHECK(starts_with(file_error("x.toml", "[qmix]\nlrr = 1\n"), prefix + "unknown key 'qmix.lrr'; did you mean 'qmix.lr'?"));
  CHECK(starts_with(file_error("x.toml", "[qmix]\nlr = = 1\n"), prefix + "line 2, column"));
  CHECK(starts_with(file_error("x.toml", "[qmixx]\n"), prefix + "unknown key 'qmixx'; did you mean 'qmix'?"));
  CHECK(file_error("x.toml", "[qmix]\n[run]\n") == "<no UsageError>");  // empty known sections are fine
  CHECK(starts_with(file_error("x.json", "{\"mppe\": {}}"),
                    "config file '" + (tmp.path / "x.json").string() + "': unknown key 'mppe'"));
  CHECK(starts_with(file_error("x.json", "{\"qmix\": {\"lr\": }}"),
                    "config file '" + (tmp.path / "x.json").string() + "': [json.exception.parse_error"));
  // A number beyond double: the JSON parser's out_of_range, as a UsageError naming the file.
  CHECK(starts_with(file_error("x.json", "{\"qmix\": {\"lr\": 1e400}}"),
                    "config file '" + (tmp.path / "x.json").string() + "': [json.exception.out_of_range"));
  CHECK(file_error("x.json", "[1, 2]") ==
        "config file '" + (tmp.path / "x.json").string() + "': the top level must be an object of keys");
  CHECK(file_error("x.json", "{\"qmix\": {\"lr\": null}}") ==
        "config file '" + (tmp.path / "x.json").string() + "': qmix.lr: expected a number, got null");
  CHECK(file_error("x.yaml", "lr: 1\n") ==
        "config file '" + (tmp.path / "x.yaml").string() + "': unknown format '.yaml' (expected a .toml or .json file)");
  CHECK(message_of([&] { load_config(tmp.path / "missing.toml", {}); }) ==
        "config file '" + (tmp.path / "missing.toml").string() + "': cannot open (does it exist?)");
  fs::create_directory(tmp.path / "dir.toml");
  CHECK(message_of([&] { load_config(tmp.path / "dir.toml", {}); }) ==
        "config file '" + (tmp.path / "dir.toml").string() + "': is a directory, not a file");
}

TEST_CASE("cli: validation errors name the key") {
  auto invalid = [](const std::string& o) {
    const std::vector<std::string> overrides{o};
    return message_of([&] { load_config(std::nullopt, overrides); });
  };
  CHECK(invalid("qmix.batch_size=0") == "invalid configuration: qmix.batch_size must be >= 1 episode");
  CHECK(invalid("mpe.num_prey=0") == "invalid configuration: mpe.num_prey must be >= 1 (got 0)");
  CHECK(invalid("run.t_max=0") == "invalid configuration: run.t_max must be >= 1 (got 0)");
  CHECK(invalid("run.keep_checkpoints=0") == "invalid configuration: run.keep_checkpoints must be >= 1 (got 0)");
  CHECK(invalid("run.threads=-2") == "invalid configuration: run.threads must be >= 0, 0 meaning all cores (got -2)");
  CHECK(invalid("run.name=a/b") ==
        "invalid configuration: run.name may contain only letters, digits and _ - . + = @ , (got 'a/b')");
  CHECK(invalid("run.name=..") == "invalid configuration: run.name must not be '.' or '..'");
  AppConfig c;
  c.env.preset = "other";
  CHECK(problem_of(c) == "env.preset must be one of simple_tag_v2, spd, spd_downstream (got 'other')");
}

TEST_CASE("cli: the TOML dump lists every key with its doc and reads back identically") {
  AppConfig c;
  // Every key away from its default at once, plus values that are hard to print exactly.
  for (const ConfigKey& k : config_keys())
    if (k.name != "env.preset") k.set(c, RawValue::of_text(other_value(k, AppConfig{})));
  c.run.name = "run-1.b_c";
  c.run.seed = 18446744073709551615ull;  // beyond TOML's signed integers
  c.qmix.lr = 1.0 / 3.0;
  c.qmix.adam_eps = 1e-8;
  c.qmix.gamma = 1.0;
  c.env.preset = "spd";

  const std::string text = dump_toml(c);
  for (const ConfigKey& k : config_keys()) {
    CAPTURE(k.name);
    const std::string leaf = k.name.substr(k.name.find('.') + 1);
    const std::string section = std::string(1, '[').append(k.name.substr(0, k.name.find('.'))).append("]");
    const auto at = text.find(std::string(1, '\n').append(leaf).append(" = "), text.find(section));
    REQUIRE(at != std::string::npos);
    const std::string line = text.substr(at + 1, text.find('\n', at + 1) - at - 1);
    CHECK(line.find("# " + k.doc) != std::string::npos);
  }
  CHECK(text.find("gamma = 1.0 ") != std::string::npos);  // a float stays a float in TOML

  TempDir tmp;
  const fs::path file = tmp.write("config.toml", text);
  const AppConfig back = resolve_config(read_config_file(file));
  CHECK(config_differences(c, back).empty());
  CHECK(dump_toml(back) == text);
  CHECK(back.qmix.lr == 1.0 / 3.0);
  CHECK(back.run.seed == 18446744073709551615ull);
}

TEST_CASE("cli: resume configuration accepts only run.t_max overrides") {
  TempDir tmp;
  AppConfig stored;
  stored.qmix.lr = 0.003;
  const fs::path file = tmp.write("config.toml", dump_toml(stored));
  const std::vector<std::string> extend{"run.t_max=400000"};
  const AppConfig c = load_resume_config(file, extend);
  CHECK(c.run.t_max == 400000);
  CHECK(config_differences(stored, c) == std::vector<std::string>{"run.t_max"});
  const std::vector<std::string> change{"qmix.lr=0.1"};
  CHECK(message_of([&] { load_resume_config(file, change); }) ==
        "--resume: 'qmix.lr' cannot be changed when resuming (the checkpoint was made with the stored value); "
        "only run.t_max may be overridden, to extend the run");
  const std::vector<std::string> shrink{"run.t_max=0"};
  CHECK(message_of([&] { load_resume_config(file, shrink); }) == "invalid configuration: run.t_max must be >= 1 (got 0)");
}

TEST_CASE("cli: config --list lists every key with type, default and doc") {
  const std::string text = list_keys(false);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  CHECK(starts_with(line, "key "));
  for (const ConfigKey& k : config_keys()) {
    REQUIRE(std::getline(lines, line));
    CHECK(starts_with(line, k.name + " "));
    CHECK(line.find(type_label(k)) != std::string::npos);
    CHECK(line.find(k.doc) != std::string::npos);
  }
  // The type column starts two spaces after the longest key.
  std::size_t longest = 0;
  for (const ConfigKey& k : config_keys()) longest = std::max(longest, k.name.size());
  CHECK(text.find("\nrun.t_max" + std::string(longest - 9 + 2, ' ') + "int64 ") != std::string::npos);
  CHECK(text.find("adam|rmsprop") != std::string::npos);

  const std::string md = list_keys(true);
  CHECK(starts_with(md, "| key | type | default | description |\n|---|---|---|---|\n"));
  CHECK(md.find("| `qmix.optimizer` | adam\\|rmsprop | `adam` | optimizer |") != std::string::npos);
  CHECK(md.find("| `run.name` | string | (empty) |") != std::string::npos);
  CHECK(static_cast<std::size_t>(std::count(md.begin(), md.end(), '\n')) == config_keys().size() + 2);
}

TEST_CASE("cli: spd_app exits 2 with a message for usage and configuration errors") {
  std::string err;
  CHECK(run_exe("--help") == 0);
  CHECK(run_exe("--version") == 0);
  CHECK(run_exe("config --list") == 0);
  CHECK(run_exe("config --show qmix.lr=0.5") == 0);
  CHECK(run_exe("", &err) == 2);
  CHECK(err.find("spd_app: error: A subcommand is required") != std::string::npos);
  CHECK(run_exe("train --no-such-option", &err) == 2);
  CHECK(starts_with(err, "spd_app: error: "));
  CHECK(run_exe("config --show qmix.lrr=1", &err) == 2);
  CHECK(starts_with(err, "spd_app: error: unknown key 'qmix.lrr'; did you mean 'qmix.lr'?"));
  CHECK(run_exe("train qmix.lr=abc", &err) == 2);
  CHECK(err == "spd_app: error: qmix.lr: expected a number, got 'abc'\n");
  CHECK(run_exe("train --env atari", &err) == 2);
  CHECK(err == "spd_app: error: --env: env.name: expected one of mpe_tag|football, got 'atari'\n");
  CHECK(run_exe("config", &err) == 2);
  CHECK(err == "spd_app: error: config: give exactly one of --list and --show\n");

  TempDir tmp;
  CHECK(run_exe("train --resume", &err) == 2);
  CHECK(err == "spd_app: error: --resume needs --run-dir DIR (the run to continue)\n");
  CHECK(run_exe("train --resume --run-dir " + (tmp.path / "none").string(), &err) == 2);
  CHECK(err.find("does not exist") != std::string::npos);
  CHECK(run_exe("train --resume --run-dir " + tmp.path.string(), &err) == 2);
  CHECK(err.find("is not a run directory (no config.toml)") != std::string::npos);
  // A directory holding anything is never taken over by a new run.
  tmp.write("precious.txt", "mine");
  CHECK(run_exe("train --run-dir " + tmp.path.string(), &err) == 2);
  CHECK(err.find("already exists and is not empty; use --resume") != std::string::npos);
  CHECK(fs::exists(tmp.path / "precious.txt"));
  CHECK(!fs::exists(tmp.path / "config.toml"));
  // --resume reads the run's configuration; only run.t_max may change.
  tmp.write("config.toml", dump_toml(AppConfig{}));
  CHECK(run_exe("train --resume --run-dir " + tmp.path.string() + " qmix.lr=0.1", &err) == 2);
  CHECK(err.find("only run.t_max may be overridden") != std::string::npos);
  CHECK(run_exe("train --resume --run-dir " + tmp.path.string() + " --config x.toml", &err) == 2);
  CHECK(err.find("drop --config") != std::string::npos);
}

TEST_CASE("cli: pretrain maps --algo and --skills to url keys and starts from the spd preset") {
  TempDir tmp;
  std::string err;
  const std::string tiny =
      " run.t_max=300 url.t_start=100 qmix.rnn_hidden_dim=8 qmix.batch_size=2 qmix.buffer_size=10"
      " run.test_interval=1000 run.test_nepisode=1 run.checkpoint_interval=1000 run.threads=1";
  const fs::path dir = tmp.path / "run";
  REQUIRE(run_exe("pretrain --env mpe_tag --algo wurl --skills 3 --run-dir " + dir.string() + tiny, &err) == 0);
  const AppConfig stored = resolve_config(read_config_file(dir / "config.toml"));
  CHECK(stored.env.preset == "spd");
  CHECK(same_mpe(stored.mpe, spd::envs::spd_tag_preset()));
  CHECK(stored.url.algorithm == spd::url::Algorithm::Wurl);
  CHECK(stored.url.skills == 3);
  // A preset given by the user wins over pretrain's default.
  const fs::path other = tmp.path / "other";
  REQUIRE(run_exe("pretrain --algo diayn --skills 2 env.preset=spd_downstream --run-dir " + other.string() + tiny) == 0);
  CHECK(resolve_config(read_config_file(other / "config.toml")).env.preset == "spd_downstream");

  CHECK(run_exe("pretrain --algo foo", &err) == 2);
  CHECK(err == "spd_app: error: --algo: url.algorithm: expected one of spd|diayn|wurl, got 'foo'\n");
  CHECK(run_exe("pretrain --skills 1", &err) == 2);
  CHECK(starts_with(err, "spd_app: error: invalid configuration: url.skills must be >= 2"));
  CHECK(run_exe("pretrain --run-dir " + dir.string(), &err) == 2);
  CHECK(err.find("already exists and is not empty; use --resume") != std::string::npos);
  CHECK(run_exe("pretrain --resume", &err) == 2);
  CHECK(err == "spd_app: error: --resume needs --run-dir DIR (the run to continue)\n");
  CHECK(run_exe("pretrain --resume --run-dir " + dir.string() + " --algo spd", &err) == 2);
  CHECK(err.find("uses --algo wurl, not spd") != std::string::npos);
  CHECK(run_exe("pretrain --resume --run-dir " + dir.string() + " --skills 4", &err) == 2);
  CHECK(err.find("has --skills 3, not 4") != std::string::npos);
  CHECK(run_exe("pretrain --resume --run-dir " + dir.string() + " url.skills=4", &err) == 2);
  CHECK(err.find("only run.t_max may be overridden") != std::string::npos);
}

TEST_CASE("cli: every named configuration in configs/ loads and is valid") {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(SPD_TEST_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() != ".toml") continue;
    CAPTURE(entry.path().string());
    const AppConfig c = resolve_config(read_config_file(entry.path()));
    CHECK(problem_of(c) == "");
    // The paper's configurations and the Table 1 preset compute what the reference computes
    // (docs/unsupervised-rewards.md, "GW numerics"); the main job's quick one keeps the defaults.
    const std::string name = entry.path().filename().string();
    if (name.find("pretrain_paper") != std::string::npos || name == "mpe_pretrain_reduced.toml") {
      CHECK(c.url.gw_numerics == spd::url::GwNumerics::Reference);
      CHECK(c.url.wurl_rewards == spd::url::WurlRewards::Reference);
      CHECK(c.url.graph_scale == spd::url::GraphScale::None);
    }
    ++files;
  }
  CHECK(files >= 5);
}

TEST_CASE("cli: config --show prints the resolved configuration, the one train stores") {
  std::string err, out;
  REQUIRE(run_exe("config --show", &err, &out) == 0);
  CHECK(out == dump_toml(AppConfig{}));

  // File, then --env, then overrides: the shown TOML reads back to exactly those changes.
  TempDir tmp;
  const fs::path file = tmp.write("c.toml", "[env]\nname = \"football\"\n[qmix]\nlr = 0.003\n");
  const std::string args = " --config " + file.string() + " --env mpe_tag run.seed=9 run.t_max=60 run.threads=1";
  REQUIRE(run_exe("config --show" + args, &err, &out) == 0);
  const AppConfig shown = resolve_config(read_config_file(tmp.write("shown.toml", out)));
  CHECK(config_differences(AppConfig{}, shown) == std::vector<std::string>{"run.seed", "run.t_max", "run.threads", "qmix.lr"});
  CHECK(shown.qmix.lr == 0.003);
  CHECK(shown.env.name == "mpe_tag");
  // train stores the same configuration in its run directory.
  const fs::path run = tmp.path / "run";
  REQUIRE(run_exe("train --run-dir " + run.string() + args + " qmix.batch_size=2 qmix.buffer_size=4", &err) == 0);
  REQUIRE(run_exe("config --show" + args + " qmix.batch_size=2 qmix.buffer_size=4", &err, &out) == 0);
  CHECK(slurp(run / "config.toml") == out);

  CHECK(run_exe("config --show qmix.nope=1", &err, &out) == 2);
  CHECK(err.find("qmix.nope") != std::string::npos);
  CHECK(out.empty());
}

TEST_CASE("cli: config --show --for pretrain / finetune shows what those commands store") {
  TempDir tmp;
  std::string err, out;
  const std::string small = " run.t_max=60 run.threads=1 qmix.rnn_hidden_dim=8 qmix.batch_size=2 qmix.buffer_size=4";
  // pretrain: the spd preset and, on football, beta_r 10 below the user's sources.
  REQUIRE(run_exe("config --show --for pretrain --env football url.skills=2" + small, &err, &out) == 0);
  const AppConfig shown = resolve_config(read_config_file(tmp.write("p.toml", out)));
  CHECK(shown.env.preset == "spd");
  CHECK(shown.url.beta_r == 10.0);
  CHECK(shown.url.skills == 2);
  const fs::path pre = tmp.path / "pre";
  REQUIRE(run_exe("pretrain --env football --skills 2 --run-dir " + pre.string() + small + " url.t_start=30", &err) == 0);
  REQUIRE(run_exe("config --show --for pretrain --env football url.skills=2" + small + " url.t_start=30", &err, &out) ==
          0);
  CHECK(slurp(pre / "config.toml") == out);
  // finetune: the network shapes (and on football the mixer and optimiser) from --from's run.
  const std::string from = " finetune.from=" + pre.string() + " finetune.judge_t=30 run.t_max=60 run.threads=1";
  REQUIRE(run_exe("config --show --for finetune --env football" + from, &err, &out) == 0);
  const AppConfig ft = resolve_config(read_config_file(tmp.write("f.toml", out)));
  CHECK(ft.qmix.rnn_hidden_dim == 8);
  CHECK(ft.finetune.load_mixer);
  CHECK(ft.finetune.load_optim);
  const fs::path run = tmp.path / "ft";
  REQUIRE(run_exe("finetune --env football --run-dir " + run.string() + from, &err) == 0);
  CHECK(slurp(run / "config.toml") == out);
  CHECK(run_exe("config --show --for evaluate", &err, &out) == 2);
  CHECK(err.find("--for") != std::string::npos);
  CHECK(run_exe("config --list --for pretrain", &err, &out) == 2);
}
