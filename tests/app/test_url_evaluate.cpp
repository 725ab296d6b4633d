// Skill evaluation: DSR on synthetic skills (separable vs identical), d_sp (zero for identical
// graph distributions, positive otherwise), the aggregation arithmetic and normalisation, the
// Markdown and JSON reports, and the whole path from a run directory of randomly initialised
// agents in the pretraining contract's format (library and spd_app evaluate).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "temp_dir.hpp"
#include "cli/config.hpp"
#include "cli/errors.hpp"
#include "cli/evaluate_command.hpp"
#include "cli/evaluation_report.hpp"
#include "envs/mpe_tag.hpp"
#include "nn/optim.hpp"
#include "url/model_files.hpp"
#include "url/evaluate.hpp"

namespace fs = std::filesystem;
using namespace spd::url;
using spd::cli::evaluation_json;
using spd::cli::evaluation_markdown;

using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Z skills of `episodes` x `steps` samples of `nodes` nodes; sample(z, rng, out) writes one
// state's positions (nodes x 2).
template <class Sample>
EvaluationData synthetic(int Z, int episodes, int steps, int nodes, std::uint64_t seed, Sample sample) {
  EvaluationData d;
  d.nodes = nodes;
  std::mt19937_64 rng(seed);
  for (int z = 0; z < Z; ++z) {
    SkillSamples s;
    s.episode_begin.push_back(0);
    std::vector<float> p(static_cast<std::size_t>(2 * nodes));
    for (int e = 0; e < episodes; ++e) {
      for (int t = 0; t < steps; ++t) {
        sample(z, rng, p);
        s.positions.insert(s.positions.end(), p.begin(), p.end());
      }
      s.episode_begin.push_back(s.episode_begin.back() + steps);
    }
    d.skills.push_back(std::move(s));
  }
  return d;
}

DsrOptions quick_dsr() {
  DsrOptions o;
  o.hidden = 64;  // the reference's 256 is slower and not needed for these problems
  o.seed = 7;
  return o;
}

// Rotated and shifted copies of one configuration are the same graph (distances are kept).
void rigid_copy(const std::vector<float>& base, std::mt19937_64& rng, std::vector<float>& out) {
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586), shift(-2.0, 2.0);
  const double a = angle(rng), dx = shift(rng), dy = shift(rng);
  for (std::size_t i = 0; i < base.size() / 2; ++i) {
    const double x = base[2 * i], y = base[2 * i + 1];
    out[2 * i] = static_cast<float>(std::cos(a) * x - std::sin(a) * y + dx);
    out[2 * i + 1] = static_cast<float>(std::sin(a) * x + std::cos(a) * y + dy);
  }
}

RunEvaluation fake_run(const std::string& run, const std::string& algorithm, std::uint64_t seed, double dsr,
                       double acc, double d_sp, const std::string& label = "") {
  RunEvaluation r;
  r.run = run;
  r.algorithm = algorithm;
  r.label = label;
  r.run_seed = seed;
  r.eval_seed = seed;
  r.skills = 2;
  r.episodes = 1;
  r.samples = 100;
  r.dsr.dsr = dsr;
  r.dsr.heldout_accuracy = acc;
  r.dsr.fit_accuracy = acc;
  r.dsr.heldout_dsr = dsr;
  r.dsr.per_skill_dsr = {dsr, dsr};
  r.dsr.per_skill_heldout_accuracy = {acc, acc};
  r.dsp.d_sp = d_sp;
  r.dsp.per_skill_mean = {d_sp, d_sp};
  r.dsp.per_skill_std = {0.0, 0.0};
  r.dsp.samples = 25;
  return r;
}

