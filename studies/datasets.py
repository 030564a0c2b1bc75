"""Dataset factories for studies: a small registry of functions that build ``(mesh, initial curve)`` problems.

A factory is called as ``factory(rng, **params)`` with a ``numpy.random.Generator`` seeded from the trial's
dataset seed (the same for every method of a repetition) and returns a :class:`Problem`. A factory that cannot
build its problem on this machine (a missing file, a missing optional package) raises :class:`SkipTrial`
with a reason; the trial is then recorded as ``skipped``.

Built-in factories
------------------
``wavy_grid``
    A tiny sine-wave height field on a regular grid with a zig-zag vertex path; needs only numpy and the core,
    so the study engine can be tested without the dataset generators.
``cubic_polynomial``
    The random cubic height fields of Table 1 (``docs/method.md`` §3.2–3.3), built by
    :mod:`meshlines.datasets_gen`: coefficients from U[−δ, δ], optional parametric and geometric noise, and a
    fixed initial vertex path.
``real_mesh``
    A mesh file from the shared real-mesh folder with a Dijkstra curve through given control vertices; skipped
    with a reason when the folder or the file is absent.

Factories of the paper's figures (``docs/method.md`` §1.3 and §3.4; used by the built-in studies
``convergence``, ``robustness``, ``benchmark-meshes``, ``anatomical``, ``spline-comparison`` and ``gallery``):

``cubic_curve``
    A cubic height field with a fixed zig-zag path or a Dijkstra curve through named, given or random control
    points, optionally on the 1-to-4 subdivided mesh with the same curve (Fig. 18) and with noise.
``benchmark_curve``
    A shared benchmark mesh (cow, fandisk) with a long open or closed curve through control vertices picked
    by farthest-point sampling from a seeded vertex (Fig. 21).
``anatomical_loop``
    A bone or vessel phantom, or a shared anatomical mesh, with an aneurysm-neck style closed curve (Fig. 22).
``fps_curve``
    A shared real mesh with the curve a user gets from farthest-point picks (``docs/method.md`` §3.5,
    seeded by ``fps_seed``) joined by
    :func:`~meshlines.initial_curves.dijkstra_curve`.

Register more with :func:`register_dataset`. Factories defined outside ``meshlines`` are imported by worker
processes from their module (or file), so they work with every executor.
"""

from __future__ import annotations

import inspect
import re
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

__all__ = [
    "Problem",
    "SkipTrial",
    "register_dataset",
    "get_dataset",
    "available_datasets",
    "build_dataset",
    "parameter_plane_folds",
    "ParameterFolds",
]

_FACTORIES = {}


class SkipTrial(Exception):
    """Raised by a dataset factory (or a method adapter) when a trial cannot run here; the message is the
    reason recorded with the ``skipped`` status."""


@dataclass
class Problem:
    """One smoothing problem: a mesh, the initial curve on it, and what is known about its scale.

    Attributes
    ----------
    mesh : meshlines.Mesh
        The (possibly noisy) mesh the method runs on.
    curve : meshlines.SurfaceCurve
        The initial curve on ``mesh``.
    h : float or None
        Grid spacing when the mesh is a regular grid (sets the Hausdorff sampling step to h / 20, as in
        ``docs/method.md`` §3.1); ``None`` otherwise.
    info : dict
        Small plain facts about the problem (numbers, strings) passed to the method's ``skip`` hook.
    data : dict
        Heavier objects the metrics need and the method does not see (e.g. the reference and clean meshes
        of a feature-line problem).
    """

    mesh: object
    curve: object
    h: float | None = None
    info: dict = field(default_factory=dict)
    data: dict = field(default_factory=dict)


def register_dataset(name, factory=None, *, replace=False):
    """Register a dataset factory ``factory(rng, **params) -> Problem`` under ``name``.

    Usable as a decorator (``@register_dataset("name")``) or as a call.

    Parameters
    ----------
    name : str
        Letters, digits, ``_`` and ``-``.
    factory : callable, optional
        The factory; omitted when used as a decorator.
    replace : bool, optional
        Allow replacing an existing factory of the same name.

    Returns
    -------
    callable
        The factory (or the decorator).

    Examples
    --------
    >>> from meshlines.studies import available_datasets
    >>> {"wavy_grid", "cubic_polynomial", "real_mesh"} <= set(available_datasets())
    True
    """
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_\-]+", name):
        raise ValueError(f"name: dataset generator names use letters, digits, '_' and '-', got {name!r}")

    def deco(fn):
        if not callable(fn):
            raise TypeError(f"factory: expected a callable, got {type(fn).__name__}")
        old = _FACTORIES.get(name)
        if old is not None and old is not fn and not replace:
            raise ValueError(f"name: dataset generator {name!r} is already registered by {old.__module__}")
        _FACTORIES[name] = fn
        return fn

    return deco if factory is None else deco(factory)


def available_datasets():
    """Sorted names of the registered dataset factories."""
    return sorted(_FACTORIES)


def get_dataset(name):
    """The factory registered as ``name`` (``ValueError`` listing the names if unknown)."""
    try:
        return _FACTORIES[name]
    except KeyError:
        raise ValueError(
            f"generator: unknown dataset generator {name!r}; available: {available_datasets()}"
        ) from None


def check_dataset_params(name, params):
    """Check ``params`` against the factory's keyword arguments; ``ValueError`` naming unknown ones."""
    fn = get_dataset(name)
    sig = inspect.signature(fn)
    if any(p.kind is p.VAR_KEYWORD for p in sig.parameters.values()):
        return
    known = [p for p in sig.parameters if p != "rng"]
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise ValueError(f"params: dataset generator {name!r} has no parameter(s) {unknown}; known: {known}")


def build_dataset(generator, params, *, rng=None):
    """Build the :class:`Problem` of dataset ``generator`` with ``params`` and a seed or generator ``rng``.

    Examples
    --------
    >>> p = build_dataset("wavy_grid", {"n": 9}, rng=0)
    >>> p.mesh.n_vertices, len(p.curve) >= 3, p.h
    (81, True, 0.125)
    """
    fn = get_dataset(generator)
    check_dataset_params(generator, params)
    problem = fn(np.random.default_rng(rng), **params)
    if not isinstance(problem, Problem):
        raise TypeError(
            f"generator {generator!r}: a dataset factory must return a Problem, got {type(problem).__name__}"
        )
    return problem


