"""The route table's moved warm start (route_assessment/depth_shift.py): a steady state
moved to another share depth keeps each shoe as deep in the bed as it was, and the steady
solve from it reaches the equilibrium the kinematic cold start reaches (the reference),
on a level bed and on a slope."""

from __future__ import annotations

import math

import pytest
from route_decks import target_table, unit_table, write_deck

from ploughsim.build.plough_model import build_plough_model
from ploughsim.deck.loader import load_scenario
from ploughsim.route_assessment.depth_shift import _shoe_clearance, shifted_start
from ploughsim.route_assessment.station_solve import node_scenario
from ploughsim.steady import steady_state


@pytest.mark.parametrize("slope_deg, depths", [(0.0, (1.45, 1.2)), (1.0, (1.5, 1.8))])
def test_a_moved_start_reaches_the_cold_start_equilibrium(tmp_path, slope_deg, depths):
    route = f"{unit_table('U', 0, 400)}{target_table(0, 400, 1.5)}"
    base = load_scenario(write_deck(tmp_path, route))
    soil = base.deck.soil.model_dump(mode="python")
    soil.pop("preset", None)
    scenario = node_scenario(base, soil, math.radians(slope_deg), 0.0)
    start, end = depths

    def model(depth):
        return build_plough_model(scenario.with_changes({"control.target_depth": depth}))

    solved = steady_state(scenario, model(start), forward_differences=True)
    target = model(end)
    moved = shifted_start(target, solved, end)
    assert moved is not None
    for side in range(2):  # each shoe as deep in the bed as in the solution it came from
        assert _shoe_clearance(target, moved.coordinates, side) == pytest.approx(
            _shoe_clearance(target, solved.coordinates, side), abs=1e-9
        )
    warm = steady_state(scenario, target, initial=moved, forward_differences=True)
    cold = steady_state(scenario, target, forward_differences=True)
    # Newton stops at a scaled residual of 1e-10: the two agree to about that
    assert warm.tow_force == pytest.approx(cold.tow_force, rel=1e-8)
    assert warm.share_depth == pytest.approx(end, abs=1e-9)
    assert warm.pitch == pytest.approx(cold.pitch, abs=1e-9)
    for side in range(2):
        assert warm.skid_normal_force[side] == pytest.approx(cold.skid_normal_force[side], rel=1e-7)


def test_a_start_the_arms_cannot_reach_is_refused(tmp_path):
    route = f"{unit_table('U', 0, 400)}{target_table(0, 400, 1.5)}"
    scenario = load_scenario(write_deck(tmp_path, route))
    shallow = build_plough_model(scenario.with_changes({"control.target_depth": 1.2}))
    solved = steady_state(scenario, shallow, forward_differences=True)
    deep = build_plough_model(scenario.with_changes({"control.target_depth": 2.2}))
    assert shifted_start(deep, solved, 2.2) is None  # 1 m: beyond the arms' bracket
