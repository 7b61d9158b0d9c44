r"""Keys of ``[route]`` for the route burial assessment (``ploughsim route``).

The same ``[route]`` section holds the route-following controller's ``waypoints`` (local
x, y of one run); the keys here describe the whole route in survey coordinates and the
ground along it, for the along-KP assessment of :mod:`ploughsim.route_assessment`.

.. code-block:: toml

    [route]
    geometry = "route.csv"          # CSV: kp, easting, northing [m]; or .geojson LineString
    start_kp = "0 km"               # KP of a GeoJSON route's first vertex
    origin = [500000, 5800000]      # easting, northing of the deck's x = y = 0 (the seabed's
                                    #   sandwaves, planes and bathymetry origin); default:
                                    #   the route's first point
    station_spacing = "10 m"        # 0.5 m to 1 km
    max_data_spacing = "500 m"      # beyond this from a CPT or sample: insufficient information
    maximum_cpt_offset = "100 m"    # a CPT farther off the route is refused
    minimum_useful_speed = "50 m/h" # below it the plough ploughs shallower instead
    dol_reference = "mean_seabed"   # or "bedform_troughs": DoL below the lowest bed nearby
    reference_window = "200 m"      # KP window of the mean or trough level
    dynamic_bed = "plane"           # or "profile": the --mode dynamic tow's bed
    dynamic_kp_range = ["3.7 km", "4.3 km"]  # the --mode dynamic tow's KPs; default all
    slope_resolution = "1 deg"      # spacing of the solved slope table
    depth_resolution = "0.25 m"     # spacing of the solved depth table
    strength_resolution = 0.1       # spacing of the solved strength table, in ln(multiplier)
    seed = 1                        # Monte Carlo fields

    [[route.units]]                 # ground units by KP range: contiguous, no gap or overlap
    name = "U1 dense sand"
    start_kp = "0 km"
    end_kp = "3 km"
    soil = { preset = "dense-sand" }   # a whole [soil] section (default: the deck's [soil])
    parameter = "static_coefficient"   # the soil key the low / best / high and field act on
    low = 50.0
    best = 70.0                     # default: the soil's own value
    high = 90.0
    coefficient_of_variation = 0.3  # of the lognormal field along KP (Monte Carlo)
    correlation_length = "30 m"     # scale of fluctuation of that field
    sample_kps = ["1.2 km"]         # samples other than CPTs that support the unit

    [[route.cpts]]
    file = "cpt/cpt01.csv"          # CSV or AGS4 (.ags)
    kp = "1.0 km"                   # CSV: required; AGS4: default from LOCA_NATE/LOCA_NATN
    location = "CPT01"              # AGS4 LOCA_ID, when the file holds several

    [[route.targets]]               # target depth of lowering by KP section
    start_kp = "0 km"
    end_kp = "4 km"
    depth_of_lowering = "1.5 m"

KPs are distances along the route [m] (``"2.5 km"`` is accepted). Every unit, target and
CPT KP must lie on the route; units must tile the route without gaps or overlaps; targets
may leave parts of the route without a target (reported, not assessed against one).
"""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import Field, model_validator

from ploughsim.deck.quantities import Length, Velocity, angle, quantity
from ploughsim.deck.section import KeyProblem, Section
from ploughsim.units import to_si

KP = quantity("length", ge=-1.0e7, le=1.0e7)

#: Tolerance on KP joins between units [m]: survey KPs are given to the millimetre.
KP_JOIN_TOLERANCE = 1e-3

#: Soil keys a unit may vary (the low / best / high estimates and the random field),
#: with the dimension their values are given in.
PARAMETER_DIMENSIONS = {
    "undrained_shear_strength": "pressure",
    "static_coefficient": "dimensionless",
    "rate_coefficient": "dimensionless",
    "clay_coefficient": "dimensionless",
    "friction_angle": "angle",
    "submerged_unit_weight": "unit_weight",
    "permeability": "permeability",
}
VARIABLE_PARAMETERS = tuple(PARAMETER_DIMENSIONS)


