"""All loads on the four plough bodies for one state, with their named parts.

Used by the steady-state solver (to form generalised forces) and by the engine
adapter's recorder (to report forces and to audit energy), so both use one set of laws.
Bodies are indexed ``BODY, FRAME, ARM_PORT, ARM_STARBOARD, SHOE_PORT, SHOE_STARBOARD``;
each load is a force at the body's reference point plus a torque about it, in world axes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ploughsim.laws.mechanism import apply_weights, two_pin_cylinder
from ploughsim.model.assembly import PloughModel
from ploughsim.model.body_loads import BodyLoad
from ploughsim.model.geometry import Configuration, Pose, shoe_pitch
from ploughsim.model.vectors import cross, norm

BODY, FRAME, ARM_PORT, ARM_STARBOARD, SHOE_PORT, SHOE_STARBOARD = range(6)
BODY_COUNT = 6
ARMS = (ARM_PORT, ARM_STARBOARD)
SHOES = (SHOE_PORT, SHOE_STARBOARD)


@dataclass(frozen=True)
class BodyMotion:
    """Velocity of a body's reference point and its angular velocity (world) [m/s, rad/s]."""

    velocity: np.ndarray
    angular_velocity: np.ndarray

    def of_point(self, arm: np.ndarray) -> np.ndarray:
        return self.velocity + cross(self.angular_velocity, arm)


@dataclass
class LoadSet:
    """Resultant force and torque on every body, and named scalar and vector outputs."""

    force: np.ndarray = field(default_factory=lambda: np.zeros((BODY_COUNT, 3)))
    torque: np.ndarray = field(default_factory=lambda: np.zeros((BODY_COUNT, 3)))
    parts: dict[str, object] = field(default_factory=dict)

    def add(self, body: int, pose: Pose, point: np.ndarray, force: np.ndarray) -> None:
        """Add a world force acting at world ``point`` on ``body``."""
        self.force[body] += force
        self.torque[body] += cross(point - pose.position, force)


@dataclass(frozen=True)
class StackedState:
    """The bodies' state as stacked arrays for the compiled laws (body order)."""

    positions: np.ndarray  # (b, 3) [m]
    rotations: np.ndarray  # (b, 3, 3) body to world
    velocities: np.ndarray  # (b, 3) of the reference points [m/s]
    angular_velocities: np.ndarray  # (b, 3) [rad/s]

    @classmethod
    def of(cls, poses, motions: list[BodyMotion]) -> StackedState:
        return cls(
            np.array([pose.position for pose in poses], dtype=float),
            np.array([pose.rotation for pose in poses], dtype=float),
            np.array([motion.velocity for motion in motions], dtype=float),
            np.array([motion.angular_velocity for motion in motions], dtype=float),
        )


@dataclass(frozen=True)
class BodyConstants:
    """Mass properties of the bodies stacked for the compiled laws (body order)."""

    centres_of_gravity: np.ndarray  # (b, 3) local [m]
    submerged_weights: np.ndarray  # (b,) [N]
    masses: np.ndarray  # (b,) [kg]
    inertias: np.ndarray  # (b, 3, 3) about the CG, local [kg m2]


#: Stacked constants by geometry, built once per model (geometries are frozen); the
#: geometry is kept with them so its id cannot be reused while the entry lives.
_CONSTANTS: dict[int, tuple[object, BodyConstants]] = {}


def body_constants(geometry) -> BodyConstants:
    """The bodies' mass properties of ``geometry`` as stacked arrays."""
    entry = _CONSTANTS.get(id(geometry))
    if entry is None or entry[0] is not geometry:
        bodies = geometry.bodies
        constants = BodyConstants(
            np.array([data.centre_of_gravity for data in bodies], dtype=float),
            np.array([data.submerged_weight for data in bodies], dtype=float),
            np.array([data.mass for data in bodies], dtype=float),
            np.array([data.inertia for data in bodies], dtype=float),
        )
        entry = _CONSTANTS[id(geometry)] = (geometry, constants)
    return entry[1]


def _cylinder(loads: LoadSet, state: StackedState, first, second, cylinder, command):
    """Apply a two-pin servo cylinder's force; returns (thrust, length, rate)."""
    (body_a, local_a), (body_b, local_b) = first, second
    return two_pin_cylinder(
        state.positions,
        state.rotations,
        state.velocities,
        state.angular_velocities,
        body_a,
        np.asarray(local_a, dtype=float),
        body_b,
        np.asarray(local_b, dtype=float),
        cylinder.stiffness,
        cylinder.damping,
        float(command),
        loads.force,
        loads.torque,
    )


