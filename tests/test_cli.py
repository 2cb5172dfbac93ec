"""The `spherecal run` and `spherecal check` commands: output, stderr and exit codes."""

from __future__ import annotations

import re
import shlex
import tomllib
from pathlib import Path

import numpy as np
import pytest
from spherecal import __version__
from spherecal.cli import build_parser, main
from spherecal.probing import DEFAULT_MODE, MODES, max_points
from spherecal.rapidlib import rapid_string


def write(dir_: Path, name: str, text: str) -> Path:
    path = dir_ / name
    path.write_text(text, encoding="latin-1")
    return path


def cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = main([str(a) for a in argv])
    except SystemExit as stop:
        code = int(stop.code or 0)
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


HELLO = (
    'MODULE Hello\nPROC main()\n  TPWrite "hello";\n  TPWrite "n=" \\Num:=2;\nENDPROC\nENDMODULE\n'
)


def test_run_prints_pendant_and_exits_0(tmp_path: Path, capsys) -> None:
    code, out, err = cli(["run", write(tmp_path, "h.mod", HELLO), "--home", tmp_path], capsys)
    assert (code, out, err) == (0, "hello\nn=2\n", "")


def test_run_rapid_error_exits_1(tmp_path: Path, capsys) -> None:
    src = (
        'MODULE E\nPROC main()\n  VAR num z;\n  TPWrite "before";\n  z := 1 / z;\nENDPROC\n'
        "ENDMODULE\n"
    )
    path = write(tmp_path, "e.mod", src)
    code, out, err = cli(["run", path], capsys)
    assert code == 1 and out == "before\n"
    assert re.fullmatch(rf"ERR_DIVZERO \(\d+\): .+ at {re.escape(str(path))}:5\n", err), err


def test_run_unhandled_raise_exits_1(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "r.mod", "MODULE R\nPROC main()\n  RAISE 12;\nENDPROC\nENDMODULE\n")
    code, out, err = cli(["run", path], capsys)
    assert code == 1 and out == ""
    assert err.startswith("error 12 (12): ") and err.rstrip().endswith(f"at {path}:3")


def test_run_check_error_exits_2(tmp_path: Path, capsys) -> None:
    path = write(
        tmp_path, "c.mod", "MODULE C\nPROC main()\n  x := 1;\n  y := 2;\nENDPROC\nENDMODULE\n"
    )
    code, out, err = cli(["run", path], capsys)
    assert code == 2 and out == ""
    assert err.splitlines() == [
        f"{path}:3:3: undeclared name 'x'",
        f"{path}:4:3: undeclared name 'y'",
    ]


def test_run_syntax_error_exits_2(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "s.mod", 'MODULE S\nPROC main()\n  TPWrite "a"\nENDPROC\nENDMODULE\n')
    code, out, err = cli(["run", path], capsys)
    assert code == 2 and out == ""
    assert err.startswith(f"{path}:4:1: unexpected 'ENDPROC', expected ")


def test_run_missing_file_exits_2(tmp_path: Path, capsys) -> None:
    code, _, err = cli(["run", tmp_path / "nope.mod"], capsys)
    assert code == 2 and "no such file" in err


def test_run_stats_last_line(tmp_path: Path, capsys) -> None:
    src = (
        "MODULE L\nVAR num x;\nPROC main()\n  FOR i FROM 1 TO 10 DO\n    x := x + 1;\n"
        '    x := x + 1;\n  ENDFOR\n  TPWrite "x" \\Num:=x;\nENDPROC\nENDMODULE\n'
    )
    code, out, err = cli(["run", write(tmp_path, "l.mod", src), "--stats"], capsys)
    assert code == 0 and out == "x20\n"
    assert err.splitlines()[-1] == "statements: 22"


def test_run_stats_after_error(tmp_path: Path, capsys) -> None:
    src = "MODULE E\nPROC main()\n  TPErase;\n  RAISE 3;\nENDPROC\nENDMODULE\n"
    code, _, err = cli(["run", write(tmp_path, "e.mod", src), "--stats"], capsys)
    lines = err.splitlines()
    assert code == 1 and lines[0].startswith("error 3") and lines[-1] == "statements: 2"


