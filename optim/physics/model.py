"""The 7-DOF seat-occupant-vehicle model: parameters and matrices.

Topology (z0 is the road; the cushion and the pelvis tissue act in series
through a massless interface node ``zc`` by default)::

    road z0 -(k7,c7)- m7 wheel -(k6,c6)- m6 body -(k1,c1)- m1 seat
        -(k2c,c2c)- zc -(k2,c2)- m2 pelvis -(k3,c3)- m3 upper body
                                                  |-(k4,c4)- m4 viscera
                                                  '-(k5,c5)- m5 head

With ``coupling="parallel"`` the cushion and tissue are one element
``(k2 + k2c, c2 + c2c)`` between m1 and m2, as the study may have modelled
them. The equations of motion are

    M z'' + C z' + K z = F z0 + G z0',   F = k7 e7,  G = c7 e7,

over the coordinates ``z1..z7`` (plus ``zc`` when in series, a row with zero
mass). Degrees of freedom are numbered as in the study: 1 seat, 2 pelvis,
3 upper body, 4 viscera, 5 head, 6 vehicle body, 7 wheel.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal, cast, get_args

import numpy as np

from optim.errors import InvalidInputError
from optim.validation import check_nonnegative, check_positive, check_range

__all__ = [
    "DofName",
    "DOF_NAMES",
    "FLOOR_DOF",
    "SystemParameters",
    "Matrices",
    "StateSpace",
    "dof_index",
    "assemble",
    "state_space",
]

#: Name of a degree of freedom.
DofName = Literal["seat", "pelvis", "upper_body", "viscera", "head", "vehicle_body", "wheel"]
#: Names of the seven degrees of freedom, index 0 is z1.
DOF_NAMES: tuple[str, ...] = get_args(DofName)

#: Index of the vehicle body (the seat's floor), the ``floor`` reference.
FLOOR_DOF: int = DOF_NAMES.index("vehicle_body")

Coupling = Literal["series", "parallel"]

_MASSES = ("m1", "m2", "m3", "m4", "m5", "m6", "m7")
_STIFFNESSES = ("k1", "k2", "k2c", "k3", "k4", "k5", "k6", "k7")
_DAMPINGS = ("c1", "c2", "c2c", "c3", "c4", "c5", "c6", "c7")


def dof_index(dof: int | str) -> int:
    """Zero-based index of a degree of freedom given as 1..7 or a name.

    Parameters
    ----------
    dof : int or str
        Study number (1 seat ... 5 head, 6 vehicle body, 7 wheel) or one of
        [`DOF_NAMES`][optim.physics.model.DOF_NAMES].

    Raises
    ------
    InvalidInputError
        If ``dof`` names no degree of freedom.
    """
    if isinstance(dof, str):
        if dof in DOF_NAMES:
            return DOF_NAMES.index(dof)
        raise InvalidInputError(
            f"dof: expected one of {', '.join(DOF_NAMES)} or 1..7, got {dof!r}", field="dof"
        )
    if isinstance(dof, (int, np.integer)) and not isinstance(dof, bool) and 1 <= dof <= 7:
        return int(dof) - 1
    raise InvalidInputError(f"dof: expected 1..7 or a name, got {dof!r}", field="dof")


@dataclass(frozen=True, slots=True, kw_only=True)
class SystemParameters:
    """Lumped parameters of the 7-DOF model, SI units.

    Parameters
    ----------
    m1 .. m7 : float, kg
        Seat (structure + cushion), pelvis, upper body, viscera, head,
        quarter-vehicle body, wheel and tyre. All > 0.
    k1 : float, N/m
        Seat suspension (six isolators in parallel), m6-m1.
    k2 : float, N/m
        Pelvis (buttock) tissue.
    k2c : float, N/m
        Cushion.
    k3, k4, k5 : float, N/m
        Pelvis-upper body, upper body-viscera, upper body-head (neck).
    k6, k7 : float, N/m
        Vehicle suspension (m7-m6) and tyre (road-m7).
    c1, c2, c2c, c3 .. c7 : float, N s/m
        Dampers in parallel with the springs of the same name, all >= 0.
    coupling : {"series", "parallel"}
        How cushion and tissue combine between m1 and m2 (default series).

    Raises
    ------
    InvalidInputError
        Naming the field, the bound and the value, if a mass or stiffness is
        not > 0, a damping is < 0, a value is NaN/inf or outside its wide
        physical range (masses 1e-6..1e6 kg, stiffnesses 1e-6..1e12 N/m,
        dampings up to 1e10 N s/m), or ``coupling`` is unknown.
    """

    m1: float
    m2: float
    m3: float
    m4: float
    m5: float
    m6: float
    m7: float
    k1: float
    k2: float
    k2c: float
    k3: float
    k4: float
    k5: float
    k6: float
    k7: float
    c1: float
    c2: float
    c2c: float
    c3: float
    c4: float
    c5: float
    c6: float
    c7: float
    coupling: Coupling = "series"

    def __post_init__(self) -> None:
        # Positive, and inside wide physical ranges so that no value can
        # overflow the response (1e-6 .. 1e6 kg, 1e-6 .. 1e12 N/m, <= 1e10 N s/m).
        for names, hi in ((_MASSES, 1e6), (_STIFFNESSES, 1e12)):
            for name in names:
                v = check_positive(name, getattr(self, name))
                object.__setattr__(self, name, check_range(name, v, 1e-6, hi))
        for name in _DAMPINGS:
            v = check_nonnegative(name, getattr(self, name))
            object.__setattr__(self, name, check_range(name, v, 0.0, 1e10))
        if self.coupling not in get_args(Coupling):
            raise InvalidInputError(
                f"coupling: expected 'series' or 'parallel', got {self.coupling!r}",
                field="coupling",
            )

    @classmethod
    def numeric_fields(cls) -> tuple[str, ...]:
        """Names of the 23 numeric parameters, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.name != "coupling")

    def as_dict(self) -> dict[str, float | str]:
        """All fields as a plain dict (for JSON)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def replace(self, **changes: float | str) -> SystemParameters:
        """A validated copy with some fields changed."""
        return dataclasses.replace(self, **cast(dict[str, Any], changes))

    @property
    def n_coordinates(self) -> int:
        """Coordinates in M, C, K: 8 in series (with ``zc``), 7 in parallel."""
        return 8 if self.coupling == "series" else 7

    @property
    def occupant_mass(self) -> float:
        """Mass of the seated human model m2 + m3 + m4 + m5, kg."""
        return self.m2 + self.m3 + self.m4 + self.m5


@dataclass(frozen=True, slots=True)
class Matrices:
    """M, C, K, F, G of ``M z'' + C z' + K z = F z0 + G z0'``.

    ``coordinates`` names the rows: ``z1..z7`` then ``zc`` in series.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    F: np.ndarray
    G: np.ndarray
    coordinates: tuple[str, ...]


