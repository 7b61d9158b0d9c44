"""Depth response of the whole plough to bed features, against the first-order kinematics.

Independent reference (docs/references.md#plough-kinematics, a reconstruction [D]): the
share tip moves along its base, which the skids tilt, so the tip elevation is a first-order lag with
relaxation length L (skid to share) of the bed one plough length ahead,

.. math:: \\frac{dz_t}{dx} = \\frac{\\eta(x + L) - z_t - D_0}{L},

integrated here by explicit Euler on a fine grid, with the bed from the deck's terrain.
Consequences checked: a step gives the lagged response (about -0.63 H just before the
share reaches it, +0.37 H just after); waves much shorter than L are bridged (level trench,
depth varies by about the wave height); waves much longer than L are followed (depth
nearly constant). The onshore prototype runs at 1 m/s: the response is geometric.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.build.terrain import build_seabed
from ploughsim.control import skid_to_share_distance

EXAMPLE = Path(__file__).parent.parent / "examples" / "onshore_field_trial.toml"
TARGET_DEPTH = 0.8  # the example's


def run(seabed_changes: dict, duration: float, engine: str, speed: float = 1.0):
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {
            "vessel.speed": speed,
            "solver.duration": duration,
            "solver.engine": engine,
            **seabed_changes,
        }
    )
    results = ploughsim.simulate(scenario)
    assert results.completed, results.termination
    return scenario, results.data


def first_order_depth(scenario, tip_x: np.ndarray) -> np.ndarray:
    """Share depth of the first-order kinematic model at the tip positions [m]."""
    model = build_plough_model(scenario)
    length = skid_to_share_distance(model.geometry)
    seabed = build_seabed(scenario.deck.seabed)
    grid = np.linspace(tip_x[0], tip_x[-1], 40_001)
    step = grid[1] - grid[0]
    tip_z = np.empty_like(grid)
    tip_z[0] = seabed.height(float(grid[0]), 0.0) - TARGET_DEPTH
    for index in range(1, grid.size):
        ahead = seabed.height(float(grid[index - 1] + length), 0.0)
        tip_z[index] = tip_z[index - 1] + step * (ahead - tip_z[index - 1] - TARGET_DEPTH) / length
    bed = np.array([seabed.height(float(x), 0.0) for x in grid])
    return np.interp(tip_x, grid, bed - tip_z)


def test_a_step_gives_the_lagged_first_order_response(engine):
    height = 0.1
    step_at = 5.0  # world x; the share starts at about -8.4 m, the skids at -0.8 m
    step = {"kind": "step", "position": step_at, "height": height, "width": 0.3}
    scenario, data = run({"seabed.features": [step]}, duration=24.0, engine=engine)
    tip_x = data.position.values[:, 0]
    depth = data.share_depth.values
    reference = first_order_depth(scenario, tip_x)
    assert np.max(np.abs(depth - reference)) < 0.2 * height
    before = depth[np.searchsorted(tip_x, step_at - 0.2)]
    after = depth[np.searchsorted(tip_x, step_at + 0.3)]
    assert before == pytest.approx(TARGET_DEPTH - 0.63 * height, abs=0.1 * height)
    assert after == pytest.approx(TARGET_DEPTH + 0.37 * height, abs=0.1 * height)


def test_waves_shorter_than_the_plough_are_bridged(engine):
    """lambda = L/2: the trench stays level and the depth varies by the wave height."""
    height, wavelength = 0.1, 3.8
    scenario, data = run(
        {"seabed.sandwaves": [{"wavelength": wavelength, "height": height, "start": 2.0}]},
        duration=24.0,
        engine=engine,
    )
    tip_x = data.position.values[:, 0]
    on_waves = tip_x > 2.0 + 2 * wavelength  # the share past the train's taper
    floor = data.position.values[on_waves, 2]
    depth = data.share_depth.values[on_waves]
    assert np.ptp(floor) < 0.2 * height
    assert np.ptp(depth) == pytest.approx(height, rel=0.2)
    reference = first_order_depth(scenario, tip_x)[on_waves]
    assert np.max(np.abs(depth - reference)) < 0.15 * height


def test_waves_much_longer_than_the_plough_are_followed(engine):
    """lambda = 10 L: the depth varies by a small fraction of the wave height."""
    height, wavelength = 0.4, 76.0
    scenario, data = run(
        {
            "seabed.sandwaves": [
                {"wavelength": wavelength, "height": height, "start": -60.0, "taper": 10.0}
            ]
        },
        duration=40.0,
        engine=engine,
    )
    tip_x = data.position.values[:, 0]
    depth = data.share_depth.values
    bed = np.array([build_seabed(scenario.deck.seabed).height(float(x), 0.0) for x in tip_x])
    assert np.ptp(bed) > 0.6 * height  # the share did cross a good part of a wave
    assert np.ptp(depth) < 0.3 * np.ptp(bed)
    reference = first_order_depth(scenario, tip_x)
    # the start differs a little: the run starts in steady towing on the bed's tangent
    # plane, the first-order model from the depth alone
    assert np.max(np.abs(depth - reference)) < 0.15 * height
