"""rapid/TcpCalib.mod in the virtual cell: the cup calibration, the sphere variant, their faults.

The calibrations start from the scenario's CAD tool (``cad_tooldata``, about 4.4 mm from the
true TCP in the thesis preset) and must recover ``probe.true_tcp``. Start (cup) and Reference
(sphere) are "taught" as an operator does it: the true ball is put where it belongs (Height
above the seat, on top of the sphere) and the robot's report for the CAD tool is read. Every
fault must end in its booked error with soft servo off and the tooldata unchanged.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from spherecal.cell.scenario import NoiseData, Scenario, cad_tooldata, load_scenario
from spherecal.cell.transforms import quat_to_matrix
from spherecal.probing import WOBJ0
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.errors import RapidError
from spherecal.rapid.values import copy_value

from ..conftest import api_example

ROOT = Path(__file__).resolve().parents[2]
LIBRARY = [
    ROOT / "rapid" / f for f in ("LinAlgQR.mod", "SphereFit.mod", "scProbe.mod", "TcpCalib.mod")
]
IDEAL = load_scenario("ideal")
THESIS = load_scenario("thesis-irb1600id")
HEIGHT = 20.0  # scTcpCalibCup's default \Height
EMPTY = [[0.0] * 3, [0.0] * 3, 0.0, 0.0, 0.0, [0.0] * 3, 0.0, 0.0]
# a caller's earlier result: a failed calibration must leave it as it is
EARLIER = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], 0.5, 0.75, 2.0, [0.25] * 3, 2.5, 7.0]
TRAVEL = [100.0, 100.0, 200.0, 15.0]
FINE = [True] + [0.0] * 6
OPTIONS = (
    "Tilt",
    "Azimuths",
    "Spins",
    "Height",
    "Push",
    "SeatTol",
    "Passes",
    "Settle",
    "Softness",
    "Relax",
    "FreeTol",
)
SPHERE_OPTIONS = (
    "Passes",
    "Settle",
    "Tilt",
    "Cap",
    "Standoff",
    "Push",
    "Touches",
    "Softness",
    "Azimuths",
    "Spins",
)

HARNESS = """MODULE TcpHarness
    PERS tooldata tCad := {tool};
    VAR sctcpres res;

    PROC Calib(robtarget start, num n \\num Tilt \\num Azimuths \\num Spins \\num Height
        \\num Push \\num SeatTol \\num Passes \\num Settle \\num Softness \\num Relax
        \\num FreeTol)
        scTcpCalibCup tCad, start, n, res \\Tilt?Tilt \\Azimuths?Azimuths \\Spins?Spins
            \\Height?Height \\Push?Push \\SeatTol?SeatTol \\Passes?Passes \\Settle?Settle
            \\Softness?Softness \\Relax?Relax \\FreeTol?FreeTol;
    ENDPROC

    PROC CalibSphere(robtarget ref, num n, num rc \\num Passes \\num Settle \\num Tilt
        \\num Cap \\num Standoff \\num Push \\num Touches \\num Softness \\num Azimuths
        \\num Spins)
        scTcpCalibSphere tCad, ref, n, res \\ContactRadius:=rc \\Passes?Passes \\Settle?Settle
            \\Tilt?Tilt \\Cap?Cap \\Standoff?Standoff \\Push?Push \\Touches?Touches
            \\Softness?Softness \\Azimuths?Azimuths \\Spins?Spins;
    ENDPROC
