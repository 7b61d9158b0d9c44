"""The vessel's tow point: motion time series, and bollard-pull-limited speed.

Independent references: the closed-form first-order speed response and deceleration of
the surge equation; a motion file sampled from the same sine as the deck's regular heave
(a second method for the same tow point motion); the steady towing state at the speed
the bollard-limited vessel settles to, whose pull must equal the bollard pull.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.deck.loader import DeckError
from ploughsim.vessel import BollardPullDrive, MotionSeriesError, read_motion_series

EXAMPLE = Path(__file__).parent.parent / "examples" / "flat_sand.toml"


def test_speed_keeping_recovers_with_the_response_time_constant() -> None:
    drive = BollardPullDrive(set_speed=0.1, bollard_pull=1e6, mass=4e6, response_time=10.0)
    speed = 0.0
    for _ in range(1000):  # 10 s in steps of 0.01 s against a pull well below the limit
        speed = drive.next_speed(speed, pull=2e5, time_step=0.01)
    assert speed == pytest.approx(0.1 * (1.0 - math.exp(-1.0)), rel=1e-9)


def test_pull_above_the_bollard_pull_decelerates_at_the_force_deficit_over_mass() -> None:
    drive = BollardPullDrive(set_speed=0.1, bollard_pull=1e6, mass=4e6, response_time=10.0)
    speed = drive.next_speed(0.1, pull=1.2e6, time_step=0.5)
    assert speed == pytest.approx(0.1 - 0.5 * 0.2e6 / 4e6)
    assert drive.next_speed(0.001, pull=5e6, time_step=1.0) == 0.0  # holds station


def write_motion(path: Path, header: str, rows) -> Path:
    path.write_text(header + "\n" + "\n".join(",".join(f"{v:.9g}" for v in r) for r in rows))
    return path


def test_motion_file_units_and_spline(tmp_path) -> None:
    time = np.arange(0.0, 20.01, 0.1)
    heave_feet = np.sin(2 * math.pi * time / 8.0) / 0.3048  # 1 m in feet
    path = write_motion(tmp_path / "m.csv", "time [s],heave [ft],surge [cm]",
                        zip(time, heave_feet, 50.0 * np.ones_like(time), strict=True))  # fmt: skip
    series = read_motion_series(path)
    offset, rate = series(3.05)
    assert offset[2] == pytest.approx(math.sin(2 * math.pi * 3.05 / 8.0), abs=1e-4)
    assert rate[2] == pytest.approx(2 * math.pi / 8.0 * math.cos(2 * math.pi * 3.05 / 8.0),
                                    abs=1e-3)  # fmt: skip
    # the 0.5 m surge at t = 0 is taken off, so the run starts from the steady state
    assert offset[0] == pytest.approx(0.0, abs=1e-12)
    assert series.shift[0] == pytest.approx(0.5)
    with pytest.raises(MotionSeriesError, match="the run needs 0 s to 30 s"):
        series.check_covers(30.0)


@pytest.mark.parametrize(
    ("header", "rows", "pattern"),
    [
        ("heave", [(0.0,), (1.0,)], "missing column 'time'"),
        ("time,speed", [(0, 1), (1, 1), (2, 1), (3, 1)], "no surge, sway or heave"),
        ("time,heave", [(0, 0), (1, 0), (1, 0), (2, 0)], "increase strictly"),
        ("time,heave [kg]", [(0, 0), (1, 0), (2, 0), (3, 0)], "'heave'"),
        ("time,heave", [(0, 0), (1, 80), (2, 0), (3, 0)], "at most 50 m"),
        ("time,heave", [(1, 0), (2, 0), (3, 0), (4, 0)], "must include t = 0 s"),
    ],
)
def test_bad_motion_files_are_refused_naming_the_column(tmp_path, header, rows, pattern):
    with pytest.raises(MotionSeriesError, match=pattern):
        read_motion_series(write_motion(tmp_path / "m.csv", header, rows))


def test_a_deck_whose_motion_file_is_too_short_is_refused(tmp_path) -> None:
    path = write_motion(tmp_path / "m.csv", "time,heave", [(t, 0.0) for t in range(6)])
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {"vessel.motion_file": str(path), "solver.duration": 8.0}
    )
    with pytest.raises(DeckError, match="vessel.motion_file.*the run needs 0 s to 8 s"):
        ploughsim.simulate(scenario)


def test_motion_file_heave_reproduces_the_regular_heave(tmp_path) -> None:
    time = np.arange(0.0, 8.5, 0.05)
    path = write_motion(tmp_path / "heave.csv", "time [s],heave [m]",
                        zip(time, np.sin(2 * math.pi * time / 6.0), strict=True))  # fmt: skip
    base = ploughsim.load_scenario(EXAMPLE).with_changes({"solver.duration": 8.0})
    regular = ploughsim.simulate(
        base.with_changes({"vessel.heave_amplitude": "1 m", "vessel.heave_period": "6 s"})
    ).data
    measured = ploughsim.simulate(base.with_changes({"vessel.motion_file": str(path)})).data
    spread = float(regular.tow_force.max() - regular.tow_force.min())
    assert spread > 1e5  # the heave does load the line
    difference = np.abs(measured.tow_force.values - regular.tow_force.values).max()
    assert difference < 0.01 * spread
    assert np.abs(measured.vessel_position - regular.vessel_position).max() < 1e-3


def test_bollard_limited_vessel_settles_where_the_steady_pull_equals_the_bollard_pull(engine):
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {"solver.duration": 40.0, "solver.engine": engine}
    )
    full_speed = ploughsim.steady_state(scenario)
    bollard_pull = 0.85 * full_speed.tow_force
    limited = ploughsim.simulate(
        scenario.with_changes(
            {
                "vessel.bollard_pull": bollard_pull,
                "vessel.mass": 2e6,
                "vessel.speed_response_time": 5.0,
            }
        )  # fmt: skip
    )
    assert limited.completed, limited.termination
    late = limited.data.sel(time=slice(30.0, None))
    speed = float(late.vessel_speed.mean())
    assert speed < 0.8 * scenario.deck.vessel.speed  # the vessel slowed down
    assert float(late.speed.mean()) == pytest.approx(speed, rel=0.01)  # the plough follows
    assert float(late.vessel_pull.mean()) == pytest.approx(bollard_pull, rel=0.005)
    # second method: the steady towing state at the settled speed has the same tow force
    steady = ploughsim.steady_state(scenario.with_changes({"vessel.speed": speed}))
    assert float(late.tow_force.mean()) == pytest.approx(steady.tow_force, rel=0.005)
    kinds = [event["kind"] for event in limited.summary()["events"]]
    assert "bollard_pull_limit" in kinds
    # the run started there, in steady towing at the speed the bollard pull holds
    assert float(limited.data.vessel_speed[0]) == pytest.approx(speed, rel=0.01)
    assert float(abs(limited.data.share_depth - 2.0).max()) < 1e-3


def test_cli_refuses_a_deck_whose_motion_file_is_missing(tmp_path, capsys) -> None:
    from ploughsim.cli import main

    deck = tmp_path / "deck.toml"
    text = EXAMPLE.read_text().replace(
        'speed = "300 m/h"', 'speed = "300 m/h"\nmotion_file = "gone.csv"'
    )
    deck.write_text(text.replace('duration = "300 s"', 'duration = "2 s"'))
    out = tmp_path / "out"
    assert main(["run", str(deck), "--out", str(out), "--quiet"]) == 2
    assert "vessel.motion_file" in capsys.readouterr().err
    assert not out.exists()


def test_a_steady_tow_beyond_the_towing_limits_is_reported(capsys, tmp_path) -> None:
    from ploughsim.build import build_plough_model
    from ploughsim.cli import main
    from ploughsim.model.towing_limits import towing_limit_warnings

    scenario = ploughsim.load_scenario(EXAMPLE)
    steady = ploughsim.steady_state(scenario)
    assert towing_limit_warnings(build_plough_model(scenario).towing_limits, steady) == []
    below = 0.9 * steady.tow_force
    limited = scenario.with_changes(
        {"vessel.bollard_pull": below, "towline.winch": {"render_tension": below},
         "plough.rated_tow_force": below}
    )  # fmt: skip
    limits = build_plough_model(limited).towing_limits
    messages = towing_limit_warnings(limits, ploughsim.steady_state(limited))
    assert [m.split(" ")[0] for m in messages] == [
        "vessel.bollard_pull", "towline.winch.render_tension", "the"
    ]  # fmt: skip
    assert "plough.rated_tow_force" in messages[2]
    deck = tmp_path / "deck.toml"
    deck.write_text(
        EXAMPLE.read_text().replace(
            'speed = "300 m/h"', f'speed = "300 m/h"\nbollard_pull = {below}'
        )
    )
    assert main(["check", str(deck)]) == 0
    assert "warning: vessel.bollard_pull" in capsys.readouterr().out
