"""Commanded inputs and run settings of a plough model: plain frozen values in SI units.

These are the values the steady solver, the co-simulation and the checks used to fetch
from the deck; the build layer (:mod:`ploughsim.build`) now passes them in, so the model
holds no scenario.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ControlSettings:
    """Set points the run starts from."""

    target_depth: float  # share depth below the local seabed [m]
    steering_angle: float  # steering frame yaw, positive to port [rad]


@dataclass(frozen=True)
class SkidSettings:
    """Skid shoe contact and depth-cylinder stroke (the deck's ``plough.skids`` names)."""

    friction_coefficient: float  # shoe on the seabed, along the shoe [-]
    contact_stiffness: float  # per shoe [N/m]
    cylinder_minimum_length: float  # depth cylinder, pin to pin [m]
    cylinder_maximum_length: float  # [m]


@dataclass(frozen=True)
class TowlineSettings:
    """What kind of towline the run uses and its unstretched length."""

    kind: str  # "rigid", "elastic", "catenary" or "dynamic"
    length: float  # [m]


@dataclass(frozen=True)
class SolverSettings:
    """Time integration of the run."""

    time_step: float  # [s]
    duration: float  # [s]
    spectral_radius: float  # generalised-alpha rho_infinity [-]
    newton_absolute_tolerance: float  # [N]
    record_interval: int  # steps between two kept rows of output
    hinges: str = "revolute"  # "revolute" joints or stiff "bushing" spring-dampers
    engine: str = "exudyn"  # "exudyn" (the reference) or "compiled" (joint coordinates)
