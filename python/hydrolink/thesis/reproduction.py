"""The reproduction of the thesis' Chapters 3 and 4: every number it states, and every
ranking its text draws, computed with hydrolink and set beside it. Used by
scenarios/reproduce_thesis.py (the report) and by the tests (the rankings)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from collections.abc import Iterable, Mapping
from typing import Callable, Dict, List, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

from . import studies
from .._typing import FloatArray
from ..analysis.frequency_response import Resonances, Transmissibility, resonances
from ..analysis.metrics import Spectrum
from ..analysis.static import DamperCharacteristic, NaturalFrequencies, StaticProperties, natural_frequencies, static_properties
from ..config import DISPLAY_NAMES, PRESETS
from .presets import preset
from ..simulation import Result
from ..validity import collecting

IC = ("IC-1", "IC-2", "IC-3")
AGREE = 0.02  # |relative difference| we call agreement
#: Sec 4.5 (Figs 4.18-4.21) is read without the gravity roll moment: that reading
#: reproduces Table 4.2 (gravity_verdict); Table 4.2 rows show both.
FRF_GRAVITY = False


@dataclass
class Row:
    """One line of the report: what the thesis states beside what hydrolink computes."""

    section: str
    quantity: str
    thesis: object  # number, or the thesis' words for a ranking
    ours: object  # number, or what we find
    unit: str = ""
    cause: str = ""  # why they differ (empty: they agree)
    holds: Optional[bool] = None  # rankings: does the thesis' statement hold here?
    key: str = ""  # stable id of a ranking, for the tests

    @property
    def relative(self) -> Optional[float]:
        if isinstance(self.thesis, (int, float)) and isinstance(self.ours, (int, float)) and self.thesis != 0:
            return (self.ours - self.thesis) / abs(self.thesis)
        return None


def number(value: object) -> float:
    """A numeric thesis or ours value of a :class:`Row` as a float (a ranking's words are
    not one: TypeError)."""
    if not isinstance(value, (int, float)):
        raise TypeError(f"value: expected a number, got {value!r}")
    return float(value)


def run_study(study: str, overrides: Dict[str, float]) -> Dict[str, Result]:
    """studies.run of ``study`` on every preset with its input's ``overrides``."""
    # The overrides are the input's parameters (studies.INPUTS' keys), none of run()'s own names.
    return studies.run(study, **overrides)  # type: ignore[arg-type]


# -- the data ------------------------------------------------------------------------------------

#: Sweeps by (preset, mode) and their resonances.
Sweeps = Dict[Tuple[str, str], Transmissibility]


#: {study: overrides of studies.INPUTS' parameters} (the identified reading of the lost inputs).
Inputs = Dict[str, Dict[str, float]]


class StudyRuns(TypedDict):
    """The time studies of Chapter 4: all the rows of a lost input's study need
    (numbers_steady_turn etc., thesis/identification.py)."""

    runs: Dict[str, Dict[str, Result]]  #: by study, then preset
    summary: Dict[str, Dict[str, Dict[str, float]]]  #: by study, preset, metric


class Chapter4(StudyRuns):
    """What :func:`compute` returns."""

    static: Dict[str, StaticProperties]  #: by preset
    modes: Dict[str, NaturalFrequencies]  #: by preset
    curves: Dict[str, studies.StaticCurves]  #: by preset
    sweeps: Dict[bool, Sweeps]  #: by gravity roll moment on/off
    peaks: Dict[bool, Dict[Tuple[str, str], Resonances]]  #: the same


def compute(progress: bool = False, inputs: Optional[Inputs] = None, reuse: Optional[Chapter4] = None) -> Chapter4:
    """Everything the report needs: static properties, modes, the five time studies, and
    the transmissibility sweeps with and without the gravity roll moment. ``inputs``:
    {study: overrides of studies.INPUTS} (the identified reading); ``reuse``: a computed
    ``d`` whose input-independent parts (statics, modes, sweeps) are taken as they are."""
    inputs = inputs or {}
    runs = {s: run_study(s, inputs.get(s, {})) for s in studies.INPUTS}
    summary = {s: studies.summary(r) for s, r in runs.items()}
    if reuse is not None:
        return {"runs": runs, "summary": summary, "static": reuse["static"], "modes": reuse["modes"],
                "curves": reuse["curves"], "sweeps": reuse["sweeps"], "peaks": reuse["peaks"]}
    static = {n: static_properties(preset(n)) for n in PRESETS}
    modes = {n: natural_frequencies(preset(n)) for n in PRESETS}
    curves = studies.static_curves(PRESETS)
    sweeps = {g: studies.transmissibility_sweeps(PRESETS, gravity_roll_moment=g, progress=progress)
              for g in (True, False)}
    peaks = {g: {k: resonances(tr) for k, tr in sw.items()} for g, sw in sweeps.items()}
    return {"runs": runs, "summary": summary, "static": static, "modes": modes, "curves": curves,
            "sweeps": sweeps, "peaks": peaks}


def _rms_after(t: npt.ArrayLike, y: npt.ArrayLike, t0: float) -> float:
    sel = np.asarray(t) >= t0
    return float(np.sqrt(np.mean(np.asarray(y)[sel] ** 2)))


def _attenuation_from(tr: Transmissibility) -> float:
    """Frequency [Hz] above which T_xs stays below 1 (interpolated crossing)."""
    f, y = np.asarray(tr.freq), np.asarray(tr.sprung)
    above = np.flatnonzero(y >= 1.0)
    if above.size == 0:
        return float(f[0])
    i = above[-1]
    if i + 1 >= f.size:
        return float("nan")
    return float(f[i] + (1.0 - y[i]) * (f[i + 1] - f[i]) / (y[i + 1] - y[i]))


def _max_pipe_reynolds(d: Chapter4) -> float:
    """Largest pipe Reynolds number 4 rho |Q| / (pi mu D) over the time studies (Sec. 3.7)."""
    worst = 0.0
    for runs in d["runs"].values():
        for name in IC:
            r, cfg = runs[name], preset(name)
            a1 = max(cfg.side("rod_side_area"))
            q = a1 * np.abs(r.zd).max()  # the pipe into chamber I carries A_1 z'
            worst = max(worst, float(4 * cfg.density * q / (math.pi * cfg.viscosity * cfg.pipe_diameter)))
    return worst


# -- numbers -----------------------------------------------------------------------------------

TABLE_3_3 = {"unconnected": (14110, 960, 0.144, 470.4, 1.0), "anti-roll-bar": (14110, 960, 0.144, 735, 1.56),
             "IC-1": (14110, 960, 0.144, 735, 1.56), "IC-2": (14110, 960, 0.144, 735, 1.56),
             "IC-3": (14110, 610, 0.227, 735, 2.46)}
TABLE_4_1 = {  # damped [undamped] sprung, unsprung
    "unconnected": ((0.95, 1.23), (3.34, 7.55)), "anti-roll-bar": ((0.95, 1.23), (3.34, 7.55)),
    "IC-1": ((0.95, 1.23), (3.34, 7.55)), "IC-2": ((1.1, 1.23), (4.5, 7.55)), "IC-3": ((0.86, 1.0), (4.3, 7.38))}
TABLE_4_2 = {
    "unconnected": ((0.67, 0.76), (4.2, 7.31)), "anti-roll-bar": ((0.86, 0.97), (4.3, 7.43)),
    "IC-1": ((0.81, 0.97), (3.34, 7.43)), "IC-2": ((0.88, 0.97), (5.1, 7.43)), "IC-3": ((0.84, 0.97), (4.1, 7.43))}
