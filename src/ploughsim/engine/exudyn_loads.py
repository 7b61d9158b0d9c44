r"""The plough's force laws as generalised forces on Exudyn's Euler-parameter nodes, compiled.

The Exudyn model's six rigid bodies each have a node of seven coordinates: the reference
point's position :math:`\mathbf p` and the Euler parameters
:math:`\boldsymbol\theta = (e_0, e_1, e_2, e_3)` (Exudyn's ``NodeRigidBodyEP``; the
coordinates Exudyn hands a user function are displacements from the reference
coordinates). From them (Shabana 2013, *Dynamics of Multibody Systems*, 4th ed., sec. 2.6;
the formulas of Exudyn's ``RigidBodyMath::EP2RotationMatrix`` and ``EP2G``, so that the
rotation is the one Exudyn's markers see):

.. math::
   R = \begin{bmatrix}
       1 - 2e_2^2 - 2e_3^2 & 2(e_1e_2 - e_0e_3) & 2(e_1e_3 + e_0e_2) \\
       2(e_1e_2 + e_0e_3) & 1 - 2e_1^2 - 2e_3^2 & 2(e_2e_3 - e_0e_1) \\
       2(e_1e_3 - e_0e_2) & 2(e_2e_3 + e_0e_1) & 1 - 2e_1^2 - 2e_2^2 \end{bmatrix},
   \qquad \boldsymbol\omega = G\,\dot{\boldsymbol\theta},\quad
   G = 2\begin{bmatrix} -e_1 & e_0 & -e_3 & e_2 \\ -e_2 & e_3 & e_0 & -e_1 \\
                        -e_3 & -e_2 & e_1 & e_0 \end{bmatrix}

(world angular velocity). A force :math:`\mathbf F` at the reference point and a torque
:math:`\mathbf T` about it (world axes) do the virtual work
:math:`\mathbf F\cdot\delta\mathbf p + \mathbf T\cdot G\,\delta\boldsymbol\theta`, so their
generalised forces are :math:`\mathbf F` on the position and :math:`G^{\mathsf T}\mathbf T`
on the Euler parameters (orthogonal to :math:`\boldsymbol\theta`, since
:math:`G\boldsymbol\theta = 0`: the normalisation constraint does no work).

The loads are :func:`ploughsim.engine.reduced.plough_loads.plough_loads`, the compiled
engine's kernel (the laws of :func:`ploughsim.model.loads.evaluate_loads`), so one
evaluation gives every body's load and the Exudyn model needs one user function for all
of them instead of one per element.
"""

from __future__ import annotations

import numpy as np

from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.plough_loads import plough_loads

#: Coordinates of one Euler-parameter rigid-body node: position (3), parameters (4).
NODE_COORDINATES = 7
BODIES = 6


