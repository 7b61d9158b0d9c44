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

from ploughsim.engine.reduced.compiled import compiled, compiled_inline

#: Coordinate count and body count of the tree.
COORDINATES = 11
BODIES = 6
#: ANCESTORS[b, k]: whether coordinate k moves body b.
ANCESTORS = np.zeros((BODIES, COORDINATES), dtype=np.bool_)
ANCESTORS[:, :7] = True
ANCESTORS[0, 6] = False
ANCESTORS[2, 7] = ANCESTORS[4, 7] = ANCESTORS[4, 9] = True
ANCESTORS[3, 8] = ANCESTORS[5, 8] = ANCESTORS[5, 10] = True
#: _ORIGIN_BODY[k]: the body whose reference point o_k the axis of coordinate k passes
#: through (the translations' entries unused).
_ORIGIN_BODY = np.array([0, 0, 0, 0, 0, 0, 1, 2, 3, 4, 5], dtype=np.int64)


@compiled_inline
def _cross(a0, a1, a2, b0, b1, b2):
    # a tuple, not an array: no allocation in the inner loops
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@compiled_inline
def rotate(rotation, v0, v1, v2):
    """rotation @ (v0, v1, v2) as a tuple (no BLAS call for a 3-vector)."""
    return (
        rotation[0, 0] * v0 + rotation[0, 1] * v1 + rotation[0, 2] * v2,
        rotation[1, 0] * v0 + rotation[1, 1] * v1 + rotation[1, 2] * v2,
        rotation[2, 0] * v0 + rotation[2, 1] * v1 + rotation[2, 2] * v2,
    )


@compiled
def _world_inertia(rotation, inertia):
    """R I R^T (3, 3), written out: numba's matmul calls BLAS, slow on 3 x 3."""
    turned = np.empty((3, 3))
    for row in range(3):
        for column in range(3):
            turned[row, column] = (
                rotation[row, 0] * inertia[0, column]
                + rotation[row, 1] * inertia[1, column]
                + rotation[row, 2] * inertia[2, column]
            )
    world = np.empty((3, 3))
    for row in range(3):
        for column in range(3):
            world[row, column] = (
                turned[row, 0] * rotation[column, 0]
                + turned[row, 1] * rotation[column, 1]
                + turned[row, 2] * rotation[column, 2]
            )
    return world


@compiled_inline
def _turn(source, source_index, axis, angle, out, out_index):
    """out[out_index] = source[source_index] @ R_axis(angle) for axis 0 (x), 1 (y), 2 (z).

    Stacks and indices, not (3, 3) views: a view costs two atomic reference counts."""
    c, s = math.cos(angle), math.sin(angle)
    for row in range(3):
        r0 = source[source_index, row, 0]
        r1 = source[source_index, row, 1]
        r2 = source[source_index, row, 2]
        if axis == 0:
            first, second, third = r0, r1 * c + r2 * s, -r1 * s + r2 * c
        elif axis == 1:
            first, second, third = r0 * c - r2 * s, r1, r0 * s + r2 * c
        else:
            first, second, third = r0 * c + r1 * s, -r0 * s + r1 * c, r2
        out[out_index, row, 0] = first
        out[out_index, row, 1] = second
        out[out_index, row, 2] = third


@compiled_inline
def _place(positions, rotations, parent, child, l0, l1, l2):
    """positions[child] = positions[parent] + rotations[parent] @ (l0, l1, l2)."""
    for row in range(3):
        positions[child, row] = positions[parent, row] + (
            rotations[parent, row, 0] * l0
            + rotations[parent, row, 1] * l1
            + rotations[parent, row, 2] * l2
        )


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
    kinematics = kinematics_workspace()
    tree_kinematics_into(q, rates, ancestors, pivot, hinges, pins, kinematics)
    return kinematics[:6]


@compiled
def kinematics_workspace():
    """Zeroed arrays for :func:`tree_kinematics_into`: its six outputs, then scratch."""
    return kinematics_views(np.zeros(KINEMATICS_SIZE))


#: Floats of :func:`kinematics_views`' arrays.
KINEMATICS_SIZE = 18 + 54 + 396 + 18 + 18 + 36 + 18 + 99


