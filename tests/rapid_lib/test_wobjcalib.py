"""rapid/WobjCalib.mod in the interpreter: scWobjCorrect against spherecal.wobjcal, the other
reading of DefAccFrame, every refusal, and scWobjApply's pendant acceptance.

scWobjCorrect computes in num (float32); the parity test bounds its difference from the float64
reference by what float32 rounding of points at robot coordinates allows (for the bounds that
the residuals carry: the rounding of each residual against their size). Every refusal must
leave the caller's Result as it was.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from spherecal import wobjcal
from spherecal.frames import Frame
from spherecal.rapid.builtins.registry import BUILTINS
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.errors import RapidError
from spherecal.wobjcal import frame_pose, pose_frame, rotation_deg

from ..conftest import api_example

ROOT = Path(__file__).resolve().parents[2]
LIBRARY = [ROOT / "rapid" / f for f in ("LinAlgQR.mod", "WobjCalib.mod")]
WOBJCALIB = LIBRARY[1]
UFRAME = Frame(Rotation.from_euler("z", 30, degrees=True).as_matrix(), np.array([900.0, -300, 400]))
OFRAME = Frame(Rotation.from_euler("x", 5, degrees=True).as_matrix(), np.array([20.0, 10, 5]))
# the fixture's CAD centres in the object frame: a square-ish layout at varied heights
CAD = np.array([[0.0, 0, 0], [220, 10, 30], [200, 240, -20], [-10, 230, 60]])
# the true fixture: 3.5 mm and 0.35 deg off its CAD uframe
DISPLACE = Frame(
    Rotation.from_rotvec(np.radians(0.35) * np.array([0.36, -0.48, 0.8])).as_matrix(),
    np.array([2.0, -2.5, 1.2]),
)
SIGMA = [[0.01, 0.012, 0.015]] * 4
# float32 spacing at robot coordinates (below 2000 mm): what rounding may move a residual by
ULP = float(np.spacing(np.float32(2000.0)))
# a caller's earlier result (values exact in num): a refusal must leave it as it is
EARLIER = [
    [[1.0, 2.0, 3.0], [1.0, 0.0, 0.0, 0.0]],
    [[4.0, 5.0, 6.0], [1.0, 0.0, 0.0, 0.0]],
    [0.5, 0.25, 0.125],
    7.0,
    8.0,
    0.375,
    0.1875,
    2.0,
    0.046875,
    0.0078125,
    4.0,
    True,
    True,
]

HARNESS = """MODULE WobjHarness
    PERS wobjdata wFix := {wobj};
    PERS wobjdata wBackup := [FALSE, TRUE, "", [[0, 0, 0], [1, 0, 0, 0]],
        [[0, 0, 0], [1, 0, 0, 0]]];
    VAR scwobjres res;
    VAR scwobjres diag;

    PROC Correct(pos nominal{{*}}, pos measured{{*}}, num n \\pos Sigma{{*}} \\pos CommonSigma
        \\switch OFrame \\num MaxErr \\num MeanErr \\num MatchTol \\num MinSpread)
        scWobjCorrect wFix, nominal, measured, n, res \\Sigma?Sigma \\CommonSigma?CommonSigma
            \\OFrame?OFrame \\MaxErr?MaxErr \\MeanErr?MeanErr \\MatchTol?MatchTol
            \\MinSpread?MinSpread;
    ENDPROC

    PROC CheckNominal(pos nominal{{*}}, num n \\num MinSpread)
        scWobjCheckNominal nominal, n \\MinSpread?MinSpread;
    ENDPROC

    PROC Apply()
        scWobjApply res, wFix, wBackup;
    ENDPROC

    PROC CorrectDiag(pos nominal{{*}}, pos measured{{*}}, num n \\num MaxErr)
        scWobjCorrect wFix, nominal, measured, n, res \\MaxErr?MaxErr \\Diagnosis:=diag;
    ENDPROC