TABLE_4_3 = {"computed": (1.21, 7.4, 0.74, 7.16), "measured": (1.49, 7.99, None, 9.99)}

LOST_4_1 = "input shape: the rise of Fig 4.1 is lost (ours: rate 4 1/s)"
LOST_4_1_AXLE = ("input shape: the rise of Fig 4.1 is lost; with ours (rate 4 1/s) the unconnected's larger steady axle "
                 "roll dominates; with a faster rise (rate 15 1/s or more) the overshoots of the anti-roll bar and IC-2 "
                 "exceed it and the statement holds")
LOST_4_2 = "input shape: the measured lane change of Fig 4.2 is lost (ours: one sine cycle, 0.3 g, 0.3 Hz)"
LOST_4_4 = "input shape: the bump size of Fig 4.4 is lost (ours: 0.05 m over 0.2 s); quadratic damping makes peaks depend on it"
LOST_4_5 = "input shape: the step of Fig 4.5 is lost (ours: 0.05 m, rate 30 1/s)"


def numbers(d: Chapter4) -> List[Row]:
    """The thesis' numbers of Chapters 3 and 4 beside ours."""
    rows: List[Row] = []
    names = {"load": ("load-carrying capacity", "kg"), "rate": ("suspension rate", "kN/m"),
             "defl": ("effective static deflection", "m"), "roll": ("roll stiffness", "kN m/rad"),
             "amp": ("roll stiffness amplification factor", "-")}
    for n in PRESETS:
        sp = d["static"][n]
        ours = (sp.load_capacity_mass, sp.suspension_rate / 1e3, sp.static_deflection, sp.roll_stiffness / 1e3,
                sp.roll_stiffness_amplification)
        for (k, (q, u)), th, o in zip(names.items(), TABLE_3_3[n], ours):
            cause = ""
            if abs(o - th) / th > AGREE:
                cause = "unexplained"
            elif n in ("IC-2", "IC-3") and k in ("load", "rate", "defl", "roll") and abs(o - th) / th > 1e-3:
                cause = "rounding: Table 3.2's IC-2/IC-3 struts carry 14115 kg, not 14110 (reading notes item 8)"
            rows.append(Row("Table 3.3", f"{q}, {DISPLAY_NAMES[n]}", th, o, u, cause))
    un, ic = d["static"]["unconnected"].roll_stiffness, d["static"]["IC-1"].roll_stiffness
    rows.append(Row("Sec 3.7", "roll stiffness of the unconnected suspension below the others", 0.36, 1 - un / ic, "-"))
    v = np.array([0.3])
    from ..analysis.static import damping_force_curve
    for n, th in (("IC-1", 2.0), ("IC-2", 2.0)):
        cfg = preset(n)
        ratio = damping_force_curve(cfg, v, "roll")[0] / damping_force_curve(cfg, v, "bounce")[0]
        rows.append(Row("Sec 3.7", f"roll / bounce damping force of one strut, {n} (\"nearly twice\")", th, float(ratio),
                        "-", "the thesis rounds: (beta+1)^3/(beta-1)^3 = 1.95 for beta = 9, eqs 3.47, 3.48"
                        if abs(ratio - th) / th > AGREE else ""))
    re = _max_pipe_reynolds(d)
    rows.append(Row("Sec 3.7", "largest pipe Reynolds number in the studies (\"much smaller than\" 2200)", 2200, re,
                    "-", "a bound, not a value: laminar pipe flow holds" if re < 2200 else "turbulent pipe flow: the laminar pipe model does not hold",
                    key="pipe_reynolds_bound"))

    rows += numbers_steady_turn(d) + numbers_lane_change(d) + numbers_in_phase_bump(d)

    for n in PRESETS:
        pk = d["peaks"][True][(n, "bounce")]
        nf = d["modes"][n]
        (ds, us), (du, uu) = TABLE_4_1[n]
        rows += [
            Row("Table 4.1", f"damped bounce resonance, sprung, {DISPLAY_NAMES[n]}", ds, pk.sprung.frequency, "Hz",
                "peak of the 0.01 m transmissibility; quadratic damping makes it amplitude dependent",
                key=f"table_4_1_damped_sprung_{n}"),
            Row("Table 4.1", f"undamped bounce frequency, sprung, {DISPLAY_NAMES[n]}", us, nf.bounce_sprung, "Hz"),
            Row("Table 4.1", f"damped bounce resonance, unsprung, {DISPLAY_NAMES[n]}", du, pk.unsprung.frequency, "Hz",
                "peak of the 0.01 m transmissibility; quadratic damping makes it amplitude dependent",
                key=f"table_4_1_damped_unsprung_{n}"),
            Row("Table 4.1", f"undamped bounce frequency, unsprung, {DISPLAY_NAMES[n]}", uu, nf.bounce_unsprung, "Hz")]
    for n in PRESETS:
        nf = d["modes"][n]
        (ds, us), (du, uu) = TABLE_4_2[n]
        for g, tag in ((False, "gravity roll moment off"), (True, "gravity roll moment on")):
            pk = d["peaks"][g][(n, "roll")]
            rows.append(Row("Table 4.2", f"damped roll resonance, sprung, {DISPLAY_NAMES[n]}, {tag}", ds,
                            pk.sprung.frequency, "Hz", "quadratic damping makes it amplitude dependent" if not g
                            else "the thesis' sweep left the gravity term out (see the summary)",
                            key=f"table_4_2_damped_sprung_{n}_gravity_{'on' if g else 'off'}"))
            rows.append(Row("Table 4.2", f"damped roll resonance, unsprung, {DISPLAY_NAMES[n]}, {tag}", du,
                            pk.unsprung.frequency, "Hz", "quadratic damping makes it amplitude dependent",
                            key=f"table_4_2_damped_unsprung_{n}_gravity_{'on' if g else 'off'}"))
        cause = "" if n == "unconnected" else ("reading notes item 6: the 2-DOF roll problem with 735 kN m/rad gives 0.94 Hz; "
                                               "0.97 is unexplained")
        rows.append(Row("Table 4.2", f"undamped roll frequency, sprung, {DISPLAY_NAMES[n]}", us, nf.roll_sprung, "Hz", cause))
        rows.append(Row("Table 4.2", f"undamped roll frequency, unsprung, {DISPLAY_NAMES[n]}", uu, nf.roll_unsprung, "Hz"))
    damped = d["modes"]["unconnected"].damped(0.2)
    for q, stated, o in zip(("bounce, sprung", "bounce, unsprung", "roll, sprung", "roll, unsprung"),
                            TABLE_4_3["computed"],
                            (damped.bounce_sprung, damped.bounce_unsprung, damped.roll_sprung, damped.roll_unsprung)):
        rows.append(Row("Table 4.3", f"computed (zeta = 0.2) natural frequency, unconnected, {q}", stated, o, "Hz"))
    for q, th, o in zip(("bounce, sprung", "bounce, unsprung", "roll, unsprung"), (1.49, 7.99, 9.99),
                        (damped.bounce_sprung, damped.bounce_unsprung, damped.roll_unsprung)):
        rows.append(Row("Table 4.3", f"measured natural frequency, {q} (the bus, not the model)", th, o, "Hz",
                        "measurement: the thesis blames torque-rod bushings (bounce) and anti-roll stiffeners and "
                        "Panhard rods (axle roll)"))
    sw = d["sweeps"][FRF_GRAVITY]
    for n, th in (("IC-3", 1.5), ("IC-2", 2.0), ("unconnected", 4.0), ("IC-1", 4.0)):
        rows.append(Row("Sec 4.5", f"bounce vibration attenuation (T_xs < 1) from, {DISPLAY_NAMES[n]}", th,
                        _attenuation_from(sw[(n, "bounce")]), "Hz", "read off Fig 4.18 by the thesis",
                        key=f"sec4_5_attenuation_{n}"))
    for row in rows:
        if not row.cause and row.relative is not None and abs(row.relative) > AGREE:
            row.cause = "unexplained"
    return rows


