// Exact GW and fused GW by conditional gradient (Frank-Wolfe) with an exact OT oracle and the
// closed-form line search (see gwot/gromov.hpp).
//
// Per iteration: gradient from the maintained products H_s = h1 G h2^T (no matrix product),
// one network-simplex solve warm-started from the previous basis, one matrix product
// h1 Gc h2^T with the sparse OT vertex Gc, then H_s is updated incrementally. POT's cg does
// the gradient, the line search and the objective with separate products.
#include <cmath>
#include <cstdio>
#include <limits>

#include "gromov_objective.hpp"
#include "validate.hpp"

namespace gwot {
namespace {

// argmin_{x in [0, 1]} a x^2 + b x (POT's solve_1d_linesearch_quad).
double line_search_quad(double a, double b) {
  if (a > 0) return std::min(1.0, std::max(0.0, -b / (2.0 * a)));
  return a + b < 0 ? 1.0 : 0.0;
}

template <class S>
double dot_flow(const Matrix<S>& X, const std::vector<FlowEntry<S>>& flow) {
  double s = 0;
  for (const auto& e : flow) s += double(X(e.i, e.j)) * double(e.mass);
  return s;
}

template <class S>
double dot(const Matrix<S>& X, const Matrix<S>& Y) {
  return (X.template cast<double>().array() * Y.template cast<double>().array()).sum();
}

template <class S>
GromovResult<S> conditional_gradient(const char* fn, const detail::GWObjective<S>& obj,
                                     const detail::GWInputs<S>& in, const MatrixCRef<S>& G0,
                                     const GromovOptions& opt) {
  const Index n = obj.n, m = obj.m;
  const std::size_t np = obj.parts.size();
  Matrix<S> G = G0.size() ? Matrix<S>(G0) : Matrix<S>((in.p / S(in.mass)) * in.q.transpose());
  std::vector<Matrix<S>> H(np), D(np);
  Matrix<S> tmp, grad;
  for (std::size_t s = 0; s < np; ++s) obj.parts[s].product(G, H[s], tmp);

  EmdOptions eo = opt.emd;
  eo.dense_plan = false;
  EmdSolver<S> oracle(in.p, in.q, eo);

  GromovResult<S> res;
  double f = obj.value(G, H[0]);
  if (opt.record_history) res.history.push_back(f);
  int emd_not_optimal = 0;
  res.status = Status::MaxIterations;
  for (int it = 1; it <= opt.max_iter; ++it) {
    obj.gradient(H, grad);
    if (!opt.warm_start_emd) oracle.reset();
    EmdResult<S> lp = oracle.solve(grad);
    res.inner_iterations += lp.iterations;
    if (!lp.optimal()) ++emd_not_optimal;
    res.u = std::move(lp.u);
    res.v = std::move(lp.v);
    // D_s = h1 (Gc - G) h2^T
    for (std::size_t s = 0; s < np; ++s) {
      obj.parts[s].product_flow(lp.flow, D[s], tmp);
      D[s] -= H[s];
    }
    // f(G + x dG) = f(G) + b x + a x^2 on the true objective (part 0).
    const auto& P0 = obj.parts[0];
    const Vector<double> dr = -(G.rowwise().sum().template cast<double>()) ;
    const Vector<double> dc = -(G.colwise().sum().transpose().template cast<double>());
    Vector<double> rGc = Vector<double>::Zero(n), cGc = Vector<double>::Zero(m);
    for (const auto& e : lp.flow) {
      rGc[e.i] += double(e.mass);
      cGc[e.j] += double(e.mass);
    }
    const double const_dG = P0.c1.template cast<double>().dot(rGc + dr) + P0.c2.template cast<double>().dot(cGc + dc);
    const double D0_dG = dot_flow(D[0], lp.flow) - dot(D[0], G);
    const double H0_dG = dot_flow(H[0], lp.flow) - dot(H[0], G);
    const double D0_G = dot(D[0], G);
    double lin_dG = 0;
    if (obj.M.size()) lin_dG = (1.0 - obj.alpha) * (dot_flow(obj.M, lp.flow) - dot(obj.M, G));
    const double a = -obj.alpha * D0_dG;
    const double b = lin_dG + obj.alpha * (const_dG - H0_dG - D0_G);
    const double x = line_search_quad(a, b);
    // G <- G + x (Gc - G), H_s <- H_s + x D_s
    if (x > 0) {
      G *= S(1.0 - x);
      for (const auto& e : lp.flow) G(e.i, e.j) += S(x) * e.mass;
      for (std::size_t s = 0; s < np; ++s) H[s] += S(x) * D[s];
    }
    const double f_new = obj.value(G, H[0]);
    if (opt.record_history) res.history.push_back(f_new);
    const double abs_delta = std::abs(f_new - f);
    const double rel_delta = f_new != 0 ? abs_delta / std::abs(f_new) : (abs_delta == 0 ? 0.0 : INFINITY);
    f = f_new;
    res.iterations = it;
    res.final_error = rel_delta;
    if (!std::isfinite(f)) {
      res.status = Status::NumericalFailure;
      break;
    }
    if (rel_delta < opt.tol_rel || abs_delta < opt.tol_abs) {
      res.status = Status::Converged;
      break;
    }
  }
  // Recompute the products from scratch once so the reported value carries no drift from the
  // incremental updates.
  obj.parts[0].product(G, H[0], tmp);
  res.gw_part = obj.gw_term(G, H[0]);
  res.linear_part = obj.linear_term(G);
  res.value = obj.M.size() ? (1.0 - obj.alpha) * res.linear_part + obj.alpha * res.gw_part : res.gw_part;
  res.plan = std::move(G);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %s after %d conditional-gradient iterations, value %.10g, relative change %.3g",
                fn, std::string(to_string(res.status)).c_str(), res.iterations, res.value, res.final_error);
  res.message = buf;
  if (emd_not_optimal)
    res.message += "; " + std::to_string(emd_not_optimal) +
                   " exact OT sub-problems hit emd.max_iter before optimality (increase it)";
  return res;
}

template <class S>
GromovResult<S> dense_cg(const char* fn, MatrixCRef<S> C1, MatrixCRef<S> C2, VectorCRef<S> p,
                         VectorCRef<S> q, const MatrixCRef<S>* M, double alpha, const GromovOptions& opt,
                         MatrixCRef<S> G0) {
  opt.validate();
  const auto in = detail::check_dense_inputs(fn, C1, C2, p, q, opt.loss, opt.mass_tol);
  if (M) detail::check_fused(fn, *M, in.p.size(), in.q.size(), alpha);
  detail::check_start_plan(fn, G0, in, true, std::max(opt.mass_tol, 1e-8));
  const auto obj = detail::make_objective(in, opt.loss, opt.symmetry, M, alpha);
  return conditional_gradient(fn, obj, in, G0, opt);
}

template <class S>
GromovResult<S> sparse_cg(const char* fn, const SparseMatrix<S>& C1, const SparseMatrix<S>& C2,
                          VectorCRef<S> p, VectorCRef<S> q, const GromovOptions& opt, MatrixCRef<S> G0) {
  opt.validate();
  if (opt.loss != GWLoss::Square)
    detail::throw_invalid(fn, "sparse structure matrices support the square loss only (KL needs log C2, which is dense)");
  const auto in = detail::check_sparse_inputs(fn, C1, C2, p, q, opt.mass_tol);
  detail::check_start_plan(fn, G0, in, true, std::max(opt.mass_tol, 1e-8));
  const auto obj = detail::make_objective<S>(in, opt.loss, opt.symmetry, nullptr, 1.0);
  return conditional_gradient(fn, obj, in, G0, opt);
}

}  // namespace

