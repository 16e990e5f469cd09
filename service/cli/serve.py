"""The service commands: ``seatopt serve`` (the HTTP service) and ``openapi`` (its spec)."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from .common import Subparsers

__all__ = ["add_serve", "add_openapi"]


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from ..app import create_app
    from ..config import SettingsError, load_settings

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


def _openapi(args: argparse.Namespace) -> int:
    from ..app import create_app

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
    oa.set_defaults(func=_openapi)
