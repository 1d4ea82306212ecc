"""The cabinet in plan under three-component ground motion: :func:`simulate3d`.

Solves Eq. (M1)-(M2) of :mod:`cabiso.models.cabinet3d` with the compiled plan kernel
(:mod:`cabiso.integrate.kernel3d`) for a motion that follows the
:class:`~cabiso.integrate.motion.Motion` protocol with three components (x, y, z):
:class:`~cabiso.motions.three_component.ThreeComponentMotion` or
:class:`~cabiso.motions.three_component.HarmonicOrbit`. The cabinet starts at rest
relative to the ground (u = u' = 0, theta = theta' = 0, z = 0). The result is a
:class:`~cabiso.integrate.response3d.Response3D`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import IntegrationError
from ..models.cabinet3d import Cabinet3D
from ..parallel import raise_if_cancelled
from . import kernel3d
from .layout3d import (
    ACCEPTED,
    C_H,
    C_T,
    C_Y,
    EVENT_STEPS,
    EVENTS,
    FRICTION_FAILED,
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
    IMEX_STEPS,
    NISO,
    NPARAM,
    NSTATS,
    OK,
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
    PAUSED,
    PIVOT_PHASES,
    REJECTED,
    STATUS,
    STEP_TOO_SMALL,
    STICK_PHASES,
    aux_size,
    carry_size,
    state_size,
)
from .motion import Motion
from .numba_typing import compiling
from .response3d import Response3D
from .simulation import DEFAULT_ATOL, DEFAULT_RTOL, STEPS_PER_CALL, choose_method


def kernel_arrays(cabinet: Cabinet3D) -> tuple[np.ndarray, np.ndarray]:
    """The scalar parameters p and the isolator table iso of the plan kernel
    (:mod:`~cabiso.integrate.layout3d`) for ``cabinet``."""
    geo, law = cabinet.geometry, cabinet.cabinet.isolator.hysteresis
    p = np.empty(NPARAM)
    p[P_MASS], p[P_YAW], p[P_GRAVITY] = cabinet.mass, geo.yaw_inertia, cabinet.gravity
    p[P_FR] = cabinet.cabinet.isolator.fr
    p[P_BW_A], p[P_BW_BETA], p[P_BW_GAMMA], p[P_BW_N] = law.A, law.beta, law.gamma, law.n
    p[P_RADIAL] = 1.0 if cabinet.isolator.cubic == "radial" else 0.0
    rho = geo.rho
    p[P_LENGTH] = float(np.max(np.hypot(rho[:, 0], rho[:, 1])))
    iso = np.empty((cabinet.count, NISO))
    iso[:, I_RX], iso[:, I_RY] = rho[:, 0], rho[:, 1]
    angles = np.radians(geo.mounting_angles)
    iso[:, I_COS], iso[:, I_SIN] = np.cos(angles), np.sin(angles)
    (ke1, ke2), (kn1, kn2), (sv1, sv2), (kw1, kw2) = cabinet.isolator.axis_coefficients
    iso[:, I_KE1], iso[:, I_KE2], iso[:, I_KNL1], iso[:, I_KNL2] = ke1, ke2, kn1, kn2
    iso[:, I_SV1], iso[:, I_SV2], iso[:, I_KW1], iso[:, I_KW2] = sv1, sv2, kw1, kw2
    iso[:, I_Q0], iso[:, I_QX], iso[:, I_QY] = geo.normal_load_coefficients(cabinet.mass)
    # an exact zero where the pattern is symmetric keeps a symmetric run exactly planar
    iso[np.abs(iso) < 1e-15 * np.max(np.abs(iso), axis=0)] = 0.0
    return p, iso


def simulate3d(cabinet: Cabinet3D, motion: Motion, *, rtol: float = DEFAULT_RTOL,
               atol: float = DEFAULT_ATOL, output_times=None, samples_per_cycle: int = 200,
               free_vibration: float = 0.0, max_step: float | None = None,
               max_steps: int = 50_000_000, method: str = "auto",
               initial: tuple[float, np.ndarray] | None = None) -> Response3D:
    """Response of the cabinet in plan to a three-component ``motion``.

    Parameters
    ----------
    cabinet : Cabinet3D
        Mass, isolators, geometry.
    motion : Motion
        Three-component ground acceleration (x, y, z columns).
    rtol, atol : float
        Error tolerance of each step: relative [-], absolute on u [m], u' [m/s], z [-]
        and the yaw at the isolators L theta [m], L theta' [m/s].
    output_times : array, optional
        Increasing times [s] (default: the motion's own grid).
    samples_per_cycle : int
        Output density of a harmonic motion [-].
    free_vibration : float
        Extra time after the motion [s] (zero ground acceleration).
    max_step : float, optional
        Largest step [s] (default: the motion's).
    max_steps : int
        Most trial steps [-].
    method : {'auto', 'dp5', 'bs3'}
        Runge-Kutta pair, as in :func:`cabiso.integrate.simulation.simulate`.
    initial : (float, ndarray), optional
        Start time [s] and state (:attr:`Response3D.final`) to continue from (default:
        at rest relative to the ground at the motion's start); the mode follows from the
        state (sliding if it moves, else stuck or released as the demand says).

    Raises
    ------
    IntegrationError
        If the step size collapses, ``max_steps`` is exceeded or a friction problem
        fails to converge.
    """
    gkind, gpar, gacc = motion.kernel_input()
    if output_times is None:
        output_times = motion.output_times(samples_per_cycle, free_vibration)
    t_out = np.ascontiguousarray(output_times, dtype=np.float64)
    if t_out.ndim != 1 or t_out.size == 0 or np.any(np.diff(t_out) <= 0):
        raise ValueError("output_times must be a non-empty increasing 1-D array")
    if max_step is None:
        max_step = motion.max_step
    p, iso = kernel_arrays(cabinet)
    n = cabinet.count
    ns = state_size(n)
    out_y = np.empty((t_out.size, ns))
    out_mode = np.empty(t_out.size, dtype=np.int8)
    out_aux = np.empty((t_out.size, aux_size(n)))
    stats = np.zeros(NSTATS, dtype=np.int64)
    carry = np.full(carry_size(n), math.nan)
    carry[C_T], carry[C_H] = min(motion.start_time, float(t_out[0])), -1.0
    carry[C_Y:] = 0.0  # the state at rest, no reference directions yet
    if initial is not None:
        carry[C_T] = float(initial[0])
        carry[C_Y:C_Y + ns] = np.asarray(initial[1], dtype=float)
        if t_out[0] < carry[C_T]:
            raise ValueError("output_times must not start before the initial state")
    code = choose_method(method, rtol)
    with compiling(kernel3d.integrate3d):
        while True:
            kernel3d.integrate3d(carry, t_out, gkind, gpar, gacc, p, iso, code, float(rtol),
                                 float(atol), float(max_step), int(max_steps),
                                 STEPS_PER_CALL, out_y, out_mode, out_aux, stats)
            if stats[STATUS] != PAUSED:
                break
            raise_if_cancelled()
    if stats[STATUS] != OK:
        reason = {STEP_TOO_SMALL: "step size collapsed",
                  FRICTION_FAILED: "a friction problem (stick or release) did not converge"
                  }.get(int(stats[STATUS]), f"more than {max_steps} steps")
        raise IntegrationError(f"integration stopped early at t = {carry[C_T]:.6g} s: {reason}")
    return Response3D(
        time=t_out, states=out_y, mode=out_mode, aux=out_aux, cabinet=cabinet, motion=motion,
        final=(float(t_out[-1]), carry[C_Y:C_Y + ns].copy()),
        stats={"steps": int(stats[ACCEPTED]), "rejected": int(stats[REJECTED]),
               "events": int(stats[EVENTS]), "stick_phases": int(stats[STICK_PHASES]),
               "pivot_phases": int(stats[PIVOT_PHASES]),
               "event_iterations": int(stats[EVENT_STEPS]),
               "imex_steps": int(stats[IMEX_STEPS])})
