"""A complete deck of one's own, written from presets: what ``ploughsim new`` makes.

The deck holds every value of the plough preset and of the soil preset (for its default
share model), the job the plough preset comes with (``presets/jobs/``: water depth,
towline, vessel speed, target depth, solver) and a seabed shape (``presets/seabeds/``),
each value commented with its meaning, SI unit and source (:mod:`ploughsim.deck.commented_toml`).
It names no preset: what it says is what runs, and editing a value changes the run.

The same commented text describes a single preset for ``ploughsim presets NAME``.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from typing import Any

from ploughsim.deck.commented_toml import commented_section, line_comments
from ploughsim.deck.errors import DeckError
from ploughsim.deck.loader import validate_raw
from ploughsim.deck.presets import load_preset, preset_names, soil_preset_for_model
from ploughsim.deck.toml_writer import inline_value
from ploughsim.version import __version__

#: Sections a job preset may set, in the order the deck writes them.
JOB_SECTIONS = ("seabed", "towline", "vessel", "control", "solver")

#: Keys of a job or seabed preset that describe it rather than belong to the deck.
_ABOUT_KEYS = ("description", "sources")

#: Every kind of preset, as `ploughsim presets` names them, and their folders.
PRESET_FOLDERS = {"plough": "ploughs", "soil": "soils", "seabed": "seabeds", "job": "jobs"}


def preset_file(kind: str, name: str) -> str:
    """Where a preset lives inside the package, for a reader: ``presets/ploughs/NAME.toml``."""
    return f"ploughsim/presets/{kind}/{name}.toml"


def _preset_text(kind: str, name: str) -> str:
    return (resources.files("ploughsim") / "presets" / kind / f"{name}.toml").read_text("utf-8")


def _choose(kind: str, name: str, option: str) -> dict[str, Any]:
    """The preset's keys; an unknown name is a :class:`DeckError` listing the allowed ones."""
    try:
        return load_preset(kind, name)
    except KeyError:
        allowed = ", ".join(preset_names(kind))
        raise DeckError([(option, f"unknown preset {name!r}; allowed: {allowed}")]) from None


def _soil_keys(model: str) -> set[str]:
    from ploughsim.deck.commented_toml import section_model

    section = section_model(("soil",), model)
    return set(section.model_fields) if section is not None else set()


def _about(data: dict[str, Any]) -> list[str]:
    """Comment lines with a job's or seabed's description and sources."""
    lines = [f"# {data['description']}"] if data.get("description") else []
    lines += [f"#   - {source}" for source in data.get("sources", [])]
    return lines


def _deck_keys(data: dict[str, Any]) -> dict[str, Any]:
    return {key: value for key, value in data.items() if key not in _ABOUT_KEYS}


def _plough_lines(name: str) -> list[str]:
    data = load_preset("ploughs", name)
    notes = line_comments(_preset_text("ploughs", name))
    return commented_section(data, ("plough",), notes, f"preset {name}")


def _soil_lines(name: str, model: str | None = None) -> list[str]:
    raw = load_preset("soils", name)
    chosen = model or raw["model"]
    data = soil_preset_for_model(raw, chosen, _soil_keys(chosen))
    data = {"model": data.pop("model"), **data}  # the model first: it decides the keys
    # the preset's comments: on its shared keys, and in its table of this model
    raw_notes = line_comments(_preset_text("soils", name))
    others = [key for key, value in raw.items() if isinstance(value, dict) and key != chosen]
    also = f"; the preset also has values for {', '.join(others)} (ploughsim presets {name})"
    notes = {
        ("model",): f"preset {name}, the share model" + (also if others else ""),
        **{path: note for path, note in raw_notes.items() if len(path) == 1},
        **{path[1:]: note for path, note in raw_notes.items() if path[:1] == (chosen,)},
    }
    return commented_section(data, ("soil",), notes, f"preset {name}", soil_model=chosen)


