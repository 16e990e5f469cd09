import numpy as np
import pytest

from optim import InvalidInputError
from optim.doe.designs import orthogonal_array
from optim.doe.taguchi import analyse, sn_ratio


def test_sn_ratio_formulas():
    y = np.array([[1.0, 3.0], [2.0, 2.0 + 1e-9]])
    np.testing.assert_allclose(sn_ratio(y[:1], "smaller"), -10 * np.log10(5.0))
    np.testing.assert_allclose(sn_ratio(y[:1], "larger"), -10 * np.log10((1 + 1 / 9) / 2))
    np.testing.assert_allclose(sn_ratio(y[:1], "nominal"), 10 * np.log10(4.0 / 2.0))
    np.testing.assert_allclose(sn_ratio(y[:1], "nominal-variance"), -10 * np.log10(2.0))
    assert sn_ratio(np.array([0.5]), "smaller")[0] == pytest.approx(20 * np.log10(2))


def test_sn_ratio_errors():
    with pytest.raises(InvalidInputError, match="replicates"):
        sn_ratio(np.array([1.0, 2.0]), "nominal")
    with pytest.raises(InvalidInputError, match="kind"):
        sn_ratio(np.array([1.0]), "best")
    with pytest.raises(InvalidInputError):
        sn_ratio(np.array([np.nan]), "smaller")


def test_l8_analysis_by_hand():
    L = orthogonal_array("L8")
    # y = 5 + 2 (A at level 2) - 1 (D at level 2), exactly additive
    y = 5 + 2 * L[:, 0] - 1 * L[:, 3] + 0.0
    res = analyse(L, y, list("ABCDEFG"), pool=["C", "E", "F", "G", "B"])
    assert res.table("A").effect == pytest.approx(2.0)
    assert res.table("D").effect == pytest.approx(-1.0)
    assert res.table("B").effect == pytest.approx(0.0, abs=1e-12)
    assert res.table("A").rank_mean == 1 and res.table("D").rank_mean == 2
    sst = np.sum((y - y.mean()) ** 2)
    a = next(r for r in res.anova if r.source == "A")
    assert a.ss == pytest.approx(8 * 1.0**2)  # 8 runs x (+-1)^2
    assert a.contribution_percent == pytest.approx(100 * 8 / sst)
    assert "error sum of squares is zero" in " ".join(res.notes)
    # smaller-the-better optimum: A level 1, D level 2
    assert res.optimum_levels["A"] == 0 and res.optimum_levels["D"] == 1
    assert res.predicted_mean == pytest.approx(4.0)


def test_anova_with_replicates_has_error_and_f():
    L = orthogonal_array("L4")
    rng = np.random.default_rng(2)
    y = 3 + L[:, [0]] * 1.5 + rng.normal(0, 0.1, (4, 3))
    res = analyse(L, y, ["A", "B", "C"], pool=None)
    err = next(r for r in res.anova if r.source == "Error (pooled)")
    assert err.df == 12 - 1 - 3
    a = next(r for r in res.anova if r.source == "A")
    assert a.p < 1e-6 and a.f == pytest.approx(a.ms / err.ms)
    total = next(r for r in res.anova if r.source == "Total")
    assert sum(r.ss for r in res.anova[:-1]) == pytest.approx(total.ss)


def test_auto_pooling_on_saturated_array():
    L = orthogonal_array("L8")
    y = np.array([2.4, 1.1, 1.1, 1.5, 0.35, 1.6, 1.7, 1.3])
    res = analyse(L, y, list("ABCDEFG"))
    pooled = [r.source for r in res.anova if r.pooled]
    assert len(pooled) == 3 and res.notes and "pooled" in res.notes[0]
    ss = {r.source: r.ss for r in res.anova[:7]}
    assert max(ss[p] for p in pooled) <= min(v for k, v in ss.items() if k not in pooled)


