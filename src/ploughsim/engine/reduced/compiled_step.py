"""One time step of the plough, entirely compiled: generalised-alpha, Newton, sub-steps.

The scheme, the Newton iteration and the sub-stepping are those of
:mod:`ploughsim.engine.reduced.integrator` (see its docstring for the equations), here in
one compiled call per step with the loads of :func:`plough_loads`, for the models where
every law is compiled (:func:`ploughsim.engine.reduced.plough_loads.compiled_case`).

``system`` is the run's constant tuple (ancestors, pivot, hinges, pins, centres of
gravity, masses, inertias, locked coordinates, the load model's arrays, the law
parameters, the terrain table); ``inputs`` the step's (trench columns, trench count,
trench slope, commands, line, vessel states (4, 3): position and velocity at the step's
start and end, vessel times (2,): the step's start and length). The vessel moves linearly
between the two states within a step (exact for a vessel at constant velocity; sub-steps
of a heaving vessel see its chord).
"""

from __future__ import annotations

import numpy as np

from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.equations import (
    generalised_forces,
    joint_reactions,
    mass_matrix_and_bias,
    tree_kinematics,
)
from ploughsim.engine.reduced.integrator import (
    DIFFERENCE_STEP,
    MAXIMUM_HALVINGS,
    MAXIMUM_ITERATIONS,
)
from ploughsim.engine.reduced.plough_loads import SHARE_OUTPUTS, plough_loads

# indices of the work counters (NewtonStatistics order)
STEPS, SUBSTEPS, ITERATIONS, MATRICES, EVALUATIONS = range(5)


@compiled
def predict(q, rates, accelerations, algorithmic, x, step, coefficients):
    """Coordinates, rates and algorithmic accelerations at the step's end for ``x``."""
    alpha_m, alpha_f = coefficients[0], coefficients[1]
    gamma, beta = coefficients[2], coefficients[3]
    new_algorithmic = (alpha_f * accelerations - alpha_m * algorithmic + (1.0 - alpha_f) * x) / (
        1.0 - alpha_m
    )
    new_q = q + step * rates + step**2 * ((0.5 - beta) * algorithmic)
    new_q = new_q + step**2 * beta * new_algorithmic
    new_rates = rates + step * ((1.0 - gamma) * algorithmic)
    new_rates = new_rates + step * gamma * new_algorithmic
    return new_q, new_rates, new_algorithmic


@compiled
def step_loads(system, inputs, kinematics, time):
    """Forces and torques (6, 3) on the bodies at ``kinematics`` and ``time`` [N, N m], and
    the elements' outputs (:func:`plough_loads`)."""
    arrays, laws, terrain = system[8], system[9], system[10]
    trench, trench_count, trench_slope, commands, line, vessel_states, vessel_times = inputs
    positions, rotations, _, velocities, angular_velocities, _ = kinematics
    fraction = (time - vessel_times[0]) / vessel_times[1]
    vessel_position = vessel_states[0] + fraction * (vessel_states[2] - vessel_states[0])
    vessel_velocity = vessel_states[1] + fraction * (vessel_states[3] - vessel_states[1])
    return plough_loads(
        positions,
        rotations,
        velocities,
        angular_velocities,
        arrays,
        laws,
        terrain,
        trench,
        trench_count,
        trench_slope,
        commands,
        line,
        vessel_position,
        vessel_velocity,
    )


@compiled
def residual(system, inputs, q, rates, x, time):
    """r = M x + c - Q at (q, rates, t) [N, N m]; locked rows are r = x. Also the kinematics
    and the forces, for the reactions, and the elements' outputs, for the recorder."""
    ancestors, pivot, hinges, pins, centres, masses, inertias, locked = system[:8]
    kinematics = tree_kinematics(q, rates, ancestors, pivot, hinges, pins)
    _, rotations, jacobians, _, angular_velocities, bias = kinematics
    mass_matrix, velocity_forces = mass_matrix_and_bias(
        rotations, jacobians, angular_velocities, bias, centres, masses, inertias
    )
    forces, torques, elements = step_loads(system, inputs, kinematics, time)
    result = mass_matrix @ x + velocity_forces - generalised_forces(jacobians, forces, torques)
    for k in range(result.size):
        if locked[k]:
            result[k] = x[k]
    return result, kinematics, forces, elements


