"""POT's helpers, 1-D and unbalanced solvers in gwot (unif, dist, emd_1d, emd2_1d, wasserstein_1d,
sinkhorn_unbalanced, sinkhorn_unbalanced2) against
POT 0.8.2 and scipy on random cases, and their errors on invalid input.

Tolerances: 1e-12 relative for the distances and the exact 1-D solvers (same formulas; the
product form of the Euclidean distances, used from 48 coordinates as POT does, to 1e-9); 1e-7
for the unbalanced Sinkhorn (the same iterations).
"""
import numpy as np
import pytest

import gwot
from peers import require

ot = require("ot", "python3-pot")
distance = require("scipy.spatial.distance", "python3-scipy")
sp = require("scipy.sparse", "python3-scipy")


def hist(rng, n):
    x = rng.random(n) + 0.1
    return x / x.sum()


# --- unif, dist ----------------------------------------------------------------------------

def test_unif_as_pot():
    for n in (1, 3, 100):
        np.testing.assert_array_equal(gwot.unif(n), ot.unif(n))
    assert gwot.unif(4, type_as=np.zeros(2, dtype=np.float32)).dtype == np.float32
    for bad in (0, -2, 2.5, True):
        with pytest.raises(ValueError, match="argument 'n'"):
            gwot.unif(bad)


@pytest.mark.parametrize("metric", ["sqeuclidean", "euclidean", "cityblock", "chebyshev", "minkowski",
                                    "cosine", "correlation", "canberra", "braycurtis", "hamming"])
@pytest.mark.parametrize("d", [1, 3, 20, 64])
def test_dist_as_pot(metric, d):
    rng = np.random.default_rng(d)
    x, y = rng.normal(size=(15, d)), rng.normal(size=(11, d))
    if metric == "hamming":  # a few equal coordinates, so that the fraction is not always 1
        y[:, 0] = x[:11, 0]
    if metric == "correlation" and d == 1:
        pytest.skip("a 1-coordinate row is constant: the correlation distance is undefined")
    got = gwot.dist(x, y, metric=metric)
    # POT 0.8.2's dist passes w=None to SciPy 1.10's hamming, which fails: SciPy is the peer there.
    want = distance.cdist(x, y, "hamming") if metric == "hamming" else ot.dist(x, y, metric=metric)
    assert got.shape == (15, 11) and got.dtype == np.float64
    tol = 1e-9 if metric in ("sqeuclidean", "euclidean") and d >= 48 else 1e-12
    np.testing.assert_allclose(got, want, rtol=tol, atol=tol)


def test_dist_minkowski_exponent_and_weights_as_scipy():
    rng = np.random.default_rng(5)
    x, y = rng.random((8, 4)), rng.random((6, 4))
    for p in (1, 1.5, 3):
        np.testing.assert_allclose(gwot.dist(x, y, "minkowski", p=p), ot.dist(x, y, "minkowski", p=p), rtol=1e-12)
        w = rng.random(4)
        np.testing.assert_allclose(gwot.dist(x, y, "minkowski", p=p, w=w),
                                   distance.cdist(x, y, "minkowski", p=p, w=w), rtol=1e-12)


def test_dist_defaults_dtypes_and_errors():
    rng = np.random.default_rng(6)
    x = rng.random((5, 3))
    np.testing.assert_allclose(gwot.dist(x), ot.dist(x), rtol=1e-12, atol=1e-15)
    f = gwot.dist(x.astype(np.float32), metric="cityblock")
    assert f.dtype == np.float32
    np.testing.assert_allclose(f, ot.dist(x, x, "cityblock"), rtol=1e-6)
    with pytest.raises(ValueError, match="unknown metric 'jaccardish'"):
        gwot.dist(x, x, metric="jaccardish")
    with pytest.raises(ValueError, match="callables are not supported"):
        gwot.dist(x, x, metric=lambda u, v: 0.0)
    with pytest.raises(ValueError, match="argument 'x1' must be a 2-D array"):
        gwot.dist(np.arange(3.0))
    with pytest.raises(ValueError, match="argument 'X2' has 2 columns, X1 has 3"):
        gwot.dist(x, rng.random((4, 2)))
    z = x.copy()
    z[2] = 0.0
    with pytest.raises(ValueError, match="row 2 is zero: its cosine distance is undefined"):
        gwot.dist(z, x, "cosine")
    with pytest.raises(ValueError, match="used by metric 'minkowski' only"):
        gwot.dist(x, x, "cityblock", w=np.ones(3))
    bad = x.copy()
    bad[1, 1] = np.nan
    with pytest.raises(ValueError, match="argument 'X1' has a NaN entry at \\(1, 1\\)"):
        gwot.dist(bad, x)


