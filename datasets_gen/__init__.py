"""Synthetic and reference data for meshlines: the random cubic height fields and noise of the curve-smoothing
study, initial curves, refinement, analytic surfaces with exact curvature, marching-cubes phantoms and the
catalogue of the shared real meshes.

Import as ``meshlines.datasets_gen``. Every generator takes and returns plain arrays (``V (n, 3) float64``,
``F (m, 3) int64``, counter-clockwise faces with outward / upward normals); small result objects
(:class:`PolynomialSurface`, :class:`AnalyticSurface`, :class:`PhantomMesh`) only bundle such arrays.
Randomness enters only through ``rng`` (None, an int seed or a ``numpy.random.Generator``).

Curvature sign convention, for every generator here: S = dn, so a sphere with outward normals has
k1 = k2 = +1/R (as in ``docs/feature-lines.md``); graphs use the upward normal, so at a critical point
of z = f(x, y) the principal curvatures are the eigenvalues of −Hess f. Principal curvatures are ordered
k1 ≥ k2 by signed value.
"""

from .analytic import AnalyticSurface, cylinder, ellipsoid, polynomial_graph, saddle, sphere, torus
from .catalogue import RealMesh, find_real_mesh, real_mesh_catalogue
from .initial_curves import (
    random_control_vertices,
    staircase_path,
    table1_initial_path,
    table1_reference_path,
    zigzag_path,
)
from .noise import geometric_noise, normal_jitter, parametric_noise, tangential_jitter
from .phantoms import PhantomMesh, bone_phantom, frog_tissue_phantom, vessel_aneurysm_phantom
from .polynomial_surface import (
    PolynomialSurface,
    PrincipalCurvatures,
    cubic_polynomial_surface,
    grid_index,
    random_cubic_coefficients,
    random_cubic_surface,
)
from .subdivision import remesh_isotropic, subdivide_midpoint

__all__ = [
    # polynomial height fields (docs/method.md §3.2)
    "PolynomialSurface",
    "PrincipalCurvatures",
    "cubic_polynomial_surface",
    "grid_index",
    "random_cubic_coefficients",
    "random_cubic_surface",
    # noise
    "geometric_noise",
    "normal_jitter",
    "parametric_noise",
    "tangential_jitter",
    # refinement
    "remesh_isotropic",
    "subdivide_midpoint",
    # analytic surfaces with exact curvature
    "AnalyticSurface",
    "cylinder",
    "ellipsoid",
    "polynomial_graph",
    "saddle",
    "sphere",
    "torus",
    # initial curves (docs/method.md §3.3)
    "random_control_vertices",
    "staircase_path",
    "table1_initial_path",
    "table1_reference_path",
    "zigzag_path",
    # phantoms
    "PhantomMesh",
    "bone_phantom",
    "frog_tissue_phantom",
    "vessel_aneurysm_phantom",
    # real meshes
    "RealMesh",
    "find_real_mesh",
    "real_mesh_catalogue",
]