# ------------------------------------------------------------------------------------------------------------
# shared helpers


def _grid_faces(n):
    """Faces of an n x n vertex grid (index j*n + i), each quad split along (i, j)-(i+1, j+1), CCW from +z."""
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1))
    a = (j * n + i).ravel()
    F = np.empty((2 * a.size, 3), dtype=np.int64)
    F[0::2] = np.c_[a, a + 1, a + n + 1]
    F[1::2] = np.c_[a, a + n + 1, a + n]
    return F


_STEPS = {"h": (1, 0), "d": (1, 1)}
_PATTERNS = {"zigzag": "hhdd", "staircase": "hd"}


def _vertex_curve(mesh, path, *, closed=False):
    from meshlines import SurfaceCurve, SurfacePoint

    return SurfaceCurve(mesh, [SurfacePoint.vertex(int(v)) for v in path], closed=closed)


# ------------------------------------------------------------------------------------------------------------
# wavy_grid: no dependency beyond numpy and the core


def wavy_grid(rng, *, n=13, amplitude=0.1, frequency=1.0, jitter=0.05, curve="zigzag"):
    """A sine-wave height field over [0, 1]² on an ``n × n`` grid with a zig-zag vertex path.

    Parameters
    ----------
    rng : numpy.random.Generator
        Draws the two phases of the wave and the height jitter.
    n : int, optional
        Vertices per side (>= 7); spacing h = 1 / (n − 1).
    amplitude : float, optional
        Wave amplitude: z = amplitude · sin(2π f x + φ₁) · cos(2π f y + φ₂).
    frequency : float, optional
        Wave frequency f.
    jitter : float, optional
        Extra height noise U[−jitter·h, jitter·h] per vertex.
    curve : {'zigzag', 'staircase'}, optional
        Step pattern of the initial vertex path: (h h d d) or (h d) repeated, with h a +x edge and d the
        (+x, +y) diagonal, starting one vertex inside the left boundary.

    Returns
    -------
    Problem
    """
    from meshlines import Mesh
    from meshlines._validation import check_choice, check_in_range, check_int

    n = check_int(n, name="n", minimum=7)
    amplitude = check_in_range(amplitude, 0.0, None, name="amplitude")
    frequency = check_in_range(frequency, 0.0, None, name="frequency")
    jitter = check_in_range(jitter, 0.0, None, name="jitter")
    check_choice(curve, _PATTERNS, name="curve")
    h = 1.0 / (n - 1)
    t = np.arange(n) * h
    y, x = np.meshgrid(t, t, indexing="ij")
    x, y = x.ravel(), y.ravel()
    phi = rng.uniform(0.0, 2.0 * np.pi, size=2)
    z = amplitude * np.sin(2 * np.pi * frequency * x + phi[0]) * np.cos(2 * np.pi * frequency * y + phi[1])
    z = z + rng.uniform(-jitter * h, jitter * h, size=z.size)
    mesh = Mesh(np.c_[x, y, z], _grid_faces(n), name=f"wavy_grid{n}")
    pattern = _PATTERNS[curve]
    dx = sum(_STEPS[s][0] for s in pattern)
    dy = sum(_STEPS[s][1] for s in pattern)
    repeats = max(1, (n - 3) // dx)
    i, j = 1, max(1, (n - 1 - dy * repeats) // 2)
    path = [j * n + i]
    for s in pattern * repeats:
        i, j = i + _STEPS[s][0], j + _STEPS[s][1]
        path.append(j * n + i)
    return Problem(mesh, _vertex_curve(mesh, path), h=h, info={"n": n})


# ------------------------------------------------------------------------------------------------------------
# cubic_polynomial: thin adapter over meshlines.datasets_gen


def _datasets_gen():
    try:
        import meshlines.datasets_gen as dg
    except ImportError as e:  # pragma: no cover - part of the package, but reported clearly if broken
        raise ImportError(f"the cubic_polynomial dataset needs meshlines.datasets_gen ({e})") from e
    return dg


def cubic_polynomial(
    rng,
    *,
    delta=0.25,
    parametric_noise=0.0,
    geometric_noise=0.0,
    curve="hhdd9",
    n=41,
    fix_curve=False,
    noise_distribution="uniform",
    parametric_units="xy",
    curve_after_noise=0,
    retriangulate=False,
    folds="keep",
):
    """A random cubic height field with noise and a fixed initial vertex path (Table 1 protocol).

    Parameters
    ----------
    rng : numpy.random.Generator
        Draws the coefficients, then the parametric noise, then the geometric noise (in this order).
    delta : float, optional
        Coefficients A…G ~ U[−δ, δ].
    parametric_noise, geometric_noise : float, optional
        γ_p (x, y += U[−γ_p, γ_p], z re-evaluated on the graph) and γ_g (z += U[−γ_g, γ_g]); 0 = none.
    curve : str, optional
        Initial path variant of :func:`meshlines.datasets_gen.table1_initial_path` (default ``'hhdd9'``).
    n : int, optional
        Grid vertices per side (41 gives the spacing 0.05 of Table 1).
    fix_curve : bool, optional
        Keep the initial path's vertices out of the noise (the Fig. 19 protocol); Table 1 moves all vertices
        (``docs/method.md`` §3.2), the default.

    Other parameters
    ----------------
    The readings of the noise protocol below are kept for the Table 1 protocol study
    (``docs/reconstruction.md``, "Noise protocol"); the defaults are the source's wording.

    noise_distribution : {'uniform', 'gaussian'}, optional
        U[−γ, γ] per coordinate (default, "a range of [−γ, γ]") or N(0, γ²) for both kinds of noise.
    parametric_units : {'xy', 'unit_square'}, optional
        ``'xy'`` (default): γ_p in the units of x, y ∈ [−1, 1]. ``'unit_square'``: γ_p in a [0, 1]² parameter
        domain mapped onto [−1, 1]², so the jitter in x, y is 2·γ_p (γ_g stays in z units).
    curve_after_noise : int, optional
        0 (default): the initial curve is the fixed vertex path. k ≥ 1: the path is rebuilt *after* the noise
        as Dijkstra legs on the noisy mesh through every k-th vertex of the fixed path (and its last).
    retriangulate : bool, optional
        Triangulate the noisy (x, y) positions anew (Delaunay) after the parametric noise, as a mesh generator
        that triangulates the jittered samples would. Needs ``curve_after_noise >= 1`` (edges of the fixed path
        may vanish).
    folds : {'keep', 'resample'}, optional
        Faces folded over in the (x, y) plane by the parametric noise (possible only for γ_p > 0.0177 on the
        0.05 grid): ``'keep'`` (default) or ``'resample'``, which draws the parametric noise again (from the same
        generator, so it stays seeded) until no face within 2 edge hops of the path is folded (at most 100
        draws; ``info['noise_draws']`` records how many).

    Returns
    -------
    Problem
        ``h`` is the grid spacing. ``info`` has ``n``, ``coeffs`` and the fold counts of the parametric noise:
        ``folded_faces`` (faces turned over in the (x, y) parameter plane relative to the clean grid,
        :func:`parameter_plane_folds`) and ``folded_near_curve`` (those with a vertex within 2 edge hops of
        the initial path, the method's default allowable region); the metrics of the same names record them.
        The folded surfaces are kept as they are (the paper's protocol may have had them): on the Table 1
        settings only γ_p = 0.02 folds (about 14 faces per surface); at γ_p ≤ 0.01 on the 0.05 grid no vertex
        can cross the opposite edge of its triangles (2·γ_p·√2 < 0.05/√2).
    """
    from meshlines import Mesh
    from meshlines._validation import check_choice, check_int

    dg = _datasets_gen()
    check_choice(noise_distribution, dg.noise.NOISE_DISTRIBUTIONS, name="noise_distribution")
    check_choice(parametric_units, ("xy", "unit_square"), name="parametric_units")
    check_choice(folds, ("keep", "resample"), name="folds")
    curve_after_noise = check_int(curve_after_noise, name="curve_after_noise", minimum=0)
    if retriangulate and not curve_after_noise:
        raise ValueError(
            "retriangulate: a new triangulation may drop edges of the fixed path; set curve_after_noise >= 1"
        )
    if fix_curve and (retriangulate or curve_after_noise):
        raise ValueError(
            "fix_curve: keeps the fixed path's vertices; it cannot be combined with a rebuilt curve"
        )
    surface = dg.random_cubic_surface(delta, rng=rng, n=n)
    path = np.asarray(dg.table1_initial_path(curve, n=n), dtype=np.int64)
    fixed = path if fix_curve else None
    V = surface.V
    F = surface.F
    draws = 0
    if parametric_noise > 0:
        gp = parametric_noise * (2.0 if parametric_units == "unit_square" else 1.0)
        for attempt in range(1, 101):
            draws = attempt
            V = dg.parametric_noise(surface, gp, fixed=fixed, rng=rng, distribution=noise_distribution)
            if (
                folds == "keep"
                or not parameter_plane_folds(surface.V, V, F, curve_vertices=path).near_curve.size
            ):
                break
        else:
            raise ValueError(
                f"folds: 100 draws of parametric_noise={parametric_noise} all fold faces near the curve"
            )
        if retriangulate:
            F = _delaunay_faces(V)
    if geometric_noise > 0:
        V = dg.geometric_noise(V, geometric_noise, fixed=fixed, rng=rng, distribution=noise_distribution)
    mesh = Mesh(V, F, name=f"cubic{n}")
    # folds are measured against the clean grid's faces; a Delaunay triangulation of the noisy (x, y) has none
    if F is surface.F:
        fold = parameter_plane_folds(surface.V, V, F, curve_vertices=path, rings=2)
        n_fold, n_near = int(fold.faces.size), int(fold.near_curve.size)
    else:
        n_fold = n_near = 0
    info = {
        "n": n,
        "coeffs": [float(c) for c in surface.coeffs],
        "folded_faces": n_fold,
        "folded_near_curve": n_near,
    }
    if folds == "resample":
        info["noise_draws"] = draws
    if curve_after_noise:
        from meshlines.initial_curves import dijkstra_curve

        ctrl = [int(v) for v in path[::curve_after_noise]]
        if ctrl[-1] != int(path[-1]):
            ctrl.append(int(path[-1]))
        rebuilt = dijkstra_curve(mesh, ctrl)
        return Problem(mesh, rebuilt, h=float(surface.spacing), info=info)
    return Problem(mesh, _vertex_curve(mesh, path), h=float(surface.spacing), info=info)


def _delaunay_faces(V):
    """Delaunay triangulation of the (x, y) positions of ``V``, every face counter-clockwise seen from +z."""
    from scipy.spatial import Delaunay

    F = Delaunay(V[:, :2]).simplices.astype(np.int64)
    a, b, c = V[F[:, 0], :2], V[F[:, 1], :2], V[F[:, 2], :2]
    cw = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) < 0
    F[cw] = F[cw][:, [0, 2, 1]]
    return F


class ParameterFolds(NamedTuple):
    """Faces of a height-field mesh folded over in the (x, y) parameter plane (see
    :func:`parameter_plane_folds`).

    Attributes
    ----------
    faces : ndarray of int64
        Ids of the folded faces, ascending.
    near_curve : ndarray of int64
        The folded faces within the given rings of the curve (empty when no curve was given).
    """

    faces: np.ndarray
    near_curve: np.ndarray


def parameter_plane_folds(V_ref, V, F, *, curve_vertices=None, rings=2):
    """Faces whose orientation in the (x, y) plane is reversed relative to a reference (a fold detector).

    Parametric noise moves the vertices of a height field in x and y; when a vertex crosses the opposite
    edge of one of its triangles, that triangle turns over in the parameter plane and the mesh folds back on
    itself (over the fold the mesh is no longer a graph z = f(x, y)). A face counts as folded when its signed
    (x, y) area under ``V`` has the opposite sign of its area under ``V_ref``, or is exactly zero (collapsed).

    Parameters
    ----------
    V_ref : (n, 2+) array_like of float
        Reference positions (the clean grid); only x and y are read. No face may be degenerate here.
    V : (n, 2+) array_like of float
        Positions to test (after the noise); only x and y are read.
    F : (m, 3) array_like of int
        Faces (vertex ids), the same for both.
    curve_vertices : array_like of int, optional
        Vertex ids of a curve. A folded face counts as near the curve when at least one of its vertices is
        within ``rings`` edge hops of a curve vertex (the vertices the method's allowable region of that many
        rings is built from).
    rings : int, optional
        Edge hops for ``near_curve`` (default 2, the method's default allowable region).

    Returns
    -------
    ParameterFolds

    Raises
    ------
    ValueError
        Naming the argument: shapes that disagree, face ids out of range, a reference face of zero area,
        ``rings < 0`` or curve vertices out of range.

    Examples
    --------
    Two triangles of a unit square; moving vertex 1 across the diagonal 0-2 folds the first one:

    >>> Vr = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> F = np.array([[0, 1, 2], [0, 2, 3]])
    >>> V = Vr.copy(); V[1] = [0.2, 0.6]
    >>> f = parameter_plane_folds(Vr, V, F, curve_vertices=[3], rings=0)
    >>> f.faces.tolist(), f.near_curve.tolist()
    ([0], [])
    >>> parameter_plane_folds(Vr, V, F, curve_vertices=[1], rings=0).near_curve.tolist()
    [0]
    """
    Vr = np.asarray(V_ref, dtype=np.float64)
    Vn = np.asarray(V, dtype=np.float64)
    F = np.asarray(F)
    if Vr.ndim != 2 or Vr.shape[1] < 2:
        raise ValueError(f"V_ref: expected an (n, 2) or (n, 3) array, got shape {Vr.shape}")
    if Vn.shape != Vr.shape:
        raise ValueError(f"V: shape {Vn.shape} differs from V_ref's {Vr.shape}")
    if F.ndim != 2 or F.shape[1] != 3 or not np.issubdtype(F.dtype, np.integer):
        raise ValueError(f"F: expected an (m, 3) integer array, got shape {F.shape} of {F.dtype}")
    n = Vr.shape[0]
    if F.size and (F.min() < 0 or F.max() >= n):
        raise ValueError(f"F: vertex ids must lie in [0, {n}), got [{F.min()}, {F.max()}]")
    rings = int(rings)
    if rings < 0:
        raise ValueError(f"rings: must be >= 0, got {rings}")

    def signed_area2(P):
        a, b, c = P[F[:, 0], :2], P[F[:, 1], :2], P[F[:, 2], :2]
        return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])

    ref = signed_area2(Vr)
    if np.any(ref == 0):
        bad = np.flatnonzero(ref == 0)
        raise ValueError(f"V_ref: face(s) {bad[:5].tolist()} have zero area in the (x, y) plane")
    now = signed_area2(Vn)
    folded = np.flatnonzero(np.sign(now) != np.sign(ref)).astype(np.int64)
    if curve_vertices is None:
        return ParameterFolds(folded, np.empty(0, np.int64))
    cv = np.asarray(curve_vertices, dtype=np.int64).ravel()
    if cv.size and (cv.min() < 0 or cv.max() >= n):
        raise ValueError(f"curve_vertices: vertex ids must lie in [0, {n}), got [{cv.min()}, {cv.max()}]")
    import scipy.sparse as sp

    e = np.r_[F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]
    A = sp.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
    A = ((A + A.T) > 0).astype(np.float64)
    near = np.zeros(n, dtype=bool)
    near[cv] = True
    for _ in range(rings):
        near |= (A @ near.astype(np.float64)) > 0
    close = folded[near[F[folded]].any(axis=1)]
    return ParameterFolds(folded, close)


