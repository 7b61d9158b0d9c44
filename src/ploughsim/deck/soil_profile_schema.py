r"""Deck sections for layered soil profiles (``[soil.profile]``), and their conversion.

A soil profile is given in one of three ways: explicit ``layers``, a ``cpt`` file, or
``stations`` along the route, each station with its own layers or CPT. Depths are below
the seabed [m]; values take units as elsewhere in the deck (bare numbers are SI).

A property of a layer is written in one of three notations:

* constant: ``unit_weight = "9.5 kN/m^3"``;
* linear with depth: ``friction_angle = { top = "36 deg", gradient = "-2 deg/m" }`` --
  ``top`` is the value at the top of the layer and ``gradient`` the change per metre of
  depth, positive downwards. The gradient may also be written in the value's own unit
  (``gradient = "-2 deg"``), read as per metre;
* tabulated: ``undrained_shear_strength = { depth = [0.5, 3.0], value = ["5 kPa", "20 kPa"] }``
  -- linear interpolation between (depth, value) pairs, held constant beyond both ends.

Every layer gives ``submerged_unit_weight`` (buoyant, used under water) and may give
``dry_unit_weight`` (bulk, used onshore; required there). Sand needs ``friction_angle``
and ``permeability``; ``interface_friction_angle`` defaults to 2/3 of the friction angle.
Clay needs ``undrained_shear_strength``; its adhesion is ``adhesion`` or
``adhesion_factor`` times the strength (default 0.5); a clay layer must not have a
friction angle other than 0 (undrained, :math:`\phi = 0`). The ``bottom`` of the last
layer is omitted: it extends to infinity.

Allowed ranges, checked at the layer top, bottom and every table depth in the layer (an
open last layer down to 10 m below its top): friction angle 0-50 deg, interface
friction angle 0 deg to the friction angle, undrained shear strength 0-600 kPa (> 0 in
clay), adhesion 0 to the undrained shear strength, unit weights (0, 30] kN/m3,
permeability (0, 1] m/s.

A complete example::

    [soil.profile]
    maximum_slice_thickness = 0.1          # largest slice in a varying layer [m]

    [[soil.profile.layers]]
    top = 0.0
    bottom = 0.5
    kind = "sand"
    submerged_unit_weight = "9.5 kN/m^3"
    dry_unit_weight = "16 kN/m^3"
    friction_angle = { top = "36 deg", gradient = "-2 deg/m" }
    interface_friction_angle = "24 deg"
    permeability = "1e-4 m/s"

    [[soil.profile.layers]]
    top = 0.5                              # no bottom: the last layer
    kind = "clay"
    submerged_unit_weight = "7 kN/m^3"
    undrained_shear_strength = { depth = [0.5, 3.0], value = ["5 kPa", "20 kPa"] }
    adhesion_factor = 0.5

or, instead of ``layers``, a CPT (``.ags`` or ``.csv``; a relative path is taken from the
deck's folder)::

    [soil.profile.cpt]
    file = "site.ags"
    location = "CPT01"                     # LOCA_ID; needed if the file holds several
    submerged_unit_weight = "9 kN/m^3"
    cone_factor = 15                       # N_kt, 10-20
    net_area_ratio = 0.8
    layer_boundaries = [0.8]               # optional; else from the Ic class changes
    [soil.profile.cpt.overrides]           # optional; constant, linear (top = at the
    permeability = "2e-4 m/s"              # seabed) or tabulated, as for layers

or, varying along the route (properties interpolated linearly between stations of the
same layer structure, else the nearer station's profile)::

    [[soil.profile.stations]]
    distance = 0.0
    [[soil.profile.stations.layers]]
    top = 0.0
    kind = "sand"
    submerged_unit_weight = "9.5 kN/m^3"
    friction_angle = "35 deg"
    permeability = "1e-4 m/s"

    [[soil.profile.stations]]
    distance = "2 km"
    cpt = { file = "cpt_kp2.csv", submerged_unit_weight = "9 kN/m^3" }
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal

import numpy as np
from pydantic import (
    BeforeValidator,
    Field,
    create_model,
    field_validator,
    model_validator,
)

from ploughsim.deck.quantities import UnitWeight, quantity
from ploughsim.deck.section import Section
from ploughsim.depth_functions import (
    ConstantProperty,
    LinearProperty,
    PropertyFunction,
    TabulatedProperty,
)
from ploughsim.units import SI_UNITS, parse_quantity, registry, to_si

#: Depth below the top of an open last layer over which its properties are range-checked.
OPEN_LAYER_CHECK_DEPTH = 10.0


# The base shared by all deck sections (ploughsim.deck.section).
_Section = Section


def _gradient_converter(dimension: str):
    """Gradient per metre: ``"2 kPa/m"``, or ``"2 kPa"`` read as per metre, or SI per m."""
    target = SI_UNITS[dimension]

    def convert(value: object) -> float:
        if isinstance(value, str):
            try:
                parsed = parse_quantity(value)  # screened: no powers of numbers
                per_metre = registry().Quantity(1.0, f"({target}) / m")
                if parsed.dimensionality == per_metre.dimensionality:
                    number = float(parsed.to(f"({target}) / m").magnitude)
                    if math.isfinite(number):
                        return number
            except Exception:  # fall through to the plain conversion and its message
                pass
        return to_si(value, dimension)

    return convert


class PropertyVariation(_Section):
    """A layer property: constant (``top`` only), linear (``top`` and ``gradient``) or
    tabulated (``depth`` and ``value``). Subclasses fix the physical dimension."""

    dimension: ClassVar[str] = "dimensionless"
    top: float | None = Field(default=None, description="value at the layer top")
    gradient: float = Field(default=0.0, description="change per metre of depth, downwards")
    depth: tuple[float, ...] | None = Field(default=None, description="table depths [m]")
    value: tuple[float, ...] | None = Field(default=None, description="table values")

    @model_validator(mode="before")
    @classmethod
    def _constant(cls, data: object) -> object:
        if isinstance(data, dict | PropertyVariation):
            return data
        # A bare value is a constant; converting here puts its errors on the key itself.
        return {"top": to_si(data, cls.dimension)}

    @model_validator(mode="after")
    def _one_notation(self) -> PropertyVariation:
        tabulated = self.depth is not None or self.value is not None
        if tabulated and (self.top is not None or self.gradient != 0.0):
            raise ValueError(
                "give either a value (or { top, gradient }) or a table { depth, value }, not both"
            )
        if not tabulated and self.top is None:
            raise ValueError("give a value, { top = ..., gradient = ... } or { depth, value }")
        if tabulated:
            if self.depth is None or self.value is None or len(self.depth) != len(self.value):
                raise ValueError("depth and value must be lists of the same length")
            if not self.depth:
                raise ValueError("depth and value must hold at least one pair")
            if any(a >= b for a, b in zip(self.depth, self.depth[1:], strict=False)):
                raise ValueError("depth must increase strictly")
        return self

    def function(self, layer_top: float) -> PropertyFunction:
        """The model-layer property; a linear one has its ``top`` value at ``layer_top``."""
        if self.depth is not None and self.value is not None:
            return TabulatedProperty(self.depth, self.value)
        assert self.top is not None
        if self.gradient == 0.0:
            return ConstantProperty(self.top)
        return LinearProperty(self.top, self.gradient, layer_top)


def _property_model(dimension: str, title: str) -> type[PropertyVariation]:
    """A :class:`PropertyVariation` whose values convert to the SI unit of ``dimension``."""
    value = quantity(dimension)
    model = create_model(
        title,
        __base__=PropertyVariation,
        __module__=__name__,
        top=(value | None, Field(default=None, description="value at the layer top")),
        gradient=(
            Annotated[float, BeforeValidator(_gradient_converter(dimension))],
            Field(default=0.0, description="change per metre of depth, downwards"),
        ),
        depth=(
            tuple[quantity("length", ge=0.0), ...] | None,  # type: ignore[valid-type]
            Field(default=None, description="table depths below the seabed [m]"),
        ),
        value=(tuple[value, ...] | None, Field(default=None, description="table values")),  # type: ignore[valid-type]
    )
    model.dimension = dimension
    return model


AngleProperty = _property_model("angle", "AngleProperty")
PressureProperty = _property_model("pressure", "PressureProperty")
UnitWeightProperty = _property_model("unit_weight", "UnitWeightProperty")
PermeabilityProperty = _property_model("permeability", "PermeabilityProperty")

Depth = quantity("length", ge=0.0)


class Layer(_Section):
    """One soil layer; see the module docstring for the notations and ranges."""

    top: Depth = Field(description="depth of the layer top below the seabed [m]")  # type: ignore[valid-type]
    bottom: Depth | None = Field(  # type: ignore[valid-type]
        default=None, description="depth of the layer bottom [m]; omitted on the last layer"
    )
    kind: Literal["sand", "clay"]
    submerged_unit_weight: UnitWeightProperty = Field(description="buoyant unit weight [N/m3]")  # type: ignore[valid-type]
    dry_unit_weight: UnitWeightProperty | None = Field(  # type: ignore[valid-type]
        default=None, description="bulk unit weight, used onshore [N/m3]"
    )
    friction_angle: AngleProperty | None = Field(default=None, description="phi' [rad]")  # type: ignore[valid-type]
    interface_friction_angle: AngleProperty | None = Field(  # type: ignore[valid-type]
        default=None, description="delta [rad]; sand default 2/3 phi'"
    )
    undrained_shear_strength: PressureProperty | None = Field(  # type: ignore[valid-type]
        default=None, description="s_u [Pa]"
    )
    adhesion: PressureProperty | None = Field(default=None, description="c_a [Pa]")  # type: ignore[valid-type]
    adhesion_factor: quantity("dimensionless", ge=0.0, le=1.0) | None = Field(  # type: ignore[valid-type]
        default=None, description="alpha = c_a / s_u for clay [-], default 0.5"
    )
    permeability: PermeabilityProperty | None = Field(default=None, description="k [m/s]")  # type: ignore[valid-type]


_RANGES: dict[str, tuple[float, float, bool, str, float]] = {
    # name: (low, high, low_is_exclusive, unit shown, SI per unit shown)
    "submerged_unit_weight": (0.0, 30e3, True, "kN/m3", 1e3),
    "dry_unit_weight": (0.0, 30e3, True, "kN/m3", 1e3),
    "friction_angle": (0.0, math.radians(50.0), False, "deg", math.pi / 180.0),
    "undrained_shear_strength": (0.0, 600e3, False, "kPa", 1e3),
    "permeability": (0.0, 1.0, True, "m/s", 1.0),
}


def _check_range(
    function: PropertyFunction,
    depths: np.ndarray,
    limits: tuple[float, float, bool, str, float],
    key: str,
) -> None:
    """Refuse values outside ``limits`` = (low, high, low exclusive, unit, SI per unit)."""
    low, high, exclusive, unit, scale = limits
    sample = np.atleast_1d(function.value(depths))
    bad = (sample <= low if exclusive else sample < low) | (sample > high)
    if bad.any():
        allowed = (
            f"greater than {low / scale:g} {unit} and at most {high / scale:g} {unit}"
            if exclusive
            else f"between {low / scale:g} {unit} and {high / scale:g} {unit}"
        )
        raise ValueError(
            f"{key}: must be {allowed} from {depths[0]:g} m to {depths[-1]:g} m, got "
            f"{sample[bad][0] / scale:.4g} {unit} at {depths[bad][0]:g} m"
        )


def _check_depths(layer: Layer, bottom: float) -> np.ndarray:
    lowest = bottom if math.isfinite(bottom) else layer.top + OPEN_LAYER_CHECK_DEPTH
    depths = {layer.top, lowest}
    for name in Layer.model_fields:
        spec = getattr(layer, name)
        if getattr(spec, "depth", None):
            depths.update(z for z in spec.depth if layer.top < z < lowest)
    return np.array(sorted(depths))


def _check_layer(layer: Layer, bottom: float, key: str) -> None:
    """Ranges and kind consistency of one layer; raises ValueError naming ``key.field``."""
    depths = _check_depths(layer, bottom)
    where = f"from {depths[0]:g} m to {depths[-1]:g} m"

    def values(name: str) -> np.ndarray | None:
        spec = getattr(layer, name)
        return None if spec is None else np.atleast_1d(spec.function(layer.top).value(depths))

    for name, limits in _RANGES.items():
        spec = getattr(layer, name)
        if spec is not None:
            _check_range(spec.function(layer.top), depths, limits, f"{key}.{name}")
    friction = values("friction_angle")
    interface = values("interface_friction_angle")
    strength = values("undrained_shear_strength")
    adhesion = values("adhesion")
    if layer.kind == "clay":
        for name, sample in (("friction_angle", friction), ("interface_friction_angle", interface)):
            if sample is not None and np.any(sample != 0.0):
                raise ValueError(
                    f"{key}.{name}: must be 0 deg or omitted for kind = 'clay' "
                    "(undrained, phi = 0); use kind = 'sand' for a frictional soil"
                )
        if strength is None or np.any(strength <= 0.0):
            raise ValueError(
                f"{key}.undrained_shear_strength: required for kind = 'clay', "
                f"greater than 0 kPa and at most 600 kPa {where}"
            )
        if layer.adhesion is not None and layer.adhesion_factor is not None:
            raise ValueError(f"{key}.adhesion_factor: give adhesion or adhesion_factor, not both")
    else:
        if friction is None:
            raise ValueError(f"{key}.friction_angle: required for kind = 'sand' (0 to 50 deg)")
        if layer.permeability is None:
            raise ValueError(f"{key}.permeability: required for kind = 'sand' (0 to 1 m/s)")
        if layer.adhesion_factor is not None:
            raise ValueError(f"{key}.adhesion_factor: only for kind = 'clay'")
    if interface is not None:
        upper = friction if friction is not None else np.zeros_like(interface)
        bad = (interface < 0.0) | (interface > upper + 1e-12)
        if bad.any():
            raise ValueError(
                f"{key}.interface_friction_angle: must be between 0 deg and friction_angle "
                f"({np.degrees(upper[bad][0]):.4g} deg) {where}, got "
                f"{np.degrees(interface[bad][0]):.4g} deg at {depths[bad][0]:g} m"
            )
    if adhesion is not None:
        upper = strength if strength is not None else np.zeros_like(adhesion)
        bad = (adhesion < 0.0) | (adhesion > upper + 1e-9)
        if bad.any():
            raise ValueError(
                f"{key}.adhesion: must be between 0 kPa and undrained_shear_strength "
                f"({upper[bad][0] / 1e3:.4g} kPa) {where}, got {adhesion[bad][0] / 1e3:.4g} kPa "
                f"at {depths[bad][0]:g} m"
            )


def _check_layers(layers: tuple[Layer, ...], key: str) -> None:
    """Contiguity from the seabed, open last layer, and each layer's ranges."""
    if not layers:
        raise ValueError(f"{key}: give at least one layer")
    if layers[0].top != 0.0:
        raise ValueError(f"{key}[0].top: must be 0 m (the seabed), got {layers[0].top:g} m")
    for index, layer in enumerate(layers):
        last = index == len(layers) - 1
        if last:
            if layer.bottom is not None:
                raise ValueError(
                    f"{key}[{index}].bottom: omit it on the last layer, which extends to infinity"
                )
            bottom = math.inf
        else:
            if layer.bottom is None:
                raise ValueError(f"{key}[{index}].bottom: required on every layer but the last")
            if layer.bottom <= layer.top:
                raise ValueError(
                    f"{key}[{index}].bottom: must be greater than top ({layer.top:g} m), "
                    f"got {layer.bottom:g} m"
                )
            bottom = layer.bottom
            following = layers[index + 1].top
            if abs(following - bottom) > 1e-9:
                problem = "a gap" if following > bottom else "an overlap"
                raise ValueError(
                    f"{key}[{index + 1}].top: must equal {key}[{index}].bottom ({bottom:g} m), "
                    f"got {following:g} m ({problem} between the layers)"
                )
        _check_layer(layer, bottom, f"{key}[{index}]")


