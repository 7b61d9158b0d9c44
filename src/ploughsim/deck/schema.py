"""The scenario deck: pydantic models of every section, in SI units.

Frames: world x along the nominal tow direction, y to port, z up. The plough body frame
has its origin at the share tip (the lowest, foremost point of the cutting edge), x
forward along the share base, z up; at zero pitch the share base is horizontal. Every
point of the plough is given in that frame [m]. The starboard skid mirrors the port skid
(y -> -y), as do the steering cylinders.

Unknown keys are errors; every range is stated where it is checked. Values are SI after
loading (angles in radians).
"""

from __future__ import annotations

import math
from pathlib import PurePath, PureWindowsPath
from typing import Annotated, Literal

from pydantic import AliasChoices, Field, field_validator, model_validator

from ploughsim.deck.control_schema import DepthControl, Route, SteeringControl, check_waypoints
from ploughsim.deck.quantities import (
    Coefficient,
    Damping,
    Density,
    Duration,
    Force,
    FrictionCoefficient,
    Inertia,
    Length,
    Mass,
    Permeability,
    Point,
    Pressure,
    Stiffness,
    UnitWeight,
    Velocity,
    angle,
    quantity,
)
from ploughsim.deck.seabed_schema import SeabedSection
from ploughsim.deck.section import KeyProblem, Section
from ploughsim.deck.soil_profile_schema import SoilProfileSection

#: Largest ratio of share height to share width, or of width to height [-]: real shares
#: are within about 1:10; far beyond, the generated surface degenerates.
MAXIMUM_SHARE_ASPECT = 100.0


class Body(Section):
    """Plough body: beam, share and mouldboards, rigidly joined."""

    mass: Mass = Field(description="mass in air [kg]")
    centre_of_gravity: Point = Field(description="centre of gravity, body frame [m]")
    inertia: Inertia = Field(description="principal moments of inertia about the CG [kg m2]")
    tow_point: Point = Field(description="tow bridle apex, where the towline attaches [m]")


class Mouldboard(Section):
    r"""Mouldboards above the share: contour lines swept along a parabolic derived curve.

    Seed Section 2.1 (after Gong et al. 2012): horizontal contour lines at side angle
    :math:`\alpha(z') = \alpha_0 + (\alpha_1 - \alpha_0)(z'/h_m)^p` to the backward tow
    direction pass through the derived curve
    :math:`z = u \tan\varepsilon + u^2 (\tan\varepsilon_1 - \tan\varepsilon)/(2l)`,
    :math:`\varepsilon_1 = \varepsilon + \Delta\varepsilon`
    (u backward from the top of the share), up to the inversion height :math:`h_m`.
    See :mod:`ploughsim.share.geometry`.
    """

    initial_side_angle: angle(1.0, 90.0) = Field(  # type: ignore[valid-type]
        description="alpha_0, side angle of the lowest contour line [rad]"
    )
    final_side_angle: angle(1.0, 90.0) = Field(  # type: ignore[valid-type]
        description="alpha_1, side angle of the top contour line [rad]"
    )
    side_angle_exponent: quantity("dimensionless", ge=0.5, le=3.0) = Field(  # type: ignore[valid-type]
        default=1.0, description="p, shape of the side-angle law over height [-]"
    )
    lift_angle: angle(5.0, 80.0) = Field(  # type: ignore[valid-type]
        description="epsilon, tangent angle of the derived curve at its start [rad]"
    )
    lift_angle_variation: angle(-75.0, 80.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="Delta epsilon, change of the tangent angle along the curve [rad]"
    )
    derived_curve_length: Length = Field(description="l, horizontal span of the derived curve [m]")
    inversion_height: Length = Field(description="h_m, height the soil is lifted [m]")
    span: Length = Field(description="lateral extent of each mouldboard's contour lines [m]")


