#include "cli/evaluation_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/text_format.hpp"

namespace spd::cli {

using namespace spd::url;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t usize(long long v) { return static_cast<std::size_t>(v); }

}  // namespace

namespace {

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string significant(double v) { return std::isfinite(v) ? format_significant(v) : "n/a"; }

std::string plus_minus(const MeanStd& m, int decimals) {
  if (!std::isfinite(m.mean)) return "n/a";
  return fixed(m.mean, decimals) + " ± " + fixed(m.std, decimals);
}

MeanStd percent(MeanStd m) {
  m.mean *= 100.0;
  m.std *= 100.0;
  return m;
}

std::string plus_minus_significant(const MeanStd& m) {
  if (!std::isfinite(m.mean)) return "n/a";
  return significant(m.mean) + " ± " + significant(m.std);
}

// Markdown table cells: a '|' inside a run's path would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string seed_list(const std::vector<std::uint64_t>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size(); ++i) out += (i ? ", " : "") + std::to_string(seeds[i]);
  return out;
}

std::string method_name(const std::string& algorithm, const std::string& label) {
  return label.empty() ? algorithm : algorithm + " (" + label + ")";
}

std::string settings_text(const EvaluateOptions& o) {
  const gwot::BatchedGWOptions& gw = o.dsp.set.gw;
  std::string t;
  t += "- Greedy episodes per skill: " + std::to_string(o.episodes) + " (epsilon 0; every skill from the same start states).\n";
  t += "- DSR: a fresh discriminator (MLP in-" + std::to_string(o.dsr.hidden) + "-" + std::to_string(o.dsr.hidden) +
       "-Z, Adam lr " + significant(o.dsr.lr) + ") trained " + std::to_string(o.dsr.steps) + " steps on batches of " +
       std::to_string(o.dsr.batch) +
       " drawn from all samples, then exp(mean log q(z|s)) on the same samples (the reference's score).\n";
  t += "- Held-out accuracy (not in the reference): a second discriminator trained the same way on a random " +
       fixed(100.0 * (1.0 - o.dsr.heldout_fraction), 0) + " % of each skill's episodes; argmax accuracy on the other " +
       fixed(100.0 * o.dsr.heldout_fraction, 0) + " %.\n";
  t += "- d_sp: for each skill, " + std::to_string(o.dsp.repeats) + " draws of " + std::to_string(o.dsp.samples) +
       " graphs of it and of every other skill; the optimally matched sum of " +
       std::string(gwot::to_string(o.dsp.set.value)) + " GW values to the nearest other skill; mean over draws and skills. GW: " +
       std::string(gwot::to_string(gw.solver)) + ", beta " +
       significant(gw.beta) + ", " + std::to_string(gw.outer_iter) + " x " + std::to_string(gw.inner_iter) +
       " iterations, tolerances " + significant(gw.outer_tol) + " / " + significant(gw.inner_tol) + ", " +
       std::string(gwot::to_string(gw.numerics)) + " numerics, " + std::string(gwot::to_string(gw.stopping)) +
       " stopping. The other numerics run on the same draws (columns d_sp safe / d_sp reference); "
       "collapsed pairs: the share of the draws' pairwise GW problems whose value is <= 1e-9 under the "
       "reference's numerics while Safe numerics give more.\n";
  return t;
}

}  // namespace

