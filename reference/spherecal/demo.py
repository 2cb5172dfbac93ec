"""The whole calibration in the virtual cell: what ``spherecal demo`` and ``make demo`` run.

An operator's session, scripted: the probe's start over the calibration cup and a tool
orientation over the fixture are taught by jogging (as ``tcpcal.teach`` does), then the
library's entry routine scCalibrate (rapid/scFlow.mod) calibrates the TCP in the cup, locates
and probes every reference sphere of the fixture, corrects the work object, verifies it on the
verification sphere and asks the pendant twice (scripted answers: OK). The result is compared
with the truth only the cell knows. Then the offline program (``programs/FixtureProgram.mod``,
targets on the fixture's CAD) runs stiff twice, in the CAD work object and in the corrected one,
and the true TCP at each target is compared with the true fixture target.

``run_demo`` returns the numbers only (no printing, no files but the controller's HOME:), so a
Monte Carlo can call it many times; ``summary`` and ``report.py`` present one run. For many runs:
``scen = load_scenario(DEFAULT_SCENARIO)`` once, then ``run_demo(scen, seed, out=None)`` per
seed (about 1.5 s each; the library is parsed once per process) gives a DemoRun:
``run.wobj.position_error_mm``, ``.rotation_error_deg``, ``.u95_position_mm``,
``.u95_rotation_deg``, ``.position_error_true_tcp_mm``, ``run.program.error_mm_after``,
``run.tcp_error_mm``, ``run.spheres[i].error_mm``, ``run.goal_values()``. A run the library
refuses (e.g. ERR_SC_WOBJRESID, ERR_SC_VERIFY) raises spherecal.rapid.errors.RapidError (its
``name``), with nothing written, as on a controller: count those, they are part of the result.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__, logcheck
from .cell.errors import CellError
from .cell.scenario import (
    FixtureData,
    PoseData,
    Scenario,
    ScenarioError,
    cad_tooldata,
    fixture_cad_points,
    load_scenario,
)
from .cell.truth import effective_uframe, model_points
from .frames import Frame
from .probing import contact_signal
from .rapid.ast import Module
from .rapid.checker import check_task
from .rapid.controller import VirtualController, parse_sources
from .rapid.devices import Pendant
from .rapid.errcodes import PENDANT_CONSTS
from .rapid.runtime import Program, new_data
from .rapid.types import Type
from .rapidlib import RAPID_DIR
from .tcpcal import START_HEIGHT, above, teach
from .wobjcal import correction_error, frame_pose, pose_frame

DEFAULT_SCENARIO = "fixture-irb1600id"
#: The cell's seed of ``make demo`` (any seed works; benchmarks/wobj_study.py runs many).
DEFAULT_SEED = 1
#: The pendant's answers, in the order scCalibrate asks: apply the TCP, apply the work object.
ANSWERS = ("resOK", "resOK")
#: ProbeSphere's mode in the demo: \Contact, the most accurate in docs/probing.md.
MODE = "contact"
PROGRAM = Path(__file__).resolve().parent / "programs" / "FixtureProgram.mod"
#: The offline program is written for this fixture (its [fixture] name); another is not run.
PROGRAM_FIXTURE = "plate"
#: Teach is taught this far (mm) above touching the first reference sphere's CAD place: clear of
#: a sphere displaced by a few mm, as an operator stops short of it.
TEACH_GAP = 25.0


@dataclass(frozen=True)
class Goal:
    """A goal of issue #10 for the default scenario: ``value(run) <= limit``."""

    name: str
    limit: float
    unit: str


GOALS = (
    Goal("work object position error", 0.05, "mm"),
    Goal("work object rotation error", 0.01, "deg"),
    Goal("program error after the correction", 0.1, "mm"),
)


