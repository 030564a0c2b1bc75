"""The accepted numeric range of a mesh: inside it the results do not depend on the scale, outside it the mesh
is refused in one line.

``meshlines.mesh`` accepts coordinates up to ``MAX_COORDINATE`` (1e75) and edge lengths in
[``MIN_EDGE_LENGTH``, ``MAX_EDGE_LENGTH``] = [1e-73, 1e71]; the argument is in the comment next to those
constants. Here the same mesh is run at the scales 2^-232 (1.45e-70), 1 and 2^233 (1.38e70) and at both limits of
the range (shortest edge in [1e-73, 2e-73), longest edge in (0.5e71, 1e71]) through view-independent lines
(crease lines, ridges and valleys), a view-dependent method (contours), the smoothing method (K0 and K) and the
mesh summary: every result equals the unit-scale one to relative 1e-9 (lengths and areas after dividing by the
scale). Powers of two scale the input exactly, so any difference is the arithmetic's; the decimal scales 1e-70
and 1e70 round every coordinate once (relative 1e-16), which the well-conditioned results (K, creases,
contours) do not notice. Just outside the range the mesh is refused with a message naming the limit.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from meshlines import Mesh
from meshlines.initial_curves import dijkstra_curve
from meshlines.mesh import MAX_EDGE_LENGTH, MIN_EDGE_LENGTH, _edge_length_range
from meshlines.methods import CurveSmoother, contours, crease_lines, ridges_valleys
from meshlines.testing import icosphere

RTOL = 1e-9


def _shape():
    """An icosphere stretched to an ellipsoid with a flat cut (a crease ring), about 1,300 faces."""
    m = icosphere(3)
    V = np.asarray(m.V, dtype=float) * [1.0, 0.7, 0.5]
    V[:, 2] = np.minimum(V[:, 2], 0.3)
    V[:, 0] += 0.05 * np.sin(5 * V[:, 1])  # break the symmetry, so ties cannot hide differences
    return V, np.asarray(m.F)


def _run(V, F, s):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow/underflow warning is a failure
        mesh = Mesh(V * s, F)
        out = {"area": mesh.face_areas.sum() / s**2, "edge_mean": mesh.mean_edge_length / s}
        for name, ls in (
            ("creases", crease_lines(mesh, angle=30.0)),
            ("ridges", ridges_valleys(mesh)),
            ("contours", contours(mesh, view=(0.3, 0.2, 1.0))),
        ):
            order = np.lexsort((ls.bary[:, 0, 0], ls.faces))
            out[name] = (ls.faces[order], ls.bary[order], ls.total_length / s)
        curve = dijkstra_curve(mesh, [3, 200, 400], closed=True)
        res = CurveSmoother(mesh).smooth(curve, t=0.1, tau=0.1, iterations=20, rings=2)
        out["K0"], out["K"] = res.K0, res.K
    return out


@pytest.fixture(scope="module")
def reference():
    V, F = _shape()
    return V, F, _run(V, F, 1.0)


def _lo_hi(V, F):
    return _edge_length_range(V, F)


def _scales(V, F):
    lo, big = _lo_hi(V, F)
    return {
        "1e-70": 2.0**-232,  # 1.45e-70
        "1e70": 2.0**233,  # 1.38e70
        "lower limit": 2.0 ** np.ceil(np.log2(MIN_EDGE_LENGTH / lo)),  # shortest edge in [1e-73, 2e-73)
        "upper limit": 2.0 ** np.floor(np.log2(MAX_EDGE_LENGTH / big)),  # longest edge in (0.5e71, 1e71]
    }


@pytest.mark.parametrize("which", ["1e-70", "1e70", "lower limit", "upper limit"])
def test_same_lines_and_K_at_every_scale_of_the_range(reference, which):
    V, F, ref = reference
    s = _scales(V, F)[which]
    got = _run(V, F, s)
    assert min(len(ref[k][0]) for k in ("creases", "ridges", "contours")) >= 10, {
        k: len(ref[k][0]) for k in ref if k in ("creases", "ridges", "contours")
    }
    for key in ("area", "edge_mean", "K0", "K"):
        assert got[key] == pytest.approx(ref[key], rel=RTOL), key
    for key in ("creases", "ridges", "contours"):
        f0, b0, L0 = ref[key]
        f1, b1, L1 = got[key]
        assert np.array_equal(f0, f1), f"{key}: other faces at scale {s:g}"
        np.testing.assert_allclose(b1, b0, rtol=0, atol=RTOL, err_msg=key)
        assert L1 == pytest.approx(L0, rel=RTOL), key


@pytest.mark.parametrize("s", [1e-70, 1e70])
def test_decimal_scales_same_K_creases_contours(reference, s):
    V, F, ref = reference
    got = _run(V, F, s)
    for key in ("area", "edge_mean", "K0", "K"):
        assert got[key] == pytest.approx(ref[key], rel=RTOL), key
    for key in ("creases", "contours"):
        assert np.array_equal(ref[key][0], got[key][0]), key
        np.testing.assert_allclose(got[key][1], ref[key][1], rtol=0, atol=RTOL, err_msg=key)
        assert got[key][2] == pytest.approx(ref[key][2], rel=RTOL), key


def test_coordinates_beyond_the_range_refused():
    V, F = _shape()
    with pytest.raises(ValueError, match="coordinates up to 2e\\+75 .*only up to 1e\\+75"):
        Mesh(V + [2e75, 0, 0], F, name="far.off")


@pytest.mark.parametrize("side", ["below", "above"])
def test_refused_just_outside_the_range(side):
    V, F = _shape()
    lo, big = _lo_hi(V, F)
    if side == "below":
        s, match = MIN_EDGE_LENGTH / lo * 0.9, "edges of at least 1e-73"
    else:
        s, match = MAX_EDGE_LENGTH / big * 1.1, "edges up to 1e\\+71"
    with pytest.raises(ValueError, match=match) as e:
        Mesh(V * s, F, name="scaled.off")
    assert str(e.value).startswith("scaled.off.V: ") and "\n" not in str(e.value)


@pytest.mark.parametrize("s", [1e-78, 1e78, 1e-100, 1e100])
def test_the_issue_scales_are_refused_not_silently_wrong(s):
    V, F = _shape()
    with pytest.raises(ValueError, match="rescale"):
        Mesh(V * s, F)


def test_all_coincident_vertices_refused():
    with pytest.raises(ValueError, match="zero length"):
        Mesh([[1.0, 1, 1]] * 3, [[0, 1, 2]], allow_degenerate=True)
