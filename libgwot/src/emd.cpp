// Exact optimal transport (earth mover's distance) front end: input checks, zero-mass
// entries, warm starts and result assembly around the network simplex of network_simplex.hpp.
#include "gwot/emd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "network_simplex.hpp"
#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool EmdOptions::is_valid(std::string* why) const {
  return detail::option_at_least(why, "max_iter", max_iter, 0, "0 = no limit") &&
         detail::option_finite_nonnegative(why, "mass_tol", mass_tol);
}

void EmdOptions::validate() const { detail::validate_options("EmdOptions", *this); }

namespace {

// State of one exact OT problem with fixed histograms (the basis is kept between solves).
template <class Scalar>
struct EmdCore {
  EmdOptions opt;
  // Histograms as given (empty = uniform over the rows / columns of M).
  Vector<double> a_given, b_given;
  // The current problem: sizes, histograms, the entries kept (non-zero mass).
  Index n = -1, m = -1;
  Vector<double> a, b;
  double sa = 0, sb = 0;
  std::vector<Index> rows, cols;
  bool dropped = false;
  bool cold = true;
  detail::NetworkSimplex ns;
  Matrix<Scalar> compact;  // M restricted to the kept rows and columns, when some are dropped

  EmdCore(const char* fn, VectorCRef<Scalar> a_in, VectorCRef<Scalar> b_in, const EmdOptions& o)
      : opt(o) {
    opt.validate();
    a_given = a_in.template cast<double>();
    b_given = b_in.template cast<double>();
    double s_a = 0, s_b = 0;
    if (a_given.size()) s_a = detail::require_histogram(fn, "a", a_given);
    if (b_given.size()) s_b = detail::require_histogram(fn, "b", b_given);
    if (a_given.size() && b_given.size())
      detail::require_equal_mass(fn, "a", s_a, "b", s_b, detail::mass_tolerance<Scalar>(opt.mass_tol));
  }

  // Sets up the problem for an n x m cost matrix (a no-op when the sizes did not change).
  void configure(const char* fn, Index rows_M, Index cols_M) {
    if (rows_M == 0 || cols_M == 0)
      detail::throw_invalid_arg(fn, "M", "is empty (" + std::to_string(rows_M) + " x " +
                                             std::to_string(cols_M) + ")");
    if (a_given.size()) detail::require_size(fn, "a", a_given.size(), rows_M, "the number of rows of M");
    if (b_given.size()) detail::require_size(fn, "b", b_given.size(), cols_M, "the number of columns of M");
    if (rows_M == n && cols_M == m) return;
    n = rows_M;
    m = cols_M;
    a = a_given.size() ? a_given : Vector<double>(Vector<double>::Constant(n, 1.0 / double(n)));
    b = b_given.size() ? b_given : Vector<double>(Vector<double>::Constant(m, 1.0 / double(m)));
    sa = a.sum();
    sb = b.sum();
    detail::require_equal_mass(fn, "a", sa, "b", sb, detail::mass_tolerance<Scalar>(opt.mass_tol));
    rows.clear();
    cols.clear();
    for (Index i = 0; i < n; ++i)
      if (a[i] > 0) rows.push_back(i);
    for (Index j = 0; j < m; ++j)
      if (b[j] > 0) cols.push_back(j);
    dropped = Index(rows.size()) != n || Index(cols.size()) != m;
    // Masses as double; b is rescaled to the total of a so that the simplex sees a balanced
    // problem (the difference is within mass_tol).
    std::vector<double> ak(rows.size()), bk(cols.size());
    for (size_t r = 0; r < rows.size(); ++r) ak[r] = a[rows[r]];
    const double scale_b = sa / sb;
    for (size_t c = 0; c < cols.size(); ++c) bk[c] = b[cols[c]] * scale_b;
    ns.reset(ak.data(), Index(ak.size()), bk.data(), Index(bk.size()));
    cold = true;
  }

