"""Store a run's recorded rows while it runs: in chunks, in memory or streamed to NetCDF.

A row is one recorded step as the recorder builds it (a dict of channels). Rows are held
only until a chunk is full (`CHUNK_ROWS`, or `CHUNK_SECONDS` of wall-clock time), then
turned into compact arrays and handed to a sink: `MemorySink` keeps the arrays (the
Python API without an output folder), `NetcdfSink` appends them to a NetCDF4 file whose
``time`` and ``trench_station`` dimensions are unlimited. Either way memory no longer
grows with a dict per step, and the streamed file is closed after every chunk, so a run
killed outright leaves a file that plain xarray reads up to its last chunk (its
``termination`` then says so, see `RUNNING_TERMINATION`).

The variables, their attributes and the Dataset attributes are those of
:mod:`ploughsim.results`; this module only decides how and when they are stored.
"""

from __future__ import annotations

import errno
import os
import time as clock
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr

from ploughsim.laws.terrain import terrain_points
from ploughsim.output.writers import netcdf_safe_attributes
from ploughsim.recording import dataset as results

#: Rows held in memory before they are written out as one chunk (about 5 MB).
CHUNK_ROWS = 1000
#: Longest wall-clock time between two chunks, so the file of a slow run keeps up [s].
CHUNK_SECONDS = 30.0
#: HDF5 chunk length along the trench stations (one station per step ahead).
TRENCH_CHUNK = 4096
#: ``termination`` of a streamed file whose run has not written its end.
RUNNING_TERMINATION = (
    "incomplete: the run stopped before writing its end; results up to the last chunk"
)
#: The dimensions that grow as the run goes; every other dimension has a fixed size.
GROWING_DIMENSIONS = ("time", "trench_station")


#: HDF5 chunk cache per variable while a streamed file is read back [bytes]. netCDF's
#: default (64 MiB per variable) fills up to the whole file across 60 variables as plots,
#: summary and CSV read them; the chunks here are a few kB, so 1 MiB loses nothing.
READ_CHUNK_CACHE = 2**20


def open_results(path: str | os.PathLike[str]) -> xr.Dataset:
    """Open a results file lazily (values are read when used) with a small chunk cache."""
    previous = netCDF4.get_chunk_cache()
    netCDF4.set_chunk_cache(READ_CHUNK_CACHE)  # taken by each variable as the file opens
    try:
        # cache=False: xarray would otherwise keep every variable it has read in memory,
        # which after the summary, plots and CSV is the whole run
        return xr.open_dataset(path, engine="netcdf4", cache=False)
    finally:
        netCDF4.set_chunk_cache(*previous)


class MemorySink:
    """Keeps the chunks as numpy arrays and joins them into a Dataset at the end."""

    def __init__(self):
        self._chunks: dict[str, list[np.ndarray]] = {}
        self._layout: dict[str, tuple] = {}

    def append(self, variables: dict[str, tuple], labels: dict, attrs: dict) -> None:
        """Add one chunk of variables, each ``(dims, values, attrs)``, growing along axis 0."""
        del labels, attrs  # only the streamed file needs them before the end
        for name, (dims, values, variable_attrs) in variables.items():
            self._layout.setdefault(name, (dims, variable_attrs))
            self._chunks.setdefault(name, []).append(values)

    def finish(self, labels: dict, attrs: dict) -> xr.Dataset:
        """The Dataset of every chunk, with the final attributes."""
        variables = {
            name: (dims, np.concatenate(self._chunks[name]), variable_attrs)
            for name, (dims, variable_attrs) in self._layout.items()
        }
        self._chunks.clear()
        return results.assemble_dataset(variables, labels.get("share_term", []), attrs)


