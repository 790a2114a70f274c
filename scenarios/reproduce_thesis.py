#!/usr/bin/env python3
"""Reproduce the thesis' Chapters 3 to 5 in one command: regenerates every figure and
table into docs/reproduction/ and writes docs/reproduction.md, one row per number the
thesis states (thesis, ours, relative difference, cause of any gap) and one checked row per
ranking its text draws.

    python scenarios/reproduce_thesis.py [--out docs] [--identify [--seed 19]]

--identify also recovers the inputs lost with the thesis' figures from its own numbers
(hydrolink.thesis.identification: fitted to a named calibration set, predicting the rest)
and checks every gap's cause by a computation (hydrolink.thesis.causes); the report then
shows both readings, the documented default inputs and the identified ones.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TypedDict

import numpy as np
import scipy

import hydrolink as hl
from hydrolink.thesis import causes, figures, identification as idf, readings, reproduction, studies
from hydrolink.thesis.presets import preset as thesis_preset
from hydrolink.output import plotting
from hydrolink.output.atomic import atomic_path
from hydrolink._machine import describe
from hydrolink.thesis.causes import Check
from hydrolink.thesis.fidelity import ModeRow
from hydrolink.thesis.identification import Fit
from hydrolink.thesis.reproduction import Chapter4, Chapter5, Row

ROOT = Path(__file__).resolve().parent.parent


class FidelityData(TypedDict):
    """The two fidelities' section: mode table, convergence, sweeps and the bump at both."""

    modes: list[ModeRow]
    conv: dict[str, list[tuple[float, float]]]
    sweeps: dict[tuple[str, str, str], hl.Transmissibility]
    bump: dict[str, hl.Result]


class Identified(TypedDict):
    """--identify's parts of the report, as markdown lines."""

    summary: list[str]  #: the counts, in the summary
    sections: list[str]  #: the identification and the rows still out
    numbers: list[str]  #: Chapters 3-4's numbers in both readings
    numbers5: list[str]  #: Chapter 5's
    rankings: list[str]  #: Chapters 3-4's rankings in both readings
    rankings5: list[str]  #: Chapter 5's


#: row_id -> the computed checks of its cause (readings.both_readings).
Checks = dict[str, list[Check]]


def _cell(v: object, unit: str = "") -> str:
    if isinstance(v, float):
        if not np.isfinite(v):
            return "n/a"
        return f"{v:.5g}" if abs(v) >= 1000 else f"{v:.4g}"
    return str(v)


def _table(rows: Sequence[reproduction.Row]) -> list[str]:
    """Markdown rows of numbers: thesis, ours, relative difference, cause."""
    out = ["| section | quantity | thesis | ours | unit | difference | cause of a gap |", "|---|---|---:|---:|---|---:|---|"]
    for r in rows:
        rel = r.relative
        out.append(f"| {r.section} | {r.quantity} | {_cell(r.thesis)} | {_cell(r.ours)} | {r.unit} | "
                   f"{'' if rel is None else f'{100 * rel:+.1f} %'} | {r.cause or 'agrees'} |")
    return out


def _diff(rel: float | None) -> str:
    return "" if rel is None else f"{100 * rel:+.1f} %"


def _identified_cause(row: Row, fits: Sequence[Fit]) -> str:
    """A gap's cause in the identified reading: an input-shape cause names the identified
    input, not the default one."""
    f = idf.fit_of(row.key, fits)
    if f is None or not row.cause.startswith("input shape"):
        return row.cause
    values = ", ".join(f"{k} {v:.3g}" for k, v in f.values.items())
    return f"input shape: {f.lost.figure} is lost (identified {f.lost.name}: {values})"


def _within(r: Row) -> bool:
    return r.relative is not None and abs(r.relative) <= reproduction.AGREE


def _cause(a: Row, b: Row, fits: Sequence[Fit]) -> str:
    """The cause column of a row in both readings (a: default inputs, b: identified)."""
    if not idf.role(a.key, fits):
        return "agrees" if _within(a) else (a.cause or "agrees")
    if _within(b):
        return "agrees" if _within(a) else "agrees with the identified input"
    if _within(a):
        return "agrees with the default input, not with the identified one"
    return _identified_cause(b, fits)


