"""Speed of the dynamic (MoorDyn) towline on the flat-seabed example, measured in one run.

For 20, 40 and 80 segments of the 250 m, 76 mm wire of ``examples/flat_sand.toml``:

* MoorDyn alone: the line built exactly as the coupled run builds it
  (:meth:`CoupledDynamicTowline.from_settings`), settled between the steady-state vessel and
  bridle points, then stepped at the deck's coupling step with both ends moving at the tow
  speed along +x (the bridle is not recorded by a coupled run, so the steady end points
  are translated instead of replaying the coupled run's end motions);
* the coupled run (``ploughsim.simulate``) of the same deck;
* the same deck with ``towline.kind = "elastic"`` (one run, it does not depend on N).

Printed: simulated seconds per wall second, and the wall-time ratios coupled / MoorDyn
alone and coupled / elastic-line run. Absolute times drift on a shared machine; the
ratios, measured in the same run, are the figures to compare. Note that the
coupled / MoorDyn-alone ratio (the issue's target is < 1.3) only says "the rest of the
model is cheap" when the line dominates: with few segments MoorDyn is cheap and that
ratio is set by the plough model, not by the coupling.

    .venv/bin/python benchmarks/towline_speed.py [simulated_seconds]
"""

from __future__ import annotations

import sys
import time

import numpy as np

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.build.towline import build_dynamic_line
from ploughsim.engine.coupled_towline import CoupledDynamicTowline

SEGMENTS = (20, 40, 80)
WIRE = {
    "kind": "dynamic",
    "length": 250.0,
    "axial_stiffness": 250e6,
    "diameter": 0.076,
    "mass_per_length": 28.0,
}


def dynamic_scenario(segments: int, duration: float):
    return ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {"towline": {**WIRE, "segments": segments}, "solver.duration": duration}
    )


def moordyn_alone(scenario, steady, speed: float) -> tuple[float, float, int]:
    """(initialise wall [s], stepping wall [s], steps) for the line alone."""
    deck = scenario.deck
    step = deck.solver.time_step
    steps = int(round(deck.solver.duration / step))
    vessel0 = np.asarray(steady.vessel_position, dtype=float)
    bridle0 = np.asarray(steady.loads.parts["bridle_position"], dtype=float)
    velocity = np.array([speed, 0.0, 0.0])
    line = CoupledDynamicTowline.from_settings(build_dynamic_line(deck, None), step)
    try:
        start = time.perf_counter()
        line.start(vessel0, bridle0)
        init_wall = time.perf_counter() - start
        start = time.perf_counter()
        for i in range(steps):
            t = i * step
            shift = velocity * t
            line.advance(t, step, vessel0 + shift, velocity, bridle0 + shift, velocity)
        step_wall = time.perf_counter() - start
        if not np.all(np.isfinite(line.force)):
            raise RuntimeError("MoorDyn alone returned a non-finite force")
    finally:
        line.close()
    return init_wall, step_wall, steps


def timed_simulate(scenario) -> tuple[float, str]:
    start = time.perf_counter()
    results = ploughsim.simulate(scenario)
    wall = time.perf_counter() - start
    return wall, results.termination if hasattr(results, "termination") else "?"


def main(duration: float = 20.0) -> None:
    base = dynamic_scenario(SEGMENTS[0], duration)
    deck = base.deck
    model = build_plough_model(base)
    steady = ploughsim.steady_state(base, model)  # end points do not depend on N
    speed = float(model.speed)

    elastic = base.with_changes({"towline.kind": "elastic"})
    # warm-up: the first run in a process pays for imports and first-call set-up
    timed_simulate(dynamic_scenario(SEGMENTS[0], 1.0))
    elastic_wall, elastic_end = timed_simulate(elastic)

    print(
        f"simulated {duration:g} s at a {deck.solver.time_step * 1e3:g} ms coupling step, "
        f"tow speed {speed:.4f} m/s"
    )
    print(
        f"elastic-line run: {elastic_wall:.2f} s wall, {duration / elastic_wall:.1f} x real "
        f"time ({elastic_end})"
    )
    header = (
        f"{'N':>3} {'dtM ms':>7} {'MD init s':>9} {'MD step s':>9} {'MD x rt':>8} "
        f"{'coupled s':>9} {'cpl x rt':>8} {'cpl/MD':>7} {'cpl/elastic':>11} {'(cpl-el)/MD':>11}"
    )
    print(header)
    for segments in SEGMENTS:
        scenario = dynamic_scenario(segments, duration)
        dtm = build_dynamic_line(scenario.deck, None).internal_step(scenario.deck.solver.time_step)
        init_wall, step_wall, _ = moordyn_alone(scenario, steady, speed)
        moordyn_wall = init_wall + step_wall
        coupled_wall, coupled_end = timed_simulate(scenario)
        print(
            f"{segments:>3} {dtm * 1e3:>7.3f} {init_wall:>9.3f} {step_wall:>9.2f} "
            f"{duration / step_wall:>8.1f} {coupled_wall:>9.2f} "
            f"{duration / coupled_wall:>8.1f} {coupled_wall / moordyn_wall:>7.2f} "
            f"{coupled_wall / elastic_wall:>11.2f} "
            f"{(coupled_wall - elastic_wall) / moordyn_wall:>11.2f}"
            + ("" if coupled_end == "completed" else f"  [{coupled_end}]")
        )
    print(
        "MD = MoorDyn alone (same line, same coupling step, ends translated at the tow speed); "
        "cpl/MD uses MD init + step wall time;\n"
        "(cpl-el)/MD is the wall time the dynamic line adds to the coupled run over MoorDyn "
        "alone's (1 = no coupling overhead).\n"
        "cpl/MD < 1.3 is the issue's target; it is only meaningful where MoorDyn dominates the "
        "coupled run, i.e. where the rest of the model (cpl/elastic ~ 1 means the line is "
        "cheap) costs little next to the line."
    )


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 20.0)
