"""Steady towing on a flat or uniformly sloping bed, solved without time-stepping.

Every body translates at the tow speed along world x and nothing rotates, so the
velocity-dependent laws (friction, soil rate term, damping) are evaluated at that motion
and the problem is one of static equilibrium of the same mechanism under the same force
laws as the time-domain model (:mod:`ploughsim.model.loads`).

Unknowns: the generalised coordinates of :mod:`ploughsim.model.geometry` (eleven with
pivoting shoes; nine when the shoe pitch is held, see
:attr:`~ploughsim.model.geometry.MechanismGeometry.shoe_pitch_is_free`) and the
commanded depth-cylinder length (the depth servo's set point, equal on both sides).
Equations: the generalised forces vanish (virtual work, Jacobians by central
differences of the forward kinematics) and the share depth equals the target. In steady
state the trench floor under the heel is at the tip's own depth (the tip cut it).
The vessel tow point is ahead at a layback chosen from the towline's length and moves
at the tow speed like the plough, so the towline's damping sees no closing rate and the
time-domain run starts in the same equilibrium.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ploughsim.build.plough_model import build_plough_model
from ploughsim.deck.loader import Scenario
from ploughsim.model.assembly import PloughModel
from ploughsim.model.geometry import (
    COORDINATE_COUNT,
    SHOE_PITCH,
    Configuration,
    configuration,
    depth_cylinder_length,
)
from ploughsim.model.loads import (
    ARMS,
    BODY_COUNT,
    SHOES,
    BodyMotion,
    LoadSet,
    evaluate_loads,
)
from ploughsim.model.rotations import attitude_from_rotation, small_rotation_vector
from ploughsim.model.towline import CatenaryTowline

_STEP = 1e-6  # finite-difference step on the generalised coordinates [m or rad]


class SteadyStateError(RuntimeError):
    """The steady towing equilibrium could not be found."""


@dataclass(frozen=True)
class SteadyState:
    """Steady towing solution. Forces [N], lengths [m], angles [rad].

    ``skid_arm_joint_force`` is the force each skid arm puts on the steering frame at
    its hinge and ``shoe_pin_force`` the force each shoe puts on its arm at the pin, in
    body-frame components (x forward, y port, z up), shape (2, 3). ``shoe_pitch`` is
    relative to the arm, nose down positive. Sinkages are the deepest contact point's
    penetration. Cylinder forces are thrusts (positive in compression).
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
    heel_sinkage: float
    skid_sinkage: np.ndarray
    skid_arm_joint_force: np.ndarray
    shoe_pin_force: np.ndarray
    shoe_pitch: np.ndarray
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
    return [BodyMotion(np.array([speed, 0.0, 0.0]), np.zeros(3)) for _ in range(BODY_COUNT)]


