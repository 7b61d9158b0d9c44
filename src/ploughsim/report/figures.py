"""Plotly figures as the report embeds them: compact JSON and one shared look.

Figures are written as JSON and drawn by the report's own script with
``Plotly.newPlot``, so that every plot, the time/distance switch and the replay share one
code path. Numeric arrays are passed as 32-bit floats, which plotly.py encodes as base64
typed arrays (about 5 characters a number instead of 18): seven significant digits are
plenty for a plot and keep an hour's run under the size budget. The template is a
minimal one written here because plotly's default template adds some 7 kB to every
figure. A panel's vertical range follows :mod:`ploughsim.output.axis_span`, as in the
PNG figures (:func:`constant_axis`).
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import plotly.graph_objects as go
import plotly.io

from ploughsim.output.axis_span import axis_span

#: Port and starboard in the nautical colours, everything else from a colour-blind-safe set.
PORT_COLOUR = "#c0392b"
STARBOARD_COLOUR = "#1e8449"
COLOURS = ("#1f4e9c", "#e67e22", "#7d3c98", "#17a589", "#b7950b", "#566573", "#cb4335")

#: Every cartesian axis: light grid, and powers of ten rather than SI prefixes, which on
#: an axis already in kN or degrees read as a different unit ("-10n kN", "2p deg").
AXIS = {
    "showgrid": True,
    "gridcolor": "#e5e5e5",
    "zeroline": False,
    "showline": True,
    "exponentformat": "power",
}

TEMPLATE = go.layout.Template(
    layout={
        "font": {"family": "Helvetica, Arial, sans-serif", "size": 12, "color": "#222"},
        "paper_bgcolor": "white",
        "plot_bgcolor": "white",
        "colorway": list(COLOURS),
        "xaxis": AXIS,
        "yaxis": AXIS,
        "hovermode": "x unified",
        "legend": {"orientation": "h", "yanchor": "bottom", "y": 1.02, "x": 0.0},
        "margin": {"l": 70, "r": 20, "t": 50, "b": 50},
    }
)

#: Passed to Plotly.newPlot: no link to plotly.com, no cloud export.
PLOT_CONFIG = {
    "displaylogo": False,
    "responsive": True,
    "showLink": False,
    "showSendToCloud": False,
}


def compact(values: np.ndarray) -> np.ndarray:
    """Values as 32-bit floats, the form embedded (see the module docstring)."""
    return np.asarray(values, dtype=np.float32)


def rounded_list(values: np.ndarray, digits: int = 6) -> list[float | None]:
    """Values as a JSON list with ``digits`` significant digits (NaN as null)."""
    return [None if not np.isfinite(v) else float(f"{v:.{digits}g}") for v in np.asarray(values)]


def figure_json(figure: go.Figure) -> str:
    """The figure's JSON, safe to place inside a ``<script>`` element."""
    return safe_json_text(plotly.io.to_json(figure, validate=True))


def safe_json_text(text: str) -> str:
    """JSON text that cannot end its ``<script>`` element early (``</`` escaped)."""
    return text.replace("</", "<\\/")


def dumps(value: Any) -> str:
    """Compact JSON of plain values for a ``<script type="application/json">``."""
    return safe_json_text(json.dumps(value, separators=(",", ":"), allow_nan=False))


def constant_axis(
    figure: go.Figure, values: list[np.ndarray], unit: str, row: int | None = None
) -> str:
    """Give a panel of constant data its minimum span, and note the constant value.

    Parameters
    ----------
    figure
        The figure; with ``row``, a panel of its subplots, else its single y axis.
    values
        Everything the panel's y axis draws (stacked areas as their cumulative sums).
    unit
        Unit of the values as drawn.

    Returns
    -------
    str
        The note "constant at ..." written on the panel, or ``""`` if the data varies
        (the axis then autoscales as plotly does).
    """
    span = axis_span(values, unit)
    if span.lower is None:
        return ""
    subplot = {} if row is None else {"row": row, "col": 1}
    figure.update_yaxes(range=[span.lower, span.upper], **subplot)
    figure.add_annotation(
        text=span.constant,
        xref="x domain",
        yref="y domain",
        x=0.01,
        y=0.04,
        xanchor="left",
        yanchor="bottom",
        showarrow=False,
        font={"color": "#555", "size": 11},
        **subplot,
    )
    return span.constant
