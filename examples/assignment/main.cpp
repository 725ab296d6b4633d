// Optimal assignment of workers to jobs with gwot::linear_sum_assignment (scipy conventions).
#include <gwot/gwot.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double inf = INFINITY;  // +inf: this worker cannot do this job
  gwot::Matrix<double> cost(4, 5);
  cost << 9, 2, 7, 8, inf,
          6, 4, 3, 7, 5,
          5, 8, 1, 8, 7,
          7, 6, 9, 4, inf;
  const auto r = gwot::linear_sum_assignment(cost);
  std::printf("%s\n", r.message.c_str());
  for (const auto& [row, col] : r.pairs())
    std::printf("worker %lld -> job %lld (cost %g)\n", static_cast<long long>(row),
                static_cast<long long>(col), cost(row, col));
  std::printf("total cost %g\n", r.cost);

  // Maximising a profit instead: -inf marks the forbidden pairs.
  gwot::Matrix<double> profit = -cost;
  const auto best = gwot::linear_sum_assignment(profit, {.maximize = true});
  std::printf("maximising the profit -cost: total %g (== -%g)\n", best.cost, r.cost);
  return r.optimal() && best.optimal() ? 0 : 1;
}
