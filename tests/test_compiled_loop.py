"""The fast path (co-simulation compiled between recorded instants) against the Python path.

References: the same compiled engine with its co-simulation in Python at every step
(``ploughsim.cosimulation.compiled_loop.ENABLED = False``, today's path), and Exudyn.
The fast path does the same arithmetic as the Python path in another place, so their
recorded channels agree to round-off; Exudyn agrees within issue 13's bar.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from test_compiled_engine import SANDWAVES, _assert_histories_agree
from test_dynamics import assert_energy_balances

import ploughsim
import ploughsim.cosimulation.compiled_loop as compiled_loop
import ploughsim.cosimulation.divergence as divergence
from ploughsim.interruption import StopRequest


@pytest.fixture(autouse=True)
def one_thread(monkeypatch):
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")


def _runs(scenario, monkeypatch):
    """The Python path's and the fast path's results of a compiled-engine run."""
    scenario = scenario.with_changes({"solver.engine": "compiled"})
    runs = {}
    for fast in (False, True):
        monkeypatch.setattr(compiled_loop, "ENABLED", fast)
        runs["fast" if fast else "python"] = ploughsim.simulate(scenario)
    return runs


def _assert_same_to_round_off(python, fast):
    """Every recorded channel and coordinate within 1e-9 of its scale (largest magnitude).

    Measured on sandwaves (20 s, with and without a 1 m heave): every channel bitwise
    equal but the tow forces and angles (2.0e-16 and 2.4e-16 of scale: the compiled row
    takes the tension's norm and angle from the compiled towline law, the Python path from
    numpy's) and the shoe pitch (2.6e-16: numpy's arctan2 against math.atan2), the towline
    work included (the rows read the works the compiled audit integrated, bitwise as the
    Python audit). The energies are compared on the scale of the
    towline work: the damping dissipation of a steady tow is round-off (1e-16 J), and the
    energy balance error a difference of works (it is 3e-12 of its own scale). The bar
    catches a trench station or an audit step missed (the trench's length; 1e-4 of scale
    per step of the works) and the line's damping left out of the audit on the sandwaves.
    """
    a, b = python.data, fast.data
    assert python.termination == fast.termination
    assert set(a.variables) == set(b.variables)
    energy_scale = float(np.abs(a.energy_towline_work.values).max())
    for name in a.variables:
        x, y = a[name].values, b[name].values
        assert x.shape == y.shape, name
        if x.dtype.kind not in "fc" or x.size == 0:
            assert np.array_equal(x, y), name
            continue
        scale = energy_scale if name.startswith("energy_") else np.nanmax(np.abs(x))
        assert np.array_equal(np.isnan(x), np.isnan(y)), name
        assert np.nanmax(np.abs(x - y)) <= 1e-9 * max(scale, 1e-300), name


def test_flat_sand_fast_path_equals_the_python_path_and_matches_exudyn(monkeypatch):
    scenario = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {"solver.duration": 10.0}
    )
    runs = _runs(scenario, monkeypatch)
    _assert_same_to_round_off(runs["python"], runs["fast"])
    # the trench: one station per step ahead, the same stations
    trench = runs["fast"].data.trench_floor_elevation
    assert trench.size >= 0.9 * 10.0 / 0.01
    np.testing.assert_array_equal(trench.values, runs["python"].data.trench_floor_elevation)
    assert_energy_balances(runs["fast"].data)
    exudyn = ploughsim.simulate(scenario.with_changes({"solver.engine": "exudyn"}))
    _assert_histories_agree({"exudyn": exudyn, "compiled": runs["fast"]})


def test_sandwave_fast_path_equals_the_python_path_and_matches_exudyn(monkeypatch):
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {"seabed.sandwaves": SANDWAVES, "solver.duration": 20.0}
    )
    runs = _runs(scenario, monkeypatch)
    _assert_same_to_round_off(runs["python"], runs["fast"])
    assert_energy_balances(runs["fast"].data)
    # the bar of tests/test_compiled_engine.py against the reference engine
    monkeypatch.setattr(compiled_loop, "ENABLED", True)
    exudyn = ploughsim.simulate(scenario.with_changes({"solver.engine": "exudyn"}))
    _assert_histories_agree({"exudyn": exudyn, "compiled": runs["fast"]})


def test_heave_on_the_fast_path_equals_the_python_path(monkeypatch):
    """A regular heave (1 m, 6 s) of the tow point, moved in compiled code with the law
    the Python vessel calls (ploughsim.laws.vessel): the rows equal the Python path's to
    round-off (measured: 2.4e-16 of scale at most, as without heave)."""
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {
            "seabed.sandwaves": SANDWAVES,
            "solver.duration": 20.0,
            "vessel.heave_amplitude": "1 m",
            "vessel.heave_period": "6 s",
        }
    )
    runs = _runs(scenario, monkeypatch)
    _assert_same_to_round_off(runs["python"], runs["fast"])
    heave = runs["fast"].data.vessel_position.values[:, 2] - 65.0
    assert heave.max() == pytest.approx(1.0, abs=1e-3)  # the heave is in the rows
    assert_energy_balances(runs["fast"].data)


def test_a_bollard_limited_vessel_on_the_fast_path_follows_the_python_path(monkeypatch):
    """The vessel's bollard pull (1100 kN) below the sandwaves' peak tow force: it slows,
    speeds up again and reaches the limit anew after 48 s (a second episode, an event the
    fast path hands to Python). Same events at the same times; the channels within 1e-3
    of their scale. Measured spread: 6e-5 of scale on the vessel speed and share speed,
    1e-6 on the tow force and pull, 2e-7 on the positions. It is the model's own
    sensitivity, not a difference of law: at the limit the pull equals the bollard pull
    to round-off, so whether a step's speed is integrated exactly or explicitly
    (ploughsim.vessel.bollard_pull) flips with the last bit of the tension, which the two
    paths compute in different order (2e-16 apart, see above); each flip moves the speed
    by about (h/tau)^2 (V0 - V). The bar still catches a wrong drive (the speed 10 %
    below the set speed is 1e-1 of scale) or a pull taken a step late."""
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {
            "seabed.sandwaves": SANDWAVES,
            "solver.duration": 60.0,
            "vessel.bollard_pull": "1100 kN",
            "vessel.speed_response_time": "5 s",
        }
    )
    runs = _runs(scenario, monkeypatch)
    python, fast = runs["python"], runs["fast"]
    assert fast.termination == python.termination == "completed"
    events = [json.loads(run.data.attrs["events"]) for run in (python, fast)]
    kinds_and_times = [[(e["kind"], e["time"]) for e in run] for run in events]
    assert kinds_and_times[0] == kinds_and_times[1]
    assert ("bollard_pull_limit", 48.0) in kinds_and_times[1]
    speed = fast.data.vessel_speed.values
    assert speed.min() < 0.97 * float(fast.data.vessel_set_speed[0])  # it does slow
    for name in ("vessel_speed", "vessel_position", "vessel_pull", "tow_force", "speed",
                 "position", "share_depth", "pitch", "energy_towline_work"):  # fmt: skip
        x, y = python.data[name].values, fast.data[name].values
        assert np.abs(x - y).max() <= 1e-3 * np.abs(x).max(), name


def test_a_divergence_between_recorded_instants_stops_the_run_with_its_reason(monkeypatch):
    """The overturn limit lowered to between the pitches recorded at 2.0 and 2.1 s on the
    sandwaves: the run stops at a step between two rows (2.05 s), with the Python path's
    message and its last row kept, on both paths."""
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {"seabed.sandwaves": SANDWAVES, "solver.duration": 4.0, "solver.engine": "compiled"}
    )
    undisturbed = ploughsim.simulate(scenario).data
    pitch = np.abs(undisturbed.pitch.values)  # degrees, rising over the first seconds
    index = int(np.argmin(np.abs(undisturbed.time.values - 2.0)))
    assert pitch[index + 1] > pitch[index]
    limit = math.radians(0.5 * (pitch[index] + pitch[index + 1]))
    monkeypatch.setattr(divergence, "OVERTURN_ANGLE", limit)
    monkeypatch.setattr(compiled_loop, "OVERTURN_ANGLE", limit)
    runs = _runs(scenario, monkeypatch)
    fast = runs["fast"]
    assert fast.termination.startswith("diverged: plough overturning")
    assert fast.termination.endswith("at t = 2.050 s")
    assert float(fast.data.time[-1]) == pytest.approx(2.05)
    _assert_same_to_round_off(runs["python"], fast)


@pytest.mark.parametrize(
    ("deck", "changes", "applies"),
    [
        ("examples/flat_sand.toml", {}, True),
        ("examples/flat_sand.toml", {"towline.kind": "rigid"}, True),
        ("examples/flat_sand.toml", {"solver.engine": "exudyn"}, False),
        ("examples/route_following.toml", {}, False),  # a steering controller
        ("examples/sea_state_tow.toml", {}, False),  # a motion series, a dynamic line
        ("examples/flat_sand.toml", {"vessel.heave_amplitude": "1 m"}, True),
        ("examples/flat_sand.toml", {"vessel.bollard_pull": "1000 kN"}, True),
    ],
)
def test_the_fast_path_takes_only_the_runs_it_covers(monkeypatch, deck, changes, applies):
    taken = []
    run = compiled_loop.run_compiled_loop

    def counted(engine, recorder):
        taken.append(True)
        return run(engine, recorder)

    monkeypatch.setattr("ploughsim.simulation.run_compiled_loop", counted)
    scenario = ploughsim.load_scenario(deck).with_changes(
        {"solver.engine": "compiled", "solver.duration": 0.5, **changes}
    )
    assert ploughsim.simulate(scenario).completed
    assert bool(taken) is applies


@pytest.mark.parametrize(
    ("height", "duration", "ending", "event_kinds"),
    [
        # the 4 m waves: a step fails between two rows (100.46 s)
        (4.0, 110.0, "diverged: engine stopped: Newton did not converge", ["slope_limit"]),
        # the 2.5 m waves: the share rides out (211.94 s), then runs away (217.95 s)
        (2.5, 220.0, "diverged: runaway motion", ["slope_limit", "ride_out"]),
    ],
)
def test_events_and_engine_failures_between_rows_are_the_python_paths(
    monkeypatch, height, duration, ending, event_kinds
):
    """Steep 20 m waves from x = 10 m at the shallowest target: what happens between two
    recorded instants -- a step that does not converge, the ride-out event, a runaway --
    is reported with the Python path's time, message and last row (measured: every
    channel bitwise equal)."""
    waves = {"wavelength": 20.0, "height": height, "asymmetry": 0.9, "start": 10.0, "taper": 2.0}
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {
            "seabed.sandwaves": [waves],
            "control.target_depth": "1.2 m",
            "solver.duration": duration,
        }
    )
    runs = _runs(scenario, monkeypatch)
    fast = runs["fast"]
    assert fast.termination.startswith(ending)
    assert round(float(fast.data.time[-1]) / 0.1, 6) % 1 != 0  # it ended between rows
    events = json.loads(fast.data.attrs["events"])
    assert [event["kind"] for event in events] == event_kinds
    assert fast.data.attrs["events"] == runs["python"].data.attrs["events"]
    _assert_same_to_round_off(runs["python"], fast)


def test_the_rows_route_errors_are_the_routes_own():
    """The compiled rows' cross-track offset and heading error against a polyline with a
    corner and a reversal (Route.station_and_offset and wrap_angle, the Python path's):
    points before the start, past the end, on both sides and near the corners, headings
    beyond +-pi. Measured: offsets and heading errors bitwise equal (400 points); the bar
    (1e-12 m, 1e-12 rad) catches a wrong segment (metres) or a sign."""
    from ploughsim.control.route import Route, wrap_angle
    from ploughsim.engine.reduced.row_channels import route_offset, wrapped_angle

    route = Route(np.array([[0.0, 0.0], [100.0, 0.0], [150.0, 40.0], [120.0, 90.0]]))
    starts, tangents, lengths = route.segments
    generator = np.random.default_rng(13)
    for x, y, heading in zip(
        generator.uniform(-50.0, 200.0, 400),
        generator.uniform(-60.0, 120.0, 400),
        generator.uniform(-7.0, 7.0, 400),
        strict=True,
    ):
        _, expected, path_heading, _ = route.station_and_offset(x, y)
        offset, compiled_heading = route_offset(starts, tangents, lengths, x, y)
        assert abs(offset - expected) <= 1e-12
        assert compiled_heading == path_heading
        assert abs(wrapped_angle(heading - path_heading) - wrap_angle(heading - path_heading)) <= (
            1e-12
        )


class _StopAfter(StopRequest):
    """A stop request that is set once it has been polled ``polls`` times."""

    def __init__(self, polls: int):
        super().__init__()
        self.polls = polls

    @property
    def requested(self) -> bool:
        self.polls -= 1
        return self.polls < 0


def test_a_stop_request_on_the_fast_path_ends_the_run_with_the_rows_so_far(monkeypatch):
    """Polled before every compiled call (a block of 200 rows here, 20 s at a 0.1 s
    record period): the run ends as interrupted after the third call, with every row
    computed until then equal to the uninterrupted run's."""
    monkeypatch.setattr(compiled_loop, "ENABLED", True)
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {"seabed.sandwaves": SANDWAVES, "solver.duration": 100.0, "solver.engine": "compiled"}
    )
    whole = ploughsim.simulate(scenario).data
    stopped = ploughsim.simulate(scenario, stop=_StopAfter(4))
    assert stopped.termination == "interrupted"
    rows = stopped.data.sizes["time"]
    assert 1 + 2 * 200 <= rows < whole.sizes["time"]
    for name in ("time", "position", "tow_force", "energy_towline_work"):
        np.testing.assert_array_equal(stopped.data[name].values, whole[name].values[:rows])