def _links(p: SystemParameters) -> list[tuple[int | None, int, float, float]]:
    """(node a, node b, k, c) of every element; ``None`` is the road."""
    links: list[tuple[int | None, int, float, float]] = [
        (None, 6, p.k7, p.c7),
        (6, 5, p.k6, p.c6),
        (5, 0, p.k1, p.c1),
        (1, 2, p.k3, p.c3),
        (2, 3, p.k4, p.c4),
        (2, 4, p.k5, p.c5),
    ]
    if p.coupling == "series":
        links += [(0, 7, p.k2c, p.c2c), (7, 1, p.k2, p.c2)]
    else:
        links += [(0, 1, p.k2 + p.k2c, p.c2 + p.c2c)]
    return links


def assemble(params: SystemParameters) -> Matrices:
    """Assemble M, C, K, F and G for one parameter set.

    Parameters
    ----------
    params : SystemParameters

    Returns
    -------
    Matrices
        ``n x n`` with ``n = params.n_coordinates``. M is diagonal with a zero
        for the massless interface ``zc`` in series; K is symmetric positive
        definite and C symmetric positive semi-definite.

    Examples
    --------
    >>> from optim.physics.presets import get_preset
    >>> assemble(get_preset("literature").parameters).K.shape
    (8, 8)
    """
    n = params.n_coordinates
    M = np.zeros((n, n))
    M[np.arange(7), np.arange(7)] = [getattr(params, m) for m in _MASSES]
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    F = np.zeros(n)
    G = np.zeros(n)
    for a, b, k, c in _links(params):
        K[b, b] += k
        C[b, b] += c
        if a is None:
            F[b] += k
            G[b] += c
            continue
        K[a, a] += k
        C[a, a] += c
        K[a, b] -= k
        K[b, a] -= k
        C[a, b] -= c
        C[b, a] -= c
    coords = tuple(f"z{i}" for i in range(1, 8)) + (("zc",) if n == 8 else ())
    return Matrices(M=M, C=C, K=K, F=F, G=G, coordinates=coords)


