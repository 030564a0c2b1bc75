"""Reading and writing triangle meshes as plain ``(V, F)`` arrays.

Two public functions, :func:`read_mesh` and :func:`write_mesh`, pick the file format from the extension.
Every problem with a file's content raises :class:`MeshIOError`, a ``ValueError`` whose message starts with
the path as given and, for text formats, the line number.

Robustness rules followed by every reader:

* counts found in a header (OFF, PLY, binary STL, VTK) are checked against the number of lines, tokens or
  bytes actually present *before* anything of that size is allocated, so a hostile header such as
  ``OFF\\n999999999 999999999 0`` fails at once;
* text readers refuse files holding NUL bytes (binary data behind a text extension);
* data that disagrees with its header (too little, or left over) is an error, never silently dropped;
* VTK and VTP files are checked before the ``vtk`` readers see them, because a damaged file can crash
  those readers instead of raising.
"""

from __future__ import annotations

import array
import binascii
import lzma
import math
import numbers
import os
import re
import struct
import warnings
import zlib
from typing import TYPE_CHECKING

import numpy as np

from meshlines._validation import check_mesh_arrays

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["MeshIOError", "read_mesh", "write_mesh"]

_READ_EXTENSIONS = (".off", ".obj", ".ply", ".stl", ".vtk", ".vtp")
_WRITE_EXTENSIONS = (".off", ".obj", ".ply", ".stl", ".vtk", ".vtp")
_RENDER_EXTRA_HINT = "install the 'render' extra: pip install meshlines[render]"


class MeshIOError(ValueError):
    """A mesh file that cannot be read: wrong format, truncated, inconsistent or invalid content.

    Subclasses ``ValueError`` so callers may catch either. The message starts with the file path.

    Attributes
    ----------
    path : str or None
        The path as passed to the reader.
    line : int or None
        1-based line number of the problem in a text file, when known.
    """

    def __init__(self, message: str, *, path: str | None = None, line: int | None = None) -> None:
        super().__init__(message)
        self.path = path
        self.line = line


def _err(name, message, line=None):
    """Build a :class:`MeshIOError` whose message reads ``"<name>: [line N: ]<message>"``."""
    where = f"{name}: line {line}: " if line is not None else f"{name}: "
    return MeshIOError(where + message, path=name, line=line)


# ----------------------------------------------------------------------------------------------------------
# public API
# ----------------------------------------------------------------------------------------------------------


