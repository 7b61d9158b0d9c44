"""Cost of the share soil model in the time domain: the same run with each model.

The 180 t pipeline plough of ``examples/flat_sand.toml`` is simulated with the calibrated
sand lump and with the wedge-mechanics model (tabulated over depth when it is built),
in this one run, and the wall times are compared as a ratio (absolute times drift on
shared machines). The wedge model's table construction is timed separately.

    .venv/bin/python benchmarks/share_model_speed.py [simulated_seconds]
"""

from __future__ import annotations

import sys
import time

import ploughsim
from ploughsim.build import build_plough_model


def main(duration: float = 20.0) -> None:
    base = ploughsim.load_scenario("examples/flat_sand.toml").with_changes(
        {"solver.duration": duration}
    )
    wedge = base.with_changes({"soil": {"preset": "dense-sand", "model": "wedge_mechanics"}})
    start = time.perf_counter()
    build_plough_model(wedge)
    build = time.perf_counter() - start
    walls = {}
    for name, scenario in (("calibrated", base), ("wedge_mechanics", wedge)):
        start = time.perf_counter()
        ploughsim.simulate(scenario, progress=False)
        walls[name] = time.perf_counter() - start
    print(f"simulated {duration:g} s of the flat-sand example")
    for name, wall in walls.items():
        print(f"  {name:<16} {wall:7.2f} s wall, {duration / wall:6.2f} x real time")
    ratio = walls["wedge_mechanics"] / walls["calibrated"]
    print(f"  wedge / calibrated wall-time ratio: {ratio:.3f}")
    print(f"  wedge model construction (share surface, strips, table): {build:.2f} s")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 20.0)
