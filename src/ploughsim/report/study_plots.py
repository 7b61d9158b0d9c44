"""Plots and tables of a study: outputs over the swept dimensions, failed cases marked.

A study Dataset (:func:`ploughsim.studies.sweep.run_sweep`) has one dimension per swept
axis, one variable per output (NaN where a case failed) and per case ``status``,
``failure_reason`` and ``wall_time``. One swept dimension gives a line per output against
it; two give a heatmap (first dimension across, second up, values written in the cells);
more give one heatmap over the first two for each combination of the others, up to
:data:`MAXIMUM_SLICES`. A failed case is a red cross at its point, its reason on hover,
and a highlighted row of the cases table. Scalars such as the sandwave study's flat-bed
reference (``flat_<output>``) are drawn as a dashed line on the plot of their output.
An output that is the same in every case is drawn over the minimum span of
:mod:`ploughsim.output.axis_span` (a line's axis, a heatmap's colour scale) and says so.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import plotly.graph_objects as go
import xarray as xr

from ploughsim.output.axis_span import axis_span
from ploughsim.output.sweep_layout import CASE_VARIABLES
from ploughsim.report.figures import TEMPLATE, constant_axis
from ploughsim.report.labels import display_unit, format_number
from ploughsim.report.loading import json_attribute

MAXIMUM_SLICES = 6
FAILED_COLOUR = "#c0392b"


@dataclass(frozen=True)
class StudyPlot:
    """One figure of the study."""

    identifier: str
    title: str
    figure: go.Figure


@dataclass(frozen=True)
class Case:
    """One case of the study for the cases table."""

    point: dict[str, str]
    status: str
    reason: str
    wall_time: float


def swept_dimensions(dataset: xr.Dataset) -> list[str]:
    """The swept dimensions, in the order of the sweep's axes."""
    axes = json_attribute(dataset, "sweep_axes", [])
    names = [axis["name"] for axis in axes if isinstance(axis, dict) and "name" in axis]
    names = [name for name in names if name in dataset["status"].dims]
    return names or list(dataset["status"].dims)


def output_names(dataset: xr.Dataset, dims: list[str]) -> list[str]:
    """Numeric outputs defined over exactly the swept dimensions."""
    return [
        str(name)
        for name, variable in dataset.data_vars.items()
        if name not in CASE_VARIABLES
        and set(variable.dims) == set(dims)
        and np.issubdtype(variable.dtype, np.number)
    ]


def _coordinate_label(dataset: xr.Dataset, dim: str) -> str:
    coordinate = dataset[dim]
    unit, _ = display_unit(str(coordinate.attrs.get("units", "")))
    return f"{dim.replace('_', ' ')} [{unit}]"


def _coordinate_text(value) -> str:
    return (
        format_number(float(value), 6) if isinstance(value, int | float | np.number) else str(value)
    )


#: Longest failure reason shown in a table cell or on hover.
REASON_LENGTH = 240


def first_line(reason: str) -> str:
    """A failure reason without its traceback tail, on one line, shortened."""
    message = str(reason).split("\ntraceback tail:")[0]
    text = " ".join(line.strip() for line in message.splitlines() if line.strip())
    return text if len(text) <= REASON_LENGTH else text[: REASON_LENGTH - 3] + "..."


def cases(dataset: xr.Dataset) -> list[Case]:
    """Every case, flat in the order of the sweep (last dimension fastest)."""
    dims = swept_dimensions(dataset)
    status = dataset["status"].transpose(*dims)
    reason = dataset["failure_reason"].transpose(*dims) if "failure_reason" in dataset else None
    wall = dataset["wall_time"].transpose(*dims) if "wall_time" in dataset else None
    listed = []
    for index in itertools.product(*(range(dataset.sizes[dim]) for dim in dims)):
        selection = dict(zip(dims, index, strict=True))
        point = {dim: _coordinate_text(dataset[dim].values[i]) for dim, i in selection.items()}
        listed.append(
            Case(
                point,
                str(status.isel(selection).values),
                "" if reason is None else str(reason.isel(selection).values),
                math.nan if wall is None else float(wall.isel(selection).values),
            )
        )
    return listed


def _output_label(variable: xr.DataArray) -> tuple[str, str, float]:
    """Axis label, display unit and the factor to it."""
    unit, factor = display_unit(str(variable.attrs.get("units", "")))
    name = str(variable.attrs.get("long_name", variable.name))
    return f"{name} [{unit}]", unit, factor


