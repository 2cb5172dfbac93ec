"""The default scenario fixture-irb1600id: the thesis cell with kinematic errors and a displaced
fixture whose every sphere ProbeSphere reaches (reference taught at the true centre)."""

import dataclasses
import math

import numpy as np
import pytest
from spherecal.cell import Cell, load_scenario, truth
from spherecal.cell.kinematics import confdata, fk_matrix, ik_nearest, within_limits
from spherecal.cell.transforms import inv, pose, quat_to_matrix, rotation_angle
from spherecal.probing import MODES, Prober

FIXTURE = load_scenario("fixture-irb1600id")
THESIS = load_scenario("thesis-irb1600id")
PROBE_RING = 25.0  # SC_PRB_OUTERGAP: ProbeSphere's stiff travel at ContactRadius + 25 mm
LOCATE_RING = 35.0  # scLocateSphere's: ContactRadius + Reach (10) + the gap (25)
CAP_DEG = 120.0  # beyond ProbeSphere's default cap of 110 deg from the top


def test_the_default_scenario_is_the_thesis_cell_with_a_fixture():
    for part in ("probe", "noise", "compliance", "motion", "cup", "signals", "table_z"):
        assert getattr(FIXTURE, part) == getattr(THESIS, part), part
    assert dataclasses.replace(
        FIXTURE.robot, joint_offset_deg=(0.0,) * 6, link_error_mm=(0.0,) * 6
    ) == (THESIS.robot)
    assert any(FIXTURE.robot.joint_offset_deg) and any(FIXTURE.robot.link_error_mm)
    fixture = FIXTURE.fixture
    assert fixture is not None
    roles = [s.role for s in fixture.spheres]
    assert roles.count("reference") == 4 and roles.count("verify") == 1
    assert [s.name for s in FIXTURE.spheres] == [s.name for s in fixture.spheres]


def test_the_fixture_is_displaced_by_a_few_mm_and_a_fraction_of_a_degree():
    fixture = FIXTURE.fixture
    assert fixture is not None
    shift = np.linalg.norm(np.subtract(fixture.actual.pos, fixture.uframe.pos))
    turn = rotation_angle(
        quat_to_matrix(fixture.uframe.quat).T @ quat_to_matrix(fixture.actual.quat)
    )
    assert 3.0 <= shift <= 4.0 and 0.2 <= math.degrees(turn) <= 0.5
    moved = [np.linalg.norm(np.subtract(s.centre, s.nominal_centre)) for s in FIXTURE.spheres]
    assert min(moved) >= 2.0 and max(moved) <= 4.5  # within the 5 mm a locating touch finds


def test_the_reference_spheres_spread_over_a_volume():
    refs = np.array(
        [
            s.centre
            for s, f in zip(FIXTURE.spheres, FIXTURE.fixture.spheres, strict=True)
            if f.role == "reference"
        ]
    )
    gaps = np.linalg.norm(refs[:, None] - refs[None], axis=2)[np.triu_indices(4, 1)]
    assert gaps.min() >= 150.0 and gaps.max() <= 350.0
    centred = refs - refs.mean(axis=0)
    assert np.linalg.svd(centred, compute_uv=False)[2] > 10.0  # not coplanar


def _shell(centre: np.ndarray, radius: float, tool_rot: np.ndarray) -> np.ndarray:
    """Probe positions ``radius`` from ``centre`` over the cap, directions in the tool frame
    (as ProbeSphere's At: theta from the tool's -z)."""
    out = []
    for theta in np.radians(np.arange(0.0, CAP_DEG + 1.0, 10.0)):
        for phi in np.radians(np.arange(0.0, 360.0, 15.0)):
            d = [math.sin(theta) * math.sin(phi), math.sin(theta) * math.cos(phi), -math.cos(theta)]
            out.append(centre + tool_rot @ (radius * np.array(d)))
    return np.array(out)


@pytest.mark.parametrize("ring", [PROBE_RING, LOCATE_RING])
def test_every_travel_ring_is_clear_and_reachable_from_the_start_configuration(ring):
    """With the tool z down as at the start joints: every point of the stiff travel shell
    around each sphere keeps 10 mm from every other object (spheres, posts, cup, table) and
    from its own post, and the arm reaches it near the start configuration, inside its
    working range and in the start's arm and wrist branch (cfx)."""
    cell = Cell(FIXTURE, seed=0)
    q0 = np.array(FIXTURE.robot.start_joints)
    tool = pose(FIXTURE.probe.nominal_tcp.pos, FIXTURE.probe.nominal_tcp.quat)
    rot = (fk_matrix(q0) @ tool)[:3, :3]
    assert rot[:, 2] == pytest.approx([0, 0, -1], abs=0.02)  # tool z down
    rp, rc = FIXTURE.probe.radius, FIXTURE.probe.radius + 10.0
    assert cell.clearance() > 50.0  # the start is in free air
    for sphere in FIXTURE.spheres:
        assert sphere.radius == 10.0
        others = [o for o in cell.objects if o.name != sphere.name]
        for p in _shell(np.array(sphere.centre), rc + ring, rot):
            assert min(o.clearance(p, rp) for o in others) > 10.0, (sphere.name, p)
            target = np.eye(4)
            target[:3, :3], target[:3, 3] = rot, p
            q = ik_nearest(target @ inv(tool), q0)
            assert within_limits(q) and confdata(q)[3] == confdata(q0)[3], (sphere.name, q)


@pytest.mark.parametrize("mode", list(MODES))
def test_every_sphere_is_probed_when_taught_at_its_true_centre(mode):
    """The reference taught where the probe is truly above each centre (the model point of
    the true centre, as jogging there would store it): ProbeSphere touches every sphere,
    the verification sphere too, and the fitted centre lies at the model point, not at the
    true centre (the kinematic errors are in the loop)."""
    tool = FIXTURE.probe.nominal_tcp.pos
    taught = tuple(
        dataclasses.replace(
            s,
            nominal_centre=tuple(
                float(v) for v in truth.model_point(FIXTURE, s.centre, None, tool)
            ),
        )
        for s in FIXTURE.spheres
    )
    prober = Prober(dataclasses.replace(FIXTURE, spheres=taught), seed=1)
    options = prober.mode_options(mode)
    for i, sphere in enumerate(taught):
        result = prober.probe_sphere(i, 8, Settle=FIXTURE.motion.probe_settle, **options)
        to_model = np.linalg.norm(np.subtract(result.fitted_centre, sphere.nominal_centre))
        assert to_model < 0.8, sphere.name  # the probing bias of the mode (docs/probing.md)
        assert result.error_mm > to_model + 0.3, sphere.name
