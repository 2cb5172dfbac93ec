"""Forward and inverse kinematics of an ABB IRB 1600ID-class arm (6 axes, spherical wrist).

Dimensions (mm) of the IRB 1600ID-4/1.5, from the public URDF ``irb_1600id.urdf`` by Peter K. T. Yu
(MIT, 2015; repository mcubelab/rgrasp, ``catkin_ws/src/apc_config/models/IRB1600ID_drake/``):
axis 2 is ``a1 = 150`` in front of axis 1 and ``d1 = 486.5`` above the base; the lower arm is
``a2 = 700``; the axis-4 line is ``a3 = 110`` above axis 3 (at zero); the wrist centre is
``d4 = 640`` in front of axis 3; the flange is ``d6 = 200`` beyond the wrist centre. At all joints
zero the flange is at ``(990, 0, 1296.5)`` with ``tool0`` z along base +x and x along base -z,
i.e. quaternion ``[0.70711, 0, 0.70711, 0]`` (the ABB calibration position). Working ranges
(same URDF, equal to the IRB 1600ID product specification): axis 1 +-180, axis 2 -90..+150,
axis 3 -238..+79, axis 4 +-155, axis 5 -90..+135, axis 6 +-400 degrees.

ABB conventions: axis 1 about base +z (counter-clockwise seen from above); axes 2, 3 and 5 about
the (rotated) +y, positive tilting the arm forward/down; axes 4 and 6 about the forearm / flange
axis. Axis 3 is measured relative to the lower arm (ABB serial-link robots: the forearm angle in
space is ``j2 + j3``; there is no FANUC-style 2/3 coupling), which is how py-opw-kinematics
(CEAD-group) models ABB arms (its IRB 1660ID model uses sign corrections +1 and no coupling).

Configuration ``confdata [cf1, cf4, cf6, cfx]``: cf1/cf4/cf6 are the quadrant numbers
``floor(angle / 90 deg)`` of axes 1/4/6 (negative below zero). For 6-axis robots cfx encodes the
three singularities (RAPID reference, data type confdata; table reproduced in
CEAD-group/py-opw-kinematics ``AXIS_CONFIGURATION.md``): bit 2 = wrist centre behind axis 1,
bit 1 = wrist centre behind the lower arm (the elbow past stretched), bit 0 = axis 5 negative;
``cfx = 4 * shoulder + 2 * elbow + wrist``, 0..7.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import CellError
from .transforms import Mat, Vec, matrix_to_quat, rot_axis

_RY90 = rot_axis(1, math.pi / 2)
_SING_EPS = 1e-9


@dataclass(frozen=True)
class ArmGeometry:
    """Link dimensions (mm) and working ranges (deg) of an ortho-parallel arm with offset a3."""

    d1: float
    a1: float
    a2: float
    a3: float
    d4: float
    d6: float
    lower: tuple[float, ...]
    upper: tuple[float, ...]


IRB1600ID = ArmGeometry(
    d1=486.5,
    a1=150.0,
    a2=700.0,
    a3=110.0,
    d4=640.0,
    d6=200.0,
    lower=(-180.0, -90.0, -238.0, -155.0, -90.0, -400.0),
    upper=(180.0, 150.0, 79.0, 155.0, 135.0, 400.0),
)

MODELS: dict[str, ArmGeometry] = {"IRB1600ID-4/1.5": IRB1600ID, "IRB1600ID": IRB1600ID}


@dataclass(frozen=True)
class Frames:
    """Joint axes (unit vectors) and points on them, in the base frame, plus the flange pose."""

    axes: Mat  # (6, 3)
    points: Mat  # (6, 3)
    flange: Mat  # 4x4


def _chain(geo: ArmGeometry, q_deg: np.ndarray) -> Frames:
    """All joint axes and the flange pose for joint angles in degrees."""
    j = np.radians(q_deg)
    r1 = rot_axis(2, j[0])
    r2 = r1 @ rot_axis(1, j[1])
    r3 = r1 @ rot_axis(1, j[1] + j[2])
    r4 = r3 @ rot_axis(0, j[3])
    r5 = r4 @ rot_axis(1, j[4])
    r6 = r5 @ rot_axis(0, j[5])
    p2 = r1 @ np.array([geo.a1, 0.0, geo.d1])
    p3 = p2 + r2 @ np.array([0.0, 0.0, geo.a2])
    wc = p3 + r3 @ np.array([geo.d4, 0.0, geo.a3])
    flange = np.eye(4)
    flange[:3, :3] = r6 @ _RY90
    flange[:3, 3] = wc + geo.d6 * r5[:, 0]
    axes = np.array([[0.0, 0.0, 1.0], r1[:, 1], r1[:, 1], r3[:, 0], r4[:, 1], r5[:, 0]])
    points = np.array([np.zeros(3), p2, p3, wc, wc, wc])
    return Frames(axes, points, flange)


def fk_matrix(q_deg: np.ndarray | list[float], geo: ArmGeometry = IRB1600ID) -> Mat:
    """Flange (tool0) pose in the base frame as a 4x4 matrix, joints in degrees."""
    return _chain(geo, np.asarray(q_deg, dtype=np.float64)).flange


def fk(q_deg: np.ndarray | list[float], geo: ArmGeometry = IRB1600ID) -> tuple[Vec, Vec]:
    """Flange position (mm) and ABB quaternion ``[q1..q4]`` in the base frame."""
    t = fk_matrix(q_deg, geo)
    return t[:3, 3].copy(), matrix_to_quat(t[:3, :3])


def jacobian(q_deg: np.ndarray, point: Vec, geo: ArmGeometry = IRB1600ID) -> Mat:
    """Translational Jacobian (3, 6) of a point fixed to the flange, in mm per radian.

    Column i is ``axis_i x (point - point_on_axis_i)``; ``point`` is in the base frame.
    """
    fr = _chain(geo, np.asarray(q_deg, dtype=np.float64))
    return np.cross(fr.axes, point - fr.points).T


def quadrant(angle_deg: float) -> int:
    """ABB quadrant number of an axis angle: 0 for 0..90, 1 for 90..180, -1 for -90..0."""
    return math.floor(angle_deg / 90.0 + 1e-12)


def cfx_of(q_deg: np.ndarray, geo: ArmGeometry = IRB1600ID) -> int:
    """ABB cfx (0..7) of a joint vector: shoulder, elbow and wrist bits as the RAPID manual."""
    fr = _chain(geo, np.asarray(q_deg, dtype=np.float64))
    wc = fr.points[3]
    j1 = math.radians(q_deg[0])
    shoulder = wc[0] * math.cos(j1) + wc[1] * math.sin(j1) < 0.0
    j3 = math.radians(q_deg[2])
    elbow = geo.d4 * math.cos(j3) + geo.a3 * math.sin(j3) < 0.0
    wrist = q_deg[4] < 0.0
    return 4 * int(shoulder) + 2 * int(elbow) + int(wrist)


def confdata(q_deg: np.ndarray, geo: ArmGeometry = IRB1600ID) -> list[int]:
    """``[cf1, cf4, cf6, cfx]`` of a joint vector."""
    return [quadrant(q_deg[0]), quadrant(q_deg[3]), quadrant(q_deg[5]), cfx_of(q_deg, geo)]


def _wrap(a: float) -> float:
    """Angle in radians wrapped to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


