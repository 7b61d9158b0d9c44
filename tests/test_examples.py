"""The example decks run from the CLI, carry the documented variables and one physical
figure each against an independent value: a published range for the plough's class, or a
closed-form force balance.

Published figures (src/ploughsim/references.py, docs/references.md#field-data):

* pipeline ploughs of 130-250 t pull 80-220 t-force (785-2158 kN) in sands, soft silts and
  clays up to about 5 kPa (Offshore Equipment Solutions): every pipeline-plough example's
  mean tow force lies inside (measured 799 kN in soft clay to 1247 kN on the CPT profile);
  the range catches a unit slip or a lost share or friction term, not a 20 % error;
* a 15 t cable plough pulled typically 147 kN at up to 0.6 m and 1 km/h, with peaks of
  461 kN (Baxter and Mueser 1971): the cable-plough example at 1.0 m must lie between the
  two (measured 178 kN), and its steady state at 0.6 m within a factor of two of 147 kN
  (measured 92 kN: the 1971 soil is not stated; the factor is the spread between our loose
  and dense sand, 69-92 kN, widened to the published typical-to-peak ratio of about 3).

The onshore decks (dry soil, no water) instead meet the lumped balance of a plough on a
flat bed, T cos(theta) = mu (W + F_v - T sin(theta)) + F_s, with W the weight of every
body, F_s = G_s gamma_dry D^3 and F_v its vertical part from the deck (measured 0.17 % off:
the regularised friction is 0.18 % below Coulomb at 300 m/h; 0.5 % still catches a
buoyancy wrongly applied onshore, -13 %, or the share's vertical force taken upward, -6 %).
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest
import xarray as xr

from ploughsim import load_scenario, steady_state
from ploughsim.cli import main
from ploughsim.references import (
    BAXTER_MUESER_PEAK_PULL,
    BAXTER_MUESER_TYPICAL_PULL,
    OES_PIPELINE_PULL_RANGE,
)

#: Standard gravity [m/s2].
GRAVITY = 9.80665

REQUIRED = [
    "distance",
    "position",
    "speed",
    "pitch",
    "roll",
    "yaw",
    "share_depth",
    "tow_force",
    "tow_force_vessel",
    "tow_angle",
    "skid_normal_force",
    "skid_friction_force",
    "skid_arm_joint_force",
    "depth_cylinder_force",
    "depth_cylinder_length",
    "steering_cylinder_force",
    "steering_angle",
    "soil_force_friction",
    "soil_force_static",
    "soil_force_rate",
    "soil_force_total",
    "energy_towline_work",
    "energy_soil_dissipation",
    "energy_friction_dissipation",
    "energy_potential",
    "energy_kinetic",
    "energy_balance_error",
    "trench_depth",
]


@pytest.mark.parametrize("example", sorted(Path("examples").glob("*.toml")), ids=lambda p: p.stem)
def test_example_runs_from_the_cli(example, tmp_path, capsys):
    # Same deck, shortened so the suite stays quick; the full decks run in the README.
    text = example.read_text()
    short = "\n".join(
        'duration = "8 s"' if line.startswith("duration") else line for line in text.splitlines()
    )
    deck = tmp_path / example.name
    deck.write_text(short)
    for data_folder in ("cpt", "logs", "motion"):  # files that decks name relative to themselves
        if (example.parent / data_folder).is_dir():
            shutil.copytree(example.parent / data_folder, tmp_path / data_folder)
    out = tmp_path / "out"
    # the sea-state deck has the dynamic line: its report replays the recorded line shape
    report = ["--report"] if example.stem == "sea_state_tow" else []
    assert main(["run", str(deck), "--out", str(out), "--quiet", *report]) == 0
    if report:
        assert '"towline":"nodes"' in (out / "report.html").read_text().replace(" ", "")
    assert "tow_force" in capsys.readouterr().out
    data = xr.open_dataset(out / "results.nc")
    for name in REQUIRED:
        assert name in data.variables, name
        assert "units" in data[name].attrs, name
    assert data.attrs["deck_sha256"] and data.attrs["ploughsim_version"]
    assert json.loads(data.attrs["engine_settings"])["time_step_s"] > 0
    assert data.attrs["termination"] == "completed"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["channels"]["tow_force"]["mean"] > 0
    assert not (out / "timeseries.csv").exists()  # opt-in: output.csv = true
    assert (out / "tow_force.png").exists()
    check_physical_figure(example.stem, load_scenario(deck), summary["channels"])


def _onshore_lumped_tow_force(scenario, tow_angle_deg: float) -> float:
    """T from T cos(theta) = mu (W + F_v - T sin(theta)) + F_s, for one friction coefficient."""
    plough, soil = scenario.deck.plough, scenario.deck.soil
    masses = plough.body.mass + plough.steering.frame_mass
    masses += 2.0 * (plough.skids.arm_mass + plough.skids.shoe_mass)
    friction = plough.heel.friction_coefficient
    assert plough.skids.friction_coefficient == friction  # the form needs one coefficient
    depth = scenario.deck.control.target_depth
    share = soil.static_coefficient * soil.dry_unit_weight * depth**3
    angle = math.radians(tow_angle_deg)
    pressing = GRAVITY * masses + soil.vertical_force_ratio * share
    return (friction * pressing + share) / (math.cos(angle) + friction * math.sin(angle))


def check_physical_figure(stem: str, scenario, channels: dict) -> None:
    """Each example's tow force against its independent value (see the module docstring)."""
    tow = channels["tow_force"]["mean"]
    if scenario.deck.plough.preset == "pipeline-plough-180t":
        low, high = OES_PIPELINE_PULL_RANGE
        assert low <= tow <= high, f"{stem}: {tow / 1e3:.0f} kN outside the class's 785-2158 kN"
    elif stem == "cable_plough":
        assert BAXTER_MUESER_TYPICAL_PULL < tow < BAXTER_MUESER_PEAK_PULL
        published_case = scenario.with_changes({"control.target_depth": "0.6 m"})
        shallow = steady_state(published_case).tow_force
        assert 0.5 < shallow / BAXTER_MUESER_TYPICAL_PULL < 2.0
    elif scenario.deck.seabed.water_depth == 0.0:
        expected = _onshore_lumped_tow_force(scenario, channels["tow_angle"]["mean"])
        assert tow == pytest.approx(expected, rel=5e-3)
    else:
        raise AssertionError(f"{stem}: no physical figure checked; add one here")


