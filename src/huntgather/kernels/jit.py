"""How the kernels are compiled.

Everything is float64 without fast-math, so results agree with numpy to 1e-9 and are the same
on every machine, and the machine code is cached on disk next to these files.

Two rules keep the hot loops fast. Kernels (called from Python) hold numba's reference counting
(NRT), which allocating arrays needs; helpers (called only from compiled code) are compiled
without it, since it would otherwise touch the count of every array argument on every call,
the dominant cost of a step. And a helper that passes a world's many arrays on to others is
inlined into its caller, so that they are not copied into each call. A helper must therefore
not allocate, and must not hand a new view to a kernel (see sensing.world_row).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

from numba import njit

_F = TypeVar("_F", bound=Callable[..., Any])


def _compiler(**options: Any) -> Callable[[_F], _F]:
    """The njit decorator with these options, typed as keeping the function's signature.

    A dispatcher is called with its function's arguments, so a kernel's annotations check its
    Python callers. (``_nrt`` and the wrapper options are numba's own, outside its typed
    interface.)
    """
    return cast(Callable[[_F], _F], njit(**options))


#: Entry points, called from Python (and from other kernels).
kernel = _compiler(cache=True, fastmath=False, no_cfunc_wrapper=True)

#: Whole loops called from Python, without the GIL (so that threads can share a batch) and
#: without reference counting: like helpers they must not allocate, so their Python callers
#: hand them working arrays. A kernel wrapped around such a loop would have LLVM optimise and
#: emit the loop's code again, doubling its compile time.
loop = _compiler(cache=True, fastmath=False, nogil=True, _nrt=False, no_cfunc_wrapper=True)

#: Helpers, without reference counting and without wrappers for Python.
helper = _compiler(
    cache=True, fastmath=False, _nrt=False, no_cpython_wrapper=True, no_cfunc_wrapper=True
)

#: Helpers compiled into their callers' code (numba IR inlining): those called in every step
#: with a world's arrays.
inlined = _compiler(
    cache=True,
    fastmath=False,
    _nrt=False,
    no_cpython_wrapper=True,
    no_cfunc_wrapper=True,
    inline="always",
)
