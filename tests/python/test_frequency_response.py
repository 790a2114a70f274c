"""Transmissibility by time integration: the linear limit, resonance extraction, threads,
errors."""

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.thesis import studies
from hydrolink.analysis.frequency_response import Transmissibility


def _linear_ic3():
    # Small pipes, wide orifices: laminar pipe damping dominates, linear and well damped.
    return hl.preset("IC-3").replace(pipe_diameter=0.018, orifice_area=3e-3)


@pytest.mark.parametrize("mode", ["bounce", "roll"])
def test_linear_limit_equals_the_analytic_response(mode):
    cfg = _linear_ic3()
    f = np.array([0.4, 0.9, 1.2, 2.0, 4.0, 7.0, 10.0])
    tr = hl.transmissibility(cfg, f, mode, amplitude=1e-6, tolerance=1e-5, rtol=1e-10, atol=1e-18, progress=False)
    lin = hl.linear_transmissibility(cfg, f, mode)
    np.testing.assert_allclose(tr.sprung, lin.sprung, rtol=0.01)
    np.testing.assert_allclose(tr.unsprung, lin.unsprung, rtol=0.01)
    assert tr.converged.all() and (tr.cycles >= 8).all()
    assert tr.freq.tolist() == f.tolist()


def test_roll_transmissibility_is_normalised_by_the_static_roll_angle():
    # Quasi-static without the gravity moment, the whole vehicle follows the road's roll
    # 0.01 / 1.03 rad (reading notes item 5): T = 1.
    cfg = _linear_ic3().replace(gravity_roll_moment=False)
    tr = hl.transmissibility(cfg, [0.02], "roll", amplitude=0.01, progress=False)
    assert tr.sprung[0] == pytest.approx(1.0, rel=0.01)
    assert tr.unsprung[0] == pytest.approx(1.0, rel=0.01)
    assert tr.amplitude[0, 3] == pytest.approx(0.01 / 1.03, rel=0.01)
    # With it, the body leans further, by the static solution K q = B_x x of the linear model.
    cfg = _linear_ic3()
    tr = hl.transmissibility(cfg, [0.02], "roll", amplitude=0.01, progress=False)
    lin = cfg.model.linearize(True)
    q = np.linalg.solve(np.asarray(lin.stiffness), np.asarray(lin.road_displacement) @ [0.01, -0.01])
    assert tr.amplitude[0, 1] == pytest.approx(abs(q[1]), rel=0.01)
    assert tr.sprung[0] > 1.05


def test_resonances_on_a_known_two_dof_system():
    # Base-excited 2-DOF (body on spring and damper, axle on tyre): peaks known by a dense grid.
    m1, m2, k1, k2, c1 = 14110.0, 3616.0, 960e3, 7.15e6, 30e3

    def frf(f):
        w = 2 * np.pi * np.asarray(f)
        out = []
        for wi in w:
            a = np.array([[k1 - wi**2 * m1 + 1j * wi * c1, -k1 - 1j * wi * c1],
                          [-k1 - 1j * wi * c1, k1 + k2 - wi**2 * m2 + 1j * wi * c1]])
            out.append(np.abs(np.linalg.solve(a, [0.0, k2])))
        return np.array(out)

    coarse = studies.SWEEP_FREQUENCIES  # the grid the scenarios sweep: 0.05 Hz below 2 Hz, 0.25 Hz above
    dense = np.linspace(0.3, 12.0, 200001)
    yc, yd = frf(coarse), frf(dense)
    n = coarse.size
    tr = Transmissibility(freq=coarse, sprung=yc[:, 0], unsprung=yc[:, 1], cycles=np.zeros(n, int),
                          converged=np.ones(n, bool), amplitude=np.zeros((n, 4)), mode="bounce", input_amplitude=1.0)
    pk = hl.resonances(tr)
    low, high = dense < 2.0, dense > 2.0
    true_s = dense[low][np.argmax(yd[low, 0])]
    true_u = dense[high][np.argmax(yd[high, 1])]
    assert abs(pk.sprung.frequency - true_s) < 0.1 * 0.05  # refined well inside the grid
    assert abs(pk.unsprung.frequency - true_u) < 0.1 * 0.25
    assert pk.sprung.value == pytest.approx(yd[low, 0].max(), rel=0.002)
    assert pk.unsprung.value == pytest.approx(yd[high, 1].max(), rel=0.002)
    # ... and much better than the best grid sample
    grid_s = coarse[coarse < 2.0][np.argmax(yc[coarse < 2.0, 0])]
    assert abs(pk.sprung.frequency - true_s) < 0.2 * abs(grid_s - true_s)


def test_threads_do_not_change_the_numbers():
    cfg = hl.preset("IC-1")
    f = [0.5, 1.0, 3.0, 6.0]
    a = hl.transmissibility(cfg, f, "roll", threads=1, progress=False)
    b = hl.transmissibility(cfg, f, "roll", threads=2, progress=False)
    np.testing.assert_array_equal(a.sprung, b.sprung)
    np.testing.assert_array_equal(a.cycles, b.cycles)


