"""Discrete differential geometry shared by the feature-line methods (``docs/feature-lines.md`` §3).

Everything is computed lazily, once per mesh, and vectorised over faces (no Python loop over faces):

* per-vertex unit normals (corner-angle, area or Max (1999) weights) and orthonormal tangent frames;
* mixed Voronoi corner and vertex areas (Meyer et al. 2003, docs/feature-lines.md §3.1) and the corner weights
  ``ω_{f,i} = A_{f,i} / A_i``;
* the cotangent Laplacian and the Voronoi mass matrix (docs/feature-lines.md §3.5);
* per-face and per-vertex gradients of scalar fields (docs/feature-lines.md §3.4);
* the per-vertex second fundamental form ``II`` and principal curvatures / directions by per-face least
  squares on normal differences (Rusinkiewicz 2004, docs/feature-lines.md §3.2);
* the per-vertex curvature-derivative tensor ``C = ∇II`` by the same scheme applied to ``II`` (docs/feature-lines.md
  §3.3);
* consistent orientation of unsigned directions (principal directions) inside a face (docs/feature-lines.md §3.4
  pitfall).

:meth:`DiffGeo.of` returns the instance cached on the mesh (``mesh._cache``), so every method that needs
curvature shares one computation.

Sign convention
---------------
The shape operator is ``S = dn``, ``II(e) = ⟨dn(e), e⟩``: with outward normals a sphere of radius R has
``k1 = k2 = +1/R`` (as :mod:`meshlines.datasets_gen` and ``docs/feature-lines.md`` §3.2). Graphs with upward
normals have negative curvature where they are convex from below (a bowl ``z = x² + y²`` has ``k = −2`` at the
bottom). Face orientation is counter-clockwise seen from the side the normals point to.

Two orderings of the principal curvatures are offered:

* :attr:`DiffGeo.principal` -- signed, ``k1 ≥ k2`` (as in :mod:`meshlines.datasets_gen`);
* :attr:`DiffGeo.dominant` -- by magnitude, ``|κ1| ≥ |κ2|`` (as ridges and valleys need, docs/feature-lines.md §2 and
  §4.3).

Tensor storage
--------------
``II`` is stored per vertex as ``(A, B, C)`` in the vertex frame ``(u_i, v_i)``:
``II(x u + y v) = A x² + 2 B x y + C y²``. The derivative tensor is stored as ``(a, b, c, d)``:
``C(w, w, w) = a x³ + 3 b x² y + 3 c x y² + d y³`` for ``w = x u + y v``, i.e. ``D_u II = [[a, b], [b, c]]``
and ``D_v II = [[b, c], [c, d]]``. :attr:`DiffGeo.derivative_principal` re-expresses it in the signed
principal frame ``(d1, d2)``, where ``a = D_{d1} k1`` and ``d = D_{d2} k2``.

References
----------
.. [1] S. Rusinkiewicz, "Estimating curvatures and their derivatives on triangle meshes", 3DPVT 2004,
   doi:10.1109/TDPVT.2004.1335277.
.. [2] M. Meyer, M. Desbrun, P. Schröder, A. H. Barr, "Discrete differential-geometry operators for
   triangulated 2-manifolds", VisMath 2002 / Springer 2003, doi:10.1007/978-3-662-05105-4_2.
.. [3] N. Max, "Weights for computing vertex normals from facet normals", J. Graphics Tools 4(2), 1999,
   doi:10.1080/10867651.1999.10487501.

Examples
--------
>>> import meshlines.datasets_gen as dg
>>> from meshlines import Mesh
>>> from meshlines.diffgeo import DiffGeo
>>> s = dg.sphere(2.0, subdivisions=3)
>>> geo = DiffGeo.of(Mesh(s.V, s.F))
>>> k1, k2, d1, d2 = geo.principal
>>> bool(abs(k1.mean() - 0.5) < 0.01 and abs(k2.mean() - 0.5) < 0.01)
True
>>> geo is DiffGeo.of(geo.mesh)
True
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING, Callable, NamedTuple, TypeVar, cast

import numpy as np
import scipy.sparse as sp

from ._validation import check_choice
from .mesh import Mesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

_T = TypeVar("_T")

__all__ = [
    "DiffGeo",
    "CurvatureField",
    "Principal",
    "Dominant",
    "NORMAL_WEIGHTS",
    "rotate_between",
    "cubic_form",
    "change_cubic_basis",
    "quadratic_form",
    "demarcating_direction",
    "face_orientation_signs",
]

NORMAL_WEIGHTS = ("corrected", "max", "angle", "area")

_EPS = 1e-300


class Principal(NamedTuple):
    """Signed principal curvatures ``k1 ≥ k2`` and unit directions ``d2 = n × d1`` (per vertex)."""

    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray
    d2: np.ndarray


class Dominant(NamedTuple):
    """Principal curvatures ordered by magnitude, ``|kappa1| ≥ |kappa2|``, directions ``dir2 = n × dir1``."""

    kappa1: np.ndarray
    kappa2: np.ndarray
    dir1: np.ndarray
    dir2: np.ndarray


# ------------------------------------------------------------------------------------------------------------
# small vectorised helpers


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def _cross(a, b):
    """Cross product of (..., 3) arrays (faster than ``np.cross`` for long stacks)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _normalize(a):
    n = np.linalg.norm(a, axis=-1, keepdims=True)
    return np.divide(a, n, out=np.zeros_like(a), where=n > _EPS)