def test_run_answers(tmp_path: Path, capsys) -> None:
    src = (
        "MODULE A\nPROC main()\n  VAR num k;\n  VAR num n;\n"
        '  TPReadFK k, "Pick", "A", "B", stEmpty, stEmpty, stEmpty;\n'
        '  TPReadNum n, "Number?";\n  TPWrite "k=" \\Num:=k;\n  TPWrite "n=" \\Num:=n;\n'
        "ENDPROC\nENDMODULE\n"
    )
    path = write(tmp_path, "a.mod", src)
    answers = write(tmp_path, "answers.txt", "2\n-1.5\n")
    code, out, err = cli(["run", path, "--answers", answers], capsys)
    assert (code, out, err) == (0, "k=2\nn=-1.5\n", "")
    code, out, err = cli(["run", path], capsys)
    assert code == 1 and err.startswith("ERR_TP_NO_CLIENT")


def test_run_main_option(tmp_path: Path, capsys) -> None:
    src = (
        'MODULE M\nPROC main()\n  TPWrite "main";\nENDPROC\nPROC other()\n  TPWrite "other";\n'
        "ENDPROC\nENDMODULE\n"
    )
    path = write(tmp_path, "m.mod", src)
    assert cli(["run", path, "--main", "other"], capsys)[:2] == (0, "other\n")
    assert cli(["run", path], capsys)[:2] == (0, "main\n")
    code, _, err = cli(["run", path, "--main", "absent"], capsys)
    assert code == 1 and err.startswith("ERR_REFUNKPRC")


def test_run_directory_is_one_task(tmp_path: Path, capsys) -> None:
    task = tmp_path / "task"
    task.mkdir()
    write(
        task,
        "lib.sys",
        'MODULE Lib (SYSMODULE)\nPROC Greet()\n  TPWrite "lib";\nENDPROC\nENDMODULE\n',
    )
    write(task, "main.mod", "MODULE Main\nPROC main()\n  Greet;\nENDPROC\nENDMODULE\n")
    write(task, "notes.txt", "not RAPID")
    assert cli(["run", task], capsys)[:2] == (0, "lib\n")


def test_run_exit_and_home(tmp_path: Path, capsys) -> None:
    home = tmp_path / "home"
    src = (
        'MODULE F\nPROC main()\n  VAR iodev f;\n  Open "HOME:/out.txt", f \\Write;\n'
        '  Write f, "x";\n  Close f;\n  EXIT;\n  TPWrite "not reached";\nENDPROC\nENDMODULE\n'
    )
    code, out, _ = cli(["run", write(tmp_path, "f.mod", src), "--home", home], capsys)
    assert (code, out) == (0, "")
    assert (home / "out.txt").read_text() == "x\n"


def test_check_directory_ok(tmp_path: Path, capsys) -> None:
    task = tmp_path / "good"
    task.mkdir()
    write(task, "a.mod", HELLO)
    write(task, "b.sys", "MODULE B (SYSMODULE, NOSTEPIN)\nENDMODULE\n")
    code, out, err = cli(["check", task], capsys)
    assert code == 0 and err == ""
    assert out == f"{task}: 2 module(s), no problems\n"


def test_check_reports_every_problem(tmp_path: Path, capsys) -> None:
    task = tmp_path / "bad"
    task.mkdir()
    a = write(
        task,
        "a.mod",
        "MODULE A\nVAR num g;\nPROC main()\n  undefined := 1;\n  RETRY;\nENDPROC\nENDMODULE\n",
    )
    b = write(
        task, "b.mod", 'MODULE B\nVAR num g;\nPROC p()\n\tTPWrite "caf\xe9";\nENDPROC\nENDMODULE\n'
    )
    code, out, err = cli(["check", task], capsys)
    assert code != 0 and out == ""
    assert err.splitlines() == [
        f"{a}:4:3: undeclared name 'undefined'",
        f"{a}:5:3: RETRY is allowed only in an ERROR handler",
        f"{b}:2:9: duplicate declaration of 'g'",
        f"{b}:4:1: tab character (use spaces)",
        f"{b}:4:14: non-ASCII character U+00E9",
    ]