class GroundUnit(Section):
    """``[[route.units]]``: one ground unit between two KPs."""

    name: str = Field(min_length=1, description="name of the unit, for the register")
    start_kp: KP = Field(description="KP where the unit begins [m]")  # type: ignore[valid-type]
    end_kp: KP = Field(description="KP where the unit ends [m]")  # type: ignore[valid-type]
    soil: dict[str, Any] | None = Field(
        default=None, description="a whole [soil] section; default the deck's [soil]"
    )
    parameter: Literal[VARIABLE_PARAMETERS] | None = Field(  # type: ignore[valid-type]
        default=None, description="the soil key the estimates and the random field act on"
    )
    low: float | str | None = Field(default=None, description="low estimate, > 0")
    best: float | str | None = Field(default=None, description="best estimate, > 0")
    high: float | str | None = Field(default=None, description="high estimate, > 0")
    coefficient_of_variation: float = Field(
        default=0.3, ge=0.0, le=2.0, description="COV of the lognormal field [-]"
    )
    correlation_length: quantity("length", gt=0.0, le=1.0e5) = Field(  # type: ignore[valid-type]
        default=30.0, description="scale of fluctuation of the field along KP [m]"
    )
    sample_kps: tuple[KP, ...] = Field(  # type: ignore[valid-type]
        default=(), description="KPs of samples (not CPTs) that support the unit [m]"
    )

    @model_validator(mode="after")
    def _ordered(self) -> GroundUnit:
        for key in ("low", "best", "high"):
            value = getattr(self, key)
            if value is None:
                continue
            if self.parameter is None:
                raise KeyProblem("parameter", "names the soil key that low / best / high give")
            try:
                number = to_si(value, PARAMETER_DIMENSIONS[self.parameter])
            except ValueError as error:
                raise KeyProblem(key, str(error)) from None
            if not (math.isfinite(number) and number > 0.0):
                raise KeyProblem(key, f"must be a number greater than 0, got {value!r}")
            object.__setattr__(self, key, number)  # SI from here on (the section is frozen)
        if self.end_kp <= self.start_kp:
            raise KeyProblem(
                "end_kp",
                f"must be greater than start_kp ({self.start_kp:g} m), got {self.end_kp:g} m",
            )
        estimates = {k: getattr(self, k) for k in ("low", "best", "high")}
        low, best, high = (estimates[k] for k in ("low", "best", "high"))
        if low is not None and best is not None and low > best:
            raise KeyProblem("low", f"must be at most best ({best:g}), got {low:g}")
        if high is not None and best is not None and high < best:
            raise KeyProblem("high", f"must be at least best ({best:g}), got {high:g}")
        return self


class ConePenetrationTest(Section):
    """``[[route.cpts]]``: a CPT located along the route."""

    file: str = Field(min_length=1, description="CSV or AGS4 file, relative to the deck")
    kp: KP | None = Field(  # type: ignore[valid-type]
        default=None, description="KP of the CPT [m]; AGS4 default: projected LOCA position"
    )
    location: str | None = Field(default=None, description="AGS4 LOCA_ID")

    @model_validator(mode="after")
    def _located(self) -> ConePenetrationTest:
        if self.kp is None and not self.file.lower().endswith(".ags"):
            raise KeyProblem("kp", "is required for a CSV CPT (only AGS4 files carry a position)")
        return self


class TargetSection(Section):
    """``[[route.targets]]``: the target depth of lowering over a KP range."""

    start_kp: KP = Field(description="KP where the section begins [m]")  # type: ignore[valid-type]
    end_kp: KP = Field(description="KP where the section ends [m]")  # type: ignore[valid-type]
    depth_of_lowering: quantity("length", gt=0.0, le=10.0) = Field(  # type: ignore[valid-type]
        description="target depth of lowering, 0-10 m [m]"
    )

    @model_validator(mode="after")
    def _ordered(self) -> TargetSection:
        if self.end_kp <= self.start_kp:
            raise KeyProblem(
                "end_kp",
                f"must be greater than start_kp ({self.start_kp:g} m), got {self.end_kp:g} m",
            )
        return self


