"""Where users wait (issue 12): the 100-scale-factor seismic call against openseespy at
equal accuracy, its time split, spectra against no spectra, start-up and cold compile.

1. Equal accuracy: the peak relative displacement of Sturno 270 at SF 1 from cabiso at
   its default tolerances (rtol 1e-8) and from OpenSees at the record's step / k
   (k = 1, 2, 4, 8), each against cabiso at rtol 1e-12. The OpenSees step used is the
   largest whose error is within cabiso's own; where none is, the record's step, its
   cheapest run (OpenSees is then less accurate at every step, and the ratio is the
   smallest of all the steps').
2. Per run: 100 scale factors (0.015 ... 1.5, 5 s tail, no spectra) in one
   ``seismic_response`` call, on 1 thread and on all CPUs; OpenSees per run at that
   step. The split of a run (one thread, CPU time of the thread): the kernel (the calls
   of the compiled integrator), the post-processing (the rest of the call) and start-up
   (``cabiso seismic`` with one scale factor: imports and the compiled kernel's load).
3. Spectra: the same calls with the ground and in-cabinet spectra, per run (API) and as
   whole ``cabiso seismic`` calls (CLI).
4. ``cabiso --help`` and the slowest sub-command's ``--help`` (best of 5 fresh
   processes, bytecode cached as after an install).
5. Cold compile: a fresh process with an empty numba cache, to the end of its first
   ``simulate``, then the same with the cache it filled (as after an install: numba's
   import and set-up, the kernel's load, the run), best of 2 each, and the difference,
   what compiling costs.
6. The kernel against its floor (Sturno 270 at SF 1, default tolerance): trial steps
   and right-hand-side evaluations per record sample, the kernel's time per sample and
   per trial step, against one Dormand-Prince step and one right-hand side timed alone
   in a compiled loop (the floor: one step per sample while sliding, forced by the
   piecewise-linear input); and a run with either Runge-Kutta pair at rtol 1e-8, 1e-5
   and 1e-4, against the pair ``method="auto"`` takes.

Run: python benchmarks/bench_speed.py   (about a minute; needs openseespy)
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from bench_seismic import SCALES, STURNO270
from timing import timed

from cabiso import Cabinet, read_record
from cabiso.analysis.seismic import seismic_response
from cabiso.cli import build_parser
from cabiso.integrate import layout
from cabiso.integrate.simulation import choose_method, kernel_parameters, simulate
from cabiso.parallel import default_workers
from cabiso.peers.opensees import available, simulate_opensees

CABISO = Path(sys.executable).with_name("cabiso")
#: A fresh process's environment: bytecode written and read, as after an install.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
OPENSEES_DIVISORS = (1, 2, 4, 8)
FREE_VIBRATION_S = 5.0


def thread_time(func, repeat=3):
    """Best CPU time of the calling thread [s] over ``repeat`` calls."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.thread_time()
        func()
        best = min(best, time.thread_time() - t0)
    return best


def kernel_share(func, repeat=3):
    """Best CPU time of ``func()`` on this thread and the part of it in the compiled
    integrator's calls [s] (the integrator timed through a wrapper)."""
    from cabiso.integrate import kernel

    compiled, spent = dict(kernel.INTEGRATE), [0.0]

    def timed(integrate):
        def call(*args):
            t0 = time.thread_time()
            integrate(*args)
            spent[0] += time.thread_time() - t0
        return call

    best = (np.inf, 0.0)
    kernel.INTEGRATE.update({code: timed(f) for code, f in compiled.items()})
    try:
        for _ in range(repeat):
            spent[0] = 0.0
            t0 = time.thread_time()
            func()
            best = min(best, (time.thread_time() - t0, spent[0]))
    finally:
        kernel.INTEGRATE.update(compiled)
    return best


