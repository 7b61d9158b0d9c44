"""Parameter sweeps on Dask: one case per point of the Cartesian product of labelled axes.

A sweep runs a *case function* ``case_function(point) -> outputs`` at every point of the
product of its :class:`SweepAxis` values and returns one :class:`xarray.Dataset` over the
swept dimensions, in the manner of capytaine: labelled axes in, labelled results out, failed
cases marked rather than fatal, and the settings stored with the results.

Store layout (``store`` is a folder)::

    store/
        cases/case-000000-1a2b3c4d5e6f.json   one file per finished case, written atomically
        cases/case-000001-....json            (flat index in C order, SHA-256 of the point)
        sweep.nc                              the assembled Dataset, written at the end

Each case file holds ``index``, ``point``, ``status`` (``"ok"`` or ``"failed"``),
``failure_reason``, ``wall_time`` [s], ``outputs`` and ``provenance_sha256`` (of the
sweep's ``provenance``). It is strict JSON: a non-finite float
is written as ``{"float": "nan"}`` (or ``"inf"``, ``"-inf"``) and a 1-D output as
``{"dim": name, "values": [...], "coords": [...]}``.

Resume rule: a case whose file is in the store is not run again (with ``rerun_failed``, failed
ones are). A case file that names a point other than the one this sweep has at that index,
an index this sweep does not have, or other provenance (e.g. another base deck) raises
:class:`SweepStoreError`: the store belongs to another sweep. Indices are flat positions in
the product, so changing any axis's values (even appending one) invalidates the store. The
case function itself is not compared: changing its code and resuming is the caller's call.

Execution uses ``dask.distributed``: a local cluster of single-threaded worker processes
by default (the engine holds the GIL, so threads would not run cases in parallel), or an
existing cluster given by its scheduler address. Scripts that start a local cluster must
guard their entry point with ``if __name__ == "__main__":`` since workers are spawned.

Batches: each Dask task runs a *batch* of consecutive pending points, one after the other
in one worker call (:func:`batch_plan`: a fixed ``batch_size``, or by default guided
self-scheduling, large batches first and small ones last so that the workers finish
together). A worker reports each case's record as the case finishes (a Dask event), and
the client writes its case file then: the store's resume granularity stays one case, and
a case that raises is marked failed while the batch goes on. A case function may carry
state from one point of a batch to the next, e.g. a solution to warm-start from: if it
has a ``start_batch()`` method, each batch calls it once and runs its points with the
callable it returns (see :class:`ploughsim.route_assessment.node_solver.NodeCase`).
"""

from __future__ import annotations

import asyncio
import functools
import hashlib
import itertools
import json
import math
import os
import queue
import re
import tempfile
import time
import traceback
import uuid
from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import ExitStack, suppress
from dataclasses import dataclass
from datetime import UTC, datetime
from importlib.metadata import version
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ploughsim.output.atomic import FILE_MODE, write_text_atomically
from ploughsim.output.sweep_layout import CASE_VARIABLES
from ploughsim.output.writers import json_safe, netcdf_safe_attributes, write_netcdf
from ploughsim.version import __version__

CASES_FOLDER = "cases"
#: Time a local worker process is given to exit at the end of a sweep, of which Dask
#: waits 80 % before it kills the process [s].
WORKER_EXIT_TIMEOUT = 60.0
DATASET_FILENAME = "sweep.nc"

#: Dataset attributes set by the sweep itself; ``provenance`` may not set them.
BUILT_IN_ATTRIBUTES = (
    "ploughsim_version",
    "dask_version",
    "distributed_version",
    "sweep_axes",
    "case_function",
    "scheduler",
    "workers",
    "cases",
    "cases_failed",
    "cases_run",
    "created",
)

