"""Faster numba type inference while the kernel compiles: :func:`memoized_typing`.

numba types every operation of a function (``a * b``, ``abs(x)``, ``min(h, hmax)``) by
trying the templates registered for its function in turn: NumPy's ufunc rules, the
``@overload`` templates, then the builtin signatures. It keeps no record of the answer,
so the kernel's ~3500 operations, on some 140 distinct (function, argument types)
pairs, repeat the search each time: about 1.1 s of a 4.9 s cold compile of the 1-D
kernel. Within :func:`memoized_typing` the answer of each pair is looked up after its
first search. The answer depends on the function and the argument types only (literal
values included, as they are part of the types), so the compiled code is the same.
Calls of compiled functions (dispatchers) and methods are typed as before.

It replaces a method of numba's internals for the duration of the block; where a numba
version has no such method, or one that takes other arguments, the block changes nothing.
"""

from __future__ import annotations

import inspect
import threading
from contextlib import contextmanager, nullcontext

try:
    from numba.core.types.functions import BaseFunction
except ImportError:  # a numba of another layout: type as numba does
    BaseFunction = None



def takes_call_type_arguments(method) -> bool:
    """Whether ``method`` has the arguments of the numba method this module stands in
    for, (self, context, args, kws)."""
    try:
        names = list(inspect.signature(method).parameters)
    except (TypeError, ValueError):
        return False
    return names == ["self", "context", "args", "kws"]


_search = getattr(BaseFunction, "get_call_type", None)
if _search is not None and not takes_call_type_arguments(_search):
    _search = None
_lock = threading.Lock()
_users = 0
_known: dict = {}


def _memoized_call_type(self, context, args, kws):
    """BaseFunction.get_call_type, looked up after its first answer (no keywords)."""
    if kws:
        return _search(self, context, args, kws)
    key = (self, context, args)
    sig = _known.get(key)
    if sig is None:
        sig = _known[key] = _search(self, context, args, kws)
    return sig


@contextmanager
def memoized_typing():
    """Remember numba's typing of each (function, argument types) within the block.

    Re-entrant and thread-safe: the lookup is installed by the first thread to enter
    and removed, with what it remembered, when the last one leaves.
    """
    global _users
    if _search is None:
        yield
        return
    with _lock:
        if _users == 0:
            BaseFunction.get_call_type = _memoized_call_type
        _users += 1
    try:
        yield
    finally:
        with _lock:
            _users -= 1
            if _users == 0:
                BaseFunction.get_call_type = _search
                _known.clear()


def compiling(dispatcher):
    """:func:`memoized_typing` if ``dispatcher`` (a numba function) has not been compiled
    or loaded in this process yet, so its first call compiles or loads it; else nothing.
    Anything else (a stand-in that times the kernel, as benchmarks/bench_speed.py puts)
    counts as compiled."""
    return memoized_typing() if not getattr(dispatcher, "signatures", True) \
        else nullcontext()
