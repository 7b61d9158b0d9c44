"""Slopes steeper than the plough can hold are reported (not refused)."""

from __future__ import annotations

import math
from pathlib import Path

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.cli import main
from ploughsim.model.slope_check import slope_warnings

EXAMPLE = Path(__file__).parent.parent / "examples" / "onshore_field_trial.toml"


def test_a_slope_steeper_than_atan_mu_is_reported_and_a_gentle_one_is_not():
    mu = 0.3  # sliding limit atan(0.3) = 16.7 deg without tow force
    steep = ploughsim.load_scenario(EXAMPLE).with_changes(
        {
            "seabed.kind": "slope",
            "seabed.longitudinal_slope": "18 deg",
            "plough.skids.friction_coefficient": mu,
        }
    )
    messages = slope_warnings(build_plough_model(steep))
    assert len(messages) == 1 and "longitudinal slope of 18.0 deg" in messages[0]
    assert f"{math.degrees(math.atan(mu)):.1f} deg" in messages[0]
    gentle = steep.with_changes({"seabed.longitudinal_slope": "10 deg"})
    assert slope_warnings(build_plough_model(gentle)) == []


def test_check_prints_the_warning(tmp_path, capsys):
    deck = tmp_path / "steep.toml"
    text = EXAMPLE.read_text().replace(
        'kind = "flat"\nwater_depth = 0.0                # onshore',
        'kind = "slope"\nwater_depth = 0.0\nlongitudinal_slope = "20 deg"',
    )
    text = text.replace(
        'preset = "onshore-prototype"',
        'preset = "onshore-prototype"\n\n[plough.skids]\nfriction_coefficient = 0.3',
    )
    deck.write_text(text)
    # no steady tow up 20 deg at any depth: check refuses it as run does, and says why
    assert main(["check", str(deck)]) == 2
    printed = capsys.readouterr()
    assert "warning: seabed: a longitudinal slope" in printed.out
    assert "no depth of this plough and soil solves" in printed.err


def test_a_deck_without_a_steady_state_is_refused_by_run(tmp_path, capsys):
    deck = tmp_path / "across.toml"
    # 0.40 m: inside the linkage's reach (0.400 m), but the shoes cannot reach the bed
    text = EXAMPLE.read_text().replace('target_depth = "0.8 m"', 'target_depth = "0.40 m"')
    deck.write_text(text)
    out = tmp_path / "results"
    assert main(["run", str(deck), "--out", str(out), "--quiet"]) == 2
    assert "no steady towing state" in capsys.readouterr().err
    assert not out.exists()
