"""The result record of the baselines: lazily computed ``info`` values (meshlines.baselines._result)."""

from __future__ import annotations

import copy
import json
import pickle

import pytest

from meshlines.baselines._result import LazyInfo


class Counter:
    def __init__(self, value):
        self.value, self.calls = value, 0

    def __call__(self):
        self.calls += 1
        return self.value


def make():
    d = Counter(0.25)
    info = LazyInfo({"a": 1, "b": 2}, lazy={"d": d})
    info["z"] = 3  # added after the lazy key
    return info, d


def test_membership_and_length_do_not_compute():
    info, d = make()
    assert "d" in info and "q" not in info
    assert len(info) == 4 and bool(info)
    assert bool(LazyInfo(lazy={"d": d}))  # only a lazy key: not empty
    assert d.calls == 0


@pytest.mark.parametrize(
    "read",
    [
        lambda i: i["d"],
        lambda i: i.get("d"),
        lambda i: i.get("d", 7),
        lambda i: i.setdefault("d", 7),
        lambda i: i.pop("d"),
    ],
)
def test_reading_computes_once(read):
    info, d = make()
    assert read(info) == 0.25
    info.get("d")
    info.get("d")
    assert d.calls == 1


def test_other_keys_do_not_compute():
    info, d = make()
    assert info["a"] == 1 and info.get("q") is None and info.get("q", 5) == 5
    with pytest.raises(KeyError):
        info["q"]
    with pytest.raises(KeyError):
        info.pop("q")
    assert info.pop("q", None) is None
    info["e"] = 4
    info.update(f=5)
    assert d.calls == 0


@pytest.mark.parametrize(
    "view",
    [
        list,
        lambda i: list(i.keys()),
        lambda i: list(i.items()),
        lambda i: list(i.values()),
        dict,
        lambda i: {**i},
        lambda i: json.loads(json.dumps(i)),
        lambda i: pickle.loads(pickle.dumps(i)),
        copy.copy,
        copy.deepcopy,
        lambda i: i.copy(),
        lambda i: dict(eval(repr(i))),
        lambda i: i | {},
        lambda i: {} | i,
    ],
)
def test_every_view_is_complete_and_in_order(view):
    info, d = make()
    got = view(info)
    want = {"a": 1, "b": 2, "d": 0.25, "z": 3}  # the order of a plain dict built the same way
    if isinstance(got, dict):
        assert dict(got) == want and list(got) == list(want)
    elif got and isinstance(got[0], tuple):
        assert got == list(want.items())
    elif got and got[0] == "a":
        assert got == list(want)
    else:
        assert got == list(want.values())
    assert d.calls <= 1


def test_order_is_restored_after_a_read():
    info, _ = make()
    info["d"]
    assert list(info) == ["a", "b", "d", "z"]


def test_equality():
    info, _ = make()
    assert info == {"a": 1, "b": 2, "d": 0.25, "z": 3}
    assert {"a": 1, "b": 2, "d": 0.25, "z": 3} == make()[0]
    assert make()[0] == make()[0]
    assert info != {"a": 1}


def test_storing_or_deleting_a_lazy_key_drops_its_function():
    info, d = make()
    info["d"] = 9
    assert info["d"] == 9 and dict(info)["d"] == 9
    info, d = make()
    info.update({"d": 8})
    assert info["d"] == 8 and list(info.values()).count(8) == 1
    info, d = make()
    del info["d"]
    assert "d" not in info and len(info) == 3 and dict(info) == {"a": 1, "b": 2, "z": 3}
    with pytest.raises(KeyError):
        del info["d"]
    info, d = make()
    info.clear()
    assert len(info) == 0 and dict(info) == {}
    assert d.calls == 0


def test_a_value_given_up_front_wins():
    d = Counter(1.0)
    info = LazyInfo({"d": 2.0}, lazy={"d": d})
    assert info["d"] == 2.0 and dict(info) == {"d": 2.0} and d.calls == 0


def test_copies_are_independent():
    info, d = make()
    other = info.copy()
    other["d"] = 1
    assert info["d"] == 0.25 and other["d"] == 1
    assert isinstance(other, LazyInfo)
