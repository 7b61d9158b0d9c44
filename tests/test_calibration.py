"""Calibration of soil coefficients and friction against tow logs.

The synthetic logs are generated here with the lumped steady balance written out by hand
(docs/references.md#force-balance and 1.3),

    T = F_h + mu (W' + F_v),  F_h = G_s gamma' D^3 + (1/F_Darcy + 1/F_cap)^-1,  F_v = r F_h,

with W' from the deck's masses and effective density, independent of
ploughsim.calibration, and the fit has to find the coefficients they were made with.
"""

from __future__ import annotations

import json
import math
import tomllib
import types

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict
from towing import steady_with_horizontal_towline

import ploughsim
from ploughsim.calibration import (
    CalibrationError,
    TowLog,
    TowLogError,
    calibrate,
    lumped_tow_force,
    read_tow_log,
    submerged_weight,
    write_calibrated_deck,
    write_outputs,
)

G = 9.80665
WATER_UNIT_WEIGHT = 1025.0 * G
SAND_TRUTH = {"friction": 0.5, "static_coefficient": 2.5, "rate_coefficient": 0.008}
SAND_NOISE = 20e3  # [N], about 2 % of the tow force
# The example log shipped in examples/logs was made with these (see test_example_log).
EXAMPLE_LOG = "examples/logs/synthetic_sand_tow_log.csv"


@pytest.fixture(scope="module")
def sand():
    return ploughsim.load_scenario("examples/flat_sand.toml")


@pytest.fixture(scope="module")
def clay():
    return ploughsim.load_scenario("examples/flat_clay.toml")


@pytest.fixture(scope="module")
def onshore():
    return ploughsim.load_scenario("examples/onshore_field_trial.toml")


def hand_weight(deck):
    """W' = (body + frame + two arms) g (1 - rho_w / rho_eff); no buoyancy onshore."""
    plough = deck.plough
    mass = (
        plough.body.mass
        + plough.steering.frame_mass
        + 2.0 * (plough.skids.arm_mass + plough.skids.shoe_mass)
    )
    offshore = deck.seabed.water_depth > 0.0
    buoyancy = 1.0 - deck.seabed.water_density / plough.effective_density if offshore else 1.0
    return mass * G * buoyancy


def hand_sand(deck, depth, speed, friction, static_coefficient, rate_coefficient):
    soil = deck.soil
    water_depth = deck.seabed.water_depth
    unit_weight = soil.submerged_unit_weight if water_depth > 0 else soil.dry_unit_weight
    static = static_coefficient * unit_weight * depth**3
    if water_depth > 0:
        darcy = rate_coefficient * WATER_UNIT_WEIGHT * speed / soil.permeability * depth**3
        cap = soil.cavitation_coefficient * WATER_UNIT_WEIGHT * (water_depth + 10.3) * depth**2
        rate = 1.0 / (1.0 / darcy + 1.0 / cap)
    else:
        rate = 0.0
    horizontal = static + rate
    return horizontal + friction * (hand_weight(deck) + soil.vertical_force_ratio * horizontal)


def hand_clay(deck, depth, speed, friction, clay_coefficient, rate_factor_per_log_cycle):
    soil = deck.soil
    ratio = np.maximum(speed, soil.reference_velocity) / soil.reference_velocity
    horizontal = (
        clay_coefficient
        * soil.undrained_shear_strength
        * depth**2
        * (1.0 + rate_factor_per_log_cycle * np.log10(ratio))
    )
    return horizontal + friction * (hand_weight(deck) + soil.vertical_force_ratio * horizontal)


def grid(depths=(0.8, 2.2), speeds_per_hour=(100.0, 600.0)):
    depth, speed = np.meshgrid(np.linspace(*depths, 8), np.linspace(*speeds_per_hour, 6) / 3600)
    return depth.ravel(), speed.ravel()


