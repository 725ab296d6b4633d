// Batched proximal / entropic GW for many small graphs (see gwot/batched.hpp): the options, the
// two schedulers (per-problem and batch-wide stopping) and the API. The SIMD lanes, the block
// kernels and the log-domain fallback are in batched_lanes.hpp, batched_block.hpp and
// batched_log_domain.hpp.
//
// A block holds W problems; every matrix entry is a vector of W lanes (one AVX-512 register:
// 8 doubles or 16 floats), so each arithmetic statement below is one SIMD instruction acting on
// W problems. Which lanes an operation updates is a bit mask (one AVX-512 k-register), so a
// masked-off lane keeps its values exactly (no arithmetic blend, no 0 * inf).
#include "gwot/batched.hpp"
#include "batched_test_hooks.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <tuple>
#include <type_traits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

// The lane helpers of batched_lanes.hpp pass 64-byte vectors by value. They all have internal
// linkage (and are inlined), so GCC's note that such calls have a different ABI with and
// without AVX-512 does not concern them.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#include "batched_block.hpp"
#include "batched_lanes.hpp"
#include "batched_log_domain.hpp"
#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool BatchedGWOptions::is_valid(std::string* why) const {
  return detail::option_finite_positive(why, "beta", beta) &&
         detail::option_at_least(why, "outer_iter", outer_iter, 1) &&
         detail::option_at_least(why, "inner_iter", inner_iter, 1) &&
         detail::option_finite_nonnegative(why, "outer_tol", outer_tol) &&
         detail::option_finite_nonnegative(why, "inner_tol", inner_tol) &&
         detail::option_at_least(why, "num_threads", num_threads, 0, "0 = OpenMP default") &&
         detail::option_at_least(why, "parallel_min_problems", parallel_min_problems, 0);
}

void BatchedGWOptions::validate() const { detail::validate_options("BatchedGWOptions", *this); }

namespace detail {
// Test hooks (batched_test_hooks.hpp, not part of the public API): the lane-wise exp the
// batched kernel uses, applied to x[0..count).
template <class S>
static void lane_exp_impl(const S* x, S* y, Index count) {
  using V = typename SimdTypes<S>::V;
  constexpr int W = SimdTypes<S>::W;
  for (Index k = 0; k < count; k += W) {
    V v = splat<V>(S(0));
    for (int l = 0; l < W && k + l < count; ++l) v[l] = x[k + l];
    v = vexp(v);
    for (int l = 0; l < W && k + l < count; ++l) y[k + l] = v[l];
  }
}
void batched_lane_exp(const double* x, double* y, Index count) { lane_exp_impl(x, y, count); }
void batched_lane_exp(const float* x, float* y, Index count) { lane_exp_impl(x, y, count); }
// The relative-change tests of the per-problem loop (bits as batched_test_hooks.hpp says).
template <class S>
static int tolerance_test_impl(S num, S den, S tol) {
  using V = typename SimdTypes<S>::V;
  const V nv = splat<V>(num), dv = splat<V>(den);
  return int(above_tol(nv, dv, tol, 1u)) | int(within_tol(nv, dv, tol, 1u) << 1);
}
int batched_tolerance_test(double num, double den, double tol) { return tolerance_test_impl(num, den, tol); }
int batched_tolerance_test(float num, float den, float tol) { return tolerance_test_impl(num, den, tol); }
// The batch-wide loop's exact tolerance test (batched_test_hooks.hpp).
template <class S>
static bool ratio_above_impl(S num, S den, double tol) {
  using V = typename SimdTypes<S>::V;
  const auto [t, next] = tolerance_threshold<V>(tol);
  return ratio_above(splat<V>(num), splat<V>(den), t, next, 1u) != 0;
}
bool batched_ratio_above(double num, double den, double tol) { return ratio_above_impl(num, den, tol); }
bool batched_ratio_above(float num, float den, double tol) { return ratio_above_impl(num, den, tol); }
}  // namespace detail

