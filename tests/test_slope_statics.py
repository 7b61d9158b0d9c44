"""Steady towing on slopes against hand statics.

Along a slope alpha the global force balance of docs/references.md#force-balance holds with the bed
reactions along the bed normal (see the test's docstring). Across a slope beta the plough
rolls with the bed and the downhill skid carries more, mirror-symmetrically.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import ploughsim
from ploughsim.build import build_plough_model

EXAMPLE = Path(__file__).parent.parent / "examples" / "flat_sand.toml"


def steady_on(**slopes):
    changes = {"seabed.kind": "slope"}
    changes.update({f"seabed.{key}": f"{value} deg" for key, value in slopes.items()})
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(changes)
    return scenario, ploughsim.steady_state(scenario)


@pytest.mark.parametrize("angle", [-3.0, 3.0, 6.0])
def test_tow_force_on_a_longitudinal_slope_satisfies_the_global_balance(angle):
    """Forces in world axes: tow T at angle psi, share F_h (back) and F_v (down), weight,
    and the skid and heel reactions N along the bed normal with friction mu N along it:

    T (cos psi + k sin psi) = F_h + k (W' + F_v),  k = tan(alpha + atan mu).
    """
    scenario, sloped = steady_on(longitudinal_slope=angle)
    weight = build_plough_model(scenario).geometry.total_submerged_weight
    mu = scenario.deck.plough.skids.friction_coefficient
    assert scenario.deck.plough.heel.friction_coefficient == mu
    k = math.tan(math.radians(angle) + math.atan(mu))
    psi = sloped.tow_angle  # [rad] above horizontal at the bridle
    share = sloped.soil_force_static + sloped.soil_force_rate
    hand = (share + k * (weight + sloped.share_vertical_force)) / (
        math.cos(psi) + k * math.sin(psi)
    )
    # regularised friction and share laws give slightly less than Coulomb (test_statics)
    assert sloped.tow_force == pytest.approx(hand, rel=0.005)
    _, flat = steady_on()
    assert math.degrees(sloped.pitch - flat.pitch) == pytest.approx(angle, abs=0.05)


def test_on_a_transverse_slope_the_plough_rolls_with_the_bed_and_the_downhill_skid_carries_more():
    _, up = steady_on(transverse_slope=4.0)  # the bed rises to port: starboard is downhill
    _, down = steady_on(transverse_slope=-4.0)
    assert math.degrees(up.roll) == pytest.approx(4.0, abs=0.15)
    port, starboard = up.skid_normal_force
    assert starboard > 1.1 * port
    assert tuple(down.skid_normal_force) == pytest.approx((starboard, port), rel=1e-6)
    assert down.roll == pytest.approx(-up.roll, rel=1e-6)


@pytest.mark.parametrize("engine", ["exudyn", "compiled"])
@pytest.mark.parametrize(
    "slope", [{"longitudinal_slope": 3.0}, {"longitudinal_slope": -3.0}, {"transverse_slope": 4.0}]
)
def test_a_time_domain_run_on_a_plane_slope_holds_its_steady_state(slope, engine):
    """On a plane bed the steady state is an equilibrium of the time domain too: the cut
    trench behind the start continues the steady floor (parallel to the bed, tilted across
    it), so depth, roll and skid loads stay put. Before the trench carried the slope the
    heel sat on a level floor and the share rose 0.1 m within 5 s on a 3 deg slope."""
    scenario, steady = steady_on(**slope)
    results = ploughsim.simulate(
        scenario.with_changes({"solver.duration": 15.0, "solver.engine": engine})
    )
    assert results.completed, results.termination
    data = results.data
    assert float(abs(data.share_depth - steady.share_depth).max()) < 1e-3
    assert float(abs(data["roll"] - math.degrees(steady.roll)).max()) < 0.01
    skids = data.skid_normal_force.isel(time=-1).values
    assert skids == pytest.approx(steady.skid_normal_force, rel=0.005)
    # the plough climbs (or descends) the slope against a vessel at constant height: the
    # tow angle, and with it the tow force, drift a little (0.2 % in 40 s at 3 deg)
    assert float(data.tow_force[-1]) == pytest.approx(steady.tow_force, rel=0.003)
