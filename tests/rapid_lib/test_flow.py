"""rapid/scFlow.mod in the virtual cell: scCalibrate from start to end, its log, its failures.

The cell is the default scenario fixture-irb1600id: the thesis robot with kinematic errors
(0.6 mm absolute error at the spheres), and a fixture of four reference spheres and one
verification sphere, displaced from its CAD place by 3 mm and 0.3 deg. The program knows the
fixture's CAD work object and the spheres' CAD centres in it; the cell knows the truth: the
effective uframe (spherecal.cell.truth) that the corrected one is compared with. Every failure
of issue 10 section 6 must end in its booked error, with Tool, WObj and their backups
unchanged, soft servo off and the log closed on its error line.
"""

from __future__ import annotations

import csv
import dataclasses
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import spherecal
from spherecal import wobjcal
from spherecal.cell import truth
from spherecal.cell.scenario import (
    PoseData,
    Scenario,
    cad_tooldata,
    fixture_cad_points,
    load_scenario,
    nominal_tooldata,
)
from spherecal.cell.transforms import matrix_to_quat, quat_to_matrix, rot_axis
from spherecal.frames import Frame
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.errors import RapidError, rapid_error
from spherecal.rapid.values import copy_value
from spherecal.rapidlib import rapid_num, rapid_string
from spherecal.tcpcal import above, teach

from ..conftest import api_example

ROOT = Path(__file__).resolve().parents[2]
MODULES = ("LinAlgQR", "SphereFit", "scProbe", "TcpCalib", "scLocate", "WobjCalib", "scFlow")
LIBRARY = [ROOT / "rapid" / f"{m}.mod" for m in MODULES]
SCENARIO = load_scenario("fixture-irb1600id")
FIXTURE = SCENARIO.fixture
REFERENCE = [s for s in FIXTURE.spheres if s.role == "reference"]
(VERIFY,) = [s for s in FIXTURE.spheres if s.role == "verify"]
NOMINAL = [list(map(float, s.at)) for s in REFERENCE]
VERIFY_AT = list(map(float, VERIFY.at))
PERS_NAMES = ("tProbe", "tProbeOld", "wFix", "wFixOld")
PENDANT_ROW = 40  # the longest row the flow writes (docs/rapid-assumptions.md, k)
LOG_LINE = 79  # a Write string holds at most 80 characters, the newline is not one of them
POINTS = rapid_num("scFlow.mod", "SC_FLOW_POINTS")
#: Largest fixture error after the correction, mm: a regression limit (0.05-0.17 mm measured;
#: the goal of issue 10, 0.05 mm, is the benchmark's to measure, not this test's).
LIMIT = 0.3
#: Largest distance of a calibrated TCP from the physical one, mm (regression limit).
TCP_LIMIT = 0.4

HARNESS = """MODULE FlowHarness
    PERS tooldata tProbe := {tool};
    PERS tooldata tProbeOld := {tool};
    PERS wobjdata wFix := {wobj};
    PERS wobjdata wFixOld := {wobj};
    VAR scflowres res;
    VAR scsphfit fits{{10}};
    VAR string logName := "";

    PROC Run(pos nominal{{*}}, num count, robtarget teach \\robtarget TcpStart \\switch TcpCup
        \\switch Soft | VAR signaldi Contact \\pos VerifyAt \\num Points \\num MaxErr
        \\num MeanErr \\num MaxVerify \\switch OFrame \\string LogDir \\num Settle
        \\num LocSoftness)
        IF Present(Soft) THEN
            scCalibrate tProbe, tProbeOld, wFix, wFixOld, nominal, count, teach, res
                \\TcpStart?TcpStart \\TcpCup?TcpCup \\Soft \\VerifyAt?VerifyAt \\Points?Points
                \\MaxErr?MaxErr \\MeanErr?MeanErr \\MaxVerify?MaxVerify \\OFrame?OFrame
                \\LogDir?LogDir \\Settle?Settle \\Fits:=fits \\LogFile:=logName
                \\LocSoftness?LocSoftness;
        ELSE
            scCalibrate tProbe, tProbeOld, wFix, wFixOld, nominal, count, teach, res
                \\TcpStart?TcpStart \\TcpCup?TcpCup \\Contact?Contact \\VerifyAt?VerifyAt
                \\Points?Points \\MaxErr?MaxErr \\MeanErr?MeanErr \\MaxVerify?MaxVerify
                \\OFrame?OFrame \\LogDir?LogDir \\Settle?Settle \\Fits:=fits
                \\LogFile:=logName \\LocSoftness?LocSoftness;
        ENDIF
    ENDPROC
ENDMODULE
"""


