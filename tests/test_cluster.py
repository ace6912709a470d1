"""The batch runner's Dask backend, on a LocalCluster of 2 spawned worker processes (loopback only).

The same records as the local backend; a worker killed mid-batch and a client killed mid-batch
lose and repeat no record; workers are spawned (SAPIEN is not fork-safe) and run a SAPIEN trial
with the object's files shipped into their own cache, checked by sha256.
"""
from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import threading
import time
import types
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")
import cloudpickle  # noqa: E402 - after the skip: a dependency of distributed
import dask  # noqa: E402

from pacman_lab import cli  # noqa: E402
from pacman_lab.core import chapters  # noqa: E402
from pacman_lab.sim import batch, cluster  # noqa: E402
from pacman_lab.sim.batch import load_records, map_in_processes, run_batch, use_backend  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
# the workers need not import this test module: its trial functions travel by value
cloudpickle.register_pickle_by_value(sys.modules[__name__])


# --- trial functions ----------------------------------------------------------------------------------------
def square_trial(inp: dict) -> dict:
    x = inp["x"]
    if x == 3:
        raise RuntimeError("bad input three")
    if x == 4:
        return {"metrics": {"v": float("nan")}}
    if x == 5:
        return {"outcome": "moved", "metrics": {"speed": 1e9}}
    return {"outcome": x % 2 == 0, "metrics": {"y": x * x}, "extra": 1.5}


def logged_trial(inp: dict) -> dict:
    time.sleep(inp["sleep"])
    with open(inp["log"], "a") as f:
        f.write(f"{inp['key']} {os.getpid()}\n")
    return {"metrics": {"y": inp["x"] ** 2}}


def crashing_trial(inp: dict) -> dict:
    if inp["x"] == 2:
        os._exit(17)  # a worker dying like a segfaulting PhysX
    time.sleep(0.1)
    return {"metrics": {"y": inp["x"]}}


def pid_and_square(x: int) -> tuple[int, int]:
    if x < 0:
        raise ValueError(f"negative input {x}")
    time.sleep(0.05 * (5 - x) if x < 5 else 0)  # early items finish last: order must not follow
    return os.getpid(), x * x


def _lines(p: Path) -> list[dict]:
    return [json.loads(line) for line in p.read_text().splitlines() if line.strip()]


def _canon(rec: dict, drop=("duration",), drop_metrics=()) -> str:
    rec = {k: v for k, v in rec.items() if k not in drop}
    rec["metrics"] = {k: v for k, v in rec["metrics"].items() if k not in drop_metrics}
    return json.dumps(rec, sort_keys=True)  # NaN compares equal as text


@pytest.fixture(scope="module")
def dask_cluster(tmp_path_factory):
    """2 worker processes, each with its own (empty) cache dir: nothing shared but the code."""
    caches = tmp_path_factory.mktemp("worker-caches")
    # a trial is given up after the first worker death it is blamed for (default: the fourth), so
    # that a crashing trial costs two worker restarts here, not eight
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        lc = cluster.local_cluster(2, env={"PACMAN_LAB_CACHE": str(caches), "OMP_NUM_THREADS": "1"})
    client = cluster.connect(lc)
    client.caches, client.test_address = caches, lc.scheduler_address
    try:
        yield client
    finally:
        client.close()
        lc.close()


def _worker_pids(client) -> dict[str, int]:
    return {addr: d["pid"] for addr, d in client.run(cluster.worker_start_method).items()}


# --- tests ----------------------------------------------------------------------------------------------------
def test_workers_are_spawned_processes(dask_cluster):
    info = dask_cluster.run(cluster.worker_start_method)
    assert len(info) == 2
    assert all(d["method"] == "spawn" and d["spawned"] and d["pid"] != os.getpid() for d in info.values()), info
    assert set(dask_cluster.run(dask.config.get, "distributed.worker.profile.enabled").values()) == {False}


