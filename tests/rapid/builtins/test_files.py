"""File built-ins: ReadStr's \\RemoveCR on lines that end in CR LF."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

Runner = Callable[..., Any]  # the run_main fixture (conftest.py)

READ_TWO_LINES = """
    Open "HOME:crlf.txt", f \\Read;
    sFirst := ReadStr(f{first});
    sSecond := ReadStr(f{second});
    Close f;
    TPWrite "" \\Num:=StrLen(sFirst);
    TPWrite StrPart(sFirst, 1, 2);
    TPWrite "" \\Num:=StrLen(sSecond);
    TPWrite StrPart(sSecond, 1, 2);"""
DECLS = "VAR iodev f;\nVAR string sFirst;\nVAR string sSecond;"


def read_two_lines(
    run_main: Runner, home: Path, first: str, second: str, text: bytes = b"ab\r\ncd\r\n"
) -> list[str]:
    (home / "crlf.txt").write_bytes(text)
    body = READ_TWO_LINES.format(first=first, second=second)
    outcome = run_main(body, DECLS, home=home)
    assert outcome.error is None
    return outcome.lines


def test_readstr_removecr_drops_the_trailing_cr(run_main: Runner, tmp_path: Path) -> None:
    lines = read_two_lines(run_main, tmp_path, " \\RemoveCR", " \\RemoveCR")
    assert lines == ["2", "ab", "2", "cd"]


def test_readstr_without_removecr_keeps_the_cr(run_main: Runner, tmp_path: Path) -> None:
    lines = read_two_lines(run_main, tmp_path, "", " \\RemoveCR")
    assert lines == ["3", "ab", "2", "cd"]


def test_readstr_removecr_keeps_a_cr_inside_the_line(run_main: Runner, tmp_path: Path) -> None:
    # RW6-ref ReadStr: \RemoveCR removes the *trailing* carriage return of PC files
    lines = read_two_lines(run_main, tmp_path, " \\RemoveCR", "", b"a\rb\r\ncd\n")
    assert lines == ["3", "a\r", "2", "cd"]


def test_readstr_removecr_on_a_last_line_without_newline(run_main: Runner, tmp_path: Path) -> None:
    lines = read_two_lines(run_main, tmp_path, "", " \\RemoveCR", b"ab\ncd\r")
    assert lines == ["2", "ab", "2", "cd"]


def test_open_makes_no_directory_makedir_does(run_main: Runner, tmp_path: Path) -> None:
    """A controller's Open refuses a file in a missing directory; MakeDir makes it, and IsFile
    without a type switch tells whether a name exists (assumptions l)."""
    body = """
    TPWrite "" \\Bool:=IsFile("HOME:/logs");
    MakeDir "HOME:/logs";
    TPWrite "" \\Bool:=IsFile("HOME:/logs");
    TPWrite "" \\Bool:=IsFile("HOME:/logs" \\Directory);
    Open "HOME:/logs/a.txt", f \\Write;
    Close f;
    TPWrite "" \\Bool:=IsFile("HOME:/logs/a.txt" \\Directory);
    TPWrite "" \\Bool:=IsFile("HOME:/logs/a.txt" \\RegFile);"""
    outcome = run_main(body, "VAR iodev f;", home=tmp_path)
    assert outcome.error is None
    assert outcome.lines == ["FALSE", "TRUE", "TRUE", "FALSE", "TRUE"]
    assert (tmp_path / "logs" / "a.txt").is_file()


def test_open_in_a_missing_directory_is_err_fileopen(run_main: Runner, tmp_path: Path) -> None:
    outcome = run_main('Open "HOME:/none/a.txt", f \\Write;', "VAR iodev f;", home=tmp_path)
    assert outcome.error == "ERR_FILEOPEN"
    assert not (tmp_path / "none").exists()


def test_makedir_of_an_existing_name_and_isfile_of_a_missing_one(
    run_main: Runner, tmp_path: Path
) -> None:
    (tmp_path / "d").mkdir()
    outcome = run_main('MakeDir "HOME:/d";', "", home=tmp_path)
    assert outcome.error == "ERR_FILEEXIST"
    outcome = run_main('MakeDir "HOME:/x/y";', "", home=tmp_path)
    assert outcome.error == "ERR_FILEACC"
    body = 'TPWrite "" \\Bool:=IsFile("HOME:/gone" \\Directory);'
    outcome = run_main(body, "", home=tmp_path)
    assert outcome.error == "ERR_FILEACC"
