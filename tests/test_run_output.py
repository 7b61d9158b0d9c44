"""Results of ``ploughsim run`` are never lost nor stale (issue 11, defects 2, 3, 4, 12 and
the long-run streaming).

Streamed output: the rows go to results.nc in chunks while the run goes, the same
variables and attributes as a run kept in memory; ``output.record_period`` decimates;
a run killed outright leaves a readable file. The result folder: checked before the
run, staged inside itself (no cross-device rename), replaced as a set, no hidden staging
folder left after a failure. Signals: SIGINT and SIGTERM stop the run as interrupted.
"""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import ploughsim
from ploughsim import cli
from ploughsim.interruption import StopRequest
from ploughsim.output import folder, plots, stream, writers
from ploughsim.simulation import record_interval

ROOT = Path(__file__).resolve().parents[1]
ONSHORE = ROOT / "examples" / "onshore_field_trial.toml"
FLAT_SAND = ROOT / "examples" / "flat_sand.toml"
SHORT = {"solver.duration": 2.0}
SUMMARY = {"note": "ok"}
#: Every step kept, so the first chunk (the sign that stepping runs) comes soon.
FAST_CHUNKS = 'record_period = "10 ms"\nplots = false'


def hidden_staging(*folders: Path) -> list[Path]:
    """Staging folders left in the given folders (there must be none)."""
    return [
        entry
        for parent in folders
        if parent.is_dir()
        for entry in parent.iterdir()
        if ".partial" in entry.name
    ]


def short_deck(tmp_path: Path, duration: str = "2 s", output: str = "") -> Path:
    """The onshore field trial, shortened, as a deck file in ``tmp_path``; ``output``:
    lines added to its ``[output]`` section."""
    lines = []
    for line in ONSHORE.read_text(encoding="utf-8").splitlines():
        lines.append(f'duration = "{duration}"' if line.startswith("duration") else line)
        if line == "[output]":
            lines.append(output)
    path = tmp_path / "short.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def onshore():
    return ploughsim.load_scenario(ONSHORE).with_changes(SHORT)


# --- streamed output -----------------------------------------------------------------


def test_streamed_results_equal_results_kept_in_memory(onshore, tmp_path, monkeypatch):
    monkeypatch.setattr(stream, "CHUNK_ROWS", 7)  # several chunks and a ragged last one
    memory = ploughsim.simulate(onshore).data
    path = tmp_path / "streamed.nc"
    streamed = ploughsim.simulate(onshore, stream_to=path)
    assert streamed.source == path
    loaded = streamed.data.load()
    for dataset in (memory, loaded):
        dataset.attrs.pop("created")
    xr.testing.assert_identical(loaded, memory)
    assert memory.sizes["time"] == 21  # 2 s at the default 0.1 s record period
    assert memory.attrs["termination"] == "completed"


def test_record_period_decimates_and_record_every_still_works(onshore):
    assert record_interval(onshore.deck) == 10  # 0.1 s over 10 ms
    every_step = onshore.with_changes({"output.record_period": 0.0})
    assert record_interval(every_step.deck) == 1
    legacy = onshore.with_changes({"output.record_period": 0.0, "solver.record_every": 4})
    assert record_interval(legacy.deck) == 4
    coarse = onshore.with_changes({"output.record_period": "0.5 s"})
    data = ploughsim.simulate(coarse).data
    np.testing.assert_allclose(np.diff(data.time.values), 0.5, atol=1e-9)


def test_streamed_write_moves_the_file_and_reads_from_its_new_place(onshore, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    results = ploughsim.simulate(onshore, stream_to=out / writers.STREAM_FILENAME)
    files = results.write(out, plots=False)
    assert files["netcdf"] == out / "results.nc"
    assert not (out / writers.STREAM_FILENAME).exists()
    assert results.source == out / "results.nc"
    assert float(results.data["tow_force"][-1]) > 0.0
    assert results.summary()["termination"] == "completed"


def start_long_run(tmp_path: Path, output) -> tuple[subprocess.Popen, Path]:
    """``ploughsim run`` of a 600 s deck keeping every step, in a child process."""
    deck = short_deck(tmp_path, "600 s", FAST_CHUNKS)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "ploughsim.cli", "run", str(deck), "--out", str(out)]
    child = subprocess.Popen([*command, "--quiet"], stdout=output, stderr=output, text=True)
    return child, out


