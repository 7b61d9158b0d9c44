r"""Recorded rows of a time-domain run reduced to its stations: mean and peak per station.

A row belongs to the station whose stretch of the section holds the share tip's distance
along the run :math:`d` (``distance``, from the tip's start): station :math:`i` takes the
rows with :math:`e_i \le d < e_{i+1}`, :math:`e` the section's station edges
(:class:`ploughsim.route_assessment.sections.RouteSection`). Rows are taken in chunks
and only sums, counts and maxima are kept, so memory does not grow with the run. The
time spent on a station is the time between the tip passing its two edges (linear
interpolation between rows).
"""

from __future__ import annotations

import numpy as np


class StationReduction:
    """Per-station sums, counts and peaks of named channels over chunks of rows.

    Parameters
    ----------
    edges
        Station edges along the run [m], increasing, the first 0.
    names
        The channels reduced.
    """

    def __init__(self, edges: np.ndarray, names: tuple[str, ...]):
        self.edges = np.asarray(edges, dtype=float)
        stations = self.edges.size - 1
        self.names = names
        self.sums = {name: np.zeros(stations) for name in names}
        self.peaks = {name: np.full(stations, -np.inf) for name in names}
        self.counts = np.zeros(stations, dtype=int)
        # time at which the tip first passed each edge; NaN until it has
        self.edge_times = np.full(self.edges.size, np.nan)
        self._previous: tuple[float, float] | None = None  # (time, distance) of the last row

    def add(self, time: np.ndarray, distance: np.ndarray, channels: dict[str, np.ndarray]):
        """Take one chunk of rows: times [s], tip distances [m], each channel's values."""
        station = np.searchsorted(self.edges, distance, side="right") - 1
        inside = (station >= 0) & (station < self.counts.size)
        for name in self.names:
            values = np.asarray(channels[name], dtype=float)[inside]
            np.add.at(self.sums[name], station[inside], values)
            np.maximum.at(self.peaks[name], station[inside], values)
        np.add.at(self.counts, station[inside], 1)
        self._edge_times(np.asarray(time, float), np.asarray(distance, float))

    def _edge_times(self, time: np.ndarray, distance: np.ndarray) -> None:
        if self._previous is not None:  # the step from the last chunk's row into this one
            time = np.concatenate([[self._previous[0]], time])
            distance = np.concatenate([[self._previous[1]], distance])
        if time.size == 0:
            return
        self._previous = (float(time[-1]), float(distance[-1]))
        # the tip may stand still or surge back for a moment: its furthest point so far
        reached = np.maximum.accumulate(distance)
        if self.edges.size and np.isnan(self.edge_times[0]) and reached[0] >= self.edges[0]:
            self.edge_times[0] = time[0]
        waiting = np.isnan(self.edge_times) & (self.edges <= reached[-1])
        for index in np.flatnonzero(waiting):
            after = int(np.searchsorted(reached, self.edges[index], side="left"))
            if after == 0:
                self.edge_times[index] = time[0]
                continue
            d0, d1 = reached[after - 1], reached[after]
            share = 0.0 if d1 == d0 else (self.edges[index] - d0) / (d1 - d0)
            self.edge_times[index] = time[after - 1] + share * (time[after] - time[after - 1])

    def means(self) -> dict[str, np.ndarray]:
        """Mean of each channel per station; NaN where no row fell on the station."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return {
                name: np.where(self.counts > 0, total / self.counts, np.nan)
                for name, total in self.sums.items()
            }

    def maxima(self) -> dict[str, np.ndarray]:
        """Peak of each channel per station; NaN where no row fell on the station."""
        return {name: np.where(self.counts > 0, peak, np.nan) for name, peak in self.peaks.items()}

    def durations(self) -> np.ndarray:
        """Time the tip took over each station [s]; NaN where it did not pass both edges."""
        return np.diff(self.edge_times)
