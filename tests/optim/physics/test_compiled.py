"""The compiled frequency response against the numpy recursion, and its fallback.

References: the numpy tree recursion (:func:`optim.physics.response.ratios_numpy`, the
same :mod:`optim.physics.tree` code the NLP differentiates) and the dense complex
solve (:func:`optim.frequency_response_direct`). The fallback is checked in
fresh interpreters, since it is decided once per process.
"""

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optim import (
    SystemParameters,
    frequency_response,
    frequency_response_direct,
    get_preset,
)
from optim.comfort.ride import ride_comfort
from optim.doe.experiments import evaluate_runs
from optim.physics import compiled, response
from optim.physics.design import TAGUCHI_RUN1
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective, objective_values

pytest.importorskip("numba")
from optim.physics import kernel  # noqa: E402

BASE = get_preset("study-calibrated").parameters
NAMES = SystemParameters.numeric_fields()


def _design(scales, damping_zero, coupling):
    vals = {n: getattr(BASE, n) * s for n, s in zip(NAMES, scales, strict=True)}
    if damping_zero:  # undamped links are allowed (c >= 0)
        vals[damping_zero] = 0.0
    return SystemParameters(**vals, coupling=coupling)


designs = st.builds(
    _design,
    # log-uniform factors 0.1 .. 10 on every parameter of the calibrated preset
    st.lists(st.floats(-1.0, 1.0).map(lambda e: 10.0**e), min_size=23, max_size=23),
    st.sampled_from([None, "c1", "c2c", "c4", "c7"]),
    st.sampled_from(["series", "parallel"]),
)


def _numpy(batch, f):
    """The numpy tree recursion, the reference."""
    return response.ratios_numpy(response.parameter_matrix(batch), f, batch[0].coupling)


def _relative(a, b):
    return np.max(np.abs(a - b) / np.abs(b))


def test_parameter_order_is_the_models():
    assert kernel.PARAMETERS == NAMES


@settings(max_examples=60, deadline=None)
@given(
    batch=st.lists(designs, min_size=1, max_size=6),
    freqs=st.lists(st.floats(0.0, 200.0), min_size=1, max_size=40),
    coupling=st.sampled_from(["series", "parallel"]),
)
def test_compiled_equals_numpy_recursion(batch, freqs, coupling):
    batch = [p.replace(coupling=coupling) for p in batch]
    f = np.array(freqs)
    road = compiled.ratios(response.parameter_matrix(batch), 2 * np.pi * f, coupling)
    assert road is not None and road.shape == (len(batch), 7, f.size)
    assert _relative(road, _numpy(batch, f)) <= 1e-12
    # the floor reference of the public result, against numpy's
    with compiled.disabled():
        ref = frequency_response(batch, f)
    assert _relative(frequency_response(batch, f).floor, ref.floor) <= 1e-12


@pytest.mark.parametrize("coupling", ["series", "parallel"])
def test_parallel_kernel_equals_numpy_and_dense_solve(coupling):
    # enough points for the parallel kernel, a frequency count that leaves a
    # partial block, and designs that differ in every parameter
    rng = np.random.default_rng(3)
    batch = [_design(10.0 ** rng.uniform(-0.5, 0.5, 23), None, coupling) for _ in range(60)]
    f = np.concatenate([[0.0], np.geomspace(0.05, 80.0, 2 * kernel.BLOCK + 37)])
    assert len(batch) * f.size >= compiled.PARALLEL_POINTS
    fr = frequency_response(batch, f)
    assert _relative(fr.road, _numpy(batch, f)) <= 1e-12
    dense = frequency_response_direct(batch[:5], f)
    assert _relative(fr.road[:5], dense.road) <= 1e-10
    assert _relative(fr.floor[:5], dense.floor) <= 1e-10
    # static limit: every DOF moves with the road
    np.testing.assert_allclose(fr.road[:, :, 0], 1.0, rtol=0, atol=1e-12)


def test_parameter_arrays_take_the_same_path():
    # response_arrays (the optimisers' screening) against frequency_response
    rng = np.random.default_rng(11)
    batch = [_design(10.0 ** rng.uniform(-0.5, 0.5, 23), None, "series") for _ in range(40)]
    f = np.geomspace(0.1, 50.0, 600)
    P = {n: np.array([getattr(p, n) for p in batch]) for n in NAMES}
    P["m5"] = float(batch[0].m5)  # a shared value broadcasts
    batch = [p.replace(m5=batch[0].m5) for p in batch]
    z = response.response_arrays(P, f, "series")
    np.testing.assert_array_equal(z, frequency_response(batch, f).road)
    with compiled.disabled():
        assert _relative(response.response_arrays(P, f, "series"), z) <= 1e-12


def test_one_floor_ratio_equals_the_floor_row():
    f = np.geomspace(0.1, 50.0, 50)
    batch = [BASE, BASE.replace(k1=2 * BASE.k1)]
    dense = frequency_response_direct(batch, f)
    for dof in ("seat", "head", "wheel"):
        one = frequency_response(batch, f).complex(dof, "floor")  # .floor not yet read
        row = frequency_response(batch, f).floor[:, response.dof_index(dof)]
        np.testing.assert_array_equal(one, row)
        assert _relative(one, dense.complex(dof, "floor")) <= 1e-10


def test_absurd_frequencies_go_to_numpy():
    # the kernel's unscaled division could overflow above 1e70 rad/s
    P = response.parameter_matrix([BASE])
    assert compiled.ratios(P, np.array([1.0, 1e69]), "series") is not None
    assert compiled.ratios(P, np.array([1.0, 1e71]), "series") is None
    fr = frequency_response(BASE, [1.0, 1e71 / (2 * np.pi)])
    with compiled.disabled():
        np.testing.assert_array_equal(fr.road, frequency_response(BASE, fr.frequencies).road)


