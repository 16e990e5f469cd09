"""The request id, the request media type (415), CORS, and one source for limits: the
spec's bounds, the server's limits and the docs all come from the settings."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import pytest
from fastapi import APIRouter, Request
from fastapi.testclient import TestClient

from service.api.middleware import MAX_REQUEST_ID, RequestIdFilter, accepted_media_types
from service.app import create_app
from service.config import Settings, SettingsError, load_settings
from service.schemas.spec import LIMITED

ROOT = Path(__file__).resolve().parents[3]
DESIGN = {
    "beam_length": 0.004,
    "vertical_length": 0.001347,
    "horizontal_length": 0.002222,
    "wall_thickness": 0.002,
    "bar_length": 0.02,
    "spring_stiffness": 50000.0,
    "theta_deg": 100.0,
}


def _app(tmp_path, **kw):
    return create_app(Settings(job_db=str(tmp_path / "jobs.sqlite3"), workers=1, **kw))


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    with TestClient(_app(tmp_path_factory.mktemp("mw"))) as c:
        yield c


# -- X-Request-ID ----------------------------------------------------------------------


def test_a_given_request_id_is_echoed(client):
    r = client.get("/health", headers={"X-Request-ID": "abc-123.x:y_z"})
    assert r.headers["x-request-id"] == "abc-123.x:y_z"


def test_a_missing_request_id_is_made_and_differs_per_request(client):
    a = client.get("/health").headers["x-request-id"]
    b = client.get("/health").headers["x-request-id"]
    assert re.fullmatch(r"[0-9a-f]{32}", a) and a != b


def test_a_request_id_is_sanitised_and_bounded(client):
    r = client.get("/health", headers={"X-Request-ID": "a b<script>\"'" + "x" * 500})
    rid = r.headers["x-request-id"]
    assert rid.startswith("abscript") and len(rid) == MAX_REQUEST_ID
    assert re.fullmatch(r"[A-Za-z0-9._:\-]+", rid)
    # nothing usable left: a new one
    r = client.get("/health", headers={"X-Request-ID": "<>  \"'"})
    assert re.fullmatch(r"[0-9a-f]{32}", r.headers["x-request-id"])


def test_errors_from_every_layer_carry_the_request_id(tmp_path):
    with TestClient(_app(tmp_path, max_body_bytes=1024)) as c:
        for r in (
            c.get("/nowhere", headers={"X-Request-ID": "r1"}),  # 404 of the router
            c.post("/v1/evaluate", content=b"x" * 2000, headers={"X-Request-ID": "r1"}),  # 413
            c.post(
                "/v1/evaluate",
                content=b"a",
                headers={"X-Request-ID": "r1", "content-type": "text/plain"},
            ),  # 415
            c.post("/v1/evaluate", json={"grid": {"points": 1}}, headers={"X-Request-ID": "r1"}),
        ):
            assert r.status_code in (404, 413, 415, 422)
            assert r.headers["x-request-id"] == "r1", r.status_code


def test_the_request_id_is_logged(client, caplog):
    with caplog.at_level(logging.INFO, logger="seatopt.http"):
        client.get("/v1/version", headers={"X-Request-ID": "logged-1"})
    line = next(r for r in caplog.records if r.name == "seatopt.http")
    assert "GET /v1/version 200" in line.getMessage()
    assert "request_id=logged-1" in line.getMessage()
    record = logging.LogRecord("x", logging.INFO, __file__, 1, "m", None, None)
    assert RequestIdFilter().filter(record) and record.request_id == "-"  # outside a request


# -- 415 -------------------------------------------------------------------------------


def test_an_unsupported_media_type_is_a_415_naming_it(client):
    r = client.post(
        "/v1/evaluate",
        content=b"design=1",
        headers={"content-type": "application/x-www-form-urlencoded"},
    )
    assert r.status_code == 415
    assert r.headers["content-type"] == "application/problem+json"
    assert r.headers["accept"] == "application/json"
    body = r.json()
    assert body["type"].endswith("/unsupported-media-type") and body["status"] == 415
    assert "application/x-www-form-urlencoded" in body["detail"]
    assert "application/json" in body["detail"]
    assert body["errors"] == [{"field": "content-type", "message": body["detail"]}]


def test_json_with_parameters_or_a_json_suffix_is_accepted(client):
    for media in ("application/json; charset=utf-8", "application/merge-patch+json"):
        r = client.post(
            "/v1/evaluate",
            content=b'{"grid": {"points": 3}}',
            headers={"content-type": media},
        )
        assert r.status_code == 200, (media, r.text)


def test_a_route_without_a_body_ignores_the_media_type(client):
    r = client.get("/v1/presets", headers={"content-type": "text/plain"})
    assert r.status_code == 200


def test_a_route_declares_extra_media_types_in_its_spec(tmp_path):
    app = _app(tmp_path)
    router = APIRouter()

    @router.post(
        "/v1/test-csv",
        openapi_extra={"requestBody": {"content": {"text/csv": {"schema": {"type": "string"}}}}},
    )
    async def take_csv(request: Request) -> dict:
        return {"bytes": len(await request.body())}

    app.include_router(router)
    route = router.routes[0]
    assert accepted_media_types(route) == ("text/csv",)
    with TestClient(app) as c:
        assert c.post(
            "/v1/test-csv", content=b"a,b\n1,2\n", headers={"content-type": "text/csv"}
        ).json() == {"bytes": 8}
        r = c.post("/v1/test-csv", content=b"{}", headers={"content-type": "application/xml"})
        assert r.status_code == 415 and "text/csv" in r.json()["detail"]


def test_every_operation_with_a_body_documents_the_415(client):
    spec = client.get("/openapi.json").json()
    with_body = [
        (m, p) for p, item in spec["paths"].items() for m, op in item.items() if "requestBody" in op
    ]
    assert len(with_body) >= 10
    for m, p in with_body:
        resp = spec["paths"][p][m]["responses"]["415"]
        assert "application/problem+json" in resp["content"], (m, p)


# -- CORS ------------------------------------------------------------------------------


def test_no_cors_headers_by_default(client):
    r = client.get("/health", headers={"Origin": "https://app.example.com"})
    assert "access-control-allow-origin" not in r.headers
    r = client.options(
        "/v1/evaluate",
        headers={"Origin": "https://app.example.com", "Access-Control-Request-Method": "POST"},
    )
    assert "access-control-allow-origin" not in r.headers


def test_cors_origins_from_the_settings(tmp_path, monkeypatch):
    monkeypatch.setenv("SEATOPT_CORS_ORIGINS", "https://app.example.com, http://localhost:3000")
    monkeypatch.setenv("SEATOPT_JOB_DB", str(tmp_path / "jobs.sqlite3"))
    settings = load_settings(workers=1)
    assert settings.cors_origins == ("https://app.example.com", "http://localhost:3000")
    with TestClient(create_app(settings)) as c:
        ok = c.options(
            "/v1/evaluate",
            headers={"Origin": "http://localhost:3000", "Access-Control-Request-Method": "POST"},
        )
        assert ok.status_code == 200
        assert ok.headers["access-control-allow-origin"] == "http://localhost:3000"
        r = c.get("/health", headers={"Origin": "https://app.example.com"})
        assert r.headers["access-control-allow-origin"] == "https://app.example.com"
        assert "x-request-id" in r.headers["access-control-expose-headers"].lower()
        other = c.get("/health", headers={"Origin": "https://evil.example.org"})
        assert "access-control-allow-origin" not in other.headers


def test_a_malformed_cors_origin_refuses_to_start(monkeypatch):
    monkeypatch.setenv("SEATOPT_CORS_ORIGINS", "app.example.com/path")
    with pytest.raises(SettingsError, match="SEATOPT_CORS_ORIGINS"):
        load_settings()


# -- one source for limits ---------------------------------------------------------------


def _limited(spec):
    """(component, property, keyword, value, setting) of every limited field."""
    out = []
    for comp, schema in spec["components"]["schemas"].items():
        for prop, sub in schema.get("properties", {}).items():
            if "x-seatopt-limit" in sub:
                name = sub["x-seatopt-limit"].removeprefix("SEATOPT_").lower()
                keyword = LIMITED[name]
                values = [sub.get(keyword)] + [m.get(keyword) for m in sub.get("anyOf", [])]
                out.append((comp, prop, keyword, next(v for v in values if v is not None), name))
    return out


def test_the_spec_states_the_server_limits(tmp_path):
    settings = Settings(
        job_db=str(tmp_path / "j.sqlite3"), max_signal_samples=1234, max_grid_points=77
    )
    spec = create_app(settings).openapi()
    limited = _limited(spec)
    found = {(c, p) for c, p, *_ in limited}
    assert {
        ("ComfortRequest", "signal"),
        ("ComfortRequest", "x"),
        ("ComfortRequest", "y"),
        ("ComfortRequest", "z"),
        ("ComfortRequest", "base_signal"),
        ("GridIn", "points"),
        ("OptimiseRequest", "time_limit_s"),
        ("RobustRequest", "time_limit_s"),
        ("ParetoRequest", "time_limit_s"),
        ("Problem", "errors"),
    } <= found
    for comp, prop, _, value, name in limited:
        assert value == getattr(settings, name), (comp, prop)
    # limits no bound can state are in the description, with this server's value
    simulate = spec["components"]["schemas"]["SimulateRequest"]["properties"]
    assert simulate["duration"]["x-seatopt-limit-note"] == "SEATOPT_MAX_SIMULATE_SAMPLES"
    assert f"at most {settings.max_simulate_samples} " in simulate["duration"]["description"]
    assert f"at most {settings.max_response_samples} " in simulate["decimate"]["description"]
    assert f"at most {settings.max_body_bytes} bytes" in spec["info"]["description"]
    # the committed spec is the default settings'
    committed = __import__("json").loads((ROOT / "openapi" / "openapi.json").read_text())
    defaults = Settings()
    for comp, prop, _, value, name in _limited(committed):
        assert value == getattr(defaults, name), (comp, prop)
    assert set(_limited(committed)) == set(_limited(create_app(Settings()).openapi()))


def test_a_request_within_the_spec_passes_the_limit_and_one_beyond_fails_naming_it(tmp_path):
    with TestClient(_app(tmp_path, max_signal_samples=1000, max_grid_points=50)) as c:
        spec = c.get("/openapi.json").json()
        signal = spec["components"]["schemas"]["ComfortRequest"]["properties"]["signal"]
        n = next(m["maxItems"] for m in signal["anyOf"] if "maxItems" in m)
        assert n == 1000
        ok = c.post("/v1/comfort", json={"signal": [0.1, -0.1] * (n // 2), "sample_rate": 400.0})
        assert ok.status_code == 200, ok.text
        over = c.post(
            "/v1/comfort", json={"signal": [0.1, -0.1] * (n // 2) + [0.0], "sample_rate": 400.0}
        )
        assert over.status_code == 422 and "SEATOPT_MAX_SIGNAL_SAMPLES" in over.json()["detail"]
        assert c.post("/v1/evaluate", json={"grid": {"points": 50}}).status_code == 200
        over = c.post("/v1/evaluate", json={"grid": {"points": 51}})
        assert over.status_code == 422 and "SEATOPT_MAX_GRID_POINTS" in over.json()["detail"]


def test_the_docs_state_the_default_limits():
    """docs/service.md's settings table and the signal limit in its prose are the
    settings' defaults."""
    text = (ROOT / "docs" / "service.md").read_text()
    rows = dict(re.findall(r"^\| `SEATOPT_([A-Z_]+)` \| ([^|]+) \|", text, flags=re.M))
    defaults = Settings()
    checked = 0
    for name, shown in rows.items():
        value = getattr(defaults, name.lower())
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            number = shown.strip().replace(" ", "").replace(",", "")
            if number.endswith("MiB"):
                assert float(number[:-3]) * 2**20 == value, name
            elif re.fullmatch(r"[0-9.]+", number):
                assert float(number) == value, name
            else:
                continue
            checked += 1
    assert checked >= 10
    assert {f"SEATOPT_{n.upper()}" for n in Settings.model_fields} == {f"SEATOPT_{n}" for n in rows}
    assert "2,000,000" not in text and "2 000 000" not in text
    assert "SEATOPT_MAX_SIGNAL_SAMPLES" in text


