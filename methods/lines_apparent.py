"""Apparent ridges: maxima of the view-dependent curvature along its own screen direction
(``docs/feature-lines.md`` §4.5, Judd, Durand & Adelson 2007).

The view-dependent curvature measures how fast the surface normal turns per unit of *screen* distance. Where
the surface is seen at a grazing angle a small step on the screen covers a long stretch of surface, so the
normal turns quickly: the view-dependent curvature grows without bound towards the contour. Apparent ridges are
the lines where it is maximal across the line; they include the contours in the limit and, where the surface
is seen head-on, the ordinary ridges and valleys of ``|κ1|``.

The per-view passes over vertices and faces are compiled with numba on first use (cached on disk); numba is
imported only then.
"""

from __future__ import annotations

import math
import numbers
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from meshlines._validation import check_choice, check_in_range, check_int, check_vec3
from meshlines.diffgeo import DiffGeo
from meshlines.lines import LineSet, length_scale, near_boundary, zero_crossings_unsigned
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

from .lines_presets import preset_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "apparent_ridges",
    "apparent_ridge_fields",
    "view_dependent_curvature",
    "ViewDependentCurvature",
    "ApparentRidgeFields",
    "ApparentRidgeSolver",
    "ApparentRidges",
    "MIN_NDOTV",
]

_DERIVATIVES = ("gradient", "difference")
_LABEL = "apparent_ridge"

#: ``|n·v|`` is clamped to this value so that the view-dependent curvature stays finite on the contour itself
#: (it grows like ``1/|n·v|``; at the clamp it is 10⁶ times the largest principal curvature).
MIN_NDOTV = 1e-6

# meshes up to this many faces keep the per-corner factors of the gradient of φ (168 bytes a face) between
# views; larger ones compute them in each view (the same numbers)
_TABLE_MAX_FACES = 1 << 20


class ViewDependentCurvature(NamedTuple):
    """Per-vertex view-dependent curvature of :func:`view_dependent_curvature` (n = number of vertices).

    Attributes
    ----------
    q1, q2 : (n,) ndarray of float
        Largest and smallest singular value of the view-dependent shape operator ``Q`` (``q1 ≥ q2 ≥ 0``, units
        1/length): the fastest and the slowest turning of the normal per unit of screen distance. ``q1`` is
        Judd et al.'s maximum view-dependent curvature.
    t1 : (n, 3) ndarray of float
        Unit screen direction of ``q1`` (perpendicular to the view vector; defined up to sign).
    tangent : (n, 3) ndarray of float
        The tangent vector ``P⁻¹ t1`` whose orthographic image on the screen is ``t1`` (same sign as ``t1``,
        length ``≥ 1``): a derivative along ``t1`` per unit of screen distance is the surface derivative along
        ``tangent``.
    ndotv : (n,) ndarray of float
        ``cos θ = ⟨n_i, v_i⟩`` (negative on back-facing vertices).
    Q : (n, 2, 2) ndarray of float
        ``Q = S P⁻¹`` in the vertex frame ``(u_i, v_i)`` of :attr:`meshlines.diffgeo.DiffGeo.frames`: column
        ``j`` holds the tangent-frame coordinates of ``dn(P⁻¹ s_j)``, where the screen basis ``(s_0, s_1)`` is
        the vertex frame turned by the smallest rotation that takes ``n_i`` to ``sign(⟨n_i, v_i⟩) v_i``.
    view : (n, 3) ndarray of float
        Unit vectors from the vertices towards the viewer.
    """

    q1: np.ndarray
    q2: np.ndarray
    t1: np.ndarray
    tangent: np.ndarray
    ndotv: np.ndarray
    Q: np.ndarray
    view: np.ndarray


class ApparentRidgeFields(NamedTuple):
    """Per-vertex fields of :func:`apparent_ridge_fields` (n = number of vertices).

    Attributes
    ----------
    curvature : ViewDependentCurvature
    Dt1q1 : (n,) ndarray of float
        The screen-space derivative ``D_{t1} q1`` (its sign follows ``curvature.t1``).
    e : (n,) ndarray of float
        The field whose zero set is extracted: ``e = −⟨∇φ, T̂⟩`` with ``φ = 1/(q1 + q0)`` and ``T̂`` the unit
        tangent ``P⁻¹ t1 / |P⁻¹ t1|``. It has the sign of ``D_{t1} q1`` and stays bounded at the contour
        (``Dt1q1 = e |P⁻¹ t1| (q1 + q0)²``).
    """

    curvature: ViewDependentCurvature
    Dt1q1: np.ndarray
    e: np.ndarray


# ------------------------------------------------------------------------------------------------------------
# compiled kernels: plain module-level functions, compiled by _jit on first use


def _kern_view_curvature(II, U, W, N, P, view, camera, perspective, min_c, q1, q2, t1, T, cth, Q, Vv):
    """Per vertex: view vector, ``Q = II P⁻¹`` in the vertex frame, the top singular pair of ``Q``."""
    for i in range(II.shape[0]):
        if perspective:
            dx, dy, dz = camera[0] - P[i, 0], camera[1] - P[i, 1], camera[2] - P[i, 2]
            ln = math.sqrt(dx * dx + dy * dy + dz * dz)
            if ln > 0.0:
                vx, vy, vz = dx / ln, dy / ln, dz / ln
            else:
                vx, vy, vz = 0.0, 0.0, 0.0
        else:
            vx, vy, vz = view[0], view[1], view[2]
        Vv[i, 0], Vv[i, 1], Vv[i, 2] = vx, vy, vz
        nx, ny, nz = N[i, 0], N[i, 1], N[i, 2]
        ux, uy, uz = U[i, 0], U[i, 1], U[i, 2]
        sx, sy, sz = W[i, 0], W[i, 1], W[i, 2]
        c = nx * vx + ny * vy + nz * vz
        ac = max(abs(c), min_c)
        wx = vx * ux + vy * uy + vz * uz  # the projected view vector w = v − (n·v) n, |w| = sin θ
        wy = vx * sx + vy * sy + vz * sz
        # P⁻¹ = I + (sec θ − 1) ŵŵᵀ = I + β w wᵀ, β = (sec θ − 1)/sin²θ = 1/(|cos θ| (1 + |cos θ|))
        beta = 1.0 / (ac * (1.0 + ac))
        p11, p12, p22 = 1.0 + beta * wx * wx, beta * wx * wy, 1.0 + beta * wy * wy
        A, B, C = II[i, 0], II[i, 1], II[i, 2]
        a11, a12 = A * p11 + B * p12, A * p12 + B * p22
        a21, a22 = B * p11 + C * p12, B * p12 + C * p22
        Q[i, 0, 0], Q[i, 0, 1], Q[i, 1, 0], Q[i, 1, 1] = a11, a12, a21, a22
        m1 = a11 * a11 + a21 * a21  # QᵀQ
        m12 = a11 * a12 + a21 * a22
        m2 = a12 * a12 + a22 * a22
        lam = 0.5 * (m1 + m2) + math.hypot(0.5 * (m1 - m2), m12)
        s1 = math.sqrt(max(lam, 0.0))
        q1[i] = s1
        # q1 q2 = |det Q| = |det II| det P⁻¹ = |AC − B²| / |cos θ|
        s2 = abs(A * C - B * B) / ac / s1 if s1 > 0.0 else 0.0
        q2[i] = min(s2, s1)
        # eigenvector of QᵀQ for lam: the better conditioned of (lam − m2, m12) and (m12, lam − m1)
        ax, ay = lam - m2, m12
        bx, by = m12, lam - m1
        if ax * ax + ay * ay >= bx * bx + by * by:
            tx, ty = ax, ay
        else:
            tx, ty = bx, by
        nrm = math.hypot(tx, ty)
        if nrm <= 1e-12 * max(lam, 1e-300):  # QᵀQ ∝ I: every direction is extremal, take u
            tx, ty = 1.0, 0.0
        else:
            tx, ty = tx / nrm, ty / nrm
        tw = wx * tx + wy * ty
        Tx, Ty = tx + beta * tw * wx, ty + beta * tw * wy  # P⁻¹ t in the tangent frame
        for k in range(3):
            uk, sk, nk = U[i, k], W[i, k], N[i, k]
            T[i, k] = Tx * uk + Ty * sk
            # screen image J t, J the rotation taking n to sign(c) v (exact also where |c| is clamped):
            # J t = t − ⟨t, w⟩ (w / (1 + |c|) + sign(c) n), with w = v − c n
            vk = Vv[i, k]
            sg = -1.0 if c < 0.0 else 1.0
            t1[i, k] = tx * uk + ty * sk - tw * ((vk - c * nk) / (1.0 + abs(c)) + sg * nk)
        cth[i] = c