def read_mesh(
    path: str | os.PathLike[str], *, weld: bool | None = None, weld_tol: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Read a triangle mesh file into vertex and face arrays.

    The format is chosen from the extension (case-insensitive): ``.off``, ``.obj``, ``.ply``, ``.stl``,
    ``.vtk`` or ``.vtp``. Polygons with more than three corners are fan-triangulated. Any other extension
    that meshio reads (``.vtu``, ``.msh``, ``.xdmf``, ``.med`` ...), or trimesh for glTF (``.glb``,
    ``.gltf``), is read through :func:`meshlines.interop.read_with_meshio` when that package is installed
    (the ``interop`` extra); the strict readers above are always used for their own formats.

    Parameters
    ----------
    path : str or os.PathLike
        File to read.
    weld : bool or None, optional
        Merge vertices that share a position. ``None`` (default) uses the format default: STL files are
        triangle soups and are welded; OFF, OBJ, PLY and VTK connectivity is returned exactly as stored
        (two distinct vertices may have identical coordinates on purpose). ``True`` or ``False`` overrides.
    weld_tol : float or None, optional
        Distance at or below which two vertices are merged when welding. ``None`` or ``0`` merges exactly
        equal positions only. Giving a tolerance with ``weld=None`` turns welding on; giving one with
        ``weld=False`` is an error.

    Returns
    -------
    V : (n, 3) ndarray of float64
        Vertex positions, a new C-contiguous array.
    F : (m, 3) ndarray of int64
        Triangle vertex indices into ``V``, in the orientation stored in the file.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    MeshIOError
        If the extension is unsupported, or the file is malformed, truncated, inconsistent with its header,
        has no vertices or no faces, a face index out of range, a NaN/inf coordinate, or a polygon with
        fewer than three corners. The message names the path and the problem.
    ImportError
        For ``.vtk``/``.vtp`` when the ``vtk`` package is not installed.
    TypeError, ValueError
        If ``weld`` or ``weld_tol`` are invalid.

    Notes
    -----
    Format details:

    * **OFF**: headers ``OFF``, ``COFF``, ``NOFF``, ``STOFF`` and their combinations (``4OFF``, ``nOFF`` and
      binary OFF are rejected); ``#`` comments; counts may follow the keyword on the same line; one vertex
      or face per line, extra values (normals, colours) after the needed ones are ignored.
    * **OBJ**: ``v`` (first three values) and ``f`` with ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners,
      1-based and negative (relative) indices; ``vt``, ``vn``, ``g``, ``o``, ``s``, ``usemtl`` and other
      keyword statements are ignored; backslash line continuation is honoured.
    * **PLY**: ASCII and binary little/big endian; ``x``, ``y``, ``z`` of any numeric type; other properties
      and elements are skipped; faces from the list property ``vertex_indices`` or ``vertex_index`` with any
      integer count and index type.
    * **STL**: binary when the file size equals ``84 + 50 * count`` (the ``solid`` keyword is not trusted,
      many binary files start with it), ASCII otherwise. Coordinates of binary STL are float32 in the file.
    * **VTK/VTP**: read with the ``vtk`` package; polydata (``.vtk`` legacy and ``.vtp`` XML) or legacy
      unstructured grids. Only triangle, quad and polygon cells are accepted. VTK's readers trust their
      input and can crash the interpreter on a damaged file, so the file is checked first: the legacy
      header, points and cell records (both the pre-5.0 and the 5.x layout), and for VTP every binary
      array header against the bytes present plus the decoded cell offsets and connectivity. Attribute
      sections (point/cell data) are left to VTK.

    Unreferenced vertices are kept and vertices are never renumbered, except by welding. Welding keeps the
    first occurrence of every position, in file order, so faces keep their orientation; with a tolerance,
    vertices closer than ``weld_tol`` are merged transitively onto the first one. Faces made degenerate by
    welding, and degenerate faces stored in the file, are kept: reading returns arrays, checks such as
    manifoldness belong to the mesh class.

    Examples
    --------
    >>> import os, tempfile
    >>> from meshlines.io import read_mesh
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = os.path.join(d, "square.off")
    ...     with open(p, "w") as fh:
    ...         _ = fh.write("OFF\\n4 1 0\\n0 0 0\\n1 0 0\\n1 1 0\\n0 1 0\\n4 0 1 2 3\\n")
    ...     V, F = read_mesh(p)
    >>> V.shape, V.dtype
    ((4, 3), dtype('float64'))
    >>> F
    array([[0, 1, 2],
           [0, 2, 3]])
    """
    name = os.fspath(path)
    if not isinstance(name, str):
        name = os.fsdecode(name)
    weld, weld_tol = _check_weld_args(weld, weld_tol)
    try:
        return _read_mesh(name, weld, weld_tol)
    except MeshIOError:
        raise
    except (ValueError, OverflowError, IndexError, KeyError, UnicodeError, struct.error) as e:
        # a safety net: content the format checks did not anticipate is still reported as a file error
        raise _err(name, f"malformed file ({type(e).__name__}: {str(e)[:200]})") from e


def _read_mesh(name, weld, weld_tol):
    ext = os.path.splitext(name)[1].lower()
    if ext not in _READ_EXTENSIONS:
        return _read_other(name, ext, weld, weld_tol)
    if ext in (".vtk", ".vtp"):
        vtk = _import_vtk()  # fail on a missing extra before touching the file
        V, F = _read_vtk(name, vtk, ext)
        return _finish(name, V, F, weld=False if weld is None else weld, weld_tol=weld_tol)
    with open(name, "rb") as fh:
        data = fh.read()
    if ext == ".off":
        V, F, vlines = _read_off(name, data)
    elif ext == ".obj":
        V, F, vlines = _read_obj(name, data)
    elif ext == ".ply":
        V, F = _read_ply(name, data)
        vlines = None
    else:
        V, F = _read_stl(name, data)
        vlines = None
    default_weld = ext == ".stl"
    return _finish(
        name,
        V,
        F,
        weld=default_weld if weld is None else weld,
        weld_tol=weld_tol,
        vertex_lines=vlines,
        soup=ext == ".stl",
    )


def _read_other(name, ext, weld, weld_tol):
    """A format the strict readers do not handle: through meshio (or trimesh for glTF), when installed."""
    from .interop import meshio_extensions, read_with_meshio

    others = meshio_extensions()
    known = ext in others or any(name.lower().endswith(e) for e in others if e.count(".") > 1)
    if not known:
        more = f"; with meshio: {', '.join(others)}" if others else "; install the 'interop' extra for more"
        raise _err(
            name, f"unsupported file extension {ext!r}; supported: {', '.join(_READ_EXTENSIONS)}{more}"
        )
    if not os.path.exists(name):
        raise FileNotFoundError(2, "No such file or directory", name)
    try:
        V, F = read_with_meshio(name)
    except ValueError as e:
        raise _err(name, str(e).removeprefix(f"{name}: ")) from e
    return _finish(name, V, F, weld=False if weld is None else weld, weld_tol=weld_tol)


def write_mesh(path: str | os.PathLike[str], V: ArrayLike, F: ArrayLike) -> None:
    """Write a triangle mesh to a file, choosing the format from the extension.

    Parameters
    ----------
    path : str or os.PathLike
        Destination, overwritten if it exists. The extension (case-insensitive) selects the format:
        ``.off``, ``.obj``, ``.ply`` (ASCII), ``.stl`` (binary), ``.vtk`` (legacy binary polydata) or
        ``.vtp`` (XML polydata).
    V : (n, 3) array_like of float
        Vertex positions; must be finite.
    F : (m, 3) array_like of int
        Triangle indices into ``V``, in ``[0, n)``, without repeated corners.

    Raises
    ------
    MeshIOError
        If the extension is not supported.
    ValueError, TypeError
        If ``V`` or ``F`` are invalid (the message names ``V`` or ``F``).
    ImportError
        For ``.vtk``/``.vtp`` when the ``vtk`` package is not installed.
    OSError
        If the file cannot be written (for example a missing directory).

    Notes
    -----
    OFF, OBJ and PLY write coordinates with ``%.17g``, so reading the file back with :func:`read_mesh`
    gives bit-identical ``V`` and identical ``F``; VTK and VTP store float64 and int64 and round-trip
    exactly too. Binary STL stores float32 coordinates and no connectivity: each face gets its unit normal,
    and reading it back welds the soup, so ``V`` comes back rounded to float32 and in first-use order.

    Examples
    --------
    >>> import os, tempfile
    >>> import numpy as np
    >>> from meshlines.io import read_mesh, write_mesh
    >>> V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.1, 0.2, 0.7]])
    >>> F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = os.path.join(d, "tet.ply")
    ...     write_mesh(p, V, F)
    ...     V2, F2 = read_mesh(p)
    >>> bool(np.array_equal(V2, V)), bool(np.array_equal(F2, F))
    (True, True)
    """
    name = os.fspath(path)
    if not isinstance(name, str):
        name = os.fsdecode(name)
    ext = os.path.splitext(name)[1].lower()
    if ext not in _WRITE_EXTENSIONS:
        raise _err(name, f"unsupported file extension {ext!r}; supported: {', '.join(_WRITE_EXTENSIONS)}")
    V, F = check_mesh_arrays(V, F, name=None)
    if ext in (".vtk", ".vtp"):
        _write_vtk(name, V, F, ext)
    elif ext == ".stl":
        _write_stl(name, V, F)
    else:
        text = {".off": _format_off, ".obj": _format_obj, ".ply": _format_ply}[ext](V, F)
        with open(name, "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)


# ----------------------------------------------------------------------------------------------------------
# shared helpers
# ----------------------------------------------------------------------------------------------------------


def _check_weld_args(weld, weld_tol):
    if weld is not None and not isinstance(weld, (bool, np.bool_)):
        raise TypeError(f"weld: expected None, True or False, got {type(weld).__name__} {weld!r}")
    if weld_tol is not None:
        if isinstance(weld_tol, bool) or not isinstance(weld_tol, numbers.Real):
            raise TypeError(f"weld_tol: expected a non-negative real number, got {type(weld_tol).__name__}")
        weld_tol = float(weld_tol)
        if not math.isfinite(weld_tol) or weld_tol < 0:
            raise ValueError(f"weld_tol: must be finite and >= 0, got {weld_tol!r}")
        if weld is not None and not weld:
            raise ValueError("weld_tol: a welding tolerance was given but weld=False")
        weld = True
    return (None if weld is None else bool(weld)), weld_tol


def _decode_text(name, data, fmt):
    """Decode a text mesh file, refusing binary content."""
    if b"\x00" in data:
        raise _err(name, f"binary data (NUL bytes) in what should be a text {fmt} file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        # legacy 8-bit comments or names; any real problem shows up as a parse error with a line number
        return data.decode("latin-1")


def _fan(conn, sizes):
    """Fan-triangulate polygons given as flat corners ``conn`` and corner counts ``sizes`` (all >= 3)."""
    sizes = np.asarray(sizes, dtype=np.int64)
    if sizes.size == 0:
        return np.empty((0, 3), dtype=np.int64)
    if np.all(sizes == 3):  # triangles: one new int64 array, whatever the integer type read
        return np.asarray(conn).reshape(-1, 3).astype(np.int64)
    conn = np.asarray(conn, dtype=np.int64)
    start = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    ntri = sizes - 2
    first = np.concatenate(([0], np.cumsum(ntri)[:-1]))
    out = np.empty((int(ntri.sum()), 3), dtype=np.int64)
    big = np.flatnonzero(sizes > 1024)
    for p in big.tolist():  # a few huge polygons: slices, no per-corner index arrays
        s0, o, k = int(start[p]), int(first[p]), int(ntri[p])
        out[o : o + k, 0] = conn[s0]
        out[o : o + k, 1] = conn[s0 + 1 : s0 + k + 1]
        out[o : o + k, 2] = conn[s0 + 2 : s0 + k + 2]
    small = np.flatnonzero(sizes <= 1024)
    if small.size:
        nt = ntri[small]
        rows = np.repeat(first[small], nt) + (np.arange(int(nt.sum())) - np.repeat(np.cumsum(nt) - nt, nt))
        j = rows - np.repeat(first[small], nt) + 1
        s = np.repeat(start[small], nt)
        out[rows, 0] = conn[s]
        out[rows, 1] = conn[s + j]
        out[rows, 2] = conn[s + j + 1]
    return out


def _check_corner_range(name, conn, sizes, n_vertices, *, base=0, lines=None, what="face"):
    """Raise naming the first corner index outside ``[0, n_vertices)``; ``base`` is added when displaying.

    Works on integer or (integral) float arrays without casting first, so huge values cannot overflow.
    """
    conn = np.asarray(conn)
    bad = np.flatnonzero((conn < 0) | (conn >= n_vertices))
    if bad.size == 0:
        return
    k = int(bad[0])
    poly = int(np.searchsorted(np.cumsum(sizes), k, side="right"))
    msg = f"{what} index {int(conn[k]) + base} out of range (file has {n_vertices} vertices)"
    if lines is not None:
        raise _err(name, msg, line=lines[poly])
    raise _err(name, f"{what} {poly}: {msg}")


def _finish(name, V, F, *, weld, weld_tol, vertex_lines=None, soup=False):
    """Common tail of all readers: emptiness, finiteness, index range, optional welding, dtypes."""
    V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    if V.shape[0] == 0:
        raise _err(name, "mesh has no vertices")
    if F.shape[0] == 0:
        raise _err(name, "mesh has no faces")
    finite = np.isfinite(V).all(axis=1)
    if not finite.all():
        i = int(np.flatnonzero(~finite)[0])
        coords = ", ".join(repr(float(c)) for c in V[i])
        if soup:
            raise _err(name, f"triangle {i // 3} corner {i % 3} has a non-finite coordinate ({coords})")
        line = None if vertex_lines is None else vertex_lines[i]
        raise _err(name, f"vertex {i} has a non-finite coordinate ({coords})", line=line)
    if F.min() < 0 or F.max() >= V.shape[0]:  # parsers check with better messages; this is a safety net
        raise _err(name, f"face index out of range (file has {V.shape[0]} vertices)")
    if weld:
        V, F = _weld(V, F, weld_tol)
    return np.ascontiguousarray(V), np.ascontiguousarray(F)


def _weld(V, F, tol):
    """Merge vertices with equal (or, with ``tol > 0``, close) positions; keep first occurrences in order."""
    # + 0.0 turns -0.0 into 0.0 so both spellings of zero weld together
    _, first, labels = np.unique(V + 0.0, axis=0, return_index=True, return_inverse=True)
    labels = labels.reshape(-1)
    if tol:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components
        from scipy.spatial import cKDTree

        U = V[first]
        pairs = cKDTree(U).query_pairs(tol, output_type="ndarray")
        if len(pairs):
            nu = U.shape[0]
            graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(nu, nu))
            _, comp = connected_components(graph, directed=False)
            labels = comp[labels]
            n_groups = int(comp.max()) + 1
            first = np.full(n_groups, V.shape[0], dtype=np.int64)
            np.minimum.at(first, labels, np.arange(V.shape[0]))
    order = np.argsort(first, kind="stable")  # groups in order of first occurrence
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return V[first[order]].copy(), rank[labels][F]


# ----------------------------------------------------------------------------------------------------------
# OFF
# ----------------------------------------------------------------------------------------------------------

_OFF_KEYWORD = re.compile(r"(ST)?(C)?(N)?(4)?(n)?OFF")


def _content_rows(text, comment="#"):
    """``[(line_number, tokens)]`` for every line that is not empty once comments are removed."""
    rows = []
    for ln, line in enumerate(text.splitlines(), 1):
        toks = line.split(comment, 1)[0].split()
        if toks:
            rows.append((ln, toks))
    return rows


def _read_off(name, data):
    text = _decode_text(name, data, "OFF")
    rows = _content_rows(text)
    if not rows:
        raise _err(name, "empty file (no OFF header)")
    ln, toks = rows[0]
    m = _OFF_KEYWORD.fullmatch(toks[0])
    if m:
        if m.group(4) or m.group(5):
            raise _err(name, f"unsupported OFF variant {toks[0]!r} (only 3-D OFF is supported)", line=ln)
        counts = toks[1:]
        if counts and counts[0].upper() == "BINARY":
            raise _err(name, "binary OFF is not supported", line=ln)
        it = 1
        if not counts:
            if len(rows) < 2:
                raise _err(name, "missing the vertex/face count line after the OFF header")
            ln, counts = rows[1]
            it = 2
    elif len(toks) in (2, 3) and all(t.isdigit() for t in toks):
        counts, it = toks, 1  # the OFF keyword is optional
    else:
        raise _err(name, f"not an OFF file (expected an 'OFF' header, got {toks[0][:20]!r})", line=ln)
    if len(counts) not in (2, 3):
        raise _err(name, f"expected vertex, face and edge counts, got {' '.join(counts)[:60]!r}", line=ln)
    try:
        nv, nf = int(counts[0]), int(counts[1])
    except ValueError:
        raise _err(name, f"invalid counts {' '.join(counts)[:60]!r}", line=ln) from None
    if nv < 0 or nf < 0:
        raise _err(name, f"negative counts {nv} {nf}", line=ln)
    remaining = len(rows) - it
    if nv + nf > remaining:  # checked before any allocation
        raise _err(
            name,
            f"truncated: header says {nv} vertices and {nf} faces, but only {remaining} data lines follow",
            line=ln,
        )
    if nv == 0:
        raise _err(name, "mesh has no vertices", line=ln)
    if nf == 0:
        raise _err(name, "mesh has no faces", line=ln)

    coords = []
    vlines = []
    for ln, t in rows[it : it + nv]:
        if len(t) < 3:
            raise _err(name, f"expected 3 coordinates, got {len(t)}", line=ln)
        try:
            coords.append((float(t[0]), float(t[1]), float(t[2])))
        except ValueError:
            raise _err(name, f"invalid vertex coordinates {' '.join(t[:3])[:60]!r}", line=ln) from None
        vlines.append(ln)

    conn, sizes, flines = [], [], []
    for ln, t in rows[it + nv : it + nv + nf]:
        try:
            k = int(t[0])
        except ValueError:
            raise _err(name, f"expected a face corner count, got {t[0][:20]!r}", line=ln) from None
        if k < 3:
            raise _err(name, f"face has {k} corners (need at least 3)", line=ln)
        if len(t) - 1 < k:
            raise _err(name, f"face declares {k} corners, got {len(t) - 1}", line=ln)
        try:
            conn.extend([int(x) for x in t[1 : k + 1]])
        except ValueError:
            raise _err(name, f"invalid face indices {' '.join(t[1 : k + 1])[:60]!r}", line=ln) from None
        sizes.append(k)
        flines.append(ln)
    if it + nv + nf < len(rows):
        ln = rows[it + nv + nf][0]
        raise _err(name, f"unexpected data after the {nf} faces the header declares", line=ln)
    _check_corner_range(name, conn, sizes, nv, lines=flines)
    return np.array(coords, dtype=np.float64), _fan(conn, sizes), vlines


def _format_off(V, F):
    n, m = V.shape[0], F.shape[0]
    return (
        f"OFF\n{n} {m} 0\n"
        + ("%.17g %.17g %.17g\n" * n) % tuple(V.ravel().tolist())
        + ("3 %d %d %d\n" * m) % tuple(F.ravel().tolist())
    )


# ----------------------------------------------------------------------------------------------------------
# OBJ
# ----------------------------------------------------------------------------------------------------------


def _is_keyword(tok):
    return tok.isascii() and tok[0].isalpha() and tok.replace("_", "").isalnum()


_BIG_INDEX = 2**62  # a corner index beyond any mesh (kept in int64 so the range check can name it)
_OBJ_CORNER_TAIL = re.compile(r"/\S*")
_OBJ_NOT_CORNER = re.compile(r"[^0-9 \t]")
_OBJ_TOKEN = re.compile(r"\S+")


def _obj_long_face(line, conn, sizes):
    """Append the corners of a face statement with very many corners to ``conn`` and its size to ``sizes``,
    parsed by numpy; False (nothing appended) when a token needs the general path (negative, zero or invalid
    indices, which then get the usual messages)."""
    body = _OBJ_CORNER_TAIL.sub("", line[2:])  # "12/5/7" -> "12"
    k = len(body.split(maxsplit=3))
    if k < 3 or _OBJ_NOT_CORNER.search(body):
        return False
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        idx = np.fromstring(body, dtype=np.int64, sep=" ")
    if idx.size < 3 or idx.size != sum(1 for _ in _OBJ_TOKEN.finditer(body)) or idx.min() <= 0:
        return False
    conn.frombytes((idx - 1).tobytes())
    sizes.append(int(idx.size))
    return True


def _read_obj(name, data):
    text = _decode_text(name, data, "OBJ")
    coords, vlines = [], []
    conn, sizes, flines = array.array("q"), [], []
    pending, pending_line = "", None
    for ln, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].rstrip()
        if len(line) > 65536 and not pending and line.startswith("f ") and _obj_long_face(line, conn, sizes):
            flines.append(ln)  # a huge polygon, read by numpy (8 bytes a corner, no Python objects)
            continue
        if line.endswith("\\"):  # statement continues on the next line
            if pending_line is None:
                pending_line = ln
            pending += line[:-1] + " "
            continue
        if pending:
            line, ln, pending, pending_line = pending + line, pending_line, "", None
        parts = line.split()
        if not parts:
            continue
        kw = parts[0]
        if kw == "v":
            if len(parts) < 4:
                raise _err(name, f"expected 3 coordinates, got {len(parts) - 1}", line=ln)
            try:
                coords.append((float(parts[1]), float(parts[2]), float(parts[3])))
            except ValueError:
                bad = " ".join(parts[1:4])[:60]
                raise _err(name, f"invalid vertex coordinates {bad!r}", line=ln) from None
            vlines.append(ln)
        elif kw == "f":
            k = len(parts) - 1
            if k < 3:
                raise _err(name, f"face has {k} corners (need at least 3)", line=ln)
            nv = len(coords)
            for tok in parts[1:]:
                try:
                    i = int(tok.split("/", 1)[0])
                except ValueError:
                    raise _err(name, f"invalid face corner {tok[:30]!r}", line=ln) from None
                if i > 0:
                    conn.append(min(i - 1, _BIG_INDEX))  # out of range either way, reported below
                elif i < 0:
                    if nv + i < 0:
                        raise _err(
                            name,
                            f"face index {i} out of range ({nv} vertices defined before this line)",
                            line=ln,
                        )
                    conn.append(nv + i)
                else:
                    raise _err(name, "face index 0 is invalid (OBJ indices start at 1)", line=ln)
            sizes.append(k)
            flines.append(ln)
        elif _is_keyword(kw):
            continue  # vt, vn, vp, g, o, s, usemtl, mtllib, l, p, ...: not needed for a triangle mesh
        else:
            raise _err(name, f"unrecognised statement {kw[:20]!r} (not an OBJ file?)", line=ln)
    if pending:
        raise _err(name, "file ends inside a continued line", line=pending_line)
    if not coords:
        raise _err(name, "mesh has no vertices")
    if not sizes:
        raise _err(name, "mesh has no faces")
    _check_corner_range(name, conn, sizes, len(coords), base=1, lines=flines)
    return np.array(coords, dtype=np.float64), _fan(conn, sizes), vlines


def _format_obj(V, F):
    return (
        "# written by meshlines\n"
        + ("v %.17g %.17g %.17g\n" * V.shape[0]) % tuple(V.ravel().tolist())
        + ("f %d %d %d\n" * F.shape[0]) % tuple((F + 1).ravel().tolist())
    )


# ----------------------------------------------------------------------------------------------------------
# PLY
# ----------------------------------------------------------------------------------------------------------

_PLY_TYPES = {
    "char": "i1", "int8": "i1",
    "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2",
    "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4",
    "uint": "u4", "uint32": "u4",
    "int64": "i8", "uint64": "u8",
    "float": "f4", "float32": "f4",
    "double": "f8", "float64": "f8",
}  # fmt: skip
_STRUCT_CODES = {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I", "i8": "q", "u8": "Q",
                 "f4": "f", "f8": "d"}  # fmt: skip
_PLY_FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
_PLY_FACE_LISTS = ("vertex_indices", "vertex_index")


class _PlyProp:
    """One PLY property: a scalar (``count_t is None``) or a list with a count type and an item type."""

    __slots__ = ("name", "item_t", "count_t")

    def __init__(self, name, item_t, count_t=None):
        self.name, self.item_t, self.count_t = name, item_t, count_t


def _ply_type(name, tok, ln):
    code = _PLY_TYPES.get(tok)
    if code is None:
        raise _err(name, f"unknown PLY property type {tok[:20]!r}", line=ln)
    return code


def _parse_ply_header(name, data):
    """Return ``(fmt, elements, body_offset)``; ``elements`` is a list of ``(name, count, [props])``."""
    pos, ln = 0, 0
    fmt = None
    elements = []
    while True:
        end = data.find(b"\n", pos)
        raw = data[pos:] if end < 0 else data[pos:end]
        ln += 1
        nxt = len(data) if end < 0 else end + 1
        try:
            line = raw.decode("ascii").rstrip("\r")
        except UnicodeDecodeError:
            raise _err(name, "non-ASCII bytes in the PLY header (missing 'end_header'?)", line=ln) from None
        toks = line.split()
        if ln == 1:
            if line.strip() != "ply":
                raise _err(name, "not a PLY file (the first line must be 'ply')", line=1)
        elif not toks or toks[0] in ("comment", "obj_info"):
            pass
        elif toks[0] == "format":
            if len(toks) < 2 or toks[1] not in _PLY_FORMATS:
                got = toks[1] if len(toks) > 1 else ""
                raise _err(name, f"unsupported PLY format {got[:30]!r}", line=ln)
            fmt = toks[1]
        elif toks[0] == "element":
            if len(toks) != 3:
                raise _err(name, f"malformed element line {line[:60]!r}", line=ln)
            try:
                count = int(toks[2])
            except ValueError:
                raise _err(name, f"invalid element count {toks[2][:30]!r}", line=ln) from None
            if count < 0:
                raise _err(name, f"negative element count {count}", line=ln)
            elements.append((toks[1], count, []))
        elif toks[0] == "property":
            if not elements:
                raise _err(name, "property before any element", line=ln)
            if len(toks) == 3:
                prop = _PlyProp(toks[2], _ply_type(name, toks[1], ln))
            elif len(toks) == 5 and toks[1] == "list":
                count_t = _ply_type(name, toks[2], ln)
                if count_t[0] == "f":
                    raise _err(name, f"list count type must be an integer type, got {toks[2]!r}", line=ln)
                prop = _PlyProp(toks[4], _ply_type(name, toks[3], ln), count_t)
            else:
                raise _err(name, f"malformed property line {line[:60]!r}", line=ln)
            elements[-1][2].append(prop)
        elif toks[0] == "end_header":
            break
        else:
            raise _err(name, f"unexpected PLY header line {line[:60]!r}", line=ln)
        if end < 0:
            raise _err(name, "truncated PLY header (no 'end_header' line)")
        pos = nxt
    if fmt is None:
        raise _err(name, "PLY header has no 'format' line")
    return fmt, elements, nxt


def _read_ply(name, data):
    fmt, elements, offset = _parse_ply_header(name, data)
    endian = _PLY_FORMATS[fmt]
    wanted = {}
    for el_name, _, props in elements:
        names = [p.name for p in props]
        if el_name == "vertex":
            for c in "xyz":
                if c not in names:
                    raise _err(name, f"PLY vertex element has no {c!r} property")
                if props[names.index(c)].count_t is not None:
                    raise _err(name, f"PLY vertex property {c!r} must be a scalar, not a list")
            wanted["vertex"] = {"x", "y", "z"}
        elif el_name == "face":
            lst = next((p for p in props if p.name in _PLY_FACE_LISTS), None)
            if lst is None or lst.count_t is None:
                raise _err(name, "PLY face element has no 'vertex_indices' list property")
            if lst.item_t[0] == "f":
                raise _err(name, f"PLY face indices must have an integer type, got {lst.item_t!r}")
            wanted["face"] = {lst.name}
    if "vertex" not in wanted:
        raise _err(name, "PLY file has no vertex element")
    if "face" not in wanted:
        raise _err(name, "mesh has no faces (PLY file has no face element)")

    found = {}
    if endian is None:
        if data.find(b"\x00", offset) >= 0:
            raise _err(name, "binary data (NUL bytes) in an ASCII PLY body")
        nums = _ascii_numbers(data, offset)
        if nums is None:  # something the fast parser does not read: the token path names it
            body = data[offset:].decode("latin-1")
            tokens = body.split()
            try:
                nums = np.array(tokens, dtype=np.float64)
            except ValueError:
                bad = next(t for t in tokens if not _is_float(t))
                raise _err(name, f"invalid number {bad[:30]!r} in the ASCII PLY data") from None
        pos = 0
        for el_name, count, props in elements:
            out, pos = _ply_ascii_element(name, nums, pos, el_name, count, props, wanted.get(el_name, ()))
            found.setdefault(el_name, out)
        if pos != nums.size:
            raise _err(name, f"{nums.size - pos} values left over after the last PLY element")
    else:
        pos = offset
        for el_name, count, props in elements:
            out, pos = _ply_binary_element(
                name, data, pos, endian, el_name, count, props, wanted.get(el_name, ())
            )
            found.setdefault(el_name, out)
        if pos != len(data):
            raise _err(name, f"{len(data) - pos} bytes left over after the last PLY element")

    vert = found["vertex"]
    with np.errstate(invalid="ignore"):  # signalling NaNs are reported by the finiteness check
        V = np.column_stack([np.asarray(vert[c], dtype=np.float64) for c in "xyz"]) if vert else None
    if V is None:
        V = np.empty((0, 3))
    face = found["face"]
    if not face:
        raise _err(name, "mesh has no faces")
    items, sizes = face[next(iter(wanted["face"]))]
    if endian is None:
        integral = np.isfinite(items) & (items == np.floor(items))
        if not integral.all():
            k = int(np.flatnonzero(~integral)[0])
            raise _err(name, f"non-integer PLY face index {float(items[k])!r}")
    if np.any(sizes < 3):
        k = int(np.flatnonzero(sizes < 3)[0])
        raise _err(name, f"face {k}: face has {int(sizes[k])} corners (need at least 3)")
    _check_corner_range(name, items, sizes, V.shape[0])
    return V, _fan(items, sizes)  # _fan makes the int64 array (one copy)


def _list_length(value):
    """A list length read as a float from ASCII PLY: a non-negative integer, or None."""
    value = float(value)
    if not math.isfinite(value) or value < 0 or value != math.floor(value):
        return None
    return int(value)


_PLAIN_NUMBERS = re.compile(rb"[0-9eE+\-.\s]*")


def _ascii_numbers(data, offset):
    """The whitespace-separated decimal numbers of ``data[offset:]`` as float64, parsed by NumPy without a
    Python string per token (a 5.8M-face ASCII PLY: 3.4 GB of tokens before); None when the body holds
    anything but digits, signs, points, exponents and whitespace (``nan``, ``inf``, ``1_0``, garbage: the
    token path reads or refuses those exactly as before)."""
    body = memoryview(data)[offset:]
    if _PLAIN_NUMBERS.fullmatch(body) is None:
        return None
    if re.fullmatch(rb"\s*", body):
        return np.empty(0)  # (NumPy's parser returns [-1.0] for blank text)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        try:
            nums = np.fromstring(bytes(body), dtype=np.float64, sep=" ")
        except (ValueError, DeprecationWarning):
            return None
    # a token the parser cannot finish ("1.2.3", "--1", "1e") stops it early, which NumPy reports by the
    # DeprecationWarning caught above; element counts and left-over values are checked by the caller
    return nums


def _is_float(tok):
    try:
        float(tok)
    except ValueError:
        return False
    return True


def _ply_ascii_element(name, nums, pos, el_name, count, props, wanted):
    """Read one element from the flat ASCII value array; return ``({prop: values}, new_pos)``.

    Scalars come back as 1-D arrays, lists as ``(flat_items, sizes)``; only ``wanted`` properties are kept.
    """
    if count == 0 or not props:
        return {}, pos
    avail = nums.size - pos
    if count * len(props) > avail:  # every property takes at least one value; checked before allocating
        raise _err(
            name, f"truncated: element {el_name!r} declares {count} records, only {avail} values remain"
        )
    lists = [i for i, p in enumerate(props) if p.count_t is not None]
    # fast path: all lists in all records have the lengths found in the first record
    widths, q, ks = [], pos, []
    for p in props:
        if p.count_t is None:
            widths.append(1)
            q += 1
        else:
            k = _list_length(nums[q]) if q < nums.size else None
            if k is None:
                break
            ks.append(k)
            widths.append(1 + k)
            q += 1 + k
    else:
        w = sum(widths)
        if count * w <= avail:
            block = nums[pos : pos + count * w].reshape(count, w)
            cols = np.concatenate(([0], np.cumsum(widths)[:-1]))
            if all(np.all(block[:, cols[i]] == k) for i, k in zip(lists, ks, strict=True)):
                out = {}
                for i, p in enumerate(props):
                    if p.name not in wanted:
                        continue
                    c = cols[i]
                    if p.count_t is None:
                        out[p.name] = block[:, c].copy()
                    else:
                        k = widths[i] - 1
                        out[p.name] = (block[:, c + 1 : c + 1 + k].reshape(-1).copy(), np.full(count, k))
                return out, pos + count * w
    # general path: walk record by record
    vals = {p.name: [] for p in props if p.name in wanted}
    sizes = {p.name: [] for p in props if p.name in wanted and p.count_t is not None}
    q, n = pos, nums.size
    for r in range(count):
        for p in props:
            if q >= n:
                raise _err(name, f"truncated: element {el_name!r} record {r} is incomplete")
            if p.count_t is None:
                if p.name in vals:
                    vals[p.name].append(nums[q])
                q += 1
            else:
                k = _list_length(nums[q])
                if k is None:
                    bad = float(nums[q])
                    raise _err(name, f"element {el_name!r} record {r}: invalid list length {bad!r}")
                if q + 1 + k > n:
                    raise _err(name, f"truncated: element {el_name!r} record {r} is incomplete")
                if p.name in vals:
                    vals[p.name].append(nums[q + 1 : q + 1 + k])
                    sizes[p.name].append(k)
                q += 1 + k
    out = {}
    for pname, v in vals.items():
        if pname in sizes:
            out[pname] = (np.concatenate(v) if v else np.empty(0), np.array(sizes[pname], dtype=np.int64))
        else:
            out[pname] = np.array(v)
    return out, q


def _ply_binary_element(name, data, pos, endian, el_name, count, props, wanted):
    """Binary counterpart of :func:`_ply_ascii_element`, reading from ``data`` at byte offset ``pos``."""
    if count == 0 or not props:
        return {}, pos
    avail = len(data) - pos
    minsize = sum(np.dtype(p.item_t if p.count_t is None else p.count_t).itemsize for p in props)
    if count * minsize > avail:  # checked before allocating
        raise _err(
            name,
            f"truncated binary PLY: element {el_name!r} declares {count} records "
            f"of at least {minsize} bytes, only {avail} bytes remain",
        )

    def dt(code):
        return np.dtype(code).newbyteorder(endian)

    # fast path: probe the first record's list lengths and assume every record has them
    fields, ks, q, ok = [], [], pos, True
    for i, p in enumerate(props):
        if p.count_t is None:
            fields.append((f"p{i}", dt(p.item_t)))
            q += np.dtype(p.item_t).itemsize
            continue
        csize = np.dtype(p.count_t).itemsize
        if q + csize > len(data):
            ok = False
            break
        k = int(np.frombuffer(data, dt(p.count_t), 1, q)[0])
        if k < 0 or q + csize + k * np.dtype(p.item_t).itemsize > len(data):
            ok = False  # let the general path report it
            break
        ks.append((f"c{i}", k))
        fields.append((f"c{i}", dt(p.count_t)))
        fields.append((f"p{i}", dt(p.item_t), (k,)))
        q += csize + k * np.dtype(p.item_t).itemsize
    if ok:
        rec = np.dtype(fields)
        if count * rec.itemsize <= avail:
            arr = np.frombuffer(data, rec, count, pos)
            if all(np.all(arr[c] == k) for c, k in ks):
                out = {}
                for i, p in enumerate(props):
                    if p.name not in wanted:
                        continue
                    col = arr[f"p{i}"]  # views into the file's bytes: the caller makes the one copy
                    if p.count_t is None:
                        out[p.name] = col
                    else:
                        k = col.shape[1]  # the same length in every record: a broadcast, not an array
                        out[p.name] = (col.reshape(-1), np.broadcast_to(np.int64(k), (count,)))
                return out, pos + count * rec.itemsize
    # general path: walk record by record
    ops = []
    for p in props:
        item = struct.Struct(endian + _STRUCT_CODES[p.item_t])
        cnt = None if p.count_t is None else struct.Struct(endian + _STRUCT_CODES[p.count_t])
        ops.append((p.name, p.name in wanted, item, cnt, dt(p.item_t)))
    vals = {p.name: [] for p in props if p.name in wanted}
    sizes = {p.name: [] for p in props if p.name in wanted and p.count_t is not None}
    q, n = pos, len(data)
    try:
        for r in range(count):
            for pname, keep, item, cnt, item_dt in ops:
                if cnt is None:
                    if keep:
                        vals[pname].append(item.unpack_from(data, q)[0])
                    q += item.size
                    continue
                k = cnt.unpack_from(data, q)[0]
                q += cnt.size
                if k < 0:
                    raise _err(name, f"element {el_name!r} record {r}: negative list length {k}")
                if q + k * item.size > n:
                    raise struct.error("short list")
                if keep:
                    vals[pname].append(np.frombuffer(data, item_dt, k, q))
                    sizes[pname].append(k)
                q += k * item.size
            if q > n:
                raise struct.error("short record")
    except struct.error:
        raise _err(name, f"truncated binary PLY: element {el_name!r} record {r} is incomplete") from None
    out = {}
    for pname, v in vals.items():
        if pname in sizes:
            out[pname] = (np.concatenate(v) if v else np.empty(0), np.array(sizes[pname], dtype=np.int64))
        else:
            out[pname] = np.array(v)
    return out, q


def _format_ply(V, F):
    index_t = "int" if V.shape[0] < 2**31 else "uint"
    header = (
        "ply\nformat ascii 1.0\ncomment written by meshlines\n"
        f"element vertex {V.shape[0]}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {F.shape[0]}\nproperty list uchar {index_t} vertex_indices\nend_header\n"
    )
    return (
        header
        + ("%.17g %.17g %.17g\n" * V.shape[0]) % tuple(V.ravel().tolist())
        + ("3 %d %d %d\n" * F.shape[0]) % tuple(F.ravel().tolist())
    )


# ----------------------------------------------------------------------------------------------------------
# STL
# ----------------------------------------------------------------------------------------------------------

_STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attr", "<u2")])


def _read_stl(name, data):
    size = len(data)
    n = struct.unpack_from("<I", data, 80)[0] if size >= 84 else None
    starts_solid = data[:1024].lstrip()[:5].lower() == b"solid"
    textual = starts_solid and b"\x00" not in data
    if n is not None and size == 84 + 50 * n:
        # the size rule decides; only a pure-ASCII file that also ends like an ASCII STL overrides it
        if not (textual and data.isascii() and b"endsolid" in data[-1024:].lower()):
            if n == 0:
                raise _err(name, "mesh has no faces (binary STL with 0 triangles)")
            rec = np.frombuffer(data, _STL_RECORD, n, 84)
            with np.errstate(invalid="ignore"):  # signalling NaNs are reported by the finiteness check
                V = rec["corners"].reshape(-1, 3).astype(np.float64)
            return V, np.arange(3 * n, dtype=np.int64).reshape(n, 3)
    if textual:
        return _read_stl_ascii(name, data)
    if n is None:
        raise _err(name, f"not an STL file: {size} bytes is too small for a binary STL and no 'solid' found")
    if size < 84 + 50 * n:
        raise _err(name, f"truncated binary STL: header says {n} triangles, file holds {(size - 84) // 50}")
    raise _err(
        name,
        f"not a valid binary STL: header says {n} triangles ({84 + 50 * n} bytes) "
        f"but the file has {size} bytes",
    )


def _read_stl_ascii(name, data):
    text = _decode_text(name, data, "STL")
    coords, sizes = [], []
    in_loop, loop_start, loop_line = False, 0, 0
    for ln, line in enumerate(text.splitlines(), 1):
        t = line.split()
        if not t:
            continue
        kw = t[0].lower()
        if kw == "vertex":
            if not in_loop:
                raise _err(name, "'vertex' outside an 'outer loop'", line=ln)
            if len(t) < 4:
                raise _err(name, f"expected 3 coordinates, got {len(t) - 1}", line=ln)
            try:
                coords.append((float(t[1]), float(t[2]), float(t[3])))
            except ValueError:
                raise _err(name, f"invalid vertex coordinates {' '.join(t[1:4])[:60]!r}", line=ln) from None
        elif kw == "outer":
            if in_loop:
                raise _err(name, "nested 'outer loop'", line=ln)
            in_loop, loop_start, loop_line = True, len(coords), ln
        elif kw == "endloop":
            if not in_loop:
                raise _err(name, "'endloop' without 'outer loop'", line=ln)
            k = len(coords) - loop_start
            if k < 3:
                raise _err(name, f"facet has {k} vertices (need at least 3)", line=ln)
            sizes.append(k)
            in_loop = False
        elif kw in ("solid", "endsolid", "facet", "endfacet"):
            continue
        else:
            raise _err(name, f"unrecognised ASCII STL keyword {t[0][:20]!r}", line=ln)
    if in_loop:
        raise _err(name, "truncated ASCII STL: file ends inside a facet", line=loop_line)
    if not sizes:
        raise _err(name, "mesh has no faces (no facets in the ASCII STL)")
    return np.array(coords, dtype=np.float64), _fan(np.arange(len(coords)), sizes)


def _write_stl(name, V, F):
    m = F.shape[0]
    if m >= 2**32:
        raise ValueError(f"F: binary STL holds fewer than 2**32 triangles, got {m}")
    corners = V[F]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    normal = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
    rec = np.zeros(m, dtype=_STL_RECORD)
    rec["normal"] = normal
    rec["corners"] = corners
    header = b"binary STL written by meshlines".ljust(80, b" ")
    with open(name, "wb") as fh:
        fh.write(header)
        fh.write(struct.pack("<I", m))
        fh.write(rec.tobytes())


# ----------------------------------------------------------------------------------------------------------
# VTK / VTP (optional dependency, imported lazily)
# ----------------------------------------------------------------------------------------------------------


def _import_vtk():
    """Import the vtk pieces used here, or raise ``ImportError`` naming the extra."""
    try:
        from vtkmodules.util import numpy_support
        from vtkmodules.vtkCommonCore import vtkPoints
        from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
        from vtkmodules.vtkIOLegacy import vtkPolyDataReader, vtkPolyDataWriter, vtkUnstructuredGridReader
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
    except ImportError as e:
        raise ImportError(
            f"reading or writing .vtk/.vtp files needs the 'vtk' package; {_RENDER_EXTRA_HINT}"
        ) from e
    return {
        "np": numpy_support,
        "vtkPoints": vtkPoints,
        "vtkCellArray": vtkCellArray,
        "vtkPolyData": vtkPolyData,
        "vtkPolyDataReader": vtkPolyDataReader,
        "vtkPolyDataWriter": vtkPolyDataWriter,
        "vtkUnstructuredGridReader": vtkUnstructuredGridReader,
        "vtkXMLPolyDataReader": vtkXMLPolyDataReader,
        "vtkXMLPolyDataWriter": vtkXMLPolyDataWriter,
    }


def _collect_vtk_errors(obj):
    """Attach observers to a vtk object; return the list that will receive its error messages."""
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.vtkCommonCore import VTK_STRING

    messages = []

    @calldata_type(VTK_STRING)
    def on_error(_obj, _event, text):
        lines = [s for s in str(text).splitlines() if s.strip()]
        messages.append(lines[-1] if lines else "unknown VTK error")

    obj.AddObserver("ErrorEvent", on_error)
    return messages


_VTK_CELL_TRIANGLE, _VTK_CELL_POLYGON, _VTK_CELL_QUAD = 5, 7, 9
_LEGACY_TYPES = {
    b"unsigned_char": "u1", b"char": "i1", b"unsigned_short": "u2", b"short": "i2", b"unsigned_int": "u4",
    b"int": "i4", b"unsigned_long": "u8", b"long": "i8", b"float": "f4", b"double": "f8",
    b"vtkidtype": "i4",  # legacy files store vtkIdType as 32-bit
    b"vtktypeint8": "i1", b"vtktypeuint8": "u1", b"vtktypeint16": "i2", b"vtktypeuint16": "u2",
    b"vtktypeint32": "i4", b"vtktypeuint32": "u4", b"vtktypeint64": "i8", b"vtktypeuint64": "u8",
    b"vtktypefloat32": "f4", b"vtktypefloat64": "f8",
}  # fmt: skip
_LEGACY_CELL_SECTIONS = (b"vertices", b"lines", b"polygons", b"triangle_strips", b"cells")
_TOKEN = re.compile(rb"[^ \t\r\n\v\f]+")
_LEGACY_INT = re.compile(rb"[ \t\r\n\v\f]*([+-]?[0-9]+)")


class _UnsupportedCells(ValueError):
    """Valid VTK cells that are not surface polygons."""


class _LegacyProbe:
    """Walk the geometry sections of a legacy VTK file with bounds and index checks before VTK reads it.

    VTK's legacy reader trusts the cell records (``n i1 .. in`` before version 5, ``OFFSETS`` and
    ``CONNECTIVITY`` arrays from version 5) and can crash on corrupt ones. This reads ``POINTS``, the cell
    sections and ``CELL_TYPES`` (ASCII tokens or big-endian binary), checks that every record fits and every
    index names an existing point, and stops at the first attribute section (``POINT_DATA`` ...), which VTK
    parses on its own.
    """

    def __init__(self, data, pos, binary, v5):
        self.data, self.pos, self.binary, self.v5 = data, pos, binary, v5

    def word(self):
        """Next whitespace-delimited word, as VTK's ``ReadString`` reads it, or None at the end."""
        m = _TOKEN.search(self.data, self.pos)
        if m is None:
            self.pos = len(self.data)
            return None
        self.pos = m.end()
        return m.group(0)

    def integer(self):
        """Next integer as a C++ stream ``>>`` reads it: skip whitespace, read digits, stop there."""
        m = _LEGACY_INT.match(self.data, self.pos)
        if m is None:
            raise ValueError("expected an integer count")
        self.pos = m.end()
        return int(m.group(1))

    def end_line(self):
        """Binary data starts after the end of the keyword line."""
        if self.binary:
            nl = self.data.find(b"\n", self.pos)
            self.pos = len(self.data) if nl < 0 else nl + 1

    def values(self, count, vtype):
        code = _LEGACY_TYPES.get(vtype.lower())
        if code is None:
            raise ValueError(f"unsupported data type {vtype[:20]!r}")
        if count < 0:
            raise ValueError("negative count")
        if self.binary:
            size = count * np.dtype(code).itemsize
            if self.pos + size > len(self.data):
                raise ValueError("binary data runs past the end of the file")
            out = np.frombuffer(self.data, np.dtype(code).newbyteorder(">"), count, self.pos)
            self.pos += size
            return out
        if count > len(self.data) - self.pos:
            raise ValueError("fewer values than declared")
        toks = []
        it = _TOKEN.finditer(self.data, self.pos)
        for _ in range(count):
            m = next(it, None)
            if m is None:
                raise ValueError("fewer values than declared")
            toks.append(m.group(0))
        if toks:
            self.pos = m.end()
        return np.array(toks, dtype=np.float64)

    def cells(self, keyword, a, b, n_points):
        if self.v5:
            for label, count in ((b"offsets", a), (b"connectivity", b)):
                w = self.word()
                if w is None or w.lower() != label:
                    raise ValueError(f"{keyword.decode()} without {label.decode().upper()}")
                t = self.word()
                if t is None:
                    raise ValueError(f"{keyword.decode()} {label.decode().upper()} has no type")
                self.end_line()
                if label == b"offsets":
                    offsets = self.values(count, t)
                else:
                    conn = self.values(count, t)
            if a and (offsets[0] != 0 or offsets[-1] != b or np.any(np.diff(offsets) < 0)):
                raise ValueError(f"{keyword.decode()} offsets are inconsistent with the connectivity")
            n_cells = max(a - 1, 0)
        else:
            recs = self.values(b, b"int")
            k0 = int(recs[0]) if b and np.isfinite(recs[0]) else -1
            if a and k0 >= 0 and b == a * (1 + k0) and np.all(recs[:: 1 + k0] == k0):
                conn = recs.reshape(a, 1 + k0)[:, 1:].ravel()  # all cells of one size: the usual case
            else:
                starts, q = [], 0
                while q < b and len(starts) < a:
                    k = recs[q]
                    if not (0 <= k <= b - q - 1):
                        raise ValueError(f"{keyword.decode()} record {len(starts)} is corrupt")
                    starts.append(q)
                    q += 1 + int(k)
                if len(starts) != a or q != b:
                    raise ValueError(f"{keyword.decode()} records do not add up to the declared size")
                mask = np.ones(b, dtype=bool)
                mask[np.asarray(starts, dtype=np.int64)] = False
                conn = recs[mask]
            n_cells = a
        if conn.size and n_points is not None and (conn.min() < 0 or conn.max() >= n_points):
            raise ValueError(f"{keyword.decode()} index out of range")
        if conn.size and not np.all(conn == np.floor(conn)):
            raise ValueError(f"{keyword.decode()} indices are not integers")
        return n_cells

    def check(self):
        # keywords are matched on their prefix, case-insensitively, as VTK's readers do
        n_points, n_cells = None, 0
        while (w := self.word()) is not None:
            kw = w.lower()
            if kw.startswith(b"points"):
                n_points = self.integer()
                t = self.word()
                if t is None:
                    raise ValueError("POINTS has no type")
                self.end_line()
                self.values(3 * n_points, t)
            elif kw.startswith(b"cell_types"):
                n = self.integer()
                self.end_line()
                types = self.values(n, b"int")
                if n != n_cells:
                    raise ValueError(f"CELL_TYPES lists {n} cells, CELLS has {n_cells}")
                bad = np.flatnonzero(~np.isin(types, (_VTK_CELL_TRIANGLE, _VTK_CELL_POLYGON, _VTK_CELL_QUAD)))
                if bad.size:
                    raise _UnsupportedCells(
                        f"{bad.size} cells are not triangles or polygons (first: cell {int(bad[0])}, "
                        f"VTK type {int(types[bad[0]])}); only surface meshes are supported"
                    )
            elif kw.startswith(_LEGACY_CELL_SECTIONS):
                label = next(k for k in _LEGACY_CELL_SECTIONS if kw.startswith(k)).upper()
                a, b = self.integer(), self.integer()
                self.end_line()
                count = self.cells(label, a, b, n_points)
                if label == b"CELLS":
                    n_cells = count
            elif kw.startswith(b"metadata"):  # a block of lines ending at an empty line
                nl = self.data.find(b"\n", self.pos)
                self.pos = len(self.data) if nl < 0 else nl + 1
                while self.pos < len(self.data):
                    end = self.data.find(b"\n", self.pos)
                    end = len(self.data) if end < 0 else end
                    blank = not self.data[self.pos : end].strip()
                    self.pos = end + 1
                    if blank:
                        break
            else:
                return  # attribute data and anything else: VTK's own parsing


