"""Where a run starts: the model, its steady state, the vessel and the time-domain towline.

``ploughsim run`` and ``ploughsim check`` both go through :func:`prepare_run_start`, so
check reaches the verdict run would (every refusal run makes before its first step is
made here), and the two cannot drift apart.

The run starts from the steady towing solution at the set speed; when the vessel's
bollard pull cannot hold that speed, from the steady state at the speed it can hold
(:func:`ploughsim.vessel.bollard_limited_start`). The towline of the time domain is then
swapped for its fast form: a catenary for its pre-solved table (MoorPy is too slow per
call), a dynamic line for MoorDyn settled between the steady vessel and bridle positions.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ploughsim.build.plough_model import build_plough_model
from ploughsim.build.vessel import start_vessel
from ploughsim.cosimulation.bollard_limited_start import bollard_limited_start
from ploughsim.deck.loader import Scenario
from ploughsim.engine.coupled_towline import CoupledDynamicTowline, run_seafloor
from ploughsim.model.assembly import PloughModel
from ploughsim.model.slope_check import slope_warnings
from ploughsim.model.towing_limits import towing_limit_warnings
from ploughsim.model.towline import CatenaryTowline, tabulate_catenary_family
from ploughsim.steady import SteadyState, steady_state
from ploughsim.vessel import VesselTowPoint

#: Vertical span margin of a heaving catenary's table beyond the tow point's heave: the
#: bridle's own rise and fall with pitch and depth (a fraction of the rise, and at least) [m].
HEAVE_TABLE_MARGIN = (0.01, 0.5)


@dataclass
class RunStart:
    """Everything a run starts from (see the module docstring)."""

    model: PloughModel  # built from ``run_scenario``, towline as the deck gives it
    run_model: PloughModel  # the same, with the time domain's towline
    run_scenario: Scenario  # the scenario, or its bollard-limited copy at a lower speed
    steady: SteadyState  # the state the run starts from
    set_speed_steady: SteadyState  # steady towing at the deck's set speed
    vessel: VesselTowPoint
    events: list[dict]  # events at t = 0: bollard limit, slope and towing-limit warnings

    @property
    def warnings(self) -> list[str]:
        return [event["message"] for event in self.events if event["kind"] != "bollard_pull_limit"]

    def close(self) -> None:
        """Close a started MoorDyn line (it holds a MoorDyn system and maybe files)."""
        if isinstance(self.run_model.towline, CoupledDynamicTowline):
            self.run_model.towline.close()


def _start_event(kind: str, message: str) -> dict:
    return {"kind": kind, "time": 0.0, "distance": 0.0, "message": message}


def prepare_run_start(scenario: Scenario, start_line: bool = True) -> RunStart:
    """Build the model, solve the steady start, set up the vessel and the towline.

    Parameters
    ----------
    scenario
        The validated scenario.
    start_line
        Whether to start the time domain's towline. ``check`` does not start a dynamic
        line that writes MoorDyn's own output files (``towline.moordyn_output``): nothing
        is written by a check.

    Raises
    ------
    DeckError
        A file or value refused while building the model, the vessel or the towline.
    SteadyStateError
        No steady towing state to start from.
    """
    model = build_plough_model(scenario)
    set_speed_vessel, set_speed_model_limits = model.vessel, model.towing_limits
    set_speed_steady = steady = steady_state(scenario, model)
    run_scenario, events = scenario, []
    limited = bollard_limited_start(scenario, steady)
    if limited is not None:  # the vessel cannot keep its speed: start where it settles
        run_scenario, steady = limited
        model = build_plough_model(run_scenario)
        events.append(
            _start_event(
                "bollard_pull_limit",
                f"the bollard pull holds {model.speed * 3600:.0f} m/h "
                f"of the set {set_speed_vessel.speed * 3600:.0f} m/h: the run starts in steady "
                f"towing at that speed",
            )
        )
    # the vessel aims at the set speed even when the run starts slower
    vessel = start_vessel(set_speed_vessel, steady.vessel_position, initial_speed=model.speed)
    run_model = model
    if start_line:
        run_model = time_domain_model(model, steady, vessel)
    for message in slope_warnings(model, float(steady.coordinates[0])):
        events.append(_start_event("slope_limit", message))
    for message in towing_limit_warnings(set_speed_model_limits, set_speed_steady):
        events.append(_start_event("towing_limit", message))
    return RunStart(model, run_model, run_scenario, steady, set_speed_steady, vessel, events)


def time_domain_model(
    model: PloughModel, steady: SteadyState, vessel: VesselTowPoint
) -> PloughModel:
    """The model with the towline of the time domain: MoorDyn for a dynamic line, else a
    fast law (a catenary's table: one vertical span in still water, a family of levels
    over the heave when the tow point heaves)."""
    if model.dynamic_line is not None:
        route = model.vessel.route
        route = np.zeros((1, 2)) if route is None else route
        seafloor = run_seafloor(
            model.seabed.height,
            steady.loads.parts["bridle_position"],
            steady.vessel_position,
            2.0 * model.speed * model.solver.duration,  # surge and route slack
            (float(route[:, 1].min()), float(route[:, 1].max())),
        )
        line = CoupledDynamicTowline.from_settings(
            model.dynamic_line, model.solver.time_step, seafloor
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
