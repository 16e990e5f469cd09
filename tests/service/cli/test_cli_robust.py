"""seatopt robust and seatopt pareto on small problems."""

from service.cli.main import main


def test_robust_and_pareto_commands(tmp_path, capsys):
    png, js = tmp_path / "robust.png", tmp_path / "robust.json"
    small = [
        "--free",
        "spring_stiffness,theta_deg",
        "--points",
        "2",
        "--scenario",
        "C:15:8:1",
        "--screening",
        "32",
        "--basins",
        "1",
    ]
    assert (
        main(
            [
                "robust",
                *small,
                "--starts",
                "0",
                "--no-taguchi",
                "--generations",
                "3",
                "--pop-size",
                "8",
                "--plot",
                str(png),
                "--json",
                str(js),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "cost of robustness at the nominal occupant" in out and png.stat().st_size > 0
    assert js.stat().st_size > 0
    png2 = tmp_path / "pareto.png"
    assert (
        main(
            [
                "pareto",
                *small,
                "--front-points",
                "2",
                "--generations",
                "3",
                "--pop-size",
                "8",
                "--plot",
                str(png2),
            ]
        )
        == 0
    )
    assert "hypervolume" in capsys.readouterr().out and png2.stat().st_size > 0
    assert main(["robust", "--mass-range", "30", "120"]) == 2
