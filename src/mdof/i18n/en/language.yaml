name: English
order: 2
site_name: Modeling of n-degree-of-freedom systems
site_description: Equations of motion of lumped systems by free-body diagrams and by Lagrange's equations
# The navigation's titles (mkdocs.yml's nav is in the default language), for the i18n plugin's
# nav_translations.
nav:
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
  Cómo se hizo este informe: How this report was made
