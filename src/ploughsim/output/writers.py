"""Write a simulation results Dataset to disk: NetCDF, JSON summary, CSV time series, plots.

`write_results` is the entry point. It stages every file in a hidden folder inside the
output directory and moves them into place only once all of them are complete, so a
failure part-way never leaves a half-written set of results behind. The other public
functions write a single file each, non-atomically, and are the building blocks.
"""

from __future__ import annotations

import csv
import datetime
import itertools
import json
import math
import os
import shutil
import uuid
from collections.abc import Mapping
from numbers import Number
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ploughsim.output import plots
from ploughsim.output.folder import remove_if_empty
from ploughsim.recording.variables import attribute

NETCDF_FILENAME = "results.nc"
SUMMARY_FILENAME = "summary.json"
TIMESERIES_FILENAME = "timeseries.csv"
#: The report of ``ploughsim run --report`` (:data:`ploughsim.report.REPORT_FILENAME`).
REPORT_FILENAME = "report.html"
#: The file a run streams its results to while it runs; renamed to results.nc at its end,
#: so one left in a folder is a run that was killed (read it with plain xarray).
STREAM_FILENAME = "results.incomplete.nc"
#: Rows of timeseries.csv converted to text at a time (about 10 MB of Python strings).
CSV_ROWS = 1000
#: Start of the name of the hidden folder in which a result set is staged.
STAGING_PREFIX = ".partial-"

# Provenance attributes that hold JSON text; summary.json embeds them as parsed JSON values
# so that readers do not have to decode JSON nested inside JSON strings.
JSON_TEXT_ATTRIBUTES = ("engine_settings", "deck", "events")


