"""Engine-free description of the plough mechanism and its kinematics.

Six rigid bodies form a tree: the plough **body** (origin at the share tip), the
**steering frame** (yaws about a vertical pivot on the body), two **skid arms** (each
rotates about a hinge on the frame, axis along body y) and two **skid shoes** (each
pitches on a transverse pin at its arm's end, axis along the arm's y; a rigid mount
holds the shoe pitch at zero). A configuration is the vector of eleven generalised
coordinates

    q = [x, y, z, roll, pitch, yaw, steering_angle, arm_angle_port, arm_angle_starboard,
         shoe_pitch_port, shoe_pitch_starboard]

where (x, y, z) is the share tip in the world [m], the attitude follows
:mod:`ploughsim.model.rotations`, the steering angle is the frame's yaw relative to the
body (port positive) and an arm angle is the arm's rotation about body +y from the pose
in which the deck draws it (positive swings the shoe down and back) [rad]. A shoe pitch
is the shoe's rotation on its pin about the arm's +y from the pose in which the deck
draws it (positive nose down) [rad]. With the arm at its drawn angle and the shoe at
zero pitch, the shoe's sole centre is at ``plough.skids.shoe`` and the pin
``shoe_pin_height`` above it.

Both the steady-state solver and the multibody engine adapter build on this module, so
the two see the same points and the same masses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ploughsim.model.rotations import rotation_from_attitude, rotation_y, rotation_z

STANDARD_GRAVITY = 9.80665  # [m/s2]
SIDES = ("port", "starboard")
MIRROR = np.array([1.0, -1.0, 1.0])


@dataclass(frozen=True)
class RigidBodyData:
    """Mass properties of one body.

    Attributes
    ----------
    mass : float
        Mass in air [kg].
    centre_of_gravity : ndarray
        CG in the body's own local frame, relative to its reference point [m].
    inertia : ndarray
        3 x 3 inertia tensor about the CG in the local frame [kg m2].
    submerged_weight : float
        Weight minus buoyancy, (m - rho_w m / rho_eff) g [N]; buoyancy is assumed to act
        at the CG (centre of buoyancy and gravity coincide).
    """

    mass: float
    centre_of_gravity: np.ndarray
    inertia: np.ndarray
    submerged_weight: float


@dataclass(frozen=True)
class MechanismGeometry:
    """All points (local frames) and mass properties of the plough, from a deck.

    Local frames: the body's is the body frame at the share tip; the steering frame's is
    at the pivot with body axes (at zero steering); an arm's is at its hinge with body
    axes at zero arm angle; a shoe's is at its pin with the arm's axes at zero shoe
    pitch. Lists indexed by side hold [port, starboard].

    ``shoe_mount`` is ``"pivot"`` (the shoe pitches on its pin between
    ``shoe_pitch_limits``) or ``"rigid"`` (shoe pitch held at zero).
    """

    body: RigidBodyData
    frame: RigidBodyData
    arms: tuple[RigidBodyData, RigidBodyData]
    shoes: tuple[RigidBodyData, RigidBodyData]  # CG on the pin (shoe local origin)
    tow_point: np.ndarray
    pivot: np.ndarray
    hinges: tuple[np.ndarray, np.ndarray]  # in the frame's local frame (relative to pivot)
    shoe_pins: tuple[np.ndarray, np.ndarray]  # arm local
    shoe_points: tuple[np.ndarray, np.ndarray]  # (n, 3) per shoe, shoe local (from the pin)
    shoe_centres: tuple[np.ndarray, np.ndarray]  # sole centre at zero shoe pitch, arm local
    shoe_mount: str
    shoe_pitch_limits: tuple[float, float]  # [rad], relative to the arm
    heel_points: np.ndarray  # (n, 3) body local
    depth_cylinder_frame_pins: tuple[np.ndarray, np.ndarray]  # frame local
    depth_cylinder_arm_pins: tuple[np.ndarray, np.ndarray]  # arm local
    steering_cylinder_body_pins: tuple[np.ndarray, np.ndarray]  # body local
    steering_cylinder_frame_pins: tuple[np.ndarray, np.ndarray]  # frame local
    share_penetration_angle: float

    @property
    def bodies(self) -> tuple[RigidBodyData, ...]:
        """Mass properties in body order: body, frame, arms (port, starboard), shoes."""
        return (self.body, self.frame, *self.arms, *self.shoes)

    @property
    def total_submerged_weight(self) -> float:
        """Submerged weight of the whole plough [N]."""
        return sum(b.submerged_weight for b in self.bodies)

    @property
    def shoe_pitch_is_free(self) -> bool:
        """Whether the shoe pitch coordinates are degrees of freedom.

        False for a rigid mount, and for a pivoting shoe with one contact point: that
        point and the shoe's CG are on the pin axis, so no load depends on the pitch and
        it is not determined by equilibrium (the pitch is then held at zero).
        """
        return self.shoe_mount == "pivot" and len(self.shoe_points[0]) > 1


@dataclass(frozen=True)
class Pose:
    """World position of a body's reference point and its body-to-world rotation."""

    position: np.ndarray
    rotation: np.ndarray

    def point(self, local: np.ndarray) -> np.ndarray:
        """World position of a local point (or an (n, 3) array of points) [m]."""
        return self.position + np.asarray(local) @ self.rotation.T


