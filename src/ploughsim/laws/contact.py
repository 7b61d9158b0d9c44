r"""Compiled point-contact laws: penalty normal force with ramped damping, regularised
anisotropic Coulomb friction, summed over a body's contact points.

The equations, their assumptions and references are those of
:mod:`ploughsim.model.contact` (whose :func:`~ploughsim.model.contact.point_contact` and the
shoe and heel elements of :mod:`ploughsim.model.body_loads` call these functions):

.. math:: N = \max\big(0,\; k\,\delta - c\,\min(\delta/\delta_c, 1)\,v_n\big),\qquad
          \mathbf F_t = -N\,\frac{(\mu_\parallel v_\parallel,\ \mu_\perp v_\perp)}
          {\sqrt{v_\parallel^2 + v_\perp^2 + v_\epsilon^2}}

Units: SI (m, m/s, N, N m, W, J); vectors in world axes.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.laws.compiled import compiled, compiled_inline
from ploughsim.laws.terrain import terrain_point

#: Regularisation speed of the friction law [m/s].
FRICTION_REGULARISATION_SPEED = 0.005
#: Penetration over which the contact damping grows from zero to its full value [m].
DAMPING_RAMP_DEPTH = 1e-3

#: Length of the tuple :func:`body_points_contact` returns: force (3), torque (3), the
#: summed normal force, the deepest penetration, the summed friction and lateral forces,
#: friction power, damping power and stored energy.
BODY_CONTACT_OUTPUTS = 13


@compiled
def point_contact_law(
    penetration,
    vx,
    vy,
    vz,
    nx,
    ny,
    nz,
    ax,
    ay,
    az,
    stiffness,
    damping,
    friction_along,
    friction_across,
):
    """One contact point: world force, friction force and power terms.

    Parameters: penetration along the unit outward normal ``n`` [m] (<= 0: no contact),
    point velocity ``v`` [m/s] (the surface at rest), unit long axis of the shoe ``a``
    tangent to the surface [-], stiffness [N/m], damping [N s/m], Coulomb coefficients
    along and across [-].

    Returns
    -------
    tuple
        ``(N, Fx, Fy, Fz, Ftx, Fty, Ftz, friction_power, damping_power, stored_energy)``
        [N, N, N, W, W, J]; the friction power is <= 0, the damping power dissipated >= 0.
    """
    if penetration <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    normal_speed = vx * nx + vy * ny + vz * nz
    # damping acts on the approach speed (-vn); the sum is clipped so the bed never pulls
    elastic = stiffness * penetration
    ramp = min(penetration / DAMPING_RAMP_DEPTH, 1.0)
    normal_force = max(0.0, elastic - ramp * damping * normal_speed)
    damping_force = normal_force - elastic
    sx = vx - normal_speed * nx
    sy = vy - normal_speed * ny
    sz = vz - normal_speed * nz
    cx = ny * az - nz * ay
    cy = nz * ax - nx * az
    cz = nx * ay - ny * ax
    slip_along = sx * ax + sy * ay + sz * az
    slip_across = sx * cx + sy * cy + sz * cz
    scale = normal_force / math.sqrt(
        slip_along**2 + slip_across**2 + FRICTION_REGULARISATION_SPEED**2
    )
    along_part = friction_along * slip_along
    across_part = friction_across * slip_across
    tx = -scale * (along_part * ax + across_part * cx)
    ty = -scale * (along_part * ay + across_part * cy)
    tz = -scale * (along_part * az + across_part * cz)
    return (
        normal_force,
        tx + normal_force * nx,
        ty + normal_force * ny,
        tz + normal_force * nz,
        tx,
        ty,
        tz,
        tx * sx + ty * sy + tz * sz,
        -damping_force * normal_speed,
        0.5 * stiffness * penetration**2,
    )


@compiled
def body_points_contact(
    points_local,
    position,
    rotation,
    velocity,
    angular_velocity,
    terrain,
    surface_heights,
    normals,
    stiffness,
    damping,
    friction_along,
    friction_across,
):
    """Sum of point contacts of a rigid body's points against a surface.

    Parameters
    ----------
    points_local : (n, 3) array
        Contact points in the body frame [m].
    position, rotation, velocity, angular_velocity
        The body reference point's position [m], body-to-world rotation (3, 3), velocity
        [m/s] and the angular velocity [rad/s], world axes.
    terrain : (m, w) array
        The seabed encoded by :mod:`ploughsim.laws.terrain` (normals and, without
        ``surface_heights``, heights); an empty table means ``normals`` is given.
    surface_heights : (n,) array
        Elevation of the bearing surface under each point [m] (a trench floor); empty: the
        seabed's own height.
    normals : (n, 3) array
        Seabed normals at the points when ``terrain`` is empty (a terrain without an
        encoding, evaluated by the caller); ignored otherwise.
    stiffness, damping, friction_along, friction_across
        Per-point law parameters (see :func:`point_contact_law`).

    Returns
    -------
    tuple
        :data:`BODY_CONTACT_OUTPUTS` floats: force and torque about the reference point
        (world) [N, N m], summed normal force [N], deepest penetration [m] (negative when
        clear), summed friction magnitude and lateral (across the shoe, port positive)
        force [N], friction power, damping power [W] and stored energy [J].
    """
    return stacked_points_contact(
        points_local,
        np.ascontiguousarray(position).reshape((1, 3)),
        np.ascontiguousarray(rotation).reshape((1, 3, 3)),
        np.ascontiguousarray(velocity).reshape((1, 3)),
        np.ascontiguousarray(angular_velocity).reshape((1, 3)),
        0,
        terrain,
        surface_heights,
        normals,
        stiffness,
        damping,
        friction_along,
        friction_across,
    )


@compiled_inline
def stacked_points_contact(
    points_local,
    positions,
    rotations,
    velocities,
    angular_velocities,
    body,
    terrain,
    surface_heights,
    normals,
    stiffness,
    damping,
    friction_along,
    friction_across,
):
    """:func:`body_points_contact` of body ``body`` of stacked bodies' positions (b, 3),
    rotations (b, 3, 3), velocities and angular velocities (b, 3): indexed in place, as
    the engine's load kernel holds them (a row view costs two atomic reference counts)."""
    rotation = rotations
    # the shoe's long axis: the body heading, horizontal
    forward_x, forward_y = rotation[body, 0, 0], rotation[body, 1, 0]
    length = math.sqrt(forward_x * forward_x + forward_y * forward_y)
    forward_x, forward_y = forward_x / length, forward_y / length
    px, py, pz = positions[body, 0], positions[body, 1], positions[body, 2]
    vx, vy, vz = velocities[body, 0], velocities[body, 1], velocities[body, 2]
    wx, wy = angular_velocities[body, 0], angular_velocities[body, 1]
    wz = angular_velocities[body, 2]
    fx = fy = fz = tx = ty = tz = 0.0
    normal_total = friction_total = lateral_total = 0.0
    deepest = -np.inf
    friction_power = damping_power = stored = 0.0
    use_terrain = terrain.shape[0] > 0
    use_floor = surface_heights.shape[0] > 0
    for index in range(points_local.shape[0]):
        lx, ly, lz = points_local[index, 0], points_local[index, 1], points_local[index, 2]
        arm_x = rotation[body, 0, 0] * lx + rotation[body, 0, 1] * ly + rotation[body, 0, 2] * lz
        arm_y = rotation[body, 1, 0] * lx + rotation[body, 1, 1] * ly + rotation[body, 1, 2] * lz
        arm_z = rotation[body, 2, 0] * lx + rotation[body, 2, 1] * ly + rotation[body, 2, 2] * lz
        x, y, z = px + arm_x, py + arm_y, pz + arm_z
        point_vx = vx + wy * arm_z - wz * arm_y
        point_vy = vy + wz * arm_x - wx * arm_z
        point_vz = vz + wx * arm_y - wy * arm_x
        if use_terrain:
            height, slope_x, slope_y = terrain_point(terrain, x, y)
            scale = 1.0 / math.sqrt(1.0 + slope_x * slope_x + slope_y * slope_y)
            nx, ny, nz = -slope_x * scale, -slope_y * scale, scale
        else:
            height = 0.0
            nx, ny, nz = normals[index, 0], normals[index, 1], normals[index, 2]
        if use_floor:
            height = surface_heights[index]
        penetration = (height - z) * nz
        deepest = max(deepest, penetration)
        # the long axis projected onto the surface's tangent plane
        along_normal = forward_x * nx + forward_y * ny
        sx = forward_x - along_normal * nx
        sy = forward_y - along_normal * ny
        sz = -along_normal * nz
        length = math.sqrt(sx * sx + sy * sy + sz * sz)
        sx, sy, sz = sx / length, sy / length, sz / length
        (
            normal_force,
            cx,
            cy,
            cz,
            friction_x,
            friction_y,
            friction_z,
            point_friction_power,
            point_damping_power,
            point_stored,
        ) = point_contact_law(
            penetration,
            point_vx,
            point_vy,
            point_vz,
            nx,
            ny,
            nz,
            sx,
            sy,
            sz,
            stiffness,
            damping,
            friction_along,
            friction_across,
        )
        fx, fy, fz = fx + cx, fy + cy, fz + cz
        tx += arm_y * cz - arm_z * cy
        ty += arm_z * cx - arm_x * cz
        tz += arm_x * cy - arm_y * cx
        normal_total += normal_force
        friction_total += math.sqrt(
            friction_x * friction_x + friction_y * friction_y + friction_z * friction_z
        )
        lateral_total += (
            cx * (ny * sz - nz * sy) + cy * (nz * sx - nx * sz) + cz * (nx * sy - ny * sx)
        )
        friction_power += point_friction_power
        damping_power += point_damping_power
        stored += point_stored
    return (
        fx,
        fy,
        fz,
        tx,
        ty,
        tz,
        normal_total,
        deepest,
        friction_total,
        lateral_total,
        friction_power,
        damping_power,
        stored,
    )