# ------------------------------------------------------------------------------------------------------------
# real_mesh: a shared mesh file with a Dijkstra curve


def real_mesh(rng, *, mesh, control_vertices, closed=False, weld=None, root=None):
    """A mesh from the shared real-mesh folder and a Dijkstra curve through control vertices.

    Parameters
    ----------
    rng : numpy.random.Generator
        Unused (the problem is deterministic); accepted for the common factory signature.
    mesh : str
        Catalogue name (``'cow'``) or file name (``'cow.off'``) in the shared folder
        (see :func:`meshlines.datasets_gen.real_mesh_catalogue`), or a file name under ``root``.
    control_vertices : list of int
        Vertex ids joined by shortest edge paths.
    closed : bool, optional
        Close the loop.
    weld : bool, optional
        Merge vertices with equal positions (``None``: only for STL soups).
    root : str, optional
        Folder holding the files (default: :func:`meshlines.datasets_gen.catalogue.real_mesh_root`).

    Returns
    -------
    Problem

    Raises
    ------
    SkipTrial
        When the folder or the file is absent.
    """
    from pathlib import Path

    from meshlines import Mesh
    from meshlines.initial_curves import dijkstra_curve

    dg = _datasets_gen()
    rows = dg.real_mesh_catalogue(root)
    folder = rows[0].path.parent if rows else Path(root or ".")
    path = next((r.path for r in rows if mesh in (r.name, r.file)), folder / str(mesh))
    if not folder.is_dir():
        raise SkipTrial(f"real mesh folder {folder} is absent: {dg.catalogue.real_mesh_hint(root)}")
    if not path.is_file():
        raise SkipTrial(f"real mesh {mesh!r}: file {path} is absent ({dg.catalogue.real_mesh_hint(root)})")
    m = Mesh.from_file(path, weld=weld)
    curve = dijkstra_curve(m, [int(v) for v in control_vertices], closed=bool(closed))
    return Problem(m, curve, h=None, info={"file": path.name})