def _arm(geo: ArmGeometry, wc: Vec, shoulder: int, elbow_sign: int) -> tuple[float, float, float]:
    """Axes 1-3 (rad) placing the wrist centre; raises ERR_OUTSIDE_REACH when too far/near."""
    j1 = math.atan2(wc[1], wc[0]) if math.hypot(wc[0], wc[1]) > _SING_EPS else 0.0
    if shoulder:
        j1 = _wrap(j1 + math.pi)
    r = wc[0] * math.cos(j1) + wc[1] * math.sin(j1) - geo.a1
    s = wc[2] - geo.d1
    length = math.hypot(geo.d4, geo.a3)
    k = (r * r + s * s - geo.a2 * geo.a2 - length * length) / (2.0 * geo.a2 * length)
    if abs(k) > 1.0 + 1e-12:
        raise CellError("ERR_OUTSIDE_REACH", "the wrist centre is out of the arm's reach")
    phi = math.atan2(geo.d4, geo.a3)
    j3 = _wrap(elbow_sign * math.acos(max(-1.0, min(1.0, k))) - phi)
    vx = geo.d4 * math.cos(j3) + geo.a3 * math.sin(j3)
    vz = geo.a2 - geo.d4 * math.sin(j3) + geo.a3 * math.cos(j3)
    j2 = _wrap(math.atan2(r, s) - math.atan2(vx, vz))
    return j1, j2, j3