// A pretraining run directory as the pretraining loop leaves it: config.toml and
// models/skill_<z>.params of randomly initialised agents. Skill `copy_of[z]` >= 0 gets the same
// parameters as that skill.
spd::cli::AppConfig write_random_run(const fs::path& dir, int skills, const std::vector<int>& copy_of = {}) {
  std::vector<spd::cli::Assignment> a;
  for (const char* o : {"env.preset=spd", "qmix.rnn_hidden_dim=16", "run.seed=5"}) a.push_back(spd::cli::parse_override(o));
  a.push_back(spd::cli::parse_override("url.skills=" + std::to_string(skills)));
  a.push_back(spd::cli::parse_override("url.algorithm=diayn"));
  const spd::cli::AppConfig config = spd::cli::resolve_config(a);
  REQUIRE(problem_of(config) == "");
  fs::create_directories(dir / "models");
  std::ofstream(dir / "config.toml") << spd::cli::dump_toml(config);
  const spd::envs::EnvSpec spec = spd::envs::make_mpe_tag(config.mpe, 0)->spec();
  const auto layout = spd::marl::agent_input_layout(spec, config.qmix);
  for (int z = 0; z < skills; ++z) {
    const int source = static_cast<std::size_t>(z) < copy_of.size() && copy_of[static_cast<std::size_t>(z)] >= 0
                           ? copy_of[static_cast<std::size_t>(z)]
                           : z;
    spd::marl::RnnAgent agent(layout.size(), config.qmix.rnn_hidden_dim, spec.n_actions);
    std::mt19937_64 rng(100 + static_cast<std::uint64_t>(source));
    agent.reset_parameters(rng);
    std::ofstream out(model_files::skill(dir, z), std::ios::binary);
    spd::nn::save_parameters(out, agent.parameters());
  }
  return config;
}

}  // namespace

TEST_CASE("url: DSR is near 1 for clearly separated skills and near 1/Z for identical ones") {
  const int Z = 4;
  SUBCASE("separated: each skill's nodes sit around their own place (MPE's scale)") {
    const EvaluationData d = synthetic(Z, 10, 20, 2, 1, [](int z, std::mt19937_64& rng, std::vector<float>& p) {
      std::normal_distribution<double> noise(0.0, 0.1);
      const double a = 1.5707963267948966 * z;
      for (std::size_t i = 0; i < p.size(); i += 2) {
        p[i] = static_cast<float>(1.5 * std::cos(a) + noise(rng));
        p[i + 1] = static_cast<float>(1.5 * std::sin(a) + noise(rng));
      }
    });
    const DsrResult r = discriminator_success_rate(d, quick_dsr());
    CHECK(r.samples == Z * 10 * 20);
    CHECK(r.heldout_samples == Z * 2 * 20);  // 20 % of each skill's 10 episodes
    CHECK(r.dsr > 0.9);
    CHECK(r.dsr <= 1.0);
    CHECK(r.fit_accuracy > 0.99);
    CHECK(r.heldout_accuracy > 0.99);
    CHECK(r.heldout_dsr > 0.9);
    REQUIRE(r.per_skill_dsr.size() == Z);
    for (const double v : r.per_skill_dsr) CHECK(v > 0.8);
    for (const double v : r.per_skill_heldout_accuracy) CHECK(v > 0.95);
  }
  SUBCASE("identical: every skill draws from the same distribution") {
    const EvaluationData d = synthetic(Z, 10, 20, 2, 2, [](int, std::mt19937_64& rng, std::vector<float>& p) {
      std::normal_distribution<double> noise(0.0, 1.0);
      for (float& v : p) v = static_cast<float>(noise(rng));
    });
    const DsrResult r = discriminator_success_rate(d, quick_dsr());
    CHECK(r.dsr > 0.2);
    CHECK(r.dsr < 0.35);  // 1/Z = 0.25, plus what a small net memorises of 800 samples
    CHECK(r.heldout_accuracy < 0.45);
    CHECK(r.heldout_dsr < 0.3);
  }
  SUBCASE("one episode per skill cannot be held out") {
    const EvaluationData d = synthetic(2, 1, 30, 2, 3, [](int z, std::mt19937_64&, std::vector<float>& p) {
      for (float& v : p) v = static_cast<float>(z);
    });
    const DsrResult r = discriminator_success_rate(d, quick_dsr());
    CHECK(r.dsr > 0.75);  // 1/Z = 0.5
    CHECK(r.fit_accuracy == 1.0);
    CHECK(std::isnan(r.heldout_accuracy));
    CHECK(std::isnan(r.per_skill_heldout_accuracy[0]));
  }
  CHECK_THROWS_AS(discriminator_success_rate(EvaluationData{}, quick_dsr()), std::invalid_argument);
}