def sand_log(deck, seed, noise=SAND_NOISE):
    depth, speed = grid()
    force = hand_sand(deck, depth, speed, **SAND_TRUTH)
    return TowLog(depth, speed, force + np.random.default_rng(seed).normal(0.0, noise, depth.size))


def assert_recovers(result, truth, noise):
    assert result.converged
    assert not result.warnings
    for name, value in truth.items():
        low, high = result.confidence_intervals[name]
        assert low <= value <= high, name
        assert abs(result.values[name] - value) <= 3.0 * result.standard_errors[name], name
    assert result.rms_error == pytest.approx(noise, rel=0.3)


def test_submerged_weight_is_mass_times_g_less_buoyancy(sand, onshore):
    assert submerged_weight(sand) == pytest.approx(hand_weight(sand.deck), rel=1e-12)
    # 180 t of solid steel in sea water: (1 - 1025/7850) of the weight in air.
    assert submerged_weight(sand) == pytest.approx(180e3 * G * (1 - 1025 / 7850), rel=1e-12)
    assert submerged_weight(onshore) == pytest.approx(hand_weight(onshore.deck), rel=1e-12)


def test_lumped_model_matches_hand_formula(sand, clay):
    depth, speed = grid()
    assert lumped_tow_force(sand, depth, speed, SAND_TRUTH) == pytest.approx(
        hand_sand(sand.deck, depth, speed, **SAND_TRUTH), rel=1e-12
    )
    clay_values = {"friction": 0.4, "clay_coefficient": 10.0, "rate_factor_per_log_cycle": 0.12}
    assert lumped_tow_force(clay, depth, speed, clay_values) == pytest.approx(
        hand_clay(clay.deck, depth, speed, **clay_values), rel=1e-12
    )


def test_sand_fit_recovers_known_coefficients(sand):
    result = calibrate(sand, sand_log(sand.deck, seed=1))
    assert result.parameter_names == ("friction", "static_coefficient", "rate_coefficient")
    assert_recovers(result, SAND_TRUTH, SAND_NOISE)
    assert result.number_of_points == 48 and result.degrees_of_freedom == 45
    assert result.r_squared > 0.99
    # The covariance is consistent with the reported errors and correlations.
    assert np.sqrt(np.diag(result.covariance)) == pytest.approx(
        list(result.standard_errors.values())
    )
    assert np.diag(result.correlation) == pytest.approx(1.0)


def test_sand_confidence_intervals_cover_the_truth(sand):
    seeds = range(100, 150)
    inside = {name: 0 for name in SAND_TRUTH}
    for seed in seeds:
        result = calibrate(sand, sand_log(sand.deck, seed))
        for name, value in SAND_TRUTH.items():
            low, high = result.confidence_intervals[name]
            inside[name] += low <= value <= high
    for name, count in inside.items():
        assert 0.85 <= count / len(seeds) <= 1.0, (name, count)


def test_clay_fit_recovers_known_coefficients(clay):
    truth = {"friction": 0.4, "clay_coefficient": 10.0, "rate_factor_per_log_cycle": 0.12}
    depth, speed = grid()
    noise = 5e3
    force = hand_clay(clay.deck, depth, speed, **truth)
    force = force + np.random.default_rng(2).normal(0.0, noise, depth.size)
    result = calibrate(clay, TowLog(depth, speed, force))
    assert result.parameter_names == tuple(truth)
    assert_recovers(result, truth, noise)


def test_onshore_drops_rate_coefficient_with_a_note(onshore):
    truth = {"friction": 0.6, "static_coefficient": 2.5}
    depth, speed = grid(depths=(0.3, 0.9))
    noise = 1e3
    force = hand_sand(onshore.deck, depth, speed, rate_coefficient=0.0, **truth)
    force = force + np.random.default_rng(3).normal(0.0, noise, depth.size)
    log = TowLog(depth, speed, force)
    for fit in (None, ["friction", "G_s", "G_d"]):
        result = calibrate(onshore, log, fit=fit)
        assert result.parameter_names == ("friction", "static_coefficient")
        assert any("rate_coefficient" in note and "onshore" in note for note in result.notes)
        assert_recovers(result, truth, noise)


