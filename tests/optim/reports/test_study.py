"""Golden run of the study's experiments on the model (deterministic)."""

import numpy as np
import pytest

from optim.reports.study import STUDY_RSM_BOUNDS, TAGUCHI_LEVELS, run_rsm_study, run_taguchi_study


@pytest.fixture(scope="module")
def rsm(calibrated):
    return run_rsm_study(calibrated)


@pytest.fixture(scope="module")
def tag(calibrated):
    return run_taguchi_study(calibrated)


def test_ccd_stays_within_the_study_bounds(rsm):
    Z = rsm.space.decode(rsm.X)
    lo = np.array([b[0] for b in STUDY_RSM_BOUNDS.values()])
    hi = np.array([b[1] for b in STUDY_RSM_BOUNDS.values()])
    assert np.all(Z >= lo - 1e-15) and np.all(Z <= hi + 1e-15)
    assert len(rsm.y) == 30 and np.all(np.isfinite(rsm.y))


def test_rsm_golden_values(rsm):
    fs = rsm.surface.fit_statistics()
    assert fs.r2 == pytest.approx(0.96743, abs=1e-4)
    assert fs.pred_r2 == pytest.approx(0.81244, abs=1e-4)
    coef = dict(zip(rsm.surface.term_names_, rsm.surface.coef_, strict=True))
    assert coef["l=m"] == pytest.approx(-0.9950, abs=1e-3)
    assert coef["t"] == pytest.approx(0.3458, abs=1e-3)
    assert coef["L"] == pytest.approx(-0.0496, abs=1e-3)
    an = rsm.surface.anova()
    assert an.row("Pure Error").ss < 1e-20 and an.row("Lack of Fit").f is None
    assert [s.suggested for s in rsm.sequential].index(True) == 2  # quadratic


def test_taguchi_golden_values(tag):
    res = tag.result
    eff = {t.factor: t.effect for t in res.tables}
    assert eff["theta"] == pytest.approx(-0.8785, abs=1e-3)
    assert eff["k"] == pytest.approx(0.0144, abs=1e-3)
    assert res.best_run == 4 and tag.y[4] == pytest.approx(0.3535, abs=1e-3)
    assert tag.confirmation == pytest.approx(res.predicted_mean, rel=1e-9)
    assert tag.values.shape == (8, 7) and list(TAGUCHI_LEVELS)[0] == "beam_length"


def test_nlp_beats_every_method_on_the_same_objective(calibrated, rsm, tag):
    from optim.reports.study import run_optimisation_study

    rows = {
        r.method.split(" (")[0] if r.method.startswith("RSM") else r.method: r
        for r in run_optimisation_study(calibrated, rsm, tag)
    }
    nlp = rows["NLP 4 Hz, bounds only"]
    for other in (
        "RSM-QP",
        "Taguchi best run",
        "Taguchi predicted optimum",
        "GA 4 Hz, bounds only",
    ):
        assert nlp.at_4hz <= rows[other].at_4hz, other
    assert rows["NLP 4 Hz, constrained"].at_4hz <= rows["GA 4 Hz, constrained"].at_4hz
    assert rows["NLP 4 Hz, constrained"].feasible and rows["GA 4 Hz, constrained"].feasible
    band = rows["NLP band peak, constr."]
    assert band.band_peak <= rows["NLP 4 Hz, constrained"].band_peak
    # the same problems as the golden tier's default requests (checked there
    # against differential evolution)
    from tests.optim.solvers.test_golden_optima import GOLDEN

    assert nlp.at_4hz == pytest.approx(GOLDEN["study-calibrated", "4 Hz, bounds only"], rel=1e-5)
    assert rows["NLP 4 Hz, constrained"].at_4hz == pytest.approx(
        GOLDEN["study-calibrated", "4 Hz, constrained"], rel=1e-5
    )
    assert band.band_peak == pytest.approx(
        GOLDEN["study-calibrated", "band peak, constrained"], rel=1e-5
    )