class CPTOverrides(_Section):
    """Values replacing those derived from the CPT (a linear ``top`` is at the seabed)."""

    friction_angle: AngleProperty | None = None  # type: ignore[valid-type]
    interface_friction_angle: AngleProperty | None = None  # type: ignore[valid-type]
    undrained_shear_strength: PressureProperty | None = None  # type: ignore[valid-type]
    adhesion: PressureProperty | None = None  # type: ignore[valid-type]
    permeability: PermeabilityProperty | None = None  # type: ignore[valid-type]


_OVERRIDE_RANGES: dict[str, tuple[float, float, bool, str, float]] = {
    "friction_angle": (0.0, math.radians(50.0), False, "deg", math.pi / 180.0),
    "interface_friction_angle": (0.0, math.radians(50.0), False, "deg", math.pi / 180.0),
    "undrained_shear_strength": (0.0, 600e3, False, "kPa", 1e3),
    "adhesion": (0.0, 600e3, False, "kPa", 1e3),
    "permeability": (0.0, 1.0, True, "m/s", 1.0),
}


class CPTSource(_Section):
    """A CPT file from which the layers are derived (see :func:`profile_from_cpt`)."""

    file: str = Field(description="AGS4 (.ags) or CSV (.csv) file, relative to the deck")
    location: str | None = Field(default=None, description="AGS4 LOCA_ID")
    test: str | None = Field(default=None, description="AGS4 SCPG_TESN (push number)")
    submerged_unit_weight: UnitWeight = Field(description="buoyant unit weight [N/m3]")
    dry_unit_weight: UnitWeight | None = Field(default=None, description="bulk, onshore")
    cone_factor: quantity("dimensionless", ge=10.0, le=20.0) = Field(  # type: ignore[valid-type]
        default=15.0, description="N_kt, 10 to 20 [-]"
    )
    net_area_ratio: quantity("dimensionless", gt=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.8, description="cone net area ratio a [-]"
    )
    adhesion_factor: quantity("dimensionless", ge=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.5, description="alpha = c_a / s_u in clay layers [-]"
    )
    friction_angle_correlation: Literal["kulhawy_mayne", "robertson_campanella"] = "kulhawy_mayne"
    layer_boundaries: tuple[quantity("length", gt=0.0), ...] | None = Field(  # type: ignore[valid-type]
        default=None, description="boundary depths [m]; else from Ic class changes"
    )
    minimum_layer_thickness: quantity("length", ge=0.0) = Field(  # type: ignore[valid-type]
        default=0.2, description="thinner Ic runs are merged [m]"
    )
    overrides: CPTOverrides | None = None

    @field_validator("file")
    @classmethod
    def _file_kind(cls, file: str) -> str:
        if not file.lower().endswith((".ags", ".csv")):
            raise ValueError(f"must end in .ags (AGS4) or .csv, got {file!r}")
        return file

    @field_validator("layer_boundaries")
    @classmethod
    def _increasing(cls, bounds: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if bounds and any(a >= b for a, b in zip(bounds, bounds[1:], strict=False)):
            raise ValueError("must increase strictly (depths below the seabed in m)")
        return bounds

    @model_validator(mode="after")
    def _override_ranges(self) -> CPTSource:
        if self.overrides is None:
            return self
        for name, limits in _OVERRIDE_RANGES.items():
            spec = getattr(self.overrides, name)
            if spec is not None:
                depths = np.array(sorted({0.0, OPEN_LAYER_CHECK_DEPTH, *(spec.depth or ())}))
                _check_range(spec.function(0.0), depths, limits, f"overrides.{name}")
        return self


class Station(_Section):
    """The soil at one distance along the route: its own layers or CPT."""

    distance: quantity("length") = Field(description="distance along the route [m]")  # type: ignore[valid-type]
    layers: tuple[Layer, ...] | None = None
    cpt: CPTSource | None = None

    @model_validator(mode="after")
    def _one_source(self) -> Station:
        if (self.layers is None) == (self.cpt is None):
            raise ValueError("give either layers or cpt for a station, not both or neither")
        if self.layers is not None:
            _check_layers(self.layers, "layers")
        return self


class SoilProfileSection(_Section):
    """``[soil.profile]``: layers, a CPT, or stations along the route (exactly one)."""

    maximum_slice_thickness: quantity("length", gt=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.1, description="largest slice in a layer whose properties vary [m], <= 1 m"
    )
    layers: tuple[Layer, ...] | None = None
    cpt: CPTSource | None = None
    stations: tuple[Station, ...] | None = None

    @model_validator(mode="after")
    def _one_source(self) -> SoilProfileSection:
        given = [name for name in ("layers", "cpt", "stations") if getattr(self, name) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of layers, cpt or stations"
                + (f" (got {', '.join(given)})" if given else "")
            )
        if self.layers is not None:
            _check_layers(self.layers, "layers")
        if self.stations is not None:
            if not self.stations:
                raise ValueError("stations: give at least one station")
            for index in range(1, len(self.stations)):
                before, after = self.stations[index - 1].distance, self.stations[index].distance
                if after <= before:
                    raise ValueError(
                        f"stations[{index}].distance: must be greater than that of "
                        f"stations[{index - 1}] ({before:g} m), got {after:g} m"
                    )
        return self
