"""Designs: orthogonal arrays, CCD alphas, coding, factorials, BBD, LHS."""

import itertools
import math

import numpy as np
import pytest

from optim import InvalidInputError
from optim.doe.designs import (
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
    L8 = [
        [1, 1, 1, 1, 1, 1, 1],
        [1, 1, 1, 2, 2, 2, 2],
        [1, 2, 2, 1, 1, 2, 2],
        [1, 2, 2, 2, 2, 1, 1],
        [2, 1, 2, 1, 2, 1, 2],
        [2, 1, 2, 2, 1, 2, 1],
        [2, 2, 1, 1, 2, 2, 1],
        [2, 2, 1, 2, 1, 1, 2],
    ]
    L9 = [
        [1, 1, 1, 1],
        [1, 2, 2, 2],
        [1, 3, 3, 3],
        [2, 1, 2, 3],
        [2, 2, 3, 1],
        [2, 3, 1, 2],
        [3, 1, 3, 2],
        [3, 2, 1, 3],
        [3, 3, 2, 1],
    ]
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
        alt = math.sqrt(
            -(2 ** (k - 1)) + math.sqrt(2 ** (2 * k - 2) + 2 ** (k - 2) * (2 * k + 1 + P))
        )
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
    space = DesignSpace(
        (Factor(name="l", low=0.004, high=0.0117), Factor(name="t", low=0.002, high=0.003))
    )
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


@pytest.mark.parametrize(
    "call,field",
    [
        (lambda: orthogonal_array("L7"), "array"),
        (lambda: ccd_alpha(1), "k"),
        (lambda: ccd_alpha(3, "magic"), "alpha"),
        (lambda: central_composite(3, center=-1), "center"),
        (lambda: Factor(name="x", low=1.0, high=1.0), "x.high"),
        (
            lambda: DesignSpace((Factor(name="x", low=0, high=1), Factor(name="x", low=0, high=2))),
            "factors",
        ),
    ],
)
def test_bad_design_requests(call, field):
    with pytest.raises(InvalidInputError) as info:
        call()
    assert info.value.field == field


# -- Box-Behnken (1960) ------------------------------------------------------------

# Box & Behnken (1960), Technometrics 2, 455-475 (run counts without centre points;
# also the Wikipedia "Box-Behnken design" table): k -> (runs, blocks, factors per block)
BB_PAPER = {
    3: (12, 3, 2),
    4: (24, 6, 2),
    5: (40, 10, 2),
    6: (48, 6, 3),
    7: (56, 7, 3),
    9: (120, 15, 3),
    10: (160, 10, 4),
    11: (176, 11, 5),
    12: (192, 12, 4),
    16: (384, 24, 4),
}


@pytest.mark.parametrize("k", list(BB_PAPER))
def test_box_behnken_run_counts_and_blocks(k):
    from optim.doe.designs import box_behnken_blocks
    from optim.doe.rsm import model_matrix, model_terms

    runs, b, m = BB_PAPER[k]
    X = box_behnken(k, center=6)
    assert X.shape == (runs + 6, k)
    assert set(np.unique(X)) == {-1.0, 0.0, 1.0}
    blocks = box_behnken_blocks(k)
    assert len(blocks) == b and all(len(bl) == m for bl in blocks)
    # equireplicate: every factor in b m / k blocks
    counts = np.bincount([i for bl in blocks for i in bl], minlength=k)
    assert np.all(counts == b * m // k)
    # every pair of factors varied together somewhere (interactions estimable)
    pairs = {p for bl in blocks for p in itertools.combinations(sorted(bl), 2)}
    assert len(pairs) == k * (k - 1) // 2
    body = X[:runs]
    assert np.all(np.sum(body != 0, axis=1) == m)  # m factors varied per run
    assert np.all(body.sum(axis=0) == 0)  # balanced +-1
    np.testing.assert_allclose(np.triu(body.T @ body, 1), 0)  # orthogonal columns
    A = model_matrix(X, model_terms(k, "quadratic"))
    assert np.linalg.matrix_rank(A) == A.shape[1]  # the full quadratic is estimable


def test_box_behnken_balanced_and_orthogonal_blocks():
    from optim.doe.designs import box_behnken_blocks

    # k = 3, 4, 5, 7: balanced incomplete block designs, every pair exactly once
    for k in (3, 4, 5, 7):
        pairs = [p for bl in box_behnken_blocks(k) for p in itertools.combinations(sorted(bl), 2)]
        assert len(pairs) == len(set(pairs)) == k * (k - 1) // 2, k
    # k = 4: three orthogonal blocks of two pairs, each covering every factor once;
    # k = 5: two blocks of five pairs, each factor twice (Box & Behnken 1960)
    b4 = box_behnken_blocks(4)
    for g in range(3):
        assert sorted(b4[2 * g] + b4[2 * g + 1]) == [0, 1, 2, 3]
    b5 = box_behnken_blocks(5)
    for g in range(2):
        assert np.all(np.bincount([i for bl in b5[5 * g : 5 * g + 5] for i in bl]) == 2)
    # k = 11: each five-factor block as the 2^(5-1) half fraction, E = ABCD
    X = box_behnken(11, center=0)
    blk = X[:16][:, [2, 6, 7, 8, 10]]
    np.testing.assert_array_equal(np.prod(blk, axis=1), 1.0)


def test_box_behnken_is_more_informative_per_run_than_all_pairs():
    from optim.doe.rsm import model_matrix, model_terms

    # k = 6: 48 + 6 runs against the 60 + 6 all-pairs construction; per-run D-efficiency
    # of the full quadratic |A'A|^(1/p) / n: 0.234 against 0.121
    def d_eff(X):
        A = model_matrix(X, model_terms(6, "quadratic"))
        return np.exp(np.linalg.slogdet(A.T @ A)[1] / A.shape[1]) / X.shape[0]

    pairs = []
    for i, j in itertools.combinations(range(6), 2):
        for a, b in itertools.product((-1.0, 1.0), repeat=2):
            r = np.zeros(6)
            r[i], r[j] = a, b
            pairs.append(r)
    allpairs = np.vstack([pairs, np.zeros((6, 6))])
    assert d_eff(box_behnken(6, 6)) == pytest.approx(0.234, abs=5e-4)
    assert d_eff(allpairs) == pytest.approx(0.121, abs=5e-4)


@pytest.mark.parametrize("k", [1, 2, 8, 13, 14, 15, 17])
def test_box_behnken_refuses_untabulated_k(k):
    with pytest.raises(InvalidInputError) as info:
        box_behnken(k)
    assert info.value.field == "k" and "Box & Behnken" in str(info.value)


# -- Taguchi's L12 -----------------------------------------------------------------


def test_l12_is_taguchis_printed_table():
    # Taguchi's L12 column by column, runs 1-12, levels 1-based, as printed (Phadke
    # 1989, appendix C; the same table in the 6sigma.us DOE course, unit 4.12)
    cols = [
        "111111222222",
        "111222111222",
        "112122221211",
        "112212212121",
        "112221122112",
        "121122122121",
        "121212221112",
        "121221212211",
        "122112112212",
        "122121211122",
        "122211121221",
    ]
    printed = np.array([[int(c) for c in col] for col in cols]).T
    np.testing.assert_array_equal(orthogonal_array("L12") + 1, printed)
    # a Plackett-Burman design: strength 2, and no column is the product of two others
    A = 2 * orthogonal_array("L12") - 1
    assert is_orthogonal(orthogonal_array("L12"))
    for i, j, k in itertools.combinations(range(11), 3):
        assert abs(np.sum(A[:, i] * A[:, j] * A[:, k])) == 4  # +-1/3 partial aliasing


# -- CCD: practical alpha, resolution V cube ---------------------------------------


@pytest.mark.parametrize("k", [2, 3, 5, 6, 8])
def test_practical_alpha(k):
    # Design-Expert's "practical" alpha: the fourth root of the number of factors
    assert ccd_alpha(k, "practical") == pytest.approx(k**0.25, rel=1e-15)


@pytest.mark.parametrize("k,runs", [(5, 16), (6, 32), (7, 64), (8, 64)])
def test_resolution_v_cube(k, runs):
    from optim.doe.designs import fractional_factorial
    from optim.doe.rsm import model_matrix, model_terms

    F = fractional_factorial(k)
    assert F.shape == (runs, k) and len({tuple(r) for r in F}) == runs
    # resolution V: main effects and two-factor interactions all mutually orthogonal
    A = model_matrix(F, model_terms(k, "2fi"))
    np.testing.assert_allclose(A.T @ A, runs * np.eye(A.shape[1]))
    X, a = central_composite(k, cube="resolution-V", center=4)
    assert X.shape == (runs + 2 * k + 4, k)
    assert a == pytest.approx(runs**0.25)  # rotatable on the fraction: F^(1/4)
    Q = model_matrix(X, model_terms(k, "quadratic"))
    assert np.linalg.matrix_rank(Q) == Q.shape[1]


def test_resolution_v_needs_five_to_eight_factors():
    with pytest.raises(InvalidInputError) as info:
        central_composite(4, cube="resolution-V")
    assert info.value.field == "cube"
