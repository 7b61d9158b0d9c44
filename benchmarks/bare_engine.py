"""The bare Exudyn system of the plough, the reference that benchmarks/speed.py times.

The same bodies, joints, cylinders and steps as :class:`ExudynPlough`, with engine-native
loads in place of the force laws: linear springs at every contact point (the stiffness
and damping of the real contacts, pre-loaded to the steady normal force so that the
plough stays upright, and travelling with it) and constant share and tow forces. No
Python user function runs, so its wall time is the engine's own share of a run.
"""

from __future__ import annotations

import numpy as np
from exudyn.utilities import (
    LoadForceVector,
    MarkerBodyPosition,
    ObjectConnectorCartesianSpringDamper,
)

from ploughsim.engine.exudyn_adapter import EngineSettings, ExudynPlough
from ploughsim.model.geometry import Configuration


class BareExudynPlough(ExudynPlough):
    """:class:`ExudynPlough` with engine-native loads only (module docstring).

    Parameters
    ----------
    model
        The plough model.
    steady
        The steady towing state (:func:`ploughsim.steady_state`): the start, and the
        normal and tow forces the springs and loads are set to.
    settings
        Integrator settings.
    """

    def __init__(self, model, steady, settings: EngineSettings):
        self.steady = steady  # add_loads, called by the constructor, needs it
        super().__init__(
            model,
            steady.coordinates,
            (steady.depth_cylinder_command,) * 2,
            steady.vessel_position,
            lambda x, y: 0.0,
            settings,
        )

    def add_loads(self, start: Configuration, floor) -> None:
        """Springs at the contact points and constant share and tow forces."""
        mbs, geometry, model, steady = self.mbs, self.model.geometry, self.model, self.steady
        owners = [
            (self.bodies[4 + side], geometry.shoe_points[side], model.shoes[side])
            for side in range(2)
        ]
        owners.append((self.bodies[0], geometry.heel_points, model.heel_and_share))
        poses = [start.shoes[0], start.shoes[1], start.body]
        normal_forces = [*steady.skid_normal_force, steady.heel_normal_force]
        for (owner, points, element), pose, normal in zip(
            owners, poses, normal_forces, strict=True
        ):
            count = len(points)
            stiffness = (
                element.stiffness if hasattr(element, "stiffness") else element.heel_stiffness
            ) / count
            damping = (
                element.damping if hasattr(element, "damping") else element.heel_damping
            ) / count
            for local in points:
                anchor = pose.point(local)
                marker = self.point_marker(owner, local)
                # Springs in y and z only (a spring in x would hold the plough back); with
                # constant drag this keeps the stiffness structure of the real contacts.
                mbs.AddObject(
                    ObjectConnectorCartesianSpringDamper(
                        markerNumbers=[self.ground_point, marker],
                        stiffness=[0.0, stiffness, stiffness],
                        damping=[0.0, damping, damping],
                        offset=[0.0, anchor[1], anchor[2] + normal / count / stiffness],
                    )
                )
        share_marker = mbs.AddMarker(
            MarkerBodyPosition(bodyNumber=self.bodies[0], localPosition=[0, 0, 0])
        )
        tow_marker = mbs.AddMarker(
            MarkerBodyPosition(bodyNumber=self.bodies[0], localPosition=list(geometry.tow_point))
        )
        tow = np.asarray(steady.tow_force_vector)
        mbs.AddLoad(LoadForceVector(markerNumber=tow_marker, loadVector=list(tow)))
        mbs.AddLoad(LoadForceVector(markerNumber=share_marker, loadVector=[-tow[0], 0.0, 0.0]))
