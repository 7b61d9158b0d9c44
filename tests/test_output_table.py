"""The table of output variables: one source for the row, the Dataset and the summaries."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim import results
from ploughsim.recording import variables as output_table

ONSHORE = Path(__file__).parent.parent / "examples" / "onshore_field_trial.toml"
FAST = {"vessel.speed": 1.0, "solver.time_step": 0.02, "solver.duration": 4.0}


def test_every_output_is_defined_once_with_units_and_a_long_name():
    every = [*output_table.ROW_VARIABLES, output_table.ENERGY_BALANCE_ERROR]
    names = [variable.name for variable in every]
    assert len(names) == len(set(names))
    assert all(variable.units and variable.long_name for variable in every)
    assert all(variable.compute is not None for variable in output_table.ROW_VARIABLES)
    known = set(results.DIMENSION_SIZES)
    assert all(set(variable.dimensions) <= known for variable in output_table.TIME_SERIES)
    assert list(results.VARIABLES) == [variable.name for variable in output_table.TIME_SERIES]


def test_a_missing_attribute_is_taken_from_the_table(synthetic_results):
    variable = synthetic_results["tow_force"].copy()
    variable.attrs.clear()
    assert output_table.attribute(variable, "units") == "N"
    assert output_table.attribute(variable, "long_name") == "towline tension at the bridle"
    assert output_table.attribute(variable.rename("not_an_output"), "units", "-") == "-"


@pytest.fixture(scope="module")
def scheduled():
    """A short onshore run whose depth controller is given a new target after 1 m."""
    scenario = ploughsim.load_scenario(ONSHORE).with_changes(
        {**FAST, "control.depth": {"mode": "closed_loop", "target_schedule": [[1.0, 0.6]]}}
    )
    return scenario, ploughsim.simulate(scenario)


def test_the_run_records_every_table_variable_with_its_attributes(scheduled):
    _, run = scheduled
    for variable in output_table.TIME_SERIES:
        assert run.data[variable.name].attrs == variable.attributes, variable.name
        assert run.data[variable.name].dims == ("time", *variable.dimensions)


def test_commanded_inputs_are_result_variables(scheduled):
    scenario, run = scheduled
    data = run.data
    target = data["target_depth"].values
    assert target[0] == scenario.deck.control.target_depth
    assert target[-1] == 0.6  # the schedule's step, as the controller was set
    assert np.all(data["vessel_set_speed"].values == scenario.deck.vessel.speed)
    for name in ("steering_angle_command", "depth_cylinder_command"):
        assert np.all(np.isfinite(data[name].values)), name


def test_skid_and_heel_friction_make_up_the_friction_term(scheduled):
    _, run = scheduled
    data = run.data
    total = data["skid_friction_force"].sum("skid") + data["heel_friction_force"]
    np.testing.assert_allclose(data["soil_force_friction"], total, rtol=1e-12, atol=1e-9)
    assert "skid" in data["soil_force_friction"].attrs["long_name"]
