// Graph matching front end of gwot/graph_matching.hpp: GWL / S-GWL proximal GW on sparse adjacency
// matrices (through the sparse PPA solvers of gromov.hpp), then rounding of the plan.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gwot/assignment.hpp"
#include "gwot/graph_matching.hpp"
#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool GraphMatchingOptions::is_valid(std::string* why) const {
  auto bad = [why](std::string m) { return detail::invalid_option(why, std::move(m)); };
  if (!(beta > 0) || !std::isfinite(beta))
    return bad("beta must be finite and > 0, got " + std::to_string(beta));
  if (!std::isfinite(beta_start) || beta_start < 0)
    return bad("beta_start must be finite and >= 0 (0 = no annealing), got " + std::to_string(beta_start));
  if (beta_start > 0 && beta_start < beta)
    return bad("beta_start (" + std::to_string(beta_start) + ") must be 0 or >= beta (" +
               std::to_string(beta) + ")");
  if (annealing_stages < 1)
    return bad("annealing_stages must be >= 1, got " + std::to_string(annealing_stages));
  if (outer_iterations < 1)
    return bad("outer_iterations must be >= 1, got " + std::to_string(outer_iterations));
  if (beta_start > beta && annealing_stages > outer_iterations)
    return bad("annealing_stages (" + std::to_string(annealing_stages) +
               ") must not exceed outer_iterations (" + std::to_string(outer_iterations) + ")");
  if (inner_iterations < 1)
    return bad("inner_iterations must be >= 1, got " + std::to_string(inner_iterations));
  if (!(relative_tol >= 0) || !std::isfinite(relative_tol))
    return bad("relative_tol must be finite and >= 0, got " + std::to_string(relative_tol));
  if (!std::isfinite(degree_power))
    return bad("degree_power must be finite");
  if (!(degree_offset >= 0) || !std::isfinite(degree_offset))
    return bad("degree_offset must be finite and >= 0, got " + std::to_string(degree_offset));
  if (!(node_prior >= 0) || !std::isfinite(node_prior))
    return bad("node_prior must be finite and >= 0, got " + std::to_string(node_prior));
  if (!std::isfinite(prior_cost_weight))
    return bad("prior_cost_weight must be finite");
  if (prior_cost.size() > 0 && !prior_cost.allFinite())
    return bad("prior_cost has a non-finite entry");
  if (refinement_sweeps < 0)
    return bad("refinement_sweeps must be >= 0, got " + std::to_string(refinement_sweeps));
  if (num_threads < 0) return bad("num_threads must be >= 0, got " + std::to_string(num_threads));
  if (dense_max_nodes < 0) return bad("dense_max_nodes must be >= 0, got " + std::to_string(dense_max_nodes));
  std::string inner;
  if (!anchor_options.is_valid(&inner)) return bad("anchor_options: " + inner);
  return true;
}

void GraphMatchingOptions::validate() const { detail::validate_options("GraphMatchingOptions", *this); }

GraphMatchingOptions gwl_reference_options() {
  GraphMatchingOptions o;
  o.node_weights = NodeWeighting::Degree;
  o.degree_power = 1.0;
  o.degree_offset = 0.0;
  o.beta = 0.025;
  o.beta_start = 0.0;
  o.annealing_stages = 1;
  o.outer_iterations = 2000;
  o.inner_iterations = 2;
  o.relative_tol = 0.0;  // GWL: 1e-30, i.e. never met
  o.node_prior = 1e3;
  o.rounding = MatchingRounding::Greedy;
  return o;
}

namespace {
/// Each of the n_short nodes of the smaller side, in order, takes the unused node of the larger
/// side with the largest entry(short, long) / w_long (w_long empty: 1), as S-GWL's greedy
/// rounding does whichever graph is the smaller one.
template <class Entry>
std::vector<Index> greedy_pick(Index n_short, Index n_long, VectorCRef<double> w_long, Entry entry) {
  std::vector<char> used(std::size_t(n_long), 0);
  Vector<double> inv = Vector<double>::Ones(n_long);
  if (w_long.size()) {
    for (Index l = 0; l < n_long; ++l) inv(l) = w_long(l) > 0 ? 1.0 / w_long(l) : 0.0;
  }
  std::vector<Index> pick(std::size_t(n_short), -1);
  for (Index s = 0; s < n_short; ++s) {
    Index best = -1;
    double bv = -std::numeric_limits<double>::infinity();
    for (Index l = 0; l < n_long; ++l) {
      if (used[std::size_t(l)]) continue;
      const double v = entry(s, l) * inv(l);
      if (v > bv) {
        bv = v;
        best = l;
      }
    }
    used[std::size_t(best)] = 1;
    pick[std::size_t(s)] = best;
  }
  return pick;
}
}  // namespace

