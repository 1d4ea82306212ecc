"""Compiled kernel of the cabinet in plan (u_x, u_y, yaw): event-driven, error-controlled
integration of Eq. (M1)-(M2) of :mod:`cabiso.models.cabinet3d` with exact stick-slip.

The state is (u_x, u_y, theta, u_x', u_y', theta', z of every isolator, four energy
integrals) in the slots of :mod:`cabiso.integrate.layout3d`. The body is in one of
three modes, each with a smooth right-hand side, and every change of mode is an event
located on real Runge-Kutta steps, as in the 1-D kernel (:mod:`cabiso.integrate.kernel`):

* STUCK: u' = theta' = 0 exactly; u, theta, z and the energies are frozen. It stays
  while the demand D(t) (springs, and -m a_g) lies in the capacity set C(t) of the BTUs
  (:func:`cabiso.integrate.friction3d.holds`). Within a sample interval D and the
  capacities are linear in t, so the times at which D is held form an interval: the
  release is the first time the end of the interval is not held, found by bisection to
  the last bit. The body then leaves with the twist of Gauss' principle with maximum
  dissipation (:func:`~cabiso.integrate.release3d.release_twist`).
* SLIDE: each isolator's friction f_i = -f_r N_i u_i, u_i = v_i / |v_i|. Over a step
  each u_i is continued past v_i = 0 by reflection: u_i = sigma_i v_i / |v_i|, sigma_i =
  sgn(v_i . n_i) with n_i the direction at the step's start (and the hysteresis branch
  likewise), so the right-hand side stays smooth through a zero of v_i, and
  e_i = v_i . n_i is an event function: a step in which some e_i turns negative is cut
  back to the first zero by the Illinois method on real steps. At that zero either
  |v_i| ~ 0 (an isolator stops; if all do, the body stops), or v_i merely turned by a
  right angle within the step (then the step is retried shorter). An isolator that
  stops while the body turns starts a pivot if its reaction fits in its capacity, or
  leaves zero in the direction of :func:`~cabiso.integrate.release3d.
  departure_direction`; a body that stops sticks (D in C) or leaves with the release
  twist. Its velocity is set to zero exactly there (an impulse at the isolator, of the
  size of the event's rounding).
* PIVOT about isolator j: v_j = 0, the body turns about j, (J + m |rho_j|^2) theta''
  = the moment about j of all forces but j's friction, which is the reaction that keeps
  v_j = 0; the other frictions have fixed directions (as the 1-D kernel's sign s).
  Events: theta' = 0 (the body stops), and |f_j| = f_r N_j (j starts to slide, in the
  direction opposite to its reaction).

Slow phases. Where an isolator moves so slowly that the relaxation of its friction
direction, at the rate f_r N_i (1/m + |rho_i|^2/J) / |v_i|, is stiff for the step (just
after a release, just before a stop), an explicit pair is unstable whatever its
accuracy. There the step is implicit-explicit (:mod:`cabiso.integrate.slow3d`:
ARS(2,2,2), the friction implicit, each implicit stage the prox problem of Eq. F3 with
the mass scaled by the stage, which holds the body or pivots it by itself), with the
IMEX Euler step as the embedded first-order estimate. A stop or a pivot inside such a
step is then resolved by the step control (second order) rather than located as an
event; the state after it is decided as after an event.

The normal loads N_i (models.geometry, Eq. N1-N2) depend on the CM's absolute
acceleration, which depends on the frictions: the right-hand side solves that linear
relation exactly (2 x 2 while sliding, scalar while pivoting). An isolator whose N_i
would be negative (uplift) carries no friction (and no tension) while it lasts; the
response reports it.

The error test |err_k| <= atol + rtol |y_k| (RMS) covers u [m], u' [m/s], z [-] and the
yaw measured at the isolators, L theta [m] and L theta' [m/s] (L = P_LENGTH). The pairs
are those of the 1-D kernel (Dormand-Prince 5(4), Bogacki-Shampine 3(2)); steps end on
every sample of a record and on every output time. Energies are integrated alongside:
input of -m a_g . u', viscous sum sigma_v,k v_k^2, friction sum f_r N_i |v_i| and the
hysteretic work sum k_w,k z_k v_k, so the balance closes to the integration error.

The kernel is five modules: :mod:`~cabiso.integrate.forces3d` (the right-hand side),
:mod:`~cabiso.integrate.rk3d` (a Runge-Kutta step), :mod:`~cabiso.integrate.modes3d`
(modes, events, their location), :mod:`~cabiso.integrate.slow3d` (slow phases) and this
one (the loop, :func:`integrate3d`), with :mod:`~cabiso.integrate.friction3d` and
:mod:`~cabiso.integrate.release3d` (the friction problems). numba's cache is keyed on
each function's file: after an edit of the law functions they compile inline
(:func:`cabiso.models.bidirectional.bidirectional_bouc_wen_rate`,
:func:`cabiso.models.isolator.bouc_wen_slope`) or of an inlined helper of another
module, touch the modules that use it (or clear their ``__pycache__``).
"""

