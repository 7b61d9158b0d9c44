"""TOML deck text in which every value carries a comment: its meaning, SI unit and source.

What ``ploughsim new`` writes and ``ploughsim presets NAME`` prints. The meaning and the
SI unit of a key come from the deck schema (each field's description ends in its unit in
brackets, ``[kg]``); the source comes from the comment the preset file puts on that key's
line (``# ASSUMED: ...``, ``# Gazetas (1991) footing ...``) or, when the line has none, the
file the value was taken from. Keys of a section that the data leave out are listed as
commented-out lines with the schema's default, so that the reader sees every key there is.
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from ploughsim.deck.problems import sections_at
from ploughsim.deck.schema import Deck
from ploughsim.deck.toml_writer import inline_value

#: Key of a header's own comment (``[share.mouldboard]   # ASSUMED shape``) in the notes.
HEADER = ""

_KEY_LINE = re.compile(r"^\s*([A-Za-z0-9_-]+)\s*=(.*)$")
_HEADER_LINE = re.compile(r"^\s*(\[\[?)\s*([A-Za-z0-9_.-]+)\s*(\]\]?)(.*)$")
_UNIT = re.compile(r"\s*\[([^\[\]]*)\]\s*$")


def _comment_after_value(rest: str) -> str:
    """The comment after a key's value on one line; empty if none or the value spans lines.

    A ``#`` may sit inside a quoted string, so each ``#`` is tried as the start of the
    comment until the text before it reads as a whole TOML value.
    """
    for position in [match.start() for match in re.finditer("#", rest)]:
        try:
            tomllib.loads("value =" + rest[:position])
        except tomllib.TOMLDecodeError:
            continue
        return rest[position + 1 :].strip()
    return ""


def line_comments(text: str) -> dict[tuple[str, ...], str]:
    """The comment on each key's line of a TOML file, keyed by its dotted path.

    Parameters
    ----------
    text
        TOML text, such as a preset file.

    Returns
    -------
    dict
        ``("skids", "shoe")`` -> ``"drawn pose at 1.1 m depth; ..."``; a table header's own
        comment is under its path plus :data:`HEADER`. Keys without a comment are absent.
    """
    notes: dict[tuple[str, ...], str] = {}
    table: tuple[str, ...] = ()
    for line in text.splitlines():
        header = _HEADER_LINE.match(line)
        if header and header.group(1) in ("[", "[[") and not _KEY_LINE.match(line):
            table = tuple(header.group(2).split("."))
            comment = header.group(4).strip()
            if comment.startswith("#"):
                notes[(*table, HEADER)] = comment[1:].strip()
            continue
        key = _KEY_LINE.match(line)
        if key:
            comment = _comment_after_value(key.group(2))
            if comment:
                notes[(*table, key.group(1))] = comment
    return notes


def section_model(path: tuple[str, ...], soil_model: str | None = None) -> type[BaseModel] | None:
    """The schema model of the deck section at ``path`` (``("plough", "body")``), if any.

    ``soil_model`` picks the member of the soil union (``"sand_cathie_wintgens"``, ...).
    """
    location = path
    if path[:1] == ("soil",) and soil_model:
        location = ("soil", soil_model, *path[1:])
    models = sections_at(Deck, location)
    return models[0] if len(models) == 1 else None


def field_meaning(model: type[BaseModel] | None, key: str) -> str:
    """The schema's description of ``key`` with its SI unit, as ``"mass in air [kg]"``."""
    if model is None or key not in model.model_fields:
        return ""
    return model.model_fields[key].description or ""


def _default_line(model: type[BaseModel], key: str) -> str | None:
    """A commented-out ``key = default`` line for a key the data leave out, if it has one."""
    field = model.model_fields[key]
    if field.default is PydanticUndefined or isinstance(field.default, BaseModel):
        return None  # required, or a whole sub-section: not a line of its own
    meaning = field.description or ""
    if field.default is None:
        return f"# {key} = ...   # not set by default; {meaning}".rstrip("; ")
    if isinstance(field.default, tuple) and not field.default:
        return None  # an empty list of sub-sections (sandwaves, features)
    try:
        value = inline_value(field.default)
    except TypeError:
        return None
    if unit_of(meaning) == "rad":  # angles read better in degrees, which a deck accepts
        angles = field.default if isinstance(field.default, tuple) else (field.default,)
        shown = [inline_value(f"{math.degrees(angle):.6g} deg") for angle in angles]
        value = f"[{', '.join(shown)}]" if isinstance(field.default, tuple) else shown[0]
    return f"# {key} = {value}   # default; {meaning}".rstrip("; ")


def _sources_lines(sources: list[str]) -> list[str]:
    # one source a line: the inline form of a list of long texts is unreadable
    return ["sources = ["] + [f"  {inline_value(source)}," for source in sources] + ["]"]


def _is_array_of_tables(value: object) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, Mapping) for v in value)


def commented_section(
    data: Mapping[str, Any],
    path: tuple[str, ...],
    notes: Mapping[tuple[str, ...], str],
    source: str,
    *,
    soil_model: str | None = None,
    note_path: tuple[str, ...] = (),
    array_item: bool = False,
) -> list[str]:
    """TOML lines of one deck section and its sub-sections, each value commented.

    Parameters
    ----------
    data
        The section's keys as the preset file writes them (units as written).
    path
        The section's dotted path in the deck, e.g. ``("plough",)``.
    notes
        :func:`line_comments` of the file the values come from.
    source
        What to name as the source of a value whose line in that file has no comment.
    soil_model
        The soil model, to find the soil section's schema.
    note_path
        The section's path in that file (``()`` for a preset's top level).
    array_item
        Whether the section is one item of an array of tables (``[[seabed.sandwaves]]``).

    Returns
    -------
    list of str
        The header, the commented key lines, the schema's defaults of absent keys as
        commented-out lines, then the sub-sections.
    """
    model = section_model(path, soil_model)
    header = f"[[{'.'.join(path)}]]" if array_item else f"[{'.'.join(path)}]"
    header_note = notes.get((*note_path, HEADER))
    lines = [f"{header}   # {header_note}" if header_note else header]
    tables = []
    for key, value in data.items():
        if isinstance(value, Mapping) or _is_array_of_tables(value):
            tables.append((key, value))
            continue
        if key == "sources" and isinstance(value, list):
            lines.extend(_sources_lines(value))
            continue
        meaning = field_meaning(model, key)
        # a key without its own comment takes its table header's (``# ASSUMED shape``)
        origin = notes.get((*note_path, key), header_note or source)
        comment = f"{meaning}; source: {origin}" if meaning else f"source: {origin}"
        if key == "description":
            comment = ""
        text = f"{key} = {inline_value(value)}"
        lines.append(f"{text}   # {comment}" if comment else text)
    if model is not None:
        absent = [key for key in model.model_fields if key not in data and key != "preset"]
        defaults = [line for key in absent if (line := _default_line(model, key))]
        lines.extend(defaults)
    for key, value in tables:
        items = value if isinstance(value, list) else [value]
        for item in items:
            lines.append("")
            lines.extend(
                commented_section(
                    item,
                    (*path, key),
                    notes,
                    source,
                    soil_model=soil_model,
                    note_path=(*note_path, key),
                    array_item=isinstance(value, list),
                )
            )
    return lines


def unit_of(meaning: str) -> str:
    """The SI unit at the end of a schema description (``"[kg]"`` -> ``"kg"``), or ``""``."""
    match = _UNIT.search(meaning)
    return match.group(1) if match else ""
