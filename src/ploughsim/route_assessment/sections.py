"""The route cut into sections for the time-domain tow: one ground unit, one target DoL.

A section is a maximal run of stations with the same ground unit and the same target
DoL. The time domain can only vary the soil law along one run for wedge-model profiles,
so the dynamic mode tows each section as its own run, on its own soil.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RouteSection:
    """Stations ``first`` to ``last`` (inclusive) of one unit and one target DoL.

    ``edges`` are the station boundaries as distances from the section's start [m]
    (``last - first + 2`` values, 0 first): station ``first + i`` stands for the route
    from ``edges[i]`` to ``edges[i + 1]`` (half way to each neighbour, as in the
    quasi-static durations), so the sections tile the route without gaps.
    """

    first: int
    last: int
    unit: int
    target: float
    start_kp: float
    edges: np.ndarray

    @property
    def stations(self) -> slice:
        return slice(self.first, self.last + 1)

    @property
    def length(self) -> float:
        """Route length the section's stations stand for [m]."""
        return float(self.edges[-1])


def route_sections(kp: np.ndarray, unit: np.ndarray, target: np.ndarray) -> list[RouteSection]:
    """The sections of stations ``kp`` [m] with their ``unit`` index and ``target`` DoL [m]."""
    edges = np.concatenate([[kp[0]], 0.5 * (kp[1:] + kp[:-1]), [kp[-1]]])
    sections, first = [], 0
    for index in range(1, kp.size + 1):
        changed = index == kp.size or (unit[index], target[index]) != (unit[first], target[first])
        if changed:
            own = edges[first : index + 1]
            sections.append(
                RouteSection(
                    first, index - 1, int(unit[first]), float(target[first]), own[0], own - own[0]
                )
            )
            first = index
    return sections
