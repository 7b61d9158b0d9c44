"""The HTML report in a real browser: headless Chromium (Debian's) driven by Playwright.

The report of the shared short run (report_support.py) is opened from a file with the
network off and every non-file request aborted and recorded. Checked: no console error,
every plot drawn (a plot area of non-zero size with its traces in it), the replay slider
moving the plough (two screenshots of the 3-D scene differ), the time/distance switch.

Browser: ``$PLOUGHSIM_CHROMIUM``, else ``/usr/bin/chromium`` (``apt-get install
chromium``); Playwright's own browser downloads are not used. Without a browser these
tests skip, saying how to enable them, except in CI (``CI=true``), where they fail:
there the browser is installed by ``.ci/run`` and its absence is a broken set-up.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from report_support import short_run

from ploughsim.report import build_report

# Software WebGL (SwiftShader) for the 3-D scene on machines without a GPU; no sandbox
# because CI containers run as root, where Chromium's sandbox cannot start.
CHROMIUM_ARGUMENTS = [
    "--no-sandbox",
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-dev-shm-usage",
]
ENABLE = (
    "install Debian's Chromium (`apt-get install -y chromium`, found at /usr/bin/chromium, "
    "or set PLOUGHSIM_CHROMIUM) and Playwright (`pip install -e .[test]`; no "
    "`playwright install` needed)"
)
LOAD_TIMEOUT_MS = 60_000
# Requests a page from a file may make without the network.
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")


def _unavailable(reason: str):
    if os.environ.get("CI") == "true":
        pytest.fail(f"browser tests cannot run in CI: {reason}; {ENABLE}", pytrace=False)
    pytest.skip(f"browser tests skipped: {reason}; to enable them, {ENABLE}")


def chromium_path() -> str | None:
    """The Chromium executable to drive, or None."""
    candidate = os.environ.get("PLOUGHSIM_CHROMIUM") or "/usr/bin/chromium"
    if Path(candidate).is_file() and os.access(candidate, os.X_OK):
        return candidate
    return shutil.which("chromium")


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("Playwright is not installed")
    executable = chromium_path()
    if executable is None:
        _unavailable("no Chromium executable")
    with sync_playwright() as playwright:
        try:
            launched = playwright.chromium.launch(
                executable_path=executable, args=CHROMIUM_ARGUMENTS, headless=True
            )
        except Exception as error:  # playwright's Error: the browser would not start
            _unavailable(f"Chromium at {executable} did not start ({error})")
        yield launched
        launched.close()


@pytest.fixture(scope="module")
def report_url(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("report") / "report.html"
    path.write_text(build_report(short_run()), encoding="utf-8")
    return path.as_uri()


class OpenedReport:
    """A page of the report with its console errors and outside requests recorded."""

    def __init__(self, browser, url: str):
        # Offline and every request that is not local aborted: the page must not need one.
        self.context = browser.new_context(viewport={"width": 1280, "height": 900}, offline=True)
        self.errors: list[str] = []
        self.outside: list[str] = []
        self.page = self.context.new_page()
        self.page.on(
            "console", lambda message: message.type == "error" and self.errors.append(message.text)
        )
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.route("**/*", self._route)
        self.page.goto(url, wait_until="load", timeout=LOAD_TIMEOUT_MS)
        self.page.wait_for_selector("body[data-plots-ready=true]", timeout=LOAD_TIMEOUT_MS)

    def _route(self, route):
        url = route.request.url
        if url.startswith(LOCAL_SCHEMES):
            route.continue_()
        else:
            self.outside.append(url)
            route.abort()

    def close(self):
        self.context.close()


@pytest.fixture(scope="module")
def opened(browser, report_url):
    # One page for the module: loading plotly.js and drawing a dozen plots takes seconds
    # on a CPU-only machine. Each test below starts from a state it sets itself.
    report = OpenedReport(browser, report_url)
    yield report
    report.close()


# Per plot: the size of its drawing area and how many traces were drawn into it.
RENDERED = """
plot => {
  const svg = plot.querySelector('svg.main-svg');
  const box = svg ? svg.getBoundingClientRect() : {width: 0, height: 0};
  const drawn = plot.querySelectorAll(
    '.cartesianlayer .trace, .indicatorlayer .trace, .gl-container canvas'
  );
  const sizes = Array.from(plot.querySelectorAll('.gl-container canvas')).map(
    canvas => canvas.width * canvas.height
  );
  return {
    id: plot.id, width: box.width, height: box.height, drawn: drawn.length,
    traces: (plot.data || []).length, canvas: sizes.length ? Math.min(...sizes) : null
  };
}
"""


def test_the_report_loads_without_errors_or_network_and_draws_every_plot(opened):
    page = opened.page
    plots = page.query_selector_all(".js-plotly-plot")
    # the nine time-history figures, the trench profile, the 3-D scene and the gauge
    assert len(plots) >= 11
    for plot in plots:
        state = plot.evaluate(RENDERED)
        assert state["width"] > 100 and state["height"] > 100, state
        assert state["traces"] > 0 and state["drawn"] > 0, state
        if state["canvas"] is not None:
            assert state["canvas"] > 0, state
    # The tow force and its terms are drawn as lines across the plot. A steady run draws
    # them straight, which plotly simplifies to two points, so the test is their extent
    # along x against the plot area's width, not the length of their SVG paths.
    extents = page.evaluate(
        """() => {
          const plot = document.getElementById('plot-tow-force');
          // the drag rectangle covers the plot area of the first subplot
          const width = plot.querySelector('.draglayer .nsewdrag').getBBox().width;
          return Array.from(plot.querySelectorAll('.cartesianlayer path.js-line'))
            .map(path => path.getBBox().width / width);
        }"""
    )
    assert extents and min(extents) > 0.5, extents
    assert opened.errors == []
    assert opened.outside == []


SHARE_VERTEX_X = """
() => {
  const plot = document.getElementById('replay-plot');
  return plot.data.find(trace => trace.name === 'share and mouldboards').x[0];
}
"""


def test_moving_the_replay_slider_moves_the_plough(opened):
    page = opened.page
    scene = page.locator("#replay-plot")
    scene.scroll_into_view_if_needed()
    page.locator("#replay-slider").fill("0")
    page.wait_for_selector('#replay-plot[data-frame="0"]')
    page.wait_for_timeout(500)  # WebGL draws on the next animation frame
    before = scene.screenshot()
    x_before = page.evaluate(SHARE_VERTEX_X)
    last = page.get_attribute("#replay-slider", "max")
    assert int(last) > 100
    page.locator("#replay-slider").fill(last)
    page.wait_for_selector(f'#replay-plot[data-frame="{last}"]')
    page.wait_for_timeout(500)
    after = scene.screenshot()
    assert before != after
    # In the scene's data the share moved by about the distance towed (20 m).
    assert page.evaluate(SHARE_VERTEX_X) - x_before == pytest.approx(20.0, abs=1.0)
    assert "tow force" in page.inner_text("#replay-label")
    assert opened.errors == []


def test_play_advances_the_replay(opened):
    page = opened.page
    page.locator("#replay-slider").fill("0")
    page.wait_for_selector('#replay-plot[data-frame="0"]')
    page.click("#replay-play")
    assert page.inner_text("#replay-play") == "Pause"
    page.wait_for_function(
        "() => Number(document.getElementById('replay-plot').dataset.frame) >= 3",
        timeout=30_000,
    )
    page.click("#replay-play")  # pause
    assert page.inner_text("#replay-play") == "Play"
    assert opened.errors == []


# The drawn title of the bottom horizontal axis of the tow-force plot.
AXIS_TITLES = """
() => Array.from(document.querySelectorAll('#plot-tow-force .infolayer text'))
  .map(text => text.textContent)
  .filter(text => text.startsWith('time') || text.startsWith('distance'))
  .join('|')
