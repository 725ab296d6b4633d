"""Batched GW for many small graphs, the graph-set discrepancy and the d_sp metric.

Graphs are stacked as (count, n, n) arrays (n <= 16). Solver options are keyword arguments
named as gwot::BatchedGWOptions: solver ('proximal' | 'entropic'), beta (0.1, the GWL / SPD
convention; POT's PPA epsilon = 2 beta), outer_iter (100), inner_iter (50), outer_tol (1e-3),
inner_tol (1e-3), stopping ('per_problem' | 'batch_wide', the reference's rule), numerics
('safe' | 'reference': plain exp and +1e-10 guards, as the SPD code), exact_value (True),
num_threads (0 = OpenMP default).
"""
import numpy as np

from . import _gwot
from ._common import as_numeric, dense


def _stack(x, name, dtype=None):
    arr = as_numeric(x, name, ndim=3)
    if arr.shape[1] != arr.shape[2]:
        raise ValueError(f"argument '{name}' must have shape (count, n, n), got {arr.shape}")
    return arr


def _dtype_of(*arrays):
    return np.float32 if all(a.dtype == np.float32 for a in arrays) else np.float64


def _fn(base, dtype):
    return getattr(_gwot, base + ("_f32" if dtype == np.float32 else "_f64"))


def batched_gw(sources, targets, pairs=None, log=False, **options):
    """GW values between every source and every target graph (array (Ns, Nt)), or for the
    listed (source, target) index pairs (array (len(pairs),)). With log=True also returns a
    dict with outer_iterations, converged, log_domain_fallbacks, flops and message."""
    s, t = _stack(sources, "sources"), _stack(targets, "targets")
    dt = _dtype_of(s, t)
    r = _fn("batched_gw", dt)(dense(s, dt), dense(t, dt), None if pairs is None else [tuple(map(int, p)) for p in pairs],
                              dict(options))
    values = r.pop("values")
    return (values, r) if log else values


def graph_set_discrepancy(current, others, optimal_matching=True, matching_options=None, sparse_return=False,
                          value="squared", **options):
    """SPD's discrepancy of synergy patterns (paper Def. 4.2): `current` (T, n, n) against each
    of the sets in `others` ((B_k, m, m) arrays, B_k >= T). Returns a dict: costs (list of T x B_k
    arrays), matching (list of rho_k), matched_sum (S_k), nearest (k*), discrepancy (S_k*),
    optimal_discrepancy, per_graph (the pseudo-rewards), problems, flops, message.
    matching_options: a dict of solver options used for the matching only (sub-optimal
    matching ablation); value: 'squared' or 'root'."""
    c = _stack(current, "current")
    o = [_stack(x, f"others[{k}]") for k, x in enumerate(others)]
    dt = _dtype_of(c, *o)
    return _fn("graph_set_discrepancy", dt)(dense(c, dt), [dense(x, dt) for x in o], bool(optimal_matching),
                                            None if matching_options is None else dict(matching_options),
                                            bool(sparse_return), str(value), dict(options))


def dsp_metric(sets, subset=0, repeats=150, seed=0, compare=None, collapse_threshold=1e-9, **options):
    """The d_sp evaluation metric of the SPD reference: for each set, `repeats` times, sample
    `subset` graphs of it and of every other set (0 = smallest set size // 100) and take the
    nearest matched discrepancy; returns a dict with per_set_mean, per_set_std, mean, subset,
    problems. compare: a dict of solver options (e.g. dict(numerics='safe') beside
    numerics='reference'): every draw is solved with it too, adding compare_per_set_mean,
    compare_per_set_std, compare_mean, and the counts collapsed / compare_collapsed of pairwise
    problems at most collapse_threshold under one solver and above it under the other."""
    ss = [_stack(x, f"sets[{k}]") for k, x in enumerate(sets)]
    dt = _dtype_of(*ss)
    return _fn("dsp_metric", dt)([dense(x, dt) for x in ss], int(subset), int(repeats), int(seed), dict(options),
                                 None if compare is None else dict(compare), float(collapse_threshold))
