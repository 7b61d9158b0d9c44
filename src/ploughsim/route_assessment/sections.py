"""The route's stations in stretches: the towed range, and its sections (one ground unit,
one target DoL) the dynamic mode reports by.

A station stands for the route half way to each neighbour (as in the quasi-static
durations), so the stretches tile the route without gaps. The dynamic mode tows its
range in one run (:mod:`ploughsim.route_assessment.dynamic`); the sections are where the
unit or the target changes along it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ploughsim.deck.errors import DeckError


@dataclass(frozen=True)
class RouteStretch:
    """Stations ``first`` to ``last`` (inclusive).

    ``edges`` are the station boundaries as KP distances from the stretch's start
    ``start_kp`` [m] (``last - first + 2`` values, 0 first): station ``first + i`` stands
    for the route from ``edges[i]`` to ``edges[i + 1]``.
    """

    first: int
    last: int
    start_kp: float
    edges: np.ndarray

    @property
    def stations(self) -> slice:
        return slice(self.first, self.last + 1)

    @property
    def length(self) -> float:
        """Route length the stretch's stations stand for [m]."""
        return float(self.edges[-1])


@dataclass(frozen=True)
class RouteSection(RouteStretch):
    """A stretch of one ground unit and one target DoL."""

    unit: int = 0
    target: float = math.nan


def station_edges(kp: np.ndarray) -> np.ndarray:
    """The stations' edges [m]: the route's ends and half way between neighbours."""
    return np.concatenate([[kp[0]], 0.5 * (kp[1:] + kp[:-1]), [kp[-1]]])


def _stretch(edges: np.ndarray, first: int, last: int) -> tuple[float, np.ndarray]:
    own = edges[first : last + 2]
    return float(own[0]), own - own[0]


def route_sections(kp: np.ndarray, unit: np.ndarray, target: np.ndarray) -> list[RouteSection]:
    """The sections of stations ``kp`` [m] with their ``unit`` index and ``target`` DoL [m]."""
    edges = station_edges(kp)
    sections, first = [], 0
    for index in range(1, kp.size + 1):
        changed = index == kp.size or (unit[index], target[index]) != (unit[first], target[first])
        if changed:
            start, own = _stretch(edges, first, index - 1)
            sections.append(
                RouteSection(first, index - 1, start, own, int(unit[first]), float(target[first]))
            )
            first = index
    return sections


def towed_stretch(kp: np.ndarray, kp_range: tuple[float, float] | None) -> RouteStretch:
    """The stations the dynamic tow covers: those with a KP in ``kp_range`` (inclusive;
    None: every station).

    Raises
    ------
    DeckError
        Naming ``route.dynamic_kp_range`` when fewer than two stations lie in the range.
    """
    if kp_range is None:
        first, last = 0, kp.size - 1
    else:
        inside = np.flatnonzero((kp >= kp_range[0]) & (kp <= kp_range[1]))
        if inside.size < 2:
            raise DeckError(
                [
                    (
                        "route.dynamic_kp_range",
                        f"must hold at least two stations (the route's KP {kp[0]:g} m to "
                        f"{kp[-1]:g} m); [{kp_range[0]:g}, {kp_range[1]:g}] m holds "
                        f"{inside.size}",
                    )
                ]
            )
        first, last = int(inside[0]), int(inside[-1])
    start, own = _stretch(station_edges(kp), first, last)
    return RouteStretch(first, last, start, own)
