// Umbrella header: the whole public API of libgwot.
#pragma once

#include "gwot/assignment.hpp"
#include "gwot/barycenter.hpp"
#include "gwot/batched.hpp"
#include "gwot/distance.hpp"
#include "gwot/emd.hpp"
#include "gwot/emd_1d.hpp"
#include "gwot/gromov.hpp"
#include "gwot/gromov_barycenter.hpp"
#include "gwot/graph_set.hpp"
#include "gwot/graph.hpp"
#include "gwot/error.hpp"
#include "gwot/sinkhorn.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"
#include "gwot/unbalanced.hpp"
#include "gwot/version.hpp"
