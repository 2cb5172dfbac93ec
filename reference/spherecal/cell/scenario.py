"""Scenario files: the virtual cell's robot, probe, spheres, obstacles, physics and signals.

A scenario is a TOML file (read with ``tomllib``); every key is documented in docs/simulation.md.
``load_scenario("thesis-irb1600id")`` finds the presets shipped in ``spherecal/scenarios``;
a path loads any file. Validation errors name the file and the key.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import MISSING, Field, dataclass, field, fields
from pathlib import Path
from typing import Any, TypeVar, get_args, get_type_hints

import numpy as np

from ..rapid.values import F32_MAX, copy_value
from .contact import Cone
from .kinematics import MODELS, Arm, within_limits
from .transforms import pose

R = TypeVar("R")

PRESETS = Path(__file__).resolve().parent.parent / "scenarios"


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message names the file and the key."""


def key(
    default: Any = MISSING,
    minimum: float | None = None,
    choices: tuple[str, ...] = (),
    like: str | None = None,
) -> Any:
    """A scenario key: its default (none: the file must give it; ``like``: the value of that
    key of the same table, see ``_default``) and its allowed values."""
    return field(default=default, metadata={"minimum": minimum, "choices": choices, "like": like})


def _default(f: Field[Any], values: dict[str, Any]) -> Any:
    """The default of a record field given the record's other ``values``: for ``key(like=X)``
    the value of X (a pose table that gives only some sub-keys takes the others from X). The
    one home of that rule: the reader and the records built in code (``_take_likes``)."""
    like = f.metadata.get("like")
    return values[like] if like is not None else f.default


def _take_likes(record: Any) -> None:
    """Fill the ``like`` fields a record was built without (None) from ``_default``."""
    for f in fields(record):
        if f.metadata.get("like") is not None and getattr(record, f.name) is None:
            object.__setattr__(record, f.name, _default(f, vars(record)))


@dataclass(frozen=True)
class PoseData:
    """A pose: position (mm) and ABB quaternion [q1..q4] (scalar first)."""

    pos: tuple[float, float, float] = key((0.0, 0.0, 0.0))
    quat: tuple[float, float, float, float] = key((1.0, 0.0, 0.0, 0.0))


ORIGIN = PoseData()


@dataclass(frozen=True)
class RobotData:
    """The arm: its model (kinematics), base frame in world, start joints (deg) and the
    kinematic errors of the physical arm, true minus the controller's model: joint zeros (deg;
    the arm stands at the reported joints plus these) and link dimensions (mm, in the order
    of ``kinematics.LINKS``). Zero (the default): the arm is its model."""

    model: str = key("IRB1600ID-4/1.5")
    base: PoseData = ORIGIN
    start_joints: tuple[float, ...] = key((0.0, 0.0, 0.0, 0.0, 30.0, 0.0))
    joint_offset_deg: tuple[float, ...] = key((0.0,) * 6)
    link_error_mm: tuple[float, ...] = key((0.0,) * 6)


MAX_JOINT_OFFSET_DEG = 1.0
"""Largest joint zero error a scenario may give (deg): an uncalibrated arm is off by hundredths
of a degree; a larger value is a unit slip (radians, arc minutes)."""

MAX_LINK_ERROR_MM = 5.0
"""Largest link dimension error a scenario may give (mm): real ones are tenths of a mm."""


@dataclass(frozen=True)
class ProbeData:
    """The spherical probe: radius and TCPs in the flange frame (true = physical, nominal = what
    the programs' tooldata says, cad = the drawing's, where a TCP calibration starts)."""

    radius: float = key(minimum=0.0)
    true_tcp: PoseData = ORIGIN
    nominal_tcp: PoseData = ORIGIN
    cad_tcp: PoseData = key(None, like="nominal_tcp")  # noqa: RUF009 (key() is a field)
    search_compliance: float = key(0.0, minimum=0.0)

    def __post_init__(self) -> None:
        _take_likes(self)


