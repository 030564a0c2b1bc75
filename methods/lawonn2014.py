"""Adaptive and robust curve smoothing on surface meshes (Lawonn, Gasteiger, Rössl & Preim 2014).

An initial surface curve (typically Dijkstra edge paths through user-picked vertices) is smoothed by reducing
its discrete geodesic curvature towards ``t`` times the initial curvature, point by point, while every point
stays within its *allowable region*. The code follows the paper's pseudo-code (``docs/method.md`` §1.1)::

    initialize(p)
    [φ] = computeDesiredAngles(p)
    T   = computeAllowableRegion(p)
    for smoothing iterations
        for all curve points p_i
            [N1, N2] = getNeighborSets(p_i)
            selectNeighbor(p_i, N1, N2)
            p_i = relocatePoint(p_i, φ_i, [N1, N2])
        if testAbortCriteria(p, T): break
        handleCriticalVertices()

Reconstruction choices ([DERIVED] in the spec; the defaults are marked)
-----------------------------------------------------------------------
``desired``
    ``"per_point"`` (default, spec Option A): κ_d,i = t·|κ⁰_i|, sum-preserving on split (κ_d/m each) and
    merge (sum). ``"length_weighted"`` (Option B): κ_d,i = t·(K0/L0)·ℓ_i with the dual length ℓ_i,
    recomputed every iteration. ``"uniform"``: κ_d = t·K0/N0. ``"shrink"`` (a reading of "noise kinks go
    first"): soft thresholding, κ_d,i = max(|κ⁰_i| − c, 0) with the c >= 0 for which Σ κ_d,i = t·K0, so small
    turns get the target 0 and equal turns equal targets (on the clean zig-zag it equals ``per_point``); not
    the default: on Table 1 it changes K'/K0 and d by less than the spread between surfaces
    (``docs/reconstruction.md``, "Dynamics"). Runs in the reference engine. ``"lowpass"`` (the other reading
    of "noise kinks go first"): the signed κ⁰ along the curve is low-passed by ``lowpass_passes`` passes of
    the binomial filter (1, 2, 1)/4 (end points and pinned points count as 0), and κ_d,i = c·|LP(κ⁰)_i| with
    the c for which Σ κ_d,i = t·K0, so isolated turns of alternating sign (noise) get small targets and
    turns that agree with their neighbours keep theirs; not the default (``docs/reconstruction.md``,
    "Noise protocol"). Runs in the reference engine.
``tau_mode``
    ``"curvature"`` (default): relocate only if |κ_i| > κ_d,i and |κ_i| − κ_d,i > τ·κ_d,i (for κ_d = 0:
    |κ_i| > 1e-9). ``"angle"``: compare the inner side angle with the desired angle φ_i, relocating only if it
    is smaller and deviates by more than τ·φ_i.
``step``
    How λ in X' = X + λ·L(X) is chosen (the same rule for edge moves and for the homothety λ of a vertex
    split, whose chain lies λ·σ_w·|vw| from v on each spoke w). ``"desired"``: the unique λ whose new point
    has |κ| = κ_d,i (bisection; Lemma 1 makes |κ| monotone along the move), the spec's reading. ``"full"``:
    λ = 1 (move onto the unfolded straight line, as the public C++ re-implementation does). ``"damped"``: the
    desired step times a fixed ``damping`` factor (default 0.07). ``"fixed"``: a fixed fraction ``damping``
    of the full move, but never past the desired point (λ = min(damping, λ_desired)), so that the step does
    not depend on t while a point is far above its target. ``"bounded"`` (default): the desired step, but a
    relocation moves a point at most ``max_step`` (default 0.0175) times the length of the edge it moves along
    (|Δs| ≤ max_step on an edge; λ·σ_w ≤ max_step on every spoke of a split). A move that lands on an edge
    end point and splits that vertex at once counts as two relocations (at most 2·max_step edge lengths);
    fan merges (H3) are not steps and are not capped (see ``fan_merge``). ``"bounded_full"``: the same cap,
    but towards the full move (the unfolded straight line, λ = 1) instead of the desired point, so the step
    does not depend on t until a point's τ test stops it (a reading of rows 2 and 3 of Table 1 being equal;
    it changes nothing measurable there, ``docs/reconstruction.md``). Runs in the reference engine.

    The cap is 0.0175 (default since the Table 1 dynamics study, ``docs/reconstruction.md``, "Dynamics"):
    after 20 iterations t = 0 and t = 0.1 end at K'/K0 ≈ 0.36–0.37 as in the paper (0.37), where 0.015 ends
    at 0.45–0.47; the n = 100 rows do not change beyond the surface-to-surface spread. 0.015 stays
    reachable as ``max_step=0.015``. ``full_below`` (default 0: off; a reading of "small kinks get a full
    step"): with a bounded step, a move whose whole desired displacement is at most ``full_below`` edge
    lengths is taken in one step, uncapped; not the default (0.15 makes t = 0.5 overshoot to K'/K0 ≈ 0.32 on
    clean surfaces and does not lower d under noise). Runs in the reference engine.

    Why the bounded step (then with the cap 0.015) and a safeguard tolerance of 5 % are the defaults
    (``docs/reconstruction.md``,
    the ``calibration`` study, 8 surfaces per Table 1 row, score = mean squared log error to the paper over
    K0, K', K'/K0, d, d % and the n = 20 → 100 change): with the undamped desired step a zig-zag loses most
    of its curvature in 1–3 iterations (t = 0.5 ends at K'/K0 ≈ 0.31, paper 0.48); damping every step
    (the previous default, desired × 0.07) slows the zig-zag removal but also the slow, large-scale drift
    towards the geodesic, so d stays near half the zig-zag's amplitude (t = 0, n = 100: d·10² = 2.4, paper
    3.9). Capping the step instead slows the large moves only: rows 1–6 score 0.061 against 0.138 for the
    damped default (t = 0 at n = 100: K'/K0 = 0.014, d·10² = 3.83; paper 0.03, 3.86), rows 1–12 0.209
    against 0.452 (bootstrap 95 %: 0.18–0.24 vs 0.42–0.49; with the safeguard tolerance below). Of the caps
    0.0125 / 0.015 / 0.02, 0.015 is best on rows 1–6 (0.092 / 0.061 / 0.077, intervals ± 0.002), and 0.015
    and 0.02 tie on rows 1–12 (0.299 and 0.284 at the tolerance 1e-3, intervals overlapping).
``region``
    ``"rollback"`` (default): an iteration after which some point has left its allowable region
    ‖x(p_j) − origin_j‖ ≤ T_j is undone and the run stops (testAbortCriteria 1). ``"freeze"``: moves that
    would leave the region are rejected one by one and the run continues.
``order``
    ``"sequential"`` (default): the pseudo-code's in-place Gauss–Seidel sweep; each point sees its
    neighbours' new positions. ``"simultaneous"``: a Jacobi-style sweep: redundant points are deleted first
    (in index order), then every free point's move is computed against the curve as it is at that moment (one
    snapshot for all), then the moves are applied in index order, each only if it still keeps the adjacency
    invariant and passes the safeguard against the neighbours' already applied moves.
``target_band``
    testAbortCriteria 2, "desired overall curvature reached": ``"none"`` (default) stops at the first
    iteration with K ≤ t·K0; ``"tau"`` (the earlier default) once K ≤ (1 + τ)·t·K0. The paper's own numbers
    choose ``"none"``: every t = 0.5 row of Table 1 ends below 0.5 (0.48, 0.48, 0.48, 0.47, 0.44), while the
    band stops at 0.53–0.55 (``docs/reconstruction.md``, "Dynamics").
``fan_merge``
    ``"free"`` (default): the fan merge (H3) may replace a run of edge points by its vertex wherever that is
    shorter. ``"bounded"``: with a bounded step only if every point of the run lies within ``max_step`` edge
    lengths of the vertex, so no merge moves a point farther than one step (under parametric noise free
    merges make jumps of ~4·10⁻² at t = 0.5; bounded merges remove them but stall the clean zig-zag at
    K'/K0 ≈ 0.9 after 20 iterations, so not the default). Runs in the reference engine.
``straighten``
    ``"none"`` (default): the method as published. ``"sleeve"`` (an acceleration of ours, not in the paper):
    before each sweep, every run of free points with κ_d = 0 (all of them at t = 0) jumps to the shortest
    path through the triangle strip it crosses, including the fan on the inner side of each vertex point
    (the funnel algorithm, :mod:`meshlines.sleeve`), repeated until the curve gets no shorter. That is the
    limit of the per-point t = 0 moves on the run, reached at once: a one-sided bend of a long curve only
    redistributes its turning under single-point moves (Lemma 2), so the plain method converges to the
    geodesic diffusively, in a number of iterations growing with the square of the curve's point count
    (a 191-point Dijkstra path on a 99k-face saddle: +6.8 % in length after it stalls, +1.1 % after 20,000
    iterations), and it stays on vertices of positive curvature (+1.0 % on an icosphere). With
    ``"sleeve"`` both end on potpourri3d's edge-flip geodesic (equal length to 1e-6) in one or two
    iterations. Where the strip's shortest path wraps round a vertex whose angle on the other side is
    below π, the compiled :func:`meshlines._kernels_sleeve.geodesic_run` moves the strip to that side and
    repeats, so one pass crosses all the vertex layers between the curve and the geodesic (the Python
    single-strip passes, ``_Run._sleeve_engine = "python"``, move one layer per pass to the same limit, or
    on a torus to an equally short meridian). The runs are judged by the same safeguard as single moves
    (and fall back to the single strip when the released path fails a check), so the invariants hold. On
    open curves a run whose replacement the safeguard alone refuses is tried again in halves, down to
    single points (a long run can raise Σ|κ| as a whole while a part of it still shortens without: a
    151-point path on the hip mesh stalled at a sharp turn, 3.6× the geodesic's length, before), and a
    stretch along a boundary is one run (its boundary vertex points offer the spokes between their
    neighbours; one whose wedge is a single face holding both neighbours is cut across). Where the shortest
    path touches an anchor again inside the run, the detour from the anchor back to itself is dropped. The
    sweeps of this option run in the Python reference (``CurveSmoother`` hands the run to it). At t > 0
    only the points with κ⁰ = 0 take part. A contractible closed loop has no geodesic to go to: the
    shortening contracts it until the allowable region binds, and never below three points. The releases
    stop where the path would leave a point's allowable region; an iteration whose sweep leaves a region
    (``region="rollback"``) keeps its straightening, and the run stops there. The ``geodesic`` study
    compares the three on random cubic surfaces and the cow and fandisk meshes.

The monotonicity safeguard of docs/method.md §2.10 accepts a move only if the local sum Σ|κ| over the moved point and
its neighbours does not grow by more than ``safeguard_tol`` (relative, default 0.05) of that local sum; the
largest accepted increase is reported as ``max_local_increase``. A second, whole-iteration guard keeps the
source's claim that the curvature decreases: an iteration after which K > K_prev·(1 + ``growth_tol``)
(default 1e-3) is undone and redone once with the strict per-move tolerance (``growth_tol``); only if that
still grows K does the run stop with reason ``"curvature_increase"`` (the property tests check
K(it + 1) ≤ K(it)·(1 + growth_tol)). On the Table 1 rows 1–12 the guard never fires (identical results
with growth_tol = 0.05); on rows 13–15 (δ = 0.75, heavy noise) it stops about a quarter of the t = 0 runs
early, changing mean K' by about 1 %.
Without a tolerance vertex splits at vertices with θ ≠ 2π deadlock (docs/method.md §2.10 [CHECKED]): at a cone vertex
(θ < 2π) the vertex measure (2π/θ)(θ/2 − θ_S) is smaller than the planar turning π − θ_S of any split
chain close to the vertex, so a small split always looks worse by about (2π/θ − 1)·θ_S. Geometric noise
0.01 makes such defects of a few per cent, and with 1e-3 (the previous default) curves stay stuck on them
(Table 1 row 12, t = 0: K'/K0 = 0.14, paper 0.04); 5 % unblocks them (0.039) and leaves the clean rows
unchanged. Larger tolerances were not tried: they weaken the monotone decrease further.

Allowable radius T_i = maximum distance from the original vertex to the vertices of its k-ring (``rings``,
default 2). Split points copy (origin, T); merged points take the maximum T and the origin of the point with
that maximum; a deleted redundant point passes its κ_d to its free neighbours (half each).

Only points that want to move change (ours, the reading of "reduce the curvature towards the target"): a point
is deleted as redundant (R3), merged into a fan vertex (H3) or removed as a hairpin tip (H2b) only if its |κ|
fails the τ test against its own κ_d, exactly as a move or split requires. So t = 1 (κ_d = |κ⁰|) returns the
input unchanged; before this rule the redundancy deletion cut corners of curves already at their target
(t = 1 lowered K by 2–16 % on farthest-point curves of real meshes and could delete a pick). On the Table 1
clean rows the rule changes nothing (identical runs); on one noisy fingerprint case K' moved by 0.4 %.
**Hairpins (H2b)**: a free point whose two neighbours coincide (the curve retraces itself, |κ| = π) is removed
with its duplicate neighbour, the survivor taking the three κ_d; the straightening (``straighten="sleeve"``)
never accepts a path that creates one.

Mesh boundaries: the sweep never moves points onto boundary vertices and does not split vertex points at
boundary vertices; ``straighten="sleeve"`` may pass through a boundary vertex and moves a curve off one
across the side inside its fan, so t = 0 reaches the geodesic on meshes with boundary too. Open curves keep
their two end points fixed (``pinned`` adds more); closed curves move every point.

Implementation
--------------
The class ``_Run`` below is the readable reference of the method, on :class:`SurfacePoint` objects. Runs are
executed by a compiled engine (``methods/_lawonn2014_sweep.py``, numba) that performs the same algorithm on
arrays and gives bit-identical results (the same points, history, statistics; tested against ``_Run`` and
against fingerprints recorded before the engine existed, ``tests/methods/test_lawonn2014_engine.py``). The
reference still runs ``order="simultaneous"``, curves with face points, and any run the engine hands back
(status FALLBACK: cases where the reference would raise). The engine is compiled once per machine and source
version (about 25 s) and cached next to the module; a new process loads it in about 0.2 s.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int
from meshlines.geometry import (
    angular_coordinate,
    edge_unfolding,
    geodesic_curvature,
    point_xyz,
    turning_angle_2d,
    unfold_point,
    vertex_list,
)
from meshlines.initial_curves import curve_on_mesh
from meshlines.mesh import Mesh, require_manifold
from meshlines.sleeve import strip_shortest_path
from meshlines.surface_curve import EDGE, VERTEX, SurfaceCurve, SurfacePoint, point_faces

from . import _lawonn2014_sweep as _sweep

__all__ = ["CurveSmoother", "SmoothingResult", "smooth_curve"]

_EPS_S = 1e-6  # edge parameter snapping tolerance (relative to the edge)
_EPS_THETA = 1e-6  # side-angle admissibility margin below π
_EPS_KAPPA = 1e-9  # |κ| treated as zero when the desired curvature is zero
_BISECT = 40
_SLEEVE_PASSES = 200  # strip passes per iteration with straighten="sleeve"
_HISTORY_CHUNK = 1024  # iterations per call of the compiled engine (the history is allocated per chunk)

DESIRED = ("per_point", "length_weighted", "uniform", "shrink", "lowpass")
TAU_MODES = ("curvature", "angle")
STEPS = ("desired", "full", "damped", "fixed", "bounded", "bounded_full")
REGIONS = ("rollback", "freeze")
ORDERS = ("sequential", "simultaneous")
TARGET_BANDS = ("tau", "none")
STRAIGHTEN = ("none", "sleeve")
FAN_MERGES = ("free", "bounded")


def _desired_crossing(P, Q, ell, s, s_end, kd):
    """Edge parameter in [s, s_end] where the unfolded turning angle at X = (u·ℓ, 0) equals ``kd``.

    The points X with inscribed angle ∠PXQ = β* = π − κ_d lie on a circle through P and Q of radius
    |PQ| / (2 sin β*), centred on the bisector of PQ at signed distance (|PQ|/2)·cot β* towards X's side
    (docs/method.md §2.10); the answer is the root of that circle on the edge line within [s, s_end]. Returns None when
    there is no such root (the caller then bisects).
    """
    beta = math.pi - kd
    sb = math.sin(beta)
    if sb <= 1e-12:
        return None
    dx, dy = Q[0] - P[0], Q[1] - P[1]
    L = math.hypot(dx, dy)
    if L <= 0:
        return None
    mx, my = 0.5 * (P[0] + Q[0]), 0.5 * (P[1] + Q[1])
    nx, ny = -dy / L, dx / L
    X0 = s * ell
    side = 1.0 if nx * (X0 - mx) + ny * (0.0 - my) >= 0 else -1.0
    g = 0.5 * L * math.cos(beta) / sb
    cx, cy = mx + side * nx * g, my + side * ny * g
    R = 0.5 * L / sb
    disc = R * R - cy * cy
    if disc < 0:
        return None
    lo, hi = (s, s_end) if s <= s_end else (s_end, s)
    tol = 1e-12
    best = None
    for x in (cx - math.sqrt(disc), cx + math.sqrt(disc)):
        u = x / ell
        if lo - tol <= u <= hi + tol:
            u = min(max(u, lo), hi)
            if best is None or abs(u - s) < abs(best - s):
                best = u
    return best


def _lowpass_targets(signed0, fixed, total, passes, closed):
    """``desired="lowpass"``: κ_d,i = c·|LP(κ⁰)_i| with Σ κ_d,i = ``total`` (see the module documentation)."""
    x = np.array([0.0 if f else float(k) for k, f in zip(signed0, fixed)])
    for _ in range(passes):
        if closed:
            x = 0.25 * np.roll(x, 1) + 0.5 * x + 0.25 * np.roll(x, -1)
        else:
            y = 0.5 * x
            y[1:] += 0.25 * x[:-1]
            y[:-1] += 0.25 * x[1:]
            x = y
    a = np.where(np.asarray(fixed), 0.0, np.abs(x))
    s_all = float(a.sum())
    if s_all <= 0.0 or total <= 0.0:
        return [0.0] * len(a)
    return [float(v) for v in a * (total / s_all)]


def _shrunk_targets(kappa0, total):
    """``desired="shrink"``: κ_d,i = max(|κ⁰_i| − c, 0) with the c >= 0 for which Σ κ_d,i = ``total``.

    Soft thresholding of the initial curvatures: small turns (noise kinks) get the target 0, large turns keep
    what is left of theirs; equal turns get equal targets (then it is ``per_point``). ``total`` >= Σ|κ⁰|
    gives c = 0; ``total`` <= 0 gives all zeros.
    """
    a = [abs(float(k)) for k in kappa0]
    s_all = sum(a)
    if total >= s_all:
        return a
    if total <= 0.0:
        return [0.0] * len(a)
    srt = sorted(a, reverse=True)
    acc = 0.0
    c = 0.0
    for k, v in enumerate(srt, start=1):
        acc += v
        c = (acc - total) / k
        nxt = srt[k] if k < len(srt) else 0.0
        if nxt <= c <= v:
            break
    return [max(v - c, 0.0) for v in a]


class _CP:
    """A curve point during smoothing: surface point plus the per-point bookkeeping of the method."""

    __slots__ = ("sp", "origin", "T", "kd", "fixed", "start")

    def __init__(self, sp, origin, T, kd, fixed=False, start=None):
        self.sp = sp
        self.origin = origin
        self.T = T
        self.kd = kd
        self.fixed = fixed
        self.start = start

    def copy(self):
        return _CP(self.sp, self.origin, self.T, self.kd, self.fixed, self.start)


@dataclass
class SmoothingResult:
    """Outcome of one smoothing run.

    Attributes
    ----------
    curve : SurfaceCurve
        The smoothed curve (a valid surface curve on the input mesh).
    initial : SurfaceCurve
        The initial curve.
    reason : str
        Why the run stopped: ``"target_reached"``, ``"no_decrease"``, ``"allowable_region"`` (the last
        iteration was rolled back), ``"curvature_increase"``, ``"geodesic"`` (t = 0 with
        ``straighten="sleeve"``: the curve passed the geodesic certificate, :attr:`geodesic_gap`),
        ``"contracted"`` (``straighten="sleeve"`` on a contractible loop without a binding region: the
        iteration that folded the loop onto itself was undone) or ``"max_iterations"``.
    iterations : int
        Number of completed (not rolled back) iterations.
    K0, K : float
        Total absolute geodesic curvature before and after.
    desired_total : float
        t·K0, the globally desired curvature.
    history : list of dict
        One entry per iteration (index 0 is the initial state): ``iteration``, ``K``, ``n_points``,
        ``moves``, ``splits``, ``merges``, ``deletions``, ``max_displacement``.
    origins, radii : (N, 3) and (N,) ndarray
        Each final point's original position and allowable radius (for region checks).
    max_local_increase : float
        The largest accepted local increase of Σ|κ| (relative), bounded by the safeguard tolerance.
    params : dict
        The parameters used.
    seconds : float
        Wall time of the smoothing loop (without the per-mesh precomputation).
    fixed : (N,) ndarray of bool
        Which final points were held (end points of an open curve, ``pinned`` points).
    """

    curve: SurfaceCurve
    initial: SurfaceCurve
    reason: str
    iterations: int
    K0: float
    K: float
    desired_total: float
    history: list = field(default_factory=list)
    origins: np.ndarray | None = None
    radii: np.ndarray | None = None
    max_local_increase: float = 0.0
    params: dict = field(default_factory=dict)
    seconds: float = 0.0
    fixed: np.ndarray | None = None

    @property
    def ratio(self) -> float:
        """K / K0 (NaN when K0 = 0)."""
        return self.K / self.K0 if self.K0 > 0 else float("nan")

    @property
    def geodesic_gap(self) -> Any:
        """Local-optimality certificate of the result as a geodesic with its fixed points held
        (:func:`meshlines.metrics.geodesic_gap`): ``.gap`` in radians (0 = locally shortest), ``.worst``,
        ``.certified`` (gap ≤ 1e-6 rad). Meaningful for t = 0, τ = 0."""
        from meshlines.metrics import geodesic_gap

        return geodesic_gap(self.curve, fixed=self.fixed)


class CurveSmoother:
    """Reusable smoothing solver for one mesh (convention 8).

    The per-mesh data (the engine's topology tables, edge unfoldings, one-rings, k-ring radii) are computed
    on first use and cached on the solver, so smoothing many curves or parameter settings on one mesh pays
    for them once.

    Parameters
    ----------
    mesh : Mesh
        A manifold triangle mesh (constructed with the manifold checks on).

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> from meshlines.methods import CurveSmoother
    >>> n = 9
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), 0.1 * np.sin(3 * x.ravel())]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> solver = CurveSmoother(Mesh(V, F))
    >>> res = solver.smooth([1 * n + 1, 3 * n + 6, 7 * n + 2], t=0.1, iterations=30)
    >>> res.K < res.K0
    True
    """

    def __init__(self, mesh: Mesh) -> None:
        mesh = require_manifold(mesh, what="the smoothing method")
        self.mesh = mesh
        self._radius_cache: dict[Any, Any] = {}
        self._tables = None
        self._sleeve_tables = None
        self._reported = [0]

    # "compiled": the numba engine of ``_lawonn2014_sweep`` (bit-identical results); "reference": the original
    # Python sweep ``_Run``, kept as the readable reference, for ``order="simultaneous"`` and as the fallback
    _engine = "compiled"

    # ------------------------------------------------------------------------------------------------
    # public entry point
    def smooth(
        self,
        curve: SurfaceCurve | Sequence[int],
        *,
        t: float = 0.1,
        tau: float = 0.1,
        iterations: int = 20,
        rings: int | None = 2,
        closed: bool = False,
        desired: str = "per_point",
        tau_mode: str = "curvature",
        step: str = "bounded",
        damping: float = 0.07,
        max_step: float = 0.0175,
        region: str = "rollback",
        order: str = "sequential",
        target_band: str = "none",
        safeguard_tol: float = 0.05,
        growth_tol: float = 1e-3,
        lemma2_shortcut: bool = True,
        patience: int = 3,
        straighten: str = "none",
        fan_merge: str = "free",
        full_below: float = 0.0,
        lowpass_passes: int = 2,
        pinned: str | Sequence[int] | None = None,
        callback: Callable[..., Any] | None = None,
    ) -> SmoothingResult:
        """Smooth ``curve`` (a :class:`SurfaceCurve`, or control vertex ids joined by Dijkstra paths).

        Parameters
        ----------
        curve : SurfaceCurve or sequence of int
            The initial curve, or control vertices (then ``closed`` says whether to close the loop).
        t : float in [0, 1]
            Globally desired curvature fraction: the run aims at K'/K0 ≈ t.
        tau : float >= 0
            Tolerance τ of the relocation test (0.1 = 10 %).
        iterations : int >= 1
            Maximum number of smoothing iterations n.
        rings : int >= 1 or None
            k of the allowable region (k-ring radius of each original vertex). ``None``: no allowable
            region, every point may go anywhere (use it with t = 0 and ``straighten="sleeve"`` to reach the
            geodesic; with a region the t = 0 result is the curve the region lets through, and
            :attr:`SmoothingResult.geodesic_gap` says how far that is from a geodesic).
        desired, tau_mode, step, region, order, target_band, fan_merge : str
            Reconstruction choices, see the module documentation.
        damping : float in (0, 1]
            Step factor for ``step="damped"`` and ``step="fixed"``.
        max_step : float in (0, 1]
            Step cap for ``step="bounded"``: per relocation a point moves at most ``max_step`` times the
            length of the edge it moves along.
        full_below : float in [0, 1]
            With a bounded step, moves whose desired displacement is at most this many edge lengths are not
            capped (0, the default: every move is capped).
        lowpass_passes : int >= 1
            Passes of the (1, 2, 1)/4 filter for ``desired="lowpass"`` (ignored otherwise).
        safeguard_tol : float >= 0
            Relative tolerance of the per-move monotonicity safeguard (on the local sum of |κ|).
        growth_tol : float >= 0
            Whole-iteration guard: an iteration after which K exceeds the previous K·(1 + growth_tol) is
            undone and redone once with the per-move tolerance lowered to ``growth_tol``; if K still grows the
            iteration is undone and the run stops (reason ``"curvature_increase"``). So K never grows by more
            than this fraction per iteration, whatever the per-move tolerance lets single moves do.
        lemma2_shortcut : bool
            Skip the per-move safeguard for edge moves whose neighbours p_{i±1}, p_{i±2} are all edge points,
            where Lemma 2 (docs/method.md §2.10) guarantees Σ|κ| cannot grow (default True; the whole-iteration guard
            still applies). ``False`` evaluates the safeguard for every move.
        patience : int >= 1
            The "no further decrease" criterion fires after this many consecutive iterations whose
            decrease of K is below 1e-6·K0 (a single iteration can stall within the safeguard tolerance
            while the curve still moves).
        straighten : {"none", "sleeve"}
            ``"sleeve"`` accelerates t = 0 on long curves: before each sweep, every run of free edge points
            whose desired curvature is zero jumps to the shortest path through its triangle strip (see the
            module documentation). ``"none"`` (default) is the method as published.
        pinned : None, "picks" or sequence of int, optional
            Points held fixed besides the end points of an open curve (the paper's setting, ``None``, the
            default). ``"picks"``: the curve's control vertices (``curve.picks``, set by
            :func:`~meshlines.initial_curves.dijkstra_curve`), for contours drawn through landmarks; a
            sequence: those curve point indices. A pinned point is never moved, split, merged away or
            deleted, so the result passes through it.
        callback : callable, optional
            Called as ``callback(iteration, curve)`` with a validated :class:`SurfaceCurve` after every
            completed iteration (for live displays and invariant checks).

        Returns
        -------
        SmoothingResult
        """
        m = self.mesh
        t = check_in_range(t, 0.0, 1.0, name="t")
        tau = check_in_range(tau, 0.0, None, name="tau")
        iterations = check_int(iterations, name="iterations", minimum=1)
        rings = None if rings is None else check_int(rings, name="rings", minimum=1)
        desired = check_choice(desired, DESIRED, name="desired")
        tau_mode = check_choice(tau_mode, TAU_MODES, name="tau_mode")
        step = check_choice(step, STEPS, name="step")
        region = check_choice(region, REGIONS, name="region")
        order = check_choice(order, ORDERS, name="order")
        target_band = check_choice(target_band, TARGET_BANDS, name="target_band")
        damping = check_in_range(damping, 0.0, 1.0, name="damping", lo_open=True)
        max_step = check_in_range(max_step, 0.0, 1.0, name="max_step", lo_open=True)
        safeguard_tol = check_in_range(safeguard_tol, 0.0, None, name="safeguard_tol")
        growth_tol = check_in_range(growth_tol, 0.0, None, name="growth_tol")
        if not isinstance(lemma2_shortcut, bool):
            raise TypeError(f"lemma2_shortcut: expected a bool, got {type(lemma2_shortcut).__name__}")
        patience = check_int(patience, name="patience", minimum=1)
        straighten = check_choice(straighten, STRAIGHTEN, name="straighten")
        fan_merge = check_choice(fan_merge, FAN_MERGES, name="fan_merge")
        full_below = check_in_range(full_below, 0.0, 1.0, name="full_below")
        lowpass_passes = check_int(lowpass_passes, name="lowpass_passes", minimum=1)
        curve = curve_on_mesh(m, curve, closed=closed)
        pinned = _check_pinned(pinned, curve)
        params = dict(
            t=t,
            tau=tau,
            iterations=iterations,
            rings=rings,
            desired=desired,
            tau_mode=tau_mode,
            step=step,
            damping=damping,
            max_step=max_step,
            region=region,
            order=order,
            target_band=target_band,
            safeguard_tol=safeguard_tol,
            growth_tol=growth_tol,
            patience=patience,
            lemma2_shortcut=lemma2_shortcut,
            straighten=straighten,
            fan_merge=fan_merge,
            full_below=full_below,
            lowpass_passes=lowpass_passes,
            pinned=pinned,
        )
        if callback is not None and not callable(callback):
            raise TypeError(f"callback: expected a callable, got {type(callback).__name__}")
        engine = check_choice(self._engine, ("compiled", "reference"), name="_engine")
        fast = None
        if engine == "compiled":
            # the allowable radii by the compiled breadth-first search (the values the reference computes)
            self._fill_radius_cache(curve.points, rings)
        if engine == "compiled" and _CompiledRun.supports(curve, params):
            # per-mesh and per-curve precomputation: engine tables, the initial state
            fast = _CompiledRun(self, curve, params, self._sweep_tables())
            fast.callback = callback
            if not fast.initialize():
                fast = None
        run = None
        if fast is None:
            run = _Run(self, curve, params)
            run.callback = callback
        tic = time.perf_counter()
        if fast is not None and not fast.execute():
            # a case the compiled engine leaves to the reference: run that from the start (same results);
            # iterations the callback has already seen are not reported twice
            fast = None
            run = _Run(self, curve, params)
            run.callback = _after(callback, self._reported)
        if fast is None:
            run.execute()
        seconds = time.perf_counter() - tic
        self._last_engine = (
            "compiled" if fast is not None else engine if engine == "reference" else "fallback"
        )
        return (fast or run).result(seconds)

    def _sweep_tables(self):
        """Per-mesh arrays of the compiled engine (topology, corner angles, lazily filled caches)."""
        if self._tables is None:
            self._tables = _sweep.mesh_tables(self.mesh)
        return self._tables

    # ------------------------------------------------------------------------------------------------
    def _geodesic_run(self, a, edges, owner, b, T, origin):
        """:func:`meshlines._kernels_sleeve.geodesic_run` for a run of ``straighten="sleeve"``: (surface point
        per portal, owner per portal), or None where the compiled path declines (not a strip, degenerate, or
        outside the allowable regions from the start). ``T`` and ``origin``: the allowable region of every
        curve point (the owners index them)."""
        from meshlines import _kernels_sleeve as ks

        m = self.mesh
        if self._sleeve_tables is None:
            E = np.asarray(m.edges, dtype=np.int64)
            self._sleeve_tables = (
                np.ascontiguousarray(m.V, dtype=np.float64),
                np.ascontiguousarray(m.F, dtype=np.int64),
                np.ascontiguousarray(m.edge_faces, dtype=np.int64),
                np.ascontiguousarray(m.corner_angles, dtype=np.float64),
                ks.vertex_angle_sums(m),
                np.ascontiguousarray(m.is_boundary_vertex, dtype=np.bool_),
                np.ascontiguousarray(E[:, 0] * m.n_vertices + E[:, 1]),
            )
        anchors = np.zeros((2, 4))
        for row, p in enumerate((a, b)):
            if p.kind == VERTEX:
                anchors[row] = (0, p.verts[0], -1, 0.0)
            elif p.kind == EDGE:
                anchors[row] = (1, p.verts[0], p.verts[1], p.s)
            else:
                return None
        P0 = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        o0 = np.asarray(owner, dtype=np.int64)
        status, _, own, ck, ca, cb, cs, _ = ks.geodesic_run(
            *self._sleeve_tables, anchors, P0, o0, T, origin, 20 * len(P0) + 1000
        )
        if status != ks.OK:
            return None
        crossing = [
            SurfacePoint.vertex(int(x)) if k == 0 else SurfacePoint.edge(int(x), int(y), float(s))
            for k, x, y, s in zip(ck.tolist(), ca.tolist(), cb.tolist(), cs.tolist())
        ]
        return crossing, own.tolist()

    def _fill_radius_cache(self, points, rings):
        """Compute the allowable radii of all ``points`` not yet cached in one compiled breadth-first pass
        (the same values as :meth:`allowable_radius`, which then finds them in the cache)."""
        if rings is None:
            return  # no allowable region: allowable_radius answers inf without a search
        todo = list(
            {sp for sp in points if (sp, rings) not in self._radius_cache and sp.kind in (VERTEX, EDGE)}
        )
        if not todo:
            return
        m = self.mesh
        src = np.full((len(todo), 2), -1, np.int64)
        X = np.empty((len(todo), 3))
        for j, sp in enumerate(todo):
            src[j, : len(sp.verts)] = sp.verts
            X[j] = sp.position(m.V)
        A = m.vertex_adjacency
        indptr = np.ascontiguousarray(A.indptr, dtype=np.int64)
        indices = np.ascontiguousarray(A.indices, dtype=np.int64)
        V = np.ascontiguousarray(m.V, dtype=np.float64)
        radii = _sweep.allowable_radii(indptr, indices, V, src, X, int(rings))
        for sp, r in zip(todo, radii.tolist()):
            self._radius_cache[(sp, rings)] = r

    def allowable_radius(self, sp: SurfacePoint, rings: int | None) -> float:
        """computeAllowableRegion for one initial point: max distance to the vertices of its k-ring."""
        if rings is None:
            return math.inf
        key = (sp, rings)
        r = self._radius_cache.get(key)
        if r is None:
            m = self.mesh
            x = sp.position(m.V)
            ring = set()
            for v in sp.verts:
                ring.update(m.k_ring(v, rings))
            ring = np.fromiter(ring, dtype=np.int64)
            r = float(np.max(np.linalg.norm(m.V[ring] - x, axis=1)))
            self._radius_cache[key] = r
        return r


def _check_pinned(pinned, curve):
    """The curve indices ``pinned=`` names, validated, as a sorted tuple."""
    if pinned is None:
        return ()
    if isinstance(pinned, str):
        if pinned != "picks":
            raise ValueError(f"pinned: unknown option {pinned!r}; expected None, 'picks' or point indices")
        if curve.picks is None:
            raise ValueError(
                "pinned='picks': this curve has no picks (curves from dijkstra_curve or a curve JSON with "
                "'picks' have them); pass the point indices instead"
            )
        return tuple(sorted(set(curve.picks)))
    try:
        items = list(pinned)
    except TypeError as e:
        raise TypeError(
            f"pinned: expected None, 'picks' or a sequence of point indices, got {pinned!r}"
        ) from e
    idx = [check_int(k, name=f"pinned[{i}]") for i, k in enumerate(items)]
    bad = [k for k in idx if not 0 <= k < len(curve)]
    if bad:
        raise ValueError(f"pinned: point indices {bad} out of range [0, {len(curve)})")
    return tuple(sorted(set(idx)))


def smooth_curve(mesh: Mesh, curve: SurfaceCurve | Sequence[int], **params: Any) -> SmoothingResult:
    """Smooth a surface curve with the method of Lawonn et al. (2014) in one call.

    Builds a :class:`CurveSmoother` for ``mesh`` and calls :meth:`CurveSmoother.smooth`; see there for the
    parameters (``t``, ``tau``, ``iterations``, ``rings``, and the reconstruction options).

    References
    ----------
    K. Lawonn, R. Gasteiger, C. Rössl, B. Preim. Adaptive and robust curve smoothing on surface meshes.
    Computers & Graphics 40 (2014) 22–35. doi:10.1016/j.cag.2014.01.004

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> from meshlines.methods import smooth_curve
    >>> n = 11
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> mesh = Mesh(V, F)
    >>> res = smooth_curve(mesh, [n + 1, 5 * n + 9], t=0.0, tau=0.0, iterations=300, rings=8, step="desired")
    >>> chord = np.linalg.norm(mesh.V[5 * n + 9] - mesh.V[n + 1])
    >>> bool(res.curve.length < 1.001 * chord < res.initial.length)  # t = 0 on a plane: the straight segment
    True
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return CurveSmoother(mesh).smooth(curve, **params)


