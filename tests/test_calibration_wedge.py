"""Calibrating the wedge-mechanics model: its friction angle recovered from a synthetic log.

The log is made here from the wedge model's direct strip integration (no table) and the
lumped balance T = F_h + mu (W' + F_v) written out in this file, with W' from masses and
densities by hand; the fit goes through the calibration's own (tabulated) path.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ploughsim.build import build_plough_model
from ploughsim.calibration import TowLog, calibrate
from ploughsim.deck.loader import Scenario, validate_raw

EXAMPLES = Path(__file__).parent.parent / "examples"
TRUE_FRICTION_ANGLE = math.radians(34.0)


@pytest.fixture(scope="module")
def wedge_sand():
    raw = tomllib.loads((EXAMPLES / "flat_sand.toml").read_text())
    raw["soil"] = {"preset": "dense-sand", "model": "wedge_mechanics"}
    return Scenario(validate_raw(raw), EXAMPLES / "flat_sand.toml")


def hand_submerged_weight(deck) -> float:
    plough = deck.plough
    mass = (
        plough.body.mass
        + plough.steering.frame_mass
        + 2 * (plough.skids.arm_mass + plough.skids.shoe_mass)
    )
    return mass * 9.80665 * (1.0 - deck.seabed.water_density / plough.effective_density)


def test_wedge_friction_angle_is_recovered_within_its_interval(wedge_sand):
    truth = wedge_sand.with_changes({"soil.friction_angle": TRUE_FRICTION_ANGLE})
    model = build_plough_model(truth).heel_and_share.soil
    mu = truth.deck.plough.skids.friction_coefficient
    weight = hand_submerged_weight(truth.deck)
    depth = np.array([1.0, 1.3, 1.6, 1.9, 2.2, 1.5])
    speed = np.array([100.0, 400.0, 250.0, 500.0, 150.0, 300.0]) / 3600.0
    forces = []
    for d, v in zip(depth, speed, strict=True):
        share = model.direct(float(d), float(v))
        forces.append(share.horizontal + mu * (weight + share.vertical_downward))
    noise = 5e3
    measured = np.array(forces) + np.random.default_rng(7).normal(0.0, noise, depth.size)
    log = TowLog(depth=depth, speed=speed, tow_force=measured)
    result = calibrate(
        wedge_sand,
        log,
        fit=["friction_angle"],
        fixed={"friction": mu, "rate_coefficient": truth.deck.soil.rate_coefficient},
    )
    low, high = result.confidence_intervals["friction_angle"]
    assert low <= TRUE_FRICTION_ANGLE <= high
    assert result.values["friction_angle"] == pytest.approx(
        TRUE_FRICTION_ANGLE, abs=math.radians(1)
    )
    assert result.rms_error == pytest.approx(noise, rel=0.6)


def test_wedge_defaults_fit_the_friction_angle_in_sand_and_shear_strength_in_clay(wedge_sand):
    from ploughsim.calibration.fit import _WEDGE_CLAY_PARAMETERS, DEFAULT_PARAMETERS

    assert "friction_angle" in DEFAULT_PARAMETERS["wedge_mechanics"]
    assert "undrained_shear_strength" in _WEDGE_CLAY_PARAMETERS
