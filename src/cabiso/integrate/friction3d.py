"""Coulomb friction of a rigid body on point supports in plan: what holds it at rest and
how it starts to move (compiled, used by :mod:`cabiso.integrate.kernel3d`).

A body twist W = (w_x, w_y, w_theta) (a velocity or an acceleration of the body) moves
isolator i at B_i W = (w_x - w_theta rho_iy, w_y + w_theta rho_ix) (models.cabinet3d,
Eq. K2). With capacities c_i = f_r N_i [N], the friction dissipation is

    Phi(W) = sum_i c_i |B_i W|                                                    (F1)

and the wrenches (force x, y [N]; moment [N m]) the BTUs can resist at rest are the
capacity set C = {sum_i B_i^T f_i : |f_i| <= c_i}, whose support function is Phi
(h_C(W) = max_{F in C} W.F = Phi(W)): it is the limit surface of planar sliding
(Goyal, Ruina & Papadopoulos 1991).

Stuck or not: the gauge
-----------------------
At rest (V = 0) the body stays at rest exactly while the demand D (the wrench of the
springs and of the ground's inertia, -m a_g) lies in C, i.e. while its gauge

    phi(D) = max_W (W.D) / Phi(W) <= 1.                                           (F2)

The maximum is found among two kinds of twist. (a) A rotation about isolator j,
R_j = (rho_jy, -rho_jx, 1), where Phi has a kink (B_j R_j = 0): the value is
|D.R_j| / s_j, s_j = sum_{i != j} c_i |rho_i - rho_j|, and it is the maximum exactly
when the rest of the demand fits in isolator j's capacity,
|D_F - r_j sgn(D.R_j) G_{-j,F}(R_j)| <= r_j c_j (G_{-j} the gradient of the other terms
of F1): a closed form. (b) A smooth twist, where grad Phi(W) = D / phi. Equivalently
1/phi = min Phi(W) over the plane D.W = 1, a convex problem in two unknowns: Newton with
an Armijo line search on Phi (:func:`smooth_gauge`), whose minimum value is right even
where the minimiser sits near a kink, and which does not depend on its start.
Cheap bounds come first: with y = Q^-1 D, Q = sum_i c_i B_i^T B_i, the least-squares
distribution f_i = c_i B_i y gives phi <= max_i |B_i y|, and the twist y gives
phi >= (y.D) / Phi(y); most calls end there.

How the body starts to move from rest is :mod:`cabiso.integrate.release3d`.

References
----------
.. [1] S. Goyal, A. Ruina, J. Papadopoulos, "Planar sliding with dry friction. Part 1.
   Limit surface and moment function", Wear 143, 307-330, 1991.
.. [2] J. J. Moreau, "Unilateral contact and dry friction in finite freedom dynamics",
   in Nonsmooth Mechanics and Applications, CISM 302, Springer, 1988 (the maximum
   dissipation principle and the velocity-level inclusion M V' in D - dPhi(V)).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout3d import I_RX, I_RY
from .numba_pipeline import KernelCompiler

_FAST = {"contract", "reassoc", "nsz", "arcp"}
#: Compiled without numba's reference counting (``_nrt=False``, as the plan kernel's
#: helpers): the functions only read and write the arrays they are given.
_jit = njit(cache=True, nogil=True, fastmath=_FAST, _nrt=False,
           pipeline_class=KernelCompiler)
_inline = njit(cache=True, nogil=True, fastmath=_FAST, inline="always", _nrt=False)

#: "No isolator", as a typed (not literal) integer: a literal argument would compile a
#: function once more.
NONE = np.int64(-1)
#: Kinds of answer of the friction problems.
SMOOTH, PIVOT_TWIST, FAILED = 0, 1, -1
#: Newton iterations allowed per start, and the relative convergence threshold.
MAX_NEWTON = 60
NEWTON_TOL = 1e-13


@_jit
def dissipation(w0, w1, w2, c, iso, n, skip):
    """Phi (F1) at W, its gradient G, its Hessian H (upper triangle: h00 h01 h02 h11
    h12 h22) and the smallest |B_i W| over the loaded isolators, leaving out isolator
    ``skip`` (-1: none). An isolator with |B_i W| = 0 adds nothing (its kink)."""
    phi = g0 = g1 = g2 = 0.0
    h00 = h01 = h02 = h11 = h12 = h22 = 0.0
    smin = math.inf
    for i in range(n):
        ci = c[i]
        if ci <= 0.0 or i == skip:
            continue
        rx, ry = iso[i, I_RX], iso[i, I_RY]
        bx = w0 - w2 * ry
        by = w1 + w2 * rx
        s = math.sqrt(bx * bx + by * by)
        smin = min(smin, s)
        if s == 0.0:
            continue
        ux, uy = bx / s, by / s
        phi += ci * s
        g0 += ci * ux
        g1 += ci * uy
        g2 += ci * (rx * uy - ry * ux)
        # B_i^T t with t = (-uy, ux) the unit normal to B_i W
        q0, q1 = -uy, ux
        q2 = rx * ux + ry * uy
        f = ci / s
        h00 += f * q0 * q0
        h01 += f * q0 * q1
        h02 += f * q0 * q2
        h11 += f * q1 * q1
        h12 += f * q1 * q2
        h22 += f * q2 * q2
    return phi, g0, g1, g2, h00, h01, h02, h11, h12, h22, smin


@_inline
def on_kink(terms, c, n):
    """Whether the twist of the :func:`dissipation` ``terms`` moves a loaded isolator at
    (almost) zero speed: a kink of Phi, where Newton's derivatives do not hold."""
    total = 0.0
    for i in range(n):
        total += c[i]
    return terms[10] <= 1e-9 * terms[0] / total if total > 0.0 else False


