"""A route-scale tow on the compiled engine's fast path: wall time, memory and output size.

Issue 13's case: the 180 t pipeline plough of examples/sandwaves.toml towed LENGTH (default
10 km) at 300 m/h over a field of its sandwaves (the example's 40 m x 1 m train, 60 %
stoss side, from x = 25 m with its 20 m taper, repeated without end along the route), on
the compiled engine (``solver.engine = "compiled"``) at a 20 ms step, streamed to a
NetCDF file as ``ploughsim run`` does. The record period is 1 s: 0.4 m of tow between two
rows at 300 m/h, 50 steps; a 40 m sandwave is then 480 rows, and the pitch and load
response to a wave (over about one plough length, 10-15 m) is resolved with 100 rows or
more, while 10 km stays 120,000 rows (about 50 MB of NetCDF before compression). The
trench profile keeps every station the share cut (one a step).

It prints, with the load average before and after (2 shared cores): the wall time of the
run (the run start included: steady solve and model), the real-time factor, the peak
resident memory of this process (``resource.getrusage``, the run and its final write
included), the size of the results file, and for a shorter ``--length`` the wall time
extrapolated to 10 km at the measured rate past the run start.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/long_tow.py [--length 500] \\
        [--step 0.02] [--record-period 1] [--keep FOLDER]

``--short`` instead times the fast path on benchmarks/compiled_engine_speed.py's 60 s
sandwave case (20 ms) at record periods of 0.1 s and 1 s, two runs each, split into its
compiled calls and the rest, against the engine's floor (the same steps in one compiled
call with no co-simulation).

The first use compiles the engine (about a minute); a short warm-up run does that before
the timed run.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import ploughsim

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "examples" / "sandwaves.toml"
#: The tow speed of issue 13 [m/h].
SPEED = 300.0
#: The route of issue 13 [m].
ROUTE = 10_000.0
#: The example's sandwave train, repeated along the whole route (no end).
FIELD = [{"wavelength": 40.0, "height": 1.0, "asymmetry": 0.6, "start": 25.0, "taper": 20.0}]


def load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def scenario(length: float, step: float, record_period: float):
    """The sandwave deck set to a tow of ``length`` [m] at `SPEED` on the compiled engine."""
    duration = length / (SPEED / 3600.0)
    return ploughsim.load_scenario(DECK).with_changes(
        {
            "seabed.sandwaves": FIELD,
            "vessel.speed": f"{SPEED} m/h",
            "solver.engine": "compiled",
            "solver.time_step": f"{step} s",
            "solver.duration": f"{duration} s",
            "output.record_period": f"{record_period} s",
        }
    )


def short_runs() -> None:
    """The fast path's real-time factors on the 60 s sandwave case (see the docstring)."""
    from compiled_engine_speed import CASES, Timings, compiled_floor

    from ploughsim.engine.reduced.plough import ReducedPlough

    print(load())
    timings = Timings()
    timings.install()  # times the compiled calls
    engines = []
    block = ReducedPlough.co_simulated_steps

    def kept(engine, *arguments):
        engines.append(engine)
        return block(engine, *arguments)

    ReducedPlough.co_simulated_steps = kept
    deck, changes = CASES["sandwaves"]
    case = ploughsim.load_scenario(ROOT / deck).with_changes(
        {**changes, "solver.duration": "60 s", "solver.time_step": "0.02 s"}
    )
    case = case.with_changes({"solver.engine": "compiled"})
    ploughsim.simulate(case.with_changes({"solver.duration": "1 s"}))  # compile or load
    for period in (0.1, 1.0):
        for _ in range(2):
            timings.advance = 0.0
            start = time.perf_counter()
            ploughsim.simulate(case.with_changes({"output.record_period": f"{period} s"}))
            wall = time.perf_counter() - start
            print(
                f"sandwaves 60 s, 20 ms, record period {period:g} s: fast path full run "
                f"{wall:.3f} s {60 / wall:.0f}x, its compiled calls {timings.advance:.3f} s "
                f"{60 / timings.advance:.0f}x, Python {100 * (1 - timings.advance / wall):.0f} %"
            )
    for _ in range(2):
        floor, floor_cpu, _ = compiled_floor(engines[-1], 3000)  # wall, CPU, counters
        print(
            f"floor (3000 steps in one compiled call): {floor:.3f} s {60 / floor:.0f}x "
            f"(CPU time {floor_cpu:.3f} s)"
        )
    print(load())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--length", type=float, default=ROUTE, help="tow length [m]")
    parser.add_argument("--step", type=float, default=0.02, help="time step [s]")
    parser.add_argument("--record-period", type=float, default=1.0, help="[s]")
    parser.add_argument("--keep", type=Path, default=None, help="folder for results.nc")
    parser.add_argument("--short", action="store_true", help="the 60 s sandwave factors")
    arguments = parser.parse_args()
    if arguments.short:
        short_runs()
        return
    print(load())
    case = scenario(arguments.length, arguments.step, arguments.record_period)
    duration = arguments.length / (SPEED / 3600.0)
    start = time.perf_counter()
    ploughsim.simulate(case.with_changes({"solver.duration": "1 s"}))  # compile or load
    print(f"warm-up (compile or cache load, 1 s run): {time.perf_counter() - start:.1f} s")
    start = time.perf_counter()
    ploughsim.simulate(case.with_changes({"solver.duration": f"{arguments.step} s"}))
    run_start = time.perf_counter() - start  # the run start alone: steady solve, model
    folder = arguments.keep or Path(tempfile.mkdtemp(prefix="long_tow_"))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "results.nc"
    print(
        f"{arguments.length:g} m at {SPEED:g} m/h: {duration:.0f} s simulated, step "
        f"{arguments.step * 1e3:g} ms, record period {arguments.record_period:g} s"
    )
    start = time.perf_counter()
    results = ploughsim.simulate(case, progress=True, stream_to=path)
    wall = time.perf_counter() - start
    rows = results.data.sizes["time"]
    stations = results.data.sizes["trench_station"]
    termination = results.termination
    distance = float(results.data.distance[-1])
    results.data.close()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB on Linux
    size = path.stat().st_size / 1e6
    print(f"termination: {termination}; share tip travelled {distance:.1f} m")
    print(f"wall time {wall:.1f} s (run start {run_start:.2f} s), {duration / wall:.0f}x real time")
    rate = (wall - run_start) / duration
    print(
        f"past the run start: {1 / rate:.0f}x real time; 10 km at this rate: "
        f"{run_start + rate * ROUTE / (SPEED / 3600.0):.0f} s"
    )
    print(f"peak resident memory {peak:.0f} MB")
    print(f"results.nc {size:.1f} MB: {rows} rows, {stations} trench stations ({path})")
    print(load())


if __name__ == "__main__":
    main()
