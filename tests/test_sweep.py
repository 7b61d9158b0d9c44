"""Parameter sweeps on Dask: values, failure marking, resume, the store and its checks.

The case functions are top-level functions of this module: they run in worker processes,
which import them by name. Calls are counted with files, since workers do not share memory.
One local cluster is shared by the module (starting one takes seconds); one test goes
through ``workers=1`` to cover the local-cluster path of ``run_sweep``.
"""

from __future__ import annotations

import _thread
import functools
import json
import math
import os
import threading
import time

import numpy as np
import pytest
import xarray as xr

from ploughsim.studies import SweepAxis, SweepStoreError, run_sweep, sweep_points
from ploughsim.studies.sweep import CASES_FOLDER, DATASET_FILENAME, point_hash

DEPTH = SweepAxis("target_depth", [1.0, 1.5, 2.0], "m", "target trench depth")
SOIL = SweepAxis("soil", ["loose", "dense"], long_name="sand density")
STIFFNESS = {"loose": 10.0, "dense": 25.0}


def analytic_case(point):
    """Cheap stand-in for a plough run: a tow force, a label and a three-point profile."""
    depth, soil = point["target_depth"], point["soil"]
    return {
        "tow_force": STIFFNESS[soil] * depth**3 + 5.0,
        "regime": f"{soil}-{depth:g}",
        "depth_profile": ("station", depth * np.array([0.5, 1.0, 0.75])),
    }


def failing_case(point):
    if point["target_depth"] == 1.5 and point["soil"] == "dense":
        raise ValueError("no equilibrium: the plough rides out")
    if point["target_depth"] == 2.0 and point["soil"] == "loose":
        return [1.0, 2.0]  # not a dict of outputs
    return analytic_case(point)


#: Longest a held case waits for its release file [s] (a test that fails to release it
#: must not leave the shared cluster's workers busy for ever).
HOLD_LIMIT = 60.0


def slow_to_exit_case(point):
    """A case whose worker process takes 4.5 s to tear down (as on a loaded machine)."""
    import atexit

    atexit.register(time.sleep, 4.5)
    return {"square": float(point["index"]) ** 2}


def counted_case(point, counter, slow_from=math.inf, release=None):
    """Append the point to the counter file, then compute; slow from index ``slow_from``.

    With ``release`` (a path), the slow cases wait until that file exists instead of
    sleeping 2 s: they cannot finish before the test has done what it waits for.
    """
    with open(counter, "a", encoding="utf-8") as stream:
        stream.write(json.dumps(point) + "\n")
    if "index" not in point:
        return analytic_case(point)
    if point["index"] >= slow_from and release is not None:
        deadline = time.monotonic() + HOLD_LIMIT
        while not os.path.exists(release) and time.monotonic() < deadline:
            time.sleep(0.01)
    else:
        time.sleep(2.0 if point["index"] >= slow_from else 0.02)
    return {"square": float(point["index"]) ** 2, "infinite": math.inf}


def calls(counter) -> list[dict]:
    if not os.path.exists(counter):
        return []
    with open(counter, encoding="utf-8") as stream:
        return [json.loads(line) for line in stream]


def test_two_dimensional_sweep_gives_the_function_at_every_coordinate(scheduler, tmp_path):
    result = run_sweep(
        analytic_case,
        [DEPTH, SOIL],
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
        output_attributes={"tow_force": {"units": "N", "long_name": "tow force"}},
    )
    assert result["tow_force"].dims == ("target_depth", "soil")
    assert result["depth_profile"].dims == ("target_depth", "soil", "station")
    assert result["target_depth"].values.tolist() == [1.0, 1.5, 2.0]
    assert result["soil"].values.tolist() == ["loose", "dense"]
    assert result["target_depth"].attrs == {"units": "m", "long_name": "target trench depth"}
    assert result["soil"].attrs == {"long_name": "sand density"}
    assert result["tow_force"].attrs["units"] == "N"
    for point in sweep_points([DEPTH, SOIL]):
        expected = analytic_case(point)
        case = result.sel(point)
        assert float(case["tow_force"]) == expected["tow_force"]
        assert str(case["regime"].values) == expected["regime"]
        np.testing.assert_array_equal(case["depth_profile"], expected["depth_profile"][1])
        assert str(case["status"].values) == "ok"
        assert str(case["failure_reason"].values) == ""
        assert float(case["wall_time"]) >= 0.0
    assert result.attrs["cases"] == 6 and result.attrs["cases_failed"] == 0
    assert json.loads(result.attrs["sweep_axes"])[0]["values"] == [1.0, 1.5, 2.0]
    assert result.attrs["case_function"].endswith("analytic_case")
    assert result.attrs["scheduler"] == scheduler and result.attrs["workers"] == 2
    assert result.attrs["dask_version"] and result.attrs["ploughsim_version"]


