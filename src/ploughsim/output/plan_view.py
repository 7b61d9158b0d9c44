r"""The plan view of a run: the plough's track against its route and the vessel's track.

Three tracks in the horizontal plane (world x along the nominal route, y to port):

* the **route** the share should follow, ``[route] waypoints`` of the deck stored in the
  results (``attrs["deck"]``), its first and last segments extended to cover both tracks
  (the route is extended that way by :class:`ploughsim.control.route.Route` too);
* the **plough track**, the recorded share tip position ``position`` (x, y);
* the **vessel track**, the recorded tow point ``vessel_position`` (x, y), when recorded.

The tracks' offsets from the route are the signed cross-track distances of
:meth:`ploughsim.control.route.Route.station_and_offset` (port positive),
:math:`e = t_x (p_y - c_y) - t_y (p_x - c_x)` with :math:`\mathbf c` the closest route
point and :math:`\hat t` its segment's tangent. A route drawn to scale is a line a few
metres wide over a hundred metres, so the figure has two panels: the plan to scale (equal
axes) and the offsets against the route's station, magnified across.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ploughsim.control.route import Route


@dataclass(frozen=True)
class PlanTracks:
    """The three tracks of a run in the horizontal plane [m].

    Attributes
    ----------
    route
        (n, 2) route polyline: the waypoints with the end segments extended to cover
        the tracks.
    plough
        (m, 2) share tip track.
    vessel
        (m, 2) vessel tow point track, or None when the results carry none.
    plough_station, plough_offset
        (m,) station along the route [m] and signed offset (port positive) [m] of the
        plough track.
    vessel_station, vessel_offset
        The same for the vessel track, or None.
    """

    route: np.ndarray
    plough: np.ndarray
    vessel: np.ndarray | None
    plough_station: np.ndarray
    plough_offset: np.ndarray
    vessel_station: np.ndarray | None
    vessel_offset: np.ndarray | None


def route_of(dataset: xr.Dataset) -> Route:
    """The route of the deck stored with the results; the straight +x route if none."""
    try:
        deck = json.loads(str(dataset.attrs.get("deck", "")) or "{}")
        waypoints = deck["route"]["waypoints"]
        return Route(np.asarray(waypoints, float))
    except (ValueError, KeyError, TypeError):
        # No stored deck, or one without a route: the deck's default, straight along +x.
        return Route(np.array([[0.0, 0.0], [1.0, 0.0]]))


def _stations_and_offsets(route: Route, track: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    located = [route.station_and_offset(x, y)[:2] for x, y in track]
    values = np.array(located, float).reshape(-1, 2)
    return values[:, 0], values[:, 1]


def _finite_rows(points: np.ndarray) -> np.ndarray:
    return points[np.all(np.isfinite(points), axis=1)]


def plan_tracks(dataset: xr.Dataset, points: int | None = None) -> PlanTracks | None:
    """The tracks of ``dataset`` (module docstring), or None without a recorded position.

    ``points`` keeps every k-th record so that no track has more than that many points
    (a track in plan is smooth at the record period: 5 mm apart at 0.5 m/s and 10 ms,
    so a stride loses nothing one can see, and the offsets are found point by point).
    """
    if "position" not in dataset or "component" not in dataset["position"].dims:
        return None
    size = dataset.sizes.get("time", 0)
    if points is not None and size > points:
        dataset = dataset.isel(time=slice(None, None, math.ceil(size / points)))
    position = dataset["position"].transpose("time", "component").values
    plough = _finite_rows(np.asarray(position, float)[:, :2])
    if plough.shape[0] == 0:
        return None
    vessel = None
    if "vessel_position" in dataset and "component" in dataset["vessel_position"].dims:
        vessel_values = dataset["vessel_position"].transpose("time", "component").values
        vessel = _finite_rows(np.asarray(vessel_values, float)[:, :2])
        vessel = vessel if vessel.shape[0] else None
    route = route_of(dataset)
    plough_station, plough_offset = _stations_and_offsets(route, plough)
    vessel_station = vessel_offset = None
    if vessel is not None:
        vessel_station, vessel_offset = _stations_and_offsets(route, vessel)
    stations = np.concatenate([plough_station, *([] if vessel is None else [vessel_station])])
    # The route from the first to the last station either track reaches, through every
    # waypoint in between (point_at extends the end segments).
    first, last = float(stations.min()), float(stations.max())
    chords = np.diff(route.waypoints, axis=0)
    corners = np.cumsum(np.hypot(chords[:, 0], chords[:, 1]))[:-1]
    inner = [s for s in corners if first < s < last]
    polyline = np.array([route.point_at(s) for s in (first, *inner, last)])
    return PlanTracks(
        polyline, plough, vessel, plough_station, plough_offset, vessel_station, vessel_offset
    )


#: Colours of the three tracks, the same in the PNG and in the report.
ROUTE_COLOUR, PLOUGH_COLOUR, VESSEL_COLOUR = "#555555", "#c0392b", "#1f4e9c"