@_inline
def solve3(a00, a01, a02, a11, a12, a22, b0, b1, b2):
    """Solution of the symmetric 3 x 3 system A x = b (Cramer), and det A."""
    c00 = a11 * a22 - a12 * a12
    c01 = a02 * a12 - a01 * a22
    c02 = a01 * a12 - a02 * a11
    det = a00 * c00 + a01 * c01 + a02 * c02
    if det == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    c11 = a00 * a22 - a02 * a02
    c12 = a01 * a02 - a00 * a12
    c22 = a00 * a11 - a01 * a01
    return ((c00 * b0 + c01 * b1 + c02 * b2) / det, (c01 * b0 + c11 * b1 + c12 * b2) / det,
            (c02 * b0 + c12 * b1 + c22 * b2) / det, det)


@_jit
def least_squares_twist(d0, d1, d2, c, iso, n):
    """y = Q^-1 D with Q = sum_i c_i B_i^T B_i (the twist of the least-squares friction
    distribution f_i = c_i B_i y), and det Q."""
    a00 = a11 = a02 = a12 = a22 = 0.0
    for i in range(n):
        ci = c[i]
        if ci <= 0.0:
            continue
        rx, ry = iso[i, I_RX], iso[i, I_RY]
        a00 += ci
        a02 -= ci * ry
        a12 += ci * rx
        a22 += ci * (rx * rx + ry * ry)
    a11 = a00
    return solve3(a00, 0.0, a02, a11, a12, a22, d0, d1, d2)


@_jit
def gauge_bounds(d0, d1, d2, c, iso, n):
    """Lower and upper bounds of phi(D) (F2) from the least-squares twist (module
    docstring); (inf, inf) when fewer than two isolators carry load."""
    y0, y1, y2, det = least_squares_twist(d0, d1, d2, c, iso, n)
    if det <= 0.0:
        return math.inf, math.inf
    upper = 0.0
    num = den = 0.0
    for i in range(n):
        ci = c[i]
        if ci <= 0.0:
            continue
        rx, ry = iso[i, I_RX], iso[i, I_RY]
        bx = y0 - y2 * ry
        by = y1 + y2 * rx
        s = math.sqrt(bx * bx + by * by)
        upper = max(upper, s)
        num += ci * s * s
        den += ci * s
    lower = num / den if den > 0.0 else 0.0
    return lower, upper


