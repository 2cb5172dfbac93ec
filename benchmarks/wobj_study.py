"""Monte Carlo of the whole calibration (issue 10, section 5): work-object errors and u95 coverage.

Run ``python benchmarks/wobj_study.py [--repeats K] [--quick] [--jobs J]`` (``make wobj-study``).

Each run is ``spherecal demo`` (spherecal.demo: teach, scCalibrate with the cup TCP
calibration and \\Contact probing, the offline program before and after) with its own seed, in
the default scenario ``fixture-irb1600id`` and in copies of it with one term removed, to say
which term limits the result: no play (``noise.play_deg`` zero), no random error at all (every
``noise`` key zero), no kinematic errors (``robot.joint_offset_deg`` and ``link_error_mm``
zero). The runs pass wide residual tolerances (``\\MaxErr``/``\\MeanErr`` TOLERANCE mm) so
that the study sees every run's residuals; it counts how many the library's defaults
(SC_WOBJ_MAXERR, SC_WOBJ_MEANERR of rapid/WobjCalib.mod) would refuse.

Printed per series: the position error of the corrected work object (the largest distance over
the fixture's sphere points to the effective truth, spherecal.demo), with the TCP's error
included as well (against the effective frame of the true TCP), the rotation error, how often
u95_position_mm and u95_rotation_deg cover the true errors, the verification error, the
offline program's largest error before and after, DefAccFrame's residuals, and the goals
(0.05 mm, 0.01 deg, program 0.1 mm) met in which share of runs.
"""

from __future__ import annotations

import dataclasses
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from spherecal import demo
from spherecal.cell.scenario import PRESETS, NoiseData, Scenario, load_scenario
from spherecal.rapid.errors import RapidError
from spherecal.rapidlib import RAPID_DIR
from spherecal.wobjcal import MAX_ERR_MM, MEAN_ERR_MM

sys.path.insert(0, str(Path(__file__).resolve().parent))
from repeatability_study import print_report, study_arguments, versions

REPEATS = 200
QUICK_REPEATS = 2
#: Residual tolerances of the study's runs (mm): wide, so that no good run is refused.
TOLERANCE = 1.0
WIDE = {"MaxErr": TOLERANCE, "MeanErr": TOLERANCE}
SCENARIO = demo.DEFAULT_SCENARIO
PERCENTILE = 95
#: The library files whose versions the numbers belong to (printed as git blob ids).
LIBRARY = ("scFlow.mod", "WobjCalib.mod", "scLocate.mod", "scProbe.mod", "TcpCalib.mod")


def _no_play(s: Scenario) -> Scenario:
    return dataclasses.replace(s, noise=dataclasses.replace(s.noise, play_deg=(0.0,) * 6))


def _no_noise(s: Scenario) -> Scenario:
    """Every random error off: the noise table and SearchL's latch jitter."""
    motion = dataclasses.replace(s.motion, search_latency_jitter=0.0)
    return dataclasses.replace(s, noise=NoiseData(), motion=motion)


def _no_kinematics(s: Scenario) -> Scenario:
    robot = dataclasses.replace(s.robot, joint_offset_deg=(0.0,) * 6, link_error_mm=(0.0,) * 6)
    return dataclasses.replace(s, robot=robot)


#: The series: name -> what it changes in the default scenario.
SERIES: dict[str, Callable[[Scenario], Scenario]] = {
    "default": lambda s: s,
    "no play": _no_play,
    "no random error": _no_noise,
    "no kinematic errors": _no_kinematics,
}


def one_run(series: str, seed: int) -> dict[str, Any]:
    """One demo run of a series: its numbers, or the RAPID error that ended it."""
    scenario = SERIES[series](load_scenario(SCENARIO))
    with tempfile.TemporaryDirectory(prefix="spherecal-study-") as home:
        try:
            run = demo.Demo(scenario, seed, Path(home), demo.ANSWERS, None, WIDE).run()
        except RapidError as err:
            return {"error": err.name}
    w, p = run.wobj, run.program
    return {
        "pos": w.position_error_mm,
        "pos_tcp": w.position_error_true_tcp_mm,
        "rot": w.rotation_error_deg,
        "u95_pos": w.u95_position_mm,
        "u95_rot": w.u95_rotation_deg,
        "max_err": w.max_err_mm,
        "mean_err": w.mean_err_mm,
        "verify": run.verify_error_mm,
        "tcp": run.tcp_error_mm,
        "before": p.error_mm_before if p else float("nan"),
        "after": p.error_mm_after if p else float("nan"),
        "goals": [float("nan") if v is None else v for _, v in run.goal_values()],
    }


def run_series(series: str, repeats: int, jobs: int) -> list[dict[str, Any]]:
    seeds = range(1000, 1000 + repeats)
    if jobs <= 1:
        return [one_run(series, k) for k in seeds]
    with ProcessPoolExecutor(jobs) as pool:
        return list(pool.map(one_run, [series] * repeats, seeds))


