"""gwot.match_graphs, the matching scores and the graph generators: the scores against direct
NumPy computations on small graphs, matching a permuted noisy Barabasi-Albert graph, the same
correspondence as the C++ example program, and the errors."""
import os
import pathlib
import subprocess
import warnings

import numpy as np
import pytest

import gwot
from peers import require

sp = require("scipy.sparse", "python3-scipy")


def random_graph(rng, n, density=0.3):
    A = np.triu(rng.random((n, n)) < density, 1).astype(float)
    return A + A.T


def star(leaves):
    A = np.zeros((leaves + 1, leaves + 1))
    A[0, 1:] = A[1:, 0] = 1
    return A


def matched_problem(n=300, noise=0.05, seed=1):
    G = gwot.barabasi_albert_graph(n, 3, seed)
    perm = gwot.random_permutation(n, seed + 1)
    H = gwot.permute_graph(gwot.add_noise_edges(G, noise, seed + 2), perm)
    return G, H, perm


# ---- the scores against NumPy ----

def edge_correctness_loop(A, B, pi):
    edges = hits = 0
    n = A.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            if A[i, j] or A[j, i]:
                edges += 1
                a, b = pi[i], pi[j]
                hits += a >= 0 and b >= 0 and bool(B[a, b] or B[b, a])
    return hits / edges


def twin_classes_brute(A):
    n = A.shape[0]
    N = A != 0
    np.fill_diagonal(N, False)
    closed = N | np.eye(n, dtype=bool)
    cls, next_class = -np.ones(n, dtype=np.int64), 0
    for i in range(n):
        for j in range(i):
            if (N[i] == N[j]).all() or (closed[i] == closed[j]).all():
                cls[i] = cls[j]
                break
        if cls[i] < 0:
            cls[i], next_class = next_class, next_class + 1
    return cls


def test_edge_correctness_and_overlap_match_loops():
    rng = np.random.default_rng(0)
    for trial in range(5):
        n = 12
        A = random_graph(rng, n)
        B = random_graph(rng, n, 0.4)
        pi = rng.permutation(n)
        if trial == 1:
            pi[[2, 7]] = -1  # unmatched nodes
        assert gwot.edge_correctness(A, B, pi) == pytest.approx(edge_correctness_loop(A, B, pi), abs=1e-15)
        assert gwot.edge_correctness(sp.csr_matrix(A), sp.coo_matrix(B), pi) == gwot.edge_correctness(A, B, pi)
        m = pi >= 0
        overlap = sum(A[i, j] * B[pi[i], pi[j]] for i in np.flatnonzero(m) for j in np.flatnonzero(m))
        assert gwot.edge_overlap(A, B, pi) == pytest.approx(overlap, abs=1e-12)


def test_edge_correctness_of_one_triangle_storage():
    # An edge stored in one triangle only counts as an edge (the pattern of A + A^T).
    A = np.triu(random_graph(np.random.default_rng(1), 10))
    assert gwot.edge_correctness(A, A.T, np.arange(10)) == 1.0


def test_node_correctness_and_twin_aware():
    rng = np.random.default_rng(2)
    truth = rng.permutation(20)
    pi = truth.copy()
    pi[:5] = rng.permutation(pi[:5])
    assert gwot.node_correctness(pi, truth) == pytest.approx(np.mean(pi == truth))
    cls = rng.integers(0, 6, size=20)
    expect = np.mean([any(pi[i] == truth[j] for j in range(20) if cls[j] == cls[i]) for i in range(20)])
    assert gwot.twin_aware_node_correctness(pi, truth, cls) == pytest.approx(expect)
    assert gwot.twin_aware_node_correctness(pi, truth, np.arange(20)) == gwot.node_correctness(pi, truth)


def test_twin_classes_star_and_brute_force():
    cls = gwot.structural_twin_classes(star(5))
    assert cls.dtype == np.int64
    np.testing.assert_array_equal(cls, [0, 1, 1, 1, 1, 1])  # the leaves are open twins
    # closed twins: a triangle with a pendant on node 0 -> nodes 1, 2 are closed twins
    T = np.zeros((4, 4))
    for i, j in [(0, 1), (0, 2), (1, 2), (0, 3)]:
        T[i, j] = T[j, i] = 1
    np.testing.assert_array_equal(gwot.structural_twin_classes(T), [0, 1, 1, 2])
    rng = np.random.default_rng(3)
    for _ in range(20):
        A = random_graph(rng, 9, rng.uniform(0.1, 0.7))
        np.testing.assert_array_equal(gwot.structural_twin_classes(A), twin_classes_brute(A))