_LEGACY_CELLS = re.compile(
    rb"\n(POLYGONS|VERTICES|LINES|TRIANGLE_STRIPS|CELLS)[ \t]+\d+[ \t]+\d+[ \t]*\r?\n(OFFSETS\b)?"
)
_LEGACY_VERSION = re.compile(rb"# vtk DataFile Version ([2-4]\.\d+|5\.[01])[ \t]*")
_LEGACY_COUNT = re.compile(rb"\b(POINTS|POLYGONS|CELLS|VERTICES|LINES|TRIANGLE_STRIPS|CELL_TYPES)[ \t]+(\d+)")
_XML_COUNT = re.compile(rb"\bNumberOf(Points|Polys|Verts|Lines|Strips|Cells)\s*=\s*[\"'](\d+)[\"']")


def _read_vtk(name, vtk, ext):
    with open(name, "rb") as fh:
        data = fh.read()
    size = len(data)
    kind = "POLYDATA"
    if ext == ".vtk":
        # VTK trusts this header blindly (an unknown version switches it to an old cell layout that can
        # crash it on newer data), so the four header lines are checked here first
        lines = data[:4096].split(b"\n", 4)
        if len(lines) < 5 or not _LEGACY_VERSION.fullmatch(lines[0].rstrip(b"\r")):
            raise _err(name, "not a legacy VTK file (expected '# vtk DataFile Version 2.0' to '5.1' header)")
        if lines[2].strip().upper() not in (b"ASCII", b"BINARY"):
            raise _err(name, "legacy VTK: line 3 must be ASCII or BINARY", line=3)
        m = re.fullmatch(rb"DATASET[ \t]+(\w+)[ \t\r]*", lines[3])
        kind = m.group(1).decode("ascii").upper() if m else None
        if kind == "POLYDATA":
            reader = vtk["vtkPolyDataReader"]()
        elif kind == "UNSTRUCTURED_GRID":
            reader = vtk["vtkUnstructuredGridReader"]()
        else:
            raise _err(name, f"unsupported legacy VTK dataset {kind!r} (need POLYDATA or UNSTRUCTURED_GRID)")
        # version 5 stores cells as OFFSETS + CONNECTIVITY arrays, older versions as (n, i1..in) records;
        # VTK picks the layout from the version line alone and crashes on the wrong one
        new_layout = lines[0].rstrip(b"\r").split()[-1].startswith(b"5")
        for mm in _LEGACY_CELLS.finditer(data):
            if bool(mm.group(2)) != new_layout:
                what = mm.group(1).decode()
                raise _err(name, f"legacy VTK: {what} cell layout does not match the file version")
        # every point or cell takes at least one byte, so a larger declared count means a broken header
        seen = set()
        for mm in _LEGACY_COUNT.finditer(data):
            key = mm.group(1)
            if key in seen:
                continue
            seen.add(key)
            if int(mm.group(2)) > size:
                raise _err(
                    name, f"{key.decode()} count {int(mm.group(2))} exceeds the file size ({size} bytes)"
                )
        header_end = sum(len(x) + 1 for x in lines[:4])
        binary = lines[2].strip().upper() == b"BINARY"
        try:
            _LegacyProbe(data, header_end, binary, new_layout).check()
        except _UnsupportedCells as e:
            raise _err(name, str(e)) from None
        except (ValueError, OverflowError) as e:
            raise _err(name, f"corrupt legacy VTK file ({e})") from None
    else:
        if b"<VTKFile" not in data[:4096] or b"PolyData" not in data[:4096]:
            raise _err(name, "not a VTK XML PolyData file (no '<VTKFile type=\"PolyData\"' element)")
        # compressed data can shrink by about 1000x at most (zlib), which bounds honest counts
        for mm in _XML_COUNT.finditer(data[: 1 << 20]):
            if int(mm.group(2)) > 1032 * size:
                what = f"NumberOf{mm.group(1).decode()}={int(mm.group(2))}"
                raise _err(name, f"{what} is impossible for a {size}-byte file")
        _check_vtp(name, data)
        reader = vtk["vtkXMLPolyDataReader"]()
    errors = _collect_vtk_errors(reader)
    reader.SetFileName(name)
    reader.Update()
    if errors:
        raise _err(name, f"VTK could not read the file: {errors[0]}")
    out = reader.GetOutput()
    if out is None or out.GetPoints() is None or out.GetNumberOfPoints() == 0:
        raise _err(name, "mesh has no vertices")
    to_np = vtk["np"].vtk_to_numpy
    with np.errstate(invalid="ignore"):  # signalling NaNs are reported by the finiteness check
        V = np.array(to_np(out.GetPoints().GetData()), dtype=np.float64).reshape(-1, 3)
    if kind == "UNSTRUCTURED_GRID":
        cells = out.GetCells()
        types = _vtk_cell_types(out, to_np)
        bad = np.flatnonzero(~np.isin(types, (_VTK_CELL_TRIANGLE, _VTK_CELL_POLYGON, _VTK_CELL_QUAD)))
        if bad.size:
            raise _err(
                name,
                f"{bad.size} cells are not triangles or polygons (first: cell {int(bad[0])}, "
                f"VTK type {int(types[bad[0]])}); only surface meshes are supported",
            )
    else:
        others = {
            "vertex": out.GetNumberOfVerts(),
            "line": out.GetNumberOfLines(),
            "triangle-strip": out.GetNumberOfStrips(),
        }
        others = {k: v for k, v in others.items() if v}
        if others:
            listing = ", ".join(f"{v} {k} cells" for k, v in others.items())
            raise _err(name, f"only triangle and polygon cells are supported, file also has {listing}")
        cells = out.GetPolys()
    if cells is None or cells.GetNumberOfCells() == 0:
        raise _err(name, "mesh has no faces")
    offsets = np.asarray(to_np(cells.GetOffsetsArray()), dtype=np.int64)
    conn = np.asarray(to_np(cells.GetConnectivityArray()), dtype=np.int64)
    if offsets.size < 1 or offsets[0] != 0 or offsets[-1] != conn.size or np.any(np.diff(offsets) < 0):
        raise _err(name, "inconsistent cell offsets and connectivity")
    sizes = np.diff(offsets)
    if np.any(sizes < 3):
        k = int(np.flatnonzero(sizes < 3)[0])
        raise _err(name, f"cell {k}: face has {int(sizes[k])} corners (need at least 3)")
    _check_corner_range(name, conn, sizes, V.shape[0], what="cell")
    return V, _fan(conn, sizes)