def _stats(values: np.ndarray) -> str:
    return (
        f"{values.mean():8.4f}{np.percentile(values, PERCENTILE):8.4f}{values.max():8.4f}"
        if values.size
        else f"{'-':>8}" * 3
    )


COLUMNS = (
    ("position error, mm", "pos"),
    ("  with the TCP's error", "pos_tcp"),
    ("rotation error, deg", "rot"),
    ("u95 position, mm", "u95_pos"),
    ("u95 rotation, deg", "u95_rot"),
    ("verification error, mm", "verify"),
    ("TCP error (flange), mm", "tcp"),
    ("program before, mm", "before"),
    ("program after, mm", "after"),
    ("DefAccFrame MaxErr, mm", "max_err"),
    ("DefAccFrame MeanErr, mm", "mean_err"),
)


def series_table(name: str, runs: list[dict[str, Any]]) -> tuple[str, dict[str, float]]:
    """One series' table and its shares (goals met, coverage, refused by the defaults)."""
    good = [r for r in runs if "error" not in r]
    errors = sorted({r["error"] for r in runs if "error" in r})
    col = {key: np.array([r[key] for r in good], dtype=np.float64) for _, key in COLUMNS}
    lines = [
        f"Series {name}: {len(good)} of {len(runs)} runs completed"
        + (f" (ended in {', '.join(errors)})" if errors else ""),
        f"{'':<26}{'mean':>8}{f'p{PERCENTILE}':>8}{'max':>8}",
    ]
    lines += [f"{label:<26}{_stats(col[key])}" for label, key in COLUMNS]
    n = max(len(good), 1)
    goals = np.array([r["goals"] for r in good], dtype=np.float64).reshape(-1, len(demo.GOALS))
    share = {
        "covered_pos": float(np.sum(col["pos"] <= col["u95_pos"])) / n,
        "covered_rot": float(np.sum(col["rot"] <= col["u95_rot"])) / n,
        "goals": [float(np.sum(goals[:, i] <= g.limit)) / n for i, g in enumerate(demo.GOALS)],
        "refused": float(np.sum((col["max_err"] > MAX_ERR_MM) | (col["mean_err"] > MEAN_ERR_MM)))
        / n,
    }
    lines += [
        f"u95 covers the true error: position {share['covered_pos']:.1%}, rotation "
        f"{share['covered_rot']:.1%} of the runs (aimed at 95 %)",
        "goals met: "
        + ", ".join(
            f"{g.name} <= {g.limit:g} {g.unit} in {met:.1%}"
            for g, met in zip(demo.GOALS, share["goals"], strict=True)
        ),
        f"refused by the default tolerances (MaxErr {MAX_ERR_MM:g}, MeanErr {MEAN_ERR_MM:g} mm): "
        f"{share['refused']:.1%}",
    ]
    return "\n".join(lines), share


def p95(runs: list[dict[str, Any]], goal: int) -> float:
    """The p95 of one goal's value (an index into demo.GOALS) over a series' completed runs."""
    values = [r["goals"][goal] for r in runs if "error" not in r]
    return float(np.percentile(values, PERCENTILE)) if values else float("nan")


def goal_lines(results: dict[str, list[dict[str, Any]]]) -> list[str]:
    """The issue's goals (demo.GOALS) on the default series' p95, met or not, and the same
    p95 in every series: the series that meets a goal names the term that limits it."""
    out = []
    for i, goal in enumerate(demo.GOALS):
        value = p95(results["default"], i)
        verdict = "met" if value <= goal.limit else "NOT met"
        others = ", ".join(f"{name} {p95(runs, i):.4f}" for name, runs in results.items())
        out.append(
            f"Goal: {goal.name} <= {goal.limit:g} {goal.unit} (p{PERCENTILE}): {verdict} "
            f"({value:.4f}); p{PERCENTILE} by series: {others}"
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    args = study_arguments(argv, __doc__ or "", REPEATS, QUICK_REPEATS)
    t0 = time.time()
    results = {name: run_series(name, args.repeats, args.jobs) for name in SERIES}
    head = [
        f"Work-object calibration, Monte Carlo: {args.repeats} runs per series (seeds 1000..), "
        f"scenario {SCENARIO}, spherecal demo's flow (cup TCP, \\Contact, 8 touches)",
        versions(
            {
                **{f"rapid/{name}": RAPID_DIR / name for name in LIBRARY},
                "spherecal/demo.py": Path(demo.__file__),
                f"{SCENARIO}.toml": PRESETS / f"{SCENARIO}.toml",
            }
        ),
    ]
    tables = [series_table(name, runs)[0] for name, runs in results.items()]
    goals = goal_lines(results)
    print_report(head, "\n\n".join([*tables, "\n".join(goals)]), t0)
    met = all(p95(results["default"], i) <= g.limit for i, g in enumerate(demo.GOALS))
    return 0 if met else 1


if __name__ == "__main__":
    sys.exit(main())
