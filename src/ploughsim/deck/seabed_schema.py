r"""Deck section ``[seabed]``: water, and the bed as a sum of height fields.

The bed is the sum of an optional plane (``longitudinal_slope``, ``transverse_slope``),
sandwave trains, isolated features (steps, ridges, troughs) and gridded bathymetry from a
file, all optional; with none of them the bed is flat at z = 0. Conventions and formulas
are those of :mod:`ploughsim.terrain`: x along the route, y to port, z up; a heading is the
angle of crest or edge lines from the y axis, counter-clockwise seen from above, 0 =
across the route (crossed head-on); distances (``start``, ``position``) are along the
wave direction :math:`s = x\cos\theta + y\sin\theta`.

A complete example::

    [seabed]
    water_depth = "60 m"                  # depth of the datum z = 0; 0 = onshore, up to 11 km
    water_density = "1025 kg/m^3"
    longitudinal_slope = "2 deg"          # optional plane, each within +/-20 deg
    transverse_slope = "0 deg"

    [[seabed.sandwaves]]
    wavelength = "40 m"                   # > 0, up to 10 km
    height = "2 m"                        # crest to trough, 0-20 m, at most 0.2 wavelength
    asymmetry = 0.6                       # stoss fraction of the wavelength, 0.05-0.95
    crest_heading = "0 deg"               # -90 to 90 deg
    phase = "0 deg"                       # 0 = a crest at s = 0
    start = "50 m"                        # optional, along s
    end = "2 km"                          # optional
    taper = "40 m"                        # optional fade length; default one wavelength

    [[seabed.features]]
    kind = "step"                         # "step", "ridge" or "trough"
    position = "120 m"                    # along s: middle of the ramp, crest, deepest line
    height = "0.5 m"                      # step: rise (negative: down); ridge: crest
    width = "5 m"                         #   height; trough: depth (both > 0); up to 20 m
    heading = "0 deg"

    [seabed.bathymetry]
    file = "bathy.nc"                     # .nc (NetCDF) or .csv/.xyz, relative to the deck
    variable = "elevation"                # NetCDF only; default elevation, else depth
    spacing = "1 m"                       # .csv/.xyz only: grid spacing; default inferred;
                                          #   at most 4 million grid nodes
    origin = ["512300 m", "5801200 m"]    # file coordinates of the deck's x = y = 0
    elevation_offset = "60 m"             # added to the file's elevation (result within
                                          #   +/- 12 km)

``kind`` ("flat", "slope" or "terrain") is optional and kept for older decks: it only
checks that a ``"flat"`` bed has zero slopes. The other terms are accepted with any kind
("flat" describes the plane, not the bedforms on it). Sandwave ``height`` above 0.2 times
the wavelength is refused: natural sandwaves are far flatter (docs/references.md#bedforms: 3-15 m
on 30-500 m), and steeper is a different feature. A file's elevation is positive up (a
NetCDF ``depth`` or a ``depth`` column is positive down and converted); ``elevation_offset``
brings the file's datum to the deck's z = 0, e.g. ``elevation_offset = water_depth`` for a
file referred to the sea surface.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BeforeValidator, Field, ValidationInfo, field_validator

from ploughsim.deck.quantities import Density, angle, quantity
from ploughsim.deck.section import Section
from ploughsim.units import to_si

#: Deepest water accepted [m]: the deepest ocean (Challenger Deep, about 10.9 km).
MAXIMUM_WATER_DEPTH = 11_000.0
#: Largest bed elevation, up or down, a bathymetry file may give after its offset [m].
MAXIMUM_ELEVATION = 12_000.0

#: Largest sandwave height over wavelength accepted [-].
MAXIMUM_SANDWAVE_STEEPNESS = 0.2


# The base shared by all deck sections (ploughsim.deck.section).
_Section = Section


def _pair_of_lengths(value: object) -> tuple[float, float]:
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise ValueError("expected a list of two lengths [x, y] in m")
    return tuple(to_si(component, "length") for component in value)  # type: ignore[return-value]


Distance = quantity("length")


class SandwaveSection(_Section):
    """``[[seabed.sandwaves]]``: one train of sandwaves (a terrain ``SandwaveTrain``)."""

    wavelength: quantity("length", gt=0.0, le=10_000.0) = Field(  # type: ignore[valid-type]
        description="crest-to-crest distance, > 0 m and up to 10 km [m]"
    )
    height: quantity("length", ge=0.0, le=20.0) = Field(  # type: ignore[valid-type]
        description="crest-to-trough height, 0-20 m and at most 0.2 wavelength [m]"
    )
    asymmetry: quantity("dimensionless", ge=0.05, le=0.95) = Field(  # type: ignore[valid-type]
        default=0.5, description="fraction of the wavelength taken by the stoss side [-]"
    )
    crest_heading: angle(-90.0, 90.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="angle of the crests from the y axis, 0 = across the route [rad]"
    )
    phase: angle(-360.0, 360.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="phase; 0 puts a crest at s = 0 [rad]"
    )
    start: Distance | None = Field(default=None, description="where the train begins, along s [m]")  # type: ignore[valid-type]
    end: Distance | None = Field(default=None, description="where the train ends, along s [m]")  # type: ignore[valid-type]
    taper: quantity("length", gt=0.0) | None = Field(  # type: ignore[valid-type]
        default=None, description="fade-in and fade-out length; default one wavelength [m]"
    )

    @field_validator("height")
    @classmethod
    def _not_too_steep(cls, height: float, info: ValidationInfo) -> float:
        wavelength = info.data.get("wavelength")
        if wavelength is not None and height > MAXIMUM_SANDWAVE_STEEPNESS * wavelength:
            raise ValueError(
                f"must be at most {MAXIMUM_SANDWAVE_STEEPNESS:g} x wavelength "
                f"({MAXIMUM_SANDWAVE_STEEPNESS * wavelength:g} m for a wavelength of "
                f"{wavelength:g} m; steeper is not a sandwave), got {height:g} m"
            )
        return height

    @field_validator("end")
    @classmethod
    def _after_start(cls, end: float | None, info: ValidationInfo) -> float | None:
        start = info.data.get("start")
        if end is not None and start is not None and end <= start:
            raise ValueError(f"must be greater than start ({start:g} m), got {end:g} m")
        return end


class FeatureSection(_Section):
    """``[[seabed.features]]``: a step, ridge or trough across the bed."""

    kind: Literal["step", "ridge", "trough"]
    position: Distance = Field(description="along s: ramp middle, crest or deepest line [m]")  # type: ignore[valid-type]
    height: quantity("length", ge=-20.0, le=20.0) = Field(  # type: ignore[valid-type]
        description="step rise (negative: down), ridge height or trough depth, within 20 m [m]"
    )
    width: quantity("length", gt=0.0, le=10_000.0) = Field(  # type: ignore[valid-type]
        description="ramp length (step) or base width (ridge, trough), > 0 m [m]"
    )
    heading: angle(-90.0, 90.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="angle of the feature's line from the y axis [rad]"
    )

    @field_validator("height")
    @classmethod
    def _positive_bump(cls, height: float, info: ValidationInfo) -> float:
        kind = info.data.get("kind")
        if kind in ("ridge", "trough") and height <= 0.0:
            what = "its crest height" if kind == "ridge" else "its depth below the bed"
            raise ValueError(f"must be greater than 0 m for a {kind} ({what}), got {height:g} m")
        return height


class BathymetrySection(_Section):
    """``[seabed.bathymetry]``: a gridded bed read from a file (``GriddedBathymetry``)."""

    file: str = Field(description="NetCDF (.nc) or x,y,z text (.csv, .xyz), relative to the deck")
    variable: str | None = Field(default=None, description="NetCDF variable to read")
    spacing: quantity("length", gt=0.0) | None = Field(  # type: ignore[valid-type]
        default=None, description="grid spacing for scattered .csv/.xyz points [m]"
    )
    origin: Annotated[tuple[float, float], BeforeValidator(_pair_of_lengths)] = Field(
        default=(0.0, 0.0), description="file coordinates of the deck's x = y = 0 [m]"
    )
    elevation_offset: Distance = Field(  # type: ignore[valid-type]
        default=0.0, description="added to the file's elevation [m]"
    )

    @field_validator("file")
    @classmethod
    def _file_kind(cls, file: str) -> str:
        if not file.lower().endswith((".nc", ".csv", ".xyz")):
            raise ValueError(f"must end in .nc (NetCDF), .csv or .xyz, got {file!r}")
        return file

    @field_validator("variable")
    @classmethod
    def _netcdf_only(cls, variable: str | None, info: ValidationInfo) -> str | None:
        if variable is not None and not str(info.data.get("file", ".nc")).lower().endswith(".nc"):
            raise ValueError("only for a NetCDF (.nc) file")
        return variable

    @field_validator("spacing")
    @classmethod
    def _points_only(cls, spacing: float | None, info: ValidationInfo) -> float | None:
        if spacing is not None and str(info.data.get("file", "")).lower().endswith(".nc"):
            raise ValueError("only for scattered points (.csv, .xyz); a NetCDF file is gridded")
        return spacing


class SeabedSection(_Section):
    """``[seabed]``: water above the bed, and the bed as a sum of height fields."""

    kind: Literal["flat", "slope", "terrain"] | None = Field(
        default=None, description="optional; 'flat' requires zero slopes"
    )
    water_depth: quantity("length", ge=0.0, le=MAXIMUM_WATER_DEPTH) = Field(  # type: ignore[valid-type]
        description="depth of the datum z = 0, 0 (onshore) to 11 km [m]"
    )
    water_density: Density = Field(default=1025.0, description="sea water density [kg/m3]")
    longitudinal_slope: angle(-20.0, 20.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="rise of the bed along +x [rad]"
    )
    transverse_slope: angle(-20.0, 20.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="rise of the bed along +y [rad]"
    )
    sandwaves: tuple[SandwaveSection, ...] = ()
    features: tuple[FeatureSection, ...] = ()
    bathymetry: BathymetrySection | None = None

    @field_validator("longitudinal_slope", "transverse_slope")
    @classmethod
    def _flat_is_level(cls, slope: float, info: ValidationInfo) -> float:
        if info.data.get("kind") == "flat" and slope != 0.0:
            raise ValueError("must be 0 for kind = 'flat' (use kind = 'slope', or leave kind out)")
        return slope