register_dataset("wavy_grid", wavy_grid)
register_dataset("cubic_polynomial", cubic_polynomial)
register_dataset("real_mesh", real_mesh)


def _problem_count(key):
    def get(problem, result):
        v = (problem.info or {}).get(key)
        return None if v is None else int(v)

    get.__name__ = f"_problem_{key}"
    return get


def _register_fold_metrics():
    from .metrics_map import COMMON_METRICS, METRICS, register_metric

    # facts of the dataset, recorded for smoothing and line trials alike; None for datasets without them
    for key in ("folded_faces", "folded_near_curve"):
        if key not in METRICS:
            register_metric(key, _problem_count(key))
        COMMON_METRICS.add(key)


#: Metrics ``folded_faces`` and ``folded_near_curve``: the fold counts ``cubic_polynomial`` puts in
#: ``Problem.info`` (:func:`parameter_plane_folds` against the clean grid; near = within 2 rings of the
#: initial curve), so a study that lists them records them with each trial.
_register_fold_metrics()


# ============================================================================================================
# Factories of the paper's experiments (Figs. 18-23 of the dissertation, ``docs/method.md`` §1.3, §3.4)
#
# Conventions shared by the factories below:
# * the curve is drawn the way the method's users draw it: control vertices joined by shortest edge paths
#   (Dijkstra); a leg never reuses a vertex of an earlier leg, so the joined curve is simple;
# * every choice that picks vertices (seeds, control vertices, planes) is recorded in ``Problem.info``
#   (plain numbers and strings), which the ``problem_info`` metric stores with each trial;
# * a factory that needs a missing file or an optional package raises :class:`SkipTrial` with the reason.


