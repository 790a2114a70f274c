"""One name for one thing, and no other: the names renamed before 0.1.0 (never released)
are gone, not aliased; the body's motion has the same names on both results; inputs
pickle under their names."""

import pickle

import numpy as np
import pytest

import hydrolink as hl
from hydrolink import excitation as ex


@pytest.mark.parametrize("old", ["rounded_step_lateral", "sampled_lateral", "lateral_sum", "LateralInput"])
def test_old_excitation_names_are_gone(old):
    with pytest.raises(AttributeError, match=old):
        getattr(ex, old)


def test_inputs_pickle_under_their_names():
    a = ex.rounded_step_acceleration(-0.3 * hl.G, 4.0, 0.5)
    assert a._spec[0] == "rounded_step_acceleration"
    b = pickle.loads(pickle.dumps(a + ex.sampled_acceleration([0, 1], [0, 1])))
    assert b(2.0) == pytest.approx(a(2.0) + 1.0)
    assert np.isfinite(b(0.3))


@pytest.fixture(scope="module")
def runs():
    road = ex.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    with hl.validity.collecting():  # the thesis' bump cavitates; these tests are about names
        return (hl.simulate(hl.preset("IC-3"), road=road, t_end=0.5, dt=1e-2),
                hl.simulate(hl.FullVehicle.from_roll_plane(hl.preset("IC-3")), road=road, t_end=0.5, dt=1e-2))


def test_one_name_for_body_motion_on_both_results_and_the_old_ones_are_gone(runs):
    res, full = runs
    np.testing.assert_array_equal(res.bounce, res.q[:, 0])
    np.testing.assert_array_equal(res.roll, res.q[:, 1])
    np.testing.assert_array_equal(full.bounce, full.q[:, 0])
    np.testing.assert_array_equal(full.roll, full.q[:, 2])
    assert np.abs(res.roll).max() > 1e-3 and np.abs(full.roll).max() > 1e-3
    assert {"bounce", "roll"} <= {n for n in dir(type(res))} & {n for n in dir(type(full))}
    for old in ("x_s", "theta_s", "x_u", "theta_u"):
        assert not hasattr(res, old)
    assert not hasattr(full, "z_b")


def test_the_old_layout_name_is_refused_naming_the_layouts():
    with pytest.raises(ValueError, match="^layout: expected one of .*'roll'.*got 'roll-interconnected'"):
        hl.preset("IC-3").replace(layout="roll-interconnected")
