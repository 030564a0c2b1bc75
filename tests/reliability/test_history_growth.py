"""``smooth -n 1000000000``: the per-iteration history must grow with the iterations actually run.

The smoothing method allocated its history for every requested iteration up front (52 GiB for ``-n 1e9``,
a ``MemoryError`` traceback); its history now grows in chunks. A run that stops after a few iterations
(target reached) must cost memory in proportion to those iterations, whatever the budget says.
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from meshlines.methods import CurveSmoother
from meshlines.testing import graph_grid, vertex_curve, zigzag_path


@pytest.mark.parametrize("iterations", [10**6, 10**9])
def test_a_huge_iteration_budget_costs_no_memory_up_front(iterations):
    mesh = graph_grid(41, height=lambda x, y: 0.2 * np.sin(3 * x) * np.cos(2 * y))
    curve = vertex_curve(mesh, zigzag_path(41))
    solver = CurveSmoother(mesh)
    solver.smooth(curve, t=0.5, tau=0.1, iterations=5)  # compile and build the per-mesh tables first
    tracemalloc.start()
    res = solver.smooth(curve, t=0.5, tau=0.1, iterations=iterations)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert res.iterations < 10_000, res.reason
    assert peak < 64 * 2**20, f"traced peak {peak / 2**20:.0f} MiB for {res.iterations} iterations"
