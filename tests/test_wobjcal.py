"""spherecal.wobjcal: the correction, its checks, the 95 % bounds and correction_error.

The coverage tests draw centre errors and count how often the true error of the fitted frame
stays within u95 (docs/api.md, WobjCalib, Uncertainty): pure random errors the sigmas describe
(at least 95 %: the larger of two variance estimates is used) and an offset per sphere that the
sigmas cannot see but the fit's residuals do (about 95 %).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.stats import chi2, f, norm
from spherecal import wobjcal
from spherecal.frames import Frame, best_fit
from spherecal.wobjcal import IDENTITY, WobjError, correct, correction_error, rotation_deg

UFRAME = Frame(Rotation.from_euler("z", -40, degrees=True).as_matrix(), np.array([700.0, 250, 300]))
OFRAME = Frame(Rotation.from_euler("y", 3, degrees=True).as_matrix(), np.array([5.0, -8, 2]))
CAD = np.array([[0.0, 0, 0], [220, 10, 30], [200, 240, -20], [-10, 230, 60]])
DISPLACE = Frame(
    Rotation.from_rotvec(np.radians(0.3) * np.array([0.6, 0.0, 0.8])).as_matrix(),
    np.array([-3.0, 1.0, 2.0]),
)


def measured(noise: float = 0.0, seed: int = 0, cad: np.ndarray = CAD) -> np.ndarray:
    rng = np.random.default_rng(seed)
    world = UFRAME.then(DISPLACE).apply(OFRAME.apply(cad))
    return world + rng.normal(0.0, noise, cad.shape)


def test_exact_points_give_the_true_uframe_and_the_correction_s_size():
    res = correct(CAD, measured(), UFRAME, OFRAME)
    truth = UFRAME.then(DISPLACE)
    assert correction_error(res.frame, truth, OFRAME.apply(CAD)) == pytest.approx((0, 0), abs=1e-9)
    assert res.rot_deg == pytest.approx(0.3, abs=1e-9) and res.max_err < 1e-9
    c = OFRAME.apply(CAD).mean(axis=0)
    assert res.shift == pytest.approx(DISPLACE.apply(UFRAME.apply(c)) - UFRAME.apply(c))
    assert res.old is UFRAME and not res.oframe and res.count == 4
    # without sigma the residuals alone give the bounds: none left by exact points
    assert abs(res.u95_pos) < 1e-9 and abs(res.u95_rot) < 1e-9


def test_the_oframe_correction_keeps_the_uframe_and_maps_the_part():
    m = measured()
    res = correct(CAD, m, UFRAME, OFRAME, correct_oframe=True)
    assert np.abs(UFRAME.apply(res.frame.apply(CAD)) - m).max() < 1e-9
    assert res.old is OFRAME and res.oframe
    assert res.rot_deg == pytest.approx(0.3, abs=1e-9)


def test_residuals_are_the_fit_s_distances():
    m = measured(noise=0.02, seed=4)
    res = correct(CAD, m, UFRAME, OFRAME)
    fit = best_fit(OFRAME.apply(CAD), m)
    assert res.max_err == pytest.approx(fit.max_err) and res.mean_err == pytest.approx(fit.mean_err)
    dist = np.linalg.norm(fit.frame.apply(OFRAME.apply(CAD)) - m, axis=1)
    assert res.max_index == int(np.argmax(dist)) + 1


@pytest.mark.parametrize(
    "cad, m, options, name",
    [
        (CAD[:2], measured()[:2], {}, "ERR_SC_FEWSPHERES"),
        (np.tile(CAD, (3, 1))[:11], measured()[:1].repeat(11, 0), {}, "ERR_SC_BADARG"),
        (CAD, measured(), {"max_err": 0.0}, "ERR_SC_BADARG"),
        (CAD, measured()[:3], {}, "ERR_SC_BADARG"),
        (CAD, measured(), {"min_spread": -1.0}, "ERR_SC_BADARG"),
        (CAD, measured(), {"min_spread": 400.0}, "ERR_SC_COLLINEAR"),
        (CAD, measured()[[1, 0, 2, 3]], {}, "ERR_SC_MISMATCH"),
        (CAD, measured(noise=0.15, seed=3), {}, "ERR_SC_WOBJRESID"),
        (CAD, measured(noise=0.02, seed=3), {"mean_err": 0.002}, "ERR_SC_WOBJRESID"),
    ],
)
def test_each_refusal_names_the_rapid_error(cad, m, options, name):
    with pytest.raises(WobjError) as exc:
        correct(cad, m, UFRAME, OFRAME, **options)
    assert exc.value.name == name


def test_the_collinear_limit_is_the_distance_from_the_line_of_the_farthest_pair():
    line = np.array([[0.0, 0, 0], [300, 0, 0], [150, 0, 0]])
    for off, refused in [(wobjcal.MIN_SPREAD_MM - 0.1, True), (wobjcal.MIN_SPREAD_MM + 0.1, False)]:
        pts = line + np.array([[0, 0, 0], [0, 0, 0], [0, 0, off]])
        if refused:
            with pytest.raises(WobjError, match="ERR_SC_COLLINEAR"):
                wobjcal.check_nominal(pts)
        else:
            wobjcal.check_nominal(pts)


def test_the_worst_pair_holds_the_moved_sphere():
    m = measured()
    m[2] += [0.0, 0.0, 3.0]
    first, second, diff = wobjcal.worst_pair(CAD, m)
    assert 3 in (first, second) and diff > 1.0


def test_the_quantile_tables_are_the_normal_quantiles():
    assert abs(wobjcal.Z95 - norm.ppf(0.95)) < 1e-4
    n = np.arange(1, wobjcal.MAX_POINTS + 1)
    assert np.allclose(wobjcal.Z_POINTS, norm.ppf(1 - 0.05 / n), atol=1e-4)


@pytest.mark.parametrize("scales", [(1, 1, 1), (1, 0.3, 0.1), (1, 0, 0)])
def test_bound95_is_close_to_the_exact_quantile(scales):
    """Against a Monte Carlo of |e| (isotropic: the exact chi-square(3) quantile)."""
    cov = np.diag(np.square(scales))
    b = wobjcal.bound95(cov, wobjcal.Z95)
    if scales == (1, 1, 1):
        assert b == pytest.approx(np.sqrt(chi2.ppf(0.95, 3)), rel=5e-3)
    e = np.random.default_rng(2).normal(size=(200_000, 3)) * scales
    assert b == pytest.approx(np.quantile(np.linalg.norm(e, axis=1), 0.95), rel=0.02)


@pytest.mark.parametrize("eigen", [(1, 0, 0), (1, 1, 0), (1, 1, 0.5), (1, 1, 1)])
@pytest.mark.parametrize("n", [3, 4, 6, 10])
@pytest.mark.parametrize("bonferroni", [False, True])
def test_bound95_with_an_estimated_variance_is_the_f_quantile(eigen, n, bonferroni):
    """Paulson's approximation against scipy's F(h, 3n - 6) quantile at the levels the bounds
    use (rotation 95 %, position 1 - 0.05/n): within 3 % from 4 spheres on, conservative by
    up to 12 % at 3 spheres (dof 3)."""
    cov = np.diag(np.asarray(eigen, dtype=np.float64))
    h = np.trace(cov) ** 2 / np.sum(cov * cov)
    p = 1 - 0.05 / n if bonferroni else 0.95
    exact = np.sqrt(np.trace(cov) * f.ppf(p, h, 3 * n - 6))
    b = wobjcal.bound95(cov, float(norm.ppf(p)), 3 * n - 6)
    if n == 3:
        assert exact * 0.99 <= b <= exact * 1.12
    else:
        assert b == pytest.approx(exact, rel=0.03)


def test_bound95_known_part_takes_satterthwaite_s_dof():
    """A known part of the trace raises the effective dof: the bound lies between the known-
    variance one and the one that treats everything as estimated."""
    cov = np.eye(3)
    z = wobjcal.Z95
    known, all_est = wobjcal.bound95(cov, z), wobjcal.bound95(cov, z, 3)
    assert known < wobjcal.bound95(cov, z, 3, known=1.5) < all_est
    assert wobjcal.bound95(cov, z, 3, known=0.0) == all_est


def coverage(cad, sigma, offset=0.0, common=0.0, with_sigma=True, draws=4000):
    """Share of draws whose largest position error and rotation error stay within u95: each
    centre off by N(0, sigma^2 + offset^2) per axis plus one common N(0, common^2) error;
    the fits report ``sigma`` (offset is the per-sphere error they cannot see)."""
    rng = np.random.default_rng(11)
    true_world = UFRAME.apply(cad)
    sig = np.full(cad.shape, sigma) if with_sigma else None
    com = np.full(3, common)
    hits_pos = hits_rot = 0
    for _ in range(draws):
        m = true_world + rng.normal(0, np.hypot(sigma, offset), cad.shape)
        m += rng.normal(0, 1, 3) * com
        res = correct(
            cad, m, UFRAME, IDENTITY, sigma=sig, common_sigma=com, max_err=5.0, mean_err=5.0
        )
        pos, rot = correction_error(res.frame, UFRAME, cad)
        hits_pos += pos <= res.u95_pos
        hits_rot += rot <= res.u95_rot
    return hits_pos / draws, hits_rot / draws


THREE = np.array([[0.0, 0, 0], [300, 0, 0], [150, 60, 0]])
FIVE = np.array([[0.0, 0, 0], [300, 0, 0], [0, 300, 0], [300, 300, 0], [150, 150, 90]])


@pytest.mark.parametrize(
    "cad, sigma, common",
    [(CAD, 0.02, 0.0), (CAD, 0.02, 0.02), (THREE, 0.03, 0.0), (FIVE, 0.03, 0.0)],
)
def test_u95_covers_pure_random_errors_at_least_95_percent(cad, sigma, common):
    """4000 draws of independent centre errors the sigmas describe: both bounds hold in 95-99 %
    (above 95 %: the residual variance exceeds the sigmas' in about half the draws by chance
    and then widens the bound)."""
    pos, rot = coverage(cad, sigma, common=common)
    assert 0.95 <= pos <= 0.99
    assert 0.95 <= rot <= 0.99


@pytest.mark.parametrize(
    "cad, common, with_sigma",
    [
        (CAD, 0.0, True),
        (CAD, 0.02, True),
        (CAD, 0.0, False),
        (THREE, 0.0, True),
        (THREE, 0.02, True),
        (FIVE, 0.0, True),
    ],
)
def test_u95_covers_an_offset_per_sphere_about_95_percent(cad, common, with_sigma):
    """The thesis' worn axis: every centre off by its own N(0, 0.08^2 I) that the fits' sigma
    (0.015) cannot see; the residual variance carries the bounds: 92-99 % of 4000 draws (the
    lowest, about 93 %, with 3 spheres and a common error: Satterthwaite's dof at dof 3)."""
    pos, rot = coverage(cad, 0.015, offset=0.08, common=common, with_sigma=with_sigma)
    assert 0.92 <= pos <= 0.99
    assert 0.92 <= rot <= 0.99


def test_sigma_alone_does_not_cover_an_offset_per_sphere():
    """What the residual term is for: the sigma-only rotation bound (resid_ss = 0: the
    residuals ignored, the rule before) covers the same offsets in under 20 % of the draws
    (about 3 %)."""
    rng = np.random.default_rng(5)
    sig = np.full(CAD.shape, 0.015)
    hits = 0
    for _ in range(400):
        m = UFRAME.apply(CAD) + rng.normal(0, np.hypot(0.015, 0.08), CAD.shape)
        res = correct(CAD, m, UFRAME, IDENTITY, sigma=sig, max_err=5.0, mean_err=5.0)
        _, rot_bound = wobjcal.u95(m, sig, 0.0)
        hits += correction_error(res.frame, UFRAME, CAD)[1] <= rot_bound
    assert hits / 400 < 0.2


def test_the_residual_variance_replaces_a_smaller_fit_variance():
    m = measured(noise=0.05, seed=2)
    res = correct(CAD, m, UFRAME, OFRAME, sigma=np.full(CAD.shape, 0.001))
    alone = correct(CAD, m, UFRAME, OFRAME)
    assert (res.u95_pos, res.u95_rot) == (alone.u95_pos, alone.u95_rot)
    big = correct(CAD, m, UFRAME, OFRAME, sigma=np.full(CAD.shape, 1.0))
    assert big.u95_rot == pytest.approx(
        np.degrees(
            wobjcal.bound95(
                np.linalg.inv(sum(q @ q * np.eye(3) - np.outer(q, q) for q in m - m.mean(axis=0))),
                wobjcal.Z95,
            )
        )
    )


def test_u95_is_unknown_with_a_negative_sigma():
    m = measured()
    assert wobjcal.u95(m, [[0.01] * 3] * 3 + [[-1.0] * 3], 0.0) == (-1.0, -1.0)
    assert wobjcal.u95(m, [[0.01] * 3] * 4, 0.0, [-1.0, 0, 0]) == (-1.0, -1.0)


def test_correction_error_is_the_largest_point_distance_and_the_angle():
    truth = UFRAME
    turn = Frame(Rotation.from_euler("z", 0.01, degrees=True).as_matrix(), np.zeros(3))
    moved = Frame(truth.rotation, truth.origin + np.array([0.03, 0.0, 0.04]))
    assert correction_error(moved, truth, CAD) == pytest.approx((0.05, 0.0), abs=1e-9)
    turned = (
        truth.then(Frame(np.eye(3), -truth.origin)).then(turn).then(Frame(np.eye(3), truth.origin))
    )
    pos, rot = correction_error(turned, truth, CAD)
    # a turn about world z through the origin moves each point by 2 sin(a/2) |its xy offset|
    xy = np.linalg.norm((truth.apply(CAD) - truth.origin)[:, :2], axis=1)
    assert rot == pytest.approx(0.01, abs=1e-9)
    assert pos == pytest.approx(2 * np.sin(np.radians(0.005)) * xy.max(), rel=1e-9)
    assert rotation_deg(truth, truth) == 0.0


def test_pose_and_frame_convert_both_ways():
    pose = wobjcal.frame_pose(UFRAME)
    back = wobjcal.pose_frame(pose)
    assert np.allclose(back.rotation, UFRAME.rotation) and np.allclose(back.origin, UFRAME.origin)
