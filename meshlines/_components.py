"""Connected components of an undirected graph given by its edge list, without importing SciPy for small graphs.

``scipy.sparse.csgraph`` pulls in ``scipy.sparse.linalg`` and ``scipy.linalg`` (about half a second of
start-up), which ``meshlines info`` and the mesh checks would otherwise pay on every call. Small graphs use a
NumPy hook-and-compress union–find (each round hooks the larger of two different roots joined by an edge to
the smaller, then jumps pointers until every vertex points at its root); large graphs, or any graph once SciPy
is loaded anyway, use :func:`scipy.sparse.csgraph.connected_components`. Both give the same partition.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["connected_components"]

#: graphs with more edges than this use SciPy (its import cost is then small beside the work)
SCIPY_ABOVE_EDGES = 200_000
_MAX_ROUNDS = 64


def _numpy_components(n, a, b):
    parent = np.arange(n, dtype=a.dtype)
    for _ in range(_MAX_ROUNDS):
        ra, rb = parent[a], parent[b]
        differ = ra != rb
        if not differ.any():
            return parent
        ra, rb = ra[differ], rb[differ]
        # parent[x] <= x always holds, so hooking larger roots under smaller ones never makes a cycle
        np.minimum.at(parent, np.maximum(ra, rb), np.minimum(ra, rb))
        while True:
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parent = grand
    return None  # pathological: let SciPy finish


def connected_components(n: int, a: ArrayLike, b: ArrayLike, *, method: str = "auto") -> np.ndarray:
    """Component label of each of ``n`` vertices of the undirected graph with edges ``(a[i], b[i])``.

    Parameters
    ----------
    n : int
        Number of vertices.
    a, b : array_like of int
        Edge end points, in ``[0, n)``.
    method : {'auto', 'numpy', 'scipy'}, optional
        ``'auto'`` (default): NumPy for graphs of at most :data:`SCIPY_ABOVE_EDGES` edges unless SciPy's
        ``csgraph`` is imported already, SciPy otherwise.

    Returns
    -------
    numpy.ndarray
        ``(n,)`` int64 labels; two vertices share a label exactly when an edge path joins them. The label
        values are arbitrary (callers renumber them).

    Examples
    --------
    >>> connected_components(5, [0, 3], [1, 4], method="numpy").tolist()
    [0, 0, 2, 3, 3]
    """
    if method not in ("auto", "numpy", "scipy"):
        raise ValueError(f"method: expected 'auto', 'numpy' or 'scipy', got {method!r}")
    a, b = np.asarray(a), np.asarray(b)
    # int32 end points stay int32 (half the memory of the union-find on large meshes)
    idt = np.int32 if a.dtype == b.dtype == np.int32 and n < 2**31 - 1 else np.int64
    a = a.astype(idt, copy=False).ravel()
    b = b.astype(idt, copy=False).ravel()
    if method == "auto":
        small = a.size <= SCIPY_ABOVE_EDGES and "scipy.sparse.csgraph" not in sys.modules
        method = "numpy" if small else "scipy"
    if method == "numpy":
        labels = _numpy_components(int(n), a, b)
        if labels is not None:
            return labels.astype(np.int64, copy=False)
    import scipy.sparse as sp
    from scipy.sparse import csgraph

    G = sp.coo_matrix((np.ones(a.size), (a, b)), shape=(n, n))
    _, labels = csgraph.connected_components(G, directed=False)
    return labels.astype(np.int64)
