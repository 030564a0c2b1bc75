"""Compiled strip shortest path with vertex releases (numba), for ``straighten="sleeve"``.

:func:`meshlines.sleeve.strip_shortest_path` is the readable single pass: develop the strip, run the funnel.
The shortest path through a strip can only bend at strip vertices; where it wraps around a vertex v whose
angle on the *other* side of the path is below π, going round the other side is shorter. :func:`geodesic_run`
repeats, all in compiled code: funnel; at every such bend replace the portals of the wedge around v (the
spokes of v inside the strip) by the spokes of the other side, which puts the other fan of v into the strip
(the extrinsic counterpart of the wedge flip of Sharp & Crane's edge-flip geodesics); until no bend can be
released, or until three rounds in a row no longer shorten the path (the strip with the shortest path seen
is returned). The result is locally shortest within the mesh, except at bends next to the two anchors.
``boundary`` (per-vertex flags) is kept in the signature for the callers; a bend at a boundary vertex is
released when the other side of the path at that vertex is surface.

Each round costs one pass over the portals; a curve far from the geodesic needs as many rounds as there are
vertex layers between the two, which in Python dominated the straightening (about 300 passes of 10 ms for a
191-point path on a 99k-face mesh).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = ["geodesic_run", "vertex_angle_sums"]

_EPS_S = 1e-6  # as meshlines.sleeve
_EPS_THETA = 1e-6  # as the smoothing method's admissibility margin below π

_jit = nb.njit(cache=True)

# status codes of geodesic_run
OK, NOT_A_STRIP, DEGENERATE, OUTSIDE = 0, 1, 2, 3


def vertex_angle_sums(mesh):
    """θ_v, the sum of the corner angles at each vertex."""
    return np.bincount(mesh.F.ravel(), weights=mesh.corner_angles.ravel(), minlength=mesh.n_vertices)


@_jit
def _edge_id(ukey, nv, a, b):
    """Row of the edge (a, b) in the mesh's sorted edge keys ``a·nv + b`` (a < b), or -1."""
    if a > b:
        a, b = b, a
    key = a * nv + b
    lo = np.searchsorted(ukey, key)
    if lo < ukey.shape[0] and ukey[lo] == key:
        return lo
    return -1


@_jit
def _third(F, f, u, w):
    for k in range(3):
        v = F[f, k]
        if v != u and v != w:
            return v
    return -1


@_jit
def _has(F, f, v):
    return F[f, 0] == v or F[f, 1] == v or F[f, 2] == v


@_jit
def _in_point(F, EF, ukey, nv, kind, pa, pb, f):
    """Face f is one of the faces of the anchor point (vertex pa, or edge pa-pb)."""
    if kind == 0:
        return _has(F, f, pa)
    e = _edge_id(ukey, nv, pa, pb)
    return e >= 0 and (EF[e, 0] == f or EF[e, 1] == f)


@_jit
def _strip_faces(F, EF, ukey, nv, P, m, ak, aa, ab, bk, ba, bb, faces):
    """meshlines.sleeve.strip_faces on the portals P[:m]; False if they do not form a strip."""
    if m == 0:
        return False
    for i in range(m):
        e = _edge_id(ukey, nv, P[i, 0], P[i, 1])
        if e < 0 or EF[e, 0] < 0 or EF[e, 1] < 0:
            return False
    for i in range(1, m):
        e1 = _edge_id(ukey, nv, P[i - 1, 0], P[i - 1, 1])
        e2 = _edge_id(ukey, nv, P[i, 0], P[i, 1])
        c = -1
        count = 0
        for s in range(2):
            for t in range(2):
                if EF[e1, s] == EF[e2, t]:
                    c = EF[e1, s]
                    count += 1
        if count != 1:
            return False
        faces[i] = c
    e0 = _edge_id(ukey, nv, P[0, 0], P[0, 1])
    el = _edge_id(ukey, nv, P[m - 1, 0], P[m - 1, 1])
    if m == 1:
        f0, f1 = min(EF[e0, 0], EF[e0, 1]), max(EF[e0, 0], EF[e0, 1])
        if _in_point(F, EF, ukey, nv, ak, aa, ab, f0) and _in_point(F, EF, ukey, nv, bk, ba, bb, f1):
            faces[0], faces[1] = f0, f1
        elif _in_point(F, EF, ukey, nv, ak, aa, ab, f1) and _in_point(F, EF, ukey, nv, bk, ba, bb, f0):
            faces[0], faces[1] = f1, f0
        else:
            return False
    else:
        faces[0] = EF[e0, 1] if EF[e0, 0] == faces[1] else EF[e0, 0]
        faces[m] = EF[el, 1] if EF[el, 0] == faces[m - 1] else EF[el, 0]
        if faces[0] == faces[1] or faces[m] == faces[m - 1]:
            return False
    if not _in_point(F, EF, ukey, nv, ak, aa, ab, faces[0]):
        return False
    if not _in_point(F, EF, ukey, nv, bk, ba, bb, faces[m]):
        return False
    for i in range(m):
        if faces[i] == faces[i + 1]:
            return False
    return True


