"""The steps of a run in one compiled call, co-simulation and recorded rows included.

For the common run (compiled laws, fixed cylinder commands, a vessel on a straight track,
with a regular heave or a bollard-pull limit or neither, no winch, a straight elastic or
rigid line) the co-simulation does only these things per step, and
:func:`co_simulated_steps` does them here, in the order and with the arithmetic of the
Python path (:mod:`ploughsim.cosimulation.step`, :mod:`ploughsim.cosimulation.recorder`):

1. the run checks of :mod:`ploughsim.cosimulation.divergence` on the state at
   :math:`t_k` (a non-finite position, :math:`|\\theta|` or :math:`|\\phi|` beyond the
   overturn angle, a tip speed above :math:`f V + 1` m/s) and the first ride-out (share
   depth :math:`\\le 0`);
2. the vessel tow point at :math:`t_k` (:class:`ploughsim.vessel.VesselTowPoint`):
   station :math:`s = s_{k-1} + V (t_k - t_{k-1})`, position
   :math:`(x_0 + s, y_0, z_0 + A \\sin\\omega t_k)`, velocity
   :math:`(V, 0, A\\omega\\cos\\omega t_k)`, and the line's pull along the track;
3. the cut trench profile extended by the share tip at :math:`t_k`
   (:meth:`ploughsim.model.trench.TrenchProfile.record`: a station only where the tip
   is ahead of the last, with the bed's cross slope :math:`\\partial h/\\partial y` there);
4. the energy audit's works by the trapezoidal rule
   (:class:`ploughsim.cosimulation.energy_audit.EnergyAudit`):
   :math:`W \\mathrel{+}= \\tfrac12 (t_k - t_{k-1}) (P_k + P_{k-1})` with
   :math:`P = (P_{line}, -P_{soil}, -P_{friction}, P_{damping})`, where for a straight
   elastic line :math:`P_{line} = \\mathbf F_{plough} \\cdot \\mathbf v_{vessel}` (the
   vessel's work on the line) and the damping power sums the shoe, stop, heel, cylinder
   (:math:`c\\,\\dot L^2`) and line (:math:`c\\,\\dot\\delta^2` when taut) dampers;
5. at every ``every``-th step (a recorded instant) the row of outputs
   (:func:`ploughsim.engine.reduced.row_channels.row_channels`) into the next row of a
   preallocated block;
6. the vessel's speed for the coming step (:func:`ploughsim.laws.vessel.bollard_speed_law`
   with a bollard-pull drive);

then the engine step (:func:`ploughsim.engine.reduced.compiled_step.advance_in`, in one
workspace for the call: no step allocates its state or the step's arrays). Anything
that needs more than that (a check that fires, a ride-out event, a new bollard-pull
episode, a trench buffer that is full, a step that does not converge) stops the call, and
Python takes that state through its own path, so events, messages and the kept row are
Python's; a full block of rows stops it too (Python stores the block and calls again).

The limits of the checks are passed in (the co-simulation owns them); the engine cannot
import them (:mod:`ploughsim.layers`).
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.compiled_step import advance_in, step_workspace
from ploughsim.engine.reduced.equations import kinematics_workspace, tree_kinematics_into
from ploughsim.engine.reduced.plough_loads import (
    DEPTH_DAMPING,
    HAS_STOPS,
    LINE_DAMPING,
    LINE_START_FORCE,
    SHARE_ROW,
    STEERING_DAMPING,
    bridle_motion,
    held_line,
    shoe_stop,
    towline_at_bridle,
)
from ploughsim.engine.reduced.row_channels import cylinder_outputs, row_channels
from ploughsim.engine.reduced.soil_track import set_soil_row
from ploughsim.laws.terrain import terrain_point
from ploughsim.laws.vessel import bollard_speed_law, regular_heave_law

#: How :func:`co_simulated_steps` ended: all steps taken; stopped before the state it
#: returns (Python takes that state through its own path); that state's co-simulation
#: done but its step did not converge; or stopped before a recorded instant with the
#: block of rows full (Python stores it and calls again).
DONE, PYTHON_STATE, STEP_FAILED, ROWS_FULL = 0, 1, 2, 3
#: Indices of the ``vessel`` vector: station [m], time of the station [s], speed [m/s],
#: the track's start x and y and its height [m]; the regular heave's amplitude [m] (0:
#: none) and angular frequency [rad/s]; 1.0 with a bollard-pull drive, its set speed
#: [m/s], bollard pull [N], mass [kg] and response time [s], the time of the last step at
#: the bollard pull [s] and the gap that makes a new episode of it [s]; the pull [N].
(
    STATION, STATION_TIME, SPEED, START_X, START_Y, HEIGHT, HEAVE_AMPLITUDE, HEAVE_OMEGA,
    HAS_DRIVE, SET_SPEED, BOLLARD_PULL, MASS, RESPONSE_TIME, LIMITED_TIME, EPISODE_GAP, PULL,
) = range(16)  # fmt: skip
VESSEL_COUNT = 16
#: Indices of the ``checks`` vector: overturn angle [rad], runaway speed factor [-], tow
#: speed [m/s], and 1.0 once the ride-out was reported.
OVERTURN, RUNAWAY_FACTOR, TOW_SPEED, RIDDEN_OUT = range(4)
# the contact law's friction and damping power among its outputs (CONTACT_PARTS order)
_FRICTION_POWER, _DAMPING_POWER = 10, 11


@compiled
def audit_powers(system, commands, line, kinematics, elements, vessel_position, vessel_velocity):
    """The energy audit's powers (line, -soil, -friction, damping) at one state [W].

    As :func:`ploughsim.model.loads.evaluate_loads` and
    :meth:`ploughsim.cosimulation.energy_audit.EnergyAudit.integrate` sum them for a
    straight elastic line and no winch, in their order: friction of shoe 0, shoe 1, heel;
    damping of shoe 0 and its stop, shoe 1 and its stop, heel, the two depth and the two
    steering cylinders, then the line; for a dynamic line (``LINE_HELD``) the line's power
    is its work on the plough, :math:`\\mathbf F \\cdot \\mathbf v_{bridle}` with the force at
    this state, as the audit takes it for a line whose energy is not in it. ``elements``
    are the load kernel's outputs at this state
    (:func:`ploughsim.engine.reduced.plough_loads.plough_loads`).
    """
    arrays, laws = system[8], system[9]
    positions, rotations, _, velocities, angular_velocities, _ = kinematics
    friction = 0.0
    damping = 0.0
    for side in range(2):
        friction += elements[side, _FRICTION_POWER]
        damping += elements[side, _DAMPING_POWER]
        if laws[HAS_STOPS] != 0.0:
            damping += shoe_stop(rotations, angular_velocities, side, laws)[3]
    friction += elements[2, _FRICTION_POWER]
    damping += elements[2, _DAMPING_POWER]
    soil = elements[SHARE_ROW, 13]
    cylinders = cylinder_outputs(
        positions, rotations, velocities, angular_velocities, arrays, laws, commands
    )
    for side in range(2):
        damping += laws[DEPTH_DAMPING] * cylinders[side, 2] ** 2
    for side in range(2):
        damping += laws[STEERING_DAMPING] * cylinders[2 + side, 2] ** 2
    if held_line(line):  # a dynamic line: its work on the plough, at the bridle
        _, bridle_velocity = bridle_motion(
            positions[0], rotations[0], velocities[0], angular_velocities[0], arrays[4]
        )
        line_power = 0.0
        for axis in range(3):
            line_power += line[LINE_START_FORCE + axis] * bridle_velocity[axis]
        powers = np.empty(4)
        powers[0], powers[1], powers[2], powers[3] = line_power, -soil, -friction, damping
        return powers
    _, chord, tension, distance, stretch_rate = towline_at_bridle(
        positions[0], rotations[0], velocities[0], angular_velocities[0], arrays[4],
        vessel_position, vessel_velocity, line,
    )  # fmt: skip
    line_power = 0.0
    if tension > 0.0:
        for axis in range(3):
            line_power += tension * chord[axis] / distance * vessel_velocity[axis]
        if line[LINE_DAMPING] != 0.0:
            damping += line[LINE_DAMPING] * stretch_rate**2
    powers = np.empty(4)
    powers[0], powers[1], powers[2], powers[3] = line_power, -soil, -friction, damping
    return powers


@compiled
def _needs_python(positions, rotations, velocities, elements, checks) -> bool:
    """Whether a run check or the first ride-out fires at this state (Python reports it)."""
    for body in range(positions.shape[0]):
        for axis in range(3):
            if not np.isfinite(positions[body, axis]):
                return True
    if elements[SHARE_ROW, 0] <= 0.0 and checks[RIDDEN_OUT] == 0.0:
        return True
    body = rotations[0]
    # attitude_from_rotation's pitch and roll
    pitch = math.asin(max(-1.0, min(1.0, body[2, 0])))
    roll = math.atan2(body[2, 1], body[2, 2])
    if abs(pitch) > checks[OVERTURN] or abs(roll) > checks[OVERTURN]:
        return True
    speed = math.hypot(velocities[0, 0], velocities[0, 1])
    return speed > checks[RUNAWAY_FACTOR] * checks[TOW_SPEED] + 1.0


@compiled
def co_simulate_state(
    system,
    trench_columns,
    trench_count,
    commands,
    line,
    kinematics,
    elements,
    vessel,
    works,
    last_powers,
    last_power_time,
    checks,
    time,
    step,
):
    """The co-simulation of the state at ``time`` [s] (steps 1-4 and 6 of the module
    docstring) for both engines' fast paths: whether it was taken, and the tow point's
    position and velocity.

    The compiled engine (:func:`co_simulated_steps`) and the Exudyn engine
    (:func:`ploughsim.engine.exudyn_steps.co_simulated_node_step`) call it, so the run
    checks, the trench, the tow point and the energy audit between Python instants have
    one implementation.

    Parameters
    ----------
    system
        The compiled engine's constant tuple; only its model arrays [8], laws [9] and
        terrain [10] are read.
    trench_columns, trench_count
        As for :func:`co_simulated_steps`; the trench is extended here.
    commands, line
        Depth and steering cylinder commands [m]; the line (``LINE_*``).
    kinematics
        The tree kinematics at the state (positions, rotations, -, velocities, angular
        velocities, -), :func:`ploughsim.engine.reduced.equations.tree_kinematics` order.
    elements
        The load kernel's outputs at the state.
    vessel, works, last_powers, last_power_time, checks
        As for :func:`co_simulated_steps`; the tow point, the works and the last powers
        are moved on to ``time`` here.
    step
        The time step [s] (the bollard-pull drive's speed for the coming step).

    Returns
    -------
    tuple
        (False, -, -) if Python must take this state (a check or the first ride-out
        fires, the trench buffer is full, a new bollard-pull episode starts), nothing
        of the co-simulation changed but a trench station ahead; else (True, tow point
        position [m] (3,), velocity [m/s] (3,)) at ``time``.
    """
    positions, rotations, _, velocities, angular_velocities, _ = kinematics
    if _needs_python(positions, rotations, velocities, elements, checks):
        return False, np.empty(3), np.empty(3)
    x_column, z_column, y_column, cross_column = trench_columns
    tip = positions[0]
    last = trench_count[0] - 1
    if tip[0] > x_column[last]:
        if last + 1 == x_column.shape[0]:  # the profile makes room in Python
            return False, np.empty(3), np.empty(3)
        x_column[last + 1], z_column[last + 1] = tip[0], tip[2]
        y_column[last + 1] = tip[1]
        cross_column[last + 1] = terrain_point(system[10], tip[0], tip[1])[2]
        trench_count[0] += 1
    station = vessel[STATION] + vessel[SPEED] * (time - vessel[STATION_TIME])
    vessel_position = np.array([vessel[START_X] + station, vessel[START_Y] + 0.0, vessel[HEIGHT]])
    vessel_velocity = np.array([vessel[SPEED], 0.0, 0.0])
    if vessel[HEAVE_AMPLITUDE] != 0.0:
        rise, rate = regular_heave_law(vessel[HEAVE_AMPLITUDE], vessel[HEAVE_OMEGA], time)
        vessel_position[2] += rise
        vessel_velocity[2] += rate
    # the line's pull on the vessel along its track (heading +x), as pull_at takes it
    _, chord, tension, distance, _ = towline_at_bridle(
        positions[0], rotations[0], velocities[0], angular_velocities[0], system[8][4],
        vessel_position, vessel_velocity, line,
    )  # fmt: skip
    pull = 0.0
    if held_line(line):
        # a dynamic line pulls the vessel with MoorDyn's end force, which Python holds
        # (its fast path has no bollard-pull drive that would use it)
        pull = vessel[PULL]
    elif tension > 0.0:
        # the force on the vessel is -T d/|d|; its pull -(F . (1, 0)) is T d_x/|d|
        pull = max(0.0, tension * chord[0] / distance)
    limited = vessel[HAS_DRIVE] != 0.0 and pull >= vessel[BOLLARD_PULL]
    if limited and time - vessel[LIMITED_TIME] > vessel[EPISODE_GAP]:
        return False, np.empty(3), np.empty(3)  # an event
    powers = audit_powers(
        system, commands, line, kinematics, elements, vessel_position, vessel_velocity
    )
    interval = time - last_power_time[0]
    for audit in range(4):
        works[audit] += 0.5 * interval * (powers[audit] + last_powers[audit])
        last_powers[audit] = powers[audit]
    last_power_time[0] = time
    # the vessel on to the coming step (VesselTowPoint.update): its speed from the pull
    vessel[STATION], vessel[STATION_TIME], vessel[PULL] = station, time, pull
    if vessel[HAS_DRIVE] != 0.0:
        vessel[SPEED] = bollard_speed_law(
            vessel[SPEED], pull, step, vessel[SET_SPEED], vessel[BOLLARD_PULL],
            vessel[MASS], vessel[RESPONSE_TIME],
        )  # fmt: skip
        if limited:
            vessel[LIMITED_TIME] = time
    return True, vessel_position, vessel_velocity


@compiled
def co_simulated_steps(
    system,
    trench_columns,
    trench_count,
    trench_slope,
    commands,
    line,
    state,
    elements,
    reactions,
    first_index,
    step,
    count,
    coefficients,
    tolerance,
    matrix,
    matrix_step,
    work,
    vessel,
    works,
    last_powers,
    last_power_time,
    checks,
    rows,
    row_count,
    every,
    held,
    route,
):
    """Co-simulate and take up to ``count`` steps from the state at ``first_index * step``,
    writing the row of every recorded instant (every ``every`` steps) into ``rows``.

    Parameters
    ----------
    system
        The engine's constant tuple (:mod:`ploughsim.engine.reduced.compiled_step`).
    trench_columns, trench_count, trench_slope
        The trench profile's columns (x, floor z, tip y, cross slope) [m, -], filled to
        ``trench_count[0]`` (updated here) and its slope behind the start [-].
    commands, line
        Depth and steering cylinder commands [m]; the line (``LINE_*``), held fixed.
    state, elements, reactions
        The current state (4, 11), the load kernel's outputs at it and its joint reactions
        (hinge and pin forces, (2, 2, 3), world axes [N]); not changed (the call works on
        copies).
    first_index, step, count
        The current step's index, the step [s] and the most steps to take.
    coefficients, tolerance, matrix, matrix_step, work
        As for :func:`ploughsim.engine.reduced.compiled_step.advance`.
    vessel
        The tow point (``STATION``... indices); its station and time are updated here.
    works, last_powers, last_power_time
        The energy audit's works [J], its last powers [W] and their time (1,) [s],
        updated here.
    checks
        The run checks' limits (``OVERTURN``... indices).
    rows, row_count, every
        The block of recorded rows (n, :data:`~ploughsim.engine.reduced.row_channels.
        ROW_WIDTH`), filled to ``row_count[0]`` (updated here), and the steps between
        two recorded instants.
    held, route
        As for :func:`~ploughsim.engine.reduced.row_channels.row_channels`.

    Returns
    -------
    tuple
        (steps taken, how it ended (``DONE``, ``PYTHON_STATE``, ``ROWS_FULL``,
        ``STEP_FAILED``), state, hinge forces, pin forces, elements), the last four of
        the last accepted step.
    """
    current = state.copy()
    joints = reactions.copy()
    current_elements = elements.copy()
    taken, ending = co_simulated_steps_in(
        system, trench_columns, trench_count, trench_slope, commands, line, current,
        current_elements, joints, first_index, step, count, coefficients, tolerance,
        matrix, matrix_step, work, vessel, works, last_powers, last_power_time, checks,
        rows, row_count, every, held, route, steps_workspace(system),
    )  # fmt: skip
    return taken, ending, current, joints[0], joints[1], current_elements


@compiled
def steps_workspace(system):
    """The arrays :func:`co_simulated_steps_in` reuses from step to step: the engine step's
    workspace (:func:`~ploughsim.engine.reduced.compiled_step.step_workspace`), the
    kinematics at the current state (:func:`~ploughsim.engine.reduced.equations.
    kinematics_workspace`), the vessel's states over the step (4, 3) and the step's time
    and size (2,)."""
    return step_workspace(system), kinematics_workspace(), np.empty((4, 3)), np.empty(2)


@compiled
def co_simulated_steps_in(
    system, trench_columns, trench_count, trench_slope, commands, line, state, elements,
    reactions, first_index, step, count, coefficients, tolerance, matrix, matrix_step, work,
    vessel, works, last_powers, last_power_time, checks, rows, row_count, every, held, route,
    workspace,
):  # fmt: skip
    """:func:`co_simulated_steps` in place: ``state``, ``elements`` and ``reactions`` are
    moved on to the last accepted step, and every step is taken in ``workspace``
    (:func:`steps_workspace`), so that no step allocates its state, reactions, elements,
    kinematics or the engine step's workspace. Returns (steps taken, how it ended).
    """
    ancestors, pivot, hinges_local, pins_local = system[0], system[1], system[2], system[3]
    step_arrays, kinematics, vessel_states, times = workspace
    _, _, next_state, next_hinges, next_pins = step_arrays
    next_elements = step_arrays[0][3]
    hinges, pins = reactions[0], reactions[1]
    for taken in range(count):
        index = first_index + taken
        time = index * step
        recorded = index % every == 0
        if recorded and row_count[0] == rows.shape[0]:  # Python stores the block
            return taken, ROWS_FULL
        # an along-track soil's law at the tip (q[0] is the tip's x), as Python sets it
        set_soil_row(system[9], system[11], system[12], state[0][0])
        tree_kinematics_into(
            state[0], state[1], ancestors, pivot, hinges_local, pins_local, kinematics
        )
        taken_up, vessel_position, vessel_velocity = co_simulate_state(
            system, trench_columns, trench_count, commands, line, kinematics[:6], elements,
            vessel, works, last_powers, last_power_time, checks, time, step,
        )  # fmt: skip
        if not taken_up:
            return taken, PYTHON_STATE
        if recorded:
            row_channels(
                system, commands, line, kinematics[:6], elements, hinges, pins,
                vessel_position, vessel_velocity, time, works, held, route,
                rows[row_count[0]],
            )  # fmt: skip
            row_count[0] += 1
        vessel_states[0] = vessel_position
        vessel_states[1, 0], vessel_states[1, 1] = vessel[SPEED], 0.0
        vessel_states[1, 2] = vessel_velocity[2]
        vessel_states[2, 0] = vessel[START_X] + (
            vessel[STATION] + vessel[SPEED] * ((time + step) - time)
        )
        vessel_states[2, 1], vessel_states[2, 2] = vessel_position[1], vessel[HEIGHT]
        vessel_states[3, 0], vessel_states[3, 1], vessel_states[3, 2] = vessel[SPEED], 0.0, 0.0
        if vessel[HEAVE_AMPLITUDE] != 0.0:
            rise, rate = regular_heave_law(
                vessel[HEAVE_AMPLITUDE], vessel[HEAVE_OMEGA], time + step
            )
            vessel_states[2, 2] += rise
            vessel_states[3, 2] += rate
        times[0], times[1] = time, step
        # the trench count as this step sees it (co_simulate_state may have added one)
        inputs = (
            trench_columns, trench_count[0], trench_slope, commands, line, vessel_states,
            times,
        )  # fmt: skip
        converged = advance_in(
            system, inputs, state, time, step, coefficients, tolerance, matrix,
            matrix_step, work, step_arrays,
        )  # fmt: skip
        if not converged:
            if recorded:  # Python records this state again, its row included
                row_count[0] -= 1
            return taken, STEP_FAILED
        state[:] = next_state
        hinges[:] = next_hinges
        pins[:] = next_pins
        elements[:] = next_elements
    return count, DONE
