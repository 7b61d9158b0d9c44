"""The route assessment's figures for the HTML report, from ``route.nc`` alone.

The alignment chart is the PNG's (:mod:`ploughsim.route_assessment.chart`) as one
plotly figure of six panels on a shared KP axis: seabed and DoL reference; ground units
(shaded, named) with the best estimate's strength multiplier and the CPTs' mean cone
resistance qc over the cut (log axis, from the attributes ``cpt_kp`` and
``cpt_mean_qc``); tow force (best, low-high, P10-P90 or the dynamic mode's mean-to-peak
band) against the bollard pull, render tension and rating; DoL (best, low-high, P90)
against the target and the plough's maximum depth (down positive); speed and cumulative
time; flag bands. The plan view is the route in easting and northing coloured by the
best estimate's margin to the target DoL (equal axes).
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
import xarray as xr
from plotly.subplots import make_subplots

from ploughsim.report.figures import COLOURS, TEMPLATE, compact
from ploughsim.route_assessment.chart import cpt_markers

#: Panel rows of the alignment chart, top to bottom, with their y-axis titles.
PANELS = (
    "bed height [m]",
    "strength multiplier [-]",
    "tow force [kN]",
    "DoL [m]",
    "speed [m/h]",
    "flags",
)
UNIT_SHADES = ("#d4e6a5", "#bfe3ec", "#f4cbe0", "#c8e6c9", "#c5cae9", "#ffe0b2")
FLAG_COLOURS = {
    "insufficient_information": "#7f7f7f",
    "speed_limited": "#e67e22",
    "below_target": "#c0392b",
    "ride_out": "#000000",
    "slope": "#7d3c98",
    "tipping": "#8d6e63",
    "no_steady_state": "#e377c2",
    "not_run": "#e377c2",
}


def _line(figure, row, x, y, name, colour, dash=None, width=1.5, secondary=False):
    figure.add_trace(
        go.Scatter(
            x=compact(x),
            y=compact(y),
            name=name,
            mode="lines",
            line={"color": colour, "dash": dash, "width": width},
            legendgroup=str(row),
        ),
        row=row,
        col=1,
        secondary_y=secondary,
    )


def _band(figure, row, x, low, high, colour, name):
    """A filled band between ``low`` and ``high``: one closed polygon per run of
    stations where both are finite, the runs apart (a gap, NaN, between polygons), so
    no fill joins across the stations without a steady state."""
    finite = np.isfinite(low) & np.isfinite(high)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], finite.astype(int), [0]])))
    xs, ys = [], []
    for start, end in edges.reshape(-1, 2):
        part = slice(start, end)
        xs += [x[part], x[part][::-1], [np.nan]]
        ys += [low[part], high[part][::-1], [np.nan]]
    if not xs:
        return
    figure.add_trace(
        go.Scatter(
            x=compact(np.concatenate(xs)),
            y=compact(np.concatenate(ys)),
            name=name,
            mode="none",
            fill="toself",
            fillcolor=_transparent(colour, 0.3),
            legendgroup=str(row),
            hoverinfo="skip",
        ),
        row=row,
        col=1,
    )


def _transparent(colour: str, alpha: float) -> str:
    """``#rrggbb`` as an ``rgba()`` of opacity ``alpha``."""
    red, green, blue = (int(colour[i : i + 2], 16) for i in (1, 3, 5))
    return f"rgba({red},{green},{blue},{alpha})"


def _units(figure, dataset: xr.Dataset, km: np.ndarray) -> None:
    unit = dataset["unit"].values
    for index, name in enumerate(dataset.attrs["unit_names"]):
        here = unit == index
        if not here.any():
            continue
        figure.add_vrect(
            x0=float(km[here][0]),
            x1=float(km[here][-1]),
            fillcolor=UNIT_SHADES[index % len(UNIT_SHADES)],
            opacity=0.5,
            line_width=0,
            layer="below",
            annotation_text=str(name),
            annotation_position="top",
            annotation_font_size=10,
            row=2,
            col=1,
            exclude_empty_subplots=False,  # drawn before the panel's traces
        )
    multiplier = dataset["strength_multiplier"].sel(case="best").values
    _line(figure, 2, km, multiplier, "best-estimate multiplier", "#222")
    kp, qc = cpt_markers(dataset)
    if kp.size:
        figure.add_trace(
            go.Scatter(
                x=compact(kp / 1e3),
                y=compact(qc / 1e6),
                name="CPT mean qc over the cut",
                mode="markers",
                marker={"symbol": "triangle-down", "size": 10, "color": COLOURS[0]},
                legendgroup="2",
            ),
            row=2,
            col=1,
            secondary_y=True,
        )
        # sand and clay cones differ a hundredfold
        figure.update_yaxes(
            type="log", dtick=1, title_text="CPT qc [MPa]", row=2, col=1, secondary_y=True
        )