@_jit
def _dist(V, u, w):
    dx = V[u, 0] - V[w, 0]
    dy = V[u, 1] - V[w, 1]
    dz = V[u, 2] - V[w, 2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)


@_jit
def _place(px, py, qx, qy, dp, dq, ox, oy):
    """The point at distances dp from P and dq from Q on the side of line PQ opposite to O."""
    ex, ey = qx - px, qy - py
    L = math.hypot(ex, ey)
    x = (dp * dp - dq * dq + L * L) / (2 * L)
    y = math.sqrt(max(dp * dp - x * x, 0.0))
    ux, uy = ex / L, ey / L
    side = (ox - px) * (-uy) + (oy - py) * ux
    if side > 0:
        y = -y
    return px + x * ux - y * uy, py + x * uy + y * ux


@_jit
def _unfold(V, F, P, m, faces, XY, LV, RV, LX, RX):
    """Develop the strip: XY[i] = 2D coordinates of the three vertices of faces[i] (in F's order);
    per portal its left/right vertex and 2D point (walking forward)."""
    u0, w0 = P[0, 0], P[0, 1]
    pos_v = np.empty(3, np.int64)
    pos = np.empty((3, 2))
    pos_v[0], pos_v[1] = u0, w0
    pos[0, 0], pos[0, 1] = 0.0, 0.0
    pos[1, 0], pos[1, 1] = _dist(V, u0, w0), 0.0
    c0 = _third(F, faces[0], u0, w0)
    pos_v[2] = c0
    pos[2, 0], pos[2, 1] = _place(0.0, 0.0, pos[1, 0], 0.0, _dist(V, c0, u0), _dist(V, c0, w0), 0.0, -1.0)
    for i in range(m + 1):
        f = faces[i]
        for k in range(3):
            v = F[f, k]
            for t in range(3):
                if pos_v[t] == v:
                    XY[i, k, 0] = pos[t, 0]
                    XY[i, k, 1] = pos[t, 1]
        if i == m:
            break
        u, w = P[i, 0], P[i, 1]
        behind = _third(F, f, u, w)
        Ux = Uy = Wx = Wy = Ox = Oy = 0.0
        for t in range(3):
            if pos_v[t] == u:
                Ux, Uy = pos[t, 0], pos[t, 1]
            elif pos_v[t] == w:
                Wx, Wy = pos[t, 0], pos[t, 1]
            elif pos_v[t] == behind:
                Ox, Oy = pos[t, 0], pos[t, 1]
        if (Wx - Ux) * (Oy - Uy) - (Wy - Uy) * (Ox - Ux) < 0:
            LV[i], RV[i] = u, w
            LX[i, 0], LX[i, 1], RX[i, 0], RX[i, 1] = Ux, Uy, Wx, Wy
        else:
            LV[i], RV[i] = w, u
            LX[i, 0], LX[i, 1], RX[i, 0], RX[i, 1] = Wx, Wy, Ux, Uy
        ahead = _third(F, faces[i + 1], u, w)
        ax, ay = _place(Ux, Uy, Wx, Wy, _dist(V, ahead, u), _dist(V, ahead, w), Ox, Oy)
        pos_v[0], pos_v[1], pos_v[2] = u, w, ahead
        pos[0, 0], pos[0, 1] = Ux, Uy
        pos[1, 0], pos[1, 1] = Wx, Wy
        pos[2, 0], pos[2, 1] = ax, ay


