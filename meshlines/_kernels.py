"""Compiled (numba) loops of the curvature kernel of :mod:`meshlines.diffgeo`.

Each function here is one pass over the faces (or vertices) that does, per face and in registers, what the
vectorised numpy reference in :mod:`meshlines.diffgeo` does with (m, 3, ...) temporaries. The formulas,
thresholds and the order of the floating-point operations are those of the reference, so that the two give
the same numbers (bit for bit on the development machine; ``tests/lines/test_diffgeo.py`` cross-checks them):

* inner products of 3-vectors are summed as numpy's ``einsum`` does, ``(p0 + p2) + p1`` (:func:`_dot3`),
  reductions ``.sum(axis=1)`` and norms as ``(p0 + p1) + p2``;
* per-vertex sums are accumulated face by face, the corners of a face in the order ``k = 0, 1, 2`` (corner
  ``3 f + k``), as ``np.bincount(F.ravel(), weights=X.ravel())`` does for per-corner values ``X`` (m, 3):
  one scatter-add per corner straight into the (n, d) result;
* cotangents are ``(u·w) / (2 A_f)`` of the two edge vectors at the corner (no trigonometric call), and a
  face is obtuse where one of its corner dot products is negative;
* no ``fastmath``: no reassociation and no fused multiply-adds.

The exception is :func:`demarcating_direction`, which solves its cubics in closed form where the reference
takes companion-matrix eigenvalues (LAPACK): the two agree to rounding, not bit for bit.

The functions are compiled on first use and cached on disk (``cache=True``), so only the first process after
an edit pays the compilation. This module imports numba; :mod:`meshlines.diffgeo` imports it lazily.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "face_geometry",
    "vertex_normals",
    "tangent_frames",
    "corner_angles",
    "voronoi_areas",
    "curvature_tensor",
    "principal_frame",
    "corrected_normals",
    "derivative_tensor",
    "face_edge_perp",
    "demarcating_direction",
    "face_orientation_signs",
]

_EPS = 1e-300
_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}


@njit(**_JIT)
def face_geometry(V, F):
    """Per face: the cross product (p1 - p0) × (p2 - p0), the area, the unit normal (zero for a zero cross
    product), and per corner |u × w| and u·w of its two edge vectors, as ``Mesh._face_cross``,
    ``face_areas``, ``face_normals`` and ``corner_angles`` compute them with numpy (``np.cross``'s products,
    norms summed ``(p0 + p1) + p2``, the corner dot products ``(x + z) + y``). The corner angle is
    ``np.arctan2`` of the last two, taken by the caller: numpy's vectorised arctan2 and libm's atan2 can
    differ in the last bit."""
    m = F.shape[0]
    C = np.empty((m, 3))
    area = np.empty(m)
    N = np.empty((m, 3))
    ang = np.empty((m, 3))  # |u × w| per corner; the caller takes np.arctan2(ang, dot)
    dot = np.empty((m, 3))
    for f in range(m):
        i0, i1, i2 = F[f, 0], F[f, 1], F[f, 2]
        a0, a1, a2 = V[i1, 0] - V[i0, 0], V[i1, 1] - V[i0, 1], V[i1, 2] - V[i0, 2]
        b0, b1, b2 = V[i2, 0] - V[i0, 0], V[i2, 1] - V[i0, 1], V[i2, 2] - V[i0, 2]
        c0 = a1 * b2 - a2 * b1
        c1 = a2 * b0 - a0 * b2
        c2 = a0 * b1 - a1 * b0
        C[f, 0], C[f, 1], C[f, 2] = c0, c1, c2
        nrm = math.sqrt((c0 * c0 + c1 * c1) + c2 * c2)
        area[f] = 0.5 * nrm
        if nrm > 0:
            N[f, 0], N[f, 1], N[f, 2] = c0 / nrm, c1 / nrm, c2 / nrm
        else:
            N[f, 0], N[f, 1], N[f, 2] = 0.0, 0.0, 0.0
        for k in range(3):
            p, q, r = F[f, k], F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            ux, uy, uz = V[q, 0] - V[p, 0], V[q, 1] - V[p, 1], V[q, 2] - V[p, 2]
            wx, wy, wz = V[r, 0] - V[p, 0], V[r, 1] - V[p, 1], V[r, 2] - V[p, 2]
            cx, cy, cz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx
            ang[f, k] = math.sqrt(cx * cx + cy * cy + cz * cz)
            dot[f, k] = (ux * wx + uz * wz) + uy * wy
    return C, area, N, ang, dot


@njit(**_JIT)
def _solve3(d0, d1, d2, o0, o1, r0, r1, r2):
    """Tridiagonal 3×3 solve by elimination without pivoting (as ``diffgeo._solve_batched``)."""
    scale = max(abs(d0), abs(d1), abs(d2)) + _EPS
    tol = 1e-12 * scale
    if not abs(d0) > tol:
        return 0.0, 0.0, 0.0
    f = o0 / d0
    p1 = d1 - f * o0
    r1 = r1 - f * r0
    if not abs(p1) > tol:
        return 0.0, 0.0, 0.0
    f = o1 / p1
    p2 = d2 - f * o1
    r2 = r2 - f * r1
    if not abs(p2) > tol:
        return 0.0, 0.0, 0.0
    x2 = r2 / p2
    x1 = (r1 - o1 * x2) / p1
    x0 = (r0 - o0 * x1) / d0
    return x0, x1, x2


@njit(**_JIT)
def _solve4(d0, d1, d2, d3, o0, o1, o2, r0, r1, r2, r3):
    """Tridiagonal 4×4 solve by elimination without pivoting (as ``diffgeo._solve_batched``)."""
    scale = max(max(abs(d0), abs(d1)), max(abs(d2), abs(d3))) + _EPS
    tol = 1e-12 * scale
    if not abs(d0) > tol:
        return 0.0, 0.0, 0.0, 0.0
    f = o0 / d0
    p1 = d1 - f * o0
    r1 = r1 - f * r0
    if not abs(p1) > tol:
        return 0.0, 0.0, 0.0, 0.0
    f = o1 / p1
    p2 = d2 - f * o1
    r2 = r2 - f * r1
    if not abs(p2) > tol:
        return 0.0, 0.0, 0.0, 0.0
    f = o2 / p2
    p3 = d3 - f * o2
    r3 = r3 - f * r2
    if not abs(p3) > tol:
        return 0.0, 0.0, 0.0, 0.0
    x3 = r3 / p3
    x2 = (r2 - o2 * x3) / p2
    x1 = (r1 - o1 * x2) / p1
    x0 = (r0 - o0 * x1) / d0
    return x0, x1, x2, x3


@njit(**_JIT)
def _dot3(a0, a1, a2, b0, b1, b2):
    """``a·b`` associated as numpy's ``einsum('...i,...i->...')`` sums three products: ``(p0 + p2) + p1``."""
    return (a0 * b0 + a2 * b2) + a1 * b1


