r"""Gridded bathymetry: bilinear interpolation of a surveyed bed with its analytic gradient.

Within a grid cell :math:`[x_i, x_{i+1}] \times [y_j, y_{j+1}]`, with
:math:`t = (x - x_i)/\Delta x_i` and :math:`r = (y - y_j)/\Delta y_j`,

.. math::

    h = (1-t)(1-r)\,h_{00} + t(1-r)\,h_{10} + (1-t)r\,h_{01} + tr\,h_{11},

    h_x = \frac{(1-r)(h_{10}-h_{00}) + r(h_{11}-h_{01})}{\Delta x_i},\qquad
    h_y = \frac{(1-t)(h_{01}-h_{00}) + t(h_{11}-h_{10})}{\Delta y_j} .

The height is continuous; the gradient is that of the bilinear patch and jumps across cell
edges (at an edge the cell above, to +x or +y, is used). Interpolation error for a smooth
bed: at most :math:`(\Delta x^2 |h_{xx}| + \Delta y^2 |h_{yy}|)/8`.

Outside the grid the position is clamped to the nearest edge: the height is the edge value
and the gradient component normal to that edge is zero (the tangential one continues), so
the bed is extended flat-outwards; at a corner both components are zero.

Readers give elevation positive up, in metres, on coordinates x (along the route) and y
(to port) in metres; :func:`read_bathymetry_netcdf` converts a depth (positive down).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ploughsim.terrain.base import HeightField, require

_METRES = {"m", "metre", "metres", "meter", "meters"}
#: Most grid nodes a bathymetry may have (a 2000 x 2000 grid): the scalar fast path keeps
#: the grid as Python floats, about 32 bytes a node, and gridding scattered points costs
#: more again; a finer request (``spacing = "1 mm"`` over a route) would exhaust memory.
MAXIMUM_GRID_NODES = 4_000_000


@dataclass(frozen=True, eq=False)
class GriddedBathymetry(HeightField):
    r"""Bed elevation on a rectilinear grid, interpolated bilinearly.

    Parameters
    ----------
    x : array_like, shape (nx,)
        Grid x coordinates [m], strictly increasing, at least 2.
    y : array_like, shape (ny,)
        Grid y coordinates [m], strictly increasing, at least 2.
    elevation : array_like, shape (nx, ny)
        Bed elevation, positive up [m]: ``elevation[i, j]`` is at ``(x[i], y[j])`` (the
        ``indexing="ij"`` layout of :func:`numpy.meshgrid`). All finite.

    Notes
    -----
    The fast scalar path keeps the grid as Python lists and finds the cell by arithmetic
    on a uniform axis (by bisection otherwise), so a point costs no numpy call.
    """

    x: np.ndarray
    y: np.ndarray
    elevation: np.ndarray
    _lists: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        x = np.array(self.x, dtype=float)
        y = np.array(self.y, dtype=float)
        elevation = np.array(self.elevation, dtype=float)
        for name, axis in (("x", x), ("y", y)):
            require(axis.ndim == 1 and axis.size >= 2, f"{name} must be 1-D with >= 2 values")
            require(bool(np.all(np.isfinite(axis))), f"{name} must be finite")
            require(bool(np.all(np.diff(axis) > 0.0)), f"{name} must increase strictly")
        require(
            elevation.shape == (x.size, y.size),
            f"elevation must have shape (len(x), len(y)) = ({x.size}, {y.size}), "
            f"got {elevation.shape}",
        )
        missing = int(np.count_nonzero(~np.isfinite(elevation)))
        require(missing == 0, f"elevation has {missing} missing (non-finite) values")
        for array in (x, y, elevation):
            array.setflags(write=False)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "elevation", elevation)
        object.__setattr__(self, "_lists", (_Axis(x), _Axis(y), elevation.ravel().tolist(), y.size))

    @property
    def length_scale(self) -> float:
        return float(min(np.diff(self.x).min(), np.diff(self.y).min()))

    def _scalar(self, x: float, y: float) -> tuple[float, float, float]:
        x_axis, y_axis, values, stride = self._lists
        i, t, x_inside = x_axis.locate(x)
        j, r, y_inside = y_axis.locate(y)
        base = i * stride + j
        h00, h01 = values[base], values[base + 1]
        h10, h11 = values[base + stride], values[base + stride + 1]
        height = (1.0 - t) * ((1.0 - r) * h00 + r * h01) + t * ((1.0 - r) * h10 + r * h11)
        slope_x = (
            ((1.0 - r) * (h10 - h00) + r * (h11 - h01)) / x_axis.widths[i] if x_inside else 0.0
        )
        slope_y = (
            ((1.0 - t) * (h01 - h00) + t * (h11 - h10)) / y_axis.widths[j] if y_inside else 0.0
        )
        return height, slope_x, slope_y

    def _array(self, x, y):
        i, t, x_inside = _locate_array(self.x, x)
        j, r, y_inside = _locate_array(self.y, y)
        grid = self.elevation
        h00, h01 = grid[i, j], grid[i, j + 1]
        h10, h11 = grid[i + 1, j], grid[i + 1, j + 1]
        height = (1.0 - t) * ((1.0 - r) * h00 + r * h01) + t * ((1.0 - r) * h10 + r * h11)
        slope_x = ((1.0 - r) * (h10 - h00) + r * (h11 - h01)) / np.diff(self.x)[i]
        slope_y = ((1.0 - t) * (h01 - h00) + t * (h11 - h10)) / np.diff(self.y)[j]
        return height, np.where(x_inside, slope_x, 0.0), np.where(y_inside, slope_y, 0.0)


class _Axis:
    """One grid axis as Python floats, for the scalar path."""

    __slots__ = ("first", "last", "nodes", "widths", "cells", "uniform", "inverse_step")

    def __init__(self, nodes: np.ndarray) -> None:
        self.nodes = nodes.tolist()
        self.first, self.last = self.nodes[0], self.nodes[-1]
        self.widths = np.diff(nodes).tolist()
        self.cells = len(self.widths)
        step = (self.last - self.first) / self.cells
        self.uniform = bool(np.allclose(np.diff(nodes), step, rtol=1e-12, atol=0.0))
        self.inverse_step = 1.0 / step

    def locate(self, value: float) -> tuple[int, float, bool]:
        """Cell index, fraction in [0, 1] across it, and whether ``value`` is inside."""
        if value <= self.first:
            return 0, 0.0, value == self.first
        if value >= self.last:
            return self.cells - 1, 1.0, False
        if self.uniform:
            index = min(int((value - self.first) * self.inverse_step), self.cells - 1)
        else:
            index = bisect.bisect_right(self.nodes, value) - 1
        fraction = (value - self.nodes[index]) / self.widths[index]
        # rounding in the uniform index can leave the fraction a hair outside [0, 1]
        return index, min(max(fraction, 0.0), 1.0), True


def _locate_array(nodes: np.ndarray, values: np.ndarray):
    clamped = np.clip(values, nodes[0], nodes[-1])
    index = np.clip(np.searchsorted(nodes, clamped, side="right") - 1, 0, nodes.size - 2)
    fraction = (clamped - nodes[index]) / (nodes[index + 1] - nodes[index])
    inside = (values >= nodes[0]) & (values < nodes[-1])
    return index, fraction, inside


# -- readers ------------------------------------------------------------------------------
def read_bathymetry_netcdf(path: str | Path, variable: str | None = None) -> GriddedBathymetry:
    """Read a gridded bed from a NetCDF file with :mod:`xarray`.

    Parameters
    ----------
    path : str or Path
        NetCDF file.
    variable : str, optional
        Data variable to read. Default: ``elevation``, else ``depth``, else the only data
        variable on the x and y dimensions.

    Returns
    -------
    GriddedBathymetry

    Notes
    -----
    Requirements: 1-D coordinates named ``x`` and ``y`` in metres (a ``units`` attribute,
    if present, must be metres; geographic lon/lat grids must be projected first); the
    variable on dimensions ``(x, y)`` in either order (other dimensions of length 1 are
    dropped); values in metres. Elevation is positive up. A variable named ``depth``, or
    with attribute ``positive = "down"``, is a depth, positive down, and is negated.
    Decreasing coordinates are sorted. Missing values (NaN, fill values) are refused.
    """
    import xarray

    path = Path(path)
    with xarray.open_dataset(path) as dataset:
        if variable is None:
            variable = _default_variable(dataset, path)
        if variable not in dataset.data_vars:
            found = sorted(map(str, dataset.data_vars))
            raise ValueError(f"{path.name}: no variable {variable!r}; found {found}")
        data = dataset[variable]
        data = data.squeeze([name for name in data.dims if data.sizes[name] == 1])
        if set(data.dims) != {"x", "y"}:
            raise ValueError(
                f"{path.name}: {variable!r} must be on dimensions (x, y), got {tuple(data.dims)}"
            )
        for name in ("x", "y", variable):
            source = data if name == variable else data[name]
            units = str(source.attrs.get("units", "m")).strip().lower()
            if units not in _METRES:
                raise ValueError(f"{path.name}: {name!r} must be in metres, got units {units!r}")
        _check_node_count(data.sizes["x"], data.sizes["y"], path)
        data = data.sortby("x").sortby("y").transpose("x", "y").load()
        elevation = np.asarray(data.values, dtype=float)
        if variable.lower() == "depth" or str(data.attrs.get("positive", "")).lower() == "down":
            elevation = -elevation
        missing = int(np.count_nonzero(~np.isfinite(elevation)))
        if missing:
            raise ValueError(f"{path.name}: {variable!r} has {missing} missing values")
        return GriddedBathymetry(data["x"].values, data["y"].values, elevation)


def _default_variable(dataset, path: Path) -> str:
    for name in ("elevation", "depth"):
        if name in dataset.data_vars:
            return name
    candidates = [
        str(name) for name, item in dataset.data_vars.items() if {"x", "y"} <= set(item.dims)
    ]
    if len(candidates) != 1:
        raise ValueError(
            f"{path.name}: give the variable to read; candidates on (x, y): {candidates}"
        )
    return candidates[0]


def read_bathymetry_xyz(path: str | Path, spacing: float | None = None) -> GriddedBathymetry:
    r"""Read scattered ``x, y, z`` soundings and grid them.

    Parameters
    ----------
    path : str or Path
        Text file, one point a line: x, y, z in metres, comma or white-space separated,
        z the elevation positive up. An optional first line of column names picks the
        columns ``x``, ``y`` and ``z`` (or ``elevation``; a column ``depth`` is positive
        down and negated); without names the first three columns are used.
    spacing : float, optional
        Grid spacing [m]. Default: points already on a full regular grid are used as they
        are; otherwise :math:`\sqrt{A/n}` for n points over a bounding box of area A
        (about one sounding per cell).

    Returns
    -------
    GriddedBathymetry

    Notes
    -----
    Gridding is :func:`scipy.interpolate.griddata` linear (barycentric on the Delaunay
    triangulation: exact for a plane inside the convex hull of the points); grid nodes
    outside the hull take the nearest sounding. The grid spans the bounding box.
    """
    from scipy.interpolate import griddata
    from scipy.spatial import QhullError

    path = Path(path)
    points = _read_points(path)
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    if spacing is None:
        on_grid = _as_regular_grid(x, y, z)
        if on_grid is not None:
            _check_node_count(on_grid[0].size, on_grid[1].size, path)
            return GriddedBathymetry(*on_grid)
    area = float(np.ptp(x) * np.ptp(y))
    if area <= 0.0 or _collinear(x, y):  # no triangle to interpolate in (Qhull would fail)
        raise ValueError(f"{path.name}: the points lie on a line; a grid needs an area")
    if spacing is None:
        spacing = math.sqrt(area / x.size)
    if not spacing > 0.0:
        raise ValueError(f"spacing must be greater than 0 m, got {spacing!r} m")
    count_x = max(2, round(np.ptp(x) / spacing) + 1)
    count_y = max(2, round(np.ptp(y) / spacing) + 1)
    _check_node_count(count_x, count_y, path, spacing)
    grid_x = np.linspace(x.min(), x.max(), count_x)
    grid_y = np.linspace(y.min(), y.max(), count_y)
    nodes_x, nodes_y = np.meshgrid(grid_x, grid_y, indexing="ij")
    try:
        elevation = griddata((x, y), z, (nodes_x, nodes_y), method="linear")
    except QhullError as error:  # degenerate beyond collinearity (all but a few repeated)
        first_line = str(error).strip().splitlines()[0][:80]
        raise ValueError(f"{path.name}: cannot triangulate the points ({first_line})") from None
    outside = ~np.isfinite(elevation)
    if outside.any():
        elevation[outside] = griddata(
            (x, y), z, (nodes_x[outside], nodes_y[outside]), method="nearest"
        )
    return GriddedBathymetry(grid_x, grid_y, elevation)


def _check_node_count(count_x: float, count_y: float, path: Path, spacing=None) -> None:
    nodes = float(count_x) * float(count_y)
    if nodes > MAXIMUM_GRID_NODES:
        asked = "" if spacing is None else f" at a spacing of {spacing:g} m"
        raise ValueError(
            f"{path.name}: the grid{asked} would have {nodes:.3g} nodes; at most "
            f"{MAXIMUM_GRID_NODES:.0e} are allowed (give a coarser spacing)"
        )


def _collinear(x: np.ndarray, y: np.ndarray) -> bool:
    """Whether every point lies on one line (no triangle to grid from), within rounding."""
    centred = np.column_stack([x - x.mean(), y - y.mean()])
    singular = np.linalg.svd(centred, compute_uv=False)
    return bool(singular[-1] <= 1e-9 * singular[0])


def sounding_conflicts(points: np.ndarray) -> int:
    """Number of positions sounded more than once with different heights.

    Gridding keeps one of them without saying which: :func:`ploughsim.preconditions`
    warns about them.
    """
    _, inverse = np.unique(points[:, :2], axis=0, return_inverse=True)
    inverse = inverse.ravel()
    low = np.full(inverse.max() + 1, np.inf)
    high = np.full(inverse.max() + 1, -np.inf)
    np.minimum.at(low, inverse, points[:, 2])
    np.maximum.at(high, inverse, points[:, 2])
    return int(np.count_nonzero(high > low))


def read_points(path: str | Path) -> np.ndarray:
    """The x, y, z soundings of a text bathymetry file, shape (n, 3) [m], z up."""
    return _read_points(Path(path))


def _read_points(path: Path) -> np.ndarray:
    lines = [line.strip() for line in path.read_text(encoding="utf-8").splitlines()]
    lines = [line for line in lines if line and not line.startswith("#")]
    if not lines:
        raise ValueError(f"{path.name}: no points")
    delimiter = "," if "," in lines[0] else None
    first = [item.strip().lower() for item in lines[0].split(delimiter)]
    columns, sign = [0, 1, 2], 1.0
    if not _numeric(first):
        names = {name: index for index, name in enumerate(first)}
        height = next((name for name in ("z", "elevation", "depth") if name in names), None)
        if "x" not in names or "y" not in names or height is None:
            raise ValueError(f"{path.name}: columns must be named x, y and z (or elevation, depth)")
        columns = [names["x"], names["y"], names[height]]
        sign = -1.0 if height == "depth" else 1.0
        lines = lines[1:]
    try:
        rows = [[float(line.split(delimiter)[index]) for index in columns] for line in lines]
    except (ValueError, IndexError) as error:
        # the reason, not the line: a deck may point at any file
        reason = "a missing column" if isinstance(error, IndexError) else "a cell not a number"
        raise ValueError(f"{path.name}: cannot read the points ({reason})") from None
    points = np.array(rows, dtype=float).reshape(-1, 3)
    if points.shape[0] < 3 or not np.all(np.isfinite(points)):
        raise ValueError(f"{path.name}: need at least 3 finite points")
    points[:, 2] *= sign
    return points


def _numeric(items: list[str]) -> bool:
    try:
        [float(item) for item in items]
    except ValueError:
        return False
    return True


def _as_regular_grid(x: np.ndarray, y: np.ndarray, z: np.ndarray):
    """``(x, y, elevation)`` if the points are every node of a grid once, else ``None``."""
    unique_x, index_x = np.unique(x, return_inverse=True)
    unique_y, index_y = np.unique(y, return_inverse=True)
    if unique_x.size < 2 or unique_y.size < 2 or x.size != unique_x.size * unique_y.size:
        return None
    elevation = np.full((unique_x.size, unique_y.size), np.nan)
    elevation[index_x, index_y] = z
    if not np.all(np.isfinite(elevation)):
        return None  # a node repeated and another missing
    return unique_x, unique_y, elevation
