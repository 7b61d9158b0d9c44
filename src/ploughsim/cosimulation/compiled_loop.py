"""The fast path of a run: Python only where something happens, compiled steps and rows between.

For the common run -- the compiled engine with every law compiled, fixed depth and
steering commands (no controller, no schedule), a vessel straight on along x at its set
speed with no heave, motion series or bollard pull, no winch, a straight elastic or
rigid line -- the co-simulation between two Python instants only extends the trench,
integrates the energy audit, checks the run, moves the vessel and writes the recorded
rows. Those steps run in one compiled call
(:func:`ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps`), with the same
arithmetic, so the results are those of the Python path to round-off; the rows
(:func:`ploughsim.engine.reduced.row_channels.row_channels`, every ``output.record_period``)
go into a preallocated block that is handed to the run's stream when full
(:meth:`ploughsim.output.stream.RunStream.append_block`). Python
(:class:`ploughsim.cosimulation.recorder.Recorder`) takes the first state and any state
where something happens: a check that fires, the ride-out event, a full trench buffer, a
step that does not converge. With a dynamic (MoorDyn) line (level, at constant speed)
the compiled calls run between recorded instants and the rows are Python's
(:mod:`ploughsim.engine.reduced.dynamic_line_steps`).

What differs from the Python path: a stop request (Ctrl-C) is polled once a compiled call
(`CALL_STEPS` steps at most, or a block of `BLOCK_ROWS` rows), and a run interrupted there
keeps no row between two recorded instants.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.cosimulation.divergence import OVERTURN_ANGLE, RUNAWAY_SPEED_FACTOR
from ploughsim.cosimulation.recorder import INTERRUPTED, Recorder
from ploughsim.cosimulation.step import EPISODE_GAP, CoSimulationStep
from ploughsim.engine.coupled_towline import CoupledDynamicTowline
from ploughsim.engine.reduced import ReducedPlough
from ploughsim.engine.reduced import co_simulated_steps as steps_module
from ploughsim.engine.reduced import row_channels as row
from ploughsim.engine.reduced.co_simulated_steps import PYTHON_STATE, STEP_FAILED
from ploughsim.engine.reduced.plough import non_convergence

#: False runs every step's co-simulation in Python (the reference the tests compare with).
ENABLED = True
#: Rows written in compiled code before they go to the stream: 200 rows, 200 s of a run
#: at a 1 s record period.
BLOCK_ROWS = 200
#: Most steps in one compiled call, so that a stop request and the progress bar are seen
#: every second or so of wall time whatever the record period (200 s at a 20 ms step).
CALL_STEPS = 10_000


def compiled_loop_applies(engine, step: CoSimulationStep) -> bool:
    """Whether a run's co-simulation between recorded instants can run compiled."""
    return (
        ENABLED
        and isinstance(engine, ReducedPlough)
        and engine.compiled
        and not step.closed_loop.active
        and step.winch is None
        and step.vessel.straight_without_series
        # a dynamic line's ends go to MoorDyn from a level tow point at constant speed
        # (engine/reduced/dynamic_line_steps.py): no heave, no bollard pull
        and (
            step.vessel.straight_at_constant_speed
            or not isinstance(step.model.towline, CoupledDynamicTowline)
        )
        and engine.vessel_motion == step.vessel.motion
        and step.settings.record_every > 1
    )


def held_values(step: CoSimulationStep) -> np.ndarray:
    """The row values the fast path holds fixed, as ``row_channels`` takes them (``HELD_*``)."""
    held = np.zeros(row.HELD_COUNT)
    signals = step.closed_loop.signals
    held[row.HELD_STEERING_COMMAND] = signals["steering_angle_command"]
    held[row.HELD_DEPTH_COMMAND] = signals["depth_cylinder_command"]
    held[row.HELD_ESTIMATED_DEPTH] = signals["estimated_share_depth"]
    held[row.HELD_TARGET_DEPTH] = signals["target_depth"]
    held[row.HELD_ACTUATOR_WORK] = step.closed_loop.actuator_work
    held[row.HELD_TOUCHDOWN] = step.touchdown_distance
    held[row.HELD_TOWLINE_LENGTH] = step.towline_length
    held[row.HELD_PAYOUT_RATE] = 0.0  # no winch on the fast path
    held[row.HELD_SET_SPEED] = step.vessel.set_speed
    held[row.HELD_START_X] = step.start_x
    heading = step.vessel.track.pose_at_station(step.vessel.station[0])[1]
    held[row.HELD_TRACK_COS], held[row.HELD_TRACK_SIN] = math.cos(heading), math.sin(heading)
    return held


