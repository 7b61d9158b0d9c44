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

from ploughsim.engine.coupled_towline import CoupledDynamicTowline
from ploughsim.engine.exudyn_adapter import EngineSettings, EngineState, LastEvaluations
from ploughsim.engine.inputs import EngineInputs
from ploughsim.engine.moordyn_line import moordyn_c_step
from ploughsim.engine.reduced.co_simulated_steps import (
    DONE,
    PYTHON_STATE,
)
from ploughsim.engine.reduced.co_simulated_steps import (
    _needs_python as needs_python_state,  # the compiled call's own test of a state
)
from ploughsim.engine.reduced.co_simulated_steps import (
    co_simulated_steps as compiled_co_simulated_steps,
)
from ploughsim.engine.reduced.compiled_step import advance as compiled_advance
from ploughsim.engine.reduced.compiled_step import iteration_storage
from ploughsim.engine.reduced.dynamic_line_steps import (
    FORCES,
    MOORDYN_FAILED,
    SCRATCH,
    dynamic_line_steps,
)
from ploughsim.engine.reduced.equations import (
    ANCESTORS,
    generalised_forces,
    joint_reactions,
    mass_matrix_and_bias,
    tree_kinematics,
)
from ploughsim.engine.reduced.evaluations import CompiledEvaluations
from ploughsim.engine.reduced.integrator import (
    MAXIMUM_HALVINGS,
    AlphaCoefficients,
    GeneralisedAlpha,
    StepState,
)
from ploughsim.engine.reduced.plough_loads import (
    LINE_COUNT,
    LINE_FORCE,
    LINE_HELD,
    LINE_PAYOUT,
    LINE_START_FORCE,
    compiled_case,
    law_parameters,
    load_model_arrays,
)
from ploughsim.engine.reduced.plough_loads import bridle_motion as compiled_bridle_motion
from ploughsim.engine.reduced.soil_track import CompiledSoilTrack
from ploughsim.model.geometry import COORDINATE_COUNT, SHOE_PITCH, Configuration, Pose
from ploughsim.model.loads import BodyMotion, body_constants, evaluate_loads
from ploughsim.model.trench import TrenchProfile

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


def locked_coordinates(geometry) -> np.ndarray:
    """Which of the eleven coordinates are held: the shoe pitches of rigid shoes."""
    locked = np.zeros(COORDINATE_COUNT, dtype=bool)
    if geometry.shoe_mount == "rigid":
        locked[SHOE_PITCH:] = True
    return locked


