"""The table of output variables: name, unit, long name, dimensions and how each is computed.

This table is the one place an output is defined. The Dataset's variables and their
attributes (:mod:`ploughsim.results`), so the NetCDF file, the CSV columns and the report's
labels, the console and ``summary.json`` summaries, and the units the plots fall back on
all come from it; :func:`ploughsim.recording.record.record` fills one row of it per step.

Adding an output variable is one entry in `TIME_SERIES` (in the order the Dataset and CSV
list it): a name, a CF unit string, a long name, the dimensions beyond ``time`` and a
function of the :class:`ploughsim.recording.context.RecordContext`. Angles are computed in
radians and stored in degrees.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ploughsim.recording.context import RecordContext

#: ``summary`` of a variable summarised by its mean, minimum and maximum.
SUMMARY_RANGE = "range"
#: ``summary`` of a per-side variable summarised by each side's mean and maximum.
SUMMARY_SIDES = "sides"
#: ``summary`` of a per-side vector summarised by its mean and largest magnitude.
SUMMARY_MAGNITUDE = "magnitude"


@dataclass(frozen=True, slots=True)
class OutputVariable:
    """One output variable.

    Attributes
    ----------
    name
        Variable name in the Dataset and key in a recorded row.
    units
        CF unit string.
    long_name
        What the variable is, for labels.
    compute
        Its value in one row from the step's record context, or None for a variable
        derived from the rows afterwards (the energy balance error, the trench profile).
    dimensions
        Dimensions beyond the leading one (``time`` or ``trench_station``).
    summary
        How the summaries show it over the steady window (`SUMMARY_RANGE`,
        `SUMMARY_SIDES`, `SUMMARY_MAGNITUDE`), or None when they leave it out.
    """

    name: str
    units: str
    long_name: str
    compute: Callable[[RecordContext], object] | None = None
    dimensions: tuple[str, ...] = ()
    summary: str | None = None

    @property
    def attributes(self) -> dict[str, str]:
        """The variable's CF attributes, ``units`` and ``long_name``."""
        return {"units": self.units, "long_name": self.long_name}


def _body_frame(forces, context: RecordContext) -> list[np.ndarray]:
    """World forces turned into the plough body's frame."""
    rotation = context.state.configuration.body.rotation
    return [rotation.T @ force for force in forces]


def _tow_angle(context: RecordContext) -> float:
    tow = np.asarray(context.parts["tow_force_vector"])
    return math.degrees(math.atan2(tow[2], math.hypot(tow[0], tow[1])))


def _friction(context: RecordContext) -> float:
    parts = context.parts
    return float(sum(parts["skid_friction_force"]) + parts["heel_friction_force"])


def _soil_force_total(context: RecordContext) -> float:
    parts = context.parts
    return _friction(context) + float(parts["soil_force_static"] + parts["soil_force_rate"])


def _share_centre_of_pressure(context: RecordContext) -> list[float]:
    # the share's law gives it in the mid-plane (x, z); y is that plane
    point = context.parts["share_centre_of_pressure"]
    return [point[0], 0.0, point[1]]


def _part(name: str) -> Callable[[RecordContext], float]:
    """The scalar load part ``name`` as a float."""
    return lambda context: float(context.parts[name])


def _sides(name: str) -> Callable[[RecordContext], list]:
    """The per-side load part ``name`` as a list (port, starboard)."""
    return lambda context: list(context.parts[name])


def _work(index: int) -> Callable[[RecordContext], float]:
    """Entry ``index`` of the energy audit's works (towline, soil, friction, damping)."""
    return lambda context: context.signals.works[index]


#: The time coordinates of a row.
COORDINATES: tuple[OutputVariable, ...] = (
    OutputVariable("time", "s", "simulated time", lambda context: context.state.time),
    OutputVariable(
        "distance",
        "m",
        "distance travelled by the share tip along x",
        lambda context: context.signals.distance,
    ),
)

