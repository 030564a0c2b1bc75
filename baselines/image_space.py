"""Image-space feature lines: edges and ridges detected in rendered depth, normal and shading buffers.

The classic alternative to object-space feature lines (``docs/feature-lines.md`` §1–§2): render the mesh for a
:class:`~meshlines.camera.Camera`, then run 2D detectors on the G-buffer (Saito & Takahashi 1990; Decaudin
1996). Silhouettes are depth discontinuities, creases are normal discontinuities, and tone edges or dark
lines of the shading give further lines. The results are pixels *and* points on the surface, so they can be
compared with object-space :class:`~meshlines.lines.LineSet` results by 3D point-set metrics, or in the image
by rasterising a line set with :func:`rasterize_lines`.

:func:`render_buffers`
    One off-screen pyvista pass renders the face id of every pixel (flat 24-bit colours, lighting and
    anti-aliasing off) together with VTK's z-buffer (``Plotter.get_image_depth``, converted to the camera's
    depth). Per pixel the viewing ray through the pixel centre is intersected with the plane of its face,
    which gives the exact depth, the surface point and its barycentric coordinates; normals are interpolated
    from per-corner normals (smooth within ``feature_angle``, split across sharper edges, as VTK's
    ``vtkPolyDataNormals`` does), and the shading is Lambertian, ``max(0, n·l)``, in float64.
:func:`image_space_lines`
    Canny (``skimage.feature.canny``) on the depth, the normal and the shading buffer, or a ridge filter
    (``skimage.filters.sato`` or ``meijering``) on the shading or the depth; each detected pixel is
    back-projected to the surface through the buffers (on the nearer side of a depth discontinuity).
:meth:`ImageLines.to_lineset`
    Joins the surface points of neighbouring line pixels into segments on the mesh (a
    :class:`~meshlines.lines.LineSet`).
:class:`ImageSpace`
    Registry entry ``image_space`` (role ``"lines"``) taking the camera keywords of the view-dependent methods
    (``view=`` / ``camera=``, as :func:`meshlines.methods.contours`), plus ``width`` and ``height``.

pyvista/vtk (extra ``render``) and scikit-image (extra ``image``) are imported when first needed.

Examples
--------
>>> import numpy as np
>>> import meshlines.datasets_gen as dg
>>> from meshlines import Mesh
>>> from meshlines.camera import Camera
>>> s = dg.sphere(1.0, subdivisions=3)
>>> mesh = Mesh(s.V, s.F)
>>> cam = Camera((0, 0, 4), (0, 0, 0), (0, 1, 0), parallel=True, parallel_scale=1.25, width=64, height=64)
>>> res = image_space_lines(mesh, cam, source="depth")
>>> r = np.linalg.norm(res.points[:, :2], axis=1)  # the contour is the circle x² + y² = 1, z = 0
>>> bool(len(r) > 100 and np.abs(r - 1).max() < 0.05 and np.abs(res.points[:, 2]).max() < 0.3)
True
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from scipy.ndimage import distance_transform_edt

from meshlines._validation import check_choice, check_in_range, check_mesh_arrays
from meshlines.camera import Camera
from meshlines.lines import LineSet
from meshlines.mesh import Mesh
from meshlines.registry import Entry as _Entry

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = ["Buffers", "ImageLines", "render_buffers", "image_space_lines", "rasterize_lines", "ImageSpace"]

DETECTORS = ("canny", "ridge")
SOURCES = ("depth", "normal", "shading", "all")
RIDGE_FILTERS = ("sato", "meijering")
_RIDGE_SOURCES = ("depth", "shading")

# default hysteresis thresholds (low, high) in the units of the normalised buffers, see image_space_lines;
# [DERIVED] calibrated on spheres, cubes and grooves at 64-512 pixels (the tests), not taken from a paper
DEFAULT_THRESHOLDS = {
    "canny": {"depth": (2.0, 4.0), "normal": (0.05, 0.1), "shading": (0.03, 0.06)},
    "sato": {"depth": (0.2, 0.4), "shading": (0.01, 0.02)},
    "meijering": {"depth": (0.3, 0.6), "shading": (0.3, 0.6)},  # relative to the image's largest response
}
_SOBEL = 8.0  # scipy's unnormalised Sobel filter (used by skimage's Canny) returns 8 × the pixel gradient
_JUMP = 4.0  # depth steps above _JUMP pixel footprints between neighbours are discontinuities (slope > 76°)
_MERGE = 2.0  # source="all": pixels of a later source this close to an earlier source's lines are dropped
_REACH = 2  # edge pixels with no surface pixel within this many pixels get no surface point
_LOOP = 32  # LineSet: loops of at most this many points along a chain are erased
_JOIN = 32.0  # LineSet: neighbouring line pixels are joined when their points are at most this many footprints apart
_MAX_FACES = 2**24 - 2  # face ids are encoded in 24 bits of colour, 0 is the background


# ------------------------------------------------------------------------------------------------------------
# optional dependencies


def _pyvista():
    from meshlines._optional import import_pyvista

    return import_pyvista("the image-space baseline")


def _skimage():
    from meshlines._optional import import_skimage

    return import_skimage("the image-space baseline")


# ------------------------------------------------------------------------------------------------------------
# results


class Buffers(NamedTuple):
    """Per-pixel buffers of one rendering (:func:`render_buffers`); ``h × w`` is the camera's image size.

    Pixel ``(row, col)`` is centred at ``xy = (col + 0.5, row + 0.5)`` in :class:`~meshlines.camera.Camera`
    pixel coordinates. Background pixels hold NaN (``face`` −1).

    Attributes
    ----------
    depth : (h, w) ndarray of float
        Camera depth (distance along the viewing direction, as :meth:`Camera.project` returns) of the surface
        seen through the pixel centre: the exact ray–face intersection.
    normals : (h, w, 3) ndarray of float
        Unit world-space normals interpolated from the per-corner normals.
    shading : (h, w) ndarray of float
        Lambertian shading ``max(0, n·l)`` in ``[0, 1]``.
    mask : (h, w) ndarray of bool
        Pixels covered by the mesh.
    face : (h, w) ndarray of int64
        Face seen through each pixel centre (−1 for the background).
    bary : (h, w, 3) ndarray of float
        Barycentric coordinates of the surface point in that face (clipped to the triangle).
    points : (h, w, 3) ndarray of float
        World positions of the surface points, ``Camera.unproject(xy, depth)``.
    zbuffer : (h, w) ndarray of float
        VTK's z-buffer converted to camera depth (single precision); agrees with ``depth`` up to the z-buffer
        resolution.
    camera : Camera
    light : (3,) ndarray of float
        Unit direction towards the light that ``shading`` uses.
    info : dict
        ``inconsistent``: pixels whose face plane disagreed with the z-buffer (they keep the z-buffer depth);
        ``near``, ``far``: the clipping range used.
    """

    depth: np.ndarray
    normals: np.ndarray
    shading: np.ndarray
    mask: np.ndarray
    face: np.ndarray
    bary: np.ndarray
    points: np.ndarray
    zbuffer: np.ndarray
    camera: Camera
    light: np.ndarray
    info: dict


class ImageLines(NamedTuple):
    """Lines detected in image space (:func:`image_space_lines`); ``k`` is the number of edge pixels.

    Edge pixels are listed in row-major order. Each has a surface point, read from the buffers at a covered
    pixel: its own, unless it lies on the far side of a depth discontinuity (its nearest neighbour in depth
    is more than 4 pixel footprints nearer, and more than 4 times nearer than the step on the opposite side,
    so that a surface seen at a grazing angle does not count), then that neighbour's: the nearer side. A
    background edge pixel takes the closest covered pixel within 2 pixels; detected pixels with none are
    dropped (counted in ``info["dropped"]``).

    Near a silhouette the points are the visible surface at the pixel centres next to the contour, seen at a
    grazing angle: within about a pixel of the contour in the image, but up to ``sqrt(2 R p)`` from it on
    the surface (``p`` the pixel footprint, ``R`` the surface's radius of curvature across the contour), and
    their depth zigzags from pixel to pixel.

    Attributes
    ----------
    edges : (h, w) ndarray of bool
        The edge image (exactly the ``k`` pixels below).
    rows, cols : (k,) ndarray of int64
        Edge pixels.
    xy : (k, 2) ndarray of float
        Their centres in camera pixel coordinates (``x`` right, ``y`` down).
    surface_pixels : (k, 2) ndarray of int64
        ``(row, col)`` of the covered pixel whose surface point stands for each edge pixel.
    points : (k, 3) ndarray of float
        Back-projected surface points.
    faces : (k,) ndarray of int64
        Face of each surface point.
    bary : (k, 3) ndarray of float
        Barycentric coordinates of each surface point in its face.
    depth : (k,) ndarray of float
        Camera depth of each surface point.
    strength : (k,) ndarray of float
        Response of the detector that found the pixel divided by its high threshold (Canny: the smoothed
        gradient magnitude; ridges: the filter response).
    by_source : dict of str to (h, w) ndarray of bool
        The edge image of each source on its own, before they are united.
    camera : Camera
    params : dict
        The detector settings (JSON-ready).
    info : dict
        ``dropped``: detected pixels without a surface point.
    """

    edges: np.ndarray
    rows: np.ndarray
    cols: np.ndarray
    xy: np.ndarray
    surface_pixels: np.ndarray
    points: np.ndarray
    faces: np.ndarray
    bary: np.ndarray
    depth: np.ndarray
    strength: np.ndarray
    by_source: dict
    camera: Camera
    params: dict
    info: dict

    def __len__(self):
        return int(self.rows.size)

    def to_lineset(self, mesh: Mesh, *, label: str = "image_edge") -> LineSet:
        """The lines as segments on ``mesh``: a :class:`~meshlines.lines.LineSet`.

        The surface pixels standing for the edge pixels (:attr:`surface_pixels`) are thinned to one-pixel
        curves, and every pair of 8-adjacent ones (a diagonal pair only when the two have no common
        4-neighbour) whose surface points are at most 32 pixel footprints apart is joined on the surface:
        by one segment when the points share a closed face, else by the plane walk of the smoothing
        baselines across the faces in between. Pairs the walk cannot join (points on two different sheets of
        the surface) are left out.

        Parameters
        ----------
        mesh : Mesh
            The mesh the lines were detected on.
        label : str, optional
            Line-type label of all segments.

        Returns
        -------
        LineSet
            Strength: the largest :attr:`strength` of the edge pixels a surface pixel stands for, interpolated
            linearly along walked chords. ``meta`` holds the detector settings and the camera.
        """
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        if len(self) and self.faces.max() >= mesh.n_faces:
            raise ValueError(f"mesh: the lines were detected on a mesh with more than {mesh.n_faces} faces")
        meta = {"method": "image_space", "params": dict(self.params), "camera": self.camera.to_dict()}
        if not len(self):
            return LineSet.empty(mesh, (label,), meta=meta)
        h, w = self.edges.shape
        flat = self.surface_pixels[:, 0] * w + self.surface_pixels[:, 1]
        uniq, first, inv = np.unique(flat, return_index=True, return_inverse=True)
        strength = np.zeros(uniq.size)
        np.maximum.at(strength, inv.reshape(-1), self.strength)
        S = np.zeros((h, w), dtype=bool)
        S.flat[uniq] = True
        S = _skimage().morphology.thin(S)
        keep = S.flat[uniq]
        uniq, first, strength = uniq[keep], first[keep], strength[keep]
        rows, cols = np.divmod(uniq, w)
        pairs = _pixel_pairs(S, rows, cols)
        i, j = first[pairs[:, 0]], first[pairs[:, 1]]
        fp = np.minimum(_footprint(self.camera, self.depth[i]), _footprint(self.camera, self.depth[j]))
        near = np.linalg.norm(self.points[i] - self.points[j], axis=1) <= _JOIN * fp
        pairs = pairs[near]
        faces, bary, seg_strength = _join_pairs(mesh, self, first, strength, pairs)
        if not faces.size:
            return LineSet.empty(mesh, (label,), meta=meta)
        return LineSet.from_mesh(mesh, faces, bary, strength=seg_strength, type_names=(label,), meta=meta)


# ------------------------------------------------------------------------------------------------------------
# input checks


def _mesh_vf(mesh):
    if isinstance(mesh, Mesh):
        return mesh.V, mesh.F
    try:
        V, F = mesh
    except (TypeError, ValueError) as e:
        raise TypeError(f"mesh: expected a meshlines.Mesh or a (V, F) pair, got {type(mesh).__name__}") from e
    return check_mesh_arrays(V, F, name="mesh")


def _check_camera(camera):
    if not isinstance(camera, Camera):
        raise TypeError(f"camera: expected a meshlines.camera.Camera, got {type(camera).__name__}")
    return camera


def _check_light(light, camera):
    if light is None:
        return -camera.forward
    a = np.asarray(light, dtype=np.float64)
    if a.shape != (3,) or not np.all(np.isfinite(a)) or not np.linalg.norm(a) > 0:
        raise ValueError(f"light: expected a finite non-zero 3-vector (towards the light), got {light!r}")
    return a / np.linalg.norm(a)


def _check_feature_angle(feature_angle):
    if feature_angle is None:
        return None
    return check_in_range(feature_angle, 0.0, 180.0, name="feature_angle")


def _check_thresholds(thresholds, key, sources):
    defaults = DEFAULT_THRESHOLDS[key]
    out = {}
    for s in sources:
        t = thresholds.get(s, defaults[s]) if isinstance(thresholds, dict) else thresholds
        t = defaults[s] if t is None else t
        try:
            lo, hi = (float(x) for x in t)
        except (TypeError, ValueError) as e:
            raise TypeError(f"thresholds: expected a (low, high) pair or a dict of them, got {t!r}") from e
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo <= hi):
            raise ValueError(f"thresholds: need finite 0 <= low <= high, got ({lo!r}, {hi!r}) for {s!r}")
        out[s] = (lo, hi)
    if isinstance(thresholds, dict):
        unknown = set(thresholds) - set(SOURCES[:3])
        if unknown:
            raise ValueError(
                f"thresholds: unknown sources {sorted(unknown)}; choose from {list(SOURCES[:3])}"
            )
    return out


# ------------------------------------------------------------------------------------------------------------
# rendering


def _corner_normals(V, F, feature_angle, faces):
    """(len(faces), 3, 3) unit normals at the corners of ``faces``.

    A corner's normal is the angle-weighted mean of the face normals around its vertex over the faces that
    are reachable from its face without crossing an edge sharper than ``feature_angle`` (or a boundary or
    non-manifold edge); over all faces around the vertex when ``feature_angle`` is None. Only the faces
    touching a vertex of ``faces`` are visited.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    touch = np.zeros(V.shape[0], dtype=bool)
    touch[F[faces].ravel()] = True
    support = np.flatnonzero(touch[F].any(axis=1))  # sorted, contains every face of `faces`
    F = F[support]
    m = F.shape[0]
    P = V[F]  # (m, 3, 3)
    N = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    nn = np.linalg.norm(N, axis=1, keepdims=True)
    N = np.divide(N, nn, out=np.zeros_like(N), where=nn > 0)
    e1 = P[:, [1, 2, 0]] - P
    e2 = P[:, [2, 0, 1]] - P
    cosang = np.einsum("fkj,fkj->fk", e1, e2) / np.maximum(
        np.linalg.norm(e1, axis=2) * np.linalg.norm(e2, axis=2), 1e-300
    )
    W = (np.arccos(np.clip(cosang, -1.0, 1.0))[:, :, None] * N[:, None, :]).reshape(-1, 3)
    if feature_angle is None:
        group = F.ravel()
    else:
        a, b = F.ravel(), F[:, [1, 2, 0]].ravel()  # half-edge k of face f: corner 3f+k -> corner 3f+(k+1)%3
        key = np.minimum(a, b) * np.int64(V.shape[0]) + np.maximum(a, b)
        order = np.argsort(key, kind="stable")
        ks = key[order]
        start = np.r_[True, ks[1:] != ks[:-1]]
        count = np.bincount(np.cumsum(start) - 1)
        first = np.flatnonzero(start)[count == 2]  # edges with exactly two faces
        h0, h1 = order[first], order[first + 1]
        f0, f1 = h0 // 3, h1 // 3
        smooth = np.einsum("ij,ij->i", N[f0], N[f1]) >= math.cos(math.radians(feature_angle)) - 1e-12
        h0, f0, f1 = h0[smooth], f0[smooth], f1[smooth]
        # join the corners of the two faces at both end points of each smooth edge
        src, dst = [], []
        for v in (a[h0], b[h0]):
            src.append(3 * f0 + np.argmax(F[f0] == v[:, None], axis=1))
            dst.append(3 * f1 + np.argmax(F[f1] == v[:, None], axis=1))
        src, dst = np.concatenate(src), np.concatenate(dst)
        A = coo_matrix((np.ones(src.size), (src, dst)), shape=(3 * m, 3 * m))
        _, group = connected_components(A, directed=False)
    S = np.stack([np.bincount(group, weights=W[:, j]) for j in range(3)], axis=1)
    C = S[group]
    cn = np.linalg.norm(C, axis=1, keepdims=True)
    C = np.divide(C, cn, out=np.repeat(N, 3, axis=0), where=cn > 0).reshape(m, 3, 3)
    return C[np.searchsorted(support, faces)]


def _pixel_rays(camera, rows, cols):
    """Origins and directions of the rays through pixel centres, scaled so that depth is the ray parameter."""
    xy = np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float64)
    O = camera.unproject(xy, np.zeros(len(xy)))
    D = camera.unproject(xy, np.ones(len(xy))) - O
    return O, D