def _simple_dijkstra_path(mesh, control, *, closed=False):
    """Vertex path through ``control`` (ids), each leg a shortest edge path that avoids the vertices of the
    earlier legs and the other control vertices; falls back to the plain shortest path for a leg that has no
    such detour (the path may then revisit a vertex)."""
    import scipy.sparse as sp
    from scipy.sparse import csgraph

    control = [int(v) for v in control]
    n = mesh.n_vertices
    A = sp.csr_matrix(mesh.vertex_adjacency)
    used = np.zeros(n, dtype=bool)
    is_control = np.zeros(n, dtype=bool)
    is_control[control] = True
    legs = list(zip(control[:-1], control[1:], strict=True)) + ([(control[-1], control[0])] if closed else [])
    path = [control[0]]
    for a, b in legs:
        if a == b:
            raise ValueError(f"control vertices: consecutive control vertices are both {a}")
        blocked = used | is_control
        blocked[[a, b]] = False
        keep = sp.diags((~blocked).astype(float))
        _, pred = csgraph.dijkstra(keep @ A @ keep, indices=a, return_predecessors=True)
        if pred[b] < 0:
            _, pred = csgraph.dijkstra(A, indices=a, return_predecessors=True)
            if pred[b] < 0:
                raise ValueError(f"control vertices {a} and {b}: no edge path joins them")
        leg = [b]
        while leg[-1] != a:
            leg.append(int(pred[leg[-1]]))
        leg.reverse()
        used[leg] = True
        path.extend(leg[1:])
    if closed:
        path = path[:-1]
    return path


def _farthest_points(mesh, seed, k):
    """``k`` vertices by farthest-point sampling in edge-graph distance, starting with ``seed``."""
    from scipy.sparse import csgraph

    pts = [int(seed)]
    dist = csgraph.dijkstra(mesh.vertex_adjacency, indices=pts[0])
    for _ in range(k - 1):
        d = np.where(np.isfinite(dist), dist, -1.0)
        nxt = int(np.argmax(d))
        if d[nxt] <= 0:
            break
        pts.append(nxt)
        dist = np.minimum(dist, csgraph.dijkstra(mesh.vertex_adjacency, indices=nxt))
    return pts


def _nearest_neighbour_order(mesh, pts):
    """Order ``pts`` as a greedy nearest-neighbour tour in edge-graph distance, starting at ``pts[0]``."""
    from scipy.sparse import csgraph

    D = csgraph.dijkstra(mesh.vertex_adjacency, indices=pts)[:, pts]
    order, left = [0], set(range(1, len(pts)))
    while left:
        cur = order[-1]
        nxt = min(left, key=lambda j: (D[cur, j], j))
        order.append(nxt)
        left.remove(nxt)
    return [pts[i] for i in order]


def _real_mesh_path(name, root):
    """Path of catalogue mesh ``name`` (or a file name) under ``root``; :class:`SkipTrial` when absent."""
    from pathlib import Path

    dg = _datasets_gen()
    rows = dg.real_mesh_catalogue(root)
    folder = rows[0].path.parent if rows else Path(root or ".")
    path = next((r.path for r in rows if name in (r.name, r.file)), folder / str(name))
    if not folder.is_dir():
        raise SkipTrial(f"real mesh folder {folder} is absent: {dg.catalogue.real_mesh_hint(root)}")
    if not path.is_file():
        raise SkipTrial(f"real mesh {name!r}: file {path} is absent (dataset parameter root = {folder})")
    return path


def _subdivided(mesh, path):
    """The 1-to-4 midpoint subdivision of ``mesh`` and ``path`` mapped onto it as the same vertex path, with
    the midpoint of each path edge inserted between its end vertices."""
    from meshlines import Mesh

    dg = _datasets_gen()
    V2, F2 = dg.subdivide_midpoint(mesh.V, mesh.F)
    n = mesh.n_vertices
    # subdivide_midpoint numbers the midpoint of the k-th undirected edge (a < b, sorted lexicographically)
    # n + k; rebuild that numbering from the faces
    E = np.sort(np.vstack([mesh.F[:, [0, 1]], mesh.F[:, [1, 2]], mesh.F[:, [2, 0]]]), axis=1)
    keys = np.unique(E[:, 0] * n + E[:, 1])
    out = [int(path[0])]
    for a, b in zip(path[:-1], path[1:], strict=True):
        lo, hi = min(a, b), max(a, b)
        k = int(np.searchsorted(keys, lo * n + hi))
        if k >= keys.size or keys[k] != lo * n + hi:
            raise ValueError(f"path: vertices {a} and {b} are not joined by an edge")
        out += [n + k, int(b)]
    sub = Mesh(V2, F2, name=f"{mesh.name}-sub")
    if not np.allclose(sub.V[out[1::2]], 0.5 * (mesh.V[path[:-1]] + mesh.V[path[1:]])):
        raise RuntimeError("subdivision: the midpoint numbering of subdivide_midpoint changed")
    return sub, out


#: Named control polygons for :func:`cubic_curve`, in domain coordinates (x, y) ∈ [−1, 1]².
CUBIC_CONTROLS = {
    # the short curve of the convergence experiment (Fig. 18): one bend, about 20 grid edges
    "short": [[-0.4, -0.15], [0.0, 0.2], [0.4, -0.15]],
    # a longer wave through five points (``docs/method.md`` §3.3: K0 ≈ 13.6 on δ = 0.25 surfaces)
    "wave": [[-0.8, 0.0], [-0.4, 0.25], [0.0, 0.0], [0.4, -0.25], [0.8, 0.0]],
}