ENDMODULE
"""


def wobj_text(uframe: Frame, oframe: Frame, robhold: bool = False) -> str:
    def pose(f: Frame) -> str:
        t, q = frame_pose(f)
        return f"[[{', '.join(f'{v:.9g}' for v in t)}], [{', '.join(f'{v:.9g}' for v in q)}]]"

    return f'[{"TRUE" if robhold else "FALSE"}, TRUE, "",\n        {pose(uframe)},\n        ' + (
        f"{pose(oframe)}]"
    )


def harness(answers=(), uframe: Frame = UFRAME, oframe: Frame = OFRAME, robhold: bool = False):
    ctrl = VirtualController(answers=answers)
    sources = {str(p): p.read_text(encoding="latin-1") for p in LIBRARY}
    sources["harness.mod"] = HARNESS.format(wobj=wobj_text(uframe, oframe, robhold))
    prog = ctrl.load_sources(sources, strict=True)
    prog.set("res", EARLIER)
    return ctrl, prog


def measured_of(
    displace: Frame = DISPLACE, noise: float = 0.0, seed: int = 1, cad: np.ndarray = CAD
) -> np.ndarray:
    """World centres of the fixture: the true uframe = UFRAME then displace (in world)."""
    true_uframe = UFRAME.then(displace)
    rng = np.random.default_rng(seed)
    return true_uframe.apply(OFRAME.apply(cad)) + rng.normal(0.0, noise, cad.shape)


def rows(a: np.ndarray) -> list[list[float]]:
    return [list(map(float, r)) for r in a]


def correct(prog, nominal=CAD, measured=None, n=None, **options) -> list:
    m = measured_of() if measured is None else measured
    prog.call("Correct", rows(nominal), rows(m), len(nominal) if n is None else n, **options)
    return prog.get("res")


def assert_matches(res: list, ref: wobjcal.Correction, pos_tol: float = 5e-4) -> None:
    """RAPID's Result against the float64 reference, within float32 rounding at 1000 mm."""
    frame = pose_frame(res[0])
    assert np.abs(frame.apply(CAD) - ref.frame.apply(CAD)).max() < pos_tol
    assert rotation_deg(frame, ref.frame) < 2e-4
    assert np.allclose(res[2], ref.shift, atol=pos_tol)
    assert res[3] == pytest.approx(ref.trans_mm, abs=pos_tol)
    assert res[4] == pytest.approx(ref.rot_deg, abs=2e-4)
    assert res[5] == pytest.approx(ref.max_err, abs=pos_tol)
    assert res[6] == pytest.approx(ref.mean_err, abs=pos_tol)
    assert res[8] == pytest.approx(ref.u95_pos, rel=1e-5)
    assert res[9] == pytest.approx(ref.u95_rot, rel=1e-5)
    assert res[10] == ref.count and res[11] == ref.oframe


def test_correct_recovers_the_true_uframe():
    _, prog = harness()
    res = correct(prog, Sigma=SIGMA)
    truth = UFRAME.then(DISPLACE)
    assert np.abs(pose_frame(res[0]).apply(CAD) - truth.apply(CAD)).max() < 2e-3
    assert pose_frame(res[1]).origin == pytest.approx(UFRAME.origin, abs=1e-4)
    assert res[4] == pytest.approx(0.35, abs=1e-3)
    assert res[5] < 2e-3 and res[11] is False and res[12] is False
    ref = wobjcal.correct(CAD, measured_of(), UFRAME, OFRAME, sigma=SIGMA)
    assert_matches(res, ref)


