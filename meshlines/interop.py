"""Interoperability with pyvista, trimesh and meshio: meshes, curves and line sets in and out.

The conversions keep the data exactly: ``Mesh.from_pyvista(mesh.to_pyvista())`` and the trimesh round trip
give back bit-identical ``V`` (float64) and ``F`` (int64), in the same order and orientation (trimesh objects
are made with ``process=False``, so nothing is merged or reordered); ``Mesh(polydata)`` and
``Mesh(trimesh_obj)`` accept such an object as the one argument (:func:`surface_arrays`). The thin classmethods
:meth:`meshlines.Mesh.from_pyvista`, :meth:`~meshlines.Mesh.to_pyvista`, :meth:`~meshlines.Mesh.from_trimesh`
and :meth:`~meshlines.Mesh.to_trimesh` call these functions; :meth:`meshlines.SurfaceCurve.to_pyvista` and
:meth:`meshlines.lines.LineSet.to_pyvista` give polylines. Each optional package is imported on first use;
a missing one raises ``ImportError`` naming the extra to install.

:func:`read_with_meshio` reads every surface format meshio knows (``.vtu``, ``.msh``, ``.xdmf``, ``.med``,
...) and, through trimesh, glTF (``.glb``, ``.gltf``); :func:`meshlines.io.read_mesh` falls back to it for
extensions that its strict readers (OFF, OBJ, PLY, STL, VTK, VTP) do not handle.

Examples
--------
``Mesh(V, F)`` says what to do with another library's layout:

>>> print(input_hint(np.zeros((3, 3)), np.array([3, 0, 1, 2])))  # doctest: +ELLIPSIS
F: got a flat array of 4 integers that looks like pyvista's/VTK's face layout [3, i, j, k, 3, ...]; ...
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .lines import LineSet
    from .mesh import Mesh
    from .surface_curve import SurfaceCurve

__all__ = [
    "from_pyvista",
    "to_pyvista",
    "from_trimesh",
    "to_trimesh",
    "curve_to_pyvista",
    "lines_to_pyvista",
    "read_with_meshio",
    "meshio_extensions",
    "input_hint",
    "surface_arrays",
]

_INTEROP = "install the 'interop' extra: pip install 'meshlines[interop]'"
_RENDER = "install the 'render' extra: pip install 'meshlines[render]'"
# trimesh reads these, meshio does not
_TRIMESH_ONLY = (".glb", ".gltf", ".3mf", ".dae")


def _pyvista():
    try:
        import pyvista
    except ImportError as e:
        raise ImportError(f"pyvista is needed for this conversion ({e}); {_RENDER}") from e
    return pyvista


def _trimesh():
    try:
        import trimesh
    except ImportError as e:
        raise ImportError(f"trimesh is needed for this conversion ({e}); {_INTEROP}") from e
    return trimesh


def _meshio():
    try:
        import meshio
    except ImportError as e:
        raise ImportError(f"meshio is needed to read this format ({e}); {_INTEROP}") from e
    return meshio


# ------------------------------------------------------------------------------------------------------------
# meshes


def from_pyvista(data: Any, **mesh_kwargs: Any) -> Mesh:
    """A :class:`~meshlines.Mesh` from a pyvista ``PolyData`` (or an ``UnstructuredGrid`` of triangles).

    Parameters
    ----------
    data : pyvista.PolyData or pyvista.UnstructuredGrid
        A surface of triangles. Polygons are refused (call ``data.triangulate()`` first); lines and vertex
        cells of a ``PolyData`` are ignored.
    **mesh_kwargs
        Passed to :class:`~meshlines.Mesh` (``name``, ``allow_nonmanifold``, ``allow_degenerate``).

    Returns
    -------
    Mesh
        ``V`` is ``data.points`` as float64, ``F`` the triangles as int64, in the stored order.

    Raises
    ------
    TypeError
        If ``data`` is not a pyvista dataset.
    ValueError
        If it has faces that are not triangles, or cells that are not surface triangles.
    """
    from .mesh import Mesh

    V, F = _pyvista_arrays(data)
    return Mesh(V, F, **mesh_kwargs)


def _pyvista_arrays(data):
    pv = _pyvista()
    if isinstance(data, pv.PolyData):
        if data.n_faces == 0:
            raise ValueError("data: the PolyData has no faces (only points or lines?)")
        if not data.is_all_triangles:
            raise ValueError(
                "data: the PolyData has faces that are not triangles; call data.triangulate() first"
            )
        F = np.asarray(data.regular_faces, dtype=np.int64)
    elif isinstance(data, pv.UnstructuredGrid):
        types = np.unique(np.asarray(data.celltypes))
        if types.tolist() != [int(pv.CellType.TRIANGLE)]:
            names = [pv.CellType(int(t)).name for t in types]
            raise ValueError(
                f"data: the UnstructuredGrid has cells {names}; only TRIANGLE cells make a surface "
                "(data.extract_surface().triangulate() gives the boundary of a volume mesh)"
            )
        F = np.asarray(data.cells_dict[int(pv.CellType.TRIANGLE)], dtype=np.int64)
    else:
        raise TypeError(f"data: expected a pyvista PolyData or UnstructuredGrid, got {type(data).__name__}")
    return np.asarray(data.points, dtype=np.float64), F


def surface_arrays(obj: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(V, F)`` of a pyvista or trimesh surface, for ``Mesh(obj)`` given one object instead of two arrays.

    Raises
    ------
    TypeError
        If ``obj`` is neither (the faces are then a required argument).
    """
    module = type(obj).__module__.split(".")[0]
    if module in ("pyvista", "vtkmodules"):
        return _pyvista_arrays(obj)
    if module == "trimesh":
        return _trimesh_arrays(obj)
    raise TypeError(
        f"F: the faces are required unless the first argument is a pyvista or trimesh surface; got V of type "
        f"{type(obj).__name__} and no F"
    )


