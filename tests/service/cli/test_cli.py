from service.cli.main import main


def test_evaluate_prints_peaks_and_writes_plot(tmp_path, capsys):
    png = tmp_path / "t.png"
    assert main(["evaluate", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "1.3900" in out and "3.9800" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_evaluate_with_a_changed_design(capsys):
    assert main(["evaluate", "--set", "spring_stiffness=45000", "--plot", ""]) == 0
    assert "@ 4 Hz" in capsys.readouterr().out


def test_infeasible_design_is_a_clean_error(capsys):
    assert main(["evaluate", "--set", "spring_stiffness=20000", "--plot", ""]) == 2
    assert "snaps through" in capsys.readouterr().err


def test_study_runs_on_defaults(tmp_path, capsys):
    from pathlib import Path

    readme = tmp_path / "fidelity.md"  # the page with the study's generated tables
    original = (Path(__file__).resolve().parents[3] / "docs" / "fidelity.md").read_text()
    stale = original.replace("| k | -1.925 |", "| k | -9.999 |")
    readme.write_text(stale)
    assert main(["study", "--output-dir", str(tmp_path), "--markdown", str(readme)]) == 0
    out = capsys.readouterr().out
    assert "study-calibrated" in out and "+21.92 dB" in out
    assert "== Methods" in out and "== Ride comfort" in out and "NLP A(8)" in out
    assert "== Directional checks" in out
    assert (tmp_path / "study_baseline.png").exists()
    assert (tmp_path / "study_methods.png").exists()
    assert "changed: directional" in out and "-9.999" not in readme.read_text()


def test_optimise_writes_json(tmp_path, capsys):
    import json

    out = tmp_path / "r.json"
    assert (
        main(
            [
                "optimise",
                "--free",
                "spring_stiffness,theta_deg",
                "--starts",
                "2",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    body = json.loads(out.read_text())
    assert body["status"] == "optimal" and set(body["design"]) >= {"spring_stiffness"}
    assert "optimal" in capsys.readouterr().out


def test_optimise_comfort_objective(capsys):
    assert main(["optimise", "--objective", "a8", "--road-class", "D", "--starts", "2"]) == 0
    assert "A(8) for 8 h" in capsys.readouterr().out


def test_optimise_infeasible_exit_code(capsys):
    assert main(["optimise", "--bound", "spring_stiffness", "9e4", "3e4"]) == 1
    assert "bound:spring_stiffness" in capsys.readouterr().out


def test_simulate_prints_metrics_and_writes_plot(tmp_path, capsys):
    png = tmp_path / "h.png"
    assert main(["simulate", "--duration", "10", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "head a_w" in out and "A(8)" in out
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_calibrate_prints_the_fit_to_commit(monkeypatch, capsys):
    # the command's wiring; the calibration itself is re-run in test_presets
    import numpy as np

    import optim.physics.calibrate
    from optim.physics.presets import STUDY_CALIBRATED_FIT

    def fake(preset, **kw):
        return optim.physics.calibrate.IdentificationResult(
            success=True,
            values=dict(STUDY_CALIBRATED_FIT),
            bounds={},
            residuals=np.zeros(3),
            cost=0.0,
            nfev=1,
            message="stub",
        )

    monkeypatch.setattr(optim.physics.calibrate, "calibrate_to_study", fake)
    assert main(["calibrate", "--starts", "1"]) == 0
    out = capsys.readouterr().out
    assert "STUDY_CALIBRATED_FIT = {" in out and repr(STUDY_CALIBRATED_FIT["k6"]) in out


def test_jobs_submit_offers_every_job_kind_of_the_service(capsys):
    import pytest

    from service.cli.main import build_parser
    from service.operations.registry import JOB_KINDS

    parser = build_parser()
    assert {"robust", "pareto", "sweep"} <= set(JOB_KINDS)
    for kind in JOB_KINDS:
        assert parser.parse_args(["jobs", "submit", kind]).kind == kind
    with pytest.raises(SystemExit):
        parser.parse_args(["jobs", "submit", "no-such-kind"])
    err = capsys.readouterr().err
    assert "'no-such-kind' is not one of" in err and "robust" in err


def test_evaluate_plot_draws_the_reference_it_prints(tmp_path, capsys):
    # --reference floor: the figure's axis and title are of Z6, the vehicle floor, as printed
    svg = tmp_path / "t.svg"
    assert main(["evaluate", "--reference", "floor", "--dof", "seat", "--plot", str(svg)]) == 0
    assert "seat / floor transmissibility" in capsys.readouterr().out
    text = svg.read_text()
    assert "|Z_seat / Z_6| [dB]" in text and "vehicle floor" in text and "Z_0" not in text
