"""How the builder talks to the user: one failure, one message (:class:`BuildError`); progress
lines prefixed ``report:`` (:func:`say`); paths shown relative to the current folder (:func:`rel`).
"""
from __future__ import annotations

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
