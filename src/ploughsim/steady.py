"""Steady towing on a flat or uniformly sloping bed, solved without time-stepping.

Every body translates at the tow speed along world x and nothing rotates, so the
velocity-dependent laws (friction, soil rate term, damping) are evaluated at that motion
and the problem is one of static equilibrium of the same mechanism under the same force
laws as the time-domain model (:mod:`ploughsim.model.loads`).

Unknowns: the nine generalised coordinates of :mod:`ploughsim.model.geometry` and the
commanded depth-cylinder length (the depth servo's set point, equal on both sides).
Equations: the nine generalised forces vanish (virtual work, Jacobians by central
differences of the forward kinematics) and the share depth equals the target. In steady
state the trench floor under the heel is at the tip's own depth (the tip cut it).
The vessel tow point is fixed ahead at a layback chosen from the towline's length.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ploughsim.deck.loader import Scenario
from ploughsim.model.assembly import PloughModel
from ploughsim.model.geometry import Configuration, configuration, depth_cylinder_length
from ploughsim.model.loads import ARM_PORT, ARM_STARBOARD, BodyMotion, LoadSet, evaluate_loads
from ploughsim.model.rotations import attitude_from_rotation, small_rotation_vector
from ploughsim.model.towline import CatenaryTowline

_STEP = 1e-6  # finite-difference step on the generalised coordinates [m or rad]


class SteadyStateError(RuntimeError):
    """The steady towing equilibrium could not be found."""


@dataclass(frozen=True)
class SteadyState:
    """Steady towing solution. Forces [N], lengths [m], angles [rad].

    ``skid_arm_joint_force`` is the force each skid arm puts on the steering frame at
    its hinge, in body-frame components (x forward, y port, z up), shape (2, 3).
    Cylinder forces are thrusts (positive in compression).
    """

    coordinates: np.ndarray
    depth_cylinder_command: float
    vessel_position: np.ndarray
    speed: float
    share_depth: float
    pitch: float
    roll: float
    yaw: float
    tow_force: float
    tow_force_vector: np.ndarray
    tow_force_vessel: float
    tow_angle: float
    skid_normal_force: np.ndarray
    skid_friction_force: np.ndarray
    heel_normal_force: float
    heel_friction_force: float
    skid_arm_joint_force: np.ndarray
    depth_cylinder_force: np.ndarray
    depth_cylinder_length: np.ndarray
    steering_cylinder_force: np.ndarray
    soil_force_static: float
    soil_force_rate: float
    share_vertical_force: float
    loads: LoadSet

    @property
    def soil_force_friction(self) -> float:
        """Friction part of the resistance: skids plus heel [N] (the 'mu W' term)."""
        return float(self.skid_friction_force.sum() + self.heel_friction_force)


def steady_floor(model: PloughModel, config: Configuration):
    """Trench floor in steady state: the bed's tangent plane at the tip, lowered to the tip.

    On a plane bed this is the floor of steady towing, parallel to the bed. On sandwaves
    or other features there is no steady state; the tangent plane is the floor a plough
    would have cut had the bed continued as it is at the tip, so the start is consistent
    (a floor following the waves would prop the heel on phantom crests).
    """
    tip = config.body.position
    slope_x, slope_y = model.seabed.gradient(float(tip[0]), float(tip[1]))
    tip_x, tip_y, tip_z = float(tip[0]), float(tip[1]), float(tip[2])
    return lambda x, y: tip_z + slope_x * (x - tip_x) + slope_y * (y - tip_y)


def _motions(speed: float) -> list[BodyMotion]:
    return [BodyMotion(np.array([speed, 0.0, 0.0]), np.zeros(3)) for _ in range(4)]


def _body_jacobians(model: PloughModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Translational and rotational Jacobians of every body's reference point, (4, 3, 9)."""
    linear = np.zeros((4, 3, q.size))
    angular = np.zeros((4, 3, q.size))
    for j in range(q.size):
        step = np.zeros(q.size)
        step[j] = _STEP
        plus = configuration(model.geometry, q + step)
        minus = configuration(model.geometry, q - step)
        for body, (pose_plus, pose_minus) in enumerate(
            zip(
                (plus.body, plus.frame, *plus.arms),
                (minus.body, minus.frame, *minus.arms),
                strict=True,
            )
        ):
            linear[body, :, j] = (pose_plus.position - pose_minus.position) / (2 * _STEP)
            angular[body, :, j] = small_rotation_vector(
                pose_plus.rotation @ pose_minus.rotation.T
            ) / (2 * _STEP)
    return linear, angular


def generalised_forces(loads: LoadSet, linear: np.ndarray, angular: np.ndarray) -> np.ndarray:
    """Q_j = sum over bodies of F . dp/dq_j + tau . dtheta/dq_j."""
    return np.einsum("bi,bij->j", loads.force, linear) + np.einsum(
        "bi,bij->j", loads.torque, angular
    )


