"""Small version of benchmarks/wobj_study.py (the full run: 200 runs per series)."""

from __future__ import annotations

import contextlib
import io
from types import ModuleType

import pytest


@pytest.fixture(scope="module")
def study(load_bench) -> ModuleType:
    return load_bench("wobj_study")


@pytest.fixture(scope="module")
def quick(study: ModuleType) -> tuple[int, str]:
    """``--quick`` in this process: the exit status and stdout."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        code = study.main(["--quick", "--jobs", "1"])
    return code, out.getvalue()


def series(text: str, name: str) -> dict[str, list[float]]:
    """One series' table: row label -> mean, p95, max."""
    (block,) = [b for b in text.split("\n\n") if b.startswith(f"Series {name}: ")]
    rows = block.splitlines()[2:13]
    return {r[:26].strip(): [float(v) for v in r[26:].split()] for r in rows}


def test_every_series_completes_and_the_correction_helps(
    quick: tuple[int, str], study: ModuleType
) -> None:
    _, text = quick
    for name in study.SERIES:
        assert (
            f"Series {name}: {study.QUICK_REPEATS} of {study.QUICK_REPEATS} runs completed" in text
        )
        got = series(text, name)
        assert len(got) == len(study.COLUMNS)
        assert all(row[0] <= row[2] for row in got.values())  # mean <= max
        # the offline program lands far closer to its true targets after the correction
        assert got["program after, mm"][2] < 0.2 * got["program before, mm"][0]


def test_removing_the_random_error_shrinks_the_work_object_error(quick: tuple[int, str]) -> None:
    _, text = quick
    default, exact = series(text, "default"), series(text, "no random error")
    assert exact["position error, mm"][0] < default["position error, mm"][0]
    assert exact["DefAccFrame MeanErr, mm"][0] < default["DefAccFrame MeanErr, mm"][0]


def test_goal_lines_quote_the_default_series_p95(quick: tuple[int, str], study: ModuleType) -> None:
    code, text = quick
    goals = [line for line in text.splitlines() if line.startswith("Goal: ")]
    assert len(goals) == len(study.GOALS)
    default = series(text, "default")
    for line, label in zip(
        goals, ("position error, mm", "rotation error, deg", "program after, mm"), strict=True
    ):
        shown = float(line.split("): ")[1].split("(")[1].split(")")[0])
        assert shown == pytest.approx(default[label][1], abs=1e-4)
        assert ("NOT met" in line) == (shown > float(line.split("<= ")[1].split()[0]))
    assert (code == 0) == all("NOT met" not in g for g in goals)
