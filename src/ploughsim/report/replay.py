"""The 3-D replay: the plough moving over the seabed with its towline, frame by frame.

The figure (a plotly 3-D scene and a gauge of the tow force) is complete for the first
frame; the report's script moves it. Rather than plotly animation frames, which would
repeat every vertex of every solid in every frame, the replay carries each solid once in
its body's frame and one pose per body per frame, and the script places the solids
(about 200 frames of 4 poses instead of 200 copies of the meshes). The same kinematics as
the model (:func:`ploughsim.model.geometry.configuration`) give the poses from the
recorded share tip position, attitude, steering angle and depth-cylinder lengths; the arm
angle is found from its cylinder's length on the branch around the pose for the target
depth.

The scene shows a window of the seabed around the plough, long enough for several plough
lengths: a short run fits one window, a long one pages through windows that overlap by
half, so the plough is seen to move over the bed rather than the bed under the plough.
The towline is the dynamic line's nodes when recorded (``towline_node_position``), else a
straight line from the bridle to ``vessel_position`` when that is recorded, else it is not
drawn; its colour and the gauge give the tow force.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import plotly.graph_objects as go
import xarray as xr

from ploughsim.build.geometry import build_mechanism_geometry
from ploughsim.model.geometry import (
    Configuration,
    MechanismGeometry,
    configuration,
    depth_cylinder_length,
)
from ploughsim.model.rotations import rotation_y
from ploughsim.report.decimate import PLOT_SAMPLES, REPLAY_FRAMES, envelope_indices, uniform_indices
from ploughsim.report.figures import TEMPLATE, rounded_list
from ploughsim.report.loading import DeckRecord
from ploughsim.report.solids import ARMS, BODY, FRAME, Solid, plough_solids
from ploughsim.report.summary import target_depth

#: Seabed grid of one window: samples along and across the track. A long run pages
#: through up to 200 windows, so the grid is what keeps the replay's share of an hour's
#: report near half a megabyte.
SURFACE_SAMPLES = (48, 12)
#: Digits kept for seabed heights (mm for heights within tens of metres of the datum).
SURFACE_DIGITS = 5
#: A window is this many plough lengths long (and at least WINDOW_MINIMUM metres).
WINDOW_LENGTHS = 3.0
WINDOW_MINIMUM = 10.0
#: Tow force colour scale, low to high (also used by the script).
FORCE_COLOURS = ("#2e86c1", "#f4d03f", "#c0392b")
#: Digits kept for positions and rotation entries (mm over km).
DIGITS = 7


@dataclass(frozen=True)
class Replay:
    """The replay's scene and gauge figures and the per-frame data for the script."""

    scene: go.Figure
    gauge: go.Figure
    payload: dict[str, Any]


def _arm_angles(
    geometry: MechanismGeometry, target: float, lengths: np.ndarray, side: int
) -> np.ndarray:
    """Arm angles [rad] giving the recorded depth-cylinder lengths of one side."""
    angles = np.linspace(-1.2, 1.2, 2401)
    table = np.array([depth_cylinder_length(geometry, side, a) for a in angles])
    # The pose for the target depth on a level bed picks the branch (the shoe below the
    # hinge); the length is monotonic along the arm's swing only on one side of its
    # extreme, so the table is cut where the slope changes sign.
    shoe = geometry.shoe_centres[side]
    hinge_height = geometry.pivot[2] + geometry.hinges[side][2]
    heights = np.array([hinge_height + (rotation_y(a) @ shoe)[2] for a in angles])
    drops = np.array([(rotation_y(a) @ shoe)[2] for a in angles])
    misfit = np.where(drops < 0.0, np.abs(heights + target), np.inf)
    start = int(np.argmin(misfit))
    slope = np.sign(np.diff(table))
    reference = slope[min(start, slope.size - 1)]
    low, high = start, start
    while low > 0 and slope[low - 1] == reference:
        low -= 1
    while high < slope.size and slope[high] == reference:
        high += 1
    branch_lengths, branch_angles = table[low : high + 1], angles[low : high + 1]
    order = np.argsort(branch_lengths)
    return np.interp(lengths, branch_lengths[order], branch_angles[order])


def _configurations(dataset: xr.Dataset, target, geometry, frames) -> list[Configuration]:
    position = np.asarray(dataset["position"].values, float)[frames]
    attitude = [
        np.radians(np.asarray(dataset[name].values, float)[frames])
        if name in dataset
        else np.zeros(len(frames))
        for name in ("roll", "pitch", "yaw", "steering_angle")
    ]
    if "depth_cylinder_length" in dataset:
        lengths = np.asarray(dataset["depth_cylinder_length"].values, float)[frames]
        arms = [_arm_angles(geometry, target, lengths[:, side], side) for side in range(2)]
    else:
        level = np.full(len(frames), depth_cylinder_length(geometry, 0, 0.0))
        arms = [_arm_angles(geometry, target, level, side) for side in range(2)]
    coordinates = np.column_stack([position, *attitude, *arms])
    return [configuration(geometry, q) for q in coordinates]


