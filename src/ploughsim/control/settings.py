"""What the depth and steering controllers of a run are set to: plain frozen values, SI.

Compiled from the deck's ``control.depth``, ``control.steering``, ``plough.steering`` and
``route`` sections by :mod:`ploughsim.build.controls`; the co-simulation
(:class:`ploughsim.closed_loop.ClosedLoop`) builds its controllers from these and reads
no deck. The controllers' own laws are in :mod:`ploughsim.control.depth` and
:mod:`ploughsim.control.steering`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ploughsim.control.sensors import SensorParameters


@dataclass(frozen=True)
class DepthControlSettings:
    """The depth-cylinder servo: held at the steady set point, or a PID on the share depth."""

    mode: str  # "fixed" (hold the steady command) or "closed_loop" (PID)
    proportional_gain: float  # [-]
    integral_gain: float | None  # [1/s]; None: critically damped for the lag L / V
    derivative_gain: float  # [s]
    maximum_rate: float  # stroke rate limit [m/s]
    maximum_force: float  # cylinder force limit [N]; inf when none is set
    target_schedule: tuple[tuple[float, float], ...]  # (distance [m], target depth [m])
    pitch_sensor: SensorParameters  # [rad]
    stroke_sensor: SensorParameters  # [m]


@dataclass(frozen=True)
class SteeringControlSettings:
    """The steering frame: fixed angles (with a schedule) or route following."""

    mode: str  # "fixed" or "route"
    maximum_angle: float  # the frame's yaw authority, either way [rad]
    maximum_rate: float  # [rad/s]
    natural_frequency: float | None  # of the linearised loop [rad/s]; None: V / L
    damping_ratio: float  # [-]
    integral_gain: float  # cross-track integral gain [rad/(m s)]
    lateral_offset: float  # offset of the followed line from the route, port + [m]
    angle_schedule: tuple[tuple[float, float], ...]  # fixed mode: (distance [m], angle [rad])
    position_sensor: SensorParameters  # [m]
    heading_sensor: SensorParameters  # [rad]
    route: np.ndarray  # waypoints (x, y) of the route to follow, shape (n, 2) [m]