# The rows of the studies whose inputs were lost with the figures, one builder per study:
# the report and the identification of those inputs (thesis/identification.py) compute
# them with the same code. Each needs only d["runs"][study] and d["summary"][study].

def numbers_steady_turn(d: StudyRuns) -> List[Row]:
    st = d["summary"]["steady_turn"]
    rows = [Row("Sec 4.3.1", "steady sprung roll, unconnected", 0.065, st["unconnected"]["final_roll"], "rad",
                key="steady_turn_final_roll_unconnected")]
    for n in IC + ("anti-roll-bar",):
        rows.append(Row("Sec 4.3.1", f"steady sprung roll, {DISPLAY_NAMES[n]}", 0.038, st[n]["final_roll"], "rad",
                        "" if n != "anti-roll-bar" else "the text says only \"similar\"; the bar's roll stiffness "
                        "falls least with roll (Fig 3.6), so it rolls least", key=f"steady_turn_final_roll_{n}"))
    rows.append(Row("Sec 4.3.1", "roll oscillation frequency, unconnected", 0.63, st["unconnected"]["roll_frequency"], "Hz",
                    LOST_4_1 + "; read off the figure by the thesis", key="steady_turn_roll_frequency_unconnected"))
    for n in IC + ("anti-roll-bar",):
        rows.append(Row("Sec 4.3.1", f"roll oscillation frequency, {DISPLAY_NAMES[n]} (\"near 0.8 Hz\")", 0.8,
                        st[n]["roll_frequency"], "Hz", "an approximate value in the text",
                        key=f"steady_turn_roll_frequency_{n}"))
    return rows


def numbers_lane_change(d: StudyRuns) -> List[Row]:
    lc = d["summary"]["lane_change"]
    rows = [Row("Sec 4.3.2", "peak sprung roll in the lane change, unconnected", 0.09, lc["unconnected"]["peak_roll"],
                "rad", LOST_4_2, key="lane_change_peak_roll_unconnected")]
    for n in IC:
        rows.append(Row("Sec 4.3.2", f"peak sprung roll in the lane change, {DISPLAY_NAMES[n]} (\"approximately\")", 0.062,
                        lc[n]["peak_roll"], "rad", LOST_4_2, key=f"lane_change_peak_roll_{n}"))
    return rows


def numbers_in_phase_bump(d: StudyRuns) -> List[Row]:
    rows = []
    ib = d["runs"]["in_phase_bump"]
    for n in ("unconnected", "anti-roll-bar", "IC-1", "IC-2"):
        f = studies.free_oscillation_frequency(ib[n].t, ib[n].bounce, ib[n].qd[:, 0])
        rows.append(Row("Sec 4.4", f"free bounce oscillation after the in-phase bump (below 20 % of its peak), "
                        f"{DISPLAY_NAMES[n]} (\"near 1.2 Hz\")", 1.2, f, "Hz", "an approximate value in the text",
                        key=f"in_phase_bump_free_frequency_{n}"))
    f = studies.free_oscillation_frequency(ib["IC-3"].t, ib["IC-3"].bounce, ib["IC-3"].qd[:, 0])
    rows.append(Row("Sec 4.4", "free bounce oscillation after the in-phase bump (below 20 % of its peak), IC-3 "
                    "(\"near 1 Hz\")", 1.0, f, "Hz", "an approximate value in the text",
                    key="in_phase_bump_free_frequency_IC-3"))
    acc = d["summary"]["in_phase_bump"]
    for n in ("IC-2", "IC-3"):
        ratio = acc[n]["peak_vertical_acceleration"] / acc["unconnected"]["peak_vertical_acceleration"]
        rows.append(Row("Sec 4.4", f"peak vertical acceleration, in-phase bump, {n} / unconnected (\"nearly 50 %\")", 0.5,
                        ratio, "-", LOST_4_4, key=f"in_phase_bump_acceleration_ratio_{n}"))
    return rows


# -- rankings ------------------------------------------------------------------------------------

@dataclass
class Ranking:
    key: str
    section: str
    statement: str
    test: Callable[[Chapter4], bool]
    finding: Callable[[Chapter4], str]
    cause: str = ""


def _s(d: Chapter4, study: str, metric: str) -> Dict[str, float]:
    return {n: v[metric] for n, v in d["summary"][study].items()}


def _lowest(values: Mapping[str, float], among: Optional[Iterable[str]] = None) -> str:
    return min(among or list(values), key=lambda n: values[n])


def _highest(values: Mapping[str, float], among: Optional[Iterable[str]] = None) -> str:
    return max(among or list(values), key=lambda n: values[n])


def _fmt(values: Mapping[str, float], unit: str) -> str:
    return ", ".join(f"{n} {v:.4g}" for n, v in sorted(values.items(), key=lambda kv: kv[1])) + f" {unit}"


def _ranked(values: Mapping[str, float]) -> List[str]:
    """The names, lowest value first."""
    return sorted(values, key=lambda n: values[n])


def _sw(d: Chapter4, n: str, mode: str) -> Transmissibility:
    return d["sweeps"][FRF_GRAVITY][(n, mode)]


def _band(tr: Transmissibility, lo: float, hi: float, which: str = "sprung") -> FloatArray:
    f = np.asarray(tr.freq)
    sel = (f >= lo) & (f <= hi)
    values = tr.sprung if which == "sprung" else tr.unsprung
    return np.asarray(values, float)[sel]