def rotate_between(vec: ArrayLike, a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Apply to ``vec`` the smallest rotation that takes unit vector ``a`` to unit vector ``b``.

    Parameters
    ----------
    vec, a, b : (..., 3) ndarray of float
        Broadcastable arrays; ``a`` and ``b`` unit length.

    Returns
    -------
    (..., 3) ndarray of float
        ``R vec`` with ``R`` the rotation about ``a × b`` by the angle between ``a`` and ``b`` (Rodrigues'
        formula written as ``v c + w × v + w (w·v)/(1 + c)``, ``w = a × b``, ``c = a·b``). For nearly opposite
        ``a`` and ``b`` (``c < −1 + 1e-12``) the rotation is undefined and ``vec`` is reflected through the
        plane perpendicular to ``a`` instead.

    Examples
    --------
    >>> rotate_between(np.array([1.0, 0, 0]), np.array([0, 0, 1.0]), np.array([1.0, 0, 0])).round(12).tolist()
    [0.0, 0.0, -1.0]
    """
    vec, a, b = np.broadcast_arrays(np.asarray(vec, float), np.asarray(a, float), np.asarray(b, float))
    w = _cross(a, b)
    c = _dot(a, b)
    den = 1.0 + c
    ok = den > 1e-12
    scale = np.divide(_dot(w, vec), den, out=np.zeros_like(den), where=ok)
    out = vec * c[..., None] + _cross(w, vec) + w * scale[..., None]
    if not np.all(ok):
        bad = ~ok
        out[bad] = vec[bad] - 2.0 * _dot(vec[bad], a[bad])[..., None] * a[bad]
    return out


def quadratic_form(II: np.ndarray, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
    """``II(w, w)`` for ``w = (x, y)`` in the frame of ``II = (A, B, C)``: ``A x² + 2 B x y + C y²``."""
    A, B, C = II[..., 0], II[..., 1], II[..., 2]
    return A * x * x + 2.0 * B * x * y + C * y * y


def _trilinear(Cabcd, u, v, w):
    """Trilinear form of the fully symmetric 2-D 3-tensor ``(a, b, c, d)`` on vectors ``u, v, w`` (..., 2)."""
    a, b, c, d = Cabcd[..., 0], Cabcd[..., 1], Cabcd[..., 2], Cabcd[..., 3]
    u0, u1 = u[..., 0], u[..., 1]
    v0, v1 = v[..., 0], v[..., 1]
    w0, w1 = w[..., 0], w[..., 1]
    return (
        a * u0 * v0 * w0
        + b * (u0 * v0 * w1 + u0 * v1 * w0 + u1 * v0 * w0)
        + c * (u0 * v1 * w1 + u1 * v0 * w1 + u1 * v1 * w0)
        + d * u1 * v1 * w1
    )


def change_cubic_basis(Cabcd: np.ndarray, e0: np.ndarray, e1: np.ndarray) -> np.ndarray:
    """Entries ``(a, b, c, d)`` of a symmetric 2-D 3-tensor in a new basis ``(e0, e1)``.

    ``e0`` and ``e1`` (..., 2) are the new basis vectors in coordinates of the old basis; the new entries are
    ``C(e0, e0, e0)``, ``C(e0, e0, e1)``, ``C(e0, e1, e1)`` and ``C(e1, e1, e1)``.

    Examples
    --------
    >>> C = np.array([1.0, 0.0, 0.0, 0.0])  # C(w, w, w) = x³
    >>> change_cubic_basis(C, np.array([0.0, 1.0]), np.array([-1.0, 0.0])).tolist()  # rotate by 90°
    [0.0, 0.0, 0.0, -1.0]
    """
    return np.stack(
        [
            _trilinear(Cabcd, e0, e0, e0),
            _trilinear(Cabcd, e0, e0, e1),
            _trilinear(Cabcd, e0, e1, e1),
            _trilinear(Cabcd, e1, e1, e1),
        ],
        axis=-1,
    )


def cubic_form(Cabcd: np.ndarray, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
    """``C(w, w, w) = a x³ + 3 b x² y + 3 c x y² + d y³`` for ``w = (x, y)`` in the frame of ``C``."""
    a, b, c, d = Cabcd[..., 0], Cabcd[..., 1], Cabcd[..., 2], Cabcd[..., 3]
    return a * x**3 + 3.0 * b * x * x * y + 3.0 * c * x * y * y + d * y**3


def demarcating_direction(Cabcd: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The unit direction ``g = argmax_{|w|=1} C(w, w, w)`` per row (docs/feature-lines.md §4.7), in the frame of ``C``.

    Parameters
    ----------
    Cabcd : (k, 4) ndarray of float
        Derivative tensors ``(a, b, c, d)``.

    Returns
    -------
    phi : (k,) ndarray of float
        Angle of ``g = (cos φ, sin φ)`` in the tensor's frame.
    cmax : (k,) ndarray of float
        ``C(g, g, g) ≥ 0`` (the largest curvature change).

    Notes
    -----
    With ``w = (cos φ, sin φ)`` and ``t = tan φ``, ``dC/dφ = 0`` is the cubic
    ``−c t³ + (d − 2b) t² + (2c − a) t + b = 0``; ``φ = ±π/2`` is tested too. ``C`` is evaluated at every real
    root in both orientations ``±w`` (``C(−w) = −C(w)``) and the maximum kept. Rows whose leading coefficient
    vanishes (relative to the others) are solved as quadratic or linear equations. The compiled kernel
    (:func:`meshlines._kernels.demarcating_direction`) solves the cubics in closed form and polishes the roots
    by Newton steps; the numpy reference (``DiffGeo._kernels = False``) finds the roots of all rows at once
    from the eigenvalues of their companion matrices. The two agree to rounding (``cmax`` to about 1e-15
    relative, ``φ`` to about 1e-13), except that where two directions give exactly the same maximum they may
    return different ones of them.

    Examples
    --------
    >>> phi, cmax = demarcating_direction(np.array([[0.0, 0.0, 1.0, 0.0]]))  # C = 3 x y²
    >>> round(float(np.cos(phi[0]) ** 2), 6), round(float(cmax[0]), 6)  # cos²φ = 1/3, max 2/√3
    (0.333333, 1.154701)
    """
    Cabcd = np.asarray(Cabcd, dtype=float).reshape(-1, 4)
    if DiffGeo._kernels:
        return _compiled().demarcating_direction(_arg(Cabcd))
    a, b, c, d = Cabcd.T
    k = Cabcd.shape[0]
    # polynomial coefficients of -c t^3 + (d - 2b) t^2 + (2c - a) t + b, highest first
    p3, p2, p1, p0 = -c, d - 2.0 * b, 2.0 * c - a, b
    scale = np.maximum.reduce([np.abs(p3), np.abs(p2), np.abs(p1), np.abs(p0)]) + _EPS
    cand = [np.full(k, np.pi / 2)]
    lead = np.abs(p3) > 1e-12 * scale
    roots = np.full((k, 3), np.nan)
    if np.any(lead):
        # companion matrix of the monic cubic t^3 + q2 t^2 + q1 t + q0
        q2, q1, q0 = p2[lead] / p3[lead], p1[lead] / p3[lead], p0[lead] / p3[lead]
        M = np.zeros((q0.size, 3, 3))
        M[:, 0, :] = np.stack([-q2, -q1, -q0], axis=1)
        M[:, 1, 0] = 1.0
        M[:, 2, 1] = 1.0
        ev = np.linalg.eigvals(M)
        real = np.abs(ev.imag) <= 1e-9 * (1.0 + np.abs(ev.real))
        roots[lead] = np.where(real, ev.real, np.nan)
    quad = ~lead
    if np.any(quad):
        A2, A1, A0 = p2[quad], p1[quad], p0[quad]
        disc = A1 * A1 - 4.0 * A2 * A0
        sq = np.sqrt(np.maximum(disc, 0.0))
        has2 = (np.abs(A2) > 1e-12 * scale[quad]) & (disc >= 0)
        r1 = np.where(has2, (-A1 + sq) / np.where(has2, 2.0 * A2, 1.0), np.nan)
        r2 = np.where(has2, (-A1 - sq) / np.where(has2, 2.0 * A2, 1.0), np.nan)
        lin = ~has2 & (np.abs(A1) > 1e-12 * scale[quad])
        r3 = np.where(lin, -A0 / np.where(lin, A1, 1.0), np.nan)
        roots[quad] = np.stack([r1, r2, r3], axis=1)
    for j in range(3):
        cand.append(np.arctan(roots[:, j]))
    phis = np.stack(cand, axis=1)  # (k, 4), NaN where no root
    phis = np.concatenate([phis, phis + np.pi], axis=1)
    vals = cubic_form(Cabcd[:, None, :], np.cos(phis), np.sin(phis))
    vals = np.where(np.isnan(vals), -np.inf, vals)
    j = np.argmax(vals, axis=1)
    phi = phis[np.arange(k), j]
    cmax = vals[np.arange(k), j]
    return np.mod(phi, 2 * np.pi), np.maximum(cmax, 0.0)


def face_orientation_signs(directions: ArrayLike, F: ArrayLike) -> np.ndarray:
    """Signs that orient an unsigned per-vertex direction field consistently inside each face.

    Parameters
    ----------
    directions : (n, 3) ndarray of float
        Unit directions defined up to sign (e.g. principal directions).
    F : (m, 3) ndarray of int
        Faces.

    Returns
    -------
    (m, 3) ndarray of float
        ``+1`` or ``−1`` per corner such that ``signs[f, k] * directions[F[f, k]]`` has a non-negative dot
        product with the direction at corner 0 (``signs[:, 0] == 1``).

    Examples
    --------
    >>> D = np.array([[1.0, 0, 0], [-1.0, 0.1, 0], [0.9, -0.1, 0]])
    >>> face_orientation_signs(D, np.array([[0, 1, 2]])).tolist()
    [[1.0, -1.0, 1.0]]
    """
    D = np.asarray(directions, dtype=float)
    F = np.asarray(F)
    if (
        DiffGeo._kernels
        and D.ndim == 2
        and D.shape[1] == 3
        and F.ndim == 2
        and F.shape[1] == 3
        and F.dtype.kind in "iu"
        and F.size
        and 0 <= F.min()
        and F.max() < D.shape[0]
    ):
        return _compiled().face_orientation_signs(_arg(D), _arg(F.astype(np.int64, copy=False)))
    d0 = D[F[:, 0]]
    s = np.ones(F.shape, dtype=float)
    for k in (1, 2):
        s[:, k] = np.where(_dot(D[F[:, k]], d0) < 0, -1.0, 1.0)
    return s


# ------------------------------------------------------------------------------------------------------------


_CHUNK = 1 << 18  # vertices per chunk of the chunked per-vertex passes (bounded temporaries, same numbers)


def _compiled():
    """The compiled kernels (:mod:`meshlines._kernels`, imported on first use: it imports numba)."""
    from . import _kernels

    return _kernels


def _arg(a):
    """``a`` as a C-contiguous read-only array: the compiled kernels see one array type per argument, so each
    is compiled (and cached) once."""
    a = np.ascontiguousarray(a)
    if a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


def _angles_arg(mesh):
    """The mesh's corner angles if it keeps them, else an empty (0, 3) array: the compiled normal correction
    (their only reader in the kernel) then computes each face's angles itself (the same numbers, no (m, 3)
    array)."""
    ca = mesh.__dict__.get("corner_angles")
    return _arg(ca if ca is not None else np.empty((0, 3)))


def _mesh_cached(fn: Callable[[DiffGeo], _T]) -> property:
    """Like ``cached_property``, but stored in ``mesh._cache`` so that every :class:`DiffGeo` of a mesh (any
    normal weighting) shares quantities that depend on the vertex positions only."""
    key = "diffgeo." + fn.__name__

    def getter(self: DiffGeo) -> _T:
        cache = self.mesh._cache
        if key not in cache:
            cache[key] = fn(self)
        return cache[key]

    getter.__doc__ = fn.__doc__
    getter.__name__ = fn.__name__
    getter.__annotations__ = dict(fn.__annotations__)  # the property's type is that of the quantity
    return property(getter)


class DiffGeo:
    """Per-mesh discrete differential geometry: normals, areas, operators, curvature and its derivative.

    Parameters
    ----------
    mesh : Mesh
        The triangle mesh (counter-clockwise faces, outward normals for closed surfaces).
    normals : {'corrected', 'max', 'angle', 'area'} or (n, 3) array_like of float, optional
        Vertex normals used for curvature (see Notes): ``"corrected"`` (default) Max-weighted normals with one
        second-order correction step; ``"max"`` face normals averaged with Max (1999) weights (trimesh2's
        choice); ``"angle"`` corner-angle weights (:attr:`Mesh.vertex_normals`); ``"area"`` face-area weights;
        or explicit normals (normalised here).

    Notes
    -----
    Use :meth:`of` to obtain the cached instance for the default (or a named) normal weighting; constructing
    ``DiffGeo`` directly never caches. All arrays are computed on first access and are read-only.

    The Rusinkiewicz estimate differentiates the vertex normals, so a normal error ``δ`` becomes a curvature
    error ``δ/h`` (``h`` the edge length) and a curvature-derivative error ``δ/h²``. Averaged face normals are
    only first-order accurate (``δ = O(h)``) on irregular meshes, which leaves an ``O(1)`` curvature error
    that does not decrease under refinement and breaks ridges into doubled fragments. Max weights,
    ``sin γ_i / (|e_ij| |e_ik|)`` per corner, are exact on a sphere but not on other surfaces.

    ``"corrected"`` removes the first-order error: with ``II`` from a first pass on Max normals, each face
    ``(i, j, k)`` predicts the normal at ``i`` as its face normal tilted back by the slope ``g`` of the chord
    plane of the osculating paraboloid ``z = −½ II(x)`` through ``p_j, p_k`` (in the tangent frame at ``i``,
    ``g·x_j = −½ II(x_j)``, ``g·x_k = −½ II(x_k)``); the predictions are averaged with corner-angle weights.
    The remaining error comes from cubic terms, ``δ = O(h²)``, so curvature converges at first order or
    better. It costs one extra curvature pass. On an ellipsoid (3, 2, 1) from a subdivided icosphere (level 6,
    81920 faces) the largest curvature error drops from 0.26 to 0.010; on regular grids it changes little.

    Faces of zero area contribute nothing (their weights are zero).

    The normals, frames, areas, curvature and derivative tensors are computed by compiled per-face loops
    (:mod:`meshlines._kernels`, numba, cached on disk after the first compilation); the vectorised numpy
    implementation of the same formulas is kept as the reference (set the private attribute ``_kernels`` of
    an instance to ``False`` to use it). The two agree to rounding.

    Examples
    --------
    >>> from meshlines import Mesh
    >>> import meshlines.datasets_gen as dg
    >>> c = dg.cylinder(0.5, 2.0, n_around=48, n_along=25)
    >>> geo = DiffGeo.of(Mesh(c.V, c.F))
    >>> inner = ~geo.mesh.is_boundary_vertex
    >>> k1, k2, d1, d2 = geo.principal
    >>> round(float(np.median(k1[inner])), 2), round(float(np.median(np.abs(k2[inner]))), 3)
    (2.0, 0.0)
    """

    _kernels = True  # compiled kernels (False: the numpy reference implementation)

    def __init__(self, mesh: Mesh, *, normals: str | ArrayLike = "corrected") -> None:
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        self.mesh = mesh
        if isinstance(normals, str):
            self.normal_weights = check_choice(normals, NORMAL_WEIGHTS, name="normals")
            self._explicit_normals = None
        else:
            N = np.array(normals, dtype=np.float64)
            if N.shape != (mesh.n_vertices, 3) or not np.all(np.isfinite(N)):
                raise ValueError(
                    f"normals: expected a finite ({mesh.n_vertices}, 3) array or one of {NORMAL_WEIGHTS}, "
                    f"got shape {N.shape}"
                )
            self.normal_weights = "explicit"
            self._explicit_normals = _normalize(N)

    @classmethod
    def of(cls, mesh: Mesh, *, normals: str = "corrected") -> DiffGeo:
        """The :class:`DiffGeo` of ``mesh`` for a named normal weighting, cached in ``mesh._cache``."""
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        check_choice(normals, NORMAL_WEIGHTS, name="normals")
        key = ("diffgeo", normals)
        geo = mesh._cache.get(key)
        if geo is None:
            geo = cls(mesh, normals=normals)
            mesh._cache[key] = geo
        return geo

    def __repr__(self):
        return f"DiffGeo({self.mesh!r}, normals={self.normal_weights!r})"

    # ----------------------------------------------------------------------------------------------------
    # normals, frames, areas
    @cached_property
    def normals(self) -> np.ndarray:
        """(n, 3) unit vertex normals (zero for unreferenced vertices)."""
        if self._explicit_normals is not None:
            return _ro(self._explicit_normals)
        m = self.mesh
        if self.normal_weights == "angle":
            return m.vertex_normals
        if self.normal_weights == "corrected":
            if self._kernels:
                return _ro(self._corrected_normals_compiled())
            first = DiffGeo(m, normals="max")
            first._kernels = False
            return _ro(_corrected_normals(first))
        if self._kernels:
            N = _compiled().vertex_normals(
                _arg(m.V),
                _arg(m.F),
                _arg(m.face_normals),
                _arg(m.face_areas),
                m.n_vertices,
                self.normal_weights == "area",
            )
            return _ro(N)
        V, F = m.V, m.F
        n = m.n_vertices
        cross = m.face_normals * (2.0 * m.face_areas)[:, None]  # unnormalised area vector
        w = np.empty((m.n_faces, 3, 3))  # per corner
        for k in range(3):
            if self.normal_weights == "area":
                w[:, k] = cross
            else:  # Max 1999: cross(e1, e2) / (|e1|^2 |e2|^2) at the corner
                p = V[F[:, k]]
                l1 = _dot(V[F[:, (k + 1) % 3]] - p, V[F[:, (k + 1) % 3]] - p)
                l2 = _dot(V[F[:, (k + 2) % 3]] - p, V[F[:, (k + 2) % 3]] - p)
                den = l1 * l2
                w[:, k] = cross * np.divide(1.0, den, out=np.zeros_like(den), where=den > _EPS)[:, None]
        return _ro(_normalize(_scatter_corners(F, w, n)))

    def _corrected_normals_compiled(self):
        """:func:`_corrected_normals` of the Max-weighted normals, by the compiled kernels."""
        K = _compiled()
        m = self.mesh
        V, F, Nf, n = _arg(m.V), _arg(m.F), _arg(m.face_normals), m.n_vertices
        W = m._cache.get("diffgeo.corner_weights")
        if W is None:
            W = self._voronoi_compiled()[2]
        N1 = _arg(K.vertex_normals(V, F, Nf, _arg(m.face_areas), n, False))
        u1, v1 = (_arg(a) for a in K.tangent_frames(N1))
        II1 = _arg(K.curvature_tensor(V, F, Nf, N1, u1, _arg(W), n))
        # the corner angles (the weights of the correction) from the mesh if it keeps them, else face by face
        return K.corrected_normals(V, F, Nf, _angles_arg(m), N1, u1, v1, II1)

    @cached_property
    def frames(self) -> tuple[np.ndarray, np.ndarray]:
        """``(u, v)``: two (n, 3) arrays, an orthonormal tangent frame per vertex with ``u × v = n``.

        ``u`` is the normalised ``n × a`` where ``a`` is the coordinate axis least aligned with ``n`` (a
        deterministic choice; results never depend on it).
        """
        N = self.normals
        if self._kernels:
            u, v = _compiled().tangent_frames(_arg(N))
            return _ro(u), _ro(v)
        helper = np.zeros_like(N)
        helper[np.arange(N.shape[0]), np.argmin(np.abs(N), axis=1)] = 1.0
        u = _normalize(np.cross(N, helper))
        v = np.cross(N, u)
        return _ro(u), _ro(v)

    def _voronoi_compiled(self):
        """Corner areas, vertex areas and corner weights by the compiled kernel; the vertex areas and corner
        weights are cached on the mesh, the corner areas only when :attr:`corner_areas` is asked for (the
        curvature needs the weights alone: 24 bytes a face less)."""
        m = self.mesh
        CA, A, W = _compiled().voronoi_areas(_arg(m.V), _arg(m.F), _arg(m.face_areas), m.n_vertices)
        cache = m._cache
        cache.setdefault("diffgeo.vertex_areas", _ro(A))
        cache.setdefault("diffgeo.corner_weights", _ro(W))
        return _ro(CA), cache["diffgeo.vertex_areas"], cache["diffgeo.corner_weights"]

    @_mesh_cached
    def corner_areas(self) -> np.ndarray:
        """(m, 3) mixed Voronoi area of each face at each corner (Meyer et al., docs/feature-lines.md §3.1).

        A face is obtuse at corner ``k`` where ``u·w < 0`` for its edge vectors there (``u = p_{k+1} − p_k``,
        ``w = p_{k+2} − p_k``): that corner gets half the face area and the others a quarter. Otherwise corner
        ``k`` gets ``(|e_j|² cot γ_j + |e_i|² cot γ_i) / 8`` over the two other corners, with the cotangents
        ``(u·w) / (2 A_f)`` (zero where not finite).
        """
        if self._kernels:
            return self._voronoi_compiled()[0]
        m = self.mesh
        V, F = m.V, m.F
        area = m.face_areas
        e = np.stack([V[F[:, (k + 2) % 3]] - V[F[:, (k + 1) % 3]] for k in range(3)], axis=1)  # opposite k
        l2 = _dot(e, e)  # (m, 3) squared length of the edge opposite corner k
        # u·w of the edge vectors at corner k, u = p_{k+1} − p_k = e_{k+2}, w = p_{k+2} − p_k = −e_{k+1}
        uw = -_dot(e[:, [1, 2, 0]], e[:, [2, 0, 1]])
        with np.errstate(divide="ignore", invalid="ignore"):
            cot = uw / (2.0 * area)[:, None]  # cos/sin = (u·w) / |u × w|
        cot = np.where(np.isfinite(cot), cot, 0.0)
        vor = np.empty_like(l2)
        for k in range(3):
            j, i = (k + 1) % 3, (k + 2) % 3
            # corner k: the edge k-i is opposite corner j, the edge k-j opposite corner i
            vor[:, k] = (l2[:, j] * cot[:, j] + l2[:, i] * cot[:, i]) / 8.0
        obtuse = uw < 0
        # cast: .any(axis=1) of a 2-D array is an array (numpy's stubs also allow a scalar)
        any_obtuse = cast(np.ndarray, obtuse.any(axis=1))
        out = np.where(any_obtuse[:, None], np.where(obtuse, area[:, None] / 2, area[:, None] / 4), vor)
        return _ro(out)

    @_mesh_cached
    def vertex_areas(self) -> np.ndarray:
        """(n,) mixed Voronoi area ``A_i`` of each vertex (they sum to the surface area)."""
        if self._kernels:
            return self._voronoi_compiled()[1]
        F = self.mesh.F
        return _ro(np.bincount(F.ravel(), weights=self.corner_areas.ravel(), minlength=self.mesh.n_vertices))

    @_mesh_cached
    def corner_weights(self) -> np.ndarray:
        """(m, 3) weights ``ω_{f,i} = A_{f,i} / A_i``; they sum to 1 over the faces around each vertex."""
        if self._kernels:
            return self._voronoi_compiled()[2]
        A = self.vertex_areas[self.mesh.F]
        return _ro(np.divide(self.corner_areas, A, out=np.zeros_like(A), where=A > _EPS))

    # ----------------------------------------------------------------------------------------------------
    # operators
    @_mesh_cached
    def cotan_laplacian(self) -> sp.csr_matrix:
        """(n, n) sparse symmetric cotangent matrix ``L`` (negative semi-definite, libigl's convention).

        ``L_ij = (cot α_ij + cot β_ij) / 2`` for an edge ``ij`` and ``L_ii = −Σ_j L_ij``; the Laplace-Beltrami
        operator of docs/feature-lines.md §3.5 is ``M⁻¹ L`` with ``M`` = :attr:`mass_matrix`.
        """
        m = self.mesh
        F = m.F
        with np.errstate(divide="ignore", invalid="ignore"):
            cot = 1.0 / np.tan(m.corner_angles)
        cot = np.where(np.isfinite(cot), cot, 0.0)
        rows, cols, vals = [], [], []
        for k in range(3):
            i, j = F[:, (k + 1) % 3], F[:, (k + 2) % 3]
            w = 0.5 * cot[:, k]
            rows += [i, j, i, j]
            cols += [j, i, i, j]
            vals += [w, w, -w, -w]
        n = m.n_vertices
        L = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
        return L.tocsr()

    @_mesh_cached
    def mass_matrix(self) -> sp.csr_matrix:
        """(n, n) sparse diagonal matrix of the mixed Voronoi areas."""
        return sp.diags(self.vertex_areas).tocsr()

    def laplace_beltrami(self, values: ArrayLike) -> np.ndarray:
        """``(Δs)_i = (1/A_i) (L s)_i`` for a per-vertex field (n,) or fields (n, c) (docs/feature-lines.md §3.5).

        Equivalent to docs/feature-lines.md §3.5's ``(1/(2A_i)) Σ_j (cot α_ij + cot β_ij)(s_j − s_i)``; zero where
        ``A_i = 0``.

        Examples
        --------
        >>> import meshlines.datasets_gen as dg
        >>> from meshlines import Mesh
        >>> s = dg.sphere(1.0, subdivisions=4)
        >>> geo = DiffGeo.of(Mesh(s.V, s.F))
        >>> lap = geo.laplace_beltrami(s.V[:, 2])  # Δz = −2 z on the unit sphere
        >>> bool(np.max(np.abs(lap + 2 * s.V[:, 2])) < 0.05)
        True
        """
        s = self._check_field(values, "values")
        Ls = self.cotan_laplacian @ s
        A = self.vertex_areas.reshape((-1,) + (1,) * (Ls.ndim - 1))
        return np.divide(Ls, A, out=np.zeros_like(Ls), where=A > _EPS)

    def _check_field(self, values, name):
        s = np.asarray(values, dtype=np.float64)
        n = self.mesh.n_vertices
        if s.ndim not in (1, 2) or s.shape[0] != n:
            raise ValueError(
                f"{name}: expected a per-vertex array of shape ({n},) or ({n}, c), got {s.shape}"
            )
        if not np.all(np.isfinite(s)):
            raise ValueError(f"{name}: contains NaN or inf")
        return s

    @_mesh_cached
    def _face_edge_perp(self):
        """(m, 3, 3) vectors ``N_f × e_k / (2 A_f)`` (``e_k`` the edge opposite corner k,
        counter-clockwise)."""
        m = self.mesh
        if self._kernels:
            return _compiled().face_edge_perp(_arg(m.V), _arg(m.F), _arg(m.face_normals), _arg(m.face_areas))
        V, F = m.V, m.F
        N = m.face_normals
        twoA = 2.0 * m.face_areas
        inv = np.divide(1.0, twoA, out=np.zeros_like(twoA), where=twoA > _EPS)
        out = np.empty((m.n_faces, 3, 3))
        for k in range(3):
            e = V[F[:, (k + 2) % 3]] - V[F[:, (k + 1) % 3]]
            out[:, k] = _cross(N, e) * inv[:, None]
        return out

    def _face_edge_perp_rows(self, start, stop):
        """Rows ``start:stop`` of :attr:`_face_edge_perp`: from the mesh's cache if it holds them, else
        computed for those faces only (the same per-face numbers; 72 bytes a face are not kept)."""
        P = self.mesh._cache.get("diffgeo._face_edge_perp")
        if P is not None:
            return P[start:stop]
        m = self.mesh
        F = m.F[start:stop]
        N = m.face_normals[start:stop]
        area = m.face_areas[start:stop]
        if self._kernels:
            return _compiled().face_edge_perp(_arg(m.V), _arg(F), _arg(N), _arg(area))
        V = m.V
        twoA = 2.0 * area
        inv = np.divide(1.0, twoA, out=np.zeros_like(twoA), where=twoA > _EPS)
        out = np.empty((F.shape[0], 3, 3))
        for k in range(3):
            e = V[F[:, (k + 2) % 3]] - V[F[:, (k + 1) % 3]]
            out[:, k] = _cross(N, e) * inv[:, None]
        return out

    def face_gradient(self, values: ArrayLike) -> np.ndarray:
        """Constant gradient of the linear interpolant of a per-vertex field in each face (docs/feature-lines.md §3.4).

        Parameters
        ----------
        values : (n,) or (n, c) array_like of float
            Per-vertex field values (use :meth:`corner_gradient` for values given per face corner).

        Returns
        -------
        (m, 3) or (m, c, 3) ndarray of float
            ``∇_f s = Σ_k s_k (N_f × e_k) / (2 A_f)``, tangent to each face.

        Examples
        --------
        >>> from meshlines import Mesh
        >>> geo = DiffGeo(Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]))
        >>> geo.face_gradient(np.array([0.0, 2.0, 3.0])).tolist()
        [[2.0, 3.0, 0.0]]
        """
        m = self.mesh
        P = self._face_edge_perp
        s = self._check_field(values, "values")
        sf = s[m.F]  # (m, 3) or (m, 3, c)
        if s.ndim == 1:
            return np.einsum("fk,fkj->fj", sf, P)
        return np.einsum("fkc,fkj->fcj", sf, P)

    def corner_gradient(self, values: ArrayLike) -> np.ndarray:
        """Per-face gradient of per-corner values ``(m, 3)``, for fields that are only consistent inside a
        face (e.g. after :func:`face_orientation_signs`); see :meth:`face_gradient`."""
        s = np.asarray(values, dtype=np.float64)
        if s.shape != (self.mesh.n_faces, 3):
            raise ValueError(
                f"values: expected per-corner values of shape ({self.mesh.n_faces}, 3), got {s.shape}"
            )
        return np.einsum("fk,fkj->fj", s, self._face_edge_perp)

    def face_to_vertex(self, face_vectors: ArrayLike) -> np.ndarray:
        """Voronoi-weighted average of per-face tangent vectors, each rotated into the vertex tangent plane.

        ``X_i = Σ_{f∋i} ω_{f,i} R_{f→i} X_f`` with ``R_{f→i}`` the rotation taking ``N_f`` to ``n_i``
        (docs/feature-lines.md §3.4). Accepts (m, 3) and returns (n, 3).
        """
        m = self.mesh
        X = np.asarray(face_vectors, dtype=np.float64)
        if X.shape != (m.n_faces, 3):
            raise ValueError(f"face_vectors: expected shape ({m.n_faces}, 3), got {X.shape}")
        F = m.F
        Nf = m.face_normals
        Nv = self.normals
        w = self.corner_weights
        R = np.empty((m.n_faces, 3, 3))
        for k in range(3):
            R[:, k] = rotate_between(X, Nf, Nv[F[:, k]]) * w[:, k : k + 1]
        return _scatter_corners(F, R, m.n_vertices)

    def vertex_average(self, face_values: ArrayLike) -> np.ndarray:
        """Voronoi-weighted average ``x_i = Σ_{f∋i} ω_{f,i} x_f`` of per-face (m,) or per-corner (m, 3) data.

        Examples
        --------
        >>> from meshlines import Mesh
        >>> geo = DiffGeo(Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], [[0, 1, 3], [0, 3, 2]]))
        >>> geo.vertex_average(np.array([1.0, 3.0])).tolist()  # vertex 0 and 3 see both faces equally
        [2.0, 1.0, 3.0, 2.0]
        """
        m = self.mesh
        x = np.asarray(face_values, dtype=np.float64)
        if x.shape == (m.n_faces,):  # as _accumulate of the value repeated at the three corners
            F, w = m.F, self.corner_weights
            return np.bincount(F.ravel(), weights=(w * x[:, None]).ravel(), minlength=m.n_vertices)
        if x.shape != (m.n_faces, 3):
            raise ValueError(f"face_values: expected shape ({m.n_faces},) or ({m.n_faces}, 3), got {x.shape}")
        return self._accumulate(x[:, :, None])[:, 0]

    def vertex_gradient(self, values: ArrayLike) -> np.ndarray:
        """Per-vertex gradient of a per-vertex field (n,) -> (n, 3), tangent to the vertex normal
        (docs/feature-lines.md §3.4).

        Examples
        --------
        >>> import meshlines.datasets_gen as dg
        >>> from meshlines import Mesh
        >>> g = dg.polynomial_graph([0, 0, 0, 0, 0, 0, 0], n=11)  # the plane z = 0
        >>> geo = DiffGeo.of(Mesh(g.V, g.F))
        >>> G = geo.vertex_gradient(2 * g.V[:, 0] - g.V[:, 1])
        >>> bool(np.allclose(G, [2.0, -1.0, 0.0]))
        True
        """
        s = self._check_field(values, "values")
        if s.ndim != 1:
            raise ValueError(f"values: expected a single per-vertex field of shape ({self.mesh.n_vertices},)")
        return self.face_to_vertex(self.face_gradient(s))

    # ----------------------------------------------------------------------------------------------------
    # per-face frames shared by the curvature and derivative fits
    @_mesh_cached
    def _face_frames(self):
        m = self.mesh
        V, F = m.V, m.F
        e = np.stack([V[F[:, (k + 2) % 3]] - V[F[:, (k + 1) % 3]] for k in range(3)], axis=1)  # (m, 3, 3)
        t = _normalize(e[:, 0])
        N = m.face_normals
        b = _cross(N, t)
        x = _dot(e, t[:, None, :])  # (m, 3)
        y = _dot(e, b[:, None, :])
        return t, b, x, y

    @cached_property
    def _vertex_frames_in_faces(self):
        """Coordinates ``(α, β)`` of each corner's rotated vertex frame ``(u, v)`` in the face frame.

        Returns (m, 3, 2) arrays ``U`` and ``W`` with ``U[f, k] = (u'·t, u'·b)`` and ``W[f, k] = (v'·t,
        v'·b)``, where ``u', v'`` are ``u_i, v_i`` rotated by the smallest rotation taking ``n_i`` to ``N_f``.
        """
        m = self.mesh
        F = m.F
        t, b, _, _ = self._face_frames
        Nf = m.face_normals
        u, v = self.frames
        Nv = self.normals
        U = np.empty((m.n_faces, 3, 2))
        W = np.empty((m.n_faces, 3, 2))
        for k in range(3):
            i = F[:, k]
            ur = rotate_between(u[i], Nv[i], Nf)
            U[:, k, 0], U[:, k, 1] = _dot(ur, t), _dot(ur, b)
            # the rotation maps (u, v, n) to (u', v', N_f), so v' = N_f × u': in the (t, b) plane, (−β, α)
            W[:, k, 0], W[:, k, 1] = -U[:, k, 1], U[:, k, 0]
        return U, W

    def _accumulate(self, per_corner):
        """Sum ``ω_{f,i} * per_corner[f, k, ...]`` into the vertices (:func:`_scatter_corners`)."""
        m = self.mesh
        shape = per_corner.shape[2:]
        flat = per_corner.reshape(m.n_faces, 3, -1) * self.corner_weights[:, :, None]
        return _scatter_corners(m.F, flat, m.n_vertices).reshape((m.n_vertices,) + shape)

    # ----------------------------------------------------------------------------------------------------
    # curvature (Rusinkiewicz 2004)
    @cached_property
    def face_curvature_tensors(self) -> np.ndarray:
        """(m, 3) per-face second fundamental form ``(e, f, g)`` in the face frame (docs/feature-lines.md §3.2 step 3).

        The face frame is ``t = e_0/|e_0|``, ``b = N_f × t`` with ``e_0 = p_2 − p_1``. The three edges give
        six equations ``II (x_j, y_j)ᵀ = (Δn_j·t, Δn_j·b)ᵀ`` for the three unknowns, solved by least squares
        (closed-form 3×3 normal equations, solved for all faces at once).
        """
        m = self.mesh
        F = m.F
        Nv = self.normals
        t, b, x, y = self._face_frames
        dn = np.stack([Nv[F[:, (k + 2) % 3]] - Nv[F[:, (k + 1) % 3]] for k in range(3)], axis=1)
        dt = _dot(dn, t[:, None, :])
        db = _dot(dn, b[:, None, :])
        sxx, sxy, syy = (x * x).sum(1), (x * y).sum(1), (y * y).sum(1)
        M = np.zeros((m.n_faces, 3, 3))
        M[:, 0, 0] = sxx
        M[:, 0, 1] = M[:, 1, 0] = sxy
        M[:, 1, 1] = sxx + syy
        M[:, 1, 2] = M[:, 2, 1] = sxy
        M[:, 2, 2] = syy
        r = np.stack([(x * dt).sum(1), (y * dt + x * db).sum(1), (y * db).sum(1)], axis=1)
        return _ro(_solve_batched(M, r))

    @cached_property
    def curvature_tensor(self) -> np.ndarray:
        """(n, 3) per-vertex ``II = (A, B, C)`` in the vertex frame :attr:`frames` (docs/feature-lines.md §3.2 step
        4)."""
        if self._kernels:
            m = self.mesh
            II = _compiled().curvature_tensor(
                _arg(m.V),
                _arg(m.F),
                _arg(m.face_normals),
                _arg(self.normals),
                _arg(self.frames[0]),
                _arg(self.corner_weights),
                m.n_vertices,
            )
            return _ro(II)
        efg = self.face_curvature_tensors
        U, W = self._vertex_frames_in_faces
        e, f, g = efg[:, None, 0], efg[:, None, 1], efg[:, None, 2]
        a1, b1 = U[..., 0], U[..., 1]
        a2, b2 = W[..., 0], W[..., 1]
        A = e * a1 * a1 + 2 * f * a1 * b1 + g * b1 * b1
        B = e * a1 * a2 + f * (a1 * b2 + a2 * b1) + g * b1 * b2
        C = e * a2 * a2 + 2 * f * a2 * b2 + g * b2 * b2
        return _ro(self._accumulate(np.stack([A, B, C], axis=-1)))

    @cached_property
    def _eigen(self):
        return self._eigen_values()

    def _eigen_values(self):
        """``(k1, k2, cos θ, sin θ)`` from the curvature tensor, ``θ = atan2(2B, A − C)/2`` the angle of
        ``d1`` from ``u`` (:attr:`_eigen` if cached, else not kept)."""
        if "_eigen" in self.__dict__:
            return self.__dict__["_eigen"]
        A, B, C = self.curvature_tensor.T
        H = 0.5 * (A + C)
        h = 0.5 * (A - C)
        r = np.hypot(h, B)
        c, s = _half_angle(h, B, r)
        return H + r, H - r, c, s

    @cached_property
    def principal(self) -> Principal:
        """:class:`Principal` ``(k1, k2, d1, d2)``: signed ``k1 ≥ k2`` and unit directions, ``d2 = n ×
        d1``."""
        if self._kernels:
            k1, k2, d1, d2 = _compiled().principal_frame(
                _arg(self.curvature_tensor), _arg(self.frames[0]), _arg(self.frames[1]), _arg(self.normals)
            )
            return Principal(_ro(k1), _ro(k2), _ro(d1), _ro(d2))
        k1, k2, c, s = self._eigen
        u, v = self.frames
        d1 = c[:, None] * u + s[:, None] * v
        d2 = _cross(self.normals, d1)
        return Principal(_ro(k1), _ro(k2), _ro(d1), _ro(d2))

    def _principal_values(self):
        """:attr:`principal` if cached, else computed and not kept (for :attr:`dominant` and
        :attr:`dominant_derivative`, which need it once: 32 bytes a vertex less)."""
        p = self.__dict__.get("principal")
        if p is not None:
            return p
        return type(self).principal.func(self)

    @cached_property
    def dominant(self) -> Dominant:
        """:class:`Dominant` ``(kappa1, kappa2, dir1, dir2)`` with ``|kappa1| ≥ |kappa2|``, ``dir2 = n ×
        dir1``."""
        k1, k2, d1, d2 = self._principal_values()
        swap = np.abs(k2) > np.abs(k1)
        kap1 = np.where(swap, k2, k1)
        kap2 = np.where(swap, k1, k2)
        e1 = np.where(swap[:, None], d2, d1)
        e2 = _cross(self.normals, e1)
        self.__dict__["_dominant_swap"] = _ro(swap)  # for dominant_derivative (1 byte a vertex)
        return Dominant(_ro(kap1), _ro(kap2), _ro(e1), _ro(e2))

    @cached_property
    def mean_curvature(self) -> np.ndarray:
        """(n,) ``H = (k1 + k2)/2`` (+1/R on a sphere with outward normals)."""
        A, _, C = self.curvature_tensor.T
        return _ro(0.5 * (A + C))

    @cached_property
    def gaussian_curvature(self) -> np.ndarray:
        """(n,) ``K = k1 k2`` from the tensor (not the angle defect)."""
        A, B, C = self.curvature_tensor.T
        return _ro(A * C - B * B)

    def tangent_coordinates(self, W: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Coordinates ``(x, y)`` of per-vertex vectors ``W`` (n, 3) in the vertex frames (projects onto the
        tangent plane)."""
        u, v = self.frames
        return _dot(W, u), _dot(W, v)

    def normal_curvature(self, W: ArrayLike) -> np.ndarray:
        """``II(w, w)`` per vertex for vectors ``W`` (n, 3); not normalised (scales with ``|w_t|²``)."""
        x, y = self.tangent_coordinates(np.asarray(W, dtype=float))
        return quadratic_form(self.curvature_tensor, x, y)

    # ----------------------------------------------------------------------------------------------------
    # curvature derivative
    @cached_property
    def face_derivative_tensors(self) -> np.ndarray:
        """(m, 4) per-face ``C = (a, b, c, d)`` in the face frame (docs/feature-lines.md §3.3).

        The vertex tensors are re-expressed in the face frame; for each edge the difference
        ``ΔII_j = II_{j−1} − II_{j+1} = (Δe, Δf, Δg)`` gives ``x a + y b = Δe``, ``x b + y c = Δf`` (counted
        twice, for the two off-diagonal entries) and ``x c + y d = Δg``; the tridiagonal 4×4 normal equations
        are solved per face.
        """
        m = self.mesh
        F = m.F
        U, W = self._vertex_frames_in_faces
        IIv = self.curvature_tensor[F]  # (m, 3, 3): A, B, C at each corner in its vertex frame
        A, B, C = IIv[..., 0], IIv[..., 1], IIv[..., 2]
        # face basis t, b expressed in the rotated vertex frame: t = (α1, α2), b = (β1, β2)
        a1, b1 = U[..., 0], U[..., 1]
        a2, b2 = W[..., 0], W[..., 1]
        ef = A * a1 * a1 + 2 * B * a1 * a2 + C * a2 * a2
        ff = A * a1 * b1 + B * (a1 * b2 + a2 * b1) + C * a2 * b2
        gf = A * b1 * b1 + 2 * B * b1 * b2 + C * b2 * b2
        _, _, x, y = self._face_frames
        idx_p = [(k + 2) % 3 for k in range(3)]
        idx_m = [(k + 1) % 3 for k in range(3)]
        de, df, dg = ef[:, idx_p] - ef[:, idx_m], ff[:, idx_p] - ff[:, idx_m], gf[:, idx_p] - gf[:, idx_m]
        sxx, sxy, syy = (x * x).sum(1), (x * y).sum(1), (y * y).sum(1)
        M = np.zeros((m.n_faces, 4, 4))
        M[:, 0, 0] = sxx
        M[:, 0, 1] = M[:, 1, 0] = sxy
        M[:, 1, 1] = 2 * sxx + syy
        M[:, 1, 2] = M[:, 2, 1] = 2 * sxy
        M[:, 2, 2] = sxx + 2 * syy
        M[:, 2, 3] = M[:, 3, 2] = sxy
        M[:, 3, 3] = syy
        r = np.stack(
            [
                (x * de).sum(1),
                (y * de + 2 * x * df).sum(1),
                (2 * y * df + x * dg).sum(1),
                (y * dg).sum(1),
            ],
            axis=1,
        )
        return _ro(_solve_batched(M, r))

    @cached_property
    def derivative_tensor(self) -> np.ndarray:
        """(n, 4) per-vertex ``C = (a, b, c, d)`` in the vertex frame :attr:`frames` (docs/feature-lines.md §3.3)."""
        if self._kernels:
            m = self.mesh
            C = _compiled().derivative_tensor(
                _arg(m.V),
                _arg(m.F),
                _arg(m.face_normals),
                _arg(self.normals),
                _arg(self.frames[0]),
                _arg(self.curvature_tensor),
                _arg(self.corner_weights),
                m.n_vertices,
            )
            return _ro(C)
        Cf = self.face_derivative_tensors[:, None, :]
        U, W = self._vertex_frames_in_faces
        return _ro(self._accumulate(change_cubic_basis(Cf, U, W)))

    @cached_property
    def derivative_principal(self) -> np.ndarray:
        """(n, 4) ``C`` in the signed principal frame ``(d1, d2)``: ``a = D_{d1} k1``, ``d = D_{d2} k2``."""
        return self._derivative_principal()

    def _derivative_principal(self):
        Cp = self.__dict__.get("derivative_principal")
        if Cp is not None:
            return Cp
        _, _, c, s = self._eigen_values()
        e0 = np.stack([c, s], axis=1)
        e1 = np.stack([-s, c], axis=1)
        return _ro(change_cubic_basis(self.derivative_tensor, e0, e1))

    @cached_property
    def dominant_derivative(self) -> np.ndarray:
        """(n,) ``D_{dir1} kappa1 = C(dir1, dir1, dir1)`` for the dominant curvature (sign follows
        ``dir1``)."""
        swap = self.__dict__.get("_dominant_swap")  # left by dominant
        if swap is None:
            k1, k2 = self._principal_values()[:2]
            swap = np.abs(k2) > np.abs(k1)
        Cp = self.__dict__.get("derivative_principal")
        if Cp is not None:
            # dir1 = d2 where swapped: C(d2, d2, d2) = d
            return _ro(np.where(swap, Cp[:, 3], Cp[:, 0]))
        # entries a and d of derivative_principal only, in chunks of vertices (the same numbers)
        C = self.derivative_tensor
        eig = self.__dict__.get("_eigen")
        out = np.empty(C.shape[0])
        for a in range(0, C.shape[0], _CHUNK):
            sl = slice(a, a + _CHUNK)
            if eig is not None:
                c, s = eig[2][sl], eig[3][sl]
            else:
                A, B, Cc = self.curvature_tensor[sl].T
                h = 0.5 * (A - Cc)  # as in _eigen_values
                c, s = _half_angle(h, B, np.hypot(h, B))
            e0 = np.stack([c, s], axis=1)
            e1 = np.stack([-s, c], axis=1)
            Cs = C[sl]
            out[sl] = np.where(swap[sl], _trilinear(Cs, e1, e1, e1), _trilinear(Cs, e0, e0, e0))
        return _ro(out)

    def transport_derivative_tensor(self, src: ArrayLike, dst: ArrayLike) -> np.ndarray:
        """Derivative tensors of vertices ``src`` re-expressed in the frames of vertices ``dst``.

        ``src`` and ``dst`` are paired arrays of vertex ids.

        Each source frame is rotated by the smallest rotation taking ``n_src`` to ``n_dst`` before the change
        of basis, as in the transfer of face tensors to vertices (docs/feature-lines.md §3.3).
        """
        src = np.asarray(src, dtype=np.int64)
        dst = np.asarray(dst, dtype=np.int64)
        u, v = self.frames
        N = self.normals
        us = rotate_between(u[src], N[src], N[dst])
        vs = rotate_between(v[src], N[src], N[dst])
        e0 = np.stack([_dot(u[dst], us), _dot(u[dst], vs)], axis=-1)
        e1 = np.stack([_dot(v[dst], us), _dot(v[dst], vs)], axis=-1)
        return change_cubic_basis(self.derivative_tensor[src], e0, e1)

    def curvature_change(self, W: ArrayLike) -> np.ndarray:
        """``C(w, w, w)`` per vertex for vectors ``W`` (n, 3) (projected to the tangent plane, not
        normalised)."""
        x, y = self.tangent_coordinates(np.asarray(W, dtype=float))
        return cubic_form(self.derivative_tensor, x, y)


def _corrected_normals(first):
    """One second-order correction of the normals of ``first`` (a DiffGeo), see :class:`DiffGeo` Notes."""
    m = first.mesh
    V, F = m.V, m.F
    II = first.curvature_tensor
    u, v = first.frames
    Nf = m.face_normals
    ang = m.corner_angles
    est = np.empty((m.n_faces, 3, 3))  # per corner
    for k in range(3):
        i = F[:, k]
        xj = V[F[:, (k + 1) % 3]] - V[i]
        xk = V[F[:, (k + 2) % 3]] - V[i]
        a1, b1 = _dot(xj, u[i]), _dot(xj, v[i])
        a2, b2 = _dot(xk, u[i]), _dot(xk, v[i])
        r1 = -0.5 * quadratic_form(II[i], a1, b1)
        r2 = -0.5 * quadratic_form(II[i], a2, b2)
        det = a1 * b2 - a2 * b1
        ok = np.abs(det) > 1e-12 * (a1 * a1 + b1 * b1 + a2 * a2 + b2 * b2) + _EPS
        sdet = np.where(ok, det, 1.0)
        gx = np.where(ok, (r1 * b2 - r2 * b1) / sdet, 0.0)
        gy = np.where(ok, (a1 * r2 - a2 * r1) / sdet, 0.0)
        est[:, k] = _normalize(Nf + gx[:, None] * u[i] + gy[:, None] * v[i]) * ang[:, k : k + 1]
    out = _normalize(_scatter_corners(F, est, m.n_vertices))
    # keep the first-pass normal where the correction is undefined (isolated or degenerate neighbourhoods)
    bad = ~np.isfinite(out).all(axis=1) | (np.linalg.norm(out, axis=1) < 0.5)
    out[bad] = first.normals[bad]
    return out


CurvatureField = DiffGeo  # the same class under the name used in the design notes


def _half_angle(h, B, r):
    """``(cos θ, sin θ)`` for ``θ = atan2(B, h) / 2 ∈ [−π/2, π/2]`` and ``r = hypot(h, B)`` (arrays), without
    trigonometric calls: ``cos 2θ = h / r`` gives the larger of ``cos θ = sqrt((1 + h/r)/2)`` (where ``h ≥ 0``)
    and ``|sin θ| = sqrt((1 − h/r)/2)`` (where ``h < 0``, with the sign of ``B``), and the other follows from
    ``sin 2θ = B / r`` as ``B / (2 r ·)``. ``(1, 0)`` where ``r = 0`` (umbilics: any direction), NaN where
    ``r`` is NaN. The compiled :func:`meshlines._kernels._half_angle` does the same operations.

    Examples
    --------
    >>> c, s = _half_angle(np.array([1.0, -1.0, 0.0]), np.array([1.0, 1.0, 0.0]), np.array([2**0.5, 2**0.5, 0.0]))
    >>> np.allclose(c, np.cos([np.pi / 8, 3 * np.pi / 8, 0.0])), np.allclose(s, np.sin([np.pi / 8, 3 * np.pi / 8, 0.0]))
    (True, True)
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        pos = h >= 0
        cp = np.sqrt(0.5 * (1.0 + h / r))
        sn = np.copysign(np.sqrt(0.5 * (1.0 - h / r)), B)
        c = np.where(pos, cp, B / (2.0 * r * sn))
        s = np.where(pos, B / (2.0 * r * cp), sn)
    umb = r == 0
    c = np.where(r > 0, c, np.where(umb, 1.0, np.nan))
    s = np.where(r > 0, s, np.where(umb, 0.0, np.nan))
    return c, s


def _scatter_corners(F, X, n):
    """Per-vertex sums ``out[i] = Σ X[f, k]`` over the corners ``(f, k)`` with ``F[f, k] = i``, for per-corner
    values ``X`` (m, 3, d) -> (n, d).

    Each component is one ``np.bincount`` over ``F.ravel()``: the corners are added in the order ``3 f + k``
    (face by face), the order in which the compiled kernels (:mod:`meshlines._kernels`) scatter them, so that
    both give the same numbers.
    """
    idx = F.ravel()
    out = np.empty((n, X.shape[2]))
    for j in range(X.shape[2]):
        out[:, j] = np.bincount(idx, weights=X[:, :, j].ravel(), minlength=n)
    return out


def _ro(a):
    a = np.asarray(a)
    a.flags.writeable = False
    return a


def _solve_batched(M, r):
    """Solve ``M x = r`` for stacks of small symmetric tridiagonal systems (the normal equations of the
    curvature fits), by Gaussian elimination without pivoting, vectorised over the stack.

    The systems are positive semi-definite; a (near-)zero pivot means a degenerate face, whose solution is set
    to zero.
    """
    k = M.shape[1]
    diag = np.array([M[:, j, j] for j in range(k)])
    off = np.array([M[:, j, j + 1] for j in range(k - 1)])
    rhs = r.T.copy()
    scale = np.abs(diag).max(axis=0) + _EPS
    ok = np.ones(M.shape[0], dtype=bool)
    piv = diag.copy()
    for j in range(1, k):
        good = np.abs(piv[j - 1]) > 1e-12 * scale
        ok &= good
        f = np.where(good, off[j - 1] / np.where(good, piv[j - 1], 1.0), 0.0)
        piv[j] = diag[j] - f * off[j - 1]
        rhs[j] = rhs[j] - f * rhs[j - 1]
    ok &= np.abs(piv[k - 1]) > 1e-12 * scale
    x = np.zeros_like(rhs)
    safe = np.where(ok, piv, 1.0)
    x[k - 1] = rhs[k - 1] / safe[k - 1]
    for j in range(k - 2, -1, -1):
        x[j] = (rhs[j] - off[j] * x[j + 1]) / safe[j]
    x[:, ~ok] = 0.0
    return x.T
