"""Forward-difference Jacobians give the steady equilibrium of central ones.

Reference: the steady solve with its default central-difference Jacobian. Measured on
the route benchmark's node scenarios (firm clay, dense sand, soft clay; level and 1 %
slopes; 1.2-1.5 m; 80-300 m/h): tow force within 7e-11, heel load within 1.5e-10,
share depth within 2e-16 m, pitch within 5e-13 rad. The limit 1e-8 keeps two orders of
margin and still catches a Jacobian off by a factor (Newton then stalls or stops short,
the residual check raising) or a solve that returns its start.
"""

from __future__ import annotations

import pytest

import ploughsim


@pytest.mark.parametrize("deck", ["examples/flat_sand.toml", "examples/onshore_field_trial.toml"])
def test_forward_differences_reach_the_central_difference_equilibrium(deck):
    scenario = ploughsim.load_scenario(deck)
    central = ploughsim.steady_state(scenario)
    forward = ploughsim.steady_state(scenario, forward_differences=True)
    for name in ("tow_force", "tow_force_vessel", "heel_normal_force", "share_depth", "pitch"):
        assert getattr(forward, name) == pytest.approx(getattr(central, name), rel=1e-8, abs=1e-9)
    # from the equilibrium's neighbourhood too (the route's warm starts)
    nearby = scenario.with_changes(
        {"control.target_depth": scenario.deck.control.target_depth - 0.02}
    )
    warm_central = ploughsim.steady_state(nearby, initial=central)
    warm_forward = ploughsim.steady_state(nearby, initial=central, forward_differences=True)
    assert warm_forward.tow_force == pytest.approx(warm_central.tow_force, rel=1e-8)
    assert warm_forward.tow_force != pytest.approx(central.tow_force, rel=1e-6)  # it moved
