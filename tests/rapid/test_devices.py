"""The controller's devices (rapid/devices.py): the clock's arithmetic, the pendant's echo and
the HOME: disk, sandboxed to one directory."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from spherecal.rapid.controller import VirtualController
from spherecal.rapid.devices import Clock

from .conftest import Runner

# ---------------------------------------------------------------- clock


def test_starting_a_running_clock_or_stopping_a_stopped_one_changes_nothing() -> None:
    clock = Clock()
    clk = clock.new_clock()
    clock.start(clk)
    clock.now = 2.0
    clock.start(clk)  # keeps the start at 0
    clock.now = 3.0
    clock.stop(clk)
    clock.now = 5.0
    clock.stop(clk)  # adds nothing
    assert clock.read(clk, highres=False) == pytest.approx(3.0)


# ---------------------------------------------------------------- pendant


def test_tpwrite_echo_and_erase() -> None:
    seen: list[str] = []
    ctrl = VirtualController(echo=seen.append)
    prog = ctrl.load_sources(
        {
            "t.mod": 'MODULE M\nPROC main()\n  TPWrite "a";\n  TPErase;\n'
            '  TPWrite "b" \\Bool:=TRUE;\nENDPROC\nENDMODULE\n'
        }
    )
    prog.run()
    assert seen == ctrl.pendant.lines == ["a", "bTRUE"]
    assert ctrl.pendant.prompts == ["<erase>"]


# ---------------------------------------------------------------- files

READ = 'Open "{path}", f \\Read;\ns := ReadStr(f);\nTPWrite s;\nClose f;'
WRITE = 'Open "{path}", f \\Write;\nWrite f, "data";\nClose f;'
FILE_DECLS = "VAR iodev f;\nVAR string s;\n"


@pytest.fixture
def sandbox(tmp_path: Path) -> tuple[Path, Path]:
    home = tmp_path / "home"
    home.mkdir()
    secret = tmp_path / "secret.txt"
    secret.write_text("secret\n")
    return home, secret


def test_write_then_read_inside_home(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, _ = sandbox
    outcome = run_main(
        'MakeDir "HOME:/sub";\n'
        + WRITE.format(path="HOME:/sub/out.txt")
        + "\n"
        + READ.format(path="HOME:sub/out.txt"),
        FILE_DECLS,
        home=home,
    )
    assert outcome.error is None and outcome.ctrl.pendant.lines == ["data"]
    assert (home / "sub" / "out.txt").read_text() == "data\n"


def test_file_argument_and_dotdot_inside_home(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, _ = sandbox
    (home / "in.txt").write_text("line one\nline two\n")
    body = (
        'Open "HOME:", f \\File:="in.txt" \\Read;\ns := ReadStr(f);\nTPWrite s;\n'
        "s := ReadStr(f);\nTPWrite s;\ns := ReadStr(f);\nTPWrite s;\nClose f;\n"
        'Open "HOME:/a/../in.txt", f \\Read;\nTPWrite ReadStr(f);\nClose f;'
    )
    outcome = run_main(body, FILE_DECLS, home=home)
    assert outcome.error is None
    assert outcome.ctrl.pendant.lines == ["line one", "line two", "EOF", "line one"]


@pytest.mark.parametrize(
    "path",
    [
        "HOME:../x.txt",
        "HOME:/../x.txt",
        "HOME:/../../etc/passwd",
        "HOME:sub/../../x.txt",
        "/etc/passwd",
        "C:/x.txt",
        "TEMP:/x.txt",
        "x.txt",
        "HOME:../home/../secret.txt",
    ],
)
def test_escape_attempts_refused(run_main: Runner, sandbox: tuple[Path, Path], path: str) -> None:
    home, _ = sandbox
    for template in (READ, WRITE):
        outcome = run_main(template.format(path=path), FILE_DECLS, home=home)
        assert outcome.error == "ERR_FILEOPEN", (path, template)
        assert outcome.ctrl.pendant.lines == []
    assert sorted(p.name for p in home.parent.iterdir()) == ["home", "secret.txt"]
    assert list(home.iterdir()) == []


def test_escape_through_file_argument_refused(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, _ = sandbox
    outcome = run_main('Open "HOME:", f \\File:="../secret.txt" \\Read;', FILE_DECLS, home=home)
    assert outcome.error == "ERR_FILEOPEN"
    outcome = run_main(
        'Open "HOME:/sub", f \\File:="../../out.txt" \\Write;', FILE_DECLS, home=home
    )
    assert outcome.error == "ERR_FILEOPEN"
    assert not (home.parent / "out.txt").exists()


def test_nul_in_a_file_name_refused(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    """A NUL (RAPID "\\00") in the name is ERR_FILEOPEN, not an internal error."""
    home, _ = sandbox
    for body in ('Open "HOME:", f \\File:="a\\00b.txt" \\Write;', 'Open "HOME:a\\00b", f \\Read;'):
        outcome = run_main(body, FILE_DECLS, home=home)
        assert outcome.error == "ERR_FILEOPEN", body
    assert list(home.iterdir()) == []


def test_symlinks_out_of_home_refused(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, secret = sandbox
    try:
        os.symlink(secret, home / "link.txt")
        os.symlink(secret.parent, home / "outside", target_is_directory=True)
    except OSError:  # pragma: no cover - a file system without symlinks
        pytest.fail("cannot create symlinks in the temporary directory")
    for path in ("HOME:link.txt", "HOME:/outside/secret.txt"):
        outcome = run_main(READ.format(path=path), FILE_DECLS, home=home)
        assert outcome.error == "ERR_FILEOPEN" and outcome.ctrl.pendant.lines == [], path
    outcome = run_main(WRITE.format(path="HOME:outside/new.txt"), FILE_DECLS, home=home)
    assert outcome.error == "ERR_FILEOPEN"
    assert secret.read_text() == "secret\n"
    assert not (secret.parent / "new.txt").exists()


def test_symlink_inside_home_allowed(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, _ = sandbox
    (home / "real.txt").write_text("inside\n")
    os.symlink(home / "real.txt", home / "alias.txt")
    outcome = run_main(READ.format(path="HOME:alias.txt"), FILE_DECLS, home=home)
    assert outcome.error is None and outcome.ctrl.pendant.lines == ["inside"]


def test_read_missing_file(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, _ = sandbox
    outcome = run_main(READ.format(path="HOME:missing.txt"), FILE_DECLS, home=home)
    assert outcome.error == "ERR_FILEOPEN"


def test_wrong_access_mode(run_main: Runner, sandbox: tuple[Path, Path]) -> None:
    home, _ = sandbox
    (home / "r.txt").write_text("x\n")
    outcome = run_main('Open "HOME:r.txt", f \\Read;\nWrite f, "no";', FILE_DECLS, home=home)
    assert outcome.error == "ERR_FILEACC"
    outcome = run_main("s := ReadStr(f);", FILE_DECLS, home=home)
    assert outcome.error == "ERR_FILEACC"
