"""Time-domain simulation of a scenario: steady start, integration, recording, checks.

The run starts from the steady towing solution (skids on, not in, the seabed; share at
depth; every body moving at the tow speed), so the implicit solver never starts from an
unbalanced state. Before every step the engine calls the recorder
(:mod:`ploughsim.cosimulation.recorder`): the co-simulation step reads the state, runs
the controllers and moves vessel, winch and line on, and one row of the output table
(:mod:`ploughsim.recording.variables`) is filled from it.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np
from tqdm.auto import tqdm

from ploughsim.build.plough_model import build_plough_model, record_interval
from ploughsim.closed_loop import ClosedLoop
from ploughsim.cosimulation.recorder import INTERRUPTED, Recorder
from ploughsim.cosimulation.settings import CoSimulationSettings
from ploughsim.cosimulation.step import CoSimulationStep
from ploughsim.deck.loader import Scenario
from ploughsim.engine.coupled_towline import CoupledDynamicTowline, run_seafloor
from ploughsim.engine.exudyn_adapter import EngineSettings, ExudynPlough
from ploughsim.engine.reduced import CompiledEngineSettings, ReducedPlough
from ploughsim.interruption import StopRequest
from ploughsim.model.assembly import PloughModel
from ploughsim.model.slope_check import slope_warnings
from ploughsim.model.towing_limits import towing_limit_warnings
from ploughsim.model.towline import CatenaryTowline, tabulate_catenary_family
from ploughsim.model.trench import TrenchProfile
from ploughsim.model.winch import Winch
from ploughsim.output.stream import RunStream
from ploughsim.results import Results
from ploughsim.steady import SteadyState, steady_state
from ploughsim.vessel import VesselTowPoint, bollard_limited_start

#: Names other modules and tests take from here.
__all__ = ["INTERRUPTED", "Recorder", "record_interval", "simulate"]

#: Vertical span margin of a heaving catenary's table beyond the tow point's heave: the
#: bridle's own rise and fall with pitch and depth (a fraction of the rise, and at least) [m].
HEAVE_TABLE_MARGIN = (0.01, 0.5)


def _time_domain_model(
    scenario: Scenario, model: PloughModel, steady: SteadyState, vessel: VesselTowPoint
) -> PloughModel:
    """The towline of the time domain: MoorDyn for a dynamic line, else a fast law.

    A catenary is swapped for its pre-solved table (MoorPy is too slow per call): one
    vertical span in still water, a family of levels over the heave when the tow point
    heaves; a dynamic line is settled between the steady vessel and bridle positions.
    """
    deck = scenario.deck
    if deck.towline.kind == "dynamic":
        output = deck.towline.moordyn_output
        if output is not None and scenario.source is not None:
            output = scenario.source.parent / output
        route = np.asarray(deck.vessel.route or [(0.0, 0.0)], float)
        seafloor = run_seafloor(
            model.seabed.height,
            steady.loads.parts["bridle_position"],
            steady.vessel_position,
            2.0 * deck.vessel.speed * deck.solver.duration,  # surge and route slack
            (float(route[:, 1].min()), float(route[:, 1].max())),
        )
        line = CoupledDynamicTowline.from_deck(
            deck.towline, deck.seabed, deck.solver.time_step, output, seafloor
        )
        line.start(steady.vessel_position, steady.loads.parts["bridle_position"])
        return dataclasses.replace(model, towline=line)
    if not isinstance(model.towline, CatenaryTowline):
        return model
    bridle = steady.loads.parts["bridle_position"]
    span = float(np.hypot(*(steady.vessel_position - bridle)[:2]))
    rise = float(steady.vessel_position[2] - bridle[2])
    spans = (0.8 * span, min(1.2 * span, model.towline.length * 1.01))
    heave = vessel.vertical_motion_extent()
    if heave == 0.0:
        return dataclasses.replace(model, towline=model.towline.tabulate(rise, spans))
    margin = heave + max(HEAVE_TABLE_MARGIN[0] * rise, HEAVE_TABLE_MARGIN[1])
    family = tabulate_catenary_family(model.towline, (rise - margin, rise + margin), spans)
    return dataclasses.replace(model, towline=family)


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
    deck = scenario.deck
    model = build_plough_model(scenario)
    steady = steady_state(scenario, model)
    start_events, set_speed_steady = [], steady
    run_scenario = scenario  # the scenario the model is built from
    limited = bollard_limited_start(scenario, steady)
    if limited is not None:  # the vessel cannot keep its speed: start where it settles
        at_speed, steady = limited
        model, run_scenario = build_plough_model(at_speed), at_speed
        start_events.append(
            {
                "kind": "bollard_pull_limit",
                "time": 0.0,
                "distance": 0.0,
                "message": f"the bollard pull holds {at_speed.deck.vessel.speed * 3600:.0f} m/h "
                f"of the set {deck.vessel.speed * 3600:.0f} m/h: the run starts in steady "
                f"towing at that speed",
            }
        )
    vessel = VesselTowPoint.from_scenario(
        scenario, steady.vessel_position, initial_speed=model.speed
    )
    run_model = _time_domain_model(run_scenario, model, steady, vessel)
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
        vessel_motion=vessel.motion,
    )
    closed_loop = ClosedLoop(run_scenario, run_model, steady, engine)
    steps = int(round(settings.duration / settings.time_step))
    bar = tqdm(total=steps, unit="step", desc="simulating", disable=not progress, leave=False)
    stream = RunStream(scenario, settings, trench, stream_to)
    step = CoSimulationStep(
        run_model,
        engine,
        trench,
        closed_loop,
        vessel,
        Winch.from_deck(deck.towline),
        CoSimulationSettings.from_model(run_model),
        stream.events,
    )
    recorder = Recorder(step, stream, bar, stop)
    recorder.events.extend(start_events)
    for message in slope_warnings(model, float(steady.coordinates[0])):
        recorder.events.append(
            {"kind": "slope_limit", "time": 0.0, "distance": 0.0, "message": message}
        )
    for message in towing_limit_warnings(deck, set_speed_steady):
        recorder.events.append(
            {"kind": "towing_limit", "time": 0.0, "distance": 0.0, "message": message}
        )
    try:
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
        if isinstance(run_model.towline, CoupledDynamicTowline):
            run_model.towline.close()
    return Results(stream.finish(recorder.termination), steady, stream.path)
