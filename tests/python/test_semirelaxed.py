"""gwot.gromov.semirelaxed_gromov_wasserstein(2), gwot.partition_graph and the partition
scores: the value against a direct four-index sum, the row constraint, sparse = dense C1, the
log keys, an SBM's planted blocks recovered, NMI and modularity against NumPy formulas, and the
errors."""
import numpy as np
import pytest

import gwot
from peers import require

sp = require("scipy.sparse", "python3-scipy")


def problem(seed=0, n=7, m=4, symmetric=True):
    rng = np.random.default_rng(seed)
    C1 = rng.random((n, n))
    C2 = rng.random((m, m))
    if symmetric:
        C1, C2 = C1 + C1.T, C2 + C2.T
    p = rng.random(n) + 0.5
    return C1, C2, p / p.sum()


def four_index_objective(C1, C2, T):
    """sum_{i,j,k,l} (C1_ik - C2_jl)^2 T_ij T_kl, term by term."""
    L = (C1[:, None, :, None] - C2[None, :, None, :]) ** 2   # L[i, j, k, l]
    return np.einsum("ijkl,ij,kl->", L, T, T)


@pytest.mark.parametrize("symmetric", [True, False])
def test_value_is_the_four_index_objective_of_the_plan(symmetric):
    C1, C2, p = problem(1, symmetric=symmetric)
    T, lg = gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, p, log=True)
    value = gwot.gromov.semirelaxed_gromov_wasserstein2(C1, C2, p)
    assert T.shape == (7, 4) and T.dtype == np.float64 and (T >= 0).all()
    np.testing.assert_allclose(T.sum(axis=1), p, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(lg["q"], T.sum(axis=0), rtol=1e-12, atol=1e-15)
    direct = four_index_objective(C1, C2, T)
    assert value == pytest.approx(direct, rel=1e-10)
    assert lg["srgw_dist"] == pytest.approx(direct, rel=1e-10)
    assert isinstance(value, np.float64)


def test_is_a_descent_from_the_default_start():
    C1, C2, p = problem(2)
    start = np.outer(p, np.full(4, 0.25))   # POT's start, p 1^T / m
    value = gwot.gromov.semirelaxed_gromov_wasserstein2(C1, C2, p)
    assert value <= four_index_objective(C1, C2, start) + 1e-12


def test_log_keys_and_the_2_variant_log():
    C1, C2, p = problem(3)
    T, lg = gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, p, log=True)
    assert {"srgw_dist", "loss", "q", "iterations", "status", "frank_wolfe_gap", "message"} <= set(lg)
    assert lg["status"] == "converged" and lg["iterations"] >= 1 and lg["frank_wolfe_gap"] >= -1e-12
    assert lg["loss"][-1] == pytest.approx(lg["srgw_dist"])
    value, lg2 = gwot.gromov.semirelaxed_gromov_wasserstein2(C1, C2, p, log=True)
    np.testing.assert_array_equal(lg2["T"], T)
    assert value == lg["srgw_dist"]


def test_sparse_C1_gives_the_dense_result():
    rng = np.random.default_rng(4)
    A = np.triu(rng.random((12, 12)) < 0.35, 1).astype(float)
    A = A + A.T
    C2 = np.eye(3)
    Td, lgd = gwot.gromov.semirelaxed_gromov_wasserstein(A, C2, log=True)
    Ts, lgs = gwot.gromov.semirelaxed_gromov_wasserstein(sp.csr_matrix(A), C2, log=True)
    np.testing.assert_allclose(Ts, Td, rtol=1e-12, atol=1e-14)
    assert lgs["srgw_dist"] == pytest.approx(lgd["srgw_dist"], rel=1e-12)
    assert lgs["iterations"] == lgd["iterations"]


def test_other_dtypes_are_cast_to_float64_and_top_level_names():
    C1, C2, p = problem(5)
    T64 = gwot.semirelaxed_gromov_wasserstein(C1, C2, p)
    T32 = gwot.gromov.semirelaxed_gromov_wasserstein(C1.astype(np.float32), C2.astype(np.float32), p)
    assert T32.dtype == np.float64
    np.testing.assert_allclose(T32, T64, atol=1e-5)
    assert gwot.semirelaxed_gromov_wasserstein2 is gwot.gromov.semirelaxed_gromov_wasserstein2
    Tint = gwot.gromov.semirelaxed_gromov_wasserstein((C1 > 1).astype(int), np.eye(2, dtype=int))
    assert Tint.dtype == np.float64


