r"""The solved table: station inputs on a grid of nodes, interpolated multilinearly.

A station's inputs are its unit, the log strength multiplier :math:`\ln m`, the slope
angle along the route, the required share depth and the slope angle across. Each
continuous input is placed on a uniform grid of nodes (steps
``route.strength_resolution``, ``slope_resolution``, ``depth_resolution``,
``slope_resolution``); a station between nodes takes the multilinear blend of the
solved channels at the (up to 16) corners of its cell, and a
station on a node (within :data:`ON_NODE` of a step) takes that node alone. So a route
whose stations share inputs (one unit on a flat bed, say) costs one steady solve, and
any route costs as many solves as distinct nodes its stations touch, not one per
station. The interpolation error is second order in the steps; its size on the
example's inputs is measured by ``tests/test_route_assessment.py`` against exact solves.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

#: A value within this fraction of a step from a node is on the node.
ON_NODE = 1e-6

NodeKey = tuple[int, float, float, float, float]  # unit, ln m, along, depth, across


def _node(index: int, step: float) -> float:
    # rounded so that the same node reached from either side is one key
    return round(index * step, 12)


def _axis_corners(value: float, step: float, origin: float, bounds=None):
    """Nodes and weights of one input; nodes outside ``bounds`` are moved onto them and
    the weights taken on the moved nodes, so the blend stays exact at the bounds."""
    position = (value - origin) / step
    nearest = round(position)
    if abs(position - nearest) < ON_NODE:
        nodes = [_node(nearest, step, origin)]
    else:
        lower = math.floor(position)
        nodes = [_node(lower, step, origin), _node(lower + 1, step, origin)]
    if bounds is not None:
        nodes = sorted({round(min(max(node, bounds[0]), bounds[1]), 12) for node in nodes})
    if len(nodes) == 1:
        return [(nodes[0], 1.0)]
    fraction = (value - nodes[0]) / (nodes[1] - nodes[0])
    if fraction < ON_NODE:
        return [(nodes[0], 1.0)]
    if fraction > 1.0 - ON_NODE:
        return [(nodes[1], 1.0)]
    return [(nodes[0], 1.0 - fraction), (nodes[1], fraction)]


def _node(index: int, step: float, origin: float) -> float:
    # rounded so that the same node reached from either side is one key
    return round(origin + index * step, 12)


def station_corners(
    unit: int, inputs: Iterable[float], steps: Iterable[float], origins, bounds=None
):
    """The node keys (unit, then one node per input: ln m, slope along, depth, slope
    across) of a station's cell and their
    weights (summing to one). Each input's grid is ``origin + k step``: a case whose
    inputs sit on its origins (a uniform unit's low, best or high estimate on a flat
    bed) is solved exactly there. ``bounds`` per input, (low, high) or None, keep the
    nodes inside a range (the plough's depths)."""
    corners: list[tuple[tuple, float]] = [((unit,), 1.0)]
    inputs, steps, origins = tuple(inputs), tuple(steps), tuple(origins)
    bounds = bounds or (None,) * len(inputs)
    for value, step, origin, limits in zip(inputs, steps, origins, bounds, strict=True):
        corners = [
            ((*key, node), weight * node_weight)
            for key, weight in corners
            for node, node_weight in _axis_corners(value, step, origin, limits)
            if weight * node_weight > 0.0
        ]
    return corners


def blend(corners, values: dict, channels: tuple[str, ...]) -> dict[str, float]:
    """The weighted sum of the corners' channels (NaN if any corner is unsolved)."""
    return {
        name: float(sum(weight * values[key][name] for key, weight in corners)) for name in channels
    }


def dominant(corners) -> tuple:
    """The corner with the largest weight."""
    return max(corners, key=lambda corner: corner[1])[0]


def as_array(corners_per_station, values: dict, channel: str) -> np.ndarray:
    """One channel at every station."""
    return np.array(
        [sum(w * values[key][channel] for key, w in corners) for corners in corners_per_station]
    )
