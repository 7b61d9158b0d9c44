r"""Planned routes (polylines in the horizontal plane) and the tow vessel's track along one.

Frames and signs: world x along the nominal route, y to port; headings
:math:`\psi = \operatorname{atan2}(\Delta y, \Delta x)` are measured from +x, positive
towards port (anticlockwise seen from above), in :math:`(-\pi, \pi]`. The cross-track
error is **positive when the point lies to port** (left) of the route, looking along the
direction of travel:

.. math:: e = \hat t \times (\mathbf p - \mathbf c) \cdot \hat z
          = t_x (p_y - c_y) - t_y (p_x - c_x)

with :math:`\mathbf c` the closest point of the route and :math:`\hat t` the unit tangent
of its segment. This is the signed distance used by line-of-sight and Stanley-type path
following (Fossen 2021, guidance chapter; here with port positive).

The first segment is extended backwards and the last one forwards without limit, so a
point before the start gets a negative station and one past the end a station beyond
the route length, both with the true perpendicular offset (the plough starts behind the
first waypoint, and may run past the last).

References
----------
Fossen, T. I. (2021) *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.,
Wiley, chapter 'Guidance Systems' (path following: cross-track error, line-of-sight
guidance, circular arcs between straight lines).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def wrap_angle(angle: float) -> float:
    """Angle wrapped to :math:`(-\\pi, \\pi]` [rad]."""
    wrapped = math.remainder(float(angle), 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


@dataclass(frozen=True, eq=False)
class Route:
    """A polyline route through ``waypoints`` (n >= 2, shape (n, 2)) [m].

    Consecutive waypoints must differ. ``Route.straight()`` is the default route: the
    world x axis, travelled towards +x.
    """

    waypoints: np.ndarray
    _starts: np.ndarray = field(init=False, repr=False)
    _tangents: np.ndarray = field(init=False, repr=False)
    _lengths: np.ndarray = field(init=False, repr=False)
    _stations: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        points = np.array(self.waypoints, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 2:
            raise ValueError(f"waypoints must have shape (n >= 2, 2), got {points.shape}")
        if not np.all(np.isfinite(points)):
            raise ValueError("waypoints must be finite")
        chords = np.diff(points, axis=0)
        lengths = np.hypot(chords[:, 0], chords[:, 1])
        if np.any(lengths <= 0.0):
            raise ValueError("consecutive waypoints must differ")
        points.setflags(write=False)
        object.__setattr__(self, "waypoints", points)
        object.__setattr__(self, "_starts", points[:-1])
        object.__setattr__(self, "_tangents", chords / lengths[:, None])
        object.__setattr__(self, "_lengths", lengths)
        object.__setattr__(self, "_stations", np.concatenate([[0.0], np.cumsum(lengths)]))

    @classmethod
    def straight(cls, length: float = 1.0e5, start=(0.0, 0.0), heading: float = 0.0) -> Route:
        """A straight route from ``start`` along ``heading`` [rad] (default: +x)."""
        start = np.asarray(start, float)
        end = start + length * np.array([math.cos(heading), math.sin(heading)])
        return cls(np.array([start, end]))

    @property
    def length(self) -> float:
        """Total length along the polyline [m]."""
        return float(self._stations[-1])

    @property
    def segments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Segment starts (n, 2), unit tangents (n, 2) and lengths (n,) [m], read-only:
        what :meth:`station_and_offset` measures against (the compiled rows take them)."""
        return self._starts, self._tangents, self._lengths

    @property
    def segment_count(self) -> int:
        return len(self._lengths)

    @property
    def segment_headings(self) -> np.ndarray:
        """Heading of every segment [rad]."""
        return np.arctan2(self._tangents[:, 1], self._tangents[:, 0])

    def station_and_offset(self, x: float, y: float) -> tuple[float, float, float, int]:
        """Closest point of the route to (x, y).

        Returns
        -------
        distance_along : float
            Station of the closest point from the first waypoint [m] (negative before
            the start, beyond :attr:`length` past the end: the end segments extend).
        cross_track_error : float
            Signed distance to the route, port (left of travel) positive [m].
        path_heading : float
            Heading of the route at the closest point [rad] (that of its segment; at a
            corner, that of the segment the point is closest to, the earlier on a tie).
        segment_index : int
            Index of that segment (0 to n - 2).
        """
        point = np.array([x, y], dtype=float)
        best = (math.inf, 0.0, 0.0, 0)
        last = self.segment_count - 1
        for index in range(self.segment_count):
            relative = point - self._starts[index]
            tangent = self._tangents[index]
            along = float(relative @ tangent)
            if index > 0:
                along = max(along, 0.0)
            if index < last:
                along = min(along, float(self._lengths[index]))
            offset_vector = relative - along * tangent
            distance = float(math.hypot(*offset_vector))
            if distance < best[0] - 1e-12:
                sign_side = tangent[0] * relative[1] - tangent[1] * relative[0]
                signed = math.copysign(distance, sign_side) if distance > 0 else 0.0
                best = (distance, float(self._stations[index] + along), signed, index)
        _, station, signed, index = best
        heading = math.atan2(self._tangents[index, 1], self._tangents[index, 0])
        return station, signed, heading, index

    def _segment_at(self, distance: float) -> int:
        index = int(np.searchsorted(self._stations, distance, side="right")) - 1
        return min(max(index, 0), self.segment_count - 1)

    def point_at(self, distance: float) -> np.ndarray:
        """Point at a station [m] (straight extrapolation beyond either end), shape (2,)."""
        index = self._segment_at(distance)
        along = distance - self._stations[index]
        return self._starts[index] + along * self._tangents[index]

    def heading_at(self, distance: float) -> float:
        """Route heading at a station [rad] (the segment's; at a corner, the next one's)."""
        tangent = self._tangents[self._segment_at(distance)]
        return math.atan2(tangent[1], tangent[0])

    def shifted(self, offset: float) -> Route:
        """The route moved sideways by ``offset`` [m] (port positive), corners mitred.

        Each segment is moved along its left normal; adjacent moved segments are joined
        at the intersection of their lines (for a U-turn-free polyline).
        """
        normals = np.column_stack([-self._tangents[:, 1], self._tangents[:, 0]])
        points = [self.waypoints[0] + offset * normals[0]]
        for index in range(1, self.segment_count):
            t0, t1 = self._tangents[index - 1], self._tangents[index]
            bisector = normals[index - 1] + normals[index]
            scale = offset / (1.0 + float(t0 @ t1))  # |n0 + n1|^2 / 2 = 1 + cos(turn)
            points.append(self.waypoints[index] + scale * bisector)
        points.append(self.waypoints[-1] + offset * normals[-1])
        return Route(np.array(points))