@compiled
def node_states(coordinates, rates, reference):
    """Positions (6, 3), rotations (6, 3, 3), velocities (6, 3) and angular velocities
    (6, 3) of the bodies' reference points, world axes [m, -, m/s, rad/s], from the nodes'
    displacement ``coordinates`` (42,), their ``rates`` (42,) and the ``reference``
    coordinates (42,) (module docstring)."""
    positions = np.empty((BODIES, 3))
    rotations = np.empty((BODIES, 3, 3))
    velocities = np.empty((BODIES, 3))
    angular_velocities = np.empty((BODIES, 3))
    for body in range(BODIES):
        first = NODE_COORDINATES * body
        for axis in range(3):
            positions[body, axis] = reference[first + axis] + coordinates[first + axis]
            velocities[body, axis] = rates[first + axis]
        e0 = reference[first + 3] + coordinates[first + 3]
        e1 = reference[first + 4] + coordinates[first + 4]
        e2 = reference[first + 5] + coordinates[first + 5]
        e3 = reference[first + 6] + coordinates[first + 6]
        rotation = rotations[body]
        rotation[0, 0] = -2.0 * e3 * e3 - 2.0 * e2 * e2 + 1.0
        rotation[0, 1] = -2.0 * e3 * e0 + 2.0 * e2 * e1
        rotation[0, 2] = 2.0 * e3 * e1 + 2.0 * e2 * e0
        rotation[1, 0] = 2.0 * e3 * e0 + 2.0 * e2 * e1
        rotation[1, 1] = -2.0 * e3 * e3 - 2.0 * e1 * e1 + 1.0
        rotation[1, 2] = 2.0 * e3 * e2 - 2.0 * e1 * e0
        rotation[2, 0] = -2.0 * e2 * e0 + 2.0 * e3 * e1
        rotation[2, 1] = 2.0 * e3 * e2 + 2.0 * e1 * e0
        rotation[2, 2] = -2.0 * e2 * e2 - 2.0 * e1 * e1 + 1.0
        d0, d1 = rates[first + 3], rates[first + 4]
        d2, d3 = rates[first + 5], rates[first + 6]
        angular_velocities[body, 0] = 2.0 * (-e1 * d0 + e0 * d1 - e3 * d2 + e2 * d3)
        angular_velocities[body, 1] = 2.0 * (-e2 * d0 + e3 * d1 + e0 * d2 - e1 * d3)
        angular_velocities[body, 2] = 2.0 * (-e3 * d0 - e2 * d1 + e1 * d2 + e0 * d3)
    return positions, rotations, velocities, angular_velocities


@compiled
def generalised_forces(force, torque, coordinates, reference):
    """The nodes' generalised forces (42,): ``force`` (6, 3) [N] on the positions,
    :math:`G^{\\mathsf T}` ``torque`` (6, 3) [N m] on the Euler parameters."""
    result = np.empty(NODE_COORDINATES * BODIES)
    for body in range(BODIES):
        first = NODE_COORDINATES * body
        for axis in range(3):
            result[first + axis] = force[body, axis]
        e0 = reference[first + 3] + coordinates[first + 3]
        e1 = reference[first + 4] + coordinates[first + 4]
        e2 = reference[first + 5] + coordinates[first + 5]
        e3 = reference[first + 6] + coordinates[first + 6]
        tx, ty, tz = torque[body, 0], torque[body, 1], torque[body, 2]
        result[first + 3] = 2.0 * (-e1 * tx - e2 * ty - e3 * tz)
        result[first + 4] = 2.0 * (e0 * tx + e3 * ty - e2 * tz)
        result[first + 5] = 2.0 * (-e3 * tx + e0 * ty + e1 * tz)
        result[first + 6] = 2.0 * (e2 * tx - e1 * ty + e0 * tz)
    return result


@compiled
def node_kernel(coordinates, rates, reference, constants, inputs):
    """The load kernel at the nodes' state: the bodies' states (:func:`node_states`), the
    force (6, 3) and torque (6, 3) on every body and the elements' outputs (4, 14) of
    :func:`~ploughsim.engine.reduced.plough_loads.plough_loads`.

    Parameters
    ----------
    coordinates, rates, reference
        The nodes' displacement coordinates, their rates and reference coordinates (42,).
    constants
        (model arrays, laws, terrain table) of
        :func:`~ploughsim.engine.reduced.plough_loads.plough_loads`.
    inputs
        (trench columns (x, floor z, tip y, cross slope), trench count, trench slope,
        commands (4,), line (4,), vessel position (3,), vessel velocity (3,)), as
        :func:`~ploughsim.engine.reduced.plough_loads.plough_loads` takes them.
    """
    positions, rotations, velocities, angular_velocities = node_states(
        coordinates, rates, reference
    )
    model_arrays, laws, terrain = constants
    trench, count, slope, commands, line, vessel_position, vessel_velocity = inputs
    force, torque, elements = plough_loads(
        positions,
        rotations,
        velocities,
        angular_velocities,
        model_arrays,
        laws,
        terrain,
        trench,
        count,
        slope,
        commands,
        line,
        vessel_position,
        vessel_velocity,
    )
    return positions, rotations, velocities, angular_velocities, force, torque, elements


