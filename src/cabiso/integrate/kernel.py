"""Compiled kernel: event-driven, error-controlled integration of Eq. (10).

The cabinet's relative motion between events is smooth; the non-smooth parts are
handled as events, never smeared:

* the direction of sliding ``s`` = sgn(d') is a *mode*, constant over a segment, so the
  right-hand side (friction f_r N s, hysteresis |d'| = s d') is smooth within it;
* a zero of d' ends a segment. It is located by the Illinois method on real
  Runge-Kutta steps (not on an interpolant), so the state at the event is as accurate
  as any step, and d' is set to exactly 0 there;
* at d' = 0 with friction, the cabinet sticks (s = 0) while the static demand
  |m x_g'' + n F_c(d, 0, w)| stays within the capacity n f_r N. While stuck d, w and
  the energies are frozen exactly; release is located by bisection on the (analytic or
  piecewise-linear) ground acceleration, and the cabinet leaves in the direction of
  the net demand;
* recorded ground acceleration is piecewise linear: steps never cross a sample, so
  every step sees a smooth input.

Between events an embedded Runge-Kutta pair with local extrapolation runs under a mixed
error test |err_i| <= atol + rtol |y_i| on d, d', w: Dormand-Prince 5(4) (order 5), or
Bogacki-Shampine 3(2) (order 3, half the work per step) where a loose tolerance makes
the higher order wasted because the steps are bounded by the record's samples anyway. Steps also end on every
requested output time, so outputs are step values, not interpolations.

State vector y (length :data:`NSTATE`)::

    0 d [m]   1 d' [m/s]   2 w [-]
    3 input energy      integral of -m x_g'' d' dt          [J]
    4 viscous energy    integral of n sigma_v d'^2 dt        [J]
    5 friction energy   integral of n f_r N |d'| dt          [J]
    6 hysteretic work   integral of n k_w w d' dt            [J]

Parameter vector p: [m, n, ke, knl, sigma_v, kw, frN, A, beta, gamma, nexp] with frN
the sliding friction force of one isolator [N] (see
:meth:`cabiso.Isolator.kernel_parameters`).

Ground: ``gkind`` 0 = harmonic a_g sin(omega t) with gpar = [a_g, omega];
``gkind`` 1 = samples ``gacc`` at t0 + k dt with gpar = [t0, dt], zero outside.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: LLVM fast-math flags that keep inf and NaN semantics (the kernel uses inf).
_FAST = {"contract", "reassoc", "nsz", "arcp"}

NSTATE = 7
HARMONIC = 0
SAMPLED = 1

# status codes returned in stats[4]
OK = 0
STEP_TOO_SMALL = 1
TOO_MANY_STEPS = 2

# Dormand-Prince 5(4) coefficients (Dormand & Prince 1980; Hairer, Norsett & Wanner,
# Solving ODEs I, Table 5.2).
C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
B1, B3, B4, B5, B6 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
E1, E3, E4, E5, E6, E7 = (71 / 57600, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525,
                          -1 / 40)

# Bogacki-Shampine 3(2) coefficients (Bogacki & Shampine 1989), FSAL like DP5.
BS_B1, BS_B2, BS_B3 = 2 / 9, 1 / 3, 4 / 9
BS_E1, BS_E2, BS_E3, BS_E4 = -5 / 72, 1 / 12, 1 / 9, -1 / 8

#: Methods: (name, order of the propagated solution); the integer is the kernel's code.
DP5 = 0
BS3 = 1
METHOD_ORDER = {DP5: 5, BS3: 3}


@njit(cache=True, nogil=True, fastmath=_FAST)
def ground_acceleration(t, gkind, gpar, gacc):
    """x_g''(t) [m/s^2]: harmonic, or linear interpolation of samples (0 outside)."""
    if gkind == HARMONIC:
        return gpar[0] * math.sin(gpar[1] * t)
    x = (t - gpar[0]) / gpar[1]
    n = gacc.shape[0]
    if x < 0.0 or x > n - 1:
        return 0.0
    k = int(math.floor(x))
    if k >= n - 1:
        return gacc[n - 1]
    f = x - k
    return gacc[k] + f * (gacc[k + 1] - gacc[k])


@njit(cache=True, nogil=True, fastmath=_FAST)
def next_extremum(t, omega):
    """The first time after t where sin(omega t) has an extremum [s].

    While stuck, the static demand is monotonic between these, which brackets the
    release exactly.
    """
    k = math.floor((omega * t - 0.5 * math.pi) / math.pi) + 1.0
    tb = (k * math.pi + 0.5 * math.pi) / omega
    if tb <= t:
        tb = ((k + 1.0) * math.pi + 0.5 * math.pi) / omega
    return tb


@njit(cache=True, nogil=True, fastmath=_FAST)
def static_demand(t, d, w, p, gkind, gpar, gacc):
    """Force the friction must resist to keep d' = 0: -m x_g'' - n F_c(d, 0, w) [N]."""
    m, n = p[0], p[1]
    fc = p[2] * d + p[3] * d * d * d + p[5] * w
    return -m * ground_acceleration(t, gkind, gpar, gacc) - n * fc


