"""One demo run presented: ``report.json`` (issue #10's schema plus the program and extras) and
the plots (PNG, matplotlib's Agg canvas, no display needed).

The plots: ``spheres.png`` the probe points of every sphere with the fitted sphere (3-D, about
the fitted centre), ``residuals.png`` each point's distance from its fitted sphere, and
``correction.png`` the fixture's sphere points where CAD has them, where they truly are and where
the corrected work object puts them (top and side view; the displacements drawn enlarged by the
factor the legend states).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .demo import DemoRun, ProgramOutcome
from .wobjcal import pose_frame

REPORT = "report.json"
PLOTS = ("spheres.png", "residuals.png", "correction.png")
#: The largest CAD -> true displacement is drawn this fraction of the fixture's span.
ARROW_SHARE = 0.15
UM = 1000.0  # micrometres per mm, for the residual plot


def as_json(run: DemoRun) -> dict[str, Any]:
    """The report: the keys of issue #10 (spheres, tcp, wobj, verify, cycle_time_s, program),
    then what identifies the run (scenario, seed, version, mode, log file) and the goals."""
    w = run.wobj
    return {
        "spheres": [
            {
                "name": s.name,
                "true_centre": s.true_centre,
                "fitted_centre": s.fitted_centre,
                "error_mm": s.error_mm,
                "role": s.role,
                "physical_centre": s.physical_centre,
                "true_tcp_centre": s.true_tcp_centre,
                "error_true_tcp_mm": s.error_true_tcp_mm,
                "radius": s.radius,
                "points": s.points,
            }
            for s in run.spheres
        ],
        "tcp": {
            "true": run.tcp_true,
            "calibrated": run.tcp_calibrated,
            "error_mm": run.tcp_error_mm,
        },
        "wobj": {
            "position_error_mm": w.position_error_mm,
            "rotation_error_deg": w.rotation_error_deg,
            "u95_position_mm": w.u95_position_mm,
            "u95_rotation_deg": w.u95_rotation_deg,
            "position_error_true_tcp_mm": w.position_error_true_tcp_mm,
            "max_err_mm": w.max_err_mm,
            "mean_err_mm": w.mean_err_mm,
            "cad": w.cad,
            "true": w.truth,
            "corrected": w.corrected,
        },
        "verify": {"error_mm": run.verify_error_mm, "sphere": run.verify_sphere},
        "cycle_time_s": run.cycle_time_s,
        "program": _program(run.program),
        "scenario": run.scenario,
        "seed": run.seed,
        "version": run.version,
        "mode": run.mode,
        "log_file": run.log_file,
        "probe_orientation": run.orient,
        "goals": [
            {"name": g.name, "limit": g.limit, "unit": g.unit, "value": v, "met": _met(v, g.limit)}
            for g, v in run.goal_values()
        ],
    }


def _met(value: float | None, limit: float) -> bool | None:
    return None if value is None else value <= limit


def _program(p: ProgramOutcome | None) -> dict[str, Any] | None:
    if p is None:
        return None
    before, after = p.errors(p.before), p.errors(p.after)
    return {
        "error_mm_before": p.error_mm_before,
        "error_mm_after": p.error_mm_after,
        "targets": [
            {
                "name": n,
                "true": t,
                "before": b,
                "after": a,
                "error_mm_before": eb,
                "error_mm_after": ea,
            }
            for n, t, b, a, eb, ea in zip(
                p.names, p.true_targets, p.before, p.after, before, after, strict=True
            )
        ],
    }


def write_report(run: DemoRun, out: Path) -> Path:
    """``out/report.json``; returns its path."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / REPORT
    path.write_text(json.dumps(as_json(run), indent=2) + "\n", encoding="utf-8")
    return path


