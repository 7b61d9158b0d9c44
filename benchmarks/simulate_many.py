"""simulate_many on 1 and on 2 worker processes: the parallel speed-up of a batch.

    .venv/bin/python benchmarks/simulate_many.py [CASES] [DURATION_S]

Runs CASES flat-sand cases (default 64; set speeds spread over 200-400 m/h, DURATION_S
simulated seconds each, default 5) with ``workers=1`` (in this process, one after the
other) and ``workers=2``, in one run of this script, and prints both wall times, their
ratio (the issue's target: at least 1.8 on 2 cores) and the machine's load average before
and after, since other work on the machine takes cores from the workers.
"""

from __future__ import annotations

import os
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
    walls = {}
    for workers in (1, 2):
        start = time.perf_counter()
        results = ploughsim.simulate_many(scenarios, workers=workers)
        walls[workers] = time.perf_counter() - start
        assert all(result.completed for result in results)
        print(f"  workers={workers}: {walls[workers]:.1f} s wall")
    print(f"speed-up on 2 workers: {walls[1] / walls[2]:.2f}x; load average {os.getloadavg()}")


if __name__ == "__main__":
    main()
