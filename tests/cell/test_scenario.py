"""Scenario loading and validation."""

import dataclasses
import re
import tomllib
from pathlib import Path

import pytest
from spherecal.cell import ScenarioError, load_scenario, parse_scenario, preset_names
from spherecal.cell.scenario import (
    PRESETS,
    PROBE_LOAD,
    TABLES,
    ComplianceData,
    CupData,
    MotionData,
    NoiseData,
    ObstacleData,
    PoseData,
    ProbeData,
    RobotData,
    SignalData,
    SphereData,
    cad_tooldata,
    nominal_tooldata,
    scenario_keys,
)


def _ideal() -> dict:
    return tomllib.loads((PRESETS / "ideal.toml").read_text())


def test_presets_load_by_name():
    assert {"ideal", "thesis-irb1600id"} <= set(preset_names())
    s = load_scenario("thesis-irb1600id")
    assert s.probe.radius == 5.0 and s.spheres[0].radius == 10.0
    assert s.noise.play_deg[4] > 0 and s.motion.settle_fine == 0.1
    assert s.motion.probe_settle == 1.0  # the thesis waits 1 s after each push
    assert s.cup is not None and s.cup.kind == "cone"  # for the probe TCP calibration
    ideal = load_scenario("ideal")
    assert ideal.noise.repeatability == 0 and not any(ideal.compliance.joint_stiffness)


THESIS_QUAT = (0.983132, -0.00145, 0.176582, 0.0476255)


def test_cad_tcp_of_the_presets():
    """The thesis's CAD tool Meas_Sphere1 (appendix 7.1), 4.4 mm off the true TCP; the ideal
    cell's drawing 2.06 mm off, on every axis."""
    thesis, ideal = load_scenario("thesis-irb1600id"), load_scenario("ideal")
    assert thesis.probe.cad_tcp.pos == (40.0001, 3.0, 320.0)
    assert thesis.probe.cad_tcp.quat == thesis.probe.nominal_tcp.quat == THESIS_QUAT
    off = [c - t for c, t in zip(ideal.probe.cad_tcp.pos, ideal.probe.true_tcp.pos, strict=True)]
    assert off == pytest.approx([1.0, -1.5, 1.0])
    assert cad_tooldata(thesis)[1] == [[40.0001, 3.0, 320.0], list(THESIS_QUAT)]
    assert cad_tooldata(thesis)[2] == nominal_tooldata(thesis)[2]  # the same load


def test_cad_tcp_left_out_is_the_nominal_tcp():
    d = _ideal()
    del d["probe"]["cad_tcp"]
    d["probe"]["nominal_tcp"] = {"pos": [1, 2, 3], "quat": [0, 1, 0, 0]}
    s = parse_scenario(d)
    assert s.probe.cad_tcp == s.probe.nominal_tcp
    assert cad_tooldata(s) == nominal_tooldata(s) == [True, [[1, 2, 3], [0, 1, 0, 0]], PROBE_LOAD]
    d["probe"]["cad_tcp"] = {"pos": [4, 5, 6]}  # a drawing that gives only the position
    assert parse_scenario(d).probe.cad_tcp == PoseData((4.0, 5.0, 6.0), (0.0, 1.0, 0.0, 0.0))
    d["probe"]["cad_tcp"] = {"quat": [0, 0, 1, 0]}
    assert parse_scenario(d).probe.cad_tcp == PoseData((1.0, 2.0, 3.0), (0.0, 0.0, 1.0, 0.0))


def test_a_probe_built_in_code_without_a_cad_tcp_takes_the_nominal_one():
    nominal = PoseData((1.0, 2.0, 3.0), (0.0, 1.0, 0.0, 0.0))
    assert ProbeData(radius=5.0, nominal_tcp=nominal).cad_tcp == nominal
    drawing = PoseData((4.0, 5.0, 6.0))
    assert ProbeData(radius=5.0, nominal_tcp=nominal, cad_tcp=drawing).cad_tcp == drawing


def test_nominal_centre_left_out_is_the_true_centre_and_given_is_kept():
    d = _ideal()
    d["spheres"][0]["centre"] = [1, 2, 3]
    d["spheres"][0].pop("nominal_centre", None)
    assert parse_scenario(d).spheres[0].nominal_centre == (1.0, 2.0, 3.0)
    d["spheres"][0]["nominal_centre"] = [1, 2, 4]  # believed 1 mm higher
    sphere = parse_scenario(d).spheres[0]
    assert (sphere.centre, sphere.nominal_centre) == ((1.0, 2.0, 3.0), (1.0, 2.0, 4.0))
    built = SphereData(name="S", centre=(1.0, 2.0, 3.0), radius=9.0)
    assert built.nominal_centre == built.centre
    d["spheres"][0]["nominal_centre"] = [1, 2]
    with pytest.raises(ScenarioError, match=r"spheres\[0\].nominal_centre"):
        parse_scenario(d)


