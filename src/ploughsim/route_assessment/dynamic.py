r"""Dynamic route assessment: the route (or ``route.dynamic_kp_range``) towed in one
time-domain run per case, the low, best and high estimates in parallel.

One scenario is built from the deck for each case's tow, in the run frame of
:mod:`ploughsim.route_assessment.run_frame` (the route's point at the tow's first
station edge :math:`k_0` on the share tip's start :math:`(x_0, 0)`, its heading there
along x; :math:`x(k)` the run x of the route at KP :math:`k`):

- **soil along the track** (``[[soil.along_track]]``, :mod:`ploughsim.soil.along_track`):
  station :math:`i`'s soil, its unit's soil with the varied parameter at the unit's
  best estimate times :math:`m_i = \exp(\ln m_{CPT,i} + \ln(e_c/e_{best}))` (the CPT
  multiplier, and the case's estimate :math:`e_c` against the best), from its first
  edge's :math:`x` on, or from its unit's ``start_kp`` where the unit changes there
  (:func:`soil_starts`); neighbours with the same soil are one entry. So a unit change
  is a step at its KP, read at the tip's position during the run, and the transient of
  the share passing into the next soil (the vessel slowing into a firmer unit) is in
  the run;
- **bed** (``route.dynamic_bed``): ``"plane"``, one plane of the range's mean slope
  along, :math:`\tan\bar\alpha = \overline{\tan\alpha}` (level across; the compiled
  laws); or ``"profile"``, the deck's ``[seabed]`` sampled along the route in the run
  frame (:mod:`ploughsim.route_assessment.section_bed`: sandwave crests, slopes along
  and across, the bed under a bend);
- **depth target** the stations' required share depth
  :math:`D = \mathrm{DoL}_t + (h - h_r)` within the plough's range: one set point where
  it is one depth along the range, else a closed-loop schedule along the distance
  towed, from each station's first edge its depth (:func:`depth_changes`), so target
  changes are in the run too;
- **plan**: where the route turns more than
  :data:`~ploughsim.route_assessment.run_frame.STRAIGHT_TURN` over the range, the
  vessel follows the route (``vessel.route``; where its start, straight ahead of the
  plough at the towline's span, is off the route, it joins the route a towline length
  on) and the plough's route-following steering controller steers along it
  (``control.steering.mode = "route"``, ``route.waypoints``): steering through bends is
  in the run (:func:`plan_changes`); else the tow is straight, with the deck's steering;
- **vessel** at the set speed with the deck's bollard pull: where the pull cannot hold
  the set speed at the start the run starts at the speed it can
  (:func:`ploughsim.cosimulation.bollard_limited_start.bollard_limited_start`) and the
  vessel's own bollard-pull law slows or speeds it from there;
- **duration** the sum over the stations of their length over the quasi-static
  assessment's speed there in the case (the minimum useful speed where it has none),
  plus :data:`DURATION_MARGIN`;
- the compiled engine where every law of the model has a compiled form, else the
  deck's engine.

The recorded rows are reduced to the stations as they stream in
(:class:`ploughsim.route_assessment.station_reduction.StationReduction`): per station
the mean and the peak of each channel, and the time the tip spent on it, a row
belonging to the station whose stretch of the route holds the tip's x. Stations the tip
did not reach (outside the towed range, or a run that slowed more than the margin,
diverged or was stopped) are NaN and flagged ``not_run``.

Assumptions: the soil uniform along a station at its multiplier; a tip that follows the
route crosses a station edge at the route's x there (:mod:`.run_frame`).
"""

from __future__ import annotations

import multiprocessing
import signal
import tempfile
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ploughsim.build.plough_model import build_plough_model
from ploughsim.control.route import Route
from ploughsim.deck.errors import DeckError
from ploughsim.deck.loader import Scenario
from ploughsim.engine.reduced.plough_loads import compiled_case
from ploughsim.route_assessment.node_solver import node_soil
from ploughsim.route_assessment.problem import RouteProblem, slope_flags
from ploughsim.route_assessment.quasi_static import (
    BLENDED,
    DOL_TOLERANCE,
    GOVERNING,
    case_log_multiplier,
)
from ploughsim.route_assessment.quasi_static import FLAGS as QUASI_STATIC_FLAGS
from ploughsim.route_assessment.run_frame import STRAIGHT_TURN, RunFrame
from ploughsim.route_assessment.section_bed import profile_bed_changes
from ploughsim.route_assessment.sections import RouteStretch, towed_stretch
from ploughsim.route_assessment.station_reduction import StationReduction
from ploughsim.route_assessment.station_solve import node_scenario
from ploughsim.simulation import INTERRUPTED, simulate
from ploughsim.steady import SteadyStateError, steady_state

