"""Designs: orthogonal arrays, CCD alphas, coding, factorials, BBD, LHS."""

import math

import numpy as np
import pytest

from optim import InvalidInputError
from optim.doe import (
    ORTHOGONAL_ARRAYS,
    DesignSpace,
    Factor,
    assign_levels,
    box_behnken,
    ccd_alpha,
    central_composite,
    full_factorial,
    is_orthogonal,
    latin_hypercube,
    orthogonal_array,
)


@pytest.mark.parametrize("name", list(ORTHOGONAL_ARRAYS))
def test_every_orthogonal_array_is_orthogonal(name):
    A = orthogonal_array(name)
    runs, levels = ORTHOGONAL_ARRAYS[name]
    assert A.shape == (runs, len(levels))
    for j, s in enumerate(levels):
        assert sorted(np.unique(A[:, j])) == list(range(s))
        assert np.all(np.bincount(A[:, j]) == runs // s)
    assert is_orthogonal(A)


def test_is_orthogonal_detects_a_broken_array():
    A = orthogonal_array("L8")
    A[0, 1] = 1 - A[0, 1]
    assert not is_orthogonal(A)


def test_taguchi_standard_tables():
    # Taguchi's printed L8 and L9 (Phadke 1989, appendix C), levels 1-based.
    L8 = [[1, 1, 1, 1, 1, 1, 1], [1, 1, 1, 2, 2, 2, 2], [1, 2, 2, 1, 1, 2, 2],
          [1, 2, 2, 2, 2, 1, 1], [2, 1, 2, 1, 2, 1, 2], [2, 1, 2, 2, 1, 2, 1],
          [2, 2, 1, 1, 2, 2, 1], [2, 2, 1, 2, 1, 1, 2]]
    L9 = [[1, 1, 1, 1], [1, 2, 2, 2], [1, 3, 3, 3], [2, 1, 2, 3], [2, 2, 3, 1],
          [2, 3, 1, 2], [3, 1, 3, 2], [3, 2, 1, 3], [3, 3, 2, 1]]
    np.testing.assert_array_equal(orthogonal_array("L8") + 1, L8)
    np.testing.assert_array_equal(orthogonal_array("L9") + 1, L9)
    # L8 column 3 is the A x B interaction of columns 1 and 2
    A = orthogonal_array("L8")
    np.testing.assert_array_equal(A[:, 2], A[:, 0] ^ A[:, 1])


@pytest.mark.parametrize("k", [2, 3, 4, 5, 6])
def test_ccd_alpha_closed_forms(k):
    assert ccd_alpha(k, "rotatable") == pytest.approx((2**k) ** 0.25, rel=1e-15)
    assert ccd_alpha(k, "spherical") == pytest.approx(math.sqrt(k), rel=1e-15)
    assert ccd_alpha(k, "face") == 1.0
    for n0 in (1, 4):
        # Independent closed form (Pesquisa Agropecuaria Brasileira 13, 1978,
        # "Determination of formulas on the orthogonal central composite design"):
        # alpha^2 = -2^(k-1) + sqrt(2^(2k-2) + 2^(k-2) (2k + 1 + P)), n0 = P + 1.
        P = n0 - 1
        alt = math.sqrt(-(2 ** (k - 1)) + math.sqrt(2 ** (2 * k - 2)
                                                    + 2 ** (k - 2) * (2 * k + 1 + P)))
        assert ccd_alpha(k, "orthogonal", center=n0) == pytest.approx(alt, rel=1e-12)


def test_orthogonal_alpha_published_values():
    # Khuri & Cornell (1987), Response Surfaces, as stated in the Statistica
    # CCD documentation: a CCD is both orthogonal and rotatable when
    # n0 = 4 sqrt(nc) + 4 - 2k, so the orthogonal alpha then equals nc^(1/4):
    # k = 2, n0 = 8 -> sqrt(2); k = 4, n0 = 12 -> 2.
    assert ccd_alpha(2, "orthogonal", center=8) == pytest.approx(math.sqrt(2), rel=1e-12)
    assert ccd_alpha(4, "orthogonal", center=12) == pytest.approx(2.0, rel=1e-12)
    # k = 2 with one centre point: Q = (3 - 2)^2 = 1, alpha = (4 / 4)^(1/4) = 1.
    assert ccd_alpha(2, "orthogonal", center=1) == pytest.approx(1.0, abs=1e-12)


def test_orthogonal_alpha_makes_quadratic_columns_orthogonal():
    for k, n0 in [(2, 3), (3, 2), (4, 5)]:
        X, _ = central_composite(k, alpha="orthogonal", center=n0)
        Q = X**2 - (X**2).mean(axis=0)
        G = Q.T @ Q
        np.testing.assert_allclose(G - np.diag(np.diag(G)), 0, atol=1e-10)


def test_ccd_structure_and_bounds_options():
    X, a = central_composite(3, center=4)
    assert X.shape == (8 + 6 + 4, 3) and a == pytest.approx(8**0.25)
    assert np.abs(X).max() == pytest.approx(a)
    Xa, a2 = central_composite(3, center=4, bounds_at="axial")
    assert a2 == 1.0 and np.abs(Xa).max() == pytest.approx(1.0)
    np.testing.assert_allclose(Xa, central_composite(3, center=4, kind="inscribed")[0])
    Xf, af = central_composite(3, kind="face-centred", center=2)
    assert af == 1.0 and set(np.unique(Xf)) == {-1.0, 0.0, 1.0}


def test_coding_round_trip_and_study_coding():
    space = DesignSpace((Factor(name="l", low=0.004, high=0.0117),
                         Factor(name="t", low=0.002, high=0.003)))
    Z = np.array([[0.004, 0.003], [0.00785, 0.0025]])
    np.testing.assert_allclose(space.code(Z), [[-1, 1], [0, 0]], atol=1e-12)
    np.testing.assert_allclose(space.decode(space.code(Z)), Z)
    wide = space.scaled(2.0)
    np.testing.assert_allclose(wide.code(Z), [[-0.5, 0.5], [0, 0]], atol=1e-12)


def test_factorials_bbd_and_lhs():
    assert full_factorial(3).shape == (8, 3)
    assert full_factorial(2, levels=3).shape == (9, 2)
    B = box_behnken(3, center=3)
    assert B.shape == (15, 3) and np.all(np.sum(B != 0, axis=1)[:12] == 2)
    H = latin_hypercube(3, 10, seed=7)
    np.testing.assert_array_equal(H, latin_hypercube(3, 10, seed=7))
    bins = np.floor((H + 1) / 2 * 10).astype(int)
    for j in range(3):
        assert sorted(bins[:, j]) == list(range(10))


def test_assign_levels():
    L, V = assign_levels("L18", {"a": [1.0, 2.0], "b": [10.0, 20.0, 30.0]}, columns=[0, 3])
    assert L.shape == (18, 2) and set(V[:, 1]) == {10.0, 20.0, 30.0}
    with pytest.raises(InvalidInputError, match="levels.b"):
        assign_levels("L8", {"a": [1.0, 2.0], "b": [1.0, 2.0, 3.0]})
    with pytest.raises(InvalidInputError, match="columns"):
        assign_levels("L4", {"a": [1, 2], "b": [1, 2]}, columns=[0, 0])


@pytest.mark.parametrize("call,field", [
    (lambda: orthogonal_array("L7"), "array"),
    (lambda: ccd_alpha(1), "k"),
    (lambda: ccd_alpha(3, "magic"), "alpha"),
    (lambda: central_composite(3, center=-1), "center"),
    (lambda: Factor(name="x", low=1.0, high=1.0), "x.high"),
    (lambda: DesignSpace((Factor(name="x", low=0, high=1), Factor(name="x", low=0, high=2))),
     "factors"),
])
def test_bad_design_requests(call, field):
    with pytest.raises(InvalidInputError) as info:
        call()
    assert info.value.field == field
