"""The ``spherecal`` command: check and run RAPID modules on the virtual controller."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from . import __version__, logcheck
from .cell.scenario import ScenarioError
from .demo import DEFAULT_SCENARIO, DEFAULT_SEED, run_demo, summary
from .probing import DEFAULT_MODE, MIN_POINTS, MODES, max_points, probe_scenario
from .rapid.controller import VirtualController
from .rapid.errors import CheckFailed, RapidError
from .rapid.robotware import DEFAULT_TARGET, TARGETS
from .report import write_plots, write_report
from .tcp import MIN_POSES
from .tcpcal import (
    DEFAULT_METHOD,
    DEFAULT_POSES,
    METHODS,
    MIN_TILT,
    TcpRun,
    calibrate_tcp,
    max_poses,
    max_tilt,
)

RAPID_SUFFIXES = (".mod", ".sys", ".modx", ".sysx")
EXIT_RAPID_ERROR = 1
EXIT_CHECK_ERROR = 2
EXIT_INTERNAL = 3
#: One realistic command line per subcommand, shown by its --help (and tested to parse).
EXAMPLES = {
    "check": "spherecal check --robotware all rapid/",
    "run": "spherecal run prog.mod --main main --answers answers.txt --scenario ideal --seed 1",
    "probe": "spherecal probe --scenario thesis-irb1600id --mode contact --points 12 --seed 1",
    "tcp": "spherecal tcp --scenario thesis-irb1600id --method cup --poses 12 --tilt 25 --json",
    "demo": "spherecal demo --scenario fixture-irb1600id --seed 7 --out out",
    "fit": "spherecal fit out/home/SphereCal/SC_20260101_080000.csv --plot out/fit.png",
}


def rapid_files(paths: Sequence[str]) -> list[Path]:
    """The module files named, with directories expanded to their RAPID files (sorted)."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(
                sorted(f for f in p.iterdir() if f.suffix.lower() in RAPID_SUFFIXES and f.is_file())
            )
        else:
            out.append(p)
    return out


def _report_check(exc: CheckFailed) -> int:
    for problem in exc.problems:
        print(problem, file=sys.stderr)
    return EXIT_CHECK_ERROR


def _tasks(paths: Sequence[str]) -> list[tuple[str, list[Path]]]:
    """Each directory is one task; the files named directly form one task together."""
    files = [p for p in paths if not Path(p).is_dir()]
    tasks = [(p, rapid_files([p])) for p in paths if Path(p).is_dir()]
    return ([(" ".join(files), [Path(f) for f in files])] if files else []) + tasks


def cmd_check(args: argparse.Namespace) -> int:
    """Check each task (a directory, or the files named) and report every problem."""
    status = 0
    for target, files in _tasks(args.paths):
        missing = [f for f in files if not f.is_file()]
        if missing:
            print(f"{missing[0]}: no such file", file=sys.stderr)
            status = EXIT_CHECK_ERROR
            continue
        if not files:
            print(f"{target}: no RAPID modules")
            continue
        try:
            VirtualController().load(files, strict=True, target=TARGETS[args.robotware])
        except CheckFailed as exc:
            status = _report_check(exc)
            continue
        print(f"{target}: {len(files)} module(s), no problems")
    return status


def cmd_run(args: argparse.Namespace) -> int:
    """Load the files as one task, run the entry routine, print the pendant to stdout."""
    answers: list[str] = []
    if args.answers:
        answers = Path(args.answers).read_text(encoding="latin-1").splitlines()
    files = rapid_files(args.files)
    if not files:
        print(f"{' '.join(args.files)}: no RAPID modules", file=sys.stderr)
        return EXIT_CHECK_ERROR
    for f in files:
        if not f.is_file():
            print(f"{f}: no such file", file=sys.stderr)
            return EXIT_CHECK_ERROR
    ctrl = VirtualController(
        home=args.home, answers=answers, echo=print, scenario=args.scenario, seed=args.seed
    )
    try:
        prog = ctrl.load(files)
    except CheckFailed as exc:
        return _report_check(exc)
    for warning in prog.task.warnings:
        print(warning, file=sys.stderr)
    status = 0
    try:
        prog.run(args.main)
    except RapidError as err:
        print(str(err), file=sys.stderr)
        status = EXIT_RAPID_ERROR
    if args.stats:
        print(f"statements: {prog.statements}", file=sys.stderr)
    return status


