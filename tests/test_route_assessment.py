"""Route burial assessment (quasi-static): against the steady solve and the bollard-limited
solve it rests on, the unit and DoL rules, the interpolation's measured error, the random
fields' statistics, and refusals of bad route input."""

from __future__ import annotations

import numpy as np
import pytest
from route_decks import target_table, unit_table, write_deck, write_route

from ploughsim.cli import main
from ploughsim.cosimulation.bollard_limited_start import bollard_limited_start
from ploughsim.deck.loader import DeckError, load_scenario
from ploughsim.route_assessment.assessment import assess_route
from ploughsim.route_assessment.fields import log_multiplier_field, standard_markov_field
from ploughsim.route_assessment.problem import prepare_route
from ploughsim.route_assessment.station_solve import solve_node
from ploughsim.steady import steady_state


def _uniform(tmp_path, extra_route="", vessel="", seabed="", units=None, spacing="50 m"):
    units = units or unit_table("U", 0, 400)
    route = f'station_spacing = "{spacing}"\n{extra_route}\n{units}{target_table(0, 400, 1.5)}'
    return load_scenario(write_deck(tmp_path, route, seabed, vessel))


def test_uniform_flat_route_equals_the_steady_solve_at_every_station(tmp_path):
    scenario = _uniform(tmp_path)
    best = assess_route(scenario).sel(case="best")
    reference = steady_state(scenario.with_changes({"control.target_depth": 1.5}))
    # the warm-started table against a cold steady solve: equal to its residual (1e-8)
    np.testing.assert_allclose(best["tow_force"].values, reference.tow_force, rtol=1e-3)
    np.testing.assert_allclose(best["speed"].values, reference.speed, rtol=1e-9)
    np.testing.assert_allclose(best["depth_of_lowering"].values, 1.5, atol=1e-6)
    assert best["meets_target"].values.all()


def test_unit_change_appears_at_its_kp(tmp_path):
    units = unit_table("soft", 0, 200) + unit_table(
        "firm", 200, 400, 'soil = { preset = "soft-clay", undrained_shear_strength = "8 kPa" }'
    )
    scenario = _uniform(tmp_path, units=units)
    data = assess_route(scenario)
    force = data["tow_force"].sel(case="best").values
    kp = data["kp"].values
    firm = scenario.with_changes(
        {"control.target_depth": 1.5, "soil.undrained_shear_strength": 8000.0}
    )
    soft = scenario.with_changes({"control.target_depth": 1.5})
    # each side of KP 200 m is its own unit's steady tow, the boundary station the later's
    np.testing.assert_allclose(force[kp < 200], steady_state(soft).tow_force, rtol=1e-3)
    np.testing.assert_allclose(force[kp >= 200], steady_state(firm).tow_force, rtol=1e-3)
    assert force[kp >= 200][0] > force[kp < 200][-1] * 1.05


def test_bollard_limited_section_runs_at_the_bollard_limited_steady_speed(tmp_path):
    scenario = _uniform(tmp_path, 'minimum_useful_speed = "10 m/h"', 'bollard_pull = "65 tf"')
    best = assess_route(scenario).sel(case="best")
    at_depth = scenario.with_changes({"control.target_depth": 1.5})
    limited = bollard_limited_start(at_depth, steady_state(at_depth))
    assert limited is not None, "the deck must be bollard limited for this test"
    # two root finders on the same steady solve: the route's to 1e-3 of the set speed
    # (ROOT_TOLERANCE), bollard_limited_start's to 1e-6
    np.testing.assert_allclose(best["speed"].values, limited[1].speed, rtol=2e-3)
    assert best["flag_speed_limited"].values.all()
    assert set(best["governing_limit"].values) == {1}  # bollard_pull
    np.testing.assert_allclose(best["horizontal_pull"].values, 65 * 9806.65, rtol=2e-3)


def test_achieved_dol_never_exceeds_the_target_or_the_maximum_depth(tmp_path):
    # tight pull and a high minimum speed: the plough ploughs shallower where it must
    seabed = (
        '[[seabed.sandwaves]]\nwavelength = "80 m"\nheight = "1.2 m"\nstart = "100 m"\n'
        'end = "300 m"\n'
    )
    units = unit_table(
        "U", 0, 400, 'parameter = "undrained_shear_strength"\nlow = "3 kPa"\nhigh = "9 kPa"'
    )
    scenario = _uniform(
        tmp_path,
        'minimum_useful_speed = "250 m/h"\nreference_window = "160 m"',
        'bollard_pull = "80 tf"',
        seabed,
        units,
        spacing="40 m",
    )
    data = assess_route(scenario)
    maximum = data.attrs["maximum_share_depth"]
    dol = data["depth_of_lowering"].values
    # where the target needs less cut than the linkage's shallowest (sandwave troughs
    # below the mean bed) the plough cuts its shallowest: deeper, never by the servo
    at_minimum = data["required_share_depth"].values <= data.attrs["minimum_share_depth"] + 1e-9
    assert np.all(
        dol[:, ~at_minimum] <= data["target_depth_of_lowering"].values[~at_minimum] + 1e-6
    )
    assert np.all(data["share_depth"].values <= maximum + 1e-9)
    assert np.all(np.isfinite(dol))
    assert data["flag_below_target"].sel(case="high").values.any()  # the test bites
    # a stronger soil never gives a deeper cut
    assert np.all(dol[2] <= dol[1] + 1e-6) and np.all(dol[1] <= dol[0] + 1e-6)