@njit(cache=True, nogil=True, fastmath=_FAST)
def local_ground(t, gkind, gpar, gacc):
    """The smooth piece of the ground input that starts at t: (g0, g1, t_break).

    Harmonic: a_g sin(omega t) with (g0, g1) = (a_g, omega), smooth everywhere
    (t_break = inf). Sampled: the linear piece g0 + g1 t of the sample interval
    containing t (zero outside the record), t_break its end; a step, which never
    crosses a sample, then evaluates no interpolation index.
    """
    if gkind == HARMONIC:
        return gpar[0], gpar[1], math.inf
    t0, dt = gpar[0], gpar[1]
    n = gacc.shape[0]
    x = (t - t0) / dt
    if x < -1e-9:
        return 0.0, 0.0, t0
    k = int(math.floor(x + 1e-9))
    if k >= n - 1:
        return 0.0, 0.0, math.inf
    slope = (gacc[k + 1] - gacc[k]) / dt
    return gacc[k] - slope * (t0 + k * dt), slope, t0 + (k + 1) * dt


@njit(cache=True, nogil=True, fastmath=_FAST)
def local_acceleration(t, gkind, g0, g1):
    """x_g''(t) [m/s^2] on the current smooth piece (see :func:`local_ground`)."""
    if gkind == HARMONIC:
        return g0 * math.sin(g1 * t)
    return g0 + g1 * t


@njit(cache=True, nogil=True, fastmath=_FAST)
def rhs(t, y, s, p, gkind, g0, g1):
    """Time derivative of the state tuple y in sliding mode s = sgn(d') in {-1, +1}."""
    m, n = p[0], p[1]
    ke, knl, sv, kw, frn = p[2], p[3], p[4], p[5], p[6]
    A, beta, gamma, nexp = p[7], p[8], p[9], p[10]
    d, v, w = y[0], y[1], y[2]
    ag = local_acceleration(t, gkind, g0, g1)
    fc = ke * d + knl * d * d * d + sv * v + kw * w
    aw = abs(w)
    if nexp == 1.0:
        dw = v * (A - s * beta * w - gamma * aw)
    else:
        wn1 = aw ** (nexp - 1.0)
        dw = v * (A - s * beta * wn1 * w - gamma * wn1 * aw)
    return (v, -ag - n * (fc + frn * s) / m, dw,
            -m * ag * v, n * sv * v * v, n * frn * s * v, n * kw * w * v)


@njit(cache=True, nogil=True, fastmath=_FAST)
def comb(y, h, c, k):
    """y + h sum_j c[j] k[j] for state tuples (c: coefficients, k: slopes)."""
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = 0.0
    for j in range(len(c)):
        kj = k[j]
        cj = c[j]
        s0 += cj * kj[0]
        s1 += cj * kj[1]
        s2 += cj * kj[2]
        s3 += cj * kj[3]
        s4 += cj * kj[4]
        s5 += cj * kj[5]
        s6 += cj * kj[6]
    return (y[0] + h * s0, y[1] + h * s1, y[2] + h * s2, y[3] + h * s3, y[4] + h * s4,
            y[5] + h * s5, y[6] + h * s6)