def test_same_records_as_the_local_backend(dask_cluster, tmp_path):
    inputs = [{"x": i} for i in range(7)]
    local = run_batch(square_trial, inputs, tmp_path / "local.jsonl", workers=1, progress=False, scheduler=False)
    dist = run_batch(square_trial, list(reversed(inputs)), tmp_path / "dask.jsonl", workers=2, progress=False,
                     scheduler=dask_cluster)
    assert [_canon(r) for r in local] == [_canon(r) for r in reversed(dist)]
    assert dist[3]["reason"] == local[3]["reason"] and dist[3]["reason"].startswith("RuntimeError: bad input three (at")
    assert dist[2]["reason"] == "unstable: non-finite value nan at result.metrics.v"
    assert sorted(r["inputs"]["x"] for r in _lines(tmp_path / "dask.jsonl")) == list(range(7))
    # resumed: nothing runs again, the cache is not appended to
    again = run_batch(square_trial, inputs, tmp_path / "dask.jsonl", workers=2, progress=False, scheduler=dask_cluster)
    assert [_canon(r) for r in again] == [_canon(r) for r in local] and len(_lines(tmp_path / "dask.jsonl")) == 7


def test_map_in_processes_on_the_cluster_keeps_order_and_raises(dask_cluster):
    pids = set(_worker_pids(dask_cluster).values())
    out = list(map_in_processes(pid_and_square, range(6), workers=2, scheduler=dask_cluster))
    assert [v for _, v in out] == [x * x for x in range(6)]
    assert {p for p, _ in out} <= pids
    with pytest.raises(ValueError, match="negative input -1"):
        list(map_in_processes(pid_and_square, [1, -1, 2], workers=2, scheduler=dask_cluster))


def test_use_backend_workers_sets_the_local_pool_size(monkeypatch, tmp_path):
    """The CLI's --workers: every local pool gets N processes, whatever the call asks."""
    import concurrent.futures as cf

    sizes = []

    def pool(trial_fn, todo, workers, max_abs, finish):
        sizes.append(workers)
        for k, i in todo:
            finish(batch._execute(trial_fn, k, i, max_abs))

    class Pool(cf.ThreadPoolExecutor):  # records the size asked for; threads stand in for processes
        def __init__(self, max_workers, mp_context):
            sizes.append((max_workers, mp_context.get_start_method()))
            super().__init__(max_workers)

    monkeypatch.setattr(batch, "_run_pool", pool)
    monkeypatch.setattr(batch.cf, "ProcessPoolExecutor", Pool)
    with use_backend(workers=3):
        recs = run_batch(square_trial, [{"x": 1}], tmp_path / "c.jsonl", workers=1, progress=False)
        out = list(map_in_processes(pid_and_square, range(4), workers=1))
    assert sizes == [3, (3, "spawn")] and recs[0]["metrics"] == {"y": 1, "extra": 1.5}
    assert [v for _, v in out] == [0, 1, 4, 9]
    assert list(map_in_processes(pid_and_square, range(2), workers=1)) == [(os.getpid(), 0), (os.getpid(), 1)]
    assert sizes == [3, (3, "spawn")]  # outside the block: the call's own size (1: in this process)
    with pytest.raises(ValueError, match=r"^workers must be an integer >= 1 \(1: in this process\), got 0$"):
        with use_backend(workers=0):
            pass


def test_worker_killed_mid_batch_loses_and_repeats_nothing(dask_cluster, tmp_path):
    cache, log = tmp_path / "kill.jsonl", tmp_path / "ran.txt"
    before = _worker_pids(dask_cluster)
    inputs = [{"key": f"t{i:02d}", "x": i, "sleep": 0.3, "log": str(log)} for i in range(12)]
    killed = []

    def kill_a_worker():
        t0 = time.time()
        while time.time() - t0 < 60 and not (cache.exists() and len(cache.read_text().splitlines()) >= 3):
            time.sleep(0.02)
        pid = sorted(before.values())[0]
        os.kill(pid, signal.SIGKILL)  # a segfault of the worker, mid-trial
        killed.append(pid)

    threading.Thread(target=kill_a_worker, daemon=True).start()
    recs = run_batch(logged_trial, inputs, cache, workers=2, progress=False, scheduler=dask_cluster)
    assert killed
    assert [r["status"] for r in recs] == ["ok"] * 12
    assert sorted(r["key"] for r in _lines(cache)) == [f"t{i:02d}" for i in range(12)]  # each exactly once
    ran = [line.split() for line in log.read_text().splitlines()]
    assert {k for k, _ in ran} == {r["key"] for r in recs}
    assert len(ran) - len({k for k, _ in ran}) <= 1  # at most the trial on the killed worker ran twice
    t0 = time.time()  # the nanny replaces the dead process
    while time.time() - t0 < 60 and len(after := _worker_pids(dask_cluster)) < 2:
        time.sleep(0.2)
    assert len(after) == 2 and killed[0] not in after.values()