def test_correct_oframe_recovers_the_part_and_keeps_the_uframe_reading():
    _, prog = harness()
    res = correct(prog, OFrame=True, Sigma=SIGMA)
    m = measured_of()
    ref = wobjcal.correct(CAD, m, UFRAME, OFRAME, sigma=SIGMA, correct_oframe=True)
    frame = pose_frame(res[0])
    # the new oframe in the old uframe puts the CAD points on the measured ones
    assert np.abs(UFRAME.apply(frame.apply(CAD)) - m).max() < 2e-3
    assert pose_frame(res[1]).origin == pytest.approx(OFRAME.origin, abs=1e-5)
    assert res[11] is True
    assert_matches(res, ref)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(3, 10),
    noise=st.floats(0.0, 0.05),
    oframe=st.booleans(),
)
def test_parity_with_the_numpy_reference(seed: int, n: int, noise: float, oframe: bool):
    rng = np.random.default_rng(seed)
    cad = rng.uniform(-250, 250, (n, 3))
    displace = Frame(
        Rotation.from_rotvec(rng.normal(0, 0.005, 3)).as_matrix(), rng.uniform(-5, 5, 3)
    )
    measured = measured_of(displace, noise, seed, cad)
    sigma = rng.uniform(0.005, 0.05, (n, 3))
    common = rng.uniform(0.0, 0.03, 3)
    wide = {"max_err": 1.0, "mean_err": 1.0}  # parity, not the tolerances, is tested here
    ref = wobjcal.correct(
        cad,
        measured,
        UFRAME,
        OFRAME,
        sigma=sigma,
        common_sigma=common,
        correct_oframe=oframe,
        **wide,
    )
    _, prog = harness()
    prog.call(
        "Correct",
        rows(cad),
        rows(measured),
        n,
        Sigma=rows(sigma),
        CommonSigma=list(map(float, common)),
        OFrame=oframe,
        MaxErr=1.0,
        MeanErr=1.0,
    )
    res = prog.get("res")
    frame = pose_frame(res[0])
    assert np.abs(frame.apply(cad) - ref.frame.apply(cad)).max() < 5e-4
    assert res[5] == pytest.approx(ref.max_err, abs=5e-4)
    # the sphere RAPID names has the largest residual up to rounding (ties may differ)
    one, two = (cad, UFRAME.inverse().apply(measured)) if oframe else (OFRAME.apply(cad), measured)
    dist = np.linalg.norm(ref.frame.apply(one) - two, axis=1)
    assert dist[int(res[7]) - 1] > ref.max_err - 5e-4
    assert_bounds(res, measured, sigma, common, ref.frame.apply(one) - two)
    assert res[3] == pytest.approx(ref.trans_mm, abs=5e-4)


def assert_bounds(res: list, measured, sigma, common, resid: np.ndarray) -> None:
    """RAPID's u95 against the reference's at the reference's residuals: 1E-5 relative, plus,
    when the residual variance carries the bounds, the most that rounding each of the 3n
    residual components by ULP / 2 changes their root sum of squares by, relative. Within
    that rounding of a tie between the two variances, either choice is right."""
    n, dof = len(measured), 3 * len(measured) - 6
    ss = float(np.sum(resid * resid))
    slack = ULP / 2 * np.sqrt(3 * n / ss)
    s2_fit = 0.0 if sigma is None else float(np.mean(np.square(sigma)))
    tie = abs(ss / dof - s2_fit) <= 2 * slack * ss / dof
    choices = [ss] + ([s2_fit * dof * (1 - 1e-9), s2_fit * dof * (1 + 1e-9)] if tie else [])
    rel = 1e-5 + (slack if tie or ss / dof > s2_fit else 0.0)
    assert any(
        res[8] == pytest.approx(pos, rel=rel) and res[9] == pytest.approx(rot, rel=rel)
        for pos, rot in (wobjcal.u95(measured, sigma, c, common) for c in choices)
    ), (res[8:10], wobjcal.u95(measured, sigma, ss, common))


def test_a_negative_sigma_makes_the_bounds_unknown():
    """A fit without redundancy (scsphfit.sigma -1) gives no bound, not a residual one."""
    _, prog = harness()
    res = correct(prog, Sigma=[[0.01] * 3, [-1.0] * 3, [0.01] * 3, [0.01] * 3])
    assert res[8] == -1 and res[9] == -1 and res[10] == 4


@pytest.mark.parametrize("n", [3, 4])
@pytest.mark.parametrize("with_sigma", [False, True])
def test_an_offset_per_sphere_carries_the_bounds_by_the_residuals(n, with_sigma):
    """Centres off by 0.08 mm each (what the fits' sigma cannot see): the residual variance
    carries the bounds, without \\Sigma too, as in the reference; they exceed the sigma-only
    bounds several times."""
    m = measured_of(noise=0.08, seed=7)[:n]
    sigma = np.array(SIGMA[:n]) if with_sigma else None
    _, prog = harness()
    options = {"Sigma": SIGMA[:n]} if with_sigma else {}
    res = correct(prog, CAD[:n], m, n, MaxErr=1.0, MeanErr=1.0, **options)
    ref = wobjcal.correct(CAD[:n], m, UFRAME, OFRAME, sigma=sigma, max_err=1.0, mean_err=1.0)
    resid = ref.frame.apply(OFRAME.apply(CAD[:n])) - m
    assert_bounds(res, m, sigma, [0.0] * 3, resid)
    sigma_only = wobjcal.u95(m, SIGMA[:n], 0.0)
    assert res[8] > 2 * sigma_only[0] and res[9] > 2 * sigma_only[1]


