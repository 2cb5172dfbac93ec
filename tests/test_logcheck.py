"""spherecal.logcheck against a log written by the real flow (spherecal.demo)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from spherecal import logcheck
from spherecal.demo import run_demo


@pytest.fixture(scope="module")
def log_text(tmp_path_factory: pytest.TempPathFactory) -> str:
    out = tmp_path_factory.mktemp("demo")
    run_demo(seed=1, out=out)
    (path,) = (out / "home" / "SphereCal").glob("SC_*.csv")
    return path.read_text()


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "log.csv"
    path.write_text(text)
    return path


def test_the_flow_log_agrees_within_tolerance(tmp_path: Path, log_text: str) -> None:
    lines, good = logcheck.report(logcheck.read_log(write(tmp_path, log_text)))
    assert good, "\n".join(lines)
    assert sum(" OK" in line for line in lines) == 26  # 5 spheres x 4, 5 frame lines, verify
    assert any(line.startswith("TCP: not re-fitted") for line in lines)


def test_an_edited_point_is_caught(tmp_path: Path, log_text: str) -> None:
    rows = log_text.split("\n")
    k = next(i for i, r in enumerate(rows) if r.startswith("point,S2,3,"))
    f = rows[k].split(",")
    f[3] = f"{float(f[3]) + 0.05:.3f}"
    rows[k] = ",".join(f)
    log = logcheck.read_log(write(tmp_path, "\n".join(rows)))
    centre = logcheck.sphere_rows(log, "S2")[0]
    assert centre.diff > logcheck.TOLERANCE["centre"] and not centre.ok
    assert all(r.ok for r in logcheck.sphere_rows(log, "S1"))
    assert not logcheck.report(log)[1]


def _error(tmp_path: Path, text: str) -> str:
    with pytest.raises(logcheck.LogError) as exc:
        logcheck.read_log(write(tmp_path, text))
    return str(exc.value)


def test_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(logcheck.LogError, match="no such file"):
        logcheck.read_log(tmp_path / "none.csv")


def test_not_a_log(tmp_path: Path) -> None:
    assert _error(tmp_path, "a,b\n").endswith(
        "log.csv:1: not a SphereCal log (the first line is not log,SphereCal,...)"
    )


def test_an_unknown_format(tmp_path: Path, log_text: str) -> None:
    text = log_text.replace("log,SphereCal,0.1.0,2", "log,SphereCal,0.1.0,9", 1)
    assert "log.csv:1: LOG_FORMAT 9 unknown" in _error(tmp_path, text)


def test_no_end_line(tmp_path: Path, log_text: str) -> None:
    rows = log_text.split("\n")[:-2]
    assert f"log.csv:{len(rows)}: no end line" in _error(tmp_path, "\n".join(rows) + "\n")


def test_a_record_cut_short(tmp_path: Path, log_text: str) -> None:
    rows = log_text.split("\n")
    k = next(i for i, r in enumerate(rows) if r.startswith("fit,S3,centre"))
    rows[k] = rows[k].rsplit(",", 1)[0]
    assert f"log.csv:{k + 1}: record cut short: fit,S3,centre" in _error(tmp_path, "\n".join(rows))
    assert "record cut short (no line end)" in _error(tmp_path, log_text[:-3])


def test_a_non_number(tmp_path: Path, log_text: str) -> None:
    rows = log_text.split("\n")
    k = next(i for i, r in enumerate(rows) if r.startswith("point,S1,2,"))
    rows[k] = rows[k][:-1] + "x"
    message = _error(tmp_path, "\n".join(rows))
    assert f"log.csv:{k + 1}: not a number:" in message and "point,S1" in message


def test_a_failed_run(tmp_path: Path, log_text: str) -> None:
    rows = log_text.split("\n")
    k = next(i for i, r in enumerate(rows) if r.startswith("corr,common"))
    text = "\n".join([*rows[:k], "end,ERROR,ERR_SC_NOCONTACT,sphere 4", ""])
    log = logcheck.read_log(write(tmp_path, text))
    lines, good = logcheck.report(log)
    assert good and sum(" OK" in line for line in lines) == 16  # S1..S4, no frame
    assert logcheck.failure(log) == (
        f"{tmp_path / 'log.csv'}:{k + 1}: the run failed (ERROR): "
        "ERR_SC_NOCONTACT in phase sphere 4"
    )


def test_points_the_reference_cannot_fit_fail(tmp_path: Path, log_text: str) -> None:
    rows = [
        ",".join([*r.split(",")[:3], "1.000", "2.000", "3.000"]) if r.startswith("point,S4,") else r
        for r in log_text.split("\n")
    ]
    lines, good = logcheck.report(logcheck.read_log(write(tmp_path, "\n".join(rows))))
    assert not good
    assert any(line.startswith("S4: the reference cannot fit") and "FAIL" in line for line in lines)


def test_a_controller_refusal_the_reference_does_not_share_fails(
    tmp_path: Path, log_text: str
) -> None:
    rows = [r for r in log_text.split("\n") if not r.startswith("corr,frame")]
    k = next(i for i, r in enumerate(rows) if r.startswith("corr,old,pos"))
    rows.insert(k, "corr,fail,0.5000,0.4000,2,0")
    lines, good = logcheck.report(logcheck.read_log(write(tmp_path, "\n".join(rows))))
    assert not good
    assert "frame: the controller refused the correction, the reference does not FAIL" in lines


def test_a_refusal_both_make_agrees(tmp_path: Path, log_text: str) -> None:
    rows = [r for r in log_text.split("\n") if not r.startswith("corr,frame")]
    rows = ["args,limits,0.0500,0.0400,0.3000" if r.startswith("args,limits") else r for r in rows]
    k = next(i for i, r in enumerate(rows) if r.startswith("corr,old,pos"))
    rows.insert(k, "corr,fail,0.1676,0.1498,2,0")
    lines, good = logcheck.report(logcheck.read_log(write(tmp_path, "\n".join(rows))))
    assert good, "\n".join(lines)
    assert any(
        line.startswith("frame: the reference refuses") and "ERR_SC_WOBJRESID" in line
        for line in lines
    )


def test_a_record_the_check_needs_is_missing(tmp_path: Path, log_text: str) -> None:
    rows = [r for r in log_text.split("\n") if not r.startswith("corr,u95")]
    log = logcheck.read_log(write(tmp_path, "\n".join(rows)))
    with pytest.raises(logcheck.LogError, match=rf"log.csv:{len(rows) - 1}: no corr,u95 record"):
        logcheck.report(log)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: "", "log.csv:1: empty file"),
        (lambda t: t.replace("args,mode,contact", "args,mode,\xe9"), ":13: not ASCII text"),
        (lambda t: t + "answer,wobj,OK\n", "a record after the end line"),
        (lambda t: t.replace("corr,common", "corr,commons"), "unknown record 'corr,commons'"),
        (lambda t: t.replace("corr,u95,", "corr,u95,1,"), "record too long: corr,u95 has 3"),
        (lambda t: t.replace("end,OK,482.9", "end,OK,inf"), "not a finite number: 'inf'"),
        (lambda t: t.replace("corr,flags,4,", "corr,flags,4.5,"), "not an integer: '4.5'"),
    ],
)
def test_other_bad_logs(
    tmp_path: Path, log_text: str, edit: Callable[[str], str], message: str
) -> None:
    path = tmp_path / "log.csv"
    path.write_bytes(edit(log_text).encode("latin-1"))
    with pytest.raises(logcheck.LogError) as exc:
        logcheck.read_log(path)
    assert str(exc.value).startswith(str(path)) and message in str(exc.value)


def test_the_plot_of_a_run_cut_in_its_residuals(tmp_path: Path, log_text: str) -> None:
    rows = log_text.split("\n")
    k = next(i for i, r in enumerate(rows) if r.startswith("resid,S2,4,"))
    path = write(tmp_path, "\n".join([*rows[:k], "end,ABORT,sphere 2", ""]))
    log = logcheck.read_log(path)
    assert len(log.resid["S2"]) == 3 and len(log.points["S2"]) == 8
    out = logcheck.plot(log, tmp_path / "p.png")
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert logcheck.failure(log) == f"{path}:{k + 1}: the run failed (ABORT): phase sphere 2"