@dataclass(frozen=True, kw_only=True)
class SphereData:
    """A fixed sphere on a vertical post (a cylinder from the sphere centre down): ``centre``
    where it is, ``nominal_centre`` where the program believes it is (CAD or taught; what a
    harness teaches from, never the true centre)."""

    name: str = key()
    centre: tuple[float, float, float] = key()
    nominal_centre: tuple[float, float, float] = key(None, like="centre")
    radius: float = key(minimum=0.0)
    post_radius: float = key(0.0, minimum=0.0)
    post_length: float = key(0.0, minimum=0.0)

    def __post_init__(self) -> None:
        _take_likes(self)


@dataclass(frozen=True, kw_only=True)
class FixtureSphereData:
    """A sphere of the fixture, given in its object frame: ``at`` is the CAD centre (mm); the
    post, radius and name as a plain sphere's; ``role`` "reference" (measured to correct the
    work object) or "verify" (kept out of the correction, measured to check it)."""

    name: str = key()
    at: tuple[float, float, float] = key()
    radius: float = key(minimum=0.0)
    post_radius: float = key(0.0, minimum=0.0)
    post_length: float = key(0.0, minimum=0.0)
    role: str = key("reference", choices=("reference", "verify"))


@dataclass(frozen=True, kw_only=True)
class FixtureData:
    """A fixture carrying spheres: ``uframe`` is its CAD pose in world (what the program's
    wobjdata holds), ``oframe`` the object frame on it, ``actual`` its true pose in world.
    Each sphere truly lies at actual * oframe * at, and CAD says uframe * oframe * at
    (``fixture_spheres``)."""

    name: str = key()
    uframe: PoseData = ORIGIN
    oframe: PoseData = ORIGIN
    actual: PoseData = key(None, like="uframe")  # noqa: RUF009 (key() is a field)
    spheres: tuple[FixtureSphereData, ...] = ()

    def __post_init__(self) -> None:
        _take_likes(self)


@dataclass(frozen=True, kw_only=True)
class CupData:
    """A calibration cup: a fixed sphere, or a conical seat (centre = seated ball centre)."""

    kind: str = key("cone", choices=("cone", "sphere"))
    centre: tuple[float, float, float] = key()
    radius: float = key(0.0, minimum=0.0)
    half_angle_deg: float = key(45.0, minimum=1.0)
    depth: float = key(10.0, minimum=0.0)


@dataclass(frozen=True)
class ObstacleData:
    """A sphere (centre, radius > 0) or an axis-aligned box (lower < upper corners); the keys
    of the other shape may not be given."""

    kind: str = key(choices=("sphere", "box"))
    name: str = key()
    centre: tuple[float, float, float] = key((0.0, 0.0, 0.0))
    radius: float = key(0.0, minimum=0.0)
    lower: tuple[float, float, float] = key((0.0, 0.0, 0.0))
    upper: tuple[float, float, float] = key((0.0, 0.0, 0.0))
    conductive: bool = key(False)


OBSTACLE_SHAPES = {"sphere": ("centre", "radius"), "box": ("lower", "upper")}


@dataclass(frozen=True)
class TableData:
    """The table plane: its height (world z, mm); without ``z``, or not enabled, no table."""

    z: float | None = key(None)
    enabled: bool = key(True)


@dataclass(frozen=True)
class NoiseData:
    """Random errors of the reported position (all zero = exact)."""

    repeatability: float = key(0.0, minimum=0.0)
    play_deg: tuple[float, ...] = key((0.0,) * 6, minimum=0.0)
    force_jitter: float = key(0.0, minimum=0.0)
    jitter_per: str = key("contact", choices=("contact", "press"))
    drift: float = key(0.0, minimum=0.0)
    drift_time: float = key(600.0, minimum=1e-3)
    play_tau: float = key(0.0, minimum=0.0)  # s; 0: play drawn per approach, > 0: slow (OU)


@dataclass(frozen=True)
class ComplianceData:
    """Drive-train physics under contact (stiffness 0 = rigid) and the soft-servo model."""

    joint_stiffness: tuple[float, ...] = key((0.0,) * 6, minimum=0.0)
    backlash_deg: tuple[float, ...] = key((0.0,) * 6, minimum=0.0)
    servo_stiffness: tuple[float, ...] = key((1.0e5,) * 6, minimum=1e-9)
    softness_floor: float = key(0.02, minimum=1e-6)
    max_force: float = key(1.0e9, minimum=0.0)
    report: str = key("measured", choices=("measured", "reference"))


