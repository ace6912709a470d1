"""The whole-chapter run cache: reuse on the same key, recompute on any change."""
from dataclasses import dataclass

import pytest

from pacman_lab.core import runcache


@dataclass
class ToyParams:
    n: int = 3
    seed: int = 1


@dataclass
class ToyResults:
    total: int


def _toy(calls):
    @runcache.cached_run("soft_rrt")
    def run(params, out=None, progress=True):
        calls.append(params.n)
        return ToyResults(sum(range(params.n)))
    return run


def test_same_key_reuses_and_says_so(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv(runcache.REUSE_VAR, raising=False)
    calls = []
    run = _toy(calls)
    a = run(ToyParams(), out=tmp_path)
    assert a.run_cache["reused_from"] is None and a.run_cache["duration_s"] >= 0
    b = run(ToyParams(), out=tmp_path, progress=True)
    assert calls == [3] and b.total == a.total == 3
    path = runcache.cache_path(tmp_path, "soft_rrt", ToyParams())
    assert b.run_cache["reused_from"] == path.relative_to(tmp_path).as_posix() == f"_run/{path.name}"
    assert str(tmp_path) not in repr(b.run_cache)  # no machine path in what reports print
    assert "reusing the run computed" in capsys.readouterr().out


def test_changed_params_or_reuse_off_recompute(tmp_path, monkeypatch):
    calls = []
    run = _toy(calls)
    run(ToyParams(), out=tmp_path)
    run(ToyParams(n=4), out=tmp_path)
    assert calls == [3, 4]
    monkeypatch.setenv(runcache.REUSE_VAR, "0")
    run(ToyParams(), out=tmp_path)
    assert calls == [3, 4, 3]


def test_no_out_means_no_cache(tmp_path):
    calls = []
    run = _toy(calls)
    run(ToyParams(), out=None)
    run(ToyParams(), out=None)
    assert calls == [3, 3]


def test_unreadable_cache_is_reported_and_recomputed(tmp_path):
    calls = []
    run = _toy(calls)
    run(ToyParams(), out=tmp_path)
    path = runcache.cache_path(tmp_path, "soft_rrt", ToyParams())
    path.write_bytes(b"not a pickle")
    with pytest.warns(UserWarning, match=r"unreadable run cache .*\.pkl .*recomputing"):
        r = run(ToyParams(), out=tmp_path)
    assert calls == [3, 3] and r.total == 3


def test_key_follows_the_chapters_code_not_the_others():
    # A.2 runs its grasps in A.1's harness, so A.1's source is part of A.2's key; A.7 is not
    assert runcache.chapter_dependencies("box_grasping") == {"box_grasping", "softhand_grasping"}
    assert runcache.chapter_dependencies("contact_optimisation") == {"contact_optimisation"}
    assert runcache.run_key("soft_rrt", ToyParams()) != runcache.run_key("contact_optimisation", ToyParams())
    assert runcache.run_key("soft_rrt", ToyParams()) == runcache.run_key("soft_rrt", ToyParams())
