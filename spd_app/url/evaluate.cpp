#include "url/evaluate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace spd::url {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string format_g(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// splitmix64: independent streams for the evaluation's parts from one seed, so that changing
// one part's settings (say the DSR steps) leaves the others' draws as they were.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Seconds since construction or the previous lap, as text for the progress notes.
class Stopwatch {
 public:
  std::string lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", s);
    return text;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

std::string EvaluateOptions::first_problem() const {
  if (episodes < 1) return "episodes must be >= 1 (got " + std::to_string(episodes) + ")";
  if (threads < 0) return "threads must be >= 0 (got " + std::to_string(threads) + ")";
  if (std::string m; !dsr.is_valid(&m)) return m;
  if (std::string m; !dsp.is_valid(&m)) return m;
  return {};
}

RunEvaluation evaluate_samples(const EvaluationData& data, const EvaluateOptions& options, std::uint64_t eval_seed,
                               const ProgressNote& note) {
  if (std::string m; !options.is_valid(&m)) throw std::invalid_argument("evaluate: " + m);
  if (std::string m; !data.is_valid(&m)) throw std::invalid_argument("evaluate: " + m);
  RunEvaluation r;
  r.eval_seed = eval_seed;
  r.skills = static_cast<int>(data.skills.size());
  r.episodes = data.skills.front().episodes();
  for (const SkillSamples& s : data.skills) r.samples += s.steps();
  Stopwatch clock;
  DsrOptions dsr = options.dsr;
  dsr.seed = derive_seed(eval_seed, 10);
  r.dsr = discriminator_success_rate(data, dsr);
  if (note)
    note("DSR " + format_g(r.dsr.dsr) + ", held-out accuracy " + format_g(r.dsr.heldout_accuracy) + " (" +
         std::to_string(r.samples) + " samples, " + clock.lap() + ")");
  DspOptions dsp = options.dsp;
  dsp.seed = derive_seed(eval_seed, 20);
  r.dsp = synergy_pattern_discrepancy(data, dsp);
  if (note)
    note("d_sp " + format_g(r.dsp.d_sp) + " (safe numerics " + format_g(r.dsp.d_sp_numerics_safe) + ", reference " +
         format_g(r.dsp.d_sp_numerics_reference) + ", " + format_g(100.0 * r.dsp.collapsed_share) +
         " % of pairs collapsed; scale-free " + format_g(r.dsp.d_sp_scale_free) + "; " + std::to_string(dsp.repeats) +
         " draws of " + std::to_string(r.dsp.samples) + " graphs per skill, " + clock.lap() + ")");
  return r;
}

RunEvaluation evaluate_skills(const SkillPolicies& policies, const EnvFactory& make_env,
                              const EvaluateOptions& options, std::uint64_t eval_seed, const ProgressNote& note) {
  if (std::string m; !options.is_valid(&m)) throw std::invalid_argument("evaluate: " + m);
  Stopwatch clock;
  const EvaluationData data = collect_greedy_samples(policies, make_env, options.episodes, eval_seed, options.threads);
  if (note)
    note("greedy episodes: " + std::to_string(data.skills.size()) + " skills x " + std::to_string(options.episodes) +
         " (" + clock.lap() + ")");
  return evaluate_samples(data, options, eval_seed, note);
}

MeanStd mean_std(std::span<const double> values) {
  MeanStd m;
  m.n = static_cast<int>(values.size());
  if (values.empty()) {
    m.mean = m.std = kNaN;
    return m;
  }
  double sum = 0.0;
  for (const double v : values) sum += v;
  m.mean = sum / double(values.size());
  double sq = 0.0;
  for (const double v : values) sq += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(sq / double(values.size()));
  return m;
}

EvaluationSummary summarise_runs(const std::vector<RunEvaluation>& runs) {
  EvaluationSummary summary;
  std::vector<std::vector<const RunEvaluation*>> members;
  for (const RunEvaluation& run : runs) {
    std::size_t g = 0;
    while (g < summary.methods.size() &&
           (summary.methods[g].algorithm != run.algorithm || summary.methods[g].label != run.label))
      ++g;
    if (g == summary.methods.size()) {
      MethodSummary m;
      m.algorithm = run.algorithm;
      m.label = run.label;
      summary.methods.push_back(std::move(m));
      members.emplace_back();
    }
    summary.methods[g].seeds.push_back(run.run_seed);
    members[g].push_back(&run);
  }
  auto column = [](const std::vector<const RunEvaluation*>& group, auto field) {
    std::vector<double> v;
    for (const RunEvaluation* run : group) v.push_back(field(*run));
    return v;
  };
  summary.d_sp_reference = kNaN;
  for (std::size_t g = 0; g < summary.methods.size(); ++g) {
    MethodSummary& m = summary.methods[g];
    m.dsr = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsr.dsr; }));
    m.heldout_accuracy = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsr.heldout_accuracy; }));
    m.d_sp = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsp.d_sp; }));
    m.mean_edge = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsp.mean_edge; }));
    m.d_sp_scale_free = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsp.d_sp_scale_free; }));
    m.d_sp_numerics_safe = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsp.d_sp_numerics_safe; }));
    m.d_sp_numerics_reference = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsp.d_sp_numerics_reference; }));
    m.collapsed_share = mean_std(column(members[g], [](const RunEvaluation& r) { return r.dsp.collapsed_share; }));
    if (std::isfinite(m.d_sp.mean) && !(m.d_sp.mean <= summary.d_sp_reference)) {
      summary.d_sp_reference = m.d_sp.mean;
      summary.reference_method = m.label.empty() ? m.algorithm : m.algorithm + " (" + m.label + ")";
    }
  }
  // Dividing every run by one constant scales the mean and the std alike, so the largest
  // method reads 1 and the others their fraction of it.
  const double ref = summary.d_sp_reference;
  const bool usable = std::isfinite(ref) && ref > 0.0;
  for (std::size_t g = 0; g < summary.methods.size(); ++g)
    summary.methods[g].d_sp_normalised = mean_std(column(members[g], [&](const RunEvaluation& r) {
      return usable ? r.dsp.d_sp / ref : kNaN;
    }));
  return summary;
}

}  // namespace spd::url
