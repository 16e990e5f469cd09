"""Frequency response of the 7-DOF model: transmissibility, peaks, modes.

Two evaluation paths give the same complex transmissibility:

* [`frequency_response`][optim.physics.response.frequency_response] (default): the model is a tree
  hanging from the road, so each sub-tree's dynamic stiffness seen from its attachment point, and
  each link's displacement ratio, follow bottom-up in O(n) complex operations per frequency; a DOF's
  transmissibility is the product of the link ratios on its path from the road. Evaluated over
  designs x frequencies by the compiled kernel of [`optim.physics.compiled`][optim.physics.compiled]
  (numba, every core), or by numpy broadcasting when numba is unavailable; the two agree to
  rounding.
* [`frequency_response_direct`][optim.physics.response.frequency_response_direct]: ``H(w) = (K - w^2
  M + j w C)^-1 (F + j w G)`` by a batched dense solve, kept as the reference (it agrees with the
  recursion to about 1e-14).
"""

from __future__ import annotations

import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from scipy.optimize import minimize_scalar

from optim.errors import InvalidInputError
from optim.physics import compiled
from optim.physics.model import FLOOR_DOF, SystemParameters, assemble, dof_index, state_space
from optim.physics.tree import ratios
from optim.validation import check_positive

__all__ = [
    "FrequencyResponse",
    "Peak",
    "Modes",
    "frequency_grid",
    "frequency_response",
    "frequency_response_direct",
    "parameter_matrix",
    "ratios_numpy",
    "response_arrays",
    "transmissibility",
    "find_peaks",
    "band_peak",
    "value_at",
    "modes",
    "to_db",
]

Reference = Literal["road", "floor"]
ParamsLike = SystemParameters | Sequence[SystemParameters]

#: Upper bound on frequency-grid points accepted by
#: [`frequency_grid`][optim.physics.response.frequency_grid].
MAX_GRID_POINTS = 100_000


def to_db(magnitude: np.ndarray | float) -> np.ndarray:
    """``20 log10(|x|)``, dB."""
    return 20.0 * np.log10(np.abs(magnitude))


def frequency_grid(
    start_hz: float, stop_hz: float, points: int, spacing: Literal["log", "linear"] = "log"
) -> np.ndarray:
    """A validated frequency grid, Hz.

    Parameters
    ----------
    start_hz, stop_hz : float, Hz
        ``0 < start_hz < stop_hz`` (``start_hz = 0`` allowed for linear).
    points : int
        2 .. [`MAX_GRID_POINTS`][optim.physics.response.MAX_GRID_POINTS].
    spacing : {"log", "linear"}

    Raises
    ------
    InvalidInputError
        On an empty, reversed or oversized grid.
    """
    if not isinstance(points, (int, np.integer)) or not 2 <= points <= MAX_GRID_POINTS:
        raise InvalidInputError(
            f"points: expected an integer in [2, {MAX_GRID_POINTS}], got {points!r}",
            field="points",
        )
    stop_hz = check_positive("stop_hz", stop_hz)
    if spacing == "log":
        start_hz = check_positive("start_hz", start_hz)
    elif spacing == "linear":
        if not np.isfinite(start_hz) or start_hz < 0:
            raise InvalidInputError(f"start_hz: expected >= 0, got {start_hz}", field="start_hz")
    else:
        raise InvalidInputError(
            f"spacing: expected 'log' or 'linear', got {spacing!r}", field="spacing"
        )
    if not start_hz < stop_hz:
        raise InvalidInputError(
            f"stop_hz: expected > start_hz = {start_hz}, got {stop_hz}", field="stop_hz"
        )
    if spacing == "log":
        return np.geomspace(start_hz, stop_hz, int(points))
    return np.linspace(start_hz, stop_hz, int(points))


