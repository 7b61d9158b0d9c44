"""Annotated float types for deck fields: unit conversion plus an allowed range.

Each type converts a bare SI number or a unit string with :func:`ploughsim.units.to_si`
and checks the allowed range, so an error names both the key (pydantic supplies the
dotted location) and the range, with the value converted to the unit of the limit
(``"300 km/h"`` is reported as 83.33 m/s against a limit of 1 m/s). The range is also
kept as a pydantic constraint, which the JSON schema and the calibration's bounds read.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass
from typing import Annotated

from pydantic import AfterValidator, BeforeValidator, Field

from ploughsim.quantity_text import excerpt
from ploughsim.units import SI_UNITS, to_si

#: Largest distance of a body-frame point from its origin (share tip or hinge) [m]: a
#: plough is a few metres long, and a far-off point only makes the kinematics fail.
MAXIMUM_BODY_OFFSET = 100.0

#: How each pydantic range constraint reads in a message, and the test it makes.
RANGE_WORDS = {"gt": "greater than", "ge": "at least", "lt": "less than", "le": "at most"}
_HOLDS = {"gt": operator.gt, "ge": operator.ge, "lt": operator.lt, "le": operator.le}


def unit_label(dimension: str) -> str:
    """The SI unit of ``dimension`` as written in messages (``kg/m3``; none for ratios)."""
    unit = SI_UNITS[dimension]
    return "" if unit == "dimensionless" else unit.replace("**", "").replace("*", " ")


def range_text(dimension: str, range_constraints: dict[str, float]) -> str:
    """The allowed range in words: ``greater than 0 m/s and at most 1 m/s``."""
    unit = unit_label(dimension)
    return " and ".join(
        f"{RANGE_WORDS[name]} {limit:g} {unit}".rstrip()
        for name, limit in range_constraints.items()
    )


def _converter(dimension: str, range_constraints: dict[str, float]):
    def convert(value: object) -> float:
        number = to_si(value, dimension)
        if not all(_HOLDS[name](number, limit) for name, limit in range_constraints.items()):
            given = f" (from {excerpt(value)})" if isinstance(value, str) else ""
            shown = f"{number:.4g} {unit_label(dimension)}".rstrip()
            raise ValueError(
                f"must be {range_text(dimension, range_constraints)}, got {shown}{given}"
            )
        return number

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
    return Annotated[
        float,
        BeforeValidator(_converter(dimension, range_constraints)),
        Field(**range_constraints),
    ]


def _vector3(value: object) -> tuple[float, float, float]:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ValueError("expected a list of three lengths [x, y, z] in m (body frame)")
    point = tuple(to_si(component, "length") for component in value)
    if any(abs(component) > MAXIMUM_BODY_OFFSET for component in point):
        raise ValueError(
            f"every component must be within +/- {MAXIMUM_BODY_OFFSET:g} m (a point on the "
            f"plough, in the body frame), got [{', '.join(f'{c:.4g}' for c in point)}] m"
        )
    return point  # type: ignore[return-value]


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
        float,
        BeforeValidator(_converter("angle", {})),
        AfterValidator(check),
        AngleRange(low, high),
    ]