# The route-following deck at 40 ms steps (the deck's 10 ms gives 0.57 m and 0.017 m for
# the two figures below, 40 ms 0.53 m and 0.025 m: the step changes them by under 10 %
# and 1 cm; sensor-noise seeds 1, 2, 3 and 7 give 0.533 to 0.557 m and 0.020 to 0.025 m)
# and 250 s, which takes the share from x = -8 m through the dog-leg (x = 60 to 90 m) to
# x = 116 m in about 20 s of wall time.
ROUTE_FOLLOWING_CHANGES = {"solver.time_step": 0.04, "solver.duration": 250.0}


def test_route_following_follows_the_route_through_the_bend():
    import numpy as np

    import ploughsim

    scenario = ploughsim.load_scenario(Path("examples/route_following.toml"))
    results = ploughsim.simulate(scenario.with_changes(ROUTE_FOLLOWING_CHANGES))
    assert results.completed, results.termination
    data = results.data
    x = data["position"].sel(component="x").values
    error = np.abs(data["cross_track_error"].values)
    # Independent estimate of the largest error through the bend, from the bicycle model
    # of docs/terrain-control-studies.md: before the corner the frame holds
    # delta_hold = 17.9 deg against the winch's 5.7 deg pull ((mu_across - mu_along) N
    # sin(2 delta) L / 2 = T x_bridle sin(beta)); at the corner it swings to +25 deg at
    # 6 deg/s, 7.2 s or 3.6 m in which the share runs on at the old heading, 7.6 deg off
    # the new leg (0.47 m), then turns on R = L / tan(25 deg) = 16.3 m, overshooting
    # R (1 - cos 7.6 deg) = 0.14 m: 0.61 m. Bound 0.7 m (the estimate plus 15 %); the
    # preset's 15 deg (0.79 m) or the default 2 deg/s rate (0.97 m at 25 deg) exceed it.
    bend = (x > 60.0) & (x < 100.0)
    assert error[bend].max() < 0.7
    # 20 m (2.6 plough lengths) past the bend the share is back on the route within the
    # positioning noise (5 cm, 1 sigma): a loop that has not settled (0.18 m with 2 deg/s)
    # or rings exceeds it.
    after = x >= 110.0
    assert after.sum() > 100 and x.max() > 115.0
    assert error[after].max() < 0.05
    # within its 25 deg limit, less the 0.13 deg the elastic cylinders let the frame overrun
    assert np.abs(data["steering_angle"].values).max() <= 25.0 + 0.2