def _body_jacobians(
    model: PloughModel, q: np.ndarray, free: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Translational and rotational Jacobians of every body's reference point.

    Columns for the coordinates ``free`` (indices into q), shape (6, 3, len(free)).
    """
    linear = np.zeros((BODY_COUNT, 3, free.size))
    angular = np.zeros((BODY_COUNT, 3, free.size))
    for j, coordinate in enumerate(free):
        step = np.zeros(q.size)
        step[coordinate] = _STEP
        plus = configuration(model.geometry, q + step)
        minus = configuration(model.geometry, q - step)
        for body, (pose_plus, pose_minus) in enumerate(zip(plus.poses, minus.poses, strict=True)):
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
    depth = model.control.target_depth
    weight = model.geometry.total_submerged_weight
    skids = model.skids
    shoe_sinkage = weight / 3.0 / skids.contact_stiffness
    heel_sinkage = weight / 3.0 / model.heel_contact_stiffness
    resistance = model.heel_and_share.soil.resistance(depth, model.speed)
    tow_estimate = skids.friction_coefficient * weight + resistance.forward
    length = model.towline_settings.length
    if hasattr(model.towline, "stiffness"):
        length += tow_estimate / model.towline.stiffness
    q = np.zeros(COORDINATE_COUNT)
    q[6] = model.control.steering_angle
    geometry = model.geometry
    # Place the plough, then move it back to the towline's layback and place it again
    # there: on a sloping bed the heights at the final position are what count.
    for _ in range(3):
        slope = model.seabed.gradient(float(q[0]), 0.0)[0]
        q[2] = model.seabed.height(float(q[0]), 0.0) - depth
        # bed-parallel, and nose up a little more to sink the heel
        q[4] = np.arctan(slope) + heel_sinkage / model.share_base_length
        for side in range(2):

            def with_arm_angle(angle: float, side: int = side) -> np.ndarray:
                trial = q.copy()
                trial[7 + side] = angle
                if geometry.shoe_pitch_is_free:  # the shoe lies flat on the bed at its pin
                    pin = configuration(geometry, trial).shoes[side].position
                    bed_slope = model.seabed.gradient(float(pin[0]), float(pin[1]))[0]
                    # body pitch is nose up, arm and shoe angles nose down
                    trial[SHOE_PITCH + side] = trial[4] - np.arctan(bed_slope) - angle
                return trial

            def shoe_below_bed(angle: float, side: int = side) -> float:
                centre = (
                    configuration(geometry, with_arm_angle(angle, side))
                    .shoes[side]
                    .point(geometry.shoe_points[side].mean(axis=0))
                )
                return centre[2] - model.seabed.height(centre[0], centre[1]) + shoe_sinkage

            q[:] = with_arm_angle(_root_nearest_zero(shoe_below_bed), side)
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
    x = float(model.towline_settings.length)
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


def _damped_newton(
    residual,
    start: np.ndarray,
    tolerance: float = 1e-10,
    iterations: int = 60,
    forward_differences: bool = False,
):
    """Newton's method with a finite-difference Jacobian and backtracking on |residual|.

    Plain quasi-Newton (MINPACK hybrd) stalls on the contact kinks; halving the step
    until the residual norm falls keeps every iterate near the smooth branch. Where no
    fraction of the Newton step lowers the residual (a kink makes the finite-difference
    Jacobian point the wrong way), Levenberg-Marquardt steps of growing damping, which
    turn towards steepest descent, are tried before giving up.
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
            if forward_differences:  # one residual per column, not two
                jacobian[:, j] = (residual(unknowns + step) - current) / 1e-7
            else:
                jacobian[:, j] = (residual(unknowns + step) - residual(unknowns - step)) / 2e-7
        try:
            newton = np.linalg.solve(jacobian, -current)
        except np.linalg.LinAlgError:  # a coordinate nothing loads (a shoe off the bed)
            newton = np.linalg.lstsq(jacobian, -current, rcond=None)[0]
        if not np.all(np.isfinite(newton)):  # laws that overflow: no step to take
            break
        accepted = _first_decrease(residual, unknowns, newton, norm)
        if accepted is None:
            accepted = _levenberg_marquardt_step(residual, unknowns, jacobian, current, norm)
        if accepted is None:
            break
        unknowns, current = accepted
    return unknowns, current


def _levenberg_marquardt_step(residual, unknowns, jacobian, current, norm: float):
    """The first Levenberg-Marquardt step, damping 1e-3 up to 1e6, that lowers |residual|.

    Growing damping turns the step from Gauss-Newton towards steepest descent. Returns
    (unknowns, residual) there, or None.
    """
    normal = jacobian.T @ jacobian
    gradient = jacobian.T @ current
    for damping in 10.0 ** np.arange(-3.0, 7.0):
        levenberg = normal + damping * np.diag(np.diag(normal))
        try:
            step = np.linalg.solve(levenberg, -gradient)
        except np.linalg.LinAlgError:
            continue
        accepted = _first_decrease(residual, unknowns, step, norm)
        if accepted is not None:
            return accepted
    return None


def _first_decrease(residual, unknowns: np.ndarray, direction: np.ndarray, norm: float):
    """The first of the steps 1, 1/2, 1/4, ... along ``direction`` that lowers |residual|.

    Returns (unknowns, residual) there, or None below a fraction of 1e-4.
    """
    # A nearly singular Jacobian (a contact or the catenary at a kink) can ask for a
    # step of kilometres: cap it at MAXIMUM_NEWTON_STEP per unknown (m or rad).
    largest = float(np.max(np.abs(direction)))
    if largest > MAXIMUM_NEWTON_STEP:
        direction = direction * (MAXIMUM_NEWTON_STEP / largest)
    fraction = 1.0
    while fraction > 1e-4:
        trial = unknowns + fraction * direction
        try:
            trial_residual = residual(trial)
        except ValueError:  # a trial the laws cannot evaluate (line geometry): shorter
            fraction *= 0.5
            continue
        if np.linalg.norm(trial_residual) < norm:
            return trial, trial_residual
        fraction *= 0.5
    return None


def _start_failure(model: PloughModel, start, vessel, error: ValueError) -> SteadyStateError:
    """Why the laws cannot be evaluated at the start, naming the deck key where one is to
    blame: a hanging line whose vessel end is below the bridle has no catenary."""
    bridle = configuration(model.geometry, start[:9]).body.point(model.geometry.tow_point)
    if isinstance(model.towline, CatenaryTowline) and vessel[2] < bridle[2]:
        return SteadyStateError(
            f"vessel.tow_point_height: a {model.towline_settings.kind} towline needs the "
            f"vessel's tow point at or above the plough's bridle (z = {bridle[2]:.2f} m at "
            f"the start); it is at z = {vessel[2]:.2f} m"
        )
    return SteadyStateError(f"the start cannot be evaluated: {error}")


def steady_state(
    scenario: Scenario,
    model: PloughModel | None = None,
    initial: SteadyState | None = None,
    forward_differences: bool = False,
) -> SteadyState:
    """Solve steady towing at the vessel speed for the scenario's target depth.

    ``initial``, a solution of a nearby scenario (another depth, speed, soil or slope),
    is the Newton start instead of the kinematic guess, which costs about half of a cold
    solve; if Newton fails from it, the kinematic guess is tried as usual.

    ``forward_differences`` takes Newton's Jacobian by forward instead of central
    differences: half the residual evaluations per Newton step (measured, the route
    benchmark's table 16.5 s -> 10.2 s), a Jacobian error of about 1e-7 instead of
    1e-14 relative, so Newton may take another step, but it stops at the same residual
    (1e-10 scaled), so the equilibrium is the same within that tolerance.

    Raises
    ------
    SteadyStateError
        If the equilibrium cannot be found (for example the plough cannot stay on its skids).
    """
    model = model or build_plough_model(scenario)  # the model's values count, not the deck's
    vessel = vessel_start(model)
    motions = _motions(model.speed)
    free = _free_coordinates(model)
    if initial is not None:
        start = np.append(initial.coordinates, initial.depth_cylinder_command)
        try:
            return _solve_from(model, start, vessel, motions, free, forward_differences)
        except (SteadyStateError, ValueError, ArithmeticError):  # the cold start decides
            pass
    return _solve_from(
        model, _initial_guess(model, vessel), vessel, motions, free, forward_differences
    )


def _solve_from(model, start, vessel, motions, free, forward_differences=False) -> SteadyState:
    """Newton from ``start`` (coordinates and depth-cylinder command) to equilibrium."""
    speed = model.speed
    target = model.control.target_depth
    weight = model.geometry.total_submerged_weight
    # forces, then moments about a few metres (x 10), then the arms' and shoes' moments
    scale = np.array([weight] * 3 + [weight * 10.0] * 4 + [weight] * 4)
    held = start[:COORDINATE_COUNT].copy()  # the held shoe pitches (zero) stay as they are

    def coordinates(unknowns: np.ndarray) -> np.ndarray:
        q = held.copy()
        q[free] = unknowns[:-1]
        return q

    def loads_at(unknowns: np.ndarray) -> tuple[LoadSet, Configuration]:
        q, command = coordinates(unknowns), unknowns[-1]
        config = configuration(model.geometry, q)
        loads = evaluate_loads(
            model,
            config,
            motions,
            steady_floor(model, config),
            (command, command),
            vessel,
            motions[0].velocity,  # the vessel tows at the plough's speed
        )
        return loads, config

    def residual(unknowns: np.ndarray) -> np.ndarray:
        loads, _ = loads_at(unknowns)
        linear, angular = _body_jacobians(model, coordinates(unknowns), free)
        forces = generalised_forces(loads, linear, angular) / scale[free]
        return np.append(forces, (loads.parts["share_depth"] - target) / target)

    try:
        unknowns, remainder = _damped_newton(
            residual, np.append(start[free], start[-1]), forward_differences=forward_differences
        )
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
    skids = model.skids
    if not skids.cylinder_minimum_length <= unknowns[-1] <= skids.cylinder_maximum_length:
        raise SteadyStateError(
            f"the depth cylinders would have to be {unknowns[-1]:.3f} m long, outside their "
            f"stroke of {skids.cylinder_minimum_length:g} m to "
            f"{skids.cylinder_maximum_length:g} m"
        )
    full = np.append(coordinates(unknowns), unknowns[-1])
    return _package(model, full, loads, config, vessel, speed)


def _free_coordinates(model: PloughModel) -> np.ndarray:
    """Indices of the coordinates equilibrium determines (the shoe pitch only if free)."""
    count = COORDINATE_COUNT if model.geometry.shoe_pitch_is_free else SHOE_PITCH
    return np.arange(count)


def _package(model, unknowns, loads, config, vessel, speed) -> SteadyState:
    parts = loads.parts
    roll, pitch, yaw = attitude_from_rotation(config.body.rotation)
    tow = np.asarray(parts["tow_force_vector"])
    to_body = config.body.rotation.T
    # Shoe and arm in equilibrium: the arm's force on a shoe balances every other load
    # on the shoe, so the shoe's force on the arm at the pin is their sum; likewise the
    # arm's force on the frame is the sum of the other loads on the arm and its shoe.
    pin = np.array([to_body @ loads.force[shoe] for shoe in SHOES])
    joint = np.array([to_body @ loads.force[arm] + pin[side] for side, arm in enumerate(ARMS)])
    return SteadyState(
        coordinates=unknowns[:COORDINATE_COUNT],
        depth_cylinder_command=float(unknowns[COORDINATE_COUNT]),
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
        heel_sinkage=float(parts["heel_sinkage"]),
        skid_sinkage=np.array(parts["skid_sinkage"]),
        skid_arm_joint_force=joint,
        shoe_pin_force=pin,
        shoe_pitch=np.array(parts["shoe_pitch"]),
        depth_cylinder_force=np.array(parts["depth_cylinder_force"]),
        depth_cylinder_length=np.array(parts["depth_cylinder_length"]),
        steering_cylinder_force=np.array(parts["steering_cylinder_force"]),
        soil_force_static=float(parts["soil_force_static"]),
        soil_force_rate=float(parts["soil_force_rate"]),
        share_vertical_force=float(parts["share_vertical_force"]),
        loads=loads,
    )