def patched(monkeypatch, change) -> None:
    """DefAccFrame returning change(its pose): another controller's reading."""
    original = BUILTINS["defaccframe"]

    def fn(*args):
        return change(original.impl(*args))

    monkeypatch.setitem(BUILTINS, "defaccframe", dataclasses.replace(original, impl=fn))


@pytest.mark.parametrize("oframe", [False, True])
def test_the_other_reading_of_defaccframe_gives_the_same_frame(monkeypatch, oframe):
    """A DefAccFrame that maps list two onto list one (it returns the inverse of ours): the
    wrapper inverts it back and says so."""
    _, prog = harness()
    normal = correct(prog, Sigma=SIGMA, OFrame=oframe)
    patched(monkeypatch, lambda pose: frame_pose(pose_frame(pose).inverse()))
    _, prog = harness()
    other = correct(prog, Sigma=SIGMA, OFrame=oframe)
    assert normal[12] is False and other[12] is True
    a, b = pose_frame(normal[0]), pose_frame(other[0])
    assert np.abs(a.apply(CAD) - b.apply(CAD)).max() < 2e-3
    assert other[3:12] == pytest.approx(normal[3:12], abs=2e-3)


def test_a_frame_that_fits_neither_reading_is_refused(monkeypatch):
    """DefAccFrame returning the conjugate rotation (another quaternion convention): neither
    it nor its inverse maps the points, ERR_SC_FRAMECHECK."""
    patched(monkeypatch, lambda pose: [pose[0], [pose[1][0], *(-v for v in pose[1][1:])]])
    _, prog = harness()
    expect_refusal(prog, "ERR_SC_FRAMECHECK")


@pytest.mark.parametrize("frame_check", [False, True], ids=["wobjresid", "framecheck"])
def test_a_refused_correction_fills_the_diagnosis(monkeypatch, frame_check):
    """\\Diagnosis gets the refused frame's residuals and worst sphere (the reference's),
    count 0 so that scWobjApply refuses it; Result stays as it was."""
    if frame_check:
        patched(monkeypatch, lambda pose: [pose[0], [pose[1][0], *(-v for v in pose[1][1:])]])
    _, prog = harness()
    m = measured_of(noise=0.05, seed=3)
    with pytest.raises(RapidError) as exc:
        prog.call("CorrectDiag", rows(CAD), rows(m), 4, MaxErr=0.001)
    assert exc.value.name == ("ERR_SC_FRAMECHECK" if frame_check else "ERR_SC_WOBJRESID")
    assert prog.get("res") == EARLIER
    diag = prog.get("diag")
    assert diag[-3] == 0 and 1 <= diag[7] <= 4
    if not frame_check:
        ref = wobjcal.correct(CAD, m, UFRAME, OFRAME, max_err=9.0, mean_err=9.0)
        assert diag[7] == ref.max_index and diag[5] == pytest.approx(ref.max_err, abs=5e-4)
    else:
        assert diag[5] > 1.0  # the conjugate rotation leaves large residuals


def expect_refusal(prog, name: str, nominal=CAD, measured=None, n=None, **options) -> None:
    with pytest.raises(RapidError) as exc:
        correct(prog, nominal, measured, n, **options)
    assert exc.value.name == name and not exc.value.fatal
    assert prog.get("res") == EARLIER


SWAPPED = measured_of()[[0, 2, 1, 3]]
ON_A_LINE = np.array([[0.0, 0, 0], [100, 3, 0], [200, 0, 4], [300, -2, 0]])


