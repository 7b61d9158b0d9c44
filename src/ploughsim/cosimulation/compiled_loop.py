"""The fast path of a run: Python only at the recorded instants, compiled steps between.

For the common run -- the compiled engine with every law compiled, fixed depth and
steering commands (no controller, no schedule), a vessel straight on along x at its set
speed with no heave, motion series or bollard pull, no winch, a straight elastic or
rigid line -- the co-simulation between two recorded rows only extends the trench,
integrates the energy audit, checks the run and moves the vessel. Those steps run in one
compiled call (:func:`ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps`),
with the same arithmetic, so the results are those of the Python path to round-off;
Python (:class:`ploughsim.cosimulation.recorder.Recorder`) takes the recorded instants
(every ``output.record_period``) and any state where something happens: a check that
fires, the ride-out event, a full trench buffer, a step that does not converge.

What differs from the Python path: a stop request (Ctrl-C) is polled at the recorded
instants only, and a run interrupted there keeps no row between two recorded instants.
"""

from __future__ import annotations

import numpy as np

from ploughsim.cosimulation.divergence import OVERTURN_ANGLE, RUNAWAY_SPEED_FACTOR
from ploughsim.cosimulation.recorder import Recorder
from ploughsim.cosimulation.step import CoSimulationStep
from ploughsim.engine.reduced import ReducedPlough
from ploughsim.engine.reduced.co_simulated_steps import PYTHON_STATE, STEP_FAILED
from ploughsim.engine.reduced.plough import non_convergence

#: False runs every step's co-simulation in Python (the reference the tests compare with).
ENABLED = True


def compiled_loop_applies(engine, step: CoSimulationStep) -> bool:
    """Whether a run's co-simulation between recorded instants can run compiled."""
    return (
        ENABLED
        and isinstance(engine, ReducedPlough)
        and engine.compiled
        and not step.closed_loop.active
        and step.winch is None
        and step.vessel.straight_at_constant_speed
        and engine.vessel_motion == step.vessel.motion
        and step.settings.record_every > 1
    )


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
    start = np.asarray(vessel.track.start, float)
    index = 0
    python_state = True
    while index < steps:
        time = index * time_step
        if python_state or index % every == 0:
            if not recorder(engine.state(time)):
                return None
            if not engine._advance(time, time_step):
                return non_convergence(time, time_step)
            index += 1
            engine.time = index * time_step
            python_state = False
            continue
        count = min(steps, (index // every + 1) * every) - index
        station, station_time = vessel.station
        vessel_state = np.array(
            [station, station_time, vessel.speed, start[0], start[1], vessel.height]
        )
        last_powers, last_time = audit.last_powers
        last_power_time = np.array([last_time])
        trench_count = np.array([trench.count], dtype=np.int64)
        checks[-1] = 1.0 if step.ridden_out else 0.0
        taken, ending = engine.co_simulated_steps(
            index,
            count,
            (trench_count, vessel_state, audit.works, last_powers, last_power_time, checks),
        )
        trench.count = int(trench_count[0])
        vessel.move_to(vessel_state[0], vessel_state[1])
        audit.continue_from(last_powers, last_power_time[0])
        recorder.count_compiled_steps(taken)
        index += taken
        if ending == STEP_FAILED:
            # that state's row is the one worth keeping; its co-simulation, done once
            # already, is taken again unchanged (no station ahead, no time elapsed)
            time = index * time_step
            if not recorder(engine.state(time)):
                return None
            return non_convergence(time, time_step)
        python_state = ending == PYTHON_STATE
    return None
