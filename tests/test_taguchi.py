import numpy as np
import pytest

from optim import InvalidInputError
from optim.doe import orthogonal_array
from optim.taguchi import analyse, sn_ratio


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
    y = (3 + L[:, [0]] * 1.5 + rng.normal(0, 0.1, (4, 3)))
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


@pytest.mark.parametrize("kw,field", [
    (dict(y=np.arange(7.0) + 1), "y"),
    (dict(names=list("ABCDEF")), "names"),
    (dict(pool=["Z"]), "pool"),
])
def test_bad_taguchi_inputs(kw, field):
    args = dict(levels=orthogonal_array("L8"), y=np.arange(8.0) + 1, names=list("ABCDEFG"))
    args |= kw
    with pytest.raises(InvalidInputError) as info:
        analyse(**args)
    assert info.value.field == field
