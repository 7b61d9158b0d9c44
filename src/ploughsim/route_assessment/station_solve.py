r"""The quasi-static decision at one set of station inputs: depth and speed the spread holds.

Inputs (a *node* of the solved table): the unit's soil with its varied parameter at a
value, the bed's slope along and across (a uniform plane: the steady solve's bed), and
the share depth required for the target DoL, capped at the plough's maximum depth.

1. Steady towing (:func:`ploughsim.steady.steady_state`) at the set speed :math:`V_s`
   and the required depth. Its utilisation of the spread is
   :math:`u = \max(P/B,\ T_v/R,\ F/F_r)`: the horizontal pull on the vessel :math:`P`
   against the bollard pull :math:`B`, the vessel-end tension :math:`T_v` against the
   winch's render tension :math:`R`, the bridle tow force :math:`F` against the plough's
   rating :math:`F_r` (each only where the deck gives it). :math:`u \le 1`: done.
2. Otherwise the tow slows: :math:`u(V) = 1` by Brent's method in :math:`\ln V` on
   :math:`[\ln V_{min}, \ln V_s]`, :math:`V_{min}` the minimum useful speed, to a
   relative speed tolerance of ``ROOT_TOLERANCE``; for the bollard pull
   alone this is the bollard-limited steady solve (``bollard_limited_start`` of
   :mod:`ploughsim.cosimulation.bollard_limited_start`), the resistance falling with
   speed through the soil's rate term.
3. If even :math:`u(V_{min}) > 1`, the plough ploughs shallower at :math:`V_{min}`: the
   deepest depth with :math:`u = 1`, by Brent's method between the plough's shallowest
   depth of steady towing and the required depth. If even the shallowest is too much,
   the spread cannot tow the plough there at a useful speed: flagged ride-out (the
   share would be pulled out), depth zero.

Assumptions: steady state on a uniform plane bed at each station (no inertia, no
terrain transients; sandwaves enter through their local slope only); the depth servo
holds the set depth exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from ploughsim.build.plough_model import build_plough_model, check_reachable
from ploughsim.deck.loader import DeckError, Scenario
from ploughsim.model.towing_limits import horizontal_pull
from ploughsim.route_assessment.depth_shift import shifted_start
from ploughsim.steady import SteadyStateError, steady_state

#: Relative tolerance of the speed and depth roots [-]: at most 0.3 m/h at 300 m/h, 1.5 mm at
#: 1.5 m, far inside what a survey or a soil estimate can tell apart.
ROOT_TOLERANCE = 1e-3

#: Governing limit codes, in the order of ``GOVERNING_LIMITS``.
GOVERNING_LIMITS = ("none", "bollard_pull", "render_tension", "rated_tow_force")

#: The channels a node gives, in this order.
NODE_CHANNELS = (
    "speed",
    "share_depth",
    "tow_force",
    "tow_force_vessel",
    "horizontal_pull",
    "utilisation",
    "skid_normal_force_port",
    "skid_normal_force_starboard",
    "heel_normal_force",
    "pitch",
    "roll",
    "governing_limit",
    "speed_limited",
    "depth_limited",
    "ride_out",
    "solved",
)


@dataclass(frozen=True)
class SpreadLimits:
    """Bollard pull, render tension, rated tow force [N] (None: no such limit); set and
    minimum useful speed [m/s]."""

    bollard_pull: float | None
    render_tension: float | None
    rated_tow_force: float | None
    set_speed: float
    minimum_useful_speed: float

    @classmethod
    def from_deck(cls, deck) -> SpreadLimits:
        winch = deck.towline.winch
        return cls(
            deck.vessel.bollard_pull,
            winch.render_tension if winch is not None else None,
            deck.plough.rated_tow_force,
            deck.vessel.speed,
            min(deck.route.minimum_useful_speed, deck.vessel.speed),
        )

    def ratios(self, steady) -> np.ndarray:
        """Used share of each limit (bollard, render, rating) [-]; 0 where none is set."""
        measures = (horizontal_pull(steady), steady.tow_force_vessel, steady.tow_force)
        limits = (self.bollard_pull, self.render_tension, self.rated_tow_force)
        return np.array([m / b if b else 0.0 for m, b in zip(measures, limits, strict=True)])


def node_scenario(base: Scenario, soil: dict, slope_along: float, slope_across: float) -> Scenario:
    """The base scenario on a uniform plane bed with the node's soil."""
    return base.with_changes(
        {
            "soil": soil,
            "seabed.kind": None,
            "seabed.longitudinal_slope": slope_along,
            "seabed.transverse_slope": slope_across,
            "seabed.sandwaves": [],
            "seabed.features": [],
            "seabed.bathymetry": None,
        }
    )


