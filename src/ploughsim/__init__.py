"""ploughsim: 3-D rigid multibody dynamic simulation of offshore pipeline and cable ploughs.

Public API::

    scenario = ploughsim.load_scenario("examples/flat_sand.toml")
    results = ploughsim.simulate(scenario)        # time domain (Exudyn)
    steady = ploughsim.steady_state(scenario)     # steady towing, no time-stepping
    results.data                                   # xarray.Dataset
"""

from importlib import import_module

from ploughsim.version import __version__

#: Public name -> the module it comes from, imported on first use (PEP 562): a command
#: such as ``ploughsim presets`` or ``ploughsim --version`` then imports neither the
#: engine nor MoorPy, scipy.optimize, xarray or Dask.
_LAZY = {
    "DeckError": "ploughsim.deck.loader",
    "Scenario": "ploughsim.deck.loader",
    "load_scenario": "ploughsim.deck.loader",
    "Results": "ploughsim.results",
    "simulate": "ploughsim.simulation",
    "SteadyState": "ploughsim.steady",
    "SteadyStateError": "ploughsim.steady",
    "steady_state": "ploughsim.steady",
}

__all__ = [
    "DeckError",
    "Results",
    "Scenario",
    "SteadyState",
    "SteadyStateError",
    "__version__",
    "load_scenario",
    "simulate",
    "steady_state",
]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value  # once imported, an ordinary attribute
        return value
    raise AttributeError(f"module 'ploughsim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
