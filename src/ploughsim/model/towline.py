"""Towline force laws between the plough bridle point and the vessel tow point.

:class:`ElasticTowline` is a straight, tension-only elastic line; :class:`CatenaryTowline` is a
quasi-static elastic catenary with seabed contact solved with MoorPy, which
:class:`TabulatedCatenary` interpolates for use inside a time-integration loop.
World frame: x forward (tow direction), y to port, z up. SI units throughout.

References
----------
.. [1] H. M. Irvine, *Cable Structures*, MIT Press, 1981, ch. 1-2 (elastic catenary).
.. [2] M. Hall, S. Housner, S. Sirnivas, S. Wilson, *MoorPy: Quasi-Static Mooring Analysis in
   Python*, NREL, 2021, doi:10.11578/dc.20210726.1 (catenary after J. Jonkman's FAST v7).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import astuple, dataclass
from itertools import pairwise
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator

from ploughsim.laws.towline import elastic_tension_law, piecewise_cubic
from ploughsim.model.vectors import norm

Vector = NDArray[np.float64]


def _as_vector(value: ArrayLike) -> Vector:
    return np.asarray(value, dtype=float).reshape(3)


@runtime_checkable
class Towline(Protocol):
    """What the plough model and the co-simulation ask of every towline kind.

    Implemented by :class:`ElasticTowline` (rigid and elastic lines),
    :class:`CatenaryTowline`, :class:`TabulatedCatenary`, :class:`TabulatedCatenaryFamily`
    (quasi-static catenaries) and :class:`ploughsim.engine.coupled_towline.
    CoupledDynamicTowline` (MoorDyn). A new kind implements these two methods; positions
    [m] and velocities [m/s] are world vectors of the bridle and the vessel tow point.
    """

    def line_forces(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> tuple[Vector, Vector]:
        """World forces of the line on the plough and on the vessel [N]."""
        ...

    def stored_energy(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> float:
        """Energy the line stores that the energy audit counts [J] (0 if not tracked)."""
        ...


class ElasticTowline:
    r"""Straight, tension-only Kelvin-Voigt line between bridle point and vessel tow point.

    With chord :math:`\mathbf d = \mathbf p_{vessel} - \mathbf p_{bridle}`, stretch
    :math:`\delta = |\mathbf d| - L_0` and stretch rate
    :math:`\dot\delta = \mathbf d \cdot (\mathbf v_{vessel} - \mathbf v_{bridle})/|\mathbf d|
    - \dot L_0` (:math:`\dot L_0` the winch's payout rate, :meth:`set_unstretched_length`):

    .. math:: T = \max(0,\ (EA/L_0)\,\delta + c\,\dot\delta) \ \text{if}\ \delta > 0,
              \qquad T = 0 \ \text{otherwise.}

    Assumptions: massless, weightless, straight, no drag. Valid while line sag is negligible,
    i.e. tension much larger than the line's submerged weight.

    Parameters
    ----------
    unstretched_length : float
        Unstretched length :math:`L_0` [m], > 0.
    axial_stiffness : float
        Axial stiffness :math:`EA` [N], > 0.
    damping : float, optional
        Damping coefficient :math:`c` on the stretch rate [N s/m], >= 0.
    """

    def __init__(
        self, unstretched_length: float, axial_stiffness: float, damping: float = 0.0
    ) -> None:
        if unstretched_length <= 0 or axial_stiffness <= 0 or damping < 0:
            raise ValueError("need unstretched_length > 0, axial_stiffness > 0, damping >= 0")
        self.unstretched_length = float(unstretched_length)
        self.payout_rate = 0.0
        self.axial_stiffness = float(axial_stiffness)
        self.damping = float(damping)

    @property
    def stiffness(self) -> float:
        """Axial spring rate :math:`k = EA/L_0` [N/m]."""
        return self.axial_stiffness / self.unstretched_length

    @classmethod
    def from_damping_ratio(
        cls, unstretched_length: float, axial_stiffness: float, damping_ratio: float, mass: float
    ) -> ElasticTowline:
        r"""Line damped at a fraction of critical, :math:`c = 2\zeta\sqrt{(EA/L_0)\,m}`.

        ``damping_ratio`` is :math:`\zeta` [-]; ``mass`` [kg] is the mass the line oscillates
        against: the plough mass, or the reduced mass :math:`m_p m_v/(m_p + m_v)` when the
        vessel moves freely too. Other parameters as for the class.
        """
        critical = 2.0 * np.sqrt(axial_stiffness / unstretched_length * mass)
        return cls(unstretched_length, axial_stiffness, float(damping_ratio * critical))

    @classmethod
    def rigid(
        cls,
        length: float,
        reference_force: float = 1e6,
        stretch: float = 1e-4,
        damping: float = 0.0,
    ) -> ElasticTowline:
        r"""Near-inextensible line as a stiff penalty spring, :math:`EA = F_{ref}/\varepsilon`.

        ``reference_force`` [N] stretches the line by the relative strain ``stretch`` [-]. The
        defaults give EA = 1e10 N: 1 cm on a 100 m line at 1 MN (100 t), well below plough
        position tolerances, while staying finite so no constraint solver is needed. The price
        is an axial period :math:`2\pi\sqrt{m L_0/EA}` (0.11 s for 30 t on 100 m) that the
        integrator must resolve; add ``damping`` [N s/m] to kill the ringing.
        """
        return cls(length, reference_force / stretch, damping)

    def _chord(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> tuple[Vector, float]:
        chord = _as_vector(p_vessel) - _as_vector(p_bridle)
        return chord, float(norm(chord))

    def tension(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> float:
        """Line tension [N], >= 0, from end positions [m] and velocities [m/s]."""
        return self._law(p_bridle, v_bridle, p_vessel, v_vessel)[0]

    def _law(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> tuple[float, float, float, Vector]:
        """Tension [N], distance [m], stretch rate [m/s] and the chord bridle to vessel [m]."""
        chord = _as_vector(p_vessel) - _as_vector(p_bridle)
        closing = _as_vector(v_vessel) - _as_vector(v_bridle)
        tension, distance, rate = elastic_tension_law(
            *chord.tolist(),
            *closing.tolist(),
            self.stiffness,
            self.unstretched_length,
            self.damping,
            self.payout_rate,
        )
        return tension, distance, rate, chord

    def damping_power(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> float:
        r"""Power dissipated by the line's damping, :math:`c\,\dot\delta^2` when taut [W]."""
        if self.damping == 0.0:
            return 0.0
        tension, _, rate, _ = self._law(p_bridle, v_bridle, p_vessel, v_vessel)
        # the tension-only clamp: a line whose damping would push carries nothing
        return self.damping * rate**2 if tension > 0.0 else 0.0

    def force_on_plough(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> Vector:
        """World force on the plough at the bridle point [N], pointing toward the vessel."""
        tension, distance, _, chord = self._law(p_bridle, v_bridle, p_vessel, v_vessel)
        return tension * chord / distance if tension > 0.0 else np.zeros(3)

    def force_on_vessel(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> Vector:
        """World force on the vessel at the tow point [N], opposite to the plough force."""
        return -self.force_on_plough(p_bridle, v_bridle, p_vessel, v_vessel)

    def line_forces(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> tuple[Vector, Vector]:
        """World forces of the line on the plough and on the vessel [N] (every towline has it)."""
        on_plough = self.force_on_plough(p_bridle, v_bridle, p_vessel, v_vessel)
        return on_plough, -on_plough

    def set_unstretched_length(self, length: float, rate: float = 0.0) -> None:
        """Winch: set the unstretched length [m] and the payout rate [m/s] it changes at."""
        if not length > 0.0:
            raise ValueError(f"length must be > 0, got {length!r}")
        self.unstretched_length, self.payout_rate = float(length), float(rate)

    def stored_energy(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> float:
        r"""Elastic strain energy :math:`\tfrac12 (EA/L_0) \max(0, \delta)^2` [J].

        Damping is excluded: the work done by the damping term is dissipated, not stored.
        """
        stretch = self._chord(p_bridle, p_vessel)[1] - self.unstretched_length
        return 0.5 * self.stiffness * max(0.0, stretch) ** 2


@dataclass(frozen=True)
class CatenaryEndForces:
    """Tension components at both ends of a catenary towline, all >= 0 in practice.

    Vertical components follow the line tangent from plough to vessel (positive when the line
    rises): the line pulls the plough up by ``plough_vertical`` [N] and the vessel down by
    ``vessel_vertical`` [N], their difference being the weight of the suspended part.
    ``plough_horizontal`` and ``vessel_horizontal`` [N] pull the ends toward each other.
    ``seabed_length`` is the unstretched length lying on the seabed [m].
    """

    plough_horizontal: float
    plough_vertical: float
    vessel_horizontal: float
    vessel_vertical: float
    seabed_length: float


class _PlanarForces:
    """Maps in-plane catenary end forces onto world 3-vectors."""

    def end_forces(self, horizontal_span: float, vertical_span: float) -> CatenaryEndForces:
        raise NotImplementedError

    def _world_forces(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> tuple[Vector, Vector]:
        chord = _as_vector(p_vessel) - _as_vector(p_bridle)
        horizontal_distance = float(np.hypot(chord[0], chord[1]))
        forces = self.end_forces(horizontal_distance, float(chord[2]))
        # A vertical line has no horizontal direction; its horizontal tension is zero anyway.
        direction = np.zeros(3)
        if horizontal_distance > 0.0:
            direction[:2] = chord[:2] / horizontal_distance
        up = np.array([0.0, 0.0, 1.0])
        on_plough = forces.plough_horizontal * direction + forces.plough_vertical * up
        on_vessel = -forces.vessel_horizontal * direction - forces.vessel_vertical * up
        return on_plough, on_vessel

    def line_forces(
        self, p_bridle: ArrayLike, v_bridle: ArrayLike, p_vessel: ArrayLike, v_vessel: ArrayLike
    ) -> tuple[Vector, Vector]:
        """World forces on the plough and on the vessel [N]; quasi-static, so the end
        velocities [m/s] (the towline interface shared with the elastic and dynamic lines)
        are not used."""
        return self._world_forces(p_bridle, p_vessel)

    def stored_energy(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> float:
        """Not tracked: the quasi-static line's energy is outside the plough's audit [J]."""
        return 0.0

    def force_on_plough(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> Vector:
        """World force on the plough at the bridle point [N] from end positions [m]."""
        return self._world_forces(p_bridle, p_vessel)[0]

    def force_on_vessel(self, p_bridle: ArrayLike, p_vessel: ArrayLike) -> Vector:
        """World force on the vessel at the tow point [N] from end positions [m]."""
        return self._world_forces(p_bridle, p_vessel)[1]


class CatenaryTowline(_PlanarForces):
    r"""Quasi-static elastic catenary towline with seabed contact, solved by MoorPy [2]_.

    The suspended part follows Irvine's elastic catenary [1]_, with unstretched arc length
    :math:`s` measured from its lower end (touchdown point, or the plough if fully suspended)
    where the tension components are :math:`H` and :math:`V`:

    .. math::
        x(s) = \frac{H s}{EA} + \frac{H}{w}\left[\sinh^{-1}\frac{V + w s}{H}
               - \sinh^{-1}\frac{V}{H}\right], \quad
        z(s) = \frac{V s + w s^2/2}{EA} + \frac{H}{w}\left[\sqrt{1 + \left(
               \frac{V + w s}{H}\right)^2} - \sqrt{1 + \left(\frac{V}{H}\right)^2}\right]

    The grounded length :math:`L_b` is straight, with :math:`V = 0` at the plough, and loses
    horizontal tension to Coulomb friction: :math:`H_{plough} = \max(0, H - \mu w L_b)`.
    That friction direction presumes the grounded line slides toward the vessel, as in a
    steady tow.

    Assumptions: quasi-static (no line inertia), no drag, no current, line planar in the
    vertical plane through both ends, flat seabed level with the bridle point (MoorPy end A is
    the plough on the seabed, end B the vessel). Valid for a vessel end at or above the bridle
    and tow speeds low enough that drag on the line is small against its submerged weight.

    Parameters
    ----------
    length : float
        Unstretched length :math:`L` [m], > 0.
    submerged_weight_per_length : float
        Submerged weight per unit length :math:`w` [N/m], > 0.
    axial_stiffness : float
        Axial stiffness :math:`EA` [N], > 0.
    seabed_friction_coefficient : float, optional
        Coulomb friction coefficient :math:`\mu` of the grounded line on the seabed [-].
    """

    def __init__(
        self,
        length: float,
        submerged_weight_per_length: float,
        axial_stiffness: float,
        seabed_friction_coefficient: float = 0.0,
    ) -> None:
        if min(length, submerged_weight_per_length, axial_stiffness) <= 0:
            raise ValueError("need length, submerged_weight_per_length, axial_stiffness > 0")
        if seabed_friction_coefficient < 0:
            raise ValueError("seabed_friction_coefficient must be >= 0")
        self.length = float(length)
        self.submerged_weight_per_length = float(submerged_weight_per_length)
        self.axial_stiffness = float(axial_stiffness)
        self.seabed_friction_coefficient = float(seabed_friction_coefficient)

    def _solve(self, horizontal_span: float, vertical_span: float, nodes: int = 0) -> tuple:
        # MoorPy hits breakpoint() (a hang in batch runs) before raising on an end below the
        # seabed, so reject that geometry here.
        if not (horizontal_span >= 0.0 and vertical_span >= 0.0):
            raise ValueError(
                f"need the vessel end at or above the bridle: horizontal span "
                f"{horizontal_span} m, vertical span {vertical_span} m"
            )
        # imported on first use: MoorPy (and the matplotlib it loads, 0.5-1 s) is needed
        # only by catenary lines, not by every run and command that imports this module
        from moorpy.Catenary import catenary

        return catenary(
            horizontal_span,
            vertical_span,
            self.length,
            self.axial_stiffness,
            self.submerged_weight_per_length,
            CB=self.seabed_friction_coefficient,
            nNodes=max(nodes, 2),
            plots=1 if nodes else 0,
        )

    def end_forces(self, horizontal_span: float, vertical_span: float) -> CatenaryEndForces:
        """Solve for end forces given the vessel end's spans from the bridle [m]."""
        # MoorPy returns the forces the line exerts on ends A and B in its x (A to B), z (up)
        # plane, so end B's components are negated to get tension components.
        force_x_a, force_z_a, force_x_b, force_z_b, info = self._solve(
            horizontal_span, vertical_span
        )
        values = (force_x_a, force_z_a, -force_x_b, -force_z_b, info["LBot"])
        return CatenaryEndForces(*(float(value) for value in values))

    def profile(
        self, horizontal_span: float, vertical_span: float, n: int = 50
    ) -> tuple[Vector, Vector]:
        """Line shape: ``n`` node coordinates x (toward vessel), z (up) [m] from the bridle."""
        info = self._solve(horizontal_span, vertical_span, nodes=max(int(n), 2))[4]
        return np.asarray(info["X"], dtype=float), np.asarray(info["Z"], dtype=float)

    def tabulate(
        self,
        vertical_span: float,
        horizontal_span_range: tuple[float, float],
        n: int = 100,
        tolerance: float = 5e-4,
        vertical_span_tolerance: float | None = None,
    ) -> TabulatedCatenary:
        """Pre-solve end forces over horizontal span at one vertical span, adaptively.

        Starts from ``n`` even spans, adds a node at each kink (slack to taut, friction
        release, lift-off from the seabed), then halves every cell whose midpoint misses the
        direct solve by more than ``tolerance`` times the local vessel-end tension. Meant for
        ``vertical_span > 0``: at zero span with friction the taut tension grows as a square
        root of the overstretch, which converges slowly near slack.

        Parameters
        ----------
        vertical_span : float
            Height of the vessel tow point above the bridle point [m].
        horizontal_span_range : tuple of float
            (minimum, maximum) horizontal span [m].
        n : int, optional
            Number of initial, evenly spaced table points [-], >= 4.
        tolerance : float, optional
            Accepted midpoint error as a fraction of the line tension there [-].
        vertical_span_tolerance : float, optional
            Largest accepted mismatch of a queried vertical span [m]; forces err to first order
            in it. Default 1 % of ``vertical_span``, at least 1 cm.
        """
        low, high = (float(value) for value in horizontal_span_range)
        if not 0.0 <= low < high or n < 4:
            raise ValueError(f"need 0 <= min < max and n >= 4, got {horizontal_span_range}, {n}")
        if vertical_span_tolerance is None:
            vertical_span_tolerance = max(0.01 * vertical_span, 0.01)

        def solve(span: float) -> NDArray[np.float64]:
            return np.array(astuple(self.end_forces(span, vertical_span)))

        nodes = {float(span): solve(span) for span in np.linspace(low, high, int(n))}
        kinks = self._kinks(solve, nodes)
        nodes.update({kink: solve(kink) for kink in kinks})

        def build() -> TabulatedCatenary:
            spans = sorted(nodes)
            table = np.array([nodes[span] for span in spans])
            return TabulatedCatenary(vertical_span, spans, table, vertical_span_tolerance, kinks)

        # Every round rechecks all cells, because PCHIP node slopes depend on the neighbours,
        # so refining one cell changes the next; cached midpoint solves keep that cheap. 30
        # rounds shrink a cell a billionfold, ample for any line that is not effectively rigid.
        midpoint_solutions: dict[float, NDArray[np.float64]] = {}
        for _ in range(30):
            table, refined = build(), False
            for left, right in pairwise(sorted(nodes)):
                middle = 0.5 * (left + right)
                if middle not in midpoint_solutions:
                    midpoint_solutions[middle] = solve(middle)
                exact = midpoint_solutions[middle]
                error = np.max(np.abs(np.array(astuple(table.end_forces(middle)))[:4] - exact[:4]))
                if error > tolerance * np.hypot(exact[2], exact[3]):
                    nodes[middle], refined = exact, True
            if not refined:
                return table
        return build()

    @staticmethod
    def _kinks(solve: Callable[[float], NDArray[np.float64]], nodes: dict) -> list[float]:
        """Spans [m] where a force column switches on from exactly zero, found by bisection."""
        # Slack to taut, friction release and lift-off are kinks in the force curves; a table
        # node and a break between interpolation pieces at each keeps both sides accurate.
        spans = sorted(nodes)
        kinks: list[float] = []
        for column in range(4):
            for left, right in pairwise(spans):
                if not (nodes[left][column] <= 0.0 < nodes[right][column]):
                    continue
                off, on = left, right
                while on - off > 1e-9 * max(on, 1.0):
                    middle = 0.5 * (off + on)
                    off, on = (off, middle) if solve(middle)[column] > 0.0 else (middle, on)
                if off > left and all(abs(off - kink) > 1e-9 for kink in kinks):
                    kinks.append(off)
        return sorted(kinks)


class TabulatedCatenary(_PlanarForces):
    """Piecewise monotone cubic (PCHIP) interpolation of catenary end forces over span.

    Built by :meth:`CatenaryTowline.tabulate`; same force interface, no MoorPy call at run
    time. PCHIP keeps monotone table data monotone without overshoot; separate pieces between
    kinks stop it from rounding off the corners where a force component switches on.

    Parameters
    ----------
    vertical_span : float
        Tabulated vertical span [m].
    horizontal_spans : sequence of float
        Increasing table abscissae [m].
    table : ndarray, shape (len(horizontal_spans), 5)
        Rows of :class:`CatenaryEndForces` fields [N, N, N, N, m].
    vertical_span_tolerance : float
        Largest accepted mismatch of a queried vertical span [m].
    kinks : sequence of float, optional
        Table abscissae at which the interpolation is split into pieces [m].
    """

    def __init__(
        self,
        vertical_span: float,
        horizontal_spans: ArrayLike,
        table: NDArray[np.float64],
        vertical_span_tolerance: float,
        kinks: Sequence[float] = (),
    ) -> None:
        self.vertical_span = float(vertical_span)
        self.horizontal_spans = np.asarray(horizontal_spans, dtype=float)
        self.vertical_span_tolerance = float(vertical_span_tolerance)
        spans = self.horizontal_spans
        self._breaks = np.array([spans[0], *kinks, spans[-1]])
        pieces = [
            PchipInterpolator(spans[inside], table[inside], axis=0)
            for inside in ((spans >= a) & (spans <= b) for a, b in pairwise(self._breaks))
        ]
        # the pieces merged into one piecewise cubic for the compiled evaluation; a kink is
        # the first break of the piece after it, as the pieces' own search had it
        self._cubic_breaks = np.concatenate([pieces[0].x] + [p.x[1:] for p in pieces[1:]])
        self._cubic_coefficients = np.ascontiguousarray(
            np.concatenate([p.c for p in pieces], axis=1)
        )

    @property
    def horizontal_span_range(self) -> tuple[float, float]:
        """Tabulated (minimum, maximum) horizontal span [m]."""
        return float(self.horizontal_spans[0]), float(self.horizontal_spans[-1])

    def end_forces(
        self, horizontal_span: float, vertical_span: float | None = None
    ) -> CatenaryEndForces:
        """Interpolated end forces at a horizontal span [m], vertical span [m] only checked."""
        low, high = self.horizontal_span_range
        if not low <= horizontal_span <= high:
            raise ValueError(
                f"horizontal span {horizontal_span:.6g} m is outside the tabulated range "
                f"[{low:.6g}, {high:.6g}] m"
            )
        if vertical_span is not None and not (
            abs(vertical_span - self.vertical_span) <= self.vertical_span_tolerance
        ):
            raise ValueError(
                f"vertical span {vertical_span:.6g} m differs from the tabulated "
                f"{self.vertical_span:.6g} m by more than {self.vertical_span_tolerance:.3g} m"
            )
        values = np.empty(self._cubic_coefficients.shape[2])
        piecewise_cubic(
            self._cubic_breaks, self._cubic_coefficients, float(horizontal_span), values
        )
        return CatenaryEndForces(*values.tolist())


class TabulatedCatenaryFamily(_PlanarForces):
    r"""Catenary end forces tabulated over horizontal and vertical span (heave).

    One :class:`TabulatedCatenary` per vertical span on an even grid
    :math:`z_0 < z_1 < \dots`, interpolated linearly between the two levels bracketing the
    queried vertical span. The forces are smooth in the vertical span away from the kinks
    in the horizontal span (which each level keeps); linear interpolation errs by at most
    :math:`\Delta z^2 |\partial^2 F/\partial z^2| / 8`: for a taut line that is
    :math:`\Delta z^2 (EA/L)(h^2/L^2)/(8L)`, some 30 N for 250 m of 250 MN wire at a
    0.25 m spacing, against tensions of order 1 MN (checked against direct solves in
    ``tests/test_towline.py``).

    Parameters
    ----------
    levels : sequence of TabulatedCatenary
        Tables at increasing, evenly spaced vertical spans, all over the same horizontal
        span range; at least two.
    """

    def __init__(self, levels: Sequence[TabulatedCatenary]) -> None:
        if len(levels) < 2:
            raise ValueError("need at least two vertical-span levels")
        self.levels = list(levels)
        self.vertical_spans = np.array([level.vertical_span for level in self.levels])
        if np.any(np.diff(self.vertical_spans) <= 0.0):
            raise ValueError("vertical spans must increase")

    @property
    def horizontal_span_range(self) -> tuple[float, float]:
        """Tabulated (minimum, maximum) horizontal span [m], common to every level."""
        lows, highs = zip(*(level.horizontal_span_range for level in self.levels), strict=True)
        return max(lows), min(highs)

    @property
    def vertical_span_range(self) -> tuple[float, float]:
        """Tabulated (minimum, maximum) vertical span [m]."""
        return float(self.vertical_spans[0]), float(self.vertical_spans[-1])

    def end_forces(self, horizontal_span: float, vertical_span: float) -> CatenaryEndForces:
        """End forces at the spans [m], interpolated between the bracketing levels."""
        low, high = self.vertical_span_range
        if not low <= vertical_span <= high:
            raise ValueError(
                f"vertical span {vertical_span:.6g} m is outside the tabulated range "
                f"[{low:.6g}, {high:.6g}] m"
            )
        index = int(np.searchsorted(self.vertical_spans, vertical_span, side="right")) - 1
        index = min(max(index, 0), len(self.levels) - 2)
        below, above = self.levels[index], self.levels[index + 1]
        weight = (vertical_span - below.vertical_span) / (above.vertical_span - below.vertical_span)
        lower = np.array(astuple(below.end_forces(horizontal_span)))
        upper = np.array(astuple(above.end_forces(horizontal_span)))
        return CatenaryEndForces(*(float(value) for value in lower + weight * (upper - lower)))


def tabulate_catenary_family(
    towline: CatenaryTowline,
    vertical_span_range: tuple[float, float],
    horizontal_span_range: tuple[float, float],
    spacing: float = 0.25,
) -> TabulatedCatenaryFamily:
    """Tabulate ``towline`` on vertical levels at most ``spacing`` [m] apart.

    Parameters
    ----------
    towline : CatenaryTowline
        The line to tabulate.
    vertical_span_range : tuple of float
        (lowest, highest) height of the tow point above the bridle to cover [m].
    horizontal_span_range : tuple of float
        (minimum, maximum) horizontal span [m], for every level.
    spacing : float, optional
        Largest spacing of the levels [m].
    """
    low, high = (float(value) for value in vertical_span_range)
    if not high > low:
        raise ValueError(f"need lowest < highest vertical span, got {vertical_span_range}")
    count = max(2, int(np.ceil((high - low) / spacing)) + 1)
    return TabulatedCatenaryFamily(
        [
            towline.tabulate(float(level), horizontal_span_range, vertical_span_tolerance=0.0)
            for level in np.linspace(low, high, count)
        ]
    )
