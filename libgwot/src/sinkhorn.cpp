// Sinkhorn-Knopp solvers (in progress).
