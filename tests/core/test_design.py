import math

import pytest

from pps_gym.core import Design


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"a": 0.0}, "a"),
        ({"b": -1.0}, "b"),
        ({"a": math.nan}, "a"),
        ({"delta": -0.1}, "delta"),
        ({"delta": 1.6}, "delta"),
        ({"gamma": 2.0}, "gamma"),
        ({"gamma": math.inf}, "gamma"),
        ({"passive_stroke": 0.0}, "passive_stroke"),
    ],
)
def test_bad_parameters_name_the_parameter_and_range(kwargs, name):
    args = {"a": 0.125, "b": 0.125, "delta": 1.0, "gamma": 1.0, **kwargs}
    with pytest.raises(ValueError, match=rf"^{name} must be in"):
        Design(**args)


def test_bounds_are_inclusive_and_values_are_floats():
    d = Design(1, 2, 0, math.pi / 2)
    assert (d.a, d.b, d.delta, d.gamma) == (1.0, 2.0, 0.0, math.pi / 2)
    assert isinstance(d.a, float)


def test_from_degrees_and_with_shape():
    d = Design.from_degrees(0.125, 0.125, 60, 90)
    assert d.delta == pytest.approx(math.pi / 3)
    d2 = d.with_shape(delta=0.1)
    assert (d2.delta, d2.gamma, d2.a) == (0.1, d.gamma, d.a)
    with pytest.raises(ValueError, match="delta"):
        d.with_shape(delta=-1)
