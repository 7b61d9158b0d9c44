"""Fill one row of the output table from a step's record context."""

from __future__ import annotations

from ploughsim.recording.context import RecordContext
from ploughsim.recording.variables import ROW_VARIABLES

# name and function pairs, unpacked once: this runs every step
_COMPUTED = tuple((variable.name, variable.compute) for variable in ROW_VARIABLES)


def record(context: RecordContext) -> dict[str, object]:
    """One row of outputs: every row variable of the table computed from ``context``.

    Parameters
    ----------
    context
        The engine state, the loads evaluated at it and the co-simulation signals.

    Returns
    -------
    dict
        Variable name -> value (a float, or a list or array for variables with
        dimensions), in table order; nothing is changed in ``context``.
    """
    return {name: compute(context) for name, compute in _COMPUTED}
