"""The HTML report without a browser: self-contained, right numbers, small, studies, CLI.

The numbers in the report are read back from its ``data-value`` attributes (the stored SI
values) and compared with values computed here from the Dataset by plain numpy; the size
bound is checked on a real short run stretched to one hour at a 10 ms record period. The
browser tests are in test_report_browser.py.
"""

from __future__ import annotations

import base64
import html.parser
import json
import re

import numpy as np
import plotly.offline
import pytest
import xarray as xr
from report_support import EXAMPLE, short_run

from ploughsim.cli import main
from ploughsim.report import ReportInputError, build_report, write_report
from ploughsim.report.decimate import envelope_indices, uniform_indices
from ploughsim.report.inputs import as_written
from ploughsim.report.labels import format_number
from ploughsim.report.loading import deck_record
from ploughsim.report.replay import build_replay
from ploughsim.studies.sweep import SweepAxis, _assemble, _encode_outputs, sweep_points
from ploughsim.version import __version__

BUNDLE = re.compile(r'<script id="plotly-bundle">(.*?)</script>', re.DOTALL)
FIGURES = re.compile(
    r'<script type="application/json" class="plot-figure" data-target="([^"]+)">(.*?)</script>',
    re.DOTALL,
)
KEY_FIGURE = re.compile(r'data-key="([^"]+)" data-value="([^"]+)"')
URL = re.compile(r"https?://", re.IGNORECASE)
MEGABYTE = 1_000_000


@pytest.fixture(scope="module")
def run_report() -> tuple[xr.Dataset, str]:
    dataset = short_run()
    return dataset, build_report(dataset)


def figures(document: str) -> dict[str, dict]:
    return {target: json.loads(text) for target, text in FIGURES.findall(document)}


def decoded(value):
    """A plotly array: a list as is, a base64 typed-array spec decoded."""
    if isinstance(value, dict) and "bdata" in value:
        return np.frombuffer(base64.b64decode(value["bdata"]), dtype=value["dtype"]).tolist()
    return value


def key_values(document: str) -> dict[str, float]:
    return {key: float(value) for key, value in KEY_FIGURE.findall(document)}


class _Links(html.parser.HTMLParser):
    """Every src/href attribute and inline style of the page's tags (scripts are text)."""

    def __init__(self):
        super().__init__()
        self.references: list[str] = []
        self.styles: list[str] = []
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        self._in_style = tag == "style"
        for name, value in attrs:
            if name in ("src", "href", "action", "poster", "data") and value is not None:
                self.references.append(value)
            if name == "style" and value:
                self.styles.append(value)

    def handle_endtag(self, tag):
        self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            self.styles.append(data)


def test_the_report_references_no_external_url(run_report):
    _, document = run_report
    bundles = BUNDLE.findall(document)
    # The one exception is plotly.js itself, verbatim: its XML namespaces, licence links
    # and map-tile addresses (for map traces, which the report does not use) are strings,
    # not references; the browser test checks that loading the page requests nothing.
    assert bundles == [plotly.offline.get_plotlyjs()]
    own = BUNDLE.sub("", document)
    assert not URL.findall(own), URL.search(own) and own[URL.search(own).start() - 80 :][:200]
    links = _Links()
    links.feed(document)
    assert links.references, "the navigation links are seen by the parser"
    for reference in links.references:
        assert reference.startswith("#"), reference  # in-page anchors only
    for style in links.styles:
        assert not re.search(r"url\(\s*['\"]?(https?:)?//", style), style
    assert not re.search(r"(?:src|href)\s*=\s*['\"]?\s*(?:https?:)?//", own)


def test_the_header_carries_the_version_hash_date_and_engine_settings(run_report):
    dataset, document = run_report
    header = document[document.index("<header>") : document.index("</header>")]
    assert dataset.attrs["title"] in header
    assert f"<td>ploughsim version</td><td>{__version__}</td>" in header
    assert dataset.attrs["deck_sha256"] in header and len(dataset.attrs["deck_sha256"]) == 64
    assert dataset.attrs["created"] in header
    settings = json.loads(dataset.attrs["engine_settings"])
    engine = document[document.index('id="engine"') : document.index('id="inputs"')]
    for name, value in settings.items():
        assert f"<td>{name}</td><td><code>{value}</code></td>" in engine


