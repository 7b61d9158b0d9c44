"""Interactive plots of a run's time histories, each against time or distance.

Every figure is a column of panels sharing one horizontal axis. Its channels are thinned
together (:func:`ploughsim.report.decimate.envelope_indices`), so the report can swap the
horizontal axis of every figure between time and distance travelled with one switch and
one pair of arrays per figure. Axis labels come from each variable's ``long_name`` and
``units``; forces are shown in kN. Channels missing from the results (older files, a run
without a controller) are left out; a figure with none is not drawn. A panel whose
channels are constant to within rounding is drawn over a minimum span and says so
(:func:`ploughsim.report.figures.constant_axis`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import plotly.graph_objects as go
import xarray as xr
from plotly.subplots import make_subplots

from ploughsim.output.axis_span import label_unit
from ploughsim.report.decimate import PLOT_SAMPLES, envelope_indices
from ploughsim.report.figures import (
    PORT_COLOUR,
    STARBOARD_COLOUR,
    TEMPLATE,
    compact,
    constant_axis,
    rounded_list,
)
from ploughsim.report.labels import axis_label, display_unit, variable_unit
from ploughsim.report.plan_plot import plan_view_figure

SIDE_COLOURS = {"port": PORT_COLOUR, "starboard": STARBOARD_COLOUR}
PANEL_HEIGHT = 280
#: Colour of a set value or a limit drawn with a history (target depth, bollard pull).
LIMIT_COLOUR = "#cb4335"


@dataclass
class Trace:
    """One line of a panel: values in display units, name, style."""

    name: str
    values: np.ndarray
    stack: str | None = None
    colour: str | None = None
    dash: str | None = None


@dataclass
class Panel:
    """One panel: its vertical axis label and traces."""

    label: str
    traces: list[Trace] = field(default_factory=list)


@dataclass
class HistoryPlot:
    """A figure of time histories; those with ``axes`` follow the time/distance switch."""

    identifier: str
    title: str
    figure: go.Figure
    axes: dict[str, dict] | None
    description: str = ""


def _values(dataset: xr.Dataset, name: str, **selection) -> np.ndarray:
    variable = dataset[name].sel(selection) if selection else dataset[name]
    _, factor = variable_unit(dataset[name])
    return np.asarray(variable.values, float) * factor


def _side_traces(dataset: xr.Dataset, name: str, dim: str, prefix: str = "") -> list[Trace]:
    return [
        Trace(
            f"{prefix}{side}", _values(dataset, name, **{dim: side}), colour=SIDE_COLOURS.get(side)
        )
        for side in dataset[dim].values
    ]


def _constant(name: str, value: float, count: int, colour: str = "#555") -> Trace:
    return Trace(name, np.full(count, value), colour=colour, dash="dash")


def tow_force_panels(dataset: xr.Dataset, bollard_pull: float | None) -> list[Panel]:
    """Tow force at the bridle over the stack of its soil terms; wedge terms below."""
    count = dataset["time"].size
    top = Panel(axis_label(dataset["tow_force"], "tow force and its terms"))
    for name in ("soil_force_friction", "soil_force_static", "soil_force_rate"):
        if name in dataset:
            label = str(dataset[name].attrs.get("long_name", name))
            top.traces.append(Trace(label, _values(dataset, name), stack="soil terms"))
    top.traces.append(
        Trace("tow force at the bridle", _values(dataset, "tow_force"), colour="#111")
    )
    if bollard_pull is not None:
        unit_factor = display_unit("N")[1]
        top.traces.append(
            _constant("bollard pull", bollard_pull * unit_factor, count, LIMIT_COLOUR)
        )
    panels = [top]
    if "share_force_terms" in dataset:
        terms = Panel(axis_label(dataset["share_force_terms"], "share force terms"))
        for term in dataset["share_term"].values:
            terms.traces.append(
                Trace(
                    str(term), _values(dataset, "share_force_terms", share_term=term), stack="share"
                )
            )
        panels.append(terms)
    return panels


def towline_panels(dataset: xr.Dataset) -> list[Panel]:
    """Towline tension and angle at both ends; length, layback and touchdown; vessel speed.

    Results written before the line and vessel outputs existed lack some of these; the
    panels show what the file has.
    """
    tension = Panel(axis_label(dataset["tow_force"], "towline tension"))
    tension.traces.append(Trace("at the bridle", _values(dataset, "tow_force"), colour="#111"))
    if "tow_force_vessel" in dataset:
        tension.traces.append(Trace("at the vessel", _values(dataset, "tow_force_vessel")))
    if "vessel_pull" in dataset:
        tension.traces.append(
            Trace("horizontal pull on the vessel", _values(dataset, "vessel_pull"), dash="dot")
        )
    panels = [tension]
    for axis, variables in (
        (
            "angle above horizontal",
            (
                ("tow_angle", "towline angle at the bridle"),
                ("tow_angle_vessel", "towline angle at the vessel"),
            ),
        ),
        (
            "towline length, layback",
            (
                ("towline_length", "unstretched length (winch)"),
                ("towline_layback", "layback"),
                ("towline_touchdown_distance", "touchdown distance from the bridle"),
            ),
        ),
        ("vessel speed", (("vessel_speed", "vessel tow point speed"),)),
    ):
        present = [(name, label) for name, label in variables if name in dataset]
        if present:
            panels.append(
                Panel(
                    axis_label(dataset[present[0][0]], axis),
                    [Trace(label, _values(dataset, name)) for name, label in present],
                )
            )
    return panels


def depth_panels(dataset: xr.Dataset, target_depth: float | None) -> list[Panel]:
    """Share depth below the local seabed, with the controller's estimate and the target
    (the recorded ``target_depth``; ``target_depth`` for results without it)."""
    panel = Panel(axis_label(dataset["share_depth"], "share depth"))
    panel.traces.append(Trace("share depth", _values(dataset, "share_depth"), colour="#111"))
    if "estimated_share_depth" in dataset:
        panel.traces.append(
            Trace(
                "estimated by the depth controller",
                _values(dataset, "estimated_share_depth"),
                dash="dot",
            )
        )
    if "target_depth" in dataset:
        target = _values(dataset, "target_depth")
        panel.traces.append(Trace("target depth", target, colour=LIMIT_COLOUR, dash="dash"))
    elif target_depth is not None:
        panel.traces.append(
            _constant("target depth", target_depth, dataset["time"].size, LIMIT_COLOUR)
        )
    return [panel]


def attitude_panels(dataset: xr.Dataset) -> list[Panel]:
    """Pitch, roll and yaw of the body."""
    panel = Panel(axis_label(dataset["pitch"], "attitude"))
    for name in ("pitch", "roll", "yaw"):
        if name in dataset:
            panel.traces.append(Trace(name, _values(dataset, name)))
    return [panel]


def skid_panels(dataset: xr.Dataset) -> list[Panel]:
    """Seabed normal, friction and sideways forces on each skid shoe."""
    panels = []
    for name, text in (
        ("skid_normal_force", "skid normal force"),
        ("skid_friction_force", "skid friction force"),
        ("skid_lateral_force", "skid sideways force"),
    ):
        if name in dataset:
            panels.append(
                Panel(
                    axis_label(dataset[name], text),
                    _side_traces(dataset, name, "skid", f"{text}, "),
                )
            )
    return panels


def joint_panels(dataset: xr.Dataset) -> list[Panel]:
    """Skid-arm hinge force components (body frame) and magnitude, one panel per arm."""
    if "skid_arm_joint_force" not in dataset:
        return []
    joint = dataset["skid_arm_joint_force"]
    _, factor = variable_unit(joint)
    panels = []
    for skid in joint["skid"].values:
        components = np.asarray(joint.sel(skid=skid).values, float) * factor
        panel = Panel(axis_label(joint, f"{skid} arm hinge force"))
        for index, component in enumerate(joint["component"].values):
            panel.traces.append(Trace(f"{skid} {component}", components[:, index]))
        panel.traces.append(
            Trace(
                f"{skid} magnitude",
                np.sqrt((components**2).sum(axis=1)),
                colour=SIDE_COLOURS.get(str(skid)),
                dash="dot",
            )
        )
        panels.append(panel)
    return panels


def cylinder_panels(dataset: xr.Dataset) -> list[Panel]:
    """Depth- and steering-cylinder thrusts, depth-cylinder lengths and their command."""
    panels = []
    forces = Panel(axis_label(dataset["depth_cylinder_force"], "cylinder thrust"))
    forces.traces += _side_traces(dataset, "depth_cylinder_force", "skid", "depth cylinder, ")
    if "steering_cylinder_force" in dataset:
        for trace in _side_traces(
            dataset, "steering_cylinder_force", "steering_cylinder", "steering cylinder, "
        ):
            trace.dash = "dash"
            forces.traces.append(trace)
    panels.append(forces)
    if "depth_cylinder_length" in dataset:
        lengths = Panel(axis_label(dataset["depth_cylinder_length"], "depth-cylinder length"))
        lengths.traces += _side_traces(dataset, "depth_cylinder_length", "skid", "length, ")
        if "depth_cylinder_command" in dataset:
            lengths.traces.append(
                Trace(
                    "commanded length",
                    _values(dataset, "depth_cylinder_command"),
                    colour="#555",
                    dash="dot",
                )
            )
        panels.append(lengths)
    return panels


def steering_panels(dataset: xr.Dataset) -> list[Panel]:
    """Steering-frame angle and its command."""
    if "steering_angle" not in dataset:
        return []
    panel = Panel(axis_label(dataset["steering_angle"], "steering angle"))
    panel.traces.append(Trace("steering angle", _values(dataset, "steering_angle"), colour="#111"))
    if "steering_angle_command" in dataset:
        panel.traces.append(
            Trace("command", _values(dataset, "steering_angle_command"), dash="dot")
        )
    return [panel]


def drawn_values(panel: Panel) -> list[np.ndarray]:
    """What the panel's y axis shows: each line, stacked areas as their running totals.

    A stack is filled down to zero, so zero is part of what it draws.
    """
    drawn = []
    totals: dict[str, np.ndarray] = {}
    for trace in panel.traces:
        if trace.stack is None:
            drawn.append(trace.values)
            continue
        total = totals.get(trace.stack, np.zeros_like(trace.values, dtype=float))
        totals[trace.stack] = total + np.nan_to_num(trace.values)
        drawn += [totals[trace.stack], np.zeros(1)]
    return drawn


def history_figure(dataset: xr.Dataset, panels: list[Panel]) -> tuple[go.Figure, dict[str, dict]]:
    """The figure of ``panels`` against time, and both horizontal axes for the switch.

    Returns
    -------
    figure
        Panels stacked, sharing the time axis.
    axes
        ``{"time": {"label", "values"}, "distance": {...}, "names", "bottom"}``: the
        thinned samples of each horizontal axis (the same for every trace of the
        figure), the layout names of the figure's x axes and of the bottom one.
    """
    traces = [trace for panel in panels for trace in panel.traces]
    indices = envelope_indices([trace.values for trace in traces], PLOT_SAMPLES)
    time = dataset["time"].values[indices]
    figure = make_subplots(rows=len(panels), cols=1, shared_xaxes=True, vertical_spacing=0.06)
    for row, panel in enumerate(panels, start=1):
        for trace in panel.traces:
            figure.add_trace(
                go.Scatter(
                    x=compact(time),
                    y=compact(trace.values[indices]),
                    name=trace.name,
                    mode="lines",
                    stackgroup=trace.stack,
                    line={"color": trace.colour, "dash": trace.dash, "width": 1.5},
                    # stacked areas are read through their top edges; a legend per panel
                    legendgroup=f"panel{row}",
                ),
                row=row,
                col=1,
            )
        figure.update_yaxes(title_text=panel.label, row=row, col=1)
        constant_axis(figure, drawn_values(panel), label_unit(panel.label), row)
    time_label = axis_label(dataset["time"], "time")
    figure.update_xaxes(title_text=time_label, row=len(panels), col=1)
    figure.update_layout(template=TEMPLATE, height=PANEL_HEIGHT * len(panels) + 90)
    # make_subplots names the axes xaxis, xaxis2, ...; the bottom one carries the title.
    names = ["xaxis", *(f"xaxis{row}" for row in range(2, len(panels) + 1))]
    axes = {
        "names": names,
        "bottom": names[-1],
        "time": {"label": time_label, "values": rounded_list(time, 7)},
    }
    if "distance" in dataset.coords:
        axes["distance"] = {
            "label": axis_label(dataset["distance"], "distance towed"),
            "values": rounded_list(dataset["distance"].values[indices], 7),
        }
    return figure, axes


def trench_profile_figure(dataset: xr.Dataset) -> go.Figure | None:
    """The cut trench floor under the seabed profile, with the share tip's path."""
    if "trench_floor_elevation" not in dataset or dataset["trench_floor_elevation"].size < 2:
        return None
    floor = np.asarray(dataset["trench_floor_elevation"].values, float)
    along = np.asarray(dataset["trench_distance"].values, float)
    lines = [("trench floor (cut)", floor, "#7d3c98")]
    if "trench_depth" in dataset:
        seabed = floor + np.asarray(dataset["trench_depth"].values, float)
        lines.insert(0, ("seabed", seabed, "#b7950b"))
    indices = envelope_indices([values for _, values, _ in lines], PLOT_SAMPLES)
    figure = go.Figure()
    for name, values, colour in lines:
        figure.add_trace(
            go.Scatter(
                x=compact(along[indices]),
                y=compact(values[indices]),
                name=name,
                mode="lines",
                line={"color": colour, "width": 2},
            )
        )
    if "position" in dataset and "distance" in dataset.coords:
        tip = np.asarray(dataset["position"].sel(component="z").values, float)
        tip_indices = envelope_indices([tip], PLOT_SAMPLES)
        figure.add_trace(
            go.Scatter(
                x=compact(dataset["distance"].values[tip_indices]),
                y=compact(tip[tip_indices]),
                name="share tip",
                mode="lines",
                line={"color": "#111", "dash": "dot", "width": 1},
            )
        )
    elevation_label = axis_label(dataset["trench_floor_elevation"], "elevation")
    figure.update_layout(
        template=TEMPLATE,
        height=360,
        xaxis_title=axis_label(dataset["trench_distance"], "distance along the trench"),
        yaxis_title=elevation_label,
    )
    constant_axis(figure, [trace.y for trace in figure.data], label_unit(elevation_label))
    return figure


