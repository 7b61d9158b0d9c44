"""``ploughsim route DECK [--out DIR] [--mode quasi-static|dynamic] [--realisations N]
[--workers N] [--scheduler ADDRESS]``.

Exit codes: 0 written; 2 the deck or the route inputs were refused (the message names the
key; nothing written) or the results folder is unusable; 130 / 143 a dynamic run stopped
by Ctrl-C / SIGTERM (what was towed is written, the rest NaN); 1 any other failure.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

EXIT_DECK_ERROR = 2


def add_route_command(subparsers) -> argparse.ArgumentParser:
    """Add the ``route`` command to the main parser's subcommands."""
    route = subparsers.add_parser(
        "route", help="route burial assessment: tow force, DoL, speed, duration along KP"
    )
    route.add_argument("deck", help="deck with a [route] geometry, units and targets")
    route.add_argument("--out", help="results folder (default: <output.directory>/route)")
    route.add_argument(
        "--mode",
        choices=("quasi-static", "dynamic"),
        default="quasi-static",
        help="quasi-static: a steady solve per station, low/best/high and Monte Carlo; "
        "dynamic: low/best/high each towed along the route in one time-domain run",
    )
    route.add_argument(
        "--realisations", type=int, default=0, help="Monte Carlo realisations (default 0)"
    )
    route.add_argument(
        "--workers",
        type=int,
        help="quasi-static: solve the table on a local Dask cluster of N workers; "
        "dynamic: tow the cases in N processes (default: 3, at most the cores)",
    )
    route.add_argument("--scheduler", help="address of an existing Dask scheduler to run on")
    route.add_argument("--quiet", action="store_true", help="no progress bar")
    route.set_defaults(handler=run_route_command)
    return route


def check_route(scenario) -> list[str]:
    """What ``route`` validates before its first solve, for ``check``; returns warnings.

    Nothing where the deck has no route to assess (``route.geometry`` unset). Otherwise
    the route, the seabed along it, the ground model and the targets are prepared as
    ``route`` prepares them (:func:`ploughsim.route_assessment.problem.prepare_route`),
    so ``check`` refuses what ``route`` refuses, with the same message naming the key.

    Raises
    ------
    DeckError
        Naming the key, for route inputs that cannot be used.
    """
    if not scenario.deck.route.is_assessment:
        return []
    from ploughsim.route_assessment.problem import prepare_route, route_warnings

    return route_warnings(prepare_route(scenario))


def _refuse(message: str) -> int:
    print(message, file=sys.stderr)
    return EXIT_DECK_ERROR


def run_route_command(arguments) -> int:
    """Handler of ``ploughsim route``."""
    from ploughsim.deck.loader import DeckError, load_scenario
    from ploughsim.output.folder import OutputFolderError, prepare_output_folder
    from ploughsim.route_assessment.assessment import assess_route
    from ploughsim.route_assessment.problem import prepare_route
    from ploughsim.route_assessment.register import summary_text
    from ploughsim.route_assessment.writing import write_assessment

    if not 0 <= arguments.realisations <= 100_000:
        return _refuse(f"--realisations: must be 0 to 100000, got {arguments.realisations}")
    if arguments.workers is not None and not 1 <= arguments.workers <= 256:
        return _refuse(f"--workers: must be 1 to 256, got {arguments.workers}")
    if arguments.mode == "dynamic" and (arguments.realisations or arguments.scheduler):
        return _refuse(
            "--mode: dynamic tows the low, best and high estimates; omit --realisations "
            "and --scheduler (they belong to --mode quasi-static)"
        )
    if arguments.workers is not None and arguments.scheduler is not None:
        return _refuse("--workers: sets a local cluster's size; omit it with --scheduler")
    try:
        scenario = load_scenario(arguments.deck)
        problem = prepare_route(scenario)
    except DeckError as error:
        return _refuse(str(error))
    out = Path(arguments.out) if arguments.out else scenario.output_directory() / "route"
    try:
        prepare_output_folder(out)
    except OutputFolderError as error:
        return _refuse(f"cannot write results: {error}")
    stop = None
    if arguments.mode == "dynamic":
        from ploughsim.interruption import stop_on_signals
        from ploughsim.route_assessment.assessment import assess_route_dynamic

        with stop_on_signals() as stop:
            dataset = assess_route_dynamic(
                scenario,
                progress=not arguments.quiet,
                stop=stop,
                problem=problem,
                workers=arguments.workers,
            )
    else:
        dataset = assess_route(
            scenario,
            arguments.realisations,
            workers=arguments.workers,
            scheduler=arguments.scheduler,
            store=out / "nodes",
            progress=not arguments.quiet,
            problem=problem,
        )
    result = write_assessment(dataset, problem, out)
    print(summary_text(result))
    print(f"written to {out}: route.nc, register.csv, summary.json, alignment.png, plan.png")
    if stop is not None and stop.requested:
        print(
            "stopped: the stations not towed are NaN (route.nc attribute tow_terminations)",
            file=sys.stderr,
        )
        return stop.exit_code
    return 0
