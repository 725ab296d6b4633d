"""Exact OT on the line: gwot.emd_1d, gwot.emd2_1d and gwot.wasserstein_1d (as POT's)."""
import numpy as np

from . import _common as c


def _points(x, name):
    """A 1-D sample: shape (n,) or (n, 1), as POT accepts."""
    arr = c.as_numeric(x, name)
    if arr.ndim == 2 and arr.shape[1] == 1:
        arr = arr[:, 0]
    if arr.ndim != 1:
        raise ValueError(f"argument '{name}' must be a 1-D sample, shape (n,) or (n, 1), got shape {arr.shape}")
    return arr


def _inputs(x_a, x_b, a, b, metric):
    xa, xb = _points(x_a, "x_a"), _points(x_b, "x_b")
    ar, br = c.weights_raw(a, "a"), c.weights_raw(b, "b")
    dt = c.solver_dtype(xa, xb, ar, br)
    if not isinstance(metric, str):
        raise ValueError("argument 'metric' must be a metric name")
    return c.dense(xa, dt), c.dense(xb, dt), c.weights(a, "a", dt), c.weights(b, "b", dt), dt


def _solve(x_a, x_b, a, b, metric, p, dense, mass_tol):
    xa, xb, a, b, dt = _inputs(x_a, x_b, a, b, metric)
    # The dense plan is scattered here from the flow: np.zeros takes its pages from the OS
    # already zeroed, where the C++ plan would be written twice.
    r = c.lowlevel("emd_1d", dt)(xa, xb, a, b, metric, float(p), False, float(mass_tol))
    if dense:
        G = np.zeros((xa.shape[0], xb.shape[0]), dtype=dt)
        G[r["rows"], r["cols"]] = r["mass"]  # each (i, j) at most once in a monotone coupling
    else:
        import scipy.sparse as sp
        G = sp.coo_matrix((r["mass"], (r["rows"], r["cols"])), shape=(xa.shape[0], xb.shape[0]))
    return G, r["cost"], dt


def emd_1d(x_a, x_b, a=None, b=None, metric="sqeuclidean", p=1., dense=True, log=False, mass_tol=1e-6):
    """Exact OT plan between two 1-D samples, as ot.emd_1d: the monotone coupling of the
    sorted supports (exact for the convex costs below, O(n log n + m log m)).

    x_a, x_b : (n,) or (n, 1) points.  a, b : weights, None = uniform; equal total mass
        (relative tolerance mass_tol, where POT asserts 7 decimals).
    metric : 'sqeuclidean' (x - y)^2; 'euclidean', 'cityblock', 'chebyshev' |x - y|;
        'minkowski' |x - y|^p (the p-th power, as POT). Other metrics are a ValueError.
    dense : the (n, m) plan as an array; False: a scipy.sparse.coo_matrix of its non-zero
        entries. log : also return {'cost': cost}.
    """
    G, cost, _ = _solve(x_a, x_b, a, b, metric, p, dense, mass_tol)
    return (G, {"cost": cost}) if log else G


def emd2_1d(x_a, x_b, a=None, b=None, metric="sqeuclidean", p=1., dense=True, log=False, mass_tol=1e-6):
    """The cost of emd_1d's plan, as ot.emd2_1d; log=True returns (cost, {'G': plan}). The
    plan is built only for the log, so large samples need O(n + m) memory."""
    if log:
        G, cost, dt = _solve(x_a, x_b, a, b, metric, p, dense, mass_tol)
        return dt.type(cost), {"G": G}
    xa, xb, a, b, dt = _inputs(x_a, x_b, a, b, metric)
    return dt.type(c.lowlevel("emd2_1d", dt)(xa, xb, a, b, metric, float(p), float(mass_tol)))


def wasserstein_1d(u_values, v_values, u_weights=None, v_weights=None, p=1, require_sort=True,
                   mass_tol=1e-6):
    """W_p^p between 1-D weighted samples, as ot.wasserstein_1d (which also returns the p-th
    power): the integral over [0, 1] of |F_u^-1 - F_v^-1|^p. Values (n,) or batched (n, k)
    (then weights (n,) or (n, k), and the result has k entries). p >= 1. With
    require_sort=False the values must already be sorted along axis 0 (checked: a
    ValueError, where POT returns a wrong number)."""
    u = c.as_numeric(u_values, "u_values")
    v = c.as_numeric(v_values, "v_values")
    if u.ndim != v.ndim or u.ndim not in (1, 2) or (u.ndim == 2 and u.shape[1] != v.shape[1]):
        raise ValueError(f"arguments 'u_values' and 'v_values' must both be (n,) or both (n, k) with the "
                         f"same k, got shapes {u.shape} and {v.shape}")
    uw = None if u_weights is None else c.as_numeric(u_weights, "u_weights")
    vw = None if v_weights is None else c.as_numeric(v_weights, "v_weights")
    dt = c.solver_dtype(u, v, uw, vw)
    f = c.lowlevel("wasserstein_1d", dt)

    def column(x, k):
        return np.ascontiguousarray(x if x.ndim == 1 else x[:, k], dtype=dt)

    def weight(w, k, name):
        if w is None:
            return np.empty(0, dtype=dt)
        if w.ndim not in (1, 2):
            raise ValueError(f"argument '{name}' must be (n,) or (n, k), got shape {w.shape}")
        return column(w, k)

    cols = 1 if u.ndim == 1 else u.shape[1]
    out = [f(column(u, k), column(v, k), weight(uw, k, "u_weights"), weight(vw, k, "v_weights"),
             float(p), bool(require_sort), float(mass_tol)) for k in range(cols)]
    return dt.type(out[0]) if u.ndim == 1 else np.asarray(out, dtype=dt)