class ReducedPlough(EngineInputs):
    """The plough in joint coordinates, from a model and an initial configuration.

    Parameters are those of :class:`ploughsim.engine.exudyn_adapter.ExudynPlough`. Where
    every law of the model has a compiled form and the heel bears on a
    :class:`~ploughsim.model.trench.TrenchProfile`, each step is one compiled call
    (:mod:`ploughsim.engine.reduced.compiled_step`); otherwise the same integrator runs
    in Python with :func:`~ploughsim.model.loads.evaluate_loads` as its load function.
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
        # the recorder asks the engine for the element loads it already evaluated: the
        # compiled step hands them over; the Python load path keeps none
        self.last_evaluations = LastEvaluations()
        self._current: tuple | None = None  # kinematics of the current state, once
        geometry = model.geometry
        constants = self._constants = body_constants(geometry)
        self.locked = locked_coordinates(geometry)
        self._tow_point = np.asarray(geometry.tow_point, float)
        self._tree = (
            ANCESTORS,
            np.asarray(geometry.pivot, float),
            np.array(geometry.hinges, float),
            np.array(geometry.shoe_pins, float),
        )
        q = np.zeros(COORDINATE_COUNT)
        start = np.asarray(initial, float)
        q[: start.size] = start
        rates = np.zeros(COORDINATE_COUNT)
        rates[0] = model.speed  # every body moves with the tow speed at the start
        self.time = 0.0
        self.coefficients = AlphaCoefficients.of(settings.spectral_radius)
        self.integrator = GeneralisedAlpha(
            self._residual, self.coefficients, settings.newton_absolute_tolerance
        )
        self._last: tuple | None = None  # kinematics and loads of the last residual
        mass_matrix, velocity_forces, forces = self._equations(q, rates, 0.0)
        free = ~self.locked
        accelerations = np.zeros(COORDINATE_COUNT)
        accelerations[free] = np.linalg.solve(
            mass_matrix[np.ix_(free, free)], (forces - velocity_forces)[free]
        )
        self._state = StepState(q, rates, accelerations, accelerations.copy())
        self._start = self._state  # kept for benchmarks/compiled_engine_speed.py's floor
        self._reactions = self._joint_reactions(accelerations)
        self.trench = getattr(floor, "__self__", None)
        self.compiled = compiled_case(model) and isinstance(self.trench, TrenchProfile)
        self.soil_track = None
        if self.compiled:
            self.last_evaluations = CompiledEvaluations()
            self._system = (
                *self._tree,
                constants.centres_of_gravity,
                constants.masses,
                constants.inertias,
                self.locked,
                load_model_arrays(geometry, constants),
                law_parameters(model),
                np.ascontiguousarray(model.heel_and_share.seabed.table, dtype=float),
            )
            # an along-track soil: its law starts and rows (empty without one), which
            # the compiled co-simulation reads at every step (soil_track.set_soil_row)
            self.soil_track = CompiledSoilTrack.of(model.heel_and_share.soil)
            self._system = (*self._system, *CompiledSoilTrack.arrays(self.soil_track))
            k = self.coefficients
            self._coefficients = np.array([k.alpha_m, k.alpha_f, k.gamma, k.beta])
            # the kept iteration matrix's LU factors, its step and its row interchanges
            self._matrix, self._matrix_step = iteration_storage(COORDINATE_COUNT)
            self.work = np.zeros(5, dtype=np.int64)

    # ---- equations -------------------------------------------------------------
    def _kinematics(self, q: np.ndarray, rates: np.ndarray):
        return tree_kinematics(q, rates, *self._tree)

    def _loads(self, kinematics, time: float):
        positions, rotations, _, velocities, angular_velocities, _ = kinematics
        poses = [Pose(positions[b], rotations[b]) for b in range(6)]
        configuration = Configuration(
            poses[0], poses[1], (poses[2], poses[3]), (poses[4], poses[5])
        )
        motions = [BodyMotion(velocities[b], angular_velocities[b]) for b in range(6)]
        vessel_position, vessel_velocity = self.vessel_motion(time)
        return evaluate_loads(
            self.model,
            configuration,
            motions,
            self.floor,
            self.depth_cylinder_commands,
            vessel_position,
            vessel_velocity,
            self.steering_cylinder_commands,
        )

    def _equations(self, q, rates, time):
        kinematics = self._kinematics(q, rates)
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
        loads = self._loads(kinematics, time)
        forces = generalised_forces(jacobians, loads.force, loads.torque)
        self._last = (kinematics, loads.force)
        return mass_matrix, velocity_forces, forces

    def _residual(self, q, rates, accelerations, time):
        mass_matrix, velocity_forces, forces = self._equations(q, rates, time)
        result = mass_matrix @ accelerations + velocity_forces - forces
        result[self.locked] = accelerations[self.locked]  # a held coordinate stays put
        return result

    def _joint_reactions(self, accelerations: np.ndarray):
        """Hinge forces (arm on frame) and pin forces (shoe on arm) at the last residual."""
        (_, rotations, jacobians, _, angular_velocities, bias), forces = self._last
        constants = self._constants
        return joint_reactions(
            rotations,
            jacobians,
            angular_velocities,
            bias,
            constants.centres_of_gravity,
            constants.masses,
            forces,
            accelerations,
        )

    def _step_inputs(self, time: float, step: float) -> tuple:
        """The compiled step's inputs: trench, commands, line and vessel for this step."""
        trench = self.trench
        start_position, start_velocity = self.vessel_motion(time)
        end_position, end_velocity = self.vessel_motion(time + step)
        return (
            trench.columns,
            trench.count,
            float(trench.slope),
            np.array([*self.depth_cylinder_commands, *self.steering_cylinder_commands]),
            self.line_vector(),
            np.array([start_position, start_velocity, end_position, end_velocity], float),
            np.array([time, step]),
        )

    def line_vector(self) -> np.ndarray:
        """The compiled loads' ``line`` vector (``LINE_*`` of
        :mod:`~ploughsim.engine.reduced.plough_loads`) for the coming step: the elastic
        line's stiffness, length, damping and payout rate, or the dynamic line's force of
        the last exchange (held over the step) and its force at the current state."""
        line = self.model.towline
        vector = np.zeros(LINE_COUNT)
        if isinstance(line, CoupledDynamicTowline):
            vector[LINE_HELD] = 1.0
            vector[LINE_FORCE : LINE_FORCE + 3] = line.force
            vector[LINE_START_FORCE : LINE_START_FORCE + 3] = line.force_at_state
        else:
            vector[: LINE_PAYOUT + 1] = (
                line.stiffness,
                line.unstretched_length,
                line.damping,
                line.payout_rate,
            )
        return vector

    def bridle_motion(self) -> tuple[np.ndarray, np.ndarray]:
        """World position and velocity of the bridle at the current state [m, m/s]
        (:func:`~ploughsim.engine.reduced.plough_loads.bridle_motion`)."""
        positions, rotations, velocities, angular_velocities = self._current_kinematics(True)
        return compiled_bridle_motion(
            positions[0],
            rotations[0],
            velocities[0],
            angular_velocities[0],
            self._tow_point,
        )

    def _advance(self, time: float, step: float) -> bool:
        """Take one step from ``time``; False when even its sub-steps do not converge."""
        if not self.compiled:
            result = self.integrator.advance(self._state, time, step)
            if result is None:
                return False
            self._state = result
            self._current = None
            self._reactions = self._joint_reactions(result.accelerations)
            return True
        self._update_soil_track()
        state = self._state
        packed = np.array([state.q, state.rates, state.accelerations, state.algorithmic])
        converged, packed, hinges, pins, elements = compiled_advance(
            self._system,
            self._step_inputs(time, step),
            packed,
            time,
            step,
            self._coefficients,
            float(self.settings.newton_absolute_tolerance),
            self._matrix,
            self._matrix_step,
            self.work,
        )
        if not converged:
            return False
        self._state = StepState(packed[0], packed[1], packed[2], packed[3])
        self._reactions = (hinges, pins)
        self._current = None
        positions, _, velocities = self._current_kinematics()
        self.last_evaluations.update(elements, positions, velocities)
        return True

    def _update_soil_track(self) -> None:
        """An along-track soil: its law at the share tip's current x into the kernel's
        ``laws`` (:mod:`ploughsim.engine.reduced.soil_track`)."""
        if self.soil_track is not None:
            self.soil_track.update(self._system[9], float(self._current_kinematics()[0][0][0]))

    def _current_kinematics(self, full: bool = False) -> tuple:
        """Positions, velocities (and with ``full`` the rotations and angular velocities)
        of the current state, computed once per accepted state."""
        if self._current is None:
            positions, rotations, _, velocities, angular_velocities, _ = self._kinematics(
                self._state.q, self._state.rates
            )
            self._current = (positions, rotations, velocities, angular_velocities)
        positions, rotations, velocities, angular_velocities = self._current
        if full:
            return positions, rotations, velocities, angular_velocities
        return positions, rotations, velocities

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
        positions, rotations, velocities, angular_velocities = self._current_kinematics(True)
        poses = [Pose(positions[b], rotations[b]) for b in range(6)]
        motions = [BodyMotion(velocities[b], angular_velocities[b]) for b in range(6)]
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
            if not self._advance(time, step):
                return non_convergence(time, step)
            self.time = (index + 1) * step
        return None

    def co_simulated_steps(self, first_index: int, count: int, co_simulation: tuple) -> tuple:
        """Up to ``count`` steps from the current state in one compiled call, each with the
        co-simulation of :func:`~ploughsim.engine.reduced.co_simulated_steps.
        co_simulated_steps` before it (``co_simulation``: its trench count, vessel,
        works, last powers, their time and checks arrays, updated in place, then the block
        of rows, its count, the steps between recorded instants, the held values and the
        route).

        A dynamic (MoorDyn) line is exchanged with before every step, as the Python path's
        co-simulation does (:meth:`_steps_with_dynamic_line`).

        Returns (steps taken, how the call ended); the engine holds the state reached.
        """
        if isinstance(self.model.towline, CoupledDynamicTowline):
            return self._steps_with_dynamic_line(first_index, count, co_simulation)
        return self._compiled_steps(first_index, count, co_simulation)

    def _steps_with_dynamic_line(
        self, first_index: int, count: int, co_simulation: tuple
    ) -> tuple[int, int]:
        """Up to ``count`` steps, the MoorDyn line advanced before each from the state at
        its start, its force held over the step: the staggered exchange of
        :meth:`ploughsim.cosimulation.step.CoSimulationStep.advance`, with the
        co-simulation compiled. MoorDyn-C is called from the compiled loop
        (:mod:`~ploughsim.engine.reduced.dynamic_line_steps`), or, where its library
        cannot be found, from Python between single compiled steps.
        """
        moordyn_step = moordyn_c_step()
        if moordyn_step is None:
            return self._steps_exchanging_in_python(first_index, count, co_simulation)
        coupled = self.model.towline
        exchange = np.zeros((4, 6))
        arguments = self._co_simulation_arguments(first_index, count, co_simulation)
        line = arguments[5]
        taken, ending, packed, hinges, pins, elements = dynamic_line_steps(
            moordyn_step,
            coupled.line.system_address(),
            coupled.line.water_depth,
            exchange,
            self._tow_point,
            *arguments,
        )
        if exchange[SCRATCH, 2] >= 0.0:  # the line's last exchange, for the Python side
            coupled.exchanged(
                float(exchange[SCRATCH, 2]),
                line[LINE_FORCE : LINE_FORCE + 3],
                line[LINE_START_FORCE : LINE_START_FORCE + 3],
                exchange[FORCES, 3:],
            )
        if ending == MOORDYN_FAILED:
            raise RuntimeError(f"MoorDyn step failed with code {int(exchange[SCRATCH, 0])}")
        self._take_steps(first_index, taken, packed, hinges, pins, elements)
        return taken, ending

    def _steps_exchanging_in_python(
        self, first_index: int, count: int, co_simulation: tuple
    ) -> tuple[int, int]:
        """:meth:`_steps_with_dynamic_line` with MoorDyn called from Python, then one
        compiled step at a time; a state the compiled co-simulation would hand back to
        Python goes back before the line is advanced, as there."""
        line, time_step = self.model.towline, self.settings.time_step
        trench_count, checks, every = co_simulation[0], co_simulation[5], co_simulation[8]
        x_column = self.trench.columns[0]
        for taken in range(count):
            index = first_index + taken
            time = index * time_step
            positions, rotations, velocities = self._current_kinematics()
            elements = self.last_evaluations.elements
            stations = int(trench_count[0])  # the compiled calls' count, ahead of the profile's
            full = stations == x_column.shape[0] and positions[0, 0] > x_column[stations - 1]
            recorded = index % every == 0  # the row is Python's, as in dynamic_line_steps
            if (
                recorded
                or full
                or needs_python_state(positions, rotations, velocities, elements, checks)
            ):
                return taken, PYTHON_STATE
            line.advance(time, time_step, *self.vessel_motion(time), *self.bridle_motion())
            stepped, ending = self._compiled_steps(index, 1, co_simulation)
            if ending != DONE:
                return taken + stepped, ending
        return count, DONE

    def _compiled_steps(self, first_index: int, count: int, co_simulation: tuple) -> tuple:
        """Up to ``count`` co-simulated steps in one compiled call (see
        :meth:`co_simulated_steps`)."""
        arguments = self._co_simulation_arguments(first_index, count, co_simulation)
        taken, ending, packed, hinges, pins, elements = compiled_co_simulated_steps(*arguments)
        self._take_steps(first_index, taken, packed, hinges, pins, elements)
        return taken, ending

    def _co_simulation_arguments(self, first_index: int, count: int, co_simulation) -> tuple:
        """The arguments of :func:`~ploughsim.engine.reduced.co_simulated_steps.
        co_simulated_steps` from the current state, in its order."""
        self._update_soil_track()
        state = self._state
        packed = np.array([state.q, state.rates, state.accelerations, state.algorithmic])
        trench = self.trench
        trench_count, vessel, works, last_powers, last_power_time, checks, *recording = (
            co_simulation
        )
        return (
            self._system,
            trench.columns,
            trench_count,
            float(trench.slope),
            np.array([*self.depth_cylinder_commands, *self.steering_cylinder_commands]),
            self.line_vector(),
            packed,
            self.last_evaluations.elements,
            np.array(self._reactions),
            first_index,
            self.settings.time_step,
            count,
            self._coefficients,
            float(self.settings.newton_absolute_tolerance),
            self._matrix,
            self._matrix_step,
            self.work,
            vessel,
            works,
            last_powers,
            last_power_time,
            checks,
            *recording,
        )

    def _take_steps(self, first_index, taken, packed, hinges, pins, elements) -> None:
        """Hold the last accepted step's state, reactions and element loads (if any)."""
        if taken > 0:
            self._state = StepState(packed[0], packed[1], packed[2], packed[3])
            self._reactions = (hinges, pins)
            self._current = None
            positions, _, velocities = self._current_kinematics()
            self.last_evaluations.update(elements, positions, velocities)
            self.time = (first_index + taken) * self.settings.time_step


def non_convergence(time: float, step: float) -> str:
    """The engine's message for a step that did not converge even on its sub-steps."""
    return (
        f"engine stopped: Newton did not converge at t = {time:.4f} s even on "
        f"sub-steps of {step / 2**MAXIMUM_HALVINGS:.2e} s"
    )
