r"""Bollard-pull-limited vessel speed: the vessel slows when the towline takes all its pull.

The vessel's surge is :math:`M \dot V = F - P`, with :math:`M` its mass with surge added
mass, :math:`P` the horizontal pull of the towline on it, and :math:`F` the thrust. The
thrust keeps the set speed :math:`V_0` with a first-order response of time constant
:math:`\tau`, limited by the bollard pull :math:`B`:

.. math::  F = \min\left(B,\ \max\left(0,\ P + M\,\frac{V_0 - V}{\tau}\right)\right)

so while the pull needed is below :math:`B` the speed returns to :math:`V_0` as
:math:`e^{-t/\tau}`; once the towline's pull exceeds :math:`B` the vessel decelerates at
:math:`(B - P)/M` and, as the plough's soil resistance falls with speed, settles where the
tow force equals the bollard pull.

Assumptions: hull resistance at plough speeds (below 1 m/s) is negligible against the tow
force (it is of order 1 kN for a 100 m vessel at 0.5 m/s, against tow forces of 10^2 to
10^3 kN); the vessel holds station rather than being dragged backward (speed >= 0, as a
dynamically positioned vessel would); the bollard pull is the same at every speed (it
falls by some 10 % at 1 m/s for open propellers; see Carlton, Marine Propellers and
Propulsion, 4th ed., 2019, ch. 6).
"""

from __future__ import annotations

from dataclasses import dataclass

from ploughsim.laws.vessel import bollard_speed_law, bollard_thrust_law


@dataclass(frozen=True)
class BollardPullDrive:
    """Speed keeping of a vessel with a limited bollard pull (see the module docstring).

    Attributes
    ----------
    set_speed
        Speed the vessel keeps when it can, :math:`V_0` [m/s], > 0.
    bollard_pull
        Largest thrust :math:`B` [N], > 0.
    mass
        Mass with surge added mass :math:`M` [kg], > 0.
    response_time
        Time constant of the speed keeping :math:`\\tau` [s], > 0.
    """

    set_speed: float
    bollard_pull: float
    mass: float
    response_time: float

    def __post_init__(self) -> None:
        if min(self.set_speed, self.bollard_pull, self.mass, self.response_time) <= 0.0:
            raise ValueError("set_speed, bollard_pull, mass and response_time must be > 0")

    def thrust(self, speed: float, pull: float) -> float:
        """Thrust :math:`F` [N] at speed V [m/s] against the horizontal pull P [N]."""
        return bollard_thrust_law(
            speed, pull, self.set_speed, self.bollard_pull, self.mass, self.response_time
        )

    def next_speed(self, speed: float, pull: float, time_step: float) -> float:
        """Speed after ``time_step`` [s] from V [m/s] under the pull P [N] (>= 0) [m/s].

        The first-order response is integrated exactly over the step while the thrust is
        not limited (so any step is stable); a limited thrust is integrated explicitly.
        """
        return bollard_speed_law(
            speed,
            pull,
            time_step,
            self.set_speed,
            self.bollard_pull,
            self.mass,
            self.response_time,
        )
