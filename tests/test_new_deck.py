"""`ploughsim new` writes a complete deck from presets; `ploughsim presets NAME` shows one.

The physics check: a deck written by `new` runs unchanged, and raising its target depth
from 1.0 to 1.5 m raises the share's static resistance by the closed-form ratio of the
sand law's D^3 term, (1.5/1.0)^3 = 3.375, taken at the depths the runs reached.
"""

from __future__ import annotations

import itertools
import json
import tomllib

import pytest
import xarray as xr

from ploughsim import steady_state
from ploughsim.cli import main
from ploughsim.deck.commented_toml import line_comments
from ploughsim.deck.loader import load_scenario, validate_raw
from ploughsim.deck.new_deck import new_deck_text
from ploughsim.deck.presets import load_preset, preset_names, soil_preset_for_model


def _new(tmp_path, name="mine.toml", *options):
    deck = tmp_path / name
    code = main(["new", str(deck), *options])
    return code, deck


def test_a_new_deck_runs_unchanged_and_a_deeper_target_cuts_with_the_cube_law(tmp_path, capsys):
    code, deck = _new(
        tmp_path, "cable.toml", "--plough", "cable-plough-18t", "--soil", "dense-sand",
        "--duration", "6 s",
    )  # fmt: skip
    assert code == 0
    assert main(["check", str(deck)]) == 0
    assert main(["run", str(deck), "--quiet"]) == 0  # results go to out/cable beside it
    shallow = json.loads((tmp_path / "out" / "cable" / "summary.json").read_text())
    assert not (tmp_path / "out" / "cable" / "timeseries.csv").exists()  # opt-in
    text = deck.read_text()
    assert text.count('target_depth = "1.0 m"') == 1
    deeper = tmp_path / "deeper.toml"
    deeper.write_text(text.replace('target_depth = "1.0 m"', 'target_depth = "1.5 m"'))
    assert main(["run", str(deeper), "--quiet", "--out", str(tmp_path / "deeper")]) == 0
    deep = json.loads((tmp_path / "deeper" / "summary.json").read_text())
    depths = [run["channels"]["share_depth"]["mean"] for run in (shallow, deep)]
    assert depths == pytest.approx([1.0, 1.5], abs=0.01)  # the servo reaches its target
    static = [run["channels"]["soil_force_static"]["mean"] for run in (shallow, deep)]
    # G_s gamma' D^3: the ratio of the static terms is the cube of the depth ratio
    # (measured equal to 1e-13; 0.1 % still catches a D^2 law, which gives 2.25)
    assert static[1] / static[0] == pytest.approx((depths[1] / depths[0]) ** 3, rel=1e-3)
    tow = [run["channels"]["tow_force"]["mean"] for run in (shallow, deep)]
    assert tow[1] > tow[0] + (static[1] - static[0])  # the rate term grows with depth too
    # and the time domain settles where the steady solve of the edited deck says (a second
    # method; the runs start from it and stay steady, so 0.1 % is loose)
    assert tow[1] == pytest.approx(steady_state(load_scenario(deeper)).tow_force, rel=1e-3)
    capsys.readouterr()


def test_the_deck_holds_every_value_of_the_presets_with_a_source(tmp_path):
    code, deck = _new(
        tmp_path, "pipe.toml", "--plough", "pipeline-plough-180t", "--soil", "soft-clay"
    )
    assert code == 0
    written = tomllib.loads(deck.read_text())
    assert "preset" not in written["plough"] and "preset" not in written["soil"]
    assert written["plough"] == load_preset("ploughs", "pipeline-plough-180t")
    soil = load_preset("soils", "soft-clay")
    assert written["soil"] == soil_preset_for_model(soil, None, set(written["soil"]))
    # every key line is commented with where its value comes from, and a unit where the
    # schema gives one (a mass is [kg], a stiffness [N/m])
    lines = [line for line in deck.read_text().splitlines() if "=" in line.split("#")[0]]
    key_lines = [line for line in lines if not line.startswith(("#", " ", "title", "description"))]
    assert all("source:" in line for line in key_lines if not line.startswith("sources"))
    assert any(line.startswith('mass = "160 t"') and "[kg]" in line for line in key_lines)
    assert "heel_stiffness" not in deck.read_text()
    assert load_scenario(deck).deck.output.csv is False