def test_the_inputs_list_the_deck_with_units(run_report):
    _, document = run_report
    inputs = document[document.index('id="inputs"') : document.index('id="key-results"')]
    for section in ("plough", "soil", "seabed", "towline", "vessel"):
        assert f"<summary>{section}</summary>" in inputs
    # 35 deg stored as radians, shown in degrees; the towline's 40 m; the 1 m/s of the run
    for key, value, unit in (
        ("plough.share.penetration_angle", "35", "deg"),
        ("towline.length", "40", "m"),
        ("vessel.speed", "1", "m/s"),
    ):
        cells = f'<code>{key}</code></td><td><span class="number">{value}</span></td><td>{unit}<'
        assert cells in inputs, key


def test_the_inputs_show_the_deck_text_beside_the_si_value(run_report):
    dataset, document = run_report
    inputs = document[document.index('id="inputs"') : document.index('id="key-results"')]
    for key, value, unit, written in (
        ("plough.share.penetration_angle", "35", "deg", "35 deg"),  # from the preset
        ("towline.length", "40", "m", "40 m"),  # from the deck file
        ("towline.axial_stiffness", "6e+07", "N", "60 MN"),
        # the short run changed the speed to 1 m/s: the deck's "300 m/h" is not shown
        ("vessel.speed", "1", "m/s", ""),
        ("towline.damping", "20000", "N s/m", ""),  # a bare number is SI already
    ):
        cells = (
            f'<code>{key}</code></td><td><span class="number">{value}</span></td>'
            f"<td>{unit}</td><td>{written}</td>"
        )
        assert cells in inputs, key
    assert json.loads(dataset.attrs["deck_as_written"])["towline"]["length"] == "40 m"


def test_the_deck_text_is_shown_only_where_it_means_the_stored_value():
    written = {"plough": {"rated_tow_force": "350 tf", "body": {"tow_point": ["21 m", 0, 2.5]}}}
    assert as_written(written, "plough.rated_tow_force", 3432327.5) == "350 tf"
    assert as_written(written, "plough.rated_tow_force", 3.0e6) == ""  # changed since
    assert as_written(written, "plough.body.tow_point", (21.0, 0.0, 2.5)) == "(21 m, 0, 2.5)"
    assert as_written(written, "plough.mass", 180e3) == ""  # left to the preset or default
    assert as_written({}, "plough.rated_tow_force", 3432327.5) == ""  # an older results file


def test_key_results_equal_values_computed_from_the_dataset(run_report):
    dataset, document = run_report
    values = key_values(document)
    time = dataset["time"].values
    steady = time >= 0.75 * time[-1]  # the steady window of summary.json
    tow = dataset["tow_force"].values
    depth = dataset["share_depth"].values
    joint = dataset["skid_arm_joint_force"].values  # (time, skid, component)
    expected = {
        "tow_force_mean": np.mean(tow[steady]),
        "tow_force_peak": np.max(tow),
        "tow_force_vessel_peak": np.max(dataset["tow_force_vessel"].values),
        "share_depth_mean": np.mean(depth[steady]),
        "share_depth_min": np.min(depth),
        "pitch_range": np.ptp(dataset["pitch"].values),
        "roll_range": np.ptp(dataset["roll"].values),
        "skid_arm_joint_force_peak_port": np.max(np.linalg.norm(joint[:, 0, :], axis=1)),
        "skid_arm_joint_force_peak_starboard": np.max(np.linalg.norm(joint[:, 1, :], axis=1)),
        "simulated_time": time[-1],
        "distance": dataset["distance"].values[-1],
    }
    for side, index in (("port", 0), ("starboard", 1)):
        for name in ("depth_cylinder_force", "steering_cylinder_force"):
            series = dataset[name].values[:, index]
            expected[f"{name}_peak_{side}"] = series[np.argmax(np.abs(series))]
    for key, value in expected.items():
        assert values[key] == pytest.approx(float(value), rel=1e-12, abs=1e-12), key
    # plausible, not only consistent: the field trial's 78 kN at 0.8 m
    assert 60e3 < values["tow_force_mean"] < 100e3
    assert values["share_depth_mean"] == pytest.approx(0.8, abs=0.01)


