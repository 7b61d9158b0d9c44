r"""Towline study: the same tow with a rigid, an elastic, a catenary and a dynamic line.

``ploughsim study towline DECK`` runs the deck's scenario once per towline model
(``towline.kind``, :class:`ploughsim.deck.schema.Towline`) at every combination of

* ``towline_kind``: ``"rigid"`` (straight, practically inextensible: EA of
  :data:`ploughsim.model.assembly.RIGID_TOWLINE_STRAIN_AT_ONE_MEGANEWTON`), ``"elastic"``
  (straight, weightless Kelvin-Voigt spring, EA and ``damping``), ``"catenary"``
  (quasi-static elastic catenary, MoorPy [2]_) and ``"dynamic"`` (lumped-mass line with
  drag and added mass, MoorDyn [1]_); default all four;
* ``heave_amplitude`` [m]: the vessel tow point's regular heave
  :math:`z = A \sin(2\pi t/T)` (``vessel.heave_amplitude``, period ``vessel.heave_period``
  of the deck); default the deck's amplitude only.

Every case keeps the rest of the deck (the towline's length, EA, damping, wire data, the
route, soil and solver step) and changes only ``towline.kind`` and
``vessel.heave_amplitude`` (and ``solver.duration`` when ``duration`` is given), in the
manner of :mod:`ploughsim.studies.sandwaves`.

Line data per kind. ``rigid`` needs only the length. ``elastic`` and ``catenary`` need the
axial stiffness :math:`EA`; it is not derived from the diameter, since the EA of a wire rope
depends on its construction (metallic area 0.4 to 0.6 :math:`d^2`, rope modulus 90 to 120
GPa), so a case without it fails. The catenary needs the submerged weight per length
:math:`w` and the dynamic line the mass per length in air :math:`m` and the
volume-equivalent diameter :math:`d`; one is derived from the other by Archimedes,

.. math:: w = \left(m - \rho\,\frac{\pi d^2}{4}\right) g,
          \qquad m = \frac{w}{g} + \rho\,\frac{\pi d^2}{4},

with the deck's sea-water density :math:`\rho` and :math:`g` = 9.80665 m/s²
(:data:`ploughsim.model.geometry.STANDARD_GRAVITY`, as the model's steady catenary of a
dynamic line uses). A case without the data (no :math:`d` for a dynamic line; neither
:math:`w` nor :math:`m` and :math:`d` for a catenary), with a line that would float, or
whose given :math:`w` and :math:`(m, d)` disagree by more than
:data:`WEIGHT_AGREEMENT` (the catenary and the dynamic line would not be the same wire)
fails with that reason; the other cases still run.

Metrics per case, over the **measurement window**, the last ``window`` seconds of the run
(default: the largest whole number of heave periods :math:`T` in the last half of the
run, at least one period, so that means and spreads are taken over whole heave cycles
and the start-up transient of the first half is left out):

``tow_force_mean``, ``tow_force_peak``, ``tow_force_minimum``, ``tow_force_std`` [N]
    Mean, largest, smallest and standard deviation (population, :math:`\sqrt{\langle
    (F - \bar F)^2\rangle}`) of the line tension at the plough bridle, ``tow_force``.
``tow_force_vessel_mean``, ``tow_force_vessel_peak``, ``tow_force_vessel_std`` [N]
    The same of the tension at the vessel tow point, ``tow_force_vessel`` (equal to
    ``tow_force`` for the weightless rigid and elastic lines).
``share_depth_mean``, ``share_depth_minimum``, ``share_depth_maximum``,
``share_depth_range`` [m]
    Mean, smallest and largest share depth below the seabed, and the range (largest
    minus smallest).
``pitch_range`` [degree]
    Body pitch, largest minus smallest.
``steady_tow_force`` [N]
    Tow force of the steady towing state the run starts from (quasi-static reference).
``submerged_weight_per_length`` [N/m]
    The line's submerged weight per length in the case: 0 for the weightless rigid and
    elastic lines, :math:`w` for the catenary, and :math:`(m - \rho\pi d^2/4)\,g` for the
    dynamic line.
``derived_towline_keys``
    Which towline keys the study derived for the case, with their values; empty if none.
``termination``
    How the run ended.

and, after the sweep, for every metric :math:`q` of :data:`COMPARED_METRICS` (the tow
forces, share depth mean and range, pitch range), ``<q>_difference_from_rigid`` =
:math:`q - q_{rigid}` at the same heave amplitude (same units), and for the mean and peak
tow forces at both ends ``<q>_relative_difference_from_rigid`` =
:math:`q/q_{rigid} - 1` [1]. NaN where the case or the rigid case failed. A run that does
not complete raises, so its case is marked failed with the run's termination (its
exception line first).

With heave, the time domain of a ``catenary`` line interpolates a family of tables over the
tow point's heave (:class:`ploughsim.model.towline.TabulatedCatenaryFamily`): the
quasi-static line answers the heave at once, without the dynamic line's inertia and drag.

Files written to the store: ``sweep.nc`` (the Dataset), ``towline.csv`` (one row per case:
axes, status, metrics, first line of the failure reason), ``towline.txt`` (the printed
table) and ``towline.png`` (:func:`write_towline_plots`).

References
----------
.. [1] M. Hall, A. Goupee, "Validation of a lumped-mass mooring line model with DeepCwind
   semisubmersible model test data", *Ocean Engineering* 104, 590-603, 2015.
.. [2] M. Hall et al., *MoorPy: Quasi-Static Mooring Analysis in Python*, NREL, 2021,
   doi:10.11578/dc.20210726.1.
.. [3] H. M. Irvine, *Cable Structures*, MIT Press, 1981, §1.3 (the elastic catenary).
"""