def vessel_values(step: CoSimulationStep) -> np.ndarray:
    """The tow point as ``co_simulated_steps`` takes it (its ``vessel`` vector)."""
    vessel = step.vessel
    values = np.zeros(steps_module.VESSEL_COUNT)
    station, station_time = vessel.station
    start = np.asarray(vessel.track.start, float)
    values[steps_module.STATION : steps_module.HEIGHT + 1] = (
        station,
        station_time,
        vessel.speed,
        start[0],
        start[1],
        vessel.height,
    )
    if vessel.heave is not None:
        values[steps_module.HEAVE_AMPLITUDE] = vessel.heave.amplitude
        values[steps_module.HEAVE_OMEGA] = vessel.heave.omega
    drive = vessel.drive
    if drive is not None:
        values[steps_module.HAS_DRIVE : steps_module.RESPONSE_TIME + 1] = (
            1.0,
            drive.set_speed,
            drive.bollard_pull,
            drive.mass,
            drive.response_time,
        )
    values[steps_module.LIMITED_TIME] = step.pull_limited_time
    values[steps_module.EPISODE_GAP] = EPISODE_GAP
    values[steps_module.PULL] = vessel.pull
    return values


def run_compiled_loop(engine: ReducedPlough, recorder: Recorder) -> str | None:
    """Integrate to the end time as :meth:`ReducedPlough.run` with ``recorder`` would.

    Returns the engine's failure message, or None (the recorder's ``termination`` says
    whether the run completed).
    """
    step = recorder.step
    time_step = engine.settings.time_step
    steps = int(round(engine.settings.duration / time_step))
    every = recorder.record_every
    vessel, audit, trench = step.vessel, step.audit, step.trench
    checks = np.array([OVERTURN_ANGLE, RUNAWAY_SPEED_FACTOR, step.model.speed, 0.0])
    route = tuple(np.ascontiguousarray(part, float) for part in step.closed_loop.route.segments)
    rows = np.empty((BLOCK_ROWS, row.ROW_WIDTH))
    row_count = np.zeros(1, dtype=np.int64)
    # a dynamic line's rows are Python's: its compiled calls end at the recorded instants
    dynamic_line = isinstance(step.model.towline, CoupledDynamicTowline)

    def store_rows() -> None:
        recorder.store_block(rows[: row_count[0]])
        row_count[0] = 0

    index = 0
    python_state = True
    while index < steps:
        time = index * time_step
        if python_state:
            if not recorder(engine.state(time)):
                return None
            if not engine._advance(time, time_step):
                return non_convergence(time, time_step)
            index += 1
            engine.time = index * time_step
            python_state = False
            continue
        if recorder.stop is not None and recorder.stop.requested:
            recorder.termination = INTERRUPTED
            return None
        vessel_state = vessel_values(step)
        last_powers, last_time = audit.last_powers
        last_power_time = np.array([last_time])
        trench_count = np.array([trench.count], dtype=np.int64)
        checks[-1] = 1.0 if step.ridden_out else 0.0
        count = min(steps - index, CALL_STEPS)
        if dynamic_line:
            count = min(count, every - index % every)
        taken, ending = engine.co_simulated_steps(
            index,
            count,
            (
                trench_count,
                vessel_state,
                audit.works,
                last_powers,
                last_power_time,
                checks,
                rows,
                row_count,
                every,
                held_values(step),
                route,
            ),
        )
        trench.count = int(trench_count[0])
        vessel.move_to(
            vessel_state[steps_module.STATION],
            vessel_state[steps_module.STATION_TIME],
            vessel_state[steps_module.SPEED],
            vessel_state[steps_module.PULL],
        )
        step.pull_limited_time = vessel_state[steps_module.LIMITED_TIME]
        audit.continue_from(last_powers, last_power_time[0])
        store_rows()  # before any row Python writes
        recorder.count_compiled_steps(taken)
        index += taken
        if ending == STEP_FAILED:
            # that state's row is the one worth keeping; its co-simulation, done once
            # already, is taken again unchanged (no station ahead, no time elapsed)
            time = index * time_step
            if not recorder(engine.state(time)):
                return None
            return non_convergence(time, time_step)
        python_state = ending == PYTHON_STATE or (dynamic_line and index % every == 0)
        if recorder.output_error is not None:
            return None
    store_rows()
    return None
