r"""Compiled loads and energies of the mechanism itself: weights, servo cylinders between
two pins, point forces on bodies, and the bodies' potential and kinetic energy.

Bodies are held as stacked arrays (body order body, frame, arms, shoes): positions
(b, 3) [m], body-to-world rotations (b, 3, 3), reference-point velocities (b, 3) [m/s]
and angular velocities (b, 3) [rad/s], world axes. Loads accumulate into ``force``
(b, 3) [N] and ``torque`` (b, 3) [N m] about each body's reference point.

Servo cylinder (:class:`ploughsim.model.assembly.Cylinder`, which calls the law): thrust
positive in compression, :math:`F = -k (L - L_{cmd}) - c \dot L`, acting along the pin
chord. Energies: :math:`V = \sum_i W_i z_{G,i}` with the submerged weights (buoyancy at
the centre of gravity) and :math:`T = \sum_i \tfrac12 m_i |\mathbf v_{G,i}|^2
+ \tfrac12 \boldsymbol\omega_i^{\mathsf T} \mathbf J_i \boldsymbol\omega_i` (body-frame
inertia about the centre of gravity).
"""

from __future__ import annotations

import math

from ploughsim.laws.compiled import compiled, compiled_inline


@compiled
def servo_cylinder_law(length, rate, commanded_length, stiffness, damping):
    """Thrust of a servo-held cylinder, positive in compression [N]."""
    return -stiffness * (length - commanded_length) - damping * rate


@compiled_inline
def apply_point_force(force, torque, positions, body, x, y, z, fx, fy, fz):
    """Add the world force (fx, fy, fz) [N] acting at world point (x, y, z) [m] to ``body``."""
    force[body, 0] += fx
    force[body, 1] += fy
    force[body, 2] += fz
    rx, ry, rz = x - positions[body, 0], y - positions[body, 1], z - positions[body, 2]
    torque[body, 0] += ry * fz - rz * fy
    torque[body, 1] += rz * fx - rx * fz
    torque[body, 2] += rx * fy - ry * fx


@compiled_inline
def apply_weights(positions, rotations, centres_of_gravity, weights, force, torque):
    """Add every body's submerged weight [N], acting down at its centre of gravity."""
    # indexed in place, not through row views: a view costs two atomic reference counts
    r, local = rotations, centres_of_gravity
    for body in range(positions.shape[0]):
        l0, l1, l2 = local[body, 0], local[body, 1], local[body, 2]
        x = positions[body, 0] + r[body, 0, 0] * l0 + r[body, 0, 1] * l1
        x += r[body, 0, 2] * l2
        y = positions[body, 1] + r[body, 1, 0] * l0 + r[body, 1, 1] * l1
        y += r[body, 1, 2] * l2
        z = positions[body, 2] + r[body, 2, 0] * l0 + r[body, 2, 1] * l1
        z += r[body, 2, 2] * l2
        apply_point_force(force, torque, positions, body, x, y, z, 0.0, 0.0, -weights[body])