def test_G0_start():
    C1, C2, p = problem(6)
    G0 = np.zeros((7, 4))
    G0[:, 1] = p          # a vertex: every node on column 1
    T = gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, p, G0=G0)
    np.testing.assert_allclose(T.sum(axis=1), p, rtol=1e-12)
    with pytest.raises(ValueError, match="G0"):
        gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, p, G0=2 * G0)


def test_partition_graph_recovers_the_planted_blocks():
    n, K = 120, 3
    A = gwot.stochastic_block_model(n, K, 0.4, 0.02, seed=3)
    truth = np.repeat(np.arange(K), n // K)   # contiguous blocks
    r = gwot.partition_graph(A, K, restarts=5, seed=0)
    assert isinstance(r, gwot.GraphPartition)
    assert r.labels.dtype == np.int64 and r.labels.shape == (n,)
    assert r.parts == K and r.iterations >= r.best_iterations >= 1
    assert gwot.normalized_mutual_information(r.labels, truth) > 0.95
    # value: srGW of the plan against the K x K identity
    Ad = 0.5 * (A + A.T).toarray()
    assert r.value == pytest.approx(four_index_objective(Ad, np.eye(K), r.plan), rel=1e-9)
    # node i goes to argmax_j T_ij (renumbered by first node)
    assert gwot.normalized_mutual_information(r.labels, r.plan.argmax(axis=1)) == pytest.approx(1.0)
    # a dense adjacency gives the same partition
    np.testing.assert_array_equal(gwot.partition_graph(A.toarray(), K).labels, r.labels)


def entropy(x):
    _, counts = np.unique(x, return_counts=True)
    f = counts / counts.sum()
    return -(f * np.log(f)).sum()


def numpy_nmi(a, b):
    _, ia = np.unique(a, return_inverse=True)
    _, ib = np.unique(b, return_inverse=True)
    joint = np.zeros((ia.max() + 1, ib.max() + 1))
    np.add.at(joint, (ia, ib), 1.0)
    joint /= joint.sum()
    pa, pb = joint.sum(1), joint.sum(0)
    nz = joint > 0
    mi = (joint[nz] * np.log(joint[nz] / np.outer(pa, pb)[nz])).sum()
    return 2 * mi / (entropy(a) + entropy(b))


def test_nmi_against_numpy():
    a = np.array([0, 0, 0, 1, 1, 1, 2, 2, 2, 2])
    b = np.array([5, 5, 7, 7, 7, 1, 1, 1, 1, 5])
    assert gwot.normalized_mutual_information(a, b) == pytest.approx(numpy_nmi(a, b), rel=1e-12)
    assert gwot.normalized_mutual_information(a, 3 - a) == pytest.approx(1.0)
    with pytest.raises(ValueError):
        gwot.normalized_mutual_information(a, b[:-1])


def test_modularity_against_numpy():
    rng = np.random.default_rng(7)
    A = np.triu(rng.random((15, 15)) < 0.3, 1) * rng.random((15, 15))
    A = A + A.T
    labels = rng.integers(0, 3, 15)
    two_m = A.sum()
    k = A.sum(axis=1)
    same = labels[:, None] == labels[None, :]
    Q = ((A - np.outer(k, k) / two_m) * same).sum() / two_m
    assert gwot.modularity(A, labels) == pytest.approx(Q, rel=1e-12)
    assert gwot.modularity(sp.csr_matrix(A), labels) == pytest.approx(Q, rel=1e-12)


def test_errors():
    C1, C2, p = problem(8)
    with pytest.raises(ValueError, match="semirelaxed_gromov_wasserstein: argument 'C2' is not square"):
        gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2[:, :3])
    with pytest.raises(ValueError, match="only loss_fun='square_loss' is supported, got 'kl_loss'"):
        gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, loss_fun="kl_loss")
    with pytest.raises(ValueError, match="only loss_fun='square_loss'"):
        gwot.gromov.semirelaxed_gromov_wasserstein2(C1, C2, loss_fun="kl_loss")
    with pytest.raises(gwot.InvalidArgument, match="max_iter"):
        gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, max_iter=0)
    with pytest.raises(TypeError, match="unexpected"):
        gwot.gromov.semirelaxed_gromov_wasserstein(C1, C2, numItermax=10)
    with pytest.raises(gwot.InvalidArgument, match="partition_graph: argument 'K' must be >= 1"):
        gwot.partition_graph(np.ones((4, 4)), 0)
    with pytest.raises(TypeError, match="unexpected"):
        gwot.partition_graph(np.ones((4, 4)), 2, alpha=1)
    with pytest.raises(ValueError, match="no edges"):
        gwot.modularity(np.zeros((3, 3)), [0, 1, 2])