ENDMODULE
"""


def rapid_text(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(rapid_text(v) for v in value) + "]"
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    return f"{float(value):.9g}"


def tool_text(tool: list) -> str:
    """A tooldata value as RAPID text, in lines under 100 characters."""
    return f"[TRUE, {rapid_text(tool[1])},\n        {rapid_text(tool[2])}]"


def above(point, height: float) -> np.ndarray:
    """point raised by height along world z."""
    return np.asarray(point, dtype=float) + np.array([0.0, 0.0, height])


def quiet(scen: Scenario) -> Scenario:
    return dataclasses.replace(scen, noise=NoiseData())


class Cell:
    """A controller with the library and the harness loaded, the CAD tool in PERS tCad."""

    def __init__(self, scen: Scenario, seed: int = 1, cad: list | None = None) -> None:
        self.scen = scen
        self.ctrl = VirtualController(scenario=scen, seed=seed)
        self.cad = cad_tooldata(scen) if cad is None else cad
        sources = {str(p): p.read_text(encoding="latin-1") for p in LIBRARY}
        sources["harness.mod"] = HARNESS.format(tool=tool_text(self.cad))
        self.prog = self.ctrl.load_sources(sources, strict=True)
        self.tool0 = copy_value(self.prog.get("tCad"))
        self.true_tool = copy_value(self.cad)
        self.true_tool[1][0] = list(scen.probe.true_tcp.pos)

    def teach(self, ball: np.ndarray, lift: float = 0.0) -> list:
        """The CAD tool's robtarget with the true ball at ``ball``, tool z straight down (the
        present heading): what jogging the real ball there and ModPos give. The robot is
        left ``lift`` mm above it (the sphere's top is a contact point, not a place to stop
        at with stiff servos)."""
        here = self.ctrl.cell.robtarget(self.true_tool, WOBJ0)
        axes = quat_to_matrix(np.array(here[1]))
        assert axes[2, 2] < -0.5, "the start pose points the tool down"
        yaw = np.arctan2(axes[1, 0], axes[0, 0])
        c, s = np.cos(yaw / 2), np.sin(yaw / 2)
        down = [0.0, c, s, 0.0]  # Rz(yaw) Rx(180): tool z = world -z
        target = [above(ball, lift).tolist(), down, here[2], here[3]]
        target[2] = [float(c) for c in self.ctrl.cell.confdata_at(target, self.true_tool, WOBJ0)]
        self.ctrl.cell.move_linear(target, TRAVEL, FINE, self.true_tool, WOBJ0)
        taught = self.ctrl.cell.robtarget(self.cad, WOBJ0)
        taught[0] = (np.array(taught[0]) - [0.0, 0.0, lift]).tolist()
        return taught

    def start(self, height: float = HEIGHT, shift=(0.0, 0.0, 0.0)) -> list:
        seat = np.array(self.scen.cup.centre) + np.asarray(shift, dtype=float)
        return self.teach(above(seat, height))

    def calib(self, start: list, n: int = 12, **options) -> list:
        self.prog.call("Calib", start, n, **{k: options.get(k) for k in OPTIONS})
        return self.prog.get("res")

    def calib_sphere(self, ref: list, n: int = 12, rc: float | None = None, **options) -> list:
        """scTcpCalibSphere about the scenario's first sphere (rc: its contact radius)."""
        if rc is None:
            rc = self.scen.probe.radius + self.scen.spheres[0].radius
        self.prog.call("CalibSphere", ref, n, rc, **{k: options.get(k) for k in SPHERE_OPTIONS})
        return self.prog.get("res")

    def expect_fault(self, start: list, name: str, n: int = 12, **options) -> RapidError:
        """The calibration fails with ``name``: soft servo off, tool and Result unchanged."""
        self.prog.set("res", EARLIER)
        with pytest.raises(RapidError) as exc:
            self.calib(start, n, **options)
        assert exc.value.name == name
        assert self.ctrl.cell.soft == {}
        assert self.prog.get("tCad") == self.tool0
        assert self.prog.get("res") == EARLIER
        assert self.ctrl.cell.conf_linear  # ConfL \\On again
        return exc.value


def error_to_truth(scen: Scenario, res: list) -> float:
    return float(np.linalg.norm(np.array(res[0]) - scen.probe.true_tcp.pos))


def record_moves(cell: Cell) -> list[tuple[list, float, list | None, bool]]:
    """Wrap the cell's move_linear: (target, speed, inpos, soft) of every MoveL, in order."""
    moves: list[tuple[list, float, list | None, bool]] = []
    move = cell.ctrl.cell.move_linear

    def watch(target, speed, zone, tool, wobj, inpos=None):
        moves.append((copy_value(target), speed[0], inpos, bool(cell.ctrl.cell.soft)))
        return move(target, speed, zone, tool, wobj, inpos=inpos)

    cell.ctrl.cell.move_linear = watch
    return moves


def push_targets(moves: list[tuple[list, float, list | None, bool]]) -> list[list]:
    """The push of every seat: the first soft move after a stiff one (relaxations follow)."""
    return [
        target
        for (target, speed, _, soft), (_, _, _, before) in zip(moves[1:], moves, strict=False)
        if soft and not before and speed == 10
    ]


