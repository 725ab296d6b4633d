"""Gromov-Wasserstein solvers with the names and conventions of ot.gromov (POT >= 0.9)."""
import numpy as np

from . import _common as c
from . import _gwot
from ._sinkhorn import _method as _sinkhorn_method

_LOSSES = {"square_loss": _gwot.GWLoss.Square, "kl_loss": _gwot.GWLoss.KL}
_SOLVERS = {"PGD": _gwot.EntropicSolver.PGD, "PPA": _gwot.EntropicSolver.PPA}

# kwargs understood by the conditional-gradient solvers: POT 0.8.2's cg names (numItermax,
# stopThr, stopThr2), POT's numItermaxEmd and verbose, and gwot's extensions.
_CG_KWARGS = ("numItermax", "stopThr", "stopThr2", "numItermaxEmd", "verbose", "warn",
              "mass_tol", "warm_start_emd")
# kwargs of the entropic solvers: POT >= 0.9 passes them to the inner Sinkhorn (numItermax,
# stopThr, method); check_every, relative_l1_tol, warn and mass_tol are gwot's.
_ENTROPIC_KWARGS = ("numItermax", "stopThr", "method", "check_every", "inner_check_every",
                    "relative_l1_tol", "warn", "mass_tol")


def _loss(loss_fun):
    if loss_fun not in _LOSSES:
        raise ValueError(f"Unknown loss_fun '{loss_fun}'; expected 'square_loss' or 'kl_loss'")
    return _LOSSES[loss_fun]


def _symmetry(symmetric):
    if symmetric is None:
        return _gwot.Symmetry.Auto
    if isinstance(symmetric, (bool, np.bool_)):
        return _gwot.Symmetry.Symmetric if symmetric else _gwot.Symmetry.Asymmetric
    raise ValueError(f"symmetric must be None, True or False, got {symmetric!r}")


def _raw_struct(C, name):
    return C if c.is_sparse(C) else c.as_numeric(C, name, ndim=2)


def _prepare(M, C1, C2, p, q, G0, sparse_ok):
    """Validated, converted inputs and the solver dtype; sparse is True when C1, C2 are
    passed to the sparse overloads (both become CSR), otherwise both are dense."""
    C1r, C2r = _raw_struct(C1, "C1"), _raw_struct(C2, "C2")
    Mr = None if M is None else c.as_numeric(M, "M", ndim=2)
    G0r = None if G0 is None else c.as_numeric(G0, "G0", ndim=2)
    pr, qr = c.weights_raw(p, "p"), c.weights_raw(q, "q")
    dt = c.solver_dtype(C1r, C2r, Mr, pr, qr, G0r)
    sparse = c.is_sparse(C1r) or c.is_sparse(C2r)
    if sparse and sparse_ok:
        C1, C2 = c.sparse_csr(C1r, "C1", dt), c.sparse_csr(C2r, "C2", dt)
    else:
        sparse = False
        C1 = c.dense(C1r.toarray() if c.is_sparse(C1r) else C1r, dt)
        C2 = c.dense(C2r.toarray() if c.is_sparse(C2r) else C2r, dt)
    M = None if Mr is None else c.dense(Mr, dt)
    G0 = c.empty_matrix(dt) if G0r is None else c.dense(G0r, dt)
    return M, C1, C2, c.weights(p, "p", dt), c.weights(q, "q", dt), G0, dt, sparse


def _report(func, r, verbose, warn):
    if verbose:
        print(f"{func}: {r['message']}")
    if warn and r["status"] == "max_iterations":
        c.warn(f"{func} did not converge: {r['message']}. You might want to increase max_iter.",
               stacklevel=5)
    elif warn and r["status"] == "numerical_failure":
        c.warn(f"{func}: numerical errors ({r['message']})", stacklevel=5)


def _log(r, fused):
    lg = {"loss": list(r["history"]), "u": r["u"], "v": r["v"], "niter": r["niter"],
          "err": [r["err"]], "inner_iterations": r["inner_iterations"], "status": r["status"],
          "message": r["message"]}
    if fused:
        lg.update(fgw_dist=r["value"], gw_part=r["gw_part"], linear_part=r["linear_part"])
    else:
        lg["gw_dist"] = r["value"]
    return lg


def _value(r, dt, lg, log):
    """What the ...2 variants return: the value in the solver's dtype, with log=True also the
    log, which then holds the plan as log['T'] (POT's convention)."""
    value = dt.type(r["value"])
    if log:
        lg["T"] = r["plan"]
        return value, lg
    return value


# --- conditional gradient --------------------------------------------------------------------

