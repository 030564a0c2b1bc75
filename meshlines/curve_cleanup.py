"""Clean-up of surface curves: zero-width hairpins and sub-tolerance segments.

A Dijkstra leg that runs back along the previous one, a smoother that leaves a retraced spur, a plane walk
that steps forward and back along one mesh edge: all leave *zero-width hairpins*, points where the curve
reverses onto itself. Such a point has discrete geodesic curvature |κ| = π, however smooth the rest of the
curve is, so it dominates K and makes the curve self-overlapping. Tiny segments (a pair of points closer
than round-off, e.g. an edge point 1e-16 away from a vertex) make the curvature at both ends ill-conditioned.

:func:`clean_curve` (on a :class:`~meshlines.SurfaceCurve`) and :func:`clean_points` (on a list of surface
points, for code that builds chains) remove both, repeatedly until none is left:

1. **duplicates**: consecutive identical surface points are merged;
2. **short segments**: of two consecutive points closer than ``tol``, one is removed when its two neighbours
   share a triangle; otherwise both are snapped to a common vertex within ``tol`` of them (a point is moved
   onto one of its own vertices, which keeps every triangle it was in);
3. **zero-width hairpins**: a point ``p`` whose neighbours ``a``, ``b`` lie on one ray from ``p`` (the 3D angle
   between ``a − p`` and ``b − p`` below ``angle_tol``; this includes ``a = b`` and back-and-forth points
   along one mesh edge) is removed; when ``a`` and ``b`` coincide, one of them goes too. A retraced spur
   ``… x, c1, c2, tip, c2, c1, y …`` therefore shrinks one point pair per pass to ``… x, y …``.

Every removal keeps the adjacency invariant (consecutive points share a closed triangle; it is checked before
each removal), so the result is again a valid curve on the same surface; the points of the result are points
of the input, except points snapped onto a vertex (at most ``tol`` away, listed in the report). The end points
of an open curve and the ``protected`` indices are never removed or moved; a hairpin at a protected point is
left in place and listed in :attr:`CleanupReport.kept`. Removing a hairpin tip never lengthens the curve
(``a → b`` replaces ``a → p → b`` with ``b`` on the segment ``p a``), and the removed tips carry |κ| = π each.

:func:`find_hairpins` and :func:`short_segments` only detect; :func:`sharp_points` lists points with
|κ| above a threshold (e.g. 0.9π), the test the baselines are checked with.

Examples
--------
>>> import numpy as np
>>> from meshlines import Mesh, SurfaceCurve, SurfacePoint
>>> n = 5
>>> x, y = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float))
>>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
>>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
>>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
>>> mesh = Mesh(V, F)
>>> spur = [0, 1, 2, 7, 12, 7, 2, 3, 4]  # along the first row with a spur up to vertex 12 and back
>>> c = SurfaceCurve(mesh, [SurfacePoint.vertex(v) for v in spur])
>>> clean, rep = clean_curve(c)
>>> [p.verts[0] for p in clean], rep.n_hairpins, rep.hairpins
([0, 1, 2, 3, 4], 2, (4, 3))
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .surface_curve import VERTEX, CurveError, SurfaceCurve, SurfacePoint, point_faces

__all__ = ["CleanupReport", "clean_curve", "clean_points", "find_hairpins", "short_segments", "sharp_points"]

#: default ``angle_tol``: the 3D angle (radians) below which a point's two segments count as overlapping
ANGLE_TOL = 1e-6
#: default ``tol`` in mean edge lengths: segments shorter than this are merged
REL_TOL = 1e-8


@dataclass(frozen=True)
class CleanupReport:
    """What :func:`clean_curve` / :func:`clean_points` changed.

    Indices refer to the *input* points. ``hairpins`` lists removed hairpin tips in the order they were
    removed (``hairpin_positions`` their 3D positions), ``short`` the points dropped or merged because of a
    segment shorter than ``tol`` (``short_positions``), ``duplicates`` the points dropped as consecutive
    duplicates, ``snapped`` the points moved onto a vertex, ``kept`` hairpins or short segments that could
    not be removed (at a protected point, or removing them would break the adjacency invariant), and
    ``index[k]`` the input index of output point ``k``.
    """

    hairpins: tuple = ()
    hairpin_positions: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    short: tuple = ()
    short_positions: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    duplicates: tuple = ()
    snapped: tuple = ()
    kept: tuple = ()
    index: tuple = ()
    n_input: int = 0

    @property
    def n_hairpins(self):
        return len(self.hairpins)

    @property
    def n_short(self):
        return len(self.short)

    @property
    def n_removed(self):
        return self.n_input - len(self.index)

    @property
    def changed(self):
        return self.n_removed > 0 or bool(self.snapped)

    def as_dict(self, *, max_list=32):
        """Plain numbers and short lists (for ``info`` dictionaries and JSON)."""
        return {
            "n_hairpins": self.n_hairpins,
            "hairpins": list(self.hairpins[:max_list]),
            "n_short": self.n_short,
            "short": list(self.short[:max_list]),
            "n_duplicates": len(self.duplicates),
            "n_snapped": len(self.snapped),
            "n_kept": len(self.kept),
            "kept": list(self.kept[:max_list]),
            "n_removed": self.n_removed,
        }


def _shares(mesh, p, q):
    return bool(point_faces(mesh, p) & point_faces(mesh, q))


def _tolerances(mesh, tol, angle_tol):
    if tol is None:
        tol = REL_TOL * float(mesh.mean_edge_length)
    tol = float(tol)
    if not math.isfinite(tol) or tol < 0:
        raise ValueError(f"tol: must be a finite length >= 0, got {tol!r}")
    angle_tol = float(angle_tol)
    if not math.isfinite(angle_tol) or not 0 <= angle_tol < math.pi / 2:
        raise ValueError(f"angle_tol: must be an angle in [0, pi/2) radians, got {angle_tol!r}")
    return tol, angle_tol


def _protected_set(protected, n, closed):
    out = set()
    if protected is not None:
        for i in protected:
            i = int(i)
            if not -n <= i < n:
                raise ValueError(f"protected: index {i} out of range for {n} points")
            out.add(i % n)
    if not closed and n:
        out.update((0, n - 1))
    return out


def _is_hairpin(X, i, a, b, cos_tol, tol):
    d1, d2 = X[a] - X[i], X[b] - X[i]
    l1, l2 = float(np.linalg.norm(d1)), float(np.linalg.norm(d2))
    if l1 <= tol or l2 <= tol:
        return False
    return float(d1 @ d2) >= cos_tol * l1 * l2


def clean_points(mesh, points, *, closed=False, tol=None, angle_tol=ANGLE_TOL, protected=None):
    """Remove zero-width hairpins, sub-tolerance segments and duplicates from a chain of surface points.

    Parameters
    ----------
    mesh : Mesh
    points : sequence of SurfacePoint
        A chain with the adjacency invariant (consecutive points share a closed triangle; consecutive
        duplicates are allowed and removed).
    closed : bool, optional
        The chain is a loop (the last point joins the first; do not repeat it).
    tol : float >= 0, optional
        Segments shorter than this (in mesh units) are merged; default ``1e-8`` mean edge lengths.
    angle_tol : float in [0, pi/2), optional
        Two segments at a point whose directions differ by less than this (radians) overlap: a hairpin.
    protected : iterable of int, optional
        Indices never removed or moved (picks the caller pins); the end points of an open chain always are.

    Returns
    -------
    (list of SurfacePoint, CleanupReport)
    """
    tol, angle_tol = _tolerances(mesh, tol, angle_tol)
    cos_tol = math.cos(angle_tol)
    pts = list(points)
    n0 = len(pts)
    if n0 == 0:
        raise CurveError("points: an empty chain")
    for k, p in enumerate(pts):
        if not isinstance(p, SurfacePoint):
            raise CurveError(f"points[{k}]: expected SurfacePoint, got {type(p).__name__}")
    prot = _protected_set(protected, n0, closed)
    V = mesh.V
    idx = list(range(n0))
    X = [p.position(V) for p in pts]
    hairpins, hp_pos, short, short_pos, dups, snapped, kept = [], [], [], [], [], [], set()

    def remove(k):
        del pts[k], idx[k], X[k]

    changed = True
    while changed and len(pts) > 1:
        changed = False
        # 1. consecutive duplicates (keep the protected one of a pair)
        k = 0
        while len(pts) > 1 and k < len(pts):
            j = k + 1
            if j == len(pts):
                if not closed:
                    break
                j = 0
            if pts[k] == pts[j]:
                drop = j if idx[j] not in prot else k
                if idx[drop] in prot:  # both protected: identical points, keep the first label
                    drop = j
                dups.append(idx[drop])
                remove(drop)
                changed = True
                continue
            k += 1
        n = len(pts)
        if n < 3:
            break
        # 2. segments shorter than tol
        k = 0
        while k < len(pts) and len(pts) >= 3:
            n = len(pts)
            j = k + 1
            if j == n:
                if not closed:
                    break
                j = 0
            if float(np.linalg.norm(X[j] - X[k])) > tol:
                k += 1
                continue
            done = False
            # try to drop the non-vertex one first (vertices are the canonical points), then the other
            order = sorted((j, k), key=lambda q: pts[q].kind == VERTEX)
            for q in order:
                if idx[q] in prot:
                    continue
                a, b = (q - 1) % n, (q + 1) % n
                if not closed and (q == 0 or q == n - 1):
                    continue
                if _shares(mesh, pts[a], pts[b]):
                    short.append(idx[q])
                    short_pos.append(X[q])
                    remove(q)
                    done = True
                    break
            if not done:  # snap both onto a common vertex within tol
                common = set(pts[k].verts) & set(pts[j].verts)
                for v in sorted(common):
                    xv = V[v]
                    if all(
                        float(np.linalg.norm(X[q] - xv)) <= tol
                        and (idx[q] not in prot or pts[q].kind == VERTEX)
                        for q in (k, j)
                    ):
                        for q in (k, j):
                            if pts[q].kind != VERTEX:
                                snapped.append(idx[q])
                                pts[q] = SurfacePoint.vertex(v)
                                X[q] = xv.astype(float)
                        done = True  # now duplicates: merged in step 1 of the next pass
                        break
            if done:
                changed = True
                if pts[k] == pts[(k + 1) % len(pts)]:
                    break  # let step 1 merge them
                continue
            kept.add(idx[k])
            k += 1
        # 3. zero-width hairpins
        k = 0
        while len(pts) >= 3 and k < len(pts):
            n = len(pts)
            if not closed and (k == 0 or k == n - 1):
                k += 1
                continue
            a, b = (k - 1) % n, (k + 1) % n
            if a == b or not _is_hairpin(X, k, a, b, cos_tol, tol):
                k += 1
                continue
            if idx[k] in prot:
                kept.add(idx[k])
                k += 1
                continue
            if pts[a] == pts[b] or float(np.linalg.norm(X[a] - X[b])) <= tol:
                # a, tip, a: the tip and one copy of a go (a copy that is not an end point or protected)
                cands = [q for q in (b, a) if idx[q] not in prot]
                done = False
                for q in cands:
                    # removing the tip and q leaves the neighbour of q beyond it joined to the other copy
                    other = a if q == b else b
                    beyond = (q + 1) % n if q == b else (q - 1) % n
                    if pts[a] == pts[b] or _shares(mesh, pts[other], pts[beyond]):
                        hairpins.append(idx[k])
                        hp_pos.append(X[k])
                        dups.append(idx[q])
                        for r in sorted((k, q), reverse=True):
                            remove(r)
                        done = True
                        break
                if not done:
                    kept.add(idx[k])
                    k += 1
                    continue
            elif _shares(mesh, pts[a], pts[b]):
                hairpins.append(idx[k])
                hp_pos.append(X[k])
                remove(k)
            else:
                kept.add(idx[k])
                k += 1
                continue
            changed = True
            k = max(k - 1, 0)
    kept_now = tuple(sorted(i for i in kept if i in set(idx)))
    report = CleanupReport(
        hairpins=tuple(hairpins),
        hairpin_positions=np.array(hp_pos, dtype=float).reshape(-1, 3),
        short=tuple(short),
        short_positions=np.array(short_pos, dtype=float).reshape(-1, 3),
        duplicates=tuple(dups),
        snapped=tuple(snapped),
        kept=kept_now,
        index=tuple(idx),
        n_input=n0,
    )
    return pts, report


def clean_curve(curve, *, tol=None, angle_tol=ANGLE_TOL, protected=None):
    """:func:`clean_points` on a :class:`~meshlines.SurfaceCurve`: the cleaned curve and the report.

    Parameters
    ----------
    curve : SurfaceCurve
    tol, angle_tol, protected
        See :func:`clean_points`.

    Returns
    -------
    (SurfaceCurve, CleanupReport)
        The curve itself (the same object) when nothing changed.

    Raises
    ------
    CurveError
        If a closed curve collapses to fewer than 3 points (a loop that only retraces itself) or an open
        one to fewer than 2.
    """
    if not isinstance(curve, SurfaceCurve):
        raise TypeError(f"curve: expected a SurfaceCurve, got {type(curve).__name__}")
    pts, rep = clean_points(
        curve.mesh, curve.points, closed=curve.closed, tol=tol, angle_tol=angle_tol, protected=protected
    )
    if not rep.changed:
        return curve, rep
    need = 3 if curve.closed else 2
    if len(pts) < need:
        raise CurveError(
            f"curve: the {'closed ' if curve.closed else ''}curve collapsed to {len(pts)} point(s) when its "
            f"{rep.n_hairpins} zero-width hairpin(s) were removed (it only retraces itself)"
        )
    return SurfaceCurve(curve.mesh, pts, closed=curve.closed), rep


def find_hairpins(curve, *, tol=None, angle_tol=ANGLE_TOL):
    """Indices of the zero-width hairpins of ``curve`` (points whose two segments overlap), as an array."""
    tol, angle_tol = _tolerances(curve.mesh, tol, angle_tol)
    X = curve.positions
    n = len(X)
    if n < 3:
        return np.empty(0, dtype=np.int64)
    rng = np.arange(n) if curve.closed else np.arange(1, n - 1)
    d1 = X[(rng - 1) % n] - X[rng]
    d2 = X[(rng + 1) % n] - X[rng]
    l1, l2 = np.linalg.norm(d1, axis=1), np.linalg.norm(d2, axis=1)
    ok = (l1 > tol) & (l2 > tol)
    dots = np.einsum("ij,ij->i", d1, d2)
    hit = ok & (dots >= math.cos(angle_tol) * l1 * l2)
    if curve.closed and n == 3:
        hit &= False
    return rng[hit]


def short_segments(curve, *, tol=None):
    """Indices ``i`` of the segments ``(i, i + 1)`` (cyclically for a closed curve) shorter than ``tol``
    (default ``1e-8`` mean edge lengths)."""
    tol, _ = _tolerances(curve.mesh, tol, ANGLE_TOL)
    L = np.linalg.norm(np.diff(curve.polyline(), axis=0), axis=1)
    return np.flatnonzero(L <= tol)


def sharp_points(curve, *, min_turn=0.9 * math.pi):
    """Indices of the points whose discrete geodesic curvature has |κ| > ``min_turn`` (radians)."""
    from .geometry import geodesic_curvatures

    return np.flatnonzero(np.abs(geodesic_curvatures(curve)) > float(min_turn))
