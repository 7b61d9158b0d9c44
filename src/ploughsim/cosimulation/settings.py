"""The deck values the co-simulation step needs, read from the deck in this one place."""

from __future__ import annotations

from dataclasses import dataclass


def record_interval(deck) -> int:
    """Steps between two kept rows: ``output.record_period`` over the time step, or
    ``solver.record_every`` (the older setting) when that is coarser; at least 1."""
    period_steps = round(deck.output.record_period / deck.solver.time_step)
    return max(1, deck.solver.record_every, period_steps)


@dataclass(frozen=True)
class CoSimulationSettings:
    """Settings of the co-simulation step.

    Attributes
    ----------
    record_every
        Steps between two kept rows (`record_interval`).
    towline_length
        The deck's towline length [m]: the reported length of a line whose law has none
        (a table of end forces).
    """

    record_every: int
    towline_length: float

    @classmethod
    def from_deck(cls, deck) -> CoSimulationSettings:
        """The settings of a validated deck."""
        return cls(record_interval(deck), float(deck.towline.length))
