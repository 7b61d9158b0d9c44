"""The inputs summary: every value of the deck's main sections, with its unit.

Values come from the canonical deck stored in the results (SI units after loading). The
unit of a field is the bracketed unit that ends its schema description (``"[m]"``), the
schema's single statement of it; angles, stored in radians, are shown in degrees because
that is how plough designs are written. When the stored deck does not validate against
this version's schema, the raw values are listed without units.

Beside each value stands the text the deck (or its preset) wrote for it, ``"350 tf"``
beside 3.43233e+06 N, when the results carry the deck as written and that text carries
units. The text is shown only if it still converts to the stored SI value: a study's
changed value or an edited preset leaves the cell empty rather than wrong.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from ploughsim.deck.quantities import Inertia, Point
from ploughsim.report.labels import format_number
from ploughsim.report.loading import DeckRecord
from ploughsim.units import registry

#: Sections summarised, in order.
SECTIONS = ("plough", "soil", "seabed", "towline", "vessel", "control")
#: Free-text fields shown as notes rather than rows.
_TEXT_FIELDS = ("description", "sources")
_UNIT = re.compile(r"\[([^\]]*)\]\s*$")
#: The parts of a dotted key: a name, or an index in brackets (``plough.skids[0].mass``).
_KEY_PART = re.compile(r"([^.\[\]]+)|\[(\d+)\]")
#: Units of the vector types of :mod:`ploughsim.deck.quantities`, whose descriptions
#: often leave the unit out because the type states it.
_VECTOR_UNITS = {Point: "m", Inertia: "kg m2"}


@dataclass(frozen=True)
class InputRow:
    """One deck value: dotted key, shown value, unit shown, what it is."""

    key: str
    value: str
    unit: str
    description: str
    written: str = ""


@dataclass(frozen=True)
class InputSection:
    """The rows of one deck section, with its description and sources if it has any."""

    name: str
    rows: list[InputRow]
    notes: list[str]


def _unit_and_description(description: str | None) -> tuple[str, str]:
    if not description:
        return "", ""
    match = _UNIT.search(description)
    if match is None:
        return "", description
    return match.group(1), description[: match.start()].rstrip(" ,;")


def _shown(value: Any, unit: str) -> tuple[str, str]:
    """The value as text and the unit shown (radians turned into degrees)."""
    factor = 1.0
    if unit == "rad":
        unit, factor = "deg", 180.0 / math.pi
    if isinstance(value, list | tuple) and not value:
        return "none", ""
    if isinstance(value, bool) or value is None:
        return ("none" if value is None else str(value).lower()), unit
    if isinstance(value, int | float):
        return format_number(float(value) * factor, 6), unit
    if isinstance(value, list | tuple) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value
    ):
        return "(" + ", ".join(format_number(float(v) * factor, 6) for v in value) + ")", unit
    return str(value), unit


def _written_at(written: dict[str, Any], key: str) -> Any:
    """The deck-as-written value at a dotted key, ``None`` where the deck has none."""
    value: Any = written
    for name, index in _KEY_PART.findall(key):
        if name and isinstance(value, dict) and name in value:
            value = value[name]
        elif index and isinstance(value, list) and int(index) < len(value):
            value = value[int(index)]
        else:
            return None
    return value


def _means(text: Any, si_value: Any) -> bool:
    """Whether a deck value (a number, or a quantity's text) converts to ``si_value``."""
    if isinstance(si_value, bool) or not isinstance(si_value, int | float):
        return False
    if isinstance(text, int | float) and not isinstance(text, bool):
        number = float(text)
    elif isinstance(text, str):
        try:
            number = float(registry().Quantity(text.strip()).to_base_units().magnitude)
        except Exception:  # pint raises several unrelated types; not a quantity, then
            return False
    else:
        return False
    return math.isclose(number, float(si_value), rel_tol=1e-9, abs_tol=1e-12)


def as_written(written: dict[str, Any], key: str, si_value: Any) -> str:
    """The deck's own text for a value, if it carries units and still means ``si_value``.

    Parameters
    ----------
    written
        The deck as written (:attr:`ploughsim.report.loading.DeckRecord.written`).
    key
        Dotted key of the value (``"plough.rated_tow_force"``).
    si_value
        The value in SI units, from the canonical deck: a number or a list of numbers.

    Returns
    -------
    str
        ``"350 tf"``, ``"(1 m, 0, 2.5 m)"`` for a vector; ``""`` for a bare number (it
        is the SI value already), a value the deck leaves to a default, or a text that
        no longer converts to ``si_value``.
    """
    text = _written_at(written, key)
    if isinstance(text, str) and _means(text, si_value):
        return text.strip()
    if (
        isinstance(text, list)
        and isinstance(si_value, list | tuple)
        and len(text) == len(si_value)
        and any(isinstance(item, str) for item in text)
        and all(_means(item, value) for item, value in zip(text, si_value, strict=True))
    ):
        return "(" + ", ".join(str(item).strip() for item in text) + ")"
    return ""


def _model_rows(
    model: BaseModel, prefix: str, rows: list[InputRow], notes: list[str], written: dict
) -> None:
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        key = f"{prefix}.{name}"
        if name in _TEXT_FIELDS:
            texts = [value] if isinstance(value, str) else list(value)
            notes.extend(f"{key}: {text}" for text in texts if text)
            continue
        if isinstance(value, BaseModel):
            _model_rows(value, key, rows, notes, written)
            continue
        if isinstance(value, tuple) and value and all(isinstance(v, BaseModel) for v in value):
            for index, item in enumerate(value):
                _model_rows(item, f"{key}[{index}]", rows, notes, written)
            continue
        unit, description = _unit_and_description(info.description)
        if not unit:
            unit = next(
                (
                    u
                    for kind, u in _VECTOR_UNITS.items()
                    if list(info.metadata) == list(kind.__metadata__)
                ),
                "",
            )
        text, unit = _shown(value, unit)
        shown_unit = "-" if unit == "-" else unit
        rows.append(InputRow(key, text, shown_unit, description, as_written(written, key, value)))


def _raw_rows(value: Any, key: str, rows: list[InputRow], notes: list[str], written: dict) -> None:
    if isinstance(value, dict):
        for name, item in value.items():
            if name in _TEXT_FIELDS:
                texts = [item] if isinstance(item, str) else list(item or [])
                notes.extend(f"{key}.{name}: {text}" for text in texts if text)
            else:
                _raw_rows(item, f"{key}.{name}", rows, notes, written)
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        for index, item in enumerate(value):
            _raw_rows(item, f"{key}[{index}]", rows, notes, written)
    else:
        text, _ = _shown(value, "")
        rows.append(InputRow(key, text, "SI", "", as_written(written, key, value)))


def input_sections(record: DeckRecord) -> list[InputSection]:
    """The deck's main sections as rows (module docstring for units and fallbacks)."""
    sections = []
    for name in SECTIONS:
        rows: list[InputRow] = []
        notes: list[str] = []
        if record.deck is not None:
            _model_rows(getattr(record.deck, name), name, rows, notes, record.written)
        elif name in record.raw:
            _raw_rows(record.raw[name], name, rows, notes, record.written)
        else:
            continue
        sections.append(InputSection(name, rows, notes))
    return sections
