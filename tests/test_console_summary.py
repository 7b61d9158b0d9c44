"""The console summary of `ploughsim run`: one row a side, and why the two speeds differ."""

from __future__ import annotations

from ploughsim.cli import _summary_table


def _summary(vessel_speed: float, plough_speed: float) -> dict:
    def channel(mean, low, high, units="m s-1"):
        return {"units": units, "mean": mean, "minimum": low, "maximum": high}

    sides = {
        "units": "N",
        "mean": [300e3, 310e3],
        "minimum": [290e3, 295e3],
        "maximum": [320e3, 330e3],
    }
    return {
        "title": "synthetic",
        "termination": "completed",
        "simulated_time_s": 100.0,
        "distance_m": 8.0,
        "steady_window_start_s": 75.0,
        "channels": {
            "speed": channel(plough_speed, 0.01, 0.15),
            "vessel_speed": channel(vessel_speed, 0.0, 0.28),
            "skid_normal_force": sides,
            "depth_cylinder_force": sides,
            "steering_cylinder_force": sides,
            "skid_arm_joint_force": {"units": "N", "mean": [[1.0, 0.0, 2.0], [1.0, 0.0, 2.0]]},
        },
        "energy_balance_error": 0.0,
        "events": [],
    }


def test_each_side_has_its_own_row_under_mean_min_max():
    lines = _summary_table(_summary(0.0833, 0.0833)).splitlines()
    header = next(line for line in lines if line.lstrip().startswith("channel"))
    port = next(line for line in lines if line.lstrip().startswith("skid_normal_force port"))
    starboard = next(line for line in lines if "skid_normal_force starboard" in line)
    assert port.split()[-4:] == ["300", "290", "320", "kN"]  # mean, min, max of the port side
    assert starboard.split()[-4:] == ["310", "295", "330", "kN"]
    # the numbers stand under their column headings
    for column in ("mean", "min", "max"):
        end = header.index(column) + len(column)
        assert port[end - 1] != " " and (end == len(port) or port[end] == " ")
    assert "port/stbd" not in "\n".join(lines)


def test_the_summary_explains_a_vessel_speed_above_the_plough_speed():
    text = _summary_table(_summary(0.165, 0.081))
    assert "vessel_speed (0.165 m/s) is the size of the tow point's horizontal velocity" in text
    assert "surge and sway" in text and "progress over the run: 0.08 m/s" in text
    assert "note:" not in _summary_table(_summary(0.0833, 0.0834))  # calm water: no note
