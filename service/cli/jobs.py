"""The ``seatopt jobs`` client: submit, watch, get, cancel and list the jobs of a
running service over HTTP (stdlib only)."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import get_args

from service.cli.common import Subparsers, progress_bar
from service.operations.registry import JOB_KINDS
from service.schemas.jobs import JobStatus

__all__ = ["add_jobs"]


def _http(method: str, url: str, body: dict | None = None) -> tuple[int, dict, dict]:
    """One HTTP call to the service: status, JSON body, headers (stdlib only)."""
    import urllib.error
    import urllib.request

    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(
        url, data=data, method=method, headers={"content-type": "application/json"}
    )
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read() or b"null"), dict(r.headers)
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"null"), dict(e.headers)


def _fail(status: int, body) -> int:
    if isinstance(body, dict) and "detail" in body:
        print(f"seatopt: error {status}: {body['detail']}", file=sys.stderr)
    else:
        print(f"seatopt: error {status}: {body}", file=sys.stderr)
    return 2 if status < 500 else 1


def _job_line(j: dict) -> str:
    p = j["progress"]
    extra = f" - {j['message']}" if j.get("message") else ""
    return (
        f"{j['id']} {j['kind']:<8} {j['status']:<11} {p['done']}/{p['total']} {p['unit']}" + extra
    )


def _watch(url: str, job_id: str, interval: float, output: str | None) -> int:
    import time

    status, j, _ = _http("GET", f"{url}/v1/jobs/{job_id}")
    if status != 200:
        return _fail(status, j)
    shown = 0
    with progress_bar(f"{j['kind']} {j['progress']['unit']}", j["progress"]["total"]) as tick:
        while True:
            done = j["progress"]["done"]
            if tick is not None:
                for _ in range(max(0, done - shown)):
                    tick(0)
            shown = max(shown, done)
            if j["status"] not in ("queued", "running"):
                break
            time.sleep(interval)
            status, j, _ = _http("GET", f"{url}/v1/jobs/{job_id}")
            if status != 200:
                return _fail(status, j)
    print(_job_line(j))
    return _show(j, output)


def _show(j: dict, output: str | None) -> int:
    if j["status"] == "failed" and j.get("error"):
        print(f"error: {j['error']['detail']}", file=sys.stderr)
    if j.get("result") is not None:
        text = json.dumps(j["result"], indent=2) + "\n"
        if output:
            Path(output).write_text(text)
            print(f"result: {output}")
        else:
            sys.stdout.write(text)
    return 0 if j["status"] == "succeeded" else 1


def _request_arg(text: str) -> dict:
    if text == "-":
        return json.loads(sys.stdin.read())
    if text.startswith("@"):
        return json.loads(Path(text[1:]).read_text())
    return json.loads(text)


def _jobs(args: argparse.Namespace) -> int:
    url = args.url.rstrip("/")
    if args.action == "submit":
        status, j, headers = _http(
            "POST", f"{url}/v1/jobs", {"kind": args.kind, "request": _request_arg(args.request)}
        )
        if status != 202:
            return _fail(status, j)
        print(f"submitted {j['id']} ({headers.get('Location') or headers.get('location')})")
        if args.watch:
            return _watch(url, j["id"], args.interval, args.output)
        return 0
    if args.action == "watch":
        return _watch(url, args.id, args.interval, args.output)
    if args.action == "get":
        status, j, _ = _http("GET", f"{url}/v1/jobs/{args.id}")
        if status != 200:
            return _fail(status, j)
        print(_job_line(j), file=sys.stderr)
        return _show(j, args.output)
    if args.action == "cancel":
        status, j, _ = _http("DELETE", f"{url}/v1/jobs/{args.id}")
        if status not in (200, 202):
            return _fail(status, j)
        print(_job_line(j))
        return 0
    query = f"?limit={args.limit}" + (f"&status={args.status}" if args.status else "")
    status, page, _ = _http("GET", f"{url}/v1/jobs{query}")
    if status != 200:
        return _fail(status, page)
    for j in page["items"]:
        print(_job_line(j))
    return 0


def add_jobs(sub: Subparsers) -> None:
    """Add ``jobs`` and its actions."""
    jb = sub.add_parser("jobs", help="submit, watch, get, cancel or list jobs of a running service")
    jb.add_argument(
        "--url",
        default=os.environ.get("SEATOPT_URL", "http://127.0.0.1:8000"),
        help="service URL (default $SEATOPT_URL or http://127.0.0.1:8000)",
    )
    jsub = jb.add_subparsers(dest="action", required=True)
    js = jsub.add_parser("submit", help="submit a job")
    js.add_argument("kind", choices=JOB_KINDS)
    js.add_argument(
        "request",
        nargs="?",
        default="{}",
        help="the operation's JSON body, @FILE, or - for stdin (default {})",
    )
    js.add_argument("--watch", action="store_true", help="then watch it to the end")
    for name, help_ in (
        ("watch", "show progress until the job ends, then its result"),
        ("get", "print a job's result"),
        ("cancel", "cancel a job"),
    ):
        p = jsub.add_parser(name, help=help_)
        p.add_argument("id")
    for p in (js, jsub.choices["watch"], jsub.choices["get"]):
        p.add_argument("--output", default=None, help="write the result JSON to this file")
        p.add_argument("--interval", type=float, default=0.5, help="poll interval, s")
    jl = jsub.add_parser("list", help="list recent jobs")
    jl.add_argument(
        "--status",
        default=None,
        choices=get_args(JobStatus),
    )
    jl.add_argument("--limit", type=int, default=20)
    jb.set_defaults(func=_jobs)
