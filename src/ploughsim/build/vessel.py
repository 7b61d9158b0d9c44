"""Compile the deck's ``vessel`` section (and read its motion file); start its tow point."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ploughsim.deck.errors import DeckError
from ploughsim.vessel.motion_series import MotionSeriesError, read_motion_series
from ploughsim.vessel.settings import VesselSettings
from ploughsim.vessel.tow_point import VesselStartError, VesselTowPoint


def build_vessel_settings(deck, base_directory: Path | None) -> VesselSettings:
    """The vessel of the deck; a relative ``vessel.motion_file`` is read from
    ``base_directory`` (the deck's folder).

    Raises
    ------
    DeckError
        ``vessel.motion_file`` unreadable or not covering ``solver.duration``.
    """
    vessel = deck.vessel
    series = None
    if vessel.motion_file is not None:
        path = Path(vessel.motion_file)
        if not path.is_absolute() and base_directory is not None:
            path = base_directory / path
        try:
            series = read_motion_series(path)
            series.check_covers(deck.solver.duration)
        except MotionSeriesError as error:
            raise DeckError([("vessel.motion_file", str(error))]) from None
    return VesselSettings(
        speed=vessel.speed,
        route=None if vessel.route is None else np.asarray(vessel.route, float),
        turn_radius=vessel.turn_radius,
        bollard_pull=vessel.bollard_pull,
        mass=vessel.mass,
        speed_response_time=vessel.speed_response_time,
        heave_amplitude=vessel.heave_amplitude,
        heave_period=vessel.heave_period,
        motion_series=series,
    )


def start_vessel(
    settings: VesselSettings, vessel_start: np.ndarray, initial_speed: float | None = None
) -> VesselTowPoint:
    """The tow point at ``vessel_start`` [m] (from the steady state), moving at
    ``initial_speed`` [m/s].

    Raises
    ------
    DeckError
        ``vessel.route`` passes too far from the start.
    """
    try:
        return VesselTowPoint.from_settings(settings, vessel_start, initial_speed)
    except VesselStartError as error:
        raise DeckError([("vessel.route", str(error))]) from None
