#!/usr/bin/env python3
"""Build the bilingual report site from the literate sources (``make report``).

    .venv/bin/python tools/build_report.py [--sources DIR] [--docs DIR] [--site DIR]
        [--build DIR] [--config FILE] [--figures DIR] [--jobs N] [--force] [--no-strict]
        [--timeout S] [--traceback]

The command line only: the build is :mod:`mdof.report` (stages in :mod:`mdof.report.build`).
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

if __name__ == "__main__":
    from mdof.report.build import main

    sys.exit(main(root=ROOT))
