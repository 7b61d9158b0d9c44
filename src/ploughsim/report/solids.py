"""Simple solids of the plough for the 3-D replay, in each body's own frame.

The share is drawn from its generated surface (:class:`ploughsim.share.geometry
.ShareGeometry`, coarsened for display) where its design gives one; the beam, the
steering frame, the skid arms and their shoes are boxes placed from the deck's points
(:class:`ploughsim.model.geometry.MechanismGeometry`). The deck gives no outline of the
beam, so its box is our choice: from the heel to the bridle, over the share's top, as
wide as a third of the skid track. The boxes show where the bodies are and how they
move, not their structure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ploughsim.model.geometry import MechanismGeometry

#: Vertex order: index 4 i + 2 j + k is the corner at signs (i, j, k) of the three axes.
BOX_FACES = np.array(
    [
        [0, 1, 3], [0, 3, 2],  # -a side
        [4, 6, 7], [4, 7, 5],  # +a side
        [0, 4, 5], [0, 5, 1],  # -b side
        [2, 3, 7], [2, 7, 6],  # +b side
        [0, 2, 6], [0, 6, 4],  # -c side
        [1, 5, 7], [1, 7, 3],  # +c side
    ]
)  # fmt: skip

#: Divisions per edge of the share surface drawn (the model's default is 16).
SHARE_DISPLAY_RESOLUTION = 6

#: Body of each solid: the plough body, the steering frame or one of the two arms.
BODY, FRAME, ARM_PORT, ARM_STARBOARD = "body", "frame", "arm_port", "arm_starboard"
ARMS = (ARM_PORT, ARM_STARBOARD)


@dataclass(frozen=True)
class Solid:
    """A triangle mesh fixed to one body.

    Attributes
    ----------
    name
        Shown in the legend and on hover.
    body
        ``"body"``, ``"frame"``, ``"arm_port"`` or ``"arm_starboard"``.
    vertices
        (n, 3) positions in the body's local frame [m].
    faces
        (m, 3) vertex indices.
    colour
        CSS colour.
    """

    name: str
    body: str
    vertices: np.ndarray
    faces: np.ndarray
    colour: str


def box(centre, axes) -> np.ndarray:
    """The eight corners of a box: ``centre`` plus or minus each of its three half-axes."""
    centre = np.asarray(centre, float)
    first, second, third = (np.asarray(axis, float) for axis in axes)
    return np.array(
        [
            centre + i * first + j * second + k * third
            for i in (-1.0, 1.0)
            for j in (-1.0, 1.0)
            for k in (-1.0, 1.0)
        ]
    )


def bar(start, end, width: float, thickness: float) -> np.ndarray:
    """A box from ``start`` to ``end`` with a square-ish section (width along y first)."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    along = end - start
    length = float(np.linalg.norm(along))
    unit = along / length if length > 0.0 else np.array([1.0, 0.0, 0.0])
    # A side direction square to the bar: body y unless the bar runs along y.
    side = np.array([0.0, 1.0, 0.0]) if abs(unit[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    side = side - side.dot(unit) * unit
    side /= np.linalg.norm(side)
    normal = np.cross(unit, side)
    return box(0.5 * (start + end), (0.5 * along, 0.5 * width * side, 0.5 * thickness * normal))


def _share_solid(deck) -> Solid:
    """The share and mouldboards from their design; a plate box if it cannot be meshed."""
    from ploughsim.build.share import share_design_from_deck
    from ploughsim.deck.loader import DeckError
    from ploughsim.share.geometry import ShareGeometry, ShareGeometryError

    share = deck.plough.share
    try:
        surface = ShareGeometry.generate(share_design_from_deck(share), SHARE_DISPLAY_RESOLUTION)
        return Solid(
            "share and mouldboards",
            BODY,
            np.array(surface.vertices),
            np.array(surface.faces),
            "#7b7d7d",
        )
    except (ShareGeometryError, DeckError, ValueError):
        # A plate leaning back at the penetration angle from the tip, as wide as the share.
        rise = share.height / max(np.tan(share.penetration_angle), 1e-3)
        plate = bar([0.0, 0.0, 0.0], [-rise, 0.0, share.height], share.width, 0.05 * share.height)
        return Solid("share (plate: no mesh for this design)", BODY, plate, BOX_FACES, "#7b7d7d")


def plough_solids(deck, geometry: MechanismGeometry) -> list[Solid]:
    """All solids of the plough of ``deck`` (module docstring for what each one is)."""
    plough = deck.plough
    share = plough.share
    hinge_port = geometry.hinges[0]  # frame local, relative to the pivot
    track = abs(float(geometry.pivot[1] + hinge_port[1])) or share.width
    beam_bottom = 0.8 * share.height
    beam_top = max(float(geometry.body.centre_of_gravity[2]), float(geometry.tow_point[2]))
    beam_top = max(beam_top, beam_bottom) + 0.25 * share.height
    beam = box(
        [0.5 * (geometry.tow_point[0] - share.base_length), 0.0, 0.5 * (beam_bottom + beam_top)],
        (
            [0.5 * (geometry.tow_point[0] + share.base_length), 0.0, 0.0],
            [0.0, max(track / 3.0, 0.5 * share.width), 0.0],
            [0.0, 0.0, 0.5 * (beam_top - beam_bottom)],
        ),
    )
    post = bar(
        [geometry.pivot[0], 0.0, beam_top],
        [geometry.pivot[0], 0.0, max(geometry.pivot[2], beam_top)],
        0.3 * share.width + 0.1,
        0.3 * share.width + 0.1,
    )
    spread = abs(float(hinge_port[0])) + 0.1 * track
    frame = box(
        0.5 * (geometry.hinges[0] + geometry.hinges[1]),
        ([spread, 0.0, 0.0], [0.0, track, 0.0], [0.0, 0.0, 0.05 * track]),
    )
    solids = [
        _share_solid(deck),
        Solid("beam (outline assumed)", BODY, beam, BOX_FACES, "#d4ac0d"),
        Solid("steering pivot", BODY, post, BOX_FACES, "#b7950b"),
        Solid("steering frame", FRAME, frame, BOX_FACES, "#b7950b"),
    ]
    skids = plough.skids
    for side, body in enumerate(ARMS):
        shoe = geometry.shoe_centres[side]
        thickness = 0.1 * float(np.linalg.norm(shoe)) + 0.02
        arm = bar(np.zeros(3), shoe, thickness, thickness)
        height = 0.15 * skids.shoe_length
        shoe_box = box(
            shoe + np.array([0.0, 0.0, 0.5 * height]),
            (
                [0.5 * skids.shoe_length, 0.0, 0.0],
                [0.0, 0.5 * skids.shoe_width, 0.0],
                [0.0, 0.0, 0.5 * height],
            ),
        )
        name = body.removeprefix("arm_")
        solids.append(Solid(f"skid arm, {name}", body, arm, BOX_FACES, "#566573"))
        solids.append(Solid(f"skid shoe, {name}", body, shoe_box, BOX_FACES, "#2c3e50"))
    return solids


#: The vessel's body name in the replay: its frame has the origin at the tow point, x
#: along the vessel's heading, z up.
VESSEL = "vessel"
#: Outline of the tow vessel drawn offshore (length, beam, depth from deck to keel) [m]:
#: a ship of the 150-200 t bollard-pull class of pipeline ploughing is about 80-90 m
#: long and 18-20 m wide (ASSUMED outline; the deck gives the tow point only).
VESSEL_OUTLINE = (80.0, 18.0, 7.0)
#: Outline of the onshore winch (no water: ``seabed.water_depth = 0``) [m]: a tracked
#: winch unit (ASSUMED outline).
WINCH_OUTLINE = (6.0, 2.5, 2.5)


def vessel_solid(deck) -> Solid:
    """The tow vessel (or the onshore winch) as a box, its stern at the tow point.

    The box runs forward of the tow point by its length, is centred across it, and
    reaches from the tow point's height down by its depth (the tow point is on the
    afterdeck or the winch drum).
    """
    onshore = deck.seabed.water_depth == 0.0
    length, beam, depth = WINCH_OUTLINE if onshore else VESSEL_OUTLINE
    hull = box(
        [0.5 * length, 0.0, -0.5 * depth],
        ([0.5 * length, 0.0, 0.0], [0.0, 0.5 * beam, 0.0], [0.0, 0.0, 0.5 * depth]),
    )
    name = "winch (outline assumed)" if onshore else "tow vessel (outline assumed)"
    return Solid(name, VESSEL, hull, BOX_FACES, "#34495e")