# ====================================================================================================
class _Run:
    """State of one smoothing run (kept separate from the reusable solver)."""

    # straighten="sleeve": "compiled" tries the compiled shortest path with vertex releases first; "python"
    # only the single-strip passes of meshlines.sleeve (slower, the same limit; tested against each other)
    _sleeve_engine = "compiled"

    def __init__(self, solver, curve, params):
        self.solver = solver
        self.mesh = solver.mesh
        self.V = solver.mesh.V
        self.p = params
        self.closed = curve.closed
        self.initial = curve
        self.stats = dict(moves=0, splits=0, merges=0, deletions=0)
        self.max_local_increase = 0.0
        self.callback = None
        self._memo = {}
        self.VL = vertex_list(solver.mesh)
        self._spoke_cache = {}
        self.revisits = {}  # vertex -> how often the curve was moved back onto it
        self._sleeve_pass = 0  # straighten="sleeve": passes so far (alternates the side of saddle vertices)
        self._sleeve_turn = 0  # and how often a closed loop of members got a moved anchor
        self.initialize(curve)

    # --------------------------------------------------------------------------------------------
    # initialize / computeDesiredAngles / computeAllowableRegion
    def initialize(self, curve):
        p = self.p
        pts = []
        for sp in curve.points:
            x = self.xyz(sp)
            pts.append(_CP(sp, x, self.solver.allowable_radius(sp, p["rings"]), 0.0))
        if not self.closed:
            pts[0].fixed = pts[-1].fixed = True
        for k in p["pinned"]:
            pts[k].fixed = True
        self.pts = pts
        signed0 = self.curvatures()
        kappa0 = [abs(k) for k in signed0]
        self.K0 = float(sum(kappa0))
        self.L0 = self.length()
        self.N0 = len(pts)
        self.compute_desired_angles(kappa0, signed0)

    def compute_desired_angles(self, kappa0=None, signed0=None):
        """computeDesiredAngles: the per-point desired curvature κ_d,i (the desired angle follows from it)."""
        t, mode = self.p["t"], self.p["desired"]
        pts = self.pts
        if mode == "per_point":
            for cp, k in zip(pts, kappa0):
                cp.kd = t * k
        elif mode == "shrink":
            kd = _shrunk_targets([0.0 if cp.fixed else k for cp, k in zip(pts, kappa0)], t * self.K0)
            for cp, k in zip(pts, kd):
                cp.kd = k
        elif mode == "lowpass":
            fixed = [cp.fixed for cp in pts]
            kd = _lowpass_targets(signed0, fixed, t * self.K0, self.p["lowpass_passes"], self.closed)
            for cp, k in zip(pts, kd):
                cp.kd = k
        elif mode == "uniform":
            n_free = sum(1 for cp in pts if not cp.fixed) or 1
            for cp in pts:
                cp.kd = 0.0 if cp.fixed else t * self.K0 / n_free
        else:  # length_weighted, recomputed each iteration
            dens = t * self.K0 / self.L0 if self.L0 > 0 else 0.0
            n = len(pts)
            X = [cp.sp.position(self.V) for cp in pts]
            for i, cp in enumerate(pts):
                if cp.fixed:
                    cp.kd = 0.0
                    continue
                a = X[i - 1] if (i > 0 or self.closed) else X[i]
                b = X[(i + 1) % n] if (i < n - 1 or self.closed) else X[i]
                cp.kd = dens * 0.5 * (np.linalg.norm(X[i] - a) + np.linalg.norm(b - X[i]))
        if mode in ("per_point", "shrink", "lowpass") and kappa0 is None:
            raise RuntimeError("per-point desired curvature needs the initial curvatures")

    # --------------------------------------------------------------------------------------------
    # helpers
    def xyz(self, sp):
        """Position of a surface point as a float triple."""
        return point_xyz(self.VL, sp)

    def nbr(self, i):
        n = len(self.pts)
        return (i - 1) % n, (i + 1) % n

    def movable(self, i):
        return not self.pts[i].fixed

    def kappa_at(self, i, pts=None):
        pts = self.pts if pts is None else pts
        n = len(pts)
        if not self.closed and (i == 0 or i == n - 1):
            return 0.0
        return geodesic_curvature(self.mesh, pts[(i - 1) % n].sp, pts[i].sp, pts[(i + 1) % n].sp)

    def abs_kappa_at(self, i, pts=None):
        pts = self.pts if pts is None else pts
        n = len(pts)
        if not self.closed and (i == 0 or i == n - 1):
            return 0.0
        return self._kap(pts[(i - 1) % n].sp, pts[i].sp, pts[(i + 1) % n].sp)

    def curvatures(self):
        return [self.kappa_at(i) for i in range(len(self.pts))]

    def total(self):
        return float(sum(self.abs_kappa_at(i) for i in range(len(self.pts))))

    def length(self, pts=None):
        X = np.array([cp.sp.position(self.V) for cp in (self.pts if pts is None else pts)])
        if self.closed:
            X = np.vstack([X, X[:1]])
        return float(np.linalg.norm(np.diff(X, axis=0), axis=1).sum())

    def _kap(self, a, b, c):
        # |κ| of b between a and c, memoised: the sweep re-evaluates the same triples many times
        key = (a, b, c)
        k = self._memo.get(key)
        if k is None:
            k = abs(geodesic_curvature(self.mesh, a, b, c))
            self._memo[key] = k
        return k

    def window(self, i, replacement):
        """Surface points around index i with point i replaced by ``replacement`` (a list), plus flags."""
        pts, n = self.pts, len(self.pts)
        closed = self.closed
        before = []
        after = []
        # two points of context on each side (the neighbours' curvature depends on their other neighbour)
        for d in (2, 1):
            j = i - d
            if closed or j >= 0:
                before.append(pts[j % n].sp)
        for d in (1, 2):
            j = i + d
            if closed or j < n:
                after.append(pts[j % n].sp)
        seq = before + list(replacement) + after
        # prepend/append sentinels so _sum_window counts exactly the neighbours and the replacement
        left_end = not closed and i - 1 == 0  # neighbour i-1 is the fixed first point
        right_end = not closed and i + 1 == n - 1
        if len(before) < 2:
            seq = [None] * (2 - len(before)) + seq
        if len(after) < 2:
            seq = seq + [None] * (2 - len(after))
        return seq, left_end, right_end

    def local_change(self, i, replacement):
        """(before, after) of Σ|κ| over p_{i-1}, p_i (or its replacement) and p_{i+1}."""
        old_seq, le, re = self.window(i, [self.pts[i].sp])
        new_seq, _, _ = self.window(i, replacement)
        return self._sum_window(old_seq, le, re), self._sum_window(new_seq, le, re)

    def _sum_window(self, seq, left_end, right_end):
        total = 0.0
        last = len(seq) - 2
        for j in range(1, len(seq) - 1):
            if seq[j - 1] is None or seq[j + 1] is None or seq[j] is None:
                continue
            if (j == 1 and left_end) or (j == last and right_end):
                continue
            total += self._kap(seq[j - 1], seq[j], seq[j + 1])
        return total

    def accept(self, before, after):
        tol = self.p["safeguard_tol"] * max(before, 1e-12)
        if after <= before + tol:
            if after > before:
                self.max_local_increase = max(self.max_local_increase, (after - before) / max(before, 1e-12))
            return True
        return False

    def in_region(self, cp, sp):
        return math.dist(self.xyz(sp), cp.origin) <= cp.T * (1 + 1e-12)

    def tau_test(self, kappa, kd, inner_angle=None, theta=2 * math.pi):
        """Relocate only if the current curvature exceeds the desired one by more than τ."""
        tau = self.p["tau"]
        if self.p["tau_mode"] == "curvature":
            if kd <= 0.0:
                return kappa > _EPS_KAPPA
            return kappa > kd and kappa - kd > tau * kd
        # angle reading: desired inner angle φ from Polthier's formula solved for the side angle
        phi = (theta / 2) * (1 - kd / math.pi)
        if inner_angle is None:
            inner_angle = (theta / 2) * (1 - kappa / math.pi)
        return inner_angle < phi and (phi - inner_angle) > tau * phi

    def boundary_vertex(self, v):
        return bool(self.mesh.is_boundary_vertex[v])

    # --------------------------------------------------------------------------------------------
    # the main loop
    def execute(self):
        """The main loop of the pseudo-code: sweep, testAbortCriteria, handleCriticalVertices."""
        p = self.p
        self.history = [self._hist(0, self.K0, 0.0)]
        self.K_prev = self.K0
        self.stalled = 0
        self.reason = "max_iterations"
        self.iters = 0
        for it in range(1, p["iterations"] + 1):
            if p["desired"] == "length_weighted":
                self.compute_desired_angles()
            saved = ([cp.copy() for cp in self.pts], dict(self.stats), self.stalled, self.max_local_increase)

            move_tol = p["safeguard_tol"]
            kept = None
            for _attempt in range(2):
                for cp in self.pts:
                    cp.start = self.xyz(cp.sp)
                straightened = None
                if p["straighten"] == "sleeve":
                    self.straighten_runs()
                    straightened = ([cp.copy() for cp in self.pts], dict(self.stats), self.max_local_increase)
                self.sweep()
                reason = self.test_abort_criteria()
                if reason == "allowable_region":
                    if straightened is not None:
                        # the sweep left the region, the straightening (checked point by point) did not: keep
                        # the straightened curve if it is within the whole-iteration growth bound
                        self.pts = [cp.copy() for cp in straightened[0]]
                        self.stats, self.max_local_increase = dict(straightened[1]), straightened[2]
                        K = self.total()
                        if self.length() < self.length(saved[0]) and (
                            K <= self.K_prev * (1 + p["growth_tol"]) + 1e-12
                        ):
                            kept = K
                    break
                self.handle_critical_vertices()
                K = self.total()
                if K <= self.K_prev * (1 + p["growth_tol"]) + 1e-12:
                    break
                # the per-move safeguard bounds each move; several moves of one sweep can still add up beyond
                # the whole-iteration bound: undo the iteration and redo it once with the strict per-move
                # tolerance (growth_tol); if even that grows K, stop
                self._restore(saved)
                reason = "curvature_increase"
                p["safeguard_tol"] = min(move_tol, p["growth_tol"])
            p["safeguard_tol"] = move_tol
            if kept is not None:
                # stop at the region, with this iteration's straightening (straighten="sleeve")
                self.iters = it
                self.K_prev = kept
                self.history.append(self._hist(it, kept, self._max_disp()))
                self.reason = "allowable_region"
                break
            if reason is None or reason in ("target_reached", "no_decrease"):
                if p["straighten"] == "sleeve" and self._makes_hairpin(self.pts, 0, len(self.pts) - 1):
                    # a loop shortened onto itself (a contractible loop without a binding region, down to
                    # a back-and-forth H2b cannot remove): keep the last proper loop
                    reason = "contracted"
            if reason in ("allowable_region", "curvature_increase", "contracted"):
                # restore the curve of the previous iteration, so the result respects the region / monotonicity
                self._restore(saved)
                self.reason = reason
                break
            self.iters = it
            self.K_prev = K
            self.history.append(self._hist(it, self.K_prev, self._max_disp()))
            if reason is None and p["straighten"] == "sleeve" and p["t"] == 0.0 and self._certified():
                reason = "geodesic"  # nothing left to straighten: further sweeps cannot change the curve
            if reason is not None:
                self.reason = reason
                break

    def _certified(self):
        """The geodesic certificate of the current curve (:func:`meshlines.metrics.geodesic_gap`)."""
        from meshlines.metrics import geodesic_gap

        curve = SurfaceCurve(self.mesh, [cp.sp for cp in self.pts], closed=self.closed, validate=False)
        return geodesic_gap(curve, fixed=[cp.fixed for cp in self.pts]).certified

    def _restore(self, saved):
        """Put back the curve and bookkeeping saved at the start of an iteration."""
        self.pts = [cp.copy() for cp in saved[0]]
        self.stats = dict(saved[1])
        self.stalled = saved[2]
        self.max_local_increase = saved[3]

    def test_abort_criteria(self):
        """testAbortCriteria(p, T), evaluated after each sweep (docs/method.md §2.11); returns a reason or None.

        1. allowable region: some point is farther than T_j from its original point (``region="rollback"``);
        2. desired overall curvature reached: K <= (1 + τ)·t·K0 (``target_band="tau"``) or K <= t·K0
           (``target_band="none"``);
        3. no further decrease: K >= K_prev − 1e-6·K0 for ``patience`` consecutive iterations;
        (4. the iteration budget is the loop bound.)
        """
        p = self.p
        if p["region"] == "rollback" and not all(self.in_region(cp, cp.sp) for cp in self.pts):
            return "allowable_region"
        K = self.total()
        band = p["tau"] if p["target_band"] == "tau" else 0.0
        if K <= (1 + band) * p["t"] * self.K0 + 1e-12:
            return "target_reached"
        self.stalled = self.stalled + 1 if K >= self.K_prev - 1e-6 * self.K0 else 0
        if self.stalled >= p["patience"]:
            return "no_decrease"
        return None

    def _max_disp(self):
        d = 0.0
        for cp in self.pts:
            if cp.start is not None:
                d = max(d, math.dist(self.xyz(cp.sp), cp.start))
        return d

    def _hist(self, it, K, disp):
        if it > 0 and self.callback is not None:
            self.callback(it, SurfaceCurve(self.mesh, [cp.sp for cp in self.pts], closed=self.closed))
        h = dict(iteration=it, K=float(K), n_points=len(self.pts), max_displacement=disp)
        h.update(self.stats)
        return h

    def straighten_runs(self):
        """``straighten="sleeve"``: repeat :meth:`straighten_pass` until the curve gets no shorter (at most
        ``_SLEEVE_PASSES`` times). Each pass can only move the curve across the fans next to it, so a curve
        far from the geodesic needs many passes; they cost much less than sweeps."""
        before = self.length()
        for _ in range(_SLEEVE_PASSES):
            self.straighten_pass()
            after = self.length()
            if after >= before * (1 - 1e-12):
                break
            before = after

    def straighten_pass(self):
        """One pass: move runs of zero-target points onto their strip's shortest path.

        A run is a maximal sequence of free points with κ_d = 0 between two other curve points, its anchors.
        Each edge point contributes its edge as a portal; each vertex point v the spokes of its side with the
        smaller angle (getNeighborSets / selectNeighbor of the vertex split), so the strip contains the fan a
        split of v would cross. :func:`meshlines.sleeve.strip_shortest_path` gives the shortest path from
        anchor to anchor through that strip (the funnel algorithm): the limit of the t = 0 sweeps on the run
        with the anchors held, where a vertex point is split as soon as the straight line passes beside it.
        The path replaces the run only if it keeps the adjacency invariant, puts no free point on a boundary
        vertex, keeps every point in its allowable region, and passes the monotonicity safeguard on Σ|κ| over
        the anchors and the run. New points take the bookkeeping of the points whose portals they cross
        (several: merged as in H2; a split vertex: copied); points that reach an anchor merge into it.
        """
        m = self.mesh
        first_cp = self.pts[0]

        def portals_of(k):
            cp = self.pts[k]
            if cp.fixed or cp.kd > 0.0:
                return None
            if cp.sp.kind == EDGE:
                return [cp.sp.verts]
            if cp.sp.kind != VERTEX:
                return None
            v = cp.sp.verts[0]
            if self.boundary_vertex(v):
                # an open fan: only the wedge between the neighbours is surface on both sides of v; the
                # strip crosses it, on open curves also where the curve bends round v by π or more there (locally
                # shortest at v for now: the strip's shortest path then wraps round v and keeps it, but a
                # curve running along the boundary is one run, not a run per boundary vertex, so one
                # pass straightens it instead of peeling one boundary vertex per pass)
                ring = m.one_ring(v)
                ap = angular_coordinate(m, ring, self.pts[k - 1].sp)
                an = angular_coordinate(m, ring, self.pts[(k + 1) % len(self.pts)].sp)
                lo, hi = min(ap, an), max(ap, an)
                if self.closed and hi - lo >= math.pi - _EPS_THETA:
                    # loops keep such points as anchors: with them in the runs a loop round a vessel of
                    # the aneurysm mesh stopped 0.4 % off its closed geodesic instead of reaching it
                    return None
                eps = 1e-12 * ring.theta
                spokes = sorted(
                    ((phw - lo) if ap < an else (hi - phw), w)
                    for w, phw in zip(ring.spokes, ring.phi)
                    if lo + eps < phw < hi - eps
                )
                if spokes:
                    return [(v, w) for _, w in spokes]
                nb = (self.pts[k - 1].sp, self.pts[(k + 1) % len(self.pts)].sp)
                if not self.closed and point_faces(m, nb[0]) & point_faces(m, nb[1]):
                    return []  # the wedge is one face holding both neighbours: the path cuts across it
                return None
            _, sides = self.get_neighbor_sets_vertex(k)
            if not (sides[0][1] or sides[1][1]):
                return None
            if min(sides[0][0], sides[1][0]) < math.pi - _EPS_THETA:
                # a bend: the side with the smaller angle, which a split would cross; when no spoke lies
                # inside it (p_{i-1}, v, p_{i+1} share a face) and both neighbours are edge points, the path
                # cuts across that face: no portal, the point leaves the curve
                small = min(sides, key=lambda s: s[0])
                nb = (self.pts[k - 1].sp, self.pts[(k + 1) % len(self.pts)].sp)
                if not small[1] and nb[0].kind == EDGE and nb[1].kind == EDGE:
                    return []  # their edges are two edges of that face: the strip stays connected
                side = min((s for s in sides if s[1]), key=lambda s: s[0])[1]
            else:
                # locally shortest at v (both sides >= π, a saddle vertex): all such points of the pass
                # offer the same side (left on even passes, right on odd ones), so that a stretch of them
                # gives one wide strip instead of crossing over the curve at every vertex, and both sides
                # get their turn
                pick = sides[self._sleeve_pass % 2]
                side = pick[1] if pick[1] else sides[1 - self._sleeve_pass % 2][1]
            return [(v, w) for w, _ in side]

        forced = False
        if self.closed:
            # start the list at an anchor, so that no run wraps around the end of the list; a loop of
            # members only gets one, at a place that moves from pass to pass
            r = next((k for k in range(len(self.pts)) if portals_of(k) is None), None)
            if r is None:
                forced = True
                self._sleeve_turn += 1
                r = (self._sleeve_turn * (len(self.pts) // 3 + 1)) % len(self.pts)
            self.pts = self.pts[r:] + self.pts[:r]

        def assemble(lo, hi, plist):
            """Portals and owners of the members lo..hi (their portal lists in ``plist``)."""
            pts = self.pts
            edges, owner = [], []
            for j in range(lo, hi + 1):
                pj = plist[j]
                if pj and edges and j > lo and pts[j - 1].sp.kind == VERTEX and pts[j].sp.kind == VERTEX:
                    # two consecutive vertex points strip through different sides: the path crosses the
                    # edge between them
                    u, v = pts[j - 1].sp.verts[0], pts[j].sp.verts[0]
                    if not (set(m.edge_faces[m.edge_id(*edges[-1])]) & set(m.edge_faces[m.edge_id(*pj[0])])):
                        edges.append((u, v))
                        owner.append(j - 1)
                for e in pj:
                    if edges and {e[0], e[1]} == {edges[-1][0], edges[-1][1]}:
                        # the same edge crossed twice in a row: a fold (a spike of a vertex point between
                        # two points of one edge, which a release can leave behind); the shortest path
                        # crosses it neither time
                        edges.pop()
                        owner.pop()
                        continue
                    edges.append(e)
                    owner.append(j)
            return edges, owner

        def attempt(ia, ib, plist):
            """Replace the run between anchors ia and ib; where no candidate passes the checks, try its two
            halves (right first, so the left half's indices stay valid), down to single members: a whole run
            can fail the safeguard on Σ|κ| while a part of it still has a shortening that passes. Only runs
            of open curves refused by the safeguard alone are split (a region or adjacency refusal stands for
            the parts; on loops, most of them contractible, splitting cost up to 10x the time of the
            straightening on the real meshes and certified no more of them)."""
            edges, owner = assemble(ia + 1, ib - 1, plist)
            if not edges:
                return False
            pts = self.pts
            n = len(pts)
            A, B = pts[ia], pts[ib % n]
            refusals = []
            for crossing, own in self._run_candidates(A.sp, edges, owner, B.sp):
                if self._try_run(ia, ib, A, B, crossing, own):
                    return True
                refusals.append(self._last_run_fail)
            if self.closed or ib - ia - 1 < 3 or not refusals or any(r != "safeguard" for r in refusals):
                return False
            mid = (ia + ib) // 2
            right = attempt(mid, ib, plist)
            left = attempt(ia, mid, plist)
            return right or left

        i = 1 if forced else 0
        while i < len(self.pts):
            n = len(self.pts)
            plist = {}
            j = i
            while j < n:
                pj = portals_of(j)
                if pj is None:
                    break
                plist[j] = pj
                j += 1
            if j == i:
                i += 1
                continue
            ia, ib = i - 1, j  # ib == n only on a closed curve: the anchor is pts[0]
            i = j
            if ia < 0 or (ib > n - 1 and not self.closed):
                continue
            if attempt(ia, ib, plist):
                i = ib + len(self.pts) - n  # the anchor B where it is now
        if self.closed:
            # back to the original start where that point still exists
            k = next((k for k, cp in enumerate(self.pts) if cp is first_cp), None)
            if k:
                self.pts = self.pts[k:] + self.pts[:k]
        self._sleeve_pass += 1

    def _run_candidates(self, a, edges, owner, b):
        """Replacement paths for a run, best first: the compiled shortest path with vertex releases
        (:func:`meshlines._kernels_sleeve.geodesic_run`, unless ``_sleeve_engine == "python"``), then the
        shortest path through the run's own strip (:func:`meshlines.sleeve.strip_shortest_path`)."""
        if self._sleeve_engine == "compiled":
            T = np.array([cp.T for cp in self.pts])
            origin = np.array([cp.origin for cp in self.pts], dtype=np.float64).reshape(-1, 3)
            out = self.solver._geodesic_run(a, edges, owner, b, T, origin)
            if out is not None:
                yield out
        crossing = strip_shortest_path(self.mesh, a, edges, b)
        if crossing is not None:
            yield crossing, owner

    def _try_run(self, ia, ib, A, B, crossing, owner):
        """Replace the run between anchors ia and ib by ``crossing`` (one surface point per portal, with the
        curve point owning each portal) if the checks of :meth:`straighten_pass` pass."""
        m = self.mesh
        pts = self.pts
        n = len(pts)
        res = []  # (surface point, owners)
        for sp, k in zip(crossing, owner):
            if res and res[-1][0] == sp:
                if k not in res[-1][1]:
                    res[-1][1].append(k)
            else:
                res.append((sp, [k]))
        if A.sp != B.sp:
            # the shortest path can touch an anchor inside the run too (the strip comes back round the
            # anchor's vertex): the part before the last visit of A and after the first visit of B is a
            # detour from the anchor back to itself, and its points merge into the anchor
            ka = max((k for k, r in enumerate(res) if r[0] == A.sp), default=-1)
            kb = next((k for k, r in enumerate(res) if r[0] == B.sp), len(res))
            if ka >= kb:
                self._last_run_fail = "adjacency"
                return False
            dropped_a = [k for r in res[: ka + 1] for k in r[1]]
            dropped_b = [k for r in res[kb:] for k in r[1]]
            res = res[ka + 1 : kb]
        else:
            dropped_a = [k for k in res[0][1]] if res and res[0][0] == A.sp else []
            dropped_b = [k for k in res[-1][1]] if res and res[-1][0] == B.sp else []
            res = [r for r in res if r[0] != A.sp and r[0] != B.sp]
        seq = [A.sp] + [sp for sp, _ in res] + [B.sp]
        self._last_run_fail = "adjacency"
        if any(u == w or not (point_faces(m, u) & point_faces(m, w)) for u, w in zip(seq, seq[1:])):
            return False
        new = []
        for sp, ks in res:
            keep = pts[ks[0]].copy()
            self._merge_into(keep, [pts[k] for k in ks[1:]])
            keep.sp = sp
            new.append(keep)
        if not all(self.in_region(c, c.sp) for c in new):
            self._last_run_fail = "region"
            return False
        kept = {k for _, ks in res for k in ks}
        A2, B2 = A.copy(), B.copy()
        self._merge_into(A2, [pts[k] for k in dropped_a if k not in kept])
        self._merge_into(B2, [pts[k] for k in dropped_b if k not in kept and k not in dropped_a])
        if ib % n == ia:  # a loop with one anchor: it is both ends of the run
            self._merge_into(A2, [pts[k] for k in dropped_b if k not in kept and k not in dropped_a])
            B2 = A2
        before = self._range_abs(ia, ib)
        trial = pts[:ia] + [A2] + new + ([B2] + pts[ib + 1 :] if ib < n else [])
        if ib >= n:
            trial[0] = B2
        if self.closed and len(trial) < 3:
            # a contractible loop shortened to nothing: keep it a loop (the region normally binds first)
            return False
        if self._makes_hairpin(trial, ia, ia + len(new) + 1):
            self._last_run_fail = "hairpin"
            return False  # a contractible loop folding onto itself: keep it a loop, not a back-and-forth
        self._last_run_fail = "safeguard"
        self.pts = trial
        after = self._range_abs(ia, ia + len(new) + 1)
        if self.accept(before, after):
            self.stats["moves"] += len(new)
            return True
        self.pts = pts
        return False

    def _makes_hairpin(self, pts, lo, hi):
        """Whether a point with index in lo - 1 .. hi + 1 of ``pts`` has coinciding neighbours."""
        n = len(pts)
        for k in range(lo - 1, hi + 2):
            if not self.closed and not 0 < k < n - 1:
                continue
            if n >= 3 and pts[(k - 1) % n].sp == pts[(k + 1) % n].sp:
                return True
        return False

    def sweep(self):
        """One relocation pass over all curve points, in the configured ``order``."""
        if self.p["order"] == "simultaneous":
            self.sweep_simultaneous()
        else:
            self.sweep_sequential()

    def sweep_simultaneous(self):
        """One Jacobi-style pass (``order="simultaneous"``).

        1. Redundant points (R3) are deleted first, in index order, exactly as the sequential sweep does.
        2. Every free point's relocation is computed against the curve as it is now (the same snapshot for
           all points): τ test, selectNeighbor, the step rule and the safeguard, as in the sequential sweep.
        3. The proposed replacements are applied in index order to the evolving curve. A proposal is dropped
           if, with the neighbours' already applied moves, it breaks the adjacency invariant or the
           monotonicity safeguard (local Σ|κ| over the point and its neighbours, tolerance
           ``safeguard_tol``); region checks (``region="freeze"``) depend on the point alone and were done
           in step 2.
        """
        i = 0
        while i < len(self.pts):
            if len(self.pts) >= 3 and not self.pts[i].fixed and self.redundant(i) and self.try_delete(i):
                i = max(i - 1, 0)
                continue
            i += 1
        if len(self.pts) < 3:
            return
        snap = list(self.pts)
        stats0 = dict(self.stats)
        inc0 = self.max_local_increase
        revisits0 = dict(self.revisits)
        proposals = []
        for i, cp in enumerate(snap):
            if cp.fixed:
                continue
            trial = list(snap)
            trial[i] = cp.copy()
            self.pts = trial
            self.stats = dict(stats0)
            self.revisits = dict(revisits0)
            inserted = self.relocate_point(i)
            if inserted:
                new = self.pts[i : i + inserted]
                if not (len(new) == 1 and new[0].sp == cp.sp):
                    delta = {k: self.stats[k] - stats0[k] for k in stats0}
                    visited = {v for v, c in self.revisits.items() if c != revisits0.get(v, 0)}
                    proposals.append((i, new, delta, visited))
        self.pts = list(snap)
        self.stats = stats0
        self.max_local_increase = inc0
        self.revisits = revisits0
        offset = 0
        for i, new, delta, visited in proposals:
            j = i + offset
            sps = [q.sp for q in new]
            if not self._adjacent_ok(j, sps):
                continue
            before, after = self.local_change(j, sps)
            if not self.accept(before, after):
                continue
            self.pts[j : j + 1] = new
            offset += len(new) - 1
            for k, v in delta.items():
                self.stats[k] += v
            for v in visited:
                self.revisits[v] = self.revisits.get(v, 0) + 1

    def sweep_sequential(self):
        """One in-place (Gauss–Seidel) pass over all curve points."""
        i = 0
        while i < len(self.pts):
            n = len(self.pts)
            if self.pts[i].fixed or n < 3:
                i += 1
                continue
            if self.redundant(i):
                if self.try_delete(i):
                    i = max(i - 1, 0)
                    continue
            inserted = self.relocate_point(i)
            i += max(inserted, 1)

    # --------------------------------------------------------------------------------------------
    # redundancy (R3)
    def redundant(self, i):
        n = len(self.pts)
        if (self.closed and n <= 3) or (not self.closed and n <= 2):
            return False
        a, b = self.nbr(i)
        if not self.closed and (i == 0 or i == n - 1):
            return False
        m = self.mesh
        fa = point_faces(m, self.pts[a].sp)
        fb = point_faces(m, self.pts[b].sp)
        fi = point_faces(m, self.pts[i].sp)
        return bool(fa & fb & fi) and self.pts[a].sp != self.pts[b].sp

    def try_delete(self, i):
        # a point is deleted only when it wants to move (its |κ| fails the τ test): at t = 1, or wherever a
        # point already meets its target, the redundancy rule must not change the curve
        if not self.tau_test(self.abs_kappa_at(i), self.pts[i].kd):
            return False
        before, after = self.local_change(i, [])
        if not self.accept(before, after):
            return False
        a, b = self.nbr(i)
        kd = self.pts[i].kd
        free = [j for j in (a, b) if not self.pts[j].fixed]
        for j in free:
            self.pts[j].kd += kd / len(free)
        del self.pts[i]
        self.stats["deletions"] += 1
        return True

    # --------------------------------------------------------------------------------------------
    # getNeighborSets / selectNeighbor / relocatePoint
    def relocate_point(self, i):
        cp = self.pts[i]
        if cp.sp.kind == EDGE:
            return self.relocate_edge_point(i)
        if cp.sp.kind == VERTEX:
            return self.relocate_vertex_point(i)
        return 0  # face points are not moved (never created by the method)

    def get_neighbor_sets_edge(self, i):
        """EDGE point on (a, b): N1 = {a}, N2 = {b}, with the unfolded positions of the neighbours."""
        m = self.mesh
        cp = self.pts[i]
        a, b = cp.sp.verts
        ia, ib = self.nbr(i)
        prev, nxt = self.pts[ia].sp, self.pts[ib].sp
        unf = edge_unfolding(m, a, b)
        faces = set(unf["faces"])
        fp = min(point_faces(m, prev) & faces)
        fq = min(point_faces(m, nxt) & faces)
        P = unfold_point(unf["faces"][fp], prev)
        Q = unfold_point(unf["faces"][fq], nxt)
        return (a, b), P, Q, unf["length"]

    def relocate_edge_point(self, i):
        cp = self.pts[i]
        (a, b), P, Q, ell = self.get_neighbor_sets_edge(i)
        s = cp.sp.s
        X = (s * ell, 0.0)
        kappa = abs(turning_angle_2d(P, X, Q))
        if not self.tau_test(kappa, cp.kd):
            return 0
        # selectNeighbor: the endpoint on the inner side; the Laplacian-like operator's target s_q is where
        # the unfolded straight segment PQ crosses the edge line
        if abs(P[1]) <= 1e-15 * ell:
            s_q = P[0] / ell
        elif abs(Q[1]) <= 1e-15 * ell:
            s_q = Q[0] / ell
        elif P[1] * Q[1] < 0:
            s_q = (P[0] * Q[1] - Q[0] * P[1]) / ((Q[1] - P[1]) * ell)
        else:
            return 0  # both neighbours on one side: handled by the redundancy rule
        s_end = min(max(s_q, 0.0), 1.0)
        if s_end == s:
            return 0

        def kap(u):
            return abs(turning_angle_2d(P, (u * ell, 0.0), Q))

        kd = cp.kd
        step = self.p["step"]
        if step in ("full", "bounded_full") or kd <= 0.0 or kap(s_end) >= kd:
            s_star = s_end
        else:
            s_star = _desired_crossing(P, Q, ell, s, s_end, kd)
            if s_star is None or abs(kap(s_star) - kd) > 1e-9 * max(kd, 1.0):
                lo, hi = s, s_end  # |κ| decreases from lo to hi (Lemma 1): bisection as the fallback
                for _ in range(_BISECT):
                    mid = 0.5 * (lo + hi)
                    if kap(mid) > kd:
                        lo = mid
                    else:
                        hi = mid
                s_star = hi
        lam = 1.0
        if step == "damped":
            lam = self.p["damping"]
        elif step == "fixed" and abs(s_star - s) > self.p["damping"] * abs(s_end - s):
            lam = self.p["damping"] * abs(s_end - s) / abs(s_star - s)  # damping·(full move), not past s*
        elif (
            step in ("bounded", "bounded_full")
            and abs(s_star - s) > self.p["max_step"]
            and abs(s_star - s) > self.p.get("full_below", 0.0)
        ):
            lam = self.p["max_step"] / abs(s_star - s)  # |Δs| <= max_step, i.e. at most max_step·ℓ
        for _ in range(11):
            s_new = s + lam * (s_star - s)
            sp_new = self._edge_or_vertex(a, b, s_new)
            if sp_new is not None and sp_new.kind == VERTEX:
                # onto an edge endpoint: a critical vertex; judged together with the split that follows
                if self.p["region"] != "freeze" or self.in_region(cp, sp_new):
                    done = self.replace_via_vertex(i, i, sp_new.verts[0])
                    if done is not None:
                        self.stats["moves"] += 1
                        return done
                lam *= 0.5
                continue
            if sp_new is not None and sp_new != cp.sp:
                ok_region = self.p["region"] != "freeze" or self.in_region(cp, sp_new)
                if ok_region and self._adjacent_ok(i, [sp_new]):
                    # Lemma 2: with edge points only around p_i (θ = 2π everywhere) an edge move towards the
                    # unfolded straight line cannot increase Σ|κ|, so the safeguard is needed only when a
                    # vertex point is among the neighbours
                    if self._edge_window(i) or self.accept(*self.local_change(i, [sp_new])):
                        cp.sp = sp_new
                        self.stats["moves"] += 1
                        return 1
            lam *= 0.5
        return 0

    def _edge_window(self, i):
        """True when p_{i-2} .. p_{i+2} exist and are all edge points (the setting of Lemma 2)."""
        if not self.p["lemma2_shortcut"]:
            return False
        pts, n = self.pts, len(self.pts)
        if not self.closed and (i < 2 or i > n - 3):
            return False
        if n < 5:
            return False
        return all(pts[(i + d) % n].sp.kind == EDGE for d in (-2, -1, 0, 1, 2))

    def _edge_or_vertex(self, a, b, s):
        """Edge point at s, snapped to an endpoint within ε_s; None if that endpoint is a boundary vertex."""
        if s <= _EPS_S:
            return None if self.boundary_vertex(a) else SurfacePoint.vertex(a)
        if s >= 1 - _EPS_S:
            return None if self.boundary_vertex(b) else SurfacePoint.vertex(b)
        return SurfacePoint.edge(a, b, s)

    def _adjacent_ok(self, i, replacement):
        """Check the adjacency invariant and no consecutive duplicates for a candidate replacement."""
        m = self.mesh
        ia, ib = self.nbr(i)
        seq = [self.pts[ia].sp] + list(replacement) + [self.pts[ib].sp]
        for u, w in zip(seq[:-1], seq[1:]):
            if u == w or not (point_faces(m, u) & point_faces(m, w)):
                return False
        return True

    def get_neighbor_sets_vertex(self, i):
        """VERTEX point v: the one-ring spokes split into the two sides of the curve.

        Returns a list of sides ``(theta_S, [(w, psi_w), ...])``, each ordered from the p_{i-1} side to the
        p_{i+1} side, with psi_w the surface angle of spoke w measured from the direction of p_{i-1}.
        """
        m = self.mesh
        v = self.pts[i].sp.verts[0]
        ring = m.one_ring(v)
        ia, ib = self.nbr(i)
        ap = angular_coordinate(m, ring, self.pts[ia].sp)
        an = angular_coordinate(m, ring, self.pts[ib].sp)
        th = ring.theta
        theta_l = (ap - an) % th
        theta_r = th - theta_l
        eps = 1e-12 * th
        left, right = [], []
        for w, phw in zip(ring.spokes, ring.phi):
            psi_l = (ap - phw) % th  # clockwise from the p_{i-1} direction: the left side
            psi_r = (phw - ap) % th  # counter-clockwise: the right side
            if eps < psi_l < theta_l - eps:
                left.append((w, psi_l))
            elif eps < psi_r < theta_r - eps:
                right.append((w, psi_r))
        left.sort(key=lambda x: x[1])
        right.sort(key=lambda x: x[1])
        return ring, [(theta_l, tuple(left)), (theta_r, tuple(right))]

    def relocate_vertex_point(self, i, guard=True):
        cp = self.pts[i]
        v = cp.sp.verts[0]
        if self.boundary_vertex(v):
            return 0
        ring, sides = self.get_neighbor_sets_vertex(i)
        th = ring.theta
        inner = min(sides[0][0], sides[1][0])
        kappa = abs((2 * math.pi / th) * (th / 2 - inner))
        if not self.tau_test(kappa, cp.kd, inner_angle=inner, theta=th):
            return 0
        # selectNeighbor: the side with the smaller angle, admissible only below π (the unfolded fan then
        # contains the straight segment); ties between two admissible sides go to the shorter chain
        admissible = [s for s in sides if s[0] < math.pi - _EPS_THETA and s[1]]
        if not admissible:
            return 0
        ia, ib = self.nbr(i)
        xv = self.VL[v]
        a = math.dist(self.xyz(self.pts[ia].sp), xv)
        b = math.dist(self.xyz(self.pts[ib].sp), xv)
        cands = []
        for theta_s, side in admissible:
            chain = self._split_chain(v, a, b, theta_s, side)
            if chain is not None:
                cands.append((theta_s, side, chain))
        if not cands:
            return 0
        if len(cands) == 2:
            cands.sort(key=lambda c: self._chain_length(v, a, b, c[0], c[1], c[2], 1.0))
        theta_s, side, sig = cands[0]
        return self._apply_split(i, v, a, b, theta_s, side, sig, guard)

    def _split_chain(self, v, a, b, theta_s, side):
        """Spoke parameters σ_w of the straight segment P'Q' in the unfolded fan of one side."""
        V = self.V
        sig = []
        sth = math.sin(theta_s)
        for w, psi in side:
            r = float(np.linalg.norm(V[w] - V[v]))
            den = a * math.sin(psi) + b * math.sin(theta_s - psi)
            if den <= 0 or r <= 0:
                return None
            sig.append(a * b * sth / den / r)
        return sig

    def _chain_points_2d(self, v, a, b, theta_s, side, sig, lam):
        """2D development of P', the chain at scale λ, and Q' in the unfolded fan around v."""
        key = (v, side)
        spokes = self._spoke_cache.get(key)
        if spokes is None:  # developed spoke end points, reused by every bisection step
            V = self.V
            spokes = []
            for w, psi in side:
                r = float(np.linalg.norm(V[w] - V[v]))
                spokes.append((r * math.cos(psi), r * math.sin(psi)))
            self._spoke_cache = {key: spokes}
        pts = [(a, 0.0)]
        for (x, y), sg in zip(spokes, sig):
            s = min(lam * sg, 1.0)
            pts.append((s * x, s * y))
        pts.append((b * math.cos(theta_s), b * math.sin(theta_s)))
        return pts

    def _chain_length(self, v, a, b, theta_s, side, sig, lam):
        P = self._chain_points_2d(v, a, b, theta_s, side, sig, lam)
        return sum(math.hypot(P[k + 1][0] - P[k][0], P[k + 1][1] - P[k][1]) for k in range(len(P) - 1))

    def _apply_split(self, i, v, a, b, theta_s, side, sig, guard=True):
        cp = self.pts[i]
        kd = cp.kd

        def chain_turning(lam):
            P = self._chain_points_2d(v, a, b, theta_s, side, sig, lam)
            return sum(abs(turning_angle_2d(P[k - 1], P[k], P[k + 1])) for k in range(1, len(P) - 1))

        step = self.p["step"]
        if step in ("full", "bounded_full") or kd <= 0.0:
            lam = 1.0
        else:
            if chain_turning(1.0) >= kd:
                lam = 1.0
            else:
                lo, hi = 0.0, 1.0  # turning decreases as the chain moves from v towards P'Q'
                for _ in range(_BISECT):
                    mid = 0.5 * (lo + hi)
                    if chain_turning(mid) > kd:
                        lo = mid
                    else:
                        hi = mid
                lam = hi
        if step == "damped":
            lam *= self.p["damping"]
        elif step == "fixed":
            lam = min(lam, self.p["damping"])  # damping·(straight crossing), not past the desired chain
        elif step in ("bounded", "bounded_full"):
            # the chain point on spoke (v, w) lies λ·σ_w·|vw| from v: cap λ·σ_w at max_step
            top = max(sig) if sig else 0.0
            if top > 0 and lam * top > self.p.get("full_below", 0.0):
                lam = min(lam, self.p["max_step"] / top)
        for _ in range(5):
            chain = []
            ok = True
            for (w, _psi), sg in zip(side, sig):
                s = min(lam * sg, 1.0)
                if s <= _EPS_S:
                    ok = False
                    break
                sp = self._edge_or_vertex(v, w, s) if v < w else self._edge_or_vertex(w, v, 1.0 - s)
                if sp is None:
                    ok = False
                    break
                if not chain or chain[-1] != sp:
                    chain.append(sp)
            if ok and chain:
                ok_region = self.p["region"] != "freeze" or all(self.in_region(cp, q) for q in chain)
                if ok_region and self._adjacent_ok(i, chain):
                    before, after = self.local_change(i, chain) if guard else (0.0, 0.0)
                    if self.accept(before, after):
                        new = [_CP(q, cp.origin, cp.T, kd / len(chain), False, cp.start) for q in chain]
                        self.pts[i : i + 1] = new
                        self.stats["splits"] += 1
                        return len(new)
            lam *= 0.5
        return 0

    # --------------------------------------------------------------------------------------------
    # handleCriticalVertices
    def handle_critical_vertices(self):
        self._snap()  # H1
        self._merge_duplicates()  # H2
        self._remove_hairpins()  # H2b
        self._merge_fans()  # H3
        self._remove_redundant()  # H4
        self._validate()  # H5

    def _snap(self):
        for cp in self.pts:
            sp = cp.sp
            if sp.kind == EDGE:
                s = sp.s
                if s <= _EPS_S and not self.boundary_vertex(sp.verts[0]):
                    cp.sp = SurfacePoint.vertex(sp.verts[0])
                elif s >= 1 - _EPS_S and not self.boundary_vertex(sp.verts[1]):
                    cp.sp = SurfacePoint.vertex(sp.verts[1])

    def _merge_into(self, keep, others):
        """Merge the bookkeeping of ``others`` into ``keep``: T = max, κ_d = sum, origin of the max T."""
        group = [keep] + list(others)
        best = max(group, key=lambda c: c.T)
        keep.origin = best.origin
        keep.T = best.T
        keep.kd = sum(c.kd for c in group)
        keep.fixed = any(c.fixed for c in group)

    def _merge_duplicates(self):
        pts = self.pts
        i = 0
        while len(pts) > (3 if self.closed else 2) and i < len(pts):
            j = (i + 1) % len(pts) if self.closed else i + 1
            if j >= len(pts) or j == i:
                break
            if pts[i].sp == pts[j].sp:
                keep, drop = (pts[j], pts[i]) if pts[j].fixed else (pts[i], pts[j])
                self._merge_into(keep, [drop])
                pts.remove(drop)
                self.stats["merges"] += 1
                continue
            i += 1

    def _remove_hairpins(self):
        """(H2b) A zero-width hairpin p_{i-1} = p_{i+1} (|κ_i| = π, the curve retraces itself) is removed:
        the tip p_i is deleted and p_{i+1} merged into p_{i-1}, which takes the tip's κ_d as well.

        Only a free tip that fails its τ test is removed (so t = 1 stays the identity), and never below the
        minimum point count; a fixed tip (an end point or a pinned pick) keeps its hairpin."""
        i = 0
        while True:
            pts = self.pts
            n = len(pts)
            if n < (5 if self.closed else 3) or i >= n:
                return
            if (not self.closed and (i == 0 or i == n - 1)) or pts[i].fixed:
                i += 1
                continue
            a, b = (i - 1) % n, (i + 1) % n
            if pts[a].sp != pts[b].sp or not self.tau_test(self.abs_kappa_at(i), pts[i].kd):
                i += 1
                continue
            keep, tip, drop = pts[a], pts[i], pts[b]
            kd = keep.kd + tip.kd + drop.kd
            self._merge_into(keep, [drop])
            keep.kd = kd
            for j in sorted((i, b), reverse=True):
                del pts[j]
            self.stats["deletions"] += 1
            self.stats["merges"] += 1
            i = max(min(a, len(pts) - 1) - 1, 0)  # the merged point's own neighbours may now coincide

    def _merge_fans(self):
        """(H3) runs of edge points around one vertex v are replaced by v if that is shorter and no worse."""
        m = self.mesh
        i = 0
        while i < len(self.pts):
            pts = self.pts
            n = len(pts)
            if pts[i].sp.kind != EDGE or pts[i].fixed:
                i += 1
                continue
            for v in pts[i].sp.verts:
                if self.boundary_vertex(v):
                    continue
                ip = i - 1 if (i > 0 or self.closed) else None
                if ip is not None and pts[ip].sp.kind == EDGE and v in pts[ip].sp.verts and not pts[ip].fixed:
                    if i > 0:
                        continue  # not a maximal run: it was examined from its first point
                j = i
                run = []
                while j < n and pts[j].sp.kind == EDGE and v in pts[j].sp.verts and not pts[j].fixed:
                    run.append(j)
                    j += 1
                if not run:
                    continue
                # merged only if some point of the run wants to move (fails its τ test); on the list the
                # loop reads (see the engine's note on rejected merges)
                if not any(self.tau_test(self.abs_kappa_at(k, pts), pts[k].kd) for k in run):
                    continue
                ia = run[0] - 1
                ib = run[-1] + 1
                if not self.closed and (ia < 0 or ib >= n):
                    continue
                if self.closed and len(run) >= n - 1:
                    continue
                ia %= n
                ib %= n
                prev, nxt = pts[ia].sp, pts[ib].sp
                vsp = SurfacePoint.vertex(v)
                vf = point_faces(m, vsp)
                if prev == vsp or nxt == vsp:
                    continue
                if not (point_faces(m, prev) & vf) or not (point_faces(m, nxt) & vf):
                    continue
                chain_pos = [self.xyz(prev)] + [self.xyz(pts[k].sp) for k in run] + [self.xyz(nxt)]
                run_len = sum(math.dist(chain_pos[k], chain_pos[k + 1]) for k in range(len(chain_pos) - 1))
                via_v = math.dist(self.VL[v], chain_pos[0]) + math.dist(chain_pos[-1], self.VL[v])
                if via_v >= run_len:
                    continue
                if self.p.get("fan_merge", "free") == "bounded" and not self._merge_within_step(run, v):
                    continue
                if self.replace_via_vertex(run[0], run[-1], v) is not None:
                    break
            i += 1

    def _merge_within_step(self, run, v):
        """``fan_merge="bounded"``: every point of the run lies within ``max_step`` edge lengths of v, so the
        merge moves no point farther than one capped step (the step rules other than the bounded ones: always
        True)."""
        if self.p["step"] not in ("bounded", "bounded_full"):
            return True
        xv = self.VL[v]
        for k in run:
            sp = self.pts[k].sp
            a, b = sp.verts
            ell = math.dist(self.VL[a], self.VL[b])
            if math.dist(self.xyz(sp), xv) > self.p["max_step"] * ell * (1 + 1e-12):
                return False
        return True

    def _range_abs(self, lo, hi):
        """Σ|κ| over curve indices lo..hi (inclusive; wrapped for closed curves, clipped for open ones)."""
        n = len(self.pts)
        if self.closed:
            idx = {k % n for k in range(lo, hi + 1)} if hi - lo + 1 < n else range(n)
        else:
            idx = range(max(lo, 0), min(hi, n - 1) + 1)
        return sum(self.abs_kappa_at(k) for k in idx)

    def replace_via_vertex(self, i0, i1, v):
        """Replace points i0..i1 by the vertex point v and, where the τ test and selectNeighbor allow, split v
        at once on its inner side. The compound move is kept only if Σ|κ| over the affected window does not
        grow beyond the safeguard tolerance; otherwise the curve is restored. Returns the number of points
        that replaced i0..i1, or None if rejected.

        Judging merge and split together avoids the deadlock of judging them apart: at a vertex with
        θ ≠ 2π the merged state alone can look slightly worse although the split that follows is better.
        """
        n = len(self.pts)
        vsp = SurfacePoint.vertex(v)
        if self.boundary_vertex(v):
            return None
        lo, hi = i0 - 1, i1 + 1
        if not self.closed and (lo < 0 or hi > n - 1):
            return None
        nb_lo, nb_hi = self.pts[lo % n].sp, self.pts[hi % n].sp
        if nb_lo == vsp or nb_hi == vsp:
            return None
        m = self.mesh
        vf = point_faces(m, vsp)
        if not (point_faces(m, nb_lo) & vf) or not (point_faces(m, nb_hi) & vf):
            return None
        old_pts = list(self.pts)
        old_stats = dict(self.stats)
        old_inc = self.max_local_increase
        before = self._range_abs(lo - 1, hi + 1)
        keep = self.pts[i0].copy()
        self._merge_into(keep, self.pts[i0 + 1 : i1 + 1])
        keep.sp = vsp
        self.pts[i0 : i1 + 1] = [keep]
        inserted = self.relocate_vertex_point(i0, guard=False) or 1
        after = self._range_abs(lo - 1, i0 + inserted + 1)
        # the compound move must respect the allowable region itself: the fan merge (H3) runs after the
        # iteration's abort test, so nothing later would catch a violation
        inside = all(self.in_region(c, c.sp) for c in self.pts[i0 : i0 + inserted])
        if inside and self.accept(before, after):
            self.stats["merges"] += 1 if i1 > i0 else 0
            self.revisits[v] = self.revisits.get(v, 0) + 1
            return inserted
        self.pts = old_pts
        self.stats = old_stats
        self.max_local_increase = old_inc
        return None

    def _remove_redundant(self):
        i = 0
        while i < len(self.pts):
            if not self.pts[i].fixed and self.redundant(i) and self.try_delete(i):
                i = max(i - 1, 0)
                continue
            i += 1

    def _validate(self):
        m = self.mesh
        pts = self.pts
        n = len(pts)
        for k in range(n if self.closed else n - 1):
            u, w = pts[k].sp, pts[(k + 1) % n].sp
            if u == w or not (point_faces(m, u) & point_faces(m, w)):
                raise RuntimeError(
                    f"internal error: adjacency invariant broken between points {k} and {k + 1}"
                )

    # --------------------------------------------------------------------------------------------
    def result(self, seconds):
        curve = SurfaceCurve(self.mesh, [cp.sp for cp in self.pts], closed=self.closed)
        K = self.total()
        return SmoothingResult(
            curve=curve,
            initial=self.initial,
            reason=self.reason,
            iterations=self.iters,
            K0=self.K0,
            K=K,
            desired_total=self.p["t"] * self.K0,
            history=self.history,
            origins=np.array([cp.origin for cp in self.pts]),
            radii=np.array([cp.T for cp in self.pts]),
            max_local_increase=self.max_local_increase,
            params=dict(self.p),
            seconds=seconds,
            fixed=np.array([cp.fixed for cp in self.pts], bool),
        )


# ====================================================================================================
def _after(callback, reported):
    """``callback`` without the iterations up to ``reported[0]`` (already reported by the compiled engine)."""
    if callback is None:
        return None
    done = reported[0]

    def cb(it, curve):
        if it > done:
            callback(it, curve)

    return cb


class _CompiledRun:
    """Driver of the compiled engine :mod:`._lawonn2014_sweep`: the same initialisation as :class:`_Run`
    (κ⁰, desired curvatures, allowable regions) and main loop, on arrays, with bit-identical results."""

    def __init__(self, solver, curve, params, tables):
        self.solver = solver
        self.mesh = solver.mesh
        self.initial = curve
        self.closed = curve.closed
        self.p = params
        self.M = tables
        self.callback = None

    @staticmethod
    def _capacity(n):
        """Rows allocated for a curve of n points (the engine grows the arrays when splits need more)."""
        return 2 * n + 64

    @staticmethod
    def supports(curve, params):
        """The sequential sweep on vertex and edge points in canonical form (everything the method creates)."""
        if params["order"] != "sequential" or params.get("straighten", "none") != "none":
            return False
        if params["step"] not in _sweep.STEP_CODES or params["desired"] not in _sweep.DESIRED_CODES:
            return False  # options the engine does not implement run in the reference
        if params.get("fan_merge", "free") != "free" or params.get("full_below", 0.0) != 0.0:
            return False
        for sp in curve.points:
            if sp.kind == VERTEX:
                if len(sp.verts) != 1 or sp.weights != (1.0,):
                    return False
            elif sp.kind == EDGE:
                if len(sp.verts) != 2 or len(sp.weights) != 2 or not sp.verts[0] < sp.verts[1]:
                    return False
            else:
                return False
        return True

    def _params(self):
        p = self.p
        prm = np.zeros(_sweep.N_PRM)
        prm[_sweep.P_T] = p["t"]
        prm[_sweep.P_TAU] = p["tau"]
        prm[_sweep.P_TAUMODE] = 0 if p["tau_mode"] == "curvature" else 1
        prm[_sweep.P_STEP] = _sweep.STEP_CODES[p["step"]]
        prm[_sweep.P_DAMP] = p["damping"]
        prm[_sweep.P_MAXSTEP] = p["max_step"]
        prm[_sweep.P_REGION] = 0 if p["region"] == "rollback" else 1
        prm[_sweep.P_BAND] = 0 if p["target_band"] == "tau" else 1
        prm[_sweep.P_SGTOL] = p["safeguard_tol"]
        prm[_sweep.P_GROWTH] = p["growth_tol"]
        prm[_sweep.P_LEMMA2] = 1 if p["lemma2_shortcut"] else 0
        prm[_sweep.P_PATIENCE] = p["patience"]
        prm[_sweep.P_DESIRED] = _sweep.DESIRED_CODES[p["desired"]]
        prm[_sweep.P_CLOSED] = 1 if self.closed else 0
        prm[_sweep.P_K0] = self.K0
        prm[_sweep.P_L0] = self.L0
        return prm

    def initialize(self):
        """initialize / computeDesiredAngles / computeAllowableRegion as :meth:`_Run.initialize` does them;
        False where the reference would raise (it then runs and raises)."""
        pts, m, p = self.initial.points, self.mesh, self.p
        n = len(pts)
        cap = self._capacity(n)
        Pi = np.zeros((cap, _sweep.NI), np.int64)
        Pf = np.zeros((cap, _sweep.NF))
        radius = self.solver._radius_cache
        rings = p["rings"]
        for i, sp in enumerate(pts):
            if sp.kind == VERTEX:
                Pi[i, :4] = (_sweep.VERTEX, sp.verts[0], -1, -1)
                Pf[i, :2] = (1.0, 0.0)
            else:
                a, b = sp.verts
                Pi[i, :4] = (_sweep.EDGE, a, b, m.edge_id(a, b))
                Pf[i, :2] = sp.weights
            Pf[i, _sweep.TT] = math.inf if rings is None else radius[(sp, rings)]
        pin = np.zeros(n, np.int64)
        pin[list(p["pinned"])] = 1
        K0 = _sweep.initial_state(
            self.M, Pi, Pf, n, self.closed, p["t"], _sweep.DESIRED_CODES[p["desired"]], pin
        )
        if not np.isfinite(K0):
            return False
        self.K0 = float(K0)
        self.L0 = 0.0
        if p["desired"] == "length_weighted":  # _Run.length(): numpy positions, segment norms, numpy sum
            V = m.V
            X = V[Pi[:n, 1]].astype(float)
            e = Pi[:n, 0] == _sweep.EDGE
            X[e] = Pf[:n, 0][e, None] * V[Pi[:n, 1][e]] + Pf[:n, 1][e, None] * V[Pi[:n, 2][e]]
            if self.closed:
                X = np.vstack([X, X[:1]])
            self.L0 = float(np.linalg.norm(np.diff(X, axis=0), axis=1).sum())
        self.Pi, self.Pf, self.n0 = Pi, Pf, n
        return True

    def _points(self, Pi, Pf, n):
        kinds, A, B = Pi[:n, 0].tolist(), Pi[:n, 1].tolist(), Pi[:n, 2].tolist()
        W0, W1 = Pf[:n, 0].tolist(), Pf[:n, 1].tolist()
        return [
            SurfacePoint(EDGE, (a, b), (w0, w1)) if k == _sweep.EDGE else SurfacePoint(VERTEX, (a,), (1.0,))
            for k, a, b, w0, w1 in zip(kinds, A, B, W0, W1)
        ]

    def execute(self):
        """The main loop (:meth:`_Run.execute`); False if the engine hands the run back to the reference."""
        p, M, Pi, Pf = self.p, self.M, self.Pi, self.Pf
        prm = self._params()
        St = np.zeros(_sweep.N_ST, np.int64)
        St[_sweep.S_N] = self.n0
        St[_sweep.S_REASON] = _sweep.R_MAX
        Sf = np.zeros(_sweep.N_SF)
        Sf[_sweep.F_KPREV] = self.K0
        Sf[_sweep.F_SGTOL] = p["safeguard_tol"]
        n_it = p["iterations"]
        reported = self.solver._reported
        reported[0] = 0
        # the history grows with the iterations actually run: the engine fills one chunk at a time, so a
        # huge iteration budget allocates nothing up front
        rows = []
        chunk = 1 if self.callback is not None else _HISTORY_CHUNK
        for it0 in range(1, n_it + 1, chunk):
            it1 = min(it0 + chunk - 1, n_it)
            H = np.zeros((it1 - it0 + 2, 7))
            Pi, Pf, status = _sweep.run(M, prm, Pi, Pf, St, Sf, it0, it1, H)
            if status == _sweep.STATUS_FALLBACK:
                break
            done = int(St[_sweep.S_ITERS])
            rows.extend(H[1 : done - it0 + 2])
            if self.callback is not None and done == it0:
                n = int(St[_sweep.S_N])
                self.callback(it0, SurfaceCurve(self.mesh, self._points(Pi, Pf, n), closed=self.closed))
                reported[0] = it0
            if status != _sweep.STATUS_OK:
                break
        if status == _sweep.STATUS_FALLBACK:
            return False
        self.Pi, self.Pf, self.n = Pi, Pf, int(St[_sweep.S_N])
        self.iters = int(St[_sweep.S_ITERS])
        self.reason = _sweep.REASONS[int(St[_sweep.S_REASON])]
        self.max_local_increase = float(Sf[_sweep.F_MLI])
        history = [dict(iteration=0, K=self.K0, n_points=self.n0, max_displacement=0.0)]
        history[0].update(moves=0, splits=0, merges=0, deletions=0)
        for it in range(1, self.iters + 1):
            h = rows[it - 1]
            history.append(
                dict(iteration=it, K=float(h[0]), n_points=int(h[1]), max_displacement=float(h[6]))
            )
            history[-1].update(moves=int(h[2]), splits=int(h[3]), merges=int(h[4]), deletions=int(h[5]))
        self.history = history
        return True

    def result(self, seconds):
        n = self.n
        curve = SurfaceCurve(self.mesh, self._points(self.Pi, self.Pf, n), closed=self.closed)
        K = float(_sweep.total(self.M, self.Pi, self.Pf, n, self.closed))
        return SmoothingResult(
            curve=curve,
            initial=self.initial,
            reason=self.reason,
            iterations=self.iters,
            K0=self.K0,
            K=K,
            desired_total=self.p["t"] * self.K0,
            history=self.history,
            origins=self.Pf[:n, _sweep.OX : _sweep.OZ + 1].copy(),
            radii=self.Pf[:n, _sweep.TT].copy(),
            max_local_increase=self.max_local_increase,
            params=dict(self.p),
            seconds=seconds,
            fixed=self.Pi[:n, _sweep.FIX].astype(bool),
        )


# ====================================================================================================
# registry adapter
from meshlines.registry import SolverEntry as _SolverEntry  # noqa: E402


class Lawonn2014(_SolverEntry):
    """Registry entry ``lawonn2014``: the curve-smoothing method of this module."""

    solver_class = CurveSmoother
    solve_method = "smooth"
    name = "lawonn2014"
    role = "smoother"
    description = "Lawonn et al. 2014: geodesic-curvature reduction towards t*K0 with allowable region"
    parameters = {"t": [0.5, 0.1, 0.0]}
    defaults = dict(
        t=0.1,
        tau=0.1,
        iterations=20,
        rings=2,
        desired="per_point",
        tau_mode="curvature",
        step="bounded",
        damping=0.07,
        max_step=0.0175,
        region="rollback",
        order="sequential",
        target_band="none",
        growth_tol=1e-3,
        safeguard_tol=0.05,
        patience=3,
        lemma2_shortcut=True,
        straighten="none",
        fan_merge="free",
        full_below=0.0,
        lowpass_passes=2,
    )