@pytest.mark.parametrize(
    "kw,field",
    [
        (dict(y=np.arange(7.0) + 1), "y"),
        (dict(names=list("ABCDEF")), "names"),
        (dict(pool=["Z"]), "pool"),
    ],
)
def test_bad_taguchi_inputs(kw, field):
    args = dict(levels=orthogonal_array("L8"), y=np.arange(8.0) + 1, names=list("ABCDEFG"))
    args |= kw
    with pytest.raises(InvalidInputError) as info:
        analyse(**args)
    assert info.value.field == field


def test_percent_contribution_from_pure_sums_of_squares():
    # L4, factors A and B, two replicates; by hand: grand mean 18, SS_A = 200,
    # SS_B = 32, SS_T = 240, SS_e = 8 on 5 df, Ve = 1.6. Pure SS (Ross 1988, Roy 1990):
    # A' = 200 - 1.6 = 198.4 (82.67 %), B' = 30.4 (12.67 %), e' = 8 + 2 x 1.6 = 11.2
    # (4.67 %); raw shares 83.33 %, 13.33 %, 3.33 %.
    L = orthogonal_array("L4")[:, :2]
    y = np.array([[10.0, 12.0], [14.0, 16.0], [20.0, 22.0], [24.0, 26.0]])
    res = analyse(L, y, ["A", "B"], pool=None)
    rows = {r.source: r for r in res.anova}
    assert rows["A"].ss == pytest.approx(200) and rows["B"].ss == pytest.approx(32)
    assert rows["Error (pooled)"].ms == pytest.approx(1.6)
    assert rows["A"].pure_ss == pytest.approx(198.4)
    assert rows["A"].contribution_percent == pytest.approx(100 * 198.4 / 240)
    assert rows["B"].contribution_percent == pytest.approx(100 * 30.4 / 240)
    assert rows["Error (pooled)"].contribution_percent == pytest.approx(100 * 11.2 / 240)
    assert rows["A"].raw_percent == pytest.approx(100 * 200 / 240)
    assert rows["Error (pooled)"].raw_percent == pytest.approx(100 * 8 / 240)
    assert sum(r.contribution_percent for r in res.anova[:-1]) == pytest.approx(100.0)
    assert sum(r.raw_percent for r in res.anova[:-1]) == pytest.approx(100.0)


def test_pooled_factor_share_moves_to_the_error():
    L = orthogonal_array("L8")
    y = np.array([2.4, 1.1, 1.1, 1.5, 0.35, 1.6, 1.7, 1.3])
    res = analyse(L, y, list("ABCDEFG"))
    err = next(r for r in res.anova if r.source == "Error (pooled)")
    for r in res.anova[:7]:
        if r.pooled:
            assert r.contribution_percent == 0.0 and r.raw_percent > 0
        else:
            assert r.contribution_percent == pytest.approx(
                r.raw_percent - 100 * err.ms / (res.anova[-1].ss)
            )
    assert sum(r.contribution_percent for r in res.anova[:-1]) == pytest.approx(100.0)


def test_taguchi_nominal_the_best():
    y = np.array([[9.0, 10.0, 11.0], [4.0, 5.0, 7.0]])
    n = 3
    sm = y.sum(axis=1) ** 2 / n
    ve = y.var(axis=1, ddof=1)
    np.testing.assert_allclose(sn_ratio(y, "nominal-taguchi"), 10 * np.log10((sm - ve) / (n * ve)))
    # the same as 10 log10(ybar^2 / s^2 - 1/n): a little below the type I form
    np.testing.assert_allclose(
        sn_ratio(y, "nominal-taguchi"), 10 * np.log10(y.mean(axis=1) ** 2 / ve - 1 / n)
    )
    assert np.all(sn_ratio(y, "nominal-taguchi") < sn_ratio(y, "nominal"))
    with pytest.raises(InvalidInputError, match="Sm > Ve"):
        sn_ratio(np.array([[-1.0, 1.0]]), "nominal-taguchi")  # Sm = 0 < Ve = 2
    Y = np.array([[9.0, 10, 11], [4, 5, 7], [8, 8.5, 9], [2, 3, 3.5]])
    res = analyse(orthogonal_array("L4"), Y, ["A", "B", "C"], kind="nominal-taguchi")
    np.testing.assert_allclose(res.sn, sn_ratio(Y, "nominal-taguchi"))
