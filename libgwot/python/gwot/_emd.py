"""Exact OT: gwot.emd / gwot.emd2 (as ot.emd / ot.emd2) and gwot.EmdSolver."""
import numpy as np

from . import _common as c

# POT's result codes (ot.lp.emd_wrap).
INFEASIBLE, OPTIMAL, UNBOUNDED, MAX_ITER_REACHED = 0, 1, 2, 3
_MAX_ITER_MESSAGE = "numItermax reached before optimality. Try to increase numItermax."


def _prepare(a, b, M):
    M = c.as_numeric(M, "M", ndim=2)
    ar, br = c.weights_raw(a, "a"), c.weights_raw(b, "b")
    dt = c.solver_dtype(M, ar, br)
    return c.weights(a, "a", dt), c.weights(b, "b", dt), c.dense(M, dt), dt


def _finish(r, stacklevel):
    if r["status"] == "optimal":
        code, warning = OPTIMAL, None
    else:  # max_iterations: feasible, not proven optimal
        code, warning = MAX_ITER_REACHED, _MAX_ITER_MESSAGE
        c.warn(warning, stacklevel=stacklevel)
    log = {"cost": r["cost"], "u": r["u"], "v": r["v"], "warning": warning,
           "result_code": code, "niter": r["niter"], "status": r["status"],
           "message": r["message"]}
    return r["plan"], log


def emd(a, b, M, numItermax=100000, log=False, center_dual=True, numThreads=1, **kwargs):
    """Exact OT plan by the network simplex, as ot.emd.

    a, b : (n,), (m,) histograms of equal mass (None or [] = uniform).  M : (n, m) cost.
    numItermax : pivot budget; when reached the (feasible) plan is returned with a
        UserWarning and log['result_code'] == 3, as POT.
    center_dual : shift the duals so that a . u == b . v (POT's center_ot_dual).
    numThreads : accepted for POT compatibility; the simplex is sequential.
    kwargs : mass_tol (relative mass-mismatch tolerance, default 1e-6; a larger mismatch is
        a ValueError, where POT asserts).

    Returns the plan (dtype float32 for float32 inputs, else float64), or (plan, log) with
    log keys 'cost', 'u', 'v', 'warning', 'result_code', 'niter', 'status', 'message'.
    """
    c.check_kwargs("emd", kwargs, ("mass_tol",))
    a, b, M, dt = _prepare(a, b, M)
    r = c.lowlevel("emd", dt)(a, b, M, int(numItermax), bool(center_dual),
                              float(kwargs.get("mass_tol", 1e-6)))
    plan, lg = _finish(r, stacklevel=4)
    return (plan, lg) if log else plan


def emd2(a, b, M, processes=1, numItermax=100000, log=False, return_matrix=False,
         center_dual=True, numThreads=1, **kwargs):
    """Exact OT cost <T, M>, as ot.emd2 (same arguments as gwot.emd; processes and
    numThreads are accepted for compatibility). With log=True returns (cost, log), and with
    return_matrix=True the log also holds the plan under 'G'. b may be 2-D (m, k): an array
    of k costs (and a list of k logs)."""
    c.check_kwargs("emd2", kwargs, ("mass_tol",))
    mass_tol = float(kwargs.get("mass_tol", 1e-6))
    b_arr = None if b is None else np.asarray(b)
    if b_arr is not None and b_arr.ndim == 2:
        res = [emd2(a, b_arr[:, k], M, numItermax=numItermax, log=True,
                    return_matrix=return_matrix, center_dual=center_dual,
                    mass_tol=mass_tol) for k in range(b_arr.shape[1])]
        costs = np.asarray([x[0] for x in res])
        return (costs, [x[1] for x in res]) if log else costs
    a, b, M, dt = _prepare(a, b, M)
    r = c.lowlevel("emd", dt)(a, b, M, int(numItermax), bool(center_dual), mass_tol)
    plan, lg = _finish(r, stacklevel=4)
    cost = dt.type(r["cost"])
    if return_matrix:
        lg["G"] = plan
    return (cost, lg) if (log or return_matrix) else cost


class EmdSolver:
    """Reusable exact OT solver for fixed histograms a, b (gwot::EmdSolver): each solve(M)
    starts from the optimal basis of the previous one, which is much faster when M changes
    little. Thread-safe (calls on one object are serialised); solve releases the GIL.

    >>> s = EmdSolver(a, b); G = s.solve(M1); G2, log = s.solve(M2, log=True)
    """

    def __init__(self, a, b, numItermax=100000, center_dual=True, dtype=None, mass_tol=1e-6):
        ar, br = c.weights_raw(a, "a"), c.weights_raw(b, "b")
        dt = np.dtype(dtype) if dtype is not None else c.solver_dtype(ar, br)
        if dt not in c._FLOAT_DTYPES:
            raise ValueError(f"EmdSolver: dtype must be float32 or float64, got {dt}")
        self.dtype = dt
        self._solver = c.lowlevel("EmdSolver", dt)(
            c.weights(a, "a", dt), c.weights(b, "b", dt), int(numItermax), bool(center_dual),
            float(mass_tol))

    def solve(self, M, log=False):
        M = c.dense(c.as_numeric(M, "M", ndim=2), self.dtype)
        plan, lg = _finish(self._solver.solve(M), stacklevel=4)
        return (plan, lg) if log else plan

    def reset(self):
        """Forget the stored basis: the next solve starts cold."""
        self._solver.reset()
