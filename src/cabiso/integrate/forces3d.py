"""The right-hand side of the plan kernel: the ground input, the isolators' forces and
the body's accelerations in each moving mode (Eq. M1-M2 of :mod:`cabiso.models.cabinet3d`,
the normal-load loop solved exactly), and one Runge-Kutta step of it.

Part of the plan kernel described in :mod:`cabiso.integrate.kernel3d`.
"""

from __future__ import annotations

import math

from numba import njit
from numba.extending import register_jitable

from ..models.bidirectional import bidirectional_bouc_wen_rate
from ..models.isolator import bouc_wen_slope
from .kernel import (
    sample_interval,
)
from .layout3d import (
    E_FRICTION,
    E_HYSTERETIC,
    E_INPUT,
    E_VISCOUS,
    FREE,
    FRICTIONLESS,
    G_AX,
    G_AY,
    G_AZ,
    G_OMEGA,
    G_PX,
    G_PY,
    G_PZ,
    G_START,
    G_STEP,
    HARMONIC,
    I_COS,
    I_KE1,
    I_KE2,
    I_KNL1,
    I_KNL2,
    I_KW1,
    I_KW2,
    I_Q0,
    I_QX,
    I_QY,
    I_RX,
    I_RY,
    I_SIN,
    I_SV1,
    I_SV2,
    L_BREAK,
    L_OMEGA,
    L_ORIGIN,
    L_X0,
    L_X1,
    L_Y0,
    L_Y1,
    L_Z0,
    L_Z1,
    OM,
    P_BW_A,
    P_BW_BETA,
    P_BW_GAMMA,
    P_BW_N,
    P_FR,
    P_GRAVITY,
    P_LENGTH,
    P_MASS,
    P_RADIAL,
    P_YAW,
    PIVOT,
    TH,
    UX,
    UY,
    VX,
    VY,
    Z0,
)
from .numba_pipeline import KernelCompiler

#: The models' plain-Python laws (the plan law over the one-axis one), compiled inline
#: wherever the kernel calls them; registered here so that the models import no numba.
register_jitable(inline="always")(bouc_wen_slope)
register_jitable(inline="always")(bidirectional_bouc_wen_rate)

_FAST = {"contract", "reassoc", "nsz", "arcp"}
#: Decorators of the plan kernel's functions (here and in modes3d, slow3d, kernel3d). All
#: but the entry point (which allocates its work arrays) are compiled without numba's
#: reference counting (``_nrt=False``): they only read and write arrays they are given,
#: and the counting would cost every array passed to an inlined helper two atomic
#: operations, a third of a step's time. All go through numba's pipeline less the passes
#: the kernel has nothing for (:mod:`cabiso.integrate.numba_pipeline`; cold 18.5 -> 16.5 s).
_jit = njit(cache=True, nogil=True, fastmath=_FAST, _nrt=False,
           pipeline_class=KernelCompiler)
_entry = njit(cache=True, nogil=True, fastmath=_FAST, pipeline_class=KernelCompiler)
_inline = njit(cache=True, nogil=True, fastmath=_FAST, inline="always", _nrt=False)


#: An isolator's speed below this fraction of the body's counts as zero (its friction
#: direction is then its reference direction).
ZERO_SPEED = 1e-13


