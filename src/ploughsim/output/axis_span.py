"""The smallest vertical span a plotted channel is drawn over, and "constant at" notes.

A steady run gives channels that are constant to within the solver's rounding: a trench
depth of 0.8 m with micrometre jitter, a roll of 1e-10 degree. Left to autoscaling, a
plotting library stretches that jitter over the whole axis, adds an offset ("1e-6 +
8e-1") or an SI prefix ("2p deg"), and an engineer reads the noise as an oscillation of
the plough. So every figure of ploughsim, the PNGs (:mod:`ploughsim.output.plots`) and
the HTML report's plotly figures alike, asks this module for the axis range:

* the displayed span is at least :func:`minimum_span`: the larger of a relative floor
  (:data:`RELATIVE_FLOOR` of the largest magnitude drawn) and an absolute floor per unit
  (:data:`ABSOLUTE_FLOORS`: 1 mm, 0.01 degree, 0.1 kN, ...), the smallest change an
  engineer would act on;
* a channel whose spread is below that span is *constant*: it is drawn centred in a
  window of the minimum span and labelled "constant at 0.800 m", so that what is left of
  the jitter is seen at its true, negligible size;
* a channel that varies by more than the minimum span keeps the library's own range, so
  real variation (a sandwave's 0.1 m, a 2 mm settling) is never flattened.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

#: Fraction of the largest magnitude drawn below which a spread is rounding noise: well
#: under the accuracy of any input of a plough model (soil strength, masses, geometry).
RELATIVE_FLOOR = 1e-3

#: Smallest span worth drawing per unit, in that unit: changes smaller than these do not
#: change a design decision (trench depth to the millimetre, attitude to a hundredth of a
#: degree, loads to a tenth of a kilonewton). Units are both the CF units of the results
#: and the display units of the figures.
ABSOLUTE_FLOORS: dict[str, float] = {
    "m": 1e-3,
    "s": 1e-3,
    "m/s": 1e-3,
    "m s-1": 1e-3,
    "degree": 0.01,
    "deg": 0.01,
    "rad": math.radians(0.01),
    "N": 100.0,
    "kN": 0.1,
    "MN": 1e-4,
    "N m-1": 1.0,
    "J": 1e3,
    "kJ": 1.0,
    "MJ": 1e-3,
    "1": 1e-6,
    "-": 1e-6,
}

#: The unit that ends an axis label, as in ``"tow force [kN]"``.
_LABEL_UNIT = re.compile(r"\[([^\]]*)\]\s*$")


def label_unit(label: str) -> str:
    """The unit that ends an axis label (``"tow force [kN]"`` -> ``"kN"``), else ``""``."""
    match = _LABEL_UNIT.search(label)
    return match.group(1) if match else ""


@dataclass(frozen=True)
class AxisSpan:
    """How to draw the vertical axis of one panel.

    Attributes
    ----------
    lower, upper
        The axis limits to set, or both ``None`` to let the library autoscale (the data
        varies by more than the minimum span).
    constant
        The note "constant at <value> <unit>" when the data is constant to within the
        minimum span, else the empty string.
    """

    lower: float | None = None
    upper: float | None = None
    constant: str = ""


def minimum_span(magnitude: float, unit: str) -> float:
    """The smallest span to draw data of largest absolute value ``magnitude`` in ``unit``.

    Parameters
    ----------
    magnitude
        Largest absolute value drawn on the axis.
    unit
        Unit of the values as drawn; one without a floor in :data:`ABSOLUTE_FLOORS` has
        only the relative floor (and a span of 1 if the data is all zero).

    Returns
    -------
    float
        ``max(RELATIVE_FLOOR * magnitude, ABSOLUTE_FLOORS[unit])``, positive.
    """
    span = max(RELATIVE_FLOOR * abs(magnitude), ABSOLUTE_FLOORS.get(unit, 0.0))
    return span if span > 0.0 else 1.0


def constant_text(value: float, span: float, unit: str) -> str:
    """``"constant at <value> <unit>"`` with the decimals that ``span`` resolves."""
    decimals = max(0, -math.floor(math.log10(span)))
    shown = f"{value:.{decimals}f}"
    if float(shown) == 0.0:
        shown = shown.lstrip("-")  # "-0.00" of a 1e-10 noise reads as a sign, not a value
    unit_text = "" if unit in ("", "1", "-") else f" {unit}"
    return f"constant at {shown}{unit_text}"


def axis_span(values: Iterable[np.ndarray], unit: str) -> AxisSpan:
    """The vertical axis of a panel drawing ``values`` in ``unit`` (module docstring).

    Parameters
    ----------
    values
        The arrays drawn on the axis (NaN samples are ignored).
    unit
        Their unit as drawn.

    Returns
    -------
    AxisSpan
        Limits and note for a constant panel; no limits for a varying or empty one.
    """
    finite = [array[np.isfinite(array)] for array in (np.asarray(v, float) for v in values)]
    finite = [array for array in finite if array.size]
    if not finite:
        return AxisSpan()
    lowest = min(float(array.min()) for array in finite)
    highest = max(float(array.max()) for array in finite)
    span = minimum_span(max(abs(lowest), abs(highest)), unit)
    if highest - lowest >= span:
        return AxisSpan()
    centre = 0.5 * (lowest + highest)
    return AxisSpan(centre - 0.5 * span, centre + 0.5 * span, constant_text(centre, span, unit))
