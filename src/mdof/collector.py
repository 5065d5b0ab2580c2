"""Python's cyclic garbage collector, paused for a block of work that makes many objects and
no garbage cycles: the engine's steps and the drawing of a figure.

Every few hundred allocations start a young collection, and as the new objects live on, now and
then a full one, which walks every object the process holds. A step of the engine makes tens of
thousands of SymPy expressions that all live on (a 1000-mass chain: its reading, each route's
rows, the agreement, the linearisation); drawing a figure makes as many artists, transforms and
paths, in a report's kernel that holds the whole derivation (some 170 000 SymPy and NumPy
objects). The full collections they start free almost nothing: on the 1000-mass chain of
``make bench`` three of them were 0.3 s of its 2.4 s of CPU, and a page's figures started two or
three of about 0.1 s each, a sixth of their time.

Within :func:`paused_collector` no collection starts. Reference counting still frees what it
frees; only the search for cycles waits, and the few a block makes are freed by the first young
collection after it. Nothing computed depends on it: the same expressions, the same bytes.

    >>> import gc
    >>> with paused_collector():
    ...     gc.isenabled()
    False
    >>> gc.isenabled()
    True
"""
from __future__ import annotations

import contextlib
import gc


@contextlib.contextmanager
def paused_collector():
    """Within: Python's cyclic garbage collector does not run (it is put back as it was after).
    Also a decorator: ``@paused_collector()`` runs each call of a function within one."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()
