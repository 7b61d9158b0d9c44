r"""The vessel's tow point: its track, speed, heave and motion time series, in one place.

The tow point moves along a track (straight on along x, or the deck's ``vessel.route``
with rounded turns, :class:`ploughsim.control.VesselTrack`) at a speed that is the set
speed, or, with a bollard pull, the speed the vessel can hold
(:class:`ploughsim.vessel.BollardPullDrive`). To the track position are added a regular
heave (:func:`ploughsim.vessel.regular_heave`) and a measured or computed motion time
series (:class:`ploughsim.vessel.MotionSeries`: surge and sway in the track's heading
frame, heave up).

The engine asks for :meth:`VesselTowPoint.motion` at any time inside a step; the speed is
held over a step and updated between steps from the towline's pull on the vessel
(:meth:`VesselTowPoint.update`), one exchange behind like the dynamic towline.
"""

from __future__ import annotations

import math

import numpy as np

from ploughsim.control import Route, VesselTrack
from ploughsim.vessel.bollard_pull import BollardPullDrive
from ploughsim.vessel.heave import regular_heave
from ploughsim.vessel.settings import VesselSettings

#: Largest sideways distance of the vessel's start from its route [m].
VESSEL_START_TOLERANCE = 0.5


class VesselStartError(ValueError):
    """The vessel's track does not pass by where the steady state put its tow point."""


class _StraightTrack:
    """Straight on along x from the start, at the start's height."""

    def __init__(self, start: np.ndarray):
        self.start = np.asarray(start, float)

    def pose_at_station(self, station: float) -> tuple[np.ndarray, float]:
        return self.start[:2] + [station, 0.0], 0.0


