"""Numpy reference of the work-object correction of ``rapid/WobjCalib.mod``.

The nominal sphere centres (CAD, in the work object's object frame) and the measured ones (in
world) define the corrected uframe as the least-squares rigid frame (``spherecal.frames``,
DefAccFrame's maths) mapping ``oframe * nominal`` onto ``measured``; with ``correct_oframe`` the
oframe mapping ``nominal`` onto ``uframe^-1 * measured``. The checks (count, collinear set,
pair distances, residual tolerances) and the 95 % bounds are those of the RAPID module, whose
constants are read from it (their one home). docs/api.md, section WobjCalib, has the formulas.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import frames
from .cell.transforms import matrix_to_quat, quat_to_matrix
from .frames import Frame
from .rapidlib import rapid_num, rapid_nums

FloatArray = NDArray[np.float64]

WOBJCALIB = "WobjCalib.mod"
"""The RAPID module whose limits are used here."""

MIN_POINTS = int(rapid_num(WOBJCALIB, "SC_WOBJ_MINPTS"))
"""Fewest spheres: DefAccFrame's least number of pairs."""

MAX_POINTS = int(rapid_num(WOBJCALIB, "SC_WOBJ_MAXPTS"))
MIN_SPREAD_MM = rapid_num(WOBJCALIB, "SC_WOBJ_MINSPREAD")
MATCH_TOL_MM = rapid_num(WOBJCALIB, "SC_WOBJ_MATCHTOL")
MAX_ERR_MM = rapid_num(WOBJCALIB, "SC_WOBJ_MAXERR")
MEAN_ERR_MM = rapid_num(WOBJCALIB, "SC_WOBJ_MEANERR")
Z95 = rapid_num(WOBJCALIB, "Z95")
"""One-sided 95 % normal quantile of the rotation bound."""
Z_POINTS = rapid_nums(WOBJCALIB, "ZPOINTS")
"""``Z_POINTS[n - 1]``: the normal quantile of ``1 - 0.05 / n`` (the bound over n points)."""

IDENTITY = Frame(np.eye(3), np.zeros(3))


class WobjError(ValueError):
    """A refused correction; ``name`` is the RAPID error the module raises."""

    def __init__(self, name: str, message: str) -> None:
        super().__init__(f"{name}: {message}")
        self.name = name


@dataclass(frozen=True)
class Correction:
    """The fields of RECORD scwobjres (``max_index`` 1-based as in RAPID)."""

    frame: Frame
    old: Frame
    shift: FloatArray
    trans_mm: float
    rot_deg: float
    max_err: float
    mean_err: float
    max_index: int
    u95_pos: float
    u95_rot: float
    count: int
    oframe: bool


def pose_frame(pose: Sequence[Sequence[float]]) -> Frame:
    """A RAPID pose ``[[x, y, z], [q1, q2, q3, q4]]`` as a Frame."""
    trans, quat = pose
    return Frame(quat_to_matrix(quat), np.asarray(trans, dtype=np.float64))


def frame_pose(frame: Frame) -> list[list[float]]:
    """A Frame as a RAPID pose."""
    return [frame.origin.tolist(), matrix_to_quat(frame.rotation).tolist()]


