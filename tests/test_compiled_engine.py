"""The compiled engine (``solver.engine = "compiled"``) against closed forms and Exudyn.

Independent references only: the tree kinematics against the model's own forward
kinematics (``ploughsim.model.geometry.configuration``) differentiated numerically; the
mass matrix against the kinetic energy of the energy audit and the velocity-product
forces against Lagrange's equations (numerical derivatives of the mass matrix); time
histories against the Exudyn engine (the reference); settled loads against the hand
statics of tests/test_statics.py; the energy audit (a balance the integrator does not
enforce); bitwise repeatability.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_dynamics import assert_energy_balances
from test_statics import assert_settled_matches_hand_statics, closed_form, point_contact_scenario

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.cosimulation.energy_audit import mechanical_energies
from ploughsim.engine.reduced.dense_lu import lu_factor, lu_solve
from ploughsim.engine.reduced.equations import (
    ANCESTORS,
    generalised_forces,
    joint_reactions,
    mass_matrix_and_bias,
    motion_residual_into,
    reactions_from_cg_accelerations,
    tree_kinematics,
)
from ploughsim.engine.reduced.plough_loads import (
    compiled_case,
    law_parameters,
    load_model_arrays,
    plough_loads,
)
from ploughsim.model.geometry import configuration
from ploughsim.model.loads import BodyMotion, body_constants, evaluate_loads
from ploughsim.model.trench import TrenchProfile

#: Outputs compared with Exudyn at every recorded time.
COMPARED = (
    "tow_force",
    "share_depth",
    "pitch",
    "roll",
    "skid_arm_joint_force",
    "depth_cylinder_force",
    "steering_cylinder_force",
)
SANDWAVES = [{"wavelength": 40.0, "height": 1.0, "asymmetry": 0.6, "start": 6.0, "taper": 10.0}]


@pytest.fixture(autouse=True)
def one_thread(monkeypatch):
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")


@pytest.fixture(scope="module")
def flat_sand():
    return ploughsim.load_scenario("examples/flat_sand.toml")


def _tree(geometry):
    return (
        ANCESTORS,
        np.asarray(geometry.pivot, float),
        np.array(geometry.hinges, float),
        np.array(geometry.shoe_pins, float),
    )


def _random_state(seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=11) * 0.3
    q[:3] = (1.0, 2.0, -3.0)
    return q, rng.normal(size=11)


def _poses(geometry, q):
    poses = configuration(geometry, q).poses
    return np.array([p.position for p in poses]), np.array([p.rotation for p in poses])


def test_tree_kinematics_match_the_models_forward_kinematics(flat_sand):
    """Poses exactly; velocities and bias accelerations against central differences.

    Measured: velocity 1e-9 m/s, bias 2e-9 m/s2 of 10 m/s2 (the differences' own error,
    step 1e-6); tolerances 1e-7 catch a wrong axis or origin (errors of order 1).
    """
    geometry = build_plough_model(flat_sand).geometry
    tree = _tree(geometry)
    for seed in range(3):
        q, rates = _random_state(seed)
        positions, rotations, _, velocities, angular_velocities, bias = tree_kinematics(
            q, rates, *tree
        )
        expected_positions, expected_rotations = _poses(geometry, q)
        np.testing.assert_allclose(positions, expected_positions, atol=1e-12)
        np.testing.assert_allclose(rotations, expected_rotations, atol=1e-12)
        step = 1e-6
        ahead, ahead_rotations = _poses(geometry, q + step * rates)
        behind, behind_rotations = _poses(geometry, q - step * rates)
        np.testing.assert_allclose(velocities, (ahead - behind) / (2 * step), atol=1e-7)
        for body in range(6):
            turn = (ahead_rotations[body] - behind_rotations[body]) / (2 * step)
            spin = turn @ rotations[body].T
            np.testing.assert_allclose(
                angular_velocities[body], (spin[2, 1], spin[0, 2], spin[1, 0]), atol=1e-7
            )
        forward = tree_kinematics(q + step * rates, rates, *tree)
        backward = tree_kinematics(q - step * rates, rates, *tree)
        np.testing.assert_allclose(bias[:, :3], (forward[3] - backward[3]) / (2 * step), atol=1e-7)
        np.testing.assert_allclose(bias[:, 3:], (forward[4] - backward[4]) / (2 * step), atol=1e-7)


def test_mass_matrix_gives_the_kinetic_energy_and_lagranges_velocity_forces(flat_sand):
    """T = q'M q'/2 against the audit's body-by-body kinetic energy; c = M' q' - dT/dq.

    Measured: energy to 1e-15 relative; c to 1.4e-3 N of 1e6 N (the differences' error);
    tolerances 1e-10 and 1e-8 relative catch a missing gyroscopic or CG term (order 1).
    """
    model = build_plough_model(flat_sand)
    geometry, constants = model.geometry, body_constants(model.geometry)
    tree = _tree(geometry)
    inertia = (constants.centres_of_gravity, constants.masses, constants.inertias)

    def mass_matrix(q, rates):
        _, rotations, jacobians, _, angular_velocities, bias = tree_kinematics(q, rates, *tree)
        return mass_matrix_and_bias(rotations, jacobians, angular_velocities, bias, *inertia)

    for seed in range(3):
        q, rates = _random_state(seed)
        positions, rotations, _, velocities, angular_velocities, _ = tree_kinematics(
            q, rates, *tree
        )
        matrix, velocity_forces = mass_matrix(q, rates)
        motions = [BodyMotion(velocities[b], angular_velocities[b]) for b in range(6)]
        _, kinetic = mechanical_energies(geometry, configuration(geometry, q), motions)
        assert 0.5 * rates @ matrix @ rates == pytest.approx(kinetic, rel=1e-10)
        step = 1e-6
        rate_of_matrix = (
            mass_matrix(q + step * rates, rates)[0] - mass_matrix(q - step * rates, rates)[0]
        ) / (2 * step)
        gradient = np.array(
            [
                0.5
                * rates
                @ (mass_matrix(q + step * unit, rates)[0] - mass_matrix(q - step * unit, rates)[0])
                @ rates
                / (2 * step)
                for unit in np.eye(11)
            ]
        )
        expected = rate_of_matrix @ rates - gradient
        scale = np.abs(expected).max()
        assert np.abs(velocity_forces - expected).max() <= 1e-8 * scale


def test_the_residual_without_the_mass_matrix_is_m_x_plus_c_minus_q(flat_sand):
    """The compiled step's residual (body wrenches projected on the Jacobians, no M formed)
    against ``M x + c - Q`` from the mass matrix, and its joint reactions against
    :func:`joint_reactions`.

    Measured on random states, accelerations and loads: 3e-16 of the largest term of
    ``M x``, ``c`` or ``Q`` (rounding: the two sum in other orders), reactions 2e-16 of
    the largest force; tolerances 1e-13 catch a missing lever, gyroscopic or CG term
    (order 1) and a reordering that loses precision.
    """
    model = build_plough_model(flat_sand)
    geometry, constants = model.geometry, body_constants(model.geometry)
    inertia = (constants.centres_of_gravity, constants.masses, constants.inertias)
    rng = np.random.default_rng(3)
    for seed in range(3):
        q, rates = _random_state(seed)
        kinematics = tree_kinematics(q, rates, *_tree(geometry))
        _, rotations, jacobians, _, angular_velocities, bias = kinematics
        x = rng.normal(size=11) * 2.0
        forces, torques = rng.normal(size=(6, 3)) * 1e5, rng.normal(size=(6, 3)) * 1e5
        matrix, velocity_forces = mass_matrix_and_bias(
            rotations, jacobians, angular_velocities, bias, *inertia
        )
        loads = generalised_forces(jacobians, forces, torques)
        expected = matrix @ x + velocity_forces - loads
        result, accelerations = np.empty(11), np.empty((6, 3))
        motion_residual_into(
            rotations, jacobians, angular_velocities, bias, ANCESTORS, *inertia,
            forces, torques, x, result, accelerations,
        )  # fmt: skip
        scale = max(np.abs(matrix @ x).max(), np.abs(velocity_forces).max(), np.abs(loads).max())
        assert np.abs(result - expected).max() <= 1e-13 * scale
        hinges, pins = np.empty((2, 3)), np.empty((2, 3))
        reactions_from_cg_accelerations(constants.masses, forces, accelerations, hinges, pins)
        expected_hinges, expected_pins = joint_reactions(
            rotations, jacobians, angular_velocities, bias, constants.centres_of_gravity,
            constants.masses, forces, x,
        )  # fmt: skip
        force_scale = np.abs(forces).max()
        assert np.abs(hinges - expected_hinges).max() <= 1e-13 * force_scale
        assert np.abs(pins - expected_pins).max() <= 1e-13 * force_scale


def test_the_kept_lu_factors_solve_as_lapack_does():
    """The LU factors Newton keeps (partial pivoting) against ``np.linalg.solve``, on
    matrices that need row interchanges (zero and tiny diagonals) and on a badly scaled
    one like the iteration matrix (rows of 1e4 kg and of 1e8 N/m times h^2).

    Measured: 1.3e-14 relative to the solution at most (condition numbers 1 to 2e3);
    tolerance 1e-11 catches a wrong interchange or substitution (errors of order 1). A
    singular matrix is reported.
    """
    rng = np.random.default_rng(7)
    matrices = [rng.normal(size=(11, 11)) for _ in range(3)]
    shifted = rng.normal(size=(11, 11))
    shifted[np.diag_indices(11)] = 0.0  # every stage needs an interchange
    tiny = np.eye(11)[::-1] + 1e-12 * rng.normal(size=(11, 11))
    scaled = np.diag(10.0 ** rng.uniform(2, 6, size=11)) @ (np.eye(11) + 0.1 * shifted)
    for matrix in [*matrices, shifted, tiny, scaled]:
        right = rng.normal(size=11)
        factors, pivots, solution = matrix.copy(), np.empty(11), np.empty(11)
        assert lu_factor(factors, pivots)
        lu_solve(factors, pivots, right, solution)
        expected = np.linalg.solve(matrix, right)
        assert np.abs(solution - expected).max() <= 1e-11 * np.abs(expected).max()
    singular = rng.normal(size=(11, 11))
    singular[:, 4] = 0.0
    assert not lu_factor(singular, np.empty(11))


@pytest.mark.parametrize("deck", ["examples/flat_sand.toml", "examples/sandwaves.toml"])
def test_compiled_loads_equal_the_python_load_set(deck):
    """The compiled load kernel and evaluate_loads call the same laws: equal to rounding.

    Measured: 0 and 5e-17 relative; tolerance 1e-12 catches any law or sign left out.
    """
    scenario = ploughsim.load_scenario(deck)
    model = build_plough_model(scenario)
    assert compiled_case(model)
    geometry, constants = model.geometry, body_constants(model.geometry)
    steady = ploughsim.steady_state(scenario, model)
    q = np.zeros(11)
    q[: len(steady.coordinates)] = steady.coordinates
    trench = TrenchProfile(q[0], q[2], slope=0.0, cross_slope=0.0, start_y=float(q[1]))
    trench.record(q[0] + 0.01, q[2] - 0.01, q[1], 0.0)
    arrays = load_model_arrays(geometry, constants)
    rng = np.random.default_rng(0)
    line = model.towline
    for _ in range(3):
        state = q + rng.normal(size=11) * 0.01
        rates = rng.normal(size=11) * 0.05
        rates[0] += model.speed
        positions, rotations, _, velocities, angular_velocities, _ = tree_kinematics(
            state, rates, *_tree(geometry)
        )
        commands = (steady.depth_cylinder_command + 0.01, steady.depth_cylinder_command - 0.02)
        steering = model.steering_cylinder_commanded_lengths()
        vessel, vessel_velocity = np.asarray(steady.vessel_position), np.array([model.speed, 0, 0])
        motions = [BodyMotion(velocities[b], angular_velocities[b]) for b in range(6)]
        expected = evaluate_loads(
            model,
            configuration(geometry, state),
            motions,
            trench.floor_height,
            commands,
            vessel,
            vessel_velocity,
            steering,
        )
        forces, torques, _ = plough_loads(
            positions,
            rotations,
            velocities,
            angular_velocities,
            arrays,
            law_parameters(model),
            model.heel_and_share.seabed.table,
            (trench._x, trench._z, trench._y, trench._cross),
            trench._count,
            trench.slope,
            np.array([*commands, *steering]),
            np.array([line.stiffness, line.unstretched_length, line.damping, line.payout_rate]),
            vessel,
            vessel_velocity,
        )
        assert np.abs(forces - expected.force).max() <= 1e-12 * np.abs(expected.force).max()
        assert np.abs(torques - expected.torque).max() <= 1e-12 * np.abs(expected.torque).max()


def _both_engines(scenario):
    return {
        engine: ploughsim.simulate(scenario.with_changes({"solver.engine": engine}))
        for engine in ("exudyn", "compiled")
    }


def _scales(reference):
    """The scale of each compared output: its largest magnitude in the reference run; for
    outputs that are nominally zero (roll, steering thrust on a straight tow) the scale of
    their kind (pitch; the depth-cylinder thrust)."""
    largest = {name: float(np.abs(reference[name].values).max()) for name in COMPARED}
    largest["roll"] = largest["pitch"]
    largest["steering_cylinder_force"] = largest["depth_cylinder_force"]
    return largest


def _assert_histories_agree(runs):
    reference, compiled = runs["exudyn"].data, runs["compiled"].data
    assert runs["exudyn"].completed and runs["compiled"].completed
    np.testing.assert_allclose(compiled.time.values, reference.time.values, rtol=0, atol=1e-9)
    for name, scale in _scales(reference).items():
        difference = compiled[name].values - reference[name].values
        assert np.abs(difference).max() <= 5e-3 * scale, name
        assert abs(compiled[name].values.mean() - reference[name].values.mean()) <= 1e-3 * scale


@pytest.fixture(scope="module")
def flat_runs(flat_sand):
    return _both_engines(flat_sand.with_changes({"solver.duration": 20.0}))


def test_flat_sand_towing_matches_exudyn(flat_runs):
    """Every recorded time within 0.5 % of scale, means within 0.1 % (issue 13's bar), and
    within 1e-6 of scale: on steady towing both engines integrate the same equations with
    the same scheme and one Newton correction a step.

    Measured over 20 s at 10 ms: tow 9e-14, depth 4e-16, pitch 4e-14, skid-arm joint
    force 5e-10, cylinders 3e-11 of scale. The 1e-6 bar caught accepting the predictor
    without a correction (joint force 4e-4 off).
    """
    _assert_histories_agree(flat_runs)
    reference, compiled = flat_runs["exudyn"].data, flat_runs["compiled"].data
    for name, scale in _scales(reference).items():
        assert np.abs(compiled[name].values - reference[name].values).max() <= 1e-6 * scale


def test_sandwave_response_matches_exudyn(flat_sand):
    """Sandwaves (40 m x 1 m from x = 6 m): the same bar while the skids ride the waves.

    Measured over 20 s: tow 5e-6, depth 3e-8, pitch 9e-7, joint force 1.5e-4, depth
    cylinder 8e-5 of scale (where the shoe points touch down and lift off each wave).
    """
    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {"seabed.sandwaves": SANDWAVES, "solver.duration": 20.0}
    )
    _assert_histories_agree(_both_engines(scenario))


def test_compiled_engine_matches_hand_statics():
    """The joint reactions (from the solved accelerations) within 1 % of the hand statics."""
    scenario = point_contact_scenario(**{"solver.engine": "compiled"})
    expected = closed_form(scenario, ploughsim.steady_state(scenario))
    results = ploughsim.simulate(scenario)
    assert results.completed
    settled = results.data.isel(time=slice(-100, None)).mean("time")
    tension, normal, thrust, on_arm, _ = expected
    assert_settled_matches_hand_statics(settled, tension, normal, thrust, on_arm)


def test_compiled_runs_are_bitwise_repeatable(flat_runs, flat_sand):
    again = ploughsim.simulate(
        flat_sand.with_changes({"solver.duration": 20.0, "solver.engine": "compiled"})
    )
    first = flat_runs["compiled"].data
    for name in COMPARED:
        np.testing.assert_array_equal(first[name].values, again.data[name].values)


def test_energy_audit_balances_on_the_compiled_engine(flat_runs):
    """Towline work = dissipation + stored change, as for Exudyn (tests/test_dynamics.py)."""
    assert_energy_balances(flat_runs["compiled"].data)


@pytest.mark.parametrize(
    ("deck", "changes"),
    [
        ("examples/flat_sand.toml", {"plough.skids.shoe_mount": "rigid"}),
        # MoorDyn's line: its held force in the compiled step, exchanged from the
        # compiled loop between rows (tests/test_dynamic_line_fast_path.py)
        ("examples/towline_comparison.toml", {}),
        # in heave: the exchange from the Python co-simulation, the held force compiled
        ("examples/towline_comparison.toml", {"vessel.heave_amplitude": "1 m"}),
    ],
    ids=["rigid shoes", "dynamic MoorDyn line", "dynamic MoorDyn line in heave"],
)
def test_variants_match_exudyn(deck, changes):
    """Rigid shoes (pitch coordinates held) and a MoorDyn line, 10 s, same bar.

    Measured: rigid shoes 2e-10 of scale at most; dynamic line joint force 3e-5, depth
    cylinder 5e-6, the rest below 3e-7 (the same with the line's Python load path before);
    in 1 m of heave joint force 6e-4, depth cylinder 9e-5, tow force 2.4e-5.
    """
    scenario = ploughsim.load_scenario(deck).with_changes({**changes, "solver.duration": 10.0})
    _assert_histories_agree(_both_engines(scenario))


def test_the_recorder_takes_the_compiled_steps_element_loads_and_rows_are_unchanged(
    monkeypatch,
):
    """The compiled step hands its shoe and heel-and-share loads to the recorder (as the
    Exudyn adapter does): they are taken at every step after the first, and every output
    is bitwise what the recorder's own evaluation of the laws gives (measured: equal)."""
    from ploughsim.engine.reduced import evaluations

    scenario = ploughsim.load_scenario("examples/sandwaves.toml").with_changes(
        {"seabed.sandwaves": SANDWAVES, "solver.duration": 5.0, "solver.engine": "compiled"}
    )
    taken = []
    handing = evaluations.CompiledEvaluations.matching

    def counted(self, *arguments):
        load = handing(self, *arguments)
        taken.append(load is not None)
        return load

    monkeypatch.setattr(evaluations.CompiledEvaluations, "matching", counted)
    handed = ploughsim.simulate(scenario).data
    assert sum(taken) >= len(taken) - 3  # all but the initial state's three elements
    monkeypatch.setattr(evaluations.CompiledEvaluations, "matching", lambda self, *a: None)
    evaluated = ploughsim.simulate(scenario).data
    for name, values in handed.data_vars.items():
        np.testing.assert_array_equal(values.values, evaluated[name].values, err_msg=name)


#: The issue's canonical runs not covered above, 20 s each. Largest difference at any
#: recorded time, measured (2026-12-24, of scale): flat clay 5.7e-10, onshore 2.7e-10,
#: slope along (3 deg) 1.3e-4 and across (4 deg) 3.4e-8, heave with the elastic line
#: 2.1e-3, route following without sensor noise 2.6e-10 (all the skid-arm joint force,
#: where shoe points touch down and lift off; the other channels far below).
CANONICAL = {
    "flat clay": ("examples/flat_clay.toml", {}),
    "onshore": ("examples/onshore_field_trial.toml", {}),
    "slope along": (
        "examples/flat_sand.toml",
        {"seabed.kind": "slope", "seabed.longitudinal_slope": "3 deg"},
    ),
    "slope across": (
        "examples/flat_sand.toml",
        {"seabed.kind": "slope", "seabed.transverse_slope": "4 deg"},
    ),
    "heave, elastic line": (
        "examples/flat_sand.toml",
        {"vessel.heave_amplitude": "1 m", "vessel.heave_period": "6 s"},
    ),
    "route following, no sensor noise": (
        "examples/route_following.toml",
        {
            "control.steering.position_sensor.noise": 0.0,
            "control.steering.heading_sensor.noise": 0.0,
        },
    ),
}


@pytest.mark.parametrize("case", list(CANONICAL), ids=list(CANONICAL))
def test_canonical_runs_match_exudyn(case):
    """Issue 13's bar (every recorded time within 0.5 % of scale, means within 0.1 %)."""
    deck, changes = CANONICAL[case]
    scenario = ploughsim.load_scenario(deck).with_changes({**changes, "solver.duration": 20.0})
    _assert_histories_agree(_both_engines(scenario))


def test_route_following_with_sensor_noise_matches_exudyn_at_a_tight_newton_tolerance():
    """With the example's sensor noise (5 cm, 0.1 deg, seeded) the steering servo follows a
    noisy command, so its force and the skid-arm joint force chatter by their whole scale
    between steps (10-20 Hz). Round-off between the engines then grows by the Newton
    tolerance: at the default 100 N the joint force differs by 3.6 % of scale at some
    recorded time (and Exudyn against itself by 3.5 % when its tolerance is tightened),
    at 1 N and at 0.1 N by 4.7e-3 (measured; means 3e-6), the other channels by 7.7e-5 at
    most. So: at 1 N, the issue's bar on every channel but those two, which get 1 % at
    every time and the issue's 0.1 % on their means. A drift between the engines (a wrong
    steering law, delay or sensor seed) moves the cross-track path and every channel.
    """
    scenario = ploughsim.load_scenario("examples/route_following.toml").with_changes(
        {"solver.duration": 20.0, "solver.newton_absolute_tolerance": 1.0}
    )
    runs = _both_engines(scenario)
    reference, compiled = runs["exudyn"].data, runs["compiled"].data
    chattering = {"skid_arm_joint_force", "steering_cylinder_force"}
    for name, scale in _scales(reference).items():
        difference = compiled[name].values - reference[name].values
        bar = 1e-2 if name in chattering else 5e-3
        assert np.abs(difference).max() <= bar * scale, name
        assert abs(compiled[name].values.mean() - reference[name].values.mean()) <= 1e-3 * scale
