"""pydantic's validation errors turned into ``(dotted key, message)`` pairs a user can act on.

pydantic's own wording names the wrong place or says too little in a few cases, fixed
here: an unknown key gets the closest known key ("did you mean 'preset'?"), a soil
section whose ``model`` cannot be found because a key is misspelt names that key
instead of the discriminator, a plain range error states the range and the value, and a
cross-key check of a section (:class:`~ploughsim.deck.section.KeyProblem`) is reported
under the key it blames.
"""

from __future__ import annotations

import difflib
from typing import Any

from pydantic import BaseModel, ValidationError

from ploughsim.deck.quantities import RANGE_WORDS
from ploughsim.deck.section import KeyProblem, leaf_types
from ploughsim.quantity_text import EXCERPT_LENGTH

#: The constraint behind each of pydantic's range error types.
_RANGE_ERRORS = {
    "greater_than": "gt",
    "greater_than_equal": "ge",
    "less_than": "lt",
    "less_than_equal": "le",
}


def _models(annotation: Any) -> list[type[BaseModel]]:
    return [
        leaf
        for leaf in leaf_types(annotation)
        if isinstance(leaf, type) and issubclass(leaf, BaseModel)
    ]


def _tag(model: type[BaseModel]) -> str | None:
    field = model.model_fields.get("model")
    return field.default if field is not None and isinstance(field.default, str) else None


def sections_at(root: type[BaseModel], location: tuple[Any, ...]) -> list[type[BaseModel]]:
    """The section models a location may refer to (several inside a discriminated union)."""
    models = [root]
    for part in location:
        if isinstance(part, int):
            continue  # an item of a list of sections: the same models
        tagged = [model for model in models if _tag(model) == part]
        if tagged:
            models = tagged  # the union tag pydantic puts in the location
            continue
        models = [
            inner
            for model in models
            if part in model.model_fields
            for inner in _models(model.model_fields[part].annotation)
        ]
    return models


def _keys_at(root: type[BaseModel], location: tuple[Any, ...]) -> set[str]:
    return {key for model in sections_at(root, location) for key in model.model_fields}


def format_location(location: tuple[Any, ...], root: type[BaseModel]) -> str:
    """The dotted key of a pydantic location, without the union tags pydantic inserts."""
    tags = {_tag(model) for model in _every_section(root)} - {None}
    parts: list[str] = []
    for item in location:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif item not in tags:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(deck)"


def _every_section(root: type[BaseModel]) -> list[type[BaseModel]]:
    seen: list[type[BaseModel]] = []
    pending = [root]
    while pending:
        model = pending.pop()
        if model in seen:
            continue
        seen.append(model)
        for field in model.model_fields.values():
            pending.extend(_models(field.annotation))
    return seen


def unknown_key_message(key: str, known: set[str]) -> str:
    """ "unknown key ... did you mean 'preset'?" for a key not among ``known``."""
    message = "unknown key (not part of the deck schema; see `ploughsim schema`)"
    close = difflib.get_close_matches(key, sorted(known), n=1, cutoff=0.6)
    return f"{message}; did you mean {close[0]!r}?" if close else message


def _union_members(root: type[BaseModel], location: tuple[Any, ...]) -> list[type[BaseModel]]:
    *parents, leaf = location
    return [
        inner
        for model in sections_at(root, tuple(parents))
        if leaf in model.model_fields
        for inner in _models(model.model_fields[leaf].annotation)
    ]


def _allowed_tags(root: type[BaseModel], location: tuple[Any, ...]) -> str:
    tags = (_tag(model) for model in _union_members(root, location))
    return ", ".join(repr(tag) for tag in tags if tag)


def _missing_tag(
    root: type[BaseModel], location: tuple[Any, ...], given: Any
) -> list[tuple[str, str]]:
    """A section with no ``model``: name its misspelt keys, or say what ``model`` can be."""
    members = _union_members(root, location)
    known = {key for model in members for key in model.model_fields}
    dotted = format_location(location, root)
    unknown = sorted(set(given) - known) if isinstance(given, dict) else []
    if unknown:
        return [(f"{dotted}.{key}", unknown_key_message(key, known)) for key in unknown]
    return [(dotted, f"needs a preset or model = one of {_allowed_tags(root, location)}")]


def _range_message(item: dict[str, Any]) -> str:
    name = _RANGE_ERRORS[item["type"]]
    given = repr(item["input"])
    given = given if len(given) <= EXCERPT_LENGTH else given[:EXCERPT_LENGTH] + "..."
    return f"must be {RANGE_WORDS[name]} {item['ctx'][name]}, got {given}"


def problems_from_validation(
    error: ValidationError, root: type[BaseModel]
) -> list[tuple[str, str]]:
    """One ``(dotted key, message)`` per pydantic error, worded for a deck's author."""
    problems: list[tuple[str, str]] = []
    for item in error.errors(include_url=False):
        location = tuple(item["loc"])
        cause = item.get("ctx", {}).get("error")
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            message = unknown_key_message(str(location[-1]), _keys_at(root, location[:-1]))
        elif item["type"] == "union_tag_not_found":
            problems.extend(_missing_tag(root, location, item["input"]))
            continue
        elif item["type"] == "union_tag_invalid":
            allowed = ", ".join(
                repr(tag)
                for tag in (_tag(model) for model in _union_members(root, location))
                if tag
            )
            message = f"unknown model {item['input'].get('model')!r}; allowed: {allowed}"
        elif item["type"] in _RANGE_ERRORS:
            message = _range_message(item)
        elif isinstance(cause, KeyProblem):
            location, message = (*location, cause.key), cause.message
        key = format_location(location, root)
        prefix, separator, rest = message.partition(": ")
        if separator and "." in prefix and " " not in prefix:
            # cross-section checks name their own key: "control.target_depth: ..."
            key = prefix if key == "(deck)" else f"{key}.{prefix}"
            message = rest
        problems.append((key, message))
    return problems