@compiled
def kinematics_views(buffer):
    """:func:`tree_kinematics_into`'s arrays as views of one zeroed ``buffer``
    (:data:`KINEMATICS_SIZE` floats): positions (6, 3), rotations (6, 3, 3), jacobians
    (6, 6, 11), velocities (6, 3), angular velocities (6, 3), bias (6, 6), then scratch:
    two frames (2, 3, 3) and the axes, their carriers' angular velocities and their rates
    (3, 11, 3). One allocation instead of a dozen per evaluation."""
    shapes_end = 0
    positions = buffer[shapes_end : shapes_end + 18].reshape((6, 3))
    shapes_end += 18
    rotations = buffer[shapes_end : shapes_end + 54].reshape((6, 3, 3))
    shapes_end += 54
    jacobians = buffer[shapes_end : shapes_end + 396].reshape((6, 6, 11))
    shapes_end += 396
    velocities = buffer[shapes_end : shapes_end + 18].reshape((6, 3))
    shapes_end += 18
    angular_velocities = buffer[shapes_end : shapes_end + 18].reshape((6, 3))
    shapes_end += 18
    bias = buffer[shapes_end : shapes_end + 36].reshape((6, 6))
    shapes_end += 36
    frames = buffer[shapes_end : shapes_end + 18].reshape((2, 3, 3))
    shapes_end += 18
    axes = buffer[shapes_end : shapes_end + 99].reshape((3, 11, 3))
    return positions, rotations, jacobians, velocities, angular_velocities, bias, frames, axes


@compiled_inline
def tree_kinematics_into(q, rates, ancestors, pivot, hinges, pins, kinematics):
    """:func:`tree_kinematics` written into ``kinematics`` (:func:`kinematics_workspace`).

    The Jacobians' entries outside ``ancestors`` are never written: they stay the zeros
    the workspace starts with, so a workspace is reused from evaluation to evaluation.
    """
    positions, rotations, jacobians, velocities, angular_velocities, bias, frames, scratch = (
        kinematics
    )
    # frames[0] = R_z(yaw) (as turning the identity gives it), frames[1] = it R_y(-pitch)
    c, s = math.cos(q[5]), math.sin(q[5])
    frames[0, 0, 0], frames[0, 0, 1], frames[0, 0, 2] = c, -s, 0.0
    frames[0, 1, 0], frames[0, 1, 1], frames[0, 1, 2] = s, c, 0.0
    frames[0, 2, 0], frames[0, 2, 1], frames[0, 2, 2] = 0.0, 0.0, 1.0
    _turn(frames, 0, 1, -q[4], frames, 1)
    _turn(frames, 1, 0, q[3], rotations, 0)
    positions[0, 0], positions[0, 1], positions[0, 2] = q[0], q[1], q[2]
    _turn(rotations, 0, 2, q[6], rotations, 1)
    _place(positions, rotations, 0, 1, pivot[0], pivot[1], pivot[2])
    for side in range(2):
        arm, shoe = 2 + side, 4 + side
        _turn(rotations, 1, 1, q[7 + side], rotations, arm)
        _place(positions, rotations, 1, arm, hinges[side, 0], hinges[side, 1], hinges[side, 2])
        _turn(rotations, arm, 1, q[9 + side], rotations, shoe)
        _place(positions, rotations, arm, shoe, pins[side, 0], pins[side, 1], pins[side, 2])

    # axis a_k of each rotational coordinate; the body whose reference point is o_k
    axes, carriers, axis_rates = scratch[0], scratch[1], scratch[2]
    for row in range(3):
        axes[3, row] = rotations[0, row, 0]
        axes[6, row] = rotations[0, row, 2]
        for side in range(2):
            axes[7 + side, row] = rotations[1, row, 1]
            axes[9 + side, row] = rotations[2 + side, row, 1]
    axes[4, 0] = -frames[0, 0, 1]
    axes[4, 1] = -frames[0, 1, 1]
    axes[4, 2] = 0.0
    axes[5, 0], axes[5, 1], axes[5, 2] = 0.0, 0.0, 1.0

    for body in range(6):
        for k in range(3):
            jacobians[body, k, k] = 1.0
            velocities[body, k] = rates[k]
            angular_velocities[body, k] = 0.0
        for k in range(3, 11):
            if ancestors[body, k]:
                origin = _ORIGIN_BODY[k]
                linear = _cross(
                    axes[k, 0],
                    axes[k, 1],
                    axes[k, 2],
                    positions[body, 0] - positions[origin, 0],
                    positions[body, 1] - positions[origin, 1],
                    positions[body, 2] - positions[origin, 2],
                )
                for row in range(3):
                    jacobians[body, row, k] = linear[row]
                    jacobians[body, 3 + row, k] = axes[k, row]
                    velocities[body, row] += linear[row] * rates[k]
                    angular_velocities[body, row] += axes[k, row] * rates[k]

    # carrier angular velocity of each axis, and the axes' rates a_k' = w_c x a_k
    for row in range(3):
        carriers[3, row] = rates[5] * axes[5, row] + rates[4] * axes[4, row]
        carriers[4, row] = rates[5] * axes[5, row]
        carriers[5, row] = 0.0
        carriers[6, row] = angular_velocities[0, row]
        for side in range(2):
            carriers[7 + side, row] = angular_velocities[1, row]
            carriers[9 + side, row] = angular_velocities[2 + side, row]
    for k in range(3, 11):
        turned = _cross(
            carriers[k, 0], carriers[k, 1], carriers[k, 2], axes[k, 0], axes[k, 1], axes[k, 2]
        )
        for row in range(3):
            axis_rates[k, row] = turned[row]

    for body in range(6):
        for row in range(6):
            bias[body, row] = 0.0
        for k in range(3, 11):
            if ancestors[body, k] and rates[k] != 0.0:
                origin = _ORIGIN_BODY[k]
                arm = (
                    positions[body, 0] - positions[origin, 0],
                    positions[body, 1] - positions[origin, 1],
                    positions[body, 2] - positions[origin, 2],
                )
                relative = (
                    velocities[body, 0] - velocities[origin, 0],
                    velocities[body, 1] - velocities[origin, 1],
                    velocities[body, 2] - velocities[origin, 2],
                )
                first = _cross(
                    axis_rates[k, 0], axis_rates[k, 1], axis_rates[k, 2], arm[0], arm[1], arm[2]
                )
                second = _cross(
                    axes[k, 0],
                    axes[k, 1],
                    axes[k, 2],
                    relative[0],
                    relative[1],
                    relative[2],
                )
                for row in range(3):
                    bias[body, row] += rates[k] * (first[row] + second[row])
                    bias[body, 3 + row] += rates[k] * axis_rates[k, row]


