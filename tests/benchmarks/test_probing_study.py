"""Small version of benchmarks/probing_study.py (the full run: 200 repeats per series)."""

from __future__ import annotations

import dataclasses
from types import ModuleType

import numpy as np
import pytest
from spherecal.probing import MODES

from .conftest import run_quick


@pytest.fixture(scope="module")
def study(load_bench) -> ModuleType:
    return load_bench("probing_study")


@pytest.fixture(scope="module")
def quick(study: ModuleType) -> tuple[int, str]:
    return run_quick(study)


def table(text: str, cell: str, protocol: str) -> dict[str, list[float]]:
    """The main table of one cell and protocol: mode -> its printed numbers (|bias|, bias X, Y,
    Z, |bias less the TCP error|, 2-sigma X, Y, Z, radius, its 2-sigma, cycle time)."""
    (block,) = [
        b
        for b in text.split("\n\n")
        if b.startswith(f"Cell {cell} (") and f", {protocol} start angle" in b.splitlines()[0]
    ]
    return {
        line.split()[0]: [float(v.rstrip("s")) for v in line.split()[1:]]
        for line in block.splitlines()[2:]
    }


MAIN = [(c, p) for c in ("preset", "ref 1 mm off") for p in ("constant", "shifted")]


def test_quick_study_prints_the_tables_and_the_goals(quick: tuple[int, str]) -> None:
    code, text = quick
    assert "rapid/scProbe.mod blob" in text and "thesis-irb1600id.toml blob" in text
    for cell, protocol in MAIN:
        got = table(text, cell, protocol)
        assert list(got) == list(MODES) and all(len(v) == 11 for v in got.values())
    assert "thesis program (benchmarks/thesis_probe.mod)" in text
    goals = [line for line in text.splitlines() if line.startswith("Goal: ")]
    assert len(goals) == 3 and all(": met (" in g or ": NOT met" in g for g in goals)
    assert (code == 0) == all("NOT met" not in g for g in goals)
    # the bias goal quotes each accurate mode's largest |bias| of the main tables
    largest = {m: max(table(text, c, p)[m][0] for c, p in MAIN) for m in ("zero-force", "contact")}
    assert f"(largest: zero-force {largest['zero-force']:.3f} mm, contact " in goals[0]
    assert goals[0].endswith(f"contact {largest['contact']:.3f} mm)")
    # the line after it quotes the largest |bias less the TCP error|
    (shown,) = [line for line in text.splitlines() if line.startswith("  (shown, not the goal)")]
    less = {m: max(table(text, c, p)[m][4] for c, p in MAIN) for m in ("zero-force", "contact")}
    assert shown.endswith(
        f"(largest: zero-force {less['zero-force']:.3f} mm, contact {less['contact']:.3f} mm)"
    )


@pytest.mark.parametrize(("cell", "protocol"), MAIN)
def test_quick_numbers_zero_force_and_contact_remove_the_soft_bias(
    quick: tuple[int, str], cell: str, protocol: str
) -> None:
    """The soft push lands about 0.45 mm from the true centre (its deflection); zero-force and
    contact must remove most of it. With 8 repeats the standard error of a bias coordinate is
    at most about 0.05 mm (2-sigma up to 0.26 mm in the quick run); the quick run's zero-force
    and contact biases (at most 0.13 mm) lie about 0.1 mm, two standard errors or more, below
    half of soft's (at least 0.43 mm). A mode that kept the soft deflection (an extrapolation or
    a search that did nothing) would land near soft's 0.45 mm and fail."""
    got = table(quick[1], cell, protocol)
    bias = {m: got[m][0] for m in MODES}
    assert bias["soft"] > 0.3, bias
    assert bias["zero-force"] < 0.5 * bias["soft"], bias
    assert bias["contact"] < 0.5 * bias["soft"], bias
    # every mode fits a radius within 1 mm of the true 15 and takes time to probe
    assert all(abs(got[m][8] - 15.0) < 1.0 and got[m][10] > 0 for m in MODES), got


def test_ref_off_cell_moves_only_the_nominal_centre(study: ModuleType) -> None:
    preset, off = study.cell("preset"), study.cell("ref 1 mm off")
    (sphere,), (moved,) = preset.spheres, off.spheres
    np.testing.assert_allclose(
        np.array(moved.nominal_centre) - sphere.centre, study.REF_OFFSET, atol=1e-12
    )
    assert moved.centre == sphere.centre
    assert dataclasses.replace(off, spheres=preset.spheres) == preset


