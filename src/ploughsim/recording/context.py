"""What a row of outputs is computed from: engine state, evaluated loads, co-simulation signals."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only: the output table stays cheap to import
    import numpy as np

    from ploughsim.engine.exudyn_adapter import EngineState
    from ploughsim.model.towline_outputs import TowlineOutputs


@dataclass(frozen=True, slots=True)
class CoSimulationSignals:
    """The co-simulation's own values at one step, as the output table reads them.

    Angles are in radians, as computed; the table converts them to degrees.

    Attributes
    ----------
    roll, pitch, yaw
        Body attitude [rad].
    frame_yaw
        Heading of the steering frame [rad].
    distance
        Share tip travel along x since the first row [m].
    speed
        Horizontal speed of the share tip [m/s].
    cross_track_error, heading_error
        The share tip's true route errors [m, rad].
    commands
        The controllers' signals in effect at this step (`ClosedLoop.signals`): commanded
        steering angle [rad], depth-cylinder command [m], estimated share depth [m] and
        target depth [m].
    vessel_position, vessel_velocity
        The vessel tow point's position and velocity [m, m/s].
    vessel_pull
        Horizontal pull of the towline on the vessel [N].
    vessel_set_speed
        The speed the vessel is set to keep [m/s].
    line
        The towline's outputs at this step.
    touchdown_distance
        Bridle to touchdown distance, held from the last step that had one [m].
    towline_length, winch_payout_rate
        Unstretched towline length [m] and winch payout rate [m/s].
    works
        Towline work and soil, friction and damping dissipation so far [J].
    actuator_work
        Work of the servos moving the cylinder set points so far [J].
    potential, kinetic
        Potential energy of the submerged weights and kinetic energy of the bodies [J].
    """

    roll: float
    pitch: float
    yaw: float
    frame_yaw: float
    distance: float
    speed: float
    cross_track_error: float
    heading_error: float
    commands: Mapping[str, float]
    vessel_position: np.ndarray
    vessel_velocity: np.ndarray
    vessel_pull: float
    vessel_set_speed: float
    line: TowlineOutputs
    touchdown_distance: float
    towline_length: float
    winch_payout_rate: float
    works: np.ndarray
    actuator_work: float
    potential: float
    kinetic: float


@dataclass(frozen=True, slots=True)
class RecordContext:
    """Everything one row of outputs is computed from (see :func:`record`).

    Attributes
    ----------
    state
        The engine state at the step.
    parts
        The named parts of the loads evaluated at that state
        (:attr:`ploughsim.model.loads.LoadSet.parts`).
    signals
        The co-simulation's signals at that state.
    """

    state: EngineState
    parts: Mapping[str, object]
    signals: CoSimulationSignals