def _as_batch(params: ParamsLike) -> tuple[list[SystemParameters], bool]:
    if isinstance(params, SystemParameters):
        return [params], False
    batch = list(params)
    if not batch or not all(isinstance(p, SystemParameters) for p in batch):
        raise InvalidInputError(
            "params: expected a SystemParameters or a non-empty sequence of them",
            field="params",
        )
    if len({p.coupling for p in batch}) != 1:
        raise InvalidInputError("params: expected one coupling across a batch", field="coupling")
    return batch, True


def _frequencies(frequencies: np.ndarray | Sequence[float]) -> np.ndarray:
    f = np.asarray(frequencies, dtype=float)
    # min >= 0 fails on NaN and max < inf on inf: two reductions, as this runs
    # on every scalar evaluation of a peak search
    if f.ndim != 1 or f.size == 0 or not (f.min() >= 0.0 and f.max() < np.inf):
        raise InvalidInputError(
            "frequencies: expected a non-empty 1-D array of finite values >= 0 Hz",
            field="frequencies",
        )
    return f


@dataclass(frozen=True, slots=True)
class FrequencyResponse:
    """Complex transmissibility of every DOF over a frequency grid.

    Attributes
    ----------
    frequencies : ndarray, shape (F,), Hz
    road : ndarray, complex, shape (B, 7, F)
        ``Z_i / Z0`` for DOFs 1..7 (axis 1), designs along axis 0.
    floor : ndarray, complex, shape (B, 7, F)
        ``Z_i / Z6``, relative to the vehicle floor: ``road / road[:, FLOOR_DOF]``,
        computed when first read (writing it is as costly as evaluating
        ``road``, and most callers never read it).
    batched : bool
        False when a single parameter set was given; accessors then drop
        the design axis.
    """

    frequencies: np.ndarray
    road: np.ndarray
    batched: bool
    _floor: list = field(default_factory=list, init=False, repr=False, compare=False)

    @property
    def floor(self) -> np.ndarray:
        """``Z_i / Z6``, complex, shape (B, 7, F)."""
        if not self._floor:
            with np.errstate(divide="ignore", invalid="ignore"):
                self._floor.append(self.road / self.road[:, FLOOR_DOF : FLOOR_DOF + 1, :])
        return self._floor[0]

    def complex(self, dof: int | str = 5, reference: Reference = "road") -> np.ndarray:
        """Complex transmissibility of one DOF, shape (B, F) or (F,)."""
        if reference not in ("road", "floor"):
            raise InvalidInputError(
                f"reference: expected 'road' or 'floor', got {reference!r}", field="reference"
            )
        i = dof_index(dof)
        if reference == "road" or self._floor:
            h = (self.road if reference == "road" else self._floor[0])[:, i, :]
        else:  # one DOF's floor ratio without computing all seven
            with np.errstate(divide="ignore", invalid="ignore"):
                h = self.road[:, i, :] / self.road[:, FLOOR_DOF, :]
        return h if self.batched else h[0]

    def magnitude(self, dof: int | str = 5, reference: Reference = "road") -> np.ndarray:
        """``|Z_i / Z_ref|``, dimensionless."""
        return np.abs(self.complex(dof, reference))

    def db(self, dof: int | str = 5, reference: Reference = "road") -> np.ndarray:
        """``20 log10 |Z_i / Z_ref|``, dB."""
        return to_db(self.complex(dof, reference))

    def phase_deg(self, dof: int | str = 5, reference: Reference = "road") -> np.ndarray:
        """Phase of ``Z_i / Z_ref``, degrees in (-180, 180]."""
        return np.degrees(np.angle(self.complex(dof, reference)))


_NAMES = SystemParameters.numeric_fields()
_PARAMETER_ROWS = operator.attrgetter(*_NAMES)