def frame_of(p: PoseData | list[Any]) -> Frame:
    """A Frame from a PoseData or a RAPID pose value [[x, y, z], [q1, q2, q3, q4]]."""
    pos, quat = (p.pos, p.quat) if isinstance(p, PoseData) else p
    return Frame(quat_to_matrix(np.array(quat, dtype=float)), np.array(pos, dtype=float))


def pose_value(p: PoseData) -> list[list[float]]:
    return [list(map(float, p.pos)), list(map(float, p.quat))]


WOBJ = [False, True, "", pose_value(FIXTURE.uframe), pose_value(FIXTURE.oframe)]


def cell_with(moved: dict[str, list[float]] | None = None, missing: str | None = None) -> Scenario:
    """The default scenario with a sphere left out (``missing``, its name) or spheres moved
    on their own (``moved``: name -> offset, mm) from where the fixture puts them."""
    moved = moved or {}
    spheres = tuple(
        dataclasses.replace(s, centre=tuple(np.add(s.centre, moved.get(s.name, 0.0))))
        for s in SCENARIO.spheres
        if s.name != missing
    )
    return dataclasses.replace(SCENARIO, spheres=spheres)


def object_error_mm(object_frame: Frame, orient: list[float], tool_pos: list[float]) -> float:
    """Largest distance over the fixture's spheres between where ``object_frame`` (uframe *
    oframe) puts their CAD centres and where the effective truth has them, for a program
    that probed with the TCP ``tool_pos`` in the orientation ``orient``."""
    at = np.array([s.at for s in FIXTURE.spheres], dtype=float)
    cad = fixture_cad_points(FIXTURE)  # oframe * at, in the uframe
    effective = truth.effective_uframe(SCENARIO, orient, tool_pos)
    return float(np.linalg.norm(object_frame.apply(at) - effective.apply(cad), axis=1).max())


def uframe_error_mm(uframe: list[Any], orient: list[float], tool_pos: list[float]) -> float:
    """object_error_mm of a corrected uframe (the CAD oframe kept)."""
    return object_error_mm(frame_of(FIXTURE.oframe).then(frame_of(uframe)), orient, tool_pos)


