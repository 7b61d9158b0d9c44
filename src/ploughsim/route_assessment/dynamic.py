r"""Dynamic route assessment: the best estimate towed in the time domain, section by section.

The soil laws can vary along one run only for wedge-model profiles, so the route is towed
section by section (:mod:`ploughsim.route_assessment.sections`: one ground unit, one
target DoL). For each section a scenario is built from the deck, as the quasi-static
node's is (:func:`ploughsim.route_assessment.node_solver.node_soil`,
:func:`ploughsim.route_assessment.station_solve.node_scenario`):

- the unit's soil, its varied parameter at the best estimate times the section's mean
  CPT multiplier :math:`\bar m` (the arithmetic mean over the section's stations);
- the bed a plane of the section's mean slope along
  :math:`\tan\bar\alpha = \overline{\tan\alpha}` (level across); with
  ``route.dynamic_bed = "profile"`` the deck's seabed sampled along the section instead
  (:mod:`ploughsim.route_assessment.section_bed`: sandwave crests, slopes along and
  across enter the run);
- the depth target the stations' required share depth
  :math:`D = \mathrm{DoL}_t + (h - h_r)` within the plough's range: one set point where
  it is one depth along the section, else a closed-loop schedule station by station
  (:func:`depth_changes`);
- the vessel at the set speed with the deck's bollard pull: where the pull cannot hold
  the set speed the run starts at the speed it can
  (:func:`ploughsim.cosimulation.bollard_limited_start.bollard_limited_start`) and the
  vessel's own bollard-pull law slows or speeds it from there (where no steady speed
  above :data:`~ploughsim.cosimulation.bollard_limited_start.SLOWEST_START_FRACTION` of
  the set speed holds, the run starts at the set speed and slows);
- the duration the section's length over that start speed (the slowest start's where
  there is none), plus
  :data:`DURATION_MARGIN` for the speed the run settles to;
- the compiled engine where every law of the model has a compiled form (twice as fast as
  Exudyn, docs/engine.md), else the deck's engine.

Each section starts from its own steady state: the transient of a unit change (the
share passing from one soil into the next) is not modelled. The recorded rows are
reduced to the stations as they stream in
(:class:`ploughsim.route_assessment.station_reduction.StationReduction`): per station
the mean and the peak of each channel, and the time the tip spent on it. Stations the
tip did not reach (a run that slowed more than the margin, diverged or was stopped) are
NaN and flagged ``not_run``.

Assumptions: within a section the bed is the plane of its mean slope (``plane``:
sandwave crests and slopes along are not in the run; their DoL reference offset
:math:`h - h_r` is) or the sampled profile (``profile``); the soil uniform at its mean
multiplier; the route straight (no steering through bends).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

from ploughsim.build.plough_model import build_plough_model
from ploughsim.cosimulation.bollard_limited_start import (
    SLOWEST_START_FRACTION,
    bollard_limited_start,
)
from ploughsim.deck.errors import DeckError
from ploughsim.engine.reduced.plough_loads import compiled_case
from ploughsim.model.towing_limits import horizontal_pull
from ploughsim.route_assessment.node_solver import node_soil
from ploughsim.route_assessment.problem import RouteProblem, slope_flags
from ploughsim.route_assessment.quasi_static import BLENDED, DOL_TOLERANCE, GOVERNING
from ploughsim.route_assessment.quasi_static import FLAGS as QUASI_STATIC_FLAGS
from ploughsim.route_assessment.section_bed import profile_bed_changes
from ploughsim.route_assessment.sections import RouteSection, route_sections
from ploughsim.route_assessment.station_reduction import StationReduction
from ploughsim.route_assessment.station_solve import node_scenario
from ploughsim.simulation import INTERRUPTED, simulate
from ploughsim.steady import SteadyStateError, steady_state

#: Run time beyond the section's length at its start speed [-]: the vessel's bollard-pull
#: law lets the speed settle a little off the steady start; rows past the section's end
#: are not used.
DURATION_MARGIN = 0.05
#: Spread of the stations' required share depths in a section below which the run holds
#: one set point [m] (1 mm: below what a depth servo or a survey resolves).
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


def section_scenario(problem: RouteProblem, section: RouteSection):
    """The deck's scenario for one section (see the module docstring), and its strength
    multiplier [-]."""
    ground = problem.ground
    part = section.stations
    multiplier = float(np.mean(ground.cpt_multiplier[part]))
    unit = section.unit
    soil = node_soil(
        ground.soils[unit], ground.parameters[unit], ground.best[unit], np.log(multiplier)
    )
    slope = float(np.arctan(np.mean(np.tan(problem.seabed.slope_along[part]))))
    scenario = node_scenario(problem.scenario, soil, slope, 0.0)
    return scenario.with_changes(depth_changes(problem, section)), multiplier


def depth_changes(problem: RouteProblem, section: RouteSection) -> dict:
    """The depth servo's target along the section: the stations' required share depths.

    Where they are one depth (to :data:`DEPTH_STEP`) it is the steady set point, held as
    the deck's depth control holds it. Where they differ (the DoL reference below a
    sandwave field, a slope's bend), the closed-loop servo follows a schedule: from each
    station's first edge its required depth (``control.depth.target_schedule``; the
    servo's own rate limit and lag then decide how far it gets).
    """
    depths = problem.required_depth()[section.stations]
    if float(np.ptp(depths)) <= DEPTH_STEP:
        return {"control.target_depth": float(np.mean(depths))}
    starts = section.edges[1:-1]  # where each station after the first begins
    schedule = [[float(edge), float(depth)] for edge, depth in zip(starts, depths[1:], strict=True)]
    return {
        "control.target_depth": float(depths[0]),
        "control.depth.mode": "closed_loop",
        "control.depth.target_schedule": schedule,
    }


def _run_scenario(scenario, length: float):
    """The section's scenario with its engine and its duration set."""
    steady = steady_state(scenario)
    limited = bollard_limited_start(scenario, steady)
    speed = scenario.deck.vessel.speed
    if limited is not None:
        speed = limited[1].speed
    elif scenario.deck.vessel.bollard_pull is not None and (
        horizontal_pull(steady) > scenario.deck.vessel.bollard_pull
    ):
        # no steady speed above the slowest start: the run starts at the set speed and
        # slows; give it the time of the slowest start (the stations not reached are NaN)
        speed *= SLOWEST_START_FRACTION
    time_step = scenario.deck.solver.time_step
    duration = max(length / speed * (1.0 + DURATION_MARGIN), 2.0 * time_step)
    changes = {"solver.duration": duration}
    if compiled_case(build_plough_model(scenario)):
        changes["solver.engine"] = "compiled"
    return scenario.with_changes(changes)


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
    }