@dataclass(frozen=True)
class MotionData:
    """Timing: accelerations, joint speeds, settle time at fine points, MoveJ sampling."""

    acceleration: float = key(1000.0, minimum=1e-6)
    orient_acceleration: float = key(500.0, minimum=1e-6)
    joint_speed: tuple[float, ...] = key((150.0, 160.0, 170.0, 320.0, 400.0, 460.0), minimum=1e-6)
    joint_acceleration: float = key(500.0, minimum=1e-6)
    settle_fine: float = key(0.0, minimum=0.0)
    movej_step: float = key(0.5, minimum=1e-3)
    search_latency: float = key(0.0, minimum=0.0)
    search_latency_jitter: float = key(0.0, minimum=0.0)
    search_stop_time: float = key(0.0, minimum=0.0)
    probe_settle: float = key(0.2, minimum=0.0)


@dataclass(frozen=True)
class SignalData:
    """A digital signal: DI sources are "contact" (high while the probe touches) or "none"."""

    name: str = key()
    kind: str = key(choices=("DI", "DO"))
    source: str = key("none", choices=("none", "contact"))
    initial: float = key(0.0)


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A complete virtual cell (``name`` and ``description`` are the [scenario] table)."""

    name: str = key()
    description: str = key("")
    robot: RobotData
    probe: ProbeData
    spheres: tuple[SphereData, ...]
    cup: CupData | None
    obstacles: tuple[ObstacleData, ...]
    table_z: float | None
    noise: NoiseData
    compliance: ComplianceData
    motion: MotionData
    signals: tuple[SignalData, ...]
    fixture: FixtureData | None = None
    source: str = "<memory>"


# The tables of a scenario file and the record each fills; arrays of tables ([[spheres]]) too.
TABLES: dict[str, type] = {
    "robot": RobotData,
    "probe": ProbeData,
    "spheres": SphereData,
    "cup": CupData,
    "obstacles": ObstacleData,
    "table": TableData,
    "noise": NoiseData,
    "compliance": ComplianceData,
    "motion": MotionData,
    "signals": SignalData,
    "fixture": FixtureData,
}
HEAD = ("name", "description")  # the fields of Scenario that the [scenario] table holds


def scenario_keys() -> list[str]:
    """Every key a scenario file may hold, dotted (``motion.acceleration``, ``spheres.name``)."""
    keys = [f"scenario.{name}" for name in HEAD]
    for table, record in TABLES.items():
        keys += _dotted(table, record)
    return sorted(keys)


def _dotted(prefix: str, record: type) -> list[str]:
    hints = get_type_hints(record)
    out: list[str] = []
    for f in fields(record):
        name = f"{prefix}.{f.name}"
        hint = hints[f.name]
        inner = PoseData if hint is PoseData else next(iter(get_args(hint)), None)
        out += (
            _dotted(name, inner)
            if isinstance(inner, type) and dataclasses.is_dataclass(inner)
            else [name]
        )
    return out


class _Reader:
    """Typed access to one TOML table, with errors naming the file and the dotted key."""

    def __init__(self, data: dict[str, Any], where: str, prefix: str) -> None:
        self.data = data
        self.where = where
        self.prefix = prefix
        self.used: set[str] = set()

    def _key(self, key: str) -> str:
        return f"{self.prefix}.{key}" if self.prefix else key

    def fail(self, key: str, why: str) -> ScenarioError:
        return ScenarioError(f"{self.where}: key '{self._key(key)}': {why}")

    def get(self, key: str, default: Any = None) -> Any:
        self.used.add(key)
        return self.data.get(key, default)

    def _number(self, key: str, x: Any, minimum: float | None) -> float:
        """One number of a key: finite, within the float32 range (the controller's num holds
        every cell value the program sees), at least ``minimum``; TOML allows nan and inf, and
        ``nan < minimum`` is False, so each is refused by name."""
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise self.fail(key, f"expected a number, got {x!r}")
        if not math.isfinite(x) or abs(x) > F32_MAX:
            raise self.fail(key, f"expected a finite number within +/-{F32_MAX:.7g}, got {x}")
        if minimum is not None and x < minimum:
            raise self.fail(key, f"must be >= {minimum}, got {x}")
        return float(x)

    def num(self, key: str, default: float | None = None, minimum: float | None = None) -> float:
        v = self.get(key, default)
        if v is None:
            raise self.fail(key, "missing (a number is required)")
        return self._number(key, v, minimum)

    def vec(self, key: str, n: int, default: Any = None, minimum: float | None = None) -> tuple:
        v = self.get(key, default)
        if v is None:
            raise self.fail(key, f"missing (a list of {n} numbers is required)")
        if not isinstance(v, list | tuple) or len(v) != n:
            raise self.fail(key, f"expected a list of {n} numbers, got {v!r}")
        return tuple(self._number(key, x, minimum) for x in v)

    def flag(self, key: str, default: bool | None = None) -> bool:
        v = self.get(key, default)
        if v is None:
            raise self.fail(key, "missing (true or false is required)")
        if not isinstance(v, bool):
            raise self.fail(key, f"expected true or false, got {v!r}")
        return v

    def text(self, key: str, default: str | None = None, choices: tuple[str, ...] = ()) -> str:
        v = self.get(key, default)
        if v is None:
            raise self.fail(key, "missing (a string is required)")
        if not isinstance(v, str):
            raise self.fail(key, f"expected a string, got {v!r}")
        if choices and v not in choices:
            raise self.fail(key, f"must be one of {', '.join(choices)}; got {v!r}")
        return v

    def table(self, key: str) -> _Reader:
        v = self.get(key, {})
        if not isinstance(v, dict):
            raise self.fail(key, "expected a table")
        return _Reader(v, self.where, self._key(key))

    def tables(self, key: str) -> list[_Reader]:
        v = self.get(key, [])
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            raise self.fail(key, "expected an array of tables ([[...]])")
        return [_Reader(t, self.where, f"{self._key(key)}[{i}]") for i, t in enumerate(v)]

    def done(self) -> None:
        extra = sorted(set(self.data) - self.used)
        if extra:
            raise self.fail(extra[0], "unknown key")

    def value(self, f: Field[Any], ty: Any, values: dict[str, Any]) -> Any:
        """The key of a record field, with the field's default (given the record's ``values``
        read so far) and allowed values."""
        default = None if _default(f, values) is MISSING else _default(f, values)
        minimum, choices = f.metadata.get("minimum"), f.metadata.get("choices", ())
        if ty is float:
            return self.num(f.name, default, minimum)
        if ty == float | None:  # optional: no default, and absent means none
            return self.num(f.name, None, minimum) if f.name in self.data else None
        if ty is bool:
            return self.flag(f.name, default)
        if ty is str:
            return self.text(f.name, default, choices)
        if ty is PoseData:
            assert isinstance(default, PoseData), f.name  # every pose field has one
            return _pose(self.table(f.name), default)
        if Ellipsis in get_args(ty):
            assert default is not None, f.name  # a key of any length takes it from its default
            return self.vec(f.name, len(default), default, minimum)
        n = len(get_args(ty))
        return self.vec(f.name, n, default, minimum)

    def values(self, record: type, names: tuple[str, ...] | None = None) -> dict[str, Any]:
        """This table's keys: the fields of ``record`` (or only those ``names``)."""
        hints = get_type_hints(record)
        chosen = [f for f in fields(record) if names is None or f.name in names]
        out: dict[str, Any] = {}
        for f in chosen:
            out[f.name] = self.value(f, hints[f.name], out)
        self.done()
        return out

    def record(self, record: type[R]) -> R:
        """The record whose fields are this table's keys."""
        return record(**self.values(record))