from __future__ import annotations

import math

import numpy as np

from .forces3d import (
    _entry,
    _jit,
    ground3,
    ground_piece,
    rhs,
)
from .friction3d import NONE
from .kernel import hermite_min, next_step, next_trial
from .layout3d import (
    A_N0,
    A_TH,
    A_X,
    A_Y,
    ACCEPTED,
    BS3,
    C_CJ,
    C_FJX,
    C_FJY,
    C_H,
    C_MODE,
    C_PIVOT,
    C_SIGN,
    C_T,
    C_Y,
    FRICTION_FAILED,
    G_OMEGA,
    HARMONIC,
    I_Q0,
    I_QX,
    I_QY,
    IMEX_STEPS,
    L_BREAK,
    L_ORIGIN,
    NENERGY,
    NEXT_OUTPUT,
    NPIECE,
    OK,
    OM,
    P_FR,
    P_GRAVITY,
    P_LENGTH,
    PIVOT,
    PIVOT_PHASES,
    REJECTED,
    SLIDE,
    STATUS,
    STEP_TOO_SMALL,
    STICK_PHASES,
    STUCK,
    TH,
    TRIALS,
    VX,
    VY,
    Z0,
)
from .modes3d import (
    BODY_STOPPED_EVENT,
    ISOLATOR_STOPPED,
    PIVOT_RELEASED,
    STOPPED,
    after_event,
    body_speed,
    decide_at_rest,
    event_value,
    isolator_velocity,
    locate_event,
    refresh_directions,
    slide_events,
    stuck_interval,
)
from .rk3d import rk_step
from .slow3d import IMEX_EXPO, IMEX_GROW_LIMIT, after_imex, imex_step, slow_isolators


@_jit
def store_output(row, t, y, k1, mode, pj, piece, gkind, p, iso, out_y, out_mode, out_aux):
    """Write the state, the mode and the accelerations and normal loads at t into the
    output row (layout3d A_* slots)."""
    n = iso.shape[0]
    for i in range(y.shape[0]):
        out_y[row, i] = y[i]
    out_mode[row] = mode + (pj if mode == PIVOT else 0)
    agx, agy, agz = ground3(t - piece[L_ORIGIN], gkind, piece)
    if mode == STUCK:
        out_aux[row, A_X] = out_aux[row, A_Y] = out_aux[row, A_TH] = 0.0
    else:
        out_aux[row, A_X], out_aux[row, A_Y], out_aux[row, A_TH] = k1[VX], k1[VY], k1[OM]
    ax, ay = agx + out_aux[row, A_X], agy + out_aux[row, A_Y]
    for i in range(n):
        out_aux[row, A_N0 + i] = (iso[i, I_Q0] * (p[P_GRAVITY] + agz) + iso[i, I_QX] * ax
                                  + iso[i, I_QY] * ay)


@_jit
def error_norm(y, ynew, err, rtol, atol, length):
    """Squared RMS of err_k / (atol + rtol max(|y_k|, |ynew_k|)) over u, u', z, with the
    yaw components measured at the length scale (L theta, L theta')."""
    nm = err.shape[0]
    errn = 0.0
    for i in range(nm):
        scale = length if (i == TH or i == OM) else 1.0
        sc = atol + rtol * max(abs(y[i]), abs(ynew[i])) * scale
        errn += (err[i] * scale / sc) ** 2
    return errn / nm