def fail_on(cell: Cell, which, nth: int, name: str = "ERR_ROBLIMIT") -> list:
    """Wrap move_linear: the nth MoveL for which ``which(speed, soft)`` holds raises ``name``
    (a pose the robot cannot reach); returns (speed, soft) of every MoveL commanded."""
    calls: list[tuple[float, bool]] = []
    move = cell.ctrl.cell.move_linear

    def fail(target, speed, zone, tool, wobj, inpos=None):
        calls.append((speed[0], bool(cell.ctrl.cell.soft)))
        if which(*calls[-1]) and sum(which(*c) for c in calls) == nth:
            raise RapidError(name, "injected: the pose is outside the working range")
        return move(target, speed, zone, tool, wobj, inpos=inpos)

    cell.ctrl.cell.move_linear = fail
    return calls


# ----------------------------------------------------------------------------- cup


def test_cup_recovers_the_true_tcp_without_noise():
    """The ideal cell (rigid, no noise) started from the thesis's CAD tool, 4.4 mm off: the
    TCP and the seat within 1E-3 mm (``-s`` prints it: about 2E-5 mm, float32)."""
    cell = Cell(IDEAL, cad=cad_tooldata(THESIS))
    assert np.linalg.norm(np.array(cell.cad[1][0]) - IDEAL.probe.true_tcp.pos) > 4.0
    res = cell.calib(cell.start())
    print(f"\nideal cell: {error_to_truth(cell.scen, res):.1e} mm from the true TCP")
    assert error_to_truth(cell.scen, res) < 1e-3
    assert np.allclose(res[1], cell.scen.cup.centre, atol=1e-3)
    assert res[3] < 1e-3 and res[7] == 12
    assert cell.ctrl.cell.soft == {} and cell.prog.get("tCad") == cell.tool0
    assert cell.ctrl.pendant.lines[-1] == "TCP pose 12 of 12"


def calibrate(method: str, scen: Scenario, seed: int, **options) -> list:
    """One calibration (cup or sphere) from the CAD tool; the sctcpres record."""
    cell = Cell(scen, seed=seed)
    settle = THESIS.motion.probe_settle
    if method == "cup":
        res = cell.calib(cell.start(), Settle=settle, **options)
    else:
        res = cell.calib_sphere(sphere_reference(cell), Settle=settle)
    assert cell.ctrl.cell.soft == {} and cell.prog.get("tCad") == cell.tool0
    assert cell.ctrl.cell.conf_linear and cell.ctrl.event_log == []
    return res


@pytest.mark.parametrize(
    "method, mean_limit, max_limit, quiet_limit",
    [("cup", 0.15, 0.22, 0.14), ("sphere", 0.08, 0.15, 0.05)],
)
def test_thesis_cell_over_ten_seeds(method, mean_limit, max_limit, quiet_limit):
    """The thesis preset with its noise, compliance and CAD tool (4.4 mm off), 12 poses of
    the default pattern, seeds 0..9; ``pytest -s`` prints the figures docs/api.md quotes
    (measured since issue 9's series springs: cup |error| mean 0.083 mm, largest 0.134, noise
    off 0.071; sphere 0.064, 0.130, 0.014; 2 sd with ddof 1). The limits are regression limits
    (the values before issue 9 with about 40 % room), not the issue's goal (0.1 mm to the
    true TCP): docs/accuracy.md compares the methods against it. What is left without noise
    is the drive trains' backlash and wind-up under the contact force (rigid drive trains
    give 2E-5 mm)."""
    true = np.array(THESIS.probe.true_tcp.pos)
    errors = np.array([np.array(calibrate(method, THESIS, s)[0]) - true for s in range(10)])
    quiet_error = error_to_truth(THESIS, calibrate(method, quiet(THESIS), 0))
    norms = np.linalg.norm(errors, axis=1)
    print(
        f"\n{method}: mean error {np.round(errors.mean(0), 3)}, "
        f"2 sd {np.round(2 * errors.std(0, ddof=1), 3)}, |error| mean {norms.mean():.3f} "
        f"max {norms.max():.3f}, noise off {quiet_error:.3f} mm"
    )
    assert norms.mean() < mean_limit and norms.max() < max_limit and quiet_error < quiet_limit