@pytest.mark.parametrize(
    "name, nominal, measured, n, options",
    [
        ("ERR_SC_BADARG", CAD, None, 3.5, {}),
        ("ERR_SC_BADARG", CAD, None, 5, {}),
        ("ERR_SC_BADARG", CAD, measured_of()[:3], 4, {}),
        ("ERR_SC_BADARG", CAD, None, 4, {"Sigma": SIGMA[:3]}),
        ("ERR_SC_BADARG", CAD, None, 4, {"MaxErr": 0.0}),
        ("ERR_SC_BADARG", CAD, None, 4, {"MeanErr": -1.0}),
        ("ERR_SC_BADARG", CAD, None, 4, {"MatchTol": 0.0}),
        ("ERR_SC_BADARG", CAD, None, 4, {"MinSpread": 0.0}),
        ("ERR_SC_BADARG", CAD, None, 4, {"CommonSigma": [0.01] * 3}),
        ("ERR_SC_FEWSPHERES", CAD, None, 2, {}),
        ("ERR_SC_COLLINEAR", ON_A_LINE, measured_of(cad=ON_A_LINE), 4, {}),
        ("ERR_SC_COLLINEAR", CAD, None, 4, {"MinSpread": 400.0}),
        ("ERR_SC_MISMATCH", CAD, SWAPPED, 4, {}),
        ("ERR_SC_MISMATCH", CAD, measured_of() + np.array([[0, 0, 0]] * 3 + [[1.2, 0, 0]]), 4, {}),
        ("ERR_SC_WOBJRESID", CAD, measured_of(noise=0.15, seed=3), 4, {}),
        ("ERR_SC_WOBJRESID", CAD, measured_of(noise=0.02, seed=3), 4, {"MaxErr": 0.005}),
        ("ERR_SC_WOBJRESID", CAD, measured_of(noise=0.02, seed=3), 4, {"MeanErr": 0.002}),
    ],
)
def test_each_refusal_leaves_result_unchanged(name, nominal, measured, n, options):
    _, prog = harness()
    expect_refusal(prog, name, nominal, measured, n, **options)


def test_eleven_spheres_are_more_than_defaccframe_takes():
    cad = np.vstack([CAD, CAD[:3] + 50, CAD + 100])[:11]
    _, prog = harness()
    expect_refusal(prog, "ERR_SC_BADARG", cad, measured_of(cad=cad), 11)


def test_a_work_object_held_by_the_robot_is_refused():
    _, prog = harness(robhold=True)
    expect_refusal(prog, "ERR_SC_BADARG")


def test_a_collinear_measured_set_gets_defaccframe_s_error():
    """With the pair check opened wide, a measured set on a line reaches DefAccFrame, whose
    ERR_FRAME passes to the caller unchanged."""
    _, prog = harness()
    line = np.outer(np.arange(4), [100.0, 0, 0]) + UFRAME.origin
    expect_refusal(prog, "ERR_FRAME", CAD, line, 4, MatchTol=1000.0, MaxErr=1e4, MeanErr=1e4)


def test_the_worst_pair_names_the_swapped_spheres():
    _, prog = harness()
    out = prog.call("scWobjWorstPair", rows(CAD), rows(SWAPPED), 4, 0.0, 0.0, 0.0).outputs
    first, second, diff = wobjcal.worst_pair(CAD, SWAPPED)
    assert {out["First"], out["Second"]} & {2.0, 3.0}
    assert (out["First"], out["Second"]) == (first, second)
    assert out["Diff"] == pytest.approx(diff, abs=1e-3) and diff > 1


@pytest.mark.parametrize(
    "nominal, n, options, name",
    [
        (CAD, 2, {}, "ERR_SC_FEWSPHERES"),
        (CAD, 4.5, {}, "ERR_SC_BADARG"),
        (CAD, 5, {}, "ERR_SC_BADARG"),
        (CAD, 4, {"MinSpread": -1.0}, "ERR_SC_BADARG"),
        (ON_A_LINE, 4, {}, "ERR_SC_COLLINEAR"),
        (np.zeros((3, 3)), 3, {}, "ERR_SC_COLLINEAR"),
    ],
)
def test_check_nominal_refuses(nominal, n, options, name):
    _, prog = harness()
    with pytest.raises(RapidError) as exc:
        prog.call("CheckNominal", rows(nominal), n, **options)
    assert exc.value.name == name
    if n == int(n) and n <= len(nominal):  # the reference takes the points, not a count
        spread = {"min_spread": options["MinSpread"]} if options else {}
        with pytest.raises(wobjcal.WobjError) as ref:
            wobjcal.check_nominal(np.asarray(nominal)[: int(n)], **spread)
        assert ref.value.name == name


def test_check_nominal_accepts_the_fixture_and_a_set_just_off_the_line():
    _, prog = harness()
    prog.call("CheckNominal", rows(CAD), 4)
    off = ON_A_LINE + np.array([[0, 0, 0], [0, 0, 0], [0, 11, 0], [0, 0, 0]])
    prog.call("CheckNominal", rows(off), 4)
    wobjcal.check_nominal(off)


# ----------------------------------------------------------------------------- scWobjApply


def corrected(answers=(), **options):
    ctrl, prog = harness(answers)
    correct(prog, Sigma=SIGMA, **options)
    return ctrl, prog


