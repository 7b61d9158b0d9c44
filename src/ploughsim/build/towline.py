"""Compile the deck's towline, winch and towing limits.

The towline of the steady solve and of rigid, elastic and catenary runs is a force law
(:mod:`ploughsim.model.towline`); a dynamic line's steady state (and its start) is the
quasi-static catenary of its submerged weight, and the time domain then swaps in MoorDyn
from :class:`ploughsim.model.dynamic_towline.DynamicLineSettings`
(:mod:`ploughsim.cosimulation.run_start`).
"""

from __future__ import annotations

import math
from pathlib import Path

from ploughsim.model.dynamic_towline import DynamicLineSettings
from ploughsim.model.towing_limits import TowingLimits
from ploughsim.model.towline import CatenaryTowline, ElasticTowline, Towline
from ploughsim.model.winch import WinchSettings

#: EA of the "rigid" towline: 1 MN stretches it by 1e-5 of its length.
RIGID_TOWLINE_STRAIN_AT_ONE_MEGANEWTON = 1e-5
#: Standard gravity [m/s^2].
GRAVITY = 9.80665


def build_towline(deck) -> Towline:
    """The towline force law of the deck's ``towline`` section."""
    line = deck.towline
    if line.kind == "rigid":
        return ElasticTowline(
            line.length, 1e6 / RIGID_TOWLINE_STRAIN_AT_ONE_MEGANEWTON, line.damping
        )
    if line.kind == "elastic":
        return ElasticTowline(line.length, line.axial_stiffness, line.damping)
    # the dynamic line's steady state (and its start) is the quasi-static catenary
    weight = line.submerged_weight_per_length
    if line.kind == "dynamic":
        water = deck.seabed.water_density
        area = math.pi * line.diameter**2 / 4.0
        weight = (line.mass_per_length - water * area) * GRAVITY
    return CatenaryTowline(
        line.length, weight, line.axial_stiffness, line.seabed_friction_coefficient
    )


def build_winch(deck) -> WinchSettings | None:
    """The deck's ``towline.winch``, or None."""
    line = deck.towline
    winch = line.winch
    if winch is None:
        return None
    return WinchSettings(
        line.length,
        tuple(tuple(point) for point in winch.payout_schedule),
        winch.render_tension,
        winch.render_speed,
        winch.render_band,
        *winch.length_limits(line.length),
    )


def build_dynamic_line(deck, base_directory: Path | None) -> DynamicLineSettings | None:
    """The deck's dynamic line in the deck's water, or None for another kind; a relative
    ``towline.moordyn_output`` is taken from ``base_directory`` (the deck's folder)."""
    line = deck.towline
    if line.kind != "dynamic":
        return None
    output = line.moordyn_output
    if output is not None and base_directory is not None:
        output = base_directory / output
    shortest = line.length
    if line.winch is not None:
        shortest = line.winch.length_limits(line.length)[0]
    return DynamicLineSettings(
        unstretched_length=line.length,
        shortest_length=shortest,
        diameter=line.diameter,
        mass_per_length=line.mass_per_length,
        axial_stiffness=line.axial_stiffness,
        normal_drag_coefficient=line.normal_drag_coefficient,
        tangential_drag_coefficient=line.tangential_drag_coefficient,
        normal_added_mass_coefficient=line.normal_added_mass_coefficient,
        segments=line.segments,
        water_depth=deck.seabed.water_depth,
        water_density=deck.seabed.water_density,
        seabed_friction_coefficient=line.seabed_friction_coefficient,
        moordyn_output=output,
    )


def build_towing_limits(deck) -> TowingLimits:
    """Bollard pull, winch render tension and plough rating of the deck."""
    winch = deck.towline.winch
    return TowingLimits(
        set_speed=deck.vessel.speed,
        bollard_pull=deck.vessel.bollard_pull,
        render_tension=None if winch is None else winch.render_tension,
        rated_tow_force=deck.plough.rated_tow_force,
    )