def test_the_default_relax_is_the_closest_to_the_true_tcp():
    """Why \\Relax defaults to 0: over the ten seeds of the test above, moving the reference
    to the reported seat (1 or 2 times) takes the cup method further from the true TCP in this
    cell (the wind-up falls with the force, the backlash does not, and the two partly cancel
    at the full push). ``pytest -s`` prints the figures docs/api.md quotes."""
    true = np.array(THESIS.probe.true_tcp.pos)
    mean_error = {}
    for relax in (0, 1, 2):
        recs = [calibrate("cup", THESIS, s, Relax=relax) for s in range(10)]
        norms = np.linalg.norm([np.array(r[0]) - true for r in recs], axis=1)
        mean_error[relax] = norms.mean()
        print(f"\nRelax {relax}: |error| mean {norms.mean():.3f} max {norms.max():.3f} mm")
    assert min(mean_error, key=mean_error.__getitem__) == 0
    assert calibrate("cup", THESIS, 0) == calibrate("cup", THESIS, 0, Relax=0)  # the default


def test_a_stiffer_servo_winds_the_drive_trains_up():
    """Why Softness 100 is the default (without relaxation, Relax 0): at Softness 40 the seat
    force winds the thesis cell's drive trains up so far that the reported seat lies more
    than SeatTol (3 mm) below the true one (ERR_SC_NOSEAT); with SeatTol opened the TCP comes
    out far off (noise off). How far: with servo and drive train in series a drive train takes
    x / (1 + x) of a push, x = (servo scale) * r, r = servo / drive stiffness; Softness 40
    scales the servo by 0.6, Softness 100 by softness_floor. The error (noise off, all of it
    wind-up) grows at least by the smallest ratio of those shares over the compliant axes (8.3
    at the fit's bound r = 5; measured 14). The former absolute 1 mm went with the series
    model: the drive trains now take less of a push, not all of it."""
    cell = Cell(quiet(THESIS))
    cell.expect_fault(cell.start(), "ERR_SC_NOSEAT", Softness=40.0, Relax=0.0)
    cell = Cell(quiet(THESIS))
    res = cell.calib(cell.start(), Softness=40.0, SeatTol=20.0, Relax=0.0)
    cell = Cell(quiet(THESIS))
    default = error_to_truth(THESIS, cell.calib(cell.start()))
    print(f"\nSoftness 40, Relax 0: {error_to_truth(THESIS, res):.3f} mm from the true TCP")
    comp = THESIS.compliance
    drive = np.array(comp.joint_stiffness)
    r = np.array(comp.servo_stiffness)[drive > 0] / drive[drive > 0]
    soft40, soft100 = 0.6 * r, comp.softness_floor * r
    growth = float(np.min(soft40 / (1.0 + soft40) / (soft100 / (1.0 + soft100))))
    assert error_to_truth(THESIS, res) > growth * default


def test_cup_result_record_in_the_thesis_cell():
    res = calibrate("cup", THESIS, 1)
    assert np.allclose(res[1], THESIS.cup.centre, atol=0.5)
    assert 0 < res[2] <= res[3] < 0.3 and 1 <= res[4] <= 12 and res[7] == 12
    assert all(0 < s < 0.1 for s in res[5]) and res[6] == pytest.approx(2.0868, rel=1e-6)


@pytest.mark.parametrize(
    "n, options, tilt, gains",
    [
        (12, {}, 25.0, [0.30, 0.30, 0.68]),
        (12, {"Spins": 1}, 25.0, [0.95, 0.95, 0.68]),
        (12, {"Tilt": 40.0}, 40.0, [0.30, 0.30, 0.45]),
        (4, {}, 25.0, [1.65, 1.65, 1.18]),
        (6, {}, 25.0, [0.61, 0.58, 1.04]),
    ],
)
def test_default_pattern_gains(n, options, tilt, gains):
    """The seated flange orientations of the last pass are the documented pattern: every
    tool z tilted by Tilt from Start's, 4 azimuths x 3 spins, azimuths first; the TCP's 1-sigma
    per mm of residual scatter along the tool x, y, z is the documented one (docs/api.md): the
    spins fix x and y, the tilt z; fewer poses than Azimuths * Spins use the first spins only,
    and fix x/y less well (``-s`` prints the gains)."""
    cell = Cell(IDEAL, cad=cad_tooldata(THESIS))
    start = cell.start()
    moves = record_moves(cell)
    cell.calib(start, n, **options)
    pushes = push_targets(moves)
    assert len(pushes) == 4 + n
    tool_rot = quat_to_matrix(np.array(cell.cad[1][1]))
    z0 = quat_to_matrix(np.array(start[1]))[:, 2]
    rots = np.array([quat_to_matrix(np.array(t[1])) @ tool_rot.T for t in pushes[4:]])
    tilts = [np.degrees(np.arccos(np.clip((r @ tool_rot)[:, 2] @ z0, -1, 1))) for r in rots]
    assert np.allclose(tilts, tilt, atol=1e-3)
    a = np.concatenate((rots, np.broadcast_to(-np.eye(3), (n, 3, 3))), axis=2).reshape(3 * n, 6)
    cov = np.linalg.inv(a.T @ a)[:3, :3]
    found = np.sqrt(np.diag(tool_rot.T @ cov @ tool_rot))
    print(f"\n{n} poses {options}: gains {np.round(found, 2)}")
    assert np.allclose(found, gains, atol=0.005)


