"""Initial curves of the synthetic experiment (docs/method.md §3.3)."""

import json
from pathlib import Path

import numpy as np
import pytest

from meshlines.datasets_gen import (
    cubic_polynomial_surface,
    random_control_vertices,
    staircase_path,
    table1_initial_path,
    table1_reference_path,
    zigzag_path,
)

SHARED_REF = Path(__file__).resolve().parents[3] / "shared" / "reference" / "table1_initial_curve.json"


@pytest.fixture(scope="module")
def grid():
    s = cubic_polynomial_surface(np.zeros(7))
    E = np.sort(np.concatenate([s.F[:, [0, 1]], s.F[:, [1, 2]], s.F[:, [2, 0]]]), axis=1)
    return s, set(map(tuple, np.unique(E, axis=0).tolist()))


def _steps_are_edges(path, edges):
    return all((min(a, b), max(a, b)) in edges for a, b in zip(path[:-1], path[1:], strict=True))


def _turning(path, V):
    """Flat turning angles at the interior vertices (radians)."""
    d = np.diff(V[path, :2], axis=0)
    ang = np.arctan2(d[:, 1], d[:, 0])
    t = np.diff(ang)
    return np.abs((t + np.pi) % (2 * np.pi) - np.pi)


def _chord_distance(path, V):
    P = V[path, :2]
    u = (P[-1] - P[0]) / np.linalg.norm(P[-1] - P[0])
    r = P - P[0]
    return np.abs(r[:, 0] * u[1] - r[:, 1] * u[0]).max()


def test_default_zigzag(grid):
    s, edges = grid
    p = zigzag_path()
    assert p.dtype == np.int64 and p.size == 37
    assert _steps_are_edges(p, edges)
    i, j = p % 41, p // 41
    assert (i[0], j[0], i[-1], j[-1]) == (2, 11, 38, 29)
    assert (i.min() + i.max()) / 2 == 20 and (j.min() + j.max()) / 2 == 20  # centred
    t = _turning(p, s.V)
    np.testing.assert_allclose(np.sort(t)[-17:], np.pi / 4, atol=1e-12)  # 17 turns of 45 degrees
    assert np.sum(t > 1e-9) == 17
    np.testing.assert_allclose(t.sum(), 17 * np.pi / 4, atol=1e-12)
    L = np.linalg.norm(np.diff(s.V[p], axis=0), axis=1).sum()
    np.testing.assert_allclose(L, 18 * 0.05 + 18 * 0.05 * np.sqrt(2), rtol=1e-12)
    assert len(np.unique(p)) == p.size


@pytest.mark.parametrize(
    "variant, points, turns, turn_angle, chord",
    [
        ("hhdd9", 37, 17, np.pi / 4, 0.045),
        ("hd9", 19, 17, np.pi / 4, 0.022),
        ("hhd12", 37, 23, np.pi / 4, 0.032),
        ("hhhddd6", 37, 11, np.pi / 4, 0.067),
        ("hhvv7", 29, 13, np.pi / 2, 0.071),
        ("hV5", 11, 9, np.pi / 2, 0.035),
    ],
)
def test_variants_match_the_spec_table(grid, variant, points, turns, turn_angle, chord):
    """Point counts and chord distances of the zig-zag table of docs/method.md §3.3, turn counts from the
    patterns."""
    s, edges = grid
    p = table1_initial_path(variant)
    assert p.size == points and _steps_are_edges(p, edges)
    t = _turning(p, s.V)
    assert np.sum(t > 1e-9) == turns
    np.testing.assert_allclose(t[t > 1e-9], turn_angle, atol=1e-12)
    assert abs(_chord_distance(p, s.V) - chord) < 0.0005