def json_safe(value: Any) -> Any:
    """Convert a value recursively into plain JSON types.

    Parameters
    ----------
    value
        Nested mappings, sequences, numpy arrays and scalars, strings, numbers, booleans,
        None, paths and dates.

    Returns
    -------
    Any
        The same structure of dict, list, str, int, float, bool and None. Non-finite floats
        become None (JSON ``null``), so the result is strict JSON.

    Raises
    ------
    TypeError
        For a value with no faithful JSON form or a key that is not a string or integer.
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, Mapping):
        converted = {}
        for key, item in value.items():
            if isinstance(key, bool) or not isinstance(key, (str, int, np.integer)):
                raise TypeError(f"JSON object keys must be strings, got {key!r}")
            converted[str(key)] = json_safe(item)
        return converted
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())  # tolist also unwraps zero-dimensional arrays
    if isinstance(value, (list, tuple)):
        return [json_safe(item) for item in value]
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, (datetime.date, datetime.time)):
        return value.isoformat()
    if isinstance(value, np.datetime64):
        return str(value)
    raise TypeError(f"cannot represent {type(value).__name__} value {value!r} in JSON")


def netcdf_safe_attributes(attributes: Mapping[Any, Any]) -> dict[str, Any]:
    """Convert attribute values into types that NetCDF4 can store.

    Strings, bytes, real numbers and one-dimensional numeric arrays are kept. Every other
    value is stored as its JSON text: booleans become ``"true"``/``"false"``, None becomes
    ``"null"``, and mappings and non-numeric sequences become JSON documents (non-finite
    numbers inside them become ``null``). Dates become ISO 8601 strings.

    Parameters
    ----------
    attributes
        Attribute mapping of a Dataset or variable.

    Returns
    -------
    dict[str, Any]
        A new mapping with string keys and NetCDF-legal values; the input is not modified.
    """
    return {str(key): _netcdf_safe_value(value) for key, value in attributes.items()}


def _netcdf_safe_value(value: Any) -> Any:
    if isinstance(value, (str, bytes)):
        return value
    if isinstance(value, (datetime.date, datetime.time)):
        return value.isoformat()
    # bool is a Number, but NetCDF has no boolean type, hence the explicit exclusion.
    is_boolean = isinstance(value, (bool, np.bool_))
    if isinstance(value, (Number, np.number)) and not is_boolean and not np.iscomplexobj(value):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        array = np.asarray(value)
        # Empty, nested or non-numeric arrays are not portable NetCDF attributes.
        if array.ndim == 1 and array.size > 0 and array.dtype.kind in "iuf":
            return array
    return json.dumps(json_safe(value), sort_keys=True, allow_nan=False)


def write_netcdf(dataset: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write a Dataset as a NetCDF4 file readable by plain ``xarray.open_dataset``.

    Parameters
    ----------
    dataset
        Results Dataset; not modified. Its Dataset and variable attributes are written as
        converted by `netcdf_safe_attributes`.
    path
        File to create or overwrite.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    path = Path(path)
    # A shallow copy shares the data but gets its own attribute dicts to convert.
    ready = dataset.copy(deep=False)
    ready.attrs = netcdf_safe_attributes(dataset.attrs)
    for name, variable in ready.variables.items():
        variable.attrs = netcdf_safe_attributes(dataset.variables[name].attrs)
    # Light lossless compression: results are smooth time series and shrink several-fold.
    encoding = {
        name: {"zlib": True, "complevel": 4}
        for name, variable in ready.data_vars.items()
        if variable.dtype.kind in "iuf"
    }
    ready.to_netcdf(path, engine="netcdf4", format="NETCDF4", encoding=encoding)
    return path


def _summary_document(dataset: xr.Dataset, summary: Mapping[str, Any]) -> dict[str, Any]:
    if "provenance" in summary:
        raise ValueError("summary must not contain the key 'provenance'; it is reserved")
    provenance: dict[str, Any] = {}
    for key, value in dataset.attrs.items():
        if key in JSON_TEXT_ATTRIBUTES and isinstance(value, str):
            try:
                value = json.loads(value)
            except json.JSONDecodeError:
                pass  # keep the raw text rather than lose provenance
        provenance[str(key)] = value
    document = json_safe(dict(summary))
    document["provenance"] = json_safe(provenance)
    return document


def write_summary(
    dataset: xr.Dataset, summary: Mapping[str, Any], path: str | os.PathLike[str]
) -> Path:
    """Write summary.json: the run summary plus the Dataset provenance, as strict JSON.

    The document is the summary converted by `json_safe` (numpy numbers become JSON
    numbers, non-finite numbers become ``null``) with a ``"provenance"`` entry holding every
    Dataset attribute. Attributes in `JSON_TEXT_ATTRIBUTES` are embedded as parsed JSON when
    their text parses; the exact text (such as the canonical deck that ``deck_sha256``
    hashes) is kept in results.nc.

    Parameters
    ----------
    dataset
        Results Dataset whose attributes are the provenance record.
    summary
        Run summary (scalar results, statistics); the key ``"provenance"`` is reserved.
    path
        File to create or overwrite.

    Returns
    -------
    pathlib.Path
        The written file.

    Raises
    ------
    ValueError
        If the summary has a ``"provenance"`` entry.
    TypeError
        If the summary holds a value with no JSON form (see `json_safe`).
    """
    path = Path(path)
    text = json.dumps(_summary_document(dataset, summary), indent=2, allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")
    return path


def _column_name(base: str, variable: xr.DataArray) -> str:
    units = attribute(variable, "units")
    return f"{base} [{units}]" if units not in (None, "") else base


def _dimension_labels(dataset: xr.Dataset, dimension: str) -> list[str]:
    if dimension in dataset.coords:
        return [str(label) for label in dataset[dimension].values]
    return [str(index) for index in range(dataset.sizes[dimension])]


def timeseries_columns(dataset: xr.Dataset) -> dict[str, np.ndarray]:
    """Flatten every variable along ``time`` into named one-dimensional columns.

    Columns are ``time [s]``, ``distance [m]`` (when present), other coordinates along
    ``time``, then the data variables in Dataset order. A variable with further dimensions
    gives one column per label combination, for example ``skid_normal_force_port [N]`` or
    ``skid_arm_joint_force_port_x [N]``; the units come from the ``units`` attribute
    (or the output table, :mod:`ploughsim.recording.variables`, when it is missing).

    Parameters
    ----------
    dataset
        Results Dataset with a ``time`` dimension.

    Returns
    -------
    dict[str, numpy.ndarray]
        Ordered mapping of column name to values, each of length ``dataset.sizes["time"]``.

    Raises
    ------
    ValueError
        If there is no ``time`` dimension or two columns would get the same name.
    """
    if "time" not in dataset.dims:
        raise ValueError("dataset has no 'time' dimension")
    time_steps = dataset.sizes["time"]
    leading = [name for name in ("time", "distance") if name in dataset.variables]
    # dict.fromkeys keeps the order and lists "distance" once even if it is a data variable.
    names = dict.fromkeys([*leading, *dataset.coords, *dataset.data_vars])
    columns: dict[str, np.ndarray] = {}
    for name in names:
        variable = dataset[name]
        if "time" not in variable.dims:
            continue
        other_dimensions = [dimension for dimension in variable.dims if dimension != "time"]
        # C-order reshape makes the last dimension vary fastest, matching itertools.product.
        # the width in full, not -1: a run stopped before its first step has no rows
        width = math.prod(variable.sizes[dimension] for dimension in other_dimensions)
        values = variable.transpose("time", *other_dimensions).values.reshape(time_steps, width)
        label_lists = [_dimension_labels(dataset, dimension) for dimension in other_dimensions]
        for index, labels in enumerate(itertools.product(*label_lists)):
            column = _column_name("_".join([str(name), *labels]), variable)
            if column in columns:
                raise ValueError(f"two variables flatten to the same CSV column {column!r}")
            columns[column] = values[:, index]
    return columns


def _column_text(values: np.ndarray) -> list[str]:
    if values.dtype.kind == "f":
        # numpy's float-to-str cast is the shortest text that round-trips at the dtype's
        # precision, so CSV values read back exactly.
        text = values.astype(str)
        text[np.isnan(values)] = ""  # empty field is the usual CSV spelling of missing
        return text.tolist()
    if values.dtype.kind == "b":
        return values.astype(int).astype(str).tolist()
    return values.astype(str).tolist()


def write_timeseries_csv(dataset: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write timeseries.csv: a header row, then one row per time step.

    Columns are those of `timeseries_columns`. Floats are written in their shortest exact
    form, NaN as an empty field, infinities as ``inf``/``-inf``, booleans as 1/0.

    Parameters
    ----------
    dataset
        Results Dataset with a ``time`` dimension.
    path
        File to create or overwrite.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        # In slices of time: the text of a long run's every row at once would not fit.
        for start in range(0, max(dataset.sizes.get("time", 0), 1), CSV_ROWS):
            columns = timeseries_columns(dataset.isel(time=slice(start, start + CSV_ROWS)))
            if start == 0:
                writer.writerow(columns)
            texts = [_column_text(np.asarray(values)) for values in columns.values()]
            writer.writerows(zip(*texts, strict=True))
    return path


def result_filenames() -> set[str]:
    """Names of every file a run may write into its result folder (see `write_results`)."""
    figures = {f"{stem}.png" for stem in plots.FIGURES}
    fixed = {NETCDF_FILENAME, SUMMARY_FILENAME, TIMESERIES_FILENAME, REPORT_FILENAME}
    return fixed | {STREAM_FILENAME} | figures


def foreign_files(out_dir: str | os.PathLike[str]) -> list[str]:
    """Entries of a result folder that no run writes (left alone by `write_results`)."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        return []
    known = result_filenames()
    return sorted(
        entry.name
        for entry in out_dir.iterdir()
        if entry.name not in known and not entry.name.startswith(STAGING_PREFIX)
    )