def _wrist(rw: Mat, negative: bool, j4_hint: float) -> tuple[float, float, float]:
    """Axes 4-6 (rad) of ``Rx(j4) Ry(j5) Rx(j6) = rw``; j4 = hint at the wrist singularity."""
    c5 = rw[0, 0]
    j5 = math.atan2(math.hypot(rw[1, 0], rw[2, 0]), c5)  # atan2: exact near j5 = 0
    if math.sin(j5) < 1e-12:
        j4 = j4_hint
        j6 = math.atan2(rw[2, 1], rw[1, 1]) - j4 if c5 > 0 else math.atan2(rw[2, 1], -rw[1, 1]) + j4
        return j4, (0.0 if c5 > 0 else math.pi), _wrap(j6)
    if not negative:
        return math.atan2(rw[1, 0], -rw[2, 0]), j5, math.atan2(rw[0, 1], rw[0, 2])
    return math.atan2(-rw[1, 0], rw[2, 0]), -j5, math.atan2(-rw[0, 1], -rw[0, 2])


def ik_branches(
    flange: Mat, geo: ArmGeometry = IRB1600ID, j4_hint: float = 0.0
) -> list[np.ndarray]:
    """All closed-form solutions (deg, axes 1/4/6 in -180..180) of a flange pose; may be empty."""
    rot = flange[:3, :3]
    wc = flange[:3, 3] - geo.d6 * rot[:, 2]
    rw_target = rot @ _RY90.T
    out: list[np.ndarray] = []
    for shoulder in (0, 1):
        for elbow_sign in (1, -1):
            try:
                j1, j2, j3 = _arm(geo, wc, shoulder, elbow_sign)
            except CellError:
                continue
            r03 = rot_axis(2, j1) @ rot_axis(1, j2 + j3)
            rw = r03.T @ rw_target
            for negative in (False, True):
                w = _wrist(rw, negative, math.radians(j4_hint))
                out.append(np.degrees([j1, j2, j3, *w]))
    return out


def _turn(angle: float, cf: int, lo: float, hi: float) -> float:
    """The angle plus whole turns, inside lo..hi, whose quadrant is (nearest to) cf."""
    cands = [angle + 360.0 * k for k in range(-2, 3) if lo - 1e-9 <= angle + 360.0 * k <= hi + 1e-9]
    if not cands:
        return angle
    return min(cands, key=lambda a: (abs(quadrant(a) - cf), abs(a)))


def within_limits(q: np.ndarray, geo: ArmGeometry = IRB1600ID, tol: float = 1e-7) -> bool:
    """True when every axis is inside its working range."""
    return all(geo.lower[i] - tol <= q[i] <= geo.upper[i] + tol for i in range(6))


