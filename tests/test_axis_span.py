"""Axes an engineer reads right: a steady channel drawn as constant, real variation kept.

A steady run's channels are constant to within rounding (a 0.8 m trench with nanometre
jitter, a roll of 1e-10 degree). The shared rule (:mod:`ploughsim.output.axis_span`) gives
such a panel a minimum span and a "constant at" note, in the PNGs and in the report's
plotly figures alike; tick labels are plain numbers, with no offset, scale factor or SI
prefix. A channel that really varies (a sandwave's 0.1 m) keeps its own range.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from ploughsim.output import plots
from ploughsim.output.axis_span import axis_span, label_unit, minimum_span
from ploughsim.report.run_plots import run_plots
from ploughsim.studies import plots as study_plots

NOISE = np.random.default_rng(7).normal(size=400)
#: Anything but digits, signs, a decimal point and spaces: an offset's "e", an SI prefix.
NOT_A_PLAIN_NUMBER = re.compile(r"[^0-9.\-\u2212+ ]|.\+")


def at_least(span, floor):
    """``span >= floor`` up to the rounding of centre +- half the floor."""
    return span >= floor * (1.0 - 1e-9)


def steady(dataset):
    """The synthetic results as a steady run: depths, roll and yaw constant but for noise."""
    noise = NOISE[: dataset.sizes["time"]]
    dataset["share_depth"].values[:] = 0.8 + 1e-9 * noise
    stations = dataset.sizes["trench_station"]
    dataset["trench_depth"].values[:] = 0.8 + 1e-9 * NOISE[:stations]
    dataset["trench_floor_elevation"].values[:] = -0.8 + 1e-9 * NOISE[:stations]
    dataset["roll"].values[:] = 1e-10 * noise
    dataset["yaw"].values[:] = -2e-12 * noise
    return dataset


def drawn_axes(figure):
    """The figure's axes with data, after drawing, so that tick labels are final."""
    figure.canvas.draw()
    return [axes for axes in figure.axes if axes.get_lines()]


def assert_plain_ticks(axes):
    for axis in (axes.xaxis, axes.yaxis):
        assert axis.get_offset_text().get_text() == ""
        labels = [label.get_text() for label in axis.get_ticklabels() if label.get_text()]
        assert labels
        for label in labels:
            assert not NOT_A_PLAIN_NUMBER.search(label), label


def test_a_channel_constant_but_for_noise_gets_the_floor_and_a_note():
    span = axis_span([0.8 + 1e-9 * NOISE], "m")
    assert at_least(span.upper - span.lower, 1e-3)
    assert span.lower < 0.8 < span.upper
    assert span.constant == "constant at 0.800 m"


def test_the_floor_is_relative_for_large_values_and_absolute_near_zero():
    assert minimum_span(1151.2, "kN") == pytest.approx(1.1512)  # 1e-3 of the magnitude
    assert minimum_span(3.0, "kN") == pytest.approx(0.1)  # the 0.1 kN floor
    roll = axis_span([1e-10 * NOISE], "degree")
    assert roll.upper - roll.lower == pytest.approx(0.01)
    assert roll.constant == "constant at 0.00 degree"  # no "-0.00" from the noise's sign


@pytest.mark.parametrize(
    ("values", "unit"),
    [
        (0.8 + 0.05 * np.sin(np.linspace(0.0, 20.0, 400)), "m"),  # sandwave: 0.1 m
        (0.8 + 0.001 * np.linspace(0.0, 1.0, 400), "m"),  # a 1 mm settling
        (np.linspace(-0.02, 0.02, 50), "deg"),  # a 0.04 degree roll
    ],
)
def test_real_variation_keeps_its_own_range(values, unit):
    span = axis_span([values], unit)
    assert span.lower is None and span.upper is None and span.constant == ""


def test_nan_samples_and_empty_panels_are_left_to_the_library():
    assert axis_span([np.full(10, np.nan)], "m").lower is None
    assert axis_span([], "m").lower is None
    assert axis_span([np.array([0.8, np.nan, 0.8])], "m").constant == "constant at 0.800 m"


def test_the_unit_of_a_label_is_its_final_bracket():
    assert label_unit("tow force [kN]") == "kN"
    assert label_unit("share depth") == ""


