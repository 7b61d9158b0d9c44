"""Compile the deck's control, plough steering and route sections into controller settings.

Also refuses the schedules no controller could follow, so that ``check`` (which builds
the model) refuses what ``run`` would: a depth in ``control.depth.target_schedule``
outside the skids' reach, an angle in ``control.steering.angle_schedule`` beyond the
steering frame's ``maximum_angle``.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.control.sensors import SensorParameters
from ploughsim.control.settings import DepthControlSettings, SteeringControlSettings
from ploughsim.deck.errors import DeckError


def _sensor(section, seed: int) -> SensorParameters:
    return SensorParameters(section.noise, section.delay, section.bias, seed)


def build_depth_control(deck) -> DepthControlSettings:
    """The deck's ``control.depth`` section, compiled."""
    depth = deck.control.depth
    return DepthControlSettings(
        mode=depth.mode,
        proportional_gain=depth.proportional_gain,
        integral_gain=depth.integral_gain,
        derivative_gain=depth.derivative_gain,
        maximum_rate=depth.maximum_rate,
        maximum_force=math.inf if depth.maximum_force is None else depth.maximum_force,
        target_schedule=tuple(tuple(step) for step in depth.target_schedule),
        pitch_sensor=_sensor(depth.pitch_sensor, depth.seed),
        stroke_sensor=_sensor(depth.stroke_sensor, depth.seed + 1),
    )


def build_steering_control(deck) -> SteeringControlSettings:
    """The deck's ``control.steering``, ``plough.steering.maximum_angle`` and ``route``."""
    steering = deck.control.steering
    maximum = deck.plough.steering.maximum_angle
    # a schedule is the fixed mode's; route following ignores it
    schedule = ()
    if steering.mode == "fixed":
        schedule = tuple(tuple(step) for step in steering.angle_schedule)
    for distance, scheduled in schedule:
        if abs(scheduled) > maximum:
            raise DeckError(
                [
                    (
                        "control.steering.angle_schedule",
                        f"angle {math.degrees(scheduled):g} deg at {distance:g} m exceeds "
                        f"plough.steering.maximum_angle ({math.degrees(maximum):g} deg)",
                    )
                ]
            )
    return SteeringControlSettings(
        mode=steering.mode,
        maximum_angle=maximum,
        maximum_rate=steering.maximum_rate,
        natural_frequency=steering.natural_frequency,
        damping_ratio=steering.damping_ratio,
        integral_gain=steering.integral_gain,
        lateral_offset=steering.lateral_offset,
        angle_schedule=schedule,
        position_sensor=_sensor(steering.position_sensor, steering.seed),
        heading_sensor=_sensor(steering.heading_sensor, steering.seed + 1),
        route=np.asarray(deck.route.waypoints, float),
    )


def check_target_schedule(depth: DepthControlSettings, reachable: tuple[float, float]) -> None:
    """Refuse a closed-loop target depth outside ``reachable`` (shallowest, deepest) [m]."""
    if depth.mode != "closed_loop":
        return
    shallow, deep = reachable
    for distance, target in depth.target_schedule:
        if not shallow <= target <= deep:
            raise DeckError(
                [
                    (
                        "control.depth.target_schedule",
                        f"depth {target:g} m at {distance:g} m is outside the depths the "
                        f"skids and cylinder stroke reach, {shallow:.3f} m to {deep:.3f} m",
                    )
                ]
            )