def test_no_cup_is_no_contact():
    cell = Cell(dataclasses.replace(THESIS, cup=None))
    start = cell.teach(above(THESIS.cup.centre, HEIGHT))
    cell.expect_fault(start, "ERR_SC_NOCONTACT")
    assert cell.ctrl.pendant.lines[-1] == "TCP pose 1 of 4"
    # backed out to the hover pose, 20 mm above the (missing) seat
    assert cell.ctrl.cell.probe_centre()[2] > THESIS.cup.centre[2] + 19.0


def test_start_too_high_is_no_contact():
    """Start taught 40 mm above the seat, called with Height 20: the push ends 17 mm above
    the seat, in the air."""
    cell = Cell(THESIS)
    cell.expect_fault(cell.start(height=40.0), "ERR_SC_NOCONTACT")


def test_start_outside_the_hole_is_no_seat():
    """Start 25 mm beside the hole (its rim has an 17 mm radius): the ball lands on the cup
    block's top face, 15 mm above where the seat should be."""
    cell = Cell(THESIS)
    start = cell.start(height=25.0, shift=(25.0, 0.0, 0.0))
    cell.expect_fault(start, "ERR_SC_NOSEAT", Height=25.0)
    assert cell.ctrl.cell.clearance() > 5.0  # backed out


@pytest.mark.parametrize("scen, seed", [(IDEAL, 1), (THESIS, 1), (THESIS, 2)])
def test_poses_about_one_axis_are_rank_deficient(scen, seed):
    """One pass of two opposite tilts (Azimuths 2, Spins 1): all about one axis. In the ideal
    cell the set is singular (LinAlgQR's rank test); in the thesis cell the compliance turns the
    reported flange a little differently in every pose, which leaves it merely ill-conditioned
    (a TCP tens of mm off with small residuals): SC_TCP_MAXGAIN refuses it."""
    cell = Cell(scen, seed=seed, cad=cad_tooldata(THESIS))
    err = cell.expect_fault(cell.start(), "ERR_SC_RANKDEF", n=6, Azimuths=2, Spins=1, Passes=1)
    assert not err.fatal
    assert cell.ctrl.cell.clearance() > 5.0


@pytest.mark.parametrize(
    "n, options, name",
    [
        (2, {}, "ERR_SC_FEWPOSES"),
        (34, {}, "ERR_SC_BADARG"),
        (12.5, {}, "ERR_SC_BADARG"),
        (12, {"Tilt": 0.0}, "ERR_SC_BADARG"),
        (12, {"Tilt": 41.0}, "ERR_SC_BADARG"),
        (12, {"Azimuths": 2.5}, "ERR_SC_BADARG"),
        (12, {"Spins": 0.0}, "ERR_SC_BADARG"),
        (12, {"Passes": 4.0}, "ERR_SC_BADARG"),
        (12, {"Height": 0.0}, "ERR_SC_BADARG"),
        (12, {"Push": 5.5}, "ERR_SC_BADARG"),
        (12, {"SeatTol": 0.2}, "ERR_SC_BADARG"),
        (12, {"FreeTol": 3.0}, "ERR_SC_BADARG"),  # not below Push (3)
        (12, {"Softness": 101.0}, "ERR_SC_BADARG"),
        (12, {"Settle": -0.1}, "ERR_SC_BADARG"),
        (12, {"Azimuths": 0.0}, "ERR_SC_BADARG"),
        (12, {"Relax": 6.0}, "ERR_SC_BADARG"),
        (12, {"Relax": 0.5}, "ERR_SC_BADARG"),
    ],
)
def test_bad_arguments_before_any_motion(n, options, name):
    cell = Cell(IDEAL)
    start = cell.start()
    q0, t0 = cell.ctrl.cell.q_cmd.copy(), cell.ctrl.clock.now
    cell.expect_fault(start, name, n=n, **options)
    assert np.array_equal(cell.ctrl.cell.q_cmd, q0) and cell.ctrl.clock.now == t0
    assert cell.ctrl.pendant.lines == []