def cubic_curve(
    rng,
    *,
    delta=0.25,
    n=41,
    control="zigzag",
    pattern="hd",
    repeats=8,
    n_control=5,
    subdivide=0,
    surface_seed=None,
    parametric_noise=0.0,
    geometric_noise=0.0,
):
    """A random cubic height field with a fixed zig-zag or a user-style Dijkstra curve, optionally on the
    1-to-4 subdivided mesh.

    Parameters
    ----------
    rng : numpy.random.Generator
        Draws the coefficients (unless ``surface_seed`` is given), then the random control vertices, then
        the parametric and the geometric noise, in this order.
    delta : float, optional
        Coefficients A…G ~ U[−δ, δ] (``docs/method.md`` §3.2).
    n : int, optional
        Grid vertices per side (41: spacing 0.05).
    control : str or list of [x, y], optional
        ``'zigzag'`` (default): the fixed vertex path ``pattern`` × ``repeats`` of
        :func:`~meshlines.datasets_gen.zigzag_path`, centred in the grid (the default (h d) × 8 is a short
        45° staircase of 17 vertices, K0 ≈ 11.8, whose curvature cancels locally, so that every t can be
        reached within the allowable region). Otherwise control vertices joined by Dijkstra paths:
        ``'short'`` or ``'wave'`` (:data:`CUBIC_CONTROLS`), ``'random'`` (``n_control`` distinct random grid
        vertices at least 4 steps from the boundary, drawn with ``rng``), or explicit domain points, each
        snapped to the nearest grid vertex.
    pattern, repeats : str, int, optional
        The steps of ``control='zigzag'`` (``h`` +x, ``d`` the (+x, +y) diagonal, ``v`` +y).
    n_control : int, optional
        Number of control vertices for ``control='random'``.
    subdivide : {0, 1}, optional
        1: split every triangle into four (Fig. 18, second column) and map the same curve onto the refined
        mesh as the corresponding vertex path (the midpoints of its edges inserted). The surface is the same
        piecewise-linear surface, and so is the initial curve (same K0).
    surface_seed : int, optional
        Seed of the coefficients. Give it to put the subdivided and the original variants (whose dataset
        seeds differ, since they are different datasets) on the same surface.
    parametric_noise, geometric_noise : float, optional
        Noise on all vertices after the curve is chosen, as in Table 1 (before subdividing).

    Returns
    -------
    Problem
        ``h`` is the spacing of the *original* grid for both variants, so the Hausdorff distance is sampled
        with the same step on both; ``info`` has ``control``, ``control_vertices`` (the end points of a
        zig-zag; on the original grid), ``subdivide``, ``coeffs`` and ``n_curve_vertices``.
    """
    from meshlines import Mesh
    from meshlines._validation import check_int

    dg = _datasets_gen()
    n = check_int(n, name="n", minimum=9)
    subdivide = check_int(subdivide, name="subdivide", minimum=0, maximum=1)
    coef_rng = (
        rng if surface_seed is None else np.random.default_rng(check_int(surface_seed, name="surface_seed"))
    )
    surface = dg.random_cubic_surface(delta, rng=coef_rng, n=n)
    h = float(surface.spacing)
    ctrl = None
    if isinstance(control, str) and control == "zigzag":
        path = [int(v) for v in dg.zigzag_path(pattern, check_int(repeats, name="repeats", minimum=1), n=n)]
    elif isinstance(control, str):
        if control == "random":
            ctrl = dg.random_control_vertices(check_int(n_control, name="n_control", minimum=2), rng=rng, n=n)
        elif control in CUBIC_CONTROLS:
            ctrl = _snap_xy(CUBIC_CONTROLS[control], n, surface.extent)
        else:
            raise ValueError(
                f"control: unknown option {control!r}; choose 'zigzag', 'random', "
                f"{sorted(CUBIC_CONTROLS)} or a list of [x, y] points"
            )
    else:
        ctrl = _snap_xy(control, n, surface.extent)
    if ctrl is not None:
        path = _simple_dijkstra_path(Mesh(surface.V, surface.F), ctrl)
    V = surface.V
    if parametric_noise > 0:
        V = dg.parametric_noise(surface, parametric_noise, rng=rng)
    if geometric_noise > 0:
        V = dg.geometric_noise(V, geometric_noise, rng=rng)
    mesh = Mesh(V, surface.F, name=f"cubic{n}")
    if subdivide:
        mesh, path = _subdivided(mesh, path)
    info = {
        "n": n,
        "subdivide": subdivide,
        "control": control if isinstance(control, str) else "points",
        "control_vertices": [int(v) for v in (path[:: max(1, len(path) - 1)] if ctrl is None else ctrl)],
        "coeffs": [float(c) for c in surface.coeffs],
        "n_curve_vertices": len(path),
    }
    return Problem(mesh, _vertex_curve(mesh, path), h=h, info=info)


def _snap_xy(points, n, extent):
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
        raise ValueError(f"control: expected at least two [x, y] points, got {points!r}")
    ij = np.clip(np.rint((pts + extent) / (2 * extent) * (n - 1)).astype(int), 0, n - 1)
    out = [int(j * n + i) for i, j in ij]
    if len(set(out)) != len(out):
        raise ValueError(f"control: points {points!r} snap to repeated grid vertices")
    return out


def benchmark_curve(rng, *, mesh, n_control=5, closed=False, root=None, weld=None):
    """A long user-style curve on a shared benchmark mesh (Fig. 21: cow, fandisk).

    The control vertices are fixed by the dataset seed: a seed vertex drawn uniformly with ``rng``, then
    farthest-point sampling in edge-graph distance (``n_control`` vertices far apart on the mesh), ordered as
    a greedy nearest-neighbour tour from the seed vertex, and joined by shortest edge paths that do not reuse
    vertices (so the curve is simple). ``closed`` also joins the last control vertex to the first.

    Parameters
    ----------
    rng : numpy.random.Generator
        Draws the seed vertex.
    mesh : str
        Catalogue name (``'cow'``, ``'fandisk'`` …) or a file name under ``root``.
    n_control : int, optional
        Number of control vertices (>= 2, >= 3 when closed).
    closed : bool, optional
    root : str, optional
        Folder holding the mesh files (default: :func:`meshlines.datasets_gen.catalogue.real_mesh_root`).
    weld : bool, optional
        Merge vertices with equal positions (``None``: only for STL soups).

    Returns
    -------
    Problem
        ``info`` has ``file``, ``seed_vertex`` and ``control_vertices`` (in curve order).

    Raises
    ------
    SkipTrial
        When the folder or the file is absent.
    """
    from meshlines import Mesh
    from meshlines._validation import check_int

    n_control = check_int(n_control, name="n_control", minimum=3 if closed else 2)
    path = _real_mesh_path(mesh, root)
    m = Mesh.from_file(path, weld=weld)
    ref = np.flatnonzero(m.is_referenced)
    seed = int(ref[rng.integers(ref.size)])
    ctrl = _nearest_neighbour_order(m, _farthest_points(m, seed, n_control))
    verts = _simple_dijkstra_path(m, ctrl, closed=bool(closed))
    info = {
        "file": path.name,
        "seed_vertex": seed,
        "control_vertices": [int(v) for v in ctrl],
        "closed": bool(closed),
        "n_curve_vertices": len(verts),
    }
    return Problem(m, _vertex_curve(m, verts, closed=bool(closed)), h=None, info=info)


