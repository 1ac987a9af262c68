"""Suites on a Dask cluster: a LocalCluster on loopback, started by the test itself."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recorder.suite import run_suite
from replay.diff import diff_runs
from replay.reader import read_log

from .conftest import SCENES, movplan_process

distributed = pytest.importorskip("distributed", reason="the cluster extra is not installed")


@pytest.fixture(scope="module")
def cluster() -> object:
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as c:
        yield c


def test_cluster_results_equal_the_local_runner(cluster: object, tmp_path: Path) -> None:
    scenes = [SCENES / "paper" / "fig4.json", SCENES / "examples" / "chain.json"]
    local, ok_local = run_suite(scenes, [0, 1], tmp_path / "local", workers=1)
    remote, ok_remote = run_suite(
        scenes, [0, 1], tmp_path / "remote", scheduler=cluster.scheduler_address
    )  # type: ignore[attr-defined]
    assert ok_local and ok_remote
    keys = ("scene", "seed", "status", "cost_total", "counters", "log", "lower_bound")
    assert [{k: r[k] for k in keys} for r in remote] == [{k: r[k] for k in keys} for r in local]
    for r in local:
        a = read_log(tmp_path / "local" / r["log"])
        b = read_log(tmp_path / "remote" / r["log"])
        assert diff_runs(a, b).equivalent
    summary = json.loads((tmp_path / "remote" / "summary.json").read_text())
    assert summary["complete"] is True and len(summary["runs"]) == 4
    assert not list((tmp_path / "remote").glob(".*partial"))


def test_a_failing_task_is_reported_not_dropped(cluster: object, tmp_path: Path) -> None:
    import recorder.suite as suite

    good = SCENES / "paper" / "fig4.json"
    # a run the worker cannot do (the planner refuses a negative seed) comes back failed
    rows, complete = suite.run_suite(
        [good],
        [0, -1],
        tmp_path / "out",
        scheduler=cluster.scheduler_address,  # type: ignore[attr-defined]
        retries=1,
    )
    assert complete
    by_seed = {r["seed"]: r for r in rows}
    assert by_seed[0]["status"] == "success"
    assert by_seed[-1]["status"] == "failed"
    assert "error" in by_seed[-1]


def test_ctrl_c_cancels_and_leaves_an_incomplete_summary(cluster: object, tmp_path: Path) -> None:
    import signal
    import time

    out = tmp_path / "runs"
    proc = movplan_process(
        "suite",
        str(SCENES / "bench"),
        # far more runs than can finish between the first log and the signal: on a fast
        # machine 40 runs once did, and the suite completed before Ctrl-C
        "--seeds",
        "0..99",
        "--out",
        str(out),
        "--scheduler",
        cluster.scheduler_address,  # type: ignore[attr-defined]
    )
    deadline = time.monotonic() + 120
    while not (out.exists() and any(p.suffix == ".mcap" for p in out.iterdir())):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False
    logs = {p.name for p in out.glob("*.mcap")}
    assert 0 < len(summary["runs"]) < 500
    assert {r["log"] for r in summary["runs"] if r["status"] != "failed"} <= logs
    for name in logs:
        read_log(out / name)  # every log left behind is finished and readable