_BASE64_TEXT = re.compile(rb"[A-Za-z0-9+/=]*")
_XML_CHILD = re.compile(rb"<([A-Za-z_]\w*)\b[^>]*?(?:/>|>.*?</\1\s*>)", re.S)
_XML_TAG_ATTR = re.compile(rb"""([A-Za-z_]+)\s*=\s*["']([^"']*)["']""")
_VTP_TYPES = {b"Int8": "i1", b"UInt8": "u1", b"Int16": "i2", b"UInt16": "u2", b"Int32": "i4", b"UInt32": "u4",
              b"Int64": "i8", b"UInt64": "u8", b"Float32": "f4", b"Float64": "f8"}  # fmt: skip


def _xml_attrs(tag):
    return {k.decode("ascii", "replace"): v for k, v in _XML_TAG_ATTR.findall(tag)}


class _VtpProbe:
    """Check a VTP file the way VTK's XML reader will read it, so that corrupt files fail here, not in VTK.

    VTK trusts the size headers of binary arrays and the contents of the cell ``offsets`` and
    ``connectivity`` arrays; corrupt values there can crash it (out-of-bounds access or a huge
    allocation). This walks every binary array with bounds checks (uncompressed arrays start with their byte
    count, compressed ones with ``[n_blocks, block_size, last_size, compressed sizes...]``, all of the file's
    ``header_type``; base64 encodes a compression header separately from the blocks and an uncompressed
    header together with its data) and decodes the cell arrays to check that offsets are monotone and
    consistent with the connectivity, and that the connectivity indexes existing points. Arrays compressed
    with a codec outside the standard library (LZ4) are bounds-checked but not decoded.
    """

    def __init__(self, data):
        self.data = data
        root = re.search(rb"<VTKFile\b[^>]*>", data[:4096])
        attrs = _xml_attrs(root.group(0)) if root else {}
        self.hsize = 8 if attrs.get("header_type", b"UInt32") == b"UInt64" else 4
        self.order = ">" if attrs.get("byte_order", b"LittleEndian") == b"BigEndian" else "<"
        self.hcode = "Q" if self.hsize == 8 else "I"
        self.compressor = attrs.get("compressor") or None
        app = re.search(rb"<AppendedData\b[^>]*>", data)
        self.xml_end = app.start() if app else len(data)
        self.app_b64 = False
        self.app_start = self.app_end = 0
        if app:
            start = app.end()
            while start < len(data) and data[start] in b" \t\r\n":
                start += 1
            end = data.rfind(b"</AppendedData>")
            if start >= len(data) or data[start] != ord("_") or end < start:
                raise ValueError("appended data must start with '_' after the tag")
            self.app_start, self.app_end = start + 1, end
            self.app_b64 = _xml_attrs(app.group(0)).get("encoding", b"raw") == b"base64"
            if self.app_b64 and not _BASE64_TEXT.fullmatch(data[start + 1 : end].rstrip()):
                raise ValueError("invalid characters in base64 appended data")

    def _header_ints(self, raw, count):
        return struct.unpack_from(self.order + self.hcode * count, raw, 0)

    def binary(self, buf, pos, end, b64, decode):
        """``(payload or None, used, nbytes)`` for the binary array at ``buf[pos:end]``; raise if it overruns.

        Compressed blocks are always inflated (one at a time, capped at their declared size) to check the
        declared sizes, since VTK allocates by them.
        """

        def chars(nbytes):
            return 4 * -(-nbytes // 3) if b64 else nbytes

        def take(p, nbytes):  # nbytes of payload stored from p; returns (bytes, used)
            used = chars(nbytes)
            if p + used > end:
                raise ValueError("array runs past the end of its data")
            chunk = buf[p : p + used]
            return (binascii.a2b_base64(chunk, strict_mode=True) if b64 else chunk), used

        first = 8 if self.hsize == 4 else 12  # base64 characters holding at least one header integer
        lead_len = first if b64 else self.hsize
        if pos + lead_len > end:
            raise ValueError("array header runs past the end of its data")
        lead = buf[pos : pos + lead_len]
        lead = binascii.a2b_base64(lead, strict_mode=True) if b64 else lead
        (n0,) = struct.unpack_from(self.order + self.hcode, lead, 0)
        if not self.compressor:
            raw, used = take(pos, self.hsize + n0)
            return (raw[self.hsize : self.hsize + n0] if decode else None), used, n0
        if n0 > end:
            raise ValueError("impossible block count")
        header, hused = take(pos, self.hsize * (3 + n0))
        ints = self._header_ints(header, 3 + n0)
        block, last, comp = ints[1], ints[2], ints[3:]
        if n0 and (block == 0 or last > block):
            raise ValueError("invalid compression block sizes")  # VTK divides by the block size
        blocks, dused = take(pos + hused, sum(comp))
        known = self.compressor in (b"vtkZLibDataCompressor", b"vtkLZMADataCompressor")
        out, q, nbytes = [], 0, 0
        for i, c in enumerate(comp):
            want = last if (i == n0 - 1 and last) else block
            nbytes += want
            if not known:  # LZ4 cannot expand a block more than 255-fold
                if want > 255 * c + 64:
                    raise ValueError("impossible compressed block size")
                continue
            if want > 1 << 40:
                raise ValueError("impossible block size")
            if self.compressor == b"vtkZLibDataCompressor":
                piece = zlib.decompressobj().decompress(blocks[q : q + c], want)
            else:
                piece = lzma.LZMADecompressor().decompress(blocks[q : q + c], want)
            if len(piece) != want:
                raise ValueError("compressed block has the wrong size")
            if decode:
                out.append(piece)
            q += c
        return (b"".join(out) if decode and known else None), hused + dused, nbytes

    def array(self, tag, inner, decode):
        """Values of one ``<DataArray>`` (a float64 or integer ndarray), or None if not decoded."""
        a = _xml_attrs(tag)
        fmt = a.get("format", b"ascii")
        code = _VTP_TYPES.get(a.get("type", b""))
        if fmt == b"ascii":
            if not decode:
                return None
            return np.array(inner.split(), dtype=np.float64)
        inner = _XML_CHILD.sub(b"", inner)  # e.g. <InformationKey> children after the data
        if fmt == b"binary":
            text = re.sub(rb"\s+", b"", inner)
            if not _BASE64_TEXT.fullmatch(text):
                raise ValueError("invalid characters in base64 data")  # VTK's decoder would misread them
            if not text:
                return None
            raw, _, nbytes = self.binary(text, 0, len(text), True, decode and code is not None)
        elif fmt == b"appended":
            off = int(a.get("offset", b"0") or 0)
            raw, _, nbytes = self.binary(self.data, self.app_start + off, self.app_end, self.app_b64,
                                         decode and code is not None)  # fmt: skip
        else:
            raise ValueError(f"unknown DataArray format {fmt[:20]!r}")
        if code is not None and nbytes % np.dtype(code).itemsize:
            raise ValueError("array byte count is not a multiple of its type size")
        if raw is None:
            return nbytes // np.dtype(code).itemsize if code is not None else None
        dt = np.dtype(code).newbyteorder(self.order)
        if len(raw) % dt.itemsize:
            raise ValueError("array byte count is not a multiple of its type size")
        return np.frombuffer(raw, dt)

    def check(self):
        xml = self.data[: self.xml_end]
        tags = list(re.finditer(rb"<DataArray\b[^>]*?(/?)>", xml))
        # 1. every array's binary layout, and appended arrays must not overlap
        spans = []
        for mm in tags:
            a = _xml_attrs(mm.group(0))
            # VTK aborts the interpreter on a non-positive component count
            ncomp = a.get("NumberOfComponents")
            if ncomp is not None:
                if not re.fullmatch(rb"\s*\d{1,6}\s*", ncomp) or not 1 <= int(ncomp) <= 1 << 16:
                    raise ValueError(f"invalid NumberOfComponents {ncomp[:20]!r}")
            inner = b""
            if not mm.group(1):
                close = xml.find(b"</DataArray>", mm.end())
                if close < 0:
                    raise ValueError("unclosed DataArray")
                inner = xml[mm.end() : close]
            self.array(mm.group(0), inner, decode=False)
            if a.get("format") == b"appended":
                off = int(a.get("offset", b"0") or 0)
                _, used, _ = self.binary(self.data, self.app_start + off, self.app_end, self.app_b64, False)
                spans.append((off, used))
        spans = sorted(set(spans))
        for (o1, u1), (o2, _) in zip(spans, spans[1:], strict=False):
            if o1 != o2 and o1 + u1 > o2:
                raise ValueError("appended arrays overlap")
        # 2. the cell arrays of every piece
        for piece in re.finditer(rb"<Piece\b([^>]*)>(.*?)</Piece>", xml, re.S):
            pattrs = _xml_attrs(piece.group(1))
            n_points = int(pattrs.get("NumberOfPoints", b"0") or 0)
            pts = re.search(rb"<Points\b[^>]*>\s*(<DataArray\b[^>]*?(/?)>)", piece.group(2))
            if pts and n_points:
                a = _xml_attrs(pts.group(1))
                if a.get("format") in (b"binary", b"appended"):
                    inner = b"" if pts.group(2) else piece.group(2)[pts.end() :].split(b"</DataArray>", 1)[0]
                    count = self.array(pts.group(1), inner, decode=False)
                    ncomp = int(a.get("NumberOfComponents", b"1") or 1)
                    if count is not None and count < n_points * ncomp:
                        raise ValueError("the Points array is shorter than NumberOfPoints")
            for section in (b"Verts", b"Lines", b"Strips", b"Polys"):
                n_cells = int(pattrs.get("NumberOf" + section.decode(), b"0") or 0)
                sec = re.search(rb"<" + section + rb"\b[^>]*>(.*?)</" + section + rb">", piece.group(2), re.S)
                if not sec:
                    if n_cells:
                        raise ValueError(f"{section.decode()} cells declared but no arrays for them")
                    continue
                arrays = {}
                for mm in re.finditer(rb"<DataArray\b[^>]*?(/?)>", sec.group(1)):
                    nm = _xml_attrs(mm.group(0)).get("Name")
                    inner = b""
                    if not mm.group(1):
                        close = sec.group(1).find(b"</DataArray>", mm.end())
                        inner = sec.group(1)[mm.end() : close]
                    arrays[nm] = self.array(mm.group(0), inner, decode=True)
                conn, offs = arrays.get(b"connectivity"), arrays.get(b"offsets")
                if not isinstance(conn, np.ndarray) or not isinstance(offs, np.ndarray):
                    if n_cells and (b"connectivity" not in arrays or b"offsets" not in arrays):
                        raise ValueError(f"{section.decode()} cells declared but arrays missing")
                    continue  # not decodable here (LZ4)
                if offs.size not in (n_cells, n_cells + 1):
                    raise ValueError(f"{section.decode()} offsets do not match NumberOf{section.decode()}")
                if offs.size and (np.any(np.diff(offs) < 0) or offs[0] < 0 or offs[-1] != conn.size):
                    raise ValueError(f"{section.decode()} offsets are inconsistent with the connectivity")
                if conn.size and (conn.min() < 0 or conn.max() >= n_points):
                    raise ValueError(f"{section.decode()} connectivity indexes missing points")


def _check_vtp(name, data):
    try:
        _VtpProbe(data).check()
    except (ValueError, OverflowError, struct.error, binascii.Error, zlib.error, lzma.LZMAError) as e:
        raise _err(name, f"corrupt or truncated VTP file ({e})") from None


def _vtk_cell_types(grid, to_np):
    """Cell type ids of an unstructured grid (``GetCellTypes()`` returns the array since VTK 9.6)."""
    if grid.GetNumberOfCells() == 0:
        return np.empty(0, dtype=np.uint8)
    try:
        arr = grid.GetCellTypes()
    except TypeError:  # older VTK: GetCellTypes needs a vtkCellTypes argument
        arr = grid.GetCellTypesArray()
    return np.asarray(to_np(arr))


def _write_vtk(name, V, F, ext):
    vtk = _import_vtk()
    parent = os.path.dirname(os.path.abspath(name))
    if not os.path.isdir(parent):
        raise FileNotFoundError(f"{name}: directory {parent!r} does not exist")
    ns = vtk["np"]
    points = vtk["vtkPoints"]()
    points.SetData(ns.numpy_to_vtk(V, deep=True))
    cells = vtk["vtkCellArray"]()
    offsets = np.arange(0, 3 * F.shape[0] + 1, 3, dtype=np.int64)
    cells.SetData(
        ns.numpy_to_vtkIdTypeArray(offsets, deep=True), ns.numpy_to_vtkIdTypeArray(F.ravel(), deep=True)
    )
    poly = vtk["vtkPolyData"]()
    poly.SetPoints(points)
    poly.SetPolys(cells)
    if ext == ".vtk":
        writer = vtk["vtkPolyDataWriter"]()
        writer.SetFileTypeToBinary()
    else:
        writer = vtk["vtkXMLPolyDataWriter"]()
    errors = _collect_vtk_errors(writer)
    writer.SetFileName(name)
    writer.SetInputData(poly)
    if writer.Write() != 1 or errors:
        raise OSError(f"{name}: VTK writer failed: {errors[0] if errors else 'unknown error'}")
