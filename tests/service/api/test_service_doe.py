"""/v1/doe, /v1/anova, /v1/taguchi: results and 422s."""

import numpy as np
import pytest
from fastapi.testclient import TestClient

from optim.reports.study import STUDY_RSM_BOUNDS, TAGUCHI_LEVELS, run_taguchi_study
from service.app import create_app
from tests.optim.doe.test_rsm import MONTGOMERY_X, MONTGOMERY_Y

# 4 Hz head/road magnitude at the centre of the study's cushion space
# (golden value of the study-calibrated preset).
CENTRE = 2.3303

CUSHION = [
    {"name": n, "low": lo, "high": hi, "units": "m"} for n, (lo, hi) in STUDY_RSM_BOUNDS.items()
]


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app())


def test_doe_ccd_evaluated_on_the_model(client):
    r = client.post(
        "/v1/doe",
        json={"factors": CUSHION, "bounds_at": "axial", "evaluate": {"preset": "study-calibrated"}},
    )
    assert r.status_code == 200
    body = r.json()
    assert len(body["coded"]) == 30 and body["alpha"] == 1.0
    assert body["responses"][-1] == pytest.approx(CENTRE, abs=1e-4)
    assert all(v is None for v in body["infeasible"])
    # the same constraint definition as the optimisers: some runs of the
    # study's cushion space sag too much or crowd the cell walls
    flat = {name for run in body["violated"] for name in run}
    assert flat <= {"wall_clearance", "cushion_compression", "thickness_ratio"}
    assert "cushion_compression" in flat
    from optim import get_preset
    from optim.physics.design import TAGUCHI_RUN1
    from optim.problem.constraints import evaluate_constraints

    d = TAGUCHI_RUN1.replace(**dict(zip(body["factors"], body["actual"][0], strict=True)))
    expected = [
        r.name for r in evaluate_constraints(d, get_preset("study-calibrated")) if not r.satisfied
    ]
    assert body["violated"][0] == expected


def test_doe_reports_infeasible_runs_instead_of_failing(client):
    r = client.post(
        "/v1/doe", json={"factors": CUSHION[:1], "kind": "lhs", "runs": 5, "evaluate": {}}
    )
    body = r.json()
    assert r.status_code == 200
    assert [v is None for v in body["responses"]] == [m is not None for m in body["infeasible"]]


def test_anova_on_uploaded_data_matches_library(client):
    r = client.post(
        "/v1/anova",
        json={"runs": MONTGOMERY_X.tolist(), "coded": True, "responses": MONTGOMERY_Y.tolist()},
    )
    assert r.status_code == 200
    body = r.json()
    coef = [c["estimate"] for c in body["coefficients"]]
    np.testing.assert_allclose(coef, [79.94, 0.995, 0.515, 0.25, -1.376, -1.001], atol=6e-4)
    # term fields in Design-Expert's notation (Montgomery Ex. 11.2 prints AB, A², B²)
    assert [c["term"] for c in body["coefficients"]] == ["Intercept", "A", "B", "AB", "A²", "B²"]
    assert {"AB", "A²", "B²"} <= {a["source"] for a in body["anova"]}
    lof = next(a for a in body["anova"] if a["source"] == "Lack of Fit")
    assert lof["df"] == 3 and lof["p"] == pytest.approx(0.2897, abs=1e-3)
    assert body["canonical"]["nature"] == "maximum"
    assert next(s for s in body["sequential"] if s["suggested"])["source"] == "Quadratic vs 2FI"


def test_anova_in_actual_units(client):
    X = np.array(MONTGOMERY_X)
    Z = 85 + 5 * X[:, [0]], 175 + 5 * X[:, [1]]
    runs = np.hstack(Z).tolist()
    r = client.post(
        "/v1/anova",
        json={
            "runs": runs,
            "responses": MONTGOMERY_Y.tolist(),
            "factors": [
                {"name": "time", "low": 80, "high": 90},
                {"name": "temp", "low": 170, "high": 180},
            ],
        },
    )
    assert r.status_code == 200
    coefs = r.json()["coefficients"]
    assert coefs[1]["term"] == "time" and coefs[1]["actual"] is not None


def test_anova_on_the_model_reports_lack_of_fit_not_estimable(client):
    r = client.post("/v1/anova", json={"design": {"factors": CUSHION, "bounds_at": "axial"}})
    assert r.status_code == 200
    body = r.json()
    assert any("pure error is zero" in n for n in body["notes"])
    assert body["fit_statistics"]["r2"] == pytest.approx(0.96743, abs=1e-4)


def test_taguchi_on_the_model_matches_the_study_run(client):
    factors = [{"name": n, "levels": list(v)} for n, v in TAGUCHI_LEVELS.items()]
    r = client.post("/v1/taguchi", json={"array": "L8", "factors": factors, "evaluate": {}})
    assert r.status_code == 200
    body = r.json()
    from optim import get_preset

    ref = run_taguchi_study(get_preset("study-calibrated"))
    np.testing.assert_allclose(
        [t["effect"] for t in body["tables"]], [t.effect for t in ref.result.tables], rtol=1e-12
    )
    assert body["confirmation"] == pytest.approx(ref.confirmation)