class Share(Section):
    """Share geometry used by the soil models and for the depth limits.

    The share surface (seed Section 2.1) is a flat central part of width ``width`` rising
    at the penetration angle a, plus two wings whose cutting edges rise at the side angle
    c in the y-z plane and sweep back by ``edge_sweep_angle`` b in plan; ``height`` is
    the trenching depth H the surface spans. See :mod:`ploughsim.share.geometry`.
    """

    width: Length = Field(description="share base width b0 [m]")
    height: Length = Field(description="height of the share face: deepest cut possible [m]")
    penetration_angle: angle(5.0, 85.0) = Field(  # type: ignore[valid-type]
        description="rake angle a of the share face from horizontal [rad]"
    )
    base_length: Length = Field(description="share tip to heel along the base [m]")
    side_angle: angle(10.0, 90.0) = Field(  # type: ignore[valid-type]
        default=0.5235987755982988,
        description="c, trench side-wall angle from horizontal; 90 deg: no wings [rad]",
    )
    edge_sweep_angle: angle(0.0, 60.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="b, sweep-back of the wing cutting edges in plan [rad]"
    )
    mouldboard: Mouldboard | None = Field(
        default=None, description="mouldboards, if fitted; false removes a preset's"
    )

    @field_validator("mouldboard", mode="before")
    @classmethod
    def _no_mouldboard(cls, value: object) -> object:
        # TOML has no null: `mouldboard = false` is how a deck takes out a preset's boards.
        return None if value is False else value

    @model_validator(mode="after")
    def _proportionate(self) -> Share:
        # The surface degenerates when one dimension dwarfs the other; the geometry would
        # then blame the smaller (normal) one, so the outsized key is named here.
        sizes = {"height": self.height, "width": self.width}
        larger, smaller = sorted(sizes, key=sizes.__getitem__, reverse=True)
        if sizes[larger] > MAXIMUM_SHARE_ASPECT * sizes[smaller]:
            raise KeyProblem(
                larger,
                f"must be at most {MAXIMUM_SHARE_ASPECT:g} x {smaller} "
                f"({MAXIMUM_SHARE_ASPECT * sizes[smaller]:g} m for a {smaller} of "
                f"{sizes[smaller]:g} m), got {sizes[larger]:.4g} m",
            )
        return self


class Heel(Section):
    """Heel and share base bearing on the trench floor cut by the share tip."""

    width: Length = Field(description="width over which the heel contact points are spread [m]")
    contact_points: int = Field(ge=1, le=9, description="number of contact points (1: a point)")
    contact_stiffness: Stiffness = Field(description="total normal penalty stiffness [N/m]")
    contact_damping: Damping = Field(description="total normal damping [N s/m]")
    friction_coefficient: FrictionCoefficient = Field(description="Coulomb coefficient [-]")


