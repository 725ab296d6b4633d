// emd_1d and wasserstein_1d (emd_1d.hpp): the monotone coupling of sorted supports.
#include "gwot/emd_1d.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

namespace {

bool metric_on_the_line(Metric m) {
  return m == Metric::SqEuclidean || m == Metric::Euclidean || m == Metric::Cityblock ||
         m == Metric::Chebyshev || m == Metric::Minkowski;
}

double ground_cost(const Emd1dOptions& o, double x, double y) {
  const double d = std::abs(x - y);
  switch (o.metric) {
    case Metric::SqEuclidean: return d * d;
    case Metric::Minkowski: return o.p == 1.0 ? d : std::pow(d, o.p);
    default: return d;  // Euclidean, Cityblock, Chebyshev
  }
}

/// A sample sorted: values non-decreasing (ties in input order), their input positions, and
/// their weights in that order, each contiguous for the sweeps below.
struct SortedSample {
  std::vector<double> x, w;
  std::vector<Index> at;
};

template <class S>
SortedSample sort_sample(VectorCRef<S> x, const Vector<double>& w, bool require_sort) {
  const auto n = static_cast<std::size_t>(x.size());
  std::vector<std::pair<double, Index>> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = {double(x[Index(k)]), Index(k)};
  // Pairs compare by value, then position: the order of a stable sort, at std::sort's speed.
  if (require_sort) std::sort(v.begin(), v.end());
  SortedSample s;
  s.x.resize(n);
  s.w.resize(n);
  s.at.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    s.x[k] = v[k].first;
    s.at[k] = v[k].second;
    s.w[k] = w[v[k].second];
  }
  return s;
}

/// One side of a 1-D problem: finite points, and their weights (given or uniform) in double.
template <class S>
Vector<double> checked_weights(const char* fn, const char* x_name, const char* w_name,
                               VectorCRef<S> x, VectorCRef<S> w, double* total) {
  if (x.size() == 0) detail::throw_invalid_arg(fn, x_name, "has no points");
  detail::require_finite(fn, x_name, x);
  if (w.size() == 0) {
    *total = 1.0;
    return Vector<double>::Constant(x.size(), 1.0 / double(x.size()));
  }
  const std::string what = std::string("the length of ") + x_name;
  detail::require_size(fn, w_name, w.size(), x.size(), what.c_str());
  *total = detail::require_histogram(fn, w_name, w);
  return w.template cast<double>();
}

/// The north-west corner sweep over two sorted samples; emit(i, j, mass, cost) for each step.
/// At the last target point every remaining source mass goes there, so rounding in the totals
/// never leaves mass behind.
template <class Emit>
double monotone_coupling(const SortedSample& sa, const SortedSample& sb, const Emd1dOptions& o, Emit&& emit) {
  const std::size_t n = sa.x.size(), m = sb.x.size();
  std::size_t i = 0, j = 0;
  double wi = sa.w[0], wj = sb.w[0], cost = 0;
  while (true) {
    const double c = ground_cost(o, sa.x[i], sb.x[j]);
    const bool source_done = wi < wj || j == m - 1;
    const double mass = source_done ? wi : wj;
    cost += c * mass;
    emit(i, j, mass);
    if (source_done) {
      if (++i == n) break;
      wj -= wi;
      wi = sa.w[i];
    } else {
      if (++j == m) break;
      wi -= wj;
      wj = sb.w[j];
    }
  }
  return cost;
}

template <class S>
std::pair<SortedSample, SortedSample> prepare_1d(const char* fn, VectorCRef<S> x_a, VectorCRef<S> x_b,
                                                 VectorCRef<S> a_in, VectorCRef<S> b_in, const Emd1dOptions& o) {
  o.validate();
  double sa = 0, sb = 0;
  const Vector<double> a = checked_weights<S>(fn, "x_a", "a", x_a, a_in, &sa);
  const Vector<double> b = checked_weights<S>(fn, "x_b", "b", x_b, b_in, &sb);
  detail::require_equal_mass(fn, "a", sa, "b", sb, detail::mass_tolerance<S>(o.mass_tol));
  return {sort_sample<S>(x_a, a, true), sort_sample<S>(x_b, b, true)};
}

template <class S>
Emd1dResult<S> solve_1d(VectorCRef<S> x_a, VectorCRef<S> x_b, VectorCRef<S> a_in, VectorCRef<S> b_in,
                        const Emd1dOptions& o) {
  const auto samples = prepare_1d<S>("emd_1d", x_a, x_b, a_in, b_in, o);
  const auto& sa = samples.first;  // not structured bindings: the lambda below uses them (clang 14)
  const auto& sb = samples.second;
  Emd1dResult<S> r;
  r.flow.reserve(sa.x.size() + sb.x.size() - 1);
  r.cost = monotone_coupling(sa, sb, o, [&](std::size_t i, std::size_t j, double mass) {
    if (mass > 0) r.flow.push_back({sa.at[i], sb.at[j], S(mass)});
  });
  if (o.dense_plan) {
    r.plan = Matrix<S>::Zero(x_a.size(), x_b.size());
    for (const auto& e : r.flow) r.plan(e.i, e.j) += e.mass;
  }
  r.message = "monotone coupling of the sorted supports";
  return r;
}

