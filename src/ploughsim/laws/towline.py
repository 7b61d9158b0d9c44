r"""Compiled towline laws: the straight elastic (Kelvin-Voigt, tension-only) line and the
piecewise-cubic table of a quasi-static catenary.

Elastic line (:class:`ploughsim.model.towline.ElasticTowline`, which calls it), with chord
:math:`\mathbf d` from bridle to vessel, stretch :math:`\delta = |\mathbf d| - L_0` and
stretch rate :math:`\dot\delta = \mathbf d\cdot(\mathbf v_v - \mathbf v_b)/|\mathbf d| -
\dot L_0`:

.. math:: T = \max(0,\ (EA/L_0)\,\delta + c\,\dot\delta)\ \text{if}\ \delta > 0,
          \qquad T = 0\ \text{otherwise.}

Catenary table (:class:`ploughsim.model.towline.TabulatedCatenary`): the PCHIP pieces
merged into one piecewise cubic, evaluated as :math:`\sum_k c_{3-k,i}\,(x - x_i)^k` on the
interval :math:`x_i \le x < x_{i+1}` (the last interval closed), as scipy's ``PPoly`` does.
Units: SI (m, m/s, N).
"""

from __future__ import annotations

import math

from ploughsim.laws.compiled import compiled


@compiled
def elastic_tension_law(
    dx, dy, dz, closing_x, closing_y, closing_z, stiffness, unstretched_length, damping, payout
):
    """``(tension, distance, stretch_rate)`` of a straight elastic line [N, m, m/s].

    ``d`` is the chord from bridle to vessel [m], ``closing`` the vessel's velocity less the
    bridle's [m/s], ``stiffness`` EA/L0 [N/m], ``damping`` c [N s/m], ``payout`` the winch's
    rate dL0/dt [m/s].
    """
    distance = math.sqrt(dx * dx + dy * dy + dz * dz)
    stretch = distance - unstretched_length
    # damping acts only on a taut line: a slack line that is closing up carries nothing
    if stretch <= 0.0:
        return 0.0, distance, 0.0
    # paying out slackens the line as much as the ends closing up would
    rate = (dx * closing_x + dy * closing_y + dz * closing_z) / distance - payout
    return max(0.0, stiffness * stretch + damping * rate), distance, rate


@compiled
def piecewise_cubic(breaks, coefficients, x, out):
    """Evaluate a piecewise cubic with ``coefficients`` (4, intervals, columns) at ``x``.

    ``breaks`` (intervals + 1,) increasing [m]; ``x`` outside them uses the end interval.
    Writes the ``columns`` values into ``out``.
    """
    intervals = breaks.shape[0] - 1
    low, high = 0, intervals
    # bisection: the interval i with breaks[i] <= x < breaks[i + 1]
    while high - low > 1:
        middle = (low + high) // 2
        if x >= breaks[middle]:
            low = middle
        else:
            high = middle
    local = x - breaks[low]
    order = coefficients.shape[0]
    for column in range(coefficients.shape[2]):
        value = 0.0
        power = 1.0
        for degree in range(order):
            value += coefficients[order - degree - 1, low, column] * power
            power *= local
        out[column] = value
