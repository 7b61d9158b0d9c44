r"""The seabed along the towed range as the bed of its time-domain run
(``route.dynamic_bed = "profile"``).

The run's point :math:`(x, y)` is the survey point of the run frame
(:class:`ploughsim.route_assessment.run_frame.RunFrame`: the route's point at the tow's
start KP on the tip's start, its heading there along x). The deck's ``[seabed]``
(sandwaves, features, planes, bathymetry) is sampled on a regular grid of the run's x, y
(:data:`ALONG_SPACING` along, :data:`ACROSS_SPACING` across, covering the route over the
range and :data:`ACROSS_MARGIN` either side of it), written to a temporary NetCDF file
and given to the run as ``[seabed.bathymetry]`` (gridded, bilinear;
:class:`ploughsim.terrain.bathymetry.GriddedBathymetry`), heights relative to the bed at
the tip's start. So sandwave crests, slopes along and across, and the bed under a bend
enter the run. Beyond the route's ends the route runs straight on along its end
segments.

A gridded bed has no compiled law (docs/engine.md), so these runs are slower than on a
plane.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ploughsim.build.terrain import build_seabed
from ploughsim.route_assessment.seabed_profile import deck_coordinates

#: Grid spacing along the run [m]: a tenth of the shortest sandwave length of interest
#: (tens of metres) and finer than the plough's skid-to-heel length (about 10 m).
ALONG_SPACING = 1.0
#: Grid spacing across the run [m]: the plough's skids and heel (about 5 m apart) span it.
ACROSS_SPACING = 5.0
#: Grid beyond the route either side [m]: wider than the plough's skids and heel and a
#: steering error.
ACROSS_MARGIN = 20.0
#: Grid behind the tip's start [m] (heel and trench behind the share tip) and ahead of
#: the range's end, as a share of its length plus a length [-, m] (the run's duration
#: margin and the skids ahead of the share).
BEHIND = 50.0
AHEAD = (0.1, 100.0)


def profile_bed_changes(problem, stretch, frame, folder: Path) -> dict:
    """Scenario changes that make the seabed along ``stretch`` (in ``frame``) the run's
    bed; the grid file is written into ``folder``."""
    deck = problem.scenario.deck
    kps = stretch.start_kp + np.arange(
        -BEHIND, stretch.length * (1 + AHEAD[0]) + AHEAD[1], ALONG_SPACING
    )
    route_x, route_y = frame.point_of_kp(kps)
    along = np.arange(route_x.min(), route_x.max() + ALONG_SPACING, ALONG_SPACING)
    low = np.floor((route_y.min() - ACROSS_MARGIN) / ACROSS_SPACING) * ACROSS_SPACING
    high = np.ceil((route_y.max() + ACROSS_MARGIN) / ACROSS_SPACING) * ACROSS_SPACING
    across = np.arange(low, high + 0.5 * ACROSS_SPACING, ACROSS_SPACING)
    grid_x, grid_y = np.meshgrid(along, across, indexing="ij")
    x, y = deck_coordinates(deck, problem.route, *frame.from_run(grid_x, grid_y))
    folder_of_deck = problem.scenario.source.parent if problem.scenario.source else Path.cwd()
    terrain = build_seabed(deck.seabed, folder_of_deck).terrain
    height = np.broadcast_to(terrain.evaluate(x.ravel(), y.ravel())[0], x.size).reshape(x.shape)
    start_x, start_y = deck_coordinates(deck, problem.route, *frame.from_run(frame.start_x, 0.0))
    height = height - float(
        np.ravel(terrain.evaluate(np.array([start_x]), np.array([start_y]))[0])[0]
    )
    path = folder / "bed.nc"
    grid = xr.Dataset(
        {"elevation": (("x", "y"), height, {"units": "m"})},
        coords={"x": ("x", along, {"units": "m"}), "y": ("y", across, {"units": "m"})},
    )
    grid.to_netcdf(path)
    return {
        "seabed.kind": None,
        "seabed.longitudinal_slope": 0.0,
        "seabed.transverse_slope": 0.0,
        "seabed.sandwaves": [],
        "seabed.features": [],
        "seabed.bathymetry": {"file": str(path)},
    }
