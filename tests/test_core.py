"""Run modes, seeds, paper values, tables and reports."""
import json

import numpy as np
import pytest

from pacman_lab.core import modes, paper_values, seeds
from pacman_lab.core.chapters import CHAPTERS, by_name
from pacman_lab.core.report import Comparison, provenance, to_jsonable
from pacman_lab.core.tables import comparison_table, fmt, markdown_table


def test_mode_from_environment(monkeypatch):
    monkeypatch.delenv("PACMAN_LAB_MODE", raising=False)
    assert modes.current_mode() == "fast"
    monkeypatch.setenv("PACMAN_LAB_MODE", "paper")
    assert modes.current_mode() == "paper"
    monkeypatch.setenv("PACMAN_LAB_MODE", "quick")
    with pytest.raises(ValueError, match=r"PACMAN_LAB_MODE='quick' is not a run mode: choose one of fast, paper"):
        modes.current_mode()


def test_params_for_picks_the_classmethod():
    class P:
        @classmethod
        def fast(cls):
            return "small"

        @classmethod
        def paper(cls):
            return "large"

    assert modes.params_for(P, "fast") == "small"
    assert modes.params_for(P, "paper") == "large"
    with pytest.raises(ValueError, match="unknown run mode 'huge'"):
        modes.params_for(P, "huge")


def test_output_dir(monkeypatch, tmp_path):
    monkeypatch.setenv("PACMAN_LAB_OUT", str(tmp_path))
    d = modes.output_dir("x", "fast")
    assert d == tmp_path / "fast" / "x" and d.is_dir()


def test_seed_streams_are_reproducible_and_independent():
    a = seeds.rng(7, "cup", 3).random(5)
    b = seeds.rng(7, "cup", 3).random(5)
    c = seeds.rng(7, "cup", 4).random(5)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert seeds.derived_seed(7, "x") == seeds.derived_seed(7, "x") < 2**32
    with pytest.raises(ValueError):
        seeds.rng(7, -1)


def test_paper_values_carry_references():
    vals = list(paper_values.iter_values())
    assert len(vals) > 100
    for key, v in vals:
        assert v.ref.startswith("A."), key
    t1 = paper_values.A1["table1"]
    assert t1["pot"]["successful_postures"].value == 138
    assert paper_values.A2["table1"]["average"]["mvbb_method"].value == 77.61
    assert paper_values.A7["task3"]["n"].value == 12585
    # A.2's old-method average is the mean of its four rows (a check on our transcription); the
    # MVBB average is not, and the implied kettle share is recorded.
    four = ("colander", "cup", "plate", "pot")
    old = [paper_values.A2["table1"][o]["old_method"].value for o in four]
    new = [paper_values.A2["table1"][o]["mvbb_method"].value for o in four]
    assert abs(np.mean(old) - 18.81) < 0.01 and abs(np.mean(new) - 77.61) > 4
    assert abs(paper_values.A2["implied_kettle_mvbb"].value - 96.39) < 0.01


def test_tables():
    assert fmt((1, 57)) == "1-57" and fmt(0.5) == "0.5" and fmt(None) == "–" and fmt(float("nan")) == "n/a"
    assert fmt(float("inf")) == "∞" and fmt(-float("inf")) == "-∞"
    t = markdown_table(["a", "b"], [(1, "x|y")])
    assert t.splitlines()[2] == "| 1 | x\\|y |"
    with pytest.raises(ValueError, match="table row has 1 cells, the header has 2"):
        markdown_table(["a", "b"], [(1,)])
    c = Comparison("postures", paper_values.A1["table1"]["cup"]["successful_postures"], 12)
    assert c.ref == "A.1 Table I" and c.unit == "postures"
    assert "| postures | 30 | 12 |" in comparison_table([c])


def test_provenance_is_json():
    p = provenance(mode="fast", seed=3, duration_s=1.234)
    json.dumps(p)
    assert p["mode"] == "fast" and p["seed"] == 3 and p["duration_s"] == 1.23
    assert p["cpu"].count(", ") >= 1 and p["cpu"].rsplit(", ", 1)[1] in ("avx512f", "avx2", "avx", "sse4_2", "none", "unknown")
    assert to_jsonable({"a": np.arange(2), "b": (np.float64(1.5),), "c": float("nan")}) == {"a": [0, 1], "b": [1.5], "c": None}


def test_chapters_registry():
    assert by_name("A.1").name == "softhand_grasping" and by_name("1.2.7").name == "contact_optimisation"
    with pytest.raises(KeyError, match="unknown chapter 'nope'"):
        by_name("nope")
    assert len({c.notebook for c in CHAPTERS}) == len(CHAPTERS)


def test_checks_split_invariants_from_claims():
    from pacman_lab.core.report import assert_checks, split_checks

    checks = {"energy conserved": True, "claim_mvbb_beats_old": False}
    inv, claims = split_checks(checks)
    assert inv == {"energy conserved": True} and claims == {"claim_mvbb_beats_old": False}
    md = assert_checks(checks)
    assert "does not hold here: claim_mvbb_beats_old" in md
    with pytest.raises(AssertionError, match="invariants that do not hold: energy conserved"):
        assert_checks({"energy conserved": False, "claim_x": True})


def test_write_benchmark_adds_provenance(monkeypatch, tmp_path):
    from pacman_lab.core import paths
    from pacman_lab.core.report import write_benchmark

    monkeypatch.setattr(paths, "REPO_ROOT", tmp_path)
    path = write_benchmark("demo", {"ratio": np.float64(2.5), "rows": [np.int64(3)]}, duration_s=1.234)
    assert path == tmp_path / "benchmarks" / "results" / "demo.json"
    body = json.loads(path.read_text())
    assert body["ratio"] == 2.5 and body["rows"] == [3]
    assert body["provenance"]["duration_s"] == 1.23 and "git_commit" in body["provenance"]
