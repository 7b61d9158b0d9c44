"""``ploughsim study sandwaves | steering | slopes | towline DECK``: the studies as sweeps.

:func:`add_study_commands` adds the ``study`` command to the main parser's subcommands.
Every study takes the deck, ``--out DIR`` (the sweep's store; default
``<deck output directory>/study_<name>``), ``--workers N`` (local cluster, default 2),
``--scheduler ADDRESS`` (an existing Dask cluster instead), ``--no-resume`` (discard the
cases already in the store) and ``--quiet`` (no progress bar), plus its own values.

Exit codes: 0 when the sweep ran (failed cases are listed, on stderr too, and marked in
``sweep.nc``); 2 when the deck or the options were refused (nothing run); 1 when the
store belongs to another sweep.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ploughsim.studies.table import results_table

EXIT_DECK_ERROR = 2
EXIT_STORE_ERROR = 1


def _common_arguments(parser: argparse.ArgumentParser, name: str) -> None:
    parser.add_argument("deck", help="base scenario deck (TOML)")
    parser.add_argument(
        "--out", help=f"store folder of the sweep (default: <deck output directory>/study_{name})"
    )
    parser.add_argument(
        "--workers", type=int, help="worker processes of the local Dask cluster (default 2)"
    )
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler to run on")
    parser.add_argument(
        "--no-resume", action="store_true", help="discard the cases already in the store"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--speed", type=float, help="tow speed for every run [m/s] (max 1)")


def add_study_commands(subparsers) -> argparse.ArgumentParser:
    """Add ``study`` with its ``sandwaves``, ``steering``, ``slopes``, ``towline`` commands.

    Parameters
    ----------
    subparsers
        The main parser's ``add_subparsers()`` object. Each study parser sets
        ``handler`` (parsed arguments -> exit code) through ``set_defaults``.

    Returns
    -------
    argparse.ArgumentParser
        The ``study`` parser.
    """
    study = subparsers.add_parser(
        "study",
        help="run a parameter study (sandwaves, steering, slopes, towline) as a Dask sweep",
    )
    studies = study.add_subparsers(dest="study", required=True)

    sandwaves = studies.add_parser(
        "sandwaves", help="share depth and tow force over sandwaves against wavelength / L"
    )
    _common_arguments(sandwaves, "sandwaves")
    sandwaves.add_argument(
        "--wavelength-ratios",
        type=float,
        nargs="+",
        metavar="RATIO",
        help="wavelengths over plough length L (default 0.5 1 2 5 10)",
    )
    sandwaves.add_argument(
        "--heights",
        type=float,
        nargs="+",
        metavar="METRES",
        help="crest-to-trough heights [m] (default 0.1 and 0.25 x the target depth)",
    )
    sandwaves.add_argument(
        "--wavelengths",
        type=float,
        default=2.0,
        metavar="N",
        help="wavelengths crossed in the measurement window (default 2)",
    )
    sandwaves.add_argument(
        "--settling-lengths",
        type=float,
        metavar="N",
        help="plough lengths between the end of the fade-in and the window (default 3)",
    )
    sandwaves.set_defaults(handler=_sandwaves)

    steering = studies.add_parser(
        "steering", help="lateral offset, drift and loads under a fixed steering angle"
    )
    _common_arguments(steering, "steering")
    steering.add_argument(
        "--angles",
        type=float,
        nargs="+",
        metavar="DEGREES",
        help="steering angles, port positive (default -8 -4 0 4 8; clipped; 0 added)",
    )
    steering.add_argument(
        "--bridle-offsets",
        type=float,
        nargs="+",
        metavar="METRES",
        help="sideways tow-point offsets, port positive (default 0)",
    )
    steering.add_argument(
        "--run-length", type=float, metavar="METRES", help="share travel per run (default 5 L)"
    )
    steering.set_defaults(handler=_steering)

    slopes = studies.add_parser(
        "slopes", help="attitude and loads on longitudinal and transverse slopes"
    )
    _common_arguments(slopes, "slopes")
    slopes.add_argument(
        "--angles",
        type=float,
        nargs="+",
        metavar="DEGREES",
        help="slope angles (default -6 -3 0 3 6)",
    )
    slopes.add_argument(
        "--directions",
        nargs="+",
        choices=("longitudinal", "transverse"),
        help="which slopes to sweep (default both)",
    )
    slopes.add_argument(
        "--time-domain",
        action="store_true",
        help="run each case in the time domain instead of solving the steady state",
    )
    slopes.add_argument(
        "--run-length",
        type=float,
        metavar="METRES",
        help="share travel of a time-domain run (default 3 L)",
    )
    slopes.set_defaults(handler=_slopes)

    towline = studies.add_parser(
        "towline", help="tow force and plough response with rigid, elastic, catenary, dynamic lines"
    )
    _common_arguments(towline, "towline")
    towline.add_argument(
        "--kinds",
        nargs="+",
        choices=("rigid", "elastic", "catenary", "dynamic"),
        help="towline models to compare (default all four)",
    )
    towline.add_argument(
        "--heave",
        type=_number_list,
        nargs="+",
        metavar="METRES",
        help="vessel heave amplitudes, e.g. 0,1 or 0 1 (default the deck's)",
    )
    towline.add_argument(
        "--duration", type=float, metavar="SECONDS", help="simulated time per run (default deck's)"
    )
    towline.add_argument(
        "--window",
        type=float,
        metavar="SECONDS",
        help="measurement window at the end of each run (default whole heave periods in "
        "the last half)",
    )
    towline.set_defaults(handler=_towline)
    return study


def _number_list(text: str) -> list[float]:
    """``"0,1"`` -> ``[0.0, 1.0]`` (argparse type of options that take comma lists)."""
    try:
        return [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"not a number or comma list of numbers: {text!r}"
        ) from None


def _sweep_options(arguments, scenario, name: str) -> dict:
    if arguments.scheduler is not None and arguments.workers is not None:
        raise ValueError("--workers sets the size of a local cluster; omit it with --scheduler")
    out = arguments.out
    return {
        "store": Path(out) if out else scenario.output_directory() / f"study_{name}",
        "workers": arguments.workers,
        "scheduler": arguments.scheduler,
        "progress": not arguments.quiet,
        "resume": not arguments.no_resume,
        "speed": arguments.speed,
    }


def _given(**values) -> dict:
    """Only the options the user gave, so the study functions' defaults apply otherwise."""
    return {name: value for name, value in values.items() if value is not None}