def _initial_guess(model: PloughModel, vessel: np.ndarray) -> np.ndarray:
    """Kinematic start: share at the target depth, contacts loaded, line stretched.

    Every penalty law has a kink at first contact; starting with each contact already
    compressed by about its share of the weight keeps Newton on the smooth side.
    """
    deck = model.scenario.deck
    depth = deck.control.target_depth
    weight = model.geometry.total_submerged_weight
    skids, heel = deck.plough.skids, deck.plough.heel
    shoe_sinkage = weight / 3.0 / skids.contact_stiffness
    heel_sinkage = weight / 3.0 / heel.contact_stiffness
    resistance = model.heel_and_share.soil.resistance(depth, deck.vessel.speed)
    tow_estimate = skids.friction_coefficient * weight + resistance.forward
    length = deck.towline.length
    if hasattr(model.towline, "stiffness"):
        length += tow_estimate / model.towline.stiffness
    q = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, deck.control.steering_angle, 0.0, 0.0])
    # Place the plough, then move it back to the towline's layback and place it again
    # there: on a sloping bed the heights at the final position are what count.
    for _ in range(3):
        slope = model.seabed.gradient(float(q[0]), 0.0)[0]
        q[2] = model.seabed.height(float(q[0]), 0.0) - depth
        # bed-parallel, and nose up a little more to sink the heel
        q[4] = np.arctan(slope) + heel_sinkage / deck.plough.share.base_length
        for side in range(2):

            def shoe_below_bed(angle: float, side: int = side) -> float:
                trial = q.copy()
                trial[7 + side] = angle
                centre = (
                    configuration(model.geometry, trial)
                    .arms[side]
                    .point(model.geometry.shoe_centres[side])
                )
                return centre[2] - model.seabed.height(centre[0], centre[1]) + shoe_sinkage

            q[7 + side] = _root_nearest_zero(shoe_below_bed)
        bridle = configuration(model.geometry, q).body.point(model.geometry.tow_point)
        rise = vessel[2] - bridle[2]
        span = np.sqrt(max(length**2 - rise**2, 1.0))
        q[0] += vessel[0] - span - bridle[0]
    command = depth_cylinder_length(model.geometry, 0, q[7])
    return np.append(q, command)


def vessel_start(model: PloughModel) -> np.ndarray:
    """Vessel tow point at the start: a towline length ahead, at its height [m].

    Offshore the height is above the datum z = 0 (the sea surface is level whatever the
    bed does); onshore the winch stands on the ground, so it is above the ground there.
    """
    deck = model.scenario.deck
    x = float(deck.towline.length)
    height = model.vessel_tow_point_height
    if not model.seabed.submerged:
        height += float(model.seabed.height(x, 0.0))
    return np.array([x, 0.0, height])


def _root_nearest_zero(function, limit: float = 1.2, samples: int = 241) -> float:
    """Root of a scalar function of an arm angle, the one closest to zero [rad].

    The shoe height is not monotonic in the arm angle (the shoe swings through its lowest
    point), so the bracket is found by sampling first.
    """
    angles = np.linspace(-limit, limit, samples)
    values = np.array([function(a) for a in angles])
    changes = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if changes.size == 0:
        raise SteadyStateError("the skid shoe cannot reach the seabed at the target depth")
    best = changes[np.argmin(np.abs(angles[changes]))]
    return float(brentq(function, angles[best], angles[best + 1], xtol=1e-12))


#: Largest Newton step of the steady solve per unknown [m or rad].
MAXIMUM_NEWTON_STEP = 10.0
#: Wall-clock budget of the steady solve [s]: `check` and `run` must answer, not hang, on
#: a deck whose laws make each residual slow (the iteration count is capped as well).
STEADY_TIME_BUDGET = 30.0


def _damped_newton(residual, start: np.ndarray, tolerance: float = 1e-10, iterations: int = 60):
    """Newton's method with a finite-difference Jacobian and backtracking on |residual|.

    Plain quasi-Newton (MINPACK hybrd) stalls on the contact kinks; halving the step
    until the residual norm falls keeps every iterate near the smooth branch.
    """
    unknowns = start.copy()
    current = residual(unknowns)
    deadline = time.monotonic() + STEADY_TIME_BUDGET
    for _ in range(iterations):
        norm = np.linalg.norm(current)
        if norm < tolerance or time.monotonic() > deadline:
            break
        jacobian = np.empty((current.size, unknowns.size))
        for j in range(unknowns.size):
            step = np.zeros(unknowns.size)
            step[j] = 1e-7
            jacobian[:, j] = (residual(unknowns + step) - residual(unknowns - step)) / 2e-7
        try:
            direction = np.linalg.solve(jacobian, -current)
        except np.linalg.LinAlgError:
            # a singular Jacobian: some input swamps the others (a damping of 1e300, a line
            # kilometres long); the caller reports the equilibrium as not found
            break
        # A nearly singular Jacobian (a contact or the catenary at a kink) can ask for a
        # step of kilometres: cap it at MAXIMUM_NEWTON_STEP per unknown (m or rad), then
        # backtrack as usual.
        largest = float(np.max(np.abs(direction)))
        if largest > MAXIMUM_NEWTON_STEP:
            direction *= MAXIMUM_NEWTON_STEP / largest
        fraction = 1.0
        while fraction > 1e-4:
            trial = unknowns + fraction * direction
            try:
                trial_residual = residual(trial)
            except ValueError:  # a trial the laws cannot evaluate (line geometry): shorter
                fraction *= 0.5
                continue
            if np.linalg.norm(trial_residual) < norm:
                unknowns, current = trial, trial_residual
                break
            fraction *= 0.5
        else:
            break
    return unknowns, current