def test_serial_and_parallel_kernels_agree_bit_for_bit():
    rng = np.random.default_rng(5)
    P = response.parameter_matrix(
        [_design(10.0 ** rng.uniform(-1, 1, 23), None, "series") for _ in range(7)]
    )
    w = 2 * np.pi * np.geomspace(0.1, 50.0, 3 * kernel.BLOCK + 1)
    out = [np.empty((7, 7, w.size), complex) for _ in range(2)]
    kernel.ratios_serial(P, w, True, out[0])
    kernel.ratios_parallel(P, w, True, out[1])
    np.testing.assert_array_equal(out[0], out[1])


def test_concurrent_callers_get_their_own_results():
    # the service calls from worker threads; only one may hold numba's pool
    rng = np.random.default_rng(9)
    batches = [
        [_design(10.0 ** rng.uniform(-0.5, 0.5, 23), None, "series") for _ in range(50)]
        for _ in range(4)
    ]
    f = np.geomspace(0.1, 50.0, 500)
    refs = [_numpy(b, f) for b in batches]
    errors = [None] * 4

    def work(i):
        errors[i] = max(
            _relative(frequency_response(batches[i], f).road, refs[i]) for _ in range(3)
        )

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert max(errors) <= 1e-12


def test_consumers_go_through_the_compiled_path(monkeypatch, calibrated):
    calls = []
    real = compiled.ratios

    def counting(P, w, coupling):
        calls.append(P.shape[0] * w.shape[0])
        return real(P, w, coupling)

    monkeypatch.setattr(compiled, "ratios", counting)
    pb = DesignProblem(preset=calibrated, objective=Objective(kind="band_peak"))
    f, _ = pb.evaluate(np.full((3, 7), 0.5))  # GA and NLP screening
    assert calls and np.all(f < 10)
    n = len(calls)
    objective_values([TAGUCHI_RUN1.parameters(calibrated)], Objective(kind="weighted_rms"))
    assert len(calls) == n + 1
    k = TAGUCHI_RUN1.spring_stiffness
    y, _ = evaluate_runs(
        ["spring_stiffness"],
        np.array([[0.95 * k], [1.05 * k]]),
        calibrated,
        Objective(),
        TAGUCHI_RUN1,
    )
    assert len(calls) == n + 2 and np.all(np.isfinite(y))
    ride_comfort(TAGUCHI_RUN1.parameters(calibrated))
    assert len(calls) == n + 3 and calls[-1] == 4000


_PROBE = r"""
import json, sys, warnings
if sys.argv[1] == "no-numba":
    sys.modules["numba"] = None  # import numba now raises ImportError
import numpy as np
from optim.physics import compiled
from optim import frequency_response, frequency_response_direct, get_preset
if sys.argv[1] == "broken":
    from optim.physics import kernel
    def broken(*args):
        raise RuntimeError("simulated compilation failure")
    kernel.ratios_serial = kernel.ratios_parallel = broken
p = get_preset("study-calibrated").parameters
f = np.geomspace(0.1, 50.0, 300)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    a = frequency_response([p, p.replace(k1=2 * p.k1)], f)
    b = frequency_response(p, f)
ref = frequency_response_direct([p, p.replace(k1=2 * p.k1)], f)
print(json.dumps({
    "available": compiled.available(),
    "warnings": [str(w.message) for w in caught if w.category.__name__ == "SeatoptWarning"],
    "error": float(np.max(np.abs(a.road - ref.road) / np.abs(ref.road))),
    "floor": float(np.max(np.abs(a.floor - ref.floor) / np.abs(ref.floor))),
    "single": float(np.max(np.abs(b.road - a.road[0]))),
}))
"""


def _probe(mode, **env):
    run = subprocess.run(
        [sys.executable, "-c", _PROBE, mode],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        check=True,
        timeout=300,
    )
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "mode, env, warns",
    [
        ("no-numba", {}, True),
        ("broken", {}, True),
        ("default", {"SEATOPT_COMPILED": "0"}, False),
        ("default", {"SEATOPT_COMPILED": "1"}, False),
    ],
)
def test_fallback_is_numpy_with_one_warning(mode, env, warns):
    out = _probe(mode, **env)
    assert out["available"] is (mode == "default" and env["SEATOPT_COMPILED"] == "1")
    assert len(out["warnings"]) == (1 if warns else 0)
    if warns:
        assert "using numpy" in out["warnings"][0]
    assert out["error"] <= 1e-10 and out["floor"] <= 1e-10
    assert out["single"] == 0.0


_FORK = r"""
import os, sys
import numpy as np
from optim.physics import compiled
from optim import frequency_response, get_preset
p = get_preset("study-calibrated").parameters
batch = [p.replace(k1=p.k1 * (1 + i / 100)) for i in range(50)]
f = np.geomspace(0.1, 50.0, 500)
ref = frequency_response(batch, f).road  # the parallel kernel, before the fork
pid = os.fork()
if pid == 0:
    ok = np.array_equal(frequency_response(batch, f).road, ref)
    os._exit(0 if ok and compiled.available() else 3)
_, status = os.waitpid(pid, 0)
sys.exit(os.waitstatus_to_exitcode(status))
"""


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_parallel_kernel_survives_fork():
    # a process pool forked after the parallel kernel ran (GNU OpenMP aborts)
    run = subprocess.run([sys.executable, "-c", _FORK], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
