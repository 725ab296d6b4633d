"""Property tests of the Python module with hypothesis: on random valid inputs gwot agrees with
POT and scipy (the same quantities to 1e-9 for exact solvers, 1e-7 for the entropic ones run
for the same iterations) and its results keep their invariants; on invalid inputs (NaN, inf,
negative or unequal masses, wrong shapes) it raises ValueError, never crashes or returns a
silently wrong answer. Derandomised (the same examples every run) and without an example
database, so the suite is reproducible and writes nothing.
"""
import numpy as np
import pytest

import gwot
from peers import require

hypothesis = require("hypothesis", "python3-hypothesis")
ot = require("ot", "python3-pot")
optimize = require("scipy.optimize", "python3-scipy")
from hypothesis import given, settings, strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

PROFILE = settings(max_examples=60, deadline=None, derandomize=True, database=None)
finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=0.05, max_value=1.0)
bad_values = st.sampled_from([np.nan, np.inf, -np.inf, -1.0])


def hist(draw, n):
    w = np.array(draw(st.lists(positive, min_size=n, max_size=n)))
    return w / w.sum()


@st.composite
def ot_problem(draw, max_n=7):
    n, m = draw(st.integers(1, max_n)), draw(st.integers(1, max_n))
    M = draw(hnp.arrays(np.float64, (n, m), elements=st.floats(0, 10, allow_nan=False)))
    return hist(draw, n), hist(draw, m), M


@PROFILE
@given(ot_problem())
def test_emd2_equals_pot(problem):
    a, b, M = problem
    G = gwot.emd(a, b, M)
    assert np.all(G >= 0)
    np.testing.assert_allclose(G.sum(1), a, atol=1e-12)
    np.testing.assert_allclose(G.sum(0), b, atol=1e-12)
    assert abs(gwot.emd2(a, b, M) - ot.emd2(a, b, M)) <= 1e-9 * (1 + M.max())


@PROFILE
@given(ot_problem(), st.floats(0.05, 2.0))
def test_sinkhorn_equals_pot(problem, reg):
    a, b, M = problem
    G = gwot.sinkhorn(a, b, M, reg, numItermax=50, stopThr=0, warn=False)
    Gp = ot.sinkhorn(a, b, M, reg, numItermax=50, stopThr=0, warn=False)
    np.testing.assert_allclose(G, Gp, rtol=0, atol=1e-7)
    np.testing.assert_allclose(G.sum(1), a, atol=1e-12)  # the last update makes rows exact


@PROFILE
@given(hnp.arrays(np.float64, st.tuples(st.integers(0, 7), st.integers(0, 7)),
                  elements=st.floats(-50, 50, allow_nan=False)), st.booleans())
def test_linear_sum_assignment_equals_scipy(C, maximize):
    r, c = gwot.linear_sum_assignment(C, maximize=maximize)
    rs, cs = optimize.linear_sum_assignment(C, maximize=maximize)
    assert len(r) == len(rs) == min(C.shape)
    assert len(set(c.tolist())) == len(c)
    assert abs(C[r, c].sum() - C[rs, cs].sum()) <= 1e-9 * (1 + np.abs(C).sum())


@PROFILE
@given(st.integers(1, 40), st.integers(1, 40), st.integers(1, 4), st.sampled_from(["sqeuclidean", "euclidean",
                                                                                     "cityblock", "chebyshev"]),
       st.integers(0, 2**31 - 1))
def test_dist_equals_pot(n, m, d, metric, seed):
    rng = np.random.default_rng(seed)
    x, y = rng.standard_normal((n, d)), rng.standard_normal((m, d))
    np.testing.assert_allclose(gwot.dist(x, y, metric), ot.dist(x, y, metric), rtol=1e-12, atol=1e-12)


@PROFILE
@given(st.lists(finite, min_size=1, max_size=30), st.lists(finite, min_size=1, max_size=30), st.sampled_from([1, 2]))
def test_wasserstein_1d_equals_pot(u, v, p):
    u, v = np.array(u), np.array(v)
    ref = ot.wasserstein_1d(u, v, p=p)
    assert abs(gwot.wasserstein_1d(u, v, p=p) - ref) <= 1e-9 * (1 + abs(ref))


@st.composite
def unbalanced_problem(draw, max_n=6):
    n, m = draw(st.integers(1, max_n)), draw(st.integers(1, max_n))
    a = np.array(draw(st.lists(positive, min_size=n, max_size=n)))  # any masses: unbalanced
    b = np.array(draw(st.lists(positive, min_size=m, max_size=m))) * draw(st.floats(0.2, 5.0))
    M = draw(hnp.arrays(np.float64, (n, m), elements=st.floats(0, 5, allow_nan=False)))
    return a, b, M