# -- figures and shared enums ------------------------------------------------------------


def test_a_figure_is_labelled_with_its_image_type_unless_bytes_are_asked_for(client):
    body = {"format": "svg", "dofs": ["head"]}
    r = client.post("/v1/figures/transmissibility", json=body)
    assert r.headers["content-type"] == "image/svg+xml" and b"<svg" in r.content[:2000]
    assert r.headers["content-disposition"] == 'inline; filename="transmissibility.svg"'
    r = client.post(
        "/v1/figures/transmissibility", json=body, headers={"Accept": "application/octet-stream"}
    )
    assert r.headers["content-type"] == "application/octet-stream" and b"<svg" in r.content[:2000]
    r = client.post(
        "/v1/figures/transmissibility",
        json={"format": "png"},
        headers={"Accept": "image/png, application/octet-stream;q=0.5"},
    )
    assert r.headers["content-type"] == "image/png" and r.content.startswith(b"\x89PNG")


def test_shared_enums_are_components_with_optims_values_and_requests_hold_plain_strings(client):
    import typing

    from optim.physics.design import DesignVariable
    from optim.physics.presets import PresetName
    from service.schemas.comfort import SimulateRequest

    schemas = client.get("/openapi.json").json()["components"]["schemas"]
    assert schemas["PresetName"]["enum"] == list(typing.get_args(PresetName))
    assert schemas["DesignVariable"]["enum"] == list(typing.get_args(DesignVariable))
    assert schemas["SimulateRequest"]["properties"]["preset"]["$ref"].endswith("/PresetName")
    req = SimulateRequest.model_validate({"preset": "literature", "input": "bump"})
    assert type(req.preset) is str and type(req.input) is str
