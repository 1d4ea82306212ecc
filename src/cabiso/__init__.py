"""cabiso: seismic and vibration isolation of cabinets on hysteretic isolators.

Units are SI everywhere: m, s, kg, N. The light names (models, motions, the cabinet
file) are imported here; the operations that need the compiled kernel or scipy are
imported on first use, so ``import cabiso`` stays quick.
"""

import importlib

from .errors import InputError
from .models.cabinet import Cabinet
from .models.cabinet_file import load_cabinet
from .models.isolator import PUBLISHED, BoucWenLaw, Isolator, published_isolator
from .motions.formats import read_record
from .motions.ground_motion import GroundMotion
from .motions.harmonic import HarmonicMotion

__version__ = "0.1.0"

#: Public operations, imported lazily: name -> module.
_LAZY = {
    "simulate": "integrate.simulation", "Response": "integrate.response",
    "State": "integrate.response",
    "characterisation_test": "experiments.characterisation",
    "synthesize_rig_test": "experiments.synthetic",
    "reduce_rig_test": "experiments.reduction", "identify": "experiments.identify",
    "sweep": "analysis.transmissibility", "seismic_response": "analysis.seismic",
    "response_spectrum": "motions.spectra", "synthesize_ec8": "motions.synthetic",
    "run_study": "study.run", "qualify": "study.qualify",
    "load_campaign": "campaign.file", "run_shard": "campaign.run", "merge": "campaign.table",
    # the cabinet in plan (x, y, yaw)
    "simulate3d": "integrate.simulation3d", "Response3D": "integrate.response3d",
    "Cabinet3D": "models.cabinet3d", "PlanGeometry": "models.geometry",
    "BidirectionalIsolator": "models.bidirectional", "load_plan_cabinet": "models.cabinet_file",
    "ThreeComponentMotion": "motions.three_component", "HarmonicOrbit": "motions.three_component",
    "read_components": "motions.three_component",
    "plan_seismic_response": "analysis.seismic3d",
}


def compile_kernels() -> None:
    """Compile every numba function cabiso's results pass through (or load it from
    numba's on-disk cache): the 1-D kernel (Eq. 6-9), the plan kernel, the one-pass
    summary of a run and the response-spectrum oscillators, each through the public
    call that runs it (a second or two once cached; about half a minute cold).

    ``make`` calls it at install and the test session before it starts, each in a
    process of its own: numba's freshly compiled code, in the process that compiled
    it, can round a result in its last digit differently from the cached machine code
    that every later process loads, so no result should come from a compiling process.
    numba's typing is memoized meanwhile (:mod:`cabiso.integrate.numba_typing`), and the
    kernels go through a shorter pipeline (:mod:`cabiso.integrate.numba_pipeline`).
    """
    from .integrate.numba_typing import memoized_typing

    with memoized_typing():
        _compile_each_kernel()


def _compile_each_kernel() -> None:
    """Run each compiled path of :func:`compile_kernels` once, on a small input."""
    import numpy as np

    simulate = __getattr__("simulate")
    for method in ("dp5", "bs3"):  # each Runge-Kutta pair has its kernel
        simulate(Cabinet(), HarmonicMotion(1.0, 1.0, 1.0), method=method)
    plan = __getattr__("Cabinet3D")(Cabinet(), __getattr__("PlanGeometry").rectangle(
        0.6, 0.7, cm_x=0.05, yaw_inertia=11.7))
    __getattr__("simulate3d")(plan, __getattr__("HarmonicOrbit").orbit(
        0.6, 1.0, 20.0, 0.5, cycles=1.0))
    time = np.arange(0.0, 4.0, 0.01)
    motion = GroundMotion(acceleration=np.sin(2 * np.pi * time), time_step=0.01)
    __getattr__("seismic_response")(Cabinet(), motion, scales=(1.0,), free_vibration=0.0,
                                    workers=1)


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'cabiso' has no attribute {name!r}")


__all__ = ["BoucWenLaw", "Cabinet", "GroundMotion", "HarmonicMotion", "InputError",
           "compile_kernels",
           "Isolator", "PUBLISHED", "load_cabinet", "published_isolator", "read_record",
           "__version__", *_LAZY]
