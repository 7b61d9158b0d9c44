r"""Compiled rigid-body kinematics the force laws' callers need at every evaluation.

The engine hands its connectors Tait-Bryan angles in the x-y-z order; the body-to-world
rotation is :math:`R = R_x(a_0)\,R_y(a_1)\,R_z(a_2)` (convention verified end to end by
tests/test_statics.py, see :mod:`ploughsim.engine.exudyn_adapter`).
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.laws.compiled import compiled


@compiled
def rotation_from_xyz_angles_law(first, second, third):
    """:math:`R_x(a_0) R_y(a_1) R_z(a_2)` [-], shape (3, 3), from the angles [rad]."""
    c0, s0 = math.cos(first), math.sin(first)
    c1, s1 = math.cos(second), math.sin(second)
    c2, s2 = math.cos(third), math.sin(third)
    rotation = np.empty((3, 3))
    rotation[0, 0] = c1 * c2
    rotation[0, 1] = -c1 * s2
    rotation[0, 2] = s1
    rotation[1, 0] = s0 * s1 * c2 + c0 * s2
    rotation[1, 1] = -s0 * s1 * s2 + c0 * c2
    rotation[1, 2] = -s0 * c1
    rotation[2, 0] = -c0 * s1 * c2 + s0 * s2
    rotation[2, 1] = c0 * s1 * s2 + s0 * c2
    rotation[2, 2] = c0 * c1
    return rotation
