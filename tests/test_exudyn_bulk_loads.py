"""The Exudyn path's one compiled loads function and its compiled co-simulation.

- The Euler-parameter kinematics and generalised forces of
  :mod:`ploughsim.engine.exudyn_loads` against Exudyn's own: the node outputs of a
  spinning body, and a force and torque applied as Exudyn loads against the same through
  an ``ObjectGenericODE2`` with :func:`generalised_forces` (independent: Exudyn's C++).
- The bulk path (every law in one user function) against the per-element path (one
  Python user function per shoe, heel and share, towline and stop) on the sandwave
  example: the same physics, so the same run to Newton's tolerance.
- The compiled co-simulation between rows (:mod:`ploughsim.cosimulation.exudyn_loop`)
  against the Python co-simulation of every step: the same arithmetic, bitwise.
"""

from __future__ import annotations

from pathlib import Path

import exudyn as exu
import numpy as np
import pytest
from exudyn.utilities import (
    InertiaCuboid,
    LoadForceVector,
    LoadTorqueVector,
    MarkerBodyRigid,
    ObjectGenericODE2,
    RotationMatrixX,
    RotationMatrixZ,
)

import ploughsim
import ploughsim.cosimulation.exudyn_loop as exudyn_loop
import ploughsim.engine.exudyn_adapter as adapter
from ploughsim.engine.exudyn_loads import BODIES, NodeLoads, generalised_forces, node_states

EXAMPLES = Path(__file__).parent.parent / "examples"
FORCE = np.array([1.0e3, -2.0e3, 3.0e3])  # [N]
TORQUE = np.array([4.0e3, -5.0e3, 7.0e3])  # [N m]


def _spinning_body(through_generic_object: bool):
    """A free 1 t body, turned and spinning, loaded by FORCE and TORQUE for 1 s."""
    system = exu.SystemContainer()
    mbs = system.AddSystem()
    body = mbs.CreateRigidBody(
        inertia=InertiaCuboid(1000.0, [1.0, 2.0, 3.0]),
        referencePosition=[1.0, 2.0, 3.0],
        referenceRotationMatrix=RotationMatrixZ(0.3) @ RotationMatrixX(0.2),
        initialVelocity=[1.0, 0.0, 0.0],
        initialAngularVelocity=[0.1, 0.2, 0.3],
        gravity=[0.0, 0.0, 0.0],
    )
    node = mbs.GetObject(body)["nodeNumber"]
    reference = np.tile(mbs.GetNodeParameter(node, "referenceCoordinates"), BODIES)
    if through_generic_object:

        def forces(mbs, t, item, coordinates, rates):
            stacked = np.tile(np.array(coordinates), BODIES)
            return generalised_forces(
                np.tile(FORCE, (BODIES, 1)), np.tile(TORQUE, (BODIES, 1)), stacked, reference
            )[:7]

        mbs.AddObject(
            ObjectGenericODE2(
                nodeNumbers=[node], massMatrix=np.zeros((7, 7)), forceUserFunction=forces
            )
        )
    else:
        marker = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=[0, 0, 0]))
        mbs.AddLoad(LoadForceVector(markerNumber=marker, loadVector=FORCE.tolist()))
        mbs.AddLoad(LoadTorqueVector(markerNumber=marker, loadVector=TORQUE.tolist()))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = 100
    settings.timeIntegration.endTime = 1.0
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    mbs.SolveDynamic(settings)
    return mbs, node, reference


def test_node_states_are_exudyns_own_outputs():
    mbs, node, reference = _spinning_body(False)
    data, output = mbs.systemData, exu.OutputVariableType
    coordinates = np.tile(data.GetODE2Coordinates(), BODIES)
    rates = np.tile(data.GetODE2Coordinates_t(), BODIES)
    positions, rotations, velocities, angular_velocities = node_states(
        coordinates, rates, reference
    )
    rotation = np.asarray(mbs.GetNodeOutput(node, output.RotationMatrix)).reshape(3, 3)
    assert np.abs(rotation - np.eye(3)).max() > 0.1  # a turned body, not the identity
    # Exudyn's C++ evaluates the same formulas: equal to round-off (measured: bitwise)
    assert np.abs(rotations[0] - rotation).max() <= 1e-15
    assert np.abs(positions[0] - mbs.GetNodeOutput(node, output.Position)).max() <= 1e-14
    assert np.abs(velocities[0] - mbs.GetNodeOutput(node, output.Velocity)).max() <= 1e-15
    omega = np.asarray(mbs.GetNodeOutput(node, output.AngularVelocity))
    assert np.abs(omega).max() > 0.1
    assert np.abs(angular_velocities[0] - omega).max() <= 1e-15


def test_generalised_forces_move_a_body_as_exudyns_force_and_torque_loads():
    by_loads, node, _ = _spinning_body(False)
    by_forces, other, _ = _spinning_body(True)
    output = exu.OutputVariableType
    for variable in (output.Position, output.Velocity, output.AngularVelocity):
        expected = np.asarray(by_loads.GetNodeOutput(node, variable))
        # measured: 5e-12 of the angular velocity (the Newton iterates differ: the generic
        # object's Jacobian is by differences); a wrong sign or row of G^T moves it by
        # about 1e-1 of itself
        assert np.abs(np.asarray(by_forces.GetNodeOutput(other, variable)) - expected).max() <= (
            1e-9 * max(1.0, np.abs(expected).max())
        )


