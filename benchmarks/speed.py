"""Real-time factors of the Exudyn path on flat sand and on sandwaves, with and without the
levers (bushing hinges, a 20 ms step), against the bare engine's floor, all in one run.

The scenarios are the examples' (three contact points per shoe, pivoting shoes, the
steering frame, the heel on the cut trench, an elastic towline); the sandwave case has its
40 m x 1 m train from x = 6 m, so the skids meet waves from the start. For each case and
settings, in one run:

- ``Exudyn path``: ``ploughsim.simulate`` on the Exudyn engine as a user runs it: every
  force law in one compiled user function (:mod:`ploughsim.engine.exudyn_loads`) and the
  unrecorded steps' co-simulation compiled (:mod:`ploughsim.cosimulation.exudyn_loop`);
- ``  integration only``: the same run less its start (the steady solve and the model
  build, :func:`ploughsim.cosimulation.run_start.prepare_run_start`), what a longer run
  tends to;
- ``per-element UFs``: the same run with one Python user function per element and the
  co-simulation in Python every step (the path before issue 13's Exudyn work, and the one
  models without compiled laws still take);
- ``bare, state read`` and ``bare floor``: the bare engine (:mod:`bare_engine`): the same
  bodies, joints, cylinders and steps with engine-native springs for the contacts and
  constant loads, timed with the per-step state read and with no Python between steps at
  all. The floor is what the Exudyn path cannot go below.

Each is timed for wall and process CPU time (the CPU time is steadier when other jobs
share the cores; the load average is printed before and after).

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/speed.py [simulated_seconds]
"""

from __future__ import annotations

import os
import sys
import time

from bare_engine import BareExudynPlough

import ploughsim
import ploughsim.cosimulation.exudyn_loop as exudyn_loop
import ploughsim.engine.exudyn_adapter as adapter
import ploughsim.simulation as simulation
from ploughsim.build import build_plough_model
from ploughsim.engine.exudyn_adapter import EngineSettings

SANDWAVES = [{"wavelength": 40.0, "height": 1.0, "asymmetry": 0.6, "start": 6.0, "taper": 10.0}]
CASES = {
    "flat sand": ("examples/flat_sand.toml", {}),
    "sandwaves": ("examples/sandwaves.toml", {"seabed.sandwaves": SANDWAVES}),
}
#: (label, hinges, time step [s]): the reference settings, then the levers.
SETTINGS = (
    ("revolute, 10 ms", "revolute", 0.01),
    ("revolute, 20 ms", "revolute", 0.02),
    ("bushing, 10 ms", "bushing", 0.01),
    ("bushing, 20 ms", "bushing", 0.02),
)


def timed(function) -> tuple[float, float, object]:
    """Wall and process CPU time of ``function()`` [s], and its value."""
    wall, cpu = time.perf_counter(), time.process_time()
    value = function()
    return time.perf_counter() - wall, time.process_time() - cpu, value


def load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


class StartTimer:
    """Wall and CPU time spent in the runs' start (``prepare_run_start``) [s]."""

    def __init__(self):
        self.wall = self.cpu = 0.0
        prepare = simulation.prepare_run_start

        def timed_start(scenario):
            wall, cpu, value = timed(lambda: prepare(scenario))
            self.wall += wall
            self.cpu += cpu
            return value

        simulation.prepare_run_start = timed_start


def run(scenario, per_element: bool, start: StartTimer):
    """``simulate(scenario)`` timed: (wall, cpu, start wall, start cpu, results)."""
    adapter.BULK_LOADS = exudyn_loop.ENABLED = not per_element
    start.wall = start.cpu = 0.0
    try:
        wall, cpu, results = timed(lambda: ploughsim.simulate(scenario))
    finally:
        adapter.BULK_LOADS = exudyn_loop.ENABLED = True
    return wall, cpu, start.wall, start.cpu, results


def mean_tow(results) -> float:
    data = results.data
    return float(data.tow_force.isel(time=slice(data.sizes["time"] // 2, None)).mean())


def main(duration: float = 60.0) -> None:
    print(f"simulated {duration:g} s per case; {load()}")
    print(
        f"{'case':<11}{'settings':<18}{'path':<22}{'wall':>8}{'x real':>9}{'cpu':>8}{'x real':>9}"
    )
    start = StartTimer()
    for case, (deck, changes) in CASES.items():
        base = ploughsim.load_scenario(deck).with_changes({**changes, "solver.duration": duration})
        ploughsim.simulate(base.with_changes({"solver.duration": 0.1}))  # caches warm
        model = build_plough_model(base)
        steady = ploughsim.steady_state(base, model)
        reference_tow = None
        for label, hinges, step in SETTINGS:
            scenario = base.with_changes({"solver.hinges": hinges, "solver.time_step": step})
            wall, cpu, start_wall, start_cpu, results = run(scenario, False, start)
            tow = mean_tow(results)
            reference_tow = reference_tow or tow
            rows = [
                ("Exudyn path", wall, cpu),
                ("  integration only", wall - start_wall, cpu - start_cpu),
            ]
            old_wall, old_cpu, _, _, old = run(scenario, True, start)
            rows.append(("per-element UFs", old_wall, old_cpu))
            settings = EngineSettings(
                step, duration, base.deck.solver.spectral_radius, 100.0, hinges
            )
            for path, on_step in (("bare, state read", lambda state: True), ("bare floor", None)):
                bare = BareExudynPlough(model, steady, settings)
                bare_wall, bare_cpu, _ = timed(lambda bare=bare, on_step=on_step: bare.run(on_step))
                rows.append((path, bare_wall, bare_cpu))
            for path, wall_time, cpu_time in rows:
                print(
                    f"{case:<11}{label:<18}{path:<22}{wall_time:>7.2f}s{duration / wall_time:>9.1f}"
                    f"{cpu_time:>7.2f}s{duration / cpu_time:>9.1f}"
                )
            print(
                f"{'':<29}mean tow force (second half) {tow / 1e3:.3f} kN, "
                f"{(tow / reference_tow - 1) * 100:+.4f} % of the reference settings; "
                f"per-element path {(mean_tow(old) / tow - 1) * 100:+.2e} % of it"
            )
    print(load())


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
