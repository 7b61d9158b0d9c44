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

The view follows the plough: each frame's x range starts a plough length behind it and
reaches past the vessel (:func:`view_length`), and the camera, fixed in the view, looks
from low over the plough's starboard quarter along the towline. The seabed is paged in
windows that hold the views of their frames (a long run pages through windows that
overlap), sampled on a grid along the share's path and, behind the share tip, cut into
the trench and its spoil heaps (:mod:`ploughsim.report.trench_section`). The vessel (or
onshore winch) is a box at the recorded tow point (``vessel_position``), headed along its
track. The towline is the dynamic line's nodes when recorded (``towline_node_position``),
else a straight line from the bridle to ``vessel_position`` when that is recorded, else
it is not drawn; its colour and the gauge give the tow force, the gauge against the
bollard pull or the plough's rating (:func:`gauge_scale`).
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
    Pose,
    configuration,
    depth_cylinder_length,
)
from ploughsim.model.rotations import rotation_y, rotation_z
from ploughsim.report.decimate import PLOT_SAMPLES, REPLAY_FRAMES, envelope_indices, uniform_indices
from ploughsim.report.figures import TEMPLATE, rounded_list
from ploughsim.report.loading import DeckRecord
from ploughsim.report.solids import ARMS, BODY, FRAME, VESSEL, Solid, plough_solids, vessel_solid
from ploughsim.report.summary import target_depth
from ploughsim.report.trench_section import section_height, section_offsets

#: Seabed grid of one window: samples along and across the track. A long run pages
#: through up to 200 windows, so the grid is what keeps the replay's share of an hour's
#: report near half a megabyte.
SURFACE_SAMPLES = (48, 12)
#: Digits kept for seabed heights (mm for heights within tens of metres of the datum).
SURFACE_DIGITS = 5
#: A window is this many plough lengths long (and at least WINDOW_MINIMUM metres).
WINDOW_LENGTHS = 3.0
WINDOW_MINIMUM = 10.0
#: The view starts this many plough lengths behind the plough's rear, to show the trench.
VIEW_BEHIND = 1.0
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


def _pose_of(config: Configuration, body: str, vessel: Pose | None = None):
    if body == VESSEL:
        return vessel
    if body == BODY:
        return config.body
    if body == FRAME:
        return config.frame
    return config.arms[ARMS.index(body)]


def _world(solid: Solid, config: Configuration, vessel: Pose | None = None) -> np.ndarray:
    return _pose_of(config, solid.body, vessel).point(solid.vertices)


def _vessel_poses(dataset: xr.Dataset, geometry, frames, configs) -> list[Pose] | None:
    """The vessel's pose per frame: at its recorded tow point, along its track.

    The heading is that of the recorded track (its time derivative); where the vessel
    stands still (a winch, a vessel at its bollard pull) it is the towline's direction
    from the bridle, which is where a tow point that does not move pulls from.
    """
    if "vessel_position" not in dataset:
        return None
    track = np.asarray(dataset["vessel_position"].transpose("time", "component").values, float)
    if not np.all(np.isfinite(track[frames])):
        return None
    velocity = np.gradient(track[:, :2], axis=0) if track.shape[0] > 1 else np.zeros((1, 2))
    poses = []
    for frame, config in zip(frames, configs, strict=True):
        direction = velocity[frame]
        if not np.hypot(*direction) > 1e-9:
            direction = (track[frame] - config.body.point(geometry.tow_point))[:2]
        heading = float(np.arctan2(direction[1], direction[0]))
        poses.append(Pose(track[frame].copy(), rotation_z(heading)))
    return poses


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


def view_length(plough_length: float, lead: float) -> float:
    """Length along x of the view that follows the plough [m].

    :data:`WINDOW_LENGTHS` plough lengths (at least :data:`WINDOW_MINIMUM`) plus the
    ``lead`` of the vessel: how far its front runs ahead of the plough's front.
    """
    return max(WINDOW_LENGTHS * plough_length, WINDOW_MINIMUM) + max(lead, 0.0)