@_jit
def _anchor_xy(F, XY, i, f, kind, pa, pb, s):
    """2D image of an anchor point (vertex pa, or (1 - s)·pa + s·pb) in strip face i (= face f)."""
    ax = ay = bx = by = 0.0
    for k in range(3):
        if F[f, k] == pa:
            ax, ay = XY[i, k, 0], XY[i, k, 1]
        if kind == 1 and F[f, k] == pb:
            bx, by = XY[i, k, 0], XY[i, k, 1]
    if kind == 0:
        return ax, ay
    return 0.0 + (1.0 - s) * ax + s * bx, 0.0 + (1.0 - s) * ay + s * by


@_jit
def _cross(ox, oy, px, py, qx, qy):
    return (px - ox) * (qy - oy) - (py - oy) * (qx - ox)


@_jit
def _funnel(Ax, Ay, Bx, By, m, LV, RV, LX, RX, bend_i, bend_v, bend_x):
    """meshlines.sleeve.funnel; returns the number of bends (portal index, vertex, 2D point)."""
    nb_ = 0
    apx, apy, api, apv = Ax, Ay, -1, -1
    lx, ly, li, lv_ = Ax, Ay, -1, -1
    rx, ry, ri, rv_ = Ax, Ay, -1, -1
    i = 0
    guard = 0
    while i <= m:
        guard += 1
        if guard > 8 * (m + 2) * (m + 2):
            return -1
        if i < m:
            Lv, Lx, Ly = LV[i], LX[i, 0], LX[i, 1]
            Rv, Rx, Ry = RV[i], RX[i, 0], RX[i, 1]
        else:
            Lv, Lx, Ly = -1, Bx, By
            Rv, Rx, Ry = -1, Bx, By
        left_empty = li == api or (apv >= 0 and lv_ == apv)
        right_empty = ri == api or (apv >= 0 and rv_ == apv)
        # an end point that is the apex vertex itself (the strip fans round the apex) constrains nothing
        r_at_apex = apv >= 0 and Rv == apv
        l_at_apex = apv >= 0 and Lv == apv
        if not r_at_apex and (right_empty or _cross(apx, apy, rx, ry, Rx, Ry) >= 0):
            if left_empty or _cross(apx, apy, lx, ly, Rx, Ry) < 0:
                rx, ry, ri, rv_ = Rx, Ry, i, Rv
            else:
                bend_i[nb_], bend_v[nb_], bend_x[nb_, 0], bend_x[nb_, 1] = li, lv_, lx, ly
                nb_ += 1
                apx, apy, api, apv = lx, ly, li, lv_
                rx, ry, ri, rv_ = lx, ly, li, lv_
                i = api + 1
                continue
            right_empty = ri == api or (apv >= 0 and rv_ == apv)
        if not l_at_apex and (left_empty or _cross(apx, apy, lx, ly, Lx, Ly) <= 0):
            if right_empty or _cross(apx, apy, rx, ry, Lx, Ly) > 0:
                lx, ly, li, lv_ = Lx, Ly, i, Lv
            else:
                bend_i[nb_], bend_v[nb_], bend_x[nb_, 0], bend_x[nb_, 1] = ri, rv_, rx, ry
                nb_ += 1
                apx, apy, api, apv = rx, ry, ri, rv_
                lx, ly, li, lv_ = rx, ry, ri, rv_
                i = api + 1
                continue
        i += 1
    k = 0
    for t in range(nb_):
        if bend_i[t] < m:
            bend_i[k], bend_v[k], bend_x[k, 0], bend_x[k, 1] = (
                bend_i[t],
                bend_v[t],
                bend_x[t, 0],
                bend_x[t, 1],
            )
            k += 1
    return k


@_jit
def _vxy(F, XY, i, f, v):
    for k in range(3):
        if F[f, k] == v:
            return XY[i, k, 0], XY[i, k, 1]
    return np.nan, np.nan