TEST_CASE("url: d_sp is zero for identical graph distributions and positive otherwise") {
  const std::vector<float> base{0.0f, 0.0f, 1.0f, 0.2f, 0.3f, 1.4f, -0.8f, 0.9f};
  DspOptions o;
  o.repeats = 6;
  o.samples = 8;
  SUBCASE("every sample of every skill is the same graph (rigid motions of one configuration)") {
    const EvaluationData d = synthetic(3, 2, 10, 4, 4, [&](int, std::mt19937_64& rng, std::vector<float>& p) {
      rigid_copy(base, rng, p);
    });
    const DspResult r = synergy_pattern_discrepancy(d, o);
    CHECK(r.samples == 8);
    CHECK(r.per_skill_mean.size() == 3);
    CHECK(std::abs(r.d_sp) < 1e-4);
    CHECK(std::abs(r.d_sp_scale_free) < 1e-4);
    CHECK(r.mean_edge > 0.5);
  }
  SUBCASE("skills whose configurations are scaled differently") {
    const EvaluationData d = synthetic(3, 2, 10, 4, 4, [&](int z, std::mt19937_64& rng, std::vector<float>& p) {
      rigid_copy(base, rng, p);
      const float scale[] = {1.0f, 1.5f, 3.0f};
      for (float& v : p) v *= scale[z];
    });
    const DspResult r = synergy_pattern_discrepancy(d, o);
    CHECK(r.d_sp > 0.05);
    for (const double v : r.per_skill_mean) CHECK(v > 0.01);
    // Squared GW of a C against b C is (a - b)^2 times that of C against 0: skills 0 and 1 are
    // each other's nearest (0.5 apart), skill 2's nearest is skill 1, 1.5 apart: nine times more.
    CHECK(r.per_skill_mean[0] == doctest::Approx(r.per_skill_mean[1]).epsilon(0.01));
    CHECK(r.per_skill_mean[2] == doctest::Approx(9 * r.per_skill_mean[1]).epsilon(0.05));
    CHECK(r.d_sp == doctest::Approx((r.per_skill_mean[0] + r.per_skill_mean[1] + r.per_skill_mean[2]) / 3));
    // Same seed, same draws.
    CHECK(synergy_pattern_discrepancy(d, o).d_sp == r.d_sp);
    // One shape at three sizes: nothing is left once each graph is divided by its mean distance.
    CHECK(std::abs(r.d_sp_scale_free) < 1e-4);
    const DspResult unit = synergy_pattern_discrepancy(
        synthetic(3, 2, 10, 4, 4, [&](int, std::mt19937_64& rng, std::vector<float>& p) { rigid_copy(base, rng, p); }), o);
    CHECK(r.mean_edge == doctest::Approx(unit.mean_edge * (1.0 + 1.5 + 3.0) / 3).epsilon(1e-4));
  }
  SUBCASE("skills with different shapes keep a scale-free discrepancy") {
    const std::vector<float> line{0.0f, 0.0f, 1.0f, 0.0f, 2.0f, 0.0f, 3.0f, 0.0f};
    const EvaluationData d = synthetic(2, 2, 10, 4, 4, [&](int z, std::mt19937_64& rng, std::vector<float>& p) {
      rigid_copy(z == 0 ? base : line, rng, p);
    });
    const DspResult r = synergy_pattern_discrepancy(d, o);
    CHECK(r.d_sp_scale_free > 0.01);
  }
  const EvaluationData few = synthetic(2, 1, 5, 4, 4, [&](int, std::mt19937_64& rng, std::vector<float>& p) {
    rigid_copy(base, rng, p);
  });
  CHECK_THROWS_AS(synergy_pattern_discrepancy(few, o), std::invalid_argument);  // 5 < 8 samples
}

