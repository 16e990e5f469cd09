"""Response surfaces against statsmodels and a textbook example."""

import numpy as np
import pandas as pd
import pytest
import statsmodels.formula.api as smf
from statsmodels.stats.anova import anova_lm

from optim import InvalidInputError
from optim.doe.designs import DesignSpace, Factor, central_composite
from optim.doe.rsm import ResponseSurface, model_terms, sequential_model_ss

# Montgomery, Design and Analysis of Experiments (8th ed., Wiley 2013),
# Example 11.2: chemical process yield, CCD in two coded factors with five
# centre points. The book's fitted model is
# y = 79.94 + 0.995 x1 + 0.515 x2 + 0.25 x1 x2 - 1.376 x1^2 - 1.001 x2^2,
# stationary point x1 = 0.389, x2 = 0.306, predicted 80.21.
A2 = np.sqrt(2.0)
MONTGOMERY_X = np.array(
    [
        [-1, -1],
        [-1, 1],
        [1, -1],
        [1, 1],
        [0, 0],
        [0, 0],
        [0, 0],
        [0, 0],
        [0, 0],
        [A2, 0],
        [-A2, 0],
        [0, A2],
        [0, -A2],
    ]
)
MONTGOMERY_Y = np.array(
    [76.5, 77.0, 78.0, 79.5, 79.9, 80.3, 80.0, 79.7, 79.8, 78.4, 75.6, 78.5, 77.0]
)


def _noisy_ccd3():
    X, _ = central_composite(3, center=5)
    rng = np.random.default_rng(11)
    y = (
        10
        + 2 * X[:, 0]
        - X[:, 1]
        + 0.5 * X[:, 2]
        + 0.8 * X[:, 0] * X[:, 1]
        - 1.5 * X[:, 0] ** 2
        + 0.3 * X[:, 2] ** 2
        + rng.normal(0, 0.4, len(X))
    )
    return X, y


def _statsmodels(X, y):
    k = X.shape[1]
    names = "ABC"[:k]
    df = pd.DataFrame({n: X[:, i] for i, n in enumerate(names)} | {"y": y})
    terms = list(names) + [f"{a}:{b}" for i, a in enumerate(names) for b in names[i + 1 :]]
    terms += [f"I({n}**2)" for n in names]
    fit = smf.ols("y ~ " + " + ".join(terms), df).fit()
    return fit, anova_lm(fit, typ=3)


@pytest.mark.parametrize("data", ["montgomery", "ccd3"])
def test_matches_statsmodels(data):
    X, y = (MONTGOMERY_X, MONTGOMERY_Y) if data == "montgomery" else _noisy_ccd3()
    rs = ResponseSurface("quadratic").fit(X, y)
    fit, table = _statsmodels(X, y)
    # statsmodels orders terms as: intercept, linear, interactions, squares
    np.testing.assert_allclose(rs.coef_, fit.params.values, rtol=1e-8)
    an = rs.anova()
    ours = [
        r
        for r in an.rows
        if r.source not in ("Model", "Residual", "Lack of Fit", "Pure Error", "Cor Total")
    ]
    np.testing.assert_allclose([r.ss for r in ours], table["sum_sq"].values[1:-1], rtol=1e-8)
    np.testing.assert_allclose([r.f for r in ours], table["F"].values[1:-1], rtol=1e-8)
    np.testing.assert_allclose([r.p for r in ours], table["PR(>F)"].values[1:-1], rtol=1e-8)
    assert an.row("Residual").ss == pytest.approx(fit.ssr, rel=1e-8)
    assert an.row("Model").f == pytest.approx(fit.fvalue, rel=1e-8)
    assert an.row("Model").p == pytest.approx(fit.f_pvalue, rel=1e-8)
    fs = rs.fit_statistics()
    assert fs.r2 == pytest.approx(fit.rsquared, rel=1e-10)
    assert fs.adj_r2 == pytest.approx(fit.rsquared_adj, rel=1e-10)
    infl = fit.get_influence()
    d = rs.diagnostics()
    np.testing.assert_allclose(d.leverage, infl.hat_matrix_diag, rtol=1e-8)
    np.testing.assert_allclose(d.internally_studentized, infl.resid_studentized_internal, rtol=1e-8)
    np.testing.assert_allclose(d.externally_studentized, infl.resid_studentized_external, rtol=1e-8)
    np.testing.assert_allclose(d.cooks_distance, infl.cooks_distance[0], rtol=1e-8)
    np.testing.assert_allclose(d.dffits, infl.dffits[0], rtol=1e-8)
    press = np.sum((fit.resid / (1 - infl.hat_matrix_diag)) ** 2)
    assert fs.press == pytest.approx(press, rel=1e-10)
    ci = fit.conf_int(0.05).values
    rows = rs.coefficient_table()
    np.testing.assert_allclose([r.ci_low for r in rows], ci[:, 0], rtol=1e-8)
    np.testing.assert_allclose([r.std_error for r in rows], fit.bse.values, rtol=1e-8)