@dataclass
class SphereOutcome:
    """One fixture sphere as the flow measured it, world (wobj0) frame, mm. ``true_centre`` is
    the effective truth (cell.truth.model_points): where the robot's own model puts the
    calibrated TCP, which the spheres are probed with, when the real probe centre is at the
    sphere's physical centre (``physical_centre``): what a flawless probing finds, so
    error_mm is the probing's error. ``true_tcp_centre``: the same for the true TCP (what a
    flawless TCP calibration would give as well), so error_true_tcp_mm holds the TCP's error
    too."""

    name: str
    role: str
    true_centre: list[float]
    physical_centre: list[float]
    true_tcp_centre: list[float]
    fitted_centre: list[float]
    radius: float
    points: list[list[float]] = field(repr=False)

    @property
    def error_mm(self) -> float:
        return float(np.linalg.norm(np.subtract(self.fitted_centre, self.true_centre)))

    @property
    def error_true_tcp_mm(self) -> float:
        return float(np.linalg.norm(np.subtract(self.fitted_centre, self.true_tcp_centre)))

    def residuals(self) -> list[float]:
        """Each point's distance from the fitted sphere, mm (outside > 0)."""
        d = np.linalg.norm(np.subtract(self.points, self.fitted_centre), axis=1)
        return [float(v) for v in d - self.radius]


@dataclass
class WobjOutcome:
    """The work object's uframe (world): CAD, the effective truth and the corrected one, each
    as [[x, y, z], [q1, q2, q3, q4]]; the errors as wobjcal.correction_error gives them, over
    cad_points (oframe * at of every fixture sphere). The truth is cell.truth.effective_uframe
    for the calibrated TCP in the probing orientation (what a program with that tool meets);
    position_error_true_tcp_mm: the same against the effective frame of the true TCP, so it
    holds the TCP calibration's error as well."""

    cad: list[Any]
    truth: list[Any]
    corrected: list[Any]
    cad_points: list[list[float]]
    point_names: list[str]
    position_error_mm: float
    rotation_error_deg: float
    position_error_true_tcp_mm: float
    u95_position_mm: float
    u95_rotation_deg: float
    max_err_mm: float
    mean_err_mm: float


@dataclass
class ProgramOutcome:
    """The offline program's targets, world mm: where each truly is on the fixture, and where
    the true TCP stood at it, in the CAD work object (before) and the corrected one (after)."""

    names: list[str]
    true_targets: list[list[float]]
    before: list[list[float]]
    after: list[list[float]]

    def errors(self, reached: list[list[float]]) -> list[float]:
        d = np.linalg.norm(np.subtract(reached, self.true_targets), axis=1)
        return [float(v) for v in d]

    @property
    def error_mm_before(self) -> float:
        return max(self.errors(self.before))

    @property
    def error_mm_after(self) -> float:
        return max(self.errors(self.after))


@dataclass
class DemoRun:
    """One run of the demo: everything report.json and the plots show; ``orient`` is the tool
    orientation (world quaternion) every sphere is probed in, that of the truth."""

    scenario: str
    seed: int | None
    mode: str
    version: str
    spheres: list[SphereOutcome]
    tcp_true: list[float]
    tcp_calibrated: list[float]
    wobj: WobjOutcome
    verify_error_mm: float
    verify_sphere: str
    cycle_time_s: float
    program: ProgramOutcome | None
    log_file: str
    orient: list[float]
    pendant: list[str] = field(default_factory=list, repr=False)

    @property
    def tcp_error_mm(self) -> float:
        return float(np.linalg.norm(np.subtract(self.tcp_calibrated, self.tcp_true)))

    def goal_values(self) -> list[tuple[Goal, float | None]]:
        """Each goal with this run's value (None: not measured, e.g. no program run)."""
        program = self.program.error_mm_after if self.program is not None else None
        values = (self.wobj.position_error_mm, self.wobj.rotation_error_deg, program)
        return list(zip(GOALS, values, strict=True))


