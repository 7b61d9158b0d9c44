"""Force elements that act on one rigid body, evaluated from that body's state.

Each element maps the pose and velocity of its body's reference point to a resultant
force and a torque about that point, and reports the parts (normal forces, friction,
soil terms) and power terms an energy audit needs. The steady-state solver and the
multibody engine call the same methods, so both use identical force laws.

Conventions: world frame, SI units; ``velocity`` is the velocity of the reference
point and ``angular_velocity`` the body's angular velocity, both in world axes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ploughsim.model.contact import point_contact
from ploughsim.model.seabed import Seabed
from ploughsim.model.soil import SoilModel
from ploughsim.model.vectors import cross, norm

#: Regularisation speed of the share's forward and sideways resistance [m/s].
SHARE_REGULARISATION_SPEED = 0.005


@dataclass
class BodyLoad:
    """Resultant of one element on its body, and its parts."""

    force: np.ndarray
    torque: np.ndarray  # about the body's reference point [N m]
    parts: dict[str, float] = field(default_factory=dict)


def _horizontal_heading(rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    forward = np.array([rotation[0, 0], rotation[1, 0], 0.0])
    forward /= norm(forward)
    return forward, np.array([-forward[1], forward[0], 0.0])


def _contacts(
    points_local: np.ndarray,
    position: np.ndarray,
    rotation: np.ndarray,
    velocity: np.ndarray,
    angular_velocity: np.ndarray,
    surface: Callable[[float, float], float],
    seabed: Seabed,
    stiffness: float,
    damping: float,
    friction_along: float,
    friction_across: float,
) -> BodyLoad:
    """Sum of point contacts of body points against a surface z = surface(x, y)."""
    # Plain floats throughout: the engine calls this several times a step, and small numpy
    # arrays cost more in overhead than the arithmetic (the terrain also has a float path).
    fx = fy = fz = tx = ty = tz = 0.0
    normal_total = friction_total = lateral_total = 0.0
    deepest = -math.inf  # the largest penetration of any point (negative: clear of it) [m]
    friction_power = damping_power = stored = 0.0
    along = _horizontal_heading(rotation)[0].tolist()
    vx, vy, vz = velocity.tolist()
    wx, wy, wz = angular_velocity.tolist()
    px, py, pz = position.tolist()
    for ax, ay, az in (rotation @ points_local.T).T.tolist():
        x, y, z = px + ax, py + ay, pz + az
        point_velocity = (vx + wy * az - wz * ay, vy + wz * ax - wx * az, vz + wx * ay - wy * ax)
        nx, ny, nz = seabed.normal(x, y).tolist()
        penetration = (surface(x, y) - z) * nz
        deepest = max(deepest, penetration)
        along_normal = along[0] * nx + along[1] * ny + along[2] * nz
        sx, sy, sz = (
            along[0] - along_normal * nx,
            along[1] - along_normal * ny,
            along[2] - along_normal * nz,
        )
        length = math.sqrt(sx * sx + sy * sy + sz * sz)
        sx, sy, sz = sx / length, sy / length, sz / length
        result = point_contact(
            penetration,
            point_velocity,
            (nx, ny, nz),
            (sx, sy, sz),
            stiffness,
            damping,
            friction_along,
            friction_across,
        )
        cx, cy, cz = result.force
        fx, fy, fz = fx + cx, fy + cy, fz + cz
        tx, ty, tz = tx + ay * cz - az * cy, ty + az * cx - ax * cz, tz + ax * cy - ay * cx
        normal_total += result.normal_force
        friction_total += norm(result.friction_force)
        # sideways (across the shoe, port positive) part: normal x along_surface
        lateral_total += (
            cx * (ny * sz - nz * sy) + cy * (nz * sx - nx * sz) + cz * (nx * sy - ny * sx)
        )
        friction_power += result.friction_power
        damping_power += result.damping_power
        stored += result.stored_energy
    force, torque = np.array((fx, fy, fz)), np.array((tx, ty, tz))
    return BodyLoad(
        force,
        torque,
        {
            "normal_force": normal_total,
            "sinkage": deepest,
            "friction_force": friction_total,
            "lateral_force": lateral_total,
            "friction_power": friction_power,
            "damping_power": damping_power,
            "stored_energy": stored,
        },
    )


@dataclass(frozen=True)
class ShoeContact:
    """A skid shoe's contact points against the seabed, on a skid-arm body.

    Parameters are per shoe: the stiffness and damping are shared equally by its points.
    Friction is anisotropic: ``friction_along`` along the shoe's heading, ``friction_across``
    across it (fins and shoe sides), see :func:`ploughsim.model.contact.point_contact`.
    """

    points_local: np.ndarray
    seabed: Seabed
    stiffness: float
    damping: float
    friction_along: float
    friction_across: float

    def evaluate(self, position, rotation, velocity, angular_velocity) -> BodyLoad:
        count = len(self.points_local)
        return _contacts(
            self.points_local,
            position,
            rotation,
            velocity,
            angular_velocity,
            self.seabed.height,
            self.seabed,
            self.stiffness / count,
            self.damping / count,
            self.friction_along,
            self.friction_across,
        )


@dataclass(frozen=True)
class HeelAndShare:
    r"""Soil loads on the plough body: share resistance plus heel bearing on the trench floor.

    The share's reference point is its tip (the body frame origin). Share depth is
    :math:`D = h(x_t, y_t) - z_t`. The forward resistance acts against the horizontal
    heading, the vertical force downward, and both act on the share face at
    :math:`D/3` above the tip (resultant of a passive pressure growing linearly with depth,
    docs/references.md#ride-out), unless the soil model gives its own line of action (the
    wedge-mechanics model does: ``ShareResistance.centre_of_pressure``). Sideways, the
    share resists slip with
    :math:`F_y = -C_{lat} v_y / \sqrt{v_x^2 + v_y^2 + v_\epsilon^2}`.

    The heel points bear on ``floor(x, y)``: the trench floor the tip cut before
    (:class:`ploughsim.model.trench.TrenchProfile`), or in steady state the tip's own
    elevation.
    """

    heel_points_local: np.ndarray
    seabed: Seabed
    soil: SoilModel
    penetration_angle: float
    heel_stiffness: float
    heel_damping: float
    heel_friction: float

    def share_depth(self, tip_position) -> float:
        """Depth of the share tip below the local seabed [m]."""
        return float(self.seabed.height(tip_position[0], tip_position[1]) - tip_position[2])

    def evaluate(
        self, position, rotation, velocity, angular_velocity, floor: Callable[[float, float], float]
    ) -> BodyLoad:
        count = len(self.heel_points_local)
        heel = _contacts(
            self.heel_points_local,
            position,
            rotation,
            velocity,
            angular_velocity,
            floor,
            self.seabed,
            self.heel_stiffness / count,
            self.heel_damping / count,
            self.heel_friction,
            self.heel_friction,
        )
        forward, sideways = _horizontal_heading(rotation)
        depth = self.share_depth(position)
        forward_speed = float(np.dot(velocity, forward))
        sideways_speed = float(np.dot(velocity, sideways))
        resistance = self.soil.resistance(depth, forward_speed, distance=float(position[0]))
        regularised = math.sqrt(
            forward_speed**2 + sideways_speed**2 + SHARE_REGULARISATION_SPEED**2
        )
        share_force = (
            -resistance.forward * forward_speed / regularised * forward
            - resistance.lateral_coefficient * sideways_speed / regularised * sideways
            - np.array([0.0, 0.0, resistance.vertical])
        )
        if resistance.centre_of_pressure is None:
            lever = max(depth, 0.0) / 3.0
            along, height = -lever / math.tan(self.penetration_angle), lever
        else:
            along, height = resistance.centre_of_pressure
        application = along * forward + np.array([0.0, 0.0, height])
        application_velocity = velocity + cross(angular_velocity, application)
        heel.force += share_force
        heel.torque += cross(application, share_force)
        heel.parts.update(
            {
                "share_depth": depth,
                "soil_force_static": resistance.static,
                "soil_force_rate": resistance.rate,
                "share_vertical_force": resistance.vertical,
                "share_centre_of_pressure": (along, height),
                "share_force_terms": dict(resistance.terms),
                "share_horizontal_force": float(norm(share_force[:2])),
                "soil_power": float(np.dot(share_force, application_velocity)),
            }
        )
        return heel
