"""Results of a run: one xarray Dataset with units and provenance, plus a summary.

Dimensions: ``time`` [s]; ``skid`` and ``steering_cylinder`` (port, starboard);
``component`` (x, y, z; body frame for joint forces, world for positions);
``trench_station`` for the cut trench profile; ``towline_node`` (node 0 at the bridle) for
the dynamic towline's shape at the output period. Every variable carries CF-style
``units`` and a ``long_name``, both from the output table
(:mod:`ploughsim.recording.variables`), where each variable is defined; the Dataset
attributes carry the package version, the engine and its settings, the canonical deck
and its SHA-256, the deck as its file wrote it (``deck_as_written``: presets merged,
quantities as their text, for the report), the events and how the run ended.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.output.stream import open_results
from ploughsim.output.writers import write_netcdf, write_results
from ploughsim.recording import variables as output_table
from ploughsim.recording.dataset import COMPONENTS, DIMENSION_SIZES, SIDES, VARIABLES

#: The Dataset's labels, built in :mod:`ploughsim.recording.dataset`, offered here too.
__all__ = ["COMPONENTS", "DIMENSION_SIZES", "SIDES", "VARIABLES", "Results"]

#: Channels summarised (mean, minimum, maximum over the steady window).
SUMMARY_CHANNELS = output_table.summarised(output_table.SUMMARY_RANGE)
#: Per-side channels summarised by each side's mean and maximum.
SUMMARY_SIDE_CHANNELS = output_table.summarised(output_table.SUMMARY_SIDES)


def _over_time(values: xr.DataArray, statistic: str) -> list:
    """A statistic over time of a per-side channel; None per side when nothing was
    recorded (a run stopped before its first step)."""
    if values.sizes["time"] == 0:
        return [None] * values.size
    return [float(value) for value in getattr(values, statistic)("time").values]


class Results:
    """Results of one run.

    Attributes
    ----------
    data : xarray.Dataset
        All recorded channels (see module docstring).
    steady : ploughsim.steady.SteadyState or None
        The steady towing solution the run started from.
    source : pathlib.Path or None
        The NetCDF file ``data`` is read from (a streamed run), or None when in memory.
    """

    def __init__(self, data: xr.Dataset, steady=None, source: Path | None = None):
        self.data = data
        self.steady = steady
        self.source = source

    @property
    def termination(self) -> str:
        return str(self.data.attrs["termination"])

    @property
    def completed(self) -> bool:
        return self.termination == "completed"

    def steady_window(self) -> xr.Dataset:
        """The last quarter of the run, where start-up transients have died out."""
        time = self.data["time"]
        if time.size == 0:
            return self.data
        return self.data.sel(time=slice(float(time[-1]) * 0.75, None))

    def summary(self) -> dict:
        """Key figures: means, minima and maxima over the steady window, events, balance."""
        window = self.steady_window()
        channels = {}
        for name in SUMMARY_CHANNELS:
            values = window[name].values
            channels[name] = {
                "units": window[name].attrs["units"],
                "mean": float(np.mean(values)) if values.size else None,
                "minimum": float(np.min(values)) if values.size else None,
                "maximum": float(np.max(values)) if values.size else None,
            }
        for name in SUMMARY_SIDE_CHANNELS:
            channels[name] = {
                "units": window[name].attrs["units"],
                "mean": _over_time(window[name], "mean"),
                "minimum": _over_time(window[name], "min"),
                "maximum": _over_time(window[name], "max"),
            }
        (joint_name,) = output_table.summarised(output_table.SUMMARY_MAGNITUDE)
        joint = window[joint_name]
        channels[joint_name] = {
            "units": joint.attrs["units"],
            "frame": "body (x forward, y port, z up); force of arm on frame",
            "mean": joint.mean("time").values.tolist() if joint.sizes["time"] else None,
            "maximum_magnitude": _over_time(np.sqrt((joint**2).sum("component")), "max"),
        }
        balance = self.data["energy_balance_error"].values
        return {
            "title": self.data.attrs["title"],
            "termination": self.termination,
            "simulated_time_s": float(self.data["time"][-1]) if self.data["time"].size else 0.0,
            "distance_m": float(self.data["distance"][-1]) if self.data["time"].size else 0.0,
            "steady_window_start_s": float(window["time"][0]) if window["time"].size else None,
            "channels": channels,
            "energy_balance_error": float(balance[-1]) if balance.size else None,
            "events": json.loads(self.data.attrs["events"]),
            "steady_state": None
            if self.steady is None
            else {
                "tow_force_N": self.steady.tow_force,
                "share_depth_m": self.steady.share_depth,
                "skid_normal_force_N": self.steady.skid_normal_force.tolist(),
                "depth_cylinder_force_N": self.steady.depth_cylinder_force.tolist(),
            },
        }

    def to_netcdf(self, path: str | Path) -> Path:
        """Write the Dataset alone to a NetCDF file readable by plain xarray."""
        return write_netcdf(self.data, Path(path))

    def write(
        self,
        directory: str | Path,
        plots: bool = True,
        documents: dict[str, str] | None = None,
        timeseries_csv: bool = True,
    ) -> dict[str, Path]:
        """Write results.nc, summary.json, timeseries.csv, the plots and ``documents``
        as one set (see :func:`ploughsim.output.writers.write_results`).

        A streamed run's file becomes the folder's results.nc (moved or copied, not
        written again), and `data` is read from there afterwards.
        """
        files = write_results(
            self.data,
            Path(directory),
            self.summary(),
            make_plots=plots,
            netcdf_file=self.source,
            documents=documents,
            timeseries_csv=timeseries_csv,
        )
        if self.source is not None:
            self.data.close()
            self.source = files["netcdf"]
            self.data = open_results(self.source)
        return files
