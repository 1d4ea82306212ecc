"""The typing memo used while the kernel compiles: same types, installed only inside."""

import threading

import numpy as np
from numba import njit
from numba.core.types.functions import BaseFunction

from cabiso.integrate import numba_typing
from cabiso.integrate.numba_typing import memoized_typing


def _source(x, n):
    acc = 0.0
    for i in range(n):
        acc += abs(x * i - 1.5) + min(x, 2.0) ** 2
    return acc, np.sin(x) * n


def test_same_types_and_result_as_numba_alone():
    plain = njit(_source)
    memo = njit(_source)
    expected = plain(0.7, 9)
    with memoized_typing():
        got = memo(0.7, 9)
        assert numba_typing._known  # it remembered the operations it typed
    assert plain.nopython_signatures == memo.nopython_signatures
    assert plain.overloads[plain.signatures[0]].type_annotation.typemap == \
        memo.overloads[memo.signatures[0]].type_annotation.typemap
    assert got == expected


def test_installed_only_inside_and_reentrant():
    search = BaseFunction.get_call_type
    with memoized_typing():
        assert BaseFunction.get_call_type is not search
        with memoized_typing():
            pass
        assert BaseFunction.get_call_type is not search  # still inside the outer block
    assert BaseFunction.get_call_type is search
    assert not numba_typing._known


def test_threads_leave_numba_as_it_was():
    search = BaseFunction.get_call_type
    inside = threading.Barrier(4)

    def enter():
        with memoized_typing():
            inside.wait()

    threads = [threading.Thread(target=enter) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert BaseFunction.get_call_type is search


def test_a_numba_method_of_other_arguments_is_left_alone():
    assert numba_typing.takes_call_type_arguments(BaseFunction.get_call_type)
    assert not numba_typing.takes_call_type_arguments(lambda self, context, args: None)
    assert not numba_typing.takes_call_type_arguments(
        lambda self, context, args, kws, depth: None)


def test_compiling_only_before_the_first_compile():
    fresh = njit(_source)
    assert isinstance(numba_typing.compiling(fresh), type(memoized_typing()))
    fresh(0.5, 2)
    with numba_typing.compiling(fresh):
        assert BaseFunction.get_call_type is numba_typing._search  # nothing installed
    with numba_typing.compiling(lambda: None):  # a stand-in counts as compiled
        assert BaseFunction.get_call_type is numba_typing._search