@compiled
def _centre_of_gravity_terms(rotation, jacobian, omega, bias, local):
    """Lever R c (3,), CG Jacobian (3, 11) and the CG's bias acceleration (3,)."""
    lever = rotate(rotation, local[0], local[1], local[2])
    cg_jacobian = np.empty((3, jacobian.shape[1]))
    for k in range(jacobian.shape[1]):
        turned = _cross(
            jacobian[3, k], jacobian[4, k], jacobian[5, k], lever[0], lever[1], lever[2]
        )
        for row in range(3):
            cg_jacobian[row, k] = jacobian[row, k] + turned[row]
    spin = _cross(omega[0], omega[1], omega[2], lever[0], lever[1], lever[2])
    centripetal = _cross(omega[0], omega[1], omega[2], spin[0], spin[1], spin[2])
    tangential = _cross(bias[3], bias[4], bias[5], lever[0], lever[1], lever[2])
    cg_bias = np.empty(3)
    for row in range(3):
        cg_bias[row] = bias[row] + tangential[row] + centripetal[row]
    return lever, cg_jacobian, cg_bias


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
    size = jacobians.shape[2]
    mass_matrix = np.zeros((size, size))
    velocity_forces = np.zeros(size)
    for body in range(6):
        rotation = rotations[body]
        jacobian = jacobians[body]
        omega = angular_velocities[body]
        _, cg_jacobian, cg_bias = _centre_of_gravity_terms(
            rotation, jacobian, omega, bias[body], centres_of_gravity[body]
        )
        world_inertia = _world_inertia(rotation, inertias[body])
        # I J_omega (3, 11) and the inertial torque I alpha_bias + w x I w
        weighted = np.zeros((3, size))
        for row in range(3):
            for k in range(size):
                weighted[row, k] = (
                    world_inertia[row, 0] * jacobian[3, k]
                    + world_inertia[row, 1] * jacobian[4, k]
                    + world_inertia[row, 2] * jacobian[5, k]
                )
        spin = rotate(world_inertia, omega[0], omega[1], omega[2])
        gyroscopic = _cross(omega[0], omega[1], omega[2], spin[0], spin[1], spin[2])
        inertial_torque = rotate(world_inertia, bias[body, 3], bias[body, 4], bias[body, 5])
        mass = masses[body]
        for i in range(size):
            if jacobian[3, i] == 0.0 and jacobian[4, i] == 0.0 and jacobian[5, i] == 0.0:
                if cg_jacobian[0, i] == 0.0 and cg_jacobian[1, i] == 0.0:
                    if cg_jacobian[2, i] == 0.0:
                        continue  # coordinate i does not move this body
            for j in range(size):
                total = 0.0
                for row in range(3):
                    total += mass * cg_jacobian[row, i] * cg_jacobian[row, j]
                    total += jacobian[3 + row, i] * weighted[row, j]
                mass_matrix[i, j] += total
            force = 0.0
            for row in range(3):
                force += mass * cg_jacobian[row, i] * cg_bias[row]
                force += jacobian[3 + row, i] * (inertial_torque[row] + gyroscopic[row])
            velocity_forces[i] += force
    return mass_matrix, velocity_forces