class NetcdfSink:
    """Appends chunks to a NetCDF4 file, opened and closed again for every chunk.

    Closing after each chunk keeps the file whole on disk between chunks (and lets
    another process read it while the run goes on).
    """

    def __init__(self, path: str | os.PathLike[str]):
        self.path = Path(path)
        self._created = False

    def append(self, variables: dict[str, tuple], labels: dict, attrs: dict) -> None:
        """Append one chunk of variables, each ``(dims, values, attrs)``, to the file.

        Raises
        ------
        OSError
            If the chunk cannot be written (ENOSPC when the disk is full).
        """
        try:
            self._append(variables, labels, attrs)
        except (RuntimeError, OSError) as error:
            if isinstance(error, OSError) and (error.errno or 0) > 0:
                raise
            # netCDF4 reports HDF5 failures without the system's errno (or a negative one)
            raise write_error(error, self.path) from error

    def _append(self, variables: dict[str, tuple], labels: dict, attrs: dict) -> None:
        with netCDF4.Dataset(self.path, "a" if self._created else "w", format="NETCDF4") as file:
            if not self._created:
                self._create(file, variables, labels)
                self._created = True
            # read before writing: a growing dimension's size is shared by its variables
            starts = {
                dimension: len(file.dimensions[dimension]) for dimension in GROWING_DIMENSIONS
            }
            for name, (dims, values, _) in variables.items():
                start = starts[dims[0]]
                file.variables[name][start : start + len(values)] = values
            file.setncatts(netcdf_safe_attributes(attrs))

    def _create(self, file, variables: dict[str, tuple], labels: dict) -> None:
        for dimension in GROWING_DIMENSIONS:
            file.createDimension(dimension, None)
        for dimension, names in labels.items():
            file.createDimension(dimension, len(names))
            coordinate = file.createVariable(dimension, str, (dimension,))
            coordinate[:] = np.array(names, dtype=object)
        for name, (dims, values, variable_attrs) in variables.items():
            for dimension, size in zip(dims[1:], values.shape[1:], strict=True):
                if dimension not in file.dimensions:  # towline_node: no coordinate
                    file.createDimension(dimension, size)
            first = CHUNK_ROWS if dims[0] == "time" else TRENCH_CHUNK
            variable = file.createVariable(
                name,
                "f8",
                dims,
                zlib=True,
                complevel=4,
                shuffle=True,
                chunksizes=(first, *values.shape[1:]),
                fill_value=np.nan,
            )
            extra = {}
            if name not in results.COORDINATE_VARIABLES:
                # how xarray marks non-dimension coordinates, so it reads them as such
                extra["coordinates"] = "distance" if dims[0] == "time" else "trench_distance"
            variable.setncatts(netcdf_safe_attributes(variable_attrs | extra))

    def finish(self, labels: dict, attrs: dict) -> xr.Dataset:
        """The file's Dataset (opened lazily, so a long run is not read into memory)."""
        del labels
        with netCDF4.Dataset(self.path, "a") as file:
            file.setncatts(netcdf_safe_attributes(attrs))
        return open_results(self.path)


def write_error(error: Exception, path: Path) -> OSError:
    """The OSError behind a netCDF4 write failure: EROFS when the file system has become
    read-only, ENOSPC when it has no room left, else EIO with netCDF's own message."""
    try:
        status = os.statvfs(path.parent)
    except OSError:
        status = None
    if status is not None and status.f_flag & os.ST_RDONLY:
        return OSError(errno.EROFS, os.strerror(errno.EROFS), str(path))
    if status is not None and status.f_bavail == 0:
        return OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
    return OSError(errno.EIO, f"cannot write {path} ({error})")


