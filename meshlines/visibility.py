"""Hidden-line removal: the parts of feature lines a camera sees (``docs/feature-lines.md`` §2, "Visibility").

Lines lie *on* the surface that hides them, so visibility is a comparison of depths that are equal up to
rounding and tessellation. The pipeline is:

1. **Depth map.** The depth of the first surface hit along the ray through every *sample* -- the centre of
   a sub-pixel when the image is supersampled ``s`` times -- for every face, front or back facing
   (:class:`DepthMap`). Two interchangeable builders: ``"raycast"`` (CPU, numpy, exact: each face is
   rasterised over the sample centres inside its screen bounding box and the nearest hit is kept, which is
   ray casting through the sample centres; depth is interpolated as ``1/z`` for perspective cameras) and
   ``"depth_buffer"`` (the OpenGL depth buffer of a pyvista off-screen rendering of the same camera at
   ``s``-times the size).
2. **Samples along the lines.** Every segment is cut into sub-intervals of at most ``step`` samples on
   screen; the midpoint of each sub-interval decides whether it is visible.
3. **Depth test.** A point ``P`` is first moved ``offset`` sample footprints along the (interpolated)
   outward vertex normal, its component along the viewing ray turned toward the viewer -- this moves
   contour points, which sit on grazing faces, sideways off the fold of the surface, and lifts other points
   off their surface -- and projected. It is visible iff one of the four samples around it has
   ``depth + tolerance · slope ≥ z(P)``. ``slope`` is the depth change per sample of the surface seen there:
   per axis the smaller one-sided finite difference of the depth map (an occluder's edge does not inflate
   it), then the largest value within one sample (a crease does not deflate it). The four samples surround
   the point and a convex or planar visible surface cannot lie in front of all four, so points on the
   visible surface pass; the slope term covers valleys (concave creases), where the visible surface is
   closer than the crease at all four samples. A point is hidden by an occluder only when no sample within
   one sample spacing shows the surface it lies on, so hidden parts may reach about one sample past an
   occluder's edge, whatever the depth gap between line and occluder.
4. **Back-face culling** (closed components): where the smooth view-facing field ``s = ⟨n, v⟩`` of
   :func:`~meshlines.methods.contours` is negative the point is hidden. Screen-space tests cannot place the
   visibility change of a line that runs over the contour generator more precisely than one sample *on
   screen*, which is a long piece of the foreshortened line there; the field places it exactly. Segments
   on the contour generator (smooth contours, mesh silhouette edges) are left to the depth test.

Points outside the image or not in front of the eye are not visible. The split points between visible and
hidden parts are interior points of the segment (barycentric face points), found to within half a
sub-interval; whole visible segments are kept unchanged, so chaining into polylines still works.

Examples
--------
>>> import numpy as np
>>> from meshlines.camera import Camera
>>> from meshlines.lines import zero_crossings
>>> from meshlines.testing import icosphere
>>> m = icosphere(3)
>>> band = zero_crossings(m, m.V[:, 1] - 0.3)  # the circle y = 0.3 around the sphere
>>> cam = Camera((0, 0, 5), (0, 0, 0), (0, 1, 0), parallel=True, parallel_scale=1.2, width=120, height=120)
>>> vis = split_visibility(m, band, cam)
>>> bool(np.all(vis.visible.positions[..., 2] > -0.03)), bool(np.all(vis.hidden.positions[..., 2] < 0.03))
(True, True)
>>> round(vis.visible.total_length / band.total_length, 1)  # the front half of the circle
0.5
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, NamedTuple, cast

import numpy as np
from scipy.ndimage import maximum_filter

from ._validation import check_choice, check_in_range, check_int
from .camera import Camera
from .diffgeo import DiffGeo
from .lines import LineSet, LineSetError
from .mesh import Mesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["DepthMap", "Visibility", "split_visibility", "visible_segments", "METHODS"]

#: Depth-map builders: CPU rasterisation (ray casting through the sample centres) and the pyvista/OpenGL
#: depth buffer.
METHODS = ("raycast", "depth_buffer")

_CULL = ("closed", "all", "none")
_S_EPS = 1e-9  # rounding slack of the facing field s
_CHUNK = 1 << 19  # candidate (face, sample) pairs processed at once by the rasteriser (about 50 MB)
_TILE = 1024  # samples per side of a tile of the tiled hidden-line pass
_HALO = 3  # samples around a tile whose depth the slopes of the tile's samples depend on
_MAX_SUB = 4096  # sub-intervals per segment at most
_STRADDLE = 256  # sub-intervals of a segment that crosses the plane of the eye


def _pyvista():
    from ._optional import import_pyvista

    return import_pyvista("method='depth_buffer'", alternative=", or use method='raycast'")


# ------------------------------------------------------------------------------------------------------------
# depth maps


def _check_camera(camera):
    if not isinstance(camera, Camera):
        raise TypeError(f"camera: expected meshlines.camera.Camera, got {type(camera).__name__}")
    return camera


def _check_mesh(mesh):
    if not isinstance(mesh, Mesh):
        raise TypeError(f"mesh: expected meshlines.Mesh, got {type(mesh).__name__}")
    return mesh


def _sample_coords(camera, supersample, P):
    """Sample-grid coordinates (sample centres at integers) and depths of world points ``P``."""
    xy, z = camera.project(P)
    return xy[:, 0] * supersample - 0.5, xy[:, 1] * supersample - 0.5, z


def _near(camera, V):
    """Depth of the near limit: faces with a vertex closer than this are not rasterised."""
    if camera.parallel:
        return -math.inf
    _, z = camera.project(V)
    zmax = float(np.max(z)) if z.size else 1.0
    return max(1e-9 * max(zmax, 1e-300), 1e-300)


class _Raster(NamedTuple):
    """Per-face data of the CPU rasteriser for the faces that can cover a sample centre."""

    rows: int
    cols: int
    parallel: bool
    c0: np.ndarray  # first and last sample column / row of each face's screen bounding box (int64)
    c1: np.ndarray
    r0: np.ndarray
    r1: np.ndarray
    x0: np.ndarray  # screen position of corner 0
    y0: np.ndarray
    e1: np.ndarray  # (k, 2) barycentric l1, l2 as affine functions of the sample position
    e2: np.ndarray
    q0: np.ndarray  # z (parallel) or 1/z (perspective) at corner 0, and its changes along l1, l2
    dq1: np.ndarray
    dq2: np.ndarray
    zmax: float  # the largest |depth| of a corner of these faces (scale of the default depth slack)


def _raster_setup(mesh, camera, supersample):
    rows, cols = camera.height * supersample, camera.width * supersample
    X, Y, Z = _sample_coords(camera, supersample, mesh.V)
    F = mesh.F
    near = _near(camera, mesh.V)
    # per-corner columns (reductions over a length-3 axis are slow in numpy)
    xs = [X[F[:, k]] for k in range(3)]
    ys = [Y[F[:, k]] for k in range(3)]
    zs = [Z[F[:, k]] for k in range(3)]
    with np.errstate(invalid="ignore"):
        ok = (zs[0] > near) & (zs[1] > near) & (zs[2] > near)
        xmin, xmax = np.minimum(np.minimum(xs[0], xs[1]), xs[2]), np.maximum(np.maximum(xs[0], xs[1]), xs[2])
        ymin, ymax = np.minimum(np.minimum(ys[0], ys[1]), ys[2]), np.maximum(np.maximum(ys[0], ys[1]), ys[2])
        ok &= np.isfinite(xmin + xmax + ymin + ymax)
        c0 = np.ceil(xmin).clip(0, cols)
        c1 = np.floor(xmax).clip(-1, cols - 1)
        r0 = np.ceil(ymin).clip(0, rows)
        r1 = np.floor(ymax).clip(-1, rows - 1)
    ok &= (c1 >= c0) & (r1 >= r0)  # the bounding box holds a sample centre
    area = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0])
    ok &= np.abs(area) > 1e-12
    f = np.flatnonzero(ok)
    x = [c[f] for c in xs]
    y = [c[f] for c in ys]
    z = [c[f] for c in zs]
    area = area[f]
    q = z if camera.parallel else [1.0 / c for c in z]  # linear in screen space
    e1 = np.stack([(y[2] - y[0]), -(x[2] - x[0])], axis=1) / area[:, None]
    e2 = np.stack([-(y[1] - y[0]), (x[1] - x[0])], axis=1) / area[:, None]
    zmax = float(max(np.abs(c).max() for c in z)) if f.size else 1.0
    return _Raster(
        rows, cols, bool(camera.parallel),
        c0[f].astype(np.int64), c1[f].astype(np.int64), r0[f].astype(np.int64), r1[f].astype(np.int64),
        x[0], y[0], e1, e2, q[0], q[1] - q[0], q[2] - q[0], zmax,
    )  # fmt: skip


def _raster_window(R, w_r0, w_r1, w_c0, w_c1):
    """Depth of the samples in rows ``[w_r0, w_r1)`` and columns ``[w_c0, w_c1)`` of the full image: every
    face whose bounding box meets the window, rasterised over the window's part of it (the same arithmetic
    as for the whole image, so a window equals the same part of the full map bit for bit)."""
    wr, wc = w_r1 - w_r0, w_c1 - w_c0
    depth = np.full(wr * wc, np.inf)
    f = np.flatnonzero((R.c0 < w_c1) & (R.c1 >= w_c0) & (R.r0 < w_r1) & (R.r1 >= w_r0))
    if not f.size:
        return depth.reshape(wr, wc)
    c0 = np.maximum(R.c0[f], w_c0)
    r0 = np.maximum(R.r0[f], w_r0)
    w = np.minimum(R.c1[f], w_c1 - 1) - c0 + 1
    h = np.minimum(R.r1[f], w_r1 - 1) - r0 + 1
    # tiles: a face's bounding box cut into bands of rows with at most _CHUNK samples each
    band = np.maximum(_CHUNK // w, 1)
    n_tiles = -(-h // band)
    tf = np.repeat(np.arange(f.size), n_tiles)
    ti = np.arange(tf.size) - np.repeat(np.cumsum(n_tiles) - n_tiles, n_tiles)
    tr0 = r0[tf] + ti * band[tf]
    th = np.minimum(band[tf], r0[tf] + h[tf] - tr0)
    count = w[tf] * th
    ends = np.cumsum(count)
    start = 0
    tol = -1e-9
    while start < tf.size:
        # tiles [start, stop) with at most _CHUNK candidates (at least one tile)
        base = ends[start - 1] if start else 0
        stop = max(int(np.searchsorted(ends, base + _CHUNK, side="right")), start + 1)
        cnt = count[start:stop]
        rep = np.repeat(np.arange(start, stop), cnt)
        local = np.arange(int(cnt.sum())) - np.repeat(ends[start:stop] - cnt - base, cnt)
        li = tf[rep]
        fi = f[li]
        ww = w[li]
        cx = c0[li] + local % ww
        cy = tr0[rep] + local // ww
        del rep, local, ww
        dx = cx - R.x0[fi]
        dy = cy - R.y0[fi]
        l1 = R.e1[fi, 0] * dx + R.e1[fi, 1] * dy
        l2 = R.e2[fi, 0] * dx + R.e2[fi, 1] * dy
        inside = (l1 >= tol) & (l2 >= tol) & (l1 + l2 <= 1 - tol)
        fi = fi[inside]
        qq = R.q0[fi] + l1[inside] * R.dq1[fi] + l2[inside] * R.dq2[fi]
        d = qq if R.parallel else 1.0 / qq
        np.minimum.at(depth, (cy[inside] - w_r0) * wc + (cx[inside] - w_c0), d)
        start = stop
    return depth.reshape(wr, wc)


def _raycast_depth(mesh, camera, supersample):
    R = _raster_setup(mesh, camera, supersample)
    return _raster_window(R, 0, R.rows, 0, R.cols), R.zmax


def _depth_buffer_depth(mesh, camera, supersample):
    pv = _pyvista()
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

    cam = camera.with_size(camera.width * supersample, camera.height * supersample)
    faces = np.hstack([np.full((mesh.n_faces, 1), 3, dtype=np.int64), mesh.F]).ravel()
    surf = pv.PolyData(np.asarray(mesh.V, dtype=np.float64), faces)
    p = pv.Plotter(off_screen=True, window_size=[cam.width, cam.height], lighting="none")
    try:
        p.ren_win.SetMultiSamples(0)
        p.add_mesh(surf, color="white", lighting=False, culling=False)
        cam.apply(p)
        p.screenshot(return_img=True)  # the first render (pyvista sets the scene up there)
        near, far = p.camera.clipping_range
        filt = vtkWindowToImageFilter()
        filt.SetInput(p.ren_win)
        filt.ReadFrontBufferOff()
        filt.SetInputBufferTypeToZBuffer()
        filt.Update()
        img = filt.GetOutput()
        nx, ny, _ = img.GetDimensions()
        zb = vtk_to_numpy(img.GetPointData().GetScalars()).astype(np.float64).reshape(ny, nx)[::-1]
    finally:
        p.close()
    if (ny, nx) != (cam.height, cam.width):
        raise RuntimeError(f"depth buffer: expected {cam.width} x {cam.height} pixels, got {nx} x {ny}")
    background = zb >= 1.0
    if camera.parallel:
        depth = near + zb * (far - near)
    else:
        ndc = 2.0 * zb - 1.0
        depth = 2.0 * near * far / ((far + near) - ndc * (far - near))
    depth[background] = np.inf
    # depth-buffer quantisation (24 bits) as a depth uncertainty per sample
    dz = np.abs(depth**2 * (far - near) / (far * near)) * 2.0**-23 if not camera.parallel else None
    quant = dz if dz is not None else np.full_like(depth, (far - near) * 2.0**-23)
    quant[background] = 0.0
    return np.ascontiguousarray(depth), quant


def _slope(depth):
    """Depth change per sample of the surface seen around each sample.

    Per axis the smaller of the two one-sided differences (an occluder's edge does not count), then the
    largest of these over the 3 × 3 neighbourhood.
    """
    d = depth
    fin = np.isfinite(d)
    g = []
    for axis in (0, 1):
        fw = np.full(d.shape, np.inf)
        bw = np.full(d.shape, np.inf)
        sl_a = [slice(None)] * 2
        sl_b = [slice(None)] * 2
        sl_a[axis], sl_b[axis] = slice(1, None), slice(None, -1)
        with np.errstate(invalid="ignore"):
            diff = np.abs(d[tuple(sl_a)] - d[tuple(sl_b)])
        diff[~(fin[tuple(sl_a)] & fin[tuple(sl_b)])] = np.inf
        fw[tuple(sl_b)] = diff
        bw[tuple(sl_a)] = diff
        m = np.minimum(fw, bw)
        m[~np.isfinite(m)] = 0.0
        g.append(m)
    # the largest slope within one sample: at a crease both one-sided differences across it are small
    return maximum_filter(np.hypot(g[0], g[1]), size=3, mode="nearest")


class DepthMap:
    """Depth of the first surface hit through every sample of a camera's (supersampled) image.

    Build it once per mesh and camera with :meth:`build` and test many points with :meth:`visible`
    (:func:`split_visibility` does both).

    Parameters
    ----------
    depth : (h·s, w·s) ndarray of float
        Distance along the viewing direction of the nearest surface through each sample centre (``inf``
        where the ray misses the mesh). Row 0 is the top of the image.
    camera : Camera
        The camera, of ``w × h`` pixels.
    supersample : int
        Samples per pixel along each axis, ``s``.
    uncertainty : ndarray of float, optional
        Absolute depth error per sample (depth-buffer quantisation), added to the tolerance.
    method : str, optional
        How the map was made (provenance).

    Attributes
    ----------
    slope : (h·s, w·s) ndarray of float
        Depth change per sample of the surface seen at each sample (see the module notes).

    Examples
    --------
    >>> from meshlines.testing import icosphere
    >>> cam = Camera((0, 0, 5), (0, 0, 0), (0, 1, 0), parallel=True, parallel_scale=1.5, width=60, height=60)
    >>> dm = DepthMap.build(icosphere(3), cam, supersample=1)
    >>> dm.depth.shape, round(float(dm.depth[30, 30]), 2), bool(np.isinf(dm.depth[0, 0]))
    ((60, 60), 4.0, True)
    >>> dm.visible([[0, 0, 1.0], [0, 0, -1.0]]).tolist()  # the front and the back pole
    [True, False]
    """

    def __init__(
        self,
        depth: ArrayLike,
        camera: Camera,
        supersample: int,
        *,
        uncertainty: ArrayLike | None = None,
        method: str = "raycast",
    ) -> None:
        self.camera = _check_camera(camera)
        self.supersample = check_int(supersample, name="supersample", minimum=1, maximum=16)
        depth = np.asarray(depth, dtype=np.float64)
        shape = (camera.height * self.supersample, camera.width * self.supersample)
        if depth.shape != shape:
            raise ValueError(
                f"depth: expected shape {shape} for this camera and supersample, got {depth.shape}"
            )
        if np.isnan(depth).any():
            raise ValueError("depth: contains NaN (use inf where the rays miss the surface)")
        self.depth = depth
        self.slope = _slope(depth)
        if uncertainty is None:
            fin = depth[np.isfinite(depth)]
            scale = float(np.abs(fin).max()) if fin.size else 1.0
            uncertainty = np.full(shape, 1e-9 * scale)
        self.uncertainty = np.asarray(uncertainty, dtype=np.float64)
        self.method = str(method)

    @classmethod
    def build(cls, mesh: Mesh, camera: Camera, *, method: str = "raycast", supersample: int = 2) -> DepthMap:
        """The depth map of ``mesh`` seen by ``camera``.

        Parameters
        ----------
        mesh : Mesh
            All faces occlude, front or back facing.
        camera : Camera
        method : {'raycast', 'depth_buffer'}, optional
            CPU rasterisation (default) or the pyvista off-screen depth buffer (``render`` extra).
        supersample : int, optional
            Samples per pixel along each axis (default 2), in ``[1, 16]``.

        Returns
        -------
        DepthMap

        Notes
        -----
        ``"raycast"`` tests the sample centres inside each face's screen bounding box (in chunks of about two
        million candidates) with barycentric coordinates, interpolates ``z`` (parallel) or ``1/z``
        (perspective) and keeps the minimum per sample. Faces with a vertex behind (or on) the plane through
        the eye are skipped (perspective cameras). ``"depth_buffer"`` reads the 24-bit window depth of a
        render without anti-aliasing and converts it back to distances with the clipping range; its
        quantisation error is added to the depth tolerance.
        """
        _check_mesh(mesh)
        _check_camera(camera)
        check_choice(method, METHODS, name="method")
        s = _check_supersample(camera, supersample)
        if method == "raycast":
            depth, zmax = _raycast_depth(mesh, camera, s)
            slack = np.broadcast_to(1e-9 * zmax, depth.shape)  # one number, no per-sample array
            return cls(depth, camera, s, uncertainty=slack, method=method)
        depth, quant = _depth_buffer_depth(mesh, camera, s)
        return cls(depth, camera, s, uncertainty=quant, method=method)

    def footprint(self, depth: ArrayLike) -> np.ndarray:
        """World size of one sample at ``depth`` (an array of distances along the viewing direction)."""
        z = np.asarray(depth, dtype=np.float64)
        fl = self.camera.focal_length * self.supersample
        return np.full_like(z, 1.0 / fl) if self.camera.parallel else np.abs(z) / fl

    def visible(
        self,
        points: ArrayLike,
        normals: ArrayLike | None = None,
        *,
        tolerance: float = 1.0,
        offset: float = 1.0,
    ) -> np.ndarray:
        """(k,) bool: whether each of ``points`` (on or near the surface) is seen by the camera.

        Parameters
        ----------
        points : (k, 3) array_like of float
        normals : (k, 3) array_like of float, optional
            Outward unit normals at the points; each point is moved ``offset`` sample footprints along its
            normal before the test (default: no move). A normal facing away from the viewer has its
            component along the viewing ray negated first, so the move never goes *into* the surface seen
            from behind, and normals perpendicular to the ray (contours) move the point sideways, off the
            fold.
        tolerance : float, optional
            Depth slack in samples of the local depth slope (default 1).
        offset : float, optional
            Normal offset in sample footprints (default 1).

        Returns
        -------
        (k,) ndarray of bool
        """
        tol = check_in_range(tolerance, 0, None, name="tolerance")
        off = check_in_range(offset, 0, None, name="offset")
        X, Y, z, i = _test_coords(self.camera, self.supersample, points, normals, off)
        out = np.zeros(X.shape[0], dtype=bool)
        if i.size:
            rows, cols = self.depth.shape
            out[i] = _depth_test(
                self.depth, self.slope, self.uncertainty, 0, 0, rows, cols, X[i], Y[i], z[i], tol
            )
        return out

    @classmethod
    def visible_tiled(
        cls,
        mesh: Mesh,
        camera: Camera,
        points: ArrayLike,
        normals: ArrayLike | None = None,
        *,
        supersample: int = 2,
        tolerance: float = 1.0,
        offset: float = 1.0,
    ) -> np.ndarray:
        """:meth:`visible` of the ``"raycast"`` map of ``mesh``, computed tile by tile: the same answers bit
        for bit, in memory independent of the image size.

        The image is cut into tiles of 1024 × 1024 samples; for each tile that holds test points, the depth
        of the tile and a 3-sample margin is rasterised (the slopes of a tile's samples depend on the depth
        within two samples, the four samples around a point on one more), tested, and dropped. Memory is
        ``O(m + tile + points)``; the time is that of the full map plus one bounding-box test per face and
        tile.

        Parameters
        ----------
        mesh : Mesh
        camera : Camera
        points, normals, tolerance, offset
            As for :meth:`visible`.
        supersample : int, optional
            Samples per pixel along each axis (default 2), in ``[1, 16]``.

        Returns
        -------
        (k,) ndarray of bool
        """
        _check_mesh(mesh)
        _check_camera(camera)
        s = _check_supersample(camera, supersample)
        tol = check_in_range(tolerance, 0, None, name="tolerance")
        off = check_in_range(offset, 0, None, name="offset")
        X, Y, z, i = _test_coords(camera, s, points, normals, off)
        out = np.zeros(X.shape[0], dtype=bool)
        if not i.size:
            return out
        R = _raster_setup(mesh, camera, s)
        rows, cols = R.rows, R.cols
        slack = 1e-9 * R.zmax
        ty = np.clip(np.floor(Y[i]).astype(np.int64), 0, rows - 1) // _TILE
        tx = np.clip(np.floor(X[i]).astype(np.int64), 0, cols - 1) // _TILE
        key = ty * (cols // _TILE + 1) + tx
        order = np.argsort(key, kind="stable")
        keys, first = np.unique(key[order], return_index=True)
        bounds = np.append(first, order.size)
        for j in range(keys.size):
            sel = i[order[bounds[j] : bounds[j + 1]]]
            t_r, t_c = int(ty[order[bounds[j]]]), int(tx[order[bounds[j]]])
            w_r0, w_c0 = max(t_r * _TILE - _HALO, 0), max(t_c * _TILE - _HALO, 0)
            w_r1, w_c1 = min((t_r + 1) * _TILE + _HALO, rows), min((t_c + 1) * _TILE + _HALO, cols)
            depth = _raster_window(R, w_r0, w_r1, w_c0, w_c1)
            slope = _slope(depth)
            unc = np.broadcast_to(slack, depth.shape)
            out[sel] = _depth_test(depth, slope, unc, w_r0, w_c0, rows, cols, X[sel], Y[sel], z[sel], tol)
        return out


def _check_supersample(camera, supersample):
    s = check_int(supersample, name="supersample", minimum=1, maximum=16)
    if camera.width * s > 16384 or camera.height * s > 16384:
        raise ValueError(
            f"supersample: {s} × {camera.width} × {camera.height} pixels exceeds 16384 along a side"
        )
    return s


def _test_coords(camera, s, points, normals, off):
    """Sample coordinates ``X, Y``, depths ``z`` of the (offset) test points and the indices ``i`` of those
    inside the image and in front of the eye (see :meth:`DepthMap.visible`)."""
    P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if normals is not None and off > 0:
        N = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
        if N.shape != P.shape:
            raise ValueError(f"normals: expected shape {P.shape}, got {N.shape}")
        _, z0 = camera.project(P)
        v = camera.to_viewer(P)
        nv = np.einsum("ij,ij->i", N, v)
        N = N - 2.0 * np.minimum(nv, 0.0)[:, None] * v  # toward the viewer's side, tangent part kept
        fl = camera.focal_length * s
        foot = np.full_like(z0, 1.0 / fl) if camera.parallel else np.abs(z0) / fl
        P = P + (off * foot)[:, None] * N
    X, Y, z = _sample_coords(camera, s, P)
    rows, cols = camera.height * s, camera.width * s
    near = 0.0 if camera.parallel else 1e-12
    with np.errstate(invalid="ignore"):
        inside = (z > near) & (X >= -0.5) & (X < cols - 0.5) & (Y >= -0.5) & (Y < rows - 0.5)
    return X, Y, z, np.flatnonzero(inside)


def _depth_test(depth, slope, unc, r_off, c_off, rows, cols, X, Y, z, tol):
    """The depth test of points at sample coordinates ``X, Y`` with depths ``z`` against maps that hold rows
    ``r_off ...`` and columns ``c_off ...`` of the ``rows × cols`` image."""
    x0 = np.floor(X).astype(np.int64)
    y0 = np.floor(Y).astype(np.int64)
    best = np.full(X.shape[0], -np.inf)
    for dy in (0, 1):
        for dx in (0, 1):
            r = np.clip(y0 + dy, 0, rows - 1) - r_off
            c = np.clip(x0 + dx, 0, cols - 1) - c_off
            val = depth[r, c] + tol * slope[r, c] + unc[r, c]
            best = np.maximum(best, val)
    return best >= z - 1e-9 * np.abs(z)


# ------------------------------------------------------------------------------------------------------------
# splitting line sets


def _closed_faces(mesh):
    """(m,) bool: faces of connected components without boundary edges."""
    comp = mesh.components
    E = mesh.edges[np.asarray(mesh.is_boundary_edge)]
    open_comp = np.unique(comp[E[:, 0]]) if E.size else np.zeros(0, dtype=np.int64)
    return ~np.isin(comp[mesh.F[:, 0]], open_comp)


class Visibility(NamedTuple):
    """The result of :func:`split_visibility`: the ``visible`` and the ``hidden`` parts, as line sets."""

    visible: LineSet
    hidden: LineSet


def _pieces(ls, t0, t1, seg):
    """Sub-segments ``[t0, t1]`` of segments ``seg`` of ``ls`` (ends at 0 or 1 kept exactly)."""
    B, Pp, S = ls.bary[seg], ls.positions[seg], ls.strength[seg]

    def at(t, end):
        b = B[:, 0] + t[:, None] * (B[:, 1] - B[:, 0])
        p = Pp[:, 0] + t[:, None] * (Pp[:, 1] - Pp[:, 0])
        s = S[:, 0] + t * (S[:, 1] - S[:, 0])
        exact = t == end
        b = np.where(exact[:, None], B[:, end], b)
        p = np.where(exact[:, None], Pp[:, end], p)
        s = np.where(exact, S[:, end], s)
        return b, p, s

    ba, pa, sa = at(t0, 0)
    bb, pb, sb = at(t1, 1)
    bary = np.clip(np.stack([ba, bb], axis=1), 0.0, None)
    bary /= bary.sum(axis=2, keepdims=True)
    return LineSet(
        faces=ls.faces[seg],
        verts=ls.verts[seg],
        bary=bary,
        positions=np.stack([pa, pb], axis=1),
        strength=np.stack([sa, sb], axis=1),
        types=ls.types[seg],
        type_names=ls.type_names,
        n_vertices=ls.n_vertices,
        n_faces=ls.n_faces,
        meta=ls.meta,
    )


def _facing(mesh, camera, VN, verts):
    """``s_i = ⟨n_i, v_i⟩`` at the vertices ``verts`` (any shape)."""
    u, inv = np.unique(verts, return_inverse=True)
    su = np.einsum("ij,ij->i", VN[u], camera.to_viewer(mesh.V[u]))
    return su[inv].reshape(verts.shape)


def _on_contour_generator(mesh, ls, camera, VN):
    """(k,) bool: segments that lie on the contour generator, which back-face culling must leave alone.

    Mesh silhouette edges (a segment along a mesh edge between a front- and a back-facing face) and smooth
    contours (``|s| ≤ 10⁻⁶ + 0.05 (max s − min s)`` over the face at both end points, which allows for
    contours extracted with other vertex normals).
    """
    sc = _facing(mesh, camera, VN, ls.verts)  # (k, 3)
    ends = np.einsum("kpc,kc->kp", ls.bary, sc)
    slack = 1e-6 + 0.05 * (sc.max(axis=1) - sc.min(axis=1))
    out = (np.abs(ends) <= slack[:, None]).all(axis=1)
    nz = (ls.bary > 0).any(axis=1)  # (k, 3) corners used by the segment
    on_edge = (nz.sum(axis=1) <= 2) & ~out
    if np.any(on_edge):
        i = np.flatnonzero(on_edge)
        missing = np.argmin(nz[i], axis=1)  # a corner not used (the first, if two are unused)
        e = mesh.face_edges[ls.faces[i], (missing + 1) % 3]
        ef = mesh.edge_faces[e]
        both = (ef >= 0).all(axis=1)
        f = np.where(ef >= 0, ef, 0)
        N = mesh.face_normals[f.ravel()]
        v = camera.to_viewer(mesh.V[mesh.F[f.ravel(), 0]])
        front = (np.einsum("ij,ij->i", N, v) > 0).reshape(-1, 2)
        out[i] = both & (front[:, 0] != front[:, 1])
    return out


def _runs(flag, seg, sub, n_sub):
    """Maximal runs of equal ``flag`` within each segment: (segment, t0, t1, flag) arrays."""
    k = flag.size
    brk = np.ones(k, dtype=bool)
    brk[1:] = (seg[1:] != seg[:-1]) | (flag[1:] != flag[:-1])
    starts = np.flatnonzero(brk)
    stops = np.append(starts[1:], k) - 1
    s = seg[starts]
    n = n_sub[s].astype(np.float64)
    t0 = sub[starts] / n
    t1 = (sub[stops] + 1) / n
    return s, t0, t1, flag[starts]


def split_visibility(
    mesh: Mesh,
    lineset: LineSet,
    camera: Camera,
    *,
    method: str = "raycast",
    supersample: int = 2,
    step: float = 0.5,
    tolerance: float = 1.0,
    offset: float = 1.0,
    cull: str = "closed",
    depth_map: DepthMap | None = None,
) -> Visibility:
    """Split the segments of ``lineset`` into the parts ``camera`` sees and the parts it does not.

    Parameters
    ----------
    mesh : Mesh
        The surface the lines lie on; all its faces occlude (front and back facing). Consistently oriented,
        outward faces: the normal offset follows the vertex normals.
    lineset : LineSet
        Lines extracted on ``mesh``.
    camera : Camera
    method : {'raycast', 'depth_buffer'}, optional
        How the depth map is made, see :meth:`DepthMap.build`: exact CPU ray casting through the sample
        centres (default) or the pyvista off-screen depth buffer (``render`` extra).
    supersample : int, optional
        Samples per pixel along each axis (default 2); visibility is resolved to about one sample.
    step : float, optional
        Longest sub-interval on screen, in samples (default 0.5).
    tolerance : float, optional
        Depth slack, in samples of the local depth slope (default 1), see the module notes.
    offset : float, optional
        Move the test points this many sample footprints along the outward vertex normal (default 1).
    cull : {'closed', 'all', 'none'}, optional
        Back-facing parts: on the closed components of the mesh (default ``"closed"``), or everywhere
        (``"all"``), hide the points where the view-facing field of :func:`~meshlines.methods.contours`,
        ``s = Σ λ_i ⟨n_i, v_i⟩`` (interpolated, vertex normals of :class:`~meshlines.diffgeo.DiffGeo`), is
        negative: behind the contour generator of a closed surface some front-facing surface always lies in
        front. This places the visibility change of a line that crosses the contour generator exactly where
        it crosses it, instead of within one sample of the silhouette *on screen* -- which, the line being
        foreshortened there, is a long piece of it. Segments on the contour generator itself (smooth
        contours, mesh silhouette edges) are left to the depth test. ``"none"``: the depth test alone.
    depth_map : DepthMap, optional
        A map built before with :meth:`DepthMap.build` for this mesh and camera (then ``method`` and
        ``supersample`` are taken from it).

    Returns
    -------
    Visibility
        ``visible`` and ``hidden`` line sets with the type labels of ``lineset`` (``hidden`` holds the rest:
        occluded, back-facing, outside the image or behind the eye); strengths and barycentric coordinates
        are interpolated linearly at the split points, segments are in the order of ``lineset``.
        ``meta["visibility"]`` records the parameters.

    Notes
    -----
    See the module notes for the test. The cost is the depth map (``O(m + covered samples)``) plus
    ``O(samples along the lines)``; it does not grow with the number of segments beyond that.

    References
    ----------
    .. [1] A. Hertzmann, D. Zorin, "Illustrating smooth surfaces", SIGGRAPH 2000,
       doi:10.1145/344779.345074 (visibility of smooth contours on meshes, by ray tests).

    Examples
    --------
    >>> from meshlines.testing import icosphere
    >>> from meshlines.lines import zero_crossings
    >>> m = icosphere(3)
    >>> equator = zero_crossings(m, m.V[:, 2])
    >>> cam = Camera((0, -5, 0), (0, 0, 0), (0, 0, 1), parallel=True, parallel_scale=1.2, width=100, height=100)
    >>> vis = split_visibility(m, equator, cam)
    >>> round(vis.visible.total_length / equator.total_length, 2), bool(vis.visible.positions[..., 1].max() < 0.02)
    (0.5, True)
    """
    _check_mesh(mesh)
    if not isinstance(lineset, LineSet):
        raise TypeError(f"lineset: expected meshlines.lines.LineSet, got {type(lineset).__name__}")
    if (lineset.n_vertices, lineset.n_faces) != (mesh.n_vertices, mesh.n_faces):
        raise LineSetError(
            f"lineset: extracted on a mesh with {lineset.n_vertices} vertices and {lineset.n_faces} faces, "
            f"got a mesh with {mesh.n_vertices} and {mesh.n_faces}"
        )
    _check_camera(camera)
    step = check_in_range(step, 0, None, name="step", lo_open=True)
    check_in_range(tolerance, 0, None, name="tolerance")
    check_in_range(offset, 0, None, name="offset")
    check_choice(cull, _CULL, name="cull")
    tiled = depth_map is None and method == "raycast"  # tile by tile: memory independent of the image size
    if depth_map is None and not tiled:
        depth_map = DepthMap.build(mesh, camera, method=method, supersample=supersample)
    elif depth_map is not None:
        if not isinstance(depth_map, DepthMap):
            raise TypeError(f"depth_map: expected a DepthMap, got {type(depth_map).__name__}")
        if depth_map.camera != camera:
            raise ValueError("depth_map: was built for a different camera")
        if depth_map.depth.shape != (
            camera.height * depth_map.supersample,
            camera.width * depth_map.supersample,
        ):
            raise ValueError("depth_map: does not match the camera's image size")
    check_choice(method, METHODS, name="method")
    # cast: depth_map is built above unless tiled (a narrowing mypy cannot follow)
    s = _check_supersample(camera, supersample) if tiled else cast(DepthMap, depth_map).supersample
    meta = dict(lineset.meta)
    meta["visibility"] = {
        "method": "raycast" if tiled else cast(DepthMap, depth_map).method,  # cast: as for s
        "supersample": s,
        "step": step,
        "tolerance": float(tolerance),
        "offset": float(offset),
        "cull": cull,
        "camera": camera.to_dict(),
    }
    k = len(lineset)
    if not k:
        empty = LineSet.empty(mesh, lineset.type_names, meta=meta)
        return Visibility(empty, empty)

    # sub-intervals: at most `step` samples long on screen
    A, B = lineset.positions[:, 0], lineset.positions[:, 1]
    xa, za = camera.project(A)
    xb, zb = camera.project(B)
    with np.errstate(invalid="ignore"):
        L = np.linalg.norm(xa - xb, axis=1) * s
    front = (za > 0) & (zb > 0)
    # a segment crossing the plane of the eye: a fixed number of pieces; wholly behind it: one (hidden)
    L = np.where(np.isfinite(L) & front, L, np.where((za > 0) | (zb > 0), _STRADDLE * step, 0.0))
    n_sub = np.clip(np.ceil(L / step), 1, _MAX_SUB).astype(np.int64)
    seg = np.repeat(np.arange(k), n_sub)
    sub = np.arange(seg.size) - np.repeat(np.cumsum(n_sub) - n_sub, n_sub)
    t = (sub + 0.5) / n_sub[seg]
    P = A[seg] + t[:, None] * (B[seg] - A[seg])
    VN = np.asarray(DiffGeo.of(mesh).normals)
    bt = lineset.bary[seg, 0] + t[:, None] * (lineset.bary[seg, 1] - lineset.bary[seg, 0])
    vs = lineset.verts[seg]
    N = np.einsum("kc,kcj->kj", bt, VN[vs])
    nn = np.linalg.norm(N, axis=1, keepdims=True)
    N = np.divide(N, nn, out=np.zeros_like(N), where=nn > 0)
    if tiled:
        flag = DepthMap.visible_tiled(mesh, camera, P, N, supersample=s, tolerance=tolerance, offset=offset)
    else:
        flag = cast(DepthMap, depth_map).visible(P, N, tolerance=tolerance, offset=offset)  # cast: as for s
    if cull != "none":
        cand = np.ones(k, dtype=bool) if cull == "all" else _closed_faces(mesh)[lineset.faces]
        cand &= ~_on_contour_generator(mesh, lineset, camera, VN)
        sel = cand[seg]
        if np.any(sel):
            sv = _facing(mesh, camera, VN, vs[sel])
            facing = np.einsum("kc,kc->k", bt[sel], sv)
            flag[np.flatnonzero(sel)[facing < -_S_EPS]] = False

    rs, t0, t1, rf = _runs(flag, seg, sub, n_sub)
    whole = (t0 == 0) & (t1 == 1)
    out = []
    for want in (True, False):
        sel = rf == want
        w = sel & whole
        parts = [lineset.subset(rs[w])]
        p = sel & ~whole
        if np.any(p):
            parts.append(_pieces(lineset, t0[p], t1[p], rs[p]))
        res = LineSet.concatenate(parts, meta=meta) if len(parts) > 1 else parts[0]
        if len(parts) > 1:
            order = np.argsort(np.concatenate([rs[w], rs[p]]), kind="stable")
            res = res.subset(order)
        res.meta = meta
        out.append(res)
    return Visibility(*out)


def visible_segments(mesh: Mesh, lineset: LineSet, camera: Camera, **kwargs: Any) -> LineSet:
    """The parts of ``lineset`` that ``camera`` sees: ``split_visibility(...).visible``.

    Takes the keywords of :func:`split_visibility`.

    Returns
    -------
    LineSet

    Examples
    --------
    >>> from meshlines.testing import icosphere
    >>> from meshlines.lines import zero_crossings
    >>> m = icosphere(2)
    >>> ls = zero_crossings(m, m.V[:, 0])  # a great circle through both poles of the z axis
    >>> cam = Camera((0, 0, 6), (0, 0, 0), (0, 1, 0), width=80, height=80)
    >>> bool(np.all(visible_segments(m, ls, cam).positions[..., 2] > -0.05))
    True
    """
    return split_visibility(mesh, lineset, camera, **kwargs).visible
