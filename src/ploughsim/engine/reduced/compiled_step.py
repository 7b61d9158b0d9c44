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

from ploughsim.engine.reduced.compiled import compiled, compiled_inline
from ploughsim.engine.reduced.dense_lu import lu_factor, lu_solve
from ploughsim.engine.reduced.equations import (
    COORDINATES,
    KINEMATICS_SIZE,
    kinematics_views,
    motion_residual_into,
    reactions_from_cg_accelerations,
    tree_kinematics_into,
)
from ploughsim.engine.reduced.integrator import (
    DIFFERENCE_STEP,
    MAXIMUM_HALVINGS,
    MAXIMUM_ITERATIONS,
)
from ploughsim.engine.reduced.plough_loads import SHARE_OUTPUTS, plough_loads_into

# indices of the work counters (NewtonStatistics order)
STEPS, SUBSTEPS, ITERATIONS, MATRICES, EVALUATIONS = range(5)
# Newton's vectors in its workspace (rows of a (7, 11) array)
_X, _Q, _RATES, _ALGORITHMIC, _BASE, _CORRECTION, _SHIFTED = range(7)
# floats of an evaluation workspace besides the kinematics and the heel heights: force,
# torque (6, 3), elements (4, 14), vessel (2, 3), CG accelerations (6, 3), residual (11,)
_EVALUATION_SIZE = KINEMATICS_SIZE + 18 + 18 + 4 * SHARE_OUTPUTS + 6 + 18 + COORDINATES
# floats of a step's outputs: state (4, 11), hinges and pins (2, 3), elements (4, 14)
_OUTPUT_SIZE = 4 * COORDINATES + 6 + 6 + 4 * SHARE_OUTPUTS


def iteration_storage(size: int = COORDINATES) -> tuple[np.ndarray, np.ndarray]:
    """The ``matrix`` and ``matrix_step`` arrays :func:`advance` keeps between calls.

    ``matrix`` (size, size) holds the LU factors of the kept iteration matrix
    (:func:`ploughsim.engine.reduced.dense_lu.lu_factor`), ``matrix_step`` (1 + size,)
    the step size it was formed for (0: none yet), then its row interchanges.
    """
    return np.zeros((size, size)), np.zeros(1 + size)


@compiled
def evaluation_workspace(heel_count):
    """Zeroed arrays of one residual evaluation (:func:`residual_into`), from one
    allocation: (kinematics (:func:`~ploughsim.engine.reduced.equations.kinematics_views`),
    force (6, 3), torque (6, 3), elements (4, 14), heel heights (heel_count,), vessel
    position and velocity (2, 3), CG accelerations (6, 3), residual (11,))."""
    buffer = np.zeros(_EVALUATION_SIZE + heel_count)
    kinematics = kinematics_views(buffer[:KINEMATICS_SIZE])
    at = KINEMATICS_SIZE
    force = buffer[at : at + 18].reshape((6, 3))
    torque = buffer[at + 18 : at + 36].reshape((6, 3))
    at += 36
    elements = buffer[at : at + 4 * SHARE_OUTPUTS].reshape((4, SHARE_OUTPUTS))
    at += 4 * SHARE_OUTPUTS
    heights = buffer[at : at + heel_count]
    at += heel_count
    vessel = buffer[at : at + 6].reshape((2, 3))
    cg_accelerations = buffer[at + 6 : at + 24].reshape((6, 3))
    result = buffer[at + 24 : at + 24 + COORDINATES]
    return kinematics, force, torque, elements, heights, vessel, cg_accelerations, result


@compiled
def predict(q, rates, accelerations, algorithmic, x, step, coefficients):
    """Coordinates, rates and algorithmic accelerations at the step's end for ``x``."""
    new_q = np.empty(q.size)
    new_rates = np.empty(q.size)
    new_algorithmic = np.empty(q.size)
    predict_into(
        q, rates, accelerations, algorithmic, x, step, coefficients, new_q, new_rates,
        new_algorithmic,
    )  # fmt: skip
    return new_q, new_rates, new_algorithmic


