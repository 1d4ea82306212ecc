"""The plan kernel's modes and their changes: what a body at rest does (stuck, or off
with the release twist), what happens when a velocity reaches zero (an isolator stops:
pivot or departure; the body stops: stuck or off again; a pivot lets go), the stuck
interval's release by bisection, and the events of a step and their location.

Part of the plan kernel described in :mod:`cabiso.integrate.kernel3d`.
"""

from __future__ import annotations

import math

import numpy as np

from .forces3d import (
    ZERO_SPEED,
    _inline,
    _jit,
    ground3,
    rhs,
    spring_wrench,
)
from .friction3d import (
    FAILED,
    NONE,
    PIVOT_TWIST,
    holds,
)
from .kernel import hermite_min, hermite_root, illinois_step
from .layout3d import (
    EVENT_STEPS,
    EVENTS,
    FREE,
    I_Q0,
    I_QX,
    I_QY,
    I_RX,
    I_RY,
    OM,
    P_FR,
    P_GRAVITY,
    P_LENGTH,
    P_MASS,
    P_YAW,
    PIVOT,
    PIVOT_PHASES,
    SLIDE,
    STICK_PHASES,
    STUCK,
    VX,
    VY,
)
from .release3d import departure_direction, release_twist
from .rk3d import rk_step

#: At a located zero of v_i . n_i, |v_i| below this fraction of its value at the step's
#: start means the isolator stopped; above, the direction only turned (step retried).
STOPPED = 1e-3
#: After an isolator stops, a body speed (in the metric of M) below this fraction of
#: the step's start means the body stopped.
BODY_STOPPED = 1e-6
#: What reached zero at an event (:func:`after_event`).
ISOLATOR_STOPPED, BODY_STOPPED_EVENT, PIVOT_RELEASED = 0, 1, 2


@_jit
def capacities_at_rest(agx, agy, agz, p, iso, c):
    """c_i = f_r max(N_i, 0) [N] with the body at rest (its acceleration a_g)."""
    vert = p[P_GRAVITY] + agz
    for i in range(iso.shape[0]):
        c[i] = p[P_FR] * max(iso[i, I_Q0] * vert + iso[i, I_QX] * agx
                             + iso[i, I_QY] * agy, 0.0)


@_jit
def held_at(tau, gkind, piece, sx, sy, ms, p, iso, c, w):
    """Whether the BTUs hold the body at rest at time tau into the piece against the
    springs' wrench (sx, sy, ms); second value False if the gauge failed."""
    agx, agy, agz = ground3(tau, gkind, piece)
    capacities_at_rest(agx, agy, agz, p, iso, c)
    m = p[P_MASS]
    return holds(sx - m * agx, sy - m * agy, ms, c, iso, iso.shape[0], w)


@_jit
def decide_at_rest(tau, y, gkind, piece, p, iso, c, w, nref, check):
    """Mode of a body at rest (u' = 0) at time tau into the piece: (mode, pivot j,
    sign, ok). STUCK if the demand is held (tested when ``check``; else known not to
    be: right after a located release); else the release twist (Eq. F3): PIVOT
    about j, or SLIDE with each isolator's reference direction (into ``nref``) that
    of the twist's velocity at it. The capacities follow the body's acceleration (the
    normal loads depend on it): the twist is solved twice, the second time with N_i of
    the first twist's acceleration."""
    n = iso.shape[0]
    m, yaw = p[P_MASS], p[P_YAW]
    agx, agy, agz = ground3(tau, gkind, piece)
    sx, sy, ms = spring_wrench(y, iso, p)
    capacities_at_rest(agx, agy, agz, p, iso, c)
    d0, d1, d2 = sx - m * agx, sy - m * agy, ms
    if check:
        inside, ok = holds(d0, d1, d2, c, iso, n, w)
        if not ok:
            return STUCK, NONE, 0.0, False
        if inside:
            return STUCK, NONE, 0.0, True
    kind, j, a, _ = release_twist(d0, d1, d2, c, m, yaw, iso, n, w)
    if kind == FAILED:
        return STUCK, NONE, 0.0, False
    capacities_at_rest(agx + a * w[0], agy + a * w[1], agz, p, iso, c)
    kind, j, a, _ = release_twist(d0, d1, d2, c, m, yaw, iso, n, w)
    if kind == FAILED:
        return STUCK, NONE, 0.0, False
    if kind == PIVOT_TWIST:
        return PIVOT, j, 1.0 if w[2] > 0.0 else -1.0, True
    for i in range(n):
        bx = w[0] - w[2] * iso[i, I_RY]
        by = w[1] + w[2] * iso[i, I_RX]
        s = math.sqrt(bx * bx + by * by)
        nref[2 * i], nref[2 * i + 1] = bx / s, by / s
    return SLIDE, NONE, 0.0, True


