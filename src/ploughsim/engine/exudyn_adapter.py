"""The only module that imports the multibody engine (Exudyn).

It builds the six rigid bodies, the steering, hinge and shoe-pin joints (with the shoes'
pitch stops), the cylinders and the force elements from a
:class:`ploughsim.model.assembly.PloughModel`, starts them from the steady-state
solution, integrates with implicit generalised-alpha, and hands each step's state to a
callback.

The force laws enter in one of two ways (docs/engine.md, "The Exudyn path"): where every
law has a compiled form, one ``ObjectGenericODE2`` on the six nodes whose user function
calls the compiled load kernel (:mod:`ploughsim.engine.exudyn_loads`), one Python call per
residual evaluation; otherwise one Python user function per element (shoes, heel and
share, towline, pitch stops).

Engine conventions verified for Exudyn 1.13 (end to end by tests/test_statics.py, whose
settled time-domain run must match the closed-form statics):
a connector user function returns the force the connector applies to its *first*
marker, so the second marker (the plough) receives the negated value; the rigid-body
spring-damper receives the second marker's Tait-Bryan x-y-z angles relative to the first.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass

import exudyn as exu
import exudyn.solver
import numpy as np
from exudyn.utilities import (
    MarkerBodyPosition,
    MarkerBodyRigid,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorRigidBodySpringDamper,
    ObjectConnectorSpringDamper,
    ObjectConnectorTorsionalSpringDamper,
    ObjectGenericODE2,
    ObjectGround,
    ObjectJointGeneric,
    ObjectJointRevoluteZ,
    RigidBodyInertia,
)

from ploughsim.engine.inputs import EngineInputs
from ploughsim.model.body_loads import BodyLoad
from ploughsim.model.geometry import Configuration, Pose
from ploughsim.model.loads import BodyMotion
from ploughsim.model.rotations import rotation_from_xyz_angles, rotation_x

ENGINE_NAME = f"exudyn {exu.__version__}"
# Joint z axis along the body's y axis (the skid-arm hinge axis).
_HINGE_AXIS = rotation_x(-np.pi / 2.0)

# Exudyn warns on every run that the solver allocates memory each step: that is the
# Python force laws building their small arrays, known and measured (benchmarks/speed.py),
# so the warning says nothing a user can act on.
exudyn.solver.solverCheckMemoryAllocationsThreshold = float("inf")  # its only switch

#: False gives every model the per-element Python user functions (one per shoe, the heel
#: and share, the towline and each pitch stop), the path every model without compiled laws
#: takes; tests compare the two.
BULK_LOADS = True

#: Translational stiffness of a bushing hinge [N/m]: 0.1 mm at 1 MN, below every position
#: tolerance of the outputs. With a body of 10 t its mode is at about 160 Hz, above what a
#: 10-20 ms step resolves, and the implicit integrator's numerical damping (spectral radius
#: below 1) removes it instead of the step having to follow it.
BUSHING_STIFFNESS = 1e10
#: Rotational stiffness of a bushing about the axes across the hinge [N m/rad]: 10 urad
#: at 1 MN m.
BUSHING_ROTATIONAL_STIFFNESS = 1e11
#: Damping of a bushing as a fraction of critical with a 10 t body [-].
BUSHING_DAMPING_RATIO = 0.1


@dataclass(frozen=True)
class EngineSettings:
    """Integrator settings passed to Exudyn; stored with every result."""

    time_step: float
    duration: float
    spectral_radius: float
    newton_absolute_tolerance: float
    #: "revolute": joints with Lagrange multipliers (the reference); "bushing": stiff
    #: six-axis spring-dampers free about the hinge axis (:data:`BUSHING_STIFFNESS`)
    hinges: str = "revolute"

    def as_json(self) -> str:
        return json.dumps(
            {
                "engine": ENGINE_NAME,
                "integrator": "implicit generalised-alpha (index-2 constraints)",
                "time_step_s": self.time_step,
                "duration_s": self.duration,
                "spectral_radius": self.spectral_radius,
                "newton_absolute_tolerance_N": self.newton_absolute_tolerance,
                "modified_newton": True,
                "hinges": (
                    "revolute joints (Lagrange multipliers)"
                    if self.hinges == "revolute"
                    else "bushings: stiff spring-dampers free about the hinge axis"
                    f" ({BUSHING_STIFFNESS:g} N/m, {BUSHING_ROTATIONAL_STIFFNESS:g} N m/rad)"
                ),
                "skid_shoes": "on revolute pins with penalty pitch stops, or rigid joints",
                "force_laws": (
                    "one compiled user function for every law (ObjectGenericODE2 on the "
                    "body nodes) where every law is compiled, else one Python user "
                    "function per element"
                ),
            }
        )


@dataclass
class EngineState:
    """State of the six bodies at one instant (world frame)."""

    time: float
    configuration: Configuration
    motions: list[BodyMotion]
    hinge_forces_world: np.ndarray  # (2, 3): force of each arm on the steering frame [N]
    shoe_pin_forces_world: np.ndarray  # (2, 3): force of each shoe on its arm at the pin [N]


class LastEvaluations:
    """The last load each body element's user function returned, with the state it saw.

    Newton's last residual evaluation of a step is at the accepted state, so at the next
    pre-step the recorder can take these loads instead of evaluating the laws again (they
    were a third of the run time). :meth:`matching` hands a load out only if the body
    state it was evaluated at is exactly the one asked about, so a step that ended
    otherwise falls back to a fresh evaluation.
    """

    def __init__(self):
        # states kept as tuples of floats: comparing them is cheaper than numpy's
        self._entries: dict[object, tuple[tuple, tuple, BodyLoad]] = {}

    def remember(self, name, position: np.ndarray, velocity: np.ndarray, load: BodyLoad) -> None:
        self._entries[name] = (tuple(position.tolist()), tuple(velocity.tolist()), load)

    def matching(self, name, position: np.ndarray, velocity: np.ndarray) -> BodyLoad | None:
        """The load evaluated at exactly this body state [m, m/s], or None."""
        entry = self._entries.get(name)
        if entry is None:
            return None
        seen_position, seen_velocity, load = entry
        same = seen_position == tuple(position.tolist()) and seen_velocity == tuple(
            velocity.tolist()
        )
        return load if same else None


def bulk_loads_apply(model, floor) -> bool:
    """Whether a model's loads can be one compiled user function (:data:`BULK_LOADS`):
    every law compiled and the heel on a cut trench profile. Not with a dynamic (MoorDyn)
    line (the compiled engine holds its exchanged force in the kernel's line vector, the
    Exudyn path applies it per element: its user function takes the elastic line's) nor
    with a soil along the track (the compiled engine sets the kernel's soil row from the
    tip's position before each call, the user function's rows are fixed): those keep the
    per-element path, whose share law picks the soil at the tip."""
    # imported here: the compiled engine's package imports this module
    from ploughsim.engine.coupled_towline import CoupledDynamicTowline
    from ploughsim.engine.reduced.plough_loads import compiled_case
    from ploughsim.model.trench import TrenchProfile
    from ploughsim.soil.along_track import AlongTrackShareModel

    trench = getattr(floor, "__self__", None)
    return (
        BULK_LOADS
        and isinstance(trench, TrenchProfile)
        and not isinstance(model.towline, CoupledDynamicTowline)
        and not isinstance(model.heel_and_share.soil, AlongTrackShareModel)
        and compiled_case(model)
    )


def _body_load_function(evaluate: Callable, name=None, last: LastEvaluations | None = None):
    """Wrap an element's ``evaluate(position, rotation, velocity, angular_velocity)``."""

    def user_function(mbs, t, item, displacement, rotation, velocity, angular_velocity, *unused):
        position, speed = np.array(displacement), np.array(velocity)
        load = evaluate(
            position,
            rotation_from_xyz_angles(rotation),
            speed,
            np.asarray(angular_velocity),
        )
        if last is not None:
            last.remember(name, position, speed, load)
        return [*(-load.force), *(-load.torque)]

    return user_function


class ExudynPlough(EngineInputs):
    """Exudyn system of the plough, built from a model and an initial configuration.

    Parameters
    ----------
    model
        The plough model (its towline is the one used in the time domain).
    initial
        Generalised coordinates to start from (the steady-state solution).
    depth_cylinder_commands
        Commanded depth-cylinder lengths (port, starboard) [m].
    vessel_start
        Vessel tow point at t = 0 [m]; without ``vessel_motion`` the vessel moves at the
        model's speed along +x.
    floor
        Trench floor elevation function ``floor(x, y)`` used by the heel contact.
    vessel_motion
        Optional ``vessel_motion(t) -> (position, velocity)`` of the vessel tow point
        [m, m/s] (a vessel following its own route).

    The cylinders' commanded lengths can be changed between steps
    (:meth:`set_depth_cylinder_commands`, :meth:`set_steering_cylinder_commands`): that is
    how the depth and steering controllers act.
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
        from ploughsim.model.geometry import configuration

        super().__init__(model, settings, vessel_start, depth_cylinder_commands, vessel_motion)
        self.last_evaluations = LastEvaluations()
        #: the loads function of the bulk path (:meth:`add_loads`), or None
        self.node_loads = None
        geometry = model.geometry
        self.system_container = exu.SystemContainer()
        mbs = self.mbs = self.system_container.AddSystem()
        ground = mbs.AddObject(ObjectGround())
        self.ground_rigid = mbs.AddMarker(
            MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0])
        )
        self.ground_point = mbs.AddMarker(
            MarkerBodyPosition(bodyNumber=ground, localPosition=[0, 0, 0])
        )

        start = configuration(geometry, np.asarray(initial, float))
        poses = start.poses
        datas = geometry.bodies
        self.bodies, self.nodes = [], []
        for pose, data in zip(poses, datas, strict=True):
            inertia = RigidBodyInertia(
                mass=data.mass,
                inertiaTensor=data.inertia,
                com=data.centre_of_gravity,
                inertiaTensorAtCOM=True,
            )
            body = mbs.CreateRigidBody(
                inertia=inertia,
                referencePosition=list(pose.position),
                referenceRotationMatrix=pose.rotation,
                initialVelocity=list(self.vessel_velocity),
                gravity=[0.0, 0.0, -data.submerged_weight / data.mass],
            )
            self.bodies.append(body)
            self.nodes.append(mbs.GetObject(body)["nodeNumber"])
        self.reference = np.concatenate(
            [mbs.GetNodeParameter(node, "referenceCoordinates") for node in self.nodes]
        )
        self.bulk = bulk_loads_apply(model, floor)
        body, frame, arm_port, arm_starboard, *shoes = self.bodies
        rigid_marker, point_marker = self.rigid_marker, self.point_marker

        def add_cylinder(first, second, cylinder, commanded_length):
            # A servo-held cylinder: Exudyn's spring-damper with the command as rest length.
            return mbs.AddObject(
                ObjectConnectorSpringDamper(
                    markerNumbers=[point_marker(*first), point_marker(*second)],
                    stiffness=cylinder.stiffness,
                    damping=cylinder.damping,
                    referenceLength=commanded_length,
                )
            )

        self.add_hinge([rigid_marker(body, geometry.pivot), rigid_marker(frame, [0, 0, 0])])
        self.hinges, self.depth_cylinders = [], []
        for side, arm in enumerate((arm_port, arm_starboard)):
            self.hinges.append(
                self.add_hinge(
                    [
                        rigid_marker(frame, geometry.hinges[side], _HINGE_AXIS),
                        rigid_marker(arm, [0, 0, 0], _HINGE_AXIS),
                    ]
                )
            )
            self.depth_cylinders.append(
                add_cylinder(
                    (frame, geometry.depth_cylinder_frame_pins[side]),
                    (arm, geometry.depth_cylinder_arm_pins[side]),
                    model.depth_cylinder,
                    depth_cylinder_commands[side],
                )
            )
        self.shoe_pins = [
            self._add_shoe_pin(arm, shoe, geometry.shoe_pins[side], rigid_marker)
            for side, (arm, shoe) in enumerate(zip((arm_port, arm_starboard), shoes, strict=True))
        ]
        self.steering_cylinders = [
            add_cylinder(
                (body, geometry.steering_cylinder_body_pins[side]),
                (frame, geometry.steering_cylinder_frame_pins[side]),
                model.steering_cylinder,
                command,
            )
            for side, command in enumerate(self.steering_cylinder_commands)
        ]

        self.add_loads(start, floor)
        mbs.Assemble()
        # the nodes' coordinates in the system vectors (read in bulk by :meth:`state`)
        self._coordinate_indices = np.concatenate(
            [mbs.GetNodeODE2Index(node) + np.arange(7) for node in self.nodes]
        )

    def add_hinge(self, markers: list[int]) -> int:
        """A hinge about the markers' common z axis: a revolute joint, or a stiff bushing.

        Both give the force of the hinge as ``ForceLocal`` in the first marker's frame.
        A bushing (``settings.hinges == "bushing"``) is a rigid-body spring-damper with
        :data:`BUSHING_STIFFNESS` along all three axes and
        :data:`BUSHING_ROTATIONAL_STIFFNESS` about x and y, free about z; it has no
        algebraic constraint, so Newton converges in fewer iterations where contacts
        switch (sandwaves), at the cost of a 0.1 mm-per-MN compliance.
        """
        if self.settings.hinges == "revolute":
            return self.mbs.AddObject(ObjectJointRevoluteZ(markerNumbers=markers))
        if self.settings.hinges != "bushing":
            raise ValueError(
                f"hinges must be 'revolute' or 'bushing', got {self.settings.hinges!r}"
            )
        mass = 1e4  # the 10 t of the constants' notes [kg]
        damping = 2.0 * BUSHING_DAMPING_RATIO * np.sqrt(BUSHING_STIFFNESS * mass)
        rotational_damping = damping * BUSHING_ROTATIONAL_STIFFNESS / BUSHING_STIFFNESS
        stiffness = np.diag([BUSHING_STIFFNESS] * 3 + [BUSHING_ROTATIONAL_STIFFNESS] * 2 + [0.0])
        dampers = np.diag([damping] * 3 + [rotational_damping] * 2 + [0.0])
        return self.mbs.AddObject(
            ObjectConnectorRigidBodySpringDamper(
                markerNumbers=markers, stiffness=stiffness, damping=dampers
            )
        )

    def rigid_marker(self, owner: int, local, rotation=None) -> int:
        """A rigid marker on body ``owner`` at ``local`` [m], turned by ``rotation``."""
        if rotation is None:
            return self.mbs.AddMarker(MarkerBodyRigid(bodyNumber=owner, localPosition=list(local)))
        # a joint frame turned against the body (Exudyn 1.12.244+: the marker's localHT
        # replaces the joints' deprecated rotationMarker0/1)
        frame = exu.HT(rotation=np.asarray(rotation).tolist(), translation=list(local))
        return self.mbs.AddMarker(MarkerBodyRigid(bodyNumber=owner, localHT=frame))

    def point_marker(self, owner: int, local) -> int:
        """A position marker on body ``owner`` at ``local`` [m] (body frame)."""
        return self.mbs.AddMarker(MarkerBodyPosition(bodyNumber=owner, localPosition=list(local)))

    def add_loads(self, start: Configuration, floor) -> None:
        """The force laws: shoe contacts, heel and share with the soil, and the towline.

        Called once by the constructor after the bodies, joints and cylinders, before the
        system is assembled. A benchmark replaces it with engine-native loads to time the
        bare system (benchmarks/bare_engine.py).

        Parameters
        ----------
        start
            The starting configuration of the bodies.
        floor
            Trench floor elevation function ``floor(x, y)`` used by the heel contact.
        """
        if self.bulk:
            self._add_node_loads(floor)
            return
        mbs, model, geometry = self.mbs, self.model, self.model.geometry
        body, shoes = self.bodies[0], self.bodies[4:]
        ground_rigid, ground_point = self.ground_rigid, self.ground_point
        rigid_marker, point_marker = self.rigid_marker, self.point_marker
        zero6 = np.zeros((6, 6))
        for side, shoe in enumerate(shoes):
            mbs.AddObject(
                ObjectConnectorRigidBodySpringDamper(
                    markerNumbers=[ground_rigid, rigid_marker(shoe, [0, 0, 0])],
                    stiffness=zero6,
                    damping=zero6,
                    springForceTorqueUserFunction=_body_load_function(
                        model.shoes[side].evaluate, ("shoe", side), self.last_evaluations
                    ),
                )
            )
        heel_and_share = model.heel_and_share

        def soil_loads(position, rotation, velocity, angular_velocity):
            return heel_and_share.evaluate(position, rotation, velocity, angular_velocity, floor)

        mbs.AddObject(
            ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[ground_rigid, rigid_marker(body, [0, 0, 0])],
                stiffness=zero6,
                damping=zero6,
                springForceTorqueUserFunction=_body_load_function(
                    soil_loads, "heel_and_share", self.last_evaluations
                ),
            )
        )
        towline = model.towline
        vessel_motion = self.vessel_motion

        def towline_force(mbs, t, item, displacement, velocity, *unused):
            vessel, vessel_velocity = vessel_motion(t)
            on_plough, _ = towline.line_forces(displacement, velocity, vessel, vessel_velocity)
            return list(-on_plough)

        mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ground_point, point_marker(body, geometry.tow_point)],
                springForceUserFunction=towline_force,
            )
        )

    def _add_node_loads(self, floor) -> None:
        """Every force law in one user function, on one ``ObjectGenericODE2`` over the six
        nodes (:class:`ploughsim.engine.exudyn_loads.NodeLoads`): one Python call per
        residual evaluation, into the compiled load kernel, instead of six."""
        # imported here: the compiled engine's package imports this module
        from ploughsim.engine.exudyn_loads import NodeLoads
        from ploughsim.engine.reduced.evaluations import CompiledEvaluations

        self.node_loads = NodeLoads(self.model, self, floor.__self__, self.reference)
        self.last_evaluations = CompiledEvaluations()
        size = self.reference.size
        # the bodies carry the mass: an empty sparse matrix (a dense one of zeros is added
        # into the system's at every evaluation)
        no_mass = exu.MatrixContainer()
        no_mass.Initialize(size, size, useDenseMatrix=False)
        self.mbs.AddObject(
            ObjectGenericODE2(
                nodeNumbers=self.nodes, massMatrix=no_mass, forceUserFunction=self.node_loads
            )
        )

    def _add_shoe_pin(self, arm, shoe, pin, rigid_marker) -> int:
        """The shoe's pin on its arm: a revolute joint with pitch stops, or a rigid mount.

        Both markers carry the hinge-axis frame (joint z along the arm's y), so the joint's
        ``ForceLocal`` reads in the same axes for either mount.
        """
        mbs, stops = self.mbs, self.model.shoe_stops
        markers = [rigid_marker(arm, pin, _HINGE_AXIS), rigid_marker(shoe, [0, 0, 0], _HINGE_AXIS)]
        if stops is None:
            return mbs.AddObject(
                ObjectJointGeneric(markerNumbers=markers, constrainedAxes=[1, 1, 1, 1, 1, 1])
            )
        joint = self.add_hinge(markers)
        if self.bulk:  # the stops are in the one loads function
            return joint

        def stop_torque(mbs, t, item, rotation, angular_velocity, *unused):
            # Exudyn's torsional spring torque is the restoring k * rotation convention:
            # the negated torque our law puts on the shoe.
            return -stops.evaluate(rotation, angular_velocity).torque

        mbs.AddObject(
            ObjectConnectorTorsionalSpringDamper(
                markerNumbers=markers, springTorqueUserFunction=stop_torque
            )
        )
        return joint

    def set_depth_cylinder_commands(self, lengths: tuple[float, float]) -> None:
        """Commanded depth-cylinder lengths (port, starboard) from the next step on [m]."""
        self.depth_cylinder_commands = tuple(float(v) for v in lengths)
        for cylinder, length in zip(
            self.depth_cylinders, self.depth_cylinder_commands, strict=True
        ):
            self.mbs.SetObjectParameter(cylinder, "referenceLength", length)

    def set_steering_cylinder_commands(self, lengths: tuple[float, float]) -> None:
        """Commanded steering-cylinder lengths (port, starboard) from the next step on [m]."""
        self.steering_cylinder_commands = tuple(float(v) for v in lengths)
        for cylinder, length in zip(
            self.steering_cylinders, self.steering_cylinder_commands, strict=True
        ):
            self.mbs.SetObjectParameter(cylinder, "referenceLength", length)

    def current_time(self) -> float:
        """Time of the state currently held by the engine [s]."""
        return float(self.mbs.systemData.GetTime(exu.ConfigurationType.Current))

    def node_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """The six nodes' current displacement coordinates and their rates (42,) each
        (position, then Euler parameters, per body; add :attr:`reference` for the total)."""
        data, indices = self.mbs.systemData, self._coordinate_indices
        return data.GetODE2Coordinates()[indices], data.GetODE2Coordinates_t()[indices]

    def state(self, time: float) -> EngineState:
        """Read the current state of every body from the engine.

        The nodes' coordinates are read in two calls and turned into poses and motions in
        compiled code (:func:`ploughsim.engine.exudyn_loads.node_states`, Exudyn's own
        formulas); on the bulk path the same call gives the laws' element outputs at the
        state, which the recorder takes (``last_evaluations``).
        """
        from ploughsim.engine.exudyn_loads import node_states

        mbs = self.mbs
        output = exu.OutputVariableType
        coordinates, rates = self.node_coordinates()
        if self.node_loads is not None:
            positions, rotations, velocities, angular_velocities, elements = (
                self.node_loads.elements_at(coordinates, rates, time)
            )
            self.last_evaluations.update(elements, positions, velocities)
        else:
            positions, rotations, velocities, angular_velocities = node_states(
                coordinates, rates, self.reference
            )
        poses = [Pose(positions[b], rotations[b]) for b in range(6)]
        motions = [BodyMotion(velocities[b], angular_velocities[b]) for b in range(6)]
        hinge_world = np.array(
            [
                poses[1].rotation
                @ _HINGE_AXIS
                @ np.asarray(mbs.GetObjectOutput(joint, output.ForceLocal))
                for joint in self.hinges
            ]
        )
        pin_world = np.array(
            [
                poses[2 + side].rotation
                @ _HINGE_AXIS
                @ np.asarray(mbs.GetObjectOutput(joint, output.ForceLocal))
                for side, joint in enumerate(self.shoe_pins)
            ]
        )
        configuration = Configuration(
            poses[0], poses[1], (poses[2], poses[3]), (poses[4], poses[5])
        )
        return EngineState(time, configuration, motions, hinge_world, pin_world)

    def run(
        self,
        on_step: Callable[[EngineState], bool] | None,
        between: Callable[[float], bool] | None = None,
    ) -> str | None:
        """Integrate to the end time, calling ``on_step`` before every step.

        ``on_step`` returns False to stop the run early; None runs no Python between
        steps at all (the engine's own floor, benchmarks/speed.py). ``between(time)``,
        if given, is called first with the time of the state [s]: True means it did that
        step's co-simulation itself (from :meth:`node_coordinates`), and ``on_step`` is
        not called (:mod:`ploughsim.cosimulation.exudyn_loop`). Returns None when the
        run completed or was stopped by ``on_step``, or the engine's failure message.
        """
        settings = self.settings
        simulation = exu.SimulationSettings()
        integration = simulation.timeIntegration
        integration.numberOfSteps = int(round(settings.duration / settings.time_step))
        integration.endTime = settings.duration
        integration.verboseMode = 0
        integration.generalizedAlpha.spectralRadius = settings.spectral_radius
        integration.generalizedAlpha.computeInitialAccelerations = True
        integration.newton.useModifiedNewton = True
        integration.newton.absoluteTolerance = settings.newton_absolute_tolerance
        integration.newton.relativeTolerance = 1e-8
        integration.newton.maxIterations = 25
        integration.adaptiveStep = False
        simulation.solution.file.write = False  # Exudyn writes a solution file by default
        simulation.solution.sensors.writePeriod = 1e9
        simulation.show.statistics = False
        simulation.show.computationTime = False

        def pre_step(mbs, t):
            # The engine passes the end time of the step about to be taken; the state
            # read here is still that of the step's start (verified: tow tension from
            # the vessel position at t - h matches the steady state exactly).
            time = t - settings.time_step
            if between is not None and between(time):
                return True
            return bool(on_step(self.state(time)))

        if on_step is not None:
            self.mbs.SetPreStepUserFunction(pre_step)
        try:
            finished = self.mbs.SolveDynamic(simulation)
        except Exception as error:  # Exudyn raises RuntimeError/ValueError on solver failure
            return f"engine stopped: {error}"
        del finished
        return None
