"""No code execution from data in the package source: no ``eval``/``exec``, no unpickling of user data.

Every folder that installs as part of ``meshlines`` (read from ``pyproject.toml``) is parsed with ``ast`` and
searched for calls that turn data into code: ``eval``, ``exec``, ``compile``, ``pickle``/``marshal``
loading (also through ``from pickle import loads``), ``shelve``, ``yaml.load``, ``numpy.load`` with
``allow_pickle=True``, ``os.system`` and ``subprocess`` with ``shell=True``. The few legitimate uses are
listed in ``ALLOWED`` with the reason; an entry that no longer matches anything fails too, so the list stays
true.
"""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# (path relative to the repository, call as written, reason)
ALLOWED = {
    ("studies/_subprocess_trial.py", "pickle.load"): (
        "reads the trial spec that studies/executors.py pipes into this child interpreter it started itself "
        "(the Dask timeout path); no file or network data reaches it"
    ),
    ("studies/_subprocess_trial.py", "pickle.loads"): (
        "the same specs, framed by a length, when the child serves trial after trial (--loop)"
    ),
    ("studies/executors.py", "pickle.loads"): (
        "reads the outcome record printed by that child interpreter (studies/_subprocess_trial.py), over a "
        "pipe between two processes of the same run"
    ),
}

_CALLS = {"eval", "exec", "compile", "__import__"}
_MODULE_CALLS = {
    "pickle": {"load", "loads", "Unpickler"},
    "cPickle": {"load", "loads", "Unpickler"},
    "dill": {"load", "loads"},
    "marshal": {"load", "loads"},
    "shelve": {"open"},
    "yaml": {"load", "unsafe_load", "full_load"},
    "os": {"system", "popen"},
}


def package_folders():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    dirs = cfg["tool"]["setuptools"]["package-dir"].values()
    return sorted({ROOT / d for d in dirs})


def _dotted(node):
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return None


def unsafe_calls(path):
    """``[(line, call text)]`` of the flagged calls in one file."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    aliases = {}  # local name -> "module.function" for `from pickle import loads as x`
    modules = {}  # local name -> module for `import pickle as p`
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module in _MODULE_CALLS:
            for a in node.names:
                if a.name in _MODULE_CALLS[node.module]:
                    aliases[a.asname or a.name] = f"{node.module}.{a.name}"
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name in _MODULE_CALLS:
                    modules[a.asname or a.name] = a.name
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        name = _dotted(node.func)
        flagged = None
        if name in _CALLS:
            flagged = name
        elif name in aliases:
            flagged = aliases[name]
        elif name and "." in name:
            head, _, attr = name.rpartition(".")
            mod = modules.get(head, head)
            if attr in _MODULE_CALLS.get(mod, ()):
                if not (mod == "yaml" and attr == "load" and _safe_yaml(node)):
                    flagged = f"{mod}.{attr}"
        for kw in node.keywords:
            if kw.arg in ("shell", "allow_pickle") and isinstance(kw.value, ast.Constant) and kw.value.value:
                flagged = f"{name}({kw.arg}=True)"
        if flagged:
            out.append((node.lineno, flagged))
    return out


def _safe_yaml(call):
    return any(kw.arg == "Loader" and "Safe" in (_dotted(kw.value) or "") for kw in call.keywords)


def test_the_scan_sees_the_package_folders():
    folders = package_folders()
    names = {f.name for f in folders}
    assert {"meshlines", "methods", "baselines", "studies", "reports"} <= names
    assert sum(len(list(f.rglob("*.py"))) for f in folders) > 40


def test_the_scanner_flags_what_it_should(tmp_path):
    src = tmp_path / "bad.py"
    src.write_text(
        "import pickle as p\nfrom marshal import loads\nimport subprocess, numpy as np, yaml\n"
        "eval('1')\nexec('x = 1')\np.load(open('f', 'rb'))\nloads(b'')\n"
        "subprocess.run('ls', shell=True)\nnp.load('a.npy', allow_pickle=True)\n"
        "yaml.load('a')\nyaml.load('a', Loader=yaml.SafeLoader)\n'eval(not a call)'\n",
        encoding="utf-8",
    )
    got = [c for _, c in unsafe_calls(src)]
    assert got.count("eval") == 1 and "exec" in got and "pickle.load" in got and "marshal.loads" in got
    assert "subprocess.run(shell=True)" in got and "np.load(allow_pickle=True)" in got
    assert got.count("yaml.load") == 1


def test_no_code_execution_from_data_in_package_source():
    found, used = [], set()
    for folder in package_folders():
        for path in sorted(folder.rglob("*.py")):
            rel = path.relative_to(ROOT).as_posix()
            for line, call in unsafe_calls(path):
                if (rel, call) in ALLOWED:
                    used.add((rel, call))
                else:
                    found.append(f"{rel}:{line}: {call}")
    assert not found, "calls that can execute data as code:\n" + "\n".join(found)
    stale = sorted(set(ALLOWED) - used)
    assert not stale, f"ALLOWED entries that match nothing any more (remove them): {stale}"