@_inline
def pivot_terms(j, d0, d1, d2, c, iso, n):
    """For the rotation R_j about isolator j: (rho_jx, rho_jy, D.R_j, its sign, s_j =
    Phi_-j(R_j), and the force part of G_-j(R_j)), the other isolators' terms of F1."""
    rjx, rjy = iso[j, I_RX], iso[j, I_RY]
    dj = d0 * rjy - d1 * rjx + d2
    terms = dissipation(rjy, -rjx, 1.0, c, iso, n, j)
    return rjx, rjy, dj, 1.0 if dj > 0.0 else -1.0, terms[0], terms[1], terms[2]


@_jit
def pivot_gauge(d0, d1, d2, c, iso, n, w):
    """Case (a) of the gauge: the largest certified rotation about an isolator.

    Returns (phi, j), and W = sgn(D.R_j) R_j in ``w``; (-1, -1) if none certifies."""
    best, best_j = -1.0, -1
    for j in range(n):
        rjx, rjy, dj, sg, sj, g0, g1 = pivot_terms(j, d0, d1, d2, c, iso, n)
        if dj == 0.0 or sj <= 0.0:
            continue
        r = abs(dj) / sj
        ex = d0 - r * sg * g0
        ey = d1 - r * sg * g1
        cap = r * c[j]
        if ex * ex + ey * ey <= cap * cap * (1.0 + 1e-12) and r > best:
            best, best_j = r, j
            w[0], w[1], w[2] = sg * rjy, -sg * rjx, sg
    return best, best_j


@_jit
def smooth_gauge(d0, d1, d2, c, iso, n, w):
    """Case (b) of the gauge, by the convex problem 1/phi = min Phi(W) over the plane
    D.W = 1 (W = W0 + N xi, W0 = D/|D|^2, N an orthonormal basis of D's normal plane):
    Newton on xi with an Armijo line search on Phi, from the twist in ``w``. Returns
    (phi, iterations) and the minimising twist in ``w``; the minimum value is right
    even where the minimiser sits at a kink."""
    dd = d0 * d0 + d1 * d1 + d2 * d2
    if dd == 0.0:
        return 0.0, 0
    dn = math.sqrt(dd)
    e0, e1, e2 = d0 / dn, d1 / dn, d2 / dn
    # a unit vector off D, then the basis of D's normal plane
    if abs(e0) <= abs(e1) and abs(e0) <= abs(e2):
        a0, a1, a2 = 1.0, 0.0, 0.0
    elif abs(e1) <= abs(e2):
        a0, a1, a2 = 0.0, 1.0, 0.0
    else:
        a0, a1, a2 = 0.0, 0.0, 1.0
    p0, p1, p2 = e1 * a2 - e2 * a1, e2 * a0 - e0 * a2, e0 * a1 - e1 * a0
    pn = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    p0, p1, p2 = p0 / pn, p1 / pn, p2 / pn
    q0, q1, q2 = e1 * p2 - e2 * p1, e2 * p0 - e0 * p2, e0 * p1 - e1 * p0
    b0, b1, b2 = d0 / dd, d1 / dd, d2 / dd
    wd = w[0] * d0 + w[1] * d1 + w[2] * d2
    x1 = x2 = 0.0
    if wd > 0.0:
        x1 = (w[0] * p0 + w[1] * p1 + w[2] * p2) / wd
        x2 = (w[0] * q0 + w[1] * q1 + w[2] * q2) / wd
    phi = math.inf
    it = 0
    for it in range(1, MAX_NEWTON + 1):
        w0 = b0 + x1 * p0 + x2 * q0
        w1 = b1 + x1 * p1 + x2 * q1
        w2 = b2 + x1 * p2 + x2 * q2
        f, g0, g1, g2, h00, h01, h02, h11, h12, h22, _ = dissipation(w0, w1, w2, c, iso, n,
                                                                     NONE)
        phi = f
        r1 = g0 * p0 + g1 * p1 + g2 * p2
        r2 = g0 * q0 + g1 * q1 + g2 * q2
        # N^T H N
        hp0 = h00 * p0 + h01 * p1 + h02 * p2
        hp1 = h01 * p0 + h11 * p1 + h12 * p2
        hp2 = h02 * p0 + h12 * p1 + h22 * p2
        hq0 = h00 * q0 + h01 * q1 + h02 * q2
        hq1 = h01 * q0 + h11 * q1 + h12 * q2
        hq2 = h02 * q0 + h12 * q1 + h22 * q2
        a11 = p0 * hp0 + p1 * hp1 + p2 * hp2
        a12 = p0 * hq0 + p1 * hq1 + p2 * hq2
        a22 = q0 * hq0 + q1 * hq1 + q2 * hq2
        det = a11 * a22 - a12 * a12
        if det > 0.0 and a11 > 0.0:
            s1 = -(a22 * r1 - a12 * r2) / det
            s2 = -(a11 * r2 - a12 * r1) / det
        else:
            s1, s2 = -r1, -r2
        slope = r1 * s1 + r2 * s2
        if slope >= 0.0:
            s1, s2 = -r1, -r2
            slope = -(r1 * r1 + r2 * r2)
        if slope == 0.0:
            break
        step = 1.0
        accepted = False
        for _ in range(60):
            y1, y2 = x1 + step * s1, x2 + step * s2
            fn = dissipation(b0 + y1 * p0 + y2 * q0, b1 + y1 * p1 + y2 * q1,
                             b2 + y1 * p2 + y2 * q2, c, iso, n, NONE)[0]
            if fn <= f + 1e-4 * step * slope:
                accepted = True
                break
            step *= 0.5
        if not accepted:
            break
        dx = step * math.sqrt(s1 * s1 + s2 * s2)
        x1, x2 = y1, y2
        phi = fn
        if dx <= NEWTON_TOL * (1.0 + abs(x1) + abs(x2)) or f - fn <= 1e-15 * f:
            break
    w[0] = b0 + x1 * p0 + x2 * q0
    w[1] = b1 + x1 * p1 + x2 * q1
    w[2] = b2 + x1 * p2 + x2 * q2
    if not (phi > 0.0 and phi < math.inf):
        return -1.0, it
    return 1.0 / phi, it


