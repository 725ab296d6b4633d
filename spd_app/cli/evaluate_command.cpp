#include "cli/evaluate_command.hpp"

#include <iostream>

#include "cli/atomic_file.hpp"
#include "cli/env_factory.hpp"
#include "cli/errors.hpp"
#include "cli/evaluation_report.hpp"

namespace spd::cli {

namespace fs = std::filesystem;

RunArgument parse_run_argument(const std::string& text) {
  std::error_code ec;
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || fs::exists(text, ec)) return RunArgument{"", text};
  return RunArgument{text.substr(0, colon), text.substr(colon + 1)};
}

namespace {

void check_output(const fs::path& file, bool force, const char* option) {
  std::error_code ec;
  if (!file.empty() && fs::exists(file, ec) && !force)
    throw UsageError(std::string(option) + ": '" + file.string() + "' exists; use --force to replace it");
}

void write_output(const fs::path& file, const std::string& text) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  write_file_atomic(file, text);
}

}  // namespace

int run_evaluate(const EvaluateRequest& request) {
  if (request.runs.empty()) throw UsageError("evaluate: no runs given");
  if (std::string m; !request.options.is_valid(&m)) throw UsageError("evaluate: " + m);
  check_output(request.out, request.force, "--out");
  check_output(request.json, request.force, "--json");
  if (!request.out.empty() && request.out == request.json)
    throw UsageError("--out and --json name the same file '" + request.out.string() + "'");

  // Every run is loaded before the first is evaluated, so a typo in the last argument fails
  // in a second, not after an hour.
  std::vector<RunArgument> args;
  std::vector<TrainedRun> loaded;
  for (const std::string& text : request.runs) {
    args.push_back(parse_run_argument(text));
    loaded.push_back(load_trained_run(args.back().dir));
    const TrainedRun& run = loaded.back();
    const long long steps = static_cast<long long>(request.options.episodes) * run.policies.spec.episode_limit;
    if (request.options.dsp.samples > steps)
      throw UsageError("--dsp-samples " + std::to_string(request.options.dsp.samples) + " exceeds the " +
                       std::to_string(steps) + " steps per skill of --episodes " +
                       std::to_string(request.options.episodes) + " in run '" + text + "'");
    if (run.kind == RunKind::FineTuning)
      throw UsageError("run '" + text + "' is a fine-tuning run (one team); evaluate compares the skills of "
                       "pretraining runs");
    if (run.config.url.skills < 2)
      throw UsageError("run '" + text + "' has url.skills = " + std::to_string(run.config.url.skills) +
                       "; DSR and d_sp compare at least 2 skills");
  }

  std::vector<url::RunEvaluation> results;
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    const TrainedRun& run = loaded[i];
    const std::uint64_t seed = request.seed.value_or(run.config.run.seed);
    const std::string name = request.runs[i];
    std::cerr << "evaluate " << name << " (" << run.algorithm << ", " << run.config.url.skills << " skills, seed "
              << seed << ")\n";
    url::RunEvaluation r = url::evaluate_skills(run.policies, [&run](std::uint64_t s) { return make_env(run.config, s); }, request.options, seed,
                                                [](const std::string& line) { std::cerr << "  " << line << "\n"; });
    r.run = args[i].dir.string();
    r.label = args[i].label;
    r.algorithm = run.algorithm;
    r.run_seed = run.config.run.seed;
    results.push_back(std::move(r));
  }

  const url::EvaluationSummary summary = url::summarise_runs(results);
  const std::string markdown = evaluation_markdown(results, summary, request.options);
  if (request.out.empty()) {
    std::cout << markdown;
  } else {
    write_output(request.out, markdown);
    std::cerr << "wrote " << request.out.string() << "\n";
  }
  if (!request.json.empty()) {
    write_output(request.json, evaluation_json(results, summary, request.options));
    std::cerr << "wrote " << request.json.string() << "\n";
  }
  return 0;
}

}  // namespace spd::cli
