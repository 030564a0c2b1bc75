"""Shared references of the illumination-line tests (tests/lines/test_pel.py, test_laplacian_lines.py):
the light, test surfaces and the closed-form shading slope of an elliptic cylinder.

Importable from the tests because ``pyproject.toml`` puts ``tests/support`` on pytest's ``pythonpath``.
"""

import numpy as np

import meshlines.datasets_gen as dg
from meshlines import Mesh

LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def sphere_mesh(level, R=1.0):
    s = dg.sphere(R, subdivisions=level)
    return Mesh(s.V, s.F)


def jittered_sphere(level, jitter, seed=0):
    """Icosphere with vertices moved randomly along the unit sphere (an irregular triangulation)."""
    s = dg.sphere(1.0, subdivisions=level)
    h = Mesh(s.V, s.F).mean_edge_length
    V = s.V + np.random.default_rng(seed).uniform(-jitter * h, jitter * h, s.V.shape)
    return Mesh(V / np.linalg.norm(V, axis=1, keepdims=True), s.F)


def elliptic_cylinder(a, b, n_around, height=2.0):
    """x = a cos t, y = b sin t, |z| ≤ height/2, about square triangles."""
    spacing = 2 * np.pi * np.sqrt((a * a + b * b) / 2) / n_around
    c = dg.cylinder(1.0, height, n_around=n_around, n_along=int(round(height / spacing)) + 1)
    return Mesh(c.V * np.array([a, b, 1.0]), c.F)


def cylinder_slope(a, b, light):
    """``df/ds(t)`` for ``f = n·l`` on the elliptic cylinder, ``s`` the arc length around it (closed form)."""
    lx, ly = unit(light)[:2]

    def F1(t):
        q = np.sqrt(a * a * np.sin(t) ** 2 + b * b * np.cos(t) ** 2)
        A = b * lx * np.cos(t) + a * ly * np.sin(t)
        At = -b * lx * np.sin(t) + a * ly * np.cos(t)
        qt = (a * a - b * b) * np.sin(t) * np.cos(t) / q
        return (At / q - A * qt / q**2) / q

    return F1


def arc_distance_to_roots(P, a, b, roots):
    """Arc-length distance of points on the elliptic cylinder to the nearest ruling ``t = root``, and which."""
    t = np.mod(np.arctan2(P[:, 1] / b, P[:, 0] / a), 2 * np.pi)
    dt = np.abs(np.mod(t[:, None] - roots[None] + np.pi, 2 * np.pi) - np.pi)
    j = np.argmin(dt, axis=1)
    q = np.sqrt(a * a * np.sin(roots[j]) ** 2 + b * b * np.cos(roots[j]) ** 2)
    return dt[np.arange(len(t)), j] * q, j


def hausdorff(P, Q):
    d = np.linalg.norm(P[:, None, :] - Q[None, :, :], axis=2)
    return max(d.min(axis=1).max(), d.min(axis=0).max())
