"""The virtual robot cell the RAPID motion instructions drive (MoveL, SearchL, CRobT, SoftAct, ...).

State: the servo reference ``q_cmd`` (joints the controller commands), the reported joints
``q_rep`` (motor encoders), and the physical probe centre. In free space the three agree up to
the physical offset of the approach (repeatability, axis play): the controller reports its
reference, the probe is elsewhere by that offset. In contact under soft servo the arm rests on the
object while the reference lies beyond it; the servo spring and the drive train, in series, share
the push, and the encoders report a point inside the contact surface (``physics``). With stiff
servos a contact is a collision (ERR_COLL_STOP), and the robot stays at the contact point.
The controller's model (IK of targets, every report) is the nominal geometry ``geo``; the probe
and the physics follow the physical arm ``arm``, which has the scenario's kinematic errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..rapid.errors import MotionStop
from ..rapid.types import STOPPOINT
from . import contact as ct
from .errors import CellError
from .kinematics import MODELS, confdata, fk_matrix, ik, ik_nearest, within_limits
from .physics import LEAST_SERVO, Drift, Play, physical_offset, press, servo_stiffness
from .scenario import Scenario, physical_arm
from .transforms import Mat, Vec, inv, matrix_to_quat, pose, quat_to_matrix, rotation_angle

UNUSED = 9e9
"""Value of an unused external axis in robtarget/jointtarget."""

SEARCH_MODES = ("Stop", "SStop", "PStop", "Sup", "")

CONF_SLACK = 90.0
"""ConfL \\On: how far (deg) axis 1, 4 or 6 may end outside the target's quadrant."""


@dataclass
class Signal:
    """A digital signal of the cell: ``kind`` "DI" or "DO", ``value`` 0.0 or 1.0."""

    name: str
    kind: str
    value: float = 0.0
    source: str = "none"


def trapezoid_time(dist: float, v: float, acc: float) -> float:
    """Seconds to cover ``dist`` at top speed ``v`` with accel/decel ``acc`` (rest to rest)."""
    if dist <= 0.0:
        return 0.0
    if dist >= v * v / acc:
        return dist / v + v / acc
    return 2.0 * math.sqrt(dist / acc)


def _frame(part: Any) -> Mat:
    """A RAPID pose ``[[x,y,z],[q1..q4]]`` as a 4x4 transform; a quaternion that is zero (or
    not finite) has no rotation: ERR_ILLQUAT, as the geometry builtins report it."""
    try:
        return pose(part[0], part[1])
    except ValueError:
        raise CellError("ERR_ILLQUAT", f"orient {list(part[1])} has no rotation") from None


def _interp(f0: Mat, f1: Mat, t: float) -> Mat:
    """Pose at fraction t of a linear move: position lerp, orientation slerp."""
    q0, q1 = matrix_to_quat(f0[:3, :3]), matrix_to_quat(f1[:3, :3])
    dot = float(q0 @ q1)
    if dot < 0:
        q1, dot = -q1, -dot
    if dot > 0.9999995:
        q = q0 + t * (q1 - q0)
    else:
        w = math.acos(min(1.0, dot))
        q = (math.sin((1 - t) * w) * q0 + math.sin(t * w) * q1) / math.sin(w)
    out = np.eye(4)
    out[:3, :3] = quat_to_matrix(q)
    out[:3, 3] = f0[:3, 3] + t * (f1[:3, 3] - f0[:3, 3])
    return out


