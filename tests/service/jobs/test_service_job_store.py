"""The job package on its own: stored jobs of 0.1.0 served by the new store, the
typed record, the pass-through ``plan`` (manager -> executor -> operations.run)
and the package's import rules (no FastAPI, no private name across files)."""

from __future__ import annotations

import json
import multiprocessing as mp
import sqlite3
import subprocess
import sys
import time
from multiprocessing import Pipe
from pathlib import Path

import pytest

from service.jobs.executor import Message
from service.jobs.local_executor import ProcessExecutor
from service.jobs.manager import JobManager
from service.jobs.sqlite_store import SqliteJobStore
from service.jobs.store import JobHeader, JobRecord

ROOT = Path(__file__).resolve().parents[3]

#: The job table exactly as seatopt 0.1.0 created it (``service/jobs.py``'s
#: ``_SCHEMA``), copied literally: the fixture of the compatibility test.
V010_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    seq INTEGER PRIMARY KEY AUTOINCREMENT,
    id TEXT NOT NULL UNIQUE,
    kind TEXT NOT NULL,
    status TEXT NOT NULL,
    request TEXT NOT NULL,
    result TEXT,
    error TEXT,
    progress_done INTEGER NOT NULL DEFAULT 0,
    progress_total INTEGER NOT NULL,
    progress_unit TEXT NOT NULL,
    attempts INTEGER NOT NULL DEFAULT 0,
    message TEXT NOT NULL DEFAULT '',
    cancel_requested INTEGER NOT NULL DEFAULT 0,
    created_at TEXT NOT NULL,
    started_at TEXT,
    finished_at TEXT
);
CREATE INDEX IF NOT EXISTS jobs_status_seq ON jobs (status, seq);
"""

V010_DONE = "0a1b2c3d4e5f60718293a4b5c6d7e8f9"
V010_QUEUED = "f9e8d7c6b5a4938271605f4e3d2c1b0a"
V010_RESULT = {
    "method": "nlp",
    "status": "optimal",
    "success": True,
    "design": {
        "beam_length": 0.004000000001621543,
        "vertical_length": 0.007439999999013687,
        "horizontal_length": 0.0022000000018582277,
        "wall_thickness": 0.0020000000008798453,
        "bar_length": 0.03999999983804284,
        "spring_stiffness": 119999.99997465363,
        "theta_deg": 140.0,
    },
    "objective": 0.8724315783703875,
    "objective_name": "|Z_head/Z_0| at 4 Hz",
}
SMALL_OPTIMISE = {"starts": 1, "basins": 0}


def write_v010_db(path: Path) -> None:
    """A job database as 0.1.0 left it: a succeeded optimise job and a queued one,
    rows written with 0.1.0's column set and timestamp format."""
    db = sqlite3.connect(path, isolation_level=None)
    db.execute("PRAGMA journal_mode=WAL")
    db.executescript(V010_SCHEMA)
    db.execute(
        "INSERT INTO jobs (id, kind, status, request, result, error, progress_done, "
        "progress_total, progress_unit, attempts, message, cancel_requested, created_at, "
        "started_at, finished_at) VALUES (?, 'optimise', 'succeeded', ?, ?, NULL, 3, 3, "
        "'starts', 1, '', 0, '2026-11-02T09:15:01.250Z', '2026-11-02T09:15:01.300Z', "
        "'2026-11-02T09:15:04.875Z')",
        (V010_DONE, json.dumps({"starts": 1, "basins": 2}), json.dumps(V010_RESULT)),
    )
    db.execute(
        "INSERT INTO jobs (id, kind, status, request, progress_total, progress_unit, "
        "created_at) VALUES (?, 'optimise', 'queued', ?, 1, 'starts', "
        "'2026-11-02T09:15:05.002Z')",
        (V010_QUEUED, json.dumps(SMALL_OPTIMISE)),
    )
    db.close()


def test_jobs_stored_by_0_1_0_are_served_and_run(tmp_path, job_app):
    db = tmp_path / "jobs.sqlite3"
    write_v010_db(db)
    with job_app(db) as c:
        r = c.get(f"/v1/jobs/{V010_DONE}")
        assert r.status_code == 200, r.text
        done = r.json()
        assert done["status"] == "succeeded" and done["result"] == V010_RESULT
        assert done["request"] == {"starts": 1, "basins": 2} and done["error"] is None
        assert done["progress"] == {"done": 3, "total": 3, "unit": "starts"}
        assert done["attempts"] == 1 and done["message"] == ""
        assert done["created_at"] == "2026-11-02T09:15:01.250Z"
        assert done["finished_at"] == "2026-11-02T09:15:04.875Z"
        page = c.get("/v1/jobs").json()
        assert [j["id"] for j in page["items"]] == [V010_QUEUED, V010_DONE]
        assert page["next_cursor"] is None
        succeeded = c.get("/v1/jobs", params={"status": "succeeded"}).json()["items"]
        assert V010_DONE in [j["id"] for j in succeeded]
        assert succeeded[-1]["progress"] == done["progress"]
        # the queued job of 0.1.0 runs under the new manager
        queued = c.wait(V010_QUEUED)
        assert queued["status"] == "succeeded", queued
        assert queued["attempts"] == 1 and queued["result"]["method"] == "nlp"
        # the finished one is served unchanged
        assert c.get(f"/v1/jobs/{V010_DONE}").json() == done