#: Guided batches: a batch takes 1/(GUIDED_SHARE x workers) of the points still to be
#: batched, so that the last batches are short and the workers end together ...
GUIDED_SHARE = 2
#: ... but never fewer points than 1/(SMALLEST_SHARE x workers) of all the pending points,
#: so that a sweep of many short cases is not cut into batches of one at its end.
SMALLEST_SHARE = 16
#: How often the client looks for an interrupt while it waits for records [s].
POLL_INTERVAL = 0.1

_CASE_FILE = re.compile(r"case-(\d+)-([0-9a-f]{12})\.json")
_TRACEBACK_FRAMES = 3

AxisValue = float | int | str
Point = dict[str, AxisValue]


class SweepStoreError(ValueError):
    """The store holds cases that do not belong to the requested sweep."""


@dataclass(frozen=True)
class SweepAxis:
    """One swept dimension.

    Parameters
    ----------
    name
        Dimension name in the Dataset and key of the point passed to the case function,
        e.g. ``"target_depth"``.
    values
        Distinct values along the axis: all real numbers or all strings.
    units
        CF-style units of the values, e.g. ``"m"``; empty for none.
    long_name
        Description for the coordinate's ``long_name`` attribute.
    """

    name: str
    values: tuple[AxisValue, ...]
    units: str = ""
    long_name: str = ""

    def __post_init__(self) -> None:
        values = tuple(v.item() if isinstance(v, np.generic) else v for v in self.values)
        if not self.name or self.name in CASE_VARIABLES:
            raise ValueError(f"axis name {self.name!r} is empty or reserved")
        if not values:
            raise ValueError(f"axis {self.name!r} has no values")
        strings = all(isinstance(v, str) for v in values)
        numbers = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
        if not (strings or numbers):
            raise ValueError(f"axis {self.name!r}: values must be all numbers or all strings")
        if numbers and not all(math.isfinite(v) for v in values):
            raise ValueError(f"axis {self.name!r}: values must be finite")
        if len({_hashable(v) for v in values}) != len(values):
            raise ValueError(f"axis {self.name!r}: values must be distinct")
        object.__setattr__(self, "values", values)

    def as_dict(self) -> dict[str, Any]:
        """The axis as plain JSON types (stored in the Dataset attributes)."""
        return {
            "name": self.name,
            "values": list(self.values),
            "units": self.units,
            "long_name": self.long_name,
        }


def _hashable(value: AxisValue) -> AxisValue:
    # 1 and 1.0 are the same point: numbers are compared and hashed as floats.
    return value if isinstance(value, str) else float(value)


