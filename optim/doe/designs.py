"""Design spaces, coding, and experimental designs.

Coded variables follow the study: ``x = (z - centre) / half_range`` with the
centre and half range of each factor's low/high bounds.

Designs return coded run matrices (one row per run); decode them with
[`DesignSpace.decode`][optim.doe.designs.DesignSpace.decode]. Taguchi orthogonal arrays return level
indices ``0 .. s-1``; [`assign_levels`][optim.doe.designs.assign_levels] maps them to factor values.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.stats import qmc

from optim.errors import InvalidInputError
from optim.validation import check_finite, check_positive

__all__ = [
    "ArrayName",
    "Factor",
    "DesignSpace",
    "ccd_alpha",
    "central_composite",
    "full_factorial",
    "AlphaRule",
    "CubeKind",
    "CCDKind",
    "BoundsAt",
    "BOX_BEHNKEN_BLOCKS",
    "box_behnken_blocks",
    "box_behnken",
    "RESOLUTION_V_GENERATORS",
    "fractional_factorial",
    "latin_hypercube",
    "ORTHOGONAL_ARRAYS",
    "orthogonal_array",
    "assign_levels",
    "is_orthogonal",
]


@dataclass(frozen=True, slots=True, kw_only=True)
class Factor:
    """A continuous factor.

    Parameters
    ----------
    name : str
    low, high : float
        Bounds in actual units, ``low < high``.
    units : str
        Units of the actual values (for display).
    """

    name: str
    low: float
    high: float
    units: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidInputError(
                f"name: expected a non-empty string, got {self.name!r}", field="name"
            )
        lo = check_finite(f"{self.name}.low", self.low)
        hi = check_finite(f"{self.name}.high", self.high)
        if not lo < hi:
            raise InvalidInputError(
                f"{self.name}: expected low < high, got low={lo}, high={hi}",
                field=f"{self.name}.high",
            )

    @property
    def centre(self) -> float:
        """Mid-point of the bounds."""
        return 0.5 * (self.low + self.high)

    @property
    def half_range(self) -> float:
        """Half the bound width."""
        return 0.5 * (self.high - self.low)


@dataclass(frozen=True, slots=True)
class DesignSpace:
    """An ordered set of factors with coding and decoding.

    Parameters
    ----------
    factors : tuple of Factor
        Distinct names.
    """

    factors: tuple[Factor, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "factors", tuple(self.factors))
        names = [f.name for f in self.factors]
        if not names:
            raise InvalidInputError("factors: expected at least one factor", field="factors")
        if len(set(names)) != len(names):
            raise InvalidInputError(
                f"factors: expected distinct names, got {names}", field="factors"
            )

    @classmethod
    def from_bounds(cls, bounds: Mapping[str, tuple[float, float]]) -> DesignSpace:
        """Build from ``{name: (low, high)}``."""
        return cls(tuple(Factor(name=n, low=lo, high=hi) for n, (lo, hi) in bounds.items()))

    @property
    def names(self) -> tuple[str, ...]:
        """Factor names in order."""
        return tuple(f.name for f in self.factors)

    @property
    def k(self) -> int:
        """Number of factors."""
        return len(self.factors)

    def _check(self, X: np.ndarray) -> np.ndarray:
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.shape[1] != self.k or not np.all(np.isfinite(X)):
            raise InvalidInputError(
                f"X: expected finite rows of {self.k} values, got shape {X.shape}", field="X"
            )
        return X

    def code(self, Z: np.ndarray) -> np.ndarray:
        """Actual values -> coded ``(z - centre) / half_range``."""
        Z = self._check(Z)
        c = np.array([f.centre for f in self.factors])
        h = np.array([f.half_range for f in self.factors])
        return (Z - c) / h

    def decode(self, X: np.ndarray) -> np.ndarray:
        """Coded values -> actual ``centre + x * half_range``."""
        X = self._check(X)
        c = np.array([f.centre for f in self.factors])
        h = np.array([f.half_range for f in self.factors])
        return c + X * h

    def scaled(self, factor: float) -> DesignSpace:
        """The space whose +-1 levels are this one's +-``factor`` levels."""
        factor = check_positive("factor", factor)
        return DesignSpace(
            tuple(
                Factor(
                    name=f.name,
                    low=f.centre - factor * f.half_range,
                    high=f.centre + factor * f.half_range,
                    units=f.units,
                )
                for f in self.factors
            )
        )


