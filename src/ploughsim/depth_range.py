"""The trench depths a plough can hold in steady towing, found with the steady solve itself.

The linkage alone (:meth:`ploughsim.model.assembly.PloughModel.reachable_depths`) gives an
outer bound: the arm poses the cylinder stroke allows, on a rigid bed. Whether a depth
inside it can be towed also depends on the contacts' sinkage, the pitch the heel and
the share loads set, and the shoes staying on the bed, which only the steady solve knows.
So the range ``check`` and ``run`` report is found by bisection on
:func:`ploughsim.steady.steady_state`, the same solve a run starts from: a depth this
range calls reachable solves, and the run starts from it.
"""

from __future__ import annotations

import time

from ploughsim.build.geometry import build_mechanism_geometry
from ploughsim.deck.loader import DeckError, Scenario
from ploughsim.model.assembly import linkage_depth_range
from ploughsim.steady import SteadyStateError, steady_state

#: Resolution of the reported depth limits [m].
DEPTH_RESOLUTION = 0.01
#: Wall-clock time the search may take [s]; past it the limits found so far are given
#: (each is a depth that solves), so that a refusal never makes ``check`` hang.
SEARCH_TIME_LIMIT = 30.0


def _solves(scenario: Scenario, depth: float) -> bool:
    try:
        steady_state(scenario.with_changes({"control.target_depth": depth}))
    except (SteadyStateError, DeckError, ValueError, ArithmeticError):
        return False
    return True


def _limit(scenario: Scenario, good: float, bad: float, deadline: float) -> float:
    """The last depth that solves between a solving ``good`` and a failing ``bad`` [m]."""
    while abs(bad - good) > DEPTH_RESOLUTION and time.monotonic() < deadline:
        middle = 0.5 * (good + bad)
        if _solves(scenario, middle):
            good = middle
        else:
            bad = middle
    return good


def solved_depth_range(scenario: Scenario) -> tuple[float, float] | None:
    """(shallowest, deepest) share depth with a steady towing state [m], or None.

    Searched inside the linkage's reach and below the share's height, to within
    :data:`DEPTH_RESOLUTION`; None when no depth in there solves (the middle of the
    linkage's range is tried, then a few others). Past :data:`SEARCH_TIME_LIMIT` the
    bisection stops where it is: the limits returned then still solve, but the range may
    be wider.
    """
    deadline = time.monotonic() + SEARCH_TIME_LIMIT
    shallow, deep = linkage_depth_range(
        build_mechanism_geometry(scenario.deck), scenario.deck.plough.skids
    )
    deep = min(deep, scenario.deck.plough.share.height * 0.999)
    for fraction in (0.5, 0.3, 0.7, 0.15, 0.85):
        start = shallow + fraction * (deep - shallow)
        if time.monotonic() > deadline:
            break
        if _solves(scenario, start):
            return (
                _limit(scenario, start, shallow, deadline),
                _limit(scenario, start, deep, deadline),
            )
    return None


def steady_failure_message(scenario: Scenario, error: SteadyStateError) -> str:
    """One line for a deck whose target depth has no steady state, with the depths that do."""
    depth = scenario.deck.control.target_depth
    found = solved_depth_range(scenario)
    where = (
        "no depth of this plough and soil solves"
        if found is None
        else f"the depths that solve are {found[0]:.2f} m to {found[1]:.2f} m"
    )
    return f"control.target_depth: no steady towing state at {depth:g} m ({error}); {where}"
