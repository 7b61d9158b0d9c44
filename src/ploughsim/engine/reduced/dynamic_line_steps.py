r"""The steps between two recorded instants with a dynamic (MoorDyn) line, in one call.

The fast path of :mod:`ploughsim.engine.reduced.co_simulated_steps` for a run whose line
is MoorDyn's: before every step the line is advanced by MoorDyn-C's own ``MoorDyn_Step``,
called from the compiled code (no Python between steps), exactly as the Python path's
co-simulation exchanges with it (:meth:`ploughsim.cosimulation.step.CoSimulationStep.
advance`): staggered, one exchange behind. At the state of time :math:`t_k`

1. the ends' positions and velocities go to MoorDyn (the bridle
   :math:`\mathbf p_0 + R\,\mathbf r`, :math:`\mathbf v_0 + \boldsymbol\omega \times
   R\,\mathbf r`; the tow point on its straight track, as the co-simulation moves it),
   shifted into MoorDyn's frame (:math:`z_{MoorDyn} = z - h_{water}`), and MoorDyn
   integrates the line over :math:`[t_k, t_k + h]` at its own internal step;
2. its force on the plough at :math:`t_k + h` is held on the plough over the engine step
   (``LINE_FORCE``), and the force held over the step before is the line's force at
   :math:`t_k` for the energy audit (``LINE_START_FORCE``);
3. the co-simulation and the engine step of
   :func:`~ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps` follow (one
   step).

A state the co-simulation hands back to Python (a run check that fires, the first
ride-out, a full trench buffer) is handed back *before* the line is advanced, so that
the Python path makes the one exchange of that step; so is every recorded instant
(every ``every`` steps): a dynamic line's row is Python's
(:class:`ploughsim.cosimulation.recorder.Recorder`), its touchdown distance read off
MoorDyn's node positions and its vessel-end force off MoorDyn's end forces, which the
compiled rows (:mod:`~ploughsim.engine.reduced.row_channels`) do not have. A MoorDyn
step that fails stops the call (``MOORDYN_FAILED``).
"""

from __future__ import annotations

from ploughsim.engine.reduced.co_simulated_steps import (
    DONE,
    PYTHON_STATE,
    SPEED,
    START_X,
    START_Y,
    STATION,
    STATION_TIME,
    _needs_python,
    co_simulated_steps_in,
    steps_workspace,
)
from ploughsim.engine.reduced.co_simulated_steps import HEIGHT as TRACK_HEIGHT
from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.equations import tree_kinematics_into
from ploughsim.engine.reduced.plough_loads import LINE_FORCE, LINE_START_FORCE, bridle_motion

#: How :func:`dynamic_line_steps` ended beyond co_simulated_steps' endings (``DONE``...
#: ``ROWS_FULL``): MoorDyn's step returned an error (its code is in ``exchange[3, 0]``).
MOORDYN_FAILED = 4
#: Rows of the ``exchange`` array (4, 6): MoorDyn's end positions (bridle, then tow
#: point, MoorDyn frame), their velocities, the end forces it returned, and scratch
#: (time and step passed to MoorDyn, then the time of the last exchange, -1 if none).
POSITIONS, VELOCITIES, FORCES, SCRATCH = range(4)


