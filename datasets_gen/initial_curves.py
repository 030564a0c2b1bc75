"""Initial curves of the synthetic experiment, as open vertex paths on the polynomial grid.

All paths are arrays of grid vertex indices ``j * n + i`` (see :func:`~meshlines.datasets_gen.grid_index`);
the same indices are used on every surface (clean or noisy), as ``docs/method.md`` §3.3 argues the
paper did. Steps are written as letters:

====== =========== ===========================================
letter step (i, j) edge
====== =========== ===========================================
``h``  (+1, 0)     +x edge
``d``  (+1, +1)    diagonal of the ``"same"`` triangulation
``v``  (0, +1)     +y edge
``H``  (−1, 0)     −x edge (upper case reverses a step)
``D``  (−1, −1)    diagonal, reversed
``V``  (0, −1)     −y edge
``a``  (+1, −1)    anti-diagonal (an edge only in the checkerboard cells of ``"alternating"``)
``A``  (−1, +1)    anti-diagonal, reversed
====== =========== ===========================================

Every step is checked against the edges of the chosen triangulation.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import TYPE_CHECKING

import numpy as np

from meshlines._validation import check_choice, check_int, check_rng

from .polynomial_surface import _DIAGONALS, _grid_faces

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = [
    "random_control_vertices",
    "staircase_path",
    "table1_initial_path",
    "table1_reference_path",
    "zigzag_path",
]

_STEPS = {
    "h": (1, 0),
    "d": (1, 1),
    "v": (0, 1),
    "H": (-1, 0),
    "D": (-1, -1),
    "V": (0, -1),
    "a": (1, -1),
    "A": (-1, 1),
}

_STAIRCASES = {"diagonal": ("hd", 18), "orthogonal": ("hV", 10)}

# name -> (pattern, repeats); "reference47" is the stored 47-vertex curve.
_TABLE1_VARIANTS = {
    "hhdd9": ("hhdd", 9),  # default, docs/method.md §3.3
    "hd9": ("hd", 9),  # 18-edge 45° staircase
    "hV5": ("hV", 5),  # 10-edge 90° staircase
    "hhd12": ("hhd", 12),
    "hhhddd6": ("hhhddd", 6),
    "hhvv7": ("hhvv", 7),
    "reference47": None,
}


def _grid_edge_keys(n, diagonal):
    F = _grid_faces(n, diagonal)
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(E[:, 0] * (n * n) + E[:, 1])


def _check_ij_path(ij, n, diagonal, *, name):
    """Check that the grid points ``ij`` (k, 2) lie in the grid, are distinct and that consecutive ones
    share an edge; return their vertex indices."""
    if ij.shape[0] < 2:
        raise ValueError(f"{name}: a path needs at least two vertices, got {ij.shape[0]}")
    out = np.flatnonzero(np.any((ij < 0) | (ij >= n), axis=1))
    if out.size:
        k = int(out[0])
        raise ValueError(
            f"{name}: vertex {k} at (i, j) = {tuple(ij[k].tolist())} lies outside the {n} x {n} grid"
        )
    idx = ij[:, 1] * n + ij[:, 0]
    uniq, first, counts = np.unique(idx, return_index=True, return_counts=True)
    if np.any(counts > 1):
        k = int(first[np.argmax(counts > 1)])
        raise ValueError(f"{name}: the path visits (i, j) = {tuple(ij[k].tolist())} more than once")
    a, b = idx[:-1], idx[1:]
    keys = np.minimum(a, b) * (n * n) + np.maximum(a, b)
    ok = np.isin(keys, _grid_edge_keys(n, diagonal))
    if not np.all(ok):
        k = int(np.flatnonzero(~ok)[0])
        raise ValueError(
            f"{name}: step {k} from (i, j) = {tuple(ij[k].tolist())} to {tuple(ij[k + 1].tolist())} "
            f"is not an edge of the {diagonal!r} triangulation"
        )
    return idx.astype(np.int64)


def _path_from_steps(steps, start, n, diagonal, *, name):
    bad = sorted(set(steps) - set(_STEPS))
    if bad:
        raise ValueError(f"{name}: unknown step letters {bad}; use {sorted(_STEPS)}")
    if len(steps) == 0:
        raise ValueError(f"{name}: the path needs at least one step")
    offsets = np.vstack([[0, 0], np.cumsum([_STEPS[s] for s in steps], axis=0)])
    if start is None:
        lo, hi = offsets.min(axis=0), offsets.max(axis=0)
        start = ((n - 1) - (lo + hi)) // 2  # centres the path's bounding box in the grid
    else:
        try:
            start = np.array(start, dtype=np.int64).reshape(2)
        except (TypeError, ValueError) as e:
            raise TypeError(f"start: expected a pair of grid indices (i0, j0), got {start!r}") from e
    return _check_ij_path(offsets + start, n, diagonal, name=name)


def zigzag_path(
    pattern: str = "hhdd",
    repeats: int = 9,
    *,
    start: tuple[int, int] | None = None,
    n: int = 41,
    diagonal: str = "same",
) -> NDArray[np.int64]:
    """Open edge path that repeats a step pattern, e.g. (h h d d) × 9.

    Parameters
    ----------
    pattern : str, optional
        Step letters (see the module docstring): ``h`` +x, ``d`` diagonal (+x, +y), ``v`` +y; upper case
        reverses.
    repeats : int, optional
        Number of repetitions (≥ 1); the path has ``len(pattern) * repeats`` edges.
    start : (int, int), optional
        Grid indices (i0, j0) of the first vertex. Default: the path's bounding box is centred in the grid
        (rounded down).
    n : int, optional
        Grid vertices per side.
    diagonal : {'same', 'alternating'}, optional
        Triangulation whose edges the steps must be.

    Returns
    -------
    (len(pattern) * repeats + 1,) ndarray of int64
        Vertex indices ``j * n + i``.

    Notes
    -----
    ``docs/method.md`` §3.3, table "Zig-zag families". On the flat grid every change between an ``h``
    and a ``d`` run turns by 45°, so (h h d d) × 9 has 17 turns of π/4, a total turning of 17π/4 ≈ 13.35 rad,
    near Table 1's K0 ≈ 13.4.

    Examples
    --------
    >>> p = zigzag_path("hhdd", 9)
    >>> p.size, int(p[0] % 41), int(p[0] // 41), int(p[-1] % 41), int(p[-1] // 41)
    (37, 2, 11, 38, 29)
    >>> zigzag_path("hd", 2, start=(0, 0), n=5).tolist()
    [0, 1, 7, 8, 14]
    """
    if not isinstance(pattern, str):
        raise TypeError(f"pattern: expected a string of step letters, got {type(pattern).__name__}")
    repeats = check_int(repeats, name="repeats", minimum=1)
    n = check_int(n, name="n", minimum=2)
    check_choice(diagonal, _DIAGONALS, name="diagonal")
    return _path_from_steps(pattern * repeats, start, n, diagonal, name="pattern")


def staircase_path(
    kind: str = "diagonal", *, n_edges: int | None = None, start: tuple[int, int] | None = None, n: int = 41
) -> NDArray[np.int64]:
    """The two fixed staircases of the Table 1 calibration (``docs/method.md`` §3.3).

    Parameters
    ----------
    kind : {'diagonal', 'orthogonal'}, optional
        ``'diagonal'``: edges alternating +x and diagonal (+x, +y), 18 by default, 17 interior vertices each
        turning by 45° (K0 ≈ 13.34 rad on the clean grid). ``'orthogonal'``: edges alternating +x and
        −y, 10 by default, 9 turns of 90° across the diagonals (K0 ≈ 14.15 rad).
    n_edges : int, optional
        Number of edges (≥ 1); the pattern is truncated after that many steps (17 was also tried).
    start : (int, int), optional
        First vertex (i0, j0); default centred.
    n : int, optional
        Grid vertices per side.

    Returns
    -------
    (n_edges + 1,) ndarray of int64
        Vertex indices ``j * n + i`` on the ``"same"`` triangulation.

    Examples
    --------
    >>> staircase_path("diagonal").size, staircase_path("orthogonal").size
    (19, 11)
    >>> staircase_path("orthogonal", n_edges=3, start=(0, 2), n=5).tolist()
    [10, 11, 6, 7]
    """
    check_choice(kind, _STAIRCASES, name="kind")
    pattern, default = _STAIRCASES[kind]
    k = default if n_edges is None else check_int(n_edges, name="n_edges", minimum=1)
    n = check_int(n, name="n", minimum=2)
    steps = (pattern * (k // 2 + 1))[:k]
    return _path_from_steps(steps, start, n, "same", name="kind")


def _reference_ij():
    text = (
        resources.files("meshlines").joinpath("data", "table1_initial_curve.json").read_text(encoding="utf-8")
    )
    return np.array(json.loads(text)["grid_ij"], dtype=np.int64)


def table1_reference_path(n: int = 41) -> NDArray[np.int64]:
    """The stored 47-vertex reference curve (``table1_initial_curve.json``) as grid vertex indices.

    Parameters
    ----------
    n : int, optional
        Grid vertices per side. The curve's (i, j) are kept; only on the 41 × 41 grid over [−1, 1]² do
        they sit at the documented (x, y) = (−1 + 0.05i, −1 + 0.05j).

    Returns
    -------
    (47,) ndarray of int64
        Vertex indices ``j * n + i``.

    Notes
    -----
    A Dijkstra edge path through (−0.7, −0.3), (0, 0.5), (0.7, −0.3) computed once on the flat grid. It
    matches Table 1's K0 column but moves 7–17·10⁻² under smoothing (the paper: at most 3.9·10⁻²), so it
    is kept as a counter-example for the calibration study, not as the default (``docs/method.md`` §3.3).

    Examples
    --------
    >>> p = table1_reference_path()
    >>> p.size, int(p[0]), int(p[-1])  # (i, j) = (6, 14) and (34, 14)
    (47, 580, 608)
    """
    n = check_int(n, name="n", minimum=35)
    return _check_ij_path(_reference_ij(), n, "same", name="table1_initial_curve.json")


def table1_initial_path(variant: str = "hhdd9", *, n: int = 41) -> NDArray[np.int64]:
    """Initial curve of the Table 1 experiment, by variant name.

    Parameters
    ----------
    variant : str, optional
        ``'hhdd9'`` (default): (h h d d) × 9, 36 edges, centred in the domain from (i, j) = (2, 11) to
        (38, 29). Other names: ``'hd9'`` (the 18-edge 45° staircase), ``'hV5'`` (the 10-edge 90° staircase),
        ``'hhd12'``, ``'hhhddd6'``, ``'hhvv7'`` (the other zig-zag families of ``docs/method.md`` §3.3), and
        ``'reference47'`` (:func:`table1_reference_path`).
    n : int, optional
        Grid vertices per side.

    Returns
    -------
    ndarray of int64
        Vertex indices ``j * n + i`` of an open path on the ``"same"`` triangulation.

    Notes
    -----
    Why (h h d d) × 9 is the default (``docs/method.md`` §3.3). Table 1's K0 barely varies across rows, so
    the paper's curve is a fixed vertex path; its t = 0 result stays within d ≈ 0.04 of the initial curve, so
    the curvature must cancel locally (a zig-zag around a nearly straight course). Of the tested families
    (h h d d) × 9 is closest on clean K0 (13.24 vs 13.4), on geometric-noise K0 and on the chord distance
    (0.045); its parametric-noise increments are too small, so the calibration study may replace it.

    Examples
    --------
    >>> table1_initial_path().size, table1_initial_path("hd9").size, table1_initial_path("reference47").size
    (37, 19, 47)
    """
    check_choice(variant, _TABLE1_VARIANTS, name="variant")
    spec = _TABLE1_VARIANTS[variant]
    if spec is None:
        return table1_reference_path(n=n)
    pattern, repeats = spec
    return zigzag_path(pattern, repeats, n=n)


def random_control_vertices(
    n_points: int, *, rng: int | np.random.Generator | None = None, n: int = 41, margin: int = 4
) -> NDArray[np.int64]:
    """Distinct random grid vertices, away from the boundary, as control points of a user-style curve.

    Parameters
    ----------
    n_points : int
        Number of control vertices (≥ 1).
    rng : int or numpy.random.Generator, optional
        Seed or generator.
    n : int, optional
        Grid vertices per side.
    margin : int, optional
        Minimum distance, in grid steps, from the boundary: i and j lie in [margin, n − 1 − margin]
        (4 steps = 0.2 on the Table 1 grid).

    Returns
    -------
    (n_points,) ndarray of int64
        Vertex indices ``j * n + i`` in drawing order; join consecutive ones with shortest edge paths
        (Dijkstra), as the source's users do (``docs/method.md`` §3.3).

    Examples
    --------
    >>> p = random_control_vertices(5, rng=0)
    >>> p.size, bool(np.all((p % 41 >= 4) & (p % 41 <= 36) & (p // 41 >= 4) & (p // 41 <= 36)))
    (5, True)
    """
    n = check_int(n, name="n", minimum=1)
    margin = check_int(margin, name="margin", minimum=0)
    side = n - 2 * margin
    if side < 1:
        raise ValueError(f"margin: {margin} leaves no vertices in a {n} x {n} grid")
    n_points = check_int(n_points, name="n_points", minimum=1, maximum=side * side)
    gen = check_rng(rng)
    pick = gen.choice(side * side, size=n_points, replace=False)
    i = margin + pick % side
    j = margin + pick // side
    return (j * n + i).astype(np.int64)
