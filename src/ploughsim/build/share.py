"""Build the share and mouldboard surface from the deck's ``plough.share`` section.

The deck validates each value against its own range; the geometry then refuses
combinations that give impossible shapes (a derived curve too flat for its inversion
height, a folding surface). Both reach the user as a :class:`DeckError` naming the key.
"""

from __future__ import annotations

from ploughsim.deck.errors import DeckError
from ploughsim.deck.schema import Share
from ploughsim.share.geometry import (
    MouldboardDesign,
    ShareDesign,
    ShareGeometry,
    ShareGeometryError,
)

#: Deck key of each design parameter whose name differs from the deck's.
_DECK_KEYS = {"base_width": "width", "trench_depth": "height"}


def share_design_from_deck(share: Share) -> ShareDesign:
    """The geometric design parameters of the deck's share, in SI units."""
    mouldboard = None
    if share.mouldboard is not None:
        board = share.mouldboard
        mouldboard = MouldboardDesign(
            initial_side_angle=board.initial_side_angle,
            final_side_angle=board.final_side_angle,
            side_angle_exponent=board.side_angle_exponent,
            lift_angle=board.lift_angle,
            lift_angle_variation=board.lift_angle_variation,
            derived_curve_length=board.derived_curve_length,
            inversion_height=board.inversion_height,
            span=board.span,
        )
    return ShareDesign(
        base_width=share.width,
        trench_depth=share.height,
        penetration_angle=share.penetration_angle,
        edge_sweep_angle=share.edge_sweep_angle,
        side_angle=share.side_angle,
        mouldboard=mouldboard,
    )


def share_geometry_from_deck(share: Share) -> ShareGeometry:
    """Generate the share surface of the deck; impossible shapes raise :class:`DeckError`."""
    try:
        return ShareGeometry.generate(share_design_from_deck(share))
    except ShareGeometryError as error:
        key = _DECK_KEYS.get(error.key, error.key)
        raise DeckError([(f"plough.share.{key}", error.message)]) from None
