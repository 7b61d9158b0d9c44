"""The whole plough model for one scenario, engine-free: geometry, force laws, towline.

:class:`PloughModel` is what both the steady-state solver and the multibody engine
adapter build from. It owns no state; the trench profile (the one piece of state outside
the rigid bodies) is created per run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ploughsim.deck.loader import DeckError, Scenario
from ploughsim.model.body_loads import HeelAndShare, ShoeContact
from ploughsim.model.geometry import (
    MechanismGeometry,
    depth_cylinder_length,
    steering_cylinder_length,
)
from ploughsim.model.rotations import rotation_y, rotation_z
from ploughsim.model.seabed import Seabed
from ploughsim.model.shoe_pivot import ShoePitchStops
from ploughsim.model.soil import soil_model_from_deck
from ploughsim.model.towline import CatenaryTowline, ElasticTowline

#: EA of the "rigid" towline: 1 MN stretches it by 1e-5 of its length.
RIGID_TOWLINE_STRAIN_AT_ONE_MEGANEWTON = 1e-5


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
        return -self.stiffness * (length - commanded_length) - self.damping * rate


@dataclass(frozen=True)
class PloughModel:
    """Everything needed to compute the plough's loads for one scenario."""

    scenario: Scenario
    geometry: MechanismGeometry
    seabed: Seabed
    shoes: tuple[ShoeContact, ShoeContact]
    shoe_stops: ShoePitchStops | None  # None: shoes rigid on their arms
    heel_and_share: HeelAndShare
    depth_cylinder: Cylinder
    steering_cylinder: Cylinder
    towline: ElasticTowline | CatenaryTowline
    speed: float
    vessel_tow_point_height: float

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> PloughModel:
        deck = scenario.deck
        geometry = MechanismGeometry.from_deck(deck)
        base_directory = None if scenario.source is None else scenario.source.parent
        seabed = Seabed.from_deck(deck.seabed, base_directory)
        skids = deck.plough.skids
        shoes = tuple(
            ShoeContact(
                points,
                seabed,
                skids.contact_stiffness,
                skids.contact_damping,
                skids.friction_coefficient,
                skids.lateral_friction_coefficient,
            )
            for points in geometry.shoe_points
        )
        heel = deck.plough.heel
        heel_and_share = HeelAndShare(
            geometry.heel_points,
            seabed,
            soil_model_from_deck(
                deck.soil,
                deck.seabed.water_depth,
                deck.plough.share,
                None if scenario.source is None else scenario.source.parent,
            ),
            deck.plough.share.penetration_angle,
            heel.contact_stiffness,
            heel.contact_damping,
            heel.friction_coefficient,
        )
        line = deck.towline
        if line.kind == "rigid":
            towline = ElasticTowline(
                line.length, 1e6 / RIGID_TOWLINE_STRAIN_AT_ONE_MEGANEWTON, line.damping
            )
        elif line.kind == "elastic":
            towline = ElasticTowline(line.length, line.axial_stiffness, line.damping)
        else:
            # the dynamic line's steady state (and its start) is the quasi-static catenary
            weight = line.submerged_weight_per_length
            if line.kind == "dynamic":
                water = deck.seabed.water_density
                area = math.pi * line.diameter**2 / 4.0
                weight = (line.mass_per_length - water * area) * 9.80665
            towline = CatenaryTowline(
                line.length, weight, line.axial_stiffness, line.seabed_friction_coefficient
            )
        model = cls(
            scenario=scenario,
            geometry=geometry,
            seabed=seabed,
            shoes=shoes,  # type: ignore[arg-type]
            shoe_stops=(
                ShoePitchStops.for_shoe(
                    skids.shoe_pitch_limits,
                    skids.shoe_length,
                    skids.contact_stiffness,
                    skids.contact_damping,
                )
                if skids.shoe_mount == "pivot"
                else None
            ),
            heel_and_share=heel_and_share,
            depth_cylinder=Cylinder(skids.cylinder_stiffness, skids.cylinder_damping),
            steering_cylinder=Cylinder(
                deck.plough.steering.cylinder_stiffness, deck.plough.steering.cylinder_damping
            ),
            towline=towline,
            speed=deck.vessel.speed,
            vessel_tow_point_height=deck.vessel.tow_point_height,
        )
        model.check_reachable()
        return model

    # --- kinematic set-up: arm angle and cylinder lengths for a depth on a level bed ------

    def arm_angle_for_depth(self, side: int, depth: float) -> float:
        """Arm angle that puts the shoe centre on a level bed with the share at ``depth`` [rad].

        Zero pitch and roll; the shoe's own penalty sinkage is not included (the
        steady-state solver corrects for it).
        """
        geometry = self.geometry
        steering = self.scenario.deck.control.steering_angle
        hinge_height = geometry.pivot[2] + (rotation_z(steering) @ geometry.hinges[side])[2]
        shoe = geometry.shoe_centres[side]

        def shoe_height(angle: float) -> float:
            return -depth + hinge_height + (rotation_y(angle) @ shoe)[2]

        return float(brentq(shoe_height, -1.2, 1.2, xtol=1e-12))

    def reachable_depths(self) -> tuple[float, float]:
        """Share depths the depth cylinders can reach on a level bed, (shallowest, deepest) [m]."""
        return linkage_depth_range(self.geometry, self.scenario.deck.plough.skids)

    def check_reachable(self) -> None:
        """Refuse a target depth the skid geometry and cylinder stroke cannot reach."""
        deck = self.scenario.deck
        shallow, deep = self.reachable_depths()
        target = deck.control.target_depth
        if math.isnan(shallow):  # no arm pose at all: the pins, not the depth, are wrong
            raise DeckError(
                [
                    (
                        "plough.skids.cylinder_body_pin",
                        "no skid-arm pose keeps the shoe below the hinge with the depth "
                        "cylinder between cylinder_minimum_length and cylinder_maximum_length; "
                        "check the cylinder pins and lengths",
                    )
                ]
            )
        if not (shallow <= target <= deep):
            raise DeckError(
                [
                    (
                        "control.target_depth",
                        f"must be within the depth the skids and cylinder stroke reach, "
                        f"{shallow:.3f} m to {deep:.3f} m, got {target:g} m",
                    )
                ]
            )
        drop = self.vessel_tow_point_height - (self.geometry.tow_point[2] - target)
        if deck.towline.kind != "catenary" and deck.towline.length <= abs(drop):
            raise DeckError(
                [
                    (
                        "towline.length",
                        f"must exceed the height of the vessel tow point above the bridle "
                        f"({abs(drop):.2f} m), got {deck.towline.length:g} m",
                    )
                ]
            )

    def steering_cylinder_commanded_lengths(self) -> tuple[float, float]:
        """Lengths the steering servo holds for the commanded steering angle [m]."""
        angle = self.scenario.deck.control.steering_angle
        return tuple(steering_cylinder_length(self.geometry, s, angle) for s in range(2))  # type: ignore[return-value]


def linkage_depth_range(geometry: MechanismGeometry, skids) -> tuple[float, float]:
    """Share depths the skid linkage can set on a rigid level bed, (shallowest, deepest) [m].

    Arm poses with the depth cylinder within its stroke and the shoe below its hinge, at
    zero pitch and steering. An outer bound: whether a depth in it can be towed is the
    steady solve's to say (:mod:`ploughsim.depth_range`).
    """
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
