"""The ``meshlines smooth`` subcommand (registered with :func:`meshlines.cli.register_subcommand`)."""

from __future__ import annotations

import argparse
import csv
import sys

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

_OPTIONS = ("desired", "tau_mode", "step", "region", "order", "straighten")


def _add_arguments(p):
    _add_mesh_argument(p)
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--vertices", metavar="I,J,K", help="control vertices joined by Dijkstra edge paths")
    src.add_argument(
        "--curve", metavar="CURVE.json", help="an initial surface curve written by 'meshlines curve'"
    )
    p.add_argument("--closed", action="store_true", help="with --vertices: close the loop")
    p.add_argument("-t", "--t", type=float, default=0.1, help="desired curvature fraction t in [0, 1] (0.1)")
    p.add_argument("--tau", type=float, default=0.1, help="tolerance tau of the relocation test (0.1 = 10%%)")
    p.add_argument("-n", "--iterations", type=int, default=20, help="maximum number of iterations (20)")
    p.add_argument(
        "-k",
        "--rings",
        type=_rings,
        default=2,
        help="allowable region: k-ring radius (2); 'none' for no region (t = 0 with --straighten sleeve "
        "then reaches the geodesic)",
    )
    p.add_argument(
        "--pin-picks",
        action="store_true",
        help="keep the picked control vertices fixed (default: only the end points of an open curve)",
    )
    p.add_argument(
        "--hairpins",
        choices=("prune", "keep"),
        default="prune",
        help="with --vertices: prune legs that retrace the previous one (default) or keep the raw path",
    )
    p.add_argument("--damping", type=float, default=None, help="step factor for --step damped (0.07)")
    for name in _OPTIONS:
        p.add_argument(
            f"--{name.replace('_', '-')}",
            dest=name,
            default=None,
            help=f"reconstruction option '{name}' (see meshlines.methods.lawonn2014)",
        )
    p.add_argument("--out", metavar="CURVE.json", help="write the smoothed surface curve as JSON")
    p.add_argument("--vtk", metavar="CURVE.vtk", help="write the smoothed curve as a VTK polyline")
    p.add_argument("--history", metavar="HISTORY.csv", help="write the per-iteration history as CSV")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def _rings(text):
    if text.strip().lower() == "none":
        return None
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1 or 'none', got {text!r}") from None


def _run(args):
    import warnings

    from meshlines import Mesh, SurfaceCurve
    from meshlines.initial_curves import HairpinWarning, dijkstra_curve

    from .lawonn2014 import smooth_curve

    path = _check_file(args.mesh)
    mesh = Mesh.from_file(path, weld=_weld(args))
    if args.vertices is not None:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", HairpinWarning)
            curve = dijkstra_curve(
                mesh,
                _parse_numbers(args.vertices, name="--vertices", kind=int),
                closed=args.closed,
                hairpins=args.hairpins,
            )
        for w in caught:
            echo("note: " + str(w.message).replace("pass hairpins='keep'", "pass --hairpins keep"), err=True)
    else:
        if args.closed:
            raise CLIError("--closed applies to --vertices only; a JSON curve records whether it is closed")
        curve = SurfaceCurve.from_json(mesh, _check_file(args.curve))
    params = dict(t=args.t, tau=args.tau, iterations=args.iterations, rings=args.rings)
    if args.pin_picks:
        if curve.picks is None:
            raise CLIError(
                "--pin-picks: the curve has no picks (use --vertices, or a curve JSON with 'picks')"
            )
        params["pinned"] = "picks"
    if args.damping is not None:
        params["damping"] = args.damping
    for name in _OPTIONS:
        if getattr(args, name) is not None:
            params[name] = getattr(args, name)
    res = smooth_curve(mesh, curve, **params)
    summary = {
        "mesh": str(path),
        "points_before": len(curve),
        "points_after": len(res.curve),
        "K0": res.K0,
        "K": res.K,
        "ratio": res.ratio,
        "reason": res.reason,
        "iterations": res.iterations,
        "length_before": curve.length,
        "length_after": res.curve.length,
        "seconds": res.seconds,
        "params": res.params,
    }
    gap = res.geodesic_gap if args.t == 0 else None  # computed once: a pass over the curve
    if gap is not None:
        summary["geodesic_gap"] = gap.gap
    if args.out:
        res.curve.to_json(args.out, method="lawonn2014", **{k: v for k, v in summary.items() if k != "mesh"})
    if args.vtk:
        res.curve.to_vtk(args.vtk)
    if args.history:
        with open(args.history, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(res.history[0]))
            w.writeheader()
            w.writerows(res.history)
    if args.json:
        echo(dumps(summary))
        return 0
    echo(
        f"smoothed             {len(curve)} -> {len(res.curve)} points on {path}",
        f"total curvature K    {_fmt(res.K0)} -> {_fmt(res.K)} rad  (K/K0 = {_fmt(res.ratio)}, t = {args.t})",
        f"length               {_fmt(curve.length)} -> {_fmt(res.curve.length)}",
        f"stopped              {res.reason} after {res.iterations} iterations ({_fmt(res.seconds)} s)",
    )
    if gap is not None:
        echo(
            f"geodesic gap         {_fmt(gap.gap)} rad ("
            + (
                "certified locally shortest"
                if gap.certified
                else f"not a geodesic; worst at point {gap.worst}"
            )
            + ")"
        )
    for f in (args.out, args.vtk, args.history):
        if f:
            echo(f"wrote                {f}")
    return 0