GromovResult<double> gromov_wasserstein(MatrixCRef<double> C1, MatrixCRef<double> C2, VectorCRef<double> p,
                                        VectorCRef<double> q, const GromovOptions& o, MatrixCRef<double> G0) {
  return dense_cg<double>("gromov_wasserstein", C1, C2, p, q, nullptr, 1.0, o, G0);
}
GromovResult<float> gromov_wasserstein(MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p,
                                       VectorCRef<float> q, const GromovOptions& o, MatrixCRef<float> G0) {
  return dense_cg<float>("gromov_wasserstein", C1, C2, p, q, nullptr, 1.0, o, G0);
}
GromovResult<double> fused_gromov_wasserstein(MatrixCRef<double> M, MatrixCRef<double> C1, MatrixCRef<double> C2,
                                              VectorCRef<double> p, VectorCRef<double> q, double alpha,
                                              const GromovOptions& o, MatrixCRef<double> G0) {
  return dense_cg<double>("fused_gromov_wasserstein", C1, C2, p, q, &M, alpha, o, G0);
}
GromovResult<float> fused_gromov_wasserstein(MatrixCRef<float> M, MatrixCRef<float> C1, MatrixCRef<float> C2,
                                             VectorCRef<float> p, VectorCRef<float> q, double alpha,
                                             const GromovOptions& o, MatrixCRef<float> G0) {
  return dense_cg<float>("fused_gromov_wasserstein", C1, C2, p, q, &M, alpha, o, G0);
}
GromovResult<double> gromov_wasserstein(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                                        VectorCRef<double> p, VectorCRef<double> q, const GromovOptions& o,
                                        MatrixCRef<double> G0) {
  return sparse_cg<double>("gromov_wasserstein", C1, C2, p, q, o, G0);
}
GromovResult<float> gromov_wasserstein(const SparseMatrix<float>& C1, const SparseMatrix<float>& C2,
                                       VectorCRef<float> p, VectorCRef<float> q, const GromovOptions& o,
                                       MatrixCRef<float> G0) {
  return sparse_cg<float>("gromov_wasserstein", C1, C2, p, q, o, G0);
}

}  // namespace gwot
