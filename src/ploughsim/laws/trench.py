r"""Compiled floor of the cut trench: the share tip's recorded path, tilted across.

Stations :math:`(x_i, z_i, y_i, s_i)` (tip x, floor elevation, tip y and the bed's cross
slope where it was cut), increasing in x. Under a point (x, y) the floor is

.. math:: z_f = z(x) + s(x)\,(y - y_c(x))

with z, s and :math:`y_c` interpolated linearly between the stations bracketing x; behind
the first station the floor continues at the slope ``slope`` from it (the steady state's
floor), ahead of the last it is held level (not yet cut). See
:class:`ploughsim.model.trench.TrenchProfile`, which calls it, for the physics.
"""

from __future__ import annotations

from ploughsim.laws.compiled import compiled_inline


@compiled_inline
def _between(column, index, weight):
    if weight == 0.0:
        return column[index]
    return column[index] + weight * (column[index + 1] - column[index])


@compiled_inline
def trench_floor_law(xs, zs, ys, cross_slopes, count, slope, x, y, across):
    """Floor elevation [m] under world (x, y) [m]; ``across`` False: on the tip's line."""
    last = count - 1
    if x < xs[0]:
        height = zs[0] + slope * (x - xs[0])
        index, weight = 0, 0.0
    else:
        # the last station at or behind x (bisection: xs[low] <= x < xs[high])
        low, high = 0, count
        while high - low > 1:
            middle = (low + high) // 2
            if xs[middle] <= x:
                low = middle
            else:
                high = middle
        index = low
        weight = 0.0
        if index < last:
            weight = (x - xs[index]) / (xs[index + 1] - xs[index])
        height = _between(zs, index, weight)
    if not across:
        return height
    centre = _between(ys, index, weight)
    cross = _between(cross_slopes, index, weight)
    return height + cross * (y - centre)
