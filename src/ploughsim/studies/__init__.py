"""Studies built on top of single runs: parameter sweeps on Dask.

Studies never reach inside the engine; they call the public API (``steady_state``,
``simulate``) in case functions and label the results with xarray.

The study functions (:func:`sandwave_study`, :func:`steering_study`,
:func:`slopes_study`, :func:`towline_study`) and the sweep runner are imported on first
use, so that importing :func:`add_study_commands` for the command line does not load the
engine, xarray or Dask.
"""

import importlib

from ploughsim.studies.cli import add_study_commands

# The sweep runner too (it loads xarray, and Dask when run): the command line imports
# this package to build its parser, and a command that runs no study needs neither.
_LAZY = {
    "SweepAxis": "ploughsim.studies.sweep",
    "SweepStoreError": "ploughsim.studies.sweep",
    "run_sweep": "ploughsim.studies.sweep",
    "scenario_provenance": "ploughsim.studies.sweep",
    "sweep_points": "ploughsim.studies.sweep",
    "sandwave_study": "ploughsim.studies.sandwaves",
    "slopes_study": "ploughsim.studies.slopes",
    "steering_study": "ploughsim.studies.steering",
    "towline_study": "ploughsim.studies.towline",
}


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "SweepAxis",
    "SweepStoreError",
    "add_study_commands",
    "run_sweep",
    "sandwave_study",
    "scenario_provenance",
    "slopes_study",
    "steering_study",
    "sweep_points",
    "towline_study",
]