@njit(**_JIT)
def _normalize_rows(X):
    for i in range(X.shape[0]):
        nrm = math.sqrt(X[i, 0] * X[i, 0] + X[i, 1] * X[i, 1] + X[i, 2] * X[i, 2])
        if nrm > _EPS:
            X[i, 0] /= nrm
            X[i, 1] /= nrm
            X[i, 2] /= nrm
        else:
            X[i, 0] = 0.0
            X[i, 1] = 0.0
            X[i, 2] = 0.0


@njit(**_JIT)
def _edges(V, F, f):
    """The edge vectors ``e_k = p_{k+2} − p_{k+1}`` of face ``f`` (opposite corner ``k``), as tuples."""
    i0, i1, i2 = F[f, 0], F[f, 1], F[f, 2]
    e0 = (V[i2, 0] - V[i1, 0], V[i2, 1] - V[i1, 1], V[i2, 2] - V[i1, 2])
    e1 = (V[i0, 0] - V[i2, 0], V[i0, 1] - V[i2, 1], V[i0, 2] - V[i2, 2])
    e2 = (V[i1, 0] - V[i0, 0], V[i1, 1] - V[i0, 1], V[i1, 2] - V[i0, 2])
    return e0, e1, e2


@njit(**_JIT)
def _sq(e):
    return _dot3(e[0], e[1], e[2], e[0], e[1], e[2])


@njit(**_JIT)
def _add3(out, i, x, y, z):
    out[i, 0] += x
    out[i, 1] += y
    out[i, 2] += z


