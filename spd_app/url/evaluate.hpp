#pragma once
// Evaluation of unsupervised skills as Table 1 of the SPD paper reports them, following the
// reference evaluator (docs/evaluation.md): greedy episodes of every skill (greedy_play.hpp),
// then the discriminator success rate (dsr.hpp) and the discrepancy of synergy patterns
// (dsp.hpp); one run's evaluation and the aggregation of several runs per method (mean +- std
// over seeds, d_sp normalised by the largest method mean). Pure computation: the command line
// (cli/evaluate_command.*) finds runs, formats the reports (cli/evaluation_report.*) and writes
// files.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "common/validity.hpp"
#include "url/dsp.hpp"
#include "url/dsr.hpp"
#include "url/greedy_play.hpp"
#include "url/skill_policies.hpp"

namespace spd::url {

struct RunEvaluation {
  std::string run;        // the run directory as given
  std::string label;      // optional group label (empty: grouped by algorithm only)
  std::string algorithm;  // url.algorithm: spd | diayn | wurl
  std::uint64_t run_seed = 0;   // run.seed of the pretraining run
  std::uint64_t eval_seed = 0;  // the seed of the evaluation episodes, discriminators and draws
  int skills = 0, episodes = 0;
  long long samples = 0;  // all skills' steps
  DsrResult dsr;
  DspResult dsp;
};

struct EvaluateOptions : Validated<EvaluateOptions> {
  int episodes = 50;  // greedy episodes per skill
  DsrOptions dsr;     // its seed is derived from the evaluation seed
  DspOptions dsp;     // its seed is derived from the evaluation seed
  int threads = 0;    // episode collection (0: all cores)

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

// Told a line after each phase (episodes, DSR, d_sp) with what it did and how long it took.
using ProgressNote = std::function<void(const std::string& line)>;

// Greedy episodes, DSR and d_sp of one run's skills, seeds derived from eval_seed. The caller
// fills run, label, algorithm and run_seed.
RunEvaluation evaluate_skills(const SkillPolicies& policies, const EnvFactory& make_env,
                              const EvaluateOptions& options, std::uint64_t eval_seed,
                              const ProgressNote& note = {});
inline RunEvaluation evaluate_skills(const SkillPolicies& policies, const envs::MpeTagConfig& mpe,
                                     const EvaluateOptions& options, std::uint64_t eval_seed,
                                     const ProgressNote& note = {}) {
  return evaluate_skills(policies, mpe_env_factory(mpe), options, eval_seed, note);
}
// The same on samples already collected (tests, other environments).
RunEvaluation evaluate_samples(const EvaluationData& data, const EvaluateOptions& options, std::uint64_t eval_seed,
                               const ProgressNote& note = {});

struct MeanStd {
  double mean = 0.0, std = 0.0;  // std: population standard deviation (numpy's default)
  int n = 0;
};
MeanStd mean_std(std::span<const double> values);

struct MethodSummary {
  std::string algorithm, label;
  std::vector<std::uint64_t> seeds;  // run seeds, in input order
  MeanStd dsr, heldout_accuracy, d_sp;
  MeanStd mean_edge, d_sp_scale_free;
  MeanStd d_sp_numerics_safe, d_sp_numerics_reference, collapsed_share;
  // Each run's d_sp divided by the largest method mean of d_sp (Table 1's normalisation), so
  // the largest method has mean 1.
  MeanStd d_sp_normalised;
};
struct EvaluationSummary {
  std::vector<MethodSummary> methods;  // groups (algorithm, label) in order of first appearance
  double d_sp_reference = 0.0;         // the largest method mean of d_sp (the normaliser)
  std::string reference_method;        // the group that has it
};
EvaluationSummary summarise_runs(const std::vector<RunEvaluation>& runs);

}  // namespace spd::url
