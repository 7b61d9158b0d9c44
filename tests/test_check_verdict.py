"""``check`` reaches the verdict ``run`` does: a depth check accepts is a depth that solves.

Before, the onshore deck at 0.40 m passed ``check`` (the linkage alone reaches 0.400 m)
and ``steady_state`` then refused it in ``run``. Now both refuse it with the same message,
which gives the depths that do solve, found with the same steady solve the run starts
from (reference: that solve, at and just past the limits it reports).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import ploughsim
from ploughsim.cli import main
from ploughsim.depth_range import DEPTH_RESOLUTION, solved_depth_range
from ploughsim.steady import SteadyStateError

EXAMPLE = Path(__file__).parent.parent / "examples" / "onshore_field_trial.toml"


@pytest.fixture(scope="module")
def onshore_range():
    return solved_depth_range(ploughsim.load_scenario(EXAMPLE))


def test_the_reported_limits_solve_and_just_beyond_them_nothing_does(onshore_range):
    shallow, deep = onshore_range
    scenario = ploughsim.load_scenario(EXAMPLE)
    for depth in (shallow, deep):
        ploughsim.steady_state(scenario.with_changes({"control.target_depth": depth}))
    with pytest.raises((SteadyStateError, ploughsim.DeckError)):
        beyond = shallow - 2 * DEPTH_RESOLUTION
        ploughsim.steady_state(scenario.with_changes({"control.target_depth": beyond}))


def test_check_and_run_refuse_an_unsolvable_depth_alike(tmp_path, capsys, onshore_range):
    deck = tmp_path / "shallow.toml"
    text = EXAMPLE.read_text(encoding="utf-8")
    text = text.replace('target_depth = "0.8 m"', 'target_depth = "0.40 m"')
    deck.write_text(text)  # its results would go to out/ beside it
    assert main(["check", str(deck)]) == 2
    checked = capsys.readouterr().err
    assert main(["run", str(deck), "--quiet"]) == 2
    ran = capsys.readouterr().err
    assert checked == ran
    assert "control.target_depth" in checked
    low, high = (float(v) for v in re.findall(r"(\d+\.\d+) m to (\d+\.\d+) m", checked)[0])
    assert (low, high) == pytest.approx(onshore_range, abs=0.006)
    assert not (tmp_path / "out").exists()  # nothing written


@pytest.mark.parametrize(
    ("key", "tables"),
    [
        (
            "control.depth.target_schedule",
            '[control.depth]\nmode = "closed_loop"\ntarget_schedule = [[5.0, 3.0]]\n',
        ),
        # 1 rad = 57 deg, beyond the prototype's 15 deg
        ("control.steering.angle_schedule", "[control.steering]\nangle_schedule = [[5.0, 1.0]]\n"),
    ],
)
def test_check_refuses_a_schedule_run_refuses(tmp_path, capsys, key, tables):
    """Before, these were refused only when the controllers were set up, after the run's
    steady start; ``check`` never got there and passed them."""
    deck = tmp_path / "schedule.toml"
    deck.write_text(EXAMPLE.read_text(encoding="utf-8") + "\n" + tables)
    assert main(["check", str(deck)]) == 2
    checked = capsys.readouterr().err
    assert main(["run", str(deck), "--quiet"]) == 2
    assert capsys.readouterr().err == checked
    assert key in checked
    assert not (tmp_path / "out").exists()  # nothing written
