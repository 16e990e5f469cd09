"""/v1/simulate, /v1/comfort, comfort in /v1/evaluate and the comfort objectives."""

import numpy as np
import pytest
from fastapi.testclient import TestClient

from optim import get_preset
from optim.comfort import weighting
from optim.objectives import Objective, objective_values
from optim.ride import ride_comfort
from service.app import create_app


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app())


def test_simulate_road_agrees_with_the_psd_route(client):
    r = client.post("/v1/simulate", json={"duration": 120, "decimate": 20})
    assert r.status_code == 200
    body = r.json()
    assert len(body["time"]) == len(body["head_acceleration"]) == 120 * 400 // 20 + 1
    assert body["metrics"]["aw"] == pytest.approx(body["psd_metrics"]["aw"], rel=0.05)
    assert body["metrics"]["vdv"] > 0 and body["metrics"]["comfort"]


def test_simulate_bump(client):
    r = client.post("/v1/simulate", json={"input": "bump", "duration": 5})
    assert r.status_code == 200
    assert r.json()["psd_metrics"] is None and r.json()["metrics"]["crest_factor"] > 3


def test_comfort_of_an_uploaded_sine(client):
    fs, f = 500.0, 4.0
    t = np.arange(0, 20, 1 / fs)
    r = client.post("/v1/comfort", json={"signal": np.sin(2 * np.pi * f * t).tolist(),
                                         "sample_rate": fs,
                                         "base_signal": (2 * np.sin(2 * np.pi * f * t)).tolist()})
    assert r.status_code == 200
    body = r.json()
    # zero-padded edges cost a little at the start and end of a 20 s record
    assert body["aw"] == pytest.approx(abs(weighting(f)) / np.sqrt(2), rel=0.02)
    assert body["seat"] == pytest.approx(0.5, rel=1e-9)


def test_evaluate_with_a_road(client):
    r = client.post("/v1/evaluate", json={"road": {"road_class": "D", "speed": 15},
                                          "outputs": ["peaks"]})
    assert r.status_code == 200
    ref = ride_comfort(get_preset("study-calibrated").parameters, "D", 15.0)
    assert r.json()["comfort"]["aw"] == pytest.approx(ref.aw, rel=1e-12)


def test_comfort_objective_matches_ride_comfort():
    p = get_preset("study-calibrated").parameters
    ref = ride_comfort(p, "C", 20.0, daily_duration=2 * 3600)
    aw = objective_values([p], Objective(kind="weighted_rms"))[0]
    assert aw == pytest.approx(ref.aw, rel=1e-3)
    assert objective_values([p], Objective(kind="a8", daily_duration=2 * 3600))[0] == \
        pytest.approx(aw * 0.5, rel=1e-12)
    assert objective_values([p], Objective(kind="vdv", daily_duration=2 * 3600))[0] == \
        pytest.approx((3 * 7200) ** 0.25 * aw, rel=1e-12)


def test_optimise_a8(client):
    r = client.post("/v1/optimise", json={"objective": {"kind": "a8"}, "starts": 3})
    assert r.status_code == 200
    j = r.json()
    assert j["status"] == "optimal"
    base = ride_comfort(get_preset("study-calibrated").parameters).a8
    assert j["objective"] < base


@pytest.mark.parametrize("path,body,field", [
    ("/v1/simulate", {"road": {"speed": -1}}, "road.speed"),
    ("/v1/simulate", {"road": {"speed": 5e-324}}, "road.speed"),
    ("/v1/simulate", {"road": {"road_class": "Z"}}, "road.road_class"),
    ("/v1/simulate", {"sample_rate": 100}, "sample_rate"),
    ("/v1/comfort", {"signal": [], "sample_rate": 500}, "signal"),
    ("/v1/comfort", {"signal": [1.0, 2.0, 3.0], "sample_rate": 100}, "sample_rate"),
    ("/v1/comfort", {"signal": [1.0, 2.0], "sample_rate": 500, "base_signal": [1.0]},
     "base_signal"),
    ("/v1/optimise", {"objective": {"kind": "vdv", "road": {"road_class": "X"}}},
     "objective.road.road_class"),
])
def test_bad_comfort_requests(client, path, body, field):
    r = client.post(path, json=body)
    assert r.status_code == 422, r.text
    assert field in [e["field"] for e in r.json()["errors"]]


def test_nan_signal_is_rejected(client):
    r = client.post("/v1/comfort", content='{"signal": [1.0, NaN], "sample_rate": 500}',
                    headers={"content-type": "application/json"})
    assert r.status_code == 422
