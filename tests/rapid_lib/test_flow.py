"""rapid/scFlow.mod in the virtual cell: scCalibrate from start to end, its log, its failures.

The cell is the thesis preset with a fixture of four reference spheres and one verification
sphere, displaced from its CAD place by a few mm and a fraction of a degree: the cell knows
where the fixture truly is, the program only its CAD frame (``uframe``) and the spheres' CAD
centres in it. Every failure of issue 10 section 6 must end in its booked error, with Tool,
WObj and their backups unchanged, soft servo off and the log closed on its error line.
"""

from __future__ import annotations

import csv
import dataclasses
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from spherecal.cell.scenario import (
    Scenario,
    SphereData,
    cad_tooldata,
    load_scenario,
    nominal_tooldata,
)
from spherecal.cell.transforms import matrix_to_quat, quat_to_matrix, rot_axis
from spherecal.rapid import ast as A
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.errors import RapidError
from spherecal.rapid.parser import parse_module
from spherecal.rapid.values import copy_value
from spherecal.tcpcal import above, teach

ROOT = Path(__file__).resolve().parents[2]
MODULES = ("LinAlgQR", "SphereFit", "scProbe", "TcpCalib", "scLocate", "WobjCalib", "scFlow")
LIBRARY = [ROOT / "rapid" / f"{m}.mod" for m in MODULES]
THESIS = load_scenario("thesis-irb1600id")
PERS_NAMES = ("tProbe", "tProbeOld", "wFix", "wFixOld")
#: The last line of the pendant summary starts so; every row at most 40 characters.
PENDANT_ROW = 40
#: Largest fixture error after the correction, mm: a regression limit (about 0.17 mm measured,
#: the probing's bias in the thesis cell; the goal of issue 10 is the benchmark's, not this).
LIMIT = 0.3
LOG_LINE = 79  # a Write string holds at most 80 characters, the newline is not one of them

HARNESS = """MODULE FlowHarness
    PERS tooldata tProbe := {tool};
    PERS tooldata tProbeOld := {tool};
    PERS wobjdata wFix := {wobj};
    PERS wobjdata wFixOld := {wobj};
    VAR scflowres res;
    VAR scsphfit fits{{10}};

    PROC Run(pos nominal{{*}}, num count, robtarget teach \\robtarget TcpStart \\switch TcpCup
        \\switch Soft | VAR signaldi Contact \\pos VerifyAt \\num Points \\num MaxErr
        \\num MeanErr \\num MaxVerify \\switch OFrame \\string LogDir \\num Settle)
        IF Present(Soft) THEN
            scCalibrate tProbe, tProbeOld, wFix, wFixOld, nominal, count, teach, res
                \\TcpStart?TcpStart \\TcpCup?TcpCup \\Soft \\VerifyAt?VerifyAt \\Points?Points
                \\MaxErr?MaxErr \\MeanErr?MeanErr \\MaxVerify?MaxVerify \\OFrame?OFrame
                \\LogDir?LogDir \\Settle?Settle \\Fits:=fits;
        ELSE
            scCalibrate tProbe, tProbeOld, wFix, wFixOld, nominal, count, teach, res
                \\TcpStart?TcpStart \\TcpCup?TcpCup \\Contact?Contact \\VerifyAt?VerifyAt
                \\Points?Points \\MaxErr?MaxErr \\MeanErr?MeanErr \\MaxVerify?MaxVerify
                \\OFrame?OFrame \\LogDir?LogDir \\Settle?Settle \\Fits:=fits;
        ENDIF
    ENDPROC
ENDMODULE
"""


def rz(deg: float) -> np.ndarray:
    return rot_axis(2, np.radians(deg))[:3, :3]


