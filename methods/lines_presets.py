"""Parameter presets of the feature-line methods: ``preset="rtsc"`` reproduces rtsc 1.6.

rtsc (S. Rusinkiewicz and D. DeCarlo, "Real-time suggestive contours", version 1.6, file ``rtsc.cc`` and
``apparentridge.cc``; GPL) is the reference implementation most line drawings in the literature were made
with. Its rules are paraphrased here, never copied; each entry of :data:`RTSC` says which rule it follows.

Every threshold of rtsc is a dimensionless number divided by a power of its *feature size*
(:func:`meshlines.lines.rtsc_feature_size`, ``compute_feature_size``: 1 % of the reciprocal of the 10th
percentile of ``|k1|, |k2|`` over 500 vertices drawn by its own random generator, at most 5 % of the
bounding-sphere radius): curvature thresholds by ``fs``, thresholds on squared curvatures and on curvature
derivatives by ``fs²``. The presets therefore use ``scale="rtsc"``. rtsc filters per point (or per segment)
and never by line integrals, skips no boundary rings and has no umbilic test for ridges.

What a preset cannot reproduce is said in the method's docstring (rtsc's back-face culling of view-independent
lines while drawing, which the drawings' hidden-line removal replaces).

Examples
--------
>>> rtsc_preset("suggestive_contours")["threshold"], rtsc_preset("ridges_valleys")["min_strength"]
(0.01, 0.1)
"""

from __future__ import annotations

import math

__all__ = ["PRESETS", "RTSC", "rtsc_preset", "preset_params"]

PRESETS = ("rtsc",)

#: rtsc 1.6's parameters per method, with the rule each one follows (the values of ``rtsc.cc``'s globals
#: ``sug_thresh = 0.01``, ``sh_thresh = 0.02``, ``ph_thresh = 0.04``, ``rv_thresh = 0.1``,
#: ``ar_thresh = 0.1``, ``niso = 20``, ``draw_faded = 1``, ``use_hermite = 0``).
RTSC = {
    # compute_perview: the test D_w κ_r sinθ/cosθ − sug_thresh/fs² > 0; draw_isolines with a fade of
    # 0.03/fs² (alpha = num/(num + fade·den)); linear zero finding (use_hermite = 0); every face but the
    # all-back-facing ones (do_bfcull in the main pass), no boundary rings skipped
    "suggestive_contours": {
        "threshold": 0.01,
        "fade": 0.03,
        "scale": "rtsc",
        "min_angle": 0.0,
        "boundary_rings": -1,
        "interpolation": "linear",
    },
    # compute_perview: shtest = −(D_w κ_r tanθ) − sh_thresh/fs²; the same fade 0.03/fs²
    "suggestive_highlights": {
        "threshold": 0.02,
        "fade": 0.03,
        "scale": "rtsc",
        "min_angle": 0.0,
        "boundary_rings": -1,
        "interpolation": "linear",
    },
    # draw_face_ridges / draw_segment_ridge: κ1 of one sign at all three corners, zero crossings of
    # dcurv[0] = D_e1 κ1 along edges, the extremum test, and per segment |κ1| − rv_thresh/fs clipped at 0:
    # a segment is dropped when both ends are below rv_thresh/fs = 0.1/fs; no line integral, no umbilic
    # or angle test, no boundary rings
    "ridges_valleys": {
        "threshold": 0.0,
        "min_strength": 0.1,
        "scale": "rtsc",
        "derivative": "tensor",
        "umbilic": 0.0,
        "max_angle": None,
        "boundary_rings": -1,
    },
    # draw_face_app_ridges: faces with q1 ≤ ar_thresh/fs² at all corners are rejected and segments whose
    # ends are both below it dropped; rtsc's q1 is the square of this package's (a curvature), hence
    # threshold = √0.1 in units of 1/fs; back-face culling is compiled out (#if 0) in rtsc; no integral
    "apparent_ridges": {
        "threshold": math.sqrt(0.1),
        "scale": "rtsc",
        "min_integral": 0.0,
        "derivative": "gradient",
        "maximum_test": True,
        "cull_backfaces": False,
        "boundary_rings": -1,
    },
    # draw_face_ph: strength (κ1² − κ2²)·(n·v) above ph_thresh/fs², e1 flipped to the corner of largest
    # |κ1| and the face given up beyond 45°, κ1 ≥ 0 (ridge) or ≤ 0 (valley) at all corners (test_ph)
    "principal_highlights": {
        "threshold": 0.04,
        "scale": "rtsc",
        "kind": "both",
        "max_angle": 45.0,
        "cull_backfaces": True,
        "boundary_rings": -1,
    },
    # draw_isophotes: niso = 20 levels j/20, faces culled when back-facing at all corners
    "isophotes": {"levels": 20, "cull_back": True},
    # draw_mesh: contours drawn where κ_r > 0 (test_c = 1, "draw_isolines(ndotv, kr, ...)"), one width
    "contours": {"kind": "smooth", "trim_inside": True, "strength": "unit"},
    # draw_misc: K = curv1·curv2 and H = (curv1 + curv2)/2 zero sets, untested (back faces are culled while
    # drawing; the drawings' hidden-line removal does that here)
    "curvature_zero_lines": {"min_strength": 0.0, "boundary_rings": -1},
}


def rtsc_preset(method):
    """A copy of rtsc 1.6's parameters for ``method`` (a registry name); see :data:`RTSC`.

    Raises
    ------
    ValueError
        ``method`` has no rtsc counterpart (PELs, Laplacian lines, demarcating curves, crease lines and the
        image-space lines are not in rtsc).
    """
    if method not in RTSC:
        raise ValueError(
            f"preset: rtsc 1.6 has no counterpart of {method!r}; the rtsc preset exists for {sorted(RTSC)}"
        )
    return dict(RTSC[method])


def preset_params(method, preset, params):
    """``params`` with the values of ``preset`` (None: unchanged) for ``method``.

    The preset's values replace the given ones for the parameters it sets; to change one of them, pass the
    preset's parameters explicitly (``f(mesh, **{**rtsc_preset(name), "threshold": 0.02})``).
    """
    if preset is None:
        return dict(params)
    if not isinstance(preset, str) or preset not in PRESETS:
        raise ValueError(f"preset: unknown preset {preset!r}; choose None or one of {list(PRESETS)}")
    return {**params, **rtsc_preset(method)}