# ------------------------------------------------------------------------------------------------------------
# anatomical surfaces (Fig. 22) with aneurysm-neck style closed curves

#: Surfaces of :func:`anatomical_loop` and how their closed curve is placed by default.
ANATOMICAL_SURFACES = {
    "vessel_phantom": "neck_loop",  # the phantom's own sac/vessel boundary (a jagged vertex loop)
    "bone_phantom": "neck_plane",  # a plane across the femoral neck, half-way from the shaft top to the head
    "aneurysm": "neck_plane",  # a plane across the sac, see _aneurysm_neck_plane
    "jigsaw_femur": "pca_plane",  # a plane across the shaft, normal to the long axis
    "jigsaw_hip": "pca_plane",
    "jigsaw_veins": "pca_plane",
}


def _plane_loop_vertices(mesh, origin, normal, n_control):
    """Control vertices along the plane cut nearest ``origin``: ``n_control`` points at equal arc length on
    the cut polyline, each snapped to the nearest mesh vertex."""
    from scipy.spatial import cKDTree

    from meshlines.initial_curves import plane_cut_curve

    try:
        cut = plane_cut_curve(mesh, origin, normal, seed=origin)
    except ImportError as e:
        raise SkipTrial(f"plane-cut curves need CGAL (pip install meshlines[geometry]): {e}") from None
    P = cut.positions
    if cut.closed:
        P = np.vstack([P, P[:1]])
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
    targets = np.linspace(0.0, s[-1], n_control, endpoint=not cut.closed)
    Q = np.c_[[np.interp(targets, s, P[:, k]) for k in range(3)]].T
    _, idx = cKDTree(mesh.V).query(Q)
    ctrl = []
    for v in idx.tolist():
        if not ctrl or v != ctrl[-1]:
            ctrl.append(int(v))
    if len(ctrl) > 1 and ctrl[0] == ctrl[-1]:
        ctrl.pop()
    if len(set(ctrl)) < 3:
        raise ValueError("the plane cut is too small for a closed curve; move the plane")
    return ctrl, bool(cut.closed), float(s[-1])


def _aneurysm_neck_plane(mesh, fraction):
    """A plane across the sac of an aneurysm on an open vessel: the parent-vessel axis is the segment joining
    the centroids of the two largest boundary loops (the cut vessel ends), the dome is the vertex farthest
    from that segment, and the plane is normal to the direction foot → dome at ``fraction`` of the way."""
    loops = sorted(mesh.boundary_loops, key=len, reverse=True)
    if len(loops) < 2:
        raise ValueError("the aneurysm neck plane needs a vessel with two open ends (boundary loops)")
    a, b = (mesh.V[loop].mean(axis=0) for loop in loops[:2])
    d = b - a
    s = np.clip((mesh.V - a) @ d / (d @ d), 0.0, 1.0)
    foot = a + s[:, None] * d
    dist = np.linalg.norm(mesh.V - foot, axis=1)
    dome = int(np.argmax(dist))
    normal = (mesh.V[dome] - foot[dome]) / dist[dome]
    return foot[dome] + fraction * dist[dome] * normal, normal, {"dome_vertex": dome}


def _pca_plane(mesh, axis, offset):
    V = mesh.V
    c = V.mean(axis=0)
    _, _, Wt = np.linalg.svd(V - c, full_matrices=False)
    normal = Wt[axis] * (1.0 if Wt[axis][np.argmax(np.abs(Wt[axis]))] > 0 else -1.0)
    proj = (V - c) @ normal
    return c + offset * (proj.max() - proj.min()) * normal, normal, {}


