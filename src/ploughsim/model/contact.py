r"""Point contact laws for skid shoes and the share heel.

Normal law (penalty with damping, no adhesion):

.. math:: N = \max\big(0,\; k\,\delta + c\,\min(\delta/\delta_c, 1)\,\dot\delta\big)
          \ \text{if}\ \delta > 0,\ \text{else}\ 0

with penetration :math:`\delta` along the surface normal [m]. The damping grows over
the first :math:`\delta_c` = 1 mm of penetration instead of switching on at first touch:
a damping force that jumps from zero to :math:`c\,|\dot\delta|` when a shoe point
touches down is a discontinuity the implicit solver cannot converge across when the point
sits at the surface (seen on sandwaves, where shoe points lift off and touch down every
wave). Steady contacts (a few mm deep, no penetration rate) are unaffected; the ramp is in
the spirit of Hunt & Crossley (1975), whose damping is proportional to penetration. Tangential law
(regularised, anisotropic Coulomb) in the contact's own axes (along and across the shoe):

.. math:: \mathbf F_t = -N\,\frac{(\mu_\parallel v_\parallel,\ \mu_\perp v_\perp)}
          {\sqrt{v_\parallel^2 + v_\perp^2 + v_\epsilon^2}}

which tends to :math:`\mu N` opposite the slip once the slip speed is well above the
regularisation speed :math:`v_\epsilon`, and to a stiff viscous law below it. The
regularisation replaces stick-slip; at plough speeds (0.03-0.3 m/s) with
:math:`v_\epsilon` = 5 mm/s the sliding force is within 0.2 % of :math:`\mu N`.

References: Johnson, K. L. (1985) *Contact Mechanics*; the penalty method as used in
multibody codes (e.g. Exudyn's contact elements, Gerstmayr 2023).
"""

from __future__ import annotations

from dataclasses import dataclass

from ploughsim.laws.contact import (  # noqa: F401  (re-exported: the law's constants)
    DAMPING_RAMP_DEPTH,
    FRICTION_REGULARISATION_SPEED,
    point_contact_law,
)


@dataclass(frozen=True)
class ContactResult:
    """One contact point's forces and power terms (world frame)."""

    normal_force: float  # N >= 0 [N]
    force: tuple[float, float, float]  # total contact force on the body [N]
    friction_force: tuple[float, float, float]  # tangential part [N]
    friction_power: float  # friction force dot slip velocity (<= 0) [W]
    damping_power: float  # normal damping force dot normal velocity, as dissipated (>= 0) [W]
    stored_energy: float  # 0.5 k delta^2 when in contact [J]


def point_contact(
    penetration: float,
    velocity: tuple[float, float, float],
    normal: tuple[float, float, float],
    along: tuple[float, float, float],
    stiffness: float,
    damping: float,
    friction_along: float,
    friction_across: float,
) -> ContactResult:
    """Penalty normal force and regularised Coulomb friction at one point.

    Parameters
    ----------
    penetration
        Depth of the point below the surface along the normal [m]; <= 0 means no contact.
    velocity
        World velocity of the body point [m/s] (the surface is at rest).
    normal
        Unit outward normal of the surface [-].
    along
        Unit vector of the shoe's long axis, tangent to the surface [-].
    stiffness, damping
        Normal penalty stiffness [N/m] and damping [N s/m].
    friction_along, friction_across
        Coulomb coefficients along and across the shoe [-].
    """
    normal_force, fx, fy, fz, tx, ty, tz, friction_power, damping_power, stored = point_contact_law(
        float(penetration),
        *(float(v) for v in velocity),
        *(float(n) for n in normal),
        *(float(a) for a in along),
        stiffness,
        damping,
        friction_along,
        friction_across,
    )
    return ContactResult(
        normal_force=normal_force,
        force=(fx, fy, fz),
        friction_force=(tx, ty, tz),
        friction_power=friction_power,
        damping_power=damping_power,
        stored_energy=stored,
    )


def rectangular_footing_stiffness(
    shear_modulus: float, poisson_ratio: float, length: float, width: float
) -> float:
    r"""Static vertical stiffness of a rigid rectangular footing on an elastic half-space [N/m].

    Gazetas (1991), Table 1 (surface footing):

    .. math:: K_z = \frac{2 G L}{1 - \nu}\,\big(0.73 + 1.54\,\chi^{0.75}\big),
              \qquad \chi = \frac{A_b}{4 L^2}

    with :math:`2L` the longer and :math:`2B` the shorter side, :math:`A_b = 4 L B`. It is
    the default bearing stiffness of the presets' heels: the heel is a footing of the
    share base's length and the heel's width on the trench floor. Assumptions: linear
    elastic soil with the shear modulus at the strain level of the bearing (well below
    the small-strain G0 for the settlements of tens of mm a plough heel sees); no
    embedment factor (the trench floor is a free surface behind the share).

    References: Gazetas, G. (1991) Formulas and charts for impedances of surface and
    embedded foundations. J. Geotech. Eng. 117(9), 1363-1381.

    Parameters
    ----------
    shear_modulus
        G [Pa].
    poisson_ratio
        nu [-], 0 <= nu < 0.5.
    length, width
        Plan dimensions of the footing [m] (either order).
    """
    half_long, half_short = 0.5 * max(length, width), 0.5 * min(length, width)
    ratio = half_long * half_short / half_long**2  # A_b / (4 L^2)
    return 2.0 * shear_modulus * half_long / (1.0 - poisson_ratio) * (0.73 + 1.54 * ratio**0.75)
