r"""The pure parts of the dynamic towline: its seafloor grid and its internal step.

The MoorDyn-driving line itself is in the engine layer
(:class:`ploughsim.engine.moordyn_line.DynamicTowline`); what is here imports no engine
and is unit-tested alone. Frames as there: ploughsim's world frame, z up from the datum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

Vector = NDArray[np.float64]


class SeafloorGrid:
    """The seabed height on a grid, for MoorDyn's 3-D seafloor file.

    Parameters
    ----------
    x, y : array_like
        Increasing grid coordinates [m], ploughsim frame, at least two each.
    height : array_like
        Seabed elevation, shape (len(x), len(y)) [m], ploughsim frame (z up from the datum).
    """

    def __init__(self, x: ArrayLike, y: ArrayLike, height: ArrayLike) -> None:
        self.x, self.y = np.asarray(x, float), np.asarray(y, float)
        self.height = np.asarray(height, float)
        if (
            self.x.size < 2
            or self.y.size < 2
            or np.any(np.diff(self.x) <= 0)
            or np.any(np.diff(self.y) <= 0)
        ):
            raise ValueError("need at least two increasing grid coordinates in x and in y")
        if self.height.shape != (self.x.size, self.y.size):
            raise ValueError(f"height must have shape {(self.x.size, self.y.size)}")
        if not np.all(np.isfinite(self.height)):
            raise ValueError("seabed heights must be finite")

    @classmethod
    def sampled(cls, height, x_range, y_range, spacing: float = 1.0) -> SeafloorGrid:
        """Sample ``height(x, y)`` [m] over the ranges [m] at about ``spacing`` [m]."""
        x = np.linspace(*x_range, max(2, int(np.ceil((x_range[1] - x_range[0]) / spacing)) + 1))
        y = np.linspace(*y_range, max(2, int(np.ceil((y_range[1] - y_range[0]) / spacing)) + 1))
        return cls(x, y, [[float(height(float(a), float(b))) for b in y] for a in x])

    def file_text(self, water_depth: float) -> str:
        """MoorDyn's seafloor file: counts, x ticks, y ticks, then ``x y z`` rows (z of the
        bed in MoorDyn's frame, the free surface at 0)."""
        rows = [
            f"{self.x.size} {self.y.size}",
            " ".join(repr(float(v)) for v in self.x),
            " ".join(repr(float(v)) for v in self.y),
        ]
        for i, a in enumerate(self.x):
            for j, b in enumerate(self.y):
                rows.append(f"{float(a)!r} {float(b)!r} {float(self.height[i, j]) - water_depth!r}")
        return "\n".join(rows) + "\n"

    def heights_at(self, points: ArrayLike) -> Vector:
        """Bilinear heights between the grid points, as MoorDyn interpolates [m].

        ``points`` has shape (n, 2) or more columns (x, y first) [m]; outside the grid the
        edge values hold, as in MoorDyn.
        """
        from scipy.interpolate import RegularGridInterpolator

        if not hasattr(self, "_interpolate"):
            self._interpolate = RegularGridInterpolator((self.x, self.y), self.height)
        xy = np.asarray(points, float)[:, :2]
        clipped = np.column_stack(
            (np.clip(xy[:, 0], self.x[0], self.x[-1]), np.clip(xy[:, 1], self.y[0], self.y[-1]))
        )
        return self._interpolate(clipped)


def default_internal_step(
    segment_length: float,
    axial_stiffness: float,
    mass_per_length: float,
    coupling_time_step: float,
    courant: float = 0.5,
) -> float:
    r"""MoorDyn internal step [s]: ``courant`` times the axial wave transit time of a segment.

    :math:`\Delta t_M = C\,l/\sqrt{EA/m}`, rounded down to ``coupling_time_step / k`` with
    integer :math:`k` so that every coupling step holds a whole number of internal steps.
    ``segment_length`` [m], ``axial_stiffness`` [N], ``mass_per_length`` [kg/m],
    ``coupling_time_step`` [s], ``courant`` [-].
    """
    wave_speed = math.sqrt(axial_stiffness / mass_per_length)
    limit = courant * segment_length / wave_speed
    return coupling_time_step / max(1, math.ceil(coupling_time_step / limit - 1e-9))


@dataclass(frozen=True)
class DynamicLineSettings:
    """The deck's dynamic towline (``towline.kind = "dynamic"``) in the deck's water."""

    unstretched_length: float  # [m]
    shortest_length: float  # the shortest a winch can haul it in to [m]
    diameter: float  # [m]
    mass_per_length: float  # [kg/m]
    axial_stiffness: float  # EA [N]
    normal_drag_coefficient: float  # [-]
    tangential_drag_coefficient: float  # [-]
    normal_added_mass_coefficient: float  # [-]
    segments: int
    water_depth: float  # [m]
    water_density: float  # [kg/m^3]
    seabed_friction_coefficient: float  # [-]
    moordyn_output: Path | None  # folder for MoorDyn's own files, or None

    def internal_step(self, coupling_time_step: float) -> float:
        """MoorDyn's internal step [s] for the shortest segment the run can have, so the
        segments' Courant limit holds over the whole run (:func:`default_internal_step`)."""
        return default_internal_step(
            self.shortest_length / self.segments,
            self.axial_stiffness,
            self.mass_per_length,
            coupling_time_step,
        )
