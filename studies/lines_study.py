"""Feature-line studies: datasets with a camera, the trial of a line method, and the line-set metrics.

A feature-line trial runs one registered ``role="lines"`` entry on one mesh seen by one camera. The dataset
factories below return a :class:`~meshlines.studies.datasets.Problem` without a curve; its ``info`` holds the
camera (``Camera.to_dict()``) and the light, and its ``data`` the meshes the metrics compare against:

``reference``
    The same surface meshed much finer (four times the faces, clean): the method's lines there are the
    reference for ``line_f1``, ``line_chamfer`` and ``line_hausdorff`` (analytic surfaces only; real meshes
    have no reference and give NaN).
``clean``
    The same mesh before noise: ``robustness_f1`` compares the lines on the noisy mesh with those on it.

:func:`run_lines_trial` calls the entry with the keywords it declares among ``view``/``camera`` (from the
camera) and ``light``, and wraps the lines in a :class:`LinesResult` that can re-run the method on another
mesh or camera (references, frame coherence).

Examples
--------
>>> from meshlines.studies.datasets import build_dataset
>>> p = build_dataset("line_surface", {"surface": "torus", "level": 0}, rng=1)
>>> p.curve is None, sorted(p.data), p.info["surface"]
(True, ['clean', 'reference'], 'torus')
>>> p.data["reference"].n_faces == 4 * p.mesh.n_faces
True
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .datasets import Problem, SkipTrial, register_dataset

__all__ = ["LinesResult", "run_lines_trial", "line_surface", "line_phantom", "line_real_mesh", "SURFACES"]

#: The analytic surfaces of ``line_surface`` and their mesh sizes per level (faces at level 0).
SURFACES = ("sphere", "torus", "ellipsoid", "cubic_graph")
_CUBIC = (0.6, -0.4, 0.3, 0.5, -0.7, 0.4, 0.6)  # a graph with ridges, valleys and a saddle region
DEFAULT_VIEW = (0.35, -0.55, 1.0)


def _analytic(surface, level):
    """(V, F) of ``surface`` at ``level`` (0, 1, 2, ...); level + 1 has four times the faces."""
    from meshlines import datasets_gen as dg

    if surface == "sphere":
        s = dg.sphere(1.0, subdivisions=3 + level)
    elif surface == "ellipsoid":
        s = dg.ellipsoid(1.5, 1.0, 0.6, resolution=3 + level)
    elif surface == "torus":
        k = 2**level
        s = dg.torus(2.0, 0.7, n_major=48 * k, n_minor=24 * k)
    elif surface == "cubic_graph":
        s = dg.polynomial_graph(_CUBIC, n=20 * 2**level + 1)
    else:
        raise ValueError(f"surface: unknown analytic surface {surface!r}; choose one of {list(SURFACES)}")
    return s.V, s.F


def _camera_for(V, view, width):
    from meshlines.camera import Camera

    return Camera.fit(V, direction=view, width=width, height=width)


def _noisy(V, F, noise, rng):
    if not noise:
        return V
    from meshlines.datasets_gen import normal_jitter

    return normal_jitter(V, F, float(noise), rng=rng)


def line_surface(rng, *, surface="torus", level=0, noise=0.0, view=DEFAULT_VIEW, light=None, width=512):
    """An analytic surface seen from ``view``, with a finer clean mesh as the reference.

    Parameters
    ----------
    rng : numpy.random.Generator
        Draws the noise.
    surface : {'sphere', 'torus', 'ellipsoid', 'cubic_graph'}
    level : int, optional
        Resolution level (0: about 5k faces; each level four times more).
    noise : float, optional
        Normal jitter U[−s, s] with s = noise × mean edge length (0: clean).
    view : (3,) sequence of float, optional
        Direction towards the camera; the camera is fitted to the surface (perspective, 30°).
    light : (3,) sequence of float or None, optional
        Light direction for light-dependent methods (None: a headlight).
    width : int, optional
        Image size of the camera (square).
    """
    from meshlines import Mesh

    level = int(level)
    if level < 0 or level > 4:
        raise ValueError(f"level: expected 0..4, got {level!r}")
    V, F = _analytic(surface, level)
    clean = Mesh(V, F, name=f"{surface}-L{level}")
    Vr, Fr = _analytic(surface, level + 1)
    reference = Mesh(Vr, Fr, name=f"{surface}-L{level + 1}")
    mesh = Mesh(_noisy(V, F, noise, rng), F, name=clean.name) if noise else clean
    cam = _camera_for(V, view, width)
    info = {
        "surface": surface,
        "level": level,
        "noise": float(noise),
        "n_faces": int(mesh.n_faces),
        "camera": cam.to_dict(),
        "light": None if light is None else [float(x) for x in light],
    }
    return Problem(mesh, None, info=info, data={"reference": reference, "clean": clean})


def line_phantom(
    rng, *, phantom="vessel_aneurysm", resolution=64, smooth_sigma=1.0, view=DEFAULT_VIEW, width=512
):
    """A phantom mesh (``vessel_aneurysm`` or ``bone``) seen from ``view``; no reference."""
    from meshlines import Mesh
    from meshlines import datasets_gen as dg

    fn = {"vessel_aneurysm": dg.vessel_aneurysm_phantom, "bone": dg.bone_phantom}.get(phantom)
    if fn is None:
        raise ValueError(f"phantom: unknown phantom {phantom!r}; choose 'vessel_aneurysm' or 'bone'")
    try:
        V, F, _ = fn(resolution=int(resolution), smooth_sigma=smooth_sigma)
    except ImportError as e:
        raise SkipTrial(f"phantom {phantom!r} needs scikit-image ({e})") from e
    mesh = Mesh(V, F, name=phantom)
    cam = _camera_for(V, view, width)
    info = {"phantom": phantom, "n_faces": int(mesh.n_faces), "camera": cam.to_dict(), "light": None}
    return Problem(mesh, None, info=info)


def line_real_mesh(rng, *, mesh, view=DEFAULT_VIEW, width=512, root=None):
    """A mesh of the shared real-mesh folder seen from ``view``; skipped when the file is absent."""
    from meshlines import Mesh
    from meshlines import datasets_gen as dg

    rows = dg.real_mesh_catalogue(root)
    row = next((r for r in rows if mesh in (r.name, r.file)), None)
    if row is None:
        raise ValueError(f"mesh: {mesh!r} is not in the real-mesh catalogue: {[r.name for r in rows]}")
    if not row.exists:
        raise SkipTrial(f"real mesh {mesh!r}: file {row.path} is absent ({dg.catalogue.real_mesh_hint(root)})")
    from meshlines._validation import MeshError

    # line extraction needs consistent orientation, not manifold vertices: a scan with a few pinched vertices
    # (the brain) is kept as it is, and the problem records it
    try:
        m, pinched = Mesh.from_file(row.path), False
    except MeshError:
        m, pinched = Mesh.from_file(row.path, allow_nonmanifold=True), True
    cam = _camera_for(m.V[m.is_referenced], view, width)
    info = {"file": row.file, "n_faces": int(m.n_faces), "camera": cam.to_dict(), "light": None}
    if pinched:
        info["nonmanifold"] = True
    return Problem(m, None, info=info)


register_dataset("line_surface", line_surface)
register_dataset("line_phantom", line_phantom)
register_dataset("line_real_mesh", line_real_mesh)


# ------------------------------------------------------------------------------------------------------------
# the trial


@dataclass
class LinesResult:
    """The lines of one trial, with what is needed to recompute them elsewhere.

    Attributes
    ----------
    lines : LineSet or ImageLines
        What the entry returned.
    entry : Entry
        The registry entry that ran.
    params : dict
        The method's parameters (without the camera and light keywords).
    camera : Camera
    light : list of float or None
    seconds : float
        Wall time of the run.
    """

    lines: object
    entry: object
    params: dict
    camera: object
    light: object = None
    seconds: float = float("nan")
    cache: dict = field(default_factory=dict)

    def run_on(self, mesh, *, camera=None):
        """The same method and parameters on ``mesh`` (and ``camera``, default the trial's)."""
        return self.entry.run(
            mesh, **_call_params(self.entry, self.params, camera or self.camera, self.light)
        )


def _call_params(entry, params, camera, light):
    """The entry's keywords: its parameters plus the camera and light it accepts."""
    from meshlines.camera import entry_keywords

    return {**params, **entry_keywords(entry, camera, light=light)}


def run_lines_trial(entry, problem, params):
    """Run a ``role="lines"`` entry on ``problem`` with the camera and light of its ``info``."""
    from meshlines.camera import Camera

    cam = Camera.from_dict(problem.info["camera"])
    light = problem.info.get("light")
    tic = time.perf_counter()
    lines = entry.run(problem.mesh, **_call_params(entry, params, cam, light))
    sec = time.perf_counter() - tic
    return LinesResult(lines, entry, dict(params), cam, light, sec)


# ------------------------------------------------------------------------------------------------------------
# metrics (registered in meshlines.studies.metrics_map)

#: Tolerance of the line F1 scores, relative to the reference's bounding-box diagonal.
F1_TOL = 0.01
#: Camera rotation (degrees, about the view-up axis) of the frame-coherence metrics.
COHERENCE_ANGLE = 2.0


def as_lineset(lines):
    """A LineSet from what a line entry returned (``ImageLines`` convert themselves)."""
    to_ls = getattr(lines, "to_lineset", None)
    return to_ls() if callable(to_ls) else lines


def _cached(result, key, fn):
    if key not in result.cache:
        result.cache[key] = fn()
    return result.cache[key]


def _lines(result):
    return _cached(result, "lines", lambda: as_lineset(result.lines))


def _diag(mesh):
    V = mesh.V[mesh.is_referenced]
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def _versus(problem, result, which):
    """LineComparison of the trial's lines against the method's lines on ``problem.data[which]``."""
    from meshlines.metrics import line_robustness

    other = problem.data.get(which)
    if other is None:
        return None

    def compute():
        ref = as_lineset(result.run_on(other))
        return line_robustness(ref, _lines(result), tol=F1_TOL, scale=_diag(other))

    return _cached(result, f"versus:{which}", compute)


def _coherence(problem, result):
    from meshlines.metrics import frame_change

    def compute():
        cam2 = result.camera.orbit(COHERENCE_ANGLE)
        moved = as_lineset(result.run_on(problem.mesh, camera=cam2))
        return frame_change(_lines(result), moved, tol=F1_TOL, scale=_diag(problem.mesh))

    return _cached(result, "coherence", compute)


def _field(getter, name, *, relative=False, noise_only=False):
    def metric(problem, result):
        if noise_only and not problem.info.get("noise"):
            return None
        cmp = getter(problem, result)
        if cmp is None:
            return None
        v = float(getattr(cmp, name))
        return v / _diag(problem.mesh) if relative else v

    return metric


def _fragments(attr, kind, *, relative=False):
    def metric(problem, result):
        from meshlines.metrics import fragment_statistics

        st = _cached(result, "fragments", lambda: fragment_statistics(_lines(result)))
        v = kind(getattr(st, attr))
        return v / _diag(problem.mesh) if relative else v

    return metric


def _ref(p, r):
    return _versus(p, r, "reference")


def _clean(p, r):
    return _versus(p, r, "clean")


#: name -> fn(problem, result): the line metrics a ``feature-lines`` study can ask for. Distances are divided
#: by the mesh's bounding-box diagonal; F1 tolerances are F1_TOL of the reference's diagonal.
LINE_METRICS = {
    "line_length": _fragments("total_length", float, relative=True),
    "line_fragments": _fragments("n_fragments", int),
    "line_segments": _fragments("n_segments", int),
    "ref_precision": _field(_ref, "precision"),
    "ref_recall": _field(_ref, "recall"),
    "ref_f1": _field(_ref, "f1"),
    "ref_chamfer": _field(_ref, "chamfer", relative=True),
    "ref_hausdorff": _field(_ref, "hausdorff", relative=True),
    "robustness_f1": _field(_clean, "f1", noise_only=True),
    "robustness_chamfer": _field(_clean, "chamfer", relative=True, noise_only=True),
    "coherence_f1": _field(_coherence, "f1"),
    "coherence_chamfer": _field(_coherence, "chamfer", relative=True),
}


def _register_metrics():
    from .metrics_map import METRICS, register_metric

    for name, fn in LINE_METRICS.items():
        if name not in METRICS:
            register_metric(name, fn, lines=True)


_register_metrics()