namespace {

// Per-problem stopping. Lanes are refilled as soon as their problem is done, so every SIMD lane
// keeps doing useful work; each lane's arithmetic is independent of its neighbours, so the
// result of a problem does not depend on how problems are packed or scheduled.
template <bool Reference, class S, int N, int M>
void run_per_problem(const Problems<S>& P, const BatchedGWOptions& o, int threads, BatchedGWResult<S>& res,
                     std::vector<char>& fallback, double& flops, Index& converged) {
  using Blk = Block<S, N, M>;
  using Lane = typename Blk::Lane;
  using Int = typename SimdTypes<S>::Int;
  constexpr int W = Blk::W;
  const Index n = P.src->n, m = P.tgt->n;
  const FlopModel fm(n, m, W);
  // The shared work counter has a cache line of its own: the threads take problems from it
  // about once a microsecond, which must not evict what they read all the time.
  struct alignas(64) Counter {
    std::atomic<Index> next{0};
  } work;
  static_assert(sizeof(Counter) == 64, "one cache line");
#pragma omp parallel num_threads(threads) reduction(+ : flops, converged)
  {
    const FlushSubnormals ftz;
    // Everything a thread reads in its loop is its own (stack) copy, and its results go to a
    // buffer of its own first: no cache line is written by one thread and read by the other.
    const BatchedGWOptions opt = o;
    const S inner_tol = S(opt.inner_tol), outer_tol = S(opt.outer_tol);
    const Problems<S> prob = P;
    struct Done {
      Index i;
      S value;
      int outer;
      bool fallback;
    };
    std::vector<Done> done_list;
    done_list.reserve(std::size_t(P.count / threads + 64));
    // Each lane runs its own problem at its own pace: a lane whose inner Sinkhorn loop has
    // stopped waits, and once 5/8 of a block's lanes wait (or none is sweeping) the waiting
    // lanes make their outer transition together (plan update, stopping test, new node cost
    // and kernel; finished problems are replaced by new ones). Every lane thus executes
    // exactly the operation sequence of its problem solved alone. G blocks per thread
    // alternate so that one's division and exp latencies overlap the others' work.
    constexpr int G = 4;
    struct State {
      Blk B;
      Index idx[W];
      Int deadline{};  // block sweep count at which the lane's inner loop reaches inner_iter
      int sweeps = 0;  // sweeps this block has made
      Mask inner = 0;  // lanes in their inner Sinkhorn loop
      Mask wait = 0;   // lanes waiting for an outer transition
      Mask fresh = 0;  // waiting lanes that hold a newly loaded problem
    };
    std::array<State, G> St;
    // Work done, for the FLOP count: sweeps, plan updates, node cost + kernel, values.
    long n_sweep = 0, n_plan = 0, n_kernel = 0, n_value = 0;
    auto refill = [&](State& G0, int l) {
      Blk& B = G0.B;
      const Mask bit = Mask(1) << l;
      const Index i = work.next.fetch_add(1, std::memory_order_relaxed);
      if (i < prob.count) {
        load_lane(B, prob, l, i);
        G0.idx[l] = i;
        G0.wait |= bit;
        G0.fresh |= bit;
      } else {
        G0.idx[l] = -1;
        B.valid &= ~bit;
        G0.wait &= ~bit;
        G0.fresh &= ~bit;
      }
      G0.inner &= ~bit;
    };
    for (auto& G0 : St) {
      Blk& B = G0.B;
      B.resize(n, m);
      // Lanes without a problem still compute: give them benign values.
      auto zero = [](auto& store) {
        for (auto& x : store) x = splat<Lane>(S(0));
      };
      zero(B.Cs);
      zero(B.Ct);
      zero(B.K);
      zero(B.X);
      zero(B.L);
      zero(B.cs);
      zero(B.ct);
      for (auto& x : B.T) x = splat<Lane>(S(1) / S(n * m));
      for (auto& x : B.a) x = splat<Lane>(S(1) / S(n));
      for (auto& x : B.b) x = splat<Lane>(S(1) / S(m));
      sum_a(B);
      B.num = B.den = splat<Lane>(S(0));
      B.valid = B.bad = 0;
      for (int l = 0; l < W; ++l) refill(G0, l);
    }
    // Outer transition of the waiting lanes of a block.
    auto transition = [&](State& G0) {
      Blk& B = G0.B;
      const Mask upd = G0.wait & ~G0.fresh;  // lanes that finished an inner loop
      if (upd) {
        update_plan(B, upd);
        ++n_plan;
        const Mask done = within_tol(B.num, B.den, outer_tol, upd);
        B.outer_count = int_increment(upd, B.outer_count);
        const Mask bad = Reference ? Mask(0) : B.bad;
        const Mask finish = upd & (done | bad | int_at_least(B.outer_count, opt.outer_iter));
        if (finish) {
          const Lane v = block_values(B, opt.exact_value);
          ++n_value;
          for (Mask u = finish; u; u &= u - 1) {
            const int l = std::countr_zero(u);
            const Index i = G0.idx[l];
            const bool fb = ((bad >> l) & 1u) || !std::isfinite(double(v[l]));
            done_list.push_back({i, v[l], B.outer_count[l], fb});
            if (!fb && ((done >> l) & 1u)) ++converged;
            refill(G0, l);
          }
        }
      }
      const Mask w = G0.wait;
      if (!w) return;
      node_cost(B);
      // Reference: K capped at the largest double / float; Safe: exp(shift - L) <= 1 after the
      // row-min shift, so K <= T is finite already.
      kernel(B, opt, w, Reference);
      for (auto& x : B.a) x = select(w, splat<Lane>(S(1) / S(n)), x);
      sum_a(B);
      ++n_kernel;
      G0.inner |= w;
      G0.deadline = int_select(w, Int{} + (G0.sweeps + opt.inner_iter), G0.deadline);
      G0.wait = 0;
      G0.fresh = 0;
    };
    for (auto& G0 : St) transition(G0);
    for (;;) {
      bool live = false;
      for (auto& G0 : St) {
        if (!(G0.inner | G0.wait)) continue;
        live = true;
        if (G0.inner) {
          Blk& B = G0.B;
          sweep<Reference>(B, G0.inner);
          ++n_sweep;
          ++G0.sweeps;
          // continue: still above inner_tol and below inner_iter sweeps
          const Mask cont = above_tol(B.num, B.den, inner_tol, G0.inner) & int_at_least(G0.deadline, G0.sweeps + 1);
          G0.wait |= G0.inner & ~cont;
          G0.inner = cont;
        }
        const int waiting = lane_count(G0.wait);
        if (waiting > 0 && (!G0.inner || 8 * waiting >= 5 * W)) transition(G0);
      }
      if (!live) break;
    }
    for (const Done& d : done_list) {
      res.values[d.i] = d.value;
      res.outer_iterations[d.i] = d.outer;
      if (d.fallback) fallback[std::size_t(d.i)] = 1;
    }
    flops += double(n_sweep) * fm.sweep + double(n_plan) * fm.plan + double(n_kernel) * (fm.cost + fm.kern) +
             double(n_value) * fm.value;
  }
}

// Batch-wide stopping: every problem runs the batch's number of sweeps and outer steps, which
// stop when every problem is done (the reference's loops). The number of sweeps of an outer
// step is known only once all blocks have swept, so a block cannot simply run them alone; but
// a block's lanes do not depend on the other blocks. So each outer step is one pass in which
// every block, in cache, forms its kernel, runs `guess` sweeps (the previous step's count; the
// cap at first) recording after each sweep whether any problem still changes by more than
// inner_tol, and updates its plan; the batch's count S* is then read from those records.
// When S* = guess (on the reference's MPE workload every step runs to the cap) that is all;
// otherwise the blocks continue to the cap and/or redo the step from a = 1/n with S* sweeps
// (the kernel and the old plan, kept in L, are still there). Every lane runs exactly the
// operations of the sweep-by-sweep schedule, and the tolerance tests decide exactly as the
// ratio's (ratio_above), so the values are the same bit for bit; what changes is the passes
// over all blocks (about 20 MB at K = 9: inner_iter + 2 per outer step before, 1 now, with the
// next blocks prefetched) and the sweeps of 4 blocks interleaved (docs/benchmarks.md).
template <bool Reference, class S, int N, int M>
void run_batch_wide(const Problems<S>& P, const BatchedGWOptions& o, int threads, BatchedGWResult<S>& res,
                    std::vector<char>& fallback, double& flops, Index& converged) {
  using Blk = Block<S, N, M>;
  constexpr int W = Blk::W;
  const Index n = P.src->n, m = P.tgt->n;
  const Index nblocks = (P.count + W - 1) / W;
  const FlopModel fm(n, m, W);
  using Lane = typename Blk::Lane;
  // Whether a valid lane's relative change exceeds tol (NaN lanes do not count), decided as the
  // ratio compared with tol in double would be (tolerance_threshold, ratio_above).
  // (Not structured bindings: the pass lambda captures them, which clang 14 refuses.)
  const std::pair<Lane, Lane> inner_th = tolerance_threshold<Lane>(o.inner_tol);
  const std::pair<Lane, Lane> outer_th = tolerance_threshold<Lane>(o.outer_tol);
  const Lane inner_t = inner_th.first, inner_next = inner_th.second;
  const Lane outer_t = outer_th.first, outer_next = outer_th.second;
  auto above = [](const Blk& B, const Lane& t, const Lane& next) -> bool {
    return ratio_above(B.num, B.den, t, next, B.valid) != 0;
  };
  std::vector<Blk> blocks(static_cast<std::size_t>(nblocks));
  for (Index blk = 0; blk < nblocks; ++blk) {
    blocks[std::size_t(blk)].resize(n, m);
    load(blocks[std::size_t(blk)], P, blk * W);
  }
  const int cap = std::max(o.inner_iter, 0);
  // Per thread: whether any of its problems changed by more than the tolerance in each sweep
  // (inner_tol) and in the plan update (outer_tol, at [cap]); padded to whole cache lines so
  // that the threads do not share one.
  const std::size_t stride = (std::size_t(cap) + 1 + 63) / 64 * 64;
  std::vector<unsigned char> exceeded(stride * std::size_t(std::max(threads, 1)));
  // One pass over the blocks: begin the outer step (Fresh: node cost, kernel, T0 kept in L;
  // Redo: the same step again from a = 1/n; Continue: where the sweeps stopped), sweeps
  // [from, to), then the plan update against T0.
  enum class Begin { Fresh, Redo, Continue };
  auto pass = [&](Begin begin, int from, int to) {
    std::fill(exceeded.begin(), exceeded.end(), static_cast<unsigned char>(0));
#pragma omp parallel num_threads(threads)
    {
      const FlushSubnormals ftz;
      unsigned char* w = exceeded.data() + stride * std::size_t(omp_get_thread_num());
      // G blocks at a time, their sweeps interleaved: one block's sweep is a chain of
      // dependent sums and divisions, so several are needed to keep the divider busy. Groups
      // are handed out in chunks as threads ask (a busy host slows one core more than the other).
      constexpr Index G = 4;
#pragma omp for schedule(dynamic, 8 * G)
      for (Index first = 0; first < nblocks; first += G) {
        const Index last = std::min(first + G, nblocks);
        for (Index blk = first; blk < last; ++blk) {
          auto& B = blocks[std::size_t(blk)];
          if (begin == Begin::Fresh) {
            node_cost(B);
            kernel(B, o, all_lanes<S>(), false);
            B.L = B.T;
          }
          if (begin != Begin::Continue) {
            for (auto& x : B.a) x = splat<Lane>(S(1) / S(n));
            sum_a(B);
          }
        }
        bool full = last - first == G;
        for (Index blk = first; blk < last && full; ++blk) full = blocks[std::size_t(blk)].valid == all_lanes<S>();
        // The next group's blocks come from memory (all blocks together far exceed the
        // caches): their cache lines are prefetched a few per sweep while this group sweeps.
        const char* ahead = reinterpret_cast<const char*>(blocks.data() + last);
        const char* ahead_end = reinterpret_cast<const char*>(blocks.data() + std::min(last + G, nblocks));
        const std::ptrdiff_t per_sweep = to > from ? ((ahead_end - ahead) / 64 + (to - from) - 1) / (to - from) * 64 : 0;
        auto prefetch_some = [&] {
          for (const char* e = std::min(ahead + per_sweep, ahead_end); ahead < e; ahead += 64) __builtin_prefetch(ahead);
        };
        if (full) {
          Blk* group[G];
          for (Index g = 0; g < G; ++g) group[g] = &blocks[std::size_t(first + g)];
          for (int s = from; s < to; ++s) {
            prefetch_some();
            sweep_group<Reference, int(G), true>(group);
            bool any = false;
            for (Index g = 0; g < G; ++g) any |= above(*group[g], inner_t, inner_next);
            w[s] |= static_cast<unsigned char>(any);
          }
        } else {
          for (int s = from; s < to; ++s) {
            prefetch_some();
            for (Index blk = first; blk < last; ++blk) {
              auto& B = blocks[std::size_t(blk)];
              sweep<Reference>(B, B.valid);
              w[s] |= static_cast<unsigned char>(above(B, inner_t, inner_next));
            }
          }
        }
        for (Index blk = first; blk < last; ++blk) {
          auto& B = blocks[std::size_t(blk)];
          update_plan(B, B.valid, B.L);
          w[cap] |= static_cast<unsigned char>(above(B, outer_t, outer_next));
        }
      }
    }
    for (int t = 1; t < std::max(threads, 1); ++t)
      for (std::size_t s = 0; s <= std::size_t(cap); ++s) exceeded[s] |= exceeded[stride * std::size_t(t) + s];
    if (begin == Begin::Fresh) flops += double(nblocks) * (fm.cost + fm.kern);
    flops += double(nblocks) * (double(to - from) * fm.sweep + fm.plan);
  };
  // The batch's sweep count among the sweeps [from, to) just recorded: the first after which
  // no problem's change exceeds inner_tol, or 0 if there is none.
  auto first_done = [&](int from, int to) {
    for (int s = from; s < to; ++s)
      if (!exceeded[std::size_t(s)]) return s + 1;
    return 0;
  };
  int it = 0, guess = cap;
  bool outer_done = false;
  // Each pass's threads flush subnormals (FlushSubnormals): the problems that have converged keep
  // iterating until the last one has, and their plans decay through the subnormal range.
  for (; it < o.outer_iter && !outer_done; ++it) {
    pass(Begin::Fresh, 0, guess);
    int sweeps = first_done(0, guess), done_to = guess;
    if (sweeps == 0 && guess < cap) {
      pass(Begin::Continue, guess, cap);
      sweeps = first_done(guess, cap);
      done_to = cap;
    }
    if (sweeps == 0) sweeps = cap;
    if (sweeps != done_to) pass(Begin::Redo, 0, sweeps);
    guess = sweeps;
    outer_done = !exceeded[std::size_t(cap)];
  }
#pragma omp parallel num_threads(threads) reduction(+ : converged)
  {
    const FlushSubnormals ftz;
#pragma omp for schedule(static)
    for (Index blk = 0; blk < nblocks; ++blk) {
      auto& B = blocks[std::size_t(blk)];
      const auto v = block_values(B, o.exact_value);
      for (int l = 0; l < W; ++l) {
        if (!((B.valid >> l) & 1u)) continue;
        const Index i = blk * W + l;
        res.values[i] = v[l];
        res.outer_iterations[i] = it;
        if (((B.bad >> l) & 1u) || !std::isfinite(double(v[l]))) fallback[std::size_t(i)] = 1;
        else if (outer_done) ++converged;
      }
    }
  }
  flops += double(nblocks) * fm.value;
}

template <class S, int N, int M>
void run_blocks(const Problems<S>& P, const BatchedGWOptions& o, bool reference, int threads, BatchedGWResult<S>& res,
                std::vector<char>& fallback, double& flops, Index& converged) {
  if (o.stopping == BatchedStopping::PerProblem) {
    if (reference) run_per_problem<true, S, N, M>(P, o, threads, res, fallback, flops, converged);
    else run_per_problem<false, S, N, M>(P, o, threads, res, fallback, flops, converged);
  } else {
    if (reference) run_batch_wide<true, S, N, M>(P, o, threads, res, fallback, flops, converged);
    else run_batch_wide<false, S, N, M>(P, o, threads, res, fallback, flops, converged);
  }
}

template <class S>
BatchedGWResult<S> solve(const char* fn, const GraphBatch<S>& src, const GraphBatch<S>& tgt,
                         const std::vector<std::pair<Index, Index>>* pairs, const BatchedGWOptions& o_in) {
  o_in.validate();
  BatchedGWOptions o = o_in;
  const bool reference = o.numerics == BatchedNumerics::Reference;
  if (reference) o.exact_value = false;
  auto check_batch = [&](const GraphBatch<S>& g, const char* name) {
    if (g.count < 0) detail::throw_invalid_arg(fn, name, "has a negative count");
    if (g.count > 0 && !g.data) detail::throw_invalid_arg(fn, name, "has no data");
    if (g.n < 1 || g.n > 16)
      detail::throw_invalid_arg(fn, name, "must have between 1 and 16 nodes per graph, got " + std::to_string(g.n));
    // The value sums up to 16^4 squared differences: entries beyond sqrt(max) / 1024 would
    // overflow it to inf or NaN (found by fuzzing), so they are refused by name instead.
    const double limit = std::sqrt(double(std::numeric_limits<S>::max())) / 1024.0;
    for (Index k = 0; k < g.count * g.n * g.n; ++k) {
      if (!std::isfinite(g.data[k]))
        detail::throw_invalid_arg(fn, name, "has a NaN or infinite entry in graph " + std::to_string(k / (g.n * g.n)));
      if (std::abs(double(g.data[k])) > limit)
        detail::throw_invalid_arg(fn, name, "has an entry of magnitude " + std::to_string(std::abs(double(g.data[k]))) +
                                                " in graph " + std::to_string(k / (g.n * g.n)) + ", beyond " +
                                                std::to_string(limit) + " (its squares would overflow the GW value)");
    }
  };
  check_batch(src, "sources");
  check_batch(tgt, "targets");
  Problems<S> P{&src, &tgt, pairs, pairs ? Index(pairs->size()) : src.count * tgt.count};
  if (pairs)
    for (std::size_t i = 0; i < pairs->size(); ++i) {
      const auto [s, t] = (*pairs)[i];
      if (s < 0 || s >= src.count || t < 0 || t >= tgt.count)
        detail::throw_invalid_arg(fn, "pairs", "entry " + std::to_string(i) + " refers to a graph out of range");
    }

  constexpr int W = lanes_for<S>();
  const Index n = src.n, m = tgt.n;
  BatchedGWResult<S> res;
  res.values.resize(P.count);
  res.outer_iterations.resize(P.count);
  const int threads =
      P.count >= o.parallel_min_problems ? (o.num_threads > 0 ? o.num_threads : omp_get_max_threads()) : 1;
  std::vector<char> fallback(static_cast<std::size_t>(P.count), 0);
  double flops = 0;
  Index converged = 0;
  // Compile-time sizes for the common small graphs (fully unrolled), runtime sizes otherwise.
  if (n == 4 && m == 4) run_blocks<S, 4, 4>(P, o, reference, threads, res, fallback, flops, converged);
  else if (n == 3 && m == 3) run_blocks<S, 3, 3>(P, o, reference, threads, res, fallback, flops, converged);
  else if (n == 5 && m == 5) run_blocks<S, 5, 5>(P, o, reference, threads, res, fallback, flops, converged);
  else run_blocks<S, 0, 0>(P, o, reference, threads, res, fallback, flops, converged);
  (void)W;

  // Problems whose kernel under- or overflowed: the same algorithm in the log domain.
  if (!reference) {
    for (Index i = 0; i < P.count; ++i) {
      if (!fallback[std::size_t(i)]) continue;
      const auto [s, t] = P.at(i);
      const auto [v, its, ok] = solve_log_domain(src.graph(s), tgt.graph(t), n, m, o);
      res.values[i] = S(v);
      res.outer_iterations[i] = its;
      ++res.log_domain_fallbacks;
      if (ok) ++converged;
    }
  }
  res.converged = converged;
  res.flops = flops;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %lld problems (%lld x %lld nodes), %lld converged, %lld log-domain fallbacks",
                fn, static_cast<long long>(P.count), static_cast<long long>(n), static_cast<long long>(m),
                static_cast<long long>(converged), static_cast<long long>(res.log_domain_fallbacks));
  res.message = buf;
  return res;
}

}  // namespace

BatchedGWResult<double> batched_gw_all_pairs(const GraphBatch<double>& s, const GraphBatch<double>& t,
                                             const BatchedGWOptions& o) {
  return solve<double>("batched_gw_all_pairs", s, t, nullptr, o);
}
BatchedGWResult<float> batched_gw_all_pairs(const GraphBatch<float>& s, const GraphBatch<float>& t,
                                            const BatchedGWOptions& o) {
  return solve<float>("batched_gw_all_pairs", s, t, nullptr, o);
}
BatchedGWResult<double> batched_gw(const GraphBatch<double>& s, const GraphBatch<double>& t,
                                   const std::vector<std::pair<Index, Index>>& pairs, const BatchedGWOptions& o) {
  return solve<double>("batched_gw", s, t, &pairs, o);
}
BatchedGWResult<float> batched_gw(const GraphBatch<float>& s, const GraphBatch<float>& t,
                                  const std::vector<std::pair<Index, Index>>& pairs, const BatchedGWOptions& o) {
  return solve<float>("batched_gw", s, t, &pairs, o);
}

}  // namespace gwot