def parameter_matrix(batch: list[SystemParameters]) -> np.ndarray:
    """The numeric parameters of each design as the rows of a matrix.

    Parameters
    ----------
    batch : list of SystemParameters

    Returns
    -------
    ndarray, shape (B, 23)
        The 23 fields of
        [`SystemParameters.numeric_fields()`][optim.physics.model.SystemParameters.numeric_fields],
        in declaration
        order, SI units; the input of [`ratios_numpy()`][optim.physics.response.ratios_numpy] and of
        [`optim.physics.compiled.ratios()`][optim.physics.compiled.ratios].
    """
    return np.array([_PARAMETER_ROWS(p) for p in batch], dtype=float)


def ratios_numpy(M: np.ndarray, f: np.ndarray, coupling: str) -> np.ndarray:
    """Road ratios ``Z_i / Z0`` of parameter rows by the tree recursion in numpy
    (the reference the compiled kernel is checked against).

    Parameters
    ----------
    M : ndarray, shape (B, 23)
        Parameter rows ([`parameter_matrix()`][optim.physics.response.parameter_matrix]).
    f : ndarray, shape (F,), Hz
    coupling : {"series", "parallel"}

    Returns
    -------
    ndarray, complex, shape (B, 7, F)
    """
    w = 2.0 * np.pi * f[None, :]
    P = dict(zip(_NAMES, M.T[:, :, None], strict=True))
    z = ratios(P, w, coupling, lambda re, im: re + 1j * im)
    return np.stack(np.broadcast_arrays(*z, np.empty((M.shape[0], f.size))), axis=1)[:, :7]


def _ratios_of(M: np.ndarray, f: np.ndarray, coupling: str) -> np.ndarray:
    """Road ratios of parameter rows, compiled when available, else numpy."""
    road = compiled.ratios(M, 2.0 * np.pi * f, coupling)
    return road if road is not None else ratios_numpy(M, f, coupling)


def response_arrays(
    P: Mapping[str, np.ndarray | float], frequencies: np.ndarray, coupling: str
) -> np.ndarray:
    """Transmissibility ``Z_i / Z0`` of parameter arrays by the tree recursion.

    The batch evaluation behind [`frequency_response`][optim.physics.response.frequency_response]
    (compiled when available, see [`optim.physics.compiled`][optim.physics.compiled]), for callers
    that hold parameters as arrays (the optimisers' screening) rather than
    [`SystemParameters`][optim.physics.model.SystemParameters]; values are not validated.

    Parameters
    ----------
    P : mapping name -> array of shape (B,) or float
        The 23 numeric parameters of [`SystemParameters`][optim.physics.model.SystemParameters]
        (SI).
    frequencies : ndarray, shape (F,), Hz
    coupling : {"series", "parallel"}

    Returns
    -------
    ndarray, complex, shape (B, 7, F)

    Examples
    --------
    >>> from optim.physics.presets import get_preset
    >>> p = get_preset("literature").parameters
    >>> P = {n: getattr(p, n) for n in SystemParameters.numeric_fields()}
    >>> bool(np.all(response_arrays(P, np.array([4.0]), p.coupling)
    ...             == frequency_response(p, [4.0]).road))
    True
    """
    cols = [np.asarray(P[n], dtype=float).reshape(-1) for n in _NAMES]
    B = max(c.shape[0] for c in cols)
    M = np.empty((B, len(_NAMES)))
    for j, c in enumerate(cols):
        M[:, j] = c
    return _ratios_of(M, np.asarray(frequencies, dtype=float).reshape(-1), coupling)


def _ratios(batch: list[SystemParameters], f: np.ndarray) -> np.ndarray:
    """Road ratios of a batch, compiled when available, else numpy."""
    return _ratios_of(parameter_matrix(batch), f, batch[0].coupling)