#: Largest change of depth over which a solution warm-starts the next solve [m]:
#: measured, a start 0.3 m or more away costs 3 to 10 times a cold start (Newton's
#: backtracking from a poor start), one at the same depth a fifth of it. In soft clay at
#: 1.45 m (80 m/h), a start 0.02 m away took 0.18 s against a cold 0.36 s, 0.05 m away
#: 0.24 s against 0.33 s, 0.1 m away 0.42 s against 0.40 s (one run each, load 5.5).
WARM_START_DEPTH = 0.05

#: Depths closer than this are one depth for a warm start [m]; farther, the solution is
#: first moved to the new depth (:mod:`ploughsim.route_assessment.depth_shift`): measured
#: on the benchmark's sand, soft and firm clay at 80 m/h, from 1.45 m to 1.2-1.8 m, a
#: moved start took 0.17-0.43 s against 0.69-0.86 s cold (load 16), the same equilibrium
#: within 1.3e-10 in tow force; 0.75 m away the shoes leave the bracket (cold start).
SAME_DEPTH = 1e-9


class _WarmSteady:
    """Steady solves of one node's scenario, each started from the last solution when
    that is at nearly the same depth.

    The plough model is built once per node, from the node's scenario at the first depth
    and speed asked; the later solves change only the model's speed and target depth,
    the two values the steady solve reads of them (:func:`ploughsim.steady.steady_state`).
    Measured on the route benchmark, rebuilding the model (deck validation and two scans
    of the linkage's reach) was a fifth of each solve. A new depth is still checked
    against the linkage's reach, as a build would (:func:`check_reachable`).
    """

    def __init__(self, scenario: Scenario, initial=None):
        self.scenario = scenario
        self.last = initial
        self.model = None
        # every solution of the node, so that a new depth starts from the nearest one
        self._solutions = [] if initial is None else [initial]

    def _model_at(self, depth: float, speed: float):
        if self.model is None:
            changed = self.scenario.with_changes(
                {"control.target_depth": depth, "vessel.speed": speed}
            )
            self.model = build_plough_model(changed)
            return self.model
        model = self.model
        if depth != model.control.target_depth:
            model = replace(model, control=replace(model.control, target_depth=depth))
            check_reachable(model)
        return replace(model, speed=speed) if speed != model.speed else model

    def _start(self, model, depth: float):
        """The Newton start at ``depth``: the solution nearest in depth (the latest of
        equals) as it is where at that depth, else moved to it
        (:func:`ploughsim.route_assessment.depth_shift.shifted_start`), else as it is
        within :data:`WARM_START_DEPTH`; None (the kinematic cold start) without one."""
        if not self._solutions:
            return None
        nearest = min(reversed(self._solutions), key=lambda s: abs(s.share_depth - depth))
        change = abs(nearest.share_depth - depth)
        if change <= SAME_DEPTH:
            return nearest
        moved = shifted_start(model, nearest, depth)
        if moved is not None:
            return moved
        return nearest if change <= WARM_START_DEPTH else None

    def __call__(self, depth: float, speed: float):
        model = self._model_at(depth, speed)
        # forward differences: half the cost of a solve, the same equilibrium within
        # Newton's tolerance (see steady_state)
        self.last = steady_state(
            self.scenario, model, initial=self._start(model, depth), forward_differences=True
        )
        self._solutions.append(self.last)
        return self.last