def test_interpolation_between_nodes_matches_exact_solves(tmp_path):
    # A station half-way between nodes in slope (0.5 deg) and depth (1.625 m) against an
    # exact steady decision there. Measured: 0.086 % on tow force for the 1 deg, 0.25 m
    # grid in soft clay (F ~ D^2; 0.49 % in dense sand, F ~ D^3). 0.3 % allowed: the
    # error grows with the square of the step, so a grid twice as coarse (0.34 %) or a
    # wrong corner weight fails.
    scenario = _uniform(tmp_path)
    problem = prepare_route(scenario)
    soil = problem.ground.soils[0]
    slope, depth = np.radians(0.5), 1.625
    exact, _ = solve_node(scenario, soil, slope, 0.0, depth, problem.limits)
    corners = []
    for along in (0.0, np.radians(1.0)):
        for node_depth in (1.5, 1.75):
            corners.append(solve_node(scenario, soil, along, 0.0, node_depth, problem.limits)[0])
    blended = np.mean([c["tow_force"] for c in corners])
    assert blended == pytest.approx(exact["tow_force"], rel=3e-3)


def test_fields_have_the_input_correlation_length_and_are_repeatable():
    kp = np.arange(0.0, 2000.0, 5.0)
    scale = 30.0
    fields = np.array(
        [standard_markov_field(kp, scale, np.random.default_rng(seed)) for seed in range(400)]
    )
    # empirical correlation at each lag, over realisations and positions
    lags = np.arange(1, 13)  # to 60 m, where rho (0.02) is still well above its noise
    rho = np.array([np.mean(fields[:, lag:] * fields[:, :-lag]) for lag in lags])
    # the scale of fluctuation is twice the lag where rho falls to 1/e (rho = e^(-2 tau/theta));
    # measured over five seeds of 400 realisations: 30.0 to 31.3 m for 30 m; 20 % allowed
    tau = np.interp(1.0, -np.log(rho), lags * 5.0)
    assert 2.0 * tau == pytest.approx(scale, rel=0.2)
    assert np.std(fields) == pytest.approx(1.0, rel=0.05)

    class Unit:
        parameter = "undrained_shear_strength"
        coefficient_of_variation = 0.3
        correlation_length = 30.0

    unit = np.zeros(kp.size, dtype=int)
    first = log_multiplier_field(kp, unit, [Unit()], seed=3, realisation=7)
    np.testing.assert_array_equal(first, log_multiplier_field(kp, unit, [Unit()], 3, 7))
    assert not np.array_equal(first, log_multiplier_field(kp, unit, [Unit()], 3, 8))
    multiplier = np.exp([log_multiplier_field(kp, unit, [Unit()], 3, r) for r in range(200)])
    assert np.mean(multiplier) == pytest.approx(1.0, abs=0.03)  # mean = best estimate
    assert np.std(multiplier) == pytest.approx(0.3, rel=0.15)  # COV as given


def _monte_carlo(tmp_path, cov, target):
    units = unit_table(
        "U",
        0,
        200,
        f'parameter = "undrained_shear_strength"\ncoefficient_of_variation = {cov}\n'
        'correlation_length = "30 m"',
    )
    route = (
        f'station_spacing = "20 m"\nminimum_useful_speed = "250 m/h"\n{units}'
        f"{target_table(0, 200, target)}"
    )
    folder = tmp_path / f"cov{cov}_target{target}"
    folder.mkdir()
    deck = write_deck(folder, route, vessel='bollard_pull = "72 tf"', length=200.0)
    return assess_route(load_scenario(deck), realisations=12)


def test_monte_carlo_percentiles_and_probability_of_meeting_the_target(tmp_path):
    still = _monte_carlo(tmp_path, 0.0, 1.5)
    best = still["tow_force"].sel(case="best").values
    for realisation in still["tow_force_realisations"].values:
        np.testing.assert_allclose(realisation, best, rtol=1e-12)
    shallow = _monte_carlo(tmp_path, 0.4, 1.2)
    deep = _monte_carlo(tmp_path, 0.4, 1.7)
    for data in (shallow, deep):
        for name in ("tow_force", "depth_of_lowering", "speed"):
            p10, p50, p90 = data[f"{name}_percentiles"].values
            assert np.all(p10 <= p50) and np.all(p50 <= p90)
    low = deep["probability_of_meeting_target"].values
    high = shallow["probability_of_meeting_target"].values
    assert np.all(low <= high) and low.mean() < high.mean()