@compiled
def generalised_forces(jacobians, forces, torques):
    """Q = sum_b J_p,b^T F_b + J_omega,b^T T_b (11,) [N, N m] from world loads at the points."""
    size = jacobians.shape[2]
    total = np.zeros(size)
    for body in range(6):
        for k in range(size):
            for row in range(3):
                total[k] += jacobians[body, row, k] * forces[body, row]
                total[k] += jacobians[body, 3 + row, k] * torques[body, row]
    return total


@compiled
def centre_of_gravity_accelerations(
    rotations, jacobians, angular_velocities, bias, centres_of_gravity, accelerations
):
    """Linear acceleration of every CG (6, 3) [m/s2] for the coordinate accelerations."""
    result = np.zeros((6, 3))
    for body in range(6):
        _, cg_jacobian, cg_bias = _centre_of_gravity_terms(
            rotations[body],
            jacobians[body],
            angular_velocities[body],
            bias[body],
            centres_of_gravity[body],
        )
        result[body] = cg_jacobian @ accelerations + cg_bias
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


@compiled_inline
def motion_residual_into(
    rotations,
    jacobians,
    angular_velocities,
    bias,
    ancestors,
    centres_of_gravity,
    masses,
    inertias,
    forces,
    torques,
    accelerations,
    result,
    cg_accelerations,
):
    r"""``result`` = :math:`M\ddot q + c - Q` (11,) [N, N m] without forming :math:`M`.

    The same sum over the bodies as :func:`mass_matrix_and_bias` and
    :func:`generalised_forces`, taken in the other order: each body's accelerations first,

    .. math:: \dot{\mathbf v}_p = J_p \ddot q + \mathbf a^{bias}_p,\quad
              \boldsymbol\alpha = J_\omega \ddot q + \dot{\boldsymbol\omega}^{bias},\quad
              \mathbf a_c = \dot{\mathbf v}_p + \boldsymbol\alpha\times\mathbf r
                            + \boldsymbol\omega\times(\boldsymbol\omega\times\mathbf r),

    then its inertial wrench less its loads about the reference point,
    :math:`\mathbf e_F = m\mathbf a_c - \mathbf F`,
    :math:`\mathbf e_T = I\boldsymbol\alpha + \boldsymbol\omega\times I\boldsymbol\omega
    + \mathbf r\times m\mathbf a_c - \mathbf T`, projected on the body's Jacobian columns:
    :math:`r_k \mathrel{+}= J_{p,k}\cdot\mathbf e_F + J_{\omega,k}\cdot\mathbf e_T`
    (:math:`J_{c,k} = J_{p,k} + J_{\omega,k}\times\mathbf r` moves the lever into the
    torque). :math:`O(n)` per body instead of the :math:`O(n^2)` of :math:`M`; equal to
    ``M @ x + c - Q`` to rounding (tested). Also writes each CG's acceleration
    :math:`\mathbf a_c` (6, 3) [m/s2] into ``cg_accelerations``, for the joint reactions.
    """
    # every body's arrays indexed in place, not through row views (each view costs two
    # atomic reference counts)
    size = accelerations.shape[0]
    for k in range(size):
        result[k] = 0.0
    for body in range(6):
        omega0, omega1, omega2 = (
            angular_velocities[body, 0],
            angular_velocities[body, 1],
            angular_velocities[body, 2],
        )
        rotation = _matrix_floats(rotations, body)
        inertia = _matrix_floats(inertias, body)
        lever = _apply(
            rotation,
            centres_of_gravity[body, 0],
            centres_of_gravity[body, 1],
            centres_of_gravity[body, 2],
        )
        linear0, linear1, linear2 = bias[body, 0], bias[body, 1], bias[body, 2]
        alpha0, alpha1, alpha2 = bias[body, 3], bias[body, 4], bias[body, 5]
        for k in range(size):
            if ancestors[body, k]:
                xk = accelerations[k]
                linear0 += jacobians[body, 0, k] * xk
                linear1 += jacobians[body, 1, k] * xk
                linear2 += jacobians[body, 2, k] * xk
                alpha0 += jacobians[body, 3, k] * xk
                alpha1 += jacobians[body, 4, k] * xk
                alpha2 += jacobians[body, 5, k] * xk
        tangential = _cross(alpha0, alpha1, alpha2, lever[0], lever[1], lever[2])
        spin = _cross(omega0, omega1, omega2, lever[0], lever[1], lever[2])
        centripetal = _cross(omega0, omega1, omega2, spin[0], spin[1], spin[2])
        mass = masses[body]
        cg0 = linear0 + tangential[0] + centripetal[0]
        cg1 = linear1 + tangential[1] + centripetal[1]
        cg2 = linear2 + tangential[2] + centripetal[2]
        cg_accelerations[body, 0], cg_accelerations[body, 1] = cg0, cg1
        cg_accelerations[body, 2] = cg2
        inertial0, inertial1, inertial2 = mass * cg0, mass * cg1, mass * cg2
        # world inertia applied as R (I_local (R^T w)): no 3 x 3 product formed
        local_alpha = _apply_transposed(rotation, alpha0, alpha1, alpha2)
        local_omega = _apply_transposed(rotation, omega0, omega1, omega2)
        turned_alpha = _apply(inertia, local_alpha[0], local_alpha[1], local_alpha[2])
        turned_omega = _apply(inertia, local_omega[0], local_omega[1], local_omega[2])
        angular = _apply(rotation, turned_alpha[0], turned_alpha[1], turned_alpha[2])
        momentum = _apply(rotation, turned_omega[0], turned_omega[1], turned_omega[2])
        gyroscopic = _cross(omega0, omega1, omega2, momentum[0], momentum[1], momentum[2])
        moment = _cross(lever[0], lever[1], lever[2], inertial0, inertial1, inertial2)
        force0 = inertial0 - forces[body, 0]
        force1 = inertial1 - forces[body, 1]
        force2 = inertial2 - forces[body, 2]
        torque0 = angular[0] + gyroscopic[0] + moment[0] - torques[body, 0]
        torque1 = angular[1] + gyroscopic[1] + moment[1] - torques[body, 1]
        torque2 = angular[2] + gyroscopic[2] + moment[2] - torques[body, 2]
        for k in range(size):
            if ancestors[body, k]:
                result[k] += (
                    jacobians[body, 0, k] * force0
                    + jacobians[body, 1, k] * force1
                    + jacobians[body, 2, k] * force2
                    + jacobians[body, 3, k] * torque0
                    + jacobians[body, 4, k] * torque1
                    + jacobians[body, 5, k] * torque2
                )


