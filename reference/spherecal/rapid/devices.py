"""The controller's devices as RAPID sees them: the clock, the FlexPendant and the HOME: disk.

Each is plain state with the operations the builtins perform on it (rapid/builtins/clock.py,
pendant.py, files.py); the virtual controller owns one of each.
"""

from __future__ import annotations

import datetime as _dt
import math
from collections import deque
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from .errcodes import PENDANT_CONSTS
from .errors import rapid_error
from .values import MAX_STRING

EPOCH = _dt.datetime(2026, 1, 1, 8, 0, 0)


class Clock:
    """Simulated time in seconds since the controller started; WaitTime and motion advance it."""

    def __init__(self, start: _dt.datetime = EPOCH) -> None:
        self.now = 0.0
        self.start_time = start

    def wall_time(self) -> _dt.datetime:
        return self.start_time + _dt.timedelta(seconds=self.now)

    def new_clock(self) -> list[Any]:
        return [False, 0.0, 0.0]  # running, started at, accumulated

    def ensure(self, ref: Any) -> list[Any]:
        if ref.get() is None:
            ref.set(self.new_clock())
        return ref.get()

    def start(self, clk: list[Any]) -> None:
        if not clk[0]:
            clk[0], clk[1] = True, self.now

    def stop(self, clk: list[Any]) -> None:
        if clk[0]:
            clk[0], clk[2] = False, clk[2] + self.now - clk[1]

    def read(self, clk: list[Any], highres: bool) -> float:
        total = clk[2] + (self.now - clk[1] if clk[0] else 0.0)
        step = 1e-6 if highres else 0.001
        return math.floor(total / step + 1e-6) * step  # rounded down (assumptions m)


class Pendant:
    """The FlexPendant: lines written to it, and answers scripted in advance."""

    def __init__(self, answers: Iterable[str] = (), echo: Callable[[str], None] | None = None):
        self.lines: list[str] = []
        self.answers: deque[str] = deque(answers)
        self.echo = echo
        self.prompts: list[str] = []

    def write(self, text: str) -> None:
        self.lines.append(text)
        if self.echo is not None:
            self.echo(text)

    def erase(self) -> None:
        self.prompts.append("<erase>")

    def _answer(self, prompt: str, maxtime: float | None) -> str:
        self.prompts.append(prompt)
        if not self.answers:
            if maxtime is not None:
                raise rapid_error("ERR_TP_MAXTIME", f"no answer to '{prompt}'")
            raise rapid_error("ERR_TP_NO_CLIENT", f"no scripted answer to '{prompt}'")
        return self.answers.popleft().strip()

    def _number(self, prompt: str, maxtime: float | None) -> float:
        text = self._answer(prompt, maxtime)
        try:
            return float(text)
        except ValueError:
            raise rapid_error("ERR_ARGVALERR", f"answer '{text}' is not a number") from None

    def read_key(self, text: str, keys: list[str | None], maxtime: float | None) -> int:
        value = self._number(text, maxtime)
        if value not in (1, 2, 3, 4, 5) or not keys[int(value) - 1]:
            raise rapid_error("ERR_ARGVALERR", f"function key {value:g} is not offered")
        return int(value)

    def read_num(self, text: str, maxtime: float | None) -> float:
        return self._number(text, maxtime)

    def message_box(
        self, header: str | None, lines: list[str], buttons: float, maxtime: float | None
    ) -> int:
        text = self._answer(" / ".join(lines), maxtime)
        if text in PENDANT_CONSTS and text.startswith("res"):
            return int(PENDANT_CONSTS[text])
        try:
            return int(text)
        except ValueError:
            raise rapid_error("ERR_ARGVALERR", f"answer '{text}' is not a btnres") from None

    def num_entry(
        self,
        header: str | None,
        message: str | None,
        init: float | None,
        low: float | None,
        high: float | None,
        as_int: bool,
        maxtime: float | None,
    ) -> float:
        value = self._number(message or header or "UINumEntry", maxtime)
        if (low is not None and value < low) or (high is not None and value > high):
            raise rapid_error("ERR_ARGVALERR", f"entry {value:g} outside the allowed range")
        if as_int and value != int(value):
            raise rapid_error("ERR_ARGVALERR", f"entry {value:g} is not an integer")
        return value

    def list_view(
        self,
        header: str | None,
        texts: list[str],
        default: float | None,
        buttons: float | None,
        maxtime: float | None,
    ) -> tuple[int, int]:
        value = self._number(header or "UIListView", maxtime)
        if value != int(value) or not 1 <= value <= len(texts):
            raise rapid_error("ERR_ARGVALERR", f"list index {value:g} outside 1..{len(texts)}")
        return int(value), int(PENDANT_CONSTS["resOK"])


