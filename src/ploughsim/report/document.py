"""Assemble the report: one HTML file with every script, style and figure inline.

The page needs no network: plotly.js is embedded whole (``plotly.offline.get_plotlyjs``,
in the ``<script id="plotly-bundle">`` element, verbatim with its licence), the report's
own style and script are read from ``assets/``, and the figures and replay data are JSON
in ``<script type="application/json">`` elements that the script draws. The bundle is the
only place where URL strings appear (XML namespaces, the map styles of plotly's map
traces, licence links); the report uses no map traces and nothing on the page links or
loads from outside.

Layout for a run: header (scenario, version, deck hash, date, engine settings), inputs,
key results and events, plots against time or distance, the 3-D replay, references and
assumptions. For a study: header, inputs of the base deck, the cases with failed ones
marked, plots over the swept dimensions, references. For a route assessment (route.nc):
header, the summary and its failing sections, the alignment chart, the plan view
coloured by the margin to the target DoL, the KP-range register, the inputs.
"""

from __future__ import annotations

import html
from importlib.resources import files
from pathlib import Path
from typing import Any

import plotly.offline
import xarray as xr

from ploughsim.output.atomic import write_text_atomically
from ploughsim.report import (
    inputs,
    references,
    replay,
    route_plots,
    run_plots,
    study_plots,
    summary,
)
from ploughsim.report.figures import PLOT_CONFIG, dumps, figure_json
from ploughsim.report.labels import display_unit, format_number
from ploughsim.report.loading import (
    ROUTE,
    RUN,
    DeckRecord,
    deck_record,
    json_attribute,
    open_results,
    results_kind,
)

REPORT_FILENAME = "report.html"


def _asset(name: str) -> str:
    return files("ploughsim.report").joinpath("assets", name).read_text(encoding="utf-8")


