r"""Compiled share force: the soil resistance applied on the share at its line of action.

With the horizontal heading :math:`\hat f` and its port normal :math:`\hat s`, the forward
and sideways speeds :math:`v_f, v_s` and the regularised slip speed
:math:`\bar v = \sqrt{v_f^2 + v_s^2 + v_\epsilon^2}`, the share force is

.. math:: \mathbf F = -F_{fwd}\,\frac{v_f}{\bar v}\,\hat f
          - C_{lat}\,\frac{v_s}{\bar v}\,\hat s - F_v\,\hat z

applied at :math:`\mathbf r = a\,\hat f + h\,\hat z` from the tip (the centre of pressure
in the share's mid-plane; by default on the face at :math:`D/3` above the tip,
:math:`a = -h/\tan\beta`). Assumptions and references on
:class:`ploughsim.model.body_loads.HeelAndShare`, which calls it. Units: SI.
"""

from __future__ import annotations

import math

from ploughsim.laws.compiled import compiled_inline

#: Regularisation speed of the share's forward and sideways resistance [m/s].
SHARE_REGULARISATION_SPEED = 0.005


@compiled_inline
def share_force_law(
    rotation,
    velocity,
    angular_velocity,
    depth,
    forward_resistance,
    lateral_coefficient,
    vertical,
    has_centre,
    centre_along,
    centre_height,
    penetration_angle,
):
    """Share force and torque about the tip, with its line of action and soil power.

    Returns ``(Fx, Fy, Fz, Tx, Ty, Tz, along, height, horizontal_force, soil_power)``
    [N, N m, m, m, N, W]; ``has_centre`` False takes the face point at D/3.
    """
    forward_x, forward_y = rotation[0, 0], rotation[1, 0]
    length = math.sqrt(forward_x * forward_x + forward_y * forward_y)
    forward_x, forward_y = forward_x / length, forward_y / length
    sideways_x, sideways_y = -forward_y, forward_x
    vx, vy, vz = velocity[0], velocity[1], velocity[2]
    forward_speed = vx * forward_x + vy * forward_y
    sideways_speed = vx * sideways_x + vy * sideways_y
    regularised = math.sqrt(forward_speed**2 + sideways_speed**2 + SHARE_REGULARISATION_SPEED**2)
    forward_part = -forward_resistance * forward_speed / regularised
    sideways_part = -lateral_coefficient * sideways_speed / regularised
    fx = forward_part * forward_x + sideways_part * sideways_x
    fy = forward_part * forward_y + sideways_part * sideways_y
    fz = -vertical
    if has_centre:
        along, height = centre_along, centre_height
    else:
        lever = max(depth, 0.0) / 3.0
        along, height = -lever / math.tan(penetration_angle), lever
    ax, ay, az = along * forward_x, along * forward_y, height
    wx, wy, wz = angular_velocity[0], angular_velocity[1], angular_velocity[2]
    point_vx = vx + wy * az - wz * ay
    point_vy = vy + wz * ax - wx * az
    point_vz = vz + wx * ay - wy * ax
    return (
        fx,
        fy,
        fz,
        ay * fz - az * fy,
        az * fx - ax * fz,
        ax * fy - ay * fx,
        along,
        height,
        math.sqrt(fx * fx + fy * fy),
        fx * point_vx + fy * point_vy + fz * point_vz,
    )
