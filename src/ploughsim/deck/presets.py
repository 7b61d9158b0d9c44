"""Named plough and soil presets, shipped as TOML data files with their sources.

A deck section that says ``preset = "NAME"`` starts from the preset's keys; every other
key in the section overrides (nested tables are merged key by key).
"""

from __future__ import annotations

import tomllib
from importlib import resources
from typing import Any

PRESET_KINDS = ("ploughs", "soils")


def preset_names(kind: str) -> list[str]:
    """Names of the presets of one kind (``"ploughs"`` or ``"soils"``), sorted."""
    folder = resources.files("ploughsim") / "presets" / kind
    return sorted(
        p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml")
    )


def load_preset(kind: str, name: str) -> dict[str, Any]:
    """Return the raw keys of a preset.

    Raises
    ------
    KeyError
        If there is no such preset; the message lists the allowed names.
    """
    names = preset_names(kind)
    if name not in names:
        raise KeyError(f"unknown preset {name!r}; allowed: {', '.join(names)}")
    path = resources.files("ploughsim") / "presets" / kind / f"{name}.toml"
    return tomllib.loads(path.read_text(encoding="utf-8"))


def merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Recursively merge ``overrides`` into a copy of ``base`` (tables merged, values replaced)."""
    merged = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = value
    return merged