from __future__ import annotations

import csv
import functools
import io
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.deck.loader import Scenario
from ploughsim.model.geometry import STANDARD_GRAVITY
from ploughsim.output.atomic import write_text_atomically
from ploughsim.studies import plots
from ploughsim.studies.case import base_scenario, completed_run
from ploughsim.studies.metrics import TERMINATION_ATTRIBUTES, metric_attributes, window_metrics
from ploughsim.studies.sweep import DATASET_FILENAME, StudyRun, SweepAxis, write_dataset
from ploughsim.studies.table import results_table

STUDY = "towline"
KINDS = ("rigid", "elastic", "catenary", "dynamic")
REFERENCE_KIND = "rigid"
#: Largest relative disagreement allowed between a given w and (m - rho pi d^2/4) g [1].
WEIGHT_AGREEMENT = 0.01
PLOT_FILES = ("towline.png",)
TABLE_FILE = "towline.txt"
CSV_FILE = "towline.csv"

#: Metrics that get a ``_difference_from_rigid`` companion.
COMPARED_METRICS = (
    "tow_force_mean",
    "tow_force_peak",
    "tow_force_minimum",
    "tow_force_std",
    "tow_force_vessel_mean",
    "tow_force_vessel_peak",
    "tow_force_vessel_std",
    "share_depth_mean",
    "share_depth_range",
    "pitch_range",
)
#: Metrics that also get a ``_relative_difference_from_rigid`` companion.
RELATIVE_METRICS = (
    "tow_force_mean",
    "tow_force_peak",
    "tow_force_vessel_mean",
    "tow_force_vessel_peak",
)

#: Statistics of the run's quantities over the measurement window (shared names and units).
WINDOW_METRICS = {
    "tow_force": ("mean", "peak", "minimum", "std"),
    "tow_force_vessel": ("mean", "peak", "std"),
    "share_depth": ("mean", "minimum", "maximum", "range"),
    "pitch": ("range",),
}

OUTPUT_ATTRIBUTES = {
    **metric_attributes(WINDOW_METRICS),
    "steady_tow_force": {"units": "N", "long_name": "tow force of the steady start"},
    "submerged_weight_per_length": {
        "units": "N m-1",
        "long_name": "submerged weight per length of the case's line (0: weightless)",
    },
    "derived_towline_keys": {"long_name": "towline keys derived by the study, with values"},
    **TERMINATION_ATTRIBUTES,
}


# --- line data per kind --------------------------------------------------------------------


def displaced_mass_per_length(diameter: float, water_density: float) -> float:
    r"""Mass of water displaced per unit length, :math:`\rho\pi d^2/4` [kg/m].

    ``diameter`` :math:`d` [m] (volume-equivalent), ``water_density`` :math:`\rho` [kg/m³].
    """
    return water_density * math.pi * diameter**2 / 4.0


