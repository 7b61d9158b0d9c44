"""The soil-law registry covers every soil model the deck accepts, and nothing else."""

from __future__ import annotations

import typing

from ploughsim.build.soil_laws import SOIL_LAWS
from ploughsim.deck.schema import Soil


def test_every_deck_soil_section_has_one_registry_entry():
    sections = typing.get_args(typing.get_args(Soil)[0])
    assert {law.section for law in SOIL_LAWS.values()} == set(sections)
    for name, law in SOIL_LAWS.items():
        assert law.name == name
        assert law.depth_parameter in law.section.model_fields
        assert law.speed_parameter in law.section.model_fields
        assert set(law.calibration_parameters) <= set(law.section.model_fields)