def test_a_killed_run_leaves_a_readable_file_up_to_its_last_chunk(tmp_path):
    child, out = start_long_run(tmp_path, subprocess.DEVNULL)
    streamed = out / writers.STREAM_FILENAME
    try:
        wait_for(lambda: streamed.exists(), 120.0)
        # kill between two chunks: the file was last changed a moment ago
        wait_for(lambda: time.time() - streamed.stat().st_mtime > 0.3, 30.0)
    finally:
        child.kill()
        child.wait()
    with xr.open_dataset(streamed) as data:
        assert data.sizes["time"] > 0
        assert data.attrs["termination"] == stream.RUNNING_TERMINATION
        assert data.sizes["trench_station"] > 0
        assert np.all(np.isfinite(data["tow_force"].values))


def wait_for(condition, seconds: float) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("timed out")
        time.sleep(0.1)


def test_timeseries_csv_written_in_slices_equals_one_piece(
    synthetic_results, tmp_path, monkeypatch
):
    whole = writers.write_timeseries_csv(synthetic_results, tmp_path / "whole.csv")
    monkeypatch.setattr(writers, "CSV_ROWS", 7)
    sliced = writers.write_timeseries_csv(synthetic_results, tmp_path / "sliced.csv")
    assert sliced.read_text() == whole.read_text()


def test_plots_of_a_long_run_are_thinned_and_the_file_is_read_lazily(tmp_path):
    long = xr.Dataset(
        {"tow_force": ("time", np.arange(25_001.0)), "trench_depth": ("trench_station", np.ones(7))}
    )
    thinned = plots.thinned(long)
    assert thinned.sizes["time"] <= plots.PLOT_POINTS < long.sizes["time"]
    assert thinned.sizes["trench_station"] == 7
    writers.write_netcdf(long, tmp_path / "long.nc")
    with stream.open_results(tmp_path / "long.nc") as opened:
        assert float(opened["tow_force"][-1]) == 25_000.0
        assert not opened["tow_force"].variable._in_memory  # read when used, not kept


def test_the_csv_is_optional(synthetic_results, tmp_path):
    files = writers.write_results(
        synthetic_results, tmp_path / "out", SUMMARY, make_plots=False, timeseries_csv=False
    )
    assert "timeseries" not in files
    assert not (tmp_path / "out" / writers.TIMESERIES_FILENAME).exists()


# --- defect 2: --out on its own file system -------------------------------------------


def test_no_rename_crosses_out_of_the_result_folder(synthetic_results, tmp_path, monkeypatch):
    """The result folder is a mount point of its own: a rename between inside and outside
    it fails with EXDEV, as it would. Writing still succeeds, new folder or existing."""
    replace, rename = os.replace, os.rename
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    streamed = writers.write_netcdf(synthetic_results, elsewhere / "streamed.nc")
    for name in ("new", "existing"):
        out = tmp_path / name
        if name == "existing":
            out.mkdir()
            (out / "results.nc").write_text("older")

        def inside(path, out=out):
            path = Path(path).resolve()
            return path == out or out in path.parents

        def same_device_only(original, out=out):
            def move(source, target):
                if inside(source) != inside(target):
                    raise OSError(errno.EXDEV, "Invalid cross-device link", str(source))
                return original(source, target)

            return move

        monkeypatch.setattr(os, "replace", same_device_only(replace))
        monkeypatch.setattr(os, "rename", same_device_only(rename))
        files = writers.write_results(
            synthetic_results, out, SUMMARY, make_plots=False, netcdf_file=streamed
        )
        with xr.open_dataset(files["netcdf"]) as data:
            assert data.sizes["time"] == synthetic_results.sizes["time"]
        assert hidden_staging(out, tmp_path) == []
    assert streamed.exists()  # copied from another file system, not moved


# --- defect 3: a bad --out refused before the run; late failures in one line ------------


def test_out_that_is_a_file_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("ploughsim.simulation.simulate", None)  # must not be reached
    target = tmp_path / "results"
    target.write_text("a file")
    for out in (target, target / "below"):
        assert cli.main(["run", str(ONSHORE), "--out", str(out), "--quiet"]) == 2
        message = capsys.readouterr().err.strip()
        assert message.startswith("cannot write results: ") and "not a folder" in message
        assert "\n" not in message


