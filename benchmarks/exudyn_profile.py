"""Where the time of an Exudyn-path run goes: engine C++, user functions, Python per step.

One run of ``ploughsim.simulate`` on the Exudyn engine (the cases of benchmarks/speed.py),
instrumented from outside: every Python user function the engine calls is wrapped in a
counter and a timer (by kind: shoe contacts, heel and share, towline, shoe pitch stops,
and the one loads function of the bulk path), as are the pre-step callback (the recorder)
and its parts (the engine state read, the co-simulation step's ``observe``, ``advance``,
``check``, the rows built). Exudyn's own solver statistics give the steps, Newton
iterations and Jacobians, and its timers the C++ split. The engine's C++ time is the
solve's wall time less the Python it called. The timers add about 0.3 us a call.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/exudyn_profile.py \
        [case] [seconds] [step_ms] [hinges] [per-element]

``case`` is ``flat`` or ``sandwaves`` (default), ``seconds`` 30, ``step_ms`` 20, ``hinges``
``bushing``; a fifth argument ``per-element`` profiles the per-element path (one Python
user function per element, the co-simulation in Python every step) instead.
"""

from __future__ import annotations

import os
import sys
import time
from collections import defaultdict

import exudyn
from speed import CASES

import ploughsim
import ploughsim.cosimulation.exudyn_loop as exudyn_loop
import ploughsim.cosimulation.recorder as recorder_module
import ploughsim.engine.exudyn_adapter as adapter
import ploughsim.simulation as simulation
from ploughsim.cosimulation.step import CoSimulationStep

TIMES: dict[str, float] = defaultdict(float)
COUNTS: dict[str, int] = defaultdict(int)
SOLVERS: list = []


def timed(name: str, function):
    """``function`` wrapped to add its wall time and calls to ``TIMES[name]``, ``COUNTS``."""

    def wrapper(*arguments, **keywords):
        start = time.process_time()
        try:
            return function(*arguments, **keywords)
        finally:
            TIMES[name] += time.process_time() - start
            COUNTS[name] += 1

    return wrapper


def _user_function_kind(function) -> str:
    if not hasattr(function, "__code__"):  # a callable object: the bulk path's NodeLoads
        return f"uf {type(function).__name__} (all loads)"
    name = getattr(function, "__qualname__", "")
    closure = dict(zip(function.__code__.co_freevars, function.__closure__ or (), strict=True))
    if "stop_torque" in name:
        return "uf shoe stops"
    if "towline" in name:
        return "uf towline"
    evaluate = closure.get("evaluate")
    owner = getattr(getattr(evaluate, "cell_contents", None), "__qualname__", "")
    if "soil_loads" in owner:
        return "uf heel and share"
    if "ShoeContact" in owner:
        return "uf shoe contacts"
    return f"uf {name}"


def install() -> None:
    """Wrap the engine's user functions, the pre-step and the solve (see module doc)."""
    for class_name, keyword in (
        ("ObjectConnectorRigidBodySpringDamper", "springForceTorqueUserFunction"),
        ("ObjectConnectorCartesianSpringDamper", "springForceUserFunction"),
        ("ObjectConnectorTorsionalSpringDamper", "springTorqueUserFunction"),
        ("ObjectGenericODE2", "forceUserFunction"),
    ):
        original = getattr(adapter, class_name, None)
        if original is None:
            continue

        def make(*arguments, _original=original, _keyword=keyword, **keywords):
            function = keywords.get(_keyword)
            if callable(function):
                keywords[_keyword] = timed(_user_function_kind(function), function)
            return _original(*arguments, **keywords)

        setattr(adapter, class_name, make)
    solve = exudyn.MainSystem.SolveDynamic

    def timed_solve(mbs, simulation, *arguments, **keywords):
        simulation.show.computationTime = True  # switches Exudyn's timers on
        start = time.process_time()
        try:
            return solve(mbs, simulation, *arguments, **keywords)
        finally:
            TIMES["solve (wall)"] += time.process_time() - start
            SOLVERS.append(mbs.sys["dynamicSolver"])

    exudyn.MainSystem.SolveDynamic = timed_solve
    recorder = recorder_module.Recorder
    recorder.__call__ = timed("pre-step: recorder (all)", recorder.__call__)
    adapter.ExudynPlough.state = timed("pre-step: engine state read", adapter.ExudynPlough.state)
    for method in ("observe", "advance", "check"):
        setattr(
            CoSimulationStep,
            method,
            timed(f"pre-step: step.{method}", getattr(CoSimulationStep, method)),
        )
    row = recorder_module.PendingRow
    row.built = timed("pre-step: rows built", row.built)
    between = exudyn_loop.CompiledBetweenRows
    between.__call__ = timed("pre-step: compiled co-simulation", between.__call__)
    for name in ("prepare_run_start", "RunStream", "Results"):
        setattr(simulation, name, timed(f"outside: {name}", getattr(simulation, name)))