register_subcommand(
    "smooth",
    "smooth a surface curve (Lawonn et al. 2014)",
    _add_arguments,
    _run,
    description=(
        "Smooth an initial surface curve by reducing its discrete geodesic curvature towards t times the\n"
        "initial curvature, within the allowable region (k-ring radius) and the tolerance tau."
    ),
    epilog=(
        "examples:\n  meshlines smooth cow.off --vertices 10,200,900 -t 0.1 -n 20 --out smooth.json\n"
        "  meshlines smooth cow.off --curve smooth.json -t 0 -n 100 --vtk geodesic.vtk"
    ),
)


# ----------------------------------------------------------------------------------------------------
# meshlines lines


def _parse_params(items):
    from meshlines.registry import _parse_value

    out = {}
    for item in items or []:
        if "=" not in item:
            raise CLIError(f"--param: expected k=v, got {item!r}")
        k, v = item.split("=", 1)
        if "," in v:
            out[k.strip()] = [_parse_value(x.strip()) for x in v.split(",")]
        else:
            out[k.strip()] = _parse_value(v.strip())
    return out


# "-0.4,0.3,-1" is a value, not an option: argparse only takes single negative numbers for values
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_NEGATIVE_LIST = rf"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?:[,\s]+{_NUMBER})*$"


