"""The route table's node solves in batches: warm-started along a batch, equal to cold solves.

The reference is each node solved cold (a fresh :class:`NodeCase` call per node, no
initial state): a batch warm-starts each node's steady solve from the node before it on
the same bed, which must change where Newton starts, not where it ends. The in-process
path (:func:`solve_nodes_here`) is the same solver in the same order, so it equals a
batch over all the nodes bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from route_decks import target_table, unit_table, write_deck

from ploughsim.deck.loader import load_scenario
from ploughsim.route_assessment import node_solver
from ploughsim.route_assessment.node_solver import node_case, solve_nodes_here, warm_order
from ploughsim.route_assessment.problem import prepare_route

#: Two beds (depth 1.5 m and 1.3 m on the level), five strengths on the first: the warm
#: order takes the 1.3 m bed first, then the 1.5 m one from the weakest soil up.
# node keys (unit, ln m, slope along, depth, slope across)
KEYS = [(0, lnm, 0.0, 1.5, 0.0) for lnm in (0.3, -0.3, 0.15, 0.0, -0.15)] + [
    (0, 0.0, 0.0, 1.3, 0.0)
]


@pytest.fixture(scope="module")
def problem(tmp_path_factory):
    folder = tmp_path_factory.mktemp("route")
    units = unit_table(
        "U", 0, 400, 'parameter = "undrained_shear_strength"\nlow = "4 kPa"\nhigh = "6 kPa"'
    )
    route = f'station_spacing = "50 m"\n{units}{target_table(0, 400, 1.5)}'
    return prepare_route(load_scenario(write_deck(folder, route)))


def test_a_batch_warm_starts_along_a_bed_and_equals_cold_solves(problem, monkeypatch):
    keys = warm_order(KEYS)
    assert [key[3] for key in keys] == [1.3] + [1.5] * 5
    assert [key[1] for key in keys[1:]] == [-0.3, -0.15, 0.0, 0.15, 0.3]
    case = node_case(problem, keys)
    cold = [case({"node": index}) for index in range(len(keys))]

    starts = []
    solve_node = node_solver.solve_node

    def spy(*args):
        starts.append(args[6] is not None)  # the initial state it is given
        return solve_node(*args)

    monkeypatch.setattr(node_solver, "solve_node", spy)
    batch = case.start_batch()
    warm = [batch({"node": index}) for index in range(len(keys))]
    # cold at the first node, then from the node before: all on the same slopes (the
    # solution at 1.3 m moved to 1.5 m first, depth_shift.py)
    assert starts == [False, True, True, True, True, True]
    worst = 0.0
    for name in ("tow_force", "share_depth", "speed", "pitch", "skid_normal_force_port"):
        values = np.array([node[name] for node in warm])
        reference = np.array([node[name] for node in cold])
        assert np.all(np.isfinite(values))
        worst = max(worst, float(np.max(np.abs(values / reference - 1.0))))
        # a warm start that led Newton elsewhere (another equilibrium) would be far off;
        # measured 3.1e-10 at most (2026-12-24); Newton's own tolerance (1e-8 on the
        # residual) bounds what a start may change
        np.testing.assert_allclose(values, reference, rtol=1e-8, atol=0.0, err_msg=name)
    print(f"largest relative difference, warm against cold: {worst:.2g}")
    # the soil gets stronger along the bed (x 1.8 in strength, tow +8 %): each warm start
    # was from another equilibrium than the node's own
    tow = [node["tow_force"] for node in warm[1:]]
    assert tow == sorted(tow) and tow[-1] > 1.05 * tow[0]

    monkeypatch.setattr(node_solver, "solve_node", solve_node)
    here = solve_nodes_here(problem, KEYS)
    for key, node in zip(keys, warm, strict=True):
        assert here[key] == node  # one solver, one order: bit for bit