std::vector<Index> round_plan(MatrixCRef<double> plan, MatchingRounding rounding,
                              VectorCRef<double> p, VectorCRef<double> q) {
  constexpr const char* fn = "round_plan";
  const Index n1 = plan.rows(), n2 = plan.cols();
  detail::require_finite(fn, "plan", plan);
  if (p.size() != 0) detail::require_size(fn, "p", p.size(), n1, "the number of rows of plan");
  if (q.size() != 0) detail::require_size(fn, "q", q.size(), n2, "the number of columns of plan");
  std::vector<Index> corr(std::size_t(n1), -1);
  if (n1 == 0 || n2 == 0) return corr;
  if (rounding == MatchingRounding::Assignment) {
    AssignmentOptions ao;
    ao.maximize = true;
    const AssignmentResult r = linear_sum_assignment(plan, ao);
    if (!r.optimal()) detail::throw_invalid(fn, "assignment failed: " + r.message);
    for (Index i = 0; i < n1; ++i) corr[std::size_t(i)] = r.row_to_col(i);
    return corr;
  }
  // Greedy (S-GWL node_pair_assignment), driven by the smaller side.
  if (n1 >= n2) {
    const std::vector<Index> row_of = greedy_pick(n2, n1, p, [&](Index t, Index s) { return plan(s, t); });
    for (Index t = 0; t < n2; ++t) corr[std::size_t(row_of[std::size_t(t)])] = t;
  } else {
    corr = greedy_pick(n1, n2, q, [&](Index s, Index t) { return plan(s, t); });
  }
  return corr;
}

namespace {
/// C(r, c) for a row-major sparse matrix (binary search in row r).
double lookup(const SparseMatrix<double>& C, Index r, Index c) {
  const Index* outer = C.outerIndexPtr();
  const Index* inner = C.innerIndexPtr();
  const Index b = outer[r], e = C.isCompressed() ? outer[r + 1] : b + C.innerNonZeroPtr()[r];
  const Index* it = std::lower_bound(inner + b, inner + e, c);
  return (it != inner + e && *it == c) ? C.valuePtr()[it - inner] : 0.0;
}
}  // namespace

double edge_overlap(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                    const std::vector<Index>& pi) {
  constexpr const char* fn = "edge_overlap";
  detail::require_size(fn, "correspondence", Index(pi.size()), C1.rows(), "the number of nodes of C1");
  double s = 0;
  for (Index i = 0; i < C1.outerSize(); ++i) {
    if (pi[std::size_t(i)] < 0) continue;
    for (SparseMatrix<double>::InnerIterator it(C1, i); it; ++it) {
      const Index pj = pi[std::size_t(it.col())];
      if (pj >= 0) s += it.value() * lookup(C2, pi[std::size_t(i)], pj);
    }
  }
  return s;
}