def test_trial_that_kills_its_worker_is_recorded_failed(dask_cluster, tmp_path):
    cache = tmp_path / "crash.jsonl"
    recs = run_batch(crashing_trial, [{"x": i} for i in range(5)], cache, workers=2, progress=False,
                     scheduler=dask_cluster)
    assert [r["status"] for r in recs] == ["ok", "ok", "failed", "ok", "ok"]
    assert recs[2]["reason"] == "worker process died (crash or kill) while running this trial alone"
    assert [r["metrics"] for r in recs if r["status"] == "ok"] == [{"y": x} for x in (0, 1, 3, 4)]
    assert sorted(r["inputs"]["x"] for r in _lines(cache)) == list(range(5))


# the client script of the local runner's kill test: with $PACMAN_LAB_SCHEDULER set it runs on the cluster
from test_batch import SCRIPT as CLIENT  # noqa: E402


def test_killed_client_resumes_every_key_exactly_once(dask_cluster, tmp_path):
    script, cache, log = tmp_path / "job.py", tmp_path / "client.jsonl", tmp_path / "ran.txt"
    script.write_text(CLIENT)
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               PACMAN_LAB_SCHEDULER=dask_cluster.test_address)
    cmd = [sys.executable, str(script), str(cache), str(log)]
    proc = subprocess.Popen(cmd, env=env, start_new_session=True)
    t0 = time.time()
    while time.time() - t0 < 60 and not (cache.exists() and len(cache.read_text().splitlines()) >= 4):
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the client, mid-batch; the cluster keeps running
    proc.wait()
    n_before = len(load_records(cache))
    assert 4 <= n_before < 16, n_before
    subprocess.run(cmd, env=env, check=True, timeout=120)
    keys = [r["key"] for r in _lines(cache)]
    assert sorted(keys) == [f"t{i:02d}" for i in range(16)]  # every key exactly once
    ran = log.read_text().split()
    # only the trials the workers held at the kill may have run twice: with the scheduler's
    # worker-saturation (1.1) a one-thread worker holds up to 2 (running, next)
    assert len(ran) - len(set(ran)) <= 4 and set(ran) == set(keys)
    assert all(r["status"] == "ok" and r["metrics"]["y"] == r["inputs"]["x"] ** 2 for r in _lines(cache))


def test_sapien_trial_on_the_cluster_with_shipped_assets(dask_cluster, tmp_path, monkeypatch):
    """The chapters' path (``sim.grasp_trials.run_trials``, the scheduler from the environment):
    the A.1 trial builds its SAPIEN scene on a worker, from the scan shipped into the worker's cache."""
    from pacman_lab.objects.database import MANIFEST, COMMIT, sha256_file
    from pacman_lab.sim.grasp_trials import run_trials
    from pacman_lab.softhand_grasping import _trial_input
    from pacman_lab.softhand_grasping.physics import PhysicsParams

    ph = PhysicsParams().with_(phase1=0.05, phase2=0.02)
    T = np.eye(4)
    T[2, 3] = 0.15  # palm 15 cm above the cup: the hand closes on nothing
    inputs = [_trial_input("cup", T, ph, stage="cluster-test", point=0, rot=0)]
    monkeypatch.setenv(batch.SCHEDULER_VAR, dask_cluster.test_address)
    (rec,) = run_trials(inputs, tmp_path, "remote", workers=2, progress=False)
    assert (rec["status"], rec["outcome"], rec["reason"]) == ("ok", "out_of_reach", None)
    scan = dask_cluster.caches / "objects" / COMMIT / MANIFEST["cyl_w_closed_handle"].path
    assert sha256_file(scan) == MANIFEST["cyl_w_closed_handle"].sha256
    assert list((dask_cluster.caches / "decomp").glob("*.npz"))
    assert rec["metrics"]["sim_time"] > 0 and rec["metrics"]["n_contacts"] == 0, rec["metrics"]


