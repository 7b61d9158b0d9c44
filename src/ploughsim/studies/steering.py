r"""Steering study: lateral response and loads of the plough under a fixed steering angle.

``ploughsim study steering DECK`` tows the plough with the steering frame held at a fixed
angle (``control.steering.mode = "fixed"``, ``control.steering_angle``) over a run of fixed
length, at every combination of

* ``steering_angle`` [degree], port positive; default -8, -4, 0, 4, 8, clipped to the
  deck's ``plough.steering.maximum_angle`` (values that clip to the same angle are run
  once), and 0 is always added: it is the reference of the tow-force increase;
* ``bridle_offset`` [m]: the tow point moved sideways, to port positive (a change of
  ``plough.body.tow_point[1]``); default 0.

Each run starts from straight steady towing (steering angle 0) and, after
:data:`STEER_AFTER` of travel, the frame is steered to the case's angle at the steering
cylinders' rate (``control.steering.angle_schedule``, ``control.steering.maximum_rate``).
With the vessel going straight on, the steered plough then moves to the side of the
vessel's track until the towline's sideways pull balances the skids' side forces: the
response settles to a *steady crab* (lateral drift rate zero or constant), not a growing
turn. The metrics below describe both the transient and that steady state.

Metrics per case (the "last quarter" is the last quarter of the run's time,
:meth:`ploughsim.results.Results.steady_window`):

``lateral_offset`` [m]
    Share tip y at the end of the run minus at its start.
``final_lateral_position`` [m]
    Share tip y at the end (the vessel's track is y = 0).
``steering_offset`` [m]
    ``final_lateral_position`` less that of the zero-angle case with the same bridle
    offset: the sideways offset that the steering produces.
``final_heading`` [degree]
    Body yaw at the end, port positive.
``final_drift_rate`` [1]
    Lateral drift rate dy/dx of the share tip at the end: the least-squares slope of tip y
    against tip x over the last quarter (0 for a steady offset, constant for a crab).
``settling_distance`` [m]
    Share travel after which the drift rate dy/dx (central differences of the recorded
    tip path) stays within ``0.1 |final_drift_rate| + DRIFT_RATE_TOLERANCE`` of
    ``final_drift_rate``: where the drift reaches 90 % of its final value (the absolute
    tolerance of 1 mm per metre keeps the measure defined when the final drift is zero).
    0 if it is within the band from the start.
``steering_cylinder_force`` [N], dim ``steering_cylinder`` (port, starboard)
    Mean thrust of each steering cylinder over the last quarter.
``skid_lateral_force`` [N], dim ``skid`` (port, starboard)
    Mean sideways seabed force on each skid shoe over the last quarter, port positive.
``tow_force_mean`` [N]
    Mean towline tension at the bridle over the last quarter.
``tow_force_increase`` [N], ``tow_force_increase_fraction`` [1]
    ``tow_force_mean`` less that of the zero-angle case with the same bridle offset, and
    that over the zero-angle value.

A run that does not complete (divergence) raises, so its case is marked failed.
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
from ploughsim.studies import plots
from ploughsim.studies.case import base_scenario, completed_run
from ploughsim.studies.metrics import TERMINATION_ATTRIBUTES, by_side, window_metrics
from ploughsim.studies.sweep import DATASET_FILENAME, StudyRun, SweepAxis, write_dataset

STUDY = "steering"
DEFAULT_ANGLES = (-8.0, -4.0, 0.0, 4.0, 8.0)
DEFAULT_BRIDLE_OFFSETS = (0.0,)
#: Default run length in plough lengths (skid shoes to share tip).
DEFAULT_RUN_LENGTHS = 5.0
#: Absolute part of the settling band of the drift rate dy/dx [1] (1 mm per metre).
DRIFT_RATE_TOLERANCE = 1e-3
#: Relative part of the settling band: within 10 % of the final drift rate.
DRIFT_RATE_FRACTION = 0.1
PLOT_FILES = ("steering.png",)

OUTPUT_ATTRIBUTES = {
    "lateral_offset": {"units": "m", "long_name": "share tip y at the end less at the start"},
    "final_lateral_position": {"units": "m", "long_name": "share tip y at the end of the run"},
    "final_heading": {"units": "degree", "long_name": "body yaw at the end, port positive"},
    "final_drift_rate": {
        "units": "1",
        "long_name": "lateral drift rate dy/dx of the share tip over the last quarter",
    },
    "settling_distance": {
        "units": "m",
        "long_name": "share travel until dy/dx stays within 10 % of its final value",
    },
    "steering_cylinder_force": {
        "units": "N",
        "long_name": "mean steering-cylinder thrust over the last quarter",
    },
    "skid_lateral_force": {
        "units": "N",
        "long_name": "mean sideways seabed force on each skid shoe over the last quarter",
    },
    "tow_force_mean": {"units": "N", "long_name": "mean tow force over the last quarter"},
    **TERMINATION_ATTRIBUTES,
}
DERIVED_ATTRIBUTES = {
    "steering_offset": {
        "units": "m",
        "long_name": "final lateral position less that at zero steering angle",
    },
    "tow_force_increase": {
        "units": "N",
        "long_name": "mean tow force less that at zero steering angle",
    },
    "tow_force_increase_fraction": {
        "units": "1",
        "long_name": "tow force increase over the tow force at zero steering angle",
    },
}


#: Travel of straight towing before the frame is steered [m].
STEER_AFTER = 0.5


def settling_distance(distance: np.ndarray, drift_rate: np.ndarray, final_rate: float) -> float:
    """Travel after which ``drift_rate`` stays in the band about ``final_rate`` [m].

    The band is ``DRIFT_RATE_FRACTION |final_rate| + DRIFT_RATE_TOLERANCE`` wide on each
    side; the result is the distance of the first sample after the last one outside it,
    0 if none is outside, NaN if the last sample is.
    """
    band = DRIFT_RATE_FRACTION * abs(final_rate) + DRIFT_RATE_TOLERANCE
    outside = np.nonzero(~(np.abs(drift_rate - final_rate) <= band))[0]
    if outside.size == 0:
        return 0.0
    last = outside[-1]
    return float(distance[last + 1]) if last + 1 < distance.size else math.nan


def _mean_by_side(window: xr.Dataset, name: str, dim: str) -> xr.DataArray:
    return by_side(window[name].mean("time").values, dim)


def run_steering_case(point: dict, deck_json: str, deck_source: str, *, run_length: float):
    """Run one fixed-steering case and return its metrics (module docstring).

    Parameters
    ----------
    point
        ``{"steering_angle": [degree], "bridle_offset": [m]}``.
    deck_json, deck_source
        The base scenario's canonical JSON and deck path (:func:`scenario_provenance`).
    run_length
        Share travel of the run [m]; the duration is this over the tow speed.
    """
    base = base_scenario(deck_json, deck_source)
    tow_point = list(base.deck.plough.body.tow_point)
    tow_point[1] += float(point["bridle_offset"])
    # start straight and steer at the steering cylinders' rate after a short stretch: the
    # response from straight towing is what the study measures
    angle = f"{float(point['steering_angle'])!r} deg"
    scenario = base.with_changes(
        {
            "control.steering.mode": "fixed",
            "control.steering_angle": 0.0,
            "control.steering.angle_schedule": [[STEER_AFTER, angle]],
            "plough.body.tow_point": tow_point,
            "solver.duration": run_length / base.deck.vessel.speed,
        }
    )
    results = completed_run(scenario)
    data = results.data
    tip_x, tip_y = data["position"].values[:, 0], data["position"].values[:, 1]
    distance = data["distance"].values
    # np.gradient divides by the x steps: keep only samples that moved forward.
    forward = np.concatenate([[True], np.diff(tip_x) > 0.0])
    window = results.steady_window()
    quarter_x = window["position"].values[:, 0]
    quarter_y = window["position"].values[:, 1]
    final_rate = float(np.polyfit(quarter_x - quarter_x[0], quarter_y, 1)[0])
    drift_rate = np.gradient(tip_y[forward], tip_x[forward])
    return {
        "lateral_offset": float(tip_y[-1] - tip_y[0]),
        "final_lateral_position": float(tip_y[-1]),
        "final_heading": float(data["yaw"].values[-1]),
        "final_drift_rate": final_rate,
        "settling_distance": settling_distance(distance[forward], drift_rate, final_rate),
        "steering_cylinder_force": _mean_by_side(
            window, "steering_cylinder_force", "steering_cylinder"
        ),
        "skid_lateral_force": _mean_by_side(window, "skid_lateral_force", "skid"),
        **window_metrics(window, {"tow_force": ("mean",)}),
        "termination": results.termination,
    }


def steering_angles(angles: Sequence[float], maximum_angle: float) -> tuple[float, ...]:
    """The swept angles [degree]: clipped to ±``maximum_angle`` [degree], 0 added, sorted."""
    clipped = {float(np.clip(a, -maximum_angle, maximum_angle)) for a in angles} | {0.0}
    return tuple(sorted(round(a, 12) for a in clipped))


def steering_study(
    scenario: Scenario,
    *,
    angles: Sequence[float] = DEFAULT_ANGLES,
    bridle_offsets: Sequence[float] = DEFAULT_BRIDLE_OFFSETS,
    run_length: float | None = None,
    speed: float | None = None,
    store: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    resume: bool = True,
) -> xr.Dataset:
    """Run the steering study (module docstring) and write ``sweep.nc`` and the plot.

    Parameters
    ----------
    scenario
        The base deck.
    angles
        Steering angles [degree], port positive; clipped to the deck's maximum, 0 added.
    bridle_offsets
        Sideways tow-point offsets [m], port positive.
    run_length
        Share travel of each run [m], > 0; default 5 plough lengths.
    speed
        Tow speed [m/s], up to 1; default the deck's.
    store
        Folder of the sweep; default ``<deck output directory>/study_steering``.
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
        Dims ``steering_angle`` [degree] and ``bridle_offset`` [m] (plus ``skid`` and
        ``steering_cylinder`` for the per-side forces); the metrics, the derived
        ``steering_offset``, ``tow_force_increase`` and ``tow_force_increase_fraction``,
        ``status``, ``failure_reason`` and ``wall_time``.
    """
    base = scenario if speed is None else scenario.with_changes({"vessel.speed": speed})
    model = build_plough_model(base)
    if run_length is None:
        run_length = DEFAULT_RUN_LENGTHS * skid_to_share_distance(model.geometry)
    if not run_length > 0.0:
        raise ValueError(f"run_length must be > 0 m, got {run_length!r}")
    maximum = math.degrees(base.deck.plough.steering.maximum_angle)
    axes = (
        SweepAxis(
            "steering_angle",
            steering_angles(angles, maximum),
            "degree",
            "fixed steering-frame angle relative to the body, port positive",
        ),
        SweepAxis(
            "bridle_offset",
            tuple(float(offset) for offset in bridle_offsets),
            "m",
            "sideways offset of the tow point, port positive",
        ),
    )
    settings = {"run_length": float(run_length)}
    case = functools.partial(
        run_steering_case,
        deck_json=base.canonical_json,
        deck_source=str(base.source or ""),
        **settings,
    )
    run = StudyRun.prepare(
        STUDY, base, settings, OUTPUT_ATTRIBUTES, store, workers, scheduler, progress, resume
    )
    store = run.store
    dataset = run.sweep(case, axes)
    dataset = _with_zero_angle_differences(dataset)
    dataset.attrs.update(
        {
            "run_length": float(run_length),
            "tow_speed": base.deck.vessel.speed,
            "deck_title": base.deck.title,
            "plot_files": ", ".join(PLOT_FILES),
        }
    )
    write_dataset(dataset, store / DATASET_FILENAME)
    write_steering_plots(dataset, store)
    return dataset


def _with_zero_angle_differences(dataset: xr.Dataset) -> xr.Dataset:
    """Add the offsets and tow-force increases relative to the zero-angle cases."""
    if "tow_force_mean" not in dataset:  # every case failed
        return dataset
    zero = dataset.sel(steering_angle=0.0)
    dataset["steering_offset"] = (
        dataset["final_lateral_position"] - zero["final_lateral_position"]
    ).assign_attrs(DERIVED_ATTRIBUTES["steering_offset"])
    increase = dataset["tow_force_mean"] - zero["tow_force_mean"]
    dataset["tow_force_increase"] = increase.assign_attrs(DERIVED_ATTRIBUTES["tow_force_increase"])
    dataset["tow_force_increase_fraction"] = (increase / zero["tow_force_mean"]).assign_attrs(
        DERIVED_ATTRIBUTES["tow_force_increase_fraction"]
    )
    return dataset


def write_steering_plots(dataset: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write ``steering.png``: lateral drift and tow-force increase against steering angle.

    Panels: the offset produced by the steering (``steering_offset``) and the drift over
    the run (``lateral_offset``) [m]; the final drift rate dy/dx [1]; the tow-force
    increase [kN]; one line per bridle offset.
    """
    angles = dataset["steering_angle"].values
    figure, axes = plots.new_figure(plots.study_title(dataset, "steering"), rows=3)
    label = "steering angle, port positive [degree]"
    if "tow_force_mean" in dataset:
        for offset in dataset["bridle_offset"].values:
            case = dataset.sel(bridle_offset=offset)
            suffix = f"bridle offset {offset:g} m"
            axes[0].plot(angles, case["steering_offset"], "o-", label=f"steady offset, {suffix}")
            axes[0].plot(angles, case["lateral_offset"], "s:", label=f"drift over run, {suffix}")
            axes[1].plot(angles, case["final_drift_rate"], "o-", label=suffix)
            axes[2].plot(angles, case["tow_force_increase"] * plots.KILONEWTONS, "o-", label=suffix)
    plots.finish_axes(axes[0], label, "lateral offset [m]", "share tip lateral offset")
    plots.finish_axes(axes[1], label, "dy/dx [-]", "final lateral drift rate")
    plots.finish_axes(axes[2], label, "tow force increase [kN]", "relative to zero angle")
    return [plots.save_figure(figure, Path(folder) / PLOT_FILES[0])]
