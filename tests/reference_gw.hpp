#pragma once
// The SPD reference code's proximal / entropic GW, written plainly (one loop per formula, no
// SIMD, no shift): batch-wide stopping (the whole batch iterates until every problem meets the
// tolerance, converged ones keep being updated), plain exp and +1e-10 in both Sinkhorn
// divisions and both relative-change tests. docs/batched-gw.md states the algorithm. Shared by
// the library tests (tests/test_batched.cpp) and the app's reward tests
// (tests/app/test_url_spd_reward.cpp) as their yardstick.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "gwot/batched.hpp"

namespace gwot_test {

using gwot::BatchedGWOptions;
using gwot::Index;

struct RefProblem {
  const double* Cs;
  const double* Ct;
};

// The SPD reference algorithm written plainly, batch-wide stopping, +1e-10 guards.
inline std::vector<double> reference_batch(const std::vector<RefProblem>& P, Index n, Index m, const BatchedGWOptions& o) {
  const std::size_t N = P.size();
  const double p = 1.0 / n, q = 1.0 / m;
  std::vector<std::vector<double>> T(N, std::vector<double>(std::size_t(n * m), p * q)), K = T, L = T;
  std::vector<std::vector<double>> a(N, std::vector<double>(std::size_t(n))), b(N, std::vector<double>(std::size_t(m)));
  auto cost = [&](std::size_t k) {
    const double* Cs = P[k].Cs;
    const double* Ct = P[k].Ct;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j) {
        double cs = 0, ct = 0, x = 0;
        for (Index i2 = 0; i2 < n; ++i2) cs += Cs[i * n + i2] * Cs[i * n + i2] * p;
        for (Index j2 = 0; j2 < m; ++j2) ct += Ct[j * m + j2] * Ct[j * m + j2] * q;
        for (Index i2 = 0; i2 < n; ++i2)
          for (Index j2 = 0; j2 < m; ++j2) x += Cs[i * n + i2] * T[k][std::size_t(i2 * m + j2)] * Ct[j2 * m + j];
        L[k][std::size_t(i * m + j)] = cs + ct - 2 * x;
      }
  };
  for (int it = 0; it < o.outer_iter; ++it) {
    for (std::size_t k = 0; k < N; ++k) {
      cost(k);
      for (Index e = 0; e < n * m; ++e) {
        const double base = std::exp(-L[k][std::size_t(e)] / o.beta);
        K[k][std::size_t(e)] = o.solver == gwot::BatchedSolver::Proximal ? base * T[k][std::size_t(e)] : base;
      }
      std::fill(a[k].begin(), a[k].end(), p);
    }
    for (int s = 0; s < o.inner_iter; ++s) {
      double worst = 0;
      for (std::size_t k = 0; k < N; ++k) {
        for (Index j = 0; j < m; ++j) {
          double t = 0;
          for (Index i = 0; i < n; ++i) t += K[k][std::size_t(i * m + j)] * a[k][std::size_t(i)];
          b[k][std::size_t(j)] = q / (t + 1e-10);
        }
        double num = 0, den = 0;
        for (Index i = 0; i < n; ++i) {
          double t = 0;
          for (Index j = 0; j < m; ++j) t += K[k][std::size_t(i * m + j)] * b[k][std::size_t(j)];
          const double an = p / (t + 1e-10);
          num += std::abs(an - a[k][std::size_t(i)]);
          den += std::abs(a[k][std::size_t(i)]);
          a[k][std::size_t(i)] = an;
        }
        worst = std::max(worst, num / (den + 1e-10));
      }
      if (worst <= o.inner_tol) break;
    }
    double worst = 0;
    for (std::size_t k = 0; k < N; ++k) {
      double num = 0, den = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j < m; ++j) {
          const double t = a[k][std::size_t(i)] * K[k][std::size_t(i * m + j)] * b[k][std::size_t(j)];
          num += std::abs(t - T[k][std::size_t(i * m + j)]);
          den += std::abs(T[k][std::size_t(i * m + j)]);
          T[k][std::size_t(i * m + j)] = t;
        }
      worst = std::max(worst, num / (den + 1e-10));
    }
    if (worst <= o.outer_tol) break;
  }
  std::vector<double> v(N);
  for (std::size_t k = 0; k < N; ++k) {
    cost(k);
    double s = 0;
    for (Index e = 0; e < n * m; ++e) s += L[k][std::size_t(e)] * T[k][std::size_t(e)];
    v[k] = s;
  }
  return v;
}

}  // namespace gwot_test