@njit(**_JIT)
def vertex_normals(V, F, Nf, area, n, area_weights):
    """Unit vertex normals from the face area vectors ``Nf · 2A``, weighted by ``1/(|e1|² |e2|²)`` per corner
    (Max 1999; the two edges at the corner, ``|p_{k+1} − p_k|² |p_{k+2} − p_k|²``) or, with ``area_weights``,
    not at all (area weighting); zero rows where the sum vanishes."""
    N = np.zeros((n, 3))
    for f in range(F.shape[0]):
        a2 = 2.0 * area[f]
        cx, cy, cz = Nf[f, 0] * a2, Nf[f, 1] * a2, Nf[f, 2] * a2
        i0, i1, i2 = F[f, 0], F[f, 1], F[f, 2]
        if area_weights:
            _add3(N, i0, cx, cy, cz)
            _add3(N, i1, cx, cy, cz)
            _add3(N, i2, cx, cy, cz)
            continue
        e0, e1, e2 = _edges(V, F, f)
        l0, l1, l2 = _sq(e0), _sq(e1), _sq(e2)
        # corner k: |p_{k+1} − p_k|² |p_{k+2} − p_k|² = |e_{k+2}|² |e_{k+1}|²
        den = l2 * l1
        w = 1.0 / den if den > _EPS else 0.0
        _add3(N, i0, cx * w, cy * w, cz * w)
        den = l0 * l2
        w = 1.0 / den if den > _EPS else 0.0
        _add3(N, i1, cx * w, cy * w, cz * w)
        den = l1 * l0
        w = 1.0 / den if den > _EPS else 0.0
        _add3(N, i2, cx * w, cy * w, cz * w)
    _normalize_rows(N)
    return N


@njit(**_JIT)
def tangent_frames(N):
    """``u = normalise(n × a)`` with ``a`` the coordinate axis least aligned with ``n`` (first on ties),
    ``v = n × u``."""
    n = N.shape[0]
    U = np.empty((n, 3))
    W = np.empty((n, 3))
    for i in range(n):
        nx, ny, nz = N[i, 0], N[i, 1], N[i, 2]
        ax, ay, az = abs(nx), abs(ny), abs(nz)
        if ax <= ay and ax <= az:  # n × e_x
            ux, uy, uz = 0.0, nz, -ny
        elif ay <= az:  # n × e_y
            ux, uy, uz = -nz, 0.0, nx
        else:  # n × e_z
            ux, uy, uz = ny, -nx, 0.0
        nrm = math.sqrt(ux * ux + uy * uy + uz * uz)
        if nrm > _EPS:
            ux, uy, uz = ux / nrm, uy / nrm, uz / nrm
        else:
            ux, uy, uz = 0.0, 0.0, 0.0
        U[i, 0], U[i, 1], U[i, 2] = ux, uy, uz
        W[i, 0], W[i, 1], W[i, 2] = ny * uz - nz * uy, nz * ux - nx * uz, nx * uy - ny * ux
    return U, W


@njit(**_JIT)
def _corner_angle(V, F, f, k):
    """Interior angle of face ``f`` at corner ``k``, ``atan2(|u × w|, u·w)`` for its edge vectors ``u, w``,
    with the sums of ``Mesh.corner_angles`` (``(x² + y²) + z²`` and ``(x + z) + y``; libm's atan2, as numpy's)."""
    p, q, r = F[f, k], F[f, (k + 1) % 3], F[f, (k + 2) % 3]
    ux, uy, uz = V[q, 0] - V[p, 0], V[q, 1] - V[p, 1], V[q, 2] - V[p, 2]
    wx, wy, wz = V[r, 0] - V[p, 0], V[r, 1] - V[p, 1], V[r, 2] - V[p, 2]
    cx, cy, cz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), (ux * wx + uz * wz) + uy * wy)


@njit(**_JIT)
def corner_angles(V, F):
    """(m, 3) interior corner angles, :func:`_corner_angle` of every corner (``Mesh.corner_angles``'s
    numbers)."""
    m = F.shape[0]
    out = np.empty((m, 3))
    for f in range(m):
        for k in range(3):
            out[f, k] = _corner_angle(V, F, f, k)
    return out


