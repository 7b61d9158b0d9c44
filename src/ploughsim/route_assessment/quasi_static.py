r"""Quasi-static assessment along KP: each station's steady tow, from the solved table.

For one case (low, best or high estimates, or one Monte Carlo realisation) every station
gets its strength multiplier :math:`\ln m = \ln m_{CPT} + \ln m_{case}`, its slopes
along and across (the node's bed is the plane of both, so roll and the port/starboard
split of the skid loads follow the side slope; the across slope binned to its nearest
node) and its required share depth; its
channels are blended from the table's nodes
(:mod:`ploughsim.route_assessment.node_table`), each node the decision of
:mod:`ploughsim.route_assessment.station_solve`. Then:

- achieved DoL :math:`= D - (h - h_r)` and its margin to the target;
- the duration of a station's length :math:`\ell_i` at its speed, :math:`\ell_i / V_i`,
  and the cumulative time;
- flags: insufficient information, speed limited, below target, ride-out, slope along
  (the plough slides with a slack line) and tipping (across slope or an unloaded skid),
  no steady state;
- the governing limit: the spread limit the tow runs at, ``maximum_depth`` where the
  plough's depth (not the pull) keeps it above the target, or ``none``.
"""

from __future__ import annotations

import numpy as np

from ploughsim.route_assessment.node_table import station_corners
from ploughsim.route_assessment.problem import RouteProblem, slope_flags
from ploughsim.route_assessment.station_solve import GOVERNING_LIMITS, NODE_CHANNELS

#: Node channels blended at a station (the node's flags are derived anew from them).
NODE_FLAGS = ("governing_limit", "speed_limited", "depth_limited", "ride_out", "solved")
BLENDED = tuple(name for name in NODE_CHANNELS if name not in NODE_FLAGS)
FLAGS = (
    "insufficient_information",
    "speed_limited",
    "below_target",
    "ride_out",
    "slope",
    "tipping",
    "no_steady_state",
)
#: DoL shortfall below which a station meets its target [m] (the servo's own precision
#: is far coarser; this only absorbs rounding).
DOL_TOLERANCE = 1e-3
GOVERNING = (*GOVERNING_LIMITS, "maximum_depth", "no_steady_state")


def case_offset(problem: RouteProblem, case: str) -> np.ndarray:
    """ln(estimate / best) of the low, best or high case, per unit."""
    if case == "best":
        return np.zeros(len(problem.ground.names))
    which = 0 if case == "low" else 1
    return np.log([ratios[which] for ratios in problem.ground.estimate_ratios])


def case_log_multiplier(problem: RouteProblem, case: str) -> np.ndarray:
    """ln m of the low, best or high case at every station."""
    return np.log(problem.ground.cpt_multiplier) + case_offset(problem, case)[problem.ground.unit]


def binned_across_slope(problem: RouteProblem) -> np.ndarray:
    """The across slope of each station on its nearest node of ``route.slope_resolution``
    [rad]: binned, not blended.

    Blending would put every station of a side slope between two nodes, so each
    (unit, slope along, depth) cell would be solved twice: measured, the route
    benchmark's table went from 39 to 69 nodes and the example's from 192 to 378, for
    across slopes under 0.52 deg. On its nearest node a station's roll is off by at most
    half a step (0.5 deg at 1 deg) and the port/starboard split by the split's change
    over half a step (1.7 % of the uphill skid load at 0.5 deg on the 180 t plough in
    soft clay, tests/test_route_across_slope.py); the tow force, nearly even in the
    slope, by 1e-4.
    """
    step = problem.steps[3]
    return np.round(problem.seabed.slope_across / step) * step