def test_unknown_preset_lists_presets():
    with pytest.raises(ScenarioError, match="ideal"):
        load_scenario("nope")


@pytest.mark.parametrize(
    ("section", "key", "value", "message"),
    [
        ("probe", "radius", -1.0, "probe.radius"),
        ("probe", "colour", "red", "probe.colour.*unknown"),
        ("noise", "play_deg", [0, 0], "noise.play_deg.*6 numbers"),
        ("noise", "play_tau", -1.0, "noise.play_tau.*>= 0"),
        ("compliance", "report", "magic", "compliance.report.*one of"),
        ("robot", "model", "IRB9999", "robot.model"),
    ],
)
def test_validation_names_file_and_key(section, key, value, message):
    d = _ideal()
    d[section][key] = value
    with pytest.raises(ScenarioError, match=message) as err:
        parse_scenario(d, "my.toml")
    assert str(err.value).startswith("my.toml")


def test_bad_toml_file(tmp_path):
    p = tmp_path / "x.toml"
    p.write_text("[scenario\n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(p)


DOCS = Path(__file__).resolve().parents[2] / "docs" / "simulation.md"


def _documented_keys() -> set[str]:
    text = DOCS.read_text(encoding="utf-8")
    table = text.split("## Scenario keys (TOML)", 1)[1].split("\n## ", 1)[0]
    rows = [line.split("|")[1] for line in table.splitlines() if line.startswith("| `")]
    return {k for row in rows for k in re.findall(r"`([a-z_]+(?:\.[a-z_]+)+)`", row)}


def test_docs_list_every_scenario_key():
    assert _documented_keys() == set(scenario_keys())


def _dotted(data: dict, prefix: str = "") -> set[str]:
    out: set[str] = set()
    for k, v in data.items():
        entries = v if isinstance(v, list) and v and isinstance(v[0], dict) else [v]
        for entry in entries:
            name = f"{prefix}{k}"
            out |= _dotted(entry, name + ".") if isinstance(entry, dict) else {name}
    return out


@pytest.mark.parametrize("preset", preset_names())
def test_preset_keys_are_scenario_keys(preset):
    data = tomllib.loads((PRESETS / f"{preset}.toml").read_text())
    assert _dotted(data) <= set(scenario_keys())


def test_absent_keys_take_the_record_defaults():
    minimal = {
        "scenario": {"name": "bare"},
        "probe": {"radius": 4.0},
        "spheres": [{"name": "S", "centre": [0, 0, 0], "radius": 9.0}],
        "cup": {"centre": [1, 2, 3]},
        "signals": [{"name": "diTouch", "kind": "DI"}],
    }
    s = parse_scenario(minimal)
    assert s.description == ""
    assert (s.robot, s.noise, s.compliance, s.motion) == (
        RobotData(),
        NoiseData(),
        ComplianceData(),
        MotionData(),
    )
    assert s.probe == ProbeData(radius=4.0)
    assert s.spheres == (SphereData(name="S", centre=(0.0, 0.0, 0.0), radius=9.0),)
    assert s.cup == CupData(centre=(1.0, 2.0, 3.0))
    assert s.signals == (SignalData(name="diTouch", kind="DI"),)
    assert s.table_z is None and s.obstacles == ()


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"probe": {}}, "probe.radius.*missing"),
        ({"spheres": [{"name": "S", "radius": 1.0}]}, r"spheres\[0\].centre.*missing"),
        ({"cup": {}}, "cup.centre.*missing"),
        ({"scenario": {}}, "scenario.name"),
    ],
)
def test_keys_without_default_are_required(data, message):
    d = _ideal()
    for section, value in data.items():
        d[section] = value
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(d, "my.toml")


def _bounded_keys() -> list[tuple[str, str, object]]:
    """(table, key, a value below its minimum) for every bounded key of the single tables."""
    out = []
    for table in ("probe", "noise", "compliance", "motion"):
        for f in dataclasses.fields(TABLES[table]):
            low = f.metadata.get("minimum")
            if low is None:
                continue
            below = low - 1.0
            out.append((table, f.name, [below] * len(f.default) if f.type != "float" else below))
    return out


