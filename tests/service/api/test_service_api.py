"""The API's shape for generated clients and operators: operation ids, tags, enums,
metadata routes, figures, gzip, evaluate returning only what was asked for."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
from fastapi.testclient import TestClient

import optim
from service.app import create_app
from service.config import Settings

RUN1 = optim.TAGUCHI_RUN1.as_dict()


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("api") / "jobs.sqlite3"
    with TestClient(create_app(Settings(job_db=str(db), workers=1))) as c:
        yield c


def test_operation_ids_name_the_operation_and_statuses_are_enums(client):
    spec = client.get("/openapi.json").json()
    ids = {op["operationId"] for item in spec["paths"].values() for op in item.values()}
    assert {
        "evaluate",
        "optimise",
        "simulate",
        "create_job",
        "get_job",
        "list_jobs",
        "cancel_job",
        "list_presets",
        "design_space",
        "version",
    } <= ids
    assert all(len(op["tags"]) == 1 for item in spec["paths"].values() for op in item.values())
    schemas = spec["components"]["schemas"]
    # shared enums are components (service/schemas/spec.py)
    status = schemas["JobSummary"]["properties"]["status"]["$ref"].rsplit("/", 1)[1]
    assert set(schemas[status]["enum"]) == {
        "queued",
        "running",
        "succeeded",
        "failed",
        "cancelled",
        "interrupted",
    }
    solve = schemas["OptimiseResponse"]["properties"]["status"]["$ref"].rsplit("/", 1)[1]
    assert "cancelled" in schemas[solve]["enum"]
    # typed design and stats: a result's design is a DesignIn, postable as is
    props = schemas["OptimiseResponse"]["properties"]
    assert {"$ref": "#/components/schemas/DesignIn"} in props["design"]["anyOf"]
    assert props["stats"] == {
        "$ref": "#/components/schemas/OptimiseStats",
        "description": props["stats"]["description"],
    }
    assert "spread" in schemas["OptimiseStats"]["properties"]


def test_presets_design_space_and_version(client):
    presets = client.get("/v1/presets").json()
    assert [p["name"] for p in presets] == list(optim.PRESET_NAMES)
    cal = next(p for p in presets if p["name"] == "study-calibrated")
    assert cal["parameters"] == optim.get_preset("study-calibrated").parameters.as_dict()
    space = client.get("/v1/design-space").json()
    assert [v["name"] for v in space["variables"]] == list(optim.DESIGN_VARIABLES)
    theta = next(v for v in space["variables"] if v["name"] == "theta_deg")
    assert theta["units"] == "deg" and theta["default_bounds"] == [60.0, 140.0]
    assert "isolator_load_margin" in {c["name"] for c in space["constraints"]}
    v = client.get("/v1/version").json()
    assert v["seatopt"] == optim.__version__ and v["api"] == "v1"


def test_evaluate_returns_only_the_dofs_and_references_asked_for(client):
    r = client.post(
        "/v1/evaluate",
        json={
            "design": RUN1,
            "grid": {"points": 16},
            "dofs": ["head", "seat"],
            "references": ["floor"],
            "outputs": ["transmissibility"],
        },
    )
    assert r.status_code == 200
    body = r.json()
    assert body["road"] is None and set(body["floor"]) == {"head", "seat"}


def test_large_responses_are_gzipped(client):
    r = client.post(
        "/v1/evaluate", json={"grid": {"points": 5000}}, headers={"accept-encoding": "gzip"}
    )
    assert r.status_code == 200 and r.headers["content-encoding"] == "gzip"
    assert int(r.headers["content-length"]) < len(r.content) / 2
    small = client.get("/health", headers={"accept-encoding": "gzip"})
    assert "content-encoding" not in small.headers


def test_transmissibility_figure_png_and_svg(client):
    r = client.post(
        "/v1/figures/transmissibility",
        json={"design": RUN1, "dofs": ["head", "seat"], "reference": "floor"},
    )
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    assert r.content.startswith(b"\x89PNG\r\n\x1a\n")
    r = client.post("/v1/figures/transmissibility", json={"format": "svg"})
    assert r.headers["content-type"] == "image/svg+xml"
    assert ET.fromstring(r.content).tag.endswith("svg")


def test_ride_figure(client):
    r = client.post("/v1/figures/ride", json={"duration": 2.0, "format": "svg"})
    assert r.status_code == 200 and b"head acceleration" in r.content
    r = client.post("/v1/figures/ride", json={"duration": 600, "sample_rate": 5000})
    assert r.status_code == 422 and r.json()["errors"][0]["field"] == "duration"


def test_study_figure_needs_a_succeeded_study_job(client):
    r = client.post(
        "/v1/jobs",
        json={
            "kind": "doe",
            "request": {
                "factors": [{"name": "a", "low": 0, "high": 1}, {"name": "b", "low": 0, "high": 1}]
            },
        },
    )
    job = r.json()["id"]
    r = client.get(f"/v1/jobs/{job}/figure")
    assert r.status_code == 409 and r.headers["content-type"] == "application/problem+json"
    assert client.get("/v1/jobs/nope/figure").status_code == 404


def test_study_methods_figure_is_the_cli_plot(tmp_path):
    # The route draws a study result's methods with optim.reports.study.plot_methods, the
    # function run_study uses for study_methods.png.
    from service.operations import figures as operations

    result = {
        "methods": [
            {"method": "baseline (run 1)", "design": RUN1},
            {"method": "Taguchi predicted optimum", "design": RUN1},
        ]
    }
    png = operations.study_figure(result, "png")
    assert png.startswith(b"\x89PNG")
    svg = operations.study_figure(result, "svg").decode()
    assert "baseline (run 1)" in svg and "Taguchi predicted optimum" in svg