#: Run time beyond the stations' lengths over their quasi-static speeds [-]: the
#: vessel's bollard-pull law and the transients let the speed differ a little from the
#: steady ones; rows past the range's end are not used.
DURATION_MARGIN = 0.05
#: Spread of the stations' required share depths below which the run holds one set
#: point [m] (1 mm: below what a depth servo or a survey resolves).
DEPTH_STEP = 1e-3
#: Rows read from a run's file at a time: a few MB whatever the run's length.
CHUNK_ROWS = 20_000
#: Channels reduced per station (mean and peak): the quasi-static case's station channels.
CHANNELS = BLENDED
#: Channels whose peak per station is reported too (``<name>_peak``): the loads.
PEAK_CHANNELS = tuple(
    name for name in CHANNELS if name not in ("speed", "share_depth", "pitch", "roll")
)
#: Flags of the dynamic mode: the quasi-static ones, ``not_run`` (no recorded row fell
#: on the station) in place of ``no_steady_state``.
FLAGS = (*tuple(flag for flag in QUASI_STATIC_FLAGS if flag != "no_steady_state"), "not_run")
#: Mean speed below the set speed by more than this share counts as speed limited [-]
#: (the vessel's speed law settles within a fraction of a percent of its target).
SPEED_LIMITED_SHARE = 0.01
#: How often a parallel tow's parent looks at the stop request [s].
STOP_POLL = 0.5


@dataclass(frozen=True)
class TowPlan:
    """One case's tow, ready to run: its scenario, the station edges as distances of the
    tip's travel from its start (the rows' ``distance``) [m], and the soil multipliers."""

    scenario: Scenario
    edges: np.ndarray
    multiplier: np.ndarray


def station_soils(problem: RouteProblem, stretch: RouteStretch, log_multiplier) -> list[dict]:
    """Each station's soil section: its unit's, the parameter at best x m."""
    ground = problem.ground
    soils = []
    for index in range(stretch.first, stretch.last + 1):
        unit = int(ground.unit[index])
        soil = node_soil(
            ground.soils[unit], ground.parameters[unit], ground.best[unit], log_multiplier[index]
        )
        soils.append({key: value for key, value in soil.items() if key != "along_track"})
    return soils


def soil_starts(problem: RouteProblem, stretch: RouteStretch) -> np.ndarray:
    """KP from which each station's soil holds [m]: its first edge, or where its unit
    starts (``route.units[].start_kp``, between the two stations) at a unit change."""
    kps = stretch.start_kp + stretch.edges[:-1]
    unit = problem.ground.unit[stretch.stations]
    units = problem.scenario.deck.route.units
    for index in np.flatnonzero(np.diff(unit)) + 1:
        kps[index] = units[int(unit[index])].start_kp
    return kps


def soil_along_track(soils: list[dict], starts: np.ndarray) -> dict:
    """The ``[soil]`` section of the tow: the first station's soil, then each change of
    soil from its run x ``starts`` [m] on."""
    entries = [
        {"start": float(starts[index]), "soil": soils[index]}
        for index in range(1, len(soils))
        if soils[index] != soils[index - 1]
    ]
    return {**soils[0], "along_track": entries}


def depth_changes(problem: RouteProblem, stretch: RouteStretch, edges: np.ndarray) -> dict:
    """The depth servo's target along the tow: the stations' required share depths.

    Where they are one depth (to :data:`DEPTH_STEP`) it is the steady set point, held as
    the deck's depth control holds it. Where they differ (a target change, the DoL
    reference below a sandwave field, a slope's bend), the closed-loop servo follows a
    schedule along the distance towed, ``edges`` [m]: from each station's first edge its
    required depth (``control.depth.target_schedule``; the servo's own rate limit and
    lag then decide how far it gets).
    """
    depths = problem.required_depth()[stretch.stations]
    if float(np.ptp(depths)) <= DEPTH_STEP:
        return {"control.target_depth": float(np.mean(depths))}
    starts = edges[1:-1]  # where each station after the first begins
    schedule = [[float(edge), float(depth)] for edge, depth in zip(starts, depths[1:], strict=True)]
    return {
        "control.target_depth": float(depths[0]),
        "control.depth.mode": "closed_loop",
        "control.depth.target_schedule": schedule,
    }