@compiled_inline
def predict_into(
    q, rates, accelerations, algorithmic, x, step, coefficients, new_q, new_rates,
    new_algorithmic,
):  # fmt: skip
    """:func:`predict` into the last three arrays, element by element in the same order."""
    alpha_m, alpha_f = coefficients[0], coefficients[1]
    gamma, beta = coefficients[2], coefficients[3]
    for k in range(q.size):
        algorithmic_k = (
            alpha_f * accelerations[k] - alpha_m * algorithmic[k] + (1.0 - alpha_f) * x[k]
        ) / (1.0 - alpha_m)
        new_algorithmic[k] = algorithmic_k
        position = q[k] + step * rates[k] + step**2 * ((0.5 - beta) * algorithmic[k])
        new_q[k] = position + step**2 * beta * algorithmic_k
        rate = rates[k] + step * ((1.0 - gamma) * algorithmic[k])
        new_rates[k] = rate + step * gamma * algorithmic_k


@compiled
def step_loads(system, inputs, kinematics, time):
    """Forces and torques (6, 3) on the bodies at ``kinematics`` and ``time`` [N, N m], and
    the elements' outputs (:func:`plough_loads`)."""
    force = np.empty((6, 3))
    torque = np.empty((6, 3))
    elements = np.empty((4, SHARE_OUTPUTS))
    heights = np.empty(system[8][3].shape[0])
    vessel = np.empty((2, 3))
    step_loads_into(system, inputs, kinematics, time, force, torque, elements, heights, vessel)
    return force, torque, elements


@compiled_inline
def step_loads_into(system, inputs, kinematics, time, force, torque, elements, heights, vessel):
    """:func:`step_loads` into ``force``, ``torque``, ``elements``; ``heights`` (heel
    points,) and ``vessel`` (2, 3) are scratch. The vessel moves linearly in the step."""
    positions, rotations, _, velocities, angular_velocities, _ = kinematics[:6]
    _loads_at(
        system[8], system[9], system[10], inputs, positions, rotations, velocities,
        angular_velocities, time, force, torque, elements, heights, vessel,
    )  # fmt: skip


@compiled_inline
def _loads_at(
    arrays, laws, terrain, inputs, positions, rotations, velocities, angular_velocities, time,
    force, torque, elements, heights, vessel,
):  # fmt: skip
    # step_loads_into with only the arrays the loads need (each array crossing a call
    # costs two atomic reference counts)
    trench, trench_count, trench_slope, commands, line, vessel_states, vessel_times = inputs
    fraction = (time - vessel_times[0]) / vessel_times[1]
    for axis in range(3):
        start, end = vessel_states[0, axis], vessel_states[2, axis]
        vessel[0, axis] = start + fraction * (end - start)
        start, end = vessel_states[1, axis], vessel_states[3, axis]
        vessel[1, axis] = start + fraction * (end - start)
    plough_loads_into(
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
        vessel[0],
        vessel[1],
        force,
        torque,
        elements,
        heights,
    )


@compiled
def residual(system, inputs, q, rates, x, time):
    """r = M x + c - Q at (q, rates, t) [N, N m]; locked rows are r = x. Also the kinematics
    and the forces, for the reactions, and the elements' outputs, for the recorder."""
    evaluation = evaluation_workspace(system[8][3].shape[0])
    residual_into(system, inputs, q, rates, x, time, evaluation)
    kinematics, force, _, elements, _, _, _, result = evaluation
    return result, kinematics[:6], force, elements


