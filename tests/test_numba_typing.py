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
