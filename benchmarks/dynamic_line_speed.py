"""A dynamic-line run against MoorDyn alone on the same line (issue 13), in one run.

Deck: ``examples/towline_comparison.toml`` (180 t pipeline plough, dense sand, 250 m of
76 mm wire in 60 m of water, calm sea, rows every 0.1 s) with ``towline.segments = 40``.
Timed, one after the other in this process:

(a) MoorDyn alone: the line built as the coupled run builds it
    (:meth:`CoupledDynamicTowline.from_settings`: same line properties, same MoorDyn
    internal step, same coupling step), settled between the steady-state tow point and
    bridle (MoorDyn's own stationary solve, as in the coupled run), then stepped at the
    coupling step with both ends moving at the tow speed along +x (the steady ends
    translated: in calm water the coupled run's bridle keeps that motion); stepped once
    through MoorDyn's Python module, and once more, on a second line, from compiled code
    through MoorDyn-C's ``MoorDyn_Step`` (MoorDyn's own cost, no Python at all);
(b) the full run (``ploughsim.simulate``) on the compiled engine, on Exudyn for
    reference, and on the compiled engine with the deck's elastic line instead (the plough
    without MoorDyn), each split into its run start (model, steady solve, MoorDyn's
    initialisation), the Python rows (one every record period: co-simulation, loads and
    the row) and, on the compiled engine, the compiled calls between rows (the plough's
    steps, their co-simulation and MoorDyn's steps).

Printed: wall times, the ratio full run / MoorDyn alone (issue 13's target is at most
1.3), with MoorDyn's initialisation on both sides and without it (a fixed cost of the
line both pay), and the load average. Absolute times drift on a shared machine; compare
the ratios, measured in the same run. Times are the process's CPU time (the run is one
thread: ``NUMBA_NUM_THREADS=1``), which on a loaded machine does not count the time spent
waiting for a core; ``--wall`` measures wall time instead.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/dynamic_line_speed.py [s] [segments] [--wall]
"""

from __future__ import annotations

import os
import sys
import time
from contextlib import contextmanager

import numba
import numpy as np

import ploughsim
import ploughsim.simulation as simulation
from ploughsim.build import build_plough_model
from ploughsim.build.towline import build_dynamic_line
from ploughsim.cosimulation.recorder import Recorder
from ploughsim.engine import moordyn_line
from ploughsim.engine.coupled_towline import CoupledDynamicTowline
from ploughsim.engine.reduced import ReducedPlough

DECK = "examples/towline_comparison.toml"
#: The clock of every figure: this process's CPU time (on a shared machine, the wall time
#: also counts the time spent waiting for a core); ``--wall`` takes the wall clock.
CLOCK = time.process_time
#: The phases of a full run that are timed: (owner, attribute, label).
PHASES = (
    (simulation, "prepare_run_start", "run start"),
    (moordyn_line.DynamicTowline, "initialise", "MoorDyn init"),
    (Recorder, "__call__", "rows"),
    (ReducedPlough, "co_simulated_steps", "compiled"),
)


def scenario_of(duration: float, segments: int, engine: str):
    return ploughsim.load_scenario(DECK).with_changes(
        {"towline.segments": segments, "solver.duration": duration, "solver.engine": engine}
    )


@contextmanager
def timed(phases):
    """Wall time [s] and calls of each ``(owner, attribute, label)`` while the block runs."""
    spent = {label: [0.0, 0] for *_, label in phases}
    originals = [(owner, name, getattr(owner, name)) for owner, name, _ in phases]
    for (owner, name, original), (*_, label) in zip(originals, phases, strict=True):

        def wrapper(*arguments, _original=original, _label=label, **keywords):
            start = CLOCK()
            try:
                return _original(*arguments, **keywords)
            finally:
                spent[_label][0] += CLOCK() - start
                spent[_label][1] += 1

        setattr(owner, name, wrapper)
    try:
        yield spent
    finally:
        for owner, name, original in originals:
            setattr(owner, name, original)


@numba.njit(cache=True)
def c_steps(step, system, x, velocity, forces, times, steps, time_step):
    """MoorDyn-C's own steps from compiled code, the ends moving along ``velocity``."""
    for index in range(steps):
        times[0], times[1] = index * time_step, time_step
        status = step(
            system,
            x.ctypes.data,
            velocity.ctypes.data,
            forces.ctypes.data,
            times[0:1].ctypes.data,
            times[1:2].ctypes.data,
        )
        if status != 0:
            return status
        for axis in range(6):
            x[axis] += velocity[axis] * time_step
    return 0