def _kern_view_q1(II, U, W, N, P, view, camera, perspective, min_c, q0, q1, cth, phi, S):
    """``q1`` and ``cos θ`` of :func:`_kern_view_curvature` (the same operations) and ``φ = 1/(q1 + q0)`` of
    the gradient route of ``e`` (:meth:`ApparentRidgeSolver.fields`); in ``S`` (n, 7) the numbers
    :func:`_kern_view_tangent` continues from: ``λ`` (``q1²``), ``QᵀQ = [[m1, m12], [m12, m2]]``, the
    projected view vector ``(w_x, w_y)`` in the tangent frame and ``β``."""
    for i in range(II.shape[0]):
        if perspective:
            dx, dy, dz = camera[0] - P[i, 0], camera[1] - P[i, 1], camera[2] - P[i, 2]
            ln = math.sqrt(dx * dx + dy * dy + dz * dz)
            if ln > 0.0:
                vx, vy, vz = dx / ln, dy / ln, dz / ln
            else:
                vx, vy, vz = 0.0, 0.0, 0.0
        else:
            vx, vy, vz = view[0], view[1], view[2]
        nx, ny, nz = N[i, 0], N[i, 1], N[i, 2]
        ux, uy, uz = U[i, 0], U[i, 1], U[i, 2]
        sx, sy, sz = W[i, 0], W[i, 1], W[i, 2]
        c = nx * vx + ny * vy + nz * vz
        ac = max(abs(c), min_c)
        wx = vx * ux + vy * uy + vz * uz  # the projected view vector w = v − (n·v) n, |w| = sin θ
        wy = vx * sx + vy * sy + vz * sz
        # P⁻¹ = I + (sec θ − 1) ŵŵᵀ = I + β w wᵀ, β = (sec θ − 1)/sin²θ = 1/(|cos θ| (1 + |cos θ|))
        beta = 1.0 / (ac * (1.0 + ac))
        p11, p12, p22 = 1.0 + beta * wx * wx, beta * wx * wy, 1.0 + beta * wy * wy
        A, B, C = II[i, 0], II[i, 1], II[i, 2]
        a11, a12 = A * p11 + B * p12, A * p12 + B * p22
        a21, a22 = B * p11 + C * p12, B * p12 + C * p22
        m1 = a11 * a11 + a21 * a21  # QᵀQ
        m12 = a11 * a12 + a21 * a22
        m2 = a12 * a12 + a22 * a22
        lam = 0.5 * (m1 + m2) + math.hypot(0.5 * (m1 - m2), m12)
        s1 = math.sqrt(max(lam, 0.0))
        q1[i] = s1
        cth[i] = c
        phi[i] = 1.0 / (s1 + q0)
        S[i, 0], S[i, 1], S[i, 2], S[i, 3] = lam, m1, m12, m2
        S[i, 4], S[i, 5], S[i, 6] = wx, wy, beta


def _kern_hot(F, q1, thr, skip, c, cull, hot, fok):
    """``fok``: the faces that pass the candidate test's first conditions in :func:`_kern_extract` (no
    skipped vertex, some ``q1 > thr``, front facing if ``cull``); ``hot``: their vertices, the only vertices
    whose ``e`` and tangent the extraction reads."""
    for i in range(hot.shape[0]):
        hot[i] = False
    for f in range(F.shape[0]):
        fok[f] = False
        a, b, d = F[f, 0], F[f, 1], F[f, 2]
        if skip[a] or skip[b] or skip[d] or not (q1[a] > thr or q1[b] > thr or q1[d] > thr):
            continue
        if cull and not (c[a] > 0.0 or c[b] > 0.0 or c[d] > 0.0):
            continue
        fok[f] = True
        hot[a] = True
        hot[b] = True
        hot[d] = True


def _kern_view_tangent(U, W, S, hot, T, Tn):
    """The tangent ``P⁻¹ t1`` of :func:`_kern_view_curvature` (the same operations, continued from
    :func:`_kern_view_q1`'s ``S``) and the unit tangents ``T / max(|T|, 1)`` of the gradient route (``|T|``
    summed ``(x² + y²) + z²``, as ``np.linalg.norm``) at the ``hot`` vertices; zero elsewhere."""
    for i in range(S.shape[0]):
        if not hot[i]:
            T[i, 0], T[i, 1], T[i, 2] = 0.0, 0.0, 0.0
            Tn[i, 0], Tn[i, 1], Tn[i, 2] = 0.0, 0.0, 0.0
            continue
        lam, m1, m12, m2 = S[i, 0], S[i, 1], S[i, 2], S[i, 3]
        wx, wy, beta = S[i, 4], S[i, 5], S[i, 6]
        # eigenvector of QᵀQ for lam: the better conditioned of (lam − m2, m12) and (m12, lam − m1)
        ax, ay = lam - m2, m12
        bx, by = m12, lam - m1
        if ax * ax + ay * ay >= bx * bx + by * by:
            tx, ty = ax, ay
        else:
            tx, ty = bx, by
        nrm = math.hypot(tx, ty)
        if nrm <= 1e-12 * max(lam, 1e-300):  # QᵀQ ∝ I: every direction is extremal, take u
            tx, ty = 1.0, 0.0
        else:
            tx, ty = tx / nrm, ty / nrm
        tw = wx * tx + wy * ty
        Tx, Ty = tx + beta * tw * wx, ty + beta * tw * wy  # P⁻¹ t in the tangent frame
        T0, T1, T2 = Tx * U[i, 0] + Ty * W[i, 0], Tx * U[i, 1] + Ty * W[i, 1], Tx * U[i, 2] + Ty * W[i, 2]
        T[i, 0], T[i, 1], T[i, 2] = T0, T1, T2
        tn = max(math.sqrt((T0 * T0 + T1 * T1) + T2 * T2), 1.0)
        Tn[i, 0], Tn[i, 1], Tn[i, 2] = T0 / tn, T1 / tn, T2 / tn


def _kern_gradient_derivative(V, F, Nf, Af, Nv, Wc, g, T, out):
    """``out_i = ⟨Σ_f ω_{f,i} R_{f→i} ∇_f g, T_i⟩`` (docs/feature-lines.md §3.4; as ``DiffGeo.face_to_vertex``)."""
    for i in range(out.shape[0]):
        out[i] = 0.0
    for f in range(F.shape[0]):
        twoA = 2.0 * Af[f]
        if not twoA > 1e-300:
            continue
        Nx, Ny, Nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
        gx, gy, gz = 0.0, 0.0, 0.0
        for k in range(3):
            a, b = F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            ex, ey, ez = V[b, 0] - V[a, 0], V[b, 1] - V[a, 1], V[b, 2] - V[a, 2]
            s = g[F[f, k]] / twoA
            gx += s * (Ny * ez - Nz * ey)
            gy += s * (Nz * ex - Nx * ez)
            gz += s * (Nx * ey - Ny * ex)
        for k in range(3):
            i = F[f, k]
            nx, ny, nz = Nv[i, 0], Nv[i, 1], Nv[i, 2]
            c = Nx * nx + Ny * ny + Nz * nz
            wx, wy, wz = Ny * nz - Nz * ny, Nz * nx - Nx * nz, Nx * ny - Ny * nx
            if 1.0 + c > 1e-12:
                sc = (wx * gx + wy * gy + wz * gz) / (1.0 + c)
                rx = gx * c + (wy * gz - wz * gy) + wx * sc
                ry = gy * c + (wz * gx - wx * gz) + wy * sc
                rz = gz * c + (wx * gy - wy * gx) + wz * sc
            else:
                d = gx * Nx + gy * Ny + gz * Nz
                rx, ry, rz = gx - 2.0 * d * Nx, gy - 2.0 * d * Ny, gz - 2.0 * d * Nz
            out[i] += Wc[f, k] * (rx * T[i, 0] + ry * T[i, 1] + rz * T[i, 2])