@pytest.mark.parametrize(
    "plough, soil",
    [("pipeline-plough-180t", "dense-sand"), ("onshore-prototype", "dry-field-soil")],
)
def test_new_decks_of_the_other_ploughs_pass_check(tmp_path, plough, soil, capsys):
    code, deck = _new(tmp_path, "deck.toml", "--plough", plough, "--soil", soil)
    assert code == 0
    assert main(["check", str(deck)]) == 0
    assert "valid" in capsys.readouterr().out


def test_every_combination_of_presets_validates():
    for plough, soil, seabed in itertools.product(
        preset_names("ploughs"), preset_names("soils"), preset_names("seabeds")
    ):
        text = new_deck_text(plough, soil, seabed, name="deck")
        validate_raw(tomllib.loads(text))  # new_deck_text checks too: this says it did


def test_new_refuses_to_overwrite_and_bad_names(tmp_path, capsys):
    deck = tmp_path / "mine.toml"
    deck.write_text("# my own work\n")
    arguments = ["new", str(deck), "--plough", "cable-plough-18t", "--soil", "dense-sand"]
    assert main(arguments) == 2
    assert "--force" in capsys.readouterr().err
    assert deck.read_text() == "# my own work\n"
    assert main([*arguments, "--force"]) == 0
    assert tomllib.loads(deck.read_text())["plough"]["effective_density"] == 6320.0
    fresh = tmp_path / "fresh.toml"
    for option, bad, allowed in (
        ("--plough", "cable", "cable-plough-18t, onshore-prototype, pipeline-plough-180t"),
        ("--soil", "sand", "dense-sand, dry-field-soil, firm-clay, loose-sand, soft-clay"),
        ("--seabed", "hills", "flat, sandwaves, slope"),
    ):
        given = {"--plough": "cable-plough-18t", "--soil": "dense-sand", "--seabed": "flat"}
        given[option] = bad
        assert main(["new", str(fresh), *itertools.chain(*given.items())]) == 2
        message = capsys.readouterr().err
        assert f"{option}: unknown preset {bad!r}; allowed: {allowed}" in message
        assert "Traceback" not in message
        assert not fresh.exists()
    assert main(["new", str(fresh), *arguments[2:], "--duration", "-1 s"]) == 2
    assert "solver.duration: must be greater than 0 s" in capsys.readouterr().err
    assert not fresh.exists()


def test_presets_name_shows_values_units_and_sources(capsys):
    assert main(["presets", "cable-plough-18t"]) == 0
    text = capsys.readouterr().out
    assert 'mass = "16 t"   # mass in air [kg]; source: preset cable-plough-18t' in text
    assert "Gazetas (1991) footing" in text  # the preset line's own comment is its source
    assert "SMD cable plough datasheet" in text  # the preset's sources
    assert 'speed = "1 km/h"' in text  # and the job it comes with
    assert main(["presets", "dense-sand"]) == 0
    text = capsys.readouterr().out
    assert 'model = "sand_cathie_wintgens"' in text and 'model = "wedge_mechanics"' in text
    assert main(["presets", "nope"]) == 2
    assert "allowed: cable-plough-18t" in capsys.readouterr().err
    assert main(["presets"]) == 0
    assert "ploughs:" in capsys.readouterr().out


def test_line_comments_skip_a_hash_inside_a_string():
    text = 'a = "x # not a comment"   # the note\n[t.u]   # header note\nb = [1, 2]\nc = 3 # c\n'
    assert line_comments(text) == {
        ("a",): "the note",
        ("t", "u", ""): "header note",
        ("t", "u", "c"): "c",
    }


def test_a_new_deck_round_trips_its_results_attributes(tmp_path):
    # the deck as written (units as the preset wrote them) travels with the results
    code, deck = _new(
        tmp_path, "trial.toml", "--plough", "onshore-prototype", "--soil", "dry-field-soil",
        "--duration", "0.5 s",
    )  # fmt: skip
    assert code == 0
    assert main(["run", str(deck), "--quiet", "--out", str(tmp_path / "out")]) == 0
    data = xr.open_dataset(tmp_path / "out" / "results.nc")
    assert json.loads(data.attrs["deck_as_written"])["plough"]["body"]["mass"] == 10240