@njit(**_JIT)
def voronoi_areas(V, F, area, n):
    """Mixed Voronoi corner areas (m, 3), vertex areas (n,) and corner weights (m, 3) (Meyer et al.).

    A face is obtuse at corner ``k`` where ``u·w < 0`` for the edge vectors ``u = p_{k+1} − p_k``, ``w = p_{k+2}
    − p_k``; the cotangents of the other case are ``(u·w) / (2 A_f)`` (zero where that is not finite)."""
    m = F.shape[0]
    CA = np.empty((m, 3))
    A = np.zeros(n)
    for f in range(m):
        e0, e1, e2 = _edges(V, F, f)
        # u·w at corner k, u = e_{k+2}, w = −e_{k+1}
        d0 = -_dot3(e1[0], e1[1], e1[2], e2[0], e2[1], e2[2])
        d1 = -_dot3(e2[0], e2[1], e2[2], e0[0], e0[1], e0[2])
        d2 = -_dot3(e0[0], e0[1], e0[2], e1[0], e1[1], e1[2])
        af = area[f]
        if d0 < 0 or d1 < 0 or d2 < 0:
            c0 = af / 2 if d0 < 0 else af / 4
            c1 = af / 2 if d1 < 0 else af / 4
            c2 = af / 2 if d2 < 0 else af / 4
        else:
            l0, l1, l2 = _sq(e0), _sq(e1), _sq(e2)
            twoA = 2.0 * af
            t0, t1, t2 = d0 / twoA, d1 / twoA, d2 / twoA
            t0 = t0 if math.isfinite(t0) else 0.0
            t1 = t1 if math.isfinite(t1) else 0.0
            t2 = t2 if math.isfinite(t2) else 0.0
            # corner k: (|e_j|² cot_j + |e_i|² cot_i) / 8, j = k + 1, i = k + 2
            c0 = (l1 * t1 + l2 * t2) / 8.0
            c1 = (l2 * t2 + l0 * t0) / 8.0
            c2 = (l0 * t0 + l1 * t1) / 8.0
        CA[f, 0], CA[f, 1], CA[f, 2] = c0, c1, c2
        A[F[f, 0]] += c0
        A[F[f, 1]] += c1
        A[F[f, 2]] += c2
    W = np.empty((m, 3))
    for f in range(m):
        for k in range(3):
            a = A[F[f, k]]
            W[f, k] = CA[f, k] / a if a > _EPS else 0.0
    return CA, A, W


@njit(**_JIT)
def _face_frame(V, F, Nf, f):
    """Face frame ``t = e_0/|e_0|``, ``b = N_f × t`` and edge coordinates ``x_k = e_k·t``, ``y_k = e_k·b``
    (``e_k = p_{k+2} − p_{k+1}``) of face ``f``, as tuples of scalars."""
    i0, i1, i2 = F[f, 0], F[f, 1], F[f, 2]
    e0x, e0y, e0z = V[i2, 0] - V[i1, 0], V[i2, 1] - V[i1, 1], V[i2, 2] - V[i1, 2]
    e1x, e1y, e1z = V[i0, 0] - V[i2, 0], V[i0, 1] - V[i2, 1], V[i0, 2] - V[i2, 2]
    e2x, e2y, e2z = V[i1, 0] - V[i0, 0], V[i1, 1] - V[i0, 1], V[i1, 2] - V[i0, 2]
    nrm = math.sqrt(e0x * e0x + e0y * e0y + e0z * e0z)
    if nrm > _EPS:
        tx, ty, tz = e0x / nrm, e0y / nrm, e0z / nrm
    else:
        tx, ty, tz = 0.0, 0.0, 0.0
    nx, ny, nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
    bx, by, bz = ny * tz - nz * ty, nz * tx - nx * tz, nx * ty - ny * tx
    x = (_dot3(e0x, e0y, e0z, tx, ty, tz), _dot3(e1x, e1y, e1z, tx, ty, tz), _dot3(e2x, e2y, e2z, tx, ty, tz))
    y = (_dot3(e0x, e0y, e0z, bx, by, bz), _dot3(e1x, e1y, e1z, bx, by, bz), _dot3(e2x, e2y, e2z, bx, by, bz))
    return (tx, ty, tz), (bx, by, bz), x, y