def _footprint(camera, depth):
    """World size of one pixel at ``depth``."""
    if camera.parallel:
        return np.full(np.shape(depth), 1.0 / camera.focal_length)
    return np.abs(depth) / camera.focal_length


def _render_ids(pv, V, F, camera, near, far):
    faces = np.empty((F.shape[0], 4), dtype=np.int64)
    faces[:, 0] = 3
    faces[:, 1:] = F
    poly = pv.PolyData(V, faces.ravel())
    ids = np.arange(1, F.shape[0] + 1, dtype=np.int64)
    poly.cell_data["face_id"] = np.stack([ids & 255, (ids >> 8) & 255, (ids >> 16) & 255], axis=1).astype(
        np.uint8
    )
    theme = pv.themes.Theme()
    theme.multi_samples = 0
    theme.anti_aliasing = None
    theme.lighting = False
    p = pv.Plotter(off_screen=True, window_size=[camera.width, camera.height], theme=theme, lighting=None)
    try:
        p.disable_anti_aliasing()
        p.background_color = (0.0, 0.0, 0.0)
        p.add_mesh(
            poly, scalars="face_id", rgb=True, lighting=False, show_scalar_bar=False, preference="cell"
        )
        camera.apply(p)
        p.camera.clipping_range = (near, far)
        p.render()
        img = np.asarray(p.screenshot(return_img=True))
        z = np.asarray(
            p.get_image_depth(fill_value=np.nan, reset_camera_clipping_range=False), dtype=np.float64
        )
    finally:
        p.close()
    img = img[..., :3].astype(np.int64)
    fid = (img[..., 0] | (img[..., 1] << 8) | (img[..., 2] << 16)) - 1
    return fid, -z  # pyvista's depth is negative (right-handed eye coordinates), in world units