@PROFILE
@given(unbalanced_problem(), st.floats(0.1, 2.0), st.floats(0.1, 10.0))
def test_sinkhorn_unbalanced_equals_pot(problem, reg, reg_m):
    a, b, M = problem
    G = gwot.sinkhorn_unbalanced(a, b, M, reg, reg_m, numItermax=40, stopThr=0, warn=False)
    Gp = ot.sinkhorn_unbalanced(a, b, M, reg, reg_m, numItermax=40, stopThr=0)
    np.testing.assert_allclose(G, Gp, rtol=1e-9, atol=1e-12)
    assert np.all(G >= 0)


@PROFILE
@given(st.integers(2, 6), st.integers(1, 4), st.floats(0.2, 2.0), st.integers(0, 2**31 - 1))
def test_barycenter_equals_pot(n, k, reg, seed):
    # POT's start (start='pot') and uniform weights: the same iterates as ot.barycenter.
    rng = np.random.default_rng(seed)
    A = rng.uniform(0.1, 1.0, (n, k))
    A /= A.sum(0)
    x = np.arange(n, dtype=float)[:, None]
    M = ot.dist(x, x)
    M /= M.max()
    b = gwot.barycenter(A, M, reg, numItermax=30, stopThr=0, warn=False, start="pot")
    bp = ot.barycenter(A, M, reg, numItermax=30, stopThr=0, warn=False)
    np.testing.assert_allclose(b, bp, rtol=1e-9, atol=1e-12)
    assert np.all(b >= 0)


@st.composite
def gw_problem(draw):
    n, m = draw(st.integers(2, 6)), draw(st.integers(2, 6))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    x, y = rng.standard_normal((n, 2)), rng.standard_normal((m, 2))
    return ot.dist(x, x), ot.dist(y, y), hist(draw, n), hist(draw, m)


@PROFILE
@given(gw_problem())
def test_gromov_wasserstein_invariants(problem):
    C1, C2, p, q = problem
    T, log = gwot.gromov.gromov_wasserstein(C1, C2, p, q, log=True)
    assert np.all(T >= 0)
    np.testing.assert_allclose(T.sum(1), p, atol=1e-12)
    np.testing.assert_allclose(T.sum(0), q, atol=1e-12)
    constC, hC1, hC2 = ot.gromov.init_matrix(C1, C2, p, q, "square_loss")
    assert abs(log["gw_dist"] - ot.gromov.gwloss(constC, hC1, hC2, T)) <= 1e-10 * (1 + log["gw_dist"])
    assert log["gw_dist"] >= -1e-12


# --- invalid inputs: ValueError naming the argument, never a crash ----------------------------

@PROFILE
@given(ot_problem(), bad_values, st.sampled_from(["a", "b", "M"]), st.data())
def test_bad_values_raise_value_error(problem, bad, which, data):
    a, b, M = (x.copy() for x in problem)
    target = {"a": a, "b": b, "M": M}[which]
    if which == "M" and bad == -1.0:
        return  # negative costs are valid
    idx = tuple(data.draw(st.integers(0, s - 1)) for s in target.shape)
    target[idx] = bad
    for call in (lambda: gwot.emd(a, b, M), lambda: gwot.sinkhorn(a, b, M, 0.1),
                 lambda: gwot.emd2(a, b, M)):
        with pytest.raises(ValueError, match=f"'{which}'"):
            call()


@PROFILE
@given(ot_problem(), st.floats(1.5, 10.0))
def test_unequal_masses_raise_value_error(problem, factor):
    a, b, M = problem
    with pytest.raises(ValueError):
        gwot.emd(a, b * factor, M)
    with pytest.raises(ValueError):
        gwot.sinkhorn(a, b * factor, M, 0.1)


@PROFILE
@given(ot_problem(), st.integers(1, 3))
def test_wrong_shapes_raise_value_error(problem, extra):
    a, b, M = problem
    bad_M = np.zeros((M.shape[0] + extra, M.shape[1]))
    for call in (lambda: gwot.emd(a, b, bad_M), lambda: gwot.sinkhorn(a, b, bad_M, 0.1),
                 lambda: gwot.gromov.gromov_wasserstein(bad_M, M), lambda: gwot.dist(a[:, None], b[:, None, None])):
        with pytest.raises(ValueError):
            call()
