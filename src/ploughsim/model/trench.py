"""The trench the share has cut: part of the simulation state.

The share tip cuts the trench floor; moments later the share base and heel bear on
that floor. Keeping the cut profile (tip elevation against distance) lets the heel
follow what the tip did, which gives the depth its relaxation over about one plough
length (towforce-notes section 2.2, "share follows its base").
"""

from __future__ import annotations

import numpy as np


class TrenchProfile:
    """Floor elevation of the cut trench along world x, appended as the share advances.

    Parameters
    ----------
    start_x, start_floor
        Share tip position and floor elevation at the start [m]; the trench behind the
        start is taken as already cut at that elevation (the run starts in steady state).
    """

    def __init__(self, start_x: float, start_floor: float, capacity: int = 4096):
        self._x = np.empty(capacity)
        self._z = np.empty(capacity)
        self._x[0], self._z[0] = start_x, start_floor
        self._count = 1

    def record(self, tip_x: float, tip_z: float) -> None:
        """Add the tip position of a new step; ignores positions not ahead of the last."""
        if tip_x <= self._x[self._count - 1]:
            return
        if self._count == self._x.size:
            self._x = np.resize(self._x, 2 * self._x.size)
            self._z = np.resize(self._z, 2 * self._z.size)
        self._x[self._count], self._z[self._count] = tip_x, tip_z
        self._count += 1

    def floor_height(self, x: float) -> float:
        """Floor elevation under world x [m]; before the start, the start floor."""
        count = self._count
        return float(np.interp(x, self._x[:count], self._z[:count]))

    @property
    def distance(self) -> np.ndarray:
        """Recorded tip x positions [m]."""
        return self._x[: self._count].copy()

    @property
    def floor(self) -> np.ndarray:
        """Recorded floor elevations [m]."""
        return self._z[: self._count].copy()
