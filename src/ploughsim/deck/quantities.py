"""Annotated float types for deck fields: unit conversion plus an allowed range.

Each type converts a bare SI number or a unit string with :func:`ploughsim.units.to_si`
and then applies a pydantic range constraint, so an error names both the key (pydantic
supplies the dotted location) and the allowed range.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from pydantic import AfterValidator, BeforeValidator, Field

from ploughsim.units import to_si


def _converter(dimension: str):
    def convert(value: object) -> float:
        return to_si(value, dimension)

    return convert


def quantity(dimension: str, **range_constraints: float):
    """Return an ``Annotated[float, ...]`` deck type for a physical quantity.

    Parameters
    ----------
    dimension
        Key of :data:`ploughsim.units.SI_UNITS` the value is converted to.
    **range_constraints
        pydantic numeric constraints (``gt``, ``ge``, ``lt``, ``le``) in SI units.
    """
    return Annotated[float, BeforeValidator(_converter(dimension)), Field(**range_constraints)]


def _vector3(value: object) -> tuple[float, float, float]:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ValueError("expected a list of three lengths [x, y, z] in m (body frame)")
    return tuple(to_si(component, "length") for component in value)  # type: ignore[return-value]


#: Smallest principal moment of inertia accepted [kg m^2]: below it a body is so light in
#: rotation against the contact stiffnesses that the implicit solver fails at t = 0.
MINIMUM_INERTIA = 1.0


def _positive_components(value: tuple[float, ...]) -> tuple[float, ...]:
    if any(not component >= MINIMUM_INERTIA for component in value):
        shown = ", ".join(f"{component:g}" for component in value)
        raise ValueError(
            f"every component must be at least {MINIMUM_INERTIA:g} kg m2, got [{shown}]"
        )
    return value


#: A point or offset in the body frame [m].
Point = Annotated[tuple[float, float, float], BeforeValidator(_vector3)]


def _inertia3(value: object) -> tuple[float, float, float]:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ValueError("expected three principal moments of inertia [Ixx, Iyy, Izz] in kg m2")
    return tuple(to_si(component, "inertia") for component in value)  # type: ignore[return-value]


#: Principal moments of inertia about the centre of gravity [kg m^2], each at least
#: :data:`MINIMUM_INERTIA`.
Inertia = Annotated[
    tuple[float, float, float], BeforeValidator(_inertia3), AfterValidator(_positive_components)
]

Length = quantity("length", gt=0.0)
NonNegativeLength = quantity("length", ge=0.0)
#: A mass [kg]: at least 1 kg (lighter parts make the system unsolvable at t = 0).
Mass = quantity("mass", ge=1.0)
Force = quantity("force", gt=0.0)
Velocity = quantity("velocity", gt=0.0)
Stiffness = quantity("stiffness", gt=0.0)
#: A viscous damping [N s/m]: 0 to 1e9 N s/m (the presets use up to 2e6 N s/m; far more
#: stalls the steady Newton and the time integration at t = 0).
Damping = quantity("damping", ge=0.0, le=1.0e9)
Density = quantity("density", gt=0.0)
UnitWeight = quantity("unit_weight", gt=0.0, le=30000.0)
Permeability = quantity("permeability", gt=0.0, le=1.0)
Pressure = quantity("pressure", ge=0.0)
Duration = quantity("time", gt=0.0)
FrictionCoefficient = quantity("dimensionless", ge=0.0, le=2.0)
Coefficient = quantity("dimensionless", ge=0.0)


@dataclass(frozen=True)
class AngleRange:
    """Allowed range of an angle field [rad], readable by tools such as the calibration."""

    minimum: float
    maximum: float


def angle(minimum_degrees: float, maximum_degrees: float):
    """Return a deck type for an angle, stored in radians, allowed in the given range.

    The range is stated in degrees in the error message because that is how engineers
    write angles; bare numbers are radians (SI), strings such as ``"35 deg"`` are converted.
    """
    import math

    low, high = math.radians(minimum_degrees), math.radians(maximum_degrees)

    def check(value: float) -> float:
        if not low <= value <= high:
            raise ValueError(
                f"must be between {minimum_degrees:g} deg and {maximum_degrees:g} deg "
                f"({low:.4g} to {high:.4g} rad), got {math.degrees(value):.4g} deg"
            )
        return value

    return Annotated[
        float, BeforeValidator(_converter("angle")), AfterValidator(check), AngleRange(low, high)
    ]