def _pose(r: _Reader, base: PoseData) -> PoseData:
    """A pose table; the sub-keys it leaves out keep the values of ``base``."""
    pose = dataclasses.replace(base, **r.values(PoseData, tuple(r.data)))
    if sum(x * x for x in pose.quat) < 1e-12:
        raise r.fail("quat", "the quaternion must not be zero")
    return pose


def _robot(r: _Reader) -> RobotData:
    robot = r.record(RobotData)
    if robot.model not in MODELS:
        raise r.fail("model", f"unknown robot model {robot.model!r}; known: {', '.join(MODELS)}")
    if not within_limits(np.array(robot.start_joints), MODELS[robot.model]):
        raise r.fail("start_joints", f"outside the working range of {robot.model}")
    for name, limit, unit in (
        ("joint_offset_deg", MAX_JOINT_OFFSET_DEG, "deg"),
        ("link_error_mm", MAX_LINK_ERROR_MM, "mm"),
    ):
        if max(abs(v) for v in getattr(robot, name)) > limit:
            raise r.fail(name, f"each error must be within +-{limit:g} {unit}")
    return robot


def _check_post(r: _Reader, sphere: SphereData | FixtureSphereData) -> None:
    if sphere.post_radius >= sphere.radius > 0:
        raise r.fail("post_radius", "the post must be thinner than the sphere")


