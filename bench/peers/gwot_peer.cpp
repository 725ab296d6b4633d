// gwot_peer: command-line driver for the side-by-side peer benchmarks (bench/peers/run_peers.py).
//
// The harness writes each problem as raw little-endian binary files (row-major float64 or
// float32, no header) and passes the shapes on the command line. The driver loads them, runs
// the requested gwot solver once as a warm-up and then `reps` timed times (std::chrono::
// steady_clock around the solver call only: file I/O is not timed), prints ONE JSON line on
// stdout with the minimum and median wall time and the solver's outputs, and writes the
// result array (Sinkhorn plan, or the assignment) to the given output path so the harness can
// check agreement with the peer.
//
//   gwot_peer sinkhorn --n N --m M --dtype f64|f32 [--a FILE] [--b FILE] --M FILE --reg R
//                      --method kernel|log|epsilon_scaling|auto --max-iter K --tol T
//                      --reps R --out-plan FILE [--check-every C] [--threads P]
//   gwot_peer lsa --n N --m M --cost FILE --reps R [--maximize] --out FILE
//                 [--dtype f64|f32] [--algorithm auto|jv|sap|hungarian]
//
// Exit status: 0 when the solver ran (whatever its Status, which is reported in the JSON),
// 2 for a usage error, 1 for an I/O error or an input gwot rejected.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gwot/assignment.hpp"
#include "gwot/error.hpp"
#include "gwot/sinkhorn.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace {

static_assert(std::endian::native == std::endian::little,
              "gwot_peer reads and writes little-endian files and assumes a little-endian host");

constexpr const char* kUsage = R"(usage:
  gwot_peer sinkhorn --n N --m M --dtype f64|f32 [--a FILE] [--b FILE] --M FILE --reg R
                     --method kernel|log|epsilon_scaling|auto --max-iter K --tol T
                     --reps R --out-plan FILE [--check-every C] [--threads P]
  gwot_peer lsa --n N --m M --cost FILE --reps R [--maximize] --out FILE
                [--dtype f64|f32] [--algorithm auto|jv|sap|hungarian]
  gwot_peer --help

Input files are raw little-endian arrays without header: a (N values), b (M values) and the
row-major N x M matrix M (sinkhorn), or the row-major N x M cost matrix (lsa), in the given
dtype. An omitted --a or --b means uniform weights. The solver runs once as a warm-up, then
R timed times; one JSON line with min/median wall times and the solver outputs goes to stdout.
Outputs: the row-major N x M plan in the input dtype (--out-plan), or the column assigned to
each row as N little-endian int64 values, -1 for an unmatched row (--out).
)";

/// A command-line mistake: reported with the usage text, exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The value named by an option restricted to a few words; any other word is a usage error
/// that lists them ("lsa: --algorithm must be auto, jv, sap or hungarian, got 'x'").
template <class T>
T parse_choice(const char* command, const char* option, const std::string& s,
               std::initializer_list<std::pair<const char*, T>> choices) {
  std::string words;
  std::size_t k = 0;
  for (const auto& [word, value] : choices) {
    if (s == word) return value;
    words += std::string(k == 0 ? "" : (k + 1 == choices.size() ? " or " : ", ")) + word;
    ++k;
  }
  throw UsageError(std::string(command) + ": --" + option + " must be " + words + ", got '" + s + "'");
}

/// An I/O problem: exit status 1.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Argument parsing: "--key value" pairs and "--flag" switches, each known to the subcommand.

