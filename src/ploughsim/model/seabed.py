"""The seabed the plough runs on: a terrain with its water depth.

Built from the deck by :func:`ploughsim.build.terrain.build_seabed`.

The height field and its normal come from :mod:`ploughsim.terrain` (planes, sandwave
trains, steps, ridges, troughs, gridded bathymetry, and sums of these); skid and heel
contacts, the share depth and the trench all use the local height and normal.
"""

from __future__ import annotations

from ploughsim.terrain import CompositeTerrain


class Seabed:
    """Seabed surface z = h(x, y) with water above it.

    Parameters
    ----------
    terrain
        The height field [m] (its ``water_depth`` is the depth of the datum z = 0).
    """

    def __init__(self, terrain: CompositeTerrain):
        self.terrain = terrain
        # bound methods looked up once: the contacts call them at every Newton iteration
        self.height = terrain.height
        self.normal = terrain.normal
        self.gradient = terrain.gradient
        #: The terrain encoded for the compiled laws (:mod:`ploughsim.laws.terrain`); no
        #: rows when a component has no encoding (the laws then get heights and normals).
        self.table = terrain.table

    @property
    def water_depth(self) -> float:
        """Water depth above the datum z = 0 [m]; zero onshore."""
        return self.terrain.water_depth

    @property
    def submerged(self) -> bool:
        """True when there is water above the bed (pore-pressure effects and buoyancy)."""
        return self.terrain.submerged
