"""The soil-law registry: each share soil law's deck section, builder, calibration
parameters and report note, in one entry; its references are those of
:data:`ploughsim.references.SOIL_MODEL_REFERENCES`, the one table of citations.

Adding a soil law is its model module (the law, :class:`ploughsim.model.soil.SoilModel`),
its deck section (a pydantic class in :mod:`ploughsim.deck.schema`, which holds the
defaults and ranges, added to ``Soil``), its citations in :mod:`ploughsim.references` and
one :class:`SoilLaw` entry here; the deck loader, the build, the calibration and the
report's notes all read this table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ploughsim.build.wedge_soil import wedge_model_from_deck
from ploughsim.deck.schema import ClayUndrained, SandCathieWintgens, Share, WedgeMechanics
from ploughsim.model.soil import ClayUndrainedModel, SandCathieWintgensModel, SoilModel
from ploughsim.references import SOIL_MODEL_REFERENCES

#: Builder of a law: (deck section, water depth [m], share section, deck folder) -> law.
SoilLawBuilder = Callable[..., SoilModel]


@dataclass(frozen=True)
class SoilLaw:
    """One share soil law as the rest of the package sees it."""

    section: type  # the deck's [soil] section class: keys, defaults, ranges
    build: SoilLawBuilder
    #: Deck keys fitted by default besides the skid friction, in fitting order.
    calibration_parameters: tuple[str, ...]
    #: The parameter only a range of depths separates from the friction term.
    depth_parameter: str
    #: The parameter only a range of speeds identifies.
    speed_parameter: str
    title: str
    assumptions: tuple[str, ...]

    @property
    def name(self) -> str:
        """The deck's ``soil.model`` of the law."""
        return self.section.model_fields["model"].default

    @property
    def references(self) -> tuple[str, ...]:
        """The publications the law rests on, from :mod:`ploughsim.references`."""
        return SOIL_MODEL_REFERENCES.get(self.name, ())


def _sand(
    soil: SandCathieWintgens, water_depth: float, share: Share | None, folder: Path | None
) -> SandCathieWintgensModel:
    submerged = water_depth > 0.0
    return SandCathieWintgensModel(
        unit_weight=soil.submerged_unit_weight if submerged else soil.dry_unit_weight,
        static_coefficient=soil.static_coefficient,
        rate_coefficient=soil.rate_coefficient,
        cavitation_coefficient=soil.cavitation_coefficient,
        permeability=soil.permeability,
        water_depth=water_depth,
        vertical_force_ratio=soil.vertical_force_ratio,
        lateral_resistance_ratio=soil.lateral_resistance_ratio,
    )


def _clay(
    soil: ClayUndrained, water_depth: float, share: Share | None, folder: Path | None
) -> ClayUndrainedModel:
    return ClayUndrainedModel(
        undrained_shear_strength=soil.undrained_shear_strength,
        clay_coefficient=soil.clay_coefficient,
        rate_factor_per_log_cycle=soil.rate_factor_per_log_cycle,
        reference_velocity=soil.reference_velocity,
        vertical_force_ratio=soil.vertical_force_ratio,
        lateral_resistance_ratio=soil.lateral_resistance_ratio,
    )


def _wedge(soil: WedgeMechanics, water_depth: float, share: Share | None, folder: Path | None):
    # the share's surface is what the wedge law integrates over
    if share is None:
        raise ValueError("the wedge_mechanics soil model needs the plough's share")
    return wedge_model_from_deck(soil, share, water_depth, folder)


_LAWS = (
    SoilLaw(
        SandCathieWintgens,
        _sand,
        ("static_coefficient", "rate_coefficient"),
        "static_coefficient",
        "rate_coefficient",
        "share soil model: calibrated sand (Cathie & Wintgens form)",
        (
            "F = G_s gamma' D^3 plus a rate term (1/F_Darcy + 1/F_cap)^-1; the friction "
            "term comes from the skid and heel contacts, not from the soil model.",
            "Steady ploughing below about 1 m/s in uniform sand; G_s and G_d are to be "
            "calibrated to tow logs (no published coefficients).",
        ),
    ),
    SoilLaw(
        ClayUndrained,
        _clay,
        ("clay_coefficient", "rate_factor_per_log_cycle"),
        "clay_coefficient",
        "rate_factor_per_log_cycle",
        "share soil model: undrained clay",
        (
            "Undrained clay lump F = G_c s_u D^2 [1 + lambda log10(V/V_ref)]; G_c is to be "
            "calibrated (no published coefficient).",
            "No drainage rate effect; the rate factor applies above the reference velocity only.",
        ),
    ),
    SoilLaw(
        WedgeMechanics,
        _wedge,
        # the wedge law's parameters are soil properties; these are the uncertain ones
        ("friction_angle", "rate_coefficient"),
        "friction_angle",
        "rate_coefficient",
        "share soil model: wedge mechanics integrated over the share and mouldboards",
        (
            "Quasi-static passive failure on planar rupture surfaces, per strip of the "
            "trench cross-section; clay undrained (phi = 0).",
            "Saturated-sand rate term with Miedema's cavitation limit, off onshore.",
        ),
    ),
)

#: The registry, by the deck's ``soil.model``, in the order they are listed to users.
SOIL_LAWS: dict[str, SoilLaw] = {law.name: law for law in _LAWS}