def render_buffers(
    mesh: Mesh | tuple[ArrayLike, ArrayLike],
    camera: Camera,
    *,
    light: ArrayLike | None = None,
    feature_angle: float | None = 30.0,
) -> Buffers:
    """Render the depth, normal and shading buffers of ``mesh`` seen by ``camera`` (off-screen, pyvista).

    Parameters
    ----------
    mesh : Mesh or (V, F) pair
        Triangle mesh with ``n`` vertices and ``m`` faces (``m < 2^24 − 1``); consistently oriented faces
        give outward normals.
    camera : Camera
        The view; its ``width × height`` is the image size.
    light : (3,) array_like of float, optional
        Direction *towards* a directional light. Default: a headlight, ``−camera.forward``.
    feature_angle : float or None, optional
        Corner normals are averaged over the faces around a vertex that meet at dihedral angles below
        ``feature_angle`` degrees (default 30, VTK's), so creases stay sharp; None averages all faces
        around the vertex (smooth normals everywhere).

    Returns
    -------
    Buffers

    Notes
    -----
    One render pass with lighting and anti-aliasing off gives the face seen through every pixel centre
    (face ``f`` drawn in the flat colour ``f + 1``, 24 bits) and VTK's z-buffer (``get_image_depth``, which is
    negative and in world units; its negation is the camera depth). The clipping range is set from the
    vertices' depths (``[0.98 d_min, 1.02 d_max]``, near at least ``10⁻⁴ d_max``), so geometry closer to the
    eye than that is clipped. The ray through each pixel centre is then intersected with its face's plane in
    float64; this depth replaces the z-buffer depth unless the two differ by more than 1 % of the clipping
    range plus 4 pixel footprints (counted in ``info["inconsistent"]``, usually 0), and barycentric
    coordinates of the hit interpolate the corner normals (Phong normals), normalised. Shading is
    ``max(0, n·l)`` with these normals (no ambient or specular term).

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines.camera import Camera
    >>> V = [[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
    >>> cam = Camera((0, 0, 3), (0, 0, 0), (0, 1, 0), 30.0, width=32, height=32)
    >>> buf = render_buffers((V, [[0, 1, 2], [0, 2, 3]]), cam)
    >>> bool(buf.mask.all()), bool(np.allclose(buf.depth, 3.0)), bool(np.allclose(buf.normals, [0, 0, 1]))
    (True, True, True)
    >>> float(np.nanmax(np.abs(buf.zbuffer - buf.depth))) < 1e-4
    True
    """
    V, F = _mesh_vf(mesh)
    camera = _check_camera(camera)
    l = _check_light(light, camera)
    feature_angle = _check_feature_angle(feature_angle)
    if F.shape[0] > _MAX_FACES:
        raise ValueError(f"mesh: at most {_MAX_FACES} faces fit the 24-bit face-id buffer, got {F.shape[0]}")
    pv = _pyvista()
    used = np.zeros(V.shape[0], dtype=bool)
    used[F.ravel()] = True
    _, d = camera.project(V[used])
    h, w = camera.height, camera.width
    empty = Buffers(
        depth=np.full((h, w), np.nan),
        normals=np.full((h, w, 3), np.nan),
        shading=np.full((h, w), np.nan),
        mask=np.zeros((h, w), dtype=bool),
        face=np.full((h, w), -1, dtype=np.int64),
        bary=np.full((h, w, 3), np.nan),
        points=np.full((h, w, 3), np.nan),
        zbuffer=np.full((h, w), np.nan),
        camera=camera,
        light=l,
        info={"inconsistent": 0, "near": None, "far": None},
    )
    dmax = float(d.max())
    if not dmax > 0:
        return empty  # everything behind the camera
    far = 1.02 * dmax
    near = max(0.98 * float(d.min()), 1e-4 * dmax)
    fid, zdepth = _render_ids(pv, V, F, camera, near, far)
    fid[(fid >= F.shape[0]) | ~np.isfinite(zdepth)] = -1
    mask = fid >= 0
    rows, cols = np.nonzero(mask)
    f = fid[rows, cols]
    O, D = _pixel_rays(camera, rows, cols)
    A, B, C = (V[F[f, k]] for k in range(3))
    N = np.cross(B - A, C - A)
    den = np.einsum("ij,ij->i", D, N)
    zb = zdepth[rows, cols]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.einsum("ij,ij->i", A - O, N) / den
    tol = 0.01 * (far - near) + _JUMP * _footprint(camera, zb)
    bad = ~np.isfinite(t) | (np.abs(t - zb) > tol)
    t = np.where(bad, zb, t)
    X = O + t[:, None] * D
    bary = _barycentric(X, A, B, C)
    Cn = _corner_normals(V, F, feature_angle, f)  # (k, 3, 3)
    n = np.einsum("kc,kcj->kj", bary, Cn)
    nn = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.divide(n, nn, out=Cn[:, 0].copy(), where=nn > 0)
    out = empty._replace(info={"inconsistent": int(bad.sum()), "near": near, "far": far})
    out.depth[rows, cols] = t
    out.normals[rows, cols] = n
    out.shading[rows, cols] = np.clip(n @ l, 0.0, 1.0)
    out.mask[rows, cols] = True
    out.face[rows, cols] = f
    out.bary[rows, cols] = bary
    out.points[rows, cols] = X
    out.zbuffer[rows, cols] = zb
    return out


