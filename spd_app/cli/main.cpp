// spd_app: the command line of the SPD pipeline. Parsing and dispatch only; each subcommand's
// work lives in the cli library. Exit status: 0 success, 2 usage or configuration error (the
// message names the problem), 1 runtime failure.
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gwot/version.hpp>

#include "cli/atomic_file.hpp"
#include "cli/config.hpp"
#include "cli/errors.hpp"
#include "cli/evaluate_command.hpp"
#include "cli/finetune_command.hpp"
#include "cli/plot.hpp"
#include "cli/pretrain_command.hpp"
#include "cli/render.hpp"
#include "cli/run_dir.hpp"
#include "cli/train_command.hpp"
#include "envs/football_replay.hpp"
#include "envs/replay.hpp"

namespace fs = std::filesystem;
using namespace spd::cli;

namespace {

constexpr const char* kOverridesHelp = "key=value overrides, applied last (keys: spd_app config --list)";

struct TrainArgs {
  std::string env, config_file, run_dir;
  bool resume = false;
  std::vector<std::string> overrides;
};

struct PretrainArgs {
  std::string env, algo, config_file, run_dir;
  int skills = 0;  // 0: not given
  bool resume = false;
  std::vector<std::string> overrides;
};

struct FinetuneArgs {
  std::string env, from, config_file, run_dir;
  int skill = -1, map_style = -1;  // -1: not given
  bool resume = false;
  std::vector<std::string> overrides;
};

struct EvaluateArgs {
  std::vector<std::string> runs;
  int episodes = 50, dsr_steps = 1000, dsp_repeats = 150, dsp_samples = 25, threads = 0;
  std::string seed, out, json;  // seed: empty for each run's run.seed
  std::string gw_numerics = "safe", gw_stopping = "per_problem";
  bool force = false;
};

struct RenderArgs {
  std::string run, seed, out;
  int skill = -1;  // -1: not given
  bool grid = false, force = false;
  int episodes = 3;
};

struct ReplayArgs {
  std::string env = "mpe_tag", init, actions, out, seed = "1";
  int prey = 1, map_style = -1;  // -1: not given
  bool force = false;
};

struct ConfigArgs {
  bool list = false, markdown = false, show = false;
  std::string env, config_file;
  std::vector<std::string> overrides;
};

// Defaults <- preset <- --config file <- --env <- key=value overrides.
AppConfig build_config(const std::string& config_file, const std::string& env, const std::vector<std::string>& overrides) {
  std::vector<Assignment> assignments;
  if (!config_file.empty()) assignments = read_config_file(config_file);
  if (!env.empty()) assignments.push_back(Assignment{"env.name", RawValue::of_text(env), "--env"});
  for (const std::string& o : overrides) assignments.push_back(parse_override(o));
  AppConfig config = resolve_config(assignments);
  require_valid(config);
  return config;
}

// The stored configuration of the run that --resume continues (run.t_max overrides only).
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

int train_command(const TrainArgs& args) {
  if (!args.resume) {
    const AppConfig config = build_config(args.config_file, args.env, args.overrides);
    const fs::path dir = args.run_dir.empty() ? default_run_dir(config) : fs::path(args.run_dir);
    check_new_run_dir(dir);  // fail before any work; run_train checks again under its lock
    return run_train(config, dir, false);
  }
  return run_train(resume_config(args.run_dir, args.config_file, args.env, args.overrides), args.run_dir, true);
}

std::string key_word(const AppConfig& config, const char* key) { return format_value(find_key(key)->get(config)); }

// As build_config, with pretraining's default preset (spd: the prey is a learner agent, as in
// the reference's pretraining) below every source, and --algo / --skills after --env.
// Football's defaults follow the reference's football configuration: beta_r 10 (MPE: 1).
AppConfig build_pretrain_config(const PretrainArgs& args) {
  std::vector<Assignment> user;
  if (!args.config_file.empty()) user = read_config_file(args.config_file);
  if (!args.env.empty()) user.push_back(Assignment{"env.name", RawValue::of_text(args.env), "--env"});
  if (!args.algo.empty()) user.push_back(Assignment{"url.algorithm", RawValue::of_text(args.algo), "--algo"});
  if (args.skills != 0) user.push_back(Assignment{"url.skills", RawValue::of_integer(args.skills), "--skills"});
  for (const std::string& o : args.overrides) user.push_back(parse_override(o));
  std::vector<Assignment> assignments{Assignment{"env.preset", RawValue::of_text("spd"), "pretrain"}};
  if (resolve_config(user).env.name == "football")
    assignments.push_back(Assignment{"url.beta_r", RawValue::of_float(10.0), "pretrain (football)"});
  for (Assignment& a : user) assignments.push_back(std::move(a));
  AppConfig config = resolve_config(assignments);
  require_valid(config);
  return config;
}

int pretrain_command(const PretrainArgs& args) {
  if (!args.resume) {
    const AppConfig config = build_pretrain_config(args);
    const fs::path dir =
        args.run_dir.empty() ? default_run_dir(config, key_word(config, "url.algorithm")) : fs::path(args.run_dir);
    check_new_run_dir(dir);  // fail before any work; run_pretrain checks again under its lock
    return run_pretrain(config, dir, false);
  }
  const AppConfig config = resume_config(args.run_dir, args.config_file, args.env, args.overrides);
  const std::string algorithm = key_word(config, "url.algorithm");
  if (!args.algo.empty() && args.algo != algorithm)
    throw UsageError("--resume: the run in '" + args.run_dir + "' uses --algo " + algorithm + ", not " + args.algo);
  if (args.skills != 0 && args.skills != config.url.skills)
    throw UsageError("--resume: the run in '" + args.run_dir + "' has --skills " + std::to_string(config.url.skills) +
                     ", not " + std::to_string(args.skills));
  return run_pretrain(config, args.run_dir, true);
}

// Defaults <- what the pretraining run fixes (network shapes; football: load the mixer and Adam
// state too, as the reference) <- --config <- --env, --from, --skill, --map-style <- overrides.
AppConfig build_finetune_config(const FinetuneArgs& args) {
  std::vector<Assignment> user;
  if (!args.config_file.empty()) user = read_config_file(args.config_file);
  if (!args.env.empty()) user.push_back(Assignment{"env.name", RawValue::of_text(args.env), "--env"});
  if (!args.from.empty()) user.push_back(Assignment{"finetune.from", RawValue::of_string(args.from), "--from"});
  if (args.skill >= 0) user.push_back(Assignment{"finetune.skill", RawValue::of_integer(args.skill), "--skill"});
  if (args.map_style >= 0) {
    if (!find_key("football.map_style")) throw UsageError("--map-style: this build has no football environment");
    user.push_back(Assignment{"football.map_style", RawValue::of_integer(args.map_style), "--map-style"});
  }
  for (const std::string& o : args.overrides) user.push_back(parse_override(o));
  const AppConfig first = resolve_config(user);
  std::vector<Assignment> all;
  if (!first.finetune.from.empty()) {
    const fs::path pre_toml = fs::path(first.finetune.from) / "config.toml";
    std::error_code ec;
    if (fs::is_regular_file(pre_toml, ec)) {
      const AppConfig pre = load_config(pre_toml, {});
      for (const char* key : {"qmix.rnn_hidden_dim", "qmix.mixing_embed_dim", "qmix.hypernet_embed",
                              "qmix.obs_last_action", "qmix.obs_agent_id"})
        all.push_back(Assignment{key, RawValue::of_text(format_value(find_key(key)->get(pre))), "the pretraining run"});
      const bool football = first.env.name == "football";
      for (const char* key : {"finetune.load_mixer", "finetune.load_optim"})
        all.push_back(Assignment{key, RawValue::of_bool(football), "finetune"});
    }
  }
  for (Assignment& a : user) all.push_back(std::move(a));
  AppConfig config = resolve_config(all);
  require_valid(config);
  return config;
}

int finetune_command(const FinetuneArgs& args) {
  if (!args.resume) {
    const AppConfig config = build_finetune_config(args);
    const std::string kind = config.finetune.from.empty() ? "qmix" : "finetune";
    const fs::path dir = args.run_dir.empty() ? default_run_dir(config, kind) : fs::path(args.run_dir);
    check_new_run_dir(dir);
    return run_finetune(config, dir, false);
  }
  if (!args.from.empty() || args.skill >= 0 || args.map_style >= 0)
    throw UsageError("--resume takes --from, --skill and --map-style from the run's config.toml; drop them");
  return run_finetune(resume_config(args.run_dir, args.config_file, args.env, args.overrides), args.run_dir, true);
}

std::optional<std::uint64_t> parse_seed(const std::string& text) {
  if (text.empty()) return std::nullopt;
  AppConfig scratch;
  find_key("run.seed")->set(scratch, RawValue::of_text(text));  // run.seed's rules and messages
  return scratch.run.seed;
}

int evaluate_command(const EvaluateArgs& args) {
  EvaluateRequest request;
  request.runs = args.runs;
  request.options.episodes = args.episodes;
  request.options.threads = args.threads;
  request.options.dsr.steps = args.dsr_steps;
  request.options.dsp.repeats = args.dsp_repeats;
  request.options.dsp.samples = args.dsp_samples;
  request.options.dsp.set.gw.num_threads = args.threads;
  request.options.dsp.set.gw.numerics =
      args.gw_numerics == "reference" ? gwot::BatchedNumerics::Reference : gwot::BatchedNumerics::Safe;
  request.options.dsp.set.gw.stopping =
      args.gw_stopping == "batch_wide" ? gwot::BatchedStopping::BatchWide : gwot::BatchedStopping::PerProblem;
  try {
    request.seed = parse_seed(args.seed);
  } catch (const UsageError& e) {
    throw UsageError(std::string("--seed: ") + e.what());
  }
  request.out = args.out;
  request.json = args.json;
  request.force = args.force;
  return run_evaluate(request);
}

int render_command(const RenderArgs& args) {
  RenderRequest request;
  request.run = args.run;
  if (args.skill >= 0) request.skill = args.skill;
  request.grid = args.grid;
  request.episodes = args.episodes;
  try {
    request.seed = parse_seed(args.seed);
  } catch (const UsageError& e) {
    throw UsageError(std::string("--seed: ") + e.what());
  }
  request.out = args.out;
  request.force = args.force;
  return run_render(request);
}

std::optional<std::uint64_t> parse_seed(const std::string& text);

// MPE replays from an explicit start state (--init); football from a map style's start state
// drawn with --seed, as the environment draws it.
int replay_command(const ReplayArgs& args) {
  const bool football = args.env == "football";
  if (!football && args.env != "mpe_tag")
    throw UsageError("replay: --env must be mpe_tag or football (got '" + args.env + "')");
  if (football && !args.init.empty()) throw UsageError("replay --env football: no --init (the map style's start is used)");
  if (!football && args.init.empty()) throw UsageError("replay --env mpe_tag: --init STATE.json is required");
  if (!football && args.map_style >= 0) throw UsageError("replay: --map-style belongs to --env football");
  std::vector<std::pair<const char*, std::string>> inputs{{"--actions", args.actions}};
  if (!football) inputs.insert(inputs.begin(), {"--init", args.init});
  for (const auto& [option, file] : inputs) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw UsageError(std::string(option) + ": no such file '" + file + "'");
  }
  const fs::path out = args.out;
  std::error_code ec;
  if (fs::exists(out, ec) && !args.force)
    throw UsageError("--out: '" + out.string() + "' exists; use --force to replace it or choose another file");
  std::string trace;
  if (football) {
    std::uint64_t seed = 1;
    try {
      seed = parse_seed(args.seed).value_or(1);
    } catch (const UsageError& e) {
      throw UsageError(std::string("--seed: ") + e.what());
    }
    const int style = args.map_style >= 0 ? args.map_style : spd::envs::FootballConfig{}.map_style;
    if (style > 7) throw UsageError("--map-style: expected 0-7 (got " + std::to_string(style) + ")");
    trace = spd::envs::replay_football_csv(read_file(args.actions), style, seed, args.actions);
  } else {
    trace = spd::envs::replay_mpe_csv(read_file(args.init), read_file(args.actions), args.prey, args.init, args.actions);
  }
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  write_file_atomic(out, trace);
  std::cout << "wrote " << out.string() << "\n";
  return 0;
}

