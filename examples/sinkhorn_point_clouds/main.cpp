// Entropic optimal transport between two small 2-D point clouds with gwot::sinkhorn.
#include <gwot/gwot.hpp>

#include <cstdio>
#include <random>

int main() {
  const int n = 8, m = 6;
  std::mt19937 rng(0);
  std::normal_distribution<double> N(0.0, 1.0);
  gwot::Matrix<double> x(n, 2), y(m, 2);
  for (int i = 0; i < n; ++i) x.row(i) << N(rng), N(rng);
  for (int j = 0; j < m; ++j) y.row(j) << N(rng) + 2.0, N(rng);

  gwot::Matrix<double> M(n, m);  // squared Euclidean cost
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) M(i, j) = (x.row(i) - y.row(j)).squaredNorm();
  const gwot::Vector<double> a = gwot::Vector<double>::Constant(n, 1.0 / n);
  const gwot::Vector<double> b = gwot::Vector<double>::Constant(m, 1.0 / m);

  const auto r = gwot::sinkhorn(a, b, M, /*reg=*/0.1);
  std::printf("%s\n", r.message.c_str());
  std::printf("transport cost <T, M> = %.6f, entropic objective = %.6f\n", r.transport_cost, r.objective);
  std::printf("plan (rows: source points, columns: target points):\n");
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) std::printf(" %.4f", r.plan(i, j));
    std::printf("\n");
  }
  return r.converged() ? 0 : 1;
}
