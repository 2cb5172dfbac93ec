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
Monte Carlo can call it many times; ``summary`` and ``report.py`` present one run.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .cell.scenario import Scenario, ScenarioError, cad_tooldata, load_scenario
from .cell.transforms import matrix_to_quat, quat_to_matrix
from .frames import Frame
from .probing import contact_signal
from .rapid.builtins.registry import WOBJ0
from .rapid.controller import VirtualController
from .rapid.devices import Pendant
from .rapid.errcodes import PENDANT_CONSTS
from .rapid.runtime import Program, new_data
from .rapidlib import RAPID_DIR
from .tcpcal import START_HEIGHT, above, teach

DEFAULT_SCENARIO = "fixture-irb1600id"
DEFAULT_SEED = 1
#: The pendant's answers, in the order scCalibrate asks: apply the TCP, apply the work object.
ANSWERS = ("resOK", "resOK")
#: ProbeSphere's mode in the demo: \Contact, the most accurate in docs/probing.md.
MODE = "contact"
PROGRAM = Path(__file__).resolve().parent / "programs" / "FixtureProgram.mod"
#: The offline program is written for this fixture (its [fixture] name); another is not run.
PROGRAM_FIXTURE = "fixture-irb1600id"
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
    the effective truth: where the robot's own model puts the TCP when the real probe centre
    is at the sphere's physical centre (``physical_centre``); the fit can only find that."""

    name: str
    role: str
    true_centre: list[float]
    physical_centre: list[float]
    fitted_centre: list[float]
    radius: float
    points: list[list[float]] = field(repr=False)

    @property
    def error_mm(self) -> float:
        return float(np.linalg.norm(np.subtract(self.fitted_centre, self.true_centre)))

    def residuals(self) -> list[float]:
        """Each point's distance from the fitted sphere, mm (outside > 0)."""
        d = np.linalg.norm(np.subtract(self.points, self.fitted_centre), axis=1)
        return [float(v) for v in d - self.radius]


@dataclass
class WobjOutcome:
    """The work object's uframe (world): CAD, the effective truth and the corrected one, each
    as [[x, y, z], [q1, q2, q3, q4]]; the errors as wobjcal.correction_error gives them."""

    cad: list[Any]
    truth: list[Any]
    corrected: list[Any]
    cad_points: list[list[float]]
    position_error_mm: float
    rotation_error_deg: float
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
    """One run of the demo: everything report.json and the plots show."""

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


def pose_frame(p: Sequence[Any]) -> Frame:
    """A RAPID pose [[x, y, z], [q1..q4]] as a Frame."""
    return Frame(quat_to_matrix(p[1]), np.array(p[0], dtype=np.float64))


def frame_pose(f: Frame) -> list[Any]:
    """A Frame as a RAPID pose [[x, y, z], [q1..q4]]."""
    return [[float(v) for v in f.origin], [float(v) for v in matrix_to_quat(f.rotation)]]


def library_files() -> list[Path]:
    """The RAPID library (every module scFlow needs) and the offline program, one task."""
    return [*sorted(RAPID_DIR.glob("*.mod")), PROGRAM]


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
    ) -> None:
        if scenario.fixture is None:
            raise ScenarioError(f"{scenario.source}: no [fixture]: the demo calibrates one")
        if scenario.cup is None:
            raise ScenarioError(f"{scenario.source}: no [cup]: the demo calibrates the TCP in it")
        self.scenario = scenario
        self.fixture = scenario.fixture
        self.ctrl = VirtualController(home=home, scenario=scenario, seed=seed)
        self.ctrl.pendant = DialoguePendant(answers, echo)
        self.prog: Program = self.ctrl.load(library_files())
        self.prog.set("tProbe", cad_tooldata(scenario))
        self.prog.set("wobjFixture", self.cad_wobj())

    def cad_wobj(self) -> list[Any]:
        """The work object as the offline program's CAD has it."""
        f = self.fixture
        return [
            False,
            True,
            "",
            [list(f.uframe.pos), list(f.uframe.quat)],
            [list(f.oframe.pos), list(f.oframe.quat)],
        ]

    def contact_radius(self) -> float:
        return self.scenario.probe.radius + self.fixture.spheres[0].radius

    def teach(self) -> tuple[list[Any], list[Any]]:
        """Teach (over the first reference sphere's CAD place, tool z down), then TcpStart
        (START_HEIGHT over the cup seat, where scTcpCalibCup starts), both by jogging with the
        CAD tool; the robot stays at TcpStart."""
        s = self.scenario
        first = self.reference_spheres()[0]
        over = above(first.nominal_centre, self.contact_radius() + TEACH_GAP)
        taught = teach(self.ctrl, cad_tooldata(s), over)
        assert s.cup is not None  # checked in __init__
        start = teach(self.ctrl, cad_tooldata(s), above(s.cup.centre, START_HEIGHT))
        return taught, start

    def reference_spheres(self) -> list[Any]:
        return [sp for sp in self.fixture_spheres() if sp.role == "reference"]

    def fixture_spheres(self) -> list[Any]:
        return list(self.fixture.spheres)

    def empty(self, type_name: str) -> Any:
        """A fresh value of a RAPID type of the loaded library (e.g. a result record)."""
        return new_data(self.prog.task.types[type_name.lower()], [])

    def true_frame(self) -> Frame:
        """The fixture's object frame where it physically is (actual uframe * oframe)."""
        f = self.fixture
        return pose_frame([f.oframe.pos, f.oframe.quat]).then(
            pose_frame([f.actual.pos, f.actual.quat])
        )

    def run_program(self, wobj: list[Any]) -> list[list[float]]:
        """The offline program in ``wobj``: the true probe centre (world) at each target."""
        self.prog.set("wobjFixture", wobj)
        reached = []
        for index in range(1, self.program_count() + 1):
            self.prog.call("GoTarget", index)
            reached.append([float(v) for v in self.ctrl.cell.probe_centre()])
        return reached

    def program_count(self) -> int:
        return len(self.prog.get("pTargets"))

    def program_truth(self) -> list[list[float]]:
        """Where the program's targets truly are on the fixture (world)."""
        targets = [t[0] for t in self.prog.get("pTargets")]
        return [[float(v) for v in p] for p in self.true_frame().apply(targets)]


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
        f"{'sphere':<8}{'role':<10}{'true centre':>30}{'fitted centre':>30}{'error':>8}",
    ]
    for s in run.spheres:
        rows.append(
            f"{s.name:<8}{s.role:<10}{_vec(s.true_centre):>30}{_vec(s.fitted_centre):>30}"
            f"{s.error_mm:8.3f}"
        )
    w = run.wobj
    rows += [
        "(true centre: where the robot's own model has the sphere, the truth a fit can reach)",
        f"TCP (flange frame): true {_vec(run.tcp_true)}, calibrated {_vec(run.tcp_calibrated)}, "
        f"error {run.tcp_error_mm:.3f}",
        f"work object: position error {w.position_error_mm:.4f} mm (u95 {w.u95_position_mm:.4f}),"
        f" rotation error {w.rotation_error_deg:.4f} deg (u95 {w.u95_rotation_deg:.4f}); "
        f"DefAccFrame MaxErr {w.max_err_mm:.4f}, MeanErr {w.mean_err_mm:.4f}",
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
    return "\n".join(rows)
