"""PNG figures of a simulation results Dataset.

Each ``plot_*`` function takes the results Dataset and returns a `matplotlib.figure.Figure`.
Figures are built with the object-oriented API on an Agg canvas, never through pyplot, so
that plotting neither selects a global backend nor registers figures in pyplot's state.
A panel whose variables are absent shows a "not available" note instead of data, NaN
samples (for example the truncated tail of a diverged run) leave gaps in the lines, and a
variable whose units cannot be converted to the plotted unit is skipped with a warning.
Tick labels are plain numbers in the axis unit (no offset, no scale factor) and a channel
that is constant to within rounding is drawn as constant (:func:`readable_axes`).
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import ScalarFormatter

from ploughsim.output.axis_span import axis_span
from ploughsim.output.plan_view import PLOUGH_COLOUR, ROUTE_COLOUR, VESSEL_COLOUR, plan_tracks
from ploughsim.recording.variables import attribute

PLOT_DPI = 120
KILONEWTONS_PER_TONNE_FORCE = 9.80665

# Accepted units per quantity with their scale to the quantity's base unit, so that values
# are plotted in the intended unit even if a producer writes kN or rad instead of the
# documented N or degree. A missing units attribute means the output table's unit
# (:mod:`ploughsim.recording.variables`), else the unit plotted.
_QUANTITY_UNITS = {
    "force": {"N": 1.0, "kN": 1e3, "MN": 1e6},
    "energy": {"J": 1.0, "kJ": 1e3, "MJ": 1e6},
    "angle": {"degree": 1.0, "deg": 1.0, "rad": 180.0 / math.pi},
    "length": {"m": 1.0},
    "time": {"s": 1.0},
    "dimensionless": {"1": 1.0, "-": 1.0},
}
_UNIT_SCALES = {
    unit: (quantity, scale)
    for quantity, units in _QUANTITY_UNITS.items()
    for unit, scale in units.items()
}
# Above this many points matplotlib's "best" legend placement gets slow.
_BEST_LEGEND_POINT_LIMIT = 20_000

Series = list[tuple[str, np.ndarray, np.ndarray]]


def _in_unit(variable: xr.DataArray, unit: str) -> np.ndarray:
    """Return the values converted to ``unit``; raise ValueError if the units do not fit."""
    source = attribute(variable, "units", unit)
    if source == unit:
        return np.asarray(variable.values, dtype=float)
    if source not in _UNIT_SCALES or _UNIT_SCALES[source][0] != _UNIT_SCALES[unit][0]:
        raise ValueError(f"cannot plot {variable.name!r} in {unit}: its units are {source!r}")
    return np.asarray(variable.values, dtype=float) * (
        _UNIT_SCALES[source][1] / _UNIT_SCALES[unit][1]
    )


def _route_axis(dataset: xr.Dataset) -> tuple[np.ndarray, str]:
    """Return the x values for time histories: distance travelled, else time."""
    if "distance" in dataset.variables and dataset["distance"].dims == ("time",):
        distance = _in_unit(dataset["distance"], "m")
        if np.isfinite(distance).any():
            return distance, "distance along route [m]"
    if "time" in dataset.variables:
        return _in_unit(dataset["time"], "s"), "time [s]"
    return np.arange(dataset.sizes.get("time", 0), dtype=float), "time step [-]"


def _series(
    dataset: xr.Dataset,
    name: str,
    unit: str,
    x_values: np.ndarray,
    along: str = "time",
    label: str | None = None,
) -> Series:
    """Return one (label, x, y) line per label of the variable's non-``along`` dimension.

    ``label`` names a one-dimensional line (default: the ``long_name``); for a variable with
    a second dimension it prefixes each coordinate label, and an empty string leaves just
    the coordinate labels.
    """
    if name not in dataset.data_vars:
        return []
    variable = dataset[name]
    other_dimensions = [dimension for dimension in variable.dims if dimension != along]
    if along not in variable.dims or len(other_dimensions) > 1:
        return []  # not a history along ``along``: nothing sensible to draw
    try:
        values = _in_unit(variable.transpose(along, *other_dimensions), unit)
    except ValueError as error:
        # A figure is not worth losing a run's results over: skip the variable, loudly.
        warnings.warn(f"not plotting: {error}", stacklevel=3)
        return []
    base = str(variable.attrs.get("long_name", name)) if label is None else label
    if not other_dimensions:
        return [(base or name, x_values, values)]
    labels = variable[other_dimensions[0]].values
    return [
        (f"{base} ({coordinate})" if base else str(coordinate), x_values, values[:, index])
        for index, coordinate in enumerate(labels)
    ]


def plain_ticks(axes: Axes) -> None:
    """Tick labels as plain numbers in the axis unit, on both axes of ``axes``.

    Matplotlib's default formatter writes an offset ("1e-6 + 8e-1") or a scale factor
    when the span is small against the values, which reads as a different quantity. An
    axis labelled otherwise (named categories, dates) keeps its own formatter.
    """
    for axis in (axes.xaxis, axes.yaxis):
        if type(axis.get_major_formatter()) is not ScalarFormatter:
            continue
        formatter = ScalarFormatter(useOffset=False)
        formatter.set_scientific(False)
        axis.set_major_formatter(formatter)


def readable_axes(axes: Axes, unit: str) -> None:
    """Plain tick labels, and the minimum span of :mod:`ploughsim.output.axis_span`.

    Parameters
    ----------
    axes
        Axes whose lines are all drawn; their y values decide the span.
    unit
        Unit of the vertical axis as drawn (``"kN"``, ``"degree"``, ``"m"``, ...).
    """
    plain_ticks(axes)
    span = axis_span([line.get_ydata() for line in axes.get_lines()], unit)
    if span.lower is None:
        return
    axes.set_ylim(span.lower, span.upper)
    axes.text(
        0.01, 0.04, span.constant, transform=axes.transAxes, color="dimgrey", fontsize="small"
    )


def _draw_panel(
    axes: Axes, series: Series, x_label: str, y_label: str, title: str, unit: str
) -> bool:
    """Draw lines with labels, legend and grid; return False if there was nothing to draw."""
    if len(axes.figure.axes) > 1:  # a lone panel would only repeat the figure title
        axes.set_title(title)
    if not series:
        note = f"{title}: not available"
        axes.text(0.5, 0.5, note, ha="center", va="center", transform=axes.transAxes, color="grey")
        axes.set_xticks([])
        axes.set_yticks([])
        return False
    for label, x_values, y_values in series:
        axes.plot(x_values, y_values, label=label, linewidth=1.2)
    points = sum(len(x_values) for _, x_values, _ in series)
    axes.legend(
        loc="best" if points <= _BEST_LEGEND_POINT_LIMIT else "upper right", fontsize="small"
    )
    axes.set_xlabel(x_label)
    axes.set_ylabel(y_label)
    axes.grid(True, alpha=0.4)
    readable_axes(axes, unit)
    return True


def _new_figure(dataset: xr.Dataset, title: str, rows: int) -> tuple[Figure, list[Axes]]:
    figure = Figure(figsize=(10.0, 1.0 + 2.8 * rows), layout="constrained")
    FigureCanvasAgg(figure)  # attach an Agg canvas to this figure only
    # Axes are not shared: an unavailable panel clears its ticks, which would clear them on
    # every sharing panel too; panels over the same data autoscale alike anyway.
    axes = figure.subplots(rows, 1, squeeze=False)[:, 0].tolist()
    termination = dataset.attrs.get("termination")
    if isinstance(termination, str) and termination and termination != "completed":
        title = f"{title}\n(run terminated: {termination})"  # warn that the data is truncated
    figure.suptitle(title)
    return figure, axes


# A panel: title, y-axis label, plotting unit, and (variable name, line label) pairs, where
# the label has the meaning of `_series`'s ``label``.
Panel = tuple[str, str, str, list[tuple[str, str | None]]]


def _panel_figure(
    dataset: xr.Dataset,
    title: str,
    panels: list[Panel],
    route: tuple[np.ndarray, str] | None = None,
) -> tuple[Figure, list[bool]]:
    """Draw stacked panels of time histories; return the figure and which panels have data."""
    x_values, x_label = route if route is not None else _route_axis(dataset)
    figure, axes_list = _new_figure(dataset, title, rows=len(panels))
    drawn = []
    for axes, (panel_title, y_label, unit, variables) in zip(axes_list, panels, strict=True):
        series = [
            line
            for name, label in variables
            for line in _series(dataset, name, unit, x_values, label=label)
        ]
        drawn.append(_draw_panel(axes, series, x_label, y_label, panel_title, unit))
    return figure, drawn


def plot_tow_force(dataset: xr.Dataset) -> Figure:
    """Tow force at the bridle and at the vessel vs distance, in kN and tonnes-force.

    Parameters
    ----------
    dataset
        Results Dataset (uses ``tow_force`` and ``tow_force_vessel``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    lines = [("tow_force", "at plough bridle"), ("tow_force_vessel", "at vessel")]
    figure, drawn = _panel_figure(
        dataset, "Tow force", [("Tow force", "tow force [kN]", "kN", lines)]
    )
    if drawn[0]:
        secondary = figure.axes[0].secondary_yaxis(
            "right",
            functions=(
                lambda kilonewtons: kilonewtons / KILONEWTONS_PER_TONNE_FORCE,
                lambda tonnes_force: tonnes_force * KILONEWTONS_PER_TONNE_FORCE,
            ),
        )
        secondary.set_ylabel("tow force [tf]")
        plain_ticks(secondary)
    return figure


def plot_trench_depth(dataset: xr.Dataset) -> Figure:
    """Share depth vs distance and the cut trench depth profile vs trench distance.

    Depth axes point downwards so that deeper cuts appear lower.

    Parameters
    ----------
    dataset
        Results Dataset (uses ``share_depth``, ``trench_depth`` and ``trench_distance``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    x_values, x_label = _route_axis(dataset)
    figure, (share_axes, trench_axes) = _new_figure(dataset, "Share and trench depth", rows=2)
    share = _series(dataset, "share_depth", "m", x_values, label="share depth")
    if _draw_panel(share_axes, share, x_label, "depth [m]", "Share depth", "m"):
        share_axes.invert_yaxis()
    trench: Series = []
    if "trench_distance" in dataset.variables:
        stations = _in_unit(dataset["trench_distance"], "m")
        trench = _series(dataset, "trench_depth", "m", stations, "trench_station", "cut trench")
    x_label = "trench distance along route [m]"
    if _draw_panel(trench_axes, trench, x_label, "depth [m]", "Cut trench depth profile", "m"):
        trench_axes.invert_yaxis()
    return figure


def plot_attitude(dataset: xr.Dataset) -> Figure:
    """Pitch, roll and yaw of the plough body vs distance, on three stacked axes.

    Parameters
    ----------
    dataset
        Results Dataset (uses ``pitch``, ``roll`` and ``yaw``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    panels: list[Panel] = [
        (name.capitalize(), f"{name} [degree]", "degree", [(name, name)])
        for name in ("pitch", "roll", "yaw")
    ]
    return _panel_figure(dataset, "Plough attitude", panels)[0]


def plot_skid_arm_joint_forces(dataset: xr.Dataset) -> Figure:
    """Body-frame x, y and z components of the skid-arm joint force of each skid, in kN.

    Parameters
    ----------
    dataset
        Results Dataset (uses ``skid_arm_joint_force(time, skid, component)``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    name = "skid_arm_joint_force"
    skids = [str(skid) for skid in dataset["skid"].values] if "skid" in dataset.coords else []
    force = dataset.get(name)
    # One single-skid variable per panel, so that each panel is an ordinary (time, component)
    # history; the split keeps the units attribute.
    per_skid = xr.Dataset(attrs=dataset.attrs)
    if force is not None and "skid" in force.dims:
        per_skid = per_skid.assign(
            {skid: force.isel(skid=i, drop=True) for i, skid in enumerate(skids)}
        )
    panels: list[Panel] = [
        (f"{skid} skid-arm joint", "force [kN]", "kN", [(skid, "")]) for skid in skids or ["skid"]
    ]
    title = "Skid-arm joint forces (body frame)"
    return _panel_figure(per_skid, title, panels, route=_route_axis(dataset))[0]


def plot_cylinder_forces(dataset: xr.Dataset) -> Figure:
    """Depth-cylinder and steering-cylinder forces (kN) and depth-cylinder length (m).

    Parameters
    ----------
    dataset
        Results Dataset (uses ``depth_cylinder_force``, ``steering_cylinder_force`` and
        ``depth_cylinder_length``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    panels: list[Panel] = [
        ("Depth-cylinder force", "force [kN]", "kN", [("depth_cylinder_force", "")]),
        ("Steering-cylinder force", "force [kN]", "kN", [("steering_cylinder_force", "")]),
        ("Depth-cylinder length", "length [m]", "m", [("depth_cylinder_length", "")]),
    ]
    return _panel_figure(dataset, "Hydraulic cylinders", panels)[0]


def plot_soil_forces(dataset: xr.Dataset) -> Figure:
    """Soil force terms (friction, static, rate, total) vs distance, in kN.

    Parameters
    ----------
    dataset
        Results Dataset (uses ``soil_force_friction``, ``soil_force_static``,
        ``soil_force_rate`` and ``soil_force_total``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    terms = [(f"soil_force_{term}", term) for term in ("friction", "static", "rate", "total")]
    panels: list[Panel] = [("Soil force terms", "soil force [kN]", "kN", terms)]
    return _panel_figure(dataset, "Soil forces", panels)[0]


def plot_energy(dataset: xr.Dataset) -> Figure:
    """Energy audit terms vs time in MJ, and the relative energy balance error.

    Parameters
    ----------
    dataset
        Results Dataset (uses every ``energy_*`` variable).

    Returns
    -------
    matplotlib.figure.Figure
    """
    # Every energy_* variable, in Dataset order, so that new audit terms show up unaided.
    names = [str(name) for name in dataset.data_vars if str(name).startswith("energy_")]
    terms = [(name, name.removeprefix("energy_")) for name in names]
    error = ("energy_balance_error", "balance error")
    panels: list[Panel] = [
        ("Energy terms", "energy [MJ]", "MJ", [term for term in terms if term[0] != error[0]]),
        ("Energy balance error", "relative error [-]", "1", [error]),
    ]
    route = (_in_unit(dataset["time"], "s"), "time [s]") if "time" in dataset.variables else None
    return _panel_figure(dataset, "Energy audit", panels, route=route)[0]


def plot_plan_view(dataset: xr.Dataset) -> Figure:
    """Plan view (equal axes) of the route, plough and vessel tracks, and their offsets.

    The tracks and offsets are those of :func:`ploughsim.output.plan_view.plan_tracks`.

    Parameters
    ----------
    dataset
        Results Dataset (uses ``position``, ``vessel_position`` and the route of the
        deck in ``attrs["deck"]``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure, (plan_axes, offset_axes) = _new_figure(dataset, "Plan view", rows=2)
    plan_axes.set_title("Plan (to scale)")
    offset_axes.set_title("Offset from the route (port positive, magnified across)")
    tracks = plan_tracks(dataset)
    if tracks is None:
        for axes in (plan_axes, offset_axes):
            _draw_panel(axes, [], "", "", "Plan view", "m")
        return figure
    lines = [("plough (share tip)", PLOUGH_COLOUR, tracks.plough, tracks.plough_offset,
              tracks.plough_station)]  # fmt: skip
    if tracks.vessel is not None:
        lines.append(("vessel tow point", VESSEL_COLOUR, tracks.vessel, tracks.vessel_offset,
                      tracks.vessel_station))  # fmt: skip
    plan_axes.plot(*tracks.route.T, "--", color=ROUTE_COLOUR, label="route", linewidth=1.2)
    offset_axes.axhline(0.0, linestyle="--", color=ROUTE_COLOUR, label="route", linewidth=1.2)
    for label, colour, track, offset, station in lines:
        plan_axes.plot(*track.T, color=colour, label=label, linewidth=1.2)
        offset_axes.plot(station, offset, color=colour, label=label, linewidth=1.2)
    # Equal axes by widening the data limits, so the panel keeps the figure's width.
    plan_axes.set_aspect("equal", adjustable="datalim")
    plan_axes.set_xlabel("x [m]")
    plan_axes.set_ylabel("y, port positive [m]")
    offset_axes.set_xlabel("station along the route [m]")
    offset_axes.set_ylabel("offset [m]")
    for axes in (plan_axes, offset_axes):
        axes.grid(True, alpha=0.4)
        axes.legend(loc="upper left", fontsize="small")
    plain_ticks(plan_axes)
    readable_axes(offset_axes, "m")
    return figure


# File stem -> figure function; save_all writes one PNG per entry, in this order.
FIGURES: dict[str, Callable[[xr.Dataset], Figure]] = {
    "tow_force": plot_tow_force,
    "trench_depth": plot_trench_depth,
    "attitude": plot_attitude,
    "skid_arm_joint_forces": plot_skid_arm_joint_forces,
    "cylinder_forces": plot_cylinder_forces,
    "soil_forces": plot_soil_forces,
    "plan_view": plot_plan_view,
    "energy": plot_energy,
}


#: Most points per line in a PNG figure: about eight per pixel of its 1200-pixel width.
PLOT_POINTS = 10_000


def thinned(dataset: xr.Dataset, points: int = PLOT_POINTS) -> xr.Dataset:
    """Every k-th row along ``time`` and ``trench_station``, so that no line has more
    than ``points`` points.

    A long run's lines would otherwise cost matplotlib hundreds of MB (a 10 h run has
    360 000 rows and 3.6 million trench stations); at a few tens of points per pixel the
    figures look the same. results.nc keeps every row.
    """
    picks = {}
    for dimension in ("time", "trench_station"):
        size = dataset.sizes.get(dimension, 0)
        if size > points:
            # a strided slice: read from the file as such, not row by row
            picks[dimension] = slice(None, None, math.ceil(size / points))
    return dataset.isel(picks) if picks else dataset


def save_all(dataset: xr.Dataset, out_dir: str | os.PathLike[str]) -> list[Path]:
    """Save every figure of `FIGURES` as ``<name>.png`` in a directory, each line thinned
    to at most `PLOT_POINTS` points (see `thinned`).

    Parameters
    ----------
    dataset
        Results Dataset.
    out_dir
        Directory for the PNG files; created if missing. Existing files are overwritten.

    Returns
    -------
    list[pathlib.Path]
        The written PNG files, in `FIGURES` order.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    dataset = thinned(dataset)
    saved = []
    for stem, make_figure in FIGURES.items():
        figure = make_figure(dataset)
        path = out_dir / f"{stem}.png"
        try:
            figure.savefig(path, dpi=PLOT_DPI)
        finally:
            figure.clear()  # free the artists now; the figure is not held by pyplot
        saved.append(path)
    return saved