class Skids(Section):
    """Front skids on arms hinged to the steering frame, set by depth cylinders.

    Positions are for the port skid; the starboard one mirrors it. Offsets marked
    'relative to the hinge' are in body axes with the arm at its reference angle (the
    angle at which it is drawn, arm rotation zero).
    """

    hinge: Point = Field(description="port skid-arm hinge, body frame [m]")
    shoe: Point = Field(description="shoe contact centre relative to the hinge [m]")
    shoe_length: Length = Field(description="length of the shoe along x [m]")
    shoe_width: Length = Field(description="width of the shoe along y [m]")
    shoe_contact_points: int = Field(ge=1, le=9, description="contact points per shoe")
    arm_mass: Mass = Field(description="mass of one arm without its shoe [kg]")
    arm_centre_of_gravity: Point = Field(description="arm CG relative to the hinge [m]")
    arm_inertia: Inertia = Field(description="arm principal inertia about its CG [kg m2]")
    shoe_mount: Literal["pivot", "rigid"] = Field(
        default="pivot",
        description="pivot: the shoe pitches on a transverse pin at the arm's end, within "
        "shoe_pitch_limits; rigid: the shoe is welded to the arm",
    )
    shoe_pitch_limits: tuple[angle(-60.0, 0.0), angle(0.0, 60.0)] = Field(  # type: ignore[valid-type]
        default=(-math.radians(45.0), math.radians(45.0)),
        description="stops of the shoe's pitch on its pin relative to the arm, nose down "
        "positive; the default +/-45 deg covers the arm's swing over the presets' "
        "reachable depths (-15 to +36 deg on the pipeline plough) plus a sandwave "
        "flank [rad]",
    )
    shoe_pin_height: quantity("length", ge=0.0) = Field(  # type: ignore[valid-type]
        default=0.0,
        description="height of the shoe pin above the sole; 0 puts it in the sole plane at "
        "the shoe centre, where the friction has no moment about it [m]",
    )
    shoe_mass: Mass = Field(description="mass of one shoe; its CG is on the pin axis [kg]")
    shoe_inertia: Inertia | None = Field(
        default=None,
        description="shoe principal inertia about its CG; default a uniform plate of "
        "shoe_length x shoe_width [kg m2]",
    )
    cylinder_body_pin: Point = Field(description="depth-cylinder pin on the frame, rel. hinge")
    cylinder_arm_pin: Point = Field(description="depth-cylinder pin on the arm, rel. hinge")
    cylinder_stiffness: Stiffness = Field(description="hydraulic stiffness of a cylinder [N/m]")
    cylinder_damping: Damping = Field(description="cylinder damping [N s/m]")
    cylinder_minimum_length: Length = Field(description="closed length of the cylinder [m]")
    cylinder_maximum_length: Length = Field(description="extended length of the cylinder [m]")
    contact_stiffness: Stiffness = Field(description="normal stiffness of one shoe [N/m]")
    contact_damping: Damping = Field(description="normal damping of one shoe [N s/m]")
    friction_coefficient: FrictionCoefficient = Field(description="along the shoe [-]")
    lateral_friction_coefficient: FrictionCoefficient = Field(description="across the shoe [-]")

    @model_validator(mode="after")
    def _cylinder_range(self) -> Skids:
        if self.cylinder_maximum_length <= self.cylinder_minimum_length:
            raise ValueError(
                "cylinder_maximum_length must be greater than cylinder_minimum_length "
                f"({self.cylinder_minimum_length:g} m)"
            )
        if self.hinge[1] <= 0.0:
            raise ValueError("hinge y must be greater than 0 (the port skid; starboard mirrors)")
        if self.shoe_mount == "pivot" and self.shoe_contact_points == 1 and self.shoe_pin_height:
            # a single point below a pin is an inverted pendulum under its own bearing force
            raise ValueError(
                "a pivoting shoe with shoe_contact_points = 1 needs shoe_pin_height = 0 "
                f"(a single point below the pin is unstable), got {self.shoe_pin_height:g} m"
            )
        return self


class Steering(Section):
    """Steering frame carrying the skid hinges, yawing about a vertical pivot."""

    pivot: Point = Field(description="vertical pivot axis position, body frame [m]")
    frame_mass: Mass = Field(description="steering frame mass [kg]")
    frame_centre_of_gravity: Point = Field(description="frame CG, body frame [m]")
    frame_inertia: Inertia = Field(description="frame principal inertia about its CG [kg m2]")
    cylinder_body_pin: Point = Field(description="port steering-cylinder pin on the body [m]")
    cylinder_frame_pin: Point = Field(description="port steering-cylinder pin on the frame [m]")
    cylinder_stiffness: Stiffness = Field(description="hydraulic stiffness [N/m]")
    cylinder_damping: Damping = Field(description="damping [N s/m]")
    maximum_angle: angle(0.0, 45.0) = Field(  # type: ignore[valid-type]
        description="largest steering angle either way [rad]"
    )


class Plough(Section):
    """The whole plough; ``preset`` names the data file the other keys override."""

    preset: str | None = Field(default=None, description="name of a plough preset")
    description: str = Field(default="", description="free text, from the preset")
    sources: tuple[str, ...] = Field(default=(), description="where the numbers come from")
    effective_density: Density = Field(
        description="mass over displaced volume, for buoyancy (7850 for solid steel) [kg/m3]"
    )
    rated_tow_force: Force | None = Field(
        default=None,
        description="largest tow force the plough is built for (structural rating) [N]",
    )
    body: Body
    share: Share
    heel: Heel
    skids: Skids
    steering: Steering


class _SoilLawSection(Section):
    """Base of the soil law sections: the keys every law has besides its own."""

    along_track: tuple[AlongTrackSoil, ...] = Field(
        default=(),
        description="[[soil.along_track]]: other soils from a share-tip x on, in steps "
        "(this section holds before the first)",
    )

    @model_validator(mode="after")
    def _along_track_in_order(self) -> _SoilLawSection:
        for index, entry in enumerate(self.along_track):
            if entry.soil.along_track:
                raise KeyProblem(
                    f"along_track[{index}].soil.along_track",
                    "an along-track soil has no along_track of its own",
                )
            if index and entry.start <= self.along_track[index - 1].start:
                raise KeyProblem(
                    f"along_track[{index}].start",
                    f"must be greater than along_track[{index - 1}].start "
                    f"({self.along_track[index - 1].start:g} m), got {entry.start:g} m",
                )
        return self