@compiled_inline
def two_pin_cylinder(
    positions,
    rotations,
    velocities,
    angular_velocities,
    body_a,
    local_a,
    body_b,
    local_b,
    stiffness,
    damping,
    commanded_length,
    force,
    torque,
):
    """A servo cylinder between a pin on ``body_a`` and one on ``body_b`` (local [m]).

    Applies the thrust along the chord (pushing the pins apart when positive) and returns
    ``(thrust, length, rate)`` [N, m, m/s].
    """
    # indexed in place, not through row views: a view costs two atomic reference counts
    r, a, b = rotations, body_a, body_b
    arm_a = (
        r[a, 0, 0] * local_a[0] + r[a, 0, 1] * local_a[1] + r[a, 0, 2] * local_a[2],
        r[a, 1, 0] * local_a[0] + r[a, 1, 1] * local_a[1] + r[a, 1, 2] * local_a[2],
        r[a, 2, 0] * local_a[0] + r[a, 2, 1] * local_a[1] + r[a, 2, 2] * local_a[2],
    )
    arm_b = (
        r[b, 0, 0] * local_b[0] + r[b, 0, 1] * local_b[1] + r[b, 0, 2] * local_b[2],
        r[b, 1, 0] * local_b[0] + r[b, 1, 1] * local_b[1] + r[b, 1, 2] * local_b[2],
        r[b, 2, 0] * local_b[0] + r[b, 2, 1] * local_b[1] + r[b, 2, 2] * local_b[2],
    )
    ax = positions[a, 0] + arm_a[0]
    ay = positions[a, 1] + arm_a[1]
    az = positions[a, 2] + arm_a[2]
    bx = positions[b, 0] + arm_b[0]
    by = positions[b, 1] + arm_b[1]
    bz = positions[b, 2] + arm_b[2]
    cx, cy, cz = bx - ax, by - ay, bz - az
    length = math.sqrt(cx * cx + cy * cy + cz * cz)
    ux, uy, uz = cx / length, cy / length, cz / length
    w, v = angular_velocities, velocities
    relative_x = v[b, 0] + w[b, 1] * arm_b[2] - w[b, 2] * arm_b[1]
    relative_x -= v[a, 0] + w[a, 1] * arm_a[2] - w[a, 2] * arm_a[1]
    relative_y = v[b, 1] + w[b, 2] * arm_b[0] - w[b, 0] * arm_b[2]
    relative_y -= v[a, 1] + w[a, 2] * arm_a[0] - w[a, 0] * arm_a[2]
    relative_z = v[b, 2] + w[b, 0] * arm_b[1] - w[b, 1] * arm_b[0]
    relative_z -= v[a, 2] + w[a, 0] * arm_a[1] - w[a, 1] * arm_a[0]
    rate = ux * relative_x + uy * relative_y + uz * relative_z
    thrust = servo_cylinder_law(length, rate, commanded_length, stiffness, damping)
    apply_point_force(
        force, torque, positions, body_a, ax, ay, az, -thrust * ux, -thrust * uy, -thrust * uz
    )
    apply_point_force(
        force, torque, positions, body_b, bx, by, bz, thrust * ux, thrust * uy, thrust * uz
    )
    return thrust, length, rate


@compiled
def mechanical_energy_law(
    positions,
    rotations,
    velocities,
    angular_velocities,
    centres_of_gravity,
    weights,
    masses,
    inertias,
):
    """``(potential, kinetic)`` energy of the bodies [J] (module docstring)."""
    potential = kinetic = 0.0
    for body in range(positions.shape[0]):
        rotation, local = rotations[body], centres_of_gravity[body]
        lever = (
            rotation[0, 0] * local[0] + rotation[0, 1] * local[1] + rotation[0, 2] * local[2],
            rotation[1, 0] * local[0] + rotation[1, 1] * local[1] + rotation[1, 2] * local[2],
            rotation[2, 0] * local[0] + rotation[2, 1] * local[1] + rotation[2, 2] * local[2],
        )
        potential += weights[body] * (positions[body, 2] + lever[2])
        w = angular_velocities[body]
        v = velocities[body]
        gx = v[0] + w[1] * lever[2] - w[2] * lever[1]
        gy = v[1] + w[2] * lever[0] - w[0] * lever[2]
        gz = v[2] + w[0] * lever[1] - w[1] * lever[0]
        # the angular velocity in body axes: R^T w
        local_w = (
            rotation[0, 0] * w[0] + rotation[1, 0] * w[1] + rotation[2, 0] * w[2],
            rotation[0, 1] * w[0] + rotation[1, 1] * w[1] + rotation[2, 1] * w[2],
            rotation[0, 2] * w[0] + rotation[1, 2] * w[1] + rotation[2, 2] * w[2],
        )
        inertia = inertias[body]
        rotational = 0.0
        for row in range(3):
            for column in range(3):
                rotational += local_w[row] * inertia[row, column] * local_w[column]
        kinetic += 0.5 * masses[body] * (gx * gx + gy * gy + gz * gz) + 0.5 * rotational
    return potential, kinetic
