"""Slow phases of the plan kernel: an implicit-explicit step with the friction implicit.

Where an isolator is so slow that the relaxation of its friction direction is stiff for
the step (h lambda_i > 1, :func:`slow_isolators`), an explicit pair is unstable. There
the step is ARS(2,2,2) (Ascher, Ruuth & Spiteri 1997), everything explicit but the BTU
friction, whose stages are the prox problem of :mod:`cabiso.integrate.friction3d` (so a
stage can hold the body or pivot it), with the IMEX Euler step as its embedded first-
order solution for the error estimate.

Part of the plan kernel described in :mod:`cabiso.integrate.kernel3d`.
"""

from __future__ import annotations

import math

import numpy as np

from .forces3d import (
    _jit,
    ground3,
    rhs,
)
from .friction3d import (
    FAILED,
    NONE,
    PIVOT_TWIST,
    holds,
)
from .layout3d import (
    E_FRICTION,
    EVENTS,
    FRICTIONLESS,
    I_Q0,
    I_QX,
    I_QY,
    I_RX,
    I_RY,
    NENERGY,
    OM,
    P_FR,
    P_GRAVITY,
    P_MASS,
    P_YAW,
    PIVOT,
    PIVOT_PHASES,
    SLIDE,
    STUCK,
    VX,
    VY,
)
from .modes3d import isolator_velocity, refresh_directions, settle_at_rest
from .release3d import release_twist

#: ARS(2,2,2) (Ascher, Ruuth & Spiteri 1997, Sec. 2.6): gamma = 1 - 1/sqrt(2) and
#: delta = 1 - 1/(2 gamma); implicit part L-stable and stiffly accurate.
IMEX_GAMMA = 1.0 - 1.0 / math.sqrt(2.0)
IMEX_DELTA = 1.0 - 1.0 / (2.0 * IMEX_GAMMA)
#: Step-size control of the IMEX pair (:func:`cabiso.integrate.kernel.next_step`) on its
#: squared error norm: the estimate (the IMEX Euler step) is of order 1, so the exponent
#: is -1/4, and the norm at or below which the step factor is >= 1 is 0.9^4.
IMEX_EXPO = -0.25
IMEX_GROW_LIMIT = 0.9 ** 4
#: Structure of an implicit friction stage's answer: the body held, pivoting, sliding.
HELD_STAGE, PIVOT_STAGE, SLIDE_STAGE, FAILED_STAGE = 0, 1, 2, -1


@_jit
def slow_isolators(y, h, nload, p, iso):
    """How many isolators are so slow for a step of size h that an explicit step would
    be unstable: h lambda_i > 1, lambda_i = f_r N_i (1/m + |rho_i|^2/J) / |v_i| (the rate
    at which friction turns v_i to its consistent direction; explicit Runge-Kutta
    pairs are stable up to h lambda of about 2.5-3.3), or at rest."""
    m, yaw, mu = p[P_MASS], p[P_YAW], p[P_FR]
    count = 0
    for i in range(iso.shape[0]):
        vx, vy = isolator_velocity(y, iso, i)
        sp = math.sqrt(vx * vx + vy * vy)
        rx, ry = iso[i, I_RX], iso[i, I_RY]
        rate = mu * max(nload[i], 0.0) * (1.0 / m + (rx * rx + ry * ry) / yaw)
        if h * rate >= sp:
            count += 1
    return count


@_jit
def friction_prox(vx, vy, om, hg, ax, ay, agz, p, iso, c, w):
    """The implicit friction stage V = V* - hg M^-1 dPhi(V), i.e. the minimiser of
    |V - V*|_M^2 / 2 + hg Phi(V) (friction3d, Eq. F3 with M/hg and D = M V*/hg), with
    the capacities of the normal loads of the absolute CM acceleration (ax, ay) and
    the vertical ground acceleration agz. Returns (structure, j, V_x, V_y, theta',
    Phi(V)): held (V = 0), pivoting about j, or sliding."""
    n = iso.shape[0]
    m, yaw, mu = p[P_MASS], p[P_YAW], p[P_FR]
    vert = p[P_GRAVITY] + agz
    for i in range(n):
        c[i] = mu * max(iso[i, I_Q0] * vert + iso[i, I_QX] * ax + iso[i, I_QY] * ay, 0.0)
    d0, d1, d2 = m * vx / hg, m * vy / hg, yaw * om / hg
    inside, ok = holds(d0, d1, d2, c, iso, n, w)
    if not ok:
        return FAILED_STAGE, NONE, 0.0, 0.0, 0.0, 0.0
    if inside:
        return HELD_STAGE, NONE, 0.0, 0.0, 0.0, 0.0
    w[0], w[1], w[2] = vx, vy, om
    kind, j, a, _ = release_twist(d0, d1, d2, c, m / hg, yaw / hg, iso, n, w)
    if kind == FAILED:
        return FAILED_STAGE, NONE, 0.0, 0.0, 0.0, 0.0
    wx, wy, wo = a * w[0], a * w[1], a * w[2]
    dissipation = 0.0
    for i in range(n):
        bx = wx - wo * iso[i, I_RY]
        by = wy + wo * iso[i, I_RX]
        dissipation += c[i] * math.sqrt(bx * bx + by * by)
    return (PIVOT_STAGE if kind == PIVOT_TWIST else SLIDE_STAGE), j, wx, wy, wo, dissipation