class SandCathieWintgens(_SoilLawSection):
    r"""Calibrated sand model of the Cathie & Wintgens (2001) form.

    :math:`F = G_s \gamma' D^3 + (1/F_{Darcy} + 1/F_{cap})^{-1}`; the friction term
    :math:`\mu W` is not a soil input here: it arises from the skid and heel contacts.
    """

    model: Literal["sand_cathie_wintgens"] = "sand_cathie_wintgens"
    preset: str | None = None
    description: str = ""
    sources: tuple[str, ...] = ()
    submerged_unit_weight: UnitWeight = Field(description="buoyant unit weight gamma' [N/m3]")
    dry_unit_weight: UnitWeight = Field(description="dry unit weight, used onshore [N/m3]")
    static_coefficient: Coefficient = Field(description="G_s [-]")
    rate_coefficient: Coefficient = Field(description="G_d [-]")
    cavitation_coefficient: Coefficient = Field(description="G_cav [-]")
    permeability: Permeability = Field(description="k [m/s]")
    vertical_force_ratio: quantity("dimensionless", ge=-1.0, le=2.0) = Field(  # type: ignore[valid-type]
        description="downward share force over horizontal share force [-]"
    )
    lateral_resistance_ratio: Coefficient = Field(
        description="sideways share resistance over static forward resistance [-]"
    )


class ClayUndrained(_SoilLawSection):
    r"""Undrained clay model: :math:`F = G_c s_u D^2 (1 + \lambda \log_{10}(V/V_{ref}))`."""

    model: Literal["clay_undrained"] = "clay_undrained"
    preset: str | None = None
    description: str = ""
    sources: tuple[str, ...] = ()
    submerged_unit_weight: UnitWeight = Field(description="buoyant unit weight [N/m3]")
    dry_unit_weight: UnitWeight = Field(description="bulk unit weight, used onshore [N/m3]")
    undrained_shear_strength: quantity("pressure", gt=0.0, le=600e3) = Field(  # type: ignore[valid-type]
        description="s_u [Pa]"
    )
    clay_coefficient: Coefficient = Field(description="G_c [-]")
    rate_factor_per_log_cycle: quantity("dimensionless", ge=0.0, le=0.5) = Field(  # type: ignore[valid-type]
        description="lambda, fractional rise of s_u per tenfold speed [-]"
    )
    reference_velocity: Velocity = Field(description="V_ref at which the rate factor is 1 [m/s]")
    vertical_force_ratio: quantity("dimensionless", ge=-1.0, le=2.0) = Field(  # type: ignore[valid-type]
        description="downward share force over horizontal share force [-]"
    )
    lateral_resistance_ratio: Coefficient = Field(description="sideways over forward [-]")