def evaluate_loads(
    model: PloughModel,
    configuration: Configuration,
    motions: list[BodyMotion],
    floor: Callable[[float, float], float],
    depth_cylinder_commands: tuple[float, float],
    vessel_position: np.ndarray,
    vessel_velocity: np.ndarray,
    steering_cylinder_commands: tuple[float, float] | None = None,
    evaluated: Callable[[object, int], BodyLoad | None] | None = None,
) -> LoadSet:
    """Loads on all bodies (contacts, share, weight, cylinders, towline) and their parts.

    Parts include per-side lists ``skid_normal_force``, ``skid_friction_force``,
    ``skid_sinkage`` (deepest shoe point), ``shoe_pitch``, ``shoe_stop_torque``,
    ``depth_cylinder_force`` (thrust), ``depth_cylinder_length``, ``steering_cylinder_force``,
    the share terms, ``heel_normal_force``, ``heel_sinkage``, ``tow_force`` (vector on the
    plough) and the power and stored-energy terms of the energy audit.

    ``evaluated(name, body)``, if given, returns a shoe's (``("shoe", side)``, on body
    ``SHOES[side]``) or the heel
    and share's (``"heel_and_share"``) load already evaluated at this state by the engine,
    or None; the law is evaluated here only where it returns None.
    """

    def element_load(name, body: int, evaluate) -> BodyLoad:
        load = None if evaluated is None else evaluated(name, body)
        return evaluate() if load is None else load

    geometry = model.geometry
    poses = list(configuration.poses)
    loads = LoadSet()
    audit = _EnergyRates()
    state = StackedState.of(poses, motions)
    constants = body_constants(geometry)
    apply_weights(
        state.positions,
        state.rotations,
        constants.centres_of_gravity,
        constants.submerged_weights,
        loads.force,
        loads.torque,
    )
    _add_shoes(model, configuration, poses, motions, element_load, loads, audit)
    _add_heel_and_share(model, poses, motions, floor, element_load, loads, audit)
    _add_cylinders(
        loads,
        audit,
        state,
        model.depth_cylinder,
        [(FRAME, pin) for pin in geometry.depth_cylinder_frame_pins],
        [(arm, pin) for arm, pin in zip(ARMS, geometry.depth_cylinder_arm_pins, strict=True)],
        depth_cylinder_commands,
        "depth_cylinder",
    )
    if steering_cylinder_commands is None:
        steering_cylinder_commands = model.steering_cylinder_commanded_lengths()
    _add_cylinders(
        loads,
        audit,
        state,
        model.steering_cylinder,
        [(BODY, pin) for pin in geometry.steering_cylinder_body_pins],
        [(FRAME, pin) for pin in geometry.steering_cylinder_frame_pins],
        steering_cylinder_commands,
        "steering_cylinder",
    )
    _add_towline(model, poses[BODY], motions[BODY], vessel_position, vessel_velocity, loads, audit)
    loads.parts["friction_power"] = audit.friction_power
    loads.parts["damping_power"] = audit.damping_power
    loads.parts["elastic_energy"] = audit.elastic_energy
    return loads


@dataclass
class _EnergyRates:
    """The energy audit's sums over the elements, added in a fixed order (bitwise
    repeatable): friction and damping power [W] and stored elastic energy [J]."""

    friction_power: float = 0.0
    damping_power: float = 0.0
    elastic_energy: float = 0.0