#: Route points of the plough's and the vessel's tracks behind the tip's start and
#: beyond the range's end [m]; their spacing [m] (the route's own vertices are kept).
TRACK_BEHIND, TRACK_AHEAD, TRACK_SPACING = 100.0, 500.0, 10.0


#: Largest distance of the vessel's start from the route for it to follow the route from
#: there [m] (the vessel's own start check allows 0.5 m).
VESSEL_ON_ROUTE = 0.25


def plan_changes(problem: RouteProblem, stretch: RouteStretch, frame: RunFrame) -> dict:
    """Where the route bends over the range: the vessel on the route and the plough
    steering along it (see the module docstring); else nothing."""
    last_kp = stretch.start_kp + stretch.length
    if frame.turn(stretch.start_kp, last_kp) <= STRAIGHT_TURN:
        return {}
    frame.check_advances(stretch.start_kp, last_kp)
    route = problem.route
    kps = np.arange(
        stretch.start_kp - TRACK_BEHIND, last_kp + TRACK_AHEAD + TRACK_SPACING, TRACK_SPACING
    )
    kps = np.union1d(kps, route.kp[(route.kp > kps[0]) & (route.kp < kps[-1])])
    x, y = frame.point_of_kp(kps)
    track = [[float(a), float(b)] for a, b in zip(x, y, strict=True)]
    # the vessel starts straight ahead of the plough at the towline's span (about the
    # towline's length): on the route where the route runs straight that far, else it
    # joins the route from there, at the first point a towline length further on
    deck = problem.scenario.deck
    vessel_x = deck.towline.length
    _, offset, _, _ = Route(np.array(track)).station_and_offset(vessel_x, 0.0)
    vessel = track
    if abs(offset) > VESSEL_ON_ROUTE:
        ahead = [point for point in track if point[0] > vessel_x + deck.towline.length]
        vessel = [[float(frame.start_x), 0.0], [vessel_x + 1.0, 0.0], *ahead]
    return {
        "vessel.route": vessel,
        "control.steering.mode": "route",
        "route.waypoints": track,
    }


def _first_station_scenario(problem, stretch, soils, slope) -> Scenario:
    depth = float(problem.required_depth()[stretch.first])
    scenario = node_scenario(problem.scenario, soils[0], slope, 0.0)
    return scenario.with_changes({"control.target_depth": depth})


def tow_plan(problem: RouteProblem, case: str, folder: Path, speeds: np.ndarray) -> TowPlan:
    """The scenario of one case's tow (see the module docstring); ``speeds`` are the
    quasi-static station speeds of the case [m/s] (NaN: none), for the duration.

    Raises
    ------
    SteadyStateError
        No steady state to start the tow from.
    DeckError
        A value of the tow the deck refuses (naming its key).
    """
    stretch = towed_stretch(problem.kp, problem.scenario.deck.route.dynamic_kp_range)
    log_multiplier = case_log_multiplier(problem, case)
    soils = station_soils(problem, stretch, log_multiplier)
    part = stretch.stations
    slope = float(np.arctan(np.mean(np.tan(problem.seabed.slope_along[part]))))
    # the tip's start x: the steady state's in the first station's soil and depth
    start_x = float(
        steady_state(_first_station_scenario(problem, stretch, soils, slope)).coordinates[0]
    )
    frame = RunFrame(problem.route, stretch.start_kp, start_x)
    edges_x = frame.x_of_kp(stretch.start_kp + stretch.edges)
    edges = edges_x - start_x
    soil = soil_along_track(soils, frame.x_of_kp(soil_starts(problem, stretch)))
    changes = {**depth_changes(problem, stretch, edges), **plan_changes(problem, stretch, frame)}
    scenario = node_scenario(problem.scenario, soil, slope, 0.0).with_changes(changes)
    if problem.scenario.deck.route.dynamic_bed == "profile":
        scenario = scenario.with_changes(profile_bed_changes(problem, stretch, frame, folder))
    lengths = np.diff(stretch.edges)
    floor = problem.limits.minimum_useful_speed
    held = np.where(np.isfinite(speeds[part]), np.maximum(speeds[part], floor), floor)
    scenario, tip_x = _run_scenario(scenario, float(np.sum(lengths / held)))
    # the rows' distance is from the tip's own start (on a profile bed some centimetres
    # off the first station's plane's)
    return TowPlan(scenario, edges_x - tip_x, np.exp(log_multiplier[part]))