def test_montgomery_example_values():
    rs = ResponseSurface("quadratic").fit(MONTGOMERY_X, MONTGOMERY_Y)
    # Design-Expert's notation, as its ANOVA and coefficient tables print the terms
    assert rs.term_names_ == ["Intercept", "A", "B", "AB", "A²", "B²"]
    from optim.doe.rsm import model_terms, term_name

    cubic = [term_name(e, "ABC") for e in model_terms(3, "cubic")]
    assert {"ABC", "A²B", "AB²", "A³"} <= set(cubic) and "A*B" not in cubic
    np.testing.assert_allclose(rs.coef_, [79.94, 0.995, 0.515, 0.25, -1.376, -1.001], atol=6e-4)
    an = rs.anova()
    # Montgomery Table 11.7: lack of fit SS 0.2833 on 3 df, pure error 0.2120 on 4 df.
    assert an.row("Lack of Fit").ss == pytest.approx(0.2833, abs=1e-4)
    assert an.row("Lack of Fit").df == 3
    assert an.row("Pure Error").ss == pytest.approx(0.2120, abs=1e-4)
    assert an.row("Pure Error").df == 4
    assert an.row("Lack of Fit").f == pytest.approx((0.28329 / 3) / (0.212 / 4), rel=1e-3)
    can = rs.canonical()
    assert can.nature == "maximum"
    np.testing.assert_allclose(can.stationary_point, [0.389, 0.306], atol=1e-3)
    assert can.stationary_response == pytest.approx(80.21, abs=5e-3)
    seq = sequential_model_ss(MONTGOMERY_X, MONTGOMERY_Y)
    assert [r.source for r in seq] == [
        "Linear vs Mean",
        "2FI vs Linear",
        "Quadratic vs 2FI",
        "Cubic vs Quadratic",
    ]
    assert [r.suggested for r in seq] == [False, False, True, False]
    assert seq[-1].aliased and not seq[2].aliased


def test_sequential_ss_matches_nested_fits():
    X, y = _noisy_ccd3()
    seq = sequential_model_ss(X, y)
    sse = {}
    for order in ("linear", "2fi", "quadratic"):
        rs = ResponseSurface(order).fit(X, y)
        sse[order] = rs.sse_
    sst = np.sum((y - y.mean()) ** 2)
    assert seq[0].ss == pytest.approx(sst - sse["linear"], rel=1e-10)
    assert seq[1].ss == pytest.approx(sse["linear"] - sse["2fi"], rel=1e-10)
    assert seq[2].ss == pytest.approx(sse["2fi"] - sse["quadratic"], rel=1e-10)
    assert seq[2].f == pytest.approx(
        (seq[2].ss / 3) / (sse["quadratic"] / (len(y) - 10)), rel=1e-10
    )


def test_exact_recovery_of_a_known_quadratic():
    space = DesignSpace(
        (
            Factor(name="l", low=0.004, high=0.0117),
            Factor(name="d", low=0.0025, high=0.0074),
            Factor(name="t", low=0.002, high=0.003),
        )
    )
    X, _ = central_composite(3, center=4)
    beta = np.array([0.3, 0.0145, -0.002, -0.0071, 0.004, -0.001, 0.0025, 0.01, 0.02, -0.005])
    rs = ResponseSurface("quadratic", space=space)
    A = np.column_stack(
        [np.ones(len(X)), X, X[:, 0] * X[:, 1], X[:, 0] * X[:, 2], X[:, 1] * X[:, 2], X**2]
    )
    y = A @ beta
    rs.fit(X, y)
    np.testing.assert_allclose(rs.coef_, beta, atol=1e-10)
    assert rs.fit_statistics().r2 == pytest.approx(1.0, abs=1e-12)
    an = rs.anova()
    assert an.row("Model").f is None and "residual is zero" in an.notes[0]
    assert rs.diagnostics() is None
    # actual-unit coefficients predict the same surface in actual units
    Z = space.decode(np.random.default_rng(0).uniform(-1.5, 1.5, (20, 3)))
    from optim.doe.rsm import model_matrix

    np.testing.assert_allclose(
        model_matrix(Z, rs.terms_) @ rs.actual_coef_, rs.predict(space.code(Z)), rtol=1e-9
    )
    np.testing.assert_allclose(rs.predict_actual(Z), rs.predict(space.code(Z)))


