"""Former home of the literate helpers, now :mod:`mdof.report.literate` (kept importable).

``import mdof.literate`` gives the very module :mod:`mdof.report.literate`, not a copy, so there
is one place of truth; new code imports ``mdof.report.literate``.
"""
import sys

from mdof.report import literate as _literate

sys.modules[__name__] = _literate
