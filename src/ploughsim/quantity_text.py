"""Screening of quantity strings (``"300 m/h"``, ``"kN/m^3"``) before pint parses them.

pint evaluates a quantity string as an arithmetic expression: ``"9**9**9 m"`` asks for a
number with hundreds of millions of digits and never finishes, a 100 kB string takes
minutes, a decimal comma is dropped (``"1,5 m"`` becomes 15 m) and invisible characters
(NUL, U+202E) vanish without a word. :func:`check_quantity_text` refuses all of these
first, with a message that says what to write instead; it is cheap (linear in a string
of bounded length) and used for every unit string read from a deck or a data file.
"""

from __future__ import annotations

import re
import unicodedata

#: Longest quantity string accepted [characters]: the longest sensible one
#: (``"-1.234567890123e-05 kN*s/m"``) is far shorter.
MAXIMUM_QUANTITY_LENGTH = 200

#: Characters shown of a refused string, so that a message stays one short line.
EXCERPT_LENGTH = 40

#: Unicode categories of characters that are invisible or change how text is shown:
#: controls (NUL, tab, ...), format characters (U+202E right-to-left override, zero-width
#: spaces), surrogates, private use and line or paragraph separators.
_INVISIBLE_CATEGORIES = frozenset({"Cc", "Cf", "Cs", "Co", "Zl", "Zp"})

_POWER = re.compile(r"\*\*|\^")
# A unit exponent: one optionally signed digit, not followed by more digits, a decimal
# point or another power (m^3, s**-2; not m^99, m^1.5, m^2^2).
_SMALL_EXPONENT = re.compile(r"\s*[-+]?\d(?![\d.])(?!\s*(?:\*\*|\^))")
_DECIMAL_COMMA = re.compile(r"^\s*([-+]?\d+),(\d+)(.*)$")


def excerpt(text: str) -> str:
    """A short, escaped rendering of ``text`` for a message (at most a few dozen characters)."""
    if len(text) <= EXCERPT_LENGTH:
        return repr(text)
    return repr(text[:EXCERPT_LENGTH]) + f"... ({len(text)} characters)"


def _invisible_character(text: str) -> str | None:
    for character in text:
        if character != " " and unicodedata.category(character) in _INVISIBLE_CATEGORIES:
            name = unicodedata.name(character, "a control character")
            return f"U+{ord(character):04X} ({name})"
    return None


def _power_problem(text: str) -> str | None:
    for match in _POWER.finditer(text):
        before = text[: match.start()].rstrip()
        # Only a unit name may be raised to a power: a power of a number or of a bracket
        # can nest (9**9**9, ((9)^9)^9) into a number too large to ever compute.
        if not before or not (before[-1].isalpha() or before[-1] == "_"):
            return "a power of a number or of a bracketed expression"
        if not _SMALL_EXPONENT.match(text, match.end()):
            return "a unit power other than a single-digit integer"
    return None


def check_quantity_text(text: str) -> str:
    """Refuse a quantity string pint must not see; return it without surrounding spaces.

    Parameters
    ----------
    text
        A number with or without a unit (``"300 m/h"``), or a unit alone (``"kN/m^3"``).

    Returns
    -------
    str
        ``text`` stripped of leading and trailing spaces.

    Raises
    ------
    ValueError
        If the string is empty, longer than :data:`MAXIMUM_QUANTITY_LENGTH`, contains an
        invisible or control character, a comma (a decimal comma is not a decimal point
        to pint, which drops it), or a power other than a single-digit integer power of
        a unit. The message quotes at most a short, escaped excerpt of the string.
    """
    if len(text) > MAXIMUM_QUANTITY_LENGTH:
        raise ValueError(
            f"{excerpt(text)} is too long for a quantity (at most "
            f"{MAXIMUM_QUANTITY_LENGTH} characters, e.g. '300 m/h')"
        )
    invisible = _invisible_character(text)
    if invisible is not None:
        raise ValueError(
            f"{excerpt(text)} contains the invisible character {invisible}; retype the value "
            "with visible characters only"
        )
    stripped = text.strip()
    if not stripped:
        raise ValueError("is an empty string; give a number or a quantity such as '2 m'")
    if "," in stripped:
        decimal = _DECIMAL_COMMA.match(stripped)
        hint = (
            f"write {decimal[1] + '.' + decimal[2] + decimal[3]!r}"
            if decimal
            else "write numbers with a decimal point and no thousands separator, e.g. '1.5 m'"
        )
        raise ValueError(f"{excerpt(text)} contains a comma (not a decimal point here); {hint}")
    power = _power_problem(stripped)
    if power is not None:
        raise ValueError(
            f"{excerpt(text)} has {power}; write the number out (e.g. '1e6 N') and give "
            "units with small integer powers only (e.g. 'kN/m^3')"
        )
    return stripped
