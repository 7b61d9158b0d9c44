"""All loads on the six bodies in one compiled call, from the compiled laws of ploughsim.laws.

The same laws, in the same order, as :func:`ploughsim.model.loads.evaluate_loads` (which
the recorder and the steady solver use), for the cases every law has a compiled form:
a seabed with a compiled terrain table, a sand or clay share law and a straight elastic
towline, or a dynamic (MoorDyn) line, whose force the engine holds over each step
(:func:`compiled_case` says whether a model is one; other models run the engine with
:func:`~ploughsim.model.loads.evaluate_loads` as their load function). Loads are
forces at each body's reference point and torques about it, world axes [N, N m].

``laws`` packs the models' parameters as plain floats, in the order of the ``LAW_*``
indices below (:func:`law_parameters` builds it).
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.engine.reduced.compiled import compiled, compiled_inline
from ploughsim.engine.reduced.equations import rotate
from ploughsim.laws.contact import stacked_points_contact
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
# a dynamic line (LINE_HELD = 1): the world force on the plough held over the step, from
# LINE_FORCE on (3 values), and the force at the step's start state, from LINE_START_FORCE
# on (3 values; the energy audit's power at that state); an elastic line has zeros there
LINE_HELD, LINE_FORCE, LINE_START_FORCE = 4, 5, 8
LINE_COUNT = 11


@compiled
def held_line(line) -> bool:
    """Whether ``line`` is a dynamic line's held force (``LINE_HELD`` set); an elastic
    line's vector may stop at ``LINE_PAYOUT``."""
    return line.shape[0] > LINE_HELD and line[LINE_HELD] != 0.0


# the ``elements`` output of plough_loads: each shoe's and the heel's contact outputs
# (ploughsim.laws.contact.body_points_contact's 13 values), then the share's
ELEMENT_OUTPUTS = 13
SHARE_ROW = 3  # share depth, static, rate, vertical, then share_force_law's 10 values
SHARE_OUTPUTS = 14
_NO_HEIGHTS = np.zeros(0)
_NO_NORMALS = np.zeros((0, 3))


def compiled_case(model) -> bool:
    """Whether every law of ``model`` has a compiled form the engine can call per step."""
    from ploughsim.engine.coupled_towline import CoupledDynamicTowline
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
        and type(model.towline) in (ElasticTowline, CoupledDynamicTowline)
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
    rates = np.empty(4)
    rates[0], rates[1], rates[2], rates[3] = _apply_cylinders(
        positions, rotations, velocities, angular_velocities, model_arrays, laws, commands,
        force, torque,
    )  # fmt: skip
    return rates


@compiled_inline
def _apply_cylinders(
    positions, rotations, velocities, angular_velocities, model_arrays, laws, commands, force,
    torque,
):  # fmt: skip
    # apply_cylinders with the rates as a tuple; the four calls written out, so no more
    # arrays cross a call than the law needs (each costs two atomic reference counts)
    depth_frame_pins, depth_arm_pins = model_arrays[5], model_arrays[6]
    steering_body_pins, steering_frame_pins = model_arrays[7], model_arrays[8]
    p, r, v, w = positions, rotations, velocities, angular_velocities
    depth_stiffness, depth_damping = laws[DEPTH_STIFFNESS], laws[DEPTH_DAMPING]
    steering_stiffness, steering_damping = laws[STEERING_STIFFNESS], laws[STEERING_DAMPING]
    return (
        two_pin_cylinder(
            p, r, v, w, 1, depth_frame_pins[0], 2, depth_arm_pins[0], depth_stiffness,
            depth_damping, commands[0], force, torque,
        )[2],
        two_pin_cylinder(
            p, r, v, w, 1, depth_frame_pins[1], 3, depth_arm_pins[1], depth_stiffness,
            depth_damping, commands[1], force, torque,
        )[2],
        two_pin_cylinder(
            p, r, v, w, 0, steering_body_pins[0], 1, steering_frame_pins[0], steering_stiffness,
            steering_damping, commands[2], force, torque,
        )[2],
        two_pin_cylinder(
            p, r, v, w, 0, steering_body_pins[1], 1, steering_frame_pins[1], steering_stiffness,
            steering_damping, commands[3], force, torque,
        )[2],
    )  # fmt: skip


