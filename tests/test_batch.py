"""Batch runner: resume after a kill, failures recorded, never stops the batch."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from pacman_lab.sim.batch import check_finite, default_key, load_records, map_in_processes, run_batch

REPO = Path(__file__).resolve().parents[1]


# --- trial functions (top level: picklable for the spawn pool) -------------------------------
def square_trial(inp: dict) -> dict:
    x = inp["x"]
    if x == 3:
        raise RuntimeError("bad input three")
    if x == 4:
        return {"metrics": {"v": float("nan")}}
    if x == 5:
        return {"outcome": "moved", "metrics": {"speed": 1e9}}
    return {"outcome": x % 2 == 0, "metrics": {"y": x * x}, "extra": 1.5}


def logging_trial(inp: dict) -> dict:
    with open(inp["log"], "a") as f:
        f.write(f"{inp['key']}\n")
    return {"metrics": {"y": inp["x"] * 2}}


def crashing_trial(inp: dict) -> dict:
    if inp["x"] == 2:
        os._exit(17)  # a worker dying like a segfaulting PhysX
    time.sleep(0.05)
    return {"metrics": {"y": inp["x"]}}


def pid_and_square(x: int) -> tuple[int, int]:
    if x < 0:
        raise ValueError(f"negative input {x}")
    time.sleep(0.05 * (5 - x) if x < 5 else 0)  # early items finish last: order must not follow
    return os.getpid(), x * x


def _lines(p: Path) -> list[dict]:
    return [json.loads(line) for line in p.read_text().splitlines() if line.strip()]


def test_in_process_records_failures_and_never_stops(tmp_path):
    cache = tmp_path / "c.jsonl"
    recs = run_batch(square_trial, [{"x": i} for i in range(7)], cache, workers=1, progress=False)
    assert [r["inputs"]["x"] for r in recs] == list(range(7))
    st = {r["inputs"]["x"]: (r["status"], r["reason"]) for r in recs}
    assert st[0] == ("ok", None) and st[6] == ("ok", None)
    assert st[3][0] == "failed" and st[3][1].startswith("RuntimeError: bad input three")
    assert st[4] == ("failed", "unstable: non-finite value nan at result.metrics.v")
    assert st[5] == ("failed", "unstable: exploding value 1e+09 at result.metrics.speed (|x| > 1e+06)")
    ok = recs[2]
    assert ok["outcome"] is True and ok["metrics"] == {"y": 4, "extra": 1.5}
    assert set(ok) == {"key", "inputs", "outcome", "metrics", "status", "reason", "duration"}
    assert ok["duration"] >= 0
    assert len(_lines(cache)) == 7


def test_resume_skips_finished_and_retry_failed(tmp_path):
    cache, log = tmp_path / "c.jsonl", tmp_path / "log.txt"
    inputs = [{"key": f"k{i}", "x": i, "log": str(log)} for i in range(5)]
    run_batch(logging_trial, inputs[:3], cache, workers=1, progress=False)
    recs = run_batch(logging_trial, inputs, cache, workers=1, progress=False)
    assert [r["key"] for r in recs] == [f"k{i}" for i in range(5)]
    assert log.read_text().split() == [f"k{i}" for i in range(5)]  # nothing ran twice
    assert [r["key"] for r in _lines(cache)] == [f"k{i}" for i in range(5)]
    # failed trials are finished too (skipped) unless retry_failed
    c2 = tmp_path / "c2.jsonl"
    run_batch(square_trial, [{"x": 3}, {"x": 2}], c2, workers=1, progress=False)
    run_batch(square_trial, [{"x": 3}, {"x": 2}], c2, workers=1, progress=False)
    assert len(_lines(c2)) == 2
    recs = run_batch(square_trial, [{"x": 3}, {"x": 2}], c2, workers=1, progress=False, retry_failed=True)
    assert len(_lines(c2)) == 3 and recs[0]["status"] == "failed"


def test_bad_keys_and_truncated_line(tmp_path):
    with pytest.raises(ValueError, match=r"run_batch: duplicate trial keys \['a'\]"):
        run_batch(square_trial, [{"key": "a", "x": 1}, {"key": "a", "x": 2}], tmp_path / "d.jsonl",
                  workers=1, progress=False)
    assert default_key({"x": 1, "y": 2}) == default_key({"y": 2, "x": 1})
    assert check_finite({"a": [1, 2, float("inf")]}) == "non-finite value inf at result.a[2]"
    cache = tmp_path / "t.jsonl"
    run_batch(square_trial, [{"x": 0}], cache, workers=1, progress=False)
    with open(cache, "a") as f:
        f.write('{"key": "half-writ')  # what a kill during a write leaves
    assert set(load_records(cache)) == {default_key({"x": 0})}
    run_batch(square_trial, [{"x": 0}, {"x": 1}], cache, workers=1, progress=False)
    assert [r["inputs"]["x"] for r in _lines(cache)] == [0, 1]  # parseable again, nothing lost


def test_spawn_pool_two_workers(tmp_path):
    cache = tmp_path / "p.jsonl"
    recs = run_batch(square_trial, [{"x": i} for i in range(7)], cache, workers=2, progress=False)
    assert [r["status"] for r in recs] == ["ok", "ok", "ok", "failed", "failed", "failed", "ok"]
    assert sorted(r["inputs"]["x"] for r in _lines(cache)) == list(range(7))


def test_map_in_processes_keeps_order_and_raises():
    one = list(map_in_processes(pid_and_square, range(6), workers=1))
    two = list(map_in_processes(pid_and_square, range(6), workers=2))
    assert [v for _, v in one] == [v for _, v in two] == [x * x for x in range(6)]
    assert {p for p, _ in one} == {os.getpid()}
    assert os.getpid() not in {p for p, _ in two}  # ran in the spawned workers
    with pytest.raises(ValueError, match="negative input -1"):
        list(map_in_processes(pid_and_square, [1, -1, 2], workers=2))


def test_dead_worker_is_isolated_and_recorded(tmp_path):
    cache = tmp_path / "crash.jsonl"
    recs = run_batch(crashing_trial, [{"x": i} for i in range(5)], cache, workers=2, progress=False)
    st = [r["status"] for r in recs]
    assert st == ["ok", "ok", "failed", "ok", "ok"]
    assert recs[2]["reason"] == "worker process died (crash or kill) while running this trial alone"
    assert sorted(r["inputs"]["x"] for r in _lines(cache)) == list(range(5))


SCRIPT = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from pacman_lab.sim.batch import run_batch

    def trial(inp):
        time.sleep(0.15)
        with open(inp["log"], "a") as f:
            f.write(inp["key"] + "\\n")
        return {"metrics": {"y": inp["x"] ** 2}}

    if __name__ == "__main__":
        cache, log = Path(sys.argv[1]), sys.argv[2]
        inputs = [{"key": f"t{i:02d}", "x": i, "log": log} for i in range(16)]
        run_batch(trial, inputs, cache, workers=2, progress=False)
    """
)