def station_inputs(problem: RouteProblem, log_multiplier: np.ndarray, offset=None):
    """The node corners of every station for the given ln m; the strength grid of each
    unit starts at ``offset[unit]`` (the case's ln(estimate / best); default zero), the
    slope grids (along and across) at level and the depth grid at the station's target
    DoL (so a flat station at its target is on a node); the across slope on its nearest
    node (:func:`binned_across_slope`)."""
    depth = problem.required_depth()
    seabed = problem.seabed
    across = binned_across_slope(problem)
    offset = np.zeros(len(problem.ground.names)) if offset is None else offset
    unit = problem.ground.unit
    depths = (problem.plough.minimum_depth, problem.plough.maximum_depth)
    return [
        station_corners(
            int(unit[i]),
            (log_multiplier[i], seabed.slope_along[i], depth[i], across[i]),
            problem.steps,
            (offset[unit[i]], 0.0, problem.target[i], 0.0),
            (None, None, depths, None),
        )
        for i in range(problem.station_count)
    ]


def needed_nodes(corners_per_station) -> set:
    """Every node a case touches."""
    return {key for corners in corners_per_station for key, _ in corners}


def _blend_all(corners_per_station, values: dict, names) -> dict[str, np.ndarray]:
    """Channels at every station, weights and node values as matrices (one pass)."""
    keys = sorted({key for corners in corners_per_station for key, _ in corners})
    column = {key: i for i, key in enumerate(keys)}
    table = np.array([[values[key][name] for name in names] for key in keys])
    weights = np.zeros((len(corners_per_station), len(keys)))
    for row, corners in enumerate(corners_per_station):
        for key, weight in corners:
            weights[row, column[key]] += weight
    blended = weights @ np.nan_to_num(table, nan=0.0)
    unsolved = weights @ np.isnan(table).astype(float) > 0.0
    blended[unsolved] = np.nan
    return {name: blended[:, i] for i, name in enumerate(names)}, weights, keys


def evaluate_case(
    problem: RouteProblem, log_multiplier: np.ndarray, values: dict, offset=None
) -> dict:
    """Every station's channels and flags for one case, from the solved nodes ``values``
    (``offset`` as for :func:`station_inputs`)."""
    corners = station_inputs(problem, log_multiplier, offset)
    channels, weights, keys = _blend_all(
        corners, values, (*BLENDED, "ride_out", "governing_limit", "solved")
    )
    seabed = problem.seabed
    limits = problem.limits
    dol = channels["share_depth"] - seabed.height_above_reference
    solved = np.isfinite(channels["speed"])
    ride_out = (channels["ride_out"] > 0.0) | (solved & (channels["share_depth"] <= 0.0))
    speed = np.where(solved, channels["speed"], np.nan)
    speed_limited = solved & (speed < limits.set_speed * (1.0 - 1e-6))
    below = ~solved | (dol < problem.target - DOL_TOLERANCE)
    along, across = slope_flags(problem)
    skid = np.minimum(channels["skid_normal_force_port"], channels["skid_normal_force_starboard"])
    tipping = across | (solved & (skid <= 0.0))
    insufficient = problem.ground.data_distance > problem.scenario.deck.route.max_data_spacing
    # the governing limit: the dominant node's limit where the tow runs slow
    dominant = np.argmax(weights, axis=1)
    node_limit = np.array([values[keys[i]]["governing_limit"] for i in dominant])
    governing = np.zeros(problem.station_count, dtype=int)
    governing[speed_limited] = np.nan_to_num(node_limit[speed_limited], nan=0).astype(int)
    capped = below & ~speed_limited & solved
    governing[capped] = GOVERNING.index("maximum_depth")
    governing[~solved & ~ride_out] = GOVERNING.index("no_steady_state")
    duration = problem.station_length() / speed
    duration = np.where(np.isfinite(duration), duration, np.nan)
    result = {name: channels[name] for name in BLENDED}
    result.update(
        speed=speed,
        depth_of_lowering=np.where(ride_out, 0.0, dol),
        margin=np.where(ride_out, 0.0, dol) - problem.target,
        meets_target=(~below & ~ride_out).astype(np.int8),
        duration=duration,
        cumulative_time=np.nancumsum(duration),
        strength_multiplier=np.exp(log_multiplier),
        governing_limit=governing,
    )
    for name, flag in zip(
        FLAGS,
        (insufficient, speed_limited, below, ride_out, along, tipping, ~solved & ~ride_out),
        strict=True,
    ):
        result[f"flag_{name}"] = flag.astype(np.int8)
    return result
