"""Seabed surface as a height field z = h(x, y).

Flat and uniformly sloping beds are planes; the sandwave trains and gridded bathymetry
come with a later issue and will add terms to the same height function.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ploughsim.deck.schema import Seabed as SeabedDeck


@dataclass(frozen=True)
class Seabed:
    r"""Planar seabed :math:`h(x, y) = x \tan\alpha_x + y \tan\alpha_y` [m].

    Attributes
    ----------
    longitudinal_slope, transverse_slope : float
        Rise of the bed along +x and along +y [rad]; zero for a flat bed.
    water_depth : float
        Water depth above the bed at the origin [m]; zero onshore.
    """

    longitudinal_slope: float = 0.0
    transverse_slope: float = 0.0
    water_depth: float = 0.0

    @classmethod
    def from_deck(cls, deck: SeabedDeck) -> Seabed:
        return cls(deck.longitudinal_slope, deck.transverse_slope, deck.water_depth)

    @property
    def submerged(self) -> bool:
        """True when there is water above the bed (pore-pressure effects and buoyancy)."""
        return self.water_depth > 0.0

    def height(self, x, y):
        """Bed elevation at (x, y) [m]."""
        return x * math.tan(self.longitudinal_slope) + y * math.tan(self.transverse_slope)

    def normal(self, x, y) -> np.ndarray:
        """Unit upward normal of the bed at (x, y) [-]."""
        gradient = np.array(
            [-math.tan(self.longitudinal_slope), -math.tan(self.transverse_slope), 1.0]
        )
        return gradient / np.linalg.norm(gradient)
