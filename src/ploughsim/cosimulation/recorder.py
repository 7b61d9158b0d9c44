"""The engine's callback before every step: the co-simulation step and one row of outputs.

Every step's row is prepared (:class:`PendingRow`, built by
:func:`ploughsim.recording.record.record` when read); one every record interval is kept
and handed to the run's stream
(:class:`ploughsim.output.stream.RunStream`), which stores rows in chunks, so memory does
not grow with the run.
"""

from __future__ import annotations

from collections.abc import Mapping

from ploughsim.cosimulation.divergence import non_finite_state
from ploughsim.cosimulation.step import CoSimulationStep
from ploughsim.engine.exudyn_adapter import EngineState
from ploughsim.interruption import StopRequest
from ploughsim.recording.context import RecordContext
from ploughsim.recording.record import record

#: ``termination`` of a run stopped by a signal (Ctrl-C, SIGTERM) or a stop request.
INTERRUPTED = "interrupted"
#: Steps between two updates of the progress bar.
PROGRESS_STEPS = 50


class PendingRow(Mapping):
    """A step's row of outputs, built from its record context when first read.

    Most steps' rows are not kept (one every record interval is), and building one costs
    about as much as the step's own force laws, so a row is built only when the stream
    takes it or someone reads it (the last unkept row, kept when a run stops early).
    """

    __slots__ = ("_context", "_row")

    def __init__(self, context: RecordContext):
        self._context = context
        self._row: dict | None = None

    def built(self) -> dict:
        """The row (:func:`ploughsim.recording.record.record` of the context)."""
        if self._row is None:
            self._row = record(self._context)
        return self._row

    def __getitem__(self, name):
        return self.built()[name]

    def __iter__(self):
        return iter(self.built())

    def __len__(self) -> int:
        return len(self.built())


class Recorder:
    """Runs the co-simulation step, builds one row per step and keeps one every record
    interval.

    ``stop``, when given, is polled before every step: once it is set the run ends
    cleanly as interrupted.

    Parameters
    ----------
    step
        The run's co-simulation step.
    stream
        Where kept rows go (``append(row)``; its ``events`` are the run's events).
    progress
        A progress bar (``update(steps)``), or None.
    stop
        The stop request to poll, or None.
    """

    def __init__(
        self, step: CoSimulationStep, stream, progress=None, stop: StopRequest | None = None
    ):
        self.step = step
        self.stream = stream
        self.progress = progress
        self.stop = stop
        self.record_every = step.settings.record_every
        self.final = False
        self.steps = 0  # rows built, kept or not
        self._keep = True
        self._unkept: PendingRow | None = None  # the last row, when it was not kept
        #: OSError of storing a chunk (full disk...): raised by `simulate` after the run
        self.output_error: OSError | None = None
        self.events: list[dict] = self.stream.events
        self.termination = "completed"

    def __call__(self, state: EngineState) -> bool:
        if self.output_error is not None:  # the results cannot be stored: stop here
            return False
        if self.stop is not None and self.stop.requested and not self.final:
            self.termination = INTERRUPTED
            return False
        failure = non_finite_state(state)
        if failure is not None:
            self.termination = failure
            return False
        keep = self._keep = self.steps % self.record_every == 0 or self.final
        context = self.step.observe(state, keep)
        self._store(PendingRow(context))
        if not self.final:  # the last state is recorded; nothing comes after it
            self.step.advance(context)
        if self.progress is not None and self.steps % PROGRESS_STEPS == 0:
            self.progress.update(PROGRESS_STEPS)
        failure = self.step.check(context)
        if failure is not None:
            self.termination = failure
            return False
        return True

    def count_compiled_steps(self, count: int) -> None:
        """Count ``count`` steps whose co-simulation ran in compiled code
        (:mod:`ploughsim.cosimulation.compiled_loop`): none of their rows is kept."""
        before = self.steps
        self.steps += count
        self._unkept = None
        if self.progress is not None:
            crossed = self.steps // PROGRESS_STEPS - before // PROGRESS_STEPS
            if crossed:
                self.progress.update(PROGRESS_STEPS * crossed)

    def store_block(self, block) -> None:
        """Hand rows written in compiled code (:mod:`ploughsim.cosimulation.compiled_loop`)
        to the stream, in order after the rows before them; their steps are counted by
        :meth:`count_compiled_steps`."""
        if self.output_error is None:
            try:
                self.stream.append_block(block)
            except OSError as error:
                self.output_error = error

    def _store(self, row: PendingRow) -> None:
        """Hand the step's row to the stream if this step is kept; count it either way."""
        self._unkept = None if self._keep else row
        if self._keep and self.output_error is None:
            try:
                self.stream.append(row.built())
            except OSError as error:  # raised here, Exudyn would bury it in its own text
                self.output_error = error
        self.steps += 1

    def store_last_row(self) -> None:
        """Keep the last row built even if it fell between two record times: the state
        just before a run diverged or was stopped is the one worth having."""
        if self._unkept is not None and self.output_error is None:
            self.stream.append(self._unkept.built())
            self._unkept = None