def _pose_of(config: Configuration, body: str):
    if body == BODY:
        return config.body
    if body == FRAME:
        return config.frame
    return config.arms[ARMS.index(body)]


def _world(solid: Solid, config: Configuration) -> np.ndarray:
    return _pose_of(config, solid.body).point(solid.vertices)


def _towlines(dataset: xr.Dataset, geometry, frames, configs) -> list[np.ndarray] | None:
    """The towline's points per frame, or None if the results carry no line end."""
    if "towline_node_position" in dataset:
        nodes = np.asarray(
            dataset["towline_node_position"].transpose("time", ..., "component").values, float
        )
        return [nodes[frame] for frame in frames]
    if "vessel_position" in dataset:
        vessel = np.asarray(dataset["vessel_position"].transpose("time", "component").values, float)
        return [
            np.array([config.body.point(geometry.tow_point), vessel[frame]])
            for frame, config in zip(frames, configs, strict=True)
        ]
    return None


def _seabed_height(dataset: xr.Dataset, deck):
    """``height(x, y)`` on arrays: the deck's seabed, else the recorded profile across."""
    from ploughsim.build.terrain import build_seabed
    from ploughsim.deck.loader import DeckError

    source = str(dataset.attrs.get("deck_source", ""))
    base_directory = Path(source).parent if source else None
    try:
        seabed = build_seabed(deck.seabed, base_directory)
        return lambda x, y: np.asarray(seabed.height(x, y), float), "deck"
    except (DeckError, OSError, ValueError):
        # A bathymetry file that moved: the bed under the route, level across it.
        x0 = float(dataset["position"].values[0, 0])
        along = np.asarray(dataset["trench_distance"].values, float) + x0
        profile = np.asarray(
            dataset["trench_floor_elevation"].values + dataset["trench_depth"].values, float
        )
        return lambda x, y: np.interp(x, along, profile) + 0.0 * np.asarray(y), "profile"


def _pages(
    extents_x: np.ndarray, plough_length: float
) -> tuple[list[tuple[float, float]], np.ndarray]:
    """Windows along x and the window of each frame (module docstring)."""
    rear, front = extents_x[:, 0], extents_x[:, 1]
    margin = 0.15 * plough_length
    length = max(WINDOW_LENGTHS * plough_length, WINDOW_MINIMUM)
    start, end = float(rear.min()) - margin, float(front.max()) + margin
    if end - start <= 2.0 * length:
        return [(start, end)], np.zeros(rear.size, dtype=int)
    step = 0.5 * length  # the plough (shorter than a step) always fits one whole window
    page_of_frame = np.floor((rear - start) / step).astype(int)
    page_of_frame = np.clip(page_of_frame, 0, None)
    used = np.unique(page_of_frame)
    renumber = {page: index for index, page in enumerate(used)}
    windows = [(start + page * step, start + page * step + length) for page in used]
    return windows, np.array([renumber[page] for page in page_of_frame])


def _page_payload(window, frames_in_page, world_points, height, plough_length) -> dict[str, Any]:
    points = np.concatenate([world_points[i] for i in frames_in_page])
    margin = 0.3 * plough_length
    y_low, y_high = float(points[:, 1].min()) - margin, float(points[:, 1].max()) + margin
    x = np.linspace(window[0], window[1], SURFACE_SAMPLES[0])
    y = np.linspace(y_low, y_high, SURFACE_SAMPLES[1])
    grid_x, grid_y = np.meshgrid(x, y)
    z = height(grid_x.ravel(), grid_y.ravel()).reshape(grid_x.shape)
    z_low = min(float(z.min()), float(points[:, 2].min())) - 0.1 * plough_length
    z_high = float(points[:, 2].max()) + 0.2 * plough_length
    spans = np.array([window[1] - window[0], y_high - y_low, z_high - z_low])
    aspect = spans / spans[0] * 2.0  # true proportions, the long axis twice the unit cube
    return {
        "x": rounded_list(x, DIGITS),
        "y": rounded_list(y, DIGITS),
        "z": [rounded_list(row, SURFACE_DIGITS) for row in z],
        "ranges": {
            "x": [window[0], window[1]],
            "y": [y_low, y_high],
            "z": [z_low, z_high],
        },
        "aspect": {"x": float(aspect[0]), "y": float(aspect[1]), "z": float(aspect[2])},
    }


