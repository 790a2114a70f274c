"""The names renamed for one name per thing still work for one release, each use warning
(DeprecationWarning naming the new name) and giving what the new name gives."""

import pickle

import numpy as np
import pytest

import hydrolink as hl
from hydrolink import excitation as ex


@pytest.mark.parametrize("old,new", [("rounded_step_lateral", "rounded_step_acceleration"),
                                     ("sampled_lateral", "sampled_acceleration"),
                                     ("lateral_sum", "acceleration_sum"),
                                     ("LateralInput", "AccelerationInput")])
def test_old_excitation_names_warn(old, new):
    with pytest.warns(DeprecationWarning, match=f"hydrolink.excitation.{old} is deprecated.*{new}"):
        obj = getattr(ex, old)
    if old == "LateralInput":
        assert obj is ex.AccelerationInput
    elif old == "sampled_lateral":
        t, a = [0.0, 1.0, 2.0], [0.0, 1.0, 0.0]
        assert obj(t, ay=a)(0.5) == ex.sampled_acceleration(t, a)(0.5)
    elif old == "lateral_sum":
        parts = ex.lane_change(), ex.rounded_step_acceleration(1.0)
        assert obj(*parts)(0.7) == ex.acceleration_sum(*parts)(0.7)
    else:
        assert obj(-2.0, 4.0, 0.5)(3.0) == getattr(ex, new)(-2.0, 4.0, 0.5)(3.0)


def test_an_unknown_excitation_name_is_still_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_input"):
        ex.no_such_input


def test_new_inputs_pickle_under_their_new_names():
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
                hl.simulate(hl.FullVehicle(hl.preset("IC-3")), road=road, t_end=0.5, dt=1e-2))


@pytest.mark.parametrize("old,new,column", [("x_s", "bounce", 0), ("theta_s", "roll", 1), ("x_u", "axle_bounce", 2),
                                            ("theta_u", "axle_roll", 3)])
def test_old_result_fields_warn(runs, old, new, column):
    res, _ = runs
    with pytest.warns(DeprecationWarning, match=f"Result.{old} is deprecated.*Result.{new}"):
        value = getattr(res, old)
    np.testing.assert_array_equal(value, getattr(res, new))
    np.testing.assert_array_equal(value, res.q[:, column])


def test_one_name_for_body_motion_on_both_results(runs):
    res, full = runs
    np.testing.assert_array_equal(full.bounce, full.q[:, 0])
    np.testing.assert_array_equal(full.roll, full.q[:, 2])
    assert np.abs(res.roll).max() > 1e-3 and np.abs(full.roll).max() > 1e-3
    with pytest.warns(DeprecationWarning, match="FullResult.z_b is deprecated.*FullResult.bounce"):
        np.testing.assert_array_equal(full.z_b, full.bounce)
    assert {"bounce", "roll"} <= {n for n in dir(type(res))} & {n for n in dir(type(full))}


def test_the_old_layout_name_warns_and_builds_the_same_model():
    with pytest.warns(DeprecationWarning, match="layout='roll-interconnected' is deprecated.*layout='roll'"):
        old = hl.preset("IC-3").replace(layout="roll-interconnected")
    assert old.layout == "roll" and old == hl.preset("IC-3").replace(layout="roll")
    assert hl.static_properties(old) == hl.static_properties(hl.preset("IC-3"))
