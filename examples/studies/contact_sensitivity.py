"""How the plough's design loads depend on the contact model: points per shoe, stiffness.

The skid-arm joint force and the depth-cylinder thrust are what a plough designer sizes
hinges, pins and cylinders from, so they must be properties of the plough, not of how a
shoe is split into contact points or of the penalty stiffness. This study solves steady
towing of ``examples/flat_sand.toml`` (or another deck) at several trench depths with

* 1, 3 and 5 contact points per shoe (pivoting shoes, and the rigid mount for contrast),
* the shoe and heel contact stiffness each scaled by 0.25, 1 and 4,

and prints the per-side skid normal force, skid-arm joint force (magnitude, body x-z),
depth-cylinder thrust, tow force, and the shoe and heel sinkage. The figures in the
README's "Skid shoes" section come from this script.

Usage::

    python examples/studies/contact_sensitivity.py [DECK] [--depths 1.2 2.0 2.3]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import ploughsim

HERE = Path(__file__).resolve().parent
DEFAULT_DECK = HERE.parent / "flat_sand.toml"


def design_loads(scenario) -> dict[str, float]:
    """Steady per-side design loads [kN] and sinkages [mm] of one scenario."""
    steady = ploughsim.steady_state(scenario)
    joint = steady.skid_arm_joint_force[0]
    return {
        "tow": steady.tow_force / 1e3,
        "skid normal": steady.skid_normal_force[0] / 1e3,
        "joint": float(np.hypot(joint[0], joint[2])) / 1e3,
        "cylinder": steady.depth_cylinder_force[0] / 1e3,
        "shoe sinkage": steady.skid_sinkage[0] * 1e3,
        "heel sinkage": steady.heel_sinkage * 1e3,
    }


def variants(base) -> list[tuple[str, dict]]:
    """The contact-model variants of the study, as (label, deck changes)."""
    skids, heel = base.deck.plough.skids, base.deck.plough.heel
    out = [
        (f"{mount} {points} pt", {"plough.skids.shoe_mount": mount,
                                  "plough.skids.shoe_contact_points": points})
        for mount in ("pivot", "rigid")
        for points in (1, 3, 5)
    ]  # fmt: skip
    for factor in (0.25, 4.0):
        for element, section in (("shoe", "skids"), ("heel", "heel")):
            stiffness = (skids if section == "skids" else heel).contact_stiffness
            key = f"plough.{section}.contact_stiffness"
            out.append((f"{element} k x{factor:g}", {key: stiffness * factor}))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("deck", nargs="?", default=str(DEFAULT_DECK))
    parser.add_argument("--depths", type=float, nargs="+", default=[1.2, 2.0, 2.3])
    arguments = parser.parse_args()
    base = ploughsim.load_scenario(arguments.deck)
    columns = ["tow", "skid normal", "joint", "cylinder", "shoe sinkage", "heel sinkage"]
    print(f"{'depth':>6} {'variant':<16}" + "".join(f"{c:>14}" for c in columns))
    print(f"{'[m]':>6} {'':<16}" + "".join(f"{u:>14}" for u in ["[kN]"] * 4 + ["[mm]"] * 2))
    for depth in arguments.depths:
        for label, changes in variants(base):
            scenario = base.with_changes({"control.target_depth": depth, **changes})
            try:
                loads = design_loads(scenario)
            except ploughsim.SteadyStateError as error:
                print(f"{depth:6.2f} {label:<16} no steady state: {error}")
                continue
            print(f"{depth:6.2f} {label:<16}" + "".join(f"{loads[c]:14.1f}" for c in columns))


if __name__ == "__main__":
    main()
