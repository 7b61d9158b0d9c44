"""Model references and assumptions listed at the end of the report.

The results carry the references the run used (``attrs["references"]``, separated by
semicolons); to these the report adds a short fixed statement per model kind of the
deck (soil model, towline kind) and the assumptions common to every run, so a reader of
an archived report knows what the numbers rest on without the source tree. The citations
are those of :mod:`ploughsim.references` (described in docs/references.md); a soil law's
note comes from the soil-law registry (:mod:`ploughsim.build.soil_laws`); the texts follow
docs/share-and-soil-models.md and the README.
"""

from __future__ import annotations

from dataclasses import dataclass

import xarray as xr

from ploughsim.build.soil_laws import SOIL_LAWS
from ploughsim.references import TOWLINE_REFERENCES
from ploughsim.report.loading import DeckRecord


@dataclass(frozen=True)
class ModelNote:
    """What a model is, its sources and its main assumptions."""

    title: str
    references: tuple[str, ...]
    assumptions: tuple[str, ...]


SOIL_MODELS: dict[str, ModelNote] = {
    name: ModelNote(law.title, law.references, law.assumptions) for name, law in SOIL_LAWS.items()
}

TOWLINES: dict[str, ModelNote] = {
    "rigid": ModelNote(
        "towline: rigid link",
        TOWLINE_REFERENCES["rigid"],
        ("A very stiff straight spring (1 MN stretches it by 1e-5 of its length).",),
    ),
    "elastic": ModelNote(
        "towline: elastic, tension only",
        TOWLINE_REFERENCES["elastic"],
        ("Straight spring-damper of stiffness EA / L, no weight, no sag.",),
    ),
    "catenary": ModelNote(
        "towline: quasi-static catenary",
        TOWLINE_REFERENCES["catenary"],
        (
            "Elastic catenary with seabed contact and friction (MoorPy); no line dynamics: "
            "the shape follows the ends at every step.",
        ),
    ),
    "dynamic": ModelNote(
        "towline: dynamic lumped-mass line",
        TOWLINE_REFERENCES["dynamic"],
        (
            "Drag, added mass, submerged weight and seabed friction; started from the "
            "MoorPy catenary; coupled to the plough one exchange behind.",
        ),
    ),
}

GENERAL_ASSUMPTIONS = (
    "Rigid plough body, steering frame and skid arms; hydraulic cylinders as stiff "
    "servo-held spring-dampers; skid and heel contact by penalty with regularised Coulomb "
    "friction.",
    "Multibody engine Exudyn, implicit generalised-alpha time integration.",
    "Share depth is measured below the local seabed at the share tip; the trench profile "
    "is the path of the share tip.",
)


def run_references(dataset: xr.Dataset) -> list[str]:
    """The references stored with the results, one per entry."""
    text = str(dataset.attrs.get("references", ""))
    return [part.strip() for part in text.split(";") if part.strip()]


def model_notes(record: DeckRecord) -> list[ModelNote]:
    """Notes for the deck's soil model and towline kind, those that are known."""
    raw = record.raw
    soil = raw.get("soil", {}).get("model") if isinstance(raw.get("soil"), dict) else None
    towline = raw.get("towline", {}).get("kind") if isinstance(raw.get("towline"), dict) else None
    notes = []
    if soil in SOIL_MODELS:
        notes.append(SOIL_MODELS[soil])
    if towline in TOWLINES:
        notes.append(TOWLINES[towline])
    return notes