def write_results(
    dataset: xr.Dataset,
    out_dir: str | os.PathLike[str],
    summary: Mapping[str, Any],
    make_plots: bool = True,
    *,
    netcdf_file: str | os.PathLike[str] | None = None,
    documents: Mapping[str, str] | None = None,
    timeseries_csv: bool = True,
) -> dict[str, Path]:
    """Write all result files of a run into a directory, replacing an older run's as a set.

    Files are results.nc (`write_netcdf`, or ``netcdf_file`` moved into place),
    summary.json (`write_summary`), timeseries.csv (`write_timeseries_csv`, with
    ``timeseries_csv``), the PNG figures of `ploughsim.output.plots.save_all` (with
    ``make_plots``) and any ``documents`` (such as report.html). They are staged in a
    hidden folder inside ``out_dir``, so every final move is a rename within one file
    system (``out_dir`` may be a mount point of its own). Only when all are staged is the
    folder changed: the old summary.json goes first, then every other file of
    `result_filenames` that this run does not write (a result folder holds one run: no
    stale report or plots of an earlier run stay beside the new results), then the new
    files move in, summary.json last, so a summary marks a complete set. Files of other
    names (`foreign_files`) are never touched. On any failure before that the folder is
    untouched, the staging folder is deleted and a folder created for the call is removed.

    Parameters
    ----------
    dataset
        Results Dataset.
    out_dir
        Output directory; created (with parents) if missing.
    summary
        Run summary written to summary.json with the provenance added.
    make_plots
        Whether to write the PNG figures.
    netcdf_file
        A results.nc already written (the run's streamed file): moved into place when it
        is in ``out_dir``, else copied, instead of writing ``dataset`` again.
    documents
        Further files to write with the set: file name to UTF-8 text.
    timeseries_csv
        Whether to write timeseries.csv.

    Returns
    -------
    dict[str, pathlib.Path]
        File kind to final path: ``"netcdf"``, ``"summary"``, ``"timeseries"``, for each
        figure ``"plot_<name>"`` (for example ``"plot_tow_force"``) and for each document
        its name without suffix (``"report"``).

    Raises
    ------
    NotADirectoryError
        If ``out_dir`` exists and is not a directory.
    OSError
        If a file cannot be written; ``out_dir`` then keeps its older files.
    """
    out_dir = Path(out_dir)
    location = out_dir.resolve()
    if location.exists() and not location.is_dir():
        raise NotADirectoryError(f"output path exists and is not a directory: {out_dir}")
    created = not location.exists()
    location.mkdir(parents=True, exist_ok=True)
    # Inside the target, not beside it: the final renames never cross a file system.
    staging = location / f"{STAGING_PREFIX}{uuid.uuid4().hex[:12]}"
    try:
        staging.mkdir()
        staged = {"summary": write_summary(dataset, summary, staging / SUMMARY_FILENAME)}
        staged |= _stage_netcdf(dataset, staging, netcdf_file, location)
        if timeseries_csv:
            staged["timeseries"] = write_timeseries_csv(dataset, staging / TIMESERIES_FILENAME)
        if make_plots:
            for path in plots.save_all(dataset, staging):
                staged[f"plot_{path.stem}"] = path
        for name, text in (documents or {}).items():
            path = staging / name
            path.write_text(text, encoding="utf-8")
            staged[path.stem] = path
        _move_into_place(staged, location)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        if created:
            remove_if_empty(location)
        raise
    shutil.rmtree(staging, ignore_errors=True)
    return {kind: out_dir / _final_name(kind, path) for kind, path in staged.items()}