# ---- structure and generators ----

def test_generators():
    n, m = 50, 3
    G = gwot.barabasi_albert_graph(n, m, 7)
    assert sp.isspmatrix_csr(G) and G.dtype == np.float64 and G.shape == (n, n)
    D = G.toarray()
    np.testing.assert_array_equal(D, D.T)
    assert set(np.unique(D)) <= {0.0, 1.0} and not D.diagonal().any()
    assert gwot.count_edges(G) == m * (n - m) == np.count_nonzero(np.triu(D))
    np.testing.assert_array_equal(gwot.degrees(G), D.sum(1))
    w = gwot.node_weights(G, "degree", 1.0, 1.0)
    np.testing.assert_allclose(w, (D.sum(1) + 1) / (D.sum(1) + 1).sum())
    assert (gwot.barabasi_albert_graph(n, m, 7) != G).nnz == 0  # seeded

    N = gwot.add_noise_edges(G, 0.2, 8)
    assert gwot.count_edges(N) == gwot.count_edges(G) + round(0.2 * gwot.count_edges(G))
    assert (N.multiply(G) != G).nnz == 0  # existing edges kept

    perm = gwot.random_permutation(n, 9)
    assert perm.dtype == np.int64 and sorted(perm) == list(range(n))
    H = gwot.permute_graph(N, perm).toarray()
    expect = np.zeros((n, n))
    expect[np.ix_(perm, perm)] = N.toarray()
    np.testing.assert_array_equal(H, expect)

    S = gwot.stochastic_block_model(60, 3, 0.5, 0.02, 1).toarray()
    np.testing.assert_array_equal(S, S.T)
    assert not S.diagonal().any()
    inside = sum(S[20 * k:20 * k + 20, 20 * k:20 * k + 20].sum() for k in range(3))
    assert inside > 0.5 * S.sum()

    A = np.triu(random_graph(np.random.default_rng(4), 8))
    np.testing.assert_array_equal(gwot.symmetrize(A).toarray(), 0.5 * (A + A.T))


# ---- match_graphs ----

def test_match_permuted_noisy_ba_graph():
    G, H, perm = matched_problem()
    r = gwot.match_graphs(G, H, outer_iterations=30, num_threads=1)
    assert isinstance(r, gwot.GraphMatchingResult)
    assert r.correspondence.dtype == np.int64 and r.correspondence.shape == (300,)
    assert sorted(r.correspondence) == list(range(300))
    assert r.status == "max_iterations" and r.iterations == 30 and r.plan is None
    assert np.isfinite(r.gw_value) and r.seconds > 0
    assert gwot.node_correctness(r.correspondence, perm) > 0.9
    twins = gwot.structural_twin_classes(G)
    assert gwot.twin_aware_node_correctness(r.correspondence, perm, twins) > 0.95
    assert gwot.edge_correctness(G, H, r.correspondence) > 0.95


def test_match_options_dense_and_gwl():
    rng = np.random.default_rng(5)
    A = random_graph(rng, 25, 0.2)
    perm = rng.permutation(25)
    B = np.zeros_like(A)
    B[np.ix_(perm, perm)] = A
    kw = dict(outer_iterations=15, num_threads=1, beta=0.05)
    r = gwot.match_graphs(A, B, keep_plan=True, **kw)
    rs = gwot.match_graphs(sp.csr_matrix(A), sp.csc_matrix(B), keep_plan=True, **kw)
    np.testing.assert_array_equal(r.correspondence, rs.correspondence)
    assert r.plan.shape == (25, 25)
    np.testing.assert_allclose(r.plan.sum(1), r.p, rtol=1e-6)
    np.testing.assert_allclose(r.p, np.full(25, 1 / 25))

    ref = gwot.gwl_reference_options()
    assert ref["rounding"] == "greedy" and ref["node_weights"] == "degree" and ref["outer_iterations"] == 2000
    assert gwot.default_matching_options()["beta"] == 0.0025
    g1 = gwot.match_graphs(A, B, gwl=True, outer_iterations=15, num_threads=1)
    g2 = gwot.match_graphs(A, B, **dict(ref, outer_iterations=15, num_threads=1))
    np.testing.assert_array_equal(g1.correspondence, g2.correspondence)
    np.testing.assert_allclose(g1.p, gwot.node_weights(A, "degree", 1.0, 0.0))

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # all iterations by design: no warning
        gwot.match_graphs(A, B, outer_iterations=3)
    with pytest.warns(UserWarning, match="did not converge"):
        gwot.match_graphs(A, B, outer_iterations=3, relative_tol=1e-12)