@_jit
def gauge(d0, d1, d2, c, iso, n, w):
    """phi(D) of Eq. (F2) and the twist that attains it (in ``w``; in: a guess).

    Returns (phi, kind, j, iterations): kind PIVOT_TWIST with the isolator j, SMOOTH,
    or FAILED; phi = 0 for D = 0, inf when D cannot be held at all."""
    if d0 == 0.0 and d1 == 0.0 and d2 == 0.0:
        return 0.0, SMOOTH, -1, 0
    phi, j = pivot_gauge(d0, d1, d2, c, iso, n, w)
    if j >= 0:
        return phi, PIVOT_TWIST, j, 0
    if w[0] * d0 + w[1] * d1 + w[2] * d2 <= 0.0 or \
            on_kink(dissipation(w[0], w[1], w[2], c, iso, n, NONE), c, n):
        w[0], w[1], w[2], det = least_squares_twist(d0, d1, d2, c, iso, n)
        if det <= 0.0:
            return math.inf, FAILED, -1, 0
    phi, it = smooth_gauge(d0, d1, d2, c, iso, n, w)
    if phi < 0.0:
        return math.inf, FAILED, -1, it
    return phi, SMOOTH, -1, it


@_jit
def holds(d0, d1, d2, c, iso, n, w):
    """True if the BTUs hold the body at rest against the demand D (phi(D) <= 1);
    second value: False if the gauge failed to converge."""
    lower, upper = gauge_bounds(d0, d1, d2, c, iso, n)
    if upper <= 1.0:
        return True, True
    if lower > 1.0:
        return False, True
    phi, kind, _, _ = gauge(d0, d1, d2, c, iso, n, w)
    return phi <= 1.0, kind != FAILED
