"""optim.csvio and optim.comfort.signals: accelerometer records from CSV."""

import numpy as np
import pytest

from optim.comfort.signals import STANDARD_GRAVITY, read_signals, signals_csv
from optim.csvio import read_table, split_header_cell
from optim.errors import InvalidInputError


@pytest.mark.parametrize(
    ("cell", "name", "unit"),
    [
        ("z [m/s^2]", "z", "m/s^2"),
        (' "z (g)" ', "z", "g"),
        ("time", "time", None),
        ("beam length [ m ]", "beam length", "m"),
    ],
)
def test_header_cells_split_name_and_unit(cell, name, unit):
    assert split_header_cell(cell) == (name, unit)


def test_three_axes_in_g_with_a_time_column_in_ms(tmp_path):
    text = (
        "# exported\ntime [ms],x [g],y [G0],Z [m s^-2]\n0,0.1,0,9.8\n2,0.2,0.01,9.7\n\n"
        "4,0.3,0,9.9\n"
    )
    path = tmp_path / "rec.csv"
    path.write_text(text)
    for source in (path, str(path), text, text.encode()):
        sig = read_signals(source)
        assert sig.sample_rate == pytest.approx(500.0, rel=1e-12)
        assert list(sig.channels) == ["x", "y", "z"]
        np.testing.assert_allclose(sig.channels["x"], np.array([0.1, 0.2, 0.3]) * STANDARD_GRAVITY)
        np.testing.assert_array_equal(sig.channels["z"], [9.8, 9.7, 9.9])
        np.testing.assert_allclose(sig.time, [0, 0.002, 0.004])
        assert sig.units == {"x": "g", "y": "G0", "z": "m s^-2"}


def test_units_parameter_and_separators():
    sig = read_signals("z;x\n1;2\n3;4\n", sample_rate=100.0, units="g")
    assert sig.channels["x"].tolist() == [2 * STANDARD_GRAVITY, 4 * STANDARD_GRAVITY]
    sig = read_signals("signal [m/s^2]\tbase_signal [m/s^2]\n1\t2\n3\t4\n", sample_rate=200.0)
    assert sig.samples == 2 and sig.channels["base_signal"].tolist() == [2.0, 4.0]


@pytest.mark.parametrize(
    ("text", "kwargs", "field", "words"),
    [
        ("z [m/s]\n1\n2\n", {"sample_rate": 1.0}, "z", "'m/s'"),
        ("z\n1\n2\n", {"sample_rate": 1.0}, "z", "expected a unit"),
        ("z [g]\n1\n2\n", {"sample_rate": 1.0, "units": "furlong"}, "units", "'furlong'"),
        ("t,z [g]\n0,1\n1,2\n3,3\n4,4\n5,5\n", {}, "t", "line 3 to line 4"),
        ("t,z [g]\n0,1\n1,2\n1,3\n", {}, "t", "increasing"),
        ("t,z [g]\n0,1\n1,2\n2,3\n", {"sample_rate": 2.0}, "sample_rate", "1 Hz"),
        ("z [g]\n1\n2\n", {}, "sample_rate", "neither"),
        ("z [g]\n1\n2\n", {"sample_rate": -1.0}, "sample_rate", "positive"),
        ("z [g]\n1\ninf\n", {"sample_rate": 1.0}, "z", "line 3, got 'inf'"),
        ("z [g],x [g]\n1,2\n1\n", {"sample_rate": 1.0}, "x", "line 3: expected 2 values"),
        ("base_signal [g]\n1\n2\n", {"sample_rate": 1.0}, "base_signal", "signal"),
        ("signal [g],z [g]\n1,1\n2,2\n", {"sample_rate": 1.0}, "signal", "both"),
        ("t,time,z [g]\n0,0,1\n1,1,2\n", {}, "time", "one time column"),
        ("t\n0\n1\n", {}, "csv", "acceleration column"),
        (",z [g]\n1,1\n2,2\n", {"sample_rate": 1.0}, "csv", "column 1"),
    ],
)
def test_bad_records_name_the_column(text, kwargs, field, words):
    with pytest.raises(InvalidInputError) as err:
        read_signals(text, **kwargs)
    assert err.value.field == field
    assert words is None or words in str(err.value), str(err.value)


def test_a_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InvalidInputError, match="readable file"):
        read_signals(tmp_path / "none.csv", sample_rate=1.0)


def test_skipped_lines_keep_the_line_numbers():
    t = read_table("a,b\n1,2\n# note\n\n3,4\n5,6\n")
    assert t.lines.tolist() == [2, 5, 6] and t.line(2) == 6
    with pytest.raises(InvalidInputError, match="line 6"):
        read_table("a,b\n1,2\n# note\n\n3,4\n5,x\n")


def test_written_records_read_back():
    rng = np.random.default_rng(0)
    ch = {"x": rng.normal(0, 1, 1000), "z": 9.8 + rng.normal(0, 1, 1000)}
    sig = read_signals(signals_csv(ch, 250.0, unit="g", digits=17))
    assert sig.sample_rate == pytest.approx(250.0, rel=1e-12)
    for k in ch:
        np.testing.assert_allclose(sig.channels[k], ch[k], rtol=1e-14, atol=1e-14)
    no_time = read_signals(signals_csv(ch, 250.0, time=False), sample_rate=250.0)
    assert no_time.time is None and no_time.samples == 1000


def test_exports_with_a_bom_crlf_and_quotes_read():
    sig = read_signals(b'\xef\xbb\xbf"t [s]","z [g]"\r\n"0","1"\r\n0.002,2\r\n0.004,3\r\n')
    assert sig.sample_rate == pytest.approx(500.0, rel=1e-12)
    np.testing.assert_allclose(sig.channels["z"], np.array([1, 2, 3]) * STANDARD_GRAVITY)
    with pytest.raises(InvalidInputError, match="line 2, got '1,5' \\(decimal commas"):
        read_signals("t [s];z [g]\n0;1,5\n0.002;2\n")
