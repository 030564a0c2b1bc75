"""Line extraction on triangle meshes and the :class:`LineSet` type (``docs/feature-lines.md`` §2, §3.6).

Extraction (all vectorised over faces)
--------------------------------------
:func:`zero_crossings`
    The zero set of a per-vertex (or per-face-corner) scalar field, one straight segment per face, with
    crossing points found by linear interpolation on the edges. Zero counts as positive: an edge crosses iff
    ``(s_a < 0) != (s_b < 0)`` and the crossing lies at ``t = s_a / (s_a − s_b)``. An optional *gate* keeps
    only the parts of the segments where a second field satisfies a sign condition (``gate > 0``, or ``num/den
    > 0`` for a ``(num, den)`` pair); segments are split where the linearly interpolated gate changes sign.
:func:`zero_crossings_unsigned`
    The zero set of ``e_i = D_{d_i} q`` for a direction field ``d`` defined only up to sign (principal
    directions): the sign is resolved per edge by aligning the directions at its two endpoints, so an edge
    crosses iff ``e_a e_b (d_a·d_b) < 0``, at ``λ = |e_a| / (|e_a| + |e_b|)`` from ``a``. When the three
    directions of a face agree within 90° this is the same as aligning them to one corner of the face; a face
    where the alignment is not transitive can have three crossings, which are joined at the face centroid.
:func:`mesh_edge_lines`
    Whole mesh edges as segments (crease lines, mesh-edge contours).

Segments, polylines and filtering
---------------------------------
A :class:`LineSet` stores segments as pairs of surface points inside a face (barycentric coordinates, so edge
points, vertices and face points are all represented), the face id, a strength at both ends and a line-type
label. Segments whose end points are the same surface point (same vertex, same mesh edge, same face point)
and have the same type are chained into polylines; chains stop at junctions (points shared by more than two
segments). :meth:`LineSet.filter_integral` drops polylines whose line integral
``S = Σ |P_a − P_b| (σ_a + σ_b)/2`` is below a threshold (docs/feature-lines.md §3.6).

Scale-normalised thresholds
---------------------------
Thresholds with units are given as dimensionless numbers times a power of a length ``L`` returned by
:func:`length_scale`: ``"bbox"`` (the bounding-box diagonal, default of the methods), ``"edge"`` (the mean
edge length), ``"feature_size"`` (rtsc's ``min(0.01 / P10(|κ|), 0.05 · r)``, with ``P10`` the 10th percentile
of ``|k1|, |k2|`` over *all* vertices, deterministic, and ``r`` half the bounding-box diagonal), ``"rtsc"``
(:func:`rtsc_feature_size`: the same formula with rtsc 1.6's own sampling of 500 vertices and the radius of the
smallest enclosing sphere, for comparisons with rtsc), or a positive number. A curvature threshold ``t``
means ``t / L``, a threshold on curvature derivatives ``t / L²``.
Line integrals of a curvature are dimensionless and need no normalisation.

Examples
--------
>>> import numpy as np
>>> import meshlines.datasets_gen as dg
>>> from meshlines import Mesh
>>> from meshlines.lines import zero_crossings
>>> s = dg.sphere(1.0, subdivisions=3)
>>> m = Mesh(s.V, s.F)
>>> ls = zero_crossings(m, m.V[:, 2], label="equator")  # the zero set of z
>>> len(ls.polylines()), ls.polylines()[0].closed
(1, True)
>>> bool(np.allclose(ls.positions[..., 2], 0.0))
True
"""

from __future__ import annotations

import json
import numbers
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ._validation import check_choice
from .mesh import Mesh
from .surface_curve import SurfacePoint

__all__ = [
    "LineSet",
    "Polyline",
    "Segment",
    "LineSetError",
    "zero_crossings",
    "zero_crossings_unsigned",
    "hermite_crossings",
    "mesh_edge_lines",
    "length_scale",
    "rtsc_feature_size",
    "bounding_sphere",
    "near_boundary",
    "SCALES",
]

SCALES = ("bbox", "edge", "feature_size", "rtsc")
_FORMAT = "meshlines.lineset/1"
_JSON_CHUNK = 65536  # segments per chunk of the streamed JSON writer (LineSet.to_json with a path)


def _dense_row_ranks(R):
    """Dense ranks of the rows of ``R`` (n ≥ 1, c) in lexicographic order, as ``np.unique(R, axis=0,
    return_inverse=True)`` would give them, by one lexsort (unique over rows sorts them as records, several
    times slower on large sets)."""
    order = np.lexsort(R.T[::-1])
    S = R[order]
    new = np.empty(len(S), dtype=bool)
    new[0] = True
    np.any(S[1:] != S[:-1], axis=1, out=new[1:])
    rank = np.empty(len(S), dtype=np.int64)
    rank[order] = np.cumsum(new) - 1
    return rank


class LineSetError(ValueError):
    """A line set that is malformed or does not belong to the given mesh."""


@dataclass(frozen=True)
class Segment:
    """One segment of a :class:`LineSet` as surface points: ``p`` and ``q`` lie in the closed face
    ``face``."""

    p: SurfacePoint
    q: SurfacePoint
    face: int
    strength: tuple
    label: str


@dataclass(frozen=True, eq=False)
class Polyline:
    """A chain of segments of one line type.

    Attributes
    ----------
    segments : (s,) ndarray of int
        Segment ids in walking order.
    positions : (p, 3) ndarray of float
        Points along the chain; a closed chain does not repeat its first point. Where two chained segments
        meet at different points of the same mesh edge (fields given per face corner), both points are kept.
    strength : (p,) ndarray of float
        Strength at each point.
    points : tuple of SurfacePoint
        The surface points of ``positions``.
    closed : bool
        Whether the chain is a loop.
    label : str
        Line type.
    """

    segments: np.ndarray
    positions: np.ndarray
    strength: np.ndarray
    points: tuple
    closed: bool
    label: str

    @property
    def length(self) -> float:
        P = np.vstack([self.positions, self.positions[:1]]) if self.closed else self.positions
        return float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())

    @property
    def integral(self) -> float:
        """``∫ σ ds`` by the trapezoidal rule along the chain."""
        P, s = self.positions, self.strength
        if self.closed:
            P, s = np.vstack([P, P[:1]]), np.concatenate([s, s[:1]])
        return float((np.linalg.norm(np.diff(P, axis=0), axis=1) * 0.5 * (s[1:] + s[:-1])).sum())


# ------------------------------------------------------------------------------------------------------------
# scale


def length_scale(mesh: Mesh, scale: Any = "bbox") -> float:
    """The length ``L`` that makes a method's thresholds scale-invariant (see the module docstring).

    Parameters
    ----------
    mesh : Mesh
    scale : {'bbox', 'edge', 'feature_size', 'rtsc'} or float, optional
        ``"bbox"``: bounding-box diagonal; ``"edge"``: mean edge length; ``"feature_size"``: rtsc's feature
        size (deterministic variant over all vertices, see the module docstring); ``"rtsc"``: rtsc 1.6's
        feature size with its own sampling (:func:`rtsc_feature_size`); a positive number is returned
        unchanged.

    Returns
    -------
    float

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [3, 0, 0], [0, 4, 0]], [[0, 1, 2]])
    >>> length_scale(m), length_scale(m, "edge"), length_scale(m, 2.5)
    (5.0, 4.0, 2.5)
    """
    if isinstance(scale, numbers.Real) and not isinstance(scale, bool):
        L = float(scale)
        if not (np.isfinite(L) and L > 0):
            raise ValueError(f"scale: a numeric length scale must be finite and > 0, got {scale!r}")
        return L
    if not isinstance(scale, str):
        raise TypeError(f"scale: expected one of {SCALES} or a positive number, got {type(scale).__name__}")
    check_choice(scale, SCALES, name="scale")
    bb = mesh.bounding_box
    diag = float(np.linalg.norm(bb[1] - bb[0]))
    if scale == "bbox":
        return diag
    if scale == "edge":
        return float(mesh.mean_edge_length)
    if scale == "rtsc":
        return rtsc_feature_size(mesh)
    from .diffgeo import DiffGeo

    p10 = mesh._cache.get("curvature_p10")  # per mesh: every view-dependent call asks for it
    if p10 is None:
        k1, k2, _, _ = DiffGeo.of(mesh).principal
        ref = mesh.is_referenced
        k = np.abs(np.concatenate([k1[ref], k2[ref]]))
        p10 = mesh._cache["curvature_p10"] = float(np.percentile(k, 10)) if k.size else 0.0
    fs = 0.05 * 0.5 * diag
    if p10 > 0:
        fs = min(0.01 / p10, fs)
    return fs


