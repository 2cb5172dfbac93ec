"""Run the library's RAPID (ProbeSphere, scFitSphere) in a virtual cell, sphere by sphere.

This is what ``spherecal probe`` and the repeatability study run: the real ``rapid/*.mod``
files on the interpreter, with the robot, the probe and the spheres of a scenario. Python only
sets up the cell and reads the results, exactly as a test harness would on a controller.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .cell.scenario import Scenario, ScenarioError, load_scenario, nominal_tooldata
from .rapid.builtins.registry import WOBJ0
from .rapid.controller import VirtualController
from .rapid.runtime import Program
from .rapidlib import RAPID_DIR, rapid_num

FIT_LIBRARY = ("LinAlgQR.mod", "SphereFit.mod")  # scFitSphere and what it needs
LIBRARY = (*FIT_LIBRARY, "scProbe.mod", "scLocate.mod")
#: The fewest touches ProbeSphere takes (its argument check in rapid/scProbe.mod: count < 4).
MIN_POINTS = 4
#: The probing modes (``spherecal probe --mode``, benchmarks/probing_study.py) and what each is;
#: Prober.mode_options turns a name into ProbeSphere's options.
MODES = {
    "soft": "soft-servo push (ProbeSphere's default)",
    "zero-force": "two soft pushes per touch, extrapolated to zero force (\\ZeroForce)",
    "contact": "per touch a soft approach and soft push that must see the contact DI high, then"
    " one slow stiff SearchL on it (\\Contact)",
}
DEFAULT_MODE = "soft"


def max_points() -> int:
    """The most touches ProbeSphere takes: SC_PRB_MAXPTS, read from rapid/scProbe.mod (its one
    home) rather than copied."""
    return int(rapid_num("scProbe.mod", "SC_PRB_MAXPTS"))


FIT_RESULT = [[0.0, 0.0, 0.0], 0.0, 0.0, 0.0, 0.0, 0.0, [0.0, 0.0, 0.0], 0.0, 0.0, 0.0]
#: An empty scprbtouch (rapid/scProbe.mod): first, second, contact, lagFirst, lagSecond.
TOUCH = [[0.0] * 3, [0.0] * 3, [0.0] * 3, 0.0, 0.0]


@dataclass
class Touch:
    """One touch as ProbeSphere's \\Touches reports it (WObj frame, mm): the two readings (soft:
    the same one twice; zero-force: the two push depths; contact: the signal check's soft push
    and the stiff search's SearchPoint), the point it returns, and each reading's distance from
    its commanded end point along the approach line (under soft servo the servo lag; contact's
    second: the distance the search had left to InnerRadius)."""

    first: list[float]
    second: list[float]
    contact: list[float]
    lag_first: float
    lag_second: float

    def as_json(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class SphereResult:
    """One probed and fitted sphere, in the world (= wobj0) frame, mm."""

    name: str
    true_centre: list[float]
    fitted_centre: list[float]
    error_mm: float
    radius: float
    points: list[list[float]] = field(repr=False)
    rms: float = 0.0
    sigma: list[float] = field(default_factory=list)
    coverage: float = -1.0  # k2 of scsphfit: +/- k2 * sigma is the 95.45 % interval
    cycle_time_s: float = 0.0
    touches: list[Touch] = field(default_factory=list, repr=False)

    def as_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "true_centre": self.true_centre,
            "fitted_centre": self.fitted_centre,
            "error_mm": self.error_mm,
            "radius": self.radius,
            "touches": [t.as_json() for t in self.touches],
        }


@dataclass
class ProbeRun:
    spheres: list[SphereResult]
    cycle_time_s: float
    mode: str = DEFAULT_MODE

    def as_json(self) -> dict[str, Any]:
        return {
            "mode": self.mode,
            "spheres": [s.as_json() for s in self.spheres],
            "cycle_time_s": self.cycle_time_s,
        }


def fit(prog: Program, points: np.ndarray, guess: Sequence[float]) -> list[Any]:
    """scFitSphere (RAPID) on the points; returns the scsphfit record as a list."""
    res = prog.call("scFitSphere", points.tolist(), list(guess), 0.0, Result=list(FIT_RESULT))
    return res.outputs["Result"]


def contact_signal(scenario: Scenario) -> str:
    """The name of the scenario's contact DI: its first DI signal with source "contact"."""
    for signal in scenario.signals:
        if signal.kind == "DI" and signal.source == "contact":
            return signal.name
    raise ScenarioError(
        f"scenario {scenario.name!r} has no contact DI, which the contact mode needs: a "
        '[[signals]] table with kind = "DI" and source = "contact" (the presets\' diContact)'
    )


def library_files() -> list[Path]:
    return [RAPID_DIR / name for name in LIBRARY]