RANKINGS: List[Ranking] = [
    Ranking("steady_turn_ic1_lowest_peak_roll", "Sec 4.3.1", "IC-1 gives the lowest peak sprung roll under the steady turn",
            lambda d: _lowest(_s(d, "steady_turn", "peak_roll")) == "IC-1",
            lambda d: _fmt(_s(d, "steady_turn", "peak_roll"), "rad")),
    Ranking("steady_turn_ic3_second", "Sec 4.3.1", "IC-3 gives the second lowest peak sprung roll",
            lambda d: _ranked(_s(d, "steady_turn", "peak_roll"))[1] == "IC-3",
            lambda d: _fmt(_s(d, "steady_turn", "peak_roll"), "rad")),
    Ranking("steady_turn_arb_third", "Sec 4.3.1", "the anti-roll bar gives the third lowest peak sprung roll",
            lambda d: _ranked(_s(d, "steady_turn", "peak_roll"))[2] == "anti-roll-bar",
            lambda d: _fmt(_s(d, "steady_turn", "peak_roll"), "rad")),
    Ranking("steady_turn_ic2_largest_of_ic", "Sec 4.3.1", "IC-2 gives the largest peak sprung roll of the interconnected",
            lambda d: _highest(_s(d, "steady_turn", "peak_roll"), IC) == "IC-2",
            lambda d: _fmt({n: _s(d, "steady_turn", "peak_roll")[n] for n in IC}, "rad")),
    Ranking("steady_turn_unconnected_largest_roll_rate", "Sec 4.3.1", "the unconnected suspension gives the largest peak roll velocity",
            lambda d: _highest(_s(d, "steady_turn", "peak_roll_rate")) == "unconnected",
            lambda d: _fmt(_s(d, "steady_turn", "peak_roll_rate"), "rad/s")),
    Ranking("steady_turn_ic1_smallest_roll_rate", "Sec 4.3.1", "IC-1 gives the smallest peak roll velocity",
            lambda d: _lowest(_s(d, "steady_turn", "peak_roll_rate")) == "IC-1",
            lambda d: _fmt(_s(d, "steady_turn", "peak_roll_rate"), "rad/s")),
    Ranking("steady_turn_unconnected_largest_steady_axle_roll", "Sec 4.3.1", "the unconnected suspension gives the largest steady axle roll",
            lambda d: _highest(_s(d, "steady_turn", "final_axle_roll")) == "unconnected",
            lambda d: _fmt(_s(d, "steady_turn", "final_axle_roll"), "rad")),
    Ranking("steady_turn_axle_peak_ic2_largest", "Sec 4.3.1", "IC-2 gives the largest peak axle roll",
            lambda d: _highest(_s(d, "steady_turn", "peak_axle_roll")) == "IC-2",
            lambda d: _fmt(_s(d, "steady_turn", "peak_axle_roll"), "rad"), LOST_4_1_AXLE),
    Ranking("steady_turn_axle_peak_ic1_lowest", "Sec 4.3.1", "IC-1 gives the lowest peak axle roll",
            lambda d: _lowest(_s(d, "steady_turn", "peak_axle_roll")) == "IC-1",
            lambda d: _fmt(_s(d, "steady_turn", "peak_axle_roll"), "rad")),
    Ranking("steady_turn_axle_peak_unconnected_below_arb_ic2", "Sec 4.3.1",
            "the unconnected suspension's peak axle roll is below the anti-roll bar's and IC-2's",
            lambda d: (lambda v: v["unconnected"] < min(v["anti-roll-bar"], v["IC-2"]))(_s(d, "steady_turn", "peak_axle_roll")),
            lambda d: _fmt(_s(d, "steady_turn", "peak_axle_roll"), "rad"), LOST_4_1_AXLE),
    Ranking("lane_change_interconnected_limit_roll", "Sec 4.3.2", "every interconnected suspension rolls less than the unconnected in the lane change",
            lambda d: all(_s(d, "lane_change", "peak_roll")[n] < _s(d, "lane_change", "peak_roll")["unconnected"] for n in IC),
            lambda d: _fmt(_s(d, "lane_change", "peak_roll"), "rad")),
    Ranking("lane_change_unconnected_largest_axle_roll", "Sec 4.3.2", "the unconnected suspension's axle rolls slightly more than the others'",
            lambda d: _highest(_s(d, "lane_change", "peak_axle_roll")) == "unconnected",
            lambda d: _fmt(_s(d, "lane_change", "peak_axle_roll"), "rad")),
    Ranking("lane_change_unconnected_lags", "Sec 4.3.2", "the unconnected suspension's roll lags the excitation most",
            lambda d: (lambda lag: lag["unconnected"] > max(lag[n] for n in IC))(_lags(d)),
            lambda d: _fmt(_lags(d), "s (peak roll after peak a_y)")),
    Ranking("in_phase_ic1_like_unconnected", "Sec 4.4", "IC-1's peak bounce is like the unconnected's and larger than IC-2's and IC-3's",
            lambda d: (lambda v: abs(v["IC-1"] / v["unconnected"] - 1) < 0.05 and v["IC-1"] > max(v["IC-2"], v["IC-3"]))(
                _s(d, "in_phase_bump", "peak_bounce")),
            lambda d: _fmt(_s(d, "in_phase_bump", "peak_bounce"), "m")),
    Ranking("in_phase_ic3_decays_faster_than_ic2", "Sec 4.4", "IC-3's bounce decays faster than IC-2's",
            lambda d: _decay(d, "in_phase_bump", "IC-3", 0) < _decay(d, "in_phase_bump", "IC-2", 0),
            lambda d: f"RMS x_s after 1.5 s: IC-3 {_decay(d, 'in_phase_bump', 'IC-3', 0):.3g} m, IC-2 {_decay(d, 'in_phase_bump', 'IC-2', 0):.3g} m"),
    Ranking("out_of_phase_ic2_lowest_roll", "Sec 4.4", "IC-2 gives the lowest peak roll under the out-of-phase bump",
            lambda d: _lowest(_s(d, "out_of_phase_bump", "peak_roll")) == "IC-2",
            lambda d: _fmt(_s(d, "out_of_phase_bump", "peak_roll"), "rad")),
    Ranking("out_of_phase_ic2_lowest_roll_acc", "Sec 4.4", "IC-2 gives the lowest peak roll acceleration under the out-of-phase bump",
            lambda d: _lowest(_s(d, "out_of_phase_bump", "peak_roll_acceleration")) == "IC-2",
            lambda d: _fmt(_s(d, "out_of_phase_bump", "peak_roll_acceleration"), "rad/s^2")),
    Ranking("out_of_phase_ic1_largest_roll_acc", "Sec 4.4", "IC-1 gives a considerably larger peak roll acceleration",
            lambda d: _highest(_s(d, "out_of_phase_bump", "peak_roll_acceleration")) == "IC-1",
            lambda d: _fmt(_s(d, "out_of_phase_bump", "peak_roll_acceleration"), "rad/s^2")),
    Ranking("out_of_phase_arb_no_influence", "Sec 4.4", "the anti-roll bar has no significant influence (within 10 %) on the peak roll",
            lambda d: (lambda v: abs(v["anti-roll-bar"] / v["unconnected"] - 1) < 0.1)(_s(d, "out_of_phase_bump", "peak_roll")),
            lambda d: _fmt({n: _s(d, "out_of_phase_bump", "peak_roll")[n] for n in ("unconnected", "anti-roll-bar")}, "rad")),
    Ranking("out_of_phase_ic3_slightly_above_arb", "Sec 4.4", "IC-3's peak roll is slightly larger than the anti-roll bar's",
            lambda d: (lambda v: 1.0 < v["IC-3"] / v["anti-roll-bar"] < 1.15)(_s(d, "out_of_phase_bump", "peak_roll")),
            lambda d: _fmt({n: _s(d, "out_of_phase_bump", "peak_roll")[n] for n in ("IC-3", "anti-roll-bar")}, "rad")),
    Ranking("step_unconnected_ic1_larger_vertical_acc", "Sec 4.4", "unconnected and IC-1 peak vertical accelerations exceed IC-2's and IC-3's under the right-wheel step",
            lambda d: (lambda v: min(v["unconnected"], v["IC-1"]) > max(v["IC-2"], v["IC-3"]))(_s(d, "right_wheel_step", "peak_vertical_acceleration")),
            lambda d: _fmt(_s(d, "right_wheel_step", "peak_vertical_acceleration"), "m/s^2")),
    Ranking("step_ic2_decays_slowest", "Sec 4.4", "IC-2's vertical acceleration decays slower than the unconnected's, IC-1's and IC-3's",
            lambda d: all(_decay(d, "right_wheel_step", "IC-2", 1) > _decay(d, "right_wheel_step", n, 1) for n in ("unconnected", "IC-1", "IC-3")),
            lambda d: "RMS vertical acceleration after 1.5 s: " + ", ".join(
                f"{n} {_decay(d, 'right_wheel_step', n, 1):.3g}" for n in ("unconnected", "IC-1", "IC-2", "IC-3")) + " m/s^2"),
    Ranking("step_arb_raises_roll_acc", "Sec 4.4", "the anti-roll bar raises the roll response to a one-wheel input",
            lambda d: (lambda v: v["anti-roll-bar"] > v["unconnected"])(_s(d, "right_wheel_step", "peak_roll_acceleration")),
            lambda d: _fmt({n: _s(d, "right_wheel_step", "peak_roll_acceleration")[n] for n in ("unconnected", "anti-roll-bar")}, "rad/s^2")),
    Ranking("tr_unconnected_ic1_lowest_bounce_peak", "Sec 4.5", "unconnected and IC-1 give the lowest sprung bounce transmissibility at resonance",
            lambda d: (lambda v: max(v["unconnected"], v["IC-1"]) < min(v["IC-2"], v["IC-3"]))(_peaks(d, "bounce", "sprung")),
            lambda d: _fmt(_peaks(d, "bounce", "sprung"), "")),
    Ranking("tr_ic3_between_ic1_ic2", "Sec 4.5", "IC-3's sprung bounce peak lies between IC-1's and IC-2's",
            lambda d: (lambda v: v["IC-1"] < v["IC-3"] < v["IC-2"])(_peaks(d, "bounce", "sprung")),
            lambda d: _fmt({n: _peaks(d, "bounce", "sprung")[n] for n in IC}, "")),
    Ranking("tr_unconnected_ic1_excessive_wheel_hop", "Sec 4.5", "unconnected and IC-1 give the largest unsprung transmissibility at wheel hop",
            lambda d: (lambda v: min(v["unconnected"], v["IC-1"]) > max(v["IC-2"], v["IC-3"]))(_peaks(d, "bounce", "unsprung")),
            lambda d: _fmt(_peaks(d, "bounce", "unsprung"), "")),
    Ranking("tr_ic1_smallest_roll_peak", "Sec 4.5", "IC-1 gives the smallest sprung roll transmissibility at resonance",
            lambda d: _lowest(_peaks(d, "roll", "sprung")) == "IC-1",
            lambda d: _fmt(_peaks(d, "roll", "sprung"), "")),
    Ranking("tr_ic2_largest_roll_peak", "Sec 4.5", "IC-2 gives the largest sprung roll transmissibility at resonance",
            lambda d: _highest(_peaks(d, "roll", "sprung")) == "IC-2",
            lambda d: _fmt(_peaks(d, "roll", "sprung"), "")),
    Ranking("tr_arb_worse_than_unconnected_0_8_4", "Sec 4.5", "the anti-roll bar's roll response exceeds the unconnected's over 0.8-4 Hz",
            lambda d: bool(np.all(_band(_sw(d, "anti-roll-bar", "roll"), 0.8, 4.0) > _band(_sw(d, "unconnected", "roll"), 0.8, 4.0))),
            lambda d: _arb_ratio_finding(d),
            "the band's upper edge is the thesis' reading of Fig 4.20: see where the ratio falls below 1"),
    Ranking("tr_ic3_below_arb_at_resonance", "Sec 4.5", "IC-3's sprung roll response is smaller than the anti-roll bar's around the resonance",
            lambda d: _peaks(d, "roll", "sprung")["IC-3"] < _peaks(d, "roll", "sprung")["anti-roll-bar"],
            lambda d: _fmt({n: _peaks(d, "roll", "sprung")[n] for n in ("IC-3", "anti-roll-bar")}, "")),
    Ranking("tr_ic3_above_arb_beyond_1_3", "Sec 4.5", "IC-3's sprung roll response is slightly larger than the anti-roll bar's beyond 1.3 Hz",
            lambda d: float(np.median(_band(_sw(d, "IC-3", "roll"), 1.3, 12.0) / _band(_sw(d, "anti-roll-bar", "roll"), 1.3, 12.0))) > 1.0,
            lambda d: f"median T_theta_s ratio IC-3 / anti-roll bar above 1.3 Hz: "
                      f"{np.median(_band(_sw(d, 'IC-3', 'roll'), 1.3, 12.0) / _band(_sw(d, 'anti-roll-bar', 'roll'), 1.3, 12.0)):.3g}"),
    Ranking("static_arb_largest_roll_stiffness", "Sec 3.7", "the anti-roll bar gives the largest roll stiffness over the whole roll range",
            lambda d: all(np.all(d["curves"]["anti-roll-bar"]["roll"][1:] >= d["curves"][n]["roll"][1:]) for n in PRESETS),
            lambda d: "roll stiffness at 0.1 rad: " + _fmt({n: c["roll"][-1] / 1e3 for n, c in d["curves"].items()}, "kN m/rad")),
    Ranking("static_ic3_stiffer_in_roll_than_ic1_ic2", "Sec 3.7", "IC-3 is stiffer in roll than IC-1 and IC-2 when rolled (from 0.02 rad)",
            lambda d: bool(np.all((d["curves"]["IC-3"]["roll"] > np.maximum(d["curves"]["IC-1"]["roll"],
                                                                            d["curves"]["IC-2"]["roll"]))[studies.ROLL >= 0.02])),
            lambda d: "roll stiffness at 0.1 rad: " + _fmt({n: d["curves"][n]["roll"][-1] / 1e3 for n in IC}, "kN m/rad")),
    Ranking("static_rates_alike", "Sec 3.7", "unconnected, IC-1 and IC-2 have almost identical rates over +-0.03 m (within 3 %)",
            lambda d: max(np.abs(d["curves"][n]["rate"] / d["curves"]["unconnected"]["rate"] - 1).max() for n in ("IC-1", "IC-2")) < 0.03,
            lambda d: "largest difference from the unconnected rate: " + ", ".join(
                f"{n} {100 * np.abs(d['curves'][n]['rate'] / d['curves']['unconnected']['rate'] - 1).max():.2g} %" for n in ("IC-1", "IC-2"))),
    Ranking("static_roll_stiffness_falls", "Sec 3.7", "every suspension's roll stiffness falls as it rolls; the interconnected ones fastest",
            lambda d: all(np.all(np.diff(c["roll"]) < 0) for c in d["curves"].values()) and
            min(1 - d["curves"][n]["roll"][-1] / d["curves"][n]["roll"][0] for n in IC) >
            max(1 - d["curves"][n]["roll"][-1] / d["curves"][n]["roll"][0] for n in ("unconnected", "anti-roll-bar")),
            lambda d: "drop from 0 to 0.1 rad: " + _fmt({n: 100 * (1 - c["roll"][-1] / c["roll"][0]) for n, c in d["curves"].items()}, "%")),
    Ranking("damping_ic3_roll_over_three_times", "Sec 3.7", "IC-3's roll-mode damping force is more than three times its bounce-mode force",
            lambda d: d["curves"]["IC-3"]["roll_damping"][-1] > 3 * d["curves"]["IC-3"]["bounce_damping"][-1],
            lambda d: f"ratio at 0.5 m/s: {d['curves']['IC-3']['roll_damping'][-1] / d['curves']['IC-3']['bounce_damping'][-1]:.3g}"),
]