def test_fixed_parameters_are_held(sand):
    log = sand_log(sand.deck, seed=1)
    result = calibrate(sand, log, fixed={"mu": 0.5})
    assert "friction" not in result.parameter_names
    assert result.fixed_values == {"friction": 0.5}
    assert_recovers(result, {k: v for k, v in SAND_TRUTH.items() if k != "friction"}, SAND_NOISE)
    only = calibrate(sand, log, fit=["static_coefficient"], fixed={"G_d": 0.008, "mu": 0.5})
    assert only.parameter_names == ("static_coefficient",)
    listed = calibrate(sand, log, fit="static_coefficient, G_d", fixed={"mu": 0.5})
    assert listed.values == pytest.approx(result.values)
    with pytest.raises(CalibrationError, match="both fitted and fixed"):
        calibrate(sand, log, fit=["friction"], fixed={"friction": 0.4})
    with pytest.raises(CalibrationError, match="unknown parameter 'G_x'"):
        calibrate(sand, log, fixed={"G_x": 1.0})
    with pytest.raises(CalibrationError, match="between 0 and 2"):
        calibrate(sand, log, fixed={"friction": 3.0})


def test_clay_rate_factor_is_dropped_below_the_reference_speed(clay):
    depth, speed = grid(speeds_per_hour=(20.0, 90.0))  # all below V_ref = 100 m/h
    truth = {"friction": 0.4, "clay_coefficient": 10.0}
    force = hand_clay(clay.deck, depth, speed, rate_factor_per_log_cycle=0.1, **truth)
    result = calibrate(clay, TowLog(depth, speed, force))
    assert result.parameter_names == ("friction", "clay_coefficient")
    assert any("rate_factor_per_log_cycle" in note for note in result.notes)
    assert result.values == pytest.approx(truth, rel=1e-6)


def test_collinear_parameters_give_a_warning_naming_them(sand):
    # G_d and k enter only through G_d / k: the log cannot tell them apart.
    result = calibrate(
        sand,
        sand_log(sand.deck, seed=1),
        fit=["friction", "static_coefficient", "rate_coefficient", "permeability"],
    )
    (warning,) = [w for w in result.warnings if "ill-conditioned" in w]
    assert "rate_coefficient" in warning and "permeability" in warning
    assert "static_coefficient" not in warning.split("determine")[1].split("independently")[0]


def test_unsupported_soil_model_is_refused(sand):
    class FutureSoilModel(BaseModel):
        model_config = ConfigDict(frozen=True)
        model: str = "future_model"
        friction_angle: float = 0.6

    deck = sand.deck.model_copy(update={"soil": FutureSoilModel()})
    scenario = types.SimpleNamespace(deck=deck, source=None)
    with pytest.raises(CalibrationError, match="sand_cathie_wintgens.*clay_undrained.*wedge"):
        calibrate(scenario, sand_log(sand.deck, seed=1))


def write_csv(path, header, rows):
    path.write_text("\n".join([",".join(header), *(",".join(map(str, r)) for r in rows)]) + "\n")
    return path


GOOD_ROWS = [(1.0, 0.1, 9e5), (1.5, 0.12, 1e6), (2.0, 0.08, 1.1e6)]


