"""``ploughsim check`` on a route deck reaches the verdict of ``ploughsim route``: every
refusal of the route's inputs (drilled as a hostile user would: empty and binary files,
NaN and absurd KPs, wrong encodings and delimiters, unit strings, GeoJSON that is not a
LineString, missing files, units and targets that do not fit) is exit 2 with the key
named and no traceback, from both commands, and nothing is written."""

from __future__ import annotations

import json

import numpy as np
import pytest
from route_decks import target_table, unit_table, write_deck
from test_route_assessment import _ags_at

from ploughsim.cli import main
from ploughsim.route_assessment.geometry import read_route

ROUTE = "kp,easting,northing\n0,500000,5800000\n400,500400,5800000\n"


def _files(tmp_path, case: str) -> tuple[str, str, str]:
    """Write the route inputs of ``case``; return (route keys, seabed keys, geometry)."""
    units = unit_table("A", 0, 200) + unit_table("B", 200, 400)
    targets = target_table(0, 400, 1.5)
    geometry, extra, seabed = "route.csv", "", ""
    text = {
        "empty_csv": "",
        "header_only": "kp,easting,northing\n",
        "nan_kp": "kp,easting,northing\n0,500000,5800000\nnan,500400,5800000\n",
        "huge_kp": "kp,easting,northing\n0,500000,5800000\n1e15,500400,5800000\n",
        "kp_with_unit_strings": "kp,easting,northing\n0 km,500000,5800000\n0.4 km,500400,5800000\n",
        "header_unit_not_length": "kp [kg],easting,northing\n0,500000,5800000\n"
        "400,500400,5800000\n",
        "short_row": "kp,easting,northing\n0,500000,5800000\n400,500400\n",
        "non_monotonic": "kp,easting,northing\n0,500000,5800000\n300,500300,5800000\n"
        "200,500400,5800000\n",
        "same_point_twice": "kp,easting,northing\n0,500000,5800000\n400,500000,5800000\n",
    }
    raw = {
        "latin1": ("# relevé\n" + ROUTE).encode("latin-1"),
        "binary": bytes(range(256)) * 4,
    }
    geojson = {
        "geojson_point": json.dumps({"type": "Point", "coordinates": [0, 0]}),
        "geojson_multilinestring": json.dumps(
            {"type": "MultiLineString", "coordinates": [[[0, 0], [400, 0]]]}
        ),
        "geojson_a_list": "[1, 2, 3]",
        "geojson_not_json": "{nope",
        "geojson_nan": '{"type": "LineString", "coordinates": [[500000, 5800000], [NaN, 0]]}',
        "geojson_strings": '{"type": "LineString", "coordinates": [["a", "b"], [1, 2]]}',
        "geojson_empty_collection": '{"type": "FeatureCollection", "features": []}',
    }
    if case in text:
        (tmp_path / "route.csv").write_text(text[case])
    elif case in raw:
        (tmp_path / "route.csv").write_bytes(raw[case])
    elif case in geojson:
        geometry = "route.geojson"
        (tmp_path / geometry).write_text(geojson[case])
    elif case == "missing_file":
        geometry = "nowhere.csv"
    elif case == "gap":
        units = unit_table("A", 0, 200) + unit_table("B", 210, 400)
    elif case == "overlap":
        units = unit_table("A", 0, 200) + unit_table("B", 190, 400)
    elif case == "unit_off_route":
        units = unit_table("A", -100, 200) + unit_table("B", 200, 400)
    elif case == "targets_short":
        targets = target_table(0, 300, 1.5)
    elif case == "off_bathymetry":
        (tmp_path / "bathy.csv").write_text(
            "x,y,z\n" + "".join(f"{x},{y},-1\n" for x in (0, 100, 200) for y in (-50, 0, 50))
        )
        seabed = '[seabed.bathymetry]\nfile = "bathy.csv"\n'
    elif case == "cpt_off_route":  # an AGS4 location 400 m north of the route
        _ags_at(tmp_path / "site.ags", easting=500150.0, northing=5800400.0)
        extra = '[[route.cpts]]\nfile = "site.ags"\n'
    elif case == "cpt_missing":
        extra = '[[route.cpts]]\nfile = "cpt.csv"\nkp = 100\n'
    elif case == "cpt_empty":
        (tmp_path / "cpt.csv").write_text("")
        extra = '[[route.cpts]]\nfile = "cpt.csv"\nkp = 100\n'
    elif case == "cpt_beyond_route":
        (tmp_path / "cpt.csv").write_text("depth [m],qc [MPa],fs [kPa]\n0.5,0.1,2\n1.0,0.12,2\n")
        extra = '[[route.cpts]]\nfile = "cpt.csv"\nkp = "1 km"\n'
    elif case == "spacing_unit":
        return f'station_spacing = "10 kg"\n{units}{targets}', seabed, geometry
    if not (tmp_path / "route.csv").exists():
        (tmp_path / "route.csv").write_text(ROUTE)
    return f'station_spacing = "50 m"\n{units}{targets}{extra}', seabed, geometry