def _cg(func, M, C1, C2, p, q, loss_fun, symmetric, alpha, armijo, G0, max_iter, tol_rel,
        tol_abs, kwargs):
    c.check_kwargs(func, kwargs, _CG_KWARGS)
    if armijo:
        raise NotImplementedError(f"{func}: armijo line search is not supported by gwot "
                                  "(the exact quadratic line search is used)")
    opt = _gwot.GromovOptions()
    opt.loss = _loss(loss_fun)
    opt.symmetry = _symmetry(symmetric)
    opt.max_iter = int(kwargs.get("numItermax", max_iter))
    opt.tol_rel = float(kwargs.get("stopThr", tol_rel))
    opt.tol_abs = float(kwargs.get("stopThr2", tol_abs))
    if "numItermaxEmd" in kwargs:
        opt.emd.max_iter = int(kwargs["numItermaxEmd"])
    if "mass_tol" in kwargs:
        opt.mass_tol = float(kwargs["mass_tol"])
    if "warm_start_emd" in kwargs:
        opt.warm_start_emd = bool(kwargs["warm_start_emd"])
    fused = M is not None
    M, C1, C2, p, q, G0, dt, sparse = _prepare(M, C1, C2, p, q, G0, sparse_ok=not fused)
    if fused:
        r = c.lowlevel("fused_gromov_wasserstein", dt)(M, C1, C2, p, q, float(alpha), opt, G0)
    elif sparse:
        r = c.lowlevel("gromov_wasserstein_sparse", dt)(C1, C2, p, q, opt, G0)
    else:
        r = c.lowlevel("gromov_wasserstein", dt)(C1, C2, p, q, opt, G0)
    _report(func, r, bool(kwargs.get("verbose", False)), bool(kwargs.get("warn", True)))
    return r, dt, _log(r, fused)


def gromov_wasserstein(C1, C2, p=None, q=None, loss_fun="square_loss", symmetric=None,
                       log=False, armijo=False, G0=None, max_iter=1e4, tol_rel=1e-9,
                       tol_abs=1e-9, **kwargs):
    """Exact Gromov-Wasserstein plan by conditional gradient, as ot.gromov.gromov_wasserstein.

    C1 (n, n), C2 (m, m): structure matrices, dense or scipy.sparse (square loss; sparse
    matrices use the sparse C++ solver). p, q: node weights (None = uniform). loss_fun:
    'square_loss' or 'kl_loss'. symmetric: None (tested), True or False. G0: start plan in
    Pi(p, q) (None = p q^T). armijo=True raises NotImplementedError.
    kwargs: numItermax / stopThr / stopThr2 (POT 0.8.2 names of max_iter / tol_rel /
    tol_abs), numItermaxEmd, verbose, warn (default True: UserWarning when max_iter is
    reached), mass_tol, warm_start_emd.

    Returns the plan, or (plan, log) with log keys 'gw_dist', 'loss' (objective history),
    'u', 'v', 'niter', 'err', 'inner_iterations', 'status', 'message'.
    """
    r, dt, lg = _cg("gromov_wasserstein", None, C1, C2, p, q, loss_fun, symmetric, None,
                    armijo, G0, max_iter, tol_rel, tol_abs, kwargs)
    return (r["plan"], lg) if log else r["plan"]


def gromov_wasserstein2(C1, C2, p=None, q=None, loss_fun="square_loss", symmetric=None,
                        log=False, armijo=False, G0=None, max_iter=1e4, tol_rel=1e-9,
                        tol_abs=1e-9, **kwargs):
    """GW discrepancy of gromov_wasserstein's plan, as ot.gromov.gromov_wasserstein2; with
    log=True returns (value, log) and log['T'] holds the plan."""
    r, dt, lg = _cg("gromov_wasserstein2", None, C1, C2, p, q, loss_fun, symmetric, None,
                    armijo, G0, max_iter, tol_rel, tol_abs, kwargs)
    return _value(r, dt, lg, log)


def fused_gromov_wasserstein(M, C1, C2, p=None, q=None, loss_fun="square_loss", symmetric=None,
                             alpha=0.5, armijo=False, G0=None, log=False, max_iter=1e4,
                             tol_rel=1e-9, tol_abs=1e-9, **kwargs):
    """Fused GW plan, objective (1 - alpha) <M, T> + alpha GW(T), as
    ot.gromov.fused_gromov_wasserstein. Sparse C1, C2 are densified. Log keys as
    gromov_wasserstein, with 'fgw_dist' (the fused value), 'gw_part', 'linear_part'."""
    r, dt, lg = _cg("fused_gromov_wasserstein", M, C1, C2, p, q, loss_fun, symmetric, alpha,
                    armijo, G0, max_iter, tol_rel, tol_abs, kwargs)
    return (r["plan"], lg) if log else r["plan"]


