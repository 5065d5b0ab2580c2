"""The suite's own machinery where it makes the run cheaper (tests/conftest.py and what it
imports): what it skips must be only what nobody reads."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: A worker's last moments: a module's exit handler, a log record, output left in the buffer,
#: and an object whose finaliser would run when the interpreter frees its heap.
_WORKER = """
import atexit, logging, logging.handlers, sys
from pathlib import Path
import worker_exit
worker_exit.install()
out = Path(sys.argv[1])
held = logging.handlers.MemoryHandler(100, target=logging.FileHandler(out / "log"))   # written when closed
logging.getLogger("probe").addHandler(held)
logging.getLogger("probe").warning("logged at the end")
atexit.register(lambda: (out / "handler").write_text("ran"))
class Freed:
    def __init__(self, path):
        self.path = path
    def __del__(self):
        self.path.write_text("the heap was freed object by object")
kept = Freed(out / "freed")
sys.stdout.write("buffered, never flushed by the probe")
"""


def test_a_worker_leaves_at_once_after_every_exit_handler_with_its_output_written(tmp_path):
    """A pytest-xdist worker ends without freeing its heap (tests/worker_exit.py): the exit
    handlers of the modules the tests import have run, logging and the standard streams are
    flushed, the status is 0, and no finaliser of the heap ran (the time it saves)."""
    env = {**os.environ, "PYTEST_XDIST_WORKER": "gw9", "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), str(ROOT / "tests")])}
    env.pop("PYTHONUNBUFFERED", None)   # the output held in its buffer, as a worker's may be
    result = subprocess.run([sys.executable, "-c", _WORKER, str(tmp_path)], capture_output=True, text=True,
                            cwd=ROOT, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout == "buffered, never flushed by the probe"
    assert (tmp_path / "handler").read_text() == "ran"
    assert "logged at the end" in (tmp_path / "log").read_text()
    assert not (tmp_path / "freed").exists()