def _line_figure(
    dataset: xr.Dataset, name: str, dim: str, failed: np.ndarray, reasons
) -> go.Figure:
    variable = dataset[name]
    label, unit, factor = _output_label(variable)
    x = dataset[dim].values
    y = np.asarray(variable.transpose(dim).values, float) * factor
    figure = go.Figure(go.Scatter(x=x, y=y, mode="lines+markers", name=name))
    if failed.any():
        finite = y[np.isfinite(y)]
        level = float(finite.min()) if finite.size else 0.0
        figure.add_trace(
            go.Scatter(
                x=x[failed],
                y=np.full(int(failed.sum()), level),
                mode="markers",
                name="failed case",
                marker={"symbol": "x", "size": 14, "color": FAILED_COLOUR},
                text=[first_line(r) for r in np.asarray(reasons)[failed]],
                hovertemplate="failed: %{text}<extra></extra>",
            )
        )
    drawn = [y]
    reference = f"flat_{name}"
    if reference in dataset and dataset[reference].ndim == 0:
        value = float(dataset[reference].values) * factor
        if math.isfinite(value):
            drawn.append(np.array([value]))
            figure.add_hline(
                y=value,
                line_dash="dash",
                line_color="#555",
                annotation_text="flat bed",
                annotation_position="top left",
            )
    figure.update_layout(
        template=TEMPLATE,
        height=340,
        xaxis_title=_coordinate_label(dataset, dim),
        yaxis_title=label,
        hovermode="closest",
    )
    constant_axis(figure, drawn, unit)
    return figure


def _heatmap_figure(
    dataset: xr.DataArray, name: str, dims: list[str], selection: dict, failed: np.ndarray, reasons
) -> go.Figure:
    across, up = dims[0], dims[1]
    variable = dataset[name].isel(selection) if selection else dataset[name]
    label, unit, factor = _output_label(dataset[name])
    values = np.asarray(variable.transpose(up, across).values, float) * factor
    # An output the same in every case gets one colour, not the full scale over its noise.
    span = axis_span([values], unit)
    x = [_coordinate_text(v) for v in dataset[across].values]
    y = [_coordinate_text(v) for v in dataset[up].values]
    text = [[format_number(v, 4) if math.isfinite(v) else "" for v in row] for row in values]
    figure = go.Figure(
        go.Heatmap(
            x=x,
            y=y,
            z=values,
            text=text,
            texttemplate="%{text}",
            colorscale="Viridis",
            zmin=span.lower,
            zmax=span.upper,
            colorbar={
                "title": {
                    "text": f"{label}<br>{span.constant}" if span.constant else label,
                    "side": "right",
                },
                "exponentformat": "power",
            },
            hoverongaps=False,
            name=name,
        )
    )
    failed_up = failed.T  # failed is (across, up)
    if failed_up.any():
        rows, columns = np.nonzero(failed_up)
        figure.add_trace(
            go.Scatter(
                x=[x[c] for c in columns],
                y=[y[r] for r in rows],
                mode="markers",
                name="failed case",
                marker={"symbol": "x", "size": 18, "color": FAILED_COLOUR, "line": {"width": 2}},
                text=[
                    first_line(np.asarray(reasons).T[r, c])
                    for r, c in zip(rows, columns, strict=True)
                ],
                hovertemplate="failed: %{text}<extra></extra>",
            )
        )
    figure.update_layout(
        template=TEMPLATE,
        height=360,
        hovermode="closest",
        xaxis={"title": {"text": _coordinate_label(dataset, across)}, "type": "category"},
        yaxis={"title": {"text": _coordinate_label(dataset, up)}, "type": "category"},
    )
    return figure


def study_plots(dataset: xr.Dataset) -> list[StudyPlot]:
    """One figure per output (and per slice of the extra dimensions, module docstring)."""
    dims = swept_dimensions(dataset)
    status = dataset["status"]
    reasons_all = (
        dataset["failure_reason"] if "failure_reason" in dataset else xr.full_like(status, "")
    )
    plots = []
    for name in output_names(dataset, dims):
        title = str(dataset[name].attrs.get("long_name", name))
        if len(dims) == 1:
            failed = np.asarray(status.values == "failed")
            figure = _line_figure(dataset, name, dims[0], failed, reasons_all.values)
            plots.append(StudyPlot(f"study-{name}", title, figure))
            continue
        extra = dims[2:]
        combinations = list(itertools.product(*(range(dataset.sizes[d]) for d in extra)))
        for combination in combinations[:MAXIMUM_SLICES]:
            selection = dict(zip(extra, combination, strict=True))
            sliced_status = status.isel(selection).transpose(dims[0], dims[1]).values
            sliced_reasons = reasons_all.isel(selection).transpose(dims[0], dims[1]).values
            failed = np.asarray(sliced_status == "failed")
            figure = _heatmap_figure(dataset, name, dims[:2], selection, failed, sliced_reasons)
            suffix = ", ".join(
                f"{d} = {_coordinate_text(dataset[d].values[i])}" for d, i in selection.items()
            )
            identifier = f"study-{name}" + "".join(f"-{i}" for i in combination)
            plots.append(
                StudyPlot(identifier, f"{title}{' (' + suffix + ')' if suffix else ''}", figure)
            )
    return plots


def reference_values(dataset: xr.Dataset) -> list[tuple[str, str, str]]:
    """Scalar results of the study (e.g. the flat-bed reference): name, value, unit."""
    rows = []
    for name, variable in dataset.data_vars.items():
        if variable.ndim != 0:
            continue
        unit, factor = display_unit(str(variable.attrs.get("units", "")))
        value = variable.values.item()
        shown = (
            format_number(float(value) * factor) if isinstance(value, int | float) else str(value)
        )
        rows.append((str(variable.attrs.get("long_name", name)), shown, unit))
    return rows