def _tow_force(figure, dataset: xr.Dataset, km: np.ndarray, label: str) -> None:
    best = dataset.sel(case="best")
    cases = set(dataset["case"].values.tolist())
    force = dataset["tow_force"] / 1e3
    if {"low", "high"} <= cases:
        low, high = force.sel(case="low").values, force.sel(case="high").values
        _band(figure, 3, km, low, high, COLOURS[0], "tow force low-high")
    if "tow_force_peak" in best:
        peak = best["tow_force_peak"].values / 1e3
        _band(figure, 3, km, best["tow_force"].values / 1e3, peak, COLOURS[2], "mean-peak")
    if "tow_force_percentiles" in dataset:
        band = dataset["tow_force_percentiles"] / 1e3
        low, high = band.sel(percentile=10.0).values, band.sel(percentile=90.0).values
        _band(figure, 3, km, low, high, COLOURS[6], "tow force P10-P90")
    _line(figure, 3, km, best["tow_force"].values / 1e3, f"tow force {label}", COLOURS[0])
    for name, dash in (
        ("bollard_pull", None),
        ("render_tension", "dash"),
        ("rated_tow_force", "dot"),
    ):
        value = float(dataset.attrs.get(name, np.nan))
        if np.isfinite(value):
            level = np.full(2, value / 1e3)
            _line(figure, 3, km[[0, -1]], level, name.replace("_", " "), "#222", dash, 1.0)


def _depth(figure, dataset: xr.Dataset, km: np.ndarray, label: str) -> None:
    best = dataset.sel(case="best")
    cases = set(dataset["case"].values.tolist())
    dol = dataset["depth_of_lowering"]
    if {"low", "high"} <= cases:
        low, high = dol.sel(case="low").values, dol.sel(case="high").values
        _band(figure, 4, km, low, high, COLOURS[3], "DoL low-high")
    if "depth_of_lowering_percentiles" in dataset:
        p90 = dataset["depth_of_lowering_percentiles"].sel(percentile=10.0).values
        _line(figure, 4, km, p90, "DoL P90 (exceeded in 90 %)", COLOURS[6], width=1.0)
    _line(figure, 4, km, best["depth_of_lowering"].values, f"DoL {label}", COLOURS[3])
    _line(figure, 4, km, dataset["target_depth_of_lowering"].values, "target DoL", "#222")
    maximum = np.full(2, float(dataset.attrs["maximum_share_depth"]))
    _line(figure, 4, km[[0, -1]], maximum, "plough maximum depth", "#222", "dot", 1.0)
    figure.update_yaxes(autorange="reversed", row=4, col=1)  # depth down


def _flags(figure, dataset: xr.Dataset, km: np.ndarray) -> None:
    best = dataset.sel(case="best")
    names = [name for name in best.data_vars if name.startswith("flag_")]
    for row, name in enumerate(names):
        raised = best[name].values > 0
        flag = name.removeprefix("flag_")
        # a raised station as a bar of the station's width at the flag's row
        figure.add_trace(
            go.Scatter(
                x=compact(np.where(raised, km, np.nan)),
                y=compact(np.full(km.shape, row)),
                name=flag.replace("_", " "),
                mode="markers",
                marker={"symbol": "square", "size": 7, "color": FLAG_COLOURS.get(flag, "#7f7f7f")},
                legendgroup="6",
                showlegend=False,
            ),
            row=6,
            col=1,
        )
    figure.update_yaxes(
        tickvals=list(range(len(names))),
        ticktext=[n.removeprefix("flag_").replace("_", " ") for n in names],
        range=[-0.7, len(names) - 0.3],
        row=6,
        col=1,
    )