class FileDevice:
    """An open file on the controller's HOME: disk."""

    def __init__(self, path: Path, mode: str) -> None:
        self.path = path
        self.mode = mode
        self.handle: Any = path.open(mode, encoding="latin-1", newline="")


class Files:
    """The controller's HOME: disk, sandboxed to one directory."""

    def __init__(self, home: Path) -> None:
        self.home = home.resolve()

    def resolve(self, obj: str, file: str | None) -> Path:
        text = obj if file is None else obj.rstrip("/") + "/" + file
        if not text.upper().startswith("HOME:"):
            raise rapid_error("ERR_FILEOPEN", f"'{text}': only HOME: is available")
        rel = text[5:].lstrip("/")
        if "\0" in rel:  # no file system takes it; Path.resolve would raise ValueError
            raise rapid_error("ERR_FILEOPEN", f"{text!r}: a file name cannot hold a NUL")
        path = (self.home / rel).resolve()
        if path != self.home and self.home not in path.parents:
            raise rapid_error("ERR_FILEOPEN", f"'{text}' is outside HOME:")
        return path

    def open(self, obj: str, file: str | None, mode: str) -> FileDevice:
        path = self.resolve(obj, file)
        if mode == "r" and not path.is_file():
            raise rapid_error("ERR_FILEOPEN", f"'{obj}{file or ''}' does not exist")
        if not path.parent.is_dir():  # a controller makes no directory for Open (MakeDir does)
            raise rapid_error("ERR_FILEOPEN", f"'{obj}{file or ''}': no such directory")
        try:
            return FileDevice(path, mode)
        except OSError as exc:
            raise rapid_error("ERR_FILEOPEN", exc.strerror) from None

    def kind(self, path: str) -> str | None:
        """What ``path`` names: "directory", "file", or None when nothing is there."""
        found = self.resolve(path, None)
        return "directory" if found.is_dir() else "file" if found.exists() else None

    def make_dir(self, path: str) -> None:
        """MakeDir: one new directory; its parent must exist, the name must be free."""
        found = self.resolve(path, None)
        if found.exists():
            raise rapid_error("ERR_FILEEXIST", f"'{path}' exists already")
        if not found.parent.is_dir():
            raise rapid_error("ERR_FILEACC", f"'{path}': no such parent directory")
        found.mkdir()

    def _device(self, dev: Any, reading: bool) -> FileDevice:
        if not isinstance(dev, FileDevice) or dev.handle is None:
            raise rapid_error("ERR_FILEACC", "the I/O device is not open")
        if (dev.mode == "r") != reading:
            raise rapid_error("ERR_FILEACC", "the file is not open for that")
        return dev

    def write(self, dev: Any, text: str) -> None:
        self._device(dev, reading=False).handle.write(text)

    def read_line(self, dev: Any, delim: str | None, remove_cr: bool) -> str:
        handle = self._device(dev, reading=True).handle
        chars: list[str] = []
        stops = delim if delim is not None else "\n"
        while len(chars) < MAX_STRING:
            ch = handle.read(1)
            if ch == "" and not chars:
                return "EOF"
            if ch == "" or ch in stops:
                break
            chars.append(ch)
        text = "".join(chars)
        return text.removesuffix("\r") if remove_cr else text  # \RemoveCR: the trailing CR

    def close(self, dev: Any) -> None:
        if isinstance(dev, FileDevice) and dev.handle is not None:
            dev.handle.close()
            dev.handle = None
