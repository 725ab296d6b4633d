// Graphs for Gromov-Wasserstein, one header for the whole graph API:
//   gwot/graph_io.hpp          Matrix Market input and output, correspondence files
//   gwot/graph_structure.hpp   symmetrisation, edges, degrees, node weights
//   gwot/graph_generators.hpp  seeded synthetic graphs, relabelling
//   gwot/graph_matching.hpp    graph matching (GWL / S-GWL proximal GW and rounding)
//   gwot/anchor_matching.hpp   matching of large graphs (anchor-quantized GW)
//   gwot/matching_metrics.hpp  node and edge correctness, structural-twin classes
// Each can be included alone.
#pragma once

#include "gwot/anchor_matching.hpp"
#include "gwot/graph_generators.hpp"
#include "gwot/graph_io.hpp"
#include "gwot/graph_matching.hpp"
#include "gwot/graph_structure.hpp"
#include "gwot/matching_metrics.hpp"