def _barycentric(X, A, B, C):
    """(k, 3) barycentric coordinates of the points ``X`` in the triangles ``A, B, C``, clipped to the
    triangle (negative coordinates set to 0, renormalised)."""
    v0, v1, v2 = B - A, C - A, X - A
    d00 = np.einsum("ij,ij->i", v0, v0)
    d01 = np.einsum("ij,ij->i", v0, v1)
    d11 = np.einsum("ij,ij->i", v1, v1)
    d20 = np.einsum("ij,ij->i", v2, v0)
    d21 = np.einsum("ij,ij->i", v2, v1)
    den = d00 * d11 - d01 * d01
    with np.errstate(divide="ignore", invalid="ignore"):
        v = (d11 * d20 - d01 * d21) / den
        w = (d00 * d21 - d01 * d20) / den
    b = np.stack([1.0 - v - w, v, w], axis=1)
    b[~np.all(np.isfinite(b), axis=1)] = 1.0 / 3.0
    b = np.clip(b, 0.0, None)
    s = b.sum(axis=1, keepdims=True)
    b = np.divide(b, s, out=np.full_like(b, 1.0 / 3.0), where=s > 0)
    return b


# ------------------------------------------------------------------------------------------------------------
# detection


def _fill_nearest(img, mask):
    """``img`` with the background replaced by the nearest covered pixel's value."""
    if mask.all():
        return img.copy()
    idx = distance_transform_edt(~mask, return_distances=False, return_indices=True)
    return img[idx[0], idx[1]]


def _depth_image(buffers):
    """Depth in pixel units: ``fl · ln(depth)`` (perspective) or ``fl · depth`` (parallel), whose gradient per
    pixel is the tangent of the surface's slope; the background is filled far behind."""
    cam, mask = buffers.camera, buffers.mask
    z = np.where(mask, buffers.depth, 1.0)
    D = cam.focal_length * (z if cam.parallel else np.log(np.maximum(z, 1e-300)))
    lo, hi = float(D[mask].min()), float(D[mask].max())
    return np.where(mask, D, hi + max(hi - lo, 10.0))


def _camera_normals(buffers):
    """(3, h, w) normals in the camera frame (right, up, towards the viewer); 0 on the background."""
    r, u, f = buffers.camera.basis()
    R = np.stack([r, u, -f])
    n = np.where(buffers.mask[..., None], buffers.normals, 0.0) @ R.T
    return np.moveaxis(n, -1, 0)


def _gradient_magnitude(img, sigma):
    from scipy import ndimage as ndi

    s = ndi.gaussian_filter(img, sigma, mode="nearest", truncate=4.0)
    return np.hypot(ndi.sobel(s, axis=0, mode="nearest"), ndi.sobel(s, axis=1, mode="nearest")) / _SOBEL


