"""rapid/scLocate.mod (scLocateSphere) in the thesis cell with the sphere's nominal place displaced.

The harness teaches Reference at the NOMINAL centre (like ``spherecal.probing.reference_target``)
while the sphere stands at its true centre. Within the stated limit (Reach, less the undetected
depth of a touch) the sphere must be found to about 1 mm, and ProbeSphere taught at the located
centre must then fit it as well as when taught at the truth; beyond it, a missing sphere, an
obstacle and bad arguments must each end in their booked error with soft servo off.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
from spherecal.cell.scenario import ObstacleData, Scenario, load_scenario
from spherecal.cell.transforms import quat_to_matrix
from spherecal.probing import WOBJ0, Prober, library_files, reference_target
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.errors import RapidError
from spherecal.rapid.runtime import Program
from spherecal.rapidlib import rapid_num

ROOT = Path(__file__).resolve().parents[2]
THESIS = load_scenario("thesis-irb1600id")
TRUE = np.array(THESIS.spheres[0].centre)
RC = 15.0
REACH = rapid_num("scLocate.mod", "SC_LOC_REACH")
OUTER = RC + REACH + rapid_num("scProbe.mod", "SC_PRB_OUTERGAP")
TILT = math.radians(45.0)
CLEAR = 5.0  # mm of air the robot must have after a fault (it backs out to the outer point)


def random_directions(n: int, seed: int) -> list[np.ndarray]:
    v = np.random.default_rng(seed).normal(size=(n, 3))
    return list(v / np.linalg.norm(v, axis=1, keepdims=True))


def cell(shift, scen: Scenario = THESIS, seed: int = 1) -> tuple[Prober, list]:
    """The thesis cell with the sphere's nominal centre shift (mm) away from its true one, and
    Reference taught at the nominal centre."""
    sp = scen.spheres[0]
    nominal = tuple(float(v) for v in TRUE + np.asarray(shift, dtype=float))
    scen = dataclasses.replace(scen, spheres=(dataclasses.replace(sp, nominal_centre=nominal),))
    prober = Prober(scen, seed=seed)
    return prober, reference_target(prober.ctrl, prober.tool, nominal, RC)


def locate(prober: Prober, ref, **options):
    return prober.locate(ref, **{"ContactRadius": RC, "Located": ref, **options})


def expect_fault(prober: Prober, ref, name: str, touch: int, **options) -> None:
    with pytest.raises(RapidError) as exc:
        locate(prober, ref, **options)
    assert exc.value.name == name
    assert not exc.value.fatal
    assert prober.ctrl.cell.soft == {}
    assert prober.ctrl.cell.clearance() > CLEAR
    assert prober.ctrl.pendant.lines[-1] == f"Locating {touch} of 5"


def touch_lines(ref) -> list[np.ndarray]:
    """World unit directions from the nominal centre to the five touches' outer points (tool
    frame of Reference: the tool's -z, then four at 45 deg from it, 90 deg apart)."""
    rot = quat_to_matrix(np.array(ref[1]))
    dirs = [np.array([0.0, 0.0, -1.0])]
    for k in range(4):
        phi = math.radians(90.0 * k)
        s = math.sin(TILT)
        dirs.append(np.array([s * math.sin(phi), s * math.cos(phi), -math.cos(TILT)]))
    return [rot @ d for d in dirs]


def expected_fault(ref, shift) -> tuple[str, int, float]:
    """What the geometry predicts for a sphere at nominal - (-shift): per touch line the first
    contact s* (distance from the nominal centre); the first line whose s* lies outside
    rc - Reach .. rc + Reach decides: beyond the outer end ERR_SC_EARLYCONTACT, inside the inner
    end (or no contact) ERR_SC_NOCONTACT. Returns the error, the touch and the margin (mm)."""
    e = -np.asarray(shift, dtype=float)  # the true centre relative to the nominal one
    for i, d in enumerate(touch_lines(ref), start=1):
        a = float(d @ e)
        disc = RC**2 - float(e @ e) + a * a
        if disc < 0:
            return "ERR_SC_NOCONTACT", i, -disc
        s = a + math.sqrt(disc)
        if s > RC + REACH:
            return "ERR_SC_EARLYCONTACT", i, s - RC - REACH
        if s < RC - REACH:
            return "ERR_SC_NOCONTACT", i, RC - REACH - s
    raise AssertionError("within the limit on every line")


