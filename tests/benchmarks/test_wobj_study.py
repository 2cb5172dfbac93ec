"""Small version of benchmarks/wobj_study.py (the full run: 200 runs per series)."""

from __future__ import annotations

from types import ModuleType

import pytest

from .conftest import run_quick


@pytest.fixture(scope="module")
def study(load_bench) -> ModuleType:
    return load_bench("wobj_study")


@pytest.fixture(scope="module")
def quick(study: ModuleType) -> tuple[int, str]:
    return run_quick(study)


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
    assert len(goals) == len(study.demo.GOALS)
    default = series(text, "default")
    for line, label in zip(
        goals, ("position error, mm", "rotation error, deg", "program after, mm"), strict=True
    ):
        shown = float(line.split("): ")[1].split("(")[1].split(")")[0])
        assert shown == pytest.approx(default[label][1], abs=1e-4)
        assert ("NOT met" in line) == (shown > float(line.split("<= ")[1].split()[0]))
    assert (code == 0) == all("NOT met" not in g for g in goals)


def _run(
    study: ModuleType, pos: float, rot: float, after: float, max_err: float = 0.1
) -> dict[str, object]:
    """A hand-made run record as one_run returns it, with u95 bounds of 0.1 mm / 0.01 deg."""
    values: dict[str, object] = {key: 0.0 for _, key in study.COLUMNS}
    values.update(pos=pos, rot=rot, after=after, u95_pos=0.1, u95_rot=0.01, max_err=max_err)
    values["goals"] = [pos, rot, after]
    return values


def test_series_table_counts_coverage_goals_and_refusals(study: ModuleType) -> None:
    """The shares on runs whose answers are known: coverage compares each error with its own
    bound, each goal with its own limit, refusals with the library's default tolerances."""
    runs = [
        _run(study, pos=0.04, rot=0.02, after=0.05),  # position covered and met; rotation neither
        _run(study, pos=0.2, rot=0.005, after=0.2, max_err=study.MAX_ERR_MM + 0.01),
        _run(study, pos=0.06, rot=0.009, after=0.09),
        {"error": "ERR_SC_VERIFY"},
    ]
    text, share = study.series_table("hand-made", runs)
    assert text.startswith("Series hand-made: 3 of 4 runs completed (ended in ERR_SC_VERIFY)")
    assert share["covered_pos"] == pytest.approx(2 / 3)
    assert share["covered_rot"] == pytest.approx(2 / 3)
    assert share["goals"] == pytest.approx([1 / 3, 2 / 3, 2 / 3])
    assert share["refused"] == pytest.approx(1 / 3)