@pytest.mark.parametrize(
    ("header", "rows", "patterns"),
    [
        (["depth", "speed"], GOOD_ROWS, ["missing column 'tow_force'"]),
        (["depth", "speed", "tow_force"], [*GOOD_ROWS, (1.2, "nan", 1e6)], ["'speed'", "row 4"]),
        (["depth", "speed", "tow_force"], [*GOOD_ROWS, (1.2, -0.1, 1e6)], ["'speed'", "row 4"]),
        (["depth", "speed", "tow_force"], [("deep", 0.1, 1e6)], ["'depth'", "row 1", "'deep'"]),
        (["depth", "speed", "tow_force"], [(1.0, "", 1e6)], ["'speed'", "row 1", "empty"]),
        (["depth", "speed", "tow_force"], [(12.0, 0.1, 1e6)], ["'depth'", "at most 10 m"]),
        (["depth", "speed", "tow_force"], [(1.0, 4.0, 1e6)], ["'speed'", "at most 3 m/s"]),
        (["depth", "speed", "tow_force"], [(1.0, 0.1, 0.0)], ["'tow_force'", "greater than 0"]),
        (["depth", "speed [kg]", "tow_force"], GOOD_ROWS, ["'speed'", "kg"]),
    ],
)
def test_bad_logs_are_refused_naming_column_and_row(tmp_path, header, rows, patterns):
    path = write_csv(tmp_path / "log.csv", header, rows)
    with pytest.raises(TowLogError) as error:
        read_tow_log(path)
    for pattern in patterns:
        assert pattern in str(error.value)


def test_negative_speed_message_gives_the_allowed_range(tmp_path):
    path = write_csv(
        tmp_path / "log.csv", ["depth", "speed [m/h]", "tow_force"], [(1.0, -360, 1e6)]
    )
    with pytest.raises(TowLogError) as error:
        read_tow_log(path)
    message = str(error.value)
    assert "greater than 0 m/s and at most 3 m/s" in message
    assert "row 1 (line 2 of the file) has -360 m/h = -0.1 m/s" in message


def test_logs_that_cannot_determine_the_fit_are_refused(sand):
    depth, speed = grid()
    force = hand_sand(sand.deck, depth, speed, **SAND_TRUTH)
    pick = [0, 9, 18, 27, 36]  # five rows, each at another depth and speed
    with pytest.raises(TowLogError, match="5 rows.*at least 6"):
        calibrate(sand, TowLog(depth[pick], speed[pick], force[pick]))
    with pytest.raises(TowLogError, match="rate_coefficient .* cannot be fitted.*every speed"):
        calibrate(sand, TowLog(depth, np.full(depth.size, 0.1), force))
    with pytest.raises(TowLogError, match="static_coefficient .* cannot both be fitted"):
        calibrate(sand, TowLog(np.full(depth.size, 1.5), speed, force))
    # With the friction known, a constant depth is enough for G_s and G_d.
    level = np.full(depth.size, 1.5)
    level_force = hand_sand(sand.deck, level, speed, **SAND_TRUTH)
    result = calibrate(sand, TowLog(level, speed, level_force), fixed={"mu": 0.5})
    assert result.values["static_coefficient"] == pytest.approx(2.5, rel=1e-6)
    assert result.values["rate_coefficient"] == pytest.approx(0.008, rel=1e-6)


def test_units_in_headers_give_the_same_fit(sand, tmp_path):
    log = sand_log(sand.deck, seed=1)
    si = write_csv(
        tmp_path / "si.csv",
        ["depth", "speed", "tow_force"],
        [
            (repr(float(d)), repr(float(v)), repr(float(t)))
            for d, v, t in zip(log.depth, log.speed, log.tow_force, strict=True)
        ],
    )
    field = write_csv(
        tmp_path / "field.csv",
        ["Depth [m]", "speed [m/h]", "tow force [kN]", "comment"],
        [
            (repr(float(d)), repr(float(v) * 3600), repr(float(t) / 1e3), "ok")
            for d, v, t in zip(log.depth, log.speed, log.tow_force, strict=True)
        ],
    )
    from_si, from_field = read_tow_log(si), read_tow_log(field)
    assert from_field.units == {"depth": "m", "speed": "m/h", "tow_force": "kN"}
    assert from_field.ignored_columns == ("comment",)
    assert from_field.tow_force == pytest.approx(from_si.tow_force, rel=1e-12)
    first, second = calibrate(sand, from_si), calibrate(sand, from_field)
    for name in first.parameter_names:
        assert second.values[name] == pytest.approx(first.values[name], rel=1e-7)
        assert second.standard_errors[name] == pytest.approx(first.standard_errors[name], rel=1e-5)