@_inline
def isolator_velocity(y, iso, i):
    """Velocity (v_x, v_y) [m/s] of isolator i's point of the body (Eq. K2)."""
    om = y[OM]
    return y[VX] - om * iso[i, I_RY], y[VY] + om * iso[i, I_RX]


@_jit
def stop_isolator(y, iso, p, j):
    """Set isolator j's velocity to zero by the impulse at j that does it
    (V -= M^-1 B_j^T P^-1 B_j V, P = B_j M^-1 B_j^T)."""
    m, yaw = p[P_MASS], p[P_YAW]
    rx, ry = iso[j, I_RX], iso[j, I_RY]
    vx, vy = isolator_velocity(y, iso, j)
    # P = I/m + r r^T / J, r = (-ry, rx)
    p00 = 1.0 / m + ry * ry / yaw
    p01 = -ry * rx / yaw
    p11 = 1.0 / m + rx * rx / yaw
    det = p00 * p11 - p01 * p01
    lx = (p11 * vx - p01 * vy) / det
    ly = (p00 * vy - p01 * vx) / det
    y[VX] -= lx / m
    y[VY] -= ly / m
    y[OM] -= (rx * ly - ry * lx) / yaw


@_inline
def body_speed(y, p):
    """|V| in the metric of M: sqrt(m |u'|^2 + J theta'^2) [sqrt(J)]."""
    return math.sqrt(p[P_MASS] * (y[VX] * y[VX] + y[VY] * y[VY])
                     + p[P_YAW] * y[OM] * y[OM])


@_jit
def refresh_directions(y, iso, p, nref):
    """Each isolator's reference direction, that of its velocity where it moves (faster
    than :data:`ZERO_SPEED` of the body's speed)."""
    tiny = ZERO_SPEED * (abs(y[VX]) + abs(y[VY]) + abs(y[OM]) * p[P_LENGTH])
    for i in range(iso.shape[0]):
        vx, vy = isolator_velocity(y, iso, i)
        s = math.sqrt(vx * vx + vy * vy)
        if s > tiny:
            nref[2 * i], nref[2 * i + 1] = vx / s, vy / s


@_jit
def settle_at_rest(tau, y, gkind, piece, p, iso, c, w, nref, k1, stats):
    """:func:`decide_at_rest` (the demand tested) for a body that has just stopped,
    counting the stick or pivot phase it starts; f = 0 into k1 if it sticks. Returns
    (mode, pivot j, sign, ok)."""
    mode, pj, sgn, ok = decide_at_rest(tau, y, gkind, piece, p, iso, c, w, nref,
                                       np.int64(1))
    if ok and mode == STUCK:
        stats[STICK_PHASES] += 1
        for i in range(k1.shape[0]):
            k1[i] = 0.0
    elif ok and mode == PIVOT:
        stats[PIVOT_PHASES] += 1
    return mode, pj, sgn, ok


