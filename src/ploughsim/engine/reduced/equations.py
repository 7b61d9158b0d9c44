r"""Equations of motion of the plough's fixed tree in its eleven joint coordinates (compiled).

The tree and its coordinates are those of :mod:`ploughsim.model.geometry`:

    q = [x, y, z, roll, pitch, yaw, steering, arm_port, arm_starboard,
         shoe_pitch_port, shoe_pitch_starboard]

Bodies (in order: body, frame, arm port, arm starboard, shoe port, shoe starboard) hang
on the coordinates as

    body   R_0 = R_z(yaw) R_y(-pitch) R_x(roll),   p_0 = (x, y, z)
    frame  R_1 = R_0 R_z(q_6),                     p_1 = p_0 + R_0 pivot
    arm s  R_a = R_1 R_y(q_{7+s}),                 p_a = p_1 + R_1 hinge_s
    shoe s R_s = R_a R_y(q_{9+s}),                 p_s = p_a + R_a pin_s

Kinematics (derived, not recursive; Featherstone 2008, sec. 2.10 and 4.1): every
rotational coordinate k turns its descendants about a world axis :math:`a_k` through a
point :math:`o_k`, so the geometric Jacobian of a point :math:`p` of a descendant body
has the column :math:`a_k \times (p - o_k)` (linear) and :math:`a_k` (angular); a
translational coordinate has the column :math:`e_k` and no angular part. The velocity
product ("bias") accelerations with :math:`\ddot q = 0` follow by differentiating the
columns in time, with :math:`\dot a_k = \omega_{c,k} \times a_k` for the angular velocity
:math:`\omega_{c,k}` of the frame that carries axis k:

.. math::

    \dot J \dot q = \sum_k \dot q_k\,\big[\dot a_k \times (p - o_k)
                    + a_k \times (\dot p - \dot o_k)\big], \qquad
    \dot\omega_{bias} = \sum_k \dot q_k\,\dot a_k .

Mass matrix and velocity-product forces (Lagrange's equations written as Kane's:
projection of Newton-Euler on the Jacobians)

.. math::

    M = \sum_b m_b J_{c,b}^T J_{c,b} + J_{\omega,b}^T I_b J_{\omega,b}, \qquad
    c = \sum_b m_b J_{c,b}^T a_{c,b}^{bias}
        + J_{\omega,b}^T (I_b \dot\omega_b^{bias} + \omega_b \times I_b \omega_b),

with :math:`J_{c,b}` the Jacobian of the CG, :math:`I_b = R_b I_b^{local} R_b^T` the
world inertia about the CG, and the generalised forces of the loads (force :math:`F_b` at
the reference point, torque :math:`T_b` about it, world axes)
:math:`Q = \sum_b J_{p,b}^T F_b + J_{\omega,b}^T T_b`. The motion is
:math:`M\ddot q + c = Q`.

All functions take and return plain arrays and are compiled once (numba, cached on disk
by :mod:`ploughsim.engine.reduced.compiled`, no fastmath: bitwise repeatable runs).
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.engine.reduced.compiled import compiled

#: Coordinate count and body count of the tree.
COORDINATES = 11
BODIES = 6
#: ANCESTORS[b, k]: whether coordinate k moves body b.
ANCESTORS = np.zeros((BODIES, COORDINATES), dtype=np.bool_)
ANCESTORS[:, :7] = True
ANCESTORS[0, 6] = False
ANCESTORS[2, 7] = ANCESTORS[4, 7] = ANCESTORS[4, 9] = True
ANCESTORS[3, 8] = ANCESTORS[5, 8] = ANCESTORS[5, 10] = True


@compiled
def _rotation_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    rotation = np.zeros((3, 3))
    rotation[0, 0] = c
    rotation[0, 2] = s
    rotation[1, 1] = 1.0
    rotation[2, 0] = -s
    rotation[2, 2] = c
    return rotation


@compiled
def _rotation_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    rotation = np.zeros((3, 3))
    rotation[0, 0] = c
    rotation[0, 1] = -s
    rotation[1, 0] = s
    rotation[1, 1] = c
    rotation[2, 2] = 1.0
    return rotation


@compiled
def _rotation_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    rotation = np.zeros((3, 3))
    rotation[0, 0] = 1.0
    rotation[1, 1] = c
    rotation[1, 2] = -s
    rotation[2, 1] = s
    rotation[2, 2] = c
    return rotation


@compiled
def _cross(a, b):
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@compiled
def tree_kinematics(q, rates, ancestors, pivot, hinges, pins):
    """Poses, Jacobians, velocities and bias accelerations of the six reference points.

    Parameters
    ----------
    q, rates : ndarray (11,)
        Generalised coordinates and their rates [m, rad; m/s, rad/s].
    ancestors : ndarray (6, 11) of bool
        :data:`ANCESTORS`.
    pivot : ndarray (3,)
        Steering pivot, body local [m].
    hinges, pins : ndarray (2, 3)
        Arm hinges (frame local) and shoe pins (arm local) [m].

    Returns
    -------
    positions (6, 3), rotations (6, 3, 3), jacobians (6, 6, 11) (rows: linear velocity
    of the reference point, then angular velocity), velocities (6, 3), angular
    velocities (6, 3), bias (6, 6) (linear then angular acceleration at zero
    :math:`\\ddot q`) [m, -, -, m/s, rad/s, m/s2 and rad/s2].
    """
    positions = np.zeros((6, 3))
    rotations = np.zeros((6, 3, 3))
    yaw_rotation = _rotation_z(q[5])
    rotations[0] = yaw_rotation @ _rotation_y(-q[4]) @ _rotation_x(q[3])
    positions[0] = q[:3]
    rotations[1] = rotations[0] @ _rotation_z(q[6])
    positions[1] = positions[0] + rotations[0] @ pivot
    for side in range(2):
        arm, shoe = 2 + side, 4 + side
        rotations[arm] = rotations[1] @ _rotation_y(q[7 + side])
        positions[arm] = positions[1] + rotations[1] @ hinges[side]
        rotations[shoe] = rotations[arm] @ _rotation_y(q[9 + side])
        positions[shoe] = positions[arm] + rotations[arm] @ pins[side]

    # axis a_k, origin body (whose reference point is o_k) and carrier angular velocity
    axes = np.zeros((11, 3))
    origin_body = np.zeros(11, dtype=np.int64)
    axes[3] = rotations[0][:, 0]
    axes[4, 0] = -yaw_rotation[0, 1]
    axes[4, 1] = -yaw_rotation[1, 1]
    axes[5, 2] = 1.0
    axes[6] = rotations[0][:, 2]
    origin_body[6] = 1
    for side in range(2):
        axes[7 + side] = rotations[1][:, 1]
        origin_body[7 + side] = 2 + side
        axes[9 + side] = rotations[2 + side][:, 1]
        origin_body[9 + side] = 4 + side

    jacobians = np.zeros((6, 6, 11))
    for body in range(6):
        for k in range(3):
            jacobians[body, k, k] = 1.0
        for k in range(3, 11):
            if ancestors[body, k]:
                arm_vector = positions[body] - positions[origin_body[k]]
                jacobians[body, 0:3, k] = _cross(axes[k], arm_vector)
                jacobians[body, 3:6, k] = axes[k]
    velocities = np.zeros((6, 3))
    angular_velocities = np.zeros((6, 3))
    for body in range(6):
        motion = jacobians[body] @ rates
        velocities[body] = motion[:3]
        angular_velocities[body] = motion[3:]

    carriers = np.zeros((11, 3))
    carriers[3] = rates[5] * axes[5] + rates[4] * axes[4]
    carriers[4] = rates[5] * axes[5]
    carriers[6] = angular_velocities[0]
    for side in range(2):
        carriers[7 + side] = angular_velocities[1]
        carriers[9 + side] = angular_velocities[2 + side]
    axis_rates = np.zeros((11, 3))
    for k in range(3, 11):
        axis_rates[k] = _cross(carriers[k], axes[k])

    bias = np.zeros((6, 6))
    for body in range(6):
        for k in range(3, 11):
            if ancestors[body, k] and rates[k] != 0.0:
                origin = origin_body[k]
                arm_vector = positions[body] - positions[origin]
                relative = velocities[body] - velocities[origin]
                bias[body, 0:3] += rates[k] * (
                    _cross(axis_rates[k], arm_vector) + _cross(axes[k], relative)
                )
                bias[body, 3:6] += rates[k] * axis_rates[k]
    return positions, rotations, jacobians, velocities, angular_velocities, bias


@compiled
def mass_matrix_and_bias(
    rotations, jacobians, angular_velocities, bias, centres_of_gravity, masses, inertias
):
    """Mass matrix M (11, 11) [kg, kg m, kg m2] and velocity-product forces c (11,) [N, N m].

    Parameters
    ----------
    rotations, jacobians, angular_velocities, bias
        From :func:`tree_kinematics`.
    centres_of_gravity : ndarray (6, 3)
        CG of each body in its local frame [m].
    masses : ndarray (6,)
        Masses in air [kg] (the plough's inertia; buoyancy acts on weight only).
    inertias : ndarray (6, 3, 3)
        Inertia tensors about the CGs, local axes [kg m2].
    """
    mass_matrix = np.zeros((11, 11))
    velocity_forces = np.zeros(11)
    for body in range(6):
        rotation = rotations[body]
        lever = rotation @ centres_of_gravity[body]
        omega = angular_velocities[body]
        linear = np.ascontiguousarray(jacobians[body, 0:3, :])
        angular = np.ascontiguousarray(jacobians[body, 3:6, :])
        # v_cg = v_p + omega x r  ->  J_c = J_p - [r]x J_omega
        cg_jacobian = linear.copy()
        for k in range(11):
            cg_jacobian[:, k] -= _cross(lever, angular[:, k])
        angular_bias = bias[body, 3:6]
        cg_bias = (
            bias[body, 0:3] + _cross(angular_bias, lever) + _cross(omega, _cross(omega, lever))
        )
        world_inertia = rotation @ inertias[body] @ rotation.T
        mass_matrix += masses[body] * (cg_jacobian.T @ cg_jacobian)
        mass_matrix += angular.T @ (world_inertia @ angular)
        spin = world_inertia @ omega
        velocity_forces += masses[body] * (cg_jacobian.T @ cg_bias)
        velocity_forces += angular.T @ (world_inertia @ angular_bias + _cross(omega, spin))
    return mass_matrix, velocity_forces


@compiled
def generalised_forces(jacobians, forces, torques):
    """Q = sum_b J_p,b^T F_b + J_omega,b^T T_b (11,) [N, N m] from world loads at the points."""
    total = np.zeros(11)
    for body in range(6):
        total += jacobians[body, 0:3, :].T @ forces[body]
        total += jacobians[body, 3:6, :].T @ torques[body]
    return total


@compiled
def centre_of_gravity_accelerations(
    rotations, jacobians, angular_velocities, bias, centres_of_gravity, accelerations
):
    """Linear acceleration of every CG (6, 3) [m/s2] for the coordinate accelerations."""
    result = np.zeros((6, 3))
    for body in range(6):
        lever = rotations[body] @ centres_of_gravity[body]
        omega = angular_velocities[body]
        motion = jacobians[body] @ accelerations
        angular_acceleration = motion[3:] + bias[body, 3:6]
        result[body] = (
            motion[:3]
            + bias[body, 0:3]
            + _cross(angular_acceleration, lever)
            + _cross(omega, _cross(omega, lever))
        )
    return result


@compiled
def joint_reactions(
    rotations,
    jacobians,
    angular_velocities,
    bias,
    centres_of_gravity,
    masses,
    forces,
    accelerations,
):
    """Hinge forces (arm on frame) and pin forces (shoe on arm), world, (2, 3) each [N].

    Newton's second law on the sub-tree beyond a joint: the joint's force on the sub-tree
    is the sum of :math:`m a_{cg}` less the external forces on it, so the force the
    sub-tree exerts back on its parent is :math:`\\sum (F_{ext} - m\\,a_{cg})` over the
    sub-tree (an arm and its shoe for a hinge, the shoe for a pin).
    """
    cg_accelerations = centre_of_gravity_accelerations(
        rotations, jacobians, angular_velocities, bias, centres_of_gravity, accelerations
    )
    hinges = np.zeros((2, 3))
    pins = np.zeros((2, 3))
    for side in range(2):
        arm, shoe = 2 + side, 4 + side
        pins[side] = forces[shoe] - masses[shoe] * cg_accelerations[shoe]
        hinges[side] = pins[side] + forces[arm] - masses[arm] * cg_accelerations[arm]
    return hinges, pins
