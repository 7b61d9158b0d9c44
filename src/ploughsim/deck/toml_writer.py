"""A small TOML 1.0 serialiser for deck data (the inverse of :mod:`tomllib`).

``tomli_w`` is not a dependency of ploughsim, and writing a calibrated deck only needs the
value types a deck holds, so this module writes them itself:

* strings (basic strings, with every character TOML requires escaped),
* integers, floats (``nan`` and ``inf`` included), booleans,
* dates, times and datetimes (ISO 8601, as :mod:`tomllib` reads them),
* lists and tuples (inline arrays; a non-empty list whose items are all tables is written
  as an array of tables, ``[[name]]``),
* nested mappings (tables, ``[parent.child]``; inside an inline array, ``{ k = v }``).

The guarantee, tested in ``tests/test_toml_writer.py``, is the round trip
``tomllib.loads(dumps(data)) == data`` for any such data. Comments are not kept (the
input is plain data); :func:`dumps` can put a comment block at the top.

References
----------
TOML v1.0.0 specification, https://toml.io/en/v1.0.0
"""

from __future__ import annotations

import datetime
import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
# Characters a TOML basic string must escape; the others are written as they are.
_SHORT_ESCAPES = {
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
    '"': '\\"',
    "\\": "\\\\",
}


def _string(text: str) -> str:
    """A TOML basic string: quoted, with control characters escaped as \\uXXXX."""
    parts = []
    for character in text:
        if character in _SHORT_ESCAPES:
            parts.append(_SHORT_ESCAPES[character])
        elif ord(character) < 0x20 or ord(character) == 0x7F:
            parts.append(f"\\u{ord(character):04X}")
        else:
            parts.append(character)
    return '"' + "".join(parts) + '"'


def _key(key: object) -> str:
    if not isinstance(key, str):
        raise TypeError(f"TOML keys must be strings, got {key!r}")
    return key if _BARE_KEY.fullmatch(key) else _string(key)


def _float(number: float) -> str:
    if math.isnan(number):
        return "nan"
    if math.isinf(number):
        return "inf" if number > 0 else "-inf"
    # repr is the shortest text that reads back to the same double; its forms ("1.5",
    # "1e-05", "1e+16", "-0.0") are all valid TOML floats.
    return repr(number)


def _is_table(value: object) -> bool:
    return isinstance(value, Mapping)


def _is_array_of_tables(value: object) -> bool:
    return isinstance(value, list | tuple) and len(value) > 0 and all(_is_table(v) for v in value)


def inline_value(value: Any) -> str:
    """Any value written inline (the right-hand side of ``key = value``)."""
    if isinstance(value, bool):  # before int: bool is a subclass of int
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return _float(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, datetime.datetime | datetime.date | datetime.time):
        return value.isoformat()
    if isinstance(value, Mapping):
        items = ", ".join(f"{_key(k)} = {inline_value(v)}" for k, v in value.items())
        return "{ " + items + " }" if items else "{}"
    if isinstance(value, Sequence) and not isinstance(value, bytes | bytearray):
        return "[" + ", ".join(inline_value(item) for item in value) + "]"
    # numpy scalars and the like: accept anything that is really a float or an int.
    if hasattr(value, "item"):
        return inline_value(value.item())
    raise TypeError(f"cannot write a value of type {type(value).__name__} to TOML")


def _table(table: Mapping[str, Any], path: list[str], lines: list[str]) -> None:
    """Append the key/value lines of ``table``, then its sub-tables under their headers."""
    for key, value in table.items():
        if not _is_table(value) and not _is_array_of_tables(value):
            lines.append(f"{_key(key)} = {inline_value(value)}")
    for key, value in table.items():
        child = [*path, _key(key)]
        if _is_table(value):
            # Every table gets its header, even one holding only sub-tables: harmless,
            # and it keeps an empty table in the round trip.
            lines.extend(["", f"[{'.'.join(child)}]"])
            _table(value, child, lines)
        elif _is_array_of_tables(value):
            for item in value:
                lines.extend(["", f"[[{'.'.join(child)}]]"])
                _table(item, child, lines)


def dumps(data: Mapping[str, Any], header: str = "") -> str:
    """Serialise a mapping to TOML text.

    Parameters
    ----------
    data
        The document: a mapping of string keys to the value types listed in the module
        docstring.
    header
        Optional comment text put at the top, one ``# `` line per line of text.

    Returns
    -------
    str
        TOML text ending in a newline; ``tomllib.loads`` of it equals ``data`` (tuples
        come back as lists).

    Raises
    ------
    TypeError
        For a key that is not a string or a value of a type TOML cannot hold (``None``).
    """
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    if lines:
        lines.append("")
    body: list[str] = []
    _table(data, [], body)
    if body and body[0] == "":
        body = body[1:]  # no blank line before the first table when there are no top keys
    lines.extend(body)
    return "\n".join(lines) + "\n"
