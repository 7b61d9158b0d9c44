"""Compile the deck's ``[soil]`` section into the share soil law of the model.

Which law a section names, and how it is built, is the registry's
(:data:`ploughsim.build.soil_laws.SOIL_LAWS`); here it is matched with the water it works
in and the share it acts on. A section with ``[[soil.along_track]]`` entries becomes an
:class:`ploughsim.soil.along_track.AlongTrackShareModel`: the section's own law, then each
entry's from its start on.
"""

from __future__ import annotations

from pathlib import Path

from ploughsim.build.soil_laws import SOIL_LAWS
from ploughsim.deck.schema import Share, Soil
from ploughsim.model.soil import SoilModel
from ploughsim.soil.along_track import AlongTrackShareModel


def soil_model_from_deck(
    soil: Soil,
    water_depth: float,
    share: Share | None = None,
    base_directory: Path | None = None,
) -> SoilModel:
    """Instantiate the named soil model with the environment it works in.

    The wedge-mechanics model also needs the share (its surface is integrated) and the
    deck's folder (a soil profile may name CPT files relative to it).
    """
    law = SOIL_LAWS[soil.model].build(soil, water_depth, share, base_directory)
    if not soil.along_track:
        return law
    others = [
        SOIL_LAWS[entry.soil.model].build(entry.soil, water_depth, share, base_directory)
        for entry in soil.along_track
    ]
    return AlongTrackShareModel(tuple(entry.start for entry in soil.along_track), (law, *others))
