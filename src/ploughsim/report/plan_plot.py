"""The report's plan view: the plough's track against its route and the vessel's track.

The tracks and their offsets from the route are those of the PNG figure
(:func:`ploughsim.output.plan_view.plan_tracks`); here the plan is drawn with equal axes
(``scaleanchor``) above the offsets against the station along the route, which magnify
what the plan to scale cannot show.
"""

from __future__ import annotations

import plotly.graph_objects as go
import xarray as xr
from plotly.subplots import make_subplots

from ploughsim.output.plan_view import PLOUGH_COLOUR, ROUTE_COLOUR, VESSEL_COLOUR, plan_tracks
from ploughsim.report.decimate import PLOT_SAMPLES
from ploughsim.report.figures import TEMPLATE, compact

#: Names of the three tracks, as the browser tests look them up.
ROUTE, PLOUGH, VESSEL = "route", "plough (share tip)", "vessel tow point"


def plan_view_figure(dataset: xr.Dataset) -> go.Figure | None:
    """Plan (equal axes) and offsets from the route; None without a recorded position."""
    tracks = plan_tracks(dataset, PLOT_SAMPLES)
    if tracks is None:
        return None
    figure = make_subplots(
        rows=2,
        cols=1,
        row_heights=[0.55, 0.45],
        vertical_spacing=0.18,
        subplot_titles=("Plan (to scale)", "Offset from the route, port positive"),
    )
    lines = [(PLOUGH, PLOUGH_COLOUR, tracks.plough, tracks.plough_station, tracks.plough_offset)]
    if tracks.vessel is not None:
        lines.append(
            (VESSEL, VESSEL_COLOUR, tracks.vessel, tracks.vessel_station, tracks.vessel_offset)
        )
    figure.add_trace(
        go.Scatter(
            x=compact(tracks.route[:, 0]),
            y=compact(tracks.route[:, 1]),
            name=ROUTE,
            mode="lines",
            line={"color": ROUTE_COLOUR, "dash": "dash", "width": 2},
            legendgroup=ROUTE,
        ),
        row=1,
        col=1,
    )
    for name, colour, track, station, offset in lines:
        figure.add_trace(
            go.Scatter(
                x=compact(track[:, 0]),
                y=compact(track[:, 1]),
                name=name,
                mode="lines",
                line={"color": colour, "width": 2},
                legendgroup=name,
            ),
            row=1,
            col=1,
        )
        figure.add_trace(
            go.Scatter(
                x=compact(station),
                y=compact(offset),
                name=name,
                mode="lines",
                line={"color": colour, "width": 2},
                legendgroup=name,
                showlegend=False,
            ),
            row=2,
            col=1,
        )
    figure.update_layout(template=TEMPLATE, height=620, hovermode="closest")
    # Equal axes: one metre across is drawn as long as one metre along.
    figure.update_yaxes(scaleanchor="x", scaleratio=1.0, title_text="y, port positive [m]", row=1)
    figure.update_xaxes(title_text="x [m]", row=1)
    figure.update_xaxes(title_text="station along the route [m]", row=2)
    figure.update_yaxes(title_text="offset [m]", row=2)
    return figure
