"""A zoo of meshes that are not nice, run through every registered method and baseline.

For each zoo mesh the test first builds a strict :class:`~meshlines.Mesh`; if the kernel refuses it (a
``ValueError``/``MeshError`` naming the problem), it builds the least relaxed one a user could still construct
(``allow_degenerate=True``, then also ``allow_nonmanifold=True``) and gives that to the methods. Each smoother
gets a curve picked by Dijkstra through the zoo entry's control vertices (the control ids themselves when
Dijkstra refuses), each feature-line method the mesh alone. Every (method, mesh) pair must end in one of

* a clear refusal: ``skip()`` returns ``(True, reason)``, or ``run`` raises a ``ValueError`` (``MeshError``,
  ``CurveError``, ``LineSetError`` ...) with a message;
* a valid output: a smoother's curve re-validates as a :class:`~meshlines.SurfaceCurve` on the mesh (adjacency
  invariant), has finite positions and finite K, and an open curve keeps its end points; a line set validates
  against the mesh and has finite positions and strengths.

Anything else (another exception, a warning, NaN or inf, a curve off the mesh, a hang) is a finding. When a
method's ``skip()`` declines, ``run`` is called anyway and must still end in one of the two outcomes.

Set ``MESHLINES_ZOO_REPORT=<file.md>`` to write the (method, mesh) outcome table recorded in RELIABILITY.md.
"""

from __future__ import annotations

import os
import signal
import warnings
from pathlib import Path

import numpy as np
import pytest

from meshlines import CurveError, Mesh, MeshError, SurfaceCurve, registry
from meshlines.initial_curves import dijkstra_curve

try:  # the feature-line methods register through their own module until meshlines.methods wires them in
    from meshlines.methods._lines_registry import register_all as _register_lines

    _register_lines()
except ImportError:  # pragma: no cover - older trees without feature lines
    pass

CALL_BUDGET = 60.0  # seconds per (method, mesh) call before it counts as a hang
OUTCOMES = {}  # (mesh, method) -> short text, filled by the tests, written by the report test


# ------------------------------------------------------------------------------------------------------------
# zoo builders: each returns (V, F, control_vertices, note)


def _grid(n=8, *, height=0.15, scale=1.0, offset=0.0):
    k = n + 1
    ii, jj = np.meshgrid(np.arange(k), np.arange(k), indexing="xy")
    x, y = ii.ravel() / n, jj.ravel() / n
    V = np.c_[x, y, height * np.sin(3 * x) * np.cos(2 * y)]
    F = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = j * k + i, j * k + i + 1, (j + 1) * k + i, (j + 1) * k + i + 1
            F += [(a, b, d), (a, d, c)]
    return V * scale + offset, np.asarray(F, dtype=np.int64)


def _gv(i, j, n=8):
    return j * (n + 1) + i


ZIGZAG = [_gv(1, 1), _gv(4, 2), _gv(3, 5), _gv(7, 6)]


def clean_grid():
    V, F = _grid()
    return V, F, ZIGZAG, "reference: a nice wavy 9x9 grid"


def nonmanifold_edge():
    V, F = _grid()
    a, b = _gv(4, 4), _gv(5, 5)  # an interior diagonal edge
    V = np.vstack([V, 0.5 * (V[a] + V[b]) + [0.0, 0.0, 0.4]])
    F = np.vstack([F, [a, b, len(V) - 1]])  # a fin: the edge (a, b) is in three faces
    return V, F, [_gv(1, 1), a, b, _gv(7, 6)], "interior edge shared by three faces (a fin)"


def nonmanifold_vertex_two_cones():
    m = 8
    t = 2 * np.pi * np.arange(m) / m
    ring = np.c_[np.cos(t), np.sin(t), np.ones(m)]
    V = np.vstack([[0.0, 0.0, 0.0], ring, ring * [1, 1, -1]])
    F = [(0, 1 + i, 1 + (i + 1) % m) for i in range(m)]
    F += [(0, 1 + m + (i + 1) % m, 1 + m + i) for i in range(m)]
    return V, np.asarray(F), [1, 0, 1 + m + 4], "two cones touching at their apex (one vertex, two fans)"