def test_the_bollard_pull_is_the_limit_of_the_tow_force(run_report):
    dataset, _ = run_report
    dataset = dataset.copy()
    deck = json.loads(dataset.attrs["deck"])
    peak = float(dataset["tow_force"].max())
    deck["vessel"]["bollard_pull"] = 2.0 * peak
    dataset.attrs["deck"] = json.dumps(deck)
    document = build_report(dataset)
    key_results = document[document.index('id="key-results"') : document.index('id="events"')]
    assert "bollard pull" in key_results and "50%" in key_results
    tow = figures(document)["plot-tow-force"]
    pull = [trace for trace in tow["data"] if trace["name"] == "bollard pull"]
    assert len(pull) == 1
    gauge = figures(document)["replay-gauge"]["data"][0]
    assert gauge["gauge"]["threshold"]["value"] == pytest.approx(2.0 * peak * 1e-3)


def test_the_plough_rating_is_the_limit_of_the_peak_tow_force(run_report):
    dataset, _ = run_report
    dataset = dataset.copy()
    deck = json.loads(dataset.attrs["deck"])
    peak = float(dataset["tow_force"].max())
    deck["plough"]["rated_tow_force"] = 0.8 * peak  # exceeded: shown as a warning
    dataset.attrs["deck"] = json.dumps(deck)
    document = build_report(dataset)
    key_results = document[document.index('id="key-results"') : document.index('id="events"')]
    row = key_results[key_results.index('data-key="tow_force_peak_against_rating"') :]
    row = row[: row.index("</tr>")]
    assert "rated tow force" in row
    assert '<span class="warning">125%</span>' in row


def test_every_plot_has_labelled_axes_with_units(run_report):
    dataset, document = run_report
    drawn = figures(document)
    expected = {
        "plot-tow-force", "plot-towline", "plot-share-depth", "plot-trench-profile",
        "plot-attitude", "plot-skid-forces", "plot-joint-forces", "plot-cylinders",
        "plot-steering", "replay-plot", "replay-gauge",
    }  # fmt: skip
    assert expected <= set(drawn)
    for target, figure in drawn.items():
        if target.startswith("replay"):
            continue
        layout = figure["layout"]
        titles = [
            v["title"]["text"]
            for k, v in layout.items()
            if k.startswith(("xaxis", "yaxis")) and "title" in v
        ]
        assert titles and all(re.search(r"\[[^\]]+\]$", title) for title in titles), (
            target,
            titles,
        )
        assert figure["data"], target
    stacked = [t for t in drawn["plot-tow-force"]["data"] if t.get("stackgroup")]
    assert {t["name"] for t in stacked} == {
        dataset[n].attrs["long_name"]
        for n in ("soil_force_friction", "soil_force_static", "soil_force_rate")
    }


def test_the_replay_places_the_plough_where_the_results_put_it(run_report):
    dataset, _ = run_report
    replay = build_replay(dataset, deck_record(dataset), None)
    payload = replay.payload
    assert len(payload["time"]) <= 200
    body = np.array(payload["poses"]["body"])  # position then rotation, per frame
    tip = dataset["position"].values[uniform_indices(dataset["time"].size, 200)]
    assert body[:, :3] == pytest.approx(tip, abs=1e-4)
    # share tip at the body origin, so the tip moves 20 m over the run
    assert body[-1, 0] - body[0, 0] == pytest.approx(float(dataset["distance"][-1]), rel=1e-3)
    assert payload["towline"] == "straight"  # the results carry vessel_position
    towline = payload["lines"][-1]["points"]
    assert towline[0][1] == pytest.approx(dataset["vessel_position"].values[0].tolist(), abs=1e-4)
    names = [trace.name for trace in replay.scene.data]
    assert "share and mouldboards" in names  # the generated share surface, not a box
    share = replay.scene.data[names.index("share and mouldboards")]
    assert len(share.i) > 100


