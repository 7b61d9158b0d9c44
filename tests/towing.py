"""Shared test set-ups for steady towing (imported by the test modules)."""

from __future__ import annotations

import ploughsim


def steady_with_horizontal_towline(scenario, iterations: int = 3):
    """Raise the vessel tow point to the bridle until the towline is horizontal.

    Returns the adjusted scenario and its steady state. A horizontal towline makes the
    lumped balance of docs/references.md#force-balance exact: :math:`T = F_h + \\mu (W' + F_v)`.
    """
    for _ in range(iterations):
        steady = ploughsim.steady_state(scenario)
        bridle_height = float(steady.loads.parts["bridle_position"][2])
        scenario = scenario.with_changes({"vessel.tow_point_height": bridle_height})
    return scenario, ploughsim.steady_state(scenario)