@compiled
def node_loads(coordinates, rates, reference, constants, inputs):
    """Generalised forces (42,) of every law on the six nodes at one state
    (:func:`node_kernel`'s loads through :func:`generalised_forces`)."""
    kernel = node_kernel(coordinates, rates, reference, constants, inputs)
    return generalised_forces(kernel[4], kernel[5], coordinates, reference)


class NodeLoads:
    """The user function of the Exudyn model's one load object, and its inputs.

    Exudyn calls it as ``forceUserFunction(mbs, t, item, q, q_t)`` of an
    ``ObjectGenericODE2`` on the six body nodes, once per residual evaluation (and per
    column of a numerical Jacobian); it returns the nodes' generalised forces of the
    shoe contacts, pitch stops, heel, share and towline (:func:`node_loads`). The bodies'
    weights and the cylinders stay Exudyn's own (gravity, spring-dampers), so they are
    zeroed here.

    The per-step inputs (trench, line, vessel at ``t``) are gathered once per time: all
    evaluations of a step are at its end time, and everything they read changes only
    between steps (the co-simulation), where the time moves on.

    Parameters
    ----------
    model
        The plough model; :func:`~ploughsim.engine.reduced.plough_loads.compiled_case`
        must hold for it.
    engine
        The engine's inputs (:class:`ploughsim.engine.inputs.EngineInputs`): vessel motion
        and cylinder commands.
    trench
        The cut trench profile the heel bears on.
    reference
        The nodes' reference coordinates (42,).
    """

    def __init__(self, model, engine, trench, reference: np.ndarray):
        from ploughsim.engine.reduced.plough_loads import (
            DEPTH_DAMPING,
            DEPTH_STIFFNESS,
            STEERING_DAMPING,
            STEERING_STIFFNESS,
            law_parameters,
            load_model_arrays,
        )
        from ploughsim.model.loads import body_constants

        geometry = model.geometry
        arrays = load_model_arrays(geometry, body_constants(geometry))
        # weights and cylinders are Exudyn's: zero weights and cylinder laws here
        arrays = (arrays[0], np.zeros_like(arrays[1]), *arrays[2:])
        laws = law_parameters(model)
        for index in (DEPTH_STIFFNESS, DEPTH_DAMPING, STEERING_STIFFNESS, STEERING_DAMPING):
            laws[index] = 0.0
        terrain = np.ascontiguousarray(model.heel_and_share.seabed.table, dtype=float)
        self.constants = (arrays, laws, terrain)
        self.reference = np.asarray(reference, dtype=float)
        self._model, self._engine, self._trench = model, engine, trench
        self._time = float("nan")
        self._inputs: tuple | None = None

    def inputs(self, time: float) -> tuple:
        """The per-step inputs of :func:`node_kernel` at ``time`` [s]: those the last
        evaluation at that time used (the state between two steps is at the last step's
        end time, so it sees the trench, line and commands its step saw), else new."""
        if time != self._time:
            trench, line, engine = self._trench, self._model.towline, self._engine
            vessel_position, vessel_velocity = engine.vessel_motion(time)
            self._inputs = (
                trench.columns,
                trench.count,
                float(trench.slope),
                np.array([*engine.depth_cylinder_commands, *engine.steering_cylinder_commands]),
                np.array([line.stiffness, line.unstretched_length, line.damping, line.payout_rate]),
                np.asarray(vessel_position, dtype=float),
                np.asarray(vessel_velocity, dtype=float),
            )
            self._time = time
        return self._inputs

    def __call__(self, mbs, time, item, coordinates, rates):
        inputs = self.inputs(time)
        return node_loads(
            np.array(coordinates), np.array(rates), self.reference, self.constants, inputs
        )

    def elements_at(self, coordinates, rates, time: float) -> tuple:
        """The bodies' states (:func:`node_states`) and the kernel's element outputs
        (4, 14) at the nodes' state at ``time`` [s]."""
        kernel = node_kernel(coordinates, rates, self.reference, self.constants, self.inputs(time))
        return (*kernel[:4], kernel[6])
