"""Compiled (numba) per-face loops of the zero-set extraction in :mod:`meshlines.lines`.

They do for the selected faces what the vectorised numpy reference in :mod:`meshlines.lines` does with
(m, 3) temporaries, with the same formulas and the same order of floating-point operations (inner products
of 3-vectors summed as numpy's ``einsum`` does, ``(p0 + p2) + p1``), so both give the same segments bit for
bit. Compiled on first use and cached on disk (``cache=True``); :mod:`meshlines.lines` imports this module
lazily.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "signed_crossings",
    "unsigned_crossings",
    "crossing_segments",
    "segment_positions",
    "nondegenerate",
    "node_codes",
    "chain_ids",
    "segment_checks",
    "vertex_segments",
    "level_segments",
    "gate_segments",
]

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}
_SNAP = 1e-12  # as meshlines.lines._SNAP


@njit(**_JIT)
def _dot3(a, b):
    return (a[0] * b[0] + a[2] * b[2]) + a[1] * b[1]


@njit(**_JIT)
def _clip01(x):
    if x < 0.0:
        return 0.0
    if x > 1.0:
        return 1.0
    return x  # NaN stays NaN, as np.clip


@njit(**_JIT)
def signed_crossings(F, S):
    """Crossings of the per-corner values ``S`` (k, 3) on the edges ``k -> k+1`` of the faces ``F`` (k, 3):
    ``cross`` (k, 3) and the parameter from the lower-numbered end, clipped to [0, 1]."""
    k = F.shape[0]
    cross = np.zeros((k, 3), dtype=np.bool_)
    lam = np.zeros((k, 3))
    for r in range(k):
        for j in range(3):
            j1 = (j + 1) % 3
            sa, sb = S[r, j], S[r, j1]
            if (sa < 0) != (sb < 0):
                cross[r, j] = True
                if F[r, j] < F[r, j1]:
                    a, b = sa, sb
                else:
                    a, b = sb, sa
                lam[r, j] = _clip01(a / (a - b))
    return cross, lam


@njit(**_JIT)
def unsigned_crossings(F, e, D, cosmax, test_angle):
    """Crossings of ``e = D_d q`` (n,) for the unsigned directions ``D`` (n, 3) on the faces ``F`` (k, 3).

    Returns ``ok`` (k,) (the direction-consistency test with ``cosmax`` when ``test_angle``), ``cross`` (k, 3)
    and the parameter from the lower-numbered end (clipped to [0, 1]).
    """
    k = F.shape[0]
    ok = np.ones(k, dtype=np.bool_)
    cross = np.zeros((k, 3), dtype=np.bool_)
    lam = np.zeros((k, 3))
    for r in range(k):
        if test_angle:
            d0 = D[F[r, 0]]
            n0 = math.sqrt(d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2])
            for j in (1, 2):
                dk = D[F[r, j]]
                nk = math.sqrt(dk[0] * dk[0] + dk[1] * dk[1] + dk[2] * dk[2])
                c = abs(_dot3(dk, d0)) / max(nk * n0, 1e-300)
                if not c >= cosmax - 1e-12:
                    ok[r] = False
            if not ok[r]:
                continue
        for j in range(3):
            p, q = F[r, j], F[r, (j + 1) % 3]
            lo, hi = (p, q) if p < q else (q, p)
            ea, eb = e[lo], e[hi]
            dd = _dot3(D[lo], D[hi])
            if ea * eb * (-1.0 if dd < 0 else 1.0) < 0:
                cross[r, j] = True
                lam[r, j] = _clip01(abs(ea) / (abs(ea) + abs(eb)))
    return ok, cross, lam


@njit(**_JIT)
def _edge_point(F, lam, r, j, out, s, end):
    """Barycentric weights of the crossing on edge ``j`` of row ``r`` (``lines._edge_weights``)."""
    t = lam[r, j]
    if t < _SNAP:
        t = 0.0
    elif t > 1.0 - _SNAP:
        t = 1.0
    w_lo, w_hi = 1.0 - t, t
    j1 = (j + 1) % 3
    for c in range(3):
        out[s, end, c] = 0.0
    if F[r, j] < F[r, j1]:
        out[s, end, j], out[s, end, j1] = w_lo, w_hi
    else:
        out[s, end, j], out[s, end, j1] = w_hi, w_lo


@njit(**_JIT)
def crossing_segments(F, cross, lam, ok):
    """Segments from per-face-edge crossings (``lines._segments_from_crossings``), rows where ``ok``.

    A row with two crossings gives one segment between them; with three, one segment from each crossing to
    the centroid. Returns row ids (s,) and barycentric end points (s, 2, 3), in row order.
    """
    k = F.shape[0]
    count = 0
    for r in range(k):
        if ok[r]:
            c = cross[r, 0] + cross[r, 1] + cross[r, 2]
            count += 1 if c == 2 else (3 if c == 3 else 0)
    rows = np.empty(count, dtype=np.int64)
    bary = np.empty((count, 2, 3))
    s = 0
    for r in range(k):
        if not ok[r]:
            continue
        c = cross[r, 0] + cross[r, 1] + cross[r, 2]
        if c == 2:
            j0 = 0 if cross[r, 0] else 1
            j1 = 2 if cross[r, 2] else 1
            rows[s] = r
            _edge_point(F, lam, r, j0, bary, s, 0)
            _edge_point(F, lam, r, j1, bary, s, 1)
            s += 1
        elif c == 3:
            for j in range(3):
                rows[s] = r
                _edge_point(F, lam, r, j, bary, s, 0)
                for cc in range(3):
                    bary[s, 1, cc] = 1.0 / 3.0
                s += 1
    return rows, bary


@njit(**_JIT)
def segment_positions(V, verts, bary):
    """End point positions (k, 2, 3) ``Σ_c bary[s, e, c] V[verts[s, c]]``, summed ``(c0 + c1) + c2`` as
    ``np.einsum("kpc,kcj->kpj", bary, V[verts])`` does."""
    k = verts.shape[0]
    out = np.empty((k, 2, 3))
    for s in range(k):
        a, b, c = verts[s, 0], verts[s, 1], verts[s, 2]
        for e in range(2):
            w0, w1, w2 = bary[s, e, 0], bary[s, e, 1], bary[s, e, 2]
            for j in range(3):
                out[s, e, j] = (w0 * V[a, j] + w1 * V[b, j]) + w2 * V[c, j]
    return out


@njit(**_JIT)
def _is_degenerate(bary, s):
    """Whether segment ``s`` has the same surface point at both ends (see :func:`nondegenerate`)."""
    same = True
    n0 = 0
    n1 = 0
    nzsame = True
    for c in range(3):
        a, b = bary[s, 0, c], bary[s, 1, c]
        if a != b:
            same = False
        if a > 0:
            n0 += 1
        if b > 0:
            n1 += 1
        if (a > 0) != (b > 0):
            nzsame = False
    return same or (n0 == 1 and n1 == 1 and nzsame)


@njit(**_JIT)
def nondegenerate(bary):
    """(k,) bool: segments whose end points are different surface points (``lines._drop_degenerate``): not
    the same barycentric coordinates, and not both on the same single vertex."""
    k = bary.shape[0]
    keep = np.ones(k, dtype=np.bool_)
    for s in range(k):
        if _is_degenerate(bary, s):
            keep[s] = False
    return keep


@njit(**_JIT)
def node_codes(verts, bary, types, n, n_types):
    """(k, 2) int64 code of each end point for ``LineSet.node_keys``: ``((kind n + id1) n + id2) n_types +
    type`` for a vertex (kind 0, ``id1`` the vertex, ``id2 = 0``) or an edge point (kind 1, ``id1 < id2`` its
    edge), increasing in the lexicographic order of the rows ``node_keys`` ranks; ``−1`` for a point inside
    the face (ranked separately). The caller checks that ``2 n² n_types`` fits in an int64."""
    k = verts.shape[0]
    out = np.empty((k, 2), dtype=np.int64)
    for s in range(k):
        for e in range(2):
            cnt = 0
            lo = -1
            hi = -1
            for c in range(3):
                if bary[s, e, c] > 0:
                    cnt += 1
                    v = verts[s, c]
                    if lo < 0 or v < lo:
                        lo = v
                    if v > hi:
                        hi = v
            if cnt == 3:
                out[s, e] = -1
            elif cnt == 2:
                out[s, e] = ((n + lo) * n + hi) * n_types + types[s]
            else:
                out[s, e] = (lo * n) * n_types + types[s]
    return out


@njit(**_JIT)
def _root(parent, a):
    """Root of ``a`` in the union-find forest ``parent``, halving the path on the way."""
    while parent[a] != a:
        parent[a] = parent[parent[a]]
        a = parent[a]
    return a


@njit(**_JIT)
def _union(parent, a, b):
    """Join the trees of ``a`` and ``b``; the smaller root becomes the root."""
    a = _root(parent, a)
    b = _root(parent, b)
    if a != b:
        if a < b:
            parent[b] = a
        else:
            parent[a] = b


@njit(**_JIT)
def _number_components(parent, start):
    """Segment ids: segment ``s`` belongs to the tree of ``start[s]``; trees are numbered in the order of their
    first segment. Returns the ids and their count."""
    label = np.full(parent.shape[0], -1, dtype=np.int64)
    ids = np.empty(start.shape[0], dtype=np.int64)
    count = 0
    for s in range(start.shape[0]):
        a = _root(parent, start[s])
        if label[a] < 0:
            label[a] = count
            count += 1
        ids[s] = label[a]
    return ids, count


@njit(**_JIT)
def chain_ids(nodes, n_nodes):
    """Connected components of the graph with the segments ``nodes`` (k, 2) as edges, numbered in the order
    of their first segment (as ``LineSet._chain`` numbers them): segment ids (k,) and their count."""
    parent = np.arange(n_nodes)
    for s in range(nodes.shape[0]):
        _union(parent, nodes[s, 0], nodes[s, 1])
    return _number_components(parent, nodes[:, 0])


@njit(**_JIT)
def end_keys(verts, bary, bary_bits, faces, types, n, n_types):
    """(k, 2, 4) int64 identity of each end point for the hash chaining: ``(code, 0, 0, 0)`` with the code of
    :func:`node_codes` for a vertex or an edge point, ``(−1 − face, bits(b0), bits(b1), type)`` for a point
    inside the face (``bary_bits`` is ``bary`` viewed as int64). Equal rows iff ``node_keys`` are equal."""
    codes = node_codes(verts, bary, types, n, n_types)
    k = verts.shape[0]
    out = np.zeros((k, 2, 4), dtype=np.int64)
    for s in range(k):
        for e in range(2):
            if codes[s, e] >= 0:
                out[s, e, 0] = codes[s, e]
            else:
                out[s, e, 0] = -1 - faces[s]
                out[s, e, 1] = bary_bits[s, e, 0]
                out[s, e, 2] = bary_bits[s, e, 1]
                out[s, e, 3] = types[s]
    return out


@njit(**_JIT)
def _same_key(keys, slot_s, slot_e, s, e):
    for j in range(4):
        if keys[slot_s, slot_e, j] != keys[s, e, j]:
            return False
    return True


@njit(**_JIT)
def chain_ids_from_keys(keys):
    """``chain_ids`` of ``LineSet._chain`` straight from the end-point identities (k, 2, 4) of
    :func:`end_keys`, with a hash table instead of the dense ranks: segments meeting at an end point shared
    by exactly two ends of segments that are not self-loops are joined; components are numbered in the
    order of their first segment. The same ids and count as the ranked route, without its sorts."""
    k = keys.shape[0]
    size = 16
    while size < 4 * k:
        size *= 2
    mask = size - 1
    owner = np.full(size, -1, dtype=np.int64)  # the first end (2 s + e) seen with this identity
    deg = np.zeros(size, dtype=np.int32)
    first = np.empty(size, dtype=np.int64)
    second = np.empty(size, dtype=np.int64)
    used = np.empty(2 * k, dtype=np.int64)
    n_used = 0
    for s in range(k):
        if _same_key(keys, s, 0, s, 1):
            continue  # a self-loop: both its ends are split off
        for e in range(2):
            h = np.int64(0x27D4EB2F165667C5)
            for j in range(4):
                h = (h ^ keys[s, e, j]) * 0x5851F42D4C957F2D  # wraps: a multiplicative hash
            h = (h ^ (h >> 29)) & mask
            while owner[h] != -1 and not _same_key(keys, owner[h] // 2, owner[h] % 2, s, e):
                h = (h + 1) & mask
            if owner[h] == -1:
                owner[h] = 2 * s + e
                used[n_used] = h
                n_used += 1
            if deg[h] == 0:
                first[h] = s
            elif deg[h] == 1:
                second[h] = s
            deg[h] += 1
    parent = np.arange(k)
    for u in range(n_used):
        h = used[u]
        if deg[h] != 2:
            continue
        _union(parent, first[h], second[h])
    return _number_components(parent, np.arange(k))


@njit(**_JIT)
def integral_keep(ids, count, positions, strength, threshold):
    """``LineSet.filter_integral``'s mask in one pass: the line integrals Σ |P_a − P_b|·0.5·(σ_a + σ_b) per
    polyline, summed in segment order as ``np.bincount`` sums them, and ``integral[ids] >= threshold``."""
    k = ids.shape[0]
    acc = np.zeros(count)
    for s in range(k):
        dx = positions[s, 1, 0] - positions[s, 0, 0]
        dy = positions[s, 1, 1] - positions[s, 0, 1]
        dz = positions[s, 1, 2] - positions[s, 0, 2]
        length = math.sqrt(dx * dx + dy * dy + dz * dz)
        acc[ids[s]] += length * 0.5 * (strength[s, 0] + strength[s, 1])
    keep = np.empty(k, dtype=np.bool_)
    for s in range(k):
        keep[s] = acc[ids[s]] >= threshold
    return keep


@njit(**_JIT)
def segment_checks(bary, positions, strength):
    """The ``LineSet`` constructor's checks in one pass: whether ``bary``, ``positions``, ``strength`` are all
    finite, the smallest barycentric coordinate and the largest ``|Σ bary − 1|`` (summed as numpy's
    ``sum(axis=2)``, left to right)."""
    finite = True
    bmin = np.inf
    dev = 0.0
    for s in range(bary.shape[0]):
        for e in range(2):
            t = 0.0
            for c in range(3):
                b = bary[s, e, c]
                p = positions[s, e, c]
                if not (math.isfinite(b) and math.isfinite(p)):
                    finite = False
                if b < bmin:
                    bmin = b
                t += b
            d = abs(t - 1.0)
            if d > dev or not (d == d):
                dev = d if d == d else np.inf
            if not math.isfinite(strength[s, e]):
                finite = False
    return finite, bmin, dev


@njit(**_JIT)
def vertex_segments(bary):
    """(k,) bool: segments whose two end points are both mesh vertices (one non-zero weight each)."""
    k = bary.shape[0]
    out = np.empty(k, dtype=np.bool_)
    for s in range(k):
        n0 = 0
        n1 = 0
        for c in range(3):
            if bary[s, 0, c] > 0:
                n0 += 1
            if bary[s, 1, c] > 0:
                n1 += 1
        out[s] = n0 == 1 and n1 == 1
    return out


@njit(**_JIT)
def _level_face(F, f, c, face, S, cross, lam, r):
    """Crossings of ``f − c`` on the three edges of ``face`` into row ``r`` of ``cross`` and ``lam`` (as
    :func:`signed_crossings` on the per-corner values ``S``)."""
    for j in range(3):
        S[r, j] = f[F[face, j]] - c
    for j in range(3):
        j1 = (j + 1) % 3
        sa, sb = S[r, j], S[r, j1]
        cross[r, j] = False
        lam[r, j] = 0.0
        if (sa < 0) != (sb < 0):
            cross[r, j] = True
            if F[face, j] < F[face, j1]:
                a, b = sa, sb
            else:
                a, b = sb, sa
            lam[r, j] = _clip01(a / (a - b))


@njit(**_JIT)
def _grow_int(a, n, cap):
    """A new int64 array of length ``cap`` holding ``a[:n]``."""
    b = np.empty(cap, dtype=np.int64)
    b[:n] = a[:n]
    return b


@njit(**_JIT)
def level_segments(F, f, c, i0, count):
    """Zero sets of ``f − c[l]`` (``f`` per vertex) for the levels ``l = i0[face] + r``, ``r < count[face]``,
    of every face, as ``lines.zero_crossings`` on the per-corner values ``f[F] − c[l]`` finds them in pass
    ``r`` (rows of the faces with ``count > r``), degenerate segments dropped.

    Returns face ids (s,), barycentric end points (s, 2, 3), levels (s,) and passes (s,), in the order of the
    passes and, within a pass, of the faces (the concatenation of the per-pass results).
    """
    m = F.shape[0]
    nc = c.shape[0]
    maxc = 0
    total = 0
    for face in range(m):
        total += count[face]
        if count[face] > maxc:
            maxc = count[face]
    cap = total + 16  # one segment per face and level, grown when a face with three crossings overflows it
    faces = np.empty(cap, dtype=np.int64)
    bary = np.empty((cap, 2, 3))
    levels = np.empty(cap, dtype=np.int64)
    passes = np.empty(cap, dtype=np.int64)
    row = np.zeros((1, 3), dtype=np.int64)
    S = np.empty((1, 3))
    cross = np.zeros((1, 3), dtype=np.bool_)
    lam = np.zeros((1, 3))
    tmp = np.empty((3, 2, 3))
    n = 0
    for r in range(maxc):
        for face in range(m):
            if count[face] <= r:
                continue
            lev = min(i0[face] + r, nc - 1)
            for j in range(3):
                row[0, j] = F[face, j]
            _level_face(F, f, c[lev], face, S, cross, lam, 0)
            cnt = cross[0, 0] + cross[0, 1] + cross[0, 2]
            ns = 0
            if cnt == 2:
                j0 = 0 if cross[0, 0] else 1
                j1 = 2 if cross[0, 2] else 1
                _edge_point(row, lam, 0, j0, tmp, 0, 0)
                _edge_point(row, lam, 0, j1, tmp, 0, 1)
                ns = 1
            elif cnt == 3:
                for j in range(3):
                    _edge_point(row, lam, 0, j, tmp, j, 0)
                    for cc in range(3):
                        tmp[j, 1, cc] = 1.0 / 3.0
                ns = 3
            if ns == 0:
                continue
            if n + ns > cap:
                cap = 2 * cap + ns
                faces = _grow_int(faces, n, cap)
                levels = _grow_int(levels, n, cap)
                passes = _grow_int(passes, n, cap)
                nb = np.empty((cap, 2, 3))
                nb[:n] = bary[:n]
                bary = nb
            for q in range(ns):
                if _is_degenerate(tmp, q):
                    continue
                faces[n] = face
                for e in range(2):
                    for cc in range(3):
                        bary[n, e, cc] = tmp[q, e, cc]
                levels[n] = lev
                passes[n] = r
                n += 1
    return faces[:n], bary[:n], levels[:n], passes[:n]


@njit(**_JIT)
def _gate_root(a, b):
    """``a / (a − b)`` if it lies strictly inside (0, 1) and ``a != b``, else NaN (``_apply_gate``'s root)."""
    if a == b:
        return np.nan
    u = a / (a - b)
    if u > 0 and u < 1:
        return u
    return np.nan


@njit(**_JIT)
def gate_segments(bary, num, den, has_den):
    """The pieces of the segments ``bary`` (k, 2, 3) where ``num/den > 0`` (``lines._apply_gate``), with
    ``num``, ``den`` the per-corner values (k, 3) of each segment's face (``den`` ignored unless
    ``has_den``; then 1).

    Returns the segment (p,), the piece index ``j`` (p,) and the barycentric end points (p, 2, 3), clipped
    at 0 and normalised, piece by piece in segment order (the caller orders them by face, ``j``, segment).
    Inner products are summed ``(p0 + p2) + p1`` (as ``np.einsum("kc,kc->k")``), the normalising sums
    left to right (as ``sum(axis=2)``).
    """
    k = bary.shape[0]
    cap = k + 16  # mostly one piece per segment; grown when full
    seg = np.empty(cap, dtype=np.int64)
    piece = np.empty(cap, dtype=np.int64)
    out = np.empty((cap, 2, 3))
    br = np.empty(4)
    n = 0
    for s in range(k):
        if n + 3 > cap:
            cap = 2 * cap + 3
            seg = _grow_int(seg, n, cap)
            piece = _grow_int(piece, n, cap)
            nb = np.empty((cap, 2, 3))
            nb[:n] = out[:n]
            out = nb
        n0 = (bary[s, 0, 0] * num[s, 0] + bary[s, 0, 2] * num[s, 2]) + bary[s, 0, 1] * num[s, 1]
        n1 = (bary[s, 1, 0] * num[s, 0] + bary[s, 1, 2] * num[s, 2]) + bary[s, 1, 1] * num[s, 1]
        if has_den:
            d0 = (bary[s, 0, 0] * den[s, 0] + bary[s, 0, 2] * den[s, 2]) + bary[s, 0, 1] * den[s, 1]
            d1 = (bary[s, 1, 0] * den[s, 0] + bary[s, 1, 2] * den[s, 2]) + bary[s, 1, 1] * den[s, 1]
        else:
            d0 = 1.0
            d1 = 1.0
        br[0] = 0.0
        br[1] = _gate_root(n0, n1)
        br[2] = _gate_root(d0, d1)
        br[3] = 1.0
        # sort the two roots between 0 and 1, NaN last (as np.sort): 0 and 1 already bound the finite ones
        r1, r2 = br[1], br[2]
        if r1 != r1 or (r2 == r2 and r2 < r1):
            r1, r2 = r2, r1
        if r1 != r1:  # both NaN
            br[1], br[2], br[3] = 1.0, np.nan, np.nan
        elif r2 != r2:  # one root
            br[1], br[2], br[3] = r1, 1.0, np.nan
        else:
            br[1], br[2] = r1, r2
        for j in range(3):
            ua, ub = br[j], br[j + 1]
            if not (math.isfinite(ua) and math.isfinite(ub) and ub > ua):
                continue
            um = 0.5 * (ua + ub)
            nm = n0 + um * (n1 - n0)
            dm = d0 + um * (d1 - d0)
            if not nm * dm > 0:
                continue
            for e in range(2):
                u = ua if e == 0 else ub
                tot = 0.0
                for c in range(3):
                    b0, b1 = bary[s, 0, c], bary[s, 1, c]
                    if e == 0 and ua == 0:
                        x = b0
                    elif e == 1 and ub == 1:
                        x = b1
                    else:
                        x = b0 + u * (b1 - b0)
                    x = max(x, 0.0)
                    out[n, e, c] = x
                    tot = x if c == 0 else tot + x
                for c in range(3):
                    out[n, e, c] /= tot
            seg[n] = s
            piece[n] = j
            n += 1
    return seg[:n], piece[:n], out[:n]