def _arb_ratio_finding(d: Chapter4) -> str:
    tr_b, tr_u = _sw(d, "anti-roll-bar", "roll"), _sw(d, "unconnected", "roll")
    f = np.asarray(tr_b.freq)
    sel = (f >= 0.8) & (f <= 4.0)
    ratio = _band(tr_b, 0.8, 4.0) / _band(tr_u, 0.8, 4.0)
    below = f[sel][ratio < 1.0]
    text = f"T_theta_s ratio anti-roll bar / unconnected over 0.8-4 Hz: {ratio.min():.3g} to {ratio.max():.3g}"
    if below.size:
        text += f"; below 1 at {below.min():.3g}-{below.max():.3g} Hz"
    return text


def _lags(d: Chapter4) -> Dict[str, float]:
    out = {}
    for n, r in d["runs"]["lane_change"].items():
        out[n] = float(r.t[np.argmax(r.roll)] - r.t[np.argmax(r.lateral)])
    return out


def _decay(d: Chapter4, study: str, name: str, col: int) -> float:
    r = d["runs"][study][name]
    y = r.bounce if col == 0 else r.qdd[:, 0]
    return _rms_after(r.t, y, 1.5)


def _peaks(d: Chapter4, mode: str, which: str) -> Dict[str, float]:
    def value(r: Resonances) -> float:
        return r.sprung.value if which == "sprung" else r.unsprung.value

    return {n: value(d["peaks"][FRF_GRAVITY][(n, mode)]) for n in PRESETS}