def alignment_figure(dataset: xr.Dataset) -> go.Figure:
    """The alignment chart: six panels on one KP axis [km] (see the module docstring)."""
    km = dataset["kp"].values / 1e3
    best = dataset.sel(case="best")
    label = "best, station mean" if dataset.attrs.get("mode") == "dynamic" else "best"
    figure = make_subplots(
        rows=len(PANELS),
        cols=1,
        shared_xaxes=True,
        vertical_spacing=0.025,
        row_heights=[1.0, 0.8, 1.2, 1.2, 0.9, 0.8],
        specs=[[{"secondary_y": row in (2, 5)}] for row in range(1, len(PANELS) + 1)],
    )
    _line(figure, 1, km, dataset["seabed_height"].values, "seabed", "#8d6e63")
    reference = f"DoL reference ({dataset.attrs.get('dol_reference', '')})"
    _line(figure, 1, km, dataset["reference_level"].values, reference, "#222", "dash", 1.0)
    _units(figure, dataset, km)
    _tow_force(figure, dataset, km, label)
    _depth(figure, dataset, km, label)
    _line(figure, 5, km, best["speed"].values * 3600.0, "speed", COLOURS[1])
    hours = best["cumulative_time"].values / 3600.0
    _line(figure, 5, km, hours, "cumulative time", "#222", width=1.0, secondary=True)
    figure.update_yaxes(
        title_text="cumulative time [h]", rangemode="tozero", row=5, col=1, secondary_y=True
    )
    _flags(figure, dataset, km)
    for row, title in enumerate(PANELS, start=1):
        figure.update_yaxes(title_text=title, row=row, col=1, secondary_y=False)
    figure.update_yaxes(rangemode="tozero", row=5, col=1, secondary_y=False)
    figure.update_xaxes(title_text="KP [km]", row=len(PANELS), col=1)
    figure.update_layout(
        template=TEMPLATE,
        height=1500,
        legend={"orientation": "v", "x": 1.08, "y": 1.0, "yanchor": "top"},
        margin={"l": 150, "r": 220},
    )
    return figure


def plan_figure(dataset: xr.Dataset) -> go.Figure:
    """The route in plan, each station coloured by the best estimate's margin to the
    target DoL [m] (red short, green deeper; symmetric about zero), KP labels each km."""
    margin = dataset["margin"].sel(case="best").values
    easting, northing = dataset["easting"].values, dataset["northing"].values
    kp = dataset["kp"].values
    finite = np.abs(margin[np.isfinite(margin)])
    limit = max(float(finite.max()) if finite.size else 0.0, 0.05)
    figure = go.Figure(
        go.Scatter(
            x=compact(easting),
            y=compact(northing),
            mode="markers",
            name="station",
            marker={
                "color": compact(margin),
                "colorscale": "RdYlGn",
                "cmin": -limit,
                "cmax": limit,
                "size": 5,
                "colorbar": {"title": {"text": "margin to target DoL [m]"}},
            },
            customdata=compact(kp),
            hovertemplate="KP %{customdata:.0f} m<br>margin %{marker.color:.3f} m<extra></extra>",
        )
    )
    marks = [int(np.argmin(np.abs(kp - k))) for k in np.arange(kp[0], kp[-1] + 1.0, 1000.0)]
    figure.add_trace(
        go.Scatter(
            x=compact(easting[marks]),
            y=compact(northing[marks]),
            mode="text",
            text=[f"KP {kp[i] / 1e3:.0f}" for i in marks],
            textposition="top right",
            name="KP",
            showlegend=False,
        )
    )
    # survey coordinates in whole metres, not powers of ten
    figure.update_xaxes(title_text="easting [m]", tickformat="d", exponentformat="none")
    figure.update_yaxes(
        title_text="northing [m]",
        scaleanchor="x",
        scaleratio=1.0,
        tickformat="d",
        exponentformat="none",
    )
    figure.update_layout(template=TEMPLATE, height=650, showlegend=False, margin={"l": 100})
    return figure
