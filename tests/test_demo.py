"""spherecal.demo and spherecal.report: one run of the whole calibration in the default
scenario, its report.json against the cell's truth (recomputed here independently), its log,
its plots and the offline program. The goals are not asserted: benchmarks measure them."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from spherecal import __version__
from spherecal.cell.scenario import ScenarioError, cad_tooldata, load_scenario
from spherecal.cell.transforms import quat_to_matrix, rotation_angle
from spherecal.cell.truth import effective_uframe, model_points
from spherecal.demo import (
    ANSWERS,
    DEFAULT_SCENARIO,
    DEFAULT_SEED,
    GOALS,
    PROGRAM,
    DemoRun,
    run_demo,
    summary,
)
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.errors import RapidError
from spherecal.report import PLOTS, as_json, write_plots, write_report

SCENARIO = load_scenario(DEFAULT_SCENARIO)
ISSUE_KEYS = {
    "spheres": {"name", "true_centre", "fitted_centre", "error_mm"},
    "tcp": {"true", "calibrated", "error_mm"},
    "wobj": {"position_error_mm", "rotation_error_deg", "u95_position_mm", "u95_rotation_deg"},
    "verify": {"error_mm"},
    "program": {"error_mm_before", "error_mm_after"},
}
LOG_DECIMALS = 5e-4  # the log writes mm with 3 decimals
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> tuple[DemoRun, dict[str, Any], Path]:
    out = tmp_path_factory.mktemp("out")
    run = run_demo(DEFAULT_SCENARIO, DEFAULT_SEED, out)
    report = json.loads(write_report(run, out).read_text(encoding="utf-8"))
    return run, report, out


def log_rows(out: Path, run: DemoRun) -> list[list[str]]:
    path = out / "home" / run.log_file.removeprefix("HOME:/")
    with path.open(newline="", encoding="latin-1") as f:
        return list(csv.reader(f))


def row(rows: list[list[str]], *head: str) -> list[float]:
    (found,) = (r for r in rows if r[: len(head)] == list(head))
    return [float(v) for v in found[len(head) :]]


def frame(p: list[Any]) -> tuple[np.ndarray, np.ndarray]:
    return quat_to_matrix(p[1]), np.array(p[0], dtype=float)


def apply(f: tuple[np.ndarray, np.ndarray], points: Any) -> np.ndarray:
    return np.asarray(points, dtype=float) @ f[0].T + f[1]


def test_report_holds_the_issues_schema(demo) -> None:
    _, report, _ = demo
    for key, inner in ISSUE_KEYS.items():
        entries = report[key] if key == "spheres" else [report[key]]
        assert entries and all(inner <= set(e) for e in entries), key
    assert isinstance(report["cycle_time_s"], float) and report["cycle_time_s"] > 0
    assert report["scenario"] == DEFAULT_SCENARIO and report["seed"] == DEFAULT_SEED
    assert report["mode"] == "contact" and report["log_file"].startswith("HOME:/")
    assert [g["name"] for g in report["goals"]] == [g.name for g in GOALS]
    # each goal's value is the metric it names
    named = (
        report["wobj"]["position_error_mm"],
        report["wobj"]["rotation_error_deg"],
        report["program"]["error_mm_after"],
    )
    assert [g["value"] for g in report["goals"]] == pytest.approx(named, rel=1e-12)


def test_spheres_against_the_cells_truth(demo) -> None:
    """true_centre: the model point of the sphere's physical centre for the calibrated TCP
    (the tool the spheres are probed with); true_tcp_centre: for the true TCP."""
    run, report, _ = demo
    world = {s.name: s.centre for s in SCENARIO.spheres}
    names = [s["name"] for s in report["spheres"]]
    assert names == [s.name for s in SCENARIO.fixture.spheres]  # reference ones, then verify
    physical = [world[n] for n in names]
    true = model_points(SCENARIO, physical, run.orient, report["tcp"]["calibrated"])
    true_tcp = model_points(SCENARIO, physical, run.orient)
    for s, p, t, tt in zip(report["spheres"], physical, true, true_tcp, strict=True):
        assert s["physical_centre"] == pytest.approx(p, abs=1e-9)
        assert s["true_centre"] == pytest.approx(t, abs=1e-9)
        assert s["true_tcp_centre"] == pytest.approx(tt, abs=1e-9)
        fitted = np.array(s["fitted_centre"])
        assert s["error_mm"] == pytest.approx(np.linalg.norm(fitted - t), abs=1e-9)
        assert s["error_true_tcp_mm"] == pytest.approx(np.linalg.norm(fitted - tt), abs=1e-9)
        assert 0 < s["error_mm"] < 1.0  # found: far closer than the 3 mm displacement
    # the kinematic errors are in the truth: the model sees the spheres 0.5-1 mm off
    assert np.linalg.norm(np.subtract(true_tcp, physical), axis=1).min() > 0.3


def test_the_report_and_the_log_carry_the_package_version(demo) -> None:
    """report.json's version is the package's; the log's first row is scFlow's SC_VERSION."""
    run, report, out = demo
    assert report["version"] == __version__
    assert log_rows(out, run)[0][:3] == ["log", "SphereCal", __version__]


def test_fitted_centres_are_the_flows(demo) -> None:
    """Reference spheres: world fits as the log has them; the verification sphere: measured
    in the corrected work object (object frame), mapped to world through it."""
    run, report, out = demo
    rows = log_rows(out, run)
    spheres = report["spheres"]
    for i, s in enumerate(spheres[:-1]):
        assert s["fitted_centre"] == pytest.approx(
            row(rows, "fit", f"S{i + 1}", "centre"), abs=LOG_DECIMALS
        )
    oframe = SCENARIO.fixture.oframe
    obj = apply(
        frame(report["wobj"]["corrected"]),
        apply(frame([oframe.pos, oframe.quat]), [row(rows, "fit", "V", "centre")]),
    )
    assert spheres[-1]["fitted_centre"] == pytest.approx(obj[0], abs=2 * LOG_DECIMALS)
    points = [r for r in rows if r[0] == "point" and r[1] == "S1"]
    assert spheres[0]["points"] == [[float(v) for v in r[3:6]] for r in points]


def test_tcp_against_the_cell(demo) -> None:
    _, report, _ = demo
    tcp = report["tcp"]
    assert tcp["true"] == list(SCENARIO.probe.true_tcp.pos)
    assert tcp["error_mm"] == pytest.approx(
        np.linalg.norm(np.subtract(tcp["calibrated"], tcp["true"]))
    )
    # calibrated from the CAD tool, 4.4 mm off, to well under a millimetre
    assert (
        tcp["error_mm"]
        < 0.5
        < np.linalg.norm(np.subtract(cad_tooldata(SCENARIO)[1][0], tcp["true"]))
    )


def test_work_object_errors_against_the_effective_truth(demo) -> None:
    run, report, out = demo
    w = report["wobj"]
    truth = effective_uframe(SCENARIO, run.orient, report["tcp"]["calibrated"])
    assert w["true"][0] == pytest.approx(truth.origin, abs=1e-9)
    oframe = SCENARIO.fixture.oframe
    cad = apply(frame([oframe.pos, oframe.quat]), [s.at for s in SCENARIO.fixture.spheres])
    corrected = frame(w["corrected"])
    distance = np.linalg.norm(apply(corrected, cad) - truth.apply(cad), axis=1).max()
    angle = math.degrees(rotation_angle(corrected[0].T @ truth.rotation))
    assert w["position_error_mm"] == pytest.approx(distance, abs=1e-9)
    assert w["rotation_error_deg"] == pytest.approx(angle, abs=1e-9)
    true_tcp = effective_uframe(SCENARIO, run.orient)
    distance = np.linalg.norm(apply(corrected, cad) - true_tcp.apply(cad), axis=1).max()
    assert w["position_error_true_tcp_mm"] == pytest.approx(distance, abs=1e-9)
    rows = log_rows(out, run)
    assert [w["u95_position_mm"], w["u95_rotation_deg"]] == pytest.approx(
        row(rows, "corr", "u95"), abs=1e-4
    )
    assert w["corrected"][0] == pytest.approx(row(rows, "corr", "frame", "pos"), abs=LOG_DECIMALS)
    assert report["verify"]["error_mm"] == pytest.approx(row(rows, "verify", "error")[0], abs=1e-4)
    # corrected: the fixture's CAD frame is 3 mm and 0.3 deg from the truth, the result not
    cad_error = np.linalg.norm(apply(frame(w["cad"]), cad) - truth.apply(cad), axis=1).max()
    assert w["position_error_mm"] < 0.2 * cad_error


def test_the_offline_program_lands_closer_after_the_correction(demo) -> None:
    _, report, _ = demo
    p = report["program"]
    fixture = SCENARIO.fixture
    # the program was written from the fixture's CAD: 20 mm over touching each sphere
    rc = SCENARIO.probe.radius + fixture.spheres[0].radius
    at = np.array([s.at for s in fixture.spheres]) + np.array([0.0, 0.0, rc + 20.0])
    true = apply(
        frame([fixture.actual.pos, fixture.actual.quat]),
        apply(frame([fixture.oframe.pos, fixture.oframe.quat]), at),
    )
    np.testing.assert_allclose([t["true"] for t in p["targets"]], true, atol=1e-9)
    for which in ("before", "after"):
        d = [np.linalg.norm(np.subtract(t[which], t["true"])) for t in p["targets"]]
        assert p[f"error_mm_{which}"] == pytest.approx(max(d), abs=1e-9)
    assert p["error_mm_after"] < p["error_mm_before"]
    assert p["error_mm_before"] > 2.0  # the plate stands 3 mm and 0.3 deg off its CAD pose


def test_the_plots_are_written(demo, tmp_path: Path) -> None:
    run, _, _ = demo
    paths = write_plots(run, tmp_path)
    assert [p.name for p in paths] == list(PLOTS)
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(PNG) and len(data) > 10_000


def test_summary_says_whether_each_goal_is_met(demo) -> None:
    run, report, _ = demo
    text = summary(run)
    for goal in report["goals"]:
        verdict = "met" if goal["value"] <= goal["limit"] else "NOT met"
        assert goal["met"] is (verdict == "met")
        line = next(l for l in text.splitlines() if l.startswith(f"goal {goal['name']} "))
        assert line.endswith(f"-> {verdict}")


def test_the_pendant_dialogue_is_recorded(demo) -> None:
    run, _, _ = demo
    headers = [l for l in run.pendant if l.startswith("+-- ") and "answer" not in l]
    assert len(headers) == 2  # scTcpApply's dialog, then scWobjApply's
    assert headers[0].startswith("+-- Apply the calibrated TCP")
    assert headers[1].startswith("+-- Apply the corrected")
    assert run.pendant.count("+-- answer: resOK") == len(ANSWERS)
    assert "Sphere 1 of 4: probing" in run.pendant


def test_run_demo_is_quiet_and_repeatable(demo, capsys) -> None:
    run, _, _ = demo
    again = run_demo(DEFAULT_SCENARIO, DEFAULT_SEED, out=None)
    assert capsys.readouterr() == ("", "")
    assert as_json(again) == as_json(run)


def test_a_rejected_work_object_is_a_rapid_error() -> None:
    with pytest.raises(RapidError) as exc:
        run_demo(DEFAULT_SCENARIO, DEFAULT_SEED, out=None, answers=("resOK", "resCancel"))
    assert exc.value.name == "ERR_SC_REJECTED"


def test_the_offline_program_passes_the_check_and_holds_the_cad() -> None:
    prog = VirtualController().load([PROGRAM], strict=True)
    fixture = SCENARIO.fixture
    wobj = prog.get("wobjFixture")
    for got, pose in zip(wobj[3:], (fixture.uframe, fixture.oframe), strict=True):
        np.testing.assert_allclose(np.concatenate(got), [*pose.pos, *pose.quat], atol=1e-6)
    tool, cad = prog.get("tProbe"), cad_tooldata(SCENARIO)
    np.testing.assert_allclose(np.concatenate(tool[1]), np.concatenate(cad[1]), atol=1e-6)
    assert len(prog.get("pTargets")) == len(prog.get("targetNames")) == len(fixture.spheres)


def test_fixture_spheres_of_different_radii_are_refused() -> None:
    """scCalibrate takes one ContactRadius: a fixture whose spheres differ is the scenario's
    fault, named before anything runs."""
    s = load_scenario(DEFAULT_SCENARIO)
    assert s.fixture is not None
    first, *rest = s.fixture.spheres
    bigger = dataclasses.replace(first, radius=first.radius + 2.0)
    fixture = dataclasses.replace(s.fixture, spheres=(bigger, *rest))
    with pytest.raises(ScenarioError, match="radii differ"):
        run_demo(dataclasses.replace(s, fixture=fixture), DEFAULT_SEED, out=None)