def frequency_response(
    params: ParamsLike, frequencies: np.ndarray | Sequence[float]
) -> FrequencyResponse:
    """Transmissibility of every DOF for one or many parameter sets.

    Parameters
    ----------
    params : SystemParameters or sequence of SystemParameters
        A batch must share one coupling.
    frequencies : array_like, Hz
        1-D grid of frequencies >= 0.

    Returns
    -------
    FrequencyResponse

    Notes
    -----
    Evaluated by the compiled kernel ([`optim.physics.compiled`][optim.physics.compiled]; every core
    from 20,000 design-frequency points), or by numpy broadcasting when numba is missing, fails to
    compile (one [`SeatoptWarning`][optim.errors.SeatoptWarning]) or ``SEATOPT_COMPILED=0``; the two
    agree to about 1e-14 relative.

    Examples
    --------
    >>> from optim.physics.presets import get_preset
    >>> p = get_preset("literature").parameters
    >>> fr = frequency_response(p, [0.0, 4.0])
    >>> round(float(fr.magnitude("head")[0]), 12)
    1.0
    """
    batch, batched = _as_batch(params)
    f = _frequencies(frequencies)
    return FrequencyResponse(frequencies=f, road=_ratios(batch, f), batched=batched)


def frequency_response_direct(
    params: ParamsLike, frequencies: np.ndarray | Sequence[float]
) -> FrequencyResponse:
    """Same as [`frequency_response`][optim.physics.response.frequency_response] by a batched dense
    complex solve.

    ``H = (K - w^2 M + j w C)^-1 (F + j w G)`` for every design and frequency
    in one ``numpy.linalg.solve`` call; the reference implementation.
    """
    batch, batched = _as_batch(params)
    f = _frequencies(frequencies)
    mats = [assemble(p) for p in batch]
    M = np.stack([m.M for m in mats])[:, None]
    C = np.stack([m.C for m in mats])[:, None]
    K = np.stack([m.K for m in mats])[:, None]
    Fv = np.stack([m.F for m in mats])[:, None]
    Gv = np.stack([m.G for m in mats])[:, None]
    w = 2.0 * np.pi * f[None, :, None, None]
    Z = K - w**2 * M + 1j * w * C
    rhs = Fv + 1j * w[..., 0] * Gv
    H = np.linalg.solve(Z, rhs[..., None])[..., 0]  # (B, F, n)
    road = np.moveaxis(H[..., :7], 1, 2)
    return FrequencyResponse(frequencies=f, road=road, batched=batched)


def transmissibility(
    params: SystemParameters,
    frequencies: np.ndarray | Sequence[float],
    dof: int | str = 5,
    reference: Reference = "road",
) -> np.ndarray:
    """``|Z_dof / Z_ref|`` of one parameter set over a grid, dimensionless."""
    return frequency_response(params, frequencies).magnitude(dof, reference)


@dataclass(frozen=True, slots=True)
class Peak:
    """A local maximum of a transmissibility magnitude.

    Attributes
    ----------
    frequency_hz : float, Hz
    magnitude : float
    level_db : float, dB
    """

    frequency_hz: float
    magnitude: float
    level_db: float


def _refine(mag, lo: float, hi: float, xatol: float) -> Peak:
    res = minimize_scalar(
        lambda x: -mag(x), bounds=(lo, hi), method="bounded", options={"xatol": xatol}
    )
    m = float(mag(res.x))
    return Peak(frequency_hz=float(res.x), magnitude=m, level_db=float(to_db(m)))


def _scalar_mag(params: SystemParameters, dof: int | str, reference: Reference):
    def mag(x: float) -> float:
        return float(frequency_response(params, [x]).magnitude(dof, reference)[0])

    return mag