def bounding_sphere(points: Any) -> tuple[np.ndarray, float]:
    """The smallest sphere enclosing ``points``: ``(centre (3,), radius)``.

    Welzl's randomised algorithm (move-to-front, a fixed seed, so the result is deterministic) on the vertices
    of the convex hull; rtsc scales its feature size by this radius (trimesh2's ``need_bsphere`` computes
    the same minimal sphere).

    Examples
    --------
    >>> import numpy as np
    >>> c, r = bounding_sphere(np.array([[0, 0, 0], [2, 0, 0], [1, 0.5, 0], [1, 0, 0.2]], float))
    >>> np.round(c, 9).tolist(), round(r, 9)
    ([1.0, 0.0, 0.0], 1.0)
    """
    P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if P.shape[0] == 0:
        raise ValueError("points: at least one point is needed")
    P = np.unique(P, axis=0)
    if P.shape[0] > 4:
        try:
            from scipy.spatial import ConvexHull

            P = P[np.unique(ConvexHull(P).simplices)]
        except Exception:  # coplanar or degenerate point sets: all points
            pass
    P = P[np.random.default_rng(20040000).permutation(P.shape[0])]

    def ball(R):
        if not R:
            return np.zeros(3), -1.0
        A = np.asarray(R)
        if len(R) == 1:
            return A[0], 0.0
        # the circumcentre of the support points, in their affine hull
        Q = A[1:] - A[0]
        M = Q @ Q.T
        rhs = 0.5 * np.einsum("ij,ij->i", Q, Q)
        try:
            lam = np.linalg.solve(M, rhs)
        except np.linalg.LinAlgError:
            lam = np.linalg.lstsq(M, rhs, rcond=None)[0]
        c = A[0] + lam @ Q
        return c, float(np.linalg.norm(A[0] - c))

    def welzl(n, R):
        c, r = ball(R)
        if len(R) == 4:
            return c, r
        for i in range(n):
            p = P[i]
            if r < 0 or np.linalg.norm(p - c) > r * (1 + 1e-12) + 1e-300:
                c, r = welzl(i, R + [p])
        return c, r

    # iterative outer loop (the recursion depth is at most 4 below it)
    c, r = P[0], 0.0
    for i in range(1, P.shape[0]):
        if np.linalg.norm(P[i] - c) > r * (1 + 1e-12):
            c, r = welzl(i, [P[i]])
    return np.asarray(c, dtype=np.float64), float(r)


def rtsc_feature_size(mesh: Mesh) -> float:
    """rtsc 1.6's feature size of ``mesh`` (``rtsc.cc: compute_feature_size``), reproduced rule by rule.

    * 500 sample vertices (all ``n`` if fewer), drawn with rtsc's generator: the 32-bit linear congruential
      sequence ``r ← 1664525 r + 1013904223 (mod 2³²)`` from ``r = 0``, vertex ``r mod n``; both ``|k1|``
      and ``|k2|`` of each sample go into one list;
    * the element of rank ``⌊0.1 · len⌋`` of that list (a 10th percentile without interpolation);
    * ``min(0.01 / that, 0.05 · r)`` with ``r`` the radius of the smallest enclosing sphere
      (:func:`bounding_sphere` of the referenced vertices).

    Curvatures are this package's (:class:`~meshlines.diffgeo.DiffGeo`), which agree with trimesh2's once
    normals and areas are aligned. Cached per mesh. rtsc is GPL: the rules are paraphrased, not copied.

    Returns
    -------
    float

    Examples
    --------
    >>> from meshlines.testing import icosphere
    >>> round(rtsc_feature_size(icosphere(3)), 2)  # |κ| = 1 on the unit sphere: min(0.01, 0.05 · 1)
    0.01
    """
    fs = mesh._cache.get("rtsc_feature_size")
    if fs is not None:
        return fs
    from .diffgeo import DiffGeo

    k1, k2, _, _ = DiffGeo.of(mesh).principal
    n = mesh.n_vertices
    ns = min(n, 500)
    idx = np.empty(ns, dtype=np.int64)
    r = 0
    for i in range(ns):
        r = (1664525 * r + 1013904223) & 0xFFFFFFFF
        idx[i] = r % n
    samples = np.abs(np.stack([k1[idx], k2[idx]], axis=1).reshape(-1))
    which = int(0.1 * samples.size)
    p10 = float(np.partition(samples, which)[which])
    _, rad = bounding_sphere(mesh.V[mesh.is_referenced])
    fs = 0.05 * rad
    if p10 > 0:
        fs = min(0.01 / p10, fs)
    mesh._cache["rtsc_feature_size"] = fs
    return fs


def near_boundary(mesh: Mesh, rings: int) -> np.ndarray:
    """(n,) bool: vertices within ``rings`` edge hops of a boundary vertex (``rings=0``: boundary vertices).

    Third-order quantities (curvature derivatives) are unreliable there: boundary vertices have one-sided
    neighbourhoods, and their curvature enters the derivative at the next ring. ``rings < 0`` marks nothing.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> g = dg.polynomial_graph([0, 0, 0, 0, 0, 0, 0], n=7)
    >>> [int(near_boundary(Mesh(g.V, g.F), k).sum()) for k in (-1, 0, 1, 2)]  # 49 vertices: 24 on the rim
    [0, 24, 40, 48]
    """
    k = int(rings)
    mask = np.array(mesh.is_boundary_vertex, dtype=bool)
    if k < 0:
        return np.zeros_like(mask)
    # one hop per ring along the edges of non-zero length, the non-zero entries of mesh.vertex_adjacency
    # (A @ mask > 0), in chunks of edges, without building that sparse matrix
    E, V = mesh.edges, mesh.V
    for _ in range(k):
        if mask.all() or not mask.any():
            break
        grown = mask.copy()
        for s in range(0, E.shape[0], 1 << 20):
            a, b = E[s : s + (1 << 20), 0], E[s : s + (1 << 20), 1]
            d = V[b] - V[a]
            hop = (d * d > 0).any(axis=1)  # |d| > 0 exactly as np.linalg.norm decides it
            grown[b[hop & mask[a]]] = True
            grown[a[hop & mask[b]]] = True
        mask = grown
    return mask


# ------------------------------------------------------------------------------------------------------------
# LineSet


def _as_float_array(x, shape, name):
    a = np.asarray(x, dtype=np.float64)
    if a.shape != shape:
        raise LineSetError(f"{name}: expected shape {shape}, got {a.shape}")
    return a


