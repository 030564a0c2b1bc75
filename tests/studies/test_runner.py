"""Running studies: resume, failures and timeouts as recorded outcomes, determinism across executors."""

import os
import time

import pytest

from meshlines.registry import Entry, register
from meshlines.studies import (
    TIMING_METRICS,
    ProcessExecutor,
    ResultsStore,
    SerialExecutor,
    load_results,
    run_study,
)

# ------------------------------------------------------------------------------------------------------------
# test-only registry entries (unique names; worker processes import this file to get them)


class _Raises(Entry):
    name = "studies-test-raises"
    role = "test"  # not a smoother: kept out of role-filtered listings of the registry
    description = "test entry: always raises"
    defaults = {"message": "deliberate failure"}

    def run(self, mesh, curve, **params):
        raise RuntimeError(params["message"])


class _Sleeps(Entry):
    name = "studies-test-sleeps"
    role = "test"  # not a smoother: kept out of role-filtered listings of the registry
    description = "test entry: sleeps, then returns the input curve"
    defaults = {"seconds": 60.0}

    def run(self, mesh, curve, **params):
        time.sleep(params["seconds"])
        return _Identity().run(mesh, curve, rng=0)


class _Exits(Entry):
    name = "studies-test-exits"
    role = "test"  # not a smoother: kept out of role-filtered listings of the registry
    description = "test entry: ends its process abruptly"
    defaults = {"status": 3}

    def run(self, mesh, curve, **params):
        os._exit(params["status"])


class _Identity(Entry):
    name = "studies-test-identity"
    role = "test"  # not a smoother: kept out of role-filtered listings of the registry
    description = "test entry: returns the input curve, draws a number from its rng"
    defaults = {"rng": None}

    def run(self, mesh, curve, **params):
        import numpy as np

        class R:
            pass

        r = R()
        r.curve = curve
        r.draw = float(np.random.default_rng(params["rng"]).uniform())
        return r


class _Skips(Entry):
    name = "studies-test-skips"
    role = "test"  # not a smoother: kept out of role-filtered listings of the registry
    description = "test entry: refuses every problem"

    def skip(self, **problem):
        return True, "this entry handles no problem"

    def run(self, mesh, curve, **params):  # pragma: no cover - never called
        raise AssertionError("skip() said no")


for _cls in (_Raises, _Sleeps, _Exits, _Identity, _Skips):
    register(_cls)


def study(**over):
    d = {
        "name": "runner",
        "seed": 11,
        "repetitions": 2,
        "metrics": ["K0", "K", "ratio", "hausdorff", "n_points", "iterations", "reason", "seconds"],
        "datasets": [
            {"id": "zig", "generator": "wavy_grid", "params": {"n": 9}},
            {"id": "stair", "generator": "wavy_grid", "params": {"n": 9, "curve": "staircase"}},
        ],
        "methods": ["lawonn2014[t=0.5|0.0,iterations=4]"],
    }
    d.update(over)
    return d


def table(path):
    """metrics (without timings) and seeds of every trial, by key"""
    out = {}
    for r in load_results(path):
        out[r["trial_key"]] = {
            k: v
            for k, v in r.items()
            if not k.startswith("wall_") and k not in TIMING_METRICS and k not in ("host", "finished_at")
        }
    return out


# ------------------------------------------------------------------------------------------------------------


def test_serial_run_stores_one_row_per_trial_and_resumes(tmp_path):
    path = tmp_path / "s.sqlite"
    first = run_study(study(), store=path, executor="serial", progress=False)
    assert (first.planned, first.ran, first.already_done) == (8, 8, 0)
    assert first.counts == {"ok": 8, "failed": 0, "timeout": 0, "skipped": 0} and first.complete
    rows = load_results(path)
    assert len(rows) == 8 and len({r["trial_key"] for r in rows}) == 8
    for r in rows:
        assert r["status"] == "ok" and r["error"] is None
        assert r["K0"] > r["K"] > 0 and r["ratio"] == pytest.approx(r["K"] / r["K0"])
        assert r["hausdorff"] > 0 and r["iterations"] <= 4 and isinstance(r["reason"], str)
        assert r["method.iterations"] == 4 and r["dataset.n"] == 9
    again = run_study(study(), store=path, executor="serial", progress=False)
    assert (again.ran, again.already_done) == (0, 8)
    with ResultsStore(path) as s:
        assert [r["state"] for r in s.runs()] == ["finished", "finished"]
        meta = s.meta()
    assert meta["study"] == "runner" and meta["base_seed"] == 11
    assert meta["study_json"]["methods"] == ["lawonn2014[t=0.5|0.0,iterations=4]"]
    assert {"numpy", "scipy", "meshlines", "python"} <= set(meta["versions"])
    assert meta["machine"]["cpu_count"] == os.cpu_count()