@_jit
def implicit_stage(ystage, vsx, vsy, vso, hg, kexp, tau, gkind, piece, p, iso, c, w):
    """Solve the implicit friction stage for the velocity of ``ystage`` (from the
    explicit predictor V* = (vsx, vsy, vso)), twice: the normal loads follow the
    stage's absolute acceleration, the explicit part ``kexp`` plus the friction's.
    Writes the velocity into ``ystage``; returns (structure, j, friction rates
    (x, y, theta) [m/s^2, rad/s^2], Phi)."""
    agx, agy, agz = ground3(tau, gkind, piece)
    fx = fy = 0.0
    kind, j, wx, wy, wo, diss = 0, NONE, 0.0, 0.0, 0.0, 0.0
    for _ in range(2):
        kind, j, wx, wy, wo, diss = friction_prox(vsx, vsy, vso, hg, agx + kexp[VX] + fx,
                                                  agy + kexp[VY] + fy, agz, p, iso, c, w)
        if kind == FAILED_STAGE:
            break
        fx, fy = (wx - vsx) / hg, (wy - vsy) / hg
    ystage[VX], ystage[VY], ystage[OM] = wx, wy, wo
    return kind, j, (wx - vsx) / hg, (wy - vsy) / hg, (wo - vso) / hg, diss


@_jit
def imex_step(tau, y, h, nref, piece, gkind, p, iso, ynew, err, ytmp, kst, nload, dirs,
              c, w):
    """One implicit-explicit step of size h for a slow body: ARS(2,2,2) with the BTU
    friction implicit (each implicit stage a prox problem, :func:`friction_prox`, so a
    stage may hold the body or pivot it) and everything else explicit (:func:`rhs` in
    FRICTIONLESS mode). The solution goes into ``ynew``, its difference from the IMEX
    Euler step (first order) into ``err``. Returns (structure of the last stage, its j,
    ok)."""
    ns = y.shape[0]
    es = ns - NENERGY
    g, dl = IMEX_GAMMA, IMEX_DELTA
    ke1, ke2, yeul = kst[0], kst[1], kst[2]
    dummy = nref
    rhs(np.int64(FRICTIONLESS), NONE, 0.0, tau, y, dummy, piece, gkind, p, iso, ke1, nload,
        dirs)
    # stage 2: Y2 = y + h g (K_E1 + K_I2)
    for i in range(ns):
        ytmp[i] = y[i] + h * g * ke1[i]
    k2, j2, i2x, i2y, i2o, d2 = implicit_stage(ytmp, ytmp[VX], ytmp[VY], ytmp[OM], h * g, ke1,
                                               tau + g * h, gkind, piece, p, iso, c, w)
    if k2 == FAILED_STAGE:
        return FAILED_STAGE, NONE, False
    rhs(np.int64(FRICTIONLESS), NONE, 0.0, tau + g * h, ytmp, dummy, piece, gkind, p, iso,
        ke2, nload, dirs)
    # stage 3 (the solution): y + h (dl K_E1 + (1 - dl) K_E2) + h ((1 - g) K_I2 + g K_I3)
    for i in range(ns):
        ynew[i] = y[i] + h * (dl * ke1[i] + (1.0 - dl) * ke2[i])
    ynew[VX] += h * (1.0 - g) * i2x
    ynew[VY] += h * (1.0 - g) * i2y
    ynew[OM] += h * (1.0 - g) * i2o
    k3, j3, _, _, _, d3 = implicit_stage(ynew, ynew[VX], ynew[VY], ynew[OM], h * g, ke2,
                                         tau + h, gkind, piece, p, iso, c, w)
    if k3 == FAILED_STAGE:
        return FAILED_STAGE, NONE, False
    ynew[es + E_FRICTION] = y[es + E_FRICTION] + h * ((1.0 - g) * d2 + g * d3)
    # IMEX Euler: y + h K_E1 + h K_I(Y_E)
    for i in range(ns):
        yeul[i] = y[i] + h * ke1[i]
    ke, _, _, _, _, _ = implicit_stage(yeul, yeul[VX], yeul[VY], yeul[OM], h, ke1, tau + h,
                                       gkind, piece, p, iso, c, w)
    if ke == FAILED_STAGE:
        return FAILED_STAGE, NONE, False
    for i in range(es):
        err[i] = ynew[i] - yeul[i]
    return k3, j3, True


@_jit
def after_imex(kind, j3, tau, y, k1, gkind, piece, p, iso, c, w, nref, nload, dirs,
               stats):
    """The mode after an accepted implicit-explicit step whose last friction stage held
    the body, pivoted it about j3, or let it slide; f(t, y) into k1. Returns (mode,
    pivot j, sign, f_jx, f_jy, c_j, ok)."""
    mode, pj, sgn = SLIDE, NONE, 0.0
    if kind == HELD_STAGE:
        # the friction stopped the body within the step: stuck, or off again
        y[VX] = y[VY] = y[OM] = 0.0
        stats[EVENTS] += 1
        mode, pj, sgn, ok = settle_at_rest(tau, y, gkind, piece, p, iso, c, w, nref, k1,
                                           stats)
        if not ok or mode == STUCK:
            return STUCK, NONE, 0.0, 0.0, 0.0, 0.0, ok
    elif kind == PIVOT_STAGE:
        mode, pj, sgn = PIVOT, j3, 1.0 if y[OM] > 0.0 else -1.0
        stats[PIVOT_PHASES] += 1
    else:
        refresh_directions(y, iso, p, nref)
    _, fjx, fjy, cj = rhs(mode, pj, sgn, tau, y, nref, piece, gkind, p, iso, k1, nload, dirs)
    return mode, pj, sgn, fjx, fjy, cj, True
