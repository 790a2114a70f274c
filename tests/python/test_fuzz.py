"""Property-based fuzzing of everything a user (or an optimiser, or a measured road file) can
hand the engine: configs, excitations and run arguments drawn over wide ranges, including
zero, negative, tiny, huge, NaN and inf. Whatever comes in, the answer is one of
  - a ValueError whose message names the offending field,
  - a finished run whose outputs are all finite,
  - an hl.SimulationError with a finite .t, a non-empty .flag and the 8-value .state,
never a crash, a hang, another exception type or a silent NaN.

Profiles: ``make test`` runs the smoke tests (a few hundred examples, derandomised so CI
is repeatable); ``make fuzz`` runs the ``slow`` test with HYDROLINK_FUZZ_EXAMPLES examples
(10 000 by default), randomly seeded. Each example is kept cheap (t_end <= 0.5 s, coarse
grids) so the rate is what it is because of the engine, not the test. For hunting:
HYDROLINK_FUZZ_DEADLINE_MS sets a per-example deadline (a slow run fails and shrinks), and
HYDROLINK_FUZZ_LOG=file appends each example before it runs (a run that never returns is
the file's last line).
"""

from __future__ import annotations

import math
import os
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, note, settings
from hypothesis import strategies as st

import hydrolink as hl
from hydrolink import config as hl_config

# Wild draws are unusual values by construction: their ModelValidityWarning (a hint that a
# unit is wrong, hydrolink.plausibility) is expected here; what is checked is the outcome.
pytestmark = pytest.mark.filterwarnings("ignore::hydrolink.ModelValidityWarning")

NAN, INF = float("nan"), float("inf")
OUTPUTS = ("q", "qd", "qdd", "z", "zd", "p1", "p2", "p3", "strut_force", "tyre_force")
NIGHTLY_EXAMPLES = int(os.environ.get("HYDROLINK_FUZZ_EXAMPLES", "10000"))

# Smoke settings: fixed seed so `make test` is repeatable; no deadline (a run's time depends
# on the draw, and timing is not what is checked).
SMOKE = dict(deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow,
                                                                    HealthCheck.data_too_large])
