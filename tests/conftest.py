"""Test-wide settings, and the rotation and pivot-matrix helpers of the TCP tests.

Property tests run derandomized by default, so that CI sees the same examples on every run and
a red build always reproduces. `HYPOTHESIS_PROFILE=explore make test` searches afresh with more
examples (do that when changing the mathematics).

Test modules import the helpers relatively (``from .conftest import rz``, deeper ``...``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
from hypothesis import settings
from spherecal.cell.transforms import rot_axis

settings.register_profile("repeatable", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", max_examples=500, database=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "repeatable"))


def rz(deg: float) -> np.ndarray:
    """Rotation about z by ``deg`` degrees (3 x 3)."""
    return rot_axis(2, np.radians(deg))[:3, :3]


def ry(deg: float) -> np.ndarray:
    """Rotation about y by ``deg`` degrees (3 x 3)."""
    return rot_axis(1, np.radians(deg))[:3, :3]


def tilt_turn(tilt: float, azimuth: float, spin: float = 0.0) -> np.ndarray:
    """The z axis tilted by ``tilt`` towards ``azimuth``, then spun so that the net turn about z
    is ``spin`` (degrees): the pattern of a TCP calibration about a fixed point."""
    return rz(azimuth) @ ry(tilt) @ rz(spin - azimuth)


def pivot_matrix(rotations: np.ndarray) -> np.ndarray:
    """The pivot system matrix ``[R_i  -I]`` stacked (3N x 6), built independently of
    spherecal.tcp."""
    rows = [np.hstack((r, -np.eye(3))) for r in rotations]
    return np.vstack(rows)


def tcp_gains(rotations: np.ndarray) -> np.ndarray:
    """sqrt of the TCP diagonal of ``(A^T A)^-1`` (numpy's inv): mm of TCP per mm of scatter."""
    a = pivot_matrix(rotations)
    return np.sqrt(np.diag(np.linalg.inv(a.T @ a))[:3])


def api_example(section: str) -> str:
    """The last RAPID module shown in docs/api.md's section ``section`` (its heading text)."""
    doc = (Path(__file__).resolve().parents[1] / "docs" / "api.md").read_text(encoding="utf-8")
    text = doc.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```\n(MODULE .*?ENDMODULE\n)```", text, re.S)
    assert blocks, section
    return blocks[-1]