"""


def test_the_plots_switch_between_time_and_distance(opened):
    page = opened.page
    page.check("input[name=horizontal-axis][value=distance]")
    page.wait_for_selector("body[data-horizontal-axis=distance]")
    assert page.evaluate(AXIS_TITLES).startswith("distance towed")
    page.check("input[name=horizontal-axis][value=time]")
    page.wait_for_selector("body[data-horizontal-axis=time]")
    assert page.evaluate(AXIS_TITLES).startswith("time")
    assert opened.errors == []


# The replay's scene as drawn: the vessel's hull, the towline's points and the x range
# of the view, at the frame shown.
REPLAY_SCENE = """
() => {
  const plot = document.getElementById('replay-plot');
  const hull = plot.data.find(trace => /^(tow vessel|winch)/.test(trace.name));
  const line = plot.data.find(trace => trace.name.startsWith('towline'));
  return {
    hull: hull ? {x: Array.from(hull.x), y: Array.from(hull.y), z: Array.from(hull.z)} : null,
    line: {x: Array.from(line.x), y: Array.from(line.y), z: Array.from(line.z)},
    range: plot._fullLayout.scene.xaxis.range,
  };
}
"""


def test_the_replay_shows_the_vessel_and_the_towline_up_to_it(opened, report_url):
    page = opened.page
    last = page.get_attribute("#replay-slider", "max")
    vessel = page.evaluate(
        "() => JSON.parse(document.getElementById('replay-data').textContent).poses.vessel"
    )
    for frame in ("0", last):
        page.locator("#replay-slider").fill(frame)
        page.wait_for_selector(f'#replay-plot[data-frame="{frame}"]')
        drawn = page.evaluate(REPLAY_SCENE)
        assert drawn["hull"] is not None, "no vessel in the scene"
        low, high = drawn["range"]
        # the hull inside the view, its stern at the recorded tow point
        assert low <= min(drawn["hull"]["x"]) and max(drawn["hull"]["x"]) <= high + 1e-6
        tow_point = vessel[int(frame)][:3]
        end = [drawn["line"][k][-1] for k in ("x", "y", "z")]
        assert end == pytest.approx(tow_point, abs=1e-3)  # the towline reaches the vessel
        assert low <= min(drawn["line"]["x"]) and max(drawn["line"]["x"]) <= high
    assert opened.errors == []


@pytest.fixture(scope="module")
def rated_report_url(tmp_path_factory) -> tuple[str, float]:
    import json

    dataset = short_run()
    deck = json.loads(dataset.attrs["deck"])
    pull = 3.0 * float(dataset["tow_force"].max())
    deck["vessel"]["bollard_pull"] = pull
    dataset.attrs["deck"] = json.dumps(deck)
    path = tmp_path_factory.mktemp("rated") / "report.html"
    path.write_text(build_report(dataset), encoding="utf-8")
    return path.as_uri(), pull


def test_the_gauge_scale_is_the_bollard_pull(browser, rated_report_url):
    url, pull = rated_report_url
    report = OpenedReport(browser, url)
    try:
        scale = report.page.evaluate(
            "() => document.getElementById('replay-gauge')._fullData[0].gauge.axis.range"
        )
        assert scale[0] == 0.0 and scale[1] == pytest.approx(pull * 1e-3, rel=1e-9)
        # The drawn tick labels run up towards the bollard pull (in kN; plotly's ticks
        # step by 1, 2 or 5 powers of ten, so the largest is above half the full scale),
        # far past the run's own peak, a third of it.
        ticks = report.page.evaluate(
            """() => Array.from(document.querySelectorAll('#replay-gauge .xangularaxistick text'))
                 .map(text => Number(text.textContent.replace(/\u2212/g, '-')))"""
        )
        assert ticks, "no gauge ticks drawn"
        assert 0.5 * pull * 1e-3 < max(ticks) <= pull * 1e-3
        assert report.errors == []
    finally:
        report.close()
