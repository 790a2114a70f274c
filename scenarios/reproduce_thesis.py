#!/usr/bin/env python3
"""Reproduce the thesis' Chapters 3 to 5 in one command: regenerates every figure and
table into docs/reproduction/ and writes docs/reproduction.md, one row per number the
thesis states (thesis, ours, relative difference, cause of any gap) and one checked row per
ranking its text draws.

    python scenarios/reproduce_thesis.py [--out docs]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import figures, reproduction, studies
from hydrolink.output import plotting
from hydrolink.output.atomic import atomic_path
from hydrolink._machine import describe

ROOT = Path(__file__).resolve().parent.parent


def _cell(v, unit=""):
    if isinstance(v, float):
        if not np.isfinite(v):
            return "n/a"
        return f"{v:.5g}" if abs(v) >= 1000 else f"{v:.4g}"
    return str(v)


def _table(rows):
    """Markdown rows of numbers: thesis, ours, relative difference, cause."""
    out = ["| section | quantity | thesis | ours | unit | difference | cause of a gap |", "|---|---|---:|---:|---|---:|---|"]
    for r in rows:
        rel = r.relative
        out.append(f"| {r.section} | {r.quantity} | {_cell(r.thesis)} | {_cell(r.ours)} | {r.unit} | "
                   f"{'' if rel is None else f'{100 * rel:+.1f} %'} | {r.cause or 'agrees'} |")
    return out


def _ranking_table(rows):
    out = ["| section | the thesis says | holds here | what we find | cause if not |", "|---|---|:---:|---|---|"]
    for r in rows:
        out.append(f"| {r.section} | {r.quantity} | {'yes' if r.holds else '**no**'} | {r.ours} | {r.cause} |")
    return out


def _fidelity_section(fid):
    """Beyond the thesis: what the compressible model changes (Sec. 6.4's future work)."""
    out = ["## Two fidelity levels: the thesis' incompressible model and the compressible one", "",
           "Not a thesis number: the thesis' Sec. 6.4 asks for fluid compressibility and unsteady pipe flow.",
           "Every value below is from `fidelity=\"compressible\"` with the default `hl.CompressibleHydraulics()`",
           "(oil 1.5 GPa, rigid walls, no air, 0.15 m fluid columns, 1 kPa orifice blend, laminar-turbulent pipes",
           "with entry/exit losses, one pipe segment, polytropic gas) beside the thesis model; docs/model.md has the",
           "equations.", "",
           "### Modes linearised at static equilibrium (no gravity roll moment)", "",
           "| suspension | fidelity | sprung roll [Hz] | ζ roll | sprung bounce [Hz] | ζ bounce | hydraulic modes [Hz] | fastest real mode |",
           "|---|---|---:|---:|---:|---:|---|---:|"]
    for r in fid["modes"]:
        hyd = ", ".join(f"{f:.0f}" for f in r["hydraulic_hz"]) or "none"
        fast = "none" if not np.isfinite(r["fastest_s"]) else f"{1e6 * r['fastest_s']:.1f} µs"
        out.append(f"| {r['preset']} | {r['fidelity']} | {r['roll_hz']:.3f} | {r['roll_zeta']:.4f} | "
                   f"{r['bounce_hz']:.3f} | {r['bounce_zeta']:.4f} | {hyd} | {fast} |")
    out += ["", "The damping ratios differ because the two orifice laws differ at small flow: the thesis' turbulent",
            "orifice has zero slope at zero flow (no linear damping: ζ comes from the tyres alone), the compressible",
            "model's blend is laminar below 1 kPa, so the linearised model has orifice damping. Large motions see the",
            "same √Δp law in both. The fastest real mode (orifice against chamber compliance) beside body periods of",
            "about 1 s is what makes the compressible model stiff.", "",
            "### Convergence to the thesis model", "",
            "Bulk modulus × factor, pipe inertance / factor; laminar pipes, no minor losses, 10 Pa orifice blend;",
            "max |Δθ_s| / max |θ_s| over the run, IC-3:", "",
            "| input | " + " | ".join(f"× {f:g}" for f, _ in next(iter(fid["conv"].values()))) + " |",
            "|---|" + "---:|" * len(next(iter(fid["conv"].values())))]
    for name, pts in fid["conv"].items():
        out.append(f"| {name} | " + " | ".join(f"{d:.2e}" for _, d in pts) + " |")
    out += ["", "### Transmissibility, IC-3, 0.01 m harmonic input (no gravity roll moment)", "",
            "| mode | frequency [Hz] | sprung, incompressible | sprung, compressible | difference |", "|---|---:|---:|---:|---:|"]
    for mode in ("bounce", "roll"):
        ti, tc = fid["sweeps"][("IC-3", mode, "incompressible")], fid["sweeps"][("IC-3", mode, "compressible")]
        for f0 in (1.0, 5.0, 10.0, 20.0, 30.0):
            k = int(np.argmin(np.abs(ti.freq - f0)))
            out.append(f"| {mode} | {ti.freq[k]:.2f} | {ti.sprung[k]:.4g} | {tc.sprung[k]:.4g} | "
                       f"{100 * (tc.sprung[k] / ti.sprung[k] - 1):+.1f} % |")
        pi, pc = ti.freq[np.argmax(ti.sprung)], tc.freq[np.argmax(tc.sprung)]
        out.append(f"| {mode} | peak at | {pi:.2f} Hz: {ti.sprung.max():.4g} | {pc:.2f} Hz: {tc.sprung.max():.4g} | "
                   f"{100 * (tc.sprung.max() / ti.sprung.max() - 1):+.1f} % |")
    ri, rc = fid["bump"].values()
    out += ["", "### The 0.05 m out-of-phase bump (Figs 4.14-4.15), IC-3", "",
            "| fidelity | peak roll [rad] | min chamber pressure [kPa abs] | time cavitating [s] | max pipe Re | steps | wall [ms] |",
            "|---|---:|---:|---:|---:|---:|---:|"]
    for r in (ri, rc):
        out.append(f"| {r.fidelity} | {np.abs(r.roll).max():.5f} | {min(r.p1.min(), r.p2.min()) / 1e3:.1f} | "
                   f"{r.cavitating.any(axis=1).sum() * (r.t[1] - r.t[0]):.3f} | {r.pipe_reynolds.max():.0f} | "
                   f"{r.stats['steps']} | {1e3 * r.stats['wall_time']:.1f} |")
    out += ["", "The thesis model drives the rebounding chambers far below zero absolute pressure; the compressible",
            "oil cavitates instead (its pressure stays positive, `res.cavitating` says when), with almost the same",
            "body roll: the body motion of the thesis' manoeuvres does not depend on the fluid's compressibility,",
            "the chamber pressures during fast strut motion do."]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "docs", help="folder for reproduction.md and reproduction/")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    figdir = args.out / "reproduction"
    t0 = time.perf_counter()
    d = reproduction.compute(progress=not args.no_progress)
    t_compute = time.perf_counter() - t0

    written = []  # (file, caption)
    fig = figures.static_properties_figure(d["curves"])
    written.append((plotting.save(fig, figdir / "fig_3_5_to_3_8_static_properties.png"), "Figs 3.5-3.8: static properties"))
    names = {"steady_turn": "fig_4_6_to_4_8_steady_turn", "lane_change": "fig_4_9_to_4_11_lane_change",
             "in_phase_bump": "fig_4_12_4_13_in_phase_bump", "out_of_phase_bump": "fig_4_14_4_15_out_of_phase_bump",
             "right_wheel_step": "fig_4_16_4_17_right_wheel_step"}
    for study, stem in names.items():
        fig = plotting.time_histories(d["runs"][study], studies.PANELS[study], studies.TITLES[study])
        written.append((plotting.save(fig, figdir / f"{stem}.png"), studies.TITLES[study]))
    for g, tag in ((True, "with"), (False, "without")):
        fig = figures.transmissibility_figure(d["sweeps"][g], f"Transmissibility, 0.01 m harmonic inputs ({tag} gravity roll moment)")
        written.append((plotting.save(fig, figdir / f"fig_4_18_to_4_21_transmissibility_{tag}_gravity.png"),
                        f"Figs 4.18-4.21: transmissibility, {tag} the gravity roll moment"))

    t5 = time.perf_counter()
    d5 = reproduction.compute5(progress=not args.no_progress)
    t_compute += time.perf_counter() - t5
    from hydrolink.thesis import chapter5
    fig = figures.damper_characteristics_figure(d5["chars"], d5["strut_velocity"], d5["lateral"])
    written.append((plotting.save(fig, figdir / "fig_5_1_to_5_8_multistage_damper.png"), "Figs 5.1-5.8: the multi-stage damper"))
    fig = figures.damper_comparison_figure(d5["step"], d5["harmonic"], d5["lane"])
    written.append((plotting.save(fig, figdir / "fig_5_9_to_5_15_damper_comparison.png"),
                    "Figs 5.9-5.15: fixed orifice vs multi-stage damper, IC-3"))
    fig = figures.damper_sweeps_figure(d5["sweeps"], "IC-3 transmissibility: fixed orifice vs multi-stage damper")
    written.append((plotting.save(fig, figdir / "fig_5_16_to_5_19_damper_transmissibility.png"),
                    "Figs 5.16-5.19: transmissibility, fixed orifice vs multi-stage damper"))
    for road in ("asphalt", "dirt"):
        (t, left, _), runs = d5[road]
        fig = figures.random_road_figure(chapter5.road_psd_curves(road, 20.0, t, left), d5["psd"][road],
                                          f"{road} road at 20 m/s (seed 1, 60 s)")
        written.append((plotting.save(fig, figdir / f"fig_5_24_to_5_26_random_road_{road}.png"),
                        f"Figs 5.24-5.26: {road} road at 20 m/s"))
    # Beyond the thesis: the compressible fidelity beside the thesis' model.
    from hydrolink.thesis import fidelity
    tf = time.perf_counter()
    fid = dict(modes=fidelity.mode_table(("unconnected", "IC-3")), conv=fidelity.convergence(),
               sweeps=fidelity.sweeps(("IC-3",), progress=not args.no_progress),
               bump=fidelity.both(hl.preset("IC-3"), road=hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase"),
                                  t_end=2.0, dt=1e-3))
    t_compute += time.perf_counter() - tf
    fig = figures.fidelity_figure(fid["bump"], fid["conv"], fid["sweeps"],
                                   "IC-3: the thesis' incompressible model vs the compressible one")
    written.append((plotting.save(fig, figdir / "fidelity_comparison.png"),
                    "Beyond the thesis: incompressible vs compressible hydraulics, IC-3"))
    rows = reproduction.numbers(d)
    rows5 = reproduction.numbers5(d5)
    ranks5 = reproduction.rankings5(d5)
    ranks = reproduction.rankings(d)
    verdict = reproduction.gravity_verdict(d)
    elapsed = time.perf_counter() - t0
    n_sweeps = sum(len(s) for s in d["sweeps"].values())
    n_freq = len(studies.SWEEP_FREQUENCIES)

    def agreeing(rs):
        return sum(1 for r in rs if r.relative is not None and abs(r.relative) <= reproduction.AGREE)

    agree = agreeing(rows)
    lines = [
        "# Reproduction of the thesis, Chapters 3 to 5",
        "",
        "P. Liu, *An analytical study of ride and handling performance of an interconnected vehicle suspension*,",
        "MASc thesis, Concordia University, 1994, with the corrections of `shared/spec/NOTES.md`.",
        "",
        f"Generated by `python scenarios/reproduce_thesis.py` in {elapsed:.1f} s ({t_compute:.1f} s of it simulation:",
        f"5 time studies of 5 suspensions, {n_sweeps} transmissibility sweeps of {n_freq} frequencies, and Chapter 5's",
        "damper studies, 4 more sweeps and 6 random-road runs of 60 s) on",
        f"{describe()}, hydrolink {hl.__version__}.",
        "Regenerate it with that command; every number below comes from that run.",
        "",
        "Inputs whose shapes were lost with the thesis' figures use documented choices",
        "(`hydrolink.thesis.studies.INPUTS`): steady turn = rounded step to 2.5 m/s² with rate 4 1/s (Fig 4.1);",
        "lane change = one sine cycle of 0.3 g at 0.3 Hz (Fig 4.2); half-sine bumps 0.05 m over 0.2 s (Fig 4.4);",
        "rounded step 0.05 m with rate 30 1/s under the right tyre (Fig 4.5). Rows that depend on them say so.",
        "",
        "## Summary",
        "",
        f"- {agree} of {len(rows)} Chapter 3-4 numbers agree within {100 * reproduction.AGREE:.0f} %; every other row names its cause.",
        f"- {sum(r.holds for r in ranks)} of {len(ranks)} Chapter 3-4 rankings stated in the text hold here; "
        f"{sum(r.holds for r in ranks5)} of {len(ranks5)} of Chapter 5's.",
        f"- Chapter 5: {agreeing(rows5)} of {len(rows5)} numbers agree within "
        f"{100 * reproduction.AGREE:.0f} %; the multi-stage damper uses NOTES.md's defaults (a_2 = 6.1e-4 m^2) and the",
        "  Chapter 5 fixed orifice is a_1 = 2e-4 m^2.",
        f"- **The gravity roll moment and Table 4.2.** With T = m_s h_2 (a_y + g θ_s) the damped sprung roll resonances",
        f"  of the 0.01 m sweep sit {100 * verdict[True]:.1f} % (mean) from Table 4.2; without the gravity term",
        f"  {100 * verdict[False]:.1f} %. The thesis' frequency responses "
        + ("evidently left the gravity term out" if verdict[False] < verdict[True] else "kept the gravity term")
        + "; its manoeuvres keep it (the steady-turn rolls 0.065/0.038 rad reproduce with it). hydrolink keeps it on",
        "  by default (`gravity_roll_moment=True`); `scenarios/transmissibility.py --no-gravity` gives the thesis' reading.",
        "  The Sec 4.5 rows (attenuation, transmissibility rankings) use that reading; Table 4.2 shows both.",
        "",
        "## Numbers",
        "",
        *_table(rows),
        "", "## Rankings the text states", "", *_ranking_table(ranks),
        "", "## Chapter 5", "", "### Numbers", "", *_table(rows5),
        "", "### Rankings the text states", "", *_ranking_table(ranks5),
        "", *_fidelity_section(fid),
        "", "## Figures", "",
    ]
    for path, caption in written:
        rel = os.path.relpath(path, args.out)
        lines += [f"### {caption}", "", f"![{caption}]({rel})", ""]
    with atomic_path(args.out / "reproduction.md") as tmp:
        tmp.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out / 'reproduction.md'} and {len(written)} figures in {figdir} ({elapsed:.1f} s)")
    print(f"{agree}/{len(rows)} Chapter 3-4 numbers agree within {100 * reproduction.AGREE:.0f} %, "
          f"{sum(r.holds for r in ranks)}/{len(ranks)} rankings hold; Chapter 5: "
          f"{agreeing(rows5)}/{len(rows5)} numbers, {sum(r.holds for r in ranks5)}/{len(ranks5)} rankings")
    return 0


if __name__ == "__main__":
    sys.exit(main())
