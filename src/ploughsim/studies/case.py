"""What every study's case function does: rebuild the base scenario and run it to the end.

A case function runs on a Dask worker, which receives the base scenario as its canonical
JSON (plain text pickles and hashes the same everywhere) and changes it for its point.
"""

from __future__ import annotations

import re

from ploughsim.deck.loader import Scenario
from ploughsim.results import Results
from ploughsim.simulation import simulate

_EXCEPTION_LINE = re.compile(r"^\s*(\w+(Error|Exception)): .+$", re.MULTILINE)


def base_scenario(deck_json: str, deck_source: str) -> Scenario:
    """The base scenario from its canonical JSON and deck path, as a worker receives it."""
    return Scenario.from_canonical_json(deck_json, deck_source)


def termination_reason(termination: str) -> str:
    """A run's termination with the exception line it holds, if any, moved to the front.

    The engine reports a failing force law as ``"diverged: engine stopped: Error in Python
    USER FUNCTION ...:\\nValueError: <message>\\n..."``; tables show first lines only.
    """
    match = _EXCEPTION_LINE.search(termination)
    if match is None:
        return termination
    return f"{match.group(0).strip()}\n(termination: {termination})"


def completed_run(scenario: Scenario) -> Results:
    """:func:`ploughsim.simulation.simulate` the scenario.

    Raises
    ------
    RuntimeError
        If the run did not complete, so that the sweep marks the case failed with the
        reason (:func:`termination_reason`).
    """
    results = simulate(scenario)
    if not results.completed:
        raise RuntimeError(f"run did not complete: {termination_reason(results.termination)}")
    return results
