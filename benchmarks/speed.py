"""Speed of the flat-seabed example: simulated seconds per wall second, and the ratio of
the full model's wall time to the bare Exudyn system (same bodies, joints, cylinders and
steps; linear springs at the contact points and constant loads instead of the force
laws, :mod:`bare_engine`), both measured in this one run.

    .venv/bin/python benchmarks/speed.py [simulated_seconds]
"""

from __future__ import annotations

import sys
import time

from bare_engine import BareExudynPlough

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.engine.exudyn_adapter import EngineSettings


def main(duration: float = 30.0) -> None:
    scenario = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {"solver.duration": duration}
    )
    deck = scenario.deck

    start = time.perf_counter()
    full = ploughsim.simulate(scenario)
    full_wall = time.perf_counter() - start

    model = build_plough_model(scenario)
    steady = ploughsim.steady_state(scenario, model)
    settings = EngineSettings(deck.solver.time_step, duration, deck.solver.spectral_radius, 100.0)
    bare = BareExudynPlough(model, steady, settings)
    start = time.perf_counter()
    bare.run(lambda state: True)
    bare_wall = time.perf_counter() - start

    reference = ploughsim.simulate(
        scenario.with_changes({"solver.time_step": 0.002, "solver.duration": min(duration, 10.0)})
    )
    tow = float(full.data.tow_force.isel(time=slice(-100, None)).mean())
    tow_reference = float(reference.data.tow_force.isel(time=slice(-100, None)).mean())
    print(f"simulated {duration:g} s at a {deck.solver.time_step * 1e3:g} ms step")
    print(f"full model: {full_wall:.2f} s wall, {duration / full_wall:.1f} x real time")
    print(f"bare engine: {bare_wall:.2f} s wall, {duration / bare_wall:.1f} x real time")
    print(f"full / bare wall-time ratio: {full_wall / bare_wall:.2f}")
    print(
        f"steady tow force {tow / 1e3:.2f} kN vs 2 ms reference {tow_reference / 1e3:.2f} kN "
        f"({(tow / tow_reference - 1) * 100:+.3f} %)"
    )


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 30.0)
