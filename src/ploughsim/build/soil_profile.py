"""Compile the deck's ``[soil.profile]`` section into the soil profile of the model.

The deck validates the layers, CPT sources and stations
(:mod:`ploughsim.deck.soil_profile_schema`); reading CPT files and building the layers
and the route profile happen here, so the deck imports no soil code.
"""

from __future__ import annotations

import math
from pathlib import Path

from ploughsim.deck.soil_profile_schema import CPTOverrides, CPTSource, Layer, SoilProfileSection
from ploughsim.depth_functions import PropertyFunction, ScaledProperty
from ploughsim.soil.cpt import profile_from_cpt, read_cpt_ags4, read_cpt_csv
from ploughsim.soil.profile import RouteSoilProfile, SoilLayer, SoilProfile


def _function(layer: Layer, name: str) -> PropertyFunction | None:
    spec = getattr(layer, name)
    return None if spec is None else spec.function(layer.top)


def soil_layer(layer: Layer, bottom: float, submerged: bool, key: str) -> SoilLayer:
    """The model-layer :class:`SoilLayer` (``key`` names this layer in errors)."""
    weight = layer.submerged_unit_weight if submerged else layer.dry_unit_weight
    if weight is None:
        raise ValueError(f"{key}.dry_unit_weight: required onshore (water depth 0)")
    adhesion = _function(layer, "adhesion")
    strength = _function(layer, "undrained_shear_strength")
    if adhesion is None and layer.kind == "clay" and layer.adhesion_factor is not None:
        adhesion = ScaledProperty(strength, layer.adhesion_factor)
    return SoilLayer(
        layer.top,
        bottom,
        layer.kind,
        weight.function(layer.top),
        friction_angle=_function(layer, "friction_angle"),
        interface_friction_angle=_function(layer, "interface_friction_angle"),
        undrained_shear_strength=strength,
        adhesion=adhesion,
        permeability=_function(layer, "permeability"),
    )


def cpt_profile(
    source: CPTSource, base_directory: Path, submerged: bool, thickness: float, key: str
) -> SoilProfile:
    """Read the file and derive the :class:`SoilProfile`."""
    path = Path(source.file)
    if not path.is_absolute():
        path = Path(base_directory) / path
    if path.suffix.lower() == ".ags":
        cpt = read_cpt_ags4(path, source.location, source.test)
    else:
        cpt = read_cpt_csv(path)
    weight = source.submerged_unit_weight if submerged else source.dry_unit_weight
    if weight is None:
        raise ValueError(f"{key}.dry_unit_weight: required onshore (water depth 0)")
    overrides = {}
    if source.overrides is not None:
        for name in CPTOverrides.model_fields:
            spec = getattr(source.overrides, name)
            if spec is not None:
                overrides[name] = spec.function(0.0)
    return profile_from_cpt(
        cpt,
        weight,
        water_table_at_seabed=submerged,
        overrides=overrides,
        layer_boundaries=source.layer_boundaries,
        cone_factor=source.cone_factor,
        net_area_ratio=source.net_area_ratio,
        adhesion_factor=source.adhesion_factor,
        friction_angle_correlation=source.friction_angle_correlation,
        minimum_layer_thickness=source.minimum_layer_thickness,
        maximum_slice_thickness=thickness,
    )


def _layers_profile(
    layers: tuple[Layer, ...], submerged: bool, thickness: float, key: str
) -> SoilProfile:
    converted = []
    for index, layer in enumerate(layers):
        bottom = math.inf if layer.bottom is None else layer.bottom
        converted.append(soil_layer(layer, bottom, submerged, f"{key}[{index}]"))
    return SoilProfile(tuple(converted), maximum_slice_thickness=thickness)


def build_profile(
    section: SoilProfileSection, base_directory: str | Path, submerged: bool
) -> SoilProfile | RouteSoilProfile:
    """Convert a validated ``[soil.profile]`` section into the model-layer profile.

    Parameters
    ----------
    section
        The validated section.
    base_directory
        Folder of the deck; relative CPT file paths are taken from it.
    submerged
        ``True`` under water (buoyant unit weights, hydrostatic pore pressure), ``False``
        onshore (dry unit weights, which must then be given).

    Returns
    -------
    SoilProfile or RouteSoilProfile
        A :class:`RouteSoilProfile` when the section has stations.

    Raises
    ------
    ValueError
        If a needed dry unit weight is missing (message names the key), or
        :class:`~ploughsim.soil.cpt.CPTError` for a bad CPT file.
    """
    base = Path(base_directory)
    thickness = section.maximum_slice_thickness
    prefix = "soil.profile"
    if section.layers is not None:
        return _layers_profile(section.layers, submerged, thickness, f"{prefix}.layers")
    if section.cpt is not None:
        return cpt_profile(section.cpt, base, submerged, thickness, f"{prefix}.cpt")
    assert section.stations is not None
    profiles = []
    for index, station in enumerate(section.stations):
        key = f"{prefix}.stations[{index}]"
        if station.layers is not None:
            profiles.append(_layers_profile(station.layers, submerged, thickness, f"{key}.layers"))
        else:
            assert station.cpt is not None
            profiles.append(cpt_profile(station.cpt, base, submerged, thickness, f"{key}.cpt"))
    distances = tuple(station.distance for station in section.stations)
    return RouteSoilProfile(distances, tuple(profiles))
