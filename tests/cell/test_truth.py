"""The cell's kinematic errors and its truth API (spherecal.cell.truth)."""

import dataclasses

import numpy as np
import pytest
from spherecal.cell import Cell, load_scenario, truth
from spherecal.cell.kinematics import IRB1600ID, fk_matrix
from spherecal.cell.montecarlo import FINE, V_AS, V_GEN, WOBJ0, _rel_tool
from spherecal.cell.scenario import Scenario, physical_arm
from spherecal.cell.transforms import matrix_to_quat, pose, quat_to_matrix, rotation_angle

IDEAL = load_scenario("ideal")
FIXTURE = load_scenario("fixture-irb1600id")

# our test values, unlike the default scenario's: every joint and link wrong
JOINT_OFFSET = (0.03, -0.02, 0.015, -0.04, 0.025, -0.05)
LINK_ERROR = (0.3, -0.2, 0.25, -0.15, 0.2, -0.35)
LINK_NAMES = ("d1", "a1", "a2", "a3", "d4", "d6")  # the order of robot.link_error_mm


def _with_errors(scen: Scenario, joints=JOINT_OFFSET, links=LINK_ERROR) -> Scenario:
    robot = dataclasses.replace(scen.robot, joint_offset_deg=joints, link_error_mm=links)
    return dataclasses.replace(scen, robot=robot)


def _true_tool(scen: Scenario) -> list:
    tcp = scen.probe.true_tcp
    return [True, [list(tcp.pos), list(tcp.quat)], [1.0, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]]


def _true_orient(cell: Cell) -> list[float]:
    """The world orientation of the true TCP where the physical arm stands."""
    tcp = pose(cell.scenario.probe.true_tcp.pos, cell.scenario.probe.true_tcp.quat)
    return matrix_to_quat((cell.arm.flange(cell.q_rep) @ tcp)[:3, :3]).tolist()


def test_the_physical_arm_is_the_model_with_the_errors_added():
    """The true probe stands where the perturbed geometry at joints + offset puts the true TCP;
    CRobT reports the nominal forward kinematics of the same joints."""
    scen = _with_errors(IDEAL)
    cell = Cell(scen, seed=0)
    q = np.array(scen.robot.start_joints)
    perturbed = dataclasses.replace(
        IRB1600ID,
        **{
            name: getattr(IRB1600ID, name) + e
            for name, e in zip(LINK_NAMES, LINK_ERROR, strict=True)
        },
    )
    tcp = pose(scen.probe.true_tcp.pos, scen.probe.true_tcp.quat)
    true_probe = (fk_matrix(q + np.array(JOINT_OFFSET), perturbed) @ tcp)[:3, 3]
    believed = (fk_matrix(q) @ tcp)[:3, 3]
    assert cell.probe_centre() == pytest.approx(true_probe, abs=1e-9)
    assert cell.robtarget(_true_tool(scen), WOBJ0)[0] == pytest.approx(believed, abs=1e-9)
    assert np.linalg.norm(true_probe - believed) > 0.5


def test_crobt_is_the_model_point_of_the_true_probe_after_a_move():
    scen = _with_errors(IDEAL)
    cell = Cell(scen, seed=0)
    tool = _true_tool(scen)
    target = _rel_tool(cell.robtarget(tool, WOBJ0), 60.0, -40.0, -30.0)
    cell.move_linear(target, V_GEN, FINE, tool, WOBJ0)
    reported = np.array(cell.robtarget(tool, WOBJ0)[0])
    assert reported == pytest.approx(target[0], abs=1e-6)  # the controller believes it arrived
    model = truth.model_point(scen, cell.probe_centre(), _true_orient(cell))
    assert model == pytest.approx(reported, abs=1e-6)
    error = truth.absolute_error(scen, cell.probe_centre(), _true_orient(cell))
    assert error[0] == pytest.approx(np.linalg.norm(reported - cell.probe_centre()), abs=1e-6)
    assert error[0] > 0.5


def test_a_soft_rest_holds_the_physical_arm_at_the_contact():
    """Under soft servo the link joints put the PHYSICAL probe on the rest point (the rest is
    solved with the true geometry, not the model's)."""
    scen = _with_errors(IDEAL)
    cell = Cell(scen, seed=0)
    tool = _true_tool(scen)
    for axis in range(1, 7):
        cell.soft_act(axis, 40)
    cell.move_linear(_rel_tool(cell.robtarget(tool, WOBJ0), 0, 0, 4.0), V_AS, FINE, tool, WOBJ0)
    assert cell.force > 0 and cell.clearance() == pytest.approx(0.0, abs=1e-9)
    assert cell._probe_of(cell._q_link) == pytest.approx(cell.probe_centre(), abs=1e-8)