#: The time series of every run, in Dataset order.
TIME_SERIES: tuple[OutputVariable, ...] = (
    OutputVariable(
        "position",
        "m",
        "share tip position in the world frame",
        lambda context: context.state.configuration.body.position.copy(),
        ("component",),
    ),
    OutputVariable(
        "speed",
        "m s-1",
        "magnitude of the share tip's horizontal velocity",
        lambda context: context.signals.speed,
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "pitch",
        "degree",
        "body pitch, nose up positive",
        lambda context: math.degrees(context.signals.pitch),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "roll",
        "degree",
        "body roll, port side up positive",
        lambda context: math.degrees(context.signals.roll),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "yaw",
        "degree",
        "body heading, to port positive",
        lambda context: math.degrees(context.signals.yaw),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "share_depth",
        "m",
        "share tip depth below the local seabed",
        _part("share_depth"),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "tow_force",
        "N",
        "towline tension at the bridle",
        lambda context: float(np.linalg.norm(np.asarray(context.parts["tow_force_vector"]))),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "tow_force_vessel",
        "N",
        "towline tension at the vessel",
        _part("tow_force_vessel"),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "tow_angle",
        "degree",
        "towline angle above horizontal at the bridle",
        _tow_angle,
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "skid_normal_force",
        "N",
        "seabed normal force on each skid shoe",
        _sides("skid_normal_force"),
        ("skid",),
        SUMMARY_SIDES,
    ),
    OutputVariable(
        "skid_friction_force",
        "N",
        "seabed friction force on each skid shoe",
        _sides("skid_friction_force"),
        ("skid",),
    ),
    OutputVariable(
        "skid_arm_joint_force",
        "N",
        "force of each skid arm on the steering frame at its hinge, body frame",
        lambda context: _body_frame(context.state.hinge_forces_world, context),
        ("skid", "component"),
        SUMMARY_MAGNITUDE,
    ),
    OutputVariable(
        "shoe_pin_force",
        "N",
        "force of each skid shoe on its arm at the shoe pin, body frame",
        lambda context: _body_frame(context.state.shoe_pin_forces_world, context),
        ("skid", "component"),
    ),
    OutputVariable(
        "shoe_pitch",
        "degree",
        "skid shoe pitch on its pin relative to the arm, nose down positive",
        lambda context: [math.degrees(pitch) for pitch in context.parts["shoe_pitch"]],
        ("skid",),
    ),
    OutputVariable(
        "skid_sinkage",
        "m",
        "penetration of each shoe's deepest point into the seabed",
        _sides("skid_sinkage"),
        ("skid",),
    ),
    OutputVariable(
        "heel_sinkage",
        "m",
        "penetration of the heel's deepest point into the trench floor",
        _part("heel_sinkage"),
    ),
    OutputVariable(
        "depth_cylinder_force",
        "N",
        "depth-cylinder thrust (compression positive)",
        _sides("depth_cylinder_force"),
        ("skid",),
        SUMMARY_SIDES,
    ),
    OutputVariable(
        "depth_cylinder_length",
        "m",
        "depth-cylinder pin-to-pin length",
        _sides("depth_cylinder_length"),
        ("skid",),
    ),
    OutputVariable(
        "steering_cylinder_force",
        "N",
        "steering-cylinder thrust (compression positive)",
        _sides("steering_cylinder_force"),
        ("steering_cylinder",),
        SUMMARY_SIDES,
    ),
    OutputVariable(
        "steering_angle",
        "degree",
        "steering frame angle relative to the body, port positive",
        lambda context: math.degrees(context.signals.frame_yaw - context.signals.yaw),
    ),
    OutputVariable(
        "soil_force_friction",
        "N",
        "friction term: skid and heel friction (skids plus heel, not a share soil force)",
        _friction,
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "soil_force_static",
        "N",
        "static passive share resistance term",
        _part("soil_force_static"),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "soil_force_rate",
        "N",
        "rate-dependent share resistance term",
        _part("soil_force_rate"),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "soil_force_total",
        "N",
        "friction plus static plus rate terms",
        _soil_force_total,
    ),
    OutputVariable(
        "heel_normal_force",
        "N",
        "trench-floor normal force on the share heel",
        _part("heel_normal_force"),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "share_vertical_force",
        "N",
        "soil force on the share, downward positive",
        _part("share_vertical_force"),
    ),
    OutputVariable(
        "skid_lateral_force",
        "N",
        "sideways (across the shoe, port positive) seabed force on each skid shoe",
        _sides("skid_lateral_force"),
        ("skid",),
    ),
    OutputVariable(
        "cross_track_error",
        "m",
        "share tip's offset from the route, port positive",
        lambda context: context.signals.cross_track_error,
    ),
    OutputVariable(
        "heading_error",
        "degree",
        "body heading less the route heading",
        lambda context: math.degrees(context.signals.heading_error),
    ),
    OutputVariable(
        "steering_angle_command",
        "degree",
        "steering angle commanded to the cylinders",
        lambda context: math.degrees(context.signals.commands["steering_angle_command"]),
    ),
    OutputVariable(
        "depth_cylinder_command",
        "m",
        "commanded depth-cylinder length (servo set point)",
        lambda context: context.signals.commands["depth_cylinder_command"],
    ),
    OutputVariable(
        "estimated_share_depth",
        "m",
        "share depth as the depth controller estimates it",
        lambda context: context.signals.commands["estimated_share_depth"],
    ),
    OutputVariable(
        "energy_actuator_work",
        "J",
        "work of the servos moving the cylinder set points",
        lambda context: context.signals.actuator_work,
    ),
    OutputVariable(
        "share_centre_of_pressure",
        "m",
        "point of the share force's line of action in the mid-plane, body frame from the tip",
        _share_centre_of_pressure,
        ("component",),
    ),
    OutputVariable(
        "energy_towline_work",
        "J",
        "work put in through the towline: by the vessel and winch on a straight elastic "
        "line (its strain energy is in the audit), else by the line on the plough",
        _work(0),
    ),
    OutputVariable(
        "vessel_position",
        "m",
        "vessel tow point position in the world frame",
        lambda context: context.signals.vessel_position.copy(),
        ("component",),
    ),
    OutputVariable(
        "vessel_speed",
        "m s-1",
        "magnitude of the vessel tow point's horizontal velocity: the track speed plus the "
        "surge and sway of its motion (heave excluded), so in a sea its mean exceeds the "
        "track speed",
        lambda context: float(np.hypot(*context.signals.vessel_velocity[:2])),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "vessel_pull",
        "N",
        "horizontal pull of the towline on the vessel, against its track",
        lambda context: context.signals.vessel_pull,
    ),
    OutputVariable(
        "tow_angle_vessel",
        "degree",
        "towline elevation toward the vessel at the tow point",
        lambda context: math.degrees(context.signals.line.angle_at_vessel),
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "towline_layback",
        "m",
        "horizontal distance from the bridle to the vessel tow point",
        lambda context: context.signals.line.layback,
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "towline_touchdown_distance",
        "m",
        "horizontal distance from the bridle to where the line leaves the seabed (0: none)",
        lambda context: context.signals.touchdown_distance,
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "towline_length",
        "m",
        "unstretched towline length (changes with winch payout)",
        lambda context: context.signals.towline_length,
        summary=SUMMARY_RANGE,
    ),
    OutputVariable(
        "winch_payout_rate",
        "m s-1",
        "winch payout rate, hauling in negative",
        lambda context: context.signals.winch_payout_rate,
    ),
    OutputVariable(
        "energy_soil_dissipation",
        "J",
        "energy dissipated by the share soil forces",
        _work(1),
    ),
    OutputVariable(
        "energy_friction_dissipation",
        "J",
        "energy dissipated by skid and heel friction",
        _work(2),
    ),
    OutputVariable(
        "energy_damping_dissipation",
        "J",
        "energy dissipated by contact and cylinder damping",
        _work(3),
    ),
    OutputVariable(
        "energy_potential",
        "J",
        "potential energy of the submerged weights",
        lambda context: context.signals.potential,
    ),
    OutputVariable(
        "energy_kinetic",
        "J",
        "kinetic energy of the plough bodies",
        lambda context: context.signals.kinetic,
    ),
    OutputVariable(
        "energy_elastic",
        "J",
        "energy stored in contacts, cylinders and towline",
        _part("elastic_energy"),
    ),
    OutputVariable(
        "heel_friction_force",
        "N",
        "trench-floor friction force on the share heel",
        _part("heel_friction_force"),
    ),
    OutputVariable(
        "target_depth",
        "m",
        "share depth the depth controller is set to (the deck's target, or its schedule)",
        lambda context: context.signals.commands["target_depth"],
    ),
    OutputVariable(
        "vessel_set_speed",
        "m s-1",
        "speed the vessel is set to keep (it slows below it at the bollard pull)",
        lambda context: context.signals.vessel_set_speed,
    ),
)