def tilt(axis: list[float], deg: float) -> np.ndarray:
    """Rotation by deg about the unit axis (Rodrigues)."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    a = np.radians(deg)
    return np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * kx @ kx


@dataclasses.dataclass(frozen=True)
class Fixture:
    """The fixture: CAD uframe (origin, rotation), the true one, the CAD sphere centres in the
    object frame (oframe identity): reference spheres first, the verification sphere last."""

    cad: tuple[np.ndarray, np.ndarray]
    actual: tuple[np.ndarray, np.ndarray]
    at: tuple[np.ndarray, ...]

    def world(self, frame: tuple[np.ndarray, np.ndarray], p: np.ndarray) -> np.ndarray:
        return frame[1] @ p + frame[0]

    @property
    def nominal(self) -> list[list[float]]:
        return [list(map(float, p)) for p in self.at[:-1]]

    @property
    def verify_at(self) -> list[float]:
        return list(map(float, self.at[-1]))

    def wobj(self) -> list[Any]:
        origin, rot = self.cad
        pose = [list(map(float, origin)), list(map(float, matrix_to_quat(rot)))]
        return [False, True, "", pose, [[0.0] * 3, [1.0, 0.0, 0.0, 0.0]]]

    def error_mm(self, frame: list[Any]) -> float:
        """Largest distance over the fixture's spheres between where ``frame`` (a uframe
        pose) puts them and where they are."""
        f = (np.array(frame[0]), quat_to_matrix(np.array(frame[1])))
        return max(
            float(np.linalg.norm(self.world(f, p) - self.world(self.actual, p))) for p in self.at
        )


# CAD: the fixture frame 10 deg about z, its spheres 90-120 mm above it; the true fixture
# 3.5 mm and 0.3 deg away about a tilted axis (issue 10: "a few mm and a fraction of a degree")
CAD = (np.array([-50.0, 700.0, 200.0]), rz(10.0))
AT = tuple(
    np.array(p)
    for p in ([50.0, 80, 100], [160, -20, 120], [-60, -50, 90], [-20, 210, 110], [150, 180, 100])
)
SHIFT = np.array([2.8, -1.6, 1.3])
FIXTURE = Fixture(CAD, (CAD[0] + SHIFT, tilt([0.3, 0.2, 1.0], 0.3) @ CAD[1]), AT)


def fixture_scenario(
    fixture: Fixture = FIXTURE,
    moved: dict[int, np.ndarray] | None = None,
    missing: int | None = None,
) -> Scenario:
    """The thesis cell with the fixture's spheres (radius 10 on 4 mm posts) at their true
    places; ``moved``: sphere index -> an extra offset of that sphere alone (mm); ``missing``:
    a sphere index left out."""
    moved = moved or {}
    spheres = []
    for i, p in enumerate(fixture.at):
        if i == missing:
            continue
        true = fixture.world(fixture.actual, p) + moved.get(i, 0.0)
        name = "V" if i == len(fixture.at) - 1 else f"S{i + 1}"
        spheres.append(
            SphereData(
                name=name,
                centre=tuple(map(float, true)),
                nominal_centre=tuple(map(float, fixture.world(fixture.cad, p))),
                radius=10.0,
                post_radius=4.0,
                post_length=300.0,
            )
        )
    return dataclasses.replace(THESIS, spheres=tuple(spheres))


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
    """A controller with the library and the harness loaded; the fixture's CAD work object in
    PERS wFix, the program's tool in PERS tProbe."""

    def __init__(
        self,
        scen: Scenario,
        answers=("resOK", "resOK"),
        seed: int = 1,
        tool: list[Any] | None = None,
        fixture: Fixture = FIXTURE,
    ) -> None:
        self.scen = scen
        self.fixture = fixture
        self.ctrl = VirtualController(scenario=scen, seed=seed, answers=answers)
        self.home = self.ctrl.files.home
        self.tool = nominal_tooldata(scen) if tool is None else tool
        sources = {str(p): p.read_text(encoding="latin-1") for p in LIBRARY}
        sources["harness.mod"] = HARNESS.format(
            tool=data_text(self.tool), wobj=data_text(fixture.wobj())
        )
        self.prog = self.ctrl.load_sources(sources, strict=True)
        self.before = {name: copy_value(self.prog.get(name)) for name in PERS_NAMES}
        self.devices: list[Any] = []
        opened = self.ctrl.files.open

        def watch(obj, file, mode):
            dev = opened(obj, file, mode)
            self.devices.append(dev)
            return dev

        self.ctrl.files.open = watch
        self.teach = teach(self.ctrl, self.tool, above(scen.spheres[0].nominal_centre, 60.0))

    def run(
        self, count: int = 4, nominal: list[list[float]] | None = None, **options: Any
    ) -> list[Any]:
        options.setdefault("VerifyAt", self.fixture.verify_at)
        options.setdefault("Settle", self.scen.motion.probe_settle)
        nominal = self.fixture.nominal if nominal is None else nominal
        padded = nominal + [[0.0] * 3] * (10 - len(nominal))
        self.prog.call("Run", padded, count, self.teach, **options)
        return self.prog.get("res")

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


