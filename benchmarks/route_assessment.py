"""Route assessment timings: quasi-static 10 km at 10 m stations, and Monte Carlo on Dask.

Usage::

    .venv/bin/python benchmarks/route_assessment.py [--realisations 200] [--skip-monte-carlo]
        [--bollard-pull "90 tf"]

The route is 10 km in three units (sand, soft clay, firm clay), with a 25 deg bend and a
10 m fall over about 1 km, a bollard pull that slows the tow in the firm clay, two target
sections; stations every 10 m (1001 stations). Printed: wall time, stations, steady
solves (table nodes), and for Monte Carlo the wall time on 1 and 2 local Dask workers
(``--workers``) and their ratio, each split into the node solves on Dask (cluster start
included; the sum of the solves' own wall times beside it) and the rest, which runs in
this process whatever the workers (finding the nodes each case needs, interpolating every
case, the dataset): the part that bounds the ratio. Measured in one run, on whatever else
the machine is doing (the load average is printed).
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from pathlib import Path
from unittest import mock

DECK = """\
title = "benchmark: 10 km route, three units"
[plough]
preset = "pipeline-plough-180t"
[soil]
preset = "soft-clay"
[seabed]
water_depth = "60 m"
[[seabed.features]]
kind = "step"
position = "7000 m"
height = "-10 m"
width = "1000 m"
[towline]
kind = "elastic"
length = "250 m"
axial_stiffness = "250 MN"
damping = 1.0e5
[vessel]
speed = "300 m/h"
tow_point_height = "65 m"
bollard_pull = "75 tf"
[control]
target_depth = "1.5 m"
[solver]
duration = "60 s"
time_step = "10 ms"
[route]
geometry = "route.csv"
station_spacing = "10 m"
max_data_spacing = "2 km"
minimum_useful_speed = "80 m/h"
[[route.units]]
name = "sand"
start_kp = 0
end_kp = 3500
soil = { preset = "dense-sand" }
parameter = "static_coefficient"
low = 2.4
best = 3.0
high = 3.6
coefficient_of_variation = 0.15
correlation_length = "40 m"
sample_kps = [1000, 2500]
[[route.units]]
name = "soft clay"
start_kp = 3500
end_kp = 7000
soil = { preset = "soft-clay" }
parameter = "undrained_shear_strength"
low = "4 kPa"
best = "6 kPa"
high = "8 kPa"
sample_kps = [4500, 6000]
[[route.units]]
name = "firm clay"
start_kp = 7000
end_kp = 10000
soil = { preset = "firm-clay" }
parameter = "undrained_shear_strength"
low = "9 kPa"
best = "12 kPa"
high = "16 kPa"
sample_kps = [8000, 9500]
[[route.targets]]
start_kp = 0
end_kp = 5000
depth_of_lowering = "1.5 m"
[[route.targets]]
start_kp = 5000
end_kp = 10000
depth_of_lowering = "1.2 m"
"""


def write_benchmark_deck(folder: Path, bollard_pull: str = "75 tf") -> Path:
    """The benchmark deck and its 10 km route (east, a 25 deg bend at KP 5 km, east-north-east)."""
    x, y, heading, kp = 0.0, 0.0, 0.0, 0.0
    rows = [(0.0, 0.0, 0.0)]
    for length, turn in [(4850.0, 0.0)] + [(30.0, 2.5)] * 10 + [(4850.0, 0.0)]:
        heading += math.radians(turn)
        x, y, kp = x + length * math.cos(heading), y + length * math.sin(heading), kp + length
        rows.append((kp, x, y))
    lines = ["kp,easting,northing"] + [
        f"{k:.3f},{600000 + e:.3f},{6000000 + n:.3f}" for k, e, n in rows
    ]
    (folder / "route.csv").write_text("\n".join(lines) + "\n")
    (folder / "deck.toml").write_text(
        DECK.replace('bollard_pull = "75 tf"', f'bollard_pull = "{bollard_pull}"')
    )
    return folder / "deck.toml"


def _timed_node_solves(phases: dict):
    """The Dask node solve of the assessment, its wall time put in ``phases["nodes"]``."""
    from ploughsim.route_assessment import assessment

    solve = assessment.solve_nodes_on_dask

    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return solve(*args, **kwargs)
        finally:
            phases["nodes"] = time.perf_counter() - start

    # instrumentation only: the same function, timed where the assessment calls it
    return mock.patch.object(assessment, "solve_nodes_on_dask", timed)


def _children_cpu() -> float:
    """CPU time of the ended child processes of this one [s]."""
    import resource

    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _solve_seconds(store: Path) -> float:
    """Sum of the node solves' own wall times on the workers [s]."""
    import xarray as xr

    with xr.open_dataset(store / "sweep.nc") as sweep:
        return float(sweep["wall_time"].sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--realisations", type=int, default=200)
    parser.add_argument("--skip-monte-carlo", action="store_true")
    parser.add_argument(
        "--bollard-pull", default="75 tf", help='e.g. "90 tf": no unit is then limited'
    )
    parser.add_argument(
        "--workers", default="1,2", help="local Dask worker counts to run, e.g. 1,2 or 2"
    )
    arguments = parser.parse_args()
    from ploughsim.deck.loader import load_scenario
    from ploughsim.route_assessment.assessment import assess_route

    print(f"load average {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as folder:
        scenario = load_scenario(write_benchmark_deck(Path(folder), arguments.bollard_pull))
        start = time.perf_counter()
        data = assess_route(scenario)
        wall = time.perf_counter() - start
        print(
            f"quasi-static, low/best/high: {data.sizes['kp']} stations, "
            f"{data.attrs['solved_nodes']} steady-solve nodes, {wall:.1f} s wall "
            f"(table {data.attrs['table_seconds']:.1f} s)"
        )
        if arguments.skip_monte_carlo:
            return
        times, cpus = {}, {}
        for workers in (int(w) for w in arguments.workers.split(",")):
            phases: dict[str, float] = {}
            store = Path(folder) / f"nodes_{workers}"
            start, cpu, workers_cpu = time.perf_counter(), time.process_time(), _children_cpu()
            with _timed_node_solves(phases):
                data = assess_route(scenario, arguments.realisations, workers=workers, store=store)
            times[workers] = time.perf_counter() - start
            # CPU times do not depend on the load: this process's is the serial part's own
            # cost (it idles while the workers solve), the workers' the solves' and their
            # start-up (counted once the local cluster's worker processes have ended)
            cpu, workers_cpu = time.process_time() - cpu, _children_cpu() - workers_cpu
            cpus[workers] = (cpu, workers_cpu)
            print(
                f"Monte Carlo, {arguments.realisations} realisations, {workers} worker(s): "
                f"{data.attrs['solved_nodes']} nodes, {times[workers]:.1f} s wall: node "
                f"solves on Dask {phases['nodes']:.1f} s (the solves themselves "
                f"{_solve_seconds(store):.1f} s), the rest in this process "
                f"{times[workers] - phases['nodes']:.1f} s; CPU time: this process "
                f"{cpu:.1f} s, the workers {workers_cpu:.1f} s; load average {os.getloadavg()}"
            )
        if {1, 2} <= set(times):
            print(f"2 workers against 1: {times[1] / times[2]:.2f}x")
            serial, solves = cpus[1]
            print(
                "on two free cores (from the CPU times, the solves evenly shared): "
                f"{(serial + solves) / (serial + cpus[2][1] / 2):.2f}x; with no serial part "
                f"{2 * solves / cpus[2][1]:.2f}x"
            )


if __name__ == "__main__":
    main()