# --- emd_1d, emd2_1d, wasserstein_1d ---------------------------------------------------------

@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("metric,p", [("sqeuclidean", 1.0), ("euclidean", 1.0), ("cityblock", 1.0),
                                      ("minkowski", 1.5), ("minkowski", 3.0)])
def test_emd_1d_as_pot(seed, metric, p):
    rng = np.random.default_rng(seed)
    n, m = 3 + seed, 9 - seed
    xa, xb = rng.normal(size=n), rng.normal(scale=2.0, size=m)
    a, b = hist(rng, n), hist(rng, m)
    G, lg = gwot.emd_1d(xa, xb, a, b, metric=metric, p=p, log=True)
    Gp, lgp = ot.emd_1d(xa, xb, a, b, metric=metric, p=p, log=True)
    np.testing.assert_allclose(G, Gp, rtol=1e-12, atol=1e-15)
    assert lg["cost"] == pytest.approx(lgp["cost"], rel=1e-12)
    assert gwot.emd2_1d(xa, xb, a, b, metric=metric, p=p) == pytest.approx(
        ot.emd2_1d(xa, xb, a, b, metric=metric, p=p), rel=1e-12)
    # (n, 1) columns, uniform weights, the sparse plan.
    S = gwot.emd_1d(xa[:, None], xb[:, None], metric=metric, p=p, dense=False)
    assert sp.issparse(S)
    np.testing.assert_allclose(S.toarray(), ot.emd_1d(xa, xb, metric=metric, p=p), rtol=1e-12, atol=1e-15)
    cost, lg2 = gwot.emd2_1d(xa, xb, a, b, metric=metric, p=p, log=True)
    np.testing.assert_allclose(lg2["G"], Gp, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("p", [1, 2, 2.5])
def test_wasserstein_1d_as_pot(seed, p):
    rng = np.random.default_rng(100 + seed)
    n, m = 1 + seed, 8 - seed
    u, v = rng.normal(size=n), rng.normal(size=m)
    uw, vw = hist(rng, n), hist(rng, m)
    assert gwot.wasserstein_1d(u, v, uw, vw, p=p) == pytest.approx(ot.wasserstein_1d(u, v, uw, vw, p=p), rel=1e-12)
    assert gwot.wasserstein_1d(u, v, p=p) == pytest.approx(ot.wasserstein_1d(u, v, p=p), rel=1e-12)
    # Batched: k columns at once, with shared and per-column weights.
    U, V = rng.normal(size=(n, 3)), rng.normal(size=(m, 3))
    np.testing.assert_allclose(gwot.wasserstein_1d(U, V, uw, vw, p=p), ot.wasserstein_1d(U, V, uw, vw, p=p), rtol=1e-12)
    UW = np.stack([hist(rng, n) for _ in range(3)], axis=1)
    VW = np.stack([hist(rng, m) for _ in range(3)], axis=1)
    np.testing.assert_allclose(gwot.wasserstein_1d(U, V, UW, VW, p=p), ot.wasserstein_1d(U, V, UW, VW, p=p), rtol=1e-12)


def test_one_d_dtypes_and_errors():
    rng = np.random.default_rng(7)
    x, y = rng.normal(size=5), rng.normal(size=4)
    assert gwot.emd_1d(x.astype(np.float32), y.astype(np.float32)).dtype == np.float32
    assert gwot.emd2_1d(x.astype(np.float32), y.astype(np.float32)) == pytest.approx(ot.emd2_1d(x, y), rel=1e-5)
    with pytest.raises(ValueError, match="different total mass"):
        gwot.emd_1d(x, y, np.ones(5), np.ones(4))
    with pytest.raises(ValueError, match="metric 'cosine' has no meaning on the line"):
        gwot.emd_1d(x, y, metric="cosine")
    with pytest.raises(ValueError, match="argument 'x_a' must be a 1-D sample"):
        gwot.emd_1d(rng.normal(size=(5, 2)), y)
    with pytest.raises(ValueError, match="argument 'x_b' has a NaN entry at index 2"):
        gwot.emd_1d(x, np.array([0.0, 1.0, np.nan]))
    with pytest.raises(ValueError, match="argument 'p' must be finite and >= 1"):
        gwot.wasserstein_1d(x, y, p=0.5)
    with pytest.raises(ValueError, match="'u_values' is not sorted"):
        gwot.wasserstein_1d(np.array([2.0, 1.0]), y, require_sort=False)
    with pytest.raises(ValueError, match="must both be \\(n,\\) or both \\(n, k\\)"):
        gwot.wasserstein_1d(x, rng.normal(size=(4, 2)))
    with pytest.raises(ValueError, match="argument 'u_weights' has size 2 but the length of u_values is 5"):
        gwot.wasserstein_1d(x, y, np.array([0.5, 0.5]))


# --- sinkhorn_unbalanced, sinkhorn_unbalanced2 ------------------------------------------------

@pytest.mark.parametrize("seed,n,m,reg,reg_m", [(0, 20, 30, 0.1, 1.0), (1, 40, 25, 0.05, 0.5),
                                                (2, 7, 7, 1.0, 10.0), (3, 30, 30, 0.5, 0.1)])
def test_sinkhorn_unbalanced_as_pot(seed, n, m, reg, reg_m):
    rng = np.random.default_rng(seed)
    x, y = rng.random((n, 2)), rng.random((m, 2))
    M = ot.dist(x, y)
    a, b = hist(rng, n), 2.0 * hist(rng, m)  # different totals
    G, lg = gwot.sinkhorn_unbalanced(a, b, M, reg, reg_m, stopThr=1e-9, log=True)
    Gp, lgp = ot.sinkhorn_unbalanced(a, b, M, reg, reg_m, stopThr=1e-9, log=True)
    assert lg["niter"] == len(lgp["err"])  # the same iterations
    np.testing.assert_allclose(G, Gp, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(lg["logu"], lgp["logu"], rtol=1e-7, atol=1e-9)
    assert gwot.sinkhorn_unbalanced2(a, b, M, reg, reg_m, stopThr=1e-9) == pytest.approx(
        ot.sinkhorn_unbalanced2(a, b, M, reg, reg_m, stopThr=1e-9), rel=1e-7)
    # Several target histograms at once, and the uniform defaults.
    B = np.stack([hist(rng, m), hist(rng, m)], axis=1)
    # (POT solves the columns together, with one stopping rule for all: run both to convergence.)
    np.testing.assert_allclose(gwot.sinkhorn_unbalanced2(a, B, M, reg, reg_m, numItermax=100000, stopThr=1e-13),
                               ot.sinkhorn_unbalanced2(a, B, M, reg, reg_m, numItermax=100000, stopThr=1e-13),
                               rtol=1e-9)
    np.testing.assert_allclose(gwot.sinkhorn_unbalanced(None, None, M, reg, reg_m),
                               ot.sinkhorn_unbalanced(np.full(n, 1 / n), np.full(m, 1 / m), M, reg, reg_m),
                               rtol=1e-7, atol=1e-12)


def test_sinkhorn_unbalanced_failures_and_errors():
    M = np.array([[0.0, 1000.0], [1000.0, 1000.0]])
    with pytest.warns(UserWarning, match="numerical failure at iteration 0"):
        G, lg = gwot.sinkhorn_unbalanced([0.5, 0.5], [0.9, 0.1], M, 1.0, 1.0, log=True)
    assert lg["status"] == "numerical_failure" and np.isfinite(G).all()
    rng = np.random.default_rng(3)
    M = rng.random((4, 3))
    with pytest.warns(UserWarning, match="max_iter reached"):
        gwot.sinkhorn_unbalanced(None, None, M, 0.01, 1.0, numItermax=2, stopThr=0)
    with pytest.raises(ValueError, match="'sinkhorn_stabilized' is not supported"):
        gwot.sinkhorn_unbalanced(None, None, M, 0.1, 1.0, method="sinkhorn_stabilized")
    with pytest.raises(ValueError, match="argument 'reg_m' must be finite and > 0"):
        gwot.sinkhorn_unbalanced(None, None, M, 0.1, 0.0)
    with pytest.raises(ValueError, match="argument 'a' has size 3 but the number of rows of M is 4"):
        gwot.sinkhorn_unbalanced(np.ones(3), None, M, 0.1, 1.0)
    assert gwot.sinkhorn_unbalanced(None, None, M.astype(np.float32), 0.1, 1.0).dtype == np.float32


# --- barycenter ----------------------------------------------------------------------------

@pytest.mark.parametrize("seed,n,k,reg", [(0, 30, 3, 0.05), (1, 50, 2, 0.01), (2, 20, 4, 0.2)])
def test_barycenter_as_pot(seed, n, k, reg):
    rng = np.random.default_rng(seed)
    x = np.linspace(0, 1, n)[:, None]
    M = ot.dist(x, x)
    A = np.stack([hist(rng, n) for _ in range(k)], axis=1)
    w = hist(rng, k)
    # start='pot': POT's iterates, weighted or not.
    b, lg = gwot.barycenter(A, M, reg, w, stopThr=1e-8, log=True, start="pot")
    bp, lgp = ot.barycenter(A, M, reg, w, stopThr=1e-8, log=True)
    assert lg["niter"] == lgp["niter"]  # the same iterations
    np.testing.assert_allclose(b, bp, rtol=1e-7, atol=1e-12)
    # The default start: with uniform weights the same barycenter as POT's at convergence ...
    conv = dict(stopThr=1e-12, numItermax=100000)
    np.testing.assert_allclose(gwot.barycenter(A, M, reg, **conv), ot.barycenter(A, M, reg, **conv),
                               rtol=1e-7, atol=1e-12)
    # ... and with non-uniform weights a different one (POT's fixed point is not the weighted
    # barycenter: tests/test_barycenter.cpp checks the optimality condition).
    assert np.abs(gwot.barycenter(A, M, reg, w, **conv) - ot.barycenter(A, M, reg, w, **conv)).max() > 1e-6


def test_barycenter_warnings_and_errors():
    n = 10
    x = np.linspace(0, 1, n)[:, None]
    M = ot.dist(x, x)
    A = np.full((n, 2), 1.0 / n)
    with pytest.warns(UserWarning, match="max_iter reached"):
        gwot.barycenter(A, M, 0.01, numItermax=3, stopThr=0)
    with pytest.raises(ValueError, match="'sinkhorn_log' is not supported"):
        gwot.barycenter(A, M, 0.1, method="sinkhorn_log")
    with pytest.raises(ValueError, match="argument 'A' column 0 sums to 2"):
        gwot.barycenter(2 * A[:, :1], M, 0.1)
    with pytest.raises(ValueError, match="argument 'M' is 9 x 9 but A has 10 rows"):
        gwot.barycenter(A, M[:9, :9], 0.1)
    with pytest.raises(ValueError, match="argument 'start' must be 'ones' or 'pot'"):
        gwot.barycenter(A, M, 0.1, start="zeros")
    with pytest.raises(ValueError, match="argument 'weights' sums to"):
        gwot.barycenter(A, M, 0.1, weights=[0.5, 0.6])
    assert gwot.barycenter(A.astype(np.float32), M.astype(np.float32), 0.1).dtype == np.float32
