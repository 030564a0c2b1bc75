"""``bench_lines.py --real --near-50k --quick`` runs (the kernel vs C++ rows of BENCHMARKS.md at ~50k faces,
wall and CPU time); figures are not asserted."""

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def test_kernel_near_50k_benchmark_quick_run(tmp_path, shared_meshes):
    script = BENCH / "bench_lines.py"
    if not script.exists():
        pytest.skip("benchmarks/ not present (not a source checkout)")
    proc = subprocess.run(
        [sys.executable, str(script), "--real", "--near-50k", "--quick"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = proc.stdout
    assert "brain (36,752 f.)" in out and "fandisk x1 Loop (57,816 f.)" in out, out
    assert "ours CPU" in out, out
