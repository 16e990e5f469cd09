"""The figures read as they should: units on every axis, every plotted method and marker in the
legend, feasible and infeasible designs drawn differently, peak labels apart (inspected on the
matplotlib objects, after layout)."""

import re
from types import SimpleNamespace

import numpy as np
import pytest

from optim.physics.design import TAGUCHI_RUN1, Design
from optim.physics.presets import get_preset
from optim.problem.constraints import ConstraintSettings, evaluate_constraints
from optim.reports.plotting import (
    OBJECTIVE_LABELS,
    head_acceleration_figure,
    objective_label,
    pareto_figure,
    robust_comparison_figure,
    transmissibility_figure,
)
from optim.reports.study import methods_figure

#: A unit in brackets at the end of a label ("[Hz]", "[m/s$^2$]", "[-]").
UNIT = re.compile(r"\[[^\[\]]+\]$")

RUN1 = TAGUCHI_RUN1.as_dict()
#: The RSM-QP design of ``seatopt study`` (violates the wall clearance and cushion compression).
RSM_QP = {**RUN1, "beam_length": 0.0117, "vertical_length": 0.002544, "horizontal_length": 0.0065}
#: The constrained band-peak NLP optimum of ``seatopt study`` (feasible; on the bounds).
NLP_BAND = {
    "beam_length": 0.004,
    "vertical_length": 0.00744,
    "horizontal_length": 0.0022,
    "wall_thickness": 0.002,
    "bar_length": 0.04,
    "spring_stiffness": 1.2e5,
    "theta_deg": 140.0,
}
DESIGNS = {
    "baseline (run 1)": RUN1,
    "RSM-QP": RSM_QP,
    "Taguchi predicted optimum": RSM_QP,  # the same design: its curve lies on RSM-QP's
    "NLP band peak, constr.": NLP_BAND,
}


def legend_texts(ax):
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


def assert_units(fig):
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert UNIT.search(label), f"no unit in {label!r}"


def feasible(design):
    rows = evaluate_constraints(
        Design(**design), get_preset("study-calibrated"), ConstraintSettings()
    )
    return all(r.satisfied for r in rows)


@pytest.fixture(scope="module")
def methods():
    return methods_figure(DESIGNS)


def test_the_fixture_designs_are_what_they_say():
    assert feasible(RUN1) and feasible(NLP_BAND) and not feasible(RSM_QP)


def test_methods_legend_has_one_entry_per_method(methods):
    (ax,) = methods.axes
    texts = legend_texts(ax)
    for m in DESIGNS:
        assert sum(t == m or t.startswith(f"{m} (") for t in texts) == 1, m
    assert "Taguchi predicted optimum (on RSM-QP's curve)" in texts
    assert any(t.startswith("4 Hz") for t in texts)
    assert_units(methods)


def test_methods_feasible_and_infeasible_designs_look_different(methods):
    (ax,) = methods.axes
    curves = {
        ln.get_label().split(" (on ")[0]: ln for ln in ax.get_lines() if np.size(ln.get_xdata()) > 2
    }
    assert curves["baseline (run 1)"].get_linestyle() == "-"
    assert curves["NLP band peak, constr."].get_linestyle() == "-"
    assert curves["RSM-QP"].get_linestyle() == "--"
    assert curves["Taguchi predicted optimum"].get_linestyle() == "--"
    # the band-peak markers: filled for a feasible design, open (white) for an infeasible one
    peaks = [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) == 1 and ln.get_marker() == "o"]
    assert len(peaks) == len(DESIGNS)
    faces = {str(ln.get_markerfacecolor()) for ln in peaks}
    assert "white" in faces and len(faces) == len(DESIGNS) - 1
    texts = legend_texts(ax)
    assert any(t.startswith("feasible") for t in texts)
    assert any(t.startswith("infeasible") for t in texts)


def test_methods_feasibility_passed_in_overrides_the_evaluation():
    fig = methods_figure({"baseline (run 1)": RUN1}, feasible={"baseline (run 1)": False})
    (line,) = [ln for ln in fig.axes[0].get_lines() if np.size(ln.get_xdata()) > 2]
    assert line.get_linestyle() == "--"


def test_coinciding_methods_are_both_visible(methods):
    (ax,) = methods.axes
    lw = {ln.get_label(): ln.get_linewidth() for ln in ax.get_lines()}
    under, over = lw["RSM-QP"], lw["Taguchi predicted optimum (on RSM-QP's curve)"]
    assert under > over + 2  # the lower one shows as a band either side of the upper
    assert lw["baseline (run 1)"] == pytest.approx(over)  # lone curves keep the normal width


def test_peak_labels_do_not_overlap_after_layout(calibrated, literature):
    # The study's baseline figure: two presets whose peaks near 1.1 and 1.4 Hz sit close.
    curves = {
        "literature": TAGUCHI_RUN1.parameters(literature),
        "study-calibrated": TAGUCHI_RUN1.parameters(calibrated),
    }
    fig = transmissibility_figure(curves)
    (ax,) = fig.axes
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(r) for t in ax.texts]
    assert len(boxes) == 3  # 1.08 Hz (literature), 1.39 and 3.98 Hz (calibrated)
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b), (a, b)
    frame = ax.get_window_extent(r)
    for b in boxes:
        assert frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1
    texts = legend_texts(ax)
    assert texts[:2] == list(curves) and "local maximum (Hz, dB)" in texts
    assert_units(fig)


