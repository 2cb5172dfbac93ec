"""Re-check a scCalibrate log (docs/log-format.md) on a PC with the numpy reference.

The log's record layout is read here and nowhere else (``LAYOUT``). Every sphere is re-fitted
from its ``point`` lines (spherecal.fit, float64), the frame correction re-computed from the
logged nominal centres, WObj frames, the controller's fitted centres and sigmas and
``corr,common`` (spherecal.wobjcal.correct); each number is compared with the controller's
against ``TOLERANCE``. A bad log raises LogError, whose text is ``file:line: message``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import fit as sphere_fit
from . import wobjcal
from .rapidlib import rapid_num

LOG_FORMAT = int(rapid_num("scFlow.mod", "LOG_FORMAT"))
"""The one layout this module reads (scFlow.mod's LOCAL CONST LOG_FORMAT)."""

SPHERE = re.compile(r"S[1-9][0-9]*|V")
LAYOUT: dict[str, str] = {
    # the values after the record's key: n a number, i an integer, s a word; <s> a sphere tag
    "log,SphereCal": "si",
    "tool,tframe,pos": "nnn",
    "tool,tframe,rot": "nnnn",
    "wobj,uframe,pos": "nnn",
    "wobj,uframe,rot": "nnnn",
    "wobj,oframe,pos": "nnn",
    "wobj,oframe,rot": "nnnn",
    "args,count": "isisn",
    "args,limits": "nnn",
    "args,frame": "s",
    "nominal,<s>": "nnn",
    "tcp,result": "nnn",
    "tcp,resid": "nni",
    "tcp,sigma": "nnnn",
    "sphere,<s>,expected": "nnn",
    "sphere,<s>,located": "nnn",
    "point,<s>": "innn",
    "fit,<s>,centre": "nnn",
    "fit,<s>,radius": "nnni",
    "fit,<s>,sigma": "nnnn",
    "resid,<s>": "in",
    "corr,common": "nnn",
    "corr,pair": "iin",
    "corr,fail": "nnii",
    "corr,frame,pos": "nnn",
    "corr,frame,rot": "nnnn",
    "corr,old,pos": "nnn",
    "corr,old,rot": "nnnn",
    "corr,size": "nn",
    "corr,resid": "nni",
    "corr,u95": "nn",
    "corr,flags": "iii",
    "verify,error": "nn",
    "end,OK": "n",
    "end,ERROR": "ss",
    "end,ABORT": "s",
}
OTHER_TAGS = ("date", "teach", "args", "answer", "restore")
"""Records kept but not checked (their values are words or are not re-computed here)."""

TOLERANCE: dict[str, float] = {
    "centre": 0.002,
    "radius": 0.001,
    "rms": 0.001,
    "sigma": 0.001,
    "pos": 0.002,
    "rot": 0.0005,
    "resid": 0.001,
    "u95 pos": 0.001,
    "u95 rot": 0.0005,
    "verify": 0.002,
}
"""|controller - reference| allowed: the log's own rounding (positions to 0.001 mm, i.e.
+-0.0005, which also perturbs every refitted point; residuals, radii and sigmas to 0.0001 mm;
quaternions to 1e-6, about 1e-4 deg) plus float32 arithmetic: a num near 1000 mm is
resolved to 6e-5 mm (2^-14), and a fit sums tens of such roundings. Each limit is a few times
that budget, far below any error that matters for a calibration (0.05 mm and up)."""


class LogError(ValueError):
    """A log that cannot be checked; str() is ``file:line: message`` (``file: message`` for
    line 0, a file that cannot be read)."""

    def __init__(self, path: Path, line: int, message: str) -> None:
        super().__init__(f"{path}:{line}: {message}" if line else f"{path}: {message}")


@dataclass
class Log:
    """A parsed log: the checked records by key (``fit,S1,centre``) with their line numbers."""

    path: Path
    version: str
    records: dict[str, tuple[int, list[float | str]]] = field(default_factory=dict)
    points: dict[str, list[list[float]]] = field(default_factory=dict)
    resid: dict[str, list[float]] = field(default_factory=dict)
    words: dict[str, list[str]] = field(default_factory=dict)
    end: tuple[int, list[str]] | None = None

    def nums(self, key: str) -> list[float]:
        """A record's values; LogError (at the end line) when the check needs a missing one."""
        if key not in self.records:
            line = self.end[0] if self.end else 0
            raise LogError(self.path, line, f"no {key} record, which the check needs")
        return [float(v) for v in self.records[key][1]]

    def has(self, key: str) -> bool:
        return key in self.records


def _key(fields: list[str]) -> tuple[str, str, int]:
    """(key, layout key, number of key fields) of a record."""
    generic = [f if i != 1 or not SPHERE.fullmatch(f) else "<s>" for i, f in enumerate(fields)]
    for n in (3, 2):
        if ",".join(generic[:n]) in LAYOUT:
            return ",".join(fields[:n]), ",".join(generic[:n]), n
    return "", "", 0


def _value(kind: str, text: str) -> float | str:
    if kind == "s":
        return text
    try:
        value = int(text) if kind == "i" else float(text)
    except ValueError:
        raise ValueError(f"not {'an integer' if kind == 'i' else 'a number'}: {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {text!r}")
    return value


def _first_line(path: Path, line: str) -> str:
    fields = line.split(",")
    if fields[:2] != ["log", "SphereCal"] or len(fields) != 4:
        raise LogError(path, 1, "not a SphereCal log (the first line is not log,SphereCal,...)")
    if fields[3] != str(LOG_FORMAT):
        raise LogError(
            path, 1, f"LOG_FORMAT {fields[3]} unknown: this spherecal reads {LOG_FORMAT}"
        )
    return fields[2]


def read_log(path: Path) -> Log:
    """Parse and check every record's layout; LogError at the first bad line."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise LogError(path, 0, "no such file") from None
    except OSError as exc:
        raise LogError(path, 0, exc.strerror or "cannot be read") from None
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as exc:
        raise LogError(path, data[: exc.start].count(b"\n") + 1, "not ASCII text") from None
    lines = text.split("\n")
    if not text:
        raise LogError(path, 1, "empty file: not a SphereCal log")
    log = Log(path, _first_line(path, lines[0]))
    if lines[-1]:
        raise LogError(path, len(lines), "record cut short (no line end): the log is truncated")
    for number, line in enumerate(lines[:-1], start=1):
        _record(log, number, line)
    if log.end is None:
        raise LogError(path, len(lines) - 1, "no end line: the log is truncated (crash?)")
    return log


def _record(log: Log, number: int, line: str) -> None:
    fields = line.split(",")
    if log.end is not None:
        raise LogError(log.path, number, "a record after the end line")
    key, layout, n = _key(fields)
    if not layout:
        if fields[0] in OTHER_TAGS:
            log.words[",".join(fields[:2])] = fields[2:]
            return
        raise LogError(log.path, number, f"unknown record {','.join(fields[:2])!r}")
    kinds, raw = LAYOUT[layout], fields[n:]
    if len(raw) != len(kinds):
        short = "cut short" if len(raw) < len(kinds) else "too long"
        raise LogError(
            log.path, number, f"record {short}: {key} has {len(raw)} values, not {len(kinds)}"
        )
    try:
        values = [_value(k, t) for k, t in zip(kinds, raw, strict=True)]
    except ValueError as exc:
        raise LogError(log.path, number, f"{exc} in {key}") from None
    if fields[0] == "end":
        log.end = (number, [fields[1], *raw])
    if fields[0] == "point":
        log.points.setdefault(fields[1], []).append([float(v) for v in values[1:]])
    elif fields[0] == "resid":
        log.resid.setdefault(fields[1], []).append(float(values[1]))
    else:
        log.records[key] = (number, values)


@dataclass(frozen=True)
class Row:
    """One compared quantity: the controller's value(s), the reference's, the difference."""

    what: str
    quantity: str
    controller: list[float]
    reference: list[float]
    diff: float

    @property
    def ok(self) -> bool:
        return self.diff <= TOLERANCE[self.quantity]


def _row(what: str, quantity: str, ctrl: list[float], ref: list[float]) -> Row:
    diff = float(np.max(np.abs(np.subtract(ctrl, ref))))
    return Row(what, quantity, list(ctrl), [float(v) for v in ref], diff)


def sphere_tags(log: Log) -> list[str]:
    """The spheres with points, in the log's order."""
    return list(log.points)


def refit(log: Log, tag: str) -> sphere_fit.SphereFit:
    return sphere_fit.fit(np.array(log.points[tag]))


def sphere_rows(log: Log, tag: str) -> list[Row]:
    """A sphere's centre, radius, rms and sigma: the controller's fit against the refit."""
    if not log.has(f"fit,{tag},centre"):
        return []
    ref = refit(log, tag)
    radius = log.nums(f"fit,{tag},radius")
    rows = [
        _row(tag, "centre", log.nums(f"fit,{tag},centre"), list(ref.centre)),
        _row(tag, "radius", radius[:1], [ref.radius]),
        _row(tag, "rms", radius[1:2], [ref.rms]),
    ]
    if log.has(f"fit,{tag},sigma"):
        rows.append(_row(tag, "sigma", log.nums(f"fit,{tag},sigma")[:3], list(ref.sigma_centre)))
    return rows


def _pose(log: Log, name: str) -> wobjcal.Frame:
    return wobjcal.pose_frame([log.nums(f"{name},pos"), log.nums(f"{name},rot")])


def recorrect(log: Log) -> wobjcal.Correction:
    """wobjcal.correct from the logged nominal centres, frames, fits, sigmas and limits."""
    tags = [t for t in sphere_tags(log) if t != "V" and log.has(f"nominal,{t}")]
    limits = log.nums("args,limits")
    common = log.nums("corr,common") if log.has("corr,common") else [0.0, 0.0, 0.0]
    return wobjcal.correct(
        [log.nums(f"nominal,{t}") for t in tags],
        [log.nums(f"fit,{t},centre") for t in tags],
        _pose(log, "wobj,uframe"),
        _pose(log, "wobj,oframe"),
        sigma=[log.nums(f"fit,{t},sigma")[:3] for t in tags],
        common_sigma=common,
        correct_oframe=log.words.get("args,frame") == ["oframe"],
        max_err=limits[0],
        mean_err=limits[1],
    )


def frame_rows(log: Log) -> list[Row]:
    """The frame's position, rotation, residuals and u95 against the re-computed correction."""
    if not log.has("corr,frame,rot"):
        return []
    ref = recorrect(log)
    frame = _pose(log, "corr,frame")
    rot = wobjcal.rotation_deg(frame, ref.frame)
    resid, u95 = log.nums("corr,resid"), log.nums("corr,u95")
    return [
        _row("frame", "pos", log.nums("corr,frame,pos"), list(ref.frame.origin)),
        Row("frame", "rot", log.nums("corr,frame,rot"), wobjcal.frame_pose(ref.frame)[1], rot),
        _row("frame", "resid", resid[:2], [ref.max_err, ref.mean_err]),
        _row("frame", "u95 pos", u95[:1], [ref.u95_pos]),
        _row("frame", "u95 rot", u95[1:], [ref.u95_rot]),
    ]


def verify_rows(log: Log) -> list[Row]:
    """The verification error |fitted V - VerifyAt| with V re-fitted."""
    if not (log.has("verify,error") and "V" in log.points and log.has("nominal,V")):
        return []
    error = np.linalg.norm(refit(log, "V").centre - np.array(log.nums("nominal,V")))
    return [_row("V", "verify", log.nums("verify,error")[:1], [float(error)])]


TCP_NOTE = (
    "TCP: not re-fitted: the log has the calibrated TCP, its residuals and sigma, not the poses"
    "\n     (re-fitting needs each pose's flange pose and probed point)"
)


def _cells(values: list[float], digits: int) -> str:
    return " ".join(f"{v:{digits + 6}.{digits}f}" for v in values)


def _frame_lines(log: Log) -> tuple[list[Row], list[tuple[str, bool]]]:
    """The frame's rows; a note (and its verdict) when the controller or the reference refused
    the correction: refusing it both is agreement."""
    refused = log.has("corr,fail") or log.has("corr,pair")
    try:
        if not refused:
            return frame_rows(log), []
        recorrect(log)
    except wobjcal.WobjError as exc:
        return [], [(f"frame: the reference refuses the correction: {exc}", refused)]
    return [], [("frame: the controller refused the correction, the reference does not", False)]


def report(log: Log) -> tuple[list[str], bool]:
    """The comparison table and whether every line is within its tolerance."""
    rows: list[Row] = []
    notes: list[tuple[str, bool]] = []
    for tag in sphere_tags(log):
        try:
            rows += sphere_rows(log, tag)
        except sphere_fit.SphereFitError as exc:
            notes.append((f"{tag}: the reference cannot fit the points: {exc}", False))
    frame, frame_notes = _frame_lines(log)
    rows += frame + verify_rows(log)
    notes += frame_notes
    out = [
        f"{log.path}: SphereCal {log.version}, LOG_FORMAT {LOG_FORMAT}; mm, deg",
        f"{'':<14} {'controller, then reference':<45} {'diff':>9} {'tol':>7}",
    ]
    for r in rows:
        verdict = "OK" if r.ok else "FAIL"
        digits = 6 if r.quantity == "rot" else 4
        out.append(f"{r.what:<6}{r.quantity:<8} {_cells(r.controller, digits)}")
        out.append(
            f"{'':<14} {_cells(r.reference, digits):<45} {r.diff:9.5f} "
            f"{TOLERANCE[r.quantity]:7.4f} {verdict}"
        )
    out += [f"{text} {'OK' if ok else 'FAIL'}" for text, ok in notes]
    if log.has("tcp,result"):
        out.append(TCP_NOTE)
    failed = sum(not r.ok for r in rows) + sum(not ok for _, ok in notes)
    good = failed == 0
    out.append(
        f"{'all within tolerance' if good else 'DIFFERENCES beyond tolerance'}: "
        f"{len(rows) + len(notes)} lines, {failed} failed"
    )
    return out, good


def failure(log: Log) -> str | None:
    """``file:line: ...`` for a run that ended with ERROR or ABORT, else None."""
    assert log.end is not None
    line, words = log.end
    if words[0] == "OK":
        return None
    what = f"{words[1]} in phase {words[2]}" if words[0] == "ERROR" else f"phase {words[1]}"
    return f"{log.path}:{line}: the run failed ({words[0]}): {what}"


def plot(log: Log, out: Path) -> Path:
    """PNG: per sphere its points with the controller's and the reference's sphere, and the
    residuals of both."""
    from matplotlib.figure import Figure  # Agg canvas: no display, no pyplot state

    fits = {}
    for tag in sphere_tags(log):
        if log.has(f"fit,{tag},centre") and log.has(f"fit,{tag},radius"):
            try:
                fits[tag] = refit(log, tag)
            except sphere_fit.SphereFitError:
                continue  # the report says so; nothing to draw
    tags = list(fits)
    fig = Figure(figsize=(4 * max(len(tags), 1), 7))
    u, v = np.mgrid[0 : 2 * np.pi : 16j, 0 : np.pi : 9j]
    unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
    for k, tag in enumerate(tags):
        ax = fig.add_subplot(2, len(tags), k + 1, projection="3d")
        p, ref = np.array(log.points[tag]), fits[tag]
        ax.scatter(*p.T, color="k", s=8, label="points")
        ctrl_c, ctrl_r = log.nums(f"fit,{tag},centre"), log.nums(f"fit,{tag},radius")[0]
        for c, r, colour, name in (
            (ctrl_c, ctrl_r, "C0", "controller"),
            (ref.centre, ref.radius, "C1", "reference"),
        ):
            xyz = unit * r + np.reshape(c, (3, 1, 1))
            ax.plot_wireframe(*xyz, color=colour, linewidth=0.4, label=name)
        ax.set_title(tag)
        ax.legend(fontsize=6)
        res = fig.add_subplot(2, len(tags), len(tags) + k + 1)
        j = np.arange(1, len(p) + 1)
        ctrl = (log.resid.get(tag, []) + [float("nan")] * len(p))[: len(p)]  # a run cut short
        res.bar(j - 0.2, ctrl, 0.4, label="controller")
        res.bar(j + 0.2, ref.residuals, 0.4, label="reference")
        res.set_xlabel("point")
        res.set_ylabel("residual, mm")
        res.legend(fontsize=6)
    fig.savefig(out, dpi=80)
    return out
