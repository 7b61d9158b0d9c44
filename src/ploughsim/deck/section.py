"""The base of every deck section, and the error a section raises against one of its keys.

Kept apart from :mod:`ploughsim.deck.schema` so that the seabed, soil-profile and control
schemas, which that module imports, share the same base instead of copies of it.
"""

from __future__ import annotations

import typing
from typing import Any

from pydantic import BaseModel, ConfigDict, model_validator


class KeyProblem(ValueError):
    """A check across the keys of a section that blames one of them.

    pydantic places an error raised by a model validator on the section; the loader
    moves it to ``section.key`` so that the message names the key that is wrong.

    Parameters
    ----------
    key
        Name of the key within the section, e.g. ``"height"``.
    message
        What is wrong and what is allowed.
    """

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key = key
        self.message = message


def leaf_types(annotation: Any) -> set[Any]:
    """The types a field annotation is built of (through unions, tuples and Literal)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        return {type(choice) for choice in typing.get_args(annotation)}
    if origin is typing.Annotated:
        return leaf_types(typing.get_args(annotation)[0])
    arguments = typing.get_args(annotation)
    if not arguments:
        return {annotation}
    return set().union(*(leaf_types(argument) for argument in arguments if argument is not ...))


def _contains_boolean(value: object) -> bool:
    if isinstance(value, bool):
        return True
    return isinstance(value, list | tuple) and any(_contains_boolean(item) for item in value)


class Section(BaseModel):
    """Base of every deck section: frozen, unknown keys refused, no booleans as numbers."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _no_boolean_as_number(cls, data: object) -> object:
        # pydantic takes true as 1 for an int or float key (heel.contact_points = true
        # would be one contact point); a number key given true or false is a mistake.
        # (A model-level check: a field-level one for every key would also run on the
        # soil models' discriminator, which pydantic does not allow.)
        if not isinstance(data, dict):
            return data
        for key, value in data.items():
            field = cls.model_fields.get(key)
            if field is None or not _contains_boolean(value):
                continue
            leaves = leaf_types(field.annotation)
            if leaves & {int, float} and bool not in leaves:
                raise KeyProblem(key, "expected a number, got a boolean (true or false)")
        return data