def test_a_case_that_raises_is_marked_failed_and_the_others_are_kept(scheduler, tmp_path):
    result = run_sweep(
        failing_case, [DEPTH, SOIL], store=tmp_path, scheduler=scheduler, progress=False
    )
    raised = result.sel(target_depth=1.5, soil="dense")
    assert str(raised["status"].values) == "failed"
    reason = str(raised["failure_reason"].values)
    assert reason.startswith("ValueError: no equilibrium: the plough rides out\n")
    assert "in failing_case" in reason and "_run_case" not in reason  # the case's frames
    assert np.isnan(float(raised["tow_force"])) and str(raised["regime"].values) == ""
    assert np.isnan(raised["depth_profile"]).all()
    returned_list = result.sel(target_depth=2.0, soil="loose")
    assert str(returned_list["status"].values) == "failed"
    assert str(returned_list["failure_reason"].values).startswith("TypeError: a case function")
    ok = result["status"] == "ok"
    assert int(ok.sum()) == 4 and result.attrs["cases_failed"] == 2
    assert (result["tow_force"].isnull() == ~ok).all()  # NaN exactly where failed
    stored = json.loads(
        next((tmp_path / CASES_FOLDER).glob("case-000003-*.json")).read_text(encoding="utf-8")
    )
    assert stored["status"] == "failed" and stored["failure_reason"] == reason

    # After a fix, rerun_failed runs the failed cases only.
    counter = tmp_path / "calls.txt"
    fixed = functools.partial(counted_case, counter=counter)
    run_sweep(
        fixed,
        [DEPTH, SOIL],
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
        rerun_failed=True,
    )
    assert sorted(c["target_depth"] for c in calls(counter)) == [1.5, 2.0]


def test_an_interrupted_sweep_resumes_with_the_missing_cases_only(scheduler, tmp_path):
    axis = SweepAxis("index", list(range(6)))
    store = tmp_path / "store"
    first_counter, second_counter = tmp_path / "first.txt", tmp_path / "second.txt"
    # Cases 3 to 5 are held until the interrupt has arrived, so the sweep cannot finish
    # first however slowly the watcher thread is scheduled on a loaded machine.
    release = tmp_path / "release"

    def interrupt_after_two_cases():
        # Ctrl-C at the client while the slow cases run on the workers.
        deadline = time.monotonic() + HOLD_LIMIT
        while time.monotonic() < deadline:
            if len(list((store / CASES_FOLDER).glob("case-*.json"))) >= 2:
                _thread.interrupt_main()
                return
            time.sleep(0.01)

    watcher = threading.Thread(target=interrupt_after_two_cases, daemon=True)
    watcher.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run_sweep(
                functools.partial(
                    counted_case, counter=first_counter, slow_from=3, release=release
                ),
                [axis],
                store=store,
                scheduler=scheduler,
                progress=False,
            )
    finally:
        release.touch()  # the held cases end; the workers are free for the resume
    watcher.join()
    stored = sorted((store / CASES_FOLDER).glob("case-*.json"))
    assert 2 <= len(stored) < 6
    assert not (store / DATASET_FILENAME).exists()

    result = run_sweep(
        functools.partial(counted_case, counter=second_counter),
        [axis],
        store=store,
        scheduler=scheduler,
        progress=False,
    )
    stored_indices = {json.loads(p.read_text(encoding="utf-8"))["index"] for p in stored}
    assert sorted(c["index"] for c in calls(second_counter)) == sorted(
        set(range(6)) - stored_indices
    )
    assert result["square"].values.tolist() == [float(i * i) for i in range(6)]
    assert result.attrs["cases_run"] == 6 - len(stored)
    assert np.isinf(result["infinite"]).all()  # non-finite outputs survive the JSON store

    # Cases missing from the store for any reason are rerun, and nothing else.
    for path in sorted((store / CASES_FOLDER).glob("case-00000[14]-*.json")):
        path.unlink()
    third_counter = tmp_path / "third.txt"
    again = run_sweep(
        functools.partial(counted_case, counter=third_counter),
        [axis],
        store=store,
        scheduler=scheduler,
        progress=False,
    )
    assert sorted(c["index"] for c in calls(third_counter)) == [1, 4]
    xr.testing.assert_equal(again.drop_vars("wall_time"), result.drop_vars("wall_time"))


