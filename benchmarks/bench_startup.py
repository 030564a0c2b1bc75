"""Start-up time of the command line: ``meshlines --help``, ``meshlines info MESH``, ``import meshlines.cli``.

Each command runs ``--repeats`` times in a fresh interpreter; the table gives the median and the smallest wall
time, the median CPU (user + system) seconds and the ratio of the median wall time to the same run's
reference, a bare ``python -c pass``, and beside an interpreter that imports what ``meshlines --help`` used to
import (every subcommand module, SciPy's csgraph). The CPU time is the steadier figure on a shared machine,
and the smallest wall time the nearest to an idle machine's. The load average before and after the run is
printed with the table. ``--importtime`` also prints the slowest cumulative imports of ``python -X importtime
-c "import meshlines.cli"``.

Usage::

    python benchmarks/bench_startup.py [--repeats 7] [--mesh PATH] [--importtime] [--quick]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# what `meshlines --help` imported before the subcommands were lazy: every subcommand module, and through
# `import meshlines` the mesh module with SciPy's csgraph
_EAGER = "meshlines.methods._cli, meshlines.reports._commands, meshlines.reports._draw_commands"


def _time(cmd, repeats):
    walls, cpus = [], []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        tic = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walls.append(time.perf_counter() - tic)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    return statistics.median(walls), min(walls), statistics.median(cpus)


def _default_mesh(tmp):
    from meshlines.io import write_mesh
    from meshlines.testing import icosphere

    m = icosphere(4)  # 2562 vertices, 5120 faces: the size of the cow
    path = Path(tmp) / "sphere.off"
    write_mesh(path, m.V, m.F)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--mesh", default=None, help="mesh for 'meshlines info' (default: a 5120-face icosphere)")
    ap.add_argument("--importtime", action="store_true", help="also list the slowest imports")
    ap.add_argument("--quick", action="store_true", help="2 repeats (the test suite's smoke run)")
    args = ap.parse_args(argv)
    repeats = 2 if args.quick else args.repeats
    py = sys.executable
    script = Path(py).with_name("meshlines")
    entry = [str(script)] if script.exists() else [py, "-m", "meshlines"]
    with tempfile.TemporaryDirectory() as tmp:
        mesh = args.mesh or str(_default_mesh(tmp))
        rows = [
            ("python -c pass (reference)", [py, "-c", "pass"]),
            ("python -c 'import numpy'", [py, "-c", "import numpy"]),
            ("python -c 'import meshlines.cli'", [py, "-c", "import meshlines.cli"]),
            (
                "eager imports (the old start-up)",
                [py, "-c", "import meshlines.cli, meshlines.mesh, scipy.sparse.csgraph, " + _EAGER],
            ),
            ("meshlines --help", [*entry, "--help"]),
            (f"meshlines info {Path(mesh).name}", [*entry, "info", mesh]),
        ]
        load0 = os.getloadavg()
        results = [(label, *_time(cmd, repeats)) for label, cmd in rows]
        load1 = os.getloadavg()
    ref = results[0][1]
    print(
        f"{'command':<40} {'wall s':>8} {'min s':>8} {'cpu s':>8} {'wall / ref':>11}"
        f"   (median of {repeats}, {os.cpu_count()} cores)"
    )
    for label, wall, best, cpu in results:
        print(f"{label:<40} {wall:8.3f} {best:8.3f} {cpu:8.3f} {wall / ref:11.2f}")
    print(
        f"load average (1, 5, 15 min): before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, after "
        f"{load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}"
    )
    if args.importtime:
        r = subprocess.run(
            [py, "-X", "importtime", "-c", "import meshlines.cli"], capture_output=True, text=True
        )
        entries = []
        for line in r.stderr.splitlines():
            parts = line.split("|")
            if len(parts) == 3 and parts[1].strip().isdigit():
                entries.append((int(parts[1]), parts[2].strip()))
        print("\nslowest cumulative imports of 'import meshlines.cli' (microseconds):")
        for us, name in sorted(entries, reverse=True)[:8]:
            print(f"  {us:>8}  {name}")


if __name__ == "__main__":
    main()