def test_check_syntax_errors_of_all_files(tmp_path: Path, capsys) -> None:
    task = tmp_path / "syntax"
    task.mkdir()
    a = write(task, "a.mod", "MODULE A\n  VAR num ;\nENDMODULE\n")
    b = write(task, "b.mod", "MODULE B\nPROC p()\n  x := 1 +;\nENDPROC\nENDMODULE\n")
    code, _, err = cli(["check", task], capsys)
    lines = err.splitlines()
    assert code == 2 and len(lines) == 2
    assert lines[0].startswith(f"{a}:2:11: ") and lines[1].startswith(f"{b}:3:11: ")


def test_check_several_directories_are_separate_tasks(tmp_path: Path, capsys) -> None:
    good, bad = tmp_path / "good", tmp_path / "bad"
    good.mkdir()
    bad.mkdir()
    write(good, "good.mod", HELLO)
    b = write(bad, "bad.mod", "MODULE Bad\nPROC main()\n  x := 1;\nENDPROC\nENDMODULE\n")
    code, out, err = cli(["check", good, bad], capsys)
    assert code == 2
    assert out == f"{good}: 1 module(s), no problems\n"
    assert err == f"{b}:3:3: undeclared name 'x'\n"


def test_check_files_named_together_form_one_task(tmp_path: Path, capsys) -> None:
    lib = write(tmp_path, "lib.mod", "MODULE Lib\nPROC Greet()\nENDPROC\nENDMODULE\n")
    user = write(tmp_path, "user.mod", "MODULE User\nPROC main()\n  Greet;\nENDPROC\nENDMODULE\n")
    code, out, err = cli(["check", lib, user], capsys)
    assert (code, err) == (0, "") and "2 module(s), no problems" in out
    code, _, err = cli(["check", user], capsys)
    assert code == 2 and err == f"{user}:3:3: unknown procedure 'Greet'\n"


def test_check_missing_and_empty(tmp_path: Path, capsys) -> None:
    code, _, err = cli(["check", tmp_path / "missing.mod"], capsys)
    assert code == 2 and "no such file" in err
    empty = tmp_path / "empty"
    empty.mkdir()
    code, out, _ = cli(["check", empty], capsys)
    assert code == 0 and "no RAPID modules" in out


def test_usage_error_exits_2(capsys) -> None:
    code, _, err = cli(["frobnicate"], capsys)
    assert code == 2 and "usage" in err


def test_probe_json_reports_every_sphere_of_the_scenario(capsys) -> None:
    import json

    code, out, _ = cli(["probe", "--scenario", "ideal", "--points", "6", "--json"], capsys)
    assert code == 0
    run = json.loads(out)
    assert set(run) == {"mode", "spheres", "cycle_time_s"} and run["cycle_time_s"] > 0
    assert run["mode"] == DEFAULT_MODE == "soft"
    (sphere,) = run["spheres"]
    keys = {"name", "true_centre", "fitted_centre", "error_mm", "radius", "touches"}
    assert set(sphere) == keys
    assert sphere["name"] == "S1" and sphere["error_mm"] < 1e-3
    assert sphere["radius"] == pytest.approx(15.0, abs=1e-3)
    assert len(sphere["touches"]) == 6


def _probe_json(capsys, *extra: str) -> dict:
    import json

    argv = ["probe", "--scenario", "thesis-irb1600id", "--seed", "3", "--json", *extra]
    code, out, err = cli(argv, capsys)
    assert (code, err) == (0, ""), err
    return json.loads(out)