@compiled
def bridle_motion(tip, rotation, velocity, angular_velocity, tow_point):
    """World position and velocity (3,) of the bridle, the body's ``tow_point`` [m, m/s]:
    :math:`\\mathbf p = \\mathbf p_0 + R\\,\\mathbf r`,
    :math:`\\mathbf v = \\mathbf v_0 + \\boldsymbol\\omega \\times R\\,\\mathbf r`."""
    px, py, pz, vx, vy, vz = _bridle_motion(tip, rotation, velocity, angular_velocity, tow_point)
    bridle = np.empty(3)
    bridle_velocity = np.empty(3)
    bridle[0], bridle[1], bridle[2] = px, py, pz
    bridle_velocity[0], bridle_velocity[1], bridle_velocity[2] = vx, vy, vz
    return bridle, bridle_velocity


@compiled_inline
def _bridle_motion(tip, rotation, velocity, angular_velocity, tow_point):
    # bridle_motion as six floats: no arrays allocated in the load kernel
    arm = rotate(rotation, tow_point[0], tow_point[1], tow_point[2])
    omega = angular_velocity
    return (
        tip[0] + arm[0],
        tip[1] + arm[1],
        tip[2] + arm[2],
        velocity[0] + omega[1] * arm[2] - omega[2] * arm[1],
        velocity[1] + omega[2] * arm[0] - omega[0] * arm[2],
        velocity[2] + omega[0] * arm[1] - omega[1] * arm[0],
    )


@compiled
def towline_at_bridle(
    tip, rotation, velocity, angular_velocity, tow_point, vessel_position, vessel_velocity, line
):
    """The elastic towline between the bridle and the vessel: bridle position (3,) [m],
    chord to the vessel (3,) [m], tension [N], chord length [m] and stretch rate [m/s]
    (:func:`ploughsim.laws.towline.elastic_tension_law`); ``line`` holds stiffness,
    unstretched length, damping and payout rate at ``LINE_*``. One function for the
    loads and the energy audit, so both see the same tension."""
    bridle_tuple, chord_tuple, tension, distance, stretch_rate = _towline(
        tip, rotation, velocity, angular_velocity, tow_point, vessel_position, vessel_velocity, line
    )
    bridle = np.empty(3)
    chord = np.empty(3)
    for axis in range(3):
        bridle[axis] = bridle_tuple[axis]
        chord[axis] = chord_tuple[axis]
    return bridle, chord, tension, distance, stretch_rate


