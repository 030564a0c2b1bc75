"""The strip shortest path (meshlines.sleeve): straight crossings where the segment fits, bends at reflex
strip vertices, against brute-force segment/edge intersections on planar grids."""

import math

import numpy as np
import pytest

from meshlines import SurfacePoint
from meshlines.sleeve import funnel, sleeve_shortest_path, strip_faces, strip_shortest_path
from meshlines.testing import graph_grid


def _grid(n=12):
    # spacing 1, vertex j*n + i at (i, j) after the shift below
    return graph_grid(n, extent=(n - 1) / 2.0)


def _xy(mesh, vid):
    n = int(round(math.sqrt(mesh.n_vertices)))
    return np.array([vid % n, vid // n], float)


def _crossings(mesh, a, b):
    """Brute force: every mesh edge the open segment a-b crosses, ordered along it, with the parameter
    along the edge from its smaller vertex id."""
    A, B = _xy(mesh, a), _xy(mesh, b)
    d = B - A
    out = []
    for u, w in mesh.edges:
        U, W = _xy(mesh, u), _xy(mesh, w)
        e = W - U
        den = d[0] * e[1] - d[1] * e[0]
        if abs(den) < 1e-15:
            continue
        r = U - A
        lam = (r[0] * e[1] - r[1] * e[0]) / den  # along a-b
        mu = (r[0] * d[1] - r[1] * d[0]) / den  # along u-w
        if 1e-9 < lam < 1 - 1e-9 and 1e-9 < mu < 1 - 1e-9:
            out.append((lam, (int(u), int(w)), mu))
    out.sort()
    return [(uw, mu) for _, uw, mu in out]


@pytest.mark.parametrize("target", [(7, 3), (5, 9), (10, 1), (3, 8)])
def test_straight_segment_recovered_from_perturbed_run(target):
    """Edge points on the edges a straight segment crosses, at random parameters: the strip's shortest
    path is that segment, so every point returns to the exact crossing (brute-force reference)."""
    mesh = _grid()
    n = 12
    a = 0
    b = target[1] * n + target[0]
    cross = _crossings(mesh, a, b)
    assert len(cross) >= 3
    rng = np.random.default_rng(sum(target))
    run = []
    for (u, w), _ in cross:
        lo, hi = min(u, w), max(u, w)
        run.append(SurfacePoint.edge(lo, hi, float(rng.uniform(0.05, 0.95))))
    res = sleeve_shortest_path(mesh, SurfacePoint.vertex(a), run, SurfacePoint.vertex(b))
    assert len(res) == len(run)
    for (sp, idx), ((u, w), mu), k in zip(res, cross, range(len(run)), strict=True):
        assert idx == [k]
        assert sp.kind == "edge"
        s_ref = mu if u < w else 1 - mu
        assert sp.verts == (min(u, w), max(u, w))
        assert sp.s == pytest.approx(s_ref, abs=1e-12)


def test_bend_at_a_reflex_vertex():
    """A strip around the 270° side of vertex c from its west to its south neighbour: the shortest path
    inside it runs through c (one vertex point); through the 90° side it is the straight segment, which
    crosses the diagonal spoke at its midpoint."""
    mesh = _grid()
    n = 12
    c = 3 * n + 3
    W, S, N, E, NE, SW = c - 1, c - n, c + n, c + 1, c + n + 1, c - n - 1
    wide = [SurfacePoint.edge(min(c, x), max(c, x), 0.4) for x in (N, NE, E)]
    res = sleeve_shortest_path(mesh, SurfacePoint.vertex(W), wide, SurfacePoint.vertex(S))
    assert [sp for sp, _ in res] == [SurfacePoint.vertex(c)]
    assert res[0][1] == [0, 1, 2]
    narrow = [SurfacePoint.edge(SW, c, 0.2)]
    res = sleeve_shortest_path(mesh, SurfacePoint.vertex(W), narrow, SurfacePoint.vertex(S))
    assert len(res) == 1 and res[0][0].verts == (SW, c)
    assert res[0][0].s == pytest.approx(0.5, abs=1e-12)


def test_funnel_in_a_planar_zigzag_corridor():
    """Portals of a planar corridor with one bend: the shortest path bends exactly at the inner corner."""
    # corridor: go right along y in [0, 1], then up along x in [4, 5]; portals are horizontal/vertical
    portals = []
    for x in (1.0, 2.0, 3.0):
        portals.append(("t%d" % x, (x, 1.0), "b%d" % x, (x, 0.0)))  # walking +x: left is up
    portals.append(("inner", (4.0, 1.0), "outer", (5.0, 0.0)))
    for y in (2.0, 3.0):
        portals.append(("l%d" % y, (4.0, y), "r%d" % y, (5.0, y)))
    A, B = (0.5, 0.5), (4.5, 4.0)
    bends = funnel(A, B, portals)
    assert [b[1] for b in bends] == ["inner"]
    # without the bend the straight segment fits: a corridor that is wide enough
    wide = [("t", (x, 10.0), "b", (x, -10.0)) for x in (1.0, 2.0, 3.0)]
    assert funnel((0.0, 0.0), (4.0, 3.0), wide) == []


def test_not_a_strip_is_reported():
    mesh = _grid()
    n = 12
    # two edges far apart share no face
    edges = [(0, 1), (5 * n + 5, 5 * n + 6)]
    assert strip_faces(mesh, SurfacePoint.vertex(n), edges, SurfacePoint.vertex(6 * n + 6)) is None
    assert strip_shortest_path(mesh, SurfacePoint.vertex(n), edges, SurfacePoint.vertex(6 * n + 6)) is None
    assert (
        sleeve_shortest_path(mesh, SurfacePoint.vertex(0), [SurfacePoint.vertex(1)], SurfacePoint.vertex(2))
        is None
    )


def test_rigid_motion_invariance():
    rng = np.random.default_rng(3)
    mesh = graph_grid(12, extent=5.5, height=lambda x, y: 0.05 * x * y)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    moved = mesh.transformed(R=Q, t=[1.0, 2.0, -3.0])
    cross = _crossings(_grid(), 0, 3 * 12 + 7)
    run = [SurfacePoint.edge(min(u, w), max(u, w), 0.3) for (u, w), _ in cross]
    a, b = SurfacePoint.vertex(0), SurfacePoint.vertex(3 * 12 + 7)
    r1 = sleeve_shortest_path(mesh, a, run, b)
    r2 = sleeve_shortest_path(moved, a, run, b)
    assert [sp.verts for sp, _ in r1] == [sp.verts for sp, _ in r2]
    np.testing.assert_allclose([sp.s for sp, _ in r1], [sp.s for sp, _ in r2], atol=1e-10)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compiled_releases_never_lengthen_the_strip_path(seed):
    """meshlines._kernels_sleeve.geodesic_run returns a path no longer than the shortest path through the
    run's own strip (meshlines.sleeve), on runs of edge points taken from partly smoothed random curves."""
    from meshlines.initial_curves import dijkstra_curve
    from meshlines.methods import CurveSmoother, smooth_curve

    rng = np.random.default_rng(seed)
    checked = 0
    for _ in range(6):
        mesh = graph_grid(15, rng=rng, jitter=0.3, height=lambda x, y: 0.3 * np.sin(2 * x) * np.cos(3 * y))
        interior = np.flatnonzero(~mesh.is_boundary_vertex)
        curve = dijkstra_curve(mesh, rng.choice(interior, size=3, replace=False))
        pts = smooth_curve(mesh, curve, t=0.0, iterations=2).curve.points
        # the longest run of edge points between two non-edge points
        best, i = None, 1
        while i < len(pts) - 1:
            j = i
            while j < len(pts) - 1 and pts[j].kind == "edge":
                j += 1
            if j > i and pts[i - 1].kind != "edge" and (best is None or j - i > best[1] - best[0]):
                best = (i, j)
            i = j + 1
        if best is None or best[1] - best[0] < 3:
            continue
        a, run, b = pts[best[0] - 1], list(pts[best[0] : best[1]]), pts[best[1]]
        plain = strip_shortest_path(mesh, a, [p.verts for p in run], b)
        got = CurveSmoother(mesh)._geodesic_run(
            a,
            [p.verts for p in run],
            list(range(len(run))),
            b,
            np.full(len(run), 1e9),
            np.zeros((len(run), 3)),
        )
        if plain is None or got is None:
            continue

        def length(seq):
            X = np.array([p.position(mesh.V) for p in [a, *seq, b]])
            return float(np.linalg.norm(np.diff(X, axis=0), axis=1).sum())

        assert length(got[0]) <= length(plain) * (1 + 1e-12)
        checked += 1
    assert checked >= 2


def _brute_force_length(A, B, portals):
    """Shortest path from A to B through the portals by Dijkstra over the visibility graph of the portal end
    points: a straight piece between two of them is allowed when it crosses every portal in between within
    that portal's segment. Slow (cubic), independent of the funnel."""
    import heapq

    m = len(portals)
    nodes = (
        [(-1, A)] + [(i, p[1]) for i, p in enumerate(portals)] + [(i, p[3]) for i, p in enumerate(portals)]
    )
    nodes.append((m, B))

    def visible(i, p, j, q):
        for k in range(i + 1, j):
            L, R = portals[k][1], portals[k][3]
            d = (q[0] - p[0], q[1] - p[1])
            e = (R[0] - L[0], R[1] - L[1])
            den = d[0] * e[1] - d[1] * e[0]
            if abs(den) < 1e-15:
                return False
            t = ((L[0] - p[0]) * d[1] - (L[1] - p[1]) * d[0]) / den
            lam = ((L[0] - p[0]) * e[1] - (L[1] - p[1]) * e[0]) / den
            if not (-1e-9 <= t <= 1 + 1e-9 and -1e-9 <= lam <= 1 + 1e-9):
                return False
        return True

    dist, heap = {0: 0.0}, [(0.0, 0)]
    while heap:
        d0, u = heapq.heappop(heap)
        if d0 > dist.get(u, math.inf):
            continue
        iu, pu = nodes[u]
        if iu == m:
            return d0
        for v, (iv, pv) in enumerate(nodes):
            if iv > iu and visible(iu, pu, iv, pv):
                nd = d0 + math.dist(pu, pv)
                if nd < dist.get(v, math.inf):
                    dist[v] = nd
                    heapq.heappush(heap, (nd, v))
    return math.inf


@pytest.mark.parametrize("seed", [0, 1])
def test_funnel_matches_brute_force_on_the_strips_of_real_runs(seed, monkeypatch):
    """Every strip that straighten="sleeve" builds in a run (edge portals and the fans of vertex points, on
    jittered grids, saddles and spheres): the funnel's path is as short as the brute-force shortest path
    through the strip (a fan round a bend once made the funnel bend at the fan's far vertices)."""
    from meshlines import _kernels_sleeve as ks
    from meshlines import sleeve
    from meshlines.initial_curves import dijkstra_curve
    from meshlines.methods import lawonn2014, smooth_curve
    from meshlines.testing import icosphere

    strips = []
    plain = sleeve.strip_shortest_path

    def record(mesh, a, edges, b):
        if len(edges) <= 45 and len(strips) < 40:
            strips.append((mesh, a, list(edges), b))
        return plain(mesh, a, edges, b)

    monkeypatch.setattr(lawonn2014, "strip_shortest_path", record)
    monkeypatch.setattr(lawonn2014._Run, "_sleeve_engine", "python")
    rng = np.random.default_rng(seed)
    meshes = [
        graph_grid(13, rng=rng, jitter=0.3, height=lambda x, y: 0.3 * np.sin(2 * x) * np.cos(3 * y)),
        graph_grid(13, height=lambda x, y: 0.3 * (x * x - y * y)),
        icosphere(2),
    ]
    for mesh in meshes:
        interior = np.flatnonzero(~mesh.is_boundary_vertex)
        curve = dijkstra_curve(mesh, rng.choice(interior, size=3, replace=False))
        smooth_curve(mesh, curve, t=0.0, tau=0.0, iterations=4, rings=8, step="desired", straighten="sleeve")
    assert len(strips) >= 10
    for mesh, a, edges, b in strips:
        faces = strip_faces(mesh, a, edges, b)
        if faces is None:
            continue
        A, B, portals = sleeve.unfold_strip(mesh, a, edges, faces, b)
        bends = funnel(A, B, portals)
        corners = [A] + [bd[2] for bd in bends] + [B]
        got = sum(math.dist(p, q) for p, q in zip(corners, corners[1:]))
        ref = _brute_force_length(A, B, portals)
        assert got == pytest.approx(ref, rel=1e-9, abs=1e-12)
        # the compiled funnel of meshlines._kernels_sleeve on the same portals
        m = len(portals)
        LV = np.array([p[0] for p in portals], np.int64)
        RV = np.array([p[2] for p in portals], np.int64)
        LX = np.array([p[1] for p in portals], float)
        RX = np.array([p[3] for p in portals], float)
        bi, bv, bx = np.empty(2 * m + 2, np.int64), np.empty(2 * m + 2, np.int64), np.empty((2 * m + 2, 2))
        nb = ks._funnel(A[0], A[1], B[0], B[1], m, LV, RV, LX, RX, bi, bv, bx)
        corners = [A] + [tuple(bx[t]) for t in range(nb)] + [B]
        assert sum(math.dist(p, q) for p, q in zip(corners, corners[1:])) == pytest.approx(
            ref, rel=1e-9, abs=1e-12
        )