@compiled_inline
def residual_into(system, inputs, q, rates, x, time, evaluation):
    """:func:`residual` into ``evaluation`` (:func:`evaluation_workspace`): its residual,
    and the kinematics, loads and CG accelerations it was formed from. The equations of
    motion without the mass matrix
    (:func:`~ploughsim.engine.reduced.equations.motion_residual_into`)."""
    ancestors, pivot, hinges, pins, centres, masses, inertias, locked = system[:8]
    kinematics, force, torque, elements, heights, vessel, cg_accelerations, result = evaluation
    tree_kinematics_into(q, rates, ancestors, pivot, hinges, pins, kinematics)
    positions, rotations, jacobians, velocities, angular_velocities, bias = kinematics[:6]
    _loads_at(
        system[8], system[9], system[10], inputs, positions, rotations, velocities,
        angular_velocities, time, force, torque, elements, heights, vessel,
    )  # fmt: skip
    motion_residual_into(
        rotations,
        jacobians,
        angular_velocities,
        bias,
        ancestors,
        centres,
        masses,
        inertias,
        force,
        torque,
        x,
        result,
        cg_accelerations,
    )
    for k in range(result.size):
        if locked[k]:
            result[k] = x[k]


@compiled_inline
def _largest(values):
    # max |v|, NaN if any value is not finite
    largest = 0.0
    for value in values:
        if not np.isfinite(value):
            return np.nan
        largest = max(largest, abs(value))
    return largest


@compiled
def newton(
    system, inputs, state, time, step, coefficients, tolerance, matrix, matrix_step, work,
    evaluation, vectors, out_state, hinges, pins,
):  # fmt: skip
    """Newton on one step; True when it converged, with the new state (4, 11) written in
    ``out_state`` and the joint reactions in ``hinges``, ``pins``; the accepted state's
    element outputs are then ``evaluation``'s (:func:`evaluation_workspace`).

    ``state`` is (4, 11): coordinates, rates, accelerations, algorithmic accelerations;
    ``out_state`` may be the same array (it is written only once converged).
    ``matrix`` (11, 11) and ``matrix_step`` (12,) keep the LU factors of the iteration
    matrix, the step it was formed for and its row interchanges between calls (modified
    Newton; ``matrix_step[0]`` 0 means none; :func:`iteration_storage`); ``work`` counts
    the work; ``vectors`` (7, 11) is scratch.
    """
    q, rates, accelerations, algorithmic = state[0], state[1], state[2], state[3]
    masses = system[5]
    x, new_q, new_rates = vectors[_X], vectors[_Q], vectors[_RATES]
    new_algorithmic, base = vectors[_ALGORITHMIC], vectors[_BASE]
    correction, shifted = vectors[_CORRECTION], vectors[_SHIFTED]
    _, force, _, _, _, _, cg_accelerations, r = evaluation
    pivots = matrix_step[1:]
    x[:] = accelerations
    end = time + step
    rebuilt = False
    previous = np.inf
    for iteration in range(MAXIMUM_ITERATIONS):
        predict_into(
            q, rates, accelerations, algorithmic, x, step, coefficients, new_q, new_rates,
            new_algorithmic,
        )  # fmt: skip
        residual_into(system, inputs, new_q, new_rates, x, end, evaluation)
        work[EVALUATIONS] += 1
        size = _largest(r)
        if not np.isfinite(size):
            break
        # at least one correction: the predictor's residual may sit just under the
        # tolerance step after step, and that bias adds up on light, slow modes
        if size <= tolerance and iteration > 0:
            reactions_from_cg_accelerations(masses, force, cg_accelerations, hinges, pins)
            out_state[0], out_state[1], out_state[2] = new_q, new_rates, x
            out_state[3] = new_algorithmic
            return True
        if matrix_step[0] != step or (size > 0.5 * previous and not rebuilt):
            # no matrix for this step size, or a stale one that no longer contracts
            base[:] = r
            gain = step**2 * coefficients[3] * (1.0 - coefficients[1]) / (1.0 - coefficients[0])
            increment = DIFFERENCE_STEP / gain
            for column in range(x.size):
                shifted[:] = x
                shifted[column] += increment
                predict_into(
                    q, rates, accelerations, algorithmic, shifted, step, coefficients, new_q,
                    new_rates, new_algorithmic,
                )  # fmt: skip
                residual_into(system, inputs, new_q, new_rates, shifted, end, evaluation)
                for row in range(x.size):
                    matrix[row, column] = (r[row] - base[row]) / increment
                work[EVALUATIONS] += 1
            work[MATRICES] += 1
            rebuilt = True
            if not lu_factor(matrix, pivots):
                matrix_step[0] = 0.0  # singular: none kept, and this step fails
                break
            matrix_step[0] = step
            r[:] = base
        previous = size
        work[ITERATIONS] += 1
        lu_solve(matrix, pivots, r, correction)
        for k in range(x.size):
            x[k] -= correction[k]
    return False


