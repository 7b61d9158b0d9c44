r"""Layered soil profiles: properties that vary with depth, layers, and along the route.

A :class:`SoilProfile` is a stack of contiguous :class:`SoilLayer` objects from the seabed
(depth :math:`z = 0`) downwards; the last layer extends to infinity. Each soil property
of a layer is a *property function* of the depth below the seabed :math:`z` [m]:

* :class:`ConstantProperty` -- :math:`p(z) = p_0`;
* :class:`LinearProperty` -- :math:`p(z) = p_0 + g\,(z - z_0)`, with :math:`z_0` the depth
  at which :math:`p_0` applies (the layer top when built from a deck);
* :class:`TabulatedProperty` -- linear interpolation between :math:`(z_i, p_i)` pairs,
  held constant beyond the first and last depth (clamped);
* :class:`ScaledProperty` -- :math:`c\,q(z)`, e.g. the interface friction angle
  :math:`\delta = \tfrac23 \phi'` or the clay adhesion :math:`c_a = \alpha s_u`;
* :class:`BlendedProperty` -- :math:`(1 - w)\,q_1(z) + w\,q_2(z)`, used along the route.

Every property function gives its value at any depth (vectorised) and its *exact* mean
over a depth interval, :math:`\bar p = \frac{1}{z_b - z_a}\int_{z_a}^{z_b} p(z)\,dz`,
analytically for the constant and linear forms and by the trapezoid rule over the
breakpoints for the tabulated form (exact, the function being piecewise linear).

:meth:`SoilProfile.slices` cuts the profile from the seabed to the cut depth into
:class:`~ploughsim.soil.layers.SoilSlice` objects for the share laws: a slice never
crosses a layer boundary, layers whose properties vary are further divided into equal
sub-slices no thicker than the maximum slice thickness, and each slice carries the exact
mean of every property over its own depth range. :meth:`SoilProfile.average` gives the
thickness-weighted means over :math:`[0, d]` for the calibrated one-number models.

:class:`RouteSoilProfile` holds profiles at stations along the route and blends them
linearly in between (see its docstring for the exact rule).

Units are SI throughout: depths [m], unit weight [N/m3], angles [rad], strengths and
adhesion [Pa], permeability [m/s]. The unit weight is the *effective* one: the caller
builds the profile with the buoyant unit weight :math:`\gamma'` for a submerged seabed or
with the bulk unit weight onshore.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ploughsim.depth_functions import (  # noqa: F401  (re-exported: the profile's API)
    BlendedProperty,
    ConstantProperty,
    LinearProperty,
    PropertyFunction,
    ScaledProperty,
    TabulatedProperty,
    as_property,
)
from ploughsim.soil.layers import SoilSlice

#: Names of the soil properties carried by a layer and by a :class:`SoilSlice`.
PROPERTY_NAMES: tuple[str, ...] = (
    "unit_weight",
    "friction_angle",
    "interface_friction_angle",
    "undrained_shear_strength",
    "adhesion",
    "permeability",
)

#: Interface friction angle over friction angle used when a sand layer gives no
#: :math:`\delta`: :math:`\delta = \tfrac23\phi'`, the usual value for steel on sand
#: (Potyondy 1961, "Skin friction between various soils and construction materials",
#: Géotechnique 11(4), 339-353, measured 0.54-0.76 for smooth to rough steel).
DEFAULT_INTERFACE_FRICTION_RATIO = 2.0 / 3.0

#: Adhesion factor :math:`\alpha = c_a / s_u` used when a clay layer gives no adhesion.
#: 0.5 is the value of the API alpha method for normally consolidated clay
#: (API RP 2GEO 2011: :math:`\alpha = 0.5\,\psi^{-0.5}` with :math:`\psi = s_u/\sigma'_{v0} = 1`).
DEFAULT_ADHESION_FACTOR = 0.5

#: Hydraulic conductivity used when a clay layer gives none [m/s]: clay in the
#: Robertson (2010) soil-behaviour-type table, 1e-10 to 1e-9 m/s. It does not enter the
#: undrained clay laws; it only keeps the slices complete.
DEFAULT_CLAY_PERMEABILITY = 1e-9

_SAME_DEPTH = 1e-9  # [m] tolerance for "the same boundary"


@dataclass(frozen=True)
class SoilLayer:
    r"""One soil layer between two depths below the seabed, each property a function of depth.

    Bare numbers are accepted for any property and become :class:`ConstantProperty`.

    Attributes
    ----------
    top, bottom
        Depths of the top and bottom of the layer below the seabed [m]; ``bottom`` may be
        ``math.inf`` (only for the last layer of a profile).
    kind
        ``"sand"`` (drained, frictional) or ``"clay"`` (undrained).
    unit_weight
        Effective unit weight: buoyant :math:`\gamma'` submerged, bulk onshore [N/m3].
    friction_angle
        :math:`\phi'` [rad]. Required for sand; 0 for clay if not given.
    interface_friction_angle
        :math:`\delta` [rad]. Sand default :math:`\tfrac23\phi'`
        (:data:`DEFAULT_INTERFACE_FRICTION_RATIO`); clay default 0.
    undrained_shear_strength
        :math:`s_u` [Pa]. Required for clay; 0 for sand if not given.
    adhesion
        :math:`c_a` [Pa]. Clay default :math:`\alpha s_u` with :math:`\alpha` =
        :data:`DEFAULT_ADHESION_FACTOR`; sand default 0.
    permeability
        Hydraulic conductivity :math:`k` [m/s]. Required for sand; clay default
        :data:`DEFAULT_CLAY_PERMEABILITY`.
    """

    top: float
    bottom: float
    kind: Literal["sand", "clay"]
    unit_weight: PropertyFunction
    friction_angle: PropertyFunction | None = None
    interface_friction_angle: PropertyFunction | None = None
    undrained_shear_strength: PropertyFunction | None = None
    adhesion: PropertyFunction | None = None
    permeability: PropertyFunction | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("sand", "clay"):
            raise ValueError(f"kind must be 'sand' or 'clay', got {self.kind!r}")
        if not (math.isfinite(self.top) and self.top >= 0.0):
            raise ValueError(f"top must be a finite depth >= 0 m, got {self.top}")
        if not self.bottom > self.top:
            raise ValueError(f"bottom ({self.bottom} m) must be below top ({self.top} m)")
        defaults: dict[str, PropertyFunction | float | None]
        if self.kind == "sand":
            if self.friction_angle is None:
                raise ValueError("friction_angle is required for a sand layer")
            if self.permeability is None:
                raise ValueError("permeability is required for a sand layer")
            friction = as_property(self.friction_angle)
            defaults = {
                "friction_angle": friction,
                "interface_friction_angle": ScaledProperty(
                    friction, DEFAULT_INTERFACE_FRICTION_RATIO
                ),
                "undrained_shear_strength": 0.0,
                "adhesion": 0.0,
                "permeability": None,
            }
        else:
            if self.undrained_shear_strength is None:
                raise ValueError("undrained_shear_strength is required for a clay layer")
            strength = as_property(self.undrained_shear_strength)
            defaults = {
                "friction_angle": 0.0,
                "interface_friction_angle": 0.0,
                "undrained_shear_strength": strength,
                "adhesion": ScaledProperty(strength, DEFAULT_ADHESION_FACTOR),
                "permeability": DEFAULT_CLAY_PERMEABILITY,
            }
        object.__setattr__(self, "unit_weight", as_property(self.unit_weight))
        for name, default in defaults.items():
            given = getattr(self, name)
            chosen = default if given is None else given
            object.__setattr__(self, name, as_property(chosen))

    @property
    def varies(self) -> bool:
        """Whether any property changes with depth within the layer."""
        return any(getattr(self, name).varies for name in PROPERTY_NAMES)

    def property(self, name: str) -> PropertyFunction:
        """The property function called ``name`` (one of :data:`PROPERTY_NAMES`)."""
        if name not in PROPERTY_NAMES:
            raise KeyError(f"unknown soil property {name!r}; allowed: {', '.join(PROPERTY_NAMES)}")
        return getattr(self, name)


@dataclass(frozen=True)
class SoilProfile:
    """Contiguous soil layers from the seabed down; the last extends to infinity.

    Attributes
    ----------
    layers
        The layers in order. The first starts at 0 m; each starts where the previous one
        ends. The last layer extends to infinity whatever its ``bottom`` (a finite bottom
        on the last layer is only the depth its data reach).
    maximum_slice_thickness
        Default largest sub-slice thickness [m] used by :meth:`slices` in layers whose
        properties vary with depth.

    Raises
    ------
    ValueError
        If there are no layers, the first does not start at 0 m, consecutive layers leave a
        gap or overlap, or a layer other than the last has an infinite bottom. The message
        names the layer index.
    """

    layers: tuple[SoilLayer, ...]
    maximum_slice_thickness: float = 0.1
    _tops: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        layers = tuple(self.layers)
        object.__setattr__(self, "layers", layers)
        if not layers:
            raise ValueError("a soil profile needs at least one layer")
        if abs(layers[0].top) > _SAME_DEPTH:
            raise ValueError(f"layer 0: top must be 0 m (the seabed), got {layers[0].top:g} m")
        for index in range(1, len(layers)):
            above, layer = layers[index - 1], layers[index]
            if math.isinf(above.bottom):
                raise ValueError(f"layer {index - 1}: only the last layer may extend to infinity")
            if abs(layer.top - above.bottom) > _SAME_DEPTH:
                problem = "gap" if layer.top > above.bottom else "overlap"
                raise ValueError(
                    f"layer {index}: top ({layer.top:g} m) must equal the bottom of layer "
                    f"{index - 1} ({above.bottom:g} m); the layers {problem}"
                )
        if not (math.isfinite(self.maximum_slice_thickness) and self.maximum_slice_thickness > 0):
            raise ValueError(
                f"maximum_slice_thickness must be > 0 m, got {self.maximum_slice_thickness}"
            )
        object.__setattr__(self, "_tops", tuple(layer.top for layer in layers))

    def _extent(self, index: int) -> tuple[float, float]:
        layer = self.layers[index]
        bottom = math.inf if index == len(self.layers) - 1 else layer.bottom
        return layer.top, bottom

    def layer_at(self, depth: float) -> SoilLayer:
        """The layer containing ``depth`` [m] (a boundary belongs to the layer below)."""
        return self.layers[max(0, bisect_right(self._tops, depth) - 1)]

    def slices(self, cut_depth: float, maximum_thickness: float | None = None) -> list[SoilSlice]:
        """Slices of uniform soil from the seabed to ``cut_depth``.

        Parameters
        ----------
        cut_depth
            Depth of the cut below the seabed [m]. Zero or negative (share above the
            seabed) gives an empty list.
        maximum_thickness
            Largest slice thickness [m] in layers whose properties vary with depth;
            ``None`` uses :attr:`maximum_slice_thickness`. Layers with constant properties
            give one slice whatever their thickness.

        Returns
        -------
        list of SoilSlice
            Contiguous slices covering ``[0, cut_depth]`` exactly, split at every layer
            boundary; each slice carries the exact mean of each property over its depths.

        Raises
        ------
        ValueError
            If ``cut_depth`` is not finite, or a property mean is negative in a slice (a
            linear property extrapolated beyond where it is physical).
        """
        if not math.isfinite(cut_depth):
            raise ValueError(f"cut_depth must be a finite depth in m, got {cut_depth}")
        thickness_limit = (
            self.maximum_slice_thickness if maximum_thickness is None else maximum_thickness
        )
        if not (math.isfinite(thickness_limit) and thickness_limit > 0.0):
            raise ValueError(f"maximum_thickness must be > 0 m, got {thickness_limit}")
        result: list[SoilSlice] = []
        for index, layer in enumerate(self.layers):
            top, bottom = self._extent(index)
            if top >= cut_depth:
                break
            bottom = min(bottom, cut_depth)
            count = 1
            if layer.varies:
                # The small allowance keeps 0.3 m / 0.1 m at 3 slices despite rounding.
                count = max(1, math.ceil((bottom - top) / thickness_limit - 1e-9))
            edges = np.linspace(top, bottom, count + 1)
            edges[0], edges[-1] = top, bottom
            for upper, lower in zip(edges[:-1], edges[1:], strict=True):
                result.append(_slice_of(layer, index, float(upper), float(lower)))
        return result

    def average(self, cut_depth: float) -> dict[str, float]:
        """Thickness-weighted mean of every property over ``[0, cut_depth]``.

        Parameters
        ----------
        cut_depth
            Depth below the seabed [m]. For ``cut_depth <= 0`` the values at the seabed
            are returned (the limit of the mean as the depth goes to zero).

        Returns
        -------
        dict
            ``{name: mean}`` for every name of :data:`PROPERTY_NAMES`, in SI units. The
            permeability is the arithmetic mean (flow along the layers); ``unit_weight``
            times ``cut_depth`` is the vertical effective stress at ``cut_depth``.
        """
        if not math.isfinite(cut_depth):
            raise ValueError(f"cut_depth must be a finite depth in m, got {cut_depth}")
        if cut_depth <= 0.0:
            layer = self.layers[0]
            return {name: float(layer.property(name).value(0.0)) for name in PROPERTY_NAMES}
        totals = dict.fromkeys(PROPERTY_NAMES, 0.0)
        for index, layer in enumerate(self.layers):
            top, bottom = self._extent(index)
            if top >= cut_depth:
                break
            bottom = min(bottom, cut_depth)
            for name in PROPERTY_NAMES:
                totals[name] += layer.property(name).integral(top, bottom)
        return {name: total / cut_depth for name, total in totals.items()}

    def vertical_effective_stress(self, depth: float) -> float:
        r"""Vertical effective stress :math:`\sigma'_{v0} = \int_0^z \gamma\,dz` [Pa] at ``depth``.

        With the buoyant unit weight this is the effective stress under water; with the
        bulk unit weight onshore (dry) it is the total stress.
        """
        if depth <= 0.0:
            return 0.0
        return self.average(depth)["unit_weight"] * depth

    def same_structure(self, other: SoilProfile) -> bool:
        """Whether ``other`` has the same layer boundaries and kinds (properties may differ)."""
        if len(self.layers) != len(other.layers):
            return False
        for index, (mine, theirs) in enumerate(zip(self.layers, other.layers, strict=True)):
            if mine.kind != theirs.kind or abs(mine.top - theirs.top) > _SAME_DEPTH:
                return False
            last = index == len(self.layers) - 1
            if not last and abs(mine.bottom - theirs.bottom) > _SAME_DEPTH:
                return False
        return True


def _slice_of(layer: SoilLayer, index: int, top: float, bottom: float) -> SoilSlice:
    means = {name: layer.property(name).mean(top, bottom) for name in PROPERTY_NAMES}
    for name, mean in means.items():
        if mean < 0.0 or not math.isfinite(mean):
            raise ValueError(
                f"layer {index}: {name} has mean {mean:.4g} (SI) between {top:g} m and "
                f"{bottom:g} m; it must be finite and >= 0 (check the gradient or table)"
            )
    return SoilSlice(top=top, bottom=bottom, kind=layer.kind, **means)


@dataclass(frozen=True)
class RouteSoilProfile:
    """Soil profiles at stations along the route, blended in between.

    Rule between two neighbouring stations at distances :math:`x_1 < x_2`, with
    :math:`w = (x - x_1)/(x_2 - x_1)`:

    * :meth:`slices` and :meth:`profile_at`: when both stations have the same layer
      structure (same boundaries and kinds, see :meth:`SoilProfile.same_structure`) every
      property is interpolated linearly, :math:`(1 - w) p_1 + w p_2`, which makes each
      slice property the linear interpolation of the two stations' slice properties.
      Otherwise the nearer station's profile is used unchanged, switching at the midpoint
      (at exactly the midpoint the station further along the route).
    * :meth:`average`: the thickness-weighted means are always interpolated linearly
      between the two stations, whatever their layer structure, so that the calibrated
      one-number models see no jump; this can differ from averaging :meth:`slices` where
      the structures differ.

    Before the first station and beyond the last, the end station applies. A single
    station gives a soil uniform along the route.

    Attributes
    ----------
    distances
        Station distances along the route [m], strictly increasing.
    profiles
        The profile at each station.
    """

    distances: tuple[float, ...]
    profiles: tuple[SoilProfile, ...]

    def __post_init__(self) -> None:
        distances = tuple(float(x) for x in self.distances)
        profiles = tuple(self.profiles)
        object.__setattr__(self, "distances", distances)
        object.__setattr__(self, "profiles", profiles)
        if not profiles or len(distances) != len(profiles):
            raise ValueError(
                "a route soil profile needs at least one station and one distance per profile "
                f"(got {len(distances)} distances and {len(profiles)} profiles)"
            )
        for index in range(len(distances)):
            if not math.isfinite(distances[index]):
                raise ValueError(f"station {index}: distance must be finite")
            if index and distances[index] <= distances[index - 1]:
                raise ValueError(
                    f"station {index}: distance ({distances[index]:g} m) must be greater than "
                    f"that of station {index - 1} ({distances[index - 1]:g} m)"
                )

    def _neighbours(self, distance: float) -> tuple[int, int, float]:
        """Indices of the stations either side of ``distance`` and the weight of the second."""
        if not math.isfinite(distance):
            raise ValueError(f"distance must be finite, got {distance}")
        if distance <= self.distances[0]:
            return 0, 0, 0.0
        if distance >= self.distances[-1]:
            last = len(self.distances) - 1
            return last, last, 0.0
        second = bisect_right(self.distances, distance)
        first = second - 1
        span = self.distances[second] - self.distances[first]
        return first, second, (distance - self.distances[first]) / span

    def profile_at(self, distance: float) -> SoilProfile:
        """The soil profile at ``distance`` along the route [m] (see the class docstring)."""
        first, second, weight = self._neighbours(distance)
        profile_1, profile_2 = self.profiles[first], self.profiles[second]
        if weight == 0.0 or first == second:
            return profile_1
        if not profile_1.same_structure(profile_2):
            return profile_2 if weight >= 0.5 else profile_1
        layers = []
        for index, (layer_1, layer_2) in enumerate(
            zip(profile_1.layers, profile_2.layers, strict=True)
        ):
            last = index == len(profile_1.layers) - 1
            blended = {
                name: BlendedProperty(layer_1.property(name), layer_2.property(name), weight)
                for name in PROPERTY_NAMES
            }
            bottom = math.inf if last else layer_1.bottom
            layers.append(SoilLayer(layer_1.top, bottom, layer_1.kind, **blended))
        thickness = min(profile_1.maximum_slice_thickness, profile_2.maximum_slice_thickness)
        return SoilProfile(tuple(layers), maximum_slice_thickness=thickness)

    def slices(
        self, cut_depth: float, distance: float, maximum_thickness: float | None = None
    ) -> list[SoilSlice]:
        """Slices from the seabed to ``cut_depth`` [m] at ``distance`` [m] along the route.

        See :meth:`SoilProfile.slices` for the slicing and the class docstring for the
        blending between stations.
        """
        return self.profile_at(distance).slices(cut_depth, maximum_thickness)

    def average(self, cut_depth: float, distance: float) -> dict[str, float]:
        """Property means over ``[0, cut_depth]`` at ``distance``, linear between stations."""
        first, second, weight = self._neighbours(distance)
        averages_1 = self.profiles[first].average(cut_depth)
        if weight == 0.0 or first == second:
            return averages_1
        averages_2 = self.profiles[second].average(cut_depth)
        return {
            name: (1.0 - weight) * averages_1[name] + weight * averages_2[name]
            for name in PROPERTY_NAMES
        }