def test_sensitivity_cells_switch_sources_off_one_by_one(study: ModuleType) -> None:
    preset = study.cell("preset")
    quiet = study.cell("noise-free")
    assert quiet.noise.repeatability == 0 and not any(quiet.noise.play_deg)
    assert quiet.compliance == preset.compliance and quiet.motion.search_latency_jitter == 0
    assert quiet.motion.search_latency == preset.motion.search_latency > 0
    none = study.cell("  without all four")
    assert none.probe.true_tcp == none.probe.nominal_tcp
    assert not any(none.compliance.backlash_deg) and not any(none.compliance.joint_stiffness)
    assert none.motion.search_latency == 0 == none.motion.search_latency_jitter
    latch = study.cell("noise-free + latency jitter only")
    assert latch.motion == preset.motion and latch.noise == quiet.noise
    play = study.cell("noise-free + play only")
    assert play.noise.play_deg == preset.noise.play_deg and play.noise.repeatability == 0
    jitter = study.cell("noise-free + force jitter/drift only")
    assert jitter.noise.drift == preset.noise.drift > 0 and not any(jitter.noise.play_deg)
    assert preset.noise.jitter_per == "contact" == jitter.noise.jitter_per
    per_press = study.cell("  jitter/drift, drawn per press")
    assert per_press == dataclasses.replace(
        jitter, noise=dataclasses.replace(jitter.noise, jitter_per="press")
    )
    assert play.noise.play_tau == preset.noise.play_tau > 0
    assert study.cell("  play, drawn per approach (tau 0)").noise.play_tau == 0
    for tau in (study.FAST_PLAY_TAU, study.SLOW_PLAY_TAU):
        other = study.cell(f"  play, tau {tau:g} s")
        assert other.noise.play_tau == tau and other.noise.play_deg == play.noise.play_deg
    # the softer servo's rows: the cells of softness 40 with \Softness:=80 added to every mode
    softer = [name for name in study.CELLS if name.endswith(study.SOFTER)]
    assert len(softer) == 3
    assert {name: {"Softness": 80.0} for name in softer} == study.CELL_OPTIONS
    assert study.cell(softer[0]) == quiet and study.cell(softer[1]) == play


def test_tcp_shift_is_the_noise_free_contact_bias(study: ModuleType) -> None:
    """The TCP error rotated into world keeps its length (0.077 mm in the preset) and is what
    a noise-free contact probing lands off the true centre (no push, no deflection); the cell
    without the TCP error lands on it. A wrong rotation or sign would miss by up to 0.15 mm."""
    tcp = study.tcp_shift()
    s = study.cell("preset")
    delta = np.array(s.probe.true_tcp.pos) - np.array(s.probe.nominal_tcp.pos)
    assert np.linalg.norm(tcp) == pytest.approx(np.linalg.norm(delta), abs=1e-9)
    noisefree = study.run_series("contact", "noise-free", "constant", 1, 3)
    assert np.linalg.norm(study.bias(noisefree) - tcp) < 0.01
    exact = study.run_series("contact", "  without the TCP error", "constant", 1, 3)
    assert np.linalg.norm(study.bias(exact)) < 0.01


def test_a_position_error_moves_soft_by_its_share_and_the_others_in_full(
    study: ModuleType,
) -> None:
    """The zero-force slope r = C_d / C_s along the normal (from the touches) shrinks with a
    softer servo; a fixed physical position error moves a soft touch by about 1 / (1 + r) of
    its normal part (the push takes up the rest) and a zero-force or contact touch in full
    (measured: soft 0.66 against 1/(1+r) 0.62, zero-force 0.98, contact 1.00 at softness 40).
    A zero-force that amplified the error by 1 + r, or a soft mode without the series springs,
    would fail."""
    soft, softer = study.SOFTNESS
    (r, k), (r_softer, k_softer) = study.slope(soft), study.slope(softer)
    assert np.all(r > 0) and np.all(r_softer < 0.5 * r)
    # k = e_A / (e_B - e_A): both pushes past the lost motion, so k < 1 and about the same
    assert np.all((k > 0.5) & (k < 1)) and np.allclose(k, k_softer, atol=0.05)
    g = {m: study.response(m, soft) for m in MODES}
    assert abs(g["soft"].mean() - (1 / (1 + r)).mean()) < 0.1, g
    assert np.all(np.abs(g["zero-force"] - 1.0) < 0.05) and np.all(
        np.abs(g["contact"] - 1.0) < 0.05
    )