def test_the_store_returns_typed_records(tmp_path):
    store = SqliteJobStore(tmp_path / "jobs.sqlite3")
    try:
        job_id = store.add("doe", {"factors": []}, 14, "runs")
        job = store.get(job_id)
        assert isinstance(job, JobRecord)
        assert (job.id, job.kind, job.status, job.request) == (
            job_id,
            "doe",
            "queued",
            {"factors": []},
        )
        assert job.result is None and job.error is None and job.cancel_requested is False
        assert (job.progress_done, job.progress_total, job.progress_unit) == (0, 14, "runs")
        with pytest.raises(AttributeError):
            job.status = "running"  # type: ignore[misc]
        assert store.mark_running(job_id)
        store.finish(job_id, "succeeded", result={"runs": []})
        job = store.get(job_id)
        assert job is not None and job.result == {"runs": []} and job.progress_done == 14
        (header,) = store.page(None, 10, None)
        assert type(header) is JobHeader and header.id == job_id and header.seq == job.seq
        assert store.get("nothing") is None
    finally:
        store.close()


# -- the plan: submit -> executor.start -> operations.run -----------------------------------


class _Done:
    """A handle that finished at once with the plan it was given as its result."""

    def __init__(self, plan) -> None:
        self.conn, self._w = Pipe(duplex=False)
        self.sentinel, self._sw = Pipe(duplex=False)
        self._w.send_bytes(b"x")
        self._sw.send_bytes(b"x")
        self.plan = plan
        self.finished = self.terminated = False
        self.cancelled_at = None

    @property
    def done(self) -> bool:
        return self.finished

    def poll(self) -> list[Message]:
        if self.finished:
            return []
        self.finished = True
        for c in (self.conn, self._w, self.sentinel, self._sw):
            c.close()
        return [Message("result", {"plan": self.plan})]

    def cancel(self) -> None: ...

    def enforce(self) -> bool:
        return False

    def kill(self) -> None:
        self.finished = True


class _Recorder:
    """An executor recording what each start was handed."""

    def __init__(self) -> None:
        self.started: list[tuple[str, dict, object]] = []

    def start(self, kind, request, plan=None):
        self.started.append((kind, request, plan))
        return _Done(plan)

    def close(self) -> None: ...


def _manager(store, executor) -> JobManager:
    return JobManager(
        store,
        workers=1,
        max_queued=10,
        max_attempts=2,
        grace=1.0,
        retry_after=1,
        executor=executor,
    )


def _wait_status(store, job_id, status="succeeded"):
    for _ in range(300):
        job = store.get(job_id)
        if job.status == status:
            return job
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} stayed {job.status}")


def test_the_manager_hands_a_jobs_plan_to_the_executor_once(tmp_path):
    store = SqliteJobStore(tmp_path / "jobs.sqlite3")
    executor = _Recorder()
    m = _manager(store, executor)
    try:
        with_plan = m.submit("doe", {"n": 1}, 1, "runs", plan={"design": [[0, 1]]})
        assert _wait_status(store, with_plan).result == {"plan": {"design": [[0, 1]]}}
        without = m.submit("doe", {"n": 2}, 1, "runs")
        assert _wait_status(store, without).result == {"plan": None}
        # a job the store holds but this manager did not take (a restart, another
        # replica, a re-queue) runs without a plan
        stored = store.add("doe", {"n": 3}, 1, "runs")  # the dispatcher polls the store
        assert _wait_status(store, stored).result == {"plan": None}
    finally:
        m.stop()
        store.close()
    assert executor.started == [
        ("doe", {"n": 1}, {"design": [[0, 1]]}),
        ("doe", {"n": 2}, None),
        ("doe", {"n": 3}, None),
    ]


class _Forked(ProcessExecutor):
    """The local executor with a fork context: the child is forked from this test
    process, so it sees the patched ``operations.run`` (the forkserver of the real
    executor pickles the same arguments)."""

    _ctx = mp.get_context("fork")


def test_the_local_executor_passes_the_plan_to_operations_run(monkeypatch):
    from service.operations import registry as operations

    def run(kind, request, *, plan=None, progress=None, should_stop=None):
        progress(1)
        return {"kind": kind, "request": request, "plan": plan, "stop": should_stop()}

    monkeypatch.setattr(operations, "run", run)
    w = _Forked(grace=1.0).start("doe", {"n": 1}, plan={"design": [[0.5, 1.0]]})
    messages = []
    for _ in range(300):
        messages += w.poll()
        if w.done:
            break
        time.sleep(0.02)
    assert [m.kind for m in messages] == ["progress", "result"], messages
    assert messages[-1].data == {
        "kind": "doe",
        "request": {"n": 1},
        "plan": {"design": [[0.5, 1.0]]},
        "stop": False,
    }


def test_operations_run_takes_a_plan_keyword():
    import inspect

    from service.operations import registry as operations

    params = inspect.signature(operations.run).parameters
    assert list(params) == ["kind", "request", "plan", "progress", "should_stop"]
    assert all(params[p].kind is inspect.Parameter.KEYWORD_ONLY for p in list(params)[2:])
    assert params["plan"].default is None


# -- import rules of the package ------------------------------------------------------------


@pytest.mark.parametrize(
    "module",
    [
        "store",
        "sqlite_store",
        "pg_store",
        "executor",
        "local_executor",
        "dask_executor",
        "manager",
    ],
)
def test_importing_a_jobs_module_loads_no_web_framework(module):
    code = (
        f"import sys, service.jobs.{module}; "
        "print(','.join(m for m in ('fastapi', 'starlette') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "", out.stdout
