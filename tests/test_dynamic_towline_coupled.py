"""The MoorDyn towline coupled to the plough settles on the quasi-static catenary.

Independent reference: the steady towing solution with the MoorPy catenary of the same
wire (length, EA, submerged weight from mass per length and diameter), which the coupled
run starts from and must keep in still conditions (towforce study issue 5: within 1 %).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.build import build_plough_model

EXAMPLE = Path(__file__).parent.parent / "examples" / "flat_sand.toml"
WIRE = {
    "kind": "dynamic",
    "length": 250.0,
    "axial_stiffness": 250e6,
    "diameter": 0.076,  # 76 mm tow wire
    "mass_per_length": 28.0,
    "segments": 20,
}


def run(changes: dict, engine: str):
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {"towline": WIRE, "solver.duration": 12.0, "solver.engine": engine, **changes}
    )
    results = ploughsim.simulate(scenario)
    assert results.completed, results.termination
    return scenario, results


@pytest.fixture(scope="module")
def calm(engine):
    return run({}, engine)


def test_coupled_dynamic_line_keeps_the_catenary_tensions_in_still_conditions(calm):
    scenario, results = calm
    steady = ploughsim.steady_state(scenario)
    data = results.data
    late = slice(-300, None)
    assert float(data.tow_force[late].mean()) == pytest.approx(steady.tow_force, rel=0.01)
    assert float(data.tow_force_vessel[late].mean()) == pytest.approx(
        steady.tow_force_vessel, rel=0.01
    )
    assert float(data.share_depth[-1]) == pytest.approx(2.0, abs=0.01)
    assert abs(results.summary()["energy_balance_error"]) < 0.02


def test_line_outputs_of_the_coupled_run_match_the_catenary(calm):
    """Shape snapshots end at the bridle and the tow point; layback, touchdown and the
    vessel-end angle agree with MoorPy's catenary of the steady state."""
    scenario, results = calm
    data = results.data
    nodes = data.towline_node_position
    assert nodes.sizes["towline_node"] == WIRE["segments"] + 1
    every = scenario.deck.solver.record_every
    assert data.sizes["time"] <= 1 + int(12.0 / scenario.deck.solver.time_step) // every + 1
    # MoorDyn's ends are those of the last exchange, one step (under 1 mm here) behind
    assert np.abs(nodes.isel(towline_node=-1) - data.vessel_position).max() < 1e-3
    span = nodes.isel(towline_node=-1) - nodes.isel(towline_node=0)
    layback = np.hypot(span.sel(component="x"), span.sel(component="y"))
    assert np.abs(layback - data.towline_layback).max() < 1e-3
    steady = ploughsim.steady_state(scenario)
    model = build_plough_model(scenario)
    bridle = steady.loads.parts["bridle_position"]
    chord = steady.vessel_position - bridle
    horizontal = float(np.hypot(*chord[:2]))
    catenary = model.towline.end_forces(horizontal, float(chord[2]))
    assert float(data.towline_layback[-1]) == pytest.approx(horizontal, rel=0.01)
    segment = WIRE["length"] / WIRE["segments"]
    assert abs(float(data.towline_touchdown_distance[-1]) - catenary.seabed_length) < segment
    top_angle = np.degrees(np.arctan2(catenary.vessel_vertical, catenary.vessel_horizontal))
    assert float(data.tow_angle_vessel[-1]) == pytest.approx(top_angle, abs=0.5)


def test_vessel_heave_raises_the_tension_spread(calm, engine):
    _, quiet = calm
    _, heaving = run({"vessel.heave_amplitude": "1 m", "vessel.heave_period": "6 s"}, engine)
    late = slice(-600, None)  # the last 6 s: one heave period
    calm_spread = float(quiet.data.tow_force[late].std())
    heave_spread = float(heaving.data.tow_force[late].std())
    assert heave_spread > 50.0 * max(calm_spread, 1.0)
    assert heave_spread > 0.05 * float(quiet.data.tow_force[late].mean())


def test_rigid_line_mean_force_equals_the_dynamic_line_mean_in_calm_water(calm, engine):
    """Within 1 %: the catenary's sag changes the tow angle a little, and with it the
    skid load and friction."""
    _, dynamic = calm
    _, rigid = run({"towline": {"kind": "rigid", "length": 250.0}}, engine)
    late = slice(-300, None)
    assert float(rigid.data.tow_force[late].mean()) == pytest.approx(
        float(dynamic.data.tow_force[late].mean()), rel=0.01
    )


def test_a_dynamic_line_onshore_is_refused():
    from ploughsim.deck.loader import DeckError

    with pytest.raises(DeckError, match="towline.kind"):
        ploughsim.load_scenario(EXAMPLE.parent / "onshore_field_trial.toml").with_changes(
            {"towline": WIRE}
        )