def _canny(ski, img, sigma, lo, hi, mask=None):
    edges = ski.feature.canny(
        img, sigma=sigma, low_threshold=_SOBEL * lo, high_threshold=_SOBEL * hi, mask=mask, mode="nearest"
    )
    return edges, _gradient_magnitude(img, sigma) / max(hi, 1e-300)


def _detect(ski, buffers, detector, source, sigma, lo, hi, ridge_filter, black_ridges):
    mask = buffers.mask
    if detector == "canny":
        if source == "depth":
            return _canny(ski, _depth_image(buffers), sigma, lo, hi)
        if source == "normal":
            edges = np.zeros(mask.shape, dtype=bool)
            strength = np.zeros(mask.shape)
            for ch in _camera_normals(buffers):
                e, s = _canny(ski, ch, sigma, lo, hi)
                edges |= e
                strength = np.maximum(strength, s)
            return ski.morphology.thin(edges), strength  # the channels' edges can sit side by side
        shading = _fill_nearest(np.where(mask, buffers.shading, 0.0), mask)
        edges, strength = _canny(ski, shading, sigma, lo, hi, mask=mask)
        return edges, np.where(mask, strength, 0.0)
    img = (
        _depth_image(buffers)
        if source == "depth"
        else _fill_nearest(np.where(mask, buffers.shading, 0.0), mask)
    )
    filt = ski.filters.sato if ridge_filter == "sato" else ski.filters.meijering
    resp = filt(img, sigmas=[sigma], black_ridges=black_ridges, mode="nearest")
    resp = np.where(mask & np.isfinite(resp), resp, 0.0)  # meijering divides by its maximum
    edges = ski.filters.apply_hysteresis_threshold(resp, lo, hi) if hi > 0 else resp > 0
    edges = ski.morphology.thin(edges)
    return edges, resp / max(hi, 1e-300)


def _window(Z, rows, cols, radius):
    """Depths (k, (2r+1)²) around each pixel (inf outside the image) and the offsets of the window."""
    h, w = Z.shape
    off = np.arange(-radius, radius + 1)
    dr, dc = (a.ravel() for a in np.meshgrid(off, off, indexing="ij"))
    rr = rows[:, None] + dr[None, :]
    cc = cols[:, None] + dc[None, :]
    inside = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
    zz = np.where(inside, Z[np.clip(rr, 0, h - 1), np.clip(cc, 0, w - 1)], np.inf)
    return zz, dr, dc


def _near_side(buffers, rows, cols):
    """Flat image index of the surface pixel that stands for each edge pixel, or −1 (see ImageLines).

    A covered pixel stands for itself unless it lies on the far side of a depth discontinuity: its nearest
    neighbour ``q`` (3 × 3) is more than ``_JUMP`` footprints nearer, and more than ``_JUMP`` times nearer
    than the step to the pixel on the opposite side (a smooth surface seen at a grazing angle has steps of
    similar size on both sides); then ``q`` stands for it. A background pixel takes the closest covered pixel
    within ``_REACH`` pixels (image distance, then depth).
    """
    h, w = buffers.mask.shape
    Z = np.where(buffers.mask, buffers.depth, np.inf)
    cam = buffers.camera
    k = rows.size
    out = np.full(k, -1, dtype=np.int64)
    covered = buffers.mask[rows, cols]
    # covered pixels: self, or the nearer side of a discontinuity
    i = np.flatnonzero(covered)
    zz, dr, dc = _window(Z, rows[i], cols[i], 1)
    q = np.argmin(zz, axis=1)
    zq = zz[np.arange(i.size), q]
    zp = Z[rows[i], cols[i]]
    jump = zp - zq
    r2, c2 = rows[i] - dr[q], cols[i] - dc[q]  # the pixel opposite q
    inside = (r2 >= 0) & (r2 < h) & (c2 >= 0) & (c2 < w)
    zo = np.where(inside, Z[np.clip(r2, 0, h - 1), np.clip(c2, 0, w - 1)], np.inf)
    other = np.where(np.isfinite(zo), np.abs(zo - zp), np.inf)
    far = (jump > _JUMP * _footprint(cam, zq)) & (jump > _JUMP * other)
    out[i] = np.where(far, (rows[i] + dr[q]) * w + cols[i] + dc[q], rows[i] * w + cols[i])
    # background pixels: the closest covered pixel
    j = np.flatnonzero(~covered)
    for radius in range(1, _REACH + 1):
        if not j.size:
            break
        zz, dr, dc = _window(Z, rows[j], cols[j], radius)
        d2 = np.where(np.isfinite(zz), (dr * dr + dc * dc)[None, :], np.inf)
        order = np.lexsort((zz, d2), axis=1)[:, 0]  # closest covered pixel, then the nearest in depth
        found = np.isfinite(zz[np.arange(j.size), order])
        pick = j[found]
        o = order[found]
        out[pick] = (rows[pick] + dr[o]) * w + cols[pick] + dc[o]
        j = j[~found]
    return out