def _run_scenario(scenario: Scenario, towing_time: float) -> tuple[Scenario, float]:
    """The tow's scenario with its engine and duration set, and the tip's start x [m]
    (where the bollard pull cannot hold the set speed at the start, the run starts at
    the speed it can: :func:`ploughsim.simulation.simulate` does, as ``ploughsim run``)."""
    steady = steady_state(scenario)
    time_step = scenario.deck.solver.time_step
    changes = {"solver.duration": max(towing_time * (1.0 + DURATION_MARGIN), 2.0 * time_step)}
    if compiled_case(build_plough_model(scenario)):
        changes["solver.engine"] = "compiled"
    return scenario.with_changes(changes), float(steady.coordinates[0])


def _row_channels(chunk, limits) -> dict[str, np.ndarray]:
    """The reduced channels of a chunk of recorded rows (SI units, angles in rad)."""
    skid = chunk["skid_normal_force"].values
    pull, vessel_end, bridle = (
        chunk["vessel_pull"].values,
        chunk["tow_force_vessel"].values,
        chunk["tow_force"].values,
    )
    ratios = [
        measure / limit if limit else np.zeros_like(measure)
        for measure, limit in (
            (pull, limits.bollard_pull),
            (vessel_end, limits.render_tension),
            (bridle, limits.rated_tow_force),
        )
    ]
    return {
        "speed": chunk["speed"].values,
        "share_depth": chunk["share_depth"].values,
        "tow_force": bridle,
        "tow_force_vessel": vessel_end,
        "horizontal_pull": pull,
        "utilisation": np.max(ratios, axis=0),
        "skid_normal_force_port": skid[:, 0],
        "skid_normal_force_starboard": skid[:, 1],
        "heel_normal_force": chunk["heel_normal_force"].values,
        "pitch": np.radians(chunk["pitch"].values),
        "roll": np.radians(chunk["roll"].values),
        "limit_ratio_0": ratios[0],
        "limit_ratio_1": ratios[1],
        "limit_ratio_2": ratios[2],
        "cross_track_error": np.abs(chunk["cross_track_error"].values),
        "steering_force": np.max(np.abs(chunk["steering_cylinder_force"].values), axis=1),
    }


#: Recorded variables the reduction reads, besides time.
WANTED = (
    "distance",
    "speed",
    "share_depth",
    "tow_force",
    "tow_force_vessel",
    "vessel_pull",
    "skid_normal_force",
    "heel_normal_force",
    "pitch",
    "roll",
    "cross_track_error",
    "steering_cylinder_force",
)
#: The dynamic mode's own channels, per station mean and peak (``<name>_peak``): the
#: share tip's distance from the route [m] and the larger steering-cylinder force [N],
#: both in magnitude (the plough steering through bends).
STEERING_CHANNELS = {
    "cross_track_error": ("m", "share tip's distance from the route"),
    "steering_force": ("N", "larger steering-cylinder force, magnitude"),
}


def reduce_run(data, edges: np.ndarray, limits) -> StationReduction:
    """Reduce a run's rows (a Dataset, read lazily in chunks) to the stations of
    ``edges`` (distances of the tip's travel [m])."""
    names = (*CHANNELS, "limit_ratio_0", "limit_ratio_1", "limit_ratio_2", *STEERING_CHANNELS)
    reduction = StationReduction(edges, names)
    rows = data.sizes["time"]
    for start in range(0, rows, CHUNK_ROWS):
        chunk = data[list(WANTED)].isel(time=slice(start, start + CHUNK_ROWS)).load()
        reduction.add(chunk["time"].values, chunk["distance"].values, _row_channels(chunk, limits))
    return reduction