def test_store_holds_one_json_file_per_case_and_sweep_nc_reopens_equal(scheduler, tmp_path):
    result = run_sweep(
        analytic_case,
        [DEPTH, SOIL],
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
        provenance={"deck_sha256": "abc123", "study": {"name": "depth and soil"}},
    )
    files = sorted((tmp_path / CASES_FOLDER).iterdir())
    points = sweep_points([DEPTH, SOIL])
    assert [f.name for f in files] == [
        f"case-{i:06d}-{point_hash(p)}.json" for i, p in enumerate(points)
    ]
    for index, path in enumerate(files):
        # Strict JSON: no NaN or Infinity tokens.
        record = json.loads(path.read_text(encoding="utf-8"), parse_constant=pytest.fail)
        assert record["index"] == index and record["point"] == points[index]
        assert record["status"] == "ok"
    assert result.attrs["deck_sha256"] == "abc123"
    assert json.loads(result.attrs["study"]) == {"name": "depth and soil"}
    with xr.open_dataset(tmp_path / DATASET_FILENAME) as reopened:
        xr.testing.assert_identical(reopened.load(), result)


def test_a_stored_case_for_another_point_is_refused(scheduler, tmp_path):
    run_sweep(analytic_case, [DEPTH, SOIL], store=tmp_path, scheduler=scheduler, progress=False)
    before = sorted(p.read_bytes() for p in (tmp_path / CASES_FOLDER).iterdir())
    moved = SweepAxis("target_depth", [1.0, 1.5, 2.5], "m")
    with pytest.raises(SweepStoreError, match=r"stored case 4 is for point .*'target_depth': 2.0"):
        run_sweep(analytic_case, [moved, SOIL], store=tmp_path, scheduler=scheduler)
    shorter = SweepAxis("target_depth", [1.0, 1.5], "m")
    with pytest.raises(SweepStoreError, match="beyond the 4 cases of this sweep"):
        run_sweep(analytic_case, [shorter, SOIL], store=tmp_path, scheduler=scheduler)
    with pytest.raises(SweepStoreError, match="other provenance"):
        run_sweep(
            analytic_case,
            [DEPTH, SOIL],
            store=tmp_path,
            scheduler=scheduler,
            provenance={"deck_sha256": "another deck"},
        )
    assert sorted(p.read_bytes() for p in (tmp_path / CASES_FOLDER).iterdir()) == before
    # Starting over is explicit.
    result = run_sweep(
        analytic_case,
        [moved, SOIL],
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
        resume=False,
    )
    assert result.attrs["cases_run"] == 6
    assert float(result["tow_force"].sel(target_depth=2.5, soil="loose")) == 10 * 2.5**3 + 5


def test_one_worker_uses_a_local_cluster_of_its_own(tmp_path):
    result = run_sweep(analytic_case, [DEPTH, SOIL], store=tmp_path, workers=1, progress=False)
    assert result.attrs["scheduler"] == "local" and result.attrs["workers"] == 1
    assert float(result["tow_force"].sel(target_depth=2.0, soil="dense")) == 25 * 8.0 + 5
    # Everything is in the store now: no cluster is started, nothing runs.
    again = run_sweep(analytic_case, [DEPTH, SOIL], store=tmp_path, workers=1, progress=False)
    assert again.attrs["cases_run"] == 0 and again.attrs["workers"] == 0
    xr.testing.assert_equal(again, result)