def cmd_probe(args: argparse.Namespace) -> int:
    """ProbeSphere and FitSphere in the virtual cell for every sphere of a scenario."""
    try:
        run = probe_scenario(args.scenario, args.points, args.seed, args.start_angle, args.mode)
    except RapidError as err:
        print(f"mode {args.mode}: {err}", file=sys.stderr)
        return EXIT_RAPID_ERROR
    if args.json:
        print(json.dumps(run.as_json()))
        return 0
    print(f"mode {run.mode}: {MODES[run.mode]}")
    print(
        f"{'sphere':<8} {'true centre':>28} {'fitted centre':>28} {'error':>7} {'radius':>7} "
        f"{'rms':>6} {'u95':>6}"
    )
    for s in run.spheres:
        true = " ".join(f"{v:9.3f}" for v in s.true_centre)
        fitted = " ".join(f"{v:9.3f}" for v in s.fitted_centre)
        u95 = f"{s.coverage * max(s.sigma):6.3f}" if s.coverage > 0 else f"{'-':>6}"
        print(
            f"{s.name:<8} {true:>28} {fitted:>28} {s.error_mm:7.3f} {s.radius:7.3f} "
            f"{s.rms:6.3f} {u95}"
        )
    print(
        f"cycle time {run.cycle_time_s:.1f} s (simulated); mm throughout; u95: the largest "
        "95 % half-width of a fitted centre coordinate (k2 * sigma) - random error only"
    )
    return 0


def _located(err: RapidError) -> str:
    """A RAPID error as ``file:line:col: NAME (errno): message`` (where it occurred)."""
    where = f"{err.pos}: " if err.pos is not None else ""
    return f"{where}{err.name} ({err.errno}): {err.message}"


def cmd_tcp(args: argparse.Namespace) -> int:
    """TcpCalib.mod in the virtual cell: calibrate the probe TCP from the scenario's CAD tool."""
    try:
        run = calibrate_tcp(args.scenario, args.poses, args.tilt, args.seed, args.method)
    except RapidError as err:
        print(_located(err), file=sys.stderr)
        return EXIT_RAPID_ERROR
    if args.json:
        print(json.dumps(run.as_json()))
        return 0
    print(tcp_table(run))
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """The whole calibration in the virtual cell (spherecal.demo), the pendant dialogue live,
    then the summary; report.json and the plots in --out."""
    out = Path(args.out)
    try:
        run = run_demo(args.scenario, args.seed, out, echo=print)
    except RapidError as err:
        print(_located(err), file=sys.stderr)
        return EXIT_RAPID_ERROR
    print(summary(run))
    print(f"wrote {write_report(run, out)}")
    try:
        plots = write_plots(run, out)
    except ImportError:
        print(
            "spherecal demo: the plots need matplotlib: pip install 'spherecal[demo]'",
            file=sys.stderr,
        )
        return EXIT_CHECK_ERROR
    for path in plots:
        print(f"wrote {path}")
    return 0


def cmd_fit(args: argparse.Namespace) -> int:
    """Re-check a scCalibrate log with the numpy reference (spherecal.logcheck)."""
    try:
        log = logcheck.read_log(Path(args.log))
        lines, good = logcheck.report(log)
    except logcheck.LogError as exc:
        print(exc, file=sys.stderr)
        return EXIT_CHECK_ERROR
    print("\n".join(lines))
    if args.plot:
        try:
            print(f"wrote {logcheck.plot(log, Path(args.plot))}")
        except ImportError:
            print(
                "spherecal fit: --plot needs matplotlib: pip install 'spherecal[demo]'",
                file=sys.stderr,
            )
            return EXIT_CHECK_ERROR
    failed = logcheck.failure(log)
    if failed:
        print(failed, file=sys.stderr)
        return EXIT_CHECK_ERROR
    return 0 if good else EXIT_RAPID_ERROR