def _kern_gradient_tables(V, F, Nf, Nv):
    """The view-independent factors of :func:`_kern_gradient_derivative`, per face corner ``(f, k)``: the
    unscaled edge normal ``N_f × e_k`` (``e_k = p_{k+2} − p_{k+1}``) in ``[f, k, 0:3]`` and, for the rotation
    taking ``N_f`` to ``n_i`` (``i = F[f, k]``), ``c = N_f·n_i`` in ``[f, k, 3]`` and ``w = N_f × n_i`` in
    ``[f, k, 4:7]`` (the same expressions)."""
    m = F.shape[0]
    out = np.empty((m, 3, 7))
    for f in range(m):
        Nx, Ny, Nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
        for k in range(3):
            a, b = F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            ex, ey, ez = V[b, 0] - V[a, 0], V[b, 1] - V[a, 1], V[b, 2] - V[a, 2]
            out[f, k, 0] = Ny * ez - Nz * ey
            out[f, k, 1] = Nz * ex - Nx * ez
            out[f, k, 2] = Nx * ey - Ny * ex
            i = F[f, k]
            nx, ny, nz = Nv[i, 0], Nv[i, 1], Nv[i, 2]
            out[f, k, 3] = Nx * nx + Ny * ny + Nz * nz
            out[f, k, 4] = Ny * nz - Nz * ny
            out[f, k, 5] = Nz * nx - Nx * nz
            out[f, k, 6] = Nx * ny - Ny * nx
    return out


def _kern_e_tables(F, Nf, Af, tab, Wc, phi, Tn, hot, out):
    """The field ``e`` of :func:`apparent_ridge_fields` by the gradient route at the ``hot`` vertices
    (:func:`_kern_hot`): :func:`_kern_gradient_derivative` of ``φ`` along the unit tangents ``Tn`` (from
    :func:`_kern_view_tangent`) with its view-independent factors read from :func:`_kern_gradient_tables` (the
    same operations, so the same numbers), then ``e = −G`` with an exact zero replaced by ``1e-150`` (as
    :meth:`ApparentRidgeSolver.lines` does); ``1e-150`` at the other vertices."""
    for i in range(out.shape[0]):
        out[i] = 0.0
    for f in range(F.shape[0]):
        twoA = 2.0 * Af[f]
        if not twoA > 1e-300 or not (hot[F[f, 0]] or hot[F[f, 1]] or hot[F[f, 2]]):
            continue
        gx, gy, gz = 0.0, 0.0, 0.0
        for k in range(3):
            s = phi[F[f, k]] / twoA
            gx += s * tab[f, k, 0]
            gy += s * tab[f, k, 1]
            gz += s * tab[f, k, 2]
        for k in range(3):
            i = F[f, k]
            if not hot[i]:
                continue
            c, wx, wy, wz = tab[f, k, 3], tab[f, k, 4], tab[f, k, 5], tab[f, k, 6]
            if 1.0 + c > 1e-12:
                sc = (wx * gx + wy * gy + wz * gz) / (1.0 + c)
                rx = gx * c + (wy * gz - wz * gy) + wx * sc
                ry = gy * c + (wz * gx - wx * gz) + wy * sc
                rz = gz * c + (wx * gy - wy * gx) + wz * sc
            else:
                Nx, Ny, Nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
                d = gx * Nx + gy * Ny + gz * Nz
                rx, ry, rz = gx - 2.0 * d * Nx, gy - 2.0 * d * Ny, gz - 2.0 * d * Nz
            out[i] += Wc[f, k] * (rx * Tn[i, 0] + ry * Tn[i, 1] + rz * Tn[i, 2])
    for i in range(out.shape[0]):
        g = -out[i]
        out[i] = 1e-150 if g == 0.0 else g


def _kern_e_inline(V, F, Nf, Af, Nv, Wc, phi, Tn, hot, out):
    """:func:`_kern_e_tables` with the factors of :func:`_kern_gradient_tables` computed face by face (the same
    operations, so the same numbers; for meshes too large to keep the tables)."""
    for i in range(out.shape[0]):
        out[i] = 0.0
    for f in range(F.shape[0]):
        twoA = 2.0 * Af[f]
        if not twoA > 1e-300 or not (hot[F[f, 0]] or hot[F[f, 1]] or hot[F[f, 2]]):
            continue
        Nx, Ny, Nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
        gx, gy, gz = 0.0, 0.0, 0.0
        for k in range(3):
            a, b = F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            ex, ey, ez = V[b, 0] - V[a, 0], V[b, 1] - V[a, 1], V[b, 2] - V[a, 2]
            s = phi[F[f, k]] / twoA
            gx += s * (Ny * ez - Nz * ey)
            gy += s * (Nz * ex - Nx * ez)
            gz += s * (Nx * ey - Ny * ex)
        for k in range(3):
            i = F[f, k]
            if not hot[i]:
                continue
            nx, ny, nz = Nv[i, 0], Nv[i, 1], Nv[i, 2]
            c = Nx * nx + Ny * ny + Nz * nz
            wx, wy, wz = Ny * nz - Nz * ny, Nz * nx - Nx * nz, Nx * ny - Ny * nx
            if 1.0 + c > 1e-12:
                sc = (wx * gx + wy * gy + wz * gz) / (1.0 + c)
                rx = gx * c + (wy * gz - wz * gy) + wx * sc
                ry = gy * c + (wz * gx - wx * gz) + wy * sc
                rz = gz * c + (wx * gy - wy * gx) + wz * sc
            else:
                d = gx * Nx + gy * Ny + gz * Nz
                rx, ry, rz = gx - 2.0 * d * Nx, gy - 2.0 * d * Ny, gz - 2.0 * d * Nz
            out[i] += Wc[f, k] * (rx * Tn[i, 0] + ry * Tn[i, 1] + rz * Tn[i, 2])
    for i in range(out.shape[0]):
        g = -out[i]
        out[i] = 1e-150 if g == 0.0 else g


def _kern_difference_derivative(V, F, g, t1, Vv, out):
    """The screen derivative of ``g`` along ``t1`` by differences along the screen line through each vertex
    (see :func:`apparent_ridge_fields`)."""
    n = out.shape[0]
    nf = np.zeros(n)
    nb = np.zeros(n)
    df = np.zeros(n)
    qf = np.zeros(n)
    db = np.zeros(n)
    qb = np.zeros(n)
    for f in range(F.shape[0]):
        for k in range(3):
            i, j, l = F[f, k], F[f, (k + 1) % 3], F[f, (k + 2) % 3]
            tx, ty, tz = t1[i, 0], t1[i, 1], t1[i, 2]
            vx, vy, vz = Vv[i, 0], Vv[i, 1], Vv[i, 2]
            # normal of the plane through p_i spanned by v_i and t1_i (it projects onto the screen line)
            mx, my, mz = vy * tz - vz * ty, vz * tx - vx * tz, vx * ty - vy * tx
            jx, jy, jz = V[j, 0] - V[i, 0], V[j, 1] - V[i, 1], V[j, 2] - V[i, 2]
            lx, ly, lz = V[l, 0] - V[i, 0], V[l, 1] - V[i, 1], V[l, 2] - V[i, 2]
            sj = jx * mx + jy * my + jz * mz
            sl = lx * mx + ly * my + lz * mz
            # zero counts as positive: a neighbour on the plane has one side in all its faces, counted once
            if (sj < 0.0) == (sl < 0.0):
                continue
            mu = min(max(sj / (sj - sl), 0.0), 1.0)
            dj = jx * tx + jy * ty + jz * tz
            dl = lx * tx + ly * ty + lz * tz
            d = dj + mu * (dl - dj)
            if d == 0.0:
                continue
            dq = g[j] + mu * (g[l] - g[j]) - g[i]
            if d > 0.0:
                nf[i] += 1.0
                df[i] += d
                qf[i] += dq
            else:
                nb[i] += 1.0
                db[i] += d
                qb[i] += dq
    for i in range(n):
        val = 0.0
        if nf[i] > 0.0 and nb[i] > 0.0:
            a, fa = df[i] / nf[i], qf[i] / nf[i]
            b, fb = db[i] / nb[i], qb[i] / nb[i]
            # the parabola through (b, fb), (0, 0), (a, fa): exact for quadratics
            val = (fa * b * b - fb * a * a) / (a * b * (b - a))
        elif nf[i] > 0.0:
            val = qf[i] / df[i]
        elif nb[i] > 0.0:
            val = qb[i] / db[i]
        out[i] = val if math.isfinite(val) else 0.0