def run_plots(
    dataset: xr.Dataset, bollard_pull: float | None, target_depth: float | None
) -> list[HistoryPlot]:
    """All time-history figures of a run, in the order of the report."""
    groups = [
        (
            "tow-force",
            "Tow force and its terms",
            tow_force_panels(dataset, bollard_pull),
            "Soil terms stacked (friction from skids and heel, static and rate share terms); "
            "the line is the towline tension at the bridle.",
        ),
        ("towline", "Towline and vessel", towline_panels(dataset), ""),
        ("share-depth", "Share depth", depth_panels(dataset, target_depth), ""),
        (
            "attitude",
            "Attitude",
            attitude_panels(dataset),
            "Pitch nose up, roll port side up, yaw to port positive.",
        ),
        ("skid-forces", "Skid forces", skid_panels(dataset), ""),
        (
            "joint-forces",
            "Skid-arm joint forces",
            joint_panels(dataset),
            "Force of each arm on the steering frame at its hinge, body frame "
            "(x forward, y to port, z up).",
        ),
        (
            "cylinders",
            "Cylinder forces and lengths",
            cylinder_panels(dataset),
            "Thrust positive in compression.",
        ),
        ("steering", "Steering angle", steering_panels(dataset), "Port positive."),
    ]
    plots = []
    for identifier, title, panels, description in groups:
        panels = [panel for panel in panels if panel.traces]
        if not panels:
            continue
        figure, axes = history_figure(dataset, panels)
        plots.append(HistoryPlot(identifier, title, figure, axes, description))
    trench = trench_profile_figure(dataset)
    if trench is not None:
        plots.insert(
            3,
            HistoryPlot(
                "trench-profile",
                "Cut trench under the seabed",
                trench,
                None,
                "Against distance along the trench from the start; elevations in the world frame.",
            ),
        )
    plan = plan_view_figure(dataset)
    if plan is not None:
        plots.insert(
            4 if trench is not None else 3,
            HistoryPlot(
                "plan-view",
                "Plan view: plough, route and vessel",
                plan,
                None,
                "The share tip's track against the route it should follow and the vessel's "
                "tow point, to scale; below, each track's offset from the route.",
            ),
        )
    return plots
