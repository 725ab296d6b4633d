#include "url/sliced_transport.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "url/sampling.hpp"

namespace spd::url {

namespace {

// Ranks by projection; ties (measure zero for real data) go by index so the result does not
// depend on the sort implementation.
std::vector<int> order_by_projection(std::span<const float> pts, int count, int dim, const double* v,
                                     std::vector<double>& proj) {
  proj.assign(static_cast<std::size_t>(count), 0.0);
  for (int i = 0; i < count; ++i) {
    double s = 0.0;
    for (int d = 0; d < dim; ++d) s += double(pts[static_cast<std::size_t>(i * dim + d)]) * v[d];
    proj[static_cast<std::size_t>(i)] = s;
  }
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double pa = proj[static_cast<std::size_t>(a)], pb = proj[static_cast<std::size_t>(b)];
    return pa < pb || (pa == pb && a < b);
  });
  return order;
}

double distance(const float* a, const float* b, int dim) {
  double s = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double x = double(a[d]) - double(b[d]);
    s += x * x;
  }
  return std::sqrt(s);
}

}  // namespace

void sliced_transport_costs(std::span<const float> source, int D, std::span<const float> target, int T_prime,
                            int dim, std::span<const double> directions, std::span<double> cost,
                            SlicedCostOrder order) {
  if (D < 1 || T_prime < 1 || dim < 1 || directions.empty() || directions.size() % static_cast<std::size_t>(dim) != 0 ||
      source.size() != static_cast<std::size_t>(D) * static_cast<std::size_t>(dim) ||
      target.size() != static_cast<std::size_t>(T_prime) * static_cast<std::size_t>(dim) ||
      cost.size() != static_cast<std::size_t>(D))
    throw std::invalid_argument("sliced_transport_costs: inconsistent sizes (D " + std::to_string(D) + ", T' " +
                                std::to_string(T_prime) + ", dim " + std::to_string(dim) + ")");
  const int M = static_cast<int>(directions.size() / static_cast<std::size_t>(dim));
  std::fill(cost.begin(), cost.end(), 0.0);
  std::vector<double> ps, pt, own(static_cast<std::size_t>(D));
  // Integer masses: source rank r spans [r T', (r+1) T'), target rank q spans [q D, (q+1) D)
  // of the D T' total, so the overlaps are exact.
  const long long mass_s = T_prime, mass_t = D;
  for (int m = 0; m < M; ++m) {
    const double* v = directions.data() + static_cast<std::size_t>(m) * static_cast<std::size_t>(dim);
    const auto os = order_by_projection(source, D, dim, v, ps);
    const auto ot = order_by_projection(target, T_prime, dim, v, pt);
    std::fill(own.begin(), own.end(), 0.0);
    int r = 0, q = 0;
    long long pos = 0;  // mass transported so far
    while (r < D && q < T_prime) {
      const long long end_s = (r + 1) * mass_s, end_t = (q + 1) * mass_t;
      const long long end = std::min(end_s, end_t);
      const int i = os[static_cast<std::size_t>(r)], j = ot[static_cast<std::size_t>(q)];
      const double w = double(end - pos) / double(mass_s);
      own[static_cast<std::size_t>(i)] +=
          w * distance(source.data() + static_cast<std::size_t>(i * dim), target.data() + static_cast<std::size_t>(j * dim), dim);
      pos = end;
      if (end == end_s) ++r;
      if (end == end_t) ++q;
    }
    for (std::size_t i = 0; i < static_cast<std::size_t>(D); ++i)
      cost[i] += order == SlicedCostOrder::Aligned
                     ? own[i]
                     : own[static_cast<std::size_t>(os[static_cast<std::size_t>(os[i])])];
  }
  for (auto& c : cost) c /= double(M);
}

std::vector<double> random_unit_directions(std::mt19937_64& rng, int M, int dim) {
  if (M < 1 || dim < 1) throw std::invalid_argument("random_unit_directions: M and dim must be >= 1");
  std::vector<double> v(static_cast<std::size_t>(M) * static_cast<std::size_t>(dim));
  for (int m = 0; m < M; ++m) {
    double* row = v.data() + static_cast<std::size_t>(m) * static_cast<std::size_t>(dim);
    double norm = 0.0;
    while (!(norm > 0.0)) {
      norm = 0.0;
      for (int d = 0; d < dim; ++d) {
        row[d] = standard_normal(rng);
        norm += row[d] * row[d];
      }
    }
    norm = std::sqrt(norm);
    for (int d = 0; d < dim; ++d) row[d] /= norm;
  }
  return v;
}

}  // namespace spd::url