int plot_command(const PlotRequest& request) {
  const PlotReport report = plot_runs(request);
  std::cout << "wrote " << report.svg.string() << "\n";
  if (report.png) std::cout << "wrote " << report.png->string() << " (rsvg-convert)\n";
  for (const std::string& note : report.notes) std::cerr << "spd_app: note: " << note << "\n";
  return 0;
}

int config_command(const ConfigArgs& args) {
  if (args.list == args.show) throw UsageError("config: give exactly one of --list and --show");
  if (args.list) {
    if (!args.config_file.empty() || !args.env.empty() || !args.overrides.empty())
      throw UsageError("config --list takes no --config, --env or overrides (they belong to --show)");
    std::cout << list_keys(args.markdown);
    return 0;
  }
  if (args.markdown) throw UsageError("config: --markdown goes with --list");
  std::cout << dump_toml(build_config(args.config_file, args.env, args.overrides));
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"spd_app: multi-agent skill discovery (SPD) and QMIX on MPE predator-prey and football", "spd_app"};
  app.set_version_flag("--version", std::string("spd_app, built on gwot ") + gwot::version_string);
  app.require_subcommand(1, 1);
  app.footer("Run 'spd_app <command> --help' for a command's options. Documentation: docs/spd_app.md");

  TrainArgs train_args;
  CLI::App* train = app.add_subcommand("train", "Train plain QMIX on the extrinsic reward");
  train->add_option("--env", train_args.env, "environment: mpe_tag | football (default: env.name of the configuration)");
  train->add_option("--config", train_args.config_file, "configuration file (.toml or .json)");
  train->add_option("--run-dir", train_args.run_dir,
                    "run directory (default: runs/<run.name>, or runs/<env>-qmix-<date>-<time>)");
  train->add_flag("--resume", train_args.resume,
                  "continue the run in --run-dir from its last checkpoint (overrides: run.t_max only)");
  train->add_option("overrides", train_args.overrides, kOverridesHelp);
  train->footer(
      "Precedence: struct defaults <- env.preset <- --config <- --env <- overrides; env.preset is\n"
      "applied before every explicit mpe.* key.");

  PretrainArgs pretrain_args;
  CLI::App* pretrain = app.add_subcommand("pretrain", "Discover skills without reward: SPD, DIAYN or WURL");
  pretrain->add_option("--env", pretrain_args.env, "environment: mpe_tag | football (default: env.name of the configuration)");
  pretrain->add_option("--algo", pretrain_args.algo, "spd | diayn | wurl (url.algorithm)");
  pretrain->add_option("--skills", pretrain_args.skills, "Z, the number of skills (url.skills)")
      ->check(CLI::PositiveNumber);
  pretrain->add_option("--config", pretrain_args.config_file, "configuration file (.toml or .json)");
  pretrain->add_option("--run-dir", pretrain_args.run_dir,
                       "run directory (default: runs/<run.name>, or runs/<env>-<algo>-<date>-<time>)");
  pretrain->add_flag("--resume", pretrain_args.resume,
                     "continue the run in --run-dir from its last checkpoint (overrides: run.t_max only)");
  pretrain->add_option("overrides", pretrain_args.overrides, kOverridesHelp);
  pretrain->footer(
      "Precedence: struct defaults <- env.preset (default here: spd; football: url.beta_r = 10) <-\n"
      "--config <- --env, --algo, --skills <- overrides; env.preset is applied before every\n"
      "explicit mpe.* key.");

  FinetuneArgs finetune_args;
  CLI::App* finetune = app.add_subcommand(
      "finetune", "Fine-tune pretrained skills on a downstream task (or QMIX from scratch without --from)");
  finetune->add_option("--env", finetune_args.env, "environment (default: env.name of the configuration)");
  finetune->add_option("--from", finetune_args.from,
                       "pretraining run directory (finetune.from); absent: QMIX from scratch");
  finetune->add_option("--skill", finetune_args.skill, "fine-tune this skill only, no selection (finetune.skill)")
      ->check(CLI::NonNegativeNumber);
  finetune->add_option("--map-style", finetune_args.map_style, "football map style 0-7 (football.map_style)")
      ->check(CLI::NonNegativeNumber);
  finetune->add_option("--config", finetune_args.config_file, "configuration file (.toml or .json)");
  finetune->add_option("--run-dir", finetune_args.run_dir,
                       "run directory (default: runs/<run.name>, or runs/<env>-finetune|qmix-<date>-<time>)");
  finetune->add_flag("--resume", finetune_args.resume,
                     "continue the run in --run-dir from its last checkpoint (overrides: run.t_max only)");
  finetune->add_option("overrides", finetune_args.overrides, kOverridesHelp);
  finetune->footer(
      "Precedence: struct defaults <- the pretraining run's network shapes (and, for football,\n"
      "finetune.load_mixer/load_optim = true) <- --config <- --env, --from, --skill, --map-style <-\n"
      "overrides. Selection: every skill trains on the task for finetune.judge_t steps, the best by\n"
      "an EMA of greedy test returns continues. Documentation: docs/spd_app.md");

  EvaluateArgs evaluate_args;
  CLI::App* evaluate = app.add_subcommand("evaluate", "Score pretraining runs' skills: DSR and d_sp (Table 1)");
  evaluate->add_option("runs", evaluate_args.runs, "pretraining run directories; LABEL:DIR groups by a label too")
      ->required();
  evaluate->add_option("--episodes", evaluate_args.episodes, "greedy episodes per skill")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  evaluate->add_option("--dsr-steps", evaluate_args.dsr_steps, "discriminator training steps (batches of 200)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  evaluate->add_option("--dsp-repeats", evaluate_args.dsp_repeats, "d_sp draws per skill")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  evaluate->add_option("--dsp-samples", evaluate_args.dsp_samples, "graphs per skill and d_sp draw")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  evaluate->add_option("--gw-numerics", evaluate_args.gw_numerics,
                       "numerics of d_sp's GW solver: safe, or reference (the SPD code's +1e-10 guards, under "
                       "which large graphs collapse to 0); the other is reported beside it")
      ->capture_default_str()
      ->check(CLI::IsMember({"safe", "reference"}));
  evaluate->add_option("--gw-stopping", evaluate_args.gw_stopping,
                       "d_sp's GW stopping: per_problem, or batch_wide (the SPD code's; slower)")
      ->capture_default_str()
      ->check(CLI::IsMember({"per_problem", "batch_wide"}));
  evaluate->add_option("--seed", evaluate_args.seed, "evaluation seed (default: each run's run.seed)");
  evaluate->add_option("--threads", evaluate_args.threads, "worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  evaluate->add_option("--out", evaluate_args.out, "Markdown report to write (default: standard output)");
  evaluate->add_option("--json", evaluate_args.json, "JSON report to write");
  evaluate->add_flag("--force", evaluate_args.force, "replace existing output files");

  RenderArgs render_args;
  CLI::App* render = app.add_subcommand("render", "Draw a pretraining run's skills as SVG trajectories");
  render->add_option("run", render_args.run, "pretraining run directory")->required();
  render->add_option("--skill", render_args.skill, "the skill to draw")->check(CLI::NonNegativeNumber);
  render->add_flag("--grid", render_args.grid, "draw every skill, one panel each");
  render->add_option("--episodes", render_args.episodes, "greedy episodes per skill")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  render->add_option("--seed", render_args.seed, "episode seed (default: the run's run.seed)");
  render->add_option("--out", render_args.out,
                     "SVG file to write (default: <run name>_skill_<K>.svg or <run name>_skills.svg)");
  render->add_flag("--force", render_args.force, "replace an existing output file");

  ReplayArgs replay_args;
  CLI::App* replay = app.add_subcommand("replay", "Replay actions from a start state and write the trajectory");
  replay->add_option("--env", replay_args.env, "environment: mpe_tag | football")->capture_default_str();
  replay->add_option("--init", replay_args.init, "mpe_tag: start state (STATE.json)");
  replay->add_option("--map-style", replay_args.map_style, "football: map style 0-7 (default 6)")
      ->check(CLI::NonNegativeNumber);
  replay->add_option("--seed", replay_args.seed, "football: the seed that draws the start state")
      ->capture_default_str();
  replay->add_option("--actions", replay_args.actions, "actions, one row per step (ACTIONS.csv)")->required();
  replay->add_option("--out", replay_args.out, "trajectory to write (TRACE.csv)")->required();
  replay->add_option("--prey", replay_args.prey, "number of prey (the last agents of the state)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  replay->add_flag("--force", replay_args.force, "replace --out if it exists");

  PlotRequest plot_request;
  std::vector<std::string> plot_runs_args;
  std::string plot_out;
  CLI::App* plot = app.add_subcommand("plot", "Plot learning curves of runs (SVG; PNG with rsvg-convert)");
  plot->add_option("runs", plot_runs_args,
                    "run directories (or metrics.csv files); LABEL:RUN runs are drawn as one curve, their mean")
      ->required();
  plot->add_option("--x", plot_request.x, "column for the x axis")->capture_default_str();
  plot->add_option("--y", plot_request.y, "column for the y axis")->capture_default_str();
  plot->add_option("--out", plot_out, "SVG file to write (default: <y>.svg); the PNG goes next to it");
  plot->add_option("--title", plot_request.title, "figure title");
  plot->add_flag("--force", plot_request.force, "replace existing output files");

  ConfigArgs config_args;
  CLI::App* config = app.add_subcommand("config", "List the configuration keys or show a resolved configuration");
  config->add_flag("--list", config_args.list, "every key with its type, default and description");
  config->add_flag("--markdown", config_args.markdown, "with --list: as a Markdown table");
  config->add_flag("--show", config_args.show, "the resolved configuration as TOML");
  config->add_option("--config", config_args.config_file, "with --show: configuration file (.toml or .json)");
  config->add_option("--env", config_args.env, "with --show: environment (mpe_tag | football)");
  config->add_option("overrides", config_args.overrides, kOverridesHelp);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "spd_app: error: " << e.what() << "\n(run 'spd_app --help' for usage)\n";
    return 2;
  }

  if (*train) return train_command(train_args);
  if (*pretrain) return pretrain_command(pretrain_args);
  if (*finetune) return finetune_command(finetune_args);
  if (*evaluate) return evaluate_command(evaluate_args);
  if (*render) return render_command(render_args);
  if (*replay) return replay_command(replay_args);
  if (*plot) {
    for (const std::string& r : plot_runs_args) plot_request.runs.emplace_back(r);
    plot_request.out = plot_out;
    return plot_command(plot_request);
  }
  return config_command(config_args);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "spd_app: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spd_app: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "spd_app: error: unknown failure\n";
    return 1;
  }
}