def test_bad_axes_and_arguments_are_refused_before_anything_runs(tmp_path):
    with pytest.raises(ValueError, match="distinct"):
        SweepAxis("speed", [0.1, 0.1])
    with pytest.raises(ValueError, match="all numbers or all strings"):
        SweepAxis("speed", [0.1, "fast"])
    with pytest.raises(ValueError, match="reserved"):
        SweepAxis("status", ["a"])
    with pytest.raises(ValueError, match="omit it with scheduler"):
        run_sweep(analytic_case, [DEPTH], store=tmp_path, workers=2, scheduler="tcp://x:1")
    with pytest.raises(ValueError, match="own attributes"):
        run_sweep(analytic_case, [DEPTH], store=tmp_path, provenance={"workers": 3})
    assert point_hash({"a": 1}) == point_hash({"a": 1.0}) != point_hash({"a": 2.0})


def test_a_local_cluster_closes_without_killing_its_workers(tmp_path):
    # Dask kills a worker still alive 4 s into its close, with a warning from its nanny.
    import logging

    class Collect(logging.Handler):
        def emit(self, record):
            messages.append(record.getMessage())

    messages: list[str] = []
    handler = Collect(logging.WARNING)
    nanny_logger = logging.getLogger("distributed.nanny")
    nanny_logger.addHandler(handler)
    try:
        axis = SweepAxis("index", [0])
        result = run_sweep(slow_to_exit_case, [axis], store=tmp_path, workers=1, progress=False)
    finally:
        nanny_logger.removeHandler(handler)
    assert result["square"].values.tolist() == [0.0]
    assert not [message for message in messages if "killing" in message]


# --- batches ------------------------------------------------------------------------------


def test_batch_plan_cuts_the_pending_cases_into_consecutive_batches():
    from ploughsim.studies.sweep import batch_plan

    pending = [0, 1, 2, 4, 5, 7, 8, 9, 10, 11]  # 3 and 6 are already stored
    assert batch_plan(pending, 2, 4) == [[0, 1, 2, 4], [5, 7, 8, 9], [10, 11]]
    guided = batch_plan(list(range(337)), 2, None)
    assert [i for batch in guided for i in batch] == list(range(337))  # all, in order, once
    sizes = [len(batch) for batch in guided]
    # guided: a quarter of what is left (2 workers), never under 337 / 32 -> 11, so the
    # long batches go first and the last ones are short
    assert sizes[:3] == [85, 63, 48] and sizes == sorted(sizes, reverse=True)
    assert min(sizes[:-1]) == 11 and sizes[-1] <= 11
    assert batch_plan([0, 1, 2], 2, None) == [[0], [1], [2]]
    with pytest.raises(ValueError, match="batch_size must be at least 1"):
        batch_plan(pending, 2, 0)


@pytest.mark.parametrize("batch_size", [None, 4, 6])
def test_batches_give_the_results_of_one_case_per_task(scheduler, tmp_path, batch_size):
    # failing_case raises in one case and returns a bad value in another: inside a batch
    # both are marked failed and the cases after them in the batch still run
    common = {"scheduler": scheduler, "progress": False}
    single = run_sweep(
        failing_case, [DEPTH, SOIL], store=tmp_path / "single", batch_size=1, **common
    )
    batched = run_sweep(
        failing_case, [DEPTH, SOIL], store=tmp_path / "batched", batch_size=batch_size, **common
    )
    assert batched.attrs["cases_failed"] == 2 and int((batched["status"] == "ok").sum()) == 4
    assert ((batched["failure_reason"] != "") == (batched["status"] == "failed")).all()
    # the cases are independent: bit for bit the same, failure reasons included
    xr.testing.assert_equal(batched.drop_vars("wall_time"), single.drop_vars("wall_time"))


