"""The compiled step's element loads, handed to the recorder as the Exudyn adapter does.

:class:`ploughsim.engine.exudyn_adapter.LastEvaluations` lets the recorder take the shoe
and heel-and-share loads the engine last evaluated instead of evaluating the laws again;
:class:`CompiledEvaluations` does the same with the outputs of the compiled load kernel
at the accepted state (:func:`ploughsim.engine.reduced.plough_loads.plough_loads`'s
``elements``), as :class:`ploughsim.model.body_loads.BodyLoad` with the same parts as
:class:`~ploughsim.model.body_loads.ShoeContact` and
:class:`~ploughsim.model.body_loads.HeelAndShare` give.
"""

from __future__ import annotations

import numpy as np

from ploughsim.engine.reduced.plough_loads import ELEMENT_OUTPUTS, SHARE_ROW
from ploughsim.model.body_loads import _CONTACT_PARTS as CONTACT_PARTS  # the laws' order
from ploughsim.model.body_loads import BodyLoad


def _contact_load(outputs: np.ndarray) -> BodyLoad:
    return BodyLoad(
        outputs[0:3].copy(),
        outputs[3:6].copy(),
        dict(zip(CONTACT_PARTS, outputs[6:ELEMENT_OUTPUTS].tolist(), strict=True)),
    )


class CompiledEvaluations:
    """Element loads of the accepted state, handed out for exactly that state.

    ``update(elements, positions, velocities)`` stores the kernel's outputs with the
    bodies' reference points and velocities they were evaluated at; :meth:`matching`
    hands a load out only for exactly those (anything else gets None and the recorder
    evaluates the law itself).
    """

    def __init__(self):
        self._elements: np.ndarray | None = None
        self._positions = self._velocities = None

    def update(self, elements, positions, velocities) -> None:
        self._elements, self._positions, self._velocities = elements, positions, velocities

    @property
    def elements(self) -> np.ndarray | None:
        """The kernel's outputs at the accepted state (4, 14), or None before a step."""
        return self._elements

    def clear(self) -> None:
        self._elements = None

    def matching(self, name, position: np.ndarray, velocity: np.ndarray) -> BodyLoad | None:
        """The load of element ``name`` at exactly this body state [m, m/s], or None."""
        if self._elements is None:
            return None
        body = 0 if name == "heel_and_share" else 4 + name[1]
        if not (
            np.array_equal(position, self._positions[body])
            and np.array_equal(velocity, self._velocities[body])
        ):
            return None
        if name != "heel_and_share":
            return _contact_load(self._elements[name[1]])
        heel = _contact_load(self._elements[2])
        share = self._elements[SHARE_ROW]
        heel.force += share[4:7]
        heel.torque += share[7:10]
        heel.parts.update(
            {
                "share_depth": float(share[0]),
                "soil_force_static": float(share[1]),
                "soil_force_rate": float(share[2]),
                "share_vertical_force": float(share[3]),
                "share_centre_of_pressure": (float(share[10]), float(share[11])),
                "share_force_terms": {},
                "share_horizontal_force": float(share[12]),
                "soil_power": float(share[13]),
            }
        )
        return heel