def test_a_tilt_out_of_reach_is_passed_on():
    """A cup at the edge of the reach (1300 mm out along y): Start is reachable, the third
    (tilted) hover pose is not: ERR_OUTSIDE_REACH from the stiff move, soft servo off, the
    tool unchanged."""
    cup = dataclasses.replace(THESIS.cup, centre=(250.0, 1300.0, 250.0))
    cell = Cell(dataclasses.replace(THESIS, cup=cup))
    err = cell.expect_fault(cell.start(), "ERR_OUTSIDE_REACH")
    assert not err.fatal and cell.ctrl.pendant.lines[-1] == "TCP pose 3 of 4"


def test_unreachable_hover_pose_is_passed_on_stiff():
    """The third hover move (stiff, v50) cannot be reached: the motion error reaches the
    caller, nothing moved after it, soft servo off."""
    cell = Cell(THESIS)
    start = cell.start()
    calls = fail_on(cell, lambda speed, soft: speed == 50 and not soft, nth=3)
    cell.expect_fault(start, "ERR_ROBLIMIT")
    assert calls[-1] == (50, False)
    assert cell.ctrl.pendant.lines[-1] == "TCP pose 3 of 4"


def test_a_fault_in_the_second_pass_leaves_result_unchanged():
    """The sixth stiff move (the second pose of pass 2) fails: pass 1's coarse fit must not
    reach the caller's Result (expect_fault checks it)."""
    cell = Cell(THESIS)
    start = cell.start()
    fail_on(cell, lambda speed, soft: speed == 50 and not soft, nth=6)
    cell.expect_fault(start, "ERR_ROBLIMIT")
    assert cell.ctrl.pendant.lines[-1] == "TCP pose 2 of 12"


def test_unreachable_push_backs_out_first():
    """A motion error during the second push (soft): the handler backs out to the hover pose
    (soft, v50), then stiffens and passes the error on."""
    cell = Cell(THESIS)
    start = cell.start()
    calls = fail_on(cell, lambda speed, soft: speed == 10 and soft, nth=2)
    cell.expect_fault(start, "ERR_ROBLIMIT")
    assert calls[-2:] == [(10, True), (50, True)]
    assert cell.ctrl.cell.clearance() > 5.0


def test_every_soft_move_is_a_bounded_stop_point():
    """Pushes and the relaxation after them wait at most 0.1 s for inpos50, back-outs at most
    1 s; stiff moves are plain fine points; soft servo is on only for the push, the relaxation
    and the back-out. The relaxation goes to the reported position: within the overtravel
    (Push plus the ball's offset) of the push's end."""
    cell = Cell(THESIS)
    start = cell.start()
    moves = record_moves(cell)
    cell.calib(start, Relax=1)
    soft = [(speed, inpos) for _, speed, inpos, on in moves if on]
    assert [speed for speed, _ in soft] == [10, 10, 50] * 16
    pairs = zip(moves[1:], moves, strict=False)
    relax = [t for (t, _, _, on), (_, _, _, was) in pairs if on and was][::2]
    pushes = push_targets(moves)
    assert all(
        0 < np.linalg.norm(np.subtract(r[0], p[0])) < 8 for r, p in zip(relax, pushes, strict=True)
    )
    for speed, inpos in soft:
        assert inpos is not None and inpos[2][:3] == [50.0, 50.0, 0.0]
        assert inpos[2][3] == pytest.approx(0.1 if speed == 10 else 1.0)
    assert all(inpos is None for _, _, inpos, on in moves if not on)
    assert moves[-1][0][0] == pytest.approx(start[0]) and not moves[-1][3]  # back to Start


def test_operator_abort_during_a_push_runs_undo():
    cell = Cell(THESIS)
    start = cell.start()
    probe = Cell(THESIS)
    times: list[float] = []
    move = probe.ctrl.cell.move_linear

    def watch(target, speed, zone, tool, wobj, inpos=None):
        t0 = probe.ctrl.clock.now
        seconds = move(target, speed, zone, tool, wobj, inpos=inpos)
        if speed[0] == 10:
            times.append(t0 + 0.5 * seconds)
        return seconds

    probe.ctrl.cell.move_linear = watch
    probe.calib(probe.start())
    cell.ctrl.abort_at = times[1]  # the second push (Relax 0: no relaxation moves)
    cell.prog.call("Calib", start, 12, **dict.fromkeys(OPTIONS))
    assert cell.ctrl.cell.soft == {} and cell.prog.get("tCad") == cell.tool0
    assert cell.ctrl.pendant.lines[-1] == "TCP pose 2 of 4"


