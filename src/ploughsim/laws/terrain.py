r"""Compiled seabed height fields: planes, sandwave trains, steps, ridges and troughs,
summed, with their gradient.

A terrain is encoded as a float table, one row per component, column 0 its kind:

* :data:`PLANE`: ``tan(alpha_x), tan(alpha_y)``, :math:`h = x\tan\alpha_x + y\tan\alpha_y`
  (:class:`ploughsim.terrain.planes.Plane`);
* :data:`SANDWAVE`: the train's direction ``cos, sin`` and its eight precomputed constants,
  then ``bounded, has_start, start, has_end, end, taper``: the phase-warped cosine of
  :class:`ploughsim.terrain.sandwaves.SandwaveTrain` (equations and field ranges there),
  with its half-cosine window :math:`w = (1 - \cos\pi t)/2` at bounded ends;
* :data:`STEP`: ``cos, sin, position, height, width``, the smooth step
  :math:`h = \tfrac H2 (1 + \sin(\pi (s - p)/w))` over the ramp
  (:class:`ploughsim.terrain.features.Step`);
* :data:`BUMP`: ``cos, sin, position, signed height, width``, the :math:`\cos^2` ridge
  (H > 0) or trough (H < 0) :math:`h = \tfrac H2 (1 + \cos(2\pi (s - p)/w))` over its
  width (:class:`ploughsim.terrain.features.Ridge`, ``Trough``).

Each function returns ``(h, h_x, h_y)`` [m, -, -]; the unit upward normal is
:math:`(-h_x, -h_y, 1)/\sqrt{1 + h_x^2 + h_y^2}`. Components without an encoding (gridded
bathymetry) are evaluated by their Python classes.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.laws.compiled import compiled, compiled_inline

PLANE = 0.0
SANDWAVE = 1.0
STEP = 2.0
BUMP = 3.0
#: Columns of a terrain table row.
ROW_WIDTH = 18

_PI = math.pi


def plane_row(tangent_x: float, tangent_y: float) -> np.ndarray:
    """Table row of a plane with slope tangents along x and y [-]."""
    row = np.zeros(ROW_WIDTH)
    row[0], row[1], row[2] = PLANE, tangent_x, tangent_y
    return row


def sandwave_row(
    direction: tuple[float, float],
    constants: tuple[float, ...],
    start: float | None,
    end: float | None,
    taper: float,
) -> np.ndarray:
    """Table row of a sandwave train (the constants of ``SandwaveTrain._constants``)."""
    row = np.zeros(ROW_WIDTH)
    row[0], row[1], row[2] = SANDWAVE, direction[0], direction[1]
    row[3:11] = constants
    row[11] = 1.0 if (start is not None or end is not None) else 0.0
    row[12], row[13] = (1.0, start) if start is not None else (0.0, 0.0)
    row[14], row[15] = (1.0, end) if end is not None else (0.0, 0.0)
    row[16] = taper
    return row


def feature_row(kind: float, direction: tuple[float, float], position, height, width):
    """Table row of a step (:data:`STEP`) or a ridge or trough (:data:`BUMP`)."""
    row = np.zeros(ROW_WIDTH)
    row[0], row[1], row[2] = kind, direction[0], direction[1]
    row[3], row[4], row[5] = position, height, width
    return row


# The components read their table row once into floats and evaluate with plain floats: an
# array crossing a compiled call costs two atomic reference counts, as much as the
# arithmetic in the engine's load kernel. The row functions are the same on one row.


@compiled
def feature_along(row, s):
    """Height and slope ``(h, dh/ds)`` of a step or a bump at distance ``s`` [m]."""
    return _feature(row[0], row[3], row[4], row[5], s)


@compiled_inline
def _feature(kind, position, height, width, s):
    offset = (s - position) / width
    if kind == STEP:
        if offset <= -0.5:
            return 0.0, 0.0
        if offset >= 0.5:
            return height, 0.0
        angle = _PI * offset
        return 0.5 * height * (1.0 + math.sin(angle)), 0.5 * _PI * height / width * math.cos(angle)
    if offset <= -0.5 or offset >= 0.5:
        return 0.0, 0.0
    angle = 2.0 * _PI * offset
    return 0.5 * height * (1.0 + math.cos(angle)), -_PI * height / width * math.sin(angle)


@compiled
def sandwave_window(row, s):
    """Half-cosine fade ``(w, dw/ds)`` of a bounded train at distance ``s`` [m]."""
    return _window(row[12], row[13], row[14], row[15], row[16], s)


@compiled_inline
def _window(has_start, start, has_end, end, taper, s):
    weight, weight_slope = 1.0, 0.0
    if has_start > 0.0:
        into = s - start
        if into <= 0.0:
            return 0.0, 0.0
        if into < taper:
            angle = _PI * into / taper
            weight = 0.5 * (1.0 - math.cos(angle))
            weight_slope = 0.5 * _PI / taper * math.sin(angle)
    if has_end > 0.0:
        before = end - s
        if before <= 0.0:
            return 0.0, 0.0
        if before < taper:
            angle = _PI * before / taper
            fade = 0.5 * (1.0 - math.cos(angle))
            fade_slope = -0.5 * _PI / taper * math.sin(angle)
            weight, weight_slope = weight * fade, weight_slope * fade + weight * fade_slope
    return weight, weight_slope


@compiled
def sandwave_along(row, s):
    """Height and slope ``(h, dh/ds)`` of a sandwave train at distance ``s`` along it."""
    return _sandwave(row.reshape((1, row.shape[0])), 0, s)


@compiled_inline
def _sandwave(table, index, s):
    inverse_wavelength, phase_fraction = table[index, 3], table[index, 4]
    lee, half = table[index, 5], table[index, 6]
    lee_rate, stoss_rate = table[index, 7], table[index, 8]
    lee_slope, stoss_slope = table[index, 9], table[index, 10]
    u = (s * inverse_wavelength + phase_fraction) % 1.0
    if u < lee:
        angle = u * lee_rate
        slope_factor = lee_slope
    else:
        angle = _PI + (u - lee) * stoss_rate
        slope_factor = stoss_slope
    value = half * math.cos(angle)
    slope = -slope_factor * math.sin(angle)
    if table[index, 11] == 0.0:
        return value, slope
    weight, weight_slope = _window(
        table[index, 12], table[index, 13], table[index, 14], table[index, 15],
        table[index, 16], s,
    )  # fmt: skip
    return weight * value, weight_slope * value + weight * slope


@compiled
def component_point(row, x, y):
    """``(h, h_x, h_y)`` of one encoded component at world (x, y) [m]."""
    return _component(row.reshape((1, row.shape[0])), 0, x, y)


@compiled_inline
def _component(table, index, x, y):
    kind = table[index, 0]
    if kind == PLANE:
        return x * table[index, 1] + y * table[index, 2], table[index, 1], table[index, 2]
    cosine, sine = table[index, 1], table[index, 2]
    if kind == SANDWAVE:
        value, slope = _sandwave(table, index, x * cosine + y * sine)
    else:
        value, slope = _feature(
            kind, table[index, 3], table[index, 4], table[index, 5], x * cosine + y * sine
        )
    return value, slope * cosine, slope * sine


@compiled_inline
def terrain_point(table, x, y):
    """``(h, h_x, h_y)`` of the sum of the encoded components at world (x, y) [m]."""
    height = slope_x = slope_y = 0.0
    for index in range(table.shape[0]):
        value, along, across = _component(table, index, x, y)
        height += value
        slope_x += along
        slope_y += across
    return height, slope_x, slope_y


@compiled
def terrain_points(table, xs, ys, heights, slopes_x, slopes_y):
    """:func:`terrain_point` at every (xs[i], ys[i]), written into the output arrays."""
    for index in range(xs.shape[0]):
        heights[index], slopes_x[index], slopes_y[index] = terrain_point(
            table, xs[index], ys[index]
        )
