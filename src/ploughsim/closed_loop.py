r"""The controllers acting on the plough between engine steps: depth, steering, vessel.

Before every step the simulation hands the engine state and the evaluated loads to
:meth:`ClosedLoop.update`; it measures what a plough's instruments measure (body pitch
and heading from an inclinometer/gyro, share position from the positioning system, depth
cylinder stroke), with the deck's sensor noise and delay, runs the controllers of
:mod:`ploughsim.control`, and sets the cylinders' commanded lengths for the next step.

* Depth (``control.depth.mode = "closed_loop"``): the share depth estimated from pitch
  and stroke (:func:`ploughsim.control.estimated_share_depth_from_cylinder_length`),
  zeroed at the steady start (the estimate is taken below the skids' contact plane, so
  the steady shoe sinkage is its offset), drives the PID depth controller.
* Steering (``control.steering.mode = "route"``): cross-track and heading error of the
  share against the deck's ``route`` drive the Stanley-type steering controller, whose
  angle is turned into the two steering-cylinder lengths.
* Vessel: its tow point (track, heave, motion series, bollard-pull speed) is
  :class:`ploughsim.vessel.VesselTowPoint`, updated by the simulation between steps.

Energy: moving a servo's set point changes the elastic energy of its cylinder without
any other force doing work, so that change is booked as actuator work
(:attr:`ClosedLoop.actuator_work`) in the energy audit.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ploughsim.control import (
    DepthController,
    DepthControllerParameters,
    PIDParameters,
    Route,
    Sensor,
    SteeringController,
    SteeringParameters,
    estimated_share_depth_from_cylinder_length,
    reference_length,
    route_errors,
    skid_to_share_distance,
    steering_cylinder_lengths,
)
from ploughsim.model.rotations import attitude_from_rotation


class ClosedLoop:
    """Depth and steering controllers of one run (see the module docstring).

    Parameters
    ----------
    model
        The run's :class:`ploughsim.model.assembly.PloughModel`; its ``depth_control``
        and ``steering_control`` settings set the controllers up (the build layer has
        already refused schedules they could not follow).
    steady
        The :class:`ploughsim.steady.SteadyState` the run starts from.
    engine
        The engine adapter whose state the controllers measure.
    """

    def __init__(self, model, steady, engine):
        self.engine = engine
        self.geometry = geometry = model.geometry
        self.time_step = model.solver.time_step
        self.speed = model.speed
        steering = model.steering_control
        self.route = Route(steering.route)
        self.actuator_work = 0.0
        self.signals = {
            "estimated_share_depth": float(steady.share_depth),
            "depth_cylinder_command": float(steady.depth_cylinder_command),
            "steering_angle_command": float(model.control.steering_angle),
            # the schedule's target once the depth controller runs (see `update`)
            "target_depth": float(model.control.target_depth),
        }
        wheelbase = skid_to_share_distance(geometry)

        depth = model.depth_control
        self.depth_controller = None
        if depth.mode == "closed_loop":
            lag = wheelbase / model.speed  # share follows a new setting over L
            integral = depth.integral_gain
            if integral is None:
                integral = (1.0 + depth.proportional_gain) ** 2 / (4.0 * lag)
            parameters = DepthControllerParameters(
                target_depth=model.control.target_depth,
                minimum_length=model.skids.cylinder_minimum_length,
                maximum_length=model.skids.cylinder_maximum_length,
                maximum_rate=depth.maximum_rate,
                pid=PIDParameters(depth.proportional_gain, integral, depth.derivative_gain),
                maximum_force=depth.maximum_force,
            )
            steady_length = float(np.mean(steady.depth_cylinder_length))
            # the command exceeds the loaded length by thrust / stiffness
            compression = float(steady.depth_cylinder_command) - steady_length
            pitch = float(steady.pitch)
            self._depth_offset = float(
                steady.share_depth
            ) - estimated_share_depth_from_cylinder_length(geometry, pitch, steady_length)
            offset = self._depth_offset

            def reference(target: float) -> float:
                return reference_length(geometry, target - offset, pitch, compression=compression)

            self.target_schedule = depth.target_schedule
            self._start_x = float(steady.coordinates[0])
            self.depth_controller = DepthController(parameters, reference)
            self.depth_controller.reset(length=float(steady.depth_cylinder_command))
            self.pitch_sensor = Sensor(depth.pitch_sensor)
            self.stroke_sensor = Sensor(depth.stroke_sensor)

        self.angle_schedule = steering.angle_schedule
        self.steering_rate = steering.maximum_rate
        self._steering_start_x = float(steady.coordinates[0])
        self.steering_controller = None
        self.lateral_offset = steering.lateral_offset
        if steering.mode == "route":
            # V/L: the bicycle model's own rate; faster loops excite the yaw of a towed plough
            frequency = steering.natural_frequency or model.speed / wheelbase
            parameters = SteeringParameters.for_response(
                model.speed,
                wheelbase,
                frequency,
                steering.maximum_angle,
                damping_ratio=steering.damping_ratio,
                rate_limit=steering.maximum_rate,
            )
            parameters = dataclasses.replace(parameters, integral_gain=steering.integral_gain)
            self.steering_controller = SteeringController(parameters)
            self.steering_controller.reset(angle=model.control.steering_angle)
            self.position_sensor = Sensor(steering.position_sensor)
            self.heading_sensor = Sensor(steering.heading_sensor)

    def target_at(self, travelled: float) -> float:
        """Target share depth after travelling ``travelled`` [m] (the schedule's last step)."""
        target = self.depth_controller.parameters.target_depth
        for distance, depth in self.target_schedule:
            if travelled >= distance:
                target = depth
        return target

    @property
    def active(self) -> bool:
        """True when any controller acts (otherwise the commands stay as set)."""
        return (
            self.depth_controller is not None
            or self.steering_controller is not None
            or bool(self.angle_schedule)
        )

    def route_errors(self, state) -> tuple[float, float]:
        """True cross-track error of the share tip (port +) [m] and heading error [rad]."""
        tip = state.configuration.body.position
        yaw = attitude_from_rotation(state.configuration.body.rotation)[2]
        error, heading_error, _, _ = route_errors(self.route, float(tip[0]), float(tip[1]), yaw)
        return error, heading_error

    def update(self, state, parts) -> None:
        """Measure, run the controllers and set the cylinder commands for the next step."""
        h = self.time_step
        engine = self.engine
        if self.depth_controller is not None:
            _, pitch, _ = attitude_from_rotation(state.configuration.body.rotation)
            measured_pitch = float(self.pitch_sensor.measure(pitch, h))
            stroke = float(np.mean(parts["depth_cylinder_length"]))
            measured_stroke = float(self.stroke_sensor.measure(stroke, h))
            estimate = self._depth_offset + estimated_share_depth_from_cylinder_length(
                self.geometry, measured_pitch, measured_stroke
            )
            travelled = float(state.configuration.body.position[0]) - self._start_x
            target = self.target_at(travelled)
            command = self.depth_controller.step(
                estimate,
                h,
                cylinder_force=tuple(parts["depth_cylinder_force"]),
                target_depth=target,
            )
            self._book_actuator_work(
                parts["depth_cylinder_length"],
                engine.depth_cylinder_commands,
                (command,) * 2,
                engine.model.depth_cylinder.stiffness,
            )
            engine.set_depth_cylinder_commands((command, command))
            self.signals["estimated_share_depth"] = estimate
            self.signals["depth_cylinder_command"] = command
            self.signals["target_depth"] = target
        if self.steering_controller is not None:
            tip = state.configuration.body.position
            yaw = attitude_from_rotation(state.configuration.body.rotation)[2]
            x, y = (float(v) for v in self.position_sensor.measure(np.asarray(tip[:2]), h))
            heading = float(self.heading_sensor.measure(yaw, h))
            error, heading_error, _, _ = route_errors(self.route, x, y, heading)
            angle = self.steering_controller.step(
                error, heading_error, self.speed, h, lateral_offset=self.lateral_offset
            )
            lengths = steering_cylinder_lengths(self.geometry, angle)
            self._book_actuator_work(
                parts["steering_cylinder_length"],
                engine.steering_cylinder_commands,
                lengths,
                engine.model.steering_cylinder.stiffness,
            )
            engine.set_steering_cylinder_commands(lengths)
            self.signals["steering_angle_command"] = angle
        elif self.angle_schedule:
            travelled = float(state.configuration.body.position[0]) - self._steering_start_x
            wanted = self.signals["steering_angle_command"]
            for distance, scheduled in self.angle_schedule:
                if travelled >= distance:
                    wanted = scheduled
            current = self.signals["steering_angle_command"]
            step = self.steering_rate * h  # the steering cylinders' rate limit
            angle = current + max(-step, min(step, wanted - current))
            if angle != current:
                lengths = steering_cylinder_lengths(self.geometry, angle)
                self._book_actuator_work(
                    parts["steering_cylinder_length"],
                    engine.steering_cylinder_commands,
                    lengths,
                    engine.model.steering_cylinder.stiffness,
                )
                engine.set_steering_cylinder_commands(lengths)
                self.signals["steering_angle_command"] = angle

    def _book_actuator_work(self, lengths, old_commands, new_commands, stiffness) -> None:
        # E = k (L - c)^2 / 2 at the current length L: its jump is the servo's work.
        for length, old, new in zip(lengths, old_commands, new_commands, strict=True):
            self.actuator_work += 0.5 * stiffness * ((length - new) ** 2 - (length - old) ** 2)