std::string evaluation_markdown(const std::vector<RunEvaluation>& runs, const EvaluationSummary& summary,
                                const EvaluateOptions& options) {
  bool labels = false;
  for (const RunEvaluation& r : runs) labels = labels || !r.label.empty();
  std::string md = "# Skill evaluation\n\n" + settings_text(options);

  md += "\n## Methods (mean ± std over seeds)\n\n";
  md += "| method | runs | seeds | DSR | held-out accuracy | d_sp | normalised d_sp | mean node distance | "
        "scale-free d_sp | d_sp safe | d_sp reference | collapsed pairs |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodSummary& m : summary.methods)
    md += "| " + cell(method_name(m.algorithm, m.label)) + " | " + std::to_string(m.dsr.n) + " | " +
          seed_list(m.seeds) + " | " + plus_minus(m.dsr, 3) + " | " + plus_minus(m.heldout_accuracy, 3) + " | " +
          plus_minus_significant(m.d_sp) + " | " + plus_minus(m.d_sp_normalised, 3) + " | " +
          plus_minus_significant(m.mean_edge) + " | " + plus_minus_significant(m.d_sp_scale_free) + " | " +
          plus_minus_significant(m.d_sp_numerics_safe) + " | " + plus_minus_significant(m.d_sp_numerics_reference) +
          " | " + plus_minus(percent(m.collapsed_share), 1) + " % |\n";
  md += "\nstd is the population standard deviation over a method's runs (0 for a single run). "
        "Normalised d_sp: each run's d_sp divided by the largest method mean, " +
        significant(summary.d_sp_reference) +
        (summary.reference_method.empty() ? std::string() : " (" + cell(summary.reference_method) + ")") +
        ", as Table 1 of the paper presents it. Not in the reference: the mean distance between two "
        "synergy nodes, and scale-free d_sp, the same draws on graphs divided by their own mean distance "
        "(squared GW grows with the square of the scale; this measures the shape of the patterns only; "
        "Safe numerics). d_sp is the d_sp of the " + std::string(gwot::to_string(options.dsp.set.gw.numerics)) +
        " column.\n";

  md += "\n## Runs\n\n";
  md += std::string("| run |") + (labels ? " label |" : "") +
        " method | seed | eval seed | skills | samples | DSR | fit accuracy | held-out accuracy | held-out DSR | d_sp | "
        "d_sp safe | d_sp reference | collapsed pairs |\n";
  md += std::string("|---|") + (labels ? "---|" : "") + "---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunEvaluation& r : runs)
    md += "| " + cell(r.run) + " | " + (labels ? cell(r.label) + " | " : "") + cell(r.algorithm) + " | " +
          std::to_string(r.run_seed) + " | " + std::to_string(r.eval_seed) + " | " + std::to_string(r.skills) +
          " | " + std::to_string(r.samples) + " | " + fixed(r.dsr.dsr, 3) + " | " + fixed(r.dsr.fit_accuracy, 3) +
          " | " + fixed(r.dsr.heldout_accuracy, 3) + " | " + fixed(r.dsr.heldout_dsr, 3) + " | " +
          significant(r.dsp.d_sp) + " | " + significant(r.dsp.d_sp_numerics_safe) + " | " +
          significant(r.dsp.d_sp_numerics_reference) + " | " + fixed(100.0 * r.dsp.collapsed_share, 1) + " % |\n";

  md += "\n## Per skill\n";
  for (const RunEvaluation& r : runs) {
    md += "\n### " + r.run + " (" + method_name(r.algorithm, r.label) + ", seed " + std::to_string(r.run_seed) + ")\n\n";
    md += "| skill | DSR | held-out accuracy | d_sp (mean ± std over draws) |\n|---|---|---|---|\n";
    for (int z = 0; z < r.skills; ++z) {
      const auto at = [z](const std::vector<double>& v) { return usize(z) < v.size() ? v[usize(z)] : kNaN; };
      md += "| " + std::to_string(z) + " | " + fixed(at(r.dsr.per_skill_dsr), 3) + " | " +
            fixed(at(r.dsr.per_skill_heldout_accuracy), 3) + " | " + significant(at(r.dsp.per_skill_mean)) + " ± " +
            significant(at(r.dsp.per_skill_std)) + " |\n";
    }
  }
  return md;
}

