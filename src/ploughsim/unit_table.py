"""CSV tables whose headers carry units (``speed [m/h]``), read into SI arrays and checked.

Tow logs (:mod:`ploughsim.calibration.tow_log`) and vessel motion time series
(:mod:`ploughsim.vessel.motion_series`) are both such tables: the first line that is not
blank and does not start with ``#`` is the header, each column is ``name`` or
``name [unit]``, the unit is screened (:func:`ploughsim.quantity_text.check_quantity_text`:
no powers of numbers, no invisible characters) and converted with pint
(:func:`ploughsim.units.to_si`), and every cell must be a finite number inside its
column's range. Errors name the column, the data row and the file line, and say what is
allowed.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ploughsim.quantity_text import check_quantity_text
from ploughsim.units import SI_UNITS, to_si

_HEADER = re.compile(r"^\s*(?P<name>[^\[\]]*?)\s*(?:\[\s*(?P<unit>[^\[\]]*?)\s*\])?\s*$")


@dataclass(frozen=True)
class Column:
    """One column of a unit table.

    Attributes
    ----------
    dimension
        Physical dimension, a key of :data:`ploughsim.units.SI_UNITS`.
    default_unit
        Unit taken when the header names none.
    lower, upper
        Allowed range in SI units: lower excluded, upper included; ``None``: unbounded.
    """

    dimension: str
    default_unit: str
    lower: float | None = None
    upper: float | None = None

    def range_text(self) -> str:
        """The allowed range in words, in the SI unit."""
        unit = SI_UNITS[self.dimension]
        if self.lower is None and self.upper is None:
            return "any finite value"
        if self.upper is None or math.isinf(self.upper):
            return f"greater than {self.lower:g} {unit}"
        if self.lower is None:
            return f"at most {self.upper:g} {unit}"
        return f"greater than {self.lower:g} {unit} and at most {self.upper:g} {unit}"


@dataclass(frozen=True)
class UnitTable:
    """The columns read, in SI units, with the units they were given in."""

    columns: Mapping[str, np.ndarray]
    units: Mapping[str, str]
    ignored_columns: tuple[str, ...]
    source: Path


#: Most characters of a file's own text an error message quotes.
EXCERPT_LENGTH = 40
#: Most characters quoted of a header cell that is not a column name at all.
SHORT_EXCERPT_LENGTH = 12


def excerpt(text: str, limit: int = EXCERPT_LENGTH) -> str:
    """A short, escaped quotation of a file's text for an error message.

    A deck may point at any file (a symlink to a secret, a binary): a message quotes at
    most ``limit`` characters of it, with control and non-ASCII characters escaped.
    """
    shown = text if len(text) <= limit else text[:limit] + "..."
    return ascii(shown)


def row_label(row: int, line: int) -> str:
    """How an error names a data row: ``row 3 (line 5 of the file)``."""
    return f"row {row} (line {line} of the file)"


def check_column(
    name: str,
    column: Column,
    values: np.ndarray,
    labels: Sequence[str],
    cells: Sequence[str] | None,
    units: Mapping[str, str],
    error: type[ValueError],
) -> None:
    """Raise ``error`` for non-finite or out-of-range values, naming the first rows."""
    unit = SI_UNITS[column.dimension]
    bad = ~np.isfinite(values)
    with np.errstate(invalid="ignore"):
        if column.lower is not None:
            bad |= values <= column.lower
        if column.upper is not None:
            bad |= values > column.upper
    rows = np.flatnonzero(bad)
    if rows.size == 0:
        return
    shown = []
    for row in rows[:3]:
        given = f"{cells[row]} {units.get(name, '')}".strip() if cells else ""
        value = f"{values[row]:g} {unit}"
        shown.append(
            f"{labels[row]} has {given} = {value}" if given else f"{labels[row]} has {value}"
        )
    more = f" (and {rows.size - 3} more rows)" if rows.size > 3 else ""
    raise error(
        f"column {name!r}: every value must be {column.range_text()}; " + "; ".join(shown) + more
    )


def _column_name(header: str, error: type[ValueError]) -> tuple[str, str | None]:
    match = _HEADER.match(header)
    if match is None:
        raise error(
            f"column header {excerpt(header, SHORT_EXCERPT_LENGTH)}: expected 'name' or "
            "'name [unit]', e.g. 'speed [m/h]'"
        )
    name = re.sub(r"[\s\-]+", "_", match["name"].strip().lower())
    unit = match["unit"]
    return name, (unit if unit else None)


def _records(path: Path, what: str, error: type[ValueError]):
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise error(f"no such {what}: {path}") from None
    except IsADirectoryError:
        raise error(f"{what} {path} is a folder, not a file") from None
    except OSError as problem:
        raise error(f"cannot read {what} {path}: {problem.strerror}") from None
    except UnicodeDecodeError as problem:
        raise error(f"{what} {path} is not UTF-8 text ({problem})") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    header: list[str] | None = None
    header_line = 0
    records: list[tuple[int, list[str]]] = []
    for cells in reader:
        if not any(cell.strip() for cell in cells) or cells[0].lstrip().startswith("#"):
            continue
        if header is None:
            header, header_line = cells, reader.line_num
        else:
            records.append((reader.line_num, cells))
    if header is None:
        raise error(f"{what} {path} is empty: expected a header line and data rows")
    return header, header_line, records


def read_unit_table(
    path: str | os.PathLike[str],
    columns: Mapping[str, Column],
    required: Sequence[str],
    error: type[ValueError],
    what: str,
    needs: str,
) -> UnitTable:
    """Read a CSV unit table (see the module docstring) into SI arrays, checking every cell.

    Parameters
    ----------
    path
        The CSV file (UTF-8, an Excel byte-order mark is accepted).
    columns
        The known columns by name (lower case, underscores); other columns are ignored.
    required
        Names that must be present.
    error
        Exception class raised with the message.
    what
        Name of the table in messages, e.g. ``"tow log"``.
    needs
        Sentence fragment listing the columns, for the missing-column message.

    Returns
    -------
    UnitTable
        The columns present, in SI units.

    Raises
    ------
    error
        Naming the column, and the row (data row from 1 and file line) where it applies:
        a missing or repeated column, an unknown or wrong-dimension unit, an empty,
        non-numeric or NaN cell, or a value outside its range.
    """
    path = Path(path)
    header, header_line, records = _records(path, what, error)
    positions: dict[str, int] = {}
    units: dict[str, str] = {}
    factors: dict[str, float] = {}
    ignored: list[str] = []
    for position, cell in enumerate(header):
        name, unit = _column_name(cell, error)
        if name not in columns:
            ignored.append(cell.strip())
            continue
        if name in positions:
            raise error(f"column {name!r} appears twice in the header (line {header_line})")
        column = columns[name]
        unit = unit or column.default_unit
        try:
            check_quantity_text(unit)  # the unit alone is quoted if refused, without "1 "
            factors[name] = to_si(f"1 {unit}", column.dimension)
        except ValueError as problem:
            raise error(
                f"column {name!r}: cannot use unit [{unit}] ({problem}); "
                f"give a {column.dimension} unit such as [{column.default_unit}]"
            ) from None
        positions[name] = position
        units[name] = unit
    missing = [name for name in required if name not in positions]
    if missing:
        # A header with none of our columns may be any file a deck points at (a symlink
        # to a secret): then say how many cells it has, never what they hold.
        found = (
            excerpt(", ".join(cell.strip() for cell in header))
            if positions
            else f"{len(header)} cell(s), none of them a column of a {what}"
        )
        raise error(
            f"missing column {', '.join(map(repr, missing))}: a {what} needs {needs}, each "
            f"optionally with a unit as in 'speed [m/h]'; the header (line {header_line}) "
            f"has {found}"
        )
    if not records:
        raise error(f"{what} {path} has a header but no data rows")

    labels = [row_label(row, line) for row, (line, _) in enumerate(records, start=1)]
    values_by_name: dict[str, np.ndarray] = {}
    for name, position in positions.items():
        cells = []
        values = np.empty(len(records))
        for row, (_, record) in enumerate(records):
            cell = record[position].strip() if position < len(record) else ""
            try:
                value = float(cell)
            except ValueError:
                what_is_there = (
                    "is empty" if not cell else f"has {excerpt(cell)}, which is not a number"
                )
                raise error(
                    f"column {name!r}: {labels[row]} {what_is_there}; expected a number in "
                    f"[{units[name]}] ({columns[name].range_text()})"
                ) from None
            if not math.isfinite(value):
                raise error(
                    f"column {name!r}: {labels[row]} has {excerpt(cell)}; expected "
                    f"{columns[name].range_text()} (NaN and infinity are not allowed)"
                )
            cells.append(cell)
            values[row] = value * factors[name]
        check_column(name, columns[name], values, labels, cells, units, error)
        values_by_name[name] = values
    return UnitTable(values_by_name, units, tuple(ignored), path.resolve())
