"""File built-ins on the controller's HOME: disk: Open, Write, Close, ReadStr, ReadNum, IsFile,
MakeDir."""

from __future__ import annotations

from typing import Any

from .. import textformat as T
from ..errcodes import FILE_CONSTS
from ..errors import rapid_error
from ..values import Ref, f32
from .context import BuiltinContext
from .registry import builtin, check_string, formatted_suffix


@builtin(
    "PROC Open(string Object \\string File, VAR iodev IODevice \\switch Read "
    "| switch Write | switch Append | switch Bin)"
)
def _open(
    ctx: BuiltinContext,
    obj: str,
    file: Any,
    dev: Ref,
    read: Any,
    write: Any,
    append: Any,
    binary: Any,
) -> None:
    mode = "a" if append else "r" if read else "w"
    dev.set(ctx.ctrl.files.open(obj, file, mode))


@builtin(
    "PROC Write(iodev IODevice, string String \\num Num | bool Bool | pos Pos "
    "| orient Orient | dnum Dnum \\switch NoNewLine)"
)
def _write(
    ctx: BuiltinContext,
    dev: Any,
    s: str,
    num: Any,
    flag: Any,
    pos: Any,
    orient: Any,
    dnum: Any,
    no_newline: Any,
) -> None:
    text = check_string(s + formatted_suffix(num, flag, pos, orient, dnum))
    ctx.ctrl.files.write(dev, text if no_newline else text + "\n")


@builtin("PROC Close(VAR iodev IODevice)")
def _close(ctx: BuiltinContext, dev: Ref) -> None:
    ctx.ctrl.files.close(dev.get())


@builtin(
    "FUNC string ReadStr(iodev IODevice \\string Delim \\switch RemoveCR "
    "\\switch DiscardHeaders \\num Time)"
)
def _readstr(
    ctx: BuiltinContext, dev: Any, delim: Any, remove_cr: Any, discard: Any, time: Any
) -> str:
    return ctx.ctrl.files.read_line(dev, delim, bool(remove_cr))


@builtin("FUNC num ReadNum(iodev IODevice \\string Delim \\num Time)")
def _readnum(ctx: BuiltinContext, dev: Any, delim: Any, time: Any) -> float:
    text = ctx.ctrl.files.read_line(dev, delim, True)
    if text == "EOF":
        return f32(float(FILE_CONSTS["EOF_NUM"]))
    value = T.parse_value(text.strip(), "num")
    if value is None:
        raise rapid_error("ERR_RCVDATA", f"'{text}' is not a number")
    return value


@builtin(
    "FUNC bool IsFile(string Path \\switch Directory | switch Fifo | switch RegFile "
    "| switch BlockSpecial | switch CharSpecial)"
)
def _isfile(
    ctx: BuiltinContext, path: str, directory: Any, fifo: Any, reg: Any, block: Any, char: Any
) -> bool:
    kind = ctx.ctrl.files.kind(path)
    if not (directory or fifo or reg or block or char):
        return kind is not None  # no type given: only whether it exists
    if kind is None:  # a type asked of nothing (assumptions l)
        raise rapid_error("ERR_FILEACC", f"'{path}' does not exist")
    return (bool(directory) and kind == "directory") or (bool(reg) and kind == "file")


@builtin("PROC MakeDir(string Path)")
def _makedir(ctx: BuiltinContext, path: str) -> None:
    ctx.ctrl.files.make_dir(path)
