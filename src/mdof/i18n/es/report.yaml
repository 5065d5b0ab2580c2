# The words of the shared narration (src/mdof/report/narration.py), by name. Each text is a
# str.format template: {name} is a value the narration fills in, a literal brace is {{ or }}.
# The same keys in every language (tests/test_i18n.py).

# -- numbering (mdof.report.numbering): a figure's caption starts with its number
figure_label: 'Figura {n}.'

# -- the model
schematic_caption: '{title}: esquema en la posición de equilibrio.'
parameters_heading: '**Parámetros** del esquema (figura {figure})'
coordinates_heading: '**Coordenadas generalizadas** (medidas desde el equilibrio estático)'
head_symbol: 'símbolo'
head_meaning: 'significado'
head_unit: 'unidad SI'
head_coordinate: 'coordenada'

# -- free-body diagrams
fbd_caption: 'Diagramas de cuerpo libre en un instante arbitrario: fuerzas externas (reacciones en otro color) y, para los cuerpos rígidos, fuerzas efectivas.'
kind_spring: 'resorte'
kind_damper: 'amortiguador'
kind_weight: 'peso'
kind_applied: 'fuerza aplicada'
kind_moment: 'par aplicado'
kind_reaction: 'reacción'
forces_intro: 'Fuerzas sobre el cuerpo, como en la figura {figure} (la flecha indica el sentido cuando la magnitud es positiva; un resorte estirado tira de cada extremo hacia el otro):'
forces_intro_again: 'Fuerzas sobre el cuerpo (figura {figure}):'
head_force: 'fuerza'
head_magnitude: 'magnitud'
head_sense: 'sentido'
pivot_note: 'Como la barra gira alrededor del pasador fijo ${pivot}$, los momentos se toman respecto de él: las reacciones del pasador no aparecen y, por el teorema de los ejes paralelos, $I_{{{pivot}}} = I_G + m d^2$, con $d$ la distancia de $G$ a ${pivot}$.'
reactions_heading: 'Eliminación de las reacciones'
reactions_intro: 'Cada reacción se despeja de la ecuación más sencilla que la contiene y se sustituye en las demás:'
head_reaction: 'reacción'
head_from_equation: 'de la ecuación'
head_value: 'valor'
reactions_values: 'Sus valores:'
equations_intro: 'Al sustituir las reacciones en {balances} quedan las ecuaciones de movimiento, una por coordenada:'
matrix_form_linear: 'Las ecuaciones {equations} ya son lineales; en forma matricial{note}:'
matrix_form_linearised: 'Las ecuaciones {equations} en forma matricial{note}:'
fbd_not_symmetric: '(las matrices no son simétricas: cada ecuación del diagrama de cuerpo libre es una combinación de las de Lagrange, véase la concordancia de los dos métodos)'

# -- Lagrange's equations
pivot_inertia_intro: 'La barra gira alrededor del pasador fijo ${pivot}$. Su momento de inercia respecto de ${pivot}$, por el teorema de los ejes paralelos ($d$ es la distancia de $G$ a ${pivot}$):'
energies_with_dissipation: 'Energía cinética, energía potencial (desde el equilibrio) y función de disipación en un instante arbitrario:'
energies_without_dissipation: 'Energía cinética y energía potencial (desde el equilibrio) en un instante arbitrario; sin amortiguadores no hay función de disipación:'
lagrangian_intro: 'El lagrangiano es $\mathcal{{L}} = T - V${note}. La ecuación de Lagrange de cada coordenada $q_i$ es'
lagrangian_not_length: ' (letra caligráfica, para no confundirlo con la longitud $L$)'
generalized_forces_note: 'donde $Q_i$ es la fuerza generalizada de las fuerzas que no derivan de {functions}: su trabajo virtual por unidad de $\delta q_i$.'
from_potential: '$V$'
from_potential_or_dissipation: '$V$ ni de $D$'
coordinate_title: '**Coordenada** ${coordinate}$: los términos de {general} y la ecuación que resulta'
lagrange_symmetric: '(matrices simétricas)'
equivalent_shaft: '**Eje equivalente.** Referido al eje que gira la coordenada ${coordinate}$ (el de {gear}), el par de engranajes equivale a un solo disco sobre un solo eje: la matriz de masa de una coordenada es la inercia equivalente y la de rigidez, la rigidez equivalente. La inercia y la rigidez del otro eje ({other}) entran multiplicadas por el cuadrado de la relación de transmisión ${ratio}$: ese eje gira ${ratio}$ veces lo que gira el primero, y sus energías cinética y potencial crecen con el cuadrado de su ángulo.'

# -- agreement of the two routes (check_*: the engine's names of its checks, translated)
check_numeric: 'mismas aceleraciones en el estado de prueba {n} (posiciones y velocidades elegidas al azar)'
check_expand: 'mismas ecuaciones, término a término, para cualquier estado ($\mathbf{{R}} = \mathbf{{I}}$)'
check_combination: 'cada ecuación del diagrama de cuerpo libre es una combinación de las de Lagrange: mismas aceleraciones para cualquier estado'
agreement_heading: 'Concordancia de los dos métodos'
agreement_intro: 'Los dos métodos dan las mismas aceleraciones para cualquier estado (posiciones y velocidades) del sistema. Se comprueba primero en estados concretos y después en forma exacta:'
head_check: 'comprobación'
identity_note: 'Cada ecuación del diagrama de cuerpo libre es exactamente la ecuación de Lagrange de su coordenada. Escritas como $\mathbf{{M}}_\text{{DCL}} = \mathbf{{R}}\,\mathbf{{M}}_\text{{Lag}}$, la matriz que las relaciona es $\mathbf{{R}} = \mathbf{{I}}$.'
combination_note: 'Las ecuaciones del diagrama de cuerpo libre son combinaciones de las de Lagrange, $\mathbf{{M}}_\text{{DCL}} = \mathbf{{R}}\,\mathbf{{M}}_\text{{Lag}}$ con $\mathbf{{R}}$ invertible: dan las mismas aceleraciones. En el equilibrio:'

