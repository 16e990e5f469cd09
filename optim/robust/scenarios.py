"""Operating scenarios: ISO 8608 road classes x speeds x daily durations, weighted.

A [`Scenario`][optim.robust.scenarios.Scenario] is one road class driven at one speed for a daily
duration; a [`ScenarioMix`][optim.robust.scenarios.ScenarioMix] weights several (weights >= 0,
summing to one: the share of days, or of exposure, spent in each). Expectations over scenarios use
the weights; worst cases take every scenario with a positive weight.

Default mix ([`DEFAULT_MIX`][optim.robust.scenarios.DEFAULT_MIX], an assumption stated, not a
survey): a professional driver's 8-hour day on

* class A (motorway) at 30 m/s (108 km/h), weight 0.5;
* class B (main road) at 20 m/s (72 km/h), weight 0.3;
* class C (rough rural road) at 15 m/s (54 km/h), weight 0.2.

[`scenario_grid`][optim.robust.scenarios.scenario_grid] builds the full product of road classes,
speeds and durations with product weights."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

from optim.comfort.road import MIN_SPEED, ROAD_CLASSES
from optim.errors import InvalidInputError
from optim.problem.objectives import Objective
from optim.validation import check_finite, check_positive

__all__ = ["Scenario", "ScenarioMix", "DEFAULT_MIX", "scenario_grid"]


@dataclass(frozen=True, slots=True, kw_only=True)
class Scenario:
    """One road at one speed for a daily duration.

    Parameters
    ----------
    road_class : {"A", ..., "H"}
    speed : float, m/s
    daily_duration : float, s
        Exposure per day (default 8 h).
    weight : float
        Weight in the mix, >= 0.
    label : str, optional
    """

    road_class: str
    speed: float
    daily_duration: float = 8 * 3600.0
    weight: float = 1.0
    label: str = ""

    def __post_init__(self) -> None:
        if self.road_class not in ROAD_CLASSES:
            raise InvalidInputError(
                f"road_class: expected one of {', '.join(ROAD_CLASSES)}, got {self.road_class!r}",
                field="road_class",
            )
        v = check_positive("speed", self.speed)
        if v < MIN_SPEED:
            raise InvalidInputError(
                f"speed: expected at least {MIN_SPEED} m/s, got {v}", field="speed"
            )
        check_positive("daily_duration", self.daily_duration)
        w = check_finite("weight", self.weight)
        if w < 0:
            raise InvalidInputError(f"weight: expected >= 0, got {w}", field="weight")
        if not self.label:
            object.__setattr__(
                self,
                "label",
                f"{self.road_class} @ {self.speed:g} m/s, {self.daily_duration / 3600:g} h",
            )

    def objective(self, base: Objective) -> Objective:
        """``base`` on this scenario's road, speed and daily duration."""
        return dataclasses.replace(
            base, road_class=self.road_class, speed=self.speed, daily_duration=self.daily_duration
        )


@dataclass(frozen=True, slots=True)
class ScenarioMix:
    """Weighted scenarios.

    Parameters
    ----------
    scenarios : sequence of Scenario
        At least one; weights >= 0 summing to 1 (within 1e-9).

    Raises
    ------
    InvalidInputError
        ``scenarios.<i>.<field>`` for a bad scenario, ``scenarios`` for
        weights that do not sum to one or an empty mix.
    """

    scenarios: tuple[Scenario, ...]

    def __post_init__(self) -> None:
        sc = tuple(self.scenarios)
        object.__setattr__(self, "scenarios", sc)
        if not sc:
            raise InvalidInputError("scenarios: expected at least one scenario", field="scenarios")
        for i, s in enumerate(sc):
            if not isinstance(s, Scenario):
                raise InvalidInputError(
                    f"scenarios.{i}: expected a Scenario, got {s!r}", field=f"scenarios.{i}"
                )
        total = sum(s.weight for s in sc)
        if abs(total - 1.0) > 1e-9:
            raise InvalidInputError(
                f"scenarios: expected weights summing to 1, got {total:.12g}", field="scenarios"
            )

    @classmethod
    def of(cls, items: Sequence[dict]) -> ScenarioMix:
        """A mix from dicts of [`Scenario`][optim.robust.scenarios.Scenario] fields, errors named
        ``scenarios.<i>.<field>``."""
        out = []
        for i, d in enumerate(items):
            try:
                out.append(Scenario(**d))
            except InvalidInputError as exc:
                raise InvalidInputError(
                    f"scenarios.{i}.{exc.field}: {exc}", field=f"scenarios.{i}.{exc.field}"
                ) from None
        return cls(tuple(out))

    def __len__(self) -> int:
        return len(self.scenarios)

    @property
    def weights(self) -> tuple[float, ...]:
        """The scenario weights."""
        return tuple(s.weight for s in self.scenarios)


#: The documented default mix (see the module docstring).
DEFAULT_MIX = ScenarioMix(
    (
        Scenario(road_class="A", speed=30.0, weight=0.5, label="motorway (A, 30 m/s)"),
        Scenario(road_class="B", speed=20.0, weight=0.3, label="main road (B, 20 m/s)"),
        Scenario(road_class="C", speed=15.0, weight=0.2, label="rural road (C, 15 m/s)"),
    )
)


def scenario_grid(
    road_classes: Sequence[tuple[str, float]],
    speeds: Sequence[tuple[float, float]],
    durations: Sequence[tuple[float, float]],
) -> ScenarioMix:
    """The product of road classes, speeds and daily durations.

    Parameters
    ----------
    road_classes : sequence of (class, weight)
    speeds : sequence of (speed m/s, weight)
    durations : sequence of (daily duration s, weight)
        Each weight list must sum to one; scenario weights are products.

    Examples
    --------
    >>> mix = scenario_grid([("A", 0.6), ("C", 0.4)], [(20.0, 1.0)], [(4 * 3600, 0.5),
    ...                     (8 * 3600, 0.5)])
    >>> len(mix), round(sum(mix.weights), 12)
    (4, 1.0)
    """
    for name, items in (
        ("road_classes", road_classes),
        ("speeds", speeds),
        ("durations", durations),
    ):
        total = sum(w for _, w in items)
        if not items or abs(total - 1.0) > 1e-9 or any(w < 0 for _, w in items):
            raise InvalidInputError(
                f"{name}: expected weights >= 0 summing to 1, got {[w for _, w in items]}",
                field=name,
            )
    return ScenarioMix(
        tuple(
            Scenario(road_class=c, speed=v, daily_duration=t, weight=wc * wv * wt)
            for c, wc in road_classes
            for v, wv in speeds
            for t, wt in durations
        )
    )