def to_pyvista(mesh: Mesh) -> Any:
    """The mesh as a pyvista ``PolyData`` of triangles (float64 points, the same vertex and face order)."""
    pv = _pyvista()
    poly = pv.PolyData.from_regular_faces(
        np.array(mesh.V, dtype=np.float64), np.array(mesh.F, dtype=np.int64)
    )
    return poly


def from_trimesh(obj: Any, **mesh_kwargs: Any) -> Mesh:
    """A :class:`~meshlines.Mesh` from a ``trimesh.Trimesh`` (a ``Scene`` of one geometry is accepted).

    ``V`` and ``F`` are taken as stored (float64, int64); trimesh's own processing (merging vertices) only
    happened if the object was made with ``process=True``.
    """
    from .mesh import Mesh

    V, F = _trimesh_arrays(obj)
    return Mesh(V, F, **mesh_kwargs)


def _trimesh_arrays(obj):
    tm = _trimesh()
    if isinstance(obj, tm.Scene):
        geoms = list(obj.geometry.values())
        if len(geoms) != 1:
            raise ValueError(
                f"obj: the trimesh Scene has {len(geoms)} geometries; pass one (or scene.to_geometry())"
            )
        obj = geoms[0]
    if not isinstance(obj, tm.Trimesh):
        raise TypeError(f"obj: expected a trimesh.Trimesh, got {type(obj).__name__}")
    return np.asarray(obj.vertices, dtype=np.float64), np.asarray(obj.faces, dtype=np.int64)


def to_trimesh(mesh: Mesh) -> Any:
    """The mesh as a ``trimesh.Trimesh`` with ``process=False`` (nothing merged, reordered or removed)."""
    tm = _trimesh()
    return tm.Trimesh(
        vertices=np.array(mesh.V, dtype=np.float64), faces=np.array(mesh.F, dtype=np.int64), process=False
    )


# ------------------------------------------------------------------------------------------------------------
# curves and line sets


def curve_to_pyvista(curve: SurfaceCurve) -> Any:
    """A surface curve as a pyvista ``PolyData`` polyline (closed curves repeat their first point index).

    Point data ``kind`` holds 0 for vertex, 1 for edge and 2 for face points.
    """
    pv = _pyvista()
    P = np.asarray(curve.positions, dtype=np.float64)
    n = len(P)
    ids = list(range(n)) + ([0] if curve.closed and n > 2 else [])
    poly = pv.PolyData(P, lines=np.array([len(ids), *ids], dtype=np.int64))
    code = {"vertex": 0, "edge": 1, "face": 2}
    poly.point_data["kind"] = np.array([code.get(p.kind, -1) for p in curve.points], dtype=np.int8)
    return poly


def lines_to_pyvista(lines: LineSet) -> Any:
    """A line set as a pyvista ``PolyData``: one two-point line cell per segment.

    Point data ``strength`` (the strength at each end point); cell data ``type`` (index into
    ``lines.type_names``, also stored as field data ``type_names``).
    """
    pv = _pyvista()
    k = len(lines)
    P = np.asarray(lines.positions, dtype=np.float64).reshape(2 * k, 3)
    cells = np.column_stack([np.full(k, 2), np.arange(0, 2 * k, 2), np.arange(1, 2 * k, 2)]).ravel()
    poly = pv.PolyData(P, lines=cells.astype(np.int64)) if k else pv.PolyData()
    if k:
        poly.point_data["strength"] = np.asarray(lines.strength, dtype=np.float64).reshape(2 * k)
        poly.cell_data["type"] = np.asarray(lines.types, dtype=np.int64)
    poly.field_data["type_names"] = np.array(list(lines.type_names) or [""])
    return poly


