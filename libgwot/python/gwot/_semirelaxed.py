"""Semi-relaxed Gromov-Wasserstein (gwot::semirelaxed_gromov_wasserstein) with the names of
ot.gromov (POT >= 0.9), and graph partitioning by srGW (gwot::partition_graph) with its scores.

Float64 only (the C++ solver's type): inputs of any real dtype, float32 included, are cast to
float64, and the results are float64. C1 may be dense or scipy.sparse (then the sparse C++
overload, O(nnz(C1)) per product); C2 and G0 are dense (a sparse C2 is densified).
"""
import numpy as np

from . import _common as c
from . import _gwot
from ._graph import _graph, _indices
from ._gromov import _symmetry

_F64 = np.dtype(np.float64)
# kwargs of the srGW functions besides POT's named arguments (POT passes **kwargs to its
# conditional gradient, whose iteration / tolerance names are already taken by max_iter, ...).
_SRGW_KWARGS = ("verbose", "warn")
# keyword options of partition_graph for the inner srGW solver (SemiRelaxedGromovOptions)
_PARTITION_SRGW = ("symmetric", "max_iter", "tol_rel", "tol_abs")


def _options(func, loss_fun, symmetric, max_iter, tol_rel, tol_abs):
    if loss_fun != "square_loss":
        raise ValueError(f"{func}: only loss_fun='square_loss' is supported, got {loss_fun!r}")
    opt = _gwot.SemiRelaxedGromovOptions()
    opt.symmetry = _symmetry(symmetric)
    opt.max_iter = int(max_iter)
    opt.tol_rel = float(tol_rel)
    opt.tol_abs = float(tol_abs)
    return opt


def _srgw(func, C1, C2, p, loss_fun, symmetric, G0, max_iter, tol_rel, tol_abs, kwargs):
    c.check_kwargs(func, kwargs, _SRGW_KWARGS)
    opt = _options(func, loss_fun, symmetric, max_iter, tol_rel, tol_abs)
    opt.record_history = True  # log['loss'], as POT's
    C2r = C2.toarray() if c.is_sparse(C2) else c.as_numeric(C2, "C2", ndim=2)
    C2 = c.dense(C2r, _F64)
    p = c.weights(p, "p", _F64)
    G0 = c.empty_matrix(_F64) if G0 is None else c.dense(c.as_numeric(G0, "G0", ndim=2), _F64)
    if c.is_sparse(C1):
        r = _gwot.semirelaxed_gromov_wasserstein_sparse_f64(c.sparse_csr(C1, "C1", _F64), C2, p, opt, G0)
    else:
        C1 = c.dense(c.as_numeric(C1, "C1", ndim=2), _F64)
        r = _gwot.semirelaxed_gromov_wasserstein_f64(C1, C2, p, opt, G0)
    if kwargs.get("verbose", False):
        print(f"{func}: {r['message']}")
    if kwargs.get("warn", True) and r["status"] == "max_iterations":
        c.warn(f"{func} did not converge: {r['message']}. You might want to increase max_iter.", stacklevel=4)
    lg = {"srgw_dist": r["value"], "loss": list(r["history"]), "q": r["q"], "iterations": r["iterations"],
          "status": r["status"], "frank_wolfe_gap": r["frank_wolfe_gap"], "message": r["message"]}
    return r, lg


