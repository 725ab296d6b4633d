"""GW barycenters: gwot.gromov.gromov_barycenters and entropic_gromov_barycenters (POT 0.8.2's
signatures; the C++ solver is gwot::gromov_barycenters, gromov_barycenter.hpp)."""
import numpy as np

from . import _common as c
from . import _gwot
from ._gromov import _loss, _SOLVERS

_KWARGS = ("warmstartT", "pot_kl_update", "warn", "check_every", "seed")
_ENTROPIC_KWARGS = _KWARGS + ("solver", "numItermax", "stopThr")


def _random_start(N, random_state, dtype):
    """POT's start: squared distances of N standard-normal points in R^2 (NumPy's stream, so
    the same matrix as POT for the same random_state), divided by their maximum."""
    if random_state is None:
        gen = np.random.mtrand._rand
    elif isinstance(random_state, np.random.RandomState):
        gen = random_state
    elif isinstance(random_state, (int, np.integer)) and not isinstance(random_state, bool):
        gen = np.random.RandomState(random_state)
    else:
        raise ValueError(f"argument 'random_state' must be None, an int or a numpy.random.RandomState, "
                         f"got {random_state!r}")
    x = gen.randn(N, 2)
    C = np.maximum((x * x).sum(1)[:, None] + (x * x).sum(1)[None, :] - 2 * x @ x.T, 0)
    np.fill_diagonal(C, 0)
    return c.dense(C / C.max() if C.max() > 0 else C, dtype)


def _inputs(func, N, Cs, ps, p, lambdas, init_C, random_state):
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < 1:
        raise ValueError(f"{func}: argument 'N' must be an int >= 1, got {N!r}")
    if isinstance(Cs, np.ndarray) and Cs.ndim == 2:
        raise ValueError(f"{func}: argument 'Cs' must be a list of matrices, got one 2-D array")
    Cs = [c.as_numeric(C, f"Cs[{s}]", ndim=2) for s, C in enumerate(Cs)]
    if ps is None:
        ps = []
    ps = [c.weights_raw(w, f"ps[{s}]") for s, w in enumerate(ps)]
    pr, lr = c.weights_raw(p, "p"), c.weights_raw(lambdas, "lambdas")
    ir = None if init_C is None else c.as_numeric(init_C, "init_C", ndim=2)
    dt = c.solver_dtype(*Cs, *ps, pr, lr, ir)
    Cs = [c.dense(C, dt) for C in Cs]
    ps = [np.empty(0, dt) if w is None else c.weights(w, f"ps[{s}]", dt) for s, w in enumerate(ps)]
    init = _random_start(int(N), random_state, dt) if ir is None else c.dense(ir, dt)
    return int(N), Cs, ps, c.weights(p, "p", dt), c.weights(lambdas, "lambdas", dt), init, dt


def _options(loss_fun, max_iter, tol, kwargs):
    o = _gwot.GromovBarycenterOptions()
    o.loss = _loss(loss_fun)
    o.max_iter = int(max_iter)
    o.tol = float(tol)
    o.warm_start_plans = bool(kwargs.get("warmstartT", False))
    o.pot_kl_update = bool(kwargs.get("pot_kl_update", False))
    if "check_every" in kwargs:
        o.check_every = int(kwargs["check_every"])
    # POT 0.8.2 runs the inner solvers with the outer max_iter.
    gw = o.gw
    gw.max_iter = int(max_iter)
    o.gw = gw
    return o


def _finish(func, r, verbose, log, kwargs):
    if verbose:
        print(r["message"])
    if kwargs.get("warn", True) and r["status"] != "converged":
        c.warn(r["message"], stacklevel=4)
    if not log:
        return r["C"]
    return r["C"], {"err": r["err"], "niter": r["niter"], "T": r["T"], "value": r["value"],
                    "inner_iterations": r["inner_iterations"],
                    "inner_not_converged": r["inner_not_converged"], "status": r["status"],
                    "message": r["message"]}


