"""Entropic Wasserstein barycenter: gwot.barycenter (as ot.barycenter, method 'sinkhorn')."""
from . import _common as c

_METHODS = ("sinkhorn",)


def barycenter(A, M, reg, weights=None, method="sinkhorn", numItermax=10000, stopThr=1e-4,
               verbose=False, log=False, warn=True, start="ones", **kwargs):
    """Entropic Wasserstein barycenter of the columns of A, as ot.barycenter (iterative Bregman
    projections, Benamou et al. 2015): argmin_b sum_l w_l W_reg(b, A[:, l]).

    A : (n, k) histograms (columns of mass 1).  M : (n, n) cost between the support points
    (symmetric: the iteration uses K for both products, as POT).  reg : > 0.  weights : (k,)
    summing to 1, None = uniform.  numItermax, stopThr : as POT (err checked at iterations
    1, 11, 21, ...). Returns b (n,), or (b, log) with log keys 'niter' (POT's: the index of
    the last iteration), 'error' (the last err; POT's 'err' list is not kept), 'status',
    'message'. Non-convergence is a UserWarning as in POT (warn=False silences it).
    start : 'ones' (default, Benamou et al.'s U = 1) or 'pot' (POT 0.8.2's start: the same
        iterates as POT, but with non-uniform weights POT's fixed point is not the weighted
        barycenter; with uniform weights both give the same barycenter; docs/python.md).
    """
    if start not in ("ones", "pot"):
        raise ValueError(f"argument 'start' must be 'ones' or 'pot', got {start!r}")
    c.check_kwargs("barycenter", kwargs, ())
    if method not in _METHODS:
        raise ValueError(f"argument 'method': '{method}' is not supported (supported: {', '.join(_METHODS)}; "
                         "POT's 'sinkhorn_stabilized' and 'sinkhorn_log' are not offered)")
    A = c.as_numeric(A, "A", ndim=2)
    M = c.as_numeric(M, "M", ndim=2)
    wr = c.weights_raw(weights, "weights")
    dt = c.solver_dtype(A, M, wr)
    r = c.lowlevel("barycenter", dt)(c.dense(A, dt), c.dense(M, dt), float(reg), c.weights(weights, "weights", dt),
                                     int(numItermax), float(stopThr), start == "pot")
    if warn and r["status"] != "converged":
        c.warn(f"barycenter: {r['message']}", stacklevel=3)
    if log:
        return r["barycenter"], {"niter": r["niter"] - 1, "error": r["error"], "status": r["status"],
                                 "message": r["message"]}
    return r["barycenter"]