def towline_changes(towline, water_density: float, kind: str) -> tuple[dict, str]:
    r"""Deck changes that turn the deck's towline into a line of ``kind``.

    Parameters
    ----------
    towline
        The deck's :class:`ploughsim.deck.schema.Towline` section.
    water_density
        Sea-water density :math:`\rho` [kg/m³] (``seabed.water_density``).
    kind
        One of :data:`KINDS`.

    Returns
    -------
    changes : dict
        Dotted deck keys for :meth:`ploughsim.deck.loader.Scenario.with_changes`.
    derived : str
        The keys derived from others (module docstring), ``"key = value unit (from ...)"``
        joined by ``"; "``; empty if none.

    Raises
    ------
    ValueError
        If the deck lacks data the kind needs and that cannot be derived, if the line
        would float, or if a given :math:`w` disagrees with :math:`(m, d)` by more than
        :data:`WEIGHT_AGREEMENT`; the message says which keys to add or fix.
    """
    if kind not in KINDS:
        raise ValueError(f"towline_kind must be one of {KINDS}, got {kind!r}")
    changes: dict = {"towline.kind": kind}
    derived: list[str] = []
    if kind == "rigid":
        return changes, ""
    if towline.axial_stiffness is None:
        raise ValueError(
            f"a {kind} line needs towline.axial_stiffness (EA); it is not derived from the "
            "diameter because the EA of a wire rope depends on its construction"
        )
    if kind == "elastic":
        return changes, ""
    given_weight = towline.submerged_weight_per_length  # 0 when the deck does not give it
    wire = towline.mass_per_length is not None and towline.diameter is not None
    displaced = displaced_mass_per_length(towline.diameter, water_density) if wire else 0.0
    if wire and given_weight > 0.0:
        wire_weight = (towline.mass_per_length - displaced) * STANDARD_GRAVITY
        if abs(wire_weight / given_weight - 1.0) > WEIGHT_AGREEMENT:
            raise ValueError(
                f"towline.submerged_weight_per_length ({given_weight:.6g} N/m) disagrees "
                f"with (mass_per_length - rho pi d^2/4) g = {wire_weight:.6g} N/m by more "
                f"than {WEIGHT_AGREEMENT:.0%}: the catenary and the dynamic line would not "
                "be the same wire"
            )
    if kind == "catenary":
        if given_weight > 0.0:
            return changes, ""
        if not wire:
            raise ValueError(
                "a catenary needs towline.submerged_weight_per_length, or mass_per_length "
                "and diameter to derive it from"
            )
        weight = (towline.mass_per_length - displaced) * STANDARD_GRAVITY
        if weight <= 0.0:
            raise ValueError(
                f"the line floats: mass_per_length {towline.mass_per_length:.6g} kg/m is not "
                f"more than the {displaced:.6g} kg/m of water its diameter displaces"
            )
        changes["towline.submerged_weight_per_length"] = weight
        derived.append(
            f"submerged_weight_per_length = {weight:.6g} N/m (from mass_per_length and diameter)"
        )
        return changes, "; ".join(derived)
    # dynamic
    if towline.diameter is None:
        raise ValueError(
            "a dynamic line needs towline.diameter (volume-equivalent wire diameter, for "
            "buoyancy, drag and added mass); it cannot be derived from the other keys"
        )
    displaced = displaced_mass_per_length(towline.diameter, water_density)
    if towline.mass_per_length is None:
        if given_weight <= 0.0:
            raise ValueError(
                "a dynamic line needs towline.mass_per_length, or submerged_weight_per_length "
                "to derive it from"
            )
        mass = given_weight / STANDARD_GRAVITY + displaced
        changes["towline.mass_per_length"] = mass
        derived.append(
            f"mass_per_length = {mass:.6g} kg/m (from submerged_weight_per_length and diameter)"
        )
    elif towline.mass_per_length <= displaced:
        raise ValueError(
            f"the line floats: mass_per_length {towline.mass_per_length:.6g} kg/m is not "
            f"more than the {displaced:.6g} kg/m of water its diameter displaces"
        )
    return changes, "; ".join(derived)