AlphaRule = Literal["rotatable", "orthogonal", "spherical", "practical", "face"]
CubeKind = Literal["full", "resolution-V"]
CCDKind = Literal["circumscribed", "inscribed", "face-centred"]
BoundsAt = Literal["factorial", "axial"]

#: Generators of the smallest two-level resolution V fractions, 2^(k-p):
#: k -> the generated columns as products of the basic ones (0-based), from
#: Montgomery, *Design and Analysis of Experiments*, Table 8.14 (also NIST/SEMATECH
#: e-Handbook 5.3.3.4.7): 2^(5-1) E = ABCD, 2^(6-1) F = ABCDE, 2^(7-1) G = ABCDEF,
#: 2^(8-2) G = ABCD, H = ABEF.
RESOLUTION_V_GENERATORS: dict[int, tuple[tuple[int, ...], ...]] = {
    5: ((0, 1, 2, 3),),
    6: ((0, 1, 2, 3, 4),),
    7: ((0, 1, 2, 3, 4, 5),),
    8: ((0, 1, 2, 3), (0, 1, 4, 5)),
}


def fractional_factorial(k: int, resolution: Literal["V"] = "V") -> np.ndarray:
    """Two-level resolution V fraction in coded units (-1, +1), standard order.

    The basic factors form a full factorial (first slowest); each generated factor is the product of
    the basic columns in [`RESOLUTION_V_GENERATORS`][optim.doe.designs.RESOLUTION_V_GENERATORS], so
    no main effect or two-factor interaction is aliased with another.

    Parameters
    ----------
    k : int
        5 to 8 factors.
    resolution : {"V"}

    Examples
    --------
    >>> fractional_factorial(5).shape
    (16, 5)
    """
    if resolution != "V":
        raise InvalidInputError(f"resolution: expected 'V', got {resolution!r}", field="resolution")
    if k not in RESOLUTION_V_GENERATORS:
        raise InvalidInputError(
            f"k: expected a resolution V fraction for 5 to 8 factors, got {k!r}", field="k"
        )
    gens = RESOLUTION_V_GENERATORS[k]
    base = full_factorial(k - len(gens), 2)
    extra = [np.prod(base[:, list(g)], axis=1) for g in gens]
    return np.column_stack([base, *extra])


def _cube_runs(k: int, cube: str) -> int:
    if cube == "full":
        return 2**k
    if cube == "resolution-V":
        if k not in RESOLUTION_V_GENERATORS:
            raise InvalidInputError(
                f"cube: expected 'full' for {k} factors (resolution V fractions are "
                f"tabulated for 5 to 8), got 'resolution-V'",
                field="cube",
            )
        return 2 ** (k - len(RESOLUTION_V_GENERATORS[k]))
    raise InvalidInputError(f"cube: expected 'full' or 'resolution-V', got {cube!r}", field="cube")


