"""Invalid decks are refused with the dotted key named, exit code 2 and nothing written."""

from __future__ import annotations

import math
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ploughsim
from ploughsim.cli import main
from ploughsim.deck.loader import DeckError, validate_raw

EXAMPLE = Path("examples/flat_sand.toml")
RAW = tomllib.loads(EXAMPLE.read_text())
BASE = ploughsim.load_scenario(EXAMPLE)

# Numeric keys that must be strictly positive (mass, lengths, stiffness, speed, ...).
POSITIVE_KEYS = [
    "plough.body.mass",
    "plough.share.width",
    "plough.share.height",
    "plough.skids.contact_stiffness",
    "plough.skids.arm_mass",
    "plough.heel.contact_stiffness",
    "plough.steering.frame_mass",
    "plough.effective_density",
    "soil.permeability",
    "towline.length",
    "vessel.speed",
    "control.target_depth",
    "solver.duration",
    "solver.time_step",
]


def _raw_with(dotted: str, value):
    raw = tomllib.loads(EXAMPLE.read_text())
    target = raw
    *parents, leaf = dotted.split(".")
    for key in parents:
        target = target.setdefault(key, {})
    target[leaf] = value
    return raw


def _refused_key(raw) -> list[str]:
    with pytest.raises(DeckError) as error:
        validate_raw(raw)
    return [key for key, _ in error.value.problems]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    key=st.sampled_from(POSITIVE_KEYS),
    value=st.one_of(
        st.floats(max_value=0.0, allow_nan=False),
        st.just(math.nan),
        st.just(math.inf),
        st.just(-math.inf),
    ),
)
def test_non_positive_or_non_finite_values_are_refused_naming_the_key(key, value):
    keys = _refused_key(_raw_with(key, value))
    assert key in keys


@settings(max_examples=30, deadline=None)
@given(
    key=st.sampled_from(POSITIVE_KEYS),
    unit=st.sampled_from(["kg", "s", "N", "m/s", "deg", "Pa", "bananas"]),
)
def test_wrong_units_are_refused(key, unit):
    expected_dimension_is_unit = {
        "plough.body.mass": "kg",
        "plough.skids.arm_mass": "kg",
        "plough.steering.frame_mass": "kg",
        "solver.duration": "s",
        "solver.time_step": "s",
        "vessel.speed": "m/s",
        "soil.permeability": "m/s",
    }.get(key)
    if unit == expected_dimension_is_unit:
        return
    keys = _refused_key(_raw_with(key, f"1.0 {unit}"))
    assert key in keys


@settings(max_examples=30, deadline=None)
@given(
    section=st.sampled_from(
        ["plough", "plough.body", "soil", "seabed", "towline", "vessel", "control", "solver"]
    ),
    name=st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=3, max_size=12),
)
def test_unknown_keys_are_refused(section, name):
    known = set(BASE.deck.model_dump(mode="python").get(section.split(".")[0], {}))
    if name in known or name in ("preset", "model", "body", "share", "heel", "skids", "steering"):
        return
    keys = _refused_key(_raw_with(f"{section}.{name}", 1.0))
    assert f"{section}.{name}" in keys


@pytest.mark.parametrize(
    ("dotted", "value", "message"),
    [
        ("soil.model", "sand_magic", "allowed"),
        ("soil.preset", "quicksand", "allowed"),
        ("plough.preset", "bulldozer", "allowed"),
        ("control.target_depth", 2.7, "plough.share.height"),
        ("control.target_depth", 0.5, "reach"),
        ("plough.share.penetration_angle", "120 deg", "between 5 deg and 85 deg"),
    ],
)
def test_out_of_range_and_unknown_names_give_the_allowed_values(dotted, value, message):
    raw = _raw_with(dotted, value)
    with pytest.raises(DeckError) as error:
        scenario = ploughsim.Scenario(validate_raw(raw))
        from ploughsim.build import build_plough_model

        build_plough_model(scenario)
    text = str(error.value)
    assert dotted.split(".")[0] in text and message in text


@pytest.mark.parametrize("command", ["run", "check"])
def test_cli_refuses_a_bad_deck_with_exit_2_and_writes_nothing(tmp_path, command, capsys):
    deck = tmp_path / "bad.toml"
    deck.write_text(EXAMPLE.read_text().replace('target_depth = "2.0 m"', 'target_depth = "-2 m"'))
    out = tmp_path / "results"
    arguments = [command, str(deck)] + (["--out", str(out)] if command == "run" else [])
    assert main(arguments) == 2
    assert "control.target_depth" in capsys.readouterr().err
    assert not out.exists()


def test_command_line_entry_point_exit_code():
    bad = subprocess.run(
        [sys.executable, "-m", "ploughsim.cli", "check", "no-such-deck.toml"],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2
    assert "no such deck file" in bad.stderr