def test_killed_run_resumes_every_key_exactly_once(tmp_path):
    script, cache, log = tmp_path / "job.py", tmp_path / "kill.jsonl", tmp_path / "ran.txt"
    script.write_text(SCRIPT)
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    cmd = [sys.executable, str(script), str(cache), str(log)]
    proc = subprocess.Popen(cmd, env=env, start_new_session=True)
    t0 = time.time()
    while time.time() - t0 < 90:  # normally ~3 s; generous for a loaded machine
        if cache.exists() and len(cache.read_text().splitlines()) >= 4:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the runner and its workers, mid-batch
    proc.wait()
    n_before = len(load_records(cache))
    assert 4 <= n_before < 16, n_before
    subprocess.run(cmd, env=env, check=True, timeout=180)
    keys = [r["key"] for r in _lines(cache)]
    assert sorted(keys) == [f"t{i:02d}" for i in range(16)]  # every key exactly once
    ran = log.read_text().split()
    # only trials in flight at the kill (at most 2 workers) may have run twice
    assert len(ran) - len(set(ran)) <= 2 and set(ran) == set(keys)
    assert all(r["status"] == "ok" and r["metrics"]["y"] == r["inputs"]["x"] ** 2 for r in _lines(cache))


def slow_trial(inp: dict) -> dict:
    time.sleep(0.2 if inp["x"] < 2 else 60)  # 2 and 3 are in flight when Ctrl-C comes
    return {"metrics": {"y": inp["x"]}}


def test_ctrl_c_stops_the_pool_and_keeps_finished_trials(tmp_path):
    """SIGINT to this process mid-batch: KeyboardInterrupt at once (the trials in flight are not
    waited for), no worker left, whole lines only, and the rest runs on resume."""
    import multiprocessing
    import threading

    cache = tmp_path / "int.jsonl"
    sent = []
    before = set(multiprocessing.active_children())  # children of earlier tests are not ours

    def interrupt_after_two_records():
        t0 = time.time()
        while time.time() - t0 < 120:
            if cache.exists() and len(cache.read_text().splitlines()) >= 2:
                break
            time.sleep(0.02)
        time.sleep(0.5)  # trials 2 and 3 are running
        sent.append(time.time())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt_after_two_records, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        run_batch(slow_trial, [{"x": i} for i in range(6)], cache, workers=2, progress=False)
    assert time.time() - sent[0] < 20  # not the 60 s of the trials in flight
    assert set(multiprocessing.active_children()) - before == set()  # the workers were stopped, not left running
    assert sorted(load_records(cache)) == sorted(default_key({"x": i}) for i in range(2))
    assert cache.read_bytes().endswith(b"\n")