class LineSet:
    """Feature-line segments on a triangle mesh.

    Build one with :meth:`from_mesh` (or the extraction functions of this module); the constructor takes the
    raw arrays, which :meth:`from_json` also uses.

    Parameters
    ----------
    faces : (k,) array_like of int
        Face of each segment; both end points lie in the closed triangle.
    verts : (k, 3) array_like of int
        The vertex ids of that face (``F[faces]``), so the set is usable without its mesh.
    bary : (k, 2, 3) array_like of float
        Barycentric coordinates of the two end points with respect to ``verts``. One non-zero entry is a
        vertex, two an edge point, three a point inside the face.
    positions : (k, 2, 3) array_like of float
        3D positions of the end points.
    strength : (k, 2) array_like of float
        Strength of the line at both end points (method specific, see each method).
    types : (k,) array_like of int
        Index of each segment's label in ``type_names``.
    type_names : sequence of str
        Line-type labels, e.g. ``("ridge", "valley")``.
    n_vertices, n_faces : int
        Size of the mesh the set was extracted on (checked when reading it back onto a mesh).
    meta : dict, optional
        JSON-serialisable provenance (method name, parameters).

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], [[0, 1, 3], [0, 3, 2]])
    >>> ls = zero_crossings(m, m.V[:, 0] - 0.5, label="x=1/2")
    >>> len(ls), ls.n_polylines, ls.labels.tolist()
    (2, 1, ['x=1/2', 'x=1/2'])
    >>> seg = ls.segment(0)
    >>> seg.p, seg.face
    (SurfacePoint(kind='edge', verts=(0, 1), weights=(0.5, 0.5), face=-1), 0)
    """

    def __init__(
        self,
        *,
        faces: Any,
        verts: Any,
        bary: Any,
        positions: Any,
        strength: Any,
        types: Any,
        type_names: Sequence[str],
        n_vertices: int,
        n_faces: int,
        meta: dict[str, Any] | None = None,
    ) -> None:
        faces = np.asarray(faces, dtype=np.int64).reshape(-1)
        k = faces.size
        verts = np.asarray(verts, dtype=np.int64).reshape(k, 3)
        bary = _as_float_array(bary, (k, 2, 3), "bary")
        positions = _as_float_array(positions, (k, 2, 3), "positions")
        strength = _as_float_array(strength, (k, 2), "strength")
        types = np.asarray(types, dtype=np.int64).reshape(-1)
        if types.size != k:
            raise LineSetError(f"types: expected {k} entries, got {types.size}")
        type_names = tuple(str(t) for t in type_names)
        if not type_names:
            raise LineSetError("type_names: at least one line type is needed")
        if k and (types.min() < 0 or types.max() >= len(type_names)):
            raise LineSetError(
                f"types: indices must lie in [0, {len(type_names)}), got [{types.min()}, {types.max()}]"
            )
        K = _compiled() if k else None
        if K is not None:  # the same checks in one compiled pass
            finite, bmin, dev = K.segment_checks(
                _kernel_arg(bary), _kernel_arg(positions), _kernel_arg(strength)
            )
        if K is None or not finite:
            for name, arr in (("bary", bary), ("positions", positions), ("strength", strength)):
                if not np.all(np.isfinite(arr)):
                    raise LineSetError(f"{name}: contains NaN or inf")
        if K is None:
            bad_bary = k and (bary.min() < 0 or np.abs(bary.sum(axis=2) - 1.0).max() > 1e-9)
        else:
            bad_bary = bmin < 0 or dev > 1e-9
        if bad_bary:
            raise LineSetError("bary: barycentric coordinates must be non-negative and sum to 1")
        self.faces = _ro(faces)
        self.verts = _ro(verts)
        self.bary = _ro(bary)
        self.positions = _ro(positions)
        self.strength = _ro(strength)
        self.types = _ro(types)
        self.type_names = type_names
        self.n_vertices = int(n_vertices)
        self.n_faces = int(n_faces)
        self.meta = dict(meta or {})
        self._chains = None
        self._ids_only = None

    # ----------------------------------------------------------------------------------------------------
    @classmethod
    def from_mesh(
        cls,
        mesh: Mesh,
        faces: Any,
        bary: Any,
        *,
        strength: Any = None,
        types: Any = None,
        type_names: Sequence[str] = ("line",),
        meta: dict[str, Any] | None = None,
    ) -> LineSet:
        """Build a set on ``mesh`` from face ids (k,) and barycentric end points (k, 2, 3).

        Positions are computed from the mesh.
        ``strength`` defaults to 1 and ``types`` to 0 (the first of ``type_names``).
        """
        faces = np.asarray(faces, dtype=np.int64).reshape(-1)
        k = faces.size
        if k and (faces.min() < 0 or faces.max() >= mesh.n_faces):
            raise LineSetError(f"faces: ids must lie in [0, {mesh.n_faces})")
        bary = np.asarray(bary, dtype=np.float64).reshape(k, 2, 3)
        verts = mesh.F[faces]
        K = _compiled()
        if not k:
            positions = np.zeros((0, 2, 3))
        elif (
            K is not None
        ):  # the same sums as the einsum, (b0 p0 + b1 p1) + b2 p2, without the (k, 3, 3) gather
            positions = K.segment_positions(_kernel_arg(mesh.V), _kernel_arg(verts), _kernel_arg(bary))
        else:
            positions = np.einsum("kpc,kcj->kpj", bary, mesh.V[verts])
        strength = np.ones((k, 2)) if strength is None else np.broadcast_to(strength, (k, 2))
        types = np.zeros(k, dtype=np.int64) if types is None else np.broadcast_to(types, (k,))
        return cls(
            faces=faces,
            verts=verts,
            bary=bary,
            positions=positions,
            strength=strength,
            types=types,
            type_names=type_names,
            n_vertices=mesh.n_vertices,
            n_faces=mesh.n_faces,
            meta=meta,
        )

    @classmethod
    def empty(
        cls, mesh: Mesh, type_names: Sequence[str] = ("line",), meta: dict[str, Any] | None = None
    ) -> LineSet:
        """A set without segments on ``mesh``."""
        return cls.from_mesh(
            mesh, np.zeros(0, dtype=np.int64), np.zeros((0, 2, 3)), type_names=type_names, meta=meta
        )

    @classmethod
    def concatenate(cls, sets: Sequence[LineSet], meta: dict[str, Any] | None = None) -> LineSet:
        """Join sets extracted on the same mesh; type labels are merged by name (first appearance order)."""
        sets = list(sets)
        if not sets:
            raise LineSetError("sets: need at least one LineSet to concatenate")
        nv, nf = sets[0].n_vertices, sets[0].n_faces
        names = []
        for s in sets:
            if (s.n_vertices, s.n_faces) != (nv, nf):
                raise LineSetError("sets: line sets belong to different meshes")
            for t in s.type_names:
                if t not in names:
                    names.append(t)
        remap = [np.array([names.index(t) for t in s.type_names], dtype=np.int64) for s in sets]
        return cls(
            faces=np.concatenate([s.faces for s in sets]),
            verts=np.concatenate([s.verts for s in sets]),
            bary=np.concatenate([s.bary for s in sets]),
            positions=np.concatenate([s.positions for s in sets]),
            strength=np.concatenate([s.strength for s in sets]),
            types=np.concatenate([r[s.types] for r, s in zip(remap, sets, strict=True)]),
            type_names=names,
            n_vertices=nv,
            n_faces=nf,
            meta=meta if meta is not None else sets[0].meta,
        )

    def __len__(self):
        return int(self.faces.size)

    @property
    def n_segments(self) -> int:
        return len(self)

    def __repr__(self):
        counts = {t: int(np.sum(self.types == i)) for i, t in enumerate(self.type_names)}
        return f"LineSet(n_segments={len(self)}, n_polylines={self.n_polylines}, types={counts})"

    @property
    def labels(self) -> np.ndarray:
        """(k,) array of the segments' type labels."""
        return np.asarray(self.type_names, dtype=object)[self.types]

    @property
    def segment_lengths(self) -> np.ndarray:
        return np.linalg.norm(self.positions[:, 1] - self.positions[:, 0], axis=1)

    @property
    def total_length(self) -> float:
        return float(self.segment_lengths.sum())

    @classmethod
    def _checked(cls, faces, verts, bary, positions, strength, types, type_names, n_vertices, n_faces, meta):
        """A set from arrays that already passed the constructor's checks (rows of a valid set, or the
        compiled extraction's output): the same object as the constructor builds, without re-checking."""
        ls = cls.__new__(cls)
        ls.faces = _ro(faces)
        ls.verts = _ro(verts)
        ls.bary = _ro(bary)
        ls.positions = _ro(positions)
        ls.strength = _ro(strength)
        ls.types = _ro(types)
        ls.type_names = tuple(type_names)
        ls.n_vertices = int(n_vertices)
        ls.n_faces = int(n_faces)
        ls.meta = dict(meta or {})
        ls._chains = None
        ls._ids_only = None
        return ls

    def subset(self, keep: Any) -> LineSet:
        """A new set with the segments selected by a boolean mask or index array (same type labels)."""
        keep = np.asarray(keep)
        if keep.dtype == bool:
            if keep.shape != self.faces.shape:
                raise ValueError(f"keep: a boolean mask must have shape ({len(self)},), got {keep.shape}")
            idx = np.flatnonzero(keep)
        else:
            idx = keep.astype(np.int64).reshape(-1)
            if idx.size and (idx.min() < -len(self) or idx.max() >= len(self)):
                raise IndexError(f"keep: segment ids must lie in [-{len(self)}, {len(self)})")
        # rows of a valid set are valid: no need to check them again
        return LineSet._checked(
            self.faces[idx],
            self.verts[idx],
            self.bary[idx],
            self.positions[idx],
            self.strength[idx],
            self.types[idx],
            self.type_names,
            self.n_vertices,
            self.n_faces,
            self.meta,
        )

    def select(self, label: str | Sequence[str]) -> LineSet:
        """The segments of one line type (by label)."""
        if label not in self.type_names:
            raise ValueError(f"label: unknown line type {label!r}; this set has {list(self.type_names)}")
        return self.subset(self.types == self.type_names.index(label))

    # ----------------------------------------------------------------------------------------------------
    # surface points
    def _point(self, i, end):
        w = self.bary[i, end]
        nz = np.flatnonzero(w > 0)
        vs = self.verts[i]
        if nz.size == 1:
            return SurfacePoint.vertex(vs[nz[0]])
        if nz.size == 2:
            a, b = nz
            return SurfacePoint.edge(vs[a], vs[b], float(w[b]) / float(w[a] + w[b]))
        return SurfacePoint.face_point(self.faces[i], vs, w / w.sum())

    def segment(self, i: int) -> Segment:
        """Segment ``i`` as a :class:`Segment` of surface points."""
        i = int(i)
        if not -len(self) <= i < len(self):
            raise IndexError(f"i: segment {i} out of range for {len(self)} segments")
        i %= len(self)
        return Segment(
            self._point(i, 0),
            self._point(i, 1),
            int(self.faces[i]),
            (float(self.strength[i, 0]), float(self.strength[i, 1])),
            self.type_names[self.types[i]],
        )

    def surface_points(self) -> list[tuple[SurfacePoint, SurfacePoint]]:
        """All segments as ``(SurfacePoint, SurfacePoint)`` pairs (a Python loop; for export and checks)."""
        return [(self._point(i, 0), self._point(i, 1)) for i in range(len(self))]

    def validate(self, mesh: Mesh, *, atol: float = 1e-9) -> None:
        """Raise :class:`LineSetError` unless every end point is a valid surface point of ``mesh``.

        Checks sizes, ``verts == F[faces]``, barycentrics, and that stored positions match the mesh (relative
        tolerance ``atol`` times the bounding-box diagonal).
        """
        if (mesh.n_vertices, mesh.n_faces) != (self.n_vertices, self.n_faces):
            raise LineSetError(
                f"mesh: line set was extracted on a mesh with {self.n_vertices} vertices and {self.n_faces} "
                f"faces, got {mesh.n_vertices} and {mesh.n_faces}"
            )
        if not len(self):
            return
        if self.faces.min() < 0 or self.faces.max() >= mesh.n_faces:
            raise LineSetError("faces: ids out of range")
        bad = np.flatnonzero((mesh.F[self.faces] != self.verts).any(axis=1))
        if bad.size:
            raise LineSetError(f"verts: segments {bad[:10].tolist()} do not match their faces")
        P = np.einsum("kpc,kcj->kpj", self.bary, mesh.V[self.verts])
        diag = float(np.linalg.norm(np.ptp(mesh.V, axis=0))) or 1.0
        err = np.abs(P - self.positions).max()
        if err > atol * diag:
            raise LineSetError(f"positions: differ from the mesh by up to {err:.3g}")

    # ----------------------------------------------------------------------------------------------------
    # chaining
    def node_keys(self) -> np.ndarray:
        """(k, 2) int64 identity of each end point, combined with the line type.

        Vertices are identified by their id and points on a mesh edge by the edge, even if their positions
        differ slightly (fields given per face corner), so chains cross such edges. Points inside a face are
        identified by the face and their barycentric coordinates: the centroid where three segments meet is
        one point, two different gate cut points in one face are two. Keys are dense ids, comparable within
        one set only.
        """
        k = len(self)
        if not k:
            return np.zeros((0, 2), dtype=np.int64)
        K = _compiled()
        nt = max(len(self.type_names), 1)
        if K is not None and 2 * float(self.n_vertices) ** 2 * nt < 2.0**62:
            return self._node_keys_compiled(K, nt)
        nz = self.bary > 0  # (k, 2, 3)
        cnt = nz.sum(axis=2)
        vs = np.broadcast_to(self.verts[:, None, :], nz.shape)
        big = np.iinfo(np.int64).max
        lo = np.where(nz, vs, big).min(axis=2)
        hi = np.where(nz, vs, -1).max(axis=2)
        inner = cnt == 3
        rows = np.zeros((k, 2, 6))
        rows[..., 0] = np.where(inner, 2, cnt - 1)  # 0 vertex, 1 edge, 2 face point
        rows[..., 1] = np.where(inner, self.faces[:, None], lo)
        rows[..., 2] = np.where(cnt == 2, hi, 0)
        rows[..., 3] = np.where(inner, self.bary[..., 0], 0.0)
        rows[..., 4] = np.where(inner, self.bary[..., 1], 0.0)
        rows[..., 5] = self.types[:, None]
        return _dense_row_ranks(rows.reshape(-1, 6)).reshape(k, 2)

    def _node_keys_compiled(self, K, nt):
        """:meth:`node_keys` from one integer code per vertex or edge end point (compiled), ranked by one
        sort; the rows of points inside faces follow them, ranked by a lexsort as in the numpy code."""
        k = len(self)
        codes = K.node_codes(_kernel_arg(self.verts), _kernel_arg(self.bary), _kernel_arg(self.types),
                             self.n_vertices, nt).reshape(-1)  # fmt: skip
        inner = codes < 0
        out = np.empty(2 * k, dtype=np.int64)
        if not inner.any():
            _, inv = np.unique(codes, return_inverse=True)
            return inv.reshape(k, 2)
        outer = ~inner
        u, inv = np.unique(codes[outer], return_inverse=True)
        out[outer] = inv
        s_idx, e_idx = np.divmod(np.flatnonzero(inner), 2)
        R = np.stack(
            [self.faces[s_idx], self.bary[s_idx, e_idx, 0], self.bary[s_idx, e_idx, 1], self.types[s_idx]],
            axis=1,
        ).astype(np.float64)
        out[inner] = u.size + _dense_row_ranks(R)
        return out.reshape(k, 2)

    def _chain(self):
        if self._chains is not None:
            return self._chains
        k = len(self)
        if not k:
            self._chains = (np.zeros(0, dtype=np.int64), 0, np.zeros((0, 2), dtype=np.int64))
            return self._chains
        K = _compiled()
        if K is not None:
            # node_keys are dense ranks (np.unique of them is the identity), the components are numbered by
            # their first segment: the numpy route below, without the sparse matrix
            nodes, n_nodes = _split_junctions(self.node_keys(), None)
            ids, count = K.chain_ids(nodes, n_nodes)
            self._chains = (ids, int(count), nodes)
            return self._chains
        keys = self.node_keys()
        uniq, inv = np.unique(keys.ravel(), return_inverse=True)
        nodes, n_nodes = _split_junctions(inv.reshape(k, 2), uniq.size)
        A = coo_matrix((np.ones(k), (nodes[:, 0], nodes[:, 1])), shape=(n_nodes, n_nodes))
        _, lab = connected_components(A, directed=False)
        seg_lab = lab[nodes[:, 0]]
        # renumber in order of first appearance (deterministic)
        _, first, inv = np.unique(seg_lab, return_index=True, return_inverse=True)
        rank = np.empty(first.size, dtype=np.int64)
        rank[np.argsort(first)] = np.arange(first.size)
        ids = rank[inv.reshape(-1)]
        self._chains = (ids, int(first.size), nodes)
        return self._chains

    def _ids(self):
        """``(ids, count)`` of :meth:`_chain` without its node numbering, by one compiled pass over a hash
        table of the end points' identities (the same ids; the filters need only these, :meth:`polylines`
        the numbered nodes)."""
        if self._chains is not None:
            return self._chains[0], self._chains[1]
        if self._ids_only is not None:
            return self._ids_only
        K = _compiled() if len(self) else None
        nt = max(len(self.type_names), 1)
        if K is not None and 2 * float(self.n_vertices) ** 2 * nt < 2.0**62:
            bary = _kernel_arg(self.bary)
            keys = K.end_keys(_kernel_arg(self.verts), bary, bary.view(np.int64), _kernel_arg(self.faces),
                              _kernel_arg(self.types), self.n_vertices, nt)  # fmt: skip
            ids, count = K.chain_ids_from_keys(keys)
            self._ids_only = (ids, int(count))
            return self._ids_only
        ids, count, _ = self._chain()
        return ids, count

    @property
    def polyline_ids(self) -> np.ndarray:
        """(k,) index of the polyline each segment belongs to (0 .. n_polylines − 1)."""
        return self._ids()[0]

    @property
    def n_polylines(self) -> int:
        return self._ids()[1]

    def line_integrals(self) -> np.ndarray:
        """(n_polylines,) ``S = Σ |P_a − P_b| (σ_a + σ_b)/2`` per polyline (docs/feature-lines.md §3.6)."""
        ids, n = self._ids()
        w = self.segment_lengths * 0.5 * self.strength.sum(axis=1)
        return np.bincount(ids, weights=w, minlength=n)

    def filter_integral(self, threshold: float) -> LineSet:
        """Keep the polylines with ``∫ σ ds ≥ threshold`` (whole lines are kept or dropped)."""
        t = float(threshold)
        if not np.isfinite(t):
            raise ValueError(f"threshold: must be finite, got {threshold!r}")
        if not len(self):
            return self
        ids, n = self._ids()
        K = _compiled()
        if K is not None:
            keep = K.integral_keep(ids, n, _kernel_arg(self.positions), _kernel_arg(self.strength), t)
        else:
            keep = self.line_integrals()[ids] >= t
        return self.subset(keep)

    def filter_strength(self, threshold: float) -> LineSet:
        """Drop segments whose strength is below ``threshold`` at both end points (docs/feature-lines.md §4.3, rtsc)."""
        return self.subset(self.strength.max(axis=1) >= float(threshold))

    def polylines(self) -> list[Polyline]:
        """The chained polylines as a list of :class:`Polyline`, in order of their first segment."""
        ids, n, nodes = self._chain()
        out: list[Polyline] = []
        if not n:
            return out
        order = np.argsort(ids, kind="stable")
        bounds = np.searchsorted(ids[order], np.arange(n + 1))
        for p in range(n):
            segs = order[bounds[p] : bounds[p + 1]]
            out.append(self._walk(segs, nodes))
        return out

    def _walk(self, segs, nodes):
        # after junction splitting the nodes of a chain have degree <= 2: walk from an end (anywhere on a
        # loop)
        inc = {}
        for s in segs.tolist():
            for e in (0, 1):
                inc.setdefault(int(nodes[s, e]), []).append((s, e))
        ends = [nd for nd, lst in inc.items() if len(lst) == 1]
        closed = not ends
        start_node = min(ends) if ends else int(nodes[segs[0], 0])
        s, e = inc[start_node][0]
        walk, used = [], set()
        node = start_node
        while True:
            walk.append((s, e))
            used.add(s)
            node = int(nodes[s, 1 - e])
            nxt = [(t, f) for t, f in inc[node] if t not in used]
            if not nxt:
                break
            s, e = nxt[0]
        pts, strength, sps = [], [], []
        for s, e in walk:
            for end in (e, 1 - e):
                P = self.positions[s, end]
                if pts and end == e and np.array_equal(P, pts[-1]):
                    continue
                pts.append(P)
                strength.append(self.strength[s, end])
                sps.append(self._point(s, end))
        if closed and len(pts) > 1 and np.array_equal(pts[-1], pts[0]):
            pts, strength, sps = pts[:-1], strength[:-1], sps[:-1]
        label = self.type_names[self.types[walk[0][0]]]
        return Polyline(
            np.array([w[0] for w in walk], dtype=np.int64),
            np.array(pts),
            np.array(strength),
            tuple(sps),
            closed,
            label,
        )

    # ----------------------------------------------------------------------------------------------------
    # export / import
    def to_dict(self) -> dict[str, Any]:
        return {
            **self._dict_header(),
            "faces": self.faces.tolist(),
            "verts": self.verts.tolist(),
            "bary": self.bary.tolist(),
            "positions": self.positions.tolist(),
            "strength": self.strength.tolist(),
            "types": self.types.tolist(),
        }

    def to_json(self, path: str | os.PathLike[str] | None = None) -> str | None:
        """Serialise as JSON (exact: floats are written with ``repr``).

        Without ``path``, returns the JSON text. With ``path``, streams the same text to that file in chunks
        of segments and returns None: the memory needed does not grow with the number of segments (the text
        of a whole set, built as Python lists first, took about 2.7 kB per segment).
        """
        from ._json import dumps

        if path is None:
            return dumps(self.to_dict())
        arrays = ("faces", "verts", "bary", "positions", "strength", "types")
        head = self._dict_header()
        with open(path, "w", encoding="utf-8") as fh:
            # byte for byte the text of dumps(self.to_dict()): the header fields, then each array as the
            # comma-joined texts of chunks of rows
            fh.write(dumps(head)[:-1])
            for name in arrays:
                a = getattr(self, name)
                fh.write(f', "{name}": [')
                for k in range(0, len(a), _JSON_CHUNK):
                    if k:
                        fh.write(", ")
                    fh.write(dumps(a[k : k + _JSON_CHUNK].tolist())[1:-1])
                fh.write("]")
            fh.write("}")
        return None

    def _dict_header(self) -> dict[str, Any]:
        """The fields of :meth:`to_dict` other than the per-segment arrays."""
        return {
            "format": _FORMAT,
            "n_vertices": self.n_vertices,
            "n_faces": self.n_faces,
            "type_names": list(self.type_names),
            "meta": _jsonable(self.meta),
        }

    @classmethod
    def from_json(cls, source: str | os.PathLike[str], mesh: Mesh | None = None) -> LineSet:
        """Read a set written by :meth:`to_json` (a path or JSON text); validate against ``mesh`` if given."""
        text: Any = source
        if isinstance(source, Path) or (isinstance(source, str) and not source.lstrip().startswith("{")):
            try:
                text = Path(source).read_text()
            except OSError as e:
                raise LineSetError(f"{source}: cannot read line set ({e})") from e
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise LineSetError(f"line set JSON: not valid JSON ({e})") from e
        if not isinstance(doc, dict) or doc.get("format") != _FORMAT:
            raise LineSetError(f"line set JSON: expected format {_FORMAT!r}")
        try:
            k = len(doc["faces"])
            ls = cls(
                faces=doc["faces"],
                verts=np.asarray(doc["verts"], dtype=np.int64).reshape(k, 3),
                bary=np.asarray(doc["bary"], dtype=float).reshape(k, 2, 3),
                positions=np.asarray(doc["positions"], dtype=float).reshape(k, 2, 3),
                strength=np.asarray(doc["strength"], dtype=float).reshape(k, 2),
                types=doc["types"],
                type_names=doc["type_names"],
                n_vertices=doc["n_vertices"],
                n_faces=doc["n_faces"],
                meta=doc.get("meta"),
            )
        except (KeyError, TypeError, ValueError) as e:
            if isinstance(e, LineSetError):
                raise
            raise LineSetError(f"line set JSON: malformed ({e})") from e
        if mesh is not None:
            ls.validate(mesh)
        return ls

    def _polyline_export(self):
        polys = self.polylines()
        P = np.vstack([p.positions for p in polys]) if polys else np.zeros((0, 3))
        S = np.concatenate([p.strength for p in polys]) if polys else np.zeros(0)
        conn, off = [], 0
        for p in polys:
            idx = list(range(off, off + len(p.positions)))
            if p.closed:
                idx.append(off)
            conn.append(idx)
            off += len(p.positions)
        return polys, P, S, conn

    def to_pyvista(self) -> Any:
        """This line set as a pyvista ``PolyData`` of segments (see :func:`meshlines.interop.lines_to_pyvista`)."""
        from .interop import lines_to_pyvista

        return lines_to_pyvista(self)

    def to_vtk(self, path: str | os.PathLike[str]) -> None:
        """Write the polylines as legacy ASCII VTK POLYDATA (no VTK installation needed).

        Points carry ``strength`` (POINT_DATA), lines carry ``type`` (index into ``type_names``, listed in the
        header line) and ``integral`` (CELL_DATA). Closed polylines repeat their first point index.
        """
        polys, P, S, conn = self._polyline_export()
        out = [
            "# vtk DataFile Version 3.0",
            "meshlines line set; types: " + " ".join(self.type_names),
            "ASCII",
            "DATASET POLYDATA",
            f"POINTS {len(P)} double",
        ]
        out += [f"{x!r} {y!r} {z!r}" for x, y, z in P.tolist()]
        out.append(f"LINES {len(conn)} {sum(len(c) + 1 for c in conn)}")
        out += [" ".join(str(i) for i in [len(c)] + c) for c in conn]
        if polys:
            out += [f"CELL_DATA {len(conn)}", "SCALARS type int 1", "LOOKUP_TABLE default"]
            out += [str(self.type_names.index(p.label)) for p in polys]
            out += ["SCALARS integral double 1", "LOOKUP_TABLE default"]
            out += [repr(p.integral) for p in polys]
            out += [f"POINT_DATA {len(P)}", "SCALARS strength double 1", "LOOKUP_TABLE default"]
            out += [repr(float(s)) for s in S]
        Path(path).write_text("\n".join(out) + "\n")

    def to_obj(self, path: str | os.PathLike[str]) -> None:
        """Write the polylines as Wavefront OBJ ``v`` and ``l`` records (1-based), one ``g <type>`` group per
        line type. Closed polylines repeat their first vertex index."""
        polys, P, _, conn = self._polyline_export()
        out = ["# meshlines line set", f"# types: {' '.join(self.type_names)}"]
        out += [f"v {x!r} {y!r} {z!r}" for x, y, z in P.tolist()]
        for t in self.type_names:
            rows = [c for p, c in zip(polys, conn, strict=True) if p.label == t]
            if rows:
                out.append(f"g {t}")
                out += ["l " + " ".join(str(i + 1) for i in c) for c in rows]
        Path(path).write_text("\n".join(out) + "\n")


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if x is None or isinstance(x, (bool, int, float, str)):
        return x
    return str(x)