Index refine_correspondence(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                            std::vector<Index>& pi, int max_sweeps) {
  constexpr const char* fn = "refine_correspondence";
  const Index n = C1.rows();
  if (C1.cols() != n || C2.rows() != n || C2.cols() != n)
    detail::throw_invalid(fn, "C1 and C2 must be square and of the same size");
  detail::require_size(fn, "correspondence", Index(pi.size()), n, "the number of nodes");
  if (max_sweeps < 0) detail::throw_invalid_arg(fn, "max_sweeps", "must be >= 0");
  std::vector<Index> inv(std::size_t(n), -1);
  for (Index i = 0; i < n; ++i) {
    const Index v = pi[std::size_t(i)];
    if (v < 0 || v >= n || inv[std::size_t(v)] >= 0)
      detail::throw_invalid_arg(fn, "correspondence", "is not a permutation of 0.." + std::to_string(n - 1));
    inv[std::size_t(v)] = i;
  }
  // g(a, z) = sum_{j != a} C1_aj C2_{z, pi(j)}: the overlap node a would have if mapped to z.
  auto g = [&](Index a, Index z) {
    double s = 0;
    for (SparseMatrix<double>::InnerIterator it(C1, a); it; ++it)
      if (it.col() != a) s += it.value() * lookup(C2, z, pi[std::size_t(it.col())]);
    return s;
  };
  std::vector<double> votes(std::size_t(n), 0.0);
  std::vector<Index> touched;
  Index swaps = 0;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    Index swaps_this = 0;
    for (Index a = 0; a < n; ++a) {
      const Index x = pi[std::size_t(a)];
      // Votes for the images z of a: g(a, z) for every z adjacent to some pi(j), j ~ a.
      touched.clear();
      for (SparseMatrix<double>::InnerIterator it(C1, a); it; ++it) {
        if (it.col() == a) continue;
        const Index pj = pi[std::size_t(it.col())];
        for (SparseMatrix<double>::InnerIterator jt(C2, pj); jt; ++jt) {
          if (votes[std::size_t(jt.col())] == 0.0) touched.push_back(jt.col());
          votes[std::size_t(jt.col())] += it.value() * jt.value();
        }
      }
      const double ga_x = votes[std::size_t(x)];
      const double c1aa = lookup(C1, a, a), c2xx = lookup(C2, x, x);
      double best = 1e-12;
      Index best_b = -1;
      for (Index y : touched) {
        if (y == x) continue;
        const double ga_y = votes[std::size_t(y)];
        if (ga_y <= ga_x) {
          // The gain 2 [g_a(y) - g_a(x) + g_b(x) - g_b(y) + ...] needs g_b(x) > g_b(y): rarely;
          // skipping these keeps a sweep cheap (a heuristic restriction of the neighbourhood).
          continue;
        }
        const Index b = inv[std::size_t(y)];
        const double c1ab = lookup(C1, a, b);
        const double c2yy = lookup(C2, y, y);
        const double gain = 2.0 * ((ga_y - ga_x) + (g(b, x) - g(b, y)) +
                                   c1ab * (2.0 * lookup(C2, x, y) - c2xx - c2yy)) +
                            (c1aa - lookup(C1, b, b)) * (c2yy - c2xx);
        if (gain > best) {
          best = gain;
          best_b = b;
        }
      }
      for (Index z : touched) votes[std::size_t(z)] = 0.0;
      if (best_b >= 0) {
        const Index y = pi[std::size_t(best_b)];
        pi[std::size_t(a)] = y;
        pi[std::size_t(best_b)] = x;
        inv[std::size_t(y)] = a;
        inv[std::size_t(x)] = best_b;
        ++swaps_this;
      }
    }
    swaps += swaps_this;
    if (swaps_this == 0) break;
  }
  return swaps;
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct GwOutcome {
  Status status = Status::NumericalFailure;
  int iterations = 0;
  long long inner = 0;
  double gw = 0.0;
  Matrix<double> plan;
  std::string message;
};

