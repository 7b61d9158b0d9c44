r"""What the soil models need to know of the share surface: its cutting strips.

The share and mouldboard surface (:mod:`ploughsim.share.geometry`) is reduced, for a
given share depth :math:`D` below the seabed, to vertical strips of the cut trench
cross-section. Strip :math:`i` is the band :math:`y_i \pm \Delta y_i / 2` of the trench
section; the soil in it is cut to the local depth :math:`d_i` and meets the share face
at the local rake angle :math:`\alpha_i`. A 2-D wedge law per unit width
(:mod:`ploughsim.soil.wedge`) applied to each strip and summed gives the 3-D share force;
this is the "strip by strip" integration of Godwin & O'Dogherty (2007) and of the
docs/references.md#wedge-theory [D].

Frame: the plough body frame, origin at the share tip (the centre of the lowest cutting
edge), x forward, y to port, z up, at zero pitch (share base horizontal). Lengths [m].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CuttingStrips:
    r"""The strips of the trench cross-section cut at one share depth.

    Arrays have one row per strip, ordered from starboard (negative y) to port.

    Attributes
    ----------
    depth
        Share depth :math:`D` below the seabed at the tip [m].
    lateral_position
        Strip centre :math:`y_i` [m].
    width
        Strip width :math:`\Delta y_i` [m]; their sum is the trench top width at depth D.
    cut_depth
        Local depth :math:`d_i` of soil cut by the strip, seabed to trench floor [m].
    rake_angle
        Rake :math:`\alpha_i` of the face in the vertical x-z section through the strip,
        from horizontal [rad]; 90 deg is a vertical blade.
    floor_point
        (n, 3) point of the share surface where the strip meets the trench floor [m].
    face_up
        (n, 3) unit vector up the face in the strip's x-z section, so that the face point
        a height :math:`h` above the floor is ``floor_point + h / face_up[:, 2] * face_up``.
    normal
        (n, 3) unit normal of the face, pointing out of the steel into the soil ahead
        (positive x component).
    soil_flow
        (n, 3) unit vector of the soil's motion relative to the share, projected on the
        face: the direction of the friction force the soil exerts on the share.
    lateral_edges
        Local cut depths at the starboard and port edges of the cut [m]: zero for a
        V-share whose wings reach the seabed, :math:`D` for vertical sides. The 3-D side
        crescents of narrow tines (Godwin & Spoor 1977) act at these edges.
    """

    depth: float
    lateral_position: np.ndarray
    width: np.ndarray
    cut_depth: np.ndarray
    rake_angle: np.ndarray
    floor_point: np.ndarray
    face_up: np.ndarray
    normal: np.ndarray
    soil_flow: np.ndarray
    lateral_edges: tuple[float, float]

    @property
    def count(self) -> int:
        """Number of strips."""
        return int(self.lateral_position.size)

    def face_point(self, height_above_floor: np.ndarray) -> np.ndarray:
        """Points of the face at the given height above each strip's floor point [m]."""
        height = np.asarray(height_above_floor, dtype=float)
        return self.floor_point + (height / self.face_up[:, 2])[:, None] * self.face_up


@dataclass(frozen=True)
class MouldboardFlow:
    r"""What the mouldboard does to the soil cut at one share depth.

    The soil cut from the trench (cross-section :math:`A`) streams onto the mouldboards,
    is lifted to their top and leaves along their last contour lines. A mouldboard soil
    model takes its weight and momentum from these numbers.

    Attributes
    ----------
    trench_area
        Cross-section :math:`A` of the trench cut at this depth [m2].
    lift_height
        Height the soil is raised above the seabed to the top of the mouldboard [m]
        (zero when the mouldboard is entirely below the seabed or absent).
    ribbon_length
        Length of the soil's path over the mouldboard, along its derived curve [m].
    exit_direction_port
        Unit vector of the soil leaving the port mouldboard, relative to the plough
        (the starboard one mirrors y) [-].
    wetted_area
        Mouldboard area in contact with the lifted soil, both sides [m2].
    """

    trench_area: float
    lift_height: float
    ribbon_length: float
    exit_direction_port: np.ndarray
    wetted_area: float
