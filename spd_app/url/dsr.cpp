#include "url/dsr.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nn/optim.hpp"
#include "url/discriminator.hpp"
#include "url/sampling.hpp"

namespace spd::url {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t usize(long long v) { return static_cast<std::size_t>(v); }

// splitmix64: independent streams for the evaluation's parts from one seed, so that changing
// one part's settings (say the DSR steps) leaves the others' draws as they were.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

std::string DsrOptions::first_problem() const {
  if (steps < 1) return "DSR steps must be >= 1 (got " + std::to_string(steps) + ")";
  if (batch < 1) return "DSR batch must be >= 1 (got " + std::to_string(batch) + ")";
  if (hidden < 1) return "DSR hidden width must be >= 1 (got " + std::to_string(hidden) + ")";
  if (!(lr > 0.0) || !std::isfinite(lr)) return "DSR learning rate must be > 0";
  if (!(heldout_fraction > 0.0 && heldout_fraction < 1.0)) return "DSR held-out fraction must be in (0, 1)";
  return {};
}

namespace {

// Samples as the discriminator sees them: features (node positions) and skill labels.
struct LabelledSamples {
  int dim = 0;
  std::vector<float> features;  // n x dim
  std::vector<int> labels;
  int size() const { return static_cast<int>(labels.size()); }
};

// The samples of the selected episodes of each skill (all of them when keep is empty).
LabelledSamples gather(const EvaluationData& data, const std::vector<std::vector<bool>>& keep) {
  LabelledSamples out;
  out.dim = 2 * data.nodes;
  const std::size_t dim = usize(out.dim);
  for (std::size_t z = 0; z < data.skills.size(); ++z) {
    const SkillSamples& s = data.skills[z];
    for (int e = 0; e < s.episodes(); ++e) {
      if (!keep.empty() && !keep[z][usize(e)]) continue;
      const auto b = usize(s.episode_begin[usize(e)]), end = usize(s.episode_begin[usize(e) + 1]);
      out.features.insert(out.features.end(), s.positions.begin() + static_cast<std::ptrdiff_t>(b * dim),
                          s.positions.begin() + static_cast<std::ptrdiff_t>(end * dim));
      out.labels.insert(out.labels.end(), end - b, static_cast<int>(z));
    }
  }
  return out;
}

Eigen::Map<const nn::Matrix> feature_matrix(const LabelledSamples& s) {
  return Eigen::Map<const nn::Matrix>(s.features.data(), s.size(), s.dim);
}

// A fresh discriminator fit as the reference's disc_score: `steps` Adam updates, each on a batch
// drawn uniformly without replacement from the whole training set.
std::unique_ptr<Discriminator> fit_discriminator(const LabelledSamples& train, int skills, const DsrOptions& o,
                                                 std::mt19937_64& rng) {
  auto disc = std::make_unique<Discriminator>(train.dim, skills, o.hidden, o.lr, rng);
  disc->fit(feature_matrix(train), train.labels, o.steps, o.batch, rng);
  return disc;
}

struct Scores {
  std::vector<double> log_q;  // log q(true label | s) per sample
  std::vector<char> correct;  // argmax == true label
};

Scores score(const Discriminator& disc, const LabelledSamples& samples, int skills) {
  Scores s;
  nn::Matrix logp;
  disc.log_probs(feature_matrix(samples), logp);
  s.log_q.resize(usize(samples.size()));
  s.correct.resize(usize(samples.size()));
  for (int i = 0; i < samples.size(); ++i) {
    const int label = samples.labels[usize(i)];
    int best = 0;
    for (int k = 1; k < skills; ++k)
      if (logp(i, k) > logp(i, best)) best = k;  // ties to the lowest index, as torch.argmax
    s.log_q[usize(i)] = double(logp(i, label));
    s.correct[usize(i)] = best == label;
  }
  return s;
}

double geometric_mean_probability(const std::vector<double>& log_q) {
  if (log_q.empty()) return kNaN;
  double sum = 0.0;
  for (const double v : log_q) sum += v;
  return std::exp(sum / double(log_q.size()));
}

double fraction_correct(const std::vector<char>& correct) {
  if (correct.empty()) return kNaN;
  std::size_t n = 0;
  for (const char c : correct) n += c ? 1 : 0;
  return double(n) / double(correct.size());
}

}  // namespace

DsrResult discriminator_success_rate(const EvaluationData& data, const DsrOptions& options) {
  if (std::string m; !data.is_valid(&m)) throw std::invalid_argument("discriminator_success_rate: " + m);
  if (std::string m; !options.is_valid(&m)) throw std::invalid_argument("discriminator_success_rate: " + m);
  const int Z = static_cast<int>(data.skills.size());
  DsrResult r;
  std::mt19937_64 rng(options.seed);

  const LabelledSamples all = gather(data, {});
  r.samples = all.size();
  {
    const auto disc = fit_discriminator(all, Z, options, rng);
    const Scores s = score(*disc, all, Z);
    r.dsr = geometric_mean_probability(s.log_q);
    r.fit_accuracy = fraction_correct(s.correct);
    std::vector<std::vector<double>> per(usize(Z));
    for (int i = 0; i < all.size(); ++i) per[usize(all.labels[usize(i)])].push_back(s.log_q[usize(i)]);
    for (const auto& v : per) r.per_skill_dsr.push_back(geometric_mean_probability(v));
  }

  // Held out by whole episodes, per skill: the steps of one episode are strongly correlated, so
  // a split by steps would score the discriminator on near-copies of its training data.
  bool splittable = true;
  for (const SkillSamples& s : data.skills) splittable = splittable && s.episodes() >= 2;
  r.per_skill_heldout_accuracy.assign(usize(Z), kNaN);
  if (!splittable) {
    r.heldout_accuracy = r.heldout_dsr = kNaN;
    return r;
  }
  std::mt19937_64 split_rng(derive_seed(options.seed, 1));
  std::vector<std::vector<bool>> train_keep(usize(Z)), test_keep(usize(Z));
  for (int z = 0; z < Z; ++z) {
    const int E = data.skills[usize(z)].episodes();
    const int held = std::clamp(static_cast<int>(std::lround(options.heldout_fraction * E)), 1, E - 1);
    train_keep[usize(z)].assign(usize(E), true);
    test_keep[usize(z)].assign(usize(E), false);
    for (const int e : sample_without_replacement(split_rng, E, held)) {
      train_keep[usize(z)][usize(e)] = false;
      test_keep[usize(z)][usize(e)] = true;
    }
  }
  const LabelledSamples train = gather(data, train_keep), test = gather(data, test_keep);
  r.heldout_samples = test.size();
  const auto disc = fit_discriminator(train, Z, options, rng);
  const Scores s = score(*disc, test, Z);
  r.heldout_accuracy = fraction_correct(s.correct);
  r.heldout_dsr = geometric_mean_probability(s.log_q);
  std::vector<std::vector<char>> per(usize(Z));
  for (int i = 0; i < test.size(); ++i) per[usize(test.labels[usize(i)])].push_back(s.correct[usize(i)]);
  for (int z = 0; z < Z; ++z) r.per_skill_heldout_accuracy[usize(z)] = fraction_correct(per[usize(z)]);
  return r;
}

}  // namespace spd::url