def test_probe_modes_run_and_say_which(capsys) -> None:
    """Every mode probes the thesis cell; the JSON and the table name the mode; zero-force and
    contact land nearer the true centre than the soft push (0.5 mm off: docs/probing.md)."""
    errors = {}
    for mode in MODES:
        run = _probe_json(capsys, "--mode", mode)
        assert run["mode"] == mode
        errors[mode] = run["spheres"][0]["error_mm"]
        code, out, _ = cli(["probe", "--scenario", "thesis-irb1600id", "--mode", mode], capsys)
        assert code == 0 and out.splitlines()[0] == f"mode {mode}: {MODES[mode]}"
    assert errors["soft"] > 0.3
    assert errors["zero-force"] < 0.5 * errors["soft"]
    assert errors["contact"] < 0.5 * errors["soft"]


def test_probe_touches_show_what_each_mode_read(capsys) -> None:
    """soft reads once (first = second = the point); zero-force reads at two push depths, the
    deeper one further inside and with more servo lag, and returns neither; contact returns its
    measuring search's point."""
    by_mode = {m: _probe_json(capsys, "--mode", m)["spheres"][0]["touches"] for m in MODES}
    for t in by_mode["soft"]:
        assert t["first"] == t["second"] == t["contact"]
    for t in by_mode["zero-force"]:
        first, second, point = (np.array(t[k]) for k in ("first", "second", "contact"))
        assert np.linalg.norm(second - first) > 0.01
        assert min(np.linalg.norm(point - first), np.linalg.norm(point - second)) > 0.01
        assert abs(t["lag_second"]) > abs(t["lag_first"])
    for t in by_mode["contact"]:
        assert t["second"] == t["contact"]


def test_probe_contact_mode_needs_a_contact_di(tmp_path: Path, capsys) -> None:
    from spherecal.cell.scenario import PRESETS

    text = (PRESETS / "ideal.toml").read_text().replace('source = "contact"', 'source = "none"')
    scenario = write(tmp_path, "no-contact.toml", text)
    code, out, err = cli(["probe", "--scenario", scenario, "--mode", "contact"], capsys)
    assert (code, out) == (2, "")
    assert "no contact DI" in err and 'source = "contact"' in err
    assert cli(["probe", "--scenario", scenario, "--points", "4"], capsys)[0] == 0
    code, _, err = cli(["probe", "--scenario", "ideal", "--mode", "hard"], capsys)
    assert code == 2 and "argument --mode: invalid choice" in err


def test_probe_table_and_errors(capsys) -> None:
    code, out, _ = cli(["probe", "--scenario", "ideal", "--points", "4"], capsys)
    assert code == 0 and out.splitlines()[2].startswith("S1") and "cycle time" in out
    code, _, err = cli(["probe", "--scenario", "no-such-cell"], capsys)
    assert code == 2 and "ideal" in err


def test_probe_arguments_are_validated_before_running(capsys) -> None:
    """--points outside MIN_POINTS..SC_PRB_MAXPTS (read from scProbe.mod), a non-finite or
    out-of-range --start-angle and a negative --seed are usage errors (exit 2), never internal
    errors or a RAPID error from inside ProbeSphere."""
    assert max_points() == 100  # the RAPID constant, as docs/api.md documents Count's range
    bad = [
        ["--points", "3"],
        ["--points", str(max_points() + 1)],
        ["--start-angle", "nan"],
        ["--start-angle", "inf"],
        ["--start-angle", "1e39"],
        ["--start-angle", "361"],
        ["--seed", "-1"],
    ]
    for extra in bad:
        code, out, err = cli(["probe", "--scenario", "ideal", *extra], capsys)
        assert code == 2 and f"argument {extra[0]}" in err and out == "", extra
    code, out, _ = cli(
        ["probe", "--scenario", "ideal", "--points", "4", "--start-angle", "-360"], capsys
    )
    assert code == 0 and out.splitlines()[2].startswith("S1")


def test_run_seed_must_not_be_negative(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "hello.mod", HELLO)
    code, _, err = cli(["run", path, "--seed", "-1"], capsys)
    assert code == 2 and "argument --seed" in err
    assert cli(["run", path, "--seed", "0"], capsys)[0] == 0