TEST_CASE("url: d_sp under both numerics on the same draws, and the pairs the reference's numerics collapse") {
  const std::vector<float> base{0.0f, 0.0f, 1.0f, 0.2f, 0.3f, 1.4f, -0.8f, 0.9f};
  auto skills_at = [&](float s0, float s1) {
    return synthetic(2, 2, 10, 4, 4, [&, s0, s1](int z, std::mt19937_64& rng, std::vector<float>& p) {
      rigid_copy(base, rng, p);
      for (float& v : p) v *= z == 0 ? s0 : s1;
    });
  };
  DspOptions safe;
  safe.repeats = 4;
  safe.samples = 8;
  DspOptions ref = safe;
  ref.set.gw.numerics = gwot::BatchedNumerics::Reference;
  SUBCASE("a compact and a spread skill: the reference reports about 0 for them") {
    const EvaluationData d = skills_at(1.0f, 4.0f);
    const DspResult s = synergy_pattern_discrepancy(d, safe), r = synergy_pattern_discrepancy(d, ref);
    CHECK(s.d_sp == s.d_sp_numerics_safe);
    CHECK(r.d_sp == r.d_sp_numerics_reference);
    CHECK(r.d_sp_numerics_safe == s.d_sp);            // the same draws, whichever is the headline
    CHECK(r.d_sp_numerics_reference == s.d_sp_numerics_reference);
    CHECK(s.d_sp > 1.0);
    CHECK(r.d_sp < 1e-6);
    CHECK(s.collapsed_share == r.collapsed_share);
    CHECK(s.collapsed_share == 1.0);                  // every cross-skill pair collapses
    CHECK(s.pair_problems == 2 * 4 * 8 * 8);          // skills x draws x samples^2 (one other skill)
    CHECK(r.d_sp_scale_free == s.d_sp_scale_free);    // the scale-free d_sp is always Safe
  }
  SUBCASE("two compact skills: nothing collapses and the numerics agree") {
    const EvaluationData d = skills_at(1.0f, 1.2f);
    const DspResult s = synergy_pattern_discrepancy(d, safe);
    CHECK(s.collapsed_share == 0.0);
    CHECK(s.d_sp_numerics_reference == doctest::Approx(s.d_sp).epsilon(0.05));
  }
}

TEST_CASE("url: aggregation is mean +- population std per method, d_sp normalised by the largest mean") {
  const double v[] = {1.0, 3.0};
  const MeanStd m = mean_std(v);
  CHECK(m.mean == 2.0);
  CHECK(m.std == 1.0);
  CHECK(m.n == 2);
  CHECK(std::isnan(mean_std({}).mean));

  const std::vector<RunEvaluation> runs{
      fake_run("runs/spd1", "spd", 1, 0.9, 0.8, 4.0), fake_run("runs/diayn1", "diayn", 1, 0.7, 0.6, 1.0),
      fake_run("runs/spd2", "spd", 2, 0.7, 1.0, 6.0), fake_run("runs/diayn2", "diayn", 2, 0.5, 0.4, 3.0),
      fake_run("runs/abl1", "spd", 1, 0.1, 0.1, 2.0, "no_match")};
  const EvaluationSummary s = summarise_runs(runs);
  REQUIRE(s.methods.size() == 3);
  CHECK(s.methods[0].algorithm == "spd");
  CHECK(s.methods[0].label.empty());
  CHECK(s.methods[1].algorithm == "diayn");
  CHECK(s.methods[2].label == "no_match");
  CHECK(s.methods[0].seeds == std::vector<std::uint64_t>{1, 2});
  CHECK(s.methods[0].dsr.mean == doctest::Approx(0.8));
  CHECK(s.methods[0].dsr.std == doctest::Approx(0.1));
  CHECK(s.methods[0].heldout_accuracy.mean == doctest::Approx(0.9));
  CHECK(s.methods[0].d_sp.mean == 5.0);
  CHECK(s.methods[0].d_sp.std == 1.0);
  CHECK(s.d_sp_reference == 5.0);
  CHECK(s.reference_method == "spd");
  CHECK(s.methods[0].d_sp_normalised.mean == doctest::Approx(1.0));
  CHECK(s.methods[0].d_sp_normalised.std == doctest::Approx(0.2));
  CHECK(s.methods[1].d_sp_normalised.mean == doctest::Approx(0.4));
  CHECK(s.methods[1].d_sp_normalised.std == doctest::Approx(0.2));
  CHECK(s.methods[2].d_sp_normalised.mean == doctest::Approx(0.4));
  CHECK(s.methods[2].d_sp_normalised.std == 0.0);
}

