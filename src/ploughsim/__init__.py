"""ploughsim: 3-D rigid multibody dynamic simulation of offshore pipeline and cable ploughs.

Public API::

    scenario = ploughsim.load_scenario("examples/flat_sand.toml")
    results = ploughsim.simulate(scenario)        # time domain (Exudyn)
    many = ploughsim.simulate_many(scenarios)     # cases in parallel on the local cores
    steady = ploughsim.steady_state(scenario)     # steady towing, no time-stepping
    results.data                                   # xarray.Dataset
"""

from importlib import import_module

from ploughsim.version import __version__

#: Where each public name lives. They are imported on first use (PEP 562), so that
#: ``import ploughsim`` (and every command-line call, ``--version`` and ``schema`` among
#: them) does not load the multibody engine, MoorPy, scipy.optimize or Dask until asked.
_PUBLIC = {
    "DeckError": "ploughsim.deck.loader",
    "Scenario": "ploughsim.deck.loader",
    "load_scenario": "ploughsim.deck.loader",
    "Results": "ploughsim.results",
    "simulate": "ploughsim.simulation",
    "simulate_many": "ploughsim.batch",
    "SteadyState": "ploughsim.steady",
    "SteadyStateError": "ploughsim.steady",
    "steady_state": "ploughsim.steady",
}


def __getattr__(name: str):
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'ploughsim' has no attribute {name!r}")
    value = getattr(import_module(module), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_PUBLIC])


__all__ = [
    "DeckError",
    "Results",
    "Scenario",
    "SteadyState",
    "SteadyStateError",
    "__version__",
    "load_scenario",
    "simulate",
    "simulate_many",
    "steady_state",
]
