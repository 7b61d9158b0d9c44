"""Depth and steering controllers acting on the whole plough in the time domain.

References are the controllers' own objectives, checked on the multibody plough (the
controllers themselves are tested against closed-form plants in test_control.py): the
steering controller brings the share onto a route offset sideways without overshoot, and
a mirrored offset gives the mirrored response (the plough is symmetric); the depth
controller follows a new target with its stroke-rate limit respected; seeded sensor
noise is repeatable. The onshore prototype runs at 1 m/s with a 20 ms step to keep the
runs short (the step is within the convergence tested in test_dynamics.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim

EXAMPLE = Path(__file__).parent.parent / "examples" / "onshore_field_trial.toml"
FAST = {"vessel.speed": 1.0, "solver.time_step": 0.02}


def steered(offset: float, duration: float = 24.0, engine: str = "exudyn"):
    route = [[-100.0, offset], [500.0, offset]]
    base = ploughsim.load_scenario(EXAMPLE).with_changes(FAST)
    vessel_x = float(ploughsim.steady_state(base).vessel_position[0])
    # the vessel moves onto the new line too, over 10 m from where it starts
    vessel_route = [[-100.0, 0.0], [vessel_x + 1.0, 0.0], [vessel_x + 11.0, offset]]
    scenario = base.with_changes(
        {
            "solver.duration": duration,
            "route": {"waypoints": route},
            "vessel.route": [*vessel_route, [vessel_x + 600.0, offset]],
            "control.steering": {"mode": "route", "natural_frequency": 0.2},
            "solver.engine": engine,
        }
    )
    results = ploughsim.simulate(scenario)
    assert results.completed, results.termination
    return results.data


@pytest.fixture(scope="module", params=["exudyn", "compiled"])
def to_port(request):
    return request.param, steered(1.0, engine=request.param)


def test_steering_brings_the_share_onto_an_offset_route_without_overshoot(to_port):
    _, to_port = to_port
    error = to_port.cross_track_error.values  # route 1 m to port: starts at -1 m
    assert error[0] == pytest.approx(-1.0, abs=1e-3)
    assert abs(error[-1]) < 0.45  # 24 m after the change of line
    assert error.max() < 0.05  # never crosses the route by more than 5 % of the offset
    # the plough turned to port, steered by a positive (port) frame angle
    assert to_port.steering_angle.values.max() > 1.0
    assert to_port.yaw.values.max() > 0.5


def test_a_mirrored_offset_gives_the_mirrored_response(to_port):
    engine, to_port = to_port
    to_starboard = steered(-1.0, engine=engine)
    for name in ("cross_track_error", "steering_angle", "yaw"):
        mirrored = -to_starboard[name].values
        assert np.max(np.abs(mirrored - to_port[name].values)) < 1e-6 * max(
            1.0, np.max(np.abs(to_port[name].values))
        ), name
    assert to_starboard.tow_force.values == pytest.approx(to_port.tow_force.values, rel=1e-6)


@pytest.mark.parametrize("engine", ["exudyn", "compiled"])
def test_depth_controller_follows_a_new_target_within_its_stroke_rate(engine):
    rate = 0.05
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {
            **FAST,
            "solver.duration": 34.0,
            "control.depth": {
                "mode": "closed_loop",
                "maximum_rate": rate,
                "target_schedule": [[3.0, 0.6]],
            },
            "solver.engine": engine,
        }
    )
    results = ploughsim.simulate(scenario)
    assert results.completed
    data = results.data
    depth = data.share_depth.values
    assert depth[0] == pytest.approx(0.8, abs=1e-6)
    assert depth[-1] == pytest.approx(0.6, abs=0.025)
    assert depth.min() > 0.6 - 0.15 * 0.2  # overshoot below 15 % of the step
    command = data.depth_cylinder_command.values
    assert np.max(np.abs(np.diff(command)) / np.diff(data.time.values)) <= rate * (1 + 1e-9)
    # moving the set point is work the audit books: the balance still closes
    assert abs(results.summary()["energy_balance_error"]) < 0.02


def test_fixed_depth_setting_holds_the_steady_set_point():
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes({**FAST, "solver.duration": 4.0})
    data = ploughsim.simulate(scenario).data
    assert np.ptp(data.depth_cylinder_command.values) == 0.0
    assert data.energy_actuator_work.values[-1] == 0.0


def test_seeded_sensor_noise_is_repeatable_and_changes_with_the_seed():
    def run(seed):
        scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
            {
                **FAST,
                "solver.duration": 2.0,
                "control.depth": {
                    "mode": "closed_loop",
                    "pitch_sensor": {"noise": "0.05 deg", "delay": "0.1 s"},
                    "seed": seed,
                },
            }
        )
        return ploughsim.simulate(scenario).data.depth_cylinder_command.values

    first, again, other = run(3), run(3), run(4)
    assert np.array_equal(first, again)
    assert not np.array_equal(first, other)