@_jit
def after_event(kind, j, tau, y, speed0, gkind, piece, p, iso, c, w, nref, k1,
                knew, nload, dirs, fjx, fjy, stats):
    """The mode after a velocity reached zero at (tau, y), and f there into ``k1``.

    ``kind``: ISOLATOR_STOPPED (isolator j, while sliding; ``speed0`` the body's speed
    at the step's start), BODY_STOPPED (theta' = 0 while pivoting), or PIVOT_RELEASED
    (the pivot j's reaction (fjx, fjy) reached its capacity). Sets the velocity to zero
    exactly where it stopped. Returns (mode, pivot j, sign, f_jx, f_jy, c_j, ok)."""
    m = p[P_MASS]
    stats[EVENTS] += 1
    if kind == PIVOT_RELEASED:
        # isolator j starts sliding, against its reaction
        fn = math.sqrt(fjx * fjx + fjy * fjy)
        refresh_directions(y, iso, p, nref)
        stop_isolator(y, iso, p, j)
        if fn > 0.0:
            nref[2 * j], nref[2 * j + 1] = -fjx / fn, -fjy / fn
        _, a, b, cap = rhs(np.int64(SLIDE), j, 0.0, tau, y, nref, piece, gkind, p, iso, k1, nload,
                           dirs)
        return SLIDE, NONE, 0.0, a, b, cap, True
    at_rest = True
    if kind == ISOLATOR_STOPPED:
        stop_isolator(y, iso, p, j)
        at_rest = body_speed(y, p) <= BODY_STOPPED * speed0
    if at_rest:
        y[VX] = y[VY] = y[OM] = 0.0
        mode, pj, sgn, ok = settle_at_rest(tau, y, gkind, piece, p, iso, c, w, nref, k1,
                                           stats)
        if not ok or mode == STUCK:
            return STUCK, NONE, 0.0, 0.0, 0.0, 0.0, ok
        _, a, b, cap = rhs(mode, pj, sgn, tau, y, nref, piece, gkind, p, iso, k1, nload,
                           dirs)
        return mode, pj, sgn, a, b, cap, True
    # isolator j stopped while the body turns about it: pivot, or it leaves zero
    sg = 1.0 if y[OM] > 0.0 else -1.0
    _, a, b, cap = rhs(np.int64(PIVOT), j, sg, tau, y, nref, piece, gkind, p, iso, k1, nload, dirs)
    if a * a + b * b <= cap * cap:
        stats[PIVOT_PHASES] += 1
        return PIVOT, j, sg, a, b, cap, True
    refresh_directions(y, iso, p, nref)
    rhs(np.int64(FREE), j, 0.0, tau, y, nref, piece, gkind, p, iso, knew, nload, dirs)
    bx = knew[VX] - knew[OM] * iso[j, I_RY]
    by = knew[VY] + knew[OM] * iso[j, I_RX]
    nx, ny = departure_direction(bx, by, p[P_FR] * max(nload[j], 0.0), m, p[P_YAW],
                                 iso[j, I_RX], iso[j, I_RY])
    if nx != 0.0 or ny != 0.0:
        nref[2 * j], nref[2 * j + 1] = nx, ny
    _, a, b, cap = rhs(np.int64(SLIDE), NONE, 0.0, tau, y, nref, piece, gkind, p, iso, k1,
                       nload, dirs)
    return SLIDE, NONE, 0.0, a, b, cap, True


@_jit
def event_value(mode, y, k, nref, e0, iso, sgn, om0, fjx, fjy, cj):
    """The smallest normalised event function at (y, f = k): SLIDE, min_i v_i . n_i
    over the isolators moving at the step's start (e0_i > 0), divided by e0_i; PIVOT,
    the smaller of sgn theta' / |theta'_0| and 1 - |f_j|^2 / c_j^2. Returns (value,
    which): the isolator, or -1 for theta' and -2 for the pivot's release."""
    if mode == PIVOT:
        eo = sgn * y[OM] / om0
        er = 1.0 - (fjx * fjx + fjy * fjy) / (cj * cj) if cj > 0.0 else -1.0
        if er < eo:
            return er, -2
        return eo, NONE
    best, which = math.inf, NONE
    for i in range(iso.shape[0]):
        if e0[i] <= 0.0:
            continue
        vx, vy = isolator_velocity(y, iso, i)
        e = (vx * nref[2 * i] + vy * nref[2 * i + 1]) / e0[i]
        if e < best:
            best, which = e, i
    return best, which


@_jit
def stuck_interval(t, t_end, origin, y, k1, gkind, piece, p, iso, c, w, nref, nload,
                   dirs, stats):
    """Stuck over (t, t_end] within one smooth piece of the input: the time it is
    released at (bisection on the held predicate, to the last bit) or t_end. Returns
    (t, mode, pivot j, sign, f_jx, f_jy, c_j, ok); f(t, y) of the new mode into k1."""
    sx, sy, ms = spring_wrench(y, iso, p)
    held, ok = held_at(t_end - origin, gkind, piece, sx, sy, ms, p, iso, c, w)
    if not ok or held:
        return t_end, STUCK, NONE, 0.0, 0.0, 0.0, 0.0, ok
    lo, hi = t, t_end
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        held, ok = held_at(mid - origin, gkind, piece, sx, sy, ms, p, iso, c, w)
        if held:
            lo = mid
        else:
            hi = mid
    mode, pj, sgn, ok = decide_at_rest(hi - origin, y, gkind, piece, p, iso, c, w,
                                       nref, np.int64(0))
    if not ok or mode == STUCK:
        # not released after all (the bit after the last held one): go on from there
        return hi, STUCK, NONE, 0.0, 0.0, 0.0, 0.0, ok
    if mode == PIVOT:
        stats[PIVOT_PHASES] += 1
    _, fjx, fjy, cj = rhs(mode, pj, sgn, hi - origin, y, nref, piece, gkind, p, iso, k1,
                          nload, dirs)
    return hi, mode, pj, sgn, fjx, fjy, cj, True