@_jit
def ground_piece(t, gkind, gpar, gacc, piece):
    """Fill ``piece`` (layout3d L_* slots) with the smooth piece of the ground input that
    starts at t: the sample interval [t_k, t_k+1) containing t (zero outside the record),
    or the harmonic's amplitudes, phases and omega (smooth everywhere)."""
    if gkind == HARMONIC:
        piece[L_X0], piece[L_X1] = gpar[G_AX], gpar[G_PX]
        piece[L_Y0], piece[L_Y1] = gpar[G_AY], gpar[G_PY]
        piece[L_Z0], piece[L_Z1] = gpar[G_AZ], gpar[G_PZ]
        piece[L_OMEGA], piece[L_ORIGIN], piece[L_BREAK] = gpar[G_OMEGA], 0.0, math.inf
        return
    t0, dt = gpar[G_START], gpar[G_STEP]
    npts = gacc.shape[0]
    k = sample_interval(t, t0, dt, npts)
    for slot in range(6):
        piece[slot] = 0.0
    piece[L_OMEGA] = 0.0
    if k < 0:
        piece[L_ORIGIN], piece[L_BREAK] = 0.0, t0
        return
    if k >= npts - 1:
        piece[L_ORIGIN], piece[L_BREAK] = 0.0, math.inf
        return
    for col in range(3):
        piece[2 * col] = gacc[k, col]
        piece[2 * col + 1] = (gacc[k + 1, col] - gacc[k, col]) / dt
    piece[L_ORIGIN], piece[L_BREAK] = t0 + k * dt, t0 + (k + 1) * dt


@_jit
def ground3(tau, gkind, piece):
    """(a_gx, a_gy, a_gz) [m/s^2] at time tau into the piece."""
    if gkind == HARMONIC:
        om = piece[L_OMEGA]
        return (piece[L_X0] * math.sin(om * tau + piece[L_X1]),
                piece[L_Y0] * math.sin(om * tau + piece[L_Y1]),
                piece[L_Z0] * math.sin(om * tau + piece[L_Z1]))
    return (piece[L_X0] + piece[L_X1] * tau, piece[L_Y0] + piece[L_Y1] * tau,
            piece[L_Z0] + piece[L_Z1] * tau)


@_jit
def isolator_force(i, y, iso, p, vx, vy, branch):
    """Isolator i's restoring force (F_x, F_y) [N] in cabinet axes (the force on the body
    is its opposite), its dz/dt in local axes, and its viscous and hysteretic power [W],
    for its velocity (vx, vy) [m/s] (Eq. K1, models.bidirectional)."""
    rx, ry = iso[i, I_RX], iso[i, I_RY]
    th = y[TH]
    dx = y[UX] - th * ry
    dy = y[UY] + th * rx
    c, s = iso[i, I_COS], iso[i, I_SIN]
    d1 = c * dx + s * dy
    d2 = c * dy - s * dx
    v1 = c * vx + s * vy
    v2 = c * vy - s * vx
    z1, z2 = y[Z0 + 2 * i], y[Z0 + 2 * i + 1]
    kn1 = iso[i, I_KNL1]
    if p[P_RADIAL] != 0.0:
        r2 = d1 * d1 + d2 * d2
        f1 = d1 * (iso[i, I_KE1] + kn1 * r2)
        f2 = d2 * (iso[i, I_KE2] + kn1 * r2)
    else:
        f1 = d1 * (iso[i, I_KE1] + kn1 * d1 * d1)
        f2 = d2 * (iso[i, I_KE2] + iso[i, I_KNL2] * d2 * d2)
    sv1, sv2, kw1, kw2 = iso[i, I_SV1], iso[i, I_SV2], iso[i, I_KW1], iso[i, I_KW2]
    f1 += sv1 * v1 + kw1 * z1
    f2 += sv2 * v2 + kw2 * z2
    dz1, dz2 = bidirectional_bouc_wen_rate(z1, z2, v1, v2, p[P_BW_A], p[P_BW_BETA],
                                           p[P_BW_GAMMA], p[P_BW_N], branch)
    return (c * f1 - s * f2, s * f1 + c * f2, dz1, dz2, sv1 * v1 * v1 + sv2 * v2 * v2,
            kw1 * z1 * v1 + kw2 * z2 * v2)


@_jit
def spring_wrench(y, iso, p):
    """The isolators' force and moment on the body at rest (u' = 0): (S_x, S_y) [N] and
    M_s [N m] about the CM."""
    sx = sy = ms = 0.0
    for i in range(iso.shape[0]):
        fx, fy, _, _, _, _ = isolator_force(i, y, iso, p, 0.0, 0.0, 1.0)
        sx -= fx
        sy -= fy
        ms -= iso[i, I_RX] * fy - iso[i, I_RY] * fx
    return sx, sy, ms