TEST_CASE("url: the Markdown and JSON reports") {
  std::vector<RunEvaluation> runs{fake_run("runs/spd1", "spd", 1, 0.9, 0.8, 4.0),
                                  fake_run("runs/spd2", "spd", 2, 0.7, 1.0, 6.0),
                                  fake_run("runs/a|b", "wurl", 3, 0.5, 0.5, 2.5)};
  runs[2].dsr.heldout_accuracy = std::nan("");
  runs[0].dsp.mean_edge = 1.5;
  runs[1].dsp.mean_edge = 2.5;
  runs[2].dsp.mean_edge = 1.0;
  runs[0].dsp.d_sp_scale_free = 0.25;
  runs[1].dsp.d_sp_scale_free = 0.75;
  runs[2].dsp.d_sp_scale_free = 0.25;
  for (RunEvaluation& r : runs) {  // Safe d_sp is the d_sp (the default numerics), reference a tenth
    r.dsp.d_sp_numerics_safe = r.dsp.d_sp;
    r.dsp.d_sp_numerics_reference = 0.1 * r.dsp.d_sp;
  }
  runs[0].dsp.collapsed_share = 0.2;
  runs[1].dsp.collapsed_share = 0.4;
  runs[2].dsp.collapsed_share = 0.05;
  const EvaluationSummary s = summarise_runs(runs);
  const EvaluateOptions o;
  const std::string md = evaluation_markdown(runs, s, o);
  CHECK(md.find("| method | runs | seeds | DSR | held-out accuracy | d_sp | normalised d_sp | mean node distance | "
                "scale-free d_sp | d_sp safe | d_sp reference | collapsed pairs |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|\n") != std::string::npos);
  CHECK(md.find("| spd | 2 | 1, 2 | 0.800 ± 0.100 | 0.900 ± 0.100 | 5 ± 1 | 1.000 ± 0.200 | 2 ± 0.5 | 0.5 ± 0.25 | "
                "5 ± 1 | 0.5 ± 0.1 | 30.0 ± 10.0 % |\n") != std::string::npos);
  CHECK(md.find("| wurl | 1 | 3 | 0.500 ± 0.000 | n/a | 2.5 ± 0 | 0.500 ± 0.000 | 1 ± 0 | 0.25 ± 0 | 2.5 ± 0 | "
                "0.25 ± 0 | 5.0 ± 0.0 % |\n") != std::string::npos);
  CHECK(md.find("| 4 | 4 | 0.4 | 20.0 % |\n") != std::string::npos);  // the run row's d_sp, safe, reference, collapsed
  CHECK(md.find("safe numerics, per_problem stopping") != std::string::npos);
  CHECK(md.find("runs/a\\|b") != std::string::npos);  // a '|' in a path does not split the cell
  CHECK(md.find("held-out") != std::string::npos);
  CHECK(md.find("80 % of each skill's episodes") != std::string::npos);  // the split is said
  CHECK(md.find("largest method mean, 5 (spd)") != std::string::npos);
  CHECK(md.find("| label |") == std::string::npos);  // no labels given: no label column
  CHECK(occurrences(md, "\n### ") == 3);              // one per-skill table per run
  CHECK(occurrences(md, "\n| 0 | ") == 3);

  runs[0].label = "x";
  const std::string labelled = evaluation_markdown(runs, summarise_runs(runs), o);
  CHECK(labelled.find("| run | label | method |") != std::string::npos);
  CHECK(labelled.find("| spd (x) | 1 | 1 |") != std::string::npos);

  const nlohmann::json j = nlohmann::json::parse(evaluation_json(runs, summarise_runs(runs), o));
  REQUIRE(j["runs"].size() == 3);
  CHECK(j["runs"][0]["d_sp"] == 4.0);
  CHECK(j["runs"][2]["heldout_accuracy"].is_null());  // NaN
  CHECK(j["runs"][1]["per_skill"].size() == 2);
  CHECK(j["methods"].size() == 3);
  CHECK(j["methods"][1]["label"] == "");
  CHECK(j["methods"][1]["d_sp"]["mean"] == 6.0);
  CHECK(j["d_sp_reference"] == 6.0);
  CHECK(j["settings"]["d_sp"]["samples"] == 25);
  CHECK(j["settings"]["d_sp"]["gw"]["numerics"] == "safe");
  CHECK(j["settings"]["d_sp"]["gw"]["stopping"] == "per_problem");
  CHECK(j["runs"][0]["d_sp_numerics_reference"] == doctest::Approx(0.4));
  CHECK(j["runs"][1]["collapsed_share"] == 0.4);
  CHECK(j["methods"][0]["collapsed_share"]["mean"] == doctest::Approx(0.2));  // "spd (x)": runs[0] alone
  CHECK(j["methods"][1]["d_sp_numerics_safe"]["mean"] == 6.0);

  EvaluateOptions ro;
  ro.dsp.set.gw.numerics = gwot::BatchedNumerics::Reference;
  ro.dsp.set.gw.stopping = gwot::BatchedStopping::BatchWide;
  CHECK(evaluation_markdown(runs, s, ro).find("reference numerics, batch_wide stopping") != std::string::npos);
  const nlohmann::json rj = nlohmann::json::parse(evaluation_json(runs, s, ro));
  CHECK(rj["settings"]["d_sp"]["gw"]["numerics"] == "reference");
  CHECK(rj["settings"]["d_sp"]["gw"]["stopping"] == "batch_wide");
  CHECK(j["settings"]["dsr"]["heldout_split"] == "by episode, per skill");
}

