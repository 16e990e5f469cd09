"""optim.doe.measured: measured runs and responses from CSV, Taguchi array columns."""

import numpy as np
import pytest

from optim.doe.designs import orthogonal_array
from optim.doe.measured import array_columns, read_runs
from optim.errors import InvalidInputError


def test_default_responses_are_the_y_columns_else_the_last():
    m = read_runs("a [m],b,y1,Y2\n1,2,3,4\n5,6,7,8\n")
    assert m.factors == ("a", "b") and m.units == ("m", "") and m.responses == ("y1", "Y2")
    assert m.runs.tolist() == [[1, 2], [5, 6]] and m.y.tolist() == [[3, 4], [7, 8]]
    m = read_runs("a,b,strength\n1,2,3\n5,6,7\n")
    assert m.responses == ("strength",) and m.factors == ("a", "b")
    m = read_runs("a,b,strength\n1,2,3\n5,6,7\n", responses=["b"])
    assert m.factors == ("a", "strength") and m.y[:, 0].tolist() == [2, 6]


def test_missing_responses_and_no_factors_are_refused():
    with pytest.raises(InvalidInputError) as err:
        read_runs("a,y\n1,2\n3,4\n", responses=["z"])
    assert err.value.field == "responses" and "['z']" in str(err.value)
    with pytest.raises(InvalidInputError, match="factor columns"):
        read_runs("y\n1\n2\n")


def test_array_columns_follow_the_levels_in_any_labelling():
    A = orthogonal_array("L9")
    values = {"p": [30.0, 10.0, 20.0], "q": [1.0, 2.0, 3.0]}  # p's level 0 is 30
    cols = {"p": 1, "q": 3}
    rows = [[values[n][A[i, cols[n]]] for n in values] for i in range(9)]
    text = "p,q,y\n" + "".join(f"{a},{b},{i}\n" for i, (a, b) in enumerate(rows))
    columns, levels = array_columns("L9", read_runs(text))
    assert columns == [1, 3] and levels == values
    with pytest.raises(InvalidInputError) as err:
        array_columns("L9", read_runs(text.replace("30.0,1.0", "10.0,1.0", 1)))
    assert err.value.field == "p"
    with pytest.raises(InvalidInputError, match="expected 8 runs"):
        array_columns("L8", read_runs(text))
    with pytest.raises(InvalidInputError) as err:
        array_columns("L5", read_runs(text))
    assert err.value.field == "array"
    assert np.asarray(rows).shape == (9, 2)