def fused_gromov_wasserstein2(M, C1, C2, p=None, q=None, loss_fun="square_loss", symmetric=None,
                              alpha=0.5, armijo=False, G0=None, log=False, max_iter=1e4,
                              tol_rel=1e-9, tol_abs=1e-9, **kwargs):
    """Fused GW value, as ot.gromov.fused_gromov_wasserstein2 (log['T'] holds the plan)."""
    r, dt, lg = _cg("fused_gromov_wasserstein2", M, C1, C2, p, q, loss_fun, symmetric, alpha,
                    armijo, G0, max_iter, tol_rel, tol_abs, kwargs)
    return _value(r, dt, lg, log)


# --- entropic / proximal ---------------------------------------------------------------------

def _entropic(func, M, C1, C2, p, q, loss_fun, epsilon, symmetric, alpha, G0, max_iter, tol,
              solver, warmstart, verbose, kwargs):
    c.check_kwargs(func, kwargs, _ENTROPIC_KWARGS)
    key = str(solver).upper()
    if key not in _SOLVERS:
        raise ValueError(f"Unknown solver '{solver}'; expected 'PGD' or 'PPA'")
    opt = _gwot.EntropicGromovOptions()
    opt.loss = _loss(loss_fun)
    opt.symmetry = _symmetry(symmetric)
    opt.solver = _SOLVERS[key]
    opt.max_iter = int(max_iter)
    opt.tol = float(tol)
    opt.warm_start_duals = bool(warmstart)
    sk = opt.sinkhorn
    sk.max_iter = int(kwargs.get("numItermax", sk.max_iter))
    sk.tol = float(kwargs.get("stopThr", sk.tol))
    if "method" in kwargs:
        sk.method = _sinkhorn_method(kwargs["method"])
    if "inner_check_every" in kwargs:
        sk.check_every = int(kwargs["inner_check_every"])
    opt.sinkhorn = sk
    if "check_every" in kwargs:
        opt.check_every = int(kwargs["check_every"])
    if "relative_l1_tol" in kwargs:
        opt.relative_l1_tol = float(kwargs["relative_l1_tol"])
    if "mass_tol" in kwargs:
        opt.mass_tol = float(kwargs["mass_tol"])
    fused = M is not None
    M, C1, C2, p, q, G0, dt, sparse = _prepare(M, C1, C2, p, q, G0, sparse_ok=True)
    base = "entropic_fused_gromov_wasserstein" if fused else "entropic_gromov_wasserstein"
    fn = c.lowlevel(base + ("_sparse" if sparse else ""), dt)
    if fused:
        r = fn(M, C1, C2, p, q, float(epsilon), float(alpha), opt, G0)
    else:
        r = fn(C1, C2, p, q, float(epsilon), opt, G0)
    _report(func, r, verbose, bool(kwargs.get("warn", True)))
    return r, dt, _log(r, fused)


def entropic_gromov_wasserstein(C1, C2, p=None, q=None, loss_fun="square_loss", epsilon=0.1,
                                symmetric=None, G0=None, max_iter=1000, tol=1e-9, solver="PGD",
                                warmstart=False, verbose=False, log=False, **kwargs):
    """Entropic GW plan, as ot.gromov.entropic_gromov_wasserstein (POT >= 0.9 signature).

    solver: 'PGD' (projected gradient, Peyre et al. 2016) or 'PPA' (proximal point, Xu et
    al. 2019). max_iter / tol: outer iterations and the tolerance on ||T - T_prev||_F
    (checked every 10). warmstart: keep the Sinkhorn duals between outer iterations.
    C1, C2 may be scipy.sparse (square loss). kwargs: numItermax / stopThr / method of the
    inner Sinkhorn, and gwot's check_every, relative_l1_tol, warn, mass_tol.
    Returns the plan or (plan, log), log keys 'gw_dist', 'loss', 'err', 'u', 'v', 'niter',
    'inner_iterations', 'status', 'message'.
    """
    r, dt, lg = _entropic("entropic_gromov_wasserstein", None, C1, C2, p, q, loss_fun, epsilon,
                          symmetric, None, G0, max_iter, tol, solver, warmstart, verbose, kwargs)
    return (r["plan"], lg) if log else r["plan"]


