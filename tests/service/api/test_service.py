"""HTTP API: round trips, 422s with the offending field, OpenAPI drift."""

import json
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

import optim
from service.app import create_app

ROOT = Path(__file__).resolve().parents[3]
RUN1 = optim.TAGUCHI_RUN1.as_dict()


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app())


def test_health(client):
    r = client.get("/health")
    assert r.status_code == 200 and r.json() == {"status": "ok", "version": optim.__version__}


def test_evaluate_round_trips_a_design(client):
    r = client.post("/v1/evaluate", json={"design": RUN1, "grid": {"points": 64}})
    assert r.status_code == 200
    body = r.json()
    expected = optim.TAGUCHI_RUN1.parameters(optim.get_preset("study-calibrated"))
    assert body["parameters"] == expected.as_dict()
    assert len(body["frequencies_hz"]) == 64
    fr = optim.frequency_response(expected, body["frequencies_hz"])
    assert body["road"]["head"]["magnitude"] == pytest.approx(fr.magnitude("head").tolist())
    assert body["floor"]["head"]["phase_deg"] == pytest.approx(
        fr.phase_deg("head", "floor").tolist()
    )
    assert [round(p["frequency_hz"], 3) for p in body["peaks"]] == [1.39, 3.98]
    assert body["target"]["frequency_hz"] == 4.0
    assert len(body["modes"]) == 7
    assert body["matrices"]["coordinates"][-1] == "zc"
    assert len(body["matrices"]["K"]) == 8


def test_evaluate_explicit_parameters_and_outputs(client):
    p = optim.get_preset("literature").parameters.as_dict()
    r = client.post("/v1/evaluate", json={"parameters": p, "outputs": ["peaks"]})
    assert r.status_code == 200
    body = r.json()
    assert body["preset"] is None and body["road"] is None and body["modes"] is None
    assert body["band_peak"]["magnitude"] > 1


BAD = [
    ({"target_hz": "NaN"}, "target_hz"),
    (
        {"parameters": optim.get_preset("literature").parameters.as_dict() | {"m2": -36.0}},
        "parameters.m2",
    ),
    ({"grid": {"points": 0}}, "grid.points"),
    ({"grid": {"points": 10**7}}, "grid.points"),
    ({"grid": {"start_hz": 10.0, "stop_hz": 1.0}}, "grid.stop_hz"),
    ({"preset": "truck"}, "preset"),
    ({"colour": "red"}, "colour"),
    ({"design": RUN1 | {"spring_stiffness": 20000.0}}, "design"),
    (
        {"design": RUN1, "parameters": optim.get_preset("literature").parameters.as_dict()},
        "parameters",
    ),
    ({"outputs": ["everything"]}, "outputs.0"),
]


@pytest.mark.parametrize("body,field", BAD)
def test_bad_input_is_a_422_problem_naming_the_field(client, body, field):
    r = client.post("/v1/evaluate", json=body)
    assert r.status_code == 422
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["status"] == 422
    assert field in [e["field"] for e in problem["errors"]]
    assert problem["detail"]


def test_raw_nan_literal_is_rejected(client):
    r = client.post(
        "/v1/evaluate",
        content='{"design": {"beam_length": NaN}}',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422


def test_openapi_spec_is_committed_and_current():
    committed = json.loads((ROOT / "openapi" / "openapi.json").read_text())
    assert committed == json.loads(json.dumps(create_app().openapi()))
