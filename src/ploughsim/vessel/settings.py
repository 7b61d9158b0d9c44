"""The tow vessel as the deck sets it: plain frozen values in SI units.

Compiled from the deck's ``vessel`` section (its motion file read) by
:func:`ploughsim.build.vessel.build_vessel_settings`;
:meth:`ploughsim.vessel.VesselTowPoint.from_settings` starts the tow point from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ploughsim.vessel.motion_series import MotionSeries


@dataclass(frozen=True)
class VesselSettings:
    """Track, speed, bollard pull and motion of the vessel's tow point."""

    speed: float  # set speed over ground along the track [m/s]
    route: np.ndarray | None  # track waypoints (x, y), shape (n, 2) [m]; None: straight ahead
    turn_radius: float  # of the track's rounded corners [m]
    bollard_pull: float | None  # [N]; None: the vessel keeps its speed whatever the pull
    mass: float  # virtual mass of the speed response [kg]
    speed_response_time: float  # [s]
    heave_amplitude: float  # regular heave [m]
    heave_period: float  # [s]
    motion_series: MotionSeries | None  # surge, sway, heave time series, or None
