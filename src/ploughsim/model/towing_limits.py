"""Report a steady tow that already exceeds the vessel's bollard pull, the winch's render
tension or the plough's rating, before a run starts.

Each is a limit the run then spends its time at rather than a transient: a vessel whose
bollard pull is below the steady horizontal pull cannot keep its speed (the run starts at
the speed it can hold, :mod:`ploughsim.cosimulation.bollard_limited_start`); a winch whose
render tension is below the steady vessel-end tension pays out all run long; a tow force
above the plough's rating is a design problem whatever the dynamics. Reported (events of
the run, lines of ``ploughsim check``), not refused: studying such a tow is legitimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TowingLimits:
    """What the spread can give: the deck's bollard pull, render tension and rating."""

    set_speed: float  # the vessel's set speed [m/s]
    bollard_pull: float | None  # vessel.bollard_pull [N]
    render_tension: float | None  # towline.winch.render_tension [N]
    rated_tow_force: float | None  # plough.rated_tow_force [N]


def horizontal_pull(steady) -> float:
    """Horizontal pull of the towline on the vessel in a steady state [N]."""
    force = np.asarray(steady.loads.parts["tow_force_vessel_vector"], float)
    return float(math.hypot(force[0], force[1]))


def towing_limit_warnings(limits: TowingLimits, steady) -> list[str]:
    """Messages for the steady tow against the towing limits (empty if none).

    Parameters
    ----------
    limits
        The spread's limits (built from the deck by :mod:`ploughsim.build.towline`).
    steady
        The :class:`ploughsim.steady.SteadyState` at the set speed.
    """
    messages = []
    vessel_end = float(steady.tow_force_vessel)
    # the same pull that decides where a bollard-limited run starts
    horizontal = horizontal_pull(steady)
    pull = limits.bollard_pull
    if pull is not None and horizontal >= pull:
        messages.append(
            f"vessel.bollard_pull ({pull / 1e3:.0f} kN) is below the steady horizontal pull "
            f"of {horizontal / 1e3:.0f} kN at {limits.set_speed * 3600:.0f} m/h: the "
            f"vessel cannot keep that speed (a run starts at the speed it can hold)"
        )
    render = limits.render_tension
    if render is not None and vessel_end >= render:
        messages.append(
            f"towline.winch.render_tension ({render / 1e3:.0f} kN) is below "
            f"the steady vessel-end tension ({vessel_end / 1e3:.0f} kN): the winch renders "
            f"from the start"
        )
    rating = limits.rated_tow_force
    if rating is not None and steady.tow_force > rating:
        messages.append(
            f"the steady tow force ({steady.tow_force / 1e3:.0f} kN) exceeds "
            f"plough.rated_tow_force ({rating / 1e3:.0f} kN)"
        )
    return messages
