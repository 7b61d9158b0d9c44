"""Compile the deck's ``[plough]`` section into the mechanism geometry and mass properties.

The geometry's frames and coordinates are those of :mod:`ploughsim.model.geometry`; here
only the deck's points are mirrored to starboard, shifted to the steering pivot and the
bodies' submerged weights taken with the water of ``[seabed]``.
"""

from __future__ import annotations

import numpy as np

from ploughsim.deck.schema import Deck
from ploughsim.model.geometry import (
    MIRROR,
    STANDARD_GRAVITY,
    MechanismGeometry,
    RigidBodyData,
)


def build_mechanism_geometry(deck: Deck) -> MechanismGeometry:
    """The mechanism geometry and mass properties of the deck's plough."""
    plough = deck.plough
    water = deck.seabed.water_density if deck.seabed.water_depth > 0.0 else 0.0
    buoyancy_factor = 1.0 - water / plough.effective_density

    def rigid(mass, cg, principal) -> RigidBodyData:
        return RigidBodyData(
            mass=mass,
            centre_of_gravity=np.asarray(cg, float),
            inertia=np.diag(principal),
            submerged_weight=mass * STANDARD_GRAVITY * buoyancy_factor,
        )

    pivot = np.asarray(plough.steering.pivot, float)
    skids = plough.skids
    hinge_port = np.asarray(skids.hinge, float)
    mirror = (np.ones(3), MIRROR)

    def along_shoe(centre: np.ndarray, count: int, length: float) -> np.ndarray:
        if count == 1:
            return centre[None, :]
        offsets = np.linspace(-0.5 * length, 0.5 * length, count)
        return centre[None, :] + offsets[:, None] * np.array([1.0, 0.0, 0.0])

    shoe = np.asarray(skids.shoe, float)
    pin_offset = np.array([0.0, 0.0, skids.shoe_pin_height])
    shoe_inertia = skids.shoe_inertia
    if shoe_inertia is None:
        # a uniform plate of the shoe's plan size (its thickness neglected)
        length, width = skids.shoe_length, skids.shoe_width
        shoe_inertia = tuple(
            skids.shoe_mass / 12.0 * value for value in (width**2, length**2, length**2 + width**2)
        )
    shoe_body = rigid(skids.shoe_mass, np.zeros(3), shoe_inertia)
    heel = plough.heel
    heel_x = -plough.share.base_length
    if heel.contact_points == 1:
        heel_points = np.array([[heel_x, 0.0, 0.0]])
    else:
        ys = np.linspace(-0.5 * heel.width, 0.5 * heel.width, heel.contact_points)
        heel_points = np.array([[heel_x, y, 0.0] for y in ys])
    arm = rigid(skids.arm_mass, skids.arm_centre_of_gravity, skids.arm_inertia)
    arm_starboard = RigidBodyData(
        arm.mass, arm.centre_of_gravity * MIRROR, arm.inertia, arm.submerged_weight
    )
    steering = plough.steering
    return MechanismGeometry(
        body=rigid(plough.body.mass, plough.body.centre_of_gravity, plough.body.inertia),
        frame=rigid(
            steering.frame_mass,
            np.asarray(steering.frame_centre_of_gravity) - pivot,
            steering.frame_inertia,
        ),
        arms=(arm, arm_starboard),
        shoes=(shoe_body, shoe_body),
        tow_point=np.asarray(plough.body.tow_point, float),
        pivot=pivot,
        hinges=tuple((hinge_port - pivot) * m for m in mirror),
        shoe_pins=tuple((shoe + pin_offset) * m for m in mirror),
        shoe_points=tuple(
            along_shoe(-pin_offset, skids.shoe_contact_points, skids.shoe_length) for _ in mirror
        ),
        shoe_centres=tuple(shoe * m for m in mirror),
        shoe_mount=skids.shoe_mount,
        shoe_pitch_limits=tuple(skids.shoe_pitch_limits),
        heel_points=heel_points,
        depth_cylinder_frame_pins=tuple(
            (hinge_port + np.asarray(skids.cylinder_body_pin) - pivot) * m for m in mirror
        ),
        depth_cylinder_arm_pins=tuple(np.asarray(skids.cylinder_arm_pin) * m for m in mirror),
        steering_cylinder_body_pins=tuple(
            np.asarray(steering.cylinder_body_pin) * m for m in mirror
        ),
        steering_cylinder_frame_pins=tuple(
            (np.asarray(steering.cylinder_frame_pin) - pivot) * m for m in mirror
        ),
        share_penetration_angle=plough.share.penetration_angle,
    )
