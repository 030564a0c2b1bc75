"""Manifold splines by constrained optimisation (in the spirit of Hofer & Pottmann 2004).

No global parameterisation: the curve is a chain of 3D points x_0 … x_{N−1} (the initial curve resampled
about ``spacing`` mean edge lengths apart) that is kept on the surface. The energy is the discrete
spline-in-tension energy plus a fit term,

    E(x) = w_len Σ ‖x_{i+1} − x_i‖² + w_bend Σ ‖x_{i−1} − 2x_i + x_{i+1}‖² + w_fit Σ ‖x_i − x_i⁰‖²,

with cyclic indices for closed curves and the two end points fixed for open ones. It is minimised by a
predictor–corrector iteration ([DERIVED] from the paper's description, ``docs/method.md`` §5.1):

* **predictor** (``step="tangent"``, default): each free point moves in the tangent plane of its face,
  x_i = x_i^k + T_i y_i with an orthonormal 2 × 3 frame T_i, and E + w_prox Σ ‖T_i y_i‖² is minimised over
  the y_i with nlopt's ``LD_LBFGS`` (the energy is quadratic; its gradient is exact). ``step="free"``
  minimises E + w_prox Σ ‖x_i − x_i^k‖² over unconstrained 3D positions instead (also ``LD_LBFGS``);
* **corrector**: every point is projected back to the closest surface point with a CGAL AABB tree;
* stop when the largest move of an iteration is below ``tol`` mean edge lengths, or after ``max_iter``.

The proximal weight w_prox damps the predictor. In tangent mode it does not change the fixed point (there
the step vanishes) and defaults to 0: the iteration then typically converges in about 5 steps. In free mode
it is what makes the iteration local at all (without it every predictor returns the same unconstrained
minimiser); its fixed points satisfy ∇E ∥ normal only up to O(‖∇E‖ / w_prox), so free mode is the cruder,
biased variant, kept for comparison.

The optimised points are then mapped onto the surface as a surface curve of edge crossings: consecutive
points, located in their faces, are joined by the plane walk of :mod:`meshlines.baselines._trace`
(subdividing at projected midpoints when neighbours are far apart) and the face points themselves are
dropped wherever their neighbours share a triangle.

Hyper-parameters ([DERIVED]): w_len = 0, w_bend = 10, w_fit = 1, spacing = 0.5, max_iter = 50; the
weights act per sample point, so their ratio, not the mesh scale, sets the
smoothing (the energy is quadratic: scaling the mesh scales all terms alike). Measured [CHECKED] on 40 × 40
cubic height fields with parametric noise of 0.2 grid spacings (a Dijkstra curve through three control
vertices): K/K0 = 0.17–0.24 at a Hausdorff distance of 0.6–0.8 mean edge lengths, in 3–5 iterations.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.sparse as sp

from meshlines._validation import check_choice, check_in_range, check_int

from ._common import check_curve, check_mesh, check_weight, clean_input, finish, resample_polyline
from ._deps import import_nlopt
from ._project import SurfaceProjector
from ._trace import trace_points

if TYPE_CHECKING:
    from meshlines.mesh import Mesh
    from meshlines.surface_curve import SurfaceCurve

    from ._result import BaselineResult

__all__ = ["ManifoldSplineSolver", "fit_manifold_spline", "ManifoldSpline"]

STEPS = ("tangent", "free")


def _difference_operators(N, closed):
    """First and second difference matrices (sparse), cyclic for closed curves."""
    I = sp.identity(N, format="csr")
    if closed:
        S = sp.diags([np.ones(N - 1), np.ones(1)], [1, -(N - 1)], shape=(N, N), format="csr")  # shift
        D1 = S - I
        D2 = S - 2 * I + S.T
    else:
        D1 = sp.diags([-np.ones(N - 1), np.ones(N - 1)], [0, 1], shape=(N - 1, N), format="csr")
        D2 = sp.diags(
            [np.ones(N - 2), -2 * np.ones(N - 2), np.ones(N - 2)], [0, 1, 2], shape=(N - 2, N), format="csr"
        )
    return D1, D2


def _smooth_normals(mesh, X, faces):
    """Vertex normals interpolated with the barycentric coordinates of ``X`` in ``faces`` (continuous
    across edges, unlike face normals, so tangent planes do not jump when a point changes face)."""
    tri = mesh.F[faces]
    A, B, C = (mesh.V[tri[:, k]] for k in range(3))
    v0, v1, v2 = B - A, C - A, X - A
    d00, d01, d11 = (np.einsum("ij,ij->i", p, q) for p, q in ((v0, v0), (v0, v1), (v1, v1)))
    d20, d21 = np.einsum("ij,ij->i", v2, v0), np.einsum("ij,ij->i", v2, v1)
    den = d00 * d11 - d01 * d01
    v = np.divide(d11 * d20 - d01 * d21, den, out=np.zeros_like(den), where=den > 0)
    w = np.divide(d00 * d21 - d01 * d20, den, out=np.zeros_like(den), where=den > 0)
    bary = np.clip(np.c_[1 - v - w, v, w], 0.0, 1.0)
    VN = mesh.vertex_normals
    n = np.einsum("ij,ijk->ik", bary, VN[tri])
    nn = np.linalg.norm(n, axis=1, keepdims=True)
    fallback = mesh.face_normals[faces]
    return np.where(nn > 1e-12, n / np.maximum(nn, 1e-300), fallback)


def _tangent_frames(normals):
    """Orthonormal tangent frames ``(N, 2, 3)`` for unit normals ``(N, 3)``."""
    n = normals
    helper = np.where(np.abs(n[:, :1]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(n, t1)
    return np.stack([t1, t2], axis=1)


class ManifoldSplineSolver:
    """Reusable manifold-spline baseline for one mesh: the AABB tree is built once (convention 8).

    Parameters
    ----------
    mesh : Mesh
        A manifold triangle mesh.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> from meshlines.initial_curves import dijkstra_curve
    >>> n = 12
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), 0.2 * x.ravel() * y.ravel()]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> mesh = Mesh(V, F)
    >>> solver = ManifoldSplineSolver(mesh)
    >>> c0 = dijkstra_curve(mesh, [1 * n + 1, 3 * n + 9, 10 * n + 6], hairpins="keep")
    >>> res = solver.fit(c0)
    >>> res.K < res.K0, res.curve.points[-1] == c0.points[-1]
    (True, True)
    """

    def __init__(self, mesh: Mesh) -> None:
        self.mesh = check_mesh(mesh, what="the manifold-spline baseline")
        self._projector: SurfaceProjector | None = None

    @property
    def projector(self) -> SurfaceProjector:
        if self._projector is None:
            self._projector = SurfaceProjector(self.mesh.V, self.mesh.F)
        return self._projector

    def fit(
        self,
        curve: SurfaceCurve | Sequence[int],
        *,
        w_len: float = 0.0,
        w_bend: float = 10.0,
        w_fit: float = 1.0,
        w_prox: float | None = None,
        spacing: float = 0.5,
        step: str = "tangent",
        max_iter: int = 50,
        tol: float = 1e-4,
        patience: int = 3,
        closed: bool = False,
    ) -> BaselineResult:
        """Optimise the spline energy over points on the surface and map the result to a surface curve.

        Parameters
        ----------
        curve : SurfaceCurve or sequence of int
            The initial curve (or control vertices joined by Dijkstra paths; ``closed`` closes them).
        w_len, w_bend, w_fit : float >= 0
            Weights of the length (membrane), bending and fit terms; w_fit + w_bend + w_len > 0.
        w_prox : float >= 0, optional
            Proximal weight of the predictor. Default: 0 for ``step="tangent"`` (the tangent-plane step is
            already local), w_len + w_bend + w_fit for ``step="free"`` (needed there, see Notes).
        spacing : float > 0
            Resampling step in mean edge lengths.
        step : {"tangent", "free"}
            Predictor: minimise in the tangent planes, or freely in 3D (both then project).
        max_iter : int >= 1
            Maximum number of predictor–corrector iterations.
        tol : float > 0
            Stop when no point moves more than ``tol`` mean edge lengths in an iteration.
        patience : int >= 1
            Also stop after this many iterations without a decrease of the energy (on the surface); the best
            state seen is returned.

        Returns
        -------
        BaselineResult
            ``info``: ``n_samples`` (optimisation points), ``iterations``, ``reason`` (``"converged"``,
            ``"stalled"``, ``"max_iter"``), ``max_move`` (last iteration, in
            mean edge lengths), ``energy0``, ``energy`` (before/after, on the surface), ``lbfgs_evals``,
            ``trace`` (walk statistics), ``distance``, ``setup_seconds``.
        """
        tic = time.perf_counter()
        mesh = self.mesh
        w_len = check_weight(w_len, name="w_len")
        w_bend = check_weight(w_bend, name="w_bend")
        w_fit = check_weight(w_fit, name="w_fit")
        if w_len + w_bend + w_fit == 0:
            raise ValueError("w_len, w_bend, w_fit: at least one weight must be > 0")
        spacing = check_in_range(spacing, 0.0, None, name="spacing", lo_open=True)
        step = check_choice(step, STEPS, name="step")
        if w_prox is None:
            w_prox = 0.0 if step == "tangent" else (w_len + w_bend + w_fit)
        w_prox = check_weight(w_prox, name="w_prox")
        max_iter = check_int(max_iter, name="max_iter", minimum=1)
        tol = check_in_range(tol, 0.0, None, name="tol", lo_open=True)
        patience = check_int(patience, name="patience", minimum=1)
        initial = check_curve(mesh, curve, closed=closed)
        curve, input_cleanup = clean_input(initial)
        closed = curve.closed
        params = dict(
            w_len=w_len,
            w_bend=w_bend,
            w_fit=w_fit,
            w_prox=w_prox,
            spacing=spacing,
            step=step,
            max_iter=max_iter,
            tol=tol,
            patience=patience,
        )
        t_setup = time.perf_counter()
        proj = self.projector
        setup = time.perf_counter() - t_setup
        h = mesh.mean_edge_length

        X0, _ = resample_polyline(curve.positions, spacing * h, closed=closed)
        N = len(X0)
        D1, D2 = _difference_operators(N, closed)
        free = np.ones(N, dtype=bool)
        if not closed:
            free[0] = free[-1] = False

        D1t, D2t = D1.T.tocsr(), D2.T.tocsr()

        def energy(X):  # written as sums of squares: no cancellation near the minimum
            A, B, R = D1 @ X, D2 @ X, X - X0
            return float(w_len * np.sum(A * A) + w_bend * np.sum(B * B) + w_fit * np.sum(R * R))

        def grad(X):
            return 2.0 * (w_len * (D1t @ (D1 @ X)) + w_bend * (D2t @ (D2 @ X)) + w_fit * (X - X0))

        nlopt = import_nlopt()
        X, faces = proj.closest(X0)
        X[~free] = X0[~free]
        e0 = energy(X)
        best_state = (e0, X.copy())
        evals = 0
        it, max_move, stalled, reason = 0, np.inf, 0, "max_iter"
        idx = np.flatnonzero(free)
        for it in range(1, max_iter + 1):  # noqa: B007 - read after the loop
            if idx.size == 0:
                reason = "no_free_points"
                break
            Xk = X.copy()
            if step == "tangent":
                T = _tangent_frames(_smooth_normals(mesh, Xk[idx], faces[idx]))  # (n_free, 2, 3)

                def unpack(y, T=T, Xk=Xk):
                    Z = Xk.copy()
                    Z[idx] += np.einsum("ij,ijk->ik", y.reshape(-1, 2), T)
                    return Z

                def obj(y, g, T=T, unpack=unpack):
                    nonlocal evals
                    evals += 1
                    Z = unpack(y)
                    if g.size:
                        G = grad(Z)[idx]
                        g[:] = (np.einsum("ik,ijk->ij", G, T) + 2 * w_prox * y.reshape(-1, 2)).ravel()
                    return energy(Z) + w_prox * float(y @ y)

                y0 = np.zeros(2 * idx.size)
            else:

                def unpack(y, Xk=Xk):  # type: ignore[misc]  # the free-step variant has no tangent frames
                    Z = Xk.copy()
                    Z[idx] = y.reshape(-1, 3)
                    return Z

                def obj(y, g, Xk=Xk, unpack=unpack):
                    nonlocal evals
                    evals += 1
                    Z = unpack(y)
                    dz = Z[idx] - Xk[idx]
                    if g.size:
                        g[:] = (grad(Z)[idx] + 2 * w_prox * dz).ravel()
                    return energy(Z) + w_prox * float(np.sum(dz * dz))

                y0 = Xk[idx].ravel()
            best = [np.inf, None]

            def tracked(y, g, obj=obj, best=best):
                f = obj(y, g)
                if f < best[0]:
                    best[0], best[1] = f, np.array(y, copy=True)
                return f

            opt = nlopt.opt(nlopt.LD_LBFGS, y0.size)
            opt.set_min_objective(tracked)
            opt.set_ftol_rel(1e-13)
            opt.set_xtol_abs(1e-10 * h)
            opt.set_maxeval(2000)
            try:
                opt.optimize(y0)
            except (nlopt.RoundoffLimited, nlopt.runtime_error):  # line search stalled at round-off level:
                pass  # keep the best point seen (the predictor energy is a convex quadratic)
            Z = unpack(best[1] if best[1] is not None else y0)
            Xn, fn = proj.closest(Z[idx])
            X = Xk.copy()
            X[idx] = Xn
            faces = faces.copy()
            faces[idx] = fn
            max_move = float(np.max(np.linalg.norm(X - Xk, axis=1))) / h
            e = energy(X)
            if e < best_state[0] * (1.0 - 1e-9):
                best_state, stalled = (e, X.copy()), 0
            else:
                stalled += 1
            if max_move < tol:
                reason = "converged"
                break
            if stalled >= patience:
                # on a polyhedral surface the corrector can cycle between faces at a crease; stop at the
                # best state instead of iterating on
                reason = "stalled"
                break
        X = best_state[1]

        # map the optimised points to a surface curve of edge crossings
        pts, pos = proj.locate(X)
        if not closed:
            pts[0], pts[-1] = curve.points[0], curve.points[-1]
            pos[0], pos[-1] = curve.positions[0], curve.positions[-1]
        chain, stats = trace_points(mesh, pts, pos, closed=closed, locate=proj.locate)
        info = dict(
            input_cleanup=input_cleanup,
            n_samples=N,
            iterations=it,
            reason=reason,
            max_move=max_move,
            energy0=e0,
            energy=energy(pos),
            lbfgs_evals=evals,
            trace=stats,
            setup_seconds=setup,
        )
        return finish(
            mesh, initial, chain, params=params, info=info, seconds=time.perf_counter() - tic, closed=closed
        )


def fit_manifold_spline(mesh: Mesh, curve: SurfaceCurve | Sequence[int], **params: Any) -> BaselineResult:
    """Smooth a surface curve as a discrete spline in tension constrained to the surface, in one call.

    Builds a :class:`ManifoldSplineSolver` and calls :meth:`ManifoldSplineSolver.fit`; see there for the
    keyword-only parameters (``w_len``, ``w_bend``, ``w_fit``, ``spacing``, ``step`` ...).

    Notes
    -----
    ``docs/method.md`` §5.1: the iterative alternative to a global parameterisation that the source
    mentions (tangent-space steps followed by projection).

    References
    ----------
    M. Hofer, H. Pottmann. Energy-minimizing splines in manifolds. ACM Trans. Graph. 23(3) (2004) 284–293.
    doi:10.1145/1015706.1015716.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines import Mesh
    >>> n = 10
    >>> x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    >>> V = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    >>> F = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
    >>> F += [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)]
    >>> res = fit_manifold_spline(Mesh(V, F), [1 * n + 1, 2 * n + 8], w_len=1.0, w_fit=0.0)
    >>> round(res.K, 6)  # only the length term: the straight chord
    0.0
    """
    return ManifoldSplineSolver(mesh).fit(curve, **params)


# ====================================================================================================
# registry adapter
from meshlines.registry import SolverEntry as _SolverEntry  # noqa: E402


class ManifoldSpline(_SolverEntry):
    """Registry entry ``manifold_spline``: :func:`fit_manifold_spline`."""

    solver_class = ManifoldSplineSolver
    solve_method = "fit"
    name = "manifold_spline"
    role = "smoother"
    description = "Spline in tension on the surface: tangent-plane L-BFGS predictor, AABB projection"
    parameters = {"w_bend": [1.0, 10.0, 100.0]}
    defaults = dict(
        w_len=0.0,
        w_bend=10.0,
        w_fit=1.0,
        w_prox=None,
        spacing=0.5,
        step="tangent",
        max_iter=50,
        tol=1e-4,
        patience=3,
    )
    requirements = ("CGAL", "nlopt")