@pytest.mark.parametrize(("table", "key", "value"), _bounded_keys())
def test_every_minimum_is_enforced(table, key, value):
    d = _ideal()
    d.setdefault(table, {})[key] = value
    with pytest.raises(ScenarioError, match=rf"{table}\.{key}.*>= "):
        parse_scenario(d, "my.toml")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"scenario": {}}, r"scenario\.name.*missing \(a string is required\)"),
        ({"signals": [{"kind": "DI"}]}, r"signals\[0\]\.name.*missing \(a string is required\)"),
    ],
)
def test_a_missing_string_is_reported_missing(data, message):
    d = _ideal()
    d.update(data)
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(d, "my.toml")


SPHERE_OBSTACLE = {"kind": "sphere", "name": "clamp", "centre": [1, 2, 3], "radius": 4}


def test_obstacles_and_the_table_read_their_records():
    d = _ideal()
    box = {"kind": "box", "name": "block", "lower": [0, 0, 0], "upper": [1, 2, 3]}
    d["obstacles"] = [SPHERE_OBSTACLE, box]
    d["table"] = {"z": 5.0, "enabled": False}
    s = parse_scenario(d, "my.toml")
    assert s.obstacles == (
        ObstacleData("sphere", "clamp", centre=(1.0, 2.0, 3.0), radius=4.0),
        ObstacleData("box", "block", lower=(0.0, 0.0, 0.0), upper=(1.0, 2.0, 3.0)),
    )
    assert s.table_z is None  # not enabled
    d["table"] = {"z": 5.0}
    assert parse_scenario(d, "my.toml").table_z == 5.0  # enabled by default


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"name": None}, r"obstacles\[0\]\.name.*missing"),
        ({"radius": None}, r"obstacles\[0\]\.radius.*radius > 0"),
        ({"radius": -1}, r"obstacles\[0\]\.radius.*>= 0"),
        ({"lower": [0, 0, 0]}, r"obstacles\[0\]\.lower.*sphere obstacle has no lower"),
        ({"kind": "cone"}, r"obstacles\[0\]\.kind.*one of sphere, box"),
    ],
)
def test_obstacle_keys_are_checked(change, message):
    d = _ideal()
    obstacle = {k: v for k, v in {**SPHERE_OBSTACLE, **change}.items() if v is not None}
    d["obstacles"] = [obstacle]
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(d, "my.toml")


def test_table_enabled_must_be_true_or_false():
    d = _ideal()
    d["table"] = {"z": 0.0, "enabled": 1}
    with pytest.raises(ScenarioError, match=r"table\.enabled.*true or false"):
        parse_scenario(d, "my.toml")


def _numeric_keys() -> list[tuple[str, str, int]]:
    """(table, key, list length or 0) for every number and list of numbers of the single
    tables."""
    out = []
    for table in ("probe", "noise", "compliance", "motion"):
        for f in dataclasses.fields(TABLES[table]):
            if f.type == "float":
                out.append((table, f.name, 0))
            elif f.type.startswith("tuple[float"):
                out.append((table, f.name, len(f.default)))
    return out


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), 1e39, 1e300])
@pytest.mark.parametrize(("table", "key", "length"), _numeric_keys())
def test_numbers_must_be_finite_within_float32(table, key, length, bad):
    """_Reader.num and _Reader.vec refuse what TOML allows but no num holds (NaN passes every
    `v < minimum` test, so it is refused by name)."""
    d = _ideal()
    d.setdefault(table, {})[key] = [bad] * length if length else bad
    with pytest.raises(ScenarioError, match=rf"{table}\.{key}.*finite number"):
        parse_scenario(d, "my.toml")


def test_a_sphere_centre_beyond_float32_is_refused():
    d = _ideal()
    d["spheres"][0]["centre"] = [0, 800, 1e300]
    with pytest.raises(ScenarioError, match=r"spheres\[0\]\.centre.*finite number"):
        parse_scenario(d, "my.toml")


@pytest.mark.parametrize(
    ("joints", "message"),
    [([0, 0, 0, 0, 136, 0], "outside the working range"), ([0, 0, 0], "list of 6 numbers")],
)
def test_start_joints_are_checked_by_the_reader(joints, message):
    """The reader, not the cell, refuses start joints outside the model's working range."""
    d = _ideal()
    d["robot"]["start_joints"] = joints
    with pytest.raises(ScenarioError, match=rf"robot\.start_joints.*{message}"):
        parse_scenario(d, "my.toml")


def test_a_cone_cup_without_a_rim_is_refused_by_its_depth():
    """probe.radius 0 and cup.depth 0 leave the hole no rim (and the block no top face): the
    reader names the key instead of the cell failing with a division by zero."""
    d = _ideal()
    d["probe"]["radius"] = 0.0
    d["cup"]["depth"] = 0.0
    with pytest.raises(ScenarioError, match=r"key 'cup\.depth'.*rim radius"):
        parse_scenario(d)
    d["cup"]["depth"] = 1.0
    parse_scenario(d)