#: Number of generalised coordinates (see the module docstring).
COORDINATE_COUNT = 11
#: Index of the port shoe pitch in q; the starboard one follows.
SHOE_PITCH = 9


@dataclass(frozen=True)
class Configuration:
    """Poses of all six bodies for one set of generalised coordinates."""

    body: Pose
    frame: Pose
    arms: tuple[Pose, Pose]
    shoes: tuple[Pose, Pose]

    @property
    def poses(self) -> tuple[Pose, ...]:
        """Poses in body order: body, frame, arms (port, starboard), shoes."""
        return (self.body, self.frame, *self.arms, *self.shoes)


def configuration(geometry: MechanismGeometry, q: np.ndarray) -> Configuration:
    """Forward kinematics: the pose of every body for generalised coordinates ``q``.

    A ``q`` of nine coordinates (no shoe pitches) puts the shoes at zero pitch.
    """
    rotation_body = rotation_from_attitude(q[3], q[4], q[5])
    body = Pose(np.asarray(q[:3], float), rotation_body)
    rotation_frame = rotation_body @ rotation_z(q[6])
    frame = Pose(body.point(geometry.pivot), rotation_frame)
    arms = tuple(
        Pose(frame.point(geometry.hinges[side]), rotation_frame @ rotation_y(q[7 + side]))
        for side in range(2)
    )
    shoe_pitches = q[SHOE_PITCH : SHOE_PITCH + 2] if len(q) > SHOE_PITCH else (0.0, 0.0)
    shoes = tuple(
        Pose(
            arms[side].point(geometry.shoe_pins[side]),
            arms[side].rotation @ rotation_y(shoe_pitches[side]),
        )
        for side in range(2)
    )
    return Configuration(body, frame, arms, shoes)  # type: ignore[arg-type]


def shoe_pitch(configuration: Configuration, side: int) -> float:
    """A shoe's pitch on its pin relative to its arm, nose down positive [rad]."""
    relative = configuration.arms[side].rotation.T @ configuration.shoes[side].rotation
    return float(np.arctan2(relative[0, 2], relative[0, 0]))


def depth_cylinder_length(geometry: MechanismGeometry, side: int, arm_angle: float) -> float:
    """Pin-to-pin length of a depth cylinder at an arm angle [m] (frame-relative)."""
    arm_pin = geometry.hinges[side] + rotation_y(arm_angle) @ geometry.depth_cylinder_arm_pins[side]
    return float(np.linalg.norm(geometry.depth_cylinder_frame_pins[side] - arm_pin))


def steering_cylinder_length(
    geometry: MechanismGeometry, side: int, steering_angle: float
) -> float:
    """Pin-to-pin length of a steering cylinder at a steering angle [m] (body-relative)."""
    frame_pin = (
        geometry.pivot + rotation_z(steering_angle) @ geometry.steering_cylinder_frame_pins[side]
    )
    return float(np.linalg.norm(frame_pin - geometry.steering_cylinder_body_pins[side]))