def _start_failure(model: PloughModel, start, vessel, error: ValueError) -> SteadyStateError:
    """Why the laws cannot be evaluated at the start, naming the deck key where one is to
    blame: a hanging line whose vessel end is below the bridle has no catenary."""
    bridle = configuration(model.geometry, start[:9]).body.point(model.geometry.tow_point)
    if isinstance(model.towline, CatenaryTowline) and vessel[2] < bridle[2]:
        return SteadyStateError(
            f"vessel.tow_point_height: a {model.scenario.deck.towline.kind} towline needs the "
            f"vessel's tow point at or above the plough's bridle (z = {bridle[2]:.2f} m at "
            f"the start); it is at z = {vessel[2]:.2f} m"
        )
    return SteadyStateError(f"the start cannot be evaluated: {error}")


def steady_state(scenario: Scenario, model: PloughModel | None = None) -> SteadyState:
    """Solve steady towing at the vessel speed for the scenario's target depth.

    Raises
    ------
    SteadyStateError
        If the equilibrium cannot be found (for example the plough cannot stay on its skids).
    """
    model = model or PloughModel.from_scenario(scenario)
    deck = scenario.deck
    speed = deck.vessel.speed
    vessel = vessel_start(model)
    motions = _motions(speed)
    target = deck.control.target_depth
    weight = model.geometry.total_submerged_weight
    scale = np.array([weight] * 3 + [weight * 10.0] * 4 + [weight] * 2)

    def loads_at(unknowns: np.ndarray) -> tuple[LoadSet, Configuration]:
        q, command = unknowns[:9], unknowns[9]
        config = configuration(model.geometry, q)
        loads = evaluate_loads(
            model,
            config,
            motions,
            steady_floor(model, config),
            (command, command),
            vessel,
            motions[0].velocity * 0,
        )
        return loads, config

    def residual(unknowns: np.ndarray) -> np.ndarray:
        loads, _ = loads_at(unknowns)
        linear, angular = _body_jacobians(model, unknowns[:9])
        forces = generalised_forces(loads, linear, angular) / scale
        return np.append(forces, (loads.parts["share_depth"] - target) / target)

    start = _initial_guess(model, vessel)
    try:
        unknowns, remainder = _damped_newton(residual, start)
    except ValueError as error:  # a law that cannot be evaluated at the start itself
        raise _start_failure(model, start, vessel, error) from None
    if not np.all(np.isfinite(remainder)) or np.max(np.abs(remainder)) > 1e-8:
        raise SteadyStateError(
            "steady towing equilibrium not found: largest scaled residual "
            f"{np.max(np.abs(remainder)):.3g} (the plough may not stay on its skids and heel)"
        )
    loads, config = loads_at(unknowns)
    if min(loads.parts["skid_normal_force"]) <= 0.0 or loads.parts["heel_normal_force"] <= 0.0:
        raise SteadyStateError("no steady towing on skids and heel: a contact has lifted off")
    return _package(model, unknowns, loads, config, vessel, speed)


def _package(model, unknowns, loads, config, vessel, speed) -> SteadyState:
    parts = loads.parts
    roll, pitch, yaw = attitude_from_rotation(config.body.rotation)
    tow = np.asarray(parts["tow_force_vector"])
    # Arm in equilibrium: the frame's force on it balances every other load, so the
    # arm's force on the frame equals the sum of the other loads on the arm.
    joint = np.array(
        [config.body.rotation.T @ loads.force[arm] for arm in (ARM_PORT, ARM_STARBOARD)]
    )
    return SteadyState(
        coordinates=unknowns[:9],
        depth_cylinder_command=float(unknowns[9]),
        vessel_position=vessel,
        speed=speed,
        share_depth=float(parts["share_depth"]),
        pitch=pitch,
        roll=roll,
        yaw=yaw,
        tow_force=float(np.linalg.norm(tow)),
        tow_force_vector=tow,
        tow_force_vessel=float(parts["tow_force_vessel"]),
        tow_angle=float(np.arctan2(tow[2], np.hypot(tow[0], tow[1]))),
        skid_normal_force=np.array(parts["skid_normal_force"]),
        skid_friction_force=np.array(parts["skid_friction_force"]),
        heel_normal_force=float(parts["heel_normal_force"]),
        heel_friction_force=float(parts["heel_friction_force"]),
        skid_arm_joint_force=joint,
        depth_cylinder_force=np.array(parts["depth_cylinder_force"]),
        depth_cylinder_length=np.array(parts["depth_cylinder_length"]),
        steering_cylinder_force=np.array(parts["steering_cylinder_force"]),
        soil_force_static=float(parts["soil_force_static"]),
        soil_force_rate=float(parts["soil_force_rate"]),
        share_vertical_force=float(parts["share_vertical_force"]),
        loads=loads,
    )
