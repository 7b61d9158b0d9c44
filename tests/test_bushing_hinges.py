"""Bushing hinges (``solver.hinges = "bushing"``) against the hand statics and the joints.

A bushing is a stiff spring-damper (0.1 mm per MN) in place of each revolute joint. Its
settled loads must equal the closed-form statics within 1 % (the standard the revolute
joints meet in tests/test_statics.py), and the revolute run's closely. Measured on this
one-point-contact flat-sand case (settled means, bushing against revolute): tow +0.0006 %,
share depth +0.010 mm, skid-arm joint force 0.0001 %; with bushings ten times softer:
+0.0063 %, +0.099 mm, 0.0015 %. The tolerances (0.003 %, 0.05 mm, 0.0007 %) are five to
seven times the spread and half what the ten-times-softer bushing moves, so they catch
it, and a reaction read in a wrong frame (a rotated joint force) by far.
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
    assert float(compliant.tow_force) == pytest.approx(float(exact.tow_force), rel=3e-5)
    assert float(compliant.share_depth) == pytest.approx(float(exact.share_depth), abs=5e-5)
    joint = compliant.skid_arm_joint_force.sel(skid="port").values
    reference = exact.skid_arm_joint_force.sel(skid="port").values
    assert np.linalg.norm(joint - reference) <= 7e-6 * np.linalg.norm(reference)
