r"""Isolated straight bed features: a step, a ridge and a trough.

Each varies along :math:`s = x\cos\theta + y\sin\theta` only (:math:`\theta` =
``heading``, the angle of the feature's edge or crest line from the y axis,
counter-clockwise seen from above, as for sandwave crests; 0 = across the route). Each has
compact support of the given ``width`` centred on ``position`` (a distance along s) and
is :math:`C^1`: height and slope are continuous, the curvature jumps at the ends.

* :class:`Step`, a cosine ramp of height :math:`H` (negative: a step down),

  .. math:: h = \frac{H}{2}\left(1 + \sin\frac{\pi (s - p)}{w}\right),
            \quad |s - p| \le \frac{w}{2},

  0 before and :math:`H` after; steepest slope :math:`\pi H/(2w)` at :math:`s = p`.
* :class:`Ridge`, a :math:`\cos^2` bump of height :math:`H` and base width :math:`w`,

  .. math:: h = H\cos^2\frac{\pi (s - p)}{w} = \frac{H}{2}\left(1 + \cos\frac{2\pi(s-p)}{w}
            \right), \quad |s - p| \le \frac{w}{2},

  0 outside; steepest slope :math:`\pi H/w` at :math:`s = p \pm w/4`.
* :class:`Trough`, the same bump downwards, :math:`h = -D\cos^2(\pi (s - p)/w)`, with
  ``trough_depth`` :math:`D` below the surrounding bed (positive).

The fields are named ``step_height``, ``ridge_height`` and ``trough_depth`` rather than
``height`` because ``height(x, y)`` is the method of every height field.

These model the test cases of docs/references.md#plough-kinematics (the step response and its
:math:`D_0 - 0.63H` / :math:`D_0 + 0.37H` depth excursions) with a finite width so that
the skid contact sees a continuous normal; a ``width`` small against the plough length
approaches the ideal step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ploughsim.laws.terrain import BUMP, STEP, feature_along, feature_row
from ploughsim.terrain.base import Directional, HeightField, direction, finite, require

_PI = math.pi


def _check(position: float, height: float, width: float, heading: float, name: str) -> None:
    require(finite(position), f"position must be finite, got {position!r} m")
    require(finite(height), f"{name} must be finite, got {height!r} m")
    require(finite(width) and width > 0.0, f"width must be greater than 0 m, got {width!r} m")
    require(finite(heading), f"heading must be finite, got {heading!r} rad")


@dataclass(frozen=True)
class Step(Directional, HeightField):
    r"""Smooth step of ``step_height`` over ``width`` centred at ``position`` along s.

    Parameters
    ----------
    position : float
        :math:`p`, distance along s of the middle of the ramp [m].
    step_height : float
        :math:`H`, rise of the bed across the step [m]; negative for a step down.
    width : float
        :math:`w`, horizontal length of the ramp [m], > 0.
    heading : float
        :math:`\theta`, angle of the step edge from the y axis [rad]; 0 = across the route.
    """

    position: float
    step_height: float
    width: float
    heading: float = 0.0
    _direction: tuple[float, float] = field(init=False, repr=False, compare=False)
    _row: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _check(self.position, self.step_height, self.width, self.heading, "step_height")
        object.__setattr__(self, "_direction", direction(self.heading))
        row = feature_row(STEP, self._direction, self.position, self.step_height, self.width)
        object.__setattr__(self, "_row", row)

    def encoded(self) -> np.ndarray:
        return self._row

    @property
    def maximum_slope(self) -> float:
        r"""Steepest gradient, :math:`\pi |H|/(2w)` [-]."""
        return _PI * abs(self.step_height) / (2.0 * self.width)

    @property
    def length_scale(self) -> float:
        return self.width

    def _along(self, s: float) -> tuple[float, float]:
        return feature_along(self._row, s)

    def _along_array(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        offset = np.clip((s - self.position) / self.width, -0.5, 0.5)
        angle = _PI * offset
        inside = np.abs(offset) < 0.5
        value = 0.5 * self.step_height * (1.0 + np.sin(angle))
        slope = np.where(inside, 0.5 * _PI * self.step_height / self.width * np.cos(angle), 0.0)
        return value, slope


class _Bump(Directional):
    """The cos^2 profile shared by :class:`Ridge` and :class:`Trough` (signed height)."""

    __slots__ = ()

    @property
    def maximum_slope(self) -> float:
        r"""Steepest gradient, :math:`\pi |H|/w` [-]."""
        return _PI * abs(self._signed_height) / self.width  # type: ignore[attr-defined]

    @property
    def length_scale(self) -> float:
        return 0.5 * self.width  # type: ignore[attr-defined]

    def _along(self, s: float) -> tuple[float, float]:
        return feature_along(self._row, s)  # type: ignore[attr-defined]

    def encoded(self) -> np.ndarray:
        return self._row  # type: ignore[attr-defined]

    def _along_array(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        width = self.width  # type: ignore[attr-defined]
        offset = np.clip((s - self.position) / width, -0.5, 0.5)  # type: ignore[attr-defined]
        angle = 2.0 * _PI * offset
        height = self._signed_height  # type: ignore[attr-defined]
        inside = np.abs(offset) < 0.5
        value = np.where(inside, 0.5 * height * (1.0 + np.cos(angle)), 0.0)
        slope = np.where(inside, -_PI * height / width * np.sin(angle), 0.0)
        return value, slope


@dataclass(frozen=True)
class Ridge(_Bump, HeightField):
    r"""A :math:`\cos^2` ridge of ``ridge_height`` and base ``width`` at ``position``.

    Parameters
    ----------
    position : float
        :math:`p`, distance along s of the crest [m].
    ridge_height : float
        :math:`H`, height of the crest above the surrounding bed [m].
    width : float
        :math:`w`, base width, where the ridge meets the bed [m], > 0.
    heading : float
        :math:`\theta`, angle of the crest line from the y axis [rad]; 0 = across the route.
    """

    position: float
    ridge_height: float
    width: float
    heading: float = 0.0
    _direction: tuple[float, float] = field(init=False, repr=False, compare=False)
    _signed_height: float = field(init=False, repr=False, compare=False)
    _row: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _check(self.position, self.ridge_height, self.width, self.heading, "ridge_height")
        object.__setattr__(self, "_direction", direction(self.heading))
        object.__setattr__(self, "_signed_height", self.ridge_height)
        row = feature_row(BUMP, self._direction, self.position, self.ridge_height, self.width)
        object.__setattr__(self, "_row", row)


@dataclass(frozen=True)
class Trough(_Bump, HeightField):
    r"""A :math:`\cos^2` trough of ``trough_depth`` and top ``width`` at ``position``.

    :math:`h = -D\cos^2(\pi (s - p)/w)` for :math:`|s - p| \le w/2`, 0 outside.

    Parameters
    ----------
    position : float
        :math:`p`, distance along s of the deepest line [m].
    trough_depth : float
        :math:`D`, depth below the surrounding bed [m], positive for a hollow.
    width : float
        :math:`w`, top width, where the trough meets the bed [m], > 0.
    heading : float
        :math:`\theta`, angle of the trough axis from the y axis [rad]; 0 = across the route.
    """

    position: float
    trough_depth: float
    width: float
    heading: float = 0.0
    _direction: tuple[float, float] = field(init=False, repr=False, compare=False)
    _signed_height: float = field(init=False, repr=False, compare=False)
    _row: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _check(self.position, self.trough_depth, self.width, self.heading, "trough_depth")
        object.__setattr__(self, "_direction", direction(self.heading))
        object.__setattr__(self, "_signed_height", -self.trough_depth)
        row = feature_row(BUMP, self._direction, self.position, -self.trough_depth, self.width)
        object.__setattr__(self, "_row", row)