def test_apply_accepted_writes_the_uframe_and_keeps_the_old_wobj():
    ctrl, prog = corrected(["resOK"])
    old, res = prog.get("wFix"), prog.get("res")
    prog.call("Apply")
    new = prog.get("wFix")
    assert prog.get("wBackup") == old
    assert new[3] == res[0] and new[4] == old[4] and new[:3] == old[:3]
    (prompt,) = ctrl.pendant.prompts
    lines = prompt.split(" / ")
    t = [f"{v:.3f}" for v in res[0][0]]
    s = [f"{v:.3f}" for v in res[2]]
    assert lines == [
        "Old [900.000, -300.000, 400.000]",
        f"New [{', '.join(t)}]",
        f"Shift [{', '.join(s)}]",
        f"|Shift| {res[3]:.3f} rot {res[4]:.3f}, 4 spheres",
        f"Resid {res[5]:.3f}/{res[6]:.3f}, u95 {res[8]:.3f}/{res[9]:.3f}",
    ]
    # the true shift at the centroid of the fixture's centres, and the true rotation
    c = OFRAME.apply(CAD).mean(axis=0)
    shift = DISPLACE.apply(UFRAME.apply(c)) - UFRAME.apply(c)
    assert res[2] == pytest.approx(shift.tolist(), abs=2e-3)
    assert lines[3] == f"|Shift| {np.linalg.norm(shift):.3f} rot 0.350, 4 spheres"


def test_apply_accepted_oframe_writes_only_the_oframe():
    _, prog = corrected(["resOK"], OFrame=True)
    old, res = prog.get("wFix"), prog.get("res")
    prog.call("Apply")
    new = prog.get("wFix")
    assert new[4] == res[0] and new[3] == old[3] and prog.get("wBackup") == old


def test_apply_rejected_writes_nothing():
    ctrl, prog = corrected(["resCancel"])
    old, backup = prog.get("wFix"), prog.get("wBackup")
    with pytest.raises(RapidError) as exc:
        prog.call("Apply")
    assert exc.value.name == "ERR_SC_REJECTED" and not exc.value.fatal
    assert prog.get("wFix") == old and prog.get("wBackup") == backup
    assert len(ctrl.pendant.prompts) == 1


def test_apply_without_a_pendant_passes_its_error_on_and_writes_nothing():
    _, prog = corrected()
    old = prog.get("wFix")
    with pytest.raises(RapidError) as exc:
        prog.call("Apply")
    assert exc.value.name == "ERR_TP_NO_CLIENT" and prog.get("wFix") == old


@pytest.mark.parametrize(
    "change, name",
    [
        (lambda r: r.__setitem__(10, 0.0), "ERR_SC_FEWSPHERES"),
        (lambda r: r.__setitem__(10, 2.0), "ERR_SC_FEWSPHERES"),
        # made for another frame than the work object's present one
        (lambda r: r[1][0].__setitem__(0, r[1][0][0] + 0.01), "ERR_SC_BADARG"),
        (lambda r: r.__setitem__(11, True), "ERR_SC_BADARG"),
    ],
)
def test_apply_refuses_before_showing_anything(change, name):
    ctrl, prog = corrected(["resOK"])
    res = prog.get("res")
    change(res)
    prog.set("res", res)
    old, backup = prog.get("wFix"), prog.get("wBackup")
    with pytest.raises(RapidError) as exc:
        prog.call("Apply")
    assert exc.value.name == name
    assert ctrl.pendant.prompts == [] and ctrl.pendant.answers
    assert prog.get("wFix") == old and prog.get("wBackup") == backup


def test_apply_dialog_lines_stay_within_the_pendant_limit():
    """Every line within SC_WOBJ_UILINE (40) for the longest values the text allows: frame
    and shift components |x| < 10000 mm, |shift| < 10000, rot <= 180 deg, 10 spheres,
    residuals and bounds < 100 (docs/api.md, scWobjApply; rapid-assumptions z7)."""
    far = [-9999.999] * 3
    uframe = Frame(np.eye(3), np.array(far))
    ctrl, prog = harness(["resCancel"], uframe=uframe)
    res = [
        [far, [1.0, 0, 0, 0]],
        [far, [1.0, 0, 0, 0]],
        far,
        9999.999,
        180.0,
        99.999,
        99.999,
        10.0,
        99.999,
        99.999,
        10.0,
        False,
        False,
    ]
    prog.set("res", res)
    with pytest.raises(RapidError):
        prog.call("Apply")
    limit = prog.get("SC_WOBJ_UILINE")
    (prompt,) = ctrl.pendant.prompts
    lines = prompt.split(" / ")
    print("\n" + "\n".join(lines))
    assert len(lines) == 5 and max(len(line) for line in lines) <= limit
    text = WOBJCALIB.read_text(encoding="latin-1")
    (header,) = re.findall(r'\\Header:="([^"]*)" \+ name \+ "([^"]*)"', text)
    assert len(header[0] + "uframe" + header[1]) <= limit


