"""The error every refusal of a deck is reported as: one line per faulty key."""

from __future__ import annotations

#: Key of a problem with the deck file as a whole (missing, not UTF-8, not TOML).
FILE_KEY = "(file)"


#: Longest dotted key shown; a longer one (only a hostile deck has it) is cut.
MAXIMUM_KEY_LENGTH = 120


def _printable(text: str) -> str:
    # A key or value quoted from a deck may hold control or bidi characters that would
    # garble the terminal; they are shown as escapes, and line breaks folded to spaces.
    text = " ".join(text.split())
    return "".join(
        character if character.isprintable() else character.encode("unicode_escape").decode()
        for character in text
    )


def _line(key: str, message: str) -> str:
    text = _printable(str(message))
    if key == FILE_KEY:
        return text
    if len(key) > MAXIMUM_KEY_LENGTH:
        key = key[:MAXIMUM_KEY_LENGTH] + "..."
    return f"{_printable(key)}: {text}"


class DeckError(ValueError):
    """A deck was refused. ``problems`` holds one ``(dotted_key, message)`` per fault.

    The text is one line for a single fault (``invalid deck: vessel.speed: must be ...``)
    and one line per fault after a heading otherwise; keys and messages are folded onto
    one line, with unprintable characters escaped, so that text quoted from the deck
    cannot break the layout.
    """

    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        lines = [_line(key, message) for key, message in problems]
        if len(lines) == 1:
            super().__init__(f"invalid deck: {lines[0]}")
        else:
            super().__init__("invalid deck:\n" + "\n".join(f"  {line}" for line in lines))