def ccd_alpha(
    k: int, rule: AlphaRule | float = "rotatable", center: int = 1, cube: CubeKind = "full"
) -> float:
    """Axial distance of a central composite design.

    Parameters
    ----------
    k : int
        Number of factors (>= 2).
    rule : {"rotatable", "orthogonal", "spherical", "practical", "face"} or float
        ``rotatable``: ``F^(1/4)``; ``spherical``: ``sqrt(k)``; ``practical``
        (Design-Expert's default for many factors): ``k^(1/4)``; ``face``: 1;
        ``orthogonal`` (orthogonal quadratic terms, Khuri & Cornell 1987):
        ``[(sqrt(F + 2k + n0) - sqrt(F))^2 F / 4]^(1/4)`` with ``F`` cube
        points and ``n0`` centre points; or a positive number.
    center : int
        Centre points (used by ``orthogonal`` only).
    cube : {"full", "resolution-V"}
        ``F = 2^k`` for the full cube, ``2^(k-p)`` for the resolution V
        fraction (k = 5 to 8).

    Examples
    --------
    >>> round(ccd_alpha(6, "practical"), 4), ccd_alpha(5, cube="resolution-V")
    (1.5651, 2.0)
    """
    if not isinstance(k, (int, np.integer)) or k < 2:
        raise InvalidInputError(f"k: expected an integer >= 2, got {k!r}", field="k")
    F = float(_cube_runs(k, cube))
    if isinstance(rule, (int, float)) and not isinstance(rule, bool):
        return check_positive("alpha", rule)
    if rule == "rotatable":
        return F**0.25
    if rule == "spherical":
        return math.sqrt(k)
    if rule == "practical":
        return k**0.25
    if rule == "face":
        return 1.0
    if rule == "orthogonal":
        q = (math.sqrt(F + 2 * k + center) - math.sqrt(F)) ** 2
        return (q * F / 4.0) ** 0.25
    raise InvalidInputError(
        f"alpha: expected 'rotatable', 'orthogonal', 'spherical', 'practical', 'face' or a "
        f"number, got {rule!r}",
        field="alpha",
    )


def _count(name: str, value: int, low: int = 0) -> int:
    if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < low:
        raise InvalidInputError(f"{name}: expected an integer >= {low}, got {value!r}", field=name)
    return int(value)


def full_factorial(k: int, levels: int = 2) -> np.ndarray:
    """Coded full factorial: levels -1, +1 (two-level) or -1, 0, +1 (three-level).

    Rows in standard order (first factor slowest).
    """
    k = _count("k", k, 1)
    if levels not in (2, 3):
        raise InvalidInputError(f"levels: expected 2 or 3, got {levels!r}", field="levels")
    values = (-1.0, 1.0) if levels == 2 else (-1.0, 0.0, 1.0)
    return np.array(list(itertools.product(values, repeat=k)))


def central_composite(
    k: int,
    *,
    kind: CCDKind = "circumscribed",
    alpha: AlphaRule | float = "rotatable",
    center: int = 6,
    bounds_at: BoundsAt = "factorial",
    cube: CubeKind = "full",
) -> tuple[np.ndarray, float]:
    """Central composite design in coded units.

    Parameters
    ----------
    k : int
        Number of factors (>= 2).
    kind : {"circumscribed", "inscribed", "face-centred"}
        ``circumscribed``: cube at +-1, axial at +-alpha; ``inscribed``: the
        circumscribed design scaled by 1/alpha so the axial points are at +-1;
        ``face-centred``: alpha = 1.
    alpha : rule or float
        See [`ccd_alpha`][optim.doe.designs.ccd_alpha] (ignored for face-centred).
    center : int
        Centre points (>= 0).
    bounds_at : {"factorial", "axial"}
        Which coded level the factor bounds denote when the design is decoded with
        [`DesignSpace.decode`][optim.doe.designs.DesignSpace.decode]: ``factorial`` (default) puts
        the bounds at +-1; ``axial`` rescales so +-alpha lands on the bounds (the same as
        ``inscribed``). The study's Table 2 does not say which.
    cube : {"full", "resolution-V"}
        The full 2^k cube, or for 5 to 8 factors the resolution V fraction of
        [`fractional_factorial`][optim.doe.designs.fractional_factorial] (half the runs for k = 5,
        6, 7; a quarter for k = 8), which still estimates every main effect and two-factor
        interaction of the quadratic model.

    Returns
    -------
    X : ndarray, shape (F + 2k + center, k)
        Cube (``F`` runs, standard order), axial (+-alpha on each factor),
        centre rows.
    alpha : float
        Axial distance in the coded units of ``X``.
    """
    center = _count("center", center)
    if kind == "face-centred":
        a = 1.0
    elif kind in ("circumscribed", "inscribed"):
        a = ccd_alpha(k, alpha, center, cube)
    else:
        raise InvalidInputError(
            f"kind: expected 'circumscribed', 'inscribed' or 'face-centred', got {kind!r}",
            field="kind",
        )
    if bounds_at not in ("factorial", "axial"):
        raise InvalidInputError(
            f"bounds_at: expected 'factorial' or 'axial', got {bounds_at!r}", field="bounds_at"
        )
    _cube_runs(k, cube)
    cube_runs = full_factorial(k, 2) if cube == "full" else fractional_factorial(k)
    axial = np.zeros((2 * k, k))
    for i in range(k):
        axial[2 * i, i] = -a
        axial[2 * i + 1, i] = a
    X = np.vstack([cube_runs, axial, np.zeros((center, k))])
    if kind == "inscribed" or bounds_at == "axial":
        X = X / a
        a = 1.0
    return X, a