@njit(cache=True, nogil=True, fastmath=_FAST)
def comb_motion(y, h, c, k):
    """As :func:`comb` for d, d', w only; the energies of y pass through unchanged.

    The right-hand side does not depend on the energy integrals, so the stage states
    and the error estimate need only the mechanical components.
    """
    s0 = s1 = s2 = 0.0
    for j in range(len(c)):
        kj = k[j]
        cj = c[j]
        s0 += cj * kj[0]
        s1 += cj * kj[1]
        s2 += cj * kj[2]
    return (y[0] + h * s0, y[1] + h * s1, y[2] + h * s2, y[3], y[4], y[5], y[6])


ZERO = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, nogil=True, fastmath=_FAST)
def dp5_step(t, y, k1, h, s, p, gkind, g0, g1):
    """One Dormand-Prince step of size h from (t, y) with k1 = f(t, y).

    Returns (the 5th-order solution, f at it (FSAL), the embedded error estimate).
    """
    k2 = rhs(t + C2 * h, comb_motion(y, h, (A21,), (k1,)), s, p, gkind, g0, g1)
    k3 = rhs(t + C3 * h, comb_motion(y, h, (A31, A32), (k1, k2)), s, p, gkind, g0, g1)
    k4 = rhs(t + C4 * h, comb_motion(y, h, (A41, A42, A43), (k1, k2, k3)), s, p, gkind, g0, g1)
    k5 = rhs(t + C5 * h, comb_motion(y, h, (A51, A52, A53, A54), (k1, k2, k3, k4)), s, p, gkind,
             g0, g1)
    k6 = rhs(t + h, comb_motion(y, h, (A61, A62, A63, A64, A65), (k1, k2, k3, k4, k5)), s, p,
             gkind, g0, g1)
    ynew = comb(y, h, (B1, B3, B4, B5, B6), (k1, k3, k4, k5, k6))
    k7 = rhs(t + h, ynew, s, p, gkind, g0, g1)
    err = comb_motion(ZERO, h, (E1, E3, E4, E5, E6, E7), (k1, k3, k4, k5, k6, k7))
    return ynew, k7, err


@njit(cache=True, nogil=True, fastmath=_FAST)
def bs3_step(t, y, k1, h, s, p, gkind, g0, g1):
    """One Bogacki-Shampine step (order 3, embedded order 2); returns as dp5_step."""
    k2 = rhs(t + 0.5 * h, comb_motion(y, h, (0.5,), (k1,)), s, p, gkind, g0, g1)
    k3 = rhs(t + 0.75 * h, comb_motion(y, h, (0.75,), (k2,)), s, p, gkind, g0, g1)
    ynew = comb(y, h, (BS_B1, BS_B2, BS_B3), (k1, k2, k3))
    k4 = rhs(t + h, ynew, s, p, gkind, g0, g1)
    err = comb_motion(ZERO, h, (BS_E1, BS_E2, BS_E3, BS_E4), (k1, k2, k3, k4))
    return ynew, k4, err


@njit(cache=True, nogil=True, fastmath=_FAST)
def rk_step(method, t, y, k1, h, s, p, gkind, g0, g1):
    """One step of the chosen pair: (y(t+h), f(t+h, y(t+h)), error estimate)."""
    if method == BS3:
        return bs3_step(t, y, k1, h, s, p, gkind, g0, g1)
    return dp5_step(t, y, k1, h, s, p, gkind, g0, g1)


@njit(cache=True, nogil=True, fastmath=_FAST)
def store(out, row, y):
    """Write the state tuple y into out[row] (unrolled: tuples index fastest so)."""
    out[row, 0] = y[0]
    out[row, 1] = y[1]
    out[row, 2] = y[2]
    out[row, 3] = y[3]
    out[row, 4] = y[4]
    out[row, 5] = y[5]
    out[row, 6] = y[6]