def run_tow(
    deck_json: str, deck_source: str, edges: np.ndarray, limits, progress=False, stop=None
) -> tuple[StationReduction, str, dict]:
    """Run one tow (its scenario as canonical JSON, as a worker receives it) streamed to
    a temporary file and reduced to its stations; returns (reduction, termination,
    the run's notes: its engine and the tip's start)."""
    scenario = Scenario.from_canonical_json(deck_json, deck_source or None)
    with tempfile.TemporaryDirectory(prefix="ploughsim-tow-") as folder:
        path = Path(folder) / "tow.nc"
        results = simulate(scenario, progress=progress, stream_to=path, stop=stop)
        try:
            reduction = reduce_run(results.data, edges, limits)
            termination = results.termination
        finally:
            results.data.close()
    notes = {"engine": scenario.deck.solver.engine, "duration": scenario.deck.solver.duration}
    return reduction, termination, notes


class _EventStop:
    """A stop request read from a process-shared event (a worker's side)."""

    def __init__(self, event):
        self.event = event

    @property
    def requested(self) -> bool:
        return self.event.is_set()


_WORKER_STOP = None


def _worker_start(event) -> None:
    global _WORKER_STOP  # noqa: PLW0603 - the worker's one stop request, set at its start
    _WORKER_STOP = _EventStop(event)
    # Ctrl-C reaches the whole process group: the parent asks the workers to stop
    # through the event, so that each run ends as interrupted and keeps its rows
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _worker_tow(deck_json, deck_source, edges, limits):
    return run_tow(deck_json, deck_source, edges, limits, stop=_WORKER_STOP)


def _towed_in_parallel(plans: dict, limits, workers: int, stop) -> dict:
    context = multiprocessing.get_context("spawn")
    event = context.Event()
    outcomes = {}
    with ProcessPoolExecutor(
        workers, mp_context=context, initializer=_worker_start, initargs=(event,)
    ) as pool:
        futures = {
            pool.submit(
                _worker_tow,
                plan.scenario.canonical_json,
                str(plan.scenario.source or ""),
                plan.edges,
                limits,
            ): case
            for case, plan in plans.items()
        }
        waiting = set(futures)
        while waiting:
            done, waiting = wait(waiting, timeout=STOP_POLL, return_when=FIRST_COMPLETED)
            if stop is not None and stop.requested:
                event.set()
            for future in done:
                outcomes[futures[future]] = future.result()
    return outcomes


def tow_route(
    problem: RouteProblem,
    cases: tuple[str, ...],
    speeds: dict | None = None,
    workers: int | None = None,
    progress: bool = False,
    stop=None,
):
    """Tow each of ``cases`` (``"low"``, ``"best"``, ``"high"``); returns ({case: station
    channels}, {case: termination}, notes, seconds).

    ``speeds`` are the quasi-static station speeds per case [m/s] (the duration); default
    the set speed. With ``workers`` above 1 (default: the cases, at most the cores) the
    cases run in parallel worker processes; a stop request (Ctrl-C) ends every running
    tow as interrupted. A case with no steady state to start from is not towed
    (``"not run: <reason>"``).
    """
    import os

    start = time.perf_counter()
    channels, terminations, notes, plans = {}, {}, {}, {}
    with tempfile.TemporaryDirectory(prefix="ploughsim-route-") as folder:
        for case in cases:
            channels[case] = _empty(problem.station_count)
            terminations[case] = "not run"
            case_speeds = (
                np.full(problem.station_count, problem.limits.set_speed)
                if speeds is None
                else speeds[case]
            )
            try:
                (Path(folder) / case).mkdir()
                plans[case] = tow_plan(problem, case, Path(folder) / case, case_speeds)
            except (SteadyStateError, DeckError) as error:
                if isinstance(error, DeckError) and any(
                    key == "route.dynamic_kp_range" for key, _ in error.problems
                ):
                    raise
                terminations[case] = f"not run: {error}"
        workers = min(workers or os.cpu_count() or 1, max(len(plans), 1))
        if workers > 1:
            outcomes = _towed_in_parallel(plans, problem.limits, workers, stop)
        else:
            outcomes = {}
            for case, plan in plans.items():
                outcomes[case] = run_tow(
                    plan.scenario.canonical_json,
                    str(plan.scenario.source or ""),
                    plan.edges,
                    problem.limits,
                    progress,
                    stop,
                )
                if stop is not None and stop.requested:
                    break  # the cases after a stop are not towed
        for case, (reduction, termination, note) in outcomes.items():
            _store(channels[case], towed_stretch(problem.kp, _range(problem)), reduction)
            channels[case]["strength_multiplier"][_stations(problem)] = plans[case].multiplier
            terminations[case] = termination
            notes[case] = note
    return channels, terminations, notes, time.perf_counter() - start


