"""Many runs of one mechanism at once: :func:`simulate_many`, in parallel on the local cores.

The cases run in processes, not threads: the Exudyn engine calls the force laws through
Python user functions, which hold the interpreter lock, so threads of one process would
take turns rather than run together. With ``workers = n`` the calling process is one of
the n: it runs cases itself, with its imports and compiled (numba) code already loaded,
while ``n - 1`` helper processes of their own interpreter (``spawn``) start up and then
take cases too. A helper receives its scenario as canonical JSON
(:meth:`ploughsim.deck.loader.Scenario.from_canonical_json`, the text a study's Dask
worker receives too), runs it with :func:`ploughsim.simulation.simulate`, and returns the
results loaded in memory. Helpers are started once and reused, so their imports and the
numba cache load are paid once per helper, not per case.

Cases are handed out one at a time from a shared list (helpers from its front, the
calling process from its back), a helper's next case as soon as its last one is done:
whatever the cases cost, the processes finish within about one case of each other.
Measured (``benchmarks/simulate_many.py``, README "Python API"): the helpers' start-up
(a fresh interpreter importing ploughsim, Exudyn and the numba cache), which the calling
process no longer waits for, was what held 64 cases of 5 s below 1.8x on 2 cores.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
from collections import deque
from collections.abc import Sequence
from concurrent.futures import Future, ProcessPoolExecutor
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


class _Dispatch:
    """The cases not yet started, shared by the calling process and the helpers' pool.

    A helper gets its next case from a callback the moment its last one is done (the
    pool's own thread runs it), so it never waits for the calling process, which is busy
    with a case of its own most of the time.
    """

    def __init__(self, pool: ProcessPoolExecutor, cases: list[tuple[str, str]], bar):
        self.pool, self.cases, self.bar = pool, cases, bar
        self.lock = threading.Lock()
        self.left = deque(range(len(cases)))
        self.futures: dict[int, Future] = {}

    def stop(self) -> None:
        """Give out no more cases (before the pool shuts down, on an error too)."""
        with self.lock:
            self.left.clear()

    def take_here(self) -> int | None:
        """The next case for the calling process (from the back), None when all are out."""
        with self.lock:
            return self.left.pop() if self.left else None

    def feed(self, done: Future | None = None) -> None:
        """Give a helper the next case from the front (``done``: its last case)."""
        if done is not None:
            self.bar.update()
            if isinstance(done.exception(), BrokenProcessPool):
                return  # the pool is gone: reported when the results are collected
        with self.lock:
            if not self.left:
                return
            index = self.left.popleft()
            try:
                future = self.pool.submit(_run_case, *self.cases[index])
            except BrokenProcessPool:  # reported when the results are collected
                self.left.appendleft(index)
                return
            self.futures[index] = future
        future.add_done_callback(self.feed)


def _run_here(cases, index: int, results: list, failures: dict) -> None:
    try:
        results[index] = _run_case(*cases[index])
    except Exception as error:  # noqa: BLE001 - reported by the caller, by case
        failures[index] = error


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
        Processes running cases; default the machine's cores (at most the number of
        cases). This process is one of them: ``1`` runs the cases one after the other
        here, with no helper. With more, a script must call this under
        ``if __name__ == "__main__":``, since each helper process starts by importing
        the main script.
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
            for index in range(len(cases)):
                _run_here(cases, index, results, failures)
                bar.update()
        else:
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(count - 1, mp_context=context) as pool:
                dispatch = _Dispatch(pool, cases, bar)
                try:
                    for _ in range(count - 1):
                        dispatch.feed()
                    while (index := dispatch.take_here()) is not None:
                        _run_here(cases, index, results, failures)
                        bar.update()
                finally:
                    dispatch.stop()  # an interrupt: the helpers finish their case and go
                for index, future in sorted(dispatch.futures.items()):
                    try:
                        results[index] = future.result()
                    except BrokenProcessPool as error:
                        raise BatchCaseError(WORKER_LOST) from error
                    except Exception as error:  # noqa: BLE001 - reported below, by case
                        failures[index] = error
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
