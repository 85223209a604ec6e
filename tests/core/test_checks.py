import math

import numpy as np
import pytest

from pps_gym.core.checks import check_range


def test_check_range_returns_a_float_of_any_real_number():
    assert check_range("x", 1, 0.0, 2.0) == 1.0 and isinstance(check_range("x", np.float32(0.5), 0.0, 1.0), float)
    assert check_range("x", 2.0, 0.0, 2.0) == 2.0  # the high end is allowed


@pytest.mark.parametrize(
    ("value", "low_open", "match"),
    [
        (0.0, True, r"x must be in \(0, 2\], got 0.0"),
        (-1.0, False, r"x must be in \[0, 2\], got -1.0"),
        (math.nan, False, r"x must be in \[0, 2\], got nan"),
        (True, False, r"x must be a number in \[0, 2\], got True"),  # float(True) would be 1.0
        ("1.5", False, r"x must be a number in \[0, 2\], got '1.5'"),  # float('1.5') would be 1.5
    ],
)
def test_check_range_names_the_parameter_and_the_range(value, low_open, match):
    with pytest.raises(ValueError, match=match):
        check_range("x", value, 0.0, 2.0, low_open=low_open)
