"""Rotation matrices and the attitude convention used throughout ploughsim.

Body attitude is reported as yaw, pitch, roll with R = Rz(yaw) Ry(-pitch) Rx(roll):
yaw positive turns the bow to port, pitch positive lifts the bow (nose up), roll positive
lifts the port side. The multibody engine hands its connectors Tait-Bryan angles in the
x-y-z order (R = Rx Ry Rz), converted here by :func:`rotation_from_xyz_angles`.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.laws.kinematics import rotation_from_xyz_angles_law


def rotation_x(angle: float) -> np.ndarray:
    """Rotation about x by ``angle`` [rad] (right hand)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(angle: float) -> np.ndarray:
    """Rotation about y by ``angle`` [rad] (right hand: +x turns toward -z)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_z(angle: float) -> np.ndarray:
    """Rotation about z by ``angle`` [rad] (right hand: +x turns toward +y)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_from_attitude(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Body-to-world rotation from roll, pitch (nose up positive) and yaw [rad]."""
    return rotation_z(yaw) @ rotation_y(-pitch) @ rotation_x(roll)


def attitude_from_rotation(rotation: np.ndarray) -> tuple[float, float, float]:
    """Inverse of :func:`rotation_from_attitude`: (roll, pitch, yaw) [rad]."""
    yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    pitch = math.asin(max(-1.0, min(1.0, rotation[2, 0])))
    roll = math.atan2(rotation[2, 1], rotation[2, 2])
    return roll, pitch, yaw


def rotation_from_xyz_angles(angles) -> np.ndarray:
    """R = Rx(a0) Ry(a1) Rz(a2) from the engine's Tait-Bryan angles [rad]."""
    return rotation_from_xyz_angles_law(float(angles[0]), float(angles[1]), float(angles[2]))


def small_rotation_vector(rotation_change: np.ndarray) -> np.ndarray:
    """Rotation vector of a near-identity rotation matrix (first order) [rad]."""
    skew = 0.5 * (rotation_change - rotation_change.T)
    return np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
