r"""The stops of a skid shoe pivoting on its pin: a one-sided torsional penalty.

A towed plough's skid shoe is a sled on a transverse pin at the end of its skid arm, so
it lies flat on the bed whatever the arm's angle, and the bed's resultant on it passes
through the pin. Between its stops the pin carries no moment; beyond them a stop acts
as a stiff torsional spring-damper:

.. math:: \tau = -k_s\,(\theta - \theta_{max}) - c_s\,\dot\theta
          \quad (\theta > \theta_{max}),\qquad
          \tau = -k_s\,(\theta - \theta_{min}) - c_s\,\dot\theta
          \quad (\theta < \theta_{min}),\qquad \tau = 0 \ \text{otherwise}

with :math:`\theta` the shoe pitch relative to the arm (nose down positive) and
:math:`\tau` the torque on the shoe about the pin axis (the arm gets :math:`-\tau`).
The damping acts only while the stop is engaged, and the sum is clipped so that a stop
never pulls the shoe towards it.

The stop stiffness is taken as the shoe's own bearing stiffness in rotation,
:math:`k_s = k\,L^2/4` (contact stiffness k at the two ends of a shoe of length L), and
:math:`c_s = c\,L^2/4` likewise: a steel stop is stiffer still, but a stiffer penalty adds
nothing to the loads and only a faster mode for the integrator. Assumption: a frictionless
pin (a greased pin's moment, :math:`\mu_{pin} r_{pin} F`, is about 1 % of the bed's
moment arm over the shoe and is neglected).
"""

from __future__ import annotations

from dataclasses import dataclass

from ploughsim.laws.stops import pitch_stop_law


@dataclass(frozen=True)
class StopResult:
    """The stops' torque on the shoe and its energy terms."""

    torque: float  # on the shoe about the pin axis (arm +y) [N m]
    stored_energy: float  # 0.5 k_s (overshoot)^2 [J]
    damping_power: float  # dissipated (>= 0) [W]


@dataclass(frozen=True)
class ShoePitchStops:
    """Pitch stops of a pivoting shoe (limits relative to the arm)."""

    minimum: float  # [rad], <= 0
    maximum: float  # [rad], >= 0
    stiffness: float  # [N m/rad]
    damping: float  # [N m s/rad]

    @classmethod
    def for_shoe(
        cls,
        limits: tuple[float, float],
        shoe_length: float,
        contact_stiffness: float,
        contact_damping: float,
    ) -> ShoePitchStops:
        """Stops with the shoe's rotational bearing stiffness k L^2 / 4 (module docstring)."""
        arm_squared = 0.25 * shoe_length**2
        return cls(
            limits[0], limits[1], contact_stiffness * arm_squared, contact_damping * arm_squared
        )

    def evaluate(self, pitch: float, rate: float) -> StopResult:
        """Torque on the shoe at pitch ``pitch`` [rad] and pitch rate ``rate`` [rad/s]."""
        return StopResult(
            *pitch_stop_law(
                float(pitch),
                float(rate),
                self.minimum,
                self.maximum,
                self.stiffness,
                self.damping,
            )
        )
