"""Route burial assessment, dynamic mode: the time-domain tow against the quasi-static
assessment (a second method: steady solves blended from a table) and ``steady_state``, a
unit change at its KP within one tow, low / best / high as three runs in parallel, a KP
range, the mapping of rows to stations, and refusals of bad input.

Short routes at a fast set speed (1800 m/h, 0.5 m/s) keep each run to some minutes of
simulated time on the compiled engine.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from route_decks import target_table, unit_table, write_deck, write_route

from ploughsim.cli import main
from ploughsim.deck.errors import DeckError
from ploughsim.deck.loader import load_scenario
from ploughsim.route_assessment.assessment import assess_route, assess_route_dynamic
from ploughsim.route_assessment.sections import route_sections, towed_stretch
from ploughsim.route_assessment.station_reduction import StationReduction
from ploughsim.steady import steady_state

FAST = {"vessel.speed": "1800 m/h"}
FIRM = 'soil = { preset = "soft-clay", undrained_shear_strength = "8 kPa" }'


def _deck(tmp_path, units, length, vessel="", spacing="10 m"):
    route = (
        f'station_spacing = "{spacing}"\nminimum_useful_speed = "10 m/h"\n'
        f"{units}{target_table(0, length, 1.5)}"
    )
    return write_deck(tmp_path, route, vessel=vessel, length=length)


@pytest.mark.parametrize(
    "units, vessel",
    [
        (unit_table("soft", 0, 60), ""),  # at the set speed
        (unit_table("firm", 0, 60, FIRM), 'bollard_pull = "78 tf"'),  # slowed to 0.26 m/s
    ],
    ids=["set_speed", "bollard_limited"],
)
def test_dynamic_agrees_with_quasi_static_on_a_uniform_flat_section(tmp_path, units, vessel):
    scenario = load_scenario(_deck(tmp_path, units, 60.0, vessel)).with_changes(FAST)
    quasi_static = assess_route(scenario).sel(case="best")
    dynamic = assess_route_dynamic(scenario, cases=("best",), workers=1)
    assert dynamic.attrs["mode"] == "dynamic"
    assert dynamic.attrs["tow_terminations"] == ["completed"]
    assert dynamic.attrs["tow_engines"] == ["compiled"]
    best = dynamic.sel(case="best")
    # The 1 %. Measured largest deviations: 7e-11 at the set speed (the run
    # starts in the steady state the table's node is, and stays there; 6.7e-11 in the
    # one-tow mode); bollard limited, speed and duration 2.5e-4, tow force 2e-6 (measured
    # on the section-by-section tow this replaced, a run of one section as this one;
    # the run holds the bollard-limited start's speed, the table's Brent root is to
    # 1e-3 of the set speed). 1 % still
    # catches rows mapped to the wrong station (the durations), a wrong section soil
    # (8 kPa against 6 kPa is 2 % in force), depth or slope, or a vessel that does not
    # settle (a firm run at 74 tf, started at the set speed and slowing, was 5.5 % off
    # in tow force and 20 times too fast on its first station).
    for name in ("tow_force", "tow_force_vessel", "share_depth", "speed", "utilisation"):
        np.testing.assert_allclose(best[name].values, quasi_static[name].values, rtol=0.01)
    # the station's time from the tip's passage, against its length over its speed
    np.testing.assert_allclose(best["duration"].values, quasi_static["duration"].values, rtol=0.01)
    assert (best["tow_force_peak"].values >= best["tow_force"].values).all()
    assert (best["flag_speed_limited"].values == quasi_static["flag_speed_limited"].values).all()


def test_unit_change_shows_at_its_kp_within_one_tow(tmp_path):
    units = unit_table("soft", 0, 40) + unit_table("firm", 40, 80, FIRM)
    scenario = load_scenario(_deck(tmp_path, units, 80.0)).with_changes(FAST)
    dynamic = assess_route_dynamic(scenario, cases=("best",), workers=1)
    assert dynamic.attrs["sections"] == 2 and dynamic.attrs["tow_terminations"] == ["completed"]
    best = dynamic.sel(case="best")
    force, peak = best["tow_force"].values, best["tow_force_peak"].values
    kp = dynamic["kp"].values
    soft = steady_state(scenario.with_changes({"control.target_depth": 1.5}))
    firm = steady_state(
        scenario.with_changes(
            {"control.target_depth": 1.5, "soil.undrained_shear_strength": 8000.0}
        )
    )
    # one run from the soft unit into the firm one (the soil along the track): far from
    # KP 40 m each side is the steady state in its soil. Measured: 7e-11 before (the
    # run starts steady), 5e-5 on the station at KP 50 m (5-15 m into the firm unit,
    # the settling transient), 8e-6 beyond; 0.5 % (the brief's) still catches the wrong
    # soil either side (13 % apart) or the boundary a station off
    np.testing.assert_allclose(force[kp <= 30], soft.tow_force, rtol=5e-3)
    np.testing.assert_allclose(force[kp >= 50], firm.tow_force, rtol=5e-3)
    # the station at KP 40 m (35-45 m) is half in each soil, and the share biting into
    # the firmer one overshoots: measured mean 3.7 % below the firm steady state, peak
    # 4.9 % above it (a tow started steady in each section, as before, has no overshoot)
    (at,) = np.flatnonzero(kp == 40.0)
    assert soft.tow_force * 1.02 < force[at] < firm.tow_force
    assert peak[at] > firm.tow_force * 1.02


def test_low_best_high_are_three_tows_in_parallel_as_the_quasi_static_columns(tmp_path):
    spread = "\n".join(
        [
            'parameter = "undrained_shear_strength"',
            'low = "4 kPa"',
            'best = "5 kPa"',
            'high = "6 kPa"',
        ]
    )
    units = unit_table("soft", 0, 40, spread)
    scenario = load_scenario(_deck(tmp_path, units, 40.0)).with_changes(FAST)
    quasi_static = assess_route(scenario)
    dynamic = assess_route_dynamic(scenario, workers=2)  # two worker processes
    assert list(dynamic["case"].values) == ["low", "best", "high"]
    assert dynamic.attrs["tow_terminations"] == ["completed"] * 3
    # each case is its own run: measured within 7e-11 of the quasi-static column (tow force)
    # (uniform flat section at the set speed); 1 % is the issue's
    for name in ("tow_force", "share_depth", "speed", "duration"):
        np.testing.assert_allclose(
            dynamic[name].values, quasi_static[name].values, rtol=0.01, err_msg=name
        )
    force = dynamic["tow_force"].mean("kp").values
    # 4 and 6 kPa against 5 kPa: the tow force 2.7 % lower and higher (the skid friction
    # does not change), so the cases' order and spread are the soil's, not the same run's
    assert force[0] < force[1] * 0.99 and force[2] > force[1] * 1.01


def test_a_kp_range_tows_its_stations_only_and_flags_the_rest(tmp_path):
    units = unit_table("soft", 0, 60)
    scenario = load_scenario(_deck(tmp_path, units, 60.0)).with_changes(
        {**FAST, "route.dynamic_kp_range": [20.0, 40.0]}
    )
    dynamic = assess_route_dynamic(scenario, cases=("best",), workers=1).sel(case="best")
    kp = dynamic["kp"].values
    towed = (kp >= 20.0) & (kp <= 40.0)
    assert np.isfinite(dynamic["tow_force"].values[towed]).all()
    assert np.isnan(dynamic["tow_force"].values[~towed]).all()
    assert (dynamic["flag_not_run"].values == ~towed).all()
    quasi_static = assess_route(scenario).sel(case="best")
    np.testing.assert_allclose(
        dynamic["tow_force"].values[towed], quasi_static["tow_force"].values[towed], rtol=1e-3
    )


def test_a_kp_range_with_no_stations_is_refused_by_name(tmp_path):
    scenario = load_scenario(_deck(tmp_path, unit_table("soft", 0, 20), 20.0))
    with pytest.raises(DeckError, match="route.dynamic_kp_range"):
        assess_route_dynamic(scenario.with_changes({"route.dynamic_kp_range": [50.0, 60.0]}))


def test_profile_bed_unrolls_the_seabed_along_the_route(tmp_path):
    # a route heading north across a bed rising 1 deg to the north (the deck's y): the
    # sampled profile must be a 1 deg slope along the run, as the plane of the route's
    # sampled slope along is (a route unrolled the wrong way is 1 deg down: some 7 % in
    # tow force from the weight's component alone, W sin 1 deg / F)
    write_route(tmp_path, [(0.0, 500000.0, 5800000.0), (40.0, 500000.0, 5800040.0)])
    route = f'station_spacing = "10 m"\n{unit_table("soft", 0, 40)}{target_table(0, 40, 1.5)}'
    deck = write_deck(tmp_path, route, seabed='transverse_slope = "1 deg"', length=40.0)
    scenario = load_scenario(deck).with_changes(FAST)
    plane = assess_route_dynamic(scenario, cases=("best",), workers=1).sel(case="best")
    profile = assess_route_dynamic(
        scenario.with_changes({"route.dynamic_bed": "profile"}), cases=("best",), workers=1
    )
    profile = profile.sel(case="best")
    # measured: tow force 1.2e-4, share depth 5e-4, speed 5e-6 apart (a gridded bed on
    # the Python load path against the compiled plane); tolerance 1e-3 and 2e-3
    np.testing.assert_allclose(profile["tow_force"].values, plane["tow_force"].values, rtol=1e-3)
    np.testing.assert_allclose(
        profile["share_depth"].values, plane["share_depth"].values, rtol=2e-3
    )
    np.testing.assert_allclose(profile["speed"].values, plane["speed"].values, rtol=1e-3)


def test_a_stop_request_ends_the_tow_cleanly_and_marks_what_was_not_towed(tmp_path):
    import signal

    from ploughsim.interruption import StopRequest

    units = unit_table("soft", 0, 20) + unit_table("firm", 20, 40, FIRM)
    scenario = load_scenario(_deck(tmp_path, units, 40.0)).with_changes(FAST)
    stop = StopRequest()
    stop.request(signal.SIGINT)  # as Ctrl-C before the first step
    data = assess_route_dynamic(scenario, stop=stop, cases=("best",), workers=1)
    assert data.attrs["tow_terminations"] == ["interrupted"]
    assert data.attrs["termination"] == "interrupted"
    best = data.sel(case="best")
    assert best["flag_not_run"].values.all() and np.isnan(best["tow_force"].values).all()


def test_depth_servo_follows_the_stations_required_depths():
    from types import SimpleNamespace

    from ploughsim.route_assessment.dynamic import depth_changes

    kp = np.arange(0.0, 31.0, 10.0)
    stretch = towed_stretch(kp, None)
    level = SimpleNamespace(required_depth=lambda: np.full(4, 1.5))
    assert depth_changes(level, stretch, stretch.edges) == {"control.target_depth": 1.5}
    waves = SimpleNamespace(required_depth=lambda: np.array([1.5, 1.7, 1.9, 1.6]))
    # from each station's first edge (half way from its neighbour) its own depth, at
    # the distance towed to it
    assert depth_changes(waves, stretch, stretch.edges + 0.5) == {
        "control.target_depth": 1.5,
        "control.depth.mode": "closed_loop",
        "control.depth.target_schedule": [[5.5, 1.7], [15.5, 1.9], [25.5, 1.6]],
    }


def test_sections_split_at_unit_and_target_changes_and_tile_the_route():
    kp = np.arange(0.0, 101.0, 10.0)
    unit = np.array([0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1])
    target = np.array([1.5] * 7 + [1.2] * 4)
    sections = route_sections(kp, unit, target)
    assert [(s.first, s.last, s.unit, s.target) for s in sections] == [
        (0, 3, 0, 1.5),
        (4, 6, 1, 1.5),
        (7, 10, 1, 1.2),
    ]
    # the stations' lengths: half way to each neighbour; sections meet without gaps
    assert [s.length for s in sections] == [35.0, 30.0, 35.0]
    assert sections[1].start_kp == 35.0


def test_station_reduction_takes_each_row_on_its_station_across_chunks():
    reduction = StationReduction(np.array([0.0, 10.0, 20.0]), ("force",))
    time = np.arange(0.0, 25.0, 1.0)  # 1 m/s: the tip at d = t
    force = np.where(time < 10.0, 1.0, 3.0) + time * 0.0
    force[15] = 7.0  # a peak on the second station
    for part in (slice(0, 7), slice(7, 25)):  # a chunk boundary inside the first station
        reduction.add(time[part], time[part], {"force": force[part]})
    np.testing.assert_allclose(reduction.means()["force"], [1.0, (9 * 3.0 + 7.0) / 10])
    np.testing.assert_allclose(reduction.maxima()["force"], [1.0, 7.0])
    np.testing.assert_allclose(reduction.durations(), [10.0, 10.0])
    assert list(reduction.counts) == [10, 10]  # rows beyond the last edge are not used


def test_dynamic_command_writes_the_files_with_its_mode(tmp_path, capsys):
    deck = _deck(tmp_path, unit_table("soft", 0, 20), 20.0, 'speed = "1800 m/h"')
    deck.write_text(deck.read_text().replace('speed = "300 m/h"\n', "", 1))
    out = tmp_path / "out"
    command = ["route", str(deck), "--mode", "dynamic", "--out", str(out), "--quiet"]
    assert main([*command, "--workers", "1"]) == 0
    assert "(dynamic)" in capsys.readouterr().out
    with xr.open_dataset(out / "route.nc") as data:
        assert data.attrs["mode"] == "dynamic"
        assert list(data["case"].values) == ["low", "best", "high"]
        assert "tow_force_peak" in data and "utilisation_peak" in data
        assert "steering_force_peak" in data and "cross_track_error" in data
    register = (out / "register.csv").read_text().splitlines()
    assert len(register) == 2 and register[1].startswith("0,20,soft")
    assert (out / "alignment.png").stat().st_size > 0


@pytest.mark.parametrize(
    "arguments, key",
    [
        (["--realisations", "10"], "--mode"),
        (["--scheduler", "tcp://127.0.0.1:1"], "--mode"),
    ],
)
def test_dynamic_mode_refuses_monte_carlo_options_by_name(tmp_path, capsys, arguments, key):
    deck = _deck(tmp_path, unit_table("soft", 0, 20), 20.0)
    out = tmp_path / "out"
    command = ["route", str(deck), "--mode", "dynamic", "--out", str(out), "--quiet"]
    assert main(command + arguments) == 2
    error = capsys.readouterr().err
    assert key in error and "Traceback" not in error
    assert not out.exists()


def test_dynamic_mode_refuses_bad_route_input_by_name(tmp_path, capsys):
    units = unit_table("A", 0, 10) + unit_table("B", 12, 20)  # a KP gap
    deck = _deck(tmp_path, units, 20.0)
    out = tmp_path / "out"
    assert main(["route", str(deck), "--mode", "dynamic", "--out", str(out), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert "route.units[1].start_kp" in error and "Traceback" not in error
    assert not out.exists()


def test_the_plough_steers_through_the_examples_bend():
    # the example's 25 deg bend (KP 3.85-4.15 km) in the soft clay unit, towed from
    # KP 3.55 km (the vessel, a towline's span ahead, on the straight) to 4.3 km at
    # 1800 m/h: the vessel follows the route, the plough steers along it
    example = Path(__file__).parents[1] / "examples" / "route_assessment.toml"
    scenario = load_scenario(example).with_changes(
        {**FAST, "route.dynamic_kp_range": [3550.0, 4300.0]}
    )
    data = assess_route_dynamic(scenario, cases=("best",), workers=1)
    assert data.attrs["tow_terminations"] == ["completed"]
    best = data.sel(case="best")
    kp = data["kp"].values
    towed = (kp >= 3550.0) & (kp <= 4300.0)
    assert not best["flag_not_run"].values[towed].any()
    error = best["cross_track_error_peak"].values
    force = best["steering_force_peak"].values
    # Measured (per station: peaks over its rows): the cross-track error 1e-9 m while the
    # vessel is on the straight (tip before KP 3.59 km), growing to 12.3 m inside the
    # bend at KP 4.0 km (the towline pulls the plough to the inside once the vessel, a
    # span ahead, turns; the steering cylinders hold about 60 kN from KP 3.8 to 4.1 km),
    # back to 0.40 m at KP 4.3 km; the steering force's peak 148 kN at KP 4.12 km, inside
    # the bend, against at most 25 kN before KP 3.7 km and 4.7 kN from KP 4.25 km on.
    # The bounds leave some 20-100 % to the measured values and still catch a plough
    # that does not steer back (error not recovering), steering to the wrong side (an
    # error that grows on), a route unrolled straight (no steering force) or a bend put
    # at the wrong KP (the peak elsewhere).
    before = towed & (kp < 3580.0)
    assert np.nanmax(error[before]) < 1e-3
    assert np.nanmax(error[towed]) < 15.0
    assert error[kp == 4300.0][0] < 1.0
    peak = kp[towed][np.nanargmax(force[towed])]
    assert 3850.0 <= peak <= 4150.0
    bend = (kp >= 3850.0) & (kp <= 4150.0)
    assert np.nanmax(force[bend]) > 2.0 * np.nanmax(force[towed & (kp < 3700.0)])
    assert np.nanmax(force[kp >= 4250.0]) < 0.1 * np.nanmax(force[bend])
