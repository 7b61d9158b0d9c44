"""Many runs of one mechanism at once: :func:`simulate_many`, in parallel on the local cores.

Each case runs in a worker process of its own interpreter (``spawn``): the Exudyn engine
calls the force laws through Python user functions, which hold the interpreter lock, so
threads of one process would take turns rather than run together. A worker receives its
scenario as canonical JSON (:meth:`ploughsim.deck.loader.Scenario.from_canonical_json`,
the text a study's Dask worker receives too), runs it with
:func:`ploughsim.simulation.simulate`, and returns the results loaded in memory. Workers
are started once and reused, so their imports and the numba cache load are paid once per
worker, not per case.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from tqdm.auto import tqdm

from ploughsim.deck.loader import Scenario
from ploughsim.results import Results

#: Why a pool breaks: most often a script that calls simulate_many at import time.
WORKER_LOST = (
    "a simulate_many worker process ended abruptly. Worker processes start by importing "
    "the main script: a script that calls simulate_many with workers > 1 must do so under "
    '`if __name__ == "__main__":` (as for any Python process pool). Otherwise a worker '
    "crashed, for example out of memory; workers=1 runs the cases in this process"
)


class BatchCaseError(RuntimeError):
    """A case of :func:`simulate_many` raised; the message names the case and its deck."""


def _run_case(deck_json: str, deck_source: str) -> Results:
    from ploughsim.simulation import simulate

    results = simulate(Scenario.from_canonical_json(deck_json, deck_source))
    results.data.load()  # in memory: the worker's process goes away
    return results


def simulate_many(
    scenarios: Sequence[Scenario], workers: int | None = None, progress: bool = False
) -> list[Results]:
    """Run every scenario in the time domain; the results in the order given.

    Parameters
    ----------
    scenarios
        The cases. Any decks may be mixed; a batch pays off for many short runs of one
        plough (the workers' start-up is shared).
    workers
        Worker processes; default the machine's cores (at most the number of cases).
        ``1`` runs the cases one after the other in this process, with no worker. With
        more, a script must call this under ``if __name__ == "__main__":``, since each
        worker starts by importing the main script.
    progress
        Show a progress bar over the cases.

    Returns
    -------
    list of Results
        One per scenario, data in memory. A case that diverged is returned like
        :func:`ploughsim.simulate` returns it (``termination`` says why).

    Raises
    ------
    BatchCaseError
        A case raised (a deck its build refused, no steady start): the first such case
        by index, with its error; the other cases are still run to the end. Or a worker
        process ended abruptly (:data:`WORKER_LOST` says the usual cause).
    """
    cases = [(scenario.canonical_json, str(scenario.source or "")) for scenario in scenarios]
    count = max(1, min(workers or os.cpu_count() or 1, len(cases)))
    bar = tqdm(total=len(cases), unit="case", desc="cases", disable=not progress)
    results: list[Results | None] = [None] * len(cases)
    failures: dict[int, BaseException] = {}
    try:
        if count == 1:
            for index, case in enumerate(cases):
                try:
                    results[index] = _run_case(*case)
                except Exception as error:  # noqa: BLE001 - reported below, by case
                    failures[index] = error
                bar.update()
        else:
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(count, mp_context=context) as pool:
                futures = [pool.submit(_run_case, *case) for case in cases]
                for index, future in enumerate(futures):
                    try:
                        results[index] = future.result()
                    except BrokenProcessPool as error:
                        raise BatchCaseError(WORKER_LOST) from error
                    except Exception as error:  # noqa: BLE001 - reported below, by case
                        failures[index] = error
                    bar.update()
    finally:
        bar.close()
    if failures:
        index = min(failures)
        source = cases[index][1] or "a deck without a file"
        raise BatchCaseError(
            f"case {index} ({source}) raised {type(failures[index]).__name__}: "
            f"{failures[index]} ({len(failures)} of {len(cases)} cases failed)"
        ) from failures[index]
    return results  # type: ignore[return-value]
