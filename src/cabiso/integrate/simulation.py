"""The cabinet's response to base motion: :func:`simulate`.

Solves Eq. (10), m_c d'' + n F(d, d', w) = -m_c x_g'', with the compiled event-driven
kernel of :mod:`cabiso.integrate.kernel`, for any ground motion that follows the
:class:`~cabiso.integrate.motion.Motion` protocol. The initial state is at rest
relative to the ground (d = d' = 0, w = 0) unless a :class:`State` from an earlier run
is given, which is how a run is continued (steady-state detection, frequency
continuation). The result is a :class:`~cabiso.integrate.response.Response`.
"""

from __future__ import annotations

import numpy as np

from ..errors import IntegrationError
from ..models.cabinet import Cabinet
from ..parallel import raise_if_cancelled
from . import layout
from .motion import Motion
from .response import Response, State

#: Default tolerances: relative, and absolute on d [m], d' [m/s] and w [-].
DEFAULT_RTOL = 1e-8
DEFAULT_ATOL = 1e-10

#: Integration methods by name -> the kernel's code (orders: layout.METHOD_ORDER).
METHODS = {"dp5": layout.DP5, "bs3": layout.BS3}

#: With method="auto", tolerances at or above this use the cheaper 3rd-order pair.
AUTO_BS3_RTOL = 1e-5

#: Trial steps per call of the compiled kernel [-]. A call takes a few milliseconds
#: (a step well under a microsecond, an event location a few), so an interrupt or a
#: cancellation is seen within a fraction of a second; a call costs about 3 us, 0.15 %
#: of the run (benchmarks/bench_interrupt.py).
STEPS_PER_CALL = 20_000

#: Zero-input time the commands (``simulate``, ``seismic``, ``study``) add after the
#: motion before reading the residual displacement [s]; :func:`simulate` itself adds
#: none unless asked.
DEFAULT_FREE_VIBRATION_S = 5.0
#: Longest zero-input time the commands and campaigns accept [s] (a day and more:
#: beyond any settling time).
MAX_FREE_VIBRATION_S = 1e5


def choose_method(method: str, rtol: float) -> int:
    """The kernel code of ``method`` ('auto', 'dp5' or 'bs3') for tolerance ``rtol``."""
    if method == "auto":
        method = "bs3" if rtol >= AUTO_BS3_RTOL else "dp5"
    try:
        return METHODS[method]
    except KeyError:
        raise ValueError(f"unknown method {method!r}; use 'auto', 'dp5' or 'bs3'") from None


def kernel_parameters(cabinet: Cabinet) -> np.ndarray:
    """The parameter array p of the kernel for ``cabinet`` (slots of :mod:`~.layout`)."""
    iso, law = cabinet.isolator, cabinet.isolator.hysteresis
    p = np.empty(layout.NPARAM)
    for slot, value in ((layout.P_MASS, cabinet.mass),
                        (layout.P_COUNT, float(cabinet.isolator_count)),
                        (layout.P_KE, iso.ke), (layout.P_KNL, iso.knl),
                        (layout.P_SIGMA_V, iso.sigma_v), (layout.P_KW, iso.kw),
                        (layout.P_FRICTION, iso.fr * cabinet.normal_load),
                        (layout.P_BW_A, law.A), (layout.P_BW_BETA, law.beta),
                        (layout.P_BW_GAMMA, law.gamma), (layout.P_BW_N, law.n)):
        p[slot] = value
    return p