def _pages(
    extents_x: np.ndarray, plough_length: float, lead: float = 0.0
) -> tuple[list[tuple[float, float]], np.ndarray]:
    """Windows of seabed along x and the window of each frame (module docstring).

    A window holds the view of every frame of its page: the view starts a margin behind
    the plough's rear and is :func:`view_length` long, so it reaches the vessel.
    """
    rear = extents_x[:, 0]
    margin = VIEW_BEHIND * plough_length
    base = max(WINDOW_LENGTHS * plough_length, WINDOW_MINIMUM)
    view = view_length(plough_length, lead)
    start, end = float(rear.min()) - margin, float(rear.max()) - margin + view
    if float(rear.max() - rear.min()) <= base:
        return [(start, end)], np.zeros(rear.size, dtype=int)
    step = 0.5 * base  # the plough (shorter than a step) always fits one whole window
    page_of_frame = np.floor((rear - margin - start) / step).astype(int)
    page_of_frame = np.clip(page_of_frame, 0, None)
    used = np.unique(page_of_frame)
    renumber = {page: index for index, page in enumerate(used)}
    windows = [(start + page * step, start + (page + 1) * step + view) for page in used]
    return windows, np.array([renumber[page] for page in page_of_frame])


@dataclass(frozen=True)
class TrenchCut:
    """What the seabed surface needs of the cut trench (:mod:`.trench_section`).

    ``centre(x)`` is the share's path across (y at x) [m], ``depth(x)`` the recorded cut
    depth at x (0 where nothing was cut) [m], ``floor_width`` the share's width [m].
    """

    centre: Any
    depth: Any
    floor_width: float
    deepest: float


def _trench_cut(dataset: xr.Dataset, deck, trench_x: np.ndarray, path: np.ndarray) -> TrenchCut:
    """The cut of the run: the share's path (``path``: tip positions sorted by x) and the
    recorded trench depth at the trench stations' x."""
    depth = np.nan_to_num(np.asarray(dataset["trench_depth"].values, float), nan=0.0)
    depth = np.maximum(depth, 0.0)
    return TrenchCut(
        centre=lambda x: np.interp(x, path[:, 0], path[:, 1]),
        depth=lambda x: np.interp(x, trench_x, depth, left=0.0, right=0.0),
        floor_width=float(deck.plough.share.width),
        deepest=float(depth.max()) if depth.size else 0.0,
    )


def _page_payload(
    window, frames_in_page, world_points, height, plough_length, view: float, cut: TrenchCut
) -> dict[str, Any]:
    """The seabed of one window: uncut heights and the cut on a grid along the track.

    The grid's columns are stations along x, its rows offsets across the share's path
    (:func:`~ploughsim.report.trench_section.section_offsets`), so that the trench and
    its heaps are resolved wherever the path runs; the script adds ``cut_mm`` (in mm) to
    ``z`` in the columns the share tip has passed.
    """
    points = np.concatenate([world_points[i] for i in frames_in_page])
    margin = 0.3 * plough_length
    y_low, y_high = float(points[:, 1].min()) - margin, float(points[:, 1].max()) + margin
    x = np.linspace(window[0], window[1], SURFACE_SAMPLES[0])
    centre = np.asarray(cut.centre(x), float)
    half_width = float(max(np.max(y_high - centre), np.max(centre - y_low)))
    offsets = section_offsets(cut.floor_width, cut.deepest, half_width)
    grid_x = np.broadcast_to(x, (offsets.size, x.size))
    grid_y = centre[None, :] + offsets[:, None]
    z = height(grid_x.ravel(), grid_y.ravel()).reshape(grid_x.shape)
    lowered = section_height(offsets[:, None], np.asarray(cut.depth(x), float)[None, :],
                             cut.floor_width)  # fmt: skip
    z_low = min(float(z.min()), float(points[:, 2].min())) - 0.1 * plough_length
    z_high = float(points[:, 2].max()) + 0.2 * plough_length
    spans = np.array([view, y_high - y_low, z_high - z_low])  # x: the view that follows
    aspect = spans / spans[0] * 2.0  # true proportions, the long axis twice the unit cube
    return {
        "x": rounded_list(x, DIGITS),
        "centre": rounded_list(centre, DIGITS),
        "offsets": rounded_list(offsets, DIGITS),
        "z": [rounded_list(row, SURFACE_DIGITS) for row in z],
        # whole millimetres: the cut is drawn, not measured, and an hour's report keeps
        # 200 pages of it
        "cut_mm": [[int(value) for value in np.round(row * 1e3)] for row in lowered],
        "ranges": {
            "x": [window[0], window[1]],
            "y": [y_low, y_high],
            "z": [z_low, z_high],
        },
        "aspect": {"x": float(aspect[0]), "y": float(aspect[1]), "z": float(aspect[2])},
    }


