// Graph-set discrepancy and the d_sp metric (see gwot/graph_set.hpp).
#include "gwot/graph_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>

#include "gwot/assignment.hpp"
#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool GraphSetOptions::is_valid(std::string* why) const {
  return detail::option_nested(why, "gw", gw) &&
         (!matching_gw || detail::option_nested(why, "matching_gw", *matching_gw));
}

void GraphSetOptions::validate() const { detail::validate_options("GraphSetOptions", *this); }

bool DspMetricOptions::is_valid(std::string* why) const {
  return detail::option_at_least(why, "subset", subset, 0, "0 = automatic") &&
         detail::option_at_least(why, "repeats", repeats, 1) &&
         detail::option_nested(why, "set", set) &&
         (!compare_gw || detail::option_nested(why, "compare_gw", *compare_gw)) &&
         detail::option_finite_nonnegative(why, "collapse_threshold", collapse_threshold);
}

void DspMetricOptions::validate() const { detail::validate_options("DspMetricOptions", *this); }

namespace {

template <class S>
Matrix<S> pairwise(const GraphBatch<S>& cur, const GraphBatch<S>& all, const BatchedGWOptions& o, GraphSetValue value,
                   GraphSetResult<S>& res) {
  const auto r = batched_gw_all_pairs(cur, all, o);
  res.problems += r.values.size();
  res.flops += r.flops;
  Matrix<S> D = Eigen::Map<const Matrix<S>>(r.values.data(), cur.count, all.count);
  if (value == GraphSetValue::Root) D = D.cwiseMax(S(0)).cwiseSqrt();
  return D;
}

// Optimal (or identity) matching of the T rows into the B columns; returns rho.
template <class S>
Indices match(const Matrix<S>& D, bool optimal) {
  const Index T = D.rows();
  Indices rho(T);
  if (!optimal) {
    for (Index t = 0; t < T; ++t) rho[t] = t;
    return rho;
  }
  const auto a = linear_sum_assignment(MatrixCRef<S>(D));
  if (!a.optimal()) detail::throw_invalid("graph_set_discrepancy", "internal error: assignment failed: " + a.message);
  for (Index t = 0; t < T; ++t) rho[t] = a.row_to_col[t];
  return rho;
}

template <class S>
double matched(const Matrix<S>& D, const Indices& rho) {
  double s = 0;
  for (Index t = 0; t < D.rows(); ++t) s += double(D(t, rho[t]));
  return s;
}

template <class S>
GraphSetResult<S> discrepancy(const GraphBatch<S>& cur, const std::vector<GraphBatch<S>>& others, const GraphSetOptions& o) {
  const char* fn = "graph_set_discrepancy";
  o.validate();
  if (cur.count < 1) detail::throw_invalid_arg(fn, "current", "has no graphs");
  if (others.empty()) detail::throw_invalid_arg(fn, "others", "is empty (need at least one other set)");
  const Index T = cur.count, m = others[0].n;
  Index total = 0;
  for (std::size_t k = 0; k < others.size(); ++k) {
    if (others[k].n != m)
      detail::throw_invalid_arg(fn, "others", "set " + std::to_string(k) + " has graphs of " + std::to_string(others[k].n) +
                                                  " nodes but set 0 has " + std::to_string(m));
    if (others[k].count < T)
      detail::throw_invalid_arg(fn, "others", "set " + std::to_string(k) + " has " + std::to_string(others[k].count) +
                                                  " graphs, fewer than the " + std::to_string(T) +
                                                  " of 'current' (each graph needs a distinct match)");
    if (!others[k].data) detail::throw_invalid_arg(fn, "others", "set " + std::to_string(k) + " has no data");
    total += others[k].count;
  }
  // One batched call for all K sets: concatenate the targets.
  std::vector<S> buf(static_cast<std::size_t>(total * m * m));
  std::vector<Index> offset(others.size() + 1, 0);
  for (std::size_t k = 0; k < others.size(); ++k) {
    std::copy(others[k].data, others[k].data + others[k].count * m * m, buf.begin() + offset[k] * m * m);
    offset[k + 1] = offset[k] + others[k].count;
  }
  const GraphBatch<S> all{buf.data(), total, m};
  GraphSetResult<S> res;
  const Matrix<S> D = pairwise(cur, all, o.gw, o.value, res);
  Matrix<S> Dm;
  if (o.matching_gw) Dm = pairwise(cur, all, *o.matching_gw, o.value, res);
  const std::size_t K = others.size();
  res.matched_sum.resize(Index(K));
  double best_opt = INFINITY;
  for (std::size_t k = 0; k < K; ++k) {
    res.costs.push_back(D.middleCols(offset[k], others[k].count));
    const Matrix<S> Dk_match = o.matching_gw ? Matrix<S>(Dm.middleCols(offset[k], others[k].count)) : res.costs.back();
    res.matching.push_back(match(Dk_match, o.optimal_matching));
    res.matched_sum[Index(k)] = matched(res.costs.back(), res.matching.back());
    const Indices rho_opt = (o.optimal_matching && !o.matching_gw) ? res.matching.back() : match(res.costs.back(), true);
    best_opt = std::min(best_opt, matched(res.costs.back(), rho_opt));
  }
  res.matched_sum.minCoeff(&res.nearest);
  res.discrepancy = res.matched_sum[res.nearest];
  res.optimal_discrepancy = best_opt;
  res.per_graph.setZero(T);
  const auto& Dk = res.costs[std::size_t(res.nearest)];
  const auto& rho = res.matching[std::size_t(res.nearest)];
  if (o.sparse_return) res.per_graph[T - 1] = S(res.discrepancy);
  else
    for (Index t = 0; t < T; ++t) res.per_graph[t] = Dk(t, rho[t]);
  char msg[200];
  std::snprintf(msg, sizeof msg, "%s: T = %lld graphs against %zu sets, nearest set %lld, discrepancy %.6g (%lld GW problems)",
                fn, static_cast<long long>(T), K, static_cast<long long>(res.nearest), res.discrepancy,
                static_cast<long long>(res.problems));
  res.message = msg;
  return res;
}

template <class S>
DspMetricResult dsp(const std::vector<GraphBatch<S>>& sets, const DspMetricOptions& o) {
  const char* fn = "dsp_metric";
  o.validate();
  if (sets.size() < 2) detail::throw_invalid_arg(fn, "sets", "needs at least two sets of graphs");
  Index smallest = sets[0].count;
  for (const auto& s : sets) smallest = std::min(smallest, s.count);
  const Index sub = o.subset > 0 ? o.subset : std::max<Index>(1, smallest / 100);
  if (sub > smallest)
    detail::throw_invalid_arg(fn, "subset", std::to_string(sub) + " is larger than the smallest set (" +
                                                std::to_string(smallest) + " graphs)");
  std::mt19937_64 rng(o.seed);
  const std::size_t Z = sets.size();
  DspMetricResult res;
  res.subset = sub;
  res.per_set_mean.setZero(Index(Z));
  res.per_set_std.setZero(Index(Z));
  // Sampled graphs are copied into contiguous buffers (one per set) for the batched solver.
  auto sample = [&](const GraphBatch<S>& g, std::vector<S>& out) {
    std::vector<Index> idx(static_cast<std::size_t>(g.count));
    std::iota(idx.begin(), idx.end(), Index(0));
    const Index nn = g.n * g.n;
    out.resize(static_cast<std::size_t>(sub * nn));
    for (Index i = 0; i < sub; ++i) {
      std::uniform_int_distribution<Index> U(i, g.count - 1);
      std::swap(idx[std::size_t(i)], idx[std::size_t(U(rng))]);
      std::copy(g.graph(idx[std::size_t(i)]), g.graph(idx[std::size_t(i)]) + nn, out.begin() + i * nn);
    }
  };
  GraphSetOptions so = o.set;
  so.optimal_matching = true;
  so.matching_gw.reset();
  GraphSetOptions co = so;
  if (o.compare_gw) {
    co.gw = *o.compare_gw;
    res.compare_per_set_mean.setZero(Index(Z));
    res.compare_per_set_std.setZero(Index(Z));
  } else {
    res.compare_mean = std::numeric_limits<double>::quiet_NaN();
  }
  const double th = o.collapse_threshold;
  auto mean_std = [](const std::vector<double>& vals, double& mean, double& sd) {
    const Eigen::Map<const Eigen::VectorXd> v(vals.data(), Index(vals.size()));
    mean = v.mean();
    sd = std::sqrt((v.array() - v.mean()).square().mean());
  };
  std::vector<std::vector<S>> bufs(Z);
  for (std::size_t z = 0; z < Z; ++z) {
    std::vector<double> vals, compare_vals;
    for (int r = 0; r < o.repeats; ++r) {
      for (std::size_t k = 0; k < Z; ++k) sample(sets[k], bufs[k]);
      const GraphBatch<S> cur{bufs[z].data(), sub, sets[z].n};
      std::vector<GraphBatch<S>> others;
      for (std::size_t k = 0; k < Z; ++k)
        if (k != z) others.push_back({bufs[k].data(), sub, sets[k].n});
      const GraphSetResult<S> d = discrepancy(cur, others, so);
      vals.push_back(d.discrepancy);
      res.problems += d.problems;
      if (!o.compare_gw) continue;
      const GraphSetResult<S> c = discrepancy(cur, others, co);
      compare_vals.push_back(c.discrepancy);
      for (std::size_t k = 0; k < d.costs.size(); ++k) {
        const auto& a = d.costs[k];
        const auto& b = c.costs[k];
        res.collapsed += ((a.array() <= S(th)) && (b.array() > S(th))).count();
        res.compare_collapsed += ((b.array() <= S(th)) && (a.array() > S(th))).count();
      }
    }
    mean_std(vals, res.per_set_mean[Index(z)], res.per_set_std[Index(z)]);
    if (o.compare_gw) mean_std(compare_vals, res.compare_per_set_mean[Index(z)], res.compare_per_set_std[Index(z)]);
  }
  res.mean = res.per_set_mean.mean();
  if (o.compare_gw) res.compare_mean = res.compare_per_set_mean.mean();
  return res;
}

}  // namespace

GraphSetResult<double> graph_set_discrepancy(const GraphBatch<double>& c, const std::vector<GraphBatch<double>>& o,
                                             const GraphSetOptions& opt) {
  return discrepancy<double>(c, o, opt);
}
GraphSetResult<float> graph_set_discrepancy(const GraphBatch<float>& c, const std::vector<GraphBatch<float>>& o,
                                            const GraphSetOptions& opt) {
  return discrepancy<float>(c, o, opt);
}
DspMetricResult dsp_metric(const std::vector<GraphBatch<double>>& sets, const DspMetricOptions& o) { return dsp<double>(sets, o); }
DspMetricResult dsp_metric(const std::vector<GraphBatch<float>>& sets, const DspMetricOptions& o) { return dsp<float>(sets, o); }

}  // namespace gwot