def test_install_assets_checks_the_hash(tmp_path):
    data = b"solid cup\n"
    sha = hashlib.sha256(data).hexdigest()
    good = cluster.AssetFile("objects/x/cup.stl", sha, data)
    assert cluster.install_assets([good], tmp_path) == [str(tmp_path / "objects/x/cup.stl")]
    assert cluster.install_assets([good], tmp_path) == []  # already there with that hash: kept
    bad = cluster.AssetFile("decomp/cup.npz", sha, b"solid cuP\n")
    got = hashlib.sha256(b"solid cuP\n").hexdigest()
    with pytest.raises(cluster.AssetError) as e:
        cluster.install_assets([bad], tmp_path)
    assert str(e.value) == f"asset decomp/cup.npz: the bytes received have sha256 {got}, expected {sha}; not installed"
    assert not (tmp_path / "decomp").exists()
    with pytest.raises(cluster.AssetError, match=r"^asset \.\./x: not a path inside the cache$"):
        cluster.install_assets([cluster.AssetFile("../x", sha, data)], tmp_path)


def test_trial_assets_are_the_scan_and_its_decompositions():
    from pacman_lab.objects.database import MANIFEST, COMMIT

    files = cluster.trial_assets([{"object": "cup", "x": 1}, {"nested": {"objects": ["cup", "colander"]}}])
    entry = MANIFEST["cyl_w_closed_handle"]
    assert files[0].relpath == f"objects/{COMMIT}/{entry.path}" and files[0].sha256 == entry.sha256
    assert hashlib.sha256(files[0].data).hexdigest() == entry.sha256
    assert [f.relpath.split("/")[0] for f in files[1:]] == ["decomp"] * (len(files) - 1) and len(files) > 1
    assert all(hashlib.sha256(f.data).hexdigest() == f.sha256 for f in files)
    assert cluster.trial_assets([{"object": "colander"}, {"x": "cup"}]) == []  # procedural; not an object key


class FakeParams:
    @classmethod
    def fast(cls):
        return cls()

    paper = fast


def test_cli_scheduler_runs_the_chapter_trials_on_the_cluster(dask_cluster, tmp_path, monkeypatch, capsys):
    pids = set(_worker_pids(dask_cluster).values())
    seen = {}

    def run(params, out, progress):
        seen["recs"] = run_batch(logged_trial, [{"key": f"c{i}", "x": i, "sleep": 0.0, "log": str(tmp_path / "log")}
                                                 for i in range(4)],
                                 out / "trials.jsonl", workers=2, progress=progress)
        return {}

    monkeypatch.setattr(chapters.Chapter, "load", lambda self: types.SimpleNamespace(Params=FakeParams, run=run))
    monkeypatch.setattr(cli, "write_report", lambda out, *a: Path(out) / "report.md")
    addr = dask_cluster.test_address
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path), "--quiet", "--scheduler", addr]) == 0
    assert [(r["status"], r["reason"]) for r in seen["recs"]] == [("ok", None)] * 4
    assert {int(line.split()[1]) for line in (tmp_path / "log").read_text().splitlines()} <= pids
    assert batch.scheduler_for() is None  # the run's backend ends with it
    assert dask_cluster.status == "running"  # and closes only a client it opened


def test_cli_unreachable_scheduler_and_bad_workers(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 0.5)
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path), "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert err == ("pacman-lab: cannot reach the Dask scheduler at tcp://127.0.0.1:9: "
                   "ConnectionRefusedError: [Errno 111] Connection refused\n"), err
    assert not (tmp_path / "fast" / "softhand_grasping" / "report.md").exists()
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path), "--scheduler", "nonsense"]) == 2
    assert capsys.readouterr().err == ("pacman-lab: not a Dask scheduler address: 'nonsense' (missing port number "
                                       "in address 'nonsense'); give e.g. tcp://127.0.0.1:8786\n")
    with pytest.raises(SystemExit) as e:
        cli.main(["run", "softhand_grasping", "--workers", "0"])
    assert e.value.code == 2
    assert capsys.readouterr().err.endswith(
        "pacman-lab run: error: argument --workers: must be an integer >= 1 (1: in this process), got '0'\n")
