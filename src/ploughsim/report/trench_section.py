r"""The cut trench and its spoil heaps as drawn in the 3-D replay, across the track.

The replay's seabed behind the share is lowered into the trench the share cut and raised
into the two spoil heaps the mouldboards put beside it. The section drawn, at a station
where the recorded cut depth is :math:`d`, across the track (offset :math:`o` from the
share's path):

* a trapezoid trench: a floor as wide as the share, :math:`b`, and walls standing at the
  angle of repose :math:`\phi_r` from the horizontal, so its top edge is at
  :math:`e = b/2 + d/\tan\phi_r` and its area is :math:`A = d\,(b + d/\tan\phi_r)`;
* on each side, from the top edge out, a triangular heap with flanks at :math:`\phi_r`
  holding half the cut soil (bulking neglected): half-base :math:`c` and height
  :math:`h = c\tan\phi_r` with :math:`c\,h = A/2`, so :math:`c = \sqrt{A/(2\tan\phi_r)}`.

The soil cut equals the soil heaped (:func:`section_area` of the whole section is zero),
which the tests check. The shape is for display and ASSUMED: the walls of a ploughed
trench in sand slump towards the angle of repose and the mouldboards lay the spoil on
both sides; the angle is :data:`REPOSE_ANGLE`, a typical value for sand, not taken from
the deck's soil, and the walls are not the share's own flanks.
"""

from __future__ import annotations

import math

import numpy as np

#: Angle of repose of the trench walls and spoil heaps [rad] (about 35 deg for sand).
REPOSE_ANGLE = math.radians(35.0)
#: Offsets across the trench band per side: the floor edge, then this many up to the toe
#: of the deepest heap.
BAND_SAMPLES = 6


def heap_half_base(depth, floor_width: float, repose: float = REPOSE_ANGLE):
    """Half-base :math:`c` of each spoil heap for a cut depth ``depth`` [m] (array-like)."""
    depth = np.maximum(np.asarray(depth, float), 0.0)
    area = depth * (floor_width + depth / math.tan(repose))
    return np.sqrt(area / (2.0 * math.tan(repose)))


def section_height(offset, depth, floor_width: float, repose: float = REPOSE_ANGLE):
    """Height of the drawn section above the uncut seabed [m]: negative in the trench.

    Parameters
    ----------
    offset
        Offsets across the track [m] (array-like; the section is symmetric).
    depth
        Cut depth :math:`d` [m], broadcast against ``offset``; 0 or less: no trench.
    floor_width
        Trench floor width :math:`b` [m], the share's width.
    repose
        Angle of the walls and heap flanks from the horizontal [rad].
    """
    offset = np.abs(np.asarray(offset, float))
    depth = np.maximum(np.asarray(depth, float), 0.0)
    slope = math.tan(repose)
    half_floor = 0.5 * floor_width
    edge = half_floor + depth / slope
    half_base = heap_half_base(depth, floor_width, repose)
    trench = -np.clip(depth - (offset - half_floor) * slope, 0.0, depth)
    heap = np.clip(half_base * slope - np.abs(offset - edge - half_base) * slope, 0.0, None)
    return np.where(offset < edge, trench, heap)


def section_area(offsets: np.ndarray, heights: np.ndarray) -> float:
    """Net area of a sampled section [m2] (trapezoidal rule): heaped less cut."""
    return float(np.trapezoid(heights, offsets))


def section_offsets(floor_width: float, deepest: float, half_width: float) -> np.ndarray:
    """Offsets across the track at which the replay samples the seabed [m].

    The centre, the floor edges, :data:`BAND_SAMPLES` per side up to the toe of the
    heaps of the deepest cut, and the window's edges at ``half_width``.
    """
    half_floor = 0.5 * floor_width
    toe = half_floor + deepest / math.tan(REPOSE_ANGLE)
    toe += 2.0 * float(heap_half_base(deepest, floor_width))
    band = np.linspace(half_floor, max(toe, half_floor * 1.01), BAND_SAMPLES + 1)
    outer = max(half_width, 1.2 * toe)
    side = np.concatenate([band, [outer]])
    return np.concatenate([-side[::-1], [0.0], side])