class WedgeMechanics(_SoilLawSection):
    r"""Passive soil resistance integrated over the share and mouldboard surface.

    Reece's earth-moving equation with McKyes-Ali factors per strip of the cut trench,
    minimised over the rupture angle, with Godwin-Spoor side crescents, the soil lifted
    and turned by the mouldboards, and optionally the saturated-sand rate term of the
    calibrated model as an add-on. See :mod:`ploughsim.soil.wedge_model`.

    A uniform soil is given by ``kind`` and its properties; a ``profile`` (layers or CPT,
    optionally per route station) replaces them when present.
    """

    model: Literal["wedge_mechanics"] = "wedge_mechanics"
    preset: str | None = None
    description: str = ""
    sources: tuple[str, ...] = ()
    kind: Literal["sand", "clay"] | None = Field(
        default=None, description="drained sand or undrained clay (uniform soil)"
    )
    submerged_unit_weight: UnitWeight | None = Field(
        default=None, description="buoyant unit weight gamma' (uniform soil) [N/m3]"
    )
    dry_unit_weight: UnitWeight | None = Field(
        default=None, description="bulk unit weight, used onshore (uniform soil) [N/m3]"
    )
    friction_angle: angle(0.0, 50.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="operative friction angle phi' (sand) [rad]"
    )
    interface_friction_angle: angle(0.0, 50.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="soil-steel friction angle delta, at most phi' [rad]"
    )
    undrained_shear_strength: quantity("pressure", ge=0.0, le=600e3) = Field(  # type: ignore[valid-type]
        default=0.0, description="s_u (clay) [Pa]"
    )
    adhesion_factor: quantity("dimensionless", ge=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.5, description="soil-steel adhesion over s_u (clay) [-]"
    )
    permeability: Permeability = Field(default=1e-4, description="k, for the rate term [m/s]")
    rate_coefficient: Coefficient = Field(
        default=0.0, description="G_d of the saturated-sand rate add-on; 0 switches it off [-]"
    )
    cavitation_coefficient: Coefficient = Field(default=0.5, description="G_cav [-]")
    surcharge: Pressure = Field(default=0.0, description="q on the seabed ahead (spoil) [Pa]")
    side_crescents: bool = Field(
        default=True, description="add the Godwin-Spoor side crescents at vertical cut edges"
    )
    lateral_resistance_ratio: Coefficient = Field(
        default=1.0, description="sideways share resistance over static forward resistance [-]"
    )
    strip_count: int = Field(default=24, ge=4, le=400, description="strips across the trench")
    profile: SoilProfileSection | None = Field(
        default=None, description="layered or CPT-derived soil; replaces the uniform values"
    )

    @model_validator(mode="after")
    def _consistent_kind(self) -> WedgeMechanics:
        if self.profile is not None:
            return self
        for key in ("kind", "submerged_unit_weight", "dry_unit_weight"):
            if getattr(self, key) is None:
                raise ValueError(f"{key} is needed for a uniform soil (or give a profile)")
        if self.kind == "sand":
            if self.friction_angle <= 0.0:
                raise ValueError("friction_angle must be greater than 0 deg for kind = 'sand'")
            if self.interface_friction_angle > self.friction_angle:
                raise ValueError(
                    "interface_friction_angle must not exceed friction_angle "
                    f"({math.degrees(self.friction_angle):.4g} deg)"
                )
        elif self.undrained_shear_strength <= 0.0:
            raise ValueError(
                "undrained_shear_strength must be greater than 0 Pa for kind = 'clay' "
                "(allowed up to 600 kPa)"
            )
        return self


Soil = Annotated[SandCathieWintgens | ClayUndrained | WedgeMechanics, Field(discriminator="model")]


class AlongTrackSoil(Section):
    """One ``[[soil.along_track]]`` entry: a soil that holds from the share tip's x
    ``start`` on, to the next entry's start (:mod:`ploughsim.soil.along_track`); any law,
    presets allowed (``soil = { preset = "firm-clay" }``)."""

    start: quantity("length", ge=-1.0e6, le=1.0e7) = Field(  # type: ignore[valid-type]
        description="share-tip x from which this soil holds, in the run's frame [m]"
    )
    soil: Soil


for _law in (SandCathieWintgens, ClayUndrained, WedgeMechanics):
    _law.model_rebuild()


#: The seabed section: water, planes, sandwave trains, features, bathymetry
#: (:mod:`ploughsim.deck.seabed_schema`).
Seabed = SeabedSection


#: Winch length limits when the deck gives none, as fractions of the towline length [-].
DEFAULT_WINCH_LIMITS = (0.8, 1.5)