def test_all_methods_of_a_repetition_see_the_same_surface(tmp_path):
    path = tmp_path / "s.sqlite"
    run_study(study(), store=path, executor="serial", progress=False)
    k0 = {}
    for r in load_results(path):
        k0.setdefault((r["dataset_id"], r["repetition"]), set()).add(r["K0"])
    assert all(len(v) == 1 for v in k0.values())
    assert k0["zig", 0] != k0["zig", 1]  # repetitions are independent draws


def test_same_seed_gives_an_identical_table_and_another_seed_other_data(tmp_path):
    run_study(study(), store=tmp_path / "a.sqlite", executor="serial", progress=False)
    run_study(study(), store=tmp_path / "b.sqlite", executor="serial", progress=False)
    run_study(study(seed=12), store=tmp_path / "c.sqlite", executor="serial", progress=False)
    a, b, c = (table(tmp_path / f"{x}.sqlite") for x in "abc")
    assert a == b
    assert a.keys() == c.keys()
    assert all(a[k]["dataset_seed"] != c[k]["dataset_seed"] for k in a)
    assert all(a[k]["K0"] != c[k]["K0"] for k in a)  # the wavy grids differ, not only the recorded seeds


def test_process_pool_gives_the_same_table_as_serial(tmp_path):
    run_study(study(), store=tmp_path / "serial.sqlite", executor="serial", progress=False)
    s = run_study(study(), store=tmp_path / "pool.sqlite", executor=ProcessExecutor(2), progress=False)
    assert s.executor == "processes" and s.counts["ok"] == 8
    assert table(tmp_path / "serial.sqlite") == table(tmp_path / "pool.sqlite")
    pids = {r["pid"] for r in ResultsStore(tmp_path / "pool.sqlite").trial_rows()}
    assert os.getpid() not in pids


def test_method_seed_reaches_methods_that_take_rng(tmp_path):
    path = tmp_path / "s.sqlite"
    d = study(methods=["studies-test-identity"], metrics=["K0", "n_points"])
    run_study(d, store=path, executor="serial", progress=False)
    rows = load_results(path)
    assert {r["status"] for r in rows} == {"ok"}
    assert len({r["method_seed"] for r in rows}) == len(rows)


def test_failures_and_timeouts_are_recorded_and_the_study_goes_on(tmp_path):
    path = tmp_path / "s.sqlite"
    d = study(
        repetitions=1,
        datasets=[{"id": "zig", "generator": "wavy_grid", "params": {"n": 9}}],
        methods=[
            "studies-test-raises",
            "studies-test-sleeps[seconds=60.0]",
            "studies-test-skips",
            "lawonn2014[iterations=3]",
        ],
    )
    tic = time.monotonic()
    # 6 s: far below the sleeper's 60 s, far above a 3-iteration run in a fresh worker on a loaded machine
    s = run_study(d, store=path, executor="serial", timeout=6, progress=False)
    assert time.monotonic() - tic < 60
    assert s.counts == {"ok": 1, "failed": 1, "timeout": 1, "skipped": 1}
    assert not s.complete and s.remaining == 2
    rows = {r["method_name"]: r for r in load_results(path)}
    assert rows["studies-test-raises"]["status"] == "failed"
    assert "RuntimeError: deliberate failure" in rows["studies-test-raises"]["error"]
    assert rows["studies-test-raises"]["error"].startswith("method:")
    assert rows["studies-test-sleeps"]["status"] == "timeout"
    assert "6 s" in rows["studies-test-sleeps"]["error"]
    assert rows["studies-test-skips"]["status"] == "skipped"
    assert rows["studies-test-skips"]["error"] == "this entry handles no problem"
    assert rows["lawonn2014"]["status"] == "ok" and rows["lawonn2014"]["K"] is not None
    with ResultsStore(path) as store:
        (fail,) = [f for f in store.failures() if f[1] == "failed"]
    assert "Traceback" in fail[3] and "deliberate failure" in fail[3]

    # a resume leaves them alone; rerun_failed runs the failed and timed-out trials again, replacing
    # their rows
    assert run_study(d, store=path, executor="serial", timeout=6, progress=False).ran == 0
    again = run_study(d, store=path, executor="serial", timeout=6, progress=False, rerun_failed=True)
    assert again.ran == 2 and again.counts == {"ok": 0, "failed": 1, "timeout": 1, "skipped": 0}
    attempts = {r["method_name"]: r["attempts"] for r in load_results(path)}
    assert attempts == {
        "studies-test-raises": 2,
        "studies-test-sleeps": 2,
        "studies-test-skips": 1,
        "lawonn2014": 1,
    }


