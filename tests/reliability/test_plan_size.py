"""Huge study plans: the size is counted before anything is expanded.

A TOML grid of 10^6 combinations (2M trials) used to spend 170 s and 5.5 GB silently before the first trial.
Now :func:`meshlines.studies.config.plan_size` counts the trials from the definition alone, loading a study
warns above ``PLAN_WARN_TRIALS`` (100,000) and refuses above ``PLAN_MAX_TRIALS`` (5,000,000) before expanding,
and ``meshlines study run --dry-run`` prints the count and exits.
"""

from __future__ import annotations

import itertools
import random
import textwrap

import pytest

from meshlines.cli import main
from meshlines.studies import config
from meshlines.studies.config import (
    PLAN_MAX_TRIALS,
    PLAN_WARN_TRIALS,
    PlanSizeWarning,
    list_studies,
    load_study,
    plan_size,
    study_definition,
)


class Expanded(Exception):
    pass


@pytest.fixture
def no_expansion(monkeypatch):
    """Make any grid expansion fail: what runs under it provably counts without expanding."""

    def boom(grid):
        raise Expanded("a grid was expanded")

    monkeypatch.setattr(config, "_expand", boom)


def _huge_toml(tmp_path, n_values, reps=2):
    """A grid of n_values**3 dataset configurations x 2 methods x ``reps`` repetitions."""
    vals = ", ".join(str(0.01 * (i + 1)) for i in range(n_values))
    p = tmp_path / "huge.toml"
    p.write_text(
        textwrap.dedent(
            f"""
            name = "huge"
            seed = 1
            repetitions = {reps}
            methods = ["lawonn2014[t=0.5|0.1]"]
            [[datasets]]
            id = "g"
            generator = "wavy_grid"
            grid = {{ amplitude = [{vals}], frequency = [{vals}], jitter = [{vals}] }}
            """
        ),
        encoding="utf-8",
    )
    return p


@pytest.mark.parametrize("name", [s.name for s in list_studies()])
def test_counted_size_equals_the_plan_of_every_builtin_study(name):
    try:
        study = load_study(name)
    except (ImportError, ValueError) as e:  # a study that needs an optional package
        pytest.skip(str(e))
    assert plan_size(study_definition(name)).trials == len(study.trials())


def test_counted_size_equals_the_plan_of_random_definitions():
    rng = random.Random(3)
    for _ in range(40):
        ds = []
        for i in range(rng.randint(1, 3)):
            grid = {k: [round(0.01 * (j + 1), 3) for j in range(rng.randint(1, 3))]
                    for k in rng.sample(["amplitude", "frequency", "jitter"], rng.randint(0, 3))}  # fmt: skip
            ds.append({"id": f"d{i}", "generator": "wavy_grid", "params": {"n": 9}, "grid": grid})
        ts = "|".join(str(t) for t in rng.sample([0.5, 0.3, 0.1, 0.0], rng.randint(1, 3)))
        d = {"name": "r", "seed": 1, "repetitions": rng.randint(1, 3), "datasets": ds}
        if rng.random() < 0.7:
            d["methods"] = [f"lawonn2014[t={ts}]", "laplacian"][: rng.randint(1, 2)]
        groups = []
        for g in range(rng.randint(0 if "methods" in d else 1, 2)):
            refs = rng.sample([x["id"] for x in ds], rng.randint(1, len(ds)))
            groups.append({"id": f"g{g}", "datasets": refs, "methods": [f"lawonn2014[iterations={g + 3}]"],
                           "repetitions": rng.randint(1, 2)})  # fmt: skip
        if groups:
            d["groups"] = groups
        assert plan_size(d).trials == len(config.Study.from_dict(d).trials()), d


def test_dry_run_prints_the_size_of_a_2m_trial_plan_without_expanding(tmp_path, capsys, no_expansion):
    p = _huge_toml(tmp_path, 100, reps=1)  # 10^6 dataset configurations x 2 methods: 2M trials
    assert main(["study", "run", str(p), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "2,000,000 trials" in out and "1,000,000 dataset configurations" in out, out
    assert not (tmp_path / "results").exists()


def test_loading_a_large_plan_warns_before_expanding(tmp_path, no_expansion):
    p = _huge_toml(tmp_path, 40)  # 64,000 x 2 x 2 = 256,000 trials
    assert PLAN_WARN_TRIALS < 256_000 <= PLAN_MAX_TRIALS
    with pytest.warns(PlanSizeWarning, match="256,000 trials"), pytest.raises(Expanded):
        load_study(p)


def test_a_plan_above_the_limit_is_refused_before_expanding(tmp_path, no_expansion):
    p = _huge_toml(tmp_path, 200)  # 8M x 2 x 2
    with pytest.raises(ValueError, match="more than the limit of 5,000,000") as e:
        load_study(p)
    assert "\n" not in str(e.value) and "--dry-run" in str(e.value)


def test_small_plans_do_not_warn(recwarn):
    load_study("smoke")
    assert not [w for w in recwarn if issubclass(w.category, PlanSizeWarning)]


def test_grid_product_matches_itertools():
    grid = {"a": [1, 2, 3], "b": [1, 2], "c": [5]}
    assert config._n_grid(grid) == len(list(itertools.product(*grid.values())))