class Winch(Section):
    r"""``[towline.winch]``: payout and haul-in of towline length during a run, with render.

    The winch pays out at the scheduled rate (negative: hauls in), interpolated linearly in
    time between the ``payout_schedule`` points and held beyond them. Above
    ``render_tension`` (at the vessel end) the winch renders: it pays out at up to
    ``render_speed``, reached over a tension band of ``render_band`` times the render
    tension, so that the tension is held near the render level instead of rising without
    bound (snatch loads). The length stays within [``minimum_length``, ``maximum_length``].
    See :mod:`ploughsim.model.winch`.
    """

    payout_schedule: tuple[tuple[float, float], ...] = Field(
        default=((0.0, 0.0),),
        description="[[time s, payout rate m/s], ...]: positive pays out, negative hauls in",
    )
    render_tension: Force | None = Field(
        default=None, description="vessel-end tension above which the winch renders [N]"
    )
    render_speed: quantity("velocity", gt=0.0, le=5.0) = Field(  # type: ignore[valid-type]
        default=0.5, description="largest payout speed while rendering, up to 5 m/s [m/s]"
    )
    render_band: quantity("dimensionless", gt=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.05, description="tension band, over the render tension, to full speed [-]"
    )
    minimum_length: Length | None = Field(
        default=None, description="shortest length hauled in to (default 0.8 x length) [m]"
    )
    maximum_length: Length | None = Field(
        default=None, description="longest length paid out to (default 1.5 x length) [m]"
    )

    def length_limits(self, length: float) -> tuple[float, float]:
        """(shortest, longest) unstretched length [m] for a towline of ``length`` [m]."""
        return (
            self.minimum_length or DEFAULT_WINCH_LIMITS[0] * length,
            self.maximum_length or DEFAULT_WINCH_LIMITS[1] * length,
        )

    @field_validator("payout_schedule")
    @classmethod
    def _increasing_times(cls, points):
        if not points:
            raise ValueError("needs at least one [time, rate] point")
        times = [time for time, _ in points]
        if times[0] < 0.0 or any(b <= a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("times must start at or after 0 s and increase strictly")
        if any(abs(rate) > 5.0 for _, rate in points):
            raise ValueError("payout rates must be within +/- 5 m/s")
        return points


#: Longest towline accepted [m]: three times the deepest ocean, with margin.
MAXIMUM_TOWLINE_LENGTH = 20_000.0


class Towline(Section):
    """Towline between the plough bridle and the vessel tow point."""

    kind: Literal["rigid", "elastic", "catenary", "dynamic"] = Field(
        description="rigid, elastic (straight spring), catenary (quasi-static, MoorPy) or "
        "dynamic (lumped-mass line, MoorDyn; starts from the catenary)"
    )
    length: quantity("length", gt=0.0, le=MAXIMUM_TOWLINE_LENGTH) = Field(  # type: ignore[valid-type]
        description="unstretched length, up to 20 km [m]"
    )
    axial_stiffness: Force | None = Field(default=None, description="EA [N]")
    damping: Damping = Field(default=0.0, description="axial damping [N s/m]")
    submerged_weight_per_length: quantity("force_per_length", ge=0.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="w for the catenary [N/m]"
    )
    seabed_friction_coefficient: FrictionCoefficient = Field(default=0.0, description="[-]")
    diameter: Length | None = Field(default=None, description="wire diameter (dynamic) [m]")
    mass_per_length: quantity("mass_per_length", gt=0.0) | None = Field(  # type: ignore[valid-type]
        default=None, description="mass per length in air (dynamic) [kg/m]"
    )
    segments: int = Field(default=40, ge=4, le=400, description="segments of the dynamic line")
    normal_drag_coefficient: quantity("dimensionless", ge=0.0, le=5.0) = 1.2  # type: ignore[valid-type]
    tangential_drag_coefficient: quantity("dimensionless", ge=0.0, le=1.0) = 0.008  # type: ignore[valid-type]
    normal_added_mass_coefficient: quantity("dimensionless", ge=0.0, le=5.0) = 1.0  # type: ignore[valid-type]
    winch: Winch | None = Field(default=None, description="payout, haul-in and render")
    moordyn_output: str | None = Field(
        default=None,
        description="folder (relative to the deck) for MoorDyn's own input file, log and line "
        "outputs, with its console messages shown (dynamic); default: MoorDyn stays quiet",
    )

    @model_validator(mode="after")
    def _dynamic_needs_the_wire(self) -> Towline:
        if self.kind == "dynamic":
            for key in ("diameter", "mass_per_length", "axial_stiffness"):
                if getattr(self, key) is None:
                    raise ValueError(f"{key} is required for kind = 'dynamic'")
        return self

    @model_validator(mode="after")
    def _needs_stiffness(self) -> Towline:
        if self.kind in ("elastic", "catenary") and self.axial_stiffness is None:
            raise ValueError(f"axial_stiffness (EA, > 0 N) is required for kind = {self.kind!r}")
        if self.kind == "catenary" and self.submerged_weight_per_length <= 0.0:
            raise ValueError(
                "submerged_weight_per_length must be greater than 0 N/m for a catenary"
            )
        return self


class Vessel(Section):
    """Tow vessel (or onshore winch/tractor) and the motion of its tow point.

    The tow point runs at ``speed`` on a straight heading or along ``route``; regular heave
    and a measured or computed motion time series (``motion_file``) are added to that track.
    With ``bollard_pull`` the vessel slows when the towline's pull reaches what it can hold
    (:mod:`ploughsim.vessel`).
    """

    speed: quantity("velocity", gt=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        description="tow speed, up to 1 m/s (3600 m/h) [m/s]"
    )
    tow_point_height: quantity("length", ge=0.0) = Field(  # type: ignore[valid-type]
        description="tow point height: offshore above the datum z = 0 (the seabed at the "
        "origin); onshore above the ground at the winch [m]"
    )
    route: tuple[tuple[float, float], ...] | None = Field(
        default=None, description="vessel track waypoints [[x, y], ...]; none: straight on"
    )
    turn_radius: quantity("length", ge=0.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="radius of the vessel's turns at the route corners [m]"
    )

    heave_amplitude: quantity("length", ge=0.0, le=20.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="regular heave of the tow point, amplitude [m]"
    )
    heave_period: quantity("time", gt=0.0, le=60.0) = Field(  # type: ignore[valid-type]
        default=8.0, description="regular heave period [s]"
    )
    motion_file: str | None = Field(
        default=None,
        description="CSV time series of the tow point's motion about its track: time and any "
        "of surge, sway, heave (units in brackets), relative to the deck",
    )
    bollard_pull: Force | None = Field(
        default=None,
        description="largest horizontal pull the vessel can hold; above it the vessel slows [N]",
    )
    mass: Mass = Field(
        default=5.0e6, description="vessel mass with surge added mass (bollard-pull drive) [kg]"
    )
    speed_response_time: quantity("time", gt=0.0, le=600.0) = Field(  # type: ignore[valid-type]
        default=20.0, description="time constant of the vessel's speed keeping [s]"
    )

    @field_validator("motion_file")
    @classmethod
    def _csv_motion(cls, file):
        if file is not None and not file.lower().endswith(".csv"):
            raise ValueError(f"must be a .csv file, got {file!r}")
        return file

    @field_validator("route")
    @classmethod
    def _valid_route(cls, points):
        return None if points is None else check_waypoints(points)


class Control(Section):
    """Target trench depth and the steering command, and the controllers that act on them.

    See :mod:`ploughsim.deck.control_schema` for ``depth`` and ``steering``.
    """

    target_depth: Length = Field(description="share depth the depth cylinders are set for [m]")
    steering_angle: angle(-45.0, 45.0) = Field(  # type: ignore[valid-type]
        default=0.0, description="commanded steering-frame angle, port positive [rad]"
    )
    depth: DepthControl = DepthControl()
    steering: SteeringControl = SteeringControl()


#: Most time steps a run may take: 11.6 days at 10 ms, far inside the engine's int range.
MAXIMUM_STEPS = 100_000_000


class Solver(Section):
    """Time integration settings (implicit generalised-alpha in Exudyn)."""

    duration: Duration = Field(description="simulated time [s]")
    time_step: quantity("time", gt=0.0, le=0.1) = Field(  # type: ignore[valid-type]
        default=0.01, description="step, at most 0.1 s [s]"
    )
    spectral_radius: quantity("dimensionless", ge=0.0, le=1.0) = Field(  # type: ignore[valid-type]
        default=0.8, description="generalised-alpha numerical damping rho_inf [-]"
    )
    newton_absolute_tolerance: quantity("force", gt=0.0) = Field(  # type: ignore[valid-type]
        default=100.0, description="Newton residual tolerance [N]"
    )
    record_every: int = Field(default=1, ge=1, description="record one step in every N")
    hinges: Literal["revolute", "bushing"] = Field(
        default="revolute",
        description="the mechanism's hinges: 'revolute' joints (exact, the reference) or "
        "'bushing' (stiff spring-dampers, 0.1 mm per MN: fewer Newton iterations on "
        "rough beds)",
    )
    engine: Literal["exudyn", "compiled"] = Field(
        default="exudyn",
        description="the multibody engine: 'exudyn' (the reference) or 'compiled' (the "
        "plough's equations in its eleven joint coordinates, docs/engine.md)",
    )


class Output(Section):
    """What to write, and how often a step is kept."""

    directory: str = Field(
        default="out",
        description="results folder, relative to the deck and inside the deck's folder "
        "(no absolute path, no '..'); the command line's --out overrides it",
    )
    plots: bool = True
    record_period: quantity("time", ge=0.0, le=3600.0) = Field(  # type: ignore[valid-type]
        default=0.1,
        description="time between two recorded rows; 0 keeps every step (solver.record_every,"
        " when coarser, wins) [s]",
    )
    csv: bool = Field(
        default=False,
        description="also write timeseries.csv, one row per recorded row (record_period); "
        "results.nc holds the same (off by default: about 1.4 kB a row, 4 MB for 300 s)",
        validation_alias=AliasChoices("csv", "timeseries_csv"),
    )

    @field_validator("directory")
    @classmethod
    def _inside_the_deck_folder(cls, directory: str) -> str:
        # A deck is data, not a licence to write anywhere: results stay beside it.
        path = PurePath(directory)
        if not directory.strip() or path.is_absolute() or PureWindowsPath(directory).anchor:
            raise ValueError(
                f"must be a relative folder inside the deck's folder, got {directory!r}"
                " (give another place with --out)"
            )
        if ".." in PurePath(directory.replace("\\", "/")).parts:
            raise ValueError(
                f"must stay inside the deck's folder (no '..'), got {directory!r}"
                " (give another place with --out)"
            )
        return directory


class Deck(Section):
    """A whole scenario, as loaded from TOML (presets merged, SI units)."""

    title: str = ""
    plough: Plough
    soil: Soil
    route: Route = Route()
    seabed: Seabed
    towline: Towline
    vessel: Vessel
    control: Control
    solver: Solver
    output: Output = Output()

    @model_validator(mode="after")
    def _winch_on_a_line_that_can_change_length(self) -> Deck:
        towline = self.towline
        if towline.winch is None:
            return self
        if towline.kind == "catenary":
            raise ValueError(
                "towline.winch: needs kind 'rigid', 'elastic' or 'dynamic'; the quasi-static "
                "catenary is tabulated for one length (use 'dynamic' for a paid-out catenary)"
            )
        shortest, longest = towline.winch.length_limits(towline.length)
        if not shortest <= towline.length <= longest:
            raise ValueError(
                f"towline.winch: minimum_length ({shortest:g} m) <= towline.length "
                f"({towline.length:g} m) <= maximum_length ({longest:g} m) is required"
            )
        return self

    @model_validator(mode="after")
    def _whole_steps(self) -> Deck:
        # Exudyn needs at least one step, and counts steps in a C int.
        steps = self.solver.duration / self.solver.time_step
        if steps < 1.0:
            raise ValueError(
                f"solver.duration: must be at least one time step ({self.solver.time_step:g} s), "
                f"got {self.solver.duration:g} s"
            )
        if steps > MAXIMUM_STEPS:
            raise ValueError(
                f"solver.duration: at most {MAXIMUM_STEPS:.0e} time steps are allowed "
                f"({MAXIMUM_STEPS * self.solver.time_step:g} s at solver.time_step = "
                f"{self.solver.time_step:g} s), got {self.solver.duration:g} s ({steps:.3g} steps)"
            )
        return self

    @model_validator(mode="after")
    def _dynamic_line_in_water(self) -> Deck:
        if self.towline.kind == "dynamic" and self.seabed.water_depth <= 0.0:
            raise ValueError(
                "towline.kind: 'dynamic' needs water (seabed.water_depth > 0); onshore use "
                "'elastic' or 'catenary'"
            )
        return self

    @model_validator(mode="after")
    def _depth_within_share(self) -> Deck:
        if self.control.target_depth >= self.plough.share.height:
            raise ValueError(
                f"control.target_depth: must be less than plough.share.height "
                f"({self.plough.share.height:g} m), got {self.control.target_depth:g} m"
            )
        steer = self.plough.steering.maximum_angle
        if abs(self.control.steering_angle) > steer:
            raise ValueError(
                f"control.steering_angle: must be within +/- plough.steering.maximum_angle "
                f"({steer * 57.29577951308232:g} deg)"
            )
        return self