def wall(argv, repeat=5, env=None):
    """Best wall time [s] of ``repeat`` fresh processes running ``argv``."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(argv, capture_output=True, env=env or ENV, check=True)
        best = min(best, time.perf_counter() - t0)
    return best


def leaf_commands(parser, prefix=()):
    subs = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    if not subs:
        return [list(prefix)]
    return [c for name, sub in subs[0].choices.items()
            for c in leaf_commands(sub, prefix + (name,))]


def first_run_s(cache: str) -> float:
    """A fresh process's first ``simulate`` (Sturno 270), with numba's cache in ``cache``
    [s]: from after ``import cabiso`` (numba is imported on first use) to the result."""
    code = ("import time, cabiso\nt = time.perf_counter()\n"
            f"cabiso.simulate(cabiso.Cabinet(), cabiso.read_record({str(STURNO270)!r}))\n"
            "print(time.perf_counter() - t)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=ENV | {"NUMBA_CACHE_DIR": cache}, check=True)
    return float(out.stdout.split()[-1])


def cold_and_warm_first_run_s(repeat=2):
    """Best of ``repeat`` first runs with an empty numba cache (cold: numba compiles the
    kernel), each followed by one with the cache it filled (warm: numba's import and
    set-up, the cached machine code's load and the run, as after an install) [s]."""
    cold, warm = math.inf, math.inf
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as cache:
            cold = min(cold, first_run_s(cache))
            warm = min(warm, first_run_s(cache))
    return cold, warm


def cli_seismic(scales, *extra):
    return wall([str(CABISO), "seismic", str(STURNO270), "--scale",
                 *[f"{s:g}" for s in scales], "--json", *extra], repeat=2)


#: Tolerances at which the two Runge-Kutta pairs are compared [-].
METHOD_RTOLS = (1e-8, 1e-5, 1e-4)
#: Calls of a compiled loop timing one Dormand-Prince step or one right-hand side [-].
FLOOR_CALLS = 200_000


def compiled_costs(cabinet, motion):
    """Seconds per Dormand-Prince 5(4) step and per right-hand-side evaluation of the
    kernel, each called ``FLOOR_CALLS`` times in a compiled loop from a sliding state on
    the first sample interval of ``motion`` (each call's result feeds the next)."""
    from numba import njit

    from cabiso.integrate import kernel

    # the kernel's own argument types (the state a tuple, s an int64 variable), so that
    # the loops call its cached specialisations and add none to the cache
    @njit
    def steps(y0, s, p, gkind, g0, g1, h, count):
        y = (y0[0], y0[1], y0[2], y0[3], y0[4], y0[5], y0[6])
        k1 = kernel.rhs(0.0, y[0], y[1], y[2], s, p, gkind, g0, g1)
        for _ in range(count):
            y, k1, _ = kernel.dormand_prince_step(0.0, y, k1, h, s, p, gkind, g0, g1)
        return y[0]

    @njit
    def rhs(y, s, p, gkind, g0, g1, count):
        d, v, w, acc = y[0], y[1], y[2], 0.0
        for _ in range(count):
            f = kernel.rhs(0.0, d, v, w, s, p, gkind, g0, g1)
            d, v, w, acc = d + 1e-9 * f[0], v + 1e-9 * f[1], w + 1e-9 * f[2], acc + f[3]
        return acc

    p = kernel_parameters(cabinet)
    gkind, _, _ = motion.kernel_input()
    a = motion.acceleration
    g0, g1 = a[0], (a[1] - a[0]) / motion.time_step
    y = np.zeros(layout.NSTATE)
    y[layout.V] = 0.01  # sliding at 1 cm/s
    args = (1, p, gkind, g0, g1)  # sliding with s = +1
    steps(y, *args, motion.time_step, 10)
    rhs(y, *args, 10)
    per_step = thread_time(lambda: steps(y, *args, motion.time_step / 1000,
                                         FLOOR_CALLS)) / FLOOR_CALLS
    per_rhs = thread_time(lambda: rhs(y, *args, FLOOR_CALLS)) / FLOOR_CALLS
    return per_step, per_rhs


def kernel_floor_rows(cabinet, motion):
    """Table rows of the kernel against its floor on ``motion`` at SF 1 (docstring 6)."""
    times = motion.output_times(free_vibration=FREE_VIBRATION_S)

    def run():
        return simulate(cabinet, motion, output_times=times)

    resp = run()
    stats = resp.stats
    _, t_kernel = kernel_share(run, repeat=5)
    per_step, per_rhs = compiled_costs(cabinet, motion)
    samples = times.size - 1
    # a stuck sample interval is one accepted "step" without a Runge-Kutta step
    stuck = int(np.sum(resp.mode[:-1] == 0))
    rk_steps = stats["steps"] - stuck + stats["rejected"] + stats["event_iterations"]
    stages = 6 * rk_steps  # DP5, its first stage the last one of the step before (FSAL)
    sliding = samples - stuck
    counts = (f"kernel, SF 1: {samples} sample intervals, {stuck} of them stuck; about "
              f"{rk_steps} Runge-Kutta steps ({stats['rejected']} rejected, "
              f"{stats['event_iterations']} locating events)")
    per_sample = f"{rk_steps / sliding:.2f} steps, {stages / sliding:.1f} stages per sliding sample"
    return [
        (counts, f"{1e9 * t_kernel / samples:.0f} ns/sample", per_sample),
        ("  kernel per Runge-Kutta step (all its work / the steps)",
         f"{1e9 * t_kernel / rk_steps:.0f} ns",
         f"{t_kernel / rk_steps / per_step:.2f}x a DP5 step alone"),
        ("  one DP5 step alone (compiled loop) / one right-hand side",
         f"{1e9 * per_step:.0f} ns / {1e9 * per_rhs:.0f} ns",
         f"{per_step / per_rhs:.1f} right-hand sides per step"),
        ("  floor: one DP5 step per sliding sample",
         f"{1e9 * per_step * sliding / samples:.0f} ns/sample",
         f"kernel {t_kernel / (sliding * per_step):.2f}x the floor"),
        *method_rows(cabinet, motion, times),
    ]


def method_rows(cabinet, motion, times):
    """A run's CPU time and peak-displacement error with each Runge-Kutta pair at tight
    and loose tolerances (the steps bounded by the samples at loose ones)."""
    exact = simulate(cabinet, motion, output_times=times, rtol=1e-12,
                     atol=1e-14).peak_relative_displacement
    rows = []
    for rtol in METHOD_RTOLS:
        cells = []
        for method in ("dp5", "bs3"):
            def run(method=method, rtol=rtol):
                return simulate(cabinet, motion, output_times=times, rtol=rtol,
                                method=method)
            error = abs(run().peak_relative_displacement / exact - 1)
            cells.append(f"{1e3 * thread_time(run):.2f} ms (error {error:.0e})")
        auto = "dp5" if choose_method("auto", rtol) == layout.DP5 else "bs3"
        rows.append((f"  a run at rtol {rtol:g}: DP5 / BS3 (1 thread, CPU)", " / ".join(cells),
                     f"auto takes {auto}"))
    return rows


def main():
    ok, why = available()
    if not ok:
        sys.exit(why)
    cabinet, motion = Cabinet(), read_record(STURNO270)
    runs = SCALES.size
    seismic_response(cabinet, motion, (1.0,))  # load the compiled code
    print(f"Sturno 270: {motion.npts} samples at {motion.time_step} s, {FREE_VIBRATION_S:g} "
          f"s tail; {runs} scale factors; {default_workers()} CPU(s)\n")

    # 1. equal accuracy at SF 1
    exact = simulate(cabinet, motion, rtol=1e-12, atol=1e-14).peak_relative_displacement
    own = abs(simulate(cabinet, motion).peak_relative_displacement / exact - 1)
    print(f"peak |d| at SF 1: {1e3 * exact:.6f} mm (rtol 1e-12); cabiso rtol 1e-8 error "
          f"{own:.1e}")
    tried = []
    for k in OPENSEES_DIVISORS:
        dt = motion.time_step / k
        t_run, out = timed(lambda dt=dt: simulate_opensees(cabinet, motion, dt))
        tried.append((dt, abs(np.max(np.abs(out["d_m"])) / exact - 1), t_run))
        print(f"  OpenSees dt = {dt:.5f} s: error {tried[-1][1]:.1e}, "
              f"{1e3 * t_run:.0f} ms per run")
        if tried[-1][1] <= own:
            break
    within = [row for row in tried if row[1] <= own]
    dt_os, err_os, t_os = within[0] if within else tried[0]
    bound = "" if within else f", error {err_os:.1e}: none tried is within cabiso's"

    # 2. per run, and its split
    def call(spectra, workers=None):
        return seismic_response(cabinet, motion, SCALES, spectra=spectra, workers=workers,
                                free_vibration=FREE_VIBRATION_S)
    t_all = timed(lambda: call(False), repeat=3)[0] / runs
    t_one = timed(lambda: call(False, 1), repeat=3)[0] / runs
    cpu_call, cpu_kernel = kernel_share(lambda: call(False, 1))
    cpu_call, cpu_kernel = cpu_call / runs, cpu_kernel / runs
    start_up = cli_seismic((1.0,), "--no-spectra")

    # 3. spectra
    t_all_sp = timed(lambda: call(True), repeat=3)[0] / runs
    cpu_call_sp = thread_time(lambda: call(True, 1)) / runs
    cli_no, cli_sp = cli_seismic(SCALES, "--no-spectra"), cli_seismic(SCALES)

    # 4. start-up of the help; 5. cold compile
    t_help = wall([str(CABISO), "--help"])
    helps = {" ".join(c): wall([str(CABISO), *c, "--help"], repeat=3)
             for c in leaf_commands(build_parser())}
    slowest = max(helps, key=helps.get)
    t_cold, t_warm = cold_and_warm_first_run_s()

    # 6. the kernel against its floor
    floor = kernel_floor_rows(cabinet, motion)

    rows = [
        (f"OpenSees per run, dt = {dt_os:g} s{bound}", f"{1e3 * t_os:.1f} ms", "1"),
        (f"cabiso per run in the {runs}-SF call, {default_workers()} threads, no spectra",
         f"{1e3 * t_all:.2f} ms", f"{t_os / t_all:.0f}x faster"),
        (f"cabiso per run in the {runs}-SF call, 1 thread, no spectra",
         f"{1e3 * t_one:.2f} ms", f"{t_os / t_one:.0f}x faster"),
        ("  split (1 thread, CPU): kernel", f"{1e3 * cpu_kernel:.2f} ms",
         f"{cpu_kernel / cpu_call:.0%} of a run"),
        ("  split: post-processing", f"{1e3 * (cpu_call - cpu_kernel):.2f} ms",
         f"{(cpu_call - cpu_kernel) / cpu_call:.0%} of a run"),
        ("  start-up: `cabiso seismic` with one SF, no spectra", f"{start_up:.2f} s",
         f"{start_up / t_all:.0f} runs"),
        ("with spectra / without, per run (API, all threads)",
         f"{1e3 * t_all_sp:.2f} ms", f"{t_all_sp / t_all:.2f}x"),
        ("with spectra / without, per run (1 thread, CPU)",
         f"{1e3 * cpu_call_sp:.2f} ms", f"{cpu_call_sp / cpu_call:.2f}x"),
        (f"with spectra / without, whole `cabiso seismic` call, {runs} SF",
         f"{cli_sp:.2f} s / {cli_no:.2f} s", f"{cli_sp / cli_no:.2f}x"),
        ("`cabiso --help`", f"{t_help:.3f} s", f"{t_help / 0.3:.2f} of 0.3 s"),
        (f"slowest sub-command help (`cabiso {slowest} --help`)", f"{helps[slowest]:.3f} s",
         f"{helps[slowest] / 0.3:.2f} of 0.3 s"),
        ("cold compile of the kernel + first run (empty numba cache)", f"{t_cold:.2f} s",
         f"{t_cold / 3:.2f} of 3 s"),
        ("  the same first run with the cache filled (numba's import, the kernel's load)",
         f"{t_warm:.2f} s", f"{t_warm / t_cold:.0%} of the cold one"),
        ("  the compile: cold first run - warm first run", f"{t_cold - t_warm:.2f} s",
         f"{(t_cold - t_warm) / 3:.2f} of 3 s"),
        *floor,
    ]
    print()
    print("| measure | time | ratio |\n|---|---|---|")
    for name, t, ratio in rows:
        print(f"| {name} | {t} | {ratio} |")


if __name__ == "__main__":
    main()
