"""Time-domain simulation of a scenario: steady start, integration, recording, checks.

The run starts from the steady towing solution (skids on, not in, the seabed; share at
depth; every body moving at the tow speed), so the implicit solver never starts from an
unbalanced state. Before every step the engine calls the recorder
(:mod:`ploughsim.cosimulation.recorder`): the co-simulation step reads the state, runs
the controllers and moves vessel, winch and line on, and one row of the output table
(:mod:`ploughsim.recording.variables`) is filled from it.
"""

from __future__ import annotations

import os

from tqdm.auto import tqdm

from ploughsim.build.plough_model import record_interval
from ploughsim.closed_loop import ClosedLoop
from ploughsim.cosimulation.compiled_loop import compiled_loop_applies, run_compiled_loop
from ploughsim.cosimulation.exudyn_loop import exudyn_loop_applies, run_exudyn_loop
from ploughsim.cosimulation.recorder import INTERRUPTED, Recorder
from ploughsim.cosimulation.run_start import prepare_run_start
from ploughsim.cosimulation.settings import CoSimulationSettings
from ploughsim.cosimulation.step import CoSimulationStep
from ploughsim.deck.loader import Scenario
from ploughsim.engine.exudyn_adapter import EngineSettings, ExudynPlough
from ploughsim.engine.reduced import CompiledEngineSettings, ReducedPlough
from ploughsim.interruption import StopRequest
from ploughsim.model.trench import TrenchProfile
from ploughsim.model.winch import Winch
from ploughsim.output.stream import RunStream
from ploughsim.results import Results

#: Names other modules and tests take from here.
__all__ = ["INTERRUPTED", "Recorder", "record_interval", "simulate"]


def simulate(
    scenario: Scenario,
    progress: bool = False,
    stream_to: str | os.PathLike[str] | None = None,
    stop: StopRequest | None = None,
) -> Results:
    """Run the scenario in the time domain and return its results.

    A run that diverges stops with ``termination`` set to the reason and keeps what it
    computed up to then; ride-out is reported as an event, not an error.

    Parameters
    ----------
    scenario
        The validated scenario.
    progress
        Whether to show a progress bar.
    stream_to
        NetCDF file to stream the results to while running (created or overwritten; the
        returned Dataset is read lazily from it), or None to keep them in memory.
    stop
        Polled before every step; once it is set the run stops with ``termination``
        ``"interrupted"`` and keeps what it computed.

    Raises
    ------
    OSError
        If a chunk of results could not be written to ``stream_to`` (the run stops).
    """
    start = prepare_run_start(scenario)
    model, run_model, steady = start.model, start.run_model, start.steady
    compiled = model.solver.engine == "compiled"
    settings = (CompiledEngineSettings if compiled else EngineSettings)(
        model.solver.time_step,
        model.solver.duration,
        model.solver.spectral_radius,
        model.solver.newton_absolute_tolerance,
        model.solver.hinges,
    )
    tip = steady.coordinates[:3]
    # behind the start the trench continues the steady state's floor (steady_floor)
    slope_x, slope_y = model.seabed.gradient(float(tip[0]), float(tip[1]))
    trench = TrenchProfile(
        tip[0], tip[2], slope=float(slope_x), cross_slope=float(slope_y), start_y=float(tip[1])
    )
    engine = (ReducedPlough if compiled else ExudynPlough)(
        run_model,
        steady.coordinates,
        (steady.depth_cylinder_command,) * 2,
        steady.vessel_position,
        trench.floor_height,
        settings,
        vessel_motion=start.vessel.motion,
    )
    closed_loop = ClosedLoop(run_model, steady, engine)
    steps = int(round(settings.duration / settings.time_step))
    bar = tqdm(total=steps, unit="step", desc="simulating", disable=not progress, leave=False)
    stream = RunStream(scenario, settings, trench, stream_to)
    step = CoSimulationStep(
        run_model,
        engine,
        trench,
        closed_loop,
        start.vessel,
        Winch.from_settings(run_model.winch),
        CoSimulationSettings.from_model(run_model),
        stream.events,
    )
    recorder = Recorder(step, stream, bar, stop)
    recorder.events.extend(start.events)
    try:
        if compiled_loop_applies(engine, step):  # Python only at the recorded instants
            failure = run_compiled_loop(engine, recorder)
        elif exudyn_loop_applies(engine, step):  # the same, around Exudyn's own steps
            failure = run_exudyn_loop(engine, recorder)
        else:
            failure = engine.run(recorder)
        if recorder.output_error is not None:
            raise recorder.output_error
        if failure is not None and recorder.termination != INTERRUPTED:
            recorder.termination = f"diverged: {failure}"
        elif recorder.termination == "completed":
            recorder.final = True  # the last state: record it, advance nothing
            recorder(engine.state(engine.current_time()))
        recorder.store_last_row()
    finally:
        bar.close()
        start.close()
    return Results(stream.finish(recorder.termination), steady, stream.path)
