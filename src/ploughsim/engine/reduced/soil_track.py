"""An along-track soil on the compiled engine: the share law's row of ``laws`` set from
the share tip's x before each compiled call.

The compiled load kernel (:func:`ploughsim.engine.reduced.plough_loads.plough_loads`)
reads the share law's kind and parameters from the ``laws`` vector; for an
:class:`ploughsim.soil.along_track.AlongTrackShareModel` of compiled laws this writes the
row of the law at the tip's x there, before each step (and before each multi-step call of
the fast path), so the kernel itself is unchanged. The law is read at the state the step
starts from: a boundary is crossed within one step (about a millimetre of travel at a
10 ms step) where the Python load path reads it at each Newton iterate; on the fast path
within one call (one recorded interval).
"""

from __future__ import annotations

import numpy as np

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

    def update(self, laws: np.ndarray, tip_x: float) -> None:
        """Write the row of the law at the share tip's x [m] into ``laws`` (in place)."""
        index = int(np.searchsorted(self.starts, tip_x, side="right"))
        if index != self.index:
            laws[SOIL_KIND : SOIL_PARAMETERS + 8] = self.rows[index]
            self.index = index
