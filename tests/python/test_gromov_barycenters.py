"""gwot.gromov.gromov_barycenters and entropic_gromov_barycenters against POT 0.8.2.

Same iterations: the exact (CG) barycenter agrees with POT to 1e-9 (it does to rounding), the
entropic one to 1e-7; POT's random start is reproduced from random_state. For the KL loss POT
0.8.2's update is not the minimiser: pot_kl_update=True reproduces POT's first iterate, the
default reaches a much lower objective.
"""
import numpy as np
import pytest

import gwot
from peers import require

ot = require("ot", "python3-pot")


def problem(seed, sizes=(10, 12, 8), N=7):
    rng = np.random.default_rng(seed)
    Cs = []
    for s, n in enumerate(sizes):
        x = rng.standard_normal((n, 2 + s % 2))
        C = ot.dist(x, x)
        Cs.append(C / C.max())
    ps = [rng.random(n) + 0.2 for n in sizes]
    ps = [w / w.sum() for w in ps]
    lam = rng.random(len(sizes)) + 0.1
    lam = list(lam / lam.sum())
    x = rng.standard_normal((N, 2))
    C0 = ot.dist(x, x)
    return Cs, ps, ot.unif(N), lam, C0 / C0.max(), N


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("max_iter", [1, 4, 1000])
def test_gromov_barycenters_as_pot(seed, max_iter):
    Cs, ps, p, lam, C0, N = problem(seed)
    Cp, lp = ot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "square_loss", max_iter=max_iter, init_C=C0, log=True)
    Cg, lg = gwot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "square_loss", max_iter=max_iter, init_C=C0,
                                            log=True, warn=False)
    np.testing.assert_allclose(Cg, Cp, rtol=0, atol=1e-9)
    np.testing.assert_allclose(lg["err"], lp["err"], rtol=0, atol=1e-9)
    assert len(lg["T"]) == 3 and lg["T"][1].shape == (12, N)
    expected = sum(l * gwot.gromov.gw_loss(C, Cg, w, p, T) for l, C, w, T in zip(lam, Cs, ps, lg["T"]))
    assert abs(lg["value"] - expected) < 1e-12


@pytest.mark.filterwarnings("ignore:Sinkhorn did not converge")  # POT's inner solves at max_iter = 3
@pytest.mark.parametrize("loss", ["square_loss", "kl_loss"])
def test_entropic_gromov_barycenters_as_pot(loss):
    Cs, ps, p, lam, C0, N = problem(7)
    C0 = C0 + 0.05  # positive for the KL loss
    Cp = ot.gromov.entropic_gromov_barycenters(N, Cs, ps, p, lam, loss, 5e-3, max_iter=3, init_C=C0)
    Cg = gwot.gromov.entropic_gromov_barycenters(N, Cs, ps, p, lam, loss, 5e-3, max_iter=3, init_C=C0,
                                                 pot_kl_update=(loss == "kl_loss"), warn=False)
    np.testing.assert_allclose(Cg, Cp, rtol=0, atol=1e-7)


def test_random_state_is_pots_start():
    Cs, ps, p, lam, _, N = problem(4)
    Cp = ot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "square_loss", max_iter=5, random_state=11)
    Cg = gwot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "square_loss", max_iter=5, random_state=11,
                                        warn=False)
    np.testing.assert_allclose(Cg, Cp, rtol=0, atol=1e-9)


def test_kl_update_minimises_where_pots_does_not():
    Cs, ps, p, lam, C0, N = problem(5)
    C0 = C0 + 0.05
    Cp = ot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "kl_loss", max_iter=1, init_C=C0)
    Cg1 = gwot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "kl_loss", max_iter=1, init_C=C0,
                                         pot_kl_update=True, warn=False)
    np.testing.assert_allclose(Cg1, Cp, rtol=0, atol=1e-9)

    def objective(C):
        return sum(l * gwot.gromov.gromov_wasserstein2(Cs[s], C, ps[s], p, "kl_loss") for s, l in enumerate(lam))

    Cp = ot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "kl_loss", init_C=C0)
    Cg = gwot.gromov.gromov_barycenters(N, Cs, ps, p, lam, "kl_loss", init_C=C0, warn=False)
    assert objective(Cg) < 0.5 * objective(Cp)


def test_float32_and_uniform_defaults():
    Cs, _, _, _, C0, N = problem(6)
    C = gwot.gromov_barycenters(N, [C.astype(np.float32) for C in Cs], init_C=C0.astype(np.float32),
                                max_iter=3, warn=False)
    assert C.dtype == np.float32
    C64 = gwot.gromov_barycenters(N, Cs, init_C=C0, max_iter=3, warn=False)
    np.testing.assert_allclose(C, C64, atol=1e-4)
    with pytest.warns(UserWarning, match="max_iter = 3 reached"):
        gwot.gromov_barycenters(N, Cs, init_C=C0, max_iter=3)


def test_invalid_input_named():
    Cs, ps, p, lam, C0, N = problem(8)
    gb = gwot.gromov.gromov_barycenters
    with pytest.raises(ValueError, match="argument 'N'"):
        gb(0, Cs)
    with pytest.raises(ValueError, match="argument 'Cs' must be a list"):
        gb(N, Cs[0])
    with pytest.raises(ValueError, match=r"argument 'ps\[1\]'"):
        gb(N, Cs, [ps[0], ps[0], ps[2]])
    with pytest.raises(ValueError, match="argument 'lambdas' sums to 2"):
        gb(N, Cs, ps, p, [1.0, 0.5, 0.5])
    with pytest.raises(ValueError, match=r"argument 'Cs\[2\]' has a NaN"):
        gb(N, Cs[:2] + [np.full((8, 8), np.nan)])
    with pytest.raises(ValueError, match="argument 'init_C' is 3 x 3"):
        gb(N, Cs, init_C=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="argument 'random_state'"):
        gb(N, Cs, random_state="seed")
    with pytest.raises(ValueError, match="Unknown loss_fun"):
        gb(N, Cs, loss_fun="l1")
    with pytest.raises(TypeError, match="unexpected keyword"):
        gb(N, Cs, warm_start=True)
    with pytest.raises(ValueError, match="argument 'epsilon'"):
        gwot.gromov.entropic_gromov_barycenters(N, Cs, epsilon=0.0)
    with pytest.raises(ValueError, match="Unknown solver"):
        gwot.gromov.entropic_gromov_barycenters(N, Cs, solver="sgd")