class Args {
 public:
  Args(std::string command, int argc, char** argv, int first, std::set<std::string> value_keys,
       std::set<std::string> flag_keys)
      : command_(std::move(command)) {
    for (int i = first; i < argc; ++i) {
      std::string arg = argv[i];
      if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) {
        throw UsageError(command_ + ": unexpected argument '" + arg + "' (options start with --)");
      }
      std::string key = arg.substr(2);
      std::string value;
      if (auto eq = key.find('='); eq != std::string::npos) {  // also accept --key=value
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
        if (!value_keys.count(key)) {
          throw UsageError(command_ + ": option '--" + key + "' does not take a value here");
        }
      } else if (value_keys.count(key)) {
        if (i + 1 >= argc) throw UsageError(command_ + ": option '--" + key + "' needs a value");
        value = argv[++i];
      } else if (!flag_keys.count(key)) {
        throw UsageError(command_ + ": unknown option '--" + key + "'");
      }
      if (values_.count(key)) throw UsageError(command_ + ": option '--" + key + "' given twice");
      values_[key] = value;
    }
  }

  bool has(const std::string& key) const { return values_.count(key) != 0; }

  std::string str(const std::string& key) const {
    auto it = values_.find(key);
    if (it == values_.end()) throw UsageError(command_ + ": missing required option '--" + key + "'");
    if (it->second.empty()) throw UsageError(command_ + ": option '--" + key + "' has an empty value");
    return it->second;
  }

  std::string str_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? str(key) : fallback;
  }

  long long integer(const std::string& key, long long lo, long long hi) const {
    const std::string s = str(key);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE) {
      throw UsageError(command_ + ": option '--" + key + "' expects an integer, got '" + s + "'");
    }
    if (v < lo || v > hi) {
      throw UsageError(command_ + ": option '--" + key + "' must be in [" + std::to_string(lo) +
                       ", " + std::to_string(hi) + "], got " + s);
    }
    return v;
  }

  long long integer_or(const std::string& key, long long fallback, long long lo, long long hi) const {
    return has(key) ? integer(key, lo, hi) : fallback;
  }

  double real(const std::string& key) const {
    const std::string s = str(key);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      throw UsageError(command_ + ": option '--" + key + "' expects a finite number, got '" + s + "'");
    }
    return v;
  }

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
};

// ---------------------------------------------------------------------------------------------
// Raw binary I/O.

template <class T>
std::vector<T> read_raw(const std::string& path, std::size_t count, const char* what,
                        const char* dtype) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError("cannot open " + std::string(what) + " file '" + path + "'");
  const std::streamoff size = in.tellg();
  const std::uintmax_t expected = static_cast<std::uintmax_t>(count) * sizeof(T);
  if (size < 0 || static_cast<std::uintmax_t>(size) != expected) {
    throw IoError(std::string(what) + " file '" + path + "' has " + std::to_string(size) +
                  " bytes, expected " + std::to_string(expected) + " (" + std::to_string(count) +
                  " " + dtype + " values)");
  }
  std::vector<T> data(count);
  in.seekg(0);
  if (count > 0 && !in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(expected))) {
    throw IoError("cannot read " + std::string(what) + " file '" + path + "'");
  }
  return data;
}

void write_raw(const std::string& path, const void* data, std::size_t bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError("cannot open output file '" + path + "' for writing");
  if (bytes > 0) out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  out.close();
  if (!out) throw IoError("cannot write output file '" + path + "'");
}

// ---------------------------------------------------------------------------------------------
// Timing and JSON.

struct Timing {
  std::vector<double> seconds;
  double min = 0.0;
  double median = 0.0;
};

Timing summarize(std::vector<double> seconds) {
  Timing t;
  t.seconds = seconds;
  std::sort(seconds.begin(), seconds.end());
  const std::size_t k = seconds.size();
  t.min = seconds.front();
  t.median = (k % 2 == 1) ? seconds[k / 2] : 0.5 * (seconds[k / 2 - 1] + seconds[k / 2]);
  return t;
}

