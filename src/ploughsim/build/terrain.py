"""Compile the deck's ``[seabed]`` section into the terrain and the seabed of the model.

The deck only validates values (:mod:`ploughsim.deck.seabed_schema`); reading a
bathymetry file and building the height fields happen here, so the deck imports no
terrain code.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ploughsim.deck.errors import DeckError
from ploughsim.deck.seabed_schema import (
    MAXIMUM_ELEVATION,
    BathymetrySection,
    FeatureSection,
    SandwaveSection,
    SeabedSection,
)
from ploughsim.model.seabed import Seabed
from ploughsim.terrain import (
    CompositeTerrain,
    GriddedBathymetry,
    HeightField,
    Plane,
    Ridge,
    SandwaveTrain,
    Step,
    Trough,
    read_bathymetry_netcdf,
    read_bathymetry_xyz,
)


def sandwave_train(section: SandwaveSection) -> SandwaveTrain:
    """The model-layer :class:`SandwaveTrain` of a ``[[seabed.sandwaves]]`` entry."""
    return SandwaveTrain(
        section.wavelength,
        section.height,
        section.asymmetry,
        section.crest_heading,
        section.phase,
        section.start,
        section.end,
        section.taper,
    )


def bed_feature(section: FeatureSection) -> HeightField:
    """The model-layer :class:`Step`, :class:`Ridge` or :class:`Trough` of a feature."""
    field_type = {"step": Step, "ridge": Ridge, "trough": Trough}[section.kind]
    return field_type(section.position, section.height, section.width, section.heading)


def gridded_bathymetry(
    section: BathymetrySection, base_directory: str | Path, key: str
) -> GriddedBathymetry:
    """Read the bathymetry file and shift it to the deck's origin and datum.

    Raises
    ------
    ValueError
        ``"<key>.file: ..."`` if the file is missing, unreadable or out of range.
    """
    path = Path(section.file)
    if not path.is_absolute():
        path = Path(base_directory) / path
    try:
        if path.suffix.lower() == ".nc":
            grid = read_bathymetry_netcdf(path, section.variable)
        else:
            grid = read_bathymetry_xyz(path, section.spacing)
    except FileNotFoundError:
        raise ValueError(f"{key}.file: no such file: {path}") from None
    except (OSError, ValueError, KeyError) as error:
        raise ValueError(f"{key}.file: cannot read {path.name}: {error}") from None
    extreme = float(np.max(np.abs(grid.elevation + section.elevation_offset)))
    if extreme > MAXIMUM_ELEVATION:
        raise ValueError(
            f"{key}.file: elevations (with elevation_offset) must be within "
            f"+/- {MAXIMUM_ELEVATION:g} m; {path.name} reaches {extreme:.3g} m"
        )
    x_origin, y_origin = section.origin
    return GriddedBathymetry(
        grid.x - x_origin, grid.y - y_origin, grid.elevation + section.elevation_offset
    )


def build_terrain(section: SeabedSection, base_directory: str | Path) -> CompositeTerrain:
    """Convert a validated ``[seabed]`` section into the model-layer terrain.

    Parameters
    ----------
    section : SeabedSection
        The validated section.
    base_directory : str or Path
        Folder of the deck; a relative bathymetry file is taken from it.

    Returns
    -------
    CompositeTerrain
        Plane (only if a slope is non-zero), sandwave trains, features and bathymetry,
        in that order, with the section's water depth.

    Raises
    ------
    ValueError
        ``"seabed.bathymetry.file: ..."`` if the file is missing or unreadable.
    """
    components: list[HeightField] = []
    if section.longitudinal_slope != 0.0 or section.transverse_slope != 0.0:
        components.append(Plane(section.longitudinal_slope, section.transverse_slope))
    components.extend(sandwave_train(train) for train in section.sandwaves)
    components.extend(bed_feature(feature) for feature in section.features)
    if section.bathymetry is not None:
        components.append(
            gridded_bathymetry(section.bathymetry, base_directory, "seabed.bathymetry")
        )
    return CompositeTerrain(tuple(components), section.water_depth)


def build_seabed(section: SeabedSection, base_directory: Path | None = None) -> Seabed:
    """The deck's seabed; a bathymetry file is read relative to ``base_directory``.

    Raises
    ------
    DeckError
        Naming the key (``seabed.bathymetry.file``) when the terrain cannot be built.
    """
    try:
        return Seabed(build_terrain(section, base_directory or Path.cwd()))
    except ValueError as error:  # the message names the key (seabed.bathymetry.file)
        key, _, message = str(error).partition(": ")
        if not key.startswith("seabed"):
            key, message = "seabed", str(error)
        raise DeckError([(key, message)]) from None