def rotation_deg(a: Frame, b: Frame) -> float:
    """The angle of the rotation taking b's orientation to a's, degrees."""
    rel = a.rotation @ b.rotation.T
    cos = np.clip((np.trace(rel) - 1.0) / 2.0, -1.0, 1.0)
    sin = np.linalg.norm([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    return float(np.degrees(np.arctan2(sin / 2.0, cos)))


def check_nominal(nominal: ArrayLike, min_spread: float = MIN_SPREAD_MM) -> FloatArray:
    """scWobjCheckNominal: 3..MAX_POINTS centres, not all within min_spread of one line."""
    p = np.asarray(nominal, dtype=np.float64)
    if min_spread <= 0 or len(p) > MAX_POINTS:
        raise WobjError("ERR_SC_BADARG", f"{len(p)} spheres, MinSpread {min_spread}")
    if len(p) < MIN_POINTS:
        raise WobjError("ERR_SC_FEWSPHERES", f"{len(p)} spheres")
    dist = np.linalg.norm(p[:, None] - p[None], axis=2)
    a, b = np.unravel_index(np.argmax(dist), dist.shape)
    if dist[a, b] < min_spread:
        raise WobjError("ERR_SC_COLLINEAR", "the centres coincide")
    line = (p[b] - p[a]) / dist[a, b]
    if np.linalg.norm(np.cross(p - p[a], line), axis=1).max() < min_spread:
        raise WobjError("ERR_SC_COLLINEAR", f"every centre within {min_spread} mm of one line")
    return p


def worst_pair(nominal: ArrayLike, measured: ArrayLike) -> tuple[int, int, float]:
    """scWobjWorstPair: (first, second, diff), 1-based, of the pair whose distance differs
    most between the sets (the first such pair in RAPID's loop order on ties)."""
    n, m = np.asarray(nominal, dtype=np.float64), np.asarray(measured, dtype=np.float64)
    best = (0, 0, -1.0)
    for i in range(len(n)):
        for j in range(i + 1, len(n)):
            d = abs(np.linalg.norm(n[i] - n[j]) - np.linalg.norm(m[i] - m[j]))
            if d > best[2]:
                best = (i + 1, j + 1, float(d))
    return best


def bound95(cov: ArrayLike, z: float, dof: float = 0.0, known: float = 0.0) -> float:
    """b with P(|e| <= b) ~ Phi(z) for e ~ N(0, cov): |e|^2 moment-matched to a scaled
    chi-square with h = tr^2 / tr(S^2) degrees of freedom. With dof > 0 the part of cov beyond
    the trace ``known`` is an estimated variance with dof degrees of freedom (Satterthwaite:
    dof (tr / (tr - known))^2 for the whole): then |e|^2 / tr ~ F(h, dof), whose quantile is
    Paulson's cube-root approximation; dof = 0 (known cov) is its Wilson-Hilferty limit."""
    s = np.asarray(cov, dtype=np.float64)
    tr = float(np.trace(s))
    if tr <= 0:
        return 0.0
    a = 2.0 * float(np.sum(s * s)) / (9.0 * tr * tr)
    b = 0.0 if dof <= 0 else 2.0 / (9.0 * dof) * ((tr - known) / tr) ** 2
    root = np.sqrt(a * (1.0 - b) ** 2 + b * (1.0 - a) ** 2 - z * z * a * b)
    x = ((1.0 - a) * (1.0 - b) + z * root) / ((1.0 - b) ** 2 - z * z * b)
    return float(np.sqrt(tr * x**3))


def _skew(p: FloatArray) -> FloatArray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def u95(
    measured: ArrayLike,
    sigma: ArrayLike | None,
    resid_ss: float,
    common_sigma: ArrayLike = (0.0, 0.0, 0.0),
) -> tuple[float, float]:
    """(u95Pos mm, u95Rot deg) of the linearised rigid fit; (-1, -1) if a sigma is negative.

    s2 is the larger of the pooled isotropic variance of the sigma entries (0 without sigma)
    and the fit's own residual variance resid_ss / (3n - 6) (the sum of the squared residual
    distances over its degrees of freedom), which also sees errors shared by the points of one
    sphere; the residual one counts as estimated (F widening, 3n - 6 dof). About
    the centroid, Cov(t) = s2/n I + diag(common^2), Cov(w) = s2 M^-1 with M = sum(|p|^2 I -
    p p^T); the error at point i is t + w x p_i. u95Pos bounds the largest error over the
    points (Bonferroni: each at 1 - 0.05/n), u95Rot the rotation angle |w|.
    """
    m, c = (np.asarray(v, dtype=np.float64) for v in (measured, common_sigma))
    s = np.zeros_like(m) if sigma is None else np.asarray(sigma, dtype=np.float64)
    if (s < 0).any() or (c < 0).any():
        return -1.0, -1.0
    n = len(m)
    dof = 3.0 * n - 6.0
    s2, est_dof = resid_ss / dof, dof
    s2_fit = float(np.mean(np.sum(s * s, axis=1) / 3.0))
    if s2_fit >= s2:
        s2, est_dof = s2_fit, 0.0
    p = m - m.mean(axis=0)
    big_m = sum(float(q @ q) * np.eye(3) - np.outer(q, q) for q in p)
    cov_w = s2 * np.linalg.inv(big_m)
    cov_t = s2 / n * np.eye(3) + np.diag(c * c)
    z, known = Z_POINTS[n - 1], float(c @ c)
    pos = max(bound95(cov_t + _skew(q) @ cov_w @ _skew(q).T, z, est_dof, known) for q in p)
    return pos, float(np.degrees(bound95(cov_w, Z95, est_dof)))


def correct(
    nominal: ArrayLike,
    measured: ArrayLike,
    uframe: Frame,
    oframe: Frame = IDENTITY,
    *,
    sigma: ArrayLike | None = None,
    common_sigma: ArrayLike = (0.0, 0.0, 0.0),
    correct_oframe: bool = False,
    max_err: float = MAX_ERR_MM,
    mean_err: float = MEAN_ERR_MM,
    match_tol: float = MATCH_TOL_MM,
    min_spread: float = MIN_SPREAD_MM,
) -> Correction:
    """scWobjCorrect: the corrected uframe (or oframe), checked as the RAPID checks it."""
    if min(max_err, mean_err, match_tol) <= 0:
        raise WobjError("ERR_SC_BADARG", "a tolerance <= 0")
    n = check_nominal(nominal, min_spread)
    m = np.asarray(measured, dtype=np.float64)
    if len(m) < len(n):  # RAPID: Count above Dim(Measured, 1)
        raise WobjError("ERR_SC_BADARG", f"{len(m)} measured centres for {len(n)} nominal")
    m = m[: len(n)]
    first, second, diff = worst_pair(n, m)
    if diff > match_tol:
        raise WobjError("ERR_SC_MISMATCH", f"spheres {first} and {second} differ by {diff} mm")
    one, two = (n, uframe.inverse().apply(m)) if correct_oframe else (oframe.apply(n), m)
    fit = frames.best_fit(one, two)
    dist = np.linalg.norm(fit.frame.apply(one) - two, axis=1)
    if dist.max() > max_err or dist.mean() > mean_err:
        raise WobjError("ERR_SC_WOBJRESID", f"residuals {dist.max()} / {dist.mean()} mm")
    old = oframe if correct_oframe else uframe
    centre = one.mean(axis=0)
    shift = fit.frame.apply(centre) - old.apply(centre)
    pos, rot = u95(m, sigma, float(dist @ dist), common_sigma)
    return Correction(
        fit.frame,
        old,
        shift,
        float(np.linalg.norm(shift)),
        rotation_deg(fit.frame, old),
        float(dist.max()),
        float(dist.mean()),
        int(np.argmax(dist)) + 1,
        pos,
        rot,
        len(n),
        correct_oframe,
    )


def correction_error(frame: Frame, truth: Frame, cad_points: ArrayLike) -> tuple[float, float]:
    """(position error mm, rotation error deg) of a corrected frame against the true one: the
    largest |frame * p - truth * p| over the CAD points (given in the frame's own coordinates,
    e.g. oframe * at for a uframe) and the angle between the two orientations."""
    p = np.asarray(cad_points, dtype=np.float64)
    pos = float(np.linalg.norm(frame.apply(p) - truth.apply(p), axis=1).max())
    return pos, rotation_deg(frame, truth)