def find_peaks(
    params: SystemParameters,
    dof: int | str = 5,
    reference: Reference = "road",
    band_hz: tuple[float, float] = (0.1, 50.0),
    points: int = 2000,
    xatol_hz: float = 1e-6,
) -> list[Peak]:
    """Every interior local maximum of ``|Z_dof / Z_ref|`` in a band.

    A log grid locates the maxima; each is then refined on the exact model
    by bounded Brent search between its grid neighbours to ``xatol_hz``.

    Parameters
    ----------
    params : SystemParameters
    dof : int or str
        Degree of freedom (default 5, the head).
    reference : {"road", "floor"}
    band_hz : (float, float), Hz
        Search band, ``0 < low < high``.
    points : int
        Grid points for the initial scan.
    xatol_hz : float, Hz
        Refinement tolerance (default 1e-6 Hz).

    Returns
    -------
    list of Peak
        Sorted by frequency; empty when the magnitude is monotone in the band.
    """
    f = frequency_grid(band_hz[0], band_hz[1], points)
    m = transmissibility(params, f, dof, reference)
    idx = np.nonzero((m[1:-1] > m[:-2]) & (m[1:-1] >= m[2:]))[0] + 1
    mag = _scalar_mag(params, dof, reference)
    return [_refine(mag, f[i - 1], f[i + 1], xatol_hz) for i in idx]


def band_peak(
    params: SystemParameters,
    dof: int | str = 5,
    reference: Reference = "road",
    band_hz: tuple[float, float] = (0.5, 20.0),
    points: int = 2000,
) -> Peak:
    """The largest ``|Z_dof / Z_ref|`` over a closed band, refined.

    Either an interior local maximum (refined) or a band edge.
    """
    peaks = find_peaks(params, dof, reference, band_hz, points)
    lo, hi = band_hz
    mag = _scalar_mag(params, dof, reference)
    edges = [
        Peak(frequency_hz=x, magnitude=m, level_db=float(to_db(m)))
        for x, m in ((lo, mag(lo)), (hi, mag(hi)))
    ]
    return max(peaks + edges, key=lambda p: p.magnitude)


def value_at(
    params: SystemParameters,
    frequency_hz: float = 4.0,
    dof: int | str = 5,
    reference: Reference = "road",
) -> Peak:
    """``|Z_dof / Z_ref|`` at one frequency (default the study's 4 Hz)."""
    x = check_positive("frequency_hz", frequency_hz)
    m = _scalar_mag(params, dof, reference)(x)
    return Peak(frequency_hz=x, magnitude=m, level_db=float(to_db(m)))


@dataclass(frozen=True, slots=True)
class Modes:
    """Modes of the state-space model, sorted by natural frequency.

    Attributes
    ----------
    natural_frequencies_hz : ndarray, Hz
        Undamped natural frequencies ``|lambda| / 2 pi`` of oscillatory modes.
    damped_frequencies_hz : ndarray, Hz
        ``Im(lambda) / 2 pi``.
    damping_ratios : ndarray
        ``-Re(lambda) / |lambda|``.
    shapes : ndarray, complex, shape (7, n_modes)
        Displacement of DOFs 1..7 in each mode, scaled so the largest
        component is 1.
    real_poles : ndarray, 1/s
        Non-oscillatory (overdamped or first-order) eigenvalues.
    """

    natural_frequencies_hz: np.ndarray
    damped_frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    shapes: np.ndarray
    real_poles: np.ndarray


def modes(params: SystemParameters, imag_tol: float = 1e-9) -> Modes:
    """Damped modes from the eigenproblem of the state matrix.

    Parameters
    ----------
    params : SystemParameters
    imag_tol : float
        Relative tolerance below which an eigenvalue counts as real.
    """
    A = state_space(params).A
    lam, vec = np.linalg.eig(A)
    scale = np.abs(lam)
    osc = lam.imag > imag_tol * np.maximum(scale, 1.0)
    real = np.abs(lam.imag) <= imag_tol * np.maximum(scale, 1.0)
    lo = lam[osc]
    order = np.argsort(np.abs(lo))
    lo = lo[order]
    shapes = vec[:7, osc][:, order]
    pivot = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
    shapes = shapes / pivot
    return Modes(
        natural_frequencies_hz=np.abs(lo) / (2 * np.pi),
        damped_frequencies_hz=lo.imag / (2 * np.pi),
        damping_ratios=-lo.real / np.abs(lo),
        shapes=shapes,
        real_poles=np.sort(lam[real].real),
    )
