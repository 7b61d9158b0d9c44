"""Reading a deck file into a raw mapping, refusing what no deck can be before validation.

Every failure is a :class:`DeckError` with one line that says what is wrong with the file:
missing, a folder, unreadable, too large, not UTF-8 or not TOML; :func:`screen_values`
then refuses nesting deeper than any deck and numbers no physical input can be (NaN,
infinity, integers beyond 64 bits). A UTF-8 byte-order mark, which some Windows editors
write, is accepted.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

from ploughsim.deck.errors import FILE_KEY, DeckError
from ploughsim.units import integer_digits

#: Largest deck file read [bytes]: decks refer to data files rather than holding data.
MAXIMUM_DECK_BYTES = 10_000_000

#: Deepest nesting of tables and arrays in a deck (the deepest real one is about 6).
MAXIMUM_NESTING = 16

#: Largest integer accepted [-]: beyond 64 bits no deck value is meant as an integer.
MAXIMUM_INTEGER = 2**63 - 1


#: Byte-order marks of the Unicode encodings that are not UTF-8, longest first.
_OTHER_ENCODINGS = (
    ((b"\xff\xfe\x00\x00", b"\x00\x00\xfe\xff"), "UTF-32"),
    ((b"\xff\xfe", b"\xfe\xff"), "UTF-16"),
)


def _read_bytes(path: Path) -> bytes:
    try:
        with path.open("rb") as stream:
            data = stream.read(MAXIMUM_DECK_BYTES + 1)
    except FileNotFoundError:
        raise DeckError([(FILE_KEY, f"no such deck file: {path}")]) from None
    except IsADirectoryError:
        decks = sorted(item.name for item in path.glob("*.toml"))[:5]
        hint = f" (it holds {', '.join(decks)})" if decks else ""
        raise DeckError(
            [(FILE_KEY, f"{path} is a folder, not a deck file: give a .toml file{hint}")]
        ) from None
    except OSError as error:
        raise DeckError([(FILE_KEY, f"cannot read deck file {path}: {error.strerror}")]) from None
    if len(data) > MAXIMUM_DECK_BYTES:
        raise DeckError(
            [(FILE_KEY, f"{path} is larger than {MAXIMUM_DECK_BYTES / 1e6:g} MB: not a deck")]
        )
    return data


def _decode(data: bytes, path: Path) -> str:
    for marks, encoding in _OTHER_ENCODINGS:
        if data.startswith(marks):
            raise DeckError([(FILE_KEY, f"{path} is {encoding} text: save the deck as UTF-8")])
    try:
        return data.decode("utf-8-sig")  # -sig: a leading byte-order mark is dropped
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise DeckError(
            [
                (
                    FILE_KEY,
                    f"{path} is not UTF-8 text (byte 0x{data[error.start]:02x} on line "
                    f"{line}): save the deck as UTF-8",
                )
            ]
        ) from None


def _parse(text: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise DeckError([(FILE_KEY, f"not valid TOML: {error}")]) from None
    except ValueError as error:  # e.g. an integer of more than 4300 digits
        raise DeckError([(FILE_KEY, f"not a valid deck: {error}")]) from None
    except RecursionError:
        raise DeckError(
            [(FILE_KEY, f"not a deck: tables or arrays nested far deeper than {MAXIMUM_NESTING}")]
        ) from None


def _value_problem(value: Any) -> str | None:
    # TOML admits nan and inf; a physical input never is, and pydantic would let them by.
    if isinstance(value, float) and not math.isfinite(value):
        return f"must be a finite number, got {value}"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAXIMUM_INTEGER:
        return (
            f"a {integer_digits(value)}-digit integer is too large; write a number such as 1.5e20"
        )
    return None


def screen_values(raw: dict[str, Any]) -> list[tuple[str, str]]:
    """Problems of the values themselves, by dotted key: non-finite, huge, too deeply nested.

    Walks the mapping without recursion, so that a pathological nesting is reported
    rather than exhausting the stack.
    """
    problems: list[tuple[str, str]] = []
    pending: list[tuple[str, Any, int]] = [("", raw, 0)]
    while pending:
        path, value, depth = pending.pop()
        if isinstance(value, dict | list | tuple) and depth >= MAXIMUM_NESTING:
            problems.append((path, f"nested more than {MAXIMUM_NESTING} levels deep"))
            continue
        if isinstance(value, dict):
            for key, item in value.items():
                pending.append((f"{path}.{key}" if path else str(key), item, depth + 1))
        elif isinstance(value, list | tuple):  # tuples: a deck made in code
            for index, item in enumerate(value):
                pending.append((f"{path}[{index}]", item, depth + 1))
        else:
            problem = _value_problem(value)
            if problem is not None:
                problems.append((path, problem))
    return sorted(problems)


def read_deck_file(path: Path) -> dict[str, Any]:
    """Read and parse a deck file (its values are screened by :func:`screen_values` later).

    Raises
    ------
    DeckError
        Naming what is wrong with the file.
    """
    return _parse(_decode(_read_bytes(path), path))