@pytest.mark.parametrize(
    ("code", "text"), [(errno.EROFS, "Read-only file system"), (errno.EACCES, "Permission")]
)
def test_read_only_out_is_refused_before_the_run(tmp_path, capsys, monkeypatch, code, text):
    def refuse(*arguments, **keywords):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(folder.tempfile, "mkstemp", refuse)
    out = tmp_path / "new" / "out"
    assert cli.main(["run", str(ONSHORE), "--out", str(out), "--quiet"]) == 2
    message = capsys.readouterr().err.strip()
    assert text in message and "\n" not in message
    assert not out.exists()


def test_out_that_cannot_be_created_is_refused(capsys):
    out = Path("/proc/ploughsim-no-such-place/out")  # /proc takes no new folders, even root's
    assert cli.main(["run", str(ONSHORE), "--out", str(out), "--quiet"]) == 2
    message = capsys.readouterr().err.strip()
    assert message.startswith(f"cannot write results: cannot create {out}") and "\n" not in message


def older_result_set(out: Path) -> dict[str, str]:
    out.mkdir()
    older = {"results.nc": "older netcdf", "summary.json": "{}", "notes.txt": "mine"}
    for name, text in older.items():
        (out / name).write_text(text)
    return older


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EROFS])
def test_write_failure_at_the_end_keeps_the_older_set(tmp_path, capsys, monkeypatch, code):
    def full(*arguments, **keywords):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(writers.plots, "save_all", full)
    out = tmp_path / "out"
    older = older_result_set(out)
    deck = short_deck(tmp_path)
    assert cli.main(["run", str(deck), "--out", str(out), "--quiet"]) == cli.EXIT_OUTPUT_ERROR
    message = capsys.readouterr().err.strip()
    assert os.strerror(code) in message and "\n" not in message
    for name, text in older.items():
        assert (out / name).read_text() == text
    assert hidden_staging(out, tmp_path) == []
    with xr.open_dataset(out / writers.STREAM_FILENAME) as data:  # what was computed
        assert data.attrs["termination"] == "completed"


def test_write_failure_during_the_run_stops_it_in_one_line(tmp_path, capsys, monkeypatch):
    def full(self, *arguments, **keywords):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(stream.NetcdfSink, "append", full)
    monkeypatch.setattr(stream, "CHUNK_ROWS", 5)  # the first chunk is due while stepping
    out = tmp_path / "out"
    older = older_result_set(out)
    deck = short_deck(tmp_path)
    assert cli.main(["run", str(deck), "--out", str(out), "--quiet"]) == cli.EXIT_OUTPUT_ERROR
    captured = capsys.readouterr()
    message = captured.err.strip()
    assert "No space left on device" in message and "\n" not in message
    assert "Traceback" not in captured.out + captured.err
    assert sorted(entry.name for entry in out.iterdir()) == sorted(older)
    assert hidden_staging(out, tmp_path) == []


def test_netcdf_write_failures_get_the_systems_reason(tmp_path, monkeypatch):
    class Failing:
        def __init__(self, *arguments, **keywords):
            raise RuntimeError("NetCDF: HDF error")

    class Full:
        f_bavail, f_flag = 0, 0

    monkeypatch.setattr(stream.netCDF4, "Dataset", Failing)
    monkeypatch.setattr(stream.os, "statvfs", lambda path: Full())
    with pytest.raises(OSError) as raised:
        stream.NetcdfSink(tmp_path / "results.nc").append({}, {}, {})
    assert raised.value.errno == errno.ENOSPC

    class ReadOnly:
        f_bavail, f_flag = 9, os.ST_RDONLY

    monkeypatch.setattr(stream.os, "statvfs", lambda path: ReadOnly())
    with pytest.raises(OSError) as raised:
        stream.NetcdfSink(tmp_path / "results.nc").append({}, {}, {})
    assert raised.value.errno == errno.EROFS
    ReadOnly.f_flag = 0
    with pytest.raises(OSError, match="HDF error") as raised:
        stream.NetcdfSink(tmp_path / "results.nc").append({}, {}, {})
    assert raised.value.errno == errno.EIO


# --- defect 12: a result folder holds one run ------------------------------------------