def case_submerged_weight(scenario: Scenario) -> float:
    r"""Submerged weight per length [N/m] of the scenario's line as its model uses it.

    0 for the weightless ``rigid`` and ``elastic`` lines, ``submerged_weight_per_length``
    for a catenary, :math:`(m - \rho\pi d^2/4)\,g` for a dynamic line.
    """
    line = scenario.deck.towline
    if line.kind in ("rigid", "elastic"):
        return 0.0
    if line.kind == "catenary":
        return float(line.submerged_weight_per_length)
    displaced = displaced_mass_per_length(line.diameter, scenario.deck.seabed.water_density)
    return (line.mass_per_length - displaced) * STANDARD_GRAVITY


# --- the measurement window ----------------------------------------------------------------


def default_window(duration: float, heave_period: float) -> float:
    r"""Default measurement window [s]: whole heave periods in the last half of the run.

    :math:`n T` with :math:`n = \max(1, \lfloor D / (2T) \rfloor)` for a run of
    ``duration`` :math:`D` [s] and ``heave_period`` :math:`T` [s].

    Raises
    ------
    ValueError
        If one heave period is longer than the run.
    """
    if heave_period > duration:
        raise ValueError(
            f"the run ({duration:g} s) is shorter than one heave period ({heave_period:g} s): "
            "give a longer duration or a window"
        )
    periods = max(1, math.floor(duration / (2.0 * heave_period) + 1e-9))
    return periods * heave_period


def end_window_metrics(data: xr.Dataset, window: float) -> dict:
    """The tow-force, share-depth and pitch metrics (module docstring) over the window.

    Parameters
    ----------
    data
        A run's results Dataset.
    window
        Length of the measurement window at the end of the run [s].
    """
    time = data["time"].values
    if time.size == 0:
        raise RuntimeError("the run recorded no steps")
    return window_metrics(data, WINDOW_METRICS, time >= time[-1] - window - 1e-9)


# --- one case --------------------------------------------------------------------------------


def run_towline_case(
    point: dict, deck_json: str, deck_source: str, *, window: float, duration: float
) -> dict:
    """Run one towline case and return its metrics (module docstring).

    Parameters
    ----------
    point
        ``{"towline_kind": one of KINDS, "heave_amplitude": A [m]}``.
    deck_json, deck_source
        The base scenario's canonical JSON and deck path (:func:`scenario_provenance`).
    window
        Measurement window at the end of the run [s].
    duration
        Simulated time [s].

    Raises
    ------
    ValueError
        If the deck cannot give the kind's line (:func:`towline_changes`).
    RuntimeError
        If the run does not complete.
    """
    base = base_scenario(deck_json, deck_source)
    deck = base.deck
    changes, derived = towline_changes(
        deck.towline, deck.seabed.water_density, str(point["towline_kind"])
    )
    scenario = base.with_changes(
        {
            **changes,
            "vessel.heave_amplitude": float(point["heave_amplitude"]),
            "solver.duration": float(duration),
        }
    )
    results = completed_run(scenario)
    metrics = end_window_metrics(results.data, window)
    metrics["steady_tow_force"] = float(results.steady.tow_force)
    metrics["submerged_weight_per_length"] = case_submerged_weight(scenario)
    metrics["derived_towline_keys"] = derived
    metrics["termination"] = results.termination
    return metrics


# --- the study -------------------------------------------------------------------------------


