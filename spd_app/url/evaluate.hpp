#pragma once
// Evaluation of unsupervised skills as Table 1 of the SPD paper reports them, following the
// reference evaluator (reference-implementation.md section 4): greedy episodes of every skill,
// then the discriminator success rate (DSR) and the discrepancy of synergy patterns (d_sp) of
// the per-step node positions; aggregation of several runs per method (mean +- std over seeds,
// d_sp normalised by the largest method mean) and the Markdown / JSON reports.
// Pure computation: the command line (cli/evaluate_command.*) finds runs and writes files.
// docs/evaluation.md gives the formulas and what differs from the reference.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <gwot/graph_set.hpp>

#include "envs/env.hpp"
#include "envs/mpe_config.hpp"
#include "marl/agent_network.hpp"
#include "marl/controller.hpp"
#include "marl/qmix_config.hpp"

namespace spd::url {

// ---- the skills of a pretraining run ---------------------------------------------------------

// <run_dir>/models/skill_<z>.params: nn::save_parameters of skill z's agent parameters.
std::filesystem::path skill_model_path(const std::filesystem::path& run_dir, int skill);
// Where `spd_app finetune` keeps the team it trains (the chosen skill, or the best-scored one
// while selecting), written with every checkpoint: models/policy.params (agent parameters) and
// models/policy.learner (agent, mixer, targets, optimiser).
std::filesystem::path finetuned_model_path(const std::filesystem::path& run_dir);

struct SkillPolicies {
  envs::EnvSpec spec;
  marl::AgentInputLayout layout;
  int hidden_dim = 0;
  std::vector<marl::RnnAgent> agents;  // one per skill; not resized after loading (parameters point into it)
};

// The agent input layout a skill's network was built with (the contract of the pretraining loop).
marl::AgentInputLayout skill_input_layout(const envs::EnvSpec& spec, const marl::QmixConfig& qmix);
// Builds the environment the skills were trained in, seeded (evaluation is environment-neutral).
using EnvFactory = std::function<std::unique_ptr<envs::MultiAgentEnv>(std::uint64_t seed)>;
EnvFactory mpe_env_factory(const envs::MpeTagConfig& mpe);

// Z agents shaped for the environment `spec` describes, with qmix's widths, each loaded from
// skill_model_path(run_dir, z). Throws std::runtime_error naming the file that is missing or
// whose parameters do not match those shapes.
SkillPolicies load_skill_policies(const std::filesystem::path& run_dir, const envs::EnvSpec& spec,
                                  const marl::QmixConfig& qmix, int skills);
// One agent, from a fine-tuning run's finetuned_model_path (same errors).
SkillPolicies load_finetuned_policy(const std::filesystem::path& run_dir, const envs::EnvSpec& spec,
                                    const marl::QmixConfig& qmix);
inline SkillPolicies load_skill_policies(const std::filesystem::path& run_dir, const envs::MpeTagConfig& mpe,
                                         const marl::QmixConfig& qmix, int skills) {
  return load_skill_policies(run_dir, mpe_env_factory(mpe)(0)->spec(), qmix, skills);
}

// ---- greedy play -----------------------------------------------------------------------------

// Called with the team's observations (n_agents * obs_dim floats) before the actions of step
// t = 0 .. length-1, and once more with t = length after the last step.
using StepObserver = std::function<void(int t, std::span<const float> observations)>;
// One episode with epsilon 0 (the reference's test mode); the same steps as marl::run_episode.
// Returns the episode length.
int play_greedy_episode(envs::MultiAgentEnv& env, const marl::RnnAgent& agent, marl::Controller& controller,
                        const StepObserver& observe);

// The samples of every skill: the synergy-graph node positions of each pre-action state of its
// greedy episodes (the states the reference pushes into its evaluation buffers).
struct SkillSamples {
  std::vector<float> positions;     // steps x nodes x 2 (node-major x, y)
  std::vector<int> episode_begin;   // step index where each episode starts, plus the total at the end
  int steps() const { return episode_begin.empty() ? 0 : episode_begin.back(); }
  int episodes() const { return episode_begin.empty() ? 0 : static_cast<int>(episode_begin.size()) - 1; }
};
struct EvaluationData {
  int nodes = 0;
  std::vector<SkillSamples> skills;
  std::string validate() const;  // empty when usable, else what is wrong
};

// `episodes` greedy episodes of every skill. Every skill plays from the same start states (the
// environment of each skill is seeded with `seed`), so skills differ by their policies only.
// Skills run in parallel on up to `threads` threads (0: all cores).
EvaluationData collect_greedy_samples(const SkillPolicies& policies, const EnvFactory& make_env, int episodes,
                                      std::uint64_t seed, int threads = 0);
inline EvaluationData collect_greedy_samples(const SkillPolicies& policies, const envs::MpeTagConfig& mpe,
                                             int episodes, std::uint64_t seed, int threads = 0) {
  return collect_greedy_samples(policies, mpe_env_factory(mpe), episodes, seed, threads);
}

// ---- DSR -------------------------------------------------------------------------------------

struct DsrOptions {
  int steps = 1000;      // discriminator updates
  int batch = 200;       // samples per update, drawn without replacement
  int hidden = 256;      // MLP in-hidden-hidden-Z
  double lr = 3e-4;      // Adam
  double heldout_fraction = 0.2;  // episodes of each skill kept out of the held-out fit
  std::uint64_t seed = 0;
  std::string validate() const;
};

struct DsrResult {
  // The reference's score: a fresh discriminator fit on all samples, then
  // exp(mean over the same samples of log q(z_true | s)), a geometric-mean probability.
  double dsr = 0.0;
  double fit_accuracy = 0.0;  // argmax accuracy of that discriminator on the same samples
  // Ours: a second fresh discriminator fit on (1 - heldout_fraction) of each skill's episodes,
  // scored on the other episodes; NaN when a skill has fewer than 2 episodes.
  double heldout_accuracy = 0.0;
  double heldout_dsr = 0.0;   // the geometric-mean probability on the held-out samples
  int samples = 0, heldout_samples = 0;
  std::vector<double> per_skill_dsr;               // exp(mean log q(z | s)) over skill z's samples
  std::vector<double> per_skill_heldout_accuracy;  // over skill z's held-out samples
};

// Features are the concatenated node positions (the reference's 8-D input in MPE). Throws
// std::invalid_argument when the data is unusable (fewer than 2 skills, a skill without samples).
DsrResult discriminator_success_rate(const EvaluationData& data, const DsrOptions& options);

// ---- d_sp ------------------------------------------------------------------------------------

struct DspOptions {
  int repeats = 150;  // draws per skill
  int samples = 25;   // graphs per skill and draw (the reference: 2500 // 100)
  std::uint64_t seed = 0;
  // The GW solver and matching; the defaults are the reference parameters (proximal, beta 0.1,
  // 100 x 50 iterations, tolerances 1e-3, squared GW value, optimal matching) with gwot's Safe
  // numerics and per-problem stopping. set.gw.numerics decides which numerics give d_sp; the
  // other is computed on the same draws too (DspResult::d_sp_numerics_safe, d_sp_numerics_reference).
  gwot::GraphSetOptions set = {};
  std::string validate() const;
};

struct DspResult {
  // Mean over skills z of: mean over draws of min_{k != z} sum_t GW(G_t, G^k_rho(t)) between
  // `samples` graphs of z and `samples` of k under the optimal matching rho (gwot::dsp_metric).
  double d_sp = 0.0;
  std::vector<double> per_skill_mean, per_skill_std;  // over the draws
  int samples = 0;
  // d_sp under each numerics on the same draws (one of them is d_sp), and the share of the
  // draws' pairwise GW problems that collapse under the reference's numerics (value <= 1e-9
  // where Safe numerics give more; docs/evaluation.md).
  double d_sp_numerics_safe = 0.0, d_sp_numerics_reference = 0.0;
  double collapsed_share = 0.0;
  long long pair_problems = 0;
  // Not in the reference, to tell shape from size: the mean distance between two synergy nodes
  // (over all graphs of all skills), and d_sp of the same draws on graphs divided by their own
  // mean distance (squared GW grows with the square of the scale; this one does not), always
  // with Safe numerics (the measure is ours, and the reference's would collapse).
  double mean_edge = 0.0;
  double d_sp_scale_free = 0.0;
};

// Throws std::invalid_argument when a skill has fewer than options.samples samples.
DspResult synergy_pattern_discrepancy(const EvaluationData& data, const DspOptions& options);

// ---- one run, several runs -------------------------------------------------------------------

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

struct EvaluateOptions {
  int episodes = 50;  // greedy episodes per skill
  DsrOptions dsr;     // its seed is derived from the evaluation seed
  DspOptions dsp;     // its seed is derived from the evaluation seed
  int threads = 0;    // episode collection (0: all cores)
  std::string validate() const;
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

// The report: settings, the method table (mean +- std), the run table and per-skill tables,
// with notes on what each column is.
std::string evaluation_markdown(const std::vector<RunEvaluation>& runs, const EvaluationSummary& summary,
                                const EvaluateOptions& options);
// The same numbers as JSON (NaN as null).
std::string evaluation_json(const std::vector<RunEvaluation>& runs, const EvaluationSummary& summary,
                            const EvaluateOptions& options);

}  // namespace spd::url