def test_rerun_failed_turns_a_timeout_into_ok(tmp_path):
    path = tmp_path / "s.sqlite"
    d = study(
        repetitions=1,
        datasets=[{"id": "zig", "generator": "wavy_grid", "params": {"n": 9}}],
        methods=["studies-test-sleeps[seconds=1.0]"],
        metrics=["K0", "n_points"],
    )
    assert run_study(d, store=path, executor="serial", timeout=0.3, progress=False).counts["timeout"] == 1
    s = run_study(d, store=path, executor="serial", timeout=10, rerun_failed=True, progress=False)
    assert s.counts["ok"] == 1 and s.complete
    (row,) = load_results(path)
    assert row["status"] == "ok" and row["attempts"] == 2 and row["error"] is None


def test_a_worker_that_dies_fails_only_its_trial(tmp_path):
    path = tmp_path / "s.sqlite"
    d = study(
        repetitions=1,
        datasets=[{"id": "zig", "generator": "wavy_grid", "params": {"n": 9}}],
        methods=["studies-test-exits[status=3]", "lawonn2014[iterations=3]"],
    )
    s = run_study(d, store=path, executor=ProcessExecutor(1), progress=False)
    assert s.counts["failed"] == 1 and s.counts["ok"] == 1
    rows = {r["method_name"]: r for r in load_results(path)}
    assert "exited with status 3" in rows["studies-test-exits"]["error"]


def test_fresh_starts_over_and_another_study_is_refused(tmp_path):
    path = tmp_path / "s.sqlite"
    run_study(study(), store=path, executor="serial", progress=False)
    with pytest.raises(ValueError, match="holds results of study 'runner'"):
        run_study(study(name="other"), store=path, executor="serial", progress=False)
    s = run_study(study(repetitions=1), store=path, executor="serial", progress=False, fresh=True)
    assert s.ran == 4 and sum(s.stored.values()) == 4
    with ResultsStore(path) as store:
        assert [r["run_id"] for r in store.runs()] == [1]


def test_changed_definitions_add_trials_and_report_stale_ones(tmp_path):
    path = tmp_path / "s.sqlite"
    run_study(study(repetitions=1), store=path, executor="serial", progress=False)
    more = run_study(study(repetitions=2), store=path, executor="serial", progress=False)
    assert (more.already_done, more.ran, more.not_planned) == (4, 4, 0)
    fewer = run_study(
        study(repetitions=2, methods=["lawonn2014[t=0.5,iterations=4]"]),
        store=path,
        executor="serial",
        progress=False,
    )
    assert (fewer.ran, fewer.not_planned, fewer.remaining) == (0, 4, 0)


def test_real_mesh_trials_are_skipped_with_a_reason_when_the_folder_is_absent(tmp_path):
    path = tmp_path / "s.sqlite"
    d = study(
        repetitions=1,
        datasets=[
            {
                "id": "cow",
                "generator": "real_mesh",
                "params": {"mesh": "cow", "control_vertices": [1, 200], "root": str(tmp_path / "absent")},
            }
        ],
        methods=["lawonn2014[iterations=2]"],
    )
    s = run_study(d, store=path, executor="serial", progress=False)
    assert s.counts["skipped"] == 1 and s.complete
    (row,) = load_results(path)
    assert row["status"] == "skipped" and "absent" in row["error"]
    assert row["dataset.control_vertices"] == "[1,200]"


def test_executor_arguments_are_checked(tmp_path):
    with pytest.raises(ValueError, match="executor"):
        run_study(study(), store=tmp_path / "s.sqlite", executor="threads", progress=False)
    with pytest.raises(ValueError, match="workers"):
        ProcessExecutor(0)
    with pytest.raises(ValueError, match="start_method"):
        ProcessExecutor(1, start_method="fork")
    with pytest.raises(ValueError, match="timeout"):
        run_study(study(), store=tmp_path / "s.sqlite", executor=SerialExecutor(), timeout=-1, progress=False)
