"""A shorter numba compile pipeline for the kernels: :class:`KernelCompiler`.

numba compiles every function through the same list of passes, several of which look
for constructs the kernels never use. Each pass walks the whole function's IR, several
re-run numba's analysis of it, and a walk checking for dels follows each, so on the 1-D
kernel (half of whose IR statements were dels) the passes below cost about 0.4 s of a
3.4 s cold first run, and 2 s of the plan kernel's 18.5 s. The kernels' functions are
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
1-D and plan kernels in two fresh processes, with this pipeline and with numba's, and
compares their runs. numba's on-disk cache does not key on the pipeline: after a change
here, empty the cache (``NUMBA_CACHE_DIR``, or the ``__pycache__`` folders of
``cabiso/integrate``) before measuring. Where a numba lacks these passes (another layout
of its internals), the kernels compile with numba's default pipeline.
"""

from __future__ import annotations

try:
    from numba.core import postproc, typed_passes, untyped_passes
    from numba.core.compiler import CompilerBase, DefaultPassBuilder
    from numba.core.compiler_machinery import AnalysisPass, PassManager, register_pass
    from numba.core.ir_utils import check_and_legalize_ir, enforce_no_dels, enforce_no_phis

    #: numba passes the kernels have nothing for (see the module docstring).
    UNUSED_PASSES = (untyped_passes.WithLifting, untyped_passes.InlineClosureLikes,
                     untyped_passes.RewriteDynamicRaises,
                     untyped_passes.MakeFunctionToJitFunction,
                     untyped_passes.FindLiterallyCalls, untyped_passes.LiteralUnroll,
                     typed_passes.NopythonRewrites)
    IR_LEGALIZATION = typed_passes.IRLegalization
except (ImportError, AttributeError):  # a numba of another layout: compile as numba does
    from numba.core.compiler import Compiler as KernelCompiler
else:

    @register_pass(mutates_CFG=False, analysis_only=True)  # as numba's IRLegalization
    class LegalizeWithoutDels(AnalysisPass):
        """numba's IR legalisation (typed_passes.IRLegalization: its checks, then its
        post-processing of the IR), which adds no dels to a function compiled without
        reference counting."""

        _name = "cabiso_legalize_without_dels"

        def __init__(self):
            AnalysisPass.__init__(self)

        def run_pass(self, state):
            if state.flags.nrt:
                check_and_legalize_ir(state.func_ir, flags=state.flags)
            else:  # check_and_legalize_ir, but for its emit_dels
                enforce_no_phis(state.func_ir)
                enforce_no_dels(state.func_ir)
                postproc.PostProcessor(state.func_ir).run(
                    emit_dels=False, extend_lifetimes=state.flags.dbg_extend_lifetimes)
            return True

    class KernelCompiler(CompilerBase):
        """numba's nopython pipeline less :data:`UNUSED_PASSES`, and legalised by
        :class:`LegalizeWithoutDels`; pass it as ``njit(pipeline_class=...)``."""

        def define_pipelines(self):
            default = DefaultPassBuilder.define_nopython_pipeline(self.state)
            pipeline = PassManager("cabiso_kernel")
            for pass_class, description in default.passes:
                if pass_class is IR_LEGALIZATION:
                    pipeline.add_pass(LegalizeWithoutDels, description)
                elif pass_class not in UNUSED_PASSES:
                    pipeline.add_pass(pass_class, description)
            pipeline.finalize()
            return [pipeline]
