"""The winch: payout and haul-in of towline length, and render under snatch loads.

Independent references: the integral of the payout schedule (closed form); the MoorPy
quasi-static catenary of the paid-out length for the MoorDyn line; the render law's own
bound on the tension (render tension times one plus the band) against the same heave
without a winch.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.deck.loader import DeckError
from ploughsim.engine.moordyn_line import DynamicTowline
from ploughsim.model.winch import Winch

EXAMPLE = Path(__file__).parent.parent / "examples" / "flat_sand.toml"
STILL = np.zeros(3)


def test_scheduled_payout_integrates_the_rate_schedule() -> None:
    # rate 0.2 m/s ramping to 0 at 10 s, then hauling in at -0.1 m/s from 20 s
    winch = Winch(100.0, [(0.0, 0.2), (10.0, 0.0), (20.0, 0.0), (20.001, -0.1)],
                  None, 0.5, 0.05, 50.0, 150.0)  # fmt: skip
    step = 0.01
    for index in range(3000):
        winch.advance(index * step, step, tension=1e6)
    # 0.5 * 0.2 m/s * 10 s paid out, then 10 s of -0.1 m/s hauled in
    assert winch.length == pytest.approx(100.0 + 1.0 - 1.0, abs=2e-3)
    assert winch.rate == pytest.approx(-0.1)
    assert not winch.rendering


def test_render_rate_ramps_over_the_band_and_lengths_stay_within_limits() -> None:
    winch = Winch(100.0, [(0.0, -1.0)], 1e5, 0.5, 0.1, 99.0, 101.0)
    assert winch.render_rate(0.9e5) == 0.0
    assert winch.render_rate(1.05e5) == pytest.approx(0.25)
    assert winch.render_rate(2e5) == pytest.approx(0.5)
    for index in range(300):  # hauls in at 1 m/s: stops at the minimum length
        winch.advance(index * 0.01, 0.01, tension=0.0)
    assert winch.length == pytest.approx(99.0)
    for index in range(300):  # rendering at full speed wins over hauling in
        winch.advance(index * 0.01, 0.01, tension=1e6)
    assert winch.rendering
    assert winch.length == pytest.approx(100.5)


def test_paid_out_moordyn_line_settles_on_the_catenary_of_its_new_length() -> None:
    vessel, bridle = np.array([230.0, 0.0, 55.0]), np.zeros(3)
    with DynamicTowline(250.0, 0.076, 66.0, 2.5e8, segments=20, water_depth=60.0,
                        internal_time_step=2e-4) as line:  # fmt: skip
        line.initialise(vessel, bridle)
        before = line.tension_at_vessel
        step, length, rate = 0.01, 250.0, 1.0  # 5 m paid out over 5 s, then 20 s to settle
        for index in range(2500):
            if index < 500:
                length += rate * step
                line.set_unstretched_length(length, rate)
            elif index == 500:
                line.set_unstretched_length(length, 0.0)
            line.step(index * step, step, vessel, STILL, bridle, STILL)
        assert line.unstretched_length == pytest.approx(255.0)
        line.catenary_nodes(vessel, bridle)  # MoorPy's catenary of the new length
        expected = np.linalg.norm(line.catenary_force_on_vessel)
        assert line.tension_at_vessel == pytest.approx(expected, rel=0.01)
        assert line.tension_at_vessel < 0.9 * before  # paying out slackened the line


def heaving(changes: dict, engine: str):
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {"solver.duration": 10.0, "vessel.heave_amplitude": "1 m",
         "vessel.heave_period": "6 s", "solver.engine": engine, **changes}
    )  # fmt: skip
    results = ploughsim.simulate(scenario)
    assert results.completed, results.termination
    return results.data


def test_render_holds_snatch_loads_near_the_render_tension(engine) -> None:
    free = heaving({}, engine)
    mean = float(free.tow_force_vessel.mean())
    render, band = 1.05 * mean, 0.05
    held = heaving({"towline.winch": {"render_tension": render, "render_band": band}}, engine)
    assert float(free.tow_force_vessel.max()) > 1.15 * mean  # heave snatches the line
    assert float(held.tow_force_vessel.max()) <= render * (1.0 + band) * 1.01
    assert float(held.towline_length[-1]) > 250.0  # the winch paid out
    assert float(held.winch_payout_rate.max()) > 0.0
    events = [event["kind"] for event in ploughsim.Results(held).summary()["events"]]
    assert "winch_render" in events
    # the winch's work on the line is in the energy audit
    assert abs(float(held.energy_balance_error[-1])) < 0.01


def test_vessel_heave_work_closes_the_energy_audit_of_an_elastic_line(engine) -> None:
    data = heaving({}, engine)
    assert abs(float(data.energy_balance_error[-1])) < 1e-3


def test_a_winch_on_a_catenary_line_is_refused() -> None:
    scenario = ploughsim.load_scenario(EXAMPLE)
    with pytest.raises(DeckError, match="towline.winch"):
        scenario.with_changes(
            {"towline.kind": "catenary", "towline.submerged_weight_per_length": 600.0,
             "towline.winch": {"render_tension": 1e6}}
        )  # fmt: skip


@pytest.mark.parametrize(
    ("changes", "pattern"),
    [
        ({"towline.winch": {"payout_schedule": [[0, 0], [0, 1]]}}, "towline.winch.payout_schedule"),
        ({"towline.winch": {"payout_schedule": [[0, 9]]}}, "within \\+/- 5 m/s"),
        ({"towline.winch": {"render_speed": "9 m/s"}}, "towline.winch.render_speed"),
        ({"towline.winch": {"minimum_length": "300 m"}}, "towline.winch: minimum_length"),
        ({"vessel.motion_file": "motion.txt"}, "vessel.motion_file: must be a .csv"),
        ({"vessel.bollard_pull": "-5 kN"}, "vessel.bollard_pull"),
        ({"plough.rated_tow_force": 0.0}, "plough.rated_tow_force"),
    ],
)
def test_bad_winch_vessel_and_rating_keys_are_refused_naming_the_key(changes, pattern):
    with pytest.raises(DeckError, match=pattern):
        ploughsim.load_scenario(EXAMPLE).with_changes(changes)


def test_cli_refuses_a_bad_winch_with_exit_2_and_writes_nothing(tmp_path, capsys):
    from ploughsim.cli import main

    deck = tmp_path / "deck.toml"
    deck.write_text(EXAMPLE.read_text() + '\n[towline.winch]\nrender_speed = "9 m/s"\n')
    out = tmp_path / "out"
    assert main(["run", str(deck), "--out", str(out), "--quiet"]) == 2
    assert "towline.winch.render_speed" in capsys.readouterr().err
    assert not out.exists()