def test_run_entry_with_parameters_is_a_located_rapid_error(tmp_path: Path, capsys) -> None:
    src = 'MODULE M\nPROC P(num a)\n  TPWrite "ran";\nENDPROC\nENDMODULE\n'
    path = write(tmp_path, "p.mod", src)
    code, out, err = cli(["run", path, "--main", "P"], capsys)
    assert code == 1 and out == ""
    assert err.startswith("ERR_REFUNKPRC") and "needs a" in err and f"{path}:2" in err


def test_run_directory_without_modules(tmp_path: Path, capsys) -> None:
    """An empty task says so as check does; a directory named like a module is not one."""
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "x.mod").mkdir()
    code, out, err = cli(["run", empty], capsys)
    assert (code, out) == (2, "") and err == f"{empty}: no RAPID modules\n"
    code, out, _ = cli(["check", empty], capsys)
    assert code == 0 and out == f"{empty}: no RAPID modules\n"


FIT = 'MODULE FitApi\nPROC FitSphere()\n  TPWrite "fit";\nENDPROC\nENDMODULE\n'
MAX = 'MODULE Big\nPROC main()\n  TPWrite "" \\Num:=Max(1, 2);\n  FitSphere;\nENDPROC\nENDMODULE\n'


def test_check_robotware_option_picks_the_versions(tmp_path: Path, capsys) -> None:
    fit, big = write(tmp_path, "fit.mod", FIT), write(tmp_path, "big.mod", MAX)
    hides = f"{fit}:2:6: routine 'FitSphere' hides RobotWare's FitSphere (from 7.0)"
    max_ = f"{big}:3:20: Max exists only from RobotWare 6.10, not on all of "
    code, _, err = cli(["check", fit, big], capsys)
    assert code == 2 and err.splitlines() == [max_ + "RobotWare 6 and 7", hides]
    code, _, err = cli(["check", "--robotware", "6", fit, big], capsys)
    assert code == 2 and err.splitlines() == [max_ + "RobotWare 6"]
    code, _, err = cli(["check", "--robotware", "7", fit, big], capsys)
    assert code == 2 and err.splitlines() == [hides]
    code, _, err = cli(["check", "--robotware", "8", fit], capsys)
    assert code == 2 and "invalid choice" in err


def test_run_prints_warnings_and_runs(tmp_path: Path, capsys) -> None:
    fit, big = write(tmp_path, "fit.mod", FIT), write(tmp_path, "big.mod", MAX)
    code, out, err = cli(["run", fit, big], capsys)
    assert code == 0 and out == "2\nfit\n"
    assert err.splitlines() == [
        f"{big}:3:20: warning: Max exists only from RobotWare 6.10, not on all of "
        "RobotWare 6 and 7",
        f"{fit}:2:6: warning: routine 'FitSphere' hides RobotWare's FitSphere (from 7.0)",
    ]


def test_scenario_start_joints_outside_the_range_is_a_scenario_error(
    tmp_path: Path, capsys
) -> None:
    """probe and run --scenario report the reader's error (exit 2), not a cell internal error."""
    from spherecal.cell.scenario import PRESETS

    text = re.sub(
        r"start_joints = \[[^\]]*\]",
        "start_joints = [0, 0, 0, 0, 136, 0]",
        (PRESETS / "ideal.toml").read_text(),
    )
    scenario = write(tmp_path, "bad.toml", text)
    hello = write(tmp_path, "hello.mod", HELLO)
    for argv in (["probe", "--scenario", scenario], ["run", hello, "--scenario", scenario]):
        code, _, err = cli(argv, capsys)
        assert code == 2 and "robot.start_joints': outside the working range" in err, argv


def test_tcp_json_reports_the_true_and_the_calibrated_tcp(capsys) -> None:
    import json

    argv = ["tcp", "--scenario", "ideal", "--poses", "4", "--method", "cup", "--json"]
    code, out, _ = cli(argv, capsys)
    assert code == 0
    tcp = json.loads(out)["tcp"]
    assert {"true", "calibrated", "error_mm", "mean_residual_mm", "max_residual_mm"} <= set(tcp)
    assert tcp["true"] == [43.0, -0.17, 320.227] and tcp["error_mm"] < 0.01
    assert len(tcp["sigma_mm"]) == 3 and tcp["poses"] == 4 and tcp["method"] == "cup"


