"""Tests of the MoorDyn lumped-mass towline against the MoorPy quasi-static catenary.

Line of the flat-sand example: 250 m of 76 mm wire, 66 kg/m in air (602 N/m submerged),
EA 250 MN, 60 m of water. The vessel tow point is kept 5 m below the surface.
"""

from __future__ import annotations

import glob
import os
import tempfile

import numpy as np
import pytest

from ploughsim.engine.moordyn_line import DynamicTowline

DEPTH = 60.0
STILL = np.zeros(3)


def make_line(segments: int = 20, **options: float) -> DynamicTowline:
    return DynamicTowline(
        250.0, 0.076, 66.0, 2.5e8, segments=segments, water_depth=DEPTH, **options
    )


def settle(line: DynamicTowline, vessel, bridle, seconds: float = 1.0, dt: float = 0.01) -> None:
    line.initialise(vessel, bridle)
    for k in range(round(seconds / dt)):
        line.step(k * dt, dt, vessel, STILL, bridle, STILL)


def test_grounded_line_settles_to_catenary() -> None:
    vessel, bridle = np.array([220.0, 0.0, 55.0]), np.zeros(3)
    with make_line(segments=40) as line:
        settle(line, vessel, bridle)
        catenary_nodes = line.catenary_nodes(vessel, bridle)
        plough, ship = line.catenary_force_on_plough, line.catenary_force_on_vessel
        assert line.tension_at_vessel == pytest.approx(np.linalg.norm(ship), rel=0.01)
        # The plough force also carries the end node's half-segment weight (1.9 kN here),
        # which the continuous catenary puts on the seabed: compare the horizontal pull.
        assert line.force_on_plough[0] == pytest.approx(plough[0], rel=0.01)
        assert abs(line.force_on_plough[2]) == pytest.approx(
            line.submerged_weight_per_length * line.segment_length / 2, rel=0.01
        )
        assert np.max(np.abs(line.node_positions() - catenary_nodes)) < 0.5
        assert line.layback == pytest.approx(220.0)
        assert line.angle_at_plough == pytest.approx(0.0, abs=1e-3)
        assert line.angle_at_vessel > 0.5


def test_suspended_line_carries_its_weight_and_matches_catenary() -> None:
    vessel, bridle = np.array([235.0, 0.0, 55.0]), np.array([0.0, 0.0, 20.0])
    with make_line() as line:
        settle(line, vessel, bridle)
        weight = line.submerged_weight_per_length * line.unstretched_length
        assert line.force_on_plough[2] + line.force_on_vessel[2] == pytest.approx(-weight, rel=0.01)
        assert line.tension_at_plough == pytest.approx(
            np.linalg.norm(line.catenary_force_on_plough), rel=0.01
        )
        assert line.tension_at_vessel == pytest.approx(
            np.linalg.norm(line.catenary_force_on_vessel), rel=0.01
        )
        assert line.node_positions()[:, 2].min() > 0.5
        assert line.touchdown_distance() == 0.0
        assert line.angle_at_plough < 0.0 < line.angle_at_vessel


def test_frame_shift_puts_resting_nodes_on_ploughsim_seabed() -> None:
    vessel, bridle = np.array([220.0, 0.0, 55.0]), np.zeros(3)
    with make_line() as line:
        settle(line, vessel, bridle, seconds=0.2)
        nodes = line.node_positions()
        grounded = nodes[nodes[:, 2] < 0.5]
        assert len(grounded) > 5
        np.testing.assert_allclose(grounded[:, 2], 0.0, atol=0.01)
        assert nodes[0] == pytest.approx(bridle)
        assert nodes[-1] == pytest.approx(vessel)
        # The catenary grounds 175 m of line; the touchdown node is within a segment of it.
        assert line.touchdown_distance() == pytest.approx(175.0, abs=line.segment_length)


def test_no_files_left_and_nothing_printed(
    capfd: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path
) -> None:
    # a private temporary folder: other processes' MoorDyn lines (a parallel test run)
    # come and go in the shared one and would make the comparison below flaky
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    pattern = os.path.join(tempfile.gettempdir(), "ploughsim_moordyn_*")
    before = set(glob.glob(pattern))
    line = make_line()
    settle(line, np.array([220.0, 0.0, 55.0]), np.zeros(3), seconds=0.05)
    directory = line._directory
    assert directory is not None and os.path.isdir(directory)
    line.close()
    line.close()
    assert not os.path.exists(directory)
    assert set(glob.glob(pattern)) == before
    out, err = capfd.readouterr()
    assert out == ""
    assert "MoorDyn" not in err


def test_default_internal_step_divides_coupling_step() -> None:
    line = make_line()
    steps = 0.01 / line.internal_time_step
    assert steps == pytest.approx(round(steps))
    wave_speed = np.sqrt(2.5e8 / 66.0)
    assert line.internal_time_step <= 0.5 * line.segment_length / wave_speed


def test_step_before_initialise_raises() -> None:
    with pytest.raises(RuntimeError):
        make_line().step(0.0, 0.01, np.ones(3), STILL, np.zeros(3), STILL)


def test_moordyn_output_is_kept_and_shown_only_when_asked_for(tmp_path, capfd) -> None:
    vessel, bridle = np.array([220.0, 0.0, 55.0]), np.zeros(3)
    with make_line() as line:
        settle(line, vessel, bridle, seconds=0.1)
    assert capfd.readouterr().out == ""  # quiet by default
    folder = tmp_path / "moordyn"
    with make_line(output_directory=str(folder)) as line:
        settle(line, vessel, bridle, seconds=0.1)
    names = {path.name for path in folder.iterdir()}
    assert "towline.dat" in names
    assert any(name.endswith(".log") for name in names), names
    assert any("Line1" in name for name in names), names


@pytest.mark.parametrize("slope_degrees", [3.0, -3.0])
def test_line_on_a_sloped_seafloor_settles_to_moorpys_sloped_catenary(slope_degrees) -> None:
    """MoorPy's catenary with a seabed slope (its ``alpha``) is the independent reference;
    on MoorDyn's default flat bed the same ends would give some 50 % more horizontal pull."""
    from moorpy.Catenary import catenary

    from ploughsim.model.dynamic_towline import SeafloorGrid

    slope = np.tan(np.radians(slope_degrees))
    grid = SeafloorGrid.sampled(lambda x, y: slope * x, (-50.0, 300.0), (-20.0, 20.0), 2.0)
    vessel, bridle = np.array([230.0, 0.0, 55.0]), np.zeros(3)
    with make_line(segments=50, seafloor=grid) as line:
        # the grounded length slides into place against the bed's damping: about 90 s
        settle(line, vessel, bridle, seconds=100.0)
        w = line.submerged_weight_per_length
        _, _, horizontal, vertical, info = catenary(
            230.0, 55.0, 250.0, 2.5e8, w, CB=0.0, alpha=slope_degrees, plots=1
        )
        assert -line.force_on_vessel[0] == pytest.approx(-horizontal, rel=0.01)
        assert -line.force_on_vessel[2] == pytest.approx(-vertical, rel=0.01)
        nodes = line.node_positions()
        clearance = nodes[:, 2] - slope * nodes[:, 0]
        assert clearance.min() > -0.01  # on the bed, not through it
        assert line.touchdown_distance(0.05) == pytest.approx(info["LBot"], abs=line.segment_length)
