"""Compare the share soil models on one plough: steady tow force against trench depth.

The 180 t pipeline plough of ``examples/flat_sand.toml`` is solved in steady towing at
several trench depths with

* ``sand_cathie_wintgens``: the calibrated lump :math:`G_s \\gamma' D^3` plus the rate term,
* ``wedge_mechanics``: passive pressure integrated over the share and mouldboard surface
  (same dense sand: :math:`\\phi' = 38^\\circ`, :math:`\\delta = 25^\\circ`), with the same
  rate term as an add-on,
* ``wedge_mechanics`` without the mouldboard, to show what the mouldboard costs.

Usage::

    python examples/studies/compare_share_models.py [--out DIR] [--depths 1.2 1.6 2.0 2.3]

It prints a table and writes ``share_models.csv`` and ``share_models.png`` to DIR, by
default ``examples/out/share_models/`` (beside the example decks' own ``examples/out/``),
whatever folder it is run from.
"""

from __future__ import annotations

import argparse
import csv
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ploughsim import steady_state  # noqa: E402
from ploughsim.deck.loader import Scenario, validate_raw  # noqa: E402

DECK = Path(__file__).resolve().parent.parent / "flat_sand.toml"

#: Label, soil section, and whether the mouldboards are fitted.
CASES = (
    ("calibrated (Cathie & Wintgens form)", {"preset": "dense-sand"}, True),
    ("wedge mechanics", {"preset": "dense-sand", "model": "wedge_mechanics"}, True),
    ("wedge mechanics, no mouldboard", {"preset": "dense-sand", "model": "wedge_mechanics"}, False),
)


def scenario_for(soil: dict, mouldboard: bool, depth: float) -> Scenario:
    """The example deck with another soil section, mouldboard choice and target depth."""
    raw = tomllib.loads(DECK.read_text(encoding="utf-8"))
    raw["soil"] = soil
    raw["control"]["target_depth"] = depth
    if not mouldboard:
        raw["plough"].setdefault("share", {})["mouldboard"] = False  # remove the preset's
    return Scenario(validate_raw(raw), DECK)


def compare(depths: list[float]) -> list[dict]:
    """Steady-state rows: one per (model, depth)."""
    rows = []
    for label, soil, mouldboard in CASES:
        for depth in depths:
            steady = steady_state(scenario_for(soil, mouldboard, depth))
            rows.append(
                {
                    "model": label,
                    "depth_m": depth,
                    "tow_force_kN": steady.tow_force / 1e3,
                    "share_static_kN": steady.soil_force_static / 1e3,
                    "share_rate_kN": steady.soil_force_rate / 1e3,
                    "share_vertical_kN": steady.share_vertical_force / 1e3,
                    "skid_and_heel_friction_kN": steady.soil_force_friction / 1e3,
                    "pitch_deg": steady.pitch * 57.29577951308232,
                }
            )
    return rows


#: Where the study writes without --out: examples/out/share_models, like the example decks'
#: results (their output.directory is relative to the deck), not the caller's folder.
DEFAULT_OUT = Path(__file__).resolve().parent.parent / "out" / "share_models"


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out", default=str(DEFAULT_OUT), help="output folder (default: examples/out/share_models)"
    )
    parser.add_argument("--depths", type=float, nargs="+", default=[1.2, 1.6, 2.0, 2.3])
    arguments = parser.parse_args(argv)
    rows = compare(arguments.depths)
    out = Path(arguments.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "share_models.csv", "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    header = f"{'model':<38}{'D [m]':>7}{'tow [kN]':>10}{'static':>9}{'rate':>8}{'vert':>8}"
    print(header)
    for row in rows:
        print(
            f"{row['model']:<38}{row['depth_m']:>7.2f}{row['tow_force_kN']:>10.1f}"
            f"{row['share_static_kN']:>9.1f}{row['share_rate_kN']:>8.1f}"
            f"{row['share_vertical_kN']:>8.1f}"
        )
    figure, axes = plt.subplots(figsize=(7, 4.5))
    for label, _, _ in CASES:
        selected = [row for row in rows if row["model"] == label]
        axes.plot(
            [row["depth_m"] for row in selected],
            [row["tow_force_kN"] for row in selected],
            marker="o",
            label=label,
        )
    axes.set_xlabel("trench depth [m]")
    axes.set_ylabel("steady tow force [kN]")
    axes.set_title("180 t pipeline plough, dense sand, 300 m/h, 60 m water depth")
    axes.grid(True, alpha=0.4)
    axes.legend()
    figure.tight_layout()
    figure.savefig(out / "share_models.png", dpi=120)
    plt.close(figure)
    return rows


if __name__ == "__main__":
    main()