def test_tcp_table_says_what_its_rows_and_columns_are(capsys) -> None:
    code, out, _ = cli(["tcp", "--scenario", "ideal", "--poses", "3"], capsys)
    lines = out.splitlines()
    assert code == 0 and "flange (tool0) frame" in lines[0] and "method sphere" in lines[0]
    assert lines[1].split() == ["x", "y", "z"]
    calibrated = next(line for line in lines if line.startswith("calibrated "))
    assert [float(v) for v in calibrated.split()[1:]] == pytest.approx(
        [43.0, -0.17, 320.227], abs=0.01
    )
    assert "error to the true TCP" in out and "cycle time" in out


def test_tcp_arguments_are_validated_before_running(capsys) -> None:
    """--poses outside 3..SC_TCP_MAXPOSES and --tilt outside MIN_TILT..SC_TCP_MAXTILT (the
    maxima read from TcpCalib.mod), a bad --method and a negative --seed are usage errors
    (exit 2)."""
    from spherecal.tcpcal import max_poses, max_tilt

    bad = [
        ["--poses", "2"],
        ["--poses", str(max_poses() + 1)],
        ["--poses", "4.5"],
        ["--tilt", "0"],
        ["--tilt", "9.9"],
        ["--tilt", "nan"],
        ["--tilt", str(max_tilt() + 1)],
        ["--method", "pivot"],
        ["--seed", "-1"],
    ]
    for extra in bad:
        code, out, err = cli(["tcp", "--scenario", "ideal", *extra], capsys)
        assert code == 2 and f"argument {extra[0]}" in err and out == "", extra


def test_tcp_tilt_limit_says_why(capsys) -> None:
    """The smallest --tilt runs (both methods); the message below it gives the reason."""
    from spherecal.tcpcal import MIN_TILT

    for method in ("cup", "sphere"):
        argv = ["tcp", "--scenario", "ideal", "--poses", "3", "--method", method]
        code, _, err = cli([*argv, "--tilt", str(MIN_TILT)], capsys)
        assert (code, err) == (0, ""), method
    code, _, err = cli(["tcp", "--scenario", "ideal", "--tilt", "5"], capsys)
    assert code == 2 and "coarse pass tilts by half of it" in err and "ERR_SC_RANKDEF" in err


def test_tcp_rapid_error_is_located_and_exits_1(capsys, monkeypatch) -> None:
    """A start taught 40 mm beside the cup: the push meets nothing (ERR_SC_NOCONTACT), reported
    where TcpCalib.mod raised it."""
    import numpy as np
    import spherecal.tcpcal as tcpcal

    beside = tcpcal.above
    monkeypatch.setattr(tcpcal, "above", lambda p, h: beside(p, h) + np.array([40.0, 0.0, 0.0]))
    code, out, err = cli(["tcp", "--scenario", "ideal", "--poses", "3", "--method", "cup"], capsys)
    assert code == 1 and out == ""
    assert re.fullmatch(r".*TcpCalib\.mod:\d+:\d+: ERR_SC_NOCONTACT \(\d+\): .+\n", err), err


def ideal_without(table: str) -> str:
    """The ideal preset's text without ``table`` (a header such as ``[cup]``): the header and
    its lines up to the next table."""
    from spherecal.cell.scenario import PRESETS

    text = (PRESETS / "ideal.toml").read_text()
    less = re.sub(re.escape(table) + r"\n(?:(?!\[).*\n)*", "", text)
    assert table in text and table not in less
    return less


def test_tcp_without_a_cup_is_a_scenario_error(tmp_path: Path, capsys) -> None:
    cupless = ideal_without("[cup]")
    assert "half_angle_deg" not in cupless
    scenario = write(tmp_path, "nocup.toml", cupless)
    code, _, err = cli(["tcp", "--scenario", scenario, "--poses", "3", "--method", "cup"], capsys)
    assert code == 2 and "no [cup]" in err