class _ListLineMethods(argparse.Action):
    """``--list``: print the registered feature-line methods and exit (no mesh needed)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from meshlines import registry

        rows = []
        for name in registry.available("lines"):
            e = registry.get(name)
            kind = "view-dependent" if {"view", "camera"} & set(getattr(e, "defaults", {}) or {}) else ""
            rows.append(f"  {name:<24s} {kind:<15s} {(e.description or '').strip()}")
        sys.stdout.write("feature-line methods (--method NAME; parameters with --param K=V):\n")
        sys.stdout.write("\n".join(rows) + "\n")
        parser.exit(0)


def _add_lines_arguments(p):
    import re

    p._negative_number_matcher = re.compile(_NEGATIVE_LIST)  # accept --view -0.4,0.3,-1
    _add_mesh_argument(p)
    p.add_argument(
        "--list", action=_ListLineMethods, help="list the registered feature-line methods and exit"
    )
    p.add_argument("--method", required=True, help="a registered feature-line method (see --list)")
    p.add_argument(
        "--param",
        action="append",
        metavar="K=V",
        help="method parameter (repeatable), e.g. --param threshold=2 or --param view=0,0,1",
    )
    p.add_argument("--out", metavar="LINES.json", help="write the line set as JSON")
    p.add_argument("--vtk", metavar="LINES.vtk", help="write the lines as a legacy VTK file")
    p.add_argument("--obj", metavar="LINES.obj", help="write the lines as OBJ polylines")
    p.add_argument(
        "--view",
        metavar="X,Y,Z",
        default="0.3,0.2,1",
        help="direction towards the camera, which is fitted to the mesh (perspective, 30 degrees): the view of "
        "view-dependent methods (unless --param view/camera is given) and of --svg/--png (default 0.3,0.2,1; "
        "negative components are fine: --view -0.4,0.3,-1)",
    )
    p.add_argument("--size", metavar="W,H", default="800,800", help="drawing size in pixels (800,800)")
    p.add_argument("--svg", metavar="LINES.svg", help="write a vector line drawing, hidden lines removed")
    p.add_argument(
        "--png", metavar="LINES.png", help="draw the lines over the shaded mesh off-screen (needs pyvista)"
    )
    p.add_argument(
        "--hidden",
        choices=("remove", "dashed", "keep"),
        default="remove",
        help="hidden lines in --svg/--png: removed (default), dashed or kept",
    )
    p.add_argument("--with-contours", action="store_true", help="also draw the contours in --svg/--png")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def _run_lines(args):
    from meshlines import Mesh, registry

    names = registry.available("lines")
    if args.method not in names:
        raise CLIError(
            f"--method: unknown feature-line method {args.method!r}; available: {', '.join(names)}"
        )
    path = _check_file(args.mesh)
    mesh = Mesh.from_file(path, weld=_weld(args))
    from meshlines.camera import Camera, entry_keywords

    entry = registry.get(args.method)
    given = _parse_params(args.param)
    w, h = _parse_numbers(args.size, name="--size", count=2, kind=int)
    view = _parse_numbers(args.view, name="--view", count=3)
    camera = Camera.fit(mesh.V[mesh.is_referenced], direction=view, width=w, height=h)
    explicit = set(given)
    if not {"view", "camera"} & explicit:
        given = {**entry_keywords(entry, camera), **given}
    params = entry.check_params(given)
    skip, reason = entry.skip(mesh=mesh)
    if skip:
        raise CLIError(f"{args.method}: {reason}")
    lines = entry.run(mesh, **params)
    polylines = lines.polylines()
    shown = dict(params)
    if "view" in shown and shown.get("camera") is not None and "view" not in explicit:
        shown["view"] = None  # the eye position was used; the entry's default view was not
    summary = {
        "mesh": str(path),
        "method": args.method,
        "params": shown,
        "view": [-float(x) for x in camera.forward]
        if "view" not in explicit and "camera" not in explicit
        else None,
        "camera": camera.to_dict(),
        "segments": len(lines),
        "polylines": len(polylines),
    }
    if args.out:
        lines.to_json(args.out)
    if args.vtk:
        lines.to_vtk(args.vtk)
    if args.obj:
        lines.to_obj(args.obj)
    if args.svg or args.png:
        from meshlines.reports.drawings import drawing_png, drawing_svg

        extra = {"contours": True} if args.with_contours else {}
        if args.svg:
            title = f"{args.method} on {path.name}"
            drawing_svg(mesh, [lines], camera, args.svg, hidden=args.hidden, title=title, **extra)
        if args.png:
            drawing_png(mesh, [lines], camera, args.png, hidden=args.hidden, **extra)
    if args.json:
        echo(dumps(summary, default=str))
        return 0
    echo(
        f"lines                {args.method} on {path}",
        f"segments             {len(lines)} in {len(polylines)} polylines",
    )
    for f in (args.out, args.vtk, args.obj, args.svg, args.png):
        if f:
            echo(f"wrote                {f}")
    return 0


register_subcommand(
    "lines",
    "extract feature lines (contours, creases, ridges and valleys, demarcating curves, plugins)",
    _add_lines_arguments,
    _run_lines,
    description=(
        "Extract the feature lines of a mesh with a registered method and write them as JSON/VTK/OBJ, or\n"
        "draw them for a camera (SVG vector drawing or PNG over the shaded mesh, hidden lines removed)."
    ),
    epilog=(
        "examples:\n  meshlines lines fandisk.off --method crease_lines --param angle=40 --out creases.json\n"
        "  meshlines lines bunny.off --method ridges_valleys --out ridges.json --vtk ridges.vtk\n"
        "  meshlines lines bunny.off --method suggestive_contours --view 0.3,0.2,1 --with-contours --svg sc.svg"
    ),
)
