"""Linear sum assignment with the conventions of scipy.optimize.linear_sum_assignment."""
import numpy as np

from . import _common as c
from . import _gwot

_ALGORITHMS = {
    "auto": _gwot.AssignmentAlgorithm.Auto,
    "jv": _gwot.AssignmentAlgorithm.JonkerVolgenant,
    "lapjv": _gwot.AssignmentAlgorithm.JonkerVolgenant,
    "sap": _gwot.AssignmentAlgorithm.ShortestAugmentingPath,
    "hungarian": _gwot.AssignmentAlgorithm.Hungarian,
}


def _solve(cost_matrix, maximize, algorithm, return_duals):
    key = str(algorithm).lower()
    if key not in _ALGORITHMS:
        raise ValueError(f"Unknown algorithm '{algorithm}'; expected one of {sorted(_ALGORITHMS)}")
    cost = np.asarray(cost_matrix)
    if cost.ndim != 2:
        raise ValueError(f"expected a matrix (2-D array), got a {cost.shape!r} array")
    if cost.dtype.kind not in "biuf":
        raise ValueError(f"expected a matrix containing numerical entries, got {cost.dtype}")
    dt = np.float32 if cost.dtype == np.float32 else np.float64
    cost = c.dense(cost, dt)
    try:
        r = c.lowlevel("linear_sum_assignment", dt)(cost, bool(maximize), _ALGORITHMS[key])
    except _gwot.InvalidArgument as e:
        raise ValueError(f"matrix contains invalid numeric entries ({e})") from None
    if r["status"] != "optimal":
        raise ValueError(f"cost matrix is infeasible ({r['message']})")
    if return_duals:
        return r["row_ind"], r["col_ind"], r["u"], r["v"]
    return r["row_ind"], r["col_ind"]


def linear_sum_assignment(cost_matrix, maximize=False, *, algorithm="auto", return_duals=False):
    """Solve the linear sum assignment problem, as scipy.optimize.linear_sum_assignment.

    cost_matrix : (nr, nc) array; +inf marks a forbidden pair (-inf when maximize=True).
    Returns (row_ind, col_ind), int64 arrays with row_ind increasing, so that
    cost_matrix[row_ind, col_ind].sum() is optimal.
    Keyword-only gwot extensions:
      algorithm : 'auto' (default), 'jv' (Jonker-Volgenant, square, finite), 'sap'
        (shortest augmenting path, rectangular / forbidden entries), 'hungarian'.
      return_duals : also return the dual potentials u (nr,), v (nc,):
        (row_ind, col_ind, u, v) with u[i] + v[j] <= C[i, j] (>= when maximising), equality on
        matched pairs, and u.sum() + v.sum() equal to the optimal cost.
    Raises ValueError("cost matrix is infeasible (...)") when no complete matching exists and
    ValueError("matrix contains invalid numeric entries (...)") for NaN or wrong-signed
    infinities, as scipy (the parenthesis holds gwot's detail).
    """
    return _solve(cost_matrix, maximize, algorithm, return_duals)


def hungarian(cost, maximize=False, return_duals=False):
    """The Kuhn-Munkres (Hungarian) method; same conventions and results as
    gwot.linear_sum_assignment(cost, maximize, algorithm='hungarian')."""
    return _solve(cost, maximize, "hungarian", return_duals)