def test_tcp_without_a_sphere_is_a_scenario_error(tmp_path: Path, capsys) -> None:
    """The default method (sphere) on a scenario with no [[spheres]]: the reader's error."""
    scenario = write(tmp_path, "nosphere.toml", ideal_without("[[spheres]]"))
    code, out, err = cli(["tcp", "--scenario", scenario, "--poses", "3"], capsys)
    assert (code, out) == (2, "") and "no [[spheres]]: use --method cup" in err, err


@pytest.mark.parametrize(
    ("method", "old", "new", "target"),
    [
        ("cup", "centre = [250.0, 800.0, 250.0]", "centre = [2500.0, 800.0, 250.0]", "[cup]"),
        ("sphere", "centre = [0.0, 800.0, 300.0]", "centre = [0.0, 2800.0, 300.0]", "S1"),
    ],
)
def test_tcp_target_out_of_reach_is_a_scenario_error(
    tmp_path: Path, capsys, method: str, old: str, new: str, target: str
) -> None:
    """A cup or sphere the robot cannot be jogged to: the scenario's fault (exit 2), naming it
    and the cell's error, not an internal error."""
    from spherecal.cell.scenario import PRESETS

    text = (PRESETS / "ideal.toml").read_text()
    assert old in text
    scenario = write(tmp_path, "far.toml", text.replace(old, new))
    argv = ["tcp", "--scenario", scenario, "--poses", "3", "--method", method]
    code, out, err = cli(argv, capsys)
    assert (code, out) == (2, "") and "internal error" not in err
    assert f"{target} cannot be taught by jogging (ERR_OUTSIDE_REACH" in err, err


# ----------------------------------------------------------------------------- spherecal demo


def fixture_text(old: str, new: str) -> str:
    """The default scenario's file with one line replaced."""
    from spherecal.cell.scenario import PRESETS

    text = (PRESETS / "fixture-irb1600id.toml").read_text()
    assert old in text
    return text.replace(old, new)


def test_demo_prints_the_dialogue_and_summary_and_writes_the_report(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    code, text, err = cli(["demo", "--out", out], capsys)  # the default scenario and seed
    assert (code, err) == (0, "")
    lines = text.splitlines()
    assert "+-- answer: resOK" in lines and "Sphere 4 of 4: probing" in lines
    assert sum(line.startswith("goal ") for line in lines) == 3
    written = [line.removeprefix("wrote ") for line in lines if line.startswith("wrote ")]
    names = ["report.json", "spheres.png", "residuals.png", "correction.png"]
    assert written == [str(out / n) for n in names]
    assert all((out / n).stat().st_size > 0 for n in names)
    assert sorted(p.name for p in (out / "home").rglob("*.csv")) == ["SC_20260101_080000.csv"]


def test_demo_rapid_error_exits_1_with_its_place(tmp_path: Path, capsys) -> None:
    """The fixture 40 mm from its CAD place: the coarse touches find no sphere; the RAPID
    error as file:line:col: NAME (errno): message, exit 1."""
    old = "actual = { pos = [2.4, 798.4, 151.0]"
    scenario = write(
        tmp_path, "far.toml", fixture_text(old, "actual = { pos = [2.4, 758.4, 151.0]")
    )
    code, _, err = cli(["demo", "--scenario", scenario, "--out", tmp_path / "o"], capsys)
    assert code == 1
    assert re.fullmatch(r"\S+\.mod:\d+:\d+: ERR_SC_\w+ \(\d+\): .+\n", err), err


def test_demo_needs_a_fixture(tmp_path: Path, capsys) -> None:
    code, out, err = cli(["demo", "--scenario", "thesis-irb1600id", "--out", tmp_path], capsys)
    assert (code, out) == (2, "") and "no [fixture]: the demo calibrates one" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--scenario", "no-such-preset"], "no scenario preset 'no-such-preset'"),
        (["--seed", "-1"], "a seed is an integer >= 0"),
    ],
)
def test_demo_argument_errors_exit_2(tmp_path: Path, capsys, argv: list[str], message: str) -> None:
    code, out, err = cli(["demo", *argv, "--out", tmp_path], capsys)
    assert (code, out) == (2, "") and message in err, err


