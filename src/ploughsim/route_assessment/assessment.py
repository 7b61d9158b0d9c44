"""The route assessment as one call: prepare, solve the table, evaluate every case.

Cases: the low, best and high estimates always; with ``realisations`` > 0 also that
many Monte Carlo realisations of the lognormal fields
(:mod:`ploughsim.route_assessment.fields`). The table's nodes every case touches are
solved once (in this process, or on the Dask runner when ``workers`` or ``scheduler``
is given), then each case is an interpolation. The result is one
:class:`xarray.Dataset` along KP (see :func:`route_dataset`).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.route_assessment.fields import log_multiplier_field
from ploughsim.route_assessment.node_solver import solve_nodes_here, solve_nodes_on_dask
from ploughsim.route_assessment.problem import RouteProblem, prepare_route, stations_of
from ploughsim.route_assessment.quasi_static import (
    GOVERNING,
    case_log_multiplier,
    case_offset,
    evaluate_case,
    needed_nodes,
    station_inputs,
)
from ploughsim.version import __version__

CASES = ("low", "best", "high")
#: Percentiles reported over the realisations [%].
PERCENTILES = (10.0, 50.0, 90.0)
#: Channels kept per realisation and summarised by percentiles.
MONTE_CARLO_CHANNELS = ("tow_force", "depth_of_lowering", "speed", "utilisation")

UNITS = {
    "speed": ("m s-1", "tow speed"),
    "share_depth": ("m", "share depth below the local seabed"),
    "tow_force": ("N", "tow force at the bridle"),
    "tow_force_vessel": ("N", "towline tension at the vessel"),
    "horizontal_pull": ("N", "horizontal pull on the vessel"),
    "utilisation": ("1", "largest share of bollard pull, render tension and rating used"),
    "skid_normal_force_port": ("N", "port skid normal force"),
    "skid_normal_force_starboard": ("N", "starboard skid normal force"),
    "heel_normal_force": ("N", "heel normal force"),
    "pitch": ("rad", "pitch, nose up positive"),
    "roll": ("rad", "roll, port side up positive"),
    "depth_of_lowering": ("m", "achieved depth of lowering below the DoL reference"),
    "margin": ("m", "achieved DoL minus target DoL"),
    "meets_target": ("1", "1 where the target DoL is met"),
    "duration": ("s", "time to plough the station's length"),
    "cumulative_time": ("s", "time from the route's start"),
    "strength_multiplier": ("1", "multiplier of the unit's best estimate of its parameter"),
    "governing_limit": ("1", "index into the attribute governing_limits"),
}


def _case_values(problem: RouteProblem, realisations: int) -> dict[str, np.ndarray]:
    cases = {case: case_log_multiplier(problem, case) for case in CASES}
    base = np.log(problem.ground.cpt_multiplier)
    seed = problem.scenario.deck.route.seed
    units = problem.scenario.deck.route.units
    for index in range(realisations):
        field = log_multiplier_field(problem.kp, problem.ground.unit, units, seed, index)
        cases[f"realisation_{index}"] = base + field
    return cases


def _offset(problem: RouteProblem, case: str):
    """The strength grid's origin per unit: the case's own estimate (realisations: best)."""
    return case_offset(problem, case if case in CASES else "best")


def solve_table(problem, cases, workers=None, scheduler=None, store=None, progress=False):
    """Solve every node the cases touch; returns (values, corners per case, seconds)."""
    start = time.perf_counter()
    corners = {
        name: station_inputs(problem, lnm, _offset(problem, name)) for name, lnm in cases.items()
    }
    keys = set().union(*(needed_nodes(c) for c in corners.values()))
    if workers is None and scheduler is None:
        values = solve_nodes_here(problem, keys)
    else:
        values = solve_nodes_on_dask(problem, keys, Path(store), workers, scheduler, progress)
    return values, time.perf_counter() - start


def _station_variables(problem: RouteProblem) -> dict:
    seabed = problem.seabed
    easting, northing = problem.route.position(problem.kp)
    ground = problem.ground
    confidence = ground.confidence(problem.scenario.deck.route.max_data_spacing)
    return {
        "easting": (("kp",), easting, {"units": "m", "long_name": "easting"}),
        "northing": (("kp",), northing, {"units": "m", "long_name": "northing"}),
        "seabed_height": (("kp",), seabed.height, {"units": "m", "long_name": "seabed height"}),
        "reference_level": (
            ("kp",),
            seabed.reference,
            {"units": "m", "long_name": "DoL reference level"},
        ),
        "slope_along": (("kp",), seabed.slope_along, {"units": "rad", "long_name": "slope along"}),
        "slope_across": (
            ("kp",),
            seabed.slope_across,
            {"units": "rad", "long_name": "slope across, rising to port"},
        ),
        "unit": (("kp",), ground.unit, {"long_name": "ground unit index (attribute unit_names)"}),
        "target_depth_of_lowering": (
            ("kp",),
            problem.target,
            {"units": "m", "long_name": "target DoL"},
        ),
        "required_share_depth": (
            ("kp",),
            problem.required_depth(),
            {"units": "m", "long_name": "share depth for the target DoL, capped at the maximum"},
        ),
        "data_distance": (
            ("kp",),
            ground.data_distance,
            {"units": "m", "long_name": "distance to the nearest data of the unit"},
        ),
        "data_confidence": (("kp",), confidence.astype(str), {"long_name": "data confidence"}),
    }


def _cpt_attributes(problem: RouteProblem) -> dict:
    """``cpt_kp`` [m] and ``cpt_mean_qc`` [Pa], the mean cone resistance of each CPT
    over 0 to the deepest target DoL (the alignment chart's markers); none without CPTs."""
    deepest = float(np.max(problem.target))
    kp, qc = [], []
    for cpt in problem.ground.cpts:
        inside = cpt.profile.depth <= max(deepest, float(cpt.profile.depth[0]))
        kp.append(float(cpt.kp))
        qc.append(float(np.mean(cpt.profile.qc[inside])))
    return {"cpt_kp": np.array(kp), "cpt_mean_qc": np.array(qc)} if kp else {}


def route_dataset(
    problem: RouteProblem,
    results: dict[str, dict],
    nodes: int,
    seconds: float,
    mode: str = "quasi-static",
):
    """route.nc: dims ``kp``, ``case`` (low, best, high; the dynamic mode: best) and,
    with Monte Carlo, ``realisation`` and ``percentile``; station inputs, every channel
    per case (the dynamic mode: station means, and ``<name>_peak`` the peaks), the
    realisations' channels, their P10/P50/P90 and the probability of meeting the target."""
    variables = _station_variables(problem)
    cases = [case for case in CASES if case in results]
    peaks = [name for name in results["best"] if name.endswith("_peak")]
    described = {
        **UNITS,
        **{
            name: (UNITS[name.removesuffix("_peak")][0], UNITS[name.removesuffix("_peak")][1])
            for name in peaks
        },
    }
    for name, (units, long_name) in described.items():
        peak = name.endswith("_peak")
        variables[name] = (
            ("case", "kp"),
            np.array([results[case][name] for case in cases], dtype=float),
            {"units": units, "long_name": f"{long_name}, peak" if peak else long_name},
        )
    flags = [name for name in results["best"] if name.startswith("flag_")]
    for name in flags:
        variables[name] = (
            ("case", "kp"),
            np.array([results[case][name] for case in cases], dtype=np.int8),
            {"long_name": name.removeprefix("flag_").replace("_", " ")},
        )
    realisations = sorted(
        (name for name in results if name.startswith("realisation_")),
        key=lambda name: int(name.split("_")[1]),
    )
    coordinates = {"kp": ("kp", problem.kp, {"units": "m", "long_name": "kilometre point"})}
    coordinates["case"] = ("case", cases)
    if realisations:
        coordinates["realisation"] = ("realisation", np.arange(len(realisations)))
        coordinates["percentile"] = ("percentile", np.array(PERCENTILES), {"units": "%"})
        for name in (*MONTE_CARLO_CHANNELS, "meets_target"):
            stack = np.array([results[r][name] for r in realisations], dtype=float)
            units, long_name = UNITS[name]
            variables[f"{name}_realisations"] = (
                ("realisation", "kp"),
                stack,
                {"units": units, "long_name": long_name},
            )
            if name in MONTE_CARLO_CHANNELS:
                variables[f"{name}_percentiles"] = (
                    ("percentile", "kp"),
                    np.nanpercentile(stack, PERCENTILES, axis=0),
                    {"units": units, "long_name": f"{long_name}, percentiles over realisations"},
                )
        meets = np.array([results[r]["meets_target"] for r in realisations], dtype=float)
        variables["probability_of_meeting_target"] = (
            ("kp",),
            meets.mean(axis=0),
            {"units": "1", "long_name": "share of realisations meeting the target DoL"},
        )
    deck = problem.scenario.deck
    limits = problem.limits
    attributes = {
        "title": f"ploughsim route assessment: {deck.title}",
        "ploughsim_version": __version__,
        "mode": mode,
        "deck_sha256": problem.scenario.sha256,
        "deck": problem.scenario.canonical_json,
        "unit_names": list(problem.ground.names),
        "governing_limits": list(GOVERNING),
        "minimum_share_depth": problem.plough.minimum_depth,
        "maximum_share_depth": problem.plough.maximum_depth,
        "set_speed": limits.set_speed,
        "minimum_useful_speed": limits.minimum_useful_speed,
        "bollard_pull": limits.bollard_pull if limits.bollard_pull is not None else np.nan,
        "render_tension": limits.render_tension if limits.render_tension is not None else np.nan,
        "rated_tow_force": (
            limits.rated_tow_force if limits.rated_tow_force is not None else np.nan
        ),
        "seed": deck.route.seed,
        "realisations": len(realisations),
        "solved_nodes": nodes,
        "table_seconds": seconds,
        "dol_reference": deck.route.dol_reference,
        **_cpt_attributes(problem),
    }
    return xr.Dataset(variables, coords=coordinates, attrs=attributes)


def assess_route(
    scenario,
    realisations: int = 0,
    workers: int | None = None,
    scheduler: str | None = None,
    store: str | Path | None = None,
    progress: bool = False,
    problem: RouteProblem | None = None,
) -> xr.Dataset:
    """Quasi-static assessment of the deck's route; see :func:`route_dataset`.

    Raises
    ------
    DeckError
        Naming the key, for route inputs that cannot be used.
    """
    problem = problem or prepare_route(scenario)
    cases = _case_values(problem, realisations)
    if store is None:
        store = scenario.output_directory() / "route_nodes"
    values, seconds = solve_table(problem, cases, workers, scheduler, store, progress)
    results = {
        name: evaluate_case(problem, lnm, values, _offset(problem, name))
        for name, lnm in cases.items()
    }
    return route_dataset(problem, results, len(values), seconds)


def assess_route_dynamic(
    scenario,
    progress: bool = False,
    stop=None,
    problem: RouteProblem | None = None,
    cases=CASES,
    workers: int | None = None,
) -> xr.Dataset:
    """Dynamic assessment of the deck's route: each of ``cases`` (default low, best and
    high) towed along the route (or ``route.dynamic_kp_range``) in one time-domain run,
    the cases in parallel on ``workers`` processes
    (:mod:`ploughsim.route_assessment.dynamic`); see :func:`route_dataset`. The
    quasi-static assessment is solved first: its station speeds set each run's duration.
    Attributes add ``sections`` (and their start KPs) over the towed range,
    ``tow_terminations`` per case (``"not run"`` after a stop), ``tow_engines``,
    ``towed_kp_range`` and ``run_seconds``.

    Raises
    ------
    DeckError
        Naming the key, for route inputs that cannot be used.
    """
    from ploughsim.route_assessment.dynamic import (
        STEERING_CHANNELS,
        dynamic_case,
        interrupted,
        tow_route,
    )
    from ploughsim.route_assessment.sections import route_sections, towed_stretch

    problem = problem or prepare_route(scenario)
    stretch = towed_stretch(problem.kp, scenario.deck.route.dynamic_kp_range)
    # the quasi-static speeds over the towed stations only (a KP range: its own table)
    quasi_static = assess_route(scenario, problem=stations_of(problem, stretch.stations))
    speeds = {}
    for case in cases:
        speeds[case] = np.full(problem.station_count, np.nan)
        speeds[case][stretch.stations] = quasi_static["speed"].sel(case=case).values
    channels, terminations, notes, seconds = tow_route(
        problem, cases, speeds, workers, progress, stop
    )
    dataset = route_dataset(
        problem,
        {case: dynamic_case(problem, channels[case]) for case in cases},
        0,
        0.0,
        mode="dynamic",
    )
    for name, (units, long_name) in STEERING_CHANNELS.items():
        for suffix, described in (("", long_name), ("_peak", f"{long_name}, peak")):
            dataset[name + suffix] = (
                ("case", "kp"),
                np.array([channels[case][name + suffix] for case in cases]),
                {"units": units, "long_name": described},
            )
    part = stretch.stations
    sections = route_sections(problem.kp[part], problem.ground.unit[part], problem.target[part])
    dataset.attrs.update(
        # a station no recorded row fell on was not towed (outside the range, or the run
        # stopped early)
        governing_limits=["not_run" if name == "no_steady_state" else name for name in GOVERNING],
        cases=list(cases),
        sections=len(sections),
        section_start_kps=[float(problem.kp[stretch.first + s.first]) for s in sections],
        towed_kp_range=[float(problem.kp[stretch.first]), float(problem.kp[stretch.last])],
        tow_terminations=[terminations[case] for case in cases],
        tow_engines=[notes.get(case, {}).get("engine", "") for case in cases],
        run_seconds=seconds,
        termination="interrupted" if interrupted(terminations) else "completed",
    )
    return dataset
