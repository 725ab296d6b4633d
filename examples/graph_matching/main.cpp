// graph_matching: match graphs with libgwot's proximal Gromov-Wasserstein front end.
//
//   graph_matching --ppi-dir DIR [options]        yeast PPI benchmark: yeast_clean.mtx against
//                                                  each yeast_noiseNN.mtx, node correctness and
//                                                  time per noise level, GWL / S-GWL beside them
//   graph_matching A.mtx B.mtx [--truth FILE]      any two graphs (truth: line i = node of B
//                                                  matched to node i of A)
//   graph_matching --synthetic [--n N]             Barabasi-Albert and community graphs against
//                                                  permuted copies with +5..25 % noise edges
//   graph_matching --partition K [--n N] [--degree-in D] [--degree-out D] [--restarts R]
//                                                  srGW partitioning of an SBM with K planted
//                                                  blocks: NMI, modularity, time
//
// Options (defaults: gwot::GraphMatchingOptions; --gwl starts from GWL's PPI setting):
//   --beta B  --beta-start B0  --stages K  --outer N  --inner N  --tol T  --node-prior X
//   --rounding assignment|greedy  --weights uniform|degree  --degree-power P
//   --degree-offset O  --refine SWEEPS  --float  --threads N  --gwl  --levels 05,10,...
//   --seed S  --hops K (match hop-distance matrices cut at K hops instead of the adjacencies)
//   --scheme auto|dense|anchors  --dense-max N  --anchors K (the large-graph scheme,
//   gwot/anchor_matching.hpp)  --graph ba|sbm|both (which synthetic graphs)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gwot/gwot.hpp>