class Cell:
    """The virtual cell of a scenario; ``seed`` fixes its random errors (None: fresh entropy)."""

    def __init__(self, scenario: Scenario, seed: int | None = None) -> None:
        self.scenario = scenario
        self.geo = MODELS[scenario.robot.model]  # the controller's model (nominal)
        self.arm = physical_arm(scenario)  # the physical arm (kinematic errors)
        self.rng = np.random.default_rng(seed)
        self._base = pose(scenario.robot.base.pos, scenario.robot.base.quat)
        self._base_inv = inv(self._base)
        self._tcp_true = pose(scenario.probe.true_tcp.pos, scenario.probe.true_tcp.quat)
        self.rp = scenario.probe.radius
        self.objects = self._build_objects()
        # what does not close the probe's contact circuit: the obstacles without
        # ``conductive`` (spheres, posts, cup and table are conductive)
        self._insulating = {ob.name for ob in scenario.obstacles if not ob.conductive}
        self.signals: dict[str, Signal] = {
            s.name: Signal(s.name, s.kind, s.initial, s.source) for s in scenario.signals
        }
        self.soft: dict[int, float] = {}
        # configuration supervision, ConfL / ConfJ \On (the controller's default)
        self.conf_linear = True
        self.conf_joint = True
        self.time = 0.0
        self.force = 0.0
        self._touch: tuple[str, float] | None = None  # the object held on, its jitter factor
        self.drift = Drift(scenario.noise.drift, scenario.noise.drift_time, self.rng)
        self.play = Play(scenario.noise.play_deg, scenario.noise.play_tau, self.rng)
        q0 = np.array(scenario.robot.start_joints, dtype=np.float64)
        if not within_limits(q0, self.geo):
            raise CellError("ERR_ROBLIMIT", "robot.start_joints are outside the working range")
        self.q_cmd = q0.copy()
        self.q_rep = q0.copy()
        self._q_link = q0.copy()
        self._offset = self._draw_offset(q0)
        self._probe = self._probe_of(q0) + self._offset
        self._refresh_signals()

    # ----- geometry -------------------------------------------------------------------------

    def _build_objects(self) -> list[ct.Obstacle]:
        """Contact objects in world coordinates: spheres, posts, cup, obstacles, table."""
        s = self.scenario
        objs: list[ct.Obstacle] = []
        for sp in s.spheres:
            c = np.array(sp.centre, dtype=np.float64)
            objs.append(ct.Ball(sp.name, c, sp.radius))
            if sp.post_radius > 0 and sp.post_length > 0:
                objs.append(ct.Post(f"{sp.name}.post", c, sp.post_length, sp.post_radius))
        if s.cup is not None:
            c = np.array(s.cup.centre, dtype=np.float64)
            if s.cup.kind == "sphere":
                objs.append(ct.Ball("cup", c, s.cup.radius))
            else:
                alpha = math.radians(s.cup.half_angle_deg)
                objs.append(ct.Cone("cup", c, alpha, s.cup.depth, self.rp))
        for ob in s.obstacles:
            if ob.kind == "sphere":
                objs.append(ct.Ball(ob.name, np.array(ob.centre, dtype=np.float64), ob.radius))
            else:
                objs.append(ct.Box(ob.name, np.array(ob.lower), np.array(ob.upper)))
        if s.table_z is not None:
            objs.append(ct.Table("table", s.table_z))
        return objs

    def _flange_world(self, q: np.ndarray) -> Mat:
        """The flange (world) where the controller's model puts it at joints q."""
        return self._base @ fk_matrix(q, self.geo)

    def _probe_of(self, q: np.ndarray) -> Vec:
        """True probe centre (world) of joints q (the physical arm), without the physical
        offset."""
        return (self._base @ self.arm.flange(q) @ self._tcp_true)[:3, 3]

    def jacobian_at(self, q: np.ndarray, point_world: Vec) -> Mat:
        """World Jacobian (mm/rad) of a point fixed to the flange of the physical arm."""
        p_base = (self._base_inv @ np.append(point_world, 1.0))[:3]
        return self._base[:3, :3] @ self.arm.jacobian(q, p_base)

    def _draw_offset(self, q: np.ndarray) -> Vec:
        noise = self.scenario.noise
        if noise.repeatability <= 0 and not any(noise.play_deg):
            return np.zeros(3)
        state = self.play.at(self.time) if noise.play_tau > 0 else None
        return physical_offset(self.jacobian_at(q, self._probe_of(q)), noise, self.rng, state)

    @staticmethod
    def _wobj_frame(wobj: list) -> Mat:
        return _frame(wobj[3]) @ _frame(wobj[4])

    def _target_flange(self, target: list, tool: list, wobj: list) -> Mat:
        """Flange pose (base frame) putting the nominal TCP on a robtarget."""
        world = self._wobj_frame(wobj) @ _frame(target)
        return self._base_inv @ world @ inv(_frame(tool[1]))

    def _solve(self, flange: Mat, conf: list) -> np.ndarray:
        return ik(flange, list(conf), self.geo, float(self.q_cmd[3]))

    def _nearest(self, flange: Mat) -> np.ndarray:
        """Where a move ends that takes the configuration nearest to where the robot stands
        (supervision off, or the path of a MoveL): the present arm and wrist branch (cfx), axes
        1, 4 and 6 turned to the angle nearest the present one where the range allows."""
        q = self._solve(flange, confdata(self.q_cmd, self.geo))
        for i in (0, 3, 5):
            turned = q.copy()
            turned[i] += 360.0 * round((self.q_cmd[i] - q[i]) / 360.0)
            if within_limits(turned, self.geo):
                q = turned
        return q

    def _linear_end(self, flange: Mat, conf: list) -> np.ndarray:
        """Joints a MoveL ends in: the path is followed continuously, so the solution nearest
        the start. With ConfL \\On, axis 1, 4 or 6 ending more than CONF_SLACK deg outside
        the quadrant the target's confdata gives stops the program (MotionStop, before anything
        moves; docs/rapid-assumptions.md, section z5)."""
        q_end = self._nearest(flange)
        if self.conf_linear:
            for axis, cf in zip((0, 3, 5), conf[:3], strict=True):
                low = 90.0 * math.floor(float(cf) + 0.5)
                outside = max(low - q_end[axis], q_end[axis] - low - 90.0, 0.0)
                if outside > CONF_SLACK:
                    raise MotionStop(
                        "Configuration error",
                        f"ConfL \\On: axis {axis + 1} would end at {q_end[axis]:.1f} deg, "
                        f"{outside:.1f} deg outside the quadrant of the target's confdata "
                        f"{[float(c) for c in conf]}",
                    )
        return q_end

    def confdata_at(self, target: list, tool: list, wobj: list) -> list[int]:
        """The confdata the robot has with the tool on ``target`` after a continuous move from
        where it stands: what jogging there and storing the position (ModPos) records."""
        return confdata(self._nearest(self._target_flange(target, tool, wobj)), self.geo)

    def set_conf(self, linear: bool, on: bool) -> None:
        """ConfL (linear TRUE) or ConfJ: configuration supervision on or off."""
        if linear:
            self.conf_linear = on
        else:
            self.conf_joint = on

    # ----- reporting ------------------------------------------------------------------------

    def _robtarget_of(self, q: np.ndarray, tool: list, wobj: list) -> list:
        tcp = self._flange_world(q) @ _frame(tool[1])
        local = inv(self._wobj_frame(wobj)) @ tcp
        return [
            [float(v) for v in local[:3, 3]],
            [float(v) for v in matrix_to_quat(local[:3, :3])],
            [float(c) for c in confdata(q, self.geo)],
            [UNUSED] * 6,
        ]

    def robtarget(self, tool: list, wobj: list) -> list:
        """CRobT: the TCP position the controller reports now (from the encoders)."""
        return self._robtarget_of(self.q_rep, tool, wobj)

    def jointtarget(self) -> list:
        """CJointT: the reported joint angles."""
        return [[float(v) for v in self.q_rep], [UNUSED] * 6]

    def calc_robtarget(self, joints: list, tool: list, wobj: list) -> list:
        """CalcRobT: exact forward kinematics of a jointtarget, no noise."""
        return self._robtarget_of(np.array(joints[0], dtype=np.float64), tool, wobj)

    def calc_jointtarget(self, target: list, tool: list, wobj: list) -> list:
        """CalcJointT: exact inverse kinematics of a robtarget in its confdata."""
        q = self._solve(self._target_flange(target, tool, wobj), target[2])
        return [[float(v) for v in q], [UNUSED] * 6]

    def probe_centre(self) -> np.ndarray:
        """True (physical) probe centre in world, mm."""
        return self._probe.copy()

    def clearance(self) -> float:
        """mm between the true probe surface and the nearest object (< 0: pressed in)."""
        return ct.clearance(self.objects, self._probe, self.rp)

    # ----- I/O and soft servo ---------------------------------------------------------------

    def _refresh_signals(self) -> None:
        """Contact DIs high while the probe touches a conductive object."""
        touching = None
        for sig in self.signals.values():
            if sig.kind == "DI" and sig.source == "contact":
                if touching is None:
                    wired = [obj for obj in self.objects if obj.name not in self._insulating]
                    touching = ct.clearance(wired, self._probe, self.rp) <= ct.TOUCH
                sig.value = 1.0 if touching else 0.0

    def set_do(self, name: str, value: float) -> None:
        """SetDO: set a digital output; unknown names and inputs are refused."""
        sig = self.signals.get(name)
        if sig is None:
            raise CellError("ERR_NO_ALIASIO_DEF", f"no signal {name!r} in the scenario")
        if sig.kind != "DO":
            raise CellError("ERR_ALIASIO_TYPE", f"{name} is a {sig.kind}, not a DO")
        sig.value = 1.0 if value else 0.0

    def soft_act(self, axis: int, softness: float, ramp: float | None = None) -> None:
        """SoftAct: make one axis soft (0..100 %, 100 softest); ramp affects nothing here."""
        if axis not in range(1, 7):
            raise CellError("ERR_AXIS_PAR", f"axis {axis} is not 1..6")
        self.soft[axis] = min(100.0, max(0.0, float(softness)))

    def soft_deact(self, ramp: float | None = None) -> None:
        """SoftDeact: all axes stiff; a reference left inside an object resyncs to the arm."""
        self.soft.clear()
        if self.force > 0.0:
            self.q_cmd = self._q_link.copy()
            self.q_rep = self._q_link.copy()
            self.force = 0.0

    # ----- motion ---------------------------------------------------------------------------

    def wait(self, seconds: float) -> None:
        """The program waits (WaitTime): the robot stands, slow drifts go on."""
        self._advance(seconds)

    def _advance(self, seconds: float) -> None:
        self.time += seconds
        self.drift.advance(seconds)

    def _linear_time(self, f0: Mat, f1: Mat, speed: list, zone: list) -> float:
        m = self.scenario.motion
        dist = float(np.linalg.norm(f1[:3, 3] - f0[:3, 3]))
        ang = math.degrees(rotation_angle(f0[:3, :3].T @ f1[:3, :3]))
        t = max(
            trapezoid_time(dist, speed[0], m.acceleration),
            trapezoid_time(ang, speed[1], m.orient_acceleration),
        )
        return t + self._zone_time(zone, speed[0], m.acceleration)

    def _zone_time(self, zone: list, v: float, acc: float) -> float:
        """A fine point adds the standstill time; a fly-by zone saves half the braking ramp."""
        if bool(zone[0]):
            return self.scenario.motion.settle_fine
        return -0.5 * v / acc if v > 0 else 0.0

    def _check_stop_point(self, inpos: list | None) -> None:
        """Refuse, before anything moves, a \\Inpos stop point the cell does not model."""
        if inpos is not None and int(inpos[0]) not in (STOPPOINT["inpos"], STOPPOINT["stoptime"]):
            raise CellError("ERR_ARGVALERR", f"stoppointdata type {inpos[0]:g} is not modelled")

    def _arrive(self, q_end: np.ndarray, probe: Vec, offset: Vec) -> None:
        self.q_cmd = q_end
        self.q_rep = q_end.copy()
        self._q_link = q_end.copy()
        self._probe = probe
        self._offset = offset
        self.force = 0.0
        self._touch = None

    def _collide(self, q_contact: np.ndarray, pc: Vec, name: str) -> CellError:
        self._arrive(q_contact, pc, self._offset)
        self._refresh_signals()
        return CellError("ERR_COLL_STOP", f"the probe hit {name} with stiff servos")

    def _press(
        self, q_link: np.ndarray, q_ref: np.ndarray, pc: Vec, push: Vec, held: Mat, name: str
    ) -> None:
        """Rest at ``pc`` with the servo reference ``push`` mm beyond it (soft servo), held by
        the contact in the directions ``held`` (``physics.press``)."""
        comp = self.scenario.compliance
        jac = self.jacobian_at(q_link, pc)
        k_servo = servo_stiffness(comp, self.soft) * self._servo(name)
        pressed = press(jac, push, held, k_servo, comp)
        if pressed.size > comp.max_force:
            raise self._collide(q_link, pc, name)
        self.q_cmd = q_ref
        self._q_link = q_link
        self._probe = pc
        self.force = pressed.size
        self.q_rep = q_ref.copy() if comp.report == "reference" else q_link + pressed.wind

    def _servo(self, name: str) -> float:
        """This press's factor on the servo stiffness: the force jitter times the slow drift.
        It acts on the spring, not on the force, so that the force, the servo lag and the
        wind-up stay consistent. The jitter belongs to a contact (``noise.jitter_per``
        "contact"): drawn when the probe arrives on ``name`` from free air, kept by deeper
        pushes while it stays held; "press" draws it for every press (for a study)."""
        noise = self.scenario.noise
        if self._touch is None or self._touch[0] != name or noise.jitter_per == "press":
            jitter = 1.0 + noise.force_jitter * self.rng.normal() if noise.force_jitter else 1.0
            self._touch = (name, jitter)
        return max(LEAST_SERVO, self._touch[1] * self.drift.factor)

    def _rest_on(self, p_ref: Vec, pc: Vec, obj: ct.Obstacle) -> tuple[Vec, Vec, Mat]:
        """Rest point, servo push (reference - rest) and held directions after touching ``obj``
        at ``pc`` with the reference ``p_ref`` blocked.

        The probe slides on ``obj`` (``contact.rest_point``). If the reference lies deeper in
        another object, or the rest point is blocked by one, the probe stays at ``pc``, held
        along the normal of ``obj`` (the probe would end between two objects; not modelled).
        """
        deepest = min(self.objects, key=lambda o: o.clearance(p_ref, self.rp))
        rest = ct.rest_point(obj, p_ref, pc, self.rp)
        if deepest is not obj or ct.clearance(self.objects, rest, self.rp) < -1e-6:
            return pc, p_ref - pc, obj.normal(pc)[:, None]
        push = p_ref - rest
        over = float(np.linalg.norm(push))
        return rest, push, ct.held(obj, rest, -push / over if over > 0.0 else obj.normal(rest))

    def _soft_rest(
        self, q_end: np.ndarray, p_ref: Vec, offset: Vec, pc: Vec, obj: ct.Obstacle
    ) -> None:
        """Where a soft-servo move to the joints ``q_end`` ends after touching ``obj`` at ``pc``.

        Frictionless model: the servo pulls the probe towards its reference ``p_ref``; if that is
        free the probe slides over the object and arrives; otherwise it rests where sliding
        from the contact stops (``_rest_on``), pushing from there towards the reference.
        """
        if ct.clearance(self.objects, p_ref, self.rp) > 0.0:
            self._arrive(q_end, p_ref, offset)
            return
        rest, push, held = self._rest_on(p_ref, pc, obj)
        # the physical arm's joints with the flange shifted from q_end's by rest - p_ref
        f_rest = self.arm.flange(q_end)
        f_rest[:3, 3] += self._base_inv[:3, :3] @ (rest - p_ref)
        q_link = self.arm.nearest(f_rest, q_end)
        self._offset = offset
        self._press(q_link, q_end, rest, push, held, obj.name)

    def move_linear(
        self,
        target: list,
        speed: list,
        zone: list,
        tool: list,
        wobj: list,
        inpos: list | None = None,
    ) -> float:
        """MoveL: the nominal TCP on a straight line to the target; returns seconds.

        ``inpos``: the stoppointdata of \\Inpos (or None), see ``_inpos_change``.
        """
        self._check_stop_point(inpos)
        f0 = fk_matrix(self.q_cmd, self.geo)
        f1 = self._target_flange(target, tool, wobj)
        q_end = self._linear_end(f1, target[2])
        seconds = self._linear_time(f0, f1, speed, zone)
        offset = self._draw_offset(q_end)
        p0, p1 = self._probe, self._probe_of(q_end) + offset
        hit = ct.first_contact(self.objects, p0, p1, self.rp)
        if hit is None:
            self._arrive(q_end, p1, offset)
        else:
            t, obj = hit
            pc = p0 + t * (p1 - p0)
            if not self.soft:
                self._advance(t * seconds)
                raise self._collide(
                    ik_nearest(_interp(f0, f1, t), self.q_cmd, self.geo), pc, obj.name
                )
            self._soft_rest(q_end, p1, offset, pc, obj)
        seconds += self._inpos_change(zone, speed, inpos)
        self._advance(seconds)
        self._refresh_signals()
        return seconds

    def _inpos_change(self, zone: list, speed: list, inpos: list | None) -> float:
        """Seconds \\Inpos (stoppointdata) adds to a move timed with its zone (0 without).

        The RAPID reference: the stop point data replaces the zone; a stoptime point stands its
        time; an in-position point waits at least inpos.mintime for its criteria and at most
        inpos.maxtime, then the robot goes on. Free of contact the criteria are met after
        ``settle_fine``; a probe held by an object under soft servo (the reference beyond the
        surface) never meets them, so the point waits inpos.maxtime.
        """
        if inpos is None:
            return 0.0
        m = self.scenario.motion
        if int(inpos[0]) == STOPPOINT["stoptime"]:
            stop = float(inpos[3])
        else:
            mintime, maxtime = float(inpos[2][2]), float(inpos[2][3])
            stop = max(mintime, min(maxtime, m.settle_fine if self.force == 0.0 else math.inf))
        return stop - self._zone_time(zone, speed[0], m.acceleration)

    def _joint_time(self, q0: np.ndarray, q1: np.ndarray, speed: list, zone: list) -> float:
        m = self.scenario.motion
        t = max(
            trapezoid_time(abs(float(q1[i] - q0[i])), m.joint_speed[i], m.joint_acceleration)
            for i in range(6)
        )
        p0, p1 = fk_matrix(q0, self.geo)[:3, 3], fk_matrix(q1, self.geo)[:3, 3]
        chord = float(np.linalg.norm(p1 - p0))
        t = max(t, trapezoid_time(chord, speed[0], m.acceleration))
        return t + self._zone_time(zone, speed[0], m.acceleration)

    def _joint_move(
        self, q_end: np.ndarray, speed: list, zone: list, inpos: list | None = None
    ) -> float:
        """Joint-interpolated move with contact checked on a finely sampled probe path.

        Samples are spaced so the probe moves at most ``motion.movej_step`` mm between them
        (bound: largest joint step in rad times the arm's reach plus the TCP distance); each
        chord between samples is checked exactly, as a MoveL segment is.
        """
        self._check_stop_point(inpos)
        q0 = self.q_cmd.copy()
        seconds = self._joint_time(q0, q_end, speed, zone)
        offset = self._draw_offset(q_end)
        reach = self.geo.a1 + self.geo.a2 + math.hypot(self.geo.d4, self.geo.a3) + self.geo.d6
        reach += float(np.linalg.norm(self._tcp_true[:3, 3]))
        dq = math.radians(float(np.max(np.abs(q_end - q0))))
        n = max(1, math.ceil(dq * reach / self.scenario.motion.movej_step))
        prev_p, prev_q = self._probe, q0
        for i in range(1, n + 1):
            s = i / n
            q = q0 + s * (q_end - q0)
            p = self._probe_of(q) + self._offset + s * (offset - self._offset)
            hit = ct.first_contact(self.objects, prev_p, p, self.rp)
            if hit is not None:
                t, obj = hit
                pc = prev_p + t * (p - prev_p)
                if not self.soft:
                    self._advance(s * seconds)
                    raise self._collide(prev_q + t * (q - prev_q), pc, obj.name)
                p_ref = self._probe_of(q_end) + offset
                self._soft_rest(q_end, p_ref, offset, pc, obj)
                break
            prev_p, prev_q = p, q
        else:
            self._arrive(q_end, prev_p, offset)
        seconds += self._inpos_change(zone, speed, inpos)
        self._advance(seconds)
        self._refresh_signals()
        return seconds

    def move_joint(
        self,
        target: list,
        speed: list,
        zone: list,
        tool: list,
        wobj: list,
        inpos: list | None = None,
    ) -> float:
        """MoveJ: joint-interpolated move to a robtarget: its confdata picks the solution (ConfJ
        \\On), or the solution nearest to where the robot stands (ConfJ \\Off)."""
        flange = self._target_flange(target, tool, wobj)
        q_end = self._solve(flange, target[2]) if self.conf_joint else self._nearest(flange)
        return self._joint_move(q_end, speed, zone, inpos)

    def move_abs_joint(
        self,
        target: list,
        speed: list,
        zone: list,
        tool: list,
        wobj: list,
        inpos: list | None = None,
    ) -> float:
        """MoveAbsJ: joint-interpolated move to a jointtarget."""
        q_end = np.array(target[0][:6], dtype=np.float64)
        if not within_limits(q_end, self.geo):
            raise CellError("ERR_ROBLIMIT", f"jointtarget outside the working range: {target[0]}")
        return self._joint_move(q_end, speed, zone, inpos)

    def search_linear(
        self, signal: str, target: list, speed: list, tool: list, wobj: list, mode: str
    ) -> tuple[list, float]:
        """SearchL: MoveL that latches the position at the signal's rising edge.

        The contact DI rises when the true probe touches a conductive object; a signal high
        at the start is ERR_SIGSUPSEARCH with no motion, in every mode. The latched point is
        the reported position ``search_latency`` seconds (plus a normal
        ``search_latency_jitter``, never below 0) after the touch. Then the robot stops:
        \\Stop ``search_stop_time`` x v past the latched point, \\SStop/\\PStop brake with
        ``acceleration``; \\Sup and no switch continue to ToPoint. Stiff servos tolerate
        ``probe.search_compliance`` mm of travel past the contact, more is a collision; soft
        servos rest on the object with the servo pushing. An insulating object on the way is
        met as by MoveL (a collision, or a soft rest and then ERR_WHLSEARCH).
        """
        if mode not in SEARCH_MODES:
            raise CellError("ERR_ARGVALERR", f"unknown search mode {mode!r}")
        sig = self.signals.get(signal)
        if sig is None or sig.kind != "DI":
            raise CellError("ERR_NO_ALIASIO_DEF", f"no digital input {signal!r} in the scenario")
        if sig.value:
            raise CellError("ERR_SIGSUPSEARCH", f"{signal} is already high")
        if sig.source != "contact":
            self.move_linear(target, speed, zone=[True, 0, 0, 0, 0, 0, 0], tool=tool, wobj=wobj)
            raise CellError("ERR_WHLSEARCH", f"no rising edge on {signal}")
        f0 = fk_matrix(self.q_cmd, self.geo)
        f1 = self._target_flange(target, tool, wobj)
        q_end = self._solve(f1, target[2])
        offset = self._draw_offset(q_end)
        p0, p1 = self._probe, self._probe_of(q_end) + offset
        hit = ct.first_contact(self.objects, p0, p1, self.rp)
        if hit is None or hit[1].name in self._insulating:
            seconds = self.move_linear(target, speed, [True, 0, 0, 0, 0, 0, 0], tool, wobj)
            raise CellError("ERR_WHLSEARCH", f"no rising edge on {signal} ({seconds:.2f} s)")
        return self._search_hit(hit, f0, f1, q_end, p0, p1, offset, speed, mode, tool, wobj)

    def _latch_latency(self) -> float:
        """Seconds from the touch to the latch of one SearchL (no draw without jitter, so that
        a cell without it keeps its random sequence)."""
        m = self.scenario.motion
        if m.search_latency_jitter == 0.0:
            return m.search_latency
        return max(0.0, m.search_latency + m.search_latency_jitter * float(self.rng.normal()))

    def _search_hit(
        self,
        hit: tuple[float, ct.Obstacle],
        f0: Mat,
        f1: Mat,
        q_end: np.ndarray,
        p0: Vec,
        p1: Vec,
        offset: Vec,
        speed: list,
        mode: str,
        tool: list,
        wobj: list,
    ) -> tuple[list, float]:
        """Latch, brake and rest after the search contact at fraction t of the path."""
        m = self.scenario.motion
        t, obj = hit
        length = max(float(np.linalg.norm(f1[:3, 3] - f0[:3, 3])), 1e-12)
        v = speed[0]
        pc = p0 + t * (p1 - p0)
        n = obj.normal(pc)
        t_latch = min(1.0, t + v * self._latch_latency() / length)
        q_latch = ik_nearest(_interp(f0, f1, t_latch), self.q_cmd, self.geo)
        found = self._robtarget_of(q_latch, tool, wobj)
        if mode in ("Sup", ""):
            t_stop, brake = 1.0, 0.0
        elif mode == "Stop":
            # v * search_stop_time past the latch, as if decelerating uniformly over it
            brake = 2.0 * m.search_stop_time
            t_stop = min(1.0, t_latch + v * m.search_stop_time / length)
        else:
            brake = v / m.acceleration
            t_stop = min(1.0, t_latch + 0.5 * v * v / m.acceleration / length)
        seconds = trapezoid_time(t * length, v, m.acceleration) + (t_latch - t) * length / v + brake
        q_c = ik_nearest(_interp(f0, f1, t), self.q_cmd, self.geo)
        f_stop = _interp(f0, f1, t_stop)
        q_stop = ik_nearest(f_stop, self.q_cmd, self.geo)
        p_stop = p0 + t_stop * (p1 - p0)
        if self.soft:
            self._soft_rest(q_stop, p_stop, offset, pc, obj)
        elif float((pc - p_stop) @ n) > self.scenario.probe.search_compliance + 1e-9:
            self._advance(seconds)
            raise self._collide(q_c, pc, obj.name)
        else:
            self._offset = offset
            self._arrive(q_stop, pc, offset)
        self._advance(seconds)
        self._refresh_signals()
        return found, seconds
