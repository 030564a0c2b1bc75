"""Conformance checks for registry entries: the same checks the built-in methods pass, for plugin authors.

A package that registers its own feature-line method or curve smoother runs, in its own tests::

    from meshlines.testing import conformance

    def test_my_lines_method_conforms():
        conformance.check_lines_method("my_lines")          # a registered name or the Entry class

    def test_my_smoother_conforms():
        conformance.check_smoother("my_smoother")

Each check raises :class:`ConformanceError` (an ``AssertionError``, so pytest shows it as a failed
assertion) naming the entry, the mesh and the rule broken, and returns the number of runs it checked.

Feature-line methods (role ``"lines"``, :func:`check_lines_method`): on a closed ellipsoid and an open cubic
graph (:func:`lines_test_meshes`), for every combination of the entry's ``parameters`` grid, ``run(mesh,
**params)`` returns a :class:`~meshlines.lines.LineSet` of the mesh's size whose positions and strengths are
finite, whose type labels are non-empty strings, whose every end point lies in its segment's face (edge
points on mesh edges) at the stored position, which survives a JSON round trip, and which is identical when
run again and on a fresh copy of the mesh; an unknown parameter raises ``ValueError``.

Smoothers (role ``"smoother"``, :func:`check_smoother`): on a noisy height field and on an icosphere (open
curve and closed loop, :func:`smoother_test_problems`), ``run(mesh, curve)`` returns an object whose
``curve`` is a valid :class:`~meshlines.SurfaceCurve` on the same mesh, open or closed as the input, with the
end points of an open curve kept and finite positions; ``K`` and ``K0`` when present equal the total
geodesic curvature of the result and of the input; a second run gives the same points; an unknown parameter
and a curve of another mesh raise ``ValueError``.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

__all__ = [
    "ConformanceError",
    "check_lines_method",
    "check_line_set",
    "check_smoother",
    "check_smoother_result",
    "lines_test_meshes",
    "smoother_test_problems",
]


class ConformanceError(AssertionError):
    """An entry breaks a rule of the common interface; the message names the entry, the case and the rule."""


def _entry(entry_or_name: Any) -> Any:
    from . import registry

    if isinstance(entry_or_name, str):
        return registry.get(entry_or_name)
    if isinstance(entry_or_name, type) and issubclass(entry_or_name, registry.Entry):
        return entry_or_name()
    if isinstance(entry_or_name, registry.Entry):
        return entry_or_name
    raise TypeError(f"entry: expected a registered name or an Entry, got {type(entry_or_name).__name__}")


def _require(ok: bool, where: str, rule: str) -> None:
    if not ok:
        raise ConformanceError(f"{where}: {rule}")


# ------------------------------------------------------------------------------------------------------------
# feature-line methods


def lines_test_meshes() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``{name: (V, F)}``: a closed ellipsoid (320 faces) and an open cubic graph with a boundary."""
    from . import datasets_gen as dg

    e = dg.ellipsoid(1.5, 1.0, 0.7, resolution=2)
    g = dg.polynomial_graph([0.4, 0.1, -0.3, 0.3, 0.2, -0.1, 0.25], n=9)
    return {"ellipsoid": (e.V, e.F), "graph": (g.V, g.F)}


