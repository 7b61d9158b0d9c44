r"""Share soil resistance models, pluggable by name, with their terms kept apart.

Every model maps (share depth D, forward speed V, environment) to the forward
resistance split into a static and a rate term, a vertical force (downward positive)
and a coefficient for sideways resistance. The skid/body friction term of the lumped
tow-force formulas (:math:`\mu W`) is *not* computed here: in the multibody model it
arises from the skid and heel contacts (see :mod:`ploughsim.model.contact`).

Models
------
``sand_cathie_wintgens``
    Form of Cathie & Wintgens (2001, OTC 13143), as described in
    docs/references.md#sand-tow-force [K: recalled, coefficients not published there]:

    .. math:: F_s = G_s\,\gamma' D^3, \qquad
              F_d = \left(F_{Darcy}^{-1} + F_{cap}^{-1}\right)^{-1},\quad
              F_{Darcy} = G_d\,\gamma_w \frac{V}{k} D^3,\quad
              F_{cap} = G_{cav}\,\gamma_w (z_w + 10.3)\,D^2

    The harmonic blend with a cavitation cap is our proposal
    (docs/references.md#rate-term [D], after Miedema's cavitation limit and Coyne & Lewis
    1999). Onshore (dry soil) the
    rate term is zero and :math:`\gamma'` is replaced by the dry unit weight.
``clay_undrained``
    :math:`F = G_c\,s_u D^2\,[1 + \lambda \log_{10}(\max(V, V_{ref})/V_{ref})]`
    (docs/references.md#clay-tow-force [K]); no drainage rate term, the strain-rate factor
    is the only speed effect ("mostly independent of speed", OES [V]).

Validity: steady ploughing, speeds below about 1 m/s (soil inertia negligible,
docs/references.md#wedge-theory), depth below the share height. Coefficients are user
inputs; the shipped presets say which are assumed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from ploughsim.laws.soil import (  # noqa: F401  (re-exported: the laws' constants)
    ATMOSPHERIC_HEAD,
    WATER_UNIT_WEIGHT,
    clay_share_law,
    dilatancy_rate_law,
    sand_share_law,
)


def dilatancy_rate_force(
    depth: float,
    speed: float,
    permeability: float,
    water_depth: float,
    rate_coefficient: float,
    cavitation_coefficient: float,
) -> float:
    r"""Rate-dependent (dilatant suction) share resistance of saturated sand [N].

    .. math:: F_d = \left(F_{Darcy}^{-1} + F_{cap}^{-1}\right)^{-1},\quad
              F_{Darcy} = G_d\,\gamma_w \frac{V}{k} D^3,\quad
              F_{cap} = G_{cav}\,\gamma_w (z_w + 10.3)\,D^2

    The Darcy term follows from the inflow that dilating sand needs
    (docs/references.md#rate-term [D], after Palmer 1999 and Coyne & Lewis 1999); the cap
    is the cavitation limit of the pore pressure (Miedema, Delft Sand, Clay & Rock Cutting
    Model, ch. 6 [K]); the harmonic blend is our proposal [D]. It is an add-on to any share law.

    Parameters
    ----------
    depth
        Share depth D [m]. speed: forward speed V [m/s] (no suction when not moving
        forward: dilation needs forward shearing). permeability: k [m/s].
    water_depth
        z_w [m]; 0 onshore (dry soil), which switches the term off.
    rate_coefficient, cavitation_coefficient
        G_d and G_cav [-].
    """
    return dilatancy_rate_law(
        float(depth),
        float(speed),
        float(permeability),
        float(water_depth),
        float(rate_coefficient),
        float(cavitation_coefficient),
    )


@dataclass(frozen=True)
class ShareResistance:
    """Share soil force terms for one instant [N]; all >= 0 except ``vertical``."""

    static: float
    rate: float
    vertical: float  # downward on the share (self-penetrating when > 0)
    lateral_coefficient: float  # sideways resistance per unit sideways slip fraction
    #: Point of the line of action in the share's vertical mid-plane, (x, z) in the body
    #: frame relative to the tip [m]; ``None``: on the face at D/3 above the tip.
    centre_of_pressure: tuple[float, float] | None = None
    #: Named parts of ``static`` and ``rate`` (for example the wedge terms) [N].
    terms: dict[str, float] = field(default_factory=dict)

    @property
    def forward(self) -> float:
        """Total resistance against forward motion, static plus rate [N]."""
        return self.static + self.rate


@dataclass(frozen=True)
class SandCathieWintgensModel:
    """Calibrated sand model of the Cathie & Wintgens form (see module docstring)."""

    unit_weight: float  # gamma' offshore, dry unit weight onshore [N/m3]
    static_coefficient: float
    rate_coefficient: float
    cavitation_coefficient: float
    permeability: float  # [m/s]
    water_depth: float  # [m]; 0 onshore, which switches the rate term off
    vertical_force_ratio: float
    lateral_resistance_ratio: float

    def resistance(self, depth: float, speed: float, distance: float = 0.0) -> ShareResistance:
        """Share resistance at share depth ``depth`` [m] and forward speed ``speed`` [m/s].

        ``distance`` along the route [m] matters only to soils that vary along it.
        """
        static, rate, vertical, lateral = sand_share_law(
            float(depth),
            float(speed),
            self.unit_weight,
            self.static_coefficient,
            self.rate_coefficient,
            self.cavitation_coefficient,
            self.permeability,
            self.water_depth,
            self.vertical_force_ratio,
            self.lateral_resistance_ratio,
        )
        return ShareResistance(static, rate, vertical, lateral)


@dataclass(frozen=True)
class ClayUndrainedModel:
    """Undrained clay model (see module docstring)."""

    undrained_shear_strength: float  # [Pa]
    clay_coefficient: float
    rate_factor_per_log_cycle: float
    reference_velocity: float  # [m/s]
    vertical_force_ratio: float
    lateral_resistance_ratio: float

    def resistance(self, depth: float, speed: float, distance: float = 0.0) -> ShareResistance:
        """Share resistance at share depth ``depth`` [m] and forward speed ``speed`` [m/s].

        ``distance`` along the route [m] matters only to soils that vary along it.
        """
        static, rate, vertical, lateral = clay_share_law(
            float(depth),
            float(speed),
            self.undrained_shear_strength,
            self.clay_coefficient,
            self.rate_factor_per_log_cycle,
            self.reference_velocity,
            self.vertical_force_ratio,
            self.lateral_resistance_ratio,
        )
        return ShareResistance(static, rate, vertical, lateral)


class SoilModel(Protocol):
    """What the multibody model asks of a share soil model."""

    def resistance(self, depth: float, speed: float, distance: float = 0.0) -> ShareResistance:
        """Share resistance at share depth ``depth`` [m] and forward speed ``speed`` [m/s].

        ``distance`` along the route [m] matters only to soils that vary along it.
        """
        ...
