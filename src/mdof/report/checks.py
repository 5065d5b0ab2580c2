"""The report's correctness checks: a page is published only when what it claims holds.

A literate source states a claim (the two routes agree, the modal response matches the
integration, the printed result matches the derived one where no note explains it) with
:func:`require`. Unlike ``assert`` it is not dropped by ``python -O``, and when the claim fails it
stops the build with a sentence naming the system, the check and what disagreed, not a bare
number.

    >>> require(True, system="sistema_1", check="modal vs integrated free response")
    >>> require(False, system="sistema_1", check="modal vs integrated free response",
    ...         detail="largest difference 0.3 m, allowed 1e-06 m")
    Traceback (most recent call last):
      ...
    mdof.report.checks.CheckFailed: sistema_1: modal vs integrated free response failed: largest difference 0.3 m, allowed 1e-06 m
"""
from __future__ import annotations


class CheckFailed(RuntimeError):
    """A claim of a page that does not hold: ``system``, ``check`` (what was compared) and
    ``detail`` (by how much, or which items)."""

    def __init__(self, system: str, check: str, detail: str = ""):
        self.system, self.check, self.detail = system, check, detail
        super().__init__(f"{system}: {check} failed" + (f": {detail}" if detail else ""))


def require(condition: object, *, system: str, check: str, detail: str = "") -> None:
    """Raise :class:`CheckFailed` unless ``condition`` holds."""
    if not condition:
        raise CheckFailed(system, check, detail)