def moordyn_alone(scenario) -> dict:
    """Wall times [s] of the line alone: its initialisation, its steps through MoorDyn's
    Python module and the same steps from compiled code (a second line)."""
    deck = scenario.deck
    model = build_plough_model(scenario)
    steady = ploughsim.steady_state(scenario, model)
    step = deck.solver.time_step
    steps = int(round(deck.solver.duration / step))
    vessel0 = np.asarray(steady.vessel_position, dtype=float)
    bridle0 = np.asarray(steady.loads.parts["bridle_position"], dtype=float)
    velocity = np.array([float(model.speed), 0.0, 0.0])
    settings = build_dynamic_line(deck, None)
    line = CoupledDynamicTowline.from_settings(settings, step)
    try:
        start = CLOCK()
        line.start(vessel0, bridle0)
        initialised = CLOCK()
        for i in range(steps):
            shift = velocity * (i * step)
            line.advance(i * step, step, vessel0 + shift, velocity, bridle0 + shift, velocity)
        stepped = CLOCK()
        if not np.all(np.isfinite(line.force)):
            raise RuntimeError("MoorDyn alone returned a non-finite force")
    finally:
        line.close()
    result = {"init": initialised - start, "step": stepped - initialised}
    result["dtM"] = line.line.internal_time_step
    result["c step"] = float("nan")
    if getattr(moordyn_line, "moordyn_c_step", None) is None:  # (code before it had none)
        return result
    for run in ("compile", "time"):  # the first call compiles c_steps (or loads it)
        other = CoupledDynamicTowline.from_settings(settings, step)
        try:
            other.start(vessel0, bridle0)
            depth = np.array([0.0, 0.0, other.line.water_depth])
            x = np.concatenate([bridle0 - depth, vessel0 - depth])
            start = CLOCK()
            status = c_steps(
                moordyn_line.moordyn_c_step(),
                other.line.system_address(),
                x,
                np.concatenate([velocity, velocity]),
                np.zeros(6),
                np.zeros(2),
                steps if run == "time" else 1,
                step,
            )
            result["c step"] = CLOCK() - start
            if status != 0:
                raise RuntimeError(f"MoorDyn-C's step failed with code {status}")
        finally:
            other.close()
    return result


def full_run(scenario) -> dict:
    with timed(PHASES) as spent:
        start = CLOCK()
        results = ploughsim.simulate(scenario)
        wall = CLOCK() - start
    if not results.completed:
        raise RuntimeError(results.termination)
    return {"wall": wall, **{label: value for label, (value, _) in spent.items()}}


def main(duration: float = 24.0, segments: int = 40) -> None:
    load = os.getloadavg()
    for engine in ("compiled", "exudyn"):  # warm-up: imports, numba caches, first use
        ploughsim.simulate(scenario_of(0.2, segments, engine))
    alone = moordyn_alone(scenario_of(duration, segments, "compiled"))
    runs = {
        engine: full_run(scenario_of(duration, segments, engine))
        for engine in ("compiled", "exudyn")
    }
    # the same plough on the deck's elastic line: what the plough costs without MoorDyn
    elastic = scenario_of(duration, segments, "compiled").with_changes({"towline.kind": "elastic"})
    runs["elastic line"] = full_run(elastic)
    alone_total = alone["init"] + alone["step"]
    print(
        f"{DECK}, {segments} segments, {duration:g} s simulated, coupling step 10 ms, "
        f"MoorDyn dtM {alone['dtM'] * 1e3:.3f} ms"
    )
    print(
        f"(a) MoorDyn alone: init {alone['init']:.3f} s + steps {alone['step']:.3f} s "
        f"= {alone_total:.3f} s; its steps from compiled code {alone['c step']:.3f} s "
        f"({alone['c step'] / duration * 1e3:.1f} ms per simulated s)"
    )
    print(
        f"{'(b) full run':<12} {'total s':>7} {'start s':>7} {'(MD init)':>9} {'rows s':>7} "
        f"{'compiled s':>10} {'rest s':>7} {'run/MD':>7} {'no init':>7}"
    )
    for engine, run in runs.items():
        compiled = run["compiled"]
        rest = run["wall"] - run["run start"] - run["rows"] - compiled
        print(
            f"{engine:<12} {run['wall']:>7.3f} {run['run start']:>7.3f} "
            f"{run['MoorDyn init']:>9.3f} {run['rows']:>7.3f} {compiled:>10.3f} {rest:>7.3f} "
            f"{run['wall'] / alone_total:>7.3f} "
            f"{(run['wall'] - run['MoorDyn init']) / alone['step']:>7.3f}"
        )
    print(
        "run/MD: full run over MoorDyn alone (init + steps through its Python module), the "
        "issue's target <= 1.3;\nno init: the same without MoorDyn's initialisation on "
        "either side; start: model, steady solve and MoorDyn init;\nrows: the Python "
        "co-simulation and output row every record period (0.1 s), with the exchange of "
        "that step;\ncompiled: the compiled engine's calls between rows (plough steps, "
        "co-simulation, MoorDyn's steps); Exudyn steps inside 'rows' and 'rest';\n"
        "elastic line: the compiled run with towline.kind = 'elastic' (no MoorDyn; its "
        "ratios are against the dynamic line's MoorDyn alone)"
        f"\n{'wall' if CLOCK is time.perf_counter else 'CPU'} times; load average at start "
        f"{load[0]:.2f} {load[1]:.2f}, at end "
        f"{os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (2 cores)"
    )


if __name__ == "__main__":
    if "--wall" in sys.argv:
        CLOCK = time.perf_counter
    values = [a for a in sys.argv[1:] if a != "--wall"]
    main(*(float(a) if i == 0 else int(a) for i, a in enumerate(values)))