def _add_shoes(model, configuration, poses, motions, element_load, loads, audit) -> None:
    """Shoe contact and shoe pitch stops of both sides, and their parts."""
    parts = loads.parts
    for side, (arm, shoe_body) in enumerate(zip(ARMS, SHOES, strict=True)):
        shoe = element_load(
            ("shoe", side),
            shoe_body,
            lambda shoe_body=shoe_body, side=side: model.shoes[side].evaluate(
                poses[shoe_body].position,
                poses[shoe_body].rotation,
                motions[shoe_body].velocity,
                motions[shoe_body].angular_velocity,
            ),
        )
        loads.force[shoe_body] += shoe.force
        loads.torque[shoe_body] += shoe.torque
        parts.setdefault("skid_normal_force", []).append(shoe.parts["normal_force"])
        parts.setdefault("skid_friction_force", []).append(shoe.parts["friction_force"])
        parts.setdefault("skid_lateral_force", []).append(shoe.parts["lateral_force"])
        parts.setdefault("skid_sinkage", []).append(shoe.parts["sinkage"])
        audit.friction_power += shoe.parts["friction_power"]
        audit.damping_power += shoe.parts["damping_power"]
        audit.elastic_energy += shoe.parts["stored_energy"]
        stop_torque = 0.0
        pitch = shoe_pitch(configuration, side)
        if model.shoe_stops is not None:
            axis = poses[arm].rotation[:, 1]  # the pin, along the arm's y
            rate = float(
                np.dot(motions[shoe_body].angular_velocity - motions[arm].angular_velocity, axis)
            )
            stop = model.shoe_stops.evaluate(pitch, rate)
            stop_torque = stop.torque
            loads.torque[shoe_body] += stop.torque * axis
            loads.torque[arm] -= stop.torque * axis
            audit.damping_power += stop.damping_power
            audit.elastic_energy += stop.stored_energy
        parts.setdefault("shoe_pitch", []).append(pitch)
        parts.setdefault("shoe_stop_torque", []).append(stop_torque)


def _add_heel_and_share(model, poses, motions, floor, element_load, loads, audit) -> None:
    """Heel contact on the trench floor and the share's soil force on the body."""
    body_pose = poses[BODY]
    soil = element_load(
        "heel_and_share",
        BODY,
        lambda: model.heel_and_share.evaluate(
            body_pose.position,
            body_pose.rotation,
            motions[BODY].velocity,
            motions[BODY].angular_velocity,
            floor,
        ),
    )
    loads.force[BODY] += soil.force
    loads.torque[BODY] += soil.torque
    parts = loads.parts
    for key in (
        "share_depth",
        "soil_force_static",
        "soil_force_rate",
        "share_vertical_force",
        "share_centre_of_pressure",
        "share_force_terms",
        "soil_power",
    ):
        parts[key] = soil.parts[key]
    parts["heel_normal_force"] = soil.parts["normal_force"]
    parts["heel_sinkage"] = soil.parts["sinkage"]
    parts["heel_friction_force"] = soil.parts["friction_force"]
    audit.friction_power += soil.parts["friction_power"]
    audit.damping_power += soil.parts["damping_power"]
    audit.elastic_energy += soil.parts["stored_energy"]


def _add_cylinders(loads, audit, state, cylinder, first_pins, second_pins, commands, name) -> None:
    """A port/starboard pair of cylinders between ``first_pins`` and ``second_pins``
    ((body, local point) each); parts ``{name}_force`` (thrust) and ``{name}_length``."""
    for side, command in enumerate(commands):
        thrust, length, rate = _cylinder(
            loads, state, first_pins[side], second_pins[side], cylinder, command
        )
        loads.parts.setdefault(f"{name}_force", []).append(thrust)
        loads.parts.setdefault(f"{name}_length", []).append(length)
        audit.damping_power += cylinder.damping * rate**2
        audit.elastic_energy += 0.5 * cylinder.stiffness * (length - command) ** 2


def _add_towline(model, body_pose, body_motion, vessel_position, vessel_velocity, loads, audit):
    """The towline's force at the bridle, and the vessel-end force."""
    bridle_arm = body_pose.rotation @ model.geometry.tow_point
    bridle = body_pose.position + bridle_arm
    bridle_velocity = body_motion.of_point(bridle_arm)
    tow, tow_vessel = model.towline.line_forces(
        bridle, bridle_velocity, vessel_position, vessel_velocity
    )
    audit.elastic_energy += model.towline.stored_energy(bridle, vessel_position)
    loads.add(BODY, body_pose, bridle, tow)
    parts = loads.parts
    parts["tow_force_vector"] = tow
    parts["tow_force_vessel_vector"] = np.asarray(tow_vessel, float)
    parts["tow_force_vessel"] = float(norm(tow_vessel))
    parts["bridle_position"] = bridle
    parts["bridle_velocity"] = bridle_velocity
    parts["towline_power"] = float(np.dot(tow, bridle_velocity))