def test_an_older_runs_report_and_plots_go_unknown_files_stay(synthetic_results, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for name in ("report.html", "tow_force.png", "timeseries.csv", "notes.txt", "mine.png"):
        (out / name).write_text("older")
    writers.write_results(synthetic_results, out, SUMMARY, make_plots=False)
    assert sorted(entry.name for entry in out.iterdir()) == [
        "mine.png",
        "notes.txt",
        "results.nc",
        "summary.json",
        "timeseries.csv",
    ]
    assert writers.foreign_files(out) == ["mine.png", "notes.txt"]
    from ploughsim.report import REPORT_FILENAME

    assert REPORT_FILENAME in writers.result_filenames()


def test_run_says_which_files_it_left_alone(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.html").write_text("older report")
    (out / "notes.txt").write_text("mine")
    deck = short_deck(tmp_path, output="plots = false")
    assert cli.main(["run", str(deck), "--out", str(out), "--quiet"]) == 0
    assert not (out / "report.html").exists()
    assert "not written by ploughsim): notes.txt" in capsys.readouterr().out


# --- defect 4: Ctrl-C and SIGTERM -------------------------------------------------------


def test_a_stop_request_ends_the_run_and_keeps_its_last_row(onshore):
    """Stopped between two record times, the run still keeps the last state it built.

    On the Python path (every step's co-simulation and row in Python): the fast loops
    build no rows between recorded instants (the test below)."""
    from ploughsim import simulation
    from ploughsim.cosimulation import exudyn_loop

    stop = StopRequest()
    original = simulation.Recorder._store

    def store_then_stop(self, row):
        original(self, row)
        if row["time"] >= 0.55 - 1e-9:
            stop.request(signal.SIGINT)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(simulation.Recorder, "_store", store_then_stop)
        patch.setattr(exudyn_loop, "ENABLED", False)
        results = ploughsim.simulate(onshore, stop=stop)
    assert results.termination == "interrupted"
    times = results.data.time.values
    assert times[-1] == pytest.approx(0.55) and times[-2] == pytest.approx(0.5)
    assert stop.exit_code == 130


def test_a_stop_request_between_rows_of_the_exudyn_fast_loop_ends_the_run_at_once(onshore):
    """The Exudyn fast loop (compiled co-simulation between recorded instants) sees a stop
    request before the next step: the run ends there, interrupted, with the rows recorded
    so far (those of the uninterrupted run), not at the next recorded instant."""
    from ploughsim.cosimulation import exudyn_loop

    stop = StopRequest()
    original = exudyn_loop.CompiledBetweenRows.__call__
    seen = []

    def step_then_stop(self, time):
        seen.append(time)
        if time >= 0.55 - 1e-9:
            stop.request(signal.SIGINT)
        return original(self, time)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(exudyn_loop.CompiledBetweenRows, "__call__", step_then_stop)
        results = ploughsim.simulate(onshore, stop=stop)
    assert results.termination == "interrupted"
    assert seen[-1] == pytest.approx(0.55)  # no step after the request
    whole = ploughsim.simulate(onshore).data
    kept = results.data.time.values
    assert kept[-1] == pytest.approx(0.5)  # the last recorded instant before 0.55
    np.testing.assert_array_equal(
        results.data.tow_force.values, whole.tow_force.values[: kept.size]
    )


def test_a_run_stopped_before_its_first_step_still_writes_a_whole_set(onshore, tmp_path):
    stop = StopRequest()
    stop.request(signal.SIGTERM)
    results = ploughsim.simulate(onshore, stream_to=tmp_path / writers.STREAM_FILENAME, stop=stop)
    assert results.data.sizes["time"] == 0 and results.termination == "interrupted"
    assert "no steps recorded" in cli._summary_table(results.summary())
    files = results.write(tmp_path)
    assert {"netcdf", "summary", "timeseries", "plot_tow_force"} <= set(files)
    assert stop.exit_code == 143


@pytest.mark.parametrize(("number", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signals_stop_the_run_and_write_what_it_computed(tmp_path, number, code):
    child, out = start_long_run(tmp_path, subprocess.PIPE)
    try:
        wait_for(lambda: (out / writers.STREAM_FILENAME).exists(), 120.0)  # stepping
        time.sleep(1.0)
        child.send_signal(number)
        stdout, stderr = child.communicate(timeout=120)
    finally:
        child.kill()
    assert child.returncode == code, stderr
    assert "SOLVER FAILED" not in stdout + stderr and "Traceback" not in stderr
    assert "termination: interrupted" in stdout
    with xr.open_dataset(out / "results.nc") as data:
        assert data.attrs["termination"] == "interrupted"
        assert data.sizes["time"] > 0
