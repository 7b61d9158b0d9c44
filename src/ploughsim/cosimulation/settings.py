"""The values the co-simulation step needs beyond the engine's, in one settings object.

They are read from the model's settings (:class:`ploughsim.model.assembly.PloughModel`),
which the build layer compiled from the deck; the co-simulation reads no deck.
"""

from __future__ import annotations

from dataclasses import dataclass

from ploughsim.model.assembly import PloughModel


@dataclass(frozen=True)
class CoSimulationSettings:
    """Settings of the co-simulation step.

    Attributes
    ----------
    record_every
        Steps between two kept rows (:func:`ploughsim.build.plough_model.record_interval`).
    towline_length
        The deck's towline length [m]: the reported length of a line whose law has none
        (a table of end forces).
    """

    record_every: int
    towline_length: float

    @classmethod
    def from_model(cls, model: PloughModel) -> CoSimulationSettings:
        """The settings of a built model."""
        return cls(model.solver.record_interval, float(model.towline_settings.length))
