"""Everything the quasi-static assessment needs, read once from the deck and its files."""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from ploughsim.build.geometry import build_mechanism_geometry
from ploughsim.build.plough_model import build_plough_model
from ploughsim.deck.errors import DeckError
from ploughsim.depth_range import solved_depth_range
from ploughsim.model.assembly import linkage_depth_range
from ploughsim.route_assessment.geometry import RouteLine, read_route, station_kps
from ploughsim.route_assessment.ground import GroundModel, build_ground_model
from ploughsim.route_assessment.seabed_profile import SeabedProfile, sample_seabed
from ploughsim.route_assessment.station_solve import SpreadLimits


@dataclass(frozen=True)
class PloughLimits:
    """Shallowest and deepest share depth of steady towing [m]; the slope-limit inputs:
    submerged weight [N], skid friction [-], skid track [m] and CG height above the
    share tip [m]."""

    minimum_depth: float
    maximum_depth: float
    submerged_weight: float
    friction_coefficient: float
    track: float
    centre_of_gravity_height: float


@dataclass(frozen=True)
class RouteProblem:
    """The route, its stations, seabed, ground, targets and spread."""

    scenario: object
    route: RouteLine
    kp: np.ndarray
    seabed: SeabedProfile
    ground: GroundModel
    target: np.ndarray
    limits: SpreadLimits
    plough: PloughLimits

    @property
    def station_count(self) -> int:
        return int(self.kp.size)

    @property
    def steps(self) -> tuple[float, float, float, float]:
        """Node steps of (ln m, slope along, depth, slope across): the across slope is
        binned as the along slope is, on ``route.slope_resolution``."""
        keys = self.scenario.deck.route
        return (
            keys.strength_resolution,
            keys.slope_resolution,
            keys.depth_resolution,
            keys.slope_resolution,
        )

    def required_depth(self) -> np.ndarray:
        """Share depth below the local bed for the target DoL, within the plough's
        range [m]: deeper than the maximum it cannot cut; shallower than the minimum the
        skid linkage cannot lift the share, so it cuts its minimum (deeper than needed)."""
        wanted = self.target + self.seabed.height_above_reference
        return np.clip(wanted, self.plough.minimum_depth, self.plough.maximum_depth)

    def station_length(self) -> np.ndarray:
        """Route length each station stands for (half the way to each neighbour) [m]."""
        edges = np.concatenate([[self.kp[0]], 0.5 * (self.kp[1:] + self.kp[:-1]), [self.kp[-1]]])
        return np.diff(edges)


def _targets(deck, kp: np.ndarray) -> np.ndarray:
    target = np.full(kp.shape, np.nan)
    for section in deck.route.targets:
        inside = (kp >= section.start_kp - 1e-6) & (kp <= section.end_kp + 1e-6)
        target[inside & np.isnan(target)] = section.depth_of_lowering
    if np.any(np.isnan(target)):
        missing = kp[np.isnan(target)]
        raise DeckError(
            [
                (
                    "route.targets",
                    f"must give a target DoL along the whole route; none from KP "
                    f"{missing[0]:.1f} m to KP {missing[-1]:.1f} m",
                )
            ]
        )
    return target


#: Within this of the linkage's depth limits [m] the steady solve decides the range (the
#: contacts' sinkage and the pitch move it by some centimetres; a failing steady solve
#: costs ten times a good one, so the nodes must stay inside it).
LINKAGE_MARGIN = 0.15


def _plough_limits(scenario, first_soil: dict, wanted: np.ndarray) -> PloughLimits:
    """The plough's depth range and its slope inputs.

    Where the required depths come within :data:`LINKAGE_MARGIN` of the linkage's limits
    (:func:`ploughsim.model.assembly.linkage_depth_range`, below the share's height), the
    range is the one the steady solve finds
    (:func:`ploughsim.depth_range.solved_depth_range`, in the first unit's soil: the
    linkage and the contacts set it far more than the soil; it costs some 15 solves).
    Otherwise it is the linkage's range drawn in by that margin, so that no table node
    lies where the steady solve may fail: the shallowest depth a depth-limited station
    is searched down to is then up to the margin shallower than the plough could go.
    """
    deck = scenario.deck
    model = build_plough_model(scenario)
    geometry = model.geometry
    shallowest, deepest = linkage_depth_range(build_mechanism_geometry(deck), deck.plough.skids)
    deepest = min(deepest, 0.999 * deck.plough.share.height)
    near = (np.min(wanted) < shallowest + LINKAGE_MARGIN) or (
        np.max(wanted) > deepest - LINKAGE_MARGIN
    )
    found = solved_depth_range(scenario.with_changes({"soil": first_soil})) if near else None
    if found is not None:
        shallowest, deepest = found
    else:
        shallowest, deepest = shallowest + LINKAGE_MARGIN, deepest - LINKAGE_MARGIN
    shoe = geometry.pivot + geometry.hinges[0] + geometry.shoe_centres[0]
    return PloughLimits(
        minimum_depth=float(shallowest),
        maximum_depth=float(deepest),
        submerged_weight=float(geometry.total_submerged_weight),
        friction_coefficient=float(model.skids.friction_coefficient),
        track=2.0 * abs(float(shoe[1])),
        centre_of_gravity_height=float(geometry.body.centre_of_gravity[2]),
    )


