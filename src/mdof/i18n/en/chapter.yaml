# The words of the chapters generated from a model file alone (src/mdof/report/chapter.py,
# src/mdof/report/systems.py), of the downloads and of the navigation, by name. Each text is a
# str.format template; the same keys in every language (tests/test_i18n.py).

# -- the navigation (built from the model files by src/mdof/report/systems.py)
nav_intro: 'Introduction'
nav_fbd: 'Free-body diagram method'
nav_lagrange: "Lagrange's equations method"
nav_procedure: 'Procedure'
nav_comparison: 'Comparison of the methods'
nav_results: 'Results'
nav_summary: 'Summary'
nav_examples: 'Chapter examples'
nav_about: 'How this report was made'
nav_checks: 'The agreement checks, system by system'

# -- a generated chapter
fbd_title: '{title} — free-body diagrams'
fbd_intro: 'Every equation that follows is derived from the model of the system described below; none was typed by hand.'
lagrange_title: "{title} — Lagrange's equations"
lagrange_intro: 'The same model ([description and sketch]({fbd})), now by energies.'
fbd_heading: '## Free-body diagrams'
results_title: '{title}: results'
page_pending: 'This page is being computed; it reloads by itself in a few seconds.'
results_intro: 'Linear analysis with the numeric values of the model: natural frequencies, mode shapes, free vibration and frequency response.'
units_line: 'SI units: {units}.'
no_analysis: |-
  !!! tip "The numeric values are missing"
      The two derivations and their agreement need no numbers; the natural frequencies, the modes and the responses do. Add to the file `derivations/systems/{file}` an `analysis:` section with the value and SI unit of every parameter, the initial state, the force to study and the duration, for example:

      ```yaml
      {example}
      ```

      and build the report again (`make report`).
harmonic_caption: 'Steady-state amplitude under the harmonic force $F_0 \cos \omega t$ with $F_0 = {amplitude}$ {unit} on {coordinate}, for $\omega$ from {low} to {high} rad/s; the vertical lines are the natural frequencies.{axes}'
harmonic_caption_damped: 'Steady-state amplitude, with the damping $\mathbf{{C}}$, under the harmonic force $F_0 \cos \omega t$ with $F_0 = {amplitude}$ {unit} on {coordinate}, for $\omega$ from {low} to {high} rad/s; the vertical lines are the undamped natural frequencies.{axes}'
harmonic_law_caption: 'Steady-state amplitude under the harmonic force $F_0(\omega) \cos \omega t$ with $F_0(\omega) = {law}$ {unit} on {coordinate}, an amplitude that depends on the forcing frequency (as the centrifugal force of a rotating unbalance, $m e\,\omega^2$, does), for $\omega$ from {low} to {high} rad/s; the vertical lines are the natural frequencies.{axes}'
harmonic_law_caption_damped: 'Steady-state amplitude, with the damping $\mathbf{{C}}$, under the harmonic force $F_0(\omega) \cos \omega t$ with $F_0(\omega) = {law}$ {unit} on {coordinate}, an amplitude that depends on the forcing frequency (as the centrifugal force of a rotating unbalance, $m e\,\omega^2$, does), for $\omega$ from {low} to {high} rad/s; the vertical lines are the undamped natural frequencies.{axes}'
base_caption: 'Transmissibility of the base motion: the ground point {point} moves $Y \cos \omega t$ with $Y = {amplitude}$ m (the input {input}), and each coordinate answers with a steady amplitude $X$. Drawn is $|X/Y|$ against $r = \omega/\omega_1$ ($\omega_1 = {omega1}$ rad/s), for $\omega$ from {low} to {high} rad/s, from the linear equations with the coefficients of {input} and {rate} in the force vector; the vertical lines are the natural frequencies. Largest amplitude: {peaks}.{axes}'
base_caption_damped: 'Transmissibility of the base motion, with the damping $\mathbf{{C}}$: the ground point {point} moves $Y \cos \omega t$ with $Y = {amplitude}$ m (the input {input}), and each coordinate answers with a steady amplitude $X$. Drawn is $|X/Y|$ against $r = \omega/\omega_1$ ($\omega_1 = {omega1}$ rad/s), for $\omega$ from {low} to {high} rad/s, from the linear equations with the coefficients of {input} and {rate} in the force vector; the vertical lines are the undamped natural frequencies. Largest amplitude: {peaks}.{axes}'
base_peak: '{coordinate}, ${amplitude}$ {unit} at $\omega = {frequency}$ rad/s'
signal_caption: "Response to the force $F(t) = {force}$ on {coordinate}, from ${initial}$ and zero velocities (numerical integration).{axes}"
legend_forced: 'forced'
harmonic_intro: 'The harmonic force of the analysis acts on {coordinate}: Figure {figure} gives the steady-state amplitude of each coordinate at every frequency of the requested band.'
signal_intro: 'Figure {figure} shows the response to the force $F(t)$ of the analysis, obtained by integrating the linear equations numerically.'
base_intro: 'With the base moving, Figure {figure} gives the transmissibility of each coordinate: how much of the amplitude of the ground reaches it at each frequency.'

# -- downloads
downloads_title: 'Files of this system'
downloads_intro: 'This system as files that run in Jupyter with the package `mdof` installed:'
download_model: 'the model'
download_source: 'the source document of this page (Jupytext), with its text and its code'
download_notebook: 'the executed notebook'
download_bundle: 'all three together, ready to run'

# -- the cover of the print page (mkdocs.yml, extra.report; src/mdof/report/site.py)
cover_professor: 'Professor: {name}'
cover_date: '{day} {month} {year}'
cover_months: 'January February March April May June July August September October November December'

# -- the print page (src/mdof/report/site.py) and the PDF (tools/make_pdf.py)
print_contents: 'Contents'
print_chapter: '{label}. {title}'
print_appendix: 'Appendix {label}. {title}'
print_section_ref: 'section {number}'
print_page_ref: 'p. {page}'
