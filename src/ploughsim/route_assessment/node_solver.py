"""Solve the table's nodes: in this process, or as a sweep on the Dask runner.

The nodes are independent steady solves, so they are the unit of parallel work: the
Monte Carlo realisations then only interpolate among them. Both paths solve the nodes in
one order (:func:`warm_order`) with one :class:`WarmNodeSolver`, which warm-starts each
node from the solution of the node before it when both lie on the same bed. On Dask the
nodes are one axis of :func:`ploughsim.studies.sweep.run_sweep` (case store, resume,
failed cases marked) in that order; each batch of consecutive nodes runs on one worker
with a solver of its own (:class:`NodeCase`), so only a batch's first node starts cold.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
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


def warm_order(keys) -> list:
    """The node keys ``(unit, ln m, slope along, depth, slope across)`` in solving order:
    by unit, slopes, depth, strength, so that each warm-starts the next on the same bed."""
    return sorted(keys, key=lambda key: (key[0], key[2], key[4], key[3], key[1]))


def _bed(key) -> tuple:
    # across slopes a warm start was measured to cost more than a cold one (on a slope the
    # heights at the layback move by metres): only the same slopes warm-start; a solution
    # at another depth is moved to the node's depth first (depth_shift.py)
    return (key[2], key[4])


class WarmNodeSolver:
    """Solves nodes one after another, each from the last one's steady state when the
    two share their bed (:func:`_bed` of the keys), else cold.

    Parameters
    ----------
    scenario
        The route's base scenario.
    limits
        The spread's limits.
    shallowest
        The plough's shallowest depth of steady towing [m].
    """

    def __init__(self, scenario: Scenario, limits: SpreadLimits, shallowest: float):
        self.scenario, self.limits, self.shallowest = scenario, limits, shallowest
        self.last = None  # the last node's steady state
        self.bed = None  # and its bed

    def solve(self, arguments, bed) -> dict[str, float]:
        """The channels of the node of ``arguments`` (soil, slope along and across,
        depth) on ``bed``."""
        values, self.last = solve_node(
            self.scenario,
            *arguments,
            self.limits,
            self.last if self.bed is not None and self.bed == bed else None,
            self.shallowest,
        )
        self.bed = bed
        return values


def solve_nodes_here(problem, keys) -> dict:
    """Solve each node key in this process."""
    solver = WarmNodeSolver(problem.scenario, problem.limits, problem.plough.minimum_depth)
    return {key: solver.solve(_node_arguments(problem, key), _bed(key)) for key in warm_order(keys)}


@dataclass(frozen=True)
class NodeCase:
    """Dask case function: solve node ``point['node']`` of the JSON list ``nodes``, each
    entry ``[arguments, bed]``; a batch (:meth:`start_batch`) solves its nodes in turn
    with one :class:`WarmNodeSolver`, a single call cold.

    The deck travels as its canonical JSON and is read once per batch."""

    deck_json: str
    deck_source: str
    nodes: str
    limits: tuple
    shallowest: float

    def start_batch(self):
        """The callable that solves a batch's nodes, warm-starting along the batch."""
        solver = WarmNodeSolver(
            Scenario.from_canonical_json(self.deck_json, self.deck_source),
            SpreadLimits(*self.limits),
            self.shallowest,
        )
        nodes = json.loads(self.nodes)

        def solve(point) -> dict[str, float]:
            arguments, bed = nodes[int(point["node"])]
            return solver.solve(arguments, tuple(bed))

        return solve

    def __call__(self, point) -> dict[str, float]:
        return self.start_batch()(point)


def node_case(problem, keys) -> NodeCase:
    """The Dask case function of the node keys, in the order given (node i: ``keys[i]``)."""
    limits = problem.limits
    return NodeCase(
        problem.scenario.canonical_json,
        str(problem.scenario.source or ""),
        json.dumps([[_node_arguments(problem, key), _bed(key)] for key in keys]),
        (
            limits.bollard_pull,
            limits.render_tension,
            limits.rated_tow_force,
            limits.set_speed,
            limits.minimum_useful_speed,
        ),
        problem.plough.minimum_depth,
    )


def solve_nodes_on_dask(problem, keys, store: Path, workers, scheduler, progress) -> dict:
    """Solve the node keys as a sweep in ``store`` (resumable) on a Dask cluster."""
    from ploughsim.studies.sweep import SweepAxis, run_sweep, scenario_provenance

    keys = warm_order(keys)
    case = node_case(problem, keys)
    provenance = {
        **scenario_provenance(problem.scenario),
        "study": "route_nodes",
        "nodes_sha256": hashlib.sha256(case.nodes.encode()).hexdigest(),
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