@_jit
def sliding_acceleration(sx, sy, vert, m, mu, iso, nload, dirs, drop_lifted):
    """The CM's absolute acceleration (a_x, a_y) of the sliding frictions' loop, m a = S -
    mu sum_i N_i u_i with N_i = N0_i + qx_i a_x + qy_i a_y (a 2 x 2 system, exact), and the
    frictions' moment [N m] and power [W]; N_i into ``nload``. With ``drop_lifted``, the
    isolators whose ``nload`` is negative on entry (uplift: no friction, no tension) are
    left out. Returns (a_x, a_y, moment, power, uplift: some N_i < 0)."""
    n = iso.shape[0]
    a11, a12, a21, a22, bx, by = m, 0.0, 0.0, m, sx, sy
    for i in range(n):
        if drop_lifted and nload[i] < 0.0:
            continue
        ux, uy = dirs[3 * i], dirs[3 * i + 1]
        qx, qy = mu * iso[i, I_QX], mu * iso[i, I_QY]
        a11 += qx * ux
        a12 += qy * ux
        a21 += qx * uy
        a22 += qy * uy
        f0 = mu * iso[i, I_Q0] * vert
        bx -= f0 * ux
        by -= f0 * uy
    det = a11 * a22 - a12 * a21
    ax = (a22 * bx - a12 * by) / det
    ay = (a11 * by - a21 * bx) / det
    mf = pf = 0.0
    uplift = False
    for i in range(n):
        lifted = drop_lifted and nload[i] < 0.0
        nload[i] = iso[i, I_Q0] * vert + iso[i, I_QX] * ax + iso[i, I_QY] * ay
        if nload[i] < 0.0:
            uplift = True
        if lifted or nload[i] < 0.0:
            continue
        f = mu * nload[i]
        mf -= f * (iso[i, I_RX] * dirs[3 * i + 1] - iso[i, I_RY] * dirs[3 * i])
        pf += f * dirs[3 * i + 2]
    return ax, ay, mf, pf, uplift