def _stage_netcdf(dataset, staging: Path, netcdf_file, location: Path) -> dict[str, Path]:
    if netcdf_file is None:
        return {"netcdf": write_netcdf(dataset, staging / NETCDF_FILENAME)}
    netcdf_file = Path(netcdf_file).resolve()
    if netcdf_file.parent == location:  # moved by rename with the rest
        return {"netcdf": netcdf_file}
    # elsewhere, perhaps on another file system: a copy, never a cross-device rename
    return {"netcdf": Path(shutil.copyfile(netcdf_file, staging / NETCDF_FILENAME))}


def _move_into_place(staged: dict[str, Path], location: Path) -> None:
    targets = {kind: location / _final_name(kind, path) for kind, path in staged.items()}
    # Check first so that a blocked target cannot leave the set half replaced.
    for target in targets.values():
        if target.is_dir():
            raise IsADirectoryError(f"cannot replace directory {target}")
    # Without its summary the folder no longer claims a complete set while it changes.
    (location / SUMMARY_FILENAME).unlink(missing_ok=True)
    # a staged file may still be in the folder under a known name (the streamed file)
    keep = {target.name for target in targets.values()} | {
        path.name for path in staged.values() if path.parent == location
    }
    for name in sorted(result_filenames() - keep):
        (location / name).unlink(missing_ok=True)
    for kind in sorted(staged, key=lambda kind: kind == "summary"):
        os.replace(staged[kind], targets[kind])


def _final_name(kind: str, path: Path) -> str:
    # the streamed file is renamed to results.nc; every staged file keeps its name
    return NETCDF_FILENAME if kind == "netcdf" else path.name
