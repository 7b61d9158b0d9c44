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

from ploughsim.laws.contact import body_points_contact
from ploughsim.laws.share import share_force_law
from ploughsim.model.seabed import Seabed
from ploughsim.model.soil import SoilModel


def forward_speed_of(rotation, velocity) -> float:
    """Speed of the reference point along the body's horizontal heading [m/s]."""
    forward_x, forward_y = float(rotation[0][0]), float(rotation[1][0])
    length = math.sqrt(forward_x * forward_x + forward_y * forward_y)
    forward_x, forward_y = forward_x / length, forward_y / length
    return float(velocity[0]) * forward_x + float(velocity[1]) * forward_y


@dataclass
class BodyLoad:
    """Resultant of one element on its body, and its parts."""

    force: np.ndarray
    torque: np.ndarray  # about the body's reference point [N m]
    parts: dict[str, float] = field(default_factory=dict)


#: Names of the contact law's outputs after its force and torque, in its order.
_CONTACT_PARTS = (
    "normal_force",
    "sinkage",
    "friction_force",
    "lateral_force",
    "friction_power",
    "damping_power",
    "stored_energy",
)
_NO_HEIGHTS = np.zeros(0)
_NO_NORMALS = np.zeros((0, 3))


def _contacts(
    points_local: np.ndarray,
    position: np.ndarray,
    rotation: np.ndarray,
    velocity: np.ndarray,
    angular_velocity: np.ndarray,
    floor: Callable[[float, float], float] | None,
    seabed: Seabed,
    stiffness: float,
    damping: float,
    friction_along: float,
    friction_across: float,
) -> BodyLoad:
    """Sum of point contacts of body points against the seabed, or a floor z = floor(x, y).

    The law is :func:`ploughsim.laws.contact.body_points_contact`. The seabed normals come
    from its compiled table when it has one; otherwise (features, gridded bathymetry) they
    and the heights are evaluated here point by point and handed to the same law.
    """
    position = np.asarray(position, dtype=float)
    rotation = np.asarray(rotation, dtype=float)
    velocity = np.asarray(velocity, dtype=float)
    angular_velocity = np.asarray(angular_velocity, dtype=float)
    table = seabed.table
    heights, normals = _NO_HEIGHTS, _NO_NORMALS
    if floor is not None or table.shape[0] == 0:
        world = (position + points_local @ rotation.T).tolist()
        surface = seabed.height if floor is None else floor
        heights = np.array([surface(x, y) for x, y, _ in world])
        if table.shape[0] == 0:
            normals = np.array([seabed.normal(x, y) for x, y, _ in world])
    out = body_points_contact(
        points_local,
        position,
        rotation,
        velocity,
        angular_velocity,
        table,
        heights,
        normals,
        stiffness,
        damping,
        friction_along,
        friction_across,
    )
    return BodyLoad(
        np.array(out[0:3]), np.array(out[3:6]), dict(zip(_CONTACT_PARTS, out[6:], strict=True))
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
            None,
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
        depth = self.share_depth(position)
        forward_speed = float(forward_speed_of(rotation, velocity))
        resistance = self.soil.resistance(depth, forward_speed, distance=float(position[0]))
        centre = resistance.centre_of_pressure
        fx, fy, fz, tx, ty, tz, along, height, horizontal, soil_power = share_force_law(
            np.asarray(rotation, dtype=float),
            np.asarray(velocity, dtype=float),
            np.asarray(angular_velocity, dtype=float),
            depth,
            resistance.forward,
            resistance.lateral_coefficient,
            resistance.vertical,
            centre is not None,
            0.0 if centre is None else centre[0],
            0.0 if centre is None else centre[1],
            self.penetration_angle,
        )
        heel.force += (fx, fy, fz)
        heel.torque += (tx, ty, tz)
        heel.parts.update(
            {
                "share_depth": depth,
                "soil_force_static": resistance.static,
                "soil_force_rate": resistance.rate,
                "share_vertical_force": resistance.vertical,
                "share_centre_of_pressure": (along, height),
                "share_force_terms": dict(resistance.terms),
                "share_horizontal_force": horizontal,
                "soil_power": soil_power,
            }
        )
        return heel