def _range(problem):
    return problem.scenario.deck.route.dynamic_kp_range


def _stations(problem) -> slice:
    return towed_stretch(problem.kp, _range(problem)).stations


def _empty(stations: int) -> dict[str, np.ndarray]:
    names = (
        *CHANNELS,
        *(f"{name}_peak" for name in PEAK_CHANNELS),
        *STEERING_CHANNELS,
        *(f"{name}_peak" for name in STEERING_CHANNELS),
        "duration",
        "limit",
        "strength_multiplier",
    )
    return {name: np.full(stations, np.nan) for name in names}


def _store(channels: dict, stretch: RouteStretch, reduction: StationReduction) -> None:
    part = stretch.stations
    means, peaks = reduction.means(), reduction.maxima()
    for name in CHANNELS:
        channels[name][part] = means[name]
    for name in PEAK_CHANNELS:
        channels[f"{name}_peak"][part] = peaks[name]
    for name in STEERING_CHANNELS:
        channels[name][part] = means[name]
        channels[f"{name}_peak"][part] = peaks[name]
    channels["duration"][part] = reduction.durations()
    ratios = np.stack([means[f"limit_ratio_{index}"] for index in range(3)], axis=1)
    reached = np.isfinite(ratios).all(axis=1)
    limit = np.full(ratios.shape[0], np.nan)
    limit[reached] = 1 + np.argmax(ratios[reached], axis=1)
    channels["limit"][part] = limit


def dynamic_case(problem: RouteProblem, channels: dict) -> dict:
    """A case's station channels and flags from the towed channels, named as the
    quasi-static case's (:func:`ploughsim.route_assessment.quasi_static.evaluate_case`)
    plus ``<name>_peak``."""
    seabed = problem.seabed
    limits = problem.limits
    reached = np.isfinite(channels["speed"])
    dol = channels["share_depth"] - seabed.height_above_reference
    ride_out = reached & (channels["share_depth"] <= 0.0)
    speed_limited = reached & (channels["speed"] < limits.set_speed * (1 - SPEED_LIMITED_SHARE))
    below = ~reached | (dol < problem.target - DOL_TOLERANCE)
    along, across = slope_flags(problem)
    skid = np.minimum(channels["skid_normal_force_port"], channels["skid_normal_force_starboard"])
    tipping = across | (reached & (skid <= 0.0))
    insufficient = problem.ground.data_distance > problem.scenario.deck.route.max_data_spacing
    governing = np.zeros(problem.station_count, dtype=int)
    governing[speed_limited] = np.nan_to_num(channels["limit"][speed_limited]).astype(int)
    governing[below & ~speed_limited & reached] = GOVERNING.index("maximum_depth")
    governing[~reached] = GOVERNING.index("no_steady_state")
    duration = channels["duration"]
    result = {name: channels[name] for name in CHANNELS}
    result.update({f"{name}_peak": channels[f"{name}_peak"] for name in PEAK_CHANNELS})
    result.update(
        depth_of_lowering=np.where(ride_out, 0.0, dol),
        margin=np.where(ride_out, 0.0, dol) - problem.target,
        meets_target=(~below & ~ride_out).astype(np.int8),
        duration=duration,
        cumulative_time=np.nancumsum(duration),
        strength_multiplier=channels["strength_multiplier"],
        governing_limit=governing,
    )
    for name, flag in zip(
        FLAGS,
        (insufficient, speed_limited, below, ride_out, along, tipping, ~reached),
        strict=True,
    ):
        result[f"flag_{name}"] = flag.astype(np.int8)
    return result


def interrupted(terminations: dict) -> bool:
    """Whether a case's tow was stopped (Ctrl-C) before its end."""
    return any(termination == INTERRUPTED for termination in terminations.values())
