"""Command-line interface: ``ploughsim run | check | geometry | calibrate | study | ...``.

Exit codes: 0 success; 2 the deck was refused (nothing written), the results folder is
unusable (checked before the run), or for ``report`` the file is missing, unreadable or
not ploughsim results; 3 the run diverged (results up to the failure written); 4 the
results could not be written (full disk, read-only); 130 / 143 the run was stopped by
SIGINT (Ctrl-C) / SIGTERM (results up to then written); 1 any other failure.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

EXIT_DECK_ERROR = 2
EXIT_DIVERGED = 3
#: Longest ``check`` may take [s]; beyond it the deck is refused as uncheckable, not hung on.
CHECK_TIME_LIMIT = 50.0
EXIT_OUTPUT_ERROR = 4


def _shown_unit(units: str) -> tuple[str, float]:
    """The unit the console shows for a stored unit, and the factor to it (forces in kN)."""
    return {"N": ("kN", 1e-3)}.get(units, (units, 1.0))


#: Width of the channel column: the longest name with its side, "... starboard".
NAME_WIDTH = 34

#: Labels of the two sides of a per-side channel, in the order of its ``skid`` dimension.
SIDE_LABELS = ("port", "starboard")

#: Relative difference of the mean vessel and plough speeds above which the summary says
#: why they differ [-]: in calm water they agree to rounding.
SPEED_NOTE_THRESHOLD = 0.02


def _speed_note(summary: dict) -> list[str]:
    """Why vessel_speed and speed differ, when they do (a tow point moving in a sea)."""
    channels = summary["channels"]
    vessel, plough = channels["vessel_speed"]["mean"], channels["speed"]["mean"]
    if not isinstance(vessel, float) or abs(vessel - plough) <= SPEED_NOTE_THRESHOLD * plough:
        return []
    progress = summary["distance_m"] / summary["simulated_time_s"]
    return [
        f"  note: vessel_speed ({vessel:.4g} m/s) is the size of the tow point's horizontal "
        "velocity, the surge and sway",
        "  of its motion included: where the surge reverses the motion, its mean exceeds the "
        f"track speed. speed ({plough:.4g} m/s)",
        "  is the share tip's, whose oscillation the towline and the soil damp. The progress "
        f"over the run: {progress:.4g} m/s.",
    ]


#: The statistics of a channel over the steady window, in the order of the columns.
STATISTICS = ("mean", "minimum", "maximum")


def _row(label: str, mean: float, low: float, high: float, unit: str) -> str:
    """One channel row of the summary: mean, minimum and maximum in the shown unit."""
    return f"  {label:<{NAME_WIDTH}}{mean:>12.4g}{low:>12.4g}{high:>12.4g}  {unit}"


def _summary_table(summary: dict) -> str:
    from ploughsim.recording import variables as output_table

    channels = summary["channels"]
    lines = [
        f"{summary['title']}",
        f"termination: {summary['termination']}   simulated {summary['simulated_time_s']:.1f} s, "
        f"{summary['distance_m']:.2f} m",
    ]
    if summary["steady_window_start_s"] is None:  # stopped before its first step
        return "\n".join([*lines, "no steps recorded"])
    lines += [
        f"steady window from t = {summary['steady_window_start_s']:.1f} s:",
        f"  {'channel':<{NAME_WIDTH}}{'mean':>12}{'min':>12}{'max':>12}  unit",
    ]
    for name, values in channels.items():
        if not isinstance(values.get("mean"), float):
            continue
        unit, factor = _shown_unit(values["units"])
        statistics = (values[key] * factor for key in STATISTICS)
        lines.append(_row(name, *statistics, unit))
    for name in output_table.summarised(output_table.SUMMARY_SIDES):
        # one row a side, under the same mean/min/max columns as the other channels
        unit, factor = _shown_unit(channels[name]["units"])
        values = channels[name]
        for index, side in enumerate(SIDE_LABELS):
            statistics = (values[key][index] * factor for key in STATISTICS)
            lines.append(_row(f"{name} {side}", *statistics, unit))
    for name in output_table.summarised(output_table.SUMMARY_MAGNITUDE):
        unit, factor = _shown_unit(channels[name]["units"])
        lines.append(
            f"  {name} port (x, y, z, body frame): "
            + ", ".join(f"{v * factor:.4g}" for v in channels[name]["mean"][0])
            + f" {unit}"
        )
    lines.append(f"  energy balance error: {summary['energy_balance_error']:.2%}")
    lines.extend(_speed_note(summary))
    for event in summary["events"]:
        lines.append(
            f"  event {event['kind']} at t = {event['time']:.2f} s, {event['distance']:.2f} m"
        )
    return "\n".join(lines)


def _run(arguments) -> int:
    from ploughsim.deck.loader import DeckError, load_scenario
    from ploughsim.interruption import stop_on_signals
    from ploughsim.output.folder import OutputFolderError, prepare_output_folder

    try:
        scenario = load_scenario(arguments.deck)
        from ploughsim.build import build_plough_model

        build_plough_model(scenario)  # geometric checks before anything runs
    except DeckError as error:
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    out = Path(arguments.out) if arguments.out else scenario.output_directory()
    try:  # before the run, which may take hours: not after it
        created = prepare_output_folder(out)
    except OutputFolderError as error:
        print(f"cannot write results: {error}", file=sys.stderr)
        return EXIT_DECK_ERROR
    with stop_on_signals() as stop:
        code = _run_and_write(arguments, scenario, out, created, stop)
    if code == 0 and stop.requested:
        return stop.exit_code
    return code


def _run_and_write(arguments, scenario, out: Path, created: Path | None, stop) -> int:
    """Run the scenario streaming into ``out`` and write its result set there."""
    from ploughsim.deck.loader import DeckError
    from ploughsim.depth_range import steady_failure_message
    from ploughsim.output.folder import remove_if_empty
    from ploughsim.output.writers import STREAM_FILENAME, foreign_files
    from ploughsim.simulation import simulate
    from ploughsim.steady import SteadyStateError

    streamed = out / STREAM_FILENAME
    try:
        results = simulate(scenario, progress=not arguments.quiet, stream_to=streamed, stop=stop)
    except SteadyStateError as error:  # nothing to start from: the deck asks the impossible
        if created is not None:
            remove_if_empty(out, created)
        print(steady_failure_message(scenario, error), file=sys.stderr)
        return EXIT_DECK_ERROR
    except DeckError as error:  # refused on building the run (vessel route, motion file)
        if created is not None:
            remove_if_empty(out, created)
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    except OSError as error:  # a chunk could not be written: what is on disk may be torn
        try:
            streamed.unlink(missing_ok=True)
            if created is not None:
                remove_if_empty(out, created)
            left = ""
        except OSError:  # on a file system gone read-only nothing can be removed
            left = f"; the partial {streamed} could not be removed"
        print(f"cannot write results to {out}/ during the run: {error}{left}", file=sys.stderr)
        return EXIT_OUTPUT_ERROR
    documents = {}
    if arguments.report:
        from ploughsim.report import REPORT_FILENAME, build_report

        documents[REPORT_FILENAME] = build_report(results.data)
    output = scenario.deck.output
    try:
        files = results.write(
            out, plots=output.plots, documents=documents, timeseries_csv=output.csv
        )
    except OSError as error:
        print(
            f"cannot write results to {out}/: {error}; older results there are kept, this "
            f"run's are in {streamed}",
            file=sys.stderr,
        )
        return EXIT_OUTPUT_ERROR
    print(_summary_table(results.summary()))
    print(f"results written to {out}/ ({', '.join(sorted(p.name for p in files.values()))})")
    others = foreign_files(out)
    if others:
        print(f"left as they were in {out}/ (not written by ploughsim): {', '.join(others)}")
    if stop.requested:
        print(f"run stopped by signal {stop.signal_number}: {results.termination}", file=sys.stderr)
        return stop.exit_code
    if not results.completed:
        print(f"run stopped: {results.termination}", file=sys.stderr)
        return EXIT_DIVERGED
    return 0


def _report(arguments) -> int:
    from ploughsim.report import ReportInputError, write_report

    try:
        path = write_report(arguments.results, arguments.out)
    except ReportInputError as error:
        print(f"cannot make a report: {error}", file=sys.stderr)
        return EXIT_DECK_ERROR
    print(f"report written to {path} ({path.stat().st_size / 1e6:.1f} MB)")
    return 0


def _check(arguments) -> int:
    from ploughsim.build import build_plough_model
    from ploughsim.deck.loader import DeckError, load_scenario
    from ploughsim.depth_range import steady_failure_message
    from ploughsim.model.slope_check import slope_warnings
    from ploughsim.preconditions import CheckTimeout, check_run_preconditions, time_limit
    from ploughsim.route_assessment.cli import check_route
    from ploughsim.steady import SteadyStateError

    # the same validations as run before its first step (and, for a deck with a route to
    # assess, as route before its first solve), so that valid means runnable
    try:
        with time_limit(CHECK_TIME_LIMIT):
            scenario = load_scenario(arguments.deck)
            warnings = check_run_preconditions(scenario)
        with time_limit(CHECK_TIME_LIMIT):  # the route's own budget (its depth range solves)
            warnings += check_route(scenario)
    except DeckError as error:
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    except SteadyStateError as error:  # run would refuse it: so does check
        for message in slope_warnings(build_plough_model(scenario), 0.0):
            print(f"warning: {message}")  # they may say why
        print(steady_failure_message(scenario, error), file=sys.stderr)
        return EXIT_DECK_ERROR
    except CheckTimeout as error:
        print(f"{arguments.deck}: not checked: {error}", file=sys.stderr)
        return EXIT_DECK_ERROR
    for message in warnings:
        print(f"warning: {message}")
    print(f"{arguments.deck}: valid (sha256 {scenario.sha256})")
    return 0


def _geometry(arguments) -> int:
    from ploughsim.build.share import share_geometry_from_deck
    from ploughsim.deck.loader import DeckError, load_scenario
    from ploughsim.share.export import write_geometry_outputs

    try:
        scenario = load_scenario(arguments.deck)
        geometry = share_geometry_from_deck(scenario.deck.plough.share)
    except DeckError as error:
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    out = Path(arguments.out)
    files = write_geometry_outputs(geometry, out)
    for name, value in geometry.derived_quantities().items():
        print(f"  {name:<40}{value:>14.6g}")
    print(f"share geometry written to {out}/ ({', '.join(sorted(p.name for p in files.values()))})")
    return 0


def _parse_fixed(items: list[str]) -> dict[str, float]:
    fixed = {}
    for item in items:
        name, _, value = item.partition("=")
        fixed[name.strip()] = float(value)
    return fixed


def _calibrate(arguments) -> int:
    from ploughsim.calibration import (
        CalibrationError,
        TowLogError,
        calibrate,
        read_tow_log,
        write_calibrated_deck,
        write_outputs,
    )
    from ploughsim.deck.loader import DeckError, load_scenario

    try:
        scenario = load_scenario(arguments.deck)
        try:
            log = read_tow_log(arguments.log)
        except TowLogError as error:  # the log's own message may not say which file
            raise TowLogError(f"tow log {arguments.log}: {error}") from None
        fit = arguments.fit.split(",") if arguments.fit else None
        result = calibrate(scenario, log, fit=fit, fixed=_parse_fixed(arguments.fix))
    except (DeckError, TowLogError, CalibrationError, ValueError) as error:
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    out = Path(arguments.out)
    files = write_outputs(out, log, result)
    print(result.summary_text())
    if arguments.write_deck and result.converged:
        write_calibrated_deck(Path(arguments.deck), result, Path(arguments.write_deck))
        print(f"calibrated deck written to {arguments.write_deck}")
    print(f"calibration written to {out}/ ({', '.join(sorted(p.name for p in files))})")
    if not result.converged:  # a failed fit is not a result to build on
        print(f"calibration failed: {'; '.join(result.warnings[-1:])}", file=sys.stderr)
        return EXIT_DIVERGED
    return 0


def _presets(arguments) -> int:
    from ploughsim.deck.new_deck import preset_description
    from ploughsim.deck.presets import load_preset, preset_names

    if arguments.name is not None:
        try:
            print(preset_description(arguments.name), end="")
        except KeyError as error:
            print(f"ploughsim presets: {error.args[0]}", file=sys.stderr)
            return EXIT_DECK_ERROR
        return 0
    for kind in ("ploughs", "soils", "seabeds"):
        print(f"{kind}:")
        for name in preset_names(kind):
            data = load_preset(kind, name)
            print(f"  {name}: {data.get('description', '')}")
            for source in data.get("sources", []):
                print(f"      - {source}")
    return 0


def _new(arguments) -> int:
    from ploughsim.deck.errors import DeckError
    from ploughsim.deck.new_deck import new_deck_text
    from ploughsim.output.atomic import write_text_atomically

    path = Path(arguments.deck)
    if path.suffix != ".toml":
        print(f"ploughsim new: the deck must be a .toml file, got {path}", file=sys.stderr)
        return EXIT_DECK_ERROR
    if path.exists() and not arguments.force:
        print(f"ploughsim new: {path} exists; give --force to replace it", file=sys.stderr)
        return EXIT_DECK_ERROR
    if not path.parent.is_dir():
        print(f"ploughsim new: no folder {path.parent}/ to write {path.name} in", file=sys.stderr)
        return EXIT_DECK_ERROR
    try:
        text = new_deck_text(
            arguments.plough, arguments.soil, arguments.seabed, arguments.duration, path.stem
        )
    except DeckError as error:
        print(error, file=sys.stderr)
        return EXIT_DECK_ERROR
    write_text_atomically(path, text)  # whole or not at all
    print(
        f"deck written to {path}: check it with `ploughsim check {path}`, run it with "
        f"`ploughsim run {path}`"
    )
    return 0


def _schema(arguments) -> int:
    from ploughsim.deck.schema import Deck

    print(json.dumps(Deck.model_json_schema(), indent=2))
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``ploughsim`` command."""
    from ploughsim.version import __version__

    parser = argparse.ArgumentParser(prog="ploughsim", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"ploughsim {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a scenario deck and write results")
    run.add_argument("deck")
    run.add_argument("--out", help="results folder (default: the deck's output.directory)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument(
        "--report", action="store_true", help="also write report.html (self-contained HTML)"
    )
    run.set_defaults(handler=_run)
    report = commands.add_parser(
        "report",
        help="write a self-contained HTML report of a run's, a study's or a route's results",
    )
    report.add_argument(
        "results",
        help="results.nc of a run, sweep.nc of a study, or route.nc of a route assessment "
        "(or its folder)",
    )
    report.add_argument("--out", help="HTML file (default: report.html beside the results)")
    report.set_defaults(handler=_report)
    check = commands.add_parser("check", help="validate a deck only")
    check.add_argument("deck")
    check.set_defaults(handler=_check)
    geometry = commands.add_parser(
        "geometry", help="generate the share and mouldboard surface: STL, PNG, quantities"
    )
    geometry.add_argument("deck")
    geometry.add_argument("--out", required=True, help="folder for share.stl, .png, .csv")
    geometry.set_defaults(handler=_geometry)
    calibration = commands.add_parser(
        "calibrate", help="fit the soil model's coefficients to a measured tow log"
    )
    calibration.add_argument("deck")
    calibration.add_argument("log", help="CSV with depth, speed, tow_force (units in headers)")
    calibration.add_argument("--out", default="calibration", help="folder for the fit outputs")
    calibration.add_argument("--fit", help="comma-separated parameters to fit (default: all)")
    calibration.add_argument(
        "--fix", action="append", default=[], metavar="NAME=VALUE", help="hold a parameter"
    )
    calibration.add_argument("--write-deck", help="write a deck with the fitted values here")
    calibration.set_defaults(handler=_calibrate)
    from ploughsim.studies.cli import add_study_commands

    add_study_commands(commands)
    from ploughsim.route_assessment.cli import add_route_command

    add_route_command(commands)
    presets = commands.add_parser(
        "presets", help="list the presets, or show one preset's values, units and sources"
    )
    presets.add_argument("name", nargs="?", help="a preset's name: show its values")
    presets.set_defaults(handler=_presets)
    new = commands.add_parser(
        "new", help="write a complete, commented deck from a plough, a soil and a seabed preset"
    )
    new.add_argument("deck", help="the .toml file to write")
    new.add_argument("--plough", required=True, help="plough preset (ploughsim presets)")
    new.add_argument("--soil", required=True, help="soil preset")
    new.add_argument("--seabed", default="flat", help="seabed preset: flat (default), slope, ...")
    new.add_argument(
        "--duration", help='solver.duration to write, e.g. "60 s" (default: the job\'s)'
    )
    new.add_argument("--force", action="store_true", help="replace an existing file")
    new.set_defaults(handler=_new)
    commands.add_parser("schema", help="print the deck's JSON Schema").set_defaults(handler=_schema)
    arguments = parser.parse_args(argv)
    try:
        return arguments.handler(arguments)
    except BrokenPipeError:
        # the reader went away (``ploughsim presets | head``): not an error of ours; point
        # stdout at devnull so the interpreter's final flush does not raise again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
