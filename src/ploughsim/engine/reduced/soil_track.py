"""An along-track soil on the compiled engine: the share law's row of ``laws`` set from
the share tip's x before each step.

The compiled load kernel (:func:`ploughsim.engine.reduced.plough_loads.plough_loads`)
reads the share law's kind and parameters from the ``laws`` vector; for an
:class:`ploughsim.soil.along_track.AlongTrackShareModel` of compiled laws the row of the
law at the tip's x is written there before each step: by :meth:`CompiledSoilTrack.update`
before a step Python takes, and by :func:`set_soil_row` inside the compiled
co-simulation (the law starts and rows are the last two arrays of the engine's ``system``
tuple, empty without a track), so the kernel itself is unchanged. The law is read at the
state the step starts from: a boundary is crossed within one step (about a millimetre of
travel at a 10 ms step) where the Python load path reads it at each Newton iterate.
"""

from __future__ import annotations

import numpy as np

from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.plough_loads import SOIL_KIND, SOIL_PARAMETERS, soil_parameters
from ploughsim.soil.along_track import AlongTrackShareModel


class CompiledSoilTrack:
    """The rows of an along-track soil's laws and which one ``laws`` holds."""

    def __init__(self, soil: AlongTrackShareModel):
        self.starts = np.asarray(soil.starts, dtype=float)
        self.rows = np.array([soil_parameters(law) for law in soil.models])
        self.index = -1  # the law whose row ``laws`` holds; none yet

    @classmethod
    def of(cls, soil) -> CompiledSoilTrack | None:
        """The track of an along-track soil; None for any other soil."""
        return cls(soil) if type(soil) is AlongTrackShareModel else None

    @staticmethod
    def arrays(track: CompiledSoilTrack | None) -> tuple[np.ndarray, np.ndarray]:
        """(law starts [m], law rows) of a track for the engine's ``system`` tuple: empty
        arrays without one."""
        if track is None:
            return np.zeros(0), np.zeros((0, SOIL_PARAMETERS + 8 - SOIL_KIND))
        return track.starts, track.rows

    def update(self, laws: np.ndarray, tip_x: float) -> None:
        """Write the row of the law at the share tip's x [m] into ``laws`` (in place)."""
        # written every time: the compiled co-simulation also writes rows (set_soil_row)
        self.index = int(np.searchsorted(self.starts, tip_x, side="right"))
        laws[SOIL_KIND : SOIL_PARAMETERS + 8] = self.rows[self.index]


@compiled
def set_soil_row(laws, starts, rows, tip_x):
    """:meth:`CompiledSoilTrack.update` in compiled code: the row of the law at the share
    tip's x [m] into ``laws``; nothing without a track (``starts`` empty)."""
    if starts.shape[0] == 0:
        return
    index = np.searchsorted(starts, tip_x, side="right")
    for column in range(rows.shape[1]):
        laws[SOIL_KIND + column] = rows[index, column]