TEST_CASE("url: evaluate a run directory of randomly initialised agents end to end") {
  TempDir tmp;
  const fs::path dir = tmp.path / "run";
  // Skill 2 has skill 0's parameters: with common start states it must play exactly the same.
  const spd::cli::AppConfig config = write_random_run(dir, 3, {-1, -1, 0});
  const spd::cli::TrainedRun run = spd::cli::load_trained_run(dir);
  CHECK(run.algorithm == "diayn");
  CHECK(run.config.run.seed == 5);
  REQUIRE(run.policies.agents.size() == 3);

  const EvaluationData d = collect_greedy_samples(run.policies, config.mpe, 4, 11, 2);
  CHECK(problem_of(d) == "");
  CHECK(d.nodes == 4);
  REQUIRE(d.skills.size() == 3);
  CHECK(d.skills[0].steps() == 4 * config.mpe.episode_limit);
  CHECK(d.skills[0].episodes() == 4);
  CHECK(d.skills[2].positions == d.skills[0].positions);
  CHECK(d.skills[1].positions != d.skills[0].positions);
  // The first state of every episode is a reset state: agents uniform in [-1, 1]^2.
  for (int e = 0; e < 4; ++e)
    for (int c = 0; c < 8; ++c) {
      const float v = d.skills[1].positions[static_cast<std::size_t>(d.skills[1].episode_begin[e] * 8 + c)];
      CHECK(std::abs(v) <= 1.0f);
    }
  CHECK(collect_greedy_samples(run.policies, config.mpe, 4, 11, 1).skills[1].positions == d.skills[1].positions);

  EvaluateOptions o;
  o.episodes = 4;
  o.dsr.steps = 40;
  o.dsr.hidden = 32;
  o.dsp.repeats = 3;
  o.dsp.samples = 10;
  const RunEvaluation r = evaluate_skills(run.policies, config.mpe, o, 11);
  CHECK(r.samples == 3 * 4 * config.mpe.episode_limit);
  CHECK(r.dsr.dsr > 0.0);
  CHECK(r.dsr.dsr <= 1.0);
  CHECK(r.dsp.d_sp >= 0.0);
  CHECK(std::isfinite(r.dsp.d_sp));
  CHECK(r.dsp.per_skill_mean.size() == 3);
  const RunEvaluation again = evaluate_skills(run.policies, config.mpe, o, 11);
  CHECK(again.dsr.dsr == r.dsr.dsr);
  CHECK(again.dsp.d_sp == r.dsp.d_sp);
  // Identical skills 0 and 2 are each other's nearest skill. Drawn whole (every step of every
  // episode), their graph sets are equal, so the optimal matching pairs each graph with itself:
  // their d_sp is GW's value on identical graphs (about 0), far below skill 1's.
  DspOptions whole = o.dsp;
  whole.samples = d.skills[0].steps();
  whole.repeats = 1;
  const DspResult w = synergy_pattern_discrepancy(d, whole);
  REQUIRE(w.per_skill_mean.size() == 3);
  CHECK(w.per_skill_mean[0] == w.per_skill_mean[2]);
  CHECK(w.per_skill_mean[0] < 1e-3 * w.per_skill_mean[1]);
  CHECK(w.per_skill_mean[1] > 0.0);

  // A model that does not fit the configuration is named.
  spd::marl::QmixConfig wider = config.qmix;
  wider.rnn_hidden_dim = 32;
  try {
    load_skill_policies(dir, config.mpe, wider, 3);
    FAIL("a model of the wrong width loaded");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("skill 0: '" + model_files::skill(dir, 0).string() + "'") == 0);
  }
  fs::remove(model_files::skill(dir, 1));
  CHECK_THROWS_WITH_AS(load_skill_policies(dir, config.mpe, config.qmix, 3),
                       ("skill 1: cannot open '" + model_files::skill(dir, 1).string() + "'").c_str(),
                       std::runtime_error);
}

