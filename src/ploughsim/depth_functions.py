r"""Properties as functions of depth below the seabed: constant, linear, tabulated, scaled
and blended.

Plain one-dimensional functions with no physics in them: the soil profile
(:mod:`ploughsim.soil.profile`) carries them per layer, and the deck checks their ranges
with them (:mod:`ploughsim.deck.soil_profile_schema`) without importing soil code.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


def require_finite(number: float, name: str) -> None:
    if not isinstance(number, int | float | np.floating | np.integer) or not math.isfinite(number):
        raise ValueError(f"{name} must be a finite number, got {number!r}")


class PropertyFunction(ABC):
    """A soil property as a function of depth below the seabed :math:`z` [m]."""

    @abstractmethod
    def value(self, depth: float | np.ndarray) -> float | np.ndarray:
        """Property at ``depth`` [m] (scalar or array; same shape returned)."""

    @abstractmethod
    def integral(self, top: float, bottom: float) -> float:
        r"""Exact :math:`\int_{top}^{bottom} p(z)\,dz` [property unit x m], finite bounds."""

    @property
    @abstractmethod
    def varies(self) -> bool:
        """Whether the property changes with depth (a slice then needs sub-slicing)."""

    @abstractmethod
    def breakpoints(self) -> tuple[float, ...]:
        """Depths [m] where the slope changes (empty for constant and linear forms)."""

    def mean(self, top: float, bottom: float) -> float:
        r"""Exact mean :math:`\frac{1}{z_b - z_a}\int_{z_a}^{z_b} p\,dz` over [top, bottom].

        For ``bottom == top`` the limit, the value at ``top``, is returned.
        """
        if bottom < top:
            raise ValueError(f"mean: bottom ({bottom:g} m) must not be above top ({top:g} m)")
        if bottom - top <= 0.0:
            return float(self.value(top))
        return self.integral(top, bottom) / (bottom - top)


@dataclass(frozen=True)
class ConstantProperty(PropertyFunction):
    """The same value at every depth.

    Attributes
    ----------
    level
        The value [SI unit of the property].
    """

    level: float

    def __post_init__(self) -> None:
        require_finite(self.level, "ConstantProperty.level")

    def value(self, depth):
        return np.full_like(np.asarray(depth, dtype=float), self.level)[()]

    def integral(self, top: float, bottom: float) -> float:
        return self.level * (bottom - top)

    def mean(self, top: float, bottom: float) -> float:
        # Exactly the level: dividing the integral back would round the last digit.
        if bottom < top:
            raise ValueError(f"mean: bottom ({bottom:g} m) must not be above top ({top:g} m)")
        return float(self.level)

    @property
    def varies(self) -> bool:
        return False

    def breakpoints(self) -> tuple[float, ...]:
        return ()


@dataclass(frozen=True)
class LinearProperty(PropertyFunction):
    r"""A value changing linearly with depth: :math:`p(z) = p_0 + g\,(z - z_0)`.

    Attributes
    ----------
    reference_value
        :math:`p_0`, the value at the reference depth [SI unit of the property].
    gradient
        :math:`g`, change per metre of depth [SI unit per m]; positive increases downwards.
    reference_depth
        :math:`z_0` [m]; the layer top when built from a deck.
    """

    reference_value: float
    gradient: float
    reference_depth: float = 0.0

    def __post_init__(self) -> None:
        require_finite(self.reference_value, "LinearProperty.reference_value")
        require_finite(self.gradient, "LinearProperty.gradient")
        require_finite(self.reference_depth, "LinearProperty.reference_depth")

    def value(self, depth):
        depth = np.asarray(depth, dtype=float)
        return (self.reference_value + self.gradient * (depth - self.reference_depth))[()]

    def integral(self, top: float, bottom: float) -> float:
        # The mean of a linear function is its value at the middle of the interval.
        return float(self.value(0.5 * (top + bottom))) * (bottom - top)

    @property
    def varies(self) -> bool:
        return self.gradient != 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return ()


@dataclass(frozen=True)
class TabulatedProperty(PropertyFunction):
    """Linear interpolation in a table of (depth, value) pairs, clamped at both ends.

    Attributes
    ----------
    depths
        Depths below the seabed [m], strictly increasing, at least one.
    values
        Property values at those depths [SI unit of the property].
    """

    depths: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        depths = tuple(float(z) for z in np.ravel(self.depths))
        values = tuple(float(p) for p in np.ravel(self.values))
        object.__setattr__(self, "depths", depths)
        object.__setattr__(self, "values", values)
        if len(depths) == 0 or len(depths) != len(values):
            raise ValueError(
                "TabulatedProperty: depths and values must have the same length, at least 1 "
                f"(got {len(depths)} depths and {len(values)} values)"
            )
        if not all(math.isfinite(z) for z in depths + values):
            raise ValueError("TabulatedProperty: depths and values must be finite numbers")
        if any(lower >= upper for lower, upper in zip(depths, depths[1:], strict=False)):
            raise ValueError("TabulatedProperty: depths must increase strictly")

    def value(self, depth):
        return np.interp(np.asarray(depth, dtype=float), self.depths, self.values)[()]

    def integral(self, top: float, bottom: float) -> float:
        # Between consecutive points of [top, inner breakpoints, bottom] the function is
        # linear (or constant beyond the table), so the trapezoid rule on them is exact.
        inner = [z for z in self.depths if top < z < bottom]
        points = np.array([top, *inner, bottom])
        return float(np.trapezoid(np.interp(points, self.depths, self.values), points))

    @property
    def varies(self) -> bool:
        return len(set(self.values)) > 1

    def breakpoints(self) -> tuple[float, ...]:
        return self.depths


@dataclass(frozen=True)
class ScaledProperty(PropertyFunction):
    r"""A fixed multiple of another property: :math:`p(z) = c\,q(z)`.

    Attributes
    ----------
    base
        The property :math:`q` scaled.
    factor
        :math:`c` [-] (for example 2/3 for :math:`\delta/\phi'`, or the adhesion factor).
    """

    base: PropertyFunction
    factor: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "base", as_property(self.base))
        require_finite(self.factor, "ScaledProperty.factor")

    def value(self, depth):
        return self.factor * self.base.value(depth)

    def integral(self, top: float, bottom: float) -> float:
        return self.factor * self.base.integral(top, bottom)

    @property
    def varies(self) -> bool:
        return self.base.varies and self.factor != 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return self.base.breakpoints()


@dataclass(frozen=True)
class BlendedProperty(PropertyFunction):
    r"""Linear blend of two properties: :math:`p(z) = (1 - w)\,q_1(z) + w\,q_2(z)`.

    Attributes
    ----------
    first, second
        :math:`q_1` and :math:`q_2`.
    weight
        :math:`w` in [0, 1]: 0 gives ``first``, 1 gives ``second``.
    """

    first: PropertyFunction
    second: PropertyFunction
    weight: float

    def __post_init__(self) -> None:
        if not 0.0 <= self.weight <= 1.0:
            raise ValueError(f"BlendedProperty.weight must be in [0, 1], got {self.weight}")

    def value(self, depth):
        return (1.0 - self.weight) * self.first.value(depth) + self.weight * self.second.value(
            depth
        )

    def integral(self, top: float, bottom: float) -> float:
        return (1.0 - self.weight) * self.first.integral(
            top, bottom
        ) + self.weight * self.second.integral(top, bottom)

    @property
    def varies(self) -> bool:
        return self.first.varies or self.second.varies

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(sorted(set(self.first.breakpoints()) | set(self.second.breakpoints())))


def as_property(value: float | PropertyFunction) -> PropertyFunction:
    """Return ``value`` as a property function (a bare number becomes a constant)."""
    if isinstance(value, PropertyFunction):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise TypeError(f"expected a number or a PropertyFunction, got {type(value).__name__}")
    return ConstantProperty(float(value))
