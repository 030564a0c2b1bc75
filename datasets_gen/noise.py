"""Vertex noise for the robustness experiments (``docs/method.md`` §3.2) and for general meshes.

Every function returns a new ``(n, 3)`` float64 array and leaves the vertices listed in ``fixed``
bit-identical. The random draws are made for *all* vertices and then discarded for the fixed ones, so for
a given seed a vertex's displacement does not depend on which other vertices are fixed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_mesh_arrays, check_rng, check_vertices

from ._mesh_utils import mean_edge_length, vertex_normals

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

    from .polynomial_surface import PolynomialSurface

__all__ = ["geometric_noise", "normal_jitter", "parametric_noise", "tangential_jitter"]


def _check_fixed(fixed, n_vertices, *, name="fixed"):
    """Return a boolean mask of length ``n_vertices`` for the vertex ids in ``fixed`` (None: none fixed)."""
    mask = np.zeros(n_vertices, dtype=bool)
    if fixed is None:
        return mask
    arr = np.asarray(fixed)
    if arr.dtype == bool:
        if arr.shape != (n_vertices,):
            raise ValueError(f"{name}: a boolean mask must have shape ({n_vertices},), got {arr.shape}")
        return arr.copy()
    if arr.size == 0:
        return mask
    if arr.dtype.kind not in "iu":
        raise TypeError(
            f"{name}: expected vertex indices (integers) or a boolean mask, got dtype {arr.dtype}"
        )
    arr = arr.ravel().astype(np.int64)
    if arr.min() < 0 or arr.max() >= n_vertices:
        raise ValueError(
            f"{name}: vertex indices must lie in [0, {n_vertices}), got range [{arr.min()}, {arr.max()}]"
        )
    mask[arr] = True
    return mask


def _surface_parts(surface, *, name="surface"):
    V = getattr(surface, "V", None)
    height = getattr(surface, "height", None)
    if V is None or not callable(height):
        raise TypeError(
            f"{name}: expected a PolynomialSurface (an object with V and a height(x, y) method), "
            f"got {type(surface).__name__}"
        )
    return check_vertices(V, name=f"{name}.V"), height


NOISE_DISTRIBUTIONS = ("uniform", "gaussian")


def _draw(gen, distribution, gamma, size):
    check_choice(distribution, NOISE_DISTRIBUTIONS, name="distribution")
    if distribution == "gaussian":
        return gen.normal(0.0, gamma, size=size)
    return gen.uniform(-gamma, gamma, size=size)


def parametric_noise(
    surface: PolynomialSurface,
    gamma: float,
    *,
    fixed: ArrayLike | None = None,
    rng: int | np.random.Generator | None = None,
    recompute_height: bool = True,
    distribution: str = "uniform",
) -> NDArray[np.float64]:
    """Jitter the vertices of a height field in the parameter domain: x, y += U[−γ, γ].

    Parameters
    ----------
    surface : PolynomialSurface
        Any object with ``V`` and an exact ``height(x, y)`` method.
    gamma : float
        Noise half-width γ ≥ 0 (in domain units; the grid spacing of Table 1 is 0.05).
    fixed : array_like of int or (n,) bool, optional
        Vertices that keep their position (the Fig. 19 protocol keeps the initial curve's vertices).
    rng : int or numpy.random.Generator, optional
        Seed or generator.
    recompute_height : bool, optional
        If True (default) z is re-evaluated as f(x', y'), so the vertex stays on the graph (a pure tangential
        jitter of the smooth surface). If False z keeps its old value and the vertex leaves the graph.
    distribution : {'uniform', 'gaussian'}, optional
        ``'uniform'`` (default): U[−γ, γ] per coordinate, the source's "range of [−γ, γ]". ``'gaussian'``:
        N(0, γ²) per coordinate, a heavier-tailed reading kept for the Table 1 protocol study
        (``docs/reconstruction.md``, "Noise protocol").

    Returns
    -------
    (n, 3) ndarray of float64
        New vertex positions.

    Notes
    -----
    Spec §3.2 "parametric noise γ_p": the source says the vertices are translated randomly in [−γ, γ] "in the
    domain". Vertices on the boundary may leave [−extent, extent]²; the polynomial is defined everywhere.
    Draw order: one ``(n, 2)`` uniform array (dx, dy).

    Examples
    --------
    >>> from meshlines.datasets_gen import cubic_polynomial_surface
    >>> s = cubic_polynomial_surface([0.2, 0, 0.1, 0, 0, 0, 0], n=5)
    >>> V = parametric_noise(s, 0.01, fixed=[0], rng=3)
    >>> bool(np.all(np.abs(V[:, :2] - s.V[:, :2]) <= 0.01)), bool(np.array_equal(V[0], s.V[0]))
    (True, True)
    >>> bool(np.allclose(V[:, 2], s.height(V[:, 0], V[:, 1])))
    True
    """
    V, height = _surface_parts(surface)
    gamma = check_in_range(gamma, 0.0, None, name="gamma")
    mask = _check_fixed(fixed, V.shape[0])
    gen = check_rng(rng)
    d = _draw(gen, distribution, gamma, (V.shape[0], 2))
    out = V.copy()
    move = ~mask
    out[move, :2] += d[move]
    if recompute_height:
        out[move, 2] = np.asarray(height(out[move, 0], out[move, 1]), dtype=np.float64)
    return out


def geometric_noise(
    surface_or_V: PolynomialSurface | ArrayLike,
    gamma: float,
    *,
    fixed: ArrayLike | None = None,
    rng: int | np.random.Generator | None = None,
    distribution: str = "uniform",
) -> NDArray[np.float64]:
    """Jitter vertices along the codomain of a height field: z += U[−γ, γ].

    Parameters
    ----------
    surface_or_V : PolynomialSurface or (n, 3) array_like of float
        The surface (its ``V`` is used) or the vertex array.
    gamma : float
        Noise half-width γ ≥ 0.
    fixed : array_like of int or (n,) bool, optional
        Vertices that keep their position.
    rng : int or numpy.random.Generator, optional
        Seed or generator.
    distribution : {'uniform', 'gaussian'}, optional
        U[−γ, γ] (default) or N(0, γ²), as in :func:`parametric_noise`.

    Returns
    -------
    (n, 3) ndarray of float64
        New vertex positions; x and y are unchanged.

    Notes
    -----
    Spec §3.2 "geometric noise γ_g" ("in the codomain"). For the nearly flat patches of Table 1 this is
    close to a displacement along the normal; use :func:`normal_jitter` for true normal displacement on
    general meshes.

    Examples
    --------
    >>> V = geometric_noise(np.zeros((4, 3)), 0.5, rng=0)
    >>> bool(np.all(np.abs(V[:, 2]) <= 0.5)), bool(np.all(V[:, :2] == 0))
    (True, True)
    """
    V = getattr(surface_or_V, "V", surface_or_V)
    V = check_vertices(V, name="surface_or_V")
    gamma = check_in_range(gamma, 0.0, None, name="gamma")
    mask = _check_fixed(fixed, V.shape[0])
    gen = check_rng(rng)
    d = _draw(gen, distribution, gamma, V.shape[0])
    out = V.copy()
    out[~mask, 2] += d[~mask]
    return out


def _tangent_basis(N):
    """Orthonormal (t1, t2) with t1, t2 ⟂ N for unit rows of N (rows of zeros give zero tangents)."""
    helper = np.zeros_like(N)
    axis = np.argmin(np.abs(N), axis=1)
    helper[np.arange(N.shape[0]), axis] = 1.0
    t1 = np.cross(N, helper)
    length = np.linalg.norm(t1, axis=1)
    ok = length > 0
    t1[ok] /= length[ok, None]
    t1[~ok] = 0.0
    t2 = np.cross(N, t1)
    return t1, t2


def tangential_jitter(
    V: ArrayLike,
    F: ArrayLike,
    scale: float,
    *,
    fixed: ArrayLike | None = None,
    rng: int | np.random.Generator | None = None,
) -> NDArray[np.float64]:
    """Move every vertex randomly within its tangent plane.

    Parameters
    ----------
    V : (n, 3) array_like of float
        Vertices.
    F : (m, 3) array_like of int
        Triangles.
    scale : float
        Noise size relative to the mean edge length ℓ̄: each of the two tangent coordinates is drawn from
        U[−s, s] with s = scale·ℓ̄, so a vertex moves at most √2·s.
    fixed : array_like of int or (n,) bool, optional
        Vertices that keep their position.
    rng : int or numpy.random.Generator, optional
        Seed or generator.

    Returns
    -------
    (n, 3) ndarray of float64
        New positions; each displacement is orthogonal to the vertex's area-weighted normal.

    Notes
    -----
    The general-mesh analogue of :func:`parametric_noise`. Vertex normals are area weighted (the sum of the
    incident faces' cross products); vertices without a normal (isolated) do not move. The tangent basis at a
    vertex is built from the normal and the coordinate axis least aligned with it. Draw order: one ``(n, 2)``
    uniform array.

    Examples
    --------
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    >>> F = np.array([[0, 1, 3], [0, 3, 2]])
    >>> W = tangential_jitter(V, F, 0.1, rng=0)
    >>> s = 0.1 * (4 + 2 ** 0.5) / 5  # scale times the mean of the five edge lengths
    >>> bool(np.all(W[:, 2] == 0)), bool(np.all(np.linalg.norm(W - V, axis=1) <= 2 ** 0.5 * s))
    (True, True)
    """
    V, F = check_mesh_arrays(V, F, name="")
    scale = check_in_range(scale, 0.0, None, name="scale")
    mask = _check_fixed(fixed, V.shape[0])
    gen = check_rng(rng)
    s = scale * mean_edge_length(V, F)
    ab = gen.uniform(-s, s, size=(V.shape[0], 2))
    t1, t2 = _tangent_basis(vertex_normals(V, F))
    d = ab[:, :1] * t1 + ab[:, 1:] * t2
    out = V.copy()
    out[~mask] += d[~mask]
    return out


def normal_jitter(
    V: ArrayLike,
    F: ArrayLike,
    scale: float,
    *,
    fixed: ArrayLike | None = None,
    rng: int | np.random.Generator | None = None,
) -> NDArray[np.float64]:
    """Move every vertex randomly along its area-weighted normal by U[−s, s], s = scale·ℓ̄.

    Parameters
    ----------
    V : (n, 3) array_like of float
        Vertices.
    F : (m, 3) array_like of int
        Triangles.
    scale : float
        Noise size relative to the mean edge length ℓ̄.
    fixed : array_like of int or (n,) bool, optional
        Vertices that keep their position.
    rng : int or numpy.random.Generator, optional
        Seed or generator.

    Returns
    -------
    (n, 3) ndarray of float64
        New positions.

    Notes
    -----
    The general-mesh analogue of :func:`geometric_noise`. Vertices without a normal (isolated) do not move.
    Draw order: one ``(n,)`` uniform array.

    Examples
    --------
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    >>> F = np.array([[0, 1, 3], [0, 3, 2]])
    >>> W = normal_jitter(V, F, 0.1, rng=0)
    >>> bool(np.all(W[:, :2] == V[:, :2])), bool(np.all(np.abs(W[:, 2]) <= 0.1 * (4 + 2 ** 0.5) / 5))
    (True, True)
    """
    V, F = check_mesh_arrays(V, F, name="")
    scale = check_in_range(scale, 0.0, None, name="scale")
    mask = _check_fixed(fixed, V.shape[0])
    gen = check_rng(rng)
    s = scale * mean_edge_length(V, F)
    t = gen.uniform(-s, s, size=V.shape[0])
    out = V.copy()
    out[~mask] += t[~mask, None] * vertex_normals(V, F)[~mask]
    return out