def simulate(cabinet: Cabinet, motion: Motion, *, rtol: float = DEFAULT_RTOL,
             atol: float = DEFAULT_ATOL, output_times=None, initial: State | None = None,
             samples_per_cycle: int = 200, free_vibration: float = 0.0,
             max_step: float | None = None, max_steps: int = 50_000_000,
             method: str = "auto") -> Response:
    """Response of ``cabinet`` to ``motion`` (a :class:`~cabiso.HarmonicMotion`, a
    :class:`~cabiso.GroundMotion` or any :class:`~cabiso.integrate.motion.Motion`).

    Parameters
    ----------
    cabinet : Cabinet
        Mass, isolator count and isolator model.
    motion : Motion
        Ground acceleration, analytic (Eq. 8) or piecewise linear between samples.
    rtol, atol : float
        Error tolerance of each step: relative [-], and absolute on d [m], d' [m/s]
        and w [-]. Tighter tolerances converge at the method's rate (order 5 in the
        step size; about proportionally in the tolerance).
    output_times : array, optional
        Increasing times [s] at which to report the state (default: the motion's
        :meth:`~cabiso.integrate.motion.Motion.output_times`). Steps end on each of them.
    initial : State, optional
        Start state (default: at rest relative to the ground at t = 0, or at the
        record's start time).
    samples_per_cycle : int
        Output density for harmonic input when ``output_times`` is not given.
    free_vibration : float
        Extra time after the motion ends [s] (zero ground acceleration), e.g. to read
        the residual displacement once the cabinet has come to rest.
    max_step : float, optional
        Largest step [s] (default: the motion's ``max_step``: 1/16 of the forcing
        period; unbounded for records, whose steps end on every sample anyway).
    max_steps : int
        Most trial steps of any kind (accepted, rejected, mode changes) [-].
    method : {'auto', 'dp5', 'bs3'}
        Runge-Kutta pair: Dormand-Prince 5(4), or Bogacki-Shampine 3(2), which costs
        half as much per step. 'auto' takes BS3 when rtol >= 1e-5 (the steps are then
        bounded by the record's samples or the output grid, not by accuracy).

    Raises
    ------
    IntegrationError
        If the step size collapses or ``max_steps`` is exceeded.
    Cancelled
        If the batch of :func:`cabiso.parallel.map_cases` this run belongs to was
        cancelled (a long run checks every :data:`STEPS_PER_CALL` steps).
    """
    from . import kernel  # on first use: importing it imports numba and loads the machine code
    from .numba_typing import compiling

    gkind, gpar, gacc = motion.kernel_input()
    if output_times is None:
        output_times = motion.output_times(samples_per_cycle, free_vibration)
    t_out = np.ascontiguousarray(output_times, dtype=np.float64)
    if initial is None:
        initial = State.at_rest(min(motion.start_time, float(t_out[0])))
    if t_out.ndim != 1 or t_out.size == 0 or np.any(np.diff(t_out) <= 0):
        raise ValueError("output_times must be a non-empty increasing 1-D array")
    if t_out[0] < initial.time:
        raise ValueError("output_times must not start before the initial state")
    if max_step is None:
        max_step = motion.max_step
    p = kernel_parameters(cabinet)
    out_y = np.empty((t_out.size, layout.NSTATE))
    out_s = np.empty(t_out.size, dtype=np.int8)
    stats = np.zeros(layout.NSTATS, dtype=np.int64)
    carry = np.full(layout.NCARRY, np.nan)
    carry[layout.T], carry[layout.H] = float(initial.time), -1.0
    carry[layout.Y0:layout.K0] = np.asarray(initial.y, dtype=np.float64)
    integrate = kernel.INTEGRATE[choose_method(method, rtol)]
    with compiling(integrate):
        while True:
            # in slices of STEPS_PER_CALL trial steps, coming back to Python in between:
            # signal handlers run there (Ctrl-C, SIGTERM) and a cancelled batch stops
            integrate(carry, t_out, gkind, gpar, gacc, p, float(rtol), float(atol),
                      float(max_step), int(max_steps), STEPS_PER_CALL, out_y, out_s, stats)
            if stats[layout.STATUS] != layout.PAUSED:
                break
            raise_if_cancelled()
    if stats[layout.STATUS] != layout.OK:
        reason = "step size collapsed" if stats[layout.STATUS] == layout.STEP_TOO_SMALL \
            else f"more than {max_steps} steps"
        raise IntegrationError(f"integration stopped early at t = {carry[layout.T]:.6g} s: "
                               f"{reason}")
    return Response(
        time=t_out, states=out_y, mode=out_s, cabinet=cabinet,
        motion=motion, final=State(float(t_out[-1]), carry[layout.Y0:layout.K0].copy()),
        stats={"steps": int(stats[layout.ACCEPTED]),
               "rejected": int(stats[layout.REJECTED]), "events": int(stats[layout.EVENTS]),
               "stick_phases": int(stats[layout.STICK_PHASES]),
               "event_iterations": int(stats[layout.EVENT_STEPS])})
