# The report site. Build it with `make report` (tools/build_report.py), not with `mkdocs` directly:
# the builder generates the pages of the derivations into build/docs first.
#
# The languages are declared once, in src/mdof/i18n/<code>/language.yaml (name, order, titles,
# the translations of the navigation). The `!!python/name:` tags below are resolved by MkDocs'
# own YAML loader when it reads this file (see src/mdof/report/hooks.py for why not a hook).
site_name: !!python/name:mdof.report.hooks.SITE_NAME
site_description: !!python/name:mdof.report.hooks.SITE_DESCRIPTION
docs_dir: build/docs   # staged by tools/build_report.py from docs/ plus the generated pages
site_dir: site
use_directory_urls: false   # the site also works opened from disk (file://)
strict: true

theme:
  name: material
  language: !!python/name:mdof.report.hooks.DEFAULT
  font: false   # no Google Fonts: nothing is fetched from outside when a page is read
  features:
    - navigation.sections
    - navigation.footer
    - navigation.top
    - toc.follow
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      accent: indigo

extra:
  generator: false
  # Opened from disk (file://) the search runs its worker in an iframe through this shim, which
  # Material's offline plugin (below) would otherwise load from unpkg.com: a copy is served from
  # the site itself (version, licence and how to update it beside the file, in SOURCE.txt).
  polyfills:
    - assets/javascripts/iframe-worker/shim.js
  # The report's cover (the first sheet of `make pdf`): the course, the student, the professor
  # and the date. Each field is one text for every language (`author: "Ana Pérez Soto"`) or one
  # per language (`es: …` / `en: …`); a field left out (as the student, the professor and the date
  # are below, commented) is left off the cover. The date is written year-month-day and printed
  # as a date of each language ("13 de junio de 2025", "13 June 2025"): what is written here,
  # never the clock's, so that two builds give the same bytes.
  report:
    course:
      es: "Vibraciones mecánicas — Trabajo de vibraciones"
      en: "Mechanical vibrations — Vibrations assignment"
    # author: "Nombre y apellidos del estudiante"
    # professor: "Nombre del profesor"
    # date: 2025-06-13

extra_css:
  - assets/stylesheets/report.css
extra_javascript:
  - assets/javascripts/mathjax-config.js
  - assets/javascripts/mathjax/tex-svg.js   # MathJax 4, vendored: docs/assets/javascripts/mathjax/SOURCE.txt

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true

validation:
  nav:
    omitted_files: info
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn

# Post-build fixes (the sitemap copied into each page folder): src/mdof/report/hooks.py, named
# through the package so that a configuration inheriting this one finds it from any folder.
hooks:
  - !!python/name:mdof.report.hooks.__file__
  # Each language's search finds its own pages: the index split per language after the build
  # (search_index.json, and search_index.js for the offline plugin).
  - !!python/name:mdof.report.search_split.__file__

plugins:
  - search
  - i18n:
      docs_structure: suffix
      reconfigure_material: true
      reconfigure_search: true
      languages: !!python/name:mdof.report.hooks.I18N_LANGUAGES
  # A figure opens at the size of the screen, to zoom and drag, when tapped or clicked (its script
  # and style are copied into the site: nothing is fetched from outside, from disk too). A
  # complement to the figures' own sizes (each word 9 px or more as the page shows it, issue 19),
  # not instead of them. A figure drawn in two arrangements (wide and narrow) shows both, one after
  # the other.
  - glightbox:
      touchNavigation: true
      loop: false
      effect: zoom
      zoomable: true
      draggable: true
      auto_caption: false
  # Search from disk: pages load search/search_index.js (the index as a script) when opened as
  # file://, where no JSON can be fetched; mdof.report.search_split writes one per language.
  - offline

# No `nav:` here: the builder makes the navigation of every language from the systems it finds
# (derivations/systems/*.yaml, src/mdof/report/systems.py: the assigned systems first, then the
# chapter's examples, then the others alphabetically) and the fixed titles of
# src/mdof/i18n/<lang>/chapter.yaml. A `nav:` written here (or in a configuration that inherits
# this one) replaces it.
