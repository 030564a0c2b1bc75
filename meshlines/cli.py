"""The ``meshlines`` command line: one entry point with subcommands (convention 15).

Built-in subcommands:

* ``meshlines info MESH [--json]``: counts, topology and edge-length statistics of a mesh file;
* ``meshlines curve MESH --vertices i,j,k [--closed]`` or ``--plane ox,oy,oz,nx,ny,nz``: build an initial
  surface curve, print its size, length and total geodesic curvature, and write it as JSON and/or VTK.

Other modules add subcommands (``smooth``, ``lines``, ``study``, ``report``, ``demo`` ...) with
:func:`register_subcommand`, called when the module is imported. The built-in ones are listed in
:data:`LAZY_SUBCOMMANDS` with their one-line help, so ``meshlines --help`` and ``meshlines info`` start
without importing them: :func:`main` imports only the module of the command it runs. Modules listed in
:data:`EXTENSION_MODULES` (e.g. a plugin's) are imported whenever the parser is built; import errors are
not hidden. A subcommand's ``run(args)`` returns an exit status (``None`` means 0) and reports bad input by
raising :class:`CLIError` (or ``ValueError``/``OSError``): :func:`main` turns those into a single line
``meshlines: error: ...`` on stderr and the exit status of :data:`EXIT_STATUS`, without a traceback
(``--traceback`` shows it).

Conventions every subcommand gets from the parser: ``-o`` is short for ``--out``; ``-q/--quiet`` and
``-v/--verbose`` are accepted before or after the command (:func:`verbosity`); ``--json`` output is strict
JSON (``null`` for NaN, :func:`meshlines._json.dumps`).

This is the only module of the package that prints; subcommands defined elsewhere write through :func:`echo`
(and :func:`note` for progress and notes, silenced by ``-q``).
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

from ._json import dumps

__all__ = [
    "main",
    "build_parser",
    "register_subcommand",
    "Subcommand",
    "SUBCOMMANDS",
    "LAZY_SUBCOMMANDS",
    "EXTENSION_MODULES",
    "EXIT_STATUS",
    "CLIError",
    "echo",
    "note",
    "verbosity",
    "trial_exit_status",
]

#: Exit status on success; for the commands that run trials (``study run``, ``demo``): every planned trial
#: ran and is stored as ok.
EXIT_OK = 0
#: Exit status when the command failed while working: a missing optional dependency, an I/O error, an
#: internal error.
EXIT_ERROR = 1
#: Exit status for a usage error or invalid input: an unknown command or option, a bad value, a file that
#: does not exist, an invalid mesh or curve (argparse uses the same status for its usage errors).
EXIT_USAGE = 2
#: Exit status when some planned trials failed or timed out (``study run``, ``demo``).
EXIT_TRIALS_FAILED = 3
#: Exit status when no planned trial failed but some were skipped (e.g. the real meshes were not found);
#: they run again by themselves on the next ``study run``.
EXIT_TRIALS_SKIPPED = 4
#: Exit status after Ctrl-C (128 + SIGINT, the shell convention).
EXIT_INTERRUPTED = 130
#: Exit status when an optional dependency is missing (kept for compatibility: the same as EXIT_ERROR).
EXIT_MISSING_DEPENDENCY = EXIT_ERROR

#: Every exit status with its meaning, as ``meshlines --help`` lists them.
EXIT_STATUS: dict[int, str] = {
    EXIT_OK: "success; 'study run' and 'demo': every planned trial ran ok",
    EXIT_ERROR: "the command failed while working (missing optional dependency, I/O error, internal error)",
    EXIT_USAGE: "usage error or invalid input (unknown option, bad value, missing file, invalid mesh)",
    EXIT_TRIALS_FAILED: "'study run', 'demo': some planned trials failed or timed out",
    EXIT_TRIALS_SKIPPED: "'study run', 'demo': none failed, but some were skipped (e.g. real meshes not "
    "found); they rerun by themselves next time",
    EXIT_INTERRUPTED: "interrupted (Ctrl-C)",
}

#: Built-in subcommands defined in other modules: name -> (module, one-line help). The module is imported
#: only when its command runs, or by :func:`build_parser` without ``lazy``; the help text here must match the
#: registration (a test checks it).
LAZY_SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "smooth": ("meshlines.methods._cli", "smooth a surface curve (Lawonn et al. 2014)"),
    "lines": (
        "meshlines.methods._cli",
        "extract feature lines (contours, creases, ridges and valleys, demarcating curves, plugins)",
    ),
    "report": (
        "meshlines.reports._commands",
        "write a report (HTML, Markdown, CSV/LaTeX tables, figures) from a study's results",
    ),
    "demo": (
        "meshlines.reports._commands",
        "run a small Table 1 study on built-in data and write its report",
    ),
    "study": (
        "meshlines.reports._commands",
        "run declarative studies (datasets x methods x repetitions) into a results store",
    ),
    "draw": (
        "meshlines.reports._draw_commands",
        "draw an initial curve by clicking vertices and smooth it interactively (pyvista window)",
    ),
    "cut": (
        "meshlines.reports._draw_commands",
        "split a mesh along a closed (or boundary-to-boundary) curve into two meshes",
    ),
    "gallery": (
        "meshlines.reports._draw_commands",
        "smooth one curve over a grid of t and iteration counts and render the overview gallery",
    ),
}

#: Modules imported by :func:`build_parser` so that they can register their subcommands (e.g. a plugin's).
EXTENSION_MODULES: list[str] = []

_VERBOSITY = 0


class CLIError(Exception):
    """Bad command-line input; :func:`main` prints the message as one line and exits with status 2."""


@dataclass(frozen=True)
class Subcommand:
    """A registered subcommand.

    Attributes
    ----------
    name : str
        The word after ``meshlines``.
    help : str
        One line shown in ``meshlines --help``.
    add_arguments : callable
        ``add_arguments(parser)`` adds the subcommand's arguments to its ``argparse`` sub-parser.
    run : callable
        ``run(args) -> int or None`` executes it with the parsed ``argparse.Namespace``.
    description : str or None
        Longer text for ``meshlines NAME --help`` (defaults to ``help``).
    epilog : str or None
        Text after the argument list, e.g. examples.
    """

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int | None]
    description: str | None = None
    epilog: str | None = None


#: Registered subcommands by name, in registration order.
SUBCOMMANDS: dict[str, Subcommand] = {}


def register_subcommand(
    name: str,
    help: str,
    add_arguments: Callable[[argparse.ArgumentParser], None],
    run: Callable[[argparse.Namespace], int | None],
    *,
    description: str | None = None,
    epilog: str | None = None,
    replace: bool = False,
) -> Subcommand:
    """Register a subcommand ``meshlines NAME``.

    Parameters
    ----------
    name : str
        Subcommand name: lower-case letters, digits and ``-``.
    help : str
        One-line summary for ``meshlines --help``.
    add_arguments : callable
        ``add_arguments(parser)``, given the sub-parser. An option ``--out`` gets the short form ``-o``;
        ``-q/--quiet`` and ``-v/--verbose`` are added by the parser (read them with :func:`verbosity`).
    run : callable
        ``run(args) -> int or None``.
    description, epilog : str, optional
        Extra text for ``meshlines NAME --help``.
    replace : bool, optional
        Allow replacing an existing registration (default ``False``: a second registration of the same
        name raises ``ValueError``).

    Returns
    -------
    Subcommand

    Examples
    --------
    >>> def add(p):
    ...     p.add_argument("word")
    >>> def run(args):
    ...     echo(args.word.upper())
    >>> _ = register_subcommand("shout", "print a word in capitals", add, run)
    >>> main(["shout", "hello"])
    HELLO
    0
    >>> del SUBCOMMANDS["shout"]
    """
    if not isinstance(name, str) or not name or not all(c.islower() or c.isdigit() or c == "-" for c in name):
        raise ValueError(f"name: subcommand names use lower-case letters, digits and '-', got {name!r}")
    if not callable(add_arguments) or not callable(run):
        raise TypeError(f"{name}: add_arguments and run must be callables")
    if name in SUBCOMMANDS and not replace:
        raise ValueError(f"name: subcommand {name!r} is already registered")
    cmd = Subcommand(name, help, add_arguments, run, description, epilog)
    SUBCOMMANDS[name] = cmd
    return cmd


def echo(*lines: object, err: bool = False) -> None:
    """Print ``lines`` to stdout (or stderr with ``err=True``); the one output channel for subcommands."""
    stream = sys.stderr if err else sys.stdout
    for line in lines:
        print(line, file=stream)


def note(*lines: object) -> None:
    """Print progress or notes to stderr, unless ``-q`` was given (results go through :func:`echo`)."""
    if _VERBOSITY >= 0:
        echo(*lines, err=True)


def verbosity() -> int:
    """The verbosity of the running command: 0 by default, -1 per ``-q``, +1 per ``-v``."""
    return _VERBOSITY


def trial_exit_status(failed: int, skipped: int) -> int:
    """The exit status of a command that ran trials: :data:`EXIT_TRIALS_FAILED` when ``failed`` planned
    trials (failed, timed out or not run) exist, else :data:`EXIT_TRIALS_SKIPPED` when ``skipped`` do, else 0.

    Examples
    --------
    >>> trial_exit_status(0, 0), trial_exit_status(2, 5), trial_exit_status(0, 1)
    (0, 3, 4)
    """
    if failed:
        return EXIT_TRIALS_FAILED
    if skipped:
        return EXIT_TRIALS_SKIPPED
    return EXIT_OK


# ------------------------------------------------------------------------------------------------------------
# the parser


class _Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose usage errors are one line ``meshlines: error: ...`` (exit status 2), which
    accepts ``-q/--quiet`` and ``-v/--verbose`` in every (sub)parser and gives ``--out`` the short ``-o``."""

    #: Marks parsers that add the global options themselves (subcommands need not add ``--quiet``).
    adds_global_options = True

    def __init__(self, *args: Any, top_level: bool = False, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        default = 0 if top_level else argparse.SUPPRESS  # a sub-parser must not reset the top level's count
        self.add_argument(
            "-q", "--quiet", action="count", default=default, help="less output: no progress or notes"
        )
        self.add_argument(
            "-v", "--verbose", action="count", default=default, help="more output (one line per trial)"
        )

    def add_argument(self, *args: Any, **kwargs: Any) -> argparse.Action:
        if "--out" in args and "-o" not in args and "-o" not in self._option_string_actions:
            args = ("-o", *args)
        return super().add_argument(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        hint = f" (see '{self.prog} --help')"
        self.exit(EXIT_USAGE, f"meshlines: error: {message}{hint}\n")


def _exit_status_text() -> str:
    return "exit status:\n" + "\n".join(f"  {code:<3d} {text}" for code, text in EXIT_STATUS.items())


def _command_order() -> list[str]:
    builtin = ["info", "curve", *LAZY_SUBCOMMANDS]
    return builtin + [n for n in SUBCOMMANDS if n not in builtin]


def build_parser(*, lazy: bool = False, command: str | None = None) -> argparse.ArgumentParser:
    """The ``argparse`` parser with every subcommand.

    Parameters
    ----------
    lazy : bool, optional
        Import only the module of ``command`` among :data:`LAZY_SUBCOMMANDS`; the others appear in the
        help with their one-line summary but take no arguments (default ``False``: import them all).
    command : str, optional
        With ``lazy``: the subcommand about to run.

    Returns
    -------
    argparse.ArgumentParser
    """
    for mod in EXTENSION_MODULES:
        importlib.import_module(mod)
    for name, (mod, _help) in LAZY_SUBCOMMANDS.items():
        if name not in SUBCOMMANDS and (not lazy or name == command):
            importlib.import_module(mod)
    from . import __version__

    parser = _Parser(
        prog="meshlines",
        description="meshlines: lines on triangle meshes (curve smoothing on surfaces, feature lines).",
        epilog="Run 'meshlines COMMAND --help' for the options of a command.\n\n" + _exit_status_text(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
        top_level=True,
    )
    parser.add_argument("--version", action="version", version=f"meshlines {__version__}")
    parser.add_argument(
        "--traceback", action="store_true", help="show the full traceback of an error (for debugging)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in _command_order():
        cmd = SUBCOMMANDS.get(name)
        if cmd is None:  # a lazy command that is not about to run: listed, never parsed
            sub.add_parser(name, help=LAZY_SUBCOMMANDS[name][1])
            continue
        epilog = (cmd.epilog + "\n\n" if cmd.epilog else "") + _exit_status_text()
        p = sub.add_parser(
            cmd.name,
            help=cmd.help,
            description=cmd.description or cmd.help,
            epilog=epilog,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        cmd.add_arguments(p)
        p.set_defaults(_run=cmd.run)
    return parser


def _command_word(argv: Sequence[str]) -> str | None:
    """The subcommand in ``argv``: its first word that is not an option (the top level takes no values)."""
    return next((a for a in argv if not a.startswith("-")), None)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``) and return the exit status.

    See :data:`EXIT_STATUS`: 0 on success (for ``study run`` and ``demo``: every planned trial ok), 1 when
    the command failed while working (a missing optional dependency, an I/O error, an internal error), 2 for
    usage errors and invalid input (bad options, missing files, invalid meshes, invalid vertex ids ...), 3
    when planned trials failed or timed out, 4 when some were skipped, 130 on Ctrl-C. Errors are one line on
    stderr.
    """
    global _VERBOSITY
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(lazy=True, command=_command_word(argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version and usage errors: argparse has already printed
        return e.code if isinstance(e.code, int) else (0 if e.code is None else EXIT_USAGE)
    if not hasattr(args, "_run"):  # pragma: no cover - argparse requires the command
        parser.error("a command is required")
    previous = _VERBOSITY
    _VERBOSITY = int(getattr(args, "verbose", 0) or 0) - int(getattr(args, "quiet", 0) or 0)
    try:
        return _run(args)
    finally:
        _VERBOSITY = previous


def _run(args: argparse.Namespace) -> int:
    try:
        status = args._run(args)
    except KeyboardInterrupt:
        if args.traceback:
            raise
        echo("meshlines: interrupted", err=True)
        return EXIT_INTERRUPTED
    except (CLIError, FileNotFoundError, IsADirectoryError, ValueError) as e:
        if args.traceback:
            raise
        echo(f"meshlines: error: {_one_line(e)}", err=True)
        return EXIT_USAGE
    except (ImportError, OSError) as e:
        if args.traceback:
            raise
        echo(f"meshlines: error: {_one_line(e)}", err=True)
        return EXIT_ERROR
    except Exception as e:  # a bug: say so in one line, the traceback is one option away
        if args.traceback:
            raise
        echo(
            f"meshlines: error: {type(e).__name__}: {_one_line(e)} (an internal error; rerun with --traceback "
            "and report it)",
            err=True,
        )
        return EXIT_ERROR
    return 0 if status is None else int(status)


def _one_line(e):
    if isinstance(e, FileNotFoundError) and e.filename is not None:
        text = f"{e.filename}: no such file"
    elif isinstance(e, OSError) and e.filename is not None:
        text = f"{e.filename}: {e.strerror or e}"
    else:
        text = str(e) or type(e).__name__
    return " ".join(text.split())


# ------------------------------------------------------------------------------------------------------------
# shared argument helpers


def _add_mesh_argument(p):
    p.add_argument(
        "mesh",
        metavar="MESH",
        help="mesh file (.off, .obj, .ply, .stl, .vtk, .vtp; with meshio installed also .vtu, .glb, .msh, ...)",
    )
    p.add_argument(
        "--weld",
        choices=("auto", "yes", "no"),
        default="auto",
        help="merge vertices with equal positions: auto = only for STL triangle soups (default)",
    )


def _weld(args):
    return {"auto": None, "yes": True, "no": False}[args.weld]


def _check_file(path):
    p = Path(path)
    if not p.exists():
        if p.is_symlink():  # exists() follows links: a loop or a dangling link is not "no such file"
            raise CLIError(f"{path}: a symbolic link that loops or points to nothing")
        raise CLIError(f"{path}: no such file")
    if p.is_dir():
        raise CLIError(f"{path}: is a directory, expected a mesh file")
    return p


def _parse_numbers(text, *, name, count=None, kind=float):
    parts = [t for t in text.replace(" ", ",").split(",") if t]
    try:
        values = [kind(t) for t in parts]
    except ValueError:
        what = "integers" if kind is int else "numbers"
        raise CLIError(f"{name}: expected comma-separated {what}, got {text!r}") from None
    if count is not None and len(values) != count:
        raise CLIError(f"{name}: expected {count} comma-separated numbers, got {len(values)} in {text!r}")
    if kind is float and not all(math.isfinite(v) for v in values):
        raise CLIError(f"{name}: values must be finite, got {text!r}")
    return values


def _fmt(x):
    return f"{x:.6g}"


# ------------------------------------------------------------------------------------------------------------
# meshlines info


def _add_info_arguments(p):
    _add_mesh_argument(p)
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def _load_for_info(path, weld):
    """Load strictly; on a ``MeshError`` retry leniently and say what the strict load refused.

    Returns ``(mesh, degenerate, nonmanifold)``, the last two being the refusal messages or ``None``. Faces of
    zero area are checked first by :class:`~meshlines.Mesh`, so a mesh refused for them is tried again with
    ``allow_degenerate=True`` to find out whether it is manifold as well.
    """
    from ._validation import MeshError
    from .io import read_mesh
    from .mesh import Mesh

    try:
        return Mesh.from_file(path, weld=weld), None, None
    except MeshError as e:
        first = str(e)
    V, F = read_mesh(path, weld=weld)
    name = Path(path).name
    degenerate = None
    try:
        Mesh(V, F, name=name, allow_nonmanifold=True)
    except MeshError as e:
        degenerate = str(e)
    if degenerate is None:  # the strict load failed on a manifold check
        nonmanifold = first
    else:
        try:
            Mesh(V, F, name=name, allow_degenerate=True)
            nonmanifold = None
        except MeshError as e:
            nonmanifold = str(e)
    mesh = Mesh(V, F, name=name, allow_nonmanifold=True, allow_degenerate=True)
    return mesh, degenerate, nonmanifold


def _genus_text(genus):
    """Genus per component, compact: the list for a few components, value counts for many."""
    if len(genus) == 1:
        return str(genus[0])
    if len(genus) <= 8:
        return ", ".join(str(g) for g in genus) + "  (per component)"
    import numpy as np

    values, counts = np.unique(np.asarray(genus), return_counts=True)
    return ", ".join(f"{v} x{c}" for v, c in zip(values.tolist(), counts.tolist())) + "  (value x components)"


def _run_info(args):
    path = _check_file(args.mesh)
    mesh, degenerate, nonmanifold = _load_for_info(path, _weld(args))
    s = mesh.summary()
    s["path"] = str(path)
    s["manifold"] = nonmanifold is None
    s["nonmanifold_reason"] = nonmanifold
    s["degenerate_reason"] = degenerate
    if args.json:
        echo(dumps(s))
        return 0
    genus_text = _genus_text(s["genus"])
    lines = [
        f"mesh                 {s['path']}",
        f"manifold             {'yes' if nonmanifold is None else 'no'}",
    ]
    if nonmanifold is not None:
        lines.append(f"non-manifold: {nonmanifold}")
    if degenerate is not None:
        lines.append(f"degenerate: {degenerate}")
    if nonmanifold is not None or degenerate is not None:
        lines.append("                     (summarised with allow_nonmanifold=True, allow_degenerate=True)")
    if nonmanifold is not None:
        lines.append("                     (genus and boundary loops assume a manifold: may be meaningless)")
    lines += [
        f"vertices             {s['vertices']}  ({s['unreferenced_vertices']} unreferenced)",
        f"faces                {s['faces']}",
        f"edges                {s['edges']}",
        f"components           {s['components']}",
        f"boundary loops       {s['boundary_loops']}",
        f"genus                {genus_text}",
        f"Euler characteristic {s['euler_characteristic']}",
        "edge length          min {}  mean {}  max {}  std {}".format(
            *(_fmt(s[f"edge_length_{k}"]) for k in ("min", "mean", "max", "std"))
        ),
        f"area                 {_fmt(s['area'])}",
        "bounding box         [{}] .. [{}]".format(
            ", ".join(_fmt(x) for x in s["bbox_min"]), ", ".join(_fmt(x) for x in s["bbox_max"])
        ),
    ]
    echo(*lines)
    return 0


register_subcommand(
    "info",
    "print counts, topology and edge-length statistics of a mesh",
    _add_info_arguments,
    _run_info,
    description=(
        "Print vertex/face/edge counts, unreferenced vertices, connected components, boundary loops,\n"
        "genus per component, Euler characteristic, edge-length statistics, area and bounding box of a\n"
        "mesh file. A mesh that fails the strict checks (non-manifold, inconsistently oriented,\n"
        "degenerate) is reported as such and summarised anyway."
    ),
    epilog="examples:\n  meshlines info bunny.off\n  meshlines info brain.obj --json",
)


# ------------------------------------------------------------------------------------------------------------
# meshlines curve


def _add_curve_arguments(p):
    _add_mesh_argument(p)
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument(
        "--vertices",
        metavar="I,J,K",
        help="control vertex ids joined by Dijkstra shortest edge paths (at least 2; 3 with --closed)",
    )
    how.add_argument(
        "--plane",
        metavar="OX,OY,OZ,NX,NY,NZ",
        help="cut the mesh with the plane through point O with normal N (needs the CGAL bindings)",
    )
    p.add_argument("--closed", action="store_true", help="with --vertices: join the last vertex to the first")
    p.add_argument(
        "--seed",
        metavar="X,Y,Z",
        help="with --plane: when the plane cuts several curves, take the one closest to this point "
        "(default: the longest)",
    )
    p.add_argument("--out", metavar="CURVE.json", help="write the surface curve as JSON")
    p.add_argument("--vtk", metavar="CURVE.vtk", help="write the curve as a legacy VTK polyline")
    p.add_argument("--json", action="store_true", help="print the curve summary as one JSON object")


def _run_curve(args):
    from .geometry import total_geodesic_curvature
    from .initial_curves import dijkstra_curve, plane_cut_curve
    from .mesh import Mesh

    path = _check_file(args.mesh)
    if args.plane is not None and args.closed:
        raise CLIError("--closed applies to --vertices only; a plane cut is closed when the surface is")
    if args.seed is not None and args.plane is None:
        raise CLIError("--seed applies to --plane only")
    mesh = Mesh.from_file(path, weld=_weld(args))
    if args.vertices is not None:
        ids = _parse_numbers(args.vertices, name="--vertices", kind=int)
        curve = dijkstra_curve(mesh, ids, closed=args.closed)
        meta = {"construction": "dijkstra", "control_vertices": ids}
    else:
        vals = _parse_numbers(args.plane, name="--plane", count=6)
        seed = None if args.seed is None else _parse_numbers(args.seed, name="--seed", count=3)
        curve = plane_cut_curve(mesh, vals[:3], vals[3:], seed=seed)
        meta = {"construction": "plane", "plane_origin": vals[:3], "plane_normal": vals[3:]}
    meta["mesh"] = str(path)
    K = total_geodesic_curvature(curve)
    summary = {
        "points": len(curve),
        "kinds": curve.kind_counts(),
        "closed": curve.closed,
        "length": curve.length,
        "total_geodesic_curvature": K,
        **meta,
    }
    if args.out:
        curve.to_json(args.out, **meta)
        summary["out"] = args.out
    if args.vtk:
        curve.to_vtk(args.vtk)
        summary["vtk"] = args.vtk
    if args.json:
        echo(dumps(summary))
        return 0
    kinds = ", ".join(f"{v} {k}" for k, v in summary["kinds"].items() if v)
    lines = [
        f"curve                {meta['construction']} on {path}",
        f"points               {len(curve)}  ({kinds}){'  closed' if curve.closed else ''}",
        f"length               {_fmt(curve.length)}",
        f"total curvature K    {_fmt(K)} rad  (sum of |geodesic curvature| over "
        f"{'all' if curve.closed else 'interior'} points)",
    ]
    if args.out:
        lines.append(f"wrote                {args.out}")
    if args.vtk:
        lines.append(f"wrote                {args.vtk}")
    echo(*lines)
    return 0


register_subcommand(
    "curve",
    "build an initial surface curve (Dijkstra through vertices, or a plane cut)",
    _add_curve_arguments,
    _run_curve,
    description=(
        "Build an initial surface curve on a mesh and print its point count, length and total geodesic\n"
        "curvature K = sum |kappa_i| (docs/method.md 2.3-2.4). --vertices joins control vertices by\n"
        "shortest edge paths (Euclidean edge lengths); --plane intersects the mesh with a plane. The curve\n"
        "can be saved as JSON (readable by SurfaceCurve.from_json) and as a VTK polyline."
    ),
    epilog=(
        "examples:\n"
        "  meshlines curve cow.off --vertices 10,200,1500 --closed --out neck.json\n"
        "  meshlines curve fandisk.off --plane 2.4,15,-1.3,1,0,0 --vtk cut.vtk"
    ),
)
