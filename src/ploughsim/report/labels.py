"""Display units and axis labels from the CF-style ``units`` and ``long_name`` attributes.

A variable without them takes them from the output table
(:mod:`ploughsim.recording.variables`), the one place they are defined.

The results are SI; engineers read tow and joint forces in kN and energies in kJ, so
the report scales those for display and says so in every label and table heading.
"""

from __future__ import annotations

import math

import xarray as xr

from ploughsim.recording.variables import attribute

#: CF unit string -> (unit shown, factor from the stored value to the shown one).
DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "N": ("kN", 1e-3),
    "J": ("kJ", 1e-3),
    "m s-1": ("m/s", 1.0),
    "degree": ("deg", 1.0),
    "1": ("-", 1.0),
}


def display_unit(units: str) -> tuple[str, float]:
    """The unit to show for a stored CF unit string, and the factor to apply."""
    return DISPLAY_UNITS.get(units, (units or "-", 1.0))


def variable_unit(variable: xr.DataArray) -> tuple[str, float]:
    """:func:`display_unit` of a variable's ``units`` attribute."""
    return display_unit(str(attribute(variable, "units", "")))


def axis_label(variable: xr.DataArray, text: str | None = None) -> str:
    """``"<long name> [<unit>]"`` for an axis; ``text`` replaces the long name."""
    unit, _ = variable_unit(variable)
    name = text or str(attribute(variable, "long_name", variable.name))
    return f"{name} [{unit}]"


def format_number(value: float, digits: int = 4) -> str:
    """A number with ``digits`` significant digits, ``"-"`` for NaN or None."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}"
