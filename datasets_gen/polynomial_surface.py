"""Random cubic polynomial height fields on a regular grid (the synthetic surfaces of Table 1).

The surfaces are the graphs z = f(x, y) of

    f(x, y) = A x² + B xy + C y² + D x³ + E x²y + F xy² + G y³,

sampled on an n × n vertex grid over [−extent, extent]² (``docs/method.md`` §3.2). With the defaults
(n = 41, extent = 1) neighbouring vertices are exactly 0.05 apart in x and y.

Grid indexing
-------------
Vertex (i, j) sits at x = −extent + h·i, y = −extent + h·j with h = 2·extent/(n − 1), and has index
``j * n + i`` (x varies fastest), see :func:`grid_index`. This is the layout of the stored Table 1
reference curve, ``meshlines/data/table1_initial_curve.json`` (``docs/method.md`` §3.3).

Curvature sign convention (the same for every generator in :mod:`meshlines.datasets_gen`)
--------------------------------------------------------------------------------------------
The shape operator is S = dn, so the normal curvature in a unit tangent t is ⟨dn(t), t⟩ = −⟨γ'', n⟩ for a
unit-speed surface curve γ with γ' = t. A sphere with *outward* normals has k1 = k2 = +1/R. The graphs here
carry the *upward* normal (−f_x, −f_y, 1)/W, so a bowl z = x² + y² has negative curvature: at a critical point
the principal curvatures are the eigenvalues of −Hess f. Principal curvatures are ordered k1 ≥ k2 (signed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int, check_rng

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "PolynomialSurface",
    "PrincipalCurvatures",
    "cubic_polynomial_surface",
    "grid_index",
    "random_cubic_coefficients",
    "random_cubic_surface",
]

_DIAGONALS = ("same", "alternating")


class PrincipalCurvatures(NamedTuple):
    """Principal curvatures ``k1 >= k2`` and unit principal directions ``d1, d2`` (shape ``(..., 3)``)."""

    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray
    d2: np.ndarray


def grid_index(i: ArrayLike, j: ArrayLike, n: int = 41) -> int | NDArray[np.int64]:
    """Index of grid vertex (i, j) in an ``n × n`` grid: ``j * n + i``.

    Parameters
    ----------
    i, j : int or array_like of int
        Column (x) and row (y) indices, each in ``[0, n)``.
    n : int, optional
        Vertices per side.

    Returns
    -------
    int or ndarray of int64
        ``j * n + i``.

    Examples
    --------
    >>> grid_index(0, 0), grid_index(1, 0), grid_index(0, 1)
    (0, 1, 41)
    >>> grid_index([2, 3], [1, 1], n=5).tolist()
    [7, 8]
    """
    n = check_int(n, name="n", minimum=2)
    ii = np.asarray(i)
    jj = np.asarray(j)
    if ii.dtype.kind not in "iu" or jj.dtype.kind not in "iu":
        raise TypeError(f"i, j: grid indices must be integers, got dtypes {ii.dtype}, {jj.dtype}")
    if np.any((ii < 0) | (ii >= n)):
        raise ValueError(f"i: must lie in [0, {n}), got {ii.tolist()}")
    if np.any((jj < 0) | (jj >= n)):
        raise ValueError(f"j: must lie in [0, {n}), got {jj.tolist()}")
    out = jj.astype(np.int64) * n + ii.astype(np.int64)
    return int(out) if out.ndim == 0 else out


def _grid_faces(n, diagonal):
    """Faces of the ``n × n`` grid, two per quad, quads ordered row by row (q = j*(n-1) + i).

    ``"same"``: (i,j),(i+1,j),(i+1,j+1) and (i,j),(i+1,j+1),(i,j+1).
    ``"alternating"``: the same where i + j is even, otherwise split along (i+1,j)–(i,j+1):
    (i,j),(i+1,j),(i,j+1) and (i+1,j),(i+1,j+1),(i,j+1). All faces are counter-clockwise seen from +z.
    """
    jj, ii = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    ii = ii.ravel()
    jj = jj.ravel()
    a = jj * n + ii  # (i, j)
    b = a + 1  # (i+1, j)
    c = a + n + 1  # (i+1, j+1)
    d = a + n  # (i, j+1)
    first = np.stack([a, b, c], axis=1)
    second = np.stack([a, c, d], axis=1)
    if diagonal == "alternating":
        flip = (ii + jj) % 2 == 1
        first[flip] = np.stack([a, b, d], axis=1)[flip]
        second[flip] = np.stack([b, c, d], axis=1)[flip]
    F = np.empty((2 * a.size, 3), dtype=np.int64)
    F[0::2] = first
    F[1::2] = second
    return F


def _check_coeffs(coeffs, *, name="coeffs"):
    try:
        c = np.array(coeffs, dtype=np.float64, copy=True)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot convert to a float array ({e})") from e
    if c.shape != (7,):
        raise ValueError(f"{name}: expected 7 coefficients (A, B, C, D, E, F, G), got shape {c.shape}")
    if not np.all(np.isfinite(c)):
        raise ValueError(f"{name}: coefficients must be finite, got {c.tolist()}")
    c.setflags(write=False)
    return c


def _cubic_derivatives(c, x, y):
    """Return f, f_x, f_y, f_xx, f_xy, f_yy of the cubic with coefficients ``c`` at (x, y)."""
    A, B, C, D, E, F, G = c
    f = A * x * x + B * x * y + C * y * y + D * x**3 + E * x * x * y + F * x * y * y + G * y**3
    fx = 2 * A * x + B * y + 3 * D * x * x + 2 * E * x * y + F * y * y
    fy = B * x + 2 * C * y + E * x * x + 2 * F * x * y + 3 * G * y * y
    fxx = 2 * A + 6 * D * x + 2 * E * y
    fxy = B + 2 * E * x + 2 * F * y
    fyy = 2 * C + 2 * F * x + 6 * G * y
    return f, fx, fy, fxx, fxy, fyy


@dataclass(frozen=True, eq=False)
class PolynomialSurface:
    """A meshed cubic height field with exact evaluation of the underlying graph.

    Attributes
    ----------
    V : (n*n, 3) ndarray of float64
        Vertices; vertex (i, j) has index ``j * n + i`` and lies exactly on the graph.
    F : (2*(n-1)**2, 3) ndarray of int64
        Faces, counter-clockwise seen from +z (face normals have positive z).
    coeffs : (7,) ndarray of float64
        A, B, C, D, E, F, G (read-only).
    xy : (n*n, 2) ndarray of float64
        Parameter-domain coordinates of the vertices (``V[:, :2]`` of the clean mesh).
    n : int
        Vertices per side.
    extent : float
        Half-width of the square domain.
    diagonal : str
        ``"same"`` or ``"alternating"``.

    Notes
    -----
    The arrays are owned by the object and are not copied on access; the noise functions of this subpackage
    return new arrays and never modify ``V``.
    """

    V: np.ndarray
    F: np.ndarray
    coeffs: np.ndarray
    xy: np.ndarray
    n: int
    extent: float
    diagonal: str

    @property
    def spacing(self) -> float:
        """Grid spacing h = 2·extent/(n − 1) (0.05 for the defaults)."""
        return 2.0 * self.extent / (self.n - 1)

    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Exact height f(x, y); broadcasts over array inputs.

        Examples
        --------
        >>> s = cubic_polynomial_surface([1, 0, 0, 0, 0, 0, 0])
        >>> float(s.height(0.5, 2.0))
        0.25
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        return _cubic_derivatives(self.coeffs, x, y)[0]

    def gradient(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Exact gradient (f_x, f_y), shape ``(..., 2)``."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        _, fx, fy, *_ = _cubic_derivatives(self.coeffs, x, y)
        return np.stack([fx, fy], axis=-1)

    def normal(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Exact upward unit normal (−f_x, −f_y, 1)/√(1 + f_x² + f_y²), shape ``(..., 3)``.

        Examples
        --------
        >>> s = cubic_polynomial_surface([0, 0, 0, 0, 0, 0, 0])
        >>> s.normal(0.3, -0.2).tolist()
        [-0.0, -0.0, 1.0]
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        _, fx, fy, *_ = _cubic_derivatives(self.coeffs, x, y)
        N = np.stack([-fx, -fy, np.ones_like(fx)], axis=-1)
        return N / np.linalg.norm(N, axis=-1, keepdims=True)

    def principal_curvatures(self, x: ArrayLike, y: ArrayLike) -> PrincipalCurvatures:
        """Exact principal curvatures and directions of the graph at (x, y).

        Computed from the first fundamental form (E, F, G) = (1 + f_x², f_x f_y, 1 + f_y²) and the second
        fundamental form (L, M, N) = −(f_xx, f_xy, f_yy)/W, W = √(1 + f_x² + f_y²), which carries the sign
        convention of this module (S = dn with the upward normal, see the module docstring). The principal
        curvatures solve det(II − k I) = 0: k = H ± √(H² − K) with K = (LN − M²)/(EG − F²) and
        H = (EN − 2FM + GL)/(2(EG − F²)).

        Parameters
        ----------
        x, y : float or array_like
            Domain points (broadcast together).

        Returns
        -------
        PrincipalCurvatures
            ``k1 >= k2`` with shape ``(...)`` and unit tangent directions ``d1, d2`` with shape ``(..., 3)``;
            ``d2 = n × d1``. At umbilics (k1 = k2) ``d1`` is the x-direction of the tangent plane.

        Examples
        --------
        A pure quadratic z = x² − 3y²/2 (Hessian diag(2, −3)) at the origin:

        >>> s = cubic_polynomial_surface([1, 0, -1.5, 0, 0, 0, 0])
        >>> pc = s.principal_curvatures(0.0, 0.0)
        >>> float(pc.k1), float(pc.k2)
        (3.0, -2.0)
        >>> pc.d1.tolist()
        [0.0, 1.0, 0.0]
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        _, fx, fy, fxx, fxy, fyy = _cubic_derivatives(self.coeffs, x, y)
        W = np.sqrt(1.0 + fx * fx + fy * fy)
        E, Fm, G = 1.0 + fx * fx, fx * fy, 1.0 + fy * fy
        L, M, N = -fxx / W, -fxy / W, -fyy / W
        det_I = E * G - Fm * Fm
        K = (L * N - M * M) / det_I
        H = (E * N - 2.0 * Fm * M + G * L) / (2.0 * det_I)
        disc = np.sqrt(np.maximum(H * H - K, 0.0))
        k1 = H + disc
        k2 = H - disc
        # Eigenvector of (II - k1 I) v = 0 in parameter coordinates (a, b); use the better-conditioned row.
        r1 = np.stack([M - k1 * Fm, -(L - k1 * E)], axis=-1)
        r2 = np.stack([N - k1 * G, -(M - k1 * Fm)], axis=-1)
        use2 = np.linalg.norm(r2, axis=-1) > np.linalg.norm(r1, axis=-1)
        ab = np.where(use2[..., None], r2, r1)
        Xx = np.stack([np.ones_like(fx), np.zeros_like(fx), fx], axis=-1)
        Xy = np.stack([np.zeros_like(fx), np.ones_like(fx), fy], axis=-1)
        d1 = ab[..., :1] * Xx + ab[..., 1:] * Xy
        scale = np.maximum(np.abs(k1), np.abs(k2)) + 1.0
        umbilic = np.linalg.norm(ab, axis=-1) <= 1e-12 * scale
        d1 = np.where(umbilic[..., None], Xx, d1)
        d1 = d1 / np.linalg.norm(d1, axis=-1, keepdims=True)
        nrm = np.stack([-fx, -fy, np.ones_like(fx)], axis=-1) / W[..., None]
        d2 = np.cross(nrm, d1)
        return PrincipalCurvatures(k1, k2, d1, d2)