@njit(**_JIT)
def _rotated_u(N, U, Nf, i, f, t, b):
    """Coordinates ``(u'·t, u'·b)`` of ``u_i`` rotated by the smallest rotation taking ``n_i`` to ``N_f``
    (``diffgeo.rotate_between``)."""
    nx, ny, nz = N[i, 0], N[i, 1], N[i, 2]
    mx, my, mz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
    ux, uy, uz = U[i, 0], U[i, 1], U[i, 2]
    wx, wy, wz = ny * mz - nz * my, nz * mx - nx * mz, nx * my - ny * mx
    c = _dot3(nx, ny, nz, mx, my, mz)
    den = 1.0 + c
    if den > 1e-12:
        s = _dot3(wx, wy, wz, ux, uy, uz) / den
        rx = ux * c + (wy * uz - wz * uy) + wx * s
        ry = uy * c + (wz * ux - wx * uz) + wy * s
        rz = uz * c + (wx * uy - wy * ux) + wz * s
    else:  # opposite normals: reflect through the plane perpendicular to n_i
        d = 2.0 * _dot3(ux, uy, uz, nx, ny, nz)
        rx, ry, rz = ux - d * nx, uy - d * ny, uz - d * nz
    return _dot3(rx, ry, rz, t[0], t[1], t[2]), _dot3(rx, ry, rz, b[0], b[1], b[2])


@njit(**_JIT)
def curvature_tensor(V, F, Nf, N, U, W, n):
    """Per-vertex ``II = (A, B, C)`` in the vertex frames (Rusinkiewicz 2004): ``U`` the frames' first axes,
    ``W`` the (m, 3) corner weights."""
    out = np.zeros((n, 3))
    for f in range(F.shape[0]):
        t, b, x, y = _face_frame(V, F, Nf, f)
        sxx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
        sxy = x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
        syy = y[0] * y[0] + y[1] * y[1] + y[2] * y[2]
        r0 = 0.0
        r1 = 0.0
        r2 = 0.0
        for k in range(3):
            p, q = F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            dx, dy, dz = N[q, 0] - N[p, 0], N[q, 1] - N[p, 1], N[q, 2] - N[p, 2]
            dt = _dot3(dx, dy, dz, t[0], t[1], t[2])
            db = _dot3(dx, dy, dz, b[0], b[1], b[2])
            if k == 0:
                r0 = x[k] * dt
                r1 = y[k] * dt + x[k] * db
                r2 = y[k] * db
            else:
                r0 += x[k] * dt
                r1 += y[k] * dt + x[k] * db
                r2 += y[k] * db
        e, ff, g = _solve3(sxx, sxx + syy, syy, sxy, sxy, r0, r1, r2)
        for k in range(3):
            i = F[f, k]
            a1, b1 = _rotated_u(N, U, Nf, i, f, t, b)
            a2, b2 = -b1, a1
            w = W[f, k]
            out[i, 0] += w * (e * a1 * a1 + 2 * ff * a1 * b1 + g * b1 * b1)
            out[i, 1] += w * (e * a1 * a2 + ff * (a1 * b2 + a2 * b1) + g * b1 * b2)
            out[i, 2] += w * (e * a2 * a2 + 2 * ff * a2 * b2 + g * b2 * b2)
    return out


@njit(**_JIT)
def _half_angle(h, B, r):
    """``(cos θ, sin θ)`` for ``θ = atan2(B, h) / 2 ∈ [−π/2, π/2]`` and ``r = hypot(h, B)``, without a
    trigonometric call (``diffgeo._half_angle``, the same operations): from ``cos 2θ = h/r`` the larger of
    ``cos θ = sqrt((1 + h/r)/2)`` (``h ≥ 0``) and ``|sin θ| = sqrt((1 − h/r)/2)`` (``h < 0``, sign of ``B``),
    the other one as ``B / (2 r ·)``; ``(1, 0)`` where ``r = 0``, NaN where ``r`` is NaN."""
    if r > 0:
        if h >= 0:
            c = math.sqrt(0.5 * (1.0 + h / r))
            return c, B / (2.0 * r * c)
        s = math.copysign(math.sqrt(0.5 * (1.0 - h / r)), B)
        return B / (2.0 * r * s), s
    if r == 0:
        return 1.0, 0.0
    return np.nan, np.nan


