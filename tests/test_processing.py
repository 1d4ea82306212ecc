"""Ground-motion processing against closed forms, and the history every step leaves."""

import math
import re

import numpy as np
import pytest

from cabiso import GroundMotion, InputError, read_record
from cabiso.motions import processing as P

G = 9.80665  # standard gravity [m/s^2]


def _sine(amplitude=2.0, f_hz=1.0, cycles=10, dt=1e-3):
    t = np.arange(0.0, cycles / f_hz + dt / 2, dt)
    return GroundMotion(amplitude * np.sin(2 * np.pi * f_hz * t), dt)


# --- scale ---------------------------------------------------------------------------

def test_scale_to_pga_is_exact_and_recorded():
    motion = _sine(amplitude=1.3)
    scaled = P.scale(motion, pga_ms2=3.0)
    assert scaled.pga == pytest.approx(3.0, rel=1e-15)
    np.testing.assert_allclose(scaled.acceleration, motion.acceleration * 3.0 / motion.pga,
                               rtol=1e-15)
    assert scaled.history == (f"scale to PGA 3 m/s^2 (x{3.0 / motion.pga:.6g})",)
    assert P.scale(motion, 2.0).history == ("scale x2",)
    assert motion.history == ()  # pure: the input is untouched
    with pytest.raises(InputError, match="exactly one"):
        P.scale(motion, 2.0, pga_ms2=1.0)
    with pytest.raises(InputError, match="target PGA must be > 0"):
        P.scale(motion, pga_ms2=-1.0)


# --- baseline ------------------------------------------------------------------------

@pytest.mark.parametrize("order", [0, 1, 2, 3])
def test_baseline_removes_polynomials_and_leaves_an_orthogonal_residual(order):
    motion = _sine(dt=0.01)
    t = motion.time
    drift = sum(c * t**j for j, c in enumerate([0.3, -0.05, 2e-3, -1e-4][:order + 1]))
    corrected = P.baseline_correct(GroundMotion(motion.acceleration + drift, 0.01), order)
    # the same result as correcting the clean signal: the polynomial is gone exactly
    clean = P.baseline_correct(motion, order)
    np.testing.assert_allclose(corrected.acceleration, clean.acceleration, atol=1e-10)
    # normal equations: the residual is orthogonal to 1, t, ..., t^order
    x = t / t[-1]
    for j in range(order + 1):
        assert abs(np.dot(corrected.acceleration, x**j)) < 1e-9 * np.sum(np.abs(x**j))
    assert corrected.history[-1] == f"baseline: removed least-squares polynomial of order {order}"
    # a whole number of sine cycles is nearly orthogonal to a constant: barely changed
    if order == 0:
        np.testing.assert_allclose(clean.acceleration, motion.acceleration, atol=1e-3)


def test_baseline_bad_order():
    with pytest.raises(InputError, match="whole number >= 0"):
        P.baseline_correct(_sine(), -1)
    with pytest.raises(InputError, match="needs more than 3 samples"):
        P.baseline_correct(GroundMotion(np.ones(3), 0.1), 3)


# --- filter --------------------------------------------------------------------------

def test_filter_passes_in_band_sine_and_kills_out_of_band():
    dt = 0.005
    t = np.arange(0, 40, dt)
    window = np.sin(np.pi * t / t[-1]) ** 2  # smooth ends, no edge transients
    in_band = np.sin(2 * np.pi * 2.0 * t) * window
    low = np.sin(2 * np.pi * 0.02 * t + 0.3) * 0.5
    high = np.sin(2 * np.pi * 40.0 * t) * window
    motion = GroundMotion(in_band + low + high, dt)
    out = P.bandpass_filter(motion, 0.2, 10.0, order=4)
    core = slice(int(5 / dt), int(35 / dt))
    # Butterworth^2 at 2 Hz: gain 1 - O((2/10)^16), phase exactly zero
    np.testing.assert_allclose(out.acceleration[core], in_band[core], atol=2e-3)
    assert out.history == ("filter: zero-phase Butterworth order 4, 0.2-10 Hz band-pass",)
    # corner gain of the zero-phase filter is 1/2 (-6 dB): check on a pure corner sine
    corner = GroundMotion(np.sin(2 * np.pi * 10.0 * t) * window, dt)
    ratio = (np.max(np.abs(P.bandpass_filter(corner, high_hz=10.0).acceleration[core]))
             / np.max(np.abs(corner.acceleration[core])))
    assert ratio == pytest.approx(0.5, abs=5e-3)
    # 40 Hz through a 10 Hz low-pass: at most the analog |H|^2 = 1 / (1 + 4^8) (bilinear
    # warping only adds attenuation)
    high_only = GroundMotion(high, dt)
    leak = np.max(np.abs(P.bandpass_filter(high_only, high_hz=10.0).acceleration))
    assert leak < 1.0 / (1.0 + 4.0**8)
    assert P.bandpass_filter(motion, low_hz=0.2).history[-1].endswith("0.2 Hz high-pass")


