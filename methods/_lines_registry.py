"""Registration of the feature-line entries (role ``"lines"``).

``meshlines.methods.__init__`` calls :func:`register_all` so that the registry lists the four feature-line
methods (the survey's, rtsc's suggestive and principal highlights, isophotes and K = 0 / H = 0 lines); calling
it again is harmless.

Examples
--------
>>> from meshlines import registry
>>> from meshlines.methods._lines_registry import register_all
>>> names = [cls.name for cls in register_all()]
>>> names[:4]
['contours', 'crease_lines', 'ridges_valleys', 'demarcating_curves']
>>> {"suggestive_contours", "apparent_ridges", "photic_extremum_lines", "laplacian_lines"} <= set(names)
True
>>> {"contours", "crease_lines"} <= set(registry.available(role="lines"))
True
"""

from __future__ import annotations

from meshlines.registry import register

from .lines_apparent import ApparentRidges
from .lines_contours import Contours
from .lines_creases import CreaseLines
from .lines_demarcating import DemarcatingCurves
from .lines_isophotes import Isophotes
from .lines_laplacian import LaplacianLines
from .lines_pel import PhoticExtremumLines
from .lines_principal import CurvatureZeroLines, PrincipalHighlights
from .lines_ridges import RidgesValleys
from .lines_suggestive import SuggestiveContours, SuggestiveHighlights

__all__ = ["register_all", "LINE_ENTRIES"]

LINE_ENTRIES = (
    Contours,
    CreaseLines,
    RidgesValleys,
    DemarcatingCurves,
    SuggestiveContours,
    SuggestiveHighlights,
    Isophotes,
    PhoticExtremumLines,
    LaplacianLines,
    ApparentRidges,
    PrincipalHighlights,
    CurvatureZeroLines,
)


def register_all():
    """Register the feature-line entries; returns the registered classes (idempotent)."""
    for cls in LINE_ENTRIES:
        register(cls)
    return list(LINE_ENTRIES)
