"""The whole plough model for one scenario, engine-free: geometry, force laws, towline.

:class:`PloughModel` is what both the steady-state solver and the multibody engine
adapter build from. It owns no state; the trench profile (the one piece of state outside
the rigid bodies) is created per run.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ploughsim.control.settings import DepthControlSettings, SteeringControlSettings
from ploughsim.laws.mechanism import servo_cylinder_law
from ploughsim.model.body_loads import HeelAndShare, ShoeContact
from ploughsim.model.dynamic_towline import DynamicLineSettings
from ploughsim.model.geometry import (
    MechanismGeometry,
    depth_cylinder_length,
    steering_cylinder_length,
)
from ploughsim.model.rotations import rotation_y, rotation_z
from ploughsim.model.seabed import Seabed
from ploughsim.model.settings import (
    ControlSettings,
    SkidSettings,
    SolverSettings,
    TowlineSettings,
)
from ploughsim.model.shoe_pivot import ShoePitchStops
from ploughsim.model.towing_limits import TowingLimits
from ploughsim.model.towline import Towline
from ploughsim.model.winch import WinchSettings
from ploughsim.vessel.settings import VesselSettings


@dataclass(frozen=True)
class Cylinder:
    """Hydraulic cylinder held at a commanded length by its servo: a stiff spring-damper.

    Force along the cylinder, **positive in compression (thrust)**:
    :math:`F = -k (L - L_{cmd}) - c \\dot L`. The stiffness stands for oil compressibility
    and hose compliance, the damping for valve losses.
    """

    stiffness: float
    damping: float

    def thrust(self, length: float, rate: float, commanded_length: float) -> float:
        return servo_cylinder_law(
            float(length), float(rate), float(commanded_length), self.stiffness, self.damping
        )


@dataclass(frozen=True)
class PloughModel:
    """Everything needed to compute the plough's loads for one scenario.

    Plain frozen data: built from a scenario by :func:`ploughsim.build.build_plough_model`,
    it holds no deck.
    """

    geometry: MechanismGeometry
    seabed: Seabed
    shoes: tuple[ShoeContact, ShoeContact]
    shoe_stops: ShoePitchStops | None  # None: shoes rigid on their arms
    heel_and_share: HeelAndShare
    depth_cylinder: Cylinder
    steering_cylinder: Cylinder
    towline: Towline  # any kind: see ploughsim.model.towline.Towline
    speed: float  # vessel speed over ground [m/s]
    vessel_tow_point_height: float  # [m]
    control: ControlSettings
    skids: SkidSettings
    heel_contact_stiffness: float  # [N/m]
    share_base_length: float  # tip to heel [m]
    towline_settings: TowlineSettings
    solver: SolverSettings
    depth_control: DepthControlSettings
    steering_control: SteeringControlSettings
    vessel: VesselSettings  # at the deck's set speed (see ploughsim.cosimulation.run_start)
    winch: WinchSettings | None  # None: the towline's length is fixed
    dynamic_line: DynamicLineSettings | None  # MoorDyn's line of a dynamic towline, or None
    towing_limits: TowingLimits

    # --- kinematic set-up: arm angle and cylinder lengths for a depth on a level bed ------

    def arm_angle_for_depth(self, side: int, depth: float) -> float:
        """Arm angle that puts the shoe centre on a level bed with the share at ``depth`` [rad].

        Zero pitch and roll; the shoe's own penalty sinkage is not included (the
        steady-state solver corrects for it).
        """
        geometry = self.geometry
        steering = self.control.steering_angle
        hinge_height = geometry.pivot[2] + (rotation_z(steering) @ geometry.hinges[side])[2]
        shoe = geometry.shoe_centres[side]

        def shoe_height(angle: float) -> float:
            return -depth + hinge_height + (rotation_y(angle) @ shoe)[2]

        return float(brentq(shoe_height, -1.2, 1.2, xtol=1e-12))

    def reachable_depths(self) -> tuple[float, float]:
        """Share depths the depth cylinders can reach on a level bed, (shallowest, deepest) [m]."""
        return linkage_depth_range(self.geometry, self.skids)

    def steering_cylinder_commanded_lengths(self) -> tuple[float, float]:
        """Lengths the steering servo holds for the commanded steering angle [m]."""
        angle = self.control.steering_angle
        return tuple(steering_cylinder_length(self.geometry, s, angle) for s in range(2))  # type: ignore[return-value]


#: linkage_depth_range's answers by the values it reads (a scan of 2401 arm poses, some
#: 20 ms; building a model asks twice, and the route assessment builds one per node).
_LINKAGE_RANGES: dict[bytes, tuple[float, float]] = {}


def linkage_depth_range(geometry: MechanismGeometry, skids: SkidSettings) -> tuple[float, float]:
    """Share depths the skid linkage can set on a rigid level bed, (shallowest, deepest) [m].

    Arm poses with the depth cylinder within its stroke and the shoe below its hinge, at
    zero pitch and steering. An outer bound: whether a depth in it can be towed is the
    steady solve's to say (:mod:`ploughsim.depth_range`). Remembered by the exact values
    it reads (the same answer, bitwise).
    """
    key = np.concatenate(
        [
            [geometry.pivot[2], skids.cylinder_minimum_length, skids.cylinder_maximum_length],
            geometry.hinges[0],
            geometry.shoe_centres[0],
            geometry.depth_cylinder_arm_pins[0],
            geometry.depth_cylinder_frame_pins[0],
        ]
    ).tobytes()
    if key not in _LINKAGE_RANGES:
        if len(_LINKAGE_RANGES) > 256:  # a long-lived process sweeping ploughs
            _LINKAGE_RANGES.clear()
        _LINKAGE_RANGES[key] = _scanned_linkage_depth_range(geometry, skids)
    return _LINKAGE_RANGES[key]


def _scanned_linkage_depth_range(
    geometry: MechanismGeometry, skids: SkidSettings
) -> tuple[float, float]:
    hinge_height = geometry.pivot[2] + geometry.hinges[0][2]
    shoe = geometry.shoe_centres[0]
    angles = np.linspace(-1.2, 1.2, 2401)
    lengths = np.array([depth_cylinder_length(geometry, 0, a) for a in angles])
    shoe_drop = np.array([(rotation_y(a) @ shoe)[2] for a in angles])
    # Only arm poses that keep the shoe below the hinge are physical skid positions.
    usable = (
        (lengths >= skids.cylinder_minimum_length)
        & (lengths <= skids.cylinder_maximum_length)
        & (shoe_drop < 0.0)
    )
    if not usable.any():
        return (float("nan"), float("nan"))
    depths = hinge_height + shoe_drop[usable]
    return float(depths.min()), float(depths.max())
