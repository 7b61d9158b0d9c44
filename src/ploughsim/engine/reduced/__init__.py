"""The compiled plough engine: equations of motion in the mechanism's joint coordinates.

``solver.engine = "compiled"`` selects it; Exudyn (:mod:`ploughsim.engine.exudyn_adapter`)
stays the default and the reference. See docs/engine.md.
"""

from ploughsim.engine.reduced.plough import CompiledEngineSettings, ReducedPlough

__all__ = ["CompiledEngineSettings", "ReducedPlough"]
