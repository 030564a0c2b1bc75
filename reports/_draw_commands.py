"""The ``meshlines draw``, ``meshlines cut`` and ``meshlines gallery`` subcommands."""

from __future__ import annotations

from pathlib import Path

from meshlines._json import dumps
from meshlines.cli import (
    CLIError,
    _add_mesh_argument,
    _check_file,
    _fmt,
    _parse_numbers,
    _weld,
    echo,
    register_subcommand,
)


def _load(args):
    from meshlines import Mesh

    return Mesh.from_file(_check_file(args.mesh), weld=_weld(args))


def _load_curve(mesh, path):
    from meshlines import SurfaceCurve

    return SurfaceCurve.from_json(mesh, _check_file(path))


# ------------------------------------------------------------------------------------------------------------
# meshlines draw


def _add_draw_arguments(p):
    _add_mesh_argument(p)
    p.add_argument("--vertices", metavar="I,J,K", help="start with these control vertices picked")
    p.add_argument("--curve", metavar="CURVE.json", help="start from an initial curve of vertex points")
    p.add_argument("--closed", action="store_true", help="with --vertices: close the loop")
    p.add_argument("-t", "--t", type=float, default=0.1, help="desired curvature fraction t (0.1)")
    p.add_argument("--tau", type=float, default=0.1, help="tolerance tau (0.1)")
    p.add_argument("-n", "--iterations", type=int, default=20, help="iterations (20)")
    p.add_argument("-k", "--rings", type=int, default=2, help="allowable region k-ring radius (2)")
    p.add_argument("--region", action="store_true", help="show the allowable region on the surface")
    p.add_argument(
        "--straighten",
        choices=("none", "sleeve"),
        default="none",
        help="sleeve: t = 0 jumps to the shortest path (see meshlines.methods.lawonn2014; default none)",
    )
    p.add_argument("--out", metavar="DIR", default="draw_out", help="folder the 's' key saves to (draw_out)")
    p.add_argument("--size", metavar="W,H", default="1024,768", help="window size in pixels (1024,768)")
    p.add_argument(
        "--no-window",
        action="store_true",
        help="no interactive window: smooth, save the curves, parameters and a screenshot to --out, and exit",
    )


def _run_draw(args):
    from .draw import DrawController, DrawWindow

    mesh = _load(args)
    size = _parse_numbers(args.size, name="--size", count=2, kind=int)
    options = {"straighten": args.straighten} if args.straighten != "none" else None
    ctl = DrawController(
        mesh, t=args.t, tau=args.tau, iterations=args.iterations, rings=args.rings, smooth_options=options
    )
    if args.vertices and args.curve:
        raise CLIError("give --vertices or --curve, not both")
    if args.curve:
        ctl.load(_load_curve(mesh, args.curve))
    elif args.vertices:
        ctl.auto_smooth = False
        for v in _parse_numbers(args.vertices, name="--vertices", kind=int):
            ctl.pick(v)
        if args.closed:
            ctl.close_loop()
        ctl.auto_smooth = True
        ctl.smooth()
    if args.no_window:
        if ctl.initial is None:
            raise CLIError("--no-window needs --vertices or --curve")
        win = DrawWindow(ctl, off_screen=True, window_size=size, out=args.out)
        try:
            if args.region:
                win.toggle_region()
            paths = win.save()
        finally:
            win.plotter.close()
        st = ctl.state()
        if "result" in st:
            r = st["result"]
            echo(f"smoothed             K/K0 = {_fmt(r['ratio'])} ({r['reason']}, {r['points']} points)")
        for name, path in paths.items():
            echo(f"wrote {name:<14} {path}")
        return 0
    from meshlines._optional import has_display

    if not has_display():
        raise CLIError(
            "no display to open a window on (DISPLAY is not set); use --no-window for a headless run"
        )
    win = DrawWindow(ctl, off_screen=False, window_size=size, out=args.out)
    if args.region:
        win.toggle_region()
    try:
        win.show()
    except RuntimeError as e:  # pragma: no cover - depends on a display
        raise CLIError(f"cannot open a window here ({e}); use --no-window for a headless run") from e
    return 0


register_subcommand(
    "draw",
    "draw an initial curve by clicking vertices and smooth it interactively (pyvista window)",
    _add_draw_arguments,
    _run_draw,
    description=(
        "Open a window on a mesh: click vertices to build the initial curve (Dijkstra paths between the\n"
        "picks), move the sliders for t, tau, iterations and the allowable-region rings, and watch the\n"
        "smoothed curve. Keys: u undo, c close/open the loop, x clear, r allowable region,\n"
        "g straighten on/off (straighten='sleeve', see --straighten), s save (curves as JSON and VTK,\n"
        "parameters, screenshot) to --out. --no-window runs the same tool headless."
    ),
    epilog=(
        "examples:\n  meshlines draw aneurysm.off\n"
        "  meshlines draw cow.off --vertices 10,200,900 --closed -t 0.2 --no-window --out drawn/"
    ),
)


# ------------------------------------------------------------------------------------------------------------
# meshlines cut


