"""Doc-test of README.md and of the example scripts: every command and code block runs as written.

Every line of a ``bash`` block of the README is a command, and every ``python`` block a script. They run in
README order in one scratch folder laid out like a checkout beside the shared folder (``work/`` with
``../shared/meshes`` next to it), so relative paths such as ``../shared/meshes/cow.off`` and the files one
command writes for the next (``initial.json``, ``drawn/``) behave as they do for a reader in the repository
root. A command passes when it exits with status 0 (and, where listed in ``OUTPUTS``, writes what the
README says it writes).

Nothing is left out silently:

* ``REPLACED`` lists the commands that do not run as written, each with the command run instead and why
  (they take minutes, open a window, or are this test suite itself). A README change that removes such a
  command makes its entry stale, which fails ``test_replacements_are_current``.
* Commands and blocks that use the real meshes skip, with a reason naming the folder, when the meshes are
  absent (``MESHLINES_SHARED_MESHES`` names another folder; default ``../shared/meshes`` beside the
  checkout).
"""

import os
import re
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
EXAMPLES = sorted((ROOT / "examples").rglob("*.py"))
MESHES = Path(os.environ.get("MESHLINES_SHARED_MESHES", ROOT.parent / "shared" / "meshes"))
MESH_NAMES = ("cow.off", "bunny.off", "fandisk.off", "aneurysm.obj")
TIMEOUT = 900

# A reduced copy of the built-in `feature-lines-quick` study (its metrics and generators, three methods on
# the clean sphere) for the README's "about a minute" command.
TINY_LINES = "feature-lines-tiny"

# README command -> (command run instead, why). Keys are the commands exactly as the README writes them
# (without the trailing comment).
REPLACED = {
    "make demo": (
        "meshlines demo --out out/demo",
        "the install step of `make` is the environment this test runs in; the rest of the target is this "
        "command (Makefile: `meshlines demo --out $(DEMO_OUT)`)",
    ),
    "make test": ("make -n -C {root} test", "the test suite itself: only checked that the target exists"),
    "meshlines draw ../shared/meshes/aneurysm.obj": (
        "meshlines draw ../shared/meshes/aneurysm.obj --vertices 673,244,57,159,531,996,1152,1078 --closed "
        "--no-window --out drawn-window/",
        "opens an interactive window; run headless with picks instead (the window's logic, DrawController, "
        "has its own tests)",
    ),
    "meshlines study run feature-lines-quick --workers 2 && meshlines report feature-lines-quick": (
        f"meshlines study run {TINY_LINES}.toml --workers 2 && meshlines report {TINY_LINES}",
        "about two minutes on 2 cores; the same study definition reduced to three methods on one surface",
    ),
    "meshlines study run table1 --workers 2": (
        "meshlines study run table1-demo --workers 2 --store out/demo/table1-demo.sqlite",
        "750 runs, minutes on 2 cores; instead the same 15 rows with 3 instead of 50 surfaces each, in the "
        "store `make demo` filled above (so its finished trials are not run twice)",
    ),
    "meshlines report table1": (
        "meshlines report out/demo/table1-demo.sqlite -o results/table1-demo-report --no-replay",
        "the report of the reduced table1 run above; `make demo` has already rendered this store's curves "
        "(the replay), so this one skips them",
    ),
    "python -m sphinx -W -b html docs docs/_build/html": (
        "python -c 'import sphinx, numpydoc, sphinx_gallery, myst_parser'",
        "the same build runs in tests/test_docs_build.py, on a copy of docs/ so that nothing is written "
        "into the checkout; here only the tools are checked",
    ),
}

# README command (a regular expression matching the whole command) -> files it must write, relative to the
# working folder, as the README says.
OUTPUTS = {
    r"make demo": ["out/demo/report/index.html", "out/demo/report/report.md", "out/demo/report/tables"],
    r"meshlines curve \S+ --vertices [\d,]+ --out initial\.json": ["initial.json"],
    r"meshlines cut \S+ drawn/curve_smoothed\.json --out sac\.ply vessel\.ply": ["sac.ply", "vessel.ply"],
    r"meshlines report table1": ["results/table1-demo-report/index.html"],
}


