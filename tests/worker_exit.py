"""How a pytest-xdist worker leaves: at once, without freeing its heap object by object (SymPy's
caches, the derivations, the figures drawn). Its run is over, and the freeing was 2.4 s at the
end of ``make test-fast``, which the controller waits for. Installed by tests/conftest.py as it
is imported, so that :func:`exit_at_once` is registered at exit before any module the tests
import registers its own: those run first; logging's, registered before, is run here
(tests/test_suite.py)."""
from __future__ import annotations

import atexit
import logging
import os
import sys


def exit_at_once():
    """Flush logging and the standard streams, and end the process with status 0."""
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def install():
    """In a pytest-xdist worker, :func:`exit_at_once` at exit; elsewhere nothing (a run in one
    process ends with pytest's exit status)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        atexit.register(exit_at_once)