# ----------------------------------------------------------------------------- integrator

FIXTURE = Path(__file__).resolve().parent / "wobj_integrator.mod"


def run_fixture(answers=(), text: str | None = None):
    ctrl = VirtualController(answers=answers)
    sources = {str(p): p.read_text(encoding="latin-1") for p in LIBRARY}
    sources[str(FIXTURE)] = FIXTURE.read_text(encoding="latin-1") if text is None else text
    prog = ctrl.load_sources(sources, strict=True)
    return ctrl, prog, prog.run("main")


def fixture_truth() -> Frame:
    turn = Rotation.from_rotvec(np.radians(0.3) * np.array([0.6, 0, 0.8])).as_matrix()
    return Frame(turn, np.array([902.0, -301, 400.5]))


def test_integrator_corrects_and_applies_on_ok():
    ctrl, prog, how = run_fixture(["resOK"])
    assert how == "end" and prog.get("lastError") == ""
    uframe = pose_frame(prog.get("wFixture")[3])
    assert np.abs(uframe.apply(CAD) - fixture_truth().apply(CAD)).max() < 1e-3
    assert prog.get("wFixtureOld")[3][0] == [900.0, -300.0, 400.0]
    assert ctrl.pendant.lines[-1] == "Program continues"


def test_integrator_cancel_keeps_the_work_object():
    ctrl, prog, how = run_fixture(["resCancel"])
    assert how == "end" and prog.get("lastError") == "ERR_SC_REJECTED"
    assert prog.get("wFixture")[3][0] == [900.0, -300.0, 400.0]
    assert ctrl.pendant.lines[-2:] == ["Work object not changed", "Program continues"]


def test_integrator_names_the_swapped_spheres():
    text = FIXTURE.read_text(encoding="latin-1")
    swapped = text.replace("[1121.9564", "[X").replace("[1100.9928", "[1121.9564")
    swapped = swapped.replace("[X", "[1100.9928")
    swapped = swapped.replace("-290.1729, 430.5327]", "Y").replace(
        "-60.1027, 381.2554]", "-290.1729, 430.5327]"
    )
    swapped = swapped.replace("Y", "-60.1027, 381.2554]")
    ctrl, prog, how = run_fixture(["resOK"], swapped)
    assert how == "end" and prog.get("lastError") == "ERR_SC_MISMATCH"
    first, second, _ = wobjcal.worst_pair(CAD, fixture_truth().apply(CAD)[[0, 2, 1, 3]])
    assert {first, second} & {2, 3}
    assert ctrl.pendant.lines[-2:] == [f"Check spheres {first} and {second}", "Program continues"]
    assert ctrl.pendant.prompts == [] and prog.get("wFixture")[3][0] == [900.0, -300.0, 400.0]


def test_integrator_residual_limit():
    text = FIXTURE.read_text(encoding="latin-1").replace("[902, -301, 400.5]", "[902, -301, 401.3]")
    ctrl, prog, how = run_fixture(["resOK"], text)
    assert how == "end" and prog.get("lastError") == "ERR_SC_WOBJRESID"
    assert ctrl.pendant.prompts == []


def test_docs_example_is_the_fixture():
    """docs/api.md shows wobj_integrator.mod verbatim, so the documented example runs."""
    assert api_example("WobjCalib (WobjCalib.mod)") == FIXTURE.read_text(encoding="latin-1")


def test_docs_dialog_is_the_fixture_s():
    """The dialog docs/api.md shows (scWobjApply) is what the fixture's run puts up."""
    ctrl, _, _ = run_fixture(["resOK"])
    doc = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    (block,) = re.findall(r"```\nApply the corrected uframe\? \(mm, deg\)\n(.*?)```", doc, re.S)
    assert ctrl.pendant.prompts == [" / ".join(block.strip().split("\n"))]
