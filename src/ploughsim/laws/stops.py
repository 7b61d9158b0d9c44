r"""Compiled pitch stops of a pivoting skid shoe: a one-sided torsional penalty.

.. math:: \tau = -k_s\,(\theta - \theta_{lim}) - c_s\,\dot\theta \quad\text{beyond a stop,}
          \qquad \tau = 0 \ \text{between them}

clipped so a stop never pulls the shoe onto itself (equations, the choice of
:math:`k_s = kL^2/4` and the assumptions on :class:`ploughsim.model.shoe_pivot.
ShoePitchStops`, which calls this function). Units: rad, rad/s, N m.
"""

from __future__ import annotations

from ploughsim.laws.compiled import compiled


@compiled
def pitch_stop_law(pitch, rate, minimum, maximum, stiffness, damping):
    """``(torque on the shoe, stored energy, damping power)`` [N m, J, W] of the stops."""
    if pitch > maximum:
        overshoot = pitch - maximum
    elif pitch < minimum:
        overshoot = pitch - minimum
    else:
        return 0.0, 0.0, 0.0
    elastic = -stiffness * overshoot
    torque = elastic - damping * rate
    # the stop pushes back, never pulls the shoe onto itself
    if torque * overshoot > 0.0:
        torque = 0.0
    damping_torque = torque - elastic
    return torque, 0.5 * stiffness * overshoot**2, -damping_torque * rate
