"""Anatomical phantoms made the way medical surfaces are made: label volume → marching cubes → triangle mesh.

Without smoothing, marching cubes on a binary volume gives the staircase artefacts typical of segmented
medical data (most face normals along the axes and the 45° diagonals); with ``smooth_sigma`` the binary volume
is Gaussian-filtered first (``scipy.ndimage.gaussian_filter``, σ in voxels) and the 0.5 iso-surface is smooth.

Every phantom is returned as a closed, consistently outward-oriented 2-manifold: marching cubes (Lewiner)
output is welded (duplicate positions merged), degenerate faces are dropped, the largest connected
component is kept and the orientation is flipped if the enclosed volume is negative; the result is then
checked (every edge in exactly two faces, each directed edge once, one fan per vertex) and a
``RuntimeError`` is raised if a check fails.

``rng`` for the synthetic phantoms: ``None`` (the default) gives the canonical, deterministic shape, which is
what a reference phantom should be; an int seed or a Generator perturbs the documented shape parameters. This
deliberately differs from the noise generators, where ``None`` means fresh randomness.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from meshlines._validation import check_in_range, check_int, check_rng

from ._mesh_utils import (
    euler_characteristic,
    manifold_problems,
    n_components,
    unique_edges,
)

__all__ = ["PhantomMesh", "bone_phantom", "frog_tissue_phantom", "vessel_aneurysm_phantom"]


class PhantomMesh(NamedTuple):
    """A phantom surface: vertices ``V (n, 3)``, faces ``F (m, 3)`` and a metadata dict ``info``."""

    V: np.ndarray
    F: np.ndarray
    info: dict


# ------------------------------------------------------------------------------------------ shared pipeline


def _import_marching_cubes():
    try:
        from skimage.measure import marching_cubes
    except ImportError as e:
        raise ImportError(
            "phantoms need scikit-image (marching cubes); install the 'image' extra: "
            "pip install meshlines[image]"
        ) from e
    return marching_cubes


def _largest_component(V, F):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    E, _ = unique_edges(F)
    G = coo_matrix((np.ones(E.shape[0]), (E[:, 0], E[:, 1])), shape=(V.shape[0], V.shape[0]))
    _, labels = connected_components(G, directed=False)
    face_label = labels[F[:, 0]]
    counts = np.bincount(face_label)
    keep = face_label == np.argmax(counts)
    F = F[keep]
    used = np.unique(F)
    remap = np.full(V.shape[0], -1, dtype=np.int64)
    remap[used] = np.arange(used.size)
    return V[used], remap[F], int(np.count_nonzero(counts))


def _volume_to_mesh(volume, spacing, origin, *, smooth_sigma):
    """Binary volume → (optional Gaussian) → marching cubes at 0.5 → cleaned closed manifold (V, F, info)."""
    marching_cubes = _import_marching_cubes()
    vol = np.asarray(volume, dtype=np.float64)
    if smooth_sigma is not None:
        from scipy.ndimage import gaussian_filter

        vol = gaussian_filter(vol, sigma=smooth_sigma, mode="constant", cval=0.0)
        if vol.max() <= 0.5:
            raise ValueError(
                f"smooth_sigma: {smooth_sigma} voxels blurs the shape away at this resolution "
                f"(the smoothed volume peaks at {vol.max():.3f} < 0.5); "
                "use a smaller sigma or a finer resolution"
            )
    vol = np.pad(vol, 1, mode="constant", constant_values=0.0)  # closes the surface at the volume border
    verts, faces, _, _ = marching_cubes(
        vol, level=0.5, spacing=tuple(float(s) for s in spacing), method="lewiner", allow_degenerate=True
    )
    V = (
        verts.astype(np.float64)
        - np.asarray(spacing, dtype=np.float64)
        + np.asarray(origin, dtype=np.float64)
    )
    F = faces.astype(np.int64)
    # weld duplicate positions and drop faces that became degenerate
    V, inv = np.unique(V, axis=0, return_inverse=True)
    F = inv.reshape(-1)[F]
    F = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])]
    # Marching cubes can emit a triangle twice with opposite orientations (a zero-thickness fin in some
    # ambiguous voxel configurations); both copies cancel, so drop every repeated triangle.
    _, inv_f, cnt_f = np.unique(np.sort(F, axis=1), axis=0, return_inverse=True, return_counts=True)
    F = F[cnt_f[inv_f.reshape(-1)] == 1]
    V, F, n_parts = _largest_component(V, F)
    signed_volume = float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6.0)
    if signed_volume < 0:
        F = F[:, [0, 2, 1]]
        signed_volume = -signed_volume
    problems = manifold_problems(F, V.shape[0])
    _, counts = unique_edges(F)
    if np.any(counts != 2):
        problems.append(f"{int(np.sum(counts == 1))} boundary edges")
    if problems:
        raise RuntimeError("marching cubes did not give a closed 2-manifold: " + "; ".join(problems))
    chi = euler_characteristic(F)
    info = {
        "volume": signed_volume,
        "euler_characteristic": chi,
        "genus": (2 * n_components(F, V.shape[0]) - chi) // 2,
        "components_in_volume": n_parts,
        "spacing": tuple(float(s) for s in spacing),
        "smooth_sigma": smooth_sigma,
    }
    return np.ascontiguousarray(V), np.ascontiguousarray(F), info


def _grid(lo, hi, resolution):
    """Sample the box [lo, hi] with ``resolution`` voxels along its longest side (isotropic spacing)."""
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    h = float(np.max(hi - lo)) / (resolution - 1)
    shape = np.ceil((hi - lo) / h).astype(int) + 1
    axes = [lo[k] + h * np.arange(shape[k]) for k in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    return np.stack([X, Y, Z], axis=-1), (h, h, h), lo


def _check_sigma(smooth_sigma):
    if smooth_sigma is None:
        return None
    return check_in_range(smooth_sigma, 0.0, None, name="smooth_sigma", lo_open=True)


def _dist_to_segment(P, a, b):
    ab = b - a
    t = np.clip(((P - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(P - (a + t[..., None] * ab), axis=-1)


# ------------------------------------------------------------------------------------------ vessel phantom


def _dist_to_arc(P, Rc, theta0, theta1):
    """Distance from points P (..., 3) to the arc of radius Rc in the xy-plane, angles [theta0, theta1]."""
    x, y, z = P[..., 0], P[..., 1], P[..., 2]
    phi = np.arctan2(y, x)
    inside = (phi >= theta0) & (phi <= theta1)
    d_in = np.hypot(np.hypot(x, y) - Rc, z)
    e0 = np.array([Rc * np.cos(theta0), Rc * np.sin(theta0), 0.0])
    e1 = np.array([Rc * np.cos(theta1), Rc * np.sin(theta1), 0.0])
    d_end = np.minimum(np.linalg.norm(P - e0, axis=-1), np.linalg.norm(P - e1, axis=-1))
    return np.where(inside, d_in, d_end)


_FILLET = 0.06


def _smooth_min(a, b, k):
    """Polynomial smooth minimum: min(a, b) − k·h²/4 with h = max(k − |a − b|, 0)/k."""
    h = np.maximum(k - np.abs(a - b), 0.0) / k
    return np.minimum(a, b) - 0.25 * k * h * h


def _neck_loop(F, sac_face):
    """Ordered vertex cycle of the boundary between the faces flagged ``sac_face`` and the rest, or None if
    that boundary is not one simple loop."""
    m = F.shape[0]
    he = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    face = np.tile(np.arange(m), 3)
    # halfedges of sac faces whose twin lies in a vessel face
    twin = {}
    for k, (a, b) in enumerate(he.tolist()):
        twin[(a, b)] = k
    nxt = {}
    for k in np.flatnonzero(sac_face[face]).tolist():
        a, b = he[k]
        t = twin.get((int(b), int(a)))
        if t is not None and not sac_face[face[t]]:
            if int(a) in nxt:
                return None  # a vertex with two outgoing boundary halfedges: not a simple loop
            nxt[int(a)] = int(b)
    if not nxt:
        return None
    start = next(iter(nxt))
    loop = [start]
    while True:
        v = nxt[loop[-1]]
        if v == start:
            break
        if v not in nxt or len(loop) > len(nxt):
            return None
        loop.append(v)
    if len(loop) != len(nxt):
        return None  # several loops
    return np.array(loop, dtype=np.int64)


def vessel_aneurysm_phantom(
    *, resolution: int = 64, smooth_sigma: float | None = None, rng: int | np.random.Generator | None = None
) -> PhantomMesh:
    """A curved vessel with a saccular aneurysm on the outer side of its bend, meshed from a binary volume.

    Geometry (canonical values, lengths in arbitrary units): the vessel is the set within distance
    r_v = 0.2 of a circular arc of radius 1 in the xy-plane, spanning angles [−70°, 70°] (rounded caps at both
    ends, so the surface is closed); the sac is a ball of radius 0.3 on the outer side of the bend at
    angle 0°, sunk 0.1 into the vessel wall (its centre is r_v + 0.3 − 0.1 = 0.4 from the centre line, at
    (1.4, 0, 0)). The neck, where the ball meets the tube, is about 0.45 long and 0.29 wide, narrower than
    the sac's diameter 0.6. Tube and ball are joined by a smooth union of their signed distances (a fillet
    about 0.06 wide at the neck) so that the digitised neck has no voxels touching only along an edge or a
    corner, which marching cubes could turn into tiny handles. Gaussian smoothing shrinks thin parts: keep
    σ well below the vessel radius in voxels (about resolution/11).

    Parameters
    ----------
    resolution : int, optional
        Voxels along the longest side of the sampled box (≥ 16); the spacing is isotropic.
    smooth_sigma : float, optional
        If given, σ (in voxels) of a Gaussian filter applied to the binary volume before marching cubes;
        None keeps the staircase artefacts.
    rng : int or numpy.random.Generator, optional
        None: the canonical shape. Otherwise the sac angle is drawn from U[−25°, 25°], the sac radius from
        U[0.27, 0.33], the depth by which it is sunk into the wall from U[0.08, 0.12] and the bend's
        half-angle from U[60°, 80°].

    Returns
    -------
    PhantomMesh
        ``V (n, 3)``, ``F (m, 3)`` (closed, genus 0, outward) and ``info`` with ``sac_center``,
        ``sac_radius``, ``vessel_radius``, ``neck_center`` (the point of the centre line nearest the sac
        centre), ``neck_normal`` (unit, from the vessel axis towards the sac), ``sac_vertices`` (bool per
        vertex: nearer the ball's sphere than the tube's wall), ``neck_loop`` (ordered vertex ids of the
        boundary between the sac's faces and the vessel's, or None if it is not one simple loop), and the
        mesh statistics ``volume``, ``euler_characteristic``, ``genus``.

    Examples
    --------
    >>> V, F, info = vessel_aneurysm_phantom(resolution=32)
    >>> info["euler_characteristic"], info["genus"]
    (2, 0)
    >>> bool(info["sac_vertices"].any()), info["neck_loop"] is not None
    (True, True)
    """
    resolution = check_int(resolution, name="resolution", minimum=16)
    sigma = _check_sigma(smooth_sigma)
    Rc, rv = 1.0, 0.2
    sac_angle, sac_radius, depth, half_angle = 0.0, 0.3, 0.1, np.deg2rad(70.0)
    if rng is not None:
        gen = check_rng(rng)
        sac_angle = np.deg2rad(gen.uniform(-25.0, 25.0))
        sac_radius = gen.uniform(0.27, 0.33)
        depth = gen.uniform(0.08, 0.12)
        half_angle = np.deg2rad(gen.uniform(60.0, 80.0))
    offset = rv + sac_radius - depth
    axis_pt = np.array([Rc * np.cos(sac_angle), Rc * np.sin(sac_angle), 0.0])
    outward = axis_pt / Rc
    center = axis_pt + offset * outward
    pad = 3.0 * (0.0 if sigma is None else sigma) + 2.0
    # bounding box of tube and ball
    ang = np.linspace(-half_angle, half_angle, 181)
    arc = np.stack([Rc * np.cos(ang), Rc * np.sin(ang), np.zeros_like(ang)], axis=1)
    lo = np.minimum(arc.min(axis=0) - rv, center - sac_radius)
    hi = np.maximum(arc.max(axis=0) + rv, center + sac_radius)
    h0 = float(np.max(hi - lo)) / (resolution - 1)
    P, spacing, origin = _grid(lo - pad * h0, hi + pad * h0, resolution)
    # Smooth union of the two signed distances: a fillet of width ~FILLET at the neck keeps the digitised neck
    # free of diagonal-only voxel contacts (which marching cubes can turn into tiny handles).
    a = _dist_to_arc(P, Rc, -half_angle, half_angle) - rv
    b = np.linalg.norm(P - center, axis=-1) - sac_radius
    volume = _smooth_min(a, b, _FILLET) <= 0.0
    V, F, info = _volume_to_mesh(volume, spacing, origin, smooth_sigma=sigma)
    # sac / vessel labels and the neck loop
    vt = np.abs(_dist_to_arc(V, Rc, -half_angle, half_angle) - rv)
    vb = np.abs(np.linalg.norm(V - center, axis=1) - sac_radius)
    sac_v = vb < vt
    sac_face = sac_v[F].sum(axis=1) >= 2
    info.update(
        sac_center=center,
        sac_radius=float(sac_radius),
        vessel_radius=rv,
        bend_radius=Rc,
        bend_half_angle_deg=float(np.rad2deg(half_angle)),
        neck_depth=float(depth),
        neck_center=axis_pt,
        neck_normal=outward,
        sac_vertices=sac_v,
        neck_loop=_neck_loop(F, sac_face),
    )
    return PhantomMesh(V, F, info)


# ------------------------------------------------------------------------------------------ bone phantom


def bone_phantom(
    *, resolution: int = 64, smooth_sigma: float | None = None, rng: int | np.random.Generator | None = None
) -> PhantomMesh:
    """A femur-like bone meshed from a binary volume: a straight shaft with a ball-shaped head on an oblique
    neck at the top and two condyles at the bottom.

    Geometry (canonical values): shaft = points within 0.12 of the segment (0, 0, −0.8)–(0, 0, 0.8); neck =
    within 0.08 of (0, 0, 0.8)–(−0.3, 0, 1.0); head = ball of radius 0.17 at (−0.3, 0, 1.0); greater
    trochanter = ball of radius 0.11 at (0.09, 0, 0.8); condyles = balls of radius 0.16 at (±0.11, 0.03,
    −0.8). The parts overlap like a tree, so the solid is contractible and its surface has genus 0.

    Parameters
    ----------
    resolution : int, optional
        Voxels along the longest side (≥ 16).
    smooth_sigma : float, optional
        Gaussian σ in voxels; None keeps the staircase artefacts.
    rng : int or numpy.random.Generator, optional
        None: canonical shape; otherwise the head radius is drawn from U[0.15, 0.19] and the neck angle
        (from the horizontal) from U[25°, 45°].

    Returns
    -------
    PhantomMesh
        Closed genus-0 outward mesh; ``info`` has the part ``centers``, ``radii`` and the mesh statistics.

    Examples
    --------
    >>> V, F, info = bone_phantom(resolution=40, smooth_sigma=1.0)
    >>> info["euler_characteristic"]
    2
    """
    resolution = check_int(resolution, name="resolution", minimum=16)
    sigma = _check_sigma(smooth_sigma)
    head_r, neck_angle = 0.17, np.arctan2(0.2, 0.3)
    if rng is not None:
        gen = check_rng(rng)
        head_r = gen.uniform(0.15, 0.19)
        neck_angle = np.deg2rad(gen.uniform(25.0, 45.0))
    neck_len = np.hypot(0.3, 0.2)
    top = np.array([0.0, 0.0, 0.8])
    head_c = top + neck_len * np.array([-np.cos(neck_angle), 0.0, np.sin(neck_angle)])
    troch_c = np.array([0.09, 0.0, 0.8])
    cond = [np.array([0.11, 0.03, -0.8]), np.array([-0.11, 0.03, -0.8])]
    lo = np.array([-0.3 - head_r, -0.2, -1.0])
    hi = np.array([0.3, 0.2, head_c[2] + head_r])
    lo = np.minimum(lo, head_c - head_r)
    h0 = float(np.max(hi - lo)) / (resolution - 1)
    pad = 3.0 * (0.0 if sigma is None else sigma) + 2.0
    P, spacing, origin = _grid(lo - pad * h0, hi + pad * h0, resolution)
    solid = _dist_to_segment(P, np.array([0.0, 0.0, -0.8]), top) <= 0.12
    solid |= _dist_to_segment(P, top, head_c) <= 0.08
    solid |= np.linalg.norm(P - head_c, axis=-1) <= head_r
    solid |= np.linalg.norm(P - troch_c, axis=-1) <= 0.11
    for c in cond:
        solid |= np.linalg.norm(P - c, axis=-1) <= 0.16
    V, F, info = _volume_to_mesh(solid, spacing, origin, smooth_sigma=sigma)
    info.update(
        centers={
            "head": head_c,
            "trochanter": troch_c,
            "condyle_lateral": cond[0],
            "condyle_medial": cond[1],
        },
        radii={"head": float(head_r), "neck": 0.08, "shaft": 0.12, "trochanter": 0.11, "condyle": 0.16},
    )
    return PhantomMesh(V, F, info)


# ------------------------------------------------------------------------------------------ frog tissues


def _frog_file():
    try:
        import pyvista.examples as pv_examples
    except ImportError as e:
        raise ImportError(
            "frog_tissue_phantom needs pyvista; install the 'render' extra: pip install meshlines[render]"
        ) from e
    return Path(pv_examples.__file__).resolve().parent / "frog_tissues.vti"


def frog_tissue_phantom(label: int, *, smooth_sigma: float | None = None) -> PhantomMesh:
    """Surface of one tissue of pyvista's frog segmentation (``frog_tissues.vti``), if available locally.

    Parameters
    ----------
    label : int
        Tissue label (1 … 29) of the label volume; the label names are not stored in the file.
    smooth_sigma : float, optional
        Gaussian σ in voxels (the volume's spacing is anisotropic: 1, 1, 1.5).

    Returns
    -------
    PhantomMesh
        The largest connected component of the label's surface (closed, outward; it may have genus > 0), in
        the volume's physical coordinates; ``info`` has ``label``, ``n_voxels``, ``file``, ``genus`` and
        ``components_in_volume`` (the number of surface pieces marching cubes produced, before keeping the
        largest).

    Raises
    ------
    FileNotFoundError
        If the dataset is not on this machine. It is never downloaded: the function only reads the file that
        some pyvista releases ship inside ``pyvista/examples``.
    ValueError
        If ``label`` does not occur in the volume.

    Notes
    -----
    The volume is cropped to the label's bounding box before marching cubes.

    Examples
    --------
    A closed orientable surface has an even Euler characteristic, 2 − 2·genus:

    >>> try:
    ...     mesh = frog_tissue_phantom(2)
    ...     even = mesh.info["euler_characteristic"] == 2 - 2 * mesh.info["genus"]
    ... except (FileNotFoundError, ImportError):  # dataset or pyvista not installed: nothing to show
    ...     even = True
    >>> even
    True
    """
    label = check_int(label, name="label", minimum=1, maximum=255)
    sigma = _check_sigma(smooth_sigma)
    path = _frog_file()
    if not path.is_file():
        raise FileNotFoundError(
            f"frog tissues dataset not found at {path}; this pyvista release does not ship it and meshlines "
            "never downloads it (no network access assumed)"
        )
    import pyvista as pv

    img = pv.read(str(path))
    labels = np.asarray(img.active_scalars).reshape(tuple(img.dimensions), order="F")
    mask = labels == label
    n_vox = int(mask.sum())
    if n_vox == 0:
        present = np.unique(labels)
        raise ValueError(
            f"label: {label} does not occur in the frog volume; "
            f"labels present: {present[present > 0].tolist()}"
        )
    idx = np.argwhere(mask)
    lo = np.maximum(idx.min(axis=0) - 1, 0)
    hi = idx.max(axis=0) + 2
    sub = mask[lo[0] : hi[0], lo[1] : hi[1], lo[2] : hi[2]]
    spacing = np.asarray(img.spacing, dtype=np.float64)
    origin = np.asarray(img.origin, dtype=np.float64) + lo * spacing
    if sigma is not None:
        sub = np.pad(sub, int(np.ceil(3 * sigma)), mode="constant")
        origin = origin - int(np.ceil(3 * sigma)) * spacing
    V, F, info = _volume_to_mesh(sub, spacing, origin, smooth_sigma=sigma)
    info.update(label=label, n_voxels=n_vox, file=str(path))
    return PhantomMesh(V, F, info)
