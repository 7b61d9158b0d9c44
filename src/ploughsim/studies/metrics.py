"""A case's metrics from a run's results, with one naming scheme and one set of units.

A metric of a recorded quantity is named ``<quantity>_<statistic>`` (``share_depth_minimum``,
``tow_force_peak``), in full words; its units are the quantity's, except for the
dimensionless ones a study derives itself. :data:`QUANTITIES` holds the quantities the
studies measure and :data:`STATISTICS` the statistics they take, so the units and long
names of every metric come from these two tables and no study writes its own copy.

Loads have a *peak* and other quantities a *maximum*: both are the largest value in the
window; the word says whether it is a demand on the equipment (a peak tow force) or a
position (the largest share depth).

The units and long names of the recorded quantities are those of the run's output
variables (:data:`ploughsim.results.VARIABLES`): a study labels its sweep before any case
has run, so it reads them from that table rather than from a results Dataset.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np
import xarray as xr

from ploughsim.model.geometry import SIDES
from ploughsim.recording.dataset import VARIABLES

#: Recorded quantities the studies take statistics of (names of the results Dataset).
RECORDED = (
    "tow_force",
    "tow_force_vessel",
    "share_depth",
    "pitch",
    "roll",
    "yaw",
    "skid_normal_force",
    "skid_lateral_force",
    "steering_cylinder_force",
)

#: Quantities the studies measure: name -> (units, long name).
QUANTITIES = {
    **{name: VARIABLES[name][:2] for name in RECORDED},
    # derived by the studies from recorded vectors
    "share_lateral_position": ("m", "share tip y, port positive"),
    "skid_arm_joint_force_magnitude": (
        "N",
        "magnitude of the force of each skid arm on the frame at its hinge",
    ),
}

#: Statistics over a window: name -> (function of the samples, long-name pattern).
STATISTICS = {
    "mean": (np.mean, "mean {}"),
    "peak": (np.max, "largest {}"),
    "minimum": (np.min, "smallest {}"),
    "maximum": (np.max, "largest {}"),
    "std": (np.std, "standard deviation of the {}"),
    "range": (np.ptp, "{}, largest minus smallest"),
}

#: Attributes of the termination text every study keeps with its metrics.
TERMINATION_ATTRIBUTES = {"termination": {"long_name": "how the run ended"}}


def metric_name(quantity: str, statistic: str) -> str:
    """``"<quantity>_<statistic>"``, after checking both are in the tables."""
    if quantity not in QUANTITIES or statistic not in STATISTICS:
        raise KeyError(f"no metric {quantity!r} with statistic {statistic!r}")
    return f"{quantity}_{statistic}"


def quantity_attributes(names: Iterable[str]) -> dict[str, dict[str, str]]:
    """Units and long names of the quantities ``names`` themselves (steady values)."""
    return {
        name: {"units": QUANTITIES[name][0], "long_name": QUANTITIES[name][1]} for name in names
    }


def metric_attributes(wanted: Mapping[str, Sequence[str]]) -> dict[str, dict[str, str]]:
    """Units and long names of the metrics ``{quantity: (statistic, ...)}``."""
    attributes = {}
    for quantity, statistics in wanted.items():
        units, long_name = QUANTITIES[quantity]
        for statistic in statistics:
            pattern = STATISTICS[statistic][1]
            attributes[metric_name(quantity, statistic)] = {
                "units": units,
                "long_name": pattern.format(long_name),
            }
    return attributes


def window_metrics(
    data: xr.Dataset, wanted: Mapping[str, Sequence[str]], inside: np.ndarray | None = None
) -> dict[str, float]:
    """The metrics ``{quantity: (statistic, ...)}`` of a run over its samples ``inside``.

    Parameters
    ----------
    data
        A run's results Dataset (or a window of it).
    wanted
        Statistics of :data:`STATISTICS` to take of each quantity of :data:`QUANTITIES`.
    inside
        Boolean mask over the time samples; default every sample.

    Returns
    -------
    dict
        ``{"<quantity>_<statistic>": value}``, in the units of :data:`QUANTITIES`.
    """
    metrics = {}
    for quantity, statistics in wanted.items():
        values = data[quantity].values
        if inside is not None:
            values = values[inside]
        for statistic in statistics:
            function = STATISTICS[statistic][0]
            metrics[metric_name(quantity, statistic)] = float(function(values))
    return metrics


def by_side(values, dim: str = "skid") -> xr.DataArray:
    """Per-side values (port, starboard) as a DataArray along ``dim``."""
    return xr.DataArray(np.asarray(values, dtype=float), dims=(dim,), coords={dim: list(SIDES)})