@compiled_inline
def _matrix_floats(stack, body):
    """stack[body] (3, 3) as nine floats, row by row: no array crosses a call after it."""
    return (
        stack[body, 0, 0], stack[body, 0, 1], stack[body, 0, 2],
        stack[body, 1, 0], stack[body, 1, 1], stack[body, 1, 2],
        stack[body, 2, 0], stack[body, 2, 1], stack[body, 2, 2],
    )  # fmt: skip


@compiled_inline
def _apply(m, v0, v1, v2):
    """The nine floats ``m`` (row by row) times (v0, v1, v2), as a tuple."""
    return (
        m[0] * v0 + m[1] * v1 + m[2] * v2,
        m[3] * v0 + m[4] * v1 + m[5] * v2,
        m[6] * v0 + m[7] * v1 + m[8] * v2,
    )


@compiled_inline
def _apply_transposed(m, v0, v1, v2):
    """The transpose of the nine floats ``m`` times (v0, v1, v2), as a tuple."""
    return (
        m[0] * v0 + m[3] * v1 + m[6] * v2,
        m[1] * v0 + m[4] * v1 + m[7] * v2,
        m[2] * v0 + m[5] * v1 + m[8] * v2,
    )


@compiled_inline
def reactions_from_cg_accelerations(masses, forces, cg_accelerations, hinges, pins):
    """:func:`joint_reactions` from the CG accelerations :func:`motion_residual_into`
    wrote: ``hinges`` and ``pins`` (2, 3) [N], written in place."""
    for side in range(2):
        arm, shoe = 2 + side, 4 + side
        for axis in range(3):
            pin = forces[shoe, axis] - masses[shoe] * cg_accelerations[shoe, axis]
            pins[side, axis] = pin
            hinges[side, axis] = pin + forces[arm, axis] - masses[arm] * cg_accelerations[arm, axis]
