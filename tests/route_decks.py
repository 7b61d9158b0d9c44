"""Small route-assessment decks for the tests: a straight route and a few units."""

from __future__ import annotations

from pathlib import Path

BASE = """\
title = "route test"

[plough]
preset = "pipeline-plough-180t"

[soil]
preset = "soft-clay"

[seabed]
water_depth = "60 m"
{seabed}

[towline]
kind = "elastic"
length = "250 m"
axial_stiffness = "250 MN"
damping = 1.0e5

[vessel]
speed = "300 m/h"
tow_point_height = "65 m"
{vessel}

[control]
target_depth = "1.5 m"

[solver]
duration = "60 s"
time_step = "10 ms"

[route]
geometry = "route.csv"
{route}
"""


def write_route(folder: Path, points, name: str = "route.csv") -> Path:
    """A route CSV of (kp, easting, northing) rows."""
    lines = ["kp,easting,northing", *(f"{k},{e},{n}" for k, e, n in points)]
    path = folder / name
    path.write_text("\n".join(lines) + "\n")
    return path


def unit_table(name, start, end, extra="") -> str:
    return f'[[route.units]]\nname = "{name}"\nstart_kp = {start}\nend_kp = {end}\n{extra}\n'


def target_table(start, end, depth) -> str:
    return f"[[route.targets]]\nstart_kp = {start}\nend_kp = {end}\ndepth_of_lowering = {depth}\n"


def write_deck(folder: Path, route: str, seabed: str = "", vessel: str = "", length=400.0):
    """A deck on a straight route of ``length`` along easting, with ``route`` keys."""
    if not (folder / "route.csv").exists():
        write_route(folder, [(0.0, 500000.0, 5800000.0), (length, 500000.0 + length, 5800000.0)])
    path = folder / "deck.toml"
    path.write_text(BASE.format(seabed=seabed, vessel=vessel, route=route))
    return path