def tcp_table(run: TcpRun) -> str:
    """The result as rows x, y, z of the flange frame, with what each row is."""
    u95 = [run.k2 * s for s in run.sigma_mm] if run.k2 > 0 else None

    def row(label: str, values: Sequence[float] | None) -> str:
        cells = "".join(f"{v:11.3f}" for v in values) if values else f"{'-':>11}" * 3
        return f"{label:<28}{cells}"

    return "\n".join(
        [
            f"Probe TCP in the flange (tool0) frame, mm: method {run.method}, {run.poses} poses",
            f"{'':<28}{'x':>11}{'y':>11}{'z':>11}",
            row("true TCP (the cell's)", run.true_tcp),
            row("start: the CAD tool", run.start_tcp),
            row("calibrated", run.calibrated),
            row(
                "calibrated - true",
                [c - t for c, t in zip(run.calibrated, run.true_tcp, strict=True)],
            ),
            row("u95: +/- k2 * sigma", u95),
            f"error to the true TCP {run.error_mm:.3f} mm; residuals |R_i tcp + o_i - point|: "
            f"mean {run.mean_residual_mm:.3f}, max {run.max_residual_mm:.3f} mm",
            f"fixed point (world) {' '.join(f'{v:.3f}' for v in run.point)}; cycle time "
            f"{run.cycle_time_s:.1f} s (simulated); u95 is the random error only",
        ]
    )


def _tilt(text: str) -> float:
    """A --tilt: a finite angle of at least MIN_TILT and at most the largest tilt TcpCalib.mod
    takes."""
    value, high = float(text), max_tilt()
    if not (math.isfinite(value) and MIN_TILT <= value <= high):
        raise argparse.ArgumentTypeError(
            f"a tilt in {MIN_TILT:g}..{high:g} degrees, not {text} (the coarse pass tilts by "
            f"half of it, and less fixes the TCP too weakly: ERR_SC_RANKDEF)"
        )
    return value


def _seed(text: str) -> int:
    """A --seed: an integer >= 0 (numpy's generators take no negative seed)."""
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"a seed is an integer >= 0, not {value}")
    return value


def _count(unit: str, routine: str, low: int, high: Callable[[], int]) -> Callable[[str], int]:
    """An argument type for a count the RAPID routine takes, low..high() (read from its
    module); the message names the routine and the range."""

    def parse(text: str) -> int:
        value, top = int(text), high()
        if not low <= value <= top:
            raise argparse.ArgumentTypeError(f"{value} {unit}: {routine} takes {low}..{top}")
        return value

    parse.__name__ = "integer"  # argparse's "invalid integer value" for a non-integer
    return parse


_points = _count("touches", "ProbeSphere", MIN_POINTS, max_points)  # SC_PRB_MAXPTS
_poses = _count("poses", "TcpCalib.mod", MIN_POSES, max_poses)  # SC_TCP_MAXPOSES


def _angle(text: str) -> float:
    """A --start-angle: a finite angle of at most 360 degrees either way."""
    value = float(text)
    if not (math.isfinite(value) and abs(value) <= 360):
        raise argparse.ArgumentTypeError(f"an angle in -360..360 degrees, not {text}")
    return value