def _ro(a):
    a = np.asarray(a)
    a.flags.writeable = False
    return a


# ------------------------------------------------------------------------------------------------------------
# extraction


def _compiled():
    """The compiled per-face loops (:mod:`meshlines._kernels_lines`), or None for the numpy reference.

    The switch is the one of the curvature kernel, ``meshlines.diffgeo.DiffGeo._kernels``.
    """
    from .diffgeo import DiffGeo

    if not DiffGeo._kernels:
        return None
    from . import _kernels_lines

    return _kernels_lines


def _split_junctions(nodes, n_uniq):
    """Split junctions and ends of the segment graph ``nodes`` (k, 2) of dense node ids: each end at a node of
    degree != 2 (or of a self-loop) gets a node of its own. Returns the new nodes and their count; ``n_uniq``
    (the number of distinct ids) defaults to ``max + 1``."""
    n_uniq = int(nodes.max()) + 1 if n_uniq is None else int(n_uniq)
    self_loop = nodes[:, 0] == nodes[:, 1]
    deg = np.bincount(nodes[~self_loop].ravel(), minlength=n_uniq)
    split = (deg[nodes] != 2) | self_loop[:, None]
    nodes = nodes.copy()
    nodes[split] = n_uniq + np.arange(int(split.sum()))
    return nodes, n_uniq + int(split.sum())


