// Sinkhorn-Knopp in kernel, log and epsilon-scaling modes (see gwot/sinkhorn.hpp).
#include "gwot/sinkhorn.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "option_rules.hpp"
#include "sinkhorn_internal.hpp"
#include "sinkhorn_kernels.hpp"
#include "validate.hpp"

namespace gwot {

bool SinkhornOptions::is_valid(std::string* why) const {
  // epsilon_scaling_threshold may be +inf: Auto then never picks epsilon scaling.
  return detail::option_at_least(why, "max_iter", max_iter, 1) &&
         detail::option_finite_nonnegative(why, "tol", tol) &&
         detail::option_at_least(why, "check_every", check_every, 1) &&
         detail::option_finite_nonnegative(why, "mass_tol", mass_tol) &&
         detail::option_finite_nonnegative(why, "kernel_range_limit", kernel_range_limit, "0 = automatic") &&
         (epsilon_scaling_threshold > 0 ||
          detail::invalid_option(why, "epsilon_scaling_threshold must be > 0")) &&
         detail::option_finite_nonnegative(why, "epsilon_scaling_start", epsilon_scaling_start, "0 = automatic") &&
         ((epsilon_scaling_factor > 0 && epsilon_scaling_factor < 1) ||
          detail::invalid_option(why, "epsilon_scaling_factor must be in (0, 1)")) &&
         detail::option_at_least(why, "epsilon_scaling_stage_iter", epsilon_scaling_stage_iter, 1) &&
         detail::option_finite_positive(why, "epsilon_scaling_stage_tol", epsilon_scaling_stage_tol) &&
         detail::option_at_least(why, "num_threads", num_threads, 0, "0 = OpenMP default") &&
         detail::option_at_least(why, "parallel_min_entries", parallel_min_entries, 0);
}

void SinkhornOptions::validate() const { detail::validate_options("SinkhornOptions", *this); }

namespace {

using detail::ColumnAccumulator;
using detail::marginal_error;

// Mutable state of one Sinkhorn problem: inputs as views, the solver's scratch space.
template <class S>
struct Problem {
  const S* a;
  const S* b;
  MatrixCRef<S> M;
  Index n, m;
  double mass;  // sum of a (== sum of b within mass_tol)
  double mmin, mmax;
  const SinkhornOptions& opt;
  int threads;
};

template <class S>
int choose_threads(const SinkhornOptions& opt, Index n, Index m) {
  if (n * m < opt.parallel_min_entries) return 1;
  const int t = opt.num_threads > 0 ? opt.num_threads : omp_get_max_threads();
  return int(std::max<Index>(1, std::min<Index>(t, n)));
}

template <class S>
bool is_check_iteration(int it, int max_iter, int every) {
  // POT checks after iterations 1, 1 + every, 1 + 2 every, ...; we also check after the last one
  // so the reported error is always current.
  return (it - 1) % every == 0 || it == max_iter;
}

// Outcome of one run of a mode, before the plan is formed.
template <class S>
struct RunState {
  Status status = Status::MaxIterations;
  int iterations = 0;
  double error = std::numeric_limits<double>::infinity();
  Vector<S> log_u, log_v;  // true log-scalings for exp(-M/reg)
  Vector<S> u, v;          // kernel mode: the scalings of K itself (plan = diag(u) K diag(v))
  std::string note;
};

// ---------------------------------------------------------------------------------------------
// Kernel mode. K = exp(-(M - mmin)/reg); internal u = U * exp(-mmin/reg), v = V.
template <class S>
RunState<S> run_kernel(const Problem<S>& P, S reg, const Vector<S>* warm_log_u, int max_iter,
                       double tol, Matrix<S>& K) {
  const Index n = P.n, m = P.m;
  const S shift = S(P.mmin / reg);
  K.resize(n, m);
  detail::compute_kernel(P.M, reg, S(P.mmin), K, P.threads);

  Vector<S> u(n), v(m), u_prev(n), v_prev(m), s(m);
  bool warm_ok = false;
  if (warm_log_u) {
    u = ((warm_log_u->array() - shift).exp()).matrix();
    warm_ok = u.allFinite();
  }
  if (!warm_ok) u.setConstant(S(1) / S(n));
  v.setConstant(S(1) / S(m));
  ColumnAccumulator<S> acc(m, P.threads);
  detail::kernel_transpose_product(K, u, s, acc, P.threads);

  RunState<S> st;
  const Eigen::Map<const Vector<S>> a(P.a, n), b(P.b, m);
  auto save = [&](const Vector<S>& uu, const Vector<S>& vv) {
    st.log_u = (uu.array().log() + shift).matrix();
    st.log_v = vv.array().log().matrix();
  };
  for (int it = 1; it <= max_iter; ++it) {
    u_prev = u;
    v_prev = v;
    bool bad = false;
    for (Index j = 0; j < m; ++j) {
      if (P.b[j] == S(0)) {
        v[j] = S(0);
      } else {
        if (!(s[j] > S(0))) bad = true;
        v[j] = P.b[j] / s[j];
      }
    }
    if (!bad) bad = !detail::kernel_fused_pass(K, P.a, v, u, s, acc, P.threads);
    if (!bad) bad = !v.allFinite() || !u.allFinite();
    if (bad) {
      // POT semantics: keep the last finite iterate and stop.
      save(u_prev, v_prev);
      st.status = Status::NumericalFailure;
      st.iterations = it - 1;
      st.note = "kernel scaling under/overflowed at iteration " + std::to_string(it);
      return st;
    }
    st.iterations = it;
    if (is_check_iteration<S>(it, max_iter, P.opt.check_every)) {
      st.error = marginal_error<S>(v.cwiseProduct(s), b, P.opt.norm);
      if (st.error < tol) {
        st.status = Status::Converged;
        break;
      }
    }
  }
  save(u, v);
  st.u = std::move(u);
  st.v = std::move(v);
  return st;
}

// ---------------------------------------------------------------------------------------------
// Log mode on log-scalings (lu, lv) for exp(-M/reg).
template <class S>
RunState<S> run_log(const Problem<S>& P, S reg, Vector<S> lu, int max_iter, double tol) {
  const Index n = P.n, m = P.m;
  const Eigen::Map<const Vector<S>> b(P.b, m);
  Vector<S> lv(m), s(m), lu_prev(n), lv_prev(m);
  Vector<S> log_a(n), log_b(m);
  for (Index i = 0; i < n; ++i) log_a[i] = std::log(P.a[i]);  // -inf for empty rows
  for (Index j = 0; j < m; ++j) log_b[j] = std::log(P.b[j]);
  ColumnAccumulator<S> acc(m, P.threads);
  detail::LogRowScratch<S> scratch(m, P.threads);
  const S inv_reg = S(1) / reg;
  // Column sums below this lose relative precision to underflowed terms: recompute exactly.
  const S tiny = std::numeric_limits<S>::min() / std::numeric_limits<S>::epsilon() * S(std::max<Index>(n, 1));

  RunState<S> st;
  bool exact_needed = true;  // the first v-update is always an exact column log-sum-exp
  lv.setZero();
  for (int it = 1; it <= max_iter; ++it) {
    lu_prev = lu;
    lv_prev = lv;
    if (!exact_needed)
      for (Index j = 0; j < m; ++j)
        if (P.b[j] > S(0) && !(s[j] >= tiny)) {
          exact_needed = true;
          break;
        }
    if (exact_needed) {
      detail::log_exact_column_update(P.M, inv_reg, lu, log_b, lv, acc, P.threads);
      exact_needed = false;
    } else {
      for (Index j = 0; j < m; ++j)
        lv[j] = P.b[j] > S(0) ? lv[j] + (log_b[j] - std::log(s[j]))
                              : -std::numeric_limits<S>::infinity();
    }
    detail::log_fused_row_pass(P.M, inv_reg, P.a, log_a, lv, lu, s, acc, scratch, P.threads);
    st.iterations = it;
    if (is_check_iteration<S>(it, max_iter, P.opt.check_every)) {
      if (!s.allFinite() || lu.array().isNaN().any() || lv.array().isNaN().any()) {
        st.status = Status::NumericalFailure;
        st.iterations = it - 1;
        st.log_u = lu_prev;
        st.log_v = lv_prev;
        st.note = "log-domain iterate became NaN at iteration " + std::to_string(it);
        return st;
      }
      st.error = marginal_error<S>(s, b, P.opt.norm);
      if (st.error < tol) {
        st.status = Status::Converged;
        break;
      }
    }
  }
  st.log_u = std::move(lu);
  st.log_v = std::move(lv);
  return st;
}

template <class S>
RunState<S> run_epsilon_scaling(const Problem<S>& P, S reg, Vector<S> lu) {
  const double range = P.mmax - P.mmin;
  const double start = (P.opt.epsilon_scaling_start > 0 ? P.opt.epsilon_scaling_start : 1.0) * range;
  double cur = std::max(double(reg), start);
  int total = 0, stages = 0;
  const double stage_tol = P.opt.epsilon_scaling_stage_tol * P.mass;
  while (cur > double(reg)) {
    RunState<S> st = run_log(P, S(cur), std::move(lu), P.opt.epsilon_scaling_stage_iter, stage_tol);
    total += st.iterations;
    ++stages;
    if (st.status == Status::NumericalFailure) {
      st.iterations = total;
      return st;
    }
    const double next = std::max(double(reg), cur * P.opt.epsilon_scaling_factor);
    // Potentials f = reg * log_u are what carries over between regularisations.
    lu = (st.log_u.array() * S(cur / next)).matrix();
    cur = next;
  }
  RunState<S> st = run_log(P, reg, std::move(lu), P.opt.max_iter, P.opt.tol);
  st.note = std::to_string(stages) + " epsilon-scaling stages (" + std::to_string(total) +
            " iterations) before the final stage";
  st.iterations += total;
  return st;
}

template <class S>
SinkhornResult<S> solve(const char* fn, VectorCRef<S> a_in, VectorCRef<S> b_in, MatrixCRef<S> M,
                        S reg, const SinkhornOptions& opt, const SinkhornWarmStart<S>& ws) {
  opt.validate();
  const Index n = M.rows(), m = M.cols();
  if (n == 0 || m == 0)
    detail::throw_invalid_arg(fn, "M", "is empty (" + std::to_string(n) + " x " + std::to_string(m) + ")");
  if (!std::isfinite(reg) || !(reg > 0))
    detail::throw_invalid_arg(fn, "reg", "must be finite and > 0, got " + std::to_string(double(reg)));
  Vector<S> a_uniform, b_uniform;
  const S* a = a_in.data();
  const S* b = b_in.data();
  if (a_in.size() == 0) {
    a_uniform.setConstant(n, S(1) / S(n));
    a = a_uniform.data();
  } else {
    detail::require_size(fn, "a", a_in.size(), n, "the number of rows of M");
  }
  if (b_in.size() == 0) {
    b_uniform.setConstant(m, S(1) / S(m));
    b = b_uniform.data();
  } else {
    detail::require_size(fn, "b", b_in.size(), m, "the number of columns of M");
  }
  const Eigen::Map<const Vector<S>> av(a, n), bv(b, m);
  const double sa = detail::require_histogram(fn, "a", av);
  const double sb = detail::require_histogram(fn, "b", bv);
  detail::require_equal_mass(fn, "a", sa, "b", sb, detail::mass_tolerance<S>(opt.mass_tol));
  detail::require_finite(fn, "M", M);
  if (ws.log_u.size() != 0) {
    detail::require_size(fn, "warm_start.log_u", ws.log_u.size(), n, "the number of rows of M");
    for (Index i = 0; i < n; ++i)
      if (std::isnan(ws.log_u[i]) || ws.log_u[i] == std::numeric_limits<S>::infinity())
        detail::throw_invalid_arg(fn, "warm_start.log_u", "has a NaN or +inf entry at index " + std::to_string(i));
  }
  if (ws.log_v.size() != 0)
    detail::require_size(fn, "warm_start.log_v", ws.log_v.size(), m, "the number of columns of M");

  return detail::sinkhorn_unchecked<S>(a, b, sa, M, reg, opt, ws.log_u.size() ? &ws.log_u : nullptr);
}

}  // namespace

namespace detail {

template <class S>
SinkhornResult<S> sinkhorn_unchecked(const S* a, const S* b, double sa, MatrixCRef<S> M, S reg,
                                     const SinkhornOptions& opt, const Vector<S>* warm,
                                     SinkhornWorkspace<S>* workspace) {
  const Index n = M.rows(), m = M.cols();
  // Extremes over the finite entries: internal callers (proximal GW) pass +inf for pairs
  // whose kernel is exactly zero.
  double mmin = INFINITY, mmax = -INFINITY;
  if (workspace && workspace->known_min <= workspace->known_max) {
    mmin = workspace->known_min;
    mmax = workspace->known_max;
  } else {
    const auto x = detail::finite_extremes(M);
    mmin = x.min;
    mmax = x.max;
  }
  if (!(mmin <= mmax)) mmin = mmax = 0;
  Problem<S> P{a, b, M, n, m, sa, mmin, mmax, opt, choose_threads<S>(opt, n, m)};
  const double range = (mmax - mmin) / double(reg);
  const double kernel_limit =
      opt.kernel_range_limit > 0 ? opt.kernel_range_limit : (sizeof(S) >= 8 ? 200.0 : 30.0);

  SinkhornMethod method = opt.method;
  if (method == SinkhornMethod::Auto) {
    if (range <= kernel_limit) method = SinkhornMethod::Kernel;
    else if (range > opt.epsilon_scaling_threshold) method = SinkhornMethod::EpsilonScaling;
    else method = SinkhornMethod::Log;
  }

  Vector<S> lu0 = warm ? *warm : Vector<S>(Vector<S>::Zero(n));
  SinkhornResult<S> res;
  RunState<S> st;
  Matrix<S> K_local;  // kernel mode: exp(-(M - min M) / reg)
  Matrix<S>& K = workspace ? workspace->K : K_local;
  std::string note;
  if (method == SinkhornMethod::Kernel) {
    st = run_kernel(P, reg, warm, opt.max_iter, opt.tol, K);
    if (st.status == Status::NumericalFailure && opt.method == SinkhornMethod::Auto) {
      // Resume in the log domain from the last finite iterate, with the remaining budget.
      const int used = st.iterations;
      note = st.note + "; resumed in the log domain";
      if (!workspace) K.resize(0, 0);
      Vector<S> lu = st.log_u.allFinite() ? st.log_u : lu0;
      st = run_log(P, reg, std::move(lu), std::max(1, opt.max_iter - used), opt.tol);
      st.iterations += used;
      method = SinkhornMethod::Log;
    }
  } else if (method == SinkhornMethod::Log) {
    st = run_log(P, reg, std::move(lu0), opt.max_iter, opt.tol);
  } else {
    st = run_epsilon_scaling(P, reg, std::move(lu0));
  }
  if (!note.empty()) st.note = note + (st.note.empty() ? "" : "; " + st.note);

  res.status = st.status;
  res.method = method;
  res.iterations = st.iterations;
  res.marginal_error = st.error;
  res.log_u = std::move(st.log_u);
  res.log_v = std::move(st.log_v);
  res.f = res.log_u * reg;
  res.g = res.log_v * reg;

  Matrix<S>* plan_out = opt.compute_plan ? (workspace ? &workspace->plan : &res.plan) : nullptr;
  // A kernel-mode run that ended in kernel mode has K in hand: the plan is diag(u) K diag(v),
  // products only (the log-potential formula costs one exp per entry).
  const bool from_kernel = method == SinkhornMethod::Kernel && st.u.size() == n && K.rows() == n;
  if (from_kernel && plan_out) {
    // The plan is K scaled in place; a workspace gets its old plan storage back as the next
    // kernel scratch, so a caller iterating keeps two n x m buffers, not three.
    if (workspace) {
      plan_out->swap(K);
    } else {
      *plan_out = std::move(K);
      K.resize(0, 0);
    }
  } else if (plan_out && workspace && plan_out->size() != n * m && K.size() == n * m) {
    plan_out->swap(K);  // log mode: the kernel scratch is free, reuse its pages for the plan
  }
  const bool with_cost = !workspace || workspace->transport_cost;
  const detail::PlanSummary<S> sum =
      from_kernel ? detail::form_plan_kernel(M, plan_out ? *plan_out : K, st.u, st.v, res.log_u, res.log_v,
                                             plan_out, P.threads, with_cost)
                  : detail::form_plan(M, reg, res.log_u, res.log_v, plan_out, P.threads, with_cost);
  res.transport_cost = sum.transport_cost;
  // sum T log T = sum_i r_i log_u_i + sum_j c_j log_v_j - <T, M> / reg, zero-mass rows skipped.
  res.objective = double(reg) * sum.potential_term;

  // The plan as formed must have the marginals the iterations measured. Where the cost range
  // is beyond what S resolves at this reg (float, costs of 1e12 at reg 10: f_i - M_ij loses
  // every digit), the potentials can meet tol while the plan they give is off (found by
  // fuzzing, docs/reliability.md). So the reported error is that of the formed plan when it is
  // larger; a plan that is non-finite, misses the rows by more than 1e-3 of the mass, or
  // (converged) misses tol beyond rounding is a numerical failure. The sums come from the
  // pass that formed the plan; entries are exp(.) >= 0, so a non-finite entry shows in its row.
  if (sum.rows.size() == n && res.status != Status::NumericalFailure) {
    const double row_err = marginal_error<S>(sum.rows, Eigen::Map<const Vector<S>>(a, n), opt.norm);
    const double col_err = marginal_error<S>(sum.cols, Eigen::Map<const Vector<S>>(b, m), opt.norm);
    if (col_err > res.marginal_error || !std::isfinite(col_err)) res.marginal_error = col_err;
    std::string why;
    if (!sum.rows.allFinite()) why = "the plan formed from the potentials has non-finite entries";
    else if (!(row_err / sa <= 1e-3))  // a ratio: 1e-3 * sa underflows for tiny masses
      why = "the plan formed from the potentials misses the row marginals (error " + std::to_string(row_err) + ")";
    else if (res.status == Status::Converged &&
             !(col_err <= opt.tol * (1 + 1e-6) + 64 * double(std::numeric_limits<S>::epsilon()) * sa))
      why = "the plan formed from the potentials misses the column marginals by " + std::to_string(col_err) +
            " > tol although the iterations met tol";
    if (!why.empty()) {
      res.status = Status::NumericalFailure;
      st.note = why + ": the cost range / reg is beyond the precision of " + (sizeof(S) >= 8 ? "double" : "float") +
                (st.note.empty() ? "" : "; " + st.note);
    }
  }

  char buf[200];
  std::snprintf(buf, sizeof buf, "%s after %d iterations (%s mode), marginal error %.3g",
                std::string(to_string(res.status)).c_str(), res.iterations,
                std::string(to_string(method)).c_str(), res.marginal_error);
  res.message = buf;
  if (!st.note.empty()) res.message += "; " + st.note;
  return res;
}

template SinkhornResult<double> sinkhorn_unchecked<double>(const double*, const double*, double,
                                                           MatrixCRef<double>, double,
                                                           const SinkhornOptions&, const Vector<double>*, SinkhornWorkspace<double>*);
template SinkhornResult<float> sinkhorn_unchecked<float>(const float*, const float*, double,
                                                         MatrixCRef<float>, float,
                                                         const SinkhornOptions&, const Vector<float>*, SinkhornWorkspace<float>*);

}  // namespace detail

SinkhornResult<double> sinkhorn(VectorCRef<double> a, VectorCRef<double> b, MatrixCRef<double> M,
                                double reg, const SinkhornOptions& options,
                                const SinkhornWarmStart<double>& warm_start) {
  return solve<double>("sinkhorn", a, b, M, reg, options, warm_start);
}

SinkhornResult<float> sinkhorn(VectorCRef<float> a, VectorCRef<float> b, MatrixCRef<float> M,
                               float reg, const SinkhornOptions& options,
                               const SinkhornWarmStart<float>& warm_start) {
  return solve<float>("sinkhorn", a, b, M, reg, options, warm_start);
}

}  // namespace gwot
