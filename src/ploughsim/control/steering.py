r"""Route following by the steering frame: a Stanley-type cross-track/heading law.

Sign conventions (world x along the route, y to port, yaw to port positive), and why the
law below has the signs it has:

* The steering angle :math:`\delta` is the frame's yaw relative to the body, **port
  positive**: :func:`ploughsim.model.geometry.configuration` builds the frame rotation as
  ``R_body @ rotation_z(q[6])``, and :func:`~ploughsim.model.rotations.rotation_z` turns
  +x towards +y (port).
* The frame carries the skid hinges and the skids are **ahead of the share**: in the
  pipeline-plough preset the pivot and hinges are at x = 16.5 m and the shoe centres at
  x = 18.95 m of the body frame, whose origin is the share tip
  (docs/references.md#plough-kinematics: long beam, skids at the front, share at the rear).
* The shoes resist sliding across themselves more than along (``friction_coefficient``
  along, ``lateral_friction_coefficient`` across, in the arm's own heading, which is the
  frame's: :class:`ploughsim.model.body_loads.ShoeContact`), so a frame yawed to port
  makes the front of the plough run to port while the share at the rear resists
  sideways slip: **the plough yaws to port**. Kinematically this is a bicycle with the
  steered wheel at the skids and the rear wheel at the share, wheelbase
  :math:`L` = :func:`skid_to_share_distance`:

  .. math:: \dot\psi = \frac{v}{L}\tan\delta, \qquad \dot y_{share} = v \sin\psi .

* The port steering cylinder **shortens** for :math:`\delta > 0` (its frame pin swings
  back towards its body pin), the starboard one lengthens; see
  :func:`steering_cylinder_lengths`.

Control law (Stanley-type, Hoffmann et al. 2007; Fossen 2021, guidance chapter, for the
cross-track formulation): with the cross-track error :math:`e` (port positive,
:meth:`ploughsim.control.route.Route.station_and_offset`), a commanded lateral offset
:math:`e^*` from the route (port positive), the heading error
:math:`\psi_e = \psi - \psi_{path}` wrapped to :math:`(-\pi, \pi]` and the forward speed
:math:`v`:

.. math::

    \delta_{cmd} = \operatorname{clip}\Big(\delta_{ff} - k_\psi \psi_e
        - \arctan\frac{k_e (e - e^*)}{v + v_{soft}} - k_i \textstyle\int (e - e^*)\,dt,
        \ \pm\delta_{max}\Big)

then limited in rate, :math:`|\delta_k - \delta_{k-1}| \le \dot\delta_{max} h`. A plough
to port (:math:`e > e^*`) or heading to port (:math:`\psi_e > 0`) gets a starboard
(negative) command. The softening speed :math:`v_{soft} > 0` keeps the law finite at low
speed. The optional integral term (gain :math:`k_i` [rad/(m s)], 0 by default) removes a
steady error under a constant side load (a vessel or towline pulling sideways); it is
frozen while the command is limited (conditional integration, as in
:mod:`ploughsim.control.pid`).

Linearised about a straight route, with the error measured at the share,
:math:`\ddot e + (v k_\psi / L)\,\dot e + v^2 k_e / (L (v + v_{soft}))\,e = 0`, so
:math:`\omega_n^2 = v^2 k_e / (L(v + v_{soft}))` and :math:`2\zeta\omega_n = v k_\psi/L`;
:meth:`SteeringParameters.for_response` picks the gains from :math:`\omega_n, \zeta`.

References
----------
Hoffmann, G. M., Tomlin, C. J., Montemerlo, M. and Thrun, S. (2007) Autonomous automobile
trajectory tracking for off-road driving: controller design, experimental validation and
racing. *Proc. American Control Conference*, 2296-2301.
Fossen, T. I. (2021) *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.,
Wiley, chapter 'Guidance Systems' (cross-track error, line-of-sight guidance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ploughsim.control.route import Route, wrap_angle
from ploughsim.model.geometry import MechanismGeometry, steering_cylinder_length


def skid_to_share_distance(geometry: MechanismGeometry) -> float:
    """Horizontal distance from the share tip to the skid shoe centres at zero angles [m].

    The 'wheelbase' :math:`L` of the kinematic bicycle model of the plough.
    """
    shoe = geometry.pivot + geometry.hinges[0] + geometry.shoe_centres[0]
    return float(shoe[0])


def steering_cylinder_lengths(geometry: MechanismGeometry, angle: float) -> tuple[float, float]:
    """Pin-to-pin lengths (port, starboard) of the steering cylinders at a frame angle [m].

    Uses :func:`ploughsim.model.geometry.steering_cylinder_length`; ``angle`` is the
    steering angle, port positive [rad].
    """
    return (
        steering_cylinder_length(geometry, 0, angle),
        steering_cylinder_length(geometry, 1, angle),
    )


def steering_angle_from_cylinder_length(
    geometry: MechanismGeometry, length: float, side: int = 0, limit: float = 0.6
) -> float:
    """Steering angle at which the steering cylinder of ``side`` has ``length`` [rad].

    Inverse of :func:`steering_cylinder_lengths` on the branch through zero angle
    (searched within :math:`\\pm` ``limit``); raises ValueError outside that range.
    """

    def residual(angle: float) -> float:
        return steering_cylinder_length(geometry, side, angle) - length

    low, high = residual(-limit), residual(limit)
    if low * high > 0.0:
        raise ValueError(f"steering cylinder length {length:g} m is outside +/-{limit} rad")
    return float(brentq(residual, -limit, limit, xtol=1e-13))


def route_errors(
    route: Route, x: float, y: float, heading: float
) -> tuple[float, float, float, int]:
    """(cross-track error [m], heading error [rad], station [m], segment) of a point.

    The heading error is :math:`\\psi - \\psi_{path}` wrapped to :math:`(-\\pi, \\pi]`.
    """
    station, offset, path_heading, segment = route.station_and_offset(x, y)
    return offset, wrap_angle(heading - path_heading), station, segment


@dataclass(frozen=True)
class SteeringParameters:
    """Gains and limits of the :class:`SteeringController` (module docstring for the law).

    Attributes
    ----------
    heading_gain : float
        :math:`k_\\psi` [-], >= 0.
    cross_track_gain : float
        :math:`k_e` [1/s], >= 0.
    maximum_angle : float
        :math:`\\delta_{max}` [rad], > 0 (the deck's ``plough.steering.maximum_angle``).
    softening_speed : float
        :math:`v_{soft}` [m/s], > 0.
    rate_limit : float
        :math:`\\dot\\delta_{max}` [rad/s], > 0; infinite by default.
    integral_gain : float
        :math:`k_i` [rad/(m s)], >= 0; 0 switches the integral term off.
    """

    heading_gain: float
    cross_track_gain: float
    maximum_angle: float
    softening_speed: float = 0.01
    rate_limit: float = math.inf
    integral_gain: float = 0.0

    def __post_init__(self) -> None:
        for name in ("heading_gain", "cross_track_gain", "integral_gain"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        for name in ("maximum_angle", "softening_speed", "rate_limit"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0")

    @classmethod
    def for_response(
        cls,
        speed: float,
        wheelbase: float,
        natural_frequency: float,
        maximum_angle: float,
        damping_ratio: float = 1.0,
        softening_speed: float = 0.01,
        rate_limit: float = math.inf,
    ) -> SteeringParameters:
        """Gains giving the linearised response :math:`\\omega_n, \\zeta` at a speed.

        :math:`k_e = \\omega_n^2 L (v + v_{soft}) / v^2`,
        :math:`k_\\psi = 2 \\zeta \\omega_n L / v` (module docstring). A natural
        frequency of order :math:`v/L` [rad/s] settles within a few plough lengths.
        """
        if not (speed > 0.0 and wheelbase > 0.0 and natural_frequency > 0.0):
            raise ValueError("speed, wheelbase and natural_frequency must be > 0")
        return cls(
            heading_gain=2.0 * damping_ratio * natural_frequency * wheelbase / speed,
            cross_track_gain=natural_frequency**2
            * wheelbase
            * (speed + softening_speed)
            / speed**2,
            maximum_angle=maximum_angle,
            softening_speed=softening_speed,
            rate_limit=rate_limit,
        )


class SteeringController:
    """Steering-frame angle command from the cross-track and heading errors.

    Parameters
    ----------
    parameters
        Gains and limits.
    """

    def __init__(self, parameters: SteeringParameters) -> None:
        self.parameters = parameters
        self.reset()

    def reset(self, angle: float | None = None) -> None:
        """Clear the integral; the rate limit starts from ``angle`` if given [rad]."""
        self.previous_angle = None if angle is None else float(angle)
        self.integral = 0.0

    def step(
        self,
        cross_track_error: float,
        heading_error: float,
        speed: float,
        time_step: float,
        *,
        lateral_offset: float = 0.0,
        feedforward: float = 0.0,
    ) -> float:
        """Advance one step and return the commanded steering angle [rad], port positive.

        Parameters
        ----------
        cross_track_error
            :math:`e`, port positive [m].
        heading_error
            :math:`\\psi_e = \\psi - \\psi_{path}` [rad] (wrapped here).
        speed
            Forward speed :math:`v` over ground [m/s] (negative values are taken as 0).
        time_step
            :math:`h` [s], > 0.
        lateral_offset
            :math:`e^*`, the commanded offset from the route, port positive [m].
        feedforward
            :math:`\\delta_{ff}` [rad], e.g. :math:`\\arctan(L\\kappa)` on a curve of
            curvature :math:`\\kappa`.
        """
        if not time_step > 0.0:
            raise ValueError(f"time_step must be > 0, got {time_step!r}")
        p = self.parameters
        error = float(cross_track_error) - float(lateral_offset)
        velocity = max(float(speed), 0.0) + p.softening_speed
        unlimited = (
            float(feedforward)
            - p.heading_gain * wrap_angle(heading_error)
            - math.atan(p.cross_track_gain * error / velocity)
            - p.integral_gain * self.integral
        )
        low, high = -p.maximum_angle, p.maximum_angle
        if self.previous_angle is not None and math.isfinite(p.rate_limit):
            low = max(low, self.previous_angle - p.rate_limit * time_step)
            high = min(high, self.previous_angle + p.rate_limit * time_step)
        angle = float(np.clip(unlimited, low, high))
        # Conditional integration: freeze while the limit holds the command against it.
        pushing = (angle - unlimited) * (-error) < 0.0
        if p.integral_gain > 0.0 and not (angle != unlimited and pushing):
            self.integral += time_step * error
        self.previous_angle = angle
        return angle