@pytest.mark.parametrize("kwargs, message", [
    ({}, "give low_hz, high_hz or both"),
    ({"low_hz": 5.0, "high_hz": 1.0}, "must be below the high corner"),
    ({"high_hz": 600.0}, r"must be in \(0, 500\) Hz"),
    ({"low_hz": -1.0}, r"must be in \(0, 500\) Hz"),
    ({"low_hz": 1.0, "order": 0}, "order must be a whole number >= 1"),
])
def test_filter_bad_corners(kwargs, message):
    with pytest.raises(InputError, match=message):
        P.bandpass_filter(_sine(), **kwargs)


# --- resample ------------------------------------------------------------------------

def _band_limited(t):
    envelope = np.exp(-((t - 10.0) / 3.0) ** 2)  # smooth and ~0 at both ends
    return envelope * (np.sin(2 * np.pi * 1.1 * t) + 0.4 * np.sin(2 * np.pi * 4.3 * t + 1.0))


@pytest.mark.parametrize("dt, new_dt", [(0.005, 0.01), (0.0024, 0.005), (0.0029, 0.002),
                                        (0.01, 0.0025)])
def test_resample_band_limited_signal(dt, new_dt):
    motion = GroundMotion(_band_limited(np.arange(0, 20, dt)), dt)
    out = P.resample(motion, new_dt)
    assert out.time_step == new_dt
    assert out.npts == math.ceil(motion.npts * dt / new_dt)
    np.testing.assert_allclose(out.acceleration, _band_limited(out.time), atol=2e-3)
    assert re.fullmatch(rf"resample: dt {dt:g} s -> {new_dt:g} s \(polyphase, up \d+ / "
                        r"down \d+\)", out.history[-1])


def test_resample_removes_what_would_alias():
    dt = 0.005
    t = np.arange(0, 20, dt)
    alias = np.exp(-((t - 10.0) / 3.0) ** 2) * np.sin(2 * np.pi * 70.0 * t)  # > 25 Hz
    motion = GroundMotion(_band_limited(t) + alias, dt)
    out = P.resample(motion, 0.02)  # new Nyquist 25 Hz; 70 Hz would fold to 20 Hz
    np.testing.assert_allclose(out.acceleration, _band_limited(out.time), atol=5e-3)


def test_resample_bad_ratio():
    with pytest.raises(InputError, match="not a fraction"):
        P.resample(_sine(dt=0.01), 0.01 * math.pi)
    with pytest.raises(InputError, match="must be > 0"):
        P.resample(_sine(), 0.0)


# --- zero padding --------------------------------------------------------------------

def test_zero_pad():
    motion = GroundMotion(np.array([1.0, -2.0, 3.0]), 0.5, start_time=1.0)
    out = P.zero_pad(motion, before_s=1.0, after_s=0.5)
    np.testing.assert_array_equal(out.acceleration, [0, 0, 1, -2, 3, 0])
    assert out.start_time == 0.0
    assert out.history == ("zero-pad 1 s before, 0.5 s after",)
    with pytest.raises(InputError, match="padding after must be >= 0"):
        P.zero_pad(motion, after_s=-1.0)


# --- Arias intensity, significant duration, trimming -------------------------------------

def test_arias_intensity_of_a_sine_burst():
    amplitude, cycles, f_hz = 2.0, 10, 1.0
    motion = _sine(amplitude, f_hz, cycles, dt=1e-3)
    duration = cycles / f_hz
    exact = math.pi / (2 * G) * amplitude**2 * duration / 2
    # piecewise-linear sin^2 differs from sin^2 by O((omega dt)^2 / 6) ~ 7e-6
    assert P.arias_intensity(motion) == pytest.approx(exact, rel=2e-5)


def test_arias_intensity_exact_for_piecewise_linear():
    dt, slope = 0.01, 3.0
    t = np.arange(0, 2 + dt / 2, dt)
    motion = GroundMotion(slope * t, dt)  # integral of (c t)^2 = c^2 T^3 / 3
    assert P.arias_intensity(motion) == pytest.approx(
        math.pi / (2 * G) * slope**2 * 2.0**3 / 3, rel=1e-12)
    cumulative = P.cumulative_arias_intensity(motion)
    np.testing.assert_allclose(cumulative, math.pi / (2 * G) * slope**2 * t**3 / 3,
                               rtol=1e-10, atol=1e-15)


