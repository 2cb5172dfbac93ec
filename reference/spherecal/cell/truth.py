"""What the simulator knows and a controller cannot: where the controller's model puts the TCP
when the physical arm (with the scenario's kinematic errors) is truly somewhere, and the work
object that the fixture effectively has for that model.

The controller's model is the nominal geometry (``robot.model``); the physical arm adds
``robot.joint_offset_deg`` and ``robot.link_error_mm`` (docs/simulation.md, "Kinematic
errors"). Every function is exact and free of noise; the physical arm reaches a pose with the
solution nearest the scenario's start joints (the thesis's start configuration: tool z down).
Orientations are ABB quaternions in world; ``None`` takes the orientation of the true TCP at
the start joints. Print the absolute error of a scenario's fixture with
``python -m spherecal.cell.truth [SCENARIO]``.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..frames import Fit, Frame, best_fit
from .kinematics import MODELS, Arm
from .scenario import FixtureData, Scenario, fixture_cad_points, load_scenario, physical_arm
from .transforms import Mat, Vec, inv, matrix_to_quat, pose, rotation_angle

DEFAULT_SCENARIO = "fixture-irb1600id"


def _base(scenario: Scenario) -> Mat:
    return pose(scenario.robot.base.pos, scenario.robot.base.quat)


def _true_tcp(scenario: Scenario) -> Mat:
    return pose(scenario.probe.true_tcp.pos, scenario.probe.true_tcp.quat)


def start_orientation(scenario: Scenario) -> Vec:
    """The orientation (world quaternion) of the true TCP at the start joints."""
    flange = physical_arm(scenario).flange(np.array(scenario.robot.start_joints))
    return matrix_to_quat((_base(scenario) @ flange @ _true_tcp(scenario))[:3, :3])


def model_points(
    scenario: Scenario,
    true_points: ArrayLike,
    orient: Sequence[float] | None = None,
    tool_pos: Sequence[float] | None = None,
) -> np.ndarray:
    """Where the controller's model puts the point ``tool_pos`` of the flange frame (default:
    the true TCP's position, ``probe.true_tcp.pos``) when the physical arm holds the true TCP
    at each of ``true_points`` (N x 3 or one point, world, mm) with the true TCP frame in the
    world orientation ``orient``. Same shape as ``true_points``. Without kinematic errors and
    with the default tool it returns the points themselves."""
    pts = np.asarray(true_points, dtype=np.float64)
    arm, model = physical_arm(scenario), Arm(MODELS[scenario.robot.model])
    base, tcp = _base(scenario), _true_tcp(scenario)
    quat = [float(v) for v in (start_orientation(scenario) if orient is None else orient)]
    tool = np.append(np.asarray(scenario.probe.true_tcp.pos if tool_pos is None else tool_pos), 1.0)
    q_start = np.array(scenario.robot.start_joints, dtype=np.float64)
    out = []
    for p in pts.reshape(-1, 3):
        flange = inv(base) @ pose([float(v) for v in p], quat) @ inv(tcp)
        q = arm.nearest(flange, q_start)
        out.append((base @ model.flange(q) @ tool)[:3])
    return np.array(out).reshape(pts.shape)


def model_point(
    scenario: Scenario,
    true_point: Sequence[float],
    orient: Sequence[float] | None = None,
    tool_pos: Sequence[float] | None = None,
) -> Vec:
    """``model_points`` of one point (3,)."""
    return model_points(scenario, np.asarray(true_point, dtype=np.float64), orient, tool_pos)


def absolute_error(
    scenario: Scenario,
    points: ArrayLike,
    orient: Sequence[float] | None = None,
    tool_pos: Sequence[float] | None = None,
) -> np.ndarray:
    """|model point - true point| (mm) per point (N,): the absolute positioning error of the
    arm there (with the default tool the kinematic errors alone)."""
    pts = np.atleast_2d(np.asarray(points, dtype=np.float64))
    return np.asarray(
        np.linalg.norm(model_points(scenario, pts, orient, tool_pos) - pts, axis=1),
        dtype=np.float64,
    )


def _fixture(scenario: Scenario) -> FixtureData:
    if scenario.fixture is None:
        raise ValueError(f"scenario {scenario.name!r} has no [fixture]")
    return scenario.fixture


def fixture_centres(scenario: Scenario) -> np.ndarray:
    """The fixture's true sphere centres in world (N x 3), in the order of fixture.spheres."""
    centres = {s.name: s.centre for s in scenario.spheres}
    return np.array([centres[s.name] for s in _fixture(scenario).spheres], dtype=np.float64)


