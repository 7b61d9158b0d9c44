r"""A share soil law that changes along the track: one law per stretch, in steps.

The deck's ``[soil]`` holds where no ``[[soil.along_track]]`` entry does; each entry
holds from its ``start`` on, the share tip's x in the run's frame (the seabed's x; the
tip starts some metres behind x = 0, where the steady state puts it, the towline's
layback behind the vessel). With the entries' starts :math:`s_1 < s_2 < \dots` and
:math:`s_0 = -\infty`, law :math:`i` holds for :math:`s_i \le x < s_{i+1}`:

.. math:: R(D, V, x) = R_{i(x)}(D, V),\qquad i(x) = \max\{i : s_i \le x\}

So a unit boundary is a step at its x, read at the tip's current position; each
law keeps its own form (calibrated sand, clay or wedge mechanics), and stretches may be
of different laws. A route assessment builds the entries from its ground units and CPT
multipliers (:mod:`ploughsim.route_assessment.dynamic`), a station's worth of route at
a time where the strength varies within a unit.

Assumptions: the soil changes at a vertical plane across the track (no transition
zone); the share law is evaluated at the tip only, so a share across a boundary is all
in its tip's soil (the share is a few metres long, route stations tens). The heel and
skids do not see the soil (their contacts are the seabed's).
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass

from ploughsim.model.soil import ShareResistance, SoilModel


@dataclass(frozen=True)
class AlongTrackShareModel:
    """Share soil laws by stretch of the track (see the module docstring).

    Parameters
    ----------
    starts
        The share tip's x from which each law after the first holds [m], strictly
        increasing (``len(models) - 1`` values).
    models
        The share soil laws, the first holding before the first start.
    """

    starts: Sequence[float]
    models: Sequence[SoilModel]

    def __post_init__(self) -> None:
        starts = tuple(float(start) for start in self.starts)
        if not self.models or len(starts) != len(self.models) - 1:
            raise ValueError(
                f"one start per law after the first is needed (got {len(starts)} starts, "
                f"{len(self.models)} laws)"
            )
        for index in range(1, len(starts)):
            if not starts[index] > starts[index - 1]:
                raise ValueError(
                    f"soil.along_track[{index}].start: must be greater than the start "
                    f"before it ({starts[index - 1]:g} m), got {starts[index]:g} m"
                )
        object.__setattr__(self, "starts", starts)
        object.__setattr__(self, "models", tuple(self.models))

    def index_at(self, x: float) -> int:
        """Index of the law that holds with the share tip at ``x`` [m]."""
        return bisect_right(self.starts, x)

    def model_at(self, x: float) -> SoilModel:
        """The law that holds with the share tip at ``x`` [m]."""
        return self.models[self.index_at(x)]

    def resistance(self, depth: float, speed: float, distance: float = 0.0) -> ShareResistance:
        """Share resistance at depth [m] and forward speed [m/s] of the law at the tip's
        x ``distance`` [m] (:class:`ploughsim.model.body_loads.HeelAndShare` passes the
        tip's world x)."""
        return self.model_at(distance).resistance(depth, speed, distance=distance)
