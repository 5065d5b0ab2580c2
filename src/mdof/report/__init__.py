"""The report: literate sources executed into a bilingual MkDocs site, one module per stage.

* :mod:`~mdof.report.literate` -- the helpers the sources call (``md``, ``say``, ``figure`` …) and
  the source↔builder contract (environment variables, figure placeholder);
* :mod:`~mdof.report.narration` -- the narration every system's sources share (its words are in
  the catalogues ``mdof/i18n/<lang>/report.yaml``);
* :mod:`~mdof.report.sources` -- finding and reading the sources, turning outputs into pages;
* :mod:`~mdof.report.execute` -- running the sources in Jupyter kernels (nbclient);
* :mod:`~mdof.report.cache` -- what a result depends on, and the cache of results;
* :mod:`~mdof.report.site` -- staging ``build/docs``, the print page, mkdocs, the swap of ``site/``;
* :mod:`~mdof.report.hooks` -- the MkDocs hooks ``mkdocs.yml`` names (post-build fixes);
* :mod:`~mdof.report.build` -- the stages in order and the command line ``tools/build_report.py``.

The languages are those of :mod:`mdof.i18n`, everywhere.
"""
