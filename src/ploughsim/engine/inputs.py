"""What every plough engine adapter is given and hands on: model, settings, vessel, commands.

:class:`ploughsim.engine.exudyn_adapter.ExudynPlough` and
:class:`ploughsim.engine.reduced.ReducedPlough` share it, so the co-simulation step and
the controllers find the same attributes on either engine.
"""

from __future__ import annotations

import numpy as np


class EngineInputs:
    """The inputs of a plough engine that the co-simulation reads and changes.

    Parameters
    ----------
    model
        The plough model (its towline is the one used in the time domain).
    settings
        The integrator settings (``time_step``, ``duration``, ...).
    vessel_start
        Vessel tow point at t = 0 [m]; without ``vessel_motion`` the vessel moves at the
        model's speed along +x.
    depth_cylinder_commands
        Commanded depth-cylinder lengths (port, starboard) [m].
    vessel_motion
        Optional ``vessel_motion(t) -> (position, velocity)`` of the vessel tow point
        [m, m/s].
    """

    def __init__(self, model, settings, vessel_start, depth_cylinder_commands, vessel_motion):
        self.model = model
        self.settings = settings
        self.vessel_start = np.asarray(vessel_start, float)
        self.vessel_velocity = np.array([model.speed, 0.0, 0.0])
        if vessel_motion is None:
            vessel_origin, vessel_velocity = self.vessel_start, self.vessel_velocity

            def vessel_motion(time: float) -> tuple[np.ndarray, np.ndarray]:
                return vessel_origin + vessel_velocity * time, vessel_velocity

        self.vessel_motion = vessel_motion
        self.depth_cylinder_commands = tuple(float(v) for v in depth_cylinder_commands)
        self.steering_cylinder_commands = tuple(model.steering_cylinder_commanded_lengths())