def _sandwaves(monkeypatch, bulk: bool, fast: bool, seconds: float = 3.0):
    monkeypatch.setattr(adapter, "BULK_LOADS", bulk)
    monkeypatch.setattr(exudyn_loop, "ENABLED", fast)
    scenario = ploughsim.load_scenario(EXAMPLES / "sandwaves.toml").with_changes(
        {"solver.duration": seconds}
    )
    results = ploughsim.simulate(scenario)
    assert results.completed
    return results.data


def test_one_loads_function_runs_as_one_user_function_per_element(monkeypatch):
    calls = {"bulk": 0}
    original = NodeLoads.__call__

    def counted(self, *arguments):
        calls["bulk"] += 1
        return original(self, *arguments)

    monkeypatch.setattr(NodeLoads, "__call__", counted)
    bulk = _sandwaves(monkeypatch, True, False)
    assert calls["bulk"] > bulk.sizes["time"]  # the bulk path did run its one function
    calls["bulk"] = 0
    per_element = _sandwaves(monkeypatch, False, False)
    assert calls["bulk"] == 0
    # Measured spread (3 s and 10 s of the example): 3e-10 of each channel's scale (the
    # Newton iterates differ: Jacobians by differences of other functions; tolerance
    # 100 N). A law left out or misapplied (a stop, a torque sign) is >= 1e-3.
    for name in (
        "tow_force",
        "share_depth",
        "pitch",
        "skid_arm_joint_force",
        "shoe_pin_force",
        "depth_cylinder_force",
        "skid_normal_force",
        "heel_normal_force",
        "soil_force_static",
        "shoe_pitch",
        "energy_soil_dissipation",
    ):
        scale = float(np.abs(per_element[name]).max())
        assert scale > 0.0, name
        difference = float(np.abs(bulk[name] - per_element[name]).max())
        assert difference <= 1e-7 * scale, (name, difference / scale)


def _count_compiled_steps(monkeypatch) -> dict:
    """A counter of the steps whose co-simulation ran compiled (``["compiled"]``)."""
    taken = {"compiled": 0}
    original = exudyn_loop.CompiledBetweenRows.__call__

    def counted(self, time):
        handled = original(self, time)
        taken["compiled"] += bool(handled)
        return handled

    monkeypatch.setattr(exudyn_loop.CompiledBetweenRows, "__call__", counted)
    return taken


def _assert_bitwise_equal(fast, python) -> None:
    for name in python.data_vars:
        expected = python[name].values
        if np.issubdtype(expected.dtype, np.number):
            np.testing.assert_array_equal(fast[name].values, expected, err_msg=name)


def test_compiled_co_simulation_between_rows_is_the_python_one_bitwise(monkeypatch):
    taken = _count_compiled_steps(monkeypatch)
    fast = _sandwaves(monkeypatch, True, True)
    steps = 300  # 3 s at the example's 10 ms
    rows = fast.sizes["time"]
    assert taken["compiled"] == steps - (rows - 1)  # every unrecorded step ran compiled
    python = _sandwaves(monkeypatch, True, False)
    assert taken["compiled"] == steps - (rows - 1)  # and none in the Python run
    _assert_bitwise_equal(fast, python)


@pytest.mark.parametrize("kind", ["controller", "per-element"])
def test_the_compiled_co_simulation_is_taken_only_where_it_applies(monkeypatch, kind):
    engines = []
    applies = exudyn_loop.exudyn_loop_applies

    def recorded(engine, step):
        engines.append(applies(engine, step))
        return engines[-1]

    monkeypatch.setattr("ploughsim.simulation.exudyn_loop_applies", recorded)
    deck = "route_following.toml" if kind == "controller" else "sandwaves.toml"
    monkeypatch.setattr(adapter, "BULK_LOADS", kind != "per-element")
    scenario = ploughsim.load_scenario(EXAMPLES / deck).with_changes({"solver.duration": 0.2})
    ploughsim.simulate(scenario)
    assert engines == [False]


def test_a_full_trench_buffer_is_taken_by_python_and_the_run_stays_the_same(monkeypatch):
    # a 16-station buffer fills every 16 steps: Python grows it (new arrays) between rows
    from ploughsim.model.trench import TrenchProfile

    defaults = list(TrenchProfile.__init__.__defaults__)
    defaults[0] = 16  # capacity
    monkeypatch.setattr(TrenchProfile.__init__, "__defaults__", tuple(defaults))
    taken = _count_compiled_steps(monkeypatch)
    fast = _sandwaves(monkeypatch, True, True)
    python = _sandwaves(monkeypatch, True, False)
    unrecorded = 300 - (fast.sizes["time"] - 1)
    assert 0 < taken["compiled"] < unrecorded  # Python took the full-buffer states
    _assert_bitwise_equal(fast, python)