def _run_study(arguments, name: str, study, options: dict) -> int:
    from ploughsim.build import build_plough_model
    from ploughsim.deck.loader import DeckError, load_scenario
    from ploughsim.studies.sweep import SweepStoreError

    try:
        scenario = load_scenario(arguments.deck)
        build_plough_model(scenario)  # geometric checks before anything runs
        sweep_options = _sweep_options(arguments, scenario, name)
        dataset = study(scenario, **sweep_options, **options)
    except SweepStoreError as error:
        print(error, file=sys.stderr)
        return EXIT_STORE_ERROR
    except (DeckError, ValueError) as error:  # the deck, or an option value, was refused
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    print(results_table(dataset, name))
    store = sweep_options["store"]
    files = ["sweep.nc", *dataset.attrs.get("plot_files", "").split(", ")]
    print(f"study written to {store}/ ({', '.join(f for f in files if f)})")
    failed = int(np.sum(dataset["status"].values == "failed"))
    if failed:
        print(
            f"{failed} of {dataset['status'].size} cases failed (see failure_reason in "
            f"{store / 'sweep.nc'})",
            file=sys.stderr,
        )
    return 0


def _sandwaves(arguments) -> int:
    from ploughsim.studies.sandwaves import sandwave_study

    options = _given(
        wavelength_ratios=arguments.wavelength_ratios,
        heights=arguments.heights,
        wavelengths=arguments.wavelengths,
        settling_lengths=arguments.settling_lengths,
    )
    return _run_study(arguments, "sandwaves", sandwave_study, options)


def _steering(arguments) -> int:
    from ploughsim.studies.steering import steering_study

    options = _given(
        angles=arguments.angles,
        bridle_offsets=arguments.bridle_offsets,
        run_length=arguments.run_length,
    )
    return _run_study(arguments, "steering", steering_study, options)


def _slopes(arguments) -> int:
    from ploughsim.studies.slopes import slopes_study

    options = _given(
        angles=arguments.angles,
        directions=arguments.directions,
        run_length=arguments.run_length,
    )
    options["time_domain"] = arguments.time_domain
    return _run_study(arguments, "slopes", slopes_study, options)


def _towline(arguments) -> int:
    from ploughsim.studies.towline import towline_study

    heave = None
    if arguments.heave is not None:
        heave = [value for values in arguments.heave for value in values]
    options = _given(
        kinds=arguments.kinds,
        heave_amplitudes=heave,
        duration=arguments.duration,
        window=arguments.window,
    )
    return _run_study(arguments, "towline", towline_study, options)
