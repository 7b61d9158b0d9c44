"""Stored regression histories: a few canonical runs, channel by channel.

These are regression data, not physics references: they hold what this code computed
when they were written (``python -m tests.regression.histories`` rewrites them), so a
change that moves any channel beyond the tolerance shows up, and the commit that moves it
says why. Physics is checked against independent values elsewhere (README, tests table).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
FOLDER = Path(__file__).resolve().parent / "histories"
#: Record period of the stored histories [s].
PERIOD = 0.5
#: Canonical runs: name -> (deck, changes).
CASES: dict[str, tuple[str, dict]] = {
    "onshore_field_trial": ("examples/onshore_field_trial.toml", {"solver.duration": 10.0}),
    # Newton to 0.01 N, not the default 100 N: under heave the number of Newton iterations
    # a step takes flips with round-off, and at 100 N that alone moved this history by
    # 1.1e-3 between OpenBLAS kernels (tests/regression/spread.py); at 1 N by 2.2e-6 there,
    # but by 1.7e-5 on another machine (AMD EPYC, 2026-12-24: the same wheels, a 0.73 N
    # move of the joint force within the 1 N tolerance); at 0.01 N by 1.4e-6 at most.
    "flat_sand_heave": (
        "examples/flat_sand.toml",
        {
            "solver.duration": 10.0,
            "vessel.heave_amplitude": "1 m",
            "vessel.heave_period": "6 s",
            "solver.newton_absolute_tolerance": 0.01,
        },
    ),
    "sandwaves": ("examples/sandwaves.toml", {"solver.duration": 10.0}),
    "sea_state_dynamic_line": ("examples/sea_state_tow.toml", {"solver.duration": 10.0}),
    "route_following": ("examples/route_following.toml", {"solver.duration": 10.0}),
    "transverse_and_longitudinal_slope": (
        "examples/flat_sand.toml",
        {
            "solver.duration": 10.0,
            "seabed.kind": "slope",
            "seabed.longitudinal_slope": "2 deg",
            "seabed.transverse_slope": "3 deg",
        },
    ),
}


def channels(data) -> dict[str, np.ndarray]:
    """The compared channels of a results Dataset, sampled every :data:`PERIOD`."""
    time = data["time"].values
    step = float(np.median(np.diff(time)))
    every = max(1, int(round(PERIOD / step)))
    picked = data.isel(time=slice(None, None, every))
    joint = np.sqrt((picked["skid_arm_joint_force"] ** 2).sum("component"))
    columns = {
        "time": picked["time"].values,
        "tow_force": picked["tow_force"].values,
        "tow_force_vessel": picked["tow_force_vessel"].values,
        "share_depth": picked["share_depth"].values,
        "pitch": picked["pitch"].values,
        "roll": picked["roll"].values,
        "yaw": picked["yaw"].values,
        "heel_normal_force": picked["heel_normal_force"].values,
        "energy_balance_error": picked["energy_balance_error"].values,
    }
    for side in ("port", "starboard"):
        columns[f"skid_normal_force_{side}"] = picked["skid_normal_force"].sel(skid=side).values
        columns[f"depth_cylinder_force_{side}"] = (
            picked["depth_cylinder_force"].sel(skid=side).values
        )
        columns[f"skid_arm_joint_force_{side}"] = joint.sel(skid=side).values
    columns["steering_angle"] = picked["steering_angle"].values
    columns["cross_track_error"] = picked["cross_track_error"].values
    return columns


def run(name: str) -> dict[str, np.ndarray]:
    """Run a canonical case and return its channels."""
    import ploughsim

    deck, changes = CASES[name]
    scenario = ploughsim.load_scenario(ROOT / deck).with_changes(changes)
    results = ploughsim.simulate(scenario)
    if not results.completed:
        raise RuntimeError(f"{name}: {results.termination}")
    return channels(results.data)


def path_of(name: str) -> Path:
    return FOLDER / f"{name}.csv"


def write(name: str, columns: dict[str, np.ndarray]) -> Path:
    path = path_of(name)
    FOLDER.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(names)
        for row in zip(*(columns[n] for n in names), strict=True):
            writer.writerow([repr(float(value)) for value in row])
    return path


def read(name: str) -> dict[str, np.ndarray]:
    with path_of(name).open(newline="") as handle:
        rows = list(csv.reader(handle))
    names, values = rows[0], np.array(rows[1:], float)
    return {n: values[:, i] for i, n in enumerate(names)}


def differences(stored: dict, computed: dict, relative: float) -> list[str]:
    """Channels that differ by more than ``relative`` of the channel's largest value."""
    problems = []
    for name, reference in stored.items():
        if name not in computed:
            problems.append(f"{name}: missing")
            continue
        value = computed[name]
        if value.shape != reference.shape:
            problems.append(f"{name}: {value.shape} samples, stored {reference.shape}")
            continue
        scale = max(float(np.max(np.abs(reference))), 1e-12)
        if name == "energy_balance_error":
            scale = 1.0  # a ratio that starts from zero: absolute
        if name in ("roll", "yaw", "steering_angle", "cross_track_error"):
            scale = max(scale, 1.0)  # zero by symmetry in straight runs: round-off floors
        worst = float(np.max(np.abs(value - reference)))
        if not math.isfinite(worst) or worst > relative * scale:
            index = int(np.argmax(np.abs(value - reference)))
            problems.append(
                f"{name}: differs by {worst:.3g} (scale {scale:.3g}) at t = "
                f"{stored['time'][index]:g} s: {value[index]:.9g} against {reference[index]:.9g}"
            )
    return problems


if __name__ == "__main__":
    import sys

    # all cases, or those named: python -m tests.regression.histories [CASE ...]
    for case in sys.argv[1:] or CASES:
        print(f"{case}: written {write(case, run(case))}")