def _kern_candidates(F, e, T, q1, thr, skip, c, cull, out):
    """Faces that can hold a segment: some ``q1 > thr``, no skipped vertex, front facing if ``cull``, and an
    edge with ``e_a e_b sign(T_a·T_b) < 0`` (the crossing test of ``zero_crossings_unsigned``)."""
    for f in range(F.shape[0]):
        a, b, d = F[f, 0], F[f, 1], F[f, 2]
        ok = not (skip[a] or skip[b] or skip[d])
        ok = ok and (q1[a] > thr or q1[b] > thr or q1[d] > thr)
        if cull:
            ok = ok and (c[a] > 0.0 or c[b] > 0.0 or c[d] > 0.0)
        cross = False
        if ok:
            for k in range(3):
                x, y = F[f, k], F[f, (k + 1) % 3]
                dd = T[x, 0] * T[y, 0] + T[x, 1] * T[y, 1] + T[x, 2] * T[y, 2]
                if e[x] * e[y] * (-1.0 if dd < 0.0 else 1.0) < 0.0:
                    cross = True
        out[f] = cross


def _kern_extract(V, F, Nf, e, Tg, q1, thr, skip, c, cull, max_test, fok):
    """The extraction of :meth:`ApparentRidgeSolver.lines` in one pass over the faces: the candidate test of
    :func:`_kern_candidates`, the crossings and segments of ``zero_crossings_unsigned`` (its compiled kernels'
    formulas), degenerate segments dropped, end point positions and strengths, the strength filter and
    (``max_test``) the test of :func:`_kern_maximum_test`.

    Returns the kept segments in face order, faces (s,), verts (s, 3), bary (s, 2, 3), positions (s, 2, 3)
    and strength (s, 2), and for every segment with both end points on mesh vertices (kept or not, in the
    same order) its output row (−1 if not kept) and its two vertices (smaller id first): the caller keeps one
    copy of a segment along a mesh edge, the first (``lines._dedupe_edge_segments``).

    ``fok``: the faces that pass the first conditions of the candidate test, from :func:`_kern_hot`, or an
    empty array to test them here.
    """
    m = F.shape[0]
    given = fok.shape[0] == m
    cand = np.empty(m, dtype=np.int64)
    cmask = np.empty(m, dtype=np.int64)
    nc = 0
    total = 0  # segments before the degenerate ones: one per face with two crossings, three with three
    for f in range(m):
        a, b, d = F[f, 0], F[f, 1], F[f, 2]
        if given:
            if not fok[f]:
                continue
        elif skip[a] or skip[b] or skip[d] or not (q1[a] > thr or q1[b] > thr or q1[d] > thr):
            continue
        elif cull and not (c[a] > 0.0 or c[b] > 0.0 or c[d] > 0.0):
            continue
        # per edge j = (F[f, j], F[f, j + 1]): the products of T·T and e e, summed in the two orders of the
        # candidate test, (p0 + p1) + p2, and of the crossings of zero_crossings_unsigned, (p0 + p2) + p1
        ta0, ta1, ta2 = Tg[a, 0], Tg[a, 1], Tg[a, 2]
        tb0, tb1, tb2 = Tg[b, 0], Tg[b, 1], Tg[b, 2]
        td0, td1, td2 = Tg[d, 0], Tg[d, 1], Tg[d, 2]
        ea, eb, ed = e[a], e[b], e[d]
        p0, p1, p2 = ta0 * tb0, ta1 * tb1, ta2 * tb2
        e0 = ea * eb
        x0 = e0 * (-1.0 if (p0 + p1) + p2 < 0.0 else 1.0) < 0.0
        y0 = e0 * (-1.0 if (p0 + p2) + p1 < 0 else 1.0) < 0
        p0, p1, p2 = tb0 * td0, tb1 * td1, tb2 * td2
        e1 = eb * ed
        x1 = e1 * (-1.0 if (p0 + p1) + p2 < 0.0 else 1.0) < 0.0
        y1 = e1 * (-1.0 if (p0 + p2) + p1 < 0 else 1.0) < 0
        p0, p1, p2 = td0 * ta0, td1 * ta1, td2 * ta2
        e2 = ed * ea
        x2 = e2 * (-1.0 if (p0 + p1) + p2 < 0.0 else 1.0) < 0.0
        y2 = e2 * (-1.0 if (p0 + p2) + p1 < 0 else 1.0) < 0
        cnt = y0 + y1 + y2
        if (x0 or x1 or x2) and cnt >= 2:
            cand[nc] = f
            cmask[nc] = y0 | (y1 << 1) | (y2 << 2)
            nc += 1
            total += 1 if cnt == 2 else 3
    faces = np.empty(total, dtype=np.int64)
    verts = np.empty((total, 3), dtype=np.int64)
    bary = np.empty((total, 2, 3))
    pos = np.empty((total, 2, 3))
    strength = np.empty((total, 2))
    al_row = np.empty(total, dtype=np.int64)
    al_v = np.empty((total, 2), dtype=np.int64)
    na = 0
    crs = np.zeros(3, dtype=np.bool_)
    lam = np.zeros(3)
    tmp = np.empty((3, 2, 3))
    n = 0
    for r in range(nc):
        f = cand[r]
        mask = cmask[r]
        for j in range(3):
            crs[j] = False
            lam[j] = 0.0
            if (mask >> j) & 1:
                p, q = F[f, j], F[f, (j + 1) % 3]
                lo, hi = (p, q) if p < q else (q, p)
                ea, eb = e[lo], e[hi]
                crs[j] = True
                t = abs(ea) / (abs(ea) + abs(eb))
                lam[j] = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        cnt = crs[0] + crs[1] + crs[2]
        ns = 0
        if cnt == 2:
            j0 = 0 if crs[0] else 1
            j1 = 2 if crs[2] else 1
            _edge_bary(F, f, lam, j0, tmp, 0, 0)
            _edge_bary(F, f, lam, j1, tmp, 0, 1)
            ns = 1
        else:
            for j in range(3):
                _edge_bary(F, f, lam, j, tmp, j, 0)
                for cc in range(3):
                    tmp[j, 1, cc] = 1.0 / 3.0
            ns = 3
        i0, i1, i2 = F[f, 0], F[f, 1], F[f, 2]
        for sg in range(ns):
            # degenerate: the same surface point at both ends (lines._drop_degenerate)
            same = True
            n0 = 0
            n1 = 0
            nzsame = True
            for cc in range(3):
                x0, x1 = tmp[sg, 0, cc], tmp[sg, 1, cc]
                same = same and x0 == x1
                n0 += x0 > 0
                n1 += x1 > 0
                nzsame = nzsame and (x0 > 0) == (x1 > 0)
            if same or (n0 == 1 and n1 == 1 and nzsame):
                continue
            smax = -np.inf
            for end in range(2):
                w0, w1, w2 = tmp[sg, end, 0], tmp[sg, end, 1], tmp[sg, end, 2]
                sv = (w0 * q1[i0] + w2 * q1[i2]) + w1 * q1[i1]
                strength[n, end] = sv
                smax = max(smax, sv)
            ok = smax > thr
            if ok:  # end points and positions of the segments that pass the strength filter
                for end in range(2):
                    w0, w1, w2 = tmp[sg, end, 0], tmp[sg, end, 1], tmp[sg, end, 2]
                    bary[n, end, 0], bary[n, end, 1], bary[n, end, 2] = w0, w1, w2
                    for j in range(3):
                        pos[n, end, j] = (w0 * V[i0, j] + w1 * V[i1, j]) + w2 * V[i2, j]
            if ok and max_test:  # _kern_maximum_test, with t = e P⁻¹ t1 at the face's vertices
                ax, ay, az = pos[n, 0, 0], pos[n, 0, 1], pos[n, 0, 2]
                dx, dy, dz = pos[n, 1, 0] - ax, pos[n, 1, 1] - ay, pos[n, 1, 2] - az
                nx, ny, nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
                px, py, pz = ny * dz - nz * dy, nz * dx - nx * dz, nx * dy - ny * dx
                tol = 1e-9 * ((dx * dx + dz * dz) + dy * dy)
                for k in range(3):
                    v = F[f, k]
                    sx, sy, sz = V[v, 0] - ax, V[v, 1] - ay, V[v, 2] - az
                    side = (sx * px + sz * pz) + sy * py
                    tx, ty, tz = e[v] * Tg[v, 0], e[v] * Tg[v, 1], e[v] * Tg[v, 2]
                    tp = (tx * px + tz * pz) + ty * py
                    if not (side * tp < 0 or abs(side) <= tol):
                        ok = False
            if n0 == 1 and n1 == 1:  # along a mesh edge: its two vertices
                va, vb = -1, -1
                for cc in range(3):
                    if tmp[sg, 0, cc] > 0:
                        va = F[f, cc]
                    if tmp[sg, 1, cc] > 0:
                        vb = F[f, cc]
                al_row[na] = n if ok else -1
                al_v[na, 0], al_v[na, 1] = min(va, vb), max(va, vb)
                na += 1
            if ok:
                faces[n] = f
                verts[n, 0], verts[n, 1], verts[n, 2] = i0, i1, i2
                n += 1
    return faces[:n], verts[:n], bary[:n], pos[:n], strength[:n], al_row[:na], al_v[:na]