def test_refine_correspondence_does_not_lower_the_overlap():
    G, H, perm = matched_problem(n=80, noise=0.1, seed=4)
    pi = np.random.default_rng(0).permutation(80)
    C1, C2 = gwot.symmetrize(G), gwot.symmetrize(H)
    refined, swaps = gwot.refine_correspondence(C1, C2, pi, 5)
    assert swaps > 0 and sorted(refined) == list(range(80))
    assert gwot.edge_overlap(C1, C2, refined) > gwot.edge_overlap(C1, C2, pi)


def example_program():
    """The C++ example of the build tree the package was imported from, if there is one."""
    parents = pathlib.Path(gwot.__file__).resolve().parents  # <build>/libgwot/python/gwot/
    if len(parents) < 4:
        return None
    exe = parents[3] / "examples" / "graph_matching" / "graph_matching"
    return exe if exe.is_file() and os.access(exe, os.X_OK) else None


def test_same_correspondence_as_the_cpp_example(tmp_path):
    exe = example_program()
    if exe is None:
        pytest.skip("the graph_matching example is not built next to this gwot package")
    io = require("scipy.io", "python3-scipy")
    G, H, _ = matched_problem(n=60, noise=0.1, seed=11)
    for name, M in (("a.mtx", G), ("b.mtx", H)):
        io.mmwrite(str(tmp_path / name), M, symmetry="general")
    out = subprocess.run([str(exe), str(tmp_path / "a.mtx"), str(tmp_path / "b.mtx"), "--outer", "20",
                          "--beta", "0.02", "--threads", "1"], capture_output=True, text=True, timeout=60, check=True)
    pairs = [tuple(map(int, line.split())) for line in out.stdout.splitlines()
             if len(line.split()) == 2 and all(t.lstrip("-").isdigit() for t in line.split())]
    assert [i for i, _ in pairs] == list(range(60))
    r = gwot.match_graphs(G, H, outer_iterations=20, beta=0.02, num_threads=1)
    np.testing.assert_array_equal(r.correspondence, [j for _, j in pairs])


# ---- errors ----

def test_errors():
    A = star(4)
    with pytest.raises(gwot.InvalidArgument, match="argument .G1. is not square"):
        gwot.match_graphs(np.ones((3, 4)), A)
    with pytest.raises(ValueError, match="not square"):
        gwot.structural_twin_classes(sp.csr_matrix(np.ones((2, 3))))
    with pytest.raises(TypeError, match="'outer_iter'"):
        gwot.match_graphs(A, A, outer_iter=10)
    with pytest.raises(ValueError, match="rounding"):
        gwot.match_graphs(A, A, rounding="hungarian")
    with pytest.raises(TypeError, match="'outer_iterations'"):
        gwot.match_graphs(A, A, outer_iterations=2.5)
    with pytest.raises(gwot.InvalidArgument, match="beta"):
        gwot.match_graphs(A, A, beta=-1.0)
    with pytest.raises(gwot.InvalidArgument, match="prior_cost"):
        gwot.match_graphs(A, A, prior_cost=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="integers"):
        gwot.node_correctness(np.zeros(5), np.arange(5))
    with pytest.raises(gwot.InvalidArgument):
        gwot.node_correctness(np.arange(4), np.arange(5))
    with pytest.raises(gwot.InvalidArgument):
        gwot.permute_graph(A, [0, 0, 1, 2, 3])


def test_hop_distances_against_scipy_shortest_paths():
    from scipy.sparse.csgraph import shortest_path
    A = gwot.barabasi_albert_graph(60, 1, seed=4)
    full = shortest_path(A, unweighted=True, directed=False)
    for k in (1, 2, 4):
        H = gwot.hop_distances(A, k).toarray()
        want = np.where((full <= k) & (full > 0), full, 0.0)
        np.testing.assert_array_equal(H, want)
    with pytest.raises(ValueError, match="max_hops"):
        gwot.hop_distances(A, 0)
