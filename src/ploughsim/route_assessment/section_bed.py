r"""A section's seabed profile as the bed of its time-domain run (``route.dynamic_bed =
"profile"``).

The run tows along its own x axis; the section's route is unrolled onto it: the run's
point :math:`(x, y)` is the survey point

.. math:: \mathbf p(x, y) = \mathbf r(k_0 + x) + y\,\hat n(k_0 + x)

with :math:`\mathbf r(k)` the route at KP :math:`k`, :math:`k_0` the section's start
KP and :math:`\hat n` the route's left normal (to port, as the run's y). The deck's
``[seabed]`` (sandwaves, features, planes, bathymetry) is sampled there on a regular
grid (:data:`ALONG_SPACING` along, :data:`ACROSS_OFFSETS` across), written to a
temporary x, y, z file and given to the run as ``[seabed.bathymetry]`` (gridded,
bilinear; :class:`ploughsim.terrain.bathymetry.GriddedBathymetry`), heights relative to
the bed at the section's start. So sandwave crests, slopes along and across enter the
run. Beyond the route's ends the route runs straight on along its end segments.

Assumption: a bend is unrolled (the run is straight): the bed along and across the
route is right, the plough does not steer through the bend. A gridded bed has no
compiled law (docs/engine.md), so these runs are slower than on a plane.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ploughsim.build.terrain import build_seabed
from ploughsim.route_assessment.seabed_profile import deck_coordinates

#: Grid spacing along the run [m]: a tenth of the shortest sandwave length of interest
#: (tens of metres) and finer than the plough's skid-to-heel length (about 10 m).
ALONG_SPACING = 1.0
#: Offsets across the run [m]: wider than the plough's skids and heel (about 5 m).
ACROSS_OFFSETS = np.linspace(-20.0, 20.0, 9)
#: Grid behind the start [m] (heel and trench behind the share tip) and ahead of the
#: section's end, as a share of its length plus a length [-, m] (the run's duration margin
#: and the skids ahead of the share).
BEHIND = 50.0
AHEAD = (0.1, 100.0)


def profile_bed_changes(problem, section, folder: Path) -> dict:
    """Scenario changes that make the section's sampled profile the run's bed; the grid
    file is written into ``folder``."""
    deck = problem.scenario.deck
    route = problem.route
    along = np.arange(-BEHIND, section.length * (1 + AHEAD[0]) + AHEAD[1], ALONG_SPACING)
    kp = section.start_kp + along
    held = np.clip(kp, route.kp[0], route.kp[-1])
    east, north = route.position(held)
    tangent_east, tangent_north = route.tangent(held)
    east = east + tangent_east * (kp - held)
    north = north + tangent_north * (kp - held)
    # left normal (-t_n, t_e): the run's y to port
    points_east = east[:, None] - tangent_north[:, None] * ACROSS_OFFSETS[None, :]
    points_north = north[:, None] + tangent_east[:, None] * ACROSS_OFFSETS[None, :]
    x, y = deck_coordinates(deck, route, points_east, points_north)
    folder_of_deck = problem.scenario.source.parent if problem.scenario.source else Path.cwd()
    terrain = build_seabed(deck.seabed, folder_of_deck).terrain
    height = np.broadcast_to(terrain.evaluate(x.ravel(), y.ravel())[0], x.size).reshape(x.shape)
    start = int(np.argmin(np.abs(along)))
    height = height - height[start, ACROSS_OFFSETS.size // 2]
    grid_x, grid_y = np.meshgrid(along, ACROSS_OFFSETS, indexing="ij")
    path = folder / f"bed_{section.first}.csv"
    rows = np.column_stack([grid_x.ravel(), grid_y.ravel(), height.ravel()])
    np.savetxt(path, rows, delimiter=",", header="x,y,z", comments="", fmt="%.4f")
    return {
        "seabed.kind": None,
        "seabed.longitudinal_slope": 0.0,
        "seabed.transverse_slope": 0.0,
        "seabed.sandwaves": [],
        "seabed.features": [],
        "seabed.bathymetry": {"file": str(path)},
    }
