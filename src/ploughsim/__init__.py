"""ploughsim: 3-D rigid multibody dynamic simulation of offshore pipeline and cable ploughs.

Public API::

    scenario = ploughsim.load_scenario("examples/flat_sand.toml")
    results = ploughsim.simulate(scenario)        # time domain (Exudyn)
    steady = ploughsim.steady_state(scenario)     # steady towing, no time-stepping
    results.data                                   # xarray.Dataset
"""

from ploughsim.deck.loader import DeckError, Scenario, load_scenario
from ploughsim.results import Results
from ploughsim.simulation import simulate
from ploughsim.steady import SteadyState, SteadyStateError, steady_state
from ploughsim.version import __version__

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