# ----------------------------------------------------------------------------- sphere


def sphere_reference(cell: Cell, rc: float | None = None) -> list:
    """Reference taught with the true ball on top of where the program believes the first
    sphere is (its nominal centre; rc: its contact radius)."""
    if rc is None:
        rc = cell.scen.probe.radius + cell.scen.spheres[0].radius
    centre = np.array(cell.scen.spheres[0].nominal_centre)
    return cell.teach(above(centre, rc), lift=5.0)


def test_sphere_variant_recovers_the_true_tcp_without_noise():
    cell = Cell(IDEAL, cad=cad_tooldata(THESIS))
    res = cell.calib_sphere(sphere_reference(cell))
    assert error_to_truth(cell.scen, res) < 1e-3
    assert np.allclose(res[1], IDEAL.spheres[0].centre, atol=1e-3)
    assert cell.ctrl.cell.soft == {} and cell.prog.get("tCad") == cell.tool0


# ----------------------------------------------------------------------------- integrator

FIXTURE = Path(__file__).resolve().parent / "tcp_integrator.mod"


def approx_cad():
    return pytest.approx(cad_tooldata(THESIS)[1][0], abs=1e-4)


def run_fixture(scen: Scenario, answers=(), text: str | None = None):
    ctrl = VirtualController(scenario=scen, seed=1, answers=answers)
    sources = {str(p): p.read_text(encoding="latin-1") for p in LIBRARY}
    sources[str(FIXTURE)] = FIXTURE.read_text(encoding="latin-1") if text is None else text
    prog = ctrl.load_sources(sources, strict=True)
    return ctrl, prog, prog.run("main")


def test_integrator_calibrates_and_applies_on_ok():
    old = cad_tooldata(THESIS)
    ctrl, prog, how = run_fixture(THESIS, ["resOK"])
    assert how == "end" and prog.get("lastError") == ""
    tool = prog.get("tProbe")
    assert np.linalg.norm(np.array(tool[1][0]) - THESIS.probe.true_tcp.pos) < 0.2
    assert tool[1][1] == pytest.approx(old[1][1], abs=1e-6)
    assert prog.get("tProbeOld")[1][0] == approx_cad()
    assert ctrl.pendant.lines[-1] == "Program continues"
    assert ctrl.cell.soft == {}


def test_integrator_cancel_keeps_the_tool():
    ctrl, prog, how = run_fixture(THESIS, ["resCancel"])
    assert how == "end" and prog.get("lastError") == "ERR_SC_REJECTED"
    assert prog.get("tProbe")[1][0] == approx_cad()
    assert ctrl.pendant.lines[-2:] == ["TCP not changed", "Program continues"]


def test_integrator_without_cup_goes_on():
    ctrl, prog, how = run_fixture(dataclasses.replace(THESIS, cup=None), ["resOK"])
    assert how == "end" and prog.get("lastError") == "ERR_SC_NOCONTACT/NOSEAT"
    assert prog.get("tProbe")[1][0] == approx_cad()
    assert ctrl.pendant.prompts == [] and ctrl.cell.soft == {}


def test_integrator_residual_limit():
    text = FIXTURE.read_text(encoding="latin-1").replace("tcpMaxErr := 0.3", "tcpMaxErr := 0.01")
    ctrl, prog, how = run_fixture(THESIS, ["resOK"], text)
    assert how == "end" and prog.get("lastError") == "ERR_SC_TCPRESID"
    assert prog.get("tProbe")[1][0] == approx_cad() and ctrl.pendant.prompts == []


def test_docs_example_is_the_fixture():
    """docs/api.md shows tcp_integrator.mod verbatim, so the documented example runs."""
    assert api_example("TcpCalib (TcpCalib.mod)") == FIXTURE.read_text(encoding="latin-1")


# ----------------------------------------------------------------------------- sphere faults