def prepare_route(scenario) -> RouteProblem:
    """Read the route, sample the seabed and ground at the stations, set the spread.

    Raises
    ------
    DeckError
        Naming the key for any route input that cannot be used (see the readers).
    """
    deck = scenario.deck
    keys = deck.route
    if not keys.is_assessment:
        raise DeckError([("route.geometry", "give the route file to assess (CSV or GeoJSON)")])
    folder = scenario.source.parent if scenario.source is not None else Path.cwd()
    route = read_route(keys.geometry, folder, keys.start_kp)
    for name, items in (("units", keys.units), ("targets", keys.targets)):
        for index, item in enumerate(items):
            for end in ("start_kp", "end_kp"):
                value = getattr(item, end)
                if not route.kp[0] - 1e-3 <= value <= route.kp[-1] + 1e-3:
                    raise DeckError(
                        [
                            (
                                f"route.{name}[{index}].{end}",
                                f"must lie on the route, KP {route.kp[0]:g} m to "
                                f"{route.kp[-1]:g} m; got {value:g} m",
                            )
                        ]
                    )
    kp = station_kps(route, keys.station_spacing)
    target = _targets(deck, kp)
    seabed = sample_seabed(deck, folder, route, kp)
    ground = build_ground_model(deck, scenario, folder, route, kp, float(np.max(target)))
    return RouteProblem(
        scenario,
        route,
        kp,
        seabed,
        ground,
        target,
        SpreadLimits.from_deck(deck),
        _plough_limits(
            scenario,
            ground.soils[0],
            target + seabed.height_above_reference,
        ),
    )


def slope_flags(problem: RouteProblem) -> tuple[np.ndarray, np.ndarray]:
    """Stations whose bed is steeper than the plough holds, along and across.

    Along: the plough slides back with a slack towline where :math:`\\tan\\alpha > \\mu`
    (:func:`ploughsim.terrain.slope_limits` with no tow force: the line may go slack);
    across: the uphill skid unloads where :math:`\\tan\\beta > (t/2)/h_G`.
    """
    from ploughsim.terrain import slope_limits

    plough = problem.plough
    height = max(plough.centre_of_gravity_height - float(np.median(problem.target)), 1e-3)
    limits = slope_limits(
        plough.submerged_weight, plough.friction_coefficient, plough.track, height, 0.0
    )
    along = np.abs(problem.seabed.slope_along) > limits.longitudinal
    across = np.abs(problem.seabed.slope_across) > limits.transverse
    return along, across


def _kp_ranges(kp: np.ndarray, mask: np.ndarray) -> str:
    """'KP a-b m, c-d m' of the runs of stations where ``mask`` holds (at most three)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    runs = [f"{kp[start]:.0f}-{kp[end - 1]:.0f} m" for start, end in edges.reshape(-1, 2)]
    more = f" and {len(runs) - 3} more" if len(runs) > 3 else ""
    return "KP " + ", ".join(runs[:3]) + more


def route_warnings(problem: RouteProblem) -> list[str]:
    """What ``check`` says of a route it accepts: stations the assessment will flag
    before any solve (no data within ``route.max_data_spacing``, a target deeper than
    the plough cuts, a slope beyond what the plough holds)."""
    keys = problem.scenario.deck.route
    kp = problem.kp
    warnings = []
    insufficient = problem.ground.data_distance > keys.max_data_spacing
    if insufficient.any():
        warnings.append(
            f"route: {int(insufficient.sum())} of {kp.size} stations have no data of their "
            f"unit within route.max_data_spacing ({keys.max_data_spacing:g} m), "
            f"{_kp_ranges(kp, insufficient)}: flagged insufficient information"
        )
    wanted = problem.target + problem.seabed.height_above_reference
    deep = wanted > problem.plough.maximum_depth + 1e-9
    if deep.any():
        warnings.append(
            f"route: the target DoL needs a share depth beyond the plough's maximum "
            f"({problem.plough.maximum_depth:.2f} m) at {int(deep.sum())} stations, "
            f"{_kp_ranges(kp, deep)}: below target there"
        )
    for flags, name in zip(slope_flags(problem), ("along", "across"), strict=True):
        if flags.any():
            warnings.append(
                f"route: the seabed slope {name} exceeds the plough's limit at "
                f"{int(flags.sum())} stations, {_kp_ranges(kp, flags)}"
            )
    return warnings


def stations_of(problem: RouteProblem, part: slice) -> RouteProblem:
    """The problem on the stations ``part`` only: every per-station array of it, of its
    seabed and of its ground model sliced (for a quasi-static table over a KP range)."""
    count = problem.station_count

    def sliced(record):
        return replace(
            record,
            **{
                item.name: getattr(record, item.name)[part]
                for item in fields(record)
                if isinstance(getattr(record, item.name), np.ndarray)
                and getattr(record, item.name).shape[:1] == (count,)
            },
        )

    whole = sliced(problem)
    return replace(whole, seabed=sliced(problem.seabed), ground=sliced(problem.ground))
