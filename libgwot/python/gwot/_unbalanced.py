"""Unbalanced entropic OT: gwot.sinkhorn_unbalanced and gwot.sinkhorn_unbalanced2 (as POT's,
method 'sinkhorn')."""
import numpy as np

from . import _common as c

_METHODS = ("sinkhorn",)


def _solve(a, b, M, reg, reg_m, method, numItermax, stopThr, warn, compute_plan, stacklevel):
    if method not in _METHODS:
        raise ValueError(f"argument 'method': '{method}' is not supported (supported: "
                         f"{', '.join(_METHODS)}; POT's 'sinkhorn_stabilized' and 'sinkhorn_reg_scaling' are not offered)")
    M = c.as_numeric(M, "M", ndim=2)
    ar, br = c.weights_raw(a, "a"), c.weights_raw(b, "b")
    dt = c.solver_dtype(M, ar, br)
    r = c.lowlevel("sinkhorn_unbalanced", dt)(c.weights(a, "a", dt), c.weights(b, "b", dt), c.dense(M, dt),
                                              float(reg), float(reg_m), int(numItermax), float(stopThr),
                                              bool(compute_plan))
    if warn and r["status"] != "converged":
        c.warn(f"sinkhorn_unbalanced: {r['message']}", stacklevel=stacklevel)
    return r, dt


def _log(r):
    return {k: r[k] for k in ("logu", "logv", "niter", "error", "cost", "objective", "mass", "status", "message")}


def sinkhorn_unbalanced(a, b, M, reg, reg_m, method="sinkhorn", numItermax=1000, stopThr=1e-6,
                        verbose=False, log=False, warn=True, **kwargs):
    """Entropic OT with KL-relaxed marginals, as ot.sinkhorn_unbalanced (method 'sinkhorn'):
    min_T <T, M> + reg sum T (log T - 1) + reg_m KL(T 1 | a) + reg_m KL(T^T 1 | b).

    a, b : (n,), (m,) non-negative weights of any totals (None or [] = uniform). M : (n, m).
    reg, reg_m : > 0. numItermax, stopThr : as POT (err of the scalings, default 1e-6).
    Returns the plan, or (plan, log) with log keys 'logu', 'logv' (as POT's), 'niter',
    'error' (the last err; POT's 'err' list of every iteration is not kept), 'cost' (<T, M>),
    'objective', 'mass', 'status', 'message'. A numerical failure (reg too small for
    exp(-M / reg)) or an exhausted budget is a UserWarning (warn=False silences it).
    """
    c.check_kwargs("sinkhorn_unbalanced", kwargs, ())
    r, _ = _solve(a, b, M, reg, reg_m, method, numItermax, stopThr, warn, True, 4)
    return (r["plan"], _log(r)) if log else r["plan"]


def sinkhorn_unbalanced2(a, b, M, reg, reg_m, method="sinkhorn", numItermax=1000, stopThr=1e-6,
                         verbose=False, log=False, warn=True, **kwargs):
    """<T, M> of sinkhorn_unbalanced's plan, as ot.sinkhorn_unbalanced2 (no plan is kept).
    b may be 2-D (m, k): k problems, an array of k values (and a list of k logs)."""
    c.check_kwargs("sinkhorn_unbalanced2", kwargs, ())
    b_arr = None if b is None else np.asarray(b)
    if b_arr is not None and b_arr.ndim == 2:
        res = [sinkhorn_unbalanced2(a, b_arr[:, k], M, reg, reg_m, method, numItermax, stopThr,
                                    log=True, warn=warn) for k in range(b_arr.shape[1])]
        values = np.asarray([x[0] for x in res])
        return (values, [x[1] for x in res]) if log else values
    r, dt = _solve(a, b, M, reg, reg_m, method, numItermax, stopThr, warn, False, 4)
    value = dt.type(r["cost"])
    return (value, _log(r)) if log else value
