r"""Base of every seabed height field :math:`z = h(x, y)` and its analytic gradient.

Frames: world x along the nominal tow direction, y to port, z up [m]. A height field
returns the bed elevation :math:`h` and its gradient :math:`(\partial h/\partial x,
\partial h/\partial y)`; the unit upward normal follows from the gradient,

.. math::

    \hat n = \frac{(-h_x,\ -h_y,\ 1)}{\sqrt{1 + h_x^2 + h_y^2}} .

Every method takes Python floats (the fast path: plain :mod:`math`, floats returned) or
numpy arrays (vectorised, broadcast together). The fast path matters: the multibody solver
asks for the height and normal at every contact point in every Newton iteration, about
:math:`10^5` times per simulated second.

A subclass implements two methods returning ``(h, h_x, h_y)`` together, because height and
gradient share their expensive terms (one ``cos`` and one ``sin`` per sandwave train):

* ``_scalar(x, y)`` for floats, with :mod:`math` only;
* ``_array(x, y)`` for float arrays of one broadcast shape, with numpy.
"""

from __future__ import annotations

import math

import numpy as np

# np.float64 is a subclass of float, so numpy scalars taken from an array also take the
# fast path; other numpy scalars (float32, integers) take the array path.
_SCALAR_TYPES = (float, int)


class HeightField:
    """A seabed height field with an analytic gradient (subclasses supply the terms)."""

    __slots__ = ()

    # -- to implement --------------------------------------------------------------------
    def _scalar(self, x: float, y: float) -> tuple[float, float, float]:
        """Return ``(h, h_x, h_y)`` at one point, floats in and out [m], [-], [-]."""
        raise NotImplementedError

    def _array(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(h, h_x, h_y)`` for float arrays of one shape [m], [-], [-]."""
        raise NotImplementedError

    def encoded(self) -> np.ndarray | None:
        """This field as a row of a compiled terrain table (:mod:`ploughsim.laws.terrain`),
        or None when it has no compiled form (the laws then take its heights and normals)."""
        return None

    @property
    def length_scale(self) -> float:
        """Shortest horizontal distance over which the slope changes appreciably [m].

        Used to choose the sampling step of :meth:`CompositeTerrain.maximum_slope`;
        infinite for a plane.
        """
        return math.inf

    # -- public interface ----------------------------------------------------------------
    def evaluate(self, x, y):
        """Height and gradient together, ``(h, h_x, h_y)`` [m], [-], [-].

        Parameters
        ----------
        x, y : float or array_like
            Horizontal position in the world frame [m]; arrays are broadcast together.
        """
        if type(x) is float and type(y) is float:
            return self._scalar(x, y)
        if isinstance(x, _SCALAR_TYPES) and isinstance(y, _SCALAR_TYPES):
            return self._scalar(float(x), float(y))
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return self._array(x, y)

    def height(self, x, y):
        """Bed elevation :math:`h(x, y)` [m] (float for float input, else an array)."""
        if type(x) is float and type(y) is float:  # the solver's case, one call less
            return self._scalar(x, y)[0]
        return self.evaluate(x, y)[0]

    def gradient(self, x, y):
        r"""Gradient :math:`(\partial h/\partial x, \partial h/\partial y)` [-] as a pair."""
        _, slope_x, slope_y = self.evaluate(x, y)
        return slope_x, slope_y

    def normal(self, x, y) -> np.ndarray:
        r"""Unit upward normal :math:`(-h_x, -h_y, 1)/\sqrt{1 + h_x^2 + h_y^2}` [-].

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)`` for scalar input, ``(..., 3)`` for arrays of shape ``(...)``.
        """
        if type(x) is float and type(y) is float:
            _, slope_x, slope_y = self._scalar(x, y)
        else:
            _, slope_x, slope_y = self.evaluate(x, y)
        if isinstance(slope_x, float):
            scale = 1.0 / math.sqrt(1.0 + slope_x * slope_x + slope_y * slope_y)
            return np.array((-slope_x * scale, -slope_y * scale, scale))
        scale = 1.0 / np.sqrt(1.0 + slope_x * slope_x + slope_y * slope_y)
        return np.stack((-slope_x * scale, -slope_y * scale, scale), axis=-1)


class Directional:
    r"""Mixin for fields that vary along one horizontal direction only.

    The field depends on :math:`s = x\cos\theta + y\sin\theta`, the distance along the
    unit vector :math:`(\cos\theta, \sin\theta)`. Its lines of constant height (crests,
    edges) run along :math:`(-\sin\theta, \cos\theta)`, i.e. at angle :math:`\theta` from
    the y axis, counter-clockwise seen from above (towards -x for :math:`\theta > 0`).
    :math:`\theta = 0`: the lines lie across the route (along y), so a plough towed along
    +x crosses them head-on. The subclass supplies :math:`f(s)` and :math:`f'(s)`.
    """

    __slots__ = ()

    def _along(self, s: float) -> tuple[float, float]:
        raise NotImplementedError

    def _along_array(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def _scalar(self, x: float, y: float) -> tuple[float, float, float]:
        cosine, sine = self._direction  # type: ignore[attr-defined]
        value, slope = self._along(x * cosine + y * sine)
        return value, slope * cosine, slope * sine

    def _array(self, x, y):
        cosine, sine = self._direction  # type: ignore[attr-defined]
        value, slope = self._along_array(x * cosine + y * sine)
        return value, slope * cosine, slope * sine


def direction(heading: float) -> tuple[float, float]:
    """``(cos, sin)`` of a heading [rad], computed once when a field is made."""
    return math.cos(heading), math.sin(heading)


def require(condition: bool, message: str) -> None:
    """Raise :class:`ValueError` with ``message`` unless ``condition`` holds."""
    if not condition:
        raise ValueError(message)


def finite(value: float) -> bool:
    """True for a finite real number."""
    return math.isfinite(value)
