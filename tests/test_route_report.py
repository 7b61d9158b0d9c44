"""``ploughsim report`` on a route assessment's results folder: a self-contained HTML page
whose summary, register, alignment chart and plan view hold the numbers of route.nc,
register.csv and summary.json (read back and compared, not re-derived by the same code),
with the CPTs' qc on the ground-unit panel; and drawn in headless Chromium where one is
installed (test_report_browser.py's set-up)."""

from __future__ import annotations

import csv
import json
import re

import numpy as np
import pytest
import xarray as xr
from route_decks import target_table, unit_table, write_deck
from test_report import BUNDLE, URL, decoded, figures
from test_report_browser import browser  # noqa: F401 (the fixture)

from ploughsim.cli import main

CPT = "depth [m],qc [MPa],fs [kPa]\n0.2,0.20,2\n1.0,0.30,3\n2.0,0.40,4\n3.0,0.50,5\n"


@pytest.fixture(scope="module")
def route_results(tmp_path_factory):
    """A 400 m route in two clay units, a CPT in the second, a target the first misses."""
    folder = tmp_path_factory.mktemp("route")
    (folder / "cpt.csv").write_text(CPT)
    units = unit_table(
        "soft", 0, 200, 'soil = { preset = "soft-clay" }\nsample_kps = [100]'
    ) + unit_table(
        "firm", 200, 400, 'soil = { preset = "firm-clay" }\nparameter = "undrained_shear_strength"'
    )
    cpts = '[[route.cpts]]\nfile = "cpt.csv"\nkp = 300\n'
    route = (
        f'station_spacing = "50 m"\n{units}{target_table(0, 200, 3.0)}'
        f"{target_table(200, 400, 1.5)}{cpts}"
    )
    deck = write_deck(folder, route)
    out = folder / "out"
    assert main(["route", str(deck), "--out", str(out), "--quiet"]) == 0
    assert main(["report", str(out)]) == 0
    return out


def test_the_route_report_is_one_self_contained_page(route_results):
    document = (route_results / "report.html").read_text(encoding="utf-8")
    own = BUNDLE.sub("", document)
    assert len(BUNDLE.findall(document)) == 1 and not URL.findall(own)
    for section in ("summary", "alignment", "plan", "register", "inputs"):
        assert f'<section id="{section}">' in document
    assert not re.search(r"(?:src|href)\s*=\s*['\"]?\s*(?:https?:)?//", own)


def test_the_register_table_holds_register_csv(route_results):
    document = (route_results / "report.html").read_text(encoding="utf-8")
    with open(route_results / "register.csv", newline="") as file:
        rows = list(csv.reader(file))
    register = document[document.index('<section id="register">') :]
    register = register[: register.index("</section>")]
    body = re.findall(r"<tr(?: class=\"[^\"]*\")?>(.*?)</tr>", register)[1:]  # no header
    assert len(body) == len(rows) - 1
    for line, row in zip(body, rows[1:], strict=True):
        cells = [re.sub(r"<[^>]+>", "", cell) for cell in re.findall(r"<td>(.*?)</td>", line)]
        for shown, written in zip(cells, row, strict=True):
            if written and re.fullmatch(r"[-+0-9.e]+", written):
                assert float(shown) == pytest.approx(float(written), rel=5e-4)  # 4 digits shown
            else:
                assert shown == written.strip('"')
    # the first unit misses its 3 m target (beyond the plough): marked in the table
    assert 'class="failed"' in register


def test_the_summary_states_summary_json(route_results):
    document = (route_results / "report.html").read_text(encoding="utf-8")
    result = json.loads((route_results / "summary.json").read_text())
    summary = document[document.index('<section id="summary">') :]
    summary = summary[: summary.index("</section>")]
    share = result["share_meeting_target"]["best"]
    assert f"{share:.1%}" in summary
    assert result["failing_sections"] and "Sections short of the target" in summary


def test_the_alignment_chart_and_plan_view_draw_route_nc(route_results):
    document = (route_results / "report.html").read_text(encoding="utf-8")
    drawn = figures(document)
    with xr.open_dataset(route_results / "route.nc") as stored:
        dataset = stored.load()
    best = dataset.sel(case="best")
    traces = {trace.get("name"): trace for trace in drawn["plot-alignment"]["data"]}
    np.testing.assert_allclose(
        decoded(traces["tow force best"]["y"]),
        (best["tow_force"].values / 1e3).astype(np.float32),
        rtol=1e-6,
    )
    np.testing.assert_allclose(
        decoded(traces["DoL best"]["y"]), best["depth_of_lowering"].values, rtol=1e-6
    )
    # the CPT at KP 300 m: mean qc over 0 to the deepest target (3 m) = mean of its rows
    cpt = traces["CPT mean qc over the cut"]
    assert decoded(cpt["x"]) == pytest.approx([0.3])
    assert decoded(cpt["y"]) == pytest.approx([np.mean([0.20, 0.30, 0.40, 0.50])], rel=1e-6)
    layout = drawn["plot-alignment"]["layout"]
    titles = [axis["title"]["text"] for name, axis in layout.items() if name.startswith("yaxis")]
    assert "CPT qc [MPa]" in titles and "tow force [kN]" in titles
    plan = drawn["plot-route-plan"]["data"][0]
    np.testing.assert_allclose(decoded(plan["x"]), dataset["easting"].values, rtol=1e-7)
    np.testing.assert_allclose(
        decoded(plan["marker"]["color"]), best["margin"].values, rtol=1e-6, atol=1e-7
    )
    assert plan["marker"]["cmin"] == -plan["marker"]["cmax"]  # symmetric about zero


def test_report_refuses_a_route_folder_without_route_nc(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "no such results file" in capsys.readouterr().err


def test_the_route_report_draws_in_a_browser_offline(route_results, browser):  # noqa: F811
    """Headless Chromium (skipped without one, as tests/test_report_browser.py): the page
    loads offline with no console error and no outside request, and both plots are drawn:
    the alignment chart's six panels with their traces, the plan view's stations."""
    from test_report_browser import RENDERED, OpenedReport

    opened = OpenedReport(browser, (route_results / "report.html").as_uri())
    try:
        for target in ("plot-alignment", "plot-route-plan"):
            state = opened.page.locator(f"#{target}").evaluate(RENDERED)
            assert state["width"] > 300 and state["height"] > 300, state
            assert state["traces"] > 0 and state["drawn"] > 0, state
        panels = opened.page.evaluate(
            "() => document.querySelectorAll('#plot-alignment .cartesianlayer .subplot').length"
        )
        assert panels >= 6
        assert opened.errors == [] and opened.outside == []
    finally:
        opened.close()
