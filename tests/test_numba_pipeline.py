"""The kernels' shorter numba pipeline: the same results as numba's own, to the last bit,
and dels kept where references are counted."""

import os
import subprocess
import sys

import numpy as np
from numba import njit
from numba.core.runtime import _nrt_python, rtsys

from cabiso.integrate.numba_pipeline import KernelCompiler

#: A fresh process's first runs of the 1-D kernel, harmonic (stick-slip) and sampled, and
#: of the plan kernel (an eccentric cabinet on an orbit); with argv[1] == "default" the
#: kernels are compiled with numba's default pipeline.
_RUNS = """
import hashlib, sys
import numpy as np
from numba.core.compiler import Compiler
import cabiso
from cabiso.integrate import kernel, layout, numba_pipeline
if sys.argv[1] == "default":
    numba_pipeline.KernelCompiler.define_pipelines = Compiler.define_pipelines
cabinet = cabiso.Cabinet()
harmonic = cabiso.simulate(cabinet, cabiso.HarmonicMotion.from_displacement(0.01, 1.0, cycles=5))
rng = np.random.default_rng(7)
ground = cabiso.GroundMotion(acceleration=np.convolve(rng.normal(0, 3, 1500), np.ones(8) / 8,
                                                      "same"), time_step=0.005)
sampled = cabiso.simulate(cabinet, ground)
plan = cabiso.simulate3d(cabiso.Cabinet3D(cabinet, cabiso.PlanGeometry.rectangle(
    0.6, 0.7, cm_x=0.05, yaw_inertia=11.7)), cabiso.HarmonicOrbit.orbit(0.6, 1.0, 20.0, 0.5,
                                                                    cycles=3.0))
integrate = kernel.INTEGRATE[layout.DP5]
(passes,) = integrate.overloads[integrate.signatures[0]].metadata["pipeline_times"].values()
print(" ".join(name.split("_", 1)[1] for name in passes))
print(hashlib.sha1(harmonic.states.tobytes() + sampled.states.tobytes()).hexdigest(),
      hashlib.sha1(np.ascontiguousarray(plan.states).tobytes()).hexdigest(),
      harmonic.stats["stick_phases"], sampled.stats["events"])
"""


def test_kernel_results_identical_with_numba_default_pipeline(tmp_path):
    # two fresh processes, each with an empty numba cache so that each compiles (a
    # compiling process's code may round differently from cached code: compare like with
    # like), the second with numba's default pipeline; each compiles both kernels
    runs = [subprocess.Popen([sys.executable, "-c", _RUNS, which], text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / which)})
            for which in ("kernel", "default")]
    (ours, ours_err), (default, default_err) = (run.communicate() for run in runs)
    assert runs[0].returncode == 0, ours_err
    assert runs[1].returncode == 0, default_err
    ours_passes, ours_result = ours.splitlines()
    default_passes, default_result = default.splitlines()
    assert "cabiso_legalize_without_dels" in ours_passes.split()
    assert "ir_legalization" in default_passes.split()
    assert "nopython_rewrites" not in ours_passes.split()
    assert ours_result == default_result
    _, _, stick_phases, events = ours_result.split()
    assert int(stick_phases) > 0 and int(events) > 0  # both kinds of step were taken


def test_reference_counted_function_keeps_its_dels():
    @njit(pipeline_class=KernelCompiler)
    def total_of_a_new_array(n):
        a = np.arange(n) * 0.5
        return a.sum()

    _nrt_python.memsys_enable_stats()
    try:
        before = rtsys.get_allocation_stats()
        assert total_of_a_new_array(10) == 22.5
        after = rtsys.get_allocation_stats()
    finally:
        _nrt_python.memsys_disable_stats()
    assert after.alloc - before.alloc == after.free - before.free > 0  # released, no leak