@_entry
def integrate3d(carry, t_out, gkind, gpar, gacc, p, iso, method, rtol, atol, hmax,
                max_steps, budget, out_y, out_mode, out_aux, stats):
    """Integrate from the state in ``carry``, storing the state at the times of ``t_out``.

    Like the 1-D kernel (:func:`cabiso.integrate.kernel.integrator`): returns when every
    output is stored (status OK), on failure, or after ``budget`` trial steps (PAUSED;
    calling again continues exactly). Arrays are laid out in :mod:`cabiso.integrate.layout3d`.

    Parameters
    ----------
    carry : float64[carry_size(n)]
        In and out: time [s], next step [s], mode (NaN to start), pivot data, the state,
        f(t, y) and the reference directions.
    t_out : float64[:]
        Increasing output times [s], >= the start time.
    gkind, gpar, gacc : ground input (HARMONIC or SAMPLED; gacc is npts x 3).
    p : float64[NPARAM]
        Scalar parameters.
    iso : float64[n, NISO]
        The isolator table.
    method : int
        DP5 or BS3.
    rtol, atol : float
        Relative and absolute tolerance (module docstring).
    hmax : float
        Largest step [s].
    max_steps, budget : int
        As in the 1-D kernel.
    out_y : float64[len(t_out), state_size(n)]
        The states at t_out.
    out_mode : int8[len(t_out)]
        STUCK, SLIDE, or PIVOT + j (pivoting about isolator j).
    out_aux : float64[len(t_out), aux_size(n)]
        u_x'', u_y'' [m/s^2], theta'' [rad/s^2] and N_i [N] at t_out.
    stats : int64[NSTATS]
        In and out, zero to start.
    """
    n = iso.shape[0]
    ns = Z0 + 2 * n + NENERGY
    nm = Z0 + 2 * n
    ck = C_Y + ns
    cd = C_Y + 2 * ns
    length = p[P_LENGTH]
    friction = p[P_FR] > 0.0
    expo = -1.0 / 6.0 if method == BS3 else -0.1
    grow_limit = 0.9 ** (-1.0 / expo)
    y = carry[C_Y:C_Y + ns].copy()
    k1 = carry[ck:ck + ns].copy()
    nref = carry[cd:cd + 2 * n].copy()
    ynew = np.empty(ns)
    knew = np.empty(ns)
    err = np.empty(nm)
    ytmp = y.copy()
    kst = np.empty((5, ns))
    nload = np.zeros(n)
    dirs = np.zeros(3 * n)
    c = np.empty(n)
    e0 = np.empty(n)
    piece = np.empty(NPIECE)
    w = np.zeros(3)
    t = carry[C_T]
    h = carry[C_H]
    if h <= 0.0:
        h = min(hmax, 1e-3)
    ground_piece(t, gkind, gpar, gacc, piece)
    fjx, fjy, cj = carry[C_FJX], carry[C_FJY], carry[C_CJ]
    stats[STATUS] = OK
    if math.isnan(carry[C_MODE]):  # the start
        pj, sgn = NONE, 0.0
        if not friction:
            mode = SLIDE
        elif y[VX] != 0.0 or y[VY] != 0.0 or y[OM] != 0.0:
            mode = SLIDE
            for i in range(n):
                nref[2 * i], nref[2 * i + 1] = 1.0, 0.0
            refresh_directions(y, iso, p, nref)
        else:
            mode, pj, sgn, ok = decide_at_rest(t - piece[L_ORIGIN], y, gkind, piece, p, iso,
                                               c, w, nref, np.int64(1))
            if not ok:
                stats[STATUS] = FRICTION_FAILED
                return
            if mode == STUCK:
                stats[STICK_PHASES] += 1
            elif mode == PIVOT:
                stats[PIVOT_PHASES] += 1
        if mode == STUCK:
            for i in range(ns):
                k1[i] = 0.0
        else:
            _, fjx, fjy, cj = rhs(mode, pj, sgn, t - piece[L_ORIGIN], y, nref, piece, gkind,
                                  p, iso, k1, nload, dirs)
    else:
        mode = int(carry[C_MODE])
        pj, sgn = np.int64(carry[C_PIVOT]), carry[C_SIGN]
    nout = t_out.shape[0]
    iout = stats[NEXT_OUTPUT]
    stop = stats[TRIALS] + budget
    stalls = 0
    while True:
        while iout < nout and t_out[iout] <= t:
            store_output(iout, t, y, k1, mode, pj, piece, gkind, p, iso, out_y, out_mode,
                         out_aux)
            iout += 1
        if iout >= nout:
            break
        status = next_trial(stats, max_steps, stop)
        if status != OK:
            stats[STATUS] = status
            break
        t_target = t_out[iout]
        ground_piece(t, gkind, gpar, gacc, piece)
        tb = piece[L_BREAK]
        if mode == STUCK and gkind == HARMONIC:
            # while stuck: checks at 64 points a period (the extrema of a motion along
            # one direction among them, where the demand turns back)
            grid = 2.0 * math.pi / (64.0 * gpar[G_OMEGA])
            tb = (math.floor(t / grid) + 1.0) * grid
            if tb <= t:
                tb += grid
        t_end = min(t_target, tb)
        origin = piece[L_ORIGIN]
        if mode == STUCK:
            # ---- stuck: u' = 0 exactly, the state frozen; look for the release ----
            stats[ACCEPTED] += 1
            t, mode, pj, sgn, fjx, fjy, cj, ok = stuck_interval(
                t, t_end, origin, y, k1, gkind, piece, p, iso, c, w, nref, nload, dirs,
                stats)
            if not ok:
                stats[STATUS] = FRICTION_FAILED
                break
            continue
        # ---- moving: one error-controlled step ----
        if t_end - t <= 1e-14 * max(1.0, abs(t)):
            t = t_end  # already on the target (round-off): snap
            continue
        hh = min(h, hmax, t_end - t)
        lands = hh >= t_end - t
        if lands:
            hh = t_end - t
        tau = t - origin
        if mode == SLIDE and friction and slow_isolators(y, hh, nload, p, iso) > 0:
            # ---- a slow body: implicit-explicit step, the friction implicit ----
            kind, j3, ok = imex_step(tau, y, hh, nref, piece, gkind, p, iso, ynew, err, ytmp,
                                     kst, nload, dirs, c, w)
            if not ok:
                stats[STATUS] = FRICTION_FAILED
                break
            errn = error_norm(y, ynew, err, rtol, atol, length)
            if not errn <= 1.0:
                stats[REJECTED] += 1
                h = next_step(h, hh, errn, IMEX_EXPO, IMEX_GROW_LIMIT, lands)
                if h < 1e-14 * max(1.0, abs(t)):
                    stats[STATUS] = STEP_TOO_SMALL
                    break
                continue
            stats[ACCEPTED] += 1
            stats[IMEX_STEPS] += 1
            t = t_end if lands else t + hh
            for i in range(ns):
                y[i] = ynew[i]
            mode, pj, sgn, fjx, fjy, cj, ok = after_imex(kind, j3, t - origin, y, k1, gkind,
                                                         piece, p, iso, c, w, nref,
                                                         nload, dirs, stats)
            if not ok:
                stats[STATUS] = FRICTION_FAILED
                break
            h = next_step(h, hh, errn, IMEX_EXPO, IMEX_GROW_LIMIT, lands)
            continue
        refl, fjx1, fjy1, cj1 = rk_step(method, tau, y, k1, hh, mode, pj, sgn, nref, piece,
                                        gkind, p, iso, ynew, knew, err, ytmp, kst, nload,
                                        dirs)
        errn = error_norm(y, ynew, err, rtol, atol, length)
        if not errn <= 1.0:
            stats[REJECTED] += 1
            h = next_step(h, hh, errn, expo, grow_limit, lands)
            if h < 1e-14 * max(1.0, abs(t)):
                stats[STATUS] = STEP_TOO_SMALL
                break
            continue
        # ---- events ----
        value, which, dip, dip_j = math.inf, NONE, False, NONE
        om0, value0 = 1.0, 1.0
        if mode == SLIDE and friction:
            value, which, dip, dip_j = slide_events(y, ynew, k1, knew, hh, nref, e0, iso, p,
                                                    refl)
        elif mode == PIVOT:
            om0 = abs(y[OM]) if y[OM] != 0.0 else 1.0
            value0 = min(1.0, 1.0 - (fjx * fjx + fjy * fjy) / (cj * cj)) if cj > 0.0 \
                else -1.0
            if value0 <= 0.0:
                # the pivot cannot hold from the start: isolator pj slides at once
                mode, pj, sgn, fjx, fjy, cj, ok = after_event(
                    np.int64(PIVOT_RELEASED), pj, tau, y, 0.0, gkind, piece, p, iso, c, w,
                    nref, k1, knew, nload, dirs, fjx, fjy, stats)
                continue
            v0, v1 = sgn * y[OM], sgn * ynew[OM]
            a0, a1 = sgn * k1[OM], sgn * knew[OM]
            if v1 > 0.0 and a0 < 0.0 and a1 > 0.0 and hermite_min(v0, a0, v1, a1, hh) < 0.0:
                dip = True
            else:
                value, which = event_value(mode, ynew, knew, nref, e0, iso, sgn, om0, fjx1,
                                           fjy1, cj1)
        if dip:
            stats[REJECTED] += 1
            h = 0.5 * hh
            if hh < 1e-12 * max(1.0, abs(t)):
                # no shorter step resolves it: that velocity is zero within rounding here
                stalls += 1
                if stalls > 8:
                    stats[STATUS] = STEP_TOO_SMALL
                    break
                if mode == PIVOT or dip_j < 0:
                    kind = np.int64(BODY_STOPPED_EVENT)
                else:
                    kind = np.int64(ISOLATOR_STOPPED)
                mode, pj, sgn, fjx, fjy, cj, ok = after_event(
                    kind, dip_j, tau, y, body_speed(y, p), gkind, piece, p, iso, c, w,
                    nref, k1, knew, nload, dirs, fjx, fjy, stats)
                if not ok:
                    stats[STATUS] = FRICTION_FAILED
                    break
            continue
        if value <= 0.0:
            # ---- an event inside (t, t + hh]: located on real Runge-Kutta steps ----
            cut_at, which, fjx1, fjy1, cj1 = locate_event(
                method, tau, y, k1, hh, value, value0, which, mode, pj, sgn, nref, e0, om0,
                piece, gkind, p, iso, ynew, knew, err, ytmp, kst, nload, dirs,
                max(1.0, abs(t) + hh), stats)
            if mode == SLIDE:
                vx, vy = isolator_velocity(ynew, iso, which)
                if math.sqrt(vx * vx + vy * vy) > STOPPED * e0[which]:
                    # the direction only turned: retry with a step short of the turn
                    stats[REJECTED] += 1
                    h = 0.5 * cut_at
                    continue
            stalls = 0
            speed0 = body_speed(y, p)
            t = t + cut_at
            for i in range(ns):
                y[i] = ynew[i]
            stats[ACCEPTED] += 1
            h = max(hh, 1e-6)
            if mode == SLIDE:
                kind = np.int64(ISOLATOR_STOPPED)
            elif which == -2:
                kind = np.int64(PIVOT_RELEASED)
                which = pj
            else:
                kind = np.int64(BODY_STOPPED_EVENT)
            mode, pj, sgn, fjx, fjy, cj, ok = after_event(
                kind, which, t - origin, y, speed0, gkind, piece, p, iso, c, w, nref, k1,
                knew, nload, dirs, fjx1, fjy1, stats)
            if not ok:
                stats[STATUS] = FRICTION_FAILED
                break
            continue
        # ---- accepted ----
        stalls = 0
        t = t_end if lands else t + hh
        for i in range(ns):
            y[i] = ynew[i]
            k1[i] = knew[i]
        fjx, fjy, cj = fjx1, fjy1, cj1
        if mode == SLIDE:
            refresh_directions(y, iso, p, nref)
        stats[ACCEPTED] += 1
        h = next_step(h, hh, errn, expo, grow_limit, lands)
    stats[NEXT_OUTPUT] = iout
    carry[C_T] = t
    carry[C_H] = h
    carry[C_MODE] = mode
    carry[C_PIVOT] = pj
    carry[C_SIGN] = sgn
    carry[C_FJX], carry[C_FJY], carry[C_CJ] = fjx, fjy, cj
    for i in range(ns):
        carry[C_Y + i] = y[i]
        carry[ck + i] = k1[i]
    for i in range(2 * n):
        carry[cd + i] = nref[i]