std::string evaluation_json(const std::vector<RunEvaluation>& runs, const EvaluationSummary& summary,
                            const EvaluateOptions& options) {
  using nlohmann::json;
  auto mean_std_json = [](const MeanStd& m) { return json{{"mean", m.mean}, {"std", m.std}, {"n", m.n}}; };
  json j;
  const gwot::BatchedGWOptions& gw = options.dsp.set.gw;
  j["settings"] = {
      {"episodes", options.episodes},
      {"dsr", {{"steps", options.dsr.steps}, {"batch", options.dsr.batch}, {"hidden", options.dsr.hidden},
               {"lr", options.dsr.lr}, {"heldout_fraction", options.dsr.heldout_fraction},
               {"heldout_split", "by episode, per skill"}}},
      {"d_sp", {{"repeats", options.dsp.repeats}, {"samples", options.dsp.samples},
                {"value", std::string(gwot::to_string(options.dsp.set.value))},
                {"gw", {{"solver", std::string(gwot::to_string(gw.solver))},
                        {"beta", gw.beta}, {"outer_iterations", gw.outer_iter}, {"inner_iterations", gw.inner_iter},
                        {"outer_tol", gw.outer_tol}, {"inner_tol", gw.inner_tol},
                        {"numerics", std::string(gwot::to_string(gw.numerics))}, {"stopping", std::string(gwot::to_string(gw.stopping))}}},
                {"collapse_threshold", 1e-9}}},
      {"std", "population"}};
  j["runs"] = json::array();
  for (const RunEvaluation& r : runs) {
    json per_skill = json::array();
    for (int z = 0; z < r.skills; ++z) {
      const auto at = [z](const std::vector<double>& v) { return usize(z) < v.size() ? v[usize(z)] : kNaN; };
      per_skill.push_back({{"skill", z}, {"dsr", at(r.dsr.per_skill_dsr)},
                           {"heldout_accuracy", at(r.dsr.per_skill_heldout_accuracy)},
                           {"d_sp_mean", at(r.dsp.per_skill_mean)}, {"d_sp_std", at(r.dsp.per_skill_std)}});
    }
    j["runs"].push_back({{"run", r.run}, {"label", r.label}, {"algorithm", r.algorithm}, {"seed", r.run_seed},
                         {"eval_seed", r.eval_seed}, {"skills", r.skills}, {"episodes", r.episodes},
                         {"samples", r.samples}, {"dsr", r.dsr.dsr}, {"fit_accuracy", r.dsr.fit_accuracy},
                         {"heldout_accuracy", r.dsr.heldout_accuracy}, {"heldout_dsr", r.dsr.heldout_dsr},
                         {"heldout_samples", r.dsr.heldout_samples}, {"d_sp", r.dsp.d_sp},
                         {"mean_edge", r.dsp.mean_edge}, {"d_sp_scale_free", r.dsp.d_sp_scale_free},
                         {"d_sp_samples", r.dsp.samples}, {"d_sp_numerics_safe", r.dsp.d_sp_numerics_safe},
                         {"d_sp_numerics_reference", r.dsp.d_sp_numerics_reference},
                         {"collapsed_share", r.dsp.collapsed_share}, {"pair_problems", r.dsp.pair_problems},
                         {"per_skill", per_skill}});
  }
  j["methods"] = json::array();
  for (const MethodSummary& m : summary.methods)
    j["methods"].push_back({{"algorithm", m.algorithm}, {"label", m.label}, {"seeds", m.seeds},
                            {"dsr", mean_std_json(m.dsr)}, {"heldout_accuracy", mean_std_json(m.heldout_accuracy)},
                            {"d_sp", mean_std_json(m.d_sp)}, {"d_sp_normalised", mean_std_json(m.d_sp_normalised)},
                            {"mean_edge", mean_std_json(m.mean_edge)},
                            {"d_sp_scale_free", mean_std_json(m.d_sp_scale_free)},
                            {"d_sp_numerics_safe", mean_std_json(m.d_sp_numerics_safe)},
                            {"d_sp_numerics_reference", mean_std_json(m.d_sp_numerics_reference)},
                            {"collapsed_share", mean_std_json(m.collapsed_share)}});
  j["d_sp_reference"] = summary.d_sp_reference;
  j["reference_method"] = summary.reference_method;
  return j.dump(2) + "\n";
}

}  // namespace spd::cli