# ----------------------------------------------------------------------------- the flow


@pytest.fixture(scope="module")
def zero_force_run() -> tuple[Flow, list[Any]]:
    """The default run: \\ZeroForce, no TCP calibration, the nominal tool."""
    flow = Flow(fixture_scenario())
    return flow, flow.run()


def test_the_flow_corrects_the_displaced_fixture(zero_force_run):
    flow, res = zero_force_run
    tcp_done, tcp, tcp_max, spheres, wobj, verify_centre, verify_err, cycle, log_file = res
    frame, old = wobj[0], wobj[1]
    before = FIXTURE.error_mm(FIXTURE.wobj()[3])
    after = FIXTURE.error_mm(frame)
    print(f"\nfixture error: CAD {before:.3f} mm, corrected {after:.3f} mm")
    assert before > 3.0 and after < LIMIT
    assert np.allclose(np.concatenate(old), np.concatenate(FIXTURE.wobj()[3]), atol=1e-6)
    assert spheres == 4 and wobj[-3] == 4
    # written after acceptance: the frame into wFix, the old work object into wFixOld
    assert flow.prog.get("wFix")[3] == frame and flow.prog.get("wFixOld") == flow.before["wFix"]
    assert flow.prog.get("tProbe") == flow.before["tProbe"] and not tcp_done and tcp_max == -1
    assert tcp == pytest.approx(flow.tool[1][0], abs=1e-4)
    # the verification sphere in the corrected frame, where the cell has it
    corrected = (np.array(frame[0]), quat_to_matrix(np.array(frame[1])))
    true_v = flow.scen.spheres[-1].centre
    assert np.linalg.norm(FIXTURE.world(corrected, np.array(verify_centre)) - true_v) < LIMIT
    assert verify_err == pytest.approx(
        np.linalg.norm(np.subtract(verify_centre, FIXTURE.verify_at)), abs=1e-4
    )
    assert 0 < cycle <= flow.ctrl.clock.now
    assert log_file == "HOME:/SphereCal/SC_20260101_080000.csv"
    assert flow.ctrl.cell.soft == {}


def test_the_fits_are_the_spheres(zero_force_run):
    """Fits{i}: the world fit of reference sphere i, near the cell's sphere."""
    flow, _ = zero_force_run
    fits = flow.prog.get("fits")
    for fit, sphere in zip(fits[:4], flow.scen.spheres[:4], strict=True):
        assert np.linalg.norm(np.subtract(fit[0], sphere.centre)) < LIMIT
        assert fit[8] == 10  # points