/// Runs the (annealed) proximal GW stages in scalar type S. P is the prior (empty = none).
template <class S>
GwOutcome run_gw(const SparseMatrix<double>& C1d, const SparseMatrix<double>& C2d,
                 const Vector<double>& pd, const Vector<double>& qd, const Matrix<double>& P,
                 const GraphMatchingOptions& o) {
  const SparseMatrix<S> C1 = C1d.template cast<S>(), C2 = C2d.template cast<S>();
  const Vector<S> p = pd.template cast<S>(), q = qd.template cast<S>();
  const bool prior = P.size() > 0;
  const Matrix<S> M = prior ? Matrix<S>((2.0 * P).template cast<S>()) : Matrix<S>();

  // Stage betas: geometric from beta_start down to beta.
  std::vector<double> betas;
  std::vector<int> iters;
  const int stages = (o.beta_start > o.beta) ? o.annealing_stages : 1;
  for (int s = 0; s < stages; ++s) {
    const double t = stages == 1 ? 1.0 : double(s) / double(stages - 1);
    betas.push_back(stages == 1 ? o.beta : o.beta_start * std::pow(o.beta / o.beta_start, t));
    iters.push_back(o.outer_iterations / stages + (s < o.outer_iterations % stages ? 1 : 0));
  }

  EntropicGromovOptions eo;
  eo.loss = GWLoss::Square;
  eo.symmetry = Symmetry::Symmetric;
  eo.solver = EntropicSolver::PPA;
  eo.tol = 0.0;  // the Frobenius rule is off: GWL's relative L1 rule (or none) decides
  eo.check_every = 1;
  eo.relative_l1_tol = o.relative_tol;
  eo.sinkhorn.max_iter = o.inner_iterations;
  eo.sinkhorn.tol = 0.0;
  eo.sinkhorn.check_every = o.inner_iterations;
  eo.sinkhorn.num_threads = o.num_threads;
  eo.warm_start_duals = true;
  eo.record_history = false;
  if constexpr (sizeof(S) < 8) {
    // p and q are normalised in double; rounded to float their sums differ by up to about
    // n * 2^-24 (4.7e-6 measured at n = 20000), above the default 1e-6 check.
    eo.mass_tol = 1e-4;
    eo.sinkhorn.mass_tol = 1e-4;
  }

  GwOutcome out;
  Matrix<S> G;  // empty: p q^T
  for (int s = 0; s < stages; ++s) {
    eo.max_iter = iters[std::size_t(s)];
    GromovResult<S> r;
    if (prior) {
      // Fused objective (1/2) <2P, T> + (1/2) GW(T) with epsilon = beta: the PPA exponent is
      // (L (x) T + P) / beta, S-GWL's (see graph_matching.hpp).
      r = entropic_fused_gromov_wasserstein(M, C1, C2, p, q, betas[std::size_t(s)], 0.5, eo, G);
      out.gw = r.gw_part;
    } else {
      r = entropic_gromov_wasserstein(C1, C2, p, q, epsilon_from_gwl_beta(betas[std::size_t(s)]), eo, G);
      out.gw = r.value;
    }
    out.iterations += r.iterations;
    out.inner += r.inner_iterations;
    out.status = r.status;
    out.message = r.message;
    G = std::move(r.plan);
    if (r.status == Status::NumericalFailure || G.size() == 0) break;
  }
  out.plan = G.template cast<double>();
  return out;
}

}  // namespace

