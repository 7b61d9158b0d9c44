"""The compiled plough engine (``solver.engine = "compiled"``): the adapter the run uses.

:class:`ReducedPlough` offers what :mod:`ploughsim.simulation` and
:mod:`ploughsim.cosimulation` use of :class:`ploughsim.engine.exudyn_adapter.ExudynPlough`
(``model``, ``settings``, ``vessel_motion``, the cylinder commands and their setters,
``last_evaluations``, ``current_time``, ``state``, ``run``), so the co-simulation step,
controllers, trench profile and recording run unchanged on either engine.

The equations of motion are those of :mod:`ploughsim.engine.reduced.equations` (eleven
joint coordinates, compiled), stepped by :mod:`ploughsim.engine.reduced.integrator`.
The loads come from :func:`ploughsim.model.loads.evaluate_loads`, the one set of laws
the steady solver and the recorder use (they call the compiled laws of
:mod:`ploughsim.laws`), so both engines see the same forces. Joint reactions are
recovered from the solved accelerations by Newton's law on the sub-tree beyond each
joint (docs/engine.md).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ploughsim.engine.exudyn_adapter import EngineSettings, EngineState, LastEvaluations
from ploughsim.engine.inputs import EngineInputs
from ploughsim.engine.reduced.equations import (
    ANCESTORS,
    centre_of_gravity_accelerations,
    generalised_forces,
    mass_matrix_and_bias,
    tree_kinematics,
)
from ploughsim.engine.reduced.integrator import AlphaCoefficients, GeneralisedAlpha, StepState
from ploughsim.model.geometry import COORDINATE_COUNT, SHOE_PITCH, Configuration, Pose
from ploughsim.model.loads import ARMS, SHOES, BodyMotion, body_constants, evaluate_loads

ENGINE_NAME = "ploughsim reduced-coordinate engine (numba)"


@dataclass(frozen=True)
class CompiledEngineSettings(EngineSettings):
    """Integrator settings of the compiled engine; stored with every result.

    ``hinges`` is kept for the deck's sake: in joint coordinates the hinges are exact.
    """

    def as_json(self) -> str:
        return json.dumps(
            {
                "engine": ENGINE_NAME,
                "integrator": "implicit generalised-alpha in 11 joint coordinates",
                "time_step_s": self.time_step,
                "duration_s": self.duration,
                "spectral_radius": self.spectral_radius,
                "newton_absolute_tolerance_N": self.newton_absolute_tolerance,
                "modified_newton": True,
                "hinges": "exact (joint coordinates)",
                "skid_shoes": "on pins with penalty pitch stops, or rigid (coordinate locked)",
            }
        )


def free_coordinates(geometry) -> np.ndarray:
    """Indices of the coordinates that move: all eleven, or nine with rigid shoes."""
    if geometry.shoe_mount == "rigid":
        return np.arange(SHOE_PITCH)
    return np.arange(COORDINATE_COUNT)


class ReducedPlough(EngineInputs):
    """The plough in joint coordinates, from a model and an initial configuration.

    Parameters are those of :class:`ploughsim.engine.exudyn_adapter.ExudynPlough`.
    """

    def __init__(
        self,
        model,
        initial,
        depth_cylinder_commands,
        vessel_start,
        floor,
        settings,
        vessel_motion=None,
    ):
        super().__init__(model, settings, vessel_start, depth_cylinder_commands, vessel_motion)
        self.floor = floor
        # the recorder asks the engine for loads it already evaluated; this engine keeps
        # none per element, so the recorder evaluates them (measured in the benchmark)
        self.last_evaluations = LastEvaluations()
        geometry = model.geometry
        self._pivot = np.asarray(geometry.pivot, float)
        self._hinges = np.array(geometry.hinges, float)
        self._pins = np.array(geometry.shoe_pins, float)
        self._constants = body_constants(geometry)
        self.free = free_coordinates(geometry)
        q = np.zeros(COORDINATE_COUNT)
        start = np.asarray(initial, float)
        q[: start.size] = start
        self._q_full = q
        rates = np.zeros(COORDINATE_COUNT)
        rates[0] = model.speed  # every body moves with the tow speed at the start
        self._rates_full = rates
        self.time = 0.0
        self.integrator = GeneralisedAlpha(
            self._residual,
            AlphaCoefficients.of(settings.spectral_radius),
            settings.newton_absolute_tolerance,
        )
        self._last: tuple | None = None  # kinematics and loads of the last residual
        accelerations = self._initial_accelerations()
        self._state = StepState(q[self.free], rates[self.free], accelerations, accelerations)
        self._reactions = self._joint_reactions(accelerations)

    # ---- equations -------------------------------------------------------------
    def _full(self, free_values: np.ndarray, template: np.ndarray) -> np.ndarray:
        full = template.copy()
        full[self.free] = free_values
        return full

    def _kinematics(self, q: np.ndarray, rates: np.ndarray):
        return tree_kinematics(q, rates, ANCESTORS, self._pivot, self._hinges, self._pins)

    def _loads(self, kinematics, time: float):
        positions, rotations, _, velocities, angular_velocities, _ = kinematics
        poses = [Pose(positions[b], rotations[b]) for b in range(6)]
        configuration = Configuration(
            poses[0], poses[1], (poses[2], poses[3]), (poses[4], poses[5])
        )
        motions = [BodyMotion(velocities[b], angular_velocities[b]) for b in range(6)]
        vessel_position, vessel_velocity = self.vessel_motion(time)
        return (
            configuration,
            motions,
            evaluate_loads(
                self.model,
                configuration,
                motions,
                self.floor,
                self.depth_cylinder_commands,
                vessel_position,
                vessel_velocity,
                self.steering_cylinder_commands,
            ),
        )

    def _equations(self, q_full, rates_full, time):
        kinematics = self._kinematics(q_full, rates_full)
        _, rotations, jacobians, _, angular_velocities, bias = kinematics
        constants = self._constants
        mass_matrix, velocity_forces = mass_matrix_and_bias(
            rotations,
            jacobians,
            angular_velocities,
            bias,
            constants.centres_of_gravity,
            constants.masses,
            constants.inertias,
        )
        configuration, motions, loads = self._loads(kinematics, time)
        forces = generalised_forces(jacobians, loads.force, loads.torque)
        self._last = (kinematics, configuration, motions, loads)
        return mass_matrix, velocity_forces, forces

    def _residual(self, q, rates, accelerations, time):
        q_full = self._full(q, self._q_full)
        rates_full = self._full(rates, np.zeros(COORDINATE_COUNT))
        mass_matrix, velocity_forces, forces = self._equations(q_full, rates_full, time)
        free = self.free
        full_accelerations = self._full(accelerations, np.zeros(COORDINATE_COUNT))
        return (mass_matrix @ full_accelerations + velocity_forces - forces)[free]

    def _initial_accelerations(self) -> np.ndarray:
        mass_matrix, velocity_forces, forces = self._equations(self._q_full, self._rates_full, 0.0)
        free = self.free
        return np.linalg.solve(mass_matrix[np.ix_(free, free)], (forces - velocity_forces)[free])

    def _joint_reactions(self, accelerations: np.ndarray):
        """Hinge forces (arm on frame) and pin forces (shoe on arm) [N], world, (2, 3) each.

        Newton's second law on the sub-tree beyond a joint: the joint's force on the
        sub-tree is the sum of m a_cg less the external loads on it, so the force the
        sub-tree exerts back is F_ext - m a_cg summed over the sub-tree.
        """
        kinematics, _, _, loads = self._last
        _, rotations, jacobians, _, angular_velocities, bias = kinematics
        constants = self._constants
        cg_accelerations = centre_of_gravity_accelerations(
            rotations,
            jacobians,
            angular_velocities,
            bias,
            constants.centres_of_gravity,
            self._full(accelerations, np.zeros(COORDINATE_COUNT)),
        )
        unbalanced = loads.force - constants.masses[:, None] * cg_accelerations
        pins = np.array([unbalanced[shoe] for shoe in SHOES])
        hinges = np.array(
            [unbalanced[arm] + unbalanced[shoe] for arm, shoe in zip(ARMS, SHOES, strict=True)]
        )
        return hinges, pins

    # ---- the adapter interface --------------------------------------------------
    def set_depth_cylinder_commands(self, lengths: tuple[float, float]) -> None:
        """Commanded depth-cylinder lengths (port, starboard) from the next step on [m]."""
        self.depth_cylinder_commands = tuple(float(v) for v in lengths)

    def set_steering_cylinder_commands(self, lengths: tuple[float, float]) -> None:
        """Commanded steering-cylinder lengths (port, starboard) from the next step on [m]."""
        self.steering_cylinder_commands = tuple(float(v) for v in lengths)

    def current_time(self) -> float:
        """Time of the state currently held by the engine [s]."""
        return self.time

    def state(self, time: float) -> EngineState:
        """The current state of every body (world frame) and the joint reactions."""
        q_full = self._full(self._state.q, self._q_full)
        rates_full = self._full(self._state.rates, np.zeros(COORDINATE_COUNT))
        positions, rotations, _, velocities, angular_velocities, _ = self._kinematics(
            q_full, rates_full
        )
        poses = [Pose(positions[b].copy(), rotations[b].copy()) for b in range(6)]
        motions = [BodyMotion(velocities[b].copy(), angular_velocities[b].copy()) for b in range(6)]
        configuration = Configuration(
            poses[0], poses[1], (poses[2], poses[3]), (poses[4], poses[5])
        )
        hinges, pins = self._reactions
        return EngineState(time, configuration, motions, hinges.copy(), pins.copy())

    def run(self, on_step: Callable[[EngineState], bool] | None) -> str | None:
        """Integrate to the end time, calling ``on_step`` before every step.

        Same contract as :meth:`ploughsim.engine.exudyn_adapter.ExudynPlough.run`.
        """
        step = self.settings.time_step
        steps = int(round(self.settings.duration / step))
        for index in range(steps):
            time = index * step
            if on_step is not None and not on_step(self.state(time)):
                return None
            result = self.integrator.advance(self._state, time, step)
            if result is None:
                return (
                    f"engine stopped: Newton did not converge at t = {time:.4f} s even on "
                    f"sub-steps of {step / 2**6:.2e} s"
                )
            self._state = result
            self.time = (index + 1) * step
            # the last residual of an accepted step is at the accepted state
            self._reactions = self._joint_reactions(result.accelerations)
        return None
