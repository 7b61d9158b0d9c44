"""The compiled engine with a dynamic (MoorDyn) line: the line exchanged inside the
compiled loop, against the Python path's exchange and against Exudyn.

References: the same compiled engine with its co-simulation (and MoorDyn's exchange) in
Python at every step (``ploughsim.cosimulation.compiled_loop.ENABLED = False``), and
Exudyn, whose towline callback reads the same held force (issue 13's bar,
tests/test_compiled_engine.py). The fast path hands the bridle and tow point to MoorDyn
as compiled code computes them (the Python path from its own load set), so the two agree
to round-off amplified by the plough's dynamics, not bitwise.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_compiled_engine import _assert_histories_agree, _scales
from test_dynamics import assert_energy_balances

import ploughsim
import ploughsim.cosimulation.compiled_loop as compiled_loop
import ploughsim.engine.reduced.plough as reduced_plough
from ploughsim.engine import moordyn_line
from ploughsim.model.trench import TrenchProfile

#: The line's own outputs compared beside issue 13's channels, on their own scale.
LINE_CHANNELS = ("tow_force_vessel", "tow_angle_vessel", "towline_layback")


@pytest.fixture(autouse=True)
def one_thread(monkeypatch):
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")


@pytest.fixture(scope="module")
def scenario():
    return ploughsim.load_scenario("examples/towline_comparison.toml").with_changes(
        {"solver.duration": 10.0, "solver.engine": "compiled"}
    )


@pytest.fixture(scope="module")
def python_path(scenario):
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(compiled_loop, "ENABLED", False)
        return ploughsim.simulate(scenario)


@pytest.fixture(scope="module")
def fast_path(scenario):
    return ploughsim.simulate(scenario)


def _worst(reference, other) -> dict[str, float]:
    """Largest difference of each compared channel over its scale (tests/test_compiled_
    engine.py's scales; the line's channels on their largest magnitude)."""
    scales = _scales(reference)
    for name in LINE_CHANNELS:
        scales[name] = float(np.abs(reference[name].values).max())
    return {
        name: float(np.abs(other[name].values - reference[name].values).max() / scale)
        for name, scale in scales.items()
    }


def test_the_fast_path_takes_the_dynamic_line_run(monkeypatch, scenario):
    """The calm-water dynamic-line run goes through the compiled exchange (MoorDyn called
    from compiled code) and nothing else; with heave it stays on the Python path."""
    calls = []
    exchange = reduced_plough.dynamic_line_steps

    def counted(*arguments):
        calls.append(arguments[16])  # the steps asked for
        return exchange(*arguments)

    monkeypatch.setattr(reduced_plough, "dynamic_line_steps", counted)
    short = scenario.with_changes({"solver.duration": 0.5})
    assert ploughsim.simulate(short).completed
    assert calls and sum(calls) == 45  # 50 steps, of which the 5 recorded are Python's
    calls.clear()
    heaving = short.with_changes({"vessel.heave_amplitude": "0.5 m"})
    assert ploughsim.simulate(heaving).completed
    assert not calls


def test_the_compiled_exchange_equals_the_python_paths_to_round_off(python_path, fast_path):
    """Every compared channel within 1e-9 of its scale of the Python path's.

    Measured over 10 s: at most 9e-12 (skid-arm joint force), tow force 4e-13. The bar
    catches an exchange missed, made twice or made with the force of the wrong step: the
    tow force changes from one step to the next by 5e-6 of its scale (median; up to 6e-3
    in the first seconds), so one step of lag is thousands of times the bar.
    """
    assert fast_path.termination == python_path.termination == "completed"
    worst = _worst(python_path.data, fast_path.data)
    assert max(worst.values()) <= 1e-9, worst
    assert (
        abs(
            fast_path.summary()["energy_balance_error"]
            - python_path.summary()["energy_balance_error"]
        )
        <= 1e-12
    )
    assert_energy_balances(fast_path.data)


def test_the_compiled_exchange_matches_exudyn(scenario, fast_path):
    """Issue 13's bar (0.5 % of scale at every recorded time, means within 0.1 %) against
    the reference engine with the same line."""
    exudyn = ploughsim.simulate(scenario.with_changes({"solver.engine": "exudyn"}))
    _assert_histories_agree({"exudyn": exudyn, "compiled": fast_path})


def test_states_handed_back_to_python_are_exchanged_once(monkeypatch, scenario, fast_path):
    """A trench buffer of 64 stations fills, and is emptied by Python, several times in
    the run: each time the compiled loop hands the state back before the line moves, and
    the run is the one with the large buffer (measured: bitwise; a second exchange at
    those states would move the line a step ahead). The same, within 1e-9 of scale
    (measured 5e-12), without MoorDyn's C library: the exchange from Python between
    single compiled steps."""
    defaults = TrenchProfile.__init__.__defaults__
    monkeypatch.setattr(TrenchProfile.__init__, "__defaults__", (64, *defaults[1:]))
    handed = []
    steps = reduced_plough.dynamic_line_steps

    def counted(*arguments):
        result = steps(*arguments)
        handed.append(result[1] == reduced_plough.PYTHON_STATE)
        return result

    monkeypatch.setattr(reduced_plough, "dynamic_line_steps", counted)
    small = ploughsim.simulate(scenario)
    assert sum(handed) >= 3
    assert max(_worst(fast_path.data, small.data).values()) <= 1e-9
    monkeypatch.setattr(reduced_plough, "moordyn_c_step", lambda: None)
    from_python = ploughsim.simulate(scenario)
    assert max(_worst(fast_path.data, from_python.data).values()) <= 1e-9


def test_moordyn_c_step_is_the_python_modules_library():
    """The C entry point found is the library the Python module's systems live in: a step
    through it gives the Python wrapper's forces bitwise, from the same state."""
    step = moordyn_line.moordyn_c_step()
    assert step is not None
    lines = [moordyn_line.DynamicTowline(250.0, 0.076, 28.0, 250e6, segments=10) for _ in range(2)]
    ends = ([0.0, 0.0, 1.0], [240.0, 0.0, 58.0])
    velocity = np.array([0.1, 0.0, 0.02])
    try:
        for line in lines:
            line.initialise(ends[1], ends[0])
        through_python = lines[0].step(0.0, 0.01, ends[1], velocity, ends[0], velocity)
        x = np.array([*ends[0], *ends[1]]) - [0, 0, lines[1].water_depth] * 2
        v = np.concatenate([velocity, velocity])
        forces, times = np.zeros(6), np.array([0.0, 0.01])
        status = step(
            lines[1].system_address(),
            x.ctypes.data,
            v.ctypes.data,
            forces.ctypes.data,
            times[:1].ctypes.data,
            times[1:].ctypes.data,
        )
        assert status == 0
        np.testing.assert_array_equal(forces[:3], through_python)
        np.testing.assert_array_equal(forces[3:], lines[0].force_on_vessel)
    finally:
        for line in lines:
            line.close()
