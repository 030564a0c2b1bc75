"""Smoothing before line extraction, as rtsc's filter buttons do it (trimesh2 ``diffuse.cc``, docs/feature-lines.md §5).

Feature lines use second and third derivatives, so on scans they follow the noise unless the input is smoothed
(dissertation 4.1). rtsc offers four buttons, applied in this order on medical meshes (docs/feature-lines.md §5):
smooth the
mesh, diffuse the normals, diffuse the curvature, diffuse its derivative. This module provides all four;
:func:`filtered` applies them so that every line method computes from the filtered quantities:

:func:`diffuse`
    The Gaussian neighbourhood average of per-vertex values: vertex ``q`` contributes to ``p`` with weight
    ``exp(−|p − q|² / (2σ²)) · (n_p·n_q) · A_q`` for ``|p − q| < 3σ``, and not at all when ``n_p·n_q ≤ 0``
    (the far side of a thin part), as trimesh2's ``diffuse_vector`` (paraphrased; trimesh2 is GPL).
:func:`smooth_mesh`
    The mesh with diffused positions (rtsc's ``filter_mesh``); it shrinks curved parts by about ``σ² κ / 2``.
:func:`diffuse_normals`
    Diffused, renormalised vertex normals (rtsc's ``filter_normals``).
:func:`diffuse_curvature`, :func:`diffuse_derivative`
    The curvature tensor ``II`` and the derivative tensor ``C`` averaged as ambient tensors
    (``Σ II_ab u_a ⊗ u_b`` and the symmetric cubic form of ``C``) and projected back onto each receiving
    vertex's tangent frame (rtsc's ``filter_curv`` and ``filter_dcurv``; trimesh2 rotates the tensors into
    the receiving frame, the projection is the same for tangent planes that agree).
:func:`filtered`
    A mesh ready for the line methods: positions smoothed, normals diffused (installed as the mesh's
    :class:`~meshlines.diffgeo.DiffGeo` normals, so curvature and its derivative are recomputed from them, as
    rtsc recomputes them after each button), then the curvature and its derivative diffused.

``σ`` is given in units of the median edge length (trimesh2's ``TriMesh::feature_size``); rtsc starts its
buttons at ``σ = 0.5`` of it and grows it by 1.1 per click.

Examples
--------
>>> import numpy as np
>>> from meshlines.testing import icosphere
>>> m = icosphere(3)
>>> s = smooth_mesh(m, 1.0)
>>> bool(np.allclose(s.F, m.F)), bool(np.linalg.norm(s.V, axis=1).max() < 1.0)  # it shrinks a little
(True, True)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._validation import check_in_range
from .mesh import Mesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .diffgeo import DiffGeo

__all__ = [
    "diffuse",
    "smooth_mesh",
    "diffuse_normals",
    "diffuse_curvature",
    "diffuse_derivative",
    "filtered",
    "median_edge_length",
]


def median_edge_length(mesh: Mesh) -> float:
    """The median edge length (trimesh2's ``feature_size``), the unit of the ``sigma`` of this module."""
    E = mesh.edges
    return float(np.median(np.linalg.norm(mesh.V[E[:, 0]] - mesh.V[E[:, 1]], axis=1)))


def _weights(mesh, sigma, normals):
    """Sparse (n, n) row-normalised weights of :func:`diffuse`."""
    from scipy.sparse import coo_matrix
    from scipy.spatial import cKDTree

    from .diffgeo import DiffGeo

    s = sigma * median_edge_length(mesh)
    geo = DiffGeo.of(mesh)
    N = geo.normals if normals is None else np.asarray(normals, dtype=np.float64)
    A = geo.vertex_areas
    ref = np.flatnonzero(mesh.is_referenced)
    P = mesh.V[ref]
    pairs = cKDTree(P).query_pairs(3.0 * s, output_type="ndarray")
    i = np.concatenate([pairs[:, 0], pairs[:, 1], np.arange(ref.size)])
    j = np.concatenate([pairs[:, 1], pairs[:, 0], np.arange(ref.size)])
    gi, gj = ref[i], ref[j]
    d2 = np.einsum("ij,ij->i", P[i] - P[j], P[i] - P[j])
    nn = np.einsum("ij,ij->i", N[gi], N[gj])
    w = np.exp(-d2 / (2.0 * s * s)) * np.maximum(nn, 0.0) * A[gj]
    W = coo_matrix((w, (gi, gj)), shape=(mesh.n_vertices,) * 2).tocsr()
    tot = np.asarray(W.sum(axis=1)).ravel()
    inv = np.divide(1.0, tot, out=np.zeros_like(tot), where=tot > 0)
    from scipy.sparse import diags

    return diags(inv) @ W, tot > 0


def diffuse(mesh: Mesh, values: ArrayLike, sigma: float, *, normals: ArrayLike | None = None) -> np.ndarray:
    """Gaussian neighbourhood average of per-vertex ``values`` (n,) or (n, k) with ``σ = sigma`` median edge
    lengths (see the module docstring); ``sigma = 0`` returns a copy."""
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    sig = check_in_range(sigma, 0.0, None, name="sigma")
    X = np.array(values, dtype=np.float64, copy=True)
    if X.shape[0] != mesh.n_vertices:
        raise ValueError(f"values: expected {mesh.n_vertices} rows (one per vertex), got {X.shape[0]}")
    if sig == 0:
        return X
    W, ok = _weights(mesh, sig, normals)
    out = W @ X
    out[~ok] = X[~ok]
    return out


def smooth_mesh(mesh: Mesh, sigma: float = 0.5) -> Mesh:
    """The mesh with positions diffused over ``σ = sigma`` median edge lengths (rtsc's ``filter_mesh``)."""
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return Mesh(diffuse(mesh, mesh.V, sigma), mesh.F, name=mesh.name, **_mesh_kwargs(mesh))


def diffuse_normals(mesh: Mesh, sigma: float = 0.5) -> np.ndarray:
    """Unit vertex normals diffused over ``σ = sigma`` median edge lengths (rtsc's ``filter_normals``)."""
    from .diffgeo import DiffGeo

    N = diffuse(mesh, DiffGeo.of(mesh).normals, sigma)
    nrm = np.linalg.norm(N, axis=1, keepdims=True)
    return np.divide(N, nrm, out=np.zeros_like(N), where=nrm > 0)


def diffuse_curvature(geo: DiffGeo, sigma: float = 0.5) -> np.ndarray:
    """The curvature tensor ``(A, B, C)`` of ``geo`` (a :class:`~meshlines.diffgeo.DiffGeo`) in its vertex
    frames, diffused over ``σ = sigma`` median edge lengths as ambient tensors (see the module docstring)."""
    u, v = geo.frames
    A, B, C = np.asarray(geo.curvature_tensor).T
    T = (
        A[:, None, None] * np.einsum("ni,nj->nij", u, u)
        + B[:, None, None] * (np.einsum("ni,nj->nij", u, v) + np.einsum("ni,nj->nij", v, u))
        + C[:, None, None] * np.einsum("ni,nj->nij", v, v)
    )
    n = T.shape[0]
    T = diffuse(geo.mesh, T.reshape(n, 9), sigma, normals=geo.normals).reshape(n, 3, 3)
    return np.stack(
        [
            np.einsum("ni,nij,nj->n", u, T, u),
            np.einsum("ni,nij,nj->n", u, T, v),
            np.einsum("ni,nij,nj->n", v, T, v),
        ],
        axis=1,
    )


def diffuse_derivative(geo: DiffGeo, sigma: float = 0.5) -> np.ndarray:
    """The curvature-derivative tensor ``(a, b, c, d)`` of ``geo`` in its vertex frames, diffused over
    ``σ = sigma`` median edge lengths as an ambient symmetric cubic form (see the module docstring)."""
    u, v = geo.frames
    a, b, c, d = np.asarray(geo.derivative_tensor).T

    def ooo(x, y, z):
        return np.einsum("ni,nj,nk->nijk", x, y, z)

    T = (
        a[:, None, None, None] * ooo(u, u, u)
        + b[:, None, None, None] * (ooo(u, u, v) + ooo(u, v, u) + ooo(v, u, u))
        + c[:, None, None, None] * (ooo(u, v, v) + ooo(v, u, v) + ooo(v, v, u))
        + d[:, None, None, None] * ooo(v, v, v)
    )
    n = T.shape[0]
    T = diffuse(geo.mesh, T.reshape(n, 27), sigma, normals=geo.normals).reshape(n, 3, 3, 3)

    def form(x, y, z):
        return np.einsum("nijk,ni,nj,nk->n", T, x, y, z)

    return np.stack([form(u, u, u), form(u, u, v), form(u, v, v), form(v, v, v)], axis=1)


# DiffGeo attributes computed from the curvature tensor (dropped when it is replaced)
_FROM_CURVATURE = (
    "_eigen",
    "principal",
    "dominant",
    "mean_curvature",
    "gaussian_curvature",
    "face_derivative_tensors",
    "derivative_tensor",
    "derivative_principal",
    "dominant_derivative",
)
_FROM_DERIVATIVE = ("derivative_principal", "dominant_derivative")


def _mesh_kwargs(mesh):
    return {} if getattr(mesh, "manifold_checked", True) else {"allow_nonmanifold": True}


def filtered(
    mesh: Mesh, *, smooth: float = 0.0, normals: float = 0.0, curvature: float = 0.0, derivative: float = 0.0
) -> Mesh:
    """A copy of ``mesh`` prepared for line extraction by rtsc's four filters, in rtsc's order.

    Parameters
    ----------
    mesh : Mesh
    smooth : float, optional
        Smooth the positions with ``σ = smooth`` median edge lengths first (default 0: off).
    normals : float, optional
        Then diffuse the vertex normals with ``σ = normals`` median edge lengths (default 0: off).
    curvature : float, optional
        Then diffuse the curvature tensor (default 0: off); the derivative is recomputed from it.
    derivative : float, optional
        Then diffuse the curvature-derivative tensor (default 0: off).

    Returns
    -------
    Mesh
        A new mesh (the input is not changed) whose :class:`~meshlines.diffgeo.DiffGeo` (the one every line
        method uses, ``DiffGeo.of(m)``) holds the filtered normals, curvature and derivative.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines.diffgeo import DiffGeo
    >>> s = dg.sphere(1.0, subdivisions=3)
    >>> noisy = Mesh(dg.normal_jitter(s.V, s.F, 0.02, rng=np.random.default_rng(0)), s.F)
    >>> err = lambda m: float(np.abs(DiffGeo.of(m).mean_curvature - 1).mean())
    >>> bool(err(filtered(noisy, normals=1.5)) < 0.5 * err(noisy))
    True
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    sm = check_in_range(smooth, 0.0, None, name="smooth")
    sn = check_in_range(normals, 0.0, None, name="normals")
    sc = check_in_range(curvature, 0.0, None, name="curvature")
    sd = check_in_range(derivative, 0.0, None, name="derivative")
    from .diffgeo import DiffGeo

    out = smooth_mesh(mesh, sm) if sm > 0 else Mesh(mesh.V, mesh.F, name=mesh.name, **_mesh_kwargs(mesh))
    if sn > 0:
        N = diffuse_normals(out, sn)
        out._cache[("diffgeo", "corrected")] = DiffGeo(out, normals=N)
    geo = DiffGeo.of(out)
    if sc > 0:
        II = diffuse_curvature(geo, sc)
        for k in _FROM_CURVATURE:
            geo.__dict__.pop(k, None)
        II.flags.writeable = False
        geo.__dict__["curvature_tensor"] = II
    if sd > 0:
        C = diffuse_derivative(geo, sd)
        for k in _FROM_DERIVATIVE:
            geo.__dict__.pop(k, None)
        C.flags.writeable = False
        geo.__dict__["derivative_tensor"] = C
    return out
