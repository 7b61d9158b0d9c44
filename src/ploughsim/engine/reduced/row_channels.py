"""One recorded row of outputs in compiled code, for the fast path's recorded instants.

:func:`row_channels` writes the channels of the output table
(:mod:`ploughsim.recording.variables`) at one state into a flat vector, in the order and
widths of :data:`ROW_LAYOUT`, from what the compiled step already has: the tree
kinematics, the load kernel's element outputs
(:func:`ploughsim.engine.reduced.plough_loads.plough_loads`), the joint reactions of the
accepted step, the vessel tow point and the energy audit's works. The formulas are those
of the Python path, with the compiled laws it calls:

- attitude :math:`(\\phi, \\theta, \\psi)` from the body rotation as
  :func:`ploughsim.model.rotations.attitude_from_rotation`; the steering angle
  :math:`\\psi_{frame} - \\psi`; the shoe pitch :math:`\\operatorname{atan2}((R_a^T R_s)_{02},
  (R_a^T R_s)_{00})` (:func:`ploughsim.model.geometry.shoe_pitch`);
- the cylinders' thrust and length (:func:`ploughsim.laws.mechanism.two_pin_cylinder`) and
  the towline's tension (:func:`~ploughsim.engine.reduced.plough_loads.towline_at_bridle`),
  the joint forces in the body frame :math:`R_0^T \\mathbf F`;
- the stored elastic energy summed in the order of
  :func:`ploughsim.model.loads.evaluate_loads` (shoe and its stop per side, heel, depth and
  steering cylinders :math:`\\tfrac12 k (L - L_c)^2`, line
  :math:`\\tfrac12 (EA/L_0)\\max(0,\\delta)^2`), potential and kinetic energy
  (:func:`ploughsim.laws.mechanism.mechanical_energy_law`);
- the route errors of the share tip against the polyline route
  (:meth:`ploughsim.control.route.Route.station_and_offset`, :func:`route_offset`);
- the towline outputs of a straight line (:func:`ploughsim.model.towline_outputs.towline_outputs`):
  elevation toward the vessel :math:`\\operatorname{atan2}(-F_z, |F_h|)`, layback, no
  touchdown.

Values the fast path holds fixed between its Python instants (the controllers' signals,
actuator work, towline length, winch rate, set speed, the track heading and the start of
the distance) come in ``held`` (``HELD_*`` indices). Angles are written in degrees, as the
table stores them.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.plough_loads import (
    DEPTH_DAMPING,
    DEPTH_STIFFNESS,
    HAS_STOPS,
    LINE_LENGTH,
    LINE_STIFFNESS,
    SHARE_ROW,
    STEERING_DAMPING,
    STEERING_STIFFNESS,
    shoe_stop,
    towline_at_bridle,
)
from ploughsim.laws.mechanism import mechanical_energy_law, two_pin_cylinder

#: The row's channels: (output-table name, number of values), in the vector's order.
ROW_LAYOUT: tuple[tuple[str, int], ...] = (
    ("time", 1),
    ("distance", 1),
    ("position", 3),
    ("speed", 1),
    ("pitch", 1),
    ("roll", 1),
    ("yaw", 1),
    ("share_depth", 1),
    ("tow_force", 1),
    ("tow_force_vessel", 1),
    ("tow_angle", 1),
    ("skid_normal_force", 2),
    ("skid_friction_force", 2),
    ("skid_arm_joint_force", 6),
    ("shoe_pin_force", 6),
    ("shoe_pitch", 2),
    ("skid_sinkage", 2),
    ("heel_sinkage", 1),
    ("depth_cylinder_force", 2),
    ("depth_cylinder_length", 2),
    ("steering_cylinder_force", 2),
    ("steering_angle", 1),
    ("soil_force_friction", 1),
    ("soil_force_static", 1),
    ("soil_force_rate", 1),
    ("soil_force_total", 1),
    ("heel_normal_force", 1),
    ("share_vertical_force", 1),
    ("skid_lateral_force", 2),
    ("cross_track_error", 1),
    ("heading_error", 1),
    ("steering_angle_command", 1),
    ("depth_cylinder_command", 1),
    ("estimated_share_depth", 1),
    ("energy_actuator_work", 1),
    ("share_centre_of_pressure", 3),
    ("energy_towline_work", 1),
    ("vessel_position", 3),
    ("vessel_speed", 1),
    ("vessel_pull", 1),
    ("tow_angle_vessel", 1),
    ("towline_layback", 1),
    ("towline_touchdown_distance", 1),
    ("towline_length", 1),
    ("winch_payout_rate", 1),
    ("energy_soil_dissipation", 1),
    ("energy_friction_dissipation", 1),
    ("energy_damping_dissipation", 1),
    ("energy_potential", 1),
    ("energy_kinetic", 1),
    ("energy_elastic", 1),
    ("heel_friction_force", 1),
    ("target_depth", 1),
    ("vessel_set_speed", 1),
)
#: Values in a row vector.
ROW_WIDTH = sum(width for _, width in ROW_LAYOUT)
#: Indices of the ``held`` vector: steering angle command [rad], depth-cylinder command,
#: estimated share depth, target depth [m], actuator work [J], touchdown distance, towline
#: length [m], winch payout rate, vessel set speed [m/s], x where the distance starts [m],
#: cosine and sine of the vessel track's heading.
(
    HELD_STEERING_COMMAND,
    HELD_DEPTH_COMMAND,
    HELD_ESTIMATED_DEPTH,
    HELD_TARGET_DEPTH,
    HELD_ACTUATOR_WORK,
    HELD_TOUCHDOWN,
    HELD_TOWLINE_LENGTH,
    HELD_PAYOUT_RATE,
    HELD_SET_SPEED,
    HELD_START_X,
    HELD_TRACK_COS,
    HELD_TRACK_SIN,
) = range(12)
HELD_COUNT = 12


def _offsets() -> dict[str, int]:
    offsets, at = {}, 0
    for name, width in ROW_LAYOUT:
        offsets[name] = at
        at += width
    return offsets


#: First index of each channel in the row vector.
ROW_OFFSETS: dict[str, int] = _offsets()
_O = ROW_OFFSETS  # short, for the constants below (numba freezes them at compile time)
_TIME, _DISTANCE, _POSITION, _SPEED = _O["time"], _O["distance"], _O["position"], _O["speed"]
_PITCH, _ROLL, _YAW, _SHARE_DEPTH = _O["pitch"], _O["roll"], _O["yaw"], _O["share_depth"]
_TOW, _TOW_VESSEL, _TOW_ANGLE = _O["tow_force"], _O["tow_force_vessel"], _O["tow_angle"]
_NORMAL, _FRICTION = _O["skid_normal_force"], _O["skid_friction_force"]
_HINGE, _PIN = _O["skid_arm_joint_force"], _O["shoe_pin_force"]
_SHOE_PITCH, _SINKAGE, _HEEL_SINKAGE = _O["shoe_pitch"], _O["skid_sinkage"], _O["heel_sinkage"]
_DEPTH_FORCE, _DEPTH_LENGTH = _O["depth_cylinder_force"], _O["depth_cylinder_length"]
_STEERING_FORCE, _STEERING_ANGLE = _O["steering_cylinder_force"], _O["steering_angle"]
_SOIL_FRICTION, _SOIL_STATIC = _O["soil_force_friction"], _O["soil_force_static"]
_SOIL_RATE, _SOIL_TOTAL = _O["soil_force_rate"], _O["soil_force_total"]
_HEEL_NORMAL, _SHARE_VERTICAL = _O["heel_normal_force"], _O["share_vertical_force"]
_LATERAL, _CROSS_TRACK = _O["skid_lateral_force"], _O["cross_track_error"]
_HEADING_ERROR, _STEERING_COMMAND = _O["heading_error"], _O["steering_angle_command"]
_DEPTH_COMMAND, _ESTIMATED = _O["depth_cylinder_command"], _O["estimated_share_depth"]
_ACTUATOR, _CENTRE = _O["energy_actuator_work"], _O["share_centre_of_pressure"]
_TOWLINE_WORK, _VESSEL_POSITION = _O["energy_towline_work"], _O["vessel_position"]
_VESSEL_SPEED, _VESSEL_PULL = _O["vessel_speed"], _O["vessel_pull"]
_ANGLE_VESSEL, _LAYBACK = _O["tow_angle_vessel"], _O["towline_layback"]
_TOUCHDOWN, _LENGTH = _O["towline_touchdown_distance"], _O["towline_length"]
_PAYOUT, _SOIL_WORK = _O["winch_payout_rate"], _O["energy_soil_dissipation"]
_POTENTIAL, _KINETIC, _ELASTIC = _O["energy_potential"], _O["energy_kinetic"], _O["energy_elastic"]
_HEEL_FRICTION, _TARGET = _O["heel_friction_force"], _O["target_depth"]
_SET_SPEED = _O["vessel_set_speed"]
# the contact law's outputs (CONTACT_PARTS order after force and torque)
_C_NORMAL, _C_SINKAGE, _C_FRICTION, _C_LATERAL, _C_STORED = 6, 7, 8, 9, 12


@compiled
def wrapped_angle(angle):
    """``angle`` in :math:`(-\\pi, \\pi]` [rad] (:func:`ploughsim.control.route.wrap_angle`,
    which uses IEEE remainder: the same value inside the interval, to round-off outside)."""
    if -math.pi < angle <= math.pi:
        return angle
    turns = 2.0 * math.pi
    wrapped = angle - turns * round(angle / turns)
    if wrapped <= -math.pi:
        wrapped += turns
    elif wrapped > math.pi:
        wrapped -= turns
    return wrapped


@compiled
def route_offset(starts, tangents, lengths, x, y):
    """Signed cross-track offset (port +) [m] and heading [rad] of the closest route
    segment to (x, y), as :meth:`ploughsim.control.route.Route.station_and_offset`
    (end segments extended, the earlier segment on a tie)."""
    best_distance, best_signed, best_index = math.inf, 0.0, 0
    last = starts.shape[0] - 1
    for index in range(starts.shape[0]):
        relative_x, relative_y = x - starts[index, 0], y - starts[index, 1]
        tangent_x, tangent_y = tangents[index, 0], tangents[index, 1]
        along = relative_x * tangent_x + relative_y * tangent_y
        if index > 0:
            along = max(along, 0.0)
        if index < last:
            along = min(along, lengths[index])
        distance = math.hypot(relative_x - along * tangent_x, relative_y - along * tangent_y)
        if distance < best_distance - 1e-12:
            side = tangent_x * relative_y - tangent_y * relative_x
            best_distance, best_index = distance, index
            best_signed = math.copysign(distance, side) if distance > 0 else 0.0
    heading = math.atan2(tangents[best_index, 1], tangents[best_index, 0])
    return best_signed, heading


@compiled
def cylinder_outputs(positions, rotations, velocities, angular_velocities, arrays, laws, commands):
    """Thrust [N], length [m] and rate [m/s] of the depth cylinders (rows 0, 1) and the
    steering cylinders (rows 2, 3), (4, 3); their forces go to scratch arrays."""
    force, torque = np.zeros((6, 3)), np.zeros((6, 3))
    outputs = np.empty((4, 3))
    for side in range(2):
        thrust, length, rate = two_pin_cylinder(
            positions, rotations, velocities, angular_velocities, 1, arrays[5][side],
            2 + side, arrays[6][side], laws[DEPTH_STIFFNESS], laws[DEPTH_DAMPING],
            commands[side], force, torque,
        )  # fmt: skip
        outputs[side, 0], outputs[side, 1], outputs[side, 2] = thrust, length, rate
    for side in range(2):
        thrust, length, rate = two_pin_cylinder(
            positions, rotations, velocities, angular_velocities, 0, arrays[7][side],
            1, arrays[8][side], laws[STEERING_STIFFNESS], laws[STEERING_DAMPING],
            commands[2 + side], force, torque,
        )  # fmt: skip
        outputs[2 + side, 0], outputs[2 + side, 1], outputs[2 + side, 2] = thrust, length, rate
    return outputs


@compiled
def row_channels(
    system,
    commands,
    line,
    kinematics,
    elements,
    hinges,
    pins,
    vessel_position,
    vessel_velocity,
    time,
    works,
    held,
    route,
    row,
):
    """Write the recorded channels at one state into ``row`` (:data:`ROW_WIDTH`,).

    Parameters
    ----------
    system
        The engine's constant tuple (:mod:`ploughsim.engine.reduced.compiled_step`).
    commands, line
        Depth and steering cylinder commands [m]; the elastic line (``LINE_*``).
    kinematics
        :func:`ploughsim.engine.reduced.equations.tree_kinematics` at the state.
    elements
        The load kernel's element outputs at the state (4, 14).
    hinges, pins
        Arm hinge and shoe pin forces of the accepted step (2, 3), world axes [N].
    vessel_position, vessel_velocity
        The tow point [m, m/s].
    time
        The state's time [s].
    works
        The energy audit's works up to ``time`` [J].
    held
        The values held fixed (``HELD_*`` indices).
    route
        The route's segment starts (n, 2), unit tangents (n, 2) and lengths (n,) [m].
    row
        Output vector, written in :data:`ROW_LAYOUT` order.
    """
    arrays, laws = system[8], system[9]
    positions, rotations, _, velocities, angular_velocities, _ = kinematics
    body = rotations[0]
    tip = positions[0]
    row[_TIME] = time
    row[_DISTANCE] = tip[0] - held[HELD_START_X]
    for axis in range(3):
        row[_POSITION + axis] = tip[axis]
    row[_SPEED] = math.hypot(velocities[0, 0], velocities[0, 1])
    yaw = math.atan2(body[1, 0], body[0, 0])
    row[_PITCH] = math.degrees(math.asin(max(-1.0, min(1.0, body[2, 0]))))
    row[_ROLL] = math.degrees(math.atan2(body[2, 1], body[2, 2]))
    row[_YAW] = math.degrees(yaw)
    frame = rotations[1]
    row[_STEERING_ANGLE] = math.degrees(math.atan2(frame[1, 0], frame[0, 0]) - yaw)

    share = elements[SHARE_ROW]
    row[_SHARE_DEPTH] = share[0]
    row[_SOIL_STATIC], row[_SOIL_RATE], row[_SHARE_VERTICAL] = share[1], share[2], share[3]
    row[_CENTRE], row[_CENTRE + 1], row[_CENTRE + 2] = share[10], 0.0, share[11]
    heel = elements[2]
    row[_HEEL_NORMAL], row[_HEEL_SINKAGE] = heel[_C_NORMAL], heel[_C_SINKAGE]
    row[_HEEL_FRICTION] = heel[_C_FRICTION]

    # shoes and stops, and the stored energy in evaluate_loads' order
    elastic = 0.0
    friction = 0.0
    for side in range(2):
        shoe = elements[side]
        row[_NORMAL + side], row[_FRICTION + side] = shoe[_C_NORMAL], shoe[_C_FRICTION]
        row[_LATERAL + side], row[_SINKAGE + side] = shoe[_C_LATERAL], shoe[_C_SINKAGE]
        friction += shoe[_C_FRICTION]
        elastic += shoe[_C_STORED]
        pitch, _, stored, _ = shoe_stop(rotations, angular_velocities, side, laws)
        row[_SHOE_PITCH + side] = math.degrees(pitch)
        if laws[HAS_STOPS] != 0.0:
            elastic += stored
    friction += heel[_C_FRICTION]
    row[_SOIL_FRICTION] = friction
    row[_SOIL_TOTAL] = friction + (share[1] + share[2])
    elastic += heel[_C_STORED]

    cylinders = cylinder_outputs(
        positions, rotations, velocities, angular_velocities, arrays, laws, commands
    )
    for side in range(2):
        row[_DEPTH_FORCE + side] = cylinders[side, 0]
        row[_DEPTH_LENGTH + side] = cylinders[side, 1]
        row[_STEERING_FORCE + side] = cylinders[2 + side, 0]
    for index in range(4):
        stiffness = laws[DEPTH_STIFFNESS] if index < 2 else laws[STEERING_STIFFNESS]
        elastic += 0.5 * stiffness * (cylinders[index, 1] - commands[index]) ** 2

    bridle, chord, tension, distance, _ = towline_at_bridle(
        tip, body, velocities[0], angular_velocities[0], arrays[4],
        vessel_position, vessel_velocity, line,
    )  # fmt: skip
    tow = np.zeros(3)
    if tension > 0.0:
        for axis in range(3):
            tow[axis] = tension * chord[axis] / distance
    stretch = distance - line[LINE_LENGTH]
    elastic += 0.5 * line[LINE_STIFFNESS] * max(0.0, stretch) ** 2
    row[_ELASTIC] = elastic
    row[_TOW] = math.sqrt(tow[0] * tow[0] + tow[1] * tow[1] + tow[2] * tow[2])
    row[_TOW_VESSEL] = row[_TOW]
    row[_TOW_ANGLE] = math.degrees(math.atan2(tow[2], math.hypot(tow[0], tow[1])))
    # the line's force on the vessel is -tow: atan2(-(-tow_z), |tow_h|), 0 for a slack line
    row[_ANGLE_VESSEL] = row[_TOW_ANGLE] if tension > 0.0 else 0.0
    row[_LAYBACK] = math.hypot(vessel_position[0] - bridle[0], vessel_position[1] - bridle[1])
    row[_VESSEL_PULL] = max(0.0, -(-tow[0] * held[HELD_TRACK_COS] + -tow[1] * held[HELD_TRACK_SIN]))
    for axis in range(3):
        row[_VESSEL_POSITION + axis] = vessel_position[axis]
    row[_VESSEL_SPEED] = math.hypot(vessel_velocity[0], vessel_velocity[1])

    # joint forces in the body frame, R^T F
    for side in range(2):
        for axis in range(3):
            hinge = pin = 0.0
            for k in range(3):
                hinge += body[k, axis] * hinges[side, k]
                pin += body[k, axis] * pins[side, k]
            row[_HINGE + 3 * side + axis] = hinge
            row[_PIN + 3 * side + axis] = pin

    starts, tangents, lengths = route
    offset, heading = route_offset(starts, tangents, lengths, tip[0], tip[1])
    row[_CROSS_TRACK] = offset
    row[_HEADING_ERROR] = math.degrees(wrapped_angle(yaw - heading))

    row[_STEERING_COMMAND] = math.degrees(held[HELD_STEERING_COMMAND])
    row[_DEPTH_COMMAND] = held[HELD_DEPTH_COMMAND]
    row[_ESTIMATED] = held[HELD_ESTIMATED_DEPTH]
    row[_TARGET] = held[HELD_TARGET_DEPTH]
    row[_ACTUATOR] = held[HELD_ACTUATOR_WORK]
    row[_TOUCHDOWN] = held[HELD_TOUCHDOWN]
    row[_LENGTH] = held[HELD_TOWLINE_LENGTH]
    row[_PAYOUT] = held[HELD_PAYOUT_RATE]
    row[_SET_SPEED] = held[HELD_SET_SPEED]

    row[_TOWLINE_WORK] = works[0]
    for index in range(3):
        row[_SOIL_WORK + index] = works[1 + index]
    potential, kinetic = mechanical_energy_law(
        positions, rotations, velocities, angular_velocities,
        system[4], arrays[1], system[5], system[6],
    )  # fmt: skip
    row[_POTENTIAL], row[_KINETIC] = potential, kinetic