def image_space_lines(
    mesh: Mesh | tuple[ArrayLike, ArrayLike],
    camera: Camera,
    *,
    buffers: Buffers | None = None,
    detector: str = "canny",
    source: str = "all",
    sigma: float = 1.0,
    thresholds: tuple[float, float] | dict[str, tuple[float, float]] | None = None,
    ridge_filter: str = "sato",
    black_ridges: bool = True,
    light: ArrayLike | None = None,
    feature_angle: float | None = 30.0,
) -> ImageLines:
    """Feature lines detected in the rendered buffers of ``mesh``, with their points on the surface.

    Parameters
    ----------
    mesh : Mesh or (V, F) pair
    camera : Camera
    buffers : Buffers, optional
        Buffers from :func:`render_buffers` for this mesh and camera (rendered here when None; ``light`` and
        ``feature_angle`` are then passed on, and otherwise ignored).
    detector : {'canny', 'ridge'}, optional
        ``"canny"`` (default): ``skimage.feature.canny`` with hysteresis; ``"ridge"``: the ridge filter
        ``ridge_filter`` at scale ``sigma``, hysteresis thresholding of its response
        (``skimage.filters.apply_hysteresis_threshold``) and thinning to one-pixel lines.
    source : {'depth', 'normal', 'shading', 'all'}, optional
        Buffer(s) to detect on; ``"all"`` (default) unites the results (all three for Canny; depth and
        shading for ridges, which do not apply to normals).
    sigma : float, optional
        Gaussian scale in pixels (> 0). Default 1.
    thresholds : (low, high) or dict, optional
        Hysteresis thresholds, one pair for every source or a dict ``{source: (low, high)}``; missing
        entries take :data:`DEFAULT_THRESHOLDS`. Units: see Notes.
    ridge_filter : {'sato', 'meijering'}, optional
        ``skimage.filters.sato`` (default) or ``meijering``.
    black_ridges : bool, optional
        Ridge detector: find dark lines (minima of shading, default; for depth, lines nearer to the camera
        than their sides, e.g. convex creases) or, with False, bright ones.
    light, feature_angle : optional
        Passed to :func:`render_buffers` when ``buffers`` is None.

    Returns
    -------
    ImageLines

    Notes
    -----
    The buffers are normalised so that the thresholds do not depend on the scene's scale or the image size
    (gradients are per pixel; skimage's Sobel factor 8 is divided out):

    - *depth*: ``D = fl · ln(depth)`` for a perspective camera, ``fl · depth`` for a parallel one (``fl`` the
      focal length in pixels), so ``|∇D|`` is the tangent of the surface's slope against the image plane and
      a step in ``D`` is a relative depth step in pixel footprints. The background is filled far behind the
      farthest surface, so silhouettes are steps. Canny defaults ``(2, 4)``.
    - *normal*: the three components of the normal in the camera frame (right, up, towards the viewer),
      background 0 (so silhouettes are steps); Canny runs on each and the results are united. A crease of
      dihedral angle φ is a step of ``2 sin(φ/2)`` in the normal. Defaults ``(0.05, 0.1)`` per pixel.
    - *shading*: ``max(0, n·l)`` in ``[0, 1]``; Canny is restricted to the covered pixels (skimage's masked
      smoothing), so the step to the background does not count (the steep fall-off of a headlight's shading
      next to a silhouette still does). Defaults ``(0.03, 0.06)`` per pixel.
    - *ridges* run on the shading (background filled by the nearest covered pixel) or on ``D``, and keep
      covered pixels only. Sato's response is scale-normalised (``σ²`` times a Hessian eigenvalue): a dark
      Gaussian line of contrast ``c`` and width ``s`` gives ``0.385 c`` at ``σ = √2 s``, less at other
      scales; defaults ``(0.01, 0.02)`` on the shading, ``(0.2, 0.4)`` on ``D`` (a crease of slope change
      ``Δ`` gives about ``0.4 σ Δ``). Meijering's response is divided by its largest value in the image, so
      its defaults ``(0.3, 0.6)`` are relative and it finds lines in any image with a ridge.

    With several sources, each later one (order depth, normal, shading) adds only its pixels more than
    2 pixels away from the lines found so far, and the union is thinned: a silhouette found in the depth
    and the normals is one line. The thresholds are [DERIVED] defaults, tuned on analytic scenes (spheres,
    cubes, a groove, the tests). Edge pixels are mapped to the surface by the rule of :class:`ImageLines`.

    References
    ----------
    .. [1] T. Saito, T. Takahashi, "Comprehensible rendering of 3-D shapes", SIGGRAPH 1990,
       doi:10.1145/97880.97901.
    .. [2] J. Canny, "A computational approach to edge detection", IEEE TPAMI 8(6), 1986,
       doi:10.1109/TPAMI.1986.4767851.
    .. [3] Y. Sato et al., "Three-dimensional multi-scale line filter for segmentation and visualization of
       curvilinear structures in medical images", Medical Image Analysis 2(2), 1998,
       doi:10.1016/S1361-8415(98)80009-1.

    Examples
    --------
    >>> import numpy as np
    >>> from meshlines.camera import Camera
    >>> V = [[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0], [0, 0, 1]]  # a square pyramid
    >>> F = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    >>> cam = Camera((0, 0, 5), (0, 0, 0.5), (0, 1, 0), parallel=True, parallel_scale=1.2, width=48, height=48)
    >>> res = image_space_lines((V, F), cam, source="normal")
    >>> on_diagonal = np.abs(np.abs(res.points[:, 0]) - np.abs(res.points[:, 1])) < 0.1  # the four creases
    >>> on_rim = np.abs(res.points[:, :2]).max(axis=1) > 0.9  # and the silhouette, the square's rim
    >>> bool(np.all(on_diagonal | on_rim) and on_diagonal.sum() > 40)
    True
    """
    V, F = _mesh_vf(mesh)
    camera = _check_camera(camera)
    check_choice(detector, DETECTORS, name="detector")
    check_choice(source, SOURCES, name="source")
    check_choice(ridge_filter, RIDGE_FILTERS, name="ridge_filter")
    sigma = check_in_range(sigma, 0.0, None, name="sigma", lo_open=True)
    if detector == "ridge" and source == "normal":
        raise ValueError(
            f"source: the ridge detector works on {list(_RIDGE_SOURCES)} (or 'all'), got 'normal'"
        )
    if not isinstance(black_ridges, (bool, np.bool_)):
        raise TypeError(f"black_ridges: expected a bool, got {type(black_ridges).__name__}")
    if source == "all":
        sources = _RIDGE_SOURCES if detector == "ridge" else SOURCES[:3]
    else:
        sources = (source,)
    thr = _check_thresholds(thresholds, detector if detector == "canny" else ridge_filter, sources)
    if buffers is None:
        buffers = render_buffers((V, F), camera, light=light, feature_angle=feature_angle)
    elif not isinstance(buffers, Buffers):
        raise TypeError(f"buffers: expected Buffers from render_buffers, got {type(buffers).__name__}")
    elif buffers.camera != camera:
        raise ValueError("buffers: rendered for a different camera")
    elif buffers.mask.any() and int(buffers.face.max()) >= F.shape[0]:
        raise ValueError(f"buffers: rendered from a mesh with more than {F.shape[0]} faces")
    params = {
        "detector": detector,
        "source": source,
        "sigma": sigma,
        "thresholds": {s: list(t) for s, t in thr.items()},
        "ridge_filter": ridge_filter,
        "black_ridges": bool(black_ridges),
    }
    h, w = buffers.mask.shape
    by_source = {}
    strength = np.zeros((h, w))
    edges = np.zeros((h, w), dtype=bool)
    if buffers.mask.any():
        ski = _skimage()
        for s in sources:
            lo, hi = thr[s]
            e, st = _detect(ski, buffers, detector, s, sigma, lo, hi, ridge_filter, bool(black_ridges))
            by_source[s] = e
            if edges.any():  # a later source adds only its lines away from those found before
                e = e & (distance_transform_edt(~edges) > _MERGE)
            edges |= e
            strength = np.where(e, st, strength)
        if len(sources) > 1:
            edges = ski.morphology.thin(edges)
    else:
        by_source = {s: edges.copy() for s in sources}
    rows, cols = np.nonzero(edges)
    pick = _near_side(buffers, rows, cols)
    ok = pick >= 0
    dropped = int((~ok).sum())
    edges[rows[~ok], cols[~ok]] = False
    rows, cols, pick = rows[ok], cols[ok], pick[ok]
    pr, pc = np.divmod(pick, w)
    return ImageLines(
        edges=edges,
        rows=rows.astype(np.int64),
        cols=cols.astype(np.int64),
        xy=np.stack([cols + 0.5, rows + 0.5], axis=1).astype(np.float64),
        surface_pixels=np.stack([pr, pc], axis=1).astype(np.int64),
        points=buffers.points[pr, pc],
        faces=buffers.face[pr, pc],
        bary=buffers.bary[pr, pc],
        depth=buffers.depth[pr, pc],
        strength=strength[rows, cols],
        by_source=by_source,
        camera=camera,
        params=params,
        info={"dropped": dropped},
    )


