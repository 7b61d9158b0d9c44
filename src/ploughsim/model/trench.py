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

from ploughsim.laws.trench import trench_floor_law

#: Length of cut trench kept in memory behind the share tip [m]. The heel bears a few
#: metres behind the tip and nothing else touches the floor, so older stations are only
#: output: the results stream stores them chunk by chunk (:mod:`ploughsim.output.stream`)
#: and the profile forgets them, which keeps a run's memory flat however long it tows.
KEPT_LENGTH = 500.0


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
    kept_length
        Trench kept behind the latest station [m] (:data:`KEPT_LENGTH`).
    """

    def __init__(
        self,
        start_x: float,
        start_floor: float,
        capacity: int = 4096,
        slope: float = 0.0,
        cross_slope: float = 0.0,
        start_y: float = 0.0,
        kept_length: float = KEPT_LENGTH,
    ):
        self.kept_length = float(kept_length)
        self._forgotten = 0  # stations dropped from the front so far
        self._read = 0  # stations handed out by stations_since: only those may be dropped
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
        self._start_x = float(start_x)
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
            self._make_room(tip_x)
        index = self._count
        self._x[index], self._z[index] = tip_x, tip_z
        self._y[index], self._cross[index] = tip_y, cross_slope
        self._count += 1

    def _make_room(self, tip_x: float) -> None:
        """Forget the stations beyond :attr:`kept_length` behind the tip, else grow."""
        old = int(np.searchsorted(self._x[: self._count], tip_x - self.kept_length)) - 1
        old = min(old, self._read - self._forgotten)  # never one the results have not seen
        if old > self._count // 2:  # at least half the buffer freed: shift, do not grow
            for column in (self._x, self._z, self._y, self._cross):
                column[: self._count - old] = column[old : self._count]
            self._count -= old
            self._forgotten += old
            return
        for name in ("_x", "_z", "_y", "_cross"):
            setattr(self, name, np.resize(getattr(self, name), 2 * self._x.size))

    @property
    def columns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The station buffers (tip x, floor z, tip y, cross slope), valid up to
        :attr:`count`, for compiled code that reads them, or writes stations into them in
        place (the compiled co-simulation) and then sets :attr:`count`."""
        return self._x, self._z, self._y, self._cross

    @property
    def count(self) -> int:
        """Stations held in :attr:`columns`."""
        return self._count

    @count.setter
    def count(self, value: int) -> None:
        if not self._count <= value <= self._x.size:
            raise ValueError(
                f"trench station count must stay within {self._count} to {self._x.size}, "
                f"got {value}"
            )
        self._count = int(value)

    @property
    def recorded(self) -> int:
        """Number of stations recorded since the start, forgotten ones included."""
        return self._forgotten + self._count

    def stations_since(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """Tip x and floor elevation of the stations recorded from ``index`` on [m].

        Stations are forgotten only once they have been handed out here, so a reader
        that asks with the count it had (:attr:`recorded`) loses none however seldom it
        reads; between reads the profile may grow beyond the kept length.

        Raises
        ------
        IndexError
            If ``index`` asks for stations already handed out and forgotten.
        """
        first = index - self._forgotten
        if first < 0:
            raise IndexError(f"trench stations from {index} on were partly forgotten")
        self._read = self.recorded
        return self._x[first : self._count].copy(), self._z[first : self._count].copy()

    def floor_height(self, x: float, y: float | None = None) -> float:
        """Floor elevation under world (x, y) [m]; ``y`` None: on the tip's line.

        Behind the start (or behind the kept length, where nothing bears) the floor
        continues at :attr:`slope` from the oldest station kept; ahead of the last record
        it is held level (the tip has not cut it yet).
        """
        return trench_floor_law(
            self._x,
            self._z,
            self._y,
            self._cross,
            self._count,
            self.slope,
            float(x),
            0.0 if y is None else float(y),
            y is not None,
        )

    @property
    def start_x(self) -> float:
        """Tip x at the start of the run [m] (the first station ever recorded)."""
        return self._start_x
