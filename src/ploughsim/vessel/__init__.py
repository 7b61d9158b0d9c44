"""The tow vessel: its tow point's track and speed, heave, motion time series, bollard pull."""

from ploughsim.vessel.bollard_pull import BollardPullDrive
from ploughsim.vessel.heave import regular_heave
from ploughsim.vessel.motion_series import MotionSeries, MotionSeriesError, read_motion_series
from ploughsim.vessel.settings import VesselSettings
from ploughsim.vessel.tow_point import VESSEL_START_TOLERANCE, VesselStartError, VesselTowPoint

__all__ = [
    "VESSEL_START_TOLERANCE",
    "BollardPullDrive",
    "MotionSeries",
    "MotionSeriesError",
    "VesselSettings",
    "VesselStartError",
    "VesselTowPoint",
    "read_motion_series",
    "regular_heave",
]