@compiled
def newton(system, inputs, state, time, step, coefficients, tolerance, matrix, matrix_step, work):
    """Newton on one step; returns (converged, new state (4, 11), hinges, pins, elements).

    ``state`` is (4, 11): coordinates, rates, accelerations, algorithmic accelerations.
    ``matrix`` (11, 11) and ``matrix_step`` (1,) hold the iteration matrix between calls
    (modified Newton; ``matrix_step[0]`` 0 means none); ``work`` counts the work.
    """
    q, rates, accelerations, algorithmic = state[0], state[1], state[2], state[3]
    centres, masses = system[4], system[5]
    x = accelerations.copy()
    end = time + step
    rebuilt = False
    previous = np.inf
    new_state = np.empty((4, q.size))
    for iteration in range(MAXIMUM_ITERATIONS):
        new_q, new_rates, new_algorithmic = predict(
            q, rates, accelerations, algorithmic, x, step, coefficients
        )
        r, kinematics, forces, elements = residual(system, inputs, new_q, new_rates, x, end)
        work[EVALUATIONS] += 1
        size = np.max(np.abs(r))
        if not np.isfinite(size):
            break
        # at least one correction: the predictor's residual may sit just under the
        # tolerance step after step, and that bias adds up on light, slow modes
        if size <= tolerance and iteration > 0:
            new_state[0], new_state[1], new_state[2], new_state[3] = (
                new_q,
                new_rates,
                x,
                new_algorithmic,
            )
            _, rotations, jacobians, _, angular_velocities, bias = kinematics
            hinges, pins = joint_reactions(
                rotations, jacobians, angular_velocities, bias, centres, masses, forces, x
            )
            return True, new_state, hinges, pins, elements
        if matrix_step[0] != step or (size > 0.5 * previous and not rebuilt):
            # no matrix for this step size, or a stale one that no longer contracts
            gain = step**2 * coefficients[3] * (1.0 - coefficients[1]) / (1.0 - coefficients[0])
            increment = DIFFERENCE_STEP / gain
            for column in range(x.size):
                shifted = x.copy()
                shifted[column] += increment
                shifted_q, shifted_rates, _ = predict(
                    q, rates, accelerations, algorithmic, shifted, step, coefficients
                )
                shifted_r = residual(system, inputs, shifted_q, shifted_rates, shifted, end)[0]
                matrix[:, column] = (shifted_r - r) / increment
                work[EVALUATIONS] += 1
            matrix_step[0] = step
            work[MATRICES] += 1
            rebuilt = True
        previous = size
        work[ITERATIONS] += 1
        x = x - np.linalg.solve(matrix, r)
    return False, state, np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((4, SHARE_OUTPUTS))


@compiled
def advance(system, inputs, state, time, step, coefficients, tolerance, matrix, matrix_step, work):
    """The state after ``step`` from ``time``: (converged, state, hinges, pins, elements).

    A step whose Newton fails is never accepted: it is taken again as 2, 4, ... up to
    ``2**MAXIMUM_HALVINGS`` sub-steps from its start.
    """
    for halvings in range(MAXIMUM_HALVINGS + 1):
        count = 2**halvings
        sub_step = step / count
        current = state
        hinges = np.zeros((2, 3))
        pins = np.zeros((2, 3))
        elements = np.zeros((4, SHARE_OUTPUTS))
        converged = True
        for index in range(count):
            converged, current, hinges, pins, elements = newton(
                system,
                inputs,
                current,
                time + index * sub_step,
                sub_step,
                coefficients,
                tolerance,
                matrix,
                matrix_step,
                work,
            )
            if not converged:
                break
        if converged:
            work[STEPS] += 1
            if count > 1:
                work[SUBSTEPS] += count
            return True, current, hinges, pins, elements
    return False, state, np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((4, SHARE_OUTPUTS))


@compiled
def run_steps(
    system, inputs, state, time, step, count, coefficients, tolerance, matrix, matrix_step, work
):
    """``count`` steps in one compiled call, the vessel moving at constant velocity.

    The engine's own floor (benchmarks/compiled_engine_speed.py): the trench, commands
    and line stay as ``inputs`` has them (no co-simulation between steps), the vessel tow
    point moves on from ``inputs``' start state at its start velocity. Returns
    (steps taken, state).
    """
    trench, trench_count, trench_slope, commands, line, vessel_states, _ = inputs
    origin, velocity = vessel_states[0], vessel_states[1]
    current = state
    for index in range(count):
        start = time + index * step
        states = np.empty((4, 3))
        states[0] = origin + velocity * (start - time)
        states[1] = velocity
        states[2] = origin + velocity * (start + step - time)
        states[3] = velocity
        times = np.array([start, step])
        step_inputs = (trench, trench_count, trench_slope, commands, line, states, times)
        converged, current, _, _, _ = advance(
            system,
            step_inputs,
            current,
            start,
            step,
            coefficients,
            tolerance,
            matrix,
            matrix_step,
            work,
        )
        if not converged:
            return index, current
    return count, current