def semirelaxed_gromov_wasserstein(C1, C2, p=None, loss_fun="square_loss", symmetric=None, log=False,
                                   G0=None, max_iter=1e4, tol_rel=1e-9, tol_abs=1e-9, **kwargs):
    """Semi-relaxed GW plan by conditional gradient, as ot.gromov.semirelaxed_gromov_wasserstein:
    argmin over T >= 0 with T 1 = p of sum_{i,j,k,l} (C1_ik - C2_jl)^2 T_ij T_kl, the column
    weights q = T^T 1 being free.

    C1 (n, n): dense or scipy.sparse (the sparse solver); C2 (m, m): dense. p: C1's node
    weights (None = uniform). loss_fun: 'square_loss' only (anything else is a ValueError).
    symmetric: None (tested), True or False. G0: start plan with rows summing to p (None =
    p 1^T / m, POT's). Float64 only: other dtypes, float32 included, are cast to float64.
    kwargs: verbose, warn (default True: UserWarning when max_iter is reached). The GIL is
    released while it runs.

    Returns the plan T (n, m), or (T, log) with log keys 'srgw_dist' (the value), 'loss' (the
    objective after each iteration), 'q' (T^T 1), 'iterations', 'status', 'frank_wolfe_gap',
    'message'.
    """
    r, lg = _srgw("semirelaxed_gromov_wasserstein", C1, C2, p, loss_fun, symmetric, G0, max_iter,
                  tol_rel, tol_abs, kwargs)
    return (r["plan"], lg) if log else r["plan"]


def semirelaxed_gromov_wasserstein2(C1, C2, p=None, loss_fun="square_loss", symmetric=None, log=False,
                                    G0=None, max_iter=1e4, tol_rel=1e-9, tol_abs=1e-9, **kwargs):
    """srGW value of semirelaxed_gromov_wasserstein's plan, as
    ot.gromov.semirelaxed_gromov_wasserstein2 (float64); with log=True returns (value, log),
    log['T'] holding the plan (POT's convention)."""
    r, lg = _srgw("semirelaxed_gromov_wasserstein2", C1, C2, p, loss_fun, symmetric, G0, max_iter,
                  tol_rel, tol_abs, kwargs)
    value = np.float64(r["value"])
    if log:
        lg["T"] = r["plan"]
        return value, lg
    return value


class GraphPartition:
    """What partition_graph returns: labels (int64, parts numbered 0, 1, ... in order of first
    node), parts (number of non-empty parts, <= K), value (srGW of the kept start), iterations
    (summed over the starts), and the kept start's best_iterations, plan (n x K), q, status,
    message, frank_wolfe_gap, history."""

    def __init__(self, d):
        self.__dict__.update(d)

    def __repr__(self):
        return (f"GraphPartition(nodes={len(self.labels)}, parts={self.parts}, value={self.value:.6g}, "
                f"iterations={self.iterations})")


def partition_graph(A, K, restarts=5, seed=0, symmetrize=True, **options):
    """Partitions graph A (sparse or dense adjacency) into at most K parts by srGW against the
    K x K identity (gwot::partition_graph): uniform node weights, node i goes to argmax_j T_ij;
    `restarts` random starts from seeds seed, seed + 1, ..., the smallest srGW value kept;
    symmetrize: use 0.5 (A + A^T). options: the srGW solver's symmetric, max_iter, tol_rel,
    tol_abs (defaults as semirelaxed_gromov_wasserstein). Returns a GraphPartition. The GIL is
    released while it runs."""
    c.check_kwargs("partition_graph", options, _PARTITION_SRGW)
    opt = _gwot.GraphPartitionOptions()
    opt.srgw = _options("partition_graph", "square_loss", options.get("symmetric"), options.get("max_iter", 1e4),
                        options.get("tol_rel", 1e-9), options.get("tol_abs", 1e-9))
    opt.restarts = int(restarts)
    opt.seed = int(seed)
    opt.symmetrize = bool(symmetrize)
    return GraphPartition(_gwot.partition_graph(_graph(A, "A"), int(K), opt))


def normalized_mutual_information(a, b):
    """NMI = 2 I(a; b) / (H(a) + H(b)) of two integer labellings of the same nodes (natural
    logs; scikit-learn's default arithmetic normalisation; 1 for equal partitions up to
    renaming)."""
    return _gwot.normalized_mutual_information(_indices(a, "a"), _indices(b, "b"))


def modularity(A, labels):
    """Newman's modularity of a partition of the undirected graph 0.5 (A + A^T) (self-loops
    ignored)."""
    return _gwot.modularity(_graph(A, "A"), _indices(labels, "labels"))