def test_the_replay_draws_a_dynamic_line_through_its_nodes(run_report):
    dataset, _ = run_report
    dataset = dataset.copy()
    vessel = dataset["vessel_position"].values
    tip = dataset["position"].values
    fractions = np.linspace(0.0, 1.0, 5)
    nodes = tip[:, None, :] + fractions[None, :, None] * (vessel - tip)[:, None, :]
    dataset["towline_node_position"] = (
        ("time", "towline_node", "component"),
        nodes,
        {"units": "m"},
    )
    payload = build_replay(dataset, deck_record(dataset), None).payload
    assert payload["towline"] == "nodes"
    assert np.array(payload["lines"][-1]["points"][0]) == pytest.approx(nodes[0], abs=1e-4)


def test_the_envelope_keeps_every_extreme_and_the_limit():
    random = np.random.default_rng(7)
    count = 360_001
    first = random.normal(size=count)
    second = np.cumsum(random.normal(size=count))
    first[123_457] = 50.0  # a snatch load between any strided samples
    second[-2] = -1e4
    indices = envelope_indices([first, second], 2000)
    assert indices.size <= 2000
    assert np.all(np.diff(indices) > 0)
    assert indices[0] == 0 and indices[-1] == count - 1
    for channel in (first, second):
        assert channel[indices].max() == channel.max()
        assert channel[indices].min() == channel.min()
    assert envelope_indices([np.arange(10.0)], 2000).tolist() == list(range(10))
    assert uniform_indices(1000, 200).size <= 200


def stretched(dataset: xr.Dataset, duration: float, period: float) -> xr.Dataset:
    """The run spread over ``duration`` at ``period``: a long run of the same layout."""
    time = dataset["time"].values
    factor = duration / time[-1]
    new_time = np.arange(0.0, duration + 0.5 * period, period)
    source = new_time / factor

    def along(values: np.ndarray, old: np.ndarray, new: np.ndarray) -> np.ndarray:
        flat = values.reshape(values.shape[0], -1)
        columns = [np.interp(new, old, flat[:, k]) for k in range(flat.shape[1])]
        return np.column_stack(columns).reshape((new.size, *values.shape[1:]))

    data_vars = {}
    for name, variable in dataset.data_vars.items():
        values = variable.values
        if variable.dims and variable.dims[0] == "time":
            values = along(values, time, source)
            if name in ("position", "vessel_position"):  # cover the stretched distance
                values[:, 0] = values[0, 0] + (values[:, 0] - values[0, 0]) * factor
        elif variable.dims and variable.dims[0] == "trench_station":
            stations = dataset["trench_distance"].values
            values = along(values, stations, np.linspace(0, stations[-1], new_time.size))
        data_vars[name] = (variable.dims, values, variable.attrs)
    distance = np.interp(source, time, dataset["distance"].values) * factor
    trench_end = dataset["trench_distance"].values[-1] * factor
    coords = {
        "time": ("time", new_time, dataset["time"].attrs),
        "distance": ("time", distance, dataset["distance"].attrs),
        "trench_distance": (
            "trench_station",
            np.linspace(0.0, trench_end, new_time.size),
            dataset["trench_distance"].attrs,
        ),
    }
    for name in ("skid", "steering_cylinder", "component"):
        coords[name] = dataset[name].values
    return xr.Dataset(data_vars, coords, dataset.attrs)


def test_the_report_of_a_one_hour_run_stays_under_ten_megabytes(tmp_path):
    hour = stretched(short_run(), 3600.0, 0.01)
    assert hour.sizes["time"] == 360_001
    path = tmp_path / "results.nc"
    hour.to_netcdf(path)
    written = write_report(path)
    assert written == tmp_path / "report.html"
    size = written.stat().st_size
    assert size < 10 * MEGABYTE, f"{size / MEGABYTE:.2f} MB"
    document = written.read_text(encoding="utf-8")
    for target, figure in figures(document).items():
        if target.startswith("replay"):
            continue
        for trace in figure["data"]:
            assert trace["x"]["dtype"] == "f4", target  # base64 typed arrays of 32-bit floats
            assert len(decoded(trace["x"])) <= 2000, target
    values = key_values(document)
    assert values["tow_force_peak"] == pytest.approx(float(hour["tow_force"].max()), rel=1e-12)