class VesselTowPoint:
    """Position and velocity of the tow point over time (see the module docstring).

    Parameters
    ----------
    track
        Object with ``pose_at_station(s) -> (xy [m], heading [rad])``; the station is
        measured from the vessel's start.
    start_station
        Station of the start on the track [m].
    height
        Tow point height [m] (the track's z).
    set_speed
        Speed along the track [m/s].
    drive
        Bollard-pull limit, or None to keep the set speed whatever the pull.
    heave
        ``heave(t) -> (rise, rate)``, or None.
    series
        ``series(t) -> ((surge, sway, heave), rates)``, or None.
    heave_period
        Period of the regular heave [s] (to read its amplitude back).
    initial_speed
        Speed at the start [m/s]; default the set speed (a bollard-limited tow starts at
        the speed it can hold, :mod:`ploughsim.cosimulation.bollard_limited_start`).
    """

    def __init__(
        self,
        track,
        start_station: float,
        height: float,
        set_speed: float,
        drive: BollardPullDrive | None = None,
        heave=None,
        series=None,
        heave_period: float = 0.0,
        initial_speed: float | None = None,
    ):
        self.track, self.height = track, float(height)
        self.set_speed, self.drive = float(set_speed), drive
        self.heave, self.series = heave, series
        self.heave_period = heave_period
        start_speed = set_speed if initial_speed is None else initial_speed
        self._time, self._station, self._speed = 0.0, float(start_station), float(start_speed)
        self.pull = 0.0

    @property
    def speed(self) -> float:
        """Speed along the track over the current step [m/s]."""
        return self._speed

    @property
    def straight_at_constant_speed(self) -> bool:
        """Whether the tow point goes straight on along x at its set speed, level: no
        route, bollard-pull limit, heave or motion series."""
        return (
            isinstance(self.track, _StraightTrack)
            and self.drive is None
            and self.heave is None
            and self.series is None
        )

    @property
    def straight_without_series(self) -> bool:
        """Whether the tow point goes straight on along x, with no motion series (a
        regular heave and a bollard-pull limit allowed): what the compiled fast path
        moves (:mod:`ploughsim.cosimulation.compiled_loop`)."""
        return isinstance(self.track, _StraightTrack) and self.series is None

    @property
    def station(self) -> tuple[float, float]:
        """The station of the last :meth:`update` and its time [m, s]."""
        return self._station, self._time

    def move_to(
        self, station: float, time: float, speed: float | None = None, pull: float | None = None
    ) -> None:
        """Set the station reached at ``time`` [m, s], and the speed [m/s] and pull [N]
        there, as :meth:`update` steps to it (for a tow point moved on in compiled code,
        :attr:`straight_without_series`)."""
        self._station, self._time = float(station), float(time)
        if speed is not None:
            self._speed = float(speed)
        if pull is not None:
            self.pull = float(pull)

    def vertical_motion_extent(self) -> float:
        """Largest rise or fall of the tow point about its track height [m]."""
        extent = 0.0
        if self.heave is not None:
            extent += abs(self.heave(0.25 * self.heave_period)[0])  # the amplitude
        if self.series is not None:
            extent += float(np.max(np.abs(self.series.displacement[:, 2])))
        return extent

    def motion(self, time: float) -> tuple[np.ndarray, np.ndarray]:
        """Tow point position [m] and velocity [m/s] at ``time`` [s], world frame."""
        station = self._station + self._speed * (time - self._time)
        xy, heading = self.track.pose_at_station(station)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        port = np.array([-math.sin(heading), math.cos(heading), 0.0])
        position = np.array([xy[0], xy[1], self.height])
        velocity = self._speed * forward
        if self.heave is not None:
            rise, rate = self.heave(time)
            position[2] += rise
            velocity[2] += rate
        if self.series is not None:
            offset, rate = self.series(time)
            position = position + offset[0] * forward + offset[1] * port + [0.0, 0.0, offset[2]]
            velocity = velocity + rate[0] * forward + rate[1] * port + [0.0, 0.0, rate[2]]
        return position, velocity

    def pull_at(self, time: float, force_on_vessel: np.ndarray) -> float:
        """Horizontal pull of the towline against the track heading at ``time`` [N], >= 0."""
        station = self._station + self._speed * (time - self._time)
        _, heading = self.track.pose_at_station(station)
        force = np.asarray(force_on_vessel, float)
        return max(0.0, -(force[0] * math.cos(heading) + force[1] * math.sin(heading)))

    def update(self, time: float, force_on_vessel: np.ndarray, time_step: float) -> None:
        """Move the station to ``time`` [s]; set the speed of the coming step [m/s].

        ``force_on_vessel`` is the towline's world force on the tow point [N]; its
        horizontal component along the track against the heading is the pull.
        """
        self._station += self._speed * (time - self._time)
        self._time = float(time)
        self.pull = self.pull_at(time, force_on_vessel)
        if self.drive is not None:
            self._speed = self.drive.next_speed(self._speed, self.pull, time_step)

    @classmethod
    def from_settings(
        cls, settings: VesselSettings, vessel_start: np.ndarray, initial_speed: float | None = None
    ) -> VesselTowPoint:
        """The vessel of ``settings``, starting where the steady state put its tow point,
        at ``initial_speed`` [m/s] (default the set speed).

        Raises
        ------
        VesselStartError
            The track (``vessel.route``) passes farther than
            :data:`VESSEL_START_TOLERANCE` from the start.
        """
        start = np.asarray(vessel_start, float)
        if settings.route is None:
            track, station = _StraightTrack(start), 0.0
        else:
            route = Route(settings.route)
            station, offset, _, _ = route.station_and_offset(float(start[0]), float(start[1]))
            if abs(offset) > VESSEL_START_TOLERANCE:
                # a tow point put onto its route at t = 0 would jerk the towline
                raise VesselStartError(
                    f"must pass within {VESSEL_START_TOLERANCE:g} m of the vessel's "
                    f"start ({start[0]:.1f}, {start[1]:.1f}) m, straight ahead of the "
                    f"plough at the towline's span; it passes {abs(offset):.2f} m away"
                )
            track = VesselTrack(route, settings.speed, turn_radius=settings.turn_radius)
        drive = None
        if settings.bollard_pull is not None:
            drive = BollardPullDrive(
                settings.speed,
                settings.bollard_pull,
                settings.mass,
                settings.speed_response_time,
            )
        return cls(
            track,
            station,
            float(start[2]),
            settings.speed,
            drive,
            regular_heave(settings.heave_amplitude, settings.heave_period),
            settings.motion_series,
            settings.heave_period,
            initial_speed,
        )
