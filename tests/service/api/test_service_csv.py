"""text/csv bodies next to JSON: /v1/comfort (accelerometer records), /v1/anova and
/v1/taguchi (measured runs); the 1,000,000-sample record of issue 21's acceptance 4."""

import numpy as np
import pytest
from fastapi.testclient import TestClient

from optim.comfort.metrics import weighting
from optim.comfort.signals import read_signals, signals_csv
from optim.doe.designs import orthogonal_array
from service.app import create_app
from service.config import Settings

CSV = {"content-type": "text/csv"}


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app())


def sine_record(fs=500.0, seconds=20.0):
    t = np.arange(0, seconds, 1 / fs)
    return {"x": 0.3 * np.sin(2 * np.pi * 2 * t), "z": 9.81 + np.sin(2 * np.pi * 4 * t)}


def test_a_csv_record_gives_the_json_answer(client):
    fs = 500.0
    text = signals_csv(sine_record(fs), fs, unit="g", digits=9)
    sig = read_signals(text)
    body = {k: v.tolist() for k, v in sig.channels.items()}
    as_json = client.post("/v1/comfort", json={**body, "sample_rate": sig.sample_rate})
    as_csv = client.post("/v1/comfort", content=text, headers=CSV)
    assert as_csv.status_code == 200, as_csv.text
    assert sig.sample_rate == pytest.approx(fs, rel=1e-12)
    a, b = as_json.json(), as_csv.json()
    assert b["dominant_axis"] == "z" and set(b["axes"]) == {"x", "z"}
    for key in ("aw", "vdv", "mtvv", "a8", "vibration_total_value"):
        assert b[key] == pytest.approx(a[key], rel=1e-12)
    # g was converted with 9.80665: z's 1 m/s^2 4 Hz sine weighs |Wk(4 Hz)| / sqrt(2)
    assert b["axes"]["z"]["aw"] == pytest.approx(0.7, rel=0.05)


def test_query_parameters_carry_the_json_fields(client):
    fs = 400.0
    rec = sine_record(fs)
    text = signals_csv({"signal": rec["z"]}, fs, time=False)
    r = client.post(
        "/v1/comfort?sample_rate=400&weighting=Wd&daily_duration_h=2", content=text, headers=CSV
    )
    assert r.status_code == 200, r.text
    j = client.post(
        "/v1/comfort",
        json={
            "signal": read_signals(text, sample_rate=fs).channels["signal"].tolist(),
            "sample_rate": fs,
            "weighting": "Wd",
            "daily_duration_h": 2,
        },
    ).json()
    assert r.json()["weighting"] == "Wd"
    assert r.json()["a8"] == pytest.approx(j["a8"], rel=1e-12)
    assert r.json()["a8"] == pytest.approx(r.json()["aw"] * 0.5, rel=1e-12)  # sqrt(2 h / 8 h)


@pytest.mark.parametrize(
    ("text", "query", "field", "words"),
    [
        ("t [s],z [mm/s^2]\n0,1\n0.002,2\n0.004,1\n", "", "z", "'mm/s^2'"),
        ("t [s],z [g]\n0,1\n0.002,abc\n0.004,1\n", "", "z", "line 3"),
        ("t [s],z [g]\n0,1\n0.002,\n0.004,1\n", "", "z", "empty cell"),
        ("t [s],z [g]\n0,1\n0.002,nan\n0.004,1\n", "", "z", "line 3"),
        ("t [s],z [g]\n0,1\n0.002,2,3\n0.004,1\n", "", "csv", "line 3"),
        ("t [s],z [g]\n0,1\n0.002,2\n0.006,1\n0.008,1\n0.01,1\n", "", "t", "line 3 to line 4"),
        ("t [s],z [g]\n0,1\n0.002,2\n0.001,1\n", "", "t", "increasing"),
        ("t [h],z [g]\n0,1\n0.002,2\n0.004,1\n", "", "t", "'h'"),
        ("z\n1\n2\n3\n", "sample_rate=500", "z", "unit"),
        ("z [g]\n1\n2\n3\n", "", "sample_rate", "time column"),
        ("t [s],z [g]\n0,1\n0.002,2\n0.004,1\n", "sample_rate=400", "sample_rate", "500"),
        ("t [s],acc [g]\n0,1\n0.002,2\n0.004,1\n", "", "acc", "x, y, z"),
        ("t [s],z [g],z [g]\n0,1,1\n0.002,2,2\n0.004,1,1\n", "", "z", "distinct"),
        ("# only a comment\n", "", "csv", "header"),
        ("t [s],z [g]\n", "", "csv", "at least 2"),
        ("z [g]\n1\n2\n", "sample_rate=fast", "sample_rate", "number"),
        ("z [g]\n1\n2\n", "sample_rate=500&colour=red", "colour", "query parameter"),
        ("z [g]\n1\n2\n", "sample_rate=500&weighting=Wz", "weighting", "Wk"),
        ("z [g]\n1\n2\n", "sample_rate=500&weighted=maybe", "weighted", "true or false"),
    ],
)
def test_a_bad_csv_is_a_422_naming_the_column(client, text, query, field, words):
    r = client.post(f"/v1/comfort?{query}", content=text, headers=CSV)
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    err = r.json()["errors"][0]
    assert err["field"] == field and words in err["message"], err


