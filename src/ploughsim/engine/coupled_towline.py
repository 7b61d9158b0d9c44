"""The dynamic (MoorDyn) towline as the multibody engine sees it.

The lumped-mass line is advanced once per engine step, before the step, with both ends
prescribed: the vessel end by the vessel's motion, the plough end at the bridle with its
velocity (:meth:`CoupledDynamicTowline.advance`). The force it returns is held on the
plough over the coming engine step: a staggered coupling, one exchange behind (the step
is small against the line's slowest dynamics; ARCHITECTURE.md, MoorDyn traps). To the
force laws it offers the elastic towline's interface, so the engine and the recorder
treat it like any other line.
"""

from __future__ import annotations

import numpy as np

from ploughsim.engine.moordyn_line import DynamicTowline
from ploughsim.model.dynamic_towline import DynamicLineSettings, SeafloorGrid

#: Margin of the line's seafloor grid around the ground it can cover [m].
SEAFLOOR_MARGIN = 20.0
#: Grid spacing along and across the tow [m]: sandwaves of 10 m and more are resolved.
SEAFLOOR_SPACING = (1.0, 5.0)
#: Most grid points written for MoorDyn; longer runs get a coarser grid along the tow.
SEAFLOOR_MOST_POINTS = 200_000


def run_seafloor(height, bridle, vessel, travel: float, lateral=(0.0, 0.0)):
    """The seabed under a run as a :class:`SeafloorGrid`, or None where the bed is flat.

    Parameters
    ----------
    height
        ``height(x, y)`` of the seabed [m] (the plough's terrain).
    bridle, vessel
        End positions at the start [m].
    travel
        Farthest distance the tow can cover along x during the run [m].
    lateral
        (lowest, highest) y the vessel's route reaches [m].
    """
    low_x = min(bridle[0], vessel[0]) - SEAFLOOR_MARGIN
    high_x = max(bridle[0], vessel[0]) + travel + SEAFLOOR_MARGIN
    low_y = min(bridle[1], vessel[1], lateral[0]) - SEAFLOOR_MARGIN
    high_y = max(bridle[1], vessel[1], lateral[1]) + SEAFLOOR_MARGIN
    across = int(np.ceil((high_y - low_y) / SEAFLOOR_SPACING[1])) + 1
    along = max(SEAFLOOR_SPACING[0], (high_x - low_x) * across / SEAFLOOR_MOST_POINTS)
    x = np.linspace(low_x, high_x, int(np.ceil((high_x - low_x) / along)) + 1)
    y = np.linspace(low_y, high_y, across)
    heights = np.array([[float(height(float(a), float(b))) for b in y] for a in x])
    if np.all(np.abs(heights) < 1e-9):
        return None  # MoorDyn's own flat bed at the datum is exact
    return SeafloorGrid(x, y, heights)


class CoupledDynamicTowline:
    """Force of the last exchange with a :class:`DynamicTowline` [N, world frame].

    Attributes
    ----------
    force
        The line's force on the plough from the last exchange, held over the coming
        engine step [N].
    force_at_state
        The force held over the step that led to the engine's current state [N]: the
        line's force on the plough at that state (the energy audit's), ``force`` until
        the line is advanced for the coming step.
    """

    def __init__(self, line: DynamicTowline):
        self.line = line
        self.force = np.zeros(3)
        self.force_at_state = self.force
        self._advanced_from: float | None = None

    @classmethod
    def from_settings(
        cls, settings: DynamicLineSettings, time_step: float, seafloor=None
    ) -> CoupledDynamicTowline:
        """The dynamic line of ``settings``, exchanging forces every ``time_step`` [s].

        MoorDyn's internal step is chosen for the shortest length a winch can haul the
        line in to (:meth:`DynamicLineSettings.internal_step`); ``settings.moordyn_output``
        asks for MoorDyn's own files and messages; ``seafloor`` (:func:`run_seafloor`)
        gives the line an uneven bed.
        """
        return cls(
            DynamicTowline(
                unstretched_length=settings.unstretched_length,
                diameter=settings.diameter,
                mass_per_length=settings.mass_per_length,
                axial_stiffness=settings.axial_stiffness,
                normal_drag_coefficient=settings.normal_drag_coefficient,
                tangential_drag_coefficient=settings.tangential_drag_coefficient,
                normal_added_mass_coefficient=settings.normal_added_mass_coefficient,
                segments=settings.segments,
                water_depth=settings.water_depth,
                water_density=settings.water_density,
                seabed_friction_coefficient=settings.seabed_friction_coefficient,
                coupling_time_step=time_step,
                internal_time_step=settings.internal_step(time_step),
                output_directory=settings.moordyn_output,
                seafloor=seafloor,
            )
        )

    def start(self, vessel_position, bridle_position) -> None:
        """Settle the line between its end points (MoorDyn's stationary start-up solve)."""
        self.force = np.asarray(self.line.initialise(vessel_position, bridle_position), float)
        self.force_at_state = self.force
        self._advanced_from = None

    def advance(
        self, time, time_step, vessel_position, vessel_velocity, bridle_position, bridle_velocity
    ) -> None:
        """Advance the line over the engine step from ``time`` [s]; hold its end force for
        that step.

        Once per step: a second call from the same ``time`` keeps the exchange already
        made (the compiled co-simulation advances the line before it hands a state back
        to the Python path, which would advance it again).
        """
        if time == self._advanced_from:
            return
        self._advanced_from = time
        self.force_at_state = self.force
        self.force = np.asarray(
            self.line.step(
                time, time_step, vessel_position, vessel_velocity, bridle_position, bridle_velocity
            ),
            float,
        )

    def exchanged(self, time, force, force_at_state, force_on_vessel) -> None:
        """Take an exchange made on the MoorDyn system by compiled code over the step from
        ``time`` [s]: the forces [N] as :meth:`advance` would have set them."""
        self._advanced_from = time
        self.force = np.array(force, float)
        self.force_at_state = np.array(force_at_state, float)
        self.line.set_end_forces(self.force, force_on_vessel)

    @property
    def unstretched_length(self) -> float:
        """Unstretched length [m]."""
        return self.line.unstretched_length

    def set_unstretched_length(self, length: float, rate: float = 0.0) -> None:
        """Winch: new unstretched length [m] and payout rate [m/s] for the coming step."""
        self.line.set_unstretched_length(length, rate)

    @property
    def vessel_tension(self) -> float:
        """Tension at the vessel end [N]."""
        return float(self.line.tension_at_vessel)

    # --- the interface of the elastic towline law (model/towline.py) --------------------
    def tension(self, *unused) -> float:
        """Tension at the plough end [N]."""
        return float(np.linalg.norm(self.force))

    def force_on_plough(self, *unused) -> np.ndarray:
        """Force of the line on the plough at the bridle [N]."""
        return self.force.copy()

    def force_on_vessel(self, *unused) -> np.ndarray:
        """Force of the line on the vessel at the tow point [N]."""
        return np.asarray(self.line.force_on_vessel, float).copy()

    def line_forces(self, *unused) -> tuple[np.ndarray, np.ndarray]:
        """Forces of the last exchange on the plough and on the vessel [N]."""
        return self.force_on_plough(), self.force_on_vessel()

    def stored_energy(self, *unused) -> float:
        """Not tracked for the plough's audit: the line's energy is the line's [J]."""
        return 0.0

    def close(self) -> None:
        """Release MoorDyn and its files."""
        self.line.close()
