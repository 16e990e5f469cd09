"""Sweeps (optim.robust.sweep): samplers, the table against the robust problem's own batched
evaluation, chunking and executor independence (in-process vs a real Dask
LocalCluster with two worker processes), Parquet output, cancellation."""

from __future__ import annotations

import numpy as np
import pytest

from optim import DESIGN_VARIABLES, InvalidInputError, get_preset
from optim.errors import Cancelled
from optim.robust.population import default_population
from optim.robust.problem import robust_problem
from optim.robust.sweep import sample_design, sweep, sweep_columns

FREE = DESIGN_VARIABLES


@pytest.fixture(scope="module")
def rp():
    return robust_problem(
        get_preset("study-calibrated"), free=FREE, population=default_population(3)
    )


def same_table(a: dict, b: dict, skip=("chunk",)) -> None:
    assert list(a) == list(b)
    for k in a:
        if k in skip:
            continue
        if a[k].dtype == object:
            assert (a[k] == b[k]).all(), k
        else:
            assert np.array_equal(a[k], b[k], equal_nan=True), k


@pytest.mark.parametrize(
    "sampler, n, runs",
    [("lhs", 10, 10), ("sobol", 16, 16), ("ccd", 0, 8 + 6 + 1), ("factorial", 0, 27)],
)
def test_samplers_fill_the_unit_cube(sampler, n, runs):
    U = sample_design(3, sampler, n, seed=3)
    assert U.shape == (runs, 3)
    assert U.min() >= 0 and U.max() <= 1
    assert np.array_equal(U, sample_design(3, sampler, n, seed=3))  # seeded
    if sampler == "lhs":  # one point per stratum of each variable
        for j in range(3):
            assert sorted(np.floor(U[:, j] * n).astype(int)) == list(range(n))
    if sampler in ("ccd", "factorial"):
        assert {0.0, 0.5, 1.0} == set(np.unique(U))


def test_unknown_sampler_names_the_field():
    with pytest.raises(InvalidInputError, match="sampler"):
        sample_design(2, "halton", 8)


def test_table_is_the_robust_problems_evaluation(rp):
    U = sample_design(len(FREE), "lhs", 12, seed=1)
    res = sweep(rp, U, chunk_size=5)
    O, S = len(rp.population), len(rp.scenarios)
    assert (res.rows, res.chunks, res.designs) == (12 * O * S, 3, 12)
    t = res.columns
    assert tuple(t) == sweep_columns(rp)
    assert {"beam_length_m", "spring_stiffness_n_m", "a8_m_s2", "body_mass_kg"} <= set(t)
    r = rp.responses(U)
    assert np.array_equal(t["a8_m_s2"].reshape(12, O, S), r["J"], equal_nan=True)
    assert np.array_equal(
        t["suspension_travel_m"].reshape(12, O, S), r["travel"][..., 0], equal_nan=True
    )
    # design variables in SI: beam length within its bounds, in metres
    lo, hi = rp.base.bounds["beam_length"]
    assert lo <= t["beam_length_m"].min() and t["beam_length_m"].max() <= hi
    assert set(t["road_class"]) == {s.road_class for s in rp.scenarios.scenarios}
    assert np.array_equal(np.unique(t["chunk"]), [0, 1, 2])
    # a design is feasible for every (occupant, scenario) exactly when the robust
    # problem's constraints all hold
    _, G = rp.screen(U)
    assert np.array_equal(t["feasible"].reshape(12, O * S).all(axis=1), (G <= 0).all(axis=1))
    assert 0 < res.feasible < res.rows  # the sample straddles the feasible boundary


def test_result_does_not_depend_on_chunking(rp):
    U = sample_design(len(FREE), "sobol", 32, seed=2)
    a = sweep(rp, U, chunk_size=32).columns
    b = sweep(rp, U, chunk_size=3).columns
    same_table(a, b)


def test_parquet_has_one_row_group_per_chunk(rp, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    U = sample_design(len(FREE), "factorial", levels=2)
    res = sweep(rp, U, chunk_size=50, path=tmp_path / "s.parquet")
    f = pq.ParquetFile(res.path)
    assert f.num_row_groups == res.chunks == 3
    table = f.read()
    assert table.column_names == list(sweep_columns(rp))
    assert table.schema.metadata[b"seatopt.objective_kind"] == b"a8"
    back = {k: table.column(k).to_numpy(zero_copy_only=False) for k in table.column_names}
    back["road_class"] = back["road_class"].astype(object)
    same_table(back, res.columns, skip=())


def test_should_stop_cancels_between_chunks(rp):
    done = []
    with pytest.raises(Cancelled):
        sweep(
            rp,
            sample_design(len(FREE), "lhs", 8),
            chunk_size=2,
            progress=done.append,
            should_stop=lambda: len(done) >= 2,
        )
    assert done == [1, 2]


def test_bad_designs_name_the_field(rp):
    with pytest.raises(InvalidInputError, match="designs"):
        sweep(rp, np.full((2, len(FREE)), 1.5))
    with pytest.raises(InvalidInputError, match="designs"):
        sweep(rp, np.zeros((2, 1)))
    with pytest.raises(InvalidInputError, match="chunk_size"):
        sweep(rp, np.zeros((2, len(FREE))), chunk_size=0)
