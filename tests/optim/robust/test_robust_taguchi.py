"""Crossed inner x outer array on the model, against independent evaluations."""

import numpy as np
import pytest

from optim import get_preset
from optim.problem.constraints import STUDY_REGION
from optim.problem.objectives import Objective, objective_values
from optim.robust.crossed import crossed_array
from optim.robust.population import occupant_preset
from optim.robust.problem import robust_problem

PRE = get_preset("study-calibrated")


def test_crossed_array_responses_sn_and_prediction():
    rp = robust_problem(PRE)
    r = crossed_array(rp)
    assert r.array == "L8" and r.y.shape == (8, 9) and r.unbuildable == 0
    assert r.levels == {n: STUDY_REGION[n] for n in rp.free}
    masses = (49.6, rp.population.reference(PRE), 128.6)
    # every response, independently: the occupant's preset, the scenario's objective
    for i, row in enumerate(r.inner):
        d = rp.fixed.replace(**dict(zip(r.factors, map(float, row), strict=True)))
        for j, m in enumerate(masses):
            p = d.parameters(occupant_preset(PRE, m))
            for k, sc in enumerate(rp.scenarios.scenarios):
                ref = objective_values([p], sc.objective(Objective(kind="a8")))[0]
                # one merged road grid for the mix (see test_robust): 1e-4 of each
                # scenario's own 400-point integral
                assert r.y[i, j * 3 + k] == pytest.approx(ref, rel=1e-4)
    # smaller-the-better S/N and the level of highest mean S/N per factor
    np.testing.assert_allclose(r.sn, -10 * np.log10(np.mean(r.y**2, axis=1)), rtol=1e-12)
    L = np.array(
        [[int(v == r.levels[n][1]) for v, n in zip(row, r.factors, strict=True)] for row in r.inner]
    )
    for j, n in enumerate(r.factors):
        best = int(np.argmax([r.sn[L[:, j] == lv].mean() for lv in (0, 1)]))
        assert r.predicted[n] == r.levels[n][best]
    # Taguchi ignores the constraints: its pick is reported with what it violates
    assert r.confirmation.worst == pytest.approx(np.max(r.confirmation.objective))
