"""The Dask executor on a real local cluster (worker processes on the loopback interface)."""

import time

import pytest

from meshlines.registry import Entry, register
from meshlines.studies import TIMING_METRICS, DaskExecutor, load_results, run_study

distributed = pytest.importorskip(
    "distributed", reason="dask.distributed is not installed (the 'distributed' extra)"
)


@register
class _SleepsOnDask(Entry):
    name = "studies-test-dask-sleeps"
    role = "test"  # not a smoother: kept out of role-filtered listings of the registry
    description = "test entry: sleeps far beyond any timeout"
    defaults = {"seconds": 120.0}

    def run(self, mesh, curve, **params):
        time.sleep(params["seconds"])
        raise AssertionError("the timeout should have ended this trial")


STUDY = {
    "name": "dasked",
    "seed": 5,
    "repetitions": 2,
    "metrics": ["K0", "K", "ratio", "hausdorff", "max_rel_displacement", "n_points", "iterations", "seconds"],
    "datasets": [
        {"id": "zig", "generator": "wavy_grid", "params": {"n": 11}},
        {"id": "stair", "generator": "wavy_grid", "params": {"n": 11, "curve": "staircase"}},
    ],
    "methods": ["lawonn2014[t=0.5|0.1,iterations=8]"],
}


def _table(path):
    return {
        r["trial_key"]: {
            k: v
            for k, v in r.items()
            if k not in TIMING_METRICS and not k.startswith("wall_") and k not in ("host", "finished_at")
        }
        for r in load_results(path)
    }


def test_local_dask_cluster_gives_the_same_table_as_serial(tmp_path):
    serial = run_study(STUDY, store=tmp_path / "serial.sqlite", executor="serial", progress=False)
    dask = run_study(
        STUDY, store=tmp_path / "dask.sqlite", executor=DaskExecutor(n_workers=2), progress=False
    )
    assert serial.counts["ok"] == dask.counts["ok"] == 8
    assert dask.executor == "dask" and dask.complete
    assert _table(tmp_path / "serial.sqlite") == _table(tmp_path / "dask.sqlite")
    from meshlines.studies import ResultsStore

    with ResultsStore(tmp_path / "dask.sqlite") as s:
        (run,) = s.runs()
        pids = {r["pid"] for r in s.trial_rows()}
    assert run["executor"] == "dask" and run["workers"] == 2
    assert len(pids) >= 1 and all(p is not None for p in pids)


def test_dask_scheduler_address_with_a_timeout(tmp_path):
    study = dict(
        STUDY,
        repetitions=1,
        datasets=STUDY["datasets"][:1],
        methods=["studies-test-dask-sleeps", "lawonn2014[iterations=3]"],
    )
    tic = time.monotonic()
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address="127.0.0.1:0"
    ) as cluster:
        s = run_study(
            study,
            store=tmp_path / "a.sqlite",
            executor="dask",
            dask_address=cluster.scheduler_address,
            # the sleeper needs 120 s; the 3-iteration trial (a child interpreter that loads the compiled
            # engine) takes 1-5 s, more on a loaded machine: 20 s separates the two with a wide margin
            timeout=20,
            progress=False,
        )
    assert time.monotonic() - tic < 110
    assert s.counts == {"ok": 1, "failed": 0, "timeout": 1, "skipped": 0}
    rows = {r["method_name"]: r for r in load_results(tmp_path / "a.sqlite")}
    assert rows["studies-test-dask-sleeps"]["status"] == "timeout"
    assert "20 s" in rows["studies-test-dask-sleeps"]["error"]
    # the trial that ran in a child interpreter of a Dask worker has the serial run's numbers
    run_study(
        dict(study, methods=["lawonn2014[iterations=3]"]),
        store=tmp_path / "b.sqlite",
        executor="serial",
        progress=False,
    )
    cols = [m for m in study["metrics"] if m not in TIMING_METRICS] + [
        "status",
        "dataset_seed",
        "method_seed",
    ]
    a = {k: [v[c] for c in cols] for k, v in _table(tmp_path / "a.sqlite").items() if v["status"] == "ok"}
    b = {k: [v[c] for c in cols] for k, v in _table(tmp_path / "b.sqlite").items()}
    assert a == b and len(a) == 1


@register
class _ExitsOnDask(Entry):
    name = "studies-test-dask-exits"
    role = "test"
    description = "test entry: ends its process with exit status 3"
    defaults = {}

    def run(self, mesh, curve, **params):
        import os

        os._exit(3)


def test_dask_timeout_children_serve_many_trials_and_survive_a_crash(tmp_path):
    """With a timeout every Dask worker keeps one child interpreter for trial after trial (the trials of a
    worker share a process id); a trial that kills its child fails alone, with the exit status named, and
    the next trial gets a new child."""
    study = dict(
        STUDY,
        repetitions=3,
        methods=["lawonn2014[iterations=3]", "studies-test-dask-exits", "lawonn2014[t=0.5,iterations=3]"],
    )
    s = run_study(
        study,
        store=tmp_path / "c.sqlite",
        executor=DaskExecutor(n_workers=1),
        timeout=60,
        progress=False,
    )
    assert s.counts == {"ok": 12, "failed": 6, "timeout": 0, "skipped": 0}
    rows = load_results(tmp_path / "c.sqlite")
    crashed = [r for r in rows if r["method_name"] == "studies-test-dask-exits"]
    assert all(r["status"] == "failed" and "exited with status 3" in r["error"] for r in crashed)
    from meshlines.studies import ResultsStore

    with ResultsStore(tmp_path / "c.sqlite") as st:
        pids = [r["pid"] for r in st.trial_rows() if r["status"] == "ok"]
    # one worker, six crashes: at most seven children, far fewer than the twelve trials that ran
    assert len(pids) == 12 and len(set(pids)) <= 7
    # the numbers equal the serial run's
    run_study(
        dict(study, methods=["lawonn2014[iterations=3]", "lawonn2014[t=0.5,iterations=3]"]),
        store=tmp_path / "d.sqlite",
        executor="serial",
        progress=False,
    )
    cols = [m for m in study["metrics"] if m not in TIMING_METRICS] + ["status"]
    a = {k: [v[c] for c in cols] for k, v in _table(tmp_path / "c.sqlite").items() if v["status"] == "ok"}
    b = {k: [v[c] for c in cols] for k, v in _table(tmp_path / "d.sqlite").items()}
    assert a == b