@_jit
def rhs(mode, pj, sgn, tau, y, nref, piece, gkind, p, iso, k, nload, dirs):
    """f(t, y) into ``k`` in a moving mode (SLIDE, PIVOT about pj with rotation sign
    ``sgn``, or FREE: sliding without pj's friction); N_i into ``nload``, each isolator's
    friction direction and u_i . v_i into ``dirs`` (3 n).

    Returns (reflected, f_jx, f_jy, c_j): whether a friction direction was continued
    past zero (reflection), and in PIVOT the reaction at pj [N] and its capacity [N].
    """
    n = iso.shape[0]
    m, yaw, mu = p[P_MASS], p[P_YAW], p[P_FR]
    agx, agy, agz = ground3(tau, gkind, piece)
    vbx, vby, om = y[VX], y[VY], y[OM]
    tiny = ZERO_SPEED * (abs(vbx) + abs(vby) + abs(om) * p[P_LENGTH])
    rjx = rjy = 0.0
    if mode == PIVOT:
        rjx, rjy = iso[pj, I_RX], iso[pj, I_RY]
    vert = p[P_GRAVITY] + agz
    sx = sy = ms = pv = ph = 0.0
    reflected = False
    for i in range(n):
        rx, ry = iso[i, I_RX], iso[i, I_RY]
        vx = vbx - om * ry
        vy = vby + om * rx
        branch = 1.0
        if mode == PIVOT:
            if i == pj:
                ux = uy = 0.0
            else:
                ex, ey = rjy - ry, rx - rjx
                el = sgn / math.sqrt(ex * ex + ey * ey)
                ux, uy = ex * el, ey * el
                if vx * ux + vy * uy < 0.0:
                    branch = -1.0
        else:
            sp = math.sqrt(vx * vx + vy * vy)
            if sp > tiny:
                inv = 1.0 / sp
                ux, uy = vx * inv, vy * inv
                if ux * nref[2 * i] + uy * nref[2 * i + 1] < 0.0:
                    ux, uy = -ux, -uy
                    branch = -1.0
                    reflected = True
            else:
                ux, uy = nref[2 * i], nref[2 * i + 1]
            if (mode == FREE and i == pj) or mode == FRICTIONLESS:
                ux = uy = 0.0
        dirs[3 * i], dirs[3 * i + 1], dirs[3 * i + 2] = ux, uy, ux * vx + uy * vy
        fx, fy, dz1, dz2, pvi, phi = isolator_force(i, y, iso, p, vx, vy, branch)
        k[Z0 + 2 * i] = dz1
        k[Z0 + 2 * i + 1] = dz2
        sx -= fx
        sy -= fy
        ms -= rx * fy - ry * fx
        pv += pvi
        ph += phi
    fjx = fjy = cj = 0.0
    if mode == PIVOT:
        # q_j theta'' = R_j . (wrench), a = a_g + theta'' R_jF, N_i linear in theta''
        rfx, rfy = rjy, -rjx
        qj = m * (rjx * rjx + rjy * rjy) + yaw
        ax = ay = 0.0
        for sweep in range(2):
            r0 = rfx * (sx - m * agx) + rfy * (sy - m * agy) + ms
            r1 = 0.0
            for i in range(n):
                if i == pj or (sweep == 1 and nload[i] < 0.0):
                    continue
                ux, uy = dirs[3 * i], dirs[3 * i + 1]
                kap = rfx * ux + rfy * uy + iso[i, I_RX] * uy - iso[i, I_RY] * ux
                n0 = iso[i, I_Q0] * vert + iso[i, I_QX] * agx + iso[i, I_QY] * agy
                r0 -= mu * n0 * kap
                r1 -= mu * (iso[i, I_QX] * rfx + iso[i, I_QY] * rfy) * kap
            thdd = r0 / (qj - r1)
            ax, ay = agx + thdd * rfx, agy + thdd * rfy
            uplift = False
            for i in range(n):
                nload[i] = iso[i, I_Q0] * vert + iso[i, I_QX] * ax + iso[i, I_QY] * ay
                if i != pj and nload[i] < 0.0:
                    uplift = True
            if not uplift:
                break
        fsx, fsy, mf, pf = sx, sy, 0.0, 0.0
        for i in range(n):
            if i == pj or nload[i] < 0.0:
                continue
            f = mu * nload[i]
            ux, uy = dirs[3 * i], dirs[3 * i + 1]
            fsx -= f * ux
            fsy -= f * uy
            mf -= f * (iso[i, I_RX] * uy - iso[i, I_RY] * ux)
            pf += f * dirs[3 * i + 2]
        fjx, fjy = m * ax - fsx, m * ay - fsy
        cj = mu * max(nload[pj], 0.0)
        k[VX], k[VY], k[OM] = thdd * rfx, thdd * rfy, thdd
    else:
        # m a = S + sum_i f_i with f_i = -mu N_i u_i, N_i = N0_i + qx_i a_x + qy_i a_y
        ax, ay, mf, pf, uplift = sliding_acceleration(sx, sy, vert, m, mu, iso, nload, dirs,
                                                      False)
        if uplift and mu > 0.0:
            ax, ay, mf, pf, _ = sliding_acceleration(sx, sy, vert, m, mu, iso, nload, dirs,
                                                     True)
        k[VX], k[VY], k[OM] = ax - agx, ay - agy, (ms + mf) / yaw
    k[UX], k[UY], k[TH] = vbx, vby, om
    es = Z0 + 2 * n
    k[es + E_INPUT] = -m * (agx * vbx + agy * vby)
    k[es + E_VISCOUS] = pv
    k[es + E_FRICTION] = pf
    k[es + E_HYSTERETIC] = ph
    return reflected, fjx, fjy, cj