def write_plots(run: DemoRun, out: Path) -> list[Path]:
    """The three PNG plots in ``out``; returns their paths (PLOTS' order)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / name for name in PLOTS]
    for draw, path in zip((_spheres, _residuals, _correction), paths, strict=True):
        fig = draw(run)
        fig.savefig(path, dpi=110)
    return paths


def _figure(width: float, height: float) -> Any:
    from matplotlib.figure import Figure  # Agg canvas: no display, no pyplot state

    return Figure(figsize=(width, height), layout="constrained")


def _spheres(run: DemoRun) -> Any:
    n = len(run.spheres)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig = _figure(4.0 * cols, 3.8 * rows)
    fig.suptitle(f"Probe points and fitted spheres ({run.scenario}, mode {run.mode}; mm)")
    u, v = np.mgrid[0 : 2 * np.pi : 25j, 0 : np.pi : 13j]
    for i, s in enumerate(run.spheres):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        pts = np.subtract(s.points, s.fitted_centre)
        r = s.radius
        ax.plot_wireframe(
            r * np.cos(u) * np.sin(v), r * np.sin(u) * np.sin(v), r * np.cos(v), lw=0.3, color="0.6"
        )
        ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], color="tab:red", s=14, label="probe points")
        ax.set_title(f"{s.name} ({s.role}): error {s.error_mm:.3f} mm", fontsize=9)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
    return fig


def _residuals(run: DemoRun) -> Any:
    fig = _figure(7.0, 3.8)
    ax = fig.add_subplot()
    for i, s in enumerate(run.spheres):
        res = np.array(s.residuals()) * UM
        x = i + np.linspace(-0.3, 0.3, len(res)) if len(res) > 1 else np.array([float(i)])
        ax.bar(x, res, width=0.6 / max(len(res), 1), label=s.name)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xticks(range(len(run.spheres)), [s.name for s in run.spheres])
    ax.set_ylabel("distance from the fitted sphere, um")
    ax.set_title("Residuals per point (outside > 0)")
    return fig


def _correction(run: DemoRun) -> Any:
    w = run.wobj
    cad = pose_frame(w.cad).apply(w.cad_points)
    true = pose_frame(w.truth).apply(w.cad_points)
    corrected = pose_frame(w.corrected).apply(w.cad_points)
    span = float(np.ptp(cad, axis=0).max()) or 1.0
    shift = float(np.linalg.norm(true - cad, axis=1).max())
    left = float(np.linalg.norm(corrected - true, axis=1).max())
    k_shift = ARROW_SHARE * span / shift if shift > 0 else 1.0
    k_left = ARROW_SHARE * span / left if left > 0 else 1.0
    fig = _figure(10.0, 4.8)
    fig.suptitle(
        f"Frame correction: CAD -> true x{k_shift:.3g} (largest {shift:.3f} mm), "
        f"corrected - true x{k_left:.3g} (largest {left:.4f} mm)"
    )
    for i, (a, b, view) in enumerate(((0, 1, "top view (x, y)"), (0, 2, "side view (x, z)"))):
        ax = fig.add_subplot(1, 2, i + 1)
        ax.scatter(cad[:, a], cad[:, b], marker="o", facecolors="none", edgecolors="k", label="CAD")
        d1, d2 = (true - cad) * k_shift, (corrected - true) * k_left
        ax.quiver(cad[:, a], cad[:, b], d1[:, a], d1[:, b], **_ARROW, color="tab:blue")
        tip = cad + d1
        ax.quiver(tip[:, a], tip[:, b], d2[:, a], d2[:, b], **_ARROW, color="tab:red")
        ax.plot([], [], color="tab:blue", label=f"CAD -> true, x{k_shift:.3g}")
        ax.plot([], [], color="tab:red", label=f"true -> corrected, x{k_left:.3g}")
        for name, x, y in zip(w.point_names, cad[:, a], cad[:, b], strict=True):
            ax.annotate(name, (x, y), xytext=(4, -10), textcoords="offset points", fontsize=7)
        ends = np.vstack([cad, tip, tip + d2])[:, [a, b]]
        margin = 0.1 * span
        ax.set_xlim(ends[:, 0].min() - margin, ends[:, 0].max() + margin)
        ax.set_ylim(ends[:, 1].min() - margin, ends[:, 1].max() + margin)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("xyz"[a] + ", mm (world)")
        ax.set_ylabel("xyz"[b] + ", mm (world)")
        ax.set_title(view, fontsize=9)
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncols=3, fontsize=8)
    return fig


_ARROW: dict[str, Any] = {"angles": "xy", "scale_units": "xy", "scale": 1.0, "width": 0.004}
