"""How the builder talks to the user: one failure, one message (:class:`BuildError`); progress
lines prefixed ``report:`` (:func:`say`); paths shown relative to the current folder (:func:`rel`),
that of a model's mistake met in a kernel too (:func:`model_file_from`).
"""
from __future__ import annotations

import os
import re
import sys
from pathlib import Path


class BuildError(Exception):
    """A failure to report to the user as one message (no traceback of the builder).

    ``model``: when a source stopped on a model's mistake, that mistake's message and where the
    source met it, so that several sources stopped by one are said once
    (:func:`mdof.report.execute.said_once`)."""

    def __init__(self, message: str, model: tuple[str, str] | None = None):
        super().__init__(message)
        self.model = model


def say(message: str) -> None:
    # One write per line: parallel jobs must not interleave a message and its newline.
    sys.stdout.write(f"report: {message}\n")
    sys.stdout.flush()


def rel(path: Path) -> str:
    """``path`` relative to the current folder when inside it (for messages)."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


#: The model file a :class:`~mdof.model.ModelError`'s message starts with (``FILE: ...``).
_MODEL_FILE = re.compile(r"[^\s:][^:\n]*\.ya?ml(?=: )")


def model_file_from(message: str, folder: str | Path) -> str:
    """A model's mistake met in a kernel that runs in ``folder`` (the sources folder), its file
    named as :func:`rel` names it, from the current folder (``derivations/systems/x.yaml``, not
    ``systems/x.yaml``). A message whose file is not there is left as it is.

    >>> import tempfile; folder = Path(tempfile.mkdtemp()); (folder / "systems").mkdir()
    >>> _ = (folder / "systems" / "x.yaml").write_text("name: x")
    >>> model_file_from("systems/x.yaml: bodies: the mass matrix is singular", folder).endswith(
    ...     f"{folder.name}/systems/x.yaml: bodies: the mass matrix is singular")
    True
    >>> model_file_from("systems/gone.yaml: bodies: bad", folder)
    'systems/gone.yaml: bodies: bad'
    """
    found = _MODEL_FILE.match(message)
    if found and not os.path.isabs(found.group()) and (Path(folder) / found.group()).is_file():
        return rel(Path(folder) / found.group()) + message[found.end():]
    return message