def reduce_run(data, section: RouteSection, limits) -> StationReduction:
    """Reduce a run's rows (a Dataset, read lazily in chunks) to the section's stations."""
    names = (*CHANNELS, "limit_ratio_0", "limit_ratio_1", "limit_ratio_2")
    reduction = StationReduction(section.edges, names)
    rows = data.sizes["time"]
    wanted = [
        "time",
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
    ]
    for start in range(0, rows, CHUNK_ROWS):
        chunk = data[wanted[1:]].isel(time=slice(start, start + CHUNK_ROWS)).load()
        reduction.add(chunk["time"].values, chunk["distance"].values, _row_channels(chunk, limits))
    return reduction


def run_section(problem: RouteProblem, section: RouteSection, folder: Path, progress, stop):
    """Tow one section in the time domain; returns (reduction, termination, the
    section's strength multiplier)."""
    scenario, multiplier = section_scenario(problem, section)
    if problem.scenario.deck.route.dynamic_bed == "profile":
        scenario = scenario.with_changes(profile_bed_changes(problem, section, folder))
    scenario = _run_scenario(scenario, section.length)
    path = folder / f"section_{section.first}.nc"
    results = simulate(scenario, progress=progress, stream_to=path, stop=stop)
    try:
        reduction = reduce_run(results.data, section, problem.limits)
        termination = results.termination
    finally:
        results.data.close()
        path.unlink(missing_ok=True)
    return reduction, termination, multiplier


def _empty(stations: int) -> dict[str, np.ndarray]:
    names = (
        *CHANNELS,
        *(f"{name}_peak" for name in PEAK_CHANNELS),
        "duration",
        "limit",
        "strength_multiplier",
    )
    return {name: np.full(stations, np.nan) for name in names}


def _store(channels: dict, section: RouteSection, reduction, multiplier: float) -> None:
    part = section.stations
    channels["strength_multiplier"][part] = multiplier
    means, peaks = reduction.means(), reduction.maxima()
    for name in CHANNELS:
        channels[name][part] = means[name]
    for name in PEAK_CHANNELS:
        channels[f"{name}_peak"][part] = peaks[name]
    channels["duration"][part] = reduction.durations()
    ratios = np.stack([means[f"limit_ratio_{index}"] for index in range(3)], axis=1)
    reached = np.isfinite(ratios).all(axis=1)
    limit = np.full(ratios.shape[0], np.nan)
    limit[reached] = 1 + np.argmax(ratios[reached], axis=1)
    channels["limit"][part] = limit


def tow_route(problem: RouteProblem, progress: bool = False, stop=None):
    """Tow every section; returns (station channels, sections, their terminations,
    seconds).

    Stops after the running section once ``stop`` is requested (Ctrl-C): the sections
    not towed stay NaN and their termination is ``"not run"``; a section with no steady
    state to start from is not towed either (``"not run: <reason>"``).
    """
    sections = route_sections(problem.kp, problem.ground.unit, problem.target)
    channels = _empty(problem.station_count)
    terminations = ["not run"] * len(sections)
    start = time.perf_counter()
    bar = tqdm(sections, unit="section", desc="route sections", disable=not progress)
    with tempfile.TemporaryDirectory(prefix="ploughsim-route-") as folder:
        for index, section in enumerate(bar):
            try:
                reduction, terminations[index], multiplier = run_section(
                    problem, section, Path(folder), progress, stop
                )
            except (SteadyStateError, DeckError) as error:
                # no steady state to start from (or a section value the deck refuses):
                # the section is not towed, its stations stay NaN and flagged not_run
                terminations[index] = f"not run: {error}"
                continue
            _store(channels, section, reduction, multiplier)
            if terminations[index] == INTERRUPTED or (stop is not None and stop.requested):
                break
    bar.close()
    return channels, sections, terminations, time.perf_counter() - start


def dynamic_case(problem: RouteProblem, channels: dict) -> dict:
    """The best estimate's station channels and flags from the towed channels, named as
    the quasi-static case's (:func:`ploughsim.route_assessment.quasi_static.evaluate_case`)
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