@compiled
def step_workspace(system):
    """One step's workspace: (evaluation (:func:`evaluation_workspace`), Newton's vectors
    (7, 11)), then its outputs (state (4, 11), hinges (2, 3), pins (2, 3))."""
    vectors = np.zeros((7, COORDINATES))
    outputs = np.zeros(_OUTPUT_SIZE - 4 * SHARE_OUTPUTS)
    state = outputs[: 4 * COORDINATES].reshape((4, COORDINATES))
    hinges = outputs[4 * COORDINATES : 4 * COORDINATES + 6].reshape((2, 3))
    pins = outputs[4 * COORDINATES + 6 :].reshape((2, 3))
    return evaluation_workspace(system[8][3].shape[0]), vectors, state, hinges, pins


@compiled
def advance(system, inputs, state, time, step, coefficients, tolerance, matrix, matrix_step, work):
    """The state after ``step`` from ``time``: (converged, state, hinges, pins, elements).

    A step whose Newton fails is never accepted: it is taken again as 2, 4, ... up to
    ``2**MAXIMUM_HALVINGS`` sub-steps from its start. ``matrix``, ``matrix_step``: the
    kept iteration matrix (:func:`iteration_storage`); ``work`` the counters.
    """
    workspace = step_workspace(system)
    converged = advance_in(
        system, inputs, state, time, step, coefficients, tolerance, matrix, matrix_step, work,
        workspace,
    )  # fmt: skip
    evaluation, _, new_state, hinges, pins = workspace
    if not converged:
        return False, state, np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((4, SHARE_OUTPUTS))
    return True, new_state, hinges, pins, evaluation[3].copy()


@compiled
def advance_in(
    system, inputs, state, time, step, coefficients, tolerance, matrix, matrix_step, work,
    workspace,
):  # fmt: skip
    """:func:`advance` in a ``workspace`` (:func:`step_workspace`): True when converged,
    with the new state, hinges and pins in the workspace's outputs, the elements in its
    evaluation's. ``state`` must not be the workspace's own state: a step that is split
    starts again from it."""
    evaluation, vectors, out_state, hinges, pins = workspace
    if matrix_step.shape[0] < 1 + matrix.shape[0]:
        # the row interchanges live after the step size (no bounds checks in compiled code)
        raise ValueError("matrix_step must hold 1 + 11 floats: use iteration_storage()")
    for halvings in range(MAXIMUM_HALVINGS + 1):
        count = 2**halvings
        sub_step = step / count
        converged = True
        for index in range(count):
            start = state if index == 0 else out_state
            converged = newton(
                system,
                inputs,
                start,
                time + index * sub_step,
                sub_step,
                coefficients,
                tolerance,
                matrix,
                matrix_step,
                work,
                evaluation,
                vectors,
                out_state,
                hinges,
                pins,
            )
            if not converged:
                break
        if converged:
            work[STEPS] += 1
            if count > 1:
                work[SUBSTEPS] += count
            return True
    return False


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
    workspace = step_workspace(system)
    current = state.copy()
    states = np.empty((4, 3))
    times = np.empty(2)
    step_inputs = (trench, trench_count, trench_slope, commands, line, states, times)
    for index in range(count):
        start = time + index * step
        for axis in range(3):
            states[0, axis] = origin[axis] + velocity[axis] * (start - time)
            states[1, axis] = velocity[axis]
            states[2, axis] = origin[axis] + velocity[axis] * (start + step - time)
            states[3, axis] = velocity[axis]
        times[0], times[1] = start, step
        converged = advance_in(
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
            workspace,
        )
        if not converged:
            return index, current
        current[:] = workspace[2]
    return count, current