  EmdResult<Scalar> solve(const char* fn, MatrixCRef<Scalar> M) {
    configure(fn, M.rows(), M.cols());
    detail::require_finite(fn, "M", M);
    // The potentials are sums and differences of costs along the basis tree: costs beyond 1e300
    // would overflow them to +-inf (found by fuzzing), so they are refused by name instead.
    for (Index j = 0; j < M.cols(); ++j)
      for (Index i = 0; i < M.rows(); ++i)
        if (std::abs(double(M(i, j))) > 1e300)
          detail::throw_invalid_arg(fn, "M", "has an entry of magnitude " + std::to_string(std::abs(double(M(i, j)))) +
                                                 " at " + detail::describe_index(i, j) +
                                                 ", beyond 1e300 (the simplex's potentials would overflow)");
    const Index nk = Index(rows.size()), mk = Index(cols.size());
    const Scalar* data = M.data();
    Index ld = M.outerStride();
    if (dropped) {
      compact.resize(nk, mk);
      for (Index r = 0; r < nk; ++r)
        for (Index c = 0; c < mk; ++c) compact(r, c) = M(rows[r], cols[c]);
      data = compact.data();
      ld = mk;
    }
    if (cold) ns.drop_basis();
    cold = false;
    const auto outcome = ns.solve(data, ld, opt.max_iter);

    EmdResult<Scalar> res;
    res.status = outcome == detail::NetworkSimplex::Outcome::Optimal ? Status::Optimal
                                                                       : Status::MaxIterations;
    res.iterations = ns.pivots();
    res.flow.reserve(size_t(nk + mk));
    double cost = 0.0;
    ns.for_each_basic_arc([&](Index r, Index c, double f) {
      if (f > 0) {
        const Index i = rows[r], j = cols[c];
        res.flow.push_back({i, j, Scalar(f)});
        cost += f * double(M(i, j));
      }
    });
    std::sort(res.flow.begin(), res.flow.end(), [](const FlowEntry<Scalar>& x, const FlowEntry<Scalar>& y) {
      return x.i != y.i ? x.i < y.i : x.j < y.j;
    });
    res.cost = cost;
    if (opt.dense_plan) {
      res.plan = Matrix<Scalar>::Zero(n, m);
      for (const auto& e : res.flow) res.plan(e.i, e.j) = e.mass;
    }

    // Duals: u_i = -pi_i, v_j = pi_{n+j}; rows and columns of zero mass get the c-transform
    // (u_i = min_j M_ij - v_j, then v_j = min_i M_ij - u_i), which keeps the duals feasible
    // and does not change a . u + b . v.
    const std::vector<double>& pi = ns.potentials();
    Vector<double> u(n), v(m);
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<char> keep_row(size_t(n), 0), keep_col(size_t(m), 0);
    for (Index r = 0; r < nk; ++r) {
      u[rows[r]] = -pi[size_t(r)];
      keep_row[size_t(rows[r])] = 1;
    }
    for (Index c = 0; c < mk; ++c) {
      v[cols[c]] = pi[size_t(nk + c)];
      keep_col[size_t(cols[c])] = 1;
    }
    if (dropped) {
      for (Index i = 0; i < n; ++i) {
        if (keep_row[size_t(i)]) continue;
        double best = inf;
        for (Index c = 0; c < mk; ++c) best = std::min(best, double(M(i, cols[c])) - v[cols[c]]);
        u[i] = best;
      }
      for (Index j = 0; j < m; ++j) {
        if (keep_col[size_t(j)]) continue;
        double best = inf;
        for (Index i = 0; i < n; ++i) best = std::min(best, double(M(i, j)) - u[i]);
        v[j] = best;
      }
    }
    if (opt.center_dual) {
      const double c = (b.dot(v) - a.dot(u)) / (sa + sb);
      u.array() += c;
      v.array() -= c;
    }
    res.u = u.template cast<Scalar>();
    res.v = v.template cast<Scalar>();

    char buf[256];
    if (res.status == Status::Optimal)
      std::snprintf(buf, sizeof buf, "optimal after %lld pivots (%lld x %lld), cost %.10g",
                    static_cast<long long>(res.iterations), static_cast<long long>(n),
                    static_cast<long long>(m), cost);
    else
      std::snprintf(buf, sizeof buf,
                    "max_iter reached before optimality; increase max_iter (%lld pivots; the "
                    "plan is feasible, cost %.10g)",
                    static_cast<long long>(res.iterations), cost);
    res.message = buf;
    return res;
  }
};

}  // namespace

template <class Scalar>
struct EmdSolver<Scalar>::Impl : EmdCore<Scalar> {
  using EmdCore<Scalar>::EmdCore;
};

template <class Scalar>
EmdSolver<Scalar>::EmdSolver(VectorCRef<Scalar> a, VectorCRef<Scalar> b, const EmdOptions& options)
    : impl_(std::make_unique<Impl>("EmdSolver", a, b, options)) {}

template <class Scalar>
EmdSolver<Scalar>::~EmdSolver() = default;
template <class Scalar>
EmdSolver<Scalar>::EmdSolver(EmdSolver&&) noexcept = default;
template <class Scalar>
EmdSolver<Scalar>& EmdSolver<Scalar>::operator=(EmdSolver&&) noexcept = default;

template <class Scalar>
EmdResult<Scalar> EmdSolver<Scalar>::solve(MatrixCRef<Scalar> M) {
  return impl_->solve("EmdSolver::solve", M);
}

template <class Scalar>
void EmdSolver<Scalar>::reset() {
  impl_->cold = true;
}

template class EmdSolver<double>;
template class EmdSolver<float>;

namespace {
template <class S>
EmdResult<S> emd_once(VectorCRef<S> a, VectorCRef<S> b, MatrixCRef<S> M, const EmdOptions& options) {
  EmdCore<S> impl("emd", a, b, options);
  return impl.solve("emd", M);
}
}  // namespace

EmdResult<double> emd(VectorCRef<double> a, VectorCRef<double> b, MatrixCRef<double> M,
                      const EmdOptions& options) {
  return emd_once<double>(a, b, M, options);
}

EmdResult<float> emd(VectorCRef<float> a, VectorCRef<float> b, MatrixCRef<float> M,
                     const EmdOptions& options) {
  return emd_once<float>(a, b, M, options);
}

}  // namespace gwot