def _text(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _table(headings: list[str], rows: list[list[str]], classes: list[str] | None = None) -> str:
    """A table of already escaped cells; ``classes`` gives each row's class."""
    head = "".join(f"<th>{heading}</th>" for heading in headings)
    body = []
    for index, row in enumerate(rows):
        row_class = f' class="{classes[index]}"' if classes and classes[index] else ""
        body.append(f"<tr{row_class}>" + "".join(f"<td>{cell}</td>" for cell in row) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _settings_table(settings: dict[str, Any]) -> str:
    rows = [[_text(name), f"<code>{_text(value)}</code>"] for name, value in settings.items()]
    return _table(["setting", "value"], rows) if rows else ""


class _Page:
    """The parts of the page, in order, and the sections listed in the navigation."""

    def __init__(self) -> None:
        self.parts: list[str] = []
        self.sections: list[tuple[str, str]] = []

    def section(self, identifier: str, title: str, body: str) -> None:
        self.sections.append((identifier, title))
        self.parts.append(f'<section id="{identifier}"><h2>{_text(title)}</h2>{body}</section>')

    def plot(
        self,
        identifier: str,
        title: str,
        figure,
        description: str = "",
        axes: dict | None = None,
        target: str | None = None,
    ) -> str:
        """A plot's heading, its empty div and the JSON the script draws into it."""
        target = target or f"plot-{identifier}"
        note = f'<p class="note">{_text(description)}</p>' if description else ""
        axes_json = (
            f'<script type="application/json" class="plot-axes" data-target="{target}">'
            f"{dumps(axes)}</script>"
            if axes
            else ""
        )
        return (
            f"<h3>{_text(title)}</h3>{note}"
            f'<div class="plot" id="{target}"></div>'
            f'<script type="application/json" class="plot-figure" data-target="{target}">'
            f"{figure_json(figure)}</script>{axes_json}"
        )


def _header(dataset: xr.Dataset, title: str) -> str:
    rows = []
    for name, value in summary.header_fields(dataset):
        shown = f'<span class="hash">{_text(value)}</span>' if "sha256" in name else _text(value)
        if name == "termination" and value != "completed":
            shown = f'<span class="warning">{shown}</span>'
        rows.append([_text(name), shown])
    return f"<header><h1>{_text(title)}</h1>{_table(['', ''], rows)}</header>"


def _inputs_body(record: DeckRecord) -> str:
    parts = []
    if record.deck is None and record.problem:
        parts.append(f'<p class="note">Raw deck values (SI): {_text(record.problem)}.</p>')
    for section in inputs.input_sections(record):
        rows = [
            [
                f"<code>{_text(row.key)}</code>",
                f'<span class="number">{_text(row.value)}</span>',
                _text(row.unit),
                _text(row.written),
                _text(row.description),
            ]
            for row in section.rows
        ]
        notes = "".join(f'<p class="note">{_text(note)}</p>' for note in section.notes)
        parts.append(
            f"<details{' open' if section.name in ('plough', 'soil') else ''}>"
            f"<summary>{_text(section.name)}</summary>{notes}"
            f"{_table(['key', 'value', 'unit', 'as written', 'description'], rows)}</details>"
        )
    return "".join(parts) or '<p class="note">The results carry no deck.</p>'


def _key_results_body(dataset: xr.Dataset, record: DeckRecord) -> str:
    rows, classes = [], []
    for figure in summary.key_figures(dataset, record):
        unit, factor = display_unit(figure.units)
        value = figure.value * factor
        limit = (
            ""
            if figure.limit is None
            else (
                f"{_text(figure.limit_label)} {format_number(figure.limit * factor)} {_text(unit)}"
            )
        )
        ratio = figure.ratio
        shown_ratio = "" if ratio is None else f"{ratio:.0%}"
        exceeded = ratio is not None and figure.units == "N" and ratio > 1.0
        shallow = ratio is not None and figure.units == "m" and ratio < 0.9
        if exceeded or shallow:
            shown_ratio = f'<span class="warning">{shown_ratio}</span>'
        rows.append(
            [
                _text(figure.label),
                f'<span class="number" data-key="{_text(figure.key)}" '
                f'data-value="{figure.value!r}">{format_number(value)}</span>',
                _text(unit),
                limit,
                shown_ratio,
            ]
        )
        classes.append("")
    window = summary.steady_window(dataset)
    start = float(window["time"][0]) if window["time"].size else float("nan")
    note = (
        f'<p class="note">Means over the steady window from t = {format_number(start)} s '
        "(the last quarter of the run, as in summary.json); peaks, minima and ranges over "
        "the whole run. Forces in kN.</p>"
    )
    if summary.bollard_pull(record) is None:
        note += '<p class="note">The deck gives no vessel bollard pull to compare with.</p>'
    return note + _table(["result", "value", "unit", "compared with", "ratio"], rows, classes)


def _events_body(dataset: xr.Dataset) -> str:
    listed = summary.events(dataset)
    if not listed:
        return '<p class="note">No events (no ride-out, no limit reached).</p>'
    rows = [
        [
            _text(event.get("kind", "")),
            format_number(float(event.get("time", float("nan")))),
            format_number(float(event.get("distance", float("nan")))),
            _text(event.get("message", "")),
        ]
        for event in listed
    ]
    return _table(["event", "time [s]", "distance [m]", "message"], rows)


def _references_body(dataset: xr.Dataset, record: DeckRecord) -> str:
    parts = []
    stored = references.run_references(dataset)
    if stored:
        parts.append(
            "<h3>Used by this run</h3><ul>"
            + "".join(f"<li>{_text(item)}</li>" for item in stored)
            + "</ul>"
        )
    for note in references.model_notes(record):
        items = [f"<li>{_text(item)}</li>" for item in note.references]
        items += [f"<li>Assumption: {_text(item)}</li>" for item in note.assumptions]
        parts.append(f"<h3>{_text(note.title)}</h3><ul>{''.join(items)}</ul>")
    parts.append(
        "<h3>Every run</h3><ul>"
        + "".join(f"<li>{_text(item)}</li>" for item in references.GENERAL_ASSUMPTIONS)
        + "</ul>"
    )
    return "".join(parts)


def _run_page(dataset: xr.Dataset, page: _Page) -> str:
    record = deck_record(dataset)
    pull = summary.bollard_pull(record)
    target = summary.target_depth(dataset, record)
    title = str(dataset.attrs.get("title") or "ploughsim run")
    settings = summary.engine_settings(dataset)
    header = _header(dataset, title)
    page.section("engine", "Engine settings", _settings_table(settings))
    page.section("inputs", "Inputs", _inputs_body(record))
    page.section("key-results", "Key results", _key_results_body(dataset, record))
    page.section("events", "Events", _events_body(dataset))
    plots = run_plots.run_plots(dataset, pull, target)
    switch = (
        '<div class="controls"><span>horizontal axis:</span>'
        '<label><input type="radio" name="horizontal-axis" value="time" checked> time</label>'
        '<label><input type="radio" name="horizontal-axis" value="distance"> distance</label>'
        "</div>"
    )
    body = switch + "".join(
        page.plot(plot.identifier, plot.title, plot.figure, plot.description, plot.axes)
        for plot in plots
    )
    page.section("plots", "Time histories", body)
    built = replay.build_replay(dataset, record, pull)
    if built is None:
        reason = record.problem or "the results carry no motion to replay"
        page.section("replay", "3-D replay", f'<p class="note">No replay: {_text(reason)}.</p>')
    else:
        controls = (
            '<div class="controls"><button id="replay-play" type="button">Play</button>'
            '<input id="replay-slider" type="range" min="0" max="0" step="1" value="0" '
            'aria-label="replay frame">'
            '<span id="replay-label"></span></div>'
        )
        scene = (
            '<div class="replay"><div>'
            + page.plot(
                "replay-scene",
                "Plough over the seabed",
                built.scene,
                replay.describe(built),
                target="replay-plot",
            )
            + "</div><div>"
            + page.plot("replay-gauge", "Tow force", built.gauge, target="replay-gauge")
            + "</div></div>"
        )
        data = f'<script type="application/json" id="replay-data">{dumps(built.payload)}</script>'
        page.section("replay", "3-D replay", controls + scene + data)
    page.section("references", "References and assumptions", _references_body(dataset, record))
    return header


def _study_page(dataset: xr.Dataset, page: _Page) -> str:
    record = deck_record(dataset)
    study = str(dataset.attrs.get("study", "parameter sweep"))
    base = str(dataset.attrs.get("deck_title", "")) or str(dataset.attrs.get("title", ""))
    title = f"Study: {study}" + (f", {base}" if base else "")
    header = _header(dataset, title)
    settings = json_attribute(dataset, "study_settings", {})
    counts = {
        name: dataset.attrs[name]
        for name in ("cases", "cases_failed", "cases_run", "scheduler", "workers", "case_function")
        if name in dataset.attrs
    }
    page.section("study", "Study settings", _settings_table({**counts, **(settings or {})}))
    page.section("inputs", "Inputs of the base deck", _inputs_body(record))
    listed = study_plots.cases(dataset)
    dims = study_plots.swept_dimensions(dataset)
    rows, classes = [], []
    for case in listed:
        failed = case.status == "failed"
        status = (
            f'<span class="failed-mark">{_text(case.status)}</span>'
            if failed
            else _text(case.status)
        )
        rows.append(
            [_text(case.point[d]) for d in dims]
            + [status, _text(study_plots.first_line(case.reason)), format_number(case.wall_time, 3)]
        )
        classes.append("failed" if failed else "")
    cases_body = _table(
        [_text(d) for d in dims] + ["status", "reason", "wall time [s]"], rows, classes
    )
    scalars = study_plots.reference_values(dataset)
    if scalars:
        cases_body += "<h3>Scalar results</h3>" + _table(
            ["result", "value", "unit"], [[_text(a), _text(b), _text(c)] for a, b, c in scalars]
        )
    page.section("cases", "Cases", cases_body)
    body = "".join(
        page.plot(plot.identifier, plot.title, plot.figure)
        for plot in study_plots.study_plots(dataset)
    )
    page.section(
        "plots",
        "Outputs over the swept dimensions",
        '<p class="note">Failed cases are marked with a red cross (reason on hover).</p>' + body,
    )
    page.section("references", "References and assumptions", _references_body(dataset, record))
    return header


def _route_summary_body(result: dict) -> str:
    rows = [
        ["mode", _text(result["mode"])],
        ["route length", f"{format_number(result['route_length_m'] / 1e3)} km"],
        ["stations", _text(result["stations"])],
    ]
    if result["mode"] != "dynamic":
        rows.append(["steady solves (table nodes)", _text(result["solved_nodes"])])
    for case, hours in result["duration_h"].items():
        rows.append([f"duration, {_text(case)}", f"{format_number(hours)} h"])
    for case, share in result["share_meeting_target"].items():
        rows.append([f"share of the route meeting the target, {_text(case)}", f"{share:.1%}"])
    if "expected_share_meeting_target" in result:
        rows.append(
            [
                f"expected share meeting the target ({_text(result['realisations'])} realisations)",
                f"{result['expected_share_meeting_target']:.1%}",
            ]
        )
    body = _table(["", ""], rows)
    failing = result["failing_sections"]
    if not failing:
        return body + '<p class="note">Every section meets its target DoL.</p>'
    failing_rows = [
        [
            format_number(section["start_kp"]),
            format_number(section["end_kp"]),
            _text(section["ground_unit"]),
            format_number(section["target_dol"]),
            format_number(section["dol_best"]),
            _text(section["why"]),
        ]
        for section in failing
    ]
    return (
        body
        + "<h3>Sections short of the target or without data</h3>"
        + _table(
            ["start KP [m]", "end KP [m]", "unit", "target DoL [m]", "best DoL [m]", "why"],
            failing_rows,
            ["failed"] * len(failing_rows),
        )
    )


def _register_body(rows: list[dict]) -> str:
    from ploughsim.route_assessment.register import column_headings, row_cells

    headings = [_text(heading) for heading in column_headings()]
    cells = [
        ["" if cell is None else _text(cell) for cell in row_cells(row, digits=4)] for row in rows
    ]
    classes = ["failed" if row["dol_best"] < row["target_dol"] - 1e-3 else "" for row in rows]
    note = (
        '<p class="note">As register.csv: one row per KP range of one unit, target, data '
        "confidence, outcome and governing limit; predicted DoL the least over the range. "
        "Rows short of the target are marked.</p>"
    )
    return note + _table(headings, cells, classes)


def _route_page(dataset: xr.Dataset, page: _Page) -> str:
    from ploughsim.route_assessment.register import register_rows
    from ploughsim.route_assessment.register import summary as route_summary

    record = deck_record(dataset)
    rows = register_rows(dataset)
    result = route_summary(dataset, rows)
    header = _header(dataset, str(dataset.attrs.get("title") or "ploughsim route assessment"))
    page.section("summary", "Summary", _route_summary_body(result))
    page.section(
        "alignment",
        "Alignment chart",
        page.plot(
            "alignment",
            "Along KP",
            route_plots.alignment_figure(dataset),
            "Top to bottom: seabed and DoL reference; ground units with the strength "
            "multiplier and the CPTs' mean qc; tow force against the spread's limits; "
            "achieved DoL against the target and the plough's maximum depth; speed and "
            "cumulative time; flags.",
        ),
    )
    page.section(
        "plan",
        "Plan view",
        page.plot(
            "route-plan",
            "Route coloured by the margin to the target DoL",
            route_plots.plan_figure(dataset),
            "Best estimate; red short of the target, green deeper than it.",
        ),
    )
    page.section("register", "KP-range register", _register_body(rows))
    page.section("inputs", "Inputs", _inputs_body(record))
    return header


def build_report(dataset: xr.Dataset) -> str:
    """The report of a run, a study or a route assessment as one self-contained HTML
    document.

    Parameters
    ----------
    dataset
        A run's results Dataset, a study's sweep Dataset or a route assessment's
        (route.nc), loaded.

    Raises
    ------
    ploughsim.report.loading.ReportInputError
        If the Dataset is neither.
    """
    kind = results_kind(dataset)
    page = _Page()
    pages = {RUN: _run_page, ROUTE: _route_page}
    header = pages.get(kind, _study_page)(dataset, page)
    navigation = (
        "<nav>"
        + "".join(
            f'<a href="#{identifier}">{_text(title)}</a>' for identifier, title in page.sections
        )
        + "</nav>"
    )
    title = _text(
        dataset.attrs.get("title") or dataset.attrs.get("deck_title") or "ploughsim report"
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{title}</title>"
        f"<style>{_asset('report.css')}</style>"
        f'<script id="plotly-bundle">{plotly.offline.get_plotlyjs()}</script>'
        f"</head><body>{header}{navigation}{''.join(page.parts)}"
        f'<script type="application/json" id="plot-config">{dumps(PLOT_CONFIG)}</script>'
        f"<script>{_asset('report.js')}</script></body></html>\n"
    )


def write_report(results: str | Path, out: str | Path | None = None) -> Path:
    """Read a results or study file and write its report, atomically.

    Parameters
    ----------
    results
        ``results.nc`` of a run, ``sweep.nc`` of a study, or ``route.nc`` of a route
        assessment (or its results folder).
    out
        The HTML file; default ``report.html`` beside ``results``.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    results = Path(results)
    dataset = open_results(results)
    beside = results if results.is_dir() else results.parent
    target = Path(out) if out is not None else beside / REPORT_FILENAME
    return write_text_atomically(target, build_report(dataset))