def sweep_dataset(axes, failed: set[int]) -> xr.Dataset:
    """A study Dataset assembled by the sweep's own code, some cases failed."""
    records = {}
    for index, point in enumerate(sweep_points(axes)):
        ratio = float(point["wavelength_ratio"])
        height = float(point.get("wave_height", 0.1))
        if index in failed:
            record = {
                "status": "failed",
                "failure_reason": "RuntimeError: run did not complete: diverged (NaN)\n"
                'traceback tail:\n  File "sandwaves.py", line 9, in run_sandwaves_case',
                "outputs": {},
            }
        else:
            outputs = {
                "tow_force_peak": 1e5 * (1.0 + height / ratio),
                "pitch_range": ratio * height,
            }
            record = {"status": "ok", "failure_reason": "", "outputs": _encode_outputs(outputs)}
        records[index] = {"index": index, "point": point, "wall_time": 1.5, **record}
    attributes = {
        "tow_force_peak": {"units": "N", "long_name": "largest towline tension at the bridle"},
        "pitch_range": {"units": "degree", "long_name": "body pitch, largest minus smallest"},
    }
    dataset = _assemble(axes, records, attributes)
    dataset["flat_tow_force_peak"] = ((), 0.9e5, {"units": "N", "long_name": "flat bed"})
    dataset.attrs = {
        "title": "ploughsim parameter sweep",
        "ploughsim_version": __version__,
        "sweep_axes": json.dumps([axis.as_dict() for axis in axes]),
        "study": "sandwaves",
        "deck": short_run().attrs["deck"],
        "deck_sha256": short_run().attrs["deck_sha256"],
        "deck_title": "Onshore field trial",
        "cases": len(records),
        "cases_failed": len(failed),
    }
    return dataset


RATIOS = SweepAxis("wavelength_ratio", (0.5, 1.0, 2.0), "1", "wavelength over plough length")
HEIGHTS = SweepAxis("wave_height", (0.1, 0.2), "m", "crest-to-trough height")


def test_a_two_dimensional_study_gives_heatmaps_with_the_failed_case_marked(tmp_path):
    dataset = sweep_dataset((RATIOS, HEIGHTS), failed={3})  # ratio 1.0, height 0.2
    path = tmp_path / "sweep.nc"
    dataset.to_netcdf(path)
    document = write_report(path, tmp_path / "study.html").read_text(encoding="utf-8")
    rows = re.findall(r'<tr class="failed">(.*?)</tr>', document)
    assert len(rows) == 1
    assert "<td>1</td><td>0.2</td>" in rows[0]
    assert "RuntimeError: run did not complete: diverged (NaN)" in rows[0]
    assert "traceback" not in rows[0]
    drawn = figures(document)
    heatmap = drawn["plot-study-tow_force_peak"]["data"]
    assert heatmap[0]["type"] == "heatmap"
    assert heatmap[0]["x"] == ["0.5", "1", "2"] and heatmap[0]["y"] == ["0.1", "0.2"]
    crosses = [trace for trace in heatmap if trace.get("name") == "failed case"]
    assert len(crosses) == 1
    assert crosses[0]["x"] == ["1"] and crosses[0]["y"] == ["0.2"]
    assert "diverged" in crosses[0]["text"][0]
    assert "plot-study-pitch_range" in drawn
    assert not URL.findall(BUNDLE.sub("", document))


