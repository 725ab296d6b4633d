#pragma once
// The `evaluate` command (Table 1 of the SPD paper for pretraining runs) and the loading of a
// pretraining run that `evaluate` and `render` share.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/config.hpp"
#include "url/evaluate.hpp"

namespace spd::cli {

struct PretrainingRun {
  std::filesystem::path dir;
  AppConfig config;              // from the run's config.toml
  std::string algorithm;         // url.algorithm as its word (spd, diayn, wurl)
  url::SkillPolicies policies;   // url.skills agents from models/ (one for a fine-tuning run)
  bool finetuned = false;        // a `spd_app finetune` run: models/policy.params, its one team
};
// Loads a pretraining run's skills, or the team of a fine-tuning run (models/policy.params).
// Throws UsageError when dir is not a run directory (no config.toml) or has no models/ yet, and
// std::runtime_error when a model file is missing or does not fit the configuration.
PretrainingRun load_pretraining_run(const std::filesystem::path& dir);

// A RUN argument: a directory, or LABEL:DIR to group runs under a label as well as by
// url.algorithm. An argument that names an existing path is always a directory.
struct RunArgument {
  std::string label;
  std::filesystem::path dir;
};
RunArgument parse_run_argument(const std::string& text);

struct EvaluateRequest {
  std::vector<std::string> runs;      // RUN arguments
  url::EvaluateOptions options;
  std::optional<std::uint64_t> seed;  // default: each run's run.seed
  std::filesystem::path out;          // Markdown report; empty: standard output
  std::filesystem::path json;         // JSON report; empty: none
  bool force = false;                 // replace existing output files
};
// Evaluates every run, prints what it is doing on stderr, writes the reports. Throws UsageError
// for bad options, runs that cannot be loaded as such, or existing output files without force.
int run_evaluate(const EvaluateRequest& request);

}  // namespace spd::cli
