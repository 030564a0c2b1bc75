"""Build and run the single-threaded C++ Rusinkiewicz reference (``rusinkiewicz.cpp`` next to this file).

Used by ``benchmarks/bench_lines.py`` (timings) and ``tests/lines/test_cpp_reference.py`` (validation against
:class:`meshlines.diffgeo.DiffGeo`). Standard library and numpy only; load it by file path (it is not part of
the installed package).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

SOURCE = Path(__file__).resolve().with_name("rusinkiewicz.cpp")
BASE_FLAGS = ("-std=c++17",)
DEFAULT_FLAGS = ("-O2",)

# the --out file: float64 per vertex, fields concatenated in this order (name, columns)
OUTPUT_FIELDS = (
    ("normals", 3),
    ("areas", 1),
    ("k1", 1),
    ("k2", 1),
    ("d1", 3),
    ("d2", 3),
    ("u", 3),
    ("v", 3),
    ("II", 3),
    ("C", 4),
)


class BuildError(RuntimeError):
    """The C++ compiler failed."""


def find_compiler():
    """``$CXX`` if set and found, else ``g++``, ``c++`` or ``clang++`` on PATH; ``None`` if there is none."""
    for name in (os.environ.get("CXX"), "g++", "c++", "clang++"):
        if name:
            path = shutil.which(name)
            if path:
                return path
    return None


def default_cache_dir():
    return (
        Path(tempfile.gettempdir()) / f"meshlines-cpp-reference-{os.getuid() if hasattr(os, 'getuid') else 0}"
    )


def build(flags=DEFAULT_FLAGS, *, compiler=None, cache_dir=None):
    """Compile ``rusinkiewicz.cpp`` with ``compiler BASE_FLAGS flags`` unless an identical build is cached.

    Returns the path of the executable (named by a hash of the source, the compiler and the flags).
    Raises ``FileNotFoundError`` if no compiler is found and :class:`BuildError` if compilation fails.
    """
    compiler = compiler or find_compiler()
    if compiler is None:
        raise FileNotFoundError("no C++ compiler found ($CXX, g++, c++, clang++)")
    cmd_flags = [*BASE_FLAGS, *flags]
    version = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout
    key = hashlib.sha256(
        SOURCE.read_bytes() + "\0".join([compiler, version, *cmd_flags]).encode()
    ).hexdigest()[:16]
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    cache.mkdir(parents=True, exist_ok=True)
    exe = cache / f"rusinkiewicz-{key}"
    if exe.exists():
        return exe
    tmp = cache / f"{exe.name}.{os.getpid()}.tmp"
    proc = subprocess.run([compiler, *cmd_flags, str(SOURCE), "-o", str(tmp)], capture_output=True, text=True)
    if proc.returncode != 0:
        tmp.unlink(missing_ok=True)
        raise BuildError(f"{compiler} {' '.join(cmd_flags)} failed:\n{proc.stderr[-3000:]}")
    os.replace(tmp, exe)  # atomic: concurrent builds of the same key end with one complete file
    return exe


def write_mesh(V, F, directory):
    """Write ``V`` (float64) and ``F`` (int32) as the raw little-endian files the program reads."""
    V = np.ascontiguousarray(V, dtype="<f8")
    F = np.asarray(F)
    if F.size and (F.min() < 0 or F.max() >= 2**31):
        raise ValueError("F: indices must lie in [0, 2**31)")
    F = np.ascontiguousarray(F, dtype="<i4")
    if V.ndim != 2 or V.shape[1] != 3 or F.ndim != 2 or F.shape[1] != 3:
        raise ValueError(f"expected V (n, 3) and F (m, 3), got {V.shape} and {F.shape}")
    d = Path(directory)
    vpath, fpath = d / "V.f64", d / "F.i32"
    V.tofile(vpath)
    F.tofile(fpath)
    return vpath, fpath


def read_results(path, n_vertices):
    """The ``--out`` file as a dict of arrays (see ``OUTPUT_FIELDS``)."""
    data = np.fromfile(path, dtype="<f8")
    total = n_vertices * sum(c for _, c in OUTPUT_FIELDS)
    if data.size != total:
        raise ValueError(f"{path}: expected {total} float64 values, found {data.size}")
    out, pos = {}, 0
    for name, cols in OUTPUT_FIELDS:
        block = data[pos : pos + n_vertices * cols]
        out[name] = block if cols == 1 else block.reshape(n_vertices, cols)
        pos += n_vertices * cols
    return out


def run(exe, V, F, *, repeats=1, normals="corrected", results=False, workdir=None, timeout=None):
    """Run the program on ``(V, F)``; returns ``(info, arrays)``.

    ``info`` is the program's JSON line (``times``, ``median``, ``phases`` ...); ``arrays`` the outputs of the
    last run (see :func:`read_results`) if ``results``, else ``None``. Raises ``RuntimeError`` with the
    program's stderr if it fails.
    """
    with tempfile.TemporaryDirectory(dir=workdir) as tmp:
        vpath, fpath = write_mesh(V, F, tmp)
        cmd = [str(exe), str(vpath), str(fpath), "--repeats", str(int(repeats)), "--normals", normals]
        out_path = Path(tmp) / "out.f64"
        if results:
            cmd += ["--out", str(out_path)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            raise RuntimeError(
                f"{Path(exe).name} exited with {proc.returncode}: {proc.stderr.strip()[-2000:]}"
            )
        info = json.loads(proc.stdout.strip().splitlines()[-1])
        arrays = read_results(out_path, int(info["n_vertices"])) if results else None
    return info, arrays
