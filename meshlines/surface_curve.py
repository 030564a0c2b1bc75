"""Surface points and surface curves.

A *surface point* is a mesh vertex, a point on an edge ``(a, b, s)`` at ``(1 - s) x_a + s x_b``, or a point in a
face ``(f, barycentrics)``. A *surface curve* is an ordered sequence of surface points, open or closed, with the
**adjacency invariant**: consecutive points lie in a common closed triangle, so every straight segment of the
curve lies on the surface (``docs/method.md`` §2.2).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .mesh import Mesh

__all__ = ["SurfacePoint", "SurfaceCurve", "CurveError"]

VERTEX, EDGE, FACE = "vertex", "edge", "face"


class CurveError(ValueError):
    """A curve that is not a valid surface curve on the given mesh."""


@dataclass(frozen=True, slots=True)
class SurfacePoint:
    """A point on a triangle mesh.

    Use the constructors :meth:`vertex`, :meth:`edge` and :meth:`face`. Edge points are stored canonically with
    ``a < b``; ``s`` is measured from ``a``. ``verts`` and ``weights`` give the position as an affine combination.

    Examples
    --------
    >>> SurfacePoint.edge(5, 2, 0.25)
    SurfacePoint(kind='edge', verts=(2, 5), weights=(0.25, 0.75), face=-1)
    >>> SurfacePoint.edge(2, 5, 0.0).kind
    'vertex'
    """

    kind: str
    verts: tuple
    weights: tuple
    face: int = -1

    @staticmethod
    def vertex(v: int) -> SurfacePoint:
        return SurfacePoint(VERTEX, (int(v),), (1.0,))

    @staticmethod
    def edge(a: int, b: int, s: float) -> SurfacePoint:
        """Point ``(1 - s) x_a + s x_b``; ``s`` in ``[0, 1]``, ends return vertex points."""
        a, b, s = int(a), int(b), float(s)
        if not np.isfinite(s) or s < 0.0 or s > 1.0:
            raise CurveError(f"s: edge parameter must lie in [0, 1], got {s!r}")
        if a == b:
            raise CurveError(f"edge: endpoints must differ, got ({a}, {b})")
        if s == 0.0:
            return SurfacePoint.vertex(a)
        if s == 1.0:
            return SurfacePoint.vertex(b)
        if a > b:
            a, b, s = b, a, 1.0 - s
        return SurfacePoint(EDGE, (a, b), (1.0 - s, s))

    @staticmethod
    def face_point(f: int, verts: Sequence[int], bary: Sequence[float]) -> SurfacePoint:
        """Point inside face ``f`` with vertex ids ``verts`` and barycentric coordinates ``bary``."""
        bary = tuple(float(x) for x in bary)
        if len(bary) != 3 or not all(np.isfinite(bary)) or min(bary) < 0 or abs(sum(bary) - 1) > 1e-9:
            raise CurveError(f"bary: expected three non-negative barycentrics summing to 1, got {bary}")
        return SurfacePoint(FACE, tuple(int(v) for v in verts), bary, int(f))

    @property
    def s(self) -> float:
        """Edge parameter of an edge point (measured from ``verts[0]``)."""
        return self.weights[1] if self.kind == EDGE else 0.0

    def position(self, V: ArrayLike) -> np.ndarray:
        """3D position for vertex array ``V``."""
        V = np.asarray(V)
        if self.kind == VERTEX:
            return V[self.verts[0]].astype(float)
        if self.kind == EDGE:
            return self.weights[0] * V[self.verts[0]] + self.weights[1] * V[self.verts[1]]
        w = np.asarray(self.weights)
        return w @ V[list(self.verts)]

    def to_dict(self) -> dict[str, Any]:
        if self.kind == VERTEX:
            return {"kind": VERTEX, "v": self.verts[0]}
        if self.kind == EDGE:
            return {"kind": EDGE, "a": self.verts[0], "b": self.verts[1], "s": self.weights[1]}
        return {"kind": FACE, "f": self.face, "verts": list(self.verts), "bary": list(self.weights)}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> SurfacePoint:
        """The point of a :meth:`to_dict` dict; ids must be JSON integers and parameters JSON numbers (no
        ``10.7`` or ``"10"`` for a vertex id), else :class:`CurveError`."""
        if not isinstance(d, dict):
            raise CurveError(
                f"point: malformed surface point: expected an object with 'kind', got {type(d).__name__} {d!r:.80}"
            )

        def ident(x, key):
            if isinstance(x, bool) or not isinstance(x, int):
                raise CurveError(f"point: {key!r} must be an integer id, got {x!r:.40} in {d!r:.120}")
            return x

        def number(x, key):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise CurveError(f"point: {key!r} must be a number, got {x!r:.40} in {d!r:.120}")
            return x

        try:
            kind = d["kind"]
            if kind == VERTEX:
                return SurfacePoint.vertex(ident(d["v"], "v"))
            if kind == EDGE:
                return SurfacePoint.edge(ident(d["a"], "a"), ident(d["b"], "b"), number(d["s"], "s"))
            if kind == FACE:
                verts, bary = d["verts"], d["bary"]
                if not isinstance(verts, list) or not isinstance(bary, list):
                    raise CurveError(f"point: 'verts' and 'bary' must be lists in {d!r:.120}")
                return SurfacePoint.face_point(
                    ident(d["f"], "f"), [ident(v, "verts") for v in verts], [number(x, "bary") for x in bary]
                )
        except (KeyError, TypeError) as e:
            raise CurveError(f"point: malformed surface point {d!r:.120} ({e})") from e
        raise CurveError(f"point: unknown kind {d.get('kind')!r:.40}; expected vertex, edge or face")


def point_faces(mesh, p):
    """Faces whose closed triangle contains surface point ``p`` (a frozenset, memoised per mesh)."""
    if p.kind == FACE:
        return frozenset((p.face,))
    memo = mesh._cache.setdefault("point_faces", {})
    key = p.verts
    hit = memo.get(key)
    if hit is None:
        if p.kind == VERTEX:
            hit = frozenset(mesh.vertex_faces(p.verts[0]).tolist())
        else:
            e = mesh.edge_id(*p.verts)
            hit = frozenset(int(f) for f in mesh.edge_faces[e] if f >= 0) if e >= 0 else frozenset()
        memo[key] = hit
    return hit


class SurfaceCurve:
    """An ordered, validated sequence of surface points on one mesh.

    Parameters
    ----------
    mesh : Mesh
        The mesh the curve lives on.
    points : sequence of SurfacePoint
        At least two points; consecutive points must differ and lie in a common closed triangle.
    closed : bool, optional
        Whether the last point connects back to the first (do not repeat the first point).
    picks : sequence of int, optional
        Indices of the points that are user picks (control vertices); :func:`dijkstra_curve` sets them and
        ``pinned="picks"`` of the smoother keeps them fixed. Carried through :meth:`to_json`.

    Raises
    ------
    CurveError
        A point references elements the mesh does not have, two consecutive points are equal, or the
        adjacency invariant fails (the message names the point indices).

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], [[0, 1, 3], [0, 3, 2]])
    >>> c = SurfaceCurve(m, [SurfacePoint.vertex(1), SurfacePoint.edge(0, 3, 0.5), SurfacePoint.vertex(2)])
    >>> round(c.length, 6)
    1.414214
    """

    def __init__(
        self,
        mesh: Mesh,
        points: Sequence[SurfacePoint],
        *,
        closed: bool = False,
        validate: bool = True,
        picks: Sequence[int] | None = None,
    ) -> None:
        self.mesh = mesh
        self.points = tuple(points)
        self.closed = bool(closed)
        self.picks = None
        if picks is not None:
            idx = [int(k) for k in picks]
            if any(k < 0 or k >= len(self.points) for k in idx):
                raise CurveError(f"picks: indices must lie in [0, {len(self.points)}), got {idx}")
            self.picks = tuple(idx)
        self.hairpins: dict[str, Any] | None = None  # set by dijkstra_curve: what it found and pruned
        if validate:
            self._validate()

    # ------------------------------------------------------------------------------------------
    def _validate(self):
        m = self.mesh
        pts = self.points
        if len(pts) < 2:
            raise CurveError(f"points: a surface curve needs at least 2 points, got {len(pts)}")
        if self.closed and len(pts) < 3:
            raise CurveError(f"points: a closed surface curve needs at least 3 points, got {len(pts)}")
        for i, p in enumerate(pts):
            if not isinstance(p, SurfacePoint):
                raise CurveError(f"points[{i}]: expected SurfacePoint, got {type(p).__name__}")
            if any(v < 0 or v >= m.n_vertices for v in p.verts):
                raise CurveError(f"points[{i}]: vertex ids {p.verts} out of range [0, {m.n_vertices})")
            if p.kind == VERTEX and not m.is_referenced[p.verts[0]]:
                raise CurveError(f"points[{i}]: vertex {p.verts[0]} belongs to no face")
            if p.kind == EDGE and m.edge_id(*p.verts) < 0:
                raise CurveError(f"points[{i}]: ({p.verts[0]}, {p.verts[1]}) is not an edge of this mesh")
            if p.kind == FACE:
                if not 0 <= p.face < m.n_faces or set(m.F[p.face].tolist()) != set(p.verts):
                    raise CurveError(f"points[{i}]: face {p.face} does not have vertices {p.verts}")
        n = len(pts)
        pairs = range(n if self.closed else n - 1)
        for i in pairs:
            j = (i + 1) % n
            if pts[i] == pts[j]:
                raise CurveError(f"points[{i}] and points[{j}]: consecutive points are identical")
            if not (point_faces(m, pts[i]) & point_faces(m, pts[j])):
                raise CurveError(
                    f"points[{i}] and points[{j}]: not in a common triangle (adjacency invariant violated: "
                    f"{pts[i].to_dict()} -> {pts[j].to_dict()})"
                )

    # ------------------------------------------------------------------------------------------
    def __len__(self):
        return len(self.points)

    def __iter__(self):
        return iter(self.points)

    def __getitem__(self, i):
        return self.points[i]

    def __repr__(self):
        kinds = self.kind_counts()
        return f"SurfaceCurve(n_points={len(self)}, closed={self.closed}, kinds={kinds})"

    def kind_counts(self) -> dict[str, int]:
        out = {VERTEX: 0, EDGE: 0, FACE: 0}
        for p in self.points:
            out[p.kind] += 1
        return out

    @property
    def positions(self) -> np.ndarray:
        """(N, 3) float64 positions of the points (the closing point is not repeated)."""
        V = self.mesh.V
        out = np.empty((len(self.points), 3))
        for i, p in enumerate(self.points):
            if p.kind == VERTEX:
                out[i] = V[p.verts[0]]
            else:
                out[i] = np.asarray(p.weights) @ V[list(p.verts)]
        return out

    def polyline(self) -> np.ndarray:
        """(N', 3) positions as a 3D polyline; a closed curve repeats its first point at the end."""
        P = self.positions
        return np.vstack([P, P[:1]]) if self.closed else P

    @property
    def length(self) -> float:
        return float(np.linalg.norm(np.diff(self.polyline(), axis=0), axis=1).sum())

    def with_mesh(self, mesh: Mesh) -> SurfaceCurve:
        """The same surface points on another mesh with identical connectivity (e.g. moved vertices)."""
        return SurfaceCurve(mesh, self.points, closed=self.closed)

    # ------------------------------------------------------------------------------------------
    # export / import
    def to_json(self, path: str | os.PathLike[str] | None = None, **meta: Any) -> str:
        """Serialise as JSON (surface points plus positions for convenience); write to ``path`` if given."""
        doc = {
            "format": "meshlines.surface_curve/1",
            "closed": self.closed,
            "n_vertices": self.mesh.n_vertices,
            "n_faces": self.mesh.n_faces,
            "points": [p.to_dict() for p in self.points],
            "positions": self.positions.tolist(),
        }
        if self.picks is not None:
            doc["picks"] = list(self.picks)
        if meta:
            doc["meta"] = meta
        from ._json import dumps

        text = dumps(doc, indent=1)  # strict JSON: NaN in the metadata becomes null
        if path is not None:
            Path(path).write_text(text)
        return text

    @classmethod
    def from_json(cls, mesh: Mesh, source: str | os.PathLike[str]) -> SurfaceCurve:
        """Read a curve written by :meth:`to_json` (a path or a JSON string) onto ``mesh``."""
        text: Any = source
        where = "curve JSON"
        if isinstance(source, Path) or (isinstance(source, str) and not source.lstrip().startswith("{")):
            where = str(source)
            try:
                text = Path(source).read_text(encoding="utf-8")
            except UnicodeDecodeError as e:
                raise CurveError(f"{source}: not a UTF-8 text file ({e.reason} at byte {e.start})") from e
            except OSError as e:
                raise CurveError(f"{source}: cannot read curve file ({e.strerror or e})") from e
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise CurveError(f"{where}: not valid JSON ({e})") from e
        except RecursionError:
            raise CurveError(f"{where}: JSON nested too deeply to be a curve file") from None
        if not isinstance(doc, dict) or "points" not in doc:
            raise CurveError(f"{where}: missing 'points'")
        fmt = doc.get("format", "meshlines.surface_curve/1")  # files without it are read as version 1
        if fmt != "meshlines.surface_curve/1":
            raise CurveError(f"{where}: format {fmt!r:.60}; this meshlines reads 'meshlines.surface_curve/1'")
        if not isinstance(doc["points"], list):
            raise CurveError(f"{where}: 'points' must be a list of surface points")
        nv = doc.get("n_vertices")
        if nv is not None and nv != mesh.n_vertices:
            raise CurveError(
                f"curve JSON: written for a mesh with {nv} vertices, this mesh has {mesh.n_vertices}"
            )
        nf = doc.get("n_faces")  # written by to_json as well: same vertex count is not the same mesh
        if nf is not None and nf != mesh.n_faces:
            raise CurveError(f"curve JSON: written for a mesh with {nf} faces, this mesh has {mesh.n_faces}")
        try:
            pts = [SurfacePoint.from_dict(d) for d in doc["points"]]
        except CurveError as e:
            raise CurveError(f"{where}: {e}") from None
        picks = doc.get("picks")
        if picks is not None and (
            not isinstance(picks, list)
            or not all(isinstance(k, int) and not isinstance(k, bool) for k in picks)
        ):
            raise CurveError("curve JSON: 'picks' must be a list of integer point indices")
        return cls(mesh, pts, closed=bool(doc.get("closed", False)), picks=picks)

    def to_pyvista(self) -> Any:
        """This curve as a pyvista ``PolyData`` polyline (see :func:`meshlines.interop.curve_to_pyvista`)."""
        from .interop import curve_to_pyvista

        return curve_to_pyvista(self)

    def to_vtk(self, path: str | os.PathLike[str]) -> None:
        """Write the curve as a legacy ASCII VTK polyline (no VTK installation needed)."""
        P = self.positions
        n = len(P)
        idx = list(range(n)) + ([0] if self.closed else [])
        lines = ["# vtk DataFile Version 3.0", "meshlines surface curve", "ASCII", "DATASET POLYDATA"]
        lines.append(f"POINTS {n} double")
        lines += [f"{x:.17g} {y:.17g} {z:.17g}" for x, y, z in P]
        lines.append(f"LINES 1 {len(idx) + 1}")
        lines.append(" ".join(str(i) for i in [len(idx)] + idx))
        Path(path).write_text("\n".join(lines) + "\n")

    @staticmethod
    def read_vtk_polyline(path: str | os.PathLike[str]) -> tuple[np.ndarray, bool]:
        """Read the positions of a polyline written by :meth:`to_vtk`; returns ``(P, closed)``."""
        try:
            toks = Path(path).read_text().split()
        except OSError as e:
            raise CurveError(f"{path}: cannot read ({e})") from e
        try:
            i = toks.index("POINTS")
            n = int(toks[i + 1])
            P = np.array(toks[i + 3 : i + 3 + 3 * n], dtype=float).reshape(n, 3)
            j = toks.index("LINES")
            cnt = int(toks[j + 3])
            idx = [int(t) for t in toks[j + 4 : j + 4 + cnt]]
        except (ValueError, IndexError) as e:
            raise CurveError(f"{path}: not a meshlines VTK polyline ({e})") from e
        closed = len(idx) > 1 and idx[0] == idx[-1]
        return P[idx[:-1] if closed else idx], closed
