"""The sweep job kind in the service: its place in the job schemas and its limits."""

from __future__ import annotations

import typing

from service.operations.registry import JOB_KINDS, JOB_SCHEMAS
from service.schemas.jobs import ProgressUnit


def test_every_job_kind_is_in_the_job_schemas():
    assert set(typing.get_args(JOB_SCHEMAS.kind)) == set(JOB_KINDS)
    assert "chunks" in typing.get_args(ProgressUnit)


def test_a_sweep_over_the_row_limit_is_a_422_naming_designs(tmp_path, job_app):
    with job_app(tmp_path / "jobs.sqlite3") as c:
        # 65,536 designs x 10 occupants x 3 scenarios > 200,000 rows
        r = c.post("/v1/jobs", json={"kind": "sweep", "request": {"designs": 65_536}})
        assert r.status_code == 422, r.text
        assert r.headers["content-type"] == "application/problem+json"
        assert r.json()["errors"][0]["field"] == "request.designs"
        assert "seatopt sweep" in r.json()["errors"][0]["message"]
        assert c.get("/v1/jobs").json()["items"] == []
