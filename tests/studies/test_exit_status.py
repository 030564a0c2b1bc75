"""Exit statuses users can script on, the real-mesh folder (``--meshes``, the environment, the current
directory) and skipped trials that run again by themselves once their cause is gone."""

import os
import time

import pytest

from meshlines import cli, registry
from meshlines.datasets_gen import catalogue
from meshlines.datasets_gen.catalogue import ENV_VAR, real_mesh_root, real_mesh_search_path
from meshlines.io import write_mesh
from meshlines.studies import load_results
from meshlines.testing import grid


class _Sleeps(registry.Entry):
    """A method that overruns any short timeout (worker processes import this file to get it)."""

    name = "exit-status-test-sleeps"
    role = "test"
    defaults = {"seconds": 60.0}

    def run(self, mesh, curve, **params):
        time.sleep(params["seconds"])
        raise AssertionError("not reached: the trial times out first")


if "exit-status-test-sleeps" not in registry._REGISTRY:
    registry.register(_Sleeps)


def _study(tmp_path, name, datasets, methods=("lawonn2014[iterations=2]",)):
    lines = [
        f'name = "{name}"',
        "seed = 7",
        'metrics = ["K0", "K"]',
        "methods = [" + ", ".join(f'"{m}"' for m in methods) + "]",
    ]
    for d in datasets:
        lines += ["[[datasets]]", f'id = "{d[0]}"', f'generator = "{d[1]}"', f"params = {d[2]}"]
    path = tmp_path / f"{name}.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _run(capsys, *argv):
    status = cli.main(list(argv))
    cap = capsys.readouterr()
    return status, cap.out, cap.err


def _small_mesh(folder, file="cow.off"):
    folder.mkdir(parents=True, exist_ok=True)
    V, F = grid(6, 0.2)
    V[:, 2] = 0.3 * V[:, 0] ** 2  # a curved sheet: the smoothing has curvature to reduce
    write_mesh(folder / file, V, F)
    return folder / file


@pytest.fixture
def no_env(monkeypatch, tmp_path):
    """No MESHLINES_SHARED_MESHES and a current directory without mesh folders (restored afterwards)."""
    monkeypatch.setenv(ENV_VAR, "recorded")  # so that monkeypatch restores the variable's original state
    monkeypatch.delenv(ENV_VAR)
    monkeypatch.setattr(catalogue, "SOURCE_CHECKOUT_MESHES", tmp_path / "checkout" / "shared" / "meshes")
    work = tmp_path / "work" / "here"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    return work


def test_all_ok_exits_0(tmp_path, no_env, capsys):
    toml = _study(tmp_path, "fine", [("w", "wavy_grid", "{ n = 7 }")])
    status, out, err = _run(
        capsys, "study", "run", str(toml), "--store", str(tmp_path / "s.sqlite"), "--workers", "1"
    )
    assert status == 0 and "ran 1 trials (ok 1" in out, out + err


def test_failed_trials_exit_3(tmp_path, no_env, capsys):
    _small_mesh(tmp_path / "m")
    bad = '{ mesh = "cow", control_vertices = [0, 100000] }'  # a vertex id the mesh does not have
    toml = _study(tmp_path, "broken", [("w", "wavy_grid", "{ n = 7 }"), ("cow", "real_mesh", bad)])
    store = str(tmp_path / "s.sqlite")
    argv = ["study", "run", str(toml), "--store", store, "--workers", "1", "--meshes", str(tmp_path / "m")]
    status, out, err = _run(capsys, *argv, "-q")
    assert status == cli.EXIT_TRIALS_FAILED == 3, out + err
    assert "failed 1" in out and err == ""  # -q: no progress
    assert {r["status"] for r in load_results(store)} == {"ok", "failed"}
    # failed trials are not retried without --rerun-failed, and the status stays 3
    status, out, _ = _run(capsys, *argv, "-q")
    assert status == 3 and "ran 0 trials" in out


def test_timed_out_trials_exit_3(tmp_path, no_env, capsys):
    toml = _study(tmp_path, "slow", [("w", "wavy_grid", "{ n = 7 }")], methods=["exit-status-test-sleeps"])
    store = tmp_path / "slow.sqlite"
    argv = ["study", "run", str(toml), "--store", str(store), "--workers", "1", "--timeout", "1", "-q"]
    status, out, err = _run(capsys, *argv)
    assert status == 3, out + err
    assert "timeout 1" in out
    assert [r["status"] for r in load_results(store)] == ["timeout"]


