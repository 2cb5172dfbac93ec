"""The RAPID library (``rapid/``) as the Python side sees it: where it is, and its constants.

A limit that the RAPID code enforces has its one home in the RAPID module; the Python reference
reads the literal from the module's source instead of copying it.
"""

from __future__ import annotations

import os
from functools import cache
from importlib import resources
from pathlib import Path

from .rapid.ast import Aggregate, Expr, NumLit, StrLit, UnOp
from .rapid.parser import parse_module


def _rapid_dir() -> Path:
    """The RAPID library: shipped in the package (``spherecal/library``, see setup.py), or the
    checkout's ``rapid/`` when running from the source tree (an editable install)."""
    shipped = Path(str(resources.files("spherecal") / "library"))
    return shipped if shipped.is_dir() else Path(__file__).resolve().parents[2] / "rapid"


RAPID_DIR = Path(os.environ.get("SPHERECAL_RAPID") or _rapid_dir())


@cache
def _initial(file: str, name: str) -> Expr | None:
    """The initial value of the data ``name`` declared at module level in ``RAPID_DIR/file``."""
    path = RAPID_DIR / file
    module = parse_module(path.read_text(encoding="latin-1"), path.stem)
    (decl,) = (d for d in module.data if d.name == name)
    return decl.init


def _num(expr: Expr | None, what: str) -> float:
    """A num literal, optionally negated."""
    if isinstance(expr, NumLit):
        return float(expr.value)
    if isinstance(expr, UnOp) and expr.op == "-" and isinstance(expr.operand, NumLit):
        return -float(expr.operand.value)
    raise ValueError(f"{what} is not a num literal")


def rapid_num(file: str, name: str) -> float:
    """The num literal that initialises ``name`` in the library module ``file``."""
    return _num(_initial(file, name), f"{file}: {name}")


def rapid_nums(file: str, name: str) -> tuple[float, ...]:
    """The array literal of nums that initialises ``name`` in the library module ``file``."""
    init = _initial(file, name)
    if not isinstance(init, Aggregate):
        raise ValueError(f"{file}: {name} is not an array literal")
    return tuple(_num(item, f"{file}: {name}") for item in init.items)


def rapid_string(file: str, name: str) -> str:
    """The string literal that initialises ``name`` in the library module ``file``."""
    init = _initial(file, name)
    if not isinstance(init, StrLit):
        raise ValueError(f"{file}: {name} is not a string literal")
    return init.value
