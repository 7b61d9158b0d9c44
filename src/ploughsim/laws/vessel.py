r"""Compiled laws of the vessel's tow point: regular heave and bollard-pull speed keeping.

The equations, assumptions and references are those of :mod:`ploughsim.vessel.heave`
(:math:`z = A \sin\omega t`, :math:`\dot z = A\omega\cos\omega t`) and
:mod:`ploughsim.vessel.bollard_pull` (thrust
:math:`F = \min(B, \max(0, P + M (V_0 - V)/\tau))`, the speed's first-order response
integrated exactly while :math:`F < B`, explicitly at the limit), whose Python classes call
these functions, so the Python co-simulation and the compiled fast path
(:mod:`ploughsim.engine.reduced.co_simulated_steps`) move the vessel with one
implementation. Units: m, s, N, kg.
"""

from __future__ import annotations

import math

from ploughsim.laws.compiled import compiled


@compiled
def regular_heave_law(amplitude, omega, time):
    """``(rise [m], rate [m/s])`` of a regular heave of amplitude A [m] and angular
    frequency omega [rad/s] at ``time`` [s]."""
    return amplitude * math.sin(omega * time), amplitude * omega * math.cos(omega * time)


@compiled
def bollard_thrust_law(speed, pull, set_speed, bollard_pull, mass, response_time):
    """Thrust F [N] at speed V [m/s] against the horizontal pull P [N]."""
    wanted = pull + mass * (set_speed - speed) / response_time
    return min(bollard_pull, max(0.0, wanted))


@compiled
def bollard_speed_law(speed, pull, time_step, set_speed, bollard_pull, mass, response_time):
    """Speed [m/s] after ``time_step`` [s] from V [m/s] under the pull P [N] (>= 0)."""
    if bollard_thrust_law(speed, pull, set_speed, bollard_pull, mass, response_time) < (
        bollard_pull
    ):
        decay = math.exp(-time_step / response_time)
        return max(0.0, set_speed + (speed - set_speed) * decay)
    return max(0.0, speed + time_step * (bollard_pull - pull) / mass)
