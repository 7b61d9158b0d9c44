"""Read a results file for the report and tell a single run from a study.

A run's Dataset (:func:`ploughsim.results.build_dataset`) has a ``time`` dimension and the
provenance attributes; a study's (:func:`ploughsim.studies.sweep.run_sweep`) has the
swept dimensions, a per-case ``status`` and the ``sweep_axes`` attribute. Anything else
is refused with :class:`ReportInputError`, whose message the command line prints.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import xarray as xr

RUN = "run"
STUDY = "study"
ROUTE = "route"
#: The file ``ploughsim route`` writes in its results folder.
ROUTE_FILENAME = "route.nc"
#: Attributes of route.nc that NetCDF stores as JSON text (lists of names).
ROUTE_JSON_ATTRIBUTES = ("unit_names", "governing_limits", "section_terminations")


class ReportInputError(ValueError):
    """The file cannot be read, or it is not a ploughsim results or study file."""


def open_results(path: str | Path) -> xr.Dataset:
    """Load a ploughsim results or study NetCDF file fully into memory.

    Parameters
    ----------
    path
        ``results.nc`` of ``ploughsim run``, ``sweep.nc`` of ``ploughsim study``, or
        ``route.nc`` of ``ploughsim route`` (or the folder holding it).

    Raises
    ------
    ReportInputError
        If the file is missing or unreadable, or not written by ploughsim.
    """
    path = Path(path)
    if path.is_dir() and (path / ROUTE_FILENAME).is_file():  # a route results folder
        path = path / ROUTE_FILENAME
    if not path.is_file():
        raise ReportInputError(f"no such results file: {path}")
    try:
        with xr.open_dataset(path) as dataset:
            loaded = dataset.load()
    except Exception as error:  # netCDF4, h5netcdf and scipy each raise their own types
        # The first sentence: xarray's "no backend" message goes on with installation advice.
        reason = str(error).strip().split(". ")[0].splitlines()[0] if str(error).strip() else ""
        reason = reason or type(error).__name__
        raise ReportInputError(f"{path}: not a readable NetCDF file ({reason})") from None
    if results_kind(loaded, str(path)) == ROUTE:  # refuses what is not ours first
        for name in ROUTE_JSON_ATTRIBUTES:
            if isinstance(loaded.attrs.get(name), str):
                loaded.attrs[name] = json_attribute(loaded, name, [])
    return loaded


def results_kind(dataset: xr.Dataset, name: str = "the Dataset") -> str:
    """``"run"``, ``"study"`` or ``"route"`` (a route assessment's route.nc: dimensions
    ``kp`` and ``case``); raises :class:`ReportInputError` for anything else."""
    if "ploughsim_version" not in dataset.attrs:
        raise ReportInputError(
            f"{name}: not a ploughsim results file (no ploughsim_version attribute)"
        )
    if "sweep_axes" in dataset.attrs and "status" in dataset:
        return STUDY
    if "time" in dataset.dims and "tow_force" in dataset:
        return RUN
    if {"kp", "case"} <= set(dataset.dims) and "tow_force" in dataset:
        return ROUTE
    raise ReportInputError(
        f"{name}: a ploughsim file, but neither a run (time, tow_force), a study "
        "(sweep_axes, status) nor a route assessment (kp, case, tow_force)"
    )


@dataclass(frozen=True)
class DeckRecord:
    """The canonical deck carried by a results file.

    Attributes
    ----------
    raw
        The deck as plain JSON values (SI units), or an empty dict if none is stored.
    deck
        The validated :class:`ploughsim.deck.schema.Deck`, or ``None`` when the stored
        deck no longer validates (e.g. written by another version of the schema): the
        report then shows the raw values and leaves out what needs the model.
    problem
        Why ``deck`` is ``None``; empty otherwise.
    written
        The deck as its file wrote it (``attrs["deck_as_written"]``: presets merged, each
        value as in the TOML), or an empty dict for files written before it was stored
        and for scenarios made in code.
    """

    raw: dict[str, Any]
    deck: Any
    problem: str = ""
    written: dict[str, Any] = field(default_factory=dict)


def deck_record(dataset: xr.Dataset) -> DeckRecord:
    """The deck of ``attrs["deck"]``, validated where the current schema accepts it."""
    from pydantic import ValidationError

    from ploughsim.deck.schema import Deck

    text = dataset.attrs.get("deck", "")
    try:
        raw = json.loads(text) if text else {}
    except ValueError as error:
        return DeckRecord({}, None, f"the stored deck is not JSON ({error})")
    if not isinstance(raw, dict) or not raw:
        return DeckRecord({}, None, "the results carry no deck")
    written = json_attribute(dataset, "deck_as_written", {})
    written = written if isinstance(written, dict) else {}
    try:
        return DeckRecord(raw, Deck.model_validate(raw), written=written)
    except ValidationError as error:
        first = error.errors(include_url=False)[0]
        where = ".".join(str(part) for part in first["loc"])
        problem = f"the stored deck does not validate ({where}: {first['msg']})"
        return DeckRecord(raw, None, problem, written)


def json_attribute(dataset: xr.Dataset, name: str, default: Any) -> Any:
    """An attribute holding JSON text, parsed; ``default`` if missing or not JSON."""
    text = dataset.attrs.get(name)
    if not isinstance(text, str):
        return default
    try:
        return json.loads(text)
    except ValueError:
        return default
