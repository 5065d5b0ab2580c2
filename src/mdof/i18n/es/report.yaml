# The words of the shared narration (src/mdof/report/narration.py), by name. Each text is a
# str.format template: {name} is a value the narration fills in, a literal brace is {{ or }}.
# The same keys in every language (tests/test_i18n.py).

# -- the model
schematic_caption: 'Esquema de {title} en su posición de equilibrio.'
parameters_heading: '**Parámetros**'
coordinates_heading: '**Coordenadas generalizadas** (medidas desde el equilibrio estático)'
head_symbol: 'símbolo'
head_meaning: 'significado'
head_coordinate: 'coordenada'

# -- free-body diagrams
fbd_caption: 'Diagramas de cuerpo libre en un instante arbitrario: fuerzas externas (reacciones en otro color) y, para los cuerpos rígidos, fuerzas efectivas.'
kind_spring: 'resorte'
kind_damper: 'amortiguador'
kind_weight: 'peso'
kind_applied: 'fuerza aplicada'
kind_moment: 'par aplicado'
kind_reaction: 'reacción'
forces_intro: 'Fuerzas sobre el cuerpo (la flecha indica el sentido cuando la magnitud es positiva; un resorte estirado tira de cada extremo hacia el otro):'
head_force: 'fuerza'
head_magnitude: 'magnitud'
head_sense: 'sentido'
pivot_note: 'Como la barra gira alrededor del pasador fijo ${pivot}$, los momentos se toman respecto de él: las reacciones del pasador no aparecen y $I_{{{pivot}}} = I_G + m d^2$.'
reactions_heading: 'Eliminación de las reacciones'
reactions_intro: 'Cada reacción se despeja de la ecuación más sencilla que la contiene y se sustituye en las demás:'
head_reaction: 'reacción'
head_from_equation: 'de la ecuación'
head_value: 'valor'
equations_intro: 'Quedan las ecuaciones de movimiento, una por coordenada:'
fbd_linearised: 'Linealizadas alrededor del equilibrio ($q = 0$) y en forma matricial:'

# -- Lagrange's equations
energies_with_dissipation: 'Energía cinética, energía potencial (desde el equilibrio) y función de disipación en un instante arbitrario:'
energies_without_dissipation: 'Energía cinética y energía potencial (desde el equilibrio) en un instante arbitrario; sin amortiguadores no hay función de disipación:'
lagrangian_intro: 'El lagrangiano es $L = T - V$. Para cada coordenada:'
coordinate_title: '**Coordenada** ${coordinate}$'
lagrange_linearised: 'Linealizadas alrededor del equilibrio y en forma matricial (matrices simétricas):'

# -- agreement of the two routes (check_*: the engine's names of its checks, translated)
check_numeric: 'aceleraciones en el punto numérico'
check_expand: 'M y f idénticas tras expand (T = I)'
check_combination: 'cada fila del DCL es combinación de las de Lagrange (prueba exacta por determinantes)'
agreement_heading: 'Concordancia de los dos métodos'
agreement_intro: 'Las dos rutas dan las mismas aceleraciones. Comprobaciones, de la más barata a la exacta:'
head_check: 'comprobación'
identity_note: 'Cada ecuación del diagrama de cuerpo libre es exactamente la ecuación de Lagrange de su coordenada: $T = I$.'
combination_note: 'Las ecuaciones del diagrama de cuerpo libre son combinaciones de las de Lagrange, $\mathbf{{M}}_\text{{DCL}} = T\,\mathbf{{M}}_\text{{Lag}}$; en el equilibrio'

# -- results
values_intro: 'Valores numéricos usados (SI):'
head_parameter: 'parámetro'
characteristic_equation: 'Ecuación característica $\det(\mathbf{{K}} - \omega^2 \mathbf{{M}}) = 0$:'
head_mode: 'modo'
modes_intro: 'Frecuencias naturales y formas modales (componente mayor = 1):'
modes_caption: 'Formas modales.'
legend_modal: 'superposición modal'
free_response_caption: 'Vibración libre desde ${initial}$ y velocidades nulas: superposición modal (línea) y integración numérica (marcas); diferencia máxima {difference:.1e}.'
forced_note: 'Fuerza armónica añadida para esta figura: $F_0 \cos \omega t$ con $F_0 = 1$ N sobre {coordinate}.'
frequency_response_caption: 'Respuesta en frecuencia (amplitudes estacionarias, sin amortiguamiento). {note}'

# -- printed versus derived
status_equal: 'coincide'
status_multiple: 'coincide (múltiplo {factor})'
status_combination: 'combinación de filas'
status_differs: 'no coincide'
head_equation: 'ecuación'
head_printed: 'impreso en el capítulo'
head_derived: 'derivado por el motor'
head_result: 'resultado'
printed_heading: 'Impreso frente a derivado'
printed_intro: 'Lo que el capítulo imprime está transcrito como datos en esta fuente; la tabla se calcula al construir el informe (las ecuaciones se comparan como «lado izquierdo − lado derecho», admitiendo un factor constante):'

# -- influence coefficients
influence_note: 'La matriz de rigidez de los coeficientes de influencia es idéntica a la de Lagrange (y a la del diagrama de cuerpo libre), y $\mathbf{{A}}\mathbf{{K}} = \mathbf{{I}}$: comprobado al construir esta página.'