# Box & Behnken (1960), "Some new three level designs for the study of quantitative
# variables", Technometrics 2(4), 455-475: each design is a balanced (or partially
# balanced) incomplete block design whose blocks are the factors varied together
# (1-based, as printed), each block run as a two-level factorial in those factors with
# the others at 0. The block lists are the paper's as tabulated in MATLAB's
# Statistics Toolbox bbdesign. k = 8 and k > 12 other than 16 are not in the paper.
BOX_BEHNKEN_BLOCKS: dict[int, tuple[tuple[int, ...], ...]] = {
    3: ((1, 2), (1, 3), (2, 3)),
    4: ((1, 2), (3, 4), (1, 4), (2, 3), (1, 3), (2, 4)),
    5: ((1, 2), (3, 4), (2, 5), (1, 3), (4, 5), (2, 3), (1, 4), (3, 5), (1, 5), (2, 4)),
    6: ((1, 2, 4), (2, 3, 5), (3, 4, 6), (1, 4, 5), (2, 5, 6), (1, 3, 6)),
    7: ((4, 5, 6), (1, 6, 7), (2, 5, 7), (1, 2, 4), (3, 4, 7), (1, 3, 5), (2, 3, 6)),
    9: (
        (1, 4, 7),
        (2, 5, 8),
        (3, 6, 9),
        (1, 2, 3),
        (4, 5, 6),
        (7, 8, 9),
        (1, 5, 9),
        (3, 4, 8),
        (2, 6, 7),
        (1, 6, 8),
        (2, 4, 9),
        (3, 5, 7),
        (1, 4, 7),
        (2, 5, 8),
        (3, 6, 9),
    ),
    10: (
        (2, 6, 7, 10),
        (1, 2, 5, 10),
        (2, 3, 7, 8),
        (2, 4, 6, 9),
        (1, 8, 9, 10),
        (3, 4, 5, 10),
        (1, 4, 7, 8),
        (3, 5, 7, 9),
        (1, 3, 6, 9),
        (4, 5, 6, 8),
    ),
    11: (
        (3, 7, 8, 9, 11),
        (1, 4, 8, 9, 10),
        (2, 5, 9, 10, 11),
        (1, 3, 6, 10, 11),
        (1, 2, 4, 7, 11),
        (1, 2, 3, 5, 8),
        (2, 3, 4, 6, 9),
        (3, 4, 5, 7, 10),
        (4, 5, 6, 8, 11),
        (1, 5, 6, 7, 9),
        (2, 6, 7, 8, 10),
    ),
    12: (
        (1, 2, 5, 7),
        (2, 3, 6, 8),
        (3, 4, 7, 9),
        (4, 5, 8, 10),
        (5, 6, 9, 11),
        (6, 7, 10, 12),
        (1, 7, 8, 11),
        (2, 8, 9, 12),
        (1, 3, 9, 10),
        (2, 4, 10, 11),
        (3, 5, 11, 12),
        (1, 4, 6, 12),
    ),
    16: (
        (1, 2, 6, 9),
        (3, 4, 8, 11),
        (5, 10, 13, 14),
        (7, 12, 15, 16),
        (2, 3, 7, 10),
        (1, 4, 5, 12),
        (6, 11, 14, 15),
        (8, 9, 13, 16),
        (2, 5, 6, 13),
        (4, 7, 8, 15),
        (1, 9, 10, 14),
        (3, 11, 12, 16),
        (3, 6, 7, 14),
        (1, 5, 8, 16),
        (2, 10, 11, 15),
        (4, 9, 12, 13),
        (1, 3, 13, 15),
        (2, 4, 14, 16),
        (5, 7, 9, 11),
        (6, 8, 10, 12),
        (4, 6, 10, 16),
        (3, 5, 9, 15),
        (1, 7, 11, 13),
        (2, 8, 12, 14),
    ),
}