REFUSED = [
    ("empty_csv", "route.geometry", "needs a header row"),
    ("header_only", "route.geometry", "at least two points"),
    ("nan_kp", "route.geometry", "finite"),
    ("huge_kp", "route.station_spacing", "at most 1000000"),
    ("kp_with_unit_strings", "route.geometry", "plain numbers"),
    ("header_unit_not_length", "route.geometry", "kp [kg]"),
    ("short_row", "route.geometry", "row 3"),
    ("non_monotonic", "route.geometry", "increase strictly"),
    ("same_point_twice", "route.geometry", "same position"),
    ("latin1", "route.geometry", "save it as UTF-8"),
    ("binary", "route.geometry", "not UTF-8"),
    ("geojson_point", "route.geometry", "got 'Point'"),
    ("geojson_multilinestring", "route.geometry", "got 'MultiLineString'"),
    ("geojson_a_list", "route.geometry", "got 'list'"),
    ("geojson_not_json", "route.geometry", "not JSON"),
    ("geojson_nan", "route.geometry", "finite"),
    ("geojson_strings", "route.geometry", "[easting, northing]"),
    ("geojson_empty_collection", "route.geometry", "no features"),
    ("missing_file", "route.geometry", "no such file"),
    ("gap", "route.units[1].start_kp", "gap of 10 m"),
    ("overlap", "route.units[1].start_kp", "overlap of 10 m"),
    ("unit_off_route", "route.units[0].start_kp", "must lie on the route"),
    ("targets_short", "route.targets", "whole route"),
    ("off_bathymetry", "route.geometry", "bathymetry grid"),
    ("cpt_off_route", "route.cpts[0].file", "off the route"),
    ("cpt_missing", "route.cpts[0].file", "cpt.csv"),
    ("cpt_empty", "route.cpts[0].file", "empty"),
    ("cpt_beyond_route", "route.cpts[0].kp", "must lie on the route"),
    ("spacing_unit", "route.station_spacing", "[mass]"),
]


@pytest.mark.parametrize("case, key, words", REFUSED, ids=[case for case, _, _ in REFUSED])
def test_check_and_route_refuse_bad_route_input_alike(tmp_path, capsys, case, key, words):
    route, seabed, geometry = _files(tmp_path, case)
    deck = write_deck(tmp_path, route, seabed)
    deck.write_text(deck.read_text().replace('"route.csv"', f'"{geometry}"', 1))
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(["check", str(deck)]) == 2
    checked = capsys.readouterr().err
    out = tmp_path / "out"
    assert main(["route", str(deck), "--out", str(out), "--quiet"]) == 2
    routed = capsys.readouterr().err
    for error in (checked, routed):
        assert key in error and words in error and "Traceback" not in error
    assert checked == routed  # the same refusal, word for word
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written


def test_check_accepts_a_good_route_deck_and_warns_of_stations_without_data(tmp_path, capsys):
    units = unit_table("A", 0, 400, "sample_kps = [50]")
    deck = write_deck(
        tmp_path,
        f'station_spacing = "50 m"\nmax_data_spacing = "200 m"\n{units}{target_table(0, 400, 1.5)}',
    )
    assert main(["check", str(deck)]) == 0
    output = capsys.readouterr().out
    # stations at KP 300-400 m lie more than 200 m from the sample at KP 50 m
    assert "valid" in output and "KP 300-400 m" in output and "insufficient" in output


def test_csv_route_takes_units_in_the_header_semicolons_and_utf16(tmp_path):
    (tmp_path / "plain.csv").write_text(ROUTE)
    (tmp_path / "km.csv").write_text(
        "KP [km];Easting (m);Northing [m]\n0;500000;5800000\n0.4;500400;5800000\n"
    )
    (tmp_path / "wide.csv").write_bytes(ROUTE.encode("utf-16"))
    plain = read_route("plain.csv", tmp_path)
    for name in ("km.csv", "wide.csv"):
        other = read_route(name, tmp_path)
        np.testing.assert_allclose(other.kp, plain.kp, rtol=1e-12)
        np.testing.assert_array_equal(other.easting, plain.easting)
        np.testing.assert_array_equal(other.northing, plain.northing)