@njit(**_JIT)
def principal_frame(II, U, W, N):
    """Principal curvatures ``k1 ≥ k2`` and unit directions ``d1``, ``d2 = n × d1`` from the tensors ``II``
    (n, 3) in the frames ``U, W`` (n, 3), as ``DiffGeo.principal`` computes them with numpy: ``H ± r`` with
    ``r = hypot((A − C)/2, B)``, ``d1 = cos θ u + sin θ v`` with ``θ = atan2(2B, A − C)/2`` by
    :func:`_half_angle` (the same numbers)."""
    n = II.shape[0]
    k1 = np.empty(n)
    k2 = np.empty(n)
    d1 = np.empty((n, 3))
    d2 = np.empty((n, 3))
    for i in range(n):
        A, B, C = II[i, 0], II[i, 1], II[i, 2]
        H = 0.5 * (A + C)
        h = 0.5 * (A - C)
        r = math.hypot(h, B)
        k1[i] = H + r
        k2[i] = H - r
        c, s = _half_angle(h, B, r)
        x, y, z = c * U[i, 0] + s * W[i, 0], c * U[i, 1] + s * W[i, 1], c * U[i, 2] + s * W[i, 2]
        d1[i, 0], d1[i, 1], d1[i, 2] = x, y, z
        nx, ny, nz = N[i, 0], N[i, 1], N[i, 2]
        d2[i, 0], d2[i, 1], d2[i, 2] = ny * z - nz * y, nz * x - nx * z, nx * y - ny * x
    return k1, k2, d1, d2


@njit(**_JIT)
def corrected_normals(V, F, Nf, ang, N1, U1, V1, II1):
    """One second-order correction of the normals ``N1`` (frames ``U1, V1``, tensor ``II1``), see
    :class:`meshlines.diffgeo.DiffGeo`; keeps ``N1`` where the correction is undefined. ``ang``: the corner
    angles (the weights), or an empty (0, 3) array to compute them here, face by face (:func:`_corner_angle`,
    the same numbers as ``Mesh.corner_angles``) without an (m, 3) array."""
    n = N1.shape[0]
    inline = ang.shape[0] == 0
    out = np.zeros((n, 3))
    for f in range(F.shape[0]):
        for k in range(3):
            i = F[f, k]
            j, l = F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            px, py, pz = V[j, 0] - V[i, 0], V[j, 1] - V[i, 1], V[j, 2] - V[i, 2]
            qx, qy, qz = V[l, 0] - V[i, 0], V[l, 1] - V[i, 1], V[l, 2] - V[i, 2]
            ux, uy, uz = U1[i, 0], U1[i, 1], U1[i, 2]
            vx, vy, vz = V1[i, 0], V1[i, 1], V1[i, 2]
            a1 = _dot3(px, py, pz, ux, uy, uz)
            b1 = _dot3(px, py, pz, vx, vy, vz)
            a2 = _dot3(qx, qy, qz, ux, uy, uz)
            b2 = _dot3(qx, qy, qz, vx, vy, vz)
            A, B, C = II1[i, 0], II1[i, 1], II1[i, 2]
            r1 = -0.5 * (A * a1 * a1 + 2.0 * B * a1 * b1 + C * b1 * b1)
            r2 = -0.5 * (A * a2 * a2 + 2.0 * B * a2 * b2 + C * b2 * b2)
            det = a1 * b2 - a2 * b1
            if abs(det) > 1e-12 * (a1 * a1 + b1 * b1 + a2 * a2 + b2 * b2) + _EPS:
                gx = (r1 * b2 - r2 * b1) / det
                gy = (a1 * r2 - a2 * r1) / det
            else:
                gx = 0.0
                gy = 0.0
            ex = Nf[f, 0] + gx * ux + gy * vx
            ey = Nf[f, 1] + gx * uy + gy * vy
            ez = Nf[f, 2] + gx * uz + gy * vz
            nrm = math.sqrt(ex * ex + ey * ey + ez * ez)
            if nrm > _EPS:
                s = _corner_angle(V, F, f, k) if inline else ang[f, k]
                out[i, 0] += ex / nrm * s
                out[i, 1] += ey / nrm * s
                out[i, 2] += ez / nrm * s
    _normalize_rows(out)
    for i in range(n):
        x, y, z = out[i, 0], out[i, 1], out[i, 2]
        good = math.isfinite(x) and math.isfinite(y) and math.isfinite(z)
        if not (good and math.sqrt(x * x + y * y + z * z) >= 0.5):
            out[i, 0], out[i, 1], out[i, 2] = N1[i, 0], N1[i, 1], N1[i, 2]
    return out


@njit(**_JIT)
def _trilinear(a, b, c, d, u0, u1, v0, v1, w0, w1):
    return (
        a * u0 * v0 * w0
        + b * (u0 * v0 * w1 + u0 * v1 * w0 + u1 * v0 * w0)
        + c * (u0 * v1 * w1 + u1 * v0 * w1 + u1 * v1 * w0)
        + d * u1 * v1 * w1
    )