def _outputs(cmd):
    return [rel for pattern, rels in OUTPUTS.items() if re.fullmatch(pattern, cmd) for rel in rels]


def _blocks():
    """(kind, first line number, text) of every fenced code block of the README."""
    blocks, kind, start, lines = [], None, 0, []
    for no, line in enumerate(README.read_text(encoding="utf-8").splitlines(), 1):
        m = re.match(r"^```(\w*)\s*$", line)
        if m and kind is None:
            kind, start, lines = m.group(1) or "text", no + 1, []
        elif line.startswith("```") and kind is not None:
            blocks.append((kind, start, "\n".join(lines)))
            kind = None
        elif kind is not None:
            lines.append(line)
    assert kind is None, "unterminated code block in README.md"
    return blocks


def _strip_comment(line):
    """The command without its trailing comment (a '#' after whitespace, outside quotes)."""
    out, quote = [], None
    for i, ch in enumerate(line):
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1].isspace()):
            break
        out.append(ch)
    return "".join(out).strip()


def _continues(code):
    """Whether a python block continues the previous one: it does not start with an import."""
    first = next((ln for ln in code.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    return not first.startswith(("import ", "from "))


def _steps():
    """README steps in order: ('bash', line, command) for each command, ('python', line, code) per block.

    A python block that does not start with an import continues the previous python block (it uses its
    names, as a reader typing them into one session would), so it runs after that block's code.
    """
    steps, session = [], ""
    for kind, start, text in _blocks():
        if kind == "bash":
            for k, line in enumerate(text.splitlines()):
                cmd = _strip_comment(line)
                if cmd:
                    steps.append(("bash", start + k, cmd))
        elif kind == "python":
            session = (session + "\n\n" + text) if session and _continues(text) else text
            steps.append(("python", start, session))
        else:
            raise AssertionError(f"README.md line {start}: code block of unknown kind {kind!r}")
    return steps


STEPS = _steps()


def _label(kind, line, text):
    """A short test id: the command, or the first line of the python block."""
    return (text if kind == "bash" else README.read_text(encoding="utf-8").splitlines()[line - 1])[:40]


def _needed_meshes(text, workdir=None):
    """Shared mesh files a command or block uses: named in it, or named by a study it runs."""
    names = {name for name in MESH_NAMES if re.search(rf"(?<![\w.-]){re.escape(name)}", text)}
    for study in re.findall(r"meshlines study run (\S+)", text):
        names |= _study_meshes(study, workdir)
    return sorted(names)


def _study_meshes(study, workdir=None):
    """The real meshes a study's datasets name (``mesh = "cow"``, ``surface = "aneurysm"``)."""
    import meshlines.studies
    from meshlines.datasets_gen import real_mesh_catalogue

    path = Path(study) if study.endswith(".toml") else None
    if path is not None and workdir is not None:
        path = workdir / path
    if path is None:
        path = Path(meshlines.studies.__file__).parent / "configs" / f"{study}.toml"
    text = path.read_text(encoding="utf-8") if path.is_file() else ""
    return {m.file for m in real_mesh_catalogue() if re.search(rf"=\s*\"{re.escape(m.name)}\"", text)}


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A scratch checkout layout: base/work is the working folder, base/shared/meshes the real meshes."""
    base = tmp_path_factory.mktemp("readme")
    work = base / "work"
    work.mkdir()
    if MESHES.is_dir():
        (base / "shared").mkdir()
        (base / "shared" / "meshes").symlink_to(MESHES.resolve(), target_is_directory=True)
    _write_tiny_lines_study(work / f"{TINY_LINES}.toml")
    return work


def _toml_value(v):
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def _write_tiny_lines_study(path):
    import meshlines.studies

    quick = tomllib.loads(
        (Path(meshlines.studies.__file__).parent / "configs" / "feature-lines-quick.toml").read_text()
    )
    analytic = next(d for d in quick["datasets"] if d["id"] == "analytic")
    tiny = {
        "name": TINY_LINES,
        "description": "README doc-test: feature-lines-quick reduced to three methods on the clean sphere",
        "seed": quick["seed"],
        "repetitions": 1,
        "timeout": quick.get("timeout", 600),
        "metrics": quick["metrics"],
        "methods": ["contours", "ridges_valleys", "suggestive_contours"],
    }
    ds = dict(analytic, grid={"surface": ["sphere"], "noise": [0.0]})
    text = "".join(f"{k} = {_toml_value(v)}\n" for k, v in tiny.items())
    text += "\n[[datasets]]\n" + "".join(f"{k} = {_toml_value(v)}\n" for k, v in ds.items())
    path.write_text(text, encoding="utf-8")


def _env():
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env.setdefault("MPLBACKEND", "Agg")
    env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    env.pop("MESHLINES_SHARED_MESHES", None)  # the commands find ../shared/meshes as a reader's would
    return env


def _skip_without_meshes(text, workdir=None):
    missing = [n for n in _needed_meshes(text, workdir) if not (MESHES / n).is_file()]
    if missing:
        pytest.skip(f"needs the real meshes {missing} in {MESHES} (set MESHLINES_SHARED_MESHES)")


def _run(cmd, cwd, what):
    proc = subprocess.run(
        ["bash", "-e", "-o", "pipefail", "-c", cmd],
        cwd=cwd,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0, (
        f"{what} exited with {proc.returncode}:\n$ {cmd}\n{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}"
    )
    return proc


@pytest.mark.slow
@pytest.mark.parametrize(
    "kind,line,text", STEPS, ids=[f"L{line}:{_label(kind, line, text)}" for kind, line, text in STEPS]
)
def test_readme_step(kind, line, text, workdir):
    if kind == "python":
        _skip_without_meshes(text)
        script = workdir / f"readme_block_{line}.py"
        script.write_text(text + "\n", encoding="utf-8")
        _run(f"{shlex.quote(sys.executable)} {shlex.quote(script.name)}", workdir, f"README.md line {line}")
        return
    cmd = text
    if cmd in REPLACED:
        cmd = REPLACED[cmd][0].format(root=shlex.quote(str(ROOT)))
    _skip_without_meshes(text + " " + cmd, workdir)
    _run(cmd, workdir, f"README.md line {line}")
    for rel in _outputs(text):
        assert (workdir / rel).exists(), f"README.md line {line}: {text!r} did not write {rel}"


def test_replacements_are_current():
    commands = {text for kind, _, text in STEPS if kind == "bash"}
    assert set(REPLACED) <= commands, f"stale REPLACED entries: {sorted(set(REPLACED) - commands)}"
    stale = [p for p in OUTPUTS if not any(re.fullmatch(p, c) for c in commands)]
    assert not stale, f"OUTPUTS entries that match no README command: {stale}"
    assert all(why for _, why in REPLACED.values())


def test_readme_parsing():
    assert any(kind == "python" for kind, _, _ in STEPS) and len(STEPS) > 15
    assert _strip_comment("meshlines report table1   # results/x -> y") == "meshlines report table1"
    assert _strip_comment("echo '# not a comment' # a comment") == "echo '# not a comment'"
    assert _needed_meshes("meshlines gallery ../shared/meshes/cow.off x.json") == ["cow.off"]
    assert _needed_meshes("mycow.off") == []
    assert _continues("geo = solver.smooth(curve)") and not _continues("# x\nfrom meshlines import Mesh")
    assert {"cow.off", "fandisk.off"} <= set(_needed_meshes("meshlines study run geodesic --workers 2"))
    assert _needed_meshes("meshlines study run table1-demo --workers 2") == []


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_script(script, tmp_path):
    """Each example runs as a script; one that draws a figure saves it to the path given as its argument."""
    source = script.read_text(encoding="utf-8")
    figure = tmp_path / "figure.png"
    _run(f"{shlex.quote(sys.executable)} {shlex.quote(str(script))} {figure}", tmp_path, script.name)
    if "savefig" in source:
        assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{script.name} did not save its figure"