def _channels(steady, limits: SpreadLimits, flags: dict) -> dict[str, float]:
    ratios = limits.ratios(steady)
    utilisation = float(ratios.max())
    governing = (
        1 + int(np.argmax(ratios)) if flags["speed_limited"] or flags["depth_limited"] else 0
    )
    return {
        "speed": float(steady.speed),
        "share_depth": float(steady.share_depth),
        "tow_force": float(steady.tow_force),
        "tow_force_vessel": float(steady.tow_force_vessel),
        "horizontal_pull": horizontal_pull(steady),
        "utilisation": utilisation,
        "skid_normal_force_port": float(steady.skid_normal_force[0]),
        "skid_normal_force_starboard": float(steady.skid_normal_force[1]),
        "heel_normal_force": float(steady.heel_normal_force),
        "pitch": float(steady.pitch),
        "roll": float(steady.roll),
        "governing_limit": float(governing),
        "speed_limited": float(flags["speed_limited"]),
        "depth_limited": float(flags["depth_limited"]),
        "ride_out": 0.0,
        "solved": 1.0,
    }


def _failed(reason_code: str) -> dict[str, float]:
    values = dict.fromkeys(NODE_CHANNELS, math.nan)
    values.update(solved=0.0, ride_out=1.0 if reason_code == "ride_out" else 0.0)
    return values


def solve_node(
    base: Scenario,
    soil: dict,
    slope_along: float,
    slope_across: float,
    depth: float,
    limits,
    initial=None,
    shallowest: float = 0.1,
) -> dict[str, float]:
    """The station channels (:data:`NODE_CHANNELS`) at one node, NaN where unsolved,
    and the node's last steady state (None if none solved).

    ``initial`` is a steady state of a nearby node to start Newton from; ``shallowest``
    the plough's shallowest depth of steady towing [m].
    """
    try:
        scenario = node_scenario(base, soil, slope_along, slope_across)
    except DeckError:
        return _failed("deck"), initial
    solve = _WarmSteady(scenario, initial)
    return _decide(solve, depth, limits, shallowest), solve.last


def _decide(solve, depth: float, limits, shallowest: float) -> dict[str, float]:
    """Steps 1-3 of the module's decision, with ``solve(depth, speed)`` the steady solve."""
    solved: dict[tuple[float, float], tuple] = {}

    def utilisation(depth_: float, speed: float):
        # remembered: Brent's method asks again for the bracket ends it was given
        if (depth_, speed) not in solved:
            steady = solve(depth_, speed)
            solved[depth_, speed] = (float(limits.ratios(steady).max()), steady)
        return solved[depth_, speed]

    try:
        at_set, steady = utilisation(depth, limits.set_speed)
        if at_set <= 1.0:
            return _channels(steady, limits, {"speed_limited": False, "depth_limited": False})
        slowest, steady_slow = utilisation(depth, limits.minimum_useful_speed)
        if slowest <= 1.0:
            # searched in ln V: the resistance's rate terms are near-linear in ln V, so
            # Brent's secant steps land near the root in two or three solves, not five
            ends = {math.log(v): v for v in (limits.minimum_useful_speed, limits.set_speed)}

            def speed_at(log_v: float) -> float:
                # the bracket ends exactly as solved above (exp(ln V) may differ in the
                # last bit, and would solve them again)
                return ends.get(log_v, math.exp(log_v))

            speed = speed_at(
                brentq(
                    lambda log_v: utilisation(depth, speed_at(log_v))[0] - 1.0,
                    *ends,
                    xtol=ROOT_TOLERANCE,
                    rtol=1e-10,
                )
            )
            steady = utilisation(depth, speed)[1]
            return _channels(steady, limits, {"speed_limited": True, "depth_limited": False})
        shallow = min(shallowest, depth)
        if shallow >= depth or utilisation(shallow, limits.minimum_useful_speed)[0] > 1.0:
            return _failed("ride_out")
        reached = brentq(
            lambda d: utilisation(d, limits.minimum_useful_speed)[0] - 1.0,
            shallow,
            depth,
            xtol=ROOT_TOLERANCE * depth,
            rtol=1e-10,
        )
        steady = utilisation(reached, limits.minimum_useful_speed)[1]
        return _channels(steady, limits, {"speed_limited": True, "depth_limited": True})
    except (SteadyStateError, DeckError, ValueError, ArithmeticError):
        return _failed("no_steady_state")