def entropic_gromov_wasserstein2(C1, C2, p=None, q=None, loss_fun="square_loss", epsilon=0.1,
                                 symmetric=None, G0=None, max_iter=1000, tol=1e-9, solver="PGD",
                                 warmstart=False, verbose=False, log=False, **kwargs):
    """GW value (no entropy term) of entropic_gromov_wasserstein's plan, as
    ot.gromov.entropic_gromov_wasserstein2 (log['T'] holds the plan)."""
    r, dt, lg = _entropic("entropic_gromov_wasserstein2", None, C1, C2, p, q, loss_fun, epsilon,
                          symmetric, None, G0, max_iter, tol, solver, warmstart, verbose, kwargs)
    return _value(r, dt, lg, log)


def entropic_fused_gromov_wasserstein(M, C1, C2, p=None, q=None, loss_fun="square_loss",
                                      epsilon=0.1, symmetric=None, alpha=0.5, G0=None,
                                      max_iter=1000, tol=1e-9, solver="PGD", warmstart=False,
                                      verbose=False, log=False, **kwargs):
    """Entropic fused GW plan, as ot.gromov.entropic_fused_gromov_wasserstein (POT >= 0.9);
    log has 'fgw_dist'."""
    r, dt, lg = _entropic("entropic_fused_gromov_wasserstein", M, C1, C2, p, q, loss_fun,
                          epsilon, symmetric, alpha, G0, max_iter, tol, solver, warmstart,
                          verbose, kwargs)
    return (r["plan"], lg) if log else r["plan"]


def entropic_fused_gromov_wasserstein2(M, C1, C2, p=None, q=None, loss_fun="square_loss",
                                       epsilon=0.1, symmetric=None, alpha=0.5, G0=None,
                                       max_iter=1000, tol=1e-9, solver="PGD", warmstart=False,
                                       verbose=False, log=False, **kwargs):
    """Entropic fused GW value, as ot.gromov.entropic_fused_gromov_wasserstein2."""
    r, dt, lg = _entropic("entropic_fused_gromov_wasserstein2", M, C1, C2, p, q, loss_fun,
                          epsilon, symmetric, alpha, G0, max_iter, tol, solver, warmstart,
                          verbose, kwargs)
    return _value(r, dt, lg, log)


# --- helpers ---------------------------------------------------------------------------------

def _dense_helper_inputs(C1, C2, p, q, T):
    C1 = c.as_numeric(C1, "C1", ndim=2)
    C2 = c.as_numeric(C2, "C2", ndim=2)
    T = c.as_numeric(T, "T", ndim=2)
    pr, qr = c.weights_raw(p, "p"), c.weights_raw(q, "q")
    dt = c.solver_dtype(C1, C2, T, pr, qr)
    return (c.dense(C1, dt), c.dense(C2, dt), c.weights(p, "p", dt), c.weights(q, "q", dt),
            c.dense(T, dt), dt)


def gw_tensor_product(C1, C2, p, q, T, loss_fun="square_loss"):
    """L (x) T (n, m) for the loss, POT's tensor_product of init_matrix(C1, C2, p, q)."""
    C1, C2, p, q, T, dt = _dense_helper_inputs(C1, C2, p, q, T)
    return c.lowlevel("gw_tensor_product", dt)(C1, C2, p, q, T, _loss(loss_fun))


def gw_loss(C1, C2, p, q, T, loss_fun="square_loss"):
    """GW(T) = <L (x) T, T>, POT's gwloss."""
    C1, C2, p, q, T, dt = _dense_helper_inputs(C1, C2, p, q, T)
    return c.lowlevel("gw_loss", dt)(C1, C2, p, q, T, _loss(loss_fun))


def gromov_gradients(C1, C2, p, q, T, u=None, v=None, loss_fun="square_loss"):
    """Gradients of the GW value at the plan T (POT's gromov_wasserstein2 gradients):
    dict with 'C1', 'C2' and, when the duals u, v (log['u'], log['v']) are given, 'p', 'q'."""
    C1, C2, p, q, T, dt = _dense_helper_inputs(C1, C2, p, q, T)
    u = np.empty(0, dt) if u is None else c.dense(c.as_numeric(u, "u", ndim=1), dt)
    v = np.empty(0, dt) if v is None else c.dense(c.as_numeric(v, "v", ndim=1), dt)
    g = c.lowlevel("gromov_gradients", dt)(C1, C2, p, q, T, u, v, _loss(loss_fun))
    return {k: val for k, val in g.items() if val.size > 0 or k in ("C1", "C2")}


def gw_distance(value):
    """GW distance of Memoli (0.5 sqrt(value)) from a squared-loss discrepancy."""
    return _gwot.gw_distance(float(value))
