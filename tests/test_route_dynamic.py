"""Route burial assessment, dynamic mode: the time-domain tow against the quasi-static
assessment (a second method: steady solves blended from a table), a unit change at its
KP, the mapping of rows to stations, and refusals of bad input.

Short routes at a fast set speed (1800 m/h, 0.5 m/s) keep each run to some minutes of
simulated time on the compiled engine.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from route_decks import target_table, unit_table, write_deck, write_route

from ploughsim.cli import main
from ploughsim.deck.loader import load_scenario
from ploughsim.route_assessment.assessment import assess_route, assess_route_dynamic
from ploughsim.route_assessment.sections import route_sections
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
    dynamic = assess_route_dynamic(scenario)
    assert dynamic.attrs["mode"] == "dynamic"
    assert dynamic.attrs["section_terminations"] == ["completed"]
    best = dynamic.sel(case="best")
    # The 1 %. Measured largest deviations: 7e-11 at the set speed (the run
    # starts in the steady state the table's node is, and stays there); bollard limited,
    # speed and duration 2.5e-4, tow force 2e-6 (the run holds the bollard-limited
    # start's speed, the table's Brent root is to 1e-3 of the set speed). 1 % still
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


def test_unit_change_shows_at_its_kp_in_dynamic_mode(tmp_path):
    units = unit_table("soft", 0, 40) + unit_table("firm", 40, 80, FIRM)
    scenario = load_scenario(_deck(tmp_path, units, 80.0)).with_changes(FAST)
    dynamic = assess_route_dynamic(scenario)
    assert dynamic.attrs["sections"] == 2
    force = dynamic["tow_force"].sel(case="best").values
    kp = dynamic["kp"].values
    soft = scenario.with_changes({"control.target_depth": 1.5})
    firm = soft.with_changes({"soil.undrained_shear_strength": 8000.0})
    # each side of KP 40 m tows in its own unit (each section starts in its steady state)
    np.testing.assert_allclose(force[kp < 40], steady_state(soft).tow_force, rtol=0.01)
    np.testing.assert_allclose(force[kp >= 40], steady_state(firm).tow_force, rtol=0.01)
    assert force[kp >= 40][0] > force[kp < 40][-1] * 1.02


def test_profile_bed_unrolls_the_seabed_along_the_route(tmp_path):
    # a route heading north across a bed rising 1 deg to the north (the deck's y): the
    # sampled profile must be a 1 deg slope along the run, as the plane of the route's
    # sampled slope along is (a route unrolled the wrong way is 1 deg down: some 7 % in
    # tow force from the weight's component alone, W sin 1 deg / F)
    write_route(tmp_path, [(0.0, 500000.0, 5800000.0), (40.0, 500000.0, 5800040.0)])
    route = f'station_spacing = "10 m"\n{unit_table("soft", 0, 40)}{target_table(0, 40, 1.5)}'
    deck = write_deck(tmp_path, route, seabed='transverse_slope = "1 deg"', length=40.0)
    scenario = load_scenario(deck).with_changes(FAST)
    plane = assess_route_dynamic(scenario).sel(case="best")
    profile = assess_route_dynamic(scenario.with_changes({"route.dynamic_bed": "profile"}))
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
    data = assess_route_dynamic(scenario, stop=stop)
    assert data.attrs["section_terminations"] == ["interrupted", "not run"]
    assert data.attrs["termination"] == "interrupted"
    best = data.sel(case="best")
    assert best["flag_not_run"].values.all() and np.isnan(best["tow_force"].values).all()


def test_depth_servo_follows_the_stations_required_depths():
    from types import SimpleNamespace

    from ploughsim.route_assessment.dynamic import depth_changes

    kp = np.arange(0.0, 31.0, 10.0)
    (section,) = route_sections(kp, np.zeros(4, int), np.full(4, 1.5))
    level = SimpleNamespace(required_depth=lambda: np.full(4, 1.5))
    assert depth_changes(level, section) == {"control.target_depth": 1.5}
    waves = SimpleNamespace(required_depth=lambda: np.array([1.5, 1.7, 1.9, 1.6]))
    # from each station's first edge (half way from its neighbour) its own depth
    assert depth_changes(waves, section) == {
        "control.target_depth": 1.5,
        "control.depth.mode": "closed_loop",
        "control.depth.target_schedule": [[5.0, 1.7], [15.0, 1.9], [25.0, 1.6]],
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
    assert main(["route", str(deck), "--mode", "dynamic", "--out", str(out), "--quiet"]) == 0
    assert "(dynamic)" in capsys.readouterr().out
    with xr.open_dataset(out / "route.nc") as data:
        assert data.attrs["mode"] == "dynamic"
        assert list(data["case"].values) == ["best"]
        assert "tow_force_peak" in data and "utilisation_peak" in data
    register = (out / "register.csv").read_text().splitlines()
    assert len(register) == 2 and register[1].startswith("0,20,soft")
    assert (out / "alignment.png").stat().st_size > 0


@pytest.mark.parametrize(
    "arguments, key",
    [
        (["--realisations", "10"], "--mode"),
        (["--workers", "2"], "--mode"),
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