@njit(cache=True, nogil=True, fastmath=_FAST)
def at_rest(y):
    """The state tuple with d' set to exactly 0."""
    return (y[0], 0.0, y[2], y[3], y[4], y[5], y[6])


@njit(cache=True, nogil=True, fastmath=_FAST)
def hermite_min(v0, a0, v1, a1, h):
    """Smallest value on [0, h] of the cubic Hermite interpolant of v (ends v0, v1,
    slopes a0, a1): the ends and the interior zeros of its derivative."""
    # q(th) = c0 + c1 th + c2 th^2 + c3 th^3 on th in [0, 1]
    c1 = h * a0
    c2 = -3.0 * v0 - 2.0 * h * a0 + 3.0 * v1 - h * a1
    c3 = 2.0 * v0 + h * a0 - 2.0 * v1 + h * a1
    best = min(v0, v1)
    # q'(th) = c1 + 2 c2 th + 3 c3 th^2 = 0
    qa, qb, qc = 3.0 * c3, 2.0 * c2, c1
    if qa == 0.0:
        roots = (-qc / qb if qb != 0.0 else -1.0, -1.0)
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return best
        sq = math.sqrt(disc)
        roots = ((-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa))
    for th in roots:
        if 0.0 < th < 1.0:
            val = v0 + th * (c1 + th * (c2 + th * c3))
            if val < best:
                best = val
    return best


@njit(cache=True, nogil=True, fastmath=_FAST)
def hermite_root(v0, a0, v1, a1, h):
    """Root in (0, h) of the cubic Hermite interpolant of v with v0 > 0 > v1.

    A first guess for the event time; Newton from the secant point, kept in the bracket.
    """
    tau = h * v0 / (v0 - v1)
    for _ in range(4):
        th = tau / h
        q = (2 * th**3 - 3 * th**2 + 1) * v0 + (th**3 - 2 * th**2 + th) * h * a0 \
            + (-2 * th**3 + 3 * th**2) * v1 + (th**3 - th**2) * h * a1
        dq = ((6 * th**2 - 6 * th) * v0 + (3 * th**2 - 4 * th + 1) * h * a0
              + (-6 * th**2 + 6 * th) * v1 + (3 * th**2 - 2 * th) * h * a1) / h
        if dq == 0.0:
            break
        new = tau - q / dq
        if new <= 0.0 or new >= h:
            break
        tau = new
    return tau


@njit(cache=True, nogil=True, fastmath=_FAST)
def error_norm2(y, ynew, err, rtol, atol):
    """Mean square of err / (atol + rtol max(|y|, |ynew|)) over d, d', w (energies
    excluded): the squared RMS error norm, which saves a square root per step."""
    acc = 0.0
    for i in range(3):
        sc = atol + rtol * max(abs(y[i]), abs(ynew[i]))
        acc += (err[i] / sc) ** 2
    return acc / 3.0


@njit(cache=True, nogil=True, fastmath=_FAST)
def slip_direction(t, y, p, gkind, gpar, gacc, s_old, tiny):
    """Mode after d' = 0 at time t: -1/+1 to slide that way, 0 to stick."""
    n = p[1]
    cap = n * p[6]
    f = static_demand(t, y[0], y[2], p, gkind, gpar, gacc)
    if abs(f) > cap + tiny:
        return 1 if f > 0 else -1
    if cap > 0.0:
        return 0
    # frictionless and no net force at this instant: look a moment ahead
    f2 = static_demand(t + 1e-7, y[0], y[2], p, gkind, gpar, gacc)
    if f2 > 0:
        return 1
    if f2 < 0:
        return -1
    return -s_old if s_old != 0 else 1