def test_the_pendant_shows_progress_and_the_summary(zero_force_run):
    flow, res = zero_force_run
    lines = flow.ctrl.pendant.lines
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
    flow, res = zero_force_run
    rows = flow.log_rows()
    text = (flow.home / "SphereCal" / "SC_20260101_080000.csv").read_text(encoding="latin-1")
    assert all(len(line) <= LOG_LINE for line in text.splitlines())
    assert rows[0] == ["log", "SphereCal", sc_version(), "1"]
    assert rows[1] == ["date", "2026-01-01", "08:00:00"]
    assert rows[-2] == ["answer", "wobj", "OK"] and rows[-1] == ["end", "OK", f"{res[7]:.1f}"]
    tags = {r[0] for r in rows}
    assert tags == {
        "log",
        "date",
        "tool",
        "wobj",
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
    assert nominal == {
        **{f"S{i + 1}": p for i, p in enumerate(FIXTURE.nominal)},
        "V": FIXTURE.verify_at,
    }
    fits = flow.prog.get("fits")
    for i, tag in enumerate(("S1", "S2", "S3", "S4", "V")):
        points = np.array([[float(v) for v in r[3:]] for r in rows if r[:2] == ["point", tag]])
        assert len(points) == 10
        centre = np.array(next(r[3:] for r in rows if r[:3] == ["fit", tag, "centre"]), float)
        radius = float(next(r[3] for r in rows if r[:3] == ["fit", tag, "radius"]))
        resid = [float(r[3]) for r in rows if r[:2] == ["resid", tag]]
        # the residuals are the points' distances from the logged sphere (3 decimals of mm)
        assert np.allclose(np.linalg.norm(points - centre, axis=1) - radius, resid, atol=2e-3)
        if tag != "V":
            assert np.allclose(centre, fits[i][0], atol=1e-3)
        else:
            assert np.allclose(centre, res[5], atol=1e-3)
    frame = res[4][0]
    corr_pos = next(r[3:] for r in rows if r[:3] == ["corr", "frame", "pos"])
    assert np.allclose(np.array(corr_pos, float), frame[0], atol=1e-3)
    verify = next(r for r in rows if r[:2] == ["verify", "error"])
    assert float(verify[2]) == pytest.approx(res[6], abs=1e-4)


def test_two_runs_in_one_second_get_two_logs():
    """The name is the controller's date and time; a second log in the same second gets a
    suffix (both runs here fail at their arguments, before any motion)."""
    flow = Flow(fixture_scenario())
    for _ in range(2):
        with pytest.raises(RapidError):
            flow.run(Points=3)
    names = sorted(p.name for p in (flow.home / "SphereCal").iterdir())
    assert names == ["SC_20260101_080000.csv", "SC_20260101_080000_2.csv"]


def test_logdir_empty_writes_into_home():
    flow = Flow(fixture_scenario())
    with pytest.raises(RapidError):
        flow.run(Points=3, LogDir="")
    assert [p.name for p in flow.home.glob("*.csv")] == ["SC_20260101_080000.csv"]


# ----------------------------------------------------------------------------- variants


def test_tcp_calibration_first_with_contact_probing():
    """\\TcpStart \\TcpCup from the CAD tool (4.4 mm off), then \\Contact: the TCP is accepted,
    then the work object; both are written at the end, with their backups."""
    scen = fixture_scenario()
    flow = Flow(scen, tool=cad_tooldata(scen))
    start = teach(flow.ctrl, flow.tool, above(scen.cup.centre, 20.0))
    flow.teach = teach(flow.ctrl, flow.tool, above(scen.spheres[0].nominal_centre, 60.0))
    res = flow.run(TcpStart=start, TcpCup=True, Contact=flow.ctrl.signals()["diContact"])
    assert res[0] and 0 < res[2] < 0.3
    assert np.linalg.norm(np.subtract(res[1], scen.probe.true_tcp.pos)) < 0.2
    tool = flow.prog.get("tProbe")
    assert tool[1][0] == res[1] and flow.prog.get("tProbeOld") == flow.before["tProbe"]
    assert FIXTURE.error_mm(res[4][0]) < LIMIT
    assert len(flow.ctrl.pendant.prompts) == 2
    rows = flow.log_rows()
    assert ["args", "tcp", "cup"] in rows and ["args", "mode", "contact"] in rows
    assert ["answer", "tcp", "OK"] in rows
    assert flow.ctrl.cell.soft == {}


def test_oframe_correction_leaves_the_uframe():
    flow = Flow(fixture_scenario())
    res = flow.run(OFrame=True)
    wobj = flow.prog.get("wFix")
    assert wobj[3] == flow.before["wFix"][3] and wobj[4] == res[4][0] and res[4][-2]
    # the corrected object frame, uframe * oframe, against the true fixture
    u = (np.array(wobj[3][0]), quat_to_matrix(np.array(wobj[3][1])))
    o = (np.array(wobj[4][0]), quat_to_matrix(np.array(wobj[4][1])))
    frame = [list(u[1] @ o[0] + u[0]), list(matrix_to_quat(u[1] @ o[1]))]
    assert FIXTURE.error_mm(frame) < LIMIT
    assert ["args", "frame", "oframe"] in flow.log_rows()


def test_soft_probing_is_passed_on():
    """\\Soft probes with ProbeSphere's soft mode: its bias (docs/probing.md) shifts every
    centre alike, about 0.5 mm here, and the verification sphere with them, so the
    verification passes: what it cannot see is a bias common to every sphere."""
    flow = Flow(fixture_scenario())
    res = flow.run(Soft=True)
    assert ["args", "mode", "soft"] in flow.log_rows()
    assert 0.3 < FIXTURE.error_mm(res[4][0]) < 1.0 and res[6] < 0.2


# ----------------------------------------------------------------------------- failures


def test_a_missing_sphere_is_no_contact():
    flow = Flow(fixture_scenario(missing=2))
    flow.expect_fault("ERR_SC_NOCONTACT", "sphere 3")
    assert "Sphere 3 of 4: locating" in flow.ctrl.pendant.lines


def test_residuals_above_maxerr():
    flow = Flow(fixture_scenario())
    flow.expect_fault("ERR_SC_WOBJRESID", "correction", MaxErr=0.005)


def test_the_operator_rejecting_the_work_object():
    flow = Flow(fixture_scenario(), answers=["resCancel"])
    flow.expect_fault("ERR_SC_REJECTED", "acceptance")


def test_the_operator_rejecting_the_tcp():
    scen = fixture_scenario()
    flow = Flow(scen, answers=["resCancel"], tool=cad_tooldata(scen))
    start = teach(flow.ctrl, flow.tool, above(scen.cup.centre, 20.0))
    flow.expect_fault("ERR_SC_REJECTED", "tcp", TcpStart=start, TcpCup=True)
    assert not any(line.startswith("Sphere") for line in flow.ctrl.pendant.lines)


def test_a_collinear_nominal_set_before_any_motion():
    flow = Flow(fixture_scenario())
    here = flow.ctrl.cell.probe_centre()
    line = [[0.0, 0.0, 100.0], [50.0, 50.0, 100.0], [100.0, 100.0, 100.0]]
    flow.expect_fault("ERR_SC_COLLINEAR", "arguments", count=3, nominal=line)
    assert np.allclose(flow.ctrl.cell.probe_centre(), here)


def test_a_sphere_moved_on_the_fixture_is_a_mismatch():
    """Sphere 2 stands 4 mm from where the fixture puts it (moved on its post, bent): it is
    found (within the locating limit), but its distances to the others differ from CAD."""
    flow = Flow(fixture_scenario(moved={1: np.array([3.0, 2.0, -1.5])}))
    flow.expect_fault("ERR_SC_MISMATCH", "correction")


def test_a_verification_sphere_off_its_place_fails_the_verification():
    """The independent check: the verification sphere 1 mm from where the fixture puts it
    is measured 1 mm off in the corrected work object; nothing is written."""
    flow = Flow(fixture_scenario(moved={4: np.array([0.6, -0.6, 0.5])}))
    flow.expect_fault("ERR_SC_VERIFY", "verification")
    verify = next(r for r in flow.log_rows() if r[:2] == ["verify", "error"])
    assert 0.7 < float(verify[2]) < 1.3


@pytest.mark.parametrize(
    "options",
    [{"Points": 3}, {"Points": 10.5}, {"MaxVerify": 0.0}, {"count": 11}],
    ids=["points", "points-fraction", "maxverify", "count"],
)
def test_bad_arguments_before_any_motion(options):
    flow = Flow(fixture_scenario())
    here = flow.ctrl.cell.probe_centre()
    flow.expect_fault("ERR_SC_BADARG", "arguments", **options)
    assert np.allclose(flow.ctrl.cell.probe_centre(), here)


def test_teach_must_point_the_tool_down():
    flow = Flow(fixture_scenario())
    turn = quat_to_matrix(np.array(flow.teach[1])) @ tilt([1.0, 0.0, 0.0], 20.0)
    flow.teach[1] = list(map(float, matrix_to_quat(turn)))
    flow.expect_fault("ERR_SC_BADARG", "arguments")


def test_a_long_logdir_is_refused_before_the_log():
    flow = Flow(fixture_scenario())
    with pytest.raises(RapidError) as exc:
        flow.run(LogDir="x" * 41)
    assert exc.value.name == "ERR_SC_BADARG"
    assert not list(flow.home.rglob("*.csv"))


# ----------------------------------------------------------------------------- version


def sc_version() -> str:
    """SC_VERSION, the string literal in rapid/scFlow.mod."""
    path = ROOT / "rapid" / "scFlow.mod"
    module = parse_module(path.read_text(encoding="latin-1"), "scFlow")
    (decl,) = (d for d in module.data if d.name == "SC_VERSION")
    assert isinstance(decl.init, A.StrLit)
    return decl.init.value


def test_sc_version_is_the_package_version():
    with (ROOT / "pyproject.toml").open("rb") as f:
        assert sc_version() == tomllib.load(f)["project"]["version"]
