"""Former home of the shared narration, now :mod:`mdof.report.narration`, which the sources import.

Kept only so that ``import _report`` (tests/test_examples.py) still finds the very same module;
remove it when nothing imports ``_report`` any more.
"""
import sys

from mdof.report import narration as _narration

sys.modules[__name__] = _narration