def test_steady_png_panels_are_drawn_constant_with_plain_ticks(synthetic_results):
    dataset = steady(synthetic_results)
    for figure in (plots.plot_trench_depth(dataset), plots.plot_attitude(dataset)):
        for axes in drawn_axes(figure):
            assert_plain_ticks(axes)
    trench = drawn_axes(plots.plot_trench_depth(dataset))
    for axes in trench:
        bottom, top = sorted(axes.get_ylim())
        assert at_least(top - bottom, 1e-3)  # not the nanometre noise spread over the axis
        notes = [text.get_text() for text in axes.texts]
        assert "constant at 0.800 m" in notes
    pitch, roll, yaw = drawn_axes(plots.plot_attitude(dataset))
    for axes in (roll, yaw):
        bottom, top = sorted(axes.get_ylim())
        assert at_least(top - bottom, 0.01)
        assert [text.get_text() for text in axes.texts] == ["constant at 0.00 degree"]
    # The synthetic pitch varies by about 2 degrees: its own range, no note.
    bottom, top = pitch.get_ylim()
    assert top - bottom > 1.0 and not pitch.texts


def test_a_varying_png_panel_keeps_its_range(synthetic_results):
    dataset = synthetic_results
    dataset["share_depth"].values[:] = 0.8 + 0.05 * np.sin(dataset["distance"].values)
    share, _ = drawn_axes(plots.plot_trench_depth(dataset))
    top, bottom = share.get_ylim()  # the depth axis points down
    values = dataset["share_depth"].values
    assert bottom <= values.min() and top >= values.max()
    assert bottom - top < 2.0 * np.ptp(values)  # autoscaled to the data, not widened
    assert not share.texts


def test_large_forces_have_plain_kilonewton_ticks(synthetic_results):
    dataset = synthetic_results
    dataset["tow_force"].values[:] = 1151.2e3 + 1e-6 * NOISE[: dataset.sizes["time"]]
    dataset["tow_force_vessel"].values[:] = dataset["tow_force"].values
    figure = plots.plot_tow_force(dataset)
    (axes,) = drawn_axes(figure)
    assert_plain_ticks(axes)
    assert [text.get_text() for text in axes.texts] == ["constant at 1151 kN"]
    secondary = list(axes.child_axes)
    assert secondary and all(child.yaxis.get_offset_text().get_text() == "" for child in secondary)


def test_study_axes_keep_named_categories_and_get_plain_ticks():
    figure, (axes,) = study_plots.new_figure("towline study")
    axes.plot([0.0, 1.0], [0.35 + 1e-12, 0.35], "o")
    axes.set_xticks([0.0, 1.0], ["elastic", "dynamic"])
    study_plots.finish_axes(axes, "towline model", "pitch range [degree]")
    figure.canvas.draw()
    assert [label.get_text() for label in axes.get_xticklabels()] == ["elastic", "dynamic"]
    assert axes.yaxis.get_offset_text().get_text() == ""
    assert [text.get_text() for text in axes.texts] == ["constant at 0.35 degree"]


def plotly_panels(dataset, identifier):
    """(y axis, annotations) of each panel of one report figure."""
    (plot,) = [plot for plot in run_plots(dataset, None, None) if plot.identifier == identifier]
    layout = plot.figure.layout
    names = sorted(name for name in layout if name.startswith("yaxis"))
    return plot.figure, [layout[name] for name in names]


def test_report_axes_use_powers_of_ten_not_si_prefixes(synthetic_results):
    for plot in run_plots(steady(synthetic_results), None, None):
        template = plot.figure.layout.template.layout
        assert template.yaxis.exponentformat == "power", plot.identifier
        assert template.xaxis.exponentformat == "power", plot.identifier


def test_steady_report_panels_get_the_floor_and_a_note(synthetic_results):
    dataset = steady(synthetic_results)
    figure, (depth,) = plotly_panels(dataset, "share-depth")
    assert at_least(depth.range[1] - depth.range[0], 1e-3)
    assert [note.text for note in figure.layout.annotations] == ["constant at 0.800 m"]
    figure, axes = plotly_panels(dataset, "trench-profile")
    # the seabed is 0.8 m above the floor: the panel varies, and keeps plotly's range
    assert axes[0].range is None and not figure.layout.annotations


def test_a_varying_report_panel_is_left_to_autoscale(synthetic_results):
    dataset = synthetic_results
    dataset["share_depth"].values[:] = 0.8 + 0.05 * np.sin(dataset["distance"].values)
    figure, (depth,) = plotly_panels(dataset, "share-depth")
    assert depth.range is None and not figure.layout.annotations


def test_a_stacked_report_panel_spans_from_zero(synthetic_results):
    dataset = synthetic_results
    count = dataset.sizes["time"]
    for name, share in (("soil_force_friction", 0.3), ("soil_force_static", 0.7)):
        dataset[name].values[:] = share * 1151.2e3 + 1e-6 * NOISE[:count]
    dataset["soil_force_rate"].values[:] = 0.0
    dataset["tow_force"].values[:] = 1151.2e3 + 1e-6 * NOISE[:count]
    figure, (tow,) = plotly_panels(dataset, "tow-force")
    # constant lines, but the stack is filled from zero: not a 1 kN window at 1151 kN
    assert tow.range is None and not figure.layout.annotations