# ----------------------------------------------------------------------------- found


#: The stated limit (docs/api.md): Reach less a 1 mm margin for the depth a touch needs to be
#: seen held (0.51 mm in this cell: benchmarks/locate_limit.py).
LIMIT = REACH - 1.0
SHIFTS_5 = [5.0 * d for d in random_directions(4, seed=10)]
SHIFTS_NEAR = [LIMIT * d for d in random_directions(3, seed=11)]


def along_the_lines() -> list[np.ndarray]:
    """LIMIT along and against each touch line: where the geometry puts the limit."""
    _, ref = cell((0.0, 0.0, 0.0))
    return [s * LIMIT * d for d in touch_lines(ref) for s in (1.0, -1.0)]


@pytest.mark.parametrize(
    "shift",
    SHIFTS_5 + SHIFTS_NEAR + along_the_lines(),
    ids=lambda s: "_".join(f"{v:.1f}" for v in s),
)
def test_a_displaced_sphere_is_located(shift):
    """5 mm and the limit in random directions, and the limit along and against each touch line
    (against: the touch reaches deepest; along: the sphere meets the probe earliest): the
    centre within 1 mm of the truth, Located moved by the same offset, soft servo off, the
    robot back at the top outer point."""
    prober, ref = cell(shift)
    out = locate(prober, ref)
    centre = np.array(out["Centre"])
    assert np.linalg.norm(centre - TRUE) < 1.0
    nominal = TRUE + shift
    located = np.array(out["Located"][0])
    assert np.allclose(located - np.array(ref[0]), centre - nominal, atol=1e-3)
    assert np.allclose(out["Located"][1], ref[1], atol=1e-6)
    assert out["Located"][2] == ref[2]
    assert prober.ctrl.cell.soft == {}
    here = np.array(prober.ctrl.cell.robtarget(prober.tool, WOBJ0)[0])
    assert np.linalg.norm(here - (nominal + OUTER * touch_lines(ref)[0])) < 0.5


def fine_error(prober: Prober, ref, mode: str) -> float:
    options = {"ContactRadius": RC, "Settle": THESIS.motion.probe_settle}
    pts = prober.probe(ref, 8, **options, **prober.mode_options(mode))
    rec = prober.fit(pts, list(TRUE))
    return float(np.linalg.norm(np.array(rec[0]) - TRUE))


@pytest.mark.parametrize("mode", ["zero-force", "contact"])
def test_probe_sphere_at_the_located_reference_is_as_accurate_as_at_the_truth(mode):
    """After locating the sphere 5 mm from nominal (four directions, seeds 1..4), ProbeSphere
    taught at the located centre in the two accurate modes (the flow's) fits it on average
    within 0.05 mm of the error it has when taught at the true centre (seeds 1..4), and no run
    worse than 0.25 mm. (The soft mode's error grows with its push depth, so with the
    reference's error too: docs/api.md, scLocateSphere.)"""
    located = []
    for seed, shift in enumerate(SHIFTS_5, start=1):
        prober, ref = cell(shift, seed=seed)
        located.append(fine_error(prober, locate(prober, ref)["Located"], mode))
    at_truth = [fine_error(*cell((0.0, 0.0, 0.0), seed=seed), mode) for seed in range(1, 5)]
    assert max(located) < 0.25
    assert np.mean(located) - np.mean(at_truth) < 0.05


# ----------------------------------------------------------------------------- not found


def test_limit_straight_down_is_no_contact():
    """Reach + 0.5 mm along touch 1 (the sphere below its nominal place): touch 1's search ends
    at rc - Reach without contact."""
    prober, ref = cell((0.0, 0.0, REACH + 0.5))
    expect_fault(prober, ref, "ERR_SC_NOCONTACT", touch=1)


def beyond(n: int, seed: int) -> list[np.ndarray]:
    """Reach + 3 mm sideways in random azimuths where the prediction is no near tie (the
    touch lines do not depend on the shift: Reference keeps the robot's orientation)."""
    _, ref = cell((0.0, 0.0, 0.0))
    shifts = [
        (REACH + 3.0) * np.array([math.cos(a), math.sin(a), 0.0])
        for a in np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, 3 * n)
    ]
    return [s for s in shifts if expected_fault(ref, s)[2] > 0.5][:n]