def random_cubic_coefficients(
    delta: float, *, rng: int | np.random.Generator | None = None
) -> NDArray[np.float64]:
    """Draw the seven coefficients A…G independently from U[−δ, δ].

    Parameters
    ----------
    delta : float
        Half-width δ ≥ 0 of the coefficient range (Table 1 uses 0.25 and 0.75).
    rng : int or numpy.random.Generator, optional
        Seed or generator.

    Returns
    -------
    (7,) ndarray of float64
        A, B, C, D, E, F, G of f(x, y) = Ax² + Bxy + Cy² + Dx³ + Ex²y + Fxy² + Gy³.

    Notes
    -----
    ``docs/method.md`` §3.2, source Sec. 3.2.9.1 ("all uniformly distributed pseudo-random numbers in
    the interval [−δ, δ]").

    Examples
    --------
    >>> c = random_cubic_coefficients(0.25, rng=0)
    >>> c.shape, bool(np.all(np.abs(c) <= 0.25))
    ((7,), True)
    >>> np.array_equal(c, random_cubic_coefficients(0.25, rng=0))
    True
    """
    delta = check_in_range(delta, 0.0, None, name="delta")
    gen = check_rng(rng)
    return gen.uniform(-delta, delta, size=7)


def cubic_polynomial_surface(
    coeffs: ArrayLike, *, n: int = 41, extent: float = 1.0, diagonal: str = "same"
) -> PolynomialSurface:
    """Mesh the graph of a cubic polynomial on a regular ``n × n`` vertex grid.

    Parameters
    ----------
    coeffs : (7,) array_like of float
        A, B, C, D, E, F, G of f(x, y) = Ax² + Bxy + Cy² + Dx³ + Ex²y + Fxy² + Gy³.
    n : int, optional
        Vertices per side (n ≥ 2); the mesh has n² vertices and 2(n − 1)² faces.
    extent : float, optional
        The domain is [−extent, extent]²; spacing h = 2·extent/(n − 1) (0.05 for the defaults).
    diagonal : {'same', 'alternating'}, optional
        ``'same'`` splits every quad (i,j),(i+1,j),(i+1,j+1),(i,j+1) into (i,j),(i+1,j),(i+1,j+1) and
        (i,j),(i+1,j+1),(i,j+1). ``'alternating'`` uses the other diagonal (i+1,j)–(i,j+1) where i + j is odd
        (a checkerboard).

    Returns
    -------
    PolynomialSurface
        Vertex (i, j) has index ``j * n + i`` and position (−extent + h·i, −extent + h·j, f(x, y)); faces are
        counter-clockwise seen from +z.

    Notes
    -----
    ``docs/method.md`` §3.2: the source's "40 × 40 grid" with spacing 0.05 is read as 41 × 41
    vertices; the triangulation is not given by the source, the same-diagonal split is the spec's choice.

    Examples
    --------
    >>> s = cubic_polynomial_surface([0.1, 0, 0, 0, 0, 0, 0.2])
    >>> s.V.shape, s.F.shape, s.spacing
    ((1681, 3), (3200, 3), 0.05)
    >>> s.V[grid_index(1, 2)].round(6).tolist()  # x = -0.95, y = -0.9, z = 0.1 x² + 0.2 y³
    [-0.95, -0.9, -0.05555]
    """
    c = _check_coeffs(coeffs)
    n = check_int(n, name="n", minimum=2)
    extent = check_in_range(extent, 0.0, None, name="extent", lo_open=True)
    check_choice(diagonal, _DIAGONALS, name="diagonal")
    # (2i - (n-1)) * extent / (n-1): one correctly rounded division per coordinate, so every grid coordinate
    # is the double nearest to -extent + h*i (no accumulated drift, symmetric about 0, exact end points).
    t = (2.0 * np.arange(n) - (n - 1)) * extent / (n - 1)
    yy, xx = np.meshgrid(t, t, indexing="ij")  # row j = y, column i = x -> index j*n + i
    xy = np.stack([xx.ravel(), yy.ravel()], axis=1)
    z = _cubic_derivatives(c, xy[:, 0], xy[:, 1])[0]
    V = np.column_stack([xy, z])
    F = _grid_faces(n, diagonal)
    return PolynomialSurface(V=V, F=F, coeffs=c, xy=xy, n=n, extent=extent, diagonal=diagonal)


def random_cubic_surface(
    delta: float, *, rng: int | np.random.Generator | None = None, **grid: Any
) -> PolynomialSurface:
    """Random cubic height field: :func:`random_cubic_coefficients` then :func:`cubic_polynomial_surface`.

    Parameters
    ----------
    delta : float
        Coefficient range [−δ, δ].
    rng : int or numpy.random.Generator, optional
        Seed or generator.
    **grid
        ``n``, ``extent``, ``diagonal``, passed to :func:`cubic_polynomial_surface`.

    Returns
    -------
    PolynomialSurface

    Examples
    --------
    >>> s = random_cubic_surface(0.25, rng=1, n=11)
    >>> s.V.shape
    (121, 3)
    >>> bool(np.allclose(s.V[:, 2], s.height(s.V[:, 0], s.V[:, 1])))
    True
    """
    unknown = set(grid) - {"n", "extent", "diagonal"}
    if unknown:
        raise TypeError(f"grid: unexpected keyword(s) {sorted(unknown)}; allowed are n, extent, diagonal")
    return cubic_polynomial_surface(random_cubic_coefficients(delta, rng=rng), **grid)