def _check_bb(k: int) -> int:
    if (
        not isinstance(k, (int, np.integer))
        or isinstance(k, bool)
        or int(k) not in BOX_BEHNKEN_BLOCKS
    ):
        raise InvalidInputError(
            f"k: expected a number of factors Box & Behnken (1960) tabulate "
            f"({', '.join(map(str, BOX_BEHNKEN_BLOCKS))}), got {k!r}",
            field="k",
        )
    return int(k)


def box_behnken_blocks(k: int) -> tuple[tuple[int, ...], ...]:
    """The incomplete block design of the k-factor Box-Behnken design.

    Returns
    -------
    tuple of tuple of int
        0-based factors varied together in each block, in the paper's order
        (for k = 4 the blocks pair up into the paper's three orthogonal
        blocks, for k = 5 into its two).
    """
    return tuple(tuple(i - 1 for i in b) for b in BOX_BEHNKEN_BLOCKS[_check_bb(k)])


def _block_factorial(m: int) -> np.ndarray:
    # Two-level factorial of one block: full 2^m, except the five-factor blocks of
    # k = 11, run as the half fraction 2^(5-1) with E = ABCD (I = ABCDE), as in the paper.
    if m == 5:
        return fractional_factorial(5)
    return full_factorial(m, 2)


def box_behnken(k: int, center: int = 3) -> np.ndarray:
    """Box-Behnken design (Box & Behnken 1960), coded.

    Every block of [`box_behnken_blocks`][optim.doe.designs.box_behnken_blocks] run as a two-level
    factorial in its factors (the others at 0), then ``center`` centre points. Run counts without
    centre points: k = 3: 12, 4: 24, 5: 40, 6: 48, 7: 56, 9: 120, 10: 160, 11: 176, 12: 192, 16:
    384.

    Parameters
    ----------
    k : {3, 4, 5, 6, 7, 9, 10, 11, 12, 16}
    center : int
        Centre points (>= 0).

    Raises
    ------
    InvalidInputError
        For a ``k`` the paper does not tabulate (``field="k"``); no
        substitute design is made.

    Examples
    --------
    >>> box_behnken(6, center=6).shape
    (54, 6)
    """
    blocks = box_behnken_blocks(k)
    center = _count("center", center)
    rows = []
    for b in blocks:
        F = _block_factorial(len(b))
        part = np.zeros((F.shape[0], k))
        part[:, list(b)] = F
        rows.append(part)
    return np.vstack([*rows, np.zeros((center, k))])


def latin_hypercube(k: int, n: int, seed: int | np.random.Generator | None = 0) -> np.ndarray:
    """Seeded Latin hypercube in coded units [-1, 1] (scipy.stats.qmc)."""
    k = _count("k", k, 1)
    n = _count("n", n, 2)
    u = qmc.LatinHypercube(d=k, seed=seed).random(n)
    return 2.0 * u - 1.0


# -- Taguchi orthogonal arrays -------------------------------------------------


