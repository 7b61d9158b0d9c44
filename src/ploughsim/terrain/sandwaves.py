r"""Sandwave trains: periodic, asymmetric bedforms with straight parallel crests.

Shape
-----
Along the wave direction :math:`s = x\cos\theta + y\sin\theta` (:math:`\theta` =
``crest_heading``, see below) the bed is a phase-warped cosine of crest-to-trough height
:math:`H` and wavelength :math:`\lambda`:

.. math::

    u = \operatorname{frac}\!\left(\frac{s}{\lambda} + \frac{\varphi}{2\pi}\right),\qquad
    \psi(u) = \begin{cases} \dfrac{u}{1-a} & 0 \le u < 1-a \quad\text{(lee)}\\[1ex]
    1 + \dfrac{u-(1-a)}{a} & 1-a \le u < 1 \quad\text{(stoss)}\end{cases},\qquad
    h = \frac{H}{2}\cos(\pi\psi) ,

with :math:`\varphi` the ``phase`` and :math:`a` the ``asymmetry``. A crest lies at
:math:`u = 0` (:math:`s = -\varphi\lambda/2\pi`). Going along +s the bed falls over
:math:`(1-a)\lambda` (the lee side) to a trough, then rises over :math:`a\lambda` (the stoss
side) to the next crest: the current that built the waves runs towards +s, and the waves
migrate that way. For a plough towed against that current give :math:`1 - a`.

* :math:`a = 1/2` gives :math:`\psi = 2u` and so the cosine
  :math:`h = (H/2)\cos(2\pi s/\lambda + \varphi)`.
* Height and slope are continuous: :math:`\psi` has a kink only at the crest and the
  trough, where :math:`\sin\pi\psi = 0` and so the slope is zero on both sides. The
  curvature jumps there (the profile is :math:`C^1`, not :math:`C^2`).
* Slope :math:`dh/ds = -(\pi H/2)\,\psi'(u)\sin(\pi\psi)/\lambda`, largest at mid-flank:
  stoss :math:`\pi H/(2a\lambda)`, lee :math:`\pi H/(2(1-a)\lambda)`.
* Cost: one ``cos`` and one ``sin`` per evaluation (height and gradient together), plus
  one of each inside a taper.

Heading convention
------------------
``crest_heading`` :math:`\theta` is the angle of the crest lines from the y axis,
counter-clockwise seen from above (z up). The crests run along
:math:`(-\sin\theta, \cos\theta)` and the waves along :math:`(\cos\theta, \sin\theta)`.
:math:`\theta = 0`: crests across the route, a plough towed along +x crosses them head-on;
:math:`\theta = \pm 90` deg: crests along the route.

Start and end
-------------
``start`` and ``end`` are distances along s. Over a ``taper`` length after ``start`` and
before ``end`` the train is multiplied by a half-cosine window
:math:`w = (1 - \cos(\pi t))/2` (:math:`t` from 0 to 1 into the train), which has zero
slope at both ends, so the bed stays :math:`C^1` where the train begins on a flat bed
(the train's mean level is zero, as is the bed outside it).

Field values (docs/references.md#bedforms): North Sea sand waves 30-500 m long and 3-15 m high
(about 300 m and up to 10 m typical), lee slopes about 10 deg; megaripples 1-10 m long and
0.1-2 m high. The critical range for a 22 m plough is :math:`\lambda` of about 1 to 5
plough lengths (docs/references.md#plough-kinematics).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ploughsim.laws.terrain import component_point, sandwave_along, sandwave_row, sandwave_window
from ploughsim.terrain.base import Directional, HeightField, direction, finite, require

_PI = math.pi
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class SandwaveTrain(Directional, HeightField):
    r"""A train of sandwaves (see the module notes for the shape and conventions).

    Parameters
    ----------
    wavelength : float
        :math:`\lambda`, crest-to-crest distance [m], > 0.
    wave_height : float
        :math:`H`, crest-to-trough height [m], >= 0. (Not ``height``: that is the
        method :meth:`~HeightField.height` of every height field.)
    asymmetry : float
        :math:`a`, fraction of the wavelength taken by the stoss (rising along +s) side
        [-], in (0, 1); 0.5 is symmetric, natural sandwaves have a > 0.5 (gentle stoss,
        steep lee).
    crest_heading : float
        :math:`\theta`, angle of the crests from the y axis, counter-clockwise [rad];
        0 = crests across the route.
    phase : float
        :math:`\varphi` [rad]; 0 puts a crest at s = 0.
    start, end : float or None
        Distances along s where the train begins and ends [m]; ``None`` = unbounded.
    taper : float or None
        Length of the half-cosine fade-in after ``start`` and fade-out before ``end``
        [m], > 0; ``None`` = one wavelength.
    """

    wavelength: float
    wave_height: float
    asymmetry: float = 0.5
    crest_heading: float = 0.0
    phase: float = 0.0
    start: float | None = None
    end: float | None = None
    taper: float | None = None
    _direction: tuple[float, float] = field(init=False, repr=False, compare=False)
    _constants: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _bounded: bool = field(init=False, repr=False, compare=False)
    _row: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        require(
            finite(self.wavelength) and self.wavelength > 0.0,
            f"wavelength must be greater than 0 m, got {self.wavelength!r} m",
        )
        require(
            finite(self.wave_height) and self.wave_height >= 0.0,
            f"wave_height must be at least 0 m, got {self.wave_height!r} m",
        )
        require(
            finite(self.asymmetry) and 0.0 < self.asymmetry < 1.0,
            f"asymmetry must be between 0 and 1 (exclusive), got {self.asymmetry!r}",
        )
        require(finite(self.crest_heading), "crest_heading must be finite")
        require(finite(self.phase), "phase must be finite")
        for name in ("start", "end"):
            value = getattr(self, name)
            require(value is None or finite(value), f"{name} must be finite or None")
        if self.start is not None and self.end is not None:
            require(
                self.end > self.start,
                f"end ({self.end:g} m) must be greater than start ({self.start:g} m)",
            )
        require(
            self.taper is None or (finite(self.taper) and self.taper > 0.0),
            f"taper must be greater than 0 m, got {self.taper!r} m",
        )
        object.__setattr__(self, "_direction", direction(self.crest_heading))
        object.__setattr__(self, "_bounded", self.start is not None or self.end is not None)
        lee = 1.0 - self.asymmetry
        half = 0.5 * self.wave_height
        inverse_wavelength = 1.0 / self.wavelength
        # Angles pi*psi per unit of u on each side, and the slope factors
        # (H/2) * d(pi psi)/ds, so that the fast path does no divisions.
        lee_rate = _PI / lee
        stoss_rate = _PI / self.asymmetry
        constants = (
            inverse_wavelength,
            self.phase / _TWO_PI,
            lee,
            half,
            lee_rate,
            stoss_rate,
            half * lee_rate * inverse_wavelength,
            half * stoss_rate * inverse_wavelength,
        )
        object.__setattr__(self, "_constants", constants)
        row = sandwave_row(self._direction, constants, self.start, self.end, self.taper_length)
        object.__setattr__(self, "_row", row)

    def encoded(self) -> np.ndarray:
        return self._row

    @property
    def taper_length(self) -> float:
        """Taper length in use [m]: ``taper``, else one wavelength."""
        return self.wavelength if self.taper is None else self.taper

    @property
    def maximum_stoss_slope(self) -> float:
        r"""Steepest gradient of the stoss side, :math:`\pi H/(2a\lambda)` [-] (a tangent)."""
        return _PI * self.wave_height / (2.0 * self.asymmetry * self.wavelength)

    @property
    def maximum_lee_slope(self) -> float:
        r"""Steepest gradient of the lee side, :math:`\pi H/(2(1-a)\lambda)` [-]."""
        return _PI * self.wave_height / (2.0 * (1.0 - self.asymmetry) * self.wavelength)

    @property
    def length_scale(self) -> float:
        shortest_side = min(self.asymmetry, 1.0 - self.asymmetry) * self.wavelength
        return min(shortest_side, self.taper_length) if self._bounded else shortest_side

    # -- profile along s -----------------------------------------------------------------
    def _scalar(self, x: float, y: float) -> tuple[float, float, float]:
        return component_point(self._row, x, y)

    def _along(self, s: float) -> tuple[float, float]:
        return sandwave_along(self._row, s)

    def _window(self, s: float) -> tuple[float, float]:
        """Half-cosine fade ``(w, dw/ds)``: 0 outside [start, end], 1 well inside."""
        return sandwave_window(self._row, s)

    def _along_array(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        (
            inverse_wavelength,
            phase_fraction,
            lee,
            half,
            lee_rate,
            stoss_rate,
            lee_slope,
            stoss_slope,
        ) = self._constants
        u = np.mod(s * inverse_wavelength + phase_fraction, 1.0)
        on_lee = u < lee
        angle = np.where(on_lee, u * lee_rate, _PI + (u - lee) * stoss_rate)
        value = half * np.cos(angle)
        slope = -np.where(on_lee, lee_slope, stoss_slope) * np.sin(angle)
        if not self._bounded:
            return value, slope
        weight, weight_slope = self._window_array(s)
        return weight * value, weight_slope * value + weight * slope

    def _window_array(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        taper = self.taper_length
        weight = np.ones_like(s)
        weight_slope = np.zeros_like(s)
        if self.start is not None:
            fraction = np.clip((s - self.start) / taper, 0.0, 1.0)
            weight = 0.5 * (1.0 - np.cos(_PI * fraction))
            weight_slope = np.where(
                (fraction > 0.0) & (fraction < 1.0),
                0.5 * _PI / taper * np.sin(_PI * fraction),
                0.0,
            )
        if self.end is not None:
            fraction = np.clip((self.end - s) / taper, 0.0, 1.0)
            fade = 0.5 * (1.0 - np.cos(_PI * fraction))
            fade_slope = np.where(
                (fraction > 0.0) & (fraction < 1.0),
                -0.5 * _PI / taper * np.sin(_PI * fraction),
                0.0,
            )
            weight, weight_slope = weight * fade, weight_slope * fade + weight * fade_slope
        return weight, weight_slope