def test_a_peak_label_near_the_right_edge_stays_inside_the_axes(calibrated):
    # seat / floor of run 1 peaks at 16.8 Hz, near the band's 20 Hz end
    fig = transmissibility_figure(
        {"run 1": TAGUCHI_RUN1.parameters(calibrated)},
        dof="seat",
        reference="floor",
        band_hz=(0.5, 20.0),
    )
    (ax,) = fig.axes
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    assert any(t.get_text().startswith("16.8") for t in ax.texts)
    frame = ax.get_window_extent(r)
    for t in ax.texts:
        b = t.get_window_extent(r)
        assert frame.x0 <= b.x0 and b.x1 <= frame.x1, t.get_text()
    assert ax.get_ylabel() == "|Z_seat / Z_6| [dB]"


def test_labels_of_nearly_equal_peaks_are_moved_apart(calibrated):
    # Two designs 2 % apart in spring stiffness: their peaks (and labels, where first placed)
    # nearly coincide; after layout no two labels overlap.
    stiffer = Design(**{**RUN1, "spring_stiffness": RUN1["spring_stiffness"] * 1.02})
    curves = {
        "run 1": TAGUCHI_RUN1.parameters(calibrated),
        "stiffer": stiffer.parameters(calibrated),
    }
    fig = transmissibility_figure(curves)
    (ax,) = fig.axes
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(r) for t in ax.texts]
    assert len(boxes) == 4
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b), (a, b)


def test_head_acceleration_axes_carry_units():
    t = np.linspace(0, 5, 2001)
    fig = head_acceleration_figure(t, np.sin(2 * np.pi * 4 * t), 400.0)
    assert_units(fig)
    assert fig.axes[0].get_ylabel() == "acceleration [m/s$^2$]"


def test_every_objective_label_has_its_unit():
    for kind in OBJECTIVE_LABELS:
        assert UNIT.search(objective_label(kind, ", worst")), kind
    assert objective_label("a8", ", worst over scenarios") == "A(8), worst over scenarios [m/s$^2$]"
    assert objective_label("vdv").endswith("[m/s$^{1.75}$]")


def robust_stub():
    """What robust_comparison_figure reads of a RobustComparison: three occupants, two scenarios;
    the nominal design is infeasible for the 80 kg one and cannot carry the 110 kg one."""
    masses = [50.0, 80.0, 110.0]
    objective = np.array([[1.0, 1.2], [0.8, 0.9], [np.nan, np.nan]])
    travel = np.full((3, 2, 1), 0.012)
    nominal = SimpleNamespace(
        body_masses=masses, objective=objective, travel=travel, feasible=[True, False, False]
    )
    robust = SimpleNamespace(
        body_masses=masses, objective=objective[[0, 1, 1]] + 0.3, travel=travel, feasible=[True] * 3
    )
    problem = SimpleNamespace(
        active_scenarios=[0, 1],
        travel=SimpleNamespace(suspension_stroke=0.03, sigmas=3.0),
        population=SimpleNamespace(reference=lambda preset: 80.9),
        base=SimpleNamespace(preset=None, objective=SimpleNamespace(kind="a8")),
    )
    return SimpleNamespace(
        problem=problem,
        nominal_assessment=nominal,
        robust_assessment=robust,
        robust=SimpleNamespace(objective_name="worst A(8)"),
    )


def test_robust_figure_has_units_and_explains_its_markers():
    fig = robust_comparison_figure(robust_stub())
    assert_units(fig)
    assert fig.axes[0].get_ylabel() == "A(8), worst over scenarios [m/s$^2$]"
    (legend,) = fig.legends  # one, below both panels
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts[:3] == ["nominal optimum", "robust optimum", "half stroke"]
    assert "infeasible for that occupant" in texts
    assert "preset's occupant (80.9 kg)" in texts
    assert "no point: cannot carry them (snap-through)" in texts
    for ax in fig.axes:
        assert ax.get_legend() is None
        crosses = [
            ln for ln in ax.get_lines() if ln.get_marker() == "x" and np.size(ln.get_xdata())
        ]
        assert [list(ln.get_xdata()) for ln in crosses] == [[80.0]]  # not the 110 kg NaN row


def test_pareto_figure_axes_carry_units():
    F = np.array([[1.0, 0.010], [1.2, 0.008]])
    fig = pareto_figure(
        {"epsilon-constraint NLP": F, "NSGA-II": F + 0.01},
        reference=(1.3, 0.011),
        xlabel=f"worst {objective_label('a8')}",
    )
    assert_units(fig)
    assert legend_texts(fig.axes[0]) == [
        "epsilon-constraint NLP",
        "NSGA-II",
        "hypervolume reference point",
    ]