@_jit
def _angle(ux, uy, vx, vy):
    return abs(math.atan2(ux * vy - uy * vx, ux * vx + uy * vy))


@_jit
def _corner(F, CA, f, v):
    for k in range(3):
        if F[f, k] == v:
            return CA[f, k]
    return 0.0


@_jit
def _crossings(m, nb_, bend_i, bend_v, bend_x, Ax, Ay, Bx, By, LV, RV, LX, RX):
    """Per portal the point where the funnel path crosses it: (ok, kind, a, b, s); kind 0 = vertex a, 1 = edge
    a < b at parameter s from a. Not ok for a degenerate (parallel) crossing."""
    nc = nb_ + 2
    ci = np.empty(nc, np.int64)
    cv = np.empty(nc, np.int64)
    cx = np.empty((nc, 2))
    ci[0], cv[0], cx[0, 0], cx[0, 1] = -1, -1, Ax, Ay
    for t in range(nb_):
        ci[t + 1], cv[t + 1], cx[t + 1, 0], cx[t + 1, 1] = bend_i[t], bend_v[t], bend_x[t, 0], bend_x[t, 1]
    ci[nc - 1], cv[nc - 1], cx[nc - 1, 0], cx[nc - 1, 1] = m, -1, Bx, By
    ck = np.empty(m, np.int64)
    ca = np.empty(m, np.int64)
    cb = np.empty(m, np.int64)
    cs = np.empty(m)
    k = 0
    for i in range(m):
        while k + 1 < nc - 1 and ci[k + 1] < i:
            k += 1
        lv, rv = LV[i], RV[i]
        on = -1
        for c in (k, k + 1):
            if cv[c] >= 0 and (cv[c] == lv or cv[c] == rv):
                on = cv[c]
        s = 0.0
        if on < 0:
            sx, sy, ex_, ey_ = cx[k, 0], cx[k, 1], cx[k + 1, 0], cx[k + 1, 1]
            dx, dy = ex_ - sx, ey_ - sy
            Lx, Ly, Rx, Ry = LX[i, 0], LX[i, 1], RX[i, 0], RX[i, 1]
            gx, gy = Rx - Lx, Ry - Ly
            den = dx * gy - dy * gx
            if den == 0.0:
                return False, ck, ca, cb, cs
            s = ((Lx - sx) * dy - (Ly - sy) * dx) / den
            s = min(max(s, 0.0), 1.0)
            if s <= _EPS_S:
                on = lv
            elif s >= 1 - _EPS_S:
                on = rv
        if on >= 0:
            ck[i], ca[i], cb[i], cs[i] = 0, on, -1, 0.0
        elif lv < rv:
            ck[i], ca[i], cb[i], cs[i] = 1, lv, rv, s
        else:
            ck[i], ca[i], cb[i], cs[i] = 1, rv, lv, 1.0 - s
    return True, ck, ca, cb, cs


@_jit
def _in_regions(V, ck, ca, cb, cs, owner, origin, T):
    """Every crossing within the allowable region of its portal's owner (as ``_Run.in_region``)."""
    for i in range(ck.shape[0]):
        a = ca[i]
        if ck[i] == 0:
            x, y, z = V[a, 0], V[a, 1], V[a, 2]
        else:
            b, s = cb[i], cs[i]
            w0 = 1.0 - s
            x = 0.0 + w0 * V[a, 0] + s * V[b, 0]
            y = 0.0 + w0 * V[a, 1] + s * V[b, 1]
            z = 0.0 + w0 * V[a, 2] + s * V[b, 2]
        j = owner[i]
        d = math.sqrt((x - origin[j, 0]) ** 2 + (y - origin[j, 1]) ** 2 + (z - origin[j, 2]) ** 2)
        if d > T[j] * (1 + 1e-12):
            return False
    return True


