r"""Sandwave study: share depth and tow force over sandwaves of swept length and height.

``ploughsim study sandwaves DECK`` runs the deck over a train of symmetric sandwaves
(crests across the route) at every combination of

* ``wavelength_ratio`` :math:`\lambda/L` [1], the wavelength over the plough length
  :math:`L` (:func:`ploughsim.control.steering.skid_to_share_distance`, skid shoe centres
  to share tip); default 0.5, 1, 2, 5, 10;
* ``wave_height`` :math:`H` [m], crest to trough; default 0.1 and 0.25 times the deck's
  target depth :math:`D`;

plus one **flat-bed reference** run. The flat run is a separate one-case sweep in
``<store>/flat_reference/``; its metrics are the scalar variables ``flat_*`` of the
Dataset (a height of 0 on the height axis would repeat the same flat run once per
wavelength).

Each case replaces the deck's ``seabed.sandwaves`` by one train (the deck's slopes and
features are kept) with

* ``start`` one skid-shoe length ahead of the skid shoe centres of the steady start (and
  not before :math:`x = L` + one shoe length, where the steady solver's first guess puts
  the shoes), so the run starts in steady towing on the deck's own bed;
* ``taper`` :math:`\min(\lambda, L)`: the train fades in over one wavelength, but never
  longer than one plough length (longer fades cost distance and gain nothing, since the
  plough's own relaxation length is :math:`L`);
* the **measurement window**: share tip x from ``start + taper + settling_lengths L``
  (the first-order transient of the start decays as :math:`e^{-s/L}`: the default 3 L
  leaves 5 %) over ``wavelengths`` (default 2) wavelengths; the flat run uses the window
  of the shortest swept wavelength (the cheapest: on a flat bed the window hardly
  matters);
* the duration to bring the share tip to the end of the window at the tow speed, plus 2 %.

The response to the bed is geometric (docs/references.md#plough-kinematics: the share
follows its base, which the skids tilt), so it depends on :math:`\lambda/L` and hardly on the speed;
``speed`` tows faster than the deck to shorten the runs. The soil's rate term does depend
on the speed, so the tow forces are those of the speed run, not of the deck's.

Metrics per case, over the measurement window:

``tow_force_mean``, ``tow_force_peak`` [N]
    Mean and largest towline tension at the bridle.
``share_depth_mean``, ``share_depth_minimum``, ``share_depth_maximum`` [m]
    Share tip depth below the local seabed.
``depth_variation`` [m]
    ``share_depth_maximum - share_depth_minimum`` (peak to peak).
``depth_variation_ratio`` [1]
    ``depth_variation / wave_height``.
``kinematic_depth_variation_ratio`` [1]
    The first-order kinematic theory's peak-to-peak depth variation over the wave height,
    :math:`|1 - e^{ikL}/(1 + ikL)|` with :math:`k = 2\pi/\lambda`
    (docs/references.md#plough-kinematics: depth-variation amplitude :math:`A|\dots|` on a
    wave of amplitude :math:`A = H/2`).
``pitch_range`` [degree]
    Largest minus smallest body pitch.
``ride_out`` [1]
    1 if the share tip left the soil anywhere in the run (a ``ride_out`` event), else 0;
    ``ride_out_distance`` [m] the share travel at the first one, NaN without.
``window_length`` [m]
    Share travel inside the window (less than the intended length only if the run fell
    short).

A run that does not complete (divergence) raises, so its case is marked failed.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.build import build_plough_model
from ploughsim.control.steering import skid_to_share_distance
from ploughsim.deck.loader import Scenario
from ploughsim.steady import steady_state
from ploughsim.studies import plots
from ploughsim.studies.case import base_scenario, completed_run
from ploughsim.studies.metrics import TERMINATION_ATTRIBUTES, metric_attributes, window_metrics
from ploughsim.studies.sweep import DATASET_FILENAME, StudyRun, SweepAxis, write_dataset

STUDY = "sandwaves"
DEFAULT_WAVELENGTH_RATIOS = (0.5, 1.0, 2.0, 5.0, 10.0)
#: Default wave heights as fractions of the deck's target depth.
DEFAULT_HEIGHT_FRACTIONS = (0.1, 0.25)
DEFAULT_WAVELENGTHS = 2.0
#: Default plough lengths between the end of the taper and the start of the window.
DEFAULT_SETTLING_LENGTHS = 3.0
FLAT_REFERENCE_FOLDER = "flat_reference"
PLOT_FILES = ("depth_variation.png", "tow_force.png")

#: Statistics of the run's quantities over the measurement window (shared names and units).
WINDOW_METRICS = {
    "tow_force": ("mean", "peak"),
    "share_depth": ("mean", "minimum", "maximum", "range"),
    "pitch": ("range",),
}
#: The study's name for the share depth's range: the response the study is about.
DEPTH_VARIATION = "share_depth_range"

#: Metrics of the flat run that are stored as ``flat_<name>``.
FLAT_METRICS = (
    "tow_force_mean",
    "tow_force_peak",
    "share_depth_mean",
    "share_depth_minimum",
    "share_depth_maximum",
    "depth_variation",
    "pitch_range",
)

_WINDOW_ATTRIBUTES = metric_attributes(WINDOW_METRICS)
OUTPUT_ATTRIBUTES = {
    **{name: attrs for name, attrs in _WINDOW_ATTRIBUTES.items() if name != DEPTH_VARIATION},
    "depth_variation": _WINDOW_ATTRIBUTES[DEPTH_VARIATION],
    "depth_variation_ratio": {"units": "1", "long_name": "depth variation over wave height"},
    "kinematic_depth_variation_ratio": {
        "units": "1",
        "long_name": "first-order kinematic theory: depth variation over wave height",
    },
    "ride_out": {"units": "1", "long_name": "1 if the share left the soil during the run"},
    "ride_out_distance": {"units": "m", "long_name": "share travel at the first ride-out"},
    "window_length": {"units": "m", "long_name": "share travel inside the measurement window"},
    **TERMINATION_ATTRIBUTES,
}


def kinematic_depth_variation_ratio(wavelength_ratio: float | np.ndarray) -> np.ndarray:
    r"""First-order theory's peak-to-peak depth variation over wave height [1].

    :math:`|1 - e^{ikL}/(1 + ikL)|`, :math:`kL = 2\pi/(\lambda/L)`
    (docs/references.md#plough-kinematics): 1.00 at :math:`\lambda/L` = 0.5, 1.13 at 2, 0.47
    at 5, 0.17 at 10.
    """
    ratios = np.asarray(wavelength_ratio, dtype=float)
    wavenumber_length = 2.0 * np.pi / ratios
    response = np.exp(1j * wavenumber_length) / (1.0 + 1j * wavenumber_length)
    return np.abs(1.0 - response)


def _window_metrics(data: xr.Dataset, window_start: float, window_end: float) -> dict:
    tip_x = data["position"].values[:, 0]
    inside = (tip_x >= window_start) & (tip_x <= window_end)
    if not inside.any():
        raise RuntimeError(
            f"the share never reached the measurement window (x from {window_start:.3f} m)"
        )
    metrics = window_metrics(data, WINDOW_METRICS, inside)
    metrics["depth_variation"] = metrics.pop(DEPTH_VARIATION)
    metrics["window_length"] = float(tip_x[inside][-1] - tip_x[inside][0])
    return metrics


def run_sandwaves_case(
    point: dict,
    deck_json: str,
    deck_source: str,
    *,
    plough_length: float,
    tip_start: float,
    train_start: float,
    wavelengths: float,
    settling_lengths: float = DEFAULT_SETTLING_LENGTHS,
) -> dict:
    """Run one sandwave case (or the flat reference) and return its metrics.

    Parameters
    ----------
    point
        ``{"wavelength_ratio": λ/L, "wave_height": H [m]}``; ``wave_height`` 0 is the flat
        reference, measured over the window that this wavelength would have.
    deck_json, deck_source
        The base scenario's canonical JSON and deck path (:func:`scenario_provenance`).
    plough_length
        :math:`L` [m].
    tip_start
        Share tip x of the steady start [m], to size the duration.
    train_start
        Where the train begins, along x [m].
    wavelengths
        Wavelengths in the measurement window.
    settling_lengths
        Plough lengths between the end of the taper and the start of the window.

    Returns
    -------
    dict
        The metrics of the module docstring.
    """
    base = base_scenario(deck_json, deck_source)
    height = float(point["wave_height"])
    ratio = float(point["wavelength_ratio"])
    wavelength = ratio * plough_length
    taper = min(wavelength, plough_length)
    window_start = train_start + taper + settling_lengths * plough_length
    window_end = window_start + wavelengths * wavelength
    speed = base.deck.vessel.speed
    train = []
    if height > 0.0:
        train = [
            {
                "wavelength": wavelength,
                "height": height,
                "asymmetry": 0.5,
                "start": train_start,
                "taper": taper,
            }
        ]
    scenario = base.with_changes(
        {
            "seabed.sandwaves": train,
            "solver.duration": 1.02 * (window_end - tip_start) / speed,
        }
    )
    results = completed_run(scenario)
    metrics = _window_metrics(results.data, window_start, window_end)
    ride_outs = [e for e in json.loads(results.data.attrs["events"]) if e["kind"] == "ride_out"]
    metrics["ride_out"] = 1.0 if ride_outs else 0.0
    metrics["ride_out_distance"] = float(ride_outs[0]["distance"]) if ride_outs else math.nan
    if height > 0.0:
        metrics["depth_variation_ratio"] = metrics["depth_variation"] / height
        metrics["kinematic_depth_variation_ratio"] = float(kinematic_depth_variation_ratio(ratio))
    metrics["termination"] = results.termination
    return metrics


def sandwave_study(
    scenario: Scenario,
    *,
    wavelength_ratios: Sequence[float] = DEFAULT_WAVELENGTH_RATIOS,
    heights: Sequence[float] | None = None,
    speed: float | None = None,
    wavelengths: float = DEFAULT_WAVELENGTHS,
    settling_lengths: float = DEFAULT_SETTLING_LENGTHS,
    store: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    resume: bool = True,
) -> xr.Dataset:
    """Run the sandwave study (module docstring) and write ``sweep.nc`` and the plots.

    Parameters
    ----------
    scenario
        The base deck.
    wavelength_ratios
        :math:`\\lambda/L` values [1], > 0.
    heights
        Crest-to-trough heights [m], > 0; default 0.1 and 0.25 times the target depth.
        A height above 0.2 wavelength is refused by the deck schema: that case fails.
    speed
        Tow speed for every run [m/s], up to 1; default the deck's.
    wavelengths
        Wavelengths crossed by the share in the measurement window, > 0.
    settling_lengths
        Plough lengths of travel between the end of the taper and the window, >= 0;
        less than the default 3 leaves more of the start's transient in the metrics.
    store
        Folder of the sweep (case files, ``sweep.nc``, PNGs); default
        ``<deck output directory>/study_sandwaves``.
    workers
        Worker processes of the local cluster; default 2. Not with ``scheduler``.
    scheduler
        Address of an existing Dask scheduler.
    progress
        Show progress bars.
    resume
        Reuse the cases already in the store (see :func:`run_sweep`).

    Returns
    -------
    xarray.Dataset
        Dims ``wavelength_ratio`` [1] and ``wave_height`` [m], coordinate ``wavelength``
        [m] along ``wavelength_ratio``; the metrics, ``status``, ``failure_reason``,
        ``wall_time``; the flat reference's ``flat_*`` scalars (and ``flat_status``);
        attributes of the sweep plus ``plough_length``, ``train_start``, ``tow_speed``.
    """
    if not (wavelengths > 0.0 and settling_lengths >= 0.0):
        raise ValueError(
            f"wavelengths must be > 0 and settling_lengths >= 0, got {wavelengths!r} and "
            f"{settling_lengths!r}"
        )
    base = scenario if speed is None else scenario.with_changes({"vessel.speed": speed})
    model = build_plough_model(base)
    plough_length = skid_to_share_distance(model.geometry)
    if heights is None:
        depth = model.control.target_depth
        heights = [round(fraction * depth, 12) for fraction in DEFAULT_HEIGHT_FRACTIONS]
    if any(h <= 0.0 for h in heights) or any(r <= 0.0 for r in wavelength_ratios):
        raise ValueError("wave heights and wavelength ratios must be > 0")
    tip_start = float(steady_state(base, model).coordinates[0])
    # The skid shoe centres start L ahead of the tip; one shoe length more clears the shoe.
    # Not before x = L either: the steady solver's initial guess sets the skid arms on the
    # bed with the tip at x = 0 before moving the plough back to its layback, so waves
    # under those guessed shoes lift them off the bed and the solve fails.
    clear_of_skids = plough_length + base.deck.plough.skids.shoe_length
    train_start = max(tip_start, 0.0) + clear_of_skids
    settings = {
        "plough_length": plough_length,
        "tip_start": tip_start,
        "train_start": train_start,
        "wavelengths": float(wavelengths),
        "settling_lengths": float(settling_lengths),
    }
    case = functools.partial(
        run_sandwaves_case,
        deck_json=base.canonical_json,
        deck_source=str(base.source or ""),
        **settings,
    )
    run = StudyRun.prepare(
        STUDY, base, settings, OUTPUT_ATTRIBUTES, store, workers, scheduler, progress, resume
    )
    store = run.store
    axes = (
        SweepAxis(
            "wavelength_ratio",
            tuple(float(r) for r in wavelength_ratios),
            "1",
            "sandwave wavelength over plough length (skid shoes to share tip)",
        ),
        SweepAxis("wave_height", tuple(float(h) for h in heights), "m", "crest-to-trough height"),
    )
    dataset = run.sweep(case, axes)
    flat_axes = (
        SweepAxis("wavelength_ratio", (min(axes[0].values),), "1", "window as for this ratio"),
        SweepAxis("wave_height", (0.0,), "m", "flat bed"),
    )
    flat = run.sweep(case, flat_axes, store=store / FLAT_REFERENCE_FOLDER, workers=1)  # one case
    dataset = _with_flat_reference(dataset, flat, plough_length)
    dataset.attrs.update(
        {
            "plough_length": plough_length,
            "train_start": train_start,
            "tow_speed": base.deck.vessel.speed,
            "deck_title": base.deck.title,
            "plot_files": ", ".join(PLOT_FILES),
        }
    )
    write_dataset(dataset, store / DATASET_FILENAME)
    write_sandwave_plots(dataset, store)
    return dataset


def _with_flat_reference(dataset: xr.Dataset, flat: xr.Dataset, plough_length: float):
    """Add the flat run's metrics as ``flat_*`` scalars and the wavelength coordinate."""
    dataset = dataset.assign_coords(
        wavelength=(
            "wavelength_ratio",
            dataset["wavelength_ratio"].values * plough_length,
            {"units": "m", "long_name": "sandwave wavelength"},
        )
    )
    for name in FLAT_METRICS:
        value = flat[name].values.item() if name in flat else math.nan
        attrs = dict(OUTPUT_ATTRIBUTES[name])
        attrs["long_name"] = f"flat bed: {attrs['long_name']}"
        dataset[f"flat_{name}"] = ((), float(value), attrs)
    dataset["flat_status"] = ((), str(flat["status"].values.item()), {"long_name": "flat run"})
    return dataset


def write_sandwave_plots(dataset: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write ``depth_variation.png`` and ``tow_force.png`` into ``folder``.

    ``depth_variation.png``: depth variation over wave height against λ/L, one line per
    height, with the first-order kinematic theory. ``tow_force.png``: mean and peak tow
    force against λ/L, with the flat-bed mean as a horizontal line.
    """
    folder = Path(folder)
    ratios = dataset["wavelength_ratio"].values
    title = plots.study_title(dataset, "sandwave")
    figure, (axes,) = plots.new_figure(title)
    fine = np.geomspace(min(ratios.min(), 0.5) * 0.8, max(ratios.max(), 10.0) * 1.25, 400)
    axes.plot(fine, kinematic_depth_variation_ratio(fine), "k--", label="first-order theory")
    for height in dataset["wave_height"].values:
        values = dataset["depth_variation_ratio"].sel(wave_height=height).values
        axes.plot(ratios, values, "o-", label=f"H = {height:.3g} m")
    axes.set_xscale("log")
    plots.finish_axes(
        axes, "wavelength / plough length, λ/L [-]", "depth variation / wave height [-]"
    )
    written = [plots.save_figure(figure, folder / PLOT_FILES[0])]

    figure, (axes,) = plots.new_figure(title)
    for index, height in enumerate(dataset["wave_height"].values):
        for name, style, label in (
            ("tow_force_mean", "o-", "mean"),
            ("tow_force_peak", "s:", "peak"),
        ):
            values = dataset[name].sel(wave_height=height).values * plots.KILONEWTONS
            axes.plot(
                ratios, values, style, color=f"C{index}", label=f"{label}, H = {height:.3g} m"
            )
    flat = float(dataset["flat_tow_force_mean"]) * plots.KILONEWTONS
    if math.isfinite(flat):
        axes.axhline(flat, color="k", linestyle="--", label="flat bed, mean")
    axes.set_xscale("log")
    plots.finish_axes(axes, "wavelength / plough length, λ/L [-]", "tow force [kN]")
    written.append(plots.save_figure(figure, folder / PLOT_FILES[1]))
    return written
