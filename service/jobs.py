"""Persisted jobs: an SQLite store (WAL) and the dispatcher that runs them.

Guarantees (tested with a real server killed by SIGKILL):

* a job is committed (``synchronous=FULL``) before its 202 is sent, so no
  accepted job is lost;
* a result is committed once, when the job finishes, and served unchanged
  afterwards;
* a job found ``running`` at start-up (the server stopped during it) is
  re-queued while its attempts are below ``max_job_attempts`` (every operation
  is seeded, so the re-run reproduces the result), otherwise it is reported
  ``interrupted`` with the reason.
"""

from __future__ import annotations

import json
import logging
import sqlite3
import threading
import time
import uuid
from datetime import UTC, datetime
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any, cast

from .executor import NOT_STARTED, Executor, Message, ProcessExecutor, Worker
from .problems import Conflict, NotFound, TooBusy, problem

__all__ = ["FINAL", "JobStore", "JobManager"]

_log = logging.getLogger("seatopt.jobs")

FINAL = ("succeeded", "failed", "cancelled", "interrupted")

_SCHEMA = """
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


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


#: A note on why a queued job waits ("queued: ...") is true only while it is
#: queued: starting the job clears it (other messages, e.g. why it was re-queued,
#: stay).
#: (substr, not LIKE: the same SQL in SQLite and in PostgreSQL's %s paramstyle)
_CLEAR_WAIT_NOTE = "message = CASE WHEN substr(message, 1, 7) = 'queued:' THEN '' ELSE message END"


class JobStore:
    """Jobs in an SQLite file (WAL, every commit synced)."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        if self.path != ":memory:":
            Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        self._db = sqlite3.connect(
            self.path, timeout=30, isolation_level=None, check_same_thread=False
        )
        self._db.row_factory = sqlite3.Row
        self._lock = threading.Lock()
        with self._lock:
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=FULL")
            self._db.executescript(_SCHEMA)

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def _exec(self, sql: str, args: tuple = ()) -> sqlite3.Cursor:
        with self._lock:
            return self._db.execute(sql, args)

    def add(self, kind: str, request: dict[str, Any], total: int, unit: str) -> str:
        job_id = uuid.uuid4().hex
        self._exec(
            "INSERT INTO jobs (id, kind, status, request, progress_total, "
            "progress_unit, created_at) VALUES (?, ?, 'queued', ?, ?, ?, ?)",
            (job_id, kind, json.dumps(request, allow_nan=False), total, unit, _now()),
        )
        return job_id

    def get(self, job_id: str) -> sqlite3.Row | None:
        return self._exec("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()

    def count(self, status: str) -> int:
        return self._exec("SELECT COUNT(*) FROM jobs WHERE status = ?", (status,)).fetchone()[0]

    def page(self, status: str | None, limit: int, before: int | None) -> list[sqlite3.Row]:
        """Newest first, ``seq < before``."""
        where: list[str] = []
        args: list[str | int] = []
        if status:
            where.append("status = ?")
            args.append(status)
        if before is not None:
            where.append("seq < ?")
            args.append(before)
        sql = (
            "SELECT seq, id, kind, status, progress_done, progress_total, progress_unit, "
            "attempts, message, created_at, started_at, finished_at FROM jobs"
            + (" WHERE " + " AND ".join(where) if where else "")
            + " ORDER BY seq DESC LIMIT ?"
        )
        return self._exec(sql, (*args, limit)).fetchall()

    def next_queued(self, exclude: set[str]) -> sqlite3.Row | None:
        rows = self._exec(
            "SELECT id, kind, request, attempts FROM jobs WHERE status = "
            "'queued' ORDER BY seq LIMIT ?",
            (len(exclude) + 1,),
        ).fetchall()
        return next((r for r in rows if r["id"] not in exclude), None)

    def mark_running(self, job_id: str) -> bool:
        """queued -> running; False if it is no longer queued (cancelled meanwhile)."""
        cur = self._exec(
            "UPDATE jobs SET status = 'running', attempts = attempts + 1, "
            f"started_at = ?, progress_done = 0, {_CLEAR_WAIT_NOTE} WHERE id = ? AND status = "
            "'queued'",
            (_now(), job_id),
        )
        return cur.rowcount == 1

    def cancel_queued(self, job_id: str) -> bool:
        """queued -> cancelled; False if it is not queued (any more)."""
        cur = self._exec(
            "UPDATE jobs SET status = 'cancelled', finished_at = ?, message = "
            "'cancelled before it started' WHERE id = ? AND status = 'queued'",
            (_now(), job_id),
        )
        return cur.rowcount == 1

    def progress(self, job_id: str, done: int) -> None:
        self._exec(
            "UPDATE jobs SET progress_done = MAX(progress_done, ?) WHERE id = ? AND "
            "status = 'running'",
            (done, job_id),
        )

    def finish(
        self,
        job_id: str,
        status: str,
        *,
        result: dict | None = None,
        error: dict | None = None,
        message: str = "",
    ) -> None:
        done_sql = ", progress_done = progress_total" if status == "succeeded" else ""
        # An empty message keeps the one before (e.g. why it was re-queued).
        self._exec(
            f"UPDATE jobs SET status = ?, result = ?, error = ?, message = CASE WHEN "
            f"? = '' THEN message ELSE ? END, finished_at = ?{done_sql} WHERE id = ? "
            f"AND status IN ('queued', 'running')",
            (
                status,
                None if result is None else json.dumps(result, allow_nan=False),
                None if error is None else json.dumps(error),
                message,
                message,
                _now(),
                job_id,
            ),
        )

    def requeue(self, job_id: str, message: str, *, refund: bool = False) -> bool:
        """running -> queued (``refund``: the attempt did not start, so it does not
        count); False if it is no longer running."""
        cur = self._exec(
            "UPDATE jobs SET status = 'queued', progress_done = 0, started_at = NULL, "
            f"message = ?{', attempts = attempts - 1' if refund else ''} WHERE id = ? "
            "AND status = 'running'",
            (message, job_id),
        )
        return cur.rowcount == 1

    def request_cancel(self, job_id: str) -> None:
        self._exec("UPDATE jobs SET cancel_requested = 1 WHERE id = ?", (job_id,))

    def cancel_requested(self) -> list[str]:
        return [
            r[0]
            for r in self._exec(
                "SELECT id FROM jobs WHERE status = 'running' AND cancel_requested = 1"
            )
        ]

    #: Seconds between recoveries while running (None: only at start-up, as one
    #: server owns an SQLite file and all its running jobs).
    recover_every: float | None = None

    def _orphans(self) -> list[Any]:
        """Running jobs no live server runs (here: all, as one server owns the file)."""
        return self._exec(
            "SELECT id, attempts, cancel_requested FROM jobs WHERE status = 'running'"
        ).fetchall()

    def recover(self, max_attempts: int) -> tuple[int, int]:
        """Jobs left ``running`` by a stopped server: re-queue or interrupt them."""
        rows = self._orphans()
        requeued = interrupted = 0
        for r in rows:
            if r["cancel_requested"]:
                self.finish(
                    r["id"],
                    "cancelled",
                    message="cancelled; the server stopped before the worker did",
                )
            elif r["attempts"] < max_attempts:
                # only the attempt that was seen stale: another replica may have
                # re-queued and claimed it meanwhile (claiming counts an attempt)
                cur = self._exec(
                    "UPDATE jobs SET status = 'queued', progress_done = 0, "
                    "started_at = NULL, message = ? WHERE id = ? AND status = 'running' "
                    "AND attempts = ?",
                    (
                        f"re-queued: the server stopped during attempt {r['attempts']} "
                        f"(of at most {max_attempts})",
                        r["id"],
                        r["attempts"],
                    ),
                )
                requeued += cur.rowcount == 1
            else:
                self.finish(
                    r["id"],
                    "interrupted",
                    message=f"interrupted: the server stopped during attempt "
                    f"{r['attempts']}, the last of SEATOPT_MAX_JOB_ATTEMPTS = "
                    f"{max_attempts}; submit it again",
                )
                interrupted += 1
        return requeued, interrupted


class JobManager:
    """Runs queued jobs in at most ``workers`` worker processes at once.

    One dispatcher thread starts queued jobs (oldest first), relays progress and
    outcomes into the store, and enforces cancels; it only waits on pipes and
    process sentinels, never computes.
    """

    def __init__(
        self,
        store: JobStore,
        *,
        workers: int,
        max_queued: int,
        max_attempts: int,
        grace: float,
        retry_after: int,
        executor: Executor | None = None,
    ) -> None:
        self.store = store
        self.workers = workers
        self.max_queued = max_queued
        self.max_attempts = max_attempts
        self.grace = grace
        self.retry_after = retry_after
        self.executor = executor or ProcessExecutor(grace=grace)
        self._running: dict[str, Worker] = {}
        self._wake_r, self._wake_w = _pipe()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._started = threading.Lock()
        self._hold_until = 0.0  # the executor could not start a job: retry after this

    # -- life cycle ---------------------------------------------------------------

    def start(self) -> None:
        """Recover jobs a stopped server left running, then dispatch."""
        with self._started:
            if self._thread is not None:
                return
            self.store.recover(self.max_attempts)
            self._thread = threading.Thread(target=self._loop, name="seatopt-jobs", daemon=True)
            self._thread.start()

    def stop(self) -> None:
        """Stop dispatching and kill running workers (their jobs stay ``running``, so
        the next start re-queues them)."""
        self._stop.set()
        self._wake()
        if self._thread is not None:
            self._thread.join(10)
        for w in list(self._running.values()):
            w.kill()
        self._running.clear()
        self.executor.close()

    @property
    def running(self) -> int:
        """Jobs with a live worker."""
        return len(self._running)

    # -- API ----------------------------------------------------------------------

    def submit(
        self, kind: str, request: dict[str, Any], total: int, unit: str, plan: Any = None
    ) -> str:
        """Store a job (committed before returning) and wake the dispatcher."""
        if self.store.count("queued") >= self.max_queued:
            raise TooBusy(
                f"{self.max_queued} jobs are already queued (SEATOPT_MAX_QUEUED_JOBS); retry later",
                self.retry_after,
            )
        job_id = self.store.add(kind, request, total, unit)
        self.start()
        self._wake()
        return job_id

    def cancel(self, job_id: str) -> None:
        """Cancel a queued job now, or ask a running one to stop."""
        row = self.store.get(job_id)
        if row is None:
            raise NotFound(f"no job {job_id}")
        if row["status"] in FINAL:
            raise Conflict(f"job {job_id} already finished ({row['status']})")
        if row["status"] == "queued" and self.store.cancel_queued(job_id):
            return
        self.store.request_cancel(job_id)
        self._wake()

    # -- dispatcher ---------------------------------------------------------------

    def _wake(self) -> None:
        try:
            self._wake_w.send_bytes(b"x")
        except OSError:
            pass

    def _loop(self) -> None:
        every = self.store.recover_every
        last_recover = time.monotonic()
        while not self._stop.is_set():
            try:
                if every is not None and time.monotonic() - last_recover >= every:
                    # jobs of a replica that died while this one runs
                    last_recover = time.monotonic()
                    requeued, interrupted = self.store.recover(self.max_attempts)
                    if requeued or interrupted:
                        _log.warning(
                            "recovered jobs of a stopped replica: %d re-queued, %d interrupted",
                            requeued,
                            interrupted,
                        )
                if time.monotonic() < self._hold_until:
                    self._cancels()
                    self._collect()
                    self._stop.wait(0.25)
                    continue
                self._fill()
                self._cancels()
                waitables = (
                    [self._wake_r]
                    + [w.sentinel for w in self._running.values()]
                    + [w.conn for w in self._running.values() if not w.finished]
                )
                ready = wait(waitables, timeout=0.25)
                if self._wake_r in ready:
                    while self._wake_r.poll():
                        self._wake_r.recv_bytes()
                self._collect()
            except Exception:  # keep dispatching; the store has the state
                _log.exception("job dispatcher")
                time.sleep(0.5)

    def _fill(self) -> None:
        while len(self._running) < self.workers and not self._stop.is_set():
            row = self.store.next_queued(set(self._running))
            if row is None:
                return
            if not self.store.mark_running(row["id"]):
                continue
            try:
                w = self.executor.start(row["kind"], json.loads(row["request"]))
            except (OSError, TimeoutError) as exc:
                # the cluster is unreachable (a Dask scheduler down): the job waits
                _log.warning("job %s could not start, kept queued: %r", row["id"], exc)
                self.store.requeue(
                    row["id"],
                    f"queued: the executor is unreachable ({type(exc).__name__}: {exc}); retrying",
                    refund=True,
                )
                self._hold_until = time.monotonic() + 2.0
                return
            except Exception as exc:
                _log.exception("job %s could not start", row["id"])
                self.store.finish(
                    row["id"],
                    "failed",
                    error=problem(
                        500, "internal", f"the worker could not start: {type(exc).__name__}"
                    ),
                )
                continue
            # the loop waits on a Worker's process sentinel and pipe, beyond Handle
            self._running[row["id"]] = cast(Worker, w)

    def _cancels(self) -> None:
        for job_id in self.store.cancel_requested():
            w = self._running.get(job_id)
            if w is not None:
                w.cancel()
        for w in self._running.values():
            w.enforce()

    def _collect(self) -> None:
        for job_id, w in list(self._running.items()):
            last_progress = None
            for m in w.poll():
                if m.kind == "progress":
                    last_progress = m.data
                else:
                    self._final(job_id, w, m)
            if last_progress is not None and not w.finished:
                self.store.progress(job_id, last_progress)
            if w.finished:
                self._running.pop(job_id, None)

    def _final(self, job_id: str, w: Worker, m: Message) -> None:
        if m.kind == "result":
            self.store.finish(job_id, "succeeded", result=m.data)
        elif m.kind == "cancelled":
            how = (
                "before it started on the cluster"
                if m.data == NOT_STARTED
                else "its worker was terminated after the grace time"
                if w.terminated
                else "the computation stopped cooperatively"
            )
            self.store.finish(job_id, "cancelled", message=f"cancelled: {how}")
        elif m.kind == "error":
            self.store.finish(job_id, "failed", error=m.data)
        elif m.kind == "lost" and w.cancelled_at is None:
            # the cluster lost the task (not the computation's fault): run it again
            row = self.store.get(job_id)
            attempts = row["attempts"] if row is not None else self.max_attempts
            _log.warning("job %s: %s (attempt %d)", job_id, m.data, attempts)
            if attempts < self.max_attempts:
                self.store.requeue(
                    job_id,
                    f"re-queued: {m.data} (attempt {attempts} of at most {self.max_attempts})",
                )
            else:
                self.store.finish(
                    job_id,
                    "interrupted",
                    message=f"interrupted: {m.data} during attempt {attempts}, the last of "
                    f"SEATOPT_MAX_JOB_ATTEMPTS = {self.max_attempts}; submit it again",
                )
        elif w.cancelled_at is not None:
            self.store.finish(job_id, "cancelled", message="cancelled: its worker was terminated")
        else:
            self.store.finish(job_id, "failed", error=problem(500, "internal", str(m.data)))


def _pipe():
    from multiprocessing import Pipe

    return Pipe(duplex=False)
