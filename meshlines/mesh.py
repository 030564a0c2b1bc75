"""The immutable triangle mesh shared by every meshlines method.

A :class:`Mesh` wraps plain ``(V, F)`` arrays (convention 1): it validates them once on construction and then
computes topology and geometry lazily, caching each result. Arrays handed out are read-only views; functions
that change a mesh build a new one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._components import connected_components
from ._validation import MeshError, check_mesh_arrays

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["Mesh", "OneRing", "require_manifold"]

# meshes with at least this many faces get their face geometry from the compiled pass (meshlines._kernels)
_COMPILED_FACE_GEOMETRY = 100_000


@dataclass(frozen=True)
class OneRing:
    """The fan of faces around a vertex, ordered counter-clockwise with respect to the face orientation.

    ``spokes[j]`` and ``spokes[j + 1]`` bound ``faces[j]``, whose corner angle at the centre is ``angles[j]``;
    ``phi[j]`` is the cumulative angle of spoke ``j`` (``phi[0] = 0``). For an interior vertex the fan is closed:
    ``len(spokes) == len(faces)`` and spoke ``m`` is spoke 0 again. For a boundary vertex the fan is open,
    starts and ends at a boundary spoke, and ``len(spokes) == len(faces) + 1``.
    """

    vertex: int
    spokes: tuple
    faces: tuple
    angles: tuple
    phi: tuple
    theta: float
    boundary: bool

    def spoke_position(self, w: int) -> int:
        """Index of spoke vertex ``w`` in ``spokes`` (``ValueError`` if ``w`` is not a neighbour)."""
        return self.spokes.index(w)


# The accepted numeric range (see ``_check_scale``). The kernels hold products of up to four lengths (the Max
# 1999 normal weights 1/(|e1|^2 |e2|^2)) and of up to four inverse lengths (products of curvature derivatives,
# about 1/length^2 each), and compare them with absolute guards of 1e-300, some as ``x > 1e-12 * scale + 1e-300``
# (meshlines._kernels, meshlines.diffgeo). With every edge length in [MIN_EDGE_LENGTH, MAX_EDGE_LENGTH] those
# products stay above 1e-292 and below 1e292 (the inverse ones above 1e-284), so every guard stays at least
# 1e4 below the quantity it protects and nothing overflows or becomes subnormal: the results do not depend on
# the scale. tests/reliability/test_numeric_range.py checks it at 1e-70, 1, 1e70 and at both limits, where
# the first differences appear about 10x beyond them (ridges: longest edge near 7e72; every line method:
# shortest edge near 1e-75). Coordinates are bounded separately (their squares must not overflow).
MAX_COORDINATE = 1e75
MIN_EDGE_LENGTH = 1e-73
MAX_EDGE_LENGTH = 1e71


def _edge_length_range(V, F, chunk=1 << 20):
    """``(smallest non-zero, largest)`` length of the face edges, in chunks of faces (bounded memory)."""
    lo2, hi2 = np.inf, 0.0
    for s in range(0, F.shape[0], chunk):
        f = F[s : s + chunk]
        for a, b in ((0, 1), (1, 2), (2, 0)):
            d = V[f[:, b]] - V[f[:, a]]
            l2 = np.einsum("ij,ij->i", d, d)
            hi2 = max(hi2, float(l2.max()))
            nz = l2[l2 > 0]
            if nz.size:
                lo2 = min(lo2, float(nz.min()))
    return float(np.sqrt(lo2)), float(np.sqrt(hi2))


def _check_scale(V, F, referenced, name):
    """Refuse a mesh outside the numeric range in which every kernel's arithmetic holds.

    Coordinates must be at most :data:`MAX_COORDINATE` (1e75) in magnitude and every edge of non-zero length
    between :data:`MIN_EDGE_LENGTH` (1e-73) and :data:`MAX_EDGE_LENGTH` (1e71) long; inside that range the
    results do not depend on the scale (the comment above the constants gives the argument,
    ``tests/reliability/test_numeric_range.py`` the check). Refusals are one-line ``ValueError``s that name
    the limit.
    """
    big = float(np.abs(V if referenced.all() else V[referenced]).max())
    if big > MAX_COORDINATE:
        raise ValueError(
            f"{name}.V: coordinates up to {big:.3g} in magnitude; meshlines computes reliably only up to "
            f"{MAX_COORDINATE:.0e} (their squares and products of lengths would overflow); rescale or recentre the mesh"
        )
    lo, hi = _edge_length_range(V, F)
    if hi > MAX_EDGE_LENGTH:
        raise ValueError(
            f"{name}.V: an edge of length {hi:.3g}; meshlines computes reliably only with edges up to "
            f"{MAX_EDGE_LENGTH:.0e} (curvature derivatives would underflow); rescale the mesh (e.g. to unit size)"
        )
    if not np.isfinite(lo):
        raise ValueError(f"{name}.V: every edge has zero length (all vertices of the faces coincide)")
    if lo < MIN_EDGE_LENGTH:
        raise ValueError(
            f"{name}.V: an edge of length {lo:.3g}; meshlines computes reliably only with edges of at least "
            f"{MIN_EDGE_LENGTH:.0e} (products of four lengths would underflow); rescale the mesh (e.g. to unit "
            "size) or remove the near-zero edges"
        )


#: faces per chunk of the chunked passes over the faces (bounded temporaries, the same numbers)
_CHUNK = 1 << 20


def index_dtype(count):
    """The integer dtype of the mesh's topology tables for ``count`` indexed elements: int32, or int64 when
    a value could exceed 2**31 - 1 (meshes of more than about 700 million faces)."""
    return np.dtype(np.int32) if count < 2**31 - 1 else np.dtype(np.int64)


def _halfedge_keys(F, n, start, stop):
    """int64 keys ``min·n + max`` of the half-edges ``3 f + k`` of faces ``start:stop`` (edge of corner
    ``k`` to corner ``k + 1``), flat."""
    f = F[start:stop]
    a = f.ravel()
    b = f[:, [1, 2, 0]].ravel()
    key = np.minimum(a, b)
    key *= n
    np.maximum(a, b, out=b)
    key += b
    return key


def _has_duplicate_faces(F, n):
    """Whether two faces have the same three vertices (in any order); ``n`` bounds the vertex ids.

    One 64-bit key per face from its sorted vertex ids, sorted in place: exact when ``n**3 < 2**63``; for
    more vertices the key is the same polynomial modulo 2**64 (a hash), and faces whose keys collide are
    compared exactly (only those).
    """
    m = F.shape[0]
    exact = n <= 2_097_151  # n**3 < 2**63
    N = np.uint64(max(n, 1))

    def keys(a):
        sf = np.sort(F[a : a + _CHUNK], axis=1)
        if exact:
            return (sf[:, 0] * n + sf[:, 1]) * n + sf[:, 2]
        sf = sf.astype(np.uint64)
        return (sf[:, 0] * N + sf[:, 1]) * N + sf[:, 2]  # wraps modulo 2**64

    fk = np.empty(m, dtype=np.int64 if exact else np.uint64)
    for a in range(0, m, _CHUNK):
        fk[a : a + _CHUNK] = keys(a)
    fk.sort()
    same = fk[1:] == fk[:-1]
    if not same.any():
        return False
    if exact:
        return True
    dup = np.unique(fk[1:][same])
    del fk, same
    cand = np.concatenate([a + np.flatnonzero(np.isin(keys(a), dup)) for a in range(0, m, _CHUNK)])
    sf = np.sort(F[cand], axis=1)
    s3 = sf[np.lexsort((sf[:, 2], sf[:, 1], sf[:, 0]))]
    return bool(np.any((s3[1:] == s3[:-1]).all(axis=1)))


def _readonly(a):
    a = np.asarray(a)
    a.flags.writeable = False
    return a


class Mesh:
    """An immutable, validated, manifold triangle mesh.

    Parameters
    ----------
    V : (n, 3) array_like of float
        Vertex positions; converted to float64 and copied. A pyvista ``PolyData`` or a ``trimesh.Trimesh``
        given alone (no ``F``) is taken apart as by :meth:`from_pyvista` / :meth:`from_trimesh`.
    F : (m, 3) array_like of int
        Triangles as vertex indices into ``V``; converted to int64 and copied.
    allow_degenerate : bool, optional
        Accept faces of zero area (default ``False``: refuse them, naming the faces).
    allow_nonmanifold : bool, optional
        Skip the manifold and orientation checks (default ``False``). Methods that need manifold
        neighbourhoods refuse such meshes themselves.
    name : str, optional
        A label used in error messages and reports.
    copy : bool, optional
        Copy ``V`` and ``F`` (default). ``False`` hands float64/int64 C-contiguous arrays over to the mesh
        without a copy (it makes them read-only); :meth:`from_file` does so with the arrays it read.

    Raises
    ------
    ValueError, TypeError
        Wrong shapes or dtypes, NaN/inf coordinates, out-of-range or repeated indices in a face.
    MeshError
        Degenerate faces, non-manifold edges or vertices, duplicated faces or inconsistent orientation;
        ``err.elements`` lists the offending elements.

    Notes
    -----
    Unreferenced vertices are allowed: they carry no faces and are ignored by all methods.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]
    >>> m = Mesh(V, [[0, 1, 3], [0, 3, 2]])
    >>> m.n_vertices, m.n_faces, m.n_edges
    (4, 2, 5)
    >>> m.boundary_loops
    [[0, 1, 3, 2]]
    >>> float(m.angle_sums[0]) == float(np.pi / 2)
    True
    """

    def __init__(
        self,
        V: ArrayLike,
        F: ArrayLike | None = None,
        *,
        allow_degenerate: bool = False,
        allow_nonmanifold: bool = False,
        name: str | None = None,
        copy: bool = True,
    ) -> None:
        if F is None:  # Mesh(polydata) or Mesh(trimesh_obj): one surface object instead of (V, F)
            from .interop import surface_arrays

            V, F = surface_arrays(V)
        try:
            V, F = check_mesh_arrays(V, F, name=name or "mesh", copy=copy)
        except (TypeError, ValueError) as e:
            from .interop import input_hint

            hint = input_hint(V, F)  # another library's objects or layouts: say what to call instead
            if hint is None:
                raise
            raise (TypeError if isinstance(e, TypeError) else ValueError)(f"{e}; {hint}") from e
        self._V = _readonly(V)
        self._F = _readonly(F)
        self.name = name or "mesh"
        self._one_rings: dict[int, OneRing] = {}
        # per-mesh caches of derived data (edge unfoldings, k-ring radii ...)
        self._cache: dict[Any, Any] = {}
        _check_scale(V, F, self.is_referenced, self.name)
        if not allow_degenerate:
            self._check_degenerate()
        if not allow_nonmanifold:
            self._check_manifold()
        self.manifold_checked = not allow_nonmanifold

    # ----------------------------------------------------------------------------------------------------
    # construction helpers
    @classmethod
    def from_file(cls, path: str | os.PathLike[str], **kwargs: Any) -> Mesh:
        """Read a mesh file (OFF, OBJ, PLY, STL, VTK, VTP) with :func:`meshlines.io.read_mesh`."""
        from .io import read_mesh

        weld = kwargs.pop("weld", None)
        V, F = read_mesh(path, weld=weld)
        kwargs.setdefault("name", Path(path).name)
        kwargs.setdefault("copy", False)  # the arrays are ours: no second copy of a large mesh
        return cls(V, F, **kwargs)

    @classmethod
    def from_pyvista(cls, data: Any, **kwargs: Any) -> Mesh:
        """A mesh from a pyvista ``PolyData`` of triangles (see :func:`meshlines.interop.from_pyvista`)."""
        from .interop import from_pyvista

        return from_pyvista(data, **kwargs)

    def to_pyvista(self) -> Any:
        """This mesh as a pyvista ``PolyData`` (see :func:`meshlines.interop.to_pyvista`)."""
        from .interop import to_pyvista

        return to_pyvista(self)

    @classmethod
    def from_trimesh(cls, obj: Any, **kwargs: Any) -> Mesh:
        """A mesh from a ``trimesh.Trimesh`` (see :func:`meshlines.interop.from_trimesh`)."""
        from .interop import from_trimesh

        return from_trimesh(obj, **kwargs)

    def to_trimesh(self) -> Any:
        """This mesh as a ``trimesh.Trimesh`` with ``process=False`` (see :func:`meshlines.interop.to_trimesh`)."""
        from .interop import to_trimesh

        return to_trimesh(self)

    def transformed(self, R: ArrayLike | None = None, t: ArrayLike | None = None, scale: float = 1.0) -> Mesh:
        """Return a new mesh with vertices ``scale * V @ R.T + t`` (same connectivity)."""
        X = self._V * float(scale)
        if R is not None:
            X = X @ np.asarray(R, dtype=float).T
        if t is not None:
            X = X + np.asarray(t, dtype=float)
        return Mesh(
            X, self._F, allow_degenerate=True, allow_nonmanifold=not self.manifold_checked, name=self.name
        )

    def __repr__(self):
        return f"Mesh(name={self.name!r}, n_vertices={self.n_vertices}, n_faces={self.n_faces})"

    # ----------------------------------------------------------------------------------------------------
    # raw data
    @property
    def V(self) -> np.ndarray:
        """(n, 3) read-only float64 vertex positions."""
        return self._V

    @property
    def F(self) -> np.ndarray:
        """(m, 3) read-only int64 triangles."""
        return self._F

    @property
    def n_vertices(self) -> int:
        return int(self._V.shape[0])

    @property
    def n_faces(self) -> int:
        return int(self._F.shape[0])

    @property
    def n_edges(self) -> int:
        return int(self.edges.shape[0])

    # ----------------------------------------------------------------------------------------------------
    # validation
    def _check_degenerate(self):
        bad = np.flatnonzero(self.face_areas <= 1e-14 * max(self.mean_edge_length, 1e-300) ** 2)
        if bad.size:
            raise MeshError(
                f"{self.name}: {bad.size} degenerate (zero-area) faces, first ids {bad[:10].tolist()}; "
                "pass allow_degenerate=True to accept them",
                bad.tolist(),
            )

    def _check_manifold(self):
        """Refuse duplicated faces, non-manifold edges, inconsistent orientation and non-manifold vertices.

        The checks run in linear time plus one sort of the edge keys (:meth:`_manifold_problems`); only when
        one fails does :meth:`_check_manifold_reference` run, which names the offending elements.
        """
        if not self._manifold_problems():
            return
        self._check_manifold_reference()
        raise AssertionError(f"{self.name}: the fast manifold checks disagree with the reference checks")

    def _manifold_problems(self):
        """True if the mesh has duplicated faces, non-manifold edges or vertices, or inconsistently oriented
        faces (the conditions :meth:`_check_manifold_reference` reports, without naming elements)."""
        F = self._F
        if _has_duplicate_faces(F, self.n_vertices):
            return True
        # a directed edge used twice (non-manifold edge or flipped neighbour): per undirected edge, at most one
        # half-edge in each direction, i.e. the 3m half-edges fill 3m distinct slots of edge_faces (a slot
        # written twice keeps one face)
        if int(np.count_nonzero(self.edge_faces >= 0)) != 3 * F.shape[0]:
            return True
        return bool(self._nonmanifold_vertices().size)

    def _check_manifold_reference(self):
        """The manifold checks by sorting face rows and connected components of corners (slow, names the
        offending elements in the error)."""
        F = self._F
        # duplicated faces first: a repeated face with the same orientation would otherwise be reported as an
        # orientation (or non-manifold edge) problem, which names the wrong cause
        sf = np.sort(F, axis=1)
        _, first, inv, fc = np.unique(sf, axis=0, return_index=True, return_inverse=True, return_counts=True)
        if np.any(fc > 1):
            inv = inv.ravel()
            dup = np.flatnonzero((fc[inv] > 1) & (np.arange(F.shape[0]) != first[inv]))
            raise MeshError(
                f"{self.name}: {dup.size} duplicated faces (same three vertices as an earlier face), "
                f"first ids {dup[:10].tolist()}",
                dup.tolist(),
            )
        he = np.stack([F, np.roll(F, -1, axis=1)], axis=-1).reshape(-1, 2)  # directed half-edges
        n = self.n_vertices
        key = he[:, 0] * n + he[:, 1]
        uk, cnt = np.unique(key, return_counts=True)
        if np.any(cnt > 1):
            dup = uk[cnt > 1]
            pairs = [(int(k // n), int(k % n)) for k in dup[:10]]
            # the same directed edge twice means either a non-manifold edge or a flipped neighbour
            und = np.sort(he, axis=1)
            ukey, ucnt = np.unique(und[:, 0] * n + und[:, 1], return_counts=True)
            if np.any(ucnt > 2):
                nm = ukey[ucnt > 2]
                nm_pairs = [(int(k // n), int(k % n)) for k in nm[:10]]
                raise MeshError(
                    f"{self.name}: {nm.size} non-manifold edges (in more than two faces), first {nm_pairs}",
                    nm_pairs,
                )
            raise MeshError(
                f"{self.name}: inconsistent face orientation: directed edges used twice, first {pairs}",
                pairs,
            )
        # non-manifold vertices: the faces around a vertex must form a single fan. Corners (f, v) of faces
        # that share an edge incident to v are joined; a manifold vertex has exactly one corner component.
        bad = self._nonmanifold_vertices_reference()
        if bad.size:
            raise MeshError(
                f"{self.name}: {bad.size} non-manifold vertices (faces around them form more than one fan), "
                f"first {bad[:10].tolist()}",
                bad.tolist(),
            )

    def _nonmanifold_vertices(self):
        """Vertices whose faces form more than one fan, for meshes with manifold, consistently oriented edges.

        Corner ``(f, k)`` at ``v`` is followed by the corner of ``v`` in the face across the edge ``(v,
        F[f, k+1])``. With manifold, consistently oriented edges this successor map is injective, so the
        corners of ``v`` split into open fans (paths, one per corner without a predecessor) and closed fans
        (cycles). ``v`` is manifold iff it has at most one open fan and the walk from its open fan's first
        corner (or from any corner, without one) visits all its corners; the walks of all vertices advance
        together, one step per round, for as many rounds as the largest fan has corners.
        """
        F = self._F
        n = self.n_vertices
        nc = 3 * F.shape[0]
        # successor of corner (f, k): the corner after the twin half-edge (g, j), i.e. (g, j + 1), built in
        # place from the twins (-1 where there is no twin)
        succ = self._halfedge_twins()
        has = succ >= 0
        last = np.remainder(succ, 3) == 2
        succ += 1
        succ[last] -= 3
        del last
        succ[~has] = -1
        # corner (f, k) starts an open fan iff the half-edge (f, k - 1) entering it has no twin
        start = ~has.reshape(-1, 3)[:, [2, 0, 1]].ravel()
        del has
        cv = F.ravel()
        valence = np.bincount(cv, minlength=n)
        n_open = np.bincount(cv[start], minlength=n)
        first = np.full(n, -1, dtype=succ.dtype)
        first[cv[::-1]] = np.arange(nc - 1, -1, -1, dtype=succ.dtype)  # some corner of each vertex ...
        s0 = np.flatnonzero(start)
        del start
        first[cv[s0]] = s0  # ... or the first corner of an open fan
        vid = np.flatnonzero(valence > 0)
        x0 = first[vid]
        del first
        x = x0
        seen = np.zeros(n, dtype=np.int64)
        steps = 1
        while vid.size:
            x = succ[x]
            closed = (x < 0) | (x == x0)
            seen[vid[closed]] = steps
            stuck = ~closed & (steps >= valence[vid])  # impossible for an injective successor map
            seen[vid[stuck]] = -1
            keep = ~(closed | stuck)
            vid, x0, x = vid[keep], x0[keep], x[keep]
            steps += 1
        return np.flatnonzero((n_open > 1) | (seen != valence))

    def _halfedge_twins(self):
        """(3m,) the opposite half-edge ``3 g + j`` of half-edge ``3 f + k`` (``F[f, k] -> F[f, k+1]``), -1 on
        the boundary, from the edge tables (in chunks of faces; a new writable array of the topology's index
        dtype). Meaningful where every edge has at most one half-edge in each direction: the twin is the
        half-edge of the face in the other slot of :attr:`edge_faces`."""
        F, fe, ef = self._F, self.face_edges, self.edge_faces
        m = F.shape[0]
        twin = np.empty(3 * m, dtype=fe.dtype)
        for a in range(0, m, _CHUNK):
            f = F[a : a + _CHUNK]
            e = fe[a : a + _CHUNK].ravel()
            other = (f.ravel() < f[:, [1, 2, 0]].ravel()).astype(np.intp)  # slot 0 runs a -> b, a < b
            g = ef[e, other]
            del other
            ok = g >= 0
            gs = np.where(ok, g, 0)
            j = np.argmax(fe[gs] == e[:, None], axis=1)
            out = twin[3 * a : 3 * a + e.size]
            np.multiply(gs, 3, out=out, casting="unsafe")
            out += j.astype(out.dtype, copy=False)
            out[~ok] = -1
        return twin

    @property
    def _halfedge_twin(self):
        """:meth:`_halfedge_twins`, read-only (computed on each access: not cached)."""
        return _readonly(self._halfedge_twins())

    def _nonmanifold_vertices_reference(self):
        F = self._F
        m = F.shape[0]
        ef = self.edge_faces
        E = self.edges
        inner = np.flatnonzero((ef >= 0).all(axis=1))
        f1, f2 = ef[inner, 0], ef[inner, 1]
        rows, cols = [], []
        for end in (0, 1):
            v = E[inner, end]
            k1 = np.argmax(F[f1] == v[:, None], axis=1)
            k2 = np.argmax(F[f2] == v[:, None], axis=1)
            rows.append(3 * f1 + k1)
            cols.append(3 * f2 + k2)
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        label = connected_components(3 * m, rows, cols)
        corner_vertex = F.ravel()
        # number of distinct corner components per vertex
        pairs = np.unique(np.stack([corner_vertex, label], axis=1), axis=0)
        count = np.bincount(pairs[:, 0], minlength=self.n_vertices)
        return np.flatnonzero(count > 1)

    # ----------------------------------------------------------------------------------------------------
    # topology
    @cached_property
    def _edge_data(self):
        """``(edges, face_edges, edge_faces)`` from one in-place sort of the half-edge keys ``min·n + max``.

        The keys are sorted in place (no argsort), the unique keys give the edges, and the edge of each
        half-edge is found again by binary search of its key, in chunks of faces; the tables are of
        :func:`index_dtype` (int32 below about 700 million faces). Peak memory: the keys (8 bytes a
        half-edge) and the unique keys beside the tables.
        """
        F = self._F
        n = self.n_vertices
        m = F.shape[0]
        idt = index_dtype(3 * m)
        key = np.empty(3 * m, dtype=np.int64)
        for a in range(0, m, _CHUNK):
            key[3 * a : 3 * a + 3 * F[a : a + _CHUNK].shape[0]] = _halfedge_keys(F, n, a, a + _CHUNK)
        key.sort()
        new = np.empty(key.size, dtype=bool)
        new[:1] = True
        np.not_equal(key[1:], key[:-1], out=new[1:])
        ukey = key[new]
        del key, new
        edges = np.empty((ukey.size, 2), dtype=idt)
        face_edges = np.empty((m, 3), dtype=idt)
        edge_faces = np.full((ukey.size, 2), -1, dtype=idt)
        flat = edge_faces.reshape(-1)
        for a in range(0, ukey.size, _CHUNK):
            k = ukey[a : a + _CHUNK]
            edges[a : a + k.size, 0] = k // n
            edges[a : a + k.size, 1] = k % n
        for a in range(0, m, _CHUNK):
            f = F[a : a + _CHUNK]
            inv = np.searchsorted(ukey, _halfedge_keys(F, n, a, a + _CHUNK))
            face_edges[a : a + f.shape[0]] = inv.reshape(-1, 3)
            # half-edge oriented a->b with a<b goes to slot 0 ("left" face), the reverse to slot 1
            inv *= 2
            inv += f.ravel() > f[:, [1, 2, 0]].ravel()
            flat[inv] = np.repeat(np.arange(a, a + f.shape[0], dtype=idt), 3)
        return _readonly(edges), _readonly(face_edges), _readonly(edge_faces)

    def _edge_keys(self):
        """The sorted int64 keys ``a·n + b`` of :attr:`edges` (cached in ``_cache`` on first use: only the
        edge look-ups need them)."""
        ukey = self._cache.get("mesh.edge_keys")
        if ukey is None:
            E = self.edges
            ukey = E[:, 0].astype(np.int64)
            ukey *= self.n_vertices
            ukey += E[:, 1]
            ukey = self._cache.setdefault("mesh.edge_keys", _readonly(ukey))
        return ukey

    @property
    def edges(self) -> np.ndarray:
        """(ne, 2) unique undirected edges ``(a, b)`` with ``a < b``, sorted.

        The topology tables (:attr:`edges`, :attr:`face_edges`, :attr:`edge_faces`) are int32 (int64 only for
        meshes of more than about 700 million faces, :func:`index_dtype`), half the memory of int64; cast
        them (``astype(np.int64)``) before arithmetic that could exceed 2**31, such as ``a * n + b``.
        """
        return self._edge_data[0]

    @property
    def face_edges(self) -> np.ndarray:
        """(m, 3) edge id of the edge ``(F[f, k], F[f, (k + 1) % 3])`` (int32, see :attr:`edges`)."""
        return self._edge_data[1]

    @property
    def edge_faces(self) -> np.ndarray:
        """(ne, 2) faces of each edge: slot 0 holds the face that runs the edge as ``a -> b`` (``a < b``),
        slot 1 the face that runs it as ``b -> a``; ``-1`` where there is none (boundary). int32, see
        :attr:`edges`."""
        return self._edge_data[2]

    def edge_id(self, a: int, b: int) -> int:
        """Id of the undirected edge ``{a, b}``, or ``-1`` if it is not an edge of the mesh."""
        a, b = (int(a), int(b)) if a < b else (int(b), int(a))
        if a < 0 or b >= self.n_vertices or a == b:
            return -1
        key = a * self.n_vertices + b
        ukey = self._edge_keys()
        i = int(np.searchsorted(ukey, key))
        return i if i < ukey.size and ukey[i] == key else -1

    def edge_ids(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        """Vectorised :meth:`edge_id` for integer arrays ``a`` and ``b``."""
        a = np.asarray(a, dtype=np.int64)
        b = np.asarray(b, dtype=np.int64)
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        key = lo * self.n_vertices + hi
        ukey = self._edge_keys()
        i = np.clip(np.searchsorted(ukey, key), 0, ukey.size - 1)
        return np.where(ukey[i] == key, i, -1)

    @cached_property
    def _vertex_face_csr(self):
        F = self._F
        n = self.n_vertices
        rows = F.ravel()
        order = np.argsort(rows, kind="stable")
        idx = np.repeat(np.arange(F.shape[0]), 3)[order]
        ptr = np.zeros(n + 1, dtype=np.int64)
        np.add.at(ptr, rows + 1, 1)
        return _readonly(np.cumsum(ptr)), _readonly(idx)

    def vertex_faces(self, v: int) -> np.ndarray:
        """Faces incident to vertex ``v`` (unordered)."""
        ptr, idx = self._vertex_face_csr
        return idx[ptr[v] : ptr[v + 1]]

    @cached_property
    def is_boundary_edge(self) -> np.ndarray:
        """(ne,) bool: edges with a single incident face."""
        return _readonly((self.edge_faces < 0).any(axis=1))

    @cached_property
    def is_boundary_vertex(self) -> np.ndarray:
        """(n,) bool: vertices on a boundary edge."""
        mask = np.zeros(self.n_vertices, dtype=bool)
        mask[self.edges[self.is_boundary_edge].ravel()] = True
        return _readonly(mask)

    @cached_property
    def is_referenced(self) -> np.ndarray:
        """(n,) bool: vertices used by at least one face."""
        mask = np.zeros(self.n_vertices, dtype=bool)
        mask[self._F.ravel()] = True
        return _readonly(mask)

    @cached_property
    def boundary_loops(self) -> list[list[int]]:
        """Boundary loops as lists of vertex ids, each oriented like its faces."""
        F = self._F
        nxt = {}
        ef = self.edge_faces
        for e in np.flatnonzero(self.is_boundary_edge):
            a, b = (int(x) for x in self.edges[e])
            f = ef[e, 0] if ef[e, 0] >= 0 else ef[e, 1]
            tri = F[f].tolist()
            k = tri.index(a)
            if tri[(k + 1) % 3] == b:
                nxt[a] = b
            else:
                nxt[b] = a
        loops, seen = [], set()
        for s in sorted(nxt):
            if s in seen:
                continue
            loop, w = [], s
            while w not in seen:
                seen.add(w)
                loop.append(w)
                w = nxt[w]
            loops.append(loop)
        return loops

    @cached_property
    def vertex_adjacency(self) -> Any:
        """(n, n) sparse CSR matrix of edge lengths (symmetric)."""
        E = self.edges
        w = self.edge_lengths
        n = self.n_vertices
        import scipy.sparse as sp

        A = sp.coo_matrix((np.r_[w, w], (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])), shape=(n, n))
        return A.tocsr()

    @cached_property
    def components(self) -> np.ndarray:
        """(n,) int label of the connected component of each vertex (unreferenced vertices get -1)."""
        E = self.edges
        # the NumPy union-find on the int32 edges (SciPy's csgraph would build two float64 CSR copies)
        labels = connected_components(self.n_vertices, E[:, 0], E[:, 1], method="numpy")
        n_comp = self.n_vertices  # the labels are vertex ids (NumPy) or 0..c-1 (SciPy)
        labels[~self.is_referenced] = -1
        # renumber the referenced components 0..c-1 in order of first appearance
        ref = labels[labels >= 0]
        _, first = np.unique(ref, return_index=True)
        order = np.unique(ref)[np.argsort(first)]
        remap = -np.ones(n_comp, dtype=np.int64)
        remap[order] = np.arange(order.size)
        out = np.where(labels >= 0, remap[np.maximum(labels, 0)], -1)
        return _readonly(out)

    @property
    def n_components(self) -> int:
        return int(self.components.max()) + 1

    @cached_property
    def euler_characteristic(self) -> int:
        """V - E + F over referenced vertices."""
        return int(self.is_referenced.sum()) - self.n_edges + self.n_faces

    @cached_property
    def genus(self) -> list[int]:
        """Genus per component, from 2 - 2g - b = chi (b = number of boundary loops)."""
        comp = self.components
        fcomp = comp[self._F[:, 0]]
        ecomp = comp[self.edges[:, 0]]
        loops_per = np.zeros(self.n_components, dtype=np.int64)
        for loop in self.boundary_loops:
            loops_per[comp[loop[0]]] += 1
        out = []
        for c in range(self.n_components):
            chi = int(np.sum(comp == c)) - int(np.sum(ecomp == c)) + int(np.sum(fcomp == c))
            out.append((2 - chi - int(loops_per[c])) // 2)
        return out

    # ----------------------------------------------------------------------------------------------------
    # geometry
    def _edge_lengths(self):
        E, V = self.edges, self._V
        out = np.empty(E.shape[0])
        for a in range(0, E.shape[0], _CHUNK):  # in chunks: the same numbers, bounded temporaries
            e = E[a : a + _CHUNK]
            out[a : a + e.shape[0]] = np.linalg.norm(V[e[:, 1]] - V[e[:, 0]], axis=1)
        return out

    @cached_property
    def edge_lengths(self) -> np.ndarray:
        """(ne,) length of each edge of :attr:`edges`."""
        return _readonly(self._edge_lengths())

    @cached_property
    def mean_edge_length(self) -> float:
        # from the cached lengths if there are any, else from lengths that are not kept (the checks and
        # `info` need the mean long before anything needs the lengths)
        el = self.__dict__.get("edge_lengths")
        return float((self._edge_lengths() if el is None else el).mean())

    @cached_property
    def _face_geometry(self):
        """The compiled face pass (:func:`meshlines._kernels.face_geometry`) for large meshes, None for small
        ones, where importing numba would cost more than it saves. It gives the same numbers as the numpy
        code below (``tests/kernel/test_mesh.py``)."""
        if self.n_faces < _COMPILED_FACE_GEOMETRY:
            return None
        from . import _kernels

        return _kernels.face_geometry

    def _compiled_face_pass(self, what):
        """Face normals (``what="normals"``) or corner angles (``"angles"``), (m, 3), from the compiled face
        pass run over chunks of faces: only the array asked for is kept (the pass's cross products, areas and
        the other array are per-chunk temporaries)."""
        kernel = self._face_geometry
        V = np.ascontiguousarray(self._V, dtype=np.float64)
        F = np.ascontiguousarray(self._F, dtype=np.int64)
        out = np.empty(F.shape, dtype=np.float64)
        step = _CHUNK >> 2
        for a in range(0, F.shape[0], step):
            _, _, N, s, c = kernel(V, F[a : a + step])
            if what == "normals":
                out[a : a + N.shape[0]] = N
            else:
                np.arctan2(s, c, out=out[a : a + s.shape[0]])
        return out

    @cached_property
    def _face_cross(self):
        V, F = self._V, self._F
        return np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])

    @cached_property
    def face_areas(self) -> np.ndarray:
        if self.n_faces < _COMPILED_FACE_GEOMETRY:
            return _readonly(0.5 * np.linalg.norm(self._face_cross, axis=1))
        # a large mesh: the areas alone, in chunks (8 bytes a face instead of 56), with the numpy code the
        # compiled pass matches
        V, F = self._V, self._F
        out = np.empty(F.shape[0])
        for a in range(0, F.shape[0], _CHUNK):
            f = F[a : a + _CHUNK]
            p0 = V[f[:, 0]]
            out[a : a + f.shape[0]] = 0.5 * np.linalg.norm(np.cross(V[f[:, 1]] - p0, V[f[:, 2]] - p0), axis=1)
        return _readonly(out)

    @cached_property
    def face_normals(self) -> np.ndarray:
        """(m, 3) unit face normals (zero for degenerate faces)."""
        if self._face_geometry is not None:
            return _readonly(self._compiled_face_pass("normals"))
        c = self._face_cross
        nrm = np.linalg.norm(c, axis=1, keepdims=True)
        return _readonly(np.divide(c, nrm, out=np.zeros_like(c), where=nrm > 0))

    def _corner_angles(self):
        """:attr:`corner_angles` if they are cached, else computed and not kept (for callers that need them
        once, such as the curvature kernel's areas and normal correction)."""
        ca = self.__dict__.get("corner_angles")
        if ca is not None:
            return ca
        if self._face_geometry is not None:
            return _readonly(self._compiled_face_pass("angles"))
        V, F = self._V, self._F
        X, Y, Z = (np.ascontiguousarray(V[:, j])[F] for j in range(3))  # (m, 3) coordinates of the corners
        out = np.empty(F.shape, dtype=np.float64)
        for k in range(3):
            k1, k2 = (k + 1) % 3, (k + 2) % 3
            ux, uy, uz = X[:, k1] - X[:, k], Y[:, k1] - Y[:, k], Z[:, k1] - Z[:, k]
            wx, wy, wz = X[:, k2] - X[:, k], Y[:, k2] - Y[:, k], Z[:, k2] - Z[:, k]
            cx, cy, cz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx  # u × w
            # |u × w| and u·w summed in the order of np.linalg.norm and np.einsum
            out[:, k] = np.arctan2(np.sqrt(cx * cx + cy * cy + cz * cz), (ux * wx + uz * wz) + uy * wy)
        return _readonly(out)

    @cached_property
    def corner_angles(self) -> np.ndarray:
        """(m, 3) interior angle of face ``f`` at corner ``k`` (at vertex ``F[f, k]``), via atan2."""
        return self._corner_angles()

    @cached_property
    def angle_sums(self) -> np.ndarray:
        """(n,) total angle theta(v) of the faces around each vertex."""
        th = np.zeros(self.n_vertices)
        np.add.at(th, self._F.ravel(), self.corner_angles.ravel())
        return _readonly(th)

    @cached_property
    def vertex_normals(self) -> np.ndarray:
        """(n, 3) unit vertex normals, weighted by corner angle."""
        N = np.zeros((self.n_vertices, 3))
        fn = self.face_normals
        ca = self.corner_angles
        for k in range(3):
            np.add.at(N, self._F[:, k], fn * ca[:, k : k + 1])
        nrm = np.linalg.norm(N, axis=1, keepdims=True)
        return _readonly(np.divide(N, nrm, out=np.zeros_like(N), where=nrm > 0))

    @cached_property
    def bounding_box(self) -> np.ndarray:
        V = self._V[self.is_referenced]
        return _readonly(np.stack([V.min(axis=0), V.max(axis=0)]))

    # ----------------------------------------------------------------------------------------------------
    # one-rings
    def one_ring(self, v: int) -> OneRing:
        """The counter-clockwise ordered :class:`OneRing` of vertex ``v`` (cached)."""
        v = int(v)
        ring = self._one_rings.get(v)
        if ring is not None:
            return ring
        if not 0 <= v < self.n_vertices:
            raise IndexError(f"v: vertex {v} out of range [0, {self.n_vertices})")
        faces = self.vertex_faces(v)
        if faces.size == 0:
            raise ValueError(f"v: vertex {v} is not referenced by any face")
        F = self._F
        ca = self.corner_angles
        nxt, face_of, ang = {}, {}, {}
        for f in faces:
            tri = F[f]
            k = int(np.flatnonzero(tri == v)[0])
            a, b = int(tri[(k + 1) % 3]), int(tri[(k + 2) % 3])
            nxt[a] = b
            face_of[a] = int(f)
            ang[a] = float(ca[f, k])
        starts = set(nxt) - set(nxt.values())
        boundary = bool(starts)
        w = min(starts) if boundary else min(nxt)
        spokes, fs, angles = [w], [], []
        for _ in range(len(faces)):
            if w not in nxt:
                break
            fs.append(face_of[w])
            angles.append(ang[w])
            w = nxt[w]
            if not boundary and w == spokes[0]:
                break
            spokes.append(w)
        phi = np.concatenate([[0.0], np.cumsum(angles)])
        ring = OneRing(
            vertex=v,
            spokes=tuple(spokes),
            faces=tuple(fs),
            angles=tuple(angles),
            phi=tuple(float(x) for x in phi[: len(spokes)]),
            theta=float(phi[-1]),
            boundary=boundary,
        )
        self._one_rings[v] = ring
        return ring

    def k_ring(self, v: int, k: int) -> list[int]:
        """Vertices within ``k`` edge hops of ``v`` (breadth-first search), ``v`` included."""
        A = self.vertex_adjacency
        ring = {int(v)}
        frontier = [int(v)]
        for _ in range(int(k)):
            new = set()
            for u in frontier:
                new.update(A.indices[A.indptr[u] : A.indptr[u + 1]].tolist())
            new -= ring
            ring |= new
            frontier = list(new)
            if not frontier:
                break
        return sorted(ring)

    # ----------------------------------------------------------------------------------------------------
    def summary(self) -> dict[str, Any]:
        """A dict of counts and statistics (used by ``meshlines info``)."""
        topology = (self.n_components, len(self.boundary_loops), self.genus, self.euler_characteristic)
        el = self.edge_lengths  # after the topology: the components' temporaries are gone
        return {
            "name": self.name,
            "vertices": self.n_vertices,
            "unreferenced_vertices": int((~self.is_referenced).sum()),
            "faces": self.n_faces,
            "edges": self.n_edges,
            "components": topology[0],
            "boundary_loops": topology[1],
            "genus": topology[2],
            "euler_characteristic": topology[3],
            "edge_length_min": float(el.min()),
            "edge_length_mean": float(el.mean()),
            "edge_length_max": float(el.max()),
            "edge_length_std": float(el.std()),
            "area": float(self.face_areas.sum()),
            "bbox_min": self.bounding_box[0].tolist(),
            "bbox_max": self.bounding_box[1].tolist(),
        }


def require_manifold(mesh: Mesh, *, what: str) -> Mesh:
    """Return ``mesh`` if it is a :class:`Mesh` built with the manifold checks on, else raise naming ``mesh``.

    ``what`` names the caller in the message, e.g. ``"the smoothing method"``.
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    if not mesh.manifold_checked:
        raise ValueError(f"mesh: {what} needs a manifold mesh (built without allow_nonmanifold)")
    return mesh