def _check_tiling(units: tuple[GroundUnit, ...]) -> None:
    """Units in KP order, each starting where the last ended (no gap, no overlap)."""
    for index in range(1, len(units)):
        before, unit = units[index - 1], units[index]
        join = unit.start_kp - before.end_kp
        if abs(join) > KP_JOIN_TOLERANCE:
            kind = "a gap" if join > 0.0 else "an overlap"
            raise KeyProblem(
                f"units[{index}].start_kp",
                f"must equal units[{index - 1}].end_kp ({before.end_kp:g} m): there is {kind} "
                f"of {abs(join):g} m between units {before.name!r} and {unit.name!r}",
            )


class RouteAssessmentKeys(Section):
    """The route assessment's keys of ``[route]`` (all optional for a plain run)."""

    geometry: str | None = Field(
        default=None, description="route file: CSV (kp, easting, northing) or GeoJSON"
    )
    start_kp: KP = Field(default=0.0, description="KP of a GeoJSON route's first vertex [m]")  # type: ignore[valid-type]
    origin: tuple[float, float] | None = Field(
        default=None, description="easting, northing of the deck's x = y = 0 [m]"
    )
    station_spacing: quantity("length", ge=0.5, le=1000.0) = Field(  # type: ignore[valid-type]
        default=10.0, description="distance between assessed stations, 0.5 m to 1 km [m]"
    )
    max_data_spacing: Length = Field(
        default=500.0, description="beyond this from any data: insufficient information [m]"
    )
    maximum_cpt_offset: Length = Field(
        default=100.0, description="largest distance of a CPT from the route [m]"
    )
    minimum_useful_speed: Velocity = Field(
        default=50.0 / 3600.0, description="slowest useful tow; slower: plough shallower [m/s]"
    )
    dol_reference: Literal["mean_seabed", "bedform_troughs"] = Field(
        default="mean_seabed",
        description="depth of lowering below the mean seabed or below the bedform troughs",
    )
    dynamic_bed: Literal["plane", "profile"] = Field(
        default="plane",
        description="bed of the dynamic-mode tow: 'plane' of the towed range's mean slope "
        "along, or 'profile', the deck's seabed sampled along the route (sandwaves, slopes; "
        "slower)",
    )
    dynamic_kp_range: tuple[KP, KP] | None = Field(  # type: ignore[valid-type]
        default=None,
        description="[start, end] KP the --mode dynamic tow covers in one run; "
        "default the whole route [m]",
    )
    reference_window: quantity("length", gt=0.0, le=1.0e4) = Field(  # type: ignore[valid-type]
        default=200.0, description="KP window of the reference level [m]"
    )
    slope_resolution: angle(0.05, 10.0) = Field(  # type: ignore[valid-type]
        default=math.radians(1.0), description="spacing of the solved slope table [rad]"
    )
    depth_resolution: quantity("length", ge=0.005, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.25, description="spacing of the solved depth table, 5 mm to 1 m [m]"
    )
    strength_resolution: float = Field(
        default=0.1, gt=0.0, le=1.0, description="spacing of the strength table in ln [-]"
    )
    seed: int = Field(default=1, ge=0, description="seed of the Monte Carlo fields")
    units: tuple[GroundUnit, ...] = Field(default=(), description="ground units by KP")
    cpts: tuple[ConePenetrationTest, ...] = Field(default=(), description="CPTs by KP")
    targets: tuple[TargetSection, ...] = Field(default=(), description="target DoL by KP")

    @model_validator(mode="after")
    def _units_tile_and_targets_apart(self) -> RouteAssessmentKeys:
        _check_tiling(self.units)
        ordered = sorted(enumerate(self.targets), key=lambda item: item[1].start_kp)
        for (_, before), (index, target) in zip(ordered, ordered[1:], strict=False):
            if target.start_kp < before.end_kp - KP_JOIN_TOLERANCE:
                raise KeyProblem(
                    f"targets[{index}].start_kp",
                    f"overlaps the target section ending at {before.end_kp:g} m",
                )
        if self.dynamic_kp_range is not None:
            first, last = self.dynamic_kp_range
            if last <= first:
                raise KeyProblem(
                    "dynamic_kp_range",
                    f"[start, end]: end must be greater than start ({first:g} m), got {last:g} m",
                )
        return self

    @property
    def is_assessment(self) -> bool:
        """Whether the section describes a route to assess (a geometry file is given)."""
        return self.geometry is not None
