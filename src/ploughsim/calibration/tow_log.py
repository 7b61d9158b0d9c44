"""Tow logs: steady tow records (share depth, speed, tow force) read from CSV, in SI units.

:func:`read_tow_log` reads a log file and checks every value, naming the column and row of
a problem; :class:`TowLog` holds the records. :mod:`ploughsim.calibration.fit` fits the
lumped tow-force balance to them.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ploughsim.unit_table import Column, check_column, read_unit_table

#: Largest tow force a log may record [N]: 50 MN, ten times the pull of the largest
#: ploughs and tugs; a larger value is a unit or logging error, not a tow.
MAXIMUM_TOW_FORCE = 50e6
#: Tow-log columns: physical dimension, the unit taken when the header gives none, and
#: the allowed range in SI units (lower excluded, upper included).
LOG_COLUMNS: dict[str, Column] = {
    "depth": Column("length", "m", 0.0, 10.0),
    "speed": Column("velocity", "m/s", 0.0, 3.0),
    "tow_force": Column("force", "N", 0.0, MAXIMUM_TOW_FORCE),
    "time": Column("time", "s"),
    "distance": Column("length", "m"),
}
REQUIRED_LOG_COLUMNS = ("depth", "speed", "tow_force")


class TowLogError(ValueError):
    """A tow log was refused; the message names the column, the row and what is allowed."""


@dataclass(frozen=True, eq=False)
class TowLog:
    """Steady tow records in SI units.

    Attributes
    ----------
    depth
        Share depth D [m], each in (0, 10].
    speed
        Forward speed V [m/s], each in (0, 3].
    tow_force
        Horizontal tow force at the plough T [N], each > 0.
    time, distance
        Optional record time [s] and distance along the route [m], carried through to the
        outputs only.
    source
        File the log was read from, or ``None``.
    units
        Unit each column was given in (the default when the header named none).
    ignored_columns
        Header names that are not log columns and were skipped.
    """

    depth: np.ndarray
    speed: np.ndarray
    tow_force: np.ndarray
    time: np.ndarray | None = None
    distance: np.ndarray | None = None
    source: Path | None = None
    units: Mapping[str, str] = field(default_factory=dict)
    ignored_columns: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        columns = {}
        for name in LOG_COLUMNS:
            values = getattr(self, name)
            if values is None:
                continue
            array = np.array(values, dtype=float)  # a copy: later edits of the input don't leak
            if array.ndim != 1:
                raise TowLogError(f"column {name!r}: expected a one-dimensional sequence")
            array.flags.writeable = False  # the log is frozen, its arrays too
            object.__setattr__(self, name, array)
            columns[name] = array
        lengths = {name: len(values) for name, values in columns.items()}
        if len(set(lengths.values())) > 1:
            raise TowLogError(f"columns differ in length: {lengths}")
        if lengths["depth"] == 0:
            raise TowLogError("the tow log has no data rows")
        labels = [f"row {index + 1}" for index in range(lengths["depth"])]
        for name, values in columns.items():
            _check_column(name, values, labels, None, {})

    def __len__(self) -> int:
        return len(self.depth)


def _check_column(
    name: str,
    values: np.ndarray,
    labels: list[str],
    cells: list[str] | None,
    units: Mapping[str, str],
) -> None:
    """Raise TowLogError for non-finite or out-of-range values, naming the first rows."""
    check_column(name, LOG_COLUMNS[name], values, labels, cells, units, TowLogError)


def read_tow_log(path: str | os.PathLike[str]) -> TowLog:
    """Read a tow log from a CSV file.

    The first line that is not blank and does not start with ``#`` is the header; blank
    and ``#`` lines are skipped everywhere. Columns (any order, names case-insensitive,
    spaces read as underscores):

    ``depth``
        Share depth D, default unit m; each value in (0, 10] m.
    ``speed``
        Forward speed V, default unit m/s; each in (0, 3] m/s.
    ``tow_force``
        Horizontal tow force at the plough T, default unit N; each in (0, 50] MN.
    ``time``, ``distance`` (optional)
        Default units s and m; any finite value.

    A unit goes in brackets after the name (``speed [m/h]``, ``tow_force [kN]``,
    ``tow_force [tf]``) and is converted with :func:`ploughsim.units.to_si`, so any unit
    pint knows of the right dimension is accepted. Other columns are ignored (their names
    are kept in :attr:`TowLog.ignored_columns`).

    Parameters
    ----------
    path
        The CSV file (UTF-8, an Excel byte-order mark is accepted).

    Returns
    -------
    TowLog
        The records in SI units.

    Raises
    ------
    TowLogError
        Naming the column, and the row (data row from 1 and file line) where it applies:
        a missing or repeated column, an unknown or wrong-dimension unit, an empty,
        non-numeric or NaN cell, or a value outside its range.
    """
    table = read_unit_table(
        path,
        LOG_COLUMNS,
        REQUIRED_LOG_COLUMNS,
        TowLogError,
        "tow log",
        "the columns depth, speed and tow_force (optional: time, distance)",
    )
    return TowLog(
        **table.columns,
        source=table.source,
        units=table.units,
        ignored_columns=table.ignored_columns,
    )
