r"""A Newton start at a new share depth from a steady state at another: the cheap cold start.

A steady state at depth :math:`D_0` is a poor start at :math:`D_1` a few decimetres away
(the skids would sit :math:`D_1 - D_0` in or above the bed: Newton backtracks for many
steps), and the kinematic cold start (:func:`ploughsim.steady.steady_state` without
``initial``) places the arms by scanning 241 arm angles a side three times. Here the
solution is moved instead: the body lowered by :math:`D_1 - D_0` with its pitch, roll and
yaw kept, each skid arm turned, by Brent's method in a bracket of 0.3 rad about its
angle, until its shoe sits as deep in the bed as it did (each shoe's pitch turned back by
the same angle, so the shoe keeps its attitude), and the depth-cylinder command changed
by the cylinder's change of length. Everything else (the towline's layback, the
contacts' loads) is as solved at :math:`D_0`, which Newton then corrects in a few steps.

Only a start: the steady solve decides the equilibrium (to its own tolerance), and where
Newton fails from it the kinematic cold start is tried as usual.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ploughsim.model.geometry import SHOE_PITCH, configuration, depth_cylinder_length

#: Half-width of the bracket searched for each arm's new angle [rad].
ARM_BRACKET = 0.3


@dataclass(frozen=True)
class ShiftedStart:
    """What :func:`ploughsim.steady.steady_state` reads of an ``initial`` state."""

    coordinates: np.ndarray
    depth_cylinder_command: float
    share_depth: float


def _shoe_clearance(model, q: np.ndarray, side: int) -> float:
    """Height of a shoe's sole centre above the bed under it [m] (negative: sunk)."""
    geometry = model.geometry
    centre = configuration(geometry, q).shoes[side].point(geometry.shoe_points[side].mean(axis=0))
    return float(centre[2] - model.seabed.height(centre[0], centre[1]))


def shifted_start(model, solution, depth: float) -> ShiftedStart | None:
    """``solution`` (a steady state of ``model``'s plough at another depth) moved to the
    share depth ``depth`` [m]; None where an arm cannot place its shoe within the bracket.
    """
    old = np.asarray(solution.coordinates, dtype=float)
    q = old.copy()
    # the body frame's z is the share tip's height: lower it by the extra depth
    q[2] -= depth - float(solution.share_depth)
    geometry = model.geometry
    for side in range(2):
        arm = 7 + side
        wanted = _shoe_clearance(model, old, side)

        def excess(angle: float, side: int = side, arm: int = arm, wanted=wanted) -> float:
            trial = q.copy()
            trial[arm] = angle
            if geometry.shoe_pitch_is_free:
                trial[SHOE_PITCH + side] = old[SHOE_PITCH + side] - (angle - old[arm])
            return _shoe_clearance(model, trial, side) - wanted

        low, high = old[arm] - ARM_BRACKET, old[arm] + ARM_BRACKET
        try:
            angle = brentq(excess, low, high, xtol=1e-10)
        except ValueError:  # no sign change: the shoe cannot reach the bed nearby
            return None
        q[arm] = angle
        if geometry.shoe_pitch_is_free:
            q[SHOE_PITCH + side] = old[SHOE_PITCH + side] - (angle - old[arm])
    stroke = depth_cylinder_length(geometry, 0, q[7]) - depth_cylinder_length(geometry, 0, old[7])
    return ShiftedStart(q, float(solution.depth_cylinder_command) + stroke, depth)