BEYOND = beyond(8, seed=12)


@pytest.mark.parametrize("shift", BEYOND, ids=lambda s: "_".join(f"{v:.1f}" for v in s))
def test_beyond_the_limit_the_geometry_predicts_the_fault(shift):
    """Reach + 3 mm sideways in random azimuths: the touch and error the line geometry predicts
    (a line that runs past the sphere: ERR_SC_NOCONTACT; one that meets it before rc + Reach:
    ERR_SC_EARLYCONTACT), with soft servo off and the robot clear."""
    prober, ref = cell(shift)
    name, touch, _ = expected_fault(ref, shift)
    expect_fault(prober, ref, name, touch)


def test_no_sphere_is_no_contact():
    prober = Prober(dataclasses.replace(THESIS, spheres=()), seed=1)
    ref = reference_target(prober.ctrl, prober.tool, TRUE, RC)
    expect_fault(prober, ref, "ERR_SC_NOCONTACT", touch=1)


def obstacle_on_line(touch: int, at: float) -> tuple[Prober, list]:
    """The thesis cell (sphere at nominal) with a 1.5 mm ball on touch's line, at mm from the
    nominal centre."""
    _, ref = cell((0.0, 0.0, 0.0))
    c = TRUE + at * touch_lines(ref)[touch - 1]
    ob = ObstacleData("sphere", "chip", centre=tuple(float(v) for v in c), radius=1.5)
    return cell((0.0, 0.0, 0.0), dataclasses.replace(THESIS, obstacles=(ob,)))


# the probe (radius 5) meets a 1.5 mm ball whose centre is at mm from the sphere centre when
# its own centre is at + 6.5 mm away: 22 and 34 lie between rc + Reach and the outer point
@pytest.mark.parametrize("at", [22.0, 34.0])
def test_an_obstacle_before_the_locating_range_is_early_contact(at):
    prober, ref = obstacle_on_line(3, at)
    expect_fault(prober, ref, "ERR_SC_EARLYCONTACT", touch=3)


def test_an_obstacle_inside_the_locating_range_is_refused_by_the_fit():
    """A ball 14 mm from the centre on touch 3 holds the probe at 20.5 mm, 5.5 mm before the
    sphere: the five points do not lie on one sphere of radius rc (SC_LOC_FITTOL):
    ERR_SC_LOCFIT (its own name: nothing held early) after the last touch."""
    prober, ref = obstacle_on_line(3, 14.0)
    expect_fault(prober, ref, "ERR_SC_LOCFIT", touch=5)


def soft_moves(prober: Prober) -> list[tuple[float, float, str]]:
    """Records every MoveL made under soft servo: start, end and the pendant's last line."""
    c = prober.ctrl.cell
    move = c.move_linear
    moves: list[tuple[float, float, str]] = []

    def watch(target, speed, zone, tool, wobj, inpos=None):
        start = prober.ctrl.clock.now
        seconds = move(target, speed, zone, tool, wobj, inpos=inpos)
        if c.soft:
            moves.append((start, start + seconds, prober.ctrl.pendant.lines[-1]))
        return seconds

    c.move_linear = watch
    return moves


def test_operator_abort_during_a_touch_runs_undo():
    """abort_at inside a soft move of touch 3: the call ends, UNDO has switched soft servo off."""
    prober, ref = cell((3.0, 0.0, 0.0))
    moves = soft_moves(prober)
    locate(prober, ref)
    start, end, _ = [m for m in moves if m[2] == "Locating 3 of 5"][3]
    prober, ref = cell((3.0, 0.0, 0.0))
    prober.ctrl.abort_at = 0.5 * (start + end)
    res = prober.prog.call("scLocateSphere", prober.tool, WOBJ0, ref, [0.0] * 3)
    assert res.value is None  # ended by the abort (Program.call returns, outputs unset)
    assert prober.ctrl.cell.soft == {}
    assert prober.ctrl.pendant.lines[-1] == "Locating 3 of 5"
    assert prober.ctrl.clock.now == pytest.approx(0.5 * (start + end))


