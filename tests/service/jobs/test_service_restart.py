"""Nothing lost: a real ``seatopt serve`` killed with SIGKILL mid-job and restarted.

Guarantees checked: finished results are served unchanged; a job that was running
is re-queued and, being seeded, reproduces the same result; a queued job still
runs; no accepted job is missing; with SEATOPT_MAX_JOB_ATTEMPTS=1 a job running at
the kill is reported ``interrupted`` with the reason. Deadlines are generous
polling limits, not timings.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

# A seeded GA long enough to be caught running (hundreds of generations).
LONG = {
    "kind": "optimise",
    "request": {"method": "ga", "pop_size": 40, "generations": 400, "seed": 3, "time_limit_s": 120},
}
SHORT = {"kind": "optimise", "request": {"method": "nlp", "starts": 2}}
# Runs until its 120 s time limit: far longer than any deadline below, so a worker
# that is gone before a deadline was stopped, not finished.
ENDLESS = {"method": "ga", "pop_size": 400, "generations": 1000, "time_limit_s": 120}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _call(method: str, url: str, body: dict | None = None) -> tuple[int, dict]:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(
        url, data=data, method=method, headers={"content-type": "application/json"}
    )
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


class Server:
    def __init__(self, db: Path, **env: str) -> None:
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        full = os.environ | {"SEATOPT_JOB_DB": str(db), "SEATOPT_WORKERS": "1"} | env
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "service.cli", "serve", "--port", str(self.port)],
            env=full,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        for _ in range(600):
            try:
                if _call("GET", f"{self.url}/health")[0] == 200:
                    return
            except OSError:
                pass
            assert self.proc.poll() is None, self.proc.stderr.read().decode()
            time.sleep(0.1)
        raise AssertionError("the server did not answer /health")

    def job(self, job_id: str) -> dict:
        status, body = _call("GET", f"{self.url}/v1/jobs/{job_id}")
        assert status == 200, body
        return body

    def submit(self, body: dict) -> str:
        status, job = _call("POST", f"{self.url}/v1/jobs", body)
        assert status == 202, job
        return job["id"]

    def wait(self, job_id: str, until) -> dict:
        for _ in range(3000):  # 0.1 s polls: a generous deadline
            j = self.job(job_id)
            if until(j):
                return j
            time.sleep(0.1)
        raise AssertionError(f"job {job_id} never reached the state: {j}")

    def kill9(self) -> None:
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(30)
        self.proc.stderr.close()

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(30)
        if self.proc.stderr and not self.proc.stderr.closed:
            self.proc.stderr.close()


def _finished(j: dict) -> bool:
    return j["status"] not in ("queued", "running")


def _running(j: dict) -> bool:
    return j["status"] == "running" and j["progress"]["done"] >= 1


def _same_solution(a: dict, b: dict) -> None:
    for key in ("status", "design", "objective", "constraints", "iterations", "evaluations"):
        assert a[key] == b[key], key


@pytest.fixture
def servers():
    started: list[Server] = []
    yield started
    for s in started:
        s.stop()


def test_sigkill_mid_job_loses_nothing(tmp_path, servers):
    db = tmp_path / "jobs.sqlite3"
    s1 = Server(db)
    servers.append(s1)
    a = s1.submit(LONG)
    done_a = s1.wait(a, _finished)
    assert done_a["status"] == "succeeded", done_a
    b = s1.submit(LONG)  # the same seeded request: must reproduce a's result
    c = s1.submit(SHORT)  # queued behind b (one worker)
    s1.wait(b, _running)
    assert s1.job(c)["status"] == "queued"
    s1.kill9()

    s2 = Server(db)
    servers.append(s2)
    assert s2.job(a) == done_a  # finished results are served unchanged
    jb = s2.wait(b, _finished)
    assert jb["status"] == "succeeded" and jb["attempts"] == 2, jb
    assert "re-queued" in jb["message"]
    _same_solution(jb["result"], done_a["result"])
    jc = s2.wait(c, _finished)
    assert jc["status"] == "succeeded" and jc["attempts"] == 1, jc
    status, page = _call("GET", f"{s2.url}/v1/jobs?limit=10")
    assert status == 200 and {a, b, c} <= {j["id"] for j in page["items"]}

    d = s2.submit(LONG)
    s2.wait(d, _running)
    s2.kill9()
    s3 = Server(db, SEATOPT_MAX_JOB_ATTEMPTS="1")
    servers.append(s3)
    jd = s3.job(d)
    assert jd["status"] == "interrupted" and jd["result"] is None, jd
    assert "server stopped during attempt 1" in jd["message"]
    assert s3.job(a) == done_a


def _children(pid: int) -> list[int]:
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(entry))
    return out


def _workers(server_pid: int) -> list[int]:
    """Worker processes: children of the server's forkserver (its grandchildren)."""
    return [w for c in _children(server_pid) for w in _children(c)]


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_a_disconnected_synchronous_optimise_stops_computing(tmp_path, servers):
    s = Server(tmp_path / "jobs.sqlite3")
    servers.append(s)
    body = json.dumps(ENDLESS).encode()
    conn = socket.create_connection(("127.0.0.1", s.port))
    conn.sendall(
        b"POST /v1/optimise HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        + f"Content-Length: {len(body)}\r\n\r\n".encode()
        + body
    )
    for _ in range(600):
        if _workers(s.proc.pid):
            break
        time.sleep(0.1)
    assert _workers(s.proc.pid), "no worker process started"
    conn.close()  # the client goes away mid-computation
    for _ in range(300):
        if not _workers(s.proc.pid):
            break
        time.sleep(0.1)
    assert not _workers(s.proc.pid), "the worker kept computing after the disconnect"
    assert _call("GET", f"{s.url}/health")[0] == 200


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_workers_do_not_outlive_a_killed_server(tmp_path, servers):
    s = Server(tmp_path / "jobs.sqlite3")
    servers.append(s)
    s.wait(s.submit({"kind": "optimise", "request": ENDLESS}), _running)
    workers = _workers(s.proc.pid)
    assert workers
    s.kill9()
    for _ in range(300):
        if not any(Path(f"/proc/{w}").exists() for w in workers):
            break
        time.sleep(0.1)
    assert not any(Path(f"/proc/{w}").exists() for w in workers)


def test_cli_submits_watches_and_gets_jobs(tmp_path, servers, capsys):
    from service.cli.main import main

    s = Server(tmp_path / "jobs.sqlite3")
    servers.append(s)
    doe = {
        "factors": [
            {"name": "beam_length", "low": 0.004, "high": 0.0117},
            {"name": "wall_thickness", "low": 0.002, "high": 0.003},
        ],
        "evaluate": {},
    }
    out = tmp_path / "result.json"
    assert (
        main(
            [
                "jobs",
                "--url",
                s.url,
                "submit",
                "doe",
                json.dumps(doe),
                "--watch",
                "--interval",
                "0.1",
                "--output",
                str(out),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    job_id = printed.split()[1]
    assert f"{job_id} doe      succeeded   14/14 runs" in printed
    assert json.loads(out.read_text()) == _call("POST", f"{s.url}/v1/doe", doe)[1]
    assert main(["jobs", "--url", s.url, "get", job_id]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(out.read_text())
    assert main(["jobs", "--url", s.url, "list", "--status", "succeeded"]) == 0
    assert job_id in capsys.readouterr().out
    assert main(["jobs", "--url", s.url, "cancel", job_id]) == 2  # already finished
    assert main(["jobs", "--url", s.url, "submit", "optimise", '{"starts": -1}']) == 2
    assert "request.starts" in capsys.readouterr().err
