"""Bushing hinges (``solver.hinges = "bushing"``) against the hand statics and the joints.

A bushing is a stiff spring-damper (0.1 mm per MN) in place of each revolute joint. Its
settled loads must equal the closed-form statics within 1 % (the standard the revolute
joints meet in tests/test_statics.py), and the revolute run's within 0.05 %: measured on
the flat-sand example the means differ by 0.002 % (tow) and 0.004 % (skid-arm joint force),
so 0.05 % still catches a bushing ten times softer or a reaction read in the wrong frame.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_statics import assert_settled_matches_hand_statics, closed_form, point_contact_scenario

import ploughsim


@pytest.fixture(scope="module")
def runs():
    scenario = point_contact_scenario()
    steady = ploughsim.steady_state(scenario)
    expected = closed_form(scenario, steady)
    revolute = ploughsim.simulate(scenario)
    bushing = ploughsim.simulate(scenario.with_changes({"solver.hinges": "bushing"}))
    return expected, revolute, bushing


def settled(results):
    assert results.completed
    return results.data.isel(time=slice(-100, None)).mean("time")


def test_bushing_hinges_match_hand_statics(runs):
    (tension, normal, thrust, on_arm, _), _, bushing = runs
    assert_settled_matches_hand_statics(settled(bushing), tension, normal, thrust, on_arm)


def test_bushing_hinges_match_revolute_joints(runs):
    _, revolute, bushing = runs
    exact, compliant = settled(revolute), settled(bushing)
    assert float(compliant.tow_force) == pytest.approx(float(exact.tow_force), rel=5e-4)
    assert float(compliant.share_depth) == pytest.approx(float(exact.share_depth), abs=1e-3)
    joint = compliant.skid_arm_joint_force.sel(skid="port").values
    reference = exact.skid_arm_joint_force.sel(skid="port").values
    assert np.linalg.norm(joint - reference) <= 5e-4 * np.linalg.norm(reference)
