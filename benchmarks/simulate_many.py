"""simulate_many on 1 and on 2 worker processes: the parallel speed-up of a batch.

    .venv/bin/python benchmarks/simulate_many.py [CASES] [DURATION_S]

Runs CASES flat-sand cases (default 64; set speeds spread over 200-400 m/h, DURATION_S
simulated seconds each, default 5) with ``workers=1`` (in this process, one after the
other) and ``workers=2``, in one run of this script, and prints both wall times, their
ratio (the issue's target: at least 1.8 on 2 cores) and the machine's load average before
and after, since other work on the machine takes cores from the workers. Beside each wall
time: the CPU time of this process and of the helper processes, and the cores that were
actually had (CPU over wall). CPU time does not depend on the load, so the ratio the two
runs would give on two free cores is also printed: 2 x CPU(1 worker) / CPU(2 workers),
the helper's start-up (its imports and numba cache) being the difference of the two.
"""

from __future__ import annotations

import os
import resource
import sys
import time
from pathlib import Path

import ploughsim

DECK = Path(__file__).resolve().parents[1] / "examples" / "flat_sand.toml"


def main() -> None:
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 64
    duration = float(sys.argv[2]) if len(sys.argv) > 2 else 5.0
    base = ploughsim.load_scenario(DECK).with_changes({"solver.duration": duration})
    speeds = [(200 + 200 * index / max(count - 1, 1)) / 3600 for index in range(count)]
    scenarios = [base.with_changes({"vessel.speed": speed}) for speed in speeds]
    print(f"{count} flat-sand cases of {duration:g} s; load average {os.getloadavg()}")
    walls, cpus = {}, {}
    for workers in (1, 2):
        start, here, helpers = time.perf_counter(), time.process_time(), _children_cpu()
        results = ploughsim.simulate_many(scenarios, workers=workers)
        walls[workers] = time.perf_counter() - start
        here, helpers = time.process_time() - here, _children_cpu() - helpers
        cpus[workers] = here + helpers
        assert all(result.completed for result in results)
        print(
            f"  workers={workers}: {walls[workers]:.1f} s wall; CPU {here:.1f} s here + "
            f"{helpers:.1f} s in helpers = {cpus[workers] / walls[workers]:.2f} cores had"
        )
    print(f"speed-up on 2 workers: {walls[1] / walls[2]:.2f}x; load average {os.getloadavg()}")
    print(f"on two free cores (from the CPU times): {2 * cpus[1] / cpus[2]:.2f}x")


def _children_cpu() -> float:
    """CPU time of the ended child processes of this one [s] (the helpers, once joined)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


if __name__ == "__main__":
    main()
