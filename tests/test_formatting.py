import math

import numpy as np
import pytest

from astropark.formatting import format_number


@pytest.mark.parametrize(
    ("x", "kwargs", "text"),
    [
        (251.3456, {}, "251.3"),
        (None, {}, "-"),
        (math.nan, {}, "-"),
        (math.inf, {}, "inf"),
        (-math.inf, {}, "-inf"),
        (-1.43e-14, {"floor": 1e-3}, "0"),
        (9.3e-18, {"floor": 1e-4}, "0"),
        (2.5e-3, {"floor": 1e-3}, "0.0025"),
        (np.float32(1.5), {}, "1.5"),
        (3, {}, "3"),
        (True, {}, "True"),
        ("pass", {}, "pass"),
        (1.23456, {"digits": 2}, "1.2"),
    ],
)
def test_format_number(x, kwargs, text):
    assert format_number(x, **kwargs) == text
