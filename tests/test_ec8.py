"""EN 1998-1 elastic spectrum (3.2.2.2): hand-computed values at the corner periods."""

import math

import numpy as np
import pytest

from cabiso.errors import InputError
from cabiso.motions.ec8 import EC8Spectrum, damping_correction

G = 9.80665


def test_type1_ground_b_hand_values():
    # Table 3.2, ground B: S = 1.2, TB = 0.15, TC = 0.5, TD = 2; eta = 1 at 5 %
    se = EC8Spectrum(1, "B", 0.32 * G)
    t = [0.0, 0.075, 0.15, 0.5, 1.0, 2.0, 4.0]
    expected_g = [0.384, 0.384 * 1.75, 0.96, 0.96, 0.48, 0.24, 0.06]
    np.testing.assert_allclose(se.sa(t) / G, expected_g, rtol=1e-12)
    assert se.zero_period_ms2 == pytest.approx(0.384 * G)
    assert se.corner_periods_s == (0.15, 0.5, 2.0) and se.soil_factor == 1.2


def test_type2_ground_c_ten_percent_damping_hand_values():
    # Table 3.3, ground C: S = 1.5, TB = 0.1, TC = 0.25, TD = 1.2; eta = sqrt(10/15)
    se = EC8Spectrum(2, "c", 0.1 * G, damping=0.10)
    eta = math.sqrt(10 / 15)
    assert se.eta == pytest.approx(eta)
    plateau = 0.1 * 1.5 * 2.5 * eta
    t = [0.0, 0.05, 0.1, 0.25, 0.5, 1.2, 2.0]
    expected_g = [0.15, 0.15 * (1 + 0.5 * (2.5 * eta - 1)), plateau, plateau,
                  plateau * 0.5, plateau * 0.25 / 1.2, plateau * 0.25 * 1.2 / 4.0]
    np.testing.assert_allclose(se.sa(t) / G, expected_g, rtol=1e-12)
    assert se.ground == "C"


@pytest.mark.parametrize("kind", [1, 2])
@pytest.mark.parametrize("ground", list("ABCDE"))
def test_continuous_at_corners(kind, ground):
    se = EC8Spectrum(kind, ground, 2.0)
    for corner in se.corner_periods_s:
        lo, hi = se.sa([corner * (1 - 1e-9), corner * (1 + 1e-9)])
        assert lo == pytest.approx(hi, rel=1e-8)


def test_damping_correction_floor():
    assert damping_correction(0.05) == 1.0
    assert damping_correction(0.30) == 0.55  # sqrt(10/35) = 0.53 < 0.55
    assert damping_correction(0.0) == pytest.approx(math.sqrt(2))


@pytest.mark.parametrize("args", [(3, "B", 1.0), (1, "S1", 1.0), (1, "B", 0.0),
                                  (1, "B", float("nan")), ("x", "A", 1.0)])
def test_bad_input(args):
    with pytest.raises(InputError):
        EC8Spectrum(*args)