small_angles: 'Para movimientos pequeños alrededor del equilibrio se sustituye en {equations} $\sin\theta \approx \theta$ y $\cos\theta \approx 1${differences} y se desprecian los productos de cantidades pequeñas (coordenadas y velocidades, como $\dot\theta^2$ o $\theta\,\ddot x$). Quedan las ecuaciones lineales:'
angle_differences: ' (también para las diferencias de ángulos)'
small_motions: 'Para movimientos pequeños se desprecian en {equations} los productos de cantidades pequeñas (coordenadas y velocidades). Quedan las ecuaciones lineales:'
pivot_energy: 'Su energía cinética es $\tfrac12 I_{{{pivot}}}\dot\theta^2$, con $I_{{{pivot}}}$ dado por {equation}.'

# -- results
values_intro: 'Valores numéricos usados (SI):'
head_parameter: 'parámetro'
characteristic_equation: 'Ecuación característica $\det(\mathbf{{K}} - \omega^2 \mathbf{{M}}) = 0$:'
head_mode: 'modo'
modes_intro: 'Frecuencias naturales y formas modales (componente mayor = 1), dibujadas en la figura {figure}:'
modes_caption: 'Formas modales.'
legend_modal: 'superposición modal'
legend_numeric: 'integración numérica'
free_response_caption: 'Vibración libre desde ${initial}$ y velocidades nulas: superposición modal (línea) y integración numérica (marcas); diferencia máxima {difference}.'
forced_note: 'Fuerza armónica añadida para esta figura: $F_0 \cos \omega t$ con $F_0 = 1$ {unit} sobre {coordinate}.'
frequency_response_caption: 'Respuesta en frecuencia (amplitudes estacionarias, sin amortiguamiento). {note}'
# with dampers (C ≠ 0): the damped equations, from the state-space form
head_damping_ratio: '$\zeta$'
head_damped_frequency: '$\omega_d$ (rad/s)'
overdamped: 'sobreamortiguado'
critically_damped: 'amortiguamiento crítico'
modes_intro_damped: 'Frecuencias naturales $\omega$ y formas modales (componente mayor = 1) del sistema sin amortiguamiento, dibujadas en la figura {figure}, con la razón de amortiguamiento $\zeta$ y la frecuencia natural amortiguada $\omega_d$ de cada modo:'
state_space_intro: 'Con amortiguamiento, $\zeta$ y $\omega_d$ salen de los valores propios $\lambda$ de la forma de estado, con $\mathbf{{y}} = (\mathbf{{q}}, \dot{{\mathbf{{q}}}})$:'
damping_note: 'Cada modo tiene dos valores propios, $\lambda = -\zeta\omega \pm i\,\omega\sqrt{{1-\zeta^2}}$. En la vibración libre, un modo con $\zeta < 1$ oscila con su frecuencia natural amortiguada $\omega_d = \omega\sqrt{{1-\zeta^2}}$ mientras su amplitud decae como $e^{{-\zeta\omega t}}$; con $\zeta > 1$ (sobreamortiguado: dos valores propios reales) o $\zeta = 1$ (amortiguamiento crítico) vuelve al equilibrio sin oscilar.'
nonproportional_note: 'El amortiguamiento no es proporcional ($\mathbf{{C}}\mathbf{{M}}^{{-1}}\mathbf{{K}} \ne \mathbf{{K}}\mathbf{{M}}^{{-1}}\mathbf{{C}}$): los modos amortiguados son complejos, y el $\omega = |\lambda|$ de cada uno difiere algo de la frecuencia sin amortiguamiento de la tabla.'
modes_caption_damped: 'Formas modales del sistema sin amortiguamiento.'
legend_modal_damped: 'modos complejos'
free_response_caption_damped: 'Vibración libre amortiguada desde ${initial}$ y velocidades nulas: superposición de los modos complejos de la forma de estado (línea) e integración numérica (marcas); diferencia máxima {difference}.'
frequency_response_caption_damped: 'Respuesta en frecuencia (amplitudes estacionarias, con el amortiguamiento $\mathbf{{C}}$). {note}'

# -- printed versus derived
status_equal: 'coincide'
status_multiple: 'coincide (múltiplo {factor})'
status_combination: 'combinación de filas'
status_differs: 'no coincide'
head_equation: 'ecuación'
head_printed: 'impreso en el capítulo'
head_derived: 'obtenido en este informe'
head_result: 'resultado'
printed_heading: 'Impreso frente a derivado'
printed_intro: 'Cada resultado que imprime el capítulo, junto al obtenido aquí (las ecuaciones se comparan como «lado izquierdo − lado derecho», admitiendo un factor constante):'

# -- influence coefficients
influence_note: 'La matriz de rigidez de los coeficientes de influencia es idéntica a la de Lagrange (y a la del diagrama de cuerpo libre), y $\mathbf{{A}}\mathbf{{K}} = \mathbf{{I}}$: comprobado al construir esta página.'