@njit(**_JIT)
def derivative_tensor(V, F, Nf, N, U, II, W, n):
    """Per-vertex ``C = (a, b, c, d)`` in the vertex frames (Rusinkiewicz 2004), from ``II`` (n, 3)."""
    out = np.zeros((n, 4))
    al = np.empty(3)
    be = np.empty(3)
    ef = np.empty(3)
    fg = np.empty(3)
    gf = np.empty(3)
    for f in range(F.shape[0]):
        t, b, x, y = _face_frame(V, F, Nf, f)
        for k in range(3):
            i = F[f, k]
            a1, b1 = _rotated_u(N, U, Nf, i, f, t, b)
            a2, b2 = -b1, a1
            al[k] = a1
            be[k] = b1
            A, B, Cc = II[i, 0], II[i, 1], II[i, 2]
            ef[k] = A * a1 * a1 + 2 * B * a1 * a2 + Cc * a2 * a2
            fg[k] = A * a1 * b1 + B * (a1 * b2 + a2 * b1) + Cc * a2 * b2
            gf[k] = A * b1 * b1 + 2 * B * b1 * b2 + Cc * b2 * b2
        sxx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
        sxy = x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
        syy = y[0] * y[0] + y[1] * y[1] + y[2] * y[2]
        r0 = 0.0
        r1 = 0.0
        r2 = 0.0
        r3 = 0.0
        for k in range(3):
            p, q = (k + 2) % 3, (k + 1) % 3
            de, df, dg = ef[p] - ef[q], fg[p] - fg[q], gf[p] - gf[q]
            if k == 0:
                r0 = x[k] * de
                r1 = y[k] * de + 2 * x[k] * df
                r2 = 2 * y[k] * df + x[k] * dg
                r3 = y[k] * dg
            else:
                r0 += x[k] * de
                r1 += y[k] * de + 2 * x[k] * df
                r2 += 2 * y[k] * df + x[k] * dg
                r3 += y[k] * dg
        ca, cb, cc, cd = _solve4(sxx, 2 * sxx + syy, sxx + 2 * syy, syy, sxy, 2 * sxy, sxy, r0, r1, r2, r3)
        for k in range(3):
            i = F[f, k]
            u0, u1 = al[k], be[k]
            w0, w1 = -be[k], al[k]
            w = W[f, k]
            out[i, 0] += w * _trilinear(ca, cb, cc, cd, u0, u1, u0, u1, u0, u1)
            out[i, 1] += w * _trilinear(ca, cb, cc, cd, u0, u1, u0, u1, w0, w1)
            out[i, 2] += w * _trilinear(ca, cb, cc, cd, u0, u1, w0, w1, w0, w1)
            out[i, 3] += w * _trilinear(ca, cb, cc, cd, w0, w1, w0, w1, w0, w1)
    return out


@njit(**_JIT)
def face_edge_perp(V, F, Nf, area):
    """(m, 3, 3) vectors ``N_f × e_k / (2 A_f)`` (``e_k = p_{k+2} − p_{k+1}``; zero for zero-area faces)."""
    m = F.shape[0]
    out = np.empty((m, 3, 3))
    for f in range(m):
        twoA = 2.0 * area[f]
        inv = 1.0 / twoA if twoA > _EPS else 0.0
        nx, ny, nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
        for k in range(3):
            p, q = F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            ex, ey, ez = V[q, 0] - V[p, 0], V[q, 1] - V[p, 1], V[q, 2] - V[p, 2]
            out[f, k, 0] = (ny * ez - nz * ey) * inv
            out[f, k, 1] = (nz * ex - nx * ez) * inv
            out[f, k, 2] = (nx * ey - ny * ex) * inv
    return out


@njit(**_JIT)
def _cubic_value(a, b, c, d, phi):
    x, y = math.cos(phi), math.sin(phi)
    return a * x**3 + 3.0 * b * x * x * y + 3.0 * c * x * y * y + d * y**3


@njit(**_JIT)
def _polish(t, q2, q1, q0):
    """Two guarded Newton steps on ``t³ + q2 t² + q1 t + q0``."""
    for _ in range(2):
        f = ((t + q2) * t + q1) * t + q0
        g = (3.0 * t + 2.0 * q2) * t + q1
        if g == 0.0 or not math.isfinite(f):
            break
        s = t - f / g
        fs = ((s + q2) * s + q1) * s + q0
        if not abs(fs) < abs(f):
            break
        t = s
    return t


