"""One step's co-simulation on the Exudyn engine's node coordinates, in one compiled call.

The Exudyn counterpart of the compiled engine's fast path
(:mod:`ploughsim.engine.reduced.co_simulated_steps`): for the common run (every law
compiled, fixed cylinder commands, a vessel on a straight track at constant speed, no
winch, a straight elastic line) the co-simulation before a step whose row is not kept
does what the compiled engine's fast path does at each state, with the same compiled
function (:func:`~ploughsim.engine.reduced.co_simulated_steps.co_simulate_state`), from
the six nodes' coordinates:

1. the run checks and the first ride-out;
2. the cut trench extended by the share tip (a station only where the tip is ahead of
   the last, with the bed's cross slope there);
3. the vessel tow point on its straight track, :math:`s = s_{k-1} + V (t_k - t_{k-1})`;
4. the energy audit's works by the trapezoidal rule.

Anything more (a check that fires, the ride-out, a full trench buffer) returns False, and
Python takes that state through its own path. Exudyn itself takes the step after it.
"""

from __future__ import annotations

from ploughsim.engine.exudyn_loads import node_kernel
from ploughsim.engine.reduced.co_simulated_steps import co_simulate_state
from ploughsim.engine.reduced.compiled import compiled


@compiled
def co_simulated_node_step(
    coordinates,
    rates,
    reference,
    constants,
    laws,
    inputs,
    time,
    step,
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
    step
        The time step [s].
    trench_count
        (1,) stations held in the trench columns of ``inputs``; updated here.
    vessel, works, last_powers, last_power_time, checks
        As for :func:`~ploughsim.engine.reduced.co_simulated_steps.co_simulated_steps`,
        updated here.
    """
    positions, rotations, velocities, angular_velocities, _, _, elements = node_kernel(
        coordinates, rates, reference, constants, inputs
    )
    trench, commands, line = inputs[0], inputs[3], inputs[4]
    # co_simulate_state reads the model arrays, laws and terrain at [8], [9] and [10] of
    # the compiled engine's system tuple, and the kinematics' positions, rotations,
    # velocities and angular velocities at [0], [1], [3], [4]
    system = (0, 0, 0, 0, 0, 0, 0, 0, constants[0], laws, constants[2])
    kinematics = (positions, rotations, 0, velocities, angular_velocities, 0)
    return co_simulate_state(
        system, trench, trench_count, commands, line, kinematics, elements, vessel, works,
        last_powers, last_power_time, checks, time, step,
    )[0]  # fmt: skip