def anatomical_loop(
    rng,
    *,
    surface,
    curve="auto",
    n_control=8,
    neck_fraction=0.45,
    axis=0,
    offset=0.0,
    resolution=64,
    smooth_sigma=1.0,
    root=None,
):
    """An anatomical surface with an aneurysm-neck style closed curve (Fig. 22).

    Parameters
    ----------
    rng : numpy.random.Generator
        Unused: the phantoms are their canonical shapes and the curves are placed deterministically.
    surface : str
        ``'vessel_phantom'`` or ``'bone_phantom'`` (built by :mod:`meshlines.datasets_gen`, always available),
        or a shared mesh: ``'aneurysm'``, ``'jigsaw_femur'``, ``'jigsaw_hip'``, ``'jigsaw_veins'`` (skipped
        when absent).
    curve : {'auto', 'neck_loop', 'neck_plane', 'pca_plane'}, optional
        How the closed curve is placed (``'auto'``: :data:`ANATOMICAL_SURFACES`):

        ``'neck_loop'``
            the vessel phantom's suggested neck: the jagged vertex loop between the sac's faces and the
            vessel's (``info['neck_loop']`` of :func:`~meshlines.datasets_gen.vessel_aneurysm_phantom`);
        ``'neck_plane'``
            a plane across the neck. Aneurysm on a vessel (the shared ``aneurysm`` mesh, the vessel
            phantom): normal to the direction from the parent-vessel axis (joining the centroids of the two
            cut vessel ends; for the phantom its centre line) to the dome, at ``neck_fraction`` of the way
            from the axis to the dome. Bone phantom: normal to the femoral neck, half-way from the top of the
            shaft to the head centre;
        ``'pca_plane'``
            a plane normal to principal axis ``axis`` of the vertices, through the centroid shifted by
            ``offset`` × the extent along that axis: a loop around a tube (the femur's shaft, a vein branch);

        and, for the two plane variants, ``n_control`` points at equal arc length along the cut nearest the
        plane's origin, snapped to vertices and joined by a closed Dijkstra loop: the way a user draws a neck
        curve by clicking around the tube, so the loop is jagged like a hand-drawn one.
    n_control : int, optional
        Control vertices of a plane loop (>= 3).
    neck_fraction : float, optional
        Position of the neck plane between the vessel axis (0) and the dome (1).
    axis, offset : int, float, optional
        Principal axis (0 = longest) and shift of a ``'pca_plane'``.
    resolution, smooth_sigma : optional
        Of the phantoms (voxels along the longest side; Gaussian σ in voxels, ``None`` keeps the staircase).
    root : str, optional
        Folder of the shared meshes.

    Returns
    -------
    Problem
        ``info`` has ``surface``, ``curve`` (the placement used), ``control_vertices``, the plane
        (``plane_origin``, ``plane_normal``) where one was used, and ``n_curve_vertices``.

    Raises
    ------
    SkipTrial
        A shared mesh that is absent, or CGAL missing for a plane cut.
    """
    from meshlines import Mesh
    from meshlines._validation import check_choice, check_in_range, check_int

    check_choice(surface, ANATOMICAL_SURFACES, name="surface")
    check_choice(curve, ("auto", "neck_loop", "neck_plane", "pca_plane"), name="curve")
    n_control = check_int(n_control, name="n_control", minimum=3)
    neck_fraction = check_in_range(neck_fraction, 0.0, 1.0, name="neck_fraction")
    axis = check_int(axis, name="axis", minimum=0, maximum=2)
    placement = ANATOMICAL_SURFACES[surface] if curve == "auto" else curve
    info = {"surface": surface, "curve": placement}
    dg = _datasets_gen()
    phantom = None
    if surface == "vessel_phantom":
        phantom = dg.vessel_aneurysm_phantom(resolution=resolution, smooth_sigma=smooth_sigma)
    elif surface == "bone_phantom":
        phantom = dg.bone_phantom(resolution=resolution, smooth_sigma=smooth_sigma)
    if phantom is not None:
        mesh = Mesh(phantom.V, phantom.F, name=surface)
    else:
        path = _real_mesh_path(surface, root)
        mesh = Mesh.from_file(path)
        info["file"] = path.name
    if placement == "neck_loop":
        loop = phantom.info.get("neck_loop") if surface == "vessel_phantom" else None
        if loop is None:
            raise ValueError(f"curve: 'neck_loop' needs the vessel phantom's neck loop; {surface} has none")
        verts = [int(v) for v in loop]
    else:
        if placement == "neck_plane" and surface == "bone_phantom":
            head = np.asarray(phantom.info["centers"]["head"], dtype=float)
            top = np.array([0.0, 0.0, 0.8])  # top of the shaft, where the neck starts (bone_phantom geometry)
            normal = (head - top) / np.linalg.norm(head - top)
            origin, extra = 0.5 * (top + head), {}
        elif placement == "neck_plane" and surface == "vessel_phantom":
            axis_pt = np.asarray(phantom.info["neck_center"], dtype=float)
            normal = np.asarray(phantom.info["neck_normal"], dtype=float)
            dome = phantom.info["vessel_radius"] + 2 * phantom.info["sac_radius"] - phantom.info["neck_depth"]
            origin, extra = axis_pt + neck_fraction * dome * normal, {}
        elif placement == "neck_plane":
            origin, normal, extra = _aneurysm_neck_plane(mesh, neck_fraction)
        else:
            origin, normal, extra = _pca_plane(mesh, axis, float(offset))
        ctrl, _, cut_length = _plane_loop_vertices(mesh, origin, normal, n_control)
        verts = _simple_dijkstra_path(mesh, ctrl, closed=True)
        info.update(extra)
        info.update(
            control_vertices=ctrl,
            plane_origin=[float(x) for x in origin],
            plane_normal=[float(x) for x in normal],
            cut_length=cut_length,
        )
    info["n_curve_vertices"] = len(verts)
    return Problem(mesh, _vertex_curve(mesh, verts, closed=True), h=None, info=info)


def fps_picks(mesh, k, seed):
    """``k`` farthest-point picks (``docs/method.md`` §3.5): :func:`meshlines.initial_curves.farthest_point_picks`
    with ``rng=seed``."""
    from meshlines.initial_curves import farthest_point_picks

    return farthest_point_picks(mesh, k, rng=seed)


def fps_curve(rng, *, mesh, fps_seed=0, k=4, hairpins="prune", closed=False, root=None, weld=None):
    """A shared real mesh with a Dijkstra curve through ``k`` farthest-point picks (seed ``fps_seed``).

    The picks follow ``docs/method.md`` §3.5 (see :func:`fps_picks`), so a trial reproduces
    the curves the issues quote; ``rng`` is not used (the problem is fixed by ``fps_seed``).

    Parameters
    ----------
    rng : numpy.random.Generator
        Unused.
    mesh : str
        Catalogue name (``'cow'``, ``'fandisk'``, ``'jigsaw_femur'``, ``'aneurysm'`` …) or a file name.
    fps_seed : int, optional
    k : int, optional
        Number of picks (>= 2, >= 3 when closed).
    hairpins : {"prune", "keep"}, optional
        Passed to :func:`~meshlines.initial_curves.dijkstra_curve` (retraced legs pruned or kept).
    closed : bool, optional
    root, weld
        As for :func:`benchmark_curve`.

    Returns
    -------
    Problem
        ``info`` has ``file``, ``fps_seed`` and ``picks``.

    Raises
    ------
    SkipTrial
        When the folder or the file is absent.
    """
    import warnings

    from meshlines import Mesh
    from meshlines._validation import check_int
    from meshlines.initial_curves import dijkstra_curve

    k = check_int(k, name="k", minimum=3 if closed else 2)
    fps_seed = check_int(fps_seed, name="fps_seed", minimum=0)
    path = _real_mesh_path(mesh, root)
    m = Mesh.from_file(path, weld=weld)
    picks = fps_picks(m, k, fps_seed)
    with warnings.catch_warnings():  # the pruning is recorded in info, not warned about per trial
        warnings.simplefilter("ignore")
        curve = dijkstra_curve(m, picks, closed=bool(closed), hairpins=hairpins)
    info = {
        "file": path.name,
        "fps_seed": fps_seed,
        "picks": [int(v) for v in picks],
        "closed": bool(closed),
        "hairpins": str(hairpins),
        "n_curve_points": len(curve),
    }
    return Problem(m, curve, h=None, info=info)


register_dataset("cubic_curve", cubic_curve)
register_dataset("benchmark_curve", benchmark_curve)
register_dataset("anatomical_loop", anatomical_loop)
register_dataset("fps_curve", fps_curve)