def surface_grid(page: dict[str, Any], tip_x: float) -> tuple[np.ndarray, ...]:
    """(x, y, z) 2-D arrays of a page's seabed with the trench cut up to ``tip_x``.

    The same sum as the script's (``z + cut`` behind the tip), for the first frame.
    """
    x = np.asarray(page["x"], float)
    offsets = np.asarray(page["offsets"], float)
    grid_x = np.broadcast_to(x, (offsets.size, x.size))
    grid_y = np.asarray(page["centre"], float)[None, :] + offsets[:, None]
    cut = 1e-3 * np.asarray(page["cut_mm"], float)
    z = np.asarray(page["z"], float) + np.where(x < tip_x, cut, 0.0)
    return grid_x, grid_y, z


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


@dataclass(frozen=True)
class GaugeScale:
    """Full scale of the tow-force gauge [N] and what it is."""

    value: float
    source: str


def gauge_scale(dataset: xr.Dataset, deck, bollard_pull: float | None) -> GaugeScale:
    """The gauge's full scale: the vessel's bollard pull, else the plough's rating.

    The tow force is read against what limits it: the vessel's ``bollard_pull`` (it
    cannot pull harder), else the plough's ``rated_tow_force`` (its structure is built
    for no more). Without either, the run's own peak tow force, which always looks
    nearly full, and the gauge says so.
    """
    if bollard_pull is not None and bollard_pull > 0.0:
        return GaugeScale(float(bollard_pull), "bollard pull")
    rated = getattr(deck.plough, "rated_tow_force", None)
    if rated is not None and rated > 0.0:
        return GaugeScale(float(rated), "rated tow force")
    peak = float(np.nanmax(dataset["tow_force"].values)) if dataset["tow_force"].size else 0.0
    return GaugeScale(max(peak, 1.0), "peak of the run")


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
    vessels = _vessel_poses(dataset, geometry, frames, configs)
    lead = 0.0
    if vessels is not None:
        solids.append(vessel_solid(deck))
        hull = [vessel.point(solids[-1].vertices) for vessel in vessels]
        lead = max(
            float(points[:, 0].max()) - extent[1]
            for points, extent in zip(hull, extents, strict=True)
        )
        world = [np.concatenate([points, ship]) for points, ship in zip(world, hull, strict=True)]
    windows, page_of_frame = _pages(extents, plough_length, lead)
    height, seabed_source = _seabed_height(dataset, deck)
    margin = VIEW_BEHIND * plough_length
    view = view_length(plough_length, lead) + margin
    view_start = extents[:, 0] - margin
    x_start = float(dataset["position"].values[0, 0])
    trench_x = np.asarray(dataset["trench_distance"].values, float) + x_start
    tip = np.asarray(dataset["position"].values, float)
    order = np.argsort(tip[:, 0])
    cut = _trench_cut(dataset, deck, trench_x, tip[order])
    pages = [
        _page_payload(
            window,
            np.flatnonzero(page_of_frame == index),
            world,
            height,
            plough_length,
            view,
            cut,
        )  # fmt: skip
        for index, window in enumerate(windows)
    ]

    tow_kilonewtons = np.asarray(dataset["tow_force"].values, float)[frames] * 1e-3
    scale = gauge_scale(dataset, deck, bollard_pull)
    top = scale.value * 1e-3

    scene = go.Figure()
    page = pages[0]
    surface_x, surface_y, surface_z = surface_grid(page, float(tip[frames[0], 0]))
    scene.add_trace(
        go.Surface(
            x=surface_x,
            y=surface_y,
            z=surface_z,
            name="seabed",
            showscale=False,
            colorscale=[[0.0, "#8d6e4a"], [0.5, "#c8a86b"], [1.0, "#e8d8a8"]],
            opacity=0.9,
            hoverinfo="skip",
            showlegend=True,
        )
    )
    trench_z = np.asarray(dataset["trench_floor_elevation"].values, float)
    keep = envelope_indices([trench_z], PLOT_SAMPLES)
    trench_y = np.interp(trench_x[keep], tip[order, 0], tip[order, 1])
    trench_points = np.column_stack([trench_x[keep], trench_y, trench_z[keep]])
    scene.add_trace(_line_trace(trench_points[:1], "trench floor (cut)", "#7d3c98", 5))
    parts = []
    for solid in solids:
        vertices = _world(solid, configs[0], None if vessels is None else vessels[0])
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
            "xaxis": {
                "title": {"text": "x [m]"},
                "range": [float(view_start[0]), float(view_start[0]) + view],
                "autorange": False,
            },
            "yaxis": {"title": {"text": "y [m]"}, "range": ranges["y"], "autorange": False},
            "zaxis": {"title": {"text": "z [m]"}, "range": ranges["z"], "autorange": False},
            "aspectmode": "manual",
            "aspectratio": page["aspect"],
            "camera": {
                # Low over the plough's starboard quarter, looking ahead along the towline
                # to the vessel; the view moves with the plough, so the camera follows it.
                "eye": {"x": -1.3, "y": -0.6, "z": 0.3},
                "center": {"x": -0.5, "y": 0, "z": 0},
            },
        },
    )
    gauge = go.Figure(
        go.Indicator(
            mode="gauge+number",
            value=float(tow_kilonewtons[0]),
            number={"suffix": " kN", "valueformat": ".4g"},
            title={"text": f"tow force at the bridle<br><sub>full scale: {scale.source}</sub>"},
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
    poses = {body: [_pose_list(config, body) for config in configs] for body in bodies}
    if vessels is not None:
        poses[VESSEL] = [
            rounded_list(np.concatenate([pose.position, pose.rotation.ravel()]), DIGITS)
            for pose in vessels
        ]
    payload = {
        "time": rounded_list(dataset["time"].values[frames], DIGITS),
        "distance": rounded_list(dataset["distance"].values[frames], DIGITS),
        "tow_force": rounded_list(tow_kilonewtons, 5),
        "force_top": top,
        "force_scale": {"value": scale.value, "source": scale.source},
        "view": {"start": rounded_list(view_start, DIGITS), "length": view},
        "vessel": vessels is not None,
        "force_colours": list(FORCE_COLOURS),
        "parts": parts,
        "poses": poses,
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
    vessel = (
        "the vessel at its recorded tow point (outline assumed)"
        if replay.payload["vessel"]
        else "no vessel (the results record no vessel position)"
    )
    scale = replay.payload["force_scale"]["source"]
    return (
        f"{frames} frames; {seabed}, cut into the trench and its spoil heaps behind the share; "
        f"{towline}; {vessel}; the view follows the plough; gauge full scale: {scale}."
    )