def _sphere(r: _Reader) -> SphereData:
    sphere = r.record(SphereData)
    _check_post(r, sphere)
    return sphere


def _fixture(r: _Reader) -> FixtureData:
    spheres = []
    for t in r.tables("spheres"):
        sphere = t.record(FixtureSphereData)
        _check_post(t, sphere)
        spheres.append(sphere)
    heads = tuple(f.name for f in fields(FixtureData) if f.name != "spheres")
    return FixtureData(**r.values(FixtureData, heads), spheres=tuple(spheres))


def fixture_cad_points(fixture: FixtureData) -> np.ndarray:
    """The CAD centres of the fixture's spheres in its uframe (oframe * at), N x 3 (mm)."""
    oframe = pose(fixture.oframe.pos, fixture.oframe.quat)
    at = np.array([s.at for s in fixture.spheres], dtype=np.float64).reshape(-1, 3)
    return np.asarray(at @ oframe[:3, :3].T + oframe[:3, 3], dtype=np.float64)


def fixture_spheres(fixture: FixtureData) -> tuple[SphereData, ...]:
    """The fixture's spheres as cell spheres in world: centre = actual * oframe * at,
    nominal_centre = uframe * oframe * at (posts vertical, as every sphere's)."""
    points = fixture_cad_points(fixture)

    def world(frame: PoseData) -> list[tuple[float, float, float]]:
        t = pose(frame.pos, frame.quat)
        return [(float(x), float(y), float(z)) for x, y, z in points @ t[:3, :3].T + t[:3, 3]]

    return tuple(
        SphereData(
            name=s.name,
            centre=true,
            nominal_centre=cad,
            radius=s.radius,
            post_radius=s.post_radius,
            post_length=s.post_length,
        )
        for s, true, cad in zip(
            fixture.spheres, world(fixture.actual), world(fixture.uframe), strict=True
        )
    )


CUP_MIN_RIM = 1e-3
"""mm: the least rim radius of a cone cup (a narrower hole is no cup, and a zero one leaves
the block without a top face)."""


def _cup(r: _Reader, probe_radius: float) -> CupData:
    cup = r.record(CupData)
    if cup.half_angle_deg >= 89.0:
        raise r.fail("half_angle_deg", "must be below 89 degrees")
    alpha = math.radians(cup.half_angle_deg)
    rim = Cone("cup", np.zeros(3), alpha, cup.depth, probe_radius).rim
    if cup.kind == "cone" and not rim >= CUP_MIN_RIM:
        raise r.fail(
            "depth",
            f"the rim radius (depth + probe.radius / sin(half_angle)) tan(half_angle) is {rim:g}"
            f" mm; a cone cup needs at least {CUP_MIN_RIM:g} mm",
        )
    return cup


def _obstacle(r: _Reader) -> ObstacleData:
    obstacle = r.record(ObstacleData)
    other = next(k for k in OBSTACLE_SHAPES if k != obstacle.kind)
    extra = [k for k in OBSTACLE_SHAPES[other] if k in r.data]
    if extra:
        raise r.fail(extra[0], f"a {obstacle.kind} obstacle has no {extra[0]}")
    if obstacle.kind == "sphere" and obstacle.radius <= 0.0:
        raise r.fail("radius", "a sphere obstacle needs a radius > 0")
    if obstacle.kind == "box" and any(
        a >= b for a, b in zip(obstacle.lower, obstacle.upper, strict=True)
    ):
        raise r.fail("upper", "every upper coordinate must exceed the lower one")
    return obstacle


