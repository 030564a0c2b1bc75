"""Small deterministic meshes for tests and examples (grids, height fields, icospheres, tori).

They are plain constructions, independent of :mod:`meshlines.datasets_gen`, so tests of the generators and
of the methods do not depend on each other; third-party method packages can use them in their own tests,
together with ``meshlines.testing.conformance`` (:mod:`meshlines.conformance`), the checks every built-in
method passes: ``conformance.check_lines_method("my_lines")``, ``conformance.check_smoother("my_smoother")``.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from . import conformance  # the interface checks of registry entries, for plugin authors' tests
from .mesh import Mesh

if TYPE_CHECKING:
    from .surface_curve import SurfaceCurve

# importable as ``meshlines.testing.conformance`` too (``from meshlines.testing.conformance import ...``)
sys.modules.setdefault(__name__ + ".conformance", conformance)

__all__ = [
    "conformance",
    "grid",
    "height_field",
    "icosphere",
    "torus",
    "graph_grid",
    "cubic_height",
    "zigzag_path",
    "vertex_curve",
]


def grid(
    n: int, h: float = 1.0, *, alternate: bool = False, origin: tuple[float, float] = (0.0, 0.0)
) -> tuple[np.ndarray, np.ndarray]:
    """Planar (n+1) x (n+1) vertex grid with spacing h: ``(V, F)``; ``alternate`` flips every other diagonal."""
    k = n + 1
    i, j = np.meshgrid(np.arange(k), np.arange(k))
    V = np.c_[origin[0] + h * i.ravel(), origin[1] + h * j.ravel(), np.zeros(k * k)]
    F = []
    for r in range(n):
        for c in range(n):
            a, b, d, e = r * k + c, r * k + c + 1, (r + 1) * k + c, (r + 1) * k + c + 1
            F += [(a, b, d), (b, e, d)] if alternate and (r + c) % 2 else [(a, b, e), (a, e, d)]
    return V, np.asarray(F)


def height_field(n: int = 24, seed: int = 1, noise: float = 0.2) -> tuple[Mesh, int]:
    """A cubic height field over [-1, 1]^2 with parametric noise of `noise` grid spacings."""
    h = 2.0 / n
    V, F = grid(n, h, origin=(-1.0, -1.0))
    x, y = V[:, 0].copy(), V[:, 1].copy()
    V[:, 2] = 0.2 * x**2 - 0.1 * x * y + 0.15 * y**3
    V[:, :2] += np.random.default_rng(seed).uniform(-noise * h, noise * h, (len(V), 2))
    return Mesh(V, F), n + 1


def icosphere(level: int) -> Mesh:
    """Unit icosphere refined ``level`` times (vertices projected onto the sphere), as a Mesh."""
    g = (1 + 5**0.5) / 2
    V = [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g), (0, -1, -g), (0, 1, -g),
         (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]  # fmt: skip
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
         (6, 2, 10), (8, 6, 7), (9, 8, 1)]  # fmt: skip
    V = [np.asarray(v, float) / np.linalg.norm(v) for v in V]
    for _ in range(level):
        mid: dict[tuple[int, int], int] = {}
        newF: list[tuple[int, int, int]] = []

        def m(a, b, mid=mid):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = V[a] + V[b]
                V.append(p / np.linalg.norm(p))
                mid[key] = len(V) - 1
            return mid[key]

        for a, b, c in F:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            newF += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        F = newF
    return Mesh(np.array(V), np.array(F))


def torus(n_major: int = 24, n_minor: int = 10, R: float = 2.0, r: float = 0.7) -> Mesh:
    """Torus with ``n_major`` × ``n_minor`` vertices, radii ``R`` and ``r``, as a Mesh."""
    u, w = np.meshgrid(
        np.arange(n_major) * 2 * np.pi / n_major, np.arange(n_minor) * 2 * np.pi / n_minor, indexing="ij"
    )
    V = np.c_[((R + r * np.cos(w)) * np.cos(u)).ravel(), ((R + r * np.cos(w)) * np.sin(u)).ravel(),
              (r * np.sin(w)).ravel()]  # fmt: skip

    def idx(i, j):
        return (i % n_major) * n_minor + (j % n_minor)

    F = []
    for i in range(n_major):
        for j in range(n_minor):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            F += [(a, b, c), (a, c, d)]
    return Mesh(V, np.array(F))


def graph_grid(
    n: int = 21,
    extent: float = 1.0,
    height: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
    rng: np.random.Generator | None = None,
    jitter: float = 0.0,
    alternating: bool = False,
) -> Mesh:
    """An n × n vertex grid over [−extent, extent]², lifted to ``z = height(x, y)`` (flat when None), as a Mesh.

    Vertex (i, j) has id ``j * n + i``; cells are split along the (i, j)–(i+1, j+1) diagonal, or in a
    checkerboard with ``alternating``. With ``rng`` and ``jitter`` the interior vertices move by
    U[−jitter, jitter] grid spacings in x and y (the boundary stays a square).
    """
    xs = np.linspace(-extent, extent, n)
    X, Y = np.meshgrid(xs, xs)
    x, y = X.ravel(), Y.ravel()
    if jitter and rng is not None:
        h = xs[1] - xs[0]
        inner = (np.abs(x) < extent - 1e-9) & (np.abs(y) < extent - 1e-9)
        x = x + inner * rng.uniform(-jitter, jitter, x.size) * h
        y = y + inner * rng.uniform(-jitter, jitter, y.size) * h
    z = np.zeros_like(x) if height is None else height(x, y)
    F = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            if alternating and (i + j) % 2:
                F += [[a, a + 1, a + n], [a + 1, a + n + 1, a + n]]
            else:
                F += [[a, a + 1, a + n + 1], [a, a + n + 1, a + n]]
    return Mesh(np.c_[x, y, z], F)


def cubic_height(coeffs: Sequence[float]) -> Callable[[Any, Any], Any]:
    """The cubic f(x, y) = Ax² + Bxy + Cy² + Dx³ + Ex²y + Fxy² + Gy³ of the Table 1 surfaces, as a function."""
    A, B, C, D, E, F_, G = coeffs

    def f(x, y):
        return A * x * x + B * x * y + C * y * y + D * x**3 + E * x * x * y + F_ * x * y * y + G * y**3

    return f


def zigzag_path(n: int = 41, start: tuple[int, int] = (2, 11)) -> list[int]:
    """Vertex ids of the (h h d d) × 9 zig-zag on a same-diagonal :func:`graph_grid` (h: +x edge, d: diagonal)."""
    i, j = start
    path = [j * n + i]
    for _ in range(9):
        for step in "hhdd":
            i += 1
            j += step == "d"
            path.append(j * n + i)
    return path


def vertex_curve(mesh: Mesh, path: Sequence[int], closed: bool = False) -> SurfaceCurve:
    """A SurfaceCurve of the vertex points ``path`` (no Dijkstra: consecutive ids must share an edge)."""
    from .surface_curve import SurfaceCurve, SurfacePoint

    return SurfaceCurve(mesh, [SurfacePoint.vertex(v) for v in path], closed=closed)
