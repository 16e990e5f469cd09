"""Occupant population and scenario mixes: survey values, quadrature, scaling, validation."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from optim import InvalidInputError, get_preset
from optim.robust.population import (
    DEFAULT_DISTRIBUTION,
    HUMAN_PARAMETERS,
    NHANES_BODY_MASS,
    SEGMENT_FRACTIONS,
    BodyMassDistribution,
    Population,
    default_population,
    occupant_preset,
)
from optim.robust.scenarios import DEFAULT_MIX, Scenario, ScenarioMix, scenario_grid

PRE = get_preset("study-calibrated")


def test_survey_percentiles_and_default_range():
    # NHANES 2017-March 2020 P_BMX adults, unweighted sample percentiles (module docstring)
    f, m = NHANES_BODY_MASS["female"], NHANES_BODY_MASS["male"]
    assert (f["n"], f["p5"], f["p50"], f["p95"]) == (4221, 49.6, 73.6, 119.3)
    assert (m["n"], m["p5"], m["p50"], m["p95"]) == (4081, 59.9, 85.0, 128.6)
    assert (DEFAULT_DISTRIBUTION.low, DEFAULT_DISTRIBUTION.high) == (49.6, 128.6)
    # the log-normal laws reproduce the survey's percentiles within 4 %
    for sex in ("female", "male"):
        s = NHANES_BODY_MASS[sex]
        for z, p in ((-1.6448536, "p5"), (0.0, "p50"), (1.6448536, "p95")):
            fit = math.exp(s["log_mean"] + z * s["log_sd"])
            assert fit == pytest.approx(s[p], rel=0.04)


@pytest.mark.parametrize("points", [1, 3, 8])
def test_gauss_quadrature_is_exact_for_polynomials(points):
    d = DEFAULT_DISTRIBUTION
    x, w = d.quadrature(points)
    assert w.sum() == pytest.approx(1.0, abs=1e-13)
    assert np.all((x > d.low) & (x < d.high)) and np.all(w > 0)
    mid = 0.5 * (d.low + d.high)
    for k in range(2 * points):
        ref = quad(
            lambda m, k=k: ((m - mid) / 40) ** k * d.pdf(m),
            d.low,
            d.high,
            limit=200,
            epsabs=0,
            epsrel=1e-13,
        )[0]
        assert np.sum(w * ((x - mid) / 40) ** k) == pytest.approx(ref, rel=1e-9, abs=1e-12)


def test_pdf_integrates_to_one_and_mixture_weights():
    d = BodyMassDistribution(male_fraction=1.0)
    assert quad(d.pdf, d.low, d.high, limit=200)[0] == pytest.approx(1.0, rel=1e-9)
    # all men: the median of the truncated law is near the men's 85 kg
    assert d.percentile(0.5) == pytest.approx(85.0, rel=0.03)


def test_seat_fraction_lies_between_the_segment_mass_bounds():
    # Dempster's segment masses (Winter 2009, Table 4.1) sum to one body
    sf = SEGMENT_FRACTIONS
    total = (
        sf["head_neck"]
        + sf["trunk"]
        + 2 * sum(sf[k] for k in ("upper_arm", "forearm", "hand", "thigh", "leg", "foot"))
    )
    assert total == pytest.approx(1.0, abs=1e-12)
    upper = sf["head_neck"] + sf["trunk"] + 2 * (sf["upper_arm"] + sf["forearm"] + sf["hand"])
    assert upper == pytest.approx(0.678) and upper + sf["thigh"] == pytest.approx(0.778)
    assert (
        upper
        <= Population(body_masses=(70.0,), weights=(1.0,)).seat_fraction
        <= upper + sf["thigh"]
    )


def test_default_population_has_extremes_with_zero_weight():
    pop = default_population(8)
    assert len(pop) == 10
    assert pop.body_masses[0] == 49.6 and pop.body_masses[-1] == 128.6
    assert pop.weights[0] == 0 and pop.weights[-1] == 0
    assert sum(pop.weights) == pytest.approx(1.0, abs=1e-12)


def test_scaling_keeps_frequencies_and_damping_ratios():
    pop = default_population(3)
    ref = pop.reference(PRE)
    assert ref == pytest.approx(PRE.parameters.occupant_mass / 0.75)
    base = PRE.parameters
    for m, p in zip(pop.body_masses, pop.presets(PRE), strict=True):
        s = m / ref
        q = p.parameters
        for i in "2345":
            mi = getattr(base, f"m{i}")
            assert getattr(q, f"m{i}") == pytest.approx(s * mi, rel=1e-14)
        # each link's natural frequency and damping ratio are the nominal one's
        for k, c, mass in (("k3", "c3", "m3"), ("k4", "c4", "m4"), ("k5", "c5", "m5")):
            assert math.sqrt(getattr(q, k) / getattr(q, mass)) == pytest.approx(
                math.sqrt(getattr(base, k) / getattr(base, mass)), rel=1e-13
            )
            assert getattr(q, c) / math.sqrt(getattr(q, k) * getattr(q, mass)) == pytest.approx(
                getattr(base, c) / math.sqrt(getattr(base, k) * getattr(base, mass)), rel=1e-13
            )
        assert p.supported_mass == pytest.approx(PRE.supported_mass + 0.75 * (m - ref))
        # the non-human parameters are the preset's
        for n in ("m1", "m6", "m7", "k6", "k7", "c6", "k1", "k2c"):
            assert getattr(q, n) == getattr(base, n)


def test_reference_occupant_is_the_preset():
    p = occupant_preset(PRE, PRE.parameters.occupant_mass / 0.75)
    for n in HUMAN_PARAMETERS:
        assert getattr(p.parameters, n) == pytest.approx(getattr(PRE.parameters, n), rel=1e-14)
    assert p.supported_mass == pytest.approx(PRE.supported_mass, rel=1e-14)


@pytest.mark.parametrize(
    "kw,field",
    [
        ({"body_masses": (40.0, 80.0), "weights": (0.5, 0.5)}, "population.body_masses.0"),
        ({"body_masses": (60.0, 140.0), "weights": (0.5, 0.5)}, "population.body_masses.1"),
        ({"body_masses": (60.0, 80.0), "weights": (-0.5, 1.5)}, "population.weights.0"),
        ({"body_masses": (60.0, 80.0), "weights": (0.7, 0.5)}, "population.weights"),
        ({"body_masses": (60.0, 80.0), "weights": (1.0,)}, "population.weights"),
        (
            {"body_masses": (60.0,), "weights": (1.0,), "seat_fraction": 0.0},
            "population.seat_fraction",
        ),
    ],
)
def test_bad_populations_name_the_field(kw, field):
    with pytest.raises(InvalidInputError) as e:
        Population(**kw)
    assert e.value.field == field


def test_scenario_mixes():
    assert sum(DEFAULT_MIX.weights) == pytest.approx(1.0)
    assert [s.road_class for s in DEFAULT_MIX.scenarios] == ["A", "B", "C"]
    with pytest.raises(InvalidInputError) as e:
        ScenarioMix((Scenario(road_class="C", speed=15.0, weight=0.5),))
    assert e.value.field == "scenarios"
    with pytest.raises(InvalidInputError) as e:
        ScenarioMix.of(
            [
                {"road_class": "C", "speed": 15.0, "weight": 1.5},
                {"road_class": "A", "speed": 30.0, "weight": -0.5},
            ]
        )
    assert e.value.field == "scenarios.1.weight"
    with pytest.raises(InvalidInputError) as e:
        ScenarioMix.of([{"road_class": "Z", "speed": 15.0, "weight": 1.0}])
    assert e.value.field == "scenarios.0.road_class"
    g = scenario_grid([("A", 0.5), ("C", 0.5)], [(15.0, 0.4), (30.0, 0.6)], [(8 * 3600, 1.0)])
    assert len(g) == 4 and sum(g.weights) == pytest.approx(1.0)
    with pytest.raises(InvalidInputError):
        scenario_grid([("A", 0.5)], [(15.0, 1.0)], [(3600.0, 1.0)])