def test_undecodable_bytes_are_a_422(client):
    r = client.post("/v1/comfort", content=b"z [g]\n\xff\xfe\n", headers=CSV)
    assert r.status_code == 422 and r.json()["errors"][0]["field"] == "csv"


def test_query_parameters_with_json_are_refused(client):
    r = client.post("/v1/comfort?weighting=Wd", json={"signal": [0.0, 1.0], "sample_rate": 500})
    assert r.status_code == 422 and r.json()["errors"][0]["field"] == "weighting"


def test_the_spec_declares_both_media_types(client):
    paths = client.get("/openapi.json").json()["paths"]
    for path in ("/v1/comfort", "/v1/anova", "/v1/taguchi"):
        op = paths[path]["post"]
        content = op["requestBody"]["content"]
        assert set(content) == {"application/json", "text/csv"}, path
        assert content["text/csv"]["schema"]["type"] == "string"
        assert all(p["in"] == "query" for p in op["parameters"])
    spec = client.get("/openapi.json").json()

    def enum(schema):  # shared value lists are components ($ref)
        if "$ref" in schema:
            schema = spec["components"]["schemas"][schema["$ref"].rsplit("/", 1)[-1]]
        return schema["enum"]

    comfort = {p["name"]: p for p in paths["/v1/comfort"]["post"]["parameters"]}
    assert "g" in enum(comfort["units"]["schema"])
    assert enum(comfort["weighting"]["schema"])[0] == "Wk"


def test_anova_of_measured_runs_in_csv(client):
    runs = [[-1, -1], [1, -1], [-1, 1], [1, 1], [0, 0], [0, 0]]
    y = [3.1, 4.2, 3.9, 5.3, 4.1, 4.0]
    text = "A [mm],B,y\n" + "".join(f"{a},{b},{v}\n" for (a, b), v in zip(runs, y, strict=True))
    r = client.post("/v1/anova?order=linear", content=text, headers=CSV)
    assert r.status_code == 200, r.text
    j = client.post(
        "/v1/anova", json={"order": "linear", "coded": True, "runs": runs, "responses": y}
    ).json()
    got = {c["term"]: c["estimate"] for c in r.json()["coefficients"]}
    want = {c["term"]: c["estimate"] for c in j["coefficients"]}
    assert got == pytest.approx(want, rel=1e-12)
    assert got["A"] == pytest.approx((4.2 + 5.3 - 3.1 - 3.9) / 4, rel=1e-12)
    assert r.json()["factors"] == ["A", "B"]
    two = text.replace("A [mm],B,y", "A [mm],y1,y2")
    bad = client.post("/v1/anova", content=two, headers=CSV)
    assert bad.status_code == 422 and bad.json()["errors"][0]["field"] == "response"


