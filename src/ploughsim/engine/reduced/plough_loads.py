"""All loads on the six bodies in one compiled call, from the compiled laws of ploughsim.laws.

The same laws, in the same order, as :func:`ploughsim.model.loads.evaluate_loads` (which
the recorder and the steady solver use), for the cases every law has a compiled form:
a seabed with a compiled terrain table, a sand or clay share law and a straight elastic
towline (:func:`compiled_case` says whether a model is one; other models run the engine
with :func:`~ploughsim.model.loads.evaluate_loads` as their load function). Loads are
forces at each body's reference point and torques about it, world axes [N, N m].

``laws`` packs the models' parameters as plain floats, in the order of the ``LAW_*``
indices below (:func:`law_parameters` builds it).
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.equations import rotate
from ploughsim.laws.contact import body_points_contact
from ploughsim.laws.mechanism import apply_point_force, apply_weights, two_pin_cylinder
from ploughsim.laws.share import share_force_law
from ploughsim.laws.soil import clay_share_law, sand_share_law
from ploughsim.laws.stops import pitch_stop_law
from ploughsim.laws.terrain import terrain_point
from ploughsim.laws.towline import elastic_tension_law
from ploughsim.laws.trench import trench_floor_law

# indices into the ``laws`` vector
SHOE_STIFFNESS, SHOE_DAMPING, SHOE_FRICTION_ALONG, SHOE_FRICTION_ACROSS = 0, 1, 2, 3
HAS_STOPS, STOP_MINIMUM, STOP_MAXIMUM, STOP_STIFFNESS, STOP_DAMPING = 4, 5, 6, 7, 8
HEEL_STIFFNESS, HEEL_DAMPING, HEEL_FRICTION, PENETRATION_ANGLE = 9, 10, 11, 12
DEPTH_STIFFNESS, DEPTH_DAMPING, STEERING_STIFFNESS, STEERING_DAMPING = 13, 14, 15, 16
SOIL_KIND, SOIL_PARAMETERS = 17, 18  # then 8 soil parameters
LAW_COUNT = 26
SAND, CLAY = 0.0, 1.0
# indices into the per-step ``line`` vector: stiffness EA/L0, L0, damping, payout rate
LINE_STIFFNESS, LINE_LENGTH, LINE_DAMPING, LINE_PAYOUT = 0, 1, 2, 3

# the ``elements`` output of plough_loads: each shoe's and the heel's contact outputs
# (ploughsim.laws.contact.body_points_contact's 13 values), then the share's
ELEMENT_OUTPUTS = 13
SHARE_ROW = 3  # share depth, static, rate, vertical, then share_force_law's 10 values
SHARE_OUTPUTS = 14
_NO_HEIGHTS = np.zeros(0)
_NO_NORMALS = np.zeros((0, 3))


def compiled_case(model) -> bool:
    """Whether every law of ``model`` has a compiled form the engine can call per step."""
    from ploughsim.model.soil import ClayUndrainedModel, SandCathieWintgensModel
    from ploughsim.model.towline import ElasticTowline
    from ploughsim.soil.along_track import AlongTrackShareModel

    seabed = model.heel_and_share.seabed
    soil = model.heel_and_share.soil
    # an along-track soil of compiled laws: the engine sets its row per step (soil_track)
    laws = soil.models if type(soil) is AlongTrackShareModel else (soil,)
    return (
        seabed.table.shape[0] > 0
        and all(type(law) in (SandCathieWintgensModel, ClayUndrainedModel) for law in laws)
        and type(model.towline) is ElasticTowline
        and len({len(shoe.points_local) for shoe in model.shoes}) == 1
    )


def load_model_arrays(geometry, constants) -> tuple:
    """The ``model_arrays`` tuple of :func:`plough_loads` for a geometry and its constants."""
    return (
        constants.centres_of_gravity,
        constants.submerged_weights,
        np.array(geometry.shoe_points, float),
        np.asarray(geometry.heel_points, float),
        np.asarray(geometry.tow_point, float),
        np.array(geometry.depth_cylinder_frame_pins, float),
        np.array(geometry.depth_cylinder_arm_pins, float),
        np.array(geometry.steering_cylinder_body_pins, float),
        np.array(geometry.steering_cylinder_frame_pins, float),
    )


def law_parameters(model) -> np.ndarray:
    """The ``laws`` vector of a model for which :func:`compiled_case` holds."""
    laws = np.zeros(LAW_COUNT)
    shoe = model.shoes[0]
    count = len(shoe.points_local)
    laws[SHOE_STIFFNESS] = shoe.stiffness / count
    laws[SHOE_DAMPING] = shoe.damping / count
    laws[SHOE_FRICTION_ALONG] = shoe.friction_along
    laws[SHOE_FRICTION_ACROSS] = shoe.friction_across
    stops = model.shoe_stops
    if stops is not None:
        laws[HAS_STOPS] = 1.0
        laws[STOP_MINIMUM : STOP_DAMPING + 1] = (
            stops.minimum,
            stops.maximum,
            stops.stiffness,
            stops.damping,
        )
    heel = model.heel_and_share
    heel_count = len(heel.heel_points_local)
    laws[HEEL_STIFFNESS] = heel.heel_stiffness / heel_count
    laws[HEEL_DAMPING] = heel.heel_damping / heel_count
    laws[HEEL_FRICTION] = heel.heel_friction
    laws[PENETRATION_ANGLE] = heel.penetration_angle
    laws[DEPTH_STIFFNESS] = model.depth_cylinder.stiffness
    laws[DEPTH_DAMPING] = model.depth_cylinder.damping
    laws[STEERING_STIFFNESS] = model.steering_cylinder.stiffness
    laws[STEERING_DAMPING] = model.steering_cylinder.damping
    soil = heel.soil
    # an along-track soil starts with its first law (the engine sets the tip's per step)
    laws[SOIL_KIND : SOIL_PARAMETERS + 8] = soil_parameters(getattr(soil, "models", (soil,))[0])
    return laws


def soil_parameters(soil) -> np.ndarray:
    """The ``laws`` entries ``SOIL_KIND`` to ``SOIL_PARAMETERS + 8`` of a sand or clay law."""
    from ploughsim.model.soil import SandCathieWintgensModel

    if isinstance(soil, SandCathieWintgensModel):
        kind = SAND
        values = (
            soil.unit_weight,
            soil.static_coefficient,
            soil.rate_coefficient,
            soil.cavitation_coefficient,
            soil.permeability,
            soil.water_depth,
            soil.vertical_force_ratio,
            soil.lateral_resistance_ratio,
        )
    else:
        kind = CLAY
        values = (
            soil.undrained_shear_strength,
            soil.clay_coefficient,
            soil.rate_factor_per_log_cycle,
            soil.reference_velocity,
            soil.vertical_force_ratio,
            soil.lateral_resistance_ratio,
            0.0,
            0.0,
        )
    return np.array((kind, *values), dtype=float)


@compiled
def apply_cylinders(
    positions,
    rotations,
    velocities,
    angular_velocities,
    model_arrays,
    laws,
    commands,
    force,
    torque,
):
    """Add the depth cylinders' (frame to arm) and the steering cylinders' (body to frame)
    forces to ``force`` and ``torque`` (6, 3); returns their rates (4,) [m/s], depth port,
    starboard, then steering port, starboard
    (:func:`ploughsim.laws.mechanism.two_pin_cylinder`)."""
    depth_frame_pins, depth_arm_pins = model_arrays[5], model_arrays[6]
    steering_body_pins, steering_frame_pins = model_arrays[7], model_arrays[8]
    rates = np.empty(4)
    for side in range(2):
        rates[side] = two_pin_cylinder(
            positions,
            rotations,
            velocities,
            angular_velocities,
            1,
            depth_frame_pins[side],
            2 + side,
            depth_arm_pins[side],
            laws[DEPTH_STIFFNESS],
            laws[DEPTH_DAMPING],
            commands[side],
            force,
            torque,
        )[2]
    for side in range(2):
        rates[2 + side] = two_pin_cylinder(
            positions,
            rotations,
            velocities,
            angular_velocities,
            0,
            steering_body_pins[side],
            1,
            steering_frame_pins[side],
            laws[STEERING_STIFFNESS],
            laws[STEERING_DAMPING],
            commands[2 + side],
            force,
            torque,
        )[2]
    return rates


@compiled
def bridle_motion(tip, rotation, velocity, angular_velocity, tow_point):
    """World position and velocity (3,) of the bridle, the body's ``tow_point`` [m, m/s]:
    :math:`\\mathbf p = \\mathbf p_0 + R\\,\\mathbf r`,
    :math:`\\mathbf v = \\mathbf v_0 + \\boldsymbol\\omega \\times R\\,\\mathbf r`."""
    bridle_arm = np.array(rotate(rotation, tow_point[0], tow_point[1], tow_point[2]))
    bridle = tip + bridle_arm
    omega = angular_velocity
    bridle_velocity = np.empty(3)
    bridle_velocity[0] = velocity[0] + omega[1] * bridle_arm[2] - omega[2] * bridle_arm[1]
    bridle_velocity[1] = velocity[1] + omega[2] * bridle_arm[0] - omega[0] * bridle_arm[2]
    bridle_velocity[2] = velocity[2] + omega[0] * bridle_arm[1] - omega[1] * bridle_arm[0]
    return bridle, bridle_velocity


@compiled
def towline_at_bridle(
    tip, rotation, velocity, angular_velocity, tow_point, vessel_position, vessel_velocity, line
):
    """The elastic towline between the bridle and the vessel: bridle position (3,) [m],
    chord to the vessel (3,) [m], tension [N], chord length [m] and stretch rate [m/s]
    (:func:`ploughsim.laws.towline.elastic_tension_law`); ``line`` holds stiffness,
    unstretched length, damping and payout rate at ``LINE_*``. One function for the
    loads and the energy audit, so both see the same tension."""
    bridle, bridle_velocity = bridle_motion(tip, rotation, velocity, angular_velocity, tow_point)
    chord = vessel_position - bridle
    closing = vessel_velocity - bridle_velocity
    tension, distance, stretch_rate = elastic_tension_law(
        chord[0],
        chord[1],
        chord[2],
        closing[0],
        closing[1],
        closing[2],
        line[LINE_STIFFNESS],
        line[LINE_LENGTH],
        line[LINE_DAMPING],
        line[LINE_PAYOUT],
    )
    return bridle, chord, tension, distance, stretch_rate


@compiled
def plough_loads(
    positions,
    rotations,
    velocities,
    angular_velocities,
    model_arrays,
    laws,
    terrain,
    trench,
    trench_count,
    trench_slope,
    commands,
    line,
    vessel_position,
    vessel_velocity,
):
    """Force (6, 3) and torque (6, 3) on every body, world axes [N, N m], and the elements'
    outputs (4, 14): rows 0 and 1 the shoes', row 2 the heel's contact outputs
    (:func:`ploughsim.laws.contact.body_points_contact`, 13 values), row 3 the share's
    depth, static and rate resistance, vertical force and :func:`share_force_law`'s values.

    Parameters
    ----------
    positions, rotations, velocities, angular_velocities
        The six bodies' reference points (from the tree kinematics).
    model_arrays
        Tuple (centres of gravity (6, 3), submerged weights (6,), shoe points (2, n, 3)
        shoe local, heel points (m, 3) body local, tow point (3,), depth-cylinder frame
        pins (2, 3), depth-cylinder arm pins (2, 3), steering-cylinder body pins (2, 3),
        steering-cylinder frame pins (2, 3)) [m, N].
    laws
        The law parameters (:func:`law_parameters`).
    terrain
        The seabed's compiled table (:mod:`ploughsim.laws.terrain`).
    trench, trench_count, trench_slope
        The trench stations (4, capacity): x, floor z, tip y, cross slope, of which the
        first ``trench_count`` hold, and the slope behind the first
        (:class:`ploughsim.model.trench.TrenchProfile`).
    commands
        Depth-cylinder commands (port, starboard), steering commands (port, starboard) [m].
    line
        The elastic line (``LINE_*`` indices).
    vessel_position, vessel_velocity
        The vessel tow point [m, m/s].
    """
    (
        centres_of_gravity,
        weights,
        shoe_points,
        heel_points,
        tow_point,
        _,  # the cylinders' pins: apply_cylinders reads them
        _,
        _,
        _,
    ) = model_arrays
    force = np.zeros((6, 3))
    torque = np.zeros((6, 3))
    elements = np.zeros((4, SHARE_OUTPUTS))
    apply_weights(positions, rotations, centres_of_gravity, weights, force, torque)
    for side in range(2):
        arm, shoe = 2 + side, 4 + side
        out = body_points_contact(
            shoe_points[side],
            positions[shoe],
            rotations[shoe],
            velocities[shoe],
            angular_velocities[shoe],
            terrain,
            _NO_HEIGHTS,
            _NO_NORMALS,
            laws[SHOE_STIFFNESS],
            laws[SHOE_DAMPING],
            laws[SHOE_FRICTION_ALONG],
            laws[SHOE_FRICTION_ACROSS],
        )
        for axis in range(3):
            force[shoe, axis] += out[axis]
            torque[shoe, axis] += out[3 + axis]
        for index in range(ELEMENT_OUTPUTS):
            elements[side, index] = out[index]
        if laws[HAS_STOPS] != 0.0:
            # the pitch from (R_arm^T R_shoe)[0, 2] and [0, 0], as shoe_pitch() takes it
            sine = cosine = 0.0
            for row in range(3):
                sine += rotations[arm, row, 0] * rotations[shoe, row, 2]
                cosine += rotations[arm, row, 0] * rotations[shoe, row, 0]
            pitch = math.atan2(sine, cosine)
            pin_axis = rotations[arm][:, 1]
            rate = 0.0
            for axis in range(3):
                rate += (angular_velocities[shoe, axis] - angular_velocities[arm, axis]) * (
                    pin_axis[axis]
                )
            stop_torque = pitch_stop_law(
                pitch,
                rate,
                laws[STOP_MINIMUM],
                laws[STOP_MAXIMUM],
                laws[STOP_STIFFNESS],
                laws[STOP_DAMPING],
            )[0]
            for axis in range(3):
                torque[shoe, axis] += stop_torque * pin_axis[axis]
                torque[arm, axis] -= stop_torque * pin_axis[axis]

    # heel on the trench floor, share in the soil (the body's reference point is the tip)
    tip, rotation = positions[0], rotations[0]
    heights = np.empty(heel_points.shape[0])
    for index in range(heel_points.shape[0]):
        world = rotate(
            rotation, heel_points[index, 0], heel_points[index, 1], heel_points[index, 2]
        )
        heights[index] = trench_floor_law(
            trench[0],
            trench[1],
            trench[2],
            trench[3],
            trench_count,
            trench_slope,
            tip[0] + world[0],
            tip[1] + world[1],
            True,
        )
    out = body_points_contact(
        heel_points,
        tip,
        rotation,
        velocities[0],
        angular_velocities[0],
        terrain,
        heights,
        _NO_NORMALS,
        laws[HEEL_STIFFNESS],
        laws[HEEL_DAMPING],
        laws[HEEL_FRICTION],
        laws[HEEL_FRICTION],
    )
    for axis in range(3):
        force[0, axis] += out[axis]
        torque[0, axis] += out[3 + axis]
    for index in range(ELEMENT_OUTPUTS):
        elements[2, index] = out[index]
    depth = terrain_point(terrain, tip[0], tip[1])[0] - tip[2]
    heading_x, heading_y = rotation[0, 0], rotation[1, 0]
    heading = math.sqrt(heading_x * heading_x + heading_y * heading_y)
    forward_speed = (velocities[0, 0] * heading_x + velocities[0, 1] * heading_y) / heading
    p = laws[SOIL_PARAMETERS : SOIL_PARAMETERS + 8]
    if laws[SOIL_KIND] == SAND:
        static, rate_term, vertical, lateral = sand_share_law(
            depth, forward_speed, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
        )
    else:
        static, rate_term, vertical, lateral = clay_share_law(
            depth, forward_speed, p[0], p[1], p[2], p[3], p[4], p[5]
        )
    share = share_force_law(
        rotation,
        velocities[0],
        angular_velocities[0],
        depth,
        static + rate_term,
        lateral,
        vertical,
        False,
        0.0,
        0.0,
        laws[PENETRATION_ANGLE],
    )
    for axis in range(3):
        force[0, axis] += share[axis]
        torque[0, axis] += share[3 + axis]
    elements[SHARE_ROW, 0] = depth
    elements[SHARE_ROW, 1] = static
    elements[SHARE_ROW, 2] = rate_term
    elements[SHARE_ROW, 3] = vertical
    for index in range(10):
        elements[SHARE_ROW, 4 + index] = share[index]

    apply_cylinders(
        positions,
        rotations,
        velocities,
        angular_velocities,
        model_arrays,
        laws,
        commands,
        force,
        torque,
    )

    bridle, chord, tension, distance, _ = towline_at_bridle(
        tip, rotation, velocities[0], angular_velocities[0], tow_point,
        vessel_position, vessel_velocity, line,
    )  # fmt: skip
    if tension > 0.0:
        apply_point_force(
            force,
            torque,
            positions,
            0,
            bridle[0],
            bridle[1],
            bridle[2],
            tension * chord[0] / distance,
            tension * chord[1] / distance,
            tension * chord[2] / distance,
        )
    return force, torque, elements