class RunStream:
    """Receives a run's rows and stores them chunk by chunk (see the module docstring).

    Parameters
    ----------
    scenario
        The run's scenario (provenance attributes, seabed for the trench depth).
    settings
        The engine settings (provenance attributes).
    trench
        The run's :class:`ploughsim.model.trench.TrenchProfile`; its new stations are
        stored with every chunk.
    path
        NetCDF file to stream to (created or overwritten), or None to keep the chunks in
        memory.
    chunk_rows
        Rows per chunk; None: `CHUNK_ROWS`.

    Attributes
    ----------
    events : list of dict
        The run's events so far; the owner appends to it, each chunk stores it.
    """

    def __init__(self, scenario, settings, trench, path=None, chunk_rows: int | None = None):
        from ploughsim.build.terrain import build_seabed

        self.scenario, self.settings, self.trench = scenario, settings, trench
        self.sink = MemorySink() if path is None else NetcdfSink(path)
        self.path = None if path is None else Path(path)
        self.chunk_rows = CHUNK_ROWS if chunk_rows is None else chunk_rows
        self.events: list[dict] = []
        self._rows: list[dict] = []
        # rows held as columns (blocks of compiled rows, and the rows held before each)
        self._blocks: list[dict[str, np.ndarray]] = []
        self._block_rows = 0
        self._reference_mechanical = 0.0
        self._term_names: list[str] | None = None
        self._stations_stored = 0
        self._last_flush = clock.monotonic()
        source = scenario.source
        self._seabed = build_seabed(scenario.deck.seabed, None if source is None else source.parent)

    def append(self, row: dict) -> None:
        """Take one recorded row; write a chunk when one is full or due."""
        if self._term_names is None:  # the first row: the run's reference values
            self._reference_mechanical = results.mechanical_energy(row)
            self._term_names = results.share_term_names(row)
        self._rows.append(row)
        self._flush_if_due()

    def append_block(self, block: np.ndarray) -> None:
        """Take rows the compiled engine wrote (k, ``ROW_WIDTH``,
        :mod:`ploughsim.engine.reduced.row_channels`), after the rows taken before them."""
        if len(block) == 0:
            return
        columns = results.block_columns(np.array(block))  # a copy: the block is reused
        if self._term_names is None:  # the first row: the run's reference values
            first = {name: values[0] for name, values in columns.items()}
            self._reference_mechanical = results.mechanical_energy(first)
            self._term_names = []
        self._hold_rows_as_columns()
        self._blocks.append(columns)
        self._block_rows += len(block)
        self._flush_if_due()

    def _hold_rows_as_columns(self) -> None:
        if self._rows:
            self._blocks.append(results.row_columns(self._rows))
            self._block_rows += len(self._rows)
            self._rows = []

    def _flush_if_due(self) -> None:
        due = clock.monotonic() - self._last_flush > CHUNK_SECONDS
        if len(self._rows) + self._block_rows >= self.chunk_rows or due:
            self.flush()

    def flush(self, termination: str = RUNNING_TERMINATION) -> None:
        """Store the held rows and the trench's new stations as one chunk."""
        if self._blocks:
            self._hold_rows_as_columns()
            columns = {
                name: np.concatenate([block[name] for block in self._blocks])
                for name in self._blocks[0]
            }
            variables = results.column_variables(columns, self._reference_mechanical)
        else:  # rows only: as they always were
            variables = results.time_variables(self._rows, self._reference_mechanical)
        variables |= self._new_trench_stations()
        self.sink.append(variables, self._labels(), self._attributes(termination))
        self._rows, self._blocks, self._block_rows = [], [], 0
        self._last_flush = clock.monotonic()

    def finish(self, termination: str) -> xr.Dataset:
        """Store what is held, write the final attributes and return the run's Dataset."""
        self.flush(termination)
        return self.sink.finish(self._labels(), self._attributes(termination))

    def _labels(self) -> dict:
        return results.label_coordinates(self._term_names or [])

    def _attributes(self, termination: str) -> dict:
        return results.dataset_attributes(self.scenario, self.events, termination, self.settings)

    def _new_trench_stations(self) -> dict[str, tuple]:
        stations, floor = self.trench.stations_since(self._stations_stored)
        self._stations_stored = self.trench.recorded
        return results.trench_variables(
            stations, floor, self._seabed_heights(stations), self.trench.start_x
        )

    def _seabed_heights(self, stations: np.ndarray) -> np.ndarray:
        """Seabed elevation at the stations on y = 0 [m]: the compiled terrain law in one
        call for a bed it encodes (the scalar path's own law, so the same values; a route
        tow has millions of stations), else point by point."""
        table = getattr(self._seabed, "table", None)
        if table is None or table.shape[0] == 0:
            return np.array([float(self._seabed.height(float(x), 0.0)) for x in stations])
        x = np.ascontiguousarray(stations, float)
        heights, slopes_x, slopes_y = np.empty_like(x), np.empty_like(x), np.empty_like(x)
        terrain_points(table, x, np.zeros_like(x), heights, slopes_x, slopes_y)
        return heights