def _kernel_arg(a):
    """A C-contiguous read-only view: one array type per kernel argument, so each kernel compiles once."""
    a = np.ascontiguousarray(a)
    if a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


def _check_mesh(mesh):
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return mesh


def _per_corner(mesh, x, name, *, allow_none=False, default=None):
    """A per-vertex (n,) or per-corner (m, 3) field as per-corner values (m, 3)."""
    if x is None:
        if allow_none:
            return default
        raise ValueError(f"{name}: required")
    a = np.asarray(x, dtype=np.float64)
    n, m = mesh.n_vertices, mesh.n_faces
    if a.shape == (n,):
        out = a[mesh.F]
    elif a.shape == (m, 3):
        out = a
    else:
        raise ValueError(
            f"{name}: expected a per-vertex array ({n},) or per-corner array ({m}, 3), got {a.shape}"
        )
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{name}: contains NaN or inf")
    return out


class _CornerField:
    """A validated per-vertex (n,) or per-corner (m, 3) field, read at the corners of chosen faces only:
    ``field[faces]`` is the (len(faces), 3) array ``_per_corner(...)[faces]`` without building the (m, 3)
    array for all faces (``values=None`` stands for ones)."""

    __slots__ = ("F", "values", "per_vertex")

    def __init__(self, F, values, per_vertex):
        self.F, self.values, self.per_vertex = F, values, per_vertex

    def __getitem__(self, faces):
        if self.values is None:
            return np.ones((np.asarray(faces).size, 3))
        return self.values[self.F[faces]] if self.per_vertex else self.values[faces]