def _edge_bary(F, f, lam, j, out, s, end):
    """Barycentric weights of the crossing on edge ``j`` of face ``f`` (``lines._edge_weights``)."""
    t = lam[j]
    if t < 1e-12:
        t = 0.0
    elif t > 1.0 - 1e-12:
        t = 1.0
    j1 = (j + 1) % 3
    for c in range(3):
        out[s, end, c] = 0.0
    if F[f, j] < F[f, j1]:
        out[s, end, j], out[s, end, j1] = 1.0 - t, t
    else:
        out[s, end, j], out[s, end, j1] = t, 1.0 - t


_COMPILED: dict[str, Any] = {}  # kernel name -> compiled dispatcher


def _jit(fn):
    """``numba.njit(cache=True)(fn)``, compiled once per process (numba is imported here, lazily); the
    helpers a kernel calls are compiled with it."""
    f = _COMPILED.get(fn.__name__)
    if f is None:
        from numba import njit

        if fn is _kern_extract:
            global _edge_bary
            if not hasattr(_edge_bary, "py_func"):
                _edge_bary = njit(cache=True, nogil=True, error_model="numpy")(_edge_bary)
        f = njit(cache=True, nogil=True, error_model="numpy")(fn)
        _COMPILED[fn.__name__] = f
    return f


# ------------------------------------------------------------------------------------------------------------
# helpers


def _vec3(x, name):
    return check_vec3(x, name=name)


def _view_args(view, camera):
    """``(unit view, None)`` for an orthographic view or ``(None, eye)`` for a perspective camera."""
    if camera is not None:
        return None, _vec3(camera, "camera")
    v = _vec3(view, "view")
    nv = float(np.linalg.norm(v))
    if not nv > 0:
        raise ValueError("view: the view direction must be non-zero")
    return v / nv, None


def _cross(a, b):
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


def _kern_maximum_test(V, Nf, faces, verts, pos, tvec, out):
    """:func:`_maximum_test` per segment, with the inner products summed as numpy's ``einsum`` sums them
    (``(p0 + p2) + p1``)."""
    for s in range(faces.shape[0]):
        f = faces[s]
        ax, ay, az = pos[s, 0, 0], pos[s, 0, 1], pos[s, 0, 2]
        dx, dy, dz = pos[s, 1, 0] - ax, pos[s, 1, 1] - ay, pos[s, 1, 2] - az
        nx, ny, nz = Nf[f, 0], Nf[f, 1], Nf[f, 2]
        px, py, pz = ny * dz - nz * dy, nz * dx - nx * dz, nx * dy - ny * dx
        tol = 1e-9 * ((dx * dx + dz * dz) + dy * dy)
        ok = True
        for k in range(3):
            v = verts[s, k]
            sx, sy, sz = V[v, 0] - ax, V[v, 1] - ay, V[v, 2] - az
            side = (sx * px + sz * pz) + sy * py
            tp = (tvec[v, 0] * px + tvec[v, 2] * pz) + tvec[v, 1] * py
            if not (side * tp < 0 or abs(side) <= tol):
                ok = False
        out[s] = ok


def _maximum_test(V, Nf, ls, tvec):
    """(k,) bool: segments across which ``t = D_{t1} q1 · P⁻¹ t1`` at every vertex of the face off the
    segment's line points towards the line (``q1`` increases towards it from both sides, docs/feature-lines.md §4.5).

    Compiled (:func:`_kern_maximum_test`) unless ``DiffGeo._kernels`` is off (the numpy reference below)."""
    if DiffGeo._kernels:
        out = np.empty(len(ls), dtype=bool)
        _jit(_kern_maximum_test)(
            np.ascontiguousarray(V), np.ascontiguousarray(Nf), ls.faces, ls.verts, ls.positions,
            np.ascontiguousarray(tvec), out,
        )  # fmt: skip
        return out
    f = ls.faces
    Pa, Pb = ls.positions[:, 0], ls.positions[:, 1]
    perp = _cross(Nf[f], Pb - Pa)
    tol = 1e-9 * np.einsum("ij,ij->i", Pb - Pa, Pb - Pa)
    ok = np.ones(len(ls), dtype=bool)
    for k in range(3):
        vk = ls.verts[:, k]
        side = np.einsum("ij,ij->i", V[vk] - Pa, perp)
        toward = side * np.einsum("ij,ij->i", tvec[vk], perp) < 0
        ok &= toward | (np.abs(side) <= tol)
    return ok


# ------------------------------------------------------------------------------------------------------------


