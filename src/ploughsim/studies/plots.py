"""Shared plotting helpers of the studies: Agg figures, atomic PNG files, unit scaling.

Figures are built with the object-oriented API on an Agg canvas, never through pyplot, as
in :mod:`ploughsim.output.plots`, so that studies running in worker processes or under a
test runner neither pick a global backend nor keep figures alive in pyplot's registry.
Each PNG is written to a temporary sibling and renamed onto its name
(:func:`ploughsim.output.atomic.atomic_file`): a reader never sees half a file.
Axes read as those of a run's figures: plain tick labels and a minimum span for a result
that is the same in every case (:func:`ploughsim.output.plots.readable_axes`).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ploughsim.output.atomic import atomic_file
from ploughsim.output.axis_span import label_unit
from ploughsim.output.plots import readable_axes

PLOT_DPI = 120
#: Forces are plotted in kilonewtons.
KILONEWTONS = 1e-3


def new_figure(title: str, rows: int = 1, columns: int = 1) -> tuple[Figure, list[Axes]]:
    """A constrained-layout figure on its own Agg canvas and its axes, row by row.

    Parameters
    ----------
    title
        Figure title (the deck's title and the study name, typically).
    rows, columns
        Grid of panels.
    """
    figure = Figure(figsize=(max(8.0, 5.0 * columns + 1.0), 1.2 + 3.2 * rows), layout="constrained")
    FigureCanvasAgg(figure)  # an Agg canvas for this figure only
    axes = figure.subplots(rows, columns, squeeze=False).ravel().tolist()
    figure.suptitle(title)
    return figure, axes


def save_figure(figure: Figure, path: str | os.PathLike[str]) -> Path:
    """Write the figure as a PNG, atomically, and free its artists.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    path = Path(path)
    try:
        with atomic_file(path, "wb") as stream:
            figure.savefig(stream, format="png", dpi=PLOT_DPI)
    finally:
        figure.clear()
    return path


def study_title(dataset: xr.Dataset, study: str) -> str:
    """``"<study> study: <deck title>"``, with the failed-case count when there are any."""
    title = f"{study} study"
    deck_title = dataset.attrs.get("deck_title", "")
    if deck_title:
        title += f": {deck_title}"
    failed = int(np.sum(dataset["status"].values == "failed"))
    if failed:
        title += f"\n({failed} of {dataset['status'].size} cases failed: not plotted)"
    return title


def finish_axes(axes: Axes, x_label: str, y_label: str, title: str = "") -> None:
    """Labels, grid, readable ticks and (if any line is labelled) a legend.

    Call it after drawing: the lines decide the vertical span, in the unit that ends
    ``y_label`` (``"[kN]"``).
    """
    readable_axes(axes, label_unit(y_label))
    axes.set_xlabel(x_label)
    axes.set_ylabel(y_label)
    if title:
        axes.set_title(title, fontsize="medium")
    axes.grid(True, alpha=0.4)
    handles, _ = axes.get_legend_handles_labels()
    if handles:
        axes.legend(fontsize="small")
