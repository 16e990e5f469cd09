"""The service commands: ``seatopt serve`` (the HTTP service) and ``openapi`` (its spec)."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from service.cli.common import Subparsers

__all__ = ["add_serve", "add_openapi", "record_examples"]


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from service.app import create_app
    from service.config import SettingsError, load_settings

    overrides = {}
    if args.dask_scheduler:
        overrides["dask_scheduler"] = args.dask_scheduler
    if args.job_db:
        overrides["job_db"] = args.job_db
    try:
        settings = load_settings(**overrides)
    except SettingsError as exc:
        print(f"seatopt: {exc}", file=sys.stderr)
        return 2
    uvicorn.run(create_app(settings), host=args.host, port=args.port, timeout_graceful_shutdown=5)
    return 0


def record_examples(path: Path | None = None) -> None:
    """Run every request example through the app and record its responses."""
    import tempfile
    import time
    from typing import Any

    from fastapi.testclient import TestClient

    from service.api import examples
    from service.app import create_app
    from service.config import Settings
    from service.operations.registry import JOBS, run

    path = path or examples.FILE

    db = Path(tempfile.mkdtemp()) / "jobs.sqlite3"
    out: dict[str, dict[str, Any]] = {}
    with TestClient(create_app(Settings(job_db=str(db), workers=1))) as c:
        for oid, url in (
            ("evaluate", "/v1/evaluate"),
            ("doe", "/v1/doe"),
            ("anova", "/v1/anova"),
            ("taguchi", "/v1/taguchi"),
            ("optimise", "/v1/optimise"),
            ("comfort", "/v1/comfort"),
            ("simulate", "/v1/simulate"),
            ("robust", "/v1/robust"),
            ("pareto", "/v1/pareto"),
        ):
            r = c.post(url, json=examples.REQUESTS[oid])
            assert r.status_code == 200, (oid, r.text)
            out[oid] = {"200": r.json()}
        for oid, url in (
            ("health", "/health"),
            ("version", "/v1/version"),
            ("list_presets", "/v1/presets"),
            ("design_space", "/v1/design-space"),
        ):
            out[oid] = {"200": c.get(url).json()}
        r = c.post("/v1/jobs", json=examples.REQUESTS["create_job"])
        out["create_job"] = {"202": r.json()}
        job_id = r.json()["id"]
        for _ in range(600):
            j = c.get(f"/v1/jobs/{job_id}").json()
            if j["status"] == "succeeded":
                break
            time.sleep(0.1)
        out["get_job"] = {"200": j}
        out["list_jobs"] = {"200": c.get("/v1/jobs", params={"limit": 1}).json()}
        r = c.post(
            "/v1/jobs", json={"kind": "optimise", "request": {"method": "ga", "generations": 1000}}
        )
        running = r.json()["id"]
        for _ in range(600):
            snapshot = c.get(f"/v1/jobs/{running}").json()
            if snapshot["status"] == "running" and snapshot["progress"]["done"]:
                break
            time.sleep(0.1)
        # 202: the cancel was requested and the worker has not stopped yet
        out["cancel_job"] = {"200": c.delete(f"/v1/jobs/{running}").json(), "202": snapshot}
    out[examples.JOB_RESULTS] = {
        kind: run(kind, job.example) for kind, job in JOBS.items() if job.route is None
    }
    path.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")


def _openapi(args: argparse.Namespace) -> int:
    from service.app import create_app

    if args.record_examples:
        record_examples()

    text = json.dumps(create_app().openapi(), indent=2, sort_keys=True) + "\n"
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def add_serve(sub: Subparsers) -> None:
    """Add ``serve``."""
    sv = sub.add_parser("serve", help="run the HTTP service")
    sv.add_argument(
        "--host",
        default=os.environ.get("SEATOPT_HOST", "127.0.0.1"),
        help="address (default $SEATOPT_HOST or 127.0.0.1)",
    )
    sv.add_argument(
        "--port",
        type=int,
        default=int(os.environ.get("SEATOPT_PORT", "8000")),
        help="port (default $SEATOPT_PORT or 8000)",
    )
    sv.add_argument(
        "--dask-scheduler",
        default=None,
        metavar="ADDR",
        help="run jobs on this Dask cluster, tcp://host:port (default "
        "$SEATOPT_DASK_SCHEDULER, else local worker processes)",
    )
    sv.add_argument(
        "--job-db",
        default=None,
        metavar="PATH_OR_URL",
        help="job store: SQLite file or postgresql:// URL (default $SEATOPT_JOB_DB)",
    )
    sv.set_defaults(func=_serve)


def add_openapi(sub: Subparsers) -> None:
    """Add ``openapi``."""
    oa = sub.add_parser("openapi", help="print or write the OpenAPI spec")
    oa.add_argument("--output", default=None)
    oa.add_argument(
        "--record-examples",
        action="store_true",
        help="first run every request example through the app and record its "
        "response examples (service/api/examples.json)",
    )
    oa.set_defaults(func=_openapi)