@compiled_inline
def _towline(
    tip, rotation, velocity, angular_velocity, tow_point, vessel_position, vessel_velocity, line
):
    # towline_at_bridle with the bridle and chord as tuples (no allocation)
    px, py, pz, vx, vy, vz = _bridle_motion(tip, rotation, velocity, angular_velocity, tow_point)
    chord = (vessel_position[0] - px, vessel_position[1] - py, vessel_position[2] - pz)
    tension, distance, stretch_rate = elastic_tension_law(
        chord[0],
        chord[1],
        chord[2],
        vessel_velocity[0] - vx,
        vessel_velocity[1] - vy,
        vessel_velocity[2] - vz,
        line[LINE_STIFFNESS],
        line[LINE_LENGTH],
        line[LINE_DAMPING],
        line[LINE_PAYOUT],
    )
    return (px, py, pz), chord, tension, distance, stretch_rate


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
        The elastic line, or a dynamic line's held force (``LINE_*`` indices).
    vessel_position, vessel_velocity
        The vessel tow point [m, m/s].
    """
    force = np.empty((6, 3))
    torque = np.empty((6, 3))
    elements = np.empty((4, SHARE_OUTPUTS))
    heights = np.empty(model_arrays[3].shape[0])
    plough_loads_into(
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
        force,
        torque,
        elements,
        heights,
    )
    return force, torque, elements


@compiled_inline
def shoe_stop(rotations, angular_velocities, side, laws):
    """A shoe's pitch on its pin [rad] and its stops' (torque, stored energy, damping power)
    (the load kernel, the rows and the energy audit call this one function)."""
    arm, shoe = 2 + side, 4 + side
    # the pitch from (R_arm^T R_shoe)[0, 2] and [0, 0], as shoe_pitch() takes it
    sine = cosine = 0.0
    for row in range(3):
        sine += rotations[arm, row, 0] * rotations[shoe, row, 2]
        cosine += rotations[arm, row, 0] * rotations[shoe, row, 0]
    pitch = math.atan2(sine, cosine)
    if laws[HAS_STOPS] == 0.0:
        return pitch, 0.0, 0.0, 0.0
    rate = 0.0
    for axis in range(3):
        rate += (angular_velocities[shoe, axis] - angular_velocities[arm, axis]) * (
            rotations[arm, axis, 1]
        )
    torque, stored, damping = pitch_stop_law(
        pitch,
        rate,
        laws[STOP_MINIMUM],
        laws[STOP_MAXIMUM],
        laws[STOP_STIFFNESS],
        laws[STOP_DAMPING],
    )
    return pitch, torque, stored, damping


@compiled_inline
def plough_loads_into(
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
    force,
    torque,
    elements,
    heights,
):
    """:func:`plough_loads` written into ``force``, ``torque`` (6, 3) and ``elements``
    (4, 14), with ``heights`` (heel points,) as scratch: nothing allocated."""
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
    force[:] = 0.0
    torque[:] = 0.0
    elements[:] = 0.0
    apply_weights(positions, rotations, centres_of_gravity, weights, force, torque)
    for side in range(2):
        arm, shoe = 2 + side, 4 + side
        out = stacked_points_contact(
            shoe_points[side],
            positions,
            rotations,
            velocities,
            angular_velocities,
            shoe,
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
            stop_torque = shoe_stop(rotations, angular_velocities, side, laws)[1]
            for axis in range(3):
                torque[shoe, axis] += stop_torque * rotations[arm, axis, 1]
                torque[arm, axis] -= stop_torque * rotations[arm, axis, 1]

    # heel on the trench floor, share in the soil (the body's reference point is the tip)
    # the body's rows as views once here (each view costs two atomic reference counts)
    tip, rotation = positions[0], rotations[0]
    velocity, angular_velocity = velocities[0], angular_velocities[0]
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
    out = stacked_points_contact(
        heel_points,
        positions,
        rotations,
        velocities,
        angular_velocities,
        0,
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
    p = SOIL_PARAMETERS
    if laws[SOIL_KIND] == SAND:
        static, rate_term, vertical, lateral = sand_share_law(
            depth, forward_speed, laws[p], laws[p + 1], laws[p + 2], laws[p + 3],
            laws[p + 4], laws[p + 5], laws[p + 6], laws[p + 7],
        )  # fmt: skip
    else:
        static, rate_term, vertical, lateral = clay_share_law(
            depth, forward_speed, laws[p], laws[p + 1], laws[p + 2], laws[p + 3],
            laws[p + 4], laws[p + 5],
        )  # fmt: skip
    share = share_force_law(
        rotation,
        velocity,
        angular_velocity,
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

    _apply_cylinders(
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

    if held_line(line):  # the dynamic line's force of the last exchange, held
        px, py, pz, _, _, _ = _bridle_motion(tip, rotation, velocity, angular_velocity, tow_point)
        apply_point_force(
            force, torque, positions, 0, px, py, pz,
            line[LINE_FORCE], line[LINE_FORCE + 1], line[LINE_FORCE + 2],
        )  # fmt: skip
        return
    bridle, chord, tension, distance, _ = _towline(
        tip, rotation, velocity, angular_velocity, tow_point,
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