def test_taguchi_measured_responses_with_replicates(client):
    r = client.post(
        "/v1/taguchi",
        json={
            "array": "L4",
            "kind": "nominal",
            "pool": None,
            "factors": [{"name": "a", "levels": [1, 2]}, {"name": "b", "levels": [1, 2]}],
            "responses": [[10.0, 10.2], [9.0, 9.5], [11.0, 10.1], [10.0, 10.4]],
        },
    )
    assert r.status_code == 200
    assert len(r.json()["sn_db"]) == 4
    rows = r.json()["anova"]
    assert sum(a["contribution_percent"] for a in rows[:-1]) == pytest.approx(100.0)
    assert sum(a["raw_percent"] for a in rows[:-1]) == pytest.approx(100.0)
    tg = client.post(
        "/v1/taguchi",
        json={
            "array": "L4",
            "kind": "nominal-taguchi",
            "pool": None,
            "factors": [{"name": "a", "levels": [1, 2]}, {"name": "b", "levels": [1, 2]}],
            "responses": [[10.0, 10.2], [9.0, 9.5], [11.0, 10.1], [10.0, 10.4]],
        },
    ).json()
    from optim.doe.taguchi import sn_ratio

    assert tg["sn_db"] == pytest.approx(
        sn_ratio(
            np.array([[10.0, 10.2], [9.0, 9.5], [11.0, 10.1], [10.0, 10.4]]), "nominal-taguchi"
        ).tolist()
    )


def test_doe_box_behnken_and_resolution_v(client):
    six = [{"name": f"f{i}", "low": 0, "high": 1} for i in range(6)]
    r = client.post("/v1/doe", json={"kind": "box-behnken", "factors": six, "center": 6})
    assert r.status_code == 200 and len(r.json()["coded"]) == 48 + 6  # Box & Behnken 1960
    r = client.post(
        "/v1/doe",
        json={
            "kind": "ccd",
            "factors": six[:5],
            "center": 2,
            "cube": "resolution-V",
            "alpha": "practical",
        },
    )
    body = r.json()
    assert len(body["coded"]) == 16 + 10 + 2 and body["alpha"] == pytest.approx(5**0.25)


BAD = [
    (
        "/v1/anova",
        {"runs": [[0, 0], [1, 1]], "coded": True, "responses": [1, 2]},
        "runs",
        "at least 6 runs",
    ),
    (
        "/v1/anova",
        {"runs": [[1, 1]] * 8, "coded": True, "responses": list(range(8))},
        "runs",
        "singular",
    ),
    (
        "/v1/anova",
        {"runs": MONTGOMERY_X.tolist(), "coded": True, "responses": MONTGOMERY_Y.tolist()[:-1]},
        "responses",
        "13 responses",
    ),
    ("/v1/anova", {"runs": [[0, 0]], "responses": [1]}, "factors", "factor bounds"),
    (
        "/v1/anova",
        {"runs": [[0, 0], [1]], "coded": True, "responses": [1, 2]},
        "runs",
        "equal length",
    ),
    (
        "/v1/doe",
        {"factors": [{"name": "colour", "low": 0, "high": 1}], "kind": "lhs", "evaluate": {}},
        "factors",
        "expected names among beam_length",
    ),
    ("/v1/doe", {"factors": CUSHION[:1]}, "factors", "at least 2 factors for a ccd"),
    (
        "/v1/doe",
        {
            "kind": "box-behnken",
            "factors": [{"name": f"f{i}", "low": 0, "high": 1} for i in range(8)],
        },
        "factors",
        "Box & Behnken (1960) tabulate",
    ),
    ("/v1/doe", {"factors": CUSHION, "cube": "resolution-V"}, "cube", "5 to 8"),
    ("/v1/doe", {"factors": [{"name": "a", "low": 1, "high": 0}]}, "factors.0.high", "low < high"),
    (
        "/v1/taguchi",
        {"array": "L8", "factors": [{"name": "a", "levels": [1, 2]}], "responses": [[1.0]] * 7},
        "responses",
        "expected 8 runs",
    ),
    (
        "/v1/taguchi",
        {"array": "L8", "factors": [{"name": "a", "levels": [1, 2, 3]}], "responses": [[1.0]] * 8},
        "factors.0.levels",
        "expected 2",
    ),
    (
        "/v1/taguchi",
        {"array": "L8", "factors": [{"name": "size", "levels": [1, 2]}], "evaluate": {}},
        "factors",
        "expected names among beam_length",
    ),
]


@pytest.mark.parametrize("path,body,field,msg", BAD)
def test_bad_requests_are_specific_422s(client, path, body, field, msg):
    r = client.post(path, json=body)
    assert r.status_code == 422, r.text
    problem = r.json()
    assert field in [e["field"] for e in problem["errors"]]
    assert msg in problem["detail"]


def test_nan_responses_are_rejected(client):
    r = client.post(
        "/v1/anova",
        content='{"runs": [[0]], "coded": true, "responses": [NaN]}',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422
    assert "responses.0" in [e["field"] for e in r.json()["errors"]]
