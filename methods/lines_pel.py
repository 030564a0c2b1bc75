"""Photic extremum lines (PELs): maxima of the illumination gradient magnitude along the gradient
(``docs/feature-lines.md`` §4.6, Xie et al. 2007).

The module also provides the light model shared with :mod:`meshlines.methods.lines_laplacian`:
:func:`illumination` evaluates the Lambertian term ``f = n·l`` of a directional light or of a headlight, and
its tangent gradient and Laplace–Beltrami per vertex.

Per view only cheap work is done: the linear operators (the per-vertex gradient as one sparse matrix, the
smoothing operator, the Laplacian of the normals) depend on the mesh alone and are cached in ``mesh._cache``
on first use, so a new light or camera costs a few sparse products and the zero-crossing extraction.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from meshlines._validation import check_choice, check_in_range, check_int, check_vec3
from meshlines.diffgeo import DiffGeo, rotate_between
from meshlines.lines import SCALES, LineSet, length_scale, near_boundary, zero_crossings
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "illumination",
    "Illumination",
    "pel_fields",
    "PELFields",
    "photic_extremum_lines",
    "PhoticExtremumLines",
]

_CACHE = "lines_pel."


# ------------------------------------------------------------------------------------------------------------
# input checks


def _vec3(x, name):
    return check_vec3(x, name=name)


def _unit3(x, name):
    a = _vec3(x, name)
    n = float(np.linalg.norm(a))
    if n == 0:
        raise ValueError(f"{name}: the direction must be non-zero")
    return a / n


def _check_mesh(mesh):
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return mesh


_GRADIENTS = ("fit", "voronoi")


class _Light(NamedTuple):
    direction: np.ndarray  # constant unit direction towards the light, or None
    eye: np.ndarray  # perspective headlight position, or None
    clamp: bool
    smoothing: int
    gradient: str


def _light_model(view, camera, light, clamp, smoothing, gradient):
    """Validate the light keywords: a constant light (directional, or an orthographic headlight) has a
    ``direction``, a perspective headlight an ``eye``."""
    c = None if camera is None else _vec3(camera, "camera")
    v = _unit3(view, "view") if camera is None else None
    if not isinstance(clamp, (bool, np.bool_)):
        raise TypeError(f"clamp: expected a bool, got {type(clamp).__name__}")
    passes = check_int(smoothing, name="smoothing", minimum=0)
    check_choice(gradient, _GRADIENTS, name="gradient")
    if light is not None:
        return _Light(_unit3(light, "light"), None, bool(clamp), passes, gradient)
    if c is not None:
        return _Light(None, c, bool(clamp), passes, gradient)
    return _Light(v, None, bool(clamp), passes, gradient)


def _light_json(view, camera, light, model):
    def tl(x):
        return None if x is None else [float(t) for t in np.asarray(x, dtype=np.float64).reshape(-1)]

    return {
        "view": tl(view),
        "camera": tl(camera),
        "light": tl(light),
        "clamp": model.clamp,
        "smoothing": model.smoothing,
        "gradient": model.gradient,
    }


def _check_scale(mesh, scale):
    if isinstance(scale, str):
        if scale != "max" and scale not in SCALES:
            raise ValueError(f"scale: unknown option {scale!r}; choose one of {sorted(SCALES + ('max',))}")
        return scale
    return length_scale(mesh, scale)  # a number: checked (finite, > 0) and returned as float


def _per_point_threshold(mesh, t, scale, magnitude):
    """The absolute gradient-magnitude threshold ``t · max|∇f|`` (``scale='max'``) or ``t / L``."""
    if t == 0:
        return 0.0
    if isinstance(scale, str) and scale == "max":
        return t * float(magnitude.max(initial=0.0))
    return t / length_scale(mesh, scale)


# ------------------------------------------------------------------------------------------------------------
# cached view-independent operators


def _cached(mesh, key, build):
    cache = mesh._cache
    k = _CACHE + key if isinstance(key, str) else (_CACHE,) + key
    if k not in cache:
        cache[k] = build()
    return cache[k]


def _interior_faces(mesh, rings):
    """(m,) bool: faces without a vertex within ``rings`` edge hops of the boundary (cached per ``rings``)."""

    def build():
        mask = ~near_boundary(mesh, rings)[mesh.F].any(axis=1)
        mask.flags.writeable = False
        return mask

    return _cached(mesh, ("interior_faces", rings), build)


def _gradient_operator(geo, kind):
    """(2n, n) sparse matrix ``G`` with ``G s = (x, y)`` stacked: the coordinates of the per-vertex gradient
    of a field ``s`` in the vertex frames ``(u_i, v_i)`` of :attr:`DiffGeo.frames` (see :func:`illumination`
    for the two kinds)."""
    build = _fit_gradient if kind == "fit" else _voronoi_gradient
    return _cached(geo.mesh, ("gradient_operator", kind, geo.normal_weights), lambda: build(geo))


def _voronoi_gradient(geo):
    """Spec §3.4: ``Σ_f ω_{f,i} R_{f→i} ∇_f s``, with ``R_{f→i}`` the smallest rotation taking the face normal
    to the vertex normal. ``u_i · R ∇_f s`` is computed as ``(R⁻¹ u_i) · ∇_f s``, so ``G s`` equals the frame
    coordinates of :meth:`DiffGeo.vertex_gradient`."""
    m = geo.mesh
    V, F = m.V, m.F
    n, nf = m.n_vertices, m.n_faces
    Nf = m.face_normals
    twoA = 2.0 * m.face_areas
    inv = np.divide(1.0, twoA, out=np.zeros_like(twoA), where=twoA > 0)
    # ∇_f s = Σ_c s_c P_c with P_c = N_f × e_c / (2 A_f), e_c the edge opposite corner c (ccw)
    P = np.empty((nf, 3, 3))
    for c in range(3):
        P[:, c] = np.cross(Nf, V[F[:, (c + 2) % 3]] - V[F[:, (c + 1) % 3]]) * inv[:, None]
    u, v = geo.frames
    Nv = geo.normals
    w = geo.corner_weights
    rows, cols, vx, vy = [], [], [], []
    for k in range(3):
        i = F[:, k]
        ur = rotate_between(u[i], Nv[i], Nf)
        vr = rotate_between(v[i], Nv[i], Nf)
        for c in range(3):
            rows.append(i)
            cols.append(F[:, c])
            vx.append(w[:, k] * np.einsum("ij,ij->i", ur, P[:, c]))
            vy.append(w[:, k] * np.einsum("ij,ij->i", vr, P[:, c]))
    r, c = np.concatenate(rows), np.concatenate(cols)
    X = sp.csr_matrix((np.concatenate(vx), (r, c)), shape=(n, n))
    Y = sp.csr_matrix((np.concatenate(vy), (r, c)), shape=(n, n))
    return sp.vstack([X, Y], format="csr")


def _fit_gradient(geo):
    """Per-vertex least-squares fit of ``s_j − s_i ≈ a x + b y + c x²/2 + d x y + e y²/2`` over the 1-ring,
    ``(x, y)`` the neighbours' offsets projected onto the tangent frame; the gradient is ``(a, b)``.

    Coordinates are scaled by the RMS neighbour distance for conditioning. Vertices with fewer than five
    neighbours or an ill-conditioned (``λ_min < 1e-6 λ_max``) system fall back to the linear fit ``(a, b)``
    alone; vertices without a usable stencil get a zero row.
    """
    m = geo.mesh
    V = m.V
    n = m.n_vertices
    E = m.edges
    a = np.concatenate([E[:, 0], E[:, 1]])  # directed edges a -> b
    b = np.concatenate([E[:, 1], E[:, 0]])
    u, v = geo.frames
    d = V[b] - V[a]
    x = np.einsum("ij,ij->i", d, u[a])
    y = np.einsum("ij,ij->i", d, v[a])
    val = np.bincount(a, minlength=n)
    rms = np.sqrt(np.bincount(a, weights=x * x + y * y, minlength=n) / np.maximum(val, 1))
    h = np.where(rms > 0, rms, 1.0)
    xs, ys = x / h[a], y / h[a]
    R = np.stack([xs, ys, 0.5 * xs * xs, xs * ys, 0.5 * ys * ys], axis=1)  # (2E, 5)
    M = np.empty((n, 5, 5))
    for p in range(5):
        for q in range(p, 5):
            M[:, p, q] = M[:, q, p] = np.bincount(a, weights=R[:, p] * R[:, q], minlength=n)
    X = np.zeros((n, 5, 2))  # the first two columns of M⁻¹ (M is symmetric)
    ev = np.linalg.eigvalsh(M)
    quad = (val >= 5) & (ev[:, 0] > 1e-6 * ev[:, -1])
    if np.any(quad):
        X[quad] = np.linalg.solve(M[quad], np.broadcast_to(np.eye(5)[:, :2], (int(quad.sum()), 5, 2)))
    m00, m01, m11 = M[:, 0, 0], M[:, 0, 1], M[:, 1, 1]
    det = m00 * m11 - m01 * m01
    lin = ~quad & (val >= 2) & (det > 1e-12 * (m00 + m11) ** 2)
    sdet = np.where(lin, det, 1.0)
    X[lin, 0, 0], X[lin, 1, 1] = (m11 / sdet)[lin], (m00 / sdet)[lin]
    X[lin, 0, 1] = X[lin, 1, 0] = (-m01 / sdet)[lin]
    W = np.einsum("epc,ep->ec", X[a], R) / h[a, None]  # (2E, 2): weight of s_b − s_a
    rows = np.concatenate([a, a, n + a, n + a])
    cols = np.concatenate([b, a, b, a])
    vals = np.concatenate([W[:, 0], -W[:, 0], W[:, 1], -W[:, 1]])
    return sp.csr_matrix((vals, (rows, cols)), shape=(2 * n, n))


def _smoothing_operator(geo):
    """One pass of the 1-ring illumination smoothing: ``(S, mx, my)``.

    ``S`` is the (n, n) sparse row-stochastic matrix averaging ``j ∈ {i} ∪ N(i)`` with weights
    ``A_j exp(−|p_i − p_j|² / (2σ²)) max(n_i·n_j, 0)``, ``σ`` half the median edge length (trimesh2's
    ``diffuse_*`` weights and initial ``σ``, docs/feature-lines.md §5). ``(mx, my)`` (n,) are the tangent-frame
    coordinates of
    the weighted mean offset ``Σ_j S_ij (p_j − p_i)``: an irregular stencil is not centred, and ``S`` alone
    would shift a field by ``m·∇f`` (see :func:`_smooth`).
    """
    m = geo.mesh

    def build():
        n = m.n_vertices
        E = m.edges
        L = m.edge_lengths
        sigma = 0.5 * float(np.median(L))
        N = geo.normals
        A = geo.vertex_areas
        kern = np.exp(-(L * L) / (2.0 * sigma * sigma)) * np.maximum(
            np.einsum("ij,ij->i", N[E[:, 0]], N[E[:, 1]]), 0.0
        )
        a, b = E[:, 0], E[:, 1]
        diag = np.where(A > 0, A, 1.0)  # unreferenced vertices (no area) keep their value
        rows = np.concatenate([a, b, np.arange(n)])
        cols = np.concatenate([b, a, np.arange(n)])
        W = sp.csr_matrix((np.concatenate([kern * A[b], kern * A[a], diag]), (rows, cols)), shape=(n, n))
        tot = np.asarray(W.sum(axis=1)).ravel()
        S = (sp.diags(1.0 / tot) @ W).tocsr()
        off = S @ m.V - m.V  # Σ_j S_ij p_j − p_i
        u, v = geo.frames
        return S, np.einsum("ij,ij->i", off, u), np.einsum("ij,ij->i", off, v)

    return _cached(m, ("smoothing_operator", geo.normal_weights), build)


def _smooth(geo, values, passes, kind):
    """``passes`` smoothing passes ``f ← S f − m·∇f``: the Gaussian average with its first moment removed,
    so that linear fields are reproduced (the plain average moves a field by ``m·∇f``, an ``O(h)`` error that
    changes from vertex to vertex where the mesh is irregular and that the PEL chain differentiates twice)."""
    if passes == 0:
        return values
    S, mx, my = _smoothing_operator(geo)
    G = _gradient_operator(geo, kind)
    n = geo.mesh.n_vertices
    if values.ndim == 2:
        mx, my = mx[:, None], my[:, None]
    for _ in range(passes):
        g = G @ values
        values = S @ values - mx * g[:n] - my * g[n:]
    return values


def _smoothed_normals(geo, passes, kind):
    """Cached ``(Ñ, ΔÑ)`` for the smoothed normals ``Ñ`` (not renormalised). The smoothing is linear, so with a
    constant light ``f = Ñ l`` and ``Δf = (ΔÑ) l`` (Zhang et al.'s precomputed ``Δn``)."""

    def build():
        Nt = np.ascontiguousarray(_smooth(geo, np.array(geo.normals), passes, kind))
        return Nt, geo.laplace_beltrami(Nt)

    key = ("smoothed_normals", geo.normal_weights, passes, kind if passes else None)
    return _cached(geo.mesh, key, build)


def _normal_gradients(geo, passes, kind):
    """Cached (2n, 3) ``G Ñ``: with a constant light ``∇f = (G Ñ) l``."""

    def build():
        return _gradient_operator(geo, kind) @ _smoothed_normals(geo, passes, kind)[0]

    return _cached(geo.mesh, ("normal_gradients", geo.normal_weights, passes, kind), build)


def _illumination_frame(mesh, geo, light, *, laplacian):
    """``f``, its gradient in vertex-frame coordinates ``(gx, gy)`` and (if asked) ``Δf``."""
    n = mesh.n_vertices
    l, c = light.direction, light.eye
    if l is not None and not light.clamp:
        Nt, LN = _smoothed_normals(geo, light.smoothing, light.gradient)
        g = _normal_gradients(geo, light.smoothing, light.gradient) @ l
        return Nt @ l, g[:n], g[n:], (LN @ l if laplacian else None)
    N = geo.normals
    if l is not None:
        f = N @ l
    else:
        d = c - mesh.V
        r = np.linalg.norm(d, axis=1)
        f = np.einsum("ij,ij->i", N, d) / np.where(r > 0, r, 1.0)
    if light.clamp:
        f = np.maximum(f, 0.0)
    f = _smooth(geo, f, light.smoothing, light.gradient)
    g = _gradient_operator(geo, light.gradient) @ f
    return f, g[:n], g[n:], (geo.laplace_beltrami(f) if laplacian else None)


def _to_world(geo, x, y):
    u, v = geo.frames
    return x[:, None] * u + y[:, None] * v


def _pel_frame(mesh, geo, light):
    """``g = |∇f|``, ``D_ŵ g`` and ``D_ŵ D_ŵ g`` (plus ``f``, ``∇f`` and ``ŵ`` in frame coordinates)."""
    f, gx, gy, _ = _illumination_frame(mesh, geo, light, laplacian=False)
    n = mesh.n_vertices
    G = _gradient_operator(geo, light.gradient)
    g = np.hypot(gx, gy)
    ok = g > 0
    safe = np.where(ok, g, 1.0)
    wx = np.where(ok, gx / safe, 0.0)
    wy = np.where(ok, gy / safe, 0.0)
    dg = G @ g
    h = dg[:n] * wx + dg[n:] * wy  # D_ŵ g
    dh = G @ h
    k = dh[:n] * wx + dh[n:] * wy  # D_ŵ D_ŵ g
    return f, gx, gy, g, wx, wy, h, k


# ------------------------------------------------------------------------------------------------------------
# public API


class Illumination(NamedTuple):
    """Per-vertex illumination of :func:`illumination`: ``value`` (n,) ``f``; ``gradient`` (n, 3) the tangent
    gradient ``∇f``; ``laplacian`` (n,) the Laplace–Beltrami ``Δf``."""

    value: np.ndarray
    gradient: np.ndarray
    laplacian: np.ndarray


def illumination(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    light: ArrayLike | None = None,
    clamp: bool = False,
    smoothing: int = 0,
    gradient: str = "fit",
) -> Illumination:
    """The Lambertian illumination ``f = n·l`` per vertex with its tangent gradient and Laplacian.

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with n vertices and outward (consistently oriented) faces; ``n_i`` are the
        :class:`~meshlines.diffgeo.DiffGeo` vertex normals.
    view : (3,) array_like of float, optional
        Orthographic camera: the direction towards the viewer (default ``(0, 0, 1)``, normalised here), used
        when ``camera`` is None. Only the headlight depends on the camera.
    camera : (3,) array_like of float, optional
        Perspective camera position (eye).
    light : (3,) array_like of float, optional
        Direction towards a directional light (normalised here). None (default): a headlight, ``l = v``: the
        view direction for an orthographic camera, the unit vector ``v_i`` from vertex ``i`` to the eye for a
        perspective camera (a point light at the eye).
    clamp : bool, optional
        Use ``max(0, n·l)`` instead of ``n·l`` (default False, see Notes).
    smoothing : int, optional
        Passes of 1-ring smoothing of ``f`` before differentiation (default 0, see Notes).
    gradient : {'fit', 'voronoi'}, optional
        Per-vertex gradient estimator (default ``"fit"``, see Notes).

    Returns
    -------
    Illumination
        ``value`` (n,), ``gradient`` (n, 3) tangent to the vertex normals, ``laplacian`` (n,).

    Notes
    -----
    ``docs/feature-lines.md`` §2 (per-frame data), §3.4 (gradient), §3.5 (Laplace–Beltrami), §4.1 (local
    smoothing of a scalar field), §4.6 and §4.8 (the illumination of PELs and Laplacian lines).

    * **Light model.** Lambertian ``f = n·l``, *unclamped* by default: it is smooth on a smooth surface,
      ``Δ(n·l) = (Δn)·l`` holds (Zhang et al.'s precomputation), and on a closed surface lit by a headlight
      the unlit part is the back side anyway. Clamping puts a kink on the terminator ``n·l = 0``, where the
      derivatives are one-sided; with ``clamp=True`` the unlit part is flat (``f = ∇f = 0``) and carries no
      lines.
    * **Gradient.** ``"voronoi"`` is docs/feature-lines.md §3.4: ``∇f(i) = Σ_f ω_{f,i} R_{f→i} ∇_f f``, the constant
      gradients of the linear interpolant in the faces rotated into the vertex tangent plane and averaged with
      the mixed Voronoi weights (as :meth:`~meshlines.diffgeo.DiffGeo.vertex_gradient`). It is first-order
      accurate where the mesh is irregular, so the second gradient of the PEL chain does not converge there
      (on subdivided icospheres ``D_ŵ|∇f|`` keeps an error of 0.04 at the seams at every level). ``"fit"``
      is a least-squares fit of a quadratic ``f_j − f_i ≈ a x + b y + c x²/2 + d x y + e y²/2`` to the
      1-ring, with ``(x, y)`` the neighbours' offsets in the tangent frame; its gradient ``(a, b)`` is exact
      for quadratics, hence second-order accurate for exact data on any mesh (vertices with fewer than five
      neighbours use the linear fit). With the estimated normals, halving the edge length of a jittered
      icosphere divides the error of ``∇(n·l)`` by 2.2–3 (by 2 for ``"voronoi"``). Both are linear in ``f``
      and assembled once into a sparse matrix.
    * **Laplacian.** The cotangent Laplace–Beltrami ``(Δf)_i = (1/(2A_i)) Σ_j (cot α_ij + cot β_ij)
      (f_j − f_i)`` (:meth:`~meshlines.diffgeo.DiffGeo.laplace_beltrami`). For a constant light it is
      evaluated as ``(Δn)_i·l`` with ``Δn`` precomputed.
    * **Smoothing.** Each pass replaces ``f_i`` by ``Σ_j w_ij f_j − m_i·∇f_i`` over ``i`` and its
      neighbours, with weights ``w_ij ∝ A_j exp(−|p_i − p_j|²/(2σ²)) max(n_i·n_j, 0)`` summing to 1 and ``σ``
      half the median edge length (the Gaussian, normal-compatibility and area weights of trimesh2's
      diffusion tools, docs/feature-lines.md §5, restricted to the 1-ring). ``m_i = Σ_j w_ij (p_j − p_i)`` is the
      weighted
      mean offset: where the mesh is irregular the stencil is not centred, and the plain average would move
      the field by ``m_i·∇f``, an ``O(h)`` error that changes from vertex to vertex and that the PEL chain
      differentiates twice (on an icosphere it creates spurious lines); with the correction linear fields
      are reproduced. ``k`` passes blur by roughly ``0.5 √k`` median edge lengths. The smoothing is linear,
      so for a constant light the smoothed normals are precomputed.

    All view-independent operators are cached on the mesh; per call only products with them remain.

    References
    ----------
    .. [1] X. Xie, Y. He, F. Tian, H.-S. Seah, X. Gu, H. Qin, "An effective illustrative visualization
       framework based on photic extremum lines (PELs)", IEEE TVCG 13(6), 2007, doi:10.1109/TVCG.2007.70538.
    .. [2] L. Zhang, Y. He, J. Xia, X. Xie, W. Chen, "Real-time shape illustration using Laplacian lines",
       IEEE TVCG 17(7), 2011, doi:10.1109/TVCG.2010.118.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> il = illumination(Mesh(s.V, s.F), light=(0, 0, 1))  # f = z on the unit sphere
    >>> bool(np.abs(il.value - s.V[:, 2]).max() < 1e-3)
    True
    >>> exact = np.array([0, 0, 1.0]) - s.V[:, 2:] * s.V  # ∇z = e_z − (e_z·n) n
    >>> bool(np.abs(il.gradient - exact).max() < 1e-3)
    True
    >>> bool(np.abs(il.laplacian + 2 * s.V[:, 2]).max() < 0.05)  # Δz = −2z
    True
    """
    _check_mesh(mesh)
    model = _light_model(view, camera, light, clamp, smoothing, gradient)
    geo = DiffGeo.of(mesh)
    f, gx, gy, lap = _illumination_frame(mesh, geo, model, laplacian=True)
    return Illumination(f, _to_world(geo, gx, gy), lap)


class PELFields(NamedTuple):
    """Per-vertex fields of :func:`pel_fields`.

    ``illumination`` (n,) ``f``; ``gradient`` (n, 3) ``∇f``; ``magnitude`` (n,) ``g = |∇f|``; ``direction``
    (n, 3) ``ŵ = ∇f/|∇f|`` (zero where ``g = 0``); ``derivative`` (n,) ``D_ŵ g``, whose zero set the PELs
    are; ``second_derivative`` (n,) ``D_ŵ D_ŵ g`` (negative on PELs).
    """

    illumination: np.ndarray
    gradient: np.ndarray
    magnitude: np.ndarray
    direction: np.ndarray
    derivative: np.ndarray
    second_derivative: np.ndarray


def pel_fields(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    light: ArrayLike | None = None,
    clamp: bool = False,
    smoothing: int = 0,
    gradient: str = "fit",
) -> PELFields:
    """The per-vertex fields photic extremum lines are extracted from (docs/feature-lines.md §4.6, pipeline steps 1–4).

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with n vertices.
    view, camera, light, clamp, smoothing, gradient
        The light model and the gradient estimator, as in :func:`illumination`.

    Returns
    -------
    PELFields
        Arrays of shape (n,) or (n, 3).

    Notes
    -----
    Three chained per-vertex gradients (docs/feature-lines.md §3.4, §4.6): ``∇f``; then ``g = |∇f|`` and ``ŵ = ∇f/g``
    (a true
    vector field, no sign ambiguity); ``D_ŵ g = ⟨∇g, ŵ⟩``; ``D_ŵ D_ŵ g = ⟨∇(D_ŵ g), ŵ⟩``. Each gradient is
    one product with the cached sparse gradient matrix; vectors are kept in the vertex frames in between.

    References
    ----------
    .. [1] X. Xie, Y. He, F. Tian, H.-S. Seah, X. Gu, H. Qin, "An effective illustrative visualization
       framework based on photic extremum lines (PELs)", IEEE TVCG 13(6), 2007, doi:10.1109/TVCG.2007.70538.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> fld = pel_fields(Mesh(s.V, s.F), light=(0, 0, 1))  # f = z = cos θ: g = sin θ, D_ŵ g = −cos θ
    >>> z = s.V[:, 2]
    >>> bool(np.abs(fld.magnitude - np.sqrt(1 - z**2)).max() < 1e-3)
    True
    >>> bool(np.abs(fld.derivative + z)[np.abs(z) < 0.9].max() < 0.01)  # ŵ is undefined at the poles
    True
    """
    _check_mesh(mesh)
    model = _light_model(view, camera, light, clamp, smoothing, gradient)
    geo = DiffGeo.of(mesh)
    f, gx, gy, g, wx, wy, h, k = _pel_frame(mesh, geo, model)
    return PELFields(f, _to_world(geo, gx, gy), g, _to_world(geo, wx, wy), h, k)


def _clip_strength(mesh, ls, tau):
    """Keep the parts of the segments where the (linearly interpolated) strength is at least ``tau``."""
    if not len(ls):
        return ls
    s0, s1 = ls.strength[:, 0], ls.strength[:, 1]
    hi0, hi1 = s0 >= tau, s1 >= tau
    B = np.array(ls.bary)
    S = np.array(ls.strength)
    part = hi0 != hi1
    u = np.where(part, (tau - s0) / np.where(part, s1 - s0, 1.0), 0.0)
    cut = np.clip(B[:, 0] + u[:, None] * (B[:, 1] - B[:, 0]), 0.0, None)
    cut /= cut.sum(axis=1, keepdims=True)
    a, b = hi0 & ~hi1, hi1 & ~hi0
    B[a, 1], S[a, 1] = cut[a], tau
    B[b, 0], S[b, 0] = cut[b], tau
    keep = (hi0 | hi1) & ~np.all(B[:, 0] == B[:, 1], axis=1)
    return LineSet.from_mesh(
        mesh, ls.faces[keep], B[keep], strength=S[keep], type_names=ls.type_names, meta=ls.meta
    )


def photic_extremum_lines(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    light: ArrayLike | None = None,
    clamp: bool = False,
    smoothing: int = 3,
    gradient: str = "fit",
    threshold: float = 0.5,
    min_strength: float = 0.0,
    scale: str | float = "max",
    boundary_rings: int = 2,
) -> LineSet:
    """Photic extremum lines of ``mesh``: ``D_ŵ |∇f| = 0`` and ``D_ŵ D_ŵ |∇f| < 0`` for ``f = n·l`` (§4.6).

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: the direction towards the viewer (default ``(0, 0, 1)``); used when ``camera``
        is None. With an explicit ``light`` the lines do not depend on the camera.
    camera : (3,) array_like of float, optional
        Perspective camera position.
    light : (3,) array_like of float, optional
        Direction towards a directional light; None (default) is a headlight (see :func:`illumination`).
    clamp : bool, optional
        Illumination ``max(0, n·l)`` instead of ``n·l`` (default False).
    smoothing : int, optional
        Passes of 1-ring smoothing of the illumination before differentiation (see :func:`illumination`;
        ``k`` passes blur by about ``0.5 √k`` median edge lengths). Default 3. Reason: PELs use third
        derivatives of the normals, so on scanned meshes the raw illumination draws the scanner noise (944
        polylines on a 52k-face scan without smoothing, 354 with 3 passes; Xie et al. smooth too); 3 passes
        remove triangle-scale noise and move the lines of smooth analytic surfaces by far less than an
        edge. 0 differentiates the raw illumination.
    gradient : {'fit', 'voronoi'}, optional
        Per-vertex gradient estimator (default ``"fit"``; see :func:`illumination`).
    threshold : float, optional
        Xie et al.'s line filter: a polyline is kept iff ``∫ |∇f| ds ≥ threshold`` (default 0.5). The
        integrand has units of 1/length, so the integral is scale-invariant; the terminator of a sphere has
        ``∫ |∇f| ds = 2π``. 0 keeps every line.
    min_strength : float, optional
        Per-point threshold (as in lyrahgames' implementation): only the parts of the lines where the
        interpolated ``|∇f|`` is at least ``min_strength`` in the unit ``scale`` are kept (default 0: off).
    scale : {'max', 'bbox', 'edge', 'feature_size'} or float, optional
        Unit of ``min_strength``: ``"max"`` (default) the largest ``|∇f|`` over the vertices; otherwise
        ``1/L`` with the length ``L`` of :func:`meshlines.lines.length_scale`.
    boundary_rings : int, optional
        Skip faces with a vertex within this many edge hops of the mesh boundary (default 2), where one-sided
        gradients make the third-order fields unreliable; −1 keeps all faces.

    Returns
    -------
    LineSet
        Label ``"pel"``; strength ``|∇f|`` interpolated to the end points.

    Notes
    -----
    With ``g = |∇f|`` and ``ŵ = ∇f/g`` the PELs are the maxima of ``g`` along ``ŵ``: ``D_ŵ g = 0`` and
    ``D_ŵ D_ŵ g < 0``, a Canny edge of the shading on the surface (docs/feature-lines.md §4.6). The per-vertex fields
    come
    from :func:`pel_fields`. The zero set of ``D_ŵ g`` is extracted by linear interpolation on the edges
    (:func:`~meshlines.lines.zero_crossings`, docs/feature-lines.md §3.6), the parts where the interpolated ``D_ŵ D_ŵ
    g`` is
    not negative are cut away (a gate), and then the per-point and line-integral filters are applied.

    PELs are invariant under ``f → −f`` (``ŵ`` and ``D_ŵ g`` flip together), so an orthographic headlight
    draws the same lines on the front and the back of a closed surface; visibility is left to the
    renderer's depth test (docs/feature-lines.md §2). On a sphere the PELs of a directional light are its terminator,
    and
    those of an orthographic headlight the contour.

    References
    ----------
    .. [1] X. Xie, Y. He, F. Tian, H.-S. Seah, X. Gu, H. Qin, "An effective illustrative visualization
       framework based on photic extremum lines (PELs)", IEEE TVCG 13(6), 2007, doi:10.1109/TVCG.2007.70538.
    .. [2] K. Lawonn, B. Preim, "Feature lines for illustrating medical surface models: mathematical
       background and survey", in Visualization in Medicine and Life Sciences III, Springer 2016,
       doi:10.1007/978-3-319-24523-2_5.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> from meshlines import Mesh
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> ls = photic_extremum_lines(Mesh(s.V, s.F), light=(0, 0, 1))  # the terminator z = 0
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 2]).max() < 0.01)
    (1, True)
    >>> round(ls.polylines()[0].integral, 1)  # ∫ |∇f| ds = 2π
    6.3
    """
    _check_mesh(mesh)
    model = _light_model(view, camera, light, clamp, smoothing, gradient)
    thr = check_in_range(threshold, 0.0, None, name="threshold")
    mins = check_in_range(min_strength, 0.0, None, name="min_strength")
    scale = _check_scale(mesh, scale)
    rings = check_int(boundary_rings, name="boundary_rings", minimum=-1)
    geo = DiffGeo.of(mesh)
    _, _, _, g, _, _, h, k = _pel_frame(mesh, geo, model)
    tau = _per_point_threshold(mesh, mins, scale, g)
    params = {
        **_light_json(view, camera, light, model),
        "threshold": thr,
        "min_strength": mins,
        "scale": scale,
        "boundary_rings": rings,
    }
    meta = {"method": "photic_extremum_lines", "params": params}
    faces = _interior_faces(mesh, rings)
    ls = zero_crossings(mesh, h, faces=faces, strength=g, gate=-k, label="pel", meta=meta)
    if tau > 0:
        ls = _clip_strength(mesh, ls, tau)
    if thr > 0 and len(ls):
        ls = ls.filter_integral(thr)
    return ls if len(ls) else LineSet.empty(mesh, ("pel",), meta=meta)


class PhoticExtremumLines(_Entry):
    """Registry entry ``photic_extremum_lines`` (:func:`photic_extremum_lines`)."""

    name = "photic_extremum_lines"
    role = "lines"
    description = (
        "Photic extremum lines: maxima of |grad(n·l)| along grad(n·l), line-integral filter (Xie 2007)"
    )
    parameters = {"threshold": [0.0, 0.5, 2.0]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "light": None,
        "clamp": False,
        "smoothing": 3,
        "gradient": "fit",
        "threshold": 0.5,
        "min_strength": 0.0,
        "scale": "max",
        "boundary_rings": 2,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return photic_extremum_lines(mesh, **self.check_params(params))
