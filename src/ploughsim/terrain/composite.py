r"""The seabed terrain: a sum of height fields, and the water above it.

.. math::

    h(x, y) = \sum_k h_k(x, y), \qquad \nabla h = \sum_k \nabla h_k .

Water: ``water_depth`` :math:`d_0` is the depth of the datum z = 0 below the water
surface, so the local depth is :math:`d(x, y) = d_0 - h(x, y)`. On a plane it is the
depth at the origin; sandwaves, ridges and troughs vary about z = 0, so it is the depth of
the bed around them; gridded bathymetry is referred to it through its own datum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ploughsim.laws.terrain import ROW_WIDTH, plane_row, terrain_point
from ploughsim.terrain.base import HeightField, require

#: Most samples :meth:`CompositeTerrain.maximum_slope` evaluates before asking for a
#: coarser spacing; evaluated in blocks, so memory stays small.
MAXIMUM_SAMPLES = 20_000_000
_BLOCK = 1_000_000


class SlopeExtremes(NamedTuple):
    """Steepest sampled slopes of a terrain, as angles [rad] (absolute values).

    Attributes
    ----------
    longitudinal : float
        :math:`\\arctan \\max |\\partial h/\\partial x|`, along the route.
    transverse : float
        :math:`\\arctan \\max |\\partial h/\\partial y|`, across the route.
    steepest : float
        :math:`\\arctan \\max |\\nabla h|`, in the steepest direction.
    steepest_at : tuple of float
        ``(x, y)`` of the steepest sample [m].
    """

    longitudinal: float
    transverse: float
    steepest: float
    steepest_at: tuple[float, float]


@dataclass(frozen=True, eq=False)
class CompositeTerrain(HeightField):
    """Seabed as the sum of height fields (planes, sandwave trains, features, grids).

    Parameters
    ----------
    components : sequence of HeightField
        Terms summed; empty = a flat bed at z = 0.
    water_depth : float
        Depth of the datum z = 0 below the water surface [m], >= 0; 0 = onshore (dry).

    Notes
    -----
    The scalar path remembers the last point evaluated: the contact laws ask for the
    height and then the normal at the same point, and the second call then costs a
    comparison. The components are immutable, so the remembered value cannot go stale.
    """

    components: tuple[HeightField, ...] = ()
    water_depth: float = 0.0
    _scalars: tuple = field(init=False, repr=False)
    _last: list = field(init=False, repr=False)
    #: The components encoded for the compiled laws (:mod:`ploughsim.laws.terrain`), one
    #: row each (a level plane for a bed without components); no rows when a component
    #: has no encoding.
    table: np.ndarray = field(init=False, repr=False, compare=False)
    _encodable: bool = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        components = tuple(self.components)
        for component in components:
            require(
                isinstance(component, HeightField),
                f"components must be height fields, got {type(component).__name__}",
            )
        require(
            math.isfinite(self.water_depth) and self.water_depth >= 0.0,
            f"water_depth must be at least 0 m, got {self.water_depth!r} m",
        )
        object.__setattr__(self, "components", components)
        # bound methods looked up once, not per call
        object.__setattr__(self, "_scalars", tuple(c._scalar for c in components))
        object.__setattr__(self, "_last", [math.nan, math.nan, (0.0, 0.0, 0.0)])
        rows = [component.encoded() for component in components]
        encodable = all(row is not None for row in rows)
        if not encodable:
            table = np.zeros((0, ROW_WIDTH))
        else:  # a bed without components is the level plane z = 0
            table = np.array(rows, dtype=float) if rows else plane_row(0.0, 0.0)[None, :]
        object.__setattr__(self, "_encodable", encodable)
        object.__setattr__(self, "table", table)

    @property
    def submerged(self) -> bool:
        """True when there is water above the bed (buoyancy, pore-pressure effects)."""
        return self.water_depth > 0.0

    @property
    def length_scale(self) -> float:
        return min((c.length_scale for c in self.components), default=math.inf)

    def local_water_depth(self, x, y):
        """Water depth above the bed at (x, y), :math:`d_0 - h(x, y)` [m]."""
        return self.water_depth - self.height(x, y)

    def _scalar(self, x: float, y: float) -> tuple[float, float, float]:
        last = self._last
        if x == last[0] and y == last[1]:
            return last[2]
        if self._encodable:
            result = terrain_point(self.table, x, y)
        else:
            height = slope_x = slope_y = 0.0
            for evaluate in self._scalars:  # type: ignore[attr-defined]
                value, along, across = evaluate(x, y)
                height += value
                slope_x += along
                slope_y += across
            result = (height, slope_x, slope_y)
        last[0], last[1], last[2] = x, y, result
        return result

    def _array(self, x, y):
        height = np.zeros_like(x)
        slope_x = np.zeros_like(x)
        slope_y = np.zeros_like(x)
        for component in self.components:
            value, along, across = component._array(x, y)
            height = height + value
            slope_x = slope_x + along
            slope_y = slope_y + across
        return height, slope_x, slope_y

    def maximum_slope(
        self,
        x_range: tuple[float, float],
        y_range: tuple[float, float] = (0.0, 0.0),
        spacing: float | None = None,
    ) -> SlopeExtremes:
        """Steepest slopes sampled on a regular grid over a rectangle.

        Parameters
        ----------
        x_range, y_range : (float, float)
            Extent sampled [m]; equal ends sample a line (default: the route, y = 0).
        spacing : float, optional
            Sampling step [m]. Default: a sixteenth of the shortest
            :attr:`~HeightField.length_scale` of the components (a sandwave side, a
            feature width, a grid cell), which finds a sinusoidal maximum within 0.5 %;
            a plane alone (infinite length scale) is sampled at the two ends.

        Returns
        -------
        SlopeExtremes

        Raises
        ------
        ValueError
            If the grid would exceed :data:`MAXIMUM_SAMPLES` points.
        """
        x_low, x_high = sorted(map(float, x_range))
        y_low, y_high = sorted(map(float, y_range))
        if spacing is None:
            spacing = self.length_scale / 16.0
        require(spacing > 0.0, f"spacing must be greater than 0 m, got {spacing!r} m")
        count_x = _count(x_high - x_low, spacing)
        count_y = _count(y_high - y_low, spacing)
        require(
            count_x * count_y <= MAXIMUM_SAMPLES,
            f"{count_x} x {count_y} samples at {spacing:g} m spacing exceed "
            f"{MAXIMUM_SAMPLES}; give a larger spacing or a smaller extent",
        )
        xs = np.linspace(x_low, x_high, count_x)
        ys = np.linspace(y_low, y_high, count_y)
        rows = max(1, _BLOCK // count_y)
        along = across = steepest = -1.0
        where = (x_low, y_low)
        for begin in range(0, count_x, rows):
            grid_x, grid_y = np.meshgrid(xs[begin : begin + rows], ys, indexing="ij")
            _, slope_x, slope_y = self._array(grid_x, grid_y)
            along = max(along, float(np.abs(slope_x).max()))
            across = max(across, float(np.abs(slope_y).max()))
            magnitude = np.hypot(slope_x, slope_y)
            index = np.unravel_index(int(np.argmax(magnitude)), magnitude.shape)
            if magnitude[index] > steepest:
                steepest = float(magnitude[index])
                where = (float(grid_x[index]), float(grid_y[index]))
        return SlopeExtremes(math.atan(along), math.atan(across), math.atan(steepest), where)


def _count(extent: float, spacing: float) -> int:
    if extent <= 0.0:
        return 1
    if math.isinf(spacing):
        return 2
    return int(math.ceil(extent / spacing)) + 1