def test_without_kinematic_errors_the_model_point_is_the_point():
    rng = np.random.default_rng(3)
    points = np.array([0.0, 800.0, 300.0]) + rng.uniform(-150, 150, size=(6, 3))
    assert truth.model_points(IDEAL, points) == pytest.approx(points, abs=1e-9)
    assert truth.absolute_error(IDEAL, points) == pytest.approx(np.zeros(6), abs=1e-9)


def test_without_kinematic_errors_the_effective_uframe_is_the_actual_one():
    exact = _with_errors(FIXTURE, (0.0,) * 6, (0.0,) * 6)
    assert exact.fixture is not None
    frame = truth.effective_uframe(exact)
    actual = exact.fixture.actual
    assert frame.origin == pytest.approx(actual.pos, abs=1e-8)
    assert frame.rotation == pytest.approx(quat_to_matrix(actual.quat), abs=1e-10)


def test_the_model_point_of_another_tool_point_follows_the_flange():
    """tool_pos: the point of the flange frame whose model position is wanted; without errors
    it lies where the true TCP frame, turned into world, puts the tool offset."""
    orient = truth.start_orientation(IDEAL)
    tcp = pose(IDEAL.probe.true_tcp.pos, IDEAL.probe.true_tcp.quat)
    p = np.array([10.0, 790.0, 320.0])
    offset = np.array([1.0, -2.0, 3.0])
    got = truth.model_point(IDEAL, p, orient, np.array(IDEAL.probe.true_tcp.pos) + offset)
    flange_rot = quat_to_matrix(orient) @ tcp[:3, :3].T
    assert got == pytest.approx(p + flange_rot @ offset, abs=1e-9)


def test_with_errors_the_effective_uframe_maps_cad_onto_the_model_points():
    fixture = FIXTURE.fixture
    assert fixture is not None
    fit = truth.effective_fit(FIXTURE)
    true = truth.fixture_centres(FIXTURE)
    model = truth.model_points(FIXTURE, true)
    oframe = pose(fixture.oframe.pos, fixture.oframe.quat)
    cad = np.array([(oframe @ np.append(s.at, 1.0))[:3] for s in fixture.spheres])
    mapped = truth.effective_uframe(FIXTURE).apply(cad)
    assert np.linalg.norm(mapped - model, axis=1).max() == pytest.approx(fit.max_err, abs=1e-9)
    assert fit.max_err < 0.1  # what a local correction cannot remove: small in the preset
    moved = np.linalg.norm(mapped - true, axis=1)
    assert moved.min() > 0.4  # the model sees the fixture elsewhere than it is
    actual = quat_to_matrix(fixture.actual.quat)
    assert np.degrees(rotation_angle(actual.T @ fit.frame.rotation)) > 1e-3


def test_the_fixture_centres_are_actual_oframe_at_in_the_fixture_order():
    fixture = FIXTURE.fixture
    assert fixture is not None
    frame = pose(fixture.actual.pos, fixture.actual.quat) @ pose(
        fixture.oframe.pos, fixture.oframe.quat
    )
    expected = np.array([(frame @ np.append(s.at, 1.0))[:3] for s in reversed(fixture.spheres)])
    flipped = dataclasses.replace(fixture, spheres=fixture.spheres[::-1])
    assert truth.fixture_centres(dataclasses.replace(FIXTURE, fixture=flipped)) == pytest.approx(
        expected, abs=1e-9
    )
    with pytest.raises(ValueError, match="no \\[fixture\\]"):
        truth.fixture_centres(IDEAL)


def test_the_default_scenario_has_half_a_millimetre_to_a_millimetre_of_absolute_error():
    """Slamani et al. 2012: a non-calibrated IRB 1600, accuracy better than 0.65 mm."""
    errors = truth.absolute_error(FIXTURE, truth.fixture_centres(FIXTURE))
    assert errors.min() >= 0.5 and errors.max() <= 1.0


def test_the_physical_arm_of_a_scenario_without_errors_is_its_model():
    arm = physical_arm(IDEAL)
    assert arm.geo == IRB1600ID and not any(arm.zero)


def test_the_command_prints_the_absolute_error(capsys):
    assert truth.main(["fixture-irb1600id"]) == 0
    out = capsys.readouterr().out
    errors = truth.absolute_error(FIXTURE, truth.fixture_centres(FIXTURE))
    assert f"max {errors.max():.3f}" in out
    for sphere in FIXTURE.spheres:
        assert sphere.name in out


def test_the_command_refuses_a_scenario_without_a_fixture(capsys):
    assert truth.main(["thesis-irb1600id"]) == 1
    assert "has no [fixture]" in capsys.readouterr().err
