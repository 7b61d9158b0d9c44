r"""Planar-wedge passive soil resistance of a 2-D blade per unit width (Reece's equation).

A blade of rake :math:`\alpha` (face angle from horizontal, measured on the soil side)
pushes a rigid wedge of soil up a planar rupture surface inclined at :math:`\beta` to the
horizontal, from the blade tip to the soil surface. The force balance of the wedge gives
the passive force per unit width (Reece 1964; Hettiaratchi, Witney & Reece 1966),

.. math::
    P = \gamma d^2 N_\gamma + c\,d\,N_c + c_a d\,N_{ca} + q\,d\,N_q
        + \frac{\gamma v^2}{g}\,d\,N_a ,

with the McKyes & Ali (1977) planar-wedge factors (McKyes 1985, ch. 4), written with
:math:`D_\beta = \cos(\alpha+\delta) + \sin(\alpha+\delta)\cot(\beta+\phi)`:

.. math::
    N_\gamma = \frac{\cot\alpha + \cot\beta}{2 D_\beta},\quad
    N_c = \frac{1 + \cot\beta\cot(\beta+\phi)}{D_\beta},\quad
    N_{ca} = \frac{1 - \cot\alpha\cot(\beta+\phi)}{D_\beta},\quad
    N_q = \frac{\cot\alpha + \cot\beta}{D_\beta},\quad
    N_a = \frac{\tan\beta + \cot(\beta+\phi)}{D_\beta\,(1 + \tan\beta\cot\alpha)} .

:math:`\beta` is chosen to minimise :math:`P` (the passive force is the least over the
admissible mechanisms, :func:`minimise_over_rupture_angle`).

Derivation of the factors (x forward in the direction of travel, z up) [D, checked
against the :math:`N_\gamma, N_c, N_a` of the docs/references.md#wedge-theory]. Forces on the
wedge, per unit width:

* the blade force :math:`P`, inclined at :math:`\delta` to the face normal
  :math:`(\sin\alpha, \cos\alpha)`; since the soil slides up the face, the friction on the
  soil points down the face :math:`(\cos\alpha, -\sin\alpha)`, so
  :math:`P\,(\sin(\alpha+\delta),\ \cos(\alpha+\delta))`;
* the blade adhesion :math:`C_a = c_a d/\sin\alpha`, down the face;
* the reaction :math:`R` of the soil below the rupture plane, at :math:`\phi` to its normal
  and opposing the wedge's motion up the plane: :math:`R\,(-\sin(\beta+\phi),\
  \cos(\beta+\phi))`;
* the cohesion :math:`C = c\,d/\sin\beta` along the plane, :math:`-C(\cos\beta,\sin\beta)`;
* the weight :math:`W = \tfrac12\gamma d^2(\cot\alpha+\cot\beta)` and the surcharge
  :math:`Q = q\,d(\cot\alpha+\cot\beta)`, downward;
* the inertia of the soil accelerated to the wedge velocity along the rupture plane,
  :math:`I = (\gamma/g)\,v^2 d\,\sin\alpha/\sin(\alpha+\beta)`, like :math:`C` along the
  plane (McKyes 1985).

Eliminating :math:`R` between the x and z balances:

.. math::
    P D_\beta = W + Q + C[\sin\beta + \cos\beta\cot(\beta+\phi)]
        + I[\sin\beta + \cos\beta\cot(\beta+\phi)]
        + C_a[\sin\alpha - \cos\alpha\cot(\beta+\phi)] ,

and :math:`C_a[\sin\alpha - \cos\alpha\cot(\beta+\phi)] = c_a d\,[1 - \cot\alpha
\cot(\beta+\phi)]`, which is :math:`N_{ca}` (the form of McKyes 1985).

Forces on the tool (the reaction of :math:`P` and :math:`C_a`), horizontal backward and
vertical upward:

.. math::
    H = P\sin(\alpha+\delta) + C_a\cos\alpha, \qquad
    V = -P\cos(\alpha+\delta) + C_a\sin\alpha ,

so the tool is pulled **down** when :math:`\alpha+\delta < 90^\circ`
(docs/references.md#wedge-theory, sign check). Reece's universal equation folds the
adhesion into :math:`P` at :math:`\delta`; here, as in McKyes (1985), the blade adhesion
:math:`C_a` also acts on the tool along the face, because the factor :math:`N_{ca}` was
derived with it acting on the soil (action equals reaction).

Heights of action above the blade tip, as fractions of :math:`d`: the weight term is a
pressure growing linearly with depth, :math:`d/3`; the cohesion, adhesion, surcharge and
inertia terms are uniform over the face, :math:`d/2` [D].

Admissible rupture angles: all denominators are positive for
:math:`0 < \beta < \min(90^\circ,\ 180^\circ - \alpha - \delta - \phi)` (:math:`\sin\beta
> 0`, :math:`\cos\beta > 0`, :math:`\sin(\beta+\phi) > 0` and :math:`D_\beta =
\sin(\alpha+\delta+\beta+\phi)/\sin(\beta+\phi) > 0`; then also
:math:`1 + \tan\beta\cot\alpha = \sin(\alpha+\beta)/(\sin\alpha\cos\beta) > 0`). Planes
steeper than :math:`90^\circ - \phi` are admitted (their reaction :math:`R` then points
downward); for the usual rakes the minimum lies well inside :math:`\beta < 90^\circ-\phi`.

Validity: a planar rupture surface (exact for a smooth vertical wall, where it reproduces
Rankine; an upper estimate of the log-spiral solution for rough walls and small rakes,
Hettiaratchi & Reece), a rigid-plastic Mohr–Coulomb soil, steady cutting, and a blade
deeper than wide enough for 2-D behaviour ("wide blade"; narrow tines need the 3-D side
crescents of :mod:`ploughsim.soil.wedge_model`). The inertia term is negligible at plough
speeds (:math:`v^2/(g d) \approx 0.006`, notes 1.2).

References
----------
Reece, A. R. (1964) The fundamental equation of earth-moving mechanics. Proc. Inst. Mech.
Eng. 179(3F) [K: via the notes and secondary sources].
Hettiaratchi, D. R. P., Witney, B. D. & Reece, A. R. (1966) The calculation of passive
pressure in two-dimensional soil failure. J. Agric. Eng. Res. 11 [K].
McKyes, E. & Ali, O. S. (1977) The cutting of soil by narrow blades. J. Terramechanics 14
[K: factors as recorded in the notes; :math:`N_{ca}` and :math:`N_q` derived here].
McKyes, E. (1985) Soil cutting and tillage. Elsevier [K].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ploughsim.soil.layers import SoilSlice

#: Standard gravity [m/s2].
GRAVITY = 9.80665

#: Names of the terms of Reece's equation, in order.
TERM_NAMES = ("weight", "cohesion", "adhesion", "surcharge", "inertia")

#: Height of action of each term above the blade tip, as a fraction of the depth [-].
HEIGHT_FRACTIONS = {
    "weight": 1.0 / 3.0,
    "cohesion": 0.5,
    "adhesion": 0.5,
    "surcharge": 0.5,
    "inertia": 0.5,
}

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
#: Margin kept from the ends of the admissible rupture-angle range [rad].
_ANGLE_MARGIN = 1e-9


def _as_float(value: np.ndarray) -> np.ndarray | float:
    """A 0-d array as a Python float, other arrays unchanged."""
    return float(value) if np.ndim(value) == 0 else value


@dataclass(frozen=True)
class WedgeFactors:
    """The McKyes & Ali factors at given angles [-] (see the module docstring).

    Attributes
    ----------
    weight, cohesion, adhesion, surcharge, inertia
        :math:`N_\\gamma, N_c, N_{ca}, N_q, N_a` [-].
    """

    weight: np.ndarray | float
    cohesion: np.ndarray | float
    adhesion: np.ndarray | float
    surcharge: np.ndarray | float
    inertia: np.ndarray | float


def _factors(rake, rupture_angle, friction_angle, interface_friction_angle):
    """The five factors as arrays (no checks)."""
    cot_rake = 1.0 / np.tan(rake)
    cot_rupture = 1.0 / np.tan(rupture_angle)
    cot_plane = 1.0 / np.tan(rupture_angle + friction_angle)
    tool_angle = rake + interface_friction_angle
    denominator = np.cos(tool_angle) + np.sin(tool_angle) * cot_plane
    surface = cot_rake + cot_rupture
    weight = surface / (2.0 * denominator)
    cohesion = (1.0 + cot_rupture * cot_plane) / denominator
    adhesion = (1.0 - cot_rake * cot_plane) / denominator
    surcharge = surface / denominator
    inertia = (np.tan(rupture_angle) + cot_plane) / (
        denominator * (1.0 + np.tan(rupture_angle) * cot_rake)
    )
    return weight, cohesion, adhesion, surcharge, inertia


def wedge_factors(rake, rupture_angle, friction_angle, interface_friction_angle) -> WedgeFactors:
    r"""McKyes & Ali (1977) planar-wedge factors :math:`N_\gamma, N_c, N_{ca}, N_q, N_a` [-].

    Parameters
    ----------
    rake
        Blade rake :math:`\alpha` from horizontal [rad], :math:`0 < \alpha < 180^\circ`.
    rupture_angle
        Rupture-plane inclination :math:`\beta` [rad], within
        :func:`rupture_angle_upper_bound`.
    friction_angle
        Soil friction angle :math:`\phi` [rad].
    interface_friction_angle
        Soil-blade friction angle :math:`\delta` [rad].

    Returns
    -------
    WedgeFactors
        Arrays broadcast from the inputs (floats for scalar inputs). Equations in the
        module docstring.
    """
    values = _factors(
        *(
            np.asarray(x, dtype=float)
            for x in (rake, rupture_angle, friction_angle, interface_friction_angle)
        )
    )
    return WedgeFactors(*(_as_float(np.asarray(v)) for v in values))


def rupture_angle_upper_bound(rake, friction_angle, interface_friction_angle):
    r"""Upper end of the admissible rupture angles, :math:`\min(90^\circ, 180^\circ -
    \alpha - \delta - \phi)` [rad] (all factor denominators positive below it).
    """
    rake = np.asarray(rake, dtype=float)
    return np.minimum(
        0.5 * np.pi,
        np.pi - rake - np.asarray(friction_angle) - np.asarray(interface_friction_angle),
    )


@dataclass(frozen=True)
class WedgeSolution:
    r"""The minimising planar wedge of a 2-D blade, per unit width.

    All attributes are arrays broadcast from the inputs of
    :func:`minimise_over_rupture_angle` (floats for scalar inputs).

    Attributes
    ----------
    passive_force
        :math:`P` [N/m], the sum of the five terms.
    rupture_angle
        Minimising :math:`\beta^*` [rad].
    weight, cohesion, adhesion, surcharge, inertia
        :math:`\gamma d^2 N_\gamma`, :math:`c d N_c`, :math:`c_a d N_{ca}`,
        :math:`q d N_q`, :math:`(\gamma v^2/g) d N_a` at :math:`\beta^*` [N/m].
    rupture_distance_ratio
        :math:`m = \cot\alpha + \cot\beta^*`: forward distance from the top of the blade
        to where the rupture plane reaches the surface, over the depth [-].
    blade_adhesion
        :math:`C_a = c_a d/\sin\alpha` acting along the face on the blade [N/m] (not part
        of :math:`P`; see the module docstring).
    depth, rake, interface_friction_angle
        The inputs :math:`d` [m], :math:`\alpha` [rad] and :math:`\delta` [rad].
    """

    passive_force: np.ndarray | float
    rupture_angle: np.ndarray | float
    weight: np.ndarray | float
    cohesion: np.ndarray | float
    adhesion: np.ndarray | float
    surcharge: np.ndarray | float
    inertia: np.ndarray | float
    rupture_distance_ratio: np.ndarray | float
    blade_adhesion: np.ndarray | float
    depth: np.ndarray | float
    rake: np.ndarray | float
    interface_friction_angle: np.ndarray | float

    @property
    def terms(self) -> dict[str, np.ndarray | float]:
        """The five terms of :math:`P` by name [N/m]."""
        return {name: getattr(self, name) for name in TERM_NAMES}

    @property
    def height_fractions(self) -> dict[str, float]:
        """Height of action of each term above the tip, as a fraction of the depth [-]."""
        return dict(HEIGHT_FRACTIONS)

    @property
    def horizontal_force(self) -> np.ndarray | float:
        r""":math:`H = P\sin(\alpha+\delta) + C_a\cos\alpha` on the tool, backward [N/m]."""
        return _as_float(
            np.asarray(
                self.passive_force * np.sin(self.rake + self.interface_friction_angle)
                + self.blade_adhesion * np.cos(self.rake)
            )
        )

    @property
    def vertical_force(self) -> np.ndarray | float:
        r""":math:`V = -P\cos(\alpha+\delta) + C_a\sin\alpha` on the tool, **upward**
        positive [N/m] (negative: pulled down, when :math:`\alpha+\delta<90^\circ`)."""
        return _as_float(
            np.asarray(
                -self.passive_force * np.cos(self.rake + self.interface_friction_angle)
                + self.blade_adhesion * np.sin(self.rake)
            )
        )


def _terms_at(
    rupture_angle,
    rake,
    friction,
    interface,
    depth,
    unit_weight,
    cohesion,
    adhesion,
    surcharge,
    inertia_pressure,
):
    """The five terms [N/m] at the given rupture angles (arrays broadcast)."""
    n_weight, n_cohesion, n_adhesion, n_surcharge, n_inertia = _factors(
        rake, rupture_angle, friction, interface
    )
    return (
        unit_weight * depth**2 * n_weight,
        cohesion * depth * n_cohesion,
        adhesion * depth * n_adhesion,
        surcharge * depth * n_surcharge,
        inertia_pressure * depth * n_inertia,
    )


class _Objective:
    r"""P(beta) with the parts that do not depend on the rupture angle precomputed."""

    def __init__(
        self,
        rake,
        friction,
        interface,
        depth,
        unit_weight,
        cohesion,
        adhesion,
        surcharge,
        inertia_pressure,
    ):
        self.friction = friction
        self.cot_rake = 1.0 / np.tan(rake)
        self.cos_tool = np.cos(rake + interface)
        self.sin_tool = np.sin(rake + interface)
        self.weight = 0.5 * unit_weight * depth**2 + surcharge * depth
        self.cohesion = cohesion * depth
        self.adhesion = adhesion * depth
        self.inertia = inertia_pressure * depth

    def __call__(self, rupture_angle):
        tan_rupture = np.tan(rupture_angle)
        cot_plane = 1.0 / np.tan(rupture_angle + self.friction)
        cot_rupture = 1.0 / tan_rupture
        numerator = (
            self.weight * (self.cot_rake + cot_rupture)
            + self.cohesion * (1.0 + cot_rupture * cot_plane)
            + self.adhesion * (1.0 - self.cot_rake * cot_plane)
            + self.inertia * (tan_rupture + cot_plane) / (1.0 + tan_rupture * self.cot_rake)
        )
        return numerator / (self.cos_tool + self.sin_tool * cot_plane)


def passive_force_terms(
    rake,
    rupture_angle,
    friction_angle,
    interface_friction_angle,
    depth,
    unit_weight,
    cohesion=0.0,
    adhesion=0.0,
    surcharge=0.0,
    speed=0.0,
    *,
    gravity: float = GRAVITY,
) -> dict[str, np.ndarray | float]:
    r"""The five terms of Reece's equation at a **given** rupture angle [N/m].

    :math:`\gamma d^2 N_\gamma,\ c d N_c,\ c_a d N_{ca},\ q d N_q,\ (\gamma v^2/g) d N_a`
    with the factors of :func:`wedge_factors`. Units: angles [rad], depth [m], unit weight
    [N/m3], cohesion, adhesion and surcharge [Pa], speed [m/s]. Use
    :func:`minimise_over_rupture_angle` for the passive force itself.
    """
    arrays = [
        np.asarray(x, dtype=float)
        for x in (
            rupture_angle,
            rake,
            friction_angle,
            interface_friction_angle,
            depth,
            unit_weight,
            cohesion,
            adhesion,
            surcharge,
        )
    ]
    inertia_pressure = arrays[5] * np.asarray(speed, dtype=float) ** 2 / gravity
    values = _terms_at(*arrays, inertia_pressure)
    return {name: _as_float(np.asarray(v)) for name, v in zip(TERM_NAMES, values, strict=True)}


def minimise_over_rupture_angle(
    rake,
    friction_angle,
    interface_friction_angle,
    depth,
    unit_weight,
    cohesion=0.0,
    adhesion=0.0,
    surcharge=0.0,
    speed=0.0,
    *,
    gravity: float = GRAVITY,
    scan_points: int = 48,
    iterations: int = 48,
) -> WedgeSolution:
    r"""Passive force of the minimising planar wedge, per unit width (vectorised).

    .. math:: P = \min_{0<\beta<\beta_{max}} \Big[\gamma d^2 N_\gamma + c d N_c
              + c_a d N_{ca} + q d N_q + \frac{\gamma v^2}{g} d N_a\Big],
              \qquad \beta_{max} = \min(90^\circ, 180^\circ-\alpha-\delta-\phi)

    Method: a coarse scan of ``scan_points`` rupture angles evenly spread over the
    admissible range, then a golden-section search in the two scan intervals around the
    smallest value (``iterations`` steps shrink the bracket by :math:`0.618^{48} \approx
    10^{-10}`). All inputs broadcast together; every case is solved at once, so tens of
    thousands of cases take a few tens of milliseconds. :math:`P(\beta)` tends to
    infinity at both ends of the range when :math:`\gamma`, :math:`c` or :math:`q` is
    positive, so the minimum is interior; where :math:`P` does not depend on
    :math:`\beta` (smooth vertical wall in frictionless soil with weight only) any
    :math:`\beta` is returned.

    Parameters
    ----------
    rake
        Blade rake :math:`\alpha` from horizontal [rad].
    friction_angle
        :math:`\phi` [rad]; 0 for undrained clay.
    interface_friction_angle
        :math:`\delta` [rad].
    depth
        Cut depth :math:`d` [m] (0 gives zero force).
    unit_weight
        :math:`\gamma` [N/m3]; buoyant :math:`\gamma'` under water.
    cohesion, adhesion, surcharge
        :math:`c`, :math:`c_a`, :math:`q` [Pa].
    speed
        Cutting speed :math:`v` [m/s] (inertia term).
    gravity
        :math:`g` [m/s2].

    Returns
    -------
    WedgeSolution

    Raises
    ------
    ValueError
        If no rupture angle is admissible (:math:`\alpha+\delta+\phi \ge 180^\circ`).
    """
    arrays = np.broadcast_arrays(
        *(
            np.asarray(x, dtype=float)
            for x in (
                rake,
                friction_angle,
                interface_friction_angle,
                depth,
                unit_weight,
                cohesion,
                adhesion,
                surcharge,
                speed,
            )
        )
    )
    shape = arrays[0].shape
    rake_, friction, interface, depth_, weight_, cohesion_, adhesion_, surcharge_, speed_ = (
        a.reshape(-1) for a in arrays
    )
    upper = rupture_angle_upper_bound(rake_, friction, interface)
    if np.any(upper <= 0.0):
        raise ValueError("no admissible rupture plane: rake + delta + phi >= 180 deg")
    inertia_pressure = weight_ * speed_**2 / gravity
    parameters = (
        rake_,
        friction,
        interface,
        depth_,
        weight_,
        cohesion_,
        adhesion_,
        surcharge_,
        inertia_pressure,
    )

    # Coarse scan.
    fractions = (np.arange(scan_points) + 0.5) / scan_points
    scan = upper[:, None] * fractions[None, :]
    objective = _Objective(*(p[:, None] for p in parameters))
    values = objective(scan)
    values = np.where(np.isfinite(values), values, np.inf)
    best = np.argmin(values, axis=1)
    low = upper * np.maximum(best - 0.5, 0.0) / scan_points
    high = upper * np.minimum(best + 1.5, scan_points) / scan_points
    low = np.maximum(low, _ANGLE_MARGIN)
    high = np.minimum(high, upper - _ANGLE_MARGIN)

    # Golden-section refinement, all cases at once: low < inner_low < inner_high < high.
    objective = _Objective(*parameters)
    inner_low = high - _GOLDEN * (high - low)
    inner_high = low + _GOLDEN * (high - low)
    value_low = objective(inner_low)
    value_high = objective(inner_high)
    for _ in range(iterations):
        keep_left = value_low <= value_high
        # Left: [low, inner_high], the old inner_low becomes the upper inner point.
        # Right: [inner_low, high], the old inner_high becomes the lower inner point.
        high = np.where(keep_left, inner_high, high)
        low = np.where(keep_left, low, inner_low)
        new_point = np.where(keep_left, high - _GOLDEN * (high - low), low + _GOLDEN * (high - low))
        new_value = objective(new_point)
        inner_low, inner_high = (
            np.where(keep_left, new_point, inner_high),
            np.where(keep_left, inner_low, new_point),
        )
        value_low, value_high = (
            np.where(keep_left, new_value, value_high),
            np.where(keep_left, value_low, new_value),
        )
    rupture = np.where(value_low <= value_high, inner_low, inner_high)

    terms = _terms_at(rupture, *parameters)
    total = terms[0] + terms[1] + terms[2] + terms[3] + terms[4]
    ratio = 1.0 / np.tan(rake_) + 1.0 / np.tan(rupture)
    blade_adhesion = adhesion_ * depth_ / np.sin(rake_)

    def shaped(x):
        return _as_float(np.asarray(x).reshape(shape))

    return WedgeSolution(
        passive_force=shaped(total),
        rupture_angle=shaped(rupture),
        weight=shaped(terms[0]),
        cohesion=shaped(terms[1]),
        adhesion=shaped(terms[2]),
        surcharge=shaped(terms[3]),
        inertia=shaped(terms[4]),
        rupture_distance_ratio=shaped(ratio),
        blade_adhesion=shaped(blade_adhesion),
        depth=shaped(depth_),
        rake=shaped(rake_),
        interface_friction_angle=shaped(interface),
    )


def slice_strength(soil: SoilSlice) -> tuple[float, float, float, float]:
    r"""Wedge parameters of a slice: :math:`(\phi, \delta, c, c_a)` [rad, rad, Pa, Pa].

    Clay (undrained): :math:`\phi = 0`, :math:`\delta = 0`, :math:`c = s_u`,
    :math:`c_a` = adhesion. Sand: :math:`\phi'`, :math:`\delta`, :math:`c` = the slice's
    ``undrained_shear_strength`` (an apparent cohesion, normally 0) and its adhesion.
    """
    if soil.kind == "clay":
        return 0.0, 0.0, soil.undrained_shear_strength, soil.adhesion
    return (
        soil.friction_angle,
        soil.interface_friction_angle,
        soil.undrained_shear_strength,
        soil.adhesion,
    )


@dataclass(frozen=True)
class LayeredStripForce:
    r"""Passive force of a 2-D blade (or strip) cutting layered soil, per unit width.

    Shapes: ``S`` is the broadcast shape of the rake and cut-depth inputs of
    :func:`layered_strip_force` (``()`` for scalars), ``m`` the number of slices. Slice
    quantities have shape ``S + (m,)``; a slice lying below the cut has zero thickness
    and zero force.

    Attributes
    ----------
    cut_depth
        Cut depth :math:`d` [m], shape ``S``.
    rake
        :math:`\alpha` [rad], shape ``S``.
    thickness
        Thickness of each slice within the cut [m].
    height_of_bottom
        Height of each slice's bottom above the blade tip, :math:`d - z_{bottom}` [m].
    interface_friction_angle
        :math:`\delta` of each slice [rad], shape ``(m,)``.
    unit_weight
        :math:`\gamma` of each slice [N/m3], shape ``(m,)``.
    solutions
        The minimising wedge of each slice (:class:`WedgeSolution`, arrays ``S + (m,)``),
        with the overburden of the slices above plus the external surcharge as its
        surcharge.
    slice_terms
        Terms of each slice [N/m]: ``weight`` is the slice's own weight term plus the part
        of its surcharge term due to the overburden of the slices above; ``surcharge`` is
        the part due to the external surcharge only; the others as in the solution.
    slice_heights
        Height of action of each slice term above the blade tip [m].
    """

    cut_depth: np.ndarray
    rake: np.ndarray
    thickness: np.ndarray
    height_of_bottom: np.ndarray
    interface_friction_angle: np.ndarray
    unit_weight: np.ndarray
    solutions: WedgeSolution
    slice_terms: dict[str, np.ndarray]
    slice_heights: dict[str, np.ndarray]

    @property
    def terms(self) -> dict[str, np.ndarray]:
        """Terms summed over the slices [N/m], shape ``S``."""
        return {name: self.slice_terms[name].sum(axis=-1) for name in TERM_NAMES}

    @property
    def passive_force(self) -> np.ndarray:
        """:math:`\\sum P` over the slices [N/m] (each slice at its own :math:`\\delta`)."""
        return sum(self.terms.values())

    @property
    def term_heights(self) -> dict[str, np.ndarray]:
        """Height of each summed term's resultant above the tip [m] (zero where no force)."""
        heights = {}
        for name in TERM_NAMES:
            force = self.slice_terms[name]
            total = force.sum(axis=-1)
            moment = (force * self.slice_heights[name]).sum(axis=-1)
            heights[name] = np.divide(moment, total, out=np.zeros_like(moment), where=total != 0.0)
        return heights

    @property
    def blade_adhesion(self) -> np.ndarray:
        """:math:`C_a = \\sum c_a t/\\sin\\alpha` along the face on the blade [N/m]."""
        return np.asarray(self.solutions.blade_adhesion).sum(axis=-1)

    @property
    def horizontal_force(self) -> np.ndarray:
        r""":math:`H = \sum_j [P_j\sin(\alpha+\delta_j) + C_{a,j}\cos\alpha]` on the blade,
        backward [N/m]."""
        return np.asarray(self.solutions.horizontal_force).sum(axis=-1)

    @property
    def vertical_force(self) -> np.ndarray:
        r""":math:`V = \sum_j [-P_j\cos(\alpha+\delta_j) + C_{a,j}\sin\alpha]` on the blade,
        upward positive [N/m]."""
        return np.asarray(self.solutions.vertical_force).sum(axis=-1)


