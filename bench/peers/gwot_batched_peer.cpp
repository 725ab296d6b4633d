// Driver for bench/peers/batched_torch.py: reads an SPD reward workload from raw files, runs
// gwot's batched GW (and the graph-set discrepancy) `reps` times, prints one JSON line with the
// times and writes the values so the harness can compare them with the PyTorch version.
//
//   gwot_batched_peer --current FILE --targets FILE --T 50 --K 9 --B 50 --n 4
//                     --dtype f64|f32 --mode reference|per_problem --reps R --out FILE
// current: [T, n, n], targets: [K * B, n, n] (little-endian, row-major).
#include <gwot/graph_set.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Args {
  std::string current, targets, out, dtype = "f64", mode = "per_problem";
  long T = 50, K = 9, B = 50, n = 4;
  int reps = 5;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "gwot_batched_peer: %s\nusage: gwot_batched_peer --current FILE --targets FILE --out FILE "
                       "[--T 50 --K 9 --B 50 --n 4 --dtype f64|f32 --mode reference|per_problem --reps 5]\n", why.c_str());
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage("missing value after " + k);
    const std::string v = argv[++i];
    auto num = [&](long& x) {
      char* end = nullptr;
      x = std::strtol(v.c_str(), &end, 10);
      if (!end || *end || x <= 0) usage("bad value '" + v + "' for " + k);
    };
    if (k == "--current") a.current = v;
    else if (k == "--targets") a.targets = v;
    else if (k == "--out") a.out = v;
    else if (k == "--dtype") a.dtype = v;
    else if (k == "--mode") a.mode = v;
    else if (k == "--T") num(a.T);
    else if (k == "--K") num(a.K);
    else if (k == "--B") num(a.B);
    else if (k == "--n") num(a.n);
    else if (k == "--reps") { long r; num(r); a.reps = int(r); }
    else usage("unknown option " + k);
  }
  if (a.current.empty() || a.targets.empty() || a.out.empty()) usage("--current, --targets and --out are required");
  if (a.dtype != "f64" && a.dtype != "f32") usage("--dtype must be f64 or f32");
  if (a.mode != "reference" && a.mode != "per_problem") usage("--mode must be reference or per_problem");
  return a;
}

template <class S>
std::vector<S> read(const std::string& path, std::size_t count) {
  std::ifstream f(path, std::ios::binary);
  if (!f) usage("cannot open " + path);
  std::vector<S> v(count);
  f.read(reinterpret_cast<char*>(v.data()), std::streamsize(count * sizeof(S)));
  if (std::size_t(f.gcount()) != count * sizeof(S)) usage(path + " is shorter than the stated shape");
  return v;
}

template <class S>
int run(const Args& a) {
  const auto cur = read<S>(a.current, std::size_t(a.T * a.n * a.n));
  const auto tgt = read<S>(a.targets, std::size_t(a.K * a.B * a.n * a.n));
  gwot::BatchedGWOptions o;
  if (a.mode == "reference") {
    o.stopping = gwot::BatchedStopping::BatchWide;
    o.numerics = gwot::BatchedNumerics::Reference;
  }
  std::vector<double> times;
  gwot::BatchedGWResult<S> r;
  gwot::GraphSetResult<S> gs;
  std::vector<gwot::GraphBatch<S>> others;
  for (long k = 0; k < a.K; ++k) others.push_back({tgt.data() + k * a.B * a.n * a.n, a.B, a.n});
  gwot::GraphSetOptions so;
  so.gw = o;
  for (int rep = 0; rep <= a.reps; ++rep) {  // rep 0 is the warm-up
    const auto t0 = std::chrono::steady_clock::now();
    gs = gwot::graph_set_discrepancy(gwot::GraphBatch<S>{cur.data(), a.T, a.n}, others, so);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rep > 0) times.push_back(dt);
  }
  r = gwot::batched_gw_all_pairs(gwot::GraphBatch<S>{cur.data(), a.T, a.n}, gwot::GraphBatch<S>{tgt.data(), a.K * a.B, a.n}, o);
  std::ofstream f(a.out, std::ios::binary);
  std::vector<double> vals(r.values.data(), r.values.data() + r.values.size());
  f.write(reinterpret_cast<const char*>(vals.data()), std::streamsize(vals.size() * sizeof(double)));
  std::sort(times.begin(), times.end());
  std::printf("{\"min_s\": %.6g, \"median_s\": %.6g, \"problems\": %lld, \"flops\": %.6g, \"nearest\": %lld, \"d_sp\": %.10g}\n",
              times.front(), times[times.size() / 2], static_cast<long long>(gs.problems), gs.flops,
              static_cast<long long>(gs.nearest), gs.discrepancy);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  try {
    return a.dtype == "f64" ? run<double>(a) : run<float>(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gwot_batched_peer: %s\n", e.what());
    return 1;
  }
}
