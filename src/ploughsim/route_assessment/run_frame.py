r"""The frame of the dynamic tow: the route's plan placed on the run's x, y axes.

A time-domain run tows along its own x axis from where the steady state puts the share
tip, :math:`(x_0, 0)` (:math:`x_0 < 0`: the towline's layback behind the vessel at
x = towline length). The route is placed so that its point at the tow's start KP
:math:`k_0` is the tip's start and its heading there :math:`\theta_0` is the run's x:

.. math:: \mathbf p_{run} = R(-\theta_0)\,(\mathbf p_{survey} - \mathbf r(k_0))
          + (x_0, 0)

(:math:`R` the plan rotation, :math:`\mathbf r(k)` the route in easting, northing). A
straight route is then the run's x axis, KP :math:`k_0 + (x - x_0)`. Through a bend the
route leaves the axis: the vessel follows it in plan and the plough steers along it
(:mod:`ploughsim.route_assessment.dynamic`). Everything keyed along the tow (soil
boundaries, the depth servo's schedule, the station edges the rows are reduced to) is
keyed by the x of the route's point at its KP, :func:`RunFrame.x_of_kp`, the x at which
a tip that follows the route crosses it: so the route must advance in x, turning less
than 90 degrees from its heading at the start (:data:`LARGEST_TURN`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ploughsim.deck.errors import DeckError

#: Largest turn of the route from its heading at the tow's start [rad]: beyond it the
#: route would not advance in the run's x, the key of everything along the tow.
LARGEST_TURN = np.radians(80.0)
#: Turn over the towed range above which the plough steers along the route [rad]: below
#: 0.1 deg the route is towed straight (a fixed steering frame, as the deck's), the
#: sideways error over a 10 km tow some metres at most.
STRAIGHT_TURN = np.radians(0.1)


@dataclass(frozen=True)
class RunFrame:
    """The route (:class:`ploughsim.route_assessment.geometry.RouteLine`) placed with its
    point at ``start_kp`` [m] on the tip's start ``(start_x, 0)`` [m], heading along x."""

    route: object
    start_kp: float
    start_x: float

    @property
    def heading(self) -> float:
        """The route's heading at the start, from east anticlockwise [rad]."""
        east, north = self.route.tangent(self.start_kp)
        return float(np.arctan2(north, east))

    def to_run(self, easting, northing) -> tuple[np.ndarray, np.ndarray]:
        """Run x, y [m] of survey points (easting, northing) [m]."""
        east0, north0 = self.route.position(self.start_kp)
        cosine, sine = np.cos(self.heading), np.sin(self.heading)
        east, north = np.asarray(easting) - east0, np.asarray(northing) - north0
        return self.start_x + cosine * east + sine * north, -sine * east + cosine * north

    def from_run(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Survey easting, northing [m] of run points (x, y) [m]."""
        east0, north0 = self.route.position(self.start_kp)
        cosine, sine = np.cos(self.heading), np.sin(self.heading)
        along, across = np.asarray(x) - self.start_x, np.asarray(y)
        return east0 + cosine * along - sine * across, north0 + sine * along + cosine * across

    def point_of_kp(self, kp) -> tuple[np.ndarray, np.ndarray]:
        """Run x, y [m] of the route at ``kp`` [m]; straight on beyond its ends."""
        kp = np.asarray(kp, dtype=float)
        route = self.route
        held = np.clip(kp, route.kp[0], route.kp[-1])
        east, north = route.position(held)
        tangent_east, tangent_north = route.tangent(held)
        east = east + tangent_east * (kp - held)
        north = north + tangent_north * (kp - held)
        return self.to_run(east, north)

    def x_of_kp(self, kp) -> np.ndarray:
        """Run x [m] of the route at ``kp`` [m]: where a tip on the route crosses it."""
        return self.point_of_kp(kp)[0]

    def turn(self, first_kp: float, last_kp: float) -> float:
        """Largest turn of the route from its start heading between two KPs [rad]."""
        route = self.route
        inside = route.kp[(route.kp > first_kp) & (route.kp < last_kp)]
        kps = np.concatenate([[first_kp], inside, [last_kp]])
        east, north = route.tangent(kps[:-1] + 0.5 * np.diff(kps))
        turns = np.arctan2(north, east) - self.heading
        return float(np.max(np.abs(np.angle(np.exp(1j * turns)))))

    def check_advances(self, first_kp: float, last_kp: float) -> None:
        """Refuse a towed range whose route turns :data:`LARGEST_TURN` or more."""
        turn = self.turn(first_kp, last_kp)
        if turn >= LARGEST_TURN:
            raise DeckError(
                [
                    (
                        "route.dynamic_kp_range",
                        f"the route turns {np.degrees(turn):.0f} deg from its heading at "
                        f"KP {first_kp:g} m within the towed range (up to KP {last_kp:g} m); "
                        f"the dynamic tow needs less than {np.degrees(LARGEST_TURN):.0f} deg: "
                        "tow the range in parts",
                    )
                ]
            )
