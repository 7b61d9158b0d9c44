"""What ``run`` checks before its first step, for ``check`` to run as well, and coverage.

:func:`check_run_preconditions` builds the model (reading the seabed, CPT and bathymetry
files), solves the steady towing state and the bollard-limited start as
:func:`ploughsim.simulation.simulate` does, reads the vessel motion file and prepares the
time-domain towline (the catenary table, or the dynamic line settled between its ends),
so a deck that ``check`` calls valid is one ``run`` starts. It then warns where the data
do not cover the run: a CPT that stops above the trench floor, a plough that leaves the
bathymetry grid, soundings repeated with other heights.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ploughsim.deck.loader import Scenario
from ploughsim.model.assembly import PloughModel
from ploughsim.steady import SteadyState
from ploughsim.terrain import GriddedBathymetry
from ploughsim.terrain.bathymetry import read_points, sounding_conflicts


class CheckTimeout(RuntimeError):
    """The checks did not finish within their time limit."""


@contextmanager
def time_limit(seconds: float):
    """Raise :class:`CheckTimeout` in the block once ``seconds`` of wall-clock time pass.

    A timer signal (SIGALRM) interrupts whatever Python code runs, so that no deck makes
    ``check`` hang; compiled code is interrupted when it returns to Python. Outside the
    main thread of a POSIX process, where signals cannot be set, there is no limit.
    """
    usable = hasattr(signal, "SIGALRM") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def expire(signal_number, frame):
        raise CheckTimeout(
            f"the checks took longer than {seconds:g} s (a file or value makes the model "
            "too slow to build or to solve)"
        )

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def check_run_preconditions(scenario: Scenario) -> list[str]:
    """Run every validation ``run`` makes before its first step; return warnings.

    Nothing is written: a dynamic line that asks for MoorDyn's own output files
    (``towline.moordyn_output``) is not started here.

    Raises
    ------
    DeckError
        A file or value refused while building the model, the vessel or the towline.
    SteadyStateError
        No steady towing state to start from.
    """
    # imported here: the run start pulls in the engine, which check needs only here
    from ploughsim.cosimulation.run_start import prepare_run_start

    towline = scenario.deck.towline
    start = prepare_run_start(
        scenario, start_line=towline.kind != "dynamic" or towline.moordyn_output is None
    )
    start.close()
    warnings = start.warnings
    warnings += coverage_warnings(scenario, start.model, start.steady)
    return warnings


def coverage_warnings(scenario: Scenario, model: PloughModel, steady: SteadyState) -> list[str]:
    """Warnings where the CPT or bathymetry data do not cover the run."""
    return _cpt_warnings(scenario) + _bathymetry_warnings(scenario, model, steady)


def _deck_folder(scenario: Scenario) -> Path:
    return Path.cwd() if scenario.source is None else scenario.source.parent


def _cpt_sources(scenario: Scenario) -> list[tuple[str, object]]:
    """``(dotted key, CPT section)`` of every CPT the soil profile names."""
    profile = getattr(scenario.deck.soil, "profile", None)
    if profile is None:
        return []
    sources = [] if profile.cpt is None else [("soil.profile.cpt", profile.cpt)]
    for index, station in enumerate(profile.stations or ()):
        if station.cpt is not None:
            sources.append((f"soil.profile.stations[{index}].cpt", station.cpt))
    return sources


def _cpt_warnings(scenario: Scenario) -> list[str]:
    from ploughsim.soil.cpt import read_cpt_ags4, read_cpt_csv

    deck = scenario.deck
    trench = max([deck.control.target_depth, *_scheduled_depths(deck)])
    warnings = []
    for key, source in _cpt_sources(scenario):
        path = _deck_folder(scenario) / source.file
        cpt = (
            read_cpt_ags4(path, source.location, source.test)
            if path.suffix.lower() == ".ags"
            else read_cpt_csv(path)
        )
        deepest = float(cpt.depth[-1])
        if deepest < trench:
            warnings.append(
                f"{key}.file: the CPT reaches {deepest:g} m below the seabed, the trench "
                f"{trench:g} m: the soil below {deepest:g} m is extrapolated, not measured"
            )
    return warnings


def _scheduled_depths(deck) -> list[float]:
    schedule = getattr(deck.control.depth, "target_schedule", None) or ()
    return [float(depth) for _, depth in schedule]


def _bathymetry_warnings(scenario: Scenario, model: PloughModel, steady: SteadyState) -> list[str]:
    section = scenario.deck.seabed.bathymetry
    if section is None:
        return []
    warnings = []
    grids = [c for c in model.seabed.terrain.components if isinstance(c, GriddedBathymetry)]
    deck = scenario.deck
    start = steady.coordinates[:2]
    travel = deck.vessel.speed * deck.solver.duration
    path = np.array([start, start + [travel, 0.0]])  # straight on at the tow speed
    for grid in grids:
        inside = (
            (path[:, 0] >= grid.x[0])
            & (path[:, 0] <= grid.x[-1])
            & (path[:, 1] >= grid.y[0])
            & (path[:, 1] <= grid.y[-1])
        )
        if not np.all(inside):
            warnings.append(
                f"seabed.bathymetry.file: the grid covers x {grid.x[0]:g} to {grid.x[-1]:g} m, "
                f"y {grid.y[0]:g} to {grid.y[-1]:g} m; the plough runs from x = {path[0, 0]:.1f} "
                f"to {path[-1, 0]:.1f} m (y {path[:, 1].min():.1f} to {path[:, 1].max():.1f} m): "
                "outside the grid the bed is extended flat from its edge"
            )
    if Path(section.file).suffix.lower() != ".nc":
        conflicts = sounding_conflicts(read_points(_deck_folder(scenario) / section.file))
        if conflicts:
            warnings.append(
                f"seabed.bathymetry.file: {conflicts} position(s) sounded more than once with "
                "different heights; the grid keeps one of them"
            )
    return warnings