def _identified_table(rows: Sequence[Row], rows_id: Sequence[Row], fits: Sequence[Fit], checks: Checks) -> list[str]:
    """Both readings: the default inputs and the identified ones, calibration and
    prediction rows in separate columns, every gap's computed check beside its cause."""
    out = ["| section | quantity | thesis | unit | default inputs | difference | calibration (identified) | difference | "
           "prediction (identified) | difference | cause of a gap | computed check of the cause |",
           "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---|---|"]
    for a, b in zip(rows, rows_id):
        role = idf.role(a.key, fits)
        cal = (_cell(b.ours), _diff(b.relative)) if role == "calibration" else ("", "")
        pre = (_cell(b.ours), _diff(b.relative)) if role == "prediction" else ("", "")
        r = b if role else a
        agrees = _within(r)
        cause = _cause(a, b, fits)
        chk = "; ".join(("**supports**: " if c.supported else "**does not support**: ") + c.text
                        for c in checks.get(readings.row_id(r), []))
        out.append(f"| {a.section} | {a.quantity} | {_cell(a.thesis)} | {a.unit} | {_cell(a.ours)} | {_diff(a.relative)} | "
                   f"{cal[0]} | {cal[1]} | {pre[0]} | {pre[1]} | {cause} | {chk} |")
    return out


def _identified_ranking_table(ranks: Sequence[Row], ranks_id: Sequence[Row], fits: Sequence[Fit]) -> list[str]:
    out = ["| section | the thesis says | holds, default inputs | holds, identified inputs (prediction) | "
           "what we find (identified inputs) | cause if not |", "|---|---|:---:|:---:|---|---|"]
    for a, b in zip(ranks, ranks_id):
        pred = idf.role(a.key, fits) == "prediction"
        out.append(f"| {a.section} | {a.quantity} | {'yes' if a.holds else '**no**'} | "
                   f"{('yes' if b.holds else '**no**') if pred else ''} | {b.ours if pred else a.ours} | "
                   f"{(b if pred else a).cause} |")
    return out


def _identification_section(fits: Sequence[Fit], t_fit: float, amp_cost: float, n_amp: int, seed: int,
                            by_input: dict[str, dict[str, int]]) -> list[str]:
    out = ["## The lost inputs, identified from the thesis' own numbers", "",
           f"`python scenarios/reproduce_thesis.py --identify` (seed {seed}): for each input lost with its figure, the "
           "free parameters below are fitted (bounded `scipy.optimize.least_squares` in log coordinates, from the "
           f"documented default and {idf.STARTS} seeded random starts, at most {idf.MAX_NFEV} evaluations each) to a "
           "named *calibration* set of thesis numbers, each weighted by the precision the thesis prints (half a unit "
           "of its last digit, at least 1 %). Every other row that uses the input is a *prediction*: computed with "
           "the fitted input, never fitted. The uncertainty is the linearised one, (J^T J)^-1 from the weighted "
           "residuals' Jacobian (scaled by chi^2/dof when the fit has degrees of freedom left), propagated to each "
           "prediction. The model is never tuned: only the inputs' parameters move, within the bounds stated. "
           "\"Range\" in the checks: what inputs over the whole box of bounds "
           f"({idf.RANGE_POINTS} log-spaced points per parameter, held ones too) give.", "",
           "| input | parameter | default | identified | bounds | why these bounds | calibration set | chi^2 / dof | "
           "model runs | wall time |", "|---|---|---:|---:|---|---|---|---:|---:|---:|"]
    for f in fits:
        first = True
        for p in f.lost.parameters:
            val = f.values[p.name]
            ident = (f"{val:.4g} ± {f.std[p.name]:.2g}" if p.name in f.std else f"{val:.4g} (held)")
            if p.name in f.at_bound:
                ident += " (at a bound)"
            cal = ", ".join(f"{k} ({f.calibration[k][0]:g})" for k in f.lost.calibration) if first else ""
            stats = (f"{f.chi2:.3g} / {f.dof}", str(f.evaluations), f"{f.seconds:.1f} s") if first else ("", "", "")
            out.append(f"| {f.lost.name} ({f.lost.figure}) | {p.name} [{p.unit}] | "
                       f"{studies.INPUTS[f.lost.study][p.name]:.4g} | {ident} | {p.lower:.4g}-{p.upper:.4g} | "
                       f"{p.reason} | {cal} | {stats[0]} | {stats[1]} | {stats[2]} |")
            first = False
    out += ["", "What each identified input does (rows within 2 %; rankings that hold):", "",
            "| input | calibration rows within 2 % | prediction rows within 2 %, identified | the same, default input | "
            "rankings, default input | rankings, identified |", "|---|---:|---:|---:|---:|---:|"]
    for name, c in by_input.items():
        out.append(f"| {name} | {c['calibration_within']} of {c['calibration']} | {c['prediction_within']} of "
                   f"{c['prediction']} | {c['prediction_default_within']} of {c['prediction']} | "
                   f"{c['rankings_default_hold']} of {c['rankings']} | {c['rankings_identified_hold']} of {c['rankings']} |")
    out += ["", f"Fits and range checks: {t_fit:.1f} s, {sum(f.evaluations for f in fits)} model runs. Amplitude checks "
            f"of the rows blamed on quadratic damping: {n_amp} transmissibility sweeps of "
            f"{len(causes.CHECK_FREQUENCIES)} frequencies, {amp_cost:.1f} s."]
    return out


