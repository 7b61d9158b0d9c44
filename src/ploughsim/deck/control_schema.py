"""Deck sections of the depth and steering controllers, their sensors, and the routes.

.. code-block:: toml

    [control]
    target_depth = "2.0 m"
    steering_angle = "0 deg"          # held when steering.mode = "fixed"

    [control.depth]                   # default mode "fixed": the steady set point is held
    mode = "closed_loop"
    proportional_gain = 0.5           # [-]
    integral_gain = 0.02              # [1/s]; omitted: critically damped for tau = L/V
    maximum_rate = "10 mm/s"          # stroke rate limit
    maximum_force = "1.5 MN"          # optional cylinder force limit (relief)
    target_schedule = [[50, 1.5], [120, 2.0]]   # [distance travelled, new target] [m]
    pitch_sensor = { noise = "0.05 deg", delay = "0.2 s" }
    stroke_sensor = { noise = "1 mm", delay = "0.1 s" }
    seed = 1

    [control.steering]                # default mode "fixed": control.steering_angle
    mode = "route"
    natural_frequency = 0.005         # [rad/s]; omitted: V / L (L skid to share)
    integral_gain = 0.0               # [rad/(m s)]: removes a steady error from side loads
    damping_ratio = 1.0
    maximum_rate = "2 deg/s"
    lateral_offset = "0 m"            # follow the route this far to port
    # (mode = "fixed": angle_schedule = [[5, "4 deg"]] steers to 4 deg after 5 m)
    position_sensor = { noise = "0.1 m", delay = "1 s" }
    heading_sensor = { noise = "0.2 deg" }

    [route]                           # the path the share should follow (pipeline path)
    waypoints = [[-50, 0], [200, 0], [400, 20]]

    [vessel]
    route = [[0, 0], [500, 40]]       # optional track of the vessel tow point
    turn_radius = "50 m"

Everything is optional: a deck without these keys runs as before (fixed commands, a
straight route along +x, the vessel straight ahead).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, field_validator

from ploughsim.deck.quantities import Force, Velocity, angle, quantity
from ploughsim.deck.route_assessment_schema import RouteAssessmentKeys
from ploughsim.deck.section import Section
from ploughsim.units import to_si

# The base shared by all deck sections (ploughsim.deck.section).
_Section = Section


NonNegativeDuration = quantity("time", ge=0.0, le=60.0)


class AngleSensor(_Section):
    """A measured angle: Gaussian noise (one standard deviation), bias and delay."""

    noise: angle(0.0, 10.0) = Field(default=0.0, description="standard deviation [rad]")  # type: ignore[valid-type]
    bias: angle(-10.0, 10.0) = Field(default=0.0, description="constant error [rad]")  # type: ignore[valid-type]
    delay: NonNegativeDuration = Field(default=0.0, description="transport delay, 0-60 s [s]")  # type: ignore[valid-type]


class LengthSensor(_Section):
    """A measured length or position: Gaussian noise, bias and delay."""

    noise: quantity("length", ge=0.0, le=100.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="standard deviation [m]"
    )
    bias: quantity("length", ge=-100.0, le=100.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="constant error [m]"
    )
    delay: NonNegativeDuration = Field(default=0.0, description="transport delay, 0-60 s [s]")  # type: ignore[valid-type]


class DepthControl(_Section):
    """Depth-cylinder controller: PID on the share depth estimated from pitch and stroke."""

    mode: Literal["fixed", "closed_loop"] = Field(
        default="fixed", description="fixed: hold the steady set point; closed_loop: PID"
    )
    proportional_gain: quantity("dimensionless", ge=0.0, le=100.0) = 0.5  # type: ignore[valid-type]
    integral_gain: quantity("frequency", ge=0.0, le=10.0) | None = Field(  # type: ignore[valid-type]
        default=None, description="[1/s]; omitted: critically damped, (1 + kp)^2 V / (4 L)"
    )
    derivative_gain: quantity("time", ge=0.0, le=1000.0) = 0.0  # type: ignore[valid-type]
    maximum_rate: Velocity = Field(default=0.01, description="stroke rate limit [m/s]")
    maximum_force: Force | None = Field(default=None, description="cylinder force limit [N]")
    target_schedule: tuple[tuple[float, float], ...] = Field(
        default=(),
        description="[[distance, depth], ...]: new target depths from these distances "
        "travelled [m] (closed_loop only)",
    )
    pitch_sensor: AngleSensor = AngleSensor()
    stroke_sensor: LengthSensor = LengthSensor()
    seed: int = Field(default=0, ge=0, description="seed of the sensor noise")

    @field_validator("target_schedule")
    @classmethod
    def _increasing(cls, schedule):
        for (first, _), (second, _) in zip(schedule, schedule[1:], strict=False):
            if second <= first:
                raise ValueError("distances must increase along the schedule")
        if any(depth <= 0.0 for _, depth in schedule):
            raise ValueError("every scheduled depth must be greater than 0 m")
        return schedule


class SteeringControl(_Section):
    """Steering-frame controller following the route (Stanley-type cross-track law)."""

    mode: Literal["fixed", "route"] = Field(
        default="fixed", description="fixed: control.steering_angle; route: follow [route]"
    )
    natural_frequency: quantity("frequency", gt=0.0, le=10.0) | None = Field(  # type: ignore[valid-type]
        default=None, description="of the linearised loop [rad/s]; omitted: V / L"
    )
    damping_ratio: quantity("dimensionless", gt=0.0, le=5.0) = 1.0  # type: ignore[valid-type]
    integral_gain: quantity("dimensionless", ge=0.0, le=10.0) = Field(  # type: ignore[valid-type]
        default=0.0,
        description="cross-track integral gain [rad/(m s)], for steady side loads; 0: off",
    )
    maximum_rate: quantity("angular_velocity", gt=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.03490658503988659, description="steering rate limit, default 2 deg/s [rad/s]"
    )
    lateral_offset: quantity("length", ge=-1000.0, le=1000.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="follow the route this far to port [m]"
    )
    angle_schedule: tuple[tuple[float, float], ...] = Field(
        default=(),
        description="[[distance, angle], ...]: fixed mode, steer to these angles from these "
        "distances travelled [m, rad] (angles may be given as '4 deg'), at maximum_rate",
    )
    position_sensor: LengthSensor = LengthSensor()
    heading_sensor: AngleSensor = AngleSensor()
    seed: int = Field(default=0, ge=0, description="seed of the sensor noise")

    @field_validator("angle_schedule", mode="before")
    @classmethod
    def _angles_with_units(cls, schedule):
        if not isinstance(schedule, list | tuple):
            return schedule
        converted = []
        for entry in schedule:
            if not isinstance(entry, list | tuple) or len(entry) != 2:
                raise ValueError("each entry must be [distance, angle]")
            converted.append((to_si(entry[0], "length"), to_si(entry[1], "angle")))
        for (first, _), (second, _) in zip(converted, converted[1:], strict=False):
            if second <= first:
                raise ValueError("distances must increase along the schedule")
        if any(abs(angle) > math.radians(45.0) for _, angle in converted):
            raise ValueError("angles must be within +/- 45 deg")
        return tuple(converted)


def check_waypoints(points: tuple[tuple[float, float], ...]) -> tuple[tuple[float, float], ...]:
    if len(points) < 2:
        raise ValueError("needs at least two waypoints [[x, y], ...] in m")
    for first, second in zip(points, points[1:], strict=False):
        if first == second:
            raise ValueError(f"two successive waypoints are equal ({first[0]:g}, {first[1]:g})")
    return points


class Route(RouteAssessmentKeys):
    """The path the share should follow: a polyline of waypoints (x, y) [m]; and the
    whole route to assess along KP (:mod:`ploughsim.deck.route_assessment_schema`)."""

    waypoints: tuple[tuple[float, float], ...] = Field(
        default=((0.0, 0.0), (1.0, 0.0)), description="polyline [[x, y], ...] [m]"
    )

    @field_validator("waypoints")
    @classmethod
    def _valid(cls, points):
        return check_waypoints(points)