def layered_strip_force(
    slices: Sequence[SoilSlice],
    rake,
    speed: float = 0.0,
    surcharge: float = 0.0,
    *,
    depth=None,
    gravity: float = GRAVITY,
) -> LayeredStripForce:
    r"""Passive force per unit width of a blade cutting layered soil: stacked wedges.

    Each slice :math:`j` within the cut is a wedge of its own thickness :math:`t_j`,
    loaded on top by the overburden of the slices above plus the external surcharge,
    :math:`q_j = q + \sum_{k<j}\gamma_k t_k`, and minimised on its own:

    .. math:: P_j = \min_\beta\big[\gamma_j t_j^2 N_\gamma + c_j t_j N_c
              + c_{a,j} t_j N_{ca} + q_j t_j N_q + (\gamma_j v^2/g)\, t_j N_a\big]

    The forces on the blade are the sum over the slices, each resolved at its own
    :math:`\delta_j`, acting on the face over the slice's own depth range: self weight at a
    third of the slice thickness above its bottom, the other terms at half of it.

    For a smooth vertical wall this is layered Rankine exactly: :math:`N_\gamma = K_p/2`,
    :math:`N_q = K_p`, :math:`N_c = 2\sqrt{K_p}` at the common minimiser
    :math:`\beta^* = 45^\circ - \phi_j/2`, which integrates :math:`\sigma_h = K_p\sigma_v
    + 2c\sqrt{K_p}` slice by slice. For a uniform cohesionless soil cut into slices the
    result does not depend on the slicing, since :math:`N_q = 2N_\gamma` at every
    :math:`\beta`. Otherwise it is an approximation [D]: a single mechanism through all
    layers would give a larger force when the layers' optimal rupture angles differ.

    Parameters
    ----------
    slices
        Soil slices from the seabed down (:class:`ploughsim.soil.layers.SoilSlice`),
        contiguous; the deepest is taken to extend down to the cut depth if it is short.
    rake
        :math:`\alpha` [rad], scalar or array (one per strip).
    speed
        Cutting speed [m/s] for the inertia term.
    surcharge
        External surcharge :math:`q` on the soil surface [Pa].
    depth
        Cut depth(s) :math:`d` [m], broadcast with ``rake``; default: the bottom of the
        deepest slice. Slices are clipped to it.
    gravity
        [m/s2].

    Returns
    -------
    LayeredStripForce
    """
    ordered = sorted(slices, key=lambda s: s.top)
    if not ordered:
        raise ValueError("no soil slices")
    if depth is None:
        depth = ordered[-1].bottom
    rake_array, depth_array = np.broadcast_arrays(
        np.asarray(rake, dtype=float), np.asarray(depth, dtype=float)
    )
    top = np.array([s.top for s in ordered])
    bottom = np.array([s.bottom for s in ordered])
    bottom[-1] = np.inf  # the deepest slice reaches the cut depth
    strength = np.array([slice_strength(s) for s in ordered])  # (m, 4)
    unit_weight = np.array([s.unit_weight for s in ordered])

    cut = np.maximum(depth_array, 0.0)[..., None]
    thickness = np.clip(np.minimum(bottom, cut) - top, 0.0, None)  # S + (m,)
    overburden = np.cumsum(unit_weight * thickness, axis=-1) - unit_weight * thickness
    rake_slices = np.broadcast_to(rake_array[..., None], thickness.shape)
    solutions = minimise_over_rupture_angle(
        rake_slices,
        strength[:, 0],
        strength[:, 1],
        thickness,
        unit_weight,
        strength[:, 2],
        strength[:, 3],
        surcharge + overburden,
        speed,
        gravity=gravity,
    )
    surcharge_total = np.asarray(solutions.surcharge)
    load = surcharge + overburden
    overburden_share = np.divide(overburden, load, out=np.zeros_like(load), where=load > 0.0)
    self_weight = np.asarray(solutions.weight)
    overburden_term = surcharge_total * overburden_share
    weight = self_weight + overburden_term
    height_of_bottom = cut - np.minimum(bottom, cut)
    height_of_bottom = np.where(thickness > 0.0, height_of_bottom, 0.0)
    weight_height = height_of_bottom + np.divide(
        self_weight * thickness / 3.0 + overburden_term * thickness / 2.0,
        weight,
        out=thickness / 3.0,
        where=weight != 0.0,
    )
    uniform_height = height_of_bottom + thickness / 2.0
    slice_terms = {
        "weight": weight,
        "cohesion": np.asarray(solutions.cohesion),
        "adhesion": np.asarray(solutions.adhesion),
        "surcharge": surcharge_total - overburden_term,
        "inertia": np.asarray(solutions.inertia),
    }
    slice_heights = {
        "weight": weight_height,
        "cohesion": uniform_height,
        "adhesion": uniform_height,
        "surcharge": uniform_height,
        "inertia": uniform_height,
    }
    return LayeredStripForce(
        cut_depth=depth_array,
        rake=rake_array,
        thickness=thickness,
        height_of_bottom=height_of_bottom,
        interface_friction_angle=strength[:, 1].copy(),
        unit_weight=unit_weight,
        solutions=solutions,
        slice_terms=slice_terms,
        slice_heights=slice_heights,
    )
