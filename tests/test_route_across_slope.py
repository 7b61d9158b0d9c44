"""The across slope in the route's steady solve: roll and the port/starboard split of the
skid loads on a side slope, against the steady solve on the plane itself (whose
transverse statics tests/test_slope_statics.py checks), mirrored by towing the other way,
and the error of the across-slope bins measured against exact solves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from route_decks import target_table, unit_table, write_deck, write_route

from ploughsim.deck.loader import load_scenario
from ploughsim.route_assessment.assessment import assess_route
from ploughsim.route_assessment.register import register_rows
from ploughsim.steady import steady_state

CHANNELS = ("tow_force", "skid_normal_force_port", "skid_normal_force_starboard", "roll")


def _side_slope_route(folder, angle_deg: float, westward: bool = False):
    """A 100 m route on a plane rising to the deck's +y (north) at ``angle_deg``."""
    points = [(0.0, 500000.0, 5800000.0), (100.0, 500100.0, 5800000.0)]
    if westward:
        points = [(0.0, 500100.0, 5800000.0), (100.0, 500000.0, 5800000.0)]
    write_route(folder, points)
    route = (
        f'station_spacing = "50 m"\norigin = [500000, 5800000]\n'
        f"{unit_table('U', 0, 100)}{target_table(0, 100, 1.5)}"
    )
    seabed = f'kind = "slope"\ntransverse_slope = "{angle_deg} deg"'
    return load_scenario(write_deck(folder, route, seabed))


def _plane_reference(scenario):
    """The steady solve on the plane, the plough heading along +x (east)."""
    return steady_state(scenario.with_changes({"control.target_depth": 1.5}))


def test_a_station_on_a_side_slope_rolls_and_loads_the_downhill_skid_as_the_plane(tmp_path):
    scenario = _side_slope_route(tmp_path, 2.0)  # heading east: the bed rises to port
    data = assess_route(scenario)
    best = data.sel(case="best")
    np.testing.assert_allclose(best["slope_across"].values, math.radians(2.0), rtol=1e-9)
    reference = _plane_reference(scenario)
    expected = {
        "tow_force": reference.tow_force,
        "skid_normal_force_port": reference.skid_normal_force[0],
        "skid_normal_force_starboard": reference.skid_normal_force[1],
        "roll": reference.roll,
    }
    for name in CHANNELS:
        # on a node (2 deg on the 1 deg grid): the same solve, warm- or cold-started
        np.testing.assert_allclose(best[name].values, expected[name], rtol=1e-6)
    # the plough rolls with the bed (test_slope_statics: within 0.15 deg of the slope)
    assert math.degrees(float(best["roll"].values[0])) == pytest.approx(2.0, abs=0.15)
    port, starboard = best["skid_normal_force_port"], best["skid_normal_force_starboard"]
    assert np.all(starboard.values > 1.05 * port.values)  # starboard is downhill
    row = register_rows(data)[0]
    assert row["peak_roll"] == pytest.approx(math.degrees(reference.roll), rel=1e-6)
    assert row["mean_skid_load_starboard"] == pytest.approx(
        reference.skid_normal_force[1] / 1e3, rel=1e-6
    )
    assert row["least_skid_load"] == pytest.approx(reference.skid_normal_force[0] / 1e3, rel=1e-6)


def test_towing_the_other_way_mirrors_roll_and_the_skid_split(tmp_path):
    for name in ("east", "west"):
        (tmp_path / name).mkdir()
    east = assess_route(_side_slope_route(tmp_path / "east", 2.0)).sel(case="best")
    west = assess_route(_side_slope_route(tmp_path / "west", 2.0, westward=True)).sel(case="best")
    # heading west on the same plane the bed rises to starboard
    np.testing.assert_allclose(west["slope_across"].values, -east["slope_across"].values)
    np.testing.assert_allclose(west["roll"].values, -east["roll"].values, rtol=1e-5)
    np.testing.assert_allclose(
        west["skid_normal_force_port"].values, east["skid_normal_force_starboard"].values, rtol=1e-5
    )
    np.testing.assert_allclose(west["tow_force"].values, east["tow_force"].values, rtol=1e-5)


def test_a_station_between_across_slope_bins_takes_its_nearest_node(tmp_path):
    """1.3 deg takes the 1 deg node (binned, not blended: blending doubled the nodes of
    side-sloping routes). Its error against the exact solve at 1.3 deg is the change over
    0.3 deg, measured: roll 0.302 deg, port skid load +1.05 %, starboard -0.92 %, tow
    force -3.3e-4 (blending half-way between 1 and 2 deg gave 1e-4). The bounds (roll
    0.3 +- 0.03 deg, port 1 +- 0.5 %) catch a station left level (roll 1.3 deg, port
    some 4.5 %) or blended (roll 1e-3 deg)."""
    scenario = _side_slope_route(tmp_path, 1.3)
    best = assess_route(scenario).sel(case="best")
    node = _plane_reference(scenario.with_changes({"seabed.transverse_slope": math.radians(1)}))
    exact = _plane_reference(scenario)
    assert float(best["roll"].values[0]) == pytest.approx(node.roll, rel=1e-6)
    port = float(best["skid_normal_force_port"].values[0])
    assert port == pytest.approx(node.skid_normal_force[0], rel=1e-6)
    assert math.degrees(exact.roll - float(best["roll"].values[0])) == pytest.approx(0.3, abs=0.03)
    assert port / exact.skid_normal_force[0] - 1.0 == pytest.approx(0.01, abs=0.005)