def towline_study(
    scenario: Scenario,
    *,
    kinds: Sequence[str] = KINDS,
    heave_amplitudes: Sequence[float] | None = None,
    duration: float | None = None,
    window: float | None = None,
    speed: float | None = None,
    store: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    resume: bool = True,
) -> xr.Dataset:
    """Run the towline study (module docstring) and write its files into ``store``.

    Parameters
    ----------
    scenario
        The base deck; it must be offshore for the dynamic line (``seabed.water_depth``
        > 0), and give the line data of the module docstring for every kind to run.
    kinds
        Towline models to compare, among :data:`KINDS`; the differences from the rigid
        line are added only when ``"rigid"`` is among them.
    heave_amplitudes
        Regular heave amplitudes of the vessel tow point [m], each in [0, 20]; default the
        deck's ``vessel.heave_amplitude`` only. The period is the deck's.
    duration
        Simulated time per run [s]; default the deck's ``solver.duration``.
    window
        Measurement window at the end of each run [s], in (0, duration]; default
        :func:`default_window`.
    speed
        Tow speed for every run [m/s], up to 1; default the deck's.
    store
        Folder of the sweep; default ``<deck output directory>/study_towline``.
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
        Dims ``towline_kind`` and ``heave_amplitude`` [m]; the metrics and their
        differences from the rigid line, ``status``, ``failure_reason``, ``wall_time``;
        attributes of the sweep plus ``window`` [s], ``duration`` [s], ``heave_period``
        [s], ``tow_speed`` [m/s], ``deck_title`` and ``plot_files``.
    """
    unknown = sorted(set(kinds) - set(KINDS))
    if unknown or not kinds:
        raise ValueError(f"kinds must be among {KINDS}, got {list(kinds)}")
    base = scenario if speed is None else scenario.with_changes({"vessel.speed": speed})
    deck = base.deck
    if heave_amplitudes is None:
        heave_amplitudes = (deck.vessel.heave_amplitude,)
    if not heave_amplitudes or any(not 0.0 <= a <= 20.0 for a in heave_amplitudes):
        raise ValueError(f"heave amplitudes must be within 0 to 20 m, got {heave_amplitudes}")
    duration = float(deck.solver.duration if duration is None else duration)
    if not duration > 0.0:
        raise ValueError(f"duration must be > 0 s, got {duration!r}")
    heave_period = float(deck.vessel.heave_period)
    window = default_window(duration, heave_period) if window is None else float(window)
    if not 0.0 < window <= duration:
        raise ValueError(f"window must be within (0, duration = {duration:g} s], got {window!r}")
    settings = {"window": window, "duration": duration}
    case = functools.partial(
        run_towline_case,
        deck_json=base.canonical_json,
        deck_source=str(base.source or ""),
        **settings,
    )
    axes = (
        SweepAxis(
            "towline_kind",
            tuple(kind for kind in KINDS if kind in kinds),
            long_name="towline model: rigid, elastic, catenary (quasi-static) or dynamic",
        ),
        SweepAxis(
            "heave_amplitude",
            tuple(float(a) for a in heave_amplitudes),
            "m",
            "regular heave amplitude of the vessel tow point",
        ),
    )
    run = StudyRun.prepare(
        STUDY, base, settings, OUTPUT_ATTRIBUTES, store, workers, scheduler, progress, resume
    )
    store = run.store
    dataset = run.sweep(case, axes)
    dataset = with_differences_from_rigid(dataset)
    dataset.attrs.update(
        {
            "window": window,
            "duration": duration,
            "heave_period": heave_period,
            "tow_speed": deck.vessel.speed,
            "deck_title": deck.title,
            "plot_files": ", ".join((*PLOT_FILES, CSV_FILE, TABLE_FILE)),
        }
    )
    write_dataset(dataset, store / DATASET_FILENAME)
    write_towline_table(dataset, store)
    write_towline_plots(dataset, store)
    return dataset


def with_differences_from_rigid(dataset: xr.Dataset) -> xr.Dataset:
    """Add ``<q>_difference_from_rigid`` and ``<q>_relative_difference_from_rigid``.

    Per heave amplitude, :math:`q - q_{rigid}` (units of :math:`q`) for
    :data:`COMPARED_METRICS` and :math:`q/q_{rigid} - 1` [1] for :data:`RELATIVE_METRICS`.
    Returned unchanged when the rigid line is not among the kinds.
    """
    if REFERENCE_KIND not in dataset["towline_kind"].values:
        return dataset
    dataset = dataset.copy()
    for name in COMPARED_METRICS:
        if name not in dataset:
            continue  # every case failed
        reference = dataset[name].sel(towline_kind=REFERENCE_KIND, drop=True)
        attrs = OUTPUT_ATTRIBUTES[name]
        dataset[f"{name}_difference_from_rigid"] = (dataset[name] - reference).assign_attrs(
            units=attrs["units"], long_name=f"{attrs['long_name']}, less the rigid line's"
        )
        if name in RELATIVE_METRICS:
            with np.errstate(divide="ignore", invalid="ignore"):
                relative = dataset[name] / reference - 1.0
            dataset[f"{name}_relative_difference_from_rigid"] = relative.assign_attrs(
                units="1", long_name=f"{attrs['long_name']}, over the rigid line's, less 1"
            )
    return dataset


# --- files -----------------------------------------------------------------------------------