class ChainCase:
    """A case function with state along a batch: each point gives the index of the point
    the same batch ran before it (-1 for a batch's first)."""

    def start_batch(self):
        previous = [-1]

        def case(point):
            before, previous[0] = previous[0], point["index"]
            if point["index"] == 4:
                raise RuntimeError("case 4 fails; the batch goes on")
            return {"previous": float(before)}

        return case

    def __call__(self, point):
        return self.start_batch()(point)


def test_a_batch_carries_its_case_function_state_from_point_to_point(scheduler, tmp_path):
    axis = SweepAxis("index", list(range(7)))
    result = run_sweep(
        ChainCase(), [axis], store=tmp_path, scheduler=scheduler, progress=False, batch_size=3
    )
    # batches [0 1 2] [3 4 5] [6]: state carried inside a batch, fresh at each batch's start,
    # and kept over the failing case 4 (its point was seen before it raised)
    previous = result["previous"].values
    np.testing.assert_array_equal(previous, [-1, 0, 1, -1, np.nan, 4, -1])
    assert str(result["status"].values[4]) == "failed"
    assert str(result["failure_reason"].values[4]).startswith("RuntimeError: case 4 fails")


def test_an_interrupt_inside_a_batch_keeps_the_cases_the_batch_finished(scheduler, tmp_path):
    """One batch of six cases: the first three finish, the others are held; an interrupt
    then finds the finished cases in the store (each stored as it finished, not with its
    batch), and the resume runs the other three only."""
    axis = SweepAxis("index", list(range(6)))
    store = tmp_path / "store"
    first_counter, second_counter = tmp_path / "first.txt", tmp_path / "second.txt"
    release = tmp_path / "release"

    def interrupt_after_three_cases():
        deadline = time.monotonic() + HOLD_LIMIT
        while time.monotonic() < deadline:
            if len(list((store / CASES_FOLDER).glob("case-*.json"))) >= 3:
                _thread.interrupt_main()
                return
            time.sleep(0.01)

    watcher = threading.Thread(target=interrupt_after_three_cases, daemon=True)
    watcher.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run_sweep(
                functools.partial(
                    counted_case, counter=first_counter, slow_from=3, release=release
                ),
                [axis],
                store=store,
                scheduler=scheduler,
                progress=False,
                batch_size=6,
            )
    finally:
        release.touch()
    watcher.join()
    stored = {json.loads(p.read_text())["index"] for p in (store / CASES_FOLDER).glob("*.json")}
    assert stored == {0, 1, 2}  # case 3 is held until after the interrupt
    result = run_sweep(
        functools.partial(counted_case, counter=second_counter),
        [axis],
        store=store,
        scheduler=scheduler,
        progress=False,
        batch_size=6,
    )
    assert sorted(c["index"] for c in calls(second_counter)) == [3, 4, 5]
    assert result["square"].values.tolist() == [float(i * i) for i in range(6)]


def crashing_case(point):
    """Case 2 takes its worker process down, as a crash in compiled code would."""
    if point["index"] == 2:
        os._exit(13)
    return {"square": float(point["index"]) ** 2}


def test_a_case_that_kills_its_worker_inside_a_batch_fails_alone(tmp_path):
    import dask

    # Dask retries a task whose worker died; with no retries the test needs two deaths:
    # the batch's, then the crashing case's alone (the batch's other cases rerun singly).
    # One task at a time on the worker: Dask counts a death against every task the worker
    # holds, so a case queued behind the crashing one would be marked killed too.
    config = {
        "distributed.scheduler.allowed-failures": 0,
        "distributed.scheduler.worker-saturation": 1.0,
    }
    with dask.config.set(config):
        result = run_sweep(
            crashing_case,
            [SweepAxis("index", list(range(5)))],
            store=tmp_path,
            workers=1,
            progress=False,
            batch_size=5,
        )
    status = result["status"].values.tolist()
    assert status == ["ok", "ok", "failed", "ok", "ok"]
    assert "KilledWorker" in str(result["failure_reason"].values[2])
    assert result["square"].values[[0, 1, 3, 4]].tolist() == [0.0, 1.0, 9.0, 16.0]