# ------------------------------------------------------------------------------------------------------------
# LineSet conversion


def _pixel_pairs(edges, rows, cols):
    """(p, 2) index pairs of 8-adjacent edge pixels (diagonals only without a common 4-neighbour)."""
    h, w = edges.shape
    index = np.full((h, w), -1, dtype=np.int64)
    index[rows, cols] = np.arange(rows.size)
    out = []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r2, c2 = rows + dr, cols + dc
        ok = (r2 < h) & (c2 >= 0) & (c2 < w)
        i = np.flatnonzero(ok)
        j = index[r2[ok], c2[ok]]
        has = j >= 0
        i, j = i[has], j[has]
        if dr and dc:  # diagonal: skip when a 4-neighbour path exists
            a = edges[rows[i] + dr, cols[i]]
            b = edges[rows[i], cols[i] + dc]
            keep = ~(a | b)
            i, j = i[keep], j[keep]
        out.append(np.stack([i, j], axis=1))
    return np.concatenate(out) if out else np.zeros((0, 2), dtype=np.int64)


def _bary_in_face(tri, sp):
    b = np.zeros(3)
    for v, wgt in zip(sp.verts, sp.weights):
        b[tri.index(v)] += wgt
    return b


def _pixel_paths(n, pairs):
    """Split the graph of ``n`` pixels and ``pairs`` into paths between junctions or ends, and cycles.

    Returns a list of ``(nodes, closed)``, nodes in walking order (a cycle does not repeat its first node).
    """
    adj = [[] for _ in range(n)]
    for e, (a, b) in enumerate(pairs.tolist()):
        adj[a].append((b, e))
        adj[b].append((a, e))
    used = np.zeros(len(pairs), dtype=bool)
    out = []

    def walk(start, nxt, e):
        nodes = [start]
        while True:
            used[e] = True
            nodes.append(nxt)
            if len(adj[nxt]) != 2 or nxt == start:
                return nodes
            nxt, e = next((v, f) for v, f in adj[nxt] if not used[f])

    for v in range(n):
        if len(adj[v]) != 2:
            for w, e in adj[v]:
                if not used[e]:
                    out.append((walk(v, w, e), False))
    for v in range(n):
        for w, e in adj[v]:
            if not used[e]:
                nodes = walk(v, w, e)
                out.append((nodes[:-1], True) if nodes[-1] == nodes[0] else (nodes, False))
    return out


def _node_key(sp):
    # the identity LineSet uses for chaining: vertex id, mesh edge, or the exact face point
    return (sp.kind, sp.verts) if sp.kind != "face" else (sp.kind, sp.face, sp.weights)


def _clean_chain(chain, closed):
    """Erase the small loops of a chain of ``(SurfacePoint, strength)``: where a point comes back to a
    vertex, mesh edge or face point it visited at most ``_LOOP`` points before (the pixel curve zigzagging
    across a mesh edge), the points in between are dropped. The adjacency invariant is kept, since two
    points on one vertex or mesh edge lie in the same faces."""
    out, where = [], {}
    for item in chain:
        k = _node_key(item[0])
        i = where.get(k)
        if i is not None and len(out) - i <= _LOOP:
            for x in out[i + 1 :]:
                where.pop(_node_key(x[0]), None)
            del out[i + 1 :]
            continue
        where[k] = len(out)
        out.append(item)
    if closed:
        changed = True
        while changed and len(out) > _LOOP:
            changed = False
            head = {_node_key(x[0]): s for s, x in enumerate(out[:_LOOP])}
            for t in range(1, _LOOP + 1):
                s = head.get(_node_key(out[-t][0]))
                if s is not None and s + t <= _LOOP:
                    out = out[s:-t]
                    changed = True
                    break
        if len(out) < 3 or _node_key(out[-1][0]) == _node_key(out[0][0]):
            closed = False
    return out, closed


def _join_pairs(mesh, lines, first, strength, pairs):
    """Segments along the pixel paths of ``pairs`` (indices into ``first``, the edge pixel that holds each
    surface pixel's point). Consecutive points are joined directly when they share a closed face, else by
    the plane walk; where the walk fails (two sheets of the surface) the path is cut."""
    from meshlines.surface_curve import point_faces

    from ._project import surface_point_from_barycentric
    from ._trace import _walk

    F, V = mesh.F, mesh.V
    sps = {}

    def spoint(a):
        sp = sps.get(a)
        if sp is None:
            k = int(first[a])
            sp = sps[a] = surface_point_from_barycentric(F, int(lines.faces[k]), lines.bary[k])
        return sp

    def join(a, b):
        """Points strictly between pixel points a and b, with strengths; None if they cannot be joined."""
        sp, sq = spoint(a), spoint(b)
        if sp == sq or point_faces(mesh, sp) & point_faces(mesh, sq):
            return []
        P, Q = lines.points[first[a]], lines.points[first[b]]
        mid = _walk(mesh, sp, P, sq, Q, None)
        if mid is None:
            return None
        d = Q - P
        dd = float(d @ d)
        out = []
        for x in mid:
            lam = float(np.clip((x.position(V) - P) @ d / dd, 0.0, 1.0)) if dd > 0 else 0.5
            out.append((x, (1.0 - lam) * strength[a] + lam * strength[b]))
        return out

    faces, bary, out_strength = [], [], []

    def emit(chain, closed):
        chain, closed = _clean_chain(chain, closed)
        steps = list(zip(chain[:-1], chain[1:]))
        if closed:
            steps.append((chain[-1], chain[0]))
        for (p, sp_), (q, sq_) in steps:
            f = min(point_faces(mesh, p) & point_faces(mesh, q))
            tri = [int(x) for x in F[f]]
            faces.append(f)
            bary.append([_bary_in_face(tri, p), _bary_in_face(tri, q)])
            out_strength.append([sp_, sq_])

    for nodes, closed in _pixel_paths(len(first), pairs):
        seq = nodes + nodes[:1] if closed else nodes
        chain = [(spoint(seq[0]), float(strength[seq[0]]))]
        cut = False
        for a, b in zip(seq[:-1], seq[1:]):
            mid = join(a, b)
            if mid is None:
                emit(chain, False)
                chain, cut = [(spoint(b), float(strength[b]))], True
                continue
            chain += mid + [(spoint(b), float(strength[b]))]
        if closed and not cut:
            chain.pop()  # back at the first point
        emit(chain, closed and not cut)
    return (
        np.asarray(faces, dtype=np.int64),
        np.asarray(bary, dtype=np.float64).reshape(-1, 2, 3),
        np.asarray(out_strength, dtype=np.float64).reshape(-1, 2),
    )


