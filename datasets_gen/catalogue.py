"""Catalogue of the real meshes in the shared folder (``shared/meshes``), without loading them.

The table is static. Its provenance and notes restate ``shared/meshes/LICENSES.md``; the topology tags were
measured once on the stored files (welding the STL soups by position, the other files as stored) and are
recorded here so that studies can pick meshes by tag without reading files. Reading files is the job of the
I/O module, not of this one.

Tags
----
``closed``
    no boundary edges.
``disk``
    one boundary loop, genus 0 (parameterisable without cuts).
``open-tube``
    two boundary loops (a vessel cut at both ends).
``soup``
    stored as a triangle soup (STL): weld vertices by position before topology work.
``multi-component``
    more than one connected component.
``genus-<g>``
    genus of a single-component mesh.

None of the files has clear redistribution terms (see ``LICENSES.md``): use them as research/test reference
data only.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import NamedTuple

__all__ = [
    "RealMesh",
    "find_real_mesh",
    "real_mesh_catalogue",
    "real_mesh_root",
    "real_mesh_search_path",
    "real_mesh_hint",
]

ENV_VAR = "MESHLINES_SHARED_MESHES"
#: ``../shared/meshes`` beside a source checkout (<repo>/datasets_gen/catalogue.py -> <repo>/../shared/meshes),
#: the last folder searched
SOURCE_CHECKOUT_MESHES = Path(__file__).resolve().parents[1].parent / "shared" / "meshes"


class RealMesh(NamedTuple):
    """One catalogue row; ``path`` is resolved against the chosen root and ``exists`` says if it is there."""

    name: str
    file: str
    tags: tuple
    source: str
    notes: str
    path: Path
    exists: bool


# name, file, tags, source (repo @ commit, path), notes (restating LICENSES.md; topology measured once)
_TABLE = (
    (
        "fandisk",
        "fandisk.off",
        ("closed", "genus-0"),
        "libigl/libigl-tutorial-data @ c1f9ede, fandisk.off",
        "CAD part with sharp creases (AIM@SHAPE Fandisk_MC; Pratt & Whitney part used by H. Hoppe). "
        "7229 vertices, 14454 faces; used in Fig. 21. Terms unknown.",
    ),
    (
        "cow",
        "cow.off",
        ("closed", "genus-0"),
        "libigl/libigl-tutorial-data @ c1f9ede, cow.off",
        "2762 vertices, 5520 faces; used in Fig. 21. Do NOT weld by position: vertices 621 and 2761 share "
        "coordinates, the stored connectivity is a clean closed manifold. Terms unknown.",
    ),
    (
        "bunny",
        "bunny.off",
        ("closed", "genus-0"),
        "libigl/libigl-tutorial-data @ c1f9ede, bunny.off",
        "Stanford bunny, decimated and hole-filled; 3485 vertices, 6966 faces. Stanford terms: research "
        "use with acknowledgement.",
    ),
    (
        "camelhead",
        "camelhead.off",
        ("disk", "genus-0"),
        "libigl/libigl-tutorial-data @ c1f9ede, camelhead.off",
        "Disk topology (one boundary loop), for LSCM / B-spline baseline tests (Sorkine & Cohen-Or 2004). "
        "11381 vertices, 22704 faces. Terms unknown.",
    ),
    (
        "jigsaw_femur",
        "jigsaw_femur.stl",
        ("soup", "closed", "genus-0"),
        "dengwirda/jigsaw-models @ 0f678eb, femur.stl",
        "JIGSAW remesh of a femur; a triangle soup (3954 vertices after welding, 7904 faces). Terms unknown.",
    ),
    (
        "jigsaw_hip",
        "jigsaw_hip.stl",
        ("soup", "closed", "genus-2"),
        "dengwirda/jigsaw-models @ 0f678eb, hip.stl",
        "JIGSAW remesh of a hip bone; a triangle soup (8107 vertices after welding, 16218 faces, Euler "
        "characteristic −2). Terms unknown.",
    ),
    (
        "jigsaw_veins",
        "jigsaw_veins.stl",
        ("soup", "closed", "genus-0"),
        "dengwirda/jigsaw-models @ 0f678eb, veins.stl",
        "A closed, branching vessel tree; a triangle soup (11972 vertices after welding, 23940 faces). "
        "Terms unknown.",
    ),
    (
        "aneurysm",
        "aneurysm.obj",
        ("open-tube", "genus-0"),
        "timjerman/AneurysmNeckPlaneExtraction @ c4187eb, aneurysm.obj",
        "Intracranial aneurysm on its parent vessel (Jerman et al., IEEE TBME 2019); an open tube with two "
        "boundary loops (the cut vessel ends), 1297 vertices, 2523 faces. Terms unknown.",
    ),
    (
        "brain",
        "brain.obj",
        ("multi-component",),
        "danniccs/pyrtsc @ a3a98c3, brain.obj",
        "MeshLab-exported anatomical brain in several parts (an open cerebrum with small holes, a closed "
        "genus-0 piece, a genus-2 piece glued at one non-manifold edge, a tiny piece) with interleaved vn "
        "lines; 18844 vertices, 36752 faces, 14 vertex-connected components as stored. Removed upstream "
        "before the repository got its GPL-3.0 licence. Terms unknown.",
    ),
)


def real_mesh_search_path() -> list[tuple[Path, str]]:
    """The folders searched for the real meshes when no ``root`` is given, in order, with where each comes from.

    1. ``$MESHLINES_SHARED_MESHES`` when the variable is set (``meshlines study run --meshes DIR`` sets it
       for the run and its workers): the one place looked at, existing or not, so a wrong setting is
       reported rather than silently replaced;
    2. otherwise ``meshes/`` and ``../shared/meshes`` under the current directory, then ``../shared/meshes``
       beside the source checkout (development installs); the first that exists is used.

    Returns
    -------
    list of (pathlib.Path, str)
        Absolute folders and a short description of their origin.

    Examples
    --------
    >>> [p.name for p, _ in real_mesh_search_path()][0] in ("meshes", os.path.basename(os.environ.get(ENV_VAR, "")))
    True
    """
    env = os.environ.get(ENV_VAR)
    if env:
        return [(Path(env).expanduser().absolute(), f"${ENV_VAR}")]
    cwd = Path.cwd()
    out = [(cwd / "meshes", "./meshes"), ((cwd / ".." / "shared" / "meshes").resolve(), "./../shared/meshes")]
    src = SOURCE_CHECKOUT_MESHES
    if src not in {p for p, _ in out}:
        out.append((src, "the source checkout's ../shared/meshes"))
    return out


def real_mesh_root(root: str | os.PathLike[str] | None = None) -> Path:
    """The folder the real meshes are read from: ``root`` when given, else the first existing folder of
    :func:`real_mesh_search_path` (its first entry when none exists)."""
    if root is not None:
        return _resolve_root(root)
    candidates = real_mesh_search_path()
    return next((p for p, _ in candidates if p.is_dir()), candidates[0][0])


def real_mesh_hint(root: str | os.PathLike[str] | None = None) -> str:
    """One sentence on where the real meshes were looked for and how to point at them (for skip messages).

    Examples
    --------
    >>> print(real_mesh_hint("/nonexistent").split(";")[0])
    looked in the folder given as root (/nonexistent)
    """
    if root is not None:
        where = f"the folder given as root ({_resolve_root(root)})"
    else:
        where = "; ".join(f"{origin} = {p}" for p, origin in real_mesh_search_path())
    return (
        f"looked in {where}; put the shared meshes in one of these folders, pass --meshes DIR to "
        f"'meshlines study run', or set {ENV_VAR}"
    )


def _default_root():
    return real_mesh_root()


def _resolve_root(root):
    if root is None:
        return _default_root()
    if not isinstance(root, (str, os.PathLike)):
        raise TypeError(f"root: expected a path, got {type(root).__name__}")
    return Path(root).expanduser()


def real_mesh_catalogue(root: str | os.PathLike[str] | None = None) -> tuple[RealMesh, ...]:
    """List the shared real meshes with their tags (nothing is loaded).

    Parameters
    ----------
    root : str or os.PathLike, optional
        Folder holding the files. Default: the environment variable ``MESHLINES_SHARED_MESHES`` if set,
        otherwise the first existing of ``./meshes``, ``./../shared/meshes`` (both under the current
        directory) and the source checkout's ``../shared/meshes`` (see :func:`real_mesh_search_path`).

    Returns
    -------
    tuple of RealMesh
        One row per mesh, in a fixed order, with ``name``, ``file``, ``tags``, ``source``, ``notes``,
        ``path`` (resolved against ``root``) and ``exists``.

    Examples
    --------
    >>> cat = real_mesh_catalogue(root="/nonexistent")
    >>> [m.name for m in cat if "disk" in m.tags], any(m.exists for m in cat)
    (['camelhead'], False)
    >>> sorted(m.name for m in cat if "soup" in m.tags)
    ['jigsaw_femur', 'jigsaw_hip', 'jigsaw_veins']
    """
    base = _resolve_root(root)
    rows = []
    for name, file, tags, source, notes in _TABLE:
        path = base / file
        rows.append(RealMesh(name, file, tags, source, notes, path, path.is_file()))
    return tuple(rows)


def find_real_mesh(name: str, root: str | os.PathLike[str] | None = None) -> Path:
    """Path of a catalogued real mesh.

    Parameters
    ----------
    name : str
        Catalogue name (e.g. ``'cow'``, ``'aneurysm'``, ``'jigsaw_femur'``).
    root : str or os.PathLike, optional
        Folder holding the files (see :func:`real_mesh_catalogue`).

    Returns
    -------
    pathlib.Path
        The file's path.

    Raises
    ------
    ValueError
        If ``name`` is not in the catalogue (the message lists the names).
    FileNotFoundError
        If the folder or the file is missing; the message says which, and how to point at another folder.

    Examples
    --------
    >>> try:
    ...     find_real_mesh("cow", root="/nonexistent")
    ... except FileNotFoundError as e:
    ...     print(str(e).split(";")[0])
    real mesh folder /nonexistent does not exist
    """
    names = [row[0] for row in _TABLE]
    if name not in names:
        raise ValueError(f"name: unknown real mesh {name!r}; choose one of {names}")
    base = _resolve_root(root)
    file = _TABLE[names.index(name)][1]
    hint = real_mesh_hint(root)
    if not base.is_dir():
        raise FileNotFoundError(f"real mesh folder {base} does not exist; {hint}")
    path = base / file
    if not path.is_file():
        raise FileNotFoundError(f"real mesh {name!r}: file {path} is missing from {base}; {hint}")
    return path