def test_deterministic_replicates_make_lack_of_fit_not_estimable():
    X, _ = central_composite(2, center=5)
    y = np.exp(X[:, 0]) + np.sin(X[:, 1])  # not quadratic, no noise
    an = ResponseSurface("quadratic").fit(X, y).anova()
    lof = an.row("Lack of Fit")
    assert lof.f is None and lof.p is None
    assert an.row("Pure Error").ss == 0.0
    assert any("pure error is zero" in n for n in an.notes)
    fs = ResponseSurface("quadratic").fit(X, y).fit_statistics()
    assert fs.press is not None and np.isfinite(fs.pred_r2)


def test_no_replicates_note():
    X, _ = central_composite(2, center=1)
    y = X[:, 0] ** 3 + X[:, 1]
    an = ResponseSurface("quadratic").fit(X, y).anova()
    assert any("no replicated runs" in n for n in an.notes)


def test_model_terms_counts():
    assert len(model_terms(4, "linear")) == 5
    assert len(model_terms(4, "2fi")) == 11
    assert len(model_terms(4, "quadratic")) == 15
    assert len(model_terms(3, "cubic")) == 20


def test_vif_of_an_orthogonal_design_is_one():
    X = np.array([[-1, -1], [-1, 1], [1, -1], [1, 1]], float)
    rs = ResponseSurface("linear").fit(X, np.array([1.0, 2.0, 4.0, 3.5]))
    np.testing.assert_allclose([r.vif for r in rs.coefficient_table()[1:]], 1.0)


@pytest.mark.parametrize(
    "X,y,field,msg",
    [
        (np.zeros((3, 2)), np.zeros(3), "X", "at least 6 runs"),
        (np.ones((8, 2)), np.arange(8.0), "X", "aliased or singular"),
        (MONTGOMERY_X, MONTGOMERY_Y[:-1], "y", "13 responses"),
        (MONTGOMERY_X, np.r_[MONTGOMERY_Y[:-1], np.nan], "y", "NaN/inf at runs \\[12\\]"),
    ],
)
def test_bad_fits(X, y, field, msg):
    with pytest.raises(InvalidInputError, match=msg) as info:
        ResponseSurface("quadratic").fit(X, y)
    assert info.value.field == field


def test_predict_before_fit_raises():
    with pytest.raises(InvalidInputError, match="fit"):
        ResponseSurface().predict(np.zeros((1, 2)))


@pytest.mark.parametrize("noise", [0.0, 1.0, 4.0])
def test_constant_response_has_no_f_test_at_rounding_level_noise(noise):
    """A response constant up to a few ulps: no variation to test, on every CPU.

    Model SS came out -6e-32 (F = -1.0) on one machine: zero must be judged
    relative to the response's scale, not exactly.
    """
    X = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1], [0, 0]], dtype=float)
    eps = np.finfo(float).eps
    y = 3.7 * (1.0 + noise * eps * np.array([1.0, -1.0, 0.5, 0.0, -0.5]))
    rs = ResponseSurface("linear").fit(X, y)
    table = rs.anova()
    model = next(r for r in table.rows if r.source == "Model")
    assert model.ss >= 0.0
    assert model.f is None and model.p is None
    assert any("not estimable" in n for n in table.notes)
    fs = rs.fit_statistics()
    assert fs.adequate_precision is None and fs.pred_r2 is None


def test_small_real_variation_on_a_large_mean_is_still_tested():
    """The rounding floor does not swallow real variation: 1e-6 on a mean of 1e3."""
    X = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1], [0, 0], [0, 0]], dtype=float)
    y = 1e3 + 1e-6 * np.array([1.0, 3.0, 2.0, 5.0, 2.5, 2.9])
    model = next(r for r in ResponseSurface("linear").fit(X, y).anova().rows if r.source == "Model")
    assert model.f is not None and model.f > 0
