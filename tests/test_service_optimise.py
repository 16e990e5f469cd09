"""/v1/optimise: results, infeasible statuses as 200, 422s."""

import pytest
from fastapi.testclient import TestClient

from service.app import create_app

CUSHION = ["beam_length", "vertical_length", "horizontal_length", "wall_thickness"]


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app())


def test_nlp_default_request(client):
    r = client.post("/v1/optimise", json={"starts": 4})
    assert r.status_code == 200
    body = r.json()
    assert body["status"] == "optimal" and body["success"]
    # golden value: the constrained 4 Hz optimum of the README's methods table
    assert body["objective"] == pytest.approx(0.31261, abs=1e-4)
    names = {c["name"] for c in body["constraints"] if c["active"]}
    assert "isolator_load_margin" in names


@pytest.mark.parametrize("method", ["ga", "rsm-qp", "taguchi"])
def test_other_methods(client, method):
    body = {"method": method, "generations": 5, "free": CUSHION,
            "bounds": {"vertical_length": [0.00254359, 0.00744]}}
    r = client.post("/v1/optimise", json=body)
    assert r.status_code == 200
    j = r.json()
    assert j["method"] == method and j["design"] is not None
    assert j["status"] in ("optimal", "acceptable", "infeasible")
    if not j["success"]:
        assert j["violated"]


def test_contradictory_bounds_are_a_200_infeasible(client):
    r = client.post("/v1/optimise", json={"bounds": {"spring_stiffness": [90000, 30000]}})
    assert r.status_code == 200
    j = r.json()
    assert j["status"] == "infeasible" and j["violated"] == ["bound:spring_stiffness"]


def test_impossible_load_is_a_200_infeasible(client):
    r = client.post("/v1/optimise", json={"supported_mass": 2000, "starts": 2})
    assert r.status_code == 200
    j = r.json()
    assert j["status"] == "infeasible" and "isolator_load_margin" in j["violated"]


@pytest.mark.parametrize("body,field", [
    ({"method": "simplex"}, "method"),
    ({"free": ["colour"]}, "free.0"),
    ({"free": ["theta_deg"], "bounds": {"spring_stiffness": [1, 2]}}, "bounds.spring_stiffness"),
    ({"time_limit_s": 1000}, "time_limit_s"),
    ({"starts": 0}, "starts"),
    ({"objective": {"band_hz": [20, 0.5], "kind": "band_peak"}}, "objective.band_hz"),
    ({"supported_mass": -1}, "supported_mass"),
])
def test_bad_optimise_requests(client, body, field):
    r = client.post("/v1/optimise", json=body)
    assert r.status_code == 422, r.text
    assert field in [e["field"] for e in r.json()["errors"]]