def _pose_list(config: Configuration, body: str) -> list[float]:
    pose = _pose_of(config, body)
    return rounded_list(np.concatenate([pose.position, pose.rotation.ravel()]), DIGITS)


def _line_trace(points: np.ndarray, name: str, colour: str, width: float) -> go.Scatter3d:
    return go.Scatter3d(
        x=points[:, 0],
        y=points[:, 1],
        z=points[:, 2],
        mode="lines",
        name=name,
        line={"color": colour, "width": width},
        hoverinfo="name",
    )


def force_colour(fraction: float) -> str:
    """Colour of the tow force on the scale of :data:`FORCE_COLOURS` (0 low, 1 high)."""
    fraction = min(max(fraction, 0.0), 1.0) * (len(FORCE_COLOURS) - 1)
    index = min(int(fraction), len(FORCE_COLOURS) - 2)
    local = fraction - index
    low = np.array([int(FORCE_COLOURS[index][k : k + 2], 16) for k in (1, 3, 5)])
    high = np.array([int(FORCE_COLOURS[index + 1][k : k + 2], 16) for k in (1, 3, 5)])
    red, green, blue = np.round(low + (high - low) * local).astype(int)
    return f"rgb({red},{green},{blue})"


def build_replay(
    dataset: xr.Dataset, record: DeckRecord, bollard_pull: float | None
) -> Replay | None:
    """The replay of a run, or None when the results carry no usable deck or motion."""
    deck = record.deck
    if deck is None or "position" not in dataset or dataset["time"].size < 2:
        return None
    geometry = build_mechanism_geometry(deck)
    frames = uniform_indices(dataset["time"].size, REPLAY_FRAMES)
    configs = _configurations(dataset, target_depth(dataset, record), geometry, frames)
    solids = plough_solids(deck, geometry)
    world = [np.concatenate([_world(solid, config) for solid in solids]) for config in configs]
    first = world[0]
    plough_length = float(first[:, 0].max() - first[:, 0].min())
    extents = np.array([[points[:, 0].min(), points[:, 0].max()] for points in world])
    windows, page_of_frame = _pages(extents, plough_length)
    height, seabed_source = _seabed_height(dataset, deck)
    pages = [
        _page_payload(window, np.flatnonzero(page_of_frame == index), world, height, plough_length)
        for index, window in enumerate(windows)
    ]

    tow_kilonewtons = np.asarray(dataset["tow_force"].values, float)[frames] * 1e-3
    top = max(float(np.nanmax(dataset["tow_force"].values)) * 1e-3, 1e-9)
    if bollard_pull is not None:
        top = max(top, bollard_pull * 1e-3)
    top *= 1.1

    scene = go.Figure()
    page = pages[0]
    scene.add_trace(
        go.Surface(
            x=page["x"],
            y=page["y"],
            z=page["z"],
            name="seabed",
            showscale=False,
            colorscale=[[0.0, "#8d6e4a"], [0.5, "#c8a86b"], [1.0, "#e8d8a8"]],
            opacity=0.9,
            hoverinfo="skip",
            showlegend=True,
        )
    )
    x_start = float(dataset["position"].values[0, 0])
    trench_x = np.asarray(dataset["trench_distance"].values, float) + x_start
    trench_z = np.asarray(dataset["trench_floor_elevation"].values, float)
    keep = envelope_indices([trench_z], PLOT_SAMPLES)
    tip = np.asarray(dataset["position"].values, float)
    order = np.argsort(tip[:, 0])
    trench_y = np.interp(trench_x[keep], tip[order, 0], tip[order, 1])
    trench_points = np.column_stack([trench_x[keep], trench_y, trench_z[keep]])
    scene.add_trace(_line_trace(trench_points[:1], "trench floor (cut)", "#7d3c98", 5))
    parts = []
    for solid in solids:
        vertices = _world(solid, configs[0])
        parts.append(
            {
                "trace": len(scene.data),
                "body": solid.body,
                "vertices": rounded_list(solid.vertices.ravel(), DIGITS),
            }
        )
        scene.add_trace(
            go.Mesh3d(
                x=vertices[:, 0],
                y=vertices[:, 1],
                z=vertices[:, 2],
                i=solid.faces[:, 0],
                j=solid.faces[:, 1],
                k=solid.faces[:, 2],
                color=solid.colour,
                flatshading=True,
                name=solid.name,
                showlegend=False,
                hoverinfo="name",
                lighting={"ambient": 0.55, "diffuse": 0.8},
            )
        )
    lines = []
    cylinder_points = []
    for config in configs:
        segments = []
        for side in range(2):
            segments.append(config.frame.point(geometry.depth_cylinder_frame_pins[side]))
            segments.append(config.arms[side].point(geometry.depth_cylinder_arm_pins[side]))
            segments.append(np.full(3, np.nan))  # a gap between the two cylinders
        cylinder_points.append(np.array(segments))
    lines.append(
        {
            "trace": len(scene.data),
            "points": [_points_list(p) for p in cylinder_points],
            "force_colour": False,
        }
    )
    scene.add_trace(_line_trace(cylinder_points[0], "depth cylinders", "#1b2631", 7))
    towlines = _towlines(dataset, geometry, frames, configs)
    if towlines is not None:
        lines.append(
            {
                "trace": len(scene.data),
                "points": [_points_list(p) for p in towlines],
                "force_colour": True,
            }
        )
        scene.add_trace(
            _line_trace(
                towlines[0],
                "towline (colour: tow force)",
                force_colour(tow_kilonewtons[0] / top),
                6,
            )
        )
    ranges = page["ranges"]
    scene.update_layout(
        template=TEMPLATE,
        height=560,
        margin={"l": 0, "r": 0, "t": 10, "b": 0},
        hovermode="closest",
        legend={"orientation": "h", "y": 1.0, "x": 0.0},
        uirevision="replay",  # keep the user's camera when the script moves the plough
        scene={
            "xaxis": {"title": {"text": "x [m]"}, "range": ranges["x"], "autorange": False},
            "yaxis": {"title": {"text": "y [m]"}, "range": ranges["y"], "autorange": False},
            "zaxis": {"title": {"text": "z [m]"}, "range": ranges["z"], "autorange": False},
            "aspectmode": "manual",
            "aspectratio": page["aspect"],
            "camera": {
                "eye": {"x": -0.4, "y": -1.9, "z": 0.8},  # from starboard aft: towed to the right
                "center": {"x": 0, "y": 0, "z": -0.1},
            },
        },
    )
    gauge = go.Figure(
        go.Indicator(
            mode="gauge+number",
            value=float(tow_kilonewtons[0]),
            number={"suffix": " kN", "valueformat": ".4g"},
            title={"text": "tow force at the bridle"},
            gauge={
                "axis": {"range": [0.0, top], "exponentformat": "power"},  # "1.5k kN" misreads
                "bar": {"color": "#1f4e9c"},
                "threshold": (
                    {
                        "line": {"color": "#c0392b", "width": 4},
                        "thickness": 0.9,
                        "value": bollard_pull * 1e-3,
                    }
                    if bollard_pull is not None
                    else None
                ),
            },
        )
    )
    gauge.update_layout(template=TEMPLATE, height=260, margin={"l": 30, "r": 30, "t": 60, "b": 10})
    bodies = (BODY, FRAME, *ARMS)
    payload = {
        "time": rounded_list(dataset["time"].values[frames], DIGITS),
        "distance": rounded_list(dataset["distance"].values[frames], DIGITS),
        "tow_force": rounded_list(tow_kilonewtons, 5),
        "force_top": top,
        "force_colours": list(FORCE_COLOURS),
        "parts": parts,
        "poses": {body: [_pose_list(config, body) for config in configs] for body in bodies},
        "lines": lines,
        "trench": {
            "trace": 1,
            "x": rounded_list(trench_points[:, 0], DIGITS),
            "y": rounded_list(trench_points[:, 1], DIGITS),
            "z": rounded_list(trench_points[:, 2], DIGITS),
        },
        "tip_x": rounded_list(tip[frames, 0], DIGITS),
        "surface_trace": 0,
        "pages": pages,
        "frame_page": page_of_frame.tolist(),
        "seabed_source": seabed_source,
        "towline": "none"
        if towlines is None
        else ("nodes" if "towline_node_position" in dataset else "straight"),
    }
    return Replay(scene, gauge, payload)


def _points_list(points: np.ndarray) -> list[list[float | None]]:
    """Points as [x, y, z] lists; a NaN row becomes a gap (null) in the drawn line."""
    return [
        [None, None, None] if not np.all(np.isfinite(point)) else rounded_list(point, DIGITS)
        for point in points
    ]


def describe(replay: Replay) -> str:
    """One sentence on what the replay draws, for the text above it."""
    towline = {
        "nodes": "the towline through its recorded nodes",
        "straight": "the towline as a straight line from the bridle to the vessel",
        "none": "no towline (the results record no vessel position)",
    }[replay.payload["towline"]]
    seabed = (
        "the deck's seabed"
        if replay.payload["seabed_source"] == "deck"
        else "the recorded seabed profile, level across (the deck's bathymetry file was not found)"
    )
    frames = len(replay.payload["time"])
    return f"{frames} frames; {seabed}; {towline}; the cut trench floor up to the share tip."
