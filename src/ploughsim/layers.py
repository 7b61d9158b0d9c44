"""The layer order of the package, as data: who may import whom.

Data flows deck -> build -> model -> engine -> co-simulation -> output -> results ->
simulation -> applications (the output table, ``ploughsim.recording``, sits between engine
and co-simulation; ``ploughsim.simulation`` is the one function that wires a whole run).
For imports that reads: a module may import its own group and any group of a lower layer;
groups of one layer are independent of each other (the deck and the model never import
one another). ``tests/test_layers.py`` checks every import in ``src/ploughsim`` against
this order and for cycles.
"""

from __future__ import annotations

#: Lowest layer first; each layer is a tuple of groups, each group a tuple of modules or
#: packages (a package stands for everything in it).
LAYERS: tuple[tuple[tuple[str, ...], ...], ...] = (
    # units and text helpers, the layer order itself
    (
        (
            "ploughsim.version",
            "ploughsim.quantity_text",
            "ploughsim.units",
            "ploughsim.unit_table",
            "ploughsim.interruption",
            "ploughsim.layers",
            "ploughsim.output.atomic",  # crash-safe file writing, used by every writer
            "ploughsim.depth_functions",  # the deck checks soil ranges with them
            "ploughsim.references",  # the citations of each law (docs/references.md)
        ),
    ),
    # input validation, and the physics that knows no deck (siblings: neither imports the other)
    (
        ("ploughsim.deck",),
        (
            "ploughsim.model",
            "ploughsim.laws",  # the compiled force laws the model, soil and terrain call
            "ploughsim.soil",
            "ploughsim.share",
            "ploughsim.terrain",
            "ploughsim.control",
            "ploughsim.vessel",
        ),
    ),
    # the only code that reads deck sections into model objects
    (("ploughsim.build",),),
    # solvers of the model: the multibody engine adapter and the steady solve
    (("ploughsim.engine", "ploughsim.steady"),),
    # the output table: each variable, its attributes and how a row is filled from the
    # engine state, the loads and the co-simulation signals (pure; no co-simulation code)
    (("ploughsim.recording",),),
    # co-simulation: controllers, vessel, winch and line around the engine; run checks
    (
        (
            "ploughsim.cosimulation",
            "ploughsim.closed_loop",
            "ploughsim.preconditions",
            "ploughsim.depth_range",
        ),
    ),
    # writing results: the Dataset streamed to NetCDF while running, the files of a run
    (("ploughsim.output",),),
    # the results of a run, read from and written through output/
    (("ploughsim.results",),),
    # one run end to end: run start, engine, co-simulation step, stream, results
    (("ploughsim.simulation",),),
    (("ploughsim.studies", "ploughsim.calibration"),),
    (("ploughsim.report",),),
    (("ploughsim.cli", "ploughsim"),),
)

#: Third-party engines that only ``ploughsim.engine`` may import (a second engine is added
#: beside them, and nothing else has to change).
ENGINE_LIBRARIES = ("exudyn", "moordyn")

#: Imports against the order that are known and not yet removed, with the reason (none
#: left: the test fails on any).
KNOWN_EXCEPTIONS: dict[tuple[str, str], str] = {}