def _corner_field(mesh, x, name, *, allow_none=False):
    """:func:`_per_corner` as a :class:`_CornerField` (same checks and messages; ``None`` means ones if
    ``allow_none``)."""
    if x is None:
        if allow_none:
            return _CornerField(mesh.F, None, False)
        raise ValueError(f"{name}: required")
    a = np.asarray(x, dtype=np.float64)
    n, m = mesh.n_vertices, mesh.n_faces
    if a.shape == (n,):
        finite = np.isfinite(a)
        # as in _per_corner, only the values at referenced vertices (the corners) must be finite
        bad = not finite.all() and not finite[mesh.is_referenced].all()
        per_vertex = True
    elif a.shape == (m, 3):
        bad = not np.all(np.isfinite(a))
        per_vertex = False
    else:
        raise ValueError(
            f"{name}: expected a per-vertex array ({n},) or per-corner array ({m}, 3), got {a.shape}"
        )
    if bad:
        raise ValueError(f"{name}: contains NaN or inf")
    return _CornerField(mesh.F, a, per_vertex)


def _face_mask(mesh, faces):
    m = mesh.n_faces
    if faces is None:
        return np.ones(m, dtype=bool)
    a = np.asarray(faces)
    if a.dtype == bool:
        if a.shape != (m,):
            raise ValueError(f"faces: a boolean mask must have shape ({m},), got {a.shape}")
        return a.copy()
    if a.dtype.kind not in "iu":
        raise TypeError(f"faces: expected a boolean mask or integer face ids, got dtype {a.dtype}")
    a = a.reshape(-1)
    if a.size and (a.min() < 0 or a.max() >= m):
        raise ValueError(f"faces: ids must lie in [0, {m}), got range [{a.min()}, {a.max()}]")
    mask = np.zeros(m, dtype=bool)
    mask[a] = True
    return mask


_SNAP = 1e-12  # crossings closer than this (in edge parameter) to a vertex are put on the vertex


def _edge_weights(F, lam):
    """Canonical barycentric weights of edge crossings.

    ``lam[f, k]`` is the crossing parameter on edge k of face f measured from its *lower-numbered* vertex
    (so both faces of an edge compute the same number). Returns ``(w_k, w_k1)``: the weights of corner k and
    corner k+1, assigned without re-rounding so that the two faces produce bit-identical points; parameters
    within ``_SNAP`` of an end are snapped onto the vertex.
    """
    lam = np.where(lam < _SNAP, 0.0, np.where(lam > 1.0 - _SNAP, 1.0, lam))
    lo_first = F < np.roll(F, -1, axis=1)
    w_lo, w_hi = 1.0 - lam, lam
    return np.where(lo_first, w_lo, w_hi), np.where(lo_first, w_hi, w_lo)


def _segments_from_crossings(cross, wk, wk1):
    """Segments from per-face-edge crossings.

    ``cross`` (m, 3) marks a crossing on edge k (corner k -> corner k+1) with barycentric weights ``wk`` at
    corner k and ``wk1`` at corner k+1. Faces with two crossings give one segment; faces with three give three
    segments to the centroid. Returns face ids (s,) and barycentric end points (s, 2, 3), in face order.
    """
    cnt = cross.sum(axis=1)
    faces_out, bary_out = [], []
    two = np.flatnonzero(cnt == 2)
    if two.size:
        c = cross[two]
        k0 = np.argmax(c, axis=1)  # first and second crossing edge of each face
        k1 = 2 - np.argmax(c[:, ::-1], axis=1)
        B = np.stack([_edge_bary_rows(wk, wk1, two, k0), _edge_bary_rows(wk, wk1, two, k1)], axis=1)
        faces_out.append(two)
        bary_out.append(B)
    three = np.flatnonzero(cnt == 3)
    if three.size:
        cen = np.full((three.size, 3), 1.0 / 3.0)
        for k in range(3):
            B = np.stack([_edge_bary_rows(wk, wk1, three, np.full(three.size, k)), cen], axis=1)
            faces_out.append(three)
            bary_out.append(B)
    if not faces_out:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 2, 3))
    faces = np.concatenate(faces_out)
    bary = np.concatenate(bary_out)
    order = np.argsort(faces, kind="stable")  # deterministic, face order
    return faces[order], bary[order]


def _edge_bary_rows(wk, wk1, f, k):
    b = np.zeros((f.size, 3))
    r = np.arange(f.size)
    b[r, k] = wk[f, k]
    b[r, (k + 1) % 3] = wk1[f, k]
    return b


def _drop_degenerate(faces, bary):
    """Drop segments whose end points are the same surface point (e.g. both crossings at one vertex)."""
    if not faces.size:
        return faces, bary
    K = _compiled()
    if K is not None:
        keep = K.nondegenerate(_kernel_arg(bary))
        return faces[keep], bary[keep]
    same = np.all(bary[:, 0] == bary[:, 1], axis=1)
    nz0, nz1 = bary[:, 0] > 0, bary[:, 1] > 0
    # two end points on the same single vertex
    vert_same = (nz0.sum(1) == 1) & (nz1.sum(1) == 1) & np.all(nz0 == nz1, axis=1)
    keep = ~(same | vert_same)
    return faces[keep], bary[keep]


def _apply_gate(faces, bary, num, den):
    """Keep the parts of each segment where ``num/den > 0`` (both interpolated linearly along the segment).

    ``num`` and ``den`` are per-corner (m, 3) arrays (``den`` may be None for 1). Segments are split at zeros
    of ``num`` and ``den``; split points are face points.
    """
    if not faces.size:
        return faces, bary
    K = _compiled()
    if K is not None:
        N = _kernel_arg(num[faces])
        D = N if den is None else _kernel_arg(den[faces])
        seg, piece, b = K.gate_segments(_kernel_arg(bary), N, D, den is not None)
        if not seg.size:
            return np.zeros(0, dtype=np.int64), np.zeros((0, 2, 3))
        f = faces[seg]
        order = np.lexsort((seg, piece, f))  # as below: by face, then piece, then segment
        return f[order], b[order]
    n0 = np.einsum("kc,kc->k", bary[:, 0], num[faces])
    n1 = np.einsum("kc,kc->k", bary[:, 1], num[faces])
    if den is None:
        d0 = d1 = np.ones_like(n0)
    else:
        d0 = np.einsum("kc,kc->k", bary[:, 0], den[faces])
        d1 = np.einsum("kc,kc->k", bary[:, 1], den[faces])

    def root(a, b):
        with np.errstate(divide="ignore", invalid="ignore"):
            u = a / (a - b)
        return np.where((a != b) & (u > 0) & (u < 1), u, np.nan)

    br = np.stack([np.zeros_like(n0), root(n0, n1), root(d0, d1), np.ones_like(n0)], axis=1)
    br = np.sort(br, axis=1)  # NaN sort last
    out_f, out_b = [], []
    for j in range(3):
        ua, ub = br[:, j], br[:, j + 1]
        valid = np.isfinite(ua) & np.isfinite(ub) & (ub > ua)
        um = 0.5 * (ua + ub)
        nm = n0 + um * (n1 - n0)
        dm = d0 + um * (d1 - d0)
        keep = valid & (nm * dm > 0)
        if np.any(keep):
            i = np.flatnonzero(keep)
            A = bary[i, 0] + ua[i, None] * (bary[i, 1] - bary[i, 0])
            B = bary[i, 0] + ub[i, None] * (bary[i, 1] - bary[i, 0])
            # end points that are the original ones stay exact edge/vertex points
            A = np.where((ua[i] == 0)[:, None], bary[i, 0], A)
            B = np.where((ub[i] == 1)[:, None], bary[i, 1], B)
            out_f.append(faces[i])
            out_b.append(np.stack([A, B], axis=1))
    if not out_f:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 2, 3))
    f = np.concatenate(out_f)
    b = np.concatenate(out_b)
    b = np.clip(b, 0.0, None)
    b /= b.sum(axis=2, keepdims=True)
    order = np.lexsort((np.arange(f.size), f))
    return f[order], b[order]


def _gate_arrays(mesh, gate):
    if gate is None:
        return None, None
    if isinstance(gate, tuple):
        if len(gate) != 2:
            raise ValueError(f"gate: expected an array or a (num, den) pair, got a tuple of {len(gate)}")
        return _per_corner(mesh, gate[0], "gate[0]"), _per_corner(mesh, gate[1], "gate[1]")
    return _per_corner(mesh, gate, "gate"), None


def _gate_fields(mesh, gate):
    """:func:`_gate_arrays` as :class:`_CornerField` objects."""
    if gate is None:
        return None, None
    if isinstance(gate, tuple):
        if len(gate) != 2:
            raise ValueError(f"gate: expected an array or a (num, den) pair, got a tuple of {len(gate)}")
        return _corner_field(mesh, gate[0], "gate[0]"), _corner_field(mesh, gate[1], "gate[1]")
    return _corner_field(mesh, gate, "gate"), None


def _finish(mesh, faces, bary, strength_c, label, meta):
    faces, bary = _drop_degenerate(faces, bary)
    strength = np.einsum("kpc,kc->kp", bary, strength_c[faces]) if faces.size else np.zeros((0, 2))
    ls = LineSet.from_mesh(mesh, faces, bary, strength=strength, type_names=(label,), meta=meta)
    return _dedupe_edge_segments(ls)