def _compliance(r: _Reader) -> ComplianceData:
    compliance = r.record(ComplianceData)
    if compliance.softness_floor > 1.0:
        raise r.fail("softness_floor", "must be at most 1")
    return compliance


def _signal(r: _Reader) -> SignalData:
    signal = r.record(SignalData)
    if signal.kind == "DO" and signal.source != "none":
        raise r.fail("source", "only a DI can have a source")
    if signal.initial not in (0.0, 1.0):
        raise r.fail("initial", "must be 0 or 1")
    return signal


def parse_scenario(data: dict[str, Any], where: str = "<memory>") -> Scenario:
    """Build and validate a Scenario from parsed TOML; errors name ``where`` and the key."""
    top = _Reader(data, where, "")
    head = top.table("scenario").values(Scenario, HEAD)
    cup_t = top.get("cup")
    table = top.table("table").record(TableData)
    spheres = tuple(_sphere(t) for t in top.tables("spheres"))
    fixture = _fixture(top.table("fixture")) if top.get("fixture") is not None else None
    if fixture is not None:
        spheres += fixture_spheres(fixture)
    names = [s.name for s in spheres]
    if len(set(names)) != len(names):
        raise top.fail("spheres", "sphere names must be unique (spheres and fixture.spheres)")
    signals = tuple(_signal(t) for t in top.tables("signals"))
    if len({s.name.lower() for s in signals}) != len(signals):
        raise top.fail("signals", "signal names must be unique")
    probe = top.table("probe").record(ProbeData)
    scen = Scenario(
        **head,
        robot=_robot(top.table("robot")),
        probe=probe,
        spheres=spheres,
        cup=_cup(top.table("cup"), probe.radius) if cup_t is not None else None,
        obstacles=tuple(_obstacle(t) for t in top.tables("obstacles")),
        table_z=table.z if table.enabled else None,
        noise=top.table("noise").record(NoiseData),
        compliance=_compliance(top.table("compliance")),
        motion=top.table("motion").record(MotionData),
        signals=signals,
        fixture=fixture,
        source=where,
    )
    top.done()
    return scen


#: The loaddata of the probe's tooldata in our programs: 1 kg, centre of gravity 100 mm along
#: the tool z axis, no inertia: a plausible load, since a tool used in motion needs a positive
#: mass (memory of the tooldata chapter, unconfirmed). The virtual cell has no dynamics and
#: never reads it.
PROBE_LOAD = [1.0, [0.0, 0.0, 100.0], [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0]


def _probe_tooldata(tcp: PoseData) -> list[Any]:
    return [True, [list(tcp.pos), list(tcp.quat)], copy_value(PROBE_LOAD)]


def nominal_tooldata(scenario: Scenario) -> list[Any]:
    """The tooldata a RAPID program uses for the probe: the scenario's nominal TCP."""
    return _probe_tooldata(scenario.probe.nominal_tcp)


def cad_tooldata(scenario: Scenario) -> list[Any]:
    """The probe's tooldata from its drawing (``probe.cad_tcp``): what a TCP calibration starts
    from and corrects."""
    return _probe_tooldata(scenario.probe.cad_tcp)


def physical_arm(scenario: Scenario) -> Arm:
    """The scenario's physical arm: its model with the kinematic errors of ``[robot]``."""
    robot = scenario.robot
    return Arm.with_errors(MODELS[robot.model], robot.joint_offset_deg, robot.link_error_mm)


def preset_names() -> list[str]:
    """Names of the shipped presets (file stems in spherecal/scenarios)."""
    return sorted(p.stem for p in PRESETS.glob("*.toml"))


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a preset by name (``"ideal"``, ``"thesis-irb1600id"``) or a TOML file by path."""
    path = Path(name_or_path)
    if not path.suffix and not path.exists():
        path = PRESETS / f"{name_or_path}.toml"
        if not path.exists():
            raise ScenarioError(
                f"no scenario preset {str(name_or_path)!r}; presets: {', '.join(preset_names())}"
            )
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError as exc:
        raise ScenarioError(f"{path}: file not found") from exc
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from exc
    return parse_scenario(data, str(path))
