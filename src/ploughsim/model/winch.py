r"""The tow winch: payout and haul-in of towline length during a run, with render.

The unstretched towline length :math:`L` changes at the payout rate :math:`\dot L`:

.. math::  \dot L = \max\left(r(t),\ \dot L_r \,
           \mathrm{clip}\left(\frac{T - T_r}{\beta T_r}, 0, 1\right)\right)
           \ \text{if}\ T > T_r, \qquad \dot L = r(t) \ \text{otherwise}

where :math:`r(t)` is the scheduled rate (positive pays out, negative hauls in; linear
between the schedule points, held beyond them), :math:`T` the tension at the vessel end,
:math:`T_r` the render tension, :math:`\beta` the render band and :math:`\dot L_r` the
render speed. Above the render tension the winch brake slips and pays out, faster the
more the tension exceeds it, up to the render speed: a render winch holds its line near
the render tension instead of letting a snatch load rise without bound (the purpose of
render/recovery winches on towing vessels; DNV-ST-N001, 2021, sec. 11, towing winches;
Noble Denton 0021/ND guidelines for marine towing). The length stays within the winch's
limits. Recovery (hauling back the rendered length) is left to the schedule.

Assumptions: the winch drum's inertia is neglected (the payout rate follows the tension
at once), the rate is updated between engine steps from the tension of the step before
(the staggered exchange used for the dynamic towline), and the tension is the line's
tension at the vessel end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WinchSettings:
    """The deck's ``towline.winch``, compiled (arguments of :class:`Winch`)."""

    length: float  # unstretched towline length at the start [m]
    schedule: tuple[tuple[float, float], ...]  # (time [s], payout rate [m/s])
    render_tension: float | None  # [N]
    render_speed: float  # [m/s]
    render_band: float  # [-]
    minimum_length: float  # [m]
    maximum_length: float  # [m]


class Winch:
    """Towline length over a run (see the module docstring).

    Parameters
    ----------
    length
        Unstretched towline length at the start :math:`L_0` [m], > 0.
    schedule
        ``[(time [s], rate [m/s]), ...]`` with increasing times.
    render_tension
        :math:`T_r` [N], or None for a winch that never renders.
    render_speed
        :math:`\\dot L_r` [m/s], > 0.
    render_band
        :math:`\\beta` [-], > 0.
    minimum_length, maximum_length
        Limits of the length [m].
    """

    def __init__(
        self,
        length: float,
        schedule,
        render_tension: float | None,
        render_speed: float,
        render_band: float,
        minimum_length: float,
        maximum_length: float,
    ):
        if not 0.0 < minimum_length <= length <= maximum_length:
            raise ValueError("need 0 < minimum_length <= length <= maximum_length")
        points = np.asarray(schedule, float).reshape(-1, 2)
        self._times, self._rates = points[:, 0], points[:, 1]
        self.length = float(length)
        self.render_tension, self.render_speed = render_tension, float(render_speed)
        self.render_band = float(render_band)
        self.minimum_length, self.maximum_length = float(minimum_length), float(maximum_length)
        self.rate = 0.0
        self.rendering = False

    @classmethod
    def from_settings(cls, settings: WinchSettings | None) -> Winch | None:
        """A winch at the start of a run, or None for ``settings`` None (no winch)."""
        if settings is None:
            return None
        return cls(
            settings.length,
            settings.schedule,
            settings.render_tension,
            settings.render_speed,
            settings.render_band,
            settings.minimum_length,
            settings.maximum_length,
        )

    def scheduled_rate(self, time: float) -> float:
        """Scheduled payout rate :math:`r(t)` [m/s]."""
        return float(np.interp(time, self._times, self._rates))

    def render_rate(self, tension: float) -> float:
        """Payout rate of the slipping brake at the vessel-end tension ``tension`` [N] [m/s]."""
        if self.render_tension is None:
            return 0.0
        excess = (tension - self.render_tension) / (self.render_band * self.render_tension)
        return self.render_speed * float(np.clip(excess, 0.0, 1.0))

    def advance(self, time: float, time_step: float, tension: float) -> float:
        """Length after the step from ``time`` over ``time_step`` [s]; sets :attr:`rate`.

        Returns the new unstretched length [m], within the winch's limits.
        """
        scheduled, rendering = self.scheduled_rate(time), self.render_rate(tension)
        # a brake that does not slip leaves the schedule alone, hauling in included
        self.rendering = rendering > 0.0 and rendering > scheduled
        rate = rendering if self.rendering else scheduled
        length = float(np.clip(self.length + rate * time_step, self.minimum_length,
                               self.maximum_length))  # fmt: skip
        self.rate = (length - self.length) / time_step
        self.length = length
        return length
