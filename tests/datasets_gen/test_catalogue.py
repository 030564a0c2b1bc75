"""Catalogue of the shared real meshes: static table against LICENSES.md and the files themselves."""

import hashlib
import re
import struct
from pathlib import Path

import numpy as np
import pytest

from meshlines.datasets_gen import find_real_mesh, real_mesh_catalogue

ROOT = Path(__file__).resolve().parents[3] / "shared" / "meshes"
needs_shared = pytest.mark.skipif(not ROOT.is_dir(), reason=f"shared mesh folder {ROOT} is not available")

KNOWN_TAGS = {"closed", "disk", "open-tube", "soup", "multi-component"}


def test_table_is_well_formed():
    cat = real_mesh_catalogue(root="/nonexistent/meshes")
    names = [m.name for m in cat]
    assert len(names) == len(set(names)) == 9
    for m in cat:
        assert set(m.tags) - KNOWN_TAGS <= {t for t in m.tags if re.fullmatch(r"genus-\d+", t)}
        assert m.path == Path("/nonexistent/meshes") / m.file and not m.exists
        assert m.notes and m.source
    assert {m.name for m in cat if "soup" in m.tags} == {m.name for m in cat if m.file.endswith(".stl")}


def test_env_var_and_root_override(monkeypatch, tmp_path):
    (tmp_path / "cow.off").write_text("OFF\n0 0 0\n")
    monkeypatch.setenv("MESHLINES_SHARED_MESHES", str(tmp_path))
    assert find_real_mesh("cow") == tmp_path / "cow.off"
    assert [m.name for m in real_mesh_catalogue() if m.exists] == ["cow"]
    with pytest.raises(FileNotFoundError, match="bunny.off is missing"):
        find_real_mesh("bunny")
    other = tmp_path / "elsewhere"
    with pytest.raises(FileNotFoundError, match="does not exist"):
        find_real_mesh("cow", root=other)  # root= wins over the environment variable


def test_unknown_name():
    with pytest.raises(ValueError, match="name"):
        find_real_mesh("teapot")
    with pytest.raises(TypeError, match="root"):
        real_mesh_catalogue(root=3)


@needs_shared
@pytest.mark.realmesh
def test_default_root_finds_every_file():
    for m in real_mesh_catalogue():
        assert m.exists, m.file
        # resolved: the folder may be reached through a symlink (the search path resolves it)
        assert find_real_mesh(m.name).resolve() == (ROOT / m.file).resolve()


@needs_shared
@pytest.mark.realmesh
def test_files_are_the_ones_licenses_md_describes():
    text = (ROOT / "LICENSES.md").read_text(encoding="utf-8")
    rows = dict(re.findall(r"^\| `([^`]+)` \|.*?\| ([0-9a-f]{64}) \|", text, flags=re.M))
    cat = real_mesh_catalogue()
    assert set(rows) == {m.file for m in cat}
    for m in cat:
        assert hashlib.sha256(m.path.read_bytes()).hexdigest() == rows[m.file]


# A small independent reader, only to check the static topology tags.
def _read(path):
    if path.suffix == ".off":
        tok = path.read_text().split()
        nv, nf = int(tok[1]), int(tok[2])
        V = np.array(tok[4 : 4 + 3 * nv], float).reshape(nv, 3)
        F = np.array(tok[4 + 3 * nv : 4 + 3 * nv + 4 * nf], int).reshape(nf, 4)[:, 1:]
        return V, F
    if path.suffix == ".obj":
        V, F = [], []
        for line in path.read_text().splitlines():
            p = line.split()
            if p and p[0] == "v":
                V.append([float(x) for x in p[1:4]])
            elif p and p[0] == "f":
                F.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
        return np.array(V), np.array(F)
    data = path.read_bytes()
    (m,) = struct.unpack_from("<I", data, 80)
    tri = np.frombuffer(
        data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), count=m, offset=84
    )
    V, inv = np.unique(tri["v"].reshape(-1, 3), axis=0, return_inverse=True)  # weld the soup
    return V.astype(float), inv.reshape(-1, 3)


@needs_shared
@pytest.mark.realmesh
@pytest.mark.parametrize("name", ["fandisk", "cow", "bunny", "camelhead", "jigsaw_hip", "aneurysm"])
def test_topology_tags(name):
    m = next(r for r in real_mesh_catalogue() if r.name == name)
    V, F = _read(m.path)
    E, counts = np.unique(
        np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1),
        axis=0,
        return_counts=True,
    )
    chi = np.unique(F).size - E.shape[0] + F.shape[0]
    boundary = E[counts == 1]
    loops = 0
    if boundary.size:
        import scipy.sparse as sp
        from scipy.sparse.csgraph import connected_components

        G = sp.coo_matrix((np.ones(len(boundary)), tuple(boundary.T)), shape=(V.shape[0],) * 2)
        _, lab = connected_components(G, directed=False)
        loops = np.unique(lab[np.unique(boundary)]).size
    genus = int(next(t for t in m.tags if t.startswith("genus-")).split("-")[1])
    assert chi == 2 - 2 * genus - loops
    assert ("closed" in m.tags) == (loops == 0)
    assert ("disk" in m.tags) == (loops == 1 and genus == 0)
    assert ("open-tube" in m.tags) == (loops == 2)
