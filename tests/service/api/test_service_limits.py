"""Admission and limits: body size (413), heavy requests at once (429), inputs whose
memory or response would exceed a setting, capped error lists, settings checked at
start-up, problem details for every error, strict numbers, finite results."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.config import Settings, SettingsError, load_settings

PROBLEM = "application/problem+json"


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    db = tmp_path_factory.mktemp("limits") / "jobs.sqlite3"
    return create_app(
        Settings(
            job_db=str(db),
            max_body_bytes=64 * 1024,
            max_heavy_requests=1,
            max_signal_samples=5000,
            max_simulate_samples=20_000,
            max_response_samples=1000,
        )
    )


@pytest.fixture(scope="module")
def client(app):
    return TestClient(app)


def is_problem(r, status: int, kind: str) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"] == PROBLEM
    body = r.json()
    assert body["status"] == status and body["type"].endswith("/" + kind)
    return body


def test_body_over_the_limit_is_a_413(client):
    big = b'{"signal": [' + b"0.1," * 20_000 + b'0.1], "sample_rate": 400}'
    r = client.post("/v1/comfort", content=big, headers={"content-type": "application/json"})
    is_problem(r, 413, "body-too-large")


def test_streamed_body_over_the_limit_is_a_413(client):
    def chunks():
        yield b'{"signal": ['
        for _ in range(2000):
            yield b"0.1," * 20
        yield b'0.1], "sample_rate": 400}'

    r = client.post("/v1/comfort", content=chunks(), headers={"content-type": "application/json"})
    is_problem(r, 413, "body-too-large")


def test_heavy_requests_beyond_the_bound_are_429(app, client):
    with app.state.gate.slot():  # another heavy request is computing
        for path, body in (
            ("/v1/simulate", {"duration": 1}),
            ("/v1/comfort", {"signal": [0.0, 1.0] * 300, "sample_rate": 400}),
            ("/v1/optimise", {"starts": 1}),
        ):
            r = client.post(path, json=body)
            is_problem(r, 429, "too-many-requests")
            assert int(r.headers["retry-after"]) >= 1
        assert client.post("/v1/evaluate", json={"outputs": ["peaks"]}).status_code == 200
    assert client.post("/v1/simulate", json={"duration": 1}).status_code == 200


@pytest.mark.parametrize(
    "path,body,field",
    [
        ("/v1/comfort", {"signal": [0.0] * 5001, "sample_rate": 400}, "signal"),
        (
            "/v1/comfort",
            {"signal": [0.0] * 100, "base_signal": [0.0] * 5001, "sample_rate": 400},
            "base_signal",
        ),
        ("/v1/simulate", {"duration": 60, "sample_rate": 400}, "duration"),
        ("/v1/simulate", {"duration": 20, "sample_rate": 1000, "decimate": 10}, "decimate"),
    ],
)
def test_inputs_over_the_memory_settings_are_refused_up_front(client, path, body, field):
    r = client.post(path, json=body)
    p = is_problem(r, 422, "domain")
    assert [e["field"] for e in p["errors"]] == [field]
    assert "SEATOPT_MAX_" in p["detail"]


def test_error_lists_are_capped(client):
    body = {f"unknown_{i}": 1 for i in range(30)}
    p = is_problem(client.post("/v1/evaluate", json=body), 422, "validation")
    assert len(p["errors"]) == 20 and "10 more errors" in p["detail"]
    assert p["errors"][0]["field"] == "unknown_0"


def test_very_many_unknown_fields_are_one_error(client):
    body = {"grid": {f"g{i}": 1 for i in range(3000)}}
    r = client.post("/v1/evaluate", json=body)
    p = is_problem(r, 422, "validation")
    assert [e["field"] for e in p["errors"]] == ["grid"]
    assert "3000 unknown fields, e.g. g0, g1" in p["detail"] and len(r.content) < 1000


@pytest.mark.parametrize("content", [b'{"grid": ', b"\xff\xfe{}", b"[" * 20_000])
def test_unparseable_bodies_are_400_problems(client, content):
    r = client.post("/v1/evaluate", content=content, headers={"content-type": "application/json"})
    is_problem(r, 400, "bad-request")


def test_404_and_405_are_problems(client):
    is_problem(client.get("/v1/nothing"), 404, "not-found")
    is_problem(client.get("/v1/evaluate"), 405, "method-not-allowed")


@pytest.mark.parametrize(
    "path,body,field",
    [
        ("/v1/evaluate", {"target_hz": True}, "target_hz"),
        ("/v1/evaluate", {"grid": {"points": True}}, "grid.points"),
        ("/v1/evaluate", {"target_hz": "4"}, "target_hz"),
        ("/v1/optimise", {"starts": 2.5}, "starts"),
        ("/v1/optimise", {"starts": "2"}, "starts"),
        ("/v1/doe", {"factors": [{"name": "a", "low": False, "high": 1}]}, "factors.0.low"),
    ],
)
def test_booleans_and_strings_are_not_numbers(client, path, body, field):
    p = is_problem(client.post(path, json=body), 422, "validation")
    assert field in [e["field"] for e in p["errors"]]


@pytest.mark.parametrize(
    "path,body,field",
    [
        (
            "/v1/taguchi",
            {
                "array": "L4",
                "factors": [{"name": "a", "levels": [1, 2]}],
                "responses": [[1e308], [1.0], [2.0], [3.0]],
            },
            "responses.0.0",
        ),
        ("/v1/evaluate", {"target_hz": 1e300}, "target_hz"),
        (
            "/v1/doe",
            {
                "factors": [
                    {"name": "a", "low": 0, "high": 1e300},
                    {"name": "b", "low": 0, "high": 1},
                ]
            },
            "factors.0.high",
        ),
    ],
)
def test_inputs_that_would_overflow_are_refused(client, path, body, field):
    p = is_problem(client.post(path, json=body), 422, "validation")
    assert field in [e["field"] for e in p["errors"]]


def test_constant_response_anova_is_a_200_with_undefined_statistics_null(client):
    r = client.post(
        "/v1/anova",
        json={
            "order": "linear",
            "coded": True,
            "runs": [[-1, -1], [1, -1], [-1, 1], [1, 1], [0, 0]],
            "responses": [1, 1, 1, 1, 1],
        },
    )
    assert r.status_code == 200, r.text
    body = r.json()
    fs = body["fit_statistics"]
    assert fs["r2"] is None and fs["adj_r2"] is None and fs["mean"] == 1.0
    assert any("R^2" in n for n in body["notes"])
    model = next(row for row in body["anova"] if row["source"] == "Model")
    assert model["f"] is None and model["p"] is None


@pytest.mark.parametrize(
    "env,name",
    [
        ({"SEATOPT_MAX_SOLVER_SECONDS": "nan"}, "SEATOPT_MAX_SOLVER_SECONDS"),
        ({"SEATOPT_WORKERS": "0"}, "SEATOPT_WORKERS"),
        ({"SEATOPT_MAX_BODY_BYTES": "-1"}, "SEATOPT_MAX_BODY_BYTES"),
        ({"SEATOPT_CANCEL_GRACE_SECONDS": "inf"}, "SEATOPT_CANCEL_GRACE_SECONDS"),
    ],
)
def test_bad_settings_refuse_to_start(monkeypatch, env, name):
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    with pytest.raises(SettingsError, match=name):
        load_settings()


def test_serve_with_bad_settings_exits_with_a_clear_message():
    env = os.environ | {"SEATOPT_MAX_HEAVY_REQUESTS": "0"}
    p = subprocess.run(
        [sys.executable, "-m", "service.cli", "serve", "--port", "1"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2
    assert "SEATOPT_MAX_HEAVY_REQUESTS" in p.stderr and "greater than or equal to 1" in p.stderr
