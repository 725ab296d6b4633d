// One QMIX update of spd_app's learner on a synthetic batch shaped like SPD's MPE workload,
// timed, with the float matrix-product peak of this machine measured in the same process.
// Prints one JSON line. Driven by qmix_update_torch.py, which runs the same update in PyTorch.
//   qmix_update_peer [--batch 128] [--steps 50] [--agents 4] [--obs 12] [--state 48]
//                    [--actions 5] [--hidden 256] [--reps 5] [--threads 0]
#include <Eigen/Core>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "marl/qmix_learner.hpp"

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Best of a few 2048^3 float GEMMs: what Eigen reaches on this machine with these threads.
double gemm_peak_gflops() {
  const int n = 2048;
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  double best = 0.0;
  for (int rep = 0; rep < 4; ++rep) {
    const double t0 = now();
    c.noalias() = a * b;
    const double dt = now() - t0;
    best = std::max(best, 2.0 * n * n * double(n) / dt * 1e-9);
  }
  std::printf("%s", c(0, 0) == 12345.0f ? " " : "");  // keep the product alive
  return best;
}

// Matrix-product FLOPs of one update (online and target forward over T+1 steps, backward).
double update_gflop(int B, int T, int n, int in, int H, int A, int S, int E, int hyper) {
  const double R = double(T + 1) * B * n;
  const double fwd = 2.0 * R * (double(in) * H + 2.0 * H * 3 * H + double(H) * A);
  const double bwd = 2.0 * R * (double(in) * H + 4.0 * H * 3 * H + 2.0 * H * A);
  const double rows = double(T + 1) * B;
  const double mix_fwd = 2.0 * rows * (2.0 * S * hyper + hyper * double(n * E) + hyper * double(E) + 2.0 * S * E + E);
  return (2.0 * fwd + bwd + 3.0 * mix_fwd) * 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  int B = 128, T = 50, n = 4, O = 12, S = 48, A = 5, H = 256, reps = 5, threads = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (k == "--batch") B = v;
    else if (k == "--steps") T = v;
    else if (k == "--agents") n = v;
    else if (k == "--obs") O = v;
    else if (k == "--state") S = v;
    else if (k == "--actions") A = v;
    else if (k == "--hidden") H = v;
    else if (k == "--reps") reps = v;
    else if (k == "--threads") threads = v;
    else { std::fprintf(stderr, "qmix_update_peer: unknown option %s\n", k.c_str()); return 2; }
  }
  if (threads > 0) omp_set_num_threads(threads);
  spd::envs::EnvSpec spec{n, A, O, S, T};
  spd::marl::QmixConfig cfg;
  cfg.rnn_hidden_dim = H;
  cfg.batch_size = B;
  cfg.buffer_size = std::max(B, 5000);
  spd::marl::QmixLearner learner(spec, cfg, 1);

  // A full batch: every episode T steps long, terminal at the end, random content.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> act(0, A - 1);
  std::vector<spd::marl::Episode> eps(static_cast<std::size_t>(B), spd::marl::Episode(spec));
  std::vector<const spd::marl::Episode*> ptr;
  for (auto& e : eps) {
    e.length = T;
    for (auto& x : e.obs) x = u(rng);
    for (auto& x : e.state) x = u(rng);
    for (auto& x : e.avail) x = 1;
    for (auto& x : e.actions) x = act(rng);
    for (auto& x : e.reward) x = u(rng) > 0.8f ? 10.0f : 0.0f;
    e.terminated[std::size_t(T - 1)] = 1;
    ptr.push_back(&e);
  }
  spd::marl::Batch batch;
  spd::marl::gather_batch(ptr, batch);

  learner.train(batch, 1);  // warm-up: allocates the workspaces
  std::vector<double> times;
  double loss = 0.0;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now();
    loss = learner.train(batch, 2 + r).loss;
    times.push_back(now() - t0);
  }
  const double peak = gemm_peak_gflops();
  const double gflop = update_gflop(B, T, n, O + A + n, H, A, S, cfg.mixing_embed_dim, cfg.hypernet_embed);
  const double t = median(times);
  std::printf("{\"impl\": \"spd_app\", \"threads\": %d, \"update_s\": %.6f, \"update_gflop\": %.3f, "
              "\"update_gflops\": %.2f, \"gemm_peak_gflops\": %.2f, \"fraction_of_peak\": %.3f, \"loss\": %.6g}\n",
              omp_get_max_threads(), t, gflop, gflop / t, peak, gflop / t / peak, loss);
  return 0;
}
