r"""Slope study: attitude and loads of the plough towed on a uniformly sloping bed.

``ploughsim study slopes DECK`` sets one of the bed's plane slopes at a time and solves
steady towing at every point of

* ``slope_direction``: ``"longitudinal"`` (``seabed.longitudinal_slope``, the bed rising
  along +x, the towing direction: positive is uphill) or ``"transverse"``
  (``seabed.transverse_slope``, the bed rising along +y, to port: positive puts the
  starboard skid downhill);
* ``slope_angle`` [degree]; default -6, -3, 0, 3, 6.

These are two one-dimensional sweeps (the other slope keeps the deck's value, 0 on a
level deck), stored as one product so that they share the angle coordinate; the angle 0
is the same case in both directions (run twice: a steady solve is cheap). A 2-D sweep of
both slopes together is not made: combined slopes are a rotated single slope, and the
study is about the two effects one at a time.

A plane bed has a steady towing state, so by default each case is a steady-state solve
(:func:`ploughsim.steady.steady_state`, well under a second); with ``time_domain`` each
case runs :func:`ploughsim.simulation.simulate` for ``run_length`` of share travel
(default 3 plough lengths: the start is the same steady state, so the run only confirms
it) and the metrics are means over the last quarter of the run's time.

Metrics per case:

``pitch``, ``roll``, ``yaw`` [degree]
    Body attitude (nose up, port side up, to port positive).
``share_depth`` [m]
    Share tip depth below the bed (the target, in a steady solve).
``share_lateral_position`` [m]
    Share tip y: on a transverse slope the plough swings downhill of the vessel's track.
``tow_force`` [N]
    Towline tension at the bridle.
``skid_normal_force`` [N], dim ``skid`` (port, starboard)
    Seabed normal force on each skid shoe.
``skid_arm_joint_force_magnitude`` [N], dim ``skid``
    Magnitude of the force of each skid arm on the steering frame at its hinge.

A case whose steady state cannot be found fails with the solver's message.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.build import build_plough_model
from ploughsim.control.steering import skid_to_share_distance
from ploughsim.deck.loader import Scenario
from ploughsim.recording.dataset import SIDES
from ploughsim.steady import steady_state
from ploughsim.studies import plots
from ploughsim.studies.case import base_scenario, completed_run
from ploughsim.studies.metrics import by_side, quantity_attributes
from ploughsim.studies.sweep import DATASET_FILENAME, StudyRun, SweepAxis, write_dataset

STUDY = "slopes"
DIRECTIONS = ("longitudinal", "transverse")
DEFAULT_ANGLES = (-6.0, -3.0, 0.0, 3.0, 6.0)
#: Default run length of the time-domain option, in plough lengths.
DEFAULT_RUN_LENGTHS = 3.0
PLOT_FILES = ("slopes.png",)

#: Steady values (or time-domain means) of these quantities, under the quantities' names.
OUTPUT_ATTRIBUTES = quantity_attributes(
    (
        "pitch",
        "roll",
        "yaw",
        "share_depth",
        "share_lateral_position",
        "tow_force",
        "skid_normal_force",
        "skid_arm_joint_force_magnitude",
    )
)


def _steady_metrics(scenario: Scenario) -> dict:
    steady = steady_state(scenario)
    return {
        "pitch": math.degrees(steady.pitch),
        "roll": math.degrees(steady.roll),
        "yaw": math.degrees(steady.yaw),
        "share_depth": steady.share_depth,
        "share_lateral_position": float(steady.coordinates[1]),
        "tow_force": steady.tow_force,
        "skid_normal_force": by_side(steady.skid_normal_force),
        "skid_arm_joint_force_magnitude": by_side(
            np.linalg.norm(steady.skid_arm_joint_force, axis=1)
        ),
    }


def _time_domain_metrics(scenario: Scenario, run_length: float) -> dict:
    duration = run_length / scenario.deck.vessel.speed
    results = completed_run(scenario.with_changes({"solver.duration": duration}))
    window = results.steady_window()
    joint = np.sqrt((window["skid_arm_joint_force"] ** 2).sum("component"))
    metrics = {
        name: float(window[name].mean())
        for name in ("pitch", "roll", "yaw", "share_depth", "tow_force")
    }
    metrics["share_lateral_position"] = float(window["position"].sel(component="y").mean())
    metrics["skid_normal_force"] = by_side(window["skid_normal_force"].mean("time").values)
    metrics["skid_arm_joint_force_magnitude"] = by_side(joint.mean("time").values)
    return metrics


def run_slopes_case(
    point: dict,
    deck_json: str,
    deck_source: str,
    *,
    time_domain: bool = False,
    run_length: float = 0.0,
) -> dict:
    """Solve one sloped-bed case and return its metrics (module docstring).

    Parameters
    ----------
    point
        ``{"slope_direction": "longitudinal" or "transverse", "slope_angle": [degree]}``.
    deck_json, deck_source
        The base scenario's canonical JSON and deck path (:func:`scenario_provenance`).
    time_domain
        Run the time domain instead of the steady-state solve.
    run_length
        Share travel of a time-domain run [m].
    """
    direction = str(point["slope_direction"])
    if direction not in DIRECTIONS:
        raise ValueError(f"slope_direction must be one of {DIRECTIONS}, got {direction!r}")
    scenario = base_scenario(deck_json, deck_source).with_changes(
        {
            # kind = "flat" refuses a slope; the kind is optional and only a check.
            "seabed.kind": None,
            f"seabed.{direction}_slope": f"{float(point['slope_angle'])!r} deg",
        }
    )
    if time_domain:
        return _time_domain_metrics(scenario, run_length)
    return _steady_metrics(scenario)


def slopes_study(
    scenario: Scenario,
    *,
    angles: Sequence[float] = DEFAULT_ANGLES,
    directions: Sequence[str] = DIRECTIONS,
    time_domain: bool = False,
    run_length: float | None = None,
    speed: float | None = None,
    store: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    resume: bool = True,
) -> xr.Dataset:
    """Run the slope study (module docstring) and write ``sweep.nc`` and the plot.

    Parameters
    ----------
    scenario
        The base deck.
    angles
        Slope angles [degree], each within ±20.
    directions
        ``"longitudinal"`` and/or ``"transverse"``.
    time_domain
        Run each case in the time domain instead of solving the steady state.
    run_length
        Share travel of a time-domain run [m]; default 3 plough lengths.
    speed
        Tow speed [m/s], up to 1; default the deck's. It changes the soil's rate term.
    store
        Folder of the sweep; default ``<deck output directory>/study_slopes``.
    workers
        Worker processes of the local cluster; default 2. Not with ``scheduler``.
    scheduler
        Address of an existing Dask scheduler.
    progress
        Show a progress bar.
    resume
        Reuse the cases already in the store (see :func:`run_sweep`).

    Returns
    -------
    xarray.Dataset
        Dims ``slope_direction`` and ``slope_angle`` [degree] (plus ``skid``); the
        metrics, ``status``, ``failure_reason`` and ``wall_time``; attribute
        ``solution_method`` (``"steady_state"`` or ``"time_domain"``).
    """
    unknown = sorted(set(directions) - set(DIRECTIONS))
    if unknown or not directions:
        raise ValueError(f"directions must be among {DIRECTIONS}, got {list(directions)}")
    base = scenario if speed is None else scenario.with_changes({"vessel.speed": speed})
    settings: dict = {"time_domain": bool(time_domain)}
    if time_domain:
        if run_length is None:
            model = build_plough_model(base)
            run_length = DEFAULT_RUN_LENGTHS * skid_to_share_distance(model.geometry)
        if not run_length > 0.0:
            raise ValueError(f"run_length must be > 0 m, got {run_length!r}")
        settings["run_length"] = float(run_length)
    axes = (
        SweepAxis(
            "slope_direction",
            tuple(d for d in DIRECTIONS if d in directions),
            long_name="which plane slope is set: along the route (x) or across it (y)",
        ),
        SweepAxis(
            "slope_angle",
            tuple(float(a) for a in angles),
            "degree",
            "bed slope angle, rising along +x (longitudinal) or +y, to port (transverse)",
        ),
    )
    case = functools.partial(
        run_slopes_case,
        deck_json=base.canonical_json,
        deck_source=str(base.source or ""),
        **settings,
    )
    run = StudyRun.prepare(
        STUDY, base, settings, OUTPUT_ATTRIBUTES, store, workers, scheduler, progress, resume
    )
    store = run.store
    dataset = run.sweep(case, axes)
    dataset.attrs.update(
        {
            "solution_method": "time_domain" if time_domain else "steady_state",
            "tow_speed": base.deck.vessel.speed,
            "deck_title": base.deck.title,
            "plot_files": ", ".join(PLOT_FILES),
        }
    )
    write_dataset(dataset, store / DATASET_FILENAME)
    write_slopes_plots(dataset, store)
    return dataset


def write_slopes_plots(dataset: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write ``slopes.png``: pitch and roll, skid normal forces, tow force and skid-arm
    joint forces against the slope angle, one line per direction (and skid)."""
    angles = dataset["slope_angle"].values
    figure, axes = plots.new_figure(plots.study_title(dataset, "slope"), rows=2, columns=2)
    if "tow_force" in dataset:
        for direction in dataset["slope_direction"].values:
            case = dataset.sel(slope_direction=direction)
            axes[0].plot(angles, case["pitch"], "o-", label=f"pitch, {direction}")
            axes[0].plot(angles, case["roll"], "s:", label=f"roll, {direction}")
            axes[2].plot(angles, case["tow_force"] * plots.KILONEWTONS, "o-", label=direction)
            for side, style in zip(SIDES, ("o-", "s:"), strict=True):
                label = f"{side}, {direction}"
                normal = case["skid_normal_force"].sel(skid=side) * plots.KILONEWTONS
                joint = case["skid_arm_joint_force_magnitude"].sel(skid=side) * plots.KILONEWTONS
                axes[1].plot(angles, normal, style, label=label)
                axes[3].plot(angles, joint, style, label=label)
    label = "slope angle [degree]"
    plots.finish_axes(axes[0], label, "angle [degree]", "body attitude")
    plots.finish_axes(axes[1], label, "force [kN]", "skid normal force")
    plots.finish_axes(axes[2], label, "force [kN]", "tow force at the bridle")
    plots.finish_axes(axes[3], label, "force [kN]", "skid arm joint force magnitude")
    return [plots.save_figure(figure, Path(folder) / PLOT_FILES[0])]
