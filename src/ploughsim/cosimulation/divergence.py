"""When a run has diverged: a non-finite state, an overturned plough, runaway motion."""

from __future__ import annotations

import math

import numpy as np

from ploughsim.engine.exudyn_adapter import EngineState

#: Pitch or roll beyond which the plough is taken to have overturned [rad].
OVERTURN_ANGLE = math.radians(45.0)
#: Speed, as a multiple of the tow speed, beyond which motion is taken as runaway [-].
RUNAWAY_SPEED_FACTOR = 10.0


def non_finite_state(state: EngineState) -> str | None:
    """The termination of a state with a non-finite body position, else None."""
    positions = [pose.position for pose in state.configuration.poses]
    if np.all(np.isfinite(np.concatenate(positions))):
        return None
    return f"diverged: non-finite state at t = {state.time:.3f} s"


def motion_divergence(
    time: float, pitch: float, roll: float, speed: float, tow_speed: float
) -> str | None:
    """The termination of an overturned plough or of runaway motion, else None.

    Parameters
    ----------
    time
        Simulated time [s].
    pitch, roll
        Body attitude [rad].
    speed
        Horizontal speed of the share tip [m/s].
    tow_speed
        The plough's tow speed [m/s].
    """
    if abs(pitch) > OVERTURN_ANGLE or abs(roll) > OVERTURN_ANGLE:
        return (
            f"diverged: plough overturning (pitch {math.degrees(pitch):.1f} deg, "
            f"roll {math.degrees(roll):.1f} deg) at t = {time:.3f} s"
        )
    if speed > RUNAWAY_SPEED_FACTOR * tow_speed + 1.0:
        return f"diverged: runaway motion ({speed:.2f} m/s) at t = {time:.3f} s"
    return None