template <class S>
double wasserstein(VectorCRef<S> u, VectorCRef<S> v, VectorCRef<S> uw_in, VectorCRef<S> vw_in, double p,
                   bool require_sort, double mass_tol) {
  const char* fn = "wasserstein_1d";
  if (!(p >= 1 && std::isfinite(p))) detail::throw_invalid_arg(fn, "p", "must be finite and >= 1");
  if (!(mass_tol >= 0 && std::isfinite(mass_tol))) detail::throw_invalid_arg(fn, "mass_tol", "must be finite and >= 0");
  double su = 0, sv = 0;
  const Vector<double> uw = checked_weights<S>(fn, "u_values", "u_weights", u, uw_in, &su);
  const Vector<double> vw = checked_weights<S>(fn, "v_values", "v_weights", v, vw_in, &sv);
  detail::require_equal_mass(fn, "u_weights", su, "v_weights", sv, detail::mass_tolerance<S>(mass_tol));
  if (!require_sort)
    for (const auto& [name, x] : {std::pair<const char*, VectorCRef<S>>{"u_values", u}, {"v_values", v}})
      for (Index k = 1; k < x.size(); ++k)
        if (x[k] < x[k - 1])
          detail::throw_invalid_arg(fn, name, "is not sorted (entry " + std::to_string(k) +
                                                  " is smaller than entry " + std::to_string(k - 1) +
                                                  "); pass require_sort = true");
  const SortedSample su_ = sort_sample<S>(u, uw, require_sort), sv_ = sort_sample<S>(v, vw, require_sort);
  const std::size_t n = su_.x.size(), m = sv_.x.size();
  // Walk the merged cumulative weights: on each piece (q_prev, q] the quantile functions
  // are the values at the first index whose cumulative weight reaches q.
  std::size_t iu = 0, iv = 0, ku = 0, kv = 0;  // quantile positions; next cumulative weight to merge
  double cu = su_.w[0], cv = sv_.w[0];         // cumulative weights at positions iu, iv
  double next_u = cu, next_v = cv;             // the cumulative weights at ku, kv
  double q_prev = 0, total = 0;
  while (ku < n || kv < m) {
    double q;
    if (kv >= m || (ku < n && next_u <= next_v)) {
      q = next_u;
      if (++ku < n) next_u += su_.w[ku];
    } else {
      q = next_v;
      if (++kv < m) next_v += sv_.w[kv];
    }
    while (iu < n - 1 && cu < q) cu += su_.w[++iu];
    while (iv < m - 1 && cv < q) cv += sv_.w[++iv];
    const double d = std::abs(su_.x[iu] - sv_.x[iv]);
    total += (q - q_prev) * (p == 1.0 ? d : std::pow(d, p));
    q_prev = q;
  }
  return total;
}

}  // namespace

bool Emd1dOptions::is_valid(std::string* why) const {
  if (!metric_on_the_line(metric))
    return detail::invalid_option(why, "metric '" + std::string(to_string(metric)) +
                                           "' has no meaning on the line (use sqeuclidean, euclidean, "
                                           "cityblock, chebyshev or minkowski)");
  if (!(p >= 1 && std::isfinite(p))) return detail::invalid_option(why, "p must be finite and >= 1");
  return detail::option_finite_nonnegative(why, "mass_tol", mass_tol);
}

void Emd1dOptions::validate() const { detail::validate_options("Emd1dOptions", *this); }

Emd1dResult<double> emd_1d(VectorCRef<double> x_a, VectorCRef<double> x_b, VectorCRef<double> a,
                           VectorCRef<double> b, const Emd1dOptions& options) {
  return solve_1d<double>(x_a, x_b, a, b, options);
}
Emd1dResult<float> emd_1d(VectorCRef<float> x_a, VectorCRef<float> x_b, VectorCRef<float> a,
                          VectorCRef<float> b, const Emd1dOptions& options) {
  return solve_1d<float>(x_a, x_b, a, b, options);
}

double emd2_1d(VectorCRef<double> x_a, VectorCRef<double> x_b, VectorCRef<double> a,
               VectorCRef<double> b, const Emd1dOptions& options) {
  const auto [sa, sb] = prepare_1d<double>("emd2_1d", x_a, x_b, a, b, options);
  return monotone_coupling(sa, sb, options, [](std::size_t, std::size_t, double) {});
}
double emd2_1d(VectorCRef<float> x_a, VectorCRef<float> x_b, VectorCRef<float> a,
               VectorCRef<float> b, const Emd1dOptions& options) {
  const auto [sa, sb] = prepare_1d<float>("emd2_1d", x_a, x_b, a, b, options);
  return monotone_coupling(sa, sb, options, [](std::size_t, std::size_t, double) {});
}

double wasserstein_1d(VectorCRef<double> u, VectorCRef<double> v, VectorCRef<double> uw,
                      VectorCRef<double> vw, double p, bool require_sort, double mass_tol) {
  return wasserstein<double>(u, v, uw, vw, p, require_sort, mass_tol);
}
double wasserstein_1d(VectorCRef<float> u, VectorCRef<float> v, VectorCRef<float> uw,
                      VectorCRef<float> vw, double p, bool require_sort, double mass_tol) {
  return wasserstein<float>(u, v, uw, vw, p, require_sort, mass_tol);
}

}  // namespace gwot
