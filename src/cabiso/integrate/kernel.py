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
the higher order wasted because the steps are bounded by the record's samples anyway.
Steps also end on every requested output time, so outputs are step values, not
interpolations.

The arrays the kernel reads and writes (the state y, the parameters p, the ground
input gkind/gpar/gacc, the statistics and the carry) and its codes are laid out by
name in :mod:`cabiso.integrate.layout`. Ground: ``HARMONIC``, a_g sin(omega t); or
``SAMPLED``, samples ``gacc`` at t0 + k dt, zero outside. A sample interval is
evaluated in its own time, a_k + slope (t - t_k): written as g0 + g1 t in absolute
time, its rounding would grow with t (eps slope t) until, in records of a few thousand
seconds, it outweighed the small demand that releases a stuck cabinet.

The isolator's hysteresis is the one law function of the models,
:func:`cabiso.models.isolator.bouc_wen_slope`, compiled inline into :func:`rhs`.
numba's on-disk cache (``cache=True``) is keyed on this file alone: after an edit of
that function, touch this file (and :mod:`cabiso.experiments.characterisation`, which
inlines it too) so the cached machine code is rebuilt.

A run can pause and continue exactly: the kernel (``integrate`` of :func:`integrator`,
one per Runge-Kutta pair, in :data:`INTEGRATE`) keeps everything it carries from step
to step in ``carry`` (slots ``T``, ``H``, ``MODE``, ``Y0``, ``K0``) and the
next output row in ``stats[NEXT_OUTPUT]``, and returns with status ``PAUSED`` after
``budget`` trial steps, so the caller can look at signals and cancellation between
calls (:func:`cabiso.integrate.simulation.simulate`).
"""

from __future__ import annotations

import math

from numba import int64, njit

from ..models.isolator import bouc_wen_slope
from .layout import (
    ACCEPT,
    ACCEPTED,
    BS3,
    DIP,
    DP5,
    E_FRICTION,
    E_HYSTERETIC,
    E_INPUT,
    E_VISCOUS,
    EVENT,
    EVENT_STEPS,
    EVENTS,
    G_AMPLITUDE,
    G_OMEGA,
    G_START,
    G_STEP,
    HARMONIC,
    K0,
    MODE,
    NEXT_OUTPUT,
    NSTATE,
    OK,
    P_BW_A,
    P_BW_BETA,
    P_BW_GAMMA,
    P_BW_N,
    P_COUNT,
    P_FRICTION,
    P_KE,
    P_KNL,
    P_KW,
    P_MASS,
    P_SIGMA_V,
    PAUSED,
    REJECT,
    REJECTED,
    STATUS,
    STEP_TOO_SMALL,
    STICK_PHASES,
    TOO_MANY_STEPS,
    TRIALS,
    Y0,
    D,
    H,
    T,
    V,
    W,
)
from .numba_pipeline import KernelCompiler

#: LLVM fast-math flags that keep inf and NaN semantics (the kernel uses inf).
_FAST = {"contract", "reassoc", "nsz", "arcp"}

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

#: Decorators of the kernel's functions: ``_jit`` for the entry point, ``_helper`` for a
#: function compiled once on its own and called from compiled code only (no Python
#: wrapper), ``_inline`` for a few-line helper copied into its callers at numba's IR level.
#: Inlining at the IR level makes numba type and lower the helper's body again at every
#: call site, which costs more compile time than the call costs at run time: the ground
#: piece (local_ground) inlined at its three sites was 0.7 s of a 5.3 s cold compile,
#: every IR-inlined helper of integrate 0.8 s; compiled on their own and without reference
#: counting, a run takes 2.60 ms against 2.70 ms inlined (LLVM still inlines the calls it
#: finds cheap, in the module the helpers are linked into). None has the C wrapper numba
#: otherwise builds and compiles for every function (for passing it as a first-class
#: function value), 0.18 s of a cold compile; and none counts references (the kernel
#: allocates nothing and its caller holds the arrays), 0.1 s more.
#: integrate's ``side`` (the Illinois end that moved last) is typed int64 from its start,
#: ``side = 0``, so that illinois_step compiles once, not also for the literal 0. Each
#: signature of the builtins min, max and int is a function numba compiles of its own
#: (20 ms each): integrate converts with int64() and takes its minima two by two.
#: All are compiled through :class:`~cabiso.integrate.numba_pipeline.KernelCompiler`,
#: numba's pipeline less the passes the kernel has nothing for (0.4 s of a cold run).
_jit = njit(cache=True, nogil=True, fastmath=_FAST, no_cfunc_wrapper=True, _nrt=False,
           locals={"side": int64}, pipeline_class=KernelCompiler)
_helper = njit(cache=True, nogil=True, fastmath=_FAST, no_cpython_wrapper=True,
               no_cfunc_wrapper=True, _nrt=False, pipeline_class=KernelCompiler)
_inline = njit(cache=True, nogil=True, fastmath=_FAST, inline="always")
#: The isolator law of the models, compiled into the right-hand side.
_slope = _inline(bouc_wen_slope)


@_inline
def sample_interval(t, t0, dt, count):
    """The k of the sample interval [t0 + k dt, t0 + (k+1) dt) that contains t: -1 before
    the first sample, count - 1 from the last on. The break times are computed as t0 + k dt
    and k settled on them (the division rounds), so every caller agrees on them."""
    if t < t0:
        return -1
    k = min(math.floor((t - t0) / dt), count - 1)  # numba's math.floor is an int64
    while k < count - 1 and t0 + (k + 1) * dt <= t:
        k += 1
    while k > 0 and t0 + k * dt > t:
        k -= 1
    return k


@_helper
def local_ground(t, gkind, gpar, gacc):
    """The smooth piece of the ground input that starts at t: (g0, g1, t_origin, t_break).

    The piece gives x_g'' at time ``t_origin + tau`` through :func:`ground_acceleration`
    of (tau, g0, g1). Harmonic: a_g sin(omega t) with (g0, g1) = (a_g, omega),
    t_origin = 0, smooth everywhere (t_break = inf). Sampled: the linear piece
    a_k + slope tau of the sample interval [t_k, t_k+1) containing t (zero outside the
    record), with t_origin = t_k and t_break = t_k+1 > t, both computed as t0 + k dt.
    A step never crosses a sample, so it evaluates no interpolation index.
    """
    if gkind == HARMONIC:
        return gpar[G_AMPLITUDE], gpar[G_OMEGA], 0.0, math.inf
    t0, dt = gpar[G_START], gpar[G_STEP]
    count = gacc.shape[0]
    k = sample_interval(t, t0, dt, count)
    if k < 0:
        return 0.0, 0.0, 0.0, t0
    if k >= count - 1:
        return 0.0, 0.0, 0.0, math.inf
    tk = t0 + k * dt
    return gacc[k], (gacc[k + 1] - gacc[k]) / dt, tk, t0 + (k + 1) * dt


@_inline
def ground_acceleration(tau, gkind, g0, g1):
    """x_g'' at time tau into the piece (g0, g1) of :func:`local_ground` [m/s^2]."""
    if gkind == HARMONIC:
        return g0 * math.sin(g1 * tau)
    return g0 + g1 * tau


@_helper
def static_demand(t, d, w, p, gkind, gpar, gacc):
    """Force the friction must resist to keep d' = 0: -m x_g'' - n F_c(d, 0, w) [N].

    x_g''(t) is evaluated exactly as the steps see it (:func:`local_ground`), so the
    decision to stick or slide agrees with the motion the next step computes.
    """
    m, count = p[P_MASS], p[P_COUNT]
    fc = p[P_KE] * d + p[P_KNL] * d * d * d + p[P_KW] * w
    g0, g1, ts, _ = local_ground(t, gkind, gpar, gacc)
    return -m * ground_acceleration(t - ts, gkind, g0, g1) - count * fc


@_helper
def rhs(t, d, v, w, s, p, gkind, g0, g1):
    """Time derivative of the state in sliding mode s = sgn(d') in {-1, +1}.

    It does not depend on the energy integrals, so only d, d', w are passed. The ground
    acceleration is that of the current smooth piece (g0, g1), and t is the time
    since the piece's origin (see :func:`local_ground`).
    """
    m, count = p[P_MASS], p[P_COUNT]
    ke, knl, sv, kw, frn = p[P_KE], p[P_KNL], p[P_SIGMA_V], p[P_KW], p[P_FRICTION]
    ag = ground_acceleration(t, gkind, g0, g1)
    fc = ke * d + knl * d * d * d + sv * v + kw * w
    dw = v * _slope(w, s, p[P_BW_A], p[P_BW_BETA], p[P_BW_GAMMA], p[P_BW_N])
    # in the slot order of the state (layout: D, V, W, E_INPUT ... E_HYSTERETIC)
    return (v, -ag - count * (fc + frn * s) / m, dw,
            -m * ag * v, count * sv * v * v, count * frn * s * v, count * kw * w * v)


@_helper
def bogacki_shampine_step(t, y, k1, h, s, p, gkind, g0, g1):
    """One Bogacki-Shampine 3(2) step of size h from (t, y) with k1 = f(t, y), as
    :func:`dormand_prince_step`."""
    d, v, w = y[D], y[V], y[W]
    k2 = rhs(t + 0.5 * h, d + h * (0.5 * k1[0]), v + h * (0.5 * k1[1]),
             w + h * (0.5 * k1[2]), s, p, gkind, g0, g1)
    k3 = rhs(t + 0.75 * h, d + h * (0.75 * k2[0]), v + h * (0.75 * k2[1]),
             w + h * (0.75 * k2[2]), s, p, gkind, g0, g1)
    ynew = (y[0] + h * (BS_B1 * k1[0] + BS_B2 * k2[0] + BS_B3 * k3[0]),
            y[1] + h * (BS_B1 * k1[1] + BS_B2 * k2[1] + BS_B3 * k3[1]),
            y[2] + h * (BS_B1 * k1[2] + BS_B2 * k2[2] + BS_B3 * k3[2]),
            y[3] + h * (BS_B1 * k1[3] + BS_B2 * k2[3] + BS_B3 * k3[3]),
            y[4] + h * (BS_B1 * k1[4] + BS_B2 * k2[4] + BS_B3 * k3[4]),
            y[5] + h * (BS_B1 * k1[5] + BS_B2 * k2[5] + BS_B3 * k3[5]),
            y[6] + h * (BS_B1 * k1[6] + BS_B2 * k2[6] + BS_B3 * k3[6]))
    k4 = rhs(t + h, ynew[0], ynew[1], ynew[2], s, p, gkind, g0, g1)
    err = (h * (BS_E1 * k1[0] + BS_E2 * k2[0] + BS_E3 * k3[0] + BS_E4 * k4[0]),
           h * (BS_E1 * k1[1] + BS_E2 * k2[1] + BS_E3 * k3[1] + BS_E4 * k4[1]),
           h * (BS_E1 * k1[2] + BS_E2 * k2[2] + BS_E3 * k3[2] + BS_E4 * k4[2]))
    return ynew, k4, err


@_helper
def dormand_prince_step(t, y, k1, h, s, p, gkind, g0, g1):
    """One Dormand-Prince 5(4) step of size h from (t, y) with k1 = f(t, y) (t counted
    from the origin of the ground piece, see :func:`rhs`).

    Returns (the solution at t + h, f there (FSAL), the embedded error estimate of
    d, d', w). The stage combinations y + h sum_j a_j k_j are written out component by
    component, in the slot order of the state (D, V, W, then the energies); the stages
    need only d, d', w, and the energies are combined once, for the solution.
    """
    d, v, w = y[D], y[V], y[W]
    k2 = rhs(t + C2 * h, d + h * (A21 * k1[0]), v + h * (A21 * k1[1]),
             w + h * (A21 * k1[2]), s, p, gkind, g0, g1)
    k3 = rhs(t + C3 * h, d + h * (A31 * k1[0] + A32 * k2[0]),
             v + h * (A31 * k1[1] + A32 * k2[1]),
             w + h * (A31 * k1[2] + A32 * k2[2]), s, p, gkind, g0, g1)
    k4 = rhs(t + C4 * h, d + h * (A41 * k1[0] + A42 * k2[0] + A43 * k3[0]),
             v + h * (A41 * k1[1] + A42 * k2[1] + A43 * k3[1]),
             w + h * (A41 * k1[2] + A42 * k2[2] + A43 * k3[2]), s, p, gkind, g0, g1)
    k5 = rhs(t + C5 * h, d + h * (A51 * k1[0] + A52 * k2[0] + A53 * k3[0] + A54 * k4[0]),
             v + h * (A51 * k1[1] + A52 * k2[1] + A53 * k3[1] + A54 * k4[1]),
             w + h * (A51 * k1[2] + A52 * k2[2] + A53 * k3[2] + A54 * k4[2]),
             s, p, gkind, g0, g1)
    k6 = rhs(t + h,
             d + h * (A61 * k1[0] + A62 * k2[0] + A63 * k3[0] + A64 * k4[0] + A65 * k5[0]),
             v + h * (A61 * k1[1] + A62 * k2[1] + A63 * k3[1] + A64 * k4[1] + A65 * k5[1]),
             w + h * (A61 * k1[2] + A62 * k2[2] + A63 * k3[2] + A64 * k4[2] + A65 * k5[2]),
             s, p, gkind, g0, g1)
    ynew = (y[0] + h * (B1 * k1[0] + B3 * k3[0] + B4 * k4[0] + B5 * k5[0] + B6 * k6[0]),
            y[1] + h * (B1 * k1[1] + B3 * k3[1] + B4 * k4[1] + B5 * k5[1] + B6 * k6[1]),
            y[2] + h * (B1 * k1[2] + B3 * k3[2] + B4 * k4[2] + B5 * k5[2] + B6 * k6[2]),
            y[3] + h * (B1 * k1[3] + B3 * k3[3] + B4 * k4[3] + B5 * k5[3] + B6 * k6[3]),
            y[4] + h * (B1 * k1[4] + B3 * k3[4] + B4 * k4[4] + B5 * k5[4] + B6 * k6[4]),
            y[5] + h * (B1 * k1[5] + B3 * k3[5] + B4 * k4[5] + B5 * k5[5] + B6 * k6[5]),
            y[6] + h * (B1 * k1[6] + B3 * k3[6] + B4 * k4[6] + B5 * k5[6] + B6 * k6[6]))
    k7 = rhs(t + h, ynew[0], ynew[1], ynew[2], s, p, gkind, g0, g1)
    err = (h * (E1 * k1[0] + E3 * k3[0] + E4 * k4[0] + E5 * k5[0] + E6 * k6[0] + E7 * k7[0]),
           h * (E1 * k1[1] + E3 * k3[1] + E4 * k4[1] + E5 * k5[1] + E6 * k6[1] + E7 * k7[1]),
           h * (E1 * k1[2] + E3 * k3[2] + E4 * k4[2] + E5 * k5[2] + E6 * k6[2] + E7 * k7[2]))
    return ynew, k7, err


@_helper
def store(out, row, y):
    """Write the state tuple y into out[row] (unrolled: tuples index fastest so)."""
    out[row, D] = y[D]
    out[row, V] = y[V]
    out[row, W] = y[W]
    out[row, E_INPUT] = y[E_INPUT]
    out[row, E_VISCOUS] = y[E_VISCOUS]
    out[row, E_FRICTION] = y[E_FRICTION]
    out[row, E_HYSTERETIC] = y[E_HYSTERETIC]


@_helper
def next_trial(stats, max_steps, stop):
    """Count one more trial step of a kernel's loop in ``stats[TRIALS]`` and return OK, or
    return why none may be taken: TOO_MANY_STEPS once ``max_steps`` have been taken in
    all calls, PAUSED once this call's budget ends at ``stop`` trials (the 1-D and plan
    kernels pause and resume alike)."""
    if stats[TRIALS] >= max_steps:
        return TOO_MANY_STEPS
    if stats[TRIALS] >= stop:
        return PAUSED
    stats[TRIALS] += 1
    return OK


@_helper
def next_step(h, hh, errn, expo, grow_limit, lands):
    """The step-size controller of the embedded pairs: the step [s] to take after one of
    hh [s] with the squared error norm ``errn`` [-], hh 0.9 errn^expo, where
    expo = -1 / (2 (q + 1)) for an error estimate of order q (Hairer, Norsett & Wanner,
    Solving ODEs I, II.4).

    Rejected (errn > 1, or NaN: an overflow): at least hh / 5, and hh / 5 when errn is
    NaN. Accepted (errn <= 1): between hh / 5 and 5 hh; a step cut short to land on a target
    (``lands``) keeps the larger planned step ``h`` unless the error asks for less.
    ``grow_limit`` = 0.9^(-1/expo): at or below it the factor is >= 1, so with h >= 5 hh
    the answer is h without the power.
    """
    if not errn <= 1.0:
        return hh * 0.2 if math.isnan(errn) else hh * max(0.2, 0.9 * errn ** expo)
    if lands and h >= 5.0 * hh and errn <= grow_limit:
        return h
    fac = 5.0 if errn == 0.0 else min(5.0, max(0.2, 0.9 * errn ** expo))
    return hh * fac if not lands or fac < 1.0 else max(h, hh * fac)


@_helper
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
        r1 = -qc / qb if qb != 0.0 else -1.0
        r2 = -1.0
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return best
        sq = math.sqrt(disc)
        r1 = (-qb - sq) / (2.0 * qa)
        r2 = (-qb + sq) / (2.0 * qa)
    if 0.0 < r1 < 1.0:
        best = min(best, v0 + r1 * (c1 + r1 * (c2 + r1 * c3)))
    if 0.0 < r2 < 1.0:
        best = min(best, v0 + r2 * (c1 + r2 * (c2 + r2 * c3)))
    return best


@_helper
def illinois_step(cut, fv, lo, flo, hi, fhi, side):
    """One step of the Illinois method on the bracket [lo, hi] of a root (values flo > 0
    at ``lo``, fhi < 0 at ``hi``) after a trial at ``cut`` of value ``fv``: the end that
    stays twice in a row has its value halved; the next trial is the new bracket's
    secant point, or its midpoint where rounding puts the secant point outside.

    Returns (lo, flo, hi, fhi, side, the next trial), side +1 when ``lo`` moved. One
    function, not two: each compiled function costs some 25 ms of a cold compile.
    """
    if fv > 0.0:
        if side == 1:
            fhi *= 0.5
        lo, flo, side = cut, fv, 1
    else:
        if side == -1:
            flo *= 0.5
        hi, fhi, side = cut, fv, -1
    following = lo + (hi - lo) * flo / (flo - fhi)
    if following <= lo or following >= hi:
        following = 0.5 * (lo + hi)
    return lo, flo, hi, fhi, side, following


@_helper
def hermite_root(v0, a0, v1, a1, h):
    """Root in (0, h) of the cubic Hermite interpolant of v with v0 > 0 > v1.

    A first guess for the event time; Newton from the secant point, kept in the bracket.
    """
    tau = h * v0 / (v0 - v1)
    for _ in range(4):
        th = tau / h
        th2 = th * th
        th3 = th2 * th
        q = (2.0 * th3 - 3.0 * th2 + 1.0) * v0 + (th3 - 2.0 * th2 + th) * h * a0 \
            + (-2.0 * th3 + 3.0 * th2) * v1 + (th3 - th2) * h * a1
        dq = ((6.0 * th2 - 6.0 * th) * v0 + (3.0 * th2 - 4.0 * th + 1.0) * h * a0
              + (-6.0 * th2 + 6.0 * th) * v1 + (3.0 * th2 - 2.0 * th) * h * a1) / h
        if dq == 0.0:
            break
        new = tau - q / dq
        if new <= 0.0 or new >= h:
            break
        tau = new
    return tau


@_helper
def slip_direction(t, y, p, gkind, gpar, gacc, s_old, tiny):
    """Mode after d' = 0 at time t: -1/+1 to slide that way, 0 to stick.

    ``s_old`` is the mode before, as a float (an integer literal argument would be a
    type of its own, and a compilation of its own).
    """
    cap = p[P_COUNT] * p[P_FRICTION]
    f = static_demand(t, y[D], y[W], p, gkind, gpar, gacc)
    if abs(f) > cap + tiny:
        return 1 if f > 0 else -1
    if cap > 0.0:
        return 0
    # frictionless and no net force at this instant: look a moment ahead
    f2 = static_demand(t + 1e-7, y[D], y[W], p, gkind, gpar, gacc)
    if f2 > 0:
        return 1
    if f2 < 0:
        return -1
    return -1 if s_old > 0.0 else 1


@_helper
def release_time(ta, tb, y, p, gkind, gpar, gacc):
    """First time in (ta, tb] where the static demand exceeds the friction capacity.

    Assumes the demand is monotonic on [ta, tb] (the caller splits at breakpoints) and
    that it exceeds the capacity at tb; bisection to the last representable bit.
    """
    cap = p[P_COUNT] * p[P_FRICTION]
    lo, hi = ta, tb
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if abs(static_demand(mid, y[D], y[W], p, gkind, gpar, gacc)) > cap:
            hi = mid
        else:
            lo = mid
    return hi


def integrator(method):
    """The kernel ``integrate`` of the Runge-Kutta pair ``method`` (DP5, Dormand-Prince
    5(4), or BS3, Bogacki-Shampine 3(2)), compiled on its own.

    The pair is a constant of the compiled function (a closure variable), so numba drops
    the other pair's branches before it types the function: a first run compiles only
    the pair it uses (the default tolerance uses DP5; 0.2 s of a 3.45 s cold compile).
    numba's on-disk cache keys each on the value of ``method``.
    """

    @_jit
    def integrate(carry, t_out, gkind, gpar, gacc, p, rtol, atol, hmax, max_steps, budget,
                  out_y, out_s, stats):
        """Integrate from the state in ``carry`` and store the state at the times of ``t_out``.

        A call returns when every output is stored (status OK), when it fails, or after
        ``budget`` trial steps (status PAUSED): calling it again with the same arrays then
        continues exactly where it stopped, as if it had not.

        Parameters
        ----------
        carry : float64[NCARRY]
            In and out: time [s] (slot T), next step size [s] (H; <= 0 chooses one), mode
            (MODE: NaN to start, the mode then follows from y and the demand), the state y
            (d [m], d' [m/s], w [-], energies [J]) from slot Y0, and f(t, y) from K0 (set
            at the start).
        t_out : float64[:]
            Increasing output times [s], >= the start time.
        gkind, gpar, gacc : ground input (see module docstring).
        p : float64[11]
            Parameters (module docstring).
        rtol, atol : float
            Relative and absolute tolerance on d [m], d' [m/s], w [-].
        hmax : float
            Largest step [s].
        max_steps : int
            Give up (status TOO_MANY_STEPS) once this many trial steps of any kind
            (accepted, rejected, mode changes) have been taken in all calls.
        budget : int
            Trial steps this call may take before it pauses.
        out_y : float64[len(t_out), NSTATE]
            Filled with the states at t_out.
        out_s : int8[len(t_out)]
            Filled with the mode (-1, 0 stuck, +1) at t_out.
        stats : int64[NSTATS]
            In and out, zero to start: the counters of the slots ACCEPTED ... TRIALS, the
            STATUS and the NEXT_OUTPUT row.
        """
        # step factor 0.9 err^(-1/(q+1)), written on the squared norm
        expo = -1.0 / 6.0 if method == BS3 else -0.1
        rk_step = bogacki_shampine_step if method == BS3 else dormand_prince_step
        grow_limit = 0.9 ** (-1.0 / expo)  # below it the step factor is >= 1
        t = carry[T]
        y = (carry[Y0], carry[Y0 + 1], carry[Y0 + 2], carry[Y0 + 3], carry[Y0 + 4],
             carry[Y0 + 5], carry[Y0 + 6])
        tiny = 1e-12 * (p[P_MASS] * 1.0 + 1.0)
        h = carry[H]
        if h <= 0.0:
            h = min(hmax, 1e-3)
        g0, g1, ts, tb = local_ground(t, gkind, gpar, gacc)
        if math.isnan(carry[MODE]):  # the start
            if y[V] > 0.0:
                s = 1
            elif y[V] < 0.0:
                s = -1
            else:
                s = slip_direction(t, y, p, gkind, gpar, gacc, 0.0, tiny)
            if s == 0:
                stats[STICK_PHASES] += 1
            k1 = rhs(t - ts, y[D], y[V], y[W], s, p, gkind, g0, g1)
        else:
            s = int64(carry[MODE])
            k1 = (carry[K0], carry[K0 + 1], carry[K0 + 2], carry[K0 + 3], carry[K0 + 4],
                  carry[K0 + 5], carry[K0 + 6])
        stats[STATUS] = OK
        nout = t_out.shape[0]
        iout = stats[NEXT_OUTPUT]
        stop = stats[TRIALS] + budget
        # outputs at the start time itself
        while iout < nout and t_out[iout] <= t:
            store(out_y, iout, y)
            out_s[iout] = s
            iout += 1
        while iout < nout:
            status = next_trial(stats, max_steps, stop)
            if status != OK:
                stats[STATUS] = status
                break
            t_target = t_out[iout]
            if t >= tb:  # the next piece of the ground input (t only moves forward)
                g0, g1, ts, tb = local_ground(t, gkind, gpar, gacc)
            t_stop = tb
            if s == 0 and gkind == HARMONIC:
                # while stuck, the demand is monotonic between extrema of sin(omega t)
                omega = gpar[G_OMEGA]
                kx = math.floor((omega * t - 0.5 * math.pi) / math.pi) + 1.0
                t_stop = (kx * math.pi + 0.5 * math.pi) / omega
                if t_stop <= t:
                    t_stop = ((kx + 1.0) * math.pi + 0.5 * math.pi) / omega
            t_end = t_target if t_stop >= t_target else t_stop
            if s == 0:
                # ---- stuck: d' = 0 exactly, state frozen; look for the release ----
                cap = p[P_COUNT] * p[P_FRICTION]
                fa = static_demand(t_end, y[D], y[W], p, gkind, gpar, gacc)
                if abs(fa) > cap:
                    t = release_time(t, t_end, y, p, gkind, gpar, gacc)
                    y = (y[D], 0.0, y[W], y[E_INPUT], y[E_VISCOUS], y[E_FRICTION],
                         y[E_HYSTERETIC])
                    s = slip_direction(t, y, p, gkind, gpar, gacc, 0.0, 0.0)
                    if s == 0:  # exactly at capacity: step past it
                        s = 1 if fa > 0 else -1
                    k1 = rhs(t - ts, y[D], y[V], y[W], s, p, gkind, g0, g1)
                else:
                    t = t_end
                stats[ACCEPTED] += 1
            else:
                # ---- sliding in direction s: one error-controlled step ----
                hh = min(min(h, hmax), t_end - t)
                lands = hh >= t_end - t
                if lands:
                    hh = t_end - t
                if hh <= 1e-14 * max(1.0, abs(t)):
                    # already on the target (round-off): snap
                    t = t_end
                else:
                    # The trial step of size hh and, if d' = 0 inside it, the steps of the
                    # event iteration share one Runge-Kutta call (compiled once).
                    tl = t - ts
                    tau = hh
                    locating = False
                    outcome = ACCEPT
                    ynew, k7, errn = y, k1, 0.0
                    v0 = v1 = a0 = a1 = 0.0
                    lo = flo = hi = fhi = vscale = 0.0
                    side = 0
                    nit = 0
                    while True:
                        ystep, kstep, err = rk_step(tl, y, k1, tau, s, p, gkind, g0, g1)
                        if not locating:
                            ynew, k7 = ystep, kstep
                            # squared RMS error norm of d, d', w (energies excluded)
                            sc0 = atol + rtol * max(abs(y[D]), abs(ynew[D]))
                            sc1 = atol + rtol * max(abs(y[V]), abs(ynew[V]))
                            sc2 = atol + rtol * max(abs(y[W]), abs(ynew[W]))
                            errn = ((err[D] / sc0) ** 2 + (err[V] / sc1) ** 2
                                    + (err[W] / sc2) ** 2) / 3.0
                            if not errn <= 1.0:  # too large, or not a number (overflow)
                                outcome = REJECT
                                break
                            # a dip of s*d' below zero inside the step? cubic Hermite check
                            v0, v1, a0, a1 = s * y[V], s * ynew[V], s * k1[V], s * k7[V]
                            dip = v1 > 0.0 and a0 < 0.0 and a1 > 0.0 and \
                                hermite_min(v0, a0, v1, a1, hh) < 0.0
                            if dip or (v0 <= 0.0 and v1 < 0.0):
                                outcome = DIP
                                break
                            if v1 > 0.0:
                                break
                            # ---- d' = 0 inside (t, t+hh]: Illinois on real RK steps ----
                            outcome = EVENT
                            if v1 == 0.0:
                                break
                            lo, flo = 0.0, v0
                            hi, fhi = hh, v1
                            vscale = 1e-14 * max(v0, -v1)
                            tau = hermite_root(v0, a0, v1, a1, hh)
                            locating = True
                            continue
                        stats[EVENT_STEPS] += 1
                        ynew = ystep
                        fv = s * ystep[V]
                        if abs(fv) <= vscale:
                            break
                        lo, flo, hi, fhi, side, following = illinois_step(tau, fv, lo, flo,
                                                                          hi, fhi, side)
                        if hi - lo <= 4e-16 * max(1.0, abs(t) + hh):
                            break
                        tau = following
                        nit += 1
                        if nit >= 60:
                            break
                    if outcome == REJECT:
                        stats[REJECTED] += 1
                        h = next_step(h, hh, errn, expo, grow_limit, lands)
                        if h < 1e-14 * max(1.0, abs(t)):
                            stats[STATUS] = STEP_TOO_SMALL
                            break
                        continue
                    if outcome == DIP:
                        # a dip, or leaving d' = 0 the wrong way: shorter steps resolve it
                        if hh < 1e-12 * max(1.0, abs(t)):
                            # no shorter step can: d' is zero within rounding. Take the mode
                            # the demand gives; if it is the one that just failed, the demand
                            # exceeds the capacity by less than a step can show: stick.
                            y = (y[D], 0.0, y[W], y[E_INPUT], y[E_VISCOUS], y[E_FRICTION],
                         y[E_HYSTERETIC])
                            s_new = slip_direction(t, y, p, gkind, gpar, gacc, float(s), tiny)
                            s = 0 if s_new == s else s_new
                            if s == 0:
                                stats[STICK_PHASES] += 1
                            else:
                                k1 = rhs(t - ts, y[D], y[V], y[W], s, p, gkind, g0, g1)
                            continue
                        h = 0.5 * hh
                        stats[REJECTED] += 1
                        continue
                    if outcome == EVENT:
                        t = t + tau
                        y = (ynew[D], 0.0, ynew[W], ynew[E_INPUT], ynew[E_VISCOUS],
                             ynew[E_FRICTION], ynew[E_HYSTERETIC])
                        stats[ACCEPTED] += 1
                        stats[EVENTS] += 1
                        s = slip_direction(t, y, p, gkind, gpar, gacc, float(s), tiny)
                        if s == 0:
                            stats[STICK_PHASES] += 1
                        else:
                            k1 = rhs(t - ts, y[D], y[V], y[W], s, p, gkind, g0, g1)
                        h = max(hh, 1e-6)
                        continue
                    t = t_end if lands else t + hh
                    y = ynew
                    k1 = k7
                    stats[ACCEPTED] += 1
                    h = next_step(h, hh, errn, expo, grow_limit, lands)
            while iout < nout and t_out[iout] <= t:
                store(out_y, iout, y)
                out_s[iout] = s
                iout += 1
        stats[NEXT_OUTPUT] = iout
        carry[T] = t
        carry[H] = h
        carry[MODE] = s
        for i in range(NSTATE):
            carry[Y0 + i] = y[i]
            carry[K0 + i] = k1[i]

    return integrate


#: The kernel of each Runge-Kutta pair, by its code (layout.DP5, layout.BS3).
INTEGRATE = {DP5: integrator(DP5), BS3: integrator(BS3)}
