"""``python -m spherecal`` (spherecal/__main__.py): the spherecal command."""

from __future__ import annotations

import subprocess
import sys

from spherecal import __version__


def test_python_m_spherecal_is_the_command() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "spherecal", "--version"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert (done.returncode, done.stdout, done.stderr) == (0, f"spherecal {__version__}\n", "")


def test_python_m_spherecal_passes_the_exit_status_on() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "spherecal", "check", "no-such.mod"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert (done.returncode, done.stdout) == (2, "")
    assert done.stderr == "no-such.mod: no such file\n"
