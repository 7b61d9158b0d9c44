r"""Compiled share soil laws: calibrated sand with its rate term and cavitation cap, clay,
and the interpolation of the wedge model's depth table.

Equations, validity and references are on the model classes that call these functions
(:mod:`ploughsim.model.soil` and :class:`ploughsim.soil.wedge_model.WedgeMechanicsModel`):

.. math:: F_s = G_s\,\gamma' D^3,\quad
          F_d = \left(F_{Darcy}^{-1} + F_{cap}^{-1}\right)^{-1},\quad
          F_{Darcy} = G_d\,\gamma_w \frac{V}{k} D^3,\quad
          F_{cap} = G_{cav}\,\gamma_w (z_w + 10.3)\,D^2

.. math:: F_{clay} = G_c\,s_u D^2\,[1 + \lambda \log_{10}(\max(V, V_{ref})/V_{ref})]

Units: SI (m, m/s, N, Pa, N/m3).
"""

from __future__ import annotations

import math

from ploughsim.laws.compiled import compiled

#: Unit weight of sea water [N/m3] (1025 kg/m3 x 9.80665 m/s2).
WATER_UNIT_WEIGHT = 1025.0 * 9.80665
#: Atmospheric pressure head used in the cavitation limit [m of water].
ATMOSPHERIC_HEAD = 10.3


@compiled
def dilatancy_rate_law(
    depth, speed, permeability, water_depth, rate_coefficient, cavitation_coefficient
):
    """Rate (dilatant suction) share resistance of saturated sand [N]; 0 onshore or at rest.

    Depth D [m], forward speed V [m/s], permeability k [m/s], water depth z_w [m] (0 onshore
    switches it off), coefficients G_d and G_cav [-].
    """
    speed = max(speed, 0.0)
    if depth <= 0.0 or water_depth <= 0.0 or rate_coefficient <= 0.0 or speed <= 0.0:
        return 0.0
    darcy = rate_coefficient * WATER_UNIT_WEIGHT * speed / permeability * depth**3
    cap = cavitation_coefficient * WATER_UNIT_WEIGHT * (water_depth + ATMOSPHERIC_HEAD) * depth**2
    return darcy * cap / (darcy + cap) if cap > 0.0 else darcy


@compiled
def sand_share_law(
    depth,
    speed,
    unit_weight,
    static_coefficient,
    rate_coefficient,
    cavitation_coefficient,
    permeability,
    water_depth,
    vertical_force_ratio,
    lateral_resistance_ratio,
):
    """Calibrated sand share law: ``(static, rate, vertical, lateral_coefficient)`` [N]."""
    if depth <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    static = static_coefficient * unit_weight * depth**3
    rate = dilatancy_rate_law(
        depth, speed, permeability, water_depth, rate_coefficient, cavitation_coefficient
    )
    forward = static + rate
    return static, rate, vertical_force_ratio * forward, lateral_resistance_ratio * static


@compiled
def clay_share_law(
    depth,
    speed,
    undrained_shear_strength,
    clay_coefficient,
    rate_factor_per_log_cycle,
    reference_velocity,
    vertical_force_ratio,
    lateral_resistance_ratio,
):
    """Undrained clay share law: ``(static, rate, vertical, lateral_coefficient)`` [N]."""
    if depth <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    static = clay_coefficient * undrained_shear_strength * depth**2
    ratio = max(speed, reference_velocity) / reference_velocity
    rate = static * rate_factor_per_log_cycle * math.log10(ratio)
    forward = static + rate
    return static, rate, vertical_force_ratio * forward, lateral_resistance_ratio * static


@compiled
def geometric_depth_table_row(
    values, first_depth, log_first, log_step, small_depth_exponent, depth, out
):
    r"""Row of a depth table geometric in depth, interpolated linearly in :math:`\ln D`.

    ``values`` (n, k): forces divided by :math:`D^2` in the first k - 2 columns, then the
    centre of pressure (x, z) [m]. Below the first depth the forces follow the power law
    :math:`D^p` of the first interval (``small_depth_exponent`` p); above the last they are
    held. Writes the forces [N] (multiplied back by :math:`D^2`) and the centre of pressure
    into ``out`` (k,).
    """
    position = (math.log(depth) - log_first) / log_step
    last = values.shape[0] - 1
    columns = values.shape[1]
    force_count = columns - 2
    if position >= last:
        for column in range(columns):
            out[column] = values[last, column]
    elif position >= 0.0:
        index = int(position)
        fraction = position - index
        for column in range(columns):
            out[column] = (
                values[index, column] * (1.0 - fraction) + values[index + 1, column] * fraction
            )
    else:
        factor = (depth / first_depth) ** (small_depth_exponent - 2.0)
        for column in range(columns):
            out[column] = values[0, column] * factor if column < force_count else values[0, column]
    square = depth * depth
    for column in range(force_count):
        out[column] *= square