def _dedupe_edge_segments(ls):
    """Keep one copy of segments that run along a whole mesh edge.

    Where a field vanishes at both ends of an edge, both faces of the edge report the edge itself as their
    segment; the copy would create a spurious junction.
    """
    if not len(ls):
        return ls
    K = _compiled()
    if K is not None:
        on_edge = K.vertex_segments(_kernel_arg(ls.bary))
    else:
        on_edge = ((ls.bary > 0).sum(axis=2) == 1).all(axis=1)  # both ends are vertices
    if not np.any(on_edge):
        return ls
    idx = np.flatnonzero(on_edge)
    # identify such a segment by its two vertices and its type (cheaper than node_keys of the whole set)
    v = np.where(ls.bary[idx] > 0, ls.verts[idx][:, None, :], -1).max(axis=2)
    rows = np.c_[v.min(axis=1), v.max(axis=1), ls.types[idx]]
    _, first = np.unique(rows, axis=0, return_index=True)
    keep = ~on_edge
    keep[idx[first]] = True
    return ls if keep.all() else ls.subset(keep)


def zero_crossings(
    mesh: Mesh,
    values: Any,
    *,
    faces: Any = None,
    strength: Any = None,
    gate: Any = None,
    label: str = "line",
    meta: dict[str, Any] | None = None,
) -> LineSet:
    """Zero set of a scalar field, one segment per face (docs/feature-lines.md §3.6, scalar and gated zero sets).

    Parameters
    ----------
    mesh : Mesh
    values : (n,) or (m, 3) array_like of float
        The field per vertex, or per face corner (then the crossing on a shared edge is computed in each face
        separately and may differ slightly between the two faces; chaining still joins them by edge).
    faces : (m,) bool array_like or array_like of int, optional
        Faces to process (default all).
    strength : (n,) or (m, 3) array_like of float, optional
        Per-point strength, interpolated linearly to the end points (default 1).
    gate : (n,) or (m, 3) array_like, or pair of them, optional
        Keep only the parts of the segments where ``gate > 0``, or ``num/den > 0`` for ``gate=(num, den)``;
        both are interpolated linearly along the segment and the segment is split at their zeros.
    label : str, optional
        Line-type label of the segments.
    meta : dict, optional
        Provenance stored on the result.

    Returns
    -------
    LineSet

    Notes
    -----
    Zero counts as positive, so an edge crosses iff ``(s_a < 0) != (s_b < 0)``, at
    ``P = p_a + t (p_b − p_a)``, ``t = s_a / (s_a − s_b)``. A linear field crosses a face in exactly zero or
    two edges. Segments that degenerate to one point (both crossings at a vertex with value 0) are dropped.

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [2, 0, 0], [0, 2, 0]], [[0, 1, 2]])
    >>> ls = zero_crossings(m, [-1.0, 1.0, 1.0])
    >>> ls.positions.tolist()
    [[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
    >>> gated = zero_crossings(m, [-1.0, 1.0, 1.0], gate=m.V[:, 0] - 0.5)  # keep x > 1/2
    >>> gated.positions[0].round(12).tolist()
    [[1.0, 0.0, 0.0], [0.5, 0.5, 0.0]]
    """
    mesh = _check_mesh(mesh)
    values = _corner_field(mesh, values, "values")
    # only the selected faces are looked at (None: all of them)
    idx = None if faces is None else np.flatnonzero(_face_mask(mesh, faces))
    Sc = _corner_field(mesh, strength, "strength", allow_none=True)
    num, den = _gate_fields(mesh, gate)
    if values.per_vertex:
        # faces whose corners all have one sign have no crossing: drop them before gathering the values
        # (three uint8 column gathers: much cheaper than any/all over an (m, 3) array)
        FF = mesh.F if idx is None else mesh.F[idx]
        neg = (values.values < 0).view(np.uint8)
        c = neg[FF[:, 0]] + neg[FF[:, 1]] + neg[FF[:, 2]]
        sel = np.flatnonzero((c != 0) & (c != 3))
        idx = sel if idx is None else idx[sel]
    elif idx is None:
        idx = np.arange(mesh.n_faces)
    F = mesh.F[idx]
    S = values[idx]
    K = _compiled()
    if K is not None:
        F = _kernel_arg(F)
        cross, lam = K.signed_crossings(F, _kernel_arg(S))
        f, B = K.crossing_segments(F, cross, lam, np.ones(idx.size, dtype=bool))
        f = idx[f]
        if num is not None:
            f, B = _apply_gate(f, B, num, den)
        return _finish(mesh, f, B, Sc, label, meta)
    S1 = S[:, [1, 2, 0]]
    neg = S < 0
    cross = neg != (S1 < 0)  # edge k: corner k -> corner k+1
    lo_first = F < F[:, [1, 2, 0]]
    a = np.where(lo_first, S, S1)  # value at the lower-numbered end
    b = np.where(lo_first, S1, S)
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.where(cross, a / (a - b), 0.0)
    f, B = _segments_from_crossings(cross, *_edge_weights(F, np.clip(lam, 0.0, 1.0)))
    f = idx[f]
    if num is not None:
        f, B = _apply_gate(f, B, num, den)
    return _finish(mesh, f, B, Sc, label, meta)


def zero_crossings_unsigned(
    mesh: Mesh,
    values: Any,
    directions: Any,
    *,
    faces: Any = None,
    strength: Any = None,
    gate: Any = None,
    max_angle: float | None = None,
    label: str = "line",
    meta: dict[str, Any] | None = None,
) -> LineSet:
    """Zero set of ``e = D_d q`` for a direction field ``d`` known only up to sign (docs/feature-lines.md §3.6).

    Parameters
    ----------
    mesh : Mesh
    values : (n,) array_like of float
        ``e_i``, a derivative along ``directions[i]`` (changes sign with it).
    directions : (n, 3) array_like of float
        Unsigned directions (e.g. principal directions).
    faces : (m,) bool array_like or array_like of int, optional
        Faces to process (default all).
    strength : (n,) or (m, 3) array_like of float, optional
        Sign-invariant per-point strength, interpolated to the end points (default 1).
    gate : (n,) or (m, 3) array_like, or pair of them, optional
        Sign-invariant gate, as in :func:`zero_crossings`.
    max_angle : float, optional
        Skip faces in which the (aligned) direction at a corner deviates from the direction at corner 0 by
        more than ``max_angle`` degrees (unstable directions, e.g. near umbilics). Default: no limit.
    label : str, optional
        Line-type label.
    meta : dict, optional
        Provenance stored on the result.

    Returns
    -------
    LineSet

    Notes
    -----
    An edge ``(a, b)`` crosses iff ``e_a e_b (d_a·d_b) < 0`` -- the sign of ``d_b`` aligned with ``d_a`` -- at
    ``λ = |e_a| / (|e_a| + |e_b|)`` from ``a``; the test depends on the edge only, so the two faces of an edge
    agree. Faces with two crossings give one segment, faces with three (non-transitive alignment) give three
    segments joined at the centroid.

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [2, 0, 0], [0, 2, 0]], [[0, 1, 2]])
    >>> d = np.array([[1.0, 0, 0], [-1.0, 0, 0], [1.0, 0, 0]])  # the same axis, flipped at vertex 1
    >>> e = np.array([1.0, 1.0, -1.0])  # so e is +1, -1, -1 once aligned
    >>> zero_crossings_unsigned(m, e, d).positions.tolist()
    [[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
    """
    mesh = _check_mesh(mesh)
    n = mesh.n_vertices
    e = np.asarray(values, dtype=np.float64)
    D = np.asarray(directions, dtype=np.float64)
    if e.shape != (n,):
        raise ValueError(f"values: expected shape ({n},), got {e.shape}")
    if D.shape != (n, 3):
        raise ValueError(f"directions: expected shape ({n}, 3), got {D.shape}")
    if not (np.all(np.isfinite(e)) and np.all(np.isfinite(D))):
        raise ValueError("values, directions: contain NaN or inf")
    mask = _face_mask(mesh, faces)
    Sc = _corner_field(mesh, strength, "strength", allow_none=True)
    num, den = _gate_fields(mesh, gate)
    idx = np.flatnonzero(mask)  # only the selected faces are looked at
    F = mesh.F[idx]
    cosmax = None
    if max_angle is not None:
        ma = float(max_angle)
        if not 0 <= ma <= 180:
            raise ValueError(f"max_angle: must lie in [0, 180] degrees, got {max_angle!r}")
        cosmax = np.cos(np.radians(ma))
    K = _compiled()
    if K is not None:
        F, e, D = _kernel_arg(F), _kernel_arg(e), _kernel_arg(D)
        ok, cross, lam = K.unsigned_crossings(
            F, e, D, 0.0 if cosmax is None else float(cosmax), cosmax is not None
        )
        f, B = K.crossing_segments(F, cross, lam, ok)
        f = idx[f]
        if num is not None:
            f, B = _apply_gate(f, B, num, den)
        return _finish(mesh, f, B, Sc, label, meta)
    if cosmax is not None:
        d0 = D[F[:, 0]]
        n0 = np.linalg.norm(d0, axis=1)
        ok = np.ones(idx.size, dtype=bool)
        for k in (1, 2):
            dk = D[F[:, k]]
            c = np.abs(np.einsum("ij,ij->i", dk, d0))
            c /= np.maximum(np.linalg.norm(dk, axis=1) * n0, 1e-300)
            ok &= c >= cosmax - 1e-12
        idx, F = idx[ok], F[ok]
    F1 = F[:, [1, 2, 0]]
    lo, hi = np.minimum(F, F1), np.maximum(F, F1)
    ea, eb = e[lo], e[hi]
    dd = np.einsum("fkj,fkj->fk", D[lo], D[hi])
    cross = ea * eb * np.where(dd < 0, -1.0, 1.0) < 0
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.where(cross, np.abs(ea) / (np.abs(ea) + np.abs(eb)), 0.0)
    f, B = _segments_from_crossings(cross, *_edge_weights(F, np.clip(lam, 0.0, 1.0)))
    f = idx[f]
    if num is not None:
        f, B = _apply_gate(f, B, num, den)
    return _finish(mesh, f, B, Sc, label, meta)