TEST_CASE("url: spd_app evaluate writes the reports and refuses bad runs") {
  TempDir tmp;
  write_random_run(tmp.path / "a", 2);
  write_random_run(tmp.path / "b", 2);
  const fs::path md = tmp.path / "out" / "table.md", json = tmp.path / "out" / "table.json";
  const std::string quick = " --episodes 2 --dsr-steps 20 --dsp-repeats 2 --dsp-samples 5 --threads 1";
  std::string err;
  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + " x:" + (tmp.path / "b").string() + quick + " --out " +
                    md.string() + " --json " + json.string(),
                &err) == 0);
  const std::string text = slurp(md);
  CHECK(text.find("| diayn | 1 | 5 |") != std::string::npos);
  CHECK(text.find("| diayn (x) | 1 | 5 |") != std::string::npos);
  CHECK(nlohmann::json::parse(slurp(json))["runs"].size() == 2);
  CHECK(err.find("evaluate " + (tmp.path / "a").string() + " (diayn, 2 skills, seed 5)") != std::string::npos);
  const nlohmann::json safe = nlohmann::json::parse(slurp(json));
  CHECK(safe["settings"]["d_sp"]["gw"]["numerics"] == "safe");

  // --gw-numerics and --gw-stopping reach the solver: the headline d_sp is the reference column.
  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + quick + " --gw-numerics reference --force --json " +
                    json.string(),
                &err) == 0);
  const nlohmann::json ref = nlohmann::json::parse(slurp(json));
  CHECK(ref["settings"]["d_sp"]["gw"]["numerics"] == "reference");
  CHECK(ref["runs"][0]["d_sp"] == ref["runs"][0]["d_sp_numerics_reference"]);
  CHECK(safe["runs"][0]["d_sp"] == safe["runs"][0]["d_sp_numerics_safe"]);
  CHECK(ref["runs"][0]["d_sp_numerics_safe"] == safe["runs"][0]["d_sp_numerics_safe"]);  // same draws
  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + quick + " --gw-stopping batch_wide --force --json " +
                    json.string(),
                &err) == 0);
  const nlohmann::json wide = nlohmann::json::parse(slurp(json));
  CHECK(wide["settings"]["d_sp"]["gw"]["stopping"] == "batch_wide");
  CHECK(wide["runs"][0]["d_sp"] != safe["runs"][0]["d_sp"]);  // the batch's slowest problem decides
  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + " --gw-numerics exact", &err) == 2);
  CHECK(err.find("--gw-numerics") != std::string::npos);

  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + quick + " --out " + md.string(), &err) == 2);
  CHECK(err.find("exists; use --force") != std::string::npos);
  CHECK(run_exe("evaluate " + (tmp.path / "none").string(), &err) == 2);
  CHECK(err.find("no such directory") != std::string::npos);
  fs::create_directories(tmp.path / "plain");
  std::ofstream(tmp.path / "plain" / "config.toml") << spd::cli::dump_toml(spd::cli::AppConfig{});
  CHECK(run_exe("evaluate " + (tmp.path / "plain").string(), &err) == 2);
  CHECK(err.find("no models/ directory") != std::string::npos);
  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + " --episodes 1 --dsp-samples 60", &err) == 2);
  CHECK(err.find("--dsp-samples 60 exceeds the 50 steps per skill") != std::string::npos);
  CHECK(run_exe("evaluate " + (tmp.path / "a").string() + " --seed -3", &err) == 2);
  CHECK(err.find("--seed: run.seed: must be >= 0") != std::string::npos);
}

