"""The stiff methods and the default: rodas5p and arkode_dirk against a tight CVODE BDF
reference on the compressible IC-3 run (lane change + bump), rodas5p on the incompressible
model against a tight dopri5 one, and method=None picking the fastest measured method per
fidelity (docs/performance.md, "The default method")."""

import numpy as np
import pytest

import hydrolink as hl

ROAD = hl.excitation.half_sine(0.02, 0.2, 1.0, "out-of-phase")


def _theta_error(res, ref):
    return float(np.abs(res.q[:, 1] - ref.q[:, 1]).max() / np.abs(ref.q[:, 1]).max())


@pytest.fixture(scope="module")
def compressible_reference():
    return hl.simulate(hl.preset("IC-3"), road=ROAD, lateral=hl.excitation.lane_change(), t_end=2.0,
                       rtol=1e-11, atol=1e-13, method="bdf", fidelity="compressible")


@pytest.mark.parametrize("method", ["rodas5p", "arkode_dirk"])
def test_stiff_methods_match_a_tight_reference_on_the_compressible_model(method, compressible_reference):
    res = hl.simulate(hl.preset("IC-3"), road=ROAD, lateral=hl.excitation.lane_change(), t_end=2.0, rtol=1e-8,
                      method=method, fidelity="compressible")
    assert res.stats["method"] == method
    assert _theta_error(res, compressible_reference) < 1e-7  # rtol 1e-8: measured 4e-10 (rodas5p), 6e-10
    # Chamber pressures (swing 6.2e5 Pa): measured 0.04 Pa (rodas5p), 44 Pa (arkode_dirk); bdf 0.86 Pa.
    p_err = np.abs(res.hydraulic_state[:, :4] - compressible_reference.hydraulic_state[:, :4]).max()
    assert p_err < {"rodas5p": 1.0, "arkode_dirk": 1e-4 * 6.2e5}[method]


def test_rodas5p_takes_far_fewer_steps_than_bdf_on_the_compressible_model(compressible_reference):
    # BDF of orders 3-5 sits at its stability limit on the 133 Hz oil-column modes; an
    # L-stable one-step method does not (docs/performance.md, "What bounds the stiff step").
    r = hl.simulate(hl.preset("IC-3"), road=ROAD, lateral=hl.excitation.lane_change(), t_end=2.0, rtol=1e-8,
                    method="rodas5p", fidelity="compressible")
    b = hl.simulate(hl.preset("IC-3"), road=ROAD, lateral=hl.excitation.lane_change(), t_end=2.0, rtol=1e-8,
                    method="bdf", fidelity="compressible")
    assert 3 * r.stats["steps"] < b.stats["steps"]
    assert _theta_error(r, compressible_reference) < _theta_error(b, compressible_reference)


def test_rodas5p_with_difference_quotients_and_on_the_incompressible_model():
    cfg = hl.preset("IC-3")
    ref = hl.simulate(cfg, road=ROAD, t_end=2.0, rtol=1e-12, atol=1e-14, method="dopri5")
    for jac in ("analytic", "finite-difference"):
        res = hl.simulate(cfg, road=ROAD, t_end=2.0, rtol=1e-8, method="rodas5p", jacobian=jac)
        assert _theta_error(res, ref) < 1e-7


def test_default_method_is_the_fastest_measured_per_fidelity():
    cfg = hl.preset("IC-3")
    assert hl.simulate(cfg, road=ROAD, t_end=0.5).stats["method"] == "tsit5"
    assert hl.simulate(cfg, road=ROAD, t_end=0.5, fidelity="compressible").stats["method"] == "rodas5p"
    # Adams stays selectable.
    assert hl.simulate(cfg, road=ROAD, t_end=0.5, method="adams").stats["method"] == "adams"


def test_rodas5p_failure_is_a_simulation_error_with_its_flag():
    with pytest.raises(hl.SimulationError) as e:
        hl.simulate(hl.preset("IC-3"), road=ROAD, t_end=2.0, max_steps=3, method="rodas5p", fidelity="compressible")
    assert e.value.flag == "RODAS_TOO_MUCH_WORK" and 0.0 <= e.value.t < 2.0


@pytest.mark.parametrize("case", ["full vehicle (30 states)", "thermal gas, 2 pipe segments (dynamic size)"])
def test_rodas5p_at_each_state_size_matches_a_tight_reference(case):
    """Rodas5P's step is compiled for 16 states (the roll plane, above), 30 (the full vehicle)
    and any other size: the two others against CVODE BDF at rtol 1e-11, every q over its largest
    |q| (measured at rtol 1e-8: full vehicle 1.1e-8, thermal 6.5e-9; before the fixed-size step
    9.7e-9 and 6.6e-9)."""
    lat = hl.excitation.lane_change()
    if case.startswith("full"):
        bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"))
        size = bus.model.state_size(hl._core.Fidelity.compressible)

        def run(**kw):
            return hl.simulate(bus, lateral=lat, t_end=1.0, dt=1e-3, fidelity="compressible", **kw)
    else:
        cfg = hl.preset("IC-3").replace(compressible=hl.CompressibleHydraulics(gas_model="thermal", pipe_segments=2))
        size = cfg.model.state_size(hl._core.Fidelity.compressible)

        def run(**kw):
            return hl.simulate(cfg, road=ROAD, lateral=lat, t_end=1.5, dt=1e-3, fidelity="compressible", **kw)
    ref = run(rtol=1e-11, atol=1e-13, method="bdf")
    res = run(rtol=1e-8, atol=1e-10, method="rodas5p")
    scale = np.abs(ref.q).max(axis=0)
    err = float((np.abs(res.q - ref.q).max(axis=0) / np.maximum(scale, 1e-12 + 1e-3 * scale.max())).max())
    assert size == (30 if case.startswith("full") else 22)  # the 30-state step, and a dynamic-size one
    assert err < 1e-7, err