def main(case: str = "sandwaves", duration: float = 30.0, step_ms: float = 20.0,
         hinges: str = "bushing", per_element: bool = False) -> None:  # fmt: skip
    adapter.BULK_LOADS = exudyn_loop.ENABLED = not per_element
    name = {"flat": "flat sand"}.get(case, case)
    deck, changes = CASES[name]
    scenario = ploughsim.load_scenario(deck).with_changes(
        {
            **changes,
            "solver.duration": duration,
            "solver.time_step": step_ms / 1e3,
            "solver.hinges": hinges,
        }
    )
    ploughsim.simulate(scenario.with_changes({"solver.duration": 0.1}))  # caches warm
    install()
    one, five, _ = os.getloadavg()
    path = "per-element path" if per_element else "bulk path"
    print(
        f"{name}, {duration:g} s at {step_ms:g} ms, {hinges} hinges, {path}; "
        f"load {one:.2f} {five:.2f}"
    )
    start = time.process_time()
    results = ploughsim.simulate(scenario)
    wall = time.process_time() - start
    solver = SOLVERS[-1]
    steps = solver.it.currentStepIndex
    iterations = solver.it.newtonStepsCount
    print(
        f"full run {wall:.3f} s = {duration / wall:.1f}x real time; {steps} steps, "
        f"{iterations / steps:.2f} Newton iterations a step, "
        f"{solver.it.newtonJacobiCount} Jacobians, {results.data.sizes['time']} rows kept"
    )
    python = sum(TIMES[k] for k in TIMES if k.startswith("uf "))
    python_step = TIMES["pre-step: recorder (all)"] + TIMES["pre-step: compiled co-simulation"]
    cpp = TIMES["solve (wall)"] - python - python_step
    print(f"{'part':<34}{'s':>8}{'% run':>7}{'calls':>9}{'us/call':>9}{'calls/step':>11}")
    rows = [("Exudyn C++ (solve - Python)", cpp, 0)]
    rows += [(k, TIMES[k], COUNTS[k]) for k in sorted(TIMES) if k != "solve (wall)"]
    rows.append(("outside the solve (start, results)", wall - TIMES["solve (wall)"], 0))
    for part, seconds, calls in rows:
        per_call = f"{seconds / calls * 1e6:9.1f}{calls / steps:11.2f}" if calls else ""
        print(f"{part:<34}{seconds:8.3f}{100 * seconds / wall:7.1f}{calls:9d}{per_call}")
    timer = solver.timer
    print(
        "Exudyn timers [s]: "
        + ", ".join(
            f"{key} {getattr(timer, key):.3f}"
            for key in (
                "ODE2RHS",
                "AERHS",
                "massMatrix",
                "totalJacobian",
                "factorization",
                "newtonIncrement",
                "integrationFormula",
                "python",
                "overhead",
                "total",
            )
        )
    )
    one, five, _ = os.getloadavg()
    print(f"load {one:.2f} {five:.2f}")


if __name__ == "__main__":
    arguments = sys.argv[1:]
    main(
        arguments[0] if len(arguments) > 0 else "sandwaves",
        float(arguments[1]) if len(arguments) > 1 else 30.0,
        float(arguments[2]) if len(arguments) > 2 else 20.0,
        arguments[3] if len(arguments) > 3 else "bushing",
        len(arguments) > 4 and arguments[4] == "per-element",
    )
