# The words of the chapters generated from a model file alone (src/mdof/report/chapter.py,
# src/mdof/report/systems.py), of the downloads and of the navigation, by name. Each text is a
# str.format template; the same keys in every language (tests/test_i18n.py).

# -- the navigation (built from the model files by src/mdof/report/systems.py)
nav_intro: 'Introducción'
nav_fbd: 'Método del diagrama de cuerpo libre'
nav_lagrange: 'Método de las ecuaciones de Lagrange'
nav_procedure: 'Procedimiento'
nav_comparison: 'Comparación de los métodos'
nav_results: 'Resultados'
nav_summary: 'Resumen'
nav_examples: 'Ejemplos del capítulo'
nav_about: 'Cómo se hizo este informe'
nav_checks: 'Las comprobaciones de la concordancia, sistema por sistema'

# -- a generated chapter
fbd_title: '{title} — diagrama de cuerpo libre'
fbd_intro: 'Cada ecuación que sigue se obtiene del modelo del sistema descrito a continuación; ninguna se escribió a mano.'
lagrange_title: '{title} — ecuaciones de Lagrange'
lagrange_intro: 'El mismo modelo ([descripción y esquema]({fbd})), ahora por energías.'
fbd_heading: '## Diagramas de cuerpo libre'
results_title: '{title}: resultados'
page_pending: 'Esta página se está calculando; se recargará sola en unos segundos.'
results_intro: 'Análisis lineal con los valores numéricos del modelo: frecuencias naturales, formas modales, vibración libre y respuesta en frecuencia.'
units_line: 'Unidades SI: {units}.'
no_analysis: |-
  !!! tip "Faltan los valores numéricos"
      Las dos derivaciones y su concordancia no necesitan números; las frecuencias naturales, los modos y las respuestas sí. Añada al archivo `derivations/systems/{file}` una sección `analysis:` con el valor y la unidad SI de cada parámetro, el estado inicial, la fuerza que quiere estudiar y la duración, por ejemplo:

      ```yaml
      {example}
      ```

      y vuelva a construir el informe (`make report`).
harmonic_caption: 'Amplitud de la respuesta estacionaria a la fuerza armónica $F_0 \cos \omega t$ con $F_0 = {amplitude}$ {unit} sobre {coordinate}, para $\omega$ entre {low} y {high} rad/s; las líneas verticales son las frecuencias naturales.{axes}'
harmonic_caption_damped: 'Amplitud de la respuesta estacionaria, con el amortiguamiento $\mathbf{{C}}$, a la fuerza armónica $F_0 \cos \omega t$ con $F_0 = {amplitude}$ {unit} sobre {coordinate}, para $\omega$ entre {low} y {high} rad/s; las líneas verticales son las frecuencias naturales sin amortiguamiento.{axes}'
harmonic_law_caption: 'Amplitud de la respuesta estacionaria a la fuerza armónica $F_0(\omega) \cos \omega t$ con $F_0(\omega) = {law}$ {unit} sobre {coordinate}, una amplitud que depende de la frecuencia de excitación (como la fuerza centrífuga de un desbalance rotatorio, $m e\,\omega^2$), para $\omega$ entre {low} y {high} rad/s; las líneas verticales son las frecuencias naturales.{axes}'
harmonic_law_caption_damped: 'Amplitud de la respuesta estacionaria, con el amortiguamiento $\mathbf{{C}}$, a la fuerza armónica $F_0(\omega) \cos \omega t$ con $F_0(\omega) = {law}$ {unit} sobre {coordinate}, una amplitud que depende de la frecuencia de excitación (como la fuerza centrífuga de un desbalance rotatorio, $m e\,\omega^2$), para $\omega$ entre {low} y {high} rad/s; las líneas verticales son las frecuencias naturales sin amortiguamiento.{axes}'
base_caption: 'Transmisibilidad del movimiento de la base: el punto {point} del suelo se mueve $Y \cos \omega t$ con $Y = {amplitude}$ m (la entrada {input}), y cada coordenada responde con una amplitud estacionaria $X$. Se dibuja $|X/Y|$ contra $r = \omega/\omega_1$ ($\omega_1 = {omega1}$ rad/s), para $\omega$ entre {low} y {high} rad/s, de las ecuaciones lineales con los coeficientes de {input} y {rate} en el vector de fuerzas; las líneas verticales son las frecuencias naturales. Mayor amplitud: {peaks}.{axes}'
base_caption_damped: 'Transmisibilidad del movimiento de la base, con el amortiguamiento $\mathbf{{C}}$: el punto {point} del suelo se mueve $Y \cos \omega t$ con $Y = {amplitude}$ m (la entrada {input}), y cada coordenada responde con una amplitud estacionaria $X$. Se dibuja $|X/Y|$ contra $r = \omega/\omega_1$ ($\omega_1 = {omega1}$ rad/s), para $\omega$ entre {low} y {high} rad/s, de las ecuaciones lineales con los coeficientes de {input} y {rate} en el vector de fuerzas; las líneas verticales son las frecuencias naturales sin amortiguamiento. Mayor amplitud: {peaks}.{axes}'
base_peak: '{coordinate}, ${amplitude}$ {unit} a $\omega = {frequency}$ rad/s'
signal_caption: 'Respuesta a la fuerza $F(t) = {force}$ sobre {coordinate}, desde ${initial}$ y velocidades nulas (integración numérica).{axes}'
legend_forced: 'forzada'
harmonic_intro: 'La fuerza armónica del análisis actúa sobre {coordinate}: la figura {figure} da la amplitud de la respuesta estacionaria de cada coordenada en cada frecuencia de la banda pedida.'
signal_intro: 'La figura {figure} muestra la respuesta a la fuerza $F(t)$ del análisis, obtenida por integración numérica de las ecuaciones lineales.'
base_intro: 'Con la base en movimiento, la figura {figure} da la transmisibilidad de cada coordenada: qué parte de la amplitud del suelo le llega en cada frecuencia.'

# -- downloads
downloads_title: 'Archivos de este sistema'
downloads_intro: 'Este sistema en archivos que se ejecutan en Jupyter con el paquete `mdof` instalado:'
download_model: 'el modelo'
download_source: 'el documento fuente de esta página (Jupytext), con su texto y su código'
download_notebook: 'el cuaderno ejecutado'
download_bundle: 'los tres juntos, listos para ejecutar'

# -- the cover of the print page (mkdocs.yml, extra.report; src/mdof/report/site.py)
cover_professor: 'Profesor: {name}'
cover_date: '{day} de {month} de {year}'
cover_months: 'enero febrero marzo abril mayo junio julio agosto septiembre octubre noviembre diciembre'

# -- the print page (src/mdof/report/site.py) and the PDF (tools/make_pdf.py)
print_contents: 'Índice'
print_chapter: '{label}. {title}'
print_appendix: 'Anexo {label}. {title}'
print_section_ref: 'sección {number}'
print_page_ref: 'p. {page}'