def ik(
    flange: Mat, conf: list[int] | list[float], geo: ArmGeometry = IRB1600ID, j4_hint: float = 0.0
) -> np.ndarray:
    """Joint angles (deg) reaching a flange pose in the configuration ``[cf1, cf4, cf6, cfx]``.

    cfx picks the branch (shoulder, elbow, wrist); cf1/cf4/cf6 pick the whole turns of axes 1/4/6
    (the candidate inside the working range whose quadrant equals, or is nearest to, the one
    asked). Raises ``ERR_OUTSIDE_REACH`` when no branch reaches the pose and ``ERR_ROBLIMIT``
    when the requested branch is outside the working range.
    """
    cf1, cf4, cf6, cfx = (math.floor(float(c) + 0.5) for c in conf)
    branches = ik_branches(flange, geo, j4_hint)
    if not branches:
        raise CellError("ERR_OUTSIDE_REACH", "the position is outside the reach of the robot")
    best: np.ndarray | None = None
    for q in branches:
        q = q.copy()
        q[0] = _turn(q[0], cf1, geo.lower[0], geo.upper[0])
        q[2] = _turn(q[2], quadrant(q[2]), geo.lower[2], geo.upper[2])
        q[3] = _turn(q[3], cf4, geo.lower[3], geo.upper[3])
        q[5] = _turn(q[5], cf6, geo.lower[5], geo.upper[5])
        if cfx_of(q, geo) == cfx % 8:
            best = q
            if within_limits(q, geo):
                return q
    if best is None:
        raise CellError("ERR_OUTSIDE_REACH", f"no solution with cfx {cfx} reaches the position")
    raise CellError("ERR_ROBLIMIT", f"joint limit exceeded: {np.round(best, 3).tolist()}")


def ik_nearest(flange: Mat, q_ref: np.ndarray, geo: ArmGeometry = IRB1600ID) -> np.ndarray:
    """The solution closest to ``q_ref`` (for tracking a Cartesian path), turns adjusted."""
    best: np.ndarray | None = None
    best_d = math.inf
    for q in ik_branches(flange, geo, float(q_ref[3])):
        for i in (0, 2, 3, 5):
            q[i] += 360.0 * round((q_ref[i] - q[i]) / 360.0)
        d = float(np.max(np.abs(q - q_ref)))
        if d < best_d:
            best, best_d = q, d
    if best is None:
        raise CellError("ERR_OUTSIDE_REACH", "the path leaves the reach of the robot")
    return best


LINKS = ("d1", "a1", "a2", "a3", "d4", "d6")
"""The link dimensions a link error list (scenario key ``robot.link_error_mm``) gives, in order."""


@dataclass(frozen=True)
class Arm:
    """An arm whose joints stand at the controller's joint angles plus ``zero`` (deg), with
    the link dimensions of ``geo``: the physical arm of a cell with kinematic errors (the
    controller's model is ``Arm(geo)`` of the nominal geometry). Joint arguments and results
    are always the controller's (reported) angles."""

    geo: ArmGeometry
    zero: tuple[float, ...] = (0.0,) * 6

    @classmethod
    def with_errors(
        cls, geo: ArmGeometry, joint_offset_deg: Sequence[float], link_error_mm: Sequence[float]
    ) -> Arm:
        """The arm ``geo`` with the true-minus-nominal errors: joint zeros and LINKS (mm)."""
        changes = {n: getattr(geo, n) + float(e) for n, e in zip(LINKS, link_error_mm, strict=True)}
        return cls(dataclasses.replace(geo, **changes), tuple(float(v) for v in joint_offset_deg))

    def _physical(self, q_deg: np.ndarray | Sequence[float]) -> np.ndarray:
        return np.asarray(q_deg, dtype=np.float64) + np.array(self.zero)

    def flange(self, q_deg: np.ndarray | Sequence[float]) -> Mat:
        """Flange pose (base frame, 4x4) at the controller's joints ``q_deg``."""
        return fk_matrix(self._physical(q_deg), self.geo)

    def jacobian(self, q_deg: np.ndarray, point: Vec) -> Mat:
        """Translational Jacobian (3, 6, mm/rad) of a flange-fixed point (base frame)."""
        return jacobian(self._physical(q_deg), point, self.geo)

    def nearest(self, flange: Mat, q_ref: np.ndarray) -> np.ndarray:
        """The controller's joints closest to ``q_ref`` that put this arm's flange on
        ``flange`` (closed form: the errors keep the arm ortho-parallel with a spherical
        wrist)."""
        zero = np.array(self.zero)
        return ik_nearest(flange, np.asarray(q_ref, dtype=np.float64) + zero, self.geo) - zero
