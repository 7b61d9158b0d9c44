"""A run starts in the steady state it was solved from: no tow-force jump, no surge.

Reference: the steady-state solve (no time stepping). Before the vessel was given its
tow velocity in the steady solve, the towline damping saw a closing rate of V cos(psi)
at t = 0: the flat-sand tow force jumped +0.70 % and the plough surged 3.4 % for 20 s;
the onshore example +2.1 % with a 13 % surge. Measured now (25 s runs): no jump at t = 0
(the same tow force to the last bit), the tow force within 2e-11 and the speed within
1e-10 of steady throughout, with and without damping. The limits (0.1 % and 0.5 %, the
issue's) still catch that old start.
"""

from __future__ import annotations

import numpy as np
import pytest

import ploughsim


@pytest.mark.parametrize("deck", ["examples/flat_sand.toml", "examples/onshore_field_trial.toml"])
@pytest.mark.parametrize("damping", ["deck", 0.0])
def test_a_run_starts_in_its_steady_state(deck, damping):
    changes = {"solver.duration": 20.0}
    if damping != "deck":
        changes["towline.damping"] = damping
    scenario = ploughsim.load_scenario(deck).with_changes(changes)
    steady = ploughsim.steady_state(scenario)
    data = ploughsim.simulate(scenario).data
    assert float(data.tow_force[0]) == pytest.approx(steady.tow_force, rel=1e-3)
    speed = scenario.deck.vessel.speed
    assert np.max(np.abs(data.speed.values / speed - 1.0)) < 5e-3
    assert np.max(np.abs(data.tow_force.values / steady.tow_force - 1.0)) < 1e-3