def _epilog(*examples: str) -> str:
    """The --help's closing lines: the command lines given, as typed."""
    return "example:\n" + "".join(f"  {e}\n" for e in examples)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="spherecal",
        description=__doc__,
        epilog=_epilog(
            EXAMPLES["demo"], EXAMPLES["check"].replace("spherecal", "python -m spherecal", 1)
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    def sub(name: str, help: str) -> argparse.ArgumentParser:
        return commands.add_parser(
            name,
            help=help,
            epilog=_epilog(EXAMPLES[name]),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )

    p = sub("check", help="check RAPID modules as a controller would load them")
    p.add_argument("paths", nargs="+", help="module files or directories (one task each)")
    p.add_argument(
        "--robotware",
        choices=sorted(TARGETS),
        default=DEFAULT_TARGET,
        help=f"RobotWare versions the code must load on (default: {DEFAULT_TARGET})",
    )
    p.set_defaults(func=cmd_check)
    p = sub("run", help="run RAPID modules on the virtual controller")
    p.add_argument("files", nargs="+", help="module files (or directories) of one task")
    p.add_argument("--main", default="main", help="entry PROC (default: main)")
    p.add_argument("--answers", help="file of pendant answers, one per line")
    p.add_argument("--stats", action="store_true", help="print the statement count on stderr")
    p.add_argument("--home", help="directory that HOME: maps to (default: a temporary one)")
    p.add_argument("--scenario", help="robot cell preset or TOML file (default: ideal)")
    p.add_argument("--seed", type=_seed, default=None, help="seed of the cell's noise (>= 0)")
    p.set_defaults(func=cmd_run)
    p = sub("probe", help="probe every sphere of a scenario in the virtual cell")
    p.add_argument("--scenario", required=True, help="preset name or TOML file")
    p.add_argument(
        "--points",
        type=_points,
        default=8,
        help="touches per sphere (4..SC_PRB_MAXPTS of scProbe.mod)",
    )
    p.add_argument("--seed", type=_seed, default=None, help="seed of the cell's noise (>= 0)")
    p.add_argument(
        "--start-angle", type=_angle, default=0.0, help="spiral start angle, deg (-360..360)"
    )
    p.add_argument(
        "--mode",
        choices=MODES,
        default=DEFAULT_MODE,
        help="; ".join(f"{name}: {text}" for name, text in MODES.items())
        + f" (default {DEFAULT_MODE})",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_probe)
    p = sub("tcp", help="calibrate the probe TCP in the virtual cell (TcpCalib.mod)")
    p.add_argument("--scenario", required=True, help="preset name or TOML file")
    p.add_argument(
        "--poses",
        type=_poses,
        default=DEFAULT_POSES,
        help=f"poses (orientations), {MIN_POSES}..SC_TCP_MAXPOSES of TcpCalib.mod "
        f"(default {DEFAULT_POSES})",
    )
    p.add_argument(
        "--tilt",
        type=_tilt,
        default=None,
        help=f"tilt of every pose from the start, deg, {MIN_TILT:g}..SC_TCP_MAXTILT of "
        "TcpCalib.mod (default 25)",
    )
    p.add_argument("--seed", type=_seed, default=None, help="seed of the cell's noise (>= 0)")
    p.add_argument(
        "--method",
        choices=METHODS,
        default=DEFAULT_METHOD,
        help=f"cup: seat the probe in the calibration cup; sphere: probe the reference sphere "
        f"(default {DEFAULT_METHOD})",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_tcp)
    p = sub(
        "demo", help="calibrate the TCP and the fixture's work object in the virtual cell (scFlow)"
    )
    p.add_argument(
        "--scenario",
        default=DEFAULT_SCENARIO,
        help=f"preset name or TOML file with a [fixture] and a [cup] (default {DEFAULT_SCENARIO})",
    )
    p.add_argument(
        "--seed",
        type=_seed,
        default=DEFAULT_SEED,
        help=f"seed of the cell's noise (>= 0, default {DEFAULT_SEED})",
    )
    p.add_argument(
        "--out",
        default="out",
        help="directory of report.json and the plots; HOME: of the controller is its home/ "
        "(default out)",
    )
    p.set_defaults(func=cmd_demo)
    p = sub("fit", help="re-check a scCalibrate log (docs/log-format.md) with the numpy reference")
    p.add_argument("log", help="the CSV log (HOME:/SphereCal/SC_<date>_<time>.csv)")
    p.add_argument("--plot", help="PNG of the points, both fitted spheres and the residuals")
    p.set_defaults(func=cmd_fit)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (OSError, UnicodeError, ScenarioError) as exc:
        print(f"spherecal: {exc}", file=sys.stderr)
        return EXIT_CHECK_ERROR
    except RecursionError:
        print("spherecal: the program nests too deeply for the interpreter", file=sys.stderr)
        return EXIT_INTERNAL
    except Exception as exc:  # a bug of ours: say so, but never show a traceback to a user
        print(
            f"spherecal: internal error ({type(exc).__name__}: {exc}); please report it",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