def rankings(d: Chapter4, prefixes: Tuple[str, ...] = ("",)) -> List[Row]:
    """Every ranking of :data:`RANKINGS` (whose key starts with one of ``prefixes``) tested on ``d``."""
    rows = []
    for rk in RANKINGS:
        if not rk.key.startswith(prefixes):
            continue
        ok = bool(rk.test(d))
        rows.append(Row(rk.section, rk.statement, "stated", rk.finding(d), holds=ok, key=rk.key,
                        cause="" if ok else (rk.cause or "unexplained")))
    return rows


def gravity_verdict(d: Chapter4) -> Dict[bool, float]:
    """Mean |relative difference| of the damped sprung roll resonances from Table 4.2, with
    (True) and without (False) the gravity roll moment."""
    out = {}
    for g in (True, False):
        errs = [abs(d["peaks"][g][(n, "roll")].sprung.frequency / TABLE_4_2[n][0][0] - 1) for n in PRESETS]
        out[g] = float(np.mean(errs))
    return out


# -- a finding of our own: what tyre lift-off changes in the bump and step studies -----------------

#: The bump and step studies (the thesis' tyre pulls in the bumps, reading notes item 9),
#: with the numbers compared: (summary key, label, unit); each is ranked by its first (the
#: text's own metric of the study).
LIFT_OFF_STUDIES: Dict[str, Tuple[Tuple[str, str, str], ...]] = {
    "in_phase_bump": (("peak_bounce", "peak bounce", "m"),
                      ("peak_vertical_acceleration", "peak vertical acceleration", "m/s^2")),
    "out_of_phase_bump": (("peak_roll", "peak roll", "rad"), ("peak_roll_acceleration", "peak roll acceleration", "rad/s^2")),
    "right_wheel_step": (("peak_vertical_acceleration", "peak vertical acceleration", "m/s^2"),
                         ("peak_roll_acceleration", "peak roll acceleration", "rad/s^2")),
}


class LiftOffRow(TypedDict):
    """One study and preset, the thesis' tyre (can pull) beside the tyre that can only push."""

    study: str
    preset: str
    pull: Dict[str, float]  #: the study's numbers (LIFT_OFF_STUDIES) with the thesis' tyre
    push: Dict[str, float]  #: the same with tyre lift-off
    min_load_pull: float  #: -, the smallest total tyre force over the static load, thesis' tyre (< 0: it pulls)
    min_load_push: float  #: -, the same with lift-off (>= 0)
    off_ground: float  #: s, the longest time one tyre is off the road, with lift-off
    pulling: float  #: s, the longest time one tyre pulls, thesis' tyre


def _tyre_load_share(res: Result) -> FloatArray:
    """Total tyre force over the static tyre load, (n, 2)."""
    static = np.asarray(res.config.model.equilibrium.tyre_load, float)
    return np.asarray((res.tyre_force + static[None, :]) / static[None, :], float)


@collecting()  # the section reads the runs' tyres itself: no warning per run
def lift_off_runs(d: StudyRuns) -> Dict[str, Dict[str, Result]]:
    """The bump and step studies of ``d`` (run as the thesis reads them, with a tyre that can
    pull) run again with the same inputs, grid and ``tyre_lift_off=True``: by study, then
    preset. Only the tyre changes: every other field is the study's configuration."""
    from ..simulation import simulate

    out: Dict[str, Dict[str, Result]] = {}
    for study in LIFT_OFF_STUDIES:
        road, lateral = studies.inputs(study)
        out[study] = {name: simulate(pull.config.replace(tyre_lift_off=True), road=road, lateral=lateral,
                                     t_end=float(pull.t[-1]), dt=float(pull.t[1] - pull.t[0]),
                                     method=pull.stats["method"])  # the study's own method
                      for name, pull in d["runs"][study].items()}
    return out


def lift_off_effect(d: StudyRuns, push: Dict[str, Dict[str, Result]]) -> List[LiftOffRow]:
    """A row per study and preset: the thesis' runs of ``d`` beside :func:`lift_off_runs`."""
    rows: List[LiftOffRow] = []
    for study, metrics in LIFT_OFF_STUDIES.items():
        for name, pull in d["runs"][study].items():
            lifted = push[study][name]
            dt = float(pull.t[1] - pull.t[0])
            s_pull, s_push = studies.summary({name: pull})[name], studies.summary({name: lifted})[name]
            share_pull, share_push = _tyre_load_share(pull), _tyre_load_share(lifted)
            rows.append(LiftOffRow(
                study=study, preset=name, pull={k: s_pull[k] for k, _, _ in metrics},
                push={k: s_push[k] for k, _, _ in metrics},
                min_load_pull=float(share_pull.min()), min_load_push=float(share_push.min()),
                off_ground=float((~np.asarray(lifted.in_contact, bool)).sum(axis=0).max() * dt),
                pulling=float((share_pull < 0.0).sum(axis=0).max() * dt)))
    return rows


def lift_off_rankings(rows: Sequence[LiftOffRow]) -> Dict[Tuple[str, str], Tuple[List[str], List[str]]]:
    """(study, number) -> (presets ranked by it, lowest first, with the thesis' tyre; the
    same with lift-off)."""
    out: Dict[Tuple[str, str], Tuple[List[str], List[str]]] = {}
    for study, metrics in LIFT_OFF_STUDIES.items():
        mine = [r for r in rows if r["study"] == study]
        for key, _, _ in metrics:
            out[(study, key)] = ([r["preset"] for r in sorted(mine, key=lambda r: r["pull"][key])],
                                 [r["preset"] for r in sorted(mine, key=lambda r: r["push"][key])])
    return out


#: The rankings of the text (RANKINGS) that the bump and step studies decide, by key prefix.
LIFT_OFF_RANKING_PREFIXES = ("in_phase_", "out_of_phase_", "step_")


def lift_off_text_rankings(d: Chapter4, push: Dict[str, Dict[str, Result]]) -> List[Tuple[Row, Row]]:
    """Each ranking of the text on the bump and step studies, (with the thesis' tyre, with
    lift-off): :func:`rankings` on ``d`` and on ``d`` with those studies' runs replaced."""
    lifted: Chapter4 = {**d, "runs": {**d["runs"], **push},
                        "summary": {**d["summary"], **{s: studies.summary(r) for s, r in push.items()}}}
    return list(zip(rankings(d, LIFT_OFF_RANKING_PREFIXES), rankings(lifted, LIFT_OFF_RANKING_PREFIXES)))


# -- Chapter 5 -----------------------------------------------------------------------------------

LOST_4_5_C5 = "input shape: the rounded step of Fig 4.5 is lost (ours 0.05 m, rate 30 1/s); our step is harsher"


class StepRuns(TypedDict):
    """Sec 5.3's right-wheel step with both dampers: all :func:`numbers5_step` needs."""

    step: Dict[str, Result]  #: by damper kind