def check_line_set(ls: Any, mesh: Any, *, where: str = "line set") -> None:
    """Check one :class:`~meshlines.lines.LineSet` against ``mesh`` (see the module notes)."""
    from .lines import LineSet
    from .surface_curve import SurfacePoint

    _require(isinstance(ls, LineSet), where, f"run() must return a LineSet, got {type(ls).__name__}")
    _require(
        ls.n_vertices == mesh.n_vertices and ls.n_faces == mesh.n_faces, where, "LineSet of another mesh"
    )
    _require(bool(np.all(np.isfinite(ls.positions))), where, "positions must be finite")
    _require(bool(np.all(np.isfinite(ls.strength))), where, "strengths must be finite")
    _require(
        bool(ls.type_names) and all(isinstance(t, str) and t for t in ls.type_names),
        where,
        "type_names must be non-empty strings",
    )
    try:
        ls.validate(mesh)
    except ValueError as e:
        raise ConformanceError(
            f"{where}: faces, barycentrics and positions disagree with the mesh ({e})"
        ) from e
    F = mesh.F
    for i in range(len(ls)):
        seg = ls.segment(i)
        for p, P in ((seg.p, ls.positions[i, 0]), (seg.q, ls.positions[i, 1])):
            _require(isinstance(p, SurfacePoint), where, f"segment {i}: end points must be SurfacePoints")
            _require(
                set(p.verts) <= set(F[seg.face].tolist()), where, f"segment {i}: a point outside its face"
            )
            if p.kind == "edge":
                _require(mesh.edge_id(*p.verts) >= 0, where, f"segment {i}: an edge point on a non-edge")
            _require(
                bool(np.allclose(p.position(mesh.V), P, atol=1e-12)), where, f"segment {i}: stored position"
            )
    ls.polylines()
    back = LineSet.from_json(ls.to_json(), mesh=mesh)
    _require(bool(np.array_equal(back.positions, ls.positions)), where, "JSON round trip changes positions")


def _same_lines(a, b):
    return (
        a.type_names == b.type_names
        and np.array_equal(a.faces, b.faces)
        and np.array_equal(a.bary, b.bary)
        and np.array_equal(a.strength, b.strength)
        and np.array_equal(a.types, b.types)
    )


def check_lines_method(
    entry: Any,
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    *,
    on_skip: Callable[[str, str], None] | None = None,
) -> int:
    """Run the conformance checks of a feature-line method.

    Parameters
    ----------
    entry : str, Entry subclass or Entry
        The registered name, or the entry itself (it need not be registered).
    meshes : dict, optional
        ``{name: (V, F)}`` to test on (default :func:`lines_test_meshes`).
    on_skip : callable, optional
        Called as ``on_skip(mesh_name, reason)`` when the entry declines a mesh (``entry.skip``); default:
        the mesh is passed over silently.

    Returns
    -------
    int
        The number of (mesh, parameters) runs checked.

    Raises
    ------
    ConformanceError
        On the first broken rule.
    """
    from . import registry
    from .mesh import Mesh

    e = _entry(entry)
    _require(
        getattr(e, "role", None) == "lines", e.name, f"role must be 'lines', got {getattr(e, 'role', None)!r}"
    )
    _require(set(e.parameters) <= set(e.defaults), e.name, "every grid parameter needs a default")
    runs = 0
    for mesh_name, (V, F) in (meshes or lines_test_meshes()).items():
        mesh = Mesh(V, F)
        skip, reason = e.skip(mesh=mesh)
        if skip:
            if on_skip is not None:
                on_skip(mesh_name, reason)
            continue
        for params in registry.expand_grid(e.parameters):
            where = f"{e.name}{params or ''} on {mesh_name}"
            ls = e.run(mesh, **params)
            check_line_set(ls, mesh, where=where)
            again = e.run(mesh, **params)
            fresh = e.run(Mesh(V, F), **params)
            _require(_same_lines(ls, again), where, "a second run on the same mesh gives other lines")
            _require(_same_lines(ls, fresh), where, "a run on a fresh copy of the mesh gives other lines")
            runs += 1
        try:
            e.run(mesh, no_such_parameter=1)
        except ValueError as err:
            _require("unknown parameter" in str(err), e.name, f"unknown parameters: say so, got {err}")
        else:
            raise ConformanceError(f"{e.name}: an unknown parameter must raise ValueError")
    return runs


# ------------------------------------------------------------------------------------------------------------
# smoothers


def smoother_test_problems() -> dict[str, tuple[Any, Any]]:
    """``{name: (mesh, curve)}``: a noisy height field (open curve), an icosphere (open curve and a loop)."""
    from .initial_curves import dijkstra_curve
    from .testing import height_field, icosphere

    mesh, k = height_field(12, seed=4, noise=0.25)
    sphere = icosphere(2)
    return {
        "noisy_grid": (mesh, dijkstra_curve(mesh, [2 * k + 1, 6 * k + 9, 11 * k + 3])),
        "sphere": (sphere, dijkstra_curve(sphere, [0, 5, 9])),
        "sphere_loop": (sphere, dijkstra_curve(sphere, [0, 5, 9, 3], closed=True)),
    }