# ------------------------------------------------------------------------------------------------------------
# comparison in the image


def rasterize_lines(
    lines: LineSet | ArrayLike, camera: Camera, *, buffers: Buffers | None = None, spacing: float = 0.25
) -> NDArray[np.bool_]:
    """The pixels an object-space line set covers in the image of ``camera``, for 2D comparisons.

    Parameters
    ----------
    lines : LineSet or (k, 2, 3) array_like of float
        Segments (end-point positions).
    camera : Camera
    buffers : Buffers, optional
        Buffers of the same camera; when given, samples hidden behind the surface are dropped: a sample is
        kept when no pixel within one pixel of it shows a surface deeper than the sample minus 4 pixel
        footprints (a line on the silhouette stays visible).
    spacing : float, optional
        Sampling step along the projected segments, in pixels (> 0). Default 0.25.

    Returns
    -------
    (h, w) ndarray of bool

    Examples
    --------
    >>> from meshlines.camera import Camera
    >>> cam = Camera((0, 0, 5), (0, 0, 0), (0, 1, 0), parallel=True, parallel_scale=1.0, width=8, height=8)
    >>> img = rasterize_lines([[[-0.9, 0.1, 0], [0.9, 0.1, 0]]], cam)  # a horizontal line just above centre
    >>> img.sum(axis=1).tolist()
    [0, 0, 0, 8, 0, 0, 0, 0]
    """
    camera = _check_camera(camera)
    spacing = check_in_range(spacing, 0.0, None, name="spacing", lo_open=True)
    S = lines.positions if isinstance(lines, LineSet) else np.asarray(lines, dtype=np.float64)
    if S.ndim != 3 or S.shape[1:] != (2, 3):
        raise ValueError(f"lines: expected a LineSet or segments of shape (k, 2, 3), got {S.shape}")
    if not np.all(np.isfinite(S)):
        raise ValueError("lines: segment end points contain NaN or inf")
    if buffers is not None:
        if not isinstance(buffers, Buffers):
            raise TypeError(f"buffers: expected Buffers from render_buffers, got {type(buffers).__name__}")
        if buffers.camera != camera:
            raise ValueError("buffers: rendered for a different camera")
    h, w = camera.height, camera.width
    img = np.zeros((h, w), dtype=bool)
    if not len(S):
        return img
    xy, _ = camera.project(S.reshape(-1, 3))
    xy = xy.reshape(-1, 2, 2)
    plen = np.linalg.norm(xy[:, 1] - xy[:, 0], axis=1)
    plen = np.where(np.isfinite(plen), plen, 0.0)
    n = np.minimum(np.ceil(plen / spacing).astype(np.int64), 4 * (h + w)) + 1
    seg = np.repeat(np.arange(len(S)), n)
    t = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)) / np.maximum(np.repeat(n - 1, n), 1)
    X = S[seg, 0] + t[:, None] * (S[seg, 1] - S[seg, 0])
    pxy, depth = camera.project(X)
    ok = depth > 0 if not camera.parallel else np.ones(len(depth), dtype=bool)
    ok &= np.all(np.isfinite(pxy), axis=1)
    c = np.floor(np.where(ok, pxy[:, 0], -1)).astype(np.int64)
    r = np.floor(np.where(ok, pxy[:, 1], -1)).astype(np.int64)
    ok &= (c >= 0) & (c < w) & (r >= 0) & (r < h)
    r, c, depth = r[ok], c[ok], depth[ok]
    if buffers is not None:
        from scipy.ndimage import maximum_filter

        Z = maximum_filter(np.where(buffers.mask, buffers.depth, np.inf), size=3, mode="nearest")
        vis = depth <= Z[r, c] + _JUMP * _footprint(camera, depth)
        r, c = r[vis], c[vis]
    img[r, c] = True
    return img


# ------------------------------------------------------------------------------------------------------------
# registry entry


def _entry_camera(mesh, view, camera, width, height):
    if isinstance(camera, Camera):
        return camera
    if isinstance(camera, dict):
        return Camera.from_dict(camera)
    V = mesh.V[mesh.is_referenced]
    if camera is None:
        return Camera.fit(V, direction=view, parallel=True, width=width, height=height)
    pos = np.asarray(camera, dtype=np.float64)
    if pos.shape != (3,) or not np.all(np.isfinite(pos)):
        raise ValueError(f"camera: expected a Camera, its dict, or a finite eye position, got {camera!r}")
    lo, hi = V.min(axis=0), V.max(axis=0)
    c = (lo + hi) / 2
    r = 1.1 * max(float(np.linalg.norm(hi - lo)) / 2, 1e-12)
    dist = float(np.linalg.norm(pos - c))
    if not dist > r:
        raise ValueError(f"camera: the eye {pos.tolist()} is inside the mesh's bounding sphere")
    half = math.asin(r / dist)
    if width < height:  # the smaller (horizontal) side must hold the sphere
        half = math.atan(math.tan(half) * height / width)
    return Camera(tuple(pos), tuple(c), None, math.degrees(2 * half), False, 1.0, width, height)


class ImageSpace(_Entry):
    """Registry entry ``image_space`` (:func:`image_space_lines`, converted by :meth:`ImageLines.to_lineset`).

    Camera keywords as for the object-space contours: ``view`` (a parallel camera fitted to the mesh, looking
    along ``−view``) or ``camera`` (an eye position, looking at the bounding-box centre with a field of view
    that holds the bounding sphere; or a :class:`~meshlines.camera.Camera` or its dict, which bring their own
    image size), and the image size ``width × height`` (default 256 × 256). The other keywords are those of
    :func:`image_space_lines`; the result is :meth:`ImageLines.to_lineset`'s line set (label
    ``"image_edge"``).
    """

    name = "image_space"
    role = "lines"
    description = "Image-space lines: Canny / ridge filters on rendered depth, normal and shading buffers"
    parameters = {"detector": ["canny", "ridge"], "source": ["depth", "shading", "all"]}
    defaults = {
        "view": (0.0, 0.0, 1.0),
        "camera": None,
        "width": 256,
        "height": 256,
        "detector": "canny",
        "source": "all",
        "sigma": 1.0,
        "thresholds": None,
        "ridge_filter": "sato",
        "black_ridges": True,
        "light": None,
        "feature_angle": 30.0,
    }
    requirements = ("pyvista", "vtk", "skimage")
    #: studies pass the trial's whole :class:`~meshlines.camera.Camera` as ``camera`` (not just its position)
    camera_objects = True

    def run(self, mesh: Mesh, **params: Any) -> LineSet:  # type: ignore[override]  # no curve: a line method
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
        p = self.check_params(params)
        cam = _entry_camera(mesh, p.pop("view"), p.pop("camera"), p.pop("width"), p.pop("height"))
        return image_space_lines(mesh, cam, **p).to_lineset(mesh)