def _two_level(n_bits: int) -> np.ndarray:
    # Column j (1 .. 2^n - 1) is the parity of the run's bits selected by j,
    # bit 0 of j selecting the slowest-changing run bit: Taguchi's standard
    # column order (1 = A, 2 = B, 3 = AB, 4 = C, ...).
    runs = 2**n_bits
    r = np.arange(runs)
    bits = np.array([(r >> (n_bits - 1 - b)) & 1 for b in range(n_bits)])  # a, b, c, ...
    cols = []
    for j in range(1, runs):
        sel = [b for b in range(n_bits) if (j >> b) & 1]
        cols.append(np.bitwise_xor.reduce(bits[sel], axis=0))
    return np.array(cols).T


def _three_level(n_digits: int) -> np.ndarray:
    # Taguchi's order: each basic column (A, B, C) followed by its interaction
    # columns v.(A, B, ...) + new, the earlier coefficients v varying with the
    # first fastest (L9: A, B, A+B, 2A+B; L27: ..., C, A+C, 2A+C, B+C, ...).
    runs = 3**n_digits
    r = np.arange(runs)
    digits = np.array([(r // 3 ** (n_digits - 1 - d)) % 3 for d in range(n_digits)])
    cols = []
    for d in range(n_digits):
        for t in itertools.product(range(3), repeat=d):
            v = t[::-1]  # v = 0 first: the basic column itself
            c = np.zeros(n_digits, int)
            c[:d] = v
            c[d] = 1
            cols.append(c)
    return np.array([(c @ digits) % 3 for c in cols]).T


# Taguchi's L12 (2^11) in his standard row and column order, levels 1-based as printed
# (Taguchi & Konishi, *Orthogonal Arrays and Linear Graphs*, ASI 1987; Phadke,
# *Quality Engineering Using Robust Design*, 1989, appendix C). A Plackett-Burman
# design up to row and column permutations; it has no interaction columns (every
# two-factor interaction is spread over the other columns).
_L12 = (
    np.array(
        [
            [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1],
            [1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2],
            [1, 1, 2, 2, 2, 1, 1, 1, 2, 2, 2],
            [1, 2, 1, 2, 2, 1, 2, 2, 1, 1, 2],
            [1, 2, 2, 1, 2, 2, 1, 2, 1, 2, 1],
            [1, 2, 2, 2, 1, 2, 2, 1, 2, 1, 1],
            [2, 1, 2, 2, 1, 1, 2, 2, 1, 2, 1],
            [2, 1, 2, 1, 2, 2, 2, 1, 1, 1, 2],
            [2, 1, 1, 2, 2, 2, 1, 2, 2, 1, 1],
            [2, 2, 2, 1, 1, 1, 1, 2, 2, 1, 2],
            [2, 2, 1, 2, 1, 2, 1, 1, 1, 2, 2],
            [2, 2, 1, 1, 2, 1, 2, 1, 2, 2, 1],
        ]
    )
    - 1
)

# Taguchi's L18 (2^1 x 3^7), levels 1-based as printed (Taguchi 1987; Phadke,
# *Quality Engineering Using Robust Design*, 1989, appendix C).
_L18 = (
    np.array(
        [
            [1, 1, 1, 1, 1, 1, 1, 1],
            [1, 1, 2, 2, 2, 2, 2, 2],
            [1, 1, 3, 3, 3, 3, 3, 3],
            [1, 2, 1, 1, 2, 2, 3, 3],
            [1, 2, 2, 2, 3, 3, 1, 1],
            [1, 2, 3, 3, 1, 1, 2, 2],
            [1, 3, 1, 2, 1, 3, 2, 3],
            [1, 3, 2, 3, 2, 1, 3, 1],
            [1, 3, 3, 1, 3, 2, 1, 2],
            [2, 1, 1, 3, 3, 2, 2, 1],
            [2, 1, 2, 1, 1, 3, 3, 2],
            [2, 1, 3, 2, 2, 1, 1, 3],
            [2, 2, 1, 2, 3, 1, 3, 2],
            [2, 2, 2, 3, 1, 2, 1, 3],
            [2, 2, 3, 1, 2, 3, 2, 1],
            [2, 3, 1, 3, 2, 3, 1, 2],
            [2, 3, 2, 1, 3, 1, 2, 3],
            [2, 3, 3, 2, 1, 2, 3, 1],
        ]
    )
    - 1
)


#: Available arrays: name -> (runs, levels per column).
#: Name of an orthogonal array (the keys of :data:`ORTHOGONAL_ARRAYS`, a test checks).
ArrayName = Literal["L4", "L8", "L9", "L12", "L16", "L18", "L27"]

ORTHOGONAL_ARRAYS: dict[str, tuple[int, tuple[int, ...]]] = {
    "L4": (4, (2,) * 3),
    "L8": (8, (2,) * 7),
    "L9": (9, (3,) * 4),
    "L12": (12, (2,) * 11),
    "L16": (16, (2,) * 15),
    "L18": (18, (2,) + (3,) * 7),
    "L27": (27, (3,) * 13),
}


def orthogonal_array(name: str) -> np.ndarray:
    """A standard orthogonal array as 0-based level indices.

    Parameters
    ----------
    name : {"L4", "L8", "L9", "L12", "L16", "L18", "L27"}

    Returns
    -------
    ndarray of int, shape (runs, columns)
        L4, L8, L16 and L9 follow Taguchi's column order (basic columns and
        their interactions); L27 uses the GF(3) linear forms in the same
        order; L12 and L18 are Taguchi's printed tables (L12 has no
        interaction columns).
    """
    builders = {
        "L4": lambda: _two_level(2),
        "L8": lambda: _two_level(3),
        "L16": lambda: _two_level(4),
        "L9": lambda: _three_level(2),
        "L27": lambda: _three_level(3),
        "L12": lambda: _L12.copy(),
        "L18": lambda: _L18.copy(),
    }
    if name not in builders:
        raise InvalidInputError(
            f"array: expected one of {', '.join(ORTHOGONAL_ARRAYS)}, got {name!r}", field="array"
        )
    return builders[name]().astype(int)


def is_orthogonal(A: np.ndarray) -> bool:
    """True when every pair of columns holds each level pair equally often."""
    A = np.asarray(A)
    for i, j in itertools.combinations(range(A.shape[1]), 2):
        _, counts = np.unique(A[:, [i, j]], axis=0, return_counts=True)
        li, lj = np.unique(A[:, i]).size, np.unique(A[:, j]).size
        if counts.size != li * lj or np.any(counts != counts[0]):
            return False
    return True


def assign_levels(
    array: str, levels: Mapping[str, Sequence[float]], columns: Sequence[int] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Assign factors to columns of an orthogonal array.

    Parameters
    ----------
    array : str
        Array name, see [`orthogonal_array`][optim.doe.designs.orthogonal_array].
    levels : mapping name -> sequence of values
        Level values of each factor; the count must match its column.
    columns : sequence of int, optional
        0-based column per factor (default the first ``k`` columns).

    Returns
    -------
    L : ndarray of int, shape (runs, k)
        Level index of each factor in each run.
    values : ndarray, shape (runs, k)
        Actual factor values.
    """
    A = orthogonal_array(array)
    names = list(levels)
    k = len(names)
    cols = list(range(k)) if columns is None else [int(c) for c in columns]
    if len(cols) != k or len(set(cols)) != k or any(not 0 <= c < A.shape[1] for c in cols):
        raise InvalidInputError(
            f"columns: expected {k} distinct indices in [0, {A.shape[1] - 1}], got {cols}",
            field="columns",
        )
    L = A[:, cols]
    values = np.empty(L.shape)
    for j, n in enumerate(names):
        lv = np.asarray(levels[n], dtype=float)
        need = ORTHOGONAL_ARRAYS[array][1][cols[j]]
        if lv.ndim != 1 or lv.size != need or not np.all(np.isfinite(lv)):
            raise InvalidInputError(
                f"levels.{n}: expected {need} finite values for column {cols[j]} of {array}, "
                f"got {list(np.atleast_1d(lv))}",
                field=f"levels.{n}",
            )
        values[:, j] = lv[L[:, j]]
    return L, values