class ApparentRidgeSolver:
    """Per-mesh state for apparent ridges from many views (convention 8).

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.

    Notes
    -----
    The view-independent data -- the curvature tensors of :class:`~meshlines.diffgeo.DiffGeo` (cached on the
    mesh), the Voronoi corner weights, the reference curvature ``q0`` of :func:`apparent_ridge_fields`,
    boundary masks, length scales and, on the first view, the view-independent factors of the gradient of
    ``φ`` per face corner (edge normals and the rotations to the vertex tangent planes, 168 bytes a face, up
    to 2²⁰ faces) --
    are computed once. Each view then costs compiled passes over the vertices (``q1``, ``φ``) and the faces
    (which faces can hold a segment), the tangents ``P⁻¹ t1`` and ``e`` at the vertices of those faces only,
    and one pass over the faces that extracts the segments (about 0.1 s for 10⁶ faces).
    :func:`apparent_ridges`, :func:`apparent_ridge_fields` and :func:`view_dependent_curvature` use the
    solver cached on the mesh (:meth:`of`).

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> s = dg.sphere(2.0, subdivisions=3)
    >>> solver = ApparentRidgeSolver(Mesh(s.V, s.F))
    >>> vc = solver.curvature(view=(0, 0, 1))
    >>> i = int(np.argmax(s.V[:, 2]))  # the point seen head-on: q1 = 1/R
    >>> round(float(vc.q1[i]), 3), solver.lines(view=(0, 0, 1)).n_polylines
    (0.5, 1)
    """

    def __init__(self, mesh: Mesh) -> None:
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        self.mesh = mesh
        self.geo = DiffGeo.of(mesh)
        # reference curvature of φ = 1/(q1 + q0): one over the largest distance of a vertex from the vertex
        # centroid (invariant under rigid motions, covariant under scaling)
        P = mesh.V[mesh.is_referenced]
        self.q0 = 1.0 / max(float(np.linalg.norm(P - P.mean(axis=0), axis=1).max()), 1e-300)
        self._boundary: dict[int, np.ndarray] = {}
        self._scales: dict[str, float] = {}
        self._tables: np.ndarray | None = None
        self._scratch: np.ndarray | None = None

    @classmethod
    def of(cls, mesh: Mesh) -> ApparentRidgeSolver:
        """The solver of ``mesh``, cached in ``mesh._cache``."""
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        s = mesh._cache.get("apparent_ridges.solver")
        if s is None:
            s = cls(mesh)
            mesh._cache["apparent_ridges.solver"] = s
        return s

    def __repr__(self):
        return f"ApparentRidgeSolver({self.mesh!r})"

    def curvature(
        self, *, view: ArrayLike = (0.0, 0.0, 1.0), camera: ArrayLike | None = None
    ) -> ViewDependentCurvature:
        """The :class:`ViewDependentCurvature` for one view, see :func:`view_dependent_curvature`."""
        v, eye = _view_args(view, camera)
        geo, n = self.geo, self.mesh.n_vertices
        u, w = geo.frames
        out = [np.empty(n), np.empty(n), np.empty((n, 3)), np.empty((n, 3)), np.empty(n), np.empty((n, 2, 2))]
        Vv = np.empty((n, 3))
        _jit(_kern_view_curvature)(
            geo.curvature_tensor,
            u,
            w,
            geo.normals,
            self.mesh.V,
            np.zeros(3) if v is None else v,
            np.zeros(3) if eye is None else eye,
            eye is not None,
            MIN_NDOTV,
            *out,
            Vv,
        )
        return ViewDependentCurvature(*out, Vv)  # type: ignore[call-arg]  # out: the first six fields

    def _lean_curvature(self, v, eye, thr, rings, cull):
        """The ``q1``, ``tangent`` and ``ndotv`` of :meth:`curvature` (the same numbers; the other fields are
        None), with ``φ = 1/(q1 + q0)`` and the unit tangents of the gradient route, for the extraction with
        the strength threshold ``thr``: the tangents are computed at the vertices of the faces it can use (the
        ``hot`` mask, :func:`_kern_hot`) and are zero elsewhere."""
        geo, n = self.geo, self.mesh.n_vertices
        u, w = geo.frames
        if self._scratch is None:
            self._scratch = np.empty((n, 7))
        q1, cth, phi = np.empty(n), np.empty(n), np.empty(n)
        _jit(_kern_view_q1)(
            geo.curvature_tensor, u, w, geo.normals, self.mesh.V, np.zeros(3) if v is None else v,
            np.zeros(3) if eye is None else eye, eye is not None, MIN_NDOTV, self.q0, q1, cth, phi,
            self._scratch,
        )  # fmt: skip
        if not np.all(np.isfinite(q1)):
            raise ValueError("values, directions: contain NaN or inf")
        hot, fok = np.empty(n, dtype=bool), np.empty(self.mesh.n_faces, dtype=bool)
        _jit(_kern_hot)(self.mesh.F, q1, thr, self._near_boundary(rings), cth, bool(cull), hot, fok)
        T, Tn = np.empty((n, 3)), np.empty((n, 3))
        _jit(_kern_view_tangent)(u, w, self._scratch, hot, T, Tn)
        return ViewDependentCurvature(q1, None, None, T, cth, None, None), phi, Tn, hot, fok

    def _gradient_tables(self):
        """:func:`_kern_gradient_tables` of the mesh, computed on the first view (168 bytes a face)."""
        if self._tables is None:
            m = self.mesh
            self._tables = _jit(_kern_gradient_tables)(m.V, m.F, m.face_normals, self.geo.normals)
        return self._tables

    def fields(
        self,
        *,
        view: ArrayLike = (0.0, 0.0, 1.0),
        camera: ArrayLike | None = None,
        derivative: str = "gradient",
    ) -> ApparentRidgeFields:
        """The :class:`ApparentRidgeFields` for one view, see :func:`apparent_ridge_fields`."""
        check_choice(derivative, _DERIVATIVES, name="derivative")
        vc = self.curvature(view=view, camera=camera)
        mesh = self.mesh
        phi = 1.0 / (vc.q1 + self.q0)
        # |P⁻¹ t1| ≥ 1 (the clamp only matters at unreferenced vertices, which have no frame)
        tn = np.maximum(np.linalg.norm(vc.tangent, axis=1), 1.0)
        G = np.empty(mesh.n_vertices)
        if derivative == "gradient":
            geo = self.geo
            _jit(_kern_gradient_derivative)(
                mesh.V, mesh.F, mesh.face_normals, mesh.face_areas, geo.normals, geo.corner_weights, phi,
                vc.tangent / tn[:, None], G,
            )  # fmt: skip
        else:
            _jit(_kern_difference_derivative)(mesh.V, mesh.F, phi, vc.t1, vc.view, G)
            G /= tn  # per unit of screen distance -> per unit of surface distance along P⁻¹ t1
        e = -G
        return ApparentRidgeFields(vc, e * tn * (vc.q1 + self.q0) ** 2, e)

    def _near_boundary(self, rings):
        if rings not in self._boundary:
            self._boundary[rings] = near_boundary(self.mesh, rings)
        return self._boundary[rings]

    def _length_scale(self, scale):
        key = scale if isinstance(scale, str) else None
        if key is None:
            return length_scale(self.mesh, scale)
        if key not in self._scales:
            self._scales[key] = length_scale(self.mesh, scale)
        return self._scales[key]

    def _extract(self, e, vc, T, rings, cull, maximum_test, meta, fok=None):
        """The segments of :meth:`lines` before the integral filter, by :func:`_kern_extract` (the numpy and
        per-step route in :meth:`lines` is the reference): the same segments, end points and order."""
        mesh = self.mesh
        if not (np.all(np.isfinite(e)) and np.all(np.isfinite(vc.tangent))):
            raise ValueError("values, directions: contain NaN or inf")
        faces, verts, bary, pos, strength, al_row, al_v = _jit(_kern_extract)(
            mesh.V, mesh.F, mesh.face_normals, e, vc.tangent, vc.q1, T, self._near_boundary(rings), vc.ndotv,
            bool(cull), bool(maximum_test), np.zeros(0, dtype=bool) if fok is None else fok,
        )  # fmt: skip
        if al_row.size:  # one copy of a segment along a mesh edge, the first (lines._dedupe_edge_segments)
            _, first = np.unique(al_v, axis=0, return_index=True)
            dup = np.ones(al_row.size, dtype=bool)
            dup[first] = False
            drop = al_row[dup & (al_row >= 0)]
            if drop.size:
                keep = np.ones(faces.size, dtype=bool)
                keep[drop] = False
                sel = np.flatnonzero(keep)
                faces, verts, bary, pos, strength = faces[sel], verts[sel], bary[sel], pos[sel], strength[sel]
        return LineSet._checked(
            faces, verts, bary, pos, strength, np.zeros(faces.size, dtype=np.int64), (_LABEL,),
            mesh.n_vertices, mesh.n_faces, meta,
        )  # fmt: skip

    def lines(
        self,
        *,
        view: ArrayLike = (0.0, 0.0, 1.0),
        camera: ArrayLike | None = None,
        threshold: float = 5.0,
        scale: str | float = "bbox",
        min_integral: float = 1.0,
        derivative: str = "gradient",
        maximum_test: bool = True,
        cull_backfaces: bool = False,
        boundary_rings: int = 2,
    ) -> LineSet:
        """Apparent ridges for one view, see :func:`apparent_ridges` (same parameters)."""
        mesh = self.mesh
        v, eye = _view_args(view, camera)
        thr = check_in_range(threshold, 0.0, None, name="threshold")
        tint = check_in_range(min_integral, 0.0, None, name="min_integral")
        check_choice(derivative, _DERIVATIVES, name="derivative")
        rings = check_int(boundary_rings, name="boundary_rings", minimum=-1)
        for name, flag in (("maximum_test", maximum_test), ("cull_backfaces", cull_backfaces)):
            if not isinstance(flag, (bool, np.bool_)):
                raise TypeError(f"{name}: expected a bool, got {type(flag).__name__}")
        if not (isinstance(scale, str) or (isinstance(scale, numbers.Real) and not isinstance(scale, bool))):
            raise TypeError(f"scale: expected a string or a positive number, got {type(scale).__name__}")
        L = self._length_scale(scale)
        T = thr / L
        if DiffGeo._kernels and derivative == "gradient":  # only q1, P⁻¹ t1, n·v and e are needed
            vc, phi, Tn, hot, fok = self._lean_curvature(v, eye, T, rings, cull_backfaces)
            e_fast = np.empty(mesh.n_vertices)
            if mesh.n_faces <= _TABLE_MAX_FACES:
                _jit(_kern_e_tables)(
                    mesh.F, mesh.face_normals, mesh.face_areas, self._gradient_tables(), self.geo.corner_weights,
                    phi, Tn, hot, e_fast,
                )  # fmt: skip
            else:
                _jit(_kern_e_inline)(
                    mesh.V, mesh.F, mesh.face_normals, mesh.face_areas, self.geo.normals, self.geo.corner_weights,
                    phi, Tn, hot, e_fast,
                )  # fmt: skip
        else:
            e_fast, fok = None, None
            fld = self.fields(view=view, camera=camera, derivative=derivative)
            vc = fld.curvature
        params = {
            "view": None if v is None else v.tolist(),
            "camera": None if eye is None else eye.tolist(),
            "threshold": thr,
            "scale": scale if isinstance(scale, str) else float(scale),
            "min_integral": tint,
            "derivative": derivative,
            "maximum_test": bool(maximum_test),
            "cull_backfaces": bool(cull_backfaces),
            "boundary_rings": rings,
        }
        meta = {"method": "apparent_ridges", "params": params, "length_scale": L}
        # an exact zero (a vertex on a symmetry line of the mesh) counts as positive along the stored
        # direction, so that the line passes through the vertex instead of breaking there
        e = e_fast if e_fast is not None else np.where(fld.e == 0.0, 1e-150, fld.e)
        if DiffGeo._kernels:
            ls = self._extract(e, vc, T, rings, cull_backfaces, maximum_test, meta, fok)
            if tint > 0 and len(ls):
                ls = ls.filter_integral(tint)
            return ls if len(ls) else LineSet.empty(mesh, (_LABEL,), meta=meta)
        cand = np.empty(mesh.n_faces, dtype=bool)
        _jit(_kern_candidates)(
            mesh.F, e, vc.tangent, vc.q1, T, self._near_boundary(rings), vc.ndotv, bool(cull_backfaces),
            cand,
        )  # fmt: skip
        ls = zero_crossings_unsigned(mesh, e, vc.tangent, faces=cand, strength=vc.q1, label=_LABEL, meta=meta)
        if len(ls):
            keep = ls.strength.max(axis=1) > T
            if maximum_test:
                keep &= _maximum_test(mesh.V, mesh.face_normals, ls, e[:, None] * vc.tangent)
            ls = ls.subset(keep)
        if tint > 0 and len(ls):
            ls = ls.filter_integral(tint)
        return ls if len(ls) else LineSet.empty(mesh, (_LABEL,), meta=meta)