def new_deck_text(
    plough: str, soil: str, seabed: str = "flat", duration: str | None = None, name: str = "deck"
) -> str:
    """The text of a complete, commented deck from a plough, a soil and a seabed preset.

    Parameters
    ----------
    plough, soil, seabed
        Preset names (``ploughsim presets`` lists them).
    duration
        ``solver.duration`` to write instead of the job's (a quantity string, ``"30 s"``).
    name
        Stem of the deck file: the results go to ``out/NAME`` beside it.

    Returns
    -------
    str
        TOML text that validates as a deck (checked here before it is returned).

    Raises
    ------
    DeckError
        For an unknown preset name (listing the allowed ones, keyed ``--plough``,
        ``--soil`` or ``--seabed``) or a duration the deck refuses.
    """
    plough_data = _choose("ploughs", plough, "--plough")
    _choose("soils", soil, "--soil")
    seabed_data = _choose("seabeds", seabed, "--seabed")
    if plough not in preset_names("jobs"):  # a plough preset added without its job
        raise DeckError(
            [("--plough", f"preset {plough!r} has no job ({preset_file('jobs', plough)})")]
        )
    job = load_preset("jobs", plough)
    job_notes = line_comments(_preset_text("jobs", plough))
    seabed_notes = line_comments(_preset_text("seabeds", seabed))
    title = f"{plough_data['description'].split(',')[0]} in {soil}, {seabed} seabed"
    lines = [
        f"# A deck written by `ploughsim new` (ploughsim {__version__}) from the presets",
        f"#   plough {plough} ({preset_file('ploughs', plough)}),",
        f"#   soil {soil} ({preset_file('soils', soil)}),",
        f"#   seabed {seabed} ({preset_file('seabeds', seabed)}) and the plough's job",
        f"#   ({preset_file('jobs', plough)}).",
        "# It names no preset: every value is here, and the run uses these values only.",
        "# Each line says what the key is, its SI unit in brackets (a bare number is in it;",
        '# a string carries its own unit: "16 t", "35 deg") and where the value comes from;',
        "# ASSUMED marks a value no publication gave. Commented-out lines are the defaults of",
        "# the keys not set. Check it with `ploughsim check`, run it with `ploughsim run`.",
        "",
        f"title = {inline_value(title)}",
        "",
        *_plough_lines(plough),
        "",
        *_soil_lines(soil),
    ]
    seabed_keys = {**_deck_keys(job.get("seabed", {})), **_deck_keys(seabed_data)}
    seabed_keys_notes = {
        **{("seabed", *path): note for path, note in seabed_notes.items()},
        **job_notes,
    }
    for section in JOB_SECTIONS:
        keys = seabed_keys if section == "seabed" else dict(job.get(section, {}))
        if section == "solver" and duration is not None:
            keys["duration"] = duration
        lines.append("")
        if section == "seabed":
            lines.extend(_about(seabed_data))
        elif section == "towline":
            lines.extend(_about(job))
        lines.extend(
            commented_section(
                keys,
                (section,),
                seabed_keys_notes,
                f"seabed preset {seabed}" if section == "seabed" else f"job preset {plough}",
                note_path=(section,),
            )
        )
    lines += [
        "",
        *commented_section(
            {"directory": f"out/{name}", "plots": True, "csv": False},
            ("output",),
            {},
            "ploughsim new",
        ),
    ]
    text = "\n".join(lines) + "\n"
    validate_raw(tomllib.loads(text))  # a written deck is a valid deck
    return text


def _job_or_seabed_lines(kind: str, name: str) -> list[str]:
    """The deck sections a job preset sets, or the ``[seabed]`` of a seabed preset."""
    data = load_preset(kind, name)
    notes = line_comments(_preset_text(kind, name))
    if kind == "seabeds":  # a seabed file is the section itself: its keys at the top
        sections = {"seabed": _deck_keys(data)}
        notes = {("seabed", *path): note for path, note in notes.items()}
    else:
        sections = {section: data[section] for section in JOB_SECTIONS if section in data}
    lines: list[str] = []
    for section, keys in sections.items():
        lines += [
            *commented_section(keys, (section,), notes, f"preset {name}", note_path=(section,)),
            "",
        ]
    return lines


def preset_description(name: str) -> str:
    """A preset's values, units and sources, as commented TOML (``ploughsim presets NAME``).

    A soil preset shows its values for each share model it holds.

    Raises
    ------
    KeyError
        If no preset of any kind has that name; the message lists every name.
    """
    found = [kind for kind in PRESET_FOLDERS.values() if name in preset_names(kind)]
    if not found:
        every = ", ".join(
            sorted({n for kind in PRESET_FOLDERS.values() for n in preset_names(kind)})
        )
        raise KeyError(f"unknown preset {name!r}; allowed: {every}")
    blocks = []
    for kind in found:
        heading = f"# {name}: {kind[:-1]} preset, {preset_file(kind, name)}"
        if kind == "ploughs":
            body = _plough_lines(name)
        elif kind == "soils":
            raw = load_preset(kind, name)
            models = [key for key, value in raw.items() if isinstance(value, dict)]
            body = []
            for model in models:
                default = " (its default)" if model == raw["model"] else ""
                body += [f"# with soil.model = {model!r}{default}:", *_soil_lines(name, model), ""]
        else:
            body = _about(load_preset(kind, name)) + _job_or_seabed_lines(kind, name)
        blocks.append("\n".join([heading, *body]).rstrip())
    return "\n\n".join(blocks) + "\n"