# ----------------------------------------------------------------------------- arguments


@pytest.mark.parametrize(
    "options",
    [
        {"ContactRadius": 0.0},
        {"Reach": 1.0},  # below one locating step
        {"Reach": RC},  # a line could pass a sphere within Reach
        {"FreeTol": 0.0},
        {"FreeTol": 2.0},  # not below one step: a step could pass the surface unseen
        {"Settle": -1.0},
        {"Softness": -1.0},
        {"Softness": 101.0},
        {"Search": [0, 10, 200, 15]},
        {"Search": [20, 0, 200, 15]},
        {"Travel": [0, 100, 200, 15]},
    ],
)
def test_bad_arguments_before_any_motion(options):
    prober, ref = cell((5.0, 0.0, 0.0))
    c = prober.ctrl.cell
    q0, t0 = c.q_cmd.copy(), prober.ctrl.clock.now
    with pytest.raises(RapidError) as exc:
        locate(prober, ref, **options)
    assert exc.value.name == "ERR_SC_BADARG"
    assert np.array_equal(c.q_cmd, q0) and prober.ctrl.clock.now == t0
    assert prober.ctrl.pendant.lines == [] and c.soft == {}


def test_every_push_is_bounded_by_one_step():
    """Every held locating step was commanded at most SC_LOC_STEP + FreeTol (0.3 mm) / 0.9 (the
    servo's share of a push at softness 100, docs/simulation.md) past the true contact."""
    prober, ref = cell(SHIFTS_5[0])
    c = prober.ctrl.cell
    move = c.move_linear
    depths: list[float] = []

    def watch(target, speed, zone, tool, wobj, inpos=None):
        seconds = move(target, speed, zone, tool, wobj, inpos=inpos)
        if c.soft:
            depths.append(RC - float(np.linalg.norm(np.array(target[0]) - TRUE)))
        return seconds

    c.move_linear = watch
    locate(prober, ref)
    step = rapid_num("scLocate.mod", "SC_LOC_STEP")
    assert max(depths) > 0.3  # the touches pushed
    assert max(depths) <= step + 0.3 / 0.9


# ----------------------------------------------------------------------------- integrator

FIXTURE = Path(__file__).resolve().parent / "locate_integrator.mod"


def run_fixture(shift) -> tuple[VirtualController, Program]:
    """The fixture in the thesis cell with the ball shift (mm) away from its nominal place."""
    sp = THESIS.spheres[0]
    centre = tuple(float(v) for v in TRUE + np.asarray(shift, dtype=float))
    ball = dataclasses.replace(sp, centre=centre, nominal_centre=sp.centre)
    ctrl = VirtualController(scenario=dataclasses.replace(THESIS, spheres=(ball,)), seed=1)
    sources = {str(p): p.read_text(encoding="latin-1") for p in library_files()}
    sources[str(FIXTURE)] = FIXTURE.read_text(encoding="latin-1")
    prog = ctrl.load_sources(sources, strict=True)
    assert prog.run("main") == "end"
    return ctrl, prog


def test_integrator_measures_a_ball_5_mm_off():
    shift = np.array([3.0, -4.0, 0.0])
    ctrl, prog = run_fixture(shift)
    assert prog.get("lastError") == ""
    assert np.linalg.norm(np.array(prog.get("ballCentre")) - TRUE - shift) < 0.25
    assert ctrl.cell.soft == {}


def test_integrator_reports_a_ball_beyond_the_limit():
    ctrl, prog = run_fixture((0.0, 0.0, -(REACH + 0.5)))
    assert prog.get("lastError") == "ERR_SC_NOCONTACT"
    assert ctrl.pendant.lines[-1] == "No ball within 9 mm of nominal"
    assert ctrl.cell.soft == {}


def test_docs_example_is_the_fixture():
    """docs/api.md shows locate_integrator.mod verbatim, so the documented example runs."""
    doc = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    section = doc.split("## scLocateSphere (scLocate.mod)", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```\n(MODULE .*?ENDMODULE\n)```", section, re.S)
    assert blocks and blocks[-1] == FIXTURE.read_text(encoding="latin-1")
