r"""Report bed slopes steeper than the plough can hold.

The plough's limits (:func:`ploughsim.terrain.slope_limits`): along the route it slides
back when :math:`\tan\alpha > \mu` (more with the tow force holding it); across the route
the uphill skid unloads when :math:`\tan\beta > (b/2)/h_{cg}`, with :math:`b` the track
between the skid shoes and :math:`h_{cg}` the height of the centre of gravity above the
skids' contact plane. The bed is sampled where the plough will run: from the share tip at
the start to the skids at the end, on the route centre line (y = 0) and across the track.
The results are reported (events of the run, lines of ``ploughsim check``), not refused:
the share's hold on the soil, which these limits ignore, may keep the plough in place.
"""

from __future__ import annotations

import math


def slope_warnings(model, start_x: float = 0.0, tow_force: float = 0.0) -> list[str]:
    """Messages for slopes on the run's path beyond the plough's limits (empty if none).

    ``start_x`` is the share tip's x at the start [m]. ``tow_force`` [N] raises the
    longitudinal limit (the towline holding the plough); the default, 0, reports what the
    plough cannot hold on its own, which is what matters when the line goes slack or the
    slope runs downhill.
    """
    from ploughsim.terrain import slope_limits

    geometry = model.geometry
    shoe = geometry.pivot + geometry.hinges[0] + geometry.shoe_centres[0]
    track = 2.0 * float(shoe[1])
    weight = geometry.total_submerged_weight
    body_cg = geometry.body.centre_of_gravity
    # the body dominates; the skid contact plane is the bed, D above the tip
    cg_height = float(body_cg[2]) - model.control.target_depth
    limits = slope_limits(
        weight, model.skids.friction_coefficient, track, max(cg_height, 1e-3), tow_force
    )
    travel = model.speed * model.solver.duration
    x_range = (start_x, start_x + float(shoe[0]) + travel)
    terrain = model.seabed.terrain
    try:
        extremes = terrain.maximum_slope(x_range, (-track / 2.0, track / 2.0))
    except ValueError:  # too many samples on a long fine grid: sample the centre line
        extremes = terrain.maximum_slope(x_range)
    messages = []
    if abs(extremes.longitudinal) > limits.longitudinal:
        messages.append(
            f"seabed: a longitudinal slope of {math.degrees(abs(extremes.longitudinal)):.1f} deg "
            f"on the run's path exceeds the {math.degrees(limits.longitudinal):.1f} deg at which "
            "the plough slides when the towline is slack (tan alpha = mu)"
        )
    if abs(extremes.transverse) > limits.transverse:
        messages.append(
            f"seabed: a transverse slope of {math.degrees(abs(extremes.transverse)):.1f} deg "
            f"exceeds the {math.degrees(limits.transverse):.1f} deg at which the uphill skid "
            "unloads (tan beta = track / (2 h_cg))"
        )
    return messages
