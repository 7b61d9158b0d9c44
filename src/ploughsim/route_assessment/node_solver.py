"""Solve the table's nodes: in this process, or as a sweep on the Dask runner.

The nodes are independent steady solves, so they are the unit of parallel work: the
Monte Carlo realisations then only interpolate among them. On Dask the nodes are one
axis of :func:`ploughsim.studies.sweep.run_sweep` (case store, resume, failed cases
marked), the worker rebuilding the scenario from its canonical JSON.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from pathlib import Path

import numpy as np

from ploughsim.deck.loader import Scenario
from ploughsim.route_assessment.station_solve import NODE_CHANNELS, SpreadLimits, solve_node


def node_soil(soil: dict, parameter: str | None, best: float | None, log_multiplier: float):
    """The unit's soil with its parameter at best x exp(ln m)."""
    if parameter is None:
        return soil
    return {**soil, parameter: best * math.exp(log_multiplier)}


def _node_arguments(problem, key) -> tuple:
    unit, log_multiplier, along, depth, across = key
    ground = problem.ground
    soil = node_soil(ground.soils[unit], ground.parameters[unit], ground.best[unit], log_multiplier)
    # the node's bed is the plane of its slopes along and across; a grid node outside
    # the plough's depth range is solved at the range's end
    plough = problem.plough
    return soil, along, across, float(np.clip(depth, plough.minimum_depth, plough.maximum_depth))


def solve_nodes_here(problem, keys) -> dict:
    """Solve each node key in this process."""
    values, last, previous = {}, None, None
    # in turn by unit, slopes, depth, strength: each warm-starts the next on the same
    # bed; across slopes a warm start was measured to cost more than a cold one (on a
    # slope the heights at the layback move by metres)
    for key in sorted(keys, key=lambda key: (key[0], key[2], key[4], key[3], key[1])):
        same_bed = previous is not None and (previous[2], previous[4]) == (key[2], key[4])
        values[key], last = solve_node(
            problem.scenario,
            *_node_arguments(problem, key),
            problem.limits,
            last if same_bed else None,
            problem.plough.minimum_depth,
        )
        previous = key
    return values


def node_case(
    point, deck_json: str, deck_source: str, nodes: str, limits: tuple, shallowest: float
) -> dict:
    """Dask case: solve node ``point['node']`` of the JSON list ``nodes``."""
    scenario = Scenario.from_canonical_json(deck_json, deck_source)
    soil, along, across, depth = json.loads(nodes)[int(point["node"])]
    limits = SpreadLimits(*limits)
    return solve_node(scenario, soil, along, across, depth, limits, None, shallowest)[0]


def solve_nodes_on_dask(problem, keys, store: Path, workers, scheduler, progress) -> dict:
    """Solve the node keys as a sweep in ``store`` (resumable) on a Dask cluster."""
    from ploughsim.studies.sweep import SweepAxis, run_sweep, scenario_provenance

    keys = sorted(keys)
    nodes = json.dumps([_node_arguments(problem, key) for key in keys])
    limits = problem.limits
    case = functools.partial(
        node_case,
        deck_json=problem.scenario.canonical_json,
        deck_source=str(problem.scenario.source or ""),
        nodes=nodes,
        limits=(
            limits.bollard_pull,
            limits.render_tension,
            limits.rated_tow_force,
            limits.set_speed,
            limits.minimum_useful_speed,
        ),
        shallowest=problem.plough.minimum_depth,
    )
    provenance = {
        **scenario_provenance(problem.scenario),
        "study": "route_nodes",
        "nodes_sha256": hashlib.sha256(nodes.encode()).hexdigest(),
    }
    dataset = run_sweep(
        case,
        [SweepAxis("node", tuple(range(len(keys))), long_name="solved table node")],
        store=store,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        provenance=provenance,
    )
    values = {}
    for index, key in enumerate(keys):
        row = dataset.isel(node=index)
        ok = str(row["status"].values) == "ok"
        values[key] = {
            name: float(row[name].values) if ok and name in row else np.nan
            for name in NODE_CHANNELS
        }
    return values
