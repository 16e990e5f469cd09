"""Dynamic travel from the road PSD against a time-domain simulation and the dense solve."""

import numpy as np
import pytest

from optim import TAGUCHI_RUN1, get_preset
from optim.comfort.road import road_profile
from optim.physics.model import assemble
from optim.physics.response import frequency_response
from optim.physics.timedomain import simulate
from optim.robust.travel import travel_ratios, travel_rms

PRE = get_preset("study-calibrated")


def test_cushion_compression_against_the_dense_solve_with_the_interface_node():
    p = TAGUCHI_RUN1.parameters(PRE)
    f = np.array([0.7, 2.0, 4.0, 9.0, 25.0])
    mat = assemble(p)  # series: coordinates z1..z7, zc
    fr = frequency_response(p, f)
    z = [fr.road[0, i] for i in range(7)]
    w = 2 * np.pi * f
    P = {n: getattr(p, n) for n in p.numeric_fields()}
    rel, comp = travel_ratios(z, P, w, "series", lambda re, im: re + 1j * im)
    for i, wi in enumerate(w):
        Z = mat.K - wi**2 * mat.M + 1j * wi * mat.C
        H = np.linalg.solve(Z, mat.F + 1j * wi * mat.G)
        assert rel[i] == pytest.approx(H[0] - H[5], rel=1e-10)
        assert comp[i] == pytest.approx(H[0] - H[7], rel=1e-10)


@pytest.mark.parametrize("coupling", ["series", "parallel"])
def test_travel_rms_matches_a_simulation_of_the_same_road(coupling):
    p = TAGUCHI_RUN1.parameters(PRE)
    if coupling == "parallel":
        p = p.replace(coupling="parallel")
    fs, v = 200.0, 15.0
    road = road_profile("C", speed=v, duration=180.0, sample_rate=fs, seed=3)
    q = road.height[:-1]  # one period of the multisine
    resp = simulate(p, np.tile(q, 2), 1 / fs)  # the second period is stationary
    n = q.size
    d = resp.displacement[:, n:]
    sim_susp = np.std(d[0] - d[5])
    psd = travel_rms(p, "C", v, grid_points=4000)
    assert sim_susp == pytest.approx(psd[0], rel=0.03)
    if coupling == "parallel":  # the cushion spans m1-m2: compare it too
        assert np.std(d[0] - d[1]) == pytest.approx(psd[1], rel=0.03)


def test_travel_scales_with_the_road_class():
    # Gd(n0) quadruples per class: the r.m.s. doubles (linear model)
    p = TAGUCHI_RUN1.parameters(PRE)
    a, b = travel_rms(p, "B", 20.0), travel_rms(p, "C", 20.0)
    np.testing.assert_allclose(b, 2 * a, rtol=1e-12)
