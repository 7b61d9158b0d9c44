"""Report a steady tow that already exceeds the vessel's bollard pull, the winch's render
tension or the plough's rating, before a run starts.

Each is a limit the run then spends its time at rather than a transient: a vessel whose
bollard pull is below the steady horizontal pull cannot keep its speed (the run starts at
the speed it can hold, :func:`ploughsim.vessel.bollard_limited_start`); a winch whose
render tension is below the steady vessel-end tension pays out all run long; a tow force
above the plough's rating is a design problem whatever the dynamics. Reported (events of
the run, lines of ``ploughsim check``), not refused: studying such a tow is legitimate.
"""

from __future__ import annotations

import math

import numpy as np


def horizontal_pull(steady) -> float:
    """Horizontal pull of the towline on the vessel in a steady state [N]."""
    force = np.asarray(steady.loads.parts["tow_force_vessel_vector"], float)
    return float(math.hypot(force[0], force[1]))


def towing_limit_warnings(deck, steady) -> list[str]:
    """Messages for the steady tow against the deck's towing limits (empty if none).

    Parameters
    ----------
    deck
        The validated deck.
    steady
        Its :class:`ploughsim.steady.SteadyState`.
    """
    messages = []
    vessel_end = float(steady.tow_force_vessel)
    # the same pull that decides where a bollard-limited run starts
    horizontal = horizontal_pull(steady)
    pull = deck.vessel.bollard_pull
    if pull is not None and horizontal >= pull:
        messages.append(
            f"vessel.bollard_pull ({pull / 1e3:.0f} kN) is below the steady horizontal pull "
            f"of {horizontal / 1e3:.0f} kN at {deck.vessel.speed * 3600:.0f} m/h: the "
            f"vessel cannot keep that speed (a run starts at the speed it can hold)"
        )
    winch = deck.towline.winch
    if winch is not None and winch.render_tension is not None:
        if vessel_end >= winch.render_tension:
            messages.append(
                f"towline.winch.render_tension ({winch.render_tension / 1e3:.0f} kN) is below "
                f"the steady vessel-end tension ({vessel_end / 1e3:.0f} kN): the winch renders "
                f"from the start"
            )
    rating = deck.plough.rated_tow_force
    if rating is not None and steady.tow_force > rating:
        messages.append(
            f"the steady tow force ({steady.tow_force / 1e3:.0f} kN) exceeds "
            f"plough.rated_tow_force ({rating / 1e3:.0f} kN)"
        )
    return messages
