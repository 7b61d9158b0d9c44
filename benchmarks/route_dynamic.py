"""Dynamic route assessment timing: wall time per km of route, extrapolated to 10 km.

Usage::

    .venv/bin/python benchmarks/route_dynamic.py [--length "300 m"] [--speed "300 m/h"]
        [--bollard-pull "75 tf"] [--cases best|all] [--workers N]

The deck is the quasi-static benchmark's (``benchmarks/route_assessment.py``: the 180 t
pipeline plough, elastic towline, 10 ms step) on a straight route of ``--length`` in its
three units, a third each (dense sand, soft clay, firm clay; at the default bollard pull
of 75 tf the sand and the firm clay are bollard limited, at 200 tf none), one target of
1.5 m: one tow through the three units per case (``--cases best``: the best estimate;
``all``: low, best and high, in parallel on ``--workers`` processes), on the compiled
engine. Printed: simulated time, the tows' wall time (the quasi-static table that sets
their durations apart), real-time factor, wall time per km and its extrapolation to
10 km (wall time grows with the simulated time, so with the length over the speed).
Measured in one run, on whatever else the machine is doing (the load average printed).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from route_assessment import DECK

from ploughsim.units import to_si

UNITS = """\
[[route.units]]
name = "sand"
start_kp = 0
end_kp = {first}
soil = {{ preset = "dense-sand" }}
parameter = "static_coefficient"
best = 3.0
[[route.units]]
name = "soft clay"
start_kp = {first}
end_kp = {second}
soil = {{ preset = "soft-clay" }}
parameter = "undrained_shear_strength"
best = "6 kPa"
[[route.units]]
name = "firm clay"
start_kp = {second}
end_kp = {length}
soil = {{ preset = "firm-clay" }}
parameter = "undrained_shear_strength"
best = "12 kPa"
[[route.targets]]
start_kp = 0
end_kp = {length}
depth_of_lowering = "1.5 m"
"""


def write_deck(folder: Path, length: float, speed: str, bollard_pull: str) -> Path:
    """The benchmark deck on a straight route of ``length`` [m] at the set ``speed``."""
    (folder / "route.csv").write_text(
        f"kp,easting,northing\n0,600000,6000000\n{length},{600000 + length},6000000\n"
    )
    deck = DECK[: DECK.index("[[route.units]]")]
    deck = deck.replace('speed = "300 m/h"', f'speed = "{speed}"')
    deck = deck.replace('bollard_pull = "75 tf"', f'bollard_pull = "{bollard_pull}"')
    # the quasi-static deck's 10 m fall at KP 7 km lies beyond the short route
    units = UNITS.format(first=length / 3, second=2 * length / 3, length=length)
    (folder / "deck.toml").write_text(deck + units)
    return folder / "deck.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--length", default="300 m", help="route length, e.g. '300 m'")
    parser.add_argument("--speed", default="300 m/h", help="set speed, e.g. '300 m/h'")
    parser.add_argument(
        "--bollard-pull", default="75 tf", help='e.g. "200 tf": no unit is then limited'
    )
    parser.add_argument("--cases", choices=("best", "all"), default="best")
    parser.add_argument("--workers", type=int, default=None, help="processes for --cases all")
    arguments = parser.parse_args()
    from ploughsim.deck.loader import load_scenario
    from ploughsim.route_assessment.assessment import assess_route_dynamic

    length = to_si(arguments.length, "length")
    with tempfile.TemporaryDirectory() as folder:
        scenario = load_scenario(
            write_deck(Path(folder), length, arguments.speed, arguments.bollard_pull)
        )
        cases = ("best",) if arguments.cases == "best" else ("low", "best", "high")
        start = time.perf_counter()
        data = assess_route_dynamic(
            scenario, progress=True, cases=cases, workers=arguments.workers or len(cases)
        )
        total = time.perf_counter() - start
    wall = data.attrs["run_seconds"]
    simulated = float(data["duration"].sum())  # over the cases
    per_km = wall / (length / 1e3)
    print(f"load average {os.getloadavg()[0]:.1f} (1 min), {os.cpu_count()} cores")
    print(
        f"dynamic, {length:.0f} m at {arguments.speed}, bollard pull {arguments.bollard_pull}, "
        f"cases {', '.join(cases)}: {data.attrs['sections']} sections in one tow per case "
        f"({', '.join(data.attrs['tow_terminations'])}), {simulated:.0f} s towed, "
        f"{wall:.1f} s wall for the tows ({simulated / wall:.1f}x real time), "
        f"{total:.1f} s in all"
    )
    print(
        f"wall time per km: {per_km:.0f} s ({per_km / 60:.1f} min); 10 km: "
        f"{10 * per_km / 3600:.2f} h"
    )


if __name__ == "__main__":
    main()