# ------------------------------------------------------------------------------------------------------------
# files through meshio / trimesh


def meshio_extensions() -> tuple[str, ...]:
    """The file extensions :func:`read_with_meshio` accepts (empty when neither meshio nor trimesh is there)."""
    out = set()
    try:
        import meshio

        out |= set(meshio.extension_to_filetypes)
    except ImportError:
        pass
    try:
        import trimesh  # noqa: F401

        out |= set(_TRIMESH_ONLY)
    except ImportError:
        pass
    return tuple(sorted(out))


def read_with_meshio(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """``(V, F)`` of a surface file read by meshio (or trimesh for glTF/3MF/COLLADA).

    Triangle cells are taken as stored and quads split into two triangles (0, 1, 2) and (0, 2, 3); vertex and
    line cells are ignored. A file without triangles or quads (a volume mesh of tetrahedra, say) is refused
    with a message saying which cells it has.

    Raises
    ------
    ImportError
        If the package needed for the extension is missing.
    ValueError
        If the file has no surface cells, or meshio cannot parse it (the message names the file).
    """
    name = os.fspath(path)
    ext = _extension(name)
    if ext in _TRIMESH_ONLY:
        tm = _trimesh()
        loaded = tm.load(name, force="mesh", process=False)
        return np.asarray(loaded.vertices, dtype=np.float64), np.asarray(loaded.faces, dtype=np.int64)
    meshio = _meshio()
    try:
        m = meshio.read(name)
    except (meshio.ReadError, KeyError, ValueError, IndexError) as e:
        raise ValueError(f"{name}: meshio could not read it ({type(e).__name__}: {str(e)[:200]})") from e
    V = np.asarray(m.points, dtype=np.float64)
    if V.ndim != 2 or V.shape[1] not in (2, 3):
        raise ValueError(f"{name}: points of shape {V.shape}; expected 2D or 3D points")
    if V.shape[1] == 2:
        V = np.column_stack([V, np.zeros(len(V))])
    tris = []
    for block in m.cells:
        data = np.asarray(block.data, dtype=np.int64)
        if block.type == "triangle":
            tris.append(data)
        elif block.type == "quad":
            tris.append(data[:, [0, 1, 2]])
            tris.append(data[:, [0, 2, 3]])
    if not tris:
        kinds = sorted({b.type for b in m.cells})
        raise ValueError(
            f"{name}: no triangle or quad cells (it has {kinds or 'no cells'}); a volume mesh needs its "
            "boundary surface extracted first"
        )
    return V, np.ascontiguousarray(np.concatenate(tris))


def _extension(name):
    lower = Path(name).name.lower()
    for double in (".dato.gz", ".post.gz", ".vol.gz"):
        if lower.endswith(double):
            return double
    return os.path.splitext(lower)[1]


# ------------------------------------------------------------------------------------------------------------
# hints for arrays in other libraries' layouts


def input_hint(V: Any, F: Any) -> str | None:
    """A hint when ``Mesh(V, F)`` is given another library's objects or layouts, else ``None``.

    Recognises a pyvista dataset or a trimesh object passed as ``V``, and a flat VTK/pyvista face array
    ``[3, i, j, k, 3, ...]`` passed as ``F``.
    """
    module = type(V).__module__.split(".")[0]
    if module == "pyvista" or module == "vtkmodules":
        return "V: got a pyvista/VTK dataset; use Mesh.from_pyvista(data) (or Mesh(data.points, data.regular_faces))"
    if module == "trimesh":
        return "V: got a trimesh object; use Mesh.from_trimesh(obj) (or Mesh(obj.vertices, obj.faces))"
    try:
        flat = np.asarray(F)
    except Exception:  # anything array-like that numpy cannot take is left to the normal checks
        return None
    if flat.ndim == 1 and flat.size >= 4 and flat.size % 4 == 0 and np.issubdtype(flat.dtype, np.integer):
        if np.all(flat[::4] == 3):
            return (
                f"F: got a flat array of {flat.size} integers that looks like pyvista's/VTK's face layout "
                "[3, i, j, k, 3, ...]; pass F.reshape(-1, 4)[:, 1:] (or polydata.regular_faces), or use "
                "Mesh.from_pyvista(polydata)"
            )
    if flat.ndim == 1 and flat.size % 3 == 0 and flat.size and np.issubdtype(flat.dtype, np.integer):
        return f"F: got a flat array of {flat.size} indices; pass F.reshape(-1, 3) for triangles"
    return None
