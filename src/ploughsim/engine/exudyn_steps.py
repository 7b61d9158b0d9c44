"""One step's co-simulation on the Exudyn engine's node coordinates, in one compiled call.

The Exudyn counterpart of the compiled engine's fast path
(:mod:`ploughsim.engine.reduced.co_simulated_steps`): for the common run (every law
compiled, fixed cylinder commands, a vessel on a straight track at constant speed, no
winch, a straight elastic line) the co-simulation before a step whose row is not kept
does four things, and :func:`co_simulated_node_step` does them from the six nodes'
coordinates, with the same functions as that fast path:

1. the run checks and the first ride-out
   (:func:`~ploughsim.engine.reduced.co_simulated_steps._needs_python`);
2. the cut trench extended by the share tip (a station only where the tip is ahead of
   the last, with the bed's cross slope there);
3. the energy audit's works by the trapezoidal rule, from
   :func:`~ploughsim.engine.reduced.co_simulated_steps.audit_powers`;
4. the vessel tow point moved on its straight track,
   :math:`s \\mathrel{+}= V (t_k - t_{k-1})`.

Anything more (a check that fires, the ride-out, a full trench buffer) returns False, and
Python takes that state through its own path. Exudyn itself takes the step after it.
"""

from __future__ import annotations

import numpy as np

from ploughsim.engine.exudyn_loads import node_kernel
from ploughsim.engine.reduced.co_simulated_steps import HEIGHT as TRACK_HEIGHT
from ploughsim.engine.reduced.co_simulated_steps import (
    SPEED,
    START_X,
    START_Y,
    STATION,
    STATION_TIME,
    _needs_python,
    audit_powers,
)
from ploughsim.engine.reduced.compiled import compiled
from ploughsim.laws.terrain import terrain_point


@compiled
def co_simulated_node_step(
    coordinates,
    rates,
    reference,
    constants,
    laws,
    inputs,
    time,
    trench_count,
    vessel,
    works,
    last_powers,
    last_power_time,
    checks,
):
    """The co-simulation of the state at ``time`` [s]; False if Python must take it.

    Parameters
    ----------
    coordinates, rates, reference
        The six nodes' displacement coordinates, their rates and reference coordinates
        (42,) (:func:`ploughsim.engine.exudyn_loads.node_states`).
    constants
        (model arrays, laws, terrain) of the Exudyn model's loads function
        (:class:`ploughsim.engine.exudyn_loads.NodeLoads`, weights and cylinders zeroed:
        they give the same element outputs).
    laws
        The model's full law parameters (the cylinders' damping for the audit).
    inputs
        The loads function's inputs at ``time``
        (:meth:`~ploughsim.engine.exudyn_loads.NodeLoads.inputs`).
    trench_count
        (1,) stations held in the trench columns of ``inputs``; updated here.
    vessel, works, last_powers, last_power_time, checks
        As for :func:`~ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps`,
        updated here.
    """
    positions, rotations, velocities, angular_velocities, _, _, elements = node_kernel(
        coordinates, rates, reference, constants, inputs
    )
    model_arrays, terrain = constants[0], constants[2]
    trench, commands, line = inputs[0], inputs[3], inputs[4]
    if _needs_python(positions, rotations, velocities, elements, checks):
        return False
    x_column, z_column, y_column, cross_column = trench
    tip = positions[0]
    last = trench_count[0] - 1
    if tip[0] > x_column[last]:
        if last + 1 == x_column.shape[0]:  # the profile makes room in Python
            return False
        x_column[last + 1], z_column[last + 1] = tip[0], tip[2]
        y_column[last + 1] = tip[1]
        cross_column[last + 1] = terrain_point(terrain, tip[0], tip[1])[2]
        trench_count[0] += 1
    station = vessel[STATION] + vessel[SPEED] * (time - vessel[STATION_TIME])
    vessel_position = np.array(
        [vessel[START_X] + station, vessel[START_Y] + 0.0, vessel[TRACK_HEIGHT]]
    )
    vessel_velocity = np.array([vessel[SPEED], 0.0, 0.0])
    # audit_powers reads the model arrays and laws at [8] and [9] of the compiled
    # engine's system tuple, and the kinematics' positions, rotations, velocities and
    # angular velocities at [0], [1], [3], [4]
    system = (0, 0, 0, 0, 0, 0, 0, 0, model_arrays, laws)
    kinematics = (positions, rotations, 0, velocities, angular_velocities, 0)
    powers = audit_powers(
        system, commands, line, kinematics, elements, vessel_position, vessel_velocity
    )
    interval = time - last_power_time[0]
    for index in range(4):
        works[index] += 0.5 * interval * (powers[index] + last_powers[index])
        last_powers[index] = powers[index]
    last_power_time[0] = time
    vessel[STATION], vessel[STATION_TIME] = station, time
    return True