@pytest.mark.parametrize(
    "case, key",
    [
        ("gap", "route.units[1].start_kp"),
        ("overlap", "route.units[1].start_kp"),
        ("non_monotonic", "route.geometry"),
        ("off_bathymetry", "route.geometry"),
        ("cpt_off_route", "route.cpts[0].file"),
        ("cpt_beyond_route", "route.cpts[0].kp"),
    ],
)
def test_bad_route_input_is_refused_by_name_with_exit_2(tmp_path, capsys, case, key):
    units = unit_table("A", 0, 200) + unit_table("B", 200, 400)
    extra, seabed = "", ""
    if case == "gap":
        units = unit_table("A", 0, 200) + unit_table("B", 210, 400)
    if case == "overlap":
        units = unit_table("A", 0, 200) + unit_table("B", 190, 400)
    if case == "non_monotonic":
        write_route(
            tmp_path, [(0, 500000, 5800000), (300, 500300, 5800000), (200, 500400, 5800000)]
        )
    if case == "off_bathymetry":
        (tmp_path / "bathy.csv").write_text(
            "x,y,z\n" + "".join(f"{x},{y},-1\n" for x in (0, 100, 200) for y in (-50, 0, 50))
        )
        seabed = '[seabed.bathymetry]\nfile = "bathy.csv"\n'
    if case == "cpt_off_route":
        _ags_at(tmp_path / "site.ags", easting=500150.0, northing=5800400.0)
        extra = '[[route.cpts]]\nfile = "site.ags"\n'
    if case == "cpt_beyond_route":
        (tmp_path / "cpt.csv").write_text("depth [m],qc [MPa],fs [kPa]\n0.5,0.1,2\n1.0,0.12,2\n")
        extra = '[[route.cpts]]\nfile = "cpt.csv"\nkp = "1 km"\n'
    route = f'station_spacing = "50 m"\n{units}{target_table(0, 400, 1.5)}{extra}'
    deck = write_deck(tmp_path, route, seabed)
    out = tmp_path / "out"
    assert main(["route", str(deck), "--out", str(out), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert key in error and "Traceback" not in error
    assert not out.exists()  # nothing written


def test_targets_must_cover_the_route(tmp_path):
    route = f'station_spacing = "50 m"\n{unit_table("A", 0, 400)}{target_table(0, 300, 1.5)}'
    with pytest.raises(DeckError, match="route.targets"):
        prepare_route(load_scenario(write_deck(tmp_path, route)))


def _ags_at(path, easting: float, northing: float):
    """An AGS4 file with one CPT location at (easting, northing)."""
    from test_cpt import _AGS_HEAD

    head = _AGS_HEAD.replace(
        '"HEADING","LOCA_ID","LOCA_TYPE","LOCA_FDEP"\n"UNIT","","","m"\n"TYPE","ID","X","2DP"',
        '"HEADING","LOCA_ID","LOCA_TYPE","LOCA_FDEP","LOCA_NATE","LOCA_NATN"\n'
        '"UNIT","","","m","m","m"\n"TYPE","ID","X","2DP","2DP","2DP"',
    )
    loca = f'"DATA","CPT01","CPT","2.00","{easting:.2f}","{northing:.2f}"\n'
    scpg = '"DATA","CPT01","1","0.800"\n'
    scpt = (
        '"DATA","CPT01","1","0.50","0.100","2.000","1.000"\n'
        '"DATA","CPT01","1","1.00","0.120","2.000",""\n'
    )
    text = head.format(loca=loca, scpg=scpg, scpt=scpt, fs_unit="kPa")
    path.write_bytes(text.replace("\n", "\r\n").encode())
    return path


def test_table_on_dask_workers_equals_the_table_in_process(tmp_path):
    units = unit_table(
        "U", 0, 400, 'parameter = "undrained_shear_strength"\nlow = "4 kPa"\nhigh = "6 kPa"'
    )
    scenario = _uniform(tmp_path, units=units)
    here = assess_route(scenario)
    there = assess_route(scenario, workers=2, store=tmp_path / "nodes")
    assert there.attrs["solved_nodes"] == here.attrs["solved_nodes"] == 3
    for name in ("tow_force", "speed", "depth_of_lowering"):
        # the same solves, cold on the workers, warm-started here: equal to Newton's 1e-8
        np.testing.assert_allclose(there[name].values, here[name].values, rtol=1e-6)
    assert len(list((tmp_path / "nodes" / "cases").glob("case-*.json"))) == 3  # resumable


def test_geojson_route_takes_its_kp_from_the_length_and_projects_points(tmp_path):
    import json

    from ploughsim.route_assessment.geometry import read_route, station_kps

    line = {"type": "LineString", "coordinates": [[0, 0], [300, 400], [300, 1000]]}
    document = {"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": line}]}
    (tmp_path / "route.geojson").write_text(json.dumps(document))
    route = read_route("route.geojson", tmp_path, start_kp=100.0)
    np.testing.assert_allclose(route.kp, [100.0, 600.0, 1200.0])  # 3-4-5 triangle, then 600 m
    kp, offset = route.project(310.0, 700.0)
    assert kp == pytest.approx(900.0) and offset == pytest.approx(10.0)
    stations = station_kps(route, 250.0)
    assert stations[0] == 100.0 and stations[-1] == 1200.0 and np.all(np.diff(stations) <= 250.0)