def effective_fit(
    scenario: Scenario,
    orient: Sequence[float] | None = None,
    tool_pos: Sequence[float] | None = None,
) -> Fit:
    """The Umeyama fit (``spherecal.frames.best_fit``) mapping the fixture's CAD points
    (oframe * at, every fixture sphere, reference and verify) onto the model points of their
    true centres; ``max_err`` / ``mean_err`` are what no rigid frame can absorb (mm)."""
    true = fixture_centres(scenario)
    return best_fit(
        fixture_cad_points(_fixture(scenario)), model_points(scenario, true, orient, tool_pos)
    )


def effective_uframe(
    scenario: Scenario,
    orient: Sequence[float] | None = None,
    tool_pos: Sequence[float] | None = None,
) -> Frame:
    """The truth a corrected uframe is compared with: the rigid frame that puts the fixture's
    CAD points where the controller's model sees the true ones (``effective_fit``). Without
    kinematic errors (and with the default tool) it is ``fixture.actual``. To score a
    correction measured with some tooldata pass its TCP as ``tool_pos`` (e.g. the calibrated
    one): the centres the program measures are the model points of that flange point. The
    orientation of the program's probing serves as ``orient`` (the model's and the true TCP's
    differ by the tiny angle the errors give, and the error field varies slowly with it)."""
    return effective_fit(scenario, orient, tool_pos).frame


def report(scenario: Scenario) -> str:
    """The fixture's displacement from CAD, the absolute error at its spheres and the
    effective uframe, as a table."""
    fixture = _fixture(scenario)
    true = fixture_centres(scenario)
    errors = absolute_error(scenario, true)
    actual, cad = (pose(p.pos, p.quat) for p in (fixture.actual, fixture.uframe))
    lines = [
        f"scenario {scenario.name}: fixture.actual from fixture.uframe "
        f"{np.linalg.norm(actual[:3, 3] - cad[:3, 3]):.3f} mm, "
        f"{math.degrees(rotation_angle(cad[:3, :3].T @ actual[:3, :3])):.3f} deg",
        "  sphere   role      from CAD  absolute error (mm)",
    ]
    spheres = {s.name: s for s in scenario.spheres}
    for sphere, err in zip(fixture.spheres, errors, strict=True):
        cell = spheres[sphere.name]
        moved = np.linalg.norm(np.subtract(cell.centre, cell.nominal_centre))
        lines.append(f"  {sphere.name:<8} {sphere.role:<9} {moved:8.3f}  {err:8.3f}")
    lines.append(f"  absolute error min {errors.min():.3f} max {errors.max():.3f}")
    fit = effective_fit(scenario)
    move = np.linalg.norm(
        fit.frame.apply(fixture_cad_points(_fixture(scenario))) - true, axis=1
    ).max()
    turn = math.degrees(rotation_angle(actual[:3, :3].T @ fit.frame.rotation))
    lines.append(
        f"effective uframe from fixture.actual: {move:.3f} mm at the spheres at most, "
        f"{turn:.4f} deg; rigid residual max {fit.max_err:.4f}, mean {fit.mean_err:.4f} mm"
    )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m spherecal.cell.truth", description=__doc__)
    parser.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, help="preset or file")
    try:
        print(report(load_scenario(parser.parse_args(argv).scenario)))
    except ValueError as exc:  # ScenarioError too: a scenario without a usable fixture
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