def check_smoother_result(res: Any, mesh: Any, curve: Any, *, where: str = "result") -> None:
    """Check one smoother result for ``curve`` on ``mesh`` (see the module notes)."""
    from .geometry import total_geodesic_curvature
    from .surface_curve import SurfaceCurve

    out = getattr(res, "curve", None)
    if not isinstance(out, SurfaceCurve):
        raise ConformanceError(f"{where}: the result needs a .curve that is a SurfaceCurve")
    _require(out.mesh is mesh, where, "the result curve must lie on the input mesh")
    SurfaceCurve(mesh, out.points, closed=out.closed)  # a valid curve (raises CurveError otherwise)
    _require(out.closed == curve.closed, where, "the result must be closed exactly when the input is")
    if not curve.closed:
        _require(
            out.points[0] == curve.points[0] and out.points[-1] == curve.points[-1],
            where,
            "an open curve keeps its end points",
        )
    _require(bool(np.all(np.isfinite(out.positions))), where, "result positions must be finite")
    for attr, ref in (("K0", curve), ("K", out)):
        v = getattr(res, attr, None)
        if v is not None:
            _require(math.isfinite(v), where, f"{attr} must be finite")
            _require(
                math.isclose(v, total_geodesic_curvature(ref), rel_tol=1e-9, abs_tol=1e-12),
                where,
                f"{attr} must be the total geodesic curvature of the {'input' if attr == 'K0' else 'result'}",
            )


def check_smoother(
    entry: Any,
    problems: dict[str, tuple[Any, Any]] | None = None,
    *,
    expect_error: Callable[[str, Any, Any], type[BaseException] | None] | None = None,
    extra_checks: Callable[[Any, Any, Any, str], None] | None = None,
) -> int:
    """Run the conformance checks of a curve smoother.

    Parameters
    ----------
    entry : str, Entry subclass or Entry
        The registered name, or the entry itself.
    problems : dict, optional
        ``{name: (mesh, curve)}`` (default :func:`smoother_test_problems`).
    expect_error : callable, optional
        ``expect_error(problem_name, mesh, curve)`` returns an exception class the entry is documented to
        raise on that problem (e.g. a geodesic solver on a contractible loop), or ``None``.
    extra_checks : callable, optional
        ``extra_checks(result, mesh, curve, problem_name)``: the entry's own further checks of each result.

    Returns
    -------
    int
        The number of problems checked.
    """
    from .testing import icosphere

    e = _entry(entry)
    _require(getattr(e, "role", None) == "smoother", e.name, f"role must be 'smoother', got {e.role!r}")
    _require(set(e.parameters) <= set(e.defaults), e.name, "every grid parameter needs a default")
    runs = 0
    problems = problems or smoother_test_problems()
    for name, (mesh, curve) in problems.items():
        where = f"{e.name} on {name}"
        skip, reason = e.skip(mesh=mesh, curve=curve)
        _require(not skip, where, f"declines a plain manifold problem ({reason})")
        err = expect_error(name, mesh, curve) if expect_error else None
        if err is not None:
            try:
                e.run(mesh, curve)
            except err:
                continue
            raise ConformanceError(f"{where}: expected {err.__name__}")
        res = e.run(mesh, curve)
        check_smoother_result(res, mesh, curve, where=where)
        if extra_checks is not None:
            extra_checks(res, mesh, curve, name)
        again = e.run(mesh, curve)
        _require(again.curve.points == res.curve.points, where, "a second run gives another curve")
        runs += 1
    mesh, curve = next(iter(problems.values()))
    try:
        e.run(mesh, curve, no_such_parameter=1)
    except ValueError as err:
        _require("unknown parameter" in str(err), e.name, f"unknown parameters: say so, got {err}")
    else:
        raise ConformanceError(f"{e.name}: an unknown parameter must raise ValueError")
    try:
        e.run(icosphere(1), curve)
    except ValueError:
        pass
    else:
        raise ConformanceError(f"{e.name}: a curve of another mesh must raise ValueError")
    return runs