@_jit
def slide_events(y, ynew, k1, knew, h, nref, e0, iso, p, refl):
    """The events of a sliding step of size h from y to ynew: each isolator's v_i . n_i
    at the start into e0 (0 for one at rest, which must leave forwards), and whether
    some dips below zero inside the step (cubic Hermite check) or a direction turned
    back within it. Returns (value, which, dip, dip_j) with the smallest normalised
    event value at the end (:func:`event_value`)."""
    tiny = ZERO_SPEED * (abs(y[VX]) + abs(y[VY]) + abs(y[OM]) * p[P_LENGTH])
    dip, dip_j = False, NONE
    for i in range(iso.shape[0]):
        rx, ry = iso[i, I_RX], iso[i, I_RY]
        nx, ny = nref[2 * i], nref[2 * i + 1]
        vx, vy = y[VX] - y[OM] * ry, y[VY] + y[OM] * rx
        e = vx * nx + vy * ny
        e1 = (ynew[VX] - ynew[OM] * ry) * nx + (ynew[VY] + ynew[OM] * rx) * ny
        if math.sqrt(vx * vx + vy * vy) <= tiny:
            e0[i] = 0.0
            if e1 < 0.0:
                dip, dip_j = True, i
            continue
        e0[i] = e
        de = (k1[VX] - k1[OM] * ry) * nx + (k1[VY] + k1[OM] * rx) * ny
        de1 = (knew[VX] - knew[OM] * ry) * nx + (knew[VY] + knew[OM] * rx) * ny
        if e1 > 0.0 and de < 0.0 and de1 > 0.0 and hermite_min(e, de, e1, de1, h) < 0.0:
            dip, dip_j = True, i
    if dip:
        return math.inf, NONE, True, dip_j
    value, which = event_value(np.int64(SLIDE), ynew, knew, nref, e0, iso, 0.0, 1.0, 0.0,
                               0.0, 0.0)
    if value > 0.0 and refl:
        return value, which, True, NONE  # a direction turned back within the step
    return value, which, False, NONE


@_jit
def locate_event(method, tau, y, k1, hh, value, value0, which, mode, pj, sgn, nref, e0,
                 om0, piece, gkind, p, iso, ynew, knew, err, ytmp, kst, nload, dirs,
                 t_scale, stats):
    """The first zero in (0, hh] of the event function (:func:`event_value`, value0 at
    0, ``value`` <= 0 at hh) by the Illinois method on real Runge-Kutta steps from
    (tau, y), the 1-D kernel's way. Leaves the state at the zero (or just past it) in
    ynew and f there in knew; returns (step, which event, f_jx, f_jy, c_j)."""
    fjx1 = fjy1 = cj1 = 0.0
    if value == 0.0:
        return hh, which, fjx1, fjy1, cj1
    lo, flo = 0.0, value0
    hi, fhi = hh, value
    if mode == SLIDE:
        rx, ry = iso[which, I_RX], iso[which, I_RY]
        nx, ny = nref[2 * which], nref[2 * which + 1]
        e = e0[which]
        de = ((k1[VX] - k1[OM] * ry) * nx + (k1[VY] + k1[OM] * rx) * ny) / e
        de1 = ((knew[VX] - knew[OM] * ry) * nx + (knew[VY] + knew[OM] * rx) * ny) / e
        cut = hermite_root(1.0, de, value, de1, hh)
    elif which == -1:
        cut = hermite_root(1.0, sgn * k1[OM] / om0, value, sgn * knew[OM] / om0, hh)
    else:
        cut = hh * flo / (flo - value)
    side = 0
    cut_at = hh
    nit = 0
    while True:
        _, fjx1, fjy1, cj1 = rk_step(method, tau, y, k1, cut, mode, pj, sgn, nref, piece,
                                     gkind, p, iso, ynew, knew, err, ytmp, kst, nload, dirs)
        stats[EVENT_STEPS] += 1
        fv, wv = event_value(mode, ynew, knew, nref, e0, iso, sgn, om0, fjx1, fjy1, cj1)
        cut_at = cut
        if fv <= 0.0:
            which = wv
        if abs(fv) <= 1e-14:
            break
        lo, flo, hi, fhi, side, following = illinois_step(cut, fv, lo, flo, hi, fhi, side)
        nit += 1
        if hi - lo <= 4e-16 * t_scale or nit >= 60:
            if fv > 0.0 and cut != hi:  # end on the far side of the zero
                cut = hi
                continue
            break
        cut = following
    return cut_at, which, fjx1, fjy1, cj1