class DialoguePendant(Pendant):
    """The FlexPendant as the demo shows it: TPWrite lines, and each message box with its
    header, its lines and the scripted answer."""

    def message_box(
        self, header: str | None, lines: list[str], buttons: float, maxtime: float | None
    ) -> int:
        answer = super().message_box(header, lines, buttons, maxtime)
        if self.echo is not None:
            names = {v: k for k, v in PENDANT_CONSTS.items() if k.startswith("res")}
            self.echo(f"+-- {header or ''}")
            for line in lines:
                self.echo(f"|   {line}")
            self.echo(f"+-- answer: {names.get(answer, answer)}")
        return answer


def library_files() -> list[Path]:
    """The RAPID library (every module scFlow needs) and the offline program, one task."""
    return [*sorted(RAPID_DIR.glob("*.mod")), PROGRAM]


@cache
def _library() -> tuple[Module, ...]:
    """library_files parsed once per process: parsing is a third of a run, and a Monte Carlo
    runs many (the checker and the compiler only read the syntax trees)."""
    return tuple(parse_sources({str(p): p.read_text(encoding="latin-1") for p in library_files()}))


class Demo:
    """A virtual controller with the library and the offline program loaded, in a scenario's
    cell; its steps are the operator's: teach, calibrate, run the program."""

    def __init__(
        self,
        scenario: Scenario,
        seed: int | None,
        home: Path,
        answers: Sequence[str],
        echo: Callable[[str], None] | None,
        options: dict[str, Any] | None = None,
    ) -> None:
        """``options``: more optional arguments of scCalibrate (e.g. a study's MaxErr)."""
        self.options = dict(options or {})
        if scenario.fixture is None:
            raise ScenarioError(f"{scenario.source}: no [fixture]: the demo calibrates one")
        if scenario.cup is None:
            raise ScenarioError(f"{scenario.source}: no [cup]: the demo calibrates the TCP in it")
        self.scenario = scenario
        self.seed = seed
        self.fixture: FixtureData = scenario.fixture
        self.reference = [s for s in self.fixture.spheres if s.role == "reference"]
        verify = [s for s in self.fixture.spheres if s.role == "verify"]
        if not verify:
            raise ScenarioError(f"{scenario.source}: the [fixture] has no sphere of role verify")
        self.verify = verify[0]
        radii = {sp.radius for sp in self.fixture.spheres}
        if len(radii) > 1:  # scCalibrate takes one ContactRadius for every sphere
            raise ScenarioError(
                f"{scenario.source}: the [fixture] spheres' radii differ ({sorted(radii)}); "
                "the demo's scCalibrate call takes one ContactRadius"
            )
        self.ctrl = VirtualController(home=home, scenario=scenario, seed=seed)
        self.ctrl.pendant = DialoguePendant(answers, echo)
        self.prog = Program(check_task(list(_library()), False, self.ctrl.signals()), self.ctrl)
        self.result_type = param_type(self.prog, "scCalibrate", "Result")
        self.fit_type = param_type(self.prog, "scCalibrate", "Fits")

    def cad_wobj(self) -> list[Any]:
        """The work object as the offline program's CAD has it."""
        f = self.fixture
        return [False, True, "", _pose(f.uframe), _pose(f.oframe)]

    def contact_radius(self) -> float:
        return self.scenario.probe.radius + self.reference[0].radius

    def teach(self) -> tuple[list[Any], list[Any]]:
        """Teach (TEACH_GAP over touching the first reference sphere's CAD place, tool z
        down), then TcpStart (START_HEIGHT over the cup seat, where scTcpCalibCup starts),
        both jogged with the CAD tool; the robot stays at TcpStart."""
        s = self.scenario
        assert s.cup is not None  # checked in __init__
        first = self.cad_frame().apply(self.reference[0].at)  # its CAD centre in world
        points = (
            (
                "Teach over " + self.reference[0].name,
                above(first, self.contact_radius() + TEACH_GAP),
            ),
            ("TcpStart over the cup", above(s.cup.centre, START_HEIGHT)),
        )
        taught = []
        for what, ball in points:
            try:
                taught.append(teach(self.ctrl, cad_tooldata(s), ball))
            except CellError as err:
                raise ScenarioError(
                    f"{s.source}: {what} cannot be taught by jogging ({err})"
                ) from None
        return taught[0], taught[1]

    def cad_frame(self) -> Frame:
        """The object frame in world as CAD has it (uframe * oframe)."""
        f = self.fixture
        return pose_frame(_pose(f.oframe)).then(pose_frame(_pose(f.uframe)))

    def true_frame(self) -> Frame:
        """The object frame where the fixture physically is (actual uframe * oframe)."""
        f = self.fixture
        return pose_frame(_pose(f.oframe)).then(pose_frame(_pose(f.actual)))

    def calibrate(self, taught: list[Any], start: list[Any]) -> dict[str, Any]:
        """scCalibrate as an integrator's program calls it: the program's CAD tool and work
        object, the reference spheres' CAD centres, \\TcpStart \\TcpCup \\Contact \\VerifyAt;
        returns its outputs (Tool, WObj, Result, Fits, ...)."""
        s = self.scenario
        tool = cad_tooldata(s)
        count = len(self.reference)
        fits = new_data(self.fit_type, [count])
        res = self.prog.call(
            "scCalibrate",
            tool,
            tool,
            self.cad_wobj(),
            self.cad_wobj(),
            [list(sp.at) for sp in self.reference],
            count,
            taught,
            new_data(self.result_type, []),
            TcpStart=start,
            TcpCup=True,
            Contact=self.ctrl.signals()[contact_signal(s)],
            VerifyAt=list(self.verify.at),
            ContactRadius=self.contact_radius(),
            Settle=s.motion.probe_settle,
            Fits=fits,
            **self.options,
        )
        return res.outputs

    def run(self) -> DemoRun:
        taught, start = self.teach()
        out = self.calibrate(taught, start)
        result = record(self.result_type, out["Result"], "wobj")
        orient = taught[1]  # every sphere is probed in Teach's orientation
        spheres = self.spheres(out, result, orient)
        tool, wobj = out["Tool"], out["WObj"]
        return DemoRun(
            scenario=self.scenario.name,
            seed=self.seed,
            mode=MODE,
            version=__version__,
            spheres=spheres,
            tcp_true=[float(v) for v in self.scenario.probe.true_tcp.pos],
            tcp_calibrated=[float(v) for v in tool[1][0]],
            wobj=self.wobj_outcome(result["wobj"], orient, result["tcp"]),
            verify_error_mm=float(result["verifyErr"]),
            verify_sphere=self.verify.name,
            cycle_time_s=float(result["cycleTime"]),
            program=self.program(tool, wobj) if self.fixture.name == PROGRAM_FIXTURE else None,
            log_file=str(result["logFile"]),
            orient=_floats(orient),
        )

    def spheres(
        self, out: dict[str, Any], result: dict[str, Any], orient: list[float]
    ) -> list[SphereOutcome]:
        """Every fixture sphere the flow measured: the reference spheres' fits (world) from
        \\Fits, the verification sphere's centre (corrected work object) mapped to world,
        the probe points and the verification fit's radius from the run's CSV log."""
        log = logcheck.read_log(self.ctrl.files.resolve(result["logFile"], None))
        corrected = pose_frame(_pose(self.fixture.oframe)).then(pose_frame(result["wobj"]["frame"]))
        fits = [record(self.fit_type, f) for f in out["Fits"]]
        measured = [(f["centre"], f["radius"]) for f in fits]
        measured.append((corrected.apply(result["verifyCentre"]), log.nums("fit,V,radius")[0]))
        points = [log.points[f"S{i + 1}"] for i in range(len(self.reference))]
        points.append([list(map(float, p)) for p in corrected.apply(log.points["V"])])
        world = {sp.name: sp.centre for sp in self.scenario.spheres}
        named = [*self.reference, self.verify]
        physical = [world[sp.name] for sp in named]
        true = model_points(self.scenario, physical, orient, result["tcp"])
        true_tcp = model_points(self.scenario, physical, orient)
        return [
            SphereOutcome(
                name=sp.name,
                role=sp.role,
                true_centre=_floats(t),
                physical_centre=_floats(p),
                true_tcp_centre=_floats(m),
                fitted_centre=_floats(centre),
                radius=float(radius),
                points=pts,
            )
            for sp, t, p, m, (centre, radius), pts in zip(
                named, true, physical, true_tcp, measured, points, strict=True
            )
        ]

    def wobj_outcome(
        self, wobj: dict[str, Any], orient: list[float], tcp: list[float]
    ) -> WobjOutcome:
        """The corrected uframe against the effective truth (WobjOutcome), over every fixture
        sphere's CAD point (oframe * at); ``tcp``: the calibrated TCP the spheres were probed
        with."""
        cad_points = fixture_cad_points(self.fixture)
        truth = effective_uframe(self.scenario, orient, tcp)
        corrected = pose_frame(wobj["frame"])
        position, rotation = correction_error(corrected, truth, cad_points)
        true_tcp, _ = correction_error(
            corrected, effective_uframe(self.scenario, orient), cad_points
        )
        return WobjOutcome(
            cad=self.cad_wobj()[3],
            truth=frame_pose(truth),
            corrected=[list(map(float, v)) for v in wobj["frame"]],
            cad_points=[_floats(p) for p in cad_points],
            point_names=[sp.name for sp in self.fixture.spheres],
            position_error_mm=position,
            rotation_error_deg=rotation,
            position_error_true_tcp_mm=true_tcp,
            u95_position_mm=float(wobj["u95Pos"]),
            u95_rotation_deg=float(wobj["u95Rot"]),
            max_err_mm=float(wobj["maxErr"]),
            mean_err_mm=float(wobj["meanErr"]),
        )

    def program(self, tool: list[Any], wobj: list[Any]) -> ProgramOutcome:
        """The offline program with the calibrated tool, in the CAD work object and then in
        the corrected one: the true probe centre at each target and where it truly is."""
        self.prog.set("tProbe", tool)
        targets = self.prog.get("pTargets")
        before, after = (self.visit(w, len(targets)) for w in (self.cad_wobj(), wobj))
        return ProgramOutcome(
            names=list(self.prog.get("targetNames")),
            true_targets=[
                list(map(float, p)) for p in self.true_frame().apply([t[0] for t in targets])
            ],
            before=before,
            after=after,
        )

    def visit(self, wobj: list[Any], count: int) -> list[list[float]]:
        """GoTarget 1..count in ``wobj``: the true probe centre (world) at each."""
        self.prog.set("wobjFixture", wobj)
        reached = []
        for index in range(1, count + 1):
            self.prog.call("GoTarget", index)
            reached.append([float(v) for v in self.ctrl.cell.probe_centre()])
        return reached