def boundary_annulus():
    V, F = _grid()
    k = 9
    hole = {(i, j) for i in (3, 4) for j in (3, 4)}
    keep = [f for f in range(len(F)) if (int(F[f, 0] % k), int(F[f, 0] // k)) not in hole]
    F = F[keep]
    used = np.unique(F)  # drop the vertex left inside the hole (unreferenced vertices have their own entry)
    new_id = -np.ones(len(V), dtype=np.int64)
    new_id[used] = np.arange(used.size)
    ctrl = [_gv(1, 1), _gv(3, 3), _gv(5, 3), _gv(5, 5), _gv(7, 7)]  # along the hole's boundary
    note = "grid with a square hole: two boundary loops, curve along the inner one"
    return V[used], new_id[F], [int(new_id[c]) for c in ctrl], note


def two_components():
    V1, F1 = _grid()
    V2, F2 = _grid(height=-0.1, offset=np.array([2.0, 0.0, 0.0]))
    n1 = len(V1)
    ctrl = [n1 + c for c in ZIGZAG]  # the curve lives on the second component
    return np.vstack([V1, V2]), np.vstack([F1, F2 + n1]), ctrl, "two disjoint grids, curve on the second"


def degenerate_triangle():
    V, F = _grid()
    a, b, d = _gv(4, 4), _gv(5, 4), _gv(5, 5)  # face (a, b, d) of the grid
    V = V.copy()
    V[b] = 0.5 * (V[a] + V[d])  # b on the segment a-d: the face has zero area
    return V, F, [_gv(1, 1), b, _gv(7, 6)], "one zero-area face (a vertex moved onto the opposite edge)"


def needle_triangles():
    V, F = _grid()
    V = V.copy()
    col = np.arange(len(V)) % 9
    V[col == 5, 0] = V[col == 4, 0] + 1e-7  # column 5 almost on column 4: a strip of needles
    return V, F, ZIGZAG, "a column of needle triangles (width 1e-7 against edge length 0.125)"


def duplicated_vertices():
    V, F = _grid()
    k = 9
    col = 4
    dup = {}
    V = list(map(tuple, V))
    for j in range(2, 7):  # rows 2..6 of column 4 duplicated; the crack tips (rows 1, 7) stay shared
        dup[_gv(col, j)] = len(V)
        V.append(V[_gv(col, j)])
    F = F.copy()
    for f in range(len(F)):
        tri = F[f]
        centre_x = np.mean([int(v % k) for v in tri])
        if centre_x > col:  # faces right of the column use the copies
            F[f] = [dup.get(int(v), int(v)) for v in tri]
    note = "a slit: 5 vertices duplicated (same position, different ids)"
    return np.asarray(V), F, [_gv(2, 4), _gv(6, 4), _gv(6, 6)], note


def unreferenced_vertices():
    V, F = _grid()
    head = np.array([[0.5, 0.5, 0.0], [100.0, -3.0, 7.0]])  # ids 0 and 1: inside the grid and far away
    tail = np.array([[0.5, 0.5, 0.0], [0.25, 0.75, 5.0]])
    ctrl = [c + 2 for c in ZIGZAG]
    return np.vstack([head, V, tail]), F + 2, ctrl, "4 unreferenced vertices: ids 0, 1 and the last two"


def flipped_face():
    V, F = _grid()
    F = F.copy()
    f = 2 * (3 * 8 + 3)  # a face around the middle of the grid
    F[f] = F[f, ::-1]
    return V, F, [_gv(1, 1), int(F[f, 0]), _gv(7, 6)], "one face with reversed orientation"


def tiny_triangle():
    V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    return V, np.array([[0, 1, 2]]), [0, 1, 2], "a single triangle"


def tiny_tetrahedron():
    V = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
    F = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    return V, F, [0, 1, 2], "a tetrahedron (4 vertices, closed)"


def huge_coordinates():
    V, F = _grid(scale=1e9, offset=1e12)
    return V, F, ZIGZAG, "the grid scaled by 1e9 and moved to 1e12"


def overflow_coordinates():
    V, F = _grid(scale=1e160)
    return V, F, ZIGZAG, "the grid scaled by 1e160 (squared lengths overflow float64)"


def tiny_coordinates():
    V, F = _grid(scale=1e-160)
    return V, F, ZIGZAG, "the grid scaled by 1e-160 (squared lengths underflow float64)"


def nan_vertex():
    V, F = _grid()
    V = V.copy()
    V[_gv(4, 4), 2] = np.nan
    return V, F, ZIGZAG, "one vertex with a NaN coordinate"


ZOO = {
    f.__name__: f
    for f in (
        clean_grid, nonmanifold_edge, nonmanifold_vertex_two_cones, boundary_annulus, two_components,
        degenerate_triangle, needle_triangles, duplicated_vertices, unreferenced_vertices, flipped_face,
        tiny_triangle, tiny_tetrahedron, huge_coordinates, overflow_coordinates, tiny_coordinates, nan_vertex,
    )
}  # fmt: skip


# ------------------------------------------------------------------------------------------------------------
# running one method under the contract


class Finding(AssertionError):
    """A (method, mesh) outcome outside the contract."""


class CallHang(BaseException):
    pass


def _on_alarm(signum, frame):
    raise CallHang(f"no result within {CALL_BUDGET} s")


def _call(fn, *args, **kwargs):
    """``(value, None)`` or ``(None, exception)``; warnings are raised as errors, a hang is interrupted."""
    old = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, CALL_BUDGET)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            return fn(*args, **kwargs), None
    except CallHang as e:
        return None, e
    except Exception as e:  # classified by the caller
        return None, e
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _short(msg, n=110):
    msg = " ".join(str(msg).split()).replace("|", "/")
    return msg if len(msg) <= n else msg[: n - 1] + "…"


def _refusal(e):
    """Text for a clear refusal, or raise :class:`Finding` for anything else."""
    if isinstance(e, ValueError) and not isinstance(e, Warning) and str(e).strip():
        return f"refused: {type(e).__name__}: {_short(e)}"
    raise Finding(f"{type(e).__name__}: {e}") from e


def check_smoother_output(res, mesh, curve):
    out = getattr(res, "curve", None)
    if not isinstance(out, SurfaceCurve):
        raise Finding(f"result has no SurfaceCurve 'curve' (got {type(out).__name__})")
    same = out.mesh is mesh or (out.mesh.n_vertices == mesh.n_vertices and np.array_equal(out.mesh.F, mesh.F))
    if not same:
        raise Finding("the result curve lives on another mesh")
    try:
        again = SurfaceCurve(mesh, out.points, closed=out.closed)  # re-validates the adjacency invariant
    except CurveError as e:
        raise Finding(f"result curve is not a valid surface curve: {e}") from e
    P = again.positions
    if not np.all(np.isfinite(P)):
        raise Finding("result curve has non-finite positions")
    for name in ("K0", "K"):
        v = getattr(res, name, None)
        if v is not None and not np.isfinite(v):
            raise Finding(f"result {name} = {v!r} is not finite")
    if isinstance(curve, SurfaceCurve) and not curve.closed:
        if out.points[0] != curve.points[0] or out.points[-1] != curve.points[-1]:
            raise Finding("the open curve's end points moved")
    K0, K = getattr(res, "K0", None), getattr(res, "K", None)
    ratio = f", K/K0 {K / K0:.3g}" if K0 and K is not None else ""
    return f"ok: {len(out)} points{ratio}"


def check_lines_output(ls, mesh):
    from meshlines.lines import LineSet, LineSetError

    if not isinstance(ls, LineSet):
        raise Finding(f"expected a LineSet, got {type(ls).__name__}")
    try:
        ls.validate(mesh)
    except LineSetError as e:
        raise Finding(f"line set does not validate on the mesh: {e}") from e
    if not (np.all(np.isfinite(ls.positions)) and np.all(np.isfinite(ls.strength))):
        raise Finding("line set has non-finite positions or strengths")
    return f"ok: {len(ls)} segments"


def build_mesh(V, F, name):
    """``(mesh or None, note)``: the strict mesh, else the relaxed one, else None with the refusal.

    Raises :class:`Finding` when the kernel itself breaks the contract (e.g. warns or raises something other
    than a ``ValueError``)."""
    mesh, err = _call(Mesh, V, F, name=name)
    if err is None:
        return mesh, "strict Mesh accepted"
    strict = _refusal(err).replace("refused: ", "")
    for relax in ({"allow_degenerate": True}, {"allow_degenerate": True, "allow_nonmanifold": True}):
        mesh, err = _call(Mesh, V, F, name=name, **relax)
        if err is None:
            return mesh, f"strict Mesh refused ({strict}); used Mesh({', '.join(f'{k}=True' for k in relax)})"
        last = _refusal(err).replace("refused: ", "")
    return None, f"Mesh refused ({strict}); relaxed Mesh refused ({last})"


def run_entry(entry, mesh, curve, ctrl):
    """Outcome text of one registered entry on ``mesh``; raises :class:`Finding` outside the contract."""
    lines = entry.role == "lines"
    problem = {"mesh": mesh} if lines else {"mesh": mesh, "curve": curve if curve is not None else ctrl}
    skipped, err = _call(entry.skip, **problem)
    if err is not None:
        raise Finding(f"skip() raised {type(err).__name__}: {err}")
    skip, reason = skipped
    prefix = ""
    if skip:
        if not str(reason).strip():
            raise Finding("skip() declined without a reason")
        prefix = f"skip: {_short(reason)}; run anyway → "
    if lines:  # cheap: every configuration of the entry's parameter grid
        texts = []
        for params in registry.expand_grid(entry.parameters):
            res, err = _call(entry.run, mesh, **params)
            texts.append(_refusal(err) if err is not None else check_lines_output(res, mesh))
        if all(t.startswith("ok: ") for t in texts):
            counts = "/".join(t.split()[1] for t in texts)
            return prefix + f"ok: {counts} segments"
        return prefix + "; ".join(dict.fromkeys(texts))
    res, err = _call(entry.run, mesh, curve if curve is not None else list(ctrl))
    if err is not None:
        return prefix + _refusal(err)
    return prefix + check_smoother_output(res, mesh, curve)


def method_names():
    return [n for n in registry.available() if registry.get(n).role != "test"]


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs POSIX interval timers")
@pytest.mark.parametrize("zoo_name", list(ZOO))
def test_every_method_refuses_clearly_or_returns_valid_output(zoo_name):
    V, F, ctrl, note = ZOO[zoo_name]()
    OUTCOMES[(zoo_name, "(note)")] = note
    try:
        mesh, mesh_note = build_mesh(V, F, zoo_name)
    except Finding as e:
        OUTCOMES[(zoo_name, "(mesh)")] = f"FINDING: {_short(e, 200)}"
        raise
    OUTCOMES[(zoo_name, "(mesh)")] = mesh_note
    curve = None
    if mesh is not None:
        # the raw edge path (as recorded in RELIABILITY.md); pruning its retraced legs would warn
        curve, err = _call(dijkstra_curve, mesh, ctrl, hairpins="keep")
        if err is None:
            OUTCOMES[(zoo_name, "(curve)")] = f"Dijkstra curve of {len(curve)} points"
        else:
            curve = None
            OUTCOMES[(zoo_name, "(curve)")] = _refusal(err).replace("refused", "Dijkstra refused")
    findings = []
    for name in method_names():
        entry = registry.get(name)
        if mesh is None:
            OUTCOMES[(zoo_name, name)] = "mesh refused before the method"
            continue
        try:
            OUTCOMES[(zoo_name, name)] = run_entry(entry, mesh, curve, ctrl)
        except Finding as e:
            OUTCOMES[(zoo_name, name)] = f"FINDING: {_short(e, 200)}"
            findings.append(f"{name}: {e}")
    assert not findings, f"{zoo_name}: " + "\n".join(findings)


def test_clean_grid_gives_valid_output_for_every_method():
    """The reference mesh must not be refused: otherwise the zoo says nothing about the methods."""
    V, F, ctrl, _ = clean_grid()
    mesh = Mesh(V, F)
    curve = dijkstra_curve(mesh, ctrl, hairpins="keep")
    for name in method_names():
        outcome = run_entry(registry.get(name), mesh, curve, ctrl)
        assert outcome.startswith("ok"), f"{name}: {outcome}"


def test_nan_and_nonmanifold_meshes_are_refused_by_the_kernel():
    for fn, exc in ((nan_vertex, ValueError), (nonmanifold_edge, MeshError), (flipped_face, MeshError),
                    (nonmanifold_vertex_two_cones, MeshError), (degenerate_triangle, MeshError)):  # fmt: skip
        V, F, _, _ = fn()
        with pytest.raises(exc, match=r"\w"):
            Mesh(V, F)


def test_write_zoo_report():
    """Writes the outcome table when MESHLINES_ZOO_REPORT names a file (used to fill RELIABILITY.md)."""
    target = os.environ.get("MESHLINES_ZOO_REPORT")
    if not target:
        pytest.skip("set MESHLINES_ZOO_REPORT=<file.md> to write the zoo outcome table")
    methods = method_names()
    lines = ["| mesh | what | kernel | curve | " + " | ".join(f"`{m}`" for m in methods) + " |"]
    lines.append("|" + "---|" * (4 + len(methods)))
    for z in ZOO:
        if (z, "(mesh)") not in OUTCOMES:
            continue
        cells = [f"`{z}`", OUTCOMES[(z, "(note)")], OUTCOMES[(z, "(mesh)")]]
        cells.append(OUTCOMES.get((z, "(curve)"), "–"))
        cells += [OUTCOMES.get((z, m), "not run") for m in methods]
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    Path(target).write_text("\n".join(lines) + "\n", encoding="utf-8")
