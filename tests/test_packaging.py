"""Packaging: the role folders install as subpackages of ``meshlines`` only, in regular and editable installs."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ROLES = ["methods", "baselines", "metrics", "datasets_gen", "studies", "reports"]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    if not (ROOT / "pyproject.toml").exists():
        pytest.skip("not running from a source checkout")
    out = tmp_path_factory.mktemp("wheel")
    cmd = [
        sys.executable,
        "-m",
        "pip",
        "wheel",
        "--no-deps",
        "--no-build-isolation",
        "-v",
        "-w",
        str(out),
        str(ROOT),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.fail(f"building the wheel failed:\n{proc.stderr}")
    (whl,) = out.glob("meshlines-*.whl")
    return whl, proc.stdout + proc.stderr


def test_build_log_has_no_setuptools_warnings(wheel):
    """The packages configuration is complete: setuptools warns about nothing (the log was ~90 lines of
    'Package ... is absent from the packages configuration' before the data folders were listed)."""
    _, log = wheel
    assert "building wheel" in log.lower()  # the verbose log is really the backend's
    for marker in ("BuildBackendWarning", "SetuptoolsDeprecationWarning", "is absent from the", "!!"):
        assert marker not in log, [line for line in log.splitlines() if marker in line][:3]


def test_wheel_ships_data_configs_and_type_marker(wheel):
    names = zipfile.ZipFile(wheel[0]).namelist()
    assert "meshlines/py.typed" in names
    assert "meshlines/data/table1_paper.csv" in names
    configs = {Path(n).name for n in names if n.startswith("meshlines/studies/configs/")}
    assert {p.name for p in (ROOT / "studies" / "configs").glob("*.toml")} == configs


def test_wheel_has_one_top_level_package(wheel):
    wheel, _ = wheel
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"meshlines", f"{wheel.name.split('-')[0]}-{wheel.name.split('-')[1]}.dist-info"}
    for role in ROLES:
        assert f"meshlines/{role}/__init__.py" in names
        assert not any(n.startswith(f"{role}/") for n in names)
    assert "meshlines/data/table1_initial_curve.json" in names


def test_regular_install_imports_from_site_packages(wheel, tmp_path):
    wheel, _ = wheel
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
        check=True,
        capture_output=True,
    )
    for role in ROLES:
        assert not (target / role).exists(), f"generic top-level module {role!r} installed"
    code = (
        "import meshlines.metrics, meshlines.methods, meshlines.datasets_gen; "
        "print(meshlines.metrics.__file__); print(meshlines.methods.__file__)"
    )
    env = {"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"}
    proc = subprocess.run(
        [
            sys.executable,
            "-I",
            "-c",
            code.replace("import", f"import sys; sys.path.insert(0, {str(target)!r}); import", 1),
        ],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    for line in proc.stdout.split():
        assert line.startswith(str(target)), line


def test_editable_install_maps_role_folders():
    import meshlines.methods
    import meshlines.metrics

    # editable or regular: the modules are importable only under the meshlines namespace
    assert meshlines.metrics.__name__ == "meshlines.metrics"
    assert Path(meshlines.methods.__file__).parent.name in {"methods"}
    for role in ROLES:
        with pytest.raises(ModuleNotFoundError):
            __import__(role)


def _makefile_editable_filter():
    """The ``PYTHONWARNINGS`` value the Makefile's install target gives the editable build."""
    import re

    text = (ROOT / "Makefile").read_text(encoding="utf-8")
    m = re.search(r'^EDITABLE_QUIET := PYTHONWARNINGS="([^"]+)"$', text, re.M)
    assert m, "the Makefile defines EDITABLE_QUIET"
    assert re.search(r"^\t\$\(EDITABLE_QUIET\) \$\(BIN\)/python -m pip install --quiet .* -e ", text, re.M)
    return m.group(1)


def test_editable_build_log_is_clean_with_the_makefile_filter(tmp_path):
    """The install command of the Makefile (``make demo``/``make test``) prints nothing: the editable build
    emits setuptools' 10-line 'Editable installation.' notice, which pip shows even with ``--quiet``, and the
    Makefile's warnings filter removes exactly that notice and nothing else the build reports."""
    if not (ROOT / "pyproject.toml").exists():
        pytest.skip("not running from a source checkout")
    pytest.importorskip("setuptools")
    code = "import sys; from setuptools import build_meta as b; print(b.build_editable(sys.argv[1]))"
    logs = {}
    for label, warnings_filter in [("plain", None), ("makefile", _makefile_editable_filter())]:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONWARNINGS"}
        if warnings_filter is not None:
            env["PYTHONWARNINGS"] = warnings_filter
        out = tmp_path / label
        out.mkdir()
        proc = subprocess.run(
            [sys.executable, "-c", code, str(out)], cwd=ROOT, env=env, capture_output=True, text=True
        )
        assert proc.returncode == 0, proc.stderr[-3000:]
        assert list(out.glob("meshlines-*.editable-*.whl")), proc.stdout
        logs[label] = proc.stderr
    assert "Editable installation." in logs["plain"]  # the notice the filter exists for
    for marker in ("Warning", "!!", "Editable installation."):
        assert marker not in logs["makefile"], [ln for ln in logs["makefile"].splitlines() if marker in ln][
            :3
        ]