def test_skipped_trials_exit_4_then_rerun_by_themselves_once_the_meshes_are_there(tmp_path, no_env, capsys):
    toml = _study(tmp_path, "real", [("cow", "real_mesh", '{ mesh = "cow", control_vertices = [0, 30] }')])
    store = tmp_path / "real.sqlite"
    argv = ["study", "run", str(toml), "--store", str(store), "--workers", "1"]

    status, out, err = _run(capsys, *argv)
    assert status == cli.EXIT_TRIALS_SKIPPED == 4, out + err
    assert "skipped 1" in out and "run again by themselves" in out
    (row,) = load_results(store)
    # the skip reason names the folders looked at and the ways to point at another one
    assert row["status"] == "skipped"
    for needle in (str(no_env / "meshes"), "--meshes DIR", ENV_VAR):
        assert needle in row["error"], row["error"]
    status, out, _ = _run(capsys, "study", "status", str(toml), "--store", str(store))
    assert status == 0 and "skipped      1" in out and str(no_env / "meshes") in out
    assert "planned      1 trials, 0 done, 1 to run" in out  # a skipped trial is still to run

    # the meshes appear in ./meshes: the next plain run (no --rerun-skipped) runs the trial
    _small_mesh(no_env / "meshes")
    status, out, err = _run(capsys, *argv)
    assert status == 0, out + err
    assert "ran 1 trials (ok 1" in out
    (row,) = load_results(store)
    assert row["status"] == "ok" and row["K"] < row["K0"] and row["attempts"] == 2
    # and nothing is left to run
    status, out, _ = _run(capsys, *argv, "-q")
    assert status == 0 and "ran 0 trials" in out


def test_meshes_option_and_environment_choose_the_folder(tmp_path, no_env, monkeypatch, capsys):
    toml = _study(tmp_path, "real2", [("cow", "real_mesh", '{ mesh = "cow", control_vertices = [0, 30] }')])
    store = str(tmp_path / "r.sqlite")
    monkeypatch.setenv(ENV_VAR, str(tmp_path / "nowhere"))  # a wrong setting is reported, not replaced
    _small_mesh(no_env / "meshes")
    assert real_mesh_search_path() == [(tmp_path / "nowhere", f"${ENV_VAR}")]
    status, out, _ = _run(capsys, "study", "run", str(toml), "--store", store, "--workers", "1", "-q")
    assert status == 4
    assert str(tmp_path / "nowhere") in load_results(store)[0]["error"]
    _small_mesh(tmp_path / "given")
    status, out, err = _run(
        capsys, "study", "run", str(toml), "--store", store, "--workers", "1", "--meshes", "../../given"
    )
    assert status == 0, out + err
    status, _, err = _run(capsys, "study", "run", str(toml), "--store", store, "--meshes", "no/such/dir")
    assert status == 2 and "--meshes" in err
    assert os.environ[ENV_VAR] == str(tmp_path / "nowhere")  # --meshes applied to its run only


def test_meshes_option_leaves_the_environment_as_it_was(tmp_path, no_env, capsys):
    toml = _study(tmp_path, "real3", [("w", "wavy_grid", "{ n = 7 }")])
    (tmp_path / "m").mkdir()
    argv = ["study", "run", str(toml), "--store", str(tmp_path / "s.sqlite"), "--workers", "1", "-q"]
    assert _run(capsys, *argv, "--meshes", str(tmp_path / "m"))[0] == 0
    assert ENV_VAR not in os.environ


def test_search_path_order_without_the_environment(tmp_path, no_env):
    paths = [p for p, _ in real_mesh_search_path()]
    assert paths[:2] == [no_env / "meshes", tmp_path / "work" / "shared" / "meshes"]
    (tmp_path / "work" / "shared" / "meshes").mkdir(parents=True)
    assert real_mesh_root() == tmp_path / "work" / "shared" / "meshes"
    (no_env / "meshes").mkdir()
    assert real_mesh_root() == no_env / "meshes"  # ./meshes comes first
    assert real_mesh_root(tmp_path) == tmp_path  # an explicit root wins


def test_usage_errors_exit_2(tmp_path, no_env, capsys):
    for argv in (["study", "run"], ["study", "run", "no-such-study"], ["info", "--no-such-option", "x"]):
        status, out, err = _run(capsys, *argv)
        assert status == cli.EXIT_USAGE == 2, argv
        assert err.startswith("meshlines: error:") and err.count("\n") == 1 and out == ""


def test_internal_errors_exit_1_and_ctrl_c_130(monkeypatch, capsys):
    monkeypatch.setattr(cli, "SUBCOMMANDS", dict(cli.SUBCOMMANDS))

    def bug(args):
        raise ZeroDivisionError("division by zero")

    def interrupted(args):
        raise KeyboardInterrupt

    cli.register_subcommand("bug", "an internal error", lambda p: None, bug)
    cli.register_subcommand("stop", "Ctrl-C", lambda p: None, interrupted)
    status, _, err = _run(capsys, "bug")
    assert status == cli.EXIT_ERROR == 1 and "ZeroDivisionError" in err and "--traceback" in err
    assert err.count("\n") == 1
    status, _, err = _run(capsys, "stop")
    assert status == 130 and "interrupted" in err
    with pytest.raises(ZeroDivisionError):
        cli.main(["--traceback", "bug"])


def test_help_documents_every_exit_status(capsys):
    status, out, _ = _run(capsys, "--help")
    assert status == 0 and "exit status:" in out
    for code in (0, 1, 2, 3, 4, 130):
        assert f"\n  {code:<3d} " in out, code
    status, out, _ = _run(capsys, "study", "--help")
    assert status == 0 and "  3   " in out and "  4   " in out
