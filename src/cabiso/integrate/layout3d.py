"""The layout of the plan (3-DOF) kernel's arrays and its codes, by name.

Like :mod:`cabiso.integrate.layout` for the 1-D kernel: the compiled kernel
(:mod:`cabiso.integrate.kernel3d`, :mod:`cabiso.integrate.friction3d`) and the Python
around it (:mod:`cabiso.integrate.simulation3d`, :mod:`cabiso.integrate.response3d`,
the three-component motions) read and write plain arrays whose every slot has a name
here. The state and the carry hold per-isolator blocks, so their length depends on
the isolator count n: the functions below give it. The Runge-Kutta pairs, their codes,
the step outcomes, the first statistics slots and the status codes are the 1-D kernel's
(so both kernels count and pause through :func:`cabiso.integrate.kernel.next_trial`).
"""

from . import layout
from .layout import (  # noqa: F401 (re-exported under the plan kernel's names)
    ACCEPT,
    ACCEPTED,
    BS3,
    DIP,
    DP5,
    EVENT,
    EVENT_STEPS,
    EVENTS,
    METHOD_ORDER,
    NEXT_OUTPUT,
    OK,
    PAUSED,
    REJECT,
    REJECTED,
    STATUS,
    STEP_TOO_SMALL,
    STICK_PHASES,
    TOO_MANY_STEPS,
    TRIALS,
)

# --- the state y (float64[state_size(n)]) --------------------------------------------
#: u_x, u_y [m] (CM relative to the ground), theta [rad]; their rates [m/s], [rad/s].
UX, UY, TH, VX, VY, OM = range(6)
#: Isolator i's hysteretic variable (z_1, z_2) [-] (local axes) at Z0 + 2 i, Z0 + 2 i + 1.
Z0 = 6
#: Energy integrals [J], from energy_slot(n): input (of -m a_g . u'), viscous, friction
#: (of f_r N_i |v_i|) and hysteretic work (of k_w z . v), summed over the isolators.
E_INPUT, E_VISCOUS, E_FRICTION, E_HYSTERETIC = range(4)
NENERGY = 4


def energy_slot(n: int) -> int:
    """The first energy slot of the state of n isolators."""
    return Z0 + 2 * n


def state_size(n: int) -> int:
    """Length of the state of n isolators."""
    return Z0 + 2 * n + NENERGY


# --- the scalar parameters p (float64[NPARAM]) ---------------------------------------
#: Mass m [kg], yaw inertia J [kg m^2], gravity g [m/s^2], BTU friction f_r [-].
P_MASS, P_YAW, P_GRAVITY, P_FR = range(4)
#: The Bouc-Wen law: A, beta, gamma [1/m] and n [-] (both axes).
P_BW_A, P_BW_BETA, P_BW_GAMMA, P_BW_N = 4, 5, 6, 7
#: 1.0 for the radial cubic k_nl |d|^2 d, 0.0 for the per-axis k_nl,k d_k^3.
P_RADIAL = 8
#: Length scale L [m] (largest isolator distance from the CM): theta and its rate are
#: measured as L theta [m] and L theta' [m/s] by the error test.
P_LENGTH = 9
NPARAM = 10

# --- the isolator table iso (float64[n, NISO]) ---------------------------------------
#: Position from the CM rho_x, rho_y [m]; cos and sin of the mounting angle.
I_RX, I_RY, I_COS, I_SIN = range(4)
#: Per axis: k_e [N/m], k_nl [N/m^3], sigma_v [N s/m], k_w [N] of axes 1 and 2.
I_KE1, I_KE2, I_KNL1, I_KNL2, I_SV1, I_SV2, I_KW1, I_KW2 = range(4, 12)
#: Normal load N_i = Q0 (g + a_gz) + QX a_x + QY a_y [kg] (models.geometry, Eq. N1-N2).
I_Q0, I_QX, I_QY = 12, 13, 14
NISO = 15

# --- the ground input (gkind, gpar, gacc float64[npts, 3]) ---------------------------
#: Kinds: harmonic a_k sin(omega t + phi_k) per component, or samples at t0 + k dt
#: (columns x, y, z), linear in between and zero outside.
HARMONIC, SAMPLED = 0, 1
#: gpar of a harmonic input: amplitudes a_x, a_y, a_z [m/s^2], phases [rad], omega [rad/s].
G_AX, G_AY, G_AZ, G_PX, G_PY, G_PZ, G_OMEGA = range(7)
#: gpar of a sampled input: the first sample's time t0 [s] and the step dt [s].
G_START, G_STEP = 0, 1
NGPAR = 7
#: The local piece of the ground input (float64[NPIECE]), tau from the piece's origin:
#: x_g'' = g0 + g1 tau per component (sampled), or amplitude and phase per component
#: and omega, a sin(omega tau + phase) (harmonic, origin 0).
L_X0, L_X1, L_Y0, L_Y1, L_Z0, L_Z1, L_OMEGA, L_ORIGIN, L_BREAK = range(9)
NPIECE = 9

# --- modes ---------------------------------------------------------------------------
#: The body is stuck (u' = theta' = 0 exactly), slides (every isolator's friction
#: opposes its own velocity), or pivots about one isolator (whose velocity is zero
#: and whose friction is a reaction within its capacity).
STUCK, SLIDE, PIVOT = 0, 1, 2
#: Internal: sliding with isolator pj's friction left out (the acceleration its point
#: would have, from which the direction it leaves zero in follows).
FREE = 3
#: Internal: the right-hand side without any BTU friction (the explicit part of an
#: implicit-explicit step).
FRICTIONLESS = 4

# --- the statistics (int64[NSTATS]) --------------------------------------------------
#: The 1-D kernel's slots (accepted and rejected steps, events (a velocity reaching
#: zero), stick phases, status, Runge-Kutta steps spent locating events, trial steps of
#: every kind, the next output row), then pivot phases, the largest Newton iteration
#: count of the friction problems, and the implicit-explicit steps of slow phases.
PIVOT_PHASES, FRICTION_ITERATIONS, IMEX_STEPS = range(layout.NSTATS, layout.NSTATS + 3)
NSTATS = IMEX_STEPS + 1

#: Status codes: those of the 1-D kernel, and a friction problem (the capacity set's
#: gauge or the release direction) that did not converge.
FRICTION_FAILED = PAUSED + 1

# --- the carry (float64[carry_size(n)]) ----------------------------------------------
#: Time [s], next step [s], mode (NaN to start), the pivot isolator and the sign of the
#: pivot rotation, the pivot's reaction (x, y) [N] and capacity [N] at the time; then
#: the state (from C_Y), f(t, y) (from carry_k(n)) and each isolator's reference
#: direction of sliding (2 n values from carry_dir(n)).
C_T, C_H, C_MODE, C_PIVOT, C_SIGN, C_FJX, C_FJY, C_CJ = range(8)
C_Y = 8


def carry_k(n: int) -> int:
    """First slot of f(t, y) in the carry."""
    return C_Y + state_size(n)


def carry_dir(n: int) -> int:
    """First slot of the reference directions in the carry."""
    return C_Y + 2 * state_size(n)


def carry_size(n: int) -> int:
    """Length of the carry of n isolators."""
    return carry_dir(n) + 2 * n


# --- the outputs besides the state (float64[nout, aux_size(n)]) ----------------------
#: u'', u_y'' [m/s^2] and theta'' [rad/s^2] at the output times; then N_i [N].
A_X, A_Y, A_TH = range(3)
A_N0 = 3


def aux_size(n: int) -> int:
    """Columns of the auxiliary outputs of n isolators."""
    return A_N0 + n
