r"""The deck's seabed sampled along the route: height, slopes along and across, reference.

The route's survey coordinates map to the deck's x, y by subtracting ``route.origin``
(default the route's first point), so the sandwave trains, planes, features and
bathymetry of ``[seabed]`` are those the route crosses. At each station with route
direction :math:`\hat t` and :math:`\hat n` its left normal (to port), the slopes are
:math:`\tan\alpha = \nabla h\cdot\hat t` along and :math:`\tan\beta = \nabla h\cdot\hat n`
across.

The depth of lowering (DoL) is measured from a reference level :math:`h_r`: the mean
bed over ``route.reference_window`` (``mean_seabed``, a moving quadratic fit) or the
bedform troughs (``bedform_troughs``, a level below the mobile bedforms); see
:func:`reference_level`. The share must then cut
:math:`D = \mathrm{DoL} + (h - h_r)` below the local bed, and a cut :math:`D` gives
:math:`\mathrm{DoL} = D - (h - h_r)`. On a flat bed :math:`h_r = h` and DoL is the share
depth.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.ndimage import minimum_filter1d
from scipy.signal import savgol_filter

from ploughsim.build.terrain import build_seabed
from ploughsim.deck.errors import DeckError
from ploughsim.route_assessment.geometry import RouteLine
from ploughsim.terrain.bathymetry import GriddedBathymetry


@dataclass(frozen=True)
class SeabedProfile:
    """Seabed along the stations: height [m], slope angles along and across [rad],
    reference level [m], and the deck x, y of each station [m]."""

    height: np.ndarray
    slope_along: np.ndarray
    slope_across: np.ndarray
    reference: np.ndarray
    x: np.ndarray
    y: np.ndarray

    @property
    def height_above_reference(self) -> np.ndarray:
        """:math:`h - h_r` [m]: extra cut needed for the DoL below the reference."""
        return self.height - self.reference


def _check_on_bathymetry(terrain, x: np.ndarray, y: np.ndarray, kp: np.ndarray) -> None:
    for component in terrain.components:
        if not isinstance(component, GriddedBathymetry):
            continue
        outside = (
            (x < component.x[0])
            | (x > component.x[-1])
            | (y < component.y[0])
            | (y > component.y[-1])
        )
        if np.any(outside):
            first, last = kp[outside][0], kp[outside][-1]
            raise DeckError(
                [
                    (
                        "route.geometry",
                        f"the route leaves the bathymetry grid of seabed.bathymetry.file between "
                        f"KP {first:.1f} m and KP {last:.1f} m ({int(outside.sum())} stations); "
                        f"check route.origin or the grid",
                    )
                ]
            )


def deck_coordinates(deck, route: RouteLine, easting, northing):
    """The deck's x, y [m] of survey points: less ``route.origin`` (default the route's
    first point)."""
    origin = deck.route.origin
    if origin is None:
        origin = (route.easting[0], route.northing[0])
    return np.asarray(easting) - origin[0], np.asarray(northing) - origin[1]


def sample_seabed(deck, folder: Path, route: RouteLine, kp: np.ndarray) -> SeabedProfile:
    """The deck's seabed at the station KPs ``kp`` [m] of ``route``.

    Raises
    ------
    DeckError
        Naming ``route.geometry`` when a station lies off a bathymetry grid, or the
        seabed key when the terrain cannot be built.
    """
    keys = deck.route
    easting, northing = route.position(kp)
    x, y = deck_coordinates(deck, route, easting, northing)
    terrain = build_seabed(deck.seabed, folder).terrain
    _check_on_bathymetry(terrain, x, y, kp)
    height, gradient_x, gradient_y = terrain.evaluate(x, y)
    height = np.broadcast_to(height, kp.shape).astype(float)
    tangent_x, tangent_y = route.tangent(kp)
    along = np.arctan(gradient_x * tangent_x + gradient_y * tangent_y)
    across = np.arctan(-gradient_x * tangent_y + gradient_y * tangent_x)
    return SeabedProfile(height, along, across, reference_level(height, kp, keys), x, y)


def reference_level(height: np.ndarray, kp: np.ndarray, keys) -> np.ndarray:
    """The DoL reference level at each station [m].

    The mean seabed is a moving quadratic fit over the window (Savitzky-Golay): it
    averages bedforms shorter than the window out but follows slopes and their bends,
    which a moving average would cut across. The trough level is that mean plus the
    moving minimum of the bed's departure from it.
    """
    spacing = float(np.median(np.diff(kp))) if kp.size > 1 else 1.0
    window = int(round(keys.reference_window / spacing)) | 1  # odd, centred
    if window < 5 or kp.size < window:
        mean = np.full(height.shape, float(np.mean(height))) if kp.size < window else height
    else:
        mean = savgol_filter(height, window, 2, mode="interp")
    if keys.dol_reference == "mean_seabed":
        return mean
    return mean + minimum_filter1d(height - mean, max(window, 1), mode="nearest")