@njit(cache=True, nogil=True, fastmath=_FAST)
def release_time(ta, tb, y, p, gkind, gpar, gacc):
    """First time in (ta, tb] where the static demand exceeds the friction capacity.

    Assumes the demand is monotonic on [ta, tb] (the caller splits at breakpoints) and
    that it exceeds the capacity at tb; bisection to the last representable bit.
    """
    cap = p[1] * p[6]
    lo, hi = ta, tb
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if abs(static_demand(mid, y[0], y[2], p, gkind, gpar, gacc)) > cap:
            hi = mid
        else:
            lo = mid
    return hi


@njit(cache=True, nogil=True, fastmath=_FAST)
def integrate(y0, t0, t_out, gkind, gpar, gacc, p, method, rtol, atol, h0, hmax, max_steps,
              out_y, out_s, stats):
    """Integrate from (t0, y0) and store the state at every time of ``t_out``.

    Parameters
    ----------
    y0 : float64[NSTATE]
        Initial state (d [m], d' [m/s], w [-], energies [J]); a zero d' starts in the
        mode the demand gives (stick or slide).
    t0 : float
        Initial time [s]; t_out must be increasing and >= t0.
    gkind, gpar, gacc : ground input (see module docstring).
    p : float64[11]
        Parameters (module docstring).
    method : int
        DP5 (Dormand-Prince 5(4)) or BS3 (Bogacki-Shampine 3(2)).
    rtol, atol : float
        Relative and absolute tolerance on d [m], d' [m/s], w [-].
    h0, hmax : float
        First trial step and largest step [s] (h0 <= 0 chooses one).
    max_steps : int
        Give up (status TOO_MANY_STEPS) beyond this many accepted steps.
    out_y : float64[len(t_out), NSTATE]
        Filled with the states at t_out.
    out_s : int8[len(t_out)]
        Filled with the mode (-1, 0 stuck, +1) at t_out.
    stats : int64[6]
        Out: accepted steps, rejected steps, d'=0 events, stick phases, status, and the
        Runge-Kutta steps spent locating events.

    Returns
    -------
    y : float64[NSTATE]
        Final state.
    h : float
        Last step size [s], to continue with.
    """
    ns = NSTATE
    # step factor 0.9 err^(-1/(q+1)), written on the squared norm
    expo = -1.0 / 6.0 if method == BS3 else -0.1
    grow_limit = 0.9 ** (-1.0 / expo)  # below it the step factor is >= 1
    y = (y0[0], y0[1], y0[2], y0[3], y0[4], y0[5], y0[6])
    t = t0
    tiny = 1e-12 * (p[0] * 1.0 + 1.0)
    for i in range(6):
        stats[i] = 0
    if y[1] > 0.0:
        s = 1
    elif y[1] < 0.0:
        s = -1
    else:
        s = slip_direction(t, y, p, gkind, gpar, gacc, 0, tiny)
    if s == 0:
        stats[3] += 1
    h = h0 if h0 > 0.0 else min(hmax, 1e-3)
    g0, g1, tb = local_ground(t, gkind, gpar, gacc)
    k1 = rhs(t, y, s, p, gkind, g0, g1)
    nout = t_out.shape[0]
    iout = 0
    # outputs at t0 itself
    while iout < nout and t_out[iout] <= t:
        store(out_y, iout, y)
        out_s[iout] = s
        iout += 1
    while iout < nout:
        if stats[0] >= max_steps:
            stats[4] = TOO_MANY_STEPS
            break
        t_target = t_out[iout]
        g0, g1, tb = local_ground(t, gkind, gpar, gacc)
        if s == 0 and gkind == HARMONIC:
            tb = next_extremum(t, gpar[1])
        t_end = t_target if tb >= t_target else tb
        if s == 0:
            # ---- stuck: d' = 0 exactly, state frozen; look for the release ----
            cap = p[1] * p[6]
            fa = static_demand(t_end, y[0], y[2], p, gkind, gpar, gacc)
            if abs(fa) > cap:
                t = release_time(t, t_end, y, p, gkind, gpar, gacc)
                y = at_rest(y)
                s = slip_direction(t, y, p, gkind, gpar, gacc, 0, 0.0)
                if s == 0:  # exactly at capacity: step past it
                    s = 1 if fa > 0 else -1
                k1 = rhs(t, y, s, p, gkind, g0, g1)
            else:
                t = t_end
            stats[0] += 1
        else:
            # ---- sliding in direction s: one error-controlled step ----
            hh = min(h, hmax, t_end - t)
            lands = hh >= t_end - t
            if lands:
                hh = t_end - t
            if hh <= 1e-14 * max(1.0, abs(t)):
                # already on the target (round-off): snap
                t = t_end
            else:
                ynew, k7, err = rk_step(method, t, y, k1, hh, s, p, gkind, g0, g1)
                errn = error_norm2(y, ynew, err, rtol, atol)  # squared norm
                if errn > 1.0:
                    stats[1] += 1
                    h = hh * max(0.2, 0.9 * errn ** expo)
                    if h < 1e-14 * max(1.0, abs(t)):
                        stats[4] = STEP_TOO_SMALL
                        break
                    continue
                # a dip of s*d' below zero inside the step? cubic Hermite check
                v0, v1, a0, a1 = s * y[1], s * ynew[1], s * k1[1], s * k7[1]
                dip = v1 > 0.0 and a0 < 0.0 and a1 > 0.0 and \
                    hermite_min(v0, a0, v1, a1, hh) < 0.0
                if dip or (v0 <= 0.0 and v1 < 0.0):
                    # a dip, or leaving d' = 0 the wrong way: shorter steps resolve it
                    if hh < 1e-12 * max(1.0, abs(t)):
                        s = slip_direction(t, y, p, gkind, gpar, gacc, s, tiny)
                        if s == 0:
                            stats[3] += 1
                        else:
                            k1 = rhs(t, y, s, p, gkind, g0, g1)
                        continue
                    h = 0.5 * hh
                    stats[1] += 1
                    continue
                if v1 <= 0.0:
                    # ---- d' = 0 inside (t, t+hh]: Illinois on real RK steps ----
                    tau = hh
                    yev = ynew
                    lo, flo = 0.0, v0
                    hi, fhi = hh, v1
                    side = 0
                    vscale = 1e-14 * max(v0, -v1)
                    if v1 < 0.0:
                        tau = hermite_root(v0, a0, v1, a1, hh)
                    for _ in range(60 if v1 < 0.0 else 0):
                        stats[5] += 1
                        yev, _k, _e = rk_step(method, t, y, k1, tau, s, p, gkind, g0, g1)
                        fv = s * yev[1]
                        if abs(fv) <= vscale:
                            break
                        if fv > 0.0:
                            lo, flo = tau, fv
                            if side == 1:
                                fhi *= 0.5
                            side = 1
                        else:
                            hi, fhi = tau, fv
                            if side == -1:
                                flo *= 0.5
                            side = -1
                        if hi - lo <= 4e-16 * max(1.0, abs(t) + hh):
                            break
                        tau = lo + (hi - lo) * flo / (flo - fhi)
                        if tau <= lo or tau >= hi:
                            tau = 0.5 * (lo + hi)
                    t = t + tau
                    y = at_rest(yev)
                    stats[0] += 1
                    stats[2] += 1
                    s = slip_direction(t, y, p, gkind, gpar, gacc, s, tiny)
                    if s == 0:
                        stats[3] += 1
                    else:
                        k1 = rhs(t, y, s, p, gkind, g0, g1)
                    h = max(hh, 1e-6)
                    continue
                t = t_end if lands else t + hh
                y = ynew
                k1 = k7
                stats[0] += 1
                if lands and h >= 5.0 * hh and errn <= grow_limit:
                    pass  # the controller would keep h: spare the power
                else:
                    fac = 5.0 if errn == 0.0 else min(5.0, max(0.2, 0.9 * errn ** expo))
                    h = hh * fac if not lands or fac < 1.0 else max(h, hh * fac)
        while iout < nout and t_out[iout] <= t:
            store(out_y, iout, y)
            out_s[iout] = s
            iout += 1
    yfinal = np.empty((1, ns))
    store(yfinal, 0, y)
    return yfinal[0], h
