"""Mesh loading and the per-face caches of ``info`` within 10× the raw arrays.

On a large mesh (``meshlines info`` of a 7.13M-face binary PLY) loading and checking used 24× the size of V
and F (0.43 GB per million faces). The reader now makes one copy of each array, the mesh takes the arrays it
is handed by :meth:`Mesh.from_file` without another, the areas of the checks come without the normals and
angles, and the edge sort, the edge lengths and the manifold checks build their keys in place or in chunks.
Here the traced peak (numpy allocations) of reading, building and summarising a 320k-face binary PLY is at
most 10× its raw arrays (24 bytes per vertex and per face); ``benchmarks/bench_memory.py`` gives the RSS.
"""

from __future__ import annotations

import sys
import tracemalloc
from pathlib import Path

import numpy as np

from meshlines import Mesh
from meshlines.datasets_gen import torus

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))


def test_info_of_a_large_binary_ply_within_10x_the_raw_arrays(tmp_path):
    from bench_memory import write_binary_ply

    s = torus(2.0, 0.7, n_major=400, n_minor=400)  # 320,000 faces: the compiled face pass applies
    V, F = np.asarray(s.V), np.asarray(s.F)
    p = tmp_path / "t.ply"
    write_binary_ply(p, V, F)
    raw = 24 * (V.shape[0] + F.shape[0])
    del s, V, F
    tracemalloc.start()
    m = Mesh.from_file(p)
    summary = m.summary()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert summary["faces"] == 320_000 and summary["genus"] == [1] and summary["boundary_loops"] == 0
    assert peak <= 10 * raw, f"traced peak {peak / raw:.1f}x the raw arrays"
