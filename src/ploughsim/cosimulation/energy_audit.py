"""The energy audit: work put in and energy dissipated, integrated step by step.

The audit closes when the towline's work less the dissipated energy equals the change
of the mechanical energy (potential, kinetic, elastic); `ploughsim.results` reports the
misfit as ``energy_balance_error``.
"""

from __future__ import annotations

import numpy as np

from ploughsim.laws.mechanism import mechanical_energy_law
from ploughsim.model.geometry import Configuration
from ploughsim.model.loads import BodyMotion, StackedState, body_constants
from ploughsim.model.towline import ElasticTowline


class EnergyAudit:
    """Towline work and soil, friction and damping dissipation so far [J].

    The powers are integrated with the trapezoidal rule between consecutive calls.

    Parameters
    ----------
    towline
        The run's towline law. A straight elastic line's strain energy is in the audit,
        so the work put in is the vessel's and the winch's on the line; for a catenary or
        dynamic line, whose energy is not, it is the line's work on the plough.
    """

    def __init__(self, towline):
        self.towline = towline
        self.line_energy_in_audit = isinstance(towline, ElasticTowline)
        self.works = np.zeros(4)  # towline, soil, friction, damping [J]
        self._last_powers: tuple[float, float, float, float] | None = None
        self._last_time: float | None = None

    def integrate(
        self,
        time: float,
        parts,
        force_on_vessel: np.ndarray,
        vessel_position: np.ndarray,
        vessel_velocity: np.ndarray,
        payout_rate: float,
    ) -> None:
        """Add the work done since the last call, from the powers at ``time``.

        Parameters
        ----------
        time
            Simulated time [s].
        parts
            The named parts of the loads evaluated at this time.
        force_on_vessel
            The towline's world force on the vessel tow point [N].
        vessel_position, vessel_velocity
            The vessel tow point's position and velocity [m, m/s].
        payout_rate
            The winch's payout rate [m/s] (0 without a winch).
        """
        towline_power = parts["towline_power"]
        damping_power = parts["damping_power"]
        if self.line_energy_in_audit:
            towline_power = float(-force_on_vessel @ vessel_velocity) - (
                parts["tow_force_vessel"] * payout_rate
            )
            # the line's own damping dissipates inside the audit
            damping_power += self.towline.damping_power(
                parts["bridle_position"], parts["bridle_velocity"], vessel_position, vessel_velocity
            )
        powers = (towline_power, -parts["soil_power"], -parts["friction_power"], damping_power)
        if self._last_powers is not None:
            step = time - self._last_time
            self.works += 0.5 * step * (np.array(powers) + np.array(self._last_powers))
        self._last_powers, self._last_time = powers, time

    @property
    def last_powers(self) -> tuple[np.ndarray, float]:
        """The powers of the last call (towline, -soil, -friction, damping) [W] and its time
        [s]; the audit must have been integrated once."""
        return np.array(self._last_powers, float), float(self._last_time)

    def continue_from(self, powers: np.ndarray, time: float) -> None:
        """Take up after steps integrated elsewhere (into :attr:`works`, in place) whose
        last powers [W] were at ``time`` [s]."""
        self._last_powers, self._last_time = tuple(float(p) for p in powers), float(time)


def mechanical_energies(
    geometry, configuration: Configuration, motions: list[BodyMotion]
) -> tuple[float, float]:
    """Potential energy of the submerged weights and kinetic energy of the bodies [J]."""
    state = StackedState.of(configuration.poses, motions)
    constants = body_constants(geometry)
    return mechanical_energy_law(
        state.positions,
        state.rotations,
        state.velocities,
        state.angular_velocities,
        constants.centres_of_gravity,
        constants.submerged_weights,
        constants.masses,
        constants.inertias,
    )
