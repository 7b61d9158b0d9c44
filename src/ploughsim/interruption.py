"""Stop a run cleanly on Ctrl-C (SIGINT) or SIGTERM.

Python's default SIGINT handler raises KeyboardInterrupt wherever the interpreter is,
which during a run is inside one of the engine's Python callbacks: Exudyn then reports a
solver failure ("DYNAMIC SOLVER FAILED ... check your Python code!") and the run looks
diverged. SIGTERM by default ends the process at once and loses everything. Here both
only set a flag (`StopRequest`); the recorder polls it before every step and stops the
engine by returning False from its pre-step function, so the run ends as ``interrupted``
and what it computed is written.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager

#: Signals that request a clean stop, and the exit code of a command stopped by each
#: (the shell's convention: 128 plus the signal number).
STOP_SIGNALS = {signal.SIGINT: 130, signal.SIGTERM: 143}


class StopRequest:
    """A flag set by a stop signal (or by code), polled by the running simulation.

    Attributes
    ----------
    signal_number : int or None
        The signal that asked for the stop, or None while none has.
    """

    def __init__(self):
        self.signal_number: int | None = None

    @property
    def requested(self) -> bool:
        """Whether a stop has been asked for."""
        return self.signal_number is not None

    @property
    def exit_code(self) -> int | None:
        """The command's exit code for the signal received (130, 143), or None."""
        return None if self.signal_number is None else STOP_SIGNALS[self.signal_number]

    def request(self, signal_number: int, frame=None) -> None:
        """Ask for a stop; a signal handler (a second signal changes nothing more)."""
        del frame
        if self.signal_number is None:
            self.signal_number = signal_number


@contextmanager
def stop_on_signals() -> Iterator[StopRequest]:
    """Within the block, SIGINT and SIGTERM set the yielded `StopRequest` instead.

    The previous handlers come back when the block ends. Signal handlers can only be set
    in the main thread; elsewhere the request is yielded without handlers.
    """
    stop = StopRequest()
    previous = {}
    try:
        for number in STOP_SIGNALS:
            previous[number] = signal.signal(number, stop.request)
    except ValueError:  # not the main thread: no handlers, nothing to restore
        pass
    try:
        yield stop
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
