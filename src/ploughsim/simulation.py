"""Time-domain simulation of a scenario: steady start, integration, recording, checks.

The run starts from the steady towing solution (skids on, not in, the seabed; share at
depth; every body moving at the tow speed), so the implicit solver never starts from an
unbalanced state. Before every step the recorder reads the engine state, extends the cut
trench profile, evaluates the same force laws for reporting and for the energy audit,
and checks for divergence.
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
from tqdm.auto import tqdm

from ploughsim.build.plough_model import build_plough_model, record_interval
from ploughsim.closed_loop import ClosedLoop
from ploughsim.deck.loader import Scenario
from ploughsim.engine.coupled_towline import CoupledDynamicTowline, run_seafloor
from ploughsim.engine.exudyn_adapter import EngineSettings, EngineState, ExudynPlough
from ploughsim.interruption import StopRequest
from ploughsim.model.assembly import PloughModel
from ploughsim.model.loads import evaluate_loads
from ploughsim.model.rotations import attitude_from_rotation
from ploughsim.model.slope_check import slope_warnings
from ploughsim.model.towing_limits import towing_limit_warnings
from ploughsim.model.towline import CatenaryTowline, ElasticTowline, tabulate_catenary_family
from ploughsim.model.towline_outputs import towline_outputs
from ploughsim.model.trench import TrenchProfile
from ploughsim.model.winch import Winch
from ploughsim.output.stream import RunStream
from ploughsim.results import Results
from ploughsim.steady import SteadyState, steady_state
from ploughsim.vessel import VesselTowPoint, bollard_limited_start

__all__ = ["Recorder", "record_interval", "simulate"]

#: Pitch or roll beyond which the plough is taken to have overturned [rad].
OVERTURN_ANGLE = math.radians(45.0)
#: A winch render or bollard-pull limit that returns within this time is the same episode
#: (one event), not a new one: in a seaway the tension crosses its limit every wave [s].
EPISODE_GAP = 30.0
#: Speed, as a multiple of the tow speed, beyond which motion is taken as runaway [-].
RUNAWAY_SPEED_FACTOR = 10.0
#: ``termination`` of a run stopped by a signal (Ctrl-C, SIGTERM) or a stop request.
INTERRUPTED = "interrupted"


class Recorder:
    """Builds one row of outputs per step, keeps one every record interval, and
    integrates the energy audit.

    Kept rows go to ``stream`` (:class:`ploughsim.output.stream.RunStream`), which
    stores them in chunks, so memory does not grow with the run. ``stop``, when given, is
    polled before every step: once it is set the run ends cleanly as interrupted.
    """

    def __init__(
        self,
        model: PloughModel,
        engine: ExudynPlough,
        trench: TrenchProfile,
        progress,
        closed_loop: ClosedLoop,
        vessel: VesselTowPoint,
        winch: Winch | None,
        stream: RunStream,
        stop: StopRequest | None = None,
    ):
        self.model, self.engine, self.trench, self.progress = model, engine, trench, progress
        self.closed_loop, self.vessel, self.winch = closed_loop, vessel, winch
        self.record_every = model.solver.record_interval
        self.stream = stream
        self.stop = stop
        # A straight elastic line's strain energy is in the audit, so the work put in is
        # the vessel's and the winch's on the line; for a catenary or dynamic line, whose
        # energy is not, it is the line's work on the plough.
        self._line_energy_in_audit = isinstance(model.towline, ElasticTowline)
        self._touchdown = 0.0
        # time of the last step spent rendering, or at the bollard pull [s]
        self._rendering = self._pull_limited = -math.inf
        self.final = False
        self.steps = 0  # rows built, kept or not
        self._keep = True
        self._unkept: dict | None = None  # the last row built, when it was not kept
        #: OSError of storing a chunk (full disk...): raised by `simulate` after the run
        self.output_error: OSError | None = None
        self._last_time: float | None = None
        self.events: list[dict] = self.stream.events
        self.termination = "completed"
        self._start_x: float | None = None
        self._last_powers: tuple[float, float, float, float] | None = None
        self._works = np.zeros(4)  # towline, soil, friction, damping [J]
        self._ridden_out = False

    def __call__(self, state: EngineState) -> bool:
        if self.output_error is not None:  # the results cannot be stored: stop here
            return False
        if self.stop is not None and self.stop.requested and not self.final:
            self.termination = INTERRUPTED
            return False
        model, engine = self.model, self.engine
        config = state.configuration
        tip = config.body.position
        positions = [p.position for p in config.poses]
        if not np.all(np.isfinite(np.concatenate(positions))):
            self.termination = f"diverged: non-finite state at t = {state.time:.3f} s"
            return False
        # the floor across the cut is tilted as the bed is there (the plough rolls with it)
        cross_slope = float(model.seabed.gradient(float(tip[0]), float(tip[1]))[1])
        self.trench.record(tip[0], tip[2], tip[1], cross_slope)
        vessel_position, vessel_velocity = engine.vessel_motion(state.time)
        loads = evaluate_loads(
            model,
            config,
            state.motions,
            self.trench.floor_height,
            engine.depth_cylinder_commands,
            vessel_position,
            vessel_velocity,
            engine.steering_cylinder_commands,
            # the engine's last evaluation of the contact and share laws, at this very state
            lambda name, body: engine.last_evaluations.matching(
                name, positions[body], state.motions[body].velocity
            ),
        )
        parts = loads.parts
        roll, pitch, yaw = attitude_from_rotation(config.body.rotation)
        frame_yaw = attitude_from_rotation(config.frame.rotation)[2]
        if self._start_x is None:
            self._start_x = tip[0]
        distance = tip[0] - self._start_x
        cross_track_error, heading_error = self.closed_loop.route_errors(state)
        speed = float(np.hypot(*state.motions[0].velocity[:2]))

        force_on_vessel = np.asarray(parts["tow_force_vessel_vector"])
        towline_power = parts["towline_power"]
        if self._line_energy_in_audit:
            payout_rate = self.winch.rate if self.winch is not None else 0.0
            towline_power = float(-force_on_vessel @ vessel_velocity) - (
                parts["tow_force_vessel"] * payout_rate
            )
        keep = self._keep = self.steps % self.record_every == 0 or self.final
        line = towline_outputs(
            model.towline, parts["bridle_position"], vessel_position, force_on_vessel, keep
        )
        if line.touchdown_distance is not None:
            self._touchdown = line.touchdown_distance
        damping_power = parts["damping_power"]
        if self._line_energy_in_audit:  # the line's own damping dissipates inside the audit
            damping_power += model.towline.damping_power(
                parts["bridle_position"], parts["bridle_velocity"], vessel_position, vessel_velocity
            )
        powers = (
            towline_power,
            -parts["soil_power"],
            -parts["friction_power"],
            damping_power,
        )
        if self._last_powers is not None:
            step = state.time - self._last_time
            self._works += 0.5 * step * (np.array(powers) + np.array(self._last_powers))
        self._last_powers, self._last_time = powers, state.time
        potential = kinetic = 0.0
        geometry = model.geometry
        for pose, motion, data in zip(config.poses, state.motions, geometry.bodies, strict=True):
            lever = pose.rotation @ data.centre_of_gravity
            potential += data.submerged_weight * (pose.position[2] + lever[2])
            velocity = motion.of_point(lever)
            omega_local = pose.rotation.T @ motion.angular_velocity
            kinetic += (
                0.5 * data.mass * velocity @ velocity
                + 0.5 * omega_local @ data.inertia @ omega_local
            )

        tow = np.asarray(parts["tow_force_vector"])
        friction = float(sum(parts["skid_friction_force"]) + parts["heel_friction_force"])
        depth = float(parts["share_depth"])
        self._store(
            {
                "time": state.time,
                "distance": distance,
                "position": tip.copy(),
                "speed": speed,
                "pitch": math.degrees(pitch),
                "roll": math.degrees(roll),
                "yaw": math.degrees(yaw),
                "share_depth": depth,
                "tow_force": float(np.linalg.norm(tow)),
                "tow_force_vessel": float(parts["tow_force_vessel"]),
                "tow_angle": math.degrees(math.atan2(tow[2], math.hypot(tow[0], tow[1]))),
                "skid_normal_force": list(parts["skid_normal_force"]),
                "skid_friction_force": list(parts["skid_friction_force"]),
                "skid_arm_joint_force": [
                    config.body.rotation.T @ f for f in state.hinge_forces_world
                ],
                "shoe_pin_force": [config.body.rotation.T @ f for f in state.shoe_pin_forces_world],
                "shoe_pitch": [math.degrees(p) for p in parts["shoe_pitch"]],
                "skid_sinkage": list(parts["skid_sinkage"]),
                "heel_sinkage": float(parts["heel_sinkage"]),
                "depth_cylinder_force": list(parts["depth_cylinder_force"]),
                "depth_cylinder_length": list(parts["depth_cylinder_length"]),
                "steering_cylinder_force": list(parts["steering_cylinder_force"]),
                "steering_angle": math.degrees(frame_yaw - yaw),
                "soil_force_friction": friction,
                "soil_force_static": float(parts["soil_force_static"]),
                "soil_force_rate": float(parts["soil_force_rate"]),
                "soil_force_total": friction
                + float(parts["soil_force_static"] + parts["soil_force_rate"]),
                "heel_normal_force": float(parts["heel_normal_force"]),
                "share_vertical_force": float(parts["share_vertical_force"]),
                "share_centre_of_pressure": [
                    parts["share_centre_of_pressure"][0],
                    0.0,
                    parts["share_centre_of_pressure"][1],
                ],
                "share_force_terms": parts["share_force_terms"],
                "skid_lateral_force": list(parts["skid_lateral_force"]),
                "cross_track_error": cross_track_error,
                "heading_error": math.degrees(heading_error),
                "steering_angle_command": math.degrees(
                    self.closed_loop.signals["steering_angle_command"]
                ),
                "depth_cylinder_command": self.closed_loop.signals["depth_cylinder_command"],
                "estimated_share_depth": self.closed_loop.signals["estimated_share_depth"],
                "energy_actuator_work": self.closed_loop.actuator_work,
                "energy_towline_work": self._works[0],
                "energy_soil_dissipation": self._works[1],
                "energy_friction_dissipation": self._works[2],
                "energy_damping_dissipation": self._works[3],
                "energy_potential": potential,
                "energy_kinetic": kinetic,
                "energy_elastic": float(parts["elastic_energy"]),
                "vessel_position": vessel_position.copy(),
                "vessel_speed": float(np.hypot(*vessel_velocity[:2])),
                "vessel_pull": self.vessel.pull_at(state.time, force_on_vessel),
                "tow_angle_vessel": math.degrees(line.angle_at_vessel),
                "towline_layback": line.layback,
                "towline_touchdown_distance": self._touchdown,
                "towline_length": self._towline_length(),
                "winch_payout_rate": self.winch.rate if self.winch is not None else 0.0,
                "towline_nodes": line.nodes,
            }
        )
        self.closed_loop.update(state, parts)  # commands for the coming step
        if not self.final:
            self._update_vessel_and_winch(state.time, distance, force_on_vessel, parts)
        if isinstance(model.towline, CoupledDynamicTowline) and not self.final:
            # the vessel's velocity again: the update above set its speed for this step
            model.towline.advance(
                state.time,
                engine.settings.time_step,
                *engine.vessel_motion(state.time),
                parts["bridle_position"],
                parts["bridle_velocity"],
            )
        if self.progress is not None and self.steps % 50 == 0:
            self.progress.update(50)

        if depth <= 0.0 and not self._ridden_out:
            self._ridden_out = True
            self.events.append(
                {
                    "kind": "ride_out",
                    "time": state.time,
                    "distance": distance,
                    "message": "share tip left the soil (share depth <= 0)",
                }
            )
        if abs(pitch) > OVERTURN_ANGLE or abs(roll) > OVERTURN_ANGLE:
            self.termination = (
                f"diverged: plough overturning (pitch {math.degrees(pitch):.1f} deg, "
                f"roll {math.degrees(roll):.1f} deg) at t = {state.time:.3f} s"
            )
            return False
        if speed > RUNAWAY_SPEED_FACTOR * model.speed + 1.0:
            self.termination = (
                f"diverged: runaway motion ({speed:.2f} m/s) at t = {state.time:.3f} s"
            )
            return False
        return True

    def _store(self, row: dict) -> None:
        """Hand the step's row to the stream if this step is kept; count it either way."""
        self._unkept = None if self._keep else row
        if self._keep and self.output_error is None:
            try:
                self.stream.append(row)
            except OSError as error:  # raised here, Exudyn would bury it in its own text
                self.output_error = error
        self.steps += 1

    def store_last_row(self) -> None:
        """Keep the last row built even if it fell between two record times: the state
        just before a run diverged or was stopped is the one worth having."""
        if self._unkept is not None and self.output_error is None:
            self.stream.append(self._unkept)
            self._unkept = None

    def _towline_length(self) -> float:
        towline = self.model.towline
        length = getattr(towline, "unstretched_length", None)  # a table has no length
        return float(length if length is not None else self.model.towline_settings.length)

    def _update_vessel_and_winch(self, time, distance, force_on_vessel, parts) -> None:
        """Vessel speed and winch length for the coming step, from this step's tension."""
        time_step = self.engine.settings.time_step
        self.vessel.update(time, force_on_vessel, time_step)
        drive = self.vessel.drive
        limited = drive is not None and self.vessel.pull >= drive.bollard_pull
        if limited and time - self._pull_limited > EPISODE_GAP:
            self.events.append(
                {
                    "kind": "bollard_pull_limit",
                    "time": time,
                    "distance": distance,
                    "message": f"towline pull {self.vessel.pull / 1e3:.1f} kN reached the "
                    f"bollard pull {drive.bollard_pull / 1e3:.1f} kN: the vessel slows",
                }
            )
        if limited:
            self._pull_limited = time
        if self.winch is None:
            return
        length = self.winch.advance(time, time_step, parts["tow_force_vessel"])
        self.model.towline.set_unstretched_length(length, self.winch.rate)
        if self.winch.rendering and time - self._rendering > EPISODE_GAP:
            self.events.append(
                {
                    "kind": "winch_render",
                    "time": time,
                    "distance": distance,
                    "message": f"vessel-end tension {parts['tow_force_vessel'] / 1e3:.1f} kN "
                    f"above the render tension: the winch pays out",
                }
            )
        if self.winch.rendering:
            self._rendering = time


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
    settings = EngineSettings(
        model.solver.time_step,
        model.solver.duration,
        model.solver.spectral_radius,
        model.solver.newton_absolute_tolerance,
    )
    tip = steady.coordinates[:3]
    # behind the start the trench continues the steady state's floor (steady_floor)
    slope_x, slope_y = model.seabed.gradient(float(tip[0]), float(tip[1]))
    trench = TrenchProfile(
        tip[0], tip[2], slope=float(slope_x), cross_slope=float(slope_y), start_y=float(tip[1])
    )
    engine = ExudynPlough(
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
    recorder = Recorder(
        run_model,
        engine,
        trench,
        bar,
        closed_loop,
        vessel,
        Winch.from_deck(deck.towline),
        stream,
        stop,
    )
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
