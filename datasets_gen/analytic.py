"""Meshed analytic surfaces with exact per-vertex differential quantities (test references for curvature,
ridges and feature lines).

Sign convention (shared by all of :mod:`meshlines.datasets_gen`)
-----------------------------------------------------------------
The shape operator is S = dn: the normal curvature in a unit tangent t is ⟨dn(t), t⟩ = −⟨γ'', n⟩ for a
unit-speed surface curve γ with γ' = t. With outward normals a sphere of radius R has k1 = k2 = +1/R and mean
curvature H = (k1 + k2)/2 = +1/R, as in ``docs/feature-lines.md`` §3.2 ("positive for convex regions
with outward normals", II(e) = dn(e)). Closed surfaces carry outward normals; graphs z = f(x, y) carry the
upward normal, so a bowl z = x² + y² has k1 = k2 = −2 at its bottom (the eigenvalues of −Hess f).

Principal curvatures are ordered by signed value, k1 ≥ k2 (re-order by |k| where a method wants
|κ1| ≥ |κ2|). ``d1, d2`` are unit tangents with ``d2 = n × d1``; at umbilics (k1 = k2) they are an arbitrary
orthonormal tangent pair.

Curvature derivatives ``dk1 = D_{d1} k1`` and ``dk2 = D_{d2} k2`` (derivative of each principal curvature
along its own direction, signed by the returned direction) are exact zeros for the sphere, cylinder and torus
(each principal curvature is constant along its own line of curvature). For the ellipsoid and the graphs they
are computed by a fourth-order central difference, step h, of the *exact* curvature formula along a surface
curve through the vertex with velocity d1 (resp. d2): truncation error O(h⁴), with h = 1e-3 times the size of
the surface, so about 1e-10 relative. They are NaN at (near-)umbilic vertices, where
k1 − k2 ≤ 1e-6·(1 + |k1| + |k2|) and D k1 is undefined, and lose accuracy within about 2h of an umbilic
(the stencil then straddles a point where k1 is not smooth).

Exact closed forms are evaluated in floating point; vertices lie on the surface up to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from meshlines._validation import check_in_range, check_int

from .polynomial_surface import _check_coeffs, _cubic_derivatives, cubic_polynomial_surface
from .subdivision import subdivide_midpoint

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "AnalyticSurface",
    "cylinder",
    "ellipsoid",
    "polynomial_graph",
    "saddle",
    "sphere",
    "torus",
]

_UMBILIC_TOL = 1e-6


@dataclass(frozen=True, eq=False)
class AnalyticSurface:
    """A triangle mesh sampled from an analytic surface, with exact per-vertex differential quantities.

    Attributes
    ----------
    V : (n, 3) ndarray of float64
        Vertices (on the surface up to rounding).
    F : (m, 3) ndarray of int64
        Triangles, counter-clockwise seen from the side the normals point to.
    normals : (n, 3) ndarray of float64
        Exact unit normals (outward for closed surfaces and the cylinder, upward for graphs).
    k1, k2 : (n,) ndarray of float64
        Principal curvatures, ``k1 >= k2``, sign convention of the module docstring (sphere: +1/R).
    d1, d2 : (n, 3) ndarray of float64
        Unit principal directions, tangent, ``d2 = normals × d1``.
    dk1, dk2 : (n,) ndarray of float64
        D_{d1} k1 and D_{d2} k2 (exact or fourth-order finite differences of the exact formulas; NaN at
        umbilics), see the module docstring.
    name : str
        Generator name.
    params : dict
        Generator parameters.
    """

    V: np.ndarray
    F: np.ndarray
    normals: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray
    d2: np.ndarray
    dk1: np.ndarray
    dk2: np.ndarray
    name: str
    params: dict = field(default_factory=dict)

    @property
    def gaussian_curvature(self) -> NDArray[np.float64]:
        """K = k1·k2 per vertex."""
        return self.k1 * self.k2

    @property
    def mean_curvature(self) -> NDArray[np.float64]:
        """H = (k1 + k2)/2 per vertex (+1/R on a sphere with outward normals)."""
        return 0.5 * (self.k1 + self.k2)


# ----------------------------------------------------------------------------------------------- helpers


def _tangent_basis(N):
    helper = np.zeros_like(N)
    helper[np.arange(N.shape[0]), np.argmin(np.abs(N), axis=1)] = 1.0
    t1 = np.cross(N, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(N, t1)


def _implicit_frame(grad, hess):
    """Normals, k1 ≥ k2, d1, d2 of the level set g = 0 with gradient ``grad`` (n, 3) and Hessian ``hess``.

    The normal is ∇g/|∇g| and dn = P·Hess g/|∇g| on the tangent plane (P the tangent projector), so the shape
    operator restricted to an orthonormal tangent basis (t1, t2) is B = Tᵀ Hess g T / |∇g|.
    """
    length = np.linalg.norm(grad, axis=1)
    N = grad / length[:, None]
    t1, t2 = _tangent_basis(N)
    Ht1 = np.einsum("nij,nj->ni", hess, t1)
    Ht2 = np.einsum("nij,nj->ni", hess, t2)
    a = np.einsum("ni,ni->n", t1, Ht1) / length
    b = np.einsum("ni,ni->n", t1, Ht2) / length
    c = np.einsum("ni,ni->n", t2, Ht2) / length
    mean = 0.5 * (a + c)
    r = np.hypot(0.5 * (a - c), b)
    theta = 0.5 * np.arctan2(2.0 * b, a - c)
    d1 = np.cos(theta)[:, None] * t1 + np.sin(theta)[:, None] * t2
    d1 /= np.linalg.norm(d1, axis=1, keepdims=True)
    return N, mean + r, mean - r, d1, np.cross(N, d1)


def _fd4(fun, h):
    """Fourth-order central difference of fun(s) at s = 0."""
    return (fun(-2 * h) - 8.0 * fun(-h) + 8.0 * fun(h) - fun(2 * h)) / (12.0 * h)


def _umbilic(k1, k2):
    return (k1 - k2) <= _UMBILIC_TOL * (1.0 + np.abs(k1) + np.abs(k2))


def _icosahedron():
    t = (1.0 + np.sqrt(5.0)) / 2.0
    V = np.array(
        [
            [-1, t, 0],
            [1, t, 0],
            [-1, -t, 0],
            [1, -t, 0],
            [0, -1, t],
            [0, 1, t],
            [0, -1, -t],
            [0, 1, -t],
            [t, 0, -1],
            [t, 0, 1],
            [-t, 0, -1],
            [-t, 0, 1],
        ],
        dtype=np.float64,
    )
    F = np.array(
        [
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ],
        dtype=np.int64,
    )
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    # orient outward (the icosahedron is star-shaped about the origin)
    Nf = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    flip = np.einsum("ij,ij->i", Nf, V[F].mean(axis=1)) < 0
    F[flip] = F[flip][:, [0, 2, 1]]
    return V, F


def _unit_icosphere(subdivisions):
    V, F = _icosahedron()
    for _ in range(subdivisions):
        V, F = subdivide_midpoint(V, F)
        V /= np.linalg.norm(V, axis=1, keepdims=True)
    return V, F


def _periodic_quads(n_u, n_v, *, wrap_v):
    """Faces of a (u, v) grid, vertex (i, j) at index j*n_u + i, u periodic, v periodic if ``wrap_v``."""
    rows = n_v if wrap_v else n_v - 1
    jj, ii = np.meshgrid(np.arange(rows), np.arange(n_u), indexing="ij")
    i1 = (ii + 1) % n_u
    j1 = (jj + 1) % n_v
    a = jj * n_u + ii
    b = jj * n_u + i1
    c = j1 * n_u + i1
    d = j1 * n_u + ii
    F = np.empty((2 * a.size, 3), dtype=np.int64)
    F[0::2] = np.stack([a.ravel(), b.ravel(), c.ravel()], axis=1)
    F[1::2] = np.stack([a.ravel(), c.ravel(), d.ravel()], axis=1)
    return F


# ----------------------------------------------------------------------------------------------- surfaces


def sphere(radius: float = 1.0, *, subdivisions: int = 3) -> AnalyticSurface:
    """Icosphere of the given radius with exact curvature.

    Parameters
    ----------
    radius : float, optional
        R > 0.
    subdivisions : int, optional
        Number of 1-to-4 midpoint subdivisions of the icosahedron (vertices re-projected onto the sphere after
        each); 10·4^s + 2 vertices and 20·4^s faces.

    Returns
    -------
    AnalyticSurface
        Outward normals p/R, k1 = k2 = 1/R, dk1 = dk2 = 0; d1, d2 an arbitrary orthonormal tangent pair.

    Examples
    --------
    >>> s = sphere(2.0, subdivisions=1)
    >>> s.V.shape, s.F.shape
    ((42, 3), (80, 3))
    >>> bool(np.allclose(np.linalg.norm(s.V, axis=1), 2.0)), float(s.k1[0]), float(s.mean_curvature[0])
    (True, 0.5, 0.5)
    """
    R = check_in_range(radius, 0.0, None, name="radius", lo_open=True)
    s = check_int(subdivisions, name="subdivisions", minimum=0)
    U, F = _unit_icosphere(s)
    V = R * U
    N = U.copy()
    d1, d2 = _tangent_basis(N)
    k = np.full(V.shape[0], 1.0 / R)
    zero = np.zeros(V.shape[0])
    return AnalyticSurface(
        V, F, N, k, k.copy(), d1, d2, zero, zero.copy(), "sphere", {"radius": R, "subdivisions": s}
    )


def _ellipsoid_frame(P, axes):
    inv2 = 1.0 / axes**2
    grad = 2.0 * P * inv2
    hess = np.broadcast_to(np.diag(2.0 * inv2), (P.shape[0], 3, 3))
    return _implicit_frame(grad, hess)


def ellipsoid(a: float, b: float, c: float, *, resolution: int = 3) -> AnalyticSurface:
    """Ellipsoid x²/a² + y²/b² + z²/c² = 1 with exact curvature.

    Parameters
    ----------
    a, b, c : float
        Semi-axes along x, y, z (> 0).
    resolution : int, optional
        Subdivision level of the underlying icosphere (10·4^r + 2 vertices); the unit icosphere is scaled by
        (a, b, c), which keeps its orientation and puts every vertex on the ellipsoid.

    Returns
    -------
    AnalyticSurface
        Outward normals; k from the implicit form (shape operator P·Hess g·P/|∇g|); dk1, dk2 by finite
        differences of the exact formula along the radially projected curve (p + s·d)/ρ(p + s·d), where
        ρ(q)² = Σ q_i²/a_i² (its velocity at s = 0 is d because d is tangent).

    Notes
    -----
    Known values: at (a, 0, 0) the principal curvatures are a/b² and a/c² with directions y and z.

    Examples
    --------
    >>> e = ellipsoid(3.0, 2.0, 1.0, resolution=2)
    >>> i = int(np.argmax(e.V[:, 0]))  # the vertex (3, 0, 0)
    >>> e.V[i].tolist(), round(float(e.k1[i]), 12), round(float(e.k2[i]), 12)
    ([3.0, 0.0, 0.0], 3.0, 0.75)
    """
    axes = np.array(
        [check_in_range(v, 0.0, None, name=nm, lo_open=True) for v, nm in ((a, "a"), (b, "b"), (c, "c"))]
    )
    r = check_int(resolution, name="resolution", minimum=0)
    U, F = _unit_icosphere(r)
    V = U * axes
    N, k1, k2, d1, d2 = _ellipsoid_frame(V, axes)

    def k_along(d, which):
        def fun(s):
            Q = V + s * d
            Q = Q / np.sqrt(np.sum((Q / axes) ** 2, axis=1))[:, None]
            kk = _ellipsoid_frame(Q, axes)
            return kk[1] if which == 1 else kk[2]

        return fun

    h = 1e-3 * float(axes.min())
    dk1 = _fd4(k_along(d1, 1), h)
    dk2 = _fd4(k_along(d2, 2), h)
    umb = _umbilic(k1, k2)
    dk1[umb] = np.nan
    dk2[umb] = np.nan
    return AnalyticSurface(
        V,
        F,
        N,
        k1,
        k2,
        d1,
        d2,
        dk1,
        dk2,
        "ellipsoid",
        {"a": float(axes[0]), "b": float(axes[1]), "c": float(axes[2]), "resolution": r},
    )


def torus(R: float, r: float, *, n_major: int = 48, n_minor: int = 24) -> AnalyticSurface:
    """Ring torus ((√(x² + y²) − R)² + z² = r², axis z, with closed-form curvature.

    Parameters
    ----------
    R : float
        Distance from the axis to the tube centre (R > r).
    r : float
        Tube radius (> 0).
    n_major, n_minor : int, optional
        Vertices around the axis (angle u) and around the tube (angle v), each ≥ 3. Vertex (i, j) at
        u = 2πi/n_major, v = 2πj/n_minor has index ``j * n_major + i`` and position
        ((R + r cos v) cos u, (R + r cos v) sin u, r sin v).

    Returns
    -------
    AnalyticSurface
        Outward normal (cos v cos u, cos v sin u, sin v); k1 = 1/r along the meridian
        d1 = (−sin v cos u, −sin v sin u, cos v); k2 = cos v/(R + r cos v) along the parallel; dk1 = dk2 = 0.

    Notes
    -----
    Outer equator (v = 0): k = 1/r, 1/(R + r); inner equator (v = π): 1/r, −1/(R − r); top (v = π/2): 1/r, 0.

    Examples
    --------
    >>> t = torus(2.0, 0.5, n_major=8, n_minor=4)
    >>> t.V.shape, t.F.shape
    ((32, 3), (64, 3))
    >>> float(t.k1[0]), float(t.k2[0])  # outer equator: 1/r and 1/(R + r)
    (2.0, 0.4)
    """
    R = check_in_range(R, 0.0, None, name="R", lo_open=True)
    r = check_in_range(r, 0.0, None, name="r", lo_open=True)
    if not r < R:
        raise ValueError(f"r: must be smaller than R for a ring torus, got R={R!r}, r={r!r}")
    n_major = check_int(n_major, name="n_major", minimum=3)
    n_minor = check_int(n_minor, name="n_minor", minimum=3)
    vv, uu = np.meshgrid(
        2 * np.pi * np.arange(n_minor) / n_minor, 2 * np.pi * np.arange(n_major) / n_major, indexing="ij"
    )
    u, v = uu.ravel(), vv.ravel()
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    rho = R + r * cv
    V = np.stack([rho * cu, rho * su, r * sv], axis=1)
    N = np.stack([cv * cu, cv * su, sv], axis=1)
    d1 = np.stack([-sv * cu, -sv * su, cv], axis=1)
    d2 = np.cross(N, d1)
    k1 = np.full(u.size, 1.0 / r)
    k2 = cv / rho
    F = _periodic_quads(n_major, n_minor, wrap_v=True)
    zero = np.zeros(u.size)
    return AnalyticSurface(
        V,
        F,
        N,
        k1,
        k2,
        d1,
        d2,
        zero,
        zero.copy(),
        "torus",
        {"R": R, "r": r, "n_major": n_major, "n_minor": n_minor},
    )


def cylinder(
    radius: float = 1.0, height: float = 2.0, *, n_around: int = 32, n_along: int = 9
) -> AnalyticSurface:
    """Open circular cylinder x² + y² = ρ², −height/2 ≤ z ≤ height/2, with two boundary loops.

    Parameters
    ----------
    radius : float, optional
        ρ > 0.
    height : float, optional
        Length along z (> 0).
    n_around : int, optional
        Vertices per ring (≥ 3); vertex (i, j) at angle 2πi/n_around has index ``j * n_around + i``.
    n_along : int, optional
        Number of rings (≥ 2), equally spaced in z.

    Returns
    -------
    AnalyticSurface
        Outward radial normals; k1 = 1/ρ around (d1 = (−sin θ, cos θ, 0)), k2 = 0 along d2 = (0, 0, 1);
        dk1 = dk2 = 0.

    Examples
    --------
    >>> c = cylinder(0.5, 1.0, n_around=6, n_along=3)
    >>> c.V.shape, c.F.shape, float(c.k1[0]), float(c.k2[0]), float(c.gaussian_curvature[0])
    ((18, 3), (24, 3), 2.0, 0.0, 0.0)
    """
    rho = check_in_range(radius, 0.0, None, name="radius", lo_open=True)
    height = check_in_range(height, 0.0, None, name="height", lo_open=True)
    n_around = check_int(n_around, name="n_around", minimum=3)
    n_along = check_int(n_along, name="n_along", minimum=2)
    zz, tt = np.meshgrid(
        np.linspace(-height / 2, height / 2, n_along),
        2 * np.pi * np.arange(n_around) / n_around,
        indexing="ij",
    )
    t, z = tt.ravel(), zz.ravel()
    ct, st = np.cos(t), np.sin(t)
    V = np.stack([rho * ct, rho * st, z], axis=1)
    N = np.stack([ct, st, np.zeros_like(t)], axis=1)
    d1 = np.stack([-st, ct, np.zeros_like(t)], axis=1)
    d2 = np.cross(N, d1)
    F = _periodic_quads(n_around, n_along, wrap_v=False)
    zero = np.zeros(t.size)
    return AnalyticSurface(
        V,
        F,
        N,
        np.full(t.size, 1.0 / rho),
        zero.copy(),
        d1,
        d2,
        zero.copy(),
        zero.copy(),
        "cylinder",
        {"radius": rho, "height": height, "n_around": n_around, "n_along": n_along},
    )


def _graph_frame(c, x, y):
    f, fx, fy, fxx, fxy, fyy = _cubic_derivatives(c, x, y)
    grad = np.stack([-fx, -fy, np.ones_like(fx)], axis=1)
    hess = np.zeros((x.size, 3, 3))
    hess[:, 0, 0] = -fxx
    hess[:, 0, 1] = hess[:, 1, 0] = -fxy
    hess[:, 1, 1] = -fyy
    return _implicit_frame(grad, hess)


def polynomial_graph(
    coeffs: ArrayLike, *, n: int = 41, extent: float = 1.0, diagonal: str = "same"
) -> AnalyticSurface:
    """Graph of a cubic polynomial (the Table 1 surfaces) with exact curvature.

    Parameters
    ----------
    coeffs : (7,) array_like of float
        A…G of f(x, y) = Ax² + Bxy + Cy² + Dx³ + Ex²y + Fxy² + Gy³.
    n : int, optional
        Vertices per side.
    extent : float, optional
        Domain [−extent, extent]².
    diagonal : {'same', 'alternating'}, optional
        Triangulation, as in :func:`~meshlines.datasets_gen.cubic_polynomial_surface` (same vertex layout,
        index ``j * n + i``).

    Returns
    -------
    AnalyticSurface
        Upward normals; curvature from the implicit form g = z − f (independent of the fundamental-form route
        of :meth:`PolynomialSurface.principal_curvatures`, which it matches); dk1, dk2 by finite differences
        along (x, y) + s·(d_x, d_y) lifted to the graph.

    Examples
    --------
    >>> g = polynomial_graph([0.5, 0, 0.5, 0, 0, 0, 0], n=5)  # z = (x² + y²)/2, umbilic bottom
    >>> i = 12  # the centre vertex (0, 0)
    >>> float(g.k1[i]), float(g.k2[i]), bool(np.isnan(g.dk1[i]))
    (-1.0, -1.0, True)
    """
    c = _check_coeffs(coeffs)
    surf = cubic_polynomial_surface(c, n=n, extent=extent, diagonal=diagonal)
    x, y = surf.xy[:, 0], surf.xy[:, 1]
    N, k1, k2, d1, d2 = _graph_frame(c, x, y)

    def k_along(d, which):
        def fun(s):
            kk = _graph_frame(c, x + s * d[:, 0], y + s * d[:, 1])
            return kk[1] if which == 1 else kk[2]

        return fun

    h = 1e-3 * surf.extent
    dk1 = _fd4(k_along(d1, 1), h)
    dk2 = _fd4(k_along(d2, 2), h)
    umb = _umbilic(k1, k2)
    dk1[umb] = np.nan
    dk2[umb] = np.nan
    return AnalyticSurface(
        surf.V,
        surf.F,
        N,
        k1,
        k2,
        d1,
        d2,
        dk1,
        dk2,
        "polynomial_graph",
        {"coeffs": c.tolist(), "n": surf.n, "extent": surf.extent, "diagonal": diagonal},
    )


def saddle(*, n: int = 41, extent: float = 1.0, scale: float = 1.0) -> AnalyticSurface:
    """Saddle z = scale·(x² − y²), a :func:`polynomial_graph` with A = scale, C = −scale.

    Parameters
    ----------
    n : int, optional
        Vertices per side.
    extent : float, optional
        Domain [−extent, extent]².
    scale : float, optional
        Height factor (non-zero; negative flips the saddle).

    Returns
    -------
    AnalyticSurface
        At the origin k1 = 2·scale along y and k2 = −2·scale along x (upward normal, sign convention above).

    Examples
    --------
    >>> s = saddle(n=3)
    >>> float(s.k1[4]), float(s.k2[4]), float(abs(s.d1[4, 1]))  # k1 along the y axis
    (2.0, -2.0, 1.0)
    """
    scale = check_in_range(scale, None, None, name="scale")
    if scale == 0:
        raise ValueError("scale: must be non-zero (scale = 0 is a plane), got 0")
    out = polynomial_graph([scale, 0, -scale, 0, 0, 0, 0], n=n, extent=extent)
    return AnalyticSurface(
        out.V,
        out.F,
        out.normals,
        out.k1,
        out.k2,
        out.d1,
        out.d2,
        out.dk1,
        out.dk2,
        "saddle",
        {"n": out.params["n"], "extent": out.params["extent"], "scale": scale},
    )