/// Runs solve() once untimed, then reps timed times; `last` receives the last result. Only the
/// solver call is inside the timed region (the previous result is released outside it).
template <class Result, class Solve>
Timing time_solver(int reps, Result& last, Solve&& solve) {
  last = solve();  // warm-up: page faults, OpenMP thread pool start-up, caches
  std::vector<double> seconds;
  seconds.reserve(static_cast<std::size_t>(reps));
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Result res = solve();
    const auto t1 = std::chrono::steady_clock::now();
    seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    last = std::move(res);
  }
  return summarize(std::move(seconds));
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// Builds one JSON object, keys in insertion order.
class JsonLine {
 public:
  JsonLine& raw(const std::string& key, const std::string& value) {
    body_ += (body_.empty() ? "" : ", ") + json_string(key) + ": " + value;
    return *this;
  }
  JsonLine& str(const std::string& key, std::string_view v) { return raw(key, json_string(v)); }
  JsonLine& num(const std::string& key, double v) { return raw(key, json_number(v)); }
  JsonLine& integer(const std::string& key, long long v) { return raw(key, std::to_string(v)); }
  JsonLine& boolean(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonLine& timing(const Timing& t) {
    std::string list = "[";
    for (std::size_t i = 0; i < t.seconds.size(); ++i) list += (i ? ", " : "") + json_number(t.seconds[i]);
    list += "]";
    num("time_min_s", t.min);
    num("time_median_s", t.median);
    return raw("times_s", list);
  }
  std::string done() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

// ---------------------------------------------------------------------------------------------
// sinkhorn

gwot::SinkhornMethod parse_method(const std::string& s) {
  return parse_choice<gwot::SinkhornMethod>("sinkhorn", "method", s,
                                            {{"kernel", gwot::SinkhornMethod::Kernel},
                                             {"log", gwot::SinkhornMethod::Log},
                                             {"epsilon_scaling", gwot::SinkhornMethod::EpsilonScaling},
                                             {"auto", gwot::SinkhornMethod::Auto}});
}

/// --dtype f64 / f32: whether the command runs in float.
bool parse_f32(const char* command, const std::string& s) {
  return parse_choice<bool>(command, "dtype", s, {{"f64", false}, {"f32", true}});
}

template <class Scalar>
int run_sinkhorn_typed(const Args& args, const char* dtype) {
  const auto n = static_cast<gwot::Index>(args.integer("n", 1, std::numeric_limits<int>::max()));
  const auto m = static_cast<gwot::Index>(args.integer("m", 1, std::numeric_limits<int>::max()));
  const double reg = args.real("reg");
  if (!(reg > 0.0)) throw UsageError("sinkhorn: --reg must be > 0, got " + args.str("reg"));

  gwot::SinkhornOptions opt;
  opt.method = parse_method(args.str("method"));
  opt.max_iter = static_cast<int>(args.integer("max-iter", 0, std::numeric_limits<int>::max()));
  opt.tol = args.real("tol");
  opt.check_every = static_cast<int>(args.integer_or("check-every", opt.check_every, 1,
                                                     std::numeric_limits<int>::max()));
  opt.num_threads = static_cast<int>(args.integer_or("threads", 0, 0, 4096));
  opt.compute_plan = true;
  const int reps = static_cast<int>(args.integer("reps", 1, 1000000));
  const std::string out_plan = args.str("out-plan");

  // Inputs. An omitted weight file means uniform weights (an empty vector, POT's convention).
  std::vector<Scalar> a_buf, b_buf;
  if (args.has("a")) a_buf = read_raw<Scalar>(args.str("a"), static_cast<std::size_t>(n), "a", dtype);
  if (args.has("b")) b_buf = read_raw<Scalar>(args.str("b"), static_cast<std::size_t>(m), "b", dtype);
  const std::vector<Scalar> M_buf =
      read_raw<Scalar>(args.str("M"), static_cast<std::size_t>(n) * static_cast<std::size_t>(m), "M", dtype);
  const Eigen::Map<const gwot::Vector<Scalar>> a(a_buf.data(), static_cast<gwot::Index>(a_buf.size()));
  const Eigen::Map<const gwot::Vector<Scalar>> b(b_buf.data(), static_cast<gwot::Index>(b_buf.size()));
  const Eigen::Map<const gwot::Matrix<Scalar>> M(M_buf.data(), n, m);  // row-major: no copy

  gwot::SinkhornResult<Scalar> res;
  const Timing t = time_solver(reps, res, [&] {
    return gwot::sinkhorn(a, b, M, static_cast<Scalar>(reg), opt);
  });

  if (res.plan.rows() != n || res.plan.cols() != m) {
    throw IoError("sinkhorn: the result has a " + std::to_string(res.plan.rows()) + " x " +
                  std::to_string(res.plan.cols()) + " plan, expected " + std::to_string(n) + " x " +
                  std::to_string(m));
  }
  write_raw(out_plan, res.plan.data(), static_cast<std::size_t>(res.plan.size()) * sizeof(Scalar));

  JsonLine j;
  j.str("solver", "sinkhorn")
      .integer("n", n)
      .integer("m", m)
      .str("dtype", dtype)
      .num("reg", reg)
      .str("method_requested", args.str("method"))
      .str("method_used", gwot::to_string(res.method))
      .integer("max_iter", opt.max_iter)
      .num("tol", opt.tol)
      .integer("check_every", opt.check_every)
      .integer("threads_requested", opt.num_threads)
      .integer("omp_max_threads", omp_get_max_threads())
      .integer("reps", reps)
      .timing(t)
      .integer("iterations", res.iterations)
      .str("status", gwot::to_string(res.status))
      .num("marginal_error", res.marginal_error)
      .num("transport_cost", res.transport_cost)
      .num("objective", res.objective)
      .str("message", res.message);
  std::cout << j.done() << std::endl;
  return 0;
}

int run_sinkhorn(int argc, char** argv) {
  const Args args("sinkhorn", argc, argv, 2,
                  {"n", "m", "dtype", "a", "b", "M", "reg", "method", "max-iter", "tol", "reps",
                   "out-plan", "check-every", "threads"},
                  {});
  return parse_f32("sinkhorn", args.str("dtype")) ? run_sinkhorn_typed<float>(args, "float32")
                                                  : run_sinkhorn_typed<double>(args, "float64");
}

// ---------------------------------------------------------------------------------------------
// lsa

gwot::AssignmentAlgorithm parse_algorithm(const std::string& s) {
  return parse_choice<gwot::AssignmentAlgorithm>("lsa", "algorithm", s,
                                                 {{"auto", gwot::AssignmentAlgorithm::Auto},
                                                  {"jv", gwot::AssignmentAlgorithm::JonkerVolgenant},
                                                  {"sap", gwot::AssignmentAlgorithm::ShortestAugmentingPath},
                                                  {"hungarian", gwot::AssignmentAlgorithm::Hungarian}});
}

template <class Scalar>
int run_lsa_typed(const Args& args, const char* dtype) {
  const auto n = static_cast<gwot::Index>(args.integer("n", 0, std::numeric_limits<int>::max()));
  const auto m = static_cast<gwot::Index>(args.integer("m", 0, std::numeric_limits<int>::max()));
  const int reps = static_cast<int>(args.integer("reps", 1, 1000000));
  const std::string out = args.str("out");
  gwot::AssignmentOptions opt;
  opt.maximize = args.has("maximize");
  opt.algorithm = parse_algorithm(args.str_or("algorithm", "auto"));

  const std::vector<Scalar> C_buf = read_raw<Scalar>(
      args.str("cost"), static_cast<std::size_t>(n) * static_cast<std::size_t>(m), "cost", dtype);
  const Eigen::Map<const gwot::Matrix<Scalar>> C(C_buf.data(), n, m);  // row-major: no copy

  gwot::AssignmentResult res;
  const Timing t = time_solver(reps, res, [&] { return gwot::linear_sum_assignment(C, opt); });

  if (res.row_to_col.size() != n) {
    throw IoError("lsa: the result has " + std::to_string(res.row_to_col.size()) +
                  " row assignments, expected " + std::to_string(n));
  }
  std::vector<std::int64_t> row_to_col(static_cast<std::size_t>(n));
  for (gwot::Index i = 0; i < n; ++i) row_to_col[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(res.row_to_col[i]);
  write_raw(out, row_to_col.data(), row_to_col.size() * sizeof(std::int64_t));

  JsonLine j;
  j.str("solver", "lsa")
      .integer("n", n)
      .integer("m", m)
      .str("dtype", dtype)
      .boolean("maximize", opt.maximize)
      .str("algorithm_requested", args.str_or("algorithm", "auto"))
      .str("algorithm_used", gwot::to_string(res.algorithm))
      .integer("reps", reps)
      .timing(t)
      .str("status", gwot::to_string(res.status))
      .num("cost", res.cost)
      .str("message", res.message);
  std::cout << j.done() << std::endl;
  return 0;
}

int run_lsa(int argc, char** argv) {
  const Args args("lsa", argc, argv, 2, {"n", "m", "cost", "reps", "out", "dtype", "algorithm"},
                  {"maximize"});
  return parse_f32("lsa", args.str_or("dtype", "f64")) ? run_lsa_typed<float>(args, "float32")
                                                      : run_lsa_typed<double>(args, "float64");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw UsageError("missing subcommand (sinkhorn or lsa)");
    const std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (cmd == "sinkhorn") return run_sinkhorn(argc, argv);
    if (cmd == "lsa") return run_lsa(argc, argv);
    throw UsageError("unknown subcommand '" + cmd + "' (expected sinkhorn or lsa)");
  } catch (const UsageError& e) {
    std::cerr << "gwot_peer: error: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const gwot::invalid_argument& e) {
    std::cerr << "gwot_peer: gwot rejected the input: " << e.what() << "\n";
    return 1;
  } catch (const IoError& e) {
    std::cerr << "gwot_peer: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "gwot_peer: unexpected error: " << e.what() << "\n";
    return 1;
  }
}