def _still_out_table(rows: Sequence[Row], rows_id: Sequence[Row], checks: Checks, fits: Sequence[Fit]) -> list[str]:
    out = ["| section | quantity | thesis | ours | difference | cause | supported by a computed check | the check |",
           "|---|---|---:|---:|---:|---|:---:|---|"]
    for a, r in zip(rows, rows_id):
        if r.relative is None or _within(r):
            continue
        cs = checks.get(readings.row_id(r), [])
        sup = "yes" if any(c.supported for c in cs) else ("**no**" if cs else "no check")
        out.append(f"| {r.section} | {r.quantity} | {_cell(r.thesis)} | {_cell(r.ours)} | {_diff(r.relative)} | "
                   f"{_cause(a, r, fits)} | {sup} | {'; '.join(c.text for c in cs)} |")
    return out


def _ranking_table(rows: Sequence[reproduction.Row]) -> list[str]:
    out = ["| section | the thesis says | holds here | what we find | cause if not |", "|---|---|:---:|---|---|"]
    for r in rows:
        out.append(f"| {r.section} | {r.quantity} | {'yes' if r.holds else '**no**'} | {r.ours} | {r.cause} |")
    return out


def _fidelity_section(fid: FidelityData) -> list[str]:
    """Beyond the thesis: what the compressible model changes (Sec. 6.4's future work)."""
    out = ["## Two fidelity levels: the thesis' incompressible model and the compressible one", "",
           "Not a thesis number: the thesis' Sec. 6.4 asks for fluid compressibility and unsteady pipe flow.",
           "Every value below is from `fidelity=\"compressible\"` with the default `hl.CompressibleHydraulics()`",
           "(oil 1.5 GPa, rigid walls, no air, 0.15 m fluid columns, Merritt's laminar orifice blend (181 Pa for 3e-4 m²), laminar-turbulent pipes",
           "with entry/exit losses, one pipe segment, polytropic gas) beside the thesis model; docs/model.md has the",
           "equations.", "",
           "### Modes linearised at static equilibrium (no gravity roll moment)", "",
           "| suspension | fidelity | sprung roll [Hz] | ζ roll | sprung bounce [Hz] | ζ bounce | hydraulic modes [Hz] | fastest real mode |",
           "|---|---|---:|---:|---:|---:|---|---:|"]
    for m in fid["modes"]:
        hyd = ", ".join(f"{f:.0f}" for f in m["hydraulic_hz"]) or "none"
        fast = "none" if not np.isfinite(m["fastest_s"]) else f"{1e6 * m['fastest_s']:.1f} µs"
        out.append(f"| {m['preset']} | {m['fidelity']} | {m['roll_hz']:.3f} | {m['roll_zeta']:.4f} | "
                   f"{m['bounce_hz']:.3f} | {m['bounce_zeta']:.4f} | {hyd} | {fast} |")
    out += ["", "The damping ratios differ because the two orifice laws differ at small flow: the thesis' turbulent",
            "orifice has zero slope at zero flow (no linear damping: ζ comes from the tyres alone), the compressible",
            "model's blend is laminar below the orifice's own Δp_t (Merritt), so the linearised model has orifice damping. Large motions see the",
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


def _lift_off_summary(rows: Sequence[reproduction.LiftOffRow], text: Sequence[tuple[Row, Row]]) -> list[str]:
    """The summary's bullet on the lift-off section (none without its rows)."""
    if not rows:
        return []
    off = [r for r in rows if r["off_ground"] > 0.0]
    change, what = max(((r["push"][k] / r["pull"][k] - 1.0, f"{label}, {r['study']}, {r['preset']}")
                        for r in rows for k, label, _ in reproduction.LIFT_OFF_STUDIES[r["study"]] if r["pull"][k]),
                       key=lambda c: abs(c[0]))
    flips = sum(a.holds != b.holds for a, b in text)
    return [f"- **Tyre lift-off** (a finding of our own, its section below). With a tyre that can only push,",
            f"  {len(off)} of {len(rows)} runs of the bump and step studies leave the ground (for up to "
            f"{max((r['off_ground'] for r in rows), default=0.0):.3f} s); the peaks move by up to "
            f"{100 * change:+.0f} % ({what}),",
            f"  and {flips} of the text's {len(text)} rankings on these studies change their verdict. The rows keep "
            "the thesis' tyre that can pull."]


def _lift_off_section(rows: Sequence[reproduction.LiftOffRow], text: Sequence[tuple[Row, Row]],
                      seconds: float) -> list[str]:
    """A finding of our own: the bump and step studies again with a tyre that can only push
    (none without its rows)."""
    if not rows:
        return []
    ranked = reproduction.lift_off_rankings(rows)
    off = [r for r in rows if r["off_ground"] > 0.0]
    changed = [(a, b) for a, b in text if a.holds != b.holds]
    out = ["## A finding of our own: tyre lift-off in the bump and step studies", "",
           "The thesis' tyre is a linear spring that can pull (reading notes item 9). Every row above keeps that",
           "reading (`tyre_lift_off=False`, `hydrolink.thesis.presets`), as the frequency responses keep the thesis'",
           "reading of the gravity term; here the bump and step studies run again, same inputs and grid, with",
           f"`tyre_lift_off=True`, the default a user gets ({seconds:.1f} s of simulation,",
           "`hydrolink.thesis.reproduction.lift_off_runs`). \"min load\" is the smallest total tyre force over the",
           "static tyre load (below 0: the thesis' tyre pulls the axle down), \"pulling\" the longest time one tyre of",
           "the thesis pulls, \"off the ground\" the longest time one tyre spends off the road with lift-off (the",
           "wheel leaves as the load reaches 0 and flies on until it lands). Sampled every 2 ms.", "",
           f"- {len(off)} of {len(rows)} runs leave the ground with lift-off ("
           + ", ".join(sorted({r['study'] for r in off})) + "); the longest flight "
           f"{max((r['off_ground'] for r in rows), default=0.0):.3f} s.",
           f"- Of the text's {len(text)} rankings on these studies, {sum(bool(a.holds) for a, _ in text)} hold with the "
           f"thesis' tyre and {sum(bool(b.holds) for _, b in text)} with lift-off"
           + (": " + "; ".join(f"{a.key} {'holds' if a.holds else 'fails'} with the thesis' tyre, "
                               f"{'holds' if b.holds else 'fails'} with lift-off ({b.ours})" for a, b in changed)
              if changed else "; no ranking changes its verdict") + ".",
           ]
    for (study, key), (pull, push) in ranked.items():
        label = next(lab for k, lab, _ in reproduction.LIFT_OFF_STUDIES[study] if k == key)
        mine = [r for r in rows if r["study"] == study]
        worst = max(mine, key=lambda r: abs(r["push"][key] / r["pull"][key] - 1.0))
        out.append(f"- {studies.TITLES[study].split(' (')[0]}, {label}, lowest first: "
                   + (f"{' < '.join(pull)} with either tyre" if pull == push else
                      f"{' < '.join(pull)} with the thesis' tyre, {' < '.join(push)} with lift-off (the order changes)")
                   + f"; the largest change {100 * (worst['push'][key] / worst['pull'][key] - 1.0):+.1f} % "
                   f"({worst['preset']}).")
    out += ["", "| study | suspension | number | thesis' tyre | lift-off | change | min load, thesis' tyre | "
            "min load, lift-off | pulling [s] | off the ground [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for i, (key, label, unit) in enumerate(reproduction.LIFT_OFF_STUDIES[r["study"]]):
            a, b = r["pull"][key], r["push"][key]
            tail = (f"| {r['min_load_pull']:.2f} | {r['min_load_push']:.2f} | {r['pulling']:.3f} | {r['off_ground']:.3f} |"
                    if i == 0 else "| | | | |")
            out.append(f"| {r['study'] if i == 0 else ''} | {r['preset'] if i == 0 else ''} | {label} [{unit}] | {a:.4g} "
                       f"| {b:.4g} | {100 * (b / a - 1.0) if a else 0.0:+.1f} % {tail}")
    return out + [""]


def _identify(args: argparse.Namespace, d: Chapter4, d5: Chapter5) -> Identified:
    """--identify: both readings (hydrolink.thesis.identification.both_readings) as report
    sections."""
    b = readings.both_readings(d, d5, seed=idf.SEED if args.seed is None else args.seed, progress=not args.no_progress)
    fits, checks = b["fits"], b["checks"]
    print(f"identification (seed {b['seed']}): fits and range checks {b['t_fit']:.1f} s "
          f"({sum(f.evaluations for f in fits)} model runs), amplitude checks {b['t_amp']:.1f} s ({b['n_amp']} sweeps); "
          + "; ".join(f"{f.lost.name}: " + ", ".join(f"{k} {v:.4g}" for k, v in f.values.items()) for f in fits))
    summary = ["Counts per chapter (`hydrolink.thesis.readings.both_readings`, from this run; "
               "tests/python/test_reproduction.py regenerates them and compares):", "",
               "| chapter | numbers | within 2 %, default inputs | calibration rows | calibration within 2 % "
               "(identified) | prediction rows | prediction within 2 % (identified) | rows using no lost input | "
               "within 2 % | still out | still out, cause supported by a computed check |",
               "|---|" + "---:|" * len(readings.TALLY_COLUMNS)]
    for name, t in b["tally"].items():
        summary.append(f"| {name} | " + " | ".join(str(t[c]) for c in readings.TALLY_COLUMNS) + " |")
    summary += ["", "| chapter | rankings | hold, default inputs | hold, identified inputs | of them predictions | "
                "predictions that hold |", "|---|" + "---:|" * len(readings.TALLY_RANKING_COLUMNS)]
    for name, k in b["tally_rankings"].items():
        summary.append(f"| {name} | " + " | ".join(str(k[c]) for c in readings.TALLY_RANKING_COLUMNS) + " |")
    summary += ["", "Identified inputs: " + "; ".join(
        f"{f.lost.name} ({f.lost.figure}) " + ", ".join(
            f"{p}" + (f" {v:.3g} ± {f.std[p]:.2g}" if p in f.std else f" {v:.3g} held") for p, v in f.values.items())
        for f in fits) + ". The rows still out, their causes and the computations that check them are listed under "
        "\"Rows still out\"; the default inputs stay the scenarios' (`hydrolink.thesis.studies.INPUTS`).", ""]
    sections = [*_identification_section(fits, b["t_fit"], b["t_amp"], b["n_amp"], b["seed"], readings.tally_by_input(b)), "",
                "## Rows still out (identified inputs where a row uses one)", "",
                "A cause counts as supported when a computation that could refute it does not. Chapter 3-4:", "",
                *_still_out_table(b["rows"], b["rows_id"], checks, fits), "", "Chapter 5:", "", *_still_out_table(b["rows5"], b["rows5_id"], checks, fits), ""]
    return {"summary": summary, "sections": sections,
            "numbers": _identified_table(b["rows"], b["rows_id"], fits, checks),
            "numbers5": _identified_table(b["rows5"], b["rows5_id"], fits, checks),
            "rankings": _identified_ranking_table(b["ranks"], b["ranks_id"], fits),
            "rankings5": _identified_ranking_table(b["ranks5"], b["ranks5_id"], fits)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "docs", help="folder for reproduction.md and reproduction/")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--identify", action="store_true",
                    help="identify the lost inputs from the thesis' numbers and check every gap's cause (adds ~1-2 min)")
    ap.add_argument("--seed", type=int, default=None, help="seed of the fits' random starts (default 19)")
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
    fid = FidelityData(modes=fidelity.mode_table(("unconnected", "IC-3")), conv=fidelity.convergence(),
               sweeps=fidelity.sweeps(("IC-3",), progress=not args.no_progress),
               bump=fidelity.both(thesis_preset("IC-3"), road=hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase"),
                                  t_end=2.0, dt=1e-3))
    t_compute += time.perf_counter() - tf
    fig = figures.fidelity_figure(fid["bump"], fid["conv"], fid["sweeps"],
                                   "IC-3: the thesis' incompressible model vs the compressible one")
    written.append((plotting.save(fig, figdir / "fidelity_comparison.png"),
                    "Beyond the thesis: incompressible vs compressible hydraulics, IC-3"))
    tl = time.perf_counter()
    lifted = reproduction.lift_off_runs(d)
    t_lift = time.perf_counter() - tl
    lift = reproduction.lift_off_effect(d, lifted)
    lift_text = reproduction.lift_off_text_rankings(d, lifted)
    t_compute += t_lift
    rows = reproduction.numbers(d)
    rows5 = reproduction.numbers5(d5)
    ranks5 = reproduction.rankings5(d5)
    ranks = reproduction.rankings(d)
    verdict = reproduction.gravity_verdict(d)
    ident = _identify(args, d, d5) if args.identify else None
    elapsed = time.perf_counter() - t0
    n_sweeps = sum(len(s) for s in d["sweeps"].values())
    n_freq = len(studies.SWEEP_FREQUENCIES)

    def agreeing(rs: Sequence[reproduction.Row]) -> int:
        return sum(1 for r in rs if r.relative is not None and abs(r.relative) <= reproduction.AGREE)

    agree = agreeing(rows)
    lines = [
        "# Reproduction of the thesis, Chapters 3 to 5",
        "",
        "P. Liu, *An analytical study of ride and handling performance of an interconnected vehicle suspension*,",
        "MASc thesis, Concordia University, 1994, with the corrections of the thesis reading notes (`../shared/spec/NOTES.md` beside the checkout, not in this repository).",
        "",
        f"Generated by `python scenarios/reproduce_thesis.py{' --identify' if ident else ''}` in {elapsed:.1f} s ({t_compute:.1f} s of it simulation:",
        f"5 time studies of 5 suspensions, {n_sweeps} transmissibility sweeps of {n_freq} frequencies, and Chapter 5's",
        "damper studies, 4 more sweeps and 6 random-road runs of 60 s"
        + ("; the identification's fits and cause checks, their cost given below" if ident else "") + ") on",
        f"{describe()}, hydrolink {hl.__version__}, numpy {np.__version__}, scipy {scipy.__version__}.",
        "Regenerate it with that command; every number below comes from that run. The identification's",
        "fits (scipy's least_squares, 0 degrees of freedom) may land elsewhere within their uncertainty under",
        "another numpy or scipy: the rows computed with an identified input then move in their last digits.",
        "",
        "Inputs whose shapes were lost with the thesis' figures use documented choices",
        "(`hydrolink.thesis.studies.INPUTS`): steady turn = rounded step to 2.5 m/s² with rate 4 1/s (Fig 4.1);",
        "lane change = one sine cycle of 0.3 g at 0.3 Hz (Fig 4.2); half-sine bumps 0.05 m over 0.2 s (Fig 4.4);",
        "rounded step 0.05 m with rate 30 1/s under the right tyre (Fig 4.5). Rows that depend on them say so."
        + (" The scenarios keep these defaults; the report shows beside them the inputs identified from the thesis' "
           "own numbers (the next sections)." if ident else ""),
        "",
        "## Summary",
        "",
        *(ident["summary"] if ident else []),
        f"- {agree} of {len(rows)} Chapter 3-4 numbers agree within {100 * reproduction.AGREE:.0f} %; every other row names its cause.",
        f"- {sum(bool(r.holds) for r in ranks)} of {len(ranks)} Chapter 3-4 rankings stated in the text hold here; "
        f"{sum(bool(r.holds) for r in ranks5)} of {len(ranks5)} of Chapter 5's.",
        f"- Chapter 5: {agreeing(rows5)} of {len(rows5)} numbers agree within "
        f"{100 * reproduction.AGREE:.0f} %; the multi-stage damper uses the reading notes' defaults (a_2 = 6.1e-4 m^2) and the",
        "  Chapter 5 fixed orifice is a_1 = 2e-4 m^2.",
        f"- **The gravity roll moment and Table 4.2.** With T = m_s h_2 (a_y + g θ_s) the damped sprung roll resonances",
        f"  of the 0.01 m sweep sit {100 * verdict[True]:.1f} % (mean) from Table 4.2; without the gravity term",
        f"  {100 * verdict[False]:.1f} %. The thesis' frequency responses "
        + ("evidently left the gravity term out" if verdict[False] < verdict[True] else "kept the gravity term")
        + "; its manoeuvres keep it (the steady-turn rolls 0.065/0.038 rad reproduce with it). hydrolink keeps it on",
        "  by default (`gravity_roll_moment=True`); `scenarios/transmissibility.py --no-gravity` gives the thesis' reading.",
        "  The Sec 4.5 rows (attenuation, transmissibility rankings) use that reading; Table 4.2 shows both.",
        *_lift_off_summary(lift, lift_text),
        "",
        *(ident["sections"] if ident else []),
        "## Numbers",
        "",
        *(ident["numbers"] if ident else _table(rows)),
        "", "## Rankings the text states", "", *(ident["rankings"] if ident else _ranking_table(ranks)),
        "", "## Chapter 5", "", "### Numbers", "", *(ident["numbers5"] if ident else _table(rows5)),
        "", "### Rankings the text states", "", *(ident["rankings5"] if ident else _ranking_table(ranks5)),
        "", *_fidelity_section(fid),
        "", *_lift_off_section(lift, lift_text, t_lift),
        "", "## Figures", "",
    ]
    for path, caption in written:
        rel = os.path.relpath(path, args.out)
        lines += [f"### {caption}", "", f"![{caption}]({rel})", ""]
    with atomic_path(args.out / "reproduction.md") as tmp:
        tmp.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out / 'reproduction.md'} and {len(written)} figures in {figdir} ({elapsed:.1f} s)")
    print(f"{agree}/{len(rows)} Chapter 3-4 numbers agree within {100 * reproduction.AGREE:.0f} %, "
          f"{sum(bool(r.holds) for r in ranks)}/{len(ranks)} rankings hold; Chapter 5: "
          f"{agreeing(rows5)}/{len(rows5)} numbers, {sum(bool(r.holds) for r in ranks5)}/{len(ranks5)} rankings")
    return 0


if __name__ == "__main__":
    sys.exit(main())
