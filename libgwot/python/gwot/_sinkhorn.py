"""Sinkhorn: gwot.sinkhorn / gwot.sinkhorn2 with the names and conventions of ot.sinkhorn."""
import numpy as np

from . import _common as c
from . import _gwot

_METHODS = {
    "sinkhorn": _gwot.SinkhornMethod.Kernel,          # POT's sinkhorn_knopp
    "sinkhorn_knopp": _gwot.SinkhornMethod.Kernel,
    "sinkhorn_log": _gwot.SinkhornMethod.Log,
    # POT's stabilised variant computes the same fixed point; the log domain is the stable form.
    "sinkhorn_stabilized": _gwot.SinkhornMethod.Log,
    "sinkhorn_epsilon_scaling": _gwot.SinkhornMethod.EpsilonScaling,
    "auto": _gwot.SinkhornMethod.Auto,
}

_KWARGS = ("check_every", "mass_tol", "print_period")


def _method(method):
    key = str(method).lower()
    if key not in _METHODS:
        raise ValueError(f"Unknown method '{method}'; expected one of {sorted(_METHODS)}")
    return _METHODS[key]


def _solve(func, a, b, M, reg, method, numItermax, stopThr, verbose, warn, warmstart,
           compute_plan, kwargs):
    c.check_kwargs(func, kwargs, _KWARGS)
    meth = _method(method)
    M = c.as_numeric(M, "M", ndim=2)
    ar, br = c.weights_raw(a, "a"), c.weights_raw(b, "b")
    dt = c.solver_dtype(M, ar, br)
    a, b, M = c.weights(a, "a", dt), c.weights(b, "b", dt), c.dense(M, dt)
    if warmstart is None:
        wu = wv = np.empty(0, dtype=dt)
    else:
        if len(warmstart) != 2:
            raise ValueError("warmstart must be a pair (log_u, log_v)")
        wu = c.dense(c.as_numeric(warmstart[0], "warmstart[0]", ndim=1), dt)
        wv = c.dense(c.as_numeric(warmstart[1], "warmstart[1]", ndim=1), dt)
    r = c.lowlevel("sinkhorn", dt)(
        a, b, M, float(reg), meth, int(numItermax), float(stopThr),
        int(kwargs.get("check_every", 10)), float(kwargs.get("mass_tol", 1e-6)),
        bool(compute_plan), wu, wv)
    if verbose:
        print(f"{func}: {r['message']}")
    if warn and r["status"] == "max_iterations":
        c.warn("Sinkhorn did not converge. You might want to increase the number of "
               "iterations `numItermax` or the regularization parameter `reg`. "
               f"({r['message']})", stacklevel=4)
    elif warn and r["status"] == "numerical_failure":
        c.warn(f"Sinkhorn: numerical errors ({r['message']})", stacklevel=4)
    return r, dt


def _log(r):
    log_u, log_v = r["log_u"], r["log_v"]
    return {
        "err": [r["err"]],             # final marginal error (gwot does not keep the history)
        "niter": r["niter"],
        "u": np.exp(log_u), "v": np.exp(log_v),
        "log_u": log_u, "log_v": log_v,
        "f": r["f"], "g": r["g"],      # dual potentials reg * log_u, reg * log_v
        "warmstart": (log_u, log_v),
        "cost": r["cost"], "objective": r["objective"],
        "status": r["status"], "method": r["method"], "message": r["message"],
    }


def sinkhorn(a, b, M, reg, method="sinkhorn", numItermax=1000, stopThr=1e-9, verbose=False,
             log=False, warn=True, warmstart=None, **kwargs):
    r"""Entropic OT plan, as ot.sinkhorn.

    Solves min_T <T, M> + reg * sum T log T over T 1 = a, T^T 1 = b.

    a, b : (n,), (m,) histograms; None or [] means uniform.  M : (n, m) cost.  reg > 0.
    method : 'sinkhorn' (kernel iterations, POT's sinkhorn_knopp), 'sinkhorn_log' (log
        domain), 'sinkhorn_stabilized' (alias of 'sinkhorn_log'), 'sinkhorn_epsilon_scaling',
        or 'auto' (gwot picks; kernel when safe).
    numItermax, stopThr : iteration budget and tolerance on the L2 column-marginal error,
        checked every 10 iterations (POT's rule).
    warmstart : (log_u, log_v), e.g. log['warmstart'] of a previous call.
    kwargs : check_every (default 10), mass_tol (default 1e-6), print_period (ignored).

    Returns the plan (n, m), or (plan, log) when log=True; log keys: 'err' (one entry, the
    final error), 'niter', 'u', 'v', 'log_u', 'log_v', 'f', 'g', 'warmstart', 'cost',
    'objective', 'status', 'method', 'message'. Non-convergence warns (UserWarning) unless
    warn=False.
    """
    b_arr = None if b is None else np.asarray(b)
    if b_arr is not None and b_arr.ndim == 2:
        raise ValueError("sinkhorn: b must be 1-D; for several histograms use gwot.sinkhorn2")
    r, dt = _solve("sinkhorn", a, b, M, reg, method, numItermax, stopThr, verbose, warn,
                   warmstart, True, kwargs)
    plan = r["plan"]
    return (plan, _log(r)) if log else plan


def sinkhorn2(a, b, M, reg, method="sinkhorn", numItermax=1000, stopThr=1e-9, verbose=False,
              log=False, warn=True, warmstart=None, **kwargs):
    r"""Entropic OT loss <T, M> of the Sinkhorn plan, as ot.sinkhorn2.

    Same arguments as gwot.sinkhorn. b may be 2-D (m, k): k histograms solved one after the
    other; the result is then an array of k losses and the log a list of k dicts.
    """
    b_arr = None if b is None else np.asarray(b)
    if b_arr is not None and b_arr.ndim == 2:
        out, logs = [], []
        for k in range(b_arr.shape[1]):
            r, dt = _solve("sinkhorn2", a, b_arr[:, k], M, reg, method, numItermax, stopThr,
                           verbose, warn, warmstart, False, kwargs)
            out.append(r["cost"])
            logs.append(_log(r))
        res = np.asarray(out, dtype=dt)
        return (res, logs) if log else res
    r, dt = _solve("sinkhorn2", a, b, M, reg, method, numItermax, stopThr, verbose, warn,
                   warmstart, bool(log), kwargs)
    cost = dt.type(r["cost"])
    if log:
        lg = _log(r)
        lg["T"] = r["plan"]
        return cost, lg
    return cost