def _floats(values: Any) -> list[float]:
    return [float(v) for v in values]


def _pose(p: PoseData) -> list[Any]:
    return [list(p.pos), list(p.quat)]


def param_type(prog: Program, routine: str, name: str) -> Type:
    """The data type of a parameter of a loaded routine (e.g. a result record's)."""
    (sym,) = (p for p in prog.find_routine(routine).info.param_syms if p.name == name)
    assert sym.ty is not None  # the checker refuses a parameter of an unknown type
    return sym.ty


def record(ty: Type, value: list[Any], inner: str | None = None) -> dict[str, Any]:
    """A record value by field name; ``inner``: the field of that name, a record itself."""
    fields = ty.base.fields
    out = {name: v for (name, _), v in zip(fields, value, strict=True)}
    if inner is not None:
        out[inner] = record(dict(fields)[inner], out[inner])
    return out


def run_demo(
    scenario: Scenario | str | Path = DEFAULT_SCENARIO,
    seed: int | None = DEFAULT_SEED,
    out: Path | None = Path("out"),
    answers: Sequence[str] = ANSWERS,
    echo: Callable[[str], None] | None = None,
) -> DemoRun:
    """One demo run: teach, scCalibrate, the truth, the offline program before and after.
    HOME: of the controller is ``out/home`` (None: a temporary directory, removed after);
    ``echo`` sees every pendant line as it appears. Prints nothing and draws nothing, so a
    Monte Carlo can call it repeatedly (e.g. ``run_demo(seed=k, out=None)``)."""
    scen = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    lines: list[str] = []

    def show(line: str) -> None:
        lines.append(line)
        if echo is not None:
            echo(line)

    with tempfile.TemporaryDirectory(prefix="spherecal-demo-") as scratch:
        home = Path(scratch) if out is None else out / "home"
        run = Demo(scen, seed, home, answers, show).run()
    run.pendant = lines
    return run