NIGHTLY = dict(deadline=float(os.environ.get("HYDROLINK_FUZZ_DEADLINE_MS", "0")) or None, max_examples=NIGHTLY_EXAMPLES,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

# Nominal magnitude of every numeric Config field (the thesis' values), for perturbations.
NOMINAL = {
    "sprung_mass": 14110.0, "unsprung_mass": 3616.0, "sprung_inertia": 19300.0, "unsprung_inertia": 3819.9,
    "tyre_stiffness": 3574.8e3, "tyre_damping": 9500.0, "strut_half_track": 0.7, "tyre_half_track": 1.03,
    "roll_centre_height": 0.62, "gravity": 9.81, "density": 797.0, "viscosity": 0.6,
    "discharge_coefficient": 0.7, "polytropic_index": 1.38, "atmospheric_pressure": 101300.0,
    "gas_volume": 0.00672, "static_pressure": 7.0e5, "head_area": 0.0289, "rod_side_area": 0.00361,
    "orifice_area": 3.0e-4, "pipe_length": 1.5, "pipe_diameter": 0.03, "anti_roll_stiffness": 264.6e3,
    "tyre_contact_smoothing": 0.01, "bump_travel": 0.07, "rebound_travel": 0.10, "stop_stiffness": 3.0e5,
    "stop_cubic_stiffness": 1.2e9, "stop_damping": 3.0e3,
}
# "damper" (added on main while this fuzzer was written) is not fuzzed yet: its settings are
# range-checked by MultiStageParams::validate and tested in tests/cpp/test_damper.cpp.
# "compressible" (the compressible fidelity's parameters) is fuzzed by its own test below.
assert set(NOMINAL) | {"struts_per_side", "gravity_roll_moment", "tyre_lift_off", "name", "layout", "damper",
                      "compressible"} == set(
    f for f in hl.Config().as_dict()), "a Config field is missing from the fuzzer"

SPECIAL = [0.0, -0.0, -1.0, 1.0, 5e-324, 1e-300, -1e-300, 1e300, -1e300, 1.7976931348623157e308, NAN, INF, -INF]


# -- strategies -----------------------------------------------------------------------------

def wild_float():
    """Anything a float can be."""
    return st.one_of(st.sampled_from(SPECIAL), st.floats(allow_nan=True, allow_infinity=True))


def around(nominal: float, lo: float = 1e-3, hi: float = 1e3):
    """A plausible value: the nominal times a log-uniform factor in [lo, hi]."""
    return st.floats(math.log(lo), math.log(hi)).map(lambda e: nominal * math.exp(e))


def field_value(name: str, wild: bool):
    """Plausible (the nominal scaled by 0.3-3, sometimes 1e-3-1e3) or, when wild, anything."""
    nominal = NOMINAL[name]
    scalar = st.one_of(around(nominal, 0.3, 3.0), around(nominal, 0.3, 3.0), around(nominal))
    if wild:
        scalar = st.one_of(scalar, wild_float(), wild_float())
    if name in hl_config.PER_SIDE_FIELDS:
        near = around(nominal, 0.8, 1.25)
        return st.one_of(scalar, st.tuples(scalar, scalar), st.tuples(near, near))
    return scalar


@st.composite
def config_changes(draw, max_fields: int = 4, wild: bool = True):
    """A preset and a few fields changed (per-side fields as a number or a (left, right) pair)."""
    base = draw(st.sampled_from(hl.PRESETS))
    names = draw(st.lists(st.sampled_from(sorted(NOMINAL) + ["struts_per_side", "gravity_roll_moment", "tyre_lift_off",
                                                             "layout"]),
                          max_size=max_fields, unique=True))
    changes = {}
    for n in names:
        if n == "struts_per_side":
            changes[n] = draw(st.integers(1, 8) if not wild else
                              st.one_of(st.integers(-3, 12), st.sampled_from([0, 1001, 10**30, 2.5, NAN, INF, True, "4"])))
        elif n in ("gravity_roll_moment", "tyre_lift_off"):
            changes[n] = draw(st.sampled_from([True, False] + ([0, 1, None] if wild else [])))
        elif n == "layout":
            changes[n] = draw(st.sampled_from(list(hl.LAYOUTS) + (["diagonal", "", None] if wild else [])))
        else:
            changes[n] = draw(field_value(n, wild))
    return base, changes


def _names_field(message: str, fields) -> bool:
    """The message names one of the fields as a word ("t" must not match "dt" or "expected")."""
    return any(re.search(rf"(?<![\w]){re.escape(f)}(?![\w])", message) for f in fields)


def build_config(base, changes):
    """The config, or None after checking that its ValueError names a changed field."""
    note(f"config: {base} with {changes}")
    try:
        return hl.preset(base).replace(**changes)
    except ValueError as e:
        assert _names_field(str(e), changes), f"ValueError names none of {sorted(changes)}: {e}"
        return None


def _times(n_min=0, n_max=12, span=0.5, wild=True):
    """Sample times: strictly increasing, or when wild also with NaN, repeats, disorder,
    too few or none."""
    # On a millisecond lattice: a record's closest pair limits every step of the run, so
    # closer valid samples make slow examples, not harder ones (wild draws still have them).
    increasing = st.lists(st.integers(0, round(span * 1000)), min_size=max(n_min, 2), max_size=n_max,
                          unique=True).map(lambda k: [i * 1e-3 for i in sorted(k)])
    if not wild:
        return increasing
    messy = st.lists(st.one_of(st.floats(-1.0, span), st.sampled_from([NAN, INF, 0.0, 0.1])),
                     min_size=n_min, max_size=n_max)
    return st.one_of(increasing, messy, st.lists(st.floats(0.0, span), min_size=n_min, max_size=n_max).map(sorted))


def _values(n, wild=True):
    return st.lists(_w(st.floats(-0.1, 0.1), wild), min_size=n, max_size=n)


def _w(strategy, wild):
    """The strategy, or when wild also anything a float can be."""
    return st.one_of(strategy, wild_float()) if wild else strategy


@st.composite
def road_input(draw, wild: bool = True):
    """(builder name, kwargs) of a road input; None for no road."""
    kind = draw(st.sampled_from(["none", "half_sine", "rounded_step", "harmonic", "sampled_road"]))
    wheels = st.sampled_from(list(hl.excitation.WHEELS) + (["front", "", None] if wild else []))
    if kind == "none":
        return None
    if kind == "half_sine":
        kw = dict(height=draw(_w(st.floats(-1.0, 1.0), wild)),
                  duration=draw(_w(st.floats(0.01, 0.5), wild)),
                  start=draw(_w(st.floats(0.0, 0.3), wild)), wheels=draw(wheels))
    elif kind == "rounded_step":
        kw = dict(height=draw(_w(st.floats(-1.0, 1.0), wild)),
                  rate=draw(_w(st.floats(1.0, 200.0), wild)),
                  start=draw(_w(st.floats(0.0, 0.3), wild)), wheels=draw(wheels))
    elif kind == "harmonic":
        kw = dict(amplitude=draw(_w(st.floats(-0.1, 0.1), wild)),
                  frequency=draw(st.one_of(st.floats(0.1, 60.0), *( [st.sampled_from([1e4, 1e5]), wild_float()] if wild else []))),
                  wheels=draw(wheels), start=draw(_w(st.floats(0.0, 0.3), wild)))
    else:
        t = draw(_times(wild=wild))
        n = len(t) if not wild or draw(st.booleans()) else draw(st.integers(0, 12))
        kw = dict(t=t, left=draw(_values(n, wild)), right=draw(_values(len(t), wild)))
    return kind, kw


@st.composite
def lateral_input(draw, wild: bool = True):
    kind = draw(st.sampled_from(["none", "rounded_step_acceleration", "lane_change", "sampled_acceleration"]))
    if kind == "none":
        return None
    if kind == "rounded_step_acceleration":
        kw = dict(amplitude=draw(_w(st.floats(-10.0, 10.0), wild)),
                  rate=draw(_w(st.floats(0.5, 50.0), wild)),
                  start=draw(_w(st.floats(0.0, 0.3), wild)))
    elif kind == "lane_change":
        kw = dict(amplitude=draw(_w(st.floats(-10.0, 10.0), wild)),
                  frequency=draw(_w(st.floats(0.1, 20.0), wild)),
                  cycles=draw(st.one_of(st.floats(0.5, 3.0), *([st.sampled_from([1e4, 2e4]), wild_float()] if wild else []))),
                  start=draw(_w(st.floats(0.0, 0.3), wild)))
    else:
        t = draw(_times(wild=wild))
        n = len(t) if not wild or draw(st.booleans()) else draw(st.integers(0, 12))
        kw = dict(t=t, a=draw(st.lists(_w(st.floats(-10.0, 10.0), wild), min_size=n, max_size=n)))
    return kind, kw


def build_input(spec):
    """The input object, or None after checking that its ValueError names a parameter."""
    if spec is None:
        return None
    kind, kw = spec
    note(f"{kind}({kw})")
    try:
        return getattr(hl.excitation, kind)(**kw)
    except ValueError as e:
        assert _names_field(str(e), kw), f"{kind}: ValueError names none of {sorted(kw)}: {e}"
        raise _Rejected from None


class _Rejected(Exception):
    """An input was rejected with a clear ValueError: the example is done."""


@st.composite
def run_arguments(draw, wild: bool = True):
    """simulate() keyword arguments; each may be left at its default."""
    kw = {"t_end": draw(_w(st.floats(0.01, 0.5), wild))}
    if draw(st.booleans()):
        kw["dt"] = draw(_w(st.floats(2e-3, 0.1), wild))
    if draw(st.integers(0, 4)) == 0:
        kw["t"] = draw(_times(0 if wild else 2, 40, wild=wild))
    if draw(st.booleans()):
        kw["rtol"] = draw(st.one_of(st.floats(1e-10, 1e-3), st.sampled_from([1e-14, 0.1]),
                                    *([st.sampled_from([0.2, 1e-15]), wild_float()] if wild else [])))
    if draw(st.booleans()):
        kw["atol"] = draw(st.one_of(st.floats(1e-14, 1e-6), st.sampled_from([1.0]),
                                    *([st.sampled_from([2.0]), wild_float()] if wild else [])))
    if draw(st.booleans()):
        kw["method"] = draw(st.sampled_from(["adams", "bdf", "dopri5"] + (["rk4", "", None] if wild else [])))
    if draw(st.booleans()):
        kw["jacobian"] = draw(st.sampled_from(["analytic", "finite-difference"] + (["magic", None] if wild else [])))
    if draw(st.booleans()):
        kw["max_steps"] = draw(st.one_of(st.integers(1, 50), st.integers(1, 20000),
                                         *([st.integers(-5, 0), st.sampled_from([2**63 - 1, 2**63, 2**80, 1.5, NAN, True])]
                                           if wild else [])))
    if draw(st.booleans()):
        kw["max_step"] = draw(_w(st.floats(1e-4, 0.1), wild))
    for name in ("q0", "qd0"):
        if draw(st.integers(0, 3)) == 0:
            n = draw(st.sampled_from([4, 4, 4, 3, 0])) if wild else 4
            kw[name] = draw(st.lists(_w(st.floats(-0.05, 0.05), wild), min_size=n, max_size=n))
    if draw(st.integers(0, 4)) == 0:
        kw["on_error"] = draw(st.sampled_from(["raise", "partial"] + (["ignore", None] if wild else [])))
    return kw


@st.composite
def scenario(draw):
    """(config spec, road spec, lateral spec, run arguments) with at most one part wild, so
    that most examples reach a run and every part's validation is still exercised."""
    target = draw(st.sampled_from(["none", "none", "config", "road", "lateral", "arguments"]))
    return (draw(config_changes(max_fields=3, wild=target == "config")), draw(road_input(wild=target == "road")),
            draw(lateral_input(wild=target == "lateral")), draw(run_arguments(wild=target == "arguments")))


def _bounded(kw):
    """Keeps each example cheap: a valid grid longer than 0.5 s or finer than 1e-3 s is a
    long run, not a robustness case (the guards against huge grids have their own tests)."""
    if "t" in kw:
        return True
    t_end, dt = kw["t_end"], kw.get("dt", 1e-3)
    ok = [isinstance(v, float) and math.isfinite(v) and v > 0 for v in (t_end, dt)]
    if all(ok) and t_end / dt <= 1e7:  # a grid simulate() accepts
        return t_end <= 0.5 and dt >= 1e-3
    return True


def check_run(cfg, road, lateral, kw):
    """The run's outcome is one of the three allowed answers; returns which."""
    note(f"simulate({kw})")
    try:
        with hl.validity.collecting():  # wild designs leave the model's range: the findings are checked below
            res = hl.simulate(cfg, road=road, lateral=lateral, **kw)
    except ValueError as e:
        assert _names_field(str(e), kw), f"ValueError names none of {sorted(kw)}: {e}"
        return "argument rejected"
    except hl.SimulationError as e:
        check_simulation_error(e)
        return f"SimulationError {e.flag}"
    for name in OUTPUTS:
        a = getattr(res, name)
        assert np.all(np.isfinite(a)), f"{name} has non-finite values in a run that returned"
    check_findings(res)
    if res.complete:
        assert res.error is None and len(res.t) >= 2
    else:
        assert kw.get("on_error") == "partial", "an incomplete result nobody asked for"
        check_simulation_error(res.error)
        return f"partial {res.error.flag}"
    return "finished"


def check_findings(res):
    """Every finding names a known condition, lies inside the run and adds up its spans."""
    for f in res.warnings:
        assert f.condition in hl.validity.CONDITIONS and f.message and f.advice and f.unit, f
        assert all(res.t[0] <= a <= b <= res.t[-1] for a, b in f.spans) and f.spans, f
        assert res.t[0] <= f.first_time <= res.t[-1] and math.isfinite(f.extent), f
        assert f.duration == pytest.approx(sum(b - a for a, b in f.spans), abs=1e-12), f


def check_simulation_error(e):
    assert isinstance(e, hl.SimulationError) and isinstance(e, RuntimeError)
    assert math.isfinite(e.t), e
    assert isinstance(e.flag, str) and e.flag, e
    assert len(e.state) >= 8, e  # 8 mechanical states, then the compressible hydraulics'
    assert str(e), "empty message"


_LOG = os.environ.get("HYDROLINK_FUZZ_LOG")  # a file: each example is appended before it runs


def fuzz_one(base, changes, road_spec, lateral_spec, kw):
    if _LOG:  # if a run never returns, the last line of the log is the culprit
        with open(_LOG, "a") as f:
            f.write(repr((base, changes, road_spec, lateral_spec, kw)) + "\n")
    cfg = build_config(base, changes)
    if cfg is None:
        event("config rejected")
        return
    try:
        road, lateral = build_input(road_spec), build_input(lateral_spec)
    except _Rejected:
        event("excitation rejected")
        return
    event(f"run: {check_run(cfg, road, lateral, kw)}")  # --hypothesis-show-statistics


# -- the properties -------------------------------------------------------------------------

@settings(max_examples=150, **SMOKE)
@given(config_changes(max_fields=6))
def test_fuzz_configs_build_or_name_the_field(spec):
    base, changes = spec
    cfg = build_config(base, changes)
    if cfg is not None:  # a model that builds has a finite, positive static state
        eq = hl.static_equilibrium(cfg)
        assert np.all(np.isfinite(eq.deflection)) and np.all(np.array(eq.gas_volume) > 0)
        assert np.all(np.isfinite(eq.p2)) and np.all(np.array(eq.p3) > 0)


@settings(max_examples=150, **SMOKE)
@given(road_input(), lateral_input())
def test_fuzz_excitations_build_or_name_the_parameter(road_spec, lateral_spec):
    for spec in (road_spec, lateral_spec):
        try:
            inp = build_input(spec)
        except _Rejected:
            continue
        if inp is not None:  # a built input evaluates to finite values
            v = inp(0.2)
            assert np.all(np.isfinite(np.asarray(v, dtype=float)))


@settings(max_examples=400, **SMOKE)
@given(scenario())
def test_fuzz_runs_smoke(sc):
    spec, road_spec, lateral_spec, kw = sc
    assume(_bounded(kw))
    fuzz_one(*spec, road_spec, lateral_spec, kw)


@pytest.mark.slow
@settings(**NIGHTLY)
@given(scenario())
def test_fuzz_runs_nightly(sc):
    spec, road_spec, lateral_spec, kw = sc
    assume(_bounded(kw))
    fuzz_one(*spec, road_spec, lateral_spec, kw)


# -- regressions: each case the fuzzer (or review while fuzzing) found, as it was found -----

@pytest.mark.parametrize("value", [NAN, INF, 10**30, 1001])
def test_struts_per_side_out_of_range_is_named(value):
    # Was: int(nan) -> "cannot convert float NaN to integer", int(inf) -> OverflowError,
    # 10**30 -> TypeError from the binding.
    with pytest.raises(ValueError, match=r"struts_per_side: expected an integer in \[1, 1000\]"):
        hl.preset("IC-3").replace(struts_per_side=value)


@pytest.mark.parametrize("field,value,names", [
    ("discharge_coefficient", 5e-324, "discharge_coefficient"),  # was: built, NaN at rest
    ("pipe_diameter", 1e-100, "pipe_diameter"),                   # D^4 = 0: inf * 0 = NaN
    ("gas_volume", 1e-300, "gas_volume"),                         # v0^n underflows to 0
])
def test_coefficients_out_of_floating_point_range_are_rejected(field, value, names):
    with pytest.raises(ValueError, match=names):
        hl.preset("IC-3").replace(**{field: value})


def test_static_equilibrium_errors_name_the_load_fields():
    # Was: "... static_pressure, head_area or rod_side_area do not match the load" for a
    # change of sprung_mass alone.
    with pytest.raises(ValueError, match="sprung_mass") as e:
        hl.preset("unconnected").replace(sprung_mass=1.0)
    assert "static equilibrium" in str(e.value) and "gravity" in str(e.value)


def test_grids_beyond_floating_point_or_memory_are_named():
    with pytest.raises(ValueError, match="dt: t_end/dt = inf"):  # was: OverflowError in int()
        hl.simulate(hl.preset("IC-3"), t_end=1.7976931348623157e308)
    with pytest.raises(ValueError, match="at most 1e"):  # was: 5e7 samples allowed, ~28 GB
        hl.simulate(hl.preset("IC-3"), t_end=100.0, dt=1e-6)
    with pytest.raises(ValueError, match=r"max_steps: expected an integer in \[1, 2\*\*63 - 1\]"):
        hl.simulate(hl.preset("IC-3"), t_end=0.1, max_steps=2**63)  # was: TypeError from the binding
    with pytest.raises(ValueError, match=r"q0\[1\]: expected a finite number"):  # was: "initial state[1]"
        hl.simulate(hl.preset("IC-3"), t_end=0.1, q0=[0.0, NAN, 0.0, 0.0])


def test_inputs_and_grids_closer_than_round_off():
    cfg = hl.preset("IC-3")
    # A kink 5e-324 s after the start: was CV_ILL_INPUT "tstop ... is behind current t".
    res = hl.simulate(cfg, lateral=hl.excitation.rounded_step_acceleration(2.0, 10.0, start=5e-324), t_end=0.1, dt=0.01)
    assert res.complete and abs(res.roll).max() > 0
    # Samples or outputs closer than a double resolves: was CV_ILL_INPUT "tout too far back".
    with pytest.raises(ValueError, match=r"t\[1\]: expected >= t\[0\] \+ 1e-13"):
        hl.excitation.sampled_acceleration([0.0, 5e-324, 0.1], [0.0, 1.0, 0.0])
    with pytest.raises(ValueError, match=r"t\[1\]: expected >= t\[0\] \+ 1e-13"):
        hl.simulate(cfg, t=[0.0, 1e-300, 0.1])
    with pytest.raises(ValueError, match=r"t\[1\]"):  # a record wider than the double range
        hl.excitation.sampled_road([-1.7e308, 1.7e308], [0.0, 0.0], [0.0, 0.0])


# -- physical invariants on random valid designs (perturbed presets) ---------------------------
# Each field a factor 0.7-1.4 from its preset value, per side independently when asked:
# designs an optimiser would try. Tight tolerances, so that the checks measure the model.

PERTURBED = ("sprung_mass", "unsprung_mass", "sprung_inertia", "unsprung_inertia", "tyre_stiffness",
             "tyre_damping", "strut_half_track", "tyre_half_track", "roll_centre_height", "viscosity",
             "gas_volume", "static_pressure", "orifice_area", "pipe_length", "pipe_diameter")
TIGHT = dict(rtol=1e-10, atol=1e-12)


@st.composite
def valid_design(draw, symmetric=False):
    base = hl.preset(draw(st.sampled_from(hl.PRESETS)))
    names = draw(st.lists(st.sampled_from(PERTURBED), min_size=1, max_size=5, unique=True))
    factor = st.floats(0.7, 1.4)
    changes = {}
    for n in names:
        left, right = base.side(n) if n in hl_config.PER_SIDE_FIELDS else (getattr(base, n), None)
        if right is None or symmetric:
            f = draw(factor)
            changes[n] = left * f if right is None else (left * f, right * f)
        else:
            changes[n] = (left * draw(factor), right * draw(factor))
    note(f"design: {base.name} with {changes}")
    try:
        return base.replace(**changes)
    except ValueError:  # e.g. a gas charge that no longer carries the load at design height
        assume(False)


def mirrored(cfg):
    """The same design with left and right swapped."""
    return cfg.replace(**{n: cfg.side(n)[::-1] for n in hl_config.PER_SIDE_FIELDS})


INVARIANT = dict(deadline=None, derandomize=True, max_examples=12,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@settings(**INVARIANT)
@given(valid_design())
def test_static_equilibrium_holds_and_rest_stays_at_rest(cfg):
    eq = hl.static_equilibrium(cfg)
    st_ = cfg.model.strut_state(list(eq.deflection), [0.0, 0.0])
    np.testing.assert_allclose(st_.force, eq.load, rtol=1e-10)  # each strut carries its load
    ll, lr = cfg.side("strut_half_track")
    n = cfg.struts_per_side
    assert n * sum(eq.load) == pytest.approx(cfg.sprung_mass * cfg.gravity, rel=1e-12)  # eq 2.6, forces
    # Moments about the c.g.: the struts' (eq 2.6's lever rule), the gravity roll moment and the
    # bar at the leaning equilibrium (the model's one convention: a Newton from the design
    # position, where the bar is unstressed and the gravity moment zero; vehicle_model.hpp).
    th_s, th_u = cfg.model.equilibrium.q[1], cfg.model.equilibrium.q[3]
    gravity = cfg.sprung_mass * cfg.roll_centre_height * cfg.gravity * th_s if cfg.gravity_roll_moment else 0.0
    moment = n * (lr * eq.load[1] - ll * eq.load[0]) + gravity - cfg.anti_roll_stiffness * (th_s - th_u)
    assert moment == pytest.approx(0.0, abs=1e-12 * n * sum(eq.load) * max(ll, lr))
    res = hl.simulate(cfg, t_end=2.0, dt=0.05, **TIGHT)
    # The bound of tests/cpp/test_dynamics.cpp (zero_input_stays_at_rest); measured 0 exactly
    # over 60 random designs (python benchmarks/invariant_margins.py).
    assert np.abs(res.q).max() < 1e-12 and np.abs(res.qd).max() < 1e-12
    assert np.abs(res.strut_force).max() < 1e-6 * n * max(eq.load)


@settings(**INVARIANT)
@given(valid_design(), st.floats(0.005, 0.05))
def test_mirror_symmetry_of_a_left_and_a_right_bump(cfg, h):
    # The design hit on its left and its mirror image hit on its right move as mirror images:
    # bounce alike, roll opposite, left and right swapped. The C++ test's 1e-6 of the peak;
    # measured at most 3.8e-9 over 60 random designs (python benchmarks/invariant_margins.py).
    t_end, dt = 1.5, 0.01
    with hl.validity.collecting():  # random designs under a bump may cavitate: not what is checked here
        a = hl.simulate(cfg, road=hl.excitation.half_sine(h, 0.2, 0.1, "left"), t_end=t_end, dt=dt, **TIGHT)
        b = hl.simulate(mirrored(cfg), road=hl.excitation.half_sine(h, 0.2, 0.1, "right"), t_end=t_end, dt=dt, **TIGHT)
    sign = np.array([1.0, -1.0, 1.0, -1.0])
    scale = np.abs(a.q).max(axis=0)
    assert scale[1] > 1e-5  # the bump rolls the body: the check is not vacuous
    np.testing.assert_allclose(b.q * sign, a.q, rtol=0, atol=1e-6 * scale.max())
    for k in (1, 3):
        assert np.abs(b.q[:, k] + a.q[:, k]).max() < 1e-6 * scale[k]
    np.testing.assert_allclose(b.p3[:, ::-1], a.p3, rtol=1e-9)
    np.testing.assert_allclose(b.strut_force[:, ::-1], a.strut_force, rtol=0,
                               atol=1e-6 * np.abs(a.strut_force).max())


def _generalised_force(cfg, q):
    """Q(q) at rest (qd = 0, no input): gas springs through J^T, tyres, bar, gravity roll moment."""
    j, g = np.asarray(cfg.model.strut_kinematics), np.asarray(cfg.model.tyre_kinematics)
    z = np.asarray(cfg.model.equilibrium.deflection) + j @ q
    f = cfg.struts_per_side * (np.asarray(cfg.model.strut_state(list(z), [0.0, 0.0]).force)
                               - np.asarray(cfg.model.static_force))
    ft = -np.asarray(cfg.side("tyre_stiffness")) * (g @ q)
    bar = cfg.anti_roll_stiffness * (q[1] - q[3])
    roll = cfg.sprung_mass * cfg.roll_centre_height * cfg.gravity * q[1] if cfg.gravity_roll_moment else 0.0
    return j.T @ f + g.T @ ft + np.array([0.0, roll - bar, 0.0, bar])


_GX, _GW = np.polynomial.legendre.leggauss(8)


def _potential(cfg, q):
    """U(q) = -int_0^1 Q(s q) . q ds along the straight path (the forces are conservative)."""
    s = np.concatenate([(k + 0.5 + 0.5 * _GX) / 4 for k in range(4)])
    w = np.tile(_GW, 4) / 8
    return -sum(wi * _generalised_force(cfg, si * q) @ q for si, wi in zip(s, w))


@settings(**INVARIANT)
@given(valid_design(), st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4))
def test_free_decay_never_creates_energy(cfg, direction):
    q0 = np.array(direction) * [0.02, 0.02, 0.005, 0.005]
    assume(np.abs(q0).max() > 1e-3)
    res = hl.simulate(cfg, q0=q0, t_end=2.0, dt=0.02, **TIGHT)
    mass = np.array([cfg.sprung_mass, cfg.sprung_inertia, cfg.unsprung_mass, cfg.unsprung_inertia])
    e = np.array([0.5 * mass @ qd**2 + _potential(cfg, q) for q, qd in zip(res.q, res.qd)])
    assert e[0] > 1.0  # J: there is energy to lose
    rise = np.diff(e).max()
    # The C++ test's bound; over 45 random designs the energy never rose at all (the
    # largest step was a fall of 4e-8 E0; python benchmarks/invariant_margins.py).
    assert rise < 1e-6 * e[0], f"energy rose by {rise:.3g} J of {e[0]:.3g} J"
    assert e[-1] < e[0]


@settings(**INVARIANT)
@given(valid_design().filter(lambda c: c.hydraulic_layout == "roll"), st.floats(0.01, 0.05))
def test_fluid_volume_is_conserved(cfg, h):
    # Each accumulator's gas volume changes by exactly what its chambers gained (geometry),
    # and by minus what flowed through its orifice (the integral of the flow output).
    with hl.validity.collecting():  # the balance holds in the model's equations, cavitating or not
        res = hl.simulate(cfg, road=hl.excitation.half_sine(h, 0.2, 0.05, "out-of-phase"), t_end=0.6, dt=2e-4, **TIGHT)
    v0 = np.array(hl.static_equilibrium(cfg).gas_volume)
    a2, a1 = np.array(cfg.side("head_area")), np.array(cfg.side("rod_side_area"))
    gained = np.c_[a2[0] * res.z[:, 0] - a1[1] * res.z[:, 1], a2[1] * res.z[:, 1] - a1[0] * res.z[:, 0]]
    swing = np.abs(res.gas_volume - v0).max()
    assert swing > 1e-5
    assert np.abs(res.gas_volume - v0 - gained).max() < 1e-12 * v0.max()
    flowed = np.concatenate([np.zeros((1, 2)), np.cumsum(0.5 * np.diff(res.t)[:, None]
                                                         * (res.orifice_flow[1:] + res.orifice_flow[:-1]), axis=0)])
    # Trapezoid rule at dt = 2e-4 s: its error is O(dt^2), measured at most 3.3e-6 of the
    # swing over 45 random interconnected designs, the geometric identity to 2.4e-16 of v0
    # (python benchmarks/invariant_margins.py).
    assert np.abs(res.gas_volume - v0 + flowed).max() < 1e-4 * swing


# -- the compressible fidelity's parameters -------------------------------------------------

COMPRESSIBLE_NOMINAL = {f.name: f.default for f in __import__("dataclasses").fields(hl.CompressibleHydraulics)
                        if isinstance(f.default, float)}


@st.composite
def compressible_changes(draw):
    names = draw(st.lists(st.sampled_from(sorted(COMPRESSIBLE_NOMINAL) + ["pipe_segments", "gas_model"]),
                          min_size=1, max_size=3, unique=True))
    out = {}
    for n in names:
        if n == "pipe_segments":
            out[n] = draw(st.one_of(st.integers(1, 6), st.sampled_from([0, -1, 101, 2.5, True, NAN])))
        elif n == "gas_model":
            out[n] = draw(st.sampled_from(["polytropic", "thermal", ("thermal", "polytropic"), "ideal", None]))
        else:
            nominal = COMPRESSIBLE_NOMINAL[n] or 1e9  # wall_bulk_modulus, air_fraction... are 0 by default
            out[n] = draw(st.one_of(around(nominal, 0.3, 3.0), around(nominal), wild_float()))
    return out


@settings(max_examples=80, **SMOKE)
@given(compressible_changes(), st.sampled_from(["IC-3", "unconnected"]))
def test_fuzz_compressible_parameters(changes, base):
    note(f"compressible: {changes} on {base}")
    try:
        cfg = hl.preset(base).replace(compressible=hl.CompressibleHydraulics(**changes))
    except ValueError as e:
        assert _names_field(str(e), changes) or _names_field(str(e), [f"compressible.{k}" for k in changes]), (
            f"ValueError names none of {sorted(changes)}: {e}")
        event("rejected")
        return
    road = hl.excitation.half_sine(0.03, 0.1, 0.05, "out-of-phase")
    event(f"run: {check_run(cfg, road, None, dict(t_end=0.3, dt=0.01, fidelity='compressible', max_steps=20000))}")


# -- the full vehicle -------------------------------------------------------------------------

FULL_NOMINAL = {"wheelbase": 6.0, "cg_to_front": 3.0, "body_length": 11.0, "pitch_inertia": 1.42e5,
                "pitch_centre_height": 0.62, "body_mass": 14110.0, "levelling_time_constant": 2.0}


@st.composite
def full_vehicle_changes(draw):
    names = draw(st.lists(st.sampled_from(sorted(FULL_NOMINAL) + ["layout"]), min_size=1, max_size=3, unique=True))
    out = {}
    for n in names:
        if n == "layout":
            out[n] = draw(st.sampled_from(["auto", "unconnected", "roll", "pitch", "x", "diagonal", None]))
        else:
            out[n] = draw(st.one_of(around(FULL_NOMINAL[n], 0.3, 3.0), around(FULL_NOMINAL[n]), wild_float()))
    return out


@settings(max_examples=60, **SMOKE)
@given(full_vehicle_changes(), st.sampled_from(["IC-3", "unconnected"]))
def test_fuzz_full_vehicle(changes, base):
    note(f"full vehicle: {changes} on {base}")
    try:
        bus = hl.FullVehicle.from_roll_plane(hl.preset(base), **changes)
    except ValueError as e:
        assert _names_field(str(e), changes), f"ValueError names none of {sorted(changes)}: {e}"
        event("rejected")
        return
    road = hl.excitation.half_sine(0.03, 0.1, 0.05, "left")
    try:
        with hl.validity.collecting():
            res = hl.simulate(bus, road=road, speed=20.0, t_end=0.3, dt=0.01, max_steps=20000)
    except hl.SimulationError as e:
        check_simulation_error(e)
        event(f"SimulationError {e.flag}")
        return
    for name in ("q", "qd", "qdd", "p1", "p2", "p3", "strut_force", "tyre_force"):
        assert np.all(np.isfinite(getattr(res, name))), name
    check_findings(res)
    event("finished")
