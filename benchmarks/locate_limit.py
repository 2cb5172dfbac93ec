"""The limit and cycle time of scLocateSphere (rapid/scLocate.mod) in the thesis cell.

Run ``python benchmarks/locate_limit.py [--random N]``.

The sphere stays at its true place; its nominal centre (where the harness teaches Reference,
like ``spherecal.probing.reference_target``) is moved by E mm in a direction. Per direction
(the ten along and against the five touch lines, where the geometry puts the limit, and N
random ones) a bisection finds the largest E at which scLocateSphere still returns a centre
within 1 mm of the truth: the smallest over the directions is the measured limit, printed
beside the derived one (Reach). Then the cycle time (ClkRead) at 0 and 5 mm, and the error of
ProbeSphere's fit (8 points) taught at the located centre, 5 mm off, against taught at the
truth, per mode (mean over four runs). docs/api.md, scLocateSphere, quotes this output.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import Any

import numpy as np
from spherecal.cell.scenario import load_scenario
from spherecal.cell.transforms import quat_to_matrix
from spherecal.probing import Prober, reference_target
from spherecal.rapid.errors import RapidError
from spherecal.rapidlib import rapid_num

THESIS = load_scenario("thesis-irb1600id")
TRUE = np.array(THESIS.spheres[0].centre)
RC = 15.0
REACH = rapid_num("scLocate.mod", "SC_LOC_REACH")


def cell(shift: np.ndarray, seed: int = 1) -> tuple[Prober, list[Any]]:
    sp = THESIS.spheres[0]
    nominal = tuple(float(v) for v in TRUE + shift)
    scen = dataclasses.replace(THESIS, spheres=(dataclasses.replace(sp, nominal_centre=nominal),))
    prober = Prober(scen, seed=seed)
    return prober, reference_target(prober.ctrl, prober.tool, nominal, RC)


def locate(
    shift: np.ndarray, seed: int = 1, **options: Any
) -> tuple[Prober, dict[str, Any] | None]:
    prober, ref = cell(shift, seed)
    try:
        out = prober.locate(ref, ContactRadius=RC, Located=ref, CycleTime=0.0, **options)
    except RapidError:
        return prober, None
    return prober, out


def found(shift: np.ndarray) -> bool:
    _, out = locate(shift)
    return out is not None and float(np.linalg.norm(np.array(out["Centre"]) - TRUE)) < 1.0


def limit_along(d: np.ndarray, hi: float = 2.0 * REACH, tol: float = 0.05) -> float:
    lo = 0.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if found(mid * d) else (lo, mid)
    return lo


def touch_lines() -> list[np.ndarray]:
    """World directions of the five touch lines (tool frame of Reference, as in scLocate.mod)."""
    _, ref = cell(np.zeros(3))
    rot = quat_to_matrix(np.array(ref[1]))
    t = math.radians(45.0)
    dirs = [np.array([0.0, 0.0, -1.0])] + [
        np.array([math.sin(t) * math.sin(p), math.sin(t) * math.cos(p), -math.cos(t)])
        for p in np.radians([0.0, 90.0, 180.0, 270.0])
    ]
    return [rot @ d for d in dirs]


def fine_error(prober: Prober, ref: list[Any], mode: str) -> float:
    pts = prober.probe(
        ref, 8, ContactRadius=RC, Settle=THESIS.motion.probe_settle, **prober.mode_options(mode)
    )
    return float(np.linalg.norm(np.array(prober.fit(pts, list(TRUE))[0]) - TRUE))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--random", type=int, default=10, help="random directions besides the lines (>= 4)"
    )
    args = ap.parse_args()
    if args.random < 4:
        ap.error("--random must be at least 4: the 5 mm runs use the first four directions")
    rng = np.random.default_rng(1)
    lines = touch_lines()
    dirs = [s * d for d in lines for s in (1.0, -1.0)]
    rand = rng.normal(size=(args.random, 3))
    dirs += list(rand / np.linalg.norm(rand, axis=1, keepdims=True))
    limits = [limit_along(d) for d in dirs]
    k = int(np.argmin(limits))
    print(f"derived limit: Reach = {REACH:.1f} mm (less the undetected depth of a touch)")
    print(
        f"measured limit: {min(limits):.2f} mm (worst of {len(dirs)} directions, "
        f"{'a touch line' if k < 10 else 'random'}); along the lines "
        f"{min(limits[:10]):.2f}..{max(limits[:10]):.2f}, random "
        f"{min(limits[10:], default=math.nan):.2f}..{max(limits[10:], default=math.nan):.2f}"
    )
    five = [5.0 * d for d in rand[:4] / np.linalg.norm(rand[:4], axis=1, keepdims=True)]
    for label, shifts in (("0 mm", [np.zeros(3)]), ("5 mm", five)):
        runs = [locate(s)[1] for s in shifts]
        times = [r["CycleTime"] for r in runs if r is not None]
        errs = [np.linalg.norm(np.array(r["Centre"]) - TRUE) for r in runs if r is not None]
        print(
            f"{label}: cycle time {np.mean(times):.1f} s (mean of {len(times)}), coarse centre "
            f"error up to {max(errs):.2f} mm"
        )
    errs40 = []
    for s in five:
        out40 = locate(s, Softness=40.0)[1]
        assert out40 is not None
        errs40.append(np.linalg.norm(np.array(out40["Centre"]) - TRUE))
    print(f"5 mm at Softness 40 (ProbeSphere's default): coarse error up to {max(errs40):.2f} mm")
    for mode in ("soft", "zero-force", "contact"):
        located = []
        for seed, shift in enumerate(five, start=1):
            prober, out = locate(shift, seed)
            assert out is not None
            located.append(fine_error(prober, out["Located"], mode))
        truth = [fine_error(*cell(np.zeros(3), seed), mode) for seed in range(1, 5)]
        print(
            f"ProbeSphere {mode}: error {np.mean(located):.3f} mm at the located centre (5 mm off),"
            f" {np.mean(truth):.3f} mm taught at the truth (means of 4)"
        )


if __name__ == "__main__":
    main()