class Chapter5(StepRuns):
    """What :func:`compute5` returns."""

    lateral: Tuple[FloatArray, FloatArray]  #: Fig 5.8: m/s^2, m/s
    lane: Dict[str, Result]  #: by damper kind
    chars: Dict[Union[str, float], DamperCharacteristic]  #: by tuning delta, and "fixed"
    strut_velocity: Tuple[FloatArray, FloatArray]  #: Fig 5.7: Hz, m/s
    harmonic: Dict[str, Result]  #: by damper kind
    sweeps: Dict[Tuple[str, str], Transmissibility]  #: by (damper kind, mode)
    asphalt: Tuple[Tuple[FloatArray, FloatArray, FloatArray], Dict[str, Result]]  #: profile and runs
    dirt: Tuple[Tuple[FloatArray, FloatArray, FloatArray], Dict[str, Result]]  #: profile and runs
    psd: Dict[str, Dict[str, Spectrum]]  #: by road, then run


def compute5(progress: bool = False, inputs: Optional[Inputs] = None, reuse: Optional[Chapter5] = None) -> Chapter5:
    """Chapter 5's studies: characteristics, the right-wheel step and lane change with both
    dampers, the 6 Hz steady state, the damper sweeps and the random roads. ``inputs``
    and ``reuse`` as for :func:`compute` (only the step, lane change and Fig 5.8's turns
    use lost inputs)."""
    from . import chapter5

    inputs = inputs or {}
    turn = {**studies.INPUTS["steady_turn"], **inputs.get("steady_turn", {})}
    lateral = chapter5.peak_strut_velocity_vs_lateral(rate=turn["rate"], start=turn["start"])
    step = chapter5.compare("right_wheel_step", **inputs.get("right_wheel_step", {}))
    lane = chapter5.compare("lane_change", **inputs.get("lane_change", {}))
    if reuse is not None:
        return {"lateral": lateral, "step": step, "lane": lane, "chars": reuse["chars"],
                "strut_velocity": reuse["strut_velocity"], "harmonic": reuse["harmonic"], "sweeps": reuse["sweeps"],
                "asphalt": reuse["asphalt"], "dirt": reuse["dirt"], "psd": reuse["psd"]}
    chars = chapter5.characteristics()
    strut_velocity = chapter5.strut_velocity_vs_frequency()
    harmonic = chapter5.steady_harmonic()
    sweeps = chapter5.damper_sweeps(progress=progress)
    asphalt = chapter5.random_road("asphalt", 20.0, 60.0, seed=1, presets=("unconnected", "IC-3"))
    dirt = chapter5.random_road("dirt", 20.0, 60.0, seed=1, presets=("IC-3",))
    psd = {road: {k: chapter5.acceleration_psd(r) for k, r in runs[1].items()}
           for road, runs in (("asphalt", asphalt), ("dirt", dirt))}
    return {"lateral": lateral, "step": step, "lane": lane, "chars": chars, "strut_velocity": strut_velocity,
            "harmonic": harmonic, "sweeps": sweeps, "asphalt": asphalt, "dirt": dirt, "psd": psd}


def _band_mean(fg: Spectrum, lo: float, hi: float) -> float:
    f, g = fg
    sel = (f >= lo) & (f <= hi)
    return float(np.mean(g[sel]))


def _diverge(a: Transmissibility, b: Transmissibility, rel: float = 0.02) -> float:
    dif = np.abs(a.sprung / b.sprung - 1) > rel
    return float(a.freq[np.argmax(dif)]) if dif.any() else float("nan")


def numbers5(d: Chapter5) -> List[Row]:
    """The thesis' numbers of Chapter 5 beside ours."""
    from . import chapter5
    from ..analysis import roads

    rows: List[Row] = []
    ms = d["chars"][1.0]
    rows.append(Row("Sec 5.2.2", "strut velocity at the crack pressure p_01 (roll mode)", 0.09,
                    chapter5.crossing(ms.velocity, ms.stage.astype(float), 1.5), "m/s"))
    rows.append(Row("Sec 5.2.2", "strut velocity at the open pressure p_02 (roll mode)", 0.28,
                    chapter5.crossing(ms.velocity, ms.stage.astype(float), 2.5), "m/s"))
    f, a = d["strut_velocity"]
    rows.append(Row("Sec 5.2.2", "frequency where the strut velocity reaches 0.09 m/s (0.01 m out of phase)", 1.9,
                    chapter5.crossing(f, a, 0.09), "Hz", "read off Fig 5.7 by the thesis", key="c5_strut_velocity_0_09_frequency"))
    rows.append(Row("Sec 5.2.2", "frequency where the strut velocity reaches 0.28 m/s", 4.7,
                    chapter5.crossing(f, a, 0.28), "Hz", "read off Fig 5.7 by the thesis", key="c5_strut_velocity_0_28_frequency"))
    rows.append(Row("Sec 5.2.2", "peak strut velocity under a 0.3 g rounded-step turn (\"below\" 0.09)", 0.09,
                    float(d["lateral"][1][-1]), "m/s", "a bound, not a value: it holds" if d["lateral"][1][-1] < 0.09
                    else "the bound does not hold", key="steady_turn_c5_strut_velocity_bound"))
    fx_b = d["sweeps"][("fixed", "bounce")]
    from ..analysis.frequency_response import resonances
    rows.append(Row("Sec 5.2.2", "sprung bounce resonant transmissibility of IC-3 with a_1 = 2e-4 m^2", 1.8,
                    resonances(fx_b).sprung.value, "-", "quadratic damping: the peak depends on the 0.01 m amplitude",
                    key="c5_fixed_bounce_peak"))
    rows += numbers5_step(d)
    sw = d["sweeps"]
    fb, mb = sw[("fixed", "bounce")], sw[("multistage", "bounce")]
    fr, mr = sw[("fixed", "roll")], sw[("multistage", "roll")]
    cause_grid = "read off Figs 5.16/5.18 by the thesis; ours: first frequency with a 2 % gap"
    rows.append(Row("Sec 5.4", "sprung bounce response identical with both dampers below", 2.2, _diverge(mb, fb), "Hz", cause_grid, key="c5_bounce_identical_below"))
    rows.append(Row("Sec 5.4", "sprung roll response identical with both dampers below", 1.9, _diverge(mr, fr), "Hz", cause_grid, key="c5_roll_identical_below"))
    sweep_cause = "read off Figs 5.16-5.19 by the thesis; quadratic damping makes the 0.01 m peaks amplitude dependent"
    hop_f, hop_m = resonances(fb).unsprung.frequency, resonances(mb).unsprung.frequency
    rows.append(Row("Sec 5.4", "sprung bounce transmissibility near wheel hop, fixed", 1.05,
                    float(np.interp(hop_f, fb.freq, fb.sprung)), "-", sweep_cause, key="c5_sprung_at_hop_fixed"))
    rows.append(Row("Sec 5.4", "sprung bounce transmissibility near wheel hop, multi-stage", 0.27,
                    float(np.interp(hop_m, mb.freq, mb.sprung)), "-", sweep_cause, key="c5_sprung_at_hop_multistage"))
    rows.append(Row("Sec 5.4", "unsprung bounce resonance, fixed", 3.5, hop_f, "Hz", sweep_cause, key="c5_unsprung_bounce_resonance_fixed"))
    rows.append(Row("Sec 5.4", "unsprung bounce resonance, multi-stage", 6.3, hop_m, "Hz", sweep_cause, key="c5_unsprung_bounce_resonance_multistage"))
    rows.append(Row("Sec 5.4", "unsprung roll resonance, fixed", 3.2, resonances(fr).unsprung.frequency, "Hz", sweep_cause,
                    key="c5_unsprung_roll_resonance_fixed"))
    rows.append(Row("Sec 5.4", "unsprung roll resonance, multi-stage", 6.1, resonances(mr).unsprung.frequency, "Hz", sweep_cause,
                    key="c5_unsprung_roll_resonance_multistage"))
    fq = np.linspace(0.5, 5.0, 4501)
    s = roads.psd("asphalt", 20.0, 2 * np.pi * fq)
    maxima = np.flatnonzero((s[1:-1] > s[:-2]) & (s[1:-1] > s[2:]))
    rows.append(Row("Sec 5.5.2", "local peak of the asphalt road PSD at 20 m/s", 1.8,
                    float(fq[maxima[0] + 1]) if maxima.size else float("nan"), "Hz",
                    "eq (5.7): the second term peaks at v sqrt(tau^2 - lambda_2^2) / (2 pi) = 1.90 Hz; read off Fig 5.24",
                    key="c5_asphalt_psd_peak"))
    for row in rows:
        if not row.cause and row.relative is not None and abs(row.relative) > AGREE:
            row.cause = "unexplained"
    return rows


