"""Time-domain checks: energy audit, time-step convergence, heading keeping.

The energy audit is a balance the integrator does not enforce: towline work is
integrated from the bridle force and velocity, dissipation from each law's power,
and the stored energies from the state.
"""

from __future__ import annotations

import numpy as np
import pytest

import ploughsim


@pytest.fixture(scope="module")
def long_onshore_run(engine):
    scenario = ploughsim.load_scenario("examples/onshore_field_trial.toml").with_changes(
        {"solver.duration": 300.0, "solver.engine": engine}
    )
    return ploughsim.simulate(scenario)


def test_energy_audit_over_300_s(long_onshore_run):
    data = long_onshore_run.data
    assert long_onshore_run.completed
    assert_energy_balances(data)


def assert_energy_balances(data):
    """Towline work = dissipation + stored change within 2 %; the tow point did work."""
    work = float(data.energy_towline_work[-1])
    dissipated = float(
        data.energy_soil_dissipation[-1]
        + data.energy_friction_dissipation[-1]
        + data.energy_damping_dissipation[-1]
    )
    stored = data.energy_potential + data.energy_kinetic + data.energy_elastic
    change = float(stored[-1] - stored[0])
    # The tow point does work: about the tow force times the distance towed.
    assert work > 0.9 * float(data.tow_force.mean()) * float(data.distance[-1])
    assert work == pytest.approx(dissipated + change, rel=0.02)
    assert abs(float(data.energy_balance_error[-1])) < 0.02


def test_symmetric_plough_keeps_its_heading(long_onshore_run):
    yaw = long_onshore_run.data.yaw.values
    assert np.max(np.abs(yaw - yaw[0])) < 0.1


@pytest.mark.parametrize("engine", ["exudyn", "compiled"])
def test_halving_the_time_step_changes_steady_tow_force_little(engine):
    base = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {"solver.duration": 15.0, "solver.engine": engine}
    )
    forces = []
    for step in (0.02, 0.01):
        results = ploughsim.simulate(base.with_changes({"solver.time_step": step}))
        assert results.completed
        forces.append(float(results.data.tow_force.isel(time=slice(-100, None)).mean()))
    assert forces[1] == pytest.approx(forces[0], rel=0.005)


@pytest.mark.parametrize("engine", ["exudyn", "compiled"])
def test_catenary_towline_runs_and_keeps_its_steady_tension(engine):
    """MoorPy catenary (tabulated in the time domain): with line lying on the seabed at
    the plough, the pull there is horizontal and the vessel end carries the extra
    w * (suspended length) vertically, so its tension is higher."""
    scenario = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {
            "solver.duration": 5.0,
            "towline.kind": "catenary",
            "towline.length": 300.0,
            "towline.submerged_weight_per_length": 2000.0,
            "solver.engine": engine,
        }
    )
    results = ploughsim.simulate(scenario)
    assert results.completed
    steady = results.steady
    assert abs(steady.tow_angle) < 1e-9
    assert steady.tow_force_vessel > steady.tow_force
    assert float(results.data.tow_force[-1]) == pytest.approx(steady.tow_force, rel=0.005)