def test_sphere_variant_without_sphere_is_no_contact():
    cell = Cell(dataclasses.replace(THESIS, spheres=()))
    rc = THESIS.probe.radius + THESIS.spheres[0].radius
    ref = cell.teach(above(THESIS.spheres[0].nominal_centre, rc), lift=5.0)
    with pytest.raises(RapidError) as exc:
        cell.calib_sphere(ref, rc=rc)
    assert exc.value.name == "ERR_SC_NOCONTACT" and not exc.value.fatal
    assert cell.ctrl.cell.soft == {} and cell.prog.get("tCad") == cell.tool0


def sphere_fault(cell: Cell, name: str, n: int = 12, still: bool = False, **options) -> RapidError:
    """scTcpCalibSphere fails with ``name``: soft servo off, tool and Result unchanged, ConfL
    \\On again; ``still``: and before any motion or pendant message (a refused argument)."""
    ref = sphere_reference(cell)
    q0 = cell.ctrl.cell.q_cmd.copy()
    cell.prog.set("res", EARLIER)
    with pytest.raises(RapidError) as exc:
        cell.calib_sphere(ref, n, **options)
    assert exc.value.name == name
    assert cell.ctrl.cell.soft == {} and cell.prog.get("tCad") == cell.tool0
    assert cell.prog.get("res") == EARLIER and cell.ctrl.cell.conf_linear
    if still:
        assert np.array_equal(cell.ctrl.cell.q_cmd, q0) and cell.ctrl.pendant.lines == []
    return exc.value


@pytest.mark.parametrize("n, name", [(2, "ERR_SC_FEWPOSES"), (34, "ERR_SC_BADARG")])
def test_sphere_variant_bad_counts_before_any_motion(n, name):
    sphere_fault(Cell(IDEAL), name, n, still=True)


@pytest.mark.parametrize(
    "options",
    [
        {"Cap": 0.0},
        {"Cap": 130.0},  # + Tilt 25 = 155 > SC_PRB_MAXCAP (150)
        {"Cap": 111.0, "Tilt": 40.0},
        {"Standoff": 25.0},  # not inside the outer gap
        {"Standoff": 0.3},  # not above SC_PRB_FREETOL (0.3)
        {"Push": 5.5},
        {"Touches": 3.0},
        {"Touches": 8.5},
    ],
)
def test_sphere_variant_bad_arguments_before_any_motion(options):
    sphere_fault(Cell(IDEAL), "ERR_SC_BADARG", still=True, **options)


def test_sphere_variant_ends_at_the_top_outer_point_stiff_with_confl_on():
    """The robot ends SC_PRB_OUTERGAP (25 mm) out from Reference along its approach axis, in
    Reference's orientation; every move between orientations is stiff."""
    cell = Cell(IDEAL, cad=cad_tooldata(THESIS))
    ref = sphere_reference(cell)
    moves = record_moves(cell)
    cell.calib_sphere(ref)
    end = cell.ctrl.cell.robtarget(cell.cad, WOBJ0)
    assert np.allclose(end[0], above(ref[0], 25.0), atol=1e-3)
    assert np.allclose(np.abs(end[1]), np.abs(ref[1]), atol=1e-5)
    assert cell.ctrl.cell.conf_linear and not moves[-1][3]


def test_sphere_variant_motion_error_is_passed_on():
    """The 20th stiff move fails: the error reaches the caller with soft servo off."""
    cell = Cell(THESIS)
    fail_on(cell, lambda speed, soft: not soft, nth=20)
    err = sphere_fault(cell, "ERR_ROBLIMIT")
    assert not err.fatal


def test_sphere_variant_abort_runs_undo():
    """The operator stops during the sphere variant: UNDO leaves soft servo off, ConfL On."""
    cell = Cell(THESIS)
    ref = sphere_reference(cell)
    cell.ctrl.abort_at = cell.ctrl.clock.now + 20.0
    cell.calib_sphere(ref)
    assert cell.ctrl.cell.soft == {} and cell.ctrl.cell.conf_linear
    assert cell.prog.get("tCad") == cell.tool0


@pytest.mark.parametrize("scen", [IDEAL, THESIS])
def test_sphere_variant_about_one_axis_is_rank_deficient(scen):
    """Azimuths 2, Spins 1, one pass: two opposite tilts, all about one axis."""
    cell = Cell(scen, cad=cad_tooldata(THESIS))
    sphere_fault(cell, "ERR_SC_RANKDEF", n=6, Passes=1.0, Azimuths=2.0, Spins=1.0)
