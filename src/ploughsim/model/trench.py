"""The trench the share has cut: part of the simulation state.

The share tip cuts the trench floor; moments later the share base and heel bear on
that floor. Keeping the cut profile (tip elevation against distance) lets the heel
follow what the tip did, which gives the depth its relaxation over about one plough
length (docs/references.md#plough-kinematics, "share follows its base").

Across the trench the floor is tilted as the bed was where it was cut (the share rolls
with the plough on its skids), and behind the start it continues the steady state's
floor (the bed's tangent plane at the tip, lowered to the tip: :func:`ploughsim.steady.
steady_floor`), so a run on a sloped bed starts where its steady state was solved.
"""

from __future__ import annotations

import numpy as np


class TrenchProfile:
    """Floor elevation of the cut trench, appended as the share advances along world x.

    Parameters
    ----------
    start_x, start_floor
        Share tip position and floor elevation at the start [m].
    slope
        Floor slope :math:`\\partial z/\\partial x` behind the start [-]: the trench there
        is taken as already cut parallel to the bed (the run starts in steady state).
    cross_slope
        Floor slope across, :math:`\\partial z/\\partial y`, at the start [-].
    start_y
        Share tip y at the start [m], about which the floor is tilted across.
    """

    def __init__(
        self,
        start_x: float,
        start_floor: float,
        capacity: int = 4096,
        slope: float = 0.0,
        cross_slope: float = 0.0,
        start_y: float = 0.0,
    ):
        self._x = np.empty(capacity)
        self._z = np.empty(capacity)
        self._y = np.empty(capacity)
        self._cross = np.empty(capacity)
        self._x[0], self._z[0], self._y[0], self._cross[0] = (
            start_x,
            start_floor,
            start_y,
            cross_slope,
        )
        self._count = 1
        self.slope = float(slope)

    def record(
        self, tip_x: float, tip_z: float, tip_y: float = 0.0, cross_slope: float = 0.0
    ) -> None:
        """Add the tip position of a new step, and the bed's cross slope there [-].

        Positions not ahead of the last are ignored.
        """
        if tip_x <= self._x[self._count - 1]:
            return
        if self._count == self._x.size:
            for name in ("_x", "_z", "_y", "_cross"):
                setattr(self, name, np.resize(getattr(self, name), 2 * self._x.size))
        index = self._count
        self._x[index], self._z[index] = tip_x, tip_z
        self._y[index], self._cross[index] = tip_y, cross_slope
        self._count += 1

    def floor_height(self, x: float, y: float | None = None) -> float:
        """Floor elevation under world (x, y) [m]; ``y`` None: on the tip's line.

        Behind the start the floor continues at :attr:`slope`; ahead of the last record
        it is held level (the tip has not cut it yet).
        """
        last = self._count - 1
        xs = self._x
        if x < xs[0]:
            height = self._z[0] + self.slope * (x - xs[0])
            index, weight = 0, 0.0
        else:
            # one bracket for the three recorded columns (the heel asks several times a step)
            index = min(int(np.searchsorted(xs[: last + 1], x, side="right")) - 1, last)
            weight = 0.0
            if index < last:
                weight = (x - xs[index]) / (xs[index + 1] - xs[index])
            height = self._between(self._z, index, weight)
        if y is None:
            return float(height)
        centre = self._between(self._y, index, weight)
        cross = self._between(self._cross, index, weight)
        return float(height + cross * (y - centre))

    @staticmethod
    def _between(column: np.ndarray, index: int, weight: float) -> float:
        if weight == 0.0:
            return float(column[index])
        return float(column[index] + weight * (column[index + 1] - column[index]))

    @property
    def distance(self) -> np.ndarray:
        """Recorded tip x positions [m]."""
        return self._x[: self._count].copy()

    @property
    def floor(self) -> np.ndarray:
        """Recorded floor elevations on the tip's line [m]."""
        return self._z[: self._count].copy()