def test_a_one_dimensional_study_gives_lines_with_the_failed_case_marked():
    dataset = sweep_dataset((RATIOS,), failed={0})
    drawn = figures(build_report(dataset))
    traces = drawn["plot-study-tow_force_peak"]["data"]
    assert traces[0]["mode"] == "lines+markers"
    crosses = [trace for trace in traces if trace.get("name") == "failed case"]
    assert len(crosses) == 1 and decoded(crosses[0]["x"]) == [0.5]
    shapes = drawn["plot-study-tow_force_peak"]["layout"]["shapes"]
    assert shapes[0]["y0"] == pytest.approx(90.0)  # the flat-bed reference, kN


def test_a_dataset_without_a_valid_deck_still_gives_a_report(synthetic_results):
    document = build_report(synthetic_results)
    assert "No replay" in document
    assert "Raw deck values (SI)" in document
    assert synthetic_results.attrs["deck_sha256"] in document
    assert "touchdown" in document  # its events


@pytest.mark.parametrize(
    "content",
    [None, b"not a netcdf file\n", "netcdf-not-ploughsim"],
    ids=["missing", "not-netcdf", "not-ploughsim"],
)
def test_the_command_refuses_a_bad_file_with_exit_code_2(content, tmp_path, capsys):
    path = tmp_path / "results.nc"
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content is not None:
        xr.Dataset({"a": ("x", np.arange(3.0))}).to_netcdf(path)
    assert main(["report", str(path), "--out", str(tmp_path / "r.html")]) == 2
    error = capsys.readouterr().err
    assert str(path) in error and "cannot make a report" in error
    assert not (tmp_path / "r.html").exists()
    with pytest.raises(ReportInputError):
        write_report(path)


def test_the_command_writes_the_report_of_a_results_file(tmp_path, capsys):
    path = tmp_path / "results.nc"
    short_run().to_netcdf(path)
    assert main(["report", str(path)]) == 0
    assert "report written to" in capsys.readouterr().out
    assert (tmp_path / "report.html").stat().st_size > MEGABYTE


def test_run_with_report_writes_report_html_beside_the_results(tmp_path, capsys):
    short = "\n".join(
        'duration = "0.4 s"' if line.startswith("duration")
        else 'time_step = "40 ms"' if line.startswith("time_step")
        else line
        for line in EXAMPLE.read_text().splitlines()
    )  # fmt: skip
    deck = tmp_path / "deck.toml"
    deck.write_text(short)
    out = tmp_path / "out"
    assert main(["run", str(deck), "--out", str(out), "--quiet", "--report"]) == 0
    assert "report.html" in capsys.readouterr().out
    document = (out / "report.html").read_text(encoding="utf-8")
    with xr.open_dataset(out / "results.nc") as results:
        assert results.attrs["deck_sha256"] in document


def test_the_wedge_models_share_terms_are_stacked_below_the_tow_force(run_report):
    dataset, _ = run_report
    dataset = dataset.copy()
    terms = ["weight", "cohesion", "mouldboard"]
    values = np.outer(dataset["soil_force_static"].values, [0.5, 0.3, 0.2])
    dataset = dataset.assign_coords(share_term=terms)
    dataset["share_force_terms"] = (
        ("time", "share_term"),
        values,
        {"units": "N", "long_name": "x"},
    )
    figure = figures(build_report(dataset))["plot-tow-force"]
    below = [trace for trace in figure["data"] if trace.get("yaxis") == "y2"]
    assert [trace["name"] for trace in below] == terms
    assert all(trace["stackgroup"] == "share" for trace in below)
    assert decoded(below[0]["y"]) == pytest.approx(values[:, 0] * 1e-3, rel=1e-6)


def test_a_diverged_run_lists_the_divergence_with_its_time_and_distance(run_report):
    dataset, _ = run_report
    dataset = dataset.isel(time=slice(0, 100)).copy()
    dataset.attrs["termination"] = "diverged: runaway motion (12.00 m/s) at t = 3.960 s"
    document = build_report(dataset)
    events = document[document.index('id="events"') : document.index('id="plots"')]
    assert "divergence" in events and "runaway motion" in events
    assert format_number(float(dataset["time"][-1])) in events