def _add_cut_arguments(p):
    _add_mesh_argument(p)
    p.add_argument("curve", metavar="CURVE.json", help="a closed (or boundary-to-boundary) surface curve")
    p.add_argument(
        "--out",
        nargs=2,
        metavar=("LEFT", "RIGHT"),
        required=True,
        help="the two parts (.ply, .off, .obj, ...)",
    )
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def _run_cut(args):
    from meshlines.cut import cut_mesh
    from meshlines.io import write_mesh

    mesh = _load(args)
    curve = _load_curve(mesh, args.curve)
    res = cut_mesh(mesh, curve)
    for part, path in zip((res.left, res.right), args.out):
        write_mesh(path, part.V, part.F)
    summary = {
        "mesh": str(args.mesh),
        "curve_points": len(res.curve_vertices),
        "area": float(mesh.face_areas.sum()),
        "parts": [
            {
                "file": str(path),
                "vertices": part.n_vertices,
                "faces": part.n_faces,
                "area": float(part.face_areas.sum()),
            }
            for part, path in zip((res.left, res.right), args.out)
        ],
    }
    if args.json:
        echo(dumps(summary))
        return 0
    echo(f"cut                  {args.mesh} along {len(res.curve_vertices)} curve points")
    for side, p in zip(("left", "right"), summary["parts"]):
        echo(f"{side:<20} {p['faces']} faces, area {_fmt(p['area'])} -> {p['file']}")
    return 0


register_subcommand(
    "cut",
    "split a mesh along a closed (or boundary-to-boundary) curve into two meshes",
    _add_cut_arguments,
    _run_cut,
    description=(
        "Insert the curve's points as vertices, split the faces it crosses, and write the faces on the\n"
        "curve's left and on its right as two meshes (e.g. an aneurysm's sac and its parent vessel)."
    ),
    epilog="example:\n  meshlines cut aneurysm.off neck.json --out sac.ply vessel.ply",
)


# ------------------------------------------------------------------------------------------------------------
# meshlines gallery


def _add_gallery_arguments(p):
    _add_mesh_argument(p)
    p.add_argument("curve", metavar="CURVE.json", help="the initial surface curve")
    p.add_argument(
        "--t", dest="ts", default="0.5,0.3,0.1,0", help="values of t (columns; default 0.5,0.3,0.1,0)"
    )
    p.add_argument("--n", dest="ns", default="20,75", help="iteration counts (rows; default 20,75)")
    p.add_argument("--tau", type=float, default=0.1, help="tolerance tau (0.1)")
    p.add_argument("-k", "--rings", type=int, default=2, help="allowable region k-ring radius (2)")
    p.add_argument("--out", metavar="DIR", default="gallery", help="output folder (default gallery)")
    p.add_argument("--cell", metavar="W,H", default="400,300", help="pixels per cell (400,300)")
    p.add_argument(
        "--camera",
        default="auto",
        help="auto (fitted to the curves and their allowable region, default), mesh, or a named view "
        "(+x -x +y -y +z -z iso front back top bottom left right)",
    )
    p.add_argument("--dpi", type=int, default=None, help="resolution of the grid image")
    p.add_argument(
        "--format", dest="formats", action="append", choices=("png", "svg", "pdf"), default=None,
        help="also write the grid and vector drawings of each cell's curves in this format; repeatable",
    )  # fmt: skip
    p.add_argument("--transparent", action="store_true", help="transparent backgrounds")


def _run_gallery(args):
    from meshlines.methods import CurveSmoother

    from .render import gallery

    mesh = _load(args)
    curve = _load_curve(mesh, args.curve)
    ts = _parse_numbers(args.ts, name="--t")
    ns = _parse_numbers(args.ns, name="--n", kind=int)
    cell = _parse_numbers(args.cell, name="--cell", count=2, kind=int)
    solver = CurveSmoother(mesh)
    grid = {}
    rows = []
    for t in ts:
        for n in ns:
            res = solver.smooth(curve, t=t, iterations=n, tau=args.tau, rings=args.rings)
            grid[(t, n)] = res
            rows.append({"t": t, "n": n, "K0": res.K0, "K": res.K, "ratio": res.ratio, "reason": res.reason})
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    caption = f"{Path(args.mesh).name}, {len(curve)}-point initial curve, tau={args.tau}, k={args.rings}"
    from .figures import figure_options

    try:  # the same checks as the report's figure options
        opts = figure_options(None, camera=args.camera, dpi=args.dpi, formats=tuple(args.formats or ("png",)))
    except ValueError as e:
        raise CLIError(str(e)) from None
    g = gallery(
        mesh, grid, out / "gallery.png", caption=caption, cell_size=tuple(cell), camera=opts.camera,
        tau=args.tau, rings=args.rings, dpi=opts.dpi if args.dpi else None, formats=opts.formats,
        transparent=args.transparent,
    )  # fmt: skip
    (out / "gallery.json").write_text(dumps(rows, indent=2) + "\n")
    for r in rows:
        echo(f"t={r['t']:<5g} n={r['n']:<4d} K/K0 = {_fmt(r['ratio'])}  ({r['reason']})")
    echo(
        f"wrote                {g.image}",
        f"wrote                {g.html}",
        f"wrote                {out / 'gallery.json'}",
    )
    return 0


register_subcommand(
    "gallery",
    "smooth one curve over a grid of t and iteration counts and render the overview gallery",
    _add_gallery_arguments,
    _run_gallery,
    description=(
        "Smooth the initial curve for every (t, n) pair and write one image grid (rows n, columns t, each\n"
        "cell labelled with t, n, tau and K/K0; initial curve red, smoothed green; the camera fitted to the\n"
        "curves and their allowable region) with an HTML page, the numbers as JSON and every cell's curves\n"
        "(JSON and VTK)."
    ),
    epilog="example:\n  meshlines gallery cow.off curve.json --t 0.5,0.3,0.1,0 --n 20,75 --out gallery/",
)
