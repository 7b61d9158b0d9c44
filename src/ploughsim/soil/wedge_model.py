r"""3-D share resistance from wedge mechanics: strips, side crescents, mouldboard, rate.

The share surface at depth :math:`D` is reduced to vertical strips of the trench section
(:class:`ploughsim.share.strips.CuttingStrips`). Each strip is a 2-D blade of its own
rake and cut depth cutting layered soil (:func:`ploughsim.soil.wedge.layered_strip_force`);
the strip forces are summed as vectors with their points of application, which gives the
force and moment on the share (the strip-by-strip integration of Godwin & O'Dogherty
2007 and of docs/references.md#wedge-theory [D]). Added to it are

* the 3-D side crescents of the soil failing beyond the lateral edges of the cut
  (Godwin & Spoor 1977),
* the mouldboard: momentum, lift and weight of the cut soil stream (derivation [D] in
  :func:`share_wedge_force`),
* the rate-dependent dilatant suction of saturated sand
  (:func:`ploughsim.model.soil.dilatancy_rate_force`, docs/references.md#rate-term).

:class:`WedgeMechanicsModel` tabulates all this against depth at construction and is a
drop-in share soil model for the multibody engine (``resistance(depth, speed)``).

Frame: plough body frame, origin at the share tip, x forward, y to port, z up, zero pitch;
the seabed is at :math:`z = D`. Forces [N] are those of the soil **on the share**.

References
----------
Reece (1964); Hettiaratchi, Witney & Reece (1966); McKyes & Ali (1977); McKyes (1985)
"Soil cutting and tillage" — see :mod:`ploughsim.soil.wedge` [K].
Godwin, R. J. & Spoor, G. (1977) Soil failure with narrow tines. J. Agric. Eng. Res. 22
[K: the crescent bracket as read from the Godwin & O'Dogherty ISTVS 2003 slides, not
checked against the paper; docs/references.md#wedge-theory].
Godwin, R. J. & O'Dogherty, M. J. (2007) Integrated soil tillage force prediction models.
J. Terramechanics 44 [K: the inertia width :math:`w + 0.6d` as in the notes].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ploughsim.laws.soil import geometric_depth_table_row
from ploughsim.model.soil import ShareResistance, dilatancy_rate_force
from ploughsim.share.strips import CuttingStrips, MouldboardFlow
from ploughsim.soil.layers import SoilSlice
from ploughsim.soil.wedge import GRAVITY, TERM_NAMES, layered_strip_force

#: All terms of the share force, in reporting order.
FORCE_TERMS = (
    "weight",
    "cohesion",
    "adhesion",
    "surcharge",
    "inertia",
    "side_crescents",
    "mouldboard_momentum",
    "mouldboard_lift",
    "mouldboard_weight",
    "rate",
)
#: Terms that do not depend on speed.
STATIC_TERMS = (
    "weight",
    "cohesion",
    "adhesion",
    "surcharge",
    "side_crescents",
    "mouldboard_lift",
    "mouldboard_weight",
)
#: Terms proportional to the square of the speed.
SPEED_SQUARED_TERMS = ("inertia", "mouldboard_momentum")

#: Total extra width of the inertia term for both edges, over the edge depth
#: (Godwin & O'Dogherty: :math:`w + 0.6 d`) [-].
INERTIA_WIDTH_EXTENSION = 0.6

#: Relative weight of the regularisation that picks a point on a line of action lying in
#: the mid-plane (see :func:`centre_of_pressure_in_mid_plane`) [-].
_REGULARISATION = 1e-12


def _sand_fraction(slices: Sequence[SoilSlice], depth: float) -> float:
    """Fraction of the cut depth that is sand [-]."""
    sand = sum(max(min(s.bottom, depth) - s.top, 0.0) for s in slices if s.kind == "sand")
    return min(sand / depth, 1.0) if depth > 0.0 else 0.0


@dataclass(frozen=True)
class DilatancyParameters:
    r"""Rate (dilatant suction) add-on for saturated sand (docs/references.md#rate-term).

    Attributes
    ----------
    rate_coefficient
        :math:`G_d` [-].
    cavitation_coefficient
        :math:`G_{cav}` [-].
    permeability
        :math:`k` [m/s].
    """

    rate_coefficient: float
    cavitation_coefficient: float
    permeability: float


@dataclass(frozen=True)
class WedgeForce:
    r"""Soil force on the share at one depth and speed, with its terms.

    Attributes
    ----------
    force
        (3,) force of the soil on the share, body frame [N].
    moment
        (3,) its moment about the share tip [N m].
    centre_of_pressure
        (x, z) of a point of the line of action in the mid-plane y = 0 [m] (see
        :func:`centre_of_pressure_in_mid_plane`).
    terms
        Horizontal **backward** component of each term (:data:`FORCE_TERMS`) [N]; they
        sum to :attr:`horizontal`.
    term_forces, term_moments
        (3,) force [N] and moment about the tip [N m] of each term.
    term_points
        (3,) force-magnitude-weighted mean point of application of each term [m].
    term_magnitudes
        Sum of the magnitudes of the elementary forces of each term [N] (the weights of
        ``term_points``).
    """

    force: np.ndarray
    moment: np.ndarray
    centre_of_pressure: tuple[float, float]
    terms: dict[str, float]
    term_forces: dict[str, np.ndarray] = field(repr=False)
    term_moments: dict[str, np.ndarray] = field(repr=False)
    term_points: dict[str, np.ndarray] = field(repr=False)
    term_magnitudes: dict[str, float] = field(repr=False)

    @property
    def horizontal(self) -> float:
        """Backward horizontal force on the share, :math:`-F_x` [N]."""
        return float(-self.force[0])

    @property
    def vertical_downward(self) -> float:
        """Downward force on the share, :math:`-F_z` [N] (positive: self-penetrating)."""
        return float(-self.force[2])

    @property
    def lateral(self) -> float:
        """Force to port, :math:`F_y` [N]."""
        return float(self.force[1])

    def group(self, names: Iterable[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Force [N], moment about the tip [N m] and reference point [m] of some terms."""
        names = tuple(names)
        force = sum((self.term_forces[n] for n in names), np.zeros(3))
        moment = sum((self.term_moments[n] for n in names), np.zeros(3))
        weight = sum(self.term_magnitudes[n] for n in names)
        if weight > 0.0:
            point = sum(self.term_magnitudes[n] * self.term_points[n] for n in names) / weight
        else:
            point = np.zeros(3)
        return force, moment, point

    def group_centre_of_pressure(self, names: Iterable[str]) -> tuple[float, float]:
        """Mid-plane centre of pressure (x, z) [m] of the resultant of some terms."""
        return centre_of_pressure_in_mid_plane(*self.group(names))


def centre_of_pressure_in_mid_plane(
    force: np.ndarray, moment: np.ndarray, reference_point: np.ndarray
) -> tuple[float, float]:
    r"""Point (x, 0, z) of the line of action of a force in the mid-plane y = 0 [m].

    Solves :math:`\mathbf r \times \mathbf F = \mathbf M` for
    :math:`\mathbf r = (x, 0, z)`:

    .. math:: -z F_y = M_x,\qquad z F_x - x F_z = M_y,\qquad x F_y = M_z .

    With a lateral component :math:`F_y` the line crosses the plane at one point. Without
    one (a symmetric share towed straight) the whole line lies in the plane and only
    :math:`z F_x - x F_z = M_y` is left; the point of the line nearest to
    ``reference_point`` (the mean point of application of the elementary forces) is
    returned. Both cases come from one regularised least-squares solve,
    :math:`\min |A\mathbf u - \mathbf M|^2 + \epsilon|\mathbf F|^2|\mathbf u -
    \mathbf u_{ref}|^2` with :math:`\epsilon = 10^{-12}`, which is continuous between them
    and also takes the nearest point when the moment has a component along the force
    (a wrench). A zero force returns the reference point.
    """
    force = np.asarray(force, dtype=float)
    moment = np.asarray(moment, dtype=float)
    reference = np.array([reference_point[0], reference_point[2]], dtype=float)
    magnitude = math.sqrt(float(force @ force))
    if magnitude == 0.0:
        return float(reference[0]), float(reference[1])
    fx, fy, fz = force
    weight = math.sqrt(_REGULARISATION) * magnitude
    # Augmented least squares (no normal equations, to keep the conditioning).
    matrix = np.array([[0.0, -fy], [-fz, fx], [fy, 0.0], [weight, 0.0], [0.0, weight]])
    right = np.concatenate([moment, weight * reference])
    solution = np.linalg.lstsq(matrix, right, rcond=None)[0]
    return float(solution[0]), float(solution[1])


class _Loads:
    """Accumulates elementary forces per term: sums of force, moment and weighted points."""

    def __init__(self):
        self.force = {n: np.zeros(3) for n in FORCE_TERMS}
        self.moment = {n: np.zeros(3) for n in FORCE_TERMS}
        self.magnitude = dict.fromkeys(FORCE_TERMS, 0.0)
        self.weighted_point = {n: np.zeros(3) for n in FORCE_TERMS}

    def add(self, name: str, forces: np.ndarray, points: np.ndarray) -> None:
        forces = np.asarray(forces, dtype=float)
        points = np.broadcast_to(np.asarray(points, dtype=float), forces.shape).reshape(-1, 3)
        forces = forces.reshape(-1, 3)
        magnitudes = np.linalg.norm(forces, axis=1)
        self.force[name] = self.force[name] + forces.sum(axis=0)
        self.moment[name] = self.moment[name] + np.cross(points, forces).sum(axis=0)
        self.magnitude[name] += float(magnitudes.sum())
        self.weighted_point[name] = self.weighted_point[name] + (magnitudes[:, None] * points).sum(
            axis=0
        )

    def result(self) -> WedgeForce:
        force = sum(self.force.values(), np.zeros(3))
        moment = sum(self.moment.values(), np.zeros(3))
        points = {
            n: self.weighted_point[n] / self.magnitude[n] if self.magnitude[n] > 0 else np.zeros(3)
            for n in FORCE_TERMS
        }
        total_magnitude = sum(self.magnitude.values())
        if total_magnitude > 0.0:
            reference = sum(self.weighted_point.values(), np.zeros(3)) / total_magnitude
        else:
            reference = np.zeros(3)
        return WedgeForce(
            force=force,
            moment=moment,
            centre_of_pressure=centre_of_pressure_in_mid_plane(force, moment, reference),
            terms={n: float(-self.force[n][0]) for n in FORCE_TERMS},
            term_forces=dict(self.force),
            term_moments=dict(self.moment),
            term_points=points,
            term_magnitudes=dict(self.magnitude),
        )


def _face_points(floor_point, face_up, heights):
    """Face points at ``heights`` (..., m) above the floor points (n, 3) [m]."""
    scale = heights / face_up[:, 2][:, None]
    return floor_point[:, None, :] + scale[..., None] * face_up[:, None, :]


def _resultant_directions(normal, soil_flow, interface_friction_angle):
    r"""Unit directions (n, m, 3) of :math:`P` on the share: :math:`-\cos\delta\,\mathbf n
    + \sin\delta\,\mathbf s`."""
    cos_delta = np.cos(interface_friction_angle)[None, :, None]
    sin_delta = np.sin(interface_friction_angle)[None, :, None]
    return -cos_delta * normal[:, None, :] + sin_delta * soil_flow[:, None, :]


def share_wedge_force(
    strips: CuttingStrips,
    slices_for_depth: Callable[[float], Sequence[SoilSlice]],
    speed: float,
    *,
    side_crescents: bool,
    mouldboard: MouldboardFlow | None,
    surcharge: float = 0.0,
    dilatancy: DilatancyParameters | None,
    water_depth: float,
    mouldboard_point: np.ndarray | None = None,
    gravity: float = GRAVITY,
) -> WedgeForce:
    r"""Soil force and moment on a share from its cutting strips (direct integration).

    **Strips.** Strip :math:`i` (width :math:`w_i`, cut depth :math:`d_i`, rake
    :math:`\alpha_i`, face normal :math:`\mathbf n_i` into the soil, soil-flow direction
    :math:`\mathbf s_i` on the face) carries, for each soil slice :math:`j` of its cut and
    each term :math:`k` of Reece's equation, the passive force
    :math:`P_{ijk}` per unit width of :func:`ploughsim.soil.wedge.layered_strip_force`,
    acting on the share at :math:`\delta_j` from the normal, with the friction part along
    the soil's motion up the face:

    .. math:: \mathbf F_{ijk} = P_{ijk}\,w_i\,(-\cos\delta_j\,\mathbf n_i
              + \sin\delta_j\,\mathbf s_i),

    plus the blade adhesion :math:`c_a t_j/\sin\alpha_i \cdot w_i\,\mathbf s_i` (McKyes
    1985; see :mod:`ploughsim.soil.wedge`). For a 2-D strip, :math:`\mathbf n = (\sin\alpha,
    0, \cos\alpha)`, :math:`\mathbf s = (-\cos\alpha, 0, \sin\alpha)`, this is
    :math:`F_x = -P\sin(\alpha+\delta)`, :math:`F_z = -P\cos(\alpha+\delta)`: backward,
    and downward when :math:`\alpha+\delta < 90^\circ`. Each term acts on the face
    (:meth:`CuttingStrips.face_point`) at its height above the strip's floor point.

    **Side crescents** (Godwin & Spoor 1977; ``side_crescents=True``). Narrow tines fail
    the soil also in crescents beyond their sides, which Godwin & Spoor add as an extra
    width :math:`d\,(m - (m-1)/3)` to the static terms (the bracket
    :math:`[w + d(m - (m-1)/3)]` of docs/references.md#wedge-theory), :math:`m = \cot\alpha +
    \cot\beta^*`, and :math:`0.6\,d` to the inertia term. Here half of each extension is
    added at each lateral edge of the cut, with the 2-D force per unit width at the local
    edge depth :math:`d_e` (``strips.lateral_edges``) and the rake, normal and soil flow of
    the outermost strip; layered soil uses each slice's own :math:`m_j` [D]. The weight,
    cohesion and surcharge parts go to the term ``side_crescents``; the inertia part to
    ``inertia``; adhesion has none (it acts on the face only). An edge of zero depth (a
    V-share whose wings reach the seabed) has no crescent. The crescent force acts at the
    outer edge of the outermost strip, over the top :math:`d_e` of its face.
    *Limitation:* the critical depth of Godwin & Spoor — below it the soil flows
    sideways round a narrow tine instead of failing upward, and the force grows only
    linearly with depth — is **not modelled**; for tines deeper than about 5–7 times their
    width the crescent and wedge forces are overestimated.

    **Mouldboard** (``mouldboard`` given) — derivation [D]. The cut soil (trench section
    :math:`A`, unit weight :math:`\bar\gamma` averaged over the cut section, mass flow
    :math:`\dot m = \bar\gamma A v / g`) enters the mouldboards at the plough speed along
    :math:`\mathbf e_{in} = (-1, 0, 0)` relative to the plough and leaves at the same
    speed along ``exit_direction_port`` :math:`\mathbf e_p` (half the flow; the starboard
    half along its mirror :math:`\mathbf e_s`). On the plough:

    * momentum: :math:`\tfrac12\dot m v\,[(\mathbf e_{in} - \mathbf e_p) +
      (\mathbf e_{in} - \mathbf e_s)]` (term ``mouldboard_momentum``, :math:`\propto v^2`;
      a drag with no net lateral force since the sides mirror);
    * lift: raising the soil by ``lift_height`` :math:`h` takes the power
      :math:`\dot m g h`, supplied by the tow: a horizontal backward force
      :math:`\bar\gamma A h` (term ``mouldboard_lift``);
    * weight: the soil on the mouldboard, :math:`W_m = \bar\gamma A L` with :math:`L` the
      ``ribbon_length`` (both halves of the stream, each :math:`A/2` over :math:`L`), acts
      downward, and the friction it causes, :math:`\tan\bar\delta\,W_m\cos\theta` with the
      mean slope :math:`\sin\theta = h/L`, is a horizontal backward drag (by the same power
      argument: the soil slides at about :math:`v`) (term ``mouldboard_weight``).

    Assumptions: the soil keeps its section and speed on the mouldboard; the friction due
    to the turning pressure (:math:`\tan\delta\,\dot m v\theta_{turn}`, a fraction
    :math:`v^2\theta/(gL)` of the weight friction, below 1 % at plough speeds) and the
    mouldboard adhesion are neglected; :math:`\bar\gamma` is the effective unit weight of
    the slices, as the soil model uses it (buoyant offshore), also for the mass flow. The
    force acts at ``mouldboard_point`` (a port-side point, mirrored for starboard), for
    example the wetted-area centroid or the directrix midpoint. Without it, the
    cut-area-weighted top of the share face (where the soil leaves the share) raised by
    :math:`h/2`, in the mid-plane, is used: the real point is further aft.

    **Rate** (``dilatancy`` given). :math:`F_d` =
    :func:`ploughsim.model.soil.dilatancy_rate_force` at the share depth :math:`D` and
    speed, horizontal backward, at the centre of pressure of the static terms
    (:data:`STATIC_TERMS`); zero onshore (``water_depth`` = 0). It is scaled by the sand
    fraction of the cut depth (the thickness of sand slices over :math:`D`): dilatant
    suction is a property of saturated sand, and an undrained clay layer has none [D].

    Parameters
    ----------
    strips
        Cutting strips of the share at depth :math:`D` = ``strips.depth``.
    slices_for_depth
        Soil slices from the seabed down to a given depth [m]; called once with the
        deepest cut of the strips, and clipped to each strip.
    speed
        Forward speed :math:`v` [m/s]; inertia and mouldboard momentum use
        :math:`\max(v, 0)`.
    side_crescents
        Add the Godwin & Spoor side crescents.
    mouldboard
        What the mouldboard does to the cut soil, or ``None`` for no mouldboard terms.
    surcharge
        Surcharge on the seabed ahead of the share, for example a spoil heap [Pa].
    dilatancy
        Rate add-on parameters, or ``None``.
    water_depth
        [m]; 0 onshore.
    mouldboard_point
        (3,) point of application of the port mouldboard force [m], optional.
    gravity
        [m/s2].

    Returns
    -------
    WedgeForce
    """
    loads = _Loads()
    depth = float(strips.depth)
    if depth <= 0.0 or strips.count == 0:
        return loads.result()
    cut_speed = max(float(speed), 0.0)
    cut = np.asarray(strips.cut_depth, dtype=float)
    width = np.asarray(strips.width, dtype=float)
    edges = np.asarray(strips.lateral_edges, dtype=float)
    deepest = float(max(cut.max(), edges.max(), depth))
    slices = slices_for_depth(deepest)
    floor_point = np.asarray(strips.floor_point, dtype=float)
    face_up = np.asarray(strips.face_up, dtype=float)
    normal = np.asarray(strips.normal, dtype=float)
    soil_flow = np.asarray(strips.soil_flow, dtype=float)

    # Strips.
    layered = layered_strip_force(slices, strips.rake_angle, cut_speed, surcharge, depth=cut)
    directions = _resultant_directions(normal, soil_flow, layered.interface_friction_angle)
    for name in TERM_NAMES:
        magnitude = layered.slice_terms[name] * width[:, None]
        points = _face_points(floor_point, face_up, layered.slice_heights[name])
        loads.add(name, magnitude[..., None] * directions, points)
    adhesion = np.asarray(layered.solutions.blade_adhesion) * width[:, None]
    if np.any(adhesion != 0.0):
        points = _face_points(floor_point, face_up, layered.slice_heights["adhesion"])
        loads.add("adhesion", adhesion[..., None] * soil_flow[:, None, :], points)

    if side_crescents:
        _add_side_crescents(loads, strips, slices, cut_speed, surcharge)
    if mouldboard is not None and mouldboard.trench_area > 0.0:
        _add_mouldboard(loads, strips, layered, mouldboard, mouldboard_point, cut_speed, gravity)
    if dilatancy is not None:
        _add_rate(loads, slices_for_depth, depth, float(speed), dilatancy, water_depth)
    return loads.result()


def _add_side_crescents(
    loads: _Loads,
    strips: CuttingStrips,
    slices: Sequence[SoilSlice],
    cut_speed: float,
    surcharge: float,
) -> None:
    """Godwin & Spoor side crescents at the starboard (first strip) and port (last strip)
    edges of the cut (see :func:`share_wedge_force`)."""
    cut = np.asarray(strips.cut_depth, dtype=float)
    width = np.asarray(strips.width, dtype=float)
    edges = np.asarray(strips.lateral_edges, dtype=float)
    floor_point = np.asarray(strips.floor_point, dtype=float)
    face_up = np.asarray(strips.face_up, dtype=float)
    normal = np.asarray(strips.normal, dtype=float)
    soil_flow = np.asarray(strips.soil_flow, dtype=float)
    indices = np.array([0, strips.count - 1])
    outward = np.array([-1.0, 1.0])
    active = edges > 0.0
    if np.any(active):
        indices, outward, edge_depth = indices[active], outward[active], edges[active]
        crescent = layered_strip_force(
            slices, strips.rake_angle[indices], cut_speed, surcharge, depth=edge_depth
        )
        ratio = np.asarray(crescent.solutions.rupture_distance_ratio)
        static_width = 0.5 * edge_depth[:, None] * (ratio - (ratio - 1.0) / 3.0)
        inertia_width = 0.5 * INERTIA_WIDTH_EXTENSION * edge_depth
        edge_floor = floor_point[indices].copy()
        edge_floor[:, 1] = (
            np.asarray(strips.lateral_position)[indices] + outward * 0.5 * width[indices]
        )
        edge_directions = _resultant_directions(
            normal[indices], soil_flow[indices], crescent.interface_friction_angle
        )
        offset = (cut[indices] - edge_depth)[:, None]
        for name, term_width in (
            ("weight", static_width),
            ("cohesion", static_width),
            ("surcharge", static_width),
            ("inertia", np.broadcast_to(inertia_width[:, None], ratio.shape)),
        ):
            magnitude = crescent.slice_terms[name] * term_width
            points = _face_points(
                edge_floor, face_up[indices], crescent.slice_heights[name] + offset
            )
            target = "inertia" if name == "inertia" else "side_crescents"
            loads.add(target, magnitude[..., None] * edge_directions, points)


def _add_mouldboard(
    loads: _Loads,
    strips: CuttingStrips,
    layered,
    mouldboard: MouldboardFlow,
    mouldboard_point: np.ndarray | None,
    cut_speed: float,
    gravity: float,
) -> None:
    """Momentum, lift and weight of the cut soil on the mouldboards (see
    :func:`share_wedge_force`); ``layered`` is the strips' layered force."""
    depth = float(strips.depth)
    cut = np.asarray(strips.cut_depth, dtype=float)
    width = np.asarray(strips.width, dtype=float)
    floor_point = np.asarray(strips.floor_point, dtype=float)
    face_up = np.asarray(strips.face_up, dtype=float)
    area_weights = layered.thickness * width[:, None]
    cut_area = float(area_weights.sum())
    if cut_area > 0.0:
        unit_weight = float((area_weights * layered.unit_weight).sum() / cut_area)
        friction = float((area_weights * np.tan(layered.interface_friction_angle)).sum() / cut_area)
    else:
        unit_weight, friction = 0.0, 0.0
    area = float(mouldboard.trench_area)
    lift = max(float(mouldboard.lift_height), 0.0)
    length = max(float(mouldboard.ribbon_length), 0.0)
    if mouldboard_point is None:
        top = _face_points(floor_point, face_up, cut[:, None])[:, 0, :]
        face_weights = width * cut
        total_weight = float(face_weights.sum())
        x_top = float((face_weights * top[:, 0]).sum() / total_weight) if total_weight else 0.0
        port_point = np.array([x_top, 0.0, depth + 0.5 * lift])
    else:
        port_point = np.asarray(mouldboard_point, dtype=float)
    mirror = np.array([1.0, -1.0, 1.0])
    points = np.array([port_point, port_point * mirror])
    exit_port = np.asarray(mouldboard.exit_direction_port, dtype=float)
    exit_port = exit_port / np.linalg.norm(exit_port)
    incoming = np.array([-1.0, 0.0, 0.0])
    mass_flow = unit_weight * area * cut_speed / gravity
    half = 0.5 * mass_flow * cut_speed
    loads.add(
        "mouldboard_momentum",
        np.array([half * (incoming - exit_port), half * (incoming - exit_port * mirror)]),
        points,
    )
    lift_force = np.array([-0.5 * unit_weight * area * lift, 0.0, 0.0])
    loads.add("mouldboard_lift", np.array([lift_force, lift_force]), points)
    weight = unit_weight * area * length
    slope_cosine = math.sqrt(1.0 - min(lift / length, 1.0) ** 2) if length > 0.0 else 1.0
    weight_force = 0.5 * np.array([-friction * weight * slope_cosine, 0.0, -weight])
    loads.add("mouldboard_weight", np.array([weight_force, weight_force]), points)


def _add_rate(
    loads: _Loads,
    slices_for_depth: Callable[[float], Sequence[SoilSlice]],
    depth: float,
    speed: float,
    dilatancy: DilatancyParameters,
    water_depth: float,
) -> None:
    """The dilatancy rate add-on at the centre of pressure of the static terms, scaled by
    the sand fraction of the cut (see :func:`share_wedge_force`)."""
    # dilatant suction acts on the sand's share of the cut only (clay: undrained)
    rate = _sand_fraction(slices_for_depth(depth), depth) * dilatancy_rate_force(
        depth,
        float(speed),
        dilatancy.permeability,
        water_depth,
        dilatancy.rate_coefficient,
        dilatancy.cavitation_coefficient,
    )
    if rate > 0.0:
        static = loads.result()
        x_cp, z_cp = static.group_centre_of_pressure(STATIC_TERMS)
        loads.add("rate", np.array([-rate, 0.0, 0.0]), np.array([x_cp, 0.0, z_cp]))


@dataclass(frozen=True)
class _Table:
    """Depth table of :class:`WedgeMechanicsModel`, geometric in depth."""

    depths: np.ndarray  # (n,) [m]
    values: np.ndarray  # (n, k): forces / D**2, then the centre of pressure (x, z) [m]
    log_first: float
    log_step: float
    small_depth_exponent: float  # log-log slope of the forces below the first depth


class WedgeMechanicsModel:
    r"""Share soil model from wedge mechanics, tabulated against depth (fast to evaluate).

    At construction the share force of :func:`share_wedge_force` is integrated at
    ``table_size`` depths spaced geometrically from ``smallest_depth_ratio`` :math:`\times
    H` to the design depth :math:`H`: per depth, the horizontal component of each static
    term, the horizontal components of the inertia and mouldboard-momentum terms per unit
    :math:`v^2`, the downward force (static and per :math:`v^2`) and the centre of
    pressure of the static resultant. :meth:`resistance` interpolates these (forces
    divided by :math:`D^2`, and the centre of pressure as it is, linearly in
    :math:`\ln D`: exact for forces growing as :math:`D^2`, and within
    :math:`(p-2)^2\Delta^2/8 \approx 0.15\,\%` for a power :math:`p` between 1 and 3 with the
    default grid, :math:`\Delta = \ln(10^3)/63`; a centre of pressure :math:`aD + b`
    within :math:`0.15\,\%` of :math:`aD`) and adds the rate term analytically.

    The :math:`v^2` terms are tabulated at the rupture angles of zero speed; since the
    passive force is a minimum over the rupture angle, the change of those angles with
    speed changes the force only at order :math:`v^4` (envelope theorem), negligible at
    plough speeds.

    Mapping to :class:`ploughsim.model.soil.ShareResistance`:

    * ``static``: horizontal backward force of :data:`STATIC_TERMS`;
    * ``rate``: the speed-dependent terms: inertia and mouldboard momentum
      (:math:`\propto \max(v,0)^2`) plus the dilatant rate term (the engine resists with
      ``static + rate``);
    * ``vertical``: downward force, static plus :math:`v^2` part (the rate term is
      horizontal);
    * ``lateral_coefficient``: ``lateral_resistance_ratio`` :math:`\times` ``static``
      [D: a sideways-slipping share mobilises a passive wedge on its side of the order of
      the forward one; the wedge strips, being 2-D sections in x-z, say nothing about it];
    * ``centre_of_pressure``: that of the static resultant (the rate term acts there by
      construction; the :math:`v^2` terms are taken to act there too);
    * ``terms``: horizontal backward component of every term of :data:`FORCE_TERMS`.

    Depth :math:`\le 0` gives zero resistance. Depths beyond :math:`H` are clamped to
    :math:`H` (forces, centre of pressure and rate term): the share geometry is known
    only down to its design depth, and deeper the plough body rather than the share
    would meet the soil. Below the first table depth the forces follow the power law of
    the first table interval.

    Parameters
    ----------
    strips_for_depth
        Cutting strips of the share at a depth [m].
    mouldboard_for_depth
        Mouldboard flow at a depth, or ``None`` for no mouldboard terms.
    slices_for_depth
        Soil slices from the seabed down to a depth.
    design_depth
        :math:`H` [m], the deepest depth tabulated.
    water_depth
        [m]; 0 onshore (no rate term).
    side_crescents, surcharge, dilatancy
        As in :func:`share_wedge_force`.
    lateral_resistance_ratio
        Sideways resistance coefficient over the static horizontal force [-].
    mouldboard_point_for_depth
        Point of application of the port mouldboard force at a depth [m], optional.
    table_size, smallest_depth_ratio
        Number of table depths, and the first one over :math:`H`.
    gravity
        [m/s2].
    """

    #: Speed at which the table is computed: small enough to leave the rupture angles of
    #: zero speed, the speed-squared terms being divided by its square [m/s].
    REFERENCE_SPEED = 1e-3

    def __init__(
        self,
        strips_for_depth: Callable[[float], CuttingStrips],
        mouldboard_for_depth: Callable[[float], MouldboardFlow] | None,
        slices_for_depth: Callable[[float], Sequence[SoilSlice]],
        design_depth: float,
        water_depth: float,
        *,
        side_crescents: bool = True,
        surcharge: float = 0.0,
        dilatancy: DilatancyParameters | None = None,
        lateral_resistance_ratio: float = 1.0,
        mouldboard_point_for_depth: Callable[[float], np.ndarray] | None = None,
        table_size: int = 64,
        smallest_depth_ratio: float = 1e-3,
        gravity: float = GRAVITY,
    ):
        if design_depth <= 0.0:
            raise ValueError("design depth must be positive")
        if table_size < 2 or not 0.0 < smallest_depth_ratio < 1.0:
            raise ValueError("need table_size >= 2 and 0 < smallest_depth_ratio < 1")
        self.strips_for_depth = strips_for_depth
        self.mouldboard_for_depth = mouldboard_for_depth
        self.slices_for_depth = slices_for_depth
        self.design_depth = float(design_depth)
        self.water_depth = float(water_depth)
        self.side_crescents = side_crescents
        self.surcharge = surcharge
        self.dilatancy = dilatancy
        self.lateral_resistance_ratio = lateral_resistance_ratio
        self.mouldboard_point_for_depth = mouldboard_point_for_depth
        self.gravity = gravity
        self._table = self._tabulate(table_size, smallest_depth_ratio)
        # The dilatant suction is a property of sand: in a profile with clay in the cut it
        # acts on the sand's share of the depth only (clay is undrained: no rate term of
        # this kind, docs/references.md#clay-tow-force).
        # Tabulated as thickness, which is piecewise linear in depth (interpolates exactly
        # except in the interval holding a layer boundary), not as a fraction.
        self._sand_thickness = np.array(
            [
                _sand_fraction(self.slices_for_depth(float(d)), float(d)) * d
                for d in self._table.depths
            ]
        )

    @property
    def table_depths(self) -> np.ndarray:
        """Depths of the table [m]."""
        return self._table.depths.copy()

    def direct(self, depth: float, speed: float) -> WedgeForce:
        """The force integrated directly (no table) at ``depth`` (clamped to H) [m].

        Includes the rate term. Depth <= 0 gives a zero force.
        """
        return self._integrate(depth, speed, self.dilatancy)

    def _integrate(
        self, depth: float, speed: float, dilatancy: DilatancyParameters | None
    ) -> WedgeForce:
        if depth <= 0.0:
            return _Loads().result()
        depth = min(float(depth), self.design_depth)
        mouldboard = None if self.mouldboard_for_depth is None else self.mouldboard_for_depth(depth)
        point = (
            None
            if self.mouldboard_point_for_depth is None
            else self.mouldboard_point_for_depth(depth)
        )
        return share_wedge_force(
            self.strips_for_depth(depth),
            self.slices_for_depth,
            speed,
            side_crescents=self.side_crescents,
            mouldboard=mouldboard,
            surcharge=self.surcharge,
            dilatancy=dilatancy,
            water_depth=self.water_depth,
            mouldboard_point=point,
            gravity=self.gravity,
        )

    def _tabulate(self, size: int, smallest_ratio: float) -> _Table:
        log_first = math.log(self.design_depth * smallest_ratio)
        log_step = -math.log(smallest_ratio) / (size - 1)
        depths = np.exp(log_first + log_step * np.arange(size))
        depths[-1] = self.design_depth
        rows = []
        reference_squared = self.REFERENCE_SPEED**2
        for depth in depths:
            # Without the rate term, which resistance() adds analytically.
            result = self._integrate(float(depth), self.REFERENCE_SPEED, None)
            static_force, _, _ = result.group(STATIC_TERMS)
            dynamic_force, _, _ = result.group(SPEED_SQUARED_TERMS)
            x_cp, z_cp = result.group_centre_of_pressure(STATIC_TERMS)
            row = [result.terms[n] for n in STATIC_TERMS]
            row += [result.terms[n] / reference_squared for n in SPEED_SQUARED_TERMS]
            row += [-static_force[2], -dynamic_force[2] / reference_squared]
            row = [value / depth**2 for value in row] + [x_cp, z_cp]
            rows.append(row)
        values = np.array(rows)
        static_count = len(STATIC_TERMS)
        first, second = values[0, :static_count].sum(), values[1, :static_count].sum()
        if first > 0.0 and second > 0.0:
            exponent = 2.0 + math.log(second / first) / log_step
            exponent = min(max(exponent, 1.0), 4.0)
        else:
            exponent = 2.0
        return _Table(depths, values, log_first, log_step, exponent)

    def _row(self, depth: float) -> list[float]:
        """Table row at ``depth`` (0 < depth <= H): forces [N], centre of pressure [m]."""
        table = self._table
        row = np.empty(table.values.shape[1])
        geometric_depth_table_row(
            table.values,
            float(table.depths[0]),
            table.log_first,
            table.log_step,
            table.small_depth_exponent,
            float(depth),
            row,
        )
        return row.tolist()

    def resistance(self, depth: float, speed: float, distance: float = 0.0) -> ShareResistance:
        """Share resistance at share depth ``depth`` [m] and forward speed ``speed`` [m/s].

        ``distance`` along the route [m] matters only to soils that vary along it.
        """
        if depth <= 0.0:
            return ShareResistance(0.0, 0.0, 0.0, 0.0)
        depth = min(depth, self.design_depth)
        row = self._row(depth)
        static_count = len(STATIC_TERMS)
        terms = dict(zip(STATIC_TERMS, row[:static_count], strict=True))
        speed_squared = max(speed, 0.0) ** 2
        dynamic = row[static_count : static_count + len(SPEED_SQUARED_TERMS)]
        for name, value in zip(SPEED_SQUARED_TERMS, dynamic, strict=True):
            terms[name] = value * speed_squared
        vertical_static, vertical_dynamic, x_cp, z_cp = row[-4:]
        rate = 0.0
        if self.dilatancy is not None:
            sand_thickness = np.interp(depth, self._table.depths, self._sand_thickness)
            sand_fraction = min(float(sand_thickness) / depth, 1.0)
            rate = sand_fraction * dilatancy_rate_force(
                depth,
                speed,
                self.dilatancy.permeability,
                self.water_depth,
                self.dilatancy.rate_coefficient,
                self.dilatancy.cavitation_coefficient,
            )
        terms["rate"] = rate
        static = sum(terms[n] for n in STATIC_TERMS)
        speed_terms = sum(terms[n] for n in SPEED_SQUARED_TERMS) + rate
        return ShareResistance(
            static=static,
            rate=speed_terms,
            vertical=vertical_static + vertical_dynamic * speed_squared,
            lateral_coefficient=self.lateral_resistance_ratio * static,
            centre_of_pressure=(x_cp, z_cp),
            terms={n: terms[n] for n in FORCE_TERMS},
        )
