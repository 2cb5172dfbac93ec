"""The wheel ships the RAPID library: every ``rapid/**/*.mod`` lands in ``spherecal/library``,
and ``spherecal.probing`` imported from the unpacked wheel finds them there, not in the
checkout. (The full check, a fresh venv and ``spherecal probe``, is tools/install_check.sh.)"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = "spherecal/library"
# build from a copy without earlier build output: a stale egg-info would list the files itself
LEFTOVERS = shutil.ignore_patterns(".*", "build", "dist", "*.egg-info", "__pycache__")


def test_wheel_ships_the_rapid_library_where_probing_looks(tmp_path: Path) -> None:
    source = tmp_path / "checkout"
    shutil.copytree(ROOT, source, ignore=LEFTOVERS)
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(source)],
        check=True,
        capture_output=True,
        cwd=tmp_path,
        timeout=120,
    )
    (wheel,) = tmp_path.glob("spherecal-*.whl")
    expected = {p.relative_to(ROOT / "rapid").as_posix() for p in (ROOT / "rapid").rglob("*.mod")}
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        zf.extractall(tmp_path / "site")
    shipped = {n.removeprefix(SHIPPED + "/") for n in names if n.startswith(SHIPPED + "/")}
    assert expected and expected <= shipped
    assert "spherecal/programs/FixtureProgram.mod" in names  # the demo's offline program

    env = {k: v for k, v in os.environ.items() if k not in ("SPHERECAL_RAPID", "PYTHONPATH")}
    env["PYTHONPATH"] = str(tmp_path / "site")
    probe = (
        "import spherecal.probing as p; print(p.__file__); print(p.RAPID_DIR); "
        "print(all(f.is_file() for f in p.library_files()))"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=60,
        check=True,
    )
    module, rapid_dir, found = done.stdout.split("\n")[:3]
    assert Path(module).is_relative_to(tmp_path / "site")
    assert Path(rapid_dir) == tmp_path / "site" / SHIPPED
    assert found == "True"
