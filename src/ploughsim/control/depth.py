r"""Share-depth estimation from on-board measurements, and the depth controller.

**What a plough measures.** It cannot see the seabed at the share; it measures the body
pitch (inclinometer) and each skid arm's angle (an encoder on the hinge, or the depth
cylinder's stroke, which fixes the arm angle through the linkage). With the skid shoes on
the seabed, forward kinematics from these gives the height of the shoe bottoms above the
share tip, which on a level bed *is* the share depth:

.. math:: \hat D = \tfrac12 \sum_{s \in \{port, stbd\}} \min_j \big[\mathbf R(\phi,
          \theta, 0)\,\mathbf p_{s,j}(\delta, \beta_s)\big]_z + \Delta_{shoe}

where :math:`\mathbf p_{s,j}` are the contact points along the bottom of shoe s
(``MechanismGeometry.shoe_points``) relative to the share tip in body axes for steering
angle :math:`\delta` and arm angle :math:`\beta_s`, rotated by roll :math:`\phi` and
pitch :math:`\theta` (:func:`ploughsim.model.geometry.configuration` with :math:`q = [0,
0, 0, \phi, \theta, 0, \delta, \beta_p, \beta_s]`), and :math:`\Delta_{shoe}` an
optional sinkage of the shoes into the bed (in the model, the penalty penetration of the
bearing point). A shoe on a pivot (the presets) lies flat on a level bed, so its sole is
:math:`h_{pin}` below its pin; a shoe fixed to its arm (``shoe_mount = "rigid"``) tilts
with the arm angle and the pitch and bears on a level bed with its **lowest point** (an
end of the shoe unless it is level). Assumptions: the bed is level between the skids and
the share (on a slope of angle :math:`\alpha` along the route the estimate is the depth
below the plane through the shoes, which differs from the depth below the bed at the tip
by about :math:`L\tan\alpha`); both shoes bear on the bed (the mean of the two is used,
exact when both are on a level bed). Yaw and position do not enter.

**Depth controller.** The depth cylinders are servo-held at a commanded length (the
engine models the servo as a stiff spring-damper about the command,
:class:`ploughsim.model.assembly.Cylinder`), so the controller's output is a **commanded
cylinder length**, the same for both cylinders [m]. In ``closed_loop`` mode

.. math:: L_{cmd} = L_{ref}(D^*) + L_{ref}'(D^*)\,u, \qquad
          u = \mathrm{PID}(D^*, \hat D)

with :math:`L_{ref}` the flat-bed reference length (:func:`reference_length`) as a
feed-forward and :math:`u` [m] a *depth-setting correction*: the PID
(:mod:`ploughsim.control.pid`, gains in depth units, ``kp`` [-], ``ki`` [1/s]) asks for a
deeper setting when the estimated depth is short of the target, and the linearised map
:math:`L_{ref}'` (negative for a usual linkage: a longer cylinder swings the shoe down and
lifts the share) turns it into a length. In ``open_loop`` mode the command is a fixed
length (default :math:`L_{ref}(D^*)`). In both modes the command then obeys, every step:

1. **stroke**: :math:`L_{min} \le L_{cmd} \le L_{max}`;
2. **stroke rate**: :math:`|L_{cmd,k} - L_{cmd,k-1}| \le \dot L_{max} h`;
3. **force**: with the measured cylinder thrusts :math:`F` (positive in compression, as
   :class:`~ploughsim.model.assembly.Cylinder`), if any :math:`F > F_{max}` the command
   may not lengthen, and if any :math:`F < -F_{max}` it may not shorten. The direction
   follows from the servo law :math:`F = -k(L - L_{cmd}) - c\dot L`, so
   :math:`\partial F/\partial L_{cmd} = k > 0`: lengthening the command pushes the skids
   down and loads the cylinder further in compression (the steady towing thrust is
   compressive: the skids carry part of the plough's weight). This acts like a relief
   valve: it holds the command, it does not back it off.

These limits are passed to the PID as output bounds, so its anti-windup (back-calculation
by default) sees them.

References: Åström, K. J. and Murray, R. M. (2021) *Feedback Systems*, 2nd ed., chapter
'PID Control' (feed-forward plus PID, anti-windup); docs/references.md#plough-kinematics
(skids set the depth of a long-beam plough).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.optimize import brentq

from ploughsim.control.pid import PIDController, PIDParameters
from ploughsim.model.geometry import MechanismGeometry, configuration, depth_cylinder_length

_ARM_ANGLE_LIMIT = 1.2  # search range of arm angles [rad], as the model's own searches


def _root_nearest_zero(function: Callable[[float], float], limit: float = _ARM_ANGLE_LIMIT):
    angles = np.linspace(-limit, limit, 241)
    values = np.array([function(a) for a in angles])
    changes = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if changes.size == 0:
        return None
    best = changes[np.argmin(np.abs(angles[changes]))]
    return float(brentq(function, angles[best], angles[best + 1], xtol=1e-13))


def shoe_heights_above_tip(
    geometry: MechanismGeometry,
    pitch: float,
    arm_angle: float,
    *,
    roll: float = 0.0,
    steering_angle: float = 0.0,
    arm_angle_starboard: float | None = None,
) -> tuple[float, float]:
    """Heights of the (port, starboard) shoe bottoms above the share tip [m].

    World-vertical height of the lowest contact point of each shoe
    (``geometry.shoe_points``: the shoe's ends and points between) for the measured
    attitude (roll, pitch [rad], nose up positive), steering angle and arm angles [rad];
    the starboard arm angle defaults to the port one (both cylinders are commanded
    alike). A pivoting shoe lies level (its pitch on the pin cancels the arm angle and
    the body pitch); a shoe fixed to its arm tilts with the arm and the pitch, and then
    bears on a level bed with its lowest end.
    """
    starboard = arm_angle if arm_angle_starboard is None else arm_angle_starboard
    level = geometry.shoe_mount == "pivot"
    q = np.array(
        [0.0, 0.0, 0.0, roll, pitch, 0.0, steering_angle, arm_angle, starboard]
        + [pitch - angle if level else 0.0 for angle in (arm_angle, starboard)]
    )
    config = configuration(geometry, q)
    return tuple(  # type: ignore[return-value]
        float(np.min(config.shoes[side].point(geometry.shoe_points[side])[:, 2]))
        for side in range(2)
    )


def estimated_share_depth(
    geometry: MechanismGeometry,
    pitch: float,
    arm_angle: float,
    *,
    roll: float = 0.0,
    steering_angle: float = 0.0,
    arm_angle_starboard: float | None = None,
    shoe_sinkage: float = 0.0,
) -> float:
    """Share depth below the skids' contact plane from pitch and skid-arm angle [m].

    :math:`\\hat D` of the module docstring: the mean height of the two shoe contact
    centres above the share tip (forward kinematics of
    :func:`ploughsim.model.geometry.configuration`), plus ``shoe_sinkage`` [m]. Exact on
    a level bed with both shoes on it.

    Parameters
    ----------
    geometry
        Plough geometry.
    pitch
        Body pitch, nose up positive [rad] (inclinometer).
    arm_angle
        Port skid-arm angle [rad] (see :func:`arm_angle_from_cylinder_length` to get it
        from a cylinder stroke).
    roll, steering_angle
        Body roll, port side up positive, and steering-frame angle [rad].
    arm_angle_starboard
        Starboard arm angle [rad]; defaults to ``arm_angle``.
    shoe_sinkage
        Depth of the shoe bottoms below the bed surface [m] (in the model, the penalty
        penetration of the lowest contact point: its normal force over its stiffness).
    """
    heights = shoe_heights_above_tip(
        geometry,
        pitch,
        arm_angle,
        roll=roll,
        steering_angle=steering_angle,
        arm_angle_starboard=arm_angle_starboard,
    )
    return 0.5 * (heights[0] + heights[1]) + shoe_sinkage


def arm_angle_from_cylinder_length(
    geometry: MechanismGeometry, length: float, side: int = 0
) -> float:
    """Arm angle at which the depth cylinder of ``side`` has pin-to-pin ``length`` [rad].

    Inverse of :func:`ploughsim.model.geometry.depth_cylinder_length` on its branch
    nearest zero arm angle (searched within +/-1.2 rad); ValueError if out of reach.
    """
    angle = _root_nearest_zero(lambda a: depth_cylinder_length(geometry, side, a) - length)
    if angle is None:
        raise ValueError(f"depth cylinder length {length:g} m is not reachable by the linkage")
    return angle


def estimated_share_depth_from_cylinder_length(
    geometry: MechanismGeometry,
    pitch: float,
    cylinder_length: float,
    *,
    roll: float = 0.0,
    steering_angle: float = 0.0,
    shoe_sinkage: float = 0.0,
) -> float:
    """:func:`estimated_share_depth` with the arm angle from a measured stroke [m].

    ``cylinder_length`` is the measured pin-to-pin length (the same on both sides).
    """
    angle = arm_angle_from_cylinder_length(geometry, cylinder_length)
    return estimated_share_depth(
        geometry,
        pitch,
        angle,
        roll=roll,
        steering_angle=steering_angle,
        shoe_sinkage=shoe_sinkage,
    )


def reference_length(
    geometry: MechanismGeometry,
    depth: float,
    pitch: float | Callable[[float], float] = 0.0,
    *,
    steering_angle: float = 0.0,
    shoe_sinkage: float = 0.0,
    compression: float = 0.0,
) -> float:
    """Depth-cylinder length that sets ``depth`` on a level bed at a pitch [m].

    Solves :func:`estimated_share_depth` (zero roll, both arms alike) for the arm angle,
    on the branch nearest zero, and returns the pin-to-pin length there plus
    ``compression`` (the servo's command exceeds the loaded length by thrust/stiffness).

    Parameters
    ----------
    depth
        Share depth [m].
    pitch
        Steady pitch [rad], or a callable giving it for a depth (e.g. interpolated from
        steady-state solutions).
    shoe_sinkage, compression
        Shoe sinkage into the bed and cylinder compression [m], both 0 by default.
    """
    theta = pitch(depth) if callable(pitch) else float(pitch)

    def residual(angle: float) -> float:
        return (
            estimated_share_depth(
                geometry, theta, angle, steering_angle=steering_angle, shoe_sinkage=shoe_sinkage
            )
            - depth
        )

    angle = _root_nearest_zero(residual)
    if angle is None:
        raise ValueError(f"depth {depth:g} m is out of the skids' reach at pitch {theta:g} rad")
    return depth_cylinder_length(geometry, 0, angle) + compression


@dataclass(frozen=True)
class DepthControllerParameters:
    """Settings of a :class:`DepthController` (module docstring for the law and limits).

    Attributes
    ----------
    target_depth : float
        :math:`D^*` [m].
    minimum_length, maximum_length : float
        Stroke limits of the depth cylinders [m] (deck ``plough.skids``).
    maximum_rate : float
        Largest stroke rate :math:`\\dot L_{max}` [m/s], > 0.
    pid : PIDParameters
        PID on the depth error; output is a depth-setting correction [m], so ``kp`` is
        dimensionless and ``ki`` in 1/s. Tuning: the share follows a change of setting
        as a first-order lag of relaxation length :math:`L` (skid-to-share distance,
        docs/references.md#plough-kinematics), i.e. time constant :math:`\\tau = L/v`; with the
        correction acting one to one on the steady depth, a PI gives the closed loop
        :math:`\\tau s^2 + (1 + k_p) s + k_i = 0`, critically damped for
        :math:`k_i = (1 + k_p)^2 / (4\\tau)`.
    maximum_force : float
        Cylinder force limit :math:`F_{max}` [N], > 0; infinite by default.
    mode : {"closed_loop", "open_loop"}
        PID on the estimated depth, or a fixed length.
    open_loop_length : float or None
        Fixed length in open loop [m]; None uses the reference length of the target.
    """

    target_depth: float
    minimum_length: float
    maximum_length: float
    maximum_rate: float
    pid: PIDParameters
    maximum_force: float = math.inf
    mode: Literal["closed_loop", "open_loop"] = "closed_loop"
    open_loop_length: float | None = None

    def __post_init__(self) -> None:
        if not self.minimum_length < self.maximum_length:
            raise ValueError("minimum_length must be less than maximum_length")
        if not self.maximum_rate > 0.0:
            raise ValueError("maximum_rate must be > 0")
        if not self.maximum_force > 0.0:
            raise ValueError("maximum_force must be > 0")
        if self.mode not in ("closed_loop", "open_loop"):
            raise ValueError(f"unknown mode {self.mode!r}")


class DepthController:
    """Commanded depth-cylinder length holding a target share depth.

    Parameters
    ----------
    parameters
        Target, limits, mode and PID.
    reference_length
        Callable ``depth -> length`` [m -> m], the flat-bed feed-forward (e.g.
        ``functools.partial(reference_length, geometry, pitch=steady.pitch)``).
    length_per_depth
        :math:`L_{ref}'(D^*)` [m/m]; by default a central difference of
        ``reference_length`` over +/-1 cm, re-evaluated when the target changes.
    """

    def __init__(
        self,
        parameters: DepthControllerParameters,
        reference_length: Callable[[float], float],
        length_per_depth: float | None = None,
    ) -> None:
        self.parameters = parameters
        self.reference_length = reference_length
        self._fixed_slope = length_per_depth
        self.pid = PIDController(parameters.pid)
        self.target_depth = parameters.target_depth
        self._feedforward: tuple[float, float, float] | None = None
        self.reset()

    def _linearisation(self, target: float) -> tuple[float, float]:
        cached = self._feedforward
        if cached is None or cached[0] != target:
            length = float(self.reference_length(target))
            if self._fixed_slope is not None:
                slope = float(self._fixed_slope)
            else:
                delta = 0.01
                slope = (
                    float(self.reference_length(target + delta))
                    - float(self.reference_length(target - delta))
                ) / (2.0 * delta)
            if slope == 0.0 or not math.isfinite(slope):
                raise ValueError("the reference length does not change with depth")
            self._feedforward = cached = (target, length, slope)
        return cached[1], cached[2]

    def reset(self, length: float | None = None) -> None:
        """Clear the state; start from a known commanded ``length`` [m] (bumpless) if given.

        ``length`` (e.g. the steady-state ``depth_cylinder_command``) must lie within the
        stroke; the stroke-rate and force limits then apply from it.
        """
        p = self.parameters
        if length is not None and not p.minimum_length <= length <= p.maximum_length:
            raise ValueError(
                f"length {length:g} m is outside the stroke "
                f"[{p.minimum_length:g}, {p.maximum_length:g}] m"
            )
        self.length = None if length is None else float(length)
        if length is None:
            self.pid.reset()
        else:
            feedforward, slope = self._linearisation(self.target_depth)
            self.pid.reset(output=(float(length) - feedforward) / slope)

    def _bounds(self, time_step: float, forces: Sequence[float]) -> tuple[float, float]:
        p = self.parameters
        low, high = p.minimum_length, p.maximum_length
        previous = self.length
        if previous is not None:
            low = max(low, previous - p.maximum_rate * time_step)
            high = min(high, previous + p.maximum_rate * time_step)
            if max(forces) > p.maximum_force:
                high = min(high, max(previous, low))
            if min(forces) < -p.maximum_force:
                low = max(low, min(previous, high))
        return low, high

    def step(
        self,
        estimated_depth: float,
        time_step: float,
        cylinder_force: float | Sequence[float] = 0.0,
        target_depth: float | None = None,
    ) -> float:
        """Advance one step; return the commanded length for both depth cylinders [m].

        Parameters
        ----------
        estimated_depth
            :math:`\\hat D` [m] (:func:`estimated_share_depth` of the measured signals).
            Ignored in open loop.
        time_step
            :math:`h` [s], > 0.
        cylinder_force
            Measured thrust of the cylinders, positive in compression [N] (a scalar or
            one per cylinder).
        target_depth
            New target :math:`D^*` [m]; None keeps the current one.
        """
        if not time_step > 0.0:
            raise ValueError(f"time_step must be > 0, got {time_step!r}")
        if target_depth is not None:
            self.target_depth = float(target_depth)
        forces = np.atleast_1d(np.asarray(cylinder_force, dtype=float))
        low, high = self._bounds(time_step, forces)
        p = self.parameters
        if p.mode == "open_loop":
            if p.open_loop_length is not None:
                wanted = p.open_loop_length
            else:
                wanted = self._linearisation(self.target_depth)[0]
            length = min(max(wanted, low), high)
        else:
            feedforward, slope = self._linearisation(self.target_depth)
            bounds = sorted(((low - feedforward) / slope, (high - feedforward) / slope))
            correction = self.pid.step(
                self.target_depth,
                estimated_depth,
                time_step,
                minimum=bounds[0],
                maximum=bounds[1],
            )
            length = min(max(feedforward + slope * correction, low), high)
        self.length = length
        return length
