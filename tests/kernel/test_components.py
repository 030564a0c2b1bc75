"""The NumPy connected components (``meshlines._components``) against SciPy's ``csgraph`` on random graphs."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse import csgraph

from meshlines._components import _numpy_components, connected_components


def _same_partition(x, y):
    """True when the label arrays induce the same partition (a bijection between their label values)."""
    pairs = np.unique(np.stack([x, y], axis=1), axis=0)
    return len(pairs) == len(np.unique(x)) == len(np.unique(y))


def _scipy_labels(n, a, b):
    G = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    return csgraph.connected_components(G, directed=False)[1]


@pytest.mark.parametrize("seed", range(6))
def test_numpy_components_match_scipy_on_random_graphs(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    m = int(rng.integers(0, 2 * n))
    a, b = rng.integers(0, n, m), rng.integers(0, n, m)
    ours = connected_components(n, a, b, method="numpy")
    assert ours.shape == (n,) and ours.dtype == np.int64
    assert _same_partition(ours, _scipy_labels(n, a, b))
    assert _same_partition(connected_components(n, a, b, method="scipy"), ours)


def test_long_paths_in_adversarial_order_converge():
    """A path whose vertex ids zig-zag (worst case for min-label hooking) and a random permutation of it."""
    n = 5001
    order = np.r_[np.arange(0, n, 2), np.arange(1, n, 2)[::-1]]
    for perm in (order, np.random.default_rng(3).permutation(n)):
        labels = _numpy_components(n, perm[:-1].astype(np.int64), perm[1:].astype(np.int64))
        assert labels is not None and np.unique(labels).size == 1  # converged without the SciPy fallback


def test_isolated_vertices_and_bad_method():
    assert connected_components(3, [], [], method="numpy").tolist() == [0, 1, 2]
    with pytest.raises(ValueError, match="method"):
        connected_components(3, [0], [1], method="bfs")
