"""Compile a scenario into the plough model: plain frozen data that holds no deck.

:func:`build_plough_model` is the one place the deck's plough, soil, seabed, towline,
vessel, control and solver sections become model objects; every later stage (steady
solve, engine adapter, co-simulation, checks) takes the model's fields instead.
"""

from __future__ import annotations

import math

from ploughsim.build.controls import (
    build_depth_control,
    build_steering_control,
    check_target_schedule,
)
from ploughsim.build.geometry import build_mechanism_geometry
from ploughsim.build.soil import soil_model_from_deck
from ploughsim.build.terrain import build_seabed
from ploughsim.build.towline import (
    build_dynamic_line,
    build_towing_limits,
    build_towline,
    build_winch,
)
from ploughsim.build.vessel import build_vessel_settings
from ploughsim.deck.errors import DeckError
from ploughsim.deck.loader import Scenario
from ploughsim.deck.schema import Deck
from ploughsim.model.assembly import Cylinder, PloughModel
from ploughsim.model.body_loads import HeelAndShare, ShoeContact
from ploughsim.model.settings import (
    ControlSettings,
    SkidSettings,
    SolverSettings,
    TowlineSettings,
)
from ploughsim.model.shoe_pivot import ShoePitchStops


def record_interval(deck: Deck) -> int:
    """Steps between two kept rows: ``output.record_period`` over the time step, or
    ``solver.record_every`` (the older setting) when that is coarser; at least 1."""
    period_steps = round(deck.output.record_period / deck.solver.time_step)
    return max(1, deck.solver.record_every, period_steps)


def build_plough_model(scenario: Scenario) -> PloughModel:
    """The plough model of a validated scenario.

    Raises
    ------
    DeckError
        If the target depth is out of the linkage's reach, the towline is shorter than
        the drop to the bridle, or a section cannot be built (naming the key).
    """
    deck = scenario.deck
    geometry = build_mechanism_geometry(deck)
    base_directory = None if scenario.source is None else scenario.source.parent
    seabed = build_seabed(deck.seabed, base_directory)
    skids = deck.plough.skids
    shoes = tuple(
        ShoeContact(
            points,
            seabed,
            skids.contact_stiffness,
            skids.contact_damping,
            skids.friction_coefficient,
            skids.lateral_friction_coefficient,
        )
        for points in geometry.shoe_points
    )
    heel = deck.plough.heel
    heel_and_share = HeelAndShare(
        geometry.heel_points,
        seabed,
        soil_model_from_deck(deck.soil, deck.seabed.water_depth, deck.plough.share, base_directory),
        deck.plough.share.penetration_angle,
        heel.contact_stiffness,
        heel.contact_damping,
        heel.friction_coefficient,
    )
    line = deck.towline
    model = PloughModel(
        geometry=geometry,
        seabed=seabed,
        shoes=shoes,  # type: ignore[arg-type]
        shoe_stops=(
            ShoePitchStops.for_shoe(
                skids.shoe_pitch_limits,
                skids.shoe_length,
                skids.contact_stiffness,
                skids.contact_damping,
            )
            if skids.shoe_mount == "pivot"
            else None
        ),
        heel_and_share=heel_and_share,
        depth_cylinder=Cylinder(skids.cylinder_stiffness, skids.cylinder_damping),
        steering_cylinder=Cylinder(
            deck.plough.steering.cylinder_stiffness, deck.plough.steering.cylinder_damping
        ),
        towline=build_towline(deck),
        speed=deck.vessel.speed,
        vessel_tow_point_height=deck.vessel.tow_point_height,
        control=ControlSettings(deck.control.target_depth, deck.control.steering_angle),
        skids=SkidSettings(
            skids.friction_coefficient,
            skids.contact_stiffness,
            skids.cylinder_minimum_length,
            skids.cylinder_maximum_length,
        ),
        heel_contact_stiffness=heel.contact_stiffness,
        share_base_length=deck.plough.share.base_length,
        towline_settings=TowlineSettings(line.kind, line.length),
        solver=SolverSettings(
            deck.solver.time_step,
            deck.solver.duration,
            deck.solver.spectral_radius,
            deck.solver.newton_absolute_tolerance,
            record_interval(deck),
            deck.solver.hinges,
            deck.solver.engine,
        ),
        depth_control=build_depth_control(deck),
        steering_control=build_steering_control(deck),
        vessel=build_vessel_settings(deck, base_directory),
        winch=build_winch(deck),
        dynamic_line=build_dynamic_line(deck, base_directory),
        towing_limits=build_towing_limits(deck),
    )
    reachable = model.reachable_depths()  # 2401 arm poses: once per build
    check_reachable(model, reachable)
    check_target_schedule(model.depth_control, reachable)
    return model


def check_reachable(model: PloughModel, reachable: tuple[float, float] | None = None) -> None:
    """Refuse a target depth the skid geometry and cylinder stroke cannot reach.

    ``reachable`` is ``model.reachable_depths()`` when the caller has it already [m].
    """
    shallow, deep = model.reachable_depths() if reachable is None else reachable
    target = model.control.target_depth
    if math.isnan(shallow):  # no arm pose at all: the pins, not the depth, are wrong
        raise DeckError(
            [
                (
                    "plough.skids.cylinder_body_pin",
                    "no skid-arm pose keeps the shoe below the hinge with the depth "
                    "cylinder between cylinder_minimum_length and cylinder_maximum_length; "
                    "check the cylinder pins and lengths",
                )
            ]
        )
    if not (shallow <= target <= deep):
        raise DeckError(
            [
                (
                    "control.target_depth",
                    f"must be within the depth the skids and cylinder stroke reach, "
                    f"{shallow:.3f} m to {deep:.3f} m, got {target:g} m",
                )
            ]
        )
    drop = model.vessel_tow_point_height - (model.geometry.tow_point[2] - target)
    if model.towline_settings.kind != "catenary" and model.towline_settings.length <= abs(drop):
        raise DeckError(
            [
                (
                    "towline.length",
                    f"must exceed the height of the vessel tow point above the bridle "
                    f"({abs(drop):.2f} m), got {model.towline_settings.length:g} m",
                )
            ]
        )
