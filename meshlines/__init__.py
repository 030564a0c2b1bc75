"""meshlines: lines on triangle meshes.

The kernel (this package) holds the mesh, surface points and curves, discrete differential geometry, IO,
validation, the registry and the command line. Role subpackages: :mod:`meshlines.methods`,
:mod:`meshlines.baselines`, :mod:`meshlines.metrics`, :mod:`meshlines.datasets_gen`, :mod:`meshlines.studies`,
:mod:`meshlines.reports`.

The names below are imported on first use (PEP 562), so ``import meshlines`` and the command line start
without loading NumPy and SciPy.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: public name -> the module that defines it
_LAZY = {
    "Mesh": "mesh",
    "OneRing": "mesh",
    "MeshError": "_validation",
    "SurfacePoint": "surface_curve",
    "SurfaceCurve": "surface_curve",
    "CurveError": "surface_curve",
    "geodesic_curvature": "geometry",
    "geodesic_curvatures": "geometry",
    "total_geodesic_curvature": "geometry",
}

__all__ = [
    "Mesh",
    "OneRing",
    "MeshError",
    "SurfacePoint",
    "SurfaceCurve",
    "CurveError",
    "geodesic_curvature",
    "geodesic_curvatures",
    "total_geodesic_curvature",
    "__version__",
]

if TYPE_CHECKING:  # the type checker and IDEs see the names as ordinary imports
    from ._validation import MeshError
    from .geometry import geodesic_curvature, geodesic_curvatures, total_geodesic_curvature
    from .mesh import Mesh, OneRing
    from .surface_curve import CurveError, SurfaceCurve, SurfacePoint


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'meshlines' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
