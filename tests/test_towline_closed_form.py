r"""The MoorDyn towline against closed-form values that owe nothing to MoorDyn or MoorPy.

1. An elastic catenary hung between two fixed points in mid-water matches Irvine's
   closed-form extensible catenary [1]_: end tensions and mid-span sag within 1 %.
2. A towline suspended in water (no seabed contact) carries its own submerged weight: the
   vertical end forces add up to :math:`w L_0` within 0.5 %, with :math:`w` computed here
   from the mass per length and the displaced volume.

Both ends are held still and the line is *stepped* by MoorDyn for several seconds after its
stationary start-up solve (``initial_shape="relaxed"``, MoorDyn's own initial-condition
solver; not the MoorPy shape), so what is compared is MoorDyn's equilibrium of the
lumped-mass chain. The seabed (z = 0) is far below the lowest node in every case, which
each test checks.

References
----------
.. [1] H. M. Irvine, *Cable Structures*, MIT Press, 1981, §1.3 "The elastic catenary"
   (also H. M. Irvine, G. B. Sinclair, "The suspended elastic cable under the action of
   concentrated vertical loads", *Int. J. Solids Struct.* 12, 309-317, 1976).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from ploughsim.engine.moordyn_line import DynamicTowline

#: Gravity and sea-water density as the line is given them [m/s^2], [kg/m^3].
GRAVITY = 9.81
WATER_DENSITY = 1025.0
STILL = np.zeros(3)


def submerged_weight_per_length(mass_per_length: float, diameter: float) -> float:
    r"""Submerged weight per unstretched length :math:`w = (m - \rho\pi d^2/4)\,g` [N/m].

    ``mass_per_length`` [kg/m] in air, ``diameter`` [m] volume-equivalent.
    """
    return (mass_per_length - WATER_DENSITY * math.pi * diameter**2 / 4.0) * GRAVITY


class ElasticCatenary:
    r"""Irvine's closed-form elastic catenary between two fixed supports [1]_.

    A cable of unstretched length :math:`L_0` [m], axial stiffness :math:`EA` [N] and
    weight :math:`w` per *unstretched* length [N/m] hangs from support A at the origin to
    support B at span :math:`l` [m] and rise :math:`h` [m] (B above A for :math:`h > 0`),
    with no bending stiffness and Hooke's law :math:`T = EA\,\varepsilon`. With the
    Lagrangian coordinate :math:`s \in [0, L_0]` from A, the horizontal tension :math:`H`
    is constant and the vertical tension component (along increasing :math:`s`) is
    :math:`V(s) = V_A + w s`, :math:`T(s) = \sqrt{H^2 + V(s)^2}`. Integrating
    :math:`dx/ds = H/T + H/EA`, :math:`dz/ds = V/T + V/EA` gives

    .. math::

        x(s) &= \frac{H s}{EA} + \frac{H}{w}\left[\sinh^{-1}\frac{V_A + w s}{H}
                - \sinh^{-1}\frac{V_A}{H}\right], \\
        z(s) &= \frac{V_A s + w s^2/2}{EA} + \frac{1}{w}\left[\sqrt{H^2 + (V_A + w s)^2}
                - \sqrt{H^2 + V_A^2}\right],

    and the end conditions :math:`x(L_0) = l`, :math:`z(L_0) = h` are solved for
    :math:`H > 0` and :math:`V_A` with :func:`scipy.optimize.fsolve`. (Irvine writes the
    same equations with the vertical support reactions; :math:`-V_A` is the upward
    reaction at A and :math:`V_A + w L_0` the one at B.)

    Parameters
    ----------
    unstretched_length : float
        :math:`L_0` [m].
    axial_stiffness : float
        :math:`EA` [N].
    weight_per_length : float
        :math:`w` [N/m], submerged weight per unstretched length.
    span, rise : float
        Horizontal and vertical distance from A to B [m]; the chord must be shorter than
        :math:`L_0` (a slack cable).
    """

    def __init__(
        self,
        unstretched_length: float,
        axial_stiffness: float,
        weight_per_length: float,
        span: float,
        rise: float,
    ) -> None:
        self.unstretched_length = unstretched_length
        self.axial_stiffness = axial_stiffness
        self.weight_per_length = weight_per_length
        self.span = span
        self.rise = rise
        if math.hypot(span, rise) >= unstretched_length:
            raise ValueError("the chord must be shorter than the unstretched length")
        weight = weight_per_length * unstretched_length
        # First guess: the cable's weight for H, half of it hanging from A.
        guess = (weight, -weight / 2.0)
        solution, _, flag, message = fsolve(self._residual, guess, full_output=True, xtol=1e-13)
        if flag != 1:
            raise RuntimeError(f"elastic catenary not solved: {message}")
        self.horizontal_tension = abs(float(solution[0]))
        self.vertical_tension_at_a = float(solution[1])

    def position(self, s: float) -> tuple[float, float]:
        """Position (x, z) [m] of the material point at unstretched arc length ``s`` [m]."""
        horizontal, vertical_a = self.horizontal_tension, self.vertical_tension_at_a
        w, stiffness = self.weight_per_length, self.axial_stiffness
        vertical = vertical_a + w * s
        x = horizontal * s / stiffness + horizontal / w * (
            math.asinh(vertical / horizontal) - math.asinh(vertical_a / horizontal)
        )
        z = (vertical_a * s + w * s**2 / 2.0) / stiffness + (
            math.hypot(horizontal, vertical) - math.hypot(horizontal, vertical_a)
        ) / w
        return x, z

    def _residual(self, unknowns: np.ndarray) -> np.ndarray:
        horizontal, vertical_a = unknowns
        self.horizontal_tension, self.vertical_tension_at_a = abs(horizontal), vertical_a
        x, z = self.position(self.unstretched_length)
        return np.array([x - self.span, z - self.rise])

    @property
    def tension_at_a(self) -> float:
        r""":math:`T_A = \sqrt{H^2 + V_A^2}` [N]."""
        return math.hypot(self.horizontal_tension, self.vertical_tension_at_a)

    @property
    def tension_at_b(self) -> float:
        r""":math:`T_B = \sqrt{H^2 + (V_A + w L_0)^2}` [N]."""
        vertical_b = self.vertical_tension_at_a + self.weight_per_length * self.unstretched_length
        return math.hypot(self.horizontal_tension, vertical_b)

    @property
    def mid_span_sag(self) -> float:
        """Vertical distance from the chord down to the cable at x = span/2 [m]."""
        s = brentq(
            lambda arc: self.position(arc)[0] - self.span / 2.0, 0.0, self.unstretched_length
        )
        return self.rise / 2.0 - self.position(s)[1]


def mid_span_sag(nodes: np.ndarray) -> float:
    """Sag below the chord at half the span [m] of a node chain (x, z linear between nodes)."""
    start, end = nodes[0], nodes[-1]
    middle_x = (start[0] + end[0]) / 2.0
    return (start[2] + end[2]) / 2.0 - float(np.interp(middle_x, nodes[:, 0], nodes[:, 2]))


def settled_line(line: DynamicTowline, a, b, seconds: float, time_step: float = 0.01):
    """Initialise with end A at ``a`` (the MoorDyn plough end) and B at ``b``; step still."""
    line.initialise(b, a)
    for k in range(round(seconds / time_step)):
        line.step(k * time_step, time_step, b, STILL, a, STILL)
    return line


# ------------------------------------------------------------------ the reference itself
def test_closed_form_is_symmetric_between_level_supports() -> None:
    catenary = ElasticCatenary(100.0, 5e6, 400.0, 80.0, 0.0)
    assert catenary.vertical_tension_at_a == pytest.approx(-400.0 * 100.0 / 2.0, rel=1e-9)
    assert catenary.tension_at_a == pytest.approx(catenary.tension_at_b, rel=1e-9)


def test_closed_form_has_the_inextensible_catenary_length_when_stiff() -> None:
    """Classical relation of the inextensible catenary:
    :math:`\\sqrt{L_0^2 - h^2} = (2H/w)\\sinh(w l / 2H)`."""
    length, w, span, rise = 100.0, 400.0, 80.0, 20.0
    catenary = ElasticCatenary(length, 1e15, w, span, rise)
    horizontal = catenary.horizontal_tension
    assert math.sqrt(length**2 - rise**2) == pytest.approx(
        2.0 * horizontal / w * math.sinh(w * span / (2.0 * horizontal)), rel=1e-9
    )


def test_closed_form_stretch_is_the_integral_of_strain() -> None:
    """Stretched length from the solved shape equals :math:`L_0 + \\int T/EA\\,ds`."""
    catenary = ElasticCatenary(100.0, 2e6, 400.0, 80.0, 20.0)
    arcs = np.linspace(0.0, 100.0, 20001)
    points = np.array([catenary.position(s) for s in arcs])
    stretched = np.sum(np.hypot(*np.diff(points, axis=0).T))
    tension = np.hypot(catenary.horizontal_tension, catenary.vertical_tension_at_a + 400.0 * arcs)
    assert stretched == pytest.approx(100.0 + np.trapezoid(tension / 2e6, arcs), rel=1e-6)


# ------------------------------------------------------------------ MoorDyn against it
@pytest.mark.parametrize("segments", [20, 40])
def test_hanging_elastic_line_matches_the_closed_form_elastic_catenary(segments: int) -> None:
    """100 m of 76 mm rope, 66 kg/m (602 N/m submerged), with a soft EA of 2 MN (a strain
    of 2.0 to 2.6 %), from (0, 50) to (90, 70) m, the seabed 200 m down. The stretch
    matters: an inextensible cable of the same length would have a horizontal tension 13 %
    higher and 11 % less sag, so a line that MoorDyn did not stretch by its EA would fail."""
    length, diameter, mass, stiffness = 100.0, 0.076, 66.0, 2e6
    span, rise = 90.0, 20.0
    w = submerged_weight_per_length(mass, diameter)
    reference = ElasticCatenary(length, stiffness, w, span, rise)
    inextensible = ElasticCatenary(length, 1e15, w, span, rise)
    assert inextensible.horizontal_tension / reference.horizontal_tension > 1.1
    a, b = np.array([0.0, 0.0, 50.0]), np.array([span, 0.0, 50.0 + rise])
    line = DynamicTowline(length, diameter, mass, stiffness, segments=segments, water_depth=200.0)
    with settled_line(line, a, b, seconds=5.0):
        nodes = line.node_positions()
        assert nodes[:, 2].min() > 20.0  # 20 m clear of the seabed: no contact
        velocity_free = line.force_on_plough.copy()
        line.step(5.0, 0.01, b, STILL, a, STILL)
        assert line.force_on_plough == pytest.approx(velocity_free, rel=1e-4)  # at rest
        assert line.tension_at_plough == pytest.approx(reference.tension_at_a, rel=0.01)
        assert line.tension_at_vessel == pytest.approx(reference.tension_at_b, rel=0.01)
        assert line.force_on_plough[0] == pytest.approx(reference.horizontal_tension, rel=0.01)
        assert line.force_on_plough[2] == pytest.approx(reference.vertical_tension_at_a, rel=0.01)
        assert mid_span_sag(nodes) == pytest.approx(reference.mid_span_sag, rel=0.01)


@pytest.mark.parametrize(
    ("mass_per_length", "bridle_height", "vessel"),
    [
        (28.0, 20.0, (238.0, 55.0)),  # 229 N/m: a towing shape, lowest point 5 m up
        (66.0, 30.0, (238.0, 50.0)),  # 602 N/m, 135 kN horizontal pull, lowest point 7 m up
    ],
)
def test_suspended_towline_carries_the_submerged_weight_of_the_line(
    mass_per_length: float, bridle_height: float, vessel: tuple[float, float]
) -> None:
    """250 m of 76 mm wire, EA 250 MN, 30 segments, in 60 m of water."""
    length, diameter = 250.0, 0.076
    w = submerged_weight_per_length(mass_per_length, diameter)
    a = np.array([0.0, 0.0, bridle_height])
    b = np.array([vessel[0], 0.0, vessel[1]])
    line = DynamicTowline(length, diameter, mass_per_length, 2.5e8, segments=30, water_depth=60.0)
    with settled_line(line, a, b, seconds=3.0):
        assert line.node_positions()[:, 2].min() > 3.0  # suspended: off the seabed
        carried = line.force_on_plough[2] + line.force_on_vessel[2]
        assert -carried == pytest.approx(w * length, rel=0.005)
        # horizontal balance too: the ends pull equally and oppositely
        assert line.force_on_plough[0] == pytest.approx(-line.force_on_vessel[0], rel=0.005)