@compiled
def dynamic_line_steps(
    moordyn_step,
    moordyn_system,
    water_depth,
    exchange,
    tow_point,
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
    """Exchange with the MoorDyn line and take one co-simulated step, up to ``count`` times.

    Parameters
    ----------
    moordyn_step
        MoorDyn-C's ``MoorDyn_Step`` (:func:`ploughsim.engine.moordyn_line.moordyn_c_step`).
    moordyn_system
        The address of the line's MoorDyn system; its coupled points are the bridle (1) and
        the tow point (2).
    water_depth
        MoorDyn's frame shift [m].
    exchange
        (4, 6) scratch and outputs (``POSITIONS``... rows); ``exchange[SCRATCH, 2]`` is set
        to the time of the last exchange made [s] (-1 if none).
    tow_point
        The bridle on the plough body, body frame [m].
    line
        The ``line`` vector of a dynamic line (``LINE_HELD`` set), updated in place with
        each exchange's forces.
    system ... route
        As for :func:`~ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps`.

    Returns
    -------
    tuple
        (steps taken, how it ended, state, hinge forces, pin forces, elements), as
        :func:`~ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps`, or
        ``MOORDYN_FAILED``.
    """
    ancestors, pivot, hinges_local, pins_local = system[0], system[1], system[2], system[3]
    x_column = trench_columns[0]
    # the state, reactions and elements of the last accepted step, moved on in place by
    # co_simulated_steps_in in one workspace for the call
    current = state.copy()
    joints = reactions.copy()
    hinges, pins = joints[0], joints[1]
    current_elements = elements.copy()
    workspace = steps_workspace(system)
    kinematics = workspace[1]
    exchange[SCRATCH, 2] = -1.0
    for taken in range(count):
        time = (first_index + taken) * step
        tree_kinematics_into(
            current[0], current[1], ancestors, pivot, hinges_local, pins_local, kinematics
        )
        positions, rotations, _, velocities, angular_velocities, _, _, _ = kinematics
        # the co-simulation's own tests of this state, before the line moves on; a
        # recorded instant is Python's too (the row's touchdown and vessel-end force are
        # read off MoorDyn's nodes and end forces there)
        stations = trench_count[0]
        full = stations == x_column.shape[0] and positions[0, 0] > x_column[stations - 1]
        recorded = (first_index + taken) % every == 0
        if (
            recorded
            or full
            or _needs_python(positions, rotations, velocities, current_elements, checks)
        ):
            return taken, PYTHON_STATE, current, hinges, pins, current_elements
        bridle, bridle_velocity = bridle_motion(
            positions[0], rotations[0], velocities[0], angular_velocities[0], tow_point
        )
        station = vessel[STATION] + vessel[SPEED] * (time - vessel[STATION_TIME])
        tow = (vessel[START_X] + station, vessel[START_Y] + 0.0, vessel[TRACK_HEIGHT])
        for axis in range(3):
            exchange[POSITIONS, axis] = bridle[axis]
            exchange[POSITIONS, 3 + axis] = tow[axis]
            exchange[VELOCITIES, axis] = bridle_velocity[axis]
            exchange[VELOCITIES, 3 + axis] = 0.0
        exchange[POSITIONS, 2] -= water_depth
        exchange[POSITIONS, 5] -= water_depth
        exchange[VELOCITIES, 3] = vessel[SPEED]
        exchange[SCRATCH, 0], exchange[SCRATCH, 1] = time, step
        status = moordyn_step(
            moordyn_system,
            exchange[POSITIONS].ctypes.data,
            exchange[VELOCITIES].ctypes.data,
            exchange[FORCES].ctypes.data,
            exchange[SCRATCH, 0:1].ctypes.data,
            exchange[SCRATCH, 1:2].ctypes.data,
        )
        if status != 0:
            exchange[SCRATCH, 0] = status
            return taken, MOORDYN_FAILED, current, hinges, pins, current_elements
        exchange[SCRATCH, 2] = time
        for axis in range(3):
            line[LINE_START_FORCE + axis] = line[LINE_FORCE + axis]
            line[LINE_FORCE + axis] = exchange[FORCES, axis]
        # the kinematics are computed again there, into the same workspace: the values
        # read above are not needed after this call
        stepped, ending = co_simulated_steps_in(
            system, trench_columns, trench_count, trench_slope, commands, line, current,
            current_elements, joints, first_index + taken, step, 1, coefficients, tolerance, matrix,
            matrix_step, work, vessel, works, last_powers, last_power_time, checks, rows,
            row_count, every, held, route, workspace,
        )  # fmt: skip
        if ending != DONE:
            return taken + stepped, ending, current, hinges, pins, current_elements
    return count, DONE, current, hinges, pins, current_elements
