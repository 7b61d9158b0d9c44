"""Build the wedge-mechanics share model from the deck: share surface, soil and water.

The share surface comes from ``plough.share`` (:mod:`ploughsim.build.share`); the
soil is either the uniform values of the ``soil`` section or its ``profile`` (layers or
CPT, :mod:`ploughsim.deck.soil_profile_schema`). Uniform soil is one slice from the
seabed to the cut depth; the unit weight is the buoyant one offshore and the bulk one
onshore (``seabed.water_depth = 0``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from ploughsim.build.share import share_geometry_from_deck
from ploughsim.build.soil_profile import build_profile
from ploughsim.deck.errors import DeckError
from ploughsim.deck.schema import Share, WedgeMechanics
from ploughsim.share.geometry import ShareGeometry
from ploughsim.soil.layers import SoilSlice
from ploughsim.soil.profile import RouteSoilProfile
from ploughsim.soil.route_model import RouteShareModel
from ploughsim.soil.wedge_model import DilatancyParameters, WedgeMechanicsModel


def uniform_slices(soil: WedgeMechanics, submerged: bool) -> Callable[[float], list[SoilSlice]]:
    """Slices provider of a uniform soil: one slice from the seabed to the cut depth."""
    unit_weight = soil.submerged_unit_weight if submerged else soil.dry_unit_weight
    clay = soil.kind == "clay"
    shear_strength = soil.undrained_shear_strength if clay else 0.0

    def slices(cut_depth: float) -> list[SoilSlice]:
        return [
            SoilSlice(
                top=0.0,
                bottom=cut_depth,
                kind=soil.kind,
                unit_weight=unit_weight,
                friction_angle=0.0 if clay else soil.friction_angle,
                interface_friction_angle=0.0 if clay else soil.interface_friction_angle,
                undrained_shear_strength=shear_strength,
                adhesion=soil.adhesion_factor * shear_strength,
                permeability=soil.permeability,
            )
        ]

    return slices


def mouldboard_centroid(geometry: ShareGeometry) -> np.ndarray | None:
    """Area-weighted centroid of both mouldboards, in the mid-plane y = 0 [m]."""
    board = np.char.startswith(np.asarray(geometry.facet_parts, dtype=str), "mouldboard")
    if not board.any():
        return None
    areas = geometry.facet_areas[board]
    centroid = (geometry.facet_centroids[board] * areas[:, None]).sum(axis=0) / areas.sum()
    return np.array([centroid[0], 0.0, centroid[2]])


def wedge_model_from_deck(
    soil: WedgeMechanics,
    share: Share,
    water_depth: float,
    base_directory: Path | None = None,
) -> WedgeMechanicsModel | RouteShareModel:
    """The tabulated wedge-mechanics model of the deck's share in the deck's soil.

    Parameters
    ----------
    soil, share
        The deck's ``soil`` (model ``wedge_mechanics``) and ``plough.share`` sections.
    water_depth
        Water depth [m]; 0 onshore (dry soil, bulk unit weight, no rate term).
    base_directory
        Folder that relative CPT file names of a soil profile are resolved against.
    """
    geometry = share_geometry_from_deck(share)
    submerged = water_depth > 0.0
    if soil.profile is None:
        return _station_model(soil, share, geometry, water_depth, uniform_slices(soil, submerged))
    try:
        profile = build_profile(soil.profile, base_directory or Path.cwd(), submerged)
    except ValueError as error:  # CPTError is one; the message names the key or file
        raise DeckError([("soil.profile", str(error))]) from None
    if isinstance(profile, RouteSoilProfile):
        return RouteShareModel(
            tuple(profile.distances),
            tuple(
                _station_model(soil, share, geometry, water_depth, station.slices)
                for station in profile.profiles
            ),
        )
    return _station_model(soil, share, geometry, water_depth, profile.slices)


def _station_model(
    soil: WedgeMechanics,
    share: Share,
    geometry: ShareGeometry,
    water_depth: float,
    slices_for_depth: Callable[[float], Sequence[SoilSlice]],
) -> WedgeMechanicsModel:
    submerged = water_depth > 0.0
    dilatancy = None
    if soil.rate_coefficient > 0.0 and submerged:
        dilatancy = DilatancyParameters(
            soil.rate_coefficient, soil.cavitation_coefficient, soil.permeability
        )
    point = mouldboard_centroid(geometry)
    strip_count = soil.strip_count
    return WedgeMechanicsModel(
        lambda depth: geometry.cutting_strips(depth, strip_count),
        geometry.mouldboard_flow if share.mouldboard is not None else None,
        slices_for_depth,
        share.height,
        water_depth,
        side_crescents=soil.side_crescents,
        surcharge=soil.surcharge,
        dilatancy=dilatancy,
        lateral_resistance_ratio=soil.lateral_resistance_ratio,
        mouldboard_point_for_depth=None if point is None else (lambda depth: point),
    )