GraphMatchingResult match_graphs(const SparseMatrix<double>& G1, const SparseMatrix<double>& G2,
                                 const GraphMatchingOptions& options) {
  constexpr const char* fn = "match_graphs";
  const auto t0 = Clock::now();
  options.validate();
  detail::require_graph(fn, "G1", G1, 1);
  detail::require_graph(fn, "G2", G2, 1);
  const Index n1 = G1.rows(), n2 = G2.rows();
  const GraphMatchingScheme scheme =
      options.scheme != GraphMatchingScheme::Auto ? options.scheme
      : std::max(n1, n2) <= options.dense_max_nodes ? GraphMatchingScheme::Dense
                                                     : GraphMatchingScheme::Anchors;
  if (scheme == GraphMatchingScheme::Anchors) {
    // The dense scheme's own inputs would be silently ignored: refuse them.
    if (options.keep_plan)
      detail::throw_invalid_arg(fn, "options.keep_plan",
                                "needs the Dense scheme (the Anchors scheme forms no plan; " +
                                    std::to_string(std::max(n1, n2)) + " nodes is above dense_max_nodes " +
                                    std::to_string(options.dense_max_nodes) + " or the scheme was set)");
    if (options.prior_cost.size() > 0)
      detail::throw_invalid_arg(fn, "options.prior_cost", "is used by the Dense scheme only");
    AnchorMatchingOptions ao = options.anchor_options;
    ao.symmetrize = options.symmetrize;
    ao.num_threads = options.num_threads;
    GraphMatchingResult res;
    res.scheme = scheme;
    res.anchor_result = match_large_graphs(G1, G2, ao);
    res.status = res.anchor_result.status;
    res.correspondence = res.anchor_result.correspondence;
    res.gw_value = res.objective = std::numeric_limits<double>::quiet_NaN();
    res.refinement_swaps = res.anchor_result.refinement_swaps;
    res.seconds = since(t0);
    res.seconds_gw = res.anchor_result.seconds_anchors;
    res.seconds_rounding = res.anchor_result.seconds - res.anchor_result.seconds_anchors;
    res.message = res.anchor_result.message;
    return res;
  }
  if (options.prior_cost.size() > 0 &&
      (options.prior_cost.rows() != n1 || options.prior_cost.cols() != n2))
    detail::throw_invalid_arg(fn, "options.prior_cost",
                              "is " + std::to_string(options.prior_cost.rows()) + " x " +
                                  std::to_string(options.prior_cost.cols()) + " but the graphs have " +
                                  std::to_string(n1) + " and " + std::to_string(n2) + " nodes");

  const SparseMatrix<double> C1 = options.symmetrize ? symmetrize(G1) : G1;
  const SparseMatrix<double> C2 = options.symmetrize ? symmetrize(G2) : G2;

  GraphMatchingResult res;
  res.p = node_weights(C1, options.node_weights, options.degree_power, options.degree_offset);
  res.q = node_weights(C2, options.node_weights, options.degree_power, options.degree_offset);

  // Linear prior P (S-GWL node prior and / or the user's prior cost).
  Matrix<double> P;
  if (options.node_prior > 0 || (options.prior_cost.size() > 0 && options.prior_cost_weight != 0)) {
    P = Matrix<double>::Zero(n1, n2);
    if (options.node_prior > 0)
      for (Index i = 0; i < n1; ++i)
        for (Index j = 0; j < n2; ++j) {
          const double d = res.p(i) - res.q(j);
          P(i, j) = options.node_prior * d * d;
        }
    if (options.prior_cost.size() > 0) P += options.prior_cost_weight * options.prior_cost;
    // Equal uniform weights and no user prior give P = 0: run the plain GW solver.
    if (P.cwiseAbs().maxCoeff() == 0.0) P.resize(0, 0);
  }

  const auto tg = Clock::now();
  GwOutcome gw = options.precision == MatchingPrecision::Float
                     ? run_gw<float>(C1, C2, res.p, res.q, P, options)
                     : run_gw<double>(C1, C2, res.p, res.q, P, options);
  res.seconds_gw = since(tg);
  res.status = gw.status;
  res.iterations = gw.iterations;
  res.inner_iterations = gw.inner;
  res.gw_value = gw.gw;
  res.objective = gw.gw + (P.size() > 0 && gw.plan.size() > 0 ? 2.0 * P.cwiseProduct(gw.plan).sum() : 0.0);

  const auto tr = Clock::now();
  if (gw.plan.size() > 0 && gw.plan.allFinite()) {
    res.correspondence = round_plan(gw.plan, options.rounding, res.p, res.q);
    if (options.refinement_sweeps > 0 && n1 == n2)
      res.refinement_swaps = refine_correspondence(C1, C2, res.correspondence, options.refinement_sweeps);
  } else {
    res.correspondence.assign(std::size_t(n1), -1);
    res.status = Status::NumericalFailure;
  }
  res.seconds_rounding = since(tr);
  if (options.keep_plan) res.plan = std::move(gw.plan);
  res.seconds = since(t0);

  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s after %d outer iterations (%lld Sinkhorn sweeps), GW %.6g, %s rounding; "
                "%.3f s (GW %.3f s, rounding %.3f s)",
                std::string(to_string(res.status)).c_str(), res.iterations, res.inner_iterations,
                res.gw_value, std::string(to_string(options.rounding)).c_str(), res.seconds,
                res.seconds_gw, res.seconds_rounding);
  res.message = buf;
  if (options.refinement_sweeps > 0)
    res.message += n1 == n2 ? "; refinement: " + std::to_string(res.refinement_swaps) + " swaps"
                            : std::string("; refinement skipped (graphs of different sizes)");
  if (!gw.message.empty()) res.message += "; solver: " + gw.message;
  return res;
}

}  // namespace gwot