@dataclass(frozen=True, eq=False)
class _Piece:
    """A straight line or circular arc of a rounded track, from station ``start``."""

    start: float
    length: float
    origin: np.ndarray  # line: first point; arc: centre
    heading: float  # heading at the start of the piece [rad]
    radius: float = 0.0  # 0 for a line
    turn: float = 0.0  # +1 turning to port (anticlockwise), -1 to starboard


class VesselTrack:
    r"""The tow vessel's tow point moving along its own route at constant speed.

    The station travelled at time :math:`t` is :math:`s(t) = s_0 + V t` (``start_offset``
    :math:`s_0` [m], ``speed`` V [m/s]); before the first and past the last waypoint the
    end segments are extended. Corners are sharp unless ``turn_radius`` R > 0 is given, in
    which case every corner with turning angle :math:`\Delta` is replaced by a circular
    fillet of radius R tangent to both legs: it starts and ends
    :math:`T = R \tan(|\Delta|/2)` before and after the waypoint, has length
    :math:`R|\Delta|`, and the vessel keeps its speed and a continuous heading through it
    (Fossen 2021: circular arcs joining straight lines). The fillets of two
    successive corners must fit on the leg between them (:math:`T_i + T_{i+1} \le`
    leg length), otherwise the radius is refused.

    Parameters
    ----------
    route
        The vessel's route (its waypoints).
    speed
        Speed along the track [m/s], > 0.
    start_offset
        Station at t = 0 [m], measured along the (rounded) track; may be negative.
    turn_radius
        Fillet radius at the corners [m]; 0 keeps sharp corners.
    height
        Height of the tow point [m], returned as the z of :meth:`position_at`.
    """

    def __init__(
        self,
        route: Route,
        speed: float,
        start_offset: float = 0.0,
        turn_radius: float = 0.0,
        height: float = 0.0,
    ) -> None:
        if not speed > 0.0:
            raise ValueError(f"speed must be > 0, got {speed!r}")
        if not turn_radius >= 0.0:
            raise ValueError(f"turn_radius must be >= 0, got {turn_radius!r}")
        self.route, self.speed = route, float(speed)
        self.start_offset, self.turn_radius, self.height = (
            float(start_offset),
            float(turn_radius),
            float(height),
        )
        self._pieces = self._build()

    def _build(self) -> list[_Piece]:
        route, radius = self.route, self.turn_radius
        headings = route.segment_headings
        lengths = np.diff(route._stations)
        turns = [wrap_angle(headings[i + 1] - headings[i]) for i in range(len(headings) - 1)]
        if any(abs(abs(t) - math.pi) < 1e-12 for t in turns):
            raise ValueError("a route may not reverse on itself (180 deg corner)")
        tangent_lengths = [radius * math.tan(abs(t) / 2.0) for t in turns]
        cut_before = [0.0, *tangent_lengths]  # at each segment's start
        cut_after = [*tangent_lengths, 0.0]  # at each segment's end
        for index, length in enumerate(lengths):
            if cut_before[index] + cut_after[index] > length * (1.0 + 1e-12):
                raise ValueError(
                    f"turn_radius {radius:g} m is too large for route segment {index} "
                    f"({length:g} m long)"
                )
        pieces: list[_Piece] = []
        station = 0.0
        for index, length in enumerate(lengths):
            tangent = route._tangents[index]
            start = route.waypoints[index] + cut_before[index] * tangent
            straight = length - cut_before[index] - cut_after[index]
            pieces.append(_Piece(station, straight, start, float(headings[index])))
            station += straight
            if index < len(turns) and tangent_lengths[index] > 0.0:
                turn = turns[index]
                side = math.copysign(1.0, turn)
                begin = start + straight * tangent
                normal = np.array([-tangent[1], tangent[0]])  # to port
                centre = begin + side * radius * normal
                arc = radius * abs(turn)
                pieces.append(_Piece(station, arc, centre, float(headings[index]), radius, side))
                station += arc
        return pieces

    @property
    def length(self) -> float:
        """Length of the (rounded) track from the first to the last waypoint [m]."""
        last = self._pieces[-1]
        return last.start + last.length

    def station_at(self, time: float) -> float:
        """Station along the track at ``time`` [m]."""
        return self.start_offset + self.speed * float(time)

    def _locate(self, station: float) -> tuple[_Piece, float]:
        """The piece holding ``station`` (the first before 0, the last, a line, beyond)."""
        pieces = self._pieces
        index = int(np.searchsorted([piece.start for piece in pieces], station, "right")) - 1
        piece = pieces[max(index, 0)]
        return piece, station - piece.start

    def pose_at_station(self, station: float) -> tuple[np.ndarray, float]:
        """Horizontal position (2,) [m] and heading [rad] at a station along the track."""
        piece, along = self._locate(station)
        if piece.radius == 0.0:
            direction = np.array([math.cos(piece.heading), math.sin(piece.heading)])
            return piece.origin + along * direction, piece.heading
        angle = piece.turn * along / piece.radius
        heading = piece.heading + angle
        # Position on the arc: centre minus the (rotated) port normal times the turn side.
        normal = np.array([-math.sin(heading), math.cos(heading)])
        return piece.origin - piece.turn * piece.radius * normal, wrap_angle(heading)

    def position_at(self, time: float) -> np.ndarray:
        """Tow point position (x, y, height) at ``time`` [m], shape (3,)."""
        xy, _ = self.pose_at_station(self.station_at(time))
        return np.array([xy[0], xy[1], self.height])

    def heading_at(self, time: float) -> float:
        """Track heading at ``time`` [rad]."""
        return self.pose_at_station(self.station_at(time))[1]

    def velocity_at(self, time: float) -> np.ndarray:
        """Tow point velocity at ``time`` [m/s], shape (3,) (speed along the heading)."""
        heading = self.heading_at(time)
        return self.speed * np.array([math.cos(heading), math.sin(heading), 0.0])
