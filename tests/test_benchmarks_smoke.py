"""The benchmark scripts run (tiny sizes) so that they cannot rot; their figures are not asserted."""

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.mark.parametrize(
    "script",
    [
        "bench_smoothing.py",
        "bench_lines.py",
        "bench_pipeline.py",
        "bench_draw.py",
        "bench_view_lines.py",
        "bench_memory.py",
    ],
)
def test_benchmark_script_quick_run(script, tmp_path):
    if not (BENCH / script).exists():
        pytest.skip("benchmarks/ not present (not a source checkout)")
    args = [sys.executable, str(BENCH / script), "--quick"]
    if script == "bench_pipeline.py":
        args.append("--no-dask")  # the Dask executor is covered by tests/studies
    proc = subprocess.run(args, capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = proc.stdout.strip().splitlines()
    assert len(lines) >= 3, proc.stdout  # a table header and at least two rows of figures


def test_real_mesh_benchmark_quick_run(tmp_path, shared_meshes):
    """``bench_lines.py --real --quick`` on Loop-subdivided fandisk: kernel, libigl and C++ rows."""
    script = BENCH / "bench_lines.py"
    if not script.exists():
        pytest.skip("benchmarks/ not present (not a source checkout)")
    proc = subprocess.run(
        [sys.executable, str(script), "--real", "--quick"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = proc.stdout
    assert "fandisk.off x" in out and "libigl" in out and "C++" in out, out
