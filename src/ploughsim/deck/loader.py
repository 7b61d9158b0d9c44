"""Loading a TOML deck into a validated, frozen :class:`Scenario`.

Errors are collected into one :class:`DeckError` whose lines each name the dotted key
and what is allowed, so that a user can fix a deck in one pass.
"""

from __future__ import annotations

import copy
import hashlib
import json
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ploughsim.deck.deck_file import read_deck_file, screen_values
from ploughsim.deck.errors import DeckError
from ploughsim.deck.presets import load_preset, merge, soil_preset_for_model
from ploughsim.deck.problems import problems_from_validation
from ploughsim.deck.schema import Deck, Soil

_PRESET_SECTIONS = {"plough": "ploughs", "soil": "soils"}


def _soil_sections() -> tuple[type, ...]:
    return typing.get_args(typing.get_args(Soil)[0])


_SOIL_MODELS = ", ".join(section.model_fields["model"].default for section in _soil_sections())


def _soil_keys(model: str) -> set[str]:
    """Deck keys accepted by the soil section of the named model (empty if unknown)."""
    for section in _soil_sections():
        if section.model_fields["model"].default == model:
            return set(section.model_fields)
    return set()


def _resolve_preset(keys: dict[str, Any], kind: str, section: str) -> dict[str, Any]:
    """``keys`` merged over the preset it names (``section`` names it in errors)."""
    name = keys["preset"]
    try:
        base = load_preset(kind, str(name))
        if kind == "soils":
            model = keys.get("model")
            if model is not None and not _soil_keys(str(model)):
                raise DeckError(
                    [(f"{section}.model", f"unknown model {model!r}; allowed: {_SOIL_MODELS}")]
                )
            base = soil_preset_for_model(base, model, _soil_keys(model or base["model"]))
    except KeyError as error:
        raise DeckError([(f"{section}.preset", str(error.args[0]))]) from None
    return merge(base, keys)


def _resolve_along_track(soil: dict[str, Any]) -> dict[str, Any]:
    """The soil section with each ``along_track`` entry's soil preset merged in; the
    merged entry keeps no preset name (a deck written back holds its values)."""
    entries = soil.get("along_track")
    if not isinstance(entries, list | tuple):
        return soil
    resolved = []
    for index, entry in enumerate(entries):
        keys = entry.get("soil") if isinstance(entry, dict) else None
        if isinstance(keys, dict) and keys.get("preset") is not None:
            merged = _resolve_preset(keys, "soils", f"soil.along_track[{index}].soil")
            merged.pop("preset", None)
            entry = {**entry, "soil": merged}
        resolved.append(entry)
    return {**soil, "along_track": resolved}


def _resolve_presets(raw: dict[str, Any]) -> dict[str, Any]:
    resolved = dict(raw)
    for section, kind in _PRESET_SECTIONS.items():
        keys = resolved.get(section)
        if isinstance(keys, dict) and "preset" in keys:
            resolved[section] = _resolve_preset(keys, kind, section)
    if isinstance(resolved.get("soil"), dict):
        resolved["soil"] = _resolve_along_track(resolved["soil"])
    return resolved


def validate_raw(raw: dict[str, Any]) -> Deck:
    """Validate a raw deck mapping (presets not yet merged) and return the :class:`Deck`."""
    problems = screen_values(raw)
    if problems:
        raise DeckError(problems)
    resolved = _resolve_presets(raw)
    try:
        return Deck.model_validate(resolved)
    except ValidationError as error:
        raise DeckError(problems_from_validation(error, Deck)) from None


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: the deck in SI units plus where it came from.

    Attributes
    ----------
    deck
        The validated, frozen deck.
    source
        Path of the TOML file, or ``None`` for a scenario made in code.
    as_written
        The deck as its file wrote it, presets merged in, as JSON: each value as in the
        TOML (``"350 tf"``, not 3432327.5), so that the report can show both. Empty for a
        scenario made in code. Values changed by :meth:`with_changes` keep their old
        text here; a reader compares each text with the SI value before showing it.
    """

    deck: Deck
    source: Path | None = None
    _canonical: str = field(default="", repr=False, compare=False)
    as_written: str = field(default="", repr=False, compare=False)

    def __post_init__(self) -> None:
        canonical = json.dumps(
            self.deck.model_dump(mode="json"), sort_keys=True, separators=(",", ":")
        )
        object.__setattr__(self, "_canonical", canonical)

    @property
    def canonical_json(self) -> str:
        """The deck as canonical JSON (sorted keys, SI values): what the hash is taken of."""
        return self._canonical

    @classmethod
    def from_canonical_json(cls, text: str, source: str | Path | None = None) -> Scenario:
        """The scenario whose :attr:`canonical_json` is ``text``: its inverse.

        This is how a study's worker rebuilds the base scenario it was sent as text.

        Parameters
        ----------
        text
            A deck as :attr:`canonical_json` writes it (presets merged, SI values).
        source
            Path of the deck file it came from; ``None`` or ``""`` for none.

        Raises
        ------
        DeckError
            If the text does not validate as a deck.
        """
        raw = json.loads(text)
        # The presets are merged already: validating with their names would merge them
        # again (and fail for a soil preset whose model the deck changed), so the names are
        # put back after validation, to keep the scenario's identity (its sha256).
        names = {section: raw[section].pop("preset", None) for section in _PRESET_SECTIONS}
        deck = validate_raw(raw)
        named = {
            section: getattr(deck, section).model_copy(update={"preset": name})
            for section, name in names.items()
            if name is not None
        }
        if named:
            deck = deck.model_copy(update=named)
        return cls(deck, Path(source) if source else None)

    @property
    def sha256(self) -> str:
        """SHA-256 of :attr:`canonical_json`: identifies the scenario in results."""
        return hashlib.sha256(self._canonical.encode()).hexdigest()

    def with_changes(self, changes: dict[str, Any]) -> Scenario:
        """Return a new scenario with dotted keys replaced, validated again.

        Parameters
        ----------
        changes
            Mapping such as ``{"control.target_depth": 1.5, "vessel.speed": "300 m/h"}``.
            Values may carry units as in a deck.
        """
        data = copy.deepcopy(self.deck.model_dump(mode="python"))
        for section in _PRESET_SECTIONS:
            data[section].pop("preset", None)  # already merged; keep values as they are
        for dotted, value in changes.items():
            target = data
            *parents, leaf = dotted.split(".")
            for key in parents:
                if not isinstance(target.get(key), dict):
                    raise DeckError([(dotted, "no such section in the deck")])
                target = target[key]
            target[leaf] = value  # a whole section given with a preset is resolved anew
        return Scenario(validate_raw(data), self.source, as_written=self.as_written)

    def output_directory(self) -> Path:
        """Results folder from ``output.directory``, relative to the deck file."""
        directory = Path(self.deck.output.directory)
        if not directory.is_absolute() and self.source is not None:
            directory = self.source.parent / directory
        return directory


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a TOML deck.

    Raises
    ------
    DeckError
        If the file is missing, a folder, not UTF-8 or not TOML, or any key is wrong; the
        message names every key.
    """
    path = Path(path)
    raw = read_deck_file(path)
    deck = validate_raw(raw)
    # TOML dates have no JSON form; as text they still show as written.
    as_written = json.dumps(_resolve_presets(raw), default=str)
    return Scenario(deck, path.resolve(), as_written=as_written)
