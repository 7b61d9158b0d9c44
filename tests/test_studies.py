"""The studies as sweeps: sandwaves, steering, slopes, and their command line.

Tiny sweeps on the onshore prototype at 1 m/s keep the module fast: one sandwave case and
the flat reference, a ±4 deg steering pair (plus the zero-angle reference the study always
adds) over 10 m, and steady-state slope solves. The time-domain runs take 40 ms steps
(4 cm of travel at 1 m/s): the sandwave metrics agree with 10 ms steps to 0.1 %. One local
cluster of two workers is shared by the module (starting one takes seconds).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import ploughsim
from ploughsim.studies import add_study_commands, sandwave_study, slopes_study, steering_study
from ploughsim.studies.sandwaves import kinematic_depth_variation_ratio
from ploughsim.studies.steering import settling_distance, steering_angles

EXAMPLE = Path(__file__).parent.parent / "examples" / "onshore_field_trial.toml"


@pytest.fixture(scope="module")
def scenario():
    return ploughsim.load_scenario(EXAMPLE).with_changes({"solver.time_step": 0.04})


def reopened(store: Path) -> xr.Dataset:
    with xr.open_dataset(store / "sweep.nc") as dataset:
        return dataset.load()


def parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="ploughsim")
    add_study_commands(parser.add_subparsers(dest="command", required=True))
    return parser.parse_args(argv)


def test_kinematic_theory_matches_the_notes_table():
    ratios = np.array([0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0])
    # docs/references.md#plough-kinematics
    table = np.array([1.00, 0.99, 1.13, 0.84, 0.47, 0.17, 0.05])
    assert kinematic_depth_variation_ratio(ratios) == pytest.approx(table, abs=0.006)


def test_sandwave_study_gives_the_documented_metrics_and_files(scenario, scheduler, tmp_path):
    dataset = sandwave_study(
        scenario,
        wavelength_ratios=[0.5],
        heights=[0.1],
        speed=1.0,
        wavelengths=1.0,
        settling_lengths=1.0,
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
    )
    assert dataset["status"].dims == ("wavelength_ratio", "wave_height")
    assert dataset["status"].item() == "ok", dataset["failure_reason"].item()
    assert dataset["flat_status"].item() == "ok"
    units = {
        "tow_force_mean": "N",
        "tow_force_peak": "N",
        "share_depth_minimum": "m",
        "share_depth_maximum": "m",
        "depth_variation": "m",
        "depth_variation_ratio": "1",
        "kinematic_depth_variation_ratio": "1",
        "pitch_range": "degree",
        "ride_out": "1",
        "flat_tow_force_mean": "N",
        "flat_depth_variation": "m",
    }
    for name, unit in units.items():
        assert dataset[name].attrs["units"] == unit, name
    case = dataset.isel(wavelength_ratio=0, wave_height=0)
    assert float(case["depth_variation"]) == pytest.approx(
        float(case["share_depth_maximum"] - case["share_depth_minimum"])
    )
    assert float(case["depth_variation_ratio"]) == pytest.approx(
        float(case["depth_variation"]) / 0.1
    )
    # waves of half the plough length are bridged: the depth varies by about the height
    assert 0.6 < float(case["depth_variation_ratio"]) < 1.3
    assert float(dataset["flat_depth_variation"]) < 0.1 * float(case["depth_variation"])
    assert float(case["ride_out"]) == 0.0
    assert dataset["wavelength"].attrs["units"] == "m"
    assert dataset["wavelength"].item() == pytest.approx(0.5 * dataset.attrs["plough_length"])
    for name in ("sweep.nc", "depth_variation.png", "tow_force.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert float(reopened(tmp_path)["flat_tow_force_mean"]) == float(dataset["flat_tow_force_mean"])


def test_steering_study_is_mirror_symmetric(scenario, scheduler, tmp_path):
    dataset = steering_study(
        scenario,
        angles=[-4.0, 4.0],
        run_length=10.0,
        speed=1.0,
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
    )
    assert list(dataset["steering_angle"].values) == [-4.0, 0.0, 4.0]  # 0 added
    assert set(dataset["status"].values.ravel()) == {"ok"}
    assert dataset["steering_cylinder_force"].dims == (
        "steering_angle",
        "bridle_offset",
        "steering_cylinder",
    )
    assert dataset["skid_lateral_force"].attrs["units"] == "N"
    assert dataset["final_heading"].attrs["units"] == "degree"
    assert dataset["tow_force_increase"].attrs["units"] == "N"
    port = dataset.sel(steering_angle=4.0, bridle_offset=0.0)
    starboard = dataset.sel(steering_angle=-4.0, bridle_offset=0.0)
    for name in ("steering_offset", "final_lateral_position", "lateral_offset"):
        value = float(port[name])
        assert value != 0.0
        assert float(starboard[name]) == pytest.approx(-value, rel=1e-3), name
    assert float(port["steering_offset"]) > 0.0  # steered to port, the plough goes to port
    assert float(port["tow_force_increase"]) == pytest.approx(
        float(starboard["tow_force_increase"]), rel=1e-3, abs=1.0
    )
    assert dataset.sel(steering_angle=0.0)["tow_force_increase"].item() == 0.0
    assert (tmp_path / "steering.png").stat().st_size > 0
    assert reopened(tmp_path)["steering_offset"].shape == (3, 1)


def test_steering_angles_are_clipped_deduplicated_and_include_zero():
    assert steering_angles([-20.0, -15.0, 5.0], 15.0) == (-15.0, 0.0, 5.0)


def test_settling_distance_is_where_the_drift_rate_enters_its_band():
    distance = np.linspace(0.0, 10.0, 11)
    rate = 0.1 * (1.0 - np.exp(-distance))  # final 0.1: band 0.011
    final = 0.1
    expected = distance[np.nonzero(np.abs(rate - final) > 0.011)[0][-1] + 1]
    assert settling_distance(distance, rate, final) == expected
    assert settling_distance(distance, np.full(11, final), final) == 0.0


def test_slopes_on_a_transverse_slope_load_the_downhill_skid(scenario, scheduler, tmp_path):
    dataset = slopes_study(
        scenario,
        angles=[0.0, 4.0],
        directions=["transverse"],
        store=tmp_path,
        scheduler=scheduler,
        progress=False,
    )
    assert dataset.attrs["solution_method"] == "steady_state"
    assert dataset["skid_normal_force"].dims == ("slope_direction", "slope_angle", "skid")
    assert dataset["pitch"].attrs["units"] == "degree"
    assert dataset["skid_arm_joint_force_magnitude"].attrs["units"] == "N"
    level = dataset.sel(slope_direction="transverse", slope_angle=0.0)
    assert abs(float(level["roll"])) < 1e-6
    port, starboard = level["skid_normal_force"].values
    assert port == pytest.approx(starboard, rel=1e-6)
    # bed rising to port: starboard is downhill and carries more; the port side is up
    sloped = dataset.sel(slope_direction="transverse", slope_angle=4.0)
    port, starboard = sloped["skid_normal_force"].values
    assert starboard > 1.05 * port
    assert float(sloped["roll"]) > 0.0
    assert (tmp_path / "slopes.png").stat().st_size > 0
    assert set(reopened(tmp_path)["status"].values.ravel()) == {"ok"}


def test_the_command_line_runs_a_study_and_prints_a_table(scheduler, tmp_path, capsys):
    arguments = parse(
        ["study", "slopes", str(EXAMPLE), "--out", str(tmp_path), "--scheduler", scheduler]
        + ["--angles", "-2", "--directions", "transverse", "--quiet"]
    )
    assert arguments.handler(arguments) == 0
    printed = capsys.readouterr().out
    assert "transverse" in printed and "slopes.png" in printed
    assert (tmp_path / "sweep.nc").exists()


def test_the_command_line_refuses_a_bad_deck_with_exit_code_2(tmp_path, capsys):
    deck = tmp_path / "bad.toml"
    deck.write_text(EXAMPLE.read_text().replace('target_depth = "0.8 m"', "target_depth = -1"))
    for study in ("sandwaves", "steering", "slopes"):
        arguments = parse(["study", study, str(deck), "--out", str(tmp_path / study)])
        assert arguments.handler(arguments) == 2
        assert "control.target_depth" in capsys.readouterr().err
        assert not (tmp_path / study).exists()