#: Columns of ``towline.csv`` after the axes and status: metric variables in this order.
CSV_METRICS = (
    *COMPARED_METRICS,
    "steady_tow_force",
    "submerged_weight_per_length",
    *(f"{name}_relative_difference_from_rigid" for name in RELATIVE_METRICS),
    *(f"{name}_difference_from_rigid" for name in COMPARED_METRICS),
)


def write_towline_table(dataset: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write ``towline.csv`` (every case, SI units) and ``towline.txt`` (the CLI table).

    The CSV has one row per case: ``towline_kind``, ``heave_amplitude`` [m], ``status``,
    ``failure_reason`` (first line), then the metrics of :data:`CSV_METRICS` present in
    the Dataset, headed ``name [units]``, and ``derived_towline_keys``.
    """
    folder = Path(folder)
    names = [name for name in CSV_METRICS if name in dataset]
    extra = [name for name in ("derived_towline_keys",) if name in dataset]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    units = [f"{name} [{dataset[name].attrs.get('units', '')}]" for name in names]
    writer.writerow(
        ["towline_kind", "heave_amplitude [m]", "status", "failure_reason"] + units + extra
    )
    for kind in dataset["towline_kind"].values:
        for amplitude in dataset["heave_amplitude"].values:
            case = dataset.sel(towline_kind=kind, heave_amplitude=amplitude)
            reason = str(case["failure_reason"].values).splitlines()
            row = [str(kind), f"{float(amplitude):g}", str(case["status"].values)]
            row.append(reason[0] if reason else "")
            row += [f"{float(case[name].values):.6g}" for name in names]
            row += [str(case[name].values) for name in extra]
            writer.writerow(row)
    return [
        write_text_atomically(folder / CSV_FILE, buffer.getvalue()),
        write_text_atomically(folder / TABLE_FILE, results_table(dataset, STUDY) + "\n"),
    ]


def write_towline_plots(dataset: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write ``towline.png``: four panels against the towline kind, one series per heave.

    Tow force at the bridle and at the vessel (mean with ±1 standard deviation bars, peak
    as open markers), mean share depth with bars from its smallest to its largest, and
    the pitch range. Failed cases are left out (NaN).
    """
    kinds = [str(kind) for kind in dataset["towline_kind"].values]
    amplitudes = dataset["heave_amplitude"].values
    positions = np.arange(len(kinds), dtype=float)
    figure, axes = plots.new_figure(plots.study_title(dataset, "towline"), rows=2, columns=2)
    width = 0.6 / max(1, len(amplitudes))
    for index, amplitude in enumerate(amplitudes):
        case = dataset.sel(heave_amplitude=amplitude)
        shift = positions + (index - (len(amplitudes) - 1) / 2.0) * width
        label = f"heave {amplitude:g} m"
        color = f"C{index}"
        for panel, end in ((axes[0], "tow_force"), (axes[1], "tow_force_vessel")):
            if f"{end}_mean" not in case:
                continue
            mean = case[f"{end}_mean"].values * plots.KILONEWTONS
            spread = case[f"{end}_std"].values * plots.KILONEWTONS
            peak = case[f"{end}_peak"].values * plots.KILONEWTONS
            panel.errorbar(
                shift,
                mean,
                yerr=spread,
                fmt="o",
                color=color,
                capsize=4,
                label=f"mean ± std, {label}",
            )
            panel.plot(shift, peak, "^", color=color, fillstyle="none", label=f"peak, {label}")
        if "share_depth_mean" in case:
            depth = case["share_depth_mean"].values
            bars = [depth - case["share_depth_minimum"].values]
            bars.append(case["share_depth_maximum"].values - depth)
            axes[2].errorbar(shift, depth, yerr=bars, fmt="s", color=color, capsize=4, label=label)
            axes[3].plot(shift, case["pitch_range"].values, "D", color=color, label=label)
    titles = (
        ("force [kN]", "tow force at the bridle"),
        ("force [kN]", "tow force at the vessel"),
        ("depth [m]", "share depth (bars: smallest to largest)"),
        ("angle [degree]", "pitch range"),
    )
    for panel, (y_label, title) in zip(axes, titles, strict=True):
        panel.set_xticks(positions, kinds)
        plots.finish_axes(panel, "towline model", y_label, title)
    return [plots.save_figure(figure, Path(folder) / PLOT_FILES[0])]
