// The matching scores of gwot/matching_metrics.hpp: node correctness (plain and twin-aware),
// structural-twin classes, edge correctness.
#include "gwot/matching_metrics.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "graph_neighbours.hpp"
#include "validate.hpp"

namespace gwot {

double node_correctness(const std::vector<Index>& correspondence, const std::vector<Index>& truth) {
  if (truth.empty()) detail::throw_invalid_arg("node_correctness", "truth", "is empty");
  detail::require_size("node_correctness", "correspondence", Index(correspondence.size()),
                       Index(truth.size()), "the size of truth");
  Index ok = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) ok += correspondence[i] == truth[i] ? 1 : 0;
  return double(ok) / double(truth.size());
}

std::vector<Index> structural_twin_classes(const SparseMatrix<double>& A) {
  const std::vector<std::vector<Index>> nb = detail::neighbours(A, "structural_twin_classes");
  const std::size_t n = nb.size();
  // Union-find over "same open neighbourhood" and "same closed neighbourhood": the first node
  // seen with a neighbourhood is its representative.
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  const auto root = [&parent](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::map<std::vector<Index>, std::size_t> open_first, closed_first;
  std::vector<Index> closed;
  for (std::size_t a = 0; a < n; ++a) {
    const auto [o, new_open] = open_first.emplace(nb[a], a);
    if (!new_open) parent[root(a)] = root(o->second);
    closed = nb[a];
    closed.insert(std::lower_bound(closed.begin(), closed.end(), Index(a)), Index(a));
    const auto [c, new_closed] = closed_first.emplace(std::move(closed), a);
    if (!new_closed) parent[root(a)] = root(c->second);
  }
  std::vector<Index> label(n, -1), out(n);
  Index next = 0;
  for (std::size_t a = 0; a < n; ++a) {
    Index& l = label[root(a)];
    if (l < 0) l = next++;
    out[a] = l;
  }
  return out;
}

Index count_classes(const std::vector<Index>& classes) {
  return classes.empty() ? 0 : *std::max_element(classes.begin(), classes.end()) + 1;
}

double twin_aware_node_correctness(const std::vector<Index>& correspondence, const std::vector<Index>& truth,
                                   const std::vector<Index>& twin_class) {
  constexpr const char* fn = "twin_aware_node_correctness";
  if (truth.empty()) detail::throw_invalid_arg(fn, "truth", "is empty");
  detail::require_size(fn, "correspondence", Index(correspondence.size()), Index(truth.size()), "the size of truth");
  detail::require_size(fn, "twin_class", Index(twin_class.size()), Index(truth.size()), "the size of truth");
  // The node of G1 whose true match each node of G2 is.
  const Index m = std::max<Index>(*std::max_element(truth.begin(), truth.end()), 0) + 1;
  std::vector<Index> source_of(std::size_t(m), -1);
  for (std::size_t j = 0; j < truth.size(); ++j) {
    if (truth[j] < 0) continue;
    Index& s = source_of[std::size_t(truth[j])];
    if (s >= 0)
      detail::throw_invalid_arg(fn, "truth", "maps nodes " + std::to_string(s) + " and " + std::to_string(j) +
                                                 " both to " + std::to_string(truth[j]));
    s = Index(j);
  }
  Index ok = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Index c = correspondence[i];
    if (c < 0 || c >= m) continue;
    const Index j = source_of[std::size_t(c)];
    ok += j >= 0 && twin_class[std::size_t(j)] == twin_class[i] ? 1 : 0;
  }
  return double(ok) / double(truth.size());
}

double edge_correctness(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                        const std::vector<Index>& correspondence) {
  constexpr const char* fn = "edge_correctness";
  const std::vector<std::vector<Index>> nb1 = detail::neighbours(C1, fn), nb2 = detail::neighbours(C2, fn);
  detail::require_size(fn, "correspondence", Index(correspondence.size()), Index(nb1.size()), "the number of nodes of C1");
  const Index m = Index(nb2.size());
  for (std::size_t i = 0; i < correspondence.size(); ++i)
    if (correspondence[i] >= m)
      detail::throw_invalid_arg(fn, "correspondence", "maps node " + std::to_string(i) + " to " +
                                                          std::to_string(correspondence[i]) + ", beyond C2's " +
                                                          std::to_string(m) + " nodes");
  Index edges = 0, kept = 0;
  for (std::size_t i = 0; i < nb1.size(); ++i)
    for (const Index j : nb1[i]) {
      if (j <= Index(i)) continue;
      ++edges;
      const Index a = correspondence[i], b = correspondence[std::size_t(j)];
      if (a < 0 || b < 0) continue;
      const std::vector<Index>& na = nb2[std::size_t(a)];
      kept += std::binary_search(na.begin(), na.end(), b) ? 1 : 0;
    }
  if (edges == 0) detail::throw_invalid_arg(fn, "C1", "has no edges");
  return double(kept) / double(edges);
}

}  // namespace gwot