def _cubic_root(a, b, c, d, iterations=40):
    """Per row, a root in ``[0, 1]`` of ``a s³ + b s² + c s + d`` whose values at 0 and 1 differ in sign.

    Bisection (Newton can leave the interval). When the cubic has both critical points inside ``[0, 1]``
    with values of opposite signs there are three roots, and the middle one, between the critical points, is
    taken (the rule of rtsc's Hermite zero finding).
    """
    lo = np.zeros_like(d)
    hi = np.ones_like(d)
    disc = b * b - 3.0 * a * c  # critical points of the cubic: 3a s² + 2b s + c = 0
    with np.errstate(invalid="ignore", divide="ignore"):
        sq = np.sqrt(np.maximum(disc, 0.0))
        r1 = (-b + sq) / (3.0 * a)
        r2 = (-b - sq) / (3.0 * a)
    both = (disc > 0) & (a != 0) & (r1 >= 0) & (r1 <= 1) & (r2 >= 0) & (r2 <= 1)

    def f(s):
        return ((a * s + b) * s + c) * s + d

    with np.errstate(invalid="ignore"):
        v1, v2 = f(np.where(both, r1, 0.0)), f(np.where(both, r2, 0.0))
    three = both & (((v1 < 0) & (v2 >= 0)) | ((v1 > 0) & (v2 <= 0)))
    lo = np.where(three, np.minimum(r1, r2), lo)
    hi = np.where(three, np.maximum(r1, r2), hi)
    flo = f(lo)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        left = ((flo < 0) & (fm >= 0)) | ((flo > 0) & (fm <= 0))
        hi = np.where(left, mid, hi)
        lo = np.where(left, lo, mid)
        flo = np.where(left, flo, fm)
    return 0.5 * (lo + hi)


def hermite_crossings(mesh: Mesh, faces: Any, bary: Any, values: Any, gradients: Any) -> np.ndarray:
    """Move the edge end points of zero-crossing segments to the zero of the cubic Hermite interpolant.

    Parameters
    ----------
    mesh : Mesh
    faces : (k,) array_like of int
    bary : (k, 2, 3) array_like of float
        Segments as returned by :func:`zero_crossings` (``LineSet.faces``, ``LineSet.bary``).
    values : (n,) array_like of float
        The per-vertex field whose zero set the segments are.
    gradients : (n, 3) array_like of float
        Its per-vertex gradient.

    Returns
    -------
    (k, 2, 3) ndarray of float
        The barycentric coordinates with every end point on a crossed mesh edge moved to the root in
        ``[0, 1]`` of ``h(s) = s_a H0(s) + s_b H1(s) + d_a H2(s) + d_b H3(s)``, the cubic with the end values
        ``s_a, s_b`` and the end slopes ``d = (p_b − p_a)·∇s`` (rtsc's ``find_zero_hermite``, which uses
        the analytic gradient of ``κ_r sin²θ``); points inside faces (gate cuts) and at vertices are kept.
        The edge's end points are ordered by vertex id, so both faces of an edge find the same point.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> x = m.V[:, 0]
    >>> f = x**3 - 0.125 + 0 * m.V[:, 1]  # zero at x = 0.5, linear interpolation puts it at x = 0.125
    >>> ls = zero_crossings(m, f)
    >>> G = np.c_[3 * x**2, 0 * x, 0 * x]
    >>> B = hermite_crossings(m, ls.faces, ls.bary, f, G)
    >>> P = np.einsum("kpj,kjc->kpc", B, m.V[m.F[ls.faces]])
    >>> np.round(P[0, :, 0], 6).tolist()
    [0.5, 0.5]
    """
    B = np.array(bary, dtype=np.float64, copy=True)
    faces = np.asarray(faces, dtype=np.int64)
    if not faces.size:
        return B
    s = np.asarray(values, dtype=np.float64)
    G = np.asarray(gradients, dtype=np.float64)
    F = mesh.F[faces]  # (k, 3)
    nz = B > 0
    edge = nz.sum(axis=2) == 2  # (k, 2)
    kk, ee = np.nonzero(edge)
    if not kk.size:
        return B
    cols = np.argsort(~nz[kk, ee], axis=1, kind="stable")[:, :2]  # the two corners with weight
    va = F[kk, cols[:, 0]]
    vb = F[kk, cols[:, 1]]
    swap = va > vb
    ca = np.where(swap, cols[:, 1], cols[:, 0])
    cb = np.where(swap, cols[:, 0], cols[:, 1])
    va, vb = np.minimum(va, vb), np.maximum(va, vb)
    sa, sb = s[va], s[vb]
    cross = (sa < 0) != (sb < 0)
    e = mesh.V[vb] - mesh.V[va]
    d0 = np.einsum("ij,ij->i", e, G[va])
    d1 = np.einsum("ij,ij->i", e, G[vb])
    a = 2.0 * (sa - sb) + d0 + d1
    b = 3.0 * (sb - sa) - 2.0 * d0 - d1
    t = _cubic_root(a, b, d0, sa)
    t = np.where(cross & np.isfinite(t), t, B[kk, ee, cb])  # keep points on uncrossed edges
    B[kk, ee, :] = 0.0
    B[kk, ee, ca] = 1.0 - t
    B[kk, ee, cb] = t
    return B


def mesh_edge_lines(
    mesh: Mesh,
    edges: Any,
    *,
    strength: Any = None,
    faces: Any = None,
    label: str = "line",
    meta: dict[str, Any] | None = None,
) -> LineSet:
    """Whole mesh edges as segments (crease lines, mesh-edge contours).

    Parameters
    ----------
    mesh : Mesh
    edges : array_like of int or (ne,) bool array_like
        Edge ids (into :attr:`Mesh.edges`) or a mask over them.
    strength : (len(edges),) array_like of float, optional
        Strength per edge (both end points), default 1.
    faces : (len(edges),) array_like of int, optional
        The incident face each segment is attributed to; default the first existing face of the edge.
    label : str, optional
    meta : dict, optional

    Returns
    -------
    LineSet
        End points are the edge's vertices ``(a, b)``, ``a < b``.

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], [[0, 1, 3], [0, 3, 2]])
    >>> ls = mesh_edge_lines(m, [m.edge_id(0, 3)])
    >>> seg = ls.segment(0)
    >>> seg.p.kind, seg.p.verts, seg.q.kind, seg.q.verts
    ('vertex', (0,), 'vertex', (3,))
    """
    mesh = _check_mesh(mesh)
    E = mesh.edges
    a = np.asarray(edges)
    if a.dtype == bool:
        if a.shape != (E.shape[0],):
            raise ValueError(f"edges: a boolean mask must have shape ({E.shape[0]},), got {a.shape}")
        ids = np.flatnonzero(a)
    else:
        ids = a.astype(np.int64).reshape(-1)
        if ids.size and (ids.min() < 0 or ids.max() >= E.shape[0]):
            raise ValueError(f"edges: ids must lie in [0, {E.shape[0]})")
    ef = mesh.edge_faces[ids]
    if faces is None:
        f = np.where(ef[:, 0] >= 0, ef[:, 0], ef[:, 1])
    else:
        f = np.asarray(faces, dtype=np.int64).reshape(-1)
        if f.shape != ids.shape or np.any((ef[:, 0] != f) & (ef[:, 1] != f)):
            raise ValueError("faces: each face must be incident to its edge")
    Fv = mesh.F[f]
    B = np.zeros((ids.size, 2, 3))
    r = np.arange(ids.size)
    B[r, 0, np.argmax(Fv == E[ids, 0][:, None], axis=1)] = 1.0
    B[r, 1, np.argmax(Fv == E[ids, 1][:, None], axis=1)] = 1.0
    s = np.ones(ids.size) if strength is None else np.asarray(strength, dtype=np.float64).reshape(-1)
    if s.shape != ids.shape:
        raise ValueError(f"strength: expected {ids.size} values, got {s.size}")
    return LineSet.from_mesh(
        mesh, f, B, strength=np.repeat(s[:, None], 2, axis=1), type_names=(label,), meta=meta
    )