namespace {

struct Reference {
  const char* level;
  double gwl, sgwl;
};
// Published figures of the S-GWL repository's PPI benchmark (node correctness, %), see
// docs/graph-matching.md, "Results on the yeast PPI benchmark".
const Reference kReference[] = {
    {"05", 82.3, 80.5}, {"10", 74.2, 72.2}, {"15", 65.7, 62.0}, {"20", 62.2, 59.2}, {"25", 58.1, 56.5}};

[[noreturn]] void usage(int rc) {
  std::fprintf(rc ? stderr : stdout,
               "usage: graph_matching --ppi-dir DIR [options]\n"
               "       graph_matching A.mtx B.mtx [--truth FILE] [options]\n"
               "       graph_matching --synthetic [--n N] [options]\n"
               "       graph_matching --partition K [--n N] [--degree-in D] [--degree-out D] [--restarts R]\n"
               "options: --beta B --beta-start B0 --stages K --outer N --inner N --tol T\n"
               "         --node-prior X --rounding assignment|greedy --weights uniform|degree\n"
               "         --degree-power P --degree-offset O --refine SWEEPS --float --threads N --gwl\n"
               "         --levels 05,10,... --seed S --hops K\n"
               "         --scheme auto|dense|anchors --dense-max N --anchors K --graph ba|sbm|both\n");
  std::exit(rc);
}

void print_options(const gwot::GraphMatchingOptions& o) {
  std::printf("settings: beta %g", o.beta);
  if (o.beta_start > o.beta) std::printf(" (annealed from %g in %d stages)", o.beta_start, o.annealing_stages);
  std::printf(", %d outer x %d inner iterations, relative tol %g, node prior %g, %s weights",
              o.outer_iterations, o.inner_iterations, o.relative_tol, o.node_prior,
              std::string(gwot::to_string(o.node_weights)).c_str());
  if (o.node_weights == gwot::NodeWeighting::Degree)
    std::printf(" (deg + %g)^%g", o.degree_offset, o.degree_power);
  std::printf(", %s rounding", std::string(gwot::to_string(o.rounding)).c_str());
  if (o.refinement_sweeps > 0) std::printf(" + up to %d swap-refinement sweeps", o.refinement_sweeps);
  std::printf(", %s\n",
              o.precision == gwot::MatchingPrecision::Float ? "float" : "double");
}

/// Peak resident memory of this process so far, in MB.
double peak_rss_mb() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) try {
  gwot::GraphMatchingOptions opt;
  std::string ppi_dir, truth_path, levels_arg;
  std::vector<std::string> files;
  bool synthetic = false;
  long n_synth = 1000, partition_k = 0;
  double degree_in = 20, degree_out = 2;  // expected neighbours inside / outside a block
  int restarts = 3;
  int hops = 0;  // > 0: match hop_distances(A, hops) instead of the adjacencies
  std::string graph_kinds = "both";
  unsigned long long seed = 1;
  std::vector<std::string> args(argv + 1, argv + argc);
  // --gwl first, so that later options override it.
  for (const auto& a : args)
    if (a == "--gwl") opt = gwot::gwl_reference_options();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto val = [&]() -> const std::string& {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "graph_matching: option %s needs a value\n", a.c_str());
        usage(2);
      }
      return args[++i];
    };
    if (a == "-h" || a == "--help") usage(0);
    else if (a == "--gwl") {}
    else if (a == "--ppi-dir") ppi_dir = val();
    else if (a == "--truth") truth_path = val();
    else if (a == "--synthetic") synthetic = true;
    else if (a == "--n") n_synth = std::stol(val());
    else if (a == "--partition") partition_k = std::stol(val());
    else if (a == "--degree-in") degree_in = std::stod(val());
    else if (a == "--degree-out") degree_out = std::stod(val());
    else if (a == "--restarts") restarts = std::stoi(val());
    else if (a == "--hops") hops = std::stoi(val());
    else if (a == "--graph") graph_kinds = val();
    else if (a == "--anchors") opt.anchor_options.anchors = std::stol(val());
    else if (a == "--dense-max") opt.dense_max_nodes = std::stol(val());
    else if (a == "--scheme") {
      const std::string& v = val();
      if (v == "auto") opt.scheme = gwot::GraphMatchingScheme::Auto;
      else if (v == "dense") opt.scheme = gwot::GraphMatchingScheme::Dense;
      else if (v == "anchors") opt.scheme = gwot::GraphMatchingScheme::Anchors;
      else { std::fprintf(stderr, "graph_matching: unknown scheme '%s'\n", v.c_str()); usage(2); }
    }
    else if (a == "--seed") seed = std::stoull(val());
    else if (a == "--levels") levels_arg = val();
    else if (a == "--beta") opt.beta = std::stod(val());
    else if (a == "--beta-start") opt.beta_start = std::stod(val());
    else if (a == "--stages") opt.annealing_stages = std::stoi(val());
    else if (a == "--outer") opt.outer_iterations = std::stoi(val());
    else if (a == "--inner") opt.inner_iterations = std::stoi(val());
    else if (a == "--tol") opt.relative_tol = std::stod(val());
    else if (a == "--node-prior") opt.node_prior = std::stod(val());
    else if (a == "--degree-power") opt.degree_power = std::stod(val());
    else if (a == "--degree-offset") opt.degree_offset = std::stod(val());
    else if (a == "--threads") opt.num_threads = std::stoi(val());
    else if (a == "--refine") opt.refinement_sweeps = std::stoi(val());
    else if (a == "--float") opt.precision = gwot::MatchingPrecision::Float;
    else if (a == "--rounding") {
      const std::string& v = val();
      if (v == "assignment") opt.rounding = gwot::MatchingRounding::Assignment;
      else if (v == "greedy") opt.rounding = gwot::MatchingRounding::Greedy;
      else { std::fprintf(stderr, "graph_matching: unknown rounding '%s'\n", v.c_str()); usage(2); }
    } else if (a == "--weights") {
      const std::string& v = val();
      if (v == "uniform") opt.node_weights = gwot::NodeWeighting::Uniform;
      else if (v == "degree") opt.node_weights = gwot::NodeWeighting::Degree;
      else { std::fprintf(stderr, "graph_matching: unknown weights '%s'\n", v.c_str()); usage(2); }
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "graph_matching: unknown option '%s'\n", a.c_str());
      usage(2);
    } else {
      files.push_back(a);
    }
  }
  std::string why;
  if (!opt.is_valid(&why)) {
    std::fprintf(stderr, "graph_matching: invalid options: %s\n", why.c_str());
    return 2;
  }

  if (files.size() == 2) {
    const auto A = gwot::read_matrix_market(files[0]);
    const auto B = gwot::read_matrix_market(files[1]);
    std::printf("%s: %lld nodes, %lld edges; %s: %lld nodes, %lld edges\n", files[0].c_str(),
                (long long)A.rows(), (long long)gwot::count_edges(A), files[1].c_str(),
                (long long)B.rows(), (long long)gwot::count_edges(B));
    print_options(opt);
    const auto r = gwot::match_graphs(A, B, opt);
    std::printf("%s\n", r.message.c_str());
    if (!truth_path.empty()) {
      const auto truth = gwot::read_index_file(truth_path);
      std::printf("node correctness %.2f %%, twin-aware %.2f %%, edge correctness %.2f %%\n",
                  100.0 * gwot::node_correctness(r.correspondence, truth),
                  100.0 * gwot::twin_aware_node_correctness(r.correspondence, truth, gwot::structural_twin_classes(A)),
                  100.0 * gwot::edge_correctness(A, B, r.correspondence));
    } else {
      for (std::size_t i = 0; i < r.correspondence.size(); ++i)
        std::printf("%zu %lld\n", i, (long long)r.correspondence[i]);
    }
    return gwot::is_success(r.status) || r.status == gwot::Status::MaxIterations ? 0 : 1;
  }
  if (!files.empty()) usage(2);

  if (partition_k > 0) {
    const long K = partition_k, block = n_synth / K;
    const auto A = gwot::stochastic_block_model(n_synth, K, degree_in / double(block - 1),
                                                degree_out / double(n_synth - block), seed);
    std::vector<gwot::Index> planted(static_cast<std::size_t>(n_synth));
    // The generator's contiguous blocks: sizes differ by at most one, the larger ones first.
    for (long b = 0, i = 0; b < K; ++b)
      for (long k = 0; k < n_synth / K + (b < n_synth % K ? 1 : 0); ++k) planted[std::size_t(i++)] = b;
    gwot::GraphPartitionOptions po;
    po.restarts = restarts;
    po.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    const auto part = gwot::partition_graph(A, K, po);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("SBM: %ld nodes, %ld blocks, %lld edges (expected degree %.1f inside, %.1f outside)\n", n_synth, K,
                (long long)gwot::count_edges(A), degree_in, degree_out);
    std::printf("srGW partition: %lld parts, NMI %.4f, modularity %.4f (planted %.4f), %d iterations over %d starts, "
                "%.2f s\n",
                (long long)part.parts, gwot::normalized_mutual_information(part.labels, planted),
                gwot::modularity(A, part.labels), gwot::modularity(A, planted), part.iterations, restarts, secs);
    return 0;
  }

  if (synthetic) {
    if (graph_kinds != "ba" && graph_kinds != "sbm" && graph_kinds != "both") {
      std::fprintf(stderr, "graph_matching: unknown --graph '%s' (ba, sbm or both)\n", graph_kinds.c_str());
      return 2;
    }
    print_options(opt);
    std::printf("%-10s %6s %6s %10s %14s %8s %8s %10s %8s %9s\n", "graph", "nodes", "noise", "NC (%)", "twin NC (%)",
                "EC (%)", "time (s)", "GW", "scheme", "peak MB");
    for (int kind = 0; kind < 2; ++kind) {
      if ((kind == 0 && graph_kinds == "sbm") || (kind == 1 && graph_kinds == "ba")) continue;
      const auto G = kind == 0 ? gwot::barabasi_albert_graph(n_synth, 4, seed)
                               : gwot::stochastic_block_model(n_synth, 8, 40.0 / double(n_synth),
                                                              2.0 / double(n_synth), seed);
      for (int level = 5; level <= 25; level += 5) {
        char two[3];
        std::snprintf(two, sizeof two, "%02d", level);
        if (!levels_arg.empty() && levels_arg.find(two) == std::string::npos) continue;
        const auto noisy = gwot::add_noise_edges(G, level / 100.0, seed + 100 + level);
        const auto perm = gwot::random_permutation(n_synth, seed + 200 + level);
        const auto H = gwot::permute_graph(noisy, perm);
        const auto r = gwot::match_graphs(G, H, opt);
        std::printf("%-10s %6ld %5d%% %10.2f %14.2f %8.2f %8.2f %10.4g %8s %9.0f\n", kind == 0 ? "BA(m=4)" : "SBM(k=8)",
                    n_synth, level, 100.0 * gwot::node_correctness(r.correspondence, perm),
                    100.0 * gwot::twin_aware_node_correctness(r.correspondence, perm, gwot::structural_twin_classes(G)),
                    100.0 * gwot::edge_correctness(G, H, r.correspondence), r.seconds, r.gw_value,
                    std::string(gwot::to_string(r.scheme)).c_str(), peak_rss_mb());
        if (r.scheme == gwot::GraphMatchingScheme::Anchors) std::printf("  %s\n", r.message.c_str());
        std::fflush(stdout);
      }
    }
    return 0;
  }

  if (ppi_dir.empty()) usage(2);
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(ppi_dir) / "yeast_clean.mtx")) {
    std::fprintf(stderr,
                 "graph_matching: no yeast PPI data in '%s' (expected yeast_clean.mtx and "
                 "yeast_noiseNN.mtx / .truth there).\nRun 'graph_matching --synthetic' to match "
                 "synthetic graphs instead.\n",
                 ppi_dir.c_str());
    return 1;
  }
  const auto clean = gwot::read_matrix_market(fs::path(ppi_dir) / "yeast_clean.mtx");
  const std::vector<gwot::Index> twins = gwot::structural_twin_classes(clean);
  std::printf("yeast_clean: %lld nodes, %lld stored entries, %lld edges, %lld structural-twin classes\n",
              (long long)clean.rows(), (long long)clean.nonZeros(), (long long)gwot::count_edges(clean),
              (long long)gwot::count_classes(twins));
  print_options(opt);
  std::printf("%-6s %10s %12s %10s %10s %9s %7s %12s %8s %12s  %s\n", "noise", "NC (%)", "twin NC (%)", "GWL (%)",
              "S-GWL (%)", "time (s)", "iters", "GW", "EC (%)", "overlap (%)", "status");
  double total = 0;
  for (const auto& ref : kReference) {
    if (!levels_arg.empty() && levels_arg.find(ref.level) == std::string::npos) continue;
    const std::string base = (fs::path(ppi_dir) / (std::string("yeast_noise") + ref.level)).string();
    const auto noisy = gwot::read_matrix_market(base + ".mtx");
    const auto truth = gwot::read_index_file(base + ".truth");
    const auto r = hops > 0 ? gwot::match_graphs(gwot::hop_distances(clean, hops), gwot::hop_distances(noisy, hops), opt)
                            : gwot::match_graphs(clean, noisy, opt);
    const double nc = 100.0 * gwot::node_correctness(r.correspondence, truth);
    const double twin_nc = 100.0 * gwot::twin_aware_node_correctness(r.correspondence, truth, twins);
    const double ec = 100.0 * gwot::edge_correctness(clean, noisy, r.correspondence);
    total += r.seconds;
    // Edge overlap of the answer relative to that of the true correspondence.
    const auto C1 = gwot::symmetrize(clean), C2 = gwot::symmetrize(noisy);
    const double overlap = 100.0 * gwot::edge_overlap(C1, C2, r.correspondence) / gwot::edge_overlap(C1, C2, truth);
    std::printf("+%s%%  %10.2f %12.2f %10.1f %10.1f %9.2f %7d %12.6g %8.2f %12.2f  %s\n", ref.level, nc, twin_nc,
                ref.gwl, ref.sgwl, r.seconds, r.iterations, r.gw_value, ec, overlap,
                std::string(gwot::to_string(r.status)).c_str());
    std::fflush(stdout);
  }
  std::printf("total time %.2f s (GWL reference: about 150-200 s per pair, S-GWL about 40 s)\n", total);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "graph_matching: %s\n", e.what());
  return 1;
}