def reference_target(
    ctrl: VirtualController, tool: list[Any], centre: Sequence[float], contact_radius: float
) -> list[Any]:
    """Reference for ProbeSphere: the probe ContactRadius above ``centre``, tool pointing down,
    in the robot's present orientation, with the configuration it has there (the thesis teaches
    it by jogging)."""
    here = ctrl.cell.robtarget(tool, WOBJ0)
    top = [float(centre[0]), float(centre[1]), float(centre[2]) + contact_radius]
    target = [top, here[1], here[2], here[3]]
    target[2] = [float(c) for c in ctrl.cell.confdata_at(target, tool, WOBJ0)]
    return target


class Prober:
    """A virtual controller with the library loaded and a scenario's cell attached."""

    def __init__(
        self, scenario: Scenario | str | Path, seed: int | None = None, answers: Sequence[str] = ()
    ) -> None:
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        self.ctrl = VirtualController(scenario=self.scenario, seed=seed, answers=answers)
        self.prog: Program = self.ctrl.load(library_files())
        self.tool = nominal_tooldata(self.scenario)

    def contact_radius(self, index: int = 0) -> float:
        return self.scenario.probe.radius + self.scenario.spheres[index].radius

    def mode_options(self, mode: str) -> dict[str, Any]:
        """The ProbeSphere options that select ``mode`` (a key of MODES) in this cell."""
        if mode == "soft":
            return {}
        if mode == "zero-force":
            return {"ZeroForce": True}
        if mode == "contact":
            return {"Contact": self.ctrl.signals()[contact_signal(self.scenario)]}
        raise ValueError(f"unknown probing mode {mode!r}, not one of {', '.join(MODES)}")

    def probe(self, ref: list[Any], count: int, **options: Any) -> np.ndarray:
        """ProbeSphere at Reference; returns the reported contact points (count, 3)."""
        return np.array(self._call_probe(ref, count, **options)["Points"])

    def touch(self, ref: list[Any], count: int, **options: Any) -> tuple[np.ndarray, list[Touch]]:
        """ProbeSphere at Reference with \\Touches; returns the points and the touches."""
        out = self._call_probe(ref, count, Touches=[TOUCH] * count, **options)
        return np.array(out["Points"]), [Touch(*t) for t in out["Touches"]]

    def _call_probe(self, ref: list[Any], count: int, **options: Any) -> dict[str, Any]:
        res = self.prog.call(
            "ProbeSphere", self.tool, WOBJ0, ref, count, [[0.0] * 3] * count, **options
        )
        return res.outputs

    def fit(self, points: np.ndarray, guess: Sequence[float]) -> list[Any]:
        return fit(self.prog, points, guess)

    def locate(self, ref: list[Any], **options: Any) -> dict[str, Any]:
        """scLocateSphere (rapid/scLocate.mod) at Reference, taught at the nominal centre;
        returns its outputs: Centre, and Located and CycleTime when passed."""
        res = self.prog.call("scLocateSphere", self.tool, WOBJ0, ref, [0.0] * 3, **options)
        return res.outputs

    def probe_sphere(
        self, index: int, count: int, start_angle: float = 0.0, **options: Any
    ) -> SphereResult:
        sphere = self.scenario.spheres[index]
        rc = self.contact_radius(index)
        ref = reference_target(self.ctrl, self.tool, sphere.nominal_centre, rc)
        t0 = self.ctrl.clock.now
        options.setdefault("Settle", self.scenario.motion.probe_settle)
        pts, touches = self.touch(ref, count, StartAngle=start_angle, ContactRadius=rc, **options)
        rec = self.fit(pts, sphere.nominal_centre)
        centre = [float(v) for v in rec[0]]
        error = float(np.linalg.norm(np.array(centre) - np.array(sphere.centre)))
        return SphereResult(
            sphere.name,
            [float(v) for v in sphere.centre],
            centre,
            error,
            float(rec[1]),
            pts.tolist(),
            float(rec[2]),
            list(rec[6]),
            float(rec[9]),
            self.ctrl.clock.now - t0,
            touches,
        )


def probe_scenario(
    scenario: Scenario | str | Path,
    points: int = 8,
    seed: int | None = None,
    start_angle: float = 0.0,
    mode: str = DEFAULT_MODE,
) -> ProbeRun:
    """Probe and fit every sphere of a scenario in one of the MODES, as ``spherecal probe``
    does."""
    prober = Prober(scenario, seed)
    options = prober.mode_options(mode)
    t0 = prober.ctrl.clock.now
    results = [
        prober.probe_sphere(i, points, start_angle, **options)
        for i in range(len(prober.scenario.spheres))
    ]
    return ProbeRun(results, prober.ctrl.clock.now - t0, mode)