def gromov_barycenters(N, Cs, ps=None, p=None, lambdas=None, loss_fun="square_loss", max_iter=1000,
                       tol=1e-9, verbose=False, log=False, init_C=None, random_state=None, **kwargs):
    """GW barycenter of the structure matrices Cs, as ot.gromov.gromov_barycenters (POT 0.8.2):
    argmin_C sum_s lambdas[s] GW(Cs[s], C, ps[s], p) by block coordinate descent with exact GW
    solves (Peyre et al. 2016).

    N: size of the barycenter. Cs: list of (n_s, n_s) matrices. ps, p, lambdas: the spaces'
    weights, the barycenter's weights and the spaces' weights in the sum (None = uniform;
    lambdas must sum to 1). loss_fun: 'square_loss' or 'kl_loss'. max_iter, tol: outer
    iterations and the tolerance on ||C - C_prev||_F (checked at iterations 0, 10, ...); the
    inner solves run with POT 0.8.2's settings (max_iter, relative tolerance 1e-5).
    init_C: start (None: POT's random start from random_state, NumPy's stream).
    kwargs: warmstartT (start each inner solve from the last plan), pot_kl_update (POT 0.8.2's
    KL update exp(...), which is not the minimiser: docs/python.md), check_every, warn.
    Returns C, or (C, log) with log keys 'err' (the checked errors, POT's), 'niter', 'T' (the
    last plans), 'value' (the objective), 'inner_iterations', 'inner_not_converged',
    'status', 'message'. Non-convergence is a UserWarning (warn=False silences it).
    """
    c.check_kwargs("gromov_barycenters", kwargs, _KWARGS)
    N, Cs, ps, p, lambdas, init, dt = _inputs("gromov_barycenters", N, Cs, ps, p, lambdas, init_C, random_state)
    o = _options(loss_fun, max_iter, tol, kwargs)
    r = c.lowlevel("gromov_barycenters", dt)(N, Cs, ps, p, lambdas, o, init)
    return _finish("gromov_barycenters", r, verbose, log, kwargs)


def entropic_gromov_barycenters(N, Cs, ps=None, p=None, lambdas=None, loss_fun="square_loss", epsilon=0.1,
                                max_iter=1000, tol=1e-9, verbose=False, log=False, init_C=None,
                                random_state=None, **kwargs):
    """GW barycenter with entropic GW solves (regularisation epsilon), as
    ot.gromov.entropic_gromov_barycenters (POT 0.8.2; arguments as gromov_barycenters). The
    inner solves run as POT 0.8.2's: max_iter iterations, tolerance 1e-4 on ||T - T_prev||_F.
    Extra kwargs: solver ('PGD', POT's, or 'PPA'), numItermax / stopThr of the inner Sinkhorn.
    """
    c.check_kwargs("entropic_gromov_barycenters", kwargs, _ENTROPIC_KWARGS)
    N, Cs, ps, p, lambdas, init, dt = _inputs("entropic_gromov_barycenters", N, Cs, ps, p, lambdas, init_C,
                                              random_state)
    o = _options(loss_fun, max_iter, tol, kwargs)
    ent = o.entropic
    ent.max_iter = int(max_iter)
    key = str(kwargs.get("solver", "PGD")).upper()
    if key not in _SOLVERS:
        raise ValueError(f"Unknown solver '{kwargs['solver']}'; expected 'PGD' or 'PPA'")
    ent.solver = _SOLVERS[key]
    ent.warm_start_duals = False  # as entropic_gromov_wasserstein's default (POT's)
    sk = ent.sinkhorn
    sk.max_iter = int(kwargs.get("numItermax", sk.max_iter))
    sk.tol = float(kwargs.get("stopThr", sk.tol))
    ent.sinkhorn = sk
    o.entropic = ent
    r = c.lowlevel("entropic_gromov_barycenters", dt)(N, Cs, ps, p, lambdas, float(epsilon), o, init)
    return _finish("entropic_gromov_barycenters", r, verbose, log, kwargs)
