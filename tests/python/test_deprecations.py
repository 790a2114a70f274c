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
