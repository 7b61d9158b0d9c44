r"""Plane seabed: a uniform slope along and across the route."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ploughsim.laws.terrain import component_point, plane_row
from ploughsim.terrain.base import HeightField, finite, require


@dataclass(frozen=True)
class Plane(HeightField):
    r"""Plane bed :math:`h(x, y) = x \tan\alpha_x + y \tan\alpha_y` [m].

    Parameters
    ----------
    longitudinal_slope : float
        :math:`\alpha_x`, rise of the bed along +x (the route) [rad], in (-90 deg, 90 deg).
    transverse_slope : float
        :math:`\alpha_y`, rise of the bed along +y (to port) [rad], in (-90 deg, 90 deg).

    Notes
    -----
    The gradient is constant, :math:`(\tan\alpha_x, \tan\alpha_y)`; the steepest slope
    is :math:`\arctan\sqrt{\tan^2\alpha_x + \tan^2\alpha_y}`, a little more than either
    angle when both are non-zero. The plane passes through the origin: ``water_depth``
    of the terrain is the depth there.
    """

    longitudinal_slope: float = 0.0
    transverse_slope: float = 0.0
    _tangents: tuple[float, float] = field(init=False, repr=False, compare=False)
    _row: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("longitudinal_slope", "transverse_slope"):
            value = getattr(self, name)
            require(
                finite(value) and abs(value) < 0.5 * math.pi,
                f"{name} must be finite and within +/-90 deg, got {value!r} rad",
            )
        # tan once here: the plane is evaluated at every contact in every Newton iteration
        tangents = (math.tan(self.longitudinal_slope), math.tan(self.transverse_slope))
        object.__setattr__(self, "_tangents", tangents)
        object.__setattr__(self, "_row", plane_row(*tangents))

    def encoded(self) -> np.ndarray:
        return self._row

    def _scalar(self, x: float, y: float) -> tuple[float, float, float]:
        return component_point(self._row, x, y)

    def _array(self, x, y):
        along, across = self._tangents
        return x * along + y * across, np.full_like(x, along), np.full_like(y, across)
