r"""Regular heave of the vessel's tow point.

:math:`z = A \sin(2\pi t/T)`: the tow point starts at its mean height moving up, so a run
still starts from the steady towing state. Its rate is :math:`A\omega\cos(\omega t)`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from ploughsim.laws.vessel import regular_heave_law

Heave = Callable[[float], tuple[float, float]]


def regular_heave(amplitude: float, period: float) -> Heave | None:
    """``heave(t) -> (rise [m], rate [m/s])`` of a regular heave, or None without one.

    Parameters
    ----------
    amplitude
        Heave amplitude A [m], >= 0; 0 means no heave.
    period
        Heave period T [s], > 0.
    """
    if amplitude <= 0.0:
        return None
    omega = 2.0 * math.pi / period

    def heave(time: float) -> tuple[float, float]:
        return regular_heave_law(amplitude, omega, time)

    heave.amplitude, heave.omega = amplitude, omega  # what the compiled fast path takes

    return heave
