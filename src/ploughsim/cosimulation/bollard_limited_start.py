r"""Where a bollard-pull-limited tow starts: steady towing at the speed the vessel can hold.

When the steady tow at the set speed needs more horizontal pull than the vessel's bollard
pull :math:`B`, the vessel cannot keep that speed; it settles where the plough's steady
resistance, which falls with speed (the rate term), equals :math:`B`
(:mod:`ploughsim.vessel.bollard_pull`). Starting the run there, rather than at the set
speed, starts it in equilibrium instead of in a deceleration transient. The speed is found
by Brent's method on :math:`P(V) - B = 0`, each :math:`P(V)` the horizontal pull of a steady
towing solution at speed :math:`V`.
"""

from __future__ import annotations

from scipy.optimize import brentq

from ploughsim.model.towing_limits import horizontal_pull
from ploughsim.steady import SteadyStateError, steady_state

#: Slowest start searched, as a fraction of the set speed [-]: below it the plough is
#: taken as stopped, and the run starts at the set speed and decelerates.
SLOWEST_START_FRACTION = 0.05


def bollard_limited_start(scenario, steady):
    """The scenario at the speed its bollard pull can hold, and its steady state; or None.

    None when the deck has no bollard pull, the set speed is within it, or even
    :data:`SLOWEST_START_FRACTION` of the set speed needs more than the bollard pull.

    Parameters
    ----------
    scenario
        The deck's scenario.
    steady
        Its steady state at the set speed.
    """
    vessel = scenario.deck.vessel
    limit = vessel.bollard_pull
    if limit is None or horizontal_pull(steady) <= limit:
        return None
    solutions = {}

    def excess(speed: float) -> float:
        at_speed = scenario.with_changes({"vessel.speed": speed})
        solutions[speed] = (at_speed, steady_state(at_speed))
        return horizontal_pull(solutions[speed][1]) - limit

    slowest = SLOWEST_START_FRACTION * vessel.speed
    try:
        if excess(slowest) >= 0.0:
            return None
        speed = brentq(excess, slowest, vessel.speed, xtol=1e-6 * vessel.speed, rtol=1e-10)
    except SteadyStateError:
        return None
    if speed not in solutions:
        excess(speed)
    return solutions[speed]
