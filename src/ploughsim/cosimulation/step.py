"""The co-simulation between two engine steps.

Before every step the engine hands its state to :class:`CoSimulationStep`. It reads
the state (extending the cut trench profile and evaluating the same force laws the
engine used, for reporting and the energy audit), gathers the signals one row of
outputs needs (:meth:`CoSimulationStep.observe`), then runs the controllers and moves
the vessel, winch and a dynamic towline on to the coming step
(:meth:`CoSimulationStep.advance`) and checks for divergence
(:meth:`CoSimulationStep.check`). The row itself is :func:`ploughsim.recording.record.record`'s.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.closed_loop import ClosedLoop
from ploughsim.cosimulation.divergence import motion_divergence
from ploughsim.cosimulation.energy_audit import EnergyAudit, mechanical_energies
from ploughsim.cosimulation.settings import CoSimulationSettings
from ploughsim.engine.coupled_towline import CoupledDynamicTowline
from ploughsim.engine.exudyn_adapter import EngineState, ExudynPlough
from ploughsim.model.assembly import PloughModel
from ploughsim.model.loads import evaluate_loads
from ploughsim.model.rotations import attitude_from_rotation
from ploughsim.model.towline_outputs import towline_outputs
from ploughsim.model.trench import TrenchProfile
from ploughsim.model.winch import Winch
from ploughsim.recording.context import CoSimulationSignals, RecordContext
from ploughsim.vessel import VesselTowPoint

#: A winch render or bollard-pull limit that returns within this time is the same episode
#: (one event), not a new one: in a seaway the tension crosses its limit every wave [s].
EPISODE_GAP = 30.0


class CoSimulationStep:
    """Controllers, vessel, winch, towline, energy audit and checks of one run.

    Parameters
    ----------
    model
        The time-domain model (its towline is the one the engine runs with).
    engine
        The engine, read for its state's loads and set with the controllers' commands.
    trench
        The cut trench profile, extended at every step.
    closed_loop
        The depth and steering controllers.
    vessel
        The vessel tow point.
    winch
        The towline winch, or None.
    settings
        The run settings the step needs beyond the engine's (from the model).
    events
        The run's events; the step appends to it.
    """

    def __init__(
        self,
        model: PloughModel,
        engine: ExudynPlough,
        trench: TrenchProfile,
        closed_loop: ClosedLoop,
        vessel: VesselTowPoint,
        winch: Winch | None,
        settings: CoSimulationSettings,
        events: list[dict],
    ):
        self.model, self.engine, self.trench = model, engine, trench
        self.closed_loop, self.vessel, self.winch = closed_loop, vessel, winch
        self.settings = settings
        self.events = events
        self.audit = EnergyAudit(model.towline)
        self._touchdown = 0.0
        # time of the last step spent rendering, or at the bollard pull [s]
        self._rendering = self._pull_limited = -math.inf
        self._start_x: float | None = None
        self._ridden_out = False

    def observe(self, state: EngineState, keep: bool) -> RecordContext:
        """Read the engine state: the loads at it and the signals of its row.

        Parameters
        ----------
        state
            The engine state before the coming step.
        keep
            Whether the row is kept (the dynamic line's node positions are read only then).
        """
        model, engine = self.model, self.engine
        config = state.configuration
        tip = config.body.position
        positions = [pose.position for pose in config.poses]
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
        if self._start_x is None:
            self._start_x = tip[0]
        cross_track_error, heading_error = self.closed_loop.route_errors(state)
        force_on_vessel = np.asarray(parts["tow_force_vessel_vector"])
        line = towline_outputs(
            model.towline, parts["bridle_position"], vessel_position, force_on_vessel, keep
        )
        if line.touchdown_distance is not None:
            self._touchdown = line.touchdown_distance
        payout_rate = self.winch.rate if self.winch is not None else 0.0
        self.audit.integrate(
            state.time, parts, force_on_vessel, vessel_position, vessel_velocity, payout_rate
        )
        potential, kinetic = mechanical_energies(model.geometry, config, state.motions)
        signals = CoSimulationSignals(
            roll=roll,
            pitch=pitch,
            yaw=yaw,
            frame_yaw=attitude_from_rotation(config.frame.rotation)[2],
            distance=tip[0] - self._start_x,
            speed=float(np.hypot(*state.motions[0].velocity[:2])),
            cross_track_error=cross_track_error,
            heading_error=heading_error,
            commands=dict(self.closed_loop.signals),
            vessel_position=vessel_position,
            vessel_velocity=vessel_velocity,
            vessel_pull=self.vessel.pull_at(state.time, force_on_vessel),
            vessel_set_speed=self.vessel.set_speed,
            line=line,
            touchdown_distance=self._touchdown,
            towline_length=self._towline_length(),
            winch_payout_rate=payout_rate,
            works=self.audit.works.copy(),
            actuator_work=self.closed_loop.actuator_work,
            potential=potential,
            kinetic=kinetic,
        )
        return RecordContext(state, parts, signals)

    def advance(self, context: RecordContext) -> None:
        """Controllers, vessel, winch and dynamic line on to the coming step."""
        state, parts = context.state, context.parts
        self.closed_loop.update(state, parts)  # commands for the coming step
        force_on_vessel = np.asarray(parts["tow_force_vessel_vector"])
        self._update_vessel_and_winch(state.time, context.signals.distance, force_on_vessel, parts)
        if isinstance(self.model.towline, CoupledDynamicTowline):
            # the vessel's velocity again: the update above set its speed for this step
            self.model.towline.advance(
                state.time,
                self.engine.settings.time_step,
                *self.engine.vessel_motion(state.time),
                parts["bridle_position"],
                parts["bridle_velocity"],
            )

    def check(self, context: RecordContext) -> str | None:
        """The termination of a diverged run, else None; a ride-out is an event."""
        signals, time = context.signals, context.state.time
        if float(context.parts["share_depth"]) <= 0.0 and not self._ridden_out:
            self._ridden_out = True
            self.events.append(
                {
                    "kind": "ride_out",
                    "time": time,
                    "distance": signals.distance,
                    "message": "share tip left the soil (share depth <= 0)",
                }
            )
        return motion_divergence(time, signals.pitch, signals.roll, signals.speed, self.model.speed)

    @property
    def ridden_out(self) -> bool:
        """Whether the share tip has left the soil during the run (reported once)."""
        return self._ridden_out

    @property
    def pull_limited_time(self) -> float:
        """Time of the last step at the bollard pull [s] (-inf before any)."""
        return self._pull_limited

    @pull_limited_time.setter
    def pull_limited_time(self, time: float) -> None:
        self._pull_limited = float(time)

    @property
    def start_x(self) -> float | None:
        """World x of the share tip at the first row, where ``distance`` starts [m]."""
        return self._start_x

    @property
    def touchdown_distance(self) -> float:
        """Bridle to touchdown distance held from the last row that had one [m]."""
        return self._touchdown

    @property
    def towline_length(self) -> float:
        """The unstretched towline length the rows report [m]."""
        return self._towline_length()

    def _towline_length(self) -> float:
        length = getattr(self.model.towline, "unstretched_length", None)  # a table has none
        return float(length if length is not None else self.settings.towline_length)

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