def test_significant_duration_closed_forms():
    dt = 0.001
    constant = GroundMotion(np.full(4001, 0.7), dt)  # linear Husid curve over 4 s
    assert P.significant_duration(constant) == pytest.approx(0.9 * 4.0, rel=1e-12)
    assert P.significant_duration(constant, 0.25, 0.75) == pytest.approx(2.0, rel=1e-12)
    # 1 s at amplitude 1 then 1 s at amplitude 2: 5 % at 0.25 s, 95 % at 1.9375 s
    steps = GroundMotion(np.where(np.arange(2001) * dt < 1.0, 1.0, 2.0), dt)
    assert P.significant_duration(steps) == pytest.approx(1.9375 - 0.25, abs=2 * dt)
    with pytest.raises(InputError, match="need 0 <= start < end <= 1"):
        P.significant_duration(constant, 0.9, 0.1)


def test_trim_significant():
    dt = 0.001
    steps = GroundMotion(np.where(np.arange(2001) * dt < 1.0, 1.0, 2.0), dt)
    t5, t95 = P.significant_times(steps)
    out = P.trim_significant(steps)
    assert out.start_time <= t5 < out.start_time + dt
    end = out.start_time + out.duration
    assert end - dt < t95 <= end
    assert out.history[-1].startswith("trim to Arias 5-95 %")


def test_significant_duration_of_real_records(records_dir):
    """Against the D5-95 of each PROVENANCE.txt (0.01 s rounding). They come from a
    sample-wise sum of a^2; the exact piecewise-linear integral used here differs by
    O((omega dt)^2) in the Husid curve, which the duration amplifies where the curve is
    flat (measured up to 0.06 s, Sturno UP): 1 % covers it."""
    checked = 0
    for prov in sorted(records_dir.glob("*/PROVENANCE.txt")):
        for block in re.split(r"\n(?=FILE: )", prov.read_text())[1:]:
            name = re.match(r"FILE: (\S+)", block).group(1)
            d595 = float(re.search(r"D5-95 = ([\d.]+) s", block).group(1))
            duration = P.significant_duration(read_record(prov.parent / name))
            assert duration == pytest.approx(d595, rel=1e-2), name
            checked += 1
    assert checked == 28


# --- integration ---------------------------------------------------------------------

def test_integration_exact_for_piecewise_linear():
    dt, c = 0.02, 1.7
    t = np.arange(0, 3 + dt / 2, dt)
    motion = GroundMotion(c * t, dt)
    velocity, displacement = motion.integrated()
    np.testing.assert_allclose(velocity, c * t**2 / 2, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(displacement, c * t**3 / 6, rtol=1e-12, atol=1e-14)
    # between samples too, and beyond the end at the final velocity
    tq = np.array([0.013, 1.2345, 2.9999, 3.5])
    v_at, x_at = motion.velocity_displacement_at(tq)
    inside = tq <= t[-1]
    np.testing.assert_allclose(v_at[inside], c * tq[inside] ** 2 / 2, rtol=1e-12)
    np.testing.assert_allclose(x_at[inside], c * tq[inside] ** 3 / 6, rtol=1e-12)
    t_end = t[-1]
    assert v_at[-1] == pytest.approx(c * t_end**2 / 2, rel=1e-12)
    assert x_at[-1] == pytest.approx(c * t_end**3 / 6 + c * t_end**2 / 2 * (3.5 - t_end),
                                     rel=1e-12)


def test_integration_of_a_sine():
    amplitude, f_hz, dt = 2.0, 1.0, 1e-3
    motion = _sine(amplitude, f_hz, 5, dt)
    w, t = 2 * np.pi * f_hz, motion.time
    velocity, displacement = motion.integrated()
    # exact for the piecewise-linear interpolant, so the error against the smooth sine is
    # the trapezoid rule's leading term -dt^2/12 [a'(t) - a'(0)], and its integral
    v_error = -dt**2 / 12 * amplitude * w * (1 - np.cos(w * t))
    d_error = -dt**2 / 12 * amplitude * (w * t - np.sin(w * t))
    np.testing.assert_allclose(velocity, amplitude / w * (1 - np.cos(w * t)) + v_error,
                               rtol=0, atol=1e-10)
    np.testing.assert_allclose(displacement, amplitude / w * t - amplitude / w**2
                               * np.sin(w * t) + d_error, rtol=0, atol=1e-10)
    assert np.max(np.abs(v_error)) > 1e-6  # so the check above does resolve the error term


def test_history_of_a_chain():
    motion = _sine(dt=0.005)
    out = P.zero_pad(P.bandpass_filter(P.baseline_correct(P.scale(motion, pga_ms2=1.0)),
                                       0.1, 20.0), 1.0, 1.0)
    assert [h.split(":")[0].split(" ")[0] for h in out.history] == [
        "scale", "baseline", "filter", "zero-pad"]