def test_the_gauge_is_scaled_to_the_bollard_pull_else_the_rating(run_report):
    # The gauge reads the tow force against what limits it, not against the run's own
    # peak (which always looks nearly full): the vessel's bollard pull, else the plough's
    # rated tow force; the run's peak only when the deck gives neither.
    dataset, _ = run_report
    peak = float(dataset["tow_force"].max())
    for changes, expected, source in (
        ({"vessel": {"bollard_pull": 3.0 * peak}}, 3.0 * peak, "bollard pull"),
        ({"plough": {"rated_tow_force": 2.5 * peak}}, 2.5 * peak, "rated tow force"),
        ({}, peak, "peak of the run"),
    ):
        changed = dataset.copy()
        deck = json.loads(changed.attrs["deck"])
        for section, values in changes.items():
            deck[section].update(values)
        changed.attrs["deck"] = json.dumps(deck)
        record = deck_record(changed)
        gauge = build_replay(changed, record, record.deck.vessel.bollard_pull).gauge.data[0]
        assert gauge.gauge.axis.range[1] == pytest.approx(expected * 1e-3, rel=1e-12)
        assert source in gauge.title.text


def test_the_replay_holds_the_vessel_and_the_whole_towline_in_its_view(run_report):
    dataset, _ = run_report
    replay = build_replay(dataset, deck_record(dataset), None)
    payload = replay.payload
    assert payload["vessel"]
    vessel = np.array(payload["poses"]["vessel"])
    recorded = dataset["vessel_position"].values[uniform_indices(dataset["time"].size, 200)]
    assert vessel[:, :3] == pytest.approx(recorded, abs=1e-4)  # at its recorded tow point
    names = [trace.name for trace in replay.scene.data]
    assert any(name.startswith("winch") for name in names)  # onshore: the winch
    # Every frame's view (the camera follows the plough) holds the whole towline and the
    # vessel's hull: the line is not cut where the view ends.
    hull = next(part for part in payload["parts"] if part["body"] == "vessel")
    local = np.array(hull["vertices"]).reshape(-1, 3)
    towline = payload["lines"][-1]["points"]
    for frame, start in enumerate(payload["view"]["start"]):
        end = start + payload["view"]["length"]
        pose = vessel[frame]
        hull_x = pose[0] + local @ pose[3:6]
        line_x = [point[0] for point in towline[frame]]
        assert start <= min(line_x) and max(line_x) <= end
        assert max(hull_x) <= end + 1e-9
        assert towline[frame][-1] == pytest.approx(pose[:3].tolist(), abs=1e-4)


def test_the_trench_section_heaps_the_soil_it_cuts():
    # Closed form: the trapezoid cut d (b + d / tan(phi)) equals the two triangular heaps;
    # sampled finely, the section's net area is zero and its cut part is the closed form.
    from ploughsim.report.trench_section import REPOSE_ANGLE, section_area, section_height

    width, depth = 0.4, 0.8
    offsets = np.linspace(-6.0, 6.0, 120_001)
    heights = section_height(offsets, depth, width)
    cut = depth * (width + depth / np.tan(REPOSE_ANGLE))
    assert section_area(offsets, np.minimum(heights, 0.0)) == pytest.approx(-cut, rel=1e-6)
    assert section_area(offsets, heights) == pytest.approx(0.0, abs=1e-6 * cut)
    assert heights.min() == pytest.approx(-depth)  # the floor at the cut depth
    assert np.all(section_height(offsets, 0.0, width) == 0.0)  # no cut: the bed as it is


def test_the_report_plan_view_draws_the_route_the_plough_and_the_vessel(run_report):
    dataset, document = run_report
    plan = figures(document)["plot-plan-view"]
    names = {trace["name"] for trace in plan["data"]}
    assert {"route", "plough (share tip)", "vessel tow point"} <= names
    assert plan["layout"]["yaxis"]["scaleanchor"] == "x"  # equal axes
    plough = next(t for t in plan["data"] if t["name"] == "plough (share tip)")
    assert decoded(plough["x"])[-1] == pytest.approx(float(dataset["position"][-1, 0]), abs=1e-3)