QUARTER_TURN_Z = [0.70710678118654752, 0.0, 0.0, 0.70710678118654752]


def _with_fixture(**fixture) -> dict:
    d = _ideal()
    base = {
        "name": "plate",
        "uframe": {"pos": [100.0, 200.0, 0.0], "quat": QUARTER_TURN_Z},
        "oframe": {"pos": [10.0, 0.0, 5.0]},
        "actual": {"pos": [101.0, 200.0, 0.0], "quat": [1.0, 0.0, 0.0, 0.0]},
        "spheres": [
            {"name": "F1", "at": [1.0, 2.0, 3.0], "radius": 10.0, "post_radius": 4.0},
            {"name": "F2", "at": [0.0, 0.0, 0.0], "radius": 8.0, "role": "verify"},
        ],
    }
    d["fixture"] = {**base, **fixture}
    return d


def test_fixture_spheres_lie_at_actual_oframe_at_and_cad_at_uframe_oframe_at():
    """uframe turned 90 deg about z: (x, y, z) -> (-y, x, z); oframe * at = (11, 2, 8)."""
    s = parse_scenario(_with_fixture())
    plain, f1, f2 = s.spheres  # the plain [[spheres]] first, then the fixture's
    assert plain.name == _ideal()["spheres"][0]["name"]
    assert f1.nominal_centre == pytest.approx((98.0, 211.0, 8.0), abs=1e-9)
    assert f1.centre == pytest.approx((112.0, 202.0, 8.0), abs=1e-9)
    assert (f1.radius, f1.post_radius, f2.radius) == (10.0, 4.0, 8.0)
    assert f2.centre == pytest.approx((111.0, 200.0, 5.0), abs=1e-9)
    assert s.fixture is not None and s.fixture.name == "plate"
    assert [x.role for x in s.fixture.spheres] == ["reference", "verify"]
    assert s.fixture.spheres[0].at == (1.0, 2.0, 3.0)
    assert parse_scenario(_ideal()).fixture is None


def test_a_fixture_without_actual_stands_where_cad_says():
    d = _with_fixture()
    del d["fixture"]["actual"]
    s = parse_scenario(d)
    assert s.fixture is not None and s.fixture.actual == s.fixture.uframe
    assert all(x.centre == x.nominal_centre for x in s.spheres)
    d["fixture"]["actual"] = {"pos": [0.0, 0.0, 0.0]}  # the rotation from uframe
    actual = parse_scenario(d).fixture.actual
    assert actual == PoseData((0.0, 0.0, 0.0), tuple(QUARTER_TURN_Z))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"name": None}, r"fixture\.name.*missing"),
        ({"uframe": {"quat": [0, 0, 0, 0]}}, r"fixture\.uframe\.quat.*not be zero"),
        ({"spheres": [{"name": "F", "radius": 1.0}]}, r"fixture\.spheres\[0\]\.at.*missing"),
        (
            {"spheres": [{"name": "F", "at": [0, 0, 0], "radius": 5.0, "role": "spare"}]},
            r"fixture\.spheres\[0\]\.role.*one of reference, verify",
        ),
        (
            {"spheres": [{"name": "F", "at": [0, 0, 0], "radius": 5.0, "post_radius": 5.0}]},
            r"fixture\.spheres\[0\]\.post_radius.*thinner",
        ),
        (
            {"spheres": [{"name": "S1", "at": [0, 0, 0], "radius": 5.0}]},
            r"spheres.*unique",
        ),
        ({"colour": "red"}, r"fixture\.colour.*unknown"),
    ],
)
def test_fixture_keys_are_checked(change, message):
    d = _with_fixture(**change)
    d["fixture"] = {k: v for k, v in d["fixture"].items() if v is not None}
    with pytest.raises(ScenarioError, match=message) as err:
        parse_scenario(d, "my.toml")
    assert str(err.value).startswith("my.toml")


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("joint_offset_deg", [0, 0, 0, 0, 0, 1.5], r"robot\.joint_offset_deg.*within \+-1 deg"),
        ("link_error_mm", [0, -6, 0, 0, 0, 0], r"robot\.link_error_mm.*within \+-5 mm"),
        ("link_error_mm", [0.1, 0.2], r"robot\.link_error_mm.*6 numbers"),
    ],
)
def test_kinematic_errors_are_checked(key, value, message):
    d = _ideal()
    d["robot"][key] = value
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(d, "my.toml")


def test_kinematic_errors_default_to_none():
    robot = load_scenario("thesis-irb1600id").robot
    assert robot.joint_offset_deg == (0.0,) * 6 and robot.link_error_mm == (0.0,) * 6