#: Variables only some runs have: the wedge model's share force terms (a dict of term
#: name to force in a row; none for the calibrated lumps) and the dynamic towline's node
#: positions (None in a row of any other line).
OPTIONAL_SERIES: tuple[OutputVariable, ...] = (
    OutputVariable(
        "share_force_terms",
        "N",
        "backward horizontal part of each share force term",
        lambda context: context.parts["share_force_terms"],
        ("share_term",),
    ),
    OutputVariable(
        "towline_node_position",
        "m",
        "towline node positions, node 0 at the bridle",
        lambda context: context.signals.line.nodes,
        ("towline_node", "component"),
    ),
)

#: Variables derived from the recorded rows, not computed per row.
ENERGY_BALANCE_ERROR = OutputVariable(
    "energy_balance_error",
    "1",
    "towline work less dissipation less change of energy, over work",
)
TRENCH_DISTANCE = OutputVariable("trench_distance", "m", "distance along the trench from the start")
TRENCH_FLOOR_ELEVATION = OutputVariable(
    "trench_floor_elevation", "m", "elevation of the cut trench floor"
)
TRENCH_DEPTH = OutputVariable("trench_depth", "m", "depth of the cut trench below the seabed")

#: Every variable of a row, in the order `record` fills them.
ROW_VARIABLES: tuple[OutputVariable, ...] = COORDINATES + TIME_SERIES + OPTIONAL_SERIES

#: Every output variable by name.
BY_NAME: dict[str, OutputVariable] = {
    variable.name: variable
    for variable in (
        *ROW_VARIABLES,
        ENERGY_BALANCE_ERROR,
        TRENCH_DISTANCE,
        TRENCH_FLOOR_ELEVATION,
        TRENCH_DEPTH,
    )
}


def summarised(kind: str) -> tuple[str, ...]:
    """Names of the time series the summaries show as ``kind``, in table order."""
    return tuple(variable.name for variable in TIME_SERIES if variable.summary == kind)


def attribute(variable, key: str, default: str | None = None) -> str | None:
    """A CF attribute (``units``, ``long_name``) of a Dataset variable, from the table
    when the variable does not carry it (older or hand-made files).

    Parameters
    ----------
    variable
        An ``xarray.DataArray`` (anything with ``name`` and ``attrs``).
    key
        ``"units"`` or ``"long_name"``.
    default
        The value when neither the variable nor the table has one.
    """
    if key in variable.attrs:
        return variable.attrs[key]
    known = BY_NAME.get(str(variable.name))
    return default if known is None else known.attributes[key]