def _vec(values: Sequence[float]) -> str:
    return " ".join(f"{v:9.3f}" for v in values)


def summary(run: DemoRun) -> str:
    """The run as the demo prints it after the pendant dialogue: spheres, TCP, work object,
    verification, the offline program, cycle time and whether each goal is met."""
    rows = [
        f"SphereCal {run.version} demo: scenario {run.scenario}, seed {run.seed}, probing mode "
        f"{run.mode}; world frame, mm",
        f"{'sphere':<8}{'role':<10}{'true centre':>30}{'fitted centre':>30}{'error':>8}{'+TCP':>8}",
    ]
    for s in run.spheres:
        rows.append(
            f"{s.name:<8}{s.role:<10}{_vec(s.true_centre):>30}{_vec(s.fitted_centre):>30}"
            f"{s.error_mm:8.3f}{s.error_true_tcp_mm:8.3f}"
        )
    w = run.wobj
    rows += [
        "(true centre: where the robot's own model puts the calibrated TCP when the real one "
        "is at the sphere's centre; +TCP: the error against the same for the true TCP)",
        f"TCP (flange frame): true {_vec(run.tcp_true)}, calibrated {_vec(run.tcp_calibrated)}, "
        f"error {run.tcp_error_mm:.3f}",
        f"work object: position error {w.position_error_mm:.4f} mm (u95 {w.u95_position_mm:.4f}),"
        f" against the true TCP {w.position_error_true_tcp_mm:.4f} mm; rotation error "
        f"{w.rotation_error_deg:.4f} deg (u95 {w.u95_rotation_deg:.4f})",
        f"DefAccFrame residuals: MaxErr {w.max_err_mm:.4f}, MeanErr {w.mean_err_mm:.4f}",
        f"verification on {run.verify_sphere} in the corrected work object: "
        f"{run.verify_error_mm:.4f}",
    ]
    p = run.program
    if p is None:
        rows.append(f"offline program: not run (written for fixture {PROGRAM_FIXTURE})")
    else:
        rows.append(
            f"offline program, {len(p.names)} targets, largest |true TCP - true target|: "
            f"{p.error_mm_before:.3f} in the CAD work object, {p.error_mm_after:.3f} corrected"
        )
    rows.append(
        f"cycle time of scCalibrate {run.cycle_time_s:.1f} s (simulated); log {run.log_file}"
    )
    for goal, value in run.goal_values():
        verdict = "not measured" if value is None else "met" if value <= goal.limit else "NOT met"
        shown = "-" if value is None else f"{value:.4f}"
        rows.append(f"goal {goal.name} <= {goal.limit:g} {goal.unit}: {shown} -> {verdict}")
    if any(v is not None and v > g.limit for g, v in run.goal_values()):
        rows.append(
            "(one run; over 200 runs and with which term limits each goal: docs/accuracy.md, "
            '"Work-object correction", make wobj-study)'
        )
    return "\n".join(rows)
