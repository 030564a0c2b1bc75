"""Crease lines: mesh edges with a large dihedral angle (``docs/feature-lines.md`` §4.2, dissertation 4.2.2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from meshlines._validation import check_choice, check_in_range
from meshlines.lines import LineSet, mesh_edge_lines
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

__all__ = ["crease_lines", "dihedral_angles", "CreaseLines"]

_KINDS = ("all", "convex", "concave")
_CHUNK = 1 << 18  # edges per chunk of the dihedral angles (bounded temporaries, the same numbers)


def dihedral_angles(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Angle between the two face normals of every interior edge, and its convexity.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    angle : (ne,) ndarray of float
        ``arccos(N_f1·N_f2)`` in degrees, in ``[0, 180]``; NaN on boundary edges (one face only). Zero means
        the two faces are coplanar (this is 180° minus the interior dihedral angle).
    convex : (ne,) ndarray of bool
        True where the surface bends away from the normals across the edge (the vertex of the second face
        opposite the edge lies below the plane of the first face, i.e. on the side opposite its normal).

    Examples
    --------
    >>> from meshlines import Mesh
    >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> angle, convex = dihedral_angles(m)  # a tetrahedron: every edge is convex
    >>> bool(np.all(convex)), round(float(angle[m.edge_id(0, 1)]), 6)
    (True, 90.0)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    ef = mesh.edge_faces
    E = mesh.edges
    N = mesh.face_normals
    V, F = mesh.V, mesh.F
    angle = np.full(E.shape[0], np.nan)
    convex = np.zeros(E.shape[0], dtype=bool)
    for s in range(0, E.shape[0], _CHUNK):  # in chunks of edges: the same numbers, bounded temporaries
        efc, Ec = ef[s : s + _CHUNK], E[s : s + _CHUNK]
        inner = (efc >= 0).all(axis=1)
        f0, f1 = efc[inner, 0], efc[inner, 1]
        c = np.clip(np.einsum("ij,ij->i", N[f0], N[f1]), -1.0, 1.0)
        angle[s : s + _CHUNK][inner] = np.degrees(np.arccos(c))
        # the vertex of f1 that is not on the edge
        F1 = F[f1]
        a, b = Ec[inner, 0], Ec[inner, 1]
        opp = F1[np.arange(F1.shape[0]), np.argmax((F1 != a[:, None]) & (F1 != b[:, None]), axis=1)]
        height = np.einsum("ij,ij->i", N[f0], V[opp] - V[a])
        convex[s : s + _CHUNK][inner] = height < 0
    return angle, convex


def crease_lines(mesh: Mesh, *, angle: float = 30.0, kind: str = "all") -> LineSet:
    """Crease lines: the mesh edges whose dihedral angle exceeds ``angle`` degrees.

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with consistently oriented faces.
    angle : float, optional
        Threshold τ in degrees, in ``[0, 180)`` (default 30°, VTK's feature angle). An edge is a crease iff
        the angle between its two face normals exceeds it, ``angle(N_f1, N_f2) > τ``, i.e.
        ``⟨N_f1, N_f2⟩ < cos τ`` (docs/feature-lines.md §4.2: the dissertation's ``⟨n_i, n_j⟩ > τ′`` read with ``τ′ =
        cos τ``
        and the inequality reversed).
    kind : {'all', 'convex', 'concave'}, optional
        Keep all creases (default) or only convex / concave ones (see :func:`dihedral_angles`).

    Returns
    -------
    LineSet
        One segment per crease edge between its two vertices, attributed to the edge's first face, label
        ``"crease"``; strength = the angle between the face normals in degrees (both end points).

    Notes
    -----
    View-independent and first order (face normals only). Boundary edges have no dihedral angle and are never
    creases. There is no further filtering: the test is purely local (docs/feature-lines.md §4.2 summary).

    References
    ----------
    .. [1] K. Lawonn, Illustrative Visualization of Medical Data Sets, dissertation, Magdeburg 2014,
       Sec. 4.2.2.

    Examples
    --------
    >>> from meshlines import Mesh
    >>> V = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    >>> F = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
    ...      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    >>> ls = crease_lines(Mesh(V, F), angle=45.0)  # the unit cube: its 12 edges, not the diagonals
    >>> len(ls), sorted(set(ls.strength.ravel().round(9).tolist()))
    (12, [90.0])
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    tau = check_in_range(angle, 0.0, 180.0, name="angle", hi_open=True)
    check_choice(kind, _KINDS, name="kind")
    ang, convex = dihedral_angles(mesh)
    keep = np.nan_to_num(ang, nan=-1.0) > tau
    if kind == "convex":
        keep &= convex
    elif kind == "concave":
        keep &= ~convex
    ids = np.flatnonzero(keep)
    meta = {"method": "crease_lines", "params": {"angle": tau, "kind": kind}}
    if not ids.size:
        return LineSet.empty(mesh, ("crease",), meta=meta)
    return mesh_edge_lines(mesh, ids, strength=ang[ids], label="crease", meta=meta)


class CreaseLines(_Entry):
    """Registry entry ``crease_lines`` (:func:`crease_lines`)."""

    name = "crease_lines"
    role = "lines"
    description = "Crease lines: mesh edges whose normals differ by more than an angle (dissertation 4.2.2)"
    parameters = {"angle": [20.0, 30.0, 45.0]}
    defaults = {"angle": 30.0, "kind": "all"}

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return crease_lines(mesh, **self.check_params(params))
