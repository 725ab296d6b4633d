// Front end of linear_sum_assignment: validation, normalisation to "minimise, nr <= nc,
// +inf forbidden", dispatch to one of the solvers of assignment_impl.hpp, and assembly of
// the result in the caller's orientation and sense.
#include "gwot/assignment.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "assignment_impl.hpp"
#include "validate.hpp"

namespace gwot {

namespace {

std::string shape_string(Index nr, Index nc) {
  return std::to_string(nr) + " x " + std::to_string(nc);
}

std::string format_double(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// Counts the entries that are not finite; vectorisable, so the common all-finite case costs
/// one streaming pass.
template <class Scalar>
Index count_nonfinite(const MatrixCRef<Scalar>& c) {
  constexpr Scalar big = std::numeric_limits<Scalar>::max();
  Index bad = 0;
  for (Index i = 0; i < c.rows(); ++i) {
    const Scalar* r = c.data() + i * c.outerStride();
    const Index n = c.cols();
    Index row_bad = 0;
#pragma omp simd reduction(+ : row_bad)
    for (Index j = 0; j < n; ++j) row_bad += !(std::abs(r[j]) <= big);
    bad += row_bad;
  }
  return bad;
}

/// Rejects NaN and the infinity that does not mean "forbidden" (-inf when minimising, +inf
/// when maximising).
template <class Scalar>
void check_entries(const char* fn, const MatrixCRef<Scalar>& c, bool maximize) {
  for (Index i = 0; i < c.rows(); ++i)
    for (Index j = 0; j < c.cols(); ++j) {
      const Scalar x = c(i, j);
      if (std::isnan(x))
        detail::throw_invalid_arg(fn, "cost", "has a NaN entry at " + detail::describe_index(i, j));
      if (std::isinf(x) && ((x > 0) == maximize))
        detail::throw_invalid_arg(
            fn, "cost",
            std::string("has a ") + (x > 0 ? "+inf" : "-inf") + " entry at " +
                detail::describe_index(i, j) +
                (maximize ? " (when maximising only -inf, a forbidden pair, is allowed)"
                          : " (when minimising only +inf, a forbidden pair, is allowed)"));
    }
}

template <class Scalar>
AssignmentResult solve(const char* fn, const MatrixCRef<Scalar>& cost,
                       const AssignmentOptions& options) {
  detail::validate_options(fn, options);

  const Index nr = cost.rows(), nc = cost.cols();
  const bool maximize = options.maximize;
  const Index nonfinite = count_nonfinite(cost);
  if (nonfinite > 0) check_entries(fn, cost, maximize);
  const bool has_forbidden = nonfinite > 0;

  AssignmentAlgorithm algo = options.algorithm;
  if (algo == AssignmentAlgorithm::Auto)
    algo = (nr == nc && !has_forbidden) ? AssignmentAlgorithm::JonkerVolgenant
                                        : AssignmentAlgorithm::ShortestAugmentingPath;
  if (algo == AssignmentAlgorithm::JonkerVolgenant) {
    if (nr != nc)
      detail::throw_invalid(fn, "option 'algorithm' is jonker_volgenant, which needs a square "
                                "matrix, but argument 'cost' is " +
                                    shape_string(nr, nc) +
                                    " (use shortest_augmenting_path, hungarian or auto)");
    if (has_forbidden)
      detail::throw_invalid(fn, "option 'algorithm' is jonker_volgenant, which needs finite "
                                "entries, but argument 'cost' has " +
                                    std::to_string(nonfinite) +
                                    " infinite (forbidden) entries (use "
                                    "shortest_augmenting_path, hungarian or auto)");
  }

  AssignmentResult res;
  res.algorithm = algo;
  res.row_to_col = Indices::Constant(nr, -1);
  res.col_to_row = Indices::Constant(nc, -1);

  if (nr == 0 || nc == 0) {
    res.status = Status::Optimal;
    res.cost = 0.0;
    res.u = Vector<double>::Zero(nr);
    res.v = Vector<double>::Zero(nc);
    res.message = "optimal: " + shape_string(nr, nc) + ", empty matching, cost 0";
    return res;
  }

  // Normalised problem: minimise, rows <= cols, row-major with leading dimension ld.
  const bool transpose = nr > nc;
  const Index m = transpose ? nc : nr;  // normalised rows
  const Index n = transpose ? nr : nc;  // normalised cols
  Matrix<double> work;
  const double* data = nullptr;
  Index ld = 0;
  if constexpr (std::is_same_v<Scalar, double>) {
    if (!transpose && !maximize) {
      data = cost.data();
      ld = cost.outerStride();
    }
  }
  if (data == nullptr) {
    work.resize(m, n);
    const double sign = maximize ? -1.0 : 1.0;
    if (transpose) {
      for (Index i = 0; i < nr; ++i)
        for (Index j = 0; j < nc; ++j) work(j, i) = sign * double(cost(i, j));
    } else {
      for (Index i = 0; i < nr; ++i)
        for (Index j = 0; j < nc; ++j) work(i, j) = sign * double(cost(i, j));
    }
    data = work.data();
    ld = n;
  }

  Indices r2c(m), c2r(n);
  Vector<double> u(m), v(n);
  bool ok = false;
  switch (algo) {
    case AssignmentAlgorithm::JonkerVolgenant:
      ok = detail::lsa_jonker_volgenant(data, m, ld, r2c.data(), c2r.data(), u.data(), v.data());
      break;
    case AssignmentAlgorithm::ShortestAugmentingPath:
      ok = detail::lsa_shortest_augmenting_path(data, m, n, ld, r2c.data(), c2r.data(), u.data(),
                                                v.data());
      break;
    case AssignmentAlgorithm::Hungarian:
      ok = detail::lsa_hungarian(data, m, n, ld, r2c.data(), c2r.data(), u.data(), v.data());
      break;
    case AssignmentAlgorithm::Auto: break;  // resolved above
  }

  if (!ok) {
    res.status = Status::Infeasible;
    res.cost = maximize ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity();
    res.message = "infeasible: " + shape_string(nr, nc) + " matrix, no matching of all " +
                  std::to_string(m) + (transpose ? " columns" : " rows") +
                  " through allowed entries (" + (maximize ? "-inf" : "+inf") +
                  " marks a forbidden pair)";
    return res;
  }

  if (transpose) {
    res.row_to_col = c2r;
    res.col_to_row = r2c;
    res.u = v;
    res.v = u;
  } else {
    res.row_to_col = r2c;
    res.col_to_row = c2r;
    res.u = u;
    res.v = v;
  }
  if (maximize) {
    res.u = -res.u;
    res.v = -res.v;
  }
  double total = 0.0;
  for (Index i = 0; i < nr; ++i) {
    const Index j = res.row_to_col[i];
    if (j >= 0) total += double(cost(i, j));
  }
  res.cost = total;
  res.status = Status::Optimal;
  res.message = "optimal: " + shape_string(nr, nc) + ", " + std::string(to_string(algo)) + ", cost " +
                format_double(total);
  return res;
}

}  // namespace

bool AssignmentOptions::is_valid(std::string* why) const {
  if (to_string(algorithm) == "unknown") {
    if (why)
      *why = "option 'algorithm' has the invalid value " + std::to_string(int(algorithm)) +
             " (expected auto, jonker_volgenant, shortest_augmenting_path or hungarian)";
    return false;
  }
  return true;
}

void AssignmentOptions::validate() const { detail::validate_options("AssignmentOptions", *this); }

std::vector<std::pair<Index, Index>> AssignmentResult::pairs() const {
  std::vector<std::pair<Index, Index>> out;
  if (status != Status::Optimal) return out;
  for (Index i = 0; i < row_to_col.size(); ++i)
    if (row_to_col[i] >= 0) out.emplace_back(i, row_to_col[i]);
  return out;
}

AssignmentResult linear_sum_assignment(MatrixCRef<double> cost, const AssignmentOptions& options) {
  return solve<double>("linear_sum_assignment", cost, options);
}

AssignmentResult linear_sum_assignment(MatrixCRef<float> cost, const AssignmentOptions& options) {
  return solve<float>("linear_sum_assignment", cost, options);
}

AssignmentResult hungarian(MatrixCRef<double> cost, bool maximize) {
  AssignmentOptions o;
  o.maximize = maximize;
  o.algorithm = AssignmentAlgorithm::Hungarian;
  return solve<double>("hungarian", cost, o);
}

AssignmentResult hungarian(MatrixCRef<float> cost, bool maximize) {
  AssignmentOptions o;
  o.maximize = maximize;
  o.algorithm = AssignmentAlgorithm::Hungarian;
  return solve<float>("hungarian", cost, o);
}

}  // namespace gwot