def test_staircases(grid):
    s, edges = grid
    d = staircase_path("diagonal")
    o = staircase_path("orthogonal")
    assert d.size == 19 and o.size == 11
    np.testing.assert_array_equal(d, table1_initial_path("hd9"))
    np.testing.assert_array_equal(o, table1_initial_path("hV5"))
    np.testing.assert_allclose(_turning(d, s.V).sum(), 17 * np.pi / 4, atol=1e-12)  # ~13.35 rad
    np.testing.assert_allclose(_turning(o, s.V).sum(), 9 * np.pi / 2, atol=1e-12)  # ~14.14 rad
    assert np.all(np.diff(o // 41) <= 0)  # -y steps
    d17 = staircase_path("diagonal", n_edges=17)
    assert d17.size == 18 and _steps_are_edges(d17, edges)
    assert np.sum(_turning(d17, s.V) > 1e-9) == 16


def test_reference_path(grid):
    s, edges = grid
    p = table1_reference_path()
    assert p.size == 47 and _steps_are_edges(p, edges)
    np.testing.assert_array_equal(table1_initial_path("reference47"), p)
    # (i, j) = (6, 14) is (x, y) = (-0.7, -0.3): the documented first control point
    np.testing.assert_allclose(s.V[p[0], :2], [-0.7, -0.3], atol=1e-15)
    np.testing.assert_allclose(s.V[p[-1], :2], [0.7, -0.3], atol=1e-15)
    assert np.any(np.all(np.isclose(s.V[p, :2], [0.0, 0.5]), axis=1))


@pytest.mark.skipif(not SHARED_REF.is_file(), reason="shared/reference folder not available")
def test_packaged_reference_equals_shared_file():
    """The packaged copy holds the shared file's data; only its status note cites the project's own docs."""
    packaged = Path(__file__).resolve().parents[2] / "meshlines" / "data" / "table1_initial_curve.json"
    ours, theirs = json.loads(packaged.read_text()), json.loads(SHARED_REF.read_text())
    assert ours.pop("status").endswith("see docs/method.md section 3.3 in the repository.")
    theirs.pop("status")
    assert ours == theirs
    ij = np.array(theirs["grid_ij"])
    np.testing.assert_array_equal(table1_reference_path(), ij[:, 1] * 41 + ij[:, 0])


def test_alternating_diagonals_are_checked():
    # on the "same" grid only the (+1, +1) diagonal is an edge
    with pytest.raises(ValueError, match="not an edge"):
        zigzag_path("ha", 2)
    # on the checkerboard grid the (+1, +1) step exists only from cells with i + j even
    p = zigzag_path("d", 1, start=(2, 2), n=9, diagonal="alternating")
    assert p.tolist() == [2 * 9 + 2, 3 * 9 + 3]
    with pytest.raises(ValueError, match="not an edge"):
        zigzag_path("d", 1, start=(2, 3), n=9, diagonal="alternating")
    # the anti-diagonal (+1, -1) from (2, 4) crosses cell (2, 3), where i + j is odd
    assert zigzag_path("a", 1, start=(2, 4), n=9, diagonal="alternating").tolist() == [4 * 9 + 2, 3 * 9 + 3]


def test_invalid_paths():
    with pytest.raises(ValueError, match="outside"):
        zigzag_path("h", 50)
    with pytest.raises(ValueError, match="more than once"):
        zigzag_path("hH", 1)
    with pytest.raises(ValueError, match="unknown step"):
        zigzag_path("hx", 1)
    with pytest.raises(ValueError, match="repeats"):
        zigzag_path("h", 0)
    with pytest.raises(TypeError, match="pattern"):
        zigzag_path(["h"], 1)
    with pytest.raises(ValueError, match="variant"):
        table1_initial_path("hhdd10")
    with pytest.raises(ValueError, match="kind"):
        staircase_path("spiral")
    with pytest.raises(ValueError, match="n"):
        table1_reference_path(n=20)


def test_random_control_vertices():
    p = random_control_vertices(6, rng=1)
    assert p.dtype == np.int64 and p.size == 6 and np.unique(p).size == 6
    i, j = p % 41, p // 41
    assert np.all((i >= 4) & (i <= 36) & (j >= 4) & (j <= 36))
    np.testing.assert_array_equal(p, random_control_vertices(6, rng=1))
    assert not np.array_equal(p, random_control_vertices(6, rng=2))
    all_pts = random_control_vertices(9, rng=0, n=5, margin=1)  # every interior vertex of a 5 x 5 grid
    assert sorted(all_pts.tolist()) == [6, 7, 8, 11, 12, 13, 16, 17, 18]
    with pytest.raises(ValueError, match="n_points"):
        random_control_vertices(10, n=5, margin=1)
    with pytest.raises(ValueError, match="margin"):
        random_control_vertices(1, n=5, margin=3)
