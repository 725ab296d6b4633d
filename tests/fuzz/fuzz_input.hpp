// What the fuzz targets share: turning libFuzzer's bytes into solver inputs (sizes, matrices
// and vectors whose entries are drawn from both ordinary values and the hard ones: NaN, +-inf,
// denormals, huge and tiny magnitudes, negative and zero), and the checks every target makes.
//
// A target returns normally when the call succeeded and its invariants hold, or when it threw
// the library's or the app's error type; anything else (another exception, a broken invariant,
// a sanitizer report) aborts, which libFuzzer records as a crash with the input that caused it.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include "gwot/types.hpp"

namespace gwot_fuzz {

/// Aborts with a message: the fuzzer's record of a broken invariant.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// The same, printing the inputs first (dump() is called only when the invariant is broken).
template <class Dump>
void require(bool ok, const std::string& what, Dump&& dump) {
  if (!ok) {
    dump();
    fail(what);
  }
}

/// For the dumps: every digit of a matrix.
template <class E>
std::string show(const E& x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

/// One double: mostly ordinary values in [lo, hi], sometimes one of the hard ones.
inline double value(FuzzedDataProvider& in, double lo, double hi) {
  static constexpr double special[] = {
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::min(), 1e-300, 1e300, std::numeric_limits<double>::max(),
      -1.0, 0.0, -0.0, 1e-12, 1e12};
  const unsigned kind = in.ConsumeIntegralInRange<unsigned>(0, 15);
  if (kind < sizeof special / sizeof special[0] && in.ConsumeBool()) return special[kind];
  return in.ConsumeFloatingPointInRange<double>(lo, hi);
}

template <class S>
gwot::Matrix<S> matrix(FuzzedDataProvider& in, gwot::Index rows, gwot::Index cols, double lo, double hi) {
  gwot::Matrix<S> A(rows, cols);
  for (gwot::Index i = 0; i < rows; ++i)
    for (gwot::Index j = 0; j < cols; ++j) A(i, j) = S(value(in, lo, hi));
  return A;
}

/// A symmetric matrix with a zero diagonal most of the time (distance-like), else anything.
template <class S>
gwot::Matrix<S> structure(FuzzedDataProvider& in, gwot::Index n) {
  gwot::Matrix<S> A = matrix<S>(in, n, n, 0.0, 4.0);
  if (in.ConsumeBool()) {
    A = (A + A.transpose()).eval() * S(0.5);
    A.diagonal().setZero();
  }
  return A;
}

/// A weight vector: empty (uniform), a normalised random histogram, or raw fuzzed values.
template <class S>
gwot::Vector<S> weights(FuzzedDataProvider& in, gwot::Index n) {
  const unsigned kind = in.ConsumeIntegralInRange<unsigned>(0, 2);
  if (kind == 0) return gwot::Vector<S>();
  gwot::Vector<S> w(n);
  for (gwot::Index i = 0; i < n; ++i) w[i] = S(kind == 1 ? in.ConsumeFloatingPointInRange<double>(0.1, 1.0) : value(in, 0.0, 1.0));
  if (kind == 1 && n > 0) w /= w.sum();
  return w;
}

/// Uniform weights where w is empty (the solvers' convention), else w.
template <class S>
gwot::Vector<S> resolved(const gwot::Vector<S>& w, gwot::Index n) {
  return w.size() == 0 ? gwot::Vector<S>::Constant(n, S(1.0 / double(n))) : w;
}

/// |plan's row sums - a| and |column sums - b| in the L1 norm.
template <class S>
double marginal_gap(const gwot::Matrix<S>& T, const gwot::Vector<S>& a, const gwot::Vector<S>& b) {
  return (T.rowwise().sum() - a).template cast<double>().cwiseAbs().sum() +
         (T.colwise().sum().transpose() - b).template cast<double>().cwiseAbs().sum();
}

/// GWOT_FUZZ_TRACE set in the environment: the targets print each solve's summary on stderr,
/// to see where a slow input spends its time (docs/reliability.md).
inline bool tracing() {
  static const bool on = std::getenv("GWOT_FUZZ_TRACE") != nullptr;
  return on;
}

}  // namespace gwot_fuzz
