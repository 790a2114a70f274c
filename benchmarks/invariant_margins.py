"""How far the physical invariants of tests/python/test_fuzz.py are from their bounds, over
random valid designs drawn by the test's own strategy (the numbers quoted in its comments).

    python benchmarks/invariant_margins.py [examples]
"""
import sys
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests" / "python"))
import numpy as np, hydrolink as hl
import test_fuzz as tf
from hypothesis import given, settings, HealthCheck, strategies as st, assume
out = {"rest_q": [], "mirror": [], "energy": [], "vol_geo": [], "vol_flow": []}
@settings(max_examples=int(sys.argv[1]) if len(sys.argv) > 1 else 60, deadline=None, database=None, derandomize=True,
          suppress_health_check=list(HealthCheck))
@given(tf.valid_design(), st.floats(0.005, 0.05), st.lists(st.floats(-1, 1), min_size=4, max_size=4))
def m(cfg, h, d):
    res = hl.simulate(cfg, t_end=2.0, dt=0.05, **tf.TIGHT); out["rest_q"].append(np.abs(res.q).max())
    a = hl.simulate(cfg, road=hl.excitation.half_sine(h, 0.2, 0.1, "left"), t_end=1.5, dt=0.01, **tf.TIGHT)
    b = hl.simulate(tf.mirrored(cfg), road=hl.excitation.half_sine(h, 0.2, 0.1, "right"), t_end=1.5, dt=0.01, **tf.TIGHT)
    sc = np.abs(a.q).max(axis=0); out["mirror"].append(max(np.abs(b.q[:, k]*s - a.q[:, k]).max()/sc[k] for k, s in enumerate([1,-1,1,-1])))
    q0 = np.array(d) * [0.02, 0.02, 0.005, 0.005]
    if np.abs(q0).max() > 1e-3:
        r = hl.simulate(cfg, q0=q0, t_end=2.0, dt=0.02, **tf.TIGHT)
        mass = np.array([cfg.sprung_mass, cfg.sprung_inertia, cfg.unsprung_mass, cfg.unsprung_inertia])
        e = np.array([0.5 * mass @ qd**2 + tf._potential(cfg, q) for q, qd in zip(r.q, r.qd)])
        out["energy"].append(np.diff(e).max() / e[0])
    if cfg.hydraulic_layout == "roll":
        res = hl.simulate(cfg, road=hl.excitation.half_sine(h, 0.2, 0.05, "out-of-phase"), t_end=0.6, dt=2e-4, **tf.TIGHT)
        v0 = np.array(hl.static_equilibrium(cfg).gas_volume)
        a2, a1 = np.array(cfg.side("head_area")), np.array(cfg.side("rod_side_area"))
        gained = np.c_[a2[0] * res.z[:, 0] - a1[1] * res.z[:, 1], a2[1] * res.z[:, 1] - a1[0] * res.z[:, 0]]
        swing = np.abs(res.gas_volume - v0).max()
        out["vol_geo"].append(np.abs(res.gas_volume - v0 - gained).max() / v0.max())
        flowed = np.concatenate([np.zeros((1, 2)), np.cumsum(0.5 * np.diff(res.t)[:, None] * (res.orifice_flow[1:] + res.orifice_flow[:-1]), axis=0)])
        out["vol_flow"].append(np.abs(res.gas_volume - v0 + flowed).max() / swing)
tf.note = lambda *a: None  # the strategy notes its draws for failing tests only
m()
labels = {"rest_q": "rest: max |q| [m, rad]", "mirror": "mirror: max departure / peak",
          "energy": "energy: largest step / E0", "vol_geo": "volume: geometry / v0",
          "vol_flow": "volume: flow integral / swing"}
for k, v in out.items():
    print(f"{labels[k]:34s} {len(v):3d} designs, max {max(v):.3g}, median {np.median(v):.3g}")