def test_sweep_errors():
    cfg = hl.preset("IC-3")
    with pytest.raises(ValueError, match=r"freqs\[1\]"):
        hl.transmissibility(cfg, [1.0, -1.0], progress=False)
    with pytest.raises(ValueError, match="mode"):
        hl.transmissibility(cfg, [1.0], mode="pitch", progress=False)
    with pytest.raises(hl.SimulationError, match="2 Hz: not steady after 10 cycles") as e:
        hl.transmissibility(cfg, [2.0], tolerance=1e-12, max_cycles=10, progress=False)
    assert e.value.flag == "SWEEP_FAILED" and e.value.state == []  # was: no such attributes


def test_a_full_vehicle_of_two_identical_axles_has_the_roll_planes_transmissibility():
    # hl.FullVehicle.from_roll_plane(cfg) splits the roll plane evenly over two identical axles: under the
    # same input at both, it is the roll-plane model twice (the sweep's tolerance 1e-3).
    cfg = hl.preset("IC-3")
    split = hl.FullVehicle.from_roll_plane(cfg)
    f = [0.6, 1.4, 5.0]
    for plane_mode, full_mode in (("roll", "roll"), ("bounce", "heave")):
        plane = hl.transmissibility(cfg, f, plane_mode, progress=False)
        full = hl.transmissibility(split, f, full_mode, progress=False)
        np.testing.assert_allclose(full.sprung, plane.sprung, rtol=1e-3)
        np.testing.assert_allclose(full.unsprung, plane.unsprung, rtol=1e-3)
        assert full.amplitude.shape == (3, 7) and full.strut_velocity.shape == (3, 4)
    # The compressible fidelity through the same mechanism.
    plane = hl.transmissibility(cfg, [1.0], "roll", fidelity="compressible", progress=False)
    full = hl.transmissibility(split, [1.0], "roll", fidelity="compressible", progress=False)
    np.testing.assert_allclose([full.sprung[0], full.unsprung[0]], [plane.sprung[0], plane.unsprung[0]], rtol=1e-3)


@pytest.mark.parametrize("mode", ["heave", "roll", "pitch", "warp"])
def test_full_vehicle_linear_limit_equals_the_analytic_response(mode):
    vehicle = hl.FullVehicle.from_roll_plane(_linear_ic3(), layout="x")
    f = np.array([0.5, 1.3, 4.0, 9.0])
    tr = hl.transmissibility(vehicle, f, mode, amplitude=1e-6, tolerance=1e-5, rtol=1e-10, atol=1e-18, progress=False)
    lin = hl.linear_transmissibility(vehicle, f, mode)
    np.testing.assert_allclose(tr.unsprung, lin.unsprung, rtol=0.01)
    if mode == "warp":
        # The symmetric vehicle's body does not roll under the road's warp: rounding level.
        assert np.abs(tr.sprung).max() < 1e-6 and np.abs(lin.sprung).max() < 1e-9
    else:
        np.testing.assert_allclose(tr.sprung, lin.sprung, rtol=0.01)
    assert tr.converged.all()


def test_full_vehicle_quasi_static_modes_follow_the_road():
    # At a vanishing frequency the body follows the road's heave, roll and pitch (T = 1);
    # a rigid body cannot follow its warp: the struts resist it and the tyres give, T < 1 by
    # the static solution of the linear model.
    vehicle = hl.FullVehicle.from_roll_plane(_linear_ic3().replace(gravity_roll_moment=False))
    for mode in ("heave", "roll", "pitch", "warp"):
        tr = hl.transmissibility(vehicle, [0.02], mode, amplitude=0.01, progress=False)
        lin = hl.linear_transmissibility(vehicle, [0.0], mode)
        assert tr.unsprung[0] == pytest.approx(lin.unsprung[0], rel=0.01), mode
        assert (lin.unsprung[0] < 0.95) if mode == "warp" else (tr.unsprung[0] == pytest.approx(1.0, rel=0.01)), mode
    with pytest.raises(ValueError, match="mode: expected one of 'heave'"):
        hl.transmissibility(vehicle, [1.0], mode="bounce", progress=False)
    with pytest.raises(ValueError, match="vehicle: expected"):
        hl.transmissibility("IC-3", [1.0], progress=False)  # type: ignore[arg-type]


def test_continued_sweeps_keep_the_numbers_and_the_thread_independence():
    # chain_length: each frequency from the previous one's steady state; fixed chains over
    # the sorted frequencies, whatever their order and the thread count.
    cfg = hl.preset("IC-1")
    f = np.array([4.0, 0.5, 8.0, 1.0, 2.0, 1.5, 0.7, 3.0])
    one = hl.transmissibility(cfg, f, "roll", chain_length=4, threads=1, progress=False)
    two = hl.transmissibility(cfg, f, "roll", chain_length=4, threads=2, progress=False)
    np.testing.assert_array_equal(one.sprung, two.sprung)
    np.testing.assert_array_equal(one.cycles, two.cycles)
    rest = hl.transmissibility(cfg, f, "roll", chain_length=1, progress=False)
    np.testing.assert_allclose(one.sprung, rest.sprung, rtol=3e-3)  # each settles to 1e-3
    np.testing.assert_allclose(one.unsprung, rest.unsprung, rtol=3e-3)
    assert one.cycles.sum() < rest.cycles.sum()
    with pytest.raises(ValueError, match="chain_length"):
        hl.transmissibility(cfg, f, "roll", chain_length=0, progress=False)
