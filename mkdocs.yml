# The report site. Build it with `make report` (tools/build_report.py), not with `mkdocs` directly:
# the builder generates the pages of the derivations into build/docs first.
site_name: Modelación de sistemas de n grados de libertad
site_description: Ecuaciones de movimiento de sistemas discretos por diagramas de cuerpo libre y por Lagrange
docs_dir: build/docs   # staged by tools/build_report.py from docs/ plus the generated pages
site_dir: site
use_directory_urls: false   # the site also works opened from disk (file://)
strict: true

theme:
  name: material
  language: es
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

plugins:
  - search
  - i18n:
      docs_structure: suffix
      reconfigure_material: true
      reconfigure_search: true
      languages:
        - locale: es
          name: Español
          default: true
          build: true
        - locale: en
          name: English
          build: true
          site_name: Modeling of n-degree-of-freedom systems
          site_description: Equations of motion of lumped systems by free-body diagrams and by Lagrange's equations
          nav_translations:
            Introducción: Introduction
            Método del diagrama de cuerpo libre: Free-body diagram method
            Método de las ecuaciones de Lagrange: Lagrange's equations method
            Procedimiento: Procedure
            Sistema 1: System 1
            Sistema 2: System 2
            Comparación de los métodos: Comparison of the methods
            Resultados: Results
            Resumen: Summary
            Ejemplos del capítulo: Chapter examples
            Ejemplos 7.1 y 7.4: Examples 7.1 and 7.4
            Ejemplos 7.2 y 7.5: Examples 7.2 and 7.5
            Ejemplos 7.3 y 7.6: Examples 7.3 and 7.6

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