def test_demo_without_matplotlib_writes_the_report_and_says_what_to_install(
    tmp_path: Path, capsys, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The plots are the one part needing the demo extra; the run and report.json stand."""
    import spherecal.cli as cli_module

    def no_matplotlib(run: object, out: Path) -> list[Path]:
        raise ImportError("No module named 'matplotlib'")

    monkeypatch.setattr(cli_module, "run_demo", lambda *a, **k: "run")
    monkeypatch.setattr(cli_module, "summary", lambda run: f"summary of {run}")
    monkeypatch.setattr(cli_module, "write_report", lambda run, out: out / "report.json")
    monkeypatch.setattr(cli_module, "write_plots", no_matplotlib)
    code, out, err = cli(["demo", "--out", tmp_path], capsys)
    assert code == 2 and out == f"summary of run\nwrote {tmp_path / 'report.json'}\n"
    assert "pip install 'spherecal[demo]'" in err


def test_version_is_the_package_and_the_rapid_librarys(capsys) -> None:
    """--version prints pyproject.toml's version, which SC_VERSION of scFlow.mod equals."""
    code, out, err = cli(["--version"], capsys)
    with (Path(__file__).parents[1] / "pyproject.toml").open("rb") as f:
        home = tomllib.load(f)["project"]["version"]
    assert (code, out, err) == (0, f"spherecal {home}\n", "")
    assert __version__ == home == rapid_string("scFlow.mod", "SC_VERSION")


def examples(help_text: str) -> list[list[str]]:
    """The command lines (argv without the program) under the help's "example:"."""
    lines = help_text.split("\nexample:\n", 1)[1].splitlines()
    argvs = [shlex.split(line) for line in lines if line.strip()]
    prefixes = (["spherecal"], ["python", "-m", "spherecal"])
    assert all(any(a[: len(p)] == p for p in prefixes) for a in argvs), argvs
    return [a[a.index("spherecal") + 1 :] for a in argvs]


@pytest.mark.parametrize("command", [[], ["check"], ["run"], ["probe"], ["tcp"], ["demo"], ["fit"]])
def test_every_help_shows_an_example_that_parses(command: list[str], capsys) -> None:
    code, out, err = cli([*command, "--help"], capsys)
    assert (code, err) == (0, "")
    argvs = examples(out)
    assert argvs
    for argv in argvs:
        args = build_parser().parse_args(argv)
        assert not command or args.command == command[0], argv


def test_fit_checks_a_flow_log_and_plots(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from spherecal.demo import run_demo

    run_demo(seed=1, out=tmp_path)
    (log,) = (tmp_path / "home" / "SphereCal").glob("SC_*.csv")
    assert main(["fit", str(log), "--plot", str(tmp_path / "p.png")]) == 0
    out = capsys.readouterr().out
    assert "all within tolerance: 26 lines, 0 failed" in out
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    log.write_text(log.read_text().replace("end,OK,", "end,OK,x"))
    assert main(["fit", str(log)]) == 2
    assert ": not a number: 'x" in capsys.readouterr().err


def test_fit_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fit", str(tmp_path / "no.csv")]) == 2
    assert capsys.readouterr().err == f"{tmp_path / 'no.csv'}: no such file\n"


def test_fit_a_failed_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from spherecal.demo import run_demo

    run_demo(seed=1, out=tmp_path)
    (log,) = (tmp_path / "home" / "SphereCal").glob("SC_*.csv")
    rows = log.read_text().split("\n")
    k = next(i for i, r in enumerate(rows) if r.startswith("sphere,S3,"))
    log.write_text("\n".join([*rows[:k], "end,ERROR,ERR_SC_NOCONTACT,sphere 3", ""]))
    assert main(["fit", str(log)]) == 2
    out, err = capsys.readouterr()
    assert "all within tolerance: 8 lines, 0 failed" in out
    assert err == f"{log}:{k + 1}: the run failed (ERROR): ERR_SC_NOCONTACT in phase sphere 3\n"
