"""The Exudyn path's fast co-simulation: Python at the recorded instants only.

For the common run -- the Exudyn engine with every law in its one compiled loads function
(:attr:`ploughsim.engine.exudyn_adapter.ExudynPlough.node_loads`), fixed depth and
steering commands (no controller, no schedule), a vessel straight on along x at its set
speed with no heave, motion series or bollard pull, no winch -- the co-simulation before
a step whose row is not kept only checks the run, extends the trench, integrates the
energy audit and moves the vessel. Exudyn's pre-step hands those steps to one compiled
call each (:func:`ploughsim.engine.exudyn_steps.co_simulated_node_step`, which calls the compiled
engine's fast path's per-state function,
:func:`ploughsim.engine.reduced.co_simulated_steps.co_simulate_state`), and the
recorder (:class:`ploughsim.cosimulation.recorder.Recorder`) takes the recorded instants
and any state where something happens (a check that fires, the ride-out event, a full
trench buffer), so events, messages and rows are the Python path's. A stop request
(Ctrl-C) is polled before every step and handed to the recorder at once, so a stopped
run keeps the rows the Python path would.
"""

from __future__ import annotations

import numpy as np

from ploughsim.cosimulation.compiled_loop import vessel_values
from ploughsim.cosimulation.divergence import OVERTURN_ANGLE, RUNAWAY_SPEED_FACTOR
from ploughsim.cosimulation.recorder import Recorder
from ploughsim.cosimulation.step import CoSimulationStep
from ploughsim.engine.exudyn_adapter import ExudynPlough
from ploughsim.engine.exudyn_steps import co_simulated_node_step
from ploughsim.engine.reduced import co_simulated_steps as steps_module
from ploughsim.engine.reduced.plough_loads import law_parameters

#: False runs every step's co-simulation in Python (the reference the tests compare with).
ENABLED = True


def exudyn_loop_applies(engine, step: CoSimulationStep) -> bool:
    """Whether an Exudyn run's co-simulation between recorded instants can run compiled."""
    return (
        ENABLED
        and isinstance(engine, ExudynPlough)
        and engine.node_loads is not None
        and not step.closed_loop.active
        and step.winch is None
        and step.vessel.straight_at_constant_speed
        and engine.vessel_motion == step.vessel.motion
        and step.settings.record_every > 1
    )


class CompiledBetweenRows:
    """Exudyn's ``between(time)`` callback: each unrecorded step's co-simulation compiled.

    The co-simulation's state (trench count, vessel station, the audit's last powers) is
    held in small arrays while steps run compiled, and handed back to the Python objects
    before Python takes a state (:meth:`finish`).

    Parameters
    ----------
    engine
        The Exudyn engine (:func:`exudyn_loop_applies` holds).
    recorder
        The run's recorder.
    """

    def __init__(self, engine: ExudynPlough, recorder: Recorder):
        step = recorder.step
        self.engine, self.recorder, self.step = engine, recorder, step
        self.laws = law_parameters(step.model)
        self.checks = np.array([OVERTURN_ANGLE, RUNAWAY_SPEED_FACTOR, step.model.speed, 0.0])
        self.every = recorder.record_every
        self.time_step = engine.settings.time_step
        self._index = 0  # of the coming step
        self._live = False  # whether the arrays below hold the co-simulation's state
        self._pending = 0  # compiled steps the recorder has not counted yet
        self._trench_count = np.zeros(1, dtype=np.int64)
        self._vessel = np.zeros(steps_module.VESSEL_COUNT)
        self._last_powers = np.zeros(4)
        self._last_power_time = np.zeros(1)

    def __call__(self, time: float) -> bool:
        index = self._index
        self._index += 1
        stop = self.recorder.stop
        if index % self.every == 0 or (stop is not None and stop.requested):
            # Python takes the recorded instants, and a stop request at once (the
            # recorder polls it and ends the run as interrupted, as on the Python path)
            self.finish()
            return False
        if not self._live:
            self._take_up()
        engine, trench = self.engine, self.step.trench
        loads = engine.node_loads
        coordinates, rates = engine.node_coordinates()
        if not co_simulated_node_step(
            coordinates,
            rates,
            loads.reference,
            loads.constants,
            self.laws,
            loads.inputs(time),
            time,
            self.time_step,
            self._trench_count,
            self._vessel,
            self.step.audit.works,
            self._last_powers,
            self._last_power_time,
            self.checks,
        ):
            self.finish()
            return False
        trench.count = int(self._trench_count[0])
        vessel = self._vessel
        self.step.vessel.move_to(
            vessel[steps_module.STATION],
            vessel[steps_module.STATION_TIME],
            vessel[steps_module.SPEED],
            vessel[steps_module.PULL],
        )
        self._pending += 1
        return True

    def _take_up(self) -> None:
        """Read the co-simulation's state from its Python objects."""
        step = self.step
        self._vessel[:] = vessel_values(step)
        last_powers, last_time = step.audit.last_powers
        self._last_powers[:] = last_powers
        self._last_power_time[0] = last_time
        self._trench_count[0] = step.trench.count
        self.checks[-1] = 1.0 if step.ridden_out else 0.0
        self._live = True

    def finish(self) -> None:
        """Hand the co-simulation's state back to its Python objects and count the
        compiled steps (before Python takes a state, and at the run's end)."""
        if self._live:
            self.step.audit.continue_from(self._last_powers, self._last_power_time[0])
            self._live = False
        if self._pending:
            self.recorder.count_compiled_steps(self._pending)
            self._pending = 0


def run_exudyn_loop(engine: ExudynPlough, recorder: Recorder) -> str | None:
    """Integrate to the end time as ``engine.run(recorder)`` would, with the unrecorded
    steps' co-simulation compiled; returns the engine's failure message or None."""
    between = CompiledBetweenRows(engine, recorder)
    try:
        return engine.run(recorder, between)
    finally:
        between.finish()