STEP_PEAKS = (("vertical_velocity", "peak vertical velocity", "m/s", (0.14, 0.12)),
              ("roll_velocity", "peak roll velocity", "rad/s", (0.12, 0.1)),
              ("vertical_acceleration", "peak vertical acceleration", "m/s^2", (1.5, 1.25)),
              ("roll_acceleration", "peak roll acceleration", "rad/s^2", (1.24, 1.0)))


def numbers5_step(d: StepRuns) -> List[Row]:
    """Sec 5.3's peaks of the right-wheel step, IC-3 with both dampers (needs d["step"] only)."""
    from . import chapter5

    rows: List[Row] = []
    peaks = {k: (np.abs(r.qd[:, 0]).max(), np.abs(r.qd[:, 1]).max(), np.abs(r.qdd[:, 0]).max(), np.abs(r.qdd[:, 1]).max())
             for k, r in d["step"].items()}
    for i, (m, q, unit, th) in enumerate(STEP_PEAKS):
        for kind, t in zip(("fixed", "multistage"), th):
            rows.append(Row("Sec 5.3", f"{q}, right-wheel step, {chapter5.LABELS[kind]}", t, float(peaks[kind][i]), unit,
                            LOST_4_5_C5, key=f"c5_step_{m}_{kind}"))
        rows.append(Row("Sec 5.3", f"{q}: multi-stage / fixed", th[1] / th[0],
                        float(peaks["multistage"][i] / peaks["fixed"][i]), "-", LOST_4_5_C5 + "; the harsher step opens "
                        "the valve further, so the reduction is larger", key=f"c5_step_{m}_ratio"))
    return rows


def rankings5(d: Chapter5) -> List[Row]:
    """Chapter 5's rankings tested on ``d``."""
    from . import chapter5

    psd = d["psd"]
    fr, mr = d["sweeps"][("fixed", "roll")], d["sweeps"][("multistage", "roll")]
    fb, mb = d["sweeps"][("fixed", "bounce")], d["sweeps"][("multistage", "bounce")]
    lane = {k: float(np.abs(r.roll).max()) for k, r in d["lane"].items()}
    lane_u = {k: float(np.abs(r.axle_roll).max()) for k, r in d["lane"].items()}
    stage_lane = max(int(r.damper_stage.max()) for r in d["lane"].values())
    steady = {k: float(np.abs(r.qdd[r.t >= r.t[-1] - 1.0, 1]).max()) for k, r in d["harmonic"].items()}
    items = [
        ("c5_lane_change_identical", "Sec 5.3", "the multi-stage damper does not change the lane-change roll (within 1 %)",
         abs(lane["multistage"] / lane["fixed"] - 1) < 0.01 and abs(lane_u["multistage"] / lane_u["fixed"] - 1) < 0.01,
         f"peak roll fixed {lane['fixed']:.4f}, multi-stage {lane['multistage']:.4f} rad; highest stage {stage_lane}"),
        ("c5_step_reduces_all_peaks", "Sec 5.3", "the multi-stage damper lowers all four peaks of the right-wheel step",
         all(np.abs(getattr(d["step"]["multistage"], a)[:, i]).max() < np.abs(getattr(d["step"]["fixed"], a)[:, i]).max()
             for a in ("qd", "qdd") for i in (0, 1)), "see the Sec 5.3 rows"),
        ("c5_6hz_lower_with_multistage", "Sec 5.3", "the steady 6 Hz roll acceleration is lower with the multi-stage damper (Fig 5.13)",
         steady["multistage"] < steady["fixed"], f"amplitude fixed {steady['fixed']:.3g}, multi-stage {steady['multistage']:.3g} rad/s^2"),
        ("c5_unsprung_bounce_peak_rises", "Sec 5.4", "the unsprung bounce peak rises slightly with the multi-stage damper",
         fb.unsprung.max() < mb.unsprung.max(), f"peak T_xu fixed {fb.unsprung.max():.3g}, multi-stage {mb.unsprung.max():.3g}"),
        ("c5_unsprung_roll_larger", "Sec 5.4", "the unsprung roll response is considerably larger with the multi-stage damper",
         mr.unsprung.max() > 1.1 * fr.unsprung.max(), f"peak T_theta_u fixed {fr.unsprung.max():.3g}, multi-stage {mr.unsprung.max():.3g}"),
        ("c5_sprung_lower_above", "Sec 5.4", "the sprung response is lower with the multi-stage damper above 3 Hz, bounce and roll",
         bool(np.all(mb.sprung[mb.freq > 3] < fb.sprung[fb.freq > 3]) and np.all(mr.sprung[mr.freq > 3] < fr.sprung[fr.freq > 3])),
         "compare Figs 5.16, 5.18"),
        ("c5_ic3_below_unconnected_1_5", "Sec 5.5.2", "IC-3's vertical acceleration PSD is below the unconnected's over 1-5 Hz (asphalt, fixed)",
         _band_mean(psd["asphalt"]["IC-3 fixed"], 1, 5) < _band_mean(psd["asphalt"]["unconnected fixed"], 1, 5),
         f"mean PSD 1-5 Hz: IC-3 {_band_mean(psd['asphalt']['IC-3 fixed'], 1, 5):.3g}, unconnected "
         f"{_band_mean(psd['asphalt']['unconnected fixed'], 1, 5):.3g} (m/s^2)^2/Hz"),
        ("c5_multistage_lower_1_5_6_5", "Sec 5.5.2", "the multi-stage damper lowers IC-3's acceleration PSD over 1.5-6.5 Hz (dirt)",
         _band_mean(psd["dirt"]["IC-3 multistage"], 1.5, 6.5) < _band_mean(psd["dirt"]["IC-3 fixed"], 1.5, 6.5),
         f"mean PSD 1.5-6.5 Hz: multi-stage {_band_mean(psd['dirt']['IC-3 multistage'], 1.5, 6.5):.3g}, fixed "
         f"{_band_mean(psd['dirt']['IC-3 fixed'], 1.5, 6.5):.3g}"),
        ("c5_multistage_lower_beyond_hop", "Sec 5.5.2", "the multi-stage damper lowers IC-3's acceleration PSD beyond wheel hop (8-20 Hz, dirt)",
         _band_mean(psd["dirt"]["IC-3 multistage"], 8, 20) < _band_mean(psd["dirt"]["IC-3 fixed"], 8, 20),
         f"mean PSD 8-20 Hz: multi-stage {_band_mean(psd['dirt']['IC-3 multistage'], 8, 20):.3g}, fixed "
         f"{_band_mean(psd['dirt']['IC-3 fixed'], 8, 20):.3g}"),
    ]
    return [Row(sec, text, "stated", finding, holds=bool(ok), key=key, cause="" if ok else "unexplained")
            for key, sec, text, ok, finding in items]