def test_tonne_force_header(tmp_path):
    path = write_csv(tmp_path / "log.csv", ["depth", "speed", "tow_force [tf]"], [(1.0, 0.1, 100)])
    assert read_tow_log(path).tow_force[0] == pytest.approx(100 * 1000 * G)


def test_example_log_recovers_its_documented_coefficients(sand):
    log = read_tow_log(EXAMPLE_LOG)
    assert len(log) == 48 and log.units["speed"] == "m/h" and log.units["tow_force"] == "kN"
    result = calibrate(sand, log)
    assert_recovers(result, SAND_TRUTH, SAND_NOISE)


def test_calibrated_deck_round_trip(sand, tmp_path):
    log = read_tow_log(EXAMPLE_LOG)
    result = calibrate(sand, log, fixed={"cavitation_coefficient": 0.6})
    out = write_calibrated_deck("examples/flat_sand.toml", result, tmp_path / "calibrated.toml")
    text = out.read_text()
    assert text.startswith("# Calibrated deck written by ploughsim")
    assert "synthetic_sand_tow_log.csv" in text and "RMS error" in text
    assert tomllib.loads(text)["soil"]["preset"] == "dense-sand"  # the preset stays
    reloaded = ploughsim.load_scenario(out)
    soil, plough = reloaded.deck.soil, reloaded.deck.plough
    assert soil.static_coefficient == result.values["static_coefficient"]
    assert soil.rate_coefficient == result.values["rate_coefficient"]
    assert soil.cavitation_coefficient == 0.6
    assert plough.skids.friction_coefficient == result.values["friction"]
    assert plough.heel.friction_coefficient == result.values["friction"]
    # Everything else is the original deck.
    original = sand.deck
    assert soil.permeability == original.soil.permeability
    assert plough.body == original.plough.body
    assert reloaded.deck.vessel == original.vessel and reloaded.deck.towline == original.towline
    # The calibrated deck reproduces the fitted tow forces.
    assert lumped_tow_force(reloaded, log.depth, log.speed) == pytest.approx(
        result.predicted, rel=1e-12
    )


def test_write_outputs(sand, tmp_path):
    log = read_tow_log(EXAMPLE_LOG)
    result = calibrate(sand, log)
    paths = write_outputs(tmp_path / "out", log, result)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(p.name for p in paths)
    document = json.loads(paths[0].read_text())
    assert document["parameters"]["static_coefficient"]["value"] == pytest.approx(
        result.values["static_coefficient"]
    )
    assert document["number_of_points"] == 48 and document["converged"] is True
    assert document["rms_error"] == pytest.approx(result.rms_error)
    table = read_tow_log(paths[1])  # the CSV is itself a readable log
    assert table.tow_force == pytest.approx(log.tow_force) and table.time is not None
    assert paths[2].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_lumped_balance_agrees_with_steady_state(sand):
    """The full model's steady tow force with a horizontal towline is the lumped balance."""
    scenario = sand
    scenario, steady = steady_with_horizontal_towline(scenario)
    assert abs(steady.tow_angle) < 1e-4
    deck = scenario.deck
    soil = deck.soil
    mu = deck.plough.skids.friction_coefficient
    assert deck.plough.heel.friction_coefficient == mu
    hand = hand_sand(
        deck,
        steady.share_depth,
        deck.vessel.speed,
        mu,
        soil.static_coefficient,
        soil.rate_coefficient,
    )
    assert steady.tow_force == pytest.approx(hand, rel=0.01)
    assert float(lumped_tow_force(scenario, steady.share_depth, deck.vessel.speed)) == (
        pytest.approx(hand, rel=1e-12)
    )
    assert math.isfinite(steady.tow_force)
