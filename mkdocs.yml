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
  # The report's cover (the first sheet of `make pdf`): edit these lines, one value per language.
  # The date is what is written here, never the clock's, so that two builds give the same bytes.
  report:
    course:
      es: "Vibraciones mecánicas — Trabajo de vibraciones"
      en: "Mechanical vibrations — Vibrations assignment"
    author:
      es: "Nombre del estudiante"
      en: "Student's name"
    professor:
      es: "Profesor: nombre del profesor"
      en: "Professor: professor's name"
    date:
      es: "2025"
      en: "2025"

extra_css:
  - assets/stylesheets/report.css
extra_javascript:
  - assets/javascripts/mathjax-config.js
  - assets/javascripts/mathjax/tex-svg.js   # copied from django-static-mathjax by the builder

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
  # Each language's search finds its own pages: the index split per language after the build.
  - !!python/name:mdof.report.search_split.__file__

plugins:
  - search
  - i18n:
      docs_structure: suffix
      reconfigure_material: true
      reconfigure_search: true
      languages: !!python/name:mdof.report.hooks.I18N_LANGUAGES

nav:
  - Introducción: index.md
  - Método del diagrama de cuerpo libre:
      - Procedimiento: fbd/index.md
      - Sistema 1: fbd/sistema_1.md
      - Sistema 2: fbd/sistema_2.md
  - Método de las ecuaciones de Lagrange:
      - Procedimiento: lagrange/index.md
      - Sistema 1: lagrange/sistema_1.md
      - Sistema 2: lagrange/sistema_2.md
  - Comparación de los métodos: comparison.md
  - Resultados:
      - Resumen: results/index.md
      - Sistema 1: results/sistema_1.md
      - Sistema 2: results/sistema_2.md
  - Ejemplos del capítulo:
      - Ejemplos 7.1 y 7.4: examples/example_7_1.md
      - Ejemplos 7.2 y 7.5: examples/example_7_2.md
      - Ejemplos 7.3 y 7.6: examples/example_7_3.md
  - Cómo se hizo este informe: about.md
