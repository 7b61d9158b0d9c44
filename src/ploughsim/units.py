"""Unit handling at the deck boundary.

Bare numbers in a deck are SI. Strings carrying units (``"300 m/h"``, ``"35 deg"``,
``"180 t"``, ``"150 tf"``, ``"1.2 MN"``) are converted once, here, with pint, and nothing
downstream of the deck sees a unit again. Angles are stored in radians.

Tonne-force is a first-class unit because trenching engineers think of tow force in "t":
1 tf = 1000 kg x 9.80665 m/s2 = 9806.65 N.
"""

from __future__ import annotations

import math
from functools import lru_cache

import pint

from ploughsim.quantity_text import check_quantity_text, excerpt

#: SI unit each physical dimension is converted to, keyed by the name used in the schema.
SI_UNITS: dict[str, str] = {
    "length": "m",
    "mass": "kg",
    "force": "N",
    "velocity": "m/s",
    "angle": "rad",
    "time": "s",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "rotational_stiffness": "N*m/rad",
    "density": "kg/m**3",
    "unit_weight": "N/m**3",
    "pressure": "Pa",
    "permeability": "m/s",
    "inertia": "kg*m**2",
    "force_per_length": "N/m",
    "dimensionless": "dimensionless",
    "frequency": "1/s",
    "mass_per_length": "kg/m",
    "angular_velocity": "rad/s",
}


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """Return the shared pint registry, with tonne-force and metric tonne defined."""
    ureg = pint.UnitRegistry()
    ureg.define("tonne_force = 1000 * kilogram * standard_gravity = tf = tonf_metric")
    return ureg


def parse_quantity(text: str) -> pint.Quantity:
    """Parse a quantity or unit string with pint, after :func:`check_quantity_text`.

    Raises
    ------
    ValueError
        If the string is refused by the screening or pint cannot read it; the message is
        one line and quotes at most a short excerpt of the string.
    """
    stripped = check_quantity_text(text)
    try:
        return registry().Quantity(stripped)
    except Exception as error:  # pint raises several unrelated types (and OverflowError)
        reason = " ".join(str(error).split())[:120]
        raise ValueError(f"cannot read {excerpt(text)} as a quantity ({reason})") from None


def integer_digits(value: int) -> int:
    """Number of decimal digits of an integer, also beyond the 4300 that ``str`` allows."""
    try:
        return len(str(abs(value)))
    except ValueError:  # beyond str()'s limit: the logarithm is exact enough there
        return int(math.log10(abs(value))) + 1


def _number(value: int | float, target: str) -> float:
    try:
        return float(value)
    except OverflowError:  # an integer beyond the float range
        raise ValueError(
            f"a {integer_digits(int(value))}-digit integer is too large for a quantity in {target}"
        ) from None


def _magnitude_in(quantity: pint.Quantity, target: str) -> float:
    try:
        return float(quantity.to(target).magnitude)
    except OverflowError:
        return math.inf  # refused as not finite below, with the value named


def to_si(value: object, dimension: str) -> float:
    """Convert a deck value to a float in the SI unit of ``dimension``.

    Parameters
    ----------
    value
        A bare number (taken as SI already) or a string with units such as ``"300 m/h"``.
        For an angle a string without a unit is radians; for a dimensionless ratio a unit
        is refused (``"30 deg"`` is not a ratio, though pint would make it 0.52).
    dimension
        A key of :data:`SI_UNITS`.

    Returns
    -------
    float
        The value in SI units (angles in radians).

    Raises
    ------
    ValueError
        If the string is refused by :func:`ploughsim.quantity_text.check_quantity_text`,
        cannot be parsed, has the wrong dimension, or the number is not finite. The
        message names the expected unit so the deck error is actionable.
    """
    target = SI_UNITS[dimension]
    if isinstance(value, bool):
        raise ValueError(f"expected a number or a quantity in {target}, got a boolean")
    if isinstance(value, int | float):
        number = _number(value, target)
    elif isinstance(value, str):
        quantity = parse_quantity(value)
        unitless = quantity.units == registry().dimensionless
        if dimension == "dimensionless" and not unitless:
            raise ValueError(
                f"must be a bare number (a ratio, no unit), got {excerpt(value)}; "
                "e.g. 0.6, not '60 %' or '30 deg'"
            )
        if dimension == "angle" and unitless:
            # A bare number in a string ("0.5") is taken as SI, like a bare number.
            number = _number(quantity.magnitude, target)
        else:
            try:
                number = _magnitude_in(quantity, target)
            except pint.DimensionalityError:
                raise ValueError(
                    f"{excerpt(value)} has units of {quantity.dimensionality}, expected {target}"
                ) from None
    else:
        raise ValueError(f"expected a number or a quantity in {target}, got {type(value).__name__}")
    if not math.isfinite(number):
        raise ValueError(f"must be a finite number in {target}, got {excerpt(str(value))}")
    return number