@_jit
def geodesic_run(V, F, EF, CA, theta, boundary, ukey, anchors, P0, owner0, T, origin, max_rounds):
    """Shortest path from anchor A to anchor B through the strip with portals P0, releasing bends.

    ``anchors``: float array (2, 4) of (kind, a, b, s) for A and B (kind 0 = vertex a, 1 = edge a-b at s).
    ``owner0[i]`` is the curve point whose point crosses portal i; ``T[j]`` and ``origin[j]`` are the allowable
    region of curve point j. Returns ``(status, P, owner, ck, ca, cb, cs, rounds)``: the portals of the
    shortest path found whose every crossing lies in its owner's allowable region (status ``OUTSIDE`` when
    not even the first, unreleased strip gives one), their owners, and per portal the crossing: kind 0 =
    vertex ``ca``, 1 = edge ``ca < cb`` at parameter ``cs`` from ``ca``. Releases stop at the first round
    whose path leaves a region.
    A released wedge's portals all get the owner with the largest T among the wedge's (the method's rules:
    points merging at v keep the origin of the largest T, and the points of a split copy it).
    """
    nv = V.shape[0]
    ak, aa, ab, asv = int(anchors[0, 0]), int(anchors[0, 1]), int(anchors[0, 2]), anchors[0, 3]
    bk, ba, bb, bsv = int(anchors[1, 0]), int(anchors[1, 1]), int(anchors[1, 2]), anchors[1, 3]
    P = P0.copy()
    owner = owner0.copy()
    rounds = 0
    stalled = 0
    best_length = np.inf
    empty_i = np.zeros(0, np.int64)
    empty_f = np.zeros(0)
    bestP, best_owner = P, owner
    best_c = (empty_i, empty_i, empty_i, empty_f)
    found = False
    while True:
        m = P.shape[0]
        faces = np.empty(m + 1, np.int64)
        if not _strip_faces(F, EF, ukey, nv, P, m, ak, aa, ab, bk, ba, bb, faces):
            return NOT_A_STRIP, P, owner, empty_i, empty_i, empty_i, empty_f, rounds
        XY = np.empty((m + 1, 3, 2))
        LV = np.empty(m, np.int64)
        RV = np.empty(m, np.int64)
        LX = np.empty((m, 2))
        RX = np.empty((m, 2))
        _unfold(V, F, P, m, faces, XY, LV, RV, LX, RX)
        Ax, Ay = _anchor_xy(F, XY, 0, faces[0], ak, aa, ab, asv)
        Bx, By = _anchor_xy(F, XY, m, faces[m], bk, ba, bb, bsv)
        bend_i = np.empty(2 * m + 2, np.int64)
        bend_v = np.empty(2 * m + 2, np.int64)
        bend_x = np.empty((2 * m + 2, 2))
        nb_ = _funnel(Ax, Ay, Bx, By, m, LV, RV, LX, RX, bend_i, bend_v, bend_x)
        if nb_ < 0:
            return DEGENERATE, P, owner, empty_i, empty_i, empty_i, empty_f, rounds
        ok, ck, ca, cb, cs = _crossings(m, nb_, bend_i, bend_v, bend_x, Ax, Ay, Bx, By, LV, RV, LX, RX)
        if not ok:
            return DEGENERATE, P, owner, empty_i, empty_i, empty_i, empty_f, rounds
        if not _in_regions(V, ck, ca, cb, cs, owner, origin, T):
            break  # the path has left an allowable region: keep the last state that did not
        # a release keeps the old path feasible (it still passes v), so the strip's shortest path never grows;
        # as a guard against rounding (near-ties at a vertex) the state with the shortest path is returned and
        # three rounds in a row without a shorter one end the search
        length = 0.0
        qx, qy = Ax, Ay
        for t in range(nb_ + 1):
            rx_, ry_ = (bend_x[t, 0], bend_x[t, 1]) if t < nb_ else (Bx, By)
            length += math.hypot(rx_ - qx, ry_ - qy)
            qx, qy = rx_, ry_
        if length < best_length * (1.0 - 1e-13):
            best_length, bestP, best_owner, best_c = length, P, owner, (ck, ca, cb, cs)
            found = True
            stalled = 0
        else:
            stalled += 1
        if rounds >= max_rounds or stalled >= 3:
            break
        # release bends, from the last to the first so that earlier portal indices stay valid
        changed = False
        limit = m  # portals at or after this index were rewritten in this round
        for t in range(nb_ - 1, -1, -1):
            p, v = bend_i[t], bend_v[t]
            if v < 0:
                continue
            # a boundary vertex is released like any other: the walk round its other side below fails
            # where that side reaches the boundary (no surface there), and succeeds where the boundary lies
            # on the strip's side of the path
            i0 = p
            while i0 - 1 >= 0 and (P[i0 - 1, 0] == v or P[i0 - 1, 1] == v):
                i0 -= 1
            i1 = p
            while i1 + 1 < m and (P[i1 + 1, 0] == v or P[i1 + 1, 1] == v):
                i1 += 1
            if i1 + 1 >= limit:
                continue
            fe, fx = faces[i0], faces[i1 + 1]
            w0 = P[i0, 1] if P[i0, 0] == v else P[i0, 0]
            w1 = P[i1, 1] if P[i1, 0] == v else P[i1, 0]
            xe = _third(F, fe, v, w0)
            xx = _third(F, fx, v, w1)
            if (ak == 0 and (xe == aa or v == aa)) or (bk == 0 and (xx == ba or v == ba)):
                continue  # the other side starts or ends on a spoke to an anchor vertex
            # the path's angle at v on the strip side: the wedge's angle minus the parts of the entry and exit
            # faces beyond the incoming and outgoing segments
            wedge = 0.0
            for k in range(i0, i1 + 2):
                wedge += _corner(F, CA, faces[k], v)
            vx, vy = _vxy(F, XY, i0, fe, v)
            ex, ey = _vxy(F, XY, i0, fe, xe)
            vx2, vy2 = _vxy(F, XY, i1 + 1, fx, v)
            qx, qy = _vxy(F, XY, i1 + 1, fx, xx)
            px, py = (Ax, Ay) if t == 0 else (bend_x[t - 1, 0], bend_x[t - 1, 1])
            nx, ny = (Bx, By) if t == nb_ - 1 else (bend_x[t + 1, 0], bend_x[t + 1, 1])
            phi_in = _angle(ex - vx, ey - vy, px - vx, py - vy)
            phi_out = _angle(qx - vx2, qy - vy2, nx - vx2, ny - vy2)
            inside = wedge - phi_in - phi_out
            if theta[v] - inside >= math.pi - _EPS_THETA:
                continue  # locally shortest at v: both sides at least π
            # the spokes of v on the other side, from the entry face's other spoke round to the exit face's
            new = np.empty(64, np.int64)
            cnt = 0
            f = fe
            x = xe
            ok = True
            while True:
                if cnt >= new.shape[0]:
                    ok = False
                    break
                new[cnt] = x
                cnt += 1
                if x == xx:
                    break
                e = _edge_id(ukey, nv, v, x)
                if e < 0:
                    ok = False
                    break
                g = EF[e, 1] if EF[e, 0] == f else EF[e, 0]
                if g < 0:
                    ok = False
                    break
                x = _third(F, g, v, x)
                f = g
            if not ok:
                continue
            best = owner[i0]
            for c in range(i0 + 1, i1 + 1):
                if T[owner[c]] > T[best]:
                    best = owner[c]
            k_old = i1 - i0 + 1
            P2 = np.empty((m - k_old + cnt, 2), np.int64)
            o2 = np.empty(m - k_old + cnt, np.int64)
            P2[:i0] = P[:i0]
            o2[:i0] = owner[:i0]
            for c in range(cnt):
                P2[i0 + c, 0], P2[i0 + c, 1] = v, new[c]
                o2[i0 + c] = best
            P2[i0 + cnt :] = P[i1 + 1 :]
            o2[i0 + cnt :] = owner[i1 + 1 :]
            P, owner = P2, o2
            m = P.shape[0]
            limit = i0
            changed = True
        rounds += 1
        if not changed:
            break
    if not found:
        return OUTSIDE, P, owner, empty_i, empty_i, empty_i, empty_f, rounds
    return OK, bestP, best_owner, best_c[0], best_c[1], best_c[2], best_c[3], rounds