@njit(**_JIT)
def _monic_cubic_roots(q2, q1, q0, out):
    """Real roots of ``t³ + q2 t² + q1 t + q0`` into ``out`` (3,), NaN where there is none.

    Like the companion-matrix eigenvalues of ``diffgeo.demarcating_direction``, the real part of a complex
    pair counts as a root when the imaginary part is below ``1e-9 (1 + |re|)``. Closed form (Viète's
    trigonometric solution for three real roots, Cardano's otherwise), then polished by Newton steps.
    """
    out[0] = out[1] = out[2] = np.nan
    Q = (q2 * q2 - 3.0 * q1) / 9.0
    R = (2.0 * q2 * q2 * q2 - 9.0 * q2 * q1 + 27.0 * q0) / 54.0
    shift = q2 / 3.0
    Q3 = Q * Q * Q
    if R * R < Q3:  # three distinct real roots
        sq = math.sqrt(Q)
        th = math.acos(max(-1.0, min(1.0, R / (sq * sq * sq))))
        out[0] = -2.0 * sq * math.cos(th / 3.0) - shift
        out[1] = -2.0 * sq * math.cos((th + 2.0 * np.pi) / 3.0) - shift
        out[2] = -2.0 * sq * math.cos((th - 2.0 * np.pi) / 3.0) - shift
    else:
        S = -math.copysign(1.0, R) * math.pow(abs(R) + math.sqrt(max(R * R - Q3, 0.0)), 1.0 / 3.0)
        T = Q / S if S != 0.0 else 0.0
        out[0] = S + T - shift
        re = -0.5 * (S + T) - shift
        im = 0.5 * math.sqrt(3.0) * abs(S - T)
        if im <= 1e-9 * (1.0 + abs(re)):
            out[1] = re
    for j in range(3):
        if math.isfinite(out[j]):
            out[j] = _polish(out[j], q2, q1, q0)


@njit(**_JIT)
def demarcating_direction(C):
    """``phi, cmax`` of ``diffgeo.demarcating_direction`` for (k, 4) tensors ``C``, one row at a time."""
    k = C.shape[0]
    phi = np.empty(k)
    cmax = np.empty(k)
    roots = np.empty(3)
    cand = np.empty(4)
    for r in range(k):
        a, b, c, d = C[r, 0], C[r, 1], C[r, 2], C[r, 3]
        p3, p2, p1, p0 = -c, d - 2.0 * b, 2.0 * c - a, b
        scale = max(max(abs(p3), abs(p2)), max(abs(p1), abs(p0))) + _EPS
        if abs(p3) > 1e-12 * scale:
            _monic_cubic_roots(p2 / p3, p1 / p3, p0 / p3, roots)
        else:
            roots[0] = roots[1] = roots[2] = np.nan
            disc = p1 * p1 - 4.0 * p2 * p0
            if abs(p2) > 1e-12 * scale and disc >= 0:
                sq = math.sqrt(disc)
                roots[0] = (-p1 + sq) / (2.0 * p2)
                roots[1] = (-p1 - sq) / (2.0 * p2)
            elif abs(p1) > 1e-12 * scale:
                roots[2] = -p0 / p1
        cand[0] = np.pi / 2
        for j in range(3):
            cand[j + 1] = math.atan(roots[j])
        best, best_phi = -np.inf, cand[0]  # all values NaN: phi = π/2, as numpy's argmax of -inf
        for shift in (0.0, np.pi):
            for j in range(4):
                p = cand[j] + shift
                if math.isnan(p):
                    continue
                v = _cubic_value(a, b, c, d, p)
                if v > best:
                    best, best_phi = v, p
        phi[r] = best_phi % (2.0 * np.pi)
        cmax[r] = max(best, 0.0)
    return phi, cmax


@njit(**_JIT)
def face_orientation_signs(D, F):
    """``diffgeo.face_orientation_signs``: ``−1`` where ``D[F[f, k]]·D[F[f, 0]] < 0``, else ``+1``."""
    m = F.shape[0]
    s = np.ones((m, 3))
    for f in range(m):
        i0 = F[f, 0]
        for k in (1, 2):
            i = F[f, k]
            if _dot3(D[i, 0], D[i, 1], D[i, 2], D[i0, 0], D[i0, 1], D[i0, 2]) < 0:
                s[f, k] = -1.0
    return s
