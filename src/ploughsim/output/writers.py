"""Write a simulation results Dataset to disk: NetCDF, JSON summary, CSV time series, plots.

`write_results` is the entry point. It stages every file in a temporary sibling directory of
the output directory and moves them into place only once all of them are complete, so a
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

NETCDF_FILENAME = "results.nc"
SUMMARY_FILENAME = "summary.json"
TIMESERIES_FILENAME = "timeseries.csv"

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
    units = variable.attrs.get("units")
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
    ``skid_arm_joint_force_port_x [N]``; the units come from the ``units`` attribute.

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
        values = variable.transpose("time", *other_dimensions).values.reshape(time_steps, -1)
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
    columns = timeseries_columns(dataset)
    texts = [_column_text(np.asarray(values)) for values in columns.values()]
    with path.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(columns)
        writer.writerows(zip(*texts, strict=True))
    return path


def write_results(
    dataset: xr.Dataset,
    out_dir: str | os.PathLike[str],
    summary: Mapping[str, Any],
    make_plots: bool = True,
) -> dict[str, Path]:
    """Write all result files of a run into a directory, atomically.

    Files are results.nc (`write_netcdf`), summary.json (`write_summary`), timeseries.csv
    (`write_timeseries_csv`) and, with ``make_plots``, the PNG figures of
    `ploughsim.output.plots.save_all`. They are staged in a hidden sibling directory of
    ``out_dir``. If ``out_dir`` does not exist, the staging directory is renamed to it in one
    step; otherwise each staged file replaces its namesake by an atomic rename and other
    files in ``out_dir`` are left alone (stale PNGs of an earlier run are not removed when
    ``make_plots`` is false). On any failure before that, ``out_dir`` is untouched and the
    staging directory is deleted.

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

    Returns
    -------
    dict[str, pathlib.Path]
        File kind to final path: ``"netcdf"``, ``"summary"``, ``"timeseries"`` and, for each
        figure, ``"plot_<name>"`` (for example ``"plot_tow_force"``).

    Raises
    ------
    NotADirectoryError
        If ``out_dir`` exists and is not a directory.
    """
    out_dir = Path(out_dir)
    # Stage next to the real location so the final renames stay on one filesystem.
    location = out_dir.resolve()
    if location.exists() and not location.is_dir():
        raise NotADirectoryError(f"output path exists and is not a directory: {out_dir}")
    location.parent.mkdir(parents=True, exist_ok=True)
    staging = location.parent / f".{location.name}.partial-{uuid.uuid4().hex[:12]}"
    staging.mkdir()
    try:
        staged = _write_staged(dataset, staging, summary, make_plots)
        _move_into_place(staging, list(staged.values()), location)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return {kind: out_dir / filename for kind, filename in staged.items()}


def _write_staged(
    dataset: xr.Dataset, staging: Path, summary: Mapping[str, Any], make_plots: bool
) -> dict[str, str]:
    # The summary is cheap and the likeliest to be rejected, so it goes first to fail fast.
    staged = {"summary": write_summary(dataset, summary, staging / SUMMARY_FILENAME).name}
    staged["netcdf"] = write_netcdf(dataset, staging / NETCDF_FILENAME).name
    staged["timeseries"] = write_timeseries_csv(dataset, staging / TIMESERIES_FILENAME).name
    if make_plots:
        for path in plots.save_all(dataset, staging):
            staged[f"plot_{path.stem}"] = path.name
    return staged


def _move_into_place(staging: Path, filenames: list[str], location: Path) -> None:
    if not location.exists():
        try:
            os.rename(staging, location)
            return
        except OSError:
            if not location.is_dir():  # not a lost race with another creator: real failure
                raise
    # Check first so that a blocked target cannot leave the set half replaced.
    for filename in filenames:
        if (location / filename).is_dir():
            raise IsADirectoryError(f"cannot replace directory {location / filename}")
    # summary.json goes last, so a new summary marks that the other files are new as well.
    for filename in sorted(filenames, key=lambda filename: filename == SUMMARY_FILENAME):
        os.replace(staging / filename, location / filename)
