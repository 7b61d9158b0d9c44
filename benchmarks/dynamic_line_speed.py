"""A dynamic-line run against MoorDyn alone on the same line (issue 13), in one run.

Deck: ``examples/towline_comparison.toml`` (180 t pipeline plough, dense sand, 250 m of
76 mm wire in 60 m of water, calm sea) with ``towline.segments = 40``. Timed, one after
the other in this process:

(a) MoorDyn alone: the line built as the coupled run builds it
    (:meth:`CoupledDynamicTowline.from_settings`: same line properties, same MoorDyn
    internal step, same coupling step), settled between the steady-state tow point and
    bridle (MoorDyn's own stationary solve, as in the coupled run), then stepped at the
    coupling step with both ends moving at the tow speed along +x (the steady ends
    translated: in calm water the coupled run's bridle holds that motion to within
    millimetres);
(b) the full run (``ploughsim.simulate``) on the compiled engine, and on Exudyn for
    reference.

For each full run the time spent inside MoorDyn (its initialisation and its steps) is
measured by timing the two MoorDyn calls, so the run's own cost around MoorDyn (run
start: model, steady solve; the plough's steps; co-simulation, rows, data exchange) is
what is left. Printed: wall times, the ratio full run / MoorDyn alone (the issue's target
is at most 1.3) with and without MoorDyn's initialisation (which both pay, a fixed cost
of the line), and the load average. Absolute times drift on a shared machine; compare the
ratios, measured in the same run.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/dynamic_line_speed.py [seconds] [segments]
"""

from __future__ import annotations

import os
import sys
import time
from contextlib import contextmanager

import numpy as np

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.build.towline import build_dynamic_line
from ploughsim.engine import moordyn_line
from ploughsim.engine.coupled_towline import CoupledDynamicTowline

DECK = "examples/towline_comparison.toml"


def scenario_of(duration: float, segments: int, engine: str):
    return ploughsim.load_scenario(DECK).with_changes(
        {"towline.segments": segments, "solver.duration": duration, "solver.engine": engine}
    )


@contextmanager
def moordyn_timed():
    """Time spent in MoorDyn's initialisation and steps while the block runs [s]."""
    spent = {"init": 0.0, "step": 0.0, "steps": 0}
    cls = moordyn_line.DynamicTowline
    initialise, step = cls.initialise, cls.step

    def timed_initialise(self, *arguments):
        start = time.perf_counter()
        try:
            return initialise(self, *arguments)
        finally:
            spent["init"] += time.perf_counter() - start

    def timed_step(self, *arguments):
        start = time.perf_counter()
        try:
            return step(self, *arguments)
        finally:
            spent["step"] += time.perf_counter() - start
            spent["steps"] += 1

    cls.initialise, cls.step = timed_initialise, timed_step
    try:
        yield spent
    finally:
        cls.initialise, cls.step = initialise, step


def moordyn_alone(scenario) -> dict:
    """Wall times [s] of the line alone: initialisation and stepping (ends translated)."""
    deck = scenario.deck
    model = build_plough_model(scenario)
    steady = ploughsim.steady_state(scenario, model)
    step = deck.solver.time_step
    steps = int(round(deck.solver.duration / step))
    vessel0 = np.asarray(steady.vessel_position, dtype=float)
    bridle0 = np.asarray(steady.loads.parts["bridle_position"], dtype=float)
    velocity = np.array([float(model.speed), 0.0, 0.0])
    line = CoupledDynamicTowline.from_settings(build_dynamic_line(deck, None), step)
    try:
        start = time.perf_counter()
        line.start(vessel0, bridle0)
        initialised = time.perf_counter()
        for i in range(steps):
            t = i * step
            shift = velocity * t
            line.advance(t, step, vessel0 + shift, velocity, bridle0 + shift, velocity)
        stepped = time.perf_counter()
        if not np.all(np.isfinite(line.force)):
            raise RuntimeError("MoorDyn alone returned a non-finite force")
    finally:
        line.close()
    internal = line.line.internal_time_step
    return {"init": initialised - start, "step": stepped - initialised, "dtM": internal}


def full_run(scenario) -> dict:
    with moordyn_timed() as spent:
        start = time.perf_counter()
        results = ploughsim.simulate(scenario)
        wall = time.perf_counter() - start
    if not results.completed:
        raise RuntimeError(results.termination)
    return {"wall": wall, **spent}


def main(duration: float = 24.0, segments: int = 40) -> None:
    load = os.getloadavg()
    # warm-up: imports, numba caches, MoorDyn's first use
    for engine in ("compiled", "exudyn"):
        ploughsim.simulate(scenario_of(0.2, segments, engine))
    alone = moordyn_alone(scenario_of(duration, segments, "compiled"))
    runs = {
        engine: full_run(scenario_of(duration, segments, engine))
        for engine in ("compiled", "exudyn")
    }
    alone_total = alone["init"] + alone["step"]
    print(
        f"{DECK}, {segments} segments, {duration:g} s simulated, coupling step 10 ms, "
        f"MoorDyn dtM {alone['dtM'] * 1e3:.3f} ms"
    )
    print(
        f"(a) MoorDyn alone: init {alone['init']:.3f} s + steps {alone['step']:.3f} s "
        f"= {alone_total:.3f} s ({alone['step'] / duration * 1e3:.1f} ms per simulated s)"
    )
    print(
        f"{'(b) full run':<16} {'wall s':>7} {'in MD init':>10} {'in MD step':>10} "
        f"{'ploughsim':>9} {'run/MD':>7} {'run-init/MD-init':>16}"
    )
    for engine, run in runs.items():
        inside = run["init"] + run["step"]
        print(
            f"{engine:<16} {run['wall']:>7.3f} {run['init']:>10.3f} {run['step']:>10.3f} "
            f"{run['wall'] - inside:>9.3f} {run['wall'] / alone_total:>7.3f} "
            f"{(run['wall'] - run['init']) / alone['step']:>16.3f}"
        )
    print(
        "run/MD: full run over MoorDyn alone, both with MoorDyn's initialisation (target <= 1.3);"
        "\nrun-init/MD-init: the same without it; ploughsim: the run's wall time outside MoorDyn"
        f"\nload average at start {load[0]:.2f} {load[1]:.2f}, at end "
        f"{os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (2 cores)"
    )


if __name__ == "__main__":
    main(*(float(a) if i == 0 else int(a) for i, a in enumerate(sys.argv[1:])))