def rapid_text(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(rapid_text(v) for v in value) + "]"
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    if isinstance(value, str):
        return f'"{value}"'
    return f"{float(value):.9g}"


def data_text(value: list[Any]) -> str:
    """A record value as RAPID text, one component a line (lines under 100 characters)."""
    return "[" + ",\n        ".join(rapid_text(v) for v in value) + "]"


class Flow:
    """A controller with the library and the harness loaded: the fixture's CAD work object in
    PERS wFix, the program's tool in PERS tProbe, Teach taught above the first sphere."""

    def __init__(
        self,
        scen: Scenario = SCENARIO,
        answers: tuple[str, ...] = ("resOK", "resOK"),
        seed: int = 1,
        tool: list[Any] | None = None,
    ) -> None:
        self.scen = scen
        self.ctrl = VirtualController(scenario=scen, seed=seed, answers=answers)
        self.home = self.ctrl.files.home
        self.tool = nominal_tooldata(scen) if tool is None else tool
        sources = {str(p): p.read_text(encoding="latin-1") for p in LIBRARY}
        sources["harness.mod"] = HARNESS.format(tool=data_text(self.tool), wobj=data_text(WOBJ))
        self.prog = self.ctrl.load_sources(sources, strict=True)
        self.before = {name: copy_value(self.prog.get(name)) for name in PERS_NAMES}
        self.devices: list[Any] = []
        opened = self.ctrl.files.open

        def watch(obj: str, file: str | None, mode: str) -> Any:
            dev = opened(obj, file, mode)
            self.devices.append(dev)
            return dev

        self.ctrl.files.open = watch  # type: ignore[method-assign]
        first = next(s for s in scen.spheres if s.name == REFERENCE[0].name)
        self.teach = teach(self.ctrl, self.tool, above(first.nominal_centre, 60.0))

    def run(self, count: int = 4, nominal: list[list[float]] | None = None, **options: Any):
        options.setdefault("VerifyAt", VERIFY_AT)
        options.setdefault("Settle", self.scen.motion.probe_settle)
        nominal = NOMINAL if nominal is None else nominal
        padded = nominal + [[0.0] * 3] * (10 - len(nominal))
        self.prog.call("Run", padded, count, self.teach, **options)
        return self.prog.get("res")

    def cad_tcp(self, shift: float) -> list[Any]:
        """A start for \\TcpStart \\TcpCup: the true ball ``shift`` mm above the cup seat."""
        return teach(self.ctrl, self.tool, above(self.scen.cup.centre, shift))

    def log_rows(self) -> list[list[str]]:
        (path,) = sorted(self.home.rglob("*.csv"))
        with path.open(newline="", encoding="latin-1") as f:
            return list(csv.reader(f))

    def expect_fault(self, name: str, phase: str, **options: Any) -> RapidError:
        """The run fails with ``name`` in ``phase``: nothing written, soft servo off, the log
        closed with its error line, Result as it was."""
        earlier = copy_value(self.prog.get("res"))
        with pytest.raises(RapidError) as exc:
            self.run(**options)
        assert exc.value.name == name
        assert {n: self.prog.get(n) for n in PERS_NAMES} == self.before
        assert self.prog.get("res") == earlier
        assert self.ctrl.cell.soft == {}
        assert self.devices and all(d.handle is None for d in self.devices)
        assert self.log_rows()[-1] == ["end", "ERROR", name, phase]
        return exc.value


def cell_sphere(scen: Scenario, name: str) -> Any:
    return next(s for s in scen.spheres if s.name == name)


# ----------------------------------------------------------------------------- the flow


@pytest.fixture(scope="module")
def zero_force_run() -> tuple[Flow, list[Any]]:
    """The default run: \\ZeroForce, no TCP calibration, the nominal tool."""
    flow = Flow()
    return flow, flow.run()


def test_the_flow_corrects_the_displaced_fixture(zero_force_run):
    """The corrected uframe against the cell's effective truth, and every field of Result
    against what it must hold."""
    flow, res = zero_force_run
    tcp_done, tcp, tcp_max, spheres, wobj, verify_centre, verify_err, cycle, log_file = res
    frame, old = wobj[0], wobj[1]
    orient, tcp_used = flow.teach[1], flow.tool[1][0]
    before = uframe_error_mm(WOBJ[3], orient, tcp_used)
    after = uframe_error_mm(frame, orient, tcp_used)
    print(f"\nfixture error: CAD {before:.3f} mm, corrected {after:.3f} mm")
    assert before > 2.5 and after < LIMIT
    assert np.allclose(np.concatenate(old), np.concatenate(WOBJ[3]), atol=1e-6)
    assert spheres == 4 and wobj[-3] == 4 and not wobj[-2]
    # written after acceptance: the frame into wFix, the old work object into wFixOld
    assert flow.prog.get("wFix")[3] == frame and flow.prog.get("wFixOld") == flow.before["wFix"]
    assert flow.prog.get("wFix")[4] == flow.before["wFix"][4]
    assert flow.prog.get("tProbe") == flow.before["tProbe"] and not tcp_done and tcp_max == -1
    assert tcp == pytest.approx(tcp_used, abs=1e-4)
    # the verification sphere measured in the corrected frame, where the model sees it
    corrected = frame_of(FIXTURE.oframe).then(frame_of(frame))
    seen = truth.model_point(SCENARIO, cell_sphere(SCENARIO, VERIFY.name).centre, orient, tcp)
    assert np.linalg.norm(corrected.apply(verify_centre) - seen) < LIMIT
    assert verify_err == pytest.approx(
        float(np.linalg.norm(np.subtract(verify_centre, VERIFY_AT))), abs=1e-4
    )
    assert 0 < cycle <= flow.ctrl.clock.now
    assert log_file == "HOME:/SphereCal/SC_20260101_080000.csv"
    assert flow.ctrl.cell.soft == {}


def test_the_fits_are_the_spheres(zero_force_run):
    """Fits{i}: the world fit of reference sphere i, where the model sees the cell's sphere."""
    flow, _ = zero_force_run
    fits = flow.prog.get("fits")
    for fit, sphere in zip(fits[:4], REFERENCE, strict=True):
        seen = truth.model_point(
            SCENARIO, cell_sphere(SCENARIO, sphere.name).centre, flow.teach[1], flow.tool[1][0]
        )
        assert np.linalg.norm(np.subtract(fit[0], seen)) < LIMIT
        assert fit[8] == POINTS


def test_the_pendant_shows_progress_and_the_summary(zero_force_run):
    """``pytest -s`` prints the flow's own lines, which docs/api.md shows."""
    flow, res = zero_force_run
    lines = flow.ctrl.pendant.lines
    print("\n" + "\n".join(line for line in lines if not line.startswith(("Point", "Locating"))))
    assert all(len(line) <= PENDANT_ROW for line in lines)
    for step in ("locating", "probing"):
        assert [f"Sphere {i} of 4: {step}" for i in range(1, 5)] == [
            line for line in lines if line.startswith("Sphere") and line.endswith(step)
        ]
    assert "Verify: probing" in lines
    summary = lines[lines.index("SphereCal 0.1.0: work object set") :]
    assert summary[1] == "TCP unchanged"
    assert summary[-1] == f"Cycle {res[7]:.1f} s"
    assert len(flow.ctrl.pendant.prompts) == 1  # the work object's dialog only


# ----------------------------------------------------------------------------- the log


def test_the_log_holds_what_an_integrator_needs(zero_force_run):
    """``pytest -s`` prints the head and tail that docs/log-format.md shows."""
    flow, res = zero_force_run
    rows = flow.log_rows()
    text = (flow.home / "SphereCal" / "SC_20260101_080000.csv").read_text(encoding="latin-1")
    lines = text.splitlines()
    print("\n" + "\n".join([*lines[:22], "...", *lines[-8:]]))
    assert all(len(line) <= LOG_LINE for line in lines)
    assert rows[0] == ["log", "SphereCal", sc_version(), "2"]
    assert rows[1] == ["date", "2026-01-01", "08:00:00"]
    assert rows[-2] == ["answer", "wobj", "OK"] and rows[-1] == ["end", "OK", f"{res[7]:.1f}"]
    tags = {r[0] for r in rows}
    assert tags == {
        "log",
        "date",
        "tool",
        "wobj",
        "teach",
        "args",
        "nominal",
        "sphere",
        "point",
        "fit",
        "resid",
        "corr",
        "verify",
        "answer",
        "end",
    }
    nominal = {r[1]: [float(v) for v in r[2:]] for r in rows if r[0] == "nominal"}
    assert nominal == {**{f"S{i + 1}": p for i, p in enumerate(NOMINAL)}, "V": VERIFY_AT}
    fits = flow.prog.get("fits")
    for i, tag in enumerate(("S1", "S2", "S3", "S4", "V")):
        points = np.array([[float(v) for v in r[3:]] for r in rows if r[:2] == ["point", tag]])
        assert len(points) == POINTS
        centre = np.array(next(r[3:] for r in rows if r[:3] == ["fit", tag, "centre"]), float)
        radius = float(next(r[3] for r in rows if r[:3] == ["fit", tag, "radius"]))
        resid = [float(r[3]) for r in rows if r[:2] == ["resid", tag]]
        # the residuals are the points' distances from the logged sphere (3 decimals of mm)
        assert np.allclose(np.linalg.norm(points - centre, axis=1) - radius, resid, atol=2e-3)
        expected = fits[i][0] if tag != "V" else res[5]
        assert np.allclose(centre, expected, atol=1e-3)
    frame = res[4][0]
    corr_pos = next(r[3:] for r in rows if r[:3] == ["corr", "frame", "pos"])
    assert np.allclose(np.array(corr_pos, float), frame[0], atol=1e-3)
    verify = next(r for r in rows if r[:2] == ["verify", "error"])
    assert float(verify[2]) == pytest.approx(res[6], abs=1e-4)
    # what a re-check needs besides: Teach, the limits and the common sigma used
    teach_rot = next(r[2:] for r in rows if r[:2] == ["teach", "rot"])
    assert np.allclose(np.array(teach_rot, float), flow.teach[1], atol=1e-6)
    conf = next(r[2:] for r in rows if r[:2] == ["teach", "conf"])
    assert [int(c) for c in conf] == flow.teach[2]
    assert ["args", "limits", "0.3000", "0.2000", "0.3000"] in rows
    assert ["corr", "common", "0.000", "0.000", "0.000"] in rows
    assert ["args", "verify", "independent"] in rows
    assert flow.prog.get("logName") == res[8]


def test_two_runs_in_one_second_get_two_logs():
    """The name is the controller's date and time; a second log in the same second gets a
    suffix (both runs here fail at their arguments, before any motion)."""
    flow = Flow()
    for _ in range(2):
        with pytest.raises(RapidError):
            flow.run(Points=3)
    names = sorted(p.name for p in (flow.home / "SphereCal").iterdir())
    assert names == ["SC_20260101_080000.csv", "SC_20260101_080000_2.csv"]


def test_logdir_empty_writes_into_home():
    flow = Flow()
    with pytest.raises(RapidError):
        flow.run(Points=3, LogDir="")
    assert [p.name for p in flow.home.glob("*.csv")] == ["SC_20260101_080000.csv"]


# ----------------------------------------------------------------------------- variants


def test_tcp_calibration_first_with_contact_probing():
    """\\TcpStart \\TcpCup from the CAD tool (4.4 mm off), then \\Contact: the TCP is accepted,
    then the work object; both are written at the end, with their backups."""
    flow = Flow(tool=cad_tooldata(SCENARIO))
    start = flow.cad_tcp(20.0)
    res = flow.run(TcpStart=start, TcpCup=True, Contact=flow.ctrl.signals()["diContact"])
    assert res[0] and 0 < res[2] < 0.3
    # the cup TCP in this cell lies 0.2-0.3 mm from the physical one (the kinematic errors)
    assert np.linalg.norm(np.subtract(res[1], SCENARIO.probe.true_tcp.pos)) < TCP_LIMIT
    tool = flow.prog.get("tProbe")
    assert tool[1][0] == res[1] and flow.prog.get("tProbeOld") == flow.before["tProbe"]
    assert uframe_error_mm(res[4][0], flow.teach[1], res[1]) < LIMIT
    assert len(flow.ctrl.pendant.prompts) == 2
    rows = flow.log_rows()
    assert ["args", "tcp", "cup"] in rows and ["args", "mode", "contact"] in rows
    assert ["answer", "tcp", "OK"] in rows
    assert flow.ctrl.cell.soft == {}
    # the TCP's sigma (flange axes, logged) turned into world axes for Teach's orientation is
    # the common error of every centre: the u95 bounds are WobjCalib's reference's with it
    tcp_sigma = np.array(next(r for r in rows if r[:2] == ["tcp", "sigma"])[2:5], float)
    flange = quat_to_matrix(np.array(flow.teach[1])) @ quat_to_matrix(np.array(tool[1][1])).T
    common = np.sqrt(np.diag(flange @ np.diag(tcp_sigma**2) @ flange.T))
    fits = flow.prog.get("fits")[:4]
    centres, sigmas = np.array([f[0] for f in fits]), np.array([f[6] for f in fits])
    uframe, oframe = (wobjcal.pose_frame(p) for p in flow.before["wFix"][3:5])

    def reference(common_sigma: Any) -> Any:
        return wobjcal.correct(
            NOMINAL, centres, uframe, oframe, sigma=sigmas, common_sigma=common_sigma
        )

    ref = reference(common)
    assert res[4][8] == pytest.approx(ref.u95_pos, rel=2e-3)
    assert res[4][9] == pytest.approx(ref.u95_rot, rel=2e-3)
    # the common part counts: without it the reference's bound lies well outside the parity
    # tolerance (it may be larger: a known common part raises the residual variance's dof)
    assert abs(reference((0.0, 0.0, 0.0)).u95_pos - ref.u95_pos) > 4e-3 * ref.u95_pos


def test_tcp_calibration_on_a_sphere_and_verification_on_sphere_1():
    """Without \\TcpCup the TCP comes from scTcpCalibSphere at TcpStart (taught on the true
    sphere 1); without \\VerifyAt the verification probes sphere 1 again, in the corrected
    work object."""
    flow = Flow(tool=cad_tooldata(SCENARIO))
    first = cell_sphere(SCENARIO, REFERENCE[0].name)
    start = teach(flow.ctrl, flow.tool, above(first.centre, SCENARIO.probe.radius + first.radius))
    res = flow.run(TcpStart=start, VerifyAt=None)
    assert res[0] and np.linalg.norm(np.subtract(res[1], SCENARIO.probe.true_tcp.pos)) < TCP_LIMIT
    rows = flow.log_rows()
    assert ["args", "tcp", "sphere"] in rows
    assert (
        next(r for r in rows if r[:2] == ["nominal", "V"])[2:]
        == next(r for r in rows if r[:2] == ["nominal", "S1"])[2:]
    )
    assert res[6] < 0.3 and flow.prog.get("tProbe")[1][0] == res[1]
    # the log and the pendant say that this verification re-probes a fitted sphere
    assert ["args", "verify", "refit", "1"] in rows
    assert "Verify (sphere 1 again)" in flow.ctrl.pendant.lines
    assert "TCP kept until the work object is OK" in flow.ctrl.pendant.lines
    assert "OK also writes the TCP" in flow.ctrl.pendant.lines


def test_oframe_correction_leaves_the_uframe():
    flow = Flow()
    res = flow.run(OFrame=True)
    wobj = flow.prog.get("wFix")
    assert wobj[3] == flow.before["wFix"][3] and wobj[4] == res[4][0] and res[4][-2]
    corrected = frame_of(wobj[4]).then(frame_of(wobj[3]))
    assert object_error_mm(corrected, flow.teach[1], flow.tool[1][0]) < LIMIT
    assert ["args", "frame", "oframe"] in flow.log_rows()


def test_soft_probing_is_passed_on():
    """\\Soft probes with ProbeSphere's soft mode: its bias (docs/probing.md) shifts every
    centre alike, about 0.5 mm, and the verification sphere with them, so the verification
    passes: what it cannot see is a bias common to every sphere."""
    flow = Flow()
    res = flow.run(Soft=True)
    assert ["args", "mode", "soft"] in flow.log_rows()
    error = uframe_error_mm(res[4][0], flow.teach[1], flow.tool[1][0])
    print(f"\nsoft: fixture error {error:.3f} mm, verification {res[6]:.3f} mm")
    assert 0.3 < error < 1.0 and res[6] < 0.2


# ----------------------------------------------------------------------------- failures


def test_a_missing_sphere_is_no_contact():
    flow = Flow(cell_with(missing=REFERENCE[2].name))
    flow.expect_fault("ERR_SC_NOCONTACT", "sphere 3")
    assert "Sphere 3 of 4: locating" in flow.ctrl.pendant.lines


def test_residuals_above_maxerr():
    """The refused correction's residuals and worst sphere are in the log and on the
    pendant (scWobjCorrect's Diagnosis), and the caller has the log's name."""
    flow = Flow()
    flow.expect_fault("ERR_SC_WOBJRESID", "correction", MaxErr=0.005)
    rows = flow.log_rows()
    fail = next(r for r in rows if r[:2] == ["corr", "fail"])
    max_err, mean_err, index = float(fail[2]), float(fail[3]), int(fail[4])
    assert max_err > 0.005 and 0 < mean_err <= max_err and 1 <= index <= 4
    measured = [f[0] for f in flow.prog.get("fits")[:4]]
    uframe, oframe = frame_of(FIXTURE.uframe), frame_of(FIXTURE.oframe)
    ref = wobjcal.correct(NOMINAL, measured, uframe, oframe, max_err=5.0, mean_err=5.0)
    assert ref.max_index == index and ref.max_err == pytest.approx(max_err, abs=2e-3)
    assert f"Check sphere {index} (resid {max_err:.2f} mm)" in flow.ctrl.pendant.lines
    assert flow.prog.get("logName") == "HOME:/SphereCal/SC_20260101_080000.csv"


def test_the_operator_rejecting_the_work_object():
    Flow(answers=("resCancel",)).expect_fault("ERR_SC_REJECTED", "acceptance")


def test_the_operator_rejecting_the_tcp():
    flow = Flow(answers=("resCancel",), tool=cad_tooldata(SCENARIO))
    flow.expect_fault("ERR_SC_REJECTED", "tcp", TcpStart=flow.cad_tcp(20.0), TcpCup=True)
    assert not any(line.startswith("Sphere") for line in flow.ctrl.pendant.lines)


def test_a_collinear_nominal_set_before_any_motion():
    flow = Flow()
    here = flow.ctrl.cell.probe_centre()
    line = [[0.0, 0.0, 100.0], [50.0, 50.0, 100.0], [100.0, 100.0, 100.0]]
    flow.expect_fault("ERR_SC_COLLINEAR", "arguments", count=3, nominal=line)
    assert np.allclose(flow.ctrl.cell.probe_centre(), here)


def test_a_sphere_moved_on_the_fixture_is_a_mismatch():
    """Sphere 2 stands 4 mm from where the fixture puts it (moved on its post, bent): it is
    found (within the locating limit), but its distances to the others differ from CAD."""
    flow = Flow(cell_with(moved={REFERENCE[1].name: [3.0, 2.0, -1.5]}))
    flow.expect_fault("ERR_SC_MISMATCH", "correction")
    pair = next(r for r in flow.log_rows() if r[:2] == ["corr", "pair"])
    assert 2 in (int(pair[2]), int(pair[3])) and float(pair[4]) > 1.0
    assert f"Check sphere {pair[2]} or {pair[3]}" in flow.ctrl.pendant.lines


@pytest.mark.parametrize(
    "field, value", [(0, True), (1, False), (2, "STN1")], ids=["robhold", "ufprog", "ufmec"]
)
def test_a_work_object_the_flow_cannot_place_before_any_motion(field, value):
    """Robot-held or moved by a unit: the uframe is not where the fixture is in world."""
    flow = Flow()
    wobj = copy_value(flow.prog.get("wFix"))
    wobj[field] = value
    flow.prog.set("wFix", wobj)
    flow.before = {name: copy_value(flow.prog.get(name)) for name in PERS_NAMES}
    clock = flow.ctrl.clock.now
    here = flow.ctrl.cell.probe_centre()
    flow.expect_fault("ERR_SC_BADARG", "arguments")
    assert np.allclose(flow.ctrl.cell.probe_centre(), here) and flow.ctrl.clock.now == clock
    assert not any(r[:1] == ["sphere"] for r in flow.log_rows())


def test_an_error_after_the_ok_sets_everything_back():
    """The log's Write after the work object's OK fails (disk full): Tool, WObj and their
    backups are set back, with the TCP calibrated too, and the log says so."""
    flow = Flow(tool=cad_tooldata(SCENARIO))
    write = flow.ctrl.files.write

    def full(dev: Any, text: str) -> None:
        if text.startswith("answer,wobj"):
            raise rapid_error("ERR_FILEACC", "disk full")
        write(dev, text)

    flow.ctrl.files.write = full  # type: ignore[method-assign]
    flow.expect_fault("ERR_FILEACC", "acceptance", TcpStart=flow.cad_tcp(20.0), TcpCup=True)
    assert flow.log_rows()[-2] == ["restore", "tool", "wobj"]


def test_locating_softness_is_passed_on():
    """\\LocSoftness reaches scLocateSphere: 101 % is its ERR_SC_BADARG, at sphere 1."""
    Flow().expect_fault("ERR_SC_BADARG", "sphere 1", LocSoftness=101)


def test_a_verification_sphere_off_its_place_fails_the_verification():
    """The independent check: the verification sphere 1 mm from where the fixture puts it
    is measured 1 mm off in the corrected work object; nothing is written."""
    flow = Flow(cell_with(moved={VERIFY.name: [0.6, -0.6, 0.5]}))
    flow.expect_fault("ERR_SC_VERIFY", "verification")
    verify = next(r for r in flow.log_rows() if r[:2] == ["verify", "error"])
    assert 0.7 < float(verify[2]) < 1.3


def test_an_abort_closes_the_log():
    """The operator stops the run and moves PP (abort_at, while sphere 2 is located): the UNDO
    handlers switch soft servo off and close the log on its abort line; nothing is written."""
    flow = Flow()
    flow.ctrl.abort_at = 100.0  # s of simulated time: sphere 1 takes about 90 s
    flow.run()
    assert {n: flow.prog.get(n) for n in PERS_NAMES} == flow.before
    assert flow.ctrl.cell.soft == {} and flow.ctrl.clock.now == pytest.approx(100.0)
    assert flow.devices and all(d.handle is None for d in flow.devices)
    tags = [r[:3] for r in flow.log_rows()]
    assert ["fit", "S1", "centre"] in tags and tags[-2] == ["sphere", "S2", "expected"]
    assert tags[-1] == ["end", "ABORT", "sphere 2"]


@pytest.mark.parametrize(
    "options",
    [{"Points": 3}, {"Points": 10.5}, {"MaxVerify": 0.0}, {"count": 11}],
    ids=["points", "points-fraction", "maxverify", "count"],
)
def test_bad_arguments_before_any_motion(options):
    flow = Flow()
    here = flow.ctrl.cell.probe_centre()
    flow.expect_fault("ERR_SC_BADARG", "arguments", **options)
    assert np.allclose(flow.ctrl.cell.probe_centre(), here)


def test_teach_must_point_the_tool_down():
    """Tool z 20 deg from straight down: the vertical travel would not be along the tool."""
    flow = Flow()
    turn = quat_to_matrix(np.array(flow.teach[1])) @ rot_axis(0, np.radians(20.0))[:3, :3]
    flow.teach[1] = list(map(float, matrix_to_quat(turn)))
    flow.expect_fault("ERR_SC_BADARG", "arguments")


def test_a_long_logdir_is_refused_before_the_log():
    flow = Flow()
    with pytest.raises(RapidError) as exc:
        flow.run(LogDir="x" * 41)
    assert exc.value.name == "ERR_SC_BADARG"
    assert not list(flow.home.rglob("*.csv"))


# ----------------------------------------------------------------------------- version


def sc_version() -> str:
    """SC_VERSION, the string literal in rapid/scFlow.mod."""
    return rapid_string("scFlow.mod", "SC_VERSION")


def test_sc_version_is_the_package_version():
    """pyproject.toml is the version's one home; the RAPID literal must equal it."""
    with (ROOT / "pyproject.toml").open("rb") as f:
        home = tomllib.load(f)["project"]["version"]
    assert sc_version() == home == spherecal.__version__


# ----------------------------------------------------------------------------- integrator

INTEGRATOR = Path(__file__).with_name("flow_integrator.mod")


def integrator(scen: Scenario = SCENARIO, answers: tuple[str, ...] = ("resOK", "resOK")):
    ctrl = VirtualController(scenario=scen, seed=1, answers=answers)
    sources = {str(p): p.read_text(encoding="latin-1") for p in [*LIBRARY, INTEGRATOR]}
    return ctrl, ctrl.load_sources(sources, strict=True)


def test_the_integrator_is_the_docs_example():
    assert api_example("scCalibrate (scFlow.mod)") == INTEGRATOR.read_text(encoding="latin-1")


def test_the_integrators_targets_are_what_jogging_teaches():
    """pTeach and pCupStart of flow_integrator.mod (docs/api.md shows it) are the robtargets
    Flow.teach and Flow.cad_tcp read in the default scenario with the CAD tool."""
    flow = Flow(tool=cad_tooldata(SCENARIO))
    _, prog = integrator()
    assert prog.get("tProbe") == flow.before["tProbe"]
    assert np.allclose(np.concatenate(prog.get("wPlate")[3]), np.concatenate(WOBJ[3]), atol=1e-6)
    assert prog.get("wPlate")[4] == WOBJ[4]
    assert np.allclose(prog.get("posSpheres"), NOMINAL) and prog.get("posVerify") == VERIFY_AT
    for name, taught in (("pTeach", flow.teach), ("pCupStart", flow.cad_tcp(20.0))):
        target = prog.get(name)
        assert np.allclose(target[0], taught[0], atol=1e-3) and target[2] == taught[2]
        assert abs(abs(np.dot(target[1], taught[1])) - 1) < 1e-6


@pytest.mark.parametrize(
    "answers, error",
    [(("resOK", "resOK"), ""), (("resOK", "resCancel"), "ERR_SC_REJECTED")],
    ids=["accepted", "rejected"],
)
def test_the_integrators_program(answers, error):
    ctrl, prog = integrator(answers=answers)
    before = {n: prog.get(n) for n in ("tProbe", "wPlate")}
    prog.run("main")
    assert prog.get("lastError") == error and ctrl.pendant.lines[-1] == "Program continues"
    changed = prog.get("tProbe") != before["tProbe"] and prog.get("wPlate") != before["wPlate"]
    assert changed == (error == "")
    # the handler shows the log's name (\\LogFile), the file to send on
    log = "HOME:/SphereCal/SC_20260101_080000.csv"
    assert prog.get("flowLog") == log and (log in ctrl.pendant.lines) == (error != "")
    assert ctrl.cell.soft == {}
