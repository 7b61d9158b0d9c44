"""The wedge-mechanics share model inside the whole plough, against independent values.

A flat rectangular blade (vertical trench walls, no mouldboard, no side crescents) in
uniform sand without the rate term gives Reece's 2-D force times the width, with the McKyes-Ali
weight factor minimised here by a brute-force scan written in this file. In steady
towing with a horizontal towline the lumped balance of docs/references.md#force-balance,
:math:`T = F_h + \\mu (W' + F_v)`, must then hold for the whole multibody model.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from towing import steady_with_horizontal_towline

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.cli import main
from ploughsim.deck.loader import Scenario, validate_raw

EXAMPLES = Path(__file__).parent.parent / "examples"
FRICTION_ANGLE = math.radians(36.0)
WALL_FRICTION = math.radians(24.0)


def reece_weight_force_per_width(rake, phi, delta, unit_weight, depth):
    """Minimum over the rupture angle of gamma d^2 N_gamma (McKyes & Ali), by a scan."""
    beta = np.linspace(1e-4, math.pi / 2 - 1e-4, 400_001)
    factor = (1 / np.tan(rake) + 1 / np.tan(beta)) / (
        2 * (np.cos(rake + delta) + np.sin(rake + delta) / np.tan(beta + phi))
    )
    admissible = np.cos(rake + delta) + np.sin(rake + delta) / np.tan(beta + phi) > 0
    return unit_weight * depth**2 * float(factor[admissible].min())


def blade_scenario(**changes) -> Scenario:
    raw = tomllib.loads((EXAMPLES / "flat_sand.toml").read_text())
    raw["plough"]["share"] = {"side_angle": "90 deg", "mouldboard": False}
    raw["plough"]["skids"] = {"shoe_contact_points": 1}
    raw["plough"]["heel"] = {"contact_points": 1}
    raw["soil"] = {
        "model": "wedge_mechanics",
        "kind": "sand",
        "submerged_unit_weight": "10 kN/m^3",
        "dry_unit_weight": "16 kN/m^3",
        "friction_angle": FRICTION_ANGLE,
        "interface_friction_angle": WALL_FRICTION,
        "side_crescents": False,
        "rate_coefficient": 0.0,
        "lateral_resistance_ratio": 1.0,
    }
    raw["towline"] = {"kind": "rigid", "length": 250.0}
    scenario = Scenario(validate_raw(raw), EXAMPLES / "flat_sand.toml")
    return scenario.with_changes(changes) if changes else scenario


def test_blade_in_plough_satisfies_the_lumped_balance_with_reece_force():
    scenario = blade_scenario()
    scenario, steady = steady_with_horizontal_towline(scenario)
    assert abs(steady.tow_angle) < 1e-4
    deck = scenario.deck
    share = deck.plough.share
    depth = deck.control.target_depth
    rake = share.penetration_angle
    passive = share.width * reece_weight_force_per_width(
        rake, FRICTION_ANGLE, WALL_FRICTION, 10e3, depth
    )
    horizontal = passive * math.sin(rake + WALL_FRICTION)
    downward = passive * math.cos(rake + WALL_FRICTION)
    assert steady.soil_force_static == pytest.approx(horizontal, rel=2e-3)
    assert steady.share_vertical_force == pytest.approx(downward, rel=2e-3)
    weight = build_plough_model(scenario).geometry.total_submerged_weight
    mu = deck.plough.skids.friction_coefficient
    assert deck.plough.heel.friction_coefficient == mu
    lumped = horizontal + mu * (weight + downward)
    # regularised friction and share laws give slightly less than Coulomb (as for sand)
    assert steady.tow_force == pytest.approx(lumped, rel=0.005)


def test_wedge_line_of_action_reaches_the_moment_balance():
    """The centre of pressure sits at D/3 on the face for a blade: the body pitch agrees."""
    scenario = blade_scenario()
    model = build_plough_model(scenario).heel_and_share.soil
    depth = scenario.deck.control.target_depth
    along, height = model.resistance(depth, 0.08).centre_of_pressure
    rake = scenario.deck.plough.share.penetration_angle
    # weight term only: triangular pressure, resultant a third of the depth up the face
    assert height == pytest.approx(depth / 3.0, rel=2e-3)
    assert along == pytest.approx(-depth / 3.0 / math.tan(rake), rel=2e-3)


def test_time_domain_with_wedge_model_settles_on_its_steady_state():
    raw = tomllib.loads((EXAMPLES / "onshore_field_trial.toml").read_text())
    raw["soil"] = {"preset": "dry-field-soil", "model": "wedge_mechanics"}
    raw["solver"]["duration"] = 12.0
    scenario = Scenario(validate_raw(raw), EXAMPLES / "onshore_field_trial.toml")
    steady = ploughsim.steady_state(scenario)
    results = ploughsim.simulate(scenario, progress=False)
    assert results.completed
    tow = float(results.data.tow_force[-100:].mean())
    assert tow == pytest.approx(steady.tow_force, rel=2e-3)
    assert results.summary()["energy_balance_error"] < 0.02


def test_two_identical_layers_equal_the_uniform_soil():
    """A profile split into identical layers changes nothing (layering is exact for N_q)."""
    uniform = ploughsim.load_scenario(EXAMPLES / "layered_sand_over_clay.toml")
    sand = {
        "kind": "sand",
        "submerged_unit_weight": "10 kN/m^3",
        "friction_angle": "36 deg",
        "interface_friction_angle": "24 deg",
        "permeability": "1e-4 m/s",
    }
    layered = uniform.with_changes(
        {"soil.profile": {"layers": [{"top": 0.0, "bottom": 0.7, **sand}, {"top": 0.7, **sand}]}}
    )
    single = uniform.with_changes({"soil.profile": {"layers": [{"top": 0.0, **sand}]}})
    first = build_plough_model(layered).heel_and_share.soil.resistance(1.8, 0.08)
    second = build_plough_model(single).heel_and_share.soil.resistance(1.8, 0.08)
    assert first.static == pytest.approx(second.static, rel=1e-6)
    assert first.vertical == pytest.approx(second.vertical, rel=1e-6)


@pytest.mark.parametrize("deck", ["layered_sand_over_clay.toml", "cpt_profile.toml"])
def test_profile_example_decks_reach_their_target_depth(deck):
    scenario = ploughsim.load_scenario(EXAMPLES / deck)
    steady = ploughsim.steady_state(scenario)
    assert steady.share_depth == pytest.approx(scenario.deck.control.target_depth, abs=1e-6)
    assert steady.soil_force_static > 0.0


def test_geometry_command_writes_the_surface(tmp_path, capsys):
    assert main(["geometry", str(EXAMPLES / "flat_sand.toml"), "--out", str(tmp_path)]) == 0
    assert {p.name for p in tmp_path.iterdir()} >= {
        "share.stl",
        "share.png",
        "share_quantities.csv",
    }
    assert "mouldboard_area_m2" in capsys.readouterr().out


def test_geometry_command_refuses_an_impossible_mouldboard(tmp_path, capsys):
    raw = (EXAMPLES / "flat_sand.toml").read_text()
    raw = raw.replace(
        '[plough]\npreset = "pipeline-plough-180t"',
        '[plough]\npreset = "pipeline-plough-180t"\n\n'
        "[plough.share.mouldboard]\ninversion_height = 9.0",
    )
    deck = tmp_path / "deck.toml"
    deck.write_text(raw)
    out = tmp_path / "out"
    assert main(["geometry", str(deck), "--out", str(out)]) == 2
    message = capsys.readouterr().err
    assert "plough.share.mouldboard.inversion_height" in message
    assert not out.exists()


def test_model_comparison_study_runs(tmp_path, capsys):
    """The README's model comparison example, on two depths (every example is a test)."""
    import importlib.util

    path = EXAMPLES / "studies" / "compare_share_models.py"
    spec = importlib.util.spec_from_file_location("compare_share_models", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.main(["--out", str(tmp_path), "--depths", "1.4", "2.0"])
    assert (tmp_path / "share_models.png").exists()
    by_model = {}
    for row in rows:
        by_model.setdefault(row["model"], []).append(row["tow_force_kN"])
    for forces in by_model.values():
        assert forces[1] > forces[0]  # deeper costs more, whatever the model
    # the mouldboard adds its lift and weight terms
    assert by_model["wedge mechanics"][1] > by_model["wedge mechanics, no mouldboard"][1]


def test_rate_term_acts_on_the_sand_share_of_the_cut_only():
    """Sand over clay: the dilatant suction scales with the sand thickness over the depth."""
    scenario = ploughsim.load_scenario(EXAMPLES / "layered_sand_over_clay.toml")
    soil = scenario.deck.soil
    model = build_plough_model(scenario).heel_and_share.soil
    depth, speed = 1.8, 300.0 / 3600.0
    water_unit_weight = 1025.0 * 9.80665
    darcy = soil.rate_coefficient * water_unit_weight * speed / soil.permeability * depth**3
    cap = soil.cavitation_coefficient * water_unit_weight * (60.0 + 10.3) * depth**2
    full = 1.0 / (1.0 / darcy + 1.0 / cap)
    sand_thickness = 0.8  # the example's sand layer over clay
    rate = model.resistance(depth, speed).terms["rate"]
    assert rate == pytest.approx(full * sand_thickness / depth, rel=1e-9)