def point_hash(point: Mapping[str, AxisValue]) -> str:
    """First 12 hex digits of the SHA-256 of the point's canonical JSON."""
    text = json.dumps({k: _hashable(v) for k, v in point.items()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def sweep_points(axes: Iterable[SweepAxis]) -> list[Point]:
    """All points of the product of the axes, last axis varying fastest (C order)."""
    axes = tuple(axes)
    names = [axis.name for axis in axes]
    return [
        dict(zip(names, values, strict=True))
        for values in itertools.product(*(axis.values for axis in axes))
    ]


def scenario_provenance(scenario) -> dict[str, str]:
    """Provenance attributes of a base scenario, named as in a run's Results."""
    return {
        "deck": scenario.canonical_json,
        "deck_sha256": scenario.sha256,
        "deck_source": str(scenario.source or ""),
        "deck_as_written": scenario.as_written,
    }


# --- on the worker -----------------------------------------------------------------------


def _run_case(case_function: Callable[[Point], Mapping[str, Any]], index: int, point: Point):
    """Run one case and return its record; an exception becomes a failed record."""
    start = time.perf_counter()
    try:
        # Encoding here checks the outputs on the worker, so a bad one fails only its case.
        outputs = _encode_outputs(case_function(dict(point)))
    except Exception as error:
        # Drop this frame from the traceback: the tail should show the case's own frames.
        error.__traceback__ = error.__traceback__.tb_next or error.__traceback__
        return _record(index, point, "failed", {}, failure_reason(error), start)
    return _record(index, point, "ok", outputs, "", start)


def _run_batch(case_function, cases: list[tuple[int, Point]], topic: str) -> list[dict[str, Any]]:
    """Run a batch of cases in order; each record is reported under ``topic`` as it is
    done (the client stores it then) and all of them are returned at the end."""
    start_batch = getattr(case_function, "start_batch", None)
    function = case_function if start_batch is None else start_batch()
    worker = _current_worker()
    records = []
    for index, point in cases:
        record = _run_case(function, index, point)
        if worker is not None:
            worker.log_event(topic, record)
        records.append(record)
    return records


def _current_worker():
    from distributed import get_worker

    try:
        return get_worker()
    except ValueError:  # called outside a worker (a test calling it directly)
        return None


def _record(index, point, status, outputs, reason, start: float | None) -> dict[str, Any]:
    wall_time = math.nan if start is None else time.perf_counter() - start
    return {
        "index": index,
        "point": point,
        "status": status,
        "failure_reason": reason,
        "wall_time": _encode_number(wall_time),
        "outputs": outputs,
    }


def failure_reason(error: BaseException) -> str:
    """``"Type: message"`` on the first line, then the last frames of the traceback."""
    kind = type(error)
    name = (
        kind.__qualname__
        if kind.__module__ == "builtins"
        else f"{kind.__module__}.{kind.__qualname__}"
    )
    frames = traceback.extract_tb(error.__traceback__)[-_TRACEBACK_FRAMES:]
    tail = "".join(traceback.format_list(frames)).rstrip()
    return f"{name}: {error}" + (f"\ntraceback tail:\n{tail}" if tail else "")


def _encode_number(value: float) -> float | dict[str, str]:
    # Strict JSON has no NaN or infinity; repr gives "nan", "inf", "-inf", read by float().
    return value if math.isfinite(value) else {"float": repr(value)}


def _decode_number(value: float | dict[str, str]) -> float:
    return float(value["float"]) if isinstance(value, dict) else float(value)


def _encode_outputs(outputs: Any) -> dict[str, Any]:
    if not isinstance(outputs, Mapping):
        raise TypeError(f"a case function must return a dict, got {type(outputs).__name__}")
    encoded = {}
    for name, value in outputs.items():
        if not isinstance(name, str) or not name or name in CASE_VARIABLES:
            raise ValueError(f"output name {name!r} is not a string or is reserved")
        encoded[name] = _encode_value(name, value)
    return encoded


def _encode_value(name: str, value: Any) -> Any:
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, str):
        return value
    if isinstance(value, int | float):
        return _encode_number(float(value))
    coords = None
    if isinstance(value, xr.DataArray) and value.ndim == 1:
        dim = str(value.dims[0])
        if dim in value.coords:
            coords = [c if isinstance(c, str) else float(c) for c in value[dim].values.tolist()]
        data = value.values
    elif isinstance(value, tuple) and len(value) == 2 and isinstance(value[0], str):
        dim, data = value  # xarray's (dim, values) form
    else:
        dim, data = f"{name}_index", value
    try:
        array = np.asarray(data, dtype=float)
    except (TypeError, ValueError):
        array = np.empty((0, 0))
    if array.ndim != 1:
        raise TypeError(
            f"output {name!r}: expected a number, a string or a 1-D numeric array, "
            f"got {type(value).__name__}"
        )
    entry: dict[str, Any] = {"dim": dim, "values": [_encode_number(v) for v in array.tolist()]}
    if coords is not None:
        entry["coords"] = coords
    return entry


# --- on the client -----------------------------------------------------------------------


def _case_path(cases: Path, index: int, point: Point) -> Path:
    return cases / f"case-{index:06d}-{point_hash(point)}.json"


def provenance_hash(provenance: Mapping[str, Any]) -> str:
    """SHA-256 of the provenance's canonical JSON (after conversion for NetCDF)."""
    text = json.dumps(json_safe(netcdf_safe_attributes(provenance)), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _load_store(cases: Path, points: list[Point], provenance: str) -> dict[int, dict[str, Any]]:
    """Records already in the store, checked against the requested points and provenance."""
    records: dict[int, dict[str, Any]] = {}
    advice = "use a fresh store, or resume=False to discard it"
    for path in sorted(cases.iterdir()):
        match = _CASE_FILE.fullmatch(path.name)
        if match is None:
            continue  # e.g. the temporary of a write that was interrupted
        index, digest = int(match[1]), match[2]
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
            stored_point = record["point"]
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise SweepStoreError(f"{path}: unreadable case file ({error})") from None
        if index >= len(points):
            raise SweepStoreError(
                f"{path}: case {index} (point {stored_point}) is beyond the {len(points)} "
                f"cases of this sweep; the store belongs to another sweep: {advice}"
            )
        if digest != point_hash(points[index]) or point_hash(stored_point) != digest:
            raise SweepStoreError(
                f"{path}: stored case {index} is for point {stored_point}, but case {index} of "
                f"this sweep is {points[index]}; the store belongs to another sweep: {advice}"
            )
        if record.get("provenance_sha256") != provenance:
            # Same points, other study: e.g. the base deck changed since the case was run.
            raise SweepStoreError(
                f"{path}: stored case {index} was run with other provenance (base deck or "
                f"settings) than this sweep; {advice}"
            )
        if index in records:
            raise SweepStoreError(f"{path}: case {index} is stored twice")
        records[index] = record
    return records


def _describe(function: Callable) -> str:
    if isinstance(function, functools.partial):
        keywords = ", ".join(sorted(function.keywords))
        return f"partial({_describe(function.func)}; keywords: {keywords})"
    module = getattr(function, "__module__", "")
    return f"{module}.{getattr(function, '__qualname__', repr(function))}"


def _close_local_workers(cluster) -> None:
    """Close the worker processes of our local cluster, giving each time to exit.

    The cluster's own close gives a worker 4 s before it kills it with the warning
    "Worker process still alive after 4.0 seconds, killing", which a loaded machine (many
    imports to tear down, shared cores) overruns; closed here first, they are gone by then.
    """

    async def close_all(nannies):
        await asyncio.gather(*(nanny.close(timeout=WORKER_EXIT_TIMEOUT) for nanny in nannies))

    cluster.sync(close_all, list(cluster.workers.values()))


def _unsubscribe(client, topic: str) -> None:
    # on the way out, after an interrupt too: a client that cannot reach its scheduler
    # any more must not hide the error that brought us here
    with suppress(Exception):
        client.unsubscribe_topic(topic)


def batch_plan(pending: Sequence[int], workers: int, batch_size: int | None) -> list[list[int]]:
    """The pending case indices cut into consecutive batches, in the order they are sent.

    With ``batch_size``, batches of that many cases. Without, guided self-scheduling
    (Polychronopoulos & Kuck 1987, *IEEE Trans. Computers* C-36, 1425-1439) with half its
    share per batch, as factoring takes (Hummel, Schonberg & Flynn 1992, *Commun. ACM*
    35(8), 90-101): each batch
    takes ``ceil(left / (GUIDED_SHARE * workers))`` of the ``left`` cases not yet batched,
    at least ``ceil(len(pending) / (SMALLEST_SHARE * workers))``. Dask hands the batches
    to the workers in the order they were submitted, so the long ones go first and the
    short ones fill in at the end, whatever the cases cost.
    """
    if batch_size is not None and batch_size < 1:
        raise ValueError(f"batch_size must be at least 1, got {batch_size}")
    smallest = math.ceil(len(pending) / (SMALLEST_SHARE * workers))
    batches, first = [], 0
    while first < len(pending):
        left = len(pending) - first
        size = batch_size or max(math.ceil(left / (GUIDED_SHARE * workers)), smallest)
        batches.append(list(pending[first : first + size]))
        first += size
    return batches


def _compute(
    case_function,
    points,
    pending,
    records,
    cases,
    provenance,
    *,
    workers,
    scheduler,
    progress,
    batch_size,
):
    """Run the pending cases on Dask in batches, storing each record as it arrives;
    returns run info."""
    from distributed import Client, LocalCluster  # slow import: only when needed
    from distributed.scheduler import KilledWorker
    from tqdm.auto import tqdm

    with ExitStack() as stack:
        if scheduler is None:
            cluster = stack.enter_context(
                LocalCluster(
                    n_workers=min(workers or os.cpu_count() or 1, len(pending)),
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=":0",
                )
            )
            client = stack.enter_context(Client(cluster))
        else:
            client = stack.enter_context(Client(scheduler))
        threads = client.nthreads()
        run = {"scheduler": scheduler or "local", "workers": len(threads)}
        token = uuid.uuid4().hex[:8]  # unique keys: never reuse another sweep's results
        topic = f"ploughsim-sweep-{token}"
        # Records and finished batches arrive here, from Dask's threads, in any order.
        arrivals: queue.SimpleQueue = queue.SimpleQueue()
        client.subscribe_topic(topic, lambda event: arrivals.put(("record", event[1])))
        stack.callback(_unsubscribe, client, topic)
        batches: dict[str, list[int]] = {}  # by the key of its future

        def submit(batch: list[int]):
            future = client.submit(
                _run_batch,
                case_function,
                [(i, points[i]) for i in batch],
                topic,
                key=f"sweep-{token}-{len(batches)}-{batch[0]}",
            )
            batches[future.key] = batch
            future.add_done_callback(lambda done: arrivals.put(("batch", done)))
            return future.key

        slots = sum(threads.values())
        if slots == 0 and batch_size is None:
            # a scheduler with no workers yet (they join later): guided batches cut for
            # one worker would give half the cases to the first to join; one case a task
            batch_size = 1
        plan = batch_plan(pending, max(1, slots), batch_size)
        running = {submit(batch) for batch in plan}
        bar = stack.enter_context(
            tqdm(
                total=len(points),
                initial=len(points) - len(pending),
                unit="case",
                desc="sweep",
                disable=not progress,
            )
        )
        waiting = set(pending)  # not stored yet
        failed = sum(record["status"] == "failed" for record in records.values())

        def store(record: dict[str, Any]) -> None:
            nonlocal failed
            index = record["index"]
            if index not in waiting:
                return  # sent twice: by its event and with its batch, or by a retried batch
            waiting.discard(index)
            record["provenance_sha256"] = provenance  # known on the client only
            write_text_atomically(
                _case_path(cases, index, points[index]), json.dumps(record, allow_nan=False)
            )
            records[index] = record
            failed += record["status"] == "failed"
            bar.set_postfix(failed=failed, refresh=False)
            bar.update()

        while running:
            try:
                kind, item = arrivals.get(timeout=POLL_INTERVAL)
            except queue.Empty:
                continue  # a pause in which Ctrl-C is seen
            if kind == "record":
                store(item)
                continue
            running.discard(item.key)
            batch = batches[item.key]
            try:
                batch_records = item.result()
            except KilledWorker as error:
                left = [i for i in batch if i in waiting]
                if len(batch) > 1:
                    # One of the cases took the worker process down (a crash in compiled
                    # code, memory) each time the batch ran: run those not stored one by
                    # one, so that the crashing case alone is marked.
                    running.update(submit([index]) for index in left)
                else:
                    # That is the case's failure. Other errors (cluster lost) stop the sweep.
                    reason = failure_reason(error.with_traceback(None))  # client frames: no use
                    for index in left:
                        store(_record(index, points[index], "failed", {}, reason, None))
                batch_records = []
            for record in batch_records:
                store(record)
            # Stored, so let the cluster forget it: otherwise a worker that dies later (a
            # crashing case) takes finished results with it and the scheduler recomputes them.
            item.release()
        if scheduler is None:  # only after a complete sweep: an interrupt leaves at once
            _close_local_workers(cluster)
        return run


def _kind(value: Any) -> str:
    if isinstance(value, str):
        return "string"
    return "array" if isinstance(value, dict) and "dim" in value else "number"


def _layout(value: dict[str, Any]) -> tuple[str, int, list | None]:
    return value["dim"], len(value["values"]), value.get("coords")


def _output_variable(name: str, ordered: list[dict[str, Any]]):
    """Values of one output in every case (flat index first) and its 1-D layout if any."""
    present = [
        (i, r["outputs"][name])
        for i, r in enumerate(ordered)
        if r["status"] == "ok" and name in r["outputs"]
    ]
    first_index, first = present[0]
    kind = _kind(first)
    layout = _layout(first) if kind == "array" else None
    if kind == "array":
        values = np.full((len(ordered), layout[1]), np.nan)
    else:
        values = np.full(len(ordered), "" if kind == "string" else np.nan, dtype=object)
    for i, value in present:
        if _kind(value) != kind or (kind == "array" and _layout(value) != layout):
            raise ValueError(
                f"output {name!r}: case {i} gives another kind of value, dimension, length or "
                f"coordinates than case {first_index}; an output must keep its form in every case"
            )
        if kind == "array":
            values[i] = [_decode_number(v) for v in value["values"]]
        else:
            values[i] = value if kind == "string" else _decode_number(value)
    return values.astype(str if kind == "string" else float), layout


def _assemble(axes, records, output_attributes) -> xr.Dataset:
    """The Dataset of all records (every index present), outputs NaN where a case failed."""
    shape = tuple(len(axis.values) for axis in axes)
    dims = tuple(axis.name for axis in axes)
    ordered = [records[i] for i in range(math.prod(shape))]
    coords: dict[str, Any] = {
        axis.name: (
            axis.name,
            np.asarray(axis.values),
            {k: v for k, v in (("units", axis.units), ("long_name", axis.long_name)) if v},
        )
        for axis in axes
    }
    data_vars: dict[str, Any] = {}
    layouts: dict[str, tuple] = {}  # dimension of 1-D outputs -> (length, coordinates)
    names = dict.fromkeys(n for r in ordered if r["status"] == "ok" for n in r["outputs"])
    for name in names:
        values, layout = _output_variable(name, ordered)
        extra: tuple[str, ...] = ()
        if layout is not None:
            dim, length, labels = layout
            if dim in dims or layouts.setdefault(dim, (length, labels)) != (length, labels):
                raise ValueError(f"output {name!r}: its dimension {dim!r} clashes with another")
            if labels is not None:
                coords[dim] = (dim, np.asarray(labels))
            extra = (dim,)
        attrs = dict((output_attributes or {}).get(name, {}))
        data_vars[name] = (dims + extra, values.reshape(shape + values.shape[1:]), attrs)
    per_case = {
        "status": {"long_name": "case outcome: ok or failed"},
        "failure_reason": {"long_name": "exception type and message, traceback tail; empty if ok"},
        "wall_time": {"units": "s", "long_name": "wall time of the case"},
    }
    for name, attrs in per_case.items():
        values = [r[name] for r in ordered]
        if name == "wall_time":
            values = [_decode_number(v) for v in values]
        data_vars[name] = (dims, np.asarray(values).reshape(shape), attrs)
    return xr.Dataset(data_vars, coords)


def write_dataset(dataset: xr.Dataset, path: Path) -> None:
    """Write NetCDF to a temporary sibling and rename it onto ``path``."""
    # netCDF4 needs a file name, not a stream, so atomic_file's handle cannot be used.
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        write_netcdf(dataset, temporary)
        with open(temporary, "rb") as stream:
            os.fsync(stream.fileno())
        os.chmod(temporary, FILE_MODE)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def run_sweep(
    case_function: Callable[[Point], Mapping[str, Any]],
    axes: Iterable[SweepAxis],
    *,
    store: str | os.PathLike[str],
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    resume: bool = True,
    rerun_failed: bool = False,
    provenance: Mapping[str, Any] | None = None,
    output_attributes: Mapping[str, Mapping[str, str]] | None = None,
    batch_size: int | None = None,
) -> xr.Dataset:
    """Run ``case_function`` at every point of the product of ``axes`` and label the results.

    Parameters
    ----------
    case_function
        ``case_function(point) -> outputs``: ``point`` maps each axis name to a value;
        ``outputs`` maps output names to numbers, strings or small 1-D numeric arrays
        (an :class:`xarray.DataArray`, a ``(dim, values)`` tuple, or a plain array whose
        dimension is then ``<name>_index``). It runs in worker processes, so it must be a
        picklable top-level function or a :func:`functools.partial` of one (or an
        instance of a top-level class). With a ``start_batch()`` method, each batch runs
        its points, in order, with the callable that method returns (see the module
        docstring).
    axes
        The swept dimensions, in the order of the Dataset's dimensions.
    store
        Folder for the case files and ``sweep.nc`` (created if missing); see the module
        docstring for the layout.
    workers
        Worker processes of the local cluster; default one per CPU, never more than
        the cases to run. Not allowed with ``scheduler``.
    scheduler
        Address of an existing Dask scheduler, e.g. ``"tcp://10.0.0.5:8786"``, to run on
        instead of a local cluster.
    progress
        Show a progress bar with the count and an estimate of the remaining time.
    resume
        Keep the cases already in the store and run only the missing ones; with ``False``
        the store's case files and ``sweep.nc`` are deleted first.
    rerun_failed
        When resuming, run the stored failed cases again (e.g. after a fix).
    provenance
        Attributes merged into the Dataset, e.g. :func:`scenario_provenance` of the base
        scenario; values that NetCDF cannot hold are stored as JSON text. Stored cases are
        reused only under the same provenance, so keep it to what defines the cases (the
        base deck, settings), not timestamps.
    output_attributes
        Variable attributes per output name, e.g. ``{"tow_force": {"units": "N"}}``.
    batch_size
        Cases per Dask task; default guided batches (:func:`batch_plan`) for the worker
        threads the cluster has when the sweep starts (one case a task if it has none
        yet). ``1`` sends every case as a task of its own. Cases of a batch run one after
        the other in one worker call, each still stored as it finishes.

    Returns
    -------
    xarray.Dataset
        Over the axes' dimensions (coordinates with their ``units`` and ``long_name``):
        one variable per output (NaN, or ``""`` for strings, where a case failed),
        ``status`` (``"ok"``/``"failed"``), ``failure_reason`` and ``wall_time`` [s].
        Attributes: package, dask and distributed versions, the axes (JSON), the case
        function, the scheduler and number of workers of this run, case counts, creation
        time, and ``provenance``. The same Dataset is written to ``store/sweep.nc``.

    Raises
    ------
    SweepStoreError
        If the store holds a case of another sweep (see the resume rule).
    KeyboardInterrupt
        If interrupted; the cases finished until then stay in the store.

    Errors of the cluster itself (scheduler lost, a case function the workers cannot
    import) stop the sweep too. A case that kills its worker process is retried on
    another worker and marked failed after ``distributed.scheduler.allowed-failures``
    deaths (Dask's ``KilledWorker``).
    """
    axes = tuple(axes)
    if len({axis.name for axis in axes}) != len(axes):
        raise ValueError("axis names must be distinct")
    if scheduler is not None and workers is not None:
        raise ValueError("workers sets the size of a local cluster; omit it with scheduler")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    if batch_size is not None and batch_size < 1:
        raise ValueError(f"batch_size must be at least 1, got {batch_size}")
    if clash := sorted(set(provenance or {}) & set(BUILT_IN_ATTRIBUTES)):
        raise ValueError(f"provenance must not set the sweep's own attributes {clash}")
    store = Path(store)
    cases = store / CASES_FOLDER
    cases.mkdir(parents=True, exist_ok=True)
    if not resume:
        for path in [*cases.iterdir(), store / DATASET_FILENAME]:
            if path.name == DATASET_FILENAME or _CASE_FILE.fullmatch(path.name):
                path.unlink(missing_ok=True)
    points = sweep_points(axes)
    provenance = dict(provenance or {})
    provenance_digest = provenance_hash(provenance)
    records = _load_store(cases, points, provenance_digest)
    if rerun_failed:
        records = {i: r for i, r in records.items() if r["status"] == "ok"}
    pending = [i for i in range(len(points)) if i not in records]
    run = {"scheduler": "", "workers": 0}  # every case came from the store
    if pending:
        run = _compute(
            case_function,
            points,
            pending,
            records,
            cases,
            provenance_digest,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
            batch_size=batch_size,
        )

    dataset = _assemble(axes, records, output_attributes)
    built_in = {
        "ploughsim_version": __version__,
        "dask_version": version("dask"),
        "distributed_version": version("distributed"),
        "sweep_axes": json.dumps([axis.as_dict() for axis in axes]),
        "case_function": _describe(case_function),
        **run,
        "cases": len(points),
        "cases_failed": int(np.sum(dataset["status"].values == "failed")),
        "cases_run": len(pending),
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
    }
    # Converted once here so that the returned Dataset equals the file read back.
    attrs = {"title": "ploughsim parameter sweep", **provenance, **built_in}
    dataset.attrs = netcdf_safe_attributes(attrs)
    write_dataset(dataset, store / DATASET_FILENAME)
    return dataset


#: Local Dask workers a study starts when given neither a count nor a scheduler.
DEFAULT_STUDY_WORKERS = 2


@dataclass(frozen=True)
class StudyRun:
    """Where and how one study's sweeps run, shared by every study command.

    Attributes
    ----------
    store
        The study's folder: case store, ``sweep.nc`` and plots.
    workers, scheduler, progress, resume
        As for :func:`run_sweep`.
    provenance
        The deck's provenance (:func:`scenario_provenance`), the study's name and settings.
    output_attributes
        Units and long names of the case outputs.
    """

    store: Path
    workers: int | None
    scheduler: str | None
    progress: bool
    resume: bool
    provenance: Mapping[str, Any]
    output_attributes: Mapping[str, Mapping[str, str]]

    @classmethod
    def prepare(
        cls,
        study: str,
        base,
        settings: Mapping[str, Any],
        output_attributes: Mapping[str, Mapping[str, str]],
        store: str | Path | None = None,
        workers: int | None = None,
        scheduler: str | None = None,
        progress: bool = True,
        resume: bool = True,
    ) -> StudyRun:
        """The run of ``study`` on the scenario ``base``; default store
        ``<output directory>/study_<study>``, :data:`DEFAULT_STUDY_WORKERS` local workers."""
        return cls(
            Path(store) if store is not None else base.output_directory() / f"study_{study}",
            (workers or DEFAULT_STUDY_WORKERS) if scheduler is None else workers,
            scheduler,
            progress,
            resume,
            {
                **scenario_provenance(base),
                "study": study,
                "study_settings": json.dumps(dict(settings), sort_keys=True),
            },
            output_attributes,
        )

    def sweep(
        self,
        case_function: Callable[[Point], Mapping[str, Any]],
        axes: Sequence[SweepAxis],
        store: Path | None = None,
        workers: int | None = None,
    ) -> xr.Dataset:
        """:func:`run_sweep` of ``case_function`` over ``axes`` in this study's store (or a
        sub-store) with this study's cluster (or ``workers`` local workers)."""
        return run_sweep(
            case_function,
            axes,
            store=self.store if store is None else store,
            workers=self.workers if workers is None or self.scheduler is not None else workers,
            scheduler=self.scheduler,
            progress=self.progress,
            resume=self.resume,
            provenance=self.provenance,
            output_attributes=self.output_attributes,
        )