@dataclass(frozen=True, slots=True)
class StateSpace:
    """Continuous state-space model ``x' = A x + B u`` of the road input.

    The state is ``[z1..z7, v1..v7 - (M^-1 G)_i z0, zc]``: positions, velocities shifted by the
    feed-through of the tyre damper (so the model is proper in ``u = z0``), and in series the
    interface position as a first-order state. Outputs ``y = Cd x + Dd u`` are the seven
    displacements, then the seven velocities; ``Ca x + Da u`` gives the seven accelerations except
    the wheel's ``(c7/m7) z0'`` term, which
    [`optim.physics.timedomain.simulate`][optim.physics.timedomain.simulate] adds."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    Ca: np.ndarray
    Da: np.ndarray
    feedthrough: np.ndarray


def state_space(params: SystemParameters) -> StateSpace:
    """State-space realisation of the model with road displacement as input.

    The massless interface (series coupling) is eliminated exactly: its row
    ``C_ba z_a' + c_bb z_b' + K_ba z_a + k_bb z_b = 0`` gives ``z_b'`` as a
    linear function of the state, which is substituted into the mass rows.

    Parameters
    ----------
    params : SystemParameters

    Returns
    -------
    StateSpace

    Raises
    ------
    InvalidInputError
        In series coupling when ``c2 + c2c == 0`` (the interface would be an
        algebraic, not a first-order, state).
    """
    mat = assemble(params)
    a = slice(0, 7)
    Minv = 1.0 / np.diag(mat.M)[:7]
    Kaa, Caa = mat.K[a, a], mat.C[a, a]
    Fa, Ga = mat.F[:7], mat.G[:7]
    nb = params.n_coordinates - 7
    if nb:
        cbb = mat.C[7, 7]
        if cbb <= 0.0:
            raise InvalidInputError(
                "c2 + c2c: expected > 0 for a time-domain model in series coupling, got 0",
                field="c2c",
            )
        Kab, Cab = mat.K[a, 7:], mat.C[a, 7:]
        Kba, Cba, kbb = mat.K[7:, a], mat.C[7:, a], mat.K[7:, 7:]
        # z_b' = -(Cba z_a' + Kba z_a + kbb z_b) / cbb
        Ceff = Caa - Cab @ Cba / cbb
        Keff = Kaa - Cab @ Kba / cbb
        Kb = Kab - Cab @ kbb / cbb
    else:
        Ceff, Keff, Kb = Caa, Kaa, np.zeros((7, 0))
    ns = 14 + nb
    g = Minv * Ga  # velocity feed-through of z0 (tyre damper)
    A = np.zeros((ns, ns))
    B = np.zeros(ns)
    A[:7, 7:14] = np.eye(7)
    B[:7] = g
    # v' = M^-1 (F u - Ceff v - Keff z - Kb zb), with v = x2 + g u
    A[7:14, :7] = -Minv[:, None] * Keff
    A[7:14, 7:14] = -Minv[:, None] * Ceff
    if nb:
        A[7:14, 14:] = -Minv[:, None] * Kb
        # zb' = -(Cba v + Kba z + kbb zb) / cbb, v = x2 + g u
        A[14:, :7] = -Kba / cbb
        A[14:, 7:14] = -Cba / cbb
        A[14:, 14:] = -kbb / cbb
        B[14:] = -(Cba @ g) / cbb
    B[7:14] = Minv * (Fa - Ceff @ g)
    Cout = np.zeros((14, ns))
    Dout = np.zeros(14)
    Cout[:7, :7] = np.eye(7)
    Cout[7:, 7:14] = np.eye(7)
    Dout[7:] = g
    Ca = A[7:14].copy()
    Da = B[7:14].copy()
    return StateSpace(
        A=A, B=B[:, None], C=Cout, D=Dout[:, None], Ca=Ca, Da=Da[:, None], feedthrough=g
    )
