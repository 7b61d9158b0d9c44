"""Real-time factors of the compiled engine (``solver.engine = "compiled"``) against Exudyn.

The cases are those of benchmarks/speed.py (flat sand; sandwaves with the 40 m x 1 m
train from x = 6 m): three contact points per shoe, pivoting shoes, the steering frame,
the heel on the cut trench, an elastic towline. For each case and step, in one run:

- the Exudyn path's full run (``ploughsim.simulate``, the reference engine);
- the compiled engine's full run, split into the compiled steps and the Python between
  steps (the co-simulation step and recorder, which still run in Python per step);
- the fast path's full run (:mod:`ploughsim.cosimulation.compiled_loop`: the co-simulation
  between recorded instants compiled with the steps, Python at the recorded instants only),
  split into the compiled calls (the blocks of steps and the single steps at the recorded
  instants) and the rest (the recorder's rows, the steady start, the results);
- the compiled engine bare: the same engine and start with no Python between steps
  (``run(None)``), the floor the engine itself sets;
- the compiled engine's floor: the same steps in one compiled call (``run_steps``: no
  Python at all between steps; the trench, commands and line held as at the start, the
  vessel at constant velocity), what a compiled co-simulation loop could reach, in wall
  and in CPU (thread) time: the call is single-threaded, so its CPU time is the figure
  that holds on a loaded machine;
- a profile of the floor: the share of its CPU time in the force laws (the load kernel,
  timed in a compiled loop at the run's end state, times the number of residuals), in
  the rest of the residuals (kinematics, the equations of motion) and in Newton (the
  predictor, the kept LU factors' solves, copies).

Wall times otherwise; the load average is printed before and after (the machine is shared).

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/compiled_engine_speed.py [seconds]
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

import ploughsim
import ploughsim.cosimulation.compiled_loop as compiled_loop
from ploughsim.engine.reduced import ReducedPlough
from ploughsim.engine.reduced.compiled import compiled
from ploughsim.engine.reduced.compiled_step import (
    evaluation_workspace,
    iteration_storage,
    residual_into,
    run_steps,
    step_loads_into,
)
from ploughsim.engine.reduced.equations import tree_kinematics_into
from ploughsim.engine.reduced.plough import ReducedPlough as _Engine

SANDWAVES = [{"wavelength": 40.0, "height": 1.0, "asymmetry": 0.6, "start": 6.0, "taper": 10.0}]
CASES = {
    "flat sand": ("examples/flat_sand.toml", {}),
    "sandwaves": ("examples/sandwaves.toml", {"seabed.sandwaves": SANDWAVES}),
}
STEPS = (0.01, 0.02)


def load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


class Timings:
    """Engines made by ``simulate`` and the time spent in their steps."""

    def __init__(self):
        self.engines: list[ReducedPlough] = []
        self.advance = 0.0
        self.bare = False

    def install(self) -> None:
        timings = self
        run, advance = _Engine.run, _Engine._advance
        block = _Engine.co_simulated_steps

        def timed_run(engine, on_step):
            timings.engines.append(engine)
            return run(engine, None if timings.bare else on_step)

        def timed_advance(engine, time_now, step):
            start = time.perf_counter()
            try:
                return advance(engine, time_now, step)
            finally:
                timings.advance += time.perf_counter() - start

        def timed_block(engine, *arguments):
            start = time.perf_counter()
            try:
                return block(engine, *arguments)
            finally:
                timings.advance += time.perf_counter() - start

        _Engine.run, _Engine._advance = timed_run, timed_advance
        _Engine.co_simulated_steps = timed_block


# cached in the engine's folder (named by a digest of the engine's and the laws' sources):
# with the step's functions inlined, compiling these two takes minutes
@compiled
def _repeat_residual(system, inputs, state, time_now, count):
    # in one workspace, as the engine's Newton evaluates it
    evaluation = evaluation_workspace(system[8][3].shape[0])
    total = 0.0
    for _ in range(count):
        residual_into(system, inputs, state[0], state[1], state[2], time_now, evaluation)
        total += evaluation[7][0]
    return total


@compiled
def _repeat_loads(system, inputs, state, time_now, count):
    evaluation = evaluation_workspace(system[8][3].shape[0])
    kinematics, force, torque, elements, heights, vessel = evaluation[:6]
    tree_kinematics_into(state[0], state[1], system[0], system[1], system[2], system[3], kinematics)
    total = 0.0
    for _ in range(count):
        step_loads_into(
            system, inputs, kinematics, time_now, force, torque, elements, heights, vessel
        )
        total += force[0, 0]
    return total


def compiled_floor(engine: ReducedPlough, count: int) -> tuple[float, float, np.ndarray]:
    """Wall and CPU (thread) time of ``count`` steps from the engine's start in one
    compiled call [s], and the work counters of that call. The CPU time is the figure to
    compare on a loaded machine: the call is single-threaded compiled code."""
    state = np.array(
        [
            engine._start.q,
            engine._start.rates,
            engine._start.accelerations,
            engine._start.algorithmic,
        ]
    )
    inputs = engine._step_inputs(0.0, engine.settings.time_step)
    arguments = (engine._coefficients, float(engine.settings.newton_absolute_tolerance))

    def run(steps, work):
        return run_steps(
            engine._system,
            inputs,
            state,
            0.0,
            engine.settings.time_step,
            steps,
            *arguments,
            *iteration_storage(),
            work,
        )

    run(2, np.zeros(5, dtype=np.int64))
    work = np.zeros(5, dtype=np.int64)
    start, start_cpu = time.perf_counter(), time.thread_time()
    taken, _ = run(count, work)
    seconds, cpu = time.perf_counter() - start, time.thread_time() - start_cpu
    if taken != count:
        raise RuntimeError(f"the floor run stopped after {taken} of {count} steps")
    return seconds, cpu, work


def evaluation_seconds(engine: ReducedPlough) -> tuple[float, float]:
    """CPU (thread) times of one residual and of its loads alone, in a compiled loop [s]."""
    state = np.array([engine._state.q, engine._state.rates, engine._state.accelerations])
    inputs = engine._step_inputs(engine.time, engine.settings.time_step)
    count = 20000
    _repeat_residual(engine._system, inputs, state, engine.time, 10)
    start = time.thread_time()
    _repeat_residual(engine._system, inputs, state, engine.time, count)
    whole = (time.thread_time() - start) / count
    _repeat_loads(engine._system, inputs, state, engine.time, 10)
    start = time.thread_time()
    _repeat_loads(engine._system, inputs, state, engine.time, count)
    return whole, (time.thread_time() - start) / count


def main(duration: float = 60.0) -> None:
    print(f"simulated {duration:g} s per case; {load()}")
    timings = Timings()
    timings.install()
    header = f"{'case':<11}{'step':>6}  {'path':<34}{'wall s':>8}{'x real':>9}"
    print(header)
    for name, (deck, changes) in CASES.items():
        scenario = ploughsim.load_scenario(deck).with_changes(
            {**changes, "solver.duration": f"{duration} s"}
        )
        for step in STEPS:
            case = scenario.with_changes({"solver.time_step": f"{step} s"})
            compiled = case.with_changes({"solver.engine": "compiled"})
            ploughsim.simulate(compiled.with_changes({"solver.duration": "0.1 s"}))  # warm
            start = time.perf_counter()
            ploughsim.simulate(case)
            exudyn = time.perf_counter() - start
            timings.advance, timings.bare = 0.0, False
            compiled_loop.ENABLED = True
            start = time.perf_counter()
            ploughsim.simulate(compiled)
            fast = time.perf_counter() - start
            fast_compiled = timings.advance
            compiled_loop.ENABLED = False  # today's path: the co-simulation in Python
            timings.advance = 0.0
            start = time.perf_counter()
            ploughsim.simulate(compiled)
            full = time.perf_counter() - start
            engine = timings.engines[-1]
            in_steps = timings.advance
            work = engine.work.copy()
            timings.advance, timings.bare = 0.0, True
            ploughsim.simulate(compiled)
            bare = timings.advance
            per_residual, per_loads = evaluation_seconds(engine)
            floor, floor_cpu, floor_work = compiled_floor(engine, int(round(duration / step)))
            label = f"{name:<11}{step * 1e3:>4.0f}ms  "
            rows = (
                ("exudyn, full run", exudyn),
                ("compiled, full run", full),
                ("compiled, steps within the run", in_steps),
                ("fast path, full run", fast),
                ("fast path, compiled calls", fast_compiled),
                ("compiled, bare (no Python per step)", bare),
                ("compiled, floor (one compiled call)", floor),
                ("compiled, floor, CPU time", floor_cpu),
            )
            for path, seconds in rows:
                print(f"{label}{path:<34}{seconds:>8.3f}{duration / seconds:>9.0f}")
            steps, substeps, iterations, matrices, evaluations = (int(v) for v in work)
            print(
                f"{'':<19}work: {steps} steps, {substeps} sub-steps, "
                f"{iterations / max(steps, 1):.2f} Newton iterations a step, {matrices} matrices,"
                f" {evaluations} residuals of {per_residual * 1e6:.2f} us (laws"
                f" {per_loads * 1e6:.2f} us); floor {floor_cpu / steps * 1e6:.2f} us a step (CPU)"
            )
            print(
                f"{'':<19}floor: {floor_work[4]} residuals; share of its time: laws"
                f" {100 * floor_work[4] * per_loads / floor_cpu:.0f} %, rest of the residuals"
                f" {100 * floor_work[4] * (per_residual - per_loads) / floor_cpu:.0f} %, Newton"
                f" (predictor, solve, copies)"
                f" {100 * (1 - floor_work[4] * per_residual / floor_cpu):.0f} %"
            )
            print(
                f"{'':<19}share of the bare engine's time: laws"
                f" {100 * evaluations * per_loads / bare:.0f} %, rest of the residuals"
                f" {100 * evaluations * (per_residual - per_loads) / bare:.0f} %, Newton,"
                f" call and copies {100 * (1 - evaluations * per_residual / bare):.0f} %;"
                f" of the full run: Python between steps (co-simulation, recorder)"
                f" {100 * (full - in_steps) / full:.0f} %; of the fast path's: compiled calls"
                f" {100 * fast_compiled / fast:.0f} %,"
                f" Python {100 * (1 - fast_compiled / fast):.0f} %"
            )
    print(load())


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