TEST_CASE("url: RUN arguments may carry a label") {
  TempDir tmp;
  CHECK(spd::cli::parse_run_argument("runs/a").label.empty());
  const auto labelled = spd::cli::parse_run_argument("ablation:runs/a");
  CHECK(labelled.label == "ablation");
  CHECK(labelled.dir == fs::path("runs/a"));
  // An existing path is a path, colon or not.
  fs::create_directories(tmp.path / "x:y");
  const auto existing = spd::cli::parse_run_argument((tmp.path / "x:y").string());
  CHECK(existing.label.empty());
  CHECK(existing.dir == tmp.path / "x:y");
}

TEST_CASE("url: a pretraining run's models are evaluated and rendered by spd_app") {
  TempDir tmp;
  const fs::path dir = tmp.path / "pre";
  const std::string tiny =
      " run.t_max=400 url.t_start=100 qmix.rnn_hidden_dim=8 qmix.batch_size=2 qmix.buffer_size=10"
      " run.test_interval=1000 run.test_nepisode=1 run.checkpoint_interval=1000 run.threads=1 run.seed=8";
  REQUIRE(run_exe("pretrain --algo diayn --skills 3 --run-dir " + dir.string() + tiny) == 0);
  const spd::cli::TrainedRun run = spd::cli::load_trained_run(dir);
  CHECK(run.policies.agents.size() == 3);
  const fs::path json = tmp.path / "e.json";
  REQUIRE(run_exe("evaluate " + dir.string() +
                  " --episodes 3 --dsr-steps 20 --dsp-repeats 2 --dsp-samples 5 --threads 1 --json " + json.string()) == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  CHECK(j["runs"][0]["algorithm"] == "diayn");
  CHECK(j["runs"][0]["seed"] == 8);
  CHECK(j["runs"][0]["samples"] == 3 * 3 * 50);
  CHECK(j["runs"][0]["per_skill"].size() == 3);
  CHECK(run_exe("render " + dir.string() + " --grid --episodes 1 --out " + (tmp.path / "g.svg").string()) == 0);
  CHECK(occurrences(slurp(tmp.path / "g.svg"), "<g class=\"panel\"") == 3);
}
