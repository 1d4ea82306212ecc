"""A shorter numba compile pipeline for the kernels: :class:`KernelCompiler`.

numba compiles every function through the same list of passes, several of which look
for constructs the kernels never use. Each pass walks the whole function's IR, and
numba's IR analysis runs again after each one that may change it, so on the 1-D kernel
(half of whose IR statements were dels) the passes below cost about 0.4 s of a 3.4 s
cold first run, and 2 s of the plan kernel's 18.5 s. The kernels' functions are
compiled with numba's own nopython pipeline (so a newer numba's new passes are kept)
less:

- the passes for constructs the kernels do not contain: ``with`` blocks (WithLifting),
  functions defined or comprehensions written inside them (InlineClosureLikes,
  MakeFunctionToJitFunction), ``raise`` with run-time arguments (RewriteDynamicRaises),
  ``numba.literally`` and ``literal_unroll`` (FindLiterallyCalls, LiteralUnroll), and
  the rewrites after typing, which fuse NumPy array expressions and index by string
  literals (NopythonRewrites, which numba's own ``no_rewrites`` option also leaves out).
  Were a kernel to use one of them, numba would stop with a compile error (array
  expressions it would compile unfused);
- the ``del`` of each variable after its last use, which numba's IR legalisation adds
  so that lowering releases the references the variable holds: a function compiled
  without reference counting (``_nrt=False``, as all kernel functions but the plan
  kernel's entry point are) releases nothing there, so its IR is checked as numba
  checks it (no phi nodes, no dels yet) and lowered without them. A function with
  reference counting keeps numba's legalisation, dels included.

The results are the same to the last bit: ``tests/test_numba_pipeline.py`` compiles the
1-D kernel in two fresh processes, with this pipeline and with numba's, and compares
the runs (the plan kernel's were compared likewise when this was written). Where a
numba lacks these passes (another layout of its internals), the kernels compile with
numba's default pipeline.
"""

from __future__ import annotations

try:
    from numba.core import typed_passes, untyped_passes
    from numba.core.compiler import CompilerBase, DefaultPassBuilder
    from numba.core.compiler_machinery import AnalysisPass, PassManager, register_pass
    from numba.core.ir_utils import check_and_legalize_ir, enforce_no_dels, enforce_no_phis
except ImportError:  # a numba of another layout: compile as numba does
    from numba.core.compiler import Compiler as KernelCompiler
else:
    #: numba passes the kernels have nothing for (see the module docstring).
    UNUSED_PASSES = (untyped_passes.WithLifting, untyped_passes.InlineClosureLikes,
                     untyped_passes.RewriteDynamicRaises,
                     untyped_passes.MakeFunctionToJitFunction,
                     untyped_passes.FindLiterallyCalls, untyped_passes.LiteralUnroll,
                     typed_passes.NopythonRewrites)

    @register_pass(mutates_CFG=False, analysis_only=True)
    class LegalizeWithoutDels(AnalysisPass):
        """numba's IR legalisation (typed_passes.IRLegalization) without adding the dels,
        for a function compiled without reference counting."""

        _name = "cabiso_legalize_without_dels"

        def __init__(self):
            AnalysisPass.__init__(self)

        def run_pass(self, state):
            if state.flags.nrt:
                check_and_legalize_ir(state.func_ir, flags=state.flags)
            else:
                enforce_no_phis(state.func_ir)
                enforce_no_dels(state.func_ir)
            return True

    class KernelCompiler(CompilerBase):
        """numba's nopython pipeline less :data:`UNUSED_PASSES`, and legalised by
        :class:`LegalizeWithoutDels`; pass it as ``njit(pipeline_class=...)``."""

        def define_pipelines(self):
            default = DefaultPassBuilder.define_nopython_pipeline(self.state)
            pipeline = PassManager("cabiso_kernel")
            for pass_class, description in default.passes:
                if pass_class is typed_passes.IRLegalization:
                    pipeline.add_pass(LegalizeWithoutDels, description)
                elif pass_class not in UNUSED_PASSES:
                    pipeline.add_pass(pass_class, description)
            pipeline.finalize()
            return [pipeline]