# ------------------------------------------------------------------------------------------------------------
# public functions


def view_dependent_curvature(
    mesh: Mesh, *, view: ArrayLike = (0.0, 0.0, 1.0), camera: ArrayLike | None = None
) -> ViewDependentCurvature:
    """The view-dependent shape operator ``Q = S P⁻¹`` per vertex, its largest singular value ``q1`` and the
    screen direction ``t1`` that attains it (docs/feature-lines.md §4.5).

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: direction towards the viewer (default ``(0, 0, 1)``; normalised). Ignored when
        ``camera`` is given.
    camera : (3,) array_like of float, optional
        Perspective camera position; each vertex uses its own view vector ``v_i = (c − p_i)/|c − p_i|``.

    Returns
    -------
    ViewDependentCurvature
        ``q1, q2`` (n,), ``t1, tangent`` (n, 3), ``ndotv`` (n,), ``Q`` (n, 2, 2) and ``view`` (n, 3).

    Notes
    -----
    ``P`` is the orthographic projection of the tangent plane onto the screen plane (perpendicular to ``v``)
    and ``S = dn`` the shape operator of :class:`~meshlines.diffgeo.DiffGeo` (positive on convex parts with
    outward normals). ``P⁻¹`` lifts a screen vector ``s`` to the tangent vector that projects onto it,
    ``P⁻¹ s = s − (⟨s, n⟩ / ⟨v, n⟩) v``, so ``Q s = dn(P⁻¹ s)`` is the change of the normal per unit of screen
    distance, ``q1 = max_{|s|=1} |Q s|`` is Judd et al.'s maximum view-dependent curvature, ``t1`` the
    maximiser and ``q2`` the minimum.

    Identifying the screen with the tangent plane by the rotation about ``n × ŵ`` (``ŵ`` the unit projected
    view vector, ``w = v − ⟨n, v⟩ n``), ``P = I + (cos θ − 1) ŵŵᵀ`` and
    ``P⁻¹ = I + (sec θ − 1) ŵŵᵀ = I + w wᵀ / (|cos θ| (1 + |cos θ|))`` (the last form has no ``1/sin θ``).
    ``q1²`` is the largest eigenvalue of the symmetric 2×2 matrix ``QᵀQ``, found in closed form, and ``t1`` its
    eigenvector; ``q2 = |det Q| / q1 = |κ1 κ2| / (|cos θ| q1)``. rtsc's ``q1`` is this ``q1²``.

    Consequences: ``Q`` depends on ``v`` only through ``|cos θ|`` and ``ŵ`` up to sign, so a view and its
    opposite give the same values; in the frontal limit ``v = n`` it is the shape operator itself (``q1 =
    max(|κ1|, |κ2|)``, ``t1`` the dominant principal direction); on a sphere of radius R, ``q1 = 1/(R |cos θ|)``
    along the screen image of ``ŵ`` and ``q2 = 1/R``. ``|cos θ|`` is clamped to :data:`MIN_NDOTV` so the
    values stay finite on the contour. A perspective camera is treated as locally orthographic with the
    per-vertex view vector (as rtsc does).

    References
    ----------
    .. [1] T. Judd, F. Durand, E. Adelson, "Apparent ridges for line drawing", ACM Trans. Graph. 26(3)
       (SIGGRAPH 2007), doi:10.1145/1276377.1276401.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> s = dg.sphere(2.0, subdivisions=4)
    >>> vc = view_dependent_curvature(Mesh(s.V, s.F), view=(0, 0, 1))
    >>> i = int(np.argmin(np.abs(s.V[:, 2] - 1.0)))  # a point at height z = R cos θ ≈ 1, cos θ ≈ 1/2
    >>> cos_t = s.V[i, 2] / 2.0
    >>> bool(abs(vc.q1[i] * 2.0 * cos_t - 1) < 0.01), bool(abs(vc.q2[i] * 2.0 - 1) < 0.01)
    (True, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return ApparentRidgeSolver.of(mesh).curvature(view=view, camera=camera)


def apparent_ridge_fields(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    derivative: str = "gradient",
) -> ApparentRidgeFields:
    """The view-dependent curvature and its screen-space derivative ``D_{t1} q1`` per vertex.

    Parameters
    ----------
    mesh : Mesh
        Triangle mesh with outward (consistently oriented) faces.
    view, camera : (3,) array_like of float, optional
        Orthographic direction towards the viewer or perspective eye, as in :func:`view_dependent_curvature`.
    derivative : {'gradient', 'difference'}, optional
        How the derivative is computed (see Notes). Default ``"gradient"``.

    Returns
    -------
    ApparentRidgeFields

    Notes
    -----
    ``D_{t1} q1`` is the derivative of ``q1`` per unit of screen distance along ``t1``, that is the surface
    derivative along ``T = P⁻¹ t1`` (docs/feature-lines.md §4.5). Near the contour both factors blow up: ``q1 ~ 1/|cos
    θ|`` and
    ``|T| ~ 1/|cos θ|``, which linear interpolation and differences resolve badly. Apparent ridges only need
    the zeros and signs of ``D_{t1} q1``, so the differentiated field is ``φ = 1/(q1 + q0)``, along the unit
    tangent ``T̂ = T/|T|``. ``q0`` is one over the largest distance of a vertex from the vertex centroid (so
    ``φ`` is finite on flat parts, and it is the view-dependent radius of curvature where ``q1 ≫ q0``).

    * ``e = −⟨∇φ, T̂⟩ = D_{t1} q1 / (|T| (q1 + q0)²)`` has the sign of ``D_{t1} q1`` (``φ`` decreases with
      ``q1``), is bounded, and ``φ ≈ |cos θ| / |S ŵ|`` is a tent with its ridge on the contour, whose averaged
      vertex gradients change sign across the contour close to where ``cos θ = 0``. ``Dt1q1`` is recovered
      as ``e |T| (q1 + q0)²``.

    The gradient of the per-vertex ``φ`` is taken in one of two ways:

    * ``"gradient"`` (default): the Voronoi-weighted average of the face gradients, each rotated into the
      vertex tangent plane (docs/feature-lines.md §3.4, ``DiffGeo.face_to_vertex(DiffGeo.face_gradient(φ))``), dotted
      with
      ``T̂``.
    * ``"difference"`` (after rtsc's ``compute_Dt1q1``): the plane through ``p_i`` spanned by ``v_i`` and
      ``t1`` holds the surface points that project onto the screen line through ``p_i`` along ``t1``. In each
      face around ``i`` it is intersected with the edge opposite ``i`` (at ``X``; zero counts as positive, so a
      neighbour on the plane counts once) and ``φ(X)`` interpolated linearly. With the mean forward (``d > 0``)
      and backward (``d < 0``) screen offsets ``d = ⟨X − p_i, t1⟩`` and differences ``Δ = φ(X) − φ_i``, the
      screen derivative is that of the parabola through both, ``(Δ₊ d₋² − Δ₋ d₊²) / (d₊ d₋ (d₋ − d₊))``, or
      the one-sided quotient where only one side exists; dividing by ``|T|`` makes it ``⟨∇φ, T̂⟩``. rtsc steps
      along the tangent ``t1`` itself and divides by ``|cos θ|``, which measures screen distance exactly only
      for ``t1 ∥ ŵ``. At the contour the screen line folds (both neighbours project to the same side), so this
      route is one-sided there.

    Measured on jittered spheres, ellipsoids and a cylinder, the gradient route puts the sphere's line within
    0.25 edge lengths of the contour in one piece, the difference route within 0.6 (sometimes in pieces); with
    ``q1`` itself (rtsc's field) instead of ``φ`` the line broke into up to 40 pieces and strayed up to 1.7
    edge lengths.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> fld = apparent_ridge_fields(Mesh(s.V, s.F), view=(0, 0, 1))
    >>> # q1 = 1/|z| grows towards the contour z = 0, so D_{t1} q1 · P⁻¹ t1 points down on the upper half
    >>> tvec = fld.Dt1q1[:, None] * fld.curvature.tangent
    >>> band = np.abs(s.V[:, 2] - 0.5) < 0.3
    >>> bool(np.all(tvec[band, 2] < 0))
    True
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return ApparentRidgeSolver.of(mesh).fields(view=view, camera=camera, derivative=derivative)


def apparent_ridges(
    mesh: Mesh,
    *,
    view: ArrayLike = (0.0, 0.0, 1.0),
    camera: ArrayLike | None = None,
    threshold: float = 5.0,
    scale: str | float = "bbox",
    min_integral: float = 1.0,
    derivative: str = "gradient",
    maximum_test: bool = True,
    cull_backfaces: bool = False,
    boundary_rings: int = 2,
    preset: str | None = None,
) -> LineSet:
    """Apparent ridges of ``mesh`` for a view: ``D_{t1} q1 = 0`` where ``q1`` is a maximum across the line.

    Parameters
    ----------
    mesh : Mesh
        Smooth enough triangle mesh with outward (consistently oriented) faces.
    view : (3,) array_like of float, optional
        Orthographic camera: direction towards the viewer (default ``(0, 0, 1)``). Ignored when ``camera`` is
        given.
    camera : (3,) array_like of float, optional
        Perspective camera position.
    threshold : float, optional
        Strength filter on the view-dependent curvature (docs/feature-lines.md §4.5): faces whose three vertices have
        ``q1 ≤ threshold / L`` are skipped, and segments with ``q1 ≤ threshold / L`` at both end points are
        dropped (default 5; 0 keeps all). ``q1`` is a curvature, hence the division by the length ``L``. With
        the default bounding-box scale a sphere has ``q1 L = 2√3 / |cos θ| ≥ 3.46``, so 5 keeps the contour
        band ``|cos θ| < 0.69`` and removes the noise where the sphere is seen head-on.
    scale : {'bbox', 'edge', 'feature_size'} or float, optional
        The length ``L``, see :func:`meshlines.lines.length_scale` (default the bounding-box diagonal). rtsc's
        default ``q1² > 0.1 / feature_size²`` is ``threshold=0.316, scale="feature_size"``.
    min_integral : float, optional
        Line-integral filter (docs/feature-lines.md §3.6): a polyline is kept iff ``∫ q1 ds ≥ min_integral`` (default
        1; 0 keeps
        everything, as rtsc). The integral is dimensionless; 1 keeps lines at least as long as their
        view-dependent radius of curvature and removes the short fragments that noise in the third-order
        field leaves on irregular meshes.
    derivative : {'gradient', 'difference'}, optional
        How ``D_{t1} q1`` is computed, see :func:`apparent_ridge_fields`.
    maximum_test : bool, optional
        Keep only segments across which ``q1`` is a maximum (default True); False also keeps the minima.
    cull_backfaces : bool, optional
        Skip faces with ``n·v ≤ 0`` at all three vertices (default False, as in rtsc: the lines through the
        contour need faces that are just back-facing).
    boundary_rings : int, optional
        Skip faces with a vertex within this many edge hops of the mesh boundary (default 2), where the
        third-order field is unreliable (:func:`~meshlines.lines.near_boundary`); −1 keeps all.
    preset : {None, 'rtsc'}, optional
        ``"rtsc"``: rtsc 1.6's filtering, replacing the parameters above
        (:data:`~meshlines.methods.lines_presets.RTSC`): ``threshold=√0.1, scale="rtsc"`` is
        ``draw_face_app_ridges``' rejection of faces and segments with rtsc's ``q1 ≤ ar_thresh /
        feature_size²`` (``ar_thresh = 0.1``; rtsc's ``q1`` is the square of this ``q1``), with rtsc's
        sampled feature size; ``min_integral=0`` (rtsc has no line integral), ``cull_backfaces=False`` (rtsc's
        culling is compiled out), ``boundary_rings=-1``. The defaults draw 1.4–1.6 times less length than rtsc
        on scans: the bounding-box threshold and the integral filter remove the short fragments that noise
        leaves. Default None.

    Returns
    -------
    LineSet
        Label ``"apparent_ridge"``; strength ``q1`` interpolated to the end points.

    Notes
    -----
    Definition (Judd et al. 2007, docs/feature-lines.md §4.5): apparent ridges are the points where ``D_{t1} q1 = 0``
    and
    ``D_{t1} D_{t1} q1 < 0``, with ``q1`` and ``t1`` from :func:`view_dependent_curvature` and derivatives per
    unit of screen distance (:func:`apparent_ridge_fields`). Judd et al. draw ridges and valleys alike (``q1 ≥
    0`` has no sign), so there is one label.

    Discretisation: with the bounded field ``e`` of :func:`apparent_ridge_fields` (the sign of ``D_{t1} q1``),
    ``t_i = e_i P⁻¹ t1 (i)`` does not depend on the sign of ``t1``. An edge has a crossing iff
    ``t_a · t_b < 0``, placed by ``|e|`` weighting (:func:`~meshlines.lines.zero_crossings_unsigned`; three
    crossings are joined at the centroid; an exact ``e = 0`` counts as positive). The maximum test keeps a
    segment iff the ``t`` of every vertex of its face off the segment's line points towards the line, i.e.
    ``q1`` increases towards it from both sides (rtsc's test with ``perp = N_f × (P_a − P_b)``, written for any
    vertex order). Then the strength and integral filters.

    ``q1`` is even in the view vector, so ``view`` and ``−view`` give the same lines; on a sphere ``q1 =
    1/(R |cos θ|)`` increases monotonically towards the contour, so the apparent ridges are the contour. In
    the frontal limit they become the ridges and valleys of ``|κ1|``. View-dependent and third order.

    References
    ----------
    .. [1] T. Judd, F. Durand, E. Adelson, "Apparent ridges for line drawing", ACM Trans. Graph. 26(3)
       (SIGGRAPH 2007), doi:10.1145/1276377.1276401.

    Examples
    --------
    >>> import meshlines.datasets_gen as dg
    >>> s = dg.sphere(1.0, subdivisions=4)
    >>> m = Mesh(s.V, s.F)
    >>> ls = apparent_ridges(m, view=(0, 0, 1))  # the contour: the equator z = 0
    >>> ls.n_polylines, bool(np.abs(ls.positions[..., 2]).max() < m.mean_edge_length)
    (1, True)
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    kw = preset_params(
        "apparent_ridges",
        preset,
        {
            "threshold": threshold,
            "scale": scale,
            "min_integral": min_integral,
            "derivative": derivative,
            "maximum_test": maximum_test,
            "cull_backfaces": cull_backfaces,
            "boundary_rings": boundary_rings,
        },
    )
    ls = ApparentRidgeSolver.of(mesh).lines(view=view, camera=camera, **kw)
    ls.meta.setdefault("params", {})["preset"] = preset
    return ls


class ApparentRidges(_Entry):
    """Registry entry ``apparent_ridges`` (:func:`apparent_ridges`)."""

    name = "apparent_ridges"
    role = "lines"
    description = "Apparent ridges: maxima of the view-dependent curvature q1 along t1 (Judd et al. 2007)"
    parameters = {"threshold": [1.0, 5.0, 20.0]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "threshold": 5.0,
        "scale": "bbox",
        "min_integral": 1.0,
        "derivative": "gradient",
        "maximum_test": True,
        "cull_backfaces": False,
        "boundary_rings": 2,
        "preset": None,
    }

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        return apparent_ridges(mesh, **self.check_params(params))