def test_taguchi_of_measured_replicates_in_csv(client):
    A = orthogonal_array("L8")
    levels = {"beam_length": [0.0117, 0.004], "wall_thickness": [0.002, 0.003]}
    cols = {"beam_length": 0, "wall_thickness": 3}  # beam_length's level 0 is its larger value
    Y = np.random.default_rng(3).normal(2.0, 0.1, (8, 2))
    lines = ["beam_length [m],wall_thickness [m],y1,y2"]
    for i in range(8):
        vals = [levels[n][A[i, cols[n]]] for n in levels]
        lines.append(",".join(map(repr, [*vals, *Y[i].tolist()])))
    text = "\n".join(lines) + "\n"
    r = client.post("/v1/taguchi?array=L8&kind=smaller", content=text, headers=CSV)
    assert r.status_code == 200, r.text
    factors = [{"name": n, "levels": levels[n], "column": cols[n]} for n in levels]
    j = client.post(
        "/v1/taguchi", json={"array": "L8", "factors": factors, "responses": Y.tolist()}
    ).json()
    assert r.json()["sn_db"] == pytest.approx(j["sn_db"], rel=1e-12)
    assert r.json()["optimum_levels"] == j["optimum_levels"]
    assert r.json()["values"] == j["values"]
    unpooled = client.post("/v1/taguchi?array=L8&pool=none", content=text, headers=CSV).json()
    j_unpooled = client.post(
        "/v1/taguchi",
        json={"array": "L8", "factors": factors, "responses": Y.tolist(), "pool": None},
    ).json()
    assert [r["pooled"] for r in unpooled["anova"]] == [r["pooled"] for r in j_unpooled["anova"]]
    assert not any(r["pooled"] for r in unpooled["anova"])
    shuffled = "\n".join([lines[0], lines[2], lines[1], *lines[3:]]) + "\n"
    bad = client.post("/v1/taguchi?array=L8", content=shuffled, headers=CSV)
    # runs 1 and 2 share beam_length's level, so wall_thickness is the one out of order
    assert bad.status_code == 422 and bad.json()["errors"][0]["field"] == "wall_thickness"
    assert "array's order" in bad.json()["detail"]
    short = client.post("/v1/taguchi?array=L9", content=text, headers=CSV)
    assert short.status_code == 422 and "9 runs" in short.json()["detail"]


# -- acceptance 4: a 1,000,000-sample three-axis record ---------------------------------


def test_a_million_sample_record_through_csv_json_and_the_library(
    million_sample_record, million_sample_metrics, same_comfort_metrics
):
    path, sig = million_sample_record
    raw = path.read_bytes()
    assert sig.samples == 1_000_000 and set(sig.channels) == {"x", "y", "z"}
    assert sig.sample_rate == pytest.approx(1000.0, rel=1e-9)
    # gravity read in g and converted: z's mean is 9.80665 m/s^2
    assert sig.channels["z"].mean() == pytest.approx(9.80665, rel=1e-4)
    # the default SEATOPT_MAX_BODY_BYTES (16 MiB) refuses it; the record is ~31 MiB
    assert len(raw) > Settings().max_body_bytes
    small = TestClient(create_app())
    assert small.post("/v1/comfort", content=raw, headers=CSV).status_code == 413
    big = TestClient(create_app(Settings(max_body_bytes=128 * 2**20)))
    as_csv = big.post("/v1/comfort", content=raw, headers=CSV)
    assert as_csv.status_code == 200, as_csv.text
    same_comfort_metrics(as_csv.json())
    body = {k: v.tolist() for k, v in sig.channels.items()}
    as_json = big.post("/v1/comfort", json={**body, "sample_rate": sig.sample_rate})
    assert as_json.status_code == 200, as_json.text
    same_comfort_metrics(as_json.json())
    # and the metrics are those of the motion written: z's 4 Hz 0.05 g sine over white
    # noise of 0.02 g r.m.s. (flat one-sided PSD to 500 Hz), each through |Wk|
    g = 9.80665
    f = np.linspace(0.0, 500.0, 500_001)
    noise = (0.02 * g) ** 2 * np.mean(np.abs(weighting(f, "Wk")) ** 2)
    sine = (0.05 * g * abs(weighting(4.0, "Wk"))) ** 2 / 2
    assert million_sample_metrics.dominant_axis == "z"
    assert million_sample_metrics.axes["z"].aw == pytest.approx(np.sqrt(sine + noise), rel=0.01)
